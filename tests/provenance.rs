//! Provenance: every source tag used in the repository resolves to exactly one entry of
//! `docs/sources.md`, and nothing in the repository points at files outside it.
//!
//! A tag is written as an at sign and a name in square brackets (the name of lowercase letters,
//! digits, `.` and `-`); `docs/sources.md` defines each one as a list item that starts with the
//! tag in bold, under the section of its kind (`est-` estimates, `cal-` calibrated values, `drv-`
//! derivations, `def-` definitions, no prefix for published works and facts). The scan walks the
//! whole repository (every UTF-8 text file outside `target*`, `.git` and other hidden folders
//! but `.ci`), so files added later are covered without a list to keep up to date; it must find
//! tags in the data folders, so a scanner that silently reads nothing fails too.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

/// The opening of a tag: built at run time so this file's own text holds no tag.
fn tag_open() -> String {
    ["[", "@"].concat()
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Allowed characters of a tag name.
fn valid_name(name: &str) -> bool {
    !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '.' || c == '-')
        && name.starts_with(|c: char| c.is_ascii_lowercase() || c.is_ascii_digit())
}

/// Every tag usage in `text`: (1-based line, name as written up to the closing bracket).
fn usages(text: &str) -> Vec<(usize, String)> {
    let open = tag_open();
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let mut rest = line;
        while let Some(p) = rest.find(&open) {
            let after = &rest[p + open.len()..];
            let name = match after.find(']') {
                Some(end) => &after[..end],
                None => after,
            };
            out.push((i + 1, name.to_string()));
            rest = &after[name.len().min(after.len())..];
        }
    }
    out
}

/// The kind a section of docs/sources.md holds, by its `## ` heading.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Published,
    Derivation,
    Estimate,
    Calibrated,
    Definition,
}

fn kind_of_heading(h: &str) -> Option<Kind> {
    let h = h.to_ascii_lowercase();
    if h.starts_with("published") {
        Some(Kind::Published)
    } else if h.starts_with("derivation") {
        Some(Kind::Derivation)
    } else if h.starts_with("estimate") {
        Some(Kind::Estimate)
    } else if h.starts_with("calibrated") {
        Some(Kind::Calibrated)
    } else if h.starts_with("definition") {
        Some(Kind::Definition)
    } else {
        None
    }
}

fn kind_of_name(name: &str) -> Kind {
    match name.split('-').next() {
        Some("est") => Kind::Estimate,
        Some("cal") => Kind::Calibrated,
        Some("drv") => Kind::Derivation,
        Some("def") => Kind::Definition,
        _ => Kind::Published,
    }
}

/// A definition in docs/sources.md.
struct Definition {
    line: usize,
}

/// Parses docs/sources.md: the defined tags, and every problem with the definitions.
fn definitions(text: &str) -> (BTreeMap<String, Definition>, Vec<String>) {
    let start = format!("- **{}", tag_open());
    let mut defs: BTreeMap<String, Definition> = BTreeMap::new();
    let mut problems = Vec::new();
    let mut section: Option<Kind> = None;
    for (i, line) in text.lines().enumerate() {
        let n = i + 1;
        if let Some(h) = line.strip_prefix("## ") {
            section = kind_of_heading(h);
            continue;
        }
        let Some(rest) = line.strip_prefix(&start) else {
            continue;
        };
        let Some(end) = rest.find("]**") else {
            problems.push(format!(
                "docs/sources.md:{n}: a definition must start with the bold tag: {line}"
            ));
            continue;
        };
        let name = &rest[..end];
        if !valid_name(name) {
            problems.push(format!(
                "docs/sources.md:{n}: tag '{name}' has characters other than a-z, 0-9, '.', '-'"
            ));
        }
        if rest[end + 3..].trim().is_empty() {
            problems.push(format!("docs/sources.md:{n}: tag '{name}' has no text"));
        }
        match section {
            None => problems.push(format!(
                "docs/sources.md:{n}: tag '{name}' is outside a known section"
            )),
            Some(k) if k != kind_of_name(name) => {
                problems.push(format!(
                    "docs/sources.md:{n}: tag '{name}' (kind {:?} by its prefix) is in the {k:?} section",
                    kind_of_name(name)
                ))
            }
            _ => {}
        }
        if let Some(first) = defs.get(name) {
            problems.push(format!(
                "docs/sources.md:{n}: tag '{name}' is defined again (first at line {})",
                first.line
            ));
        } else {
            defs.insert(name.to_string(), Definition { line: n });
        }
    }
    (defs, problems)
}

