//! The clearance check: no two parts of a loop that are far apart along it come closer than
//! the clearance in plan (the loader has already refused a loop that crosses itself).
//!
//! "Far apart along it" is more than `pi x clearance` of path: on a bend of radius R the two
//! points across a half turn are `2R` apart in plan and `pi R` apart along the path, so nearer
//! than `pi x clearance` along the path two points of any bend of radius at least half the
//! clearance may be closer than the clearance without the course coming back on itself.
//! Samples are binned in a grid of cells one clearance wide, so each sample is compared only
//! with those in its own and the eight neighbouring cells: linear in the length.

use std::collections::HashMap;
use std::f64::consts::PI;

/// Two samples closer than the clearance: `(distance m, station a m, station b m)`.
pub type Violation = (f64, f64, f64);

/// The first pair of samples (in the order found) more than `pi x clearance_m` apart along the
/// loop and less than `clearance_m` apart in plan; `None` if there is none. `x`, `y`, `station`
/// are the loop's samples (the last repeating the first), `length_m` its length.
pub fn violation(
    x: &[f64],
    y: &[f64],
    station: &[f64],
    length_m: f64,
    clearance_m: f64,
) -> Option<Violation> {
    if clearance_m <= 0.0 || x.len() < 2 {
        return None;
    }
    let m = x.len() - 1;
    let key = |v: f64| (v / clearance_m).floor() as i64;
    let mut grid: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    for i in 0..m {
        grid.entry((key(x[i]), key(y[i]))).or_default().push(i);
    }
    let sep_min = PI * clearance_m;
    let mut best: Option<Violation> = None;
    for i in 0..m {
        let (cx, cy) = (key(x[i]), key(y[i]));
        for dx in -1..=1 {
            for dy in -1..=1 {
                let Some(list) = grid.get(&(cx + dx, cy + dy)) else {
                    continue;
                };
                for &j in list {
                    if j <= i {
                        continue;
                    }
                    let along = station[j] - station[i];
                    if along.min(length_m - along) <= sep_min {
                        continue;
                    }
                    let d = (x[i] - x[j]).hypot(y[i] - y[j]);
                    if d < clearance_m && best.is_none_or(|b| d < b.0) {
                        best = Some((d, station[i], station[j]));
                    }
                }
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A stadium loop: two straights `gap` apart joined by half circles of radius gap / 2.
    fn stadium(straight: f64, gap: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>, f64) {
        let r = gap / 2.0;
        let len = 2.0 * straight + 2.0 * PI * r;
        let n = len.ceil() as usize;
        let (mut x, mut y, mut s) = (vec![], vec![], vec![]);
        for i in 0..=n {
            let t = len * i as f64 / n as f64;
            let (px, py) = if t < straight {
                (t, 0.0)
            } else if t < straight + PI * r {
                let a = (t - straight) / r;
                (straight + r * a.sin(), r - r * a.cos())
            } else if t < 2.0 * straight + PI * r {
                (straight - (t - straight - PI * r), gap)
            } else {
                let a = (t - 2.0 * straight - PI * r) / r;
                (-r * a.sin(), r + r * a.cos())
            };
            x.push(px);
            y.push(py);
            s.push(t);
        }
        (x, y, s, len)
    }

    #[test]
    fn the_legs_of_a_stadium_are_its_gap_apart() {
        let (x, y, s, len) = stadium(300.0, 40.0);
        assert!(violation(&x, &y, &s, len, 39.0).is_none());
        let v = violation(&x, &y, &s, len, 41.0).expect("legs 40 m apart");
        assert!((v.0 - 40.0).abs() < 0.5, "{v:?}");
        // Brute force agrees on the least distance beyond pi x clearance along the path.
        let c = 41.0;
        let mut best = f64::INFINITY;
        for i in 0..x.len() - 1 {
            for j in i + 1..x.len() - 1 {
                let a = s[j] - s[i];
                if a.min(len - a) > PI * c {
                    best = best.min((x[i] - x[j]).hypot(y[i] - y[j]));
                }
            }
        }
        assert!((best - v.0).abs() < 1e-9, "{best} {v:?}");
    }
}
