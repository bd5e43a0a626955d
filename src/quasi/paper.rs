//! The source paper's Table 1 (data/paper-table1.toml), the reference of `quasi`, `calibrate`
//! and `compare`.

use serde::{Deserialize, Serialize};

/// The embedded Table 1 file.
pub const TABLE1_TOML: &str = include_str!("../../data/paper-table1.toml");

/// One side (without or with steering) of a Table 1 row.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Side {
    /// Average speed, km/h.
    pub avg_speed_kph: f64,
    /// Fuel economy, L/100 km.
    pub fuel_l_per_100km: f64,
}

/// One row of Table 1.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PaperRow {
    /// Target speed, km/h.
    pub target_kph: f64,
    /// Without steering.
    pub no_steer: Side,
    /// With steering.
    pub steer: Side,
    /// Steering's extra fuel, %.
    pub steer_delta_pct: f64,
}

#[derive(Deserialize)]
struct File {
    rows: Vec<[f64; 6]>,
}

/// Table 1's rows (the embedded file is checked by a test, so this cannot fail at run time).
pub fn table1() -> Vec<PaperRow> {
    let f: File = toml::from_str(TABLE1_TOML).expect("data/paper-table1.toml is valid (tested)");
    f.rows
        .iter()
        .map(|r| PaperRow {
            target_kph: r[0],
            no_steer: Side {
                avg_speed_kph: r[1],
                fuel_l_per_100km: r[2],
            },
            steer: Side {
                avg_speed_kph: r[3],
                fuel_l_per_100km: r[4],
            },
            steer_delta_pct: r[5],
        })
        .collect()
}

/// The Table 1 row for `target_kph`, if the paper has one.
pub fn row_for(target_kph: f64) -> Option<PaperRow> {
    table1()
        .into_iter()
        .find(|r| (r.target_kph - target_kph).abs() < 1e-9)
}

#[cfg(test)]
mod tests {
    #[test]
    fn table1_has_the_papers_eight_rows_and_consistent_deltas() {
        let t = super::table1();
        assert_eq!(t.len(), 8);
        for r in &t {
            // the published delta is the fuel ratio, to the paper's rounding
            let d = 100.0 * (r.steer.fuel_l_per_100km / r.no_steer.fuel_l_per_100km - 1.0);
            assert!((d - r.steer_delta_pct).abs() < 0.06, "{r:?}: {d}");
        }
    }
}
