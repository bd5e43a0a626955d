//! Courses generated from a descriptor (`tracksim course generate`): every course meets every
//! constraint of its descriptor and loads through the normal course loader; the same seed gives
//! the same bytes; bad descriptors get errors naming the file and the key.

use std::f64::consts::PI;

use proptest::prelude::*;
use tracksim::course::design::{report, CLOSURE_TOL_M};
use tracksim::course::generate::{
    generate, generate_all, Descriptor, GenerateError, DETECTED_ANGLE_TOL_DEG, MAX_ATTEMPTS,
    PROFILE_DRAWS,
};
use tracksim::course::{Course, Direction};

const MUNSON_LIKE: &str = include_str!("../courses/munson-like.toml");
const FILE: &str = "courses/munson-like.toml";

/// The Munson-like descriptor with each line starting `key =` replaced by its `line`.
fn with_lines(edits: &[(&str, &str)]) -> String {
    let mut text = MUNSON_LIKE.to_string();
    for (key, line) in edits {
        let mut found = false;
        let out: Vec<String> = text
            .lines()
            .map(|l| {
                if l.starts_with(&format!("{key} =")) {
                    found = true;
                    line.to_string()
                } else {
                    l.to_string()
                }
            })
            .collect();
        assert!(found, "no line `{key} =` in the descriptor");
        text = out.join("\n");
    }
    text
}

/// The Munson-like descriptor with the line starting `key =` replaced by `line`.
fn with_line(key: &str, line: &str) -> String {
    with_lines(&[(key, line)])
}

/// A second family: counter-clockwise, a length band, a turn-count band, no clothoid mode.
fn other_family() -> String {
    let t = with_line(
        "direction",
        r#"direction = { value = "ccw", source = "estimate: test" }"#,
    );
    let t = t.replace(
        r#"length_m = { value = 2430.0,"#,
        r#"length_m = { low = 2000.0, high = 3200.0,"#,
    );
    t.replace(
        r#"turns = { value = 12,"#,
        r#"turns = { low = 8, high = 14,"#,
    )
    .replace(
        "switchbacks = { low = 2, high = 4,",
        "switchbacks = { low = 0, high = 3,",
    )
}

fn descriptor(text: &str) -> Descriptor {
    Descriptor::parse(FILE, text).expect("the descriptor parses")
}

/// Reads `key` of every `[[segment]]` of type `turn` from the written TOML.
fn turn_values(text: &str) -> Vec<(f64, f64, f64)> {
    let t: toml::Table = toml::from_str(text).expect("the generated file is TOML");
    t["segment"]
        .as_array()
        .expect("segments")
        .iter()
        .filter(|s| s["type"].as_str() == Some("turn"))
        .map(|s| {
            let f = |k: &str| s[k].as_float().expect("a number");
            (f("radius_m"), f("angle_deg"), f("clothoid_m"))
        })
        .collect()
}

