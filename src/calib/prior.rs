//! The estimate set (`calibration/prior.toml`): each calibrated parameter's value before the fit
//! and the reasoning behind it, in a file of its own.
//!
//! `tracksim calibrate` starts the fit from these values and notes the file next to every value
//! it writes; [`Prior::estimate_text`] puts them back into a vehicle or course file, which gives
//! the estimate set the findings before the calibration were made on.

use std::collections::BTreeMap;

use serde::Deserialize;

use super::params::{Doc, FileKind, ParamError, N_PARAMS, PARAMS};
use crate::validate::{parse_toml, Checker, SpecError};

/// The embedded estimate set.
pub const PRIOR_TOML: &str = include_str!("../../calibration/prior.toml");
/// The name the embedded estimate set goes by in errors and in the notes `tracksim calibrate`
/// writes (its path in the repository).
pub const PRIOR_FILE: &str = "calibration/prior.toml";

/// One parameter's table.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct Entry {
    value: f64,
    reasoning: String,
    band: Option<EntryBand>,
}

/// An estimate band of a prior value: `band = { low, high, source }`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct EntryBand {
    low: f64,
    high: f64,
    source: String,
}

/// The estimate band a prior gives a parameter: what the calibrated value's band falls back to
/// when the fit gives no interval (a parameter at a bound of the search, or unidentifiable).
#[derive(Debug, Clone, PartialEq)]
pub struct PriorBand {
    /// Lower end, in the unit of the parameter's file key.
    pub low: f64,
    /// Upper end.
    pub high: f64,
    /// Where the band comes from (a tag citation or `estimate: reasoning`).
    pub source: String,
}

/// The estimate set: a value and its reasoning for every parameter of [`PARAMS`].
#[derive(Debug, Clone, PartialEq)]
pub struct Prior {
    /// The file it was read from (named in the notes next to calibrated values).
    pub file: String,
    /// Values, in [`PARAMS`] order, in the unit of each parameter's file key.
    pub values: [f64; N_PARAMS],
    /// Why each value, in [`PARAMS`] order.
    pub reasoning: [String; N_PARAMS],
    /// Each parameter's estimate band, where the file gives one.
    pub bands: [Option<PriorBand>; N_PARAMS],
}

impl Prior {
    /// Parses and checks `text` (the contents of `file`): one table per parameter of
    /// [`PARAMS`], named as it, each with a finite `value` inside the parameter's search bounds
    /// and a non-empty `reasoning`; no other tables.
    pub fn parse(file: &str, text: &str) -> Result<Self, SpecError> {
        let tables: BTreeMap<String, Entry> = parse_toml(file, text)?;
        let c = Checker::new(file);
        if let Some(name) = tables.keys().find(|n| !PARAMS.iter().any(|p| p.name == *n)) {
            let known: Vec<&str> = PARAMS.iter().map(|p| p.name).collect();
            return Err(c.error(
                name,
                format!(
                    "is not a calibrated parameter; the parameters are {}",
                    known.join(", ")
                ),
            ));
        }
        let mut values = [0.0; N_PARAMS];
        let mut reasoning: [String; N_PARAMS] = Default::default();
        let mut bands: [Option<PriorBand>; N_PARAMS] = Default::default();
        for (i, p) in PARAMS.iter().enumerate() {
            let e = tables.get(p.name).ok_or_else(|| {
                c.error(
                    p.name,
                    format!(
                        "missing: needs a [{}] table with value and reasoning",
                        p.name
                    ),
                )
            })?;
            let t = c.sub(p.name);
            t.in_range("value", e.value, p.bounds[0], p.bounds[1])?;
            if e.reasoning.trim().is_empty() {
                return Err(t.error("reasoning", "must say where the value comes from"));
            }
            values[i] = e.value;
            reasoning[i] = e.reasoning.clone();
            if let Some(b) = &e.band {
                let bt = t.sub("band");
                if !(b.low.is_finite() && b.high.is_finite() && b.low <= b.high) {
                    return Err(bt.error(
                        "low",
                        format!("needs finite low <= high, found {} and {}", b.low, b.high),
                    ));
                }
                if b.source.trim().is_empty() {
                    return Err(bt.error("source", "must say where the band comes from"));
                }
                bands[i] = Some(PriorBand {
                    low: b.low,
                    high: b.high,
                    source: b.source.clone(),
                });
            }
        }
        Ok(Self {
            file: file.to_string(),
            values,
            reasoning,
            bands,
        })
    }

