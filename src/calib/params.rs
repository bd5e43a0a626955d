//! The calibrated parameters: where each lives in its file, and how a value is written there
//! with its "calibrated: against what" comment (toml_edit keeps every other line as it was).

use serde::Serialize;
use toml_edit::{value, DocumentMut, Item, Table};

/// Which file a parameter lives in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum FileKind {
    /// The vehicle file.
    Vehicle,
    /// The course file.
    Course,
}

/// One calibrated parameter.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Param {
    /// Short name used in reports.
    pub name: &'static str,
    /// File it lives in.
    pub file: FileKind,
    /// Dotted key path in that file.
    pub key: &'static str,
    /// Lower and upper bound of the search (physically plausible band).
    pub bounds: [f64; 2],
    /// What it is fitted against (written next to the value).
    pub against: &'static str,
    /// Its source tag (`cal-...`, defined in docs/sources.md), cited by its band.
    pub tag: &'static str,
}

/// The parameters, the fewest that the three groups of published figures need (the
/// calibration plan): the course's grades and turn radii against Table 1's two
/// average-speed columns, and the accessory load and running-gear losses against the
/// without-steering fuel column. Everything else in Table 1 is a prediction.
pub const GRADE_SCALE: Param = Param {
    name: "grade_scale",
    file: FileKind::Course,
    key: "calibration.grade_scale",
    bounds: [0.25, 8.0],
    against: "Table 1 W/O-steer average speeds, 15-50 km/h (the standing-start quasi lap)",
    tag: "cal-grade-scale",
};
/// Turn radius scale of the course.
pub const RADIUS_SCALE: Param = Param {
    name: "radius_scale",
    file: FileKind::Course,
    key: "calibration.radius_scale",
    bounds: [0.3, 3.0],
    against: "Table 1 with-steer average speeds, 15-50 km/h (only 45-50 km/h are turn-limited)",
    tag: "cal-radius-scale",
};
/// Constant accessory load, W.
pub const ACCESSORY_W: Param = Param {
    name: "accessory_power_w",
    file: FileKind::Vehicle,
    key: "engine.accessories.constant_power_w",
    bounds: [0.0, 60_000.0],
    against: "Table 1 W/O-steer fuel, 15-50 km/h, jointly with resistance.c_rr0_pct and c_rr_slope_pct_per_kph",
    tag: "cal-accessory-load",
};
/// Speed-independent rolling (running-gear) resistance, %.
pub const CRR0_PCT: Param = Param {
    name: "c_rr0_pct",
    file: FileKind::Vehicle,
    key: "resistance.c_rr0_pct",
    bounds: [1.0, 8.0],
    against: "Table 1 W/O-steer fuel, 15-50 km/h, jointly with engine.accessories.constant_power_w and c_rr_slope_pct_per_kph",
    tag: "cal-crr0",
};

/// Speed-dependent rolling resistance, %/(km/h).
pub const CRR_SLOPE: Param = Param {
    name: "c_rr_slope_pct_per_kph",
    file: FileKind::Vehicle,
    key: "resistance.c_rr_slope_pct_per_kph",
    bounds: [0.0, 0.06],
    against: "Table 1 W/O-steer fuel, 15-50 km/h, jointly with the accessory load and c_rr0_pct",
    tag: "cal-crr-slope",
};

/// All calibrated parameters in fit order: two course scales, then the fuel block.
pub const PARAMS: [Param; N_PARAMS] = [GRADE_SCALE, RADIUS_SCALE, ACCESSORY_W, CRR0_PCT, CRR_SLOPE];
/// Number of calibrated parameters.
pub const N_PARAMS: usize = 5;
/// Index of the first fuel-block parameter in [`PARAMS`].
pub const FUEL_BLOCK: usize = 2;

/// Errors of reading or writing a parameter.
#[derive(Debug, thiserror::Error)]
pub enum ParamError {
    /// The file is not TOML.
    #[error("{file}: not valid TOML: {msg}")]
    Parse {
        /// File name.
        file: String,
        /// Parser message.
        msg: String,
    },
    /// The key is missing or not a number.
    #[error("{file}: key `{key}` must be a number")]
    NotANumber {
        /// File name.
        file: String,
        /// Key path.
        key: String,
    },
    /// Something on the key's path is a value, not a table.
    #[error("{file}: key `{key}`: `{table}` must be a table")]
    NotATable {
        /// File name.
        file: String,
        /// Key path.
        key: String,
        /// The part of the path that is not a table.
        table: String,
    },
}

/// Digits a calibrated value is written with (the fit is not better than that).
pub const SIGNIFICANT_DIGITS: i32 = 4;

/// `x` rounded to `digits` significant digits.
pub fn round_sig(x: f64, digits: i32) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let e = x.abs().log10().floor() as i32 - (digits - 1);
    let f = 10f64.powi(e.abs());
    if e >= 0 {
        (x / f).round() * f
    } else {
        (x * f).round() / f
    }
}

