//! Percentiles of an ensemble's outputs and where a published figure falls among them.

use serde::{Deserialize, Serialize};

/// The 5th, 50th and 95th percentiles.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Band3 {
    /// 5th percentile.
    pub p5: f64,
    /// Median.
    pub p50: f64,
    /// 95th percentile.
    pub p95: f64,
}

/// The `p`-th percentile (0-100) of sorted `v`, linear between order statistics (Hyndman and
/// Fan's definition 7, the default of R and numpy); NaN for no values.
pub fn percentile_sorted(v: &[f64], p: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let h = (v.len() - 1) as f64 * (p / 100.0).clamp(0.0, 1.0);
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(v.len() - 1);
    v[lo] + (h - lo as f64) * (v[hi] - v[lo])
}

/// `values` sorted (NaNs dropped).
pub fn sorted(values: impl IntoIterator<Item = f64>) -> Vec<f64> {
    let mut v: Vec<f64> = values.into_iter().filter(|x| !x.is_nan()).collect();
    v.sort_by(f64::total_cmp);
    v
}

/// P5, P50 and P95 of `values`.
pub fn band3(values: impl IntoIterator<Item = f64>) -> Band3 {
    let v = sorted(values);
    Band3 {
        p5: percentile_sorted(&v, 5.0),
        p50: percentile_sorted(&v, 50.0),
        p95: percentile_sorted(&v, 95.0),
    }
}

/// The percentile of `x` among `values`: 100 × (the share below `x` plus half the share equal
/// to it), so 0 means below every sample and 100 above every sample. NaN for no values.
pub fn percentile_of(values: impl IntoIterator<Item = f64>, x: f64) -> f64 {
    let v = sorted(values);
    if v.is_empty() {
        return f64::NAN;
    }
    let below = v.iter().filter(|&&y| y < x).count() as f64;
    let equal = v.iter().filter(|&&y| y == x).count() as f64;
    100.0 * (below + 0.5 * equal) / v.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_match_the_linear_definition() {
        let v: Vec<f64> = (1..=101).map(f64::from).collect();
        let b = band3(v.iter().rev().copied());
        assert_eq!((b.p5, b.p50, b.p95), (6.0, 51.0, 96.0));
        assert_eq!(percentile_sorted(&[1.0, 2.0], 50.0), 1.5);
        assert!(percentile_sorted(&[], 50.0).is_nan());
        assert_eq!(percentile_of(v.clone(), 0.0), 0.0);
        assert_eq!(percentile_of(v.clone(), 1000.0), 100.0);
        assert_eq!(percentile_of([1.0, 2.0, 3.0, 4.0], 2.5), 50.0);
        assert_eq!(percentile_of([1.0, 2.0, 3.0], 2.0), 50.0);
    }
}
