//! Finding, checking and stripping the `NAME_band = { ... }` keys of a TOML file.
//!
//! Stripping blanks each band's `key = { ... }` with spaces in place (newlines kept), so the
//! parser's line and column in a later error still point into the file as written.

use std::borrow::Cow;
use std::ops::Range;

use serde::de::DeserializeOwned;
use toml_edit::{DocumentMut, ImDocument, Item, Table, TableLike, Value};

use super::{Applies, Distribution, Parameter};
use crate::validate::SpecError;

/// The suffix that makes a key a band.
pub const BAND_SUFFIX: &str = "_band";

/// The fields a band may have.
const FIELDS: [&str; 6] = ["low", "high", "distribution", "applies", "source", "name"];

/// One band found in a file, with where its text sits.
#[derive(Debug, Clone, PartialEq)]
pub struct Found {
    /// The checked band.
    pub parameter: Parameter,
    /// Byte range of `key = { ... }` in the text.
    pub span: Range<usize>,
}

/// The number (or numbers) a band belongs to.
fn numbers(item: Option<&Item>) -> Option<Vec<f64>> {
    let v = item?.as_value()?;
    let num = |v: &Value| v.as_float().or_else(|| v.as_integer().map(|i| i as f64));
    if let Some(x) = num(v) {
        return Some(vec![x]);
    }
    let a = v.as_array()?;
    a.iter().map(num).collect::<Option<Vec<f64>>>()
}

fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}

/// Reads and checks one band's inline table.
fn read_band(
    file: &str,
    base_key: &str,
    band: &toml_edit::InlineTable,
    base: Option<&Item>,
) -> Result<Parameter, SpecError> {
    let band_key = format!("{base_key}{BAND_SUFFIX}");
    let err = |m: String| SpecError::Invalid {
        file: file.to_string(),
        key: band_key.clone(),
        message: m,
    };
    for (k, _) in band.iter() {
        if !FIELDS.contains(&k) {
            return Err(err(format!(
                "unknown field `{k}`; a band has {}",
                FIELDS.join(", ")
            )));
        }
    }
    let num = |k: &str| -> Result<f64, SpecError> {
        let v = band
            .get(k)
            .ok_or_else(|| err(format!("needs `{k}` (a number)")))?;
        v.as_float()
            .or_else(|| v.as_integer().map(|i| i as f64))
            .filter(|x| x.is_finite())
            .ok_or_else(|| err(format!("`{k}` must be a finite number")))
    };
    let text = |k: &str| -> Result<Option<String>, SpecError> {
        match band.get(k) {
            None => Ok(None),
            Some(v) => v
                .as_str()
                .map(|s| Some(s.to_string()))
                .ok_or_else(|| err(format!("`{k}` must be a string"))),
        }
    };
    let (low, high) = (num("low")?, num("high")?);
    let distribution = match text("distribution")? {
        None => Distribution::Uniform,
        Some(s) => Distribution::parse(&s).ok_or_else(|| {
            err(format!(
                "distribution `{s}` is not one of uniform, triangular, normal, lognormal"
            ))
        })?,
    };
    let applies = match text("applies")? {
        None => Applies::Value,
        Some(s) => Applies::parse(&s)
            .ok_or_else(|| err(format!("applies `{s}` is not one of value, scale, shift")))?,
    };
    let source = text("source")?
        .filter(|s| !s.trim().is_empty())
        .ok_or_else(|| {
            err(
                "needs `source`: a tag citation from docs/sources.md or `estimate: reasoning`"
                    .into(),
            )
        })?;
    let values = numbers(base).ok_or_else(|| {
        err(format!(
            "belongs to `{base_key}`, which must be a number{} in the same table",
            if applies == Applies::Value {
                ""
            } else {
                " or an array of numbers"
            }
        ))
    })?;
    if applies == Applies::Value && values.len() != 1 {
        return Err(err(format!(
            "`{base_key}` is an array: give `applies = \"scale\"` or `\"shift\"`"
        )));
    }
    if low > high {
        return Err(err(format!("low {low} is above high {high}")));
    }
    if distribution == Distribution::Lognormal && low <= 0.0 {
        return Err(err(format!("a lognormal band needs low > 0, found {low}")));
    }
    let nominal = applies.neutral(values[0]);
    if !(low..=high).contains(&nominal) {
        let what = match applies {
            Applies::Value => "the value",
            Applies::Scale => "the neutral factor",
            Applies::Shift => "the neutral offset",
        };
        return Err(err(format!(
            "{what} {nominal} of `{base_key}` lies outside the band [{low}, {high}]"
        )));
    }
    Ok(Parameter {
        name: text("name")?.unwrap_or_else(|| base_key.to_string()),
        file: file.to_string(),
        key: base_key.to_string(),
        nominal,
        low,
        high,
        distribution,
        applies,
        source,
    })
}

