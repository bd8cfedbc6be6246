//! The vehicle: its environment, hull force terms and actuators, and the state derivative
//! ẋ = f(x, inputs) (Fossen 2021, eq. 2.83 and 6.1; paper eq. 1, 10, 11a).
//!
//! This module owns the physics of one vehicle at one instant and nothing of the solver:
//! - [`Hull`] and [`Aerial`] (`hull.rs`): the force terms M, C(ν), D(ν), g(η) in water and in
//!   air, built from the term types of [`crate::rigid_body`] and [`crate::hydro`], and the
//!   hydrodynamic derivatives τ_deriv(ν, δ) in water (`derivatives.rs`);
//! - [`Inputs`] and [`Medium`] (`inputs.rs`): what acts on the vehicle from outside the state,
//!   filled by position or by actuator name ([`Inputs::set_surface`], [`UnknownActuator`]);
//! - `prepared.rs`: the inputs worked out on the vehicle (commands clamped, surface poses), and
//!   `surfaces.rs`: the control surfaces as a set, one at a time or in two-lane pairs;
//! - [`Loads`] (`loads.rs`): every wrench term, for output and tests;
//! - `derivative.rs`: [`Vehicle::derivative`], pure and allocation-free;
//! - [`State`] and the state layout (`state.rs`).
//!
//! It uses the actuator models of [`crate::actuators`] and the rotations of [`crate::math`].
//! Integrating the derivative is [`crate::stepping`]'s job; discrete events (medium switches,
//! arm timers, controllers) are the runner's ([`crate::scenario`]).

mod derivative;
mod derivatives;
mod hull;
mod inputs;
mod loads;
mod prepared;
mod state;
mod surfaces;

pub use hull::{Aerial, Hull, HullDrag, HullError};
pub use inputs::{ActuatorKind, Inputs, Medium, UnknownActuator};
pub use loads::Loads;
pub(crate) use prepared::Prepared;
pub use state::{
    AUX_DIM, CONTROL_DIM, IDX_AUX, IDX_CONTROL, IDX_POS, IDX_QUAT, IDX_RATE, IDX_ROTOR,
    IDX_SURFACE, IDX_VEL, STATE_DIM, State, StateVector, normalize_quaternion,
};
pub(crate) use state::{nu_of, quaternion_of};
pub(crate) use surfaces::SurfaceScratch;

use crate::actuators::{ControlSurface, MAX_SURFACES, MAX_THRUSTERS, Rotor, Thruster};
use crate::hydro::{AddedMass, Damping, Derivatives};
use crate::math::rotation_from_wxyz;

/// Physical constants of the surroundings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Environment {
    /// Gravitational acceleration g, m/s².
    pub gravity_m_s2: f64,
    /// Water density ρ_w, kg/m³. (Air has no density here: the aerial drag and the rotor
    /// curves are SI coefficients and tables that hold it.)
    pub water_density_kg_m3: f64,
}

impl Default for Environment {
    /// g = 9.81 m/s², fresh water 1000 kg/m³ (the Acutus paper's value).
    fn default() -> Self {
        Self {
            gravity_m_s2: 9.81,
            water_density_kg_m3: 1000.0,
        }
    }
}

/// A vehicle: its name, environment, hull and actuators.
#[derive(Debug, Clone)]
pub struct Vehicle {
    name: String,
    environment: Environment,
    hull: Hull,
    surfaces: Vec<ControlSurface>,
    thrusters: Vec<Thruster>,
    aerial: Aerial,
    immersion: Option<crate::hydro::Immersion>,
    derivatives: Option<Derivatives>,
    // Whether a control surface has a servo (its deflection a state): checked once per
    // derivative, so that vehicles without one pay nothing per surface.
    surface_servos: bool,
}

impl Vehicle {
    /// Assembles a vehicle without actuators. In air it is the same rigid body with weight
    /// only and no drag until [`Vehicle::with_aerial`] says otherwise.
    pub fn new(name: impl Into<String>, environment: Environment, hull: Hull) -> Self {
        let rs = hull.restoring().without_buoyancy();
        let air = Hull::new(
            hull.rigid_body().clone(),
            AddedMass::zero(),
            Damping::zero(),
            rs,
        )
        .expect("M_RB alone is positive definite: mass > 0 and inertia SPD");
        Self {
            name: name.into(),
            environment,
            hull,
            surfaces: Vec::new(),
            thrusters: Vec::new(),
            aerial: Aerial::new(air, Vec::new()),
            immersion: None,
            derivatives: None,
            surface_servos: false,
        }
    }

