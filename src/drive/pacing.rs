//! How well a paced session kept to the wall clock.
//!
//! At each driver update the session sleeps until the wall clock reaches the update's simulated
//! time ([`RealtimePacer`]) and then measures the **lateness**: the wall time since the pacer
//! started minus the simulated time since then. An update is on time when the lateness is
//! small: positive lateness is the OS waking the thread late or the simulation (with its
//! recording) falling behind, negative lateness a sleep the pacer skipped because it was too
//! short to honour.

use std::time::Instant;

use serde::Serialize;

use crate::sim::pace::RealtimePacer;

/// The target for the paced loop: every driver update within this of the wall clock, ms
/// (estimate: 5 ms is half a 100 Hz driver period and well below what a person at the controls
/// notices; display frame times are 16 ms).
pub const PACING_TARGET_MS: f64 = 5.0;

/// Driver updates kept for the percentiles without reallocating: one hour at 100 Hz.
const RESERVED_UPDATES: usize = 360_000;

/// The pacer and the lateness it achieved.
pub struct PaceMonitor {
    pacer: RealtimePacer,
    wall0: Instant,
    sim0_s: f64,
    late_ms: Vec<f32>,
}

/// Lateness statistics over a session's driver updates.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct PacingReport {
    /// Driver updates measured.
    pub updates: usize,
    /// Median of |lateness|, ms.
    pub median_ms: f64,
    /// 99th percentile of |lateness|, ms.
    pub p99_ms: f64,
    /// Largest |lateness|, ms.
    pub max_ms: f64,
    /// Updates whose |lateness| exceeded the target.
    pub over_target: usize,
    /// The target, ms.
    pub target_ms: f64,
}

impl PaceMonitor {
    /// A monitor whose pacer starts now at simulated time `sim_t_s`.
    pub fn new(sim_t_s: f64) -> Self {
        let mut m = Self {
            pacer: RealtimePacer::new(sim_t_s),
            wall0: Instant::now(),
            sim0_s: sim_t_s,
            late_ms: Vec::new(),
        };
        m.late_ms.reserve(RESERVED_UPDATES);
        m
    }

    /// Starts pacing afresh at `sim_t_s` (after a pause or a reset), keeping the statistics.
    pub fn rebase(&mut self, sim_t_s: f64) {
        self.pacer = RealtimePacer::new(sim_t_s);
        self.wall0 = Instant::now();
        self.sim0_s = sim_t_s;
    }

    /// Sleeps until the wall clock reaches `sim_t_s`, then records the lateness; returns it, ms.
    pub fn pace(&mut self, sim_t_s: f64) -> f64 {
        self.pacer.pace(sim_t_s);
        let late_s = self.wall0.elapsed().as_secs_f64() - (sim_t_s - self.sim0_s);
        let ms = late_s * 1e3;
        self.late_ms.push(ms as f32);
        ms
    }

    /// The statistics so far.
    pub fn report(&self) -> PacingReport {
        let mut a: Vec<f64> = self.late_ms.iter().map(|x| f64::from(x.abs())).collect();
        a.sort_by(f64::total_cmp);
        let q = |p: f64| {
            if a.is_empty() {
                f64::NAN
            } else {
                a[((a.len() - 1) as f64 * p).round() as usize]
            }
        };
        PacingReport {
            updates: a.len(),
            median_ms: q(0.5),
            p99_ms: q(0.99),
            max_ms: a.last().copied().unwrap_or(f64::NAN),
            over_target: a.iter().filter(|&&x| x > PACING_TARGET_MS).count(),
            target_ms: PACING_TARGET_MS,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_idle_paced_loop_is_on_time_and_counts_its_updates() {
        let mut m = PaceMonitor::new(0.0);
        for k in 1..=20 {
            m.pace(k as f64 * 0.01);
        }
        let r = m.report();
        assert_eq!(r.updates, 20);
        assert!(r.median_ms.is_finite() && r.median_ms < 50.0, "{r:?}");
        assert!(r.max_ms >= r.p99_ms && r.p99_ms >= r.median_ms);
    }

    #[test]
    fn a_loop_behind_the_clock_is_late() {
        let mut m = PaceMonitor::new(0.0);
        std::thread::sleep(std::time::Duration::from_millis(30));
        let late = m.pace(0.0);
        assert!(late >= 29.0, "{late}");
        assert_eq!(m.report().over_target, 1);
    }
}
