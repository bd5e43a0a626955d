//! CSV centreline import.
//!
//! ```text
//! # Free text: where the points come from (kept as the course's provenance).
//! # name: my-course          (optional directive: course name; default the file stem)
//! # closed: true             (optional directive: loop or not; default detected)
//! easting_m,northing_m,elevation_m
//! 0.0,0.0,12.1
//! 1.0,0.02,12.1
//! ```
//!
//! Lines starting with `#` are comments (read by the `csv` crate's comment support; the leading
//! block is collected here as provenance). The header must name the three columns (any order,
//! extra columns ignored). Every value must be a finite number.

use super::error::{CourseError, PointRef};
use super::track::Track;

/// The column names of the header.
pub const CSV_COLUMNS: [&str; 3] = ["easting_m", "northing_m", "elevation_m"];

/// Byte offsets of line starts.
fn line_starts(text: &str) -> Vec<usize> {
    std::iter::once(0)
        .chain(text.match_indices('\n').map(|(i, _)| i + 1))
        .collect()
}

/// Line (1-based) of the record whose reading began at `byte`: the csv reader's position points
/// at the start of any comment or blank lines before the record, so skip those.
fn record_line(text: &str, starts: &[usize], byte: usize) -> u64 {
    let mut line = starts.partition_point(|&s| s <= byte).max(1);
    while line <= starts.len() {
        let a = starts[line - 1];
        let b = starts.get(line).copied().unwrap_or(text.len());
        let l = text[a..b].trim_end_matches(['\n', '\r']);
        if !(l.starts_with('#') || l.trim().is_empty()) {
            break;
        }
        line += 1;
    }
    line as u64
}

/// What the comment lines before the header say.
struct HeaderComments {
    /// Free text (provenance).
    source: String,
    /// `# name:` directive.
    name: Option<String>,
    /// `# closed:` directive.
    closed: Option<bool>,
    /// A `# closed:` directive with a bad value: (line, value).
    bad: Option<(u64, String)>,
}

/// Provenance and directives from the comment lines before the header.
fn header_comments(text: &str) -> HeaderComments {
    let mut source = Vec::new();
    let (mut name, mut closed, mut bad) = (None, None, None);
    for (i, line) in text.lines().enumerate() {
        let t = line.trim_end();
        if t.trim().is_empty() {
            continue;
        }
        let Some(c) = t.strip_prefix('#') else { break };
        let c = c.trim();
        let lower = c.to_ascii_lowercase();
        if lower.starts_with("name:") {
            name = Some(c["name:".len()..].trim().to_string());
        } else if let Some(v) = lower.strip_prefix("closed:") {
            match v.trim() {
                "true" | "yes" => closed = Some(true),
                "false" | "no" => closed = Some(false),
                other => bad = Some((i as u64 + 1, other.to_string())),
            }
        } else {
            source.push(c.to_string());
        }
    }
    HeaderComments {
        source: source.join("\n"),
        name,
        closed,
        bad,
    }
}

/// Reads CSV `text` from `file` (named in errors) into a [`Track`].
pub fn read_csv(file: &str, text: &str) -> Result<Track, CourseError> {
    let starts = line_starts(text);
    let HeaderComments {
        source,
        name,
        closed,
        bad,
    } = header_comments(text);
    if let Some((line, value)) = bad {
        return Err(CourseError::Csv {
            file: file.to_string(),
            at: PointRef::Line(line),
            message: format!("`# closed:` must be true or false, found `{value}`"),
        });
    }
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .flexible(true)
        .has_headers(false)
        .from_reader(text.as_bytes());
    let csv_err = |e: csv::Error| {
        let line = e
            .position()
            .map(|p| record_line(text, &starts, p.byte() as usize))
            .unwrap_or(0);
        CourseError::Csv {
            file: file.to_string(),
            at: PointRef::Line(line),
            message: e.to_string(),
        }
    };
    let mut records = rdr.records();
    let Some(header) = records.next() else {
        return Err(CourseError::Empty {
            file: file.to_string(),
            needed: super::track::MIN_TRACK_POINTS,
        });
    };
    let header = header.map_err(csv_err)?;
    let hline = header
        .position()
        .map(|p| record_line(text, &starts, p.byte() as usize))
        .unwrap_or(1);
    let col = |name: &str| header.iter().position(|h| h.eq_ignore_ascii_case(name));
    let cols: Vec<Option<usize>> = CSV_COLUMNS.iter().map(|c| col(c)).collect();
    if cols.iter().any(Option::is_none) {
        return Err(CourseError::MissingHeader {
            file: file.to_string(),
            at: PointRef::Line(hline),
            found: header.iter().collect::<Vec<_>>().join(","),
        });
    }
    let cols: Vec<usize> = cols.into_iter().flatten().collect();
    let mut points = Vec::new();
    let mut refs = Vec::new();
    for rec in records {
        let rec = rec.map_err(csv_err)?;
        let line = rec
            .position()
            .map(|p| record_line(text, &starts, p.byte() as usize))
            .unwrap_or(0);
        if rec.len() < header.len() {
            return Err(CourseError::Csv {
                file: file.to_string(),
                at: PointRef::Line(line),
                message: format!(
                    "expected {} fields as in the header, found {}",
                    header.len(),
                    rec.len()
                ),
            });
        }
        let mut p = [0.0; 3];
        for (k, &c) in cols.iter().enumerate() {
            let field = &rec[c];
            match field.parse::<f64>() {
                Ok(v) if v.is_finite() => p[k] = v,
                _ => {
                    return Err(CourseError::BadNumber {
                        file: file.to_string(),
                        at: PointRef::Line(line),
                        field: CSV_COLUMNS[k].to_string(),
                        value: field.to_string(),
                    })
                }
            }
        }
        points.push(p);
        refs.push(PointRef::Line(line));
    }
    let stem = std::path::Path::new(file)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| file.to_string());
    Ok(Track {
        file: file.to_string(),
        name: name.unwrap_or(stem),
        source,
        closed,
        points,
        refs,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_are_counted_past_comments_and_blanks() {
        let t = "# a\n# b\neasting_m, northing_m ,elevation_m\n1,2,3\n# mid\n\n4,5,6\n";
        let tr = read_csv("x.csv", t).expect("reads");
        assert_eq!(tr.refs, vec![PointRef::Line(4), PointRef::Line(7)]);
        assert_eq!(tr.source, "a\nb");
        assert_eq!(tr.points[1], [4.0, 5.0, 6.0]);
    }

    #[test]
    fn directives_set_name_and_closure() {
        let t = "# Surveyed.\n# name: Loop A\n# closed: true\neasting_m,northing_m,elevation_m\n0,0,0\n";
        let tr = read_csv("x.csv", t).expect("reads");
        assert_eq!(tr.name, "Loop A");
        assert_eq!(tr.closed, Some(true));
        assert_eq!(tr.source, "Surveyed.");
    }
}
