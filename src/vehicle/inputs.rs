//! What acts on the vehicle from outside its state ([`Inputs`]) and which dynamics apply
//! ([`Medium`]); the actuator commands set by name ([`Inputs::set_surface`] and its siblings),
//! with [`UnknownActuator`] for a name the vehicle does not have.

use super::{CONTROL_DIM, Vehicle};
use crate::actuators::{MAX_ROTORS, MAX_SURFACES, MAX_THRUSTERS};
use nalgebra::Vector6;

/// Everything applied to the vehicle from outside the state, held constant over a step or
/// evaluated at stage times (see `crate::scenario`). Fixed-size and `Copy`: building inputs in
/// the hot loop allocates nothing.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Inputs {
    /// External wrench in {b} about o_b: [X, Y, Z, K, M, N] in N and N·m.
    pub wrench_b: Vector6<f64>,
    /// External wrench in NED: force at o_b and moment about o_b, N and N·m (rotated into {b}
    /// inside the derivative).
    pub wrench_n: Vector6<f64>,
    /// Commanded deflection of each control surface, in the vehicle's order, rad (limited to
    /// each surface's range inside the derivative).
    pub surfaces_rad: [f64; MAX_SURFACES],
    /// Command of each thruster, in the vehicle's order, V (limited to ±V_max).
    pub thrusters_v: [f64; MAX_THRUSTERS],
    /// Speed command of each rotor, in the vehicle's order, rad/s (limited to its range).
    pub rotors_rad_s: [f64; MAX_ROTORS],
    /// The medium whose dynamics apply (paper eq. 12: ζ = 1 in air, 0 in water).
    pub medium: Medium,
    /// Time derivatives of the continuous-time controller states (state slots from
    /// [`IDX_CONTROL`](super::IDX_CONTROL)), computed by the controller from the same state:
    /// the solver integrates them with the body.
    pub control_dot: [f64; CONTROL_DIM],
    /// Frozen at the surface while the arms move (the published model's `surface = "hold"`):
    /// the rigid body does not move (ṗ = 0, q̇ = 0, ν̇ = 0); actuator lags and controller
    /// states go on.
    pub frozen: bool,
    /// Whether the rotors act: in air with the arms extended.
    pub rotors_on: bool,
}

impl Inputs {
    /// Sets the commanded deflection of the control surface named `name`, rad (its slot in
    /// [`Inputs::surfaces_rad`]); an unknown name changes nothing and is an
    /// [`UnknownActuator`] listing the vehicle's surfaces.
    ///
    /// The lookup compares strings: in a [`Driver`](crate::scenario::Driver) that runs every
    /// step, find the position once ([`Vehicle::surface_index`],
    /// [`Vehicle::actuator_index`]) and write the slot.
    ///
    /// ```
    /// use acutus::config::load_vehicle;
    /// use acutus::vehicle::Inputs;
    /// use std::path::Path;
    ///
    /// let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/vehicles/acutus/vehicle.toml");
    /// let vehicle = load_vehicle(&path)?;
    /// let mut u = Inputs::default();
    /// u.set_surface(&vehicle, "rudder", 0.2)?;
    /// u.set_thruster_v(&vehicle, "main", 12.0)?;
    /// assert_eq!(u.surfaces_rad[0], 0.2);
    /// assert_eq!(u.thrusters_v[0], 12.0);
    /// let e = u.set_surface(&vehicle, "elevator", 0.1).unwrap_err();
    /// assert!(e.to_string().contains(r#"no control surface named "elevator""#), "{e}");
    /// # Ok::<(), acutus::Error>(())
    /// ```
    pub fn set_surface(
        &mut self,
        vehicle: &Vehicle,
        name: &str,
        delta_rad: f64,
    ) -> Result<(), UnknownActuator> {
        let k = vehicle.actuator_index(ActuatorKind::Surface, name)?;
        self.surfaces_rad[k] = delta_rad;
        Ok(())
    }

