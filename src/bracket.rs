//! A safeguarded bracketing root search (the Illinois variant of regula falsi, with bisection
//! whenever it stalls), for the monotone one-dimensional searches of the steady solver.
//!
//! The caller keeps a bracket `[lo, hi]` whose ends are on opposite sides of the change it looks
//! for (`f(lo) < 0 <= f(hi)` after a sign flip if need be), asks [`Bracket::next`] for the next
//! trial, evaluates it, and reports the side with [`Bracket::low`] or [`Bracket::high`].
//! An evaluation without a usable value (a trial the model rejects, which the searches here count
//! as being below the change) is reported with [`Bracket::low_unknown`]; the next trial is then the
//! midpoint.
//!
//! Regula falsi puts the trial where the chord through the two ends crosses zero; the Illinois
//! rule halves the value kept at an end that survived twice in a row, so neither end sticks and
//! convergence is superlinear (order about 1.44) on a smooth piece (Dowell and Jarratt, "A modified
//! regula falsi method for computing the root of an equation", BIT 11, 1971). Two safeguards bound
//! the worst case: a trial never lies within `tol / 2` of an end, and when the bracket is not half
//! as wide as two steps before, the next trial is the midpoint, so the bracket at least halves
//! every third step (at most three times bisection's step count, reached on a sharp kink). The
//! search stops when the bracket is at most `tol` wide, the width a bisection would end at; on a
//! smooth piece that takes a fraction of bisection's `log2(width / tol)` steps.

/// The state of one search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bracket {
    lo: f64,
    hi: f64,
    f_lo: f64,
    f_hi: f64,
    tol: f64,
    /// Which end the last step moved: -1 low, +1 high, 0 none yet.
    last: i8,
    /// Bracket width two steps ago (for the halving safeguard).
    width_before: [f64; 2],
}

impl Bracket {
    /// A search on `[lo, hi]` (`lo < hi`) with values `f_lo < 0 <= f_hi` (either may be NaN when
    /// unknown), stopping at width `tol > 0`.
    pub fn new(lo: f64, f_lo: f64, hi: f64, f_hi: f64, tol: f64) -> Self {
        Self {
            lo,
            hi,
            f_lo,
            f_hi,
            tol,
            last: 0,
            width_before: [f64::INFINITY; 2],
        }
    }

    /// Whether the bracket is at most `tol` wide, or no float lies strictly between its ends
    /// (a `tol` below the spacing of floats there cannot be reached), or an end is not a number.
    #[inline]
    pub fn done(&self) -> bool {
        let mid = 0.5 * (self.lo + self.hi);
        !(self.hi - self.lo > self.tol && mid > self.lo && mid < self.hi)
    }

    /// The low end (below the change).
    #[inline]
    pub fn lo(&self) -> f64 {
        self.lo
    }

    /// The high end (at or above the change).
    #[inline]
    pub fn hi(&self) -> f64 {
        self.hi
    }

    /// The next trial, strictly inside the bracket.
    #[inline]
    pub fn next(&self) -> f64 {
        let (lo, hi) = (self.lo, self.hi);
        let mid = 0.5 * (lo + hi);
        let w = hi - lo;
        let stalled = w > 0.5 * self.width_before[1];
        if stalled || !(self.f_lo.is_finite() && self.f_hi.is_finite()) || self.f_hi <= self.f_lo {
            return mid;
        }
        let x = lo - self.f_lo * w / (self.f_hi - self.f_lo);
        let margin = (0.5 * self.tol).min(0.25 * w);
        let x = if x.is_finite() {
            x.clamp(lo + margin, hi - margin)
        } else {
            mid
        };
        // a margin below the float spacing rounds back onto an end
        if x > lo && x < hi {
            x
        } else {
            mid
        }
    }

    fn shift(&mut self) {
        self.width_before = [self.hi - self.lo, self.width_before[0]];
    }

    /// The trial `x` is below the change, with value `f < 0`.
    #[inline]
    pub fn low(&mut self, x: f64, f: f64) {
        self.shift();
        self.lo = x;
        self.f_lo = f;
        if self.last == -1 {
            self.f_hi *= 0.5; // Illinois: the high end survived twice
        }
        self.last = -1;
    }

    /// The trial `x` is below the change, with no usable value.
    #[inline]
    pub fn low_unknown(&mut self, x: f64) {
        self.shift();
        self.lo = x;
        self.f_lo = f64::NAN;
        self.last = -1;
    }

