//! Fuzz target: `InputKind::CourseDescriptor` (see tracksim::inputs).
#![no_main]

use libfuzzer_sys::fuzz_target;
use tracksim::inputs::InputKind;

fuzz_target!(|data: &[u8]| InputKind::CourseDescriptor.check(data));
