//! A control surface (rudder or flap) as a flat plate with tabulated lift and drag
//! coefficients: the paper's eq. (2)-(9) written in 3-D.

use crate::math::{ColumnPair, Table, atan2_first_quadrant, atan2_first_quadrant_pair};
use nalgebra::{Unit, Vector3, Vector6};
use serde::Deserialize;
use wide::f64x2;

/// What a surface is for; scenarios address surfaces by kind (`rudder`, `flap`) or by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SurfaceKind {
    /// Yaw control (hinge roughly along body z).
    Rudder,
    /// Pitch control (hinge roughly along body y).
    Flap,
}

impl SurfaceKind {
    /// The name used in files and CSV columns.
    pub fn as_str(self) -> &'static str {
        match self {
            SurfaceKind::Rudder => "rudder",
            SurfaceKind::Flap => "flap",
        }
    }
}

/// How the lever arm from the hinge point to the centre of pressure moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CpArm {
    /// The arm turns with the plate: rotated by the deflection δ about the hinge axis (a
    /// centre of pressure at a fixed chord fraction of the deflected plate). Physical.
    #[default]
    Deflection,
    /// The arm turns by the section flow angle β = atan2(v_p·(x̂ × ĥ), v_p·x̂) about the hinge
    /// axis: the lever arms `a sin β`, `b cos β` of the paper's eq. (9) and the published model.
    /// This turns the arm opposite to the flow, so it is not physical; it exists to reproduce
    /// the published results (`data/vehicles/acutus-icinco2019`).
    FlowAngleEq9,
}

/// Whether the section flow at the centre of pressure includes the part that the body's
/// rotation gives it, ω_b × r_cp.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RotationalFlow {
    /// v_cp = v_b + ω_b × r_cp (at the centre of pressure at zero deflection): the surface
    /// damps the rotation.
    Included,
    /// v_cp = v_b: the surface sees the translation alone.
    Ignored,
}

/// A table of lift and drag coefficients against the angle of attack α (its x in rad, over
/// 0-90°), and which of its columns holds which.
#[derive(Debug, Clone)]
pub struct SurfaceCoefficients {
    /// The table, x = α (rad).
    pub table: Table,
    /// The column holding the lift coefficient C_L.
    pub cl_column: usize,
    /// The column holding the drag coefficient C_D.
    pub cd_column: usize,
}

/// What [`ControlSurface::new`] builds a surface from, checked by the caller: area > 0, a unit
/// hinge not parallel to body x, coefficient columns in the table, limits lo < hi.
#[derive(Debug, Clone)]
pub struct ControlSurfaceParams {
    /// Unique name (scenarios may address a surface by name).
    pub name: String,
    /// Rudder or flap.
    pub kind: SurfaceKind,
    /// Plate area A, m².
    pub area_m2: f64,
    /// A point on the hinge line, {b}, m: the centre of pressure when `arm_m` is zero.
    pub r_hinge_m: Vector3<f64>,
    /// Lever arm from the hinge point to the centre of pressure at zero rotation, {b}, m.
    pub arm_m: Vector3<f64>,
    /// How the lever arm turns (irrelevant for a zero arm).
    pub arm_rotation: CpArm,
    /// Hinge axis ĥ, {b}; a positive deflection rotates the plate about it by the right-hand
    /// rule.
    pub hinge: Unit<Vector3<f64>>,
    /// C_L and C_D against α.
    pub coefficients: SurfaceCoefficients,
    /// Deflection limits (lo, hi), rad.
    pub limits_rad: (f64, f64),
    /// Whether the flow at the centre of pressure includes ω × r_cp.
    pub rotational_flow: RotationalFlow,
}

/// Intermediate quantities of one surface evaluation, for tests, diagnostics and output.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SurfaceLoads {
    /// Speed of the section flow V, m/s.
    pub speed_m_s: f64,
    /// Angle of attack α between the flow line and the chord line, in [0, π/2], rad.
    pub alpha_rad: f64,
    /// Drag magnitude F_d = ½ρAV²C_D, N.
    pub drag_n: f64,
    /// Lift magnitude F_l = ½ρAV²C_L, N.
    pub lift_n: f64,
    /// The wrench on the body about o_b, {b}: [F; r × F], N and N·m.
    pub wrench: Vector6<f64>,
}

/// A flat control surface hinged about `hinge` (unit vector in {b}), its chord along body x
/// at zero deflection, loads applied at the centre of pressure
/// `r_cp = r_hinge + R(ĥ, φ) a` (m, {b}): the hinge point plus the lever arm `a`, turned by
/// φ = δ ([`CpArm::Deflection`]) or by the flow angle ([`CpArm::FlowAngleEq9`]); `a = 0`
/// gives a fixed centre of pressure.
///
/// For a deflection δ the chord is `ĉ = R(ĥ, δ) x̂_b`; the section plane is normal to ĥ.
/// With the velocity of the centre of pressure through the water
/// `v_cp = v_b (+ ω_b × r_cp, optional)` and its projection `v_p` on the section plane:
///
/// ```text
/// V = |v_p|,   α = atan2(|v_p·n̂|, |v_p·ĉ|) ∈ [0, π/2]    n̂ = ĥ × ĉ
/// F_d = ½ ρ A V² C_D(α),  F_l = ½ ρ A V² C_L(α)                        paper eq. (2)
/// F = -F_d v̂_p + F_l l̂,   l̂ ⟂ v̂_p in the section plane, on the side opposite v_p·n̂
/// τ = [F ; r_cp × F]
/// ```
/// Drag is anti-parallel to the motion; lift is perpendicular, on the side the water pushes
/// the plate. The table covers α in 0-90° and is used symmetrically for negative angles and
/// reversed flow (u₀ < 0), which the paper's eq. (5) leaves out. In the planar case (ĥ = -z,
/// forward flow) this is the paper's eq. (3)-(9), with the lever arms of eq. (9) as the
/// components of r_cp (see the `planar_case_matches_paper_equations` test).
#[derive(Debug, Clone)]
pub struct ControlSurface {
    name: String,
    kind: SurfaceKind,
    area_m2: f64,
    r_hinge_m: Vector3<f64>,
    arm_m: Vector3<f64>,
    arm_rotation: CpArm,
    hinge: Unit<Vector3<f64>>,
    coefficients: Table,
    cl_col: usize,
    cd_col: usize,
    limits_rad: (f64, f64),
    rotational_flow: RotationalFlow,
    // Derived from the fields above by the constructors, for the hot loop.
    // (C_D, C_L) against α.
    cd_cl: ColumnPair,
    r_cp_m: Vector3<f64>,
    turn: HingeRotation,
}