    /// The trial `x` is at or above the change, with value `f >= 0`.
    #[inline]
    pub fn high(&mut self, x: f64, f: f64) {
        self.shift();
        self.hi = x;
        self.f_hi = f;
        if self.last == 1 {
            self.f_lo *= 0.5; // Illinois: the low end survived twice
        }
        self.last = 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Runs a search for the change of sign of `f` on `[lo, hi]`; returns `(lo, hi, steps)`.
    fn search(f: impl Fn(f64) -> f64, lo: f64, hi: f64, tol: f64) -> (f64, f64, usize) {
        let mut b = Bracket::new(lo, f(lo), hi, f(hi), tol);
        let mut steps = 0;
        while !b.done() {
            let x = b.next();
            assert!(
                x > b.lo() && x < b.hi(),
                "trial {x} outside ({}, {})",
                b.lo(),
                b.hi()
            );
            let y = f(x);
            if y >= 0.0 {
                b.high(x, y);
            } else {
                b.low(x, y);
            }
            steps += 1;
            assert!(steps < 200, "no convergence");
        }
        (b.lo(), b.hi(), steps)
    }

    /// Steps a bisection needs to bring `width` down to `tol`.
    fn bisection_steps(width: f64, tol: f64) -> usize {
        (width / tol).log2().ceil() as usize
    }

    #[test]
    fn brackets_the_root_of_smooth_functions_in_two_thirds_of_the_bisection_steps_or_fewer() {
        let tol = 2f64.powi(-40);
        // (function, bracket low, bracket high, root)
        type Case<'a> = (&'a dyn Fn(f64) -> f64, f64, f64, f64);
        let cases: [Case; 3] = [
            (&|x| x * x - 2.0, 0.0, 2.0, 2f64.sqrt()),
            (&|x| x.exp() - 3.0, 0.0, 5.0, 3f64.ln()),
            (&|x| x.powi(5) - 0.3, 0.0, 1.0, 0.3f64.powf(0.2)),
        ];
        for (f, lo, hi, root) in cases {
            let (a, b, steps) = search(f, lo, hi, tol);
            assert!(a <= root && root <= b, "{root} not in [{a}, {b}]");
            assert!(b - a <= tol);
            assert!(
                steps * 3 <= bisection_steps(hi - lo, tol) * 2,
                "{steps} steps for root {root}"
            );
        }
    }

    #[test]
    fn a_jump_or_a_kink_is_found_within_three_times_the_bisection_steps() {
        let tol = 1e-12;
        let jump = |x: f64| if x < 0.3 { -1.0 } else { 1.0 + x };
        let (a, b, steps) = search(jump, 0.0, 1.0, tol);
        assert!(a < 0.3 && b >= 0.3 && b - a <= tol);
        assert!(steps <= 3 * bisection_steps(1.0, tol) + 2, "{steps}");
        let kink = |x: f64| if x < 0.7 { x - 0.7 } else { 100.0 * (x - 0.7) };
        let (a, b, steps) = search(kink, 0.0, 1.0, tol);
        assert!(a <= 0.7 && b >= 0.7 && b - a <= tol);
        assert!(steps <= 3 * bisection_steps(1.0, tol) + 2, "{steps}");
    }

    #[test]
    fn a_width_below_the_float_spacing_ends_the_search() {
        // tol far below the spacing of floats near 250: the search must still end
        let (lo, hi) = (250.0, 250.0 + 1e-10);
        let (a, b, steps) = search(|x| x - (250.0 + 3e-11), lo, hi, 1e-25);
        assert!(a <= 250.0 + 3e-11 && 250.0 + 3e-11 <= b, "[{a}, {b}]");
        assert!(b - a <= 2.0 * f64::EPSILON * 250.0, "{}", b - a);
        assert!(steps < 3 * 64, "{steps}");
    }

    #[test]
    fn unknown_values_fall_back_to_bisection() {
        let mut b = Bracket::new(0.0, f64::NAN, 1.0, 1.0, 1e-3);
        assert_eq!(b.next(), 0.5);
        b.low_unknown(0.5);
        assert_eq!(b.next(), 0.75);
        b.high(0.75, 0.2);
        assert_eq!(b.next(), 0.625, "still no value at the low end");
    }
}
