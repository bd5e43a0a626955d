//! GPX track import: every `<trkpt>` of every `<trk>` and `<trkseg>` in file order, parsed by the
//! `gpx` crate and projected to a local east-north plane about the first point (WGS-84 geodetic
//! -> ECEF -> ENU, see [`super::geodesy`]); the elevation is the point's `<ele>`.
//!
//! Provenance: the file's leading XML comments, the metadata description and the track
//! descriptions. Line numbers of points are found by scanning the text for `<trkpt` tags (the
//! `gpx` crate does not report positions); a point out of range is located the same way.

use super::error::{CourseError, PointRef};
use super::geodesy::LocalTangentPlane;
use super::track::Track;

/// `<trkpt` tags in the text: (line, tag text up to `>`).
fn trkpt_tags(text: &str) -> Vec<(u64, &str)> {
    let mut out = Vec::new();
    let mut line = 1u64;
    let mut last = 0usize;
    for (i, _) in text.match_indices("<trkpt") {
        let after = text[i + "<trkpt".len()..].chars().next();
        if !matches!(after, Some(c) if c.is_whitespace() || c == '>' || c == '/') {
            continue;
        }
        line += text[last..i].matches('\n').count() as u64;
        last = i;
        let end = text[i..].find('>').map_or(text.len(), |e| i + e + 1);
        out.push((line, &text[i..end]));
    }
    out
}

/// The value of attribute `name` in a tag's text.
fn attr<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let mut rest = tag;
    while let Some(i) = rest.find(name) {
        let before_ok = i == 0 || rest[..i].ends_with(|c: char| c.is_whitespace());
        let tail = rest[i + name.len()..].trim_start();
        if before_ok {
            if let Some(tail) = tail.strip_prefix('=') {
                let tail = tail.trim_start();
                let q = tail.chars().next()?;
                if q == '"' || q == '\'' {
                    let body = &tail[1..];
                    return body.find(q).map(|e| &body[..e]);
                }
            }
        }
        rest = &rest[i + name.len()..];
    }
    None
}

/// The first track point whose latitude or longitude is missing, not a number or out of range.
fn find_bad_coordinate(file: &str, tags: &[(u64, &str)]) -> Option<CourseError> {
    for (index, (line, tag)) in tags.iter().enumerate() {
        let at = PointRef::TrackPoint {
            index,
            line: Some(*line),
        };
        for (name, lo, hi) in [("lat", -90.0, 90.0), ("lon", -180.0, 180.0)] {
            let Some(v) = attr(tag, name) else {
                return Some(CourseError::Gpx {
                    file: file.to_string(),
                    at: Some(at),
                    message: format!("<trkpt> lacks its `{name}` attribute"),
                });
            };
            match v.trim().parse::<f64>() {
                Ok(x) if name == "lat" && !(lo..=hi).contains(&x) => {
                    return Some(CourseError::LatitudeOutOfRange {
                        file: file.to_string(),
                        at,
                        value: x,
                    })
                }
                Ok(x) if x.is_finite() && (lo..=hi).contains(&x) => {}
                _ => {
                    return Some(CourseError::BadNumber {
                        file: file.to_string(),
                        at,
                        field: if name == "lat" {
                            "latitude"
                        } else {
                            "longitude"
                        }
                        .to_string(),
                        value: v.to_string(),
                    })
                }
            }
        }
    }
    None
}

/// Text of the XML comments before the root element.
fn leading_comments(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(i) = rest.find("<!--") {
        let head = &rest[..i];
        if head.contains("<gpx") {
            break;
        }
        let Some(e) = rest[i..].find("-->") else {
            break;
        };
        let body = &rest[i + 4..i + e];
        out.push(
            body.lines()
                .map(str::trim)
                .collect::<Vec<_>>()
                .join("\n")
                .trim()
                .to_string(),
        );
        rest = &rest[i + e + 3..];
    }
    out
}

/// The first XML syntax error in `text`: (line, message). The `gpx` crate reports a broken
/// document only as a missing tag, so the XML is re-read with `xml-rs` to say where it breaks.
fn xml_error_at(text: &str) -> Option<(u64, String)> {
    use xml::common::Position;
    for ev in xml::EventReader::new(text.as_bytes()) {
        if let Err(e) = ev {
            return Some((e.position().row + 1, e.msg().to_string()));
        }
    }
    None
}

