//! Real roots of low-degree polynomials inside an interval, without allocation.
//!
//! Method: derivative isolation. The roots of `p'` (found recursively, the quadratic in closed
//! form) split the interval into pieces on which `p` is monotone; each piece whose end values
//! differ in sign holds exactly one root, found by a safeguarded Newton iteration that keeps a
//! bracket and falls back to bisection (so it always converges). A critical point where `|p|`
//! is within rounding of zero is returned as well (a double root, or a pair of roots that
//! rounding pushed into the complex plane); the caller validates every candidate physically.

/// Capacity of [`Roots`]: a quartic has at most 4 roots plus 3 near-double critical points.
pub(crate) const MAX_ROOTS: usize = 8;

/// Largest supported degree (the position cases are quartics).
const MAX_DEGREE: usize = 4;

/// Safeguarded Newton iterations per bracket. Bisection alone halves the bracket each step, so
/// 200 steps shrink any finite f64 interval below one ulp; Newton normally needs under 10.
const MAX_ITERATIONS: usize = 200;

/// Relative size of `|p(x)|` (against the sum of the absolute terms at `x`, the scale of its
/// rounding error) below which a critical point counts as a root. Generous on purpose: spurious
/// candidates are rejected by the physical end-state check.
const NEAR_ZERO: f64 = 1e-10;

/// A short list of roots in increasing order.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Roots {
    len: usize,
    values: [f64; MAX_ROOTS],
}

impl Roots {
    const fn new() -> Self {
        Self {
            len: 0,
            values: [0.0; MAX_ROOTS],
        }
    }

    fn push(&mut self, x: f64) {
        if self.len < MAX_ROOTS {
            self.values[self.len] = x;
            self.len += 1;
        }
    }

    /// The roots found.
    pub(crate) fn as_slice(&self) -> &[f64] {
        &self.values[..self.len]
    }
}

/// `p(x)` for ascending coefficients `c[0] + c[1] x + ...`.
fn eval(c: &[f64], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &ci| acc * x + ci)
}

/// `(p(x), p'(x))` by Horner's scheme.
fn eval_with_derivative(c: &[f64], x: f64) -> (f64, f64) {
    let mut p = 0.0;
    let mut d = 0.0;
    for &ci in c.iter().rev() {
        d = d * x + p;
        p = p * x + ci;
    }
    (p, d)
}

/// Sum of the absolute terms of `p(x)`: the scale of its rounding error.
fn magnitude(c: &[f64], x: f64) -> f64 {
    let ax = x.abs();
    c.iter().rev().fold(0.0, |acc, &ci| acc * ax + ci.abs())
}

/// Real roots of `c0 + c1 x + c2 x²` (any of the coefficients may be zero), by the
/// cancellation-free form `q = -(c1 + sign(c1) sqrt(disc))/2`, roots `q/c2` and `c0/q`.
pub(crate) fn quadratic(c0: f64, c1: f64, c2: f64) -> Roots {
    let mut out = Roots::new();
    if c2 == 0.0 {
        if c1 != 0.0 {
            out.push(-c0 / c1);
        }
        return out;
    }
    let disc = c1 * c1 - 4.0 * c0 * c2;
    let scale = c1 * c1 + (4.0 * c0 * c2).abs();
    if disc < 0.0 {
        if disc >= -NEAR_ZERO * scale {
            out.push(-c1 / (2.0 * c2));
        }
        return out;
    }
    let q = -0.5 * (c1 + c1.signum() * disc.sqrt());
    if q == 0.0 {
        // c1 = 0 and disc = 0, hence c0 = 0: double root at zero.
        out.push(0.0);
        return out;
    }
    let (r1, r2) = (q / c2, c0 / q);
    if r1 <= r2 {
        out.push(r1);
        out.push(r2);
    } else {
        out.push(r2);
        out.push(r1);
    }
    out
}

/// The root of `p` in `[a, b]`, where `p` is monotone and `p(a)`, `p(b)` differ in sign.
fn solve_monotone(c: &[f64], mut a: f64, mut b: f64, fa: f64, fb: f64) -> f64 {
    if fa == 0.0 {
        return a;
    }
    if fb == 0.0 {
        return b;
    }
    let rising = fa < 0.0;
    // Regula falsi start: exact for a linear piece, a good guess otherwise.
    let mut x = a - fa * (b - a) / (fb - fa);
    if !(x > a && x < b) {
        x = 0.5 * (a + b);
    }
    let mut last_step = b - a;
    for _ in 0..MAX_ITERATIONS {
        let (f, df) = eval_with_derivative(c, x);
        if f == 0.0 {
            return x;
        }
        if (f < 0.0) == rising {
            a = x;
        } else {
            b = x;
        }
        let newton = x - f / df;
        // Converged: the Newton step is down to the rounding of x (it may land exactly on the
        // bracket end just moved to x, which must not trigger a bisection step).
        if (newton - x).abs() <= 2.0 * f64::EPSILON * x.abs() {
            return x;
        }
        let slow = (2.0 * f).abs() > (last_step * df).abs();
        let next = if newton > a && newton < b && !slow {
            newton
        } else {
            0.5 * (a + b)
        };
        last_step = next - x;
        // Converged when the step is down to rounding of x (Newton then dithers by an ulp
        // instead of reaching a fixed point), or when the bracket is.
        if last_step.abs() <= 2.0 * f64::EPSILON * next.abs()
            || b - a <= 2.0 * f64::EPSILON * a.abs().max(b.abs())
        {
            return next;
        }
        x = next;
    }
    x
}

