//! Kinematic checks of the HMPT500-3 network: Willis equations, the exact averager, rank of the
//! paper's 22-unknown system in every range, synchronous shifts, steering, pivot, and the reduced
//! straight-line relations [@drv-reduced-model].

mod common;

use common::{bradley, W_RATED};
use tracksim::vehicle::transmission::hmpt500::ReducedModel;
use tracksim::vehicle::transmission::range_map::full_speed_system;
use tracksim::vehicle::transmission::report::shift_mismatch;
use tracksim::vehicle::transmission::spec::PlanetaryKind;

/// Strokes that sweep each range and a little steer either way.
fn sweep(t: &tracksim::vehicle::transmission::Transmission, r: usize) -> Vec<[f64; 2]> {
    let def = &t.network.ranges[r];
    let mut v = Vec::new();
    for i in 0..=10 {
        let e = def.stroke_start + (def.stroke_end - def.stroke_start) * i as f64 / 10.0;
        for d in [-0.2, 0.0, 0.13] {
            v.push([e - d, e + d]);
        }
    }
    v
}

#[test]
fn the_network_has_the_papers_22_unknown_speeds() {
    let (_, t) = bradley();
    assert_eq!(t.network.unknowns(), 22);
    assert_eq!(t.network.planetaries.len(), 6);
}

#[test]
fn willis_equation_holds_for_both_planetary_kinds_in_every_range() {
    // Simple: (w_s - w_c)/(w_r - w_c) = -k. Double pinion: = +k (paper eq. 1 rearranged).
    let (_, t) = bradley();
    let mut kinds = [false; 2];
    for r in 0..t.range_count() {
        for e in sweep(&t, r) {
            let w = t.member_speeds(r, W_RATED, e).unwrap();
            for p in &t.network.planetaries {
                let lhs = w[p.sun] - w[p.carrier];
                let sign = match p.kind {
                    PlanetaryKind::Simple => -1.0,
                    PlanetaryKind::DoublePinion => 1.0,
                };
                let rhs = sign * p.k * (w[p.ring] - w[p.carrier]);
                assert!(
                    (lhs - rhs).abs() < 1e-9 * W_RATED,
                    "set {} range {r} e {e:?}",
                    p.name
                );
                kinds[(sign > 0.0) as usize] = true;
            }
        }
    }
    assert!(kinds[0] && kinds[1], "both kinds exercised");
}

#[test]
fn double_pinion_ring_is_the_exact_average_of_the_two_motors() {
    let (_, t) = bradley();
    let d = t
        .network
        .planetaries
        .iter()
        .find(|p| p.name == "D")
        .unwrap();
    assert_eq!(d.kind, PlanetaryKind::DoublePinion);
    assert_eq!(d.k, 2.0);
    let ml = t.network.hsu[0].motor;
    let mr = t.network.hsu[1].motor;
    for r in 0..t.range_count() {
        for e in sweep(&t, r) {
            let w = t.member_speeds(r, W_RATED, e).unwrap();
            let avg = 0.5 * (w[d.sun] + w[d.carrier]);
            assert!((w[d.ring] - avg).abs() < 1e-12 * W_RATED);
            // and it averages the motors (both driven through 31:36)
            assert!((w[d.ring] - 0.5 * (w[ml] + w[mr]) * 31.0 / 36.0).abs() < 1e-9 * W_RATED);
        }
    }
}

#[test]
fn every_range_full_22_unknown_system_is_nonsingular_and_matches_the_map() {
    let (_, t) = bradley();
    for r in 0..t.range_count() {
        for e in sweep(&t, r) {
            let (a, b) = full_speed_system(&t.network, r, e);
            assert_eq!(a.nrows(), 22, "range {r}: square");
            assert_eq!(a.ncols(), 22);
            let sv = a.clone().svd(false, false).singular_values;
            let cond = sv.max() / sv.min();
            assert!(cond < 1e3, "range {r} e {e:?}: condition {cond}");
            let x = a.lu().solve(&b).unwrap();
            let w = t.member_speeds(r, 1.0, e).unwrap();
            for i in 0..22 {
                assert!(
                    (x[i] - w[i + 1]).abs() < 1e-10,
                    "range {r} node {}",
                    t.node_name(i + 1)
                );
            }
        }
    }
}

#[test]
fn member_speeds_are_continuous_at_every_synchronous_shift() {
    let (_, t) = bradley();
    let m = shift_mismatch(&t, W_RATED);
    assert!(m < 1e-12, "largest relative mismatch {m}");
}

#[test]
fn a_non_synchronous_shift_would_be_detected() {
    // Guard that the mismatch measure can fail: compare range 2 at its start with range 3 at its
    // start (different strokes' member speeds).
    let (_, t) = bradley();
    let a = t.member_speeds(1, W_RATED, [1.0, 1.0]).unwrap();
    let b = t.member_speeds(2, W_RATED, [-1.0, -1.0]).unwrap();
    let worst = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(worst > 1.0);
}

