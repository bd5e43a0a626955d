//! Smoothing of measured centreline points: a penalised least-squares (Whittaker-Henderson)
//! smoother on a fine grid, the discrete form of the cubic smoothing spline, with its smoothing
//! parameter chosen from the noise estimated in the points.
//!
//! # The smoother
//!
//! For one coordinate `v` observed at parameters `u_i` (chord length along the raw track) with
//! weights `w_i`, find grid values `f_j` (spacing `du`) minimising
//!
//! ```text
//!   sum_i w_i (v_i - f(u_i))^2  +  lambda * sum_j (f_{j-1} - 2 f_j + f_{j+1})^2 / du^3
//! ```
//!
//! where `f(u_i)` interpolates the grid linearly. The second term is `lambda * integral(f''^2)`,
//! so this is the cubic smoothing spline (Reinsch 1967 [@reinsch-1967]; Whittaker 1923; Eilers,
//! "A perfect smoother", Anal. Chem. 75, 2003 [@eilers-2003]) on a grid: between sparse points it interpolates with cubics,
//! and on dense noisy points it low-passes. The normal equations are pentadiagonal, symmetric and
//! positive definite, solved by a banded LDL^T in O(n). Weights are each point's share of chord
//! length, `w_i = (u_{i+1} - u_{i-1}) / 2`, so the data term approximates `integral((v-f)^2 du)`
//! and `lambda` means the same whatever the point density.
//!
//! # Why this method, and how lambda is chosen
//!
//! Curvature is a second derivative: differencing raw GPS (sigma = 1.5 m) at 1 m multiplies the
//! noise by ~`sqrt(6) * sigma / ds^2`, about 4/m, two hundred times the curvature of a 40 m bend
//! (the `course_gps` tests show it). A smoothing spline gives curvature from an analytic-like
//! fit instead, handles sparse and dense tracks with one rule, and its frequency response is
//! known in closed form: on dense data it is `H(omega) = 1 / (1 + lambda omega^4)`, a low-pass with
//! cut-off `omega_c = lambda^(-1/4)` (wavelength `2 pi lambda^(1/4)`). For white position noise of
//! standard deviation `sigma` at point spacing `h` (spectral density `sigma^2 h`), the smoothed
//! second and first derivatives then have variances
//!
//! ```text
//!   var(kappa) = (1/2pi) integral(sigma^2 h omega^4 H^2 domega) = (sqrt(2)/16) sigma^2 h omega_c^5
//!   var(grade) = (1/2pi) integral(sigma^2 h omega^2 H^2 domega) = (sqrt(2)/16) sigma^2 h omega_c^3
//! ```
//!
//! (both integrals are `pi sqrt(2) / 8 * omega_c^k`, by the Beta function), so `omega_c` is
//! chosen as the largest cut-off whose noise stays below [`CURVATURE_NOISE_TARGET_PER_M`]
//! (horizontal) and [`GRADE_NOISE_TARGET`] (elevation), but no shorter than
//! [`MIN_CUTOFF_SPACINGS`] point spacings (the sampling's Nyquist limit), limited to
//! [`MIN_CUTOFF_WAVELENGTH_M`]..[`MAX_CUTOFF_WAVELENGTH_M`]. Sigma is estimated from the points
//! by the scaled median of their fourth differences (see [`noise_sigma`]).

/// Grid spacing of the smoother, m of chord length. Half the 1 m output spacing, so the final
/// resampling interpolates a fit that is smooth at the output scale.
pub const GRID_STEP_M: f64 = 0.5;

/// Target standard deviation of the curvature noise left after smoothing, 1/m (a 500 m radius):
/// 8 % of the curvature of the tightest Munson stand-in bend (1/40 m), and below the
/// 1/250 m at which [`super::geometry::TURN_RADIUS_MAX_M`] starts counting a bend.
pub const CURVATURE_NOISE_TARGET_PER_M: f64 = 0.002;

/// Target standard deviation of the grade noise left after smoothing (0.3 %): a tenth of the
/// 3 % slopes of the APG Perryman courses [@apg-course-slopes], small against the
/// grade steps that change a tracked vehicle's speed.
pub const GRADE_NOISE_TARGET: f64 = 0.003;

/// Shortest cut-off wavelength, m: with clean data the smoother is nearly an interpolating spline
/// (a 60 m long bend loses less than 0.01 % of its curvature) but stays well conditioned.
pub const MIN_CUTOFF_WAVELENGTH_M: f64 = 6.0;

