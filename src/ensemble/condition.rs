//! Conditioning an ensemble on Table 1's speed columns: keep only the samples on which the
//! quasi-dynamic method's average speeds, without and with steering, match the paper's within
//! a stated tolerance at every target Table 1 has. This is rejection sampling, the simplest
//! approximate-Bayesian computation (Beaumont, Zhang and Balding, *Genetics* 162, 2002): the
//! kept samples are draws from the bands given that the course and vehicle reproduce the
//! measured speeds; the fuel columns stay predictions. The samples file keeps every sample, so
//! the condition is applied when the report is made and a merge can apply another.

use serde::Serialize;

use super::evaluate::SampleResult;
use crate::quasi::paper::row_for;

/// The columns the condition reads, as the report names them.
pub const COLUMNS: [&str; 2] = ["no_steer.avg_speed_kph", "steer.avg_speed_kph"];

/// What the report says about a conditioned ensemble.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Conditioning {
    /// Largest relative error allowed at any target and column, %.
    pub tolerance_pct: f64,
    /// The Table 1 columns matched (quasi method, standing start).
    pub columns: [&'static str; 2],
    /// The targets matched, km/h (the run's targets that Table 1 has).
    pub targets_kph: Vec<f64>,
    /// Samples kept.
    pub accepted: usize,
    /// Samples the quasi method ran on (the others cannot be judged).
    pub judged: usize,
    /// The sample closest to the paper's speeds and its largest error, %.
    pub closest_index: Option<usize>,
    /// Largest relative speed error of the closest sample, %.
    pub closest_max_error_pct: Option<f64>,
    /// Per target, the smallest and the largest W/O-steer speed error over the judged samples,
    /// % (positive: faster than the paper).
    pub no_steer_error_range_pct: Vec<[f64; 2]>,
    /// The same for the with-steer speed, %.
    pub steer_error_range_pct: Vec<[f64; 2]>,
}

/// Why a condition cannot be applied.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConditionError {
    /// The tolerance is not a positive finite number.
    #[error("--condition-speeds {0}: expected a tolerance in percent above 0")]
    BadTolerance(f64),
    /// No target of the run is one of Table 1's.
    #[error(
        "--condition-speeds: none of the targets ({0}) is a Table 1 target (15, 20, ..., 50 km/h)"
    )]
    NoTable1Target(String),
}

/// The W/O-steer and with-steer speed errors of sample `r` at the targets `k` of `targets_kph`
/// (indices into its results), %, or `None` if the quasi method did not run on it.
fn errors(r: &SampleResult, targets_kph: &[f64], k: &[usize]) -> Option<Vec<[f64; 2]>> {
    if r.error.is_some() || r.targets.len() != targets_kph.len() {
        return None;
    }
    Some(
        k.iter()
            .map(|&i| {
                let p = row_for(targets_kph[i]).expect("k holds Table 1 targets only");
                let t = &r.targets[i];
                [
                    100.0 * (t.no_steer_speed_kph / p.no_steer.avg_speed_kph - 1.0),
                    100.0 * (t.steer_speed_kph / p.steer.avg_speed_kph - 1.0),
                ]
            })
            .collect(),
    )
}

