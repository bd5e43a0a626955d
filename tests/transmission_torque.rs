//! Torque and power checks: lossless power balance (property test), closed-form torques of the
//! hydrostatic range, member equilibrium, losses never create power, efficiency bands.

mod common;

use common::{bradley, W_RATED};
use proptest::prelude::*;
use tracksim::vehicle::transmission::report::power_checks;
use tracksim::vehicle::transmission::LossMode;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn lossless_power_in_equals_power_out(
        r in 0usize..4, f in 0.0f64..=1.0, d in -0.25f64..0.25,
        tl in -60e3f64..60e3, tr in -60e3f64..60e3, rpm in 600.0f64..2900.0,
    ) {
        let (_, t) = bradley();
        let t = t.with_loss_mode(LossMode::Lossless);
        let def = &t.network.ranges[r];
        let e_avg = def.stroke_start + f * (def.stroke_end - def.stroke_start);
        let w = rpm * std::f64::consts::PI / 30.0;
        let op = t.evaluate(r, w, [e_avg - d, e_avg + d], [tl, tr]).unwrap();
        let p_in = op.input_torque_nm * w;
        let p_out = tl * op.sprocket_ratio[0] * w + tr * op.sprocket_ratio[1] * w;
        let scale = (tl * op.sprocket_ratio[0] * w).abs() + (tr * op.sprocket_ratio[1] * w).abs() + 1.0;
        prop_assert!((p_in - p_out).abs() <= 1e-12 * scale, "p_in {} p_out {}", p_in, p_out);
        // HSU power balance: each unit's pump power equals its motor power (lossless).
        let q = op.ratios;
        for s in 0..2 {
            let e = [e_avg - d, e_avg + d][s];
            let p_pump = e * op.ideal.motor_nm[s] * q.pump[s] * w;
            let p_motor = op.ideal.motor_nm[s] * q.motor[s] * w;
            prop_assert!((p_pump - p_motor).abs() <= 1e-9 * (p_pump.abs() + 1.0));
        }
    }

    #[test]
    fn losses_never_create_power(
        r in 0usize..4, f in 0.0f64..=1.0, d in -0.25f64..0.25,
        tl in -60e3f64..60e3, tr in -60e3f64..60e3, rpm in 600.0f64..2900.0,
    ) {
        let (_, t) = bradley();
        let def = &t.network.ranges[r];
        let e_avg = def.stroke_start + f * (def.stroke_end - def.stroke_start);
        let w = rpm * std::f64::consts::PI / 30.0;
        let op = t.evaluate(r, w, [e_avg - d, e_avg + d], [tl, tr]).unwrap();
        let l = op.losses;
        for v in [l.planetary_w, l.gears_w, l.hsu_w[0], l.hsu_w[1], l.spin_w, l.final_drive_w[0], l.final_drive_w[1]] {
            prop_assert!(v >= 0.0);
        }
        let p_in = op.input_torque_nm * w;
        let p_out = tl * op.sprocket_ratio[0] * w + tr * op.sprocket_ratio[1] * w;
        prop_assert!(p_in - p_out >= -1e-9 * (p_in.abs() + 1.0), "input {} below output {}", p_in, p_out);
        prop_assert!((p_in - p_out - l.total_w()).abs() <= 1e-9 * (p_in.abs() + l.total_w() + 1.0));
    }
}

#[test]
fn the_report_sweep_closes_power_and_member_equilibrium() {
    let (_, t) = bradley();
    let (p, eq) = power_checks(&t, W_RATED);
    assert!(p < 1e-12, "power error {p}");
    assert!(eq < 1e-9, "equilibrium residual {eq}");
}

