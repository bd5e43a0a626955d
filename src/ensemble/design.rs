//! The sample design: Owen-scrambled Sobol points (Burley's hash-based scrambling,
//! `sobol_burley`), one coordinate per varied parameter.
//!
//! Point `i` depends only on the seed, `i` and the coordinate, never on the number of samples
//! or the thread or shard that computes it, so shards and thread counts cannot change a result.
//! For `N = 2^k` samples every coordinate is stratified: exactly one point in each interval
//! `[j/N, (j+1)/N)` (the Sobol sequence's one-dimensional projections are (0, k, 1)-nets, and
//! Owen scrambling keeps that).

/// Most samples the design holds (`sobol_burley` supports indices below 2^16).
pub const MAX_SAMPLES: usize = 1 << 16;
/// Most coordinates (varied parameters) the design holds.
pub const MAX_DIMENSIONS: usize = sobol_burley::NUM_DIMENSIONS as usize;

/// Why a design cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DesignError {
    /// Too many samples.
    #[error("--samples {0}: at most {MAX_SAMPLES} samples")]
    TooManySamples(usize),
    /// Too many parameters.
    #[error("{0} varied parameters: the design holds at most {MAX_DIMENSIONS}")]
    TooManyDimensions(usize),
}

/// Checks that `samples` points of `dims` coordinates fit the design.
pub fn check(samples: usize, dims: usize) -> Result<(), DesignError> {
    if samples > MAX_SAMPLES {
        return Err(DesignError::TooManySamples(samples));
    }
    if dims > MAX_DIMENSIONS {
        return Err(DesignError::TooManyDimensions(dims));
    }
    Ok(())
}

/// The `dims` unit coordinates in `[0, 1)` of sample `index` for `seed` (after [`check`]).
pub fn point(seed: u32, index: usize, dims: usize) -> Vec<f64> {
    (0..dims)
        .map(|d| f64::from(sobol_burley::sample(index as u32, d as u32, seed)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_coordinate_is_stratified_at_a_power_of_two() {
        let n = 256;
        let dims = 12;
        for seed in [0, 7, 12345] {
            let pts: Vec<Vec<f64>> = (0..n).map(|i| point(seed, i, dims)).collect();
            for d in 0..dims {
                let mut seen = vec![false; n];
                for p in &pts {
                    let cell = (p[d] * n as f64).floor() as usize;
                    assert!(
                        !seen[cell],
                        "seed {seed} dim {d}: two points in cell {cell}"
                    );
                    seen[cell] = true;
                }
            }
        }
    }

    #[test]
    fn a_point_depends_on_the_seed_not_on_who_asks() {
        assert_eq!(point(3, 17, 5), point(3, 17, 5));
        assert_ne!(point(3, 17, 5), point(4, 17, 5));
        assert!(check(MAX_SAMPLES + 1, 3).is_err());
        assert!(check(1000, MAX_DIMENSIONS + 1).is_err());
        assert!(check(1000, 30).is_ok());
    }
}