    /// Sets the hydrodynamic derivatives (terms with a deflection factor refer to the control
    /// surfaces by position, [`Vehicle::surfaces`]).
    pub fn with_derivatives(mut self, derivatives: Option<Derivatives>) -> Self {
        self.derivatives = derivatives;
        self
    }

    /// The hydrodynamic derivatives, if the vehicle has any.
    pub fn derivatives(&self) -> Option<&Derivatives> {
        self.derivatives.as_ref()
    }

    /// Sets the partial-immersion model (needed by [`Medium::Blend`]).
    pub fn with_immersion(mut self, immersion: Option<crate::hydro::Immersion>) -> Self {
        self.immersion = immersion;
        self
    }

    /// The partial-immersion model.
    pub fn immersion(&self) -> Option<&crate::hydro::Immersion> {
        self.immersion.as_ref()
    }

    /// The wetted part of the hull at `x` (σ = 1 when no immersion model is configured and the
    /// origin is below the surface, 0 above).
    #[inline]
    pub fn wetted(&self, x: &StateVector) -> crate::hydro::Wetted {
        let r_nb = rotation_from_wxyz(quaternion_of(x));
        match &self.immersion {
            Some(im) => im.wetted(x[2], &r_nb),
            None => crate::hydro::Wetted {
                fraction: if x[2] >= 0.0 { 1.0 } else { 0.0 },
                centroid_m: self.hull.restoring().r_b_m(),
            },
        }
    }

    /// ζ at state `x` under `inputs`: 1 in air, 0 in water, 1 - σ when blending.
    #[inline]
    pub fn zeta(&self, x: &StateVector, inputs: &Inputs) -> f64 {
        match inputs.medium {
            Medium::Blend => 1.0 - self.wetted(x).fraction,
            m => m.zeta(),
        }
    }

    /// Sets the aerial model.
    pub fn with_aerial(mut self, aerial: Aerial) -> Self {
        self.aerial = aerial;
        self
    }

    /// The aerial model.
    pub fn aerial(&self) -> &Aerial {
        &self.aerial
    }

    /// The rotors, in input order.
    pub fn rotors(&self) -> &[Rotor] {
        &self.aerial.rotors
    }

    /// Speed of rotor k, rad/s: the lagged state when it has a motor time constant, else the
    /// limited command.
    #[inline]
    pub fn rotor_speed(&self, k: usize, x: &StateVector, inputs: &Inputs) -> f64 {
        let r = &self.aerial.rotors[k];
        if r.time_constant_s() > 0.0 {
            x[IDX_ROTOR + k]
        } else {
            r.clamp(inputs.rotors_rad_s[k])
        }
    }

    /// Adds control surfaces and thrusters (at most [`MAX_SURFACES`] and [`MAX_THRUSTERS`];
    /// extra entries are a programming error and are dropped with a debug assertion; the config
    /// layer reports them as input errors first).
    pub fn with_actuators(
        mut self,
        mut surfaces: Vec<ControlSurface>,
        mut thrusters: Vec<Thruster>,
    ) -> Self {
        debug_assert!(surfaces.len() <= MAX_SURFACES && thrusters.len() <= MAX_THRUSTERS);
        surfaces.truncate(MAX_SURFACES);
        thrusters.truncate(MAX_THRUSTERS);
        self.surface_servos = surfaces.iter().any(|s| s.servo().is_some());
        self.surfaces = surfaces;
        self.thrusters = thrusters;
        self
    }

    /// Whether any control surface has a servo ([`ControlSurface::servo`]).
    #[inline]
    pub fn has_surface_servos(&self) -> bool {
        self.surface_servos
    }

    /// Index of the state slot holding control surface k's applied deflection, rad (used when
    /// it has a servo).
    #[inline]
    pub fn surface_state_index(k: usize) -> usize {
        IDX_SURFACE + k
    }

    /// The deflection control surface k applies, rad: its servo state held within its limits
    /// when it has a servo, else its limited command.
    #[inline]
    pub fn surface_deflection(&self, k: usize, x: &StateVector, inputs: &Inputs) -> f64 {
        let s = &self.surfaces[k];
        match s.servo() {
            Some(_) => s.clamp(x[Self::surface_state_index(k)]),
            None => s.clamp(inputs.surfaces_rad[k]),
        }
    }

