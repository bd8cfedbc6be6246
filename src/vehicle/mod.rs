//! The vehicle: environment, hull force terms and actuators, with the state
//! derivative ẋ = f(t, x, inputs).

mod state;

pub use state::{
    AUX_DIM, CONTROL_DIM, IDX_AUX, IDX_CONTROL, IDX_POS, IDX_QUAT, IDX_RATE, IDX_ROTOR, IDX_VEL,
    STATE_DIM, State, StateVector, normalize_quaternion,
};
pub(crate) use state::{nu_of, quaternion_of};

use crate::actuators::{
    ControlSurface, MAX_ROTORS, MAX_SURFACES, MAX_THRUSTERS, PairFlow, PlanePair, Rotor,
    SectionFlow, SurfacePose, Thruster,
};
use crate::hydro::{AddedMass, Damping, Restoring};
use crate::integrator::{ButcherTableau, ChainScratch};
use crate::math::{quaternion_derivative, rotation_from_wxyz};
use crate::rigid_body::RigidBody;
use nalgebra::{Cholesky, Matrix3, Matrix6, Vector3, Vector6};

/// Physical constants of the surroundings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Environment {
    /// Gravitational acceleration g, m/s².
    pub gravity_m_s2: f64,
    /// Water density ρ_w, kg/m³.
    pub water_density_kg_m3: f64,
    /// Air density ρ_a, kg/m³.
    pub air_density_kg_m3: f64,
}

impl Default for Environment {
    /// g = 9.81 m/s², fresh water 1000 kg/m³ (the Acutus paper's value), ISA sea-level air
    /// 1.225 kg/m³.
    fn default() -> Self {
        Self {
            gravity_m_s2: 9.81,
            water_density_kg_m3: 1000.0,
            air_density_kg_m3: 1.225,
        }
    }
}

/// The hull: rigid body, added mass, damping and restoring terms, and the total mass matrix
/// M = M_RB + M_A with its inverse factored once at construction.
#[derive(Debug, Clone)]
pub struct Hull {
    rigid_body: RigidBody,
    added_mass: AddedMass,
    damping: Damping,
    restoring: Restoring,
    m: Matrix6<f64>,
    m_inv: Matrix6<f64>,
    // The diagonal of M⁻¹ when that is all there is (CG at the origin, principal axes,
    // uncoupled added mass: the shipped vehicles), for `acceleration`.
    m_inv_diagonal: Option<Vector6<f64>>,
    // C_RB ν + C_A ν in one, when both are on, the CG is at the origin with principal axes
    // and M_A is diagonal (the shipped vehicles underwater): see `Hull::coriolis_wrench`.
    coriolis_diagonal: Option<DiagonalCoriolis>,
}

/// The diagonals of M = M_RB + M_A and of M_A's translation block, for the Coriolis and
/// centripetal wrench of a hull with a diagonal M ([`Hull::coriolis_wrench`]).
#[derive(Debug, Clone, Copy)]
struct DiagonalCoriolis {
    /// Diagonal of M's translation block, m + A_ii, kg.
    m_v: Vector3<f64>,
    /// Diagonal of M's rotation block, I_ii + A_ii, kg·m².
    m_w: Vector3<f64>,
    /// Diagonal of M_A's translation block, kg.
    a_v: Vector3<f64>,
}

/// Why a set of hull terms does not make a hull.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum HullError {
    /// M = M_RB + M_A has no Cholesky factor.
    #[error("the total mass matrix M = M_RB + M_A is not positive definite")]
    MassMatrixNotPositiveDefinite,
}

impl Hull {
    /// Assembles the hull and factors M = M_RB + M_A (Cholesky; the matrix must be symmetric
    /// positive definite).
    pub fn new(
        rigid_body: RigidBody,
        added_mass: AddedMass,
        damping: Damping,
        restoring: Restoring,
    ) -> Result<Self, HullError> {
        let m = rigid_body.m_rb() + added_mass.m_a();
        let m_sym = 0.5 * (m + m.transpose());
        let chol = Cholesky::new(m_sym).ok_or(HullError::MassMatrixNotPositiveDefinite)?;
        let m_inv = chol.inverse();
        let diagonal = m_inv.diagonal();
        let coriolis_diagonal = match (rigid_body.principal_inertia(), added_mass.diagonal()) {
            (Some(i), Some(a)) if rigid_body.coriolis() && added_mass.coriolis() => {
                let m_kg = rigid_body.mass_kg();
                Some(DiagonalCoriolis {
                    m_v: Vector3::new(m_kg + a[0], m_kg + a[1], m_kg + a[2]),
                    m_w: Vector3::new(i[0] + a[3], i[1] + a[4], i[2] + a[5]),
                    a_v: Vector3::new(a[0], a[1], a[2]),
                })
            }
            _ => None,
        };
        Ok(Self {
            coriolis_diagonal,
            rigid_body,
            added_mass,
            damping,
            restoring,
            m: m_sym,
            m_inv,
            m_inv_diagonal: (m_inv == Matrix6::from_diagonal(&diagonal)).then_some(diagonal),
        })
    }

    /// The rigid-body term.
    pub fn rigid_body(&self) -> &RigidBody {
        &self.rigid_body
    }

    /// The added-mass term.
    pub fn added_mass(&self) -> &AddedMass {
        &self.added_mass
    }

    /// The damping term.
    pub fn damping(&self) -> &Damping {
        &self.damping
    }

    /// The restoring term.
    pub fn restoring(&self) -> &Restoring {
        &self.restoring
    }

    /// Total mass matrix M = M_RB + M_A about o_b.
    pub fn mass_matrix(&self) -> &Matrix6<f64> {
        &self.m
    }

    /// M⁻¹, computed once from the Cholesky factor.
    pub fn mass_matrix_inverse(&self) -> &Matrix6<f64> {
        &self.m_inv
    }

    /// The hull's own wrench on the body (everything except τ), N and N·m in {b}:
    ///
    /// ```text
    /// τ_hull = -C_RB(ν)ν - C_A(ν)ν - D(ν)ν - g(η)
    /// ```
    #[inline]
    pub fn wrench(&self, r_nb: &Matrix3<f64>, nu: &Vector6<f64>) -> Vector6<f64> {
        -(self.coriolis_wrench(nu) + self.damping.wrench(nu) + self.restoring.g(r_nb))
    }

    /// The Coriolis and centripetal wrench C_RB(ν)ν + C_A(ν)ν, N and N·m in {b}.
    ///
    /// With the CG at o_b on principal axes (I_b = diag(I)), M_A = diag(A) and both terms on,
    /// a = A_v v and b = A_ω ω give
    ///
    /// ```text
    /// C_RB ν = [ m ω×v ; ω×(I ω) ],  C_A ν = [ -a×ω ; -a×v - b×ω ]      Fossen (2021), (6.43)
    /// sum    = [ ω×(M_v v) ; ω×(M_ω ω) + v×(A_v v) ]
    /// ```
    /// with M_v = m + A_v and M_ω = I + A_ω the diagonals of M: three cross products instead
    /// of five (the same sums, rounded differently). Otherwise the two terms are added as
    /// [`RigidBody::coriolis_wrench`] and [`AddedMass::coriolis_wrench`] give them.
    #[inline]
    pub fn coriolis_wrench(&self, nu: &Vector6<f64>) -> Vector6<f64> {
        match &self.coriolis_diagonal {
            Some(c) => {
                let (v, w) = split(nu);
                let f = w.cross(&c.m_v.component_mul(&v));
                let t = w.cross(&c.m_w.component_mul(&w)) + v.cross(&c.a_v.component_mul(&v));
                Vector6::new(f.x, f.y, f.z, t.x, t.y, t.z)
            }
            None => self.rigid_body.coriolis_wrench(nu) + self.added_mass.coriolis_wrench(nu),
        }
    }

    /// Body acceleration from Fossen's equation of motion,
    ///
    /// ```text
    /// ν̇ = M⁻¹ (τ - C(ν)ν - D(ν)ν - g(η))        Fossen (2021), eq. (7.190); paper eq. (1)
    /// ```
    /// with τ the applied wrench in {b} (N, N·m). Returns [u̇ v̇ ẇ ṗ q̇ ṙ] in m/s², rad/s².
    #[inline]
    pub fn acceleration(
        &self,
        r_nb: &Matrix3<f64>,
        nu: &Vector6<f64>,
        tau: &Vector6<f64>,
    ) -> Vector6<f64> {
        let total = tau + self.wrench(r_nb, nu);
        match &self.m_inv_diagonal {
            // The off-diagonal terms of the full product are zeros: the same sums.
            Some(d) => d.component_mul(&total),
            None => self.m_inv * total,
        }
    }
}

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
    /// [`IDX_CONTROL`]), computed by the controller from the same state: the solver integrates
    /// them with the body.
    pub control_dot: [f64; CONTROL_DIM],
    /// Held at the surface while the arms move (the published model's behaviour): the rigid
    /// body does not move (ṗ = 0, q̇ = 0, ν̇ = 0); actuator lags and controller states go on.
    pub frozen: bool,
    /// Whether the rotors act: in air with the arms extended.
    pub rotors_on: bool,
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
    /// surface. Needs [`Vehicle::immersion`].
    Blend,
}

impl Medium {
    /// ζ of the paper's eq. (12) for the two pure media: 1 in air, 0 in water (for
    /// [`Medium::Blend`] see [`Vehicle::zeta`]).
    pub fn zeta(self) -> f64 {
        match self {
            Medium::Water | Medium::Blend => 0.0,
            Medium::Air => 1.0,
        }
    }
}

