//! Unit conversions at the edges. Everything inside tracksim is SI.

/// Metres per second in one kilometre per hour.
pub const MPS_PER_KPH: f64 = 1.0 / 3.6;
/// Radians per second in one revolution per minute.
pub const RADPS_PER_RPM: f64 = std::f64::consts::PI / 30.0;
/// Standard gravity, m/s^2.
pub const G: f64 = 9.80665;

/// km/h to m/s.
pub fn kph_to_mps(v_kph: f64) -> f64 {
    v_kph * MPS_PER_KPH
}
/// m/s to km/h.
pub fn mps_to_kph(v_mps: f64) -> f64 {
    v_mps / MPS_PER_KPH
}
/// rpm to rad/s.
pub fn rpm_to_radps(n_rpm: f64) -> f64 {
    n_rpm * RADPS_PER_RPM
}
/// rad/s to rpm.
pub fn radps_to_rpm(w_radps: f64) -> f64 {
    w_radps / RADPS_PER_RPM
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn round_trips() {
        assert!((mps_to_kph(kph_to_mps(61.0)) - 61.0).abs() < 1e-12);
        assert!((radps_to_rpm(rpm_to_radps(2600.0)) - 2600.0).abs() < 1e-9);
        assert!((rpm_to_radps(60.0) - 2.0 * std::f64::consts::PI).abs() < 1e-12);
    }
}
