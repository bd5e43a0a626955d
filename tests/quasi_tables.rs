//! The quasi-dynamic tables and laps: agreement with the dynamic model at steady state, the
//! coarse throttle scan against the fine one, interpolation against exact points, and the
//! lap calculation's limits and bookkeeping.

use drivers::{Controls, Pid, PidGains};
use tracksim::analysis::steady::{steady_point, steady_point_scan, QUASI_THROTTLE_SCAN};
use tracksim::course::Course;
use tracksim::quasi::axis::Axis;
use tracksim::quasi::recovery::RUN_DT_S;
use tracksim::quasi::{
    quasi_table, Limit, QuasiModel, QuasiTable, Recovery, Start, SteadyTables, TableAxes,
    TableResolution,
};
use tracksim::sim::run::Simulation;
use tracksim::units::kph_to_mps;
use tracksim::vehicle::hull::resistance::Grade;
use tracksim::vehicle::hull::Ground;
use tracksim::vehicle::model::Vehicle;

/// PI gains (throttle per m/s, per m) of the test's speed holder: slow and safe; the steady
/// average is what matters, not the transient.
const HOLD: PidGains = PidGains {
    kp: 0.15,
    ki: 0.03,
    kd: 0.0,
};

/// Fuel rate (L/h) of the dynamic model held at `kph` on `grade` by a PI throttle loop, averaged
/// over the last 15 s of a 90 s run.
fn dynamic_fuel_lph(v: &Vehicle, kph: f64, grade: f64) -> (f64, f64) {
    let surface = v.surface(v.default_surface).unwrap();
    let ground = Ground {
        grade: Grade::from_fraction(grade),
        surface,
    };
    let dt = 2e-3;
    let mut sim = Simulation::new(v, dt);
    let mut pid = Pid::new(HOLD, 0.0, 1.0);
    let mut c = Controls::default();
    let (mut fuel, mut speed, mut n) = (0.0, 0.0, 0usize);
    let lph = 3600.0 / v.engine.fuel_density_kg_per_l();
    let mut k = 0usize;
    while sim.state.t < 90.0 {
        if k.is_multiple_of(5) {
            c.throttle = pid.update(kph_to_mps(kph), sim.observation(None).speed_mps, 5.0 * dt);
        }
        k += 1;
        sim.step(c, ground).unwrap();
        let s = sim.signals();
        if sim.state.t > 75.0 {
            fuel += s.fuel_kgps * lph;
            speed += s.speed_mps * 3.6;
            n += 1;
        }
    }
    (fuel / n as f64, speed / n as f64)
}

#[test]
fn steady_tables_agree_with_the_dynamic_model_at_steady_state_within_one_percent() {
    let v = Vehicle::bradley().unwrap();
    let surface = v.surface(v.default_surface).unwrap();
    // grid nodes, so the table entry is the steady solve itself
    let axes = TableAxes {
        speed_mps: Axis::new(kph_to_mps(20.0), kph_to_mps(30.0), 2),
        grade: Axis::new(0.0, 0.04, 2),
        curvature_per_m: Axis::new(0.0, 0.0, 1),
    };
    let t = SteadyTables::build(&v, &surface, axes, 2);
    for (kph, g) in [(20.0, 0.0), (30.0, 0.0), (20.0, 0.04), (30.0, 0.04)] {
        let (table, _, _) = t.fuel_lph(&v, kph_to_mps(kph), g, 0.0).unwrap();
        let (dynamic, held) = dynamic_fuel_lph(&v, kph, g);
        assert!(
            (held - kph).abs() < 0.05,
            "the PI loop held {held} km/h for {kph}"
        );
        let err = table / dynamic - 1.0;
        assert!(
            err.abs() < 0.01,
            "{kph} km/h, grade {g}: table {table:.3} L/h vs dynamic {dynamic:.3} L/h ({:.2} %)",
            100.0 * err
        );
    }
}