/// Every UTF-8 text file of the repository, relative to its root.
fn repository_files() -> Vec<(PathBuf, String)> {
    fn walk(dir: &Path, root: &Path, out: &mut Vec<(PathBuf, String)>) {
        let Ok(entries) = fs::read_dir(dir) else {
            return;
        };
        let mut entries: Vec<_> = entries.flatten().collect();
        entries.sort_by_key(|e| e.file_name());
        for e in entries {
            let name = e.file_name().to_string_lossy().to_string();
            let path = e.path();
            let Ok(ft) = e.file_type() else { continue };
            if ft.is_dir() {
                let skip = name.starts_with("target")
                    || (name.starts_with('.') && name != ".ci")
                    || name == "node_modules"
                    || name == "__pycache__";
                if !skip {
                    walk(&path, root, out);
                }
            } else if ft.is_file() {
                if let Ok(bytes) = fs::read(&path) {
                    if let Ok(text) = String::from_utf8(bytes) {
                        let rel = path.strip_prefix(root).unwrap_or(&path).to_path_buf();
                        out.push((rel, text));
                    }
                }
            }
        }
    }
    let root = root();
    let mut out = Vec::new();
    walk(&root, &root, &mut out);
    out
}

#[test]
fn the_sources_file_defines_each_tag_once_in_the_section_of_its_kind() {
    let text = fs::read_to_string(root().join("docs/sources.md")).expect("docs/sources.md exists");
    let (defs, problems) = definitions(&text);
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    assert!(
        defs.len() > 50,
        "only {} tags found in docs/sources.md",
        defs.len()
    );
    for kind in ["est-", "cal-", "drv-"] {
        assert!(
            defs.keys().any(|k| k.starts_with(kind)),
            "no {kind} tag defined"
        );
    }
}

#[test]
fn every_tag_used_in_the_repository_is_defined_in_docs_sources() {
    let text = fs::read_to_string(root().join("docs/sources.md")).expect("docs/sources.md exists");
    let (defs, _) = definitions(&text);
    let files = repository_files();
    let mut problems = Vec::new();
    let mut used_in: BTreeMap<String, usize> = BTreeMap::new();
    for (path, text) in &files {
        let top = path
            .components()
            .next()
            .map(|c| c.as_os_str().to_string_lossy().to_string())
            .unwrap_or_default();
        for (line, name) in usages(text) {
            let at = format!("{}:{line}", path.display());
            if !valid_name(&name) {
                problems.push(format!(
                    "{at}: '{name}' is not a tag name (a-z, 0-9, '.', '-', closed by ']')"
                ));
            } else if !defs.contains_key(&name) {
                problems.push(format!(
                    "{at}: tag '{name}' is not defined in docs/sources.md"
                ));
            }
            *used_in.entry(top.clone()).or_default() += 1;
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    // the scan reads what it should: the data folders cite sources
    for folder in ["vehicles", "courses", "drivers", "data", "src"] {
        assert!(
            used_in.get(folder).copied().unwrap_or(0) > 0,
            "no tag found under {folder}/ (scanned {} files)",
            files.len()
        );
    }
}

#[test]
fn nothing_in_the_repository_points_outside_it() {
    // the team folder next to the repository and its note and tool folders, in any spelling
    let needles = [
        ["..", "/shared"].concat(),
        ["/work", "/shared"].concat(),
        ["shared", "/reference"].concat(),
        ["shared", "/tools"].concat(),
        ["shared", "/DESIGN"].concat(),
    ];
    let mut problems = Vec::new();
    for (path, text) in repository_files() {
        for (i, line) in text.lines().enumerate() {
            for needle in &needles {
                if line.contains(needle.as_str()) {
                    problems.push(format!("{}:{}: {}", path.display(), i + 1, line.trim()));
                    break;
                }
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn provenance_cites_tags_not_the_abbreviations_of_outside_notes() {
    // The notes the data were first gathered in were cited by three-letter and four-letter
    // abbreviations with section numbers; a citation must now be a tag, so those abbreviations
    // must not come back.
    let words = [
        ["T", "VE"].concat(),
        ["S", "CD"].concat(),
        ["TO", "PO"].concat(),
    ];
    let mut problems = Vec::new();
    for (path, text) in repository_files() {
        for (i, line) in text.lines().enumerate() {
            let hit = line
                .split(|c: char| !c.is_ascii_alphanumeric())
                .any(|w| words.iter().any(|x| w == x));
            if hit {
                problems.push(format!("{}:{}: {}", path.display(), i + 1, line.trim()));
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn the_scanner_finds_usages_and_rejects_bad_names() {
    let open = tag_open();
    let text = format!("x = 1 # {open}est-a] and {open}paper]\n\n{open}Bad Name] {open}open");
    let u = usages(&text);
    assert_eq!(
        u,
        [
            (1, "est-a".to_string()),
            (1, "paper".to_string()),
            (3, "Bad Name".to_string()),
            (3, "open".to_string()),
        ]
    );
    assert!(valid_name("fm-3-22.1"));
    assert!(!valid_name("Bad Name"));
    assert!(!valid_name(""));
    assert!(!valid_name("-x"));
    let defs = format!(
        "## Estimates\n- **{open}est-a]** text\n- **{open}paper]** misplaced\n- **{open}est-a]** again\n"
    );
    let (d, problems) = definitions(&defs);
    assert_eq!(d.len(), 2);
    assert_eq!(problems.len(), 2, "{problems:?}");
}
