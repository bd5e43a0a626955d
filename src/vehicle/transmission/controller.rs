//! Controller pieces: the ratio coordinate, range selection at the synchronous points with
//! hysteresis, and the allocation of HSU stroke between propulsion and steering.
//!
//! **Ratio coordinate.** The controller works in `g`, the mean sprocket-to-input speed ratio at
//! equal strokes. Within a range `g` is affine in the mean stroke `e_avg` (the pumps are geared to
//! the input, so motor speed is `e * pump speed`), which makes the stroke for a wanted `g` a single
//! division.
//!
//! **Range selection.** Ranges change only at the synchronous points (mean stroke at a range end,
//! where the off-going and on-coming elements both carry zero slip speed), so member speeds are
//! continuous. Hysteresis: the *demanded* ratio must pass the synchronous ratio by
//! `shift_hysteresis` (a fraction of it) before the range changes; meanwhile the applied ratio is
//! held at the synchronous point, so the shift itself is exactly synchronous and a demand dithering
//! around a shift point does not make the range chatter.
//!
//! **Stroke allocation.** `e_L = e_avg - d`, `e_R = e_avg + d` (positive `d` turns left: the right
//! track runs faster), each limited to `|e| <= e_max`. The averaging differential removes `d` from
//! the ring shaft, so steering does not change the range or the mean speed; but at the range ends,
//! where `|e_avg| = 1`, only `e_max - 1` is left for steering. When propulsion and steering ask for
//! more than `e_max` together:
//! - near the **high-speed end** of a range (moving `e_avg` toward that end would speed the vehicle
//!   up), steering has priority: `e_avg` is held at `e_max - |d|`, costing a little speed, and the
//!   upshift waits until the driver eases the yoke;
//! - near the **low-speed end** (where the stroke is heading when the vehicle slows), slowing has
//!   priority: `d` is limited to `e_max - |e_avg|`, so a driver braking into a turn at a shift
//!   point gets the speed reduction first and the full steering stroke once the downshift is done.

use super::Transmission;

/// Where the allocation had to cut a request.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum StrokeLimit {
    /// Both requests fit.
    #[default]
    None,
    /// The mean stroke was held back to leave room for steering (speed yields).
    SpeedYielded,
    /// The differential stroke was cut (steering yields).
    SteeringYielded,
}

impl StrokeLimit {
    /// The recorded code: 0 none, 1 speed yielded, 2 steering yielded.
    pub fn code(self) -> u8 {
        match self {
            StrokeLimit::None => 0,
            StrokeLimit::SpeedYielded => 1,
            StrokeLimit::SteeringYielded => 2,
        }
    }
}

/// Result of one stroke allocation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StrokeCommand {
    /// HSU strokes, left and right.
    pub e: [f64; 2],
    /// Mean stroke used.
    pub e_avg: f64,
    /// Differential stroke used.
    pub d: f64,
    /// Which request was cut, if any.
    pub limit: StrokeLimit,
}

/// The ratio coordinate of one range: `g(e_avg) = g0 + slope * e_avg`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RangeRatio {
    /// Range index in the transmission.
    pub range: usize,
    /// Mean stroke at the low-speed end.
    pub stroke_start: f64,
    /// Mean stroke at the high-speed end.
    pub stroke_end: f64,
    /// `g` at zero mean stroke.
    pub g0: f64,
    /// `dg / de_avg`.
    pub slope: f64,
}

impl RangeRatio {
    /// `g` at mean stroke `e_avg`.
    #[inline]
    pub fn g(&self, e_avg: f64) -> f64 {
        self.g0 + self.slope * e_avg
    }
    /// Mean stroke giving ratio `g` (unclamped).
    #[inline]
    pub fn stroke_for(&self, g: f64) -> f64 {
        (g - self.g0) / self.slope
    }
    /// `g` at the low-speed end.
    pub fn g_start(&self) -> f64 {
        self.g(self.stroke_start)
    }
    /// `g` at the high-speed end.
    pub fn g_end(&self) -> f64 {
        self.g(self.stroke_end)
    }
    /// `g` clamped to this range's interval.
    #[inline]
    pub fn clamp_g(&self, g: f64) -> f64 {
        let (lo, hi) = ordered(self.g_start(), self.g_end());
        g.clamp(lo, hi)
    }
}

