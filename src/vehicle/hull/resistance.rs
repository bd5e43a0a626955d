//! Straight-line running resistances: rolling, grade and aerodynamic.
//!
//! Sources (docs/sources.md): rolling resistance linear in speed, Bekker's heavy-track form plus an
//! external term [@est-crr-law] [@bekker-running-gear]; drag, CdA = 7 m², ρ = 1.2 kg/m³
//! [@est-cda] [@air-density] [@drv-aero-share]; the source paper [@paper-hull]: "A speed
//! dependent rolling resistance coefficient C_RR is determined from a towing motion resistance
//! test of the M2A2" (in percent, as eq. 8 uses it).
//!
//! * Rolling resistance coefficient, percent: `C_RR(V) = c0 + c1·|V|_kph + Δ_surface`.
//! * Rolling force (magnitude, opposing motion): `F_rr = (C_RR/100)·m·g·cos θ`.
//! * Grade force (positive uphill, resisting): `F_g = m·g·sin θ`, `θ = atan(grade)`.
//! * Aerodynamic drag (signed, opposing `V`): `F_a = ½·ρ·CdA·V·|V|`.
//!
//! Powers are force × speed: what each resistance takes from the vehicle (grade power is
//! negative downhill). The resistance at standstill (static rolling friction) is the hull
//! integrator's business; these functions give the running values.

use serde::Deserialize;

use super::surface::{Surface, SurfaceKind};
use crate::units::{G, MPS_PER_KPH};
use crate::validate::{Checker, SpecError};

/// `[resistance]`: the straight-line resistance spec.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ResistanceSpec {
    /// `c0`: rolling-resistance coefficient at zero speed, percent.
    pub c_rr0_pct: f64,
    /// `c1`: its rise with speed, percent per km/h.
    pub c_rr_slope_pct_per_kph: f64,
    /// Drag area Cd·A, m².
    pub cda_m2: f64,
    /// Air density, kg/m³.
    pub air_density_kgpm3: f64,
    /// The surface (a `[surfaces.<name>]` table) used where the course names none.
    pub surface: SurfaceKind,
}

impl ResistanceSpec {
    /// Checks every value; `c` is the checker of the `[resistance]` table. Whether `surface`
    /// names an existing table is checked by the spec that holds both.
    pub fn validate(&self, c: &Checker) -> Result<(), SpecError> {
        c.non_negative("c_rr0_pct", self.c_rr0_pct)?;
        c.non_negative("c_rr_slope_pct_per_kph", self.c_rr_slope_pct_per_kph)?;
        c.non_negative("cda_m2", self.cda_m2)?;
        c.positive("air_density_kgpm3", self.air_density_kgpm3)
    }
}

/// The road grade as the sine and cosine of its angle, computed once per step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grade {
    /// sin θ (positive uphill).
    pub sin: f64,
    /// cos θ.
    pub cos: f64,
}

impl Grade {
    /// Level ground.
    pub const LEVEL: Grade = Grade { sin: 0.0, cos: 1.0 };

    /// From the grade as a fraction (rise over run, `tan θ`; 0.10 = 10 %):
    /// `cos θ = 1/√(1 + g²)`, `sin θ = g·cos θ`.
    #[inline]
    pub fn from_fraction(grade: f64) -> Self {
        let cos = 1.0 / (1.0 + grade * grade).sqrt();
        Grade {
            sin: grade * cos,
            cos,
        }
    }
}

/// The runtime resistance model (coefficients converted to SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Resistance {
    c_rr0_pct: f64,
    c_rr_slope_pct_per_mps: f64,
    half_rho_cda: f64,
}

impl Resistance {
    /// Validates `spec` (errors named under `c`, the `[resistance]` checker) and builds it.
    pub fn from_spec(spec: &ResistanceSpec, c: &Checker) -> Result<Self, SpecError> {
        spec.validate(c)?;
        Ok(Self {
            c_rr0_pct: spec.c_rr0_pct,
            c_rr_slope_pct_per_mps: spec.c_rr_slope_pct_per_kph / MPS_PER_KPH,
            half_rho_cda: 0.5 * spec.air_density_kgpm3 * spec.cda_m2,
        })
    }

