//! Modified Merritt skid steering: effective-tread kinematics, the forward shift of the centre of
//! rotation, the turning-resistance moment, load transfer, sprocket forces and adhesion.
//!
//! Sources (docs/sources.md): the source paper's eq. 6–8 [@paper-eq6] [@paper-eq7] [@paper-eq8];
//! the shifted centre and load transfer [@wong-shifted-centre], the equivalence with Wong's form
//! [@drv-k0-equivalence] and the negative moment [@drv-moment-clamp]; β [@drv-coulomb-beta]; K1
//! [@drv-k1-normalised]; sprocket forces [@wong-sprocket-forces] and steering power
//! [@drv-regen-steer-power]; worked numbers [@drv-worked-turns].
//!
//! # Equations
//!
//! λ = L/W (contact length over tread); `N = m·g·cos θ` the normal load; `V`, `Ω` the hull's
//! forward speed and yaw rate (positive counter-clockwise, i.e. turning left when moving
//! forward); turn radius `R = |V|/|Ω|` (0 in a pivot, ∞ running straight); lateral acceleration
//! `a_y = |V·Ω| = V²/R`; `f = C_RR/100`.
//!
//! * eq. 6, effective tread: `R = ((W + βL)/2)·(S_o + S_i)/(S_o − S_i)`, i.e. belt speeds
//!   `S_l,r = V ∓ Ω·B_eff/2` with `B_eff = W + β(λ)·L`; `β(λ)` a polynomial (the Coulomb fit [@drv-coulomb-beta]
//!   `−0.075 + 0.241λ + 0.026λ²`).
//! * `K0(λ)` a polynomial (`λ/2` makes eq. 8 Wong's `μ·G·L/4` at K1 = 1 [@drv-k0-equivalence]; the
//!   Coulomb-reduced `0.557λ − 0.094λ²`). `K1(R) = 1/(a + b·R/W)` (the radius fit quoted by Wong
//!   [@wong-k1-law], normalised [@drv-k1-normalised], `a = 0.925, b = 0.15`, 1 at R = W/2), optionally floored.
//! * eq. 7, forward shift of the centre of rotation: `dY = L·a_y/(2·g·cos θ·μ)` (eq. 7 with
//!   `g cos θ` for the normal load on a grade), clamped at `0.99·L/2`; clamping means
//!   `a_y ≥ μ·g·cos θ`: the whole footprint slides outward (`lateral_skid`).
//! * eq. 8, paper form: `M = N·μ·{K0·K1·W/2 + dY²/L} + m·a_y·{f·H_cg − dY}`.
//! * consistent form ([@drv-moment-clamp]): `M = K1·μ·N·K0·(W/2)·(1 − (2dY/L)²) + f·H_cg·m·a_y`.
//!   Both agree exactly when K1 = 1 and K0 = L/(2W) (tested).
//! * Longitudinal resistance of the shifted centre ([@wong-shifted-centre]): `m·a_y·dY/R = m·Ω²·dY`.
//! * Load transfer: `N_l,r = N/2 ∓ m·a_lat·H_cg/W`, `a_lat = V·Ω` (positive to the left).
//! * Sprocket forces: `F_l,r = R_x/2 ∓ M_z/W` where `M_z` is the yaw moment the tracks must
//!   apply (steady turn: the turning resistance; `F_o,i = R_x/2 ± M/W` [@wong-sprocket-forces]); the lever is
//!   the true tread W. Adhesion: `|F| ≤ μ_adh·N` per track.
//! * Steering power `M·|Ω|` (regenerative steer, [@drv-regen-steer-power]).
//!
//! # The paper form's negative moment ([@drv-moment-clamp])
//!
//! In eq. 8 K1 multiplies only the first term while `−m·a_y·dY` is not reduced, so at large R
//! and moderate `a_y` the paper form goes negative (−0.7 kN·m at R = 60 m, −21 kN·m at 100 m for
//! the defaults at 0.3 g): a turning resistance that drives the turn, which is not physical.
//! [`TurnResistance`] reports the raw value and the value used, clamped at ≥ 0, with
//! `paper_negative_clamped` set. The consistent form stays ≥ 0 whenever dY < L/2.
//!
//! # Straight running and standstill
//!
//! Without a K1 floor, `K1 ≈ W/(b·R) = W·|Ω|/(b·|V|)` at large R, so every term of M vanishes
//! linearly (or faster) in |Ω| at fixed V > 0: the moment goes smoothly to zero at straight
//! running and its signed value is continuous through Ω = 0. A floor ([@est-k1-floor]: 0.10 as an
//! estimate guard for R > ~150 m) keeps a finite moment as Ω → 0 and so puts a step at straight
//! running; it is off by default. At standstill (V = 0) the pivot moment
//! `N·μ·K0·K1(0)·W/2` is Coulomb friction and would flip sign with Ω. The signed moment is
//! therefore multiplied by `min(1, max(|Ω|·W/2, |V|)/v_s)`, a regularised Coulomb law over the
//! track sliding speed scale `v_s` (`standstill_slip_speed_mps`): exact wherever the track ends
//! slide faster than `v_s`, continuous everywhere.

