//! GPS import: the synthetic GPX tracks in courses/gps/ (made here from the Munson stand-in, see
//! [`gpx_text`]) import as the loop they were made from, with curvature close to the designed one
//! after smoothing; the raw points differenced at 1 m are noise.
//!
//! Regenerate the files with `cargo test --test course_gps -- --ignored regenerate`.

use drivers::path::{wrap_angle, PathPreview};
use rand::{rngs::StdRng, SeedableRng};
use rand_distr::{Distribution, Normal};
use tracksim::course::geodesy::LocalTangentPlane;
use tracksim::course::import_gpx::read_gpx;
use tracksim::course::{Closure, Course};
use tracksim::units::G;

/// Where the synthetic tracks are placed: near Aberdeen, Maryland (APG's Aberdeen Area).
const ORIGIN_LAT_DEG: f64 = 39.47;
/// Longitude of the origin, degrees east.
const ORIGIN_LON_DEG: f64 = -76.13;
/// Elevation of the course datum above the ellipsoid, m (estimate: coastal plain, near sea level).
const BASE_ELEVATION_M: f64 = 10.0;
/// Cruise speed of the synthetic drive, m/s (40 km/h).
const CRUISE_MPS: f64 = 40.0 / 3.6;
/// Lateral acceleration limit of the synthetic drive in turns [@est-reference-turn-accel].
const LATERAL_ACCEL_G: f64 = 0.3;
/// Fix interval of the dense tracks, s.
const FIX_INTERVAL_S: f64 = 1.0;
/// Point spacing of the sparse track, m.
const SPARSE_SPACING_M: f64 = 25.0;
/// Standard deviation of the noise added to each coordinate (east, north, elevation), m.
const NOISE_SIGMA_M: f64 = 1.5;
/// Seed of the noise.
const NOISE_SEED: u64 = 20_240_501;
/// Start time of the synthetic drive (seconds are added).
const START_TIME: &str = "2024-05-01T13";

#[derive(Clone, Copy, Debug)]
enum Kind {
    Dense,
    Sparse,
    Noisy,
}

impl Kind {
    fn file(self) -> &'static str {
        match self {
            Kind::Dense => "courses/gps/munson-1hz.gpx",
            Kind::Sparse => "courses/gps/munson-sparse.gpx",
            Kind::Noisy => "courses/gps/munson-noisy.gpx",
        }
    }
    fn name(self) -> &'static str {
        match self {
            Kind::Dense => "munson-1hz",
            Kind::Sparse => "munson-sparse",
            Kind::Noisy => "munson-noisy",
        }
    }
    fn how(self) -> String {
        match self {
            Kind::Dense => format!(
                "one fix every {FIX_INTERVAL_S} s while driving at min({:.0} km/h, sqrt({LATERAL_ACCEL_G} g R)); \
                 no noise (positions rounded to 1e-7 degree, elevation to 0.1 m)",
                CRUISE_MPS * 3.6
            ),
            Kind::Sparse => format!(
                "one point every {SPARSE_SPACING_M} m of the centreline; no noise"
            ),
            Kind::Noisy => format!(
                "the munson-1hz fixes plus Gaussian noise of {NOISE_SIGMA_M} m standard deviation on east, \
                 north and elevation (rand StdRng, seed {NOISE_SEED}, rand_distr Normal)"
            ),
        }
    }
}

/// The Munson stand-in as designed: `courses/munson.toml` without its `[calibration]` table (the
/// scales fitted to Table 1 tighten the turns to 25 m and steepen the hill to 20 %). The GPS
/// tracks are made from, and checked against, the design: they test the importer on the
/// designed geometry, which the smoothing bands below were measured on.
fn design_munson() -> Course {
    let text = std::fs::read_to_string("courses/munson.toml").expect("courses/munson.toml");
    let mut spec: toml::Table = toml::from_str(&text).expect("courses/munson.toml parses");
    assert!(
        spec.remove("calibration").is_some(),
        "courses/munson.toml has a [calibration] table"
    );
    let design = toml::to_string(&spec).expect("serialises");
    Course::from_toml_str("courses/munson.toml (design)", &design).expect("the design loads")
}