    /// `C_RR(V) = c0 + c1·|V| + Δ_surface`, percent, floored at 0 (a large negative surface
    /// offset cannot make rolling resistance push the vehicle).
    #[inline]
    pub fn c_rr_pct(&self, v_mps: f64, surface: &Surface) -> f64 {
        (self.c_rr0_pct + self.c_rr_slope_pct_per_mps * v_mps.abs() + surface.rolling_offset_pct)
            .max(0.0)
    }

    /// Rolling resistance magnitude `(C_RR/100)·m·g·cos θ`, N (opposes the motion).
    #[inline]
    pub fn rolling_force_n(&self, mass_kg: f64, v_mps: f64, grade: Grade, s: &Surface) -> f64 {
        self.c_rr_pct(v_mps, s) / 100.0 * mass_kg * G * grade.cos
    }

    /// Power taken by rolling resistance `F_rr·|V|`, W (≥ 0).
    #[inline]
    pub fn rolling_power_w(&self, mass_kg: f64, v_mps: f64, grade: Grade, s: &Surface) -> f64 {
        self.rolling_force_n(mass_kg, v_mps, grade, s) * v_mps.abs()
    }

    /// Grade force `m·g·sin θ`, N, positive uphill (resisting forward motion).
    #[inline]
    pub fn grade_force_n(mass_kg: f64, grade: Grade) -> f64 {
        mass_kg * G * grade.sin
    }

    /// Power taken by the grade `F_g·V`, W (negative when the grade gives power back).
    #[inline]
    pub fn grade_power_w(mass_kg: f64, v_mps: f64, grade: Grade) -> f64 {
        Self::grade_force_n(mass_kg, grade) * v_mps
    }

    /// Aerodynamic drag `½ρ·CdA·V·|V|`, N, signed like `V` (it opposes it).
    #[inline]
    pub fn aero_force_n(&self, v_mps: f64) -> f64 {
        self.half_rho_cda * v_mps * v_mps.abs()
    }

