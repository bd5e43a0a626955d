//! `tracksim tune`: the speed loop's gain schedule, one robust relay measurement
//! ([`robust_speed_loop_gains`]) per target speed, run in parallel.

use crate::sim::files::driver_file::SchedulePoint;
use crate::sim::relay::{robust_speed_loop_gains, RelayError};
use crate::validate::SpecError;
use crate::vehicle::model::Vehicle;

/// Why a gain schedule could not be measured.
#[derive(Debug, thiserror::Error)]
pub enum TuneError {
    /// The vehicle file has no usable default surface.
    #[error(transparent)]
    Spec(#[from] SpecError),
    /// A target speed that is not a positive number.
    #[error("tune speeds must be positive, found {speed_kph} km/h")]
    BadSpeed {
        /// The speed given, km/h.
        speed_kph: f64,
    },
    /// A relay test failed.
    #[error(transparent)]
    Relay(#[from] RelayError),
    /// A worker thread panicked.
    #[error("a relay-test thread panicked")]
    Panicked,
}

/// Runs [`robust_speed_loop_gains`] (the vehicle's default surface) at each of
/// `speeds_kph`, spread over up to `threads` worker threads; the result is in the order of
/// `speeds_kph` and does not depend on `threads`. A speed without a sustained oscillation is an
/// error naming it.
pub fn tune_schedule(
    vehicle: &Vehicle,
    speeds_kph: &[f64],
    dt_s: f64,
    threads: usize,
) -> Result<Vec<SchedulePoint>, TuneError> {
    let surface = vehicle.surface(vehicle.default_surface)?;
    let one = |kph: f64| -> Result<SchedulePoint, TuneError> {
        if !(kph.is_finite() && kph > 0.0) {
            return Err(TuneError::BadSpeed { speed_kph: kph });
        }
        let ug = robust_speed_loop_gains(vehicle, surface, kph, dt_s)?;
        Ok(SchedulePoint {
            speed_kph: kph,
            ku: ug.ku,
            tu: ug.tu,
            tu_slowest: Some(ug.tu_slowest),
            bias_throttle: ug.bias_throttle,
        })
    };
    let threads = threads.clamp(1, speeds_kph.len().max(1));
    let chunk = speeds_kph.len().div_ceil(threads).max(1);
    let results: Vec<Result<_, TuneError>> = std::thread::scope(|sc| {
        let handles: Vec<_> = speeds_kph
            .chunks(chunk)
            .map(|c| sc.spawn(move || c.iter().map(|&k| one(k)).collect::<Vec<_>>()))
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap_or_else(|_| vec![Err(TuneError::Panicked)]))
            .collect()
    });
    results.into_iter().collect()
}