use serde::Deserialize;

use crate::units::G;
use crate::validate::{Checker, SpecError};

/// The forward shift dY is clamped at this fraction of L/2 ([@drv-dy-limit]: `dY ≤ 0.99·L/2`): beyond
/// L/2 the footprint slides bodily; the margin keeps `1 − (2dY/L)²` away from zero.
pub const DY_MAX_FRACTION_OF_HALF_LENGTH: f64 = 0.99;

/// Which form of the turning-resistance moment to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MomentForm {
    /// The source paper's eq. 8 verbatim, clamped at ≥ 0.
    Paper,
    /// K1 applied to the whole sliding term ([@drv-moment-clamp]).
    Consistent,
}

/// `[steering]`: the modified Merritt steering spec.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SteeringSpec {
    /// Tread W (track centre distance), m.
    pub tread_m: f64,
    /// Track length on the ground L, m.
    pub contact_length_m: f64,
    /// Centre-of-gravity height H_cg, m.
    pub cg_height_m: f64,
    /// β(λ) polynomial coefficients, constant term first.
    pub beta_poly: Vec<f64>,
    /// K0(λ) polynomial coefficients, constant term first.
    pub k0_poly: Vec<f64>,
    /// `a` in `K1 = 1/(a + b·R/W)`.
    pub k1_offset: f64,
    /// `b` in `K1 = 1/(a + b·R/W)`.
    pub k1_slope: f64,
    /// Optional lower bound on K1 (absent: no floor).
    pub k1_floor: Option<f64>,
    /// `"paper"` or `"consistent"`.
    pub moment_form: MomentForm,
    /// Track sliding speed over which the standstill (pivot) Coulomb moment is regularised, m/s.
    pub standstill_slip_speed_mps: f64,
}

/// `c0 + c1·x + c2·x² + …` by Horner's rule.
fn poly(coeffs: &[f64], x: f64) -> f64 {
    coeffs.iter().rev().fold(0.0, |acc, c| acc * x + c)
}

impl SteeringSpec {
    /// Checks every value; `c` is the checker of the `[steering]` table.
    pub fn validate(&self, c: &Checker) -> Result<(), SpecError> {
        c.positive("tread_m", self.tread_m)?;
        c.positive("contact_length_m", self.contact_length_m)?;
        c.positive("cg_height_m", self.cg_height_m)?;
        let lambda = self.contact_length_m / self.tread_m;
        for (key, p) in [("beta_poly", &self.beta_poly), ("k0_poly", &self.k0_poly)] {
            if p.is_empty() || p.iter().any(|v| !v.is_finite()) {
                return Err(c.error(key, "must be a non-empty list of finite coefficients"));
            }
        }
        let beta = poly(&self.beta_poly, lambda);
        let b_eff = self.tread_m + beta * self.contact_length_m;
        if b_eff <= 0.0 {
            return Err(c.error(
                "beta_poly",
                format!("β(L/W = {lambda:.3}) = {beta:.3} makes the effective tread W + βL = {b_eff:.3} m, which must be > 0"),
            ));
        }
        let k0 = poly(&self.k0_poly, lambda);
        if k0 <= 0.0 {
            return Err(c.error(
                "k0_poly",
                format!("K0(L/W = {lambda:.3}) = {k0:.3} must be > 0"),
            ));
        }
        c.positive("k1_offset", self.k1_offset)?;
        c.non_negative("k1_slope", self.k1_slope)?;
        if let Some(floor) = self.k1_floor {
            c.in_range("k1_floor", floor, 0.0, 1.0 / self.k1_offset)?;
        }
        c.positive("standstill_slip_speed_mps", self.standstill_slip_speed_mps)?;
        Ok(())
    }
}

/// The inputs of one turning-resistance evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurnInput {
    /// Vehicle mass, kg.
    pub mass_kg: f64,
    /// cos θ of the grade (1 on level ground).
    pub cos_grade: f64,
    /// Lateral-resistance coefficient μ of the surface.
    pub mu: f64,
    /// Rolling-resistance coefficient C_RR at this speed, percent.
    pub c_rr_pct: f64,
    /// Forward speed V, m/s (signed).
    pub speed_mps: f64,
    /// Yaw rate Ω, rad/s, positive counter-clockwise.
    pub yaw_rate_radps: f64,
}