    /// Power taken by drag `F_a·V`, W (≥ 0).
    #[inline]
    pub fn aero_power_w(&self, v_mps: f64) -> f64 {
        self.aero_force_n(v_mps) * v_mps
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::kph_to_mps;
    use crate::vehicle::parts_spec::PlantPartsSpec;

    /// [@est-sim-mass]: M2A2 ODS combat mass (the hull's parameter; here only to check the
    /// numbers).
    const MASS_KG: f64 = 30_100.0;

    fn parts() -> (Resistance, Surface) {
        let p = PlantPartsSpec::embedded_default().unwrap();
        let r = Resistance::from_spec(&p.resistance, &Checker::new("t").sub("resistance")).unwrap();
        (r, p.default_surface().unwrap())
    }

    #[test]
    fn drag_matches_the_closed_form() {
        // [@drv-aero-share]: 292 N at 30 km/h, 1.33 kN at 64 km/h.
        let (r, _) = parts();
        assert!((r.aero_force_n(kph_to_mps(30.0)) - 292.0).abs() < 0.5);
        assert!((r.aero_force_n(kph_to_mps(64.0)) - 1330.0).abs() < 5.0);
        // closed form and sign
        let v = 12.3;
        assert!((r.aero_force_n(v) - 0.5 * 1.2 * 7.0 * v * v).abs() < 1e-9);
        assert_eq!(r.aero_force_n(-v), -r.aero_force_n(v));
        assert!((r.aero_power_w(-v) - r.aero_force_n(v) * v).abs() < 1e-9);
    }

    #[test]
    fn rolling_resistance_matches_the_closed_form() {
        // [@est-crr-law]: 3.20 % at 20 km/h, 3.80 % at 40, 4.52 % at 64 (secondary road);
        // about 10.3 kN at 30 km/h and 13.3 kN at 64 km/h [@drv-aero-share]. The law with the
        // estimate's coefficients (2.6 % + 0.030 %/(km/h)); the vehicle file now carries the values
        // `tracksim calibrate` fitted to Table 1.
        let p = PlantPartsSpec::embedded_default().unwrap();
        let mut spec = p.resistance.clone();
        spec.c_rr0_pct = 2.6;
        spec.c_rr_slope_pct_per_kph = 0.030;
        let r = Resistance::from_spec(&spec, &Checker::new("t").sub("resistance")).unwrap();
        let s = p.default_surface().unwrap();
        for (kph, pct) in [(0.0, 2.60), (20.0, 3.20), (40.0, 3.80), (64.0, 4.52)] {
            assert!(
                (r.c_rr_pct(kph_to_mps(kph), &s) - pct).abs() < 0.005,
                "{kph}"
            );
        }
        let f30 = r.rolling_force_n(MASS_KG, kph_to_mps(30.0), Grade::LEVEL, &s);
        let f64k = r.rolling_force_n(MASS_KG, kph_to_mps(64.0), Grade::LEVEL, &s);
        assert!((f30 - 10_300.0).abs() < 50.0, "{f30}");
        assert!((f64k - 13_300.0).abs() < 50.0, "{f64k}");
        // symmetric in the direction of travel, power ≥ 0
        let v = kph_to_mps(30.0);
        assert_eq!(r.rolling_force_n(MASS_KG, -v, Grade::LEVEL, &s), f30);
        assert!((r.rolling_power_w(MASS_KG, -v, Grade::LEVEL, &s) - f30 * v).abs() < 1e-9);
        // a surface offset shifts C_RR by that many points
        let rough = Surface {
            rolling_offset_pct: 3.0,
            ..s
        };
        assert!((r.c_rr_pct(v, &rough) - r.c_rr_pct(v, &s) - 3.0).abs() < 1e-12);
        let ice = Surface {
            rolling_offset_pct: -100.0,
            ..s
        };
        assert_eq!(r.c_rr_pct(v, &ice), 0.0);
    }

    #[test]
    fn grade_force_is_weight_times_sine() {
        // 60 % grade ([@m2a2-gradient]): θ = atan(0.6) = 30.96°, sin θ = 0.5145.
        let g = Grade::from_fraction(0.6);
        assert!((g.sin - 0.6f64.atan().sin()).abs() < 1e-15);
        assert!((g.cos - 0.6f64.atan().cos()).abs() < 1e-15);
        assert!((g.sin * g.sin + g.cos * g.cos - 1.0).abs() < 1e-15);
        let f = Resistance::grade_force_n(MASS_KG, g);
        assert!((f - MASS_KG * G * 0.6 / (1.36f64).sqrt()).abs() < 1e-6);
        // downhill gives power back
        let down = Grade::from_fraction(-0.1);
        assert!(Resistance::grade_power_w(MASS_KG, 10.0, down) < 0.0);
        // rolling resistance uses the normal load m·g·cos θ
        let (r, s) = parts();
        let level = r.rolling_force_n(MASS_KG, 5.0, Grade::LEVEL, &s);
        assert!((r.rolling_force_n(MASS_KG, 5.0, g, &s) - level * g.cos).abs() < 1e-9);
    }

    #[test]
    fn invalid_values_name_the_key() {
        let p = PlantPartsSpec::embedded_default().unwrap();
        let c = Checker::new("v.toml").sub("resistance");
        let mut s = p.resistance.clone();
        s.cda_m2 = -7.0;
        let e = s.validate(&c).unwrap_err().to_string();
        assert!(e.contains("resistance.cda_m2"), "{e}");
        let mut s = p.resistance.clone();
        s.air_density_kgpm3 = 0.0;
        let e = s.validate(&c).unwrap_err().to_string();
        assert!(e.contains("resistance.air_density_kgpm3"), "{e}");
    }
}