/// The rotation R(ĥ, φ) about a fixed unit hinge ĥ, with the products of ĥ's components that
/// do not depend on φ computed once. Its entries are the same expressions, evaluated in the
/// same order, as those of nalgebra's `Rotation3::from_axis_angle(ĥ, φ)`, and products with
/// it are summed column by column as nalgebra's matrix-vector product does, so the results
/// are bit for bit those of `Rotation3::from_axis_angle(ĥ, φ) * v` (up to the sign of a zero
/// component):
///
/// ```text
/// R(ĥ, φ) = [ u_x² + (1 - u_x²) c       u_x u_y (1 - c) - u_z s   u_x u_z (1 - c) + u_y s ]
///           [ u_x u_y (1 - c) + u_z s   u_y² + (1 - u_y²) c       u_y u_z (1 - c) - u_x s ]
///           [ u_x u_z (1 - c) - u_y s   u_y u_z (1 - c) + u_x s   u_z² + (1 - u_z²) c     ]
/// ```
/// with s = sin φ, c = cos φ (Rodrigues' formula written out; R = I for φ = 0).
#[derive(Debug, Clone, Copy, PartialEq)]
struct HingeRotation {
    u: Vector3<f64>,
    sq: Vector3<f64>,
    one_m_sq: Vector3<f64>,
    uxuy: f64,
    uxuz: f64,
    uyuz: f64,
}

/// An angle φ (rad) with its sine and cosine: one `sin_cos` per angle, shared by every use of
/// it (the chord and the lever arm; across the stages of a step, see `Vehicle::step`).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Turn {
    angle: f64,
    sin: f64,
    cos: f64,
}

impl Turn {
    #[inline]
    fn new(angle: f64) -> Self {
        let (sin, cos) = ControlSurface::sin_cos(angle);
        Self { angle, sin, cos }
    }
}

impl HingeRotation {
    fn new(hinge: &Unit<Vector3<f64>>) -> Self {
        let u = hinge.into_inner();
        let sq = u.component_mul(&u);
        Self {
            u,
            sq,
            one_m_sq: Vector3::repeat(1.0) - sq,
            uxuy: u.x * u.y,
            uxuz: u.x * u.z,
            uyuz: u.y * u.z,
        }
    }

    /// Column `j` of R(ĥ, φ) for s = sin φ, c = cos φ and 1 - c.
    #[inline]
    fn column(&self, j: usize, s: f64, c: f64, one_m_c: f64) -> Vector3<f64> {
        let u = &self.u;
        match j {
            0 => Vector3::new(
                self.sq.x + self.one_m_sq.x * c,
                self.uxuy * one_m_c + u.z * s,
                self.uxuz * one_m_c - u.y * s,
            ),
            1 => Vector3::new(
                self.uxuy * one_m_c - u.z * s,
                self.sq.y + self.one_m_sq.y * c,
                self.uyuz * one_m_c + u.x * s,
            ),
            _ => Vector3::new(
                self.uxuz * one_m_c + u.y * s,
                self.uyuz * one_m_c - u.x * s,
                self.sq.z + self.one_m_sq.z * c,
            ),
        }
    }

    /// R(ĥ, φ) x̂_b: the first column.
    #[inline]
    fn x_axis(&self, t: Turn) -> Vector3<f64> {
        if t.angle == 0.0 {
            return Vector3::x();
        }
        self.column(0, t.sin, t.cos, 1.0 - t.cos)
    }

    /// R(ĥ, φ) v, given its first column `x_axis` = [`HingeRotation::x_axis`]`(t)`: the columns
    /// summed in order, leaving out the second and third where a zero component of `v`
    /// multiplies them (they would add only zeros). A lever arm along the chord line, the usual
    /// case, needs no more than `x_axis`.
    #[inline]
    fn rotate(&self, t: Turn, x_axis: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
        if t.angle == 0.0 {
            return *v;
        }
        let one_m_c = 1.0 - t.cos;
        let mut out = x_axis * v.x;
        if v.y != 0.0 {
            out += self.column(1, t.sin, t.cos, one_m_c) * v.y;
        }
        if v.z != 0.0 {
            out += self.column(2, t.sin, t.cos, one_m_c) * v.z;
        }
        out
    }
}

impl ControlSurface {
    /// Builds a surface from checked values (see [`ControlSurfaceParams`]).
    pub fn new(params: ControlSurfaceParams) -> Self {
        let ControlSurfaceParams {
            name,
            kind,
            area_m2,
            r_hinge_m,
            arm_m,
            arm_rotation,
            hinge,
            coefficients:
                SurfaceCoefficients {
                    table,
                    cl_column,
                    cd_column,
                },
            limits_rad,
            rotational_flow,
        } = params;
        Self {
            name,
            kind,
            area_m2,
            r_hinge_m,
            arm_m,
            arm_rotation,
            hinge,
            cd_cl: table.pair(cd_column, cl_column),
            coefficients: table,
            cl_col: cl_column,
            cd_col: cd_column,
            limits_rad,
            rotational_flow,
            r_cp_m: r_hinge_m + arm_m,
            turn: HingeRotation::new(&hinge),
        }
    }

    /// The surface's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Rudder or flap.
    pub fn kind(&self) -> SurfaceKind {
        self.kind
    }

    /// Plate area A, m².
    pub fn area_m2(&self) -> f64 {
        self.area_m2
    }

    /// The same surface with another centre of pressure: hinge point `r_hinge_m` plus the
    /// lever arm `arm_m` (both {b}, m, the arm at zero rotation) turned as `rotation` says.
    pub fn with_arm(
        mut self,
        r_hinge_m: Vector3<f64>,
        arm_m: Vector3<f64>,
        rotation: CpArm,
    ) -> Self {
        self.r_hinge_m = r_hinge_m;
        self.arm_m = arm_m;
        self.arm_rotation = rotation;
        self.r_cp_m = r_hinge_m + arm_m;
        self
    }

    /// Centre of pressure at zero deflection and zero flow angle, {b}, m.
    pub fn r_cp_m(&self) -> Vector3<f64> {
        self.r_cp_m
    }

    /// Hinge point, lever arm ({b}, m) and how the arm turns.
    pub fn arm(&self) -> (Vector3<f64>, Vector3<f64>, CpArm) {
        (self.r_hinge_m, self.arm_m, self.arm_rotation)
    }

    /// Centre of pressure for deflection δ and section flow `v_p` ({b}, m).
    #[inline]
    pub fn r_cp_at(&self, delta_rad: f64, v_p: &Vector3<f64>) -> Vector3<f64> {
        if self.arm_m == Vector3::zeros() {
            return self.r_hinge_m;
        }
        let delta = Turn::new(delta_rad);
        self.r_cp_turned(delta, &self.turn.x_axis(delta), v_p)
    }

    /// [`ControlSurface::r_cp_at`] with the deflection's sine and cosine and the chord
    /// `R(ĥ, δ) x̂_b` already known. Always inlined: returned through memory, the vector is
    /// written and read back in pieces of different widths, which stalls the read.
    #[inline(always)]
    fn r_cp_turned(&self, delta: Turn, chord: &Vector3<f64>, v_p: &Vector3<f64>) -> Vector3<f64> {
        if self.arm_m == Vector3::zeros() {
            return self.r_hinge_m;
        }
        let arm = match self.arm_rotation {
            CpArm::Deflection => self.turn.rotate(delta, chord, &self.arm_m),
            CpArm::FlowAngleEq9 => {
                let h = self.hinge.into_inner();
                let beta = Turn::new(v_p.dot(&Vector3::x().cross(&h)).atan2(v_p.x));
                self.turn.rotate(beta, &self.turn.x_axis(beta), &self.arm_m)
            }
        };
        self.r_hinge_m + arm
    }