impl TurnInput {
    /// A steady left turn of radius `radius_m > 0` at speed `speed_mps`: `Ω = V/R`. (For a
    /// pivot set `speed_mps = 0` and the yaw rate directly.)
    pub fn steady(mass_kg: f64, cos_grade: f64, mu: f64, c_rr_pct: f64, v: f64, r: f64) -> Self {
        Self {
            mass_kg,
            cos_grade,
            mu,
            c_rr_pct,
            speed_mps: v,
            yaw_rate_radps: v / r,
        }
    }
}

/// Everything one turning-resistance evaluation gives.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TurnResistance {
    /// Turn radius `|V|/|Ω|`, m: 0 in a pivot, infinite running straight.
    pub radius_m: f64,
    /// Lateral acceleration `V·Ω`, m/s², positive to the left.
    pub lateral_accel_mps2: f64,
    /// K1 at this radius.
    pub k1: f64,
    /// Forward shift of the centre of rotation (eq. 7, after the clamp), m.
    pub dy_m: f64,
    /// dY was clamped: `a_y ≥ μ·g·cos θ`, the footprint slides outward.
    pub lateral_skid: bool,
    /// The chosen form's moment before the ≥ 0 clamp, N·m (a magnitude: it opposes |Ω|).
    pub moment_raw_nm: f64,
    /// The moment magnitude used, `max(moment_raw_nm, 0)`, N·m.
    pub moment_nm: f64,
    /// The paper form went negative and was clamped to zero.
    pub paper_negative_clamped: bool,
    /// Signed turning-resistance moment on the hull about +z, N·m: opposes Ω, regularised at
    /// standstill (see the module docs).
    pub yaw_moment_nm: f64,
    /// Longitudinal resistance from the shifted centre `m·Ω²·dY`, N (opposes the motion).
    pub longitudinal_drag_n: f64,
    /// Normal load on the left track, N.
    pub normal_left_n: f64,
    /// Normal load on the right track, N.
    pub normal_right_n: f64,
    /// Power the turning resistance absorbs `−yaw_moment·Ω`, W (≥ 0).
    pub steer_power_w: f64,
}

/// Longitudinal sprocket (track) forces, N, positive forward.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SprocketForces {
    /// Left track.
    pub left_n: f64,
    /// Right track.
    pub right_n: f64,
}

/// The adhesion check per track: margin `μ_adh·N − |F|`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Adhesion {
    /// Left margin, N (negative: more force than the ground can take).
    pub margin_left_n: f64,
    /// Right margin, N.
    pub margin_right_n: f64,
    /// Left track force exceeds adhesion.
    pub left_exceeded: bool,
    /// Right track force exceeds adhesion.
    pub right_exceeded: bool,
}

/// The runtime steering model with β, K0 and B_eff precomputed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Steering {
    tread_m: f64,
    length_m: f64,
    cg_height_m: f64,
    beta: f64,
    b_eff_m: f64,
    k0: f64,
    k1_offset: f64,
    k1_slope_per_m: f64,
    k1_floor: f64,
    form: MomentForm,
    slip_speed_mps: f64,
}

impl Steering {
    /// Validates `spec` (errors named under `c`, the `[steering]` checker) and builds the model.
    pub fn from_spec(spec: &SteeringSpec, c: &Checker) -> Result<Self, SpecError> {
        spec.validate(c)?;
        let lambda = spec.contact_length_m / spec.tread_m;
        let beta = poly(&spec.beta_poly, lambda);
        Ok(Self {
            tread_m: spec.tread_m,
            length_m: spec.contact_length_m,
            cg_height_m: spec.cg_height_m,
            beta,
            b_eff_m: spec.tread_m + beta * spec.contact_length_m,
            k0: poly(&spec.k0_poly, lambda),
            k1_offset: spec.k1_offset,
            k1_slope_per_m: spec.k1_slope / spec.tread_m,
            k1_floor: spec.k1_floor.unwrap_or(0.0),
            form: spec.moment_form,
            slip_speed_mps: spec.standstill_slip_speed_mps,
        })
    }

    /// Tread W, m.
    pub fn tread_m(&self) -> f64 {
        self.tread_m
    }
    /// Contact length L, m.
    pub fn contact_length_m(&self) -> f64 {
        self.length_m
    }
    /// β(L/W).
    pub fn beta(&self) -> f64 {
        self.beta
    }
    /// K0(L/W).
    pub fn k0(&self) -> f64 {
        self.k0
    }
    /// Effective tread `B_eff = W + β·L`, m.
    pub fn effective_tread_m(&self) -> f64 {
        self.b_eff_m
    }
    /// The moment form in use.
    pub fn moment_form(&self) -> MomentForm {
        self.form
    }

