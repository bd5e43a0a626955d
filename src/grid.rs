//! Cells of uniform grids: which cell a grid coordinate falls in, and node counts as floats.
//!
//! A grid has far fewer than 2^32 cells, so both conversions go through `u32`, one instruction
//! each way; through `usize` each carries a range check for values past 2^63 (these run per
//! table read and per projection). The values are the same as through `usize`.

/// The cell `i = min(floor(u), last)` of grid coordinate `u >= 0` and the fraction `u - i`. A
/// NaN `u` gives cell 0 (and a NaN fraction), as its floor would cast. Truncation is the floor
/// for `u >= 0`, without libm's `floor` call.
#[inline]
pub fn floor_cell(u: f64, last: usize) -> (usize, f64) {
    let i = (u as u32).min(u32::try_from(last).unwrap_or(u32::MAX));
    (i as usize, u - f64::from(i))
}

/// `n` as a float (exactly, for any count below 2^53).
#[inline]
pub fn count_f64(n: usize) -> f64 {
    u32::try_from(n).map_or(n as f64, f64::from)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_are_the_floor_clamped_to_the_last() {
        assert_eq!(floor_cell(0.0, 4), (0, 0.0));
        assert_eq!(floor_cell(2.25, 4), (2, 0.25));
        assert_eq!(floor_cell(4.0, 3), (3, 1.0));
        assert_eq!(floor_cell(1e12, 3).0, 3);
        let (i, t) = floor_cell(f64::NAN, 3);
        assert_eq!(i, 0);
        assert!(t.is_nan());
        for n in [0, 1, 7, 1 << 20, usize::try_from(u32::MAX).unwrap() + 5] {
            assert_eq!(count_f64(n), n as f64);
        }
    }
}