/// The table's entries are solved when first read: at a node the value is the steady solve's
/// (to the round-off of locating the node on the axis), only the entries read are solved, and a
/// Table 1 run reads a minority of them.
#[test]
fn table_entries_are_solved_when_read_and_are_the_steady_solves() {
    let v = Vehicle::bradley().unwrap();
    let surface = v.surface(v.default_surface).unwrap();
    let course = Course::builtin("munson").unwrap();
    let targets = [15.0, 30.0, 50.0];
    let m = QuasiModel::for_targets(&v, &surface, &course, &targets, 2).unwrap();
    let before = m.tables.stats();
    assert_eq!(
        before.computed, 0,
        "nothing is solved before a lap reads it"
    );
    let axes = *m.tables.axes();
    let (speed, grade, k) = (
        axes.speed_mps.node(9),
        axes.grade.node(3),
        axes.curvature_per_m.node(2),
    );
    let (f, _, from_table) = m.tables.fuel_lph(&v, speed, grade, k).unwrap();
    assert!(from_table);
    let exact = steady_point_scan(&v, speed, grade, 1.0 / k, &surface, QUASI_THROTTLE_SCAN);
    assert!(
        (f / exact.fuel_rate_lph - 1.0).abs() < 1e-12,
        "{f} vs {}",
        exact.fuel_rate_lph
    );
    // a point at the nodes reads its cell's eight corners
    assert_eq!(m.tables.stats().computed, 8);
    quasi_table(&m, &course, &targets, Start::Standing).unwrap();
    let after = m.tables.stats();
    assert_eq!(after.entries, axes.len());
    assert!(
        after.computed > 8 && 2 * after.computed < after.entries,
        "{} of {} entries solved",
        after.computed,
        after.entries
    );
}

#[test]
fn the_coarse_throttle_scan_finds_the_same_points_as_the_fine_one() {
    let v = Vehicle::bradley().unwrap();
    let surface = v.surface(v.default_surface).unwrap();
    for &(kph, g, r) in &[
        (10.0, 0.0, f64::INFINITY),
        (25.0, 0.05, 60.0),
        (40.0, -0.03, 100.0),
        (15.0, 0.1, 30.0),
        (45.0, 0.0, f64::INFINITY),
    ] {
        let fine = steady_point(&v, kph_to_mps(kph), g, r, &surface);
        let coarse = steady_point_scan(&v, kph_to_mps(kph), g, r, &surface, QUASI_THROTTLE_SCAN);
        assert_eq!(fine.feasible, coarse.feasible, "{kph} km/h {g} {r}");
        if fine.feasible {
            assert!(
                (fine.fuel_rate_lph - coarse.fuel_rate_lph).abs() < 1e-6 * fine.fuel_rate_lph,
                "{kph} km/h: {} vs {}",
                fine.fuel_rate_lph,
                coarse.fuel_rate_lph
            );
        }
    }
}

#[test]
fn interpolated_fuel_is_within_one_percent_of_exact_points_between_nodes() {
    let v = Vehicle::bradley().unwrap();
    let surface = v.surface(v.default_surface).unwrap();
    let axes = TableAxes::covering(
        kph_to_mps(40.0),
        -0.05,
        0.05,
        1.0 / 40.0,
        &TableResolution::default(),
    );
    let t = SteadyTables::build(&v, &surface, axes, 2);
    let mut checked = 0;
    for &(kph, g, k) in &[
        (17.3, 0.013, 0.0),
        (23.9, -0.021, 0.011),
        (31.7, 0.032, 0.007),
        (36.1, 0.004, 0.019),
    ] {
        let exact = steady_point_scan(
            &v,
            kph_to_mps(kph),
            g,
            1.0 / k,
            &surface,
            QUASI_THROTTLE_SCAN,
        );
        if !exact.feasible {
            continue;
        }
        let (interp, _, from_table) = t.fuel_lph(&v, kph_to_mps(kph), g, k).unwrap();
        if from_table {
            checked += 1;
            let err = interp / exact.fuel_rate_lph - 1.0;
            assert!(
                err.abs() < 0.01,
                "{kph} km/h {g} 1/{:.0} m: {interp:.3} vs {:.3} ({:.2} %)",
                1.0 / k,
                exact.fuel_rate_lph,
                100.0 * err
            );
        }
    }
    assert!(checked >= 3, "only {checked} interior points checked");
}

