//! Sample blocks: the preallocated buffers the simulation thread fills and the writer thread
//! turns into columns. Blocks go back and forth over channels, so steady-state recording
//! allocates nothing on the simulation thread.

use crate::record::Pose2;

/// A block of sample rows, values stored row-major (`values[row * n_signals + signal]`).
#[derive(Debug)]
pub(super) struct Block {
    pub time_s: Vec<f64>,
    pub distance_m: Vec<f64>,
    pub pose: Vec<Pose2>,
    pub values: Vec<f64>,
    rows_cap: usize,
}

impl Block {
    /// An empty block with room for `rows` rows of `n_signals` values.
    pub fn new(rows: usize, n_signals: usize) -> Self {
        Self {
            time_s: Vec::with_capacity(rows),
            distance_m: Vec::with_capacity(rows),
            pose: Vec::with_capacity(rows),
            values: Vec::with_capacity(rows * n_signals),
            rows_cap: rows,
        }
    }

    /// Rows held.
    #[inline]
    pub fn rows(&self) -> usize {
        self.time_s.len()
    }

    /// True when no further row fits.
    #[inline]
    pub fn is_full(&self) -> bool {
        self.rows() >= self.rows_cap
    }

    /// Appends a row; within capacity (the caller ships full blocks) this never allocates.
    #[inline]
    pub fn push(&mut self, time_s: f64, distance_m: f64, pose: Pose2, values: &[f64]) {
        self.time_s.push(time_s);
        self.distance_m.push(distance_m);
        self.pose.push(pose);
        self.values.extend_from_slice(values);
    }

    /// Empties the block, keeping its buffers.
    pub fn clear(&mut self) {
        self.time_s.clear();
        self.distance_m.clear();
        self.pose.clear();
        self.values.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn filling_to_capacity_keeps_the_buffers() {
        let mut b = Block::new(4, 3);
        let ptr = b.values.as_ptr();
        for i in 0..4 {
            assert!(!b.is_full());
            b.push(i as f64, 0.0, Pose2::default(), &[1.0, 2.0, 3.0]);
        }
        assert!(b.is_full());
        assert_eq!(b.values.as_ptr(), ptr, "no reallocation within capacity");
        assert_eq!(b.values[3 * 3 + 2], 3.0);
        b.clear();
        assert_eq!(b.rows(), 0);
        assert_eq!(b.values.as_ptr(), ptr);
    }
}
