//! Every input the fuzz targets (fuzz/) were seeded with or crashed on, run through the same
//! check as the fuzzer's: the parser returns (no panic) and an error names the file.

use std::path::Path;

use tracksim::inputs::InputKind;

fn files_in(dir: &Path) -> Vec<std::path::PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut files: Vec<_> = entries
        .map(|e| e.expect("a readable folder entry").path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    files
}

#[test]
fn seed_corpus_and_regressions_pass_the_fuzz_check() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz");
    let mut seeds = 0;
    for kind in InputKind::ALL {
        let corpus = files_in(&root.join("corpus").join(kind.name()));
        assert!(!corpus.is_empty(), "no seeds for {}", kind.name());
        for f in corpus
            .iter()
            .chain(files_in(&root.join("regressions").join(kind.name())).iter())
        {
            let bytes = std::fs::read(f).unwrap();
            kind.check(&bytes);
            seeds += 1;
        }
    }
    assert!(seeds >= InputKind::ALL.len());
}

#[test]
fn every_seed_is_a_valid_file_of_its_kind() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus");
    for kind in InputKind::ALL {
        for f in files_in(&root.join(kind.name())) {
            let text = std::fs::read_to_string(&f).unwrap();
            kind.load(&f.display().to_string(), &text)
                .unwrap_or_else(|e| panic!("seed {} does not load: {e}", f.display()));
        }
    }
}