/// The cut-off wavelength is at least this many point spacings: points `h` apart carry no
/// information about wavelengths shorter than `2 h` (the Nyquist limit of the sampling), and a
/// nearly interpolating spline rings there: on 11 m points of clothoid-and-arc turns it
/// overshoots the curvature by 10 % at every change of curvature rate.
pub const MIN_CUTOFF_SPACINGS: f64 = 2.0;

/// Longest cut-off wavelength, m: very noisy data is not smoothed past this, so a bend of a
/// couple of hundred metres survives (its curvature then shows the noise, not a flat line).
pub const MAX_CUTOFF_WAVELENGTH_M: f64 = 400.0;

/// A closed loop is smoothed on the periodic extension of its points, padded on both sides by
/// this many cut-off wavelengths. The smoother's impulse response decays as
/// `exp(-omega_c |u| / sqrt(2))`, so 4 wavelengths leave `exp(-4 * 2 pi / sqrt(2)) = 2e-8` of the
/// pad's edge effect at the seam: the loop is smoothed as if periodic.
pub const PAD_CUTOFF_WAVELENGTHS: f64 = 4.0;

/// Median of |N(0,1)|: scales a median absolute value to a standard deviation.
const MAD_TO_SIGMA: f64 = 0.674_489_750_196_081_7;

/// Sum of squared coefficients of the fourth difference (1, -4, 6, -4, 1).
const FOURTH_DIFF_GAIN: f64 = 70.0;

/// `sqrt(2) / 16`: the noise-gain constant of the derivative variances above.
const NOISE_GAIN: f64 = std::f64::consts::SQRT_2 / 16.0;

/// Noise standard deviation of a coordinate sequence, estimated robustly by
/// `median(|Delta^4 v|) / 0.6745 / sqrt(70)`: the fourth difference cancels any cubic trend
/// (a smooth path contributes `h^4 / R^3`, 1 cm for 5 m points on a 40 m bend) and leaves white
/// noise with variance `70 sigma^2`; the median ignores the few differences taken across a
/// genuine change of curvature. Several sequences (east and north) are pooled. `closed` wraps.
/// Returns 0 for fewer than 5 values.
pub fn noise_sigma(seqs: &[&[f64]], closed: bool) -> f64 {
    let mut d: Vec<f64> = Vec::new();
    for v in seqs {
        let m = v.len();
        if m < 5 {
            continue;
        }
        let at = |i: isize| v[i.rem_euclid(m as isize) as usize];
        let range: Box<dyn Iterator<Item = isize>> = if closed {
            Box::new(0..m as isize)
        } else {
            Box::new(2..m as isize - 2)
        };
        for i in range {
            let e = at(i - 2) - 4.0 * at(i - 1) + 6.0 * at(i) - 4.0 * at(i + 1) + at(i + 2);
            d.push(e.abs());
        }
    }
    if d.is_empty() {
        return 0.0;
    }
    d.sort_by(f64::total_cmp);
    let mid = d.len() / 2;
    let med = if d.len() % 2 == 1 {
        d[mid]
    } else {
        0.5 * (d[mid - 1] + d[mid])
    };
    med / MAD_TO_SIGMA / FOURTH_DIFF_GAIN.sqrt()
}

/// Cut-off wavelength, m, that keeps the noise of the `order`-th derivative (2: curvature, 1:
/// grade) of data with noise `sigma_m` at spacing `spacing_m` at `target` (see the module doc),
/// at least [`MIN_CUTOFF_SPACINGS`] spacings and limited to
/// [`MIN_CUTOFF_WAVELENGTH_M`]..[`MAX_CUTOFF_WAVELENGTH_M`].
pub fn cutoff_for_noise(sigma_m: f64, spacing_m: f64, order: u32, target: f64) -> f64 {
    let exponent = (2 * order + 1) as f64;
    let denom = NOISE_GAIN * sigma_m * sigma_m * spacing_m;
    let omega_c = if denom > 0.0 {
        (target * target / denom).powf(1.0 / exponent)
    } else {
        f64::INFINITY
    };
    (std::f64::consts::TAU / omega_c)
        .max(MIN_CUTOFF_SPACINGS * spacing_m)
        .clamp(MIN_CUTOFF_WAVELENGTH_M, MAX_CUTOFF_WAVELENGTH_M)
}