/// Reads GPX `text` from `file` (named in errors) into a [`Track`] in local ENU metres.
pub fn read_gpx(file: &str, text: &str) -> Result<Track, CourseError> {
    let tags = trkpt_tags(text);
    if let Some(e) = find_bad_coordinate(file, &tags) {
        return Err(e);
    }
    let gpx = gpx::read(text.as_bytes()).map_err(|e| {
        if let Some((line, msg)) = xml_error_at(text) {
            return CourseError::Gpx {
                file: file.to_string(),
                at: Some(PointRef::Line(line)),
                message: format!("malformed XML: {msg}"),
            };
        }
        let mut message = e.to_string();
        let mut src = std::error::Error::source(&e);
        while let Some(s) = src {
            message.push_str(": ");
            message.push_str(&s.to_string());
            src = s.source();
        }
        CourseError::Gpx {
            file: file.to_string(),
            at: None,
            message,
        }
    })?;
    let pts: Vec<&gpx::Waypoint> = gpx
        .tracks
        .iter()
        .flat_map(|t| t.segments.iter())
        .flat_map(|s| s.points.iter())
        .collect();
    if pts.is_empty() {
        return Err(CourseError::NoTrack {
            file: file.to_string(),
            waypoints: gpx.waypoints.len(),
            routes: gpx.routes.len(),
        });
    }
    let lines_known = tags.len() == pts.len();
    let at = |index: usize| PointRef::TrackPoint {
        index,
        line: if lines_known {
            Some(tags[index].0)
        } else {
            None
        },
    };
    let with_ele = pts.iter().filter(|p| p.elevation.is_some()).count();
    if with_ele != 0 && with_ele != pts.len() {
        let i = pts
            .iter()
            .position(|p| p.elevation.is_none())
            .expect("some lack");
        return Err(CourseError::MissingElevation {
            file: file.to_string(),
            at: at(i),
        });
    }
    if let Some(i) = pts
        .iter()
        .position(|p| p.elevation.is_some_and(|e| !e.is_finite()))
    {
        return Err(CourseError::BadNumber {
            file: file.to_string(),
            at: at(i),
            field: "ele".into(),
            value: format!("{}", pts[i].elevation.unwrap_or(f64::NAN)),
        });
    }
    let p0 = pts[0].point();
    let ltp = LocalTangentPlane::new(p0.y(), p0.x(), pts[0].elevation.unwrap_or(0.0));
    let mut points = Vec::with_capacity(pts.len());
    let mut refs = Vec::with_capacity(pts.len());
    for (i, p) in pts.iter().enumerate() {
        let g = p.point();
        let h = p.elevation.unwrap_or(0.0);
        let enu = ltp.to_enu(g.y(), g.x(), h);
        points.push([enu[0], enu[1], h]);
        refs.push(at(i));
    }
    let mut source = leading_comments(text);
    if let Some(d) = gpx.metadata.as_ref().and_then(|m| m.description.clone()) {
        source.push(d);
    }
    for t in &gpx.tracks {
        if let Some(d) = &t.description {
            source.push(d.clone());
        }
    }
    if with_ele == 0 {
        source.push("(no elevations in the file: the course is level)".into());
    }
    let stem = std::path::Path::new(file)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| file.to_string());
    let name = gpx
        .metadata
        .as_ref()
        .and_then(|m| m.name.clone())
        .or_else(|| gpx.tracks.iter().find_map(|t| t.name.clone()))
        .unwrap_or(stem);
    Ok(Track {
        file: file.to_string(),
        name,
        source: source.join("\n"),
        closed: None,
        points,
        refs,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn attributes_and_lines_are_found() {
        let t = "<gpx>\n<trk><trkseg>\n<trkpt lat=\"39.5\" lon='-76.1'>\n</trkpt>\n<trkpt  lon=\"1\" lat=\"2\"/>\n</trkseg></trk></gpx>";
        let tags = trkpt_tags(t);
        assert_eq!(tags.len(), 2);
        assert_eq!(tags[0].0, 3);
        assert_eq!(tags[1].0, 5);
        assert_eq!(attr(tags[0].1, "lat"), Some("39.5"));
        assert_eq!(attr(tags[0].1, "lon"), Some("-76.1"));
        assert_eq!(attr(tags[1].1, "lat"), Some("2"));
    }
}