    /// Sets the command of the thruster named `name`, V (its slot in [`Inputs::thrusters_v`]);
    /// an unknown name changes nothing and is an [`UnknownActuator`] listing the vehicle's
    /// thrusters.
    pub fn set_thruster_v(
        &mut self,
        vehicle: &Vehicle,
        name: &str,
        command_v: f64,
    ) -> Result<(), UnknownActuator> {
        let k = vehicle.actuator_index(ActuatorKind::Thruster, name)?;
        self.thrusters_v[k] = command_v;
        Ok(())
    }

    /// Sets the speed command of the rotor named `name`, rad/s (its slot in
    /// [`Inputs::rotors_rad_s`]); an unknown name changes nothing and is an
    /// [`UnknownActuator`] listing the vehicle's rotors.
    pub fn set_rotor_rad_s(
        &mut self,
        vehicle: &Vehicle,
        name: &str,
        speed_rad_s: f64,
    ) -> Result<(), UnknownActuator> {
        let k = vehicle.actuator_index(ActuatorKind::Rotor, name)?;
        self.rotors_rad_s[k] = speed_rad_s;
        Ok(())
    }
}

/// The kinds of actuator a vehicle has, each with its slots in [`Inputs`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ActuatorKind {
    /// A control surface ([`Vehicle::surfaces`], [`Inputs::surfaces_rad`]).
    Surface,
    /// A thruster ([`Vehicle::thrusters`], [`Inputs::thrusters_v`]).
    Thruster,
    /// A rotor ([`Vehicle::rotors`], [`Inputs::rotors_rad_s`]).
    Rotor,
}

impl ActuatorKind {
    /// The kind in words, singular and plural (`control surface`, `control surfaces`).
    fn words(self) -> (&'static str, &'static str) {
        match self {
            ActuatorKind::Surface => ("control surface", "control surfaces"),
            ActuatorKind::Thruster => ("thruster", "thrusters"),
            ActuatorKind::Rotor => ("rotor", "rotors"),
        }
    }
}

impl std::fmt::Display for ActuatorKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.words().0)
    }
}

/// An actuator name the vehicle does not have: the vehicle, the kind and name asked for, and
/// the names of that kind it does have, in its order.
///
/// `vehicle "acutus" has no control surface named "elevator"; its control surfaces are
/// "rudder", "flap_left", "flap_right"`
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("vehicle {vehicle:?} has no {kind} named {name:?}; {}", self.options())]
pub struct UnknownActuator {
    vehicle: String,
    kind: ActuatorKind,
    name: String,
    known: Vec<String>,
}

impl UnknownActuator {
    pub(super) fn new(vehicle: &str, kind: ActuatorKind, name: &str, known: Vec<String>) -> Self {
        Self {
            vehicle: vehicle.to_owned(),
            kind,
            name: name.to_owned(),
            known,
        }
    }

    /// The vehicle's name.
    pub fn vehicle(&self) -> &str {
        &self.vehicle
    }

    /// The kind of actuator looked up.
    pub fn kind(&self) -> ActuatorKind {
        self.kind
    }

    /// The name asked for.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The names of that kind the vehicle has, in its order (empty when it has none).
    pub fn known(&self) -> &[String] {
        &self.known
    }

    fn options(&self) -> String {
        let plural = self.kind.words().1;
        if self.known.is_empty() {
            return format!("it has no {plural}");
        }
        let names: Vec<String> = self.known.iter().map(|n| format!("{n:?}")).collect();
        format!("its {plural} are {}", names.join(", "))
    }
}

/// Which dynamics apply.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Medium {
    /// Underwater: M = M_RB + M_A, hydrodynamic damping, buoyancy; thrusters and control
    /// surfaces act, rotors do not.
    #[default]
    Water,
    /// In air: M = M_RB, aerial drag, weight only; rotors act, thrusters and surfaces do not.
    Air,
    /// Partly immersed: the submerged fraction σ of the hull (from the vehicle's immersion
    /// model) scales buoyancy, added mass and damping; actuators act on their own side of the
    /// surface. Needs [`Vehicle::immersion`](super::Vehicle::immersion).
    Blend,
}