/// The vehicle in air (paper eq. 11a): the rigid body (possibly with its own CG and inertia:
/// arms extended), no added mass, aerial body drag in place of hydrodynamic damping, weight
/// without buoyancy, and the rotors.
#[derive(Debug, Clone)]
pub struct Aerial {
    hull: Hull,
    rotors: Vec<Rotor>,
}

impl Aerial {
    /// Aerial model from its hull terms (added mass zero, buoyancy zero) and rotors (at most
    /// [`MAX_ROTORS`]).
    pub fn new(hull: Hull, mut rotors: Vec<Rotor>) -> Self {
        debug_assert!(rotors.len() <= MAX_ROTORS);
        rotors.truncate(MAX_ROTORS);
        Self { hull, rotors }
    }

    /// The hull terms in air.
    pub fn hull(&self) -> &Hull {
        &self.hull
    }

    /// The rotors, in input order.
    pub fn rotors(&self) -> &[Rotor] {
        &self.rotors
    }
}

/// The wrenches acting on the vehicle at one state, term by term ({b}, about o_b, N and N·m).
/// Computed by [`Vehicle::loads`] for output and tests; the derivative sums the same terms.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Loads {
    /// -C_RB(ν)ν - C_A(ν)ν.
    pub coriolis: Vector6<f64>,
    /// -D(ν)ν.
    pub damping: Vector6<f64>,
    /// -g(η).
    pub restoring: Vector6<f64>,
    /// Each control surface's wrench.
    pub surfaces: [Vector6<f64>; MAX_SURFACES],
    /// Each thruster's wrench.
    pub thrusters: [Vector6<f64>; MAX_THRUSTERS],
    /// The external wrench rotated into {b}.
    pub external: Vector6<f64>,
    /// All rotors together, gyroscopic torque included (zero in water).
    pub rotors: Vector6<f64>,
}

impl Loads {
    /// Sum of every term: τ_total on the right of M ν̇ = τ_total.
    pub fn total(&self) -> Vector6<f64> {
        self.coriolis
            + self.damping
            + self.restoring
            + self.external
            + self.surfaces.iter().sum::<Vector6<f64>>()
            + self.thrusters.iter().sum::<Vector6<f64>>()
            + self.rotors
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
    autopilot: Option<crate::control::Autopilot>,
    transition: crate::config::TransitionConfig,
    immersion: Option<crate::hydro::Immersion>,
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
            autopilot: None,
            transition: crate::config::TransitionConfig::default(),
            immersion: None,
        }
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

    /// Sets the arm times, surface behaviour and switch dwell.
    pub fn with_transition(mut self, t: crate::config::TransitionConfig) -> Self {
        self.transition = t;
        self
    }

    /// The arm times, surface behaviour and switch dwell.
    pub fn transition(&self) -> &crate::config::TransitionConfig {
        &self.transition
    }

    /// Sets (or removes) the flight controller.
    pub fn with_autopilot(mut self, autopilot: Option<crate::control::Autopilot>) -> Self {
        self.autopilot = autopilot;
        self
    }

