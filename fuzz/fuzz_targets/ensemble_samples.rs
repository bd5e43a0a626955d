//! Fuzz target: `InputKind::EnsembleSamples` (see tracksim::inputs).
#![no_main]

use libfuzzer_sys::fuzz_target;
use tracksim::inputs::InputKind;

fuzz_target!(|data: &[u8]| InputKind::EnsembleSamples.check(data));
