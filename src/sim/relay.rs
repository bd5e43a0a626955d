//! Measuring the speed loop's ultimate gain and period by relay feedback (Astrom and Hagglund,
//! 1984, [@relay-feedback]), for the Pessen integral rule [@pessen-rule].
//!
//! A relay of amplitude `h` around a bias throttle `u0` makes the speed oscillate with amplitude
//! `a` at the ultimate period `Tu`; the describing function of an ideal relay gives the ultimate
//! gain `Ku = 4 h / (pi a)`. The bias is the throttle that held the speed during a settling run
//! under proportional control.

use drivers::{Controls, Pid, PidGains};

use super::run::{driver_steps, SimError, Simulation};
use crate::vehicle::hull::Ground;
use crate::vehicle::model::Vehicle;

/// Why the speed loop could not be measured.
#[derive(Debug, thiserror::Error)]
pub enum RelayError {
    /// The simulation ended early.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// No sustained oscillation appeared.
    #[error(
        "the speed loop would not oscillate under relay feedback at {speed_kph} km/h: \
         the speed is probably above what the vehicle reaches"
    )]
    NoOscillation {
        /// The set speed, km/h.
        speed_kph: f64,
    },
}

/// Relay amplitude in throttle: large enough to give a clear oscillation, small enough to stay on
/// the command schedule's smooth part.
pub(crate) const RELAY_AMPLITUDE: f64 = 0.03;
/// PI gains (throttle per m/s, per m) used only to settle before the relay starts: slow and safe,
/// the relay measures the real loop afterwards.
const SETTLE_GAINS: PidGains = PidGains {
    kp: 0.2,
    ki: 0.02,
    kd: 0.0,
};
/// Settling time before the relay, s.
pub(crate) const SETTLE_S: f64 = 40.0;
/// Relay cycles ignored while the oscillation builds up, then cycles measured.
pub(crate) const WARMUP_CYCLES: usize = 2;
/// Relay cycles averaged.
pub(crate) const MEASURED_CYCLES: usize = 3;
/// Longest relay run, s.
const RELAY_TIMEOUT_S: f64 = 120.0;

/// The measured ultimate gain (throttle per m/s) and period (s).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct UltimateGain {
    /// Ultimate gain, throttle per m/s.
    pub ku: f64,
    /// Ultimate period, s (of the test that gave `ku`; sets the derivative time).
    pub tu: f64,
    /// Longest ultimate period of the relay tests behind this value, s (sets the integral time;
    /// equals `tu` for a single test).
    pub tu_slowest: f64,
    /// Throttle that holds the speed (the relay bias).
    pub bias_throttle: f64,
}

/// Runs the relay experiment at `speed_mps` on `ground`. `None` if no sustained oscillation
/// appeared (the speed never crossed the set point often enough).
pub fn relay_speed_loop(
    vehicle: &Vehicle,
    ground: Ground,
    speed_mps: f64,
    dt_s: f64,
) -> Result<Option<UltimateGain>, SimError> {
    let mut sim = Simulation::new(vehicle, dt_s);
    let mut throttle_avg = 0.0;
    let mut n_avg = 0usize;
    let mut pid = Pid::new(SETTLE_GAINS, 0.0, 1.0);
    let every = driver_steps(dt_s);
    let mut k = 0usize;
    let mut c = Controls::default();
    while sim.state.t < SETTLE_S {
        if k.is_multiple_of(every) {
            let v = sim.observation(None).speed_mps;
            c.throttle = pid.update(speed_mps, v, every as f64 * dt_s);
        }
        k += 1;
        sim.step(c, ground)?;
        if sim.state.t > 0.75 * SETTLE_S {
            throttle_avg += c.throttle;
            n_avg += 1;
        }
    }
    let u0 = if n_avg > 0 {
        throttle_avg / n_avg as f64
    } else {
        0.0
    };
    let t0 = sim.state.t;
    let mut last_sign = 0.0;
    let mut relay = 1.0;
    let mut crossings: Vec<f64> = Vec::new();
    let (mut vmin, mut vmax) = (f64::INFINITY, f64::NEG_INFINITY);
    while sim.state.t - t0 < RELAY_TIMEOUT_S {
        let v = sim.observation(None).speed_mps;
        let e = speed_mps - v;
        let sign = if e >= 0.0 { 1.0 } else { -1.0 };
        if k.is_multiple_of(every) {
            relay = sign;
        }
        if sign > 0.0 && last_sign < 0.0 {
            crossings.push(sim.state.t);
        }
        last_sign = sign;
        if crossings.len() > WARMUP_CYCLES {
            vmin = vmin.min(v);
            vmax = vmax.max(v);
        }
        if crossings.len() > WARMUP_CYCLES + MEASURED_CYCLES {
            break;
        }
        if k.is_multiple_of(every) {
            c.throttle = (u0 + relay * RELAY_AMPLITUDE).clamp(0.0, 1.0);
        }
        k += 1;
        sim.step(c, ground)?;
    }
    if crossings.len() <= WARMUP_CYCLES + MEASURED_CYCLES
        || vmax.partial_cmp(&vmin) != Some(std::cmp::Ordering::Greater)
    {
        return Ok(None);
    }
    let k = crossings.len();
    let tu = (crossings[k - 1] - crossings[WARMUP_CYCLES]) / (k - 1 - WARMUP_CYCLES) as f64;
    let a = 0.5 * (vmax - vmin);
    Ok(Some(UltimateGain {
        ku: 4.0 * RELAY_AMPLITUDE / (std::f64::consts::PI * a),
        tu,
        tu_slowest: tu,
        bias_throttle: u0,
    }))
}

