//! Shared helpers for the integration tests.
#![allow(dead_code)]

use std::sync::OnceLock;

use tracksim::vehicle::transmission::Transmission;
use tracksim::vehicle::{TransmissionFile, BRADLEY_M2A2_NAME, BRADLEY_M2A2_TOML};

/// The embedded Bradley transmission and its vehicle-file parts (built once per test binary).
pub fn bradley() -> (TransmissionFile, Transmission) {
    static CACHE: OnceLock<(TransmissionFile, Transmission)> = OnceLock::new();
    CACHE
        .get_or_init(|| {
            TransmissionFile::load(BRADLEY_M2A2_NAME, BRADLEY_M2A2_TOML)
                .expect("embedded Bradley file loads")
        })
        .clone()
}

/// Rated engine speed of the Bradley, rad/s (600 hp at 2600 rpm, FM 3-22.1).
pub const W_RATED: f64 = 2600.0 * std::f64::consts::PI / 30.0;

/// Runs the `tracksim` binary of this build with `args` and collects its output.
pub fn tracksim(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_tracksim"))
        .args(args)
        .output()
        .expect("the tracksim binary runs")
}
