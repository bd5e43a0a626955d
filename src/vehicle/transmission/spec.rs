//! The transmission topology as data: gear sets, HSUs, gear trains, connections, clutches, brakes,
//! the engagement table per range, losses and control limits (the `[transmission]` table of a
//! vehicle file). Nothing about the HMPT500-3 is hard-wired in code; this file only describes the
//! vocabulary and checks it.

use serde::Deserialize;

use crate::validate::{Checker, SpecError};

/// Which kind of planetary gear set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlanetaryKind {
    /// Sun, one planet row, ring: Willis `(w_s - w_c)/(w_r - w_c) = -N_r/N_s`.
    Simple,
    /// Sun, two meshing planet rows, ring: Willis `(w_s - w_c)/(w_r - w_c) = +N_r/N_s`
    /// (the source paper's eq. 1-3; with `N_r = 2 N_s` the ring is the exact average of sun and
    /// carrier).
    DoublePinion,
}

/// One planetary gear set with members `<name>.sun`, `<name>.carrier`, `<name>.ring`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanetarySpec {
    /// Set name, e.g. `"L"`; its members are `L.sun`, `L.carrier`, `L.ring`.
    pub name: String,
    /// Simple or double-pinion.
    pub kind: PlanetaryKind,
    /// Sun tooth count (positive integer).
    pub sun_teeth: Option<i64>,
    /// Ring tooth count (positive integer, larger than the sun's).
    pub ring_teeth: Option<i64>,
    /// Basic (fixed-carrier) mesh efficiency of the set, applied to its rolling power.
    pub mesh_efficiency: f64,
}

/// A fixed gear train from one member to another: `w_to = ratio * w_from`, where
/// `ratio = prod(driver/driven)` over its meshes, negated when `reverse` is set.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearSpec {
    /// Train name, for errors and loss reports.
    pub name: String,
    /// Driving member (or the input node).
    pub from: String,
    /// Driven member.
    pub to: String,
    /// Meshes in series as `[driver_teeth, driven_teeth]` pairs (a compound train has several).
    pub teeth: Vec<[i64; 2]>,
    /// True when the train reverses the direction of rotation (an odd number of external
    /// meshes without an idler).
    #[serde(default)]
    pub reverse: bool,
    /// Efficiency of the whole train, applied to the power it carries.
    pub efficiency: f64,
}

/// A permanent rigid connection of two members (one shaft).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConnectionSpec {
    /// First member.
    pub a: String,
    /// Second member.
    pub b: String,
}

/// A clutch: when engaged, it ties member `a` to member `b`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClutchSpec {
    /// Clutch name used in the engagement table.
    pub name: String,
    /// First member.
    pub a: String,
    /// Second member.
    pub b: String,
}

/// A brake: when engaged, it holds a member at rest against the housing.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BrakeSpec {
    /// Brake name used in the engagement table.
    pub name: String,
    /// Member held.
    pub member: String,
}

/// A hydrostatic unit: a variable pump driving a fixed motor, members `<name>.pump` and
/// `<name>.motor`. Kinematics: `w_motor = stroke * w_pump` (pump displacement at full stroke equals
/// the motor displacement).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HsuSpec {
    /// Unit name, e.g. `"HL"`.
    pub name: String,
    /// Motor displacement (= pump displacement at unit stroke), cm^3/rev.
    pub displacement_cc: f64,
    /// Largest stroke magnitude the pump swashplate reaches (propulsion uses up to 1).
    pub max_stroke: f64,
    /// Largest working pressure difference, bar.
    pub max_pressure_bar: f64,
    /// Rated pressure used for the loss coefficients, bar.
    pub rated_pressure_bar: f64,
    /// Rated shaft speed used for the loss coefficients, rpm.
    pub rated_speed_rpm: f64,
    /// Leakage flow (pump and motor together) at rated pressure, as a fraction of the full-stroke
    /// flow at rated speed. Leakage is laminar: proportional to pressure.
    pub leakage_fraction_at_rated: f64,
    /// Torque loss at each shaft proportional to pressure, as a fraction of the ideal torque.
    pub torque_loss_fraction: f64,
    /// Viscous drag torque at each shaft at rated speed, N·m (proportional to speed).
    pub drag_torque_at_rated_nm: f64,
}

