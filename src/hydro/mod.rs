//! Hydrostatic and hydrodynamic force terms of the hull: added mass M_A with its
//! Coriolis-centripetal matrix C_A(ν), damping D(ν)ν and the restoring wrench g(η).

mod added_mass;
mod damping;
mod restoring;

pub use added_mass::AddedMass;
pub use damping::{Damping, worst_dissipation};
pub use restoring::Restoring;