#[test]
fn range_ends_are_near_the_public_estimates_and_contiguous() {
    let (f, t) = bradley();
    let r_s = f.running_gear.sprocket_radius_m;
    let v = |r: usize, e: f64| {
        let g = t.sprocket_ratio(r, [e, e]).unwrap();
        0.5 * (g[0] + g[1]) * W_RATED * r_s * 3.6
    };
    // [@est-range-speeds] at 2600 rpm for the gear train's full sweeps (range 3 to e = +1, the kinematic
    // 66 km/h); the spec ends range 3's sweep earlier (calibrated to the 61 km/h top speed).
    let targets = [11.0, 27.0, 66.0];
    for (i, &r) in t.forward.iter().enumerate() {
        let def = &t.network.ranges[r];
        let full_end = if i == 2 { 1.0 } else { def.stroke_end };
        let end = v(r, full_end);
        assert!(
            (end / targets[i] - 1.0).abs() < 0.005,
            "range {} ends at {end}",
            def.name
        );
        let end = v(r, def.stroke_end);
        if i + 1 < t.forward.len() {
            let next = t.forward[i + 1];
            let start = v(next, t.network.ranges[next].stroke_start);
            assert!((start - end).abs() < 1e-9);
        }
    }
    assert!(v(t.forward[0], 0.0).abs() < 1e-12, "range 1 starts at rest");
}

#[test]
fn steering_speed_difference_is_the_same_in_every_range() {
    // [@drv-steer-speed-difference]: dV = 2 d g_s w_e r / ((1 + k) FD), independent of range: 2.2 km/h per 0.1 of d.
    let (f, t) = bradley();
    let r_s = f.running_gear.sprocket_radius_m;
    let g_s = 37.0 / 74.0;
    let k = 2.0;
    let expected = 2.0 * 0.1 * g_s * W_RATED * r_s / ((1.0 + k) * t.final_drive_ratio);
    for r in 0..t.range_count() {
        for e in sweep(&t, r) {
            let em = 0.5 * (e[0] + e[1]);
            let g = t.sprocket_ratio(r, [em - 0.1, em + 0.1]).unwrap();
            let dv = (g[1] - g[0]) * W_RATED * r_s;
            assert!(
                (dv - expected).abs() < 1e-9,
                "range {r}: {dv} vs {expected}"
            );
        }
    }
    assert!((expected * 3.6 - 2.2).abs() < 0.02);
}

#[test]
fn pivot_steer_gives_equal_and_opposite_sprocket_speeds() {
    let (_, t) = bradley();
    let r1 = t.forward[0];
    for d in [0.05, 0.2, 0.35] {
        let g = t.sprocket_ratio(r1, [-d, d]).unwrap();
        assert!(g[1] > 0.0, "right track forward for a left pivot");
        assert!((g[0] + g[1]).abs() < 1e-14, "{g:?}");
    }
}

#[test]
fn the_network_reproduces_the_reduced_straight_line_relations() {
    // [@drv-reduced-model]: per side w_o = (g_s w_m + k w_r)/(1 + k), w_r = a_r w_e + b_r w_m, with the
    // closed-form a_r, b_r from the range-end ratios s_i.
    let (_, t) = bradley();
    let fd = t.final_drive_ratio;
    let s: Vec<f64> = t
        .forward
        .iter()
        .enumerate()
        .map(|(i, &r)| {
            // the gear train's range ends (range 3 at its full sweep e = +1)
            let e = if i == 2 {
                1.0
            } else {
                t.network.ranges[r].stroke_end
            };
            t.sprocket_ratio(r, [e; 2]).unwrap()[0]
        })
        .collect();
    let model = ReducedModel {
        k: 2.0,
        final_drive: fd,
        g_p: 1.0,
        s: [s[0], s[1], s[2]],
    };
    assert!((model.g_hs() - 0.5).abs() < 1e-12, "g_hs = 37/74");
    let ring = t.network.node("L.ring").unwrap();
    for (i, &r) in t.forward.iter().enumerate() {
        let (a, b) = model.ring_coefficients(i);
        for e in sweep(&t, r) {
            if e[0] != e[1] {
                continue;
            }
            let w = t.member_speeds(r, 1.0, e).unwrap();
            let wm = e[0]; // g_p = 1
            assert!(
                (w[ring] - (a + b * wm)).abs() < 1e-12,
                "range {i} ring at e {e:?}"
            );
            let out = t.ratios(r, e).unwrap().output[0];
            assert!((out - model.output_ratio(i, e[0])).abs() < 1e-12);
        }
    }
    // The table of [@drv-reduced-model] (a2 = -b2 = 0.4308, a3 = 1.0542, b3 = 0.1927) was for exact 11/27/66 km/h
    // ends; integer teeth move them by under 0.5 %.
    let (a2, b2) = model.ring_coefficients(1);
    let (a3, b3) = model.ring_coefficients(2);
    for (got, want) in [(a2, 0.4308), (-b2, 0.4308), (a3, 1.0542), (b3, 0.1927)] {
        assert!((got / want - 1.0).abs() < 0.01, "{got} vs {want}");
    }
}
