//! A piece of centreline with linearly varying curvature, its integration, and the lane-change
//! solve built on it.
//!
//! The heading on a piece is quadratic in the local station sigma,
//! `theta(sigma) = theta0 + k0 sigma + (k1 - k0) sigma^2 / (2 l)`, and its displacement is
//! `integral cos(theta)`, `integral sin(theta)` (the Fresnel integrals for a clothoid), taken by
//! 5-point Gauss-Legendre quadrature on sub-intervals of at most 1 m (`QUAD_STEP_M`): exact for
//! polynomials of degree 9, and the heading changes by at most 1/R rad per metre, so the error per
//! metre is of order (1/R)^10 / 10!, far below a micrometre.
//!
//! The segment spec ([`super::segments`]) expands into pieces; the course builder
//! ([`super::design`]) integrates them.

/// A piece of centreline whose curvature varies linearly from `k0` to `k1` over `length_m`:
/// heading `theta(sigma) = theta0 + k0 sigma + (k1 - k0) sigma^2 / (2 length)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Piece {
    /// Index of the `[[segment]]` it came from.
    pub seg: usize,
    /// Length, m.
    pub length_m: f64,
    /// Curvature at the start, 1/m.
    pub k0: f64,
    /// Curvature at the end, 1/m.
    pub k1: f64,
    /// Per-segment grade, rise over run, if given.
    pub grade: Option<f64>,
    /// True for a straight (the closure solve may change its length).
    pub straight: bool,
}

impl Piece {
    /// Heading change over the piece, rad.
    pub fn turn_rad(&self) -> f64 {
        0.5 * (self.k0 + self.k1) * self.length_m
    }
}

/// Longest sub-interval of one Gauss-Legendre quadrature, m.
const QUAD_STEP_M: f64 = 1.0;

