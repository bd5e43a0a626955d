//! Pacing a run to the wall clock (`tracksim lap --realtime`), so a person can watch it live.
//!
//! At each call the pacer sleeps until the wall time since it was made catches up with the
//! simulated time since then: `sleep(max(0, (t_sim - t_sim0) - (t_wall - t_wall0)))`. Called at
//! the driver rate it sleeps in steps of one driver period and never spins; when the simulation
//! is slower than real time it does not sleep at all.

use std::time::{Duration, Instant};

/// Sleeps shorter than this are skipped: the OS timer cannot honour them and the debt is paid at
/// the next call anyway.
const MIN_SLEEP: Duration = Duration::from_micros(200);

/// Keeps simulated time in step with the wall clock.
#[derive(Debug, Clone, Copy)]
pub struct RealtimePacer {
    wall0: Instant,
    sim0_s: f64,
}

impl RealtimePacer {
    /// A pacer that starts now at simulated time `sim_t_s`.
    pub fn new(sim_t_s: f64) -> Self {
        Self {
            wall0: Instant::now(),
            sim0_s: sim_t_s,
        }
    }

    /// Sleeps until the wall clock has caught up with simulated time `sim_t_s`.
    pub fn pace(&self, sim_t_s: f64) {
        let ahead_s = (sim_t_s - self.sim0_s) - self.wall0.elapsed().as_secs_f64();
        if ahead_s.is_finite() && ahead_s > 0.0 {
            let d = Duration::from_secs_f64(ahead_s);
            if d >= MIN_SLEEP {
                std::thread::sleep(d);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wall_time_tracks_simulated_time() {
        let p = RealtimePacer::new(10.0);
        let t0 = Instant::now();
        for i in 1..=15 {
            p.pace(10.0 + 0.02 * i as f64); // 0.3 s in 20 ms steps
        }
        let wall = t0.elapsed().as_secs_f64();
        assert!(wall >= 0.3 * 0.99, "{wall}");
        // a pacer behind the wall clock does not sleep
        let t1 = Instant::now();
        p.pace(10.0);
        assert!(t1.elapsed() < Duration::from_millis(50));
    }
}
