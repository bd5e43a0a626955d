//! The transmission controller: holds the engine on its command schedule by ratio control,
//! shifts at the synchronous points, and turns the steering yoke into differential stroke.
//!
//! It is a discrete-time controller updated once per simulation step (sample and hold), like the
//! HMPT500-3EC's electronic unit:
//!
//! 1. **Ratio loop.** With the scheduled engine speed `w_cmd` (from the throttle, raised to
//!    `|yoke| * steer_boost` when the driver steers hard), the ratio demand
//!    `g` moves by `dg/dt = (g + g_b) (w_E - w_cmd) / (w_cmd tau)`: a relative ratio rate equal to
//!    the relative engine-speed error over `tau`. An engine above its schedule is loaded with more
//!    ratio (the vehicle speeds up, the engine slows), one below is unloaded. `g_b` lets the loop
//!    leave rest. The demand is limited to the forward ratio span.
//! 2. **Range.** [`RangeSchedule::select`] with hysteresis; the applied ratio is the demand clamped
//!    to the current range, so shifts happen at exactly the synchronous stroke.
//! 3. **Steering.** `d_req = yoke * yoke_scale(range, e_avg)`.
//! 4. **Allocation** within `e_max` by [`RangeSchedule::allocate`] (speed yields near a range's
//!    high-speed end, steering yields near its low-speed end). When speed yields, the ratio demand
//!    is reset to what is applied, so it does not wind up while the driver steers.
//! 5. **Servos.** Mean and differential stroke follow their targets as first-order servos with time
//!    constant `tau_s`, each rate-limited to `stroke_rate_per_s`.
//!
//! The strokes and their rates for the step come out; the plant uses the rates for the `G'` term
//! of the paper's eq. 4.

use super::controller::{RangeSchedule, RangeSlot, StrokeLimit};
use super::spec::ControlSpec;

/// A range change is carried out only when the mean stroke is this close to the stroke the two
/// ranges share, so member speeds are continuous through the shift to round-off.
pub const SYNC_STROKE_TOLERANCE: f64 = 1e-9;

/// Within this stroke of its target a servo lands on it in one step instead of approaching it
/// exponentially (a real servo's dead band), so the synchronous stroke is reached exactly.
pub const SERVO_SNAP: f64 = 1e-4;

/// The stroke ranges `a` and `b` share at their synchronous point.
fn shared_stroke(sched: &RangeSchedule, a: RangeSlot, b: RangeSlot) -> f64 {
    let ra = sched.ratio(a);
    let rb = sched.ratio(b);
    // The shared end is the one both ranges list (start of one, end of the other).
    for ea in [ra.stroke_start, ra.stroke_end] {
        for eb in [rb.stroke_start, rb.stroke_end] {
            if (ea - eb).abs() < SYNC_STROKE_TOLERANCE && (ra.g(ea) - rb.g(eb)).abs() < 1e-12 {
                return ea;
            }
        }
    }
    f64::NAN
}

/// The ratio demand may lead the applied ratio by at most the stroke travel of this long at the
/// servo's rate limit (anti-windup). It must exceed the shift hysteresis band (2 % of a
/// synchronous ratio is 0.002 at the 2-3 shift; 0.1 s of stroke travel there is 0.007).
pub const WINDUP_HORIZON_S: f64 = 0.1;

/// The controller's state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerState {
    /// Current range.
    pub slot: RangeSlot,
    /// Ratio demand (mean sprocket/engine speed ratio).
    pub g_dem: f64,
    /// Mean HSU stroke.
    pub e_avg: f64,
    /// Differential HSU stroke (positive: left turn).
    pub d: f64,
}

impl ControllerState {
    /// At rest in range 1 with zero stroke.
    pub fn at_rest() -> Self {
        Self {
            slot: RangeSlot::Forward(0),
            g_dem: 0.0,
            e_avg: 0.0,
            d: 0.0,
        }
    }
}

/// One controller update.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerOutput {
    /// Transmission range index to evaluate this step.
    pub range: usize,
    /// HSU strokes `[e_L, e_R]` during the step.
    pub e: [f64; 2],
    /// Their rates, 1/s.
    pub e_rate: [f64; 2],
    /// Which request the allocation had to cut.
    pub limit: StrokeLimit,
    /// True when the range changed at this update.
    pub shifted: bool,
}