/// The GPX text of one synthetic track: the designed Munson stand-in (driven clockwise) sampled
/// as described by [`Kind::how`], projected to WGS-84 about (39.47 N, 76.13 W) by the inverse of
/// the importer's ENU projection.
fn gpx_text(kind: Kind) -> String {
    let c = design_munson();
    let len = c.length_m();
    let mut fixes: Vec<(f64, f64)> = Vec::new(); // (time s, station m)
    match kind {
        Kind::Sparse => {
            let mut s = 0.0;
            while s < len {
                fixes.push((s / CRUISE_MPS, s));
                s += SPARSE_SPACING_M;
            }
        }
        Kind::Dense | Kind::Noisy => {
            let (mut t, mut s) = (0.0, 0.0);
            while s < len {
                fixes.push((t, s));
                let k = c.point_at(s).curvature_per_m.abs();
                let v = if k > 0.0 {
                    CRUISE_MPS.min((LATERAL_ACCEL_G * G / k).sqrt())
                } else {
                    CRUISE_MPS
                };
                s += v * FIX_INTERVAL_S;
                t += FIX_INTERVAL_S;
            }
        }
    }
    let ltp = LocalTangentPlane::new(ORIGIN_LAT_DEG, ORIGIN_LON_DEG, BASE_ELEVATION_M);
    let mut rng = StdRng::seed_from_u64(NOISE_SEED);
    let normal = Normal::new(0.0, NOISE_SIGMA_M).expect("sigma > 0");
    let mut pts = String::new();
    for (t, s) in fixes {
        let p = c.point_at(s);
        let (mut x, mut y, mut z) = (p.x_m, p.y_m, p.z_m);
        if let Kind::Noisy = kind {
            x += normal.sample(&mut rng);
            y += normal.sample(&mut rng);
            z += normal.sample(&mut rng);
        }
        let (lat, lon, _) = ltp.to_geodetic([x, y, 0.0]);
        let ts = t.round() as u64;
        assert!(
            ts < 3600,
            "the time stamp format assumes a lap under an hour"
        );
        pts.push_str(&format!(
            "      <trkpt lat=\"{lat:.7}\" lon=\"{lon:.7}\"><ele>{:.1}</ele><time>{START_TIME}:{:02}:{:02}Z</time></trkpt>\n",
            BASE_ELEVATION_M + z,
            ts / 60,
            ts % 60
        ));
    }
    let desc = format!(
        "Synthetic GPS track made by tracksim (tests/course_gps.rs, gpx_text), not a measurement: \
         the Munson stand-in as designed (courses/munson.toml without its [calibration] scales, \
         driven clockwise) sampled as follows: {}; \
         projected to WGS-84 latitude/longitude about {ORIGIN_LAT_DEG} N, {} E (near Aberdeen, \
         MD) through the inverse of the importer's ECEF-ENU projection; elevation = \
         {BASE_ELEVATION_M} m + course elevation.",
        kind.how(),
        ORIGIN_LON_DEG
    );
    format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!--\n{desc}\nRegenerate with the ignored test regenerate_gps_files in tests/course_gps.rs.\n-->\n\
         <gpx version=\"1.1\" creator=\"tracksim tests/course_gps.rs\" xmlns=\"http://www.topografix.com/GPX/1/1\">\n\
         \x20 <metadata>\n    <name>{name}</name>\n    <desc>{desc}</desc>\n  </metadata>\n\
         \x20 <trk>\n    <name>{name}</name>\n    <trkseg>\n{pts}    </trkseg>\n  </trk>\n</gpx>\n",
        name = kind.name()
    )
}

#[test]
#[ignore]
fn regenerate_gps_files() {
    for kind in [Kind::Dense, Kind::Sparse, Kind::Noisy] {
        std::fs::write(kind.file(), gpx_text(kind)).expect("write");
    }
}