fn walk(
    file: &str,
    node: &dyn TableLike,
    prefix: &str,
    out: &mut Vec<Found>,
) -> Result<(), SpecError> {
    for (k, item) in node.iter() {
        let nested = matches!(
            item,
            Item::Table(_)
                | Item::ArrayOfTables(_)
                | Item::Value(Value::InlineTable(_) | Value::Array(_))
        );
        if !nested && !k.ends_with(BAND_SUFFIX) {
            // neither a band nor anything that can hold one (`walk_item` would find nothing)
            continue;
        }
        let path = join(prefix, k);
        if let Some(base) = k.strip_suffix(BAND_SUFFIX) {
            if let Some(band) = item.as_value().and_then(Value::as_inline_table) {
                let base_key = join(prefix, base);
                let parameter = read_band(file, &base_key, band, node.get(base))?;
                let start = node.key(k).and_then(|key| key.span()).map(|s| s.start);
                let end = item.span().map(|s| s.end);
                let (Some(start), Some(end)) = (start, end) else {
                    // a band inside a dotted key or built in memory has no span to blank
                    return Err(SpecError::Invalid {
                        file: file.to_string(),
                        key: path,
                        message: "a band must be written `KEY_band = { ... }` on its own line"
                            .into(),
                    });
                };
                out.push(Found {
                    parameter,
                    span: start..end,
                });
                continue;
            }
            if item.is_table() || item.is_array_of_tables() {
                return Err(SpecError::Invalid {
                    file: file.to_string(),
                    key: path,
                    message: "a band must be an inline table `KEY_band = { low = .., high = .., \
                              source = \"..\" }`"
                        .into(),
                });
            }
        }
        walk_item(file, item, &path, out)?;
    }
    Ok(())
}

fn walk_item(file: &str, item: &Item, path: &str, out: &mut Vec<Found>) -> Result<(), SpecError> {
    match item {
        Item::Table(t) => walk(file, t, path, out),
        Item::ArrayOfTables(a) => {
            for (i, t) in a.iter().enumerate() {
                walk(file, t, &format!("{path}[{i}]"), out)?;
            }
            Ok(())
        }
        Item::Value(Value::InlineTable(t)) => walk(file, t, path, out),
        Item::Value(Value::Array(a)) => {
            for (i, v) in a.iter().enumerate() {
                if let Some(t) = v.as_inline_table() {
                    walk(file, t, &format!("{path}[{i}]"), out)?;
                }
            }
            Ok(())
        }
        _ => Ok(()),
    }
}

/// Every band of `text` (file `file`), checked, in file order. Text that is not TOML has none
/// (the spec loader reports the parse error).
pub fn find(file: &str, text: &str) -> Result<Vec<Found>, SpecError> {
    if !text.contains(BAND_SUFFIX) {
        return Ok(Vec::new());
    }
    let Ok(doc) = ImDocument::parse(text) else {
        return Ok(Vec::new());
    };
    find_in(file, text, doc.as_table())
}

