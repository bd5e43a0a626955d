//! The logistic "S" function and its first derivative, which shape the scripted steering input
//! (source paper [@paper-logistic]: "The steer command input rate is a differential HSU actuation stroke scaled by
//! the first derivative of the Logistics Function").
//!
//! `S(t) = 1 / (1 + exp(-k (t - t0)))`, `dS/dt = k S (1 - S)`: peak slope `k/4` at `t0`,
//! 10-90 % rise time `2 ln 9 / k`. For a ramp of height `du` with a largest rate `r_max`,
//! `k = 4 r_max / |du|` [@drv-logistic].

/// `S(x)` for `x = k (t - t0)`.
pub fn logistic(x: f64) -> f64 {
    1.0 / (1.0 + (-x).exp())
}

/// `dS/dx = S (1 - S)`.
pub fn logistic_slope(x: f64) -> f64 {
    let s = logistic(x);
    s * (1.0 - s)
}

/// The rate of a logistic ramp of height `du` and peak rate `r_max` at fraction `s` of the way
/// (0 < s < 1): `du k s (1 - s)` with `k = 4 r_max / |du|`, i.e. `4 r_max s (1 - s) sign(du)`.
pub fn ramp_rate(du: f64, r_max: f64, s: f64) -> f64 {
    4.0 * r_max * s * (1.0 - s) * du.signum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slope_is_the_derivative_and_peaks_at_a_quarter() {
        for i in -40..=40 {
            let x = i as f64 * 0.2;
            let h = 1e-6;
            let fd = (logistic(x + h) - logistic(x - h)) / (2.0 * h);
            assert!((fd - logistic_slope(x)).abs() < 1e-9);
        }
        assert!((logistic_slope(0.0) - 0.25).abs() < 1e-15);
        // 10-90 % rise in 2 ln 9 (k = 1)
        let rise = 2.0 * 9f64.ln();
        assert!((logistic(rise / 2.0) - 0.9).abs() < 1e-12);
    }

    #[test]
    fn ramp_rate_peaks_at_r_max_midway() {
        assert!((ramp_rate(0.3, 0.5, 0.5) - 0.5).abs() < 1e-15);
        assert!((ramp_rate(-0.3, 0.5, 0.5) + 0.5).abs() < 1e-15);
        assert!(ramp_rate(0.3, 0.5, 0.99) < 0.03);
    }
}