    /// Hinge axis (unit, {b}); a positive deflection rotates the plate about it by the
    /// right-hand rule.
    pub fn hinge(&self) -> Vector3<f64> {
        self.hinge.into_inner()
    }

    /// Deflection limits (lo, hi), rad.
    pub fn limits_rad(&self) -> (f64, f64) {
        self.limits_rad
    }

    /// Whether the section flow includes the rotational part ω × r_cp
    /// ([`RotationalFlow::Included`]).
    pub fn rotational_flow(&self) -> bool {
        self.rotational_flow == RotationalFlow::Included
    }

    /// The coefficient table.
    pub fn coefficients(&self) -> &Table {
        &self.coefficients
    }

    /// The columns of [`ControlSurface::coefficients`] that hold C_L and C_D: (cl, cd).
    pub fn coefficient_columns(&self) -> (usize, usize) {
        (self.cl_col, self.cd_col)
    }

    /// Clamps a commanded deflection to the limits, rad.
    #[inline]
    pub fn clamp(&self, delta_rad: f64) -> f64 {
        delta_rad.clamp(self.limits_rad.0, self.limits_rad.1)
    }

    /// Loads for deflection `delta_rad` (already clamped), body velocity `v_b` (m/s), body rate
    /// `omega_b` (rad/s) and water density `rho` (kg/m³).
    #[inline]
    pub fn loads(
        &self,
        delta_rad: f64,
        v_b: &Vector3<f64>,
        omega_b: &Vector3<f64>,
        rho: f64,
    ) -> SurfaceLoads {
        let pose = self.pose(delta_rad, Self::sin_cos(delta_rad));
        self.loads_posed(&pose, v_b, omega_b, rho)
    }

    /// The plate at deflection `delta_rad` (already clamped), given its
    /// `sin_cos = ControlSurface::sin_cos(delta_rad)`: chord ĉ = R(ĥ, δ) x̂_b, normal
    /// n̂ = ĥ × ĉ and, unless it follows the flow, the centre of pressure. These depend on δ
    /// alone, so a vehicle computes them once per step while the deflection is held.
    #[inline]
    pub(crate) fn pose(&self, delta_rad: f64, (sin, cos): (f64, f64)) -> SurfacePose {
        let delta = Turn {
            angle: delta_rad,
            sin,
            cos,
        };
        // The one sin_cos of δ serves the chord and (CpArm::Deflection) the lever arm.
        let chord = self.turn.x_axis(delta);
        let normal = self.hinge.into_inner().cross(&chord);
        let r_cp = if self.arm_m == Vector3::zeros() {
            Some(self.r_hinge_m)
        } else {
            match self.arm_rotation {
                CpArm::Deflection => {
                    Some(self.r_hinge_m + self.turn.rotate(delta, &chord, &self.arm_m))
                }
                CpArm::FlowAngleEq9 => None,
            }
        };
        // With the hinge normal to body x the chord stays in the section plane, and the flow
        // can be resolved on (ĉ, n̂) directly (see `section_flow`); the arm must not follow
        // the flow.
        let plane = match r_cp {
            Some(r) if self.hinge.x == 0.0 => {
                let flow = match self.rotational_flow {
                    RotationalFlow::Included => {
                        (self.r_cp_m.cross(&chord), self.r_cp_m.cross(&normal))
                    }
                    RotationalFlow::Ignored => (Vector3::zeros(), Vector3::zeros()),
                };
                Some(PlaneFrame {
                    flow_c: flow.0,
                    flow_n: flow.1,
                    arm_c: r.cross(&chord),
                    arm_n: r.cross(&normal),
                })
            }
            _ => None,
        };
        SurfacePose {
            delta,
            chord,
            normal,
            r_cp,
            plane,
        }
    }

    /// [`ControlSurface::loads`] with the plate's pose already known. Always inlined:
    /// returned through memory, the vectors are written and read back in pieces of different
    /// widths, which stalls the reads.
    #[inline(always)]
    fn loads_posed(
        &self,
        pose: &SurfacePose,
        v_b: &Vector3<f64>,
        omega_b: &Vector3<f64>,
        rho: f64,
    ) -> SurfaceLoads {
        let flow = self.section_flow_posed(pose, v_b, omega_b);
        self.loads_with_flow(pose, &flow, v_b, omega_b, rho)
    }

    /// The loads for a hinge normal to body x (every shipped surface), resolved on the chord
    /// ĉ and the normal n̂ = ĥ × ĉ, which with ĥ make an orthonormal basis: the section flow is
    /// v_p = v_c ĉ + v_n n̂ with v_c = v·ĉ, v_n = v·n̂, and ĥ × n̂ = -ĉ, so
    ///
    /// ```text
    /// v_c = v_b·ĉ + ω·(r_cp,0 × ĉ),  v_n = v_b·n̂ + ω·(r_cp,0 × n̂)     (rotational flow)
    /// V² = v_c² + v_n²,  α = atan2(|v_n|, |v_c|)
    /// l̂ = σ (v_c n̂ - v_n ĉ) / V,  σ = -1 if v_c v_n > 0, else 1
    /// F = f_c ĉ + f_n n̂,  f_c = -(F_d v_c + σ F_l v_n)/V,  f_n = (σ F_l v_c - F_d v_n)/V
    ///   = -½ρAV (C_D v_c + σ C_L v_n),                       = ½ρAV (σ C_L v_c - C_D v_n)
    /// r_cp × F = f_c (r_cp × ĉ) + f_n (r_cp × n̂)
    /// ```
    /// the same loads as [`ControlSurface::loads_general`] up to rounding, with the cross
    /// products taken once per deflection (in the pose) instead of per evaluation. This first
    /// half gives v_c, v_n and α; [`ControlSurface::loads_from_flow`] the loads from them.
    #[inline(always)]
    fn section_flow(
        &self,
        pose: &SurfacePose,
        plane: &PlaneFrame,
        v_b: &Vector3<f64>,
        omega_b: &Vector3<f64>,
    ) -> SectionFlow {
        let (chord, normal) = (&pose.chord, &pose.normal);
        let mut vc = v_b.dot(chord);
        let mut vn = v_b.dot(normal);
        if self.rotational_flow == RotationalFlow::Included {
            vc += omega_b.dot(&plane.flow_c);
            vn += omega_b.dot(&plane.flow_n);
        }
        // atan2(0, 0) = 0: a still plate gets α = 0, and no loads below.
        let alpha_rad = atan2_first_quadrant(vn.abs(), vc.abs());
        SectionFlow { vc, vn, alpha_rad }
    }