/// The controller's constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RatioController {
    tau_ratio: f64,
    g_bias: f64,
    tau_servo: f64,
    rate_max: f64,
    g_max: f64,
    steer_boost_radps: f64,
}

impl RatioController {
    /// From the control spec and the schedule's forward ratio span.
    pub fn new(c: &ControlSpec, schedule: &RangeSchedule) -> Self {
        let g_max = schedule.forward.last().map(|r| r.g_end()).unwrap_or(0.0);
        Self {
            tau_ratio: c.ratio_time_constant_s,
            g_bias: c.ratio_start_bias,
            tau_servo: c.stroke_servo_time_constant_s,
            rate_max: c.stroke_rate_per_s,
            g_max,
            steer_boost_radps: crate::units::rpm_to_radps(c.steer_boost_full_yoke_rpm),
        }
    }

    /// Largest forward ratio.
    pub fn g_max(&self) -> f64 {
        self.g_max
    }

    /// The engine speed the controller holds: the throttle's schedule `w_cmd`, raised with steer
    /// demand to `|yoke| * steer_boost` (hydrostatic steering authority scales with pump speed).
    #[inline]
    pub fn engine_target_radps(&self, w_cmd: f64, yoke: f64) -> f64 {
        w_cmd.max(yoke.abs().min(1.0) * self.steer_boost_radps)
    }

    /// Updates `st` for engine speed `w_e`, scheduled speed `w_cmd` (both rad/s) and yoke
    /// position `yoke` in [-1, 1] over a step of `dt` seconds.
    #[inline(always)] // compiled into the AVX step (`Simulation::step`)
    pub fn update(
        &self,
        sched: &RangeSchedule,
        st: &mut ControllerState,
        w_e: f64,
        w_cmd: f64,
        yoke: f64,
        dt: f64,
    ) -> ControllerOutput {
        // 1. ratio loop, on the schedule raised by the steer demand
        let w_cmd = self.engine_target_radps(w_cmd, yoke);
        let err = (w_e - w_cmd) / w_cmd;
        st.g_dem += dt * (st.g_dem.abs() + self.g_bias) * err / self.tau_ratio;
        // Anti-windup: the demand stays within what the stroke servos can reach in
        // WINDUP_HORIZON_S from the ratio applied now.
        let now = sched.ratio(st.slot);
        let g_now = now.g(st.e_avg);
        let reach = (now.slope * self.rate_max * WINDUP_HORIZON_S).abs();
        st.g_dem = st
            .g_dem
            .clamp(g_now - reach, g_now + reach)
            .clamp(0.0, self.g_max);
        // 2. range
        let before = st.slot;
        let candidate = sched.select(st.slot, st.g_dem);
        if candidate != st.slot
            && (st.e_avg - shared_stroke(sched, st.slot, candidate)).abs() <= SYNC_STROKE_TOLERANCE
        {
            st.slot = candidate;
        }
        let rr = *sched.ratio(st.slot);
        let g_applied = rr.clamp_g(st.g_dem);
        let e_target = rr.stroke_for(g_applied);
        // 3-4. steering and allocation
        let d_req = yoke.clamp(-1.0, 1.0) * sched.yoke_scale(st.slot, st.e_avg);
        let alloc = sched.allocate(st.slot, e_target, d_req);
        if alloc.limit == StrokeLimit::SpeedYielded {
            st.g_dem = rr.g(alloc.e_avg);
        }
        // 5. servos
        let servo = |target: f64, now: f64| {
            let gap = target - now;
            if gap.abs() <= SERVO_SNAP {
                gap / dt
            } else {
                (gap / self.tau_servo).clamp(-self.rate_max, self.rate_max)
            }
        };
        let e_avg_rate = servo(alloc.e_avg, st.e_avg);
        let d_rate = servo(alloc.d, st.d);
        let e = [st.e_avg - st.d, st.e_avg + st.d];
        let e_rate = [e_avg_rate - d_rate, e_avg_rate + d_rate];
        st.e_avg += e_avg_rate * dt;
        st.d += d_rate * dt;
        ControllerOutput {
            range: rr.range,
            e,
            e_rate,
            limit: alloc.limit,
            shifted: st.slot != before,
        }
    }
}