#[test]
fn stored_gps_files_are_what_the_generator_makes() {
    for kind in [Kind::Dense, Kind::Sparse, Kind::Noisy] {
        let stored = std::fs::read_to_string(kind.file()).expect("stored file");
        assert!(
            stored == gpx_text(kind),
            "{} differs from its generator",
            kind.file()
        );
    }
}

/// Imported course against the design: per imported sample, the design point it projects to.
struct Fit {
    rms_curvature_err: f64,
    max_lateral_m: f64,
    rms_lateral_m: f64,
    rms_grade_err: f64,
}

fn fit(imported: &Course, design: &Course) -> Fit {
    let (mut sk, mut sg, mut lat, mut sl) = (0.0, 0.0, 0.0_f64, 0.0);
    let mut hint = None;
    let n = imported.sample_count();
    for i in 0..n {
        let p = design.project(imported.x_m()[i], imported.y_m()[i], 0.0, hint);
        hint = Some(p.station_m);
        sk += (imported.curvature_per_m()[i] - p.point.curvature_per_m).powi(2);
        sg += (imported.grade()[i] - p.point.grade).powi(2);
        lat = lat.max(p.lateral_m.abs());
        sl += p.lateral_m.powi(2);
    }
    Fit {
        rms_curvature_err: (sk / n as f64).sqrt(),
        max_lateral_m: lat,
        rms_lateral_m: (sl / n as f64).sqrt(),
        rms_grade_err: (sg / n as f64).sqrt(),
    }
}

/// Each design turn with the imported turn nearest to it (by position along the loop as a
/// fraction of its length): `(design angle, imported angle)`, degrees.
fn matched_turns_deg(c: &Course, design: &Course) -> Vec<(f64, f64)> {
    let mid = |c: &Course, t: &tracksim::course::Turn| {
        let l = c.length_m();
        let end = if t.end_m < t.start_m {
            t.end_m + l
        } else {
            t.end_m
        };
        (0.5 * (t.start_m + end) / l).rem_euclid(1.0)
    };
    design
        .stats()
        .turns
        .iter()
        .map(|d| {
            let md = mid(design, d);
            let near = c
                .stats()
                .turns
                .iter()
                .min_by(|a, b| {
                    let da = (mid(c, a) - md).abs();
                    let db = (mid(c, b) - md).abs();
                    da.min(1.0 - da).total_cmp(&db.min(1.0 - db))
                })
                .expect("turns");
            (d.angle_rad.to_degrees(), near.angle_rad.to_degrees())
        })
        .collect()
}