/// `lambda` of the smoother for a cut-off wavelength, m^3 (`(L_c / 2 pi)^4` per m of grid).
pub fn lambda_for_cutoff(cutoff_m: f64) -> f64 {
    (cutoff_m / std::f64::consts::TAU).powi(4)
}

/// A symmetric positive-definite band matrix with `P` sub-diagonals, factored as `L D L^T`.
struct Band<const P: usize> {
    /// `a[i][k]` is `A[i][i - k]` (k = 0 the diagonal).
    a: Vec<[f64; 3]>,
}

impl<const P: usize> Band<P> {
    fn zeros(n: usize) -> Self {
        debug_assert!(P <= 2);
        Self {
            a: vec![[0.0; 3]; n],
        }
    }

    fn add(&mut self, i: usize, j: usize, v: f64) {
        let (hi, lo) = if i >= j { (i, j) } else { (j, i) };
        self.a[hi][hi - lo] += v;
    }

    /// In-place LDL^T: afterwards `a[i][0]` is `D_i` and `a[i][k]` is `L[i][i-k]`.
    /// Returns false if a pivot is not positive (matrix not positive definite).
    fn factor(&mut self) -> bool {
        let n = self.a.len();
        for i in 0..n {
            for k in (1..=P.min(i)).rev() {
                let j = i - k;
                // L[i][j] = (A[i][j] - sum_{m<j} L[i][m] D[m] L[j][m]) / D[j]
                let mut v = self.a[i][k];
                for m in (i.saturating_sub(P))..j {
                    v -= self.a[i][i - m] * self.a[m][0] * self.a[j][j - m];
                }
                self.a[i][k] = v / self.a[j][0];
            }
            let mut d = self.a[i][0];
            for k in 1..=P.min(i) {
                let l = self.a[i][k];
                d -= l * l * self.a[i - k][0];
            }
            if !(d > 0.0 && d.is_finite()) {
                return false;
            }
            self.a[i][0] = d;
        }
        true
    }

    /// Solves `A x = b` in place after [`Self::factor`].
    fn solve(&self, b: &mut [f64]) {
        let n = self.a.len();
        for i in 0..n {
            for k in 1..=P.min(i) {
                b[i] -= self.a[i][k] * b[i - k];
            }
        }
        for (bi, row) in b.iter_mut().zip(&self.a) {
            *bi /= row[0];
        }
        for i in (0..n).rev() {
            for k in 1..=P.min(n - 1 - i) {
                b[i] -= self.a[i + k][k] * b[i + k];
            }
        }
    }
}

/// The smoother's problem: observations on a grid.
pub struct Grid {
    /// Parameter of grid node 0, m.
    pub u0: f64,
    /// Grid spacing, m.
    pub du: f64,
    /// Number of nodes.
    pub nodes: usize,
}

/// Error of [`smooth`]: the normal matrix was not positive definite (fewer than two distinct
/// observation positions on the grid).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IllPosed;

