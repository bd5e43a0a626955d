//! WGS-84 geodetic coordinates to a local east-north-up (ENU) tangent plane and back.
//!
//! Geodetic (latitude phi, longitude lambda, ellipsoidal height h) to Earth-centred Earth-fixed:
//!
//! ```text
//!   N = a / sqrt(1 - e^2 sin^2 phi)
//!   X = (N + h) cos phi cos lambda,  Y = (N + h) cos phi sin lambda,  Z = (N (1 - e^2) + h) sin phi
//! ```
//!
//! then ENU about an origin (phi0, lambda0) by the rotation
//!
//! ```text
//!   e = -sin l0 dX + cos l0 dY
//!   n = -sin p0 cos l0 dX - sin p0 sin l0 dY + cos p0 dZ
//!   u =  cos p0 cos l0 dX + cos p0 sin l0 dY + sin p0 dZ
//! ```
//!
//! (e.g. Hofmann-Wellenhof, Lichtenegger and Wasle, *GNSS*, 2008, sections 10.2 and 10.2.3).
//! The inverse uses the standard fixed-point iteration for latitude. This is exact for any
//! distance; the tangent plane itself departs from the ellipsoid by `d^2 / (2 R)` (8 cm at
//! 1 km), which is why the course takes its elevation from the geodetic height, not from `u`.

/// WGS-84 semi-major axis, m [@wgs84].
pub const WGS84_A_M: f64 = 6_378_137.0;
/// WGS-84 flattening [@wgs84].
pub const WGS84_F: f64 = 1.0 / 298.257_223_563;

/// First eccentricity squared.
fn e2() -> f64 {
    WGS84_F * (2.0 - WGS84_F)
}

/// Iterations of the latitude fixed point in [`ecef_to_geodetic`]: it contracts by about e^2
/// (0.0067) per step, so 8 steps reach 1e-17 rad.
const LATITUDE_ITERATIONS: usize = 8;

/// Geodetic (degrees, degrees, m) to ECEF, m.
pub fn geodetic_to_ecef(lat_deg: f64, lon_deg: f64, h_m: f64) -> [f64; 3] {
    let (p, l) = (lat_deg.to_radians(), lon_deg.to_radians());
    let n = WGS84_A_M / (1.0 - e2() * p.sin().powi(2)).sqrt();
    [
        (n + h_m) * p.cos() * l.cos(),
        (n + h_m) * p.cos() * l.sin(),
        (n * (1.0 - e2()) + h_m) * p.sin(),
    ]
}

/// ECEF, m, to geodetic (degrees, degrees, m).
pub fn ecef_to_geodetic(x: [f64; 3]) -> (f64, f64, f64) {
    let lon = x[1].atan2(x[0]);
    let p = x[0].hypot(x[1]);
    let mut lat = x[2].atan2(p * (1.0 - e2()));
    let mut h = 0.0;
    for _ in 0..LATITUDE_ITERATIONS {
        let n = WGS84_A_M / (1.0 - e2() * lat.sin().powi(2)).sqrt();
        h = p / lat.cos() - n;
        lat = x[2].atan2(p * (1.0 - e2() * n / (n + h)));
    }
    (lat.to_degrees(), lon.to_degrees(), h)
}

/// A local east-north-up frame about an origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalTangentPlane {
    origin_ecef: [f64; 3],
    /// Rows: east, north, up unit vectors in ECEF.
    rot: [[f64; 3]; 3],
}

impl LocalTangentPlane {
    /// The frame about (lat, lon, h).
    pub fn new(lat_deg: f64, lon_deg: f64, h_m: f64) -> Self {
        let (p, l) = (lat_deg.to_radians(), lon_deg.to_radians());
        let (sp, cp, sl, cl) = (p.sin(), p.cos(), l.sin(), l.cos());
        Self {
            origin_ecef: geodetic_to_ecef(lat_deg, lon_deg, h_m),
            rot: [
                [-sl, cl, 0.0],
                [-sp * cl, -sp * sl, cp],
                [cp * cl, cp * sl, sp],
            ],
        }
    }

    /// Geodetic to `[east, north, up]`, m.
    pub fn to_enu(&self, lat_deg: f64, lon_deg: f64, h_m: f64) -> [f64; 3] {
        let x = geodetic_to_ecef(lat_deg, lon_deg, h_m);
        let d = [
            x[0] - self.origin_ecef[0],
            x[1] - self.origin_ecef[1],
            x[2] - self.origin_ecef[2],
        ];
        let r = &self.rot;
        [
            r[0][0] * d[0] + r[0][1] * d[1] + r[0][2] * d[2],
            r[1][0] * d[0] + r[1][1] * d[1] + r[1][2] * d[2],
            r[2][0] * d[0] + r[2][1] * d[1] + r[2][2] * d[2],
        ]
    }

    /// `[east, north, up]`, m, to geodetic (degrees, degrees, m).
    pub fn to_geodetic(&self, enu: [f64; 3]) -> (f64, f64, f64) {
        let r = &self.rot;
        let mut x = self.origin_ecef;
        for (i, xi) in x.iter_mut().enumerate() {
            *xi += r[0][i] * enu[0] + r[1][i] * enu[1] + r[2][i] * enu[2];
        }
        ecef_to_geodetic(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_known_distances() {
        let ltp = LocalTangentPlane::new(39.47, -76.13, 10.0);
        for enu in [
            [0.0, 0.0, 0.0],
            [700.0, -300.0, 5.0],
            [-2000.0, 1500.0, -3.0],
        ] {
            let (la, lo, h) = ltp.to_geodetic(enu);
            let back = ltp.to_enu(la, lo, h);
            for k in 0..3 {
                assert!((back[k] - enu[k]).abs() < 1e-6, "{enu:?} -> {back:?}");
            }
        }
        // One arc-minute of latitude at 39.47 N is the meridian arc M dphi,
        // M = a (1 - e^2) / (1 - e^2 sin^2 phi)^1.5 = 6 361 km here: 1850.4 m.
        let n = ltp.to_enu(39.47 + 1.0 / 60.0, -76.13, 10.0)[1];
        let p = 39.47f64.to_radians();
        let m = WGS84_A_M * (1.0 - e2()) / (1.0 - e2() * p.sin().powi(2)).powf(1.5);
        assert!((n - m * (1.0f64 / 60.0).to_radians()).abs() < 0.05, "{n}");
        // A degree of longitude: N cos phi.
        let e = ltp.to_enu(39.47, -76.13 + 0.01, 10.0)[0];
        let nn = WGS84_A_M / (1.0 - e2() * p.sin().powi(2)).sqrt();
        assert!(
            (e - nn * p.cos() * 0.01f64.to_radians()).abs() < 0.01,
            "{e}"
        );
    }
}