fn ordered(a: f64, b: f64) -> (f64, f64) {
    if a <= b {
        (a, b)
    } else {
        (b, a)
    }
}

/// Range selection and stroke allocation for a built transmission.
#[derive(Debug, Clone, PartialEq)]
pub struct RangeSchedule {
    /// Forward ranges in order of speed, then the reverse ranges.
    pub forward: Vec<RangeRatio>,
    /// Reverse ranges (ratio decreasing below zero).
    pub reverse: Vec<RangeRatio>,
    /// Shift hysteresis fraction.
    pub hysteresis: f64,
    /// Largest stroke magnitude of either HSU.
    pub e_max: f64,
    /// Full-yoke differential stroke while moving.
    pub yoke_full_stroke: f64,
    /// Full-yoke differential stroke in pivot.
    pub pivot_full_stroke: f64,
    /// Mean stroke over which the yoke scale blends from pivot to moving.
    pub pivot_blend_stroke: f64,
}

/// Which range the controller is in: an index into forward or reverse ranges.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RangeSlot {
    /// `forward[i]`.
    Forward(usize),
    /// `reverse[i]`.
    Reverse(usize),
}

impl RangeSchedule {
    /// Derives the ratio coordinate of every range from the transmission's kinematics.
    pub fn new(t: &Transmission) -> Self {
        let mk = |r: usize| {
            let def = &t.network.ranges[r];
            let g = |e: f64| {
                t.sprocket_ratio(r, [e, e])
                    .map(|q| 0.5 * (q[0] + q[1]))
                    .unwrap_or(f64::NAN)
            };
            let g0 = g(0.0);
            RangeRatio {
                range: r,
                stroke_start: def.stroke_start,
                stroke_end: def.stroke_end,
                g0,
                slope: g(1.0) - g0,
            }
        };
        let e_max = t.hsu[0].max_stroke.min(t.hsu[1].max_stroke);
        Self {
            forward: t.forward.iter().map(|&r| mk(r)).collect(),
            reverse: t.reverse.iter().map(|&r| mk(r)).collect(),
            hysteresis: t.control.shift_hysteresis,
            e_max,
            yoke_full_stroke: t.control.yoke_full_stroke,
            pivot_full_stroke: t.control.pivot_full_stroke,
            pivot_blend_stroke: t.control.pivot_blend_stroke,
        }
    }

    /// The ratio coordinate of a slot.
    #[inline(always)] // compiled into the AVX step (the controller runs every step)
    pub fn ratio(&self, slot: RangeSlot) -> &RangeRatio {
        match slot {
            RangeSlot::Forward(i) => &self.forward[i],
            RangeSlot::Reverse(i) => &self.reverse[i],
        }
    }

    /// Synchronous ratio between forward ranges `i` and `i + 1`.
    pub fn sync_ratio(&self, i: usize) -> f64 {
        self.forward[i].g_end()
    }