    /// The flight controller, if the vehicle file configures one.
    pub fn autopilot(&self) -> Option<&crate::control::Autopilot> {
        self.autopilot.as_ref()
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
        self.surfaces = surfaces;
        self.thrusters = thrusters;
        self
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

    /// Every wrench term at state `x` with `inputs`.
    pub fn loads(&self, x: &StateVector, inputs: &Inputs) -> Loads {
        let r_nb = rotation_from_wxyz(quaternion_of(x));
        let nu = nu_of(x);
        let hull = self.hull_in(inputs.medium);
        let mut loads = Loads {
            coriolis: -(hull.rigid_body().coriolis_wrench(&nu)
                + hull.added_mass().coriolis_wrench(&nu)),
            damping: -hull.damping().wrench(&nu),
            restoring: -hull.restoring().g(&r_nb),
            external: self.external_wrench(&r_nb, inputs),
            ..Loads::default()
        };
        let (v, w) = split(&nu);
        match inputs.medium {
            Medium::Water => {
                let rho = self.environment.water_density_kg_m3;
                for (k, s) in self.surfaces.iter().enumerate() {
                    loads.surfaces[k] = s.wrench(s.clamp(inputs.surfaces_rad[k]), &v, &w, rho);
                }
                for (k, t) in self.thrusters.iter().enumerate() {
                    loads.thrusters[k] = t.wrench(self.thruster_voltage(k, x, inputs));
                }
            }
            Medium::Air if inputs.rotors_on => {
                let mut p = Prepared::empty();
                p.update_for_one(self, inputs);
                loads.rotors = self.rotor_wrench(x, &p, &w);
            }
            Medium::Air => {}
            Medium::Blend => {
                let mut p = Prepared::empty();
                p.update_for_one(self, inputs);
                let b = self.blend_terms(x, &p);
                loads.coriolis = -b.coriolis;
                loads.damping = -b.damping;
                loads.restoring = -b.restoring;
                loads.surfaces = b.surfaces;
                loads.thrusters = b.thrusters;
                loads.rotors = b.rotors;
            }
        }
        loads
    }

    /// The rotors' wrench in {b}: thrust, drag torque and the gyroscopic torque -ω × Σ h_i.
    #[inline]
    fn rotor_wrench(&self, x: &StateVector, p: &Prepared, omega_b: &Vector3<f64>) -> Vector6<f64> {
        let mut tau = Vector6::zeros();
        let mut h = Vector3::zeros();
        for (k, r) in self.aerial.rotors.iter().enumerate() {
            let w = p.rotor_speed(r, k, x);
            tau += r.wrench(w);
            h += r.angular_momentum(w);
        }
        let g = -omega_b.cross(&h);
        tau + Vector6::new(0.0, 0.0, 0.0, g.x, g.y, g.z)
    }

    #[inline]
    fn external_wrench(&self, r_nb: &Matrix3<f64>, inputs: &Inputs) -> Vector6<f64> {
        external_wrench(r_nb, &inputs.wrench_b, &inputs.wrench_n)
    }

    /// The state derivative ẋ = f(x, inputs): pure, allocation-free.
    ///
    /// ```text
    /// ṗ_n = R_nb(q) v_b                     (Fossen 2021, eq. 2.83)
    /// q̇   = T_q(q) ω_b
    /// ν̇   = M⁻¹ (τ - C(ν)ν - D(ν)ν - g(η))                   paper eq. (1), (11a)
    /// water: τ = Σ τ_surface + Σ τ_thruster + τ_ext               paper eq. (10)
    /// air:   τ = Σ τ_rotor - ω × Σ h_rotor + τ_ext, with the aerial M, C, D, g
    /// V̇_k = (V_cmd,k - V_k) / T_m,k,  ω̇_k = (ω_cmd,k - ω_k) / T_m,k   actuator lags (× 1/T_m)
    /// ẋ_control = the controller's own derivatives (inputs.control_dot)
    /// τ_ext = τ_ext,b + [R_nbᵀ f_ext,n ; R_nbᵀ m_ext,n]
    /// ```
    #[inline]
    pub fn derivative(&self, x: &StateVector, inputs: &Inputs) -> StateVector {
        let mut dx = StateVector::zeros();
        let mut p = Prepared::empty();
        p.update_for_one(self, inputs);
        self.derivative_into(x, &p, STATE_DIM, &mut dx);
        dx
    }

    /// [`Vehicle::derivative`] with prepared inputs, written into the first `live` slots of
    /// `dx`, which must hold zeros in the slots of absent actuator lags (never written) and
    /// may hold anything elsewhere (an earlier stage's derivative: every other slot below
    /// `live` is written at every call). Slots from `live` on are left as they are.
    #[inline]
    fn derivative_into(&self, x: &StateVector, p: &Prepared, live: usize, dx: &mut StateVector) {
        self.derivative_with(x, p, live, dx, &mut SurfaceScratch::default());
    }

    /// [`Vehicle::derivative_into`] with the surfaces' section flows kept in `flows` between
    /// its two passes (whatever it holds: each surface's entry is written before it is read).
    /// The stepping paths give one for all the stages of a step, which spares zeroing it at
    /// every stage.
    #[inline]
    fn derivative_with(
        &self,
        x: &StateVector,
        p: &Prepared,
        live: usize,
        dx: &mut StateVector,
        flows: &mut SurfaceScratch,
    ) {
        let q = quaternion_of(x);
        let r_nb = rotation_from_wxyz(q);
        let nu = nu_of(x);
        let (v_b, omega_b) = split(&nu);
        let mut tau = match p.held_wrench {
            Some(w) => w,
            None => external_wrench(&r_nb, &p.wrench_b, &p.wrench_n),
        };
        match p.medium {
            Medium::Water => {
                let rho = self.environment.water_density_kg_m3;
                if let Some(poses) = &p.surfaces {
                    // Every angle of attack first, then the loads: see
                    // `ControlSurface::section_flow_posed`.
                    let SurfaceScratch { flows, pair_flows } = flows;
                    match &p.pairs {
                        Some(plan) => {
                            // Surface 0 alone when the number is odd, then the pairs.
                            let single = plan.first == 1;
                            let (s0, pose0) = (&self.surfaces[0], &poses[0]);
                            let f0 = if single {
                                s0.section_flow_posed(pose0, &v_b, &omega_b)
                            } else {
                                SectionFlow::default()
                            };
                            let pairs = &plan.pairs[..plan.len];
                            for (pair, flow) in pairs.iter().zip(pair_flows.iter_mut()) {
                                *flow = pair.section_flow(&v_b, &omega_b);
                            }
                            if single {
                                tau += s0.wrench_with_flow(pose0, &f0, &v_b, &omega_b, rho);
                            }
                            let paired = self.surfaces[plan.first..].chunks_exact(2);
                            for ((pair, flow), two) in pairs.iter().zip(&*pair_flows).zip(paired) {
                                let [a, b] = pair.wrenches(flow, (&two[0], &two[1]));
                                tau += a;
                                tau += b;
                            }
                        }
                        None => {
                            for ((s, pose), flow) in
                                self.surfaces.iter().zip(poses).zip(&mut *flows)
                            {
                                *flow = s.section_flow_posed(pose, &v_b, &omega_b);
                            }
                            for ((s, pose), flow) in self.surfaces.iter().zip(poses).zip(&*flows) {
                                tau += s.wrench_with_flow(pose, flow, &v_b, &omega_b, rho);
                            }
                        }
                    }
                }
                if p.held_wrench.is_none() {
                    for (k, t) in self.thrusters.iter().enumerate() {
                        tau += p.thruster_wrench(t, k, x);
                    }
                }
            }
            Medium::Air if p.rotors_on => tau += self.rotor_wrench(x, p, &omega_b),
            Medium::Air => {}
            Medium::Blend => {}
        }
        // Actuator lags run in either medium (a motor spins up whether or not it acts).
        if live > IDX_AUX {
            for (k, t) in self.thrusters.iter().enumerate() {
                if t.time_constant_s() > 0.0 {
                    let i = Self::thruster_state_index(k);
                    dx[i] = (p.thrusters_v[k] - x[i]) * t.inv_time_constant();
                }
            }
            for (k, r) in self.aerial.rotors.iter().enumerate() {
                if r.time_constant_s() > 0.0 {
                    let i = IDX_ROTOR + k;
                    dx[i] = (p.rotors_rad_s[k] - x[i]) * r.inv_time_constant();
                }
            }
        }
        if live > IDX_CONTROL {
            dx.fixed_rows_mut::<CONTROL_DIM>(IDX_CONTROL)
                .copy_from_slice(&p.control_dot);
        }
        if p.frozen {
            // Written, not left: `dx` may hold an earlier stage's derivative.
            dx.fixed_rows_mut::<IDX_AUX>(IDX_POS).fill(0.0);
            return;
        }
        let nu_dot = if p.medium == Medium::Blend {
            let b = self.blend_terms(x, p);
            let total = tau - b.coriolis - b.damping - b.restoring
                + b.surfaces.iter().sum::<Vector6<f64>>()
                + b.thrusters.iter().sum::<Vector6<f64>>()
                + b.rotors;
            let m = self.hull.rigid_body().m_rb() + b.fraction * self.hull.added_mass().m_a();
            match m.cholesky() {
                Some(c) => c.solve(&total),
                None => Vector6::repeat(f64::NAN),
            }
        } else {
            self.hull_in(p.medium).acceleration(&r_nb, &nu, &tau)
        };
        let p_dot = r_nb * v_b;
        let q_dot = quaternion_derivative(q, &omega_b);
        dx.fixed_rows_mut::<3>(IDX_POS).copy_from(&p_dot);
        dx.fixed_rows_mut::<4>(IDX_QUAT).copy_from(&q_dot);
        dx.fixed_rows_mut::<6>(IDX_VEL).copy_from(&nu_dot);
    }

    /// One integrator step of size `h` from `(t, x)`, with `inputs(t_stage, x_stage)` giving the
    /// inputs at each stage; the quaternion is renormalised afterwards. The result is that of
    /// `tableau.step` with [`Vehicle::derivative`]; each surface's pose (sin δ, cos δ, chord,
    /// centre of pressure) is computed once per step while its deflection stays the same from
    /// stage to stage. For inputs held over the whole step, [`Vehicle::step_held`] gives the
    /// same result for less work; a [`Stepper`] also keeps the poses from step to step.
    #[inline]
    pub fn step<F>(
        &self,
        tableau: &ButcherTableau,
        t: f64,
        h: f64,
        x: &StateVector,
        inputs: F,
    ) -> StateVector
    where
        F: FnMut(f64, &StateVector) -> Inputs,
    {
        Stepper::new(self).step(tableau, t, h, x, inputs)
    }

    /// [`Vehicle::step`] with the same `inputs` at every stage (inputs held over the step, the
    /// scenarios' default): the commands are clamped, the surface poses and the wrench of each
    /// thruster without a lag are computed once, and the integrator updates only the state slots
    /// whose derivative can be nonzero (the rigid body, the actuator lags present and not
    /// settled at their commands, the controller slots with a nonzero `control_dot`). The
    /// result equals `self.step(tableau, t, h, x, |_, _| *inputs)` (the unused slots are
    /// carried over unchanged, where the full update adds zeros). A [`Stepper`] does the same
    /// and keeps what it prepared for the next step while the inputs do not change.
    #[inline]
    pub fn step_held(
        &self,
        tableau: &ButcherTableau,
        t: f64,
        h: f64,
        x: &StateVector,
        inputs: &Inputs,
    ) -> StateVector {
        let mut p = Prepared::empty();
        p.update(self, inputs);
        // The rule slot by slot, for as far as the search goes: no `Live` to build.
        let live = carried_from(self.live_slots(&p), x, |j| self.carry(&p, j));
        let scratch = &mut (ChainScratch::zeros(), SurfaceScratch::default());
        self.step_prepared(tableau, t, h, x, (&p, live), scratch)
    }

    /// One step with prepared held inputs, updating the first `live` state slots, with the
    /// integrator's working vectors and the surfaces' section flows in `scratch` (whatever
    /// they hold: the live slots' derivative reads the live slots alone, and each flow is
    /// written before it is read).
    #[inline(always)]
    fn step_prepared(
        &self,
        tableau: &ButcherTableau,
        t: f64,
        h: f64,
        x: &StateVector,
        (p, live): (&Prepared, usize),
        (scratch, flows): &mut (ChainScratch<STATE_DIM>, SurfaceScratch),
    ) -> StateVector {
        let mut next = *x;
        let f = |_, xs: &StateVector, dx: &mut StateVector| {
            self.derivative_with(xs, p, live, dx, flows)
        };
        if live == IDX_AUX {
            // The rigid body alone (underwater with the rotors stopped, the usual case): a
            // constant prefix, so that the stage sums compile to straight-line code.
            tableau.step_prefix_into_with(t, h, x, IDX_AUX, f, &mut next, scratch);
        } else {
            tableau.step_prefix_into_with(t, h, x, live, f, &mut next, scratch);
        }
        normalize_quaternion(&mut next);
        next
    }

    /// One past the last state slot whose derivative can be nonzero with inputs `p`.
    #[inline]
    fn live_slots(&self, p: &Prepared) -> usize {
        let mut n = IDX_AUX;
        for (k, t) in self.thrusters.iter().enumerate() {
            if t.time_constant_s() > 0.0 {
                n = n.max(Self::thruster_state_index(k) + 1);
            }
        }
        for (k, r) in self.aerial.rotors.iter().enumerate() {
            if r.time_constant_s() > 0.0 {
                n = n.max(IDX_ROTOR + k + 1);
            }
        }
        // NaN counts as nonzero: it must reach the state.
        if let Some(j) = p.control_dot.iter().rposition(|&d| d != 0.0) {
            n = n.max(IDX_CONTROL + j + 1);
        }
        n
    }

    /// The live slots with inputs `p` ([`Vehicle::live_slots`]) and the rule by which each
    /// actuator-lag slot at their end is carried over instead of stepped ([`Vehicle::carry`]).
    #[inline]
    fn live(&self, p: &Prepared) -> Live {
        Live {
            slots: self.live_slots(p),
            carry: std::array::from_fn(|j| self.carry(p, j)),
            last: None,
        }
    }

    /// When the step with inputs `p` can leave actuator-lag slot `IDX_AUX + j` as it is.
    ///
    /// A lag state equal to its clamped command, bit for bit, finite and not −0, has the
    /// derivative (u - x)/T = +0 at every stage, so every stage state and the result hold the
    /// same value (x + c·(+0) = x for any c when x is not −0); a slot without a lag has +0
    /// in the stage slot throughout. Either can be left out when nothing live reads it: a
    /// thruster's state is read by its wrench in water and at the surface, a rotor's by the
    /// rotor wrench when the rotors act. Underwater with the rotors stopped (the usual case)
    /// this leaves the rigid body alone: 13 slots instead of 21 for the reference vehicle.
    #[inline]
    fn carry(&self, p: &Prepared, j: usize) -> Carry {
        let i = IDX_AUX + j;
        let (lag, command, read) = if i >= IDX_ROTOR {
            match self.aerial.rotors.get(i - IDX_ROTOR) {
                Some(r) => (
                    r.time_constant_s() > 0.0,
                    p.rotors_rad_s[i - IDX_ROTOR],
                    p.rotors_on,
                ),
                None => (false, 0.0, false),
            }
        } else {
            match self.thrusters.get(j) {
                Some(t) => (t.time_constant_s() > 0.0, p.thrusters_v[j], p.wet),
                None => (false, 0.0, false),
            }
        };
        match (lag, read) {
            (false, _) => Carry::Held,
            (true, false) if held(command) => Carry::At(command.to_bits()),
            _ => Carry::Never,
        }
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

/// The terms of the partly immersed vehicle ([`Medium::Blend`]), each on the left of
/// `M(σ) ν̇ + C ν + D ν + g = τ` except the actuators (on the right).
struct BlendTerms {
    fraction: f64,
    coriolis: Vector6<f64>,
    damping: Vector6<f64>,
    restoring: Vector6<f64>,
    surfaces: [Vector6<f64>; MAX_SURFACES],
    thrusters: [Vector6<f64>; MAX_THRUSTERS],
    rotors: Vector6<f64>,
}

impl Vehicle {
    /// Partial immersion (Medium::Blend), with σ the submerged fraction and r_c the wetted
    /// centroid:
    ///
    /// ```text
    /// M(σ) = M_RB + σ M_A,   C ν = C_RB ν + σ C_A ν,   D ν = σ D_water ν + (1 - σ) D_air ν
    /// g = -[(W - σB) d ; (W r_g - σ B r_c) × d],   d = R_nbᵀ e_z
    /// ```
    /// Thrusters and surfaces act when their own point is below the surface, rotors (with the
    /// arms out) when theirs is above it.
    fn blend_terms(&self, x: &StateVector, p: &Prepared) -> BlendTerms {
        let r_nb = rotation_from_wxyz(quaternion_of(x));
        let nu = nu_of(x);
        let (v, w) = split(&nu);
        let wet = self.wetted(x);
        let s = wet.fraction;
        let hull = &self.hull;
        let rs = hull.restoring();
        let d = crate::math::down_in_body(&r_nb);
        let net = rs.weight_n() - s * rs.buoyancy_n();
        let arm = rs.weight_n() * rs.r_g_m() - s * rs.buoyancy_n() * wet.centroid_m;
        let f = net * d;
        let m = arm.cross(&d);
        let depth = |p: &Vector3<f64>| x[2] + d.dot(p);
        let mut terms = BlendTerms {
            fraction: s,
            coriolis: hull.rigid_body().coriolis_wrench(&nu)
                + s * hull.added_mass().coriolis_wrench(&nu),
            damping: s * hull.damping().wrench(&nu)
                + (1.0 - s) * self.aerial.hull.damping().wrench(&nu),
            restoring: Vector6::new(-f.x, -f.y, -f.z, -m.x, -m.y, -m.z),
            surfaces: [Vector6::zeros(); MAX_SURFACES],
            thrusters: [Vector6::zeros(); MAX_THRUSTERS],
            rotors: Vector6::zeros(),
        };
        let rho = self.environment.water_density_kg_m3;
        if let Some(poses) = &p.surfaces {
            for (k, sf) in self.surfaces.iter().enumerate() {
                if depth(&sf.r_cp_m()) > 0.0 {
                    terms.surfaces[k] = sf.wrench_posed(&poses[k], &v, &w, rho);
                }
            }
        }
        for (k, t) in self.thrusters.iter().enumerate() {
            if depth(&t.r_m()) > 0.0 {
                terms.thrusters[k] = p.thruster_wrench(t, k, x);
            }
        }
        if p.rotors_on {
            let mut h = Vector3::zeros();
            for (k, r) in self.aerial.rotors.iter().enumerate() {
                let speed = p.rotor_speed(r, k, x);
                h += r.angular_momentum(speed);
                if depth(&r.r_m()) < 0.0 {
                    terms.rotors += r.wrench(speed);
                }
            }
            let g = -w.cross(&h);
            terms.rotors += Vector6::new(0.0, 0.0, 0.0, g.x, g.y, g.z);
        }
        terms
    }
}

/// Steps one vehicle from step to step, keeping what its inputs alone determine (the clamped
/// commands, the surface poses with their sin δ and cos δ, the wrench of each thruster without
/// a lag, the state slots that can change) while the inputs stay the same. The runner keeps
/// one per run: scenario inputs change at breakpoints, not at every step, so most steps
/// prepare nothing. The held step also keeps the integrator's stage slot and stage state, so
/// that it neither zeroes nor copies them at each step, and evaluates the control surfaces
/// that take the in-plane evaluation two at a time in packed arithmetic (the first alone when
/// their number is odd; each lane the one-at-a-time operations in their order).
///
/// Results are those of [`Vehicle::step_held`] and [`Vehicle::step`], bit for bit (where a
/// state is NaN, which NaN may differ: the compiler may order an operation's operands
/// differently in the two, and the operands pick the NaN passed on): held inputs
/// are compared bit for bit with the previous step's, and a surface pose is reused only for a
/// deflection with the same bits. A stepper borrows its vehicle, so it cannot be used with
/// another.
///
/// ```
/// use acutus::integrator::Method;
/// use acutus::vehicle::{Inputs, Stepper};
///
/// let vehicle = acutus::fixtures::buoyant_cylinder();
/// let rk4 = Method::Rk4.tableau();
/// let mut stepper = Stepper::new(&vehicle);
/// let (u, mut x) = (Inputs::default(), acutus::fixtures::cylinder_in_motion());
/// let first = vehicle.step_held(&rk4, 0.0, 0.01, &x, &u);
/// for k in 0..100 {
///     x = stepper.step_held(&rk4, k as f64 * 0.01, 0.01, &x, &u);
///     if k == 0 {
///         assert_eq!(x, first);
///     }
/// }
/// ```
#[derive(Debug, Clone)]
pub struct Stepper<'v> {
    vehicle: &'v Vehicle,
    prepared: Prepared,
    // The held inputs `prepared` and `live` were made from (None: nothing prepared, or the
    // last step went through the per-stage path).
    held: Option<Inputs>,
    live: Live,
    // The integrator's stage slot and stage state, and the surfaces' section flows, kept
    // from step to step.
    scratch: (ChainScratch<STATE_DIM>, SurfaceScratch),
}

impl<'v> Stepper<'v> {
    /// A stepper for `vehicle`, with nothing prepared yet.
    pub fn new(vehicle: &'v Vehicle) -> Self {
        Self {
            vehicle,
            prepared: Prepared::empty(),
            held: None,
            live: Live::all(),
            scratch: (ChainScratch::zeros(), SurfaceScratch::default()),
        }
    }

    /// The vehicle it steps.
    pub fn vehicle(&self) -> &'v Vehicle {
        self.vehicle
    }

    /// [`Vehicle::step_held`], preparing `inputs` only if they differ from the previous held
    /// step's.
    #[inline]
    pub fn step_held(
        &mut self,
        tableau: &ButcherTableau,
        t: f64,
        h: f64,
        x: &StateVector,
        inputs: &Inputs,
    ) -> StateVector {
        let v = self.vehicle;
        if !self
            .held
            .as_ref()
            .is_some_and(|held| same_bits(held, inputs))
        {
            self.prepared.update(v, inputs);
            self.live = v.live(&self.prepared);
            self.held = Some(*inputs);
        }
        let live = self.live.at(x);
        v.step_prepared(tableau, t, h, x, (&self.prepared, live), &mut self.scratch)
    }

    /// [`Vehicle::step`]: the inputs at each stage, the surface poses kept while a deflection
    /// stays the same, from stage to stage and from step to step.
    #[inline]
    pub fn step<F>(
        &mut self,
        tableau: &ButcherTableau,
        t: f64,
        h: f64,
        x: &StateVector,
        mut inputs: F,
    ) -> StateVector
    where
        F: FnMut(f64, &StateVector) -> Inputs,
    {
        let v = self.vehicle;
        self.held = None;
        let (p, flows) = (&mut self.prepared, &mut self.scratch.1);
        let mut next = tableau.step_into(t, h, x, |ts, xs, dx| {
            p.update(v, &inputs(ts, xs));
            v.derivative_with(xs, p, STATE_DIM, dx, flows);
        });
        normalize_quaternion(&mut next);
        next
    }
}

/// The number of actuator-lag slots, from [`IDX_AUX`] to [`IDX_CONTROL`].
const LAG_DIM: usize = IDX_CONTROL - IDX_AUX;

/// Whether a state left out of a step keeps its bits: finite and not −0 (x + c·(+0) is x
/// then, for any finite c).
#[inline(always)]
fn held(x: f64) -> bool {
    x.is_finite() && x.to_bits() != (-0.0f64).to_bits()
}

/// When the step can leave an actuator-lag slot as it is ([`Vehicle::live`]).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Carry {
    /// Never: a live term reads it, or it lags toward a command that is not finite or is −0.
    Never,
    /// No lag: its derivative is +0, so it keeps any value [`held`] accepts.
    Held,
    /// A lag nothing live reads, toward a command with these bits: it keeps that value.
    At(u64),
}

