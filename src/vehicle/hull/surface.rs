//! Ground surfaces: the friction coefficients the Merritt steering and the adhesion check use,
//! and the surface's offset on the rolling-resistance law.
//!
//! Source: typical engineering values for rubber-padded steel track, estimates
//! [@est-surface-coefficients] (μ = 0.6 on a dry secondary road).

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::validate::{Checker, SpecError};

/// The ground surfaces the model knows ([@est-surface-coefficients]), the names of a vehicle file's
/// `[surfaces.<name>]` tables. Declared in alphabetical order, so a map keyed by them lists
/// them as a map keyed by their names would.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SurfaceKind {
    /// Dry paved road.
    DryPaved,
    /// Grass.
    Grass,
    /// Hard dirt.
    HardDirt,
    /// Dry secondary (gravel or bituminous) road: the source paper's figures and Table 1.
    SecondaryRoad,
}

impl SurfaceKind {
    /// Every kind, in declaration order.
    pub const ALL: [SurfaceKind; 4] = [
        SurfaceKind::DryPaved,
        SurfaceKind::Grass,
        SurfaceKind::HardDirt,
        SurfaceKind::SecondaryRoad,
    ];

    /// The name used in vehicle files and on the command line (`dry_paved`, ...).
    pub fn name(self) -> &'static str {
        match self {
            SurfaceKind::DryPaved => "dry_paved",
            SurfaceKind::Grass => "grass",
            SurfaceKind::HardDirt => "hard_dirt",
            SurfaceKind::SecondaryRoad => "secondary_road",
        }
    }

    /// The kind called `name`, if there is one.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }
}

impl fmt::Display for SurfaceKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Largest friction coefficient accepted. No track–ground band of [@est-surface-coefficients] exceeds 1.0;
/// 1.5 leaves room for calibration while catching typos such as `6` for `0.6`.
pub const MU_MAX: f64 = 1.5;

/// `[surfaces.<name>]`: one ground surface.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Surface {
    /// Lateral-resistance coefficient μ_t,max (the Merritt μ of eq. 7 and 8), in (0, 1.5].
    pub mu_lateral: f64,
    /// Longitudinal peak adhesion μ (sprocket force limit μ·N per track), in (0, 1.5].
    pub mu_adhesion: f64,
    /// Added to the rolling-resistance coefficient C_RR, percentage points.
    pub rolling_offset_pct: f64,
}

impl Surface {
    /// Checks the coefficients; `c` is the checker of this surface's table.
    pub fn validate(&self, c: &Checker) -> Result<(), SpecError> {
        check_mu(c, "mu_lateral", self.mu_lateral)?;
        check_mu(c, "mu_adhesion", self.mu_adhesion)?;
        if !self.rolling_offset_pct.is_finite() {
            return Err(c.error(
                "rolling_offset_pct",
                format!("must be a finite number, found {}", self.rolling_offset_pct),
            ));
        }
        Ok(())
    }
}

/// A friction coefficient must be in (0, [`MU_MAX`]].
fn check_mu(c: &Checker, key: &str, mu: f64) -> Result<(), SpecError> {
    if mu.is_finite() && mu > 0.0 && mu <= MU_MAX {
        Ok(())
    } else {
        Err(c.error(key, format!("must be in (0, {MU_MAX}], found {mu}")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_read_and_print_by_their_file_names() {
        for k in SurfaceKind::ALL {
            assert_eq!(SurfaceKind::from_name(k.name()), Some(k));
            assert_eq!(k.to_string(), k.name());
            let t: std::collections::BTreeMap<String, SurfaceKind> =
                toml::from_str(&format!("s = \"{k}\"")).unwrap();
            assert_eq!(t["s"], k);
        }
        assert_eq!(SurfaceKind::from_name("ice"), None);
        let mut names: Vec<&str> = SurfaceKind::ALL.iter().map(|k| k.name()).collect();
        names.sort();
        assert_eq!(
            names,
            SurfaceKind::ALL
                .iter()
                .map(|k| k.name())
                .collect::<Vec<_>>(),
            "declared in the order of their names"
        );
    }

    #[test]
    fn mu_out_of_range_names_the_key() {
        let c = Checker::new("v.toml").sub("surfaces").sub("grass");
        let ok = Surface {
            mu_lateral: 0.6,
            mu_adhesion: 0.7,
            rolling_offset_pct: 0.0,
        };
        assert!(ok.validate(&c).is_ok());
        for bad in [0.0, -0.1, 1.6, f64::NAN] {
            let e = Surface {
                mu_lateral: bad,
                ..ok
            }
            .validate(&c)
            .unwrap_err()
            .to_string();
            assert!(e.contains("surfaces.grass.mu_lateral"), "{e}");
        }
        let e = Surface {
            mu_adhesion: 6.0,
            ..ok
        }
        .validate(&c)
        .unwrap_err()
        .to_string();
        assert!(e.contains("surfaces.grass.mu_adhesion"), "{e}");
    }
}
