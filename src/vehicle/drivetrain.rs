//! The drivetrain and hull accelerations, solved simultaneously (source paper eq. 4-5
//! [@paper-eq4-5] joined to the planar hull).
//!
//! The HMPT500-3 ties each sprocket to the engine through a stroke-set ratio, `S_i = G_i w_E`
//! (eq. 5), and the Merritt kinematics tie the hull to the sprockets, `V = r (S_L + S_R)/2` and
//! `Omega = r (S_R - S_L) / B_eff` (eq. 6 with `B_eff = W + beta L`). Nine unknowns — engine,
//! two sprocket, translational and yaw accelerations, two sprocket torques and two track forces —
//! satisfy nine linear equations:
//!
//! ```text
//! 1  I_E dw_E   = T_E - T_loss - G_L T_L - G_R T_R          engine and transmission input (eq. 4)
//! 2  dS_L       = G_L dw_E + G'_L w_E                       ratio kinematics (eq. 5 differentiated)
//! 3  dS_R       = G_R dw_E + G'_R w_E
//! 4  I_s dS_L   = T_L - r F_L - T_bL                        left sprocket and track
//! 5  I_s dS_R   = T_R - r F_R - T_bR
//! 6  m dV       = F_L + F_R - R_x                           hull, longitudinal
//! 7  I_z dOmega = (F_R - F_L) W/2 + M_z                     hull, yaw (lever arm: the true tread)
//! 8  dV         = r (dS_L + dS_R)/2                         Merritt kinematics
//! 9  dOmega     = r (dS_R - dS_L)/B_eff
//! ```
//!
//! Everything is linear in `dw_E`, so eliminating 2-9 into 1 gives one scalar equation with the
//! effective inertia `I_E + G_L^2 I_s + G_R^2 I_s + m (r Gbar)^2 + I_z (r dG / B_eff)^2`-like terms
//! (exactly eq. 4 when the hull terms are folded into the sprocket inertias), then
//! back-substitution. The test compares it with a dense 9x9 solve. `T_L`, `T_R` are the torques
//! the final drives deliver to the sprockets (the transmission's torque solve takes them from
//! here: the HMPT500-3 has no inherent torque bias).

/// Constant inertias and geometry of the drivetrain and hull.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrivetrainParams {
    /// Engine plus transmission-input inertia at the engine shaft, kg·m².
    pub engine_inertia_kgm2: f64,
    /// Lumped sprocket, track and road-wheel inertia per side at the sprocket, kg·m².
    pub sprocket_inertia_kgm2: f64,
    /// Vehicle mass, kg.
    pub mass_kg: f64,
    /// Yaw inertia about the centre of gravity, kg·m².
    pub yaw_inertia_kgm2: f64,
    /// Sprocket pitch radius, m.
    pub sprocket_radius_m: f64,
    /// Track centre distance `W`, m.
    pub tread_m: f64,
    /// Effective tread `W + beta L` of the Merritt kinematics, m.
    pub effective_tread_m: f64,
}

/// What acts on the drivetrain at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DrivetrainInput {
    /// Engine speed, rad/s.
    pub engine_speed_radps: f64,
    /// Net engine torque delivered to the transmission input, N·m.
    pub engine_torque_nm: f64,
    /// Transmission loss torque drawn from the input, N·m (loss power / engine speed).
    pub loss_torque_nm: f64,
    /// Sprocket-to-engine speed ratios `G_L`, `G_R`.
    pub ratio: [f64; 2],
    /// Their time derivatives `G'_L`, `G'_R`, 1/s.
    pub ratio_rate: [f64; 2],
    /// Longitudinal resistance on the hull (rolling, grade, aero, centrifugal), N.
    pub resistance_n: f64,
    /// Yaw moment on the hull from the ground (the Merritt moment, signed), N·m.
    pub yaw_moment_nm: f64,
    /// Service brake torque on each sprocket, N·m, signed to oppose its rotation.
    pub brake_torque_nm: [f64; 2],
}

/// The simultaneous solution.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DrivetrainSolution {
    /// Engine acceleration, rad/s².
    pub engine_accel_radps2: f64,
    /// Sprocket accelerations, rad/s².
    pub sprocket_accel_radps2: [f64; 2],
    /// Hull longitudinal acceleration, m/s².
    pub accel_mps2: f64,
    /// Yaw acceleration, rad/s².
    pub yaw_accel_radps2: f64,
    /// Torque each final drive delivers to its sprocket, N·m.
    pub sprocket_torque_nm: [f64; 2],
    /// Tractive force of each track on the hull, N.
    pub track_force_n: [f64; 2],
}

