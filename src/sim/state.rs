//! The integrated plant state: engine speed, pose, distance, fuel and the energy ledgers.
//!
//! Hull speed and yaw rate are not states: the HMPT500-3 fixes the sprocket speeds as
//! `G(e) w_E` and the Merritt kinematics fix the hull's motion from the sprockets, so engine
//! speed is the one dynamic degree of freedom besides the pose. The controller's strokes are
//! held in [`crate::vehicle::transmission::ratio_control::ControllerState`].

/// Indices into the state vector.
pub mod idx {
    /// Engine speed, rad/s.
    pub const ENGINE: usize = 0;
    /// East, m.
    pub const X: usize = 1;
    /// North, m.
    pub const Y: usize = 2;
    /// Heading, rad.
    pub const HEADING: usize = 3;
    /// Distance travelled along the hull axis, m.
    pub const DISTANCE: usize = 4;
    /// Fuel burnt, kg.
    pub const FUEL: usize = 5;
    /// Fuel energy (mass x heating value), J.
    pub const E_FUEL: usize = 6;
    /// Indicated work, J.
    pub const E_INDICATED: usize = 7;
    /// Engine friction work, J.
    pub const E_FRICTION: usize = 8;
    /// Fan and accessory work, J.
    pub const E_AUX: usize = 9;
    /// Transmission and final-drive losses, J.
    pub const E_TRANSMISSION: usize = 10;
    /// Rolling resistance work, J.
    pub const E_ROLLING: usize = 11;
    /// Grade work (potential energy gained), J.
    pub const E_GRADE: usize = 12;
    /// Aerodynamic drag work, J.
    pub const E_AERO: usize = 13;
    /// Work of the shifted centre's longitudinal drag, J.
    pub const E_CENTRIFUGAL: usize = 14;
    /// Work against the Merritt turning moment, J.
    pub const E_STEER: usize = 15;
    /// Track slip work of the effective tread, J.
    pub const E_SLIP: usize = 16;
    /// Service brake work, J.
    pub const E_BRAKE: usize = 17;
}

/// Length of the state vector.
pub const N_STATES: usize = 18;

/// The state integrated by Adams-Bashforth, plus the loss torque carried between steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantState {
    /// Time, s.
    pub t: f64,
    /// The state vector (see [`idx`]).
    pub y: [f64; N_STATES],
    /// Transmission loss torque at the input from the last evaluation, N·m (the first guess of
    /// the next step's fixed-point pass).
    pub loss_torque_nm: f64,
}

impl PlantState {
    /// At rest at the origin heading east with the engine at `engine_radps`.
    pub fn at_rest(engine_radps: f64) -> Self {
        let mut y = [0.0; N_STATES];
        y[idx::ENGINE] = engine_radps;
        Self {
            t: 0.0,
            y,
            loss_torque_nm: 0.0,
        }
    }
}
