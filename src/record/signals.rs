//! The signal list: what one recorded sample row holds.
//!
//! A run declares its signals once as a static slice of [`Signal`]s wrapped in a [`SignalSet`];
//! every sample is then a plain `&[f64]` with one value per signal, in the same order. The
//! recorder never looks at the values' meaning: the entity path places a signal in the tree, the
//! label and unit name it in plots and CSV headers.
//!
//! Entity paths are grouped by subsystem, first path segment first: `vehicle/`, `engine/`,
//! `transmission/`, `tracks/left/`, `tracks/right/`, `steering/`, `driver/`, `course/`,
//! `resistance/`, `fuel/`. The blueprint puts one tab per first segment in the order the
//! segments first appear in the set, so the set's order is the tab order.

use super::RecordError;

/// Entity of the look-ahead point's east coordinate, m. When a set holds both this and
/// [`LOOKAHEAD_Y_ENTITY`], the Rerun recorder also draws the point on the map and in 3-D.
pub const LOOKAHEAD_X_ENTITY: &str = "driver/lookahead_x";
/// Entity of the look-ahead point's north coordinate, m. See [`LOOKAHEAD_X_ENTITY`].
pub const LOOKAHEAD_Y_ENTITY: &str = "driver/lookahead_y";

/// First path segments the Rerun recorder reserves for geometry; a signal may not live there.
pub const RESERVED_ROOTS: [&str; 2] = ["map", "world"];

/// One recorded signal.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Signal {
    /// Entity path, e.g. `"engine/speed"`: lower-case segments of `[a-z0-9_]` joined by `/`.
    pub entity: &'static str,
    /// Human label for plots, e.g. `"engine speed"`.
    pub label: &'static str,
    /// Unit of the value as recorded, e.g. `"rpm"`, `"m/s"`, `"1"` for a ratio.
    pub unit: &'static str,
    /// The plot the signal shares with others, named by what the plot holds
    /// (`"tracks/torque"`), set with [`Signal::in_plot`]; `None` lets the Rerun recorder group
    /// it with the signals of its subsystem that share its unit.
    pub plot: Option<&'static str>,
}

impl Signal {
    /// A signal descriptor (usable in `const` signal tables).
    pub const fn new(entity: &'static str, label: &'static str, unit: &'static str) -> Self {
        Self {
            entity,
            label,
            unit,
            plot: None,
        }
    }

    /// The same signal drawn in the plot `plot`: a path under the signal's subsystem, named by
    /// what the plot holds (`"tracks/torque"` for the sprocket and brake torques of both
    /// tracks). Every signal of one plot must have the same unit (they share one value axis).
    pub const fn in_plot(self, plot: &'static str) -> Self {
        Self {
            plot: Some(plot),
            ..self
        }
    }

    /// The subsystem group: the first path segment (`"tracks"` for `"tracks/left/speed"`).
    pub fn group(&self) -> &'static str {
        self.entity.split('/').next().unwrap_or(self.entity)
    }

    /// The display name used in plot legends: `"engine speed [rpm]"`.
    pub fn display_name(&self) -> String {
        format!("{} [{}]", self.label, self.unit)
    }

    /// The CSV column header: `"engine/speed [rpm]"` (entity keeps it unique and parseable).
    pub fn csv_header(&self) -> String {
        format!("{} [{}]", self.entity, self.unit)
    }
}

/// The ordered list of signals of one run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SignalSet {
    signals: &'static [Signal],
}

impl SignalSet {
    /// Wraps a static signal table. Call [`SignalSet::validate`] (recorders do in `begin`).
    pub const fn new(signals: &'static [Signal]) -> Self {
        Self { signals }
    }

    /// The signals in row order.
    pub fn signals(&self) -> &'static [Signal] {
        self.signals
    }

    /// Number of values in one sample row.
    pub fn len(&self) -> usize {
        self.signals.len()
    }

    /// True when the set has no signals.
    pub fn is_empty(&self) -> bool {
        self.signals.is_empty()
    }

    /// Row index of the signal with this entity path, if present.
    pub fn index_of(&self, entity: &str) -> Option<usize> {
        self.signals.iter().position(|s| s.entity == entity)
    }

    /// The subsystem groups in order of first appearance.
    pub fn groups(&self) -> Vec<&'static str> {
        let mut groups: Vec<&'static str> = Vec::new();
        for s in self.signals {
            if !groups.contains(&s.group()) {
                groups.push(s.group());
            }
        }
        groups
    }

    /// Checks that every entity path is well formed, unique, outside the reserved roots, and
    /// not a path prefix of another signal (a plot of `a/b/**` would otherwise swallow `a/b/c`);
    /// and that every plot name ([`Signal::in_plot`]) is a path under its signals' subsystem
    /// that is no signal's path nor nests with one, shared only by signals of one unit.
    pub fn validate(&self) -> Result<(), RecordError> {
        let bad = |entity: &str, reason: &str| RecordError::BadSignal {
            entity: entity.to_owned(),
            reason: reason.to_owned(),
        };
        let nested = |a: &str, b: &str| {
            b.len() > a.len() && b.starts_with(a) && b.as_bytes()[a.len()] == b'/'
        };
        for (i, s) in self.signals.iter().enumerate() {
            if let Some(plot) = s.plot {
                if !is_entity_path(plot) || plot.split('/').next() != Some(s.group()) {
                    return Err(bad(
                        s.entity,
                        &format!(
                            "plot `{plot}`: expected a path of [a-z0-9_] segments under `{}/`",
                            s.group()
                        ),
                    ));
                }
                if let Some(o) = self
                    .signals
                    .iter()
                    .find(|o| o.entity == plot || nested(o.entity, plot) || nested(plot, o.entity))
                {
                    return Err(bad(
                        s.entity,
                        &format!("plot `{plot}` would clash with the signal `{}`", o.entity),
                    ));
                }
                if let Some(q) = self
                    .signals
                    .iter()
                    .filter_map(|o| o.plot)
                    .find(|&q| nested(q, plot) || nested(plot, q))
                {
                    return Err(bad(
                        s.entity,
                        &format!("plot `{plot}` nests with the plot `{q}`"),
                    ));
                }
                if let Some(o) = self
                    .signals
                    .iter()
                    .find(|o| o.plot == Some(plot) && o.unit != s.unit)
                {
                    return Err(bad(
                        s.entity,
                        &format!(
                            "plot `{plot}` holds `{}` in {} and this signal in {}; a plot has one unit",
                            o.entity, o.unit, s.unit
                        ),
                    ));
                }
            }
            if !is_entity_path(s.entity) {
                return Err(bad(
                    s.entity,
                    "expected lower-case segments of [a-z0-9_] joined by '/'",
                ));
            }
            if RESERVED_ROOTS.contains(&s.group()) {
                return Err(bad(s.entity, "the roots `map/` and `world/` hold geometry"));
            }
            if s.label.is_empty() || s.unit.is_empty() {
                return Err(bad(s.entity, "label and unit must not be empty"));
            }
            for other in &self.signals[i + 1..] {
                if other.entity == s.entity {
                    return Err(bad(s.entity, "appears twice in the signal set"));
                }
                if nested(s.entity, other.entity) || nested(other.entity, s.entity) {
                    return Err(bad(
                        s.entity,
                        &format!("is a path prefix of (or nested under) `{}`", other.entity),
                    ));
                }
            }
        }
        Ok(())
    }
}

