//! A one-dimensional lookup table with linear interpolation, for engine maps and schedules.
//!
//! Built once from validated spec data (it owns two `Vec`s); evaluating it is a binary search and
//! one multiply-add, with no allocation. Outside the breakpoint range the end values are held
//! (no extrapolation), so a table never invents values the spec did not give.

/// Piecewise-linear `y(x)` through strictly increasing breakpoints `x`.
#[derive(Debug, Clone, PartialEq)]
pub struct Table1 {
    x: Vec<f64>,
    y: Vec<f64>,
}

impl Table1 {
    /// A table through `(x[i], y[i])`. `None` unless both have the same length (at least 2), every
    /// value is finite and `x` is strictly increasing. Specs check this first and name the key;
    /// `None` here means a caller skipped that check.
    pub fn new(x: Vec<f64>, y: Vec<f64>) -> Option<Self> {
        let ok = x.len() >= 2
            && x.len() == y.len()
            && x.iter().chain(y.iter()).all(|v| v.is_finite())
            && x.windows(2).all(|w| w[1] > w[0]);
        ok.then_some(Self { x, y })
    }

    /// `y` at `x`: linear between breakpoints, the end value held outside them. A NaN `x` gives
    /// the first value (the search finds no breakpoint below it), never a panic.
    #[inline]
    pub fn eval(&self, x: f64) -> f64 {
        self.eval_in(self.x.partition_point(|&xi| xi <= x), x)
    }

    /// [`Table1::eval`] starting from the interval `hint` holds (the index of its lower
    /// breakpoint), and leaving there the interval `x` fell in: a caller whose argument moves
    /// little from call to call (an engine speed step by step) skips the search. The result is
    /// the bits of `eval(x)` whatever the hint.
    #[inline(always)] // four lookups per simulation step, compiled into the AVX step
    pub fn eval_near(&self, x: f64, hint: &std::cell::Cell<usize>) -> f64 {
        let h = hint.get();
        if h + 1 < self.x.len() && self.x[h] <= x && x < self.x[h + 1] {
            return self.eval_in(h + 1, x);
        }
        let i = self.x.partition_point(|&xi| xi <= x);
        if i > 0 && i < self.x.len() {
            hint.set(i - 1);
        }
        self.eval_in(i, x)
    }

    /// `y` at `x` given `i = partition_point(xi <= x)` (the body of [`Table1::eval`], so a caller
    /// that already searched does not search twice).
    #[inline(always)] // the body of every lookup in the AVX step
    fn eval_in(&self, i: usize, x: f64) -> f64 {
        let n = self.x.len();
        if i == 0 {
            self.y[0]
        } else if i >= n {
            self.y[n - 1]
        } else {
            let (x0, x1) = (self.x[i - 1], self.x[i]);
            let (y0, y1) = (self.y[i - 1], self.y[i]);
            y0 + (y1 - y0) * (x - x0) / (x1 - x0)
        }
    }

    /// The breakpoints.
    pub fn xs(&self) -> &[f64] {
        &self.x
    }

    /// The values at the breakpoints.
    pub fn ys(&self) -> &[f64] {
        &self.y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_holds_the_ends() {
        let t = Table1::new(vec![0.0, 1.0, 3.0], vec![10.0, 20.0, 0.0]).unwrap();
        assert_eq!(t.eval(0.0), 10.0);
        assert_eq!(t.eval(0.5), 15.0);
        assert_eq!(t.eval(1.0), 20.0);
        assert_eq!(t.eval(2.0), 10.0);
        assert_eq!(t.eval(3.0), 0.0);
        assert_eq!(t.eval(-5.0), 10.0);
        assert_eq!(t.eval(9.0), 0.0);
        assert_eq!(t.eval(f64::NAN), 10.0);
    }

    #[test]
    fn a_hinted_lookup_gives_the_bits_of_the_search_from_any_hint() {
        let t = Table1::new(vec![0.0, 1.0, 3.0, 3.5], vec![10.0, 20.0, 0.0, 7.0]).unwrap();
        let hint = std::cell::Cell::new(0);
        for k in -10..50 {
            let x = k as f64 * 0.0917;
            for h in [0, 1, 2, 3, 7] {
                hint.set(h);
                assert_eq!(
                    t.eval_near(x, &hint).to_bits(),
                    t.eval(x).to_bits(),
                    "{x} {h}"
                );
                // the hint is left on the interval x fell in
                assert_eq!(
                    t.eval_near(x, &hint).to_bits(),
                    t.eval(x).to_bits(),
                    "{x} {h}"
                );
            }
        }
        assert_eq!(t.eval_near(f64::NAN, &hint), 10.0);
    }

    #[test]
    fn rejects_bad_breakpoints() {
        assert!(Table1::new(vec![0.0], vec![1.0]).is_none());
        assert!(Table1::new(vec![0.0, 0.0], vec![1.0, 2.0]).is_none());
        assert!(Table1::new(vec![0.0, 1.0], vec![1.0]).is_none());
        assert!(Table1::new(vec![0.0, f64::NAN], vec![1.0, 2.0]).is_none());
    }
}