    /// The vehicle's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The environment constants.
    pub fn environment(&self) -> &Environment {
        &self.environment
    }

    /// The hull terms.
    pub fn hull(&self) -> &Hull {
        &self.hull
    }

    /// The control surfaces, in input order.
    pub fn surfaces(&self) -> &[ControlSurface] {
        &self.surfaces
    }

    /// The thrusters, in input order.
    pub fn thrusters(&self) -> &[Thruster] {
        &self.thrusters
    }

    /// Index of the state slot holding thruster k's applied voltage (used when it has a lag).
    #[inline]
    pub fn thruster_state_index(k: usize) -> usize {
        IDX_AUX + k
    }

    /// The voltage thruster k applies: the lagged state when it has a time constant, else the
    /// limited command.
    #[inline]
    pub fn thruster_voltage(&self, k: usize, x: &StateVector, inputs: &Inputs) -> f64 {
        let th = &self.thrusters[k];
        if th.time_constant_s() > 0.0 {
            x[Self::thruster_state_index(k)]
        } else {
            th.clamp(inputs.thrusters_v[k])
        }
    }

    /// The hull terms that apply in `medium`.
    #[inline]
    pub fn hull_in(&self, medium: Medium) -> &Hull {
        match medium {
            Medium::Water | Medium::Blend => &self.hull,
            Medium::Air => &self.aerial.hull,
        }
    }

    /// The control surface named `name` (the first, should a vehicle built in code repeat a
    /// name; vehicle files reject repeated names).
    pub fn surface(&self, name: &str) -> Option<&ControlSurface> {
        self.surfaces.iter().find(|s| s.name() == name)
    }

    /// The position of the control surface named `name` in [`Vehicle::surfaces`]: its slot in
    /// [`Inputs::surfaces_rad`].
    pub fn surface_index(&self, name: &str) -> Option<usize> {
        self.surfaces.iter().position(|s| s.name() == name)
    }

    /// The thruster named `name` (the first, as for [`Vehicle::surface`]).
    pub fn thruster(&self, name: &str) -> Option<&Thruster> {
        self.thrusters.iter().find(|t| t.name() == name)
    }

    /// The position of the thruster named `name` in [`Vehicle::thrusters`]: its slot in
    /// [`Inputs::thrusters_v`].
    pub fn thruster_index(&self, name: &str) -> Option<usize> {
        self.thrusters.iter().position(|t| t.name() == name)
    }

    /// The rotor named `name` (the first, as for [`Vehicle::surface`]).
    pub fn rotor(&self, name: &str) -> Option<&Rotor> {
        self.rotors().iter().find(|r| r.name() == name)
    }

    /// The position of the rotor named `name` in [`Vehicle::rotors`]: its slot in
    /// [`Inputs::rotors_rad_s`].
    pub fn rotor_index(&self, name: &str) -> Option<usize> {
        self.rotors().iter().position(|r| r.name() == name)
    }

    /// The position of the actuator of `kind` named `name`, or an [`UnknownActuator`] that
    /// names the vehicle, the name asked for and the names of that kind the vehicle has. Look
    /// names up once, before the run, and fill [`Inputs`] by position in the loop.
    ///
    /// ```
    /// use acutus::config::load_vehicle;
    /// use acutus::vehicle::ActuatorKind;
    /// use std::path::Path;
    ///
    /// let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/vehicles/acutus/vehicle.toml");
    /// let vehicle = load_vehicle(&path)?;
    /// assert_eq!(vehicle.actuator_index(ActuatorKind::Surface, "flap_right")?, 2);
    /// let e = vehicle.actuator_index(ActuatorKind::Surface, "elevator").unwrap_err();
    /// assert_eq!(e.name(), "elevator");
    /// assert_eq!(e.known(), ["rudder", "flap_left", "flap_right"]);
    /// # Ok::<(), acutus::Error>(())
    /// ```
    pub fn actuator_index(&self, kind: ActuatorKind, name: &str) -> Result<usize, UnknownActuator> {
        let found = match kind {
            ActuatorKind::Surface => self.surface_index(name),
            ActuatorKind::Thruster => self.thruster_index(name),
            ActuatorKind::Rotor => self.rotor_index(name),
        };
        found.ok_or_else(|| {
            let known = match kind {
                ActuatorKind::Surface => {
                    self.surfaces.iter().map(|s| s.name().to_owned()).collect()
                }
                ActuatorKind::Thruster => {
                    self.thrusters.iter().map(|t| t.name().to_owned()).collect()
                }
                ActuatorKind::Rotor => self.rotors().iter().map(|r| r.name().to_owned()).collect(),
            };
            UnknownActuator::new(&self.name, kind, name, known)
        })
    }