    /// `K1(R) = max(1/(a + b·R/W), floor)`; 0 (or the floor) at R = ∞.
    #[inline]
    pub fn k1(&self, radius_m: f64) -> f64 {
        let k1 = if radius_m.is_finite() {
            1.0 / (self.k1_offset + self.k1_slope_per_m * radius_m.max(0.0))
        } else {
            0.0
        };
        k1.max(self.k1_floor)
    }

    /// eq. 6: turn radius from the outer and inner belt speeds,
    /// `((W + βL)/2)·(S_o + S_i)/(S_o − S_i)`, m; infinite when they are equal.
    #[inline]
    pub fn turn_radius_m(&self, s_outer_mps: f64, s_inner_mps: f64) -> f64 {
        let d = s_outer_mps - s_inner_mps;
        if d == 0.0 {
            f64::INFINITY
        } else {
            0.5 * self.b_eff_m * (s_outer_mps + s_inner_mps) / d
        }
    }

    /// Hull yaw rate from the belt speeds, `Ω = (S_r − S_l)/B_eff`, rad/s (the inverse of
    /// eq. 6).
    #[inline]
    pub fn yaw_rate_radps(&self, v_left_mps: f64, v_right_mps: f64) -> f64 {
        (v_right_mps - v_left_mps) / self.b_eff_m
    }

    /// Hull speed from the belt speeds (the Merritt slips cancel): `(S_l + S_r)/2`, m/s.
    #[inline]
    pub fn speed_mps(v_left_mps: f64, v_right_mps: f64) -> f64 {
        0.5 * (v_left_mps + v_right_mps)
    }

    /// Belt speeds `(S_l, S_r) = (V − Ω·B_eff/2, V + Ω·B_eff/2)` for a hull speed and yaw rate.
    #[inline]
    pub fn belt_speeds_mps(&self, speed_mps: f64, yaw_rate_radps: f64) -> (f64, f64) {
        let half = 0.5 * yaw_rate_radps * self.b_eff_m;
        (speed_mps - half, speed_mps + half)
    }

    /// Pivot moment `N·μ·K0·K1(0)·W/2`, N·m (the R = 0 limit of eq. 8 at V = 0).
    #[inline]
    pub fn pivot_moment_nm(&self, mass_kg: f64, cos_grade: f64, mu: f64) -> f64 {
        mass_kg * G * cos_grade * mu * self.k0 * self.k1(0.0) * 0.5 * self.tread_m
    }

    /// The turning resistance for one state (see the module docs for every equation).
    #[inline(always)] // compiled into the AVX step (`Simulation::step`)
    pub fn turn(&self, i: &TurnInput) -> TurnResistance {
        let v = i.speed_mps.abs();
        let om = i.yaw_rate_radps.abs();
        let radius_m = if om > 0.0 { v / om } else { f64::INFINITY };
        let a_y = v * om;
        let normal_n = i.mass_kg * G * i.cos_grade;
        let k1 = self.k1(radius_m);

        let dy_raw = self.length_m * a_y / (2.0 * G * i.cos_grade * i.mu);
        let dy_max = DY_MAX_FRACTION_OF_HALF_LENGTH * 0.5 * self.length_m;
        let lateral_skid = dy_raw > dy_max;
        let dy = dy_raw.min(dy_max);

        let f = i.c_rr_pct / 100.0;
        let centrifugal_n = i.mass_kg * a_y;
        let half_w = 0.5 * self.tread_m;
        let moment_raw_nm = match self.form {
            MomentForm::Paper => {
                normal_n * i.mu * (self.k0 * k1 * half_w + dy * dy / self.length_m)
                    + centrifugal_n * (f * self.cg_height_m - dy)
            }
            MomentForm::Consistent => {
                let s = 2.0 * dy / self.length_m;
                k1 * i.mu * normal_n * self.k0 * half_w * (1.0 - s * s)
                    + f * self.cg_height_m * centrifugal_n
            }
        };
        let moment_nm = moment_raw_nm.max(0.0);
        let paper_negative_clamped = self.form == MomentForm::Paper && moment_raw_nm < 0.0;

        let slide = (om * half_w).max(v);
        let regularisation = (slide / self.slip_speed_mps).min(1.0);
        let yaw_moment_nm = if i.yaw_rate_radps > 0.0 {
            -moment_nm * regularisation
        } else if i.yaw_rate_radps < 0.0 {
            moment_nm * regularisation
        } else {
            0.0
        };

        let a_lat = i.speed_mps * i.yaw_rate_radps;
        let transfer_n = i.mass_kg * a_lat * self.cg_height_m / self.tread_m;
        TurnResistance {
            radius_m,
            lateral_accel_mps2: a_lat,
            k1,
            dy_m: dy,
            lateral_skid,
            moment_raw_nm,
            moment_nm,
            paper_negative_clamped,
            yaw_moment_nm,
            longitudinal_drag_n: i.mass_kg * om * om * dy,
            normal_left_n: 0.5 * normal_n - transfer_n,
            normal_right_n: 0.5 * normal_n + transfer_n,
            steer_power_w: -yaw_moment_nm * i.yaw_rate_radps,
        }
    }

