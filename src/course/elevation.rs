//! Elevation of a designed course as a function of station: per-segment grades, a profile of
//! (station, elevation) points, or an expression of harmonics plus raised-cosine hills.

use serde::Deserialize;

/// One harmonic of the elevation expression: `amplitude_m * sin(2 pi cycles s / L + phase_rad)`
/// with `L` the course length (whole `cycles` close a loop).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Harmonic {
    /// Amplitude, m.
    pub amplitude_m: f64,
    /// Cycles over the course length.
    pub cycles: f64,
    /// Phase, rad.
    #[serde(default)]
    pub phase_rad: f64,
}

/// A raised-cosine hill: `height_m * (1 - cos(2 pi (s - start_m) / length_m)) / 2` for
/// `start_m <= s <= start_m + length_m`, zero elsewhere. Its steepest grade is
/// `pi * height_m / length_m`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Hill {
    /// Station where it starts, m.
    pub start_m: f64,
    /// Base length, m.
    pub length_m: f64,
    /// Height at the crest, m (negative for a dip).
    pub height_m: f64,
}

/// The elevation model, in design stations (before any reversal).
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Elevation {
    /// Piecewise-constant grade: `(segment start station, segment end, grade)` in order, from
    /// elevation `z0`.
    Grades {
        z0: f64,
        pieces: Vec<(f64, f64, f64)>,
    },
    /// Linear interpolation between `(station, elevation)` points.
    Profile(Vec<[f64; 2]>),
    /// `z0 + sum of harmonics + sum of hills`.
    Expression {
        z0: f64,
        length_m: f64,
        harmonics: Vec<Harmonic>,
        hills: Vec<Hill>,
    },
}

impl Elevation {
    /// Elevation and grade (dz/ds) at station `s`.
    pub fn at(&self, s: f64) -> (f64, f64) {
        match self {
            Elevation::Grades { z0, pieces } => {
                let mut z = *z0;
                let last = pieces.len().saturating_sub(1);
                for (i, &(a, b, g)) in pieces.iter().enumerate() {
                    if s < b || i == last {
                        return (z + g * (s - a), g);
                    }
                    z += g * (b - a);
                }
                (z, 0.0)
            }
            Elevation::Profile(p) => {
                let i = p.partition_point(|q| q[0] <= s).clamp(1, p.len() - 1);
                let (a, b) = (p[i - 1], p[i]);
                let g = (b[1] - a[1]) / (b[0] - a[0]);
                (a[1] + g * (s - a[0]), g)
            }
            Elevation::Expression {
                z0,
                length_m,
                harmonics,
                hills,
            } => {
                let (mut z, mut g) = (*z0, 0.0);
                let tau = std::f64::consts::TAU;
                for h in harmonics {
                    let w = tau * h.cycles / length_m;
                    let arg = w * s + h.phase_rad;
                    z += h.amplitude_m * arg.sin();
                    g += h.amplitude_m * w * arg.cos();
                }
                for hill in hills {
                    let x = s - hill.start_m;
                    if (0.0..=hill.length_m).contains(&x) {
                        let w = tau / hill.length_m;
                        z += hill.height_m * (1.0 - (w * x).cos()) / 2.0;
                        g += hill.height_m * w * (w * x).sin() / 2.0;
                    }
                }
                (z, g)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grade_is_the_derivative_of_elevation() {
        let models = [
            Elevation::Grades {
                z0: 1.0,
                pieces: vec![(0.0, 100.0, 0.0), (100.0, 300.0, 0.05), (300.0, 500.0, 0.0)],
            },
            Elevation::Profile(vec![[0.0, 0.0], [200.0, 4.0], [500.0, -2.0]]),
            Elevation::Expression {
                z0: 0.0,
                length_m: 500.0,
                harmonics: vec![Harmonic {
                    amplitude_m: 4.0,
                    cycles: 1.0,
                    phase_rad: 0.3,
                }],
                hills: vec![Hill {
                    start_m: 30.0,
                    length_m: 400.0,
                    height_m: 6.0,
                }],
            },
        ];
        for m in &models {
            for k in 1..499 {
                let s = k as f64 + 0.5;
                let (z0, _) = m.at(s - 0.25);
                let (z1, _) = m.at(s + 0.25);
                let (_, g) = m.at(s);
                assert!(((z1 - z0) / 0.5 - g).abs() < 1e-4, "{m:?} at {s}");
            }
        }
        // The ramp climbs 10 m in 200 m.
        assert!((models[0].at(500.0).0 - 11.0).abs() < 1e-12);
        assert!((models[0].at(200.0).0 - 6.0).abs() < 1e-12);
        // The hill's steepest grade is pi h / L.
        let hill_only = Elevation::Expression {
            z0: 0.0,
            length_m: 1.0,
            harmonics: vec![],
            hills: vec![Hill {
                start_m: 0.0,
                length_m: 400.0,
                height_m: 6.0,
            }],
        };
        assert!((hill_only.at(100.0).1 - std::f64::consts::PI * 6.0 / 400.0).abs() < 1e-12);
    }
}