/// The largest relative difference between two Table 1s' speed and fuel columns (both laps).
fn table1_largest_change(a: &QuasiTable, b: &QuasiTable) -> f64 {
    let mut worst: f64 = 0.0;
    for (x, y) in a.rows.iter().zip(&b.rows) {
        for (p, q) in [(&x.no_steer, &y.no_steer), (&x.steer, &y.steer)] {
            worst = worst
                .max((p.avg_speed_kph / q.avg_speed_kph - 1.0).abs())
                .max((p.fuel_l_per_100km / q.fuel_l_per_100km - 1.0).abs());
        }
    }
    worst
}

#[test]
fn recovery_acceleration_falls_with_speed_and_grade() {
    let v = Vehicle::bradley().unwrap();
    let surface = v.surface(v.default_surface).unwrap();
    let r = Recovery::build(&v, &surface, Axis::new(0.0, 0.1, 2), 15.0, 2).unwrap();
    let a = |kph: f64, g: f64| r.accel_mps2(kph_to_mps(kph), g);
    assert!(a(0.0, 0.0) > 0.5, "from rest: {}", a(0.0, 0.0));
    assert!(
        a(40.0, 0.0) < a(20.0, 0.0),
        "{} {}",
        a(40.0, 0.0),
        a(20.0, 0.0)
    );
    // The grade costs acceleration, but at 10 km/h less than g sin(theta) m / m_eff (~0.8 m/s²):
    // there the level-road acceleration is set by the ratio controller's rate (the engine has
    // power to spare), not by power, so part of the grade is absorbed by the spare power.
    assert!(
        a(10.0, 0.1) < a(10.0, 0.0) - 0.1,
        "{} {}",
        a(10.0, 0.1),
        a(10.0, 0.0)
    );
    assert!(
        a(30.0, 0.1) < a(30.0, 0.0) - 0.5,
        "power-limited at 30 km/h: {} {}",
        a(30.0, 0.1),
        a(30.0, 0.0)
    );
    // the terminal speed on 10 % matches the steady speed on grade (performance: ~31 km/h)
    let top10 = r.terminal_mps()[1] * 3.6;
    assert!(top10 > 20.0 && top10 < 40.0, "{top10}");
}

/// Step-size study of the recovery runs: Table 1 (both laps' average speed and fuel at the eight
/// targets) from full-throttle runs at the default step against runs at the dynamic laps' 2 ms.
/// Measured on the embedded defaults: at most 0.0083 % apart (the 50 km/h fuel), where the
/// quasi method's columns may move by 0.1 %.
#[test]
fn recovery_runs_at_the_default_step_give_the_table_of_2_ms_runs() {
    let v = Vehicle::bradley().unwrap();
    let surface = v.surface(v.default_surface).unwrap();
    let course = Course::builtin("munson").unwrap();
    let targets = [15.0, 20.0, 25.0, 30.0, 35.0, 40.0, 45.0, 50.0];
    let coarse = QuasiModel::for_targets(&v, &surface, &course, &targets, 2).unwrap();
    const {
        assert!(
            RUN_DT_S > 2e-3,
            "the study compares a coarser step with 2 ms"
        )
    };
    let mut fine = coarse.clone();
    fine.recovery = Recovery::build_with_step(
        &v,
        &surface,
        coarse.tables.axes().grade,
        // the speed span QuasiModel::build gives the runs: the highest target plus its margin
        coarse.recovery.speed_span_mps(),
        2e-3,
        2,
    )
    .unwrap();
    let a = quasi_table(&coarse, &course, &targets, Start::Standing).unwrap();
    let b = quasi_table(&fine, &course, &targets, Start::Standing).unwrap();
    let worst = table1_largest_change(&a, &b);
    assert!(worst < 2e-4, "Table 1 moved by {:.4} %", 100.0 * worst);
}