    /// The second half of the in-plane evaluation ([`ControlSurface::section_flow`]): the loads
    /// from the section flow.
    #[inline(always)]
    fn loads_from_flow(
        &self,
        pose: &SurfacePose,
        plane: &PlaneFrame,
        flow: &SectionFlow,
        rho: f64,
    ) -> SurfaceLoads {
        let SectionFlow { vc, vn, alpha_rad } = *flow;
        // No branch for a still plate: V = 0 makes q and k zero, and with them every load
        // (C_D and C_L are finite at any α), as the general evaluation's early return gives.
        let speed2 = vc * vc + vn * vn;
        let speed = speed2.sqrt();
        let (cd, cl) = self.cd_cl.eval(alpha_rad);
        let half_rho_a = 0.5 * rho * self.area_m2;
        let q = half_rho_a * speed2;
        // F_d v_c / V = ½ρA V C_D v_c: the speed multiplies instead of dividing.
        let scl = if vc * vn > 0.0 { -cl } else { cl };
        let k = half_rho_a * speed;
        let fc = -k * (cd * vc + scl * vn);
        let fn_ = k * (scl * vc - cd * vn);
        let (drag, lift) = (q * cd, q * cl);
        let (chord, normal) = (&pose.chord, &pose.normal);
        let f = chord * fc + normal * fn_;
        let m = plane.arm_c * fc + plane.arm_n * fn_;
        SurfaceLoads {
            speed_m_s: speed,
            alpha_rad,
            drag_n: drag,
            lift_n: lift,
            wrench: Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z),
        }
    }

    /// The loads for any hinge and either arm rotation, in body coordinates (the definition in
    /// the type's documentation, step by step).
    #[inline(always)]
    fn loads_general(
        &self,
        pose: &SurfacePose,
        v_b: &Vector3<f64>,
        omega_b: &Vector3<f64>,
        rho: f64,
    ) -> SurfaceLoads {
        let h = self.hinge.into_inner();
        let mut v = *v_b;
        if self.rotational_flow == RotationalFlow::Included {
            // The flow at the nominal centre of pressure (the arm's own motion is second order).
            v += omega_b.cross(&self.r_cp_m);
        }
        let v_p = v - h * h.dot(&v);
        let speed2 = v_p.norm_squared();
        if speed2 == 0.0 {
            return SurfaceLoads::default();
        }
        let speed = speed2.sqrt();
        let dir = v_p / speed;
        let (chord, normal) = (&pose.chord, &pose.normal);
        let (vc, vn) = (v_p.dot(chord), v_p.dot(normal));
        let alpha = atan2_first_quadrant(vn.abs(), vc.abs());
        let (cd, cl) = self.cd_cl.eval(alpha);
        let q = 0.5 * rho * self.area_m2 * speed2;
        let (drag, lift) = (q * cd, q * cl);
        // l̂ ⟂ flow in the section plane, on the side opposite the flow's normal component
        // (the water pushes the plate that way).
        let l_raw = h.cross(&dir);
        let side = l_raw.dot(normal) * vn;
        let l_hat = if side > 0.0 { -l_raw } else { l_raw };
        let f = -drag * dir + lift * l_hat;
        let r_cp = match pose.r_cp {
            Some(r) => r,
            None => self.r_cp_turned(pose.delta, chord, &v_p),
        };
        let m = r_cp.cross(&f);
        SurfaceLoads {
            speed_m_s: speed,
            alpha_rad: alpha,
            drag_n: drag,
            lift_n: lift,
            wrench: Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z),
        }
    }

    /// The wrench alone.
    #[inline]
    pub fn wrench(
        &self,
        delta_rad: f64,
        v_b: &Vector3<f64>,
        omega_b: &Vector3<f64>,
        rho: f64,
    ) -> Vector6<f64> {
        self.loads(delta_rad, v_b, omega_b, rho).wrench
    }

    /// (sin δ, cos δ) as [`ControlSurface::pose`] takes them: (0, 1) at δ = 0, where
    /// the rotation is exactly the identity (as nalgebra's `Rotation3::from_axis_angle` makes
    /// it) and no trigonometry is needed.
    #[inline]
    pub(crate) fn sin_cos(delta_rad: f64) -> (f64, f64) {
        if delta_rad == 0.0 {
            (0.0, 1.0)
        } else {
            delta_rad.sin_cos()
        }
    }

    /// [`ControlSurface::wrench`] at a pose from [`ControlSurface::pose`].
    #[inline]
    pub(crate) fn wrench_posed(
        &self,
        pose: &SurfacePose,
        v_b: &Vector3<f64>,
        omega_b: &Vector3<f64>,
        rho: f64,
    ) -> Vector6<f64> {
        let flow = self.section_flow_posed(pose, v_b, omega_b);
        self.wrench_with_flow(pose, &flow, v_b, omega_b, rho)
    }

    /// The section flow and angle of attack of a surface at `pose`, for
    /// [`ControlSurface::wrench_with_flow`]: the hot loop's first pass. A surface whose hinge
    /// is not normal to body x (or whose arm follows the flow) is evaluated whole in the second
    /// pass, and gets zeros here.
    ///
    /// The pass exists for speed. The arctangent is a chain of about 80 cycles of dependent
    /// operations (a division, then a polynomial). When each surface was evaluated whole, one
    /// after another, the processor ran the three surfaces' chains mostly in turn. Taking
    /// every angle first lets them run side by side: 0.80-0.82 of the underwater step's time,
    /// with the same operations.
    #[inline(always)]
    pub(crate) fn section_flow_posed(
        &self,
        pose: &SurfacePose,
        v_b: &Vector3<f64>,
        omega_b: &Vector3<f64>,
    ) -> SectionFlow {
        match &pose.plane {
            Some(plane) => self.section_flow(pose, plane, v_b, omega_b),
            None => SectionFlow::default(),
        }
    }

    /// [`ControlSurface::wrench_posed`] with the section flow from
    /// [`ControlSurface::section_flow_posed`] at the same pose, body velocity and rate: the hot
    /// loop's second pass.
    #[inline(always)]
    pub(crate) fn wrench_with_flow(
        &self,
        pose: &SurfacePose,
        flow: &SectionFlow,
        v_b: &Vector3<f64>,
        omega_b: &Vector3<f64>,
        rho: f64,
    ) -> Vector6<f64> {
        self.loads_with_flow(pose, flow, v_b, omega_b, rho).wrench
    }

    /// The loads at `pose` given its section flow from [`ControlSurface::section_flow_posed`]:
    /// the in-plane second half, or the general evaluation for any other surface.
    #[inline(always)]
    fn loads_with_flow(
        &self,
        pose: &SurfacePose,
        flow: &SectionFlow,
        v_b: &Vector3<f64>,
        omega_b: &Vector3<f64>,
        rho: f64,
    ) -> SurfaceLoads {
        match &pose.plane {
            Some(plane) => self.loads_from_flow(pose, plane, flow, rho),
            None => self.loads_general(pose, v_b, omega_b, rho),
        }
    }
}

/// The flow over an in-plane surface, resolved on its chord and normal: v_c, v_n (m/s) and the
/// angle of attack α = atan2(|v_n|, |v_c|) (rad).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct SectionFlow {
    vc: f64,
    vn: f64,
    alpha_rad: f64,
}