/// One range of the engagement table.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RangeSpec {
    /// Range name, e.g. `"1"`.
    pub name: String,
    /// Clutches and brakes applied in this range.
    pub engaged: Vec<String>,
    /// Mean HSU stroke at the low-speed end of the range.
    pub stroke_start: f64,
    /// Mean HSU stroke at the high-speed end of the range.
    pub stroke_end: f64,
    /// True for a forward range (the forward ranges are listed in order of speed).
    #[serde(default = "default_true")]
    pub forward: bool,
}

fn default_true() -> bool {
    true
}

/// A left/right pair of names.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SidePair {
    /// Left side.
    pub left: String,
    /// Right side.
    pub right: String,
}

/// Losses outside the gear sets and HSUs.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LossSpec {
    /// Spin, churning, charge-pump and control losses at rated input speed, kW
    /// (scaled with the square of input speed).
    pub spin_loss_at_rated_kw: f64,
    /// Input speed at which `spin_loss_at_rated_kw` applies, rpm.
    pub spin_rated_speed_rpm: f64,
    /// Efficiency of each final drive.
    pub final_drive_efficiency: f64,
}

/// Control limits the transmission controller respects.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControlSpec {
    /// Largest rate of change of each HSU stroke, 1/s.
    pub stroke_rate_per_s: f64,
    /// Differential stroke at full yoke while moving.
    pub yoke_full_stroke: f64,
    /// Differential stroke at full yoke in pivot (vehicle at rest, neutral).
    pub pivot_full_stroke: f64,
    /// Shift hysteresis: the ratio demand must pass a synchronous point by this fraction of the
    /// synchronous ratio before the range changes.
    pub shift_hysteresis: f64,
    /// In the hydrostatic range, the yoke's full-scale differential stroke blends from
    /// `pivot_full_stroke` at zero mean stroke to `yoke_full_stroke` at this mean stroke.
    pub pivot_blend_stroke: f64,
    /// Time constant of the ratio loop that holds the engine on its command schedule, s: the
    /// relative ratio rate is the relative engine-speed error divided by this.
    pub ratio_time_constant_s: f64,
    /// Ratio offset that lets the ratio loop start from rest (sprocket/engine speed ratio).
    pub ratio_start_bias: f64,
    /// Time constant of the stroke servos, s.
    pub stroke_servo_time_constant_s: f64,
    /// Engine speed the controller holds at full yoke (scaled linearly with yoke, never below the
    /// throttle's schedule), rpm: hydrostatic steering authority is proportional to pump speed.
    pub steer_boost_full_yoke_rpm: f64,
}

/// The whole transmission description.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TransmissionSpec {
    /// A free-text description of where the topology comes from.
    pub source: String,
    /// Name of the input node (the engine side of the input shaft).
    pub input: String,
    /// Output members feeding the left and right final drives.
    pub outputs: SidePair,
    /// HSUs that drive the left and right sides.
    pub hsus: SidePair,
    /// Final drive reduction, output member speed / sprocket speed.
    pub final_drive_ratio: f64,
    /// Planetary gear sets.
    #[serde(default)]
    pub planetary: Vec<PlanetarySpec>,
    /// Hydrostatic units.
    #[serde(default)]
    pub hsu: Vec<HsuSpec>,
    /// Fixed gear trains.
    #[serde(default)]
    pub gear: Vec<GearSpec>,
    /// Permanent connections.
    #[serde(default)]
    pub connection: Vec<ConnectionSpec>,
    /// Clutches.
    #[serde(default)]
    pub clutch: Vec<ClutchSpec>,
    /// Brakes.
    #[serde(default)]
    pub brake: Vec<BrakeSpec>,
    /// Ranges, forward ones in order of speed.
    pub range: Vec<RangeSpec>,
    /// Losses.
    pub losses: LossSpec,
    /// Controller limits.
    pub control: ControlSpec,
}

impl PlanetarySpec {
    /// The checked tooth counts `(sun, ring)`.
    pub fn teeth(&self, c: &Checker) -> Result<(i64, i64), SpecError> {
        let sun = positive_teeth(c, "sun_teeth", self.sun_teeth)?;
        let ring = positive_teeth(c, "ring_teeth", self.ring_teeth)?;
        if ring <= sun {
            return Err(c.error(
                "ring_teeth",
                format!("must exceed sun_teeth ({sun}) for a planetary set, found {ring}"),
            ));
        }
        if self.kind == PlanetaryKind::Simple && (ring - sun) % 2 != 0 {
            return Err(c.error(
                "ring_teeth",
                format!(
                    "ring ({ring}) minus sun ({sun}) teeth must be even so the planets have a whole \
                     number of teeth"
                ),
            ));
        }
        Ok((sun, ring))
    }
}