    /// The range to be in for demanded ratio `g_dem`, starting from `current`: one shift at most
    /// per call, only past the synchronous ratio by the hysteresis band.
    #[inline(always)] // compiled into the AVX step (the controller runs every step)
    pub fn select(&self, current: RangeSlot, g_dem: f64) -> RangeSlot {
        let h = self.hysteresis;
        match current {
            RangeSlot::Forward(i) => {
                if i + 1 < self.forward.len() && g_dem > self.sync_ratio(i) * (1.0 + h) {
                    RangeSlot::Forward(i + 1)
                } else if i > 0 && g_dem < self.sync_ratio(i - 1) * (1.0 - h) {
                    RangeSlot::Forward(i - 1)
                } else if i == 0 && g_dem < 0.0 && !self.reverse.is_empty() {
                    // Range 1 and reverse meet at zero stroke: both hydrostatic, synchronous.
                    RangeSlot::Reverse(0)
                } else {
                    current
                }
            }
            RangeSlot::Reverse(i) => {
                if g_dem > 0.0 {
                    RangeSlot::Forward(0)
                } else if i + 1 < self.reverse.len() && g_dem < self.reverse[i].g_end() * (1.0 + h)
                {
                    RangeSlot::Reverse(i + 1)
                } else if i > 0 && g_dem > self.reverse[i - 1].g_end() * (1.0 - h) {
                    RangeSlot::Reverse(i - 1)
                } else {
                    current
                }
            }
        }
    }

    /// Full-yoke differential stroke at mean stroke `e_avg` in `slot`: in the hydrostatic range
    /// it blends from the pivot value at rest to the moving value.
    #[inline(always)] // compiled into the AVX step (the controller runs every step)
    pub fn yoke_scale(&self, slot: RangeSlot, e_avg: f64) -> f64 {
        let hydrostatic = matches!(slot, RangeSlot::Forward(0) | RangeSlot::Reverse(_));
        if hydrostatic {
            let f = (e_avg.abs() / self.pivot_blend_stroke).min(1.0);
            self.pivot_full_stroke + (self.yoke_full_stroke - self.pivot_full_stroke) * f
        } else {
            self.yoke_full_stroke
        }
    }