fn load(kind: Kind) -> Course {
    Course::load(kind.file()).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn dense_track_imports_as_the_loop_it_was_made_from() {
    let design = design_munson();
    let c = load(Kind::Dense);
    assert!(
        matches!(c.closure(), Closure::Detected { .. }),
        "{:?}",
        c.closure()
    );
    assert!(c.source().contains("Synthetic GPS track"));
    assert!((c.length_m() - 2430.0).abs() < 2.0, "{}", c.length_m());
    let f = fit(&c, &design);
    assert!(
        f.max_lateral_m < 0.3,
        "off the design by {} m",
        f.max_lateral_m
    );
    assert!(
        f.rms_lateral_m < 0.05,
        "rms off the design {} m",
        f.rms_lateral_m
    );
    assert!(f.rms_curvature_err < 1.5e-3, "{}", f.rms_curvature_err);
    assert!(f.rms_grade_err < 2e-3, "{}", f.rms_grade_err);
    assert_eq!(c.stats().turn_count(), 12);
    for (d, i) in matched_turns_deg(&c, &design) {
        assert!((d - i).abs() < 3.0, "turn {i} vs design {d}");
    }
    assert!(
        (c.stats().min_radius_m / 40.0 - 1.0).abs() < 0.1,
        "{}",
        c.stats().min_radius_m
    );
}

#[test]
fn sparse_track_gives_the_designed_curvature() {
    let design = design_munson();
    let c = load(Kind::Sparse);
    assert!(c.is_closed());
    let f = fit(&c, &design);
    assert!(
        f.max_lateral_m < 1.0,
        "off the design by {} m",
        f.max_lateral_m
    );
    assert!(f.rms_curvature_err < 3e-3, "{}", f.rms_curvature_err);
    assert_eq!(c.stats().turn_count(), 12);
    for (d, i) in matched_turns_deg(&c, &design) {
        assert!((d - i).abs() < 5.0, "turn {i} vs design {d}");
    }
}

/// Curvature of the raw points resampled linearly at 1 m and differenced: what smoothing avoids.
fn raw_differenced(kind: Kind) -> Vec<(f64, f64, f64)> {
    let text = std::fs::read_to_string(kind.file()).expect("file");
    let t = read_gpx(kind.file(), &text).expect("reads");
    let p = &t.points;
    let mut out = Vec::new(); // (x, y, curvature)
    let mut prev_heading: Option<f64> = None;
    let mut carry = 0.0;
    for w in p.windows(2) {
        let (dx, dy) = (w[1][0] - w[0][0], w[1][1] - w[0][1]);
        let l = dx.hypot(dy);
        let h = dy.atan2(dx);
        let mut s = carry;
        while s < l {
            if let Some(ph) = prev_heading {
                out.push((
                    w[0][0] + dx * s / l,
                    w[0][1] + dy * s / l,
                    wrap_angle(h - ph),
                ));
            }
            prev_heading = Some(h);
            s += 1.0;
        }
        carry = s - l;
    }
    out
}

#[test]
fn noisy_track_raw_curvature_is_noise_but_smoothed_curvature_is_the_design() {
    let design = design_munson();
    let max_design_k = 1.0 / design.stats().min_radius_m;
    // Raw: differenced at 1 m, the curvature error dwarfs the largest designed curvature.
    let raw = raw_differenced(Kind::Noisy);
    let mut hint = None;
    let mut se = 0.0;
    for &(x, y, k) in &raw {
        let p = design.project(x, y, 0.0, hint);
        hint = Some(p.station_m);
        se += (k - p.point.curvature_per_m).powi(2);
    }
    let raw_rms = (se / raw.len() as f64).sqrt();
    assert!(raw_rms > 3.0 * max_design_k, "raw rms {raw_rms}");
    // Smoothed: the estimated noise is the true 1.5 m (the median-of-fourth-differences
    // estimator spreads by 11 % on one sequence of ~220 points, simulated, and ~7.5 % on the
    // two horizontal ones pooled: the bands are about 2.7 sigma), and the curvature follows
    // the design.
    let c = load(Kind::Noisy);
    let rep = c.smoothing().expect("imported");
    assert!((rep.sigma_horizontal_m / 1.5 - 1.0).abs() < 0.2, "{rep:?}");
    assert!((rep.sigma_vertical_m / 1.5 - 1.0).abs() < 0.3, "{rep:?}");
    let f = fit(&c, &design);
    assert!(
        f.rms_curvature_err < 0.25 * max_design_k,
        "{}",
        f.rms_curvature_err
    );
    assert!(f.rms_curvature_err < raw_rms / 20.0);
    // The price of smoothing 1.5 m noise into usable curvature: the line cuts the hairpins.
    // Within two noise sigmas on average, four at worst.
    assert!(
        f.rms_lateral_m < 2.0 * 1.5,
        "rms off the design {} m",
        f.rms_lateral_m
    );
    assert!(
        f.max_lateral_m < 4.0 * 1.5,
        "off the design by {} m",
        f.max_lateral_m
    );
    assert!(f.rms_grade_err < 0.01, "{}", f.rms_grade_err);
    assert_eq!(c.stats().turn_count(), 12, "{:#?}", c.stats().turns);
    for (d, i) in matched_turns_deg(&c, &design) {
        assert!((d - i).abs() < 10.0, "turn {i} vs design {d}");
    }
    println!(
        "noisy: raw rms {raw_rms:.4}/m, smoothed rms {:.4}/m, cut-off {:.0} m, grade rms {:.4}, \
         lateral rms {:.2} m, max {:.2} m",
        f.rms_curvature_err,
        rep.cutoff_horizontal_m,
        f.rms_grade_err,
        f.rms_lateral_m,
        f.max_lateral_m
    );
}
