//! The explicit three-step Adams-Bashforth method [@adams-bashforth-3] (source paper [@paper-ab3], "The integrated ... equations
//! are solved simultaneously ... An explicit three step Adams-Bashforth integrator").
//!
//! `y_{n+1} = y_n + dt (23 f_n - 16 f_{n-1} + 5 f_{n-2}) / 12`, third order. It needs two past
//! derivatives, so the first step is forward Euler and the second the two-step method
//! `y_{n+1} = y_n + dt (3 f_n - f_{n-1}) / 2`. The AB2 step's local error is O(dt^3) like AB3's,
//! but the Euler step's is O(dt^2) and stays in the solution: the start-up makes the global error
//! O(dt^2) unless the run starts where the derivatives are steady (a vehicle at rest with the
//! engine idling has zero derivatives, which makes the Euler step exact). The tests show both.
//! The controller is sample-and-hold, so what sets the accuracy of a run is the step size, chosen
//! by the convergence test of the maneuver runner.

/// Adams-Bashforth history for a state of `N` values.
///
/// The two past derivatives sit in a ring of two slots: a step overwrites the older one with the
/// current derivative, so the history is never shifted (a copy of `2 N` values per step saved).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdamsBashforth3<const N: usize> {
    /// `hist[newest]` is `f_{n-1}`, the other slot `f_{n-2}`.
    hist: [[f64; N]; 2],
    newest: usize,
    steps: usize,
}

impl<const N: usize> Default for AdamsBashforth3<N> {
    fn default() -> Self {
        Self {
            hist: [[0.0; N]; 2],
            newest: 0,
            steps: 0,
        }
    }
}

impl<const N: usize> AdamsBashforth3<N> {
    /// A fresh history (the next step starts with Euler).
    pub fn new() -> Self {
        Self::default()
    }

    /// A history seeded with the two previous derivatives `f_{n-1}`, `f_{n-2}` (the next step is
    /// full AB3).
    pub fn with_history(f1: [f64; N], f2: [f64; N]) -> Self {
        Self {
            hist: [f1, f2],
            newest: 0,
            steps: 2,
        }
    }

    /// Advances `y` by `dt` with the current derivative `f`.
    #[inline(always)] // so the AVX step (`Simulation::step`) compiles it for AVX
    pub fn step(&mut self, y: &mut [f64; N], f: &[f64; N], dt: f64) {
        let older = 1 - self.newest;
        let [a, b] = &mut self.hist;
        let (f1, f2) = if self.newest == 0 { (a, b) } else { (b, a) };
        match self.steps {
            0 => {
                for i in 0..N {
                    y[i] += dt * f[i];
                }
            }
            1 => {
                for i in 0..N {
                    y[i] += dt * (1.5 * f[i] - 0.5 * f1[i]);
                }
            }
            _ => {
                for i in 0..N {
                    y[i] += dt * (23.0 * f[i] - 16.0 * f1[i] + 5.0 * f2[i]) / 12.0;
                }
            }
        }
        // f_{n-2} is no longer needed: its slot takes f_n, which becomes the newest.
        *f2 = *f;
        self.newest = older;
        self.steps += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(dt: f64, seeded: bool) -> f64 {
        // y' = -y, y(0) = 1, to t = 1
        let mut ab = if seeded {
            AdamsBashforth3::<1>::with_history([-(dt).exp()], [-(2.0 * dt).exp()])
        } else {
            AdamsBashforth3::<1>::new()
        };
        let mut y = [1.0];
        let n = (1.0 / dt).round() as usize;
        for _ in 0..n {
            let f = [-y[0]];
            ab.step(&mut y, &f, dt);
        }
        (y[0] - (-1.0f64).exp()).abs()
    }

    #[test]
    fn third_order_with_exact_history_second_order_with_the_euler_start() {
        let order = |seeded| (run(0.01, seeded) / run(0.005, seeded)).log2();
        let o3 = order(true);
        assert!(o3 > 2.8 && o3 < 3.2, "seeded order {o3}");
        let o2 = order(false);
        assert!(o2 > 1.8 && o2 < 2.2, "Euler-started order {o2}");
    }

    #[test]
    fn the_euler_start_is_exact_from_a_steady_state() {
        // y' = t (zero derivative at the start, like a vehicle at rest): third order again.
        let run = |dt: f64| {
            let mut ab = AdamsBashforth3::<1>::new();
            let mut y = [0.0];
            let n = (1.0 / dt).round() as usize;
            for k in 0..n {
                let t = k as f64 * dt;
                ab.step(&mut y, &[t * t], dt);
            }
            (y[0] - 1.0 / 3.0).abs()
        };
        let o = (run(0.01) / run(0.005)).log2();
        assert!(o > 2.8, "order {o}");
    }

    #[test]
    fn polynomials_of_degree_two_are_integrated_exactly_after_start_up() {
        // y' = t^2 from the third step on: AB3 is exact for quadratic f.
        let dt = 0.1;
        let mut ab = AdamsBashforth3::<1>::new();
        let mut y = [0.0];
        let mut t: f64 = 0.0;
        let mut exact_from = None;
        for k in 0..20 {
            let f = [t * t];
            let y0 = y[0];
            ab.step(&mut y, &f, dt);
            if k >= 2 {
                // increment equals the AB3 quadrature of t^2 over [t, t+dt] with exact data,
                // which for a quadratic is the exact integral
                let inc = ((t + dt).powi(3) - t.powi(3)) / 3.0;
                assert!((y[0] - y0 - inc).abs() < 1e-12, "step {k}");
                exact_from.get_or_insert(k);
            }
            t += dt;
        }
        assert_eq!(exact_from, Some(2));
    }
}