/// The live state slots of held inputs ([`Vehicle::live`]): worked out once per change of the
/// inputs, so that a step only compares the lag states at the end with what they must hold,
/// or with what they held at the last search.
#[derive(Debug, Clone, Copy)]
struct Live {
    /// One past the last slot whose derivative can be nonzero ([`Vehicle::live_slots`]).
    slots: usize,
    /// For each actuator-lag slot, when it can be carried over.
    carry: [Carry; LAG_DIM],
    /// The last search's result and what it read: none yet after a change of the inputs.
    last: Option<Search>,
}

/// One search of [`carried_from`] over the lag slots, for [`Live::at`].
#[derive(Debug, Clone, Copy)]
struct Search {
    /// The bits of the lag slots it read, and zeros elsewhere.
    bits: [u64; LAG_DIM],
    /// All ones in the lag slots it read, zeros elsewhere.
    read: [u64; LAG_DIM],
    /// Its result.
    n: usize,
}

impl Live {
    /// Every slot, nothing carried over (nothing prepared yet).
    fn all() -> Self {
        Self {
            slots: STATE_DIM,
            carry: [Carry::Never; LAG_DIM],
            last: None,
        }
    }

    /// `slots` less the lag slots at its end that the step from `x` leaves unchanged
    /// ([`carried_from`]). The search's result depends on the bits of the slots it reads
    /// alone (from `slots - 1` down to the one where it stops): while those stay the same (a
    /// settled lag keeps its bits from step to step), the last result is returned without a
    /// search, after one packed comparison.
    #[inline]
    fn at(&mut self, x: &StateVector) -> usize {
        let slots = self.slots;
        if slots <= IDX_AUX
            || slots > IDX_CONTROL
            || self.carry[slots - 1 - IDX_AUX] == Carry::Never
        {
            // Nothing to search: no lag slot at the end, a live controller slot, or a lag
            // slot that is always stepped.
            return slots;
        }
        let bits: [u64; LAG_DIM] = std::array::from_fn(|j| x[IDX_AUX + j].to_bits());
        if let Some(last) = &self.last {
            let changed =
                (0..LAG_DIM).fold(0, |acc, j| acc | ((bits[j] ^ last.bits[j]) & last.read[j]));
            if changed == 0 {
                return last.n;
            }
        }
        let n = carried_from(slots, x, |j| self.carry[j]);
        // Read: from slots - 1 down to n, and slot n - 1 where it stopped, if it did.
        let lowest = n.saturating_sub(1).max(IDX_AUX);
        let read: [u64; LAG_DIM] = std::array::from_fn(|j| {
            if (lowest..slots).contains(&(IDX_AUX + j)) {
                !0
            } else {
                0
            }
        });
        self.last = Some(Search {
            bits: std::array::from_fn(|j| bits[j] & read[j]),
            read,
            n,
        });
        n
    }
}

