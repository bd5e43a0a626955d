//! Ground surfaces: the friction coefficients the Merritt steering and the adhesion check use,
//! and the surface's offset on the rolling-resistance law.
//!
//! Source: typical engineering values for rubber-padded steel track, estimates
//! [@est-surface-coefficients] (μ = 0.6 on a dry secondary road).

use serde::Deserialize;

use crate::validate::{Checker, SpecError};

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