/// [`find`] on `root`, the parsed document of `text`.
fn find_in(file: &str, text: &str, root: &Table) -> Result<Vec<Found>, SpecError> {
    if !text.contains(BAND_SUFFIX) {
        return Ok(Vec::new());
    }
    let mut out = Vec::new();
    walk(file, root, "", &mut out)?;
    out.sort_by_key(|f| f.span.start);
    Ok(out)
}

/// The bands of `text` as parameters.
pub fn parameters(file: &str, text: &str) -> Result<Vec<Parameter>, SpecError> {
    Ok(find(file, text)?.into_iter().map(|f| f.parameter).collect())
}

/// `text` with every band key blanked in place (checked first). Text without bands comes back
/// borrowed.
pub fn strip<'a>(file: &str, text: &'a str) -> Result<Cow<'a, str>, SpecError> {
    let found = find(file, text)?;
    if found.is_empty() {
        return Ok(Cow::Borrowed(text));
    }
    let mut bytes = text.as_bytes().to_vec();
    for f in &found {
        for b in &mut bytes[f.span.clone()] {
            if *b != b'\n' && *b != b'\r' {
                *b = b' ';
            }
        }
    }
    // Only whole UTF-8 sequences inside the spans were replaced by ASCII spaces.
    Ok(Cow::Owned(
        String::from_utf8(bytes).expect("blanking whole key-value spans keeps UTF-8"),
    ))
}

/// `text` deserialised with its bands removed, from one parse: the same value as [`strip`]
/// followed by `toml::from_str`, and the same band errors (checked first, by [`find`]'s walk).
///
/// `Ok(None)` where that one parse cannot stand for the two: text that is not TOML, a value
/// that does not deserialise (so the caller's error, with its line and column, comes from the
/// stripped text as before), or a band that stripping does not simply delete (one inside an
/// inline table or a dotted key, or not alone on its lines).
pub fn deserialize_without_bands<T: DeserializeOwned>(
    file: &str,
    text: &str,
) -> Result<Option<T>, SpecError> {
    let Some(doc) = document_without_bands(file, text)? else {
        return Ok(None);
    };
    Ok(toml_edit::de::from_document(doc).ok())
}

/// [`deserialize_without_bands`] into three types from one parse of `text` (a vehicle file read
/// for three sets of tables): each value the one `deserialize_without_bands` gives, `Ok(None)`
/// where that would be `Ok(None)` for any of them, the same band errors.
pub fn deserialize_three_without_bands<
    A: DeserializeOwned,
    B: DeserializeOwned,
    C: DeserializeOwned,
>(
    file: &str,
    text: &str,
) -> Result<Option<(A, B, C)>, SpecError> {
    let Some(doc) = document_without_bands(file, text)? else {
        return Ok(None);
    };
    // Each deserialisation consumes a document; copying the parsed one costs less than parsing.
    let a = toml_edit::de::from_document(doc.clone()).ok();
    let b = toml_edit::de::from_document(doc.clone()).ok();
    let c = toml_edit::de::from_document(doc).ok();
    Ok(a.zip(b).zip(c).map(|((a, b), c)| (a, b, c)))
}

/// `text` parsed, its bands checked ([`find_in`]) and removed: `Ok(None)` where the document
/// without them is not what stripping the text gives (see [`deserialize_without_bands`]).
fn document_without_bands(file: &str, text: &str) -> Result<Option<DocumentMut>, SpecError> {
    let Ok(doc) = ImDocument::parse(text) else {
        return Ok(None);
    };
    let found = find_in(file, text, doc.as_table())?;
    if !found.iter().all(|f| alone_on_its_lines(text, &f.span)) {
        return Ok(None);
    }
    let mut root = doc.into_table();
    if remove_bands(&mut root) != Some(found.len()) {
        return Ok(None);
    }
    Ok(Some(DocumentMut::from(root)))
}

