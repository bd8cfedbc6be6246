//! Actuators that act on the hull: control surfaces (rudder, flaps; paper eq. 2-9) and
//! thrusters (command in volts; thrust and reaction torque from a table).

mod control_surface;
mod thruster;

pub use control_surface::{ControlSurface, CpArm, SurfaceKind, SurfaceLoads};
pub use thruster::Thruster;

/// Most control surfaces a vehicle may have (inputs are fixed-size arrays: no allocation).
pub const MAX_SURFACES: usize = 8;
/// Most thrusters a vehicle may have.
pub const MAX_THRUSTERS: usize = 4;