/// Smooths each of `values` (one slice per coordinate, all observed at `u` with weights `w`) on
/// `grid` with smoothing parameter `lambda`, returning the grid values per coordinate.
pub fn smooth(
    grid: &Grid,
    u: &[f64],
    w: &[f64],
    values: &[&[f64]],
    lambda: f64,
) -> Result<Vec<Vec<f64>>, IllPosed> {
    let n = grid.nodes;
    let mut a = Band::<2>::zeros(n);
    let mut rhs = vec![vec![0.0; n]; values.len()];
    for (i, (&ui, &wi)) in u.iter().zip(w).enumerate() {
        let f = (ui - grid.u0) / grid.du;
        let j = (f.floor().max(0.0) as usize).min(n - 2);
        let t = (f - j as f64).clamp(0.0, 1.0);
        let (b0, b1) = (1.0 - t, t);
        a.add(j, j, wi * b0 * b0);
        a.add(j + 1, j + 1, wi * b1 * b1);
        a.add(j + 1, j, wi * b0 * b1);
        for (r, v) in rhs.iter_mut().zip(values) {
            r[j] += wi * b0 * v[i];
            r[j + 1] += wi * b1 * v[i];
        }
    }
    let pen = lambda / grid.du.powi(3);
    let d = [1.0, -2.0, 1.0];
    for r in 0..n.saturating_sub(2) {
        for p in 0..3 {
            for q in 0..=p {
                a.add(r + p, r + q, pen * d[p] * d[q]);
            }
        }
    }
    if !a.factor() {
        return Err(IllPosed);
    }
    for r in rhs.iter_mut() {
        a.solve(r);
    }
    Ok(rhs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn band_solver_matches_a_dense_solve() {
        // A = tridiagonal-plus pentadiagonal SPD matrix; compare with nalgebra.
        let n = 9;
        let mut b = Band::<2>::zeros(n);
        let mut dense = nalgebra::DMatrix::<f64>::zeros(n, n);
        for i in 0..n {
            let vals = [(i, 6.0 + i as f64), (i + 1, -2.0), (i + 2, 0.5)];
            for (j, v) in vals {
                if j < n {
                    b.add(j, i, v);
                    dense[(i, j)] += v;
                    if j != i {
                        dense[(j, i)] += v;
                    }
                }
            }
        }
        let rhs: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
        let mut x = rhs.clone();
        assert!(b.factor());
        b.solve(&mut x);
        let xd = dense
            .lu()
            .solve(&nalgebra::DVector::from_vec(rhs))
            .expect("regular");
        for i in 0..n {
            assert!((x[i] - xd[i]).abs() < 1e-12, "{i}: {} vs {}", x[i], xd[i]);
        }
    }

    #[test]
    fn smoother_keeps_lines_and_damps_fast_wiggles_as_its_transfer_function_says() {
        // Dense data: a line plus a sine of wavelength L; H = 1 / (1 + lambda w^4).
        let n_obs = 2001;
        let u: Vec<f64> = (0..n_obs).map(|i| i as f64 * 0.5).collect();
        let w = vec![0.5; n_obs];
        let wl = 40.0;
        let om = std::f64::consts::TAU / wl;
        let v: Vec<f64> = u.iter().map(|&x| 2.0 + 0.3 * x + (om * x).sin()).collect();
        let grid = Grid {
            u0: 0.0,
            du: 0.5,
            nodes: n_obs,
        };
        let cutoff = 40.0;
        let lam = lambda_for_cutoff(cutoff);
        let f = smooth(&grid, &u, &w, &[&v], lam).expect("posed");
        let h = 1.0 / (1.0 + lam * om.powi(4));
        assert!((h - 0.5).abs() < 1e-12, "at the cut-off H = 1/2");
        // Amplitude in the middle (away from the free ends).
        let mid = 1000;
        let mut amp: f64 = 0.0;
        for j in mid - 80..mid + 80 {
            amp = amp.max((f[0][j] - (2.0 + 0.3 * u[j])).abs());
        }
        assert!((amp - h).abs() < 0.01, "amplitude {amp} vs H {h}");
    }

    #[test]
    fn noise_estimate_recovers_sigma_and_ignores_smooth_bends() {
        // Deterministic pseudo-normal noise (sum of 12 uniforms from an LCG minus 6).
        let mut state: u64 = 12345;
        let mut next = || {
            let mut acc = 0.0;
            for _ in 0..12 {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                acc += (state >> 11) as f64 / (1u64 << 53) as f64;
            }
            acc - 6.0
        };
        let r = 40.0;
        let xs: Vec<f64> = (0..4000)
            .map(|i| r * (i as f64 * 5.0 / r).cos() + 1.5 * next())
            .collect();
        let s = noise_sigma(&[&xs], false);
        assert!((s - 1.5).abs() < 0.1, "{s}");
        let clean: Vec<f64> = (0..400).map(|i| r * (i as f64 * 5.0 / r).cos()).collect();
        assert!(noise_sigma(&[&clean], false) < 0.02);
    }

    #[test]
    fn cutoff_meets_the_curvature_noise_target() {
        let l = cutoff_for_noise(1.5, 5.0, 2, CURVATURE_NOISE_TARGET_PER_M);
        let om = std::f64::consts::TAU / l;
        let var = NOISE_GAIN * 1.5 * 1.5 * 5.0 * om.powi(5);
        assert!((var.sqrt() - CURVATURE_NOISE_TARGET_PER_M).abs() < 1e-12);
        assert_eq!(
            cutoff_for_noise(0.0, 1.0, 2, 0.002),
            MIN_CUTOFF_WAVELENGTH_M
        );
        assert_eq!(cutoff_for_noise(0.0, 11.0, 2, 0.002), 22.0);
    }
}