/// The recovery runs end once no speed node has been passed for `NODE_WAIT_S`: Table 1 against
/// runs that go on to the terminal acceleration or the timeout. Measured on the embedded
/// defaults: at most 0.014 % apart (the 50 km/h fuel), where the quasi method's columns may move
/// by 0.1 %.
#[test]
fn recovery_runs_that_stop_once_no_node_is_passed_give_the_table_of_whole_runs() {
    let v = Vehicle::bradley().unwrap();
    let surface = v.surface(v.default_surface).unwrap();
    let course = Course::builtin("munson").unwrap();
    let targets = [15.0, 20.0, 25.0, 30.0, 35.0, 40.0, 45.0, 50.0];
    let short = QuasiModel::for_targets(&v, &surface, &course, &targets, 2).unwrap();
    let mut whole = short.clone();
    whole.recovery = Recovery::build_with_runs(
        &v,
        &surface,
        short.tables.axes().grade,
        short.recovery.speed_span_mps(),
        RUN_DT_S,
        f64::INFINITY,
        2,
    )
    .unwrap();
    // the wait changes something (the runs on the steep nodes end earlier) ...
    assert_ne!(
        short.recovery.terminal_mps(),
        whole.recovery.terminal_mps(),
        "no run ended by the node wait"
    );
    let a = quasi_table(&short, &course, &targets, Start::Standing).unwrap();
    let b = quasi_table(&whole, &course, &targets, Start::Standing).unwrap();
    let worst = table1_largest_change(&a, &b);
    // ... but not Table 1 beyond the limit
    assert!(worst < 1e-3, "Table 1 moved by {:.4} %", 100.0 * worst);
}

#[test]
fn quasi_laps_never_exceed_the_target_and_account_for_every_metre() {
    let v = Vehicle::bradley().unwrap();
    let surface = v.surface(v.default_surface).unwrap();
    let course = Course::builtin("munson").unwrap();
    let targets = [20.0, 30.0];
    let m = QuasiModel::for_targets(&v, &surface, &course, &targets, 2).unwrap();
    let t = quasi_table(&m, &course, &targets, Start::Standing).unwrap();
    for row in &t.rows {
        for lap in &row.laps {
            let vmax = lap.profile.iter().map(|p| p.speed_mps).fold(0.0, f64::max);
            assert!(vmax <= kph_to_mps(row.target_kph) + 1e-9, "{vmax}");
            let s = lap.limits;
            let total = s.target_m + s.grade_m + s.turn_m + s.recovery_m;
            assert!(
                (total - lap.distance_m).abs() < 1e-6,
                "{total} vs {}",
                lap.distance_m
            );
            assert!(s.recovery_m > 0.0, "a standing start recovers from rest");
            assert_eq!(lap.profile[0].speed_mps, 0.0);
            assert!(lap.avg_speed_kph < row.target_kph);
        }
        // without steering no metre is turn-limited, and steering never makes the lap cheaper
        assert_eq!(row.laps[0].limits.turn_m, 0.0);
        assert!(row.steer_delta_pct > 0.0, "{}", row.steer_delta_pct);
    }
    // a flying lap starts at speed, so it is faster than a standing one
    let fly = m
        .lap(&course, kph_to_mps(30.0), false, Start::Flying)
        .unwrap();
    assert!(fly.avg_speed_kph > t.rows[1].no_steer.avg_speed_kph);
    assert!(fly.profile.iter().any(|p| p.limit == Limit::Target));
}

#[test]
fn a_turn_lateral_limit_caps_every_turning_metre_and_leaves_the_straight_lap_alone() {
    let v = Vehicle::bradley().unwrap();
    let surface = v.surface(v.default_surface).unwrap();
    let course = Course::builtin("munson").unwrap();
    let mut m = QuasiModel::for_targets(&v, &surface, &course, &[50.0], 2).unwrap();
    let target = kph_to_mps(50.0);
    let free = m.lap(&course, target, true, Start::Flying).unwrap();
    let free_no = m.lap(&course, target, false, Start::Flying).unwrap();
    let a = 0.2 * tracksim::units::G; // well below the embedded turns' steady limit at 50 km/h
    m.turn_lateral_limit_mps2 = a;
    let capped = m.lap(&course, target, true, Start::Flying).unwrap();
    let capped_no = m.lap(&course, target, false, Start::Flying).unwrap();
    let k = course.curvature_per_m();
    for (p, k) in capped.profile.iter().zip(k) {
        let v_cap = (a / k.abs()).sqrt();
        assert!(p.speed_mps <= v_cap + 1e-9, "{p:?} above {v_cap} m/s");
    }
    assert!(capped.limits.turn_m > free.limits.turn_m);
    assert!(capped.avg_speed_kph < free.avg_speed_kph);
    // without steering the curvature is zero: the cap does not act
    assert_eq!(capped_no.fuel_l, free_no.fuel_l);
}