/// Checks every constraint of `d` on course `index` of `seed`, independently of the
/// generator's own checks where the course allows it.
fn check_course(d: &Descriptor, seed: u64, index: u64) {
    let g = generate(d, seed, index).expect("the descriptor can be met");
    let text = &g.text;
    let ctx = format!("seed {seed} course {index}");
    // Loads through the normal loader, from a file as every command reads it.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(g.file_name());
    std::fs::write(&path, text).unwrap();
    let c = Course::load(&path).unwrap_or_else(|e| panic!("{ctx}: does not load: {e}"));
    // Closed within the loader's tolerance, before the seam is joined.
    let r = report("gen.toml", text).expect("reports");
    assert!(c.is_closed(), "{ctx}");
    assert!(
        r.closure_gap_m < CLOSURE_TOL_M,
        "{ctx}: gap {}",
        r.closure_gap_m
    );
    // Length.
    assert!(d.length_m.contains(c.length_m()) || (c.length_m() - g.plan.length_m).abs() < 1e-6);
    assert!(
        d.length_m.contains(g.plan.length_m),
        "{ctx}: length {}",
        g.plan.length_m
    );
    assert!((c.length_m() - g.plan.length_m).abs() < 1e-3, "{ctx}");
    // Direction: one whole turn in the descriptor's sense.
    let want = if d.clockwise {
        Direction::Cw
    } else {
        Direction::Ccw
    };
    assert_eq!(c.direction(), want, "{ctx}");
    // No self-intersection and the clearance, by brute force over all sample pairs.
    let (_, clearance) = d.clearance_m.support();
    let (dmin, sa, sb) = c.min_clearance_m(PI * clearance);
    assert!(
        dmin >= clearance,
        "{ctx}: stations {sa:.0} and {sb:.0} m are {dmin:.2} m apart"
    );
    // Straights at least the shortest allowed.
    let (l_min, _) = d.straight_min_m.support();
    for (name, l) in &r.straights {
        assert!(*l >= l_min, "{ctx}: {name} is {l} m");
    }
    // Turns as written: count, kind, radius, angle and clothoid in their bands; one whole turn.
    let turns = turn_values(text);
    assert_eq!(turns.len(), g.plan.turns.len(), "{ctx}");
    assert!(d.turns.contains(turns.len() as f64), "{ctx}");
    let mut sum = 0.0;
    let mut switchbacks = 0;
    for ((r_m, a_deg, cl), plan) in turns.iter().zip(&g.plan.turns) {
        let (rq, aq) = if plan.switchback {
            switchbacks += 1;
            (&d.switchback_radius_m, &d.switchback_angle_deg)
        } else {
            (&d.turn_radius_m, &d.turn_angle_deg)
        };
        assert!(
            rq.contains(*r_m),
            "{ctx}: radius {r_m} outside {:?}",
            rq.support()
        );
        assert!(
            aq.contains(a_deg.abs()),
            "{ctx}: angle {a_deg} outside {:?}",
            aq.support()
        );
        assert!(d.clothoid_m.contains(*cl), "{ctx}: clothoid {cl}");
        sum += a_deg;
    }
    assert!(
        (sum.abs() - 360.0).abs() < 1e-9,
        "{ctx}: turns sum to {sum}"
    );
    assert!(d.switchbacks.contains(switchbacks as f64), "{ctx}");
    // Turns as the loaded course shows them: the same count, the same number of switchbacks,
    // each turn's radius in its band and its angle within the detection tolerance.
    let st = c.stats();
    assert_eq!(st.turn_count(), turns.len(), "{ctx}: detected turns");
    let (sb_r_hi, sb_a_lo) = (
        d.switchback_radius_m.support().1,
        d.switchback_angle_deg.support().0,
    );
    let detected_sb = st
        .turns
        .iter()
        .filter(|t| {
            t.min_radius_m <= sb_r_hi + 1e-6
                && t.angle_rad.abs().to_degrees() >= sb_a_lo - DETECTED_ANGLE_TOL_DEG
        })
        .count();
    assert_eq!(detected_sb, switchbacks, "{ctx}: detected switchbacks");
    let (r_lo, r_hi) = (
        d.turn_radius_m
            .support()
            .0
            .min(d.switchback_radius_m.support().0),
        d.turn_radius_m
            .support()
            .1
            .max(d.switchback_radius_m.support().1),
    );
    for t in &st.turns {
        assert!(
            t.min_radius_m >= r_lo * (1.0 - 1e-6) && t.min_radius_m <= r_hi * (1.0 + 1e-6),
            "{ctx}: detected radius {}",
            t.min_radius_m
        );
    }
    // Elevation, from the loaded samples.
    let relief = st.elevation_range_m;
    let peak = 100.0 * st.max_abs_grade();
    let n = c.sample_count() - 1;
    let rms = 100.0 * (c.grade()[..n].iter().map(|g| g * g).sum::<f64>() / n as f64).sqrt();
    assert!(d.relief_m.contains(relief), "{ctx}: relief {relief}");
    assert!(d.peak_grade_pct.contains(peak), "{ctx}: peak grade {peak}");
    assert!(d.grade_rms_pct.contains(rms), "{ctx}: grade RMS {rms}");
    assert!((rms - g.profile.grade_rms_pct).abs() < 1e-9, "{ctx}");
}

proptest! {
    // Twelve seeds each by default (about half a second a course in a debug build); set
    // PROPTEST_CASES for a longer search.
    #![proptest_config(ProptestConfig::with_cases(
        std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(12)
    ))]

    #[test]
    fn every_munson_like_course_meets_its_descriptor(seed in any::<u64>(), index in 0u64..1000) {
        check_course(&descriptor(MUNSON_LIKE), seed, index);
    }

    #[test]
    fn every_course_of_a_banded_family_meets_its_descriptor(seed in any::<u64>(), index in 0u64..1000) {
        check_course(&descriptor(&other_family()), seed, index);
    }
}

#[test]
fn the_same_seed_gives_the_same_bytes_and_a_course_does_not_depend_on_the_count() {
    let d = descriptor(MUNSON_LIKE);
    let a = generate(&d, 7, 2).unwrap();
    let b = generate(&d, 7, 2).unwrap();
    assert_eq!(a.text, b.text);
    let all = generate_all(FILE, MUNSON_LIKE, 7, 3).unwrap();
    assert_eq!(all[2].text, a.text);
    assert_ne!(all[0].text, all[1].text);
    let other_seed = generate(&d, 8, 2).unwrap();
    assert_ne!(other_seed.text, a.text);
}

/// The error of generating from `text`, as a user sees it.
fn gen_error(text: &str) -> String {
    match generate_all(FILE, text, 1, 1) {
        Ok(_) => panic!("expected an error"),
        Err(e) => {
            let s = e.to_string();
            assert!(s.contains(FILE), "the error names the file: {s}");
            s
        }
    }
}