    /// Splits the stroke between propulsion (`e_avg`) and steering (`d`) within `e_max`, by the
    /// priority rule in the module docs.
    #[inline(always)] // compiled into the AVX step (the controller runs every step)
    pub fn allocate(&self, slot: RangeSlot, e_avg: f64, d: f64) -> StrokeCommand {
        let rr = self.ratio(slot);
        let e_max = self.e_max;
        let (lo, hi) = ordered(rr.stroke_start, rr.stroke_end);
        let mut e_avg = e_avg.clamp(lo, hi);
        let mut d = d.clamp(-e_max, e_max);
        let mut limit = StrokeLimit::None;
        if e_avg.abs() + d.abs() > e_max {
            // Is e_avg on the high-speed side of the range (heading to stroke_end)?
            let toward_end = (e_avg - rr.stroke_start).abs() > (e_avg - rr.stroke_end).abs();
            if toward_end {
                e_avg = e_avg.signum() * (e_max - d.abs()).max(0.0);
                limit = StrokeLimit::SpeedYielded;
            } else {
                d = d.signum() * (e_max - e_avg.abs()).max(0.0);
                limit = StrokeLimit::SteeringYielded;
            }
        }
        StrokeCommand {
            e: [e_avg - d, e_avg + d],
            e_avg,
            d,
            limit,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::{TransmissionFile, BRADLEY_M2A2_NAME, BRADLEY_M2A2_TOML};

    fn schedule() -> RangeSchedule {
        let (_, t) = TransmissionFile::load(BRADLEY_M2A2_NAME, BRADLEY_M2A2_TOML).unwrap();
        RangeSchedule::new(&t)
    }

    #[test]
    fn ratio_coordinate_is_continuous_across_ranges() {
        let s = schedule();
        for w in s.forward.windows(2) {
            assert!((w[0].g_end() - w[1].g_start()).abs() < 1e-14);
        }
        assert!(s.forward[0].g_start().abs() < 1e-15);
        for rr in &s.forward {
            assert!(rr.g_end() > rr.g_start(), "speed rises toward stroke_end");
            let g = 0.3 * rr.g_start() + 0.7 * rr.g_end();
            let e = rr.stroke_for(g);
            assert!((rr.g(e) - g).abs() < 1e-15);
        }
    }

    #[test]
    fn a_demand_dithering_around_a_shift_point_does_not_chatter() {
        let s = schedule();
        let sync = s.sync_ratio(0);
        let mut slot = RangeSlot::Forward(0);
        let mut shifts = 0;
        for k in 0..1000 {
            // +-1 % around the 1-2 synchronous ratio, inside the 2 % hysteresis band
            let g = sync * (1.0 + 0.01 * (k as f64 * 0.37).sin());
            let next = s.select(slot, g);
            if next != slot {
                shifts += 1;
            }
            slot = next;
        }
        assert_eq!(shifts, 0);
        // Past the band it upshifts, and only back down past the band on the other side.
        slot = s.select(slot, sync * 1.03);
        assert_eq!(slot, RangeSlot::Forward(1));
        assert_eq!(s.select(slot, sync * 0.99), RangeSlot::Forward(1));
        assert_eq!(s.select(slot, sync * 0.97), RangeSlot::Forward(0));
    }

    #[test]
    fn reverse_is_entered_through_zero_ratio() {
        let s = schedule();
        assert_eq!(
            s.select(RangeSlot::Forward(0), -0.001),
            RangeSlot::Reverse(0)
        );
        assert_eq!(
            s.select(RangeSlot::Reverse(0), 0.001),
            RangeSlot::Forward(0)
        );
        assert_eq!(
            s.select(RangeSlot::Forward(1), -0.001),
            RangeSlot::Forward(0)
        );
    }

    #[test]
    fn steering_at_a_high_speed_end_costs_speed_not_steering() {
        let s = schedule();
        // range 2 heading for its high-speed end (e = -1), asking for d = 0.5
        let c = s.allocate(RangeSlot::Forward(1), -0.95, 0.5);
        assert_eq!(c.limit, StrokeLimit::SpeedYielded);
        assert_eq!(c.d, 0.5);
        assert!((c.e_avg - -(s.e_max - 0.5)).abs() < 1e-15);
        assert!(c.e.iter().all(|e| e.abs() <= s.e_max + 1e-15));
    }

    #[test]
    fn slowing_at_a_low_speed_end_has_priority_over_steering() {
        let s = schedule();
        // range 2 near its low-speed end (e = +1): the downshift point
        let c = s.allocate(RangeSlot::Forward(1), 0.98, -0.6);
        assert_eq!(c.limit, StrokeLimit::SteeringYielded);
        assert_eq!(c.e_avg, 0.98);
        assert!((c.d - -(s.e_max - 0.98)).abs() < 1e-15);
    }

    #[test]
    fn stroke_limits_record_as_their_codes() {
        let codes: Vec<u8> = [
            StrokeLimit::None,
            StrokeLimit::SpeedYielded,
            StrokeLimit::SteeringYielded,
        ]
        .iter()
        .map(|l| l.code())
        .collect();
        assert_eq!(codes, [0, 1, 2]);
    }

    #[test]
    fn requests_within_the_stroke_limit_pass_unchanged() {
        let s = schedule();
        let c = s.allocate(RangeSlot::Forward(2), 0.1, 0.3);
        assert_eq!(c.limit, StrokeLimit::None);
        assert_eq!(c.e, [0.1 - 0.3, 0.1 + 0.3]);
        // e_avg outside the range's sweep is clamped to it
        let c = s.allocate(RangeSlot::Forward(0), 1.2, 0.0);
        assert_eq!(c.e_avg, 1.0);
    }

    #[test]
    fn yoke_scale_blends_from_pivot_to_moving() {
        let s = schedule();
        assert_eq!(
            s.yoke_scale(RangeSlot::Forward(0), 0.0),
            s.pivot_full_stroke
        );
        assert_eq!(s.yoke_scale(RangeSlot::Forward(0), 0.5), s.yoke_full_stroke);
        assert_eq!(s.yoke_scale(RangeSlot::Forward(2), 0.0), s.yoke_full_stroke);
        let mid = s.yoke_scale(RangeSlot::Forward(0), 0.5 * s.pivot_blend_stroke);
        assert!(mid > s.pivot_full_stroke && mid < s.yoke_full_stroke);
    }
}