impl Medium {
    /// ζ of the paper's eq. (12) for the two pure media: 1 in air, 0 in water (for
    /// [`Medium::Blend`] see [`Vehicle::zeta`](super::Vehicle::zeta)).
    pub fn zeta(self) -> f64 {
        match self {
            Medium::Water | Medium::Blend => 0.0,
            Medium::Air => 1.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuators::{MAX_ROTORS, MAX_SURFACES, MAX_THRUSTERS};

    fn shipped(name: &str) -> Vehicle {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join(format!("data/vehicles/{name}/vehicle.toml"));
        crate::config::load_vehicle(&path).expect("shipped vehicle")
    }

    fn acutus() -> Vehicle {
        shipped("acutus")
    }

    #[test]
    fn actuators_are_found_by_name_at_their_position() {
        let v = acutus();
        for (k, s) in v.surfaces().iter().enumerate() {
            assert_eq!(v.surface_index(s.name()), Some(k));
            assert_eq!(v.surface(s.name()).map(|f| f.name()), Some(s.name()));
        }
        for (k, t) in v.thrusters().iter().enumerate() {
            assert_eq!(v.thruster_index(t.name()), Some(k));
            assert_eq!(v.thruster(t.name()).map(|f| f.name()), Some(t.name()));
        }
        for (k, r) in v.rotors().iter().enumerate() {
            assert_eq!(v.rotor_index(r.name()), Some(k));
            assert_eq!(v.rotor(r.name()).map(|f| f.name()), Some(r.name()));
        }
        assert_eq!(v.surface_index("flap_right"), Some(2));
        assert_eq!(v.thruster_index("main"), Some(0));
        assert_eq!(v.rotor_index("back_left"), Some(2));
        // A name of another kind is not found.
        assert!(v.surface("main").is_none());
        assert!(v.thruster("rudder").is_none());
        assert!(v.rotor("main").is_none());
    }

    #[test]
    fn inputs_are_set_by_name_in_the_named_slot_only() {
        let v = acutus();
        let mut u = Inputs::default();
        u.set_surface(&v, "flap_left", 0.1).unwrap();
        u.set_thruster_v(&v, "main", 12.0).unwrap();
        u.set_rotor_rad_s(&v, "front_right", 500.0).unwrap();
        let mut expected = Inputs::default();
        expected.surfaces_rad[1] = 0.1;
        expected.thrusters_v[0] = 12.0;
        expected.rotors_rad_s[1] = 500.0;
        assert_eq!(u, expected);
        assert_eq!(u.surfaces_rad.len(), MAX_SURFACES);
        assert_eq!(u.thrusters_v.len(), MAX_THRUSTERS);
        assert_eq!(u.rotors_rad_s.len(), MAX_ROTORS);
    }

    #[test]
    fn an_unknown_name_is_an_error_naming_it_and_the_options() {
        let v = acutus();
        let mut u = Inputs::default();
        let e = u.set_surface(&v, "elevator", 0.1).unwrap_err();
        assert_eq!(u, Inputs::default(), "nothing changed");
        assert_eq!(e.vehicle(), "acutus");
        assert_eq!(e.kind(), ActuatorKind::Surface);
        assert_eq!(e.name(), "elevator");
        assert_eq!(e.known(), ["rudder", "flap_left", "flap_right"]);
        assert_eq!(
            e.to_string(),
            r#"vehicle "acutus" has no control surface named "elevator"; its control surfaces are "rudder", "flap_left", "flap_right""#
        );
        let e = u.set_thruster_v(&v, "rudder", 1.0).unwrap_err();
        assert_eq!(
            e.to_string(),
            r#"vehicle "acutus" has no thruster named "rudder"; its thrusters are "main""#
        );
        let e = u.set_rotor_rad_s(&v, "top", 1.0).unwrap_err();
        assert_eq!(e.kind(), ActuatorKind::Rotor);
        assert_eq!(
            e.known(),
            ["front_left", "front_right", "back_left", "back_right"]
        );
        assert_eq!(u, Inputs::default(), "nothing changed");

        let cylinder = shipped("cylinder");
        let e = u.set_rotor_rad_s(&cylinder, "front_left", 1.0).unwrap_err();
        assert!(e.known().is_empty());
        assert_eq!(
            e.to_string(),
            format!(
                "vehicle {:?} has no rotor named \"front_left\"; it has no rotors",
                cylinder.name()
            )
        );
    }
}
