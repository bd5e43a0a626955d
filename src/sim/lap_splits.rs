//! Per-lap figures of a multi-lap run, so drift from lap to lap can be seen.
//!
//! The runner reports its progress along the course at every driver update; a lap ends where
//! the progress crosses the next lap boundary. The crossing time and fuel are interpolated
//! linearly between the two updates around it (updates are one driver period, 20 ms, apart), so a
//! lap's time and fuel do not carry a whole driver period of quantisation.

use serde::Serialize;

use crate::units::mps_to_kph;

/// One measured lap (`tracksim lap --json`, `laps[]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LapSplit {
    /// Lap number, 0 for the first measured lap.
    pub index: usize,
    /// Time for this lap, s.
    pub lap_time_s: f64,
    /// Fuel burnt on this lap, L.
    pub fuel_l: f64,
    /// Average speed over this lap, km/h.
    pub avg_speed_kph: f64,
    /// Largest cross-track error on this lap, m.
    pub cross_track_max_m: f64,
}

/// Where and when a boundary was crossed.
#[derive(Debug, Clone, Copy)]
struct Mark {
    progress_m: f64,
    t_s: f64,
    fuel_kg: f64,
}

/// Collects [`LapSplit`]s from the runner's driver updates. Allocates once, up front.
#[derive(Debug, Clone)]
pub struct LapSplits {
    first_boundary_m: f64,
    lap_m: f64,
    laps: usize,
    density_kg_per_l: f64,
    /// Index of the next boundary to cross (0 is the start of the first measured lap).
    next: usize,
    /// The previous update.
    prev: Option<Mark>,
    /// Start of the lap in progress.
    start: Option<Mark>,
    cross_track_max_m: f64,
    done: Vec<LapSplit>,
}

impl LapSplits {
    /// `laps` laps of `lap_m`, the first starting at progress `first_boundary_m`; fuel is
    /// converted at `density_kg_per_l`.
    pub fn new(first_boundary_m: f64, lap_m: f64, laps: usize, density_kg_per_l: f64) -> Self {
        Self {
            first_boundary_m,
            lap_m,
            laps,
            density_kg_per_l,
            next: 0,
            prev: None,
            start: None,
            cross_track_max_m: 0.0,
            done: Vec::with_capacity(laps),
        }
    }

    fn boundary_m(&self, i: usize) -> f64 {
        self.first_boundary_m + i as f64 * self.lap_m
    }

    /// One driver update: progress along the course (m), time (s), fuel burnt so far (kg) and
    /// the cross-track error's magnitude (m).
    #[inline(always)] // every driver update; between boundaries only a comparison and a max
    pub fn update(&mut self, progress_m: f64, t_s: f64, fuel_kg: f64, cross_track_m: f64) {
        let now = Mark {
            progress_m,
            t_s,
            fuel_kg,
        };
        if self.next <= self.laps && progress_m >= self.boundary_m(self.next) {
            self.cross_boundaries(now);
        }
        if self.start.is_some() && self.next <= self.laps {
            self.cross_track_max_m = self.cross_track_max_m.max(cross_track_m.abs());
        }
        self.prev = Some(now);
    }

    /// Closes the laps whose boundaries `now` has passed since the last update (a few times
    /// per run, so kept out of line).
    #[cold]
    #[inline(never)]
    fn cross_boundaries(&mut self, now: Mark) {
        let Mark {
            progress_m,
            t_s,
            fuel_kg,
        } = now;
        while self.next <= self.laps && progress_m >= self.boundary_m(self.next) {
            let b = self.boundary_m(self.next);
            let at = match self.prev {
                Some(p) if progress_m > p.progress_m => {
                    let f = ((b - p.progress_m) / (progress_m - p.progress_m)).clamp(0.0, 1.0);
                    Mark {
                        progress_m: b,
                        t_s: p.t_s + f * (t_s - p.t_s),
                        fuel_kg: p.fuel_kg + f * (fuel_kg - p.fuel_kg),
                    }
                }
                _ => now,
            };
            if let Some(s) = self.start {
                let time = at.t_s - s.t_s;
                self.done.push(LapSplit {
                    index: self.next - 1,
                    lap_time_s: time,
                    fuel_l: (at.fuel_kg - s.fuel_kg) / self.density_kg_per_l,
                    avg_speed_kph: mps_to_kph((at.progress_m - s.progress_m) / time),
                    cross_track_max_m: self.cross_track_max_m,
                });
            }
            self.start = Some(at);
            self.cross_track_max_m = 0.0;
            self.next += 1;
        }
    }

    /// The completed laps.
    pub fn into_laps(self) -> Vec<LapSplit> {
        self.done
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A constant 10 m/s and 2 g/s over three 100 m laps after a 50 m run-in, updated every
    /// 0.3 s (so no update falls on a boundary): each lap takes 10 s and burns 20 g exactly.
    #[test]
    fn constant_speed_laps_split_exactly() {
        let density = 0.8;
        let mut s = LapSplits::new(50.0, 100.0, 3, density);
        let mut t = 0.0;
        while t < 40.0 {
            s.update(10.0 * t, t, 2e-3 * t, if t > 20.0 { 0.5 } else { 0.1 });
            t += 0.3;
        }
        let laps = s.into_laps();
        assert_eq!(laps.len(), 3);
        for (i, l) in laps.iter().enumerate() {
            assert_eq!(l.index, i);
            assert!((l.lap_time_s - 10.0).abs() < 1e-9, "{l:?}");
            assert!((l.fuel_l - 0.02 / density).abs() < 1e-12, "{l:?}");
            assert!((l.avg_speed_kph - 36.0).abs() < 1e-9, "{l:?}");
        }
        // Lap 0 is t in [5, 15] s, lap 1 [15, 25] s (crosses 0.5 m after 20 s), lap 2 [25, 35].
        assert_eq!(laps[0].cross_track_max_m, 0.1);
        assert_eq!(laps[1].cross_track_max_m, 0.5);
    }

    #[test]
    fn an_unfinished_lap_is_not_reported() {
        let mut s = LapSplits::new(0.0, 100.0, 2, 0.8);
        for k in 0..150 {
            s.update(k as f64, k as f64, 0.0, 0.0);
        }
        assert_eq!(s.into_laps().len(), 1);
    }
}