/// The speed loop's ultimate gain and period: `given` when the caller has them, otherwise
/// measured by [`relay_speed_loop`] at `speed_kph`. No oscillation means the speed is out of reach.
pub fn speed_loop_gains(
    vehicle: &Vehicle,
    ground: Ground,
    speed_kph: f64,
    dt_s: f64,
    given: Option<UltimateGain>,
) -> Result<UltimateGain, RelayError> {
    if let Some(ug) = given {
        return Ok(ug);
    }
    relay_speed_loop(vehicle, ground, crate::units::kph_to_mps(speed_kph), dt_s)?
        .ok_or(RelayError::NoOscillation { speed_kph })
}

/// Integration step of the relay tests, s: the step the driver file's gain schedule was measured
/// at (`tracksim tune`), kept when laps take a longer step ([`crate::sim::lap::LAP_STEP_S`]) so
/// a tuned schedule is reproduced bit for bit.
pub const RELAY_STEP_S: f64 = 2e-3;

/// Grades (fractions) of the relay tests behind one schedule entry: level and climbs up to 6 %,
/// covering the Munson stand-in's -1.4 ... +1.7 % and its 4.7 % hill (courses/munson.toml) and
/// the calibrated course's grades (x3.58, courses/munson.toml: most climbs within 6 %). With
/// only 0/+1/+2 % the calibrated vehicle's gains at 35-40 km/h came from a level-road regime and
/// the lap oscillated on the calibrated climbs (±2 km/h at 35 km/h).
pub const TUNE_GRADES: [f64; 5] = [0.0, 0.01, 0.02, 0.04, 0.06];

/// The speed loop's ultimate gain at `speed_kph` for a lap: the relay test on each of
/// [`TUNE_GRADES`] (default surface), keeping the smallest `Ku` (the least gain margin) with its
/// `Tu` (for the derivative time), and the longest `Tu` of all as `tu_slowest` (the slowest mode,
/// for the integral time: an integral time from a fast test, 0.4 s at 35-40 km/h on the
/// calibrated vehicle, wound the throttle from 0 to 1 and back every ~7 s on a calibrated climb,
/// where the engine must spin up 900 rpm before power follows; taking the longest `Tu` for the
/// derivative time as well tripled the throttle chatter at 50 km/h, +8 % fuel). Why the smallest
/// `Ku`: the loop's plant changes regime where the ratio reaches the top of range 3 (the
/// engine leaves its command schedule and the governor droop sets its torque). On level ground at
/// 30 km/h the relay sees only that regime (Ku 7.4, Tu 0.53 s); a lap also climbs, where the
/// ratio loop is active and the ultimate gain is 4x lower (Ku 1.8 at +1 %), so gains from the level
/// test alone drove a limit cycle (engine 1300-2000 rpm, brake on 19 % of steps, +20 % fuel on
/// Munson). A grade where the speed cannot be held (no oscillation) is skipped; level must work.
pub fn robust_speed_loop_gains(
    vehicle: &Vehicle,
    surface: crate::vehicle::hull::surface::Surface,
    speed_kph: f64,
    dt_s: f64,
) -> Result<UltimateGain, RelayError> {
    let at = |g: f64| Ground {
        grade: crate::vehicle::hull::resistance::Grade::from_fraction(g),
        surface,
    };
    let mut best = speed_loop_gains(vehicle, at(TUNE_GRADES[0]), speed_kph, dt_s, None)?;
    let mut tu_max = best.tu;
    for &g in &TUNE_GRADES[1..] {
        let mps = crate::units::kph_to_mps(speed_kph);
        if let Some(ug) = relay_speed_loop(vehicle, at(g), mps, dt_s)? {
            tu_max = tu_max.max(ug.tu);
            if ug.ku < best.ku {
                best = ug;
            }
        }
    }
    best.tu_slowest = tu_max;
    Ok(best)
}