    /// Kinetic energy of the body and the entrained fluid, ½ νᵀ M ν, J (Fossen 2021, eq. 6.3).
    pub fn kinetic_energy(&self, x: &StateVector) -> f64 {
        let nu = nu_of(x);
        0.5 * nu.dot(&(self.hull.mass_matrix() * nu))
    }

    /// Kinetic energy in `medium`, ½ νᵀ M ν with that medium's M, J.
    pub fn kinetic_energy_in(&self, x: &StateVector, medium: Medium) -> f64 {
        let nu = nu_of(x);
        0.5 * nu.dot(&(self.hull_in(medium).mass_matrix() * nu))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures;

    #[test]
    fn kinetic_energy_is_half_nu_m_nu_and_a_free_body_keeps_it() {
        // The cylinder in surge at 2 m/s and yaw at 0.5 rad/s: ½ (m + X_u̇) u² + ½ (I_zz + N_ṙ)
        // r², its M being diagonal (fixtures::buoyant_cylinder): X_u̇ = 0.1 ρπr²L, N_ṙ = ρπr²L³/12.
        let v = fixtures::buoyant_cylinder();
        let (m, rho) = (
            fixtures::CYLINDER_MASS_KG,
            Environment::default().water_density_kg_m3,
        );
        let a = rho * std::f64::consts::PI * 0.06f64.powi(2);
        let izz = m * (3.0 * 0.06f64.powi(2) + 1.0) / 12.0;
        let mut x = fixtures::at_rest_at_depth(2.0);
        x[IDX_VEL] = 2.0;
        x[IDX_VEL + 5] = 0.5;
        let expect = 0.5 * (m + 0.1 * a) * 4.0 + 0.5 * (izz + a / 12.0) * 0.25;
        assert!((v.kinetic_energy(&x) - expect).abs() < 1e-12 * expect);
        // In air the entrained water is gone: the rigid body's alone.
        let air = 0.5 * m * 4.0 + 0.5 * izz * 0.25;
        let e_air = v.kinetic_energy_in(&x, Medium::Air);
        assert!((e_air - air).abs() < 1e-12 * air, "{e_air} vs {air}");
        // The torque-free Euler top conserves ½ νᵀ M ν: RK4 at 1 ms over 10 s keeps it to
        // its local error, (h ω)⁵ per step of ~1 rad/s rotation, far below 1e-9 relative.
        let top = fixtures::torque_free_body();
        let mut x = fixtures::at_rest_at_depth(0.0);
        x[IDX_VEL + 3] = 0.3;
        x[IDX_VEL + 4] = 1.0;
        x[IDX_VEL + 5] = 0.1;
        let e0 = top.kinetic_energy(&x);
        let rk4 = crate::integrator::Method::Rk4.tableau();
        let u = Inputs::default();
        for k in 0..10_000 {
            x = rk4.step(k as f64 * 1e-3, 1e-3, &x, |_, xs| top.derivative(xs, &u));
        }
        let drift = (top.kinetic_energy(&x) - e0).abs() / e0;
        assert!(drift < 1e-9, "relative energy drift {drift:e}");
    }

    #[test]
    fn a_vehicle_without_an_aerial_part_falls_freely_in_air() {
        // The default air model is the rigid body with its weight alone: no buoyancy, added
        // mass or drag. At rest in air the cylinder (2 N buoyant in water) accelerates down at
        // g, and in water it rises.
        let v = fixtures::buoyant_cylinder();
        let x = fixtures::at_rest_at_depth(-3.0);
        let air = Inputs {
            medium: Medium::Air,
            ..Inputs::default()
        };
        let g = v.environment().gravity_m_s2;
        let dx = v.derivative(&x, &air);
        assert!(
            (dx[IDX_VEL + 2] - g).abs() < 1e-12,
            "w' = {}",
            dx[IDX_VEL + 2]
        );
        assert!(v.derivative(&x, &Inputs::default())[IDX_VEL + 2] < 0.0);
    }
}