/// A TOML document being edited.
pub struct Doc {
    file: String,
    doc: DocumentMut,
}

impl Doc {
    /// Parses `text` of `file`.
    pub fn parse(file: &str, text: &str) -> Result<Self, ParamError> {
        let doc = text.parse::<DocumentMut>().map_err(|e| ParamError::Parse {
            file: file.to_string(),
            msg: e.to_string(),
        })?;
        Ok(Self {
            file: file.to_string(),
            doc,
        })
    }

    /// The value at dotted `key`, or `default` when the key (or its table) is absent.
    pub fn get(&self, key: &str, default: f64) -> Result<f64, ParamError> {
        let mut item: &Item = self.doc.as_item();
        for part in key.split('.') {
            match item.get(part) {
                Some(i) => item = i,
                None => return Ok(default),
            }
        }
        item.as_float()
            .or_else(|| item.as_integer().map(|i| i as f64))
            .ok_or_else(|| ParamError::NotANumber {
                file: self.file.clone(),
                key: key.to_string(),
            })
    }

    /// Sets dotted `key` to `x`, with `comment` after it in place of the value's old comment
    /// (tables are created as needed). An inline table on the key path (`accessories = { ... }`)
    /// cannot hold a comment after one of its values, so it becomes a standard table with the
    /// same keys and values. A key path through something that is not a table is an error
    /// naming the key.
    pub fn set(&mut self, key: &str, x: f64, comment: Option<&str>) -> Result<(), ParamError> {
        let parts: Vec<&str> = key.split('.').collect();
        let mut table: &mut Table = self.doc.as_table_mut();
        for part in &parts[..parts.len() - 1] {
            if !table.contains_key(part) {
                let mut t = Table::new();
                t.set_implicit(false);
                table.insert(part, Item::Table(t));
            }
            if let Some(inline) = table[part].as_inline_table() {
                let t = inline.clone().into_table();
                table.insert(part, Item::Table(t));
            }
            table = table[part]
                .as_table_mut()
                .ok_or_else(|| ParamError::NotATable {
                    file: self.file.clone(),
                    key: key.to_string(),
                    table: part.to_string(),
                })?;
        }
        let last = parts[parts.len() - 1];
        table[last] = value(round_sig(x, SIGNIFICANT_DIGITS));
        // The value's old band belonged to the old value (a fit interval, or an estimate band
        // the new value may lie outside): it goes, and [`Doc::set_band`] writes the new one.
        table.remove(&format!("{last}{}", crate::bands::syntax::BAND_SUFFIX));
        if let Some(c) = comment {
            if let Some(v) = table[last].as_value_mut() {
                v.decor_mut().set_suffix(format!("   # {c}"));
            }
        }
        Ok(())
    }

    /// Writes the band of dotted `key` (`KEY_band = { low, high, distribution, source }` right
    /// after the value, ends rounded to [`SIGNIFICANT_DIGITS`] + 1 digits). The key must exist.
    pub fn set_band(
        &mut self,
        key: &str,
        band: &crate::bands::Parameter,
    ) -> Result<(), ParamError> {
        let parts: Vec<&str> = key.split('.').collect();
        let not_a_number = || ParamError::NotANumber {
            file: self.file.clone(),
            key: key.to_string(),
        };
        let mut table: &mut Table = self.doc.as_table_mut();
        for part in &parts[..parts.len() - 1] {
            table = table
                .get_mut(part)
                .and_then(Item::as_table_mut)
                .ok_or_else(not_a_number)?;
        }
        let last = parts[parts.len() - 1];
        if !table.contains_key(last) {
            return Err(not_a_number());
        }
        let mut t = toml_edit::InlineTable::new();
        let digits = SIGNIFICANT_DIGITS + 1;
        t.insert("name", band.name.clone().into());
        t.insert("low", round_sig(band.low, digits).into());
        t.insert("high", round_sig(band.high, digits).into());
        let d = serde_json::to_value(band.distribution)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_else(|| "uniform".into());
        t.insert("distribution", d.into());
        t.insert("source", band.source.clone().into());
        let band_key = format!("{last}{}", crate::bands::syntax::BAND_SUFFIX);
        // keep the band next to its value: re-insert every key after the value behind it
        let after: Vec<(String, Item)> = {
            let keys: Vec<String> = table.iter().map(|(k, _)| k.to_string()).collect();
            let at = keys.iter().position(|k| k == last).unwrap_or(keys.len());
            keys[at + 1..]
                .iter()
                .filter(|k| **k != band_key)
                .filter_map(|k| table.remove(k).map(|i| (k.clone(), i)))
                .collect()
        };
        table.remove(&band_key);
        table.insert(&band_key, value(toml_edit::Value::InlineTable(t)));
        for (k, i) in after {
            table.insert(&k, i);
        }
        Ok(())
    }