impl Carry {
    /// Whether a slot with this rule holding `x` is left unchanged by the step.
    #[inline(always)]
    fn keeps(self, x: f64) -> bool {
        match self {
            Carry::Never => false,
            Carry::Held => held(x),
            Carry::At(bits) => x.to_bits() == bits,
        }
    }
}

/// `slots` (from [`Vehicle::live_slots`]) less the actuator-lag slots at its end that the step
/// from `x` leaves unchanged, with `carry(j)` the rule of slot `IDX_AUX + j`: the step carries
/// them over instead of adding zeros. The search stops at the first slot that must be
/// stepped, and at once for a live controller slot.
#[inline(always)]
fn carried_from(slots: usize, x: &StateVector, carry: impl Fn(usize) -> Carry) -> usize {
    let mut n = slots;
    while n > IDX_AUX && n <= IDX_CONTROL && carry(n - 1 - IDX_AUX).keeps(x[n - 1]) {
        n -= 1;
    }
    n
}

/// The surfaces of a vehicle in packed pairs ([`PlanePair`]): the first `first` (0 or 1, so
/// that the pairs cover the rest) one at a time, then `len` pairs of consecutive surfaces, so
/// that their wrenches are added to τ in the vehicle's order, as one at a time.
#[derive(Debug, Clone, Copy)]
struct PairPlan {
    first: usize,
    len: usize,
    pairs: [PlanePair; MAX_SURFACES / 2],
}

impl PairPlan {
    /// No pairs.
    fn empty() -> Self {
        Self {
            first: 0,
            len: 0,
            pairs: [PlanePair::default(); MAX_SURFACES / 2],
        }
    }

    /// Makes the plan for `v`'s surfaces at `poses` in place; false for fewer than two surfaces
    /// or when one in a pair does not take the in-plane evaluation (the first, alone, may
    /// take either).
    fn make(&mut self, v: &Vehicle, poses: &[SurfacePose; MAX_SURFACES]) -> bool {
        let n = v.surfaces.len();
        if n < 2 {
            return false;
        }
        (self.first, self.len) = (n % 2, n / 2);
        let rho = v.environment.water_density_kg_m3;
        for (j, pair) in self.pairs[..self.len].iter_mut().enumerate() {
            let (a, b) = (self.first + 2 * j, self.first + 2 * j + 1);
            match PlanePair::new(
                (&v.surfaces[a], &poses[a]),
                (&v.surfaces[b], &poses[b]),
                rho,
            ) {
                Some(p) => *pair = p,
                None => return false,
            }
        }
        true
    }
}

/// Where the derivative keeps the surfaces' section flows between its two passes.
#[derive(Debug, Clone, Copy, Default)]
struct SurfaceScratch {
    flows: [SectionFlow; MAX_SURFACES],
    pair_flows: [PairFlow; MAX_SURFACES / 2],
}

/// Whether two inputs are the same bit for bit (so that what was prepared from one is what the
/// other would give: `==` takes 0.0 for −0.0 and never NaN for NaN).
#[inline(always)]
fn same_bits(a: &Inputs, b: &Inputs) -> bool {
    // The differing bits of every pair ORed together, without an early exit: a loop the
    // compiler turns into a few packed XORs and ORs.
    #[inline(always)]
    fn eq(a: &[f64], b: &[f64]) -> bool {
        a.iter()
            .zip(b)
            .fold(0, |acc, (x, y)| acc | (x.to_bits() ^ y.to_bits()))
            == 0
    }
    // Destructured, so that a new field cannot be left out of the comparison.
    let Inputs {
        wrench_b,
        wrench_n,
        surfaces_rad,
        thrusters_v,
        rotors_rad_s,
        medium,
        control_dot,
        frozen,
        rotors_on,
    } = a;
    *medium == b.medium
        && *frozen == b.frozen
        && *rotors_on == b.rotors_on
        && eq(surfaces_rad, &b.surfaces_rad)
        && eq(thrusters_v, &b.thrusters_v)
        && eq(rotors_rad_s, &b.rotors_rad_s)
        && eq(wrench_b.as_slice(), b.wrench_b.as_slice())
        && eq(wrench_n.as_slice(), b.wrench_n.as_slice())
        && eq(control_dot, &b.control_dot)
}

/// The inputs of one derivative with what depends on them alone worked out: the commands
/// clamped to their ranges, each control surface's pose at its deflection
/// ([`ControlSurface::pose`]) and the wrench of each thruster without a lag. Built once per
/// step by [`Vehicle::step_held`], once per change of the held inputs by a [`Stepper`], and
/// once per stage by the per-stage paths (which reuse the surface poses while a deflection
/// stays the same). Values are those the derivative would compute from the raw inputs, bit
/// for bit.
#[derive(Debug, Clone, Copy)]
struct Prepared {
    medium: Medium,
    frozen: bool,
    rotors_on: bool,
    wrench_b: Vector6<f64>,
    wrench_n: Vector6<f64>,
    // Filled when the surfaces and thrusters can act (medium water or blend).
    wet: bool,
    // Some for a vehicle with surfaces once prepared wet: none to fill (1.7 kB) in air or for
    // a vehicle without surfaces.
    surfaces: Option<[SurfacePose; MAX_SURFACES]>,
    // The surfaces in packed pairs, when every one takes the in-plane evaluation (and there
    // are at least two): made from the poses whenever one changes.
    pairs: Option<PairPlan>,
    thruster_wrench: [Vector6<f64>; MAX_THRUSTERS],
    // Underwater (medium water only), the part of τ the state does not change, when there is
    // one: the body-frame external wrench plus every thruster's (none lagged, no NED wrench).
    held_wrench: Option<Vector6<f64>>,
    thrusters_v: [f64; MAX_THRUSTERS],
    rotors_rad_s: [f64; MAX_ROTORS],
    control_dot: [f64; CONTROL_DIM],
}

impl Prepared {
    /// Nothing prepared yet.
    #[inline(always)]
    fn empty() -> Self {
        Self {
            medium: Medium::Water,
            frozen: false,
            rotors_on: false,
            wrench_b: Vector6::zeros(),
            wrench_n: Vector6::zeros(),
            wet: false,
            surfaces: None,
            pairs: None,
            thruster_wrench: [Vector6::zeros(); MAX_THRUSTERS],
            held_wrench: None,
            thrusters_v: [0.0; MAX_THRUSTERS],
            rotors_rad_s: [0.0; MAX_ROTORS],
            control_dot: [0.0; CONTROL_DIM],
        }
    }

    /// Prepares `u` in place, keeping the surface poses already held for a deflection that
    /// has not changed (bit for bit), and making the surfaces' packed pairs ([`PairPlan`])
    /// whenever a pose changes: for the stepping paths, whose derivative runs at every stage.
    #[inline]
    fn update(&mut self, v: &Vehicle, u: &Inputs) {
        self.update_with(v, u, true);
    }

    /// [`Prepared::update`] for one evaluation of the derivative or the loads: without the
    /// surfaces' packed pairs ([`PairPlan`]), which would cost more to make than they save.
    #[inline]
    fn update_for_one(&mut self, v: &Vehicle, u: &Inputs) {
        self.update_with(v, u, false);
    }

