//! Decimation: which integration steps get recorded.
//!
//! Step `k` (0-based) is recorded when `k` is a multiple of `every`, with
//! `every = max(1, round(1 / (rate_hz * dt_s)))`; the achieved rate is `1 / (every * dt_s)`,
//! which equals the request when `dt_s` divides the period exactly (1 ms steps and 50 Hz give
//! `every = 20`).

use super::RecordError;

/// Default recording rate, Hz.
///
/// Why 50 Hz: the fastest things worth seeing in a lap are the driver's steering corrections
/// and the torque dip of a range shift, both of a few hertz (the driver model updates at tens
/// of hertz at most); 50 Hz gives ten or more samples per period of a 5 Hz transient, so plots
/// of shifts stay smooth (a shift of 0.3 s still gets 15 samples). The file is the cost: a
/// Rerun sample costs about 23 to 30 bytes on disk (value, two time indexes and a row id,
/// compressed; measured with `benches/record.rs` and `examples/record_demo.rs`), so a
/// 10-minute lap of 40 signals is about 36 MB at 50 Hz and would be 0.7 GB recorded at a 1 kHz
/// step, 20x the file for no visible gain.
pub const DEFAULT_RECORD_RATE_HZ: f64 = 50.0;

/// Says which steps of a fixed-step run are recorded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Decimator {
    every: u64,
}

impl Decimator {
    /// A decimator for steps of `dt_s` seconds recorded at about `rate_hz`. A rate at or above
    /// the step rate records every step. Both must be positive and finite.
    pub fn new(dt_s: f64, rate_hz: f64) -> Result<Self, RecordError> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(RecordError::Decimation(format!(
                "step dt_s = {dt_s}, expected a positive finite number of seconds"
            )));
        }
        if !(rate_hz.is_finite() && rate_hz > 0.0) {
            return Err(RecordError::Decimation(format!(
                "rate_hz = {rate_hz}, expected a positive finite rate"
            )));
        }
        let every = (1.0 / (rate_hz * dt_s)).round().max(1.0);
        // A ratio beyond u64 cannot arise from finite positive inputs of practical size, but
        // guard the cast anyway: record only the first step.
        let every = if every < u64::MAX as f64 {
            every as u64
        } else {
            u64::MAX
        };
        Ok(Self { every })
    }

    /// A decimator at [`DEFAULT_RECORD_RATE_HZ`].
    pub fn with_default_rate(dt_s: f64) -> Result<Self, RecordError> {
        Self::new(dt_s, DEFAULT_RECORD_RATE_HZ)
    }

    /// True when step `k` is recorded.
    #[inline]
    pub fn records(&self, k: u64) -> bool {
        k.is_multiple_of(self.every)
    }

    /// Steps per recorded sample.
    pub fn every(&self) -> u64 {
        self.every
    }

    /// The achieved recording rate for steps of `dt_s`, Hz.
    pub fn rate_hz(&self, dt_s: f64) -> f64 {
        1.0 / (self.every as f64 * dt_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_ms_steps_at_50_hz_record_every_20th_step() {
        let d = Decimator::with_default_rate(1e-3).unwrap();
        assert_eq!(d.every(), 20);
        assert!((d.rate_hz(1e-3) - 50.0).abs() < 1e-9);
        let recorded: Vec<u64> = (0..61).filter(|&k| d.records(k)).collect();
        assert_eq!(recorded, vec![0, 20, 40, 60]);
    }

    #[test]
    fn rate_above_step_rate_records_every_step() {
        let d = Decimator::new(0.1, 50.0).unwrap();
        assert_eq!(d.every(), 1);
        assert!((0..10).all(|k| d.records(k)));
    }

    #[test]
    fn uneven_ratio_rounds_to_nearest() {
        // 3 ms steps at 50 Hz: 6.67 steps per sample, rounds to 7 -> 47.6 Hz.
        let d = Decimator::new(3e-3, 50.0).unwrap();
        assert_eq!(d.every(), 7);
        assert!((d.rate_hz(3e-3) - 1.0 / 0.021).abs() < 1e-9);
    }

    #[test]
    fn rejects_non_positive_or_nan() {
        for (dt, rate) in [
            (0.0, 50.0),
            (-1e-3, 50.0),
            (f64::NAN, 50.0),
            (1e-3, 0.0),
            (1e-3, f64::INFINITY),
        ] {
            assert!(Decimator::new(dt, rate).is_err(), "dt {dt} rate {rate}");
        }
    }
}
