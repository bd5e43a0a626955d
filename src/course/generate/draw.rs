//! The generator's random numbers: ChaCha8 (`rand_chacha`), keyed by the seed with one stream
//! per course index, so course `i` of seed `S` is the same whatever `--count` is, and the
//! conversions to floats written out here so no library's sampling algorithm can change them.

use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A seeded source of uniform draws.
#[derive(Debug, Clone)]
pub struct Draw {
    rng: ChaCha8Rng,
}

/// 2^-53: a 53-bit integer times this is a double in [0, 1) with every value equally likely.
const UNIT_53: f64 = 1.0 / (1u64 << 53) as f64;

impl Draw {
    /// The draws of course `index` of `seed`: the ChaCha8 key is the seed's 8 bytes (little
    /// endian) followed by zeros, the stream is the index.
    pub fn new(seed: u64, index: u64) -> Self {
        let mut key = [0u8; 32];
        key[..8].copy_from_slice(&seed.to_le_bytes());
        let mut rng = ChaCha8Rng::from_seed(key);
        rng.set_stream(index);
        Self { rng }
    }

    /// A uniform draw in [0, 1): the top 53 bits of one 64-bit output.
    pub fn unit(&mut self) -> f64 {
        (self.rng.next_u64() >> 11) as f64 * UNIT_53
    }

    /// A uniform draw in (0, 1] (for logarithms).
    pub fn unit_open0(&mut self) -> f64 {
        1.0 - self.unit()
    }

    /// A uniform whole number in `0..n` (`n >= 1`), by rejection so every value is equally
    /// likely.
    pub fn below(&mut self, n: usize) -> usize {
        let n = n.max(1) as u64;
        let zone = u64::MAX - u64::MAX % n;
        loop {
            let v = self.rng.next_u64();
            if v < zone {
                return (v % n) as usize;
            }
        }
    }

    /// A draw of the triangular distribution on `[low, high]` with peak `mode`, by its inverse
    /// CDF: `F(x) = (x - a)^2 / ((b - a)(c - a))` below the mode `c`, `1 - (b - x)^2 / ((b -
    /// a)(b - c))` above.
    pub fn triangular(&mut self, low: f64, mode: f64, high: f64) -> f64 {
        let u = self.unit();
        let w = high - low;
        if w <= 0.0 {
            return low;
        }
        let fc = (mode - low) / w;
        if u < fc {
            low + (u * w * (mode - low)).sqrt()
        } else {
            high - ((1.0 - u) * w * (high - mode)).sqrt()
        }
    }

    /// `k` distinct indices out of `0..n`, in increasing order (a partial Fisher-Yates shuffle).
    pub fn subset(&mut self, n: usize, k: usize) -> Vec<usize> {
        let mut idx: Vec<usize> = (0..n).collect();
        let k = k.min(n);
        for i in 0..k {
            let j = i + self.below(n - i);
            idx.swap(i, j);
        }
        let mut out = idx[..k].to_vec();
        out.sort_unstable();
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_stream_is_fixed_by_seed_and_index() {
        let mut a = Draw::new(7, 3);
        let mut b = Draw::new(7, 3);
        let mut c = Draw::new(7, 4);
        let va: Vec<f64> = (0..5).map(|_| a.unit()).collect();
        let vb: Vec<f64> = (0..5).map(|_| b.unit()).collect();
        let vc: Vec<f64> = (0..5).map(|_| c.unit()).collect();
        assert_eq!(va, vb);
        assert_ne!(va, vc);
        assert!(va.iter().all(|u| (0.0..1.0).contains(u)));
    }

    #[test]
    fn triangular_and_below_stay_in_their_support_with_the_right_mean() {
        let mut d = Draw::new(1, 0);
        let n = 20_000;
        let mut sum = 0.0;
        for _ in 0..n {
            let x = d.triangular(2.0, 3.0, 8.0);
            assert!((2.0..=8.0).contains(&x));
            sum += x;
        }
        // Mean of a triangular distribution: (a + b + c) / 3 = 13/3; its sd is 1.25, so the
        // mean of 20 000 draws is within 0.05 of it with overwhelming probability.
        assert!(
            (sum / n as f64 - 13.0 / 3.0).abs() < 0.05,
            "{}",
            sum / n as f64
        );
        let mut counts = [0usize; 3];
        for _ in 0..3000 {
            counts[d.below(3)] += 1;
        }
        assert!(counts.iter().all(|&c| c > 850), "{counts:?}");
        let s = d.subset(12, 4);
        assert_eq!(s.len(), 4);
        assert!(s.windows(2).all(|w| w[0] < w[1]) && s[3] < 12);
    }
}