impl DrivetrainParams {
    /// Solves the nine equations in the module docs. Allocation-free, a few dozen flops.
    #[inline(always)] // compiled into the AVX step (`Simulation::step`)
    pub fn solve(&self, i: &DrivetrainInput) -> DrivetrainSolution {
        let r = self.sprocket_radius_m;
        let b = self.effective_tread_m;
        let half_w = 0.5 * self.tread_m;
        let [gl, gr] = i.ratio;
        let cl = i.ratio_rate[0] * i.engine_speed_radps;
        let cr = i.ratio_rate[1] * i.engine_speed_radps;
        // Each quantity as (coefficient on dw_E, constant).
        let v = (0.5 * r * (gl + gr), 0.5 * r * (cl + cr));
        let om = (r * (gr - gl) / b, r * (cr - cl) / b);
        let m = self.mass_kg;
        let iz = self.yaw_inertia_kgm2;
        // F_L + F_R = m dV + R_x ; F_R - F_L = (I_z dOmega - M_z)/(W/2)
        let sum = (m * v.0, m * v.1 + i.resistance_n);
        let diff = (iz * om.0 / half_w, (iz * om.1 - i.yaw_moment_nm) / half_w);
        let fl = (0.5 * (sum.0 - diff.0), 0.5 * (sum.1 - diff.1));
        let fr = (0.5 * (sum.0 + diff.0), 0.5 * (sum.1 + diff.1));
        let is = self.sprocket_inertia_kgm2;
        let tl = (
            is * gl + r * fl.0,
            is * cl + r * fl.1 + i.brake_torque_nm[0],
        );
        let tr = (
            is * gr + r * fr.0,
            is * cr + r * fr.1 + i.brake_torque_nm[1],
        );
        let lhs = self.engine_inertia_kgm2 + gl * tl.0 + gr * tr.0;
        let rhs = i.engine_torque_nm - i.loss_torque_nm - gl * tl.1 - gr * tr.1;
        let a = rhs / lhs;
        DrivetrainSolution {
            engine_accel_radps2: a,
            sprocket_accel_radps2: [gl * a + cl, gr * a + cr],
            accel_mps2: v.0 * a + v.1,
            yaw_accel_radps2: om.0 * a + om.1,
            sprocket_torque_nm: [tl.0 * a + tl.1, tr.0 * a + tr.1],
            track_force_n: [fl.0 * a + fl.1, fr.0 * a + fr.1],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{SMatrix, SVector};

    fn params() -> DrivetrainParams {
        DrivetrainParams {
            engine_inertia_kgm2: 3.25,
            sprocket_inertia_kgm2: 110.0,
            mass_kg: 30_100.0,
            yaw_inertia_kgm2: 160_000.0,
            sprocket_radius_m: 0.27,
            tread_m: 2.5,
            effective_tread_m: 3.92,
        }
    }

    /// The nine equations of the module docs as a dense system, unknowns
    /// (dw_E, dS_L, dS_R, dV, dOmega, T_L, T_R, F_L, F_R).
    fn dense(p: &DrivetrainParams, i: &DrivetrainInput) -> SVector<f64, 9> {
        let mut a = SMatrix::<f64, 9, 9>::zeros();
        let mut b = SVector::<f64, 9>::zeros();
        let (r, w) = (p.sprocket_radius_m, i.engine_speed_radps);
        a[(0, 0)] = p.engine_inertia_kgm2;
        a[(0, 5)] = i.ratio[0];
        a[(0, 6)] = i.ratio[1];
        b[0] = i.engine_torque_nm - i.loss_torque_nm;
        for s in 0..2 {
            a[(1 + s, 1 + s)] = 1.0;
            a[(1 + s, 0)] = -i.ratio[s];
            b[1 + s] = i.ratio_rate[s] * w;
            a[(3 + s, 1 + s)] = p.sprocket_inertia_kgm2;
            a[(3 + s, 5 + s)] = -1.0;
            a[(3 + s, 7 + s)] = r;
            b[3 + s] = -i.brake_torque_nm[s];
        }
        a[(5, 3)] = p.mass_kg;
        a[(5, 7)] = -1.0;
        a[(5, 8)] = -1.0;
        b[5] = -i.resistance_n;
        a[(6, 4)] = p.yaw_inertia_kgm2;
        a[(6, 7)] = 0.5 * p.tread_m;
        a[(6, 8)] = -0.5 * p.tread_m;
        b[6] = i.yaw_moment_nm;
        a[(7, 3)] = 1.0;
        a[(7, 1)] = -0.5 * r;
        a[(7, 2)] = -0.5 * r;
        a[(8, 4)] = 1.0;
        a[(8, 1)] = r / p.effective_tread_m;
        a[(8, 2)] = -r / p.effective_tread_m;
        a.lu().solve(&b).expect("nonsingular")
    }

    #[test]
    fn elimination_matches_the_dense_nine_by_nine_solve() {
        let p = params();
        let cases = [
            (
                220.0,
                1400.0,
                30.0,
                [0.030, 0.034],
                [0.01, -0.02],
                9e3,
                -40e3,
                [0.0, 0.0],
            ),
            (
                160.0,
                600.0,
                12.0,
                [0.010, 0.004],
                [0.0, 0.05],
                12e3,
                80e3,
                [500.0, 2000.0],
            ),
            (
                90.0,
                -150.0,
                8.0,
                [-0.005, 0.005],
                [0.0, 0.0],
                0.0,
                -150e3,
                [0.0, 0.0],
            ),
        ];
        for (w, te, tl, g, gd, rx, mz, tb) in cases {
            let i = DrivetrainInput {
                engine_speed_radps: w,
                engine_torque_nm: te,
                loss_torque_nm: tl,
                ratio: g,
                ratio_rate: gd,
                resistance_n: rx,
                yaw_moment_nm: mz,
                brake_torque_nm: tb,
            };
            let s = p.solve(&i);
            let x = dense(&p, &i);
            let got = [
                s.engine_accel_radps2,
                s.sprocket_accel_radps2[0],
                s.sprocket_accel_radps2[1],
                s.accel_mps2,
                s.yaw_accel_radps2,
                s.sprocket_torque_nm[0],
                s.sprocket_torque_nm[1],
                s.track_force_n[0],
                s.track_force_n[1],
            ];
            for k in 0..9 {
                assert!(
                    (got[k] - x[k]).abs() <= 1e-9 * (1.0 + x[k].abs()),
                    "unknown {k}: {} vs {}",
                    got[k],
                    x[k]
                );
            }
        }
    }

    #[test]
    fn power_balance_of_the_solution() {
        // Engine power in = d/dt(kinetic energy) + work against resistance, brakes, yaw moment
        // and the track slip of the effective tread: the nine equations conserve energy.
        let p = params();
        let i = DrivetrainInput {
            engine_speed_radps: 200.0,
            engine_torque_nm: 1500.0,
            loss_torque_nm: 40.0,
            ratio: [0.028, 0.036],
            ratio_rate: [0.002, -0.001],
            resistance_n: 10e3,
            yaw_moment_nm: -60e3,
            brake_torque_nm: [100.0, 50.0],
        };
        let s = p.solve(&i);
        let w = i.engine_speed_radps;
        let sl = i.ratio[0] * w;
        let sr = i.ratio[1] * w;
        let r = p.sprocket_radius_m;
        let v = r * (sl + sr) / 2.0;
        let om = r * (sr - sl) / p.effective_tread_m;
        let p_in = (i.engine_torque_nm - i.loss_torque_nm) * w;
        let dke = p.engine_inertia_kgm2 * w * s.engine_accel_radps2
            + p.sprocket_inertia_kgm2
                * (sl * s.sprocket_accel_radps2[0] + sr * s.sprocket_accel_radps2[1])
            + p.mass_kg * v * s.accel_mps2
            + p.yaw_inertia_kgm2 * om * s.yaw_accel_radps2;
        let [fl, fr] = s.track_force_n;
        let slip = fl * r * sl + fr * r * sr - (fl + fr) * v - (fr - fl) * 0.5 * p.tread_m * om;
        let sinks = i.resistance_n * v - i.yaw_moment_nm * om
            + i.brake_torque_nm[0] * sl
            + i.brake_torque_nm[1] * sr
            + slip;
        assert!(
            (p_in - dke - sinks).abs() < 1e-6 * p_in.abs(),
            "{p_in} vs {}",
            dke + sinks
        );
        assert!(slip > 0.0, "the outer track's slip dissipates");
    }
}
