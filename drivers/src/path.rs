//! The course as a driver previews it.
//!
//! A course implements [`PathPreview`]; drivers use it to find where they are (station, offset,
//! heading error) and what comes next (curvature and grade ahead). Stations are arc length along
//! the centreline in metres from the start; on a closed loop they wrap modulo the length.

/// One point of the centreline.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PathPoint {
    /// Station (arc length from the start), m.
    pub station_m: f64,
    /// East, m.
    pub x_m: f64,
    /// North, m.
    pub y_m: f64,
    /// Elevation, m.
    pub z_m: f64,
    /// Tangent heading, rad, counter-clockwise from east.
    pub heading_rad: f64,
    /// Signed curvature, 1/m (positive: the path turns left).
    pub curvature_per_m: f64,
    /// Grade as rise over run (0.01 = 1 %), positive uphill in the driving direction.
    pub grade: f64,
}

/// Where a pose lies relative to the path.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Projection {
    /// Station of the closest centreline point, m.
    pub station_m: f64,
    /// Signed lateral offset of the pose from the centreline, m (positive: left of the path).
    pub lateral_m: f64,
    /// Pose heading minus path heading, rad, wrapped to (-pi, pi].
    pub heading_error_rad: f64,
    /// The centreline point at `station_m`.
    pub point: PathPoint,
}

/// Read access to a course centreline for drivers.
pub trait PathPreview: Sync {
    /// Total length of the centreline, m.
    fn length_m(&self) -> f64;

    /// True for a closed loop (stations wrap), false for a start-to-finish course.
    fn is_closed(&self) -> bool;

    /// The centreline point at `station_m` (wrapped on a loop, clamped to the ends otherwise),
    /// interpolated between the stored samples.
    fn point_at(&self, station_m: f64) -> PathPoint;

    /// The signed curvature at `station_m`, 1/m: the bits of `point_at(station_m)`'s, which a
    /// path may give without interpolating the point's other fields (a driver's curvature
    /// preview needs only this).
    fn curvature_at(&self, station_m: f64) -> f64 {
        self.point_at(station_m).curvature_per_m
    }

    /// East and north at `station_m`, m: the bits of `point_at(station_m)`'s, which a path may
    /// give without interpolating the point's other fields.
    fn position_at(&self, station_m: f64) -> (f64, f64) {
        let p = self.point_at(station_m);
        (p.x_m, p.y_m)
    }

    /// Projects a pose onto the centreline. `hint_station_m` is the station found last time;
    /// with it the search is local and costs constant time, without it the whole path is searched.
    fn project(
        &self,
        x_m: f64,
        y_m: f64,
        heading_rad: f64,
        hint_station_m: Option<f64>,
    ) -> Projection;
}

/// A path together with the projection of one pose, already computed: a runner that projects
/// the vehicle's pose for its own bookkeeping hands this to the driver, and a driver projecting
/// the same pose gets that answer without a second search. Any other query goes to the path.
pub struct ProjectedPath<'a> {
    path: &'a dyn PathPreview,
    pose: (f64, f64, f64),
    projection: Projection,
}

impl<'a> ProjectedPath<'a> {
    /// `path`, with `projection` the projection of the pose `(x_m, y_m, heading_rad)`.
    pub fn new(
        path: &'a dyn PathPreview,
        x_m: f64,
        y_m: f64,
        heading_rad: f64,
        projection: Projection,
    ) -> Self {
        Self {
            path,
            pose: (x_m, y_m, heading_rad),
            projection,
        }
    }
}

impl PathPreview for ProjectedPath<'_> {
    fn length_m(&self) -> f64 {
        self.path.length_m()
    }

    fn is_closed(&self) -> bool {
        self.path.is_closed()
    }

    fn point_at(&self, station_m: f64) -> PathPoint {
        self.path.point_at(station_m)
    }

    fn curvature_at(&self, station_m: f64) -> f64 {
        self.path.curvature_at(station_m)
    }

    fn position_at(&self, station_m: f64) -> (f64, f64) {
        self.path.position_at(station_m)
    }

    /// The stored projection when the pose is the stored one, bit for bit (the hint then only
    /// said where to start the search that was already made); otherwise the path's own.
    fn project(
        &self,
        x_m: f64,
        y_m: f64,
        heading_rad: f64,
        hint_station_m: Option<f64>,
    ) -> Projection {
        let (x, y, h) = self.pose;
        if x.to_bits() == x_m.to_bits()
            && y.to_bits() == y_m.to_bits()
            && h.to_bits() == heading_rad.to_bits()
        {
            self.projection
        } else {
            self.path.project(x_m, y_m, heading_rad, hint_station_m)
        }
    }
}

/// Wraps an angle to (-pi, pi].
#[inline]
pub fn wrap_angle(a: f64) -> f64 {
    // Most angles are in range already; `a % TAU` returns them unchanged, so skip the division
    // (a libm `fmod` call) for them. The result is the same bits either way.
    if a > -std::f64::consts::PI && a <= std::f64::consts::PI {
        return a;
    }
    let two_pi = std::f64::consts::TAU;
    let mut w = a % two_pi;
    if w <= -std::f64::consts::PI {
        w += two_pi;
    } else if w > std::f64::consts::PI {
        w -= two_pi;
    }
    w
}

#[cfg(test)]
mod tests {
    use super::wrap_angle;
    use std::f64::consts::PI;

    #[test]
    fn wrap_angle_lands_in_half_open_interval() {
        for k in -5..=5 {
            let a = 0.3 + k as f64 * 2.0 * PI;
            assert!((wrap_angle(a) - 0.3).abs() < 1e-12);
        }
        assert!((wrap_angle(-PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(PI) - PI).abs() < 1e-12);
    }

    #[test]
    fn the_in_range_shortcut_gives_the_bits_of_the_remainder() {
        let by_remainder = |a: f64| {
            let mut w = a % (2.0 * PI);
            if w <= -PI {
                w += 2.0 * PI;
            } else if w > PI {
                w -= 2.0 * PI;
            }
            w
        };
        for i in -4000..=4000 {
            let a = i as f64 * 1e-3 * PI;
            assert_eq!(wrap_angle(a).to_bits(), by_remainder(a).to_bits(), "{a}");
        }
        for a in [
            PI,
            -PI,
            0.0,
            -0.0,
            f64::MIN_POSITIVE,
            PI.next_up(),
            (-PI).next_down(),
        ] {
            assert_eq!(wrap_angle(a).to_bits(), by_remainder(a).to_bits(), "{a}");
        }
    }
}
