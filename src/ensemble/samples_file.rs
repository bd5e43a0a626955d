//! The samples file an ensemble run or shard writes (`--out FILE`), and merging shards.
//!
//! A file holds the run's header (version, method, seed, sample count, varied groups, targets,
//! a digest of the input files and bands), which shard it is, the bands, and one result per
//! sample it ran. Merging checks that every header is the same and that the shards together
//! hold every sample exactly once; the merged results are then the one run's results, in
//! index order, so the summary is computed from the same numbers in the same order.

use serde::{Deserialize, Serialize};

use super::evaluate::SampleResult;
use crate::bands::list::Listed;

/// The `format` a samples file carries.
pub const FORMAT: &str = "tracksim-ensemble-samples";

/// What must be equal for two files to merge.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// Always [`FORMAT`].
    pub format: String,
    /// tracksim's version.
    pub version: String,
    /// `quasi`, `dynamic` or `both`.
    pub method: String,
    /// The design's seed.
    pub seed: u32,
    /// Samples of the whole run.
    pub samples: usize,
    /// Varied groups.
    pub vary: Vec<String>,
    /// Target speeds, km/h.
    pub targets_kph: Vec<f64>,
    /// FNV-1a 64-bit digest of the vehicle and course texts (hex).
    pub inputs_digest: String,
}

/// Which part of the run a file holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// 1-based shard number.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// The whole run as one shard.
    pub const WHOLE: Shard = Shard { index: 1, count: 1 };

    /// Parses `I/N` (1 ≤ I ≤ N).
    pub fn parse(s: &str) -> Result<Self, String> {
        let (i, n) = s
            .split_once('/')
            .ok_or_else(|| format!("--shard {s}: expected I/N, e.g. 1/2"))?;
        let i: usize = i
            .trim()
            .parse()
            .map_err(|_| format!("--shard {s}: `{i}` is not a shard number"))?;
        let n: usize = n
            .trim()
            .parse()
            .map_err(|_| format!("--shard {s}: `{n}` is not a shard count"))?;
        if n == 0 || i == 0 || i > n {
            return Err(format!(
                "--shard {s}: the shard number must be 1 to {n} (I/N with 1 <= I <= N)"
            ));
        }
        Ok(Self { index: i, count: n })
    }

    /// The sample indices of this shard of `samples`: contiguous, the shards in order cover
    /// `0..samples` exactly once.
    pub fn range(&self, samples: usize) -> std::ops::Range<usize> {
        (self.index - 1) * samples / self.count..self.index * samples / self.count
    }
}

/// A samples file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SamplesFile {
    /// What must match to merge.
    pub header: Header,
    /// Which part this is.
    pub shard: Shard,
    /// The varied bands, in design-coordinate order.
    pub parameters: Vec<Listed>,
    /// One result per sample of this shard, in index order.
    pub results: Vec<SampleResult>,
}

/// Why files do not merge.
#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    /// A file could not be read or parsed.
    #[error("{file}: {message}")]
    Read {
        /// File name.
        file: String,
        /// What went wrong.
        message: String,
    },
    /// Two files come from different runs.
    #[error("{file}: cannot merge with {first}: {what} differs ({this} vs {other})")]
    Mismatch {
        /// The file that differs.
        file: String,
        /// The first file.
        first: String,
        /// Which field.
        what: &'static str,
        /// Its value here.
        this: String,
        /// Its value in the first file.
        other: String,
    },
    /// A sample is missing or held twice.
    #[error("{0}")]
    Coverage(String),
}

/// FNV-1a 64-bit digest of `parts` (each followed by a 0 byte), as 16 hex digits.
pub fn digest(parts: &[&str]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for p in parts {
        for b in p.bytes().chain(std::iter::once(0)) {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    }
    format!("{h:016x}")
}

/// Reads a samples file.
pub fn read(path: &std::path::Path) -> Result<SamplesFile, MergeError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| MergeError::Read {
        file: file.clone(),
        message: format!("cannot read: {e}"),
    })?;
    parse(&file, &text)
}

