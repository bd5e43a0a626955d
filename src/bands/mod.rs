//! Parameter bands: the uncertainty of a value in a vehicle, course or driver file, written next
//! to the value as a sibling key.
//!
//! ```toml
//! [hull]
//! mass_kg = 30100.0
//! mass_kg_band = { low = 29000.0, high = 31000.0, distribution = "uniform", source = "[@fm-3-22.1] ..." }
//! ```
//!
//! A key `NAME_band` whose value is an inline table is the band of the key `NAME` in the same
//! table. Its fields:
//!
//! | field | meaning |
//! |---|---|
//! | `low`, `high` | the band's ends, in the value's units (or as factors / offsets, see `applies`) |
//! | `distribution` | `uniform` (default), `triangular` (mode at the nominal), `normal` or `lognormal` (`low` and `high` are the 2.5 % and 97.5 % quantiles) |
//! | `applies` | `value` (default: the band holds the value itself), `scale` (the whole value, a number or an array, is multiplied by a factor in `[low, high]`; nominal 1) or `shift` (an offset in the value's units is added; nominal 0) |
//! | `source` | where the band comes from: a tag citation (`docs/sources.md`) or `estimate: reasoning` |
//! | `name` | optional short name for reports (default: the dotted key) |
//!
//! Every spec loader removes the band keys before deserialising ([`crate::validate::parse_toml`]:
//! from the parsed document, [`syntax::deserialize_without_bands`], or by blanking them in the
//! text, [`syntax::strip`]), so the spec structs never see them and every command reads files
//! with bands. Both check each band first: `low > high`, the nominal outside the band, a missing
//! value or an unknown field is an error naming the file and the key.
//!
//! | file | what it holds |
//! |---|---|
//! | `syntax.rs` | finding, checking and stripping band keys in TOML text, or removing them from its parsed document |
//! | `apply.rs` | writing sampled values into a file's text (the bands removed) |
//! | `list.rs` | the bands of the vehicle, course and driver files together |

pub mod apply;
pub mod list;
pub mod syntax;

use serde::{Deserialize, Serialize};

/// The standard normal quantile at 97.5 %: a normal band's `low` and `high` are mean ∓ this many
/// standard deviations.
pub const Z_975: f64 = 1.959_963_984_540_054;

/// Probabilities below this (and above `1 -` this) are cut off when a normal or lognormal band
/// is sampled, so a sample stays finite and physical (±3.09 standard deviations).
pub const TAIL_CUT: f64 = 0.001;

/// The shape of a band.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Distribution {
    /// Every value in `[low, high]` equally likely.
    Uniform,
    /// Triangular on `[low, high]` with its mode at the nominal value.
    Triangular,
    /// Normal with `low` and `high` its 2.5 % and 97.5 % quantiles.
    Normal,
    /// Lognormal with `low` and `high` its 2.5 % and 97.5 % quantiles (`low > 0`).
    Lognormal,
}

impl Distribution {
    /// Parses the file's spelling.
    pub fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "uniform" => Self::Uniform,
            "triangular" => Self::Triangular,
            "normal" => Self::Normal,
            "lognormal" => Self::Lognormal,
            _ => return None,
        })
    }
}

/// How a band's number acts on the value it belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Applies {
    /// The band holds the value itself.
    Value,
    /// The value (a number or every entry of an array) is multiplied by the band's number.
    Scale,
    /// The band's number is added to the value (or to every entry of an array).
    Shift,
}

impl Applies {
    /// Parses the file's spelling.
    pub fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "value" => Self::Value,
            "scale" => Self::Scale,
            "shift" => Self::Shift,
            _ => return None,
        })
    }

    /// The band's number that leaves the value as written: the value itself, a factor of 1 or
    /// an offset of 0.
    pub fn neutral(self, value: f64) -> f64 {
        match self {
            Self::Value => value,
            Self::Scale => 1.0,
            Self::Shift => 0.0,
        }
    }
}

