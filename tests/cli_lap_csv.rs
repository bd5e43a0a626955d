//! `tracksim lap --csv FILE`: every recorded signal as one CSV row per recorded step, with a
//! header naming each signal and its unit; refused together with a Rerun target.

mod common;
use common::tracksim;

#[test]
fn lap_csv_has_a_header_with_units_and_rows_at_the_recording_rate() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("lap.csv");
    let c = csv.to_str().unwrap();
    let out = tracksim(&[
        "lap",
        "--course",
        "circle-50m",
        "--speed-kph",
        "20",
        "--record-hz",
        "10",
        "--csv",
        c,
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let lap: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let sim_s = lap["sim_time_s"].as_f64().unwrap();
    let mut r = csv::Reader::from_path(&csv).unwrap();
    let header = r.headers().unwrap().clone();
    for name in [
        "time_s",
        "vehicle/speed [km/h]",
        "fuel/rate [L/h]",
        "driver/throttle [1]",
    ] {
        assert!(header.iter().any(|h| h == name), "{name} in {header:?}");
    }
    let rows: Vec<csv::StringRecord> = r.records().map(|x| x.unwrap()).collect();
    // 10 Hz over the whole run (run-in and lap), give or take the first and last row
    let expect = sim_s * 10.0;
    assert!(
        (rows.len() as f64 - expect).abs() <= 2.0,
        "{} rows for {sim_s} s at 10 Hz",
        rows.len()
    );
    let speed = header
        .iter()
        .position(|h| h == "vehicle/speed [km/h]")
        .unwrap();
    let last: f64 = rows.last().unwrap()[speed].parse().unwrap();
    assert!(
        (last - 20.0).abs() < 2.0,
        "holds about 20 km/h at the end: {last}"
    );

    let out = tracksim(&["lap", "--csv", c, "--rrd", "x.rrd"]);
    assert!(
        !out.status.success(),
        "--csv and --rrd together are refused"
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("--csv"));
}