/// Whether only blanks (and a comment after) share the lines of `span` in `text`: blanking
/// such a key-value leaves lines of blanks, so the stripped text parses to the same document
/// less that key.
fn alone_on_its_lines(text: &str, span: &Range<usize>) -> bool {
    let blank = |c: char| c == ' ' || c == '\t';
    let (Some(before), Some(after)) = (text.get(..span.start), text.get(span.end..)) else {
        return false;
    };
    let line_start = before.rsplit('\n').next().unwrap_or("");
    let line_end = after.split('\n').next().unwrap_or("");
    let rest = line_end.trim_start_matches(blank);
    line_start.chars().all(blank) && (rest.is_empty() || rest == "\r" || rest.starts_with('#'))
}

/// Removes every band key (as [`walk`] finds them) from the standard tables and arrays of
/// tables under `table`: the number removed, or `None` for a band in a dotted-key table. Bands
/// inside values (inline tables, arrays) are not visited.
fn remove_bands(table: &mut Table) -> Option<usize> {
    let bands: Vec<String> = table
        .iter()
        .filter(|(k, item)| {
            k.ends_with(BAND_SUFFIX) && item.as_value().and_then(Value::as_inline_table).is_some()
        })
        .map(|(k, _)| k.to_string())
        .collect();
    if !bands.is_empty() && table.is_dotted() {
        return None;
    }
    for k in &bands {
        table.remove(k);
    }
    let mut removed = bands.len();
    for (_, item) in table.iter_mut() {
        match item {
            Item::Table(t) => removed += remove_bands(t)?,
            Item::ArrayOfTables(a) => {
                for t in a.iter_mut() {
                    removed += remove_bands(t)?;
                }
            }
            _ => {}
        }
    }
    Some(removed)
}

#[cfg(test)]
mod tests {
    use super::*;

    const FIXTURE: &str = r#"
name = "fixture"
[hull]
mass_kg = 30100.0       # a comment stays
mass_kg_band = { low = 29000.0, high = 31500, source = "[@fm-3-22.1] combat mass spread" }
[steering]
beta_poly = [-0.075, 0.241, 0.026]
beta_poly_band = { low = 0.55, high = 1.0, applies = "scale", distribution = "triangular", source = "estimate: partial stick" }
[[gear]]
efficiency = 0.99
efficiency_band = { low = 0.98, high = 0.995, name = "gear_eff", source = "estimate: one mesh" }
"#;

    #[test]
    fn finds_every_band_with_its_key_and_nominal() {
        let p = parameters("f.toml", FIXTURE).unwrap();
        assert_eq!(p.len(), 3);
        assert_eq!(p[0].key, "hull.mass_kg");
        assert_eq!(p[0].nominal, 30100.0);
        assert_eq!(p[0].high, 31500.0);
        assert_eq!(p[0].distribution, Distribution::Uniform);
        assert_eq!(p[1].key, "steering.beta_poly");
        assert_eq!(p[1].applies, Applies::Scale);
        assert_eq!(p[1].nominal, 1.0);
        assert_eq!(p[1].distribution, Distribution::Triangular);
        assert_eq!(p[2].key, "gear[0].efficiency");
        assert_eq!(p[2].name, "gear_eff");
        assert_eq!(p[2].file, "f.toml");
    }

    #[test]
    fn strip_keeps_lines_and_every_other_key() {
        let s = strip("f.toml", FIXTURE).unwrap();
        assert_eq!(s.lines().count(), FIXTURE.lines().count());
        assert!(!s.contains("_band"), "{s}");
        assert!(s.contains("mass_kg = 30100.0       # a comment stays"));
        let v: toml::Value = toml::from_str(&s).unwrap();
        assert_eq!(v["hull"]["mass_kg"].as_float(), Some(30100.0));
        assert_eq!(v["hull"].as_table().unwrap().len(), 1);
        // no band: the text comes back as it was
        assert!(matches!(
            strip("g.toml", "a = 1\n").unwrap(),
            Cow::Borrowed("a = 1\n")
        ));
    }

