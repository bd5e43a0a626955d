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

/// The embedded vehicle with every calibrated value put back to the estimate it replaced, from
/// the estimate set's own file (calibration/prior.toml). This is the estimate set the findings
/// before the calibration were made on (the figure-5 regimes, the Pessen limit cycle).
pub fn estimate_vehicle() -> tracksim::vehicle::model::Vehicle {
    use tracksim::calib::params::FileKind;
    // `tracksim calibrate`'s mark (the range-3 stroke end, calibrated to the top speed, belongs
    // to the estimate set and stays)
    const TABLE1: &str = "# calibrated: against Table 1";
    let text = tracksim::calib::Prior::embedded()
        .estimate_text(FileKind::Vehicle, BRADLEY_M2A2_NAME, BRADLEY_M2A2_TOML)
        .expect("the estimates go into the vehicle file");
    // the calibrated values' bands (fit intervals) go with them; every other line stays
    let lines = |t: &str| t.lines().filter(|l| !l.contains("_band = {")).count();
    assert!(
        lines(&text) == lines(BRADLEY_M2A2_TOML) && !text.contains(TABLE1),
        "every calibrated value has a prior"
    );
    tracksim::vehicle::model::Vehicle::load("vehicles/bradley-m2a2.toml (estimates)", &text)
        .expect("the estimate set loads")
}