/// True for lower-case segments of `[a-z0-9_]` joined by `/` (no empty segment).
pub(crate) fn is_entity_path(path: &str) -> bool {
    !path.is_empty()
        && path.split('/').all(|seg| {
            !seg.is_empty()
                && seg
                    .bytes()
                    .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'_')
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &[Signal] = &[
        Signal::new("engine/speed", "engine speed", "rpm"),
        Signal::new("tracks/left/speed", "left track speed", "m/s"),
        Signal::new("tracks/right/speed", "right track speed", "m/s"),
        Signal::new("engine/torque", "engine torque", "N m"),
    ];

    #[test]
    fn groups_follow_first_appearance() {
        let set = SignalSet::new(GOOD);
        assert_eq!(set.groups(), vec!["engine", "tracks"]);
        assert_eq!(set.index_of("tracks/right/speed"), Some(2));
        assert_eq!(set.index_of("nope"), None);
        assert!(set.validate().is_ok());
    }

    #[test]
    fn rejects_duplicates_nesting_reserved_and_bad_names() {
        const DUP: &[Signal] = &[Signal::new("a/b", "x", "1"), Signal::new("a/b", "y", "1")];
        const NEST: &[Signal] = &[Signal::new("a/b", "x", "1"), Signal::new("a/b/c", "y", "1")];
        const RES: &[Signal] = &[Signal::new("map/x", "x", "1")];
        const CAPS: &[Signal] = &[Signal::new("Engine/speed", "x", "1")];
        const EMPTY_SEG: &[Signal] = &[Signal::new("engine//speed", "x", "1")];
        const NO_UNIT: &[Signal] = &[Signal::new("engine/speed", "x", "")];
        for (table, what) in [
            (DUP, "twice"),
            (NEST, "prefix"),
            (RES, "geometry"),
            (CAPS, "lower-case"),
            (EMPTY_SEG, "lower-case"),
            (NO_UNIT, "unit"),
        ] {
            let err = SignalSet::new(table).validate().unwrap_err().to_string();
            assert!(err.contains(what), "{err} should mention {what}");
        }
        const PLOT_OUTSIDE: &[Signal] = &[Signal::new("a/b", "x", "1").in_plot("c/d")];
        const PLOT_IS_SIGNAL: &[Signal] = &[
            Signal::new("a/b", "x", "1").in_plot("a/c"),
            Signal::new("a/c", "y", "1"),
        ];
        const PLOT_UNITS: &[Signal] = &[
            Signal::new("a/b", "x", "1").in_plot("a/p"),
            Signal::new("a/c", "y", "m").in_plot("a/p"),
        ];
        const PLOT_NESTS: &[Signal] = &[
            Signal::new("a/b", "x", "1").in_plot("a/p"),
            Signal::new("a/c", "y", "m").in_plot("a/p/q"),
        ];
        for (table, what) in [
            (PLOT_OUTSIDE, "under `a/`"),
            (PLOT_IS_SIGNAL, "clash with the signal `a/c`"),
            (PLOT_UNITS, "one unit"),
            (PLOT_NESTS, "nests with the plot"),
        ] {
            let err = SignalSet::new(table).validate().unwrap_err().to_string();
            assert!(err.contains(what), "{err} should mention {what}");
        }
        const PLOT_OK: &[Signal] = &[
            Signal::new("a/b", "x", "1").in_plot("a/p"),
            Signal::new("a/c", "y", "1").in_plot("a/p"),
        ];
        assert!(SignalSet::new(PLOT_OK).validate().is_ok());
        // Sharing a prefix string without nesting is fine.
        const SIBLINGS: &[Signal] = &[Signal::new("a/b", "x", "1"), Signal::new("a/bc", "y", "1")];
        assert!(SignalSet::new(SIBLINGS).validate().is_ok());
    }
}