    /// The edited text.
    pub fn text(&self) -> String {
        self.doc.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn set_keeps_other_lines_and_comments_and_reads_back() {
        let text = "# head\n[a]\nx = 1.0   # keep me\ny = 2\n";
        let mut d = Doc::parse("t.toml", text).unwrap();
        assert_eq!(d.get("a.y", 0.0).unwrap(), 2.0);
        assert_eq!(d.get("b.z", 7.0).unwrap(), 7.0);
        d.set("a.y", 3.5, Some("calibrated: test; prior: p.toml"))
            .unwrap();
        d.set("b.z", 0.25, Some("calibrated: new table")).unwrap();
        let out = d.text();
        assert!(out.contains("x = 1.0   # keep me"), "{out}");
        assert!(
            out.contains("y = 3.5   # calibrated: test; prior: p.toml"),
            "{out}"
        );
        assert!(out.contains("[b]"), "{out}");
        let mut back = Doc::parse("t.toml", &out).unwrap();
        assert_eq!(back.get("b.z", 0.0).unwrap(), 0.25);
        // a rerun replaces the note (the prior lives in its own file, not in the comment), and
        // a value set without a note loses its old one
        back.set("a.y", 1.234567, Some("calibrated: again"))
            .unwrap();
        back.set("a.x", 9.0, None).unwrap();
        let again = back.text();
        assert!(
            again.contains("y = 1.235   # calibrated: again\n"),
            "{again}"
        );
        assert!(again.contains("x = 9.0\n"), "{again}");
        assert!(!again.contains("keep me"), "{again}");
    }

    #[test]
    fn inline_tables_on_the_key_path_become_tables_that_hold_the_note() {
        let text = "[engine]\nidle_rpm = 700.0\naccessories = { fan_power_w = 4.0, constant_power_w = 5000.0 }\n";
        let mut d = Doc::parse("v.toml", text).unwrap();
        assert_eq!(
            d.get("engine.accessories.constant_power_w", 0.0).unwrap(),
            5000.0
        );
        d.set(
            "engine.accessories.constant_power_w",
            19030.0,
            Some("calibrated: test"),
        )
        .unwrap();
        let out = d.text();
        assert!(
            out.contains("constant_power_w = 19030.0   # calibrated: test"),
            "{out}"
        );
        let back = Doc::parse("v.toml", &out).unwrap();
        assert_eq!(
            back.get("engine.accessories.fan_power_w", 0.0).unwrap(),
            4.0
        );
        assert_eq!(back.get("engine.idle_rpm", 0.0).unwrap(), 700.0);
        assert_eq!(
            back.get("engine.accessories.constant_power_w", 0.0)
                .unwrap(),
            19030.0
        );
        // a value where a table should be is an error naming the key, not a panic
        let mut d = Doc::parse("v.toml", "engine = 5\n").unwrap();
        let e = d
            .set("engine.accessories.constant_power_w", 1.0, None)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("v.toml") && e.contains("engine.accessories.constant_power_w"),
            "{e}"
        );
    }

    #[test]
    fn a_new_value_drops_its_old_band_and_set_band_writes_one_next_to_it() {
        use crate::bands::{Applies, Distribution, Parameter};
        let text = "[a]\nx = 1.0   # note\nx_band = { low = 0.9, high = 1.1, source = \"s\" }\ny = 2.0\n[b]\nz = 1\n";
        let mut d = Doc::parse("t.toml", text).unwrap();
        d.set("a.x", 5.0, Some("calibrated: test")).unwrap();
        let out = d.text();
        assert!(!out.contains("x_band"), "{out}");
        // the file still loads (a kept band would put 5 outside [0.9, 1.1])
        crate::bands::syntax::strip("t.toml", &out).unwrap();
        let band = Parameter {
            name: "ex".into(),
            file: String::new(),
            key: "a.x".into(),
            nominal: 5.0,
            low: 4.123456,
            high: 5.9,
            distribution: Distribution::Normal,
            applies: Applies::Value,
            source: "[@cal-grade-scale] fit".into(),
        };
        d.set_band("a.x", &band).unwrap();
        let out = d.text();
        let lines: Vec<&str> = out.lines().collect();
        let at = lines.iter().position(|l| l.starts_with("x = 5.0")).unwrap();
        assert!(lines[at + 1].starts_with("x_band = {"), "{out}");
        assert!(lines[at + 2].starts_with("y = 2.0"), "{out}");
        let p = crate::bands::syntax::parameters("t.toml", &out).unwrap();
        assert_eq!(p.len(), 1);
        assert_eq!(
            (p[0].name.as_str(), p[0].low, p[0].high),
            ("ex", 4.1235, 5.9)
        );
        assert_eq!(p[0].distribution, Distribution::Normal);
        assert!(d.set_band("a.nope", &band).is_err());
    }

    #[test]
    fn a_non_number_is_named() {
        let d = Doc::parse("v.toml", "[a]\nx = \"no\"\n").unwrap();
        let e = d.get("a.x", 0.0).unwrap_err().to_string();
        assert!(e.contains("v.toml") && e.contains("a.x"), "{e}");
    }
}