fn positive_teeth(c: &Checker, key: &str, v: Option<i64>) -> Result<i64, SpecError> {
    match v {
        None => Err(c.error(key, "missing: a positive whole tooth count is required")),
        Some(n) if n <= 0 => {
            Err(c.error(key, format!("must be a positive tooth count, found {n}")))
        }
        Some(n) => Ok(n),
    }
}

impl GearSpec {
    /// The signed overall ratio `w_to / w_from` after checking every tooth count.
    pub fn ratio(&self, c: &Checker) -> Result<f64, SpecError> {
        if self.teeth.is_empty() {
            return Err(c.error("teeth", "needs at least one [driver, driven] mesh"));
        }
        let mut r = 1.0;
        for (i, [a, b]) in self.teeth.iter().enumerate() {
            if *a <= 0 || *b <= 0 {
                return Err(c.error(
                    &format!("teeth[{i}]"),
                    format!("tooth counts must be positive, found [{a}, {b}]"),
                ));
            }
            r *= *a as f64 / *b as f64;
        }
        Ok(if self.reverse { -r } else { r })
    }
}

impl TransmissionSpec {
    /// Checks every scalar value; topology (member names, ranks) is checked when the network is
    /// built.
    pub fn validate_values(&self, c: &Checker) -> Result<(), SpecError> {
        c.positive("final_drive_ratio", self.final_drive_ratio)?;
        for (i, p) in self.planetary.iter().enumerate() {
            let pc = c.sub(&format!("planetary[{i}]"));
            p.teeth(&pc)?;
            pc.in_range("mesh_efficiency", p.mesh_efficiency, 0.5, 1.0)?;
        }
        for (i, g) in self.gear.iter().enumerate() {
            let gc = c.sub(&format!("gear[{i}]"));
            g.ratio(&gc)?;
            gc.in_range("efficiency", g.efficiency, 0.5, 1.0)?;
        }
        for (i, h) in self.hsu.iter().enumerate() {
            let hc = c.sub(&format!("hsu[{i}]"));
            hc.positive("displacement_cc", h.displacement_cc)?;
            hc.in_range("max_stroke", h.max_stroke, 1.0, 2.0)?;
            hc.positive("max_pressure_bar", h.max_pressure_bar)?;
            hc.positive("rated_pressure_bar", h.rated_pressure_bar)?;
            hc.positive("rated_speed_rpm", h.rated_speed_rpm)?;
            hc.in_range(
                "leakage_fraction_at_rated",
                h.leakage_fraction_at_rated,
                0.0,
                0.5,
            )?;
            hc.in_range("torque_loss_fraction", h.torque_loss_fraction, 0.0, 0.5)?;
            hc.non_negative("drag_torque_at_rated_nm", h.drag_torque_at_rated_nm)?;
        }
        if self.range.is_empty() {
            return Err(c.error("range", "needs at least one range"));
        }
        for (i, r) in self.range.iter().enumerate() {
            let rc = c.sub(&format!("range[{i}]"));
            rc.in_range("stroke_start", r.stroke_start, -1.0, 1.0)?;
            rc.in_range("stroke_end", r.stroke_end, -1.0, 1.0)?;
            if r.stroke_start == r.stroke_end {
                return Err(rc.error("stroke_end", "must differ from stroke_start"));
            }
        }
        let lc = c.sub("losses");
        lc.non_negative("spin_loss_at_rated_kw", self.losses.spin_loss_at_rated_kw)?;
        lc.positive("spin_rated_speed_rpm", self.losses.spin_rated_speed_rpm)?;
        lc.in_range(
            "final_drive_efficiency",
            self.losses.final_drive_efficiency,
            0.5,
            1.0,
        )?;
        let cc = c.sub("control");
        cc.positive("stroke_rate_per_s", self.control.stroke_rate_per_s)?;
        cc.in_range("yoke_full_stroke", self.control.yoke_full_stroke, 0.0, 2.0)?;
        cc.in_range(
            "pivot_full_stroke",
            self.control.pivot_full_stroke,
            0.0,
            2.0,
        )?;
        cc.in_range("shift_hysteresis", self.control.shift_hysteresis, 0.0, 0.2)?;
        cc.in_range(
            "pivot_blend_stroke",
            self.control.pivot_blend_stroke,
            1e-3,
            1.0,
        )?;
        Ok(())
    }
}
