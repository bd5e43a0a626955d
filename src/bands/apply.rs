//! Writing sampled band numbers into a file's text: the value set, scaled or shifted, and every
//! band key removed (a sampled normal value may lie outside its 95 % band, which the loader
//! would otherwise reject as a nominal outside the band).

use toml_edit::{DocumentMut, Item, TableLike, Value};

use super::syntax::BAND_SUFFIX;
use super::Applies;
use crate::validate::SpecError;

/// One sampled number for one key.
#[derive(Debug, Clone, PartialEq)]
pub struct Assignment {
    /// Dotted key (`a.b[2].c`).
    pub key: String,
    /// How the number acts on the value.
    pub applies: Applies,
    /// The sampled number.
    pub x: f64,
}

/// One step of a dotted key: a name and an optional array index.
fn steps(key: &str) -> Vec<(&str, Option<usize>)> {
    key.split('.')
        .map(|part| match part.find('[') {
            Some(i) if part.ends_with(']') => {
                (&part[..i], part[i + 1..part.len() - 1].parse().ok())
            }
            _ => (part, None),
        })
        .collect()
}

fn child<'a>(
    node: &'a mut dyn TableLike,
    name: &str,
    index: Option<usize>,
) -> Option<&'a mut dyn TableLike> {
    let item = node.get_mut(name)?;
    match index {
        None => item.as_table_like_mut(),
        Some(i) => match item {
            Item::ArrayOfTables(a) => a.get_mut(i).map(|t| t as &mut dyn TableLike),
            Item::Value(Value::Array(a)) => a
                .get_mut(i)
                .and_then(Value::as_inline_table_mut)
                .map(|t| t as &mut dyn TableLike),
            _ => None,
        },
    }
}

fn set_number(v: &mut Value, applies: Applies, x: f64) -> bool {
    let old = match v.as_float().or_else(|| v.as_integer().map(|i| i as f64)) {
        Some(o) => o,
        None => return false,
    };
    let new = match applies {
        Applies::Value => x,
        Applies::Scale => old * x,
        Applies::Shift => old + x,
    };
    let decor = v.decor().clone();
    *v = Value::from(new);
    *v.decor_mut() = decor;
    true
}

fn apply_one(doc: &mut DocumentMut, file: &str, a: &Assignment) -> Result<(), SpecError> {
    let missing = || SpecError::Invalid {
        file: file.to_string(),
        key: a.key.clone(),
        message: "no number or array of numbers at this key".into(),
    };
    let s = steps(&a.key);
    let (last, path) = s.split_last().ok_or_else(missing)?;
    let mut node: &mut dyn TableLike = doc.as_table_mut();
    for (name, index) in path {
        node = child(node, name, *index).ok_or_else(missing)?;
    }
    let v = node
        .get_mut(last.0)
        .and_then(Item::as_value_mut)
        .ok_or_else(missing)?;
    let ok = match v {
        Value::Array(arr) if a.applies != Applies::Value => {
            arr.iter_mut().all(|e| set_number(e, a.applies, a.x))
        }
        other => set_number(other, a.applies, a.x),
    };
    if ok {
        Ok(())
    } else {
        Err(missing())
    }
}

fn remove_bands(node: &mut dyn TableLike) {
    let bands: Vec<String> = node
        .iter()
        .filter(|(k, i)| {
            k.ends_with(BAND_SUFFIX) && i.as_value().is_some_and(|v| v.is_inline_table())
        })
        .map(|(k, _)| k.to_string())
        .collect();
    for k in bands {
        node.remove(&k);
    }
    for (_, item) in node.iter_mut() {
        match item {
            Item::Table(t) => remove_bands(t),
            Item::ArrayOfTables(a) => a.iter_mut().for_each(|t| remove_bands(t)),
            Item::Value(Value::InlineTable(t)) => remove_bands(t),
            Item::Value(Value::Array(a)) => a
                .iter_mut()
                .filter_map(Value::as_inline_table_mut)
                .for_each(|t| remove_bands(t)),
            _ => {}
        }
    }
}

/// `text` of `file` with `assignments` written in and every band key removed.
pub fn apply(file: &str, text: &str, assignments: &[Assignment]) -> Result<String, SpecError> {
    let mut doc: DocumentMut =
        text.parse()
            .map_err(|e: toml_edit::TomlError| SpecError::Parse {
                file: file.to_string(),
                message: e.to_string(),
            })?;
    for a in assignments {
        apply_one(&mut doc, file, a)?;
    }
    remove_bands(doc.as_table_mut());
    Ok(doc.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = r#"
[hull]
mass_kg = 30100.0   # kept
mass_kg_band = { low = 29000.0, high = 31000.0, source = "s" }
[steering]
beta_poly = [-0.1, 0.2, 0.4]
beta_poly_band = { low = 0.5, high = 1.0, applies = "scale", source = "s" }
[[gear]]
efficiency = 0.99
[[gear]]
efficiency = 0.98
[elevation]
harmonics = [{ amplitude_m = 4.0 }, { amplitude_m = 1.5 }]
"#;

    #[test]
    fn values_are_set_scaled_and_shifted_and_bands_removed() {
        let out = apply(
            "t.toml",
            TEXT,
            &[
                Assignment {
                    key: "hull.mass_kg".into(),
                    applies: Applies::Value,
                    x: 29500.0,
                },
                Assignment {
                    key: "steering.beta_poly".into(),
                    applies: Applies::Scale,
                    x: 0.5,
                },
                Assignment {
                    key: "gear[1].efficiency".into(),
                    applies: Applies::Shift,
                    x: 0.01,
                },
                Assignment {
                    key: "elevation.harmonics[0].amplitude_m".into(),
                    applies: Applies::Scale,
                    x: 2.0,
                },
            ],
        )
        .unwrap();
        assert!(!out.contains("_band"), "{out}");
        assert!(out.contains("# kept"), "{out}");
        let v: toml::Value = toml::from_str(&out).unwrap();
        assert_eq!(v["hull"]["mass_kg"].as_float(), Some(29500.0));
        let beta: Vec<f64> = v["steering"]["beta_poly"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_float().unwrap())
            .collect();
        assert_eq!(beta, vec![-0.05, 0.1, 0.2]);
        assert_eq!(v["gear"][0]["efficiency"].as_float(), Some(0.99));
        assert!((v["gear"][1]["efficiency"].as_float().unwrap() - 0.99).abs() < 1e-15);
        assert_eq!(
            v["elevation"]["harmonics"][0]["amplitude_m"].as_float(),
            Some(8.0)
        );
    }

    #[test]
    fn a_missing_key_is_named() {
        let e = apply(
            "t.toml",
            TEXT,
            &[Assignment {
                key: "hull.nope".into(),
                applies: Applies::Value,
                x: 1.0,
            }],
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("t.toml") && e.contains("hull.nope"), "{e}");
    }
}
