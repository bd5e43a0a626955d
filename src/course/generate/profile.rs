//! The elevation of a generated loop: a sum of whole-cycle harmonics (so the loop closes in
//! elevation), scaled to a relief drawn from its band, kept when its peak grade and grade RMS
//! fall in theirs.
//!
//! `z(s) = sum_k a_k sin(2 pi k s / L + phi_k)`, `k = 1..K`, with `a_k = u_k / k` (`u_k` uniform
//! on [0, 1): the long waves carry most of the relief, as on rolling ground) and `phi_k`
//! uniform; then every `a_k` is scaled so `max z - min z` is the drawn relief. Its grade is
//! `z'(s) = sum_k a_k (2 pi k / L) cos(2 pi k s / L + phi_k)`; relief, peak `|z'|` and the RMS of
//! `z'` are taken at the stations the loader samples (`L / n`, `n` intervals), so they are the
//! loaded course's own.

use std::f64::consts::TAU;

use super::super::samples::interval_count;
use super::descriptor::{Descriptor, Quantity};
use super::draw::Draw;
use super::Miss;

/// At most this many profiles are drawn for a course before its elevation bands are called
/// unmeetable. On the shipped Munson-like descriptor about half the draws meet the bands.
pub const PROFILE_DRAWS: usize = 200;

/// Decimal places of the written amplitudes (m) and phases (rad): a tenth of a millimetre.
const PROFILE_DECIMALS: i32 = 4;

/// One harmonic: amplitude m, whole cycles over the loop, phase rad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wave {
    /// Amplitude, m.
    pub amplitude_m: f64,
    /// Whole cycles over the loop.
    pub cycles: u32,
    /// Phase, rad.
    pub phase_rad: f64,
}

/// An elevation profile and its statistics.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// The harmonics.
    pub waves: Vec<Wave>,
    /// Highest minus lowest elevation, m.
    pub relief_m: f64,
    /// Steepest grade either way, percent.
    pub peak_grade_pct: f64,
    /// RMS grade, percent.
    pub grade_rms_pct: f64,
}

/// Relief, peak grade and RMS grade (percent) of `waves` on a loop of `length_m`, at the
/// loader's stations.
pub fn stats(waves: &[Wave], length_m: f64) -> (f64, f64, f64) {
    let n = interval_count(length_m).max(1);
    let h = length_m / n as f64;
    let (mut zmin, mut zmax, mut gmax, mut g2) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64, 0.0);
    for j in 0..n {
        let s = j as f64 * h;
        let (mut z, mut g) = (0.0, 0.0);
        for w in waves {
            let om = TAU * f64::from(w.cycles) / length_m;
            let ph = om * s + w.phase_rad;
            z += w.amplitude_m * ph.sin();
            g += w.amplitude_m * om * ph.cos();
        }
        zmin = zmin.min(z);
        zmax = zmax.max(z);
        gmax = gmax.max(g.abs());
        g2 += g * g;
    }
    (zmax - zmin, 100.0 * gmax, 100.0 * (g2 / n as f64).sqrt())
}

fn round(v: f64) -> f64 {
    let s = 10f64.powi(PROFILE_DECIMALS);
    (v * s).round() / s
}

/// Draws a profile for a loop of `length_m` meeting the elevation bands of `d`.
/// On failure: the band missed most, how often, and why.
pub fn draw_profile(
    d: &Descriptor,
    rng: &mut Draw,
    length_m: f64,
) -> Result<(Profile, usize), (Miss, usize)> {
    let mut missed: Vec<(&Quantity, usize)> = vec![
        (&d.relief_m, 0),
        (&d.peak_grade_pct, 0),
        (&d.grade_rms_pct, 0),
    ];
    let mut last = (0.0, 0.0, 0.0);
    for n in 1..=PROFILE_DRAWS {
        let k = d.harmonics.draw_count(rng);
        let relief = d.relief_m.draw(rng);
        let mut waves: Vec<Wave> = (1..=k)
            .map(|c| Wave {
                amplitude_m: rng.unit() / c as f64,
                cycles: c as u32,
                phase_rad: TAU * rng.unit(),
            })
            .collect();
        let (shape, _, _) = stats(&waves, length_m);
        let scale = if shape > 0.0 { relief / shape } else { 0.0 };
        for w in &mut waves {
            w.amplitude_m = round(w.amplitude_m * scale);
            w.phase_rad = round(w.phase_rad);
        }
        let (r, p, g) = stats(&waves, length_m);
        last = (r, p, g);
        let ok = [
            d.relief_m.contains(r),
            d.peak_grade_pct.contains(p),
            d.grade_rms_pct.contains(g),
        ];
        if ok.iter().all(|&o| o) {
            let prof = Profile {
                waves,
                relief_m: r,
                peak_grade_pct: p,
                grade_rms_pct: g,
            };
            return Ok((prof, n));
        }
        for (m, o) in missed.iter_mut().zip(ok) {
            if !o {
                m.1 += 1;
            }
        }
    }
    let (q, count) = missed
        .iter()
        .max_by_key(|m| m.1)
        .copied()
        .unwrap_or((&d.peak_grade_pct, 0));
    Err((
        Miss {
            key: q.key.clone(),
            reason: format!(
                "no elevation profile met the elevation bands (the last drawn: relief {:.2} m, \
                 peak grade {:.2} %, grade RMS {:.2} %)",
                last.0, last.1, last.2
            ),
        },
        count,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_harmonic_has_the_closed_form_statistics() {
        // z = a sin(2 pi s / L): relief 2a, peak grade 2 pi a / L, RMS grade peak / sqrt(2).
        let (a, l) = (5.0, 2000.0);
        let w = [Wave {
            amplitude_m: a,
            cycles: 1,
            phase_rad: 0.3,
        }];
        let (r, p, g) = stats(&w, l);
        assert!((r - 2.0 * a).abs() < 1e-4, "{r}");
        let peak = 100.0 * TAU * a / l;
        assert!((p - peak).abs() < 1e-4 * peak, "{p} {peak}");
        assert!((g - peak / 2f64.sqrt()).abs() < 1e-6, "{g}");
    }
}