    /// The embedded `calibration/prior.toml`.
    pub fn embedded() -> Self {
        Self::parse(PRIOR_FILE, PRIOR_TOML).expect("calibration/prior.toml is valid (tested)")
    }

    /// Reads the file at `path`.
    pub fn load(path: &std::path::Path) -> Result<Self, SpecError> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| SpecError::Parse {
            file: name.clone(),
            message: format!("cannot read prior file: {e}"),
        })?;
        Self::parse(&name, &text)
    }

    /// `text` (the `kind` file `file`) with every parameter that lives in such a file set to its
    /// estimate, without a note: the estimate set's file.
    pub fn estimate_text(
        &self,
        kind: FileKind,
        file: &str,
        text: &str,
    ) -> Result<String, ParamError> {
        let mut d = Doc::parse(file, text)?;
        for (p, &x) in PARAMS.iter().zip(&self.values) {
            if p.file == kind {
                d.set(p.key, x, None)?;
            }
        }
        Ok(d.text())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_embedded_prior_has_every_parameter_with_its_reasoning() {
        let p = Prior::embedded();
        for (i, param) in PARAMS.iter().enumerate() {
            assert!(
                p.values[i] >= param.bounds[0] && p.values[i] <= param.bounds[1],
                "{}",
                param.name
            );
            assert!(!p.reasoning[i].is_empty(), "{}", param.name);
        }
        assert_eq!(p.values, [1.0, 1.0, 5000.0, 2.6, 0.030]);
    }

    #[test]
    fn a_missing_unknown_or_unreasoned_parameter_is_named() {
        let drop_first = PRIOR_TOML.replacen("[grade_scale]", "[grade_scale_x]", 1);
        let e = Prior::parse("p.toml", &drop_first).unwrap_err().to_string();
        assert!(e.contains("p.toml") && e.contains("grade_scale_x"), "{e}");
        let text = format!("{PRIOR_TOML}\n[extra]\nvalue = 1.0\nreasoning = \"x\"\n");
        let e = Prior::parse("p.toml", &text).unwrap_err().to_string();
        assert!(
            e.contains("extra") && e.contains("not a calibrated parameter"),
            "{e}"
        );
        let text = PRIOR_TOML.replacen("value = 5000.0", "value = -5.0", 1);
        let e = Prior::parse("p.toml", &text).unwrap_err().to_string();
        assert!(e.contains("accessory_power_w.value"), "{e}");
        let text = PRIOR_TOML.replacen(
            "reasoning = \"no scale: the course's grades as designed (courses/munson.toml)\"",
            "reasoning = \" \"",
            1,
        );
        assert_ne!(text, PRIOR_TOML);
        let e = Prior::parse("p.toml", &text).unwrap_err().to_string();
        assert!(e.contains("grade_scale.reasoning"), "{e}");
    }

    #[test]
    fn the_estimate_text_puts_the_priors_back() {
        let p = Prior::embedded();
        let text = p
            .estimate_text(
                FileKind::Vehicle,
                "v.toml",
                crate::vehicle::BRADLEY_M2A2_TOML,
            )
            .unwrap();
        let d = Doc::parse("v.toml", &text).unwrap();
        for (i, param) in PARAMS.iter().enumerate() {
            if param.file == FileKind::Vehicle {
                assert_eq!(
                    d.get(param.key, f64::NAN).unwrap(),
                    p.values[i],
                    "{}",
                    param.name
                );
            }
        }
        assert!(!text.contains("# calibrated: against Table 1"), "{text}");
        crate::vehicle::model::Vehicle::load("v.toml", &text).unwrap();
    }
}