    /// [`Prepared::update`], with the pairs made when `pairs` is set.
    #[inline]
    fn update_with(&mut self, v: &Vehicle, u: &Inputs, pairs: bool) {
        let had_poses = self.wet;
        self.medium = u.medium;
        self.frozen = u.frozen;
        self.rotors_on = u.rotors_on;
        self.wrench_b = u.wrench_b;
        self.wrench_n = u.wrench_n;
        self.wet = u.medium != Medium::Air;
        self.control_dot = u.control_dot;
        for (k, t) in v.thrusters.iter().enumerate() {
            self.thrusters_v[k] = t.clamp(u.thrusters_v[k]);
        }
        for (k, r) in v.aerial.rotors.iter().enumerate() {
            self.rotors_rad_s[k] = r.clamp(u.rotors_rad_s[k]);
        }
        if self.wet {
            if !v.surfaces.is_empty() {
                let had_poses = had_poses && self.surfaces.is_some();
                let poses = self
                    .surfaces
                    .get_or_insert_with(|| [SurfacePose::default(); MAX_SURFACES]);
                let mut changed = !had_poses;
                for (k, s) in v.surfaces.iter().enumerate() {
                    let delta = s.clamp(u.surfaces_rad[k]);
                    let pose = &mut poses[k];
                    if !(had_poses && pose.delta_rad().to_bits() == delta.to_bits()) {
                        *pose = s.pose(delta, ControlSurface::sin_cos(delta));
                        changed = true;
                    }
                }
                if !pairs {
                    self.pairs = None;
                } else if changed || self.pairs.is_none() {
                    // Made in place: the plan is 1.3 kB, and returned by value it was copied.
                    let plan = self.pairs.get_or_insert_with(PairPlan::empty);
                    if !plan.make(v, poses) {
                        self.pairs = None;
                    }
                }
            }
            for (k, t) in v.thrusters.iter().enumerate() {
                if t.time_constant_s() <= 0.0 {
                    self.thruster_wrench[k] = t.wrench(self.thrusters_v[k]);
                }
            }
        }
        let held = u.medium == Medium::Water
            && u.wrench_n == Vector6::zeros()
            && v.thrusters.iter().all(|t| t.time_constant_s() <= 0.0);
        self.held_wrench = held.then(|| {
            let thrusters = &self.thruster_wrench[..v.thrusters.len()];
            thrusters.iter().fold(u.wrench_b, |sum, w| sum + w)
        });
    }

    /// Thruster k's wrench: at its lagged voltage (a state) or its clamped command.
    #[inline]
    fn thruster_wrench(&self, t: &Thruster, k: usize, x: &StateVector) -> Vector6<f64> {
        if t.time_constant_s() > 0.0 {
            t.wrench(x[Vehicle::thruster_state_index(k)])
        } else {
            self.thruster_wrench[k]
        }
    }

    /// Rotor k's speed: its lagged state or its clamped command, rad/s.
    #[inline]
    fn rotor_speed(&self, r: &Rotor, k: usize, x: &StateVector) -> f64 {
        if r.time_constant_s() > 0.0 {
            x[IDX_ROTOR + k]
        } else {
            self.rotors_rad_s[k]
        }
    }
}

/// The external wrench in {b}: τ_ext,b + [R_nbᵀ f_ext,n ; R_nbᵀ m_ext,n].
#[inline]
fn external_wrench(
    r_nb: &Matrix3<f64>,
    wrench_b: &Vector6<f64>,
    wrench_n: &Vector6<f64>,
) -> Vector6<f64> {
    // Without a NED wrench (the usual case) the rotated part is zero and adds nothing.
    if *wrench_n == Vector6::zeros() {
        return *wrench_b;
    }
    let r_bn = r_nb.transpose();
    let f_b = r_bn * wrench_n.fixed_rows::<3>(0);
    let m_b = r_bn * wrench_n.fixed_rows::<3>(3);
    wrench_b + Vector6::new(f_b.x, f_b.y, f_b.z, m_b.x, m_b.y, m_b.z)
}