/// Gauss-Legendre 5-point nodes and weights on [-1, 1].
const GL5: [(f64, f64); 5] = [
    (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
    (-0.538_469_310_105_683, 0.478_628_670_499_366_5),
    (0.0, 0.568_888_888_888_888_9),
    (0.538_469_310_105_683, 0.478_628_670_499_366_5),
    (0.906_179_845_938_664, 0.236_926_885_056_189_1),
];

/// Convergence tolerance of the lane-change solve, m.
const LANE_CHANGE_TOL_M: f64 = 1e-9;

/// Iteration cap of the lane-change Newton solve (it converges in a handful).
const LANE_CHANGE_MAX_ITER: usize = 60;

/// Heading on `p` at local station `sigma` from start heading `th0`.
pub(crate) fn heading(p: &Piece, th0: f64, sigma: f64) -> f64 {
    if p.length_m > 0.0 {
        th0 + p.k0 * sigma + (p.k1 - p.k0) * sigma * sigma / (2.0 * p.length_m)
    } else {
        th0
    }
}

/// Displacement along `p` from local station `a` to `b` (start heading `th0`).
pub(crate) fn advance(p: &Piece, th0: f64, a: f64, b: f64) -> (f64, f64) {
    if b <= a {
        return (0.0, 0.0);
    }
    let parts = ((b - a) / QUAD_STEP_M).ceil().max(1.0) as usize;
    let h = (b - a) / parts as f64;
    // On a straight `heading` adds zeros to `th0`, the same at every node: its cosine and sine
    // are taken once, and the sums are the same bit for bit.
    let straight = (p.k0 == 0.0 && p.k1 == 0.0).then(|| {
        let th = heading(p, th0, a + 0.5 * h);
        (th.cos(), th.sin())
    });
    let (mut dx, mut dy) = (0.0, 0.0);
    for q in 0..parts {
        let mid = a + (q as f64 + 0.5) * h;
        for (xi, wi) in GL5 {
            let (c, s) = straight.unwrap_or_else(|| {
                let th = heading(p, th0, mid + 0.5 * h * xi);
                (th.cos(), th.sin())
            });
            dx += 0.5 * h * wi * c;
            dy += 0.5 * h * wi * s;
        }
    }
    (dx, dy)
}

/// End point of a chain of pieces from the origin, heading 0.
fn chain_end(pieces: &[Piece]) -> (f64, f64) {
    let (mut x, mut y, mut th) = (0.0, 0.0, 0.0);
    for p in pieces {
        let (dx, dy) = advance(p, th, 0.0, p.length_m);
        x += dx;
        y += dy;
        th = heading(p, th, p.length_m);
    }
    (x, y)
}

/// Ramp length `a` and peak curvature `k` of a lane change made of four equal clothoids
/// (curvature 0 -> k -> 0 -> -k -> 0, each over `a`) that advances `advance_m` and moves
/// `offset_m` across (+ left). Newton's method on the two end-point equations, started from the
/// small-angle solution `a = advance / 4`, `k = offset / (2 a^2)` (the heading rises to `k a` and
/// the offset is the integral of the heading, `2 k a^2`). `None` if it does not converge or the
/// heading would pass 90 degrees.
pub(crate) fn solve_lane_change(advance_m: f64, offset_m: f64) -> Option<(f64, f64)> {
    let end = |a: f64, k: f64| {
        let mk = |k0, k1| Piece {
            seg: 0,
            length_m: a,
            k0,
            k1,
            grade: None,
            straight: false,
        };
        chain_end(&[mk(0.0, k), mk(k, 0.0), mk(0.0, -k), mk(-k, 0.0)])
    };
    let mut a = advance_m / 4.0;
    let mut k = offset_m / (2.0 * a * a);
    for _ in 0..LANE_CHANGE_MAX_ITER {
        let (x, y) = end(a, k);
        let (fx, fy) = (x - advance_m, y - offset_m);
        if fx.abs() < LANE_CHANGE_TOL_M && fy.abs() < LANE_CHANGE_TOL_M {
            return (a > 0.0 && (k * a).abs() < std::f64::consts::FRAC_PI_2).then_some((a, k));
        }
        let (ha, hk) = (1e-7 * a, 1e-7 * k.abs().max(1e-9));
        let (xa, ya) = end(a + ha, k);
        let (xk, yk) = end(a, k + hk);
        let (j11, j21) = ((xa - x) / ha, (ya - y) / ha);
        let (j12, j22) = ((xk - x) / hk, (yk - y) / hk);
        let det = j11 * j22 - j12 * j21;
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        a -= (j22 * fx - j12 * fy) / det;
        k -= (-j21 * fx + j11 * fy) / det;
        if a.is_nan() || a <= 0.0 {
            return None;
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clothoid_quadrature_matches_the_fresnel_series() {
        // Clothoid from curvature 0 with k = sigma / A^2: x = integral cos(s^2 / (2 A^2)).
        // Fresnel series: x(L) = L (1 - t^2/10 + t^4/216 - ...), t = L^2 / (2 A^2).
        let (l, k1) = (30.0, 1.0 / 40.0);
        let p = Piece {
            seg: 0,
            length_m: l,
            k0: 0.0,
            k1,
            grade: None,
            straight: false,
        };
        let (x, y) = advance(&p, 0.0, 0.0, l);
        let t: f64 = k1 * l / 2.0; // end heading
        let xs = l
            * (1.0 - t.powi(2) / 10.0 + t.powi(4) / 216.0 - t.powi(6) / 9360.0
                + t.powi(8) / 685_440.0);
        let ys = l
            * (t / 3.0 - t.powi(3) / 42.0 + t.powi(5) / 1320.0 - t.powi(7) / 75600.0
                + t.powi(9) / 6_894_720.0);
        assert!(
            (x - xs).abs() < 1e-9 && (y - ys).abs() < 1e-9,
            "{x} {xs} {y} {ys}"
        );
    }

    #[test]
    fn arc_quadrature_is_exact() {
        let r = 12.0;
        let p = Piece {
            seg: 0,
            length_m: r * 2.8,
            k0: 1.0 / r,
            k1: 1.0 / r,
            grade: None,
            straight: false,
        };
        let (x, y) = advance(&p, 0.3, 0.0, p.length_m);
        let (xe, ye) = (
            r * ((0.3f64 + 2.8).sin() - 0.3f64.sin()),
            r * (0.3f64.cos() - (0.3f64 + 2.8).cos()),
        );
        assert!((x - xe).abs() < 1e-10 && (y - ye).abs() < 1e-10);
    }

    #[test]
    fn lane_change_lands_on_its_offset_with_zero_heading() {
        let (a, k) = solve_lane_change(30.0, 5.6).expect("solves");
        let mk = |k0, k1| Piece {
            seg: 0,
            length_m: a,
            k0,
            k1,
            grade: None,
            straight: false,
        };
        let (x, y) = chain_end(&[mk(0.0, k), mk(k, 0.0), mk(0.0, -k), mk(-k, 0.0)]);
        assert!((x - 30.0).abs() < 1e-8 && (y - 5.6).abs() < 1e-8);
        // Small-angle estimate k = d / (2 a^2) with a = L / 4 is close.
        assert!((k / (5.6 / (2.0 * 7.5 * 7.5)) - 1.0).abs() < 0.1, "{k}");
        assert!(solve_lane_change(10.0, 40.0).is_none());
    }
}
