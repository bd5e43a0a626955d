//! Uniform table axes and the multilinear interpolation of the quasi-dynamic tables.

use crate::grid::{count_f64, floor_cell};

/// A uniform axis `lo, lo + h, ..., hi` with `n >= 1` nodes (`n == 1` is a single value).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axis {
    /// First node.
    pub lo: f64,
    /// Last node.
    pub hi: f64,
    /// Number of nodes (at least 1).
    pub n: usize,
}

impl Axis {
    /// The axis from `lo` to `hi` with `n` nodes (`n` is raised to 1; `hi` is `lo` when `n == 1`).
    pub fn new(lo: f64, hi: f64, n: usize) -> Self {
        let n = n.max(1);
        Self {
            lo,
            hi: if n == 1 { lo } else { hi },
            n,
        }
    }

    /// Node `i`.
    pub fn node(&self, i: usize) -> f64 {
        if self.n == 1 {
            self.lo
        } else {
            self.lo + (self.hi - self.lo) * i as f64 / (self.n - 1) as f64
        }
    }

    /// All nodes.
    pub fn nodes(&self) -> Vec<f64> {
        (0..self.n).map(|i| self.node(i)).collect()
    }

    /// The cell of `x` and the fraction within it, clamped to the axis: `(i, t)` with
    /// `x ~ node(i) (1 - t) + node(i + 1) t`. A single-node axis gives `(0, 0)`.
    #[inline]
    pub fn locate(&self, x: f64) -> (usize, f64) {
        if self.n == 1 || self.hi <= self.lo {
            return (0, 0.0);
        }
        let u = ((x - self.lo) / (self.hi - self.lo)).clamp(0.0, 1.0) * count_f64(self.n - 1);
        floor_cell(u, self.n - 2)
    }

    /// Linear interpolation of `values` (one per node) at `x`, clamped to the ends.
    #[inline]
    pub fn interpolate(&self, values: &[f64], x: f64) -> f64 {
        let (i, t) = self.locate(x);
        if self.n == 1 {
            values[0]
        } else {
            values[i] * (1.0 - t) + values[i + 1] * t
        }
    }
}

/// Trilinear interpolation in a table stored `[a][b][c]` (c fastest) over axes `ax`; `None`
/// when any of the eight corners is NaN (an infeasible point).
pub fn trilinear(values: &[f64], ax: [&Axis; 3], x: [f64; 3]) -> Option<f64> {
    trilinear_with(ax, x, |i| values[i])
}

/// [`trilinear`] reading the corner at flat index `i` (`[a][b][c]`, c fastest) from `value(i)`:
/// for a table whose entries are computed when first read. The same arithmetic in the same
/// order, so the same bits.
#[inline]
pub fn trilinear_with(ax: [&Axis; 3], x: [f64; 3], value: impl Fn(usize) -> f64) -> Option<f64> {
    trilinear_cached(ax, x, value, &mut CellCorners::default())
}

/// The corners of the cell a [`trilinear_cached`] read last, so that a run of reads in one cell
/// (consecutive metres of a lap in one speed, grade and curvature cell) takes them from the
/// table once.
#[derive(Debug, Clone, Copy, Default)]
pub struct CellCorners {
    /// The cell `(i_a, i_b, i_c)` the values are of.
    cell: Option<[usize; 3]>,
    /// The corners in reading order, up to and including the first NaN.
    values: [f64; 8],
    /// A corner is NaN (the later ones were not read).
    nan: bool,
}

/// [`trilinear_with`] through `cache`: on a new cell the corners are read in the same order and
/// only up to the first NaN, as `trilinear_with` reads them (so a lazily solved table solves
/// the same entries); in the cell of the last read they are not read again. The weights and the
/// sum are the same arithmetic in the same order, so the same bits.
#[inline]
pub fn trilinear_cached(
    ax: [&Axis; 3],
    x: [f64; 3],
    value: impl Fn(usize) -> f64,
    cache: &mut CellCorners,
) -> Option<f64> {
    let (ia, ta) = ax[0].locate(x[0]);
    let (ib, tb) = ax[1].locate(x[1]);
    let (ic, tc) = ax[2].locate(x[2]);
    let corners = cell_corners(ax, [(ia, ta), (ib, tb), (ic, tc)]);
    if cache.cell != Some([ia, ib, ic]) {
        cache.cell = Some([ia, ib, ic]);
        cache.nan = false;
        for (slot, &(i, _)) in cache.values.iter_mut().zip(&corners) {
            *slot = value(i);
            if slot.is_nan() {
                cache.nan = true;
                break;
            }
        }
    }
    if cache.nan {
        return None;
    }
    let mut sum = 0.0;
    for (&(_, w), &v) in corners.iter().zip(&cache.values) {
        if w != 0.0 {
            sum += w * v;
        }
    }
    Some(sum)
}

