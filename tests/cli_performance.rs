//! `tracksim performance --plots DIR`: three PNG files written, and a clear error for a bad folder.

/// First eight bytes of every PNG file (PNG specification, section 5.2).
const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];
/// Smallest size a plot with axes, labels and a curve has: a blank 1024 x 640 RGB image
/// deflates to about 3.3 kB, the plots are 45-65 kB.
const MIN_PLOT_BYTES: u64 = 15_000;

mod common;
use common::tracksim;

#[test]
fn plots_are_written_as_png() {
    let dir = tempfile::tempdir().unwrap();
    let plots = dir.path().join("nested/plots");
    let out = tracksim(&["performance", "--json", "--plots", plots.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // the JSON contract is unchanged by --plots (the trace is for the plot only)
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["top_speed_kph"].as_f64().unwrap() > 0.0);
    assert!(v.get("accel_trace").is_none());
    for name in tracksim::plot::performance::PERFORMANCE_PLOT_FILES {
        let path = plots.join(name);
        let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert_eq!(bytes[..8], PNG_SIGNATURE, "{name} is not a PNG");
        assert!(
            bytes.len() as u64 > MIN_PLOT_BYTES,
            "{name} is only {} bytes",
            bytes.len()
        );
    }
}

#[test]
fn an_unusable_plot_folder_is_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("a-file");
    std::fs::write(&file, b"x").unwrap();
    let out = tracksim(&["performance", "--plots", file.to_str().unwrap()]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("a-file") && err.contains("not a folder"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}
