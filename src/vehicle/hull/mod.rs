//! The hull: the planar rigid body on its two tracks, what the ground does to it, and how it
//! turns.
//!
//! The hull is the last link of the chain engine -> transmission -> drivetrain -> hull: the
//! drivetrain hands it the sprocket speeds and track forces; the hull answers with its speed and
//! yaw rate (Merritt kinematics, [`steering`]), the resistances it meets ([`resistance`]) and the
//! turning-resistance moment ([`steering`]), all on the ground under it ([`Ground`]: the grade
//! and one of the vehicle's [`surface`]s).
//!
//! | file | what it holds |
//! |---|---|
//! | `mod.rs` | `[hull]` (mass, yaw inertia, brake, size) and the ground under the vehicle |
//! | `resistance.rs` | rolling, grade and aerodynamic resistance |
//! | `steering.rs` | modified Merritt skid steering: effective tread, turning moment, adhesion |
//! | `surface.rs` | ground surfaces: friction coefficients and rolling-resistance offset |

pub mod resistance;
pub mod steering;
pub mod surface;

use serde::Deserialize;

use resistance::Grade;
use surface::Surface;

/// `[hull]`: the planar body.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HullSpec {
    /// Vehicle mass, kg.
    pub mass_kg: f64,
    /// Yaw inertia about the centre of gravity, kg·m².
    pub yaw_inertia_kgm2: f64,
    /// Largest service-brake torque per sprocket, N·m.
    pub brake_torque_max_nm: f64,
    /// Hull length, m (for drawing).
    pub length_m: f64,
    /// Width over the tracks, m (for drawing).
    pub width_m: f64,
    /// Height, m (for drawing).
    pub height_m: f64,
}

/// The ground under the vehicle at this instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ground {
    /// Grade in the driving direction.
    pub grade: Grade,
    /// Surface.
    pub surface: Surface,
}