/// Two in-plane surfaces at their poses, side by side in packed pairs (lane 0, lane 1): the
/// in-plane evaluation of [`ControlSurface::section_flow`] and
/// [`ControlSurface::loads_from_flow`] for both at once, each lane through the same
/// operations in the same order as the one surface, so that each wrench is that of
/// [`ControlSurface::wrench_posed`], bit for bit. The arctangent is the chain of dependent
/// operations that sets the pace of the underwater derivative: a pair takes one chain for
/// two surfaces, and every other operation but the table lookup one packed instruction.
/// Built by [`PlanePair::new`] when a pose changes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct PlanePair {
    // [k][0] = (ĉ_k of lane 0, of lane 1), [k][1] the same of n̂; `flow` and `arm` the
    // same of `PlaneFrame`'s flow_c, flow_n and arm_c, arm_n.
    cn: [[f64x2; 2]; 3],
    flow: [[f64x2; 2]; 3],
    arm: [[f64x2; 2]; 3],
    // All ones in a lane whose surface takes the rotational flow.
    rotational: f64x2,
    half_rho_a: f64x2,
}

/// The section flow of a [`PlanePair`], lane by lane: v_c, v_n (m/s) and α (rad).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct PairFlow {
    vc: f64x2,
    vn: f64x2,
    alpha_rad: f64x2,
}

impl PlanePair {
    /// Surfaces `a` and `b` at their poses in water of density `rho` (kg/m³), or None unless
    /// both take the in-plane evaluation.
    pub(crate) fn new(
        (a, pose_a): (&ControlSurface, &SurfacePose),
        (b, pose_b): (&ControlSurface, &SurfacePose),
        rho: f64,
    ) -> Option<Self> {
        let (fa, fb) = (pose_a.plane.as_ref()?, pose_b.plane.as_ref()?);
        let two = |x: f64, y: f64| f64x2::new([x, y]);
        // [k][j]: component k of the j-th vector, lane 0 from `a`, lane 1 from `b`.
        let lanes = |a: [&Vector3<f64>; 2], b: [&Vector3<f64>; 2]| {
            std::array::from_fn(|k| std::array::from_fn(|j| two(a[j][k], b[j][k])))
        };
        let all = |s: &ControlSurface| {
            let on = s.rotational_flow == RotationalFlow::Included;
            f64::from_bits(if on { u64::MAX } else { 0 })
        };
        // ½ρA as ControlSurface::loads_from_flow forms it.
        let half_rho_a = |s: &ControlSurface| 0.5 * rho * s.area_m2;
        Some(Self {
            cn: lanes(
                [&pose_a.chord, &pose_a.normal],
                [&pose_b.chord, &pose_b.normal],
            ),
            flow: lanes([&fa.flow_c, &fa.flow_n], [&fb.flow_c, &fb.flow_n]),
            arm: lanes([&fa.arm_c, &fa.arm_n], [&fb.arm_c, &fb.arm_n]),
            rotational: two(all(a), all(b)),
            half_rho_a: two(half_rho_a(a), half_rho_a(b)),
        })
    }

    /// The first half, [`ControlSurface::section_flow`] in both lanes.
    #[inline(always)]
    pub(crate) fn section_flow(&self, v_b: &Vector3<f64>, omega_b: &Vector3<f64>) -> PairFlow {
        // (a_x m_x + a_y m_y) + a_z m_z, as nalgebra's 3-vector `dot` sums.
        let dot = |m: &[[f64x2; 2]; 3], a: &Vector3<f64>, j: usize| {
            let s = |x: f64| f64x2::splat(x);
            (m[0][j] * s(a.x) + m[1][j] * s(a.y)) + m[2][j] * s(a.z)
        };
        let (vc, vn) = (dot(&self.cn, v_b, 0), dot(&self.cn, v_b, 1));
        let vc = self
            .rotational
            .bitselect(vc + dot(&self.flow, omega_b, 0), vc);
        let vn = self
            .rotational
            .bitselect(vn + dot(&self.flow, omega_b, 1), vn);
        let alpha_rad = atan2_first_quadrant_pair(vn.abs(), vc.abs());
        PairFlow { vc, vn, alpha_rad }
    }

    /// The second half, [`ControlSurface::loads_from_flow`]'s wrench in both lanes, for the
    /// pair's surfaces `(a, b)` (whose tables give C_D and C_L, one lane at a time).
    #[inline(always)]
    pub(crate) fn wrenches(
        &self,
        flow: &PairFlow,
        (a, b): (&ControlSurface, &ControlSurface),
    ) -> [Vector6<f64>; 2] {
        let PairFlow { vc, vn, alpha_rad } = *flow;
        let alpha = alpha_rad.to_array();
        let ((cd_a, cl_a), (cd_b, cl_b)) = (a.cd_cl.eval(alpha[0]), b.cd_cl.eval(alpha[1]));
        let (cd, cl) = (f64x2::new([cd_a, cd_b]), f64x2::new([cl_a, cl_b]));
        let speed2 = vc * vc + vn * vn;
        let speed = speed2.sqrt();
        let scl = (vc * vn).simd_gt(f64x2::ZERO).bitselect(-cl, cl);
        let k = self.half_rho_a * speed;
        let fc = -k * (cd * vc + scl * vn);
        let fn_ = k * (scl * vc - cd * vn);
        let w: [[f64; 2]; 6] = std::array::from_fn(|i| {
            let w = if i < 3 { &self.cn[i] } else { &self.arm[i - 3] };
            (w[0] * fc + w[1] * fn_).to_array()
        });
        [0, 1].map(|l| Vector6::from_fn(|i, _| w[i][l]))
    }
}

/// A control surface at one deflection: what [`ControlSurface::pose`] computes from δ alone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SurfacePose {
    delta: Turn,
    chord: Vector3<f64>,
    normal: Vector3<f64>,
    // None when the arm turns with the flow (CpArm::FlowAngleEq9): found per evaluation.
    r_cp: Option<Vector3<f64>>,
    // For a hinge normal to body x with r_cp known.
    plane: Option<PlaneFrame>,
}

/// The cross products of the in-plane evaluation: the nominal centre of pressure (for the
/// rotational flow) and the centre of pressure at this deflection (for the moment), each
/// crossed with the chord and the normal, {b}, m.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PlaneFrame {
    flow_c: Vector3<f64>,
    flow_n: Vector3<f64>,
    arm_c: Vector3<f64>,
    arm_n: Vector3<f64>,
}

#[cfg(test)]
impl PairFlow {
    /// NaN in every lane of every field (see [`SectionFlow::nan`]).
    pub(crate) fn nan() -> Self {
        let nan = f64x2::splat(f64::NAN);
        Self {
            vc: nan,
            vn: nan,
            alpha_rad: nan,
        }
    }
}

#[cfg(test)]
impl SectionFlow {
    /// NaN in every field: what a kept array of flows may hold before a derivative writes it.
    pub(crate) fn nan() -> Self {
        Self {
            vc: f64::NAN,
            vn: f64::NAN,
            alpha_rad: f64::NAN,
        }
    }
}

impl SurfacePose {
    /// The deflection δ, rad.
    #[inline]
    pub(crate) fn delta_rad(&self) -> f64 {
        self.delta.angle
    }
}

