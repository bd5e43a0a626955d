//! The curvature axis of the quasi-dynamic tables: the steering delta is converged in its node
//! spacing, and it does not depend on how far the axis reaches (a course with one tight turn,
//! or a GPS refit with a noise spike, must not coarsen the cells its gentle turns fall in).

use tracksim::course::Course;
use tracksim::quasi::axis::Axis;
use tracksim::quasi::{extents, quasi_table, QuasiModel, Start, TableAxes, TableResolution};
use tracksim::units::kph_to_mps;
use tracksim::vehicle::model::Vehicle;

/// Table 1's targets, km/h.
const TARGETS_KPH: [f64; 8] = [15.0, 20.0, 25.0, 30.0, 35.0, 40.0, 45.0, 50.0];
/// Targets at which the paper's turns do not slow the vehicle, km/h.
const UNSLOWED_MAX_KPH: f64 = 35.0;

/// The steering delta (%) at every target of Munson on `axes`.
fn deltas(v: &Vehicle, course: &Course, axes: TableAxes) -> Vec<f64> {
    let surface = v.surface(v.default_surface).unwrap();
    let v_max = kph_to_mps(TARGETS_KPH[TARGETS_KPH.len() - 1]);
    let m = QuasiModel::from_axes(v, &surface, axes, v_max, 2).unwrap();
    let t = quasi_table(&m, course, &TARGETS_KPH, Start::Standing).unwrap();
    t.rows.iter().map(|r| r.steer_delta_pct).collect()
}

/// Largest difference (points) of two delta rows at 15-35 km/h and at 40-50 km/h.
fn largest_differences(a: &[f64], b: &[f64]) -> (f64, f64) {
    let mut out = (0.0_f64, 0.0_f64);
    for ((t, x), y) in TARGETS_KPH.iter().zip(a).zip(b) {
        let d = (x - y).abs();
        if *t <= UNSLOWED_MAX_KPH {
            out.0 = out.0.max(d);
        } else {
            out.1 = out.1.max(d);
        }
    }
    out
}

fn setup() -> (Vehicle, Course, TableAxes) {
    let v = Vehicle::bradley().unwrap();
    let course = Course::builtin("munson").unwrap();
    let axes = QuasiModel::axes_for(&course, kph_to_mps(50.0), &TableResolution::default());
    (v, course, axes)
}

#[test]
fn the_steering_delta_is_converged_in_the_curvature_spacing() {
    let (v, course, axes) = setup();
    let k = axes.curvature_per_m;
    assert!(
        (k.hi - k.lo) / (k.n - 1) as f64 <= TableResolution::default().curvature_step_max_per_m,
        "the default layout keeps its cells within the widest allowed"
    );
    let fine = TableAxes {
        curvature_per_m: Axis::new(k.lo, k.hi, 8 * (k.n - 1) + 1),
        ..axes
    };
    let (low, high) = largest_differences(&deltas(&v, &course, axes), &deltas(&v, &course, fine));
    assert!(
        low < 0.02,
        "15-35 km/h: {low:.4} points from an 8x finer axis"
    );
    assert!(
        high < 0.12,
        "40-50 km/h: {high:.4} points from an 8x finer axis"
    );
}

#[test]
fn the_steering_delta_does_not_depend_on_the_curvature_axis_reach() {
    let (v, course, axes) = setup();
    let (g_min, g_max, k_max) = extents(&course);
    // the axes a course ten times as tight at one point would get (a 2.5 m spike in a refit)
    let far = TableAxes::covering(
        axes.speed_mps.hi,
        g_min,
        g_max,
        10.0 * k_max,
        &TableResolution::default(),
    );
    assert_eq!(far.grade, axes.grade);
    let (low, high) = largest_differences(&deltas(&v, &course, axes), &deltas(&v, &course, far));
    assert!(low < 0.02, "15-35 km/h: {low:.4} points between reaches");
    assert!(high < 0.12, "40-50 km/h: {high:.4} points between reaches");
}