    /// Track forces `F_l,r = R_x/2 ∓ M_z/W` that give the total longitudinal force `r_x_n` and
    /// the yaw moment `yaw_moment_nm` (about +z) the tracks must apply. For a steady turn
    /// `M_z = −TurnResistance::yaw_moment_nm`; in a transient add `I_z·dΩ/dt` ([@wong-sprocket-forces]).
    #[inline]
    pub fn sprocket_forces(&self, r_x_n: f64, yaw_moment_nm: f64) -> SprocketForces {
        let d = yaw_moment_nm / self.tread_m;
        SprocketForces {
            left_n: 0.5 * r_x_n - d,
            right_n: 0.5 * r_x_n + d,
        }
    }

    /// Steady-turn track forces (`F_o,i = R_x/2 ± M/W`, [@wong-sprocket-forces]): those that balance the
    /// turning resistance `t` while pushing `r_x_n` in total.
    #[inline]
    pub fn steady_sprocket_forces(&self, r_x_n: f64, t: &TurnResistance) -> SprocketForces {
        self.sprocket_forces(r_x_n, -t.yaw_moment_nm)
    }

    /// Adhesion check `|F| ≤ μ_adh·N` per track, with the normal loads of `t`.
    #[inline]
    pub fn adhesion(f: &SprocketForces, t: &TurnResistance, mu_adhesion: f64) -> Adhesion {
        let margin_left_n = mu_adhesion * t.normal_left_n - f.left_n.abs();
        let margin_right_n = mu_adhesion * t.normal_right_n - f.right_n.abs();
        Adhesion {
            margin_left_n,
            margin_right_n,
            left_exceeded: margin_left_n < 0.0,
            right_exceeded: margin_right_n < 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::parts_spec::PlantPartsSpec;

    /// [@drv-worked-turns] inputs: m = 30,100 kg (the hull's parameter), μ = 0.6, C_RR = 2.6 + 0.030·V_kmh.
    const MASS_KG: f64 = 30_100.0;
    const MU: f64 = 0.6;
    fn c_rr(v_mps: f64) -> f64 {
        2.6 + 0.030 * v_mps * 3.6
    }

    fn spec() -> SteeringSpec {
        PlantPartsSpec::embedded_default().unwrap().steering
    }

    fn model(form: MomentForm) -> Steering {
        let s = SteeringSpec {
            moment_form: form,
            ..spec()
        };
        Steering::from_spec(&s, &Checker::new("t").sub("steering")).unwrap()
    }

    fn steady(st: &Steering, v: f64, r: f64) -> TurnResistance {
        st.turn(&TurnInput::steady(MASS_KG, 1.0, MU, c_rr(v), v, r))
    }

    #[test]
    fn geometry_factors_match_the_closed_form() {
        // [@drv-coulomb-beta]: β(1.56) = 0.364, B_eff = 3.92 m; K0 = λ/2 = 0.78 [@est-k0].
        let st = model(MomentForm::Paper);
        assert!((st.beta() - 0.364).abs() < 0.0005, "{}", st.beta());
        assert!((st.effective_tread_m() - 3.92).abs() < 0.005);
        assert!((st.k0() - 0.78).abs() < 1e-12);
        // [@drv-k1-normalised], 3 decimals.
        for (r, k1) in [
            (0.0, 1.081),
            (1.25, 1.000),
            (5.0, 0.816),
            (10.0, 0.656),
            (20.0, 0.471),
            (30.0, 0.367),
            (45.0, 0.276),
            (60.0, 0.221),
            (100.0, 0.144),
        ] {
            assert!((st.k1(r) - k1).abs() < 0.0005, "R = {r}: {}", st.k1(r));
        }
        assert_eq!(st.k1(f64::INFINITY), 0.0);
    }

    #[test]
    fn eq6_and_its_inverse_agree() {
        let st = model(MomentForm::Paper);
        // [@drv-worked-turns]: inner track stopped → R = (W + βL)/2 = 1.96 m.
        assert!((st.turn_radius_m(2.0, 0.0) - 1.96).abs() < 0.005);
        assert_eq!(st.turn_radius_m(1.0, -1.0), 0.0); // pivot
        assert_eq!(st.turn_radius_m(3.0, 3.0), f64::INFINITY);
        let (v, om) = (7.0, 0.35);
        let (l, r) = st.belt_speeds_mps(v, om);
        assert!((Steering::speed_mps(l, r) - v).abs() < 1e-12);
        assert!((st.yaw_rate_radps(l, r) - om).abs() < 1e-12);
        // outer = right in a left turn; eq. 6 radius = V/Ω
        assert!((st.turn_radius_m(r, l) - v / om).abs() < 1e-9);
    }

    /// [@drv-worked-turns] rows: R, V, paper M, form (b) M (kN·m), F_o, F_i (kN), M·Ω (kW).
    const TABLE_1_8: [(f64, f64, f64, f64, f64, f64, f64); 8] = [
        (1.25, 1.50, 158.4, 158.4, 67.4, -59.3, 190.0),
        (10.0, 5.42, 73.6, 88.4, 40.1, -30.7, 47.9),
        (12.0, 5.94, 65.3, 82.2, 37.7, -28.1, 40.7),
        (20.0, 7.67, 41.8, 64.6, 30.9, -20.8, 24.8),
        (30.0, 9.40, 24.0, 51.4, 25.9, -15.2, 16.1),
        (45.0, 11.51, 8.5, 39.8, 21.6, -10.3, 10.2),
        (60.0, 13.29, -0.7, 32.9, 19.1, -7.2, 7.3),
        (100.0, 17.90, -21.0, 22.8, 15.8, -2.4, 4.1),
    ];

    /// The table is given to 0.1 kN·m (and its V to 0.01 m/s); allow one rounding step.
    const TABLE_TOL_K: f64 = 0.1;

    #[test]
    fn reproduces_table_1_8_both_forms() {
        let paper = model(MomentForm::Paper);
        let cons = model(MomentForm::Consistent);
        for (r, v, m_paper, m_cons, f_o, f_i, p_kw) in TABLE_1_8 {
            let tp = steady(&paper, v, r);
            let tc = steady(&cons, v, r);
            assert!(
                (tp.moment_raw_nm / 1e3 - m_paper).abs() <= TABLE_TOL_K,
                "R {r}: paper {}",
                tp.moment_raw_nm
            );
            assert!(
                (tc.moment_nm / 1e3 - m_cons).abs() <= TABLE_TOL_K,
                "R {r}: (b) {}",
                tc.moment_nm
            );
            // F_o,i = R_x/2 ± M/W with R_x the rolling resistance (table 1.8 leaves out drag)
            let r_x = c_rr(v) / 100.0 * MASS_KG * G;
            let f = cons.steady_sprocket_forces(r_x, &tc);
            assert!(
                (f.right_n / 1e3 - f_o).abs() <= TABLE_TOL_K,
                "R {r}: F_o {}",
                f.right_n
            );
            assert!(
                (f.left_n / 1e3 - f_i).abs() <= TABLE_TOL_K,
                "R {r}: F_i {}",
                f.left_n
            );
            let p = tc.steer_power_w / 1e3;
            assert!(
                (p - p_kw).abs() <= p_kw * 0.01 + TABLE_TOL_K,
                "R {r}: P {p}"
            );
            assert!((tc.steer_power_w - tc.moment_nm * v / r).abs() < 1e-6);
        }
    }

    #[test]
    fn paper_form_goes_negative_at_60_and_100_m_and_is_clamped() {
        let paper = model(MomentForm::Paper);
        for (r, v) in [(60.0, 13.29), (100.0, 17.90)] {
            let t = steady(&paper, v, r);
            assert!(t.moment_raw_nm < 0.0 && t.paper_negative_clamped, "R {r}");
            assert_eq!(t.moment_nm, 0.0);
            assert_eq!(t.yaw_moment_nm, 0.0);
            assert!(t.steer_power_w == 0.0);
            let c = steady(&model(MomentForm::Consistent), v, r);
            assert!(c.moment_nm > 0.0 && !c.paper_negative_clamped);
        }
        let t = steady(&paper, 5.42, 10.0);
        assert!(!t.paper_negative_clamped && t.moment_nm == t.moment_raw_nm);
    }

    #[test]
    fn forms_agree_at_k1_one_and_k0_l_over_2w() {
        // [@drv-k0-equivalence]: with K1 = 1 and K0 = L/(2W) the paper form is Wong's shifted-centre
        // moment plus the load-transfer term, i.e. the consistent form.
        let base = SteeringSpec {
            k1_offset: 1.0,
            k1_slope: 0.0,
            k0_poly: vec![0.0, 0.5],
            ..spec()
        };
        let c = Checker::new("t").sub("steering");
        let paper = Steering::from_spec(
            &SteeringSpec {
                moment_form: MomentForm::Paper,
                ..base.clone()
            },
            &c,
        )
        .unwrap();
        let cons = Steering::from_spec(
            &SteeringSpec {
                moment_form: MomentForm::Consistent,
                ..base
            },
            &c,
        )
        .unwrap();
        for r in [0.5, 2.0, 10.0, 45.0, 300.0] {
            for a_over_g in [0.0, 0.1, 0.3, 0.5] {
                let v = (a_over_g * G * r).sqrt();
                for cos in [1.0, 0.9] {
                    let i = TurnInput::steady(MASS_KG, cos, MU, c_rr(v), v, r);
                    let (a, b) = (paper.turn(&i), cons.turn(&i));
                    assert!(!a.lateral_skid);
                    let tol = 1e-9 * a.moment_raw_nm.abs().max(1.0);
                    assert!(
                        (a.moment_raw_nm - b.moment_raw_nm).abs() < tol,
                        "R {r} a {a_over_g}"
                    );
                }
            }
        }
    }

    #[test]
    fn dy_is_eq7_and_clamped_at_lateral_skid() {
        let st = model(MomentForm::Consistent);
        let (v, r) = (5.42, 10.0);
        let t = steady(&st, v, r);
        let dy = 3.90 * v * v / (2.0 * G * MU * r);
        assert!((t.dy_m - dy).abs() < 1e-12 && !t.lateral_skid);
        assert!((t.dy_m - 0.97).abs() < 0.005); // [@drv-worked-turns]
                                                // a_y = 0.8 g > μ g: clamped at 0.99·L/2, flagged
        let v = (0.8 * G * r).sqrt();
        let t = steady(&st, v, r);
        assert!(t.lateral_skid);
        assert!((t.dy_m - DY_MAX_FRACTION_OF_HALF_LENGTH * 0.5 * 3.90).abs() < 1e-12);
        assert!(t.moment_nm > 0.0);
        // longitudinal drag of the shifted centre m·(V²/R)·(dY/R)
        let t = steady(&st, 9.4, 30.0);
        let want = MASS_KG * 9.4 * 9.4 / 30.0 * t.dy_m / 30.0;
        assert!((t.longitudinal_drag_n - want).abs() < 1e-6);
    }

    #[test]
    fn pivot_moment_is_186_7_knm_and_power_149_kw() {
        // [@drv-worked-turns] pivot row: 186.7 kN·m, F_o/F_i 78.5/−70.9 kN, 149 kW at 0.8 rad/s.
        for form in [MomentForm::Paper, MomentForm::Consistent] {
            let st = model(form);
            let pm = st.pivot_moment_nm(MASS_KG, 1.0, MU);
            assert!((pm / 1e3 - 186.7).abs() < 0.05, "{pm}");
            let i = TurnInput {
                mass_kg: MASS_KG,
                cos_grade: 1.0,
                mu: MU,
                c_rr_pct: c_rr(0.0),
                speed_mps: 0.0,
                yaw_rate_radps: 0.8,
            };
            let t = st.turn(&i);
            assert_eq!(t.radius_m, 0.0);
            assert!((t.moment_nm - pm).abs() < 1e-6);
            assert!((t.yaw_moment_nm + pm).abs() < 1e-6);
            assert!((t.steer_power_w / 1e3 - 149.4).abs() < 0.1);
            let r_x = c_rr(0.0) / 100.0 * MASS_KG * G;
            let f = st.steady_sprocket_forces(r_x, &t);
            assert!((f.right_n / 1e3 - 78.5).abs() < 0.1 && (f.left_n / 1e3 + 70.9).abs() < 0.1);
            // clockwise pivot: mirror image
            let t2 = st.turn(&TurnInput {
                yaw_rate_radps: -0.8,
                ..i
            });
            assert_eq!(t2.yaw_moment_nm, -t.yaw_moment_nm);
        }
    }

    #[test]
    fn straight_running_limit_is_continuous() {
        for form in [MomentForm::Paper, MomentForm::Consistent] {
            let st = model(form);
            for v in [0.0, 0.01, 1.0, 10.0, 17.9, -5.0] {
                let at = |om: f64| {
                    st.turn(&TurnInput {
                        mass_kg: MASS_KG,
                        cos_grade: 1.0,
                        mu: MU,
                        c_rr_pct: c_rr(v),
                        speed_mps: v,
                        yaw_rate_radps: om,
                    })
                };
                assert_eq!(at(0.0).yaw_moment_nm, 0.0);
                assert_eq!(at(0.0).steer_power_w, 0.0);
                let mut prev = f64::INFINITY;
                for k in 1..=8 {
                    let om = 10f64.powi(-k);
                    let (p, n) = (at(om), at(-om));
                    // opposes Ω, antisymmetric, and shrinks towards zero with |Ω|
                    assert!(p.yaw_moment_nm <= 0.0 && n.yaw_moment_nm >= 0.0, "{v} {om}");
                    assert!((p.yaw_moment_nm + n.yaw_moment_nm).abs() < 1e-9 * prev.max(1.0));
                    assert!(p.yaw_moment_nm.abs() <= prev, "{v} {om}");
                    prev = p.yaw_moment_nm.abs();
                }
                // at Ω = 1e-8 the moment is a negligible fraction of the pivot moment
                assert!(
                    prev < 1e-4 * st.pivot_moment_nm(MASS_KG, 1.0, MU),
                    "{v}: {prev}"
                );
            }
        }
    }

    #[test]
    fn a_k1_floor_makes_a_step_at_straight_running() {
        // The documented reason the floor is off by default.
        let s = SteeringSpec {
            k1_floor: Some(0.10),
            moment_form: MomentForm::Consistent,
            ..spec()
        };
        let st = Steering::from_spec(&s, &Checker::new("t").sub("steering")).unwrap();
        let at = |om: f64| st.turn(&TurnInput::steady(MASS_KG, 1.0, MU, 3.0, 10.0, 10.0 / om));
        let step = at(1e-9).yaw_moment_nm - at(-1e-9).yaw_moment_nm;
        assert!(step.abs() > 10e3, "{step}");
    }

    #[test]
    fn load_transfer_and_adhesion() {
        let st = model(MomentForm::Consistent);
        let (v, r) = (9.40, 30.0);
        let t = steady(&st, v, r);
        let n = MASS_KG * G;
        let dn = MASS_KG * v * v / r * 1.20 / 2.50;
        assert!((t.normal_right_n - (n / 2.0 + dn)).abs() < 1e-6);
        assert!((t.normal_left_n - (n / 2.0 - dn)).abs() < 1e-6);
        assert!((t.normal_left_n + t.normal_right_n - n).abs() < 1e-6);
        // reversing in the same rotation sense moves the load to the other side
        let back = st.turn(&TurnInput {
            speed_mps: -v,
            ..TurnInput::steady(MASS_KG, 1.0, MU, c_rr(v), v, r)
        });
        assert!((back.normal_left_n - t.normal_right_n).abs() < 1e-6);
        // The worked turns' forces are within adhesion at μ = 0.6 (steerability, [@drv-steerability]) ...
        let f = st.steady_sprocket_forces(c_rr(v) / 100.0 * n, &t);
        let a = Steering::adhesion(&f, &t, 0.6);
        assert!(!a.left_exceeded && !a.right_exceeded);
        assert!((a.margin_right_n - (0.6 * t.normal_right_n - f.right_n.abs())).abs() < 1e-9);
        // ... and a large drive force breaks the outer track loose
        let f = st.sprocket_forces(200e3, -t.yaw_moment_nm);
        let a = Steering::adhesion(&f, &t, 0.6);
        assert!(a.right_exceeded && a.margin_right_n < 0.0);
    }

    #[test]
    fn invalid_values_name_the_key() {
        let c = Checker::new("v.toml").sub("steering");
        let bad = |s: SteeringSpec, key: &str| {
            let e = s.validate(&c).unwrap_err().to_string();
            assert!(e.contains(key), "{e}");
        };
        bad(
            SteeringSpec {
                tread_m: -2.5,
                ..spec()
            },
            "steering.tread_m",
        );
        bad(
            SteeringSpec {
                beta_poly: vec![-5.0],
                ..spec()
            },
            "steering.beta_poly",
        );
        bad(
            SteeringSpec {
                k0_poly: vec![],
                ..spec()
            },
            "steering.k0_poly",
        );
        bad(
            SteeringSpec {
                k1_floor: Some(2.0),
                ..spec()
            },
            "steering.k1_floor",
        );
        bad(
            SteeringSpec {
                standstill_slip_speed_mps: 0.0,
                ..spec()
            },
            "steering.standstill_slip_speed_mps",
        );
    }
}
