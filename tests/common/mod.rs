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

/// Rated engine speed of the Bradley, rad/s (600 hp at 2600 rpm, [@vta903-rating]).
pub const W_RATED: f64 = 2600.0 * std::f64::consts::PI / 30.0;

/// Runs the `tracksim` binary of this build with `args` and collects its output.
pub fn tracksim(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_tracksim"))
        .args(args)
        .output()
        .expect("the tracksim binary runs")
}

/// The embedded vehicle with every calibrated value put back to the estimate it replaced: each
/// `key = value   # calibrated: against Table 1 ...; prior: P (...)` line of the file
/// becomes `key = P`. This is the estimate set the findings before the calibration were made
/// on (the figure-5 regimes, the Pessen limit cycle), rebuilt from the file's own record of it.
pub fn estimate_vehicle() -> tracksim::vehicle::model::Vehicle {
    const PRIOR: &str = "; prior: ";
    // `tracksim calibrate`'s mark (the range-3 stroke end, calibrated to the top speed, belongs
    // to the estimate set and stays)
    const TABLE1: &str = "# calibrated: against Table 1";
    let text: Vec<String> = BRADLEY_M2A2_TOML
        .lines()
        .map(|l| match (l.find(TABLE1), l.find(PRIOR)) {
            (Some(_), Some(p)) => {
                let key = l.split('=').next().expect("a key").trim();
                let prior = l[p + PRIOR.len()..]
                    .split_whitespace()
                    .next()
                    .expect("a prior value");
                format!("{key} = {prior}")
            }
            _ => l.to_string(),
        })
        .collect();
    assert!(
        text.len() == BRADLEY_M2A2_TOML.lines().count() && !text.iter().any(|l| l.contains(TABLE1)),
        "every calibrated value has a prior"
    );
    tracksim::vehicle::model::Vehicle::load(
        "vehicles/bradley-m2a2.toml (estimates)",
        &text.join("\n"),
    )
    .expect("the estimate set loads")
}