/// One band as listed by `tracksim bands` and carried by an ensemble.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Parameter {
    /// Short name (the band's `name`, else the dotted key).
    pub name: String,
    /// The file it lives in.
    pub file: String,
    /// Dotted key of the value (`transmission.planetary[0].mesh_efficiency` inside arrays).
    pub key: String,
    /// The band's number that leaves the file as written (the value, or 1 / 0 for scale / shift).
    pub nominal: f64,
    /// Lower end.
    pub low: f64,
    /// Upper end.
    pub high: f64,
    /// The band's shape.
    pub distribution: Distribution,
    /// How the band acts on the value.
    pub applies: Applies,
    /// Where the band comes from.
    pub source: String,
}

impl Parameter {
    /// The band's number at cumulative probability `u` in `(0, 1)`: the inverse CDF of its
    /// distribution (normal and lognormal tails cut at [`TAIL_CUT`]).
    pub fn quantile(&self, u: f64) -> f64 {
        quantile(
            self.distribution,
            self.low,
            self.high,
            self.nominal,
            u.clamp(0.0, 1.0),
        )
    }
}

/// The inverse CDF of a band with ends `low`, `high` and nominal (triangular mode) `nominal`.
pub fn quantile(d: Distribution, low: f64, high: f64, nominal: f64, u: f64) -> f64 {
    match d {
        Distribution::Uniform => low + u * (high - low),
        Distribution::Triangular => {
            let w = high - low;
            if w <= 0.0 {
                return low;
            }
            let fc = (nominal - low) / w;
            if u < fc {
                low + (u * w * (nominal - low)).sqrt()
            } else {
                high - ((1.0 - u) * w * (high - nominal)).sqrt()
            }
        }
        Distribution::Normal => {
            let mean = 0.5 * (low + high);
            let sd = (high - low) / (2.0 * Z_975);
            mean + sd * standard_normal_quantile(u.clamp(TAIL_CUT, 1.0 - TAIL_CUT))
        }
        Distribution::Lognormal => {
            let (a, b) = (low.ln(), high.ln());
            let mean = 0.5 * (a + b);
            let sd = (b - a) / (2.0 * Z_975);
            (mean + sd * standard_normal_quantile(u.clamp(TAIL_CUT, 1.0 - TAIL_CUT))).exp()
        }
    }
}

/// The standard normal quantile Φ⁻¹(p) = √2 erf⁻¹(2p − 1).
pub fn standard_normal_quantile(p: f64) -> f64 {
    std::f64::consts::SQRT_2 * statrs::function::erf::erf_inv(2.0 * p - 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_meet_their_closed_forms() {
        use Distribution::*;
        assert_eq!(quantile(Uniform, 2.0, 4.0, 3.0, 0.25), 2.5);
        // triangular on [0, 2] with mode 1: F(0.5) = 0.125, F(1) = 0.5
        assert!((quantile(Triangular, 0.0, 2.0, 1.0, 0.125) - 0.5).abs() < 1e-12);
        assert!((quantile(Triangular, 0.0, 2.0, 1.0, 0.5) - 1.0).abs() < 1e-12);
        // normal: low and high are the 2.5 and 97.5 % points
        assert!((quantile(Normal, 1.0, 3.0, 2.0, 0.025) - 1.0).abs() < 1e-9);
        assert!((quantile(Normal, 1.0, 3.0, 2.0, 0.975) - 3.0).abs() < 1e-9);
        assert!((quantile(Normal, 1.0, 3.0, 2.0, 0.5) - 2.0).abs() < 1e-12);
        assert!((quantile(Lognormal, 1.0, 4.0, 2.0, 0.5) - 2.0).abs() < 1e-12);
        assert!((quantile(Lognormal, 1.0, 4.0, 2.0, 0.975) - 4.0).abs() < 1e-9);
        // tails are cut, so the ends stay finite
        assert!(quantile(Normal, 1.0, 3.0, 2.0, 0.0).is_finite());
    }
}