/// The eight corners of the cell `(i, t)` per axis: each corner's flat index (`[a][b][c]`, c
/// fastest) and weight `wa * wb * wc`, in the reading order (c fastest).
#[inline]
fn cell_corners(ax: [&Axis; 3], cell: [(usize, f64); 3]) -> [(usize, f64); 8] {
    let (nb, nc) = (ax[1].n, ax[2].n);
    let ca = corner(cell[0].0, cell[0].1, ax[0].n);
    let cb = corner(cell[1].0, cell[1].1, nb);
    let cc = corner(cell[2].0, cell[2].1, nc);
    let mut out = [(0, 0.0); 8];
    let mut j = 0;
    for (da, wa) in ca {
        for (db, wb) in cb {
            for (dc, wc) in cc {
                out[j] = ((da * nb + db) * nc + dc, wa * wb * wc);
                j += 1;
            }
        }
    }
    out
}

/// The two nodes of a cell and their weights (one node on a single-node axis, weight 1 and 0).
fn corner(i: usize, t: f64, n: usize) -> [(usize, f64); 2] {
    if n == 1 {
        [(0, 1.0), (0, 0.0)]
    } else {
        [(i, 1.0 - t), (i + 1, t)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trilinear_is_exact_for_a_trilinear_function() {
        let ax = [
            Axis::new(0.0, 10.0, 6),
            Axis::new(-0.1, 0.1, 5),
            Axis::new(0.0, 0.05, 4),
        ];
        let f = |a: f64, b: f64, c: f64| 1.0 + 2.0 * a - 3.0 * b + 4.0 * c + 0.5 * a * b * c;
        let mut v = Vec::new();
        for a in ax[0].nodes() {
            for b in ax[1].nodes() {
                for c in ax[2].nodes() {
                    v.push(f(a, b, c));
                }
            }
        }
        for &(a, b, c) in &[(3.3, 0.02, 0.011), (0.0, -0.1, 0.0), (10.0, 0.1, 0.05)] {
            let got = trilinear(&v, [&ax[0], &ax[1], &ax[2]], [a, b, c]).unwrap();
            assert!((got - f(a, b, c)).abs() < 1e-12, "{got} vs {}", f(a, b, c));
        }
    }

    #[test]
    fn the_cached_read_gives_the_same_bits_and_reads_each_cell_once() {
        let ax = [
            Axis::new(0.0, 10.0, 6),
            Axis::new(-0.1, 0.1, 5),
            Axis::new(0.0, 0.05, 4),
        ];
        let mut v: Vec<f64> = (0..6 * 5 * 4)
            .map(|i| (i as f64 * 0.37).sin() + 2.0)
            .collect();
        v[(3 * 5 + 2) * 4 + 1] = f64::NAN;
        let reads = std::cell::Cell::new(0usize);
        let value = |i: usize| {
            reads.set(reads.get() + 1);
            v[i]
        };
        let ax = [&ax[0], &ax[1], &ax[2]];
        let mut cache = CellCorners::default();
        // Runs of points in one cell, a cell with a NaN corner, and back.
        let points = [
            (1.1, 0.01, 0.001),
            (1.2, 0.011, 0.002),
            (1.3, 0.012, 0.003),
            (6.5, 0.01, 0.02),
            (6.6, 0.011, 0.021),
            (1.4, 0.013, 0.004),
            (10.0, 0.1, 0.05),
        ];
        let (mut cells, mut nan_cells) = (0, 0);
        let mut last = None;
        for &(a, b, c) in &points {
            let x = [a, b, c];
            let cell = [ax[0].locate(a).0, ax[1].locate(b).0, ax[2].locate(c).0];
            let before = reads.get();
            let got = trilinear_cached(ax, x, value, &mut cache);
            let want = trilinear(&v, ax, x);
            assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits), "{x:?}");
            nan_cells += usize::from(want.is_none());
            if last == Some(cell) {
                assert_eq!(
                    reads.get(),
                    before,
                    "the same cell is not read again: {x:?}"
                );
            } else {
                cells += 1;
                // Up to and including the first NaN, as a read without the cache stops.
                let plain = std::cell::Cell::new(0usize);
                let _ = trilinear_with(ax, x, |i| {
                    plain.set(plain.get() + 1);
                    v[i]
                });
                assert_eq!(reads.get() - before, plain.get(), "{x:?}");
            }
            last = Some(cell);
        }
        assert_eq!(cells, 4);
        assert_eq!(nan_cells, 2, "two reads in the cell with a NaN corner");
    }

    #[test]
    fn a_nan_corner_gives_none_and_clamping_holds_the_ends() {
        let ax = Axis::new(0.0, 1.0, 2);
        let one = Axis::new(0.0, 0.0, 1);
        let v = [1.0, f64::NAN];
        assert!(trilinear(&v, [&ax, &one, &one], [0.5, 0.0, 0.0]).is_none());
        assert_eq!(ax.interpolate(&[2.0, 4.0], -5.0), 2.0);
        assert_eq!(ax.interpolate(&[2.0, 4.0], 5.0), 4.0);
        assert_eq!(ax.interpolate(&[2.0, 4.0], 0.25), 2.5);
    }
}