/// Parses a samples file's text; `file` names it in errors.
pub fn parse(file: &str, text: &str) -> Result<SamplesFile, MergeError> {
    let f: SamplesFile = serde_json::from_str(text).map_err(|e| MergeError::Read {
        file: file.to_string(),
        message: format!("not an ensemble samples file: {e}"),
    })?;
    if f.header.format != FORMAT {
        return Err(MergeError::Read {
            file: file.to_string(),
            message: format!("format `{}` is not `{FORMAT}`", f.header.format),
        });
    }
    Ok(f)
}

/// Merges `files` (name, contents) into one whole-run file.
pub fn merge(files: Vec<(String, SamplesFile)>) -> Result<SamplesFile, MergeError> {
    let mut it = files.into_iter();
    let (first_name, first) = it
        .next()
        .ok_or_else(|| MergeError::Coverage("give at least one samples file".into()))?;
    let h = first.header.clone();
    let mut results = first.results;
    let parameters = first.parameters;
    for (name, f) in it {
        let mismatch = |what: &'static str, this: String, other: String| MergeError::Mismatch {
            file: name.clone(),
            first: first_name.clone(),
            what,
            this,
            other,
        };
        let g = &f.header;
        if g.version != h.version {
            return Err(mismatch("version", g.version.clone(), h.version.clone()));
        }
        if g.seed != h.seed {
            return Err(mismatch("seed", g.seed.to_string(), h.seed.to_string()));
        }
        if g.samples != h.samples {
            return Err(mismatch(
                "sample count N",
                g.samples.to_string(),
                h.samples.to_string(),
            ));
        }
        if g.method != h.method {
            return Err(mismatch("method", g.method.clone(), h.method.clone()));
        }
        if g.vary != h.vary || g.targets_kph != h.targets_kph {
            return Err(mismatch(
                "--vary or --speeds",
                format!("{:?} {:?}", g.vary, g.targets_kph),
                format!("{:?} {:?}", h.vary, h.targets_kph),
            ));
        }
        if g.inputs_digest != h.inputs_digest || f.parameters != parameters {
            return Err(mismatch(
                "inputs (vehicle or course file, or bands)",
                g.inputs_digest.clone(),
                h.inputs_digest.clone(),
            ));
        }
        results.extend(f.results);
    }
    results.sort_by_key(|r| r.index);
    for (want, r) in results.iter().enumerate() {
        if r.index != want {
            let what = if r.index < want {
                format!("sample {} is in two files", r.index)
            } else {
                format!("sample {want} is in no file (missing shard?)")
            };
            return Err(MergeError::Coverage(what));
        }
    }
    if results.len() != h.samples {
        return Err(MergeError::Coverage(format!(
            "the files hold {} of the run's {} samples (missing shard?)",
            results.len(),
            h.samples
        )));
    }
    Ok(SamplesFile {
        header: h,
        shard: Shard::WHOLE,
        parameters,
        results,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_parse_and_cover_the_run_once() {
        assert_eq!(Shard::parse("2/3").unwrap(), Shard { index: 2, count: 3 });
        let e = Shard::parse("3/2").unwrap_err();
        assert!(e.contains("--shard 3/2") && e.contains("1 to 2"), "{e}");
        assert!(Shard::parse("0/2").is_err());
        assert!(Shard::parse("x").is_err());
        let n = 10;
        let all: Vec<usize> = (1..=3)
            .flat_map(|i| Shard { index: i, count: 3 }.range(n))
            .collect();
        assert_eq!(all, (0..n).collect::<Vec<_>>());
    }

    #[test]
    fn the_digest_is_stable_and_separates_parts() {
        assert_eq!(digest(&[""]), digest(&[""]));
        assert_ne!(digest(&["ab", "c"]), digest(&["a", "bc"]));
        assert_eq!(digest(&["a"]).len(), 16);
    }
}