/// All real roots of the polynomial with ascending coefficients `c` (degree `c.len() - 1`, at
/// most 4, leading coefficient non-zero) inside `[lo, hi]`, in increasing order.
pub(crate) fn in_interval(c: &[f64], lo: f64, hi: f64) -> Roots {
    let mut out = Roots::new();
    if c.is_empty() || lo.is_nan() || hi.is_nan() || lo > hi {
        return out;
    }
    let degree = c.len() - 1;
    debug_assert!(degree <= MAX_DEGREE);
    if degree <= 2 {
        let (c1, c2) = (
            c.get(1).copied().unwrap_or(0.0),
            c.get(2).copied().unwrap_or(0.0),
        );
        for &r in quadratic(c[0], c1, c2).as_slice() {
            if r >= lo && r <= hi {
                out.push(r);
            }
        }
        return out;
    }
    let mut derivative = [0.0; MAX_DEGREE];
    for i in 1..=degree {
        derivative[i - 1] = c[i] * i as f64;
    }
    let critical = in_interval(&derivative[..degree], lo, hi);
    let mut a = lo;
    let mut fa = eval(c, a);
    if fa == 0.0 {
        out.push(a);
    }
    let crit = critical.as_slice();
    for k in 0..=crit.len() {
        let b = if k < crit.len() { crit[k] } else { hi };
        if b <= a {
            continue;
        }
        let fb = eval(c, b);
        if (fa < 0.0 && fb > 0.0) || (fa > 0.0 && fb < 0.0) {
            out.push(solve_monotone(c, a, b, fa, fb));
        } else if fb == 0.0 {
            out.push(b);
        } else if k < crit.len() && fb.abs() <= NEAR_ZERO * magnitude(c, b) {
            // A critical point touching zero without a sign change on its left: keep it unless
            // the right piece has a sign change (then that root is found next).
            let next = if k + 1 < crit.len() { crit[k + 1] } else { hi };
            let fnext = eval(c, next);
            if !((fb < 0.0 && fnext > 0.0) || (fb > 0.0 && fnext < 0.0)) {
                out.push(b);
            }
        }
        a = b;
        fa = fb;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Ascending coefficients of `prod (x - r_i)`.
    fn from_roots(roots: &[f64]) -> Vec<f64> {
        let mut c = vec![1.0];
        for &r in roots {
            let mut next = vec![0.0; c.len() + 1];
            for (i, &ci) in c.iter().enumerate() {
                next[i + 1] += ci;
                next[i] -= r * ci;
            }
            c = next;
        }
        c
    }

    #[test]
    fn quartic_with_four_separated_roots() {
        let roots = [-3.0, -0.5, 0.25, 2.0];
        let c = from_roots(&roots);
        let found = in_interval(&c, -10.0, 10.0);
        assert_eq!(found.as_slice().len(), 4);
        for (f, r) in found.as_slice().iter().zip(roots) {
            assert!((f - r).abs() < 1e-14, "{f} vs {r}");
        }
    }

    #[test]
    fn interval_restricts_roots() {
        let c = from_roots(&[-3.0, -0.5, 0.25, 2.0]);
        let found = in_interval(&c, 0.0, 1.0);
        assert_eq!(found.as_slice().len(), 1);
        assert!((found.as_slice()[0] - 0.25).abs() < 1e-15);
    }

    #[test]
    fn double_root_is_found() {
        // (x - 1)² (x + 2)(x - 5): the double root has no sign change.
        let c = from_roots(&[1.0, 1.0, -2.0, 5.0]);
        let found = in_interval(&c, -10.0, 10.0);
        let near_one = found
            .as_slice()
            .iter()
            .filter(|&&x| (x - 1.0).abs() < 1e-6)
            .count();
        assert!(near_one >= 1, "{:?}", found.as_slice());
        assert!(found.as_slice().iter().any(|&x| (x + 2.0).abs() < 1e-14));
        assert!(found.as_slice().iter().any(|&x| (x - 5.0).abs() < 1e-13));
    }

    #[test]
    fn close_roots_are_separated() {
        // Roots 1e-7 apart: |p'| at them is about 2e-7, so rounding of the coefficients
        // (~1e-16) moves them by ~1e-9; both must still be found, in order.
        let c = from_roots(&[1.0, 1.0 + 1e-7, 3.0]);
        let found = in_interval(&c, 0.0, 4.0);
        assert_eq!(found.as_slice().len(), 3, "{:?}", found.as_slice());
        assert!((found.as_slice()[0] - 1.0).abs() < 1e-8);
        assert!((found.as_slice()[1] - (1.0 + 1e-7)).abs() < 1e-8);
    }

    #[test]
    fn quadratic_is_cancellation_free() {
        // x² - 1e8 x + 1: roots 1e-8 and 1e8; the naive formula loses the small one.
        let r = quadratic(1.0, -1e8, 1.0);
        assert!((r.as_slice()[0] - 1e-8).abs() < 1e-22);
        assert!((r.as_slice()[1] - 1e8).abs() < 1e-6);
    }

    #[test]
    fn no_real_roots() {
        let c = [1.0, 0.0, 1.0, 0.0, 1.0]; // x⁴ + x² + 1 > 0
        assert!(in_interval(&c, -5.0, 5.0).as_slice().is_empty());
    }
}
