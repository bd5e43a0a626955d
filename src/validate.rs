//! Spec validation: every value is checked on load, and a bad one gets an error that names the
//! file, the key and what was expected. Nothing here panics.

use thiserror::Error;

/// A problem with an input specification file (vehicle, course, driver).
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SpecError {
    /// The file could not be read or parsed as TOML.
    #[error("{file}: {message}")]
    Parse {
        /// File name (or `<embedded ...>` for a built-in default).
        file: String,
        /// What the parser said, with its line and column.
        message: String,
    },
    /// A key holds a value outside what the model accepts.
    #[error("{file}: key `{key}`: {message}")]
    Invalid {
        /// File name.
        file: String,
        /// Dotted key path, e.g. `engine.inertia_kgm2`.
        key: String,
        /// What was found and what was expected.
        message: String,
    },
}

/// Collects the location of the spec being checked so each check can name it.
#[derive(Debug, Clone)]
pub struct Checker<'a> {
    file: &'a str,
    prefix: String,
}

impl<'a> Checker<'a> {
    /// A checker for `file` at the top level.
    pub fn new(file: &'a str) -> Self {
        Self {
            file,
            prefix: String::new(),
        }
    }

    /// A checker for the table `name` below this one.
    pub fn sub(&self, name: &str) -> Checker<'a> {
        Checker {
            file: self.file,
            prefix: self.key(name),
        }
    }

    /// The file this checker names.
    pub fn file(&self) -> &str {
        self.file
    }

    /// The dotted key path of `name` below this checker.
    pub fn key(&self, name: &str) -> String {
        if self.prefix.is_empty() {
            name.to_string()
        } else {
            format!("{}.{}", self.prefix, name)
        }
    }

    /// An [`SpecError::Invalid`] for `name` with `message`.
    pub fn error(&self, name: &str, message: impl Into<String>) -> SpecError {
        SpecError::Invalid {
            file: self.file.to_string(),
            key: self.key(name),
            message: message.into(),
        }
    }

    /// `value` must be finite and strictly positive.
    pub fn positive(&self, name: &str, value: f64) -> Result<(), SpecError> {
        if value.is_finite() && value > 0.0 {
            Ok(())
        } else {
            Err(self.error(name, format!("must be a finite number > 0, found {value}")))
        }
    }

    /// `value` must be finite and not negative.
    pub fn non_negative(&self, name: &str, value: f64) -> Result<(), SpecError> {
        if value.is_finite() && value >= 0.0 {
            Ok(())
        } else {
            Err(self.error(name, format!("must be a finite number >= 0, found {value}")))
        }
    }

    /// `value` must be finite and in `[lo, hi]`.
    pub fn in_range(&self, name: &str, value: f64, lo: f64, hi: f64) -> Result<(), SpecError> {
        if value.is_finite() && (lo..=hi).contains(&value) {
            Ok(())
        } else {
            Err(self.error(name, format!("must be in [{lo}, {hi}], found {value}")))
        }
    }

    /// `values` must be finite and strictly increasing, with at least `min_len` entries.
    pub fn increasing(&self, name: &str, values: &[f64], min_len: usize) -> Result<(), SpecError> {
        if values.len() < min_len {
            return Err(self.error(
                name,
                format!("needs at least {min_len} entries, found {}", values.len()),
            ));
        }
        for (i, w) in values.windows(2).enumerate() {
            if !(w[0].is_finite() && w[1].is_finite() && w[1] > w[0]) {
                return Err(self.error(
                    name,
                    format!(
                        "must be finite and strictly increasing; entries {} and {} are {} and {}",
                        i,
                        i + 1,
                        w[0],
                        w[1]
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// Parses TOML text into `T`, naming `file` in the error (the TOML error carries line and column).
/// Band keys (`NAME_band = { ... }`, see [`crate::bands`]) are checked and stripped first, so
/// the spec structs never see them. The text is parsed once where the bands can be removed from
/// the parsed document ([`crate::bands::syntax::deserialize_without_bands`]); otherwise, and for
/// every error, the stripped text is parsed again, so errors point into the file as written.
pub fn parse_toml<T: serde::de::DeserializeOwned>(file: &str, text: &str) -> Result<T, SpecError> {
    if let Some(value) = crate::bands::syntax::deserialize_without_bands(file, text)? {
        return Ok(value);
    }
    parse_stripped_toml(file, text)
}

/// [`parse_toml`] by stripping the bands from the text ([`crate::bands::syntax::strip`]) and
/// parsing what is left.
fn parse_stripped_toml<T: serde::de::DeserializeOwned>(
    file: &str,
    text: &str,
) -> Result<T, SpecError> {
    let text = crate::bands::syntax::strip(file, text)?;
    toml::from_str(&text).map_err(|e| SpecError::Parse {
        file: file.to_string(),
        message: e.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_name_file_and_dotted_key() {
        let c = Checker::new("v.toml").sub("engine");
        let e = c.positive("inertia_kgm2", -1.0).unwrap_err();
        let s = e.to_string();
        assert!(
            s.contains("v.toml") && s.contains("engine.inertia_kgm2") && s.contains("-1"),
            "{s}"
        );
        assert!(c.positive("x", f64::NAN).is_err());
        assert!(c.in_range("x", 0.5, 0.0, 1.0).is_ok());
        assert!(c.increasing("x", &[1.0, 1.0], 2).is_err());
        assert!(c.increasing("x", &[1.0], 2).is_err());
    }

    #[test]
    fn parse_errors_carry_the_file() {
        #[derive(serde::Deserialize, Debug)]
        #[allow(dead_code)]
        struct S {
            a: f64,
        }
        let e = parse_toml::<S>("bad.toml", "a = \"x\"").unwrap_err();
        assert!(e.to_string().starts_with("bad.toml"), "{e}");
    }
}