impl Default for SurfacePose {
    /// All zeros: a filler for slots without a surface, never evaluated (all-zero bytes, so
    /// that an array of them is filled by a plain memset).
    fn default() -> Self {
        Self {
            delta: Turn {
                angle: 0.0,
                sin: 0.0,
                cos: 0.0,
            },
            chord: Vector3::zeros(),
            normal: Vector3::zeros(),
            r_cp: None,
            plane: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Extrapolation;
    use approx::assert_relative_eq;
    use nalgebra::Rotation3;
    use proptest::prelude::*;
    use std::path::Path;

    /// The surface evaluated with nalgebra's axis-angle rotations, as written before the hinge
    /// rotation was precomputed: the reference the fast path must match to the bit.
    fn loads_with_nalgebra(
        s: &ControlSurface,
        delta_rad: f64,
        v_b: &Vector3<f64>,
        omega_b: &Vector3<f64>,
        rho: f64,
    ) -> SurfaceLoads {
        let h = s.hinge.into_inner();
        let mut v = *v_b;
        if s.rotational_flow() {
            v += omega_b.cross(&(s.r_hinge_m + s.arm_m));
        }
        let v_p = v - h * h.dot(&v);
        let speed2 = v_p.norm_squared();
        if speed2 == 0.0 {
            return SurfaceLoads::default();
        }
        let speed = speed2.sqrt();
        let dir = v_p / speed;
        let chord = Rotation3::from_axis_angle(&s.hinge, delta_rad) * Vector3::x();
        let normal = h.cross(&chord);
        let (vc, vn) = (v_p.dot(&chord), v_p.dot(&normal));
        // The same arctangent as the fast path (checked against the C library's in
        // math::angle): this reference is about the rotations.
        let alpha = crate::math::atan2_first_quadrant(vn.abs(), vc.abs());
        let c = s.coefficients.locate(alpha);
        let q = 0.5 * rho * s.area_m2 * speed2;
        let (cl_col, cd_col) = s.coefficient_columns();
        let drag = q * s.coefficients.value(c, cd_col);
        let lift = q * s.coefficients.value(c, cl_col);
        let l_raw = h.cross(&dir);
        let l_hat = if l_raw.dot(&normal) * vn > 0.0 {
            -l_raw
        } else {
            l_raw
        };
        let f = -drag * dir + lift * l_hat;
        let r_cp = if s.arm_m == Vector3::zeros() {
            s.r_hinge_m
        } else {
            let phi = match s.arm_rotation {
                CpArm::Deflection => delta_rad,
                CpArm::FlowAngleEq9 => v_p.dot(&Vector3::x().cross(&h)).atan2(v_p.x),
            };
            s.r_hinge_m + Rotation3::from_axis_angle(&s.hinge, phi) * s.arm_m
        };
        let m = r_cp.cross(&f);
        SurfaceLoads {
            speed_m_s: speed,
            alpha_rad: alpha,
            drag_n: drag,
            lift_n: lift,
            wrench: Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z),
        }
    }

    proptest! {
        #[test]
        fn precomputed_rotation_matches_nalgebra_to_the_bit(
            hinge in prop::array::uniform3(-1.0f64..1.0),
            arm in prop::array::uniform3(-0.1f64..0.1),
            arm_zeros in prop::array::uniform3(any::<bool>()),
            r_hinge in prop::array::uniform3(-0.5f64..0.5),
            v in prop::array::uniform3(-3.0f64..3.0),
            w in prop::array::uniform3(-1.0f64..1.0),
            delta in prop_oneof![Just(0.0), -1.0f64..1.0],
            flow_angle in any::<bool>(),
            rotational_flow in any::<bool>(),
        ) {
            // Any hinge not along body x, an arm with some components exactly zero (the cases
            // the rotation skips), both arm rotations, deflection zero (the identity) or not.
            let h = Vector3::from(hinge);
            prop_assume!(h.norm() > 0.1 && h.normalize().x.abs() < 0.99);
            let arm = Vector3::from_fn(|i, _| if arm_zeros[i] { 0.0 } else { arm[i] });
            let rotation = if flow_angle { CpArm::FlowAngleEq9 } else { CpArm::Deflection };
            let s = plate(SurfaceKind::Rudder, 0.01, Vector3::zeros(), h, flow(rotational_flow))
                .with_arm(Vector3::from(r_hinge), arm, rotation);
            let (v, w) = (Vector3::from(v), Vector3::from(w));
            let fast = s.loads(delta, &v, &w, 1000.0);
            prop_assert_eq!(fast, loads_with_nalgebra(&s, delta, &v, &w, 1000.0));
            let sc = ControlSurface::sin_cos(delta);
            prop_assert_eq!(s.wrench_posed(&s.pose(delta, sc), &v, &w, 1000.0), fast.wrench);
            let v_p = v - s.hinge() * s.hinge().dot(&v);
            let reference = if arm == Vector3::zeros() {
                Vector3::from(r_hinge)
            } else {
                let phi = match rotation {
                    CpArm::Deflection => delta,
                    CpArm::FlowAngleEq9 => v_p.dot(&Vector3::x().cross(&s.hinge())).atan2(v_p.x),
                };
                Vector3::from(r_hinge) + Rotation3::from_axis_angle(&s.hinge, phi) * arm
            };
            prop_assert_eq!(s.r_cp_at(delta, &v_p), reference);
        }
    }

    proptest! {
        #[test]
        fn in_plane_evaluation_equals_the_general_one(
            hinge_angle in -3.2f64..3.2,
            arm in prop::array::uniform3(-0.1f64..0.1),
            r_hinge in prop::array::uniform3(-0.5f64..0.5),
            v in prop::array::uniform3(-3.0f64..3.0),
            w in prop::array::uniform3(-1.0f64..1.0),
            delta in prop_oneof![Just(0.0), -1.0f64..1.0],
            rotational_flow in any::<bool>(),
            zero_arm in any::<bool>(),
        ) {
            // Any hinge normal to body x: the resolved evaluation (taken by `loads`) and the
            // step-by-step one give the same loads to rounding.
            let h = Vector3::new(0.0, hinge_angle.cos(), hinge_angle.sin());
            let arm = if zero_arm { Vector3::zeros() } else { Vector3::from(arm) };
            let s = plate(SurfaceKind::Flap, 0.02, Vector3::zeros(), h, flow(rotational_flow))
                .with_arm(Vector3::from(r_hinge), arm, CpArm::Deflection);
            let (v, w) = (Vector3::from(v), Vector3::from(w));
            let pose = s.pose(delta, ControlSurface::sin_cos(delta));
            prop_assert!(pose.plane.is_some());
            let fast = s.loads(delta, &v, &w, 1000.0);
            let general = s.loads_general(&pose, &v, &w, 1000.0);
            let scale = general.wrench.abs().max().max(1e-9);
            prop_assert!((fast.wrench - general.wrench).abs().max() <= 1e-13 * scale,
                "{:?} vs {:?}", fast.wrench, general.wrench);
            prop_assert!((fast.alpha_rad - general.alpha_rad).abs() <= 1e-13);
            prop_assert!((fast.speed_m_s - general.speed_m_s).abs() <= 1e-13 * general.speed_m_s);
            // Lift and drag are held to the size of the load, not each to its own size: near
            // α = 0 the two evaluations' α differ by rounding in the small normal flow
            // (about 1e-16 rad absolute), which is a large relative error in a lift near zero.
            // Drag is never below C_D(0) q, so it sets the scale.
            let load = general.drag_n.abs().max(general.lift_n.abs()).max(1e-9);
            prop_assert!((fast.drag_n - general.drag_n).abs() <= 1e-12 * load);
            prop_assert!((fast.lift_n - general.lift_n).abs() <= 1e-12 * load);
        }
    }

    #[test]
    fn in_plane_evaluation_agrees_near_zero_angle_of_attack() {
        // A flow almost along the deflected chord: α ≈ 1.8e-5 rad, where the two evaluations'
        // lifts differ by 2.4e-12 of the lift itself but by 4e-15 of the drag.
        let hinge_angle: f64 = 2.834383745112029;
        let h = Vector3::new(0.0, hinge_angle.cos(), hinge_angle.sin());
        let s = plate(
            SurfaceKind::Flap,
            0.02,
            Vector3::zeros(),
            h,
            RotationalFlow::Ignored,
        );
        let v = Vector3::new(-2.2394909534274494, 0.3127710402039216, -1.2080465676783712);
        let delta = 0.4409670899694953;
        let pose = s.pose(delta, ControlSurface::sin_cos(delta));
        assert!(pose.plane.is_some());
        let fast = s.loads(delta, &v, &Vector3::zeros(), 1000.0);
        let general = s.loads_general(&pose, &v, &Vector3::zeros(), 1000.0);
        assert!(general.alpha_rad > 1e-5 && general.alpha_rad < 3e-5);
        assert!((fast.alpha_rad - general.alpha_rad).abs() <= 1e-15);
        assert!((fast.lift_n - general.lift_n).abs() <= 1e-12 * general.drag_n);
        assert!((fast.drag_n - general.drag_n).abs() <= 1e-12 * general.drag_n);
    }

    #[test]
    fn oblique_hinge_and_flow_angle_arm_take_the_general_evaluation() {
        let oblique = plate(
            SurfaceKind::Rudder,
            0.01,
            Vector3::new(-0.3, 0.0, 0.0),
            Vector3::new(0.2, 0.0, -1.0),
            RotationalFlow::Included,
        );
        assert!(
            oblique
                .pose(0.1, ControlSurface::sin_cos(0.1))
                .plane
                .is_none()
        );
        let eq9 = rudder(Vector3::new(-0.3, 0.0, 0.0), RotationalFlow::Included).with_arm(
            Vector3::new(-0.3, 0.0, 0.0),
            Vector3::new(-0.02, 0.0, 0.0),
            CpArm::FlowAngleEq9,
        );
        assert!(eq9.pose(0.1, ControlSurface::sin_cos(0.1)).plane.is_none());
        assert!(
            rudder(Vector3::new(-0.3, 0.0, 0.0), RotationalFlow::Included)
                .pose(0.1, ControlSurface::sin_cos(0.1))
                .plane
                .is_some()
        );
    }

    /// A flat-plate-like table: C_L = 1.7 sin α cos α·(…), C_D = 0.02 + 1.7 sin² α.
    fn table() -> Table {
        let alpha: Vec<f64> = (0..=90).map(|d| (d as f64).to_radians()).collect();
        let cl = alpha.iter().map(|a| 1.7 * a.sin() * a.cos()).collect();
        let cd = alpha
            .iter()
            .map(|a| 0.02 + 1.7 * a.sin() * a.sin())
            .collect();
        Table::from_columns(
            Path::new("t"),
            "alpha_rad",
            alpha,
            vec![("cl".into(), cl), ("cd".into(), cd)],
            Extrapolation::Clamp,
        )
        .unwrap()
    }

    /// A plate of `table()` with limits ±1 rad, its hinge along `hinge` (normalised).
    fn plate(
        kind: SurfaceKind,
        area_m2: f64,
        r_cp_m: Vector3<f64>,
        hinge: Vector3<f64>,
        rotational_flow: RotationalFlow,
    ) -> ControlSurface {
        ControlSurface::new(params(
            kind,
            area_m2,
            r_cp_m,
            hinge,
            (-1.0, 1.0),
            rotational_flow,
        ))
    }

    fn rudder(r: Vector3<f64>, rotational_flow: RotationalFlow) -> ControlSurface {
        let hinge = Vector3::new(0.0, 0.0, -1.0);
        let kind = SurfaceKind::Rudder;
        ControlSurface::new(params(kind, 0.01, r, hinge, (-0.6, 0.6), rotational_flow))
    }

    /// The rotational flow included or not.
    fn flow(included: bool) -> RotationalFlow {
        if included {
            RotationalFlow::Included
        } else {
            RotationalFlow::Ignored
        }
    }

    /// A surface of `table()` with a fixed centre of pressure `r_cp_m`.
    fn params(
        kind: SurfaceKind,
        area_m2: f64,
        r_cp_m: Vector3<f64>,
        hinge: Vector3<f64>,
        limits_rad: (f64, f64),
        rotational_flow: RotationalFlow,
    ) -> ControlSurfaceParams {
        ControlSurfaceParams {
            name: kind.as_str().into(),
            kind,
            area_m2,
            r_hinge_m: r_cp_m,
            arm_m: Vector3::zeros(),
            arm_rotation: CpArm::Deflection,
            hinge: Unit::new_normalize(hinge),
            coefficients: SurfaceCoefficients {
                table: table(),
                cl_column: 0,
                cd_column: 1,
            },
            limits_rad,
            rotational_flow,
        }
    }

    #[test]
    fn planar_case_matches_paper_equations() {
        // Paper eq. (3)-(9) for u0, v0 > 0, with the lever arms r_x (CP x), r_z (CP z).
        let (rx, rz) = (-0.3, 0.06);
        let s = rudder(Vector3::new(rx, 0.0, rz), RotationalFlow::Ignored);
        let rho = 1000.0;
        for (u, v, delta_deg) in [(2.0, 0.05, 15.0), (1.5, -0.1, 20.0), (1.0, 0.0, 5.0)] {
            let d = f64::to_radians(delta_deg);
            let u0 = u * d.cos() - v * d.sin(); // eq. (3)
            let v0 = u * d.sin() + v * d.cos(); // eq. (4)
            assert!(u0 > 0.0 && v0 > 0.0);
            let alpha = (v0 / u0).atan(); // eq. (5) with the arguments in atan2 order
            let beta = v.atan2(u); // eq. (7), the flow angle
            let q = 0.5 * rho * 0.01 * (u * u + v * v);
            let t = table();
            let (fd, fl) = (q * t.eval(1, alpha), q * t.eval(0, alpha)); // eq. (2)
            let fx = -beta.cos() * fd + beta.sin() * fl; // eq. (8)
            let fy = -beta.sin() * fd - beta.cos() * fl;
            let expected = Vector6::new(fx, fy, 0.0, -fy * rz, fx * rz, fy * rx); // eq. (9), a = 0
            let got = s.loads(d, &Vector3::new(u, v, 0.0), &Vector3::zeros(), rho);
            assert_relative_eq!(got.alpha_rad, alpha, epsilon = 1e-12);
            assert_relative_eq!(got.wrench, expected, epsilon = 1e-12);
        }
    }

    #[test]
    fn zero_angle_of_attack_gives_pure_drag() {
        let s = rudder(Vector3::new(-0.3, 0.0, 0.0), RotationalFlow::Ignored);
        let l = s.loads(0.0, &Vector3::new(2.0, 0.0, 0.0), &Vector3::zeros(), 1000.0);
        assert_eq!(l.alpha_rad, 0.0);
        assert_eq!(l.lift_n, 0.0);
        assert_relative_eq!(
            l.wrench[0],
            -0.5 * 1000.0 * 0.01 * 4.0 * 0.02,
            epsilon = 1e-12
        );
        assert_eq!((l.wrench[1], l.wrench[2]), (0.0, 0.0));
    }

    #[test]
    fn a_still_plate_takes_no_loads() {
        // The in-plane evaluation has no branch for V = 0: the loads must still come out zero,
        // also where v_c² + v_n² underflows, and with the rotational flow on.
        let s = rudder(Vector3::new(-0.3, 0.0, 0.0), RotationalFlow::Included);
        assert!(s.pose(0.2, ControlSurface::sin_cos(0.2)).plane.is_some());
        for v in [0.0, 1e-200, -3e-170] {
            let l = s.loads(0.2, &Vector3::new(v, v, v), &Vector3::zeros(), 1000.0);
            assert_eq!(
                (l.speed_m_s, l.drag_n, l.lift_n),
                (0.0, 0.0, 0.0),
                "v = {v}"
            );
            assert!(
                l.wrench.iter().all(|&w| w == 0.0),
                "v = {v}: {:?}",
                l.wrench
            );
        }
    }

    #[test]
    fn lift_changes_sign_with_deflection_and_drag_opposes_flow() {
        let s = rudder(Vector3::new(-0.3, 0.0, 0.1), RotationalFlow::Included);
        let v = Vector3::new(1.5, 0.2, -0.1);
        let w = Vector3::new(0.1, -0.2, 0.3);
        let plus = s.loads(0.3, &v, &w, 1000.0);
        let minus = s.loads(
            -0.3,
            &v.component_mul(&Vector3::new(1.0, -1.0, 1.0)),
            &w.component_mul(&Vector3::new(-1.0, 1.0, -1.0)),
            1000.0,
        );
        // Mirror image in the x-z plane: the side force flips, the drag does not.
        assert_relative_eq!(plus.wrench[1], -minus.wrench[1], epsilon = 1e-12);
        assert_relative_eq!(plus.wrench[0], minus.wrench[0], epsilon = 1e-12);
        let a = s.loads(0.2, &Vector3::new(2.0, 0.0, 0.0), &Vector3::zeros(), 1000.0);
        let b = s.loads(
            -0.2,
            &Vector3::new(2.0, 0.0, 0.0),
            &Vector3::zeros(),
            1000.0,
        );
        assert!(a.wrench[1] < 0.0 && b.wrench[1] > 0.0, "{a:?} {b:?}");
        // Drag opposes the motion of the centre of pressure: the force does negative work on it,
        // for any deflection and flow direction including reversed flow.
        for k in 0..72 {
            let ang = (k as f64 * 5.0).to_radians();
            let v = Vector3::new(1.2 * ang.cos(), 1.2 * ang.sin(), 0.3);
            for delta in [-0.5, -0.1, 0.0, 0.25, 0.6] {
                let l = s.loads(delta, &v, &w, 1000.0);
                let v_cp = v + w.cross(&s.r_cp_m());
                let v_p = v_cp - s.hinge() * s.hinge().dot(&v_cp);
                let f = Vector3::new(l.wrench[0], l.wrench[1], l.wrench[2]);
                let along = f.dot(&v_p.normalize());
                assert_relative_eq!(along, -l.drag_n, epsilon = 1e-9);
                assert!(l.alpha_rad >= 0.0 && l.alpha_rad <= std::f64::consts::FRAC_PI_2 + 1e-15);
            }
        }
    }

    #[test]
    fn arm_follows_the_plate_or_the_paper_flow_angle() {
        // Flap hinged at x = -0.09 m with a 0.075 m arm aft, hinge +y (the published flap).
        let base = plate(
            SurfaceKind::Flap,
            0.02,
            Vector3::zeros(),
            Vector3::y(),
            RotationalFlow::Ignored,
        );
        let hinge = Vector3::new(-0.09, 0.138, 0.03);
        let arm = Vector3::new(-0.075, 0.0, 0.0);
        let (u, w): (f64, f64) = (1.2, 0.15);
        let v_p = Vector3::new(u, 0.0, w);
        let beta = w.atan2(u);
        // Paper eq. (9): My = Fx (rz + (b/2) sin β) + Fz (rx + (b/2) cos β), i.e. the centre of
        // pressure at x = -(rx + (b/2) cos β), z = rz + (b/2) sin β.
        let eq9 = base
            .clone()
            .with_arm(hinge, arm, CpArm::FlowAngleEq9)
            .r_cp_at(0.3, &v_p);
        assert_relative_eq!(
            eq9,
            Vector3::new(
                -(0.09 + 0.075 * beta.cos()),
                0.138,
                0.03 + 0.075 * beta.sin()
            ),
            epsilon = 1e-15
        );
        // With the plate: a positive flap raises the leading edge (rotation about +y), so the
        // aft arm moves down (+z) by 0.075 sin δ.
        let plate = base
            .with_arm(hinge, arm, CpArm::Deflection)
            .r_cp_at(0.3, &v_p);
        assert_relative_eq!(
            plate,
            Vector3::new(
                -0.09 - 0.075 * 0.3f64.cos(),
                0.138,
                0.03 + 0.075 * 0.3f64.sin()
            ),
            epsilon = 1e-15
        );
    }

    #[test]
    fn rotational_flow_adds_yaw_damping() {
        // A tail rudder at zero deflection, yawing in place: ω × r gives a sway flow at the tail
        // whose lift opposes the rotation.
        let s = rudder(Vector3::new(-0.4, 0.0, 0.0), RotationalFlow::Included);
        let l = s.loads(
            0.0,
            &Vector3::new(1.0, 0.0, 0.0),
            &Vector3::new(0.0, 0.0, 0.5),
            1000.0,
        );
        assert!(l.wrench[5] < 0.0, "{l:?}");
        let off = rudder(Vector3::new(-0.4, 0.0, 0.0), RotationalFlow::Ignored);
        assert_eq!(
            off.loads(
                0.0,
                &Vector3::new(1.0, 0.0, 0.0),
                &Vector3::new(0.0, 0.0, 0.5),
                1000.0
            )
            .wrench[5],
            0.0
        );
    }
}