#[inline]
fn split(nu: &Vector6<f64>) -> (Vector3<f64>, Vector3<f64>) {
    (
        Vector3::new(nu[0], nu[1], nu[2]),
        Vector3::new(nu[3], nu[4], nu[5]),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrator::Method;
    use proptest::prelude::*;

    fn acutus() -> Vehicle {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("data/vehicles/acutus/vehicle.toml");
        crate::config::load_vehicle(&path).expect("the shipped vehicle loads")
    }

    /// The shipped vehicle with a first-order lag of 0.15 s on its thruster.
    fn acutus_with_lagged_thruster() -> Vehicle {
        let v = acutus_edited(
            "max_command_v = 16.0",
            "max_command_v = 16.0\ntime_constant_s = 0.15",
        );
        assert_eq!(v.thrusters()[0].time_constant_s(), 0.15);
        v
    }

    /// The shipped vehicle with rotors that follow their commands at once: no lag slots live.
    fn acutus_with_instant_rotors() -> Vehicle {
        let v = acutus_edited("time_constant_s = 0.06", "");
        assert!(
            v.aerial()
                .rotors()
                .iter()
                .all(|r| r.time_constant_s() == 0.0)
        );
        v
    }

    /// The shipped vehicle with `from` replaced by `to` in its TOML.
    fn acutus_edited(from: &str, to: &str) -> Vehicle {
        acutus_text(|t| t.replace(from, to))
    }

    /// The shipped vehicle's text with `edit` applied, built.
    fn acutus_text(edit: impl Fn(String) -> String) -> Vehicle {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("data/vehicles/acutus/vehicle.toml");
        let text = edit(std::fs::read_to_string(&path).expect("the shipped vehicle"));
        let src = crate::config::Source::from_text(&path, text);
        let cfg: crate::config::VehicleConfig = src.parse().expect("parses");
        cfg.build(&src).expect("builds")
    }

    /// Variants of the shipped vehicle for the surfaces' pairs: the two flaps alone (one pair,
    /// no single surface), the right flap without rotational flow (lanes that differ), and
    /// the rudder on an oblique hinge (a single surface off the in-plane evaluation).
    fn pairing_variants() -> Vec<(&'static str, Vehicle)> {
        let without_rudder = acutus_text(|t| {
            let start = t
                .find("[[control_surface]]\nname = \"rudder\"")
                .expect("the rudder");
            let end = start + 1 + t[start + 1..].find("[[control_surface]]").expect("a flap");
            format!("{}{}", &t[..start], &t[end..])
        });
        assert_eq!(without_rudder.surfaces.len(), 2);
        let one_flap_still = acutus_text(|t| {
            let k = t.find("name = \"flap_right\"").expect("the right flap");
            let (head, tail) = t.split_at(k);
            format!(
                "{head}{}",
                tail.replacen("rotational_flow = true", "rotational_flow = false", 1)
            )
        });
        assert!(!one_flap_still.surfaces[2].rotational_flow());
        let oblique_rudder = acutus_edited(
            "hinge_axis = [0.0, 0.0, -1.0]",
            "hinge_axis = [0.2, 0.0, -1.0]",
        );
        vec![
            ("shipped", acutus()),
            ("two flaps", without_rudder),
            ("one flap without rotational flow", one_flap_still),
            ("oblique rudder", oblique_rudder),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]
        #[test]
        fn paired_surfaces_give_the_one_at_a_time_step(
            state in prop::array::uniform13(-1.5f64..1.5),
            deflections in prop::array::uniform3(prop_oneof![Just(0.0), Just(-0.0), -0.8f64..0.8]),
            still in any::<bool>(),
        ) {
            // The stepping paths evaluate the surfaces in packed pairs; Vehicle::derivative one
            // at a time. A step must be the tableau's step of the derivative bit for bit, for
            // every way the vehicle's surfaces pair up, at random states (or a still body:
            // zero flow on every plate).
            let rk4 = Method::Rk4.tableau();
            for (name, v) in pairing_variants() {
                let mut x = StateVector::from_fn(|i, _| if i < 13 && !still { state[i] } else { 0.0 });
                x[2] += 2.0;
                x[3] += 1.0;
                normalize_quaternion(&mut x);
                let mut u = Inputs { thrusters_v: [10.0, 0.0, 0.0, 0.0], ..Inputs::default() };
                let n = v.surfaces.len();
                u.surfaces_rad[..n].copy_from_slice(&deflections[..n]);
                let mut stepper = Stepper::new(&v);
                let paired = stepper.step_held(&rk4, 0.0, 0.01, &x, &u);
                prop_assert!(stepper.prepared.pairs.is_some(), "{}: no pairs", name);
                let fresh = v.step_held(&rk4, 0.0, 0.01, &x, &u);
                let mut single = rk4.step(0.0, 0.01, &x, |_, xs| v.derivative(xs, &u));
                normalize_quaternion(&mut single);
                let bits = |s: &StateVector| s.map(f64::to_bits);
                prop_assert_eq!(bits(&paired), bits(&single), "{}", name);
                prop_assert_eq!(bits(&fresh), bits(&single), "{}", name);
            }
        }
    }

    #[test]
    fn diagonal_mass_inverse_gives_the_full_product() {
        // The shipped vehicle (diagonal M in water and in air) and a hull with the CG off the
        // origin (coupled M): the same accelerations as M⁻¹ times the total wrench, to the bit.
        let offset = Hull::new(
            RigidBody::new(
                5.0,
                Vector3::new(0.02, -0.01, 0.05),
                Matrix3::from_diagonal(&Vector3::new(0.1, 0.3, 0.3)),
                true,
            ),
            AddedMass::zero(),
            Damping::zero(),
            Restoring::new(
                49.0,
                50.0,
                Vector3::new(0.02, -0.01, 0.05),
                Vector3::zeros(),
            ),
        )
        .unwrap();
        let v = acutus();
        assert!(v.hull().m_inv_diagonal.is_some() && v.aerial().hull().m_inv_diagonal.is_some());
        assert!(offset.m_inv_diagonal.is_none());
        let r_nb = rotation_from_wxyz([0.9, 0.1, -0.3, 0.2]);
        let nu = Vector6::new(1.5, -0.2, 0.3, 0.1, -0.4, 0.25);
        let tau = Vector6::new(3.0, 0.5, -1.0, 0.02, 0.3, -0.1);
        for hull in [v.hull(), v.aerial().hull(), &offset] {
            let full = hull.mass_matrix_inverse() * (tau + hull.wrench(&r_nb, &nu));
            assert_eq!(hull.acceleration(&r_nb, &nu, &tau), full);
        }
    }

    #[test]
    fn the_derivative_accelerates_by_the_listed_loads() {
        // ν̇ from the hot loop (two passes over the surfaces, prepared inputs) against
        // M⁻¹ Σ loads from `Vehicle::loads` (each surface evaluated whole): a surface paired
        // with another's flow or pose would break it, since each surface has its own
        // deflection.
        let v = acutus();
        for (i, deflections) in [[0.2, -0.05, -0.05], [-0.4, 0.3, -0.6], [0.0, 0.5, 0.1]]
            .iter()
            .enumerate()
        {
            // A body-frame wrench besides: the hot loop adds it to the thrust once per step.
            let mut u = Inputs {
                thrusters_v: [12.0, 0.0, 0.0, 0.0],
                wrench_b: Vector6::new(1.0, -0.5, 2.0, 0.1, -0.2, 0.05),
                ..Inputs::default()
            };
            u.surfaces_rad[..3].copy_from_slice(deflections);
            let mut x = crate::fixtures::cylinder_in_motion();
            x[2] = 2.0;
            x[7] = 1.2 - 0.5 * i as f64;
            x[8] = 0.3 * i as f64 - 0.2;
            x[12] = 0.4;
            let nu_dot = v.derivative(&x, &u).fixed_rows::<6>(IDX_VEL).into_owned();
            let want = v.hull().mass_matrix_inverse() * v.loads(&x, &u).total();
            assert!(
                (nu_dot - want).amax() <= 1e-12 * want.amax(),
                "{deflections:?}: {nu_dot} vs {want}"
            );
        }
    }

    #[test]
    fn the_live_slots_derivative_depends_on_the_live_slots_alone() {
        // A Stepper keeps its stage state from step to step with a stale tail (the slots past
        // `live_slots`): the derivative's live part must not read it. NaN in every dead slot
        // must leave the live part of the derivative unchanged, in every medium, with and
        // without a lagged thruster and a moving controller slot (and NaN in the kept flows).
        for v in [
            acutus(),
            acutus_with_lagged_thruster(),
            acutus_with_instant_rotors(),
        ] {
            for medium in [Medium::Water, Medium::Air, Medium::Blend] {
                for control in [None, Some(2)] {
                    let mut u = Inputs {
                        medium,
                        rotors_on: true,
                        thrusters_v: [10.0, 0.0, 0.0, 0.0],
                        rotors_rad_s: [500.0, 520.0, 510.0, 505.0, 0.0, 0.0, 0.0, 0.0],
                        ..Inputs::default()
                    };
                    u.surfaces_rad[..3].copy_from_slice(&[0.2, -0.1, 0.05]);
                    if let Some(j) = control {
                        u.control_dot[j] = 0.5;
                    }
                    let mut p = Prepared::empty();
                    p.update(&v, &u);
                    let live = v.live_slots(&p);
                    let mut x = crate::fixtures::cylinder_in_motion();
                    x[2] = if medium == Medium::Blend { 0.0 } else { 2.0 };
                    for i in IDX_AUX..STATE_DIM {
                        x[i] = 300.0 + i as f64;
                    }
                    let mut stale = x;
                    for i in live..STATE_DIM {
                        stale[i] = f64::NAN;
                    }
                    let (mut dx, mut dx_stale) = (StateVector::zeros(), StateVector::zeros());
                    v.derivative_into(&x, &p, live, &mut dx);
                    // The flows kept between the stages of a step may hold anything too.
                    let mut junk = SurfaceScratch {
                        flows: [SectionFlow::nan(); MAX_SURFACES],
                        pair_flows: [PairFlow::nan(); MAX_SURFACES / 2],
                    };
                    v.derivative_with(&stale, &p, live, &mut dx_stale, &mut junk);
                    let bits = |d: &StateVector| d.rows(0, live).map(f64::to_bits);
                    assert_eq!(
                        bits(&dx),
                        bits(&dx_stale),
                        "{medium:?}, control {control:?}"
                    );
                    assert!(dx.rows(0, live).iter().all(|d| d.is_finite()));
                }
            }
        }
    }

    #[test]
    fn a_stepper_searches_again_when_a_lag_state_it_read_changes() {
        // The Stepper reuses its last search of the lag slots while the bits it read stay the
        // same. Held inputs, and between steps a rotor's lag state moved off its command and
        // back (and to −0 and NaN): every step must still equal the fresh step, which
        // searches every time.
        let v = acutus();
        let mut u = Inputs {
            thrusters_v: [12.0, 0.0, 0.0, 0.0],
            ..Inputs::default()
        };
        u.surfaces_rad[..3].copy_from_slice(&[0.2, -0.05, -0.05]);
        u.rotors_rad_s[..4].copy_from_slice(&[300.0, 310.0, 320.0, 330.0]);
        let mut base = crate::fixtures::cylinder_in_motion();
        base[2] = 2.0;
        for k in 0..4 {
            base[IDX_ROTOR + k] = u.rotors_rad_s[k];
        }
        let rk4 = Method::Rk4.tableau();
        let mut stepper = Stepper::new(&v);
        let bits = |s: &StateVector| s.map(|a| if a.is_nan() { u64::MAX } else { a.to_bits() });
        let moves = [
            None,
            None,
            Some((3, 1e-9)),
            Some((3, 1e-9)),
            None,
            Some((0, -0.0)),
        ];
        for (step, m) in moves.iter().chain(&[Some((1, f64::NAN)), None]).enumerate() {
            let mut x = base;
            if let Some((k, off)) = *m {
                x[IDX_ROTOR + k] = if off == 0.0 || off.is_nan() {
                    off
                } else {
                    x[IDX_ROTOR + k] + off
                };
            }
            let held = stepper.step_held(&rk4, 0.0, 0.01, &x, &u);
            let fresh = v.step_held(&rk4, 0.0, 0.01, &x, &u);
            assert_eq!(bits(&held), bits(&fresh), "step {step}");
            // A moved state is stepped toward its command; a settled one is carried over.
            let i = m.map_or(IDX_ROTOR, |(k, _)| IDX_ROTOR + k);
            assert_eq!(held[i] == x[i], m.is_none(), "step {step}");
        }
    }

    proptest! {
        #[test]
        fn the_diagonal_coriolis_wrench_is_the_sum_of_its_two_terms(
            m_kg in 0.5f64..50.0,
            inertia in prop::array::uniform3(0.01f64..5.0),
            added in prop::array::uniform6(0.0f64..30.0),
            nu in prop::array::uniform6(-4.0f64..4.0),
        ) {
            // The fused form against C_RB ν + C_A ν term by term (Fossen 2021, eq. 6.43), and
            // the power it does, νᵀ C(ν) ν, which is zero for any skew-symmetric C.
            let rb = RigidBody::new(m_kg, Vector3::zeros(), Matrix3::from_diagonal(&Vector3::from(inertia)), true);
            let am = AddedMass::new(Matrix6::from_diagonal(&Vector6::from(added)), true);
            let hull = Hull::new(rb.clone(), am.clone(), Damping::zero(), Restoring::new(1.0, 1.0, Vector3::zeros(), Vector3::zeros())).unwrap();
            prop_assert!(hull.coriolis_diagonal.is_some());
            let nu = Vector6::from(nu);
            let fused = hull.coriolis_wrench(&nu);
            let terms = rb.coriolis_wrench(&nu) + am.coriolis_wrench(&nu);
            let scale = 1.0 + terms.norm();
            prop_assert!((fused - terms).norm() <= 1e-13 * scale, "{fused} against {terms}");
            prop_assert!(nu.dot(&fused).abs() <= 1e-12 * scale * nu.norm());
            // With either term off, the other alone.
            let off = RigidBody::new(m_kg, Vector3::zeros(), Matrix3::from_diagonal(&Vector3::from(inertia)), false);
            let hull = Hull::new(off, am.clone(), Damping::zero(), Restoring::new(1.0, 1.0, Vector3::zeros(), Vector3::zeros())).unwrap();
            prop_assert!(hull.coriolis_diagonal.is_none());
            prop_assert_eq!(hull.coriolis_wrench(&nu), am.coriolis_wrench(&nu));
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]
        #[test]
        fn settled_lags_are_carried_over_bit_for_bit(
            lagged_thruster in any::<bool>(),
            medium in prop_oneof![Just(Medium::Water), Just(Medium::Air), Just(Medium::Blend)],
            rotors_on in any::<bool>(),
            commands in prop::array::uniform4(prop_oneof![Just(0.0), Just(-0.0), 0.0f64..700.0]),
            volts in prop_oneof![Just(0.0), Just(-0.0), -16.0f64..16.0],
            pick in prop::array::uniform5(0usize..6),
            control in any::<bool>(),
        ) {
            // A Stepper leaves out the lag slots at the end of the state whose step adds only
            // zeros (`Vehicle::carry`): its step must equal the per-stage step, which updates
            // every slot, bit for bit, whatever the lag states and whoever reads them.
            let v = if lagged_thruster { acutus_with_lagged_thruster() } else { acutus() };
            let mut u = Inputs { medium, rotors_on, ..Inputs::default() };
            u.surfaces_rad[..3].copy_from_slice(&[0.2, -0.05, 0.1]);
            u.thrusters_v[0] = volts;
            u.rotors_rad_s[..4].copy_from_slice(&commands);
            if control {
                u.control_dot[3] = 0.25;
            }
            let mut x = crate::fixtures::cylinder_in_motion();
            x[2] = if medium == Medium::Blend { 0.05 } else { 2.0 };
            // A lag state at its command, just off it, or at the edges of the carry-over rule.
            let states = |command: f64, k: usize| {
                [command, command + 1e-9, 0.0, -0.0, f64::NAN, f64::INFINITY][pick[k]]
            };
            x[Vehicle::thruster_state_index(0)] = states(volts, 4);
            for (k, &c) in commands.iter().enumerate() {
                x[IDX_ROTOR + k] = states(c, k);
            }
            let rk4 = Method::Rk4.tableau();
            let held = Stepper::new(&v).step_held(&rk4, 0.0, 0.01, &x, &u);
            let fresh = v.step_held(&rk4, 0.0, 0.01, &x, &u);
            let full = v.step(&rk4, 0.0, 0.01, &x, |_, _| u);
            // Bit for bit, with every NaN one value (the paths may give NaNs of either sign).
            let bits = |s: &StateVector| s.map(|a| if a.is_nan() { u64::MAX } else { a.to_bits() });
            prop_assert_eq!(bits(&held), bits(&full), "{:?} against {:?}", held, full);
            prop_assert_eq!(bits(&fresh), bits(&full));
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn step_is_the_tableau_step_of_the_derivative(
            state in prop::array::uniform13(-0.8f64..0.8),
            deflections in prop::array::uniform4(prop::array::uniform3(-0.7f64..0.7)),
            same_in_every_stage in any::<bool>(),
            medium in 0usize..3,
            lagged in prop::array::uniform4(0.0f64..600.0),
            frozen in prop::array::uniform4(any::<bool>()),
        ) {
            // Vehicle::step keeps sin δ, cos δ over the stages and writes each stage in place,
            // over the stage before: neither may change a bit of the result, whether the
            // deflections stay the same from stage to stage or not, in either medium or partly
            // immersed, with the body frozen at some stages and not at others.
            let v = acutus();
            let mut x = StateVector::from_fn(|i, _| if i < 13 { state[i] } else { 0.0 });
            x[2] += if medium == 2 { 0.0 } else { 2.0 };
            x[3] += 1.0;
            x[7] += 1.5;
            normalize_quaternion(&mut x);
            for (k, w) in lagged.iter().enumerate() {
                x[IDX_ROTOR + k] = *w;
            }
            let base = Inputs {
                medium: [Medium::Water, Medium::Air, Medium::Blend][medium],
                rotors_on: true,
                thrusters_v: [10.0, 0.0, 0.0, 0.0],
                rotors_rad_s: [500.0, 520.0, 510.0, 505.0, 0.0, 0.0, 0.0, 0.0],
                ..Inputs::default()
            };
            let mut stage = 0;
            let inputs = |_: f64, _: &StateVector| {
                let mut u = base;
                let d = deflections[if same_in_every_stage { 0 } else { stage % 4 }];
                u.surfaces_rad[..3].copy_from_slice(&d);
                u.frozen = frozen[stage % 4];
                stage += 1;
                u
            };
            let tab = Method::Rk4.tableau();
            let fast = v.step(&tab, 0.0, 0.01, &x, inputs);
            let mut stage = 0;
            let mut reference = tab.step(0.0, 0.01, &x, |_, xs| {
                let mut u = base;
                let d = deflections[if same_in_every_stage { 0 } else { stage % 4 }];
                u.surfaces_rad[..3].copy_from_slice(&d);
                u.frozen = frozen[stage % 4];
                stage += 1;
                v.derivative(xs, &u)
            });
            normalize_quaternion(&mut reference);
            prop_assert_eq!(fast, reference);
        }

        #[test]
        fn held_step_is_the_step_with_constant_inputs(
            state in prop::array::uniform13(-0.8f64..0.8),
            deflections in prop::array::uniform3(-0.7f64..0.7),
            medium in 0usize..3,
            lagged in prop::array::uniform4(0.0f64..600.0),
            flags in prop::array::uniform3(any::<bool>()),
            control_slot in prop::option::of(0usize..CONTROL_DIM),
            wrench_n in prop::option::of(prop::array::uniform6(-5.0f64..5.0)),
        ) {
            // Vehicle::step_held prepares the inputs once and skips the slots whose derivative
            // is zero: the result must be that of the general step, to the bit, in every medium,
            // rotors on or off, frozen or not, with a controller slot moving or not, with and
            // without a lagged thruster.
            let v = if flags[2] { acutus_with_lagged_thruster() } else { acutus() };
            let mut x = StateVector::from_fn(|i, _| if i < 13 { state[i] } else { 0.0 });
            x[2] += if medium == 2 { 0.0 } else { 2.0 };
            x[3] += 1.0;
            x[7] += 1.5;
            x[IDX_AUX] = 4.0;
            x[IDX_CONTROL + 3] = 0.25;
            normalize_quaternion(&mut x);
            for (k, w) in lagged.iter().enumerate() {
                x[IDX_ROTOR + k] = *w;
            }
            let mut u = Inputs {
                medium: [Medium::Water, Medium::Air, Medium::Blend][medium],
                rotors_on: flags[0],
                frozen: flags[1],
                thrusters_v: [10.0, 0.0, 0.0, 0.0],
                rotors_rad_s: [500.0, 520.0, 510.0, 505.0, 0.0, 0.0, 0.0, 0.0],
                ..Inputs::default()
            };
            u.surfaces_rad[..3].copy_from_slice(&deflections);
            if let Some(j) = control_slot {
                u.control_dot[j] = -0.75;
            }
            if let Some(w) = wrench_n {
                u.wrench_n = Vector6::from(w);
            }
            for m in crate::integrator::Method::ALL {
                let tab = m.tableau();
                let held = v.step_held(&tab, 0.0, 0.01, &x, &u);
                let general = v.step(&tab, 0.0, 0.01, &x, |_, _| u);
                // The tableau's own step, with a fresh derivative at every stage.
                let mut reference = tab.step(0.0, 0.01, &x, |_, xs| v.derivative(xs, &u));
                normalize_quaternion(&mut reference);
                prop_assert_eq!(held, general);
                prop_assert_eq!(general, reference);
            }
        }

        #[test]
        fn a_stepper_gives_the_fresh_steps_while_its_inputs_change(
            changes in prop::collection::vec((0usize..6, -0.6f64..0.6), 1..12),
            method in 0usize..4,
        ) {
            // A stepper keeps what it prepared while the inputs keep their bits: along a run
            // whose inputs change in one field at a time (a deflection to another value, to
            // -0.0 or NaN, a thruster command, the medium, a controller slot) or not at all,
            // interleaving held and per-stage steps, every step must equal the fresh one.
            let v = acutus_with_lagged_thruster();
            let tab = crate::integrator::Method::ALL[method].tableau();
            let mut stepper = Stepper::new(&v);
            let mut x = crate::fixtures::cylinder_in_motion();
            x[7] = 1.5;
            let mut u = Inputs {
                thrusters_v: [10.0, 0.0, 0.0, 0.0],
                ..Inputs::default()
            };
            for (k, &(field, value)) in changes.iter().enumerate() {
                match field {
                    0 => u.surfaces_rad[k % 3] = value,
                    1 => u.surfaces_rad[k % 3] = if value > 0.0 { -0.0 } else { f64::NAN },
                    2 => u.thrusters_v[0] = 20.0 * value,
                    3 => u.medium = if value > 0.0 { Medium::Water } else { Medium::Blend },
                    4 => u.control_dot[k % 4] = value,
                    _ => {}
                }
                let t = k as f64 * 0.01;
                for held in [true, true, false, true] {
                    let (ours, fresh) = if held {
                        (stepper.step_held(&tab, t, 0.01, &x, &u), v.step_held(&tab, t, 0.01, &x, &u))
                    } else {
                        (stepper.step(&tab, t, 0.01, &x, |_, _| u), v.step(&tab, t, 0.01, &x, |_, _| u))
                    };
                    // Bit for bit, signed zeros included; a NaN is any NaN (which NaN an operation
                    // passes on depends on the order the compiler gives its operands).
                    let bits = |s: &StateVector| {
                        s.iter().map(|e| if e.is_nan() { u64::MAX } else { e.to_bits() }).collect::<Vec<_>>()
                    };
                    prop_assert_eq!(bits(&ours), bits(&fresh));
                    if fresh.iter().all(|e| e.is_finite()) {
                        x = fresh;
                    }
                }
            }
        }
    }
}