/// The samples of `results` that meet the speed columns within `tolerance_pct` at the
/// targets of `targets_kph` Table 1 has, and the report of the condition.
pub fn condition(
    results: &[SampleResult],
    targets_kph: &[f64],
    tolerance_pct: f64,
) -> Result<(Vec<SampleResult>, Conditioning), ConditionError> {
    if !(tolerance_pct.is_finite() && tolerance_pct > 0.0) {
        return Err(ConditionError::BadTolerance(tolerance_pct));
    }
    let k: Vec<usize> = (0..targets_kph.len())
        .filter(|&i| row_for(targets_kph[i]).is_some())
        .collect();
    if k.is_empty() {
        let list: Vec<String> = targets_kph.iter().map(|t| t.to_string()).collect();
        return Err(ConditionError::NoTable1Target(list.join(", ")));
    }
    let mut kept = Vec::new();
    let mut judged = 0;
    let mut closest: Option<(usize, f64)> = None;
    let mut ranges = vec![[[f64::INFINITY, f64::NEG_INFINITY]; 2]; k.len()];
    for r in results {
        let Some(e) = errors(r, targets_kph, &k) else {
            continue;
        };
        judged += 1;
        let worst = e
            .iter()
            .flat_map(|x| x.iter().map(|v| v.abs()))
            .fold(0.0, f64::max);
        for (range, x) in ranges.iter_mut().zip(&e) {
            for c in 0..2 {
                range[c][0] = range[c][0].min(x[c]);
                range[c][1] = range[c][1].max(x[c]);
            }
        }
        if closest.is_none_or(|(_, w)| worst < w) {
            closest = Some((r.index, worst));
        }
        if worst <= tolerance_pct {
            kept.push(r.clone());
        }
    }
    let report = Conditioning {
        tolerance_pct,
        columns: COLUMNS,
        targets_kph: k.iter().map(|&i| targets_kph[i]).collect(),
        accepted: kept.len(),
        judged,
        closest_index: closest.map(|c| c.0),
        closest_max_error_pct: closest.map(|c| c.1),
        no_steer_error_range_pct: ranges.iter().map(|r| r[0]).collect(),
        steer_error_range_pct: ranges.iter().map(|r| r[1]).collect(),
    };
    Ok((kept, report))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ensemble::evaluate::TargetResult;

    /// A sample whose speeds are the paper's at 15 and 50 km/h times `1 + f`.
    fn sample(index: usize, f: f64) -> SampleResult {
        let at = |t: f64| {
            let p = row_for(t).unwrap();
            TargetResult {
                no_steer_speed_kph: p.no_steer.avg_speed_kph * (1.0 + f),
                no_steer_fuel_l_per_100km: 200.0,
                steer_speed_kph: p.steer.avg_speed_kph * (1.0 + f),
                steer_fuel_l_per_100km: 210.0,
                steer_delta_pct: 5.0,
            }
        };
        SampleResult {
            index,
            values: vec![],
            targets: vec![at(15.0), at(50.0)],
            error: None,
            dynamic: vec![],
            dynamic_error: None,
            wall_s: 0.0,
        }
    }

    #[test]
    fn keeps_the_samples_within_the_tolerance_and_names_the_closest() {
        let mut failed = sample(3, 0.0);
        failed.error = Some("cannot run".into());
        let results = [sample(0, 0.03), sample(1, -0.01), sample(2, 0.025), failed];
        let (kept, c) = condition(&results, &[15.0, 50.0], 2.0).unwrap();
        assert_eq!(kept.iter().map(|r| r.index).collect::<Vec<_>>(), [1]);
        assert_eq!((c.accepted, c.judged), (1, 3));
        assert_eq!(c.closest_index, Some(1));
        assert!((c.closest_max_error_pct.unwrap() - 1.0).abs() < 1e-9);
        for r in c
            .no_steer_error_range_pct
            .iter()
            .chain(&c.steer_error_range_pct)
        {
            assert!(
                (r[0] + 1.0).abs() < 1e-9 && (r[1] - 3.0).abs() < 1e-9,
                "{r:?}"
            );
        }
        // a looser tolerance keeps more; none is judged on a target Table 1 does not have
        assert_eq!(condition(&results, &[15.0, 50.0], 3.5).unwrap().0.len(), 3);
    }

    #[test]
    fn a_bad_tolerance_or_no_table1_target_is_an_error() {
        let r = [sample(0, 0.0)];
        for tol in [0.0, -1.0, f64::NAN] {
            assert!(matches!(
                condition(&r, &[15.0, 50.0], tol),
                Err(ConditionError::BadTolerance(_))
            ));
        }
        let e = condition(&r, &[17.0, 52.0], 2.0).unwrap_err().to_string();
        assert!(e.contains("17, 52"), "{e}");
    }
}