#[test]
fn member_torques_of_several_sets_are_the_one_set_sums_bit_for_bit() {
    let (_, t) = bradley();
    let t = t.with_loss_mode(LossMode::Lossless);
    const SETS: usize = 3;
    let nodes = t.network.nodes.len();
    for r in 0..t.range_count() {
        let def = &t.network.ranges[r];
        let e = [def.stroke_start - 0.1, def.stroke_end + 0.1];
        let mut ports = [[0.0; SETS]; 7];
        let mut one = Vec::new();
        for (j, tq) in [[-30e3, 1e3], [12e3, 40e3], [-8e3, -8e3]]
            .iter()
            .enumerate()
        {
            let op = t.evaluate(r, W_RATED, e, *tq).unwrap();
            let fd = t.final_drive_ratio;
            let p = op.ideal.port_torques(e, [tq[0] / fd, tq[1] / fd]);
            for (column, x) in ports.iter_mut().zip(p) {
                column[j] = x;
            }
            let mut node_t = vec![0.0; nodes];
            t.member_torques_into(r, &p, &mut node_t);
            one.push(node_t);
        }
        let mut sets = vec![[f64::NAN; SETS]; nodes];
        t.member_torques_sets_into(r, &ports, &mut sets);
        for (i, per_set) in sets.iter().enumerate() {
            for (j, x) in per_set.iter().enumerate() {
                assert_eq!(
                    x.to_bits(),
                    one[j][i].to_bits(),
                    "range {r} node {i} set {j}"
                );
            }
        }
    }
}

#[test]
fn hydrostatic_range_torques_match_the_closed_form() {
    // Range 1: ring shaft held, w_o = g_s w_m / (1 + k), so a lossless motor carries
    // lambda = T_o g_s / (1 + k), the pump absorbs e * lambda at engine speed (g_p = 1), and the
    // pressure is 2 pi lambda / D.
    let (_, t) = bradley();
    let t = t.with_loss_mode(LossMode::Lossless);
    let (g_s, k, fd) = (0.5, 2.0, t.final_drive_ratio);
    let e = 0.6;
    let t_s = [20e3, 5e3];
    let op = t.evaluate(t.forward[0], W_RATED, [e, e], t_s).unwrap();
    for (s, ts) in t_s.iter().enumerate() {
        let lam = ts / fd * g_s / (1.0 + k);
        assert!((op.ideal.motor_nm[s] - lam).abs() < 1e-9 * lam);
        let p = 2.0 * std::f64::consts::PI * lam / (220e-6);
        assert!((op.pressure_pa[s] - p).abs() < 1e-6 * p);
    }
    let t_in = e * (op.ideal.motor_nm[0] + op.ideal.motor_nm[1]);
    assert!((op.input_torque_nm - t_in).abs() < 1e-9 * t_in);
}

#[test]
fn no_torque_bias_the_split_comes_from_the_load() {
    // The paper's finding: the speed split is enforced, the torque split is whatever the vehicle
    // asks for. Same strokes, different torque splits: both solve, with different pressures.
    let (_, t) = bradley();
    let a = t.evaluate(2, W_RATED, [0.1, 0.2], [10e3, 10e3]).unwrap();
    let b = t.evaluate(2, W_RATED, [0.1, 0.2], [25e3, -5e3]).unwrap();
    assert_eq!(a.sprocket_ratio, b.sprocket_ratio);
    assert!((a.pressure_pa[0] - b.pressure_pa[0]).abs() > 1e5);
}

#[test]
fn efficiencies_fall_in_the_estimated_bands() {
    // [@est-transmission-efficiency]: range 1 overall 0.72-0.80; ranges 2 and 3 0.84-0.90 peaking near e = 0.
    // The HSU coefficients were set from the HSU band (0.80-0.85), so these overall figures are
    // an out-of-sample check of the loss model, with 2 points of slack either way.
    let (f, t) = bradley();
    let rep = tracksim::vehicle::transmission::report::report(
        &t,
        2600.0,
        f.running_gear.sprocket_radius_m,
        390e3,
    );
    let r1 = &rep.ranges[0];
    assert!(
        (0.70..=0.82).contains(&r1.efficiency_mid),
        "range 1 {}",
        r1.efficiency_mid
    );
    for r in &rep.ranges[1..] {
        assert!(
            (0.82..=0.92).contains(&r.efficiency_mid),
            "range {} mid {}",
            r.name,
            r.efficiency_mid
        );
        if r.stroke_end.abs() == 1.0 {
            // a full sweep ends where the hydrostatic power share is largest
            assert!(r.efficiency_mid > r.efficiency_end, "peaks mid-range");
        }
    }
}