#[test]
fn a_descriptor_no_course_can_meet_names_the_constraint_after_bounded_attempts() {
    // 20 m of relief on a 2430 m loop needs a peak grade of at least 2 x 20 / 2430 = 1.65 %:
    // a band of 0.5-1.0 % cannot be met.
    let t = with_line(
        "relief_m",
        r#"relief_m = { value = 20.0, source = "estimate: test" }"#,
    )
    .replace(
        "peak_grade_pct = { low = 0.5, high = 3.0,",
        "peak_grade_pct = { low = 0.5, high = 1.0,",
    );
    let t0 = std::time::Instant::now();
    let d = descriptor(&t);
    match generate(&d, 3, 0) {
        Err(GenerateError::Unmet(u)) => {
            assert_eq!(u.key, "elevation.peak_grade_pct");
            assert_eq!(u.attempts, PROFILE_DRAWS);
            assert!(u.count > 0);
        }
        other => panic!("expected Unmet, got {other:?}"),
    }
    let s = gen_error(&t);
    assert!(
        s.contains("elevation.peak_grade_pct") && s.contains(&format!("{PROFILE_DRAWS} attempts")),
        "{s}"
    );
    // Twelve turns of 150-249 m radius and 90-120 degrees (four of them against the loop's
    // sense, so the angles can close) need at least 12 x 236 m = 2830 m, more than the 2430 m
    // length.
    let t = with_lines(&[
        (
            "switchbacks",
            r#"switchbacks = { value = 0, source = "estimate: test" }"#,
        ),
        (
            "counter_turns",
            r#"counter_turns = { value = 4, source = "estimate: test" }"#,
        ),
        (
            "turn_radius_m",
            r#"turn_radius_m = { low = 150.0, high = 249.0, source = "estimate: test" }"#,
        ),
        (
            "turn_angle_deg",
            r#"turn_angle_deg = { low = 90.0, high = 120.0, source = "estimate: test" }"#,
        ),
    ]);
    let s = gen_error(&t);
    assert!(
        s.contains("key `length_m`") && s.contains(&format!("{MAX_ATTEMPTS} attempts")),
        "{s}"
    );
    // Bounded: both unmeetable descriptors are refused quickly.
    assert!(t0.elapsed().as_secs() < 120, "{:?}", t0.elapsed());
}

#[test]
fn an_unknown_key_is_an_error_naming_it() {
    let t = MUNSON_LIKE.replace("[elevation]", "turn_count = 12\n[elevation]");
    let s = gen_error(&t);
    assert!(s.contains("turn_count"), "{s}");
    let t = MUNSON_LIKE.replace(
        "length_m = { value = 2430.0,",
        "length_m = { value = 2430.0, lenght = 3.0,",
    );
    let s = gen_error(&t);
    assert!(s.contains("lenght"), "{s}");
}

#[test]
fn low_above_high_is_an_error_naming_the_key() {
    let t = with_line(
        "turn_radius_m",
        r#"turn_radius_m = { low = 90.0, high = 30.0, source = "estimate: test" }"#,
    );
    let s = gen_error(&t);
    assert!(
        s.contains("key `turn_radius_m`") && s.contains("low 90 is above high 30"),
        "{s}"
    );
    let t = MUNSON_LIKE.replace(
        "relief_m = { low = 2.0, high = 15.0,",
        "relief_m = { low = 20.0, high = 15.0,",
    );
    let s = gen_error(&t);
    assert!(s.contains("key `elevation.relief_m`"), "{s}");
}

#[test]
fn other_bad_descriptors_are_errors_naming_the_key() {
    for (key, line, expect) in [
        (
            "switchbacks",
            r#"switchbacks = { low = 2, high = 13, source = "estimate: test" }"#,
            "switchbacks",
        ),
        (
            "turns",
            r#"turns = { value = 12.5, source = "estimate: test" }"#,
            "turns.value",
        ),
        (
            "turns",
            r#"turns = { value = 12, source = "twelve" }"#,
            "turns.source",
        ),
        (
            "clothoid_m",
            r#"clothoid_m = { low = 5.0, high = 15.0, distribution = "triangular", source = "estimate: test" }"#,
            "clothoid_m.mode",
        ),
        (
            "clothoid_m",
            r#"clothoid_m = { low = 5.0, high = 15.0, distribution = "normal", source = "estimate: test" }"#,
            "clothoid_m.distribution",
        ),
        (
            "turn_angle_deg",
            r#"turn_angle_deg = { low = 25.0, high = 150.0, source = "estimate: test" }"#,
            "switchback_radius_m",
        ),
        (
            "clearance_m",
            r#"clearance_m = { value = 25.0, source = "estimate: test" }"#,
            "clearance_m",
        ),
        (
            "length_m",
            r#"length_m = { value = 1e9, source = "estimate: test" }"#,
            "length_m.value",
        ),
    ] {
        let s = gen_error(&with_line(key, line));
        assert!(s.contains(&format!("key `{expect}`")), "{key}: {s}");
    }
    let s = gen_error(&MUNSON_LIKE.replace("turns = {", "# turns = {"));
    assert!(s.contains("turns"), "{s}");
}