    /// The value `text` strips and parses to, the old way.
    fn stripped_value(text: &str) -> Result<toml::Value, String> {
        let s = strip("f.toml", text).map_err(|e| e.to_string())?;
        toml::from_str(&s).map_err(|e| e.to_string())
    }

    #[test]
    fn one_parse_gives_the_stripped_value() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut texts: Vec<String> = [
            "vehicles/bradley-m2a2.toml",
            "courses/munson.toml",
            "drivers/pid-follower.toml",
            "calibration/prior.toml",
        ]
        .iter()
        .map(|f| std::fs::read_to_string(root.join(f)).unwrap())
        .collect();
        texts.push(FIXTURE.to_string());
        for text in &texts {
            let one = deserialize_without_bands::<toml::Value>("f.toml", text).unwrap();
            assert_eq!(one, Some(stripped_value(text).unwrap()));
        }
    }

    #[test]
    fn bands_stripping_does_not_simply_delete_take_the_stripped_text() {
        for text in [
            // in an inline table: the blanked text keeps a comma
            "a = { x = 1.0, x_band = { low = 0.0, high = 2.0, source = \"s\" } }\n",
            // in a dotted key
            "[a]\nb.x = 1.0\nb.x_band = { low = 0.0, high = 2.0, source = \"s\" }\n",
            // not TOML
            "a = = 1\n",
            // spelled with an escape: not seen as a band
            "x = 1.0\n\"x\\u005fband\" = { low = 0.0, high = 2.0, source = \"s\" }\n",
        ] {
            match deserialize_without_bands::<toml::Value>("f.toml", text) {
                Ok(None) => {}
                Err(e) => assert_eq!(Err(e), strip("f.toml", text), "{text}"),
                Ok(Some(v)) => panic!("{text} gave {v:?}"),
            }
        }
        // a band error is the same either way
        let text = "[a]\nx = 3.0\nx_band = { low = 0.0, high = 2.0, source = \"s\" }\n";
        assert_eq!(
            deserialize_without_bands::<toml::Value>("f.toml", text).unwrap_err(),
            strip("f.toml", text).unwrap_err()
        );
    }

    fn error(text: &str) -> String {
        strip("bad.toml", text).unwrap_err().to_string()
    }

    #[test]
    fn bad_bands_are_errors_naming_file_and_key() {
        let e = error("[a]\nx = 1.0\nx_band = { low = 2.0, high = 0.5, source = \"s\" }\n");
        assert!(
            e.contains("bad.toml") && e.contains("a.x_band") && e.contains("above high"),
            "{e}"
        );
        let e = error("[a]\nx = 3.0\nx_band = { low = 0.0, high = 2.0, source = \"s\" }\n");
        assert!(
            e.contains("a.x_band") && e.contains("outside the band"),
            "{e}"
        );
        let e = error("[a]\nx_band = { low = 0.0, high = 2.0, source = \"s\" }\n");
        assert!(
            e.contains("a.x_band") && e.contains("must be a number"),
            "{e}"
        );
        let e = error("[a]\nx = 1.0\nx_band = { low = 0.0, high = 2.0 }\n");
        assert!(e.contains("needs `source`"), "{e}");
        let e = error("[a]\nx = 1.0\nx_band = { low = 0, high = 2, source = \"s\", lo = 1 }\n");
        assert!(e.contains("unknown field `lo`"), "{e}");
        let e = error("[a]\nx = [1.0, 2.0]\nx_band = { low = 0, high = 2, source = \"s\" }\n");
        assert!(e.contains("is an array"), "{e}");
        let e = error(
            "[a]\nx = 1.0\nx_band = { low = 0.0, high = 2, distribution = \"beta\", source = \"s\" }\n",
        );
        assert!(e.contains("distribution `beta`"), "{e}");
        let e = error("[a]\nx = 1.0\n[a.x_band]\nlow = 0.0\n");
        assert!(e.contains("a.x_band") && e.contains("inline table"), "{e}");
    }
}
