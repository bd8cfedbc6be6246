//! Mixers: from controller commands to rotor set-points.
//!
//! - [`Allocation`]: control allocation from the rotor geometry. It maps the wrench command
//!   [collective thrust F, roll torque L, pitch torque M, yaw torque N] to rotor thrusts with
//!   the pseudo-inverse of the effectiveness matrix, and when a rotor would leave its thrust
//!   range it gives up, in this order, yaw torque, then collective thrust, and only then roll
//!   and pitch torque (attitude authority is kept longest).
//! - [`CommandMixer`]: a command-space mixer, rotor output = throttle + Σ coefficient · axis
//!   command, as in the Acutus authors' Simulink model (Puppala et al. 2019).
//!
//! Frames: body FRD, moments about the body origin o_b; F is positive up (along −z_b).

use nalgebra::{DMatrix, Vector3};

/// Fewest rotors an [`Allocation`] accepts (four wrench components need four rotors).
pub const MIN_ROTORS: usize = 4;
/// Most rotors an [`Allocation`] accepts (fixed-size storage: no allocation per tick).
pub use crate::actuators::MAX_ROTORS;

/// Where a rotor sits and how it pushes, in the body frame {b} (FRD).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorGeometry {
    /// Rotor hub position r_i relative to o_b, m, {b}.
    pub position_m: Vector3<f64>,
    /// Unit thrust direction a_i in {b}; `[0, 0, -1]` (up) for a flat multirotor.
    pub axis: Vector3<f64>,
    /// +1 if the rotor spins right-handed about `axis`, −1 otherwise. Its drag torque on
    /// the body is −spin·Q·axis (the reaction opposes the spin).
    pub spin: f64,
    /// Drag torque per thrust κ_i = k_Q / k_T, m (Q = κ·T).
    pub torque_per_thrust_m: f64,
    /// Least thrust the rotor can give, N.
    pub min_thrust_n: f64,
    /// Most thrust the rotor can give, N.
    pub max_thrust_n: f64,
}

impl RotorGeometry {
    /// Checks one rotor (index `i` for the message): finite position, unit axis (to 1e-6),
    /// spin ±1, κ finite and ≥ 0, finite thrust range with min ≤ max.
    fn validate(&self, i: usize) -> Result<(), String> {
        if !self.position_m.iter().all(|v| v.is_finite()) {
            return Err(format!(
                "rotor {i}: position_m must be finite, got {:?}",
                self.position_m.as_slice()
            ));
        }
        let norm = self.axis.norm();
        // NaN compares false with everything: reject it explicitly.
        if (norm - 1.0).abs() > 1e-6 || norm.is_nan() {
            return Err(format!(
                "rotor {i}: axis must be a unit vector (norm 1 ± 1e-6), got {:?} (norm {norm})",
                self.axis.as_slice()
            ));
        }
        if self.spin != 1.0 && self.spin != -1.0 {
            return Err(format!(
                "rotor {i}: spin must be +1 or -1, got {}",
                self.spin
            ));
        }
        let kappa = self.torque_per_thrust_m;
        if !(kappa.is_finite() && kappa >= 0.0) {
            return Err(format!(
                "rotor {i}: torque_per_thrust_m must be finite and >= 0 m, got {kappa}"
            ));
        }
        let (lo, hi) = (self.min_thrust_n, self.max_thrust_n);
        if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
            return Err(format!(
                "rotor {i}: thrust range must be finite with min_thrust_n <= max_thrust_n, got [{lo}, {hi}] N"
            ));
        }
        Ok(())
    }

    /// The rotor's column of the effectiveness matrix: the wrench [F, L, M, N] of unit thrust.
    ///
    /// ```text
    /// f_i = T_i·a_i
    /// [L M N]ᵀ = r_i × (T_i·a_i) − spin_i·κ_i·T_i·a_i
    /// F = −f_i,z  (positive up)
    /// ```
    pub fn effectiveness(&self) -> [f64; 4] {
        let a = self.axis;
        let tau = self.position_m.cross(&a) - self.spin * self.torque_per_thrust_m * a;
        [-a.z, tau.x, tau.y, tau.z]
    }
}

/// What [`Allocation::allocate`] gave up to stay within the rotors' thrust ranges.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Saturation {
    /// Fraction of the commanded yaw torque delivered, in [0, 1].
    pub yaw_scaled: f64,
    /// Delivered minus commanded collective thrust, N (negative: reduced).
    pub collective_shift_n: f64,
    /// Fraction of the commanded roll and pitch torques delivered (same factor for both, so
    /// the torque direction is kept), in [0, 1].
    pub attitude_scaled: f64,
    /// Whether a thrust still had to be clipped at the end (only when even zero attitude
    /// torque fits no collective thrust).
    pub clamped: bool,
}

impl Saturation {
    /// Nothing given up.
    pub const NONE: Saturation = Saturation {
        yaw_scaled: 1.0,
        collective_shift_n: 0.0,
        attitude_scaled: 1.0,
        clamped: false,
    };

    /// Whether anything was given up.
    pub fn is_saturated(&self) -> bool {
        *self != Self::NONE
    }
}

/// Control allocation for 4 to 8 rotors: the rotor thrusts for a wrench command, giving up
/// yaw, then collective thrust, then roll and pitch when a rotor saturates.
///
/// The effectiveness matrix B (4×n) maps rotor thrusts T (N) to the wrench
/// w = [F, L, M, N] (N, N·m, N·m, N·m), column i from [`RotorGeometry::effectiveness`]:
///
/// ```text
/// w = B·T,        T = B⁺·w        (B⁺ = Bᵀ(B·Bᵀ)⁻¹, from the SVD at construction)
/// ```
/// For a flat rotor (a_i = −z) at (x_i, y_i): F = T, L = −y_i·T, M = x_i·T, N = spin_i·κ_i·T.
/// A positive roll torque (starboard down) thus needs more thrust on the port (y < 0) rotors,
/// a positive pitch torque (nose up) more on the front (x > 0) ones.
#[derive(Debug, Clone, PartialEq)]
pub struct Allocation {
    n: usize,
    b: [[f64; MAX_ROTORS]; 4],
    b_pinv: [[f64; 4]; MAX_ROTORS],
    min_n: [f64; MAX_ROTORS],
    max_n: [f64; MAX_ROTORS],
    tol_n: f64,
}

/// A yaw fraction this close to 1 is the full yaw command (rounding of B⁺ products).
const ALPHA_ROUNDING: f64 = 1e-12;

/// Bisection steps for the attitude scale: 2^-60 is below f64 resolution on [0, 1].
const BISECTION_STEPS: usize = 60;

impl Allocation {
    /// Builds B from the rotors, checks them ([`MIN_ROTORS`] ≤ n ≤ [`MAX_ROTORS`], each rotor
    /// valid) and computes B⁺ by SVD. Fails if rank B < 4, i.e. some wrench cannot be
    /// produced: for example, flat rotors all spinning the same way tie the yaw torque to the
    /// collective thrust, and rotors all on the x axis give no roll torque.
    pub fn new(rotors: &[RotorGeometry]) -> Result<Self, String> {
        let n = rotors.len();
        if !(MIN_ROTORS..=MAX_ROTORS).contains(&n) {
            return Err(format!(
                "allocation needs {MIN_ROTORS} to {MAX_ROTORS} rotors, got {n}"
            ));
        }
        let mut b = [[0.0; MAX_ROTORS]; 4];
        let mut min_n = [0.0; MAX_ROTORS];
        let mut max_n = [0.0; MAX_ROTORS];
        let mut bound = 1.0_f64;
        for (i, rotor) in rotors.iter().enumerate() {
            rotor.validate(i)?;
            for (row, v) in rotor.effectiveness().into_iter().enumerate() {
                b[row][i] = v;
            }
            min_n[i] = rotor.min_thrust_n;
            max_n[i] = rotor.max_thrust_n;
            bound = bound
                .max(rotor.min_thrust_n.abs())
                .max(rotor.max_thrust_n.abs());
        }
        let bd = DMatrix::from_fn(4, n, |r, c| b[r][c]);
        let svd = bd.svd(true, true);
        let sigma_max = svd.singular_values.max();
        // Relative rank threshold: singular values below 1e-9·σ_max are rounding noise.
        let eps = 1e-9 * sigma_max;
        let rank = svd.rank(eps);
        if rank < 4 {
            return Err(format!(
                "the rotor effectiveness matrix has rank {rank} < 4 (singular values {:?}): \
                 the rotors cannot produce every combination of thrust, roll, pitch and yaw torque",
                svd.singular_values.as_slice()
            ));
        }
        let pinv = svd
            .pseudo_inverse(eps)
            .map_err(|e| format!("pseudo-inverse of the effectiveness matrix failed: {e}"))?;
        let mut b_pinv = [[0.0; 4]; MAX_ROTORS];
        for (i, row) in b_pinv.iter_mut().enumerate().take(n) {
            for (j, v) in row.iter_mut().enumerate() {
                *v = pinv[(i, j)];
            }
        }
        Ok(Self {
            n,
            b,
            b_pinv,
            min_n,
            max_n,
            // Feasibility slack: 1e-12 of the largest thrust bound, far below any physical
            // thrust resolution and ~1000x the rounding of B⁺ products, absorbs the rounding of
            // a thrust placed exactly on a bound.
            tol_n: 1e-12 * bound,
        })
    }

    /// Number of rotors n.
    pub fn rotor_count(&self) -> usize {
        self.n
    }

    /// Thrust range [min, max] of rotor `i`, N.
    pub fn thrust_range_n(&self, i: usize) -> (f64, f64) {
        (self.min_n[i], self.max_n[i])
    }

    /// The effectiveness matrix B (4×n). Allocates: not for the per-tick path.
    pub fn effectiveness(&self) -> DMatrix<f64> {
        DMatrix::from_fn(4, self.n, |r, c| self.b[r][c])
    }

    /// The pseudo-inverse B⁺ (n×4). Allocates: not for the per-tick path.
    pub fn pseudo_inverse(&self) -> DMatrix<f64> {
        DMatrix::from_fn(self.n, 4, |r, c| self.b_pinv[r][c])
    }

    /// The wrench of rotor thrusts, w = B·T: [F (N, up), L, M, N (N·m about o_b, {b})].
    ///
    /// # Panics
    /// If `thrusts.len()` is not the rotor count (a programming error).
    pub fn wrench(&self, thrusts: &[f64]) -> [f64; 4] {
        assert_eq!(thrusts.len(), self.n, "one thrust per rotor");
        let mut w = [0.0; 4];
        for (row, wr) in self.b.iter().zip(w.iter_mut()) {
            *wr = row.iter().zip(thrusts).map(|(b, t)| b * t).sum();
        }
        w
    }

    /// The interval of s with min_i ≤ base_i + s·dir_i ≤ max_i for every rotor, or `None` if
    /// empty. An interval that is empty by less than the slack (in thrust) collapses to its
    /// midpoint, so that a point placed exactly on a bound by an earlier step stays feasible
    /// despite rounding; the bounds themselves are never widened.
    fn interval(&self, base: &[f64; MAX_ROTORS], dir: &[f64; MAX_ROTORS]) -> Option<(f64, f64)> {
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        let mut d_max = 0.0_f64;
        for i in 0..self.n {
            let (a, b) = (self.min_n[i] - base[i], self.max_n[i] - base[i]);
            let d = dir[i];
            if d == 0.0 {
                if a > self.tol_n || b < -self.tol_n {
                    return None;
                }
            } else if d > 0.0 {
                lo = lo.max(a / d);
                hi = hi.min(b / d);
            } else {
                lo = lo.max(b / d);
                hi = hi.min(a / d);
            }
            d_max = d_max.max(d.abs());
        }
        if lo <= hi {
            Some((lo, hi))
        } else if (lo - hi) * d_max <= self.tol_n {
            let mid = 0.5 * (lo + hi);
            Some((mid, mid))
        } else {
            None
        }
    }

    /// Rotor thrusts (N) for the wrench command `[F (N, up), L, M, N (N·m)]`, written to
    /// `out` (length n), with saturation handling that keeps roll and pitch longest.
    ///
    /// ```text
    /// T = B⁺·[F, L, M, N]ᵀ = F·b_F + (L·b_L + M·b_M) + N·b_N       (b_* columns of B⁺)
    /// ```
    /// If T leaves [min_i, max_i]:
    /// 1. keep F, L, M and deliver the largest yaw fraction α ∈ [0, 1] that fits;
    /// 2. if none fits, set yaw to 0 and move F to the nearest value F' at which roll and pitch
    ///    fit (down if a rotor exceeds its maximum, up if one is below its minimum), then add
    ///    back the largest yaw fraction that fits at F';
    /// 3. if no F' fits, scale roll and pitch by the largest β ∈ [0, 1] for which some F' fits
    ///    (bisection), take the nearest such F', add yaw as in 2;
    /// 4. clip what is still out of range (only if β = 0 does not fit either).
    ///
    /// The search stays in the range of B⁺ (no null-space redistribution for n > 4). The
    /// priorities follow the usual multirotor practice (M. Faessler, D. Falanga,
    /// D. Scaramuzza, "Thrust mixing, saturation, and body-rate control for accurate
    /// aggressive quadrotor flight", IEEE RA-L 2(2), 2017; PX4 "sequential desaturation").
    /// No allocation.
    ///
    /// # Panics
    /// If `out.len()` is not the rotor count (a programming error).
    pub fn allocate(&self, command: [f64; 4], out: &mut [f64]) -> Saturation {
        assert_eq!(out.len(), self.n, "one output per rotor");
        let n = self.n;
        let [f, l, m, yaw] = command;
        let mut col_f = [0.0; MAX_ROTORS];
        let mut rp = [0.0; MAX_ROTORS];
        let mut y = [0.0; MAX_ROTORS];
        let mut base = [0.0; MAX_ROTORS];
        for i in 0..n {
            let p = &self.b_pinv[i];
            col_f[i] = p[0];
            rp[i] = p[1] * l + p[2] * m;
            y[i] = p[3] * yaw;
            base[i] = f * col_f[i] + rp[i];
        }
        let finish = |base: &[f64; MAX_ROTORS], alpha: f64, out: &mut [f64]| -> bool {
            let mut clamped = false;
            for i in 0..n {
                let t = base[i] + alpha * y[i];
                let c = t.clamp(self.min_n[i], self.max_n[i]);
                clamped |= (t - c).abs() > self.tol_n;
                out[i] = c;
            }
            clamped
        };

        // Step 1: full command, or the largest yaw fraction at the commanded F, L, M.
        if let Some((a_lo, a_hi)) = self.interval(&base, &y)
            && a_lo <= 1.0
            && a_hi >= 0.0
        {
            // Within rounding of the full command counts as the full command.
            let alpha = if a_hi >= 1.0 - ALPHA_ROUNDING {
                1.0
            } else {
                a_hi.max(0.0)
            };
            let clamped = finish(&base, alpha, out);
            return Saturation {
                yaw_scaled: alpha,
                clamped,
                ..Saturation::NONE
            };
        }

        // Steps 2 and 3: the attitude scale β and nearest collective F' without yaw.
        let (beta, f_new) = match self.interval(&rp, &col_f) {
            Some((f_lo, f_hi)) => (1.0, f.clamp(f_lo, f_hi)),
            None => {
                let mut scaled = [0.0; MAX_ROTORS];
                let zero = [0.0; MAX_ROTORS];
                match self.interval(&zero, &col_f) {
                    // Not even zero attitude torque fits: give it up and clip (step 4).
                    None => (0.0, f),
                    Some(_) => {
                        let (mut ok, mut bad) = (0.0, 1.0);
                        for _ in 0..BISECTION_STEPS {
                            let mid = 0.5 * (ok + bad);
                            for i in 0..n {
                                scaled[i] = mid * rp[i];
                            }
                            if self.interval(&scaled, &col_f).is_some() {
                                ok = mid;
                            } else {
                                bad = mid;
                            }
                        }
                        for i in 0..n {
                            scaled[i] = ok * rp[i];
                        }
                        let (f_lo, f_hi) = self
                            .interval(&scaled, &col_f)
                            .expect("the bisection keeps a feasible lower end");
                        (ok, f.clamp(f_lo, f_hi))
                    }
                }
            }
        };
        for i in 0..n {
            base[i] = beta * rp[i] + f_new * col_f[i];
        }
        let alpha = match self.interval(&base, &y) {
            Some((a_lo, a_hi)) if a_lo <= 1.0 && a_hi >= 0.0 => a_hi.clamp(0.0, 1.0),
            _ => 0.0,
        };
        let clamped = finish(&base, alpha, out);
        Saturation {
            yaw_scaled: alpha,
            collective_shift_n: f_new - f,
            attitude_scaled: beta,
            clamped,
        }
    }
}

/// Command-space mixer: each rotor's output is the throttle plus a weighted sum of the
/// roll, pitch and yaw commands, then clipped.
///
/// ```text
/// out_i = c_i0·throttle + scale·(c_i1·roll + c_i2·pitch + c_i3·yaw)
/// out_i = min(out_i, max_output), then max(out_i, min_output)      (each limit optional)
/// ```
/// Units are the model's own (the Acutus Simulink model mixes in rpm with `scale` 6270 and
/// clips above only, at 6270 rpm; Puppala et al. 2019). The coefficients carry the rotor
/// layout's signs, e.g. a pitch coefficient +1 on the front rotors and −1 on the rear.
///
/// ```
/// use acutus::control::CommandMixer;
/// // Two-rotor example: pitch raises the front rotor and lowers the rear one.
/// let mixer = CommandMixer {
///     rows: vec![[1.0, 0.0, 1.0, 0.0], [1.0, 0.0, -1.0, 0.0]],
///     scale: 100.0,
///     max_output: Some(550.0),
///     min_output: None,
/// };
/// let mut out = [0.0; 2];
/// mixer.mix(500.0, 0.0, 0.75, 0.0, &mut out);
/// assert_eq!(out, [550.0, 425.0]); // 575 clipped to 550
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct CommandMixer {
    /// Per rotor, the coefficients on [throttle, roll, pitch, yaw].
    pub rows: Vec<[f64; 4]>,
    /// Factor on the roll, pitch and yaw terms (not on the throttle).
    pub scale: f64,
    /// Upper clip of each output, if any.
    pub max_output: Option<f64>,
    /// Lower clip of each output, if any.
    pub min_output: Option<f64>,
}

impl CommandMixer {
    /// Checks that every coefficient, the scale and the limits are finite and that
    /// min ≤ max when both are given.
    pub fn validate(&self) -> Result<(), String> {
        for (i, row) in self.rows.iter().enumerate() {
            if !row.iter().all(|c| c.is_finite()) {
                return Err(format!("mixer row {i} must be finite, got {row:?}"));
            }
        }
        if !self.scale.is_finite() {
            return Err(format!("mixer scale must be finite, got {}", self.scale));
        }
        for (name, v) in [
            ("max_output", self.max_output),
            ("min_output", self.min_output),
        ] {
            if let Some(v) = v
                && !v.is_finite()
            {
                return Err(format!("mixer {name} must be finite, got {v}"));
            }
        }
        if let (Some(lo), Some(hi)) = (self.min_output, self.max_output)
            && lo > hi
        {
            return Err(format!(
                "mixer min_output must be <= max_output, got {lo} > {hi}"
            ));
        }
        Ok(())
    }

    /// Mixes one command into `out` (one entry per row; see the type docs). No allocation.
    ///
    /// # Panics
    /// If `out.len()` differs from the number of rows (a programming error).
    pub fn mix(&self, throttle: f64, roll: f64, pitch: f64, yaw: f64, out: &mut [f64]) {
        assert_eq!(out.len(), self.rows.len(), "one output per mixer row");
        for (row, o) in self.rows.iter().zip(out.iter_mut()) {
            let mut v =
                row[0] * throttle + self.scale * (row[1] * roll + row[2] * pitch + row[3] * yaw);
            if let Some(hi) = self.max_output {
                v = v.min(hi);
            }
            if let Some(lo) = self.min_output {
                v = v.max(lo);
            }
            *o = v;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Half the diagonal of the X quad's arm square: arm 0.25 m at 45°.
    const A_M: f64 = 0.176_776_695_296_636_9; // 0.25 / √2
    const KAPPA_M: f64 = 0.02;
    const MAX_N: f64 = 10.0;

    /// Symmetric X quad: FR, BL spin +1 (right-handed about up), FL, BR spin −1.
    /// Order FR, BL, FL, BR.
    fn x_quad() -> Vec<RotorGeometry> {
        let r = |x: f64, y: f64, spin: f64| RotorGeometry {
            position_m: Vector3::new(x, y, 0.0),
            axis: Vector3::new(0.0, 0.0, -1.0),
            spin,
            torque_per_thrust_m: KAPPA_M,
            min_thrust_n: 0.0,
            max_thrust_n: MAX_N,
        };
        vec![
            r(A_M, A_M, 1.0),
            r(-A_M, -A_M, 1.0),
            r(A_M, -A_M, -1.0),
            r(-A_M, A_M, -1.0),
        ]
    }
    const FR: usize = 0;
    const BL: usize = 1;
    const FL: usize = 2;
    const BR: usize = 3;

    #[test]
    fn b_times_pinv_is_identity() {
        let alloc = Allocation::new(&x_quad()).unwrap();
        let prod = alloc.effectiveness() * alloc.pseudo_inverse();
        // SVD of a well-conditioned 4x4 (condition ≈ 1/κ·… ≈ 25): rounding ≈ 1e-15.
        assert_relative_eq!(prod, DMatrix::identity(4, 4), epsilon = 1e-12);
    }

    #[test]
    fn pure_collective_gives_equal_thrusts() {
        let alloc = Allocation::new(&x_quad()).unwrap();
        let mut t = [0.0; 4];
        let sat = alloc.allocate([20.0, 0.0, 0.0, 0.0], &mut t);
        assert_eq!(sat, Saturation::NONE);
        for ti in t {
            assert_relative_eq!(ti, 5.0, epsilon = 1e-12); // rounding of B⁺
        }
    }

    #[test]
    fn roll_and_pitch_signs_follow_r_cross_f() {
        // F = −T ẑ at r = (x, y, 0): r × F = (−y·T, x·T, 0). Positive roll L (starboard down)
        // thus needs more thrust at y < 0 (port), positive pitch M (nose up) more at x > 0.
        let alloc = Allocation::new(&x_quad()).unwrap();
        let mut t = [0.0; 4];
        alloc.allocate([20.0, 0.4, 0.0, 0.0], &mut t);
        let dt = 0.4 / (4.0 * A_M); // each rotor's share: L / (4·|y|)
        assert_relative_eq!(t[FL], 5.0 + dt, epsilon = 1e-12);
        assert_relative_eq!(t[BL], 5.0 + dt, epsilon = 1e-12);
        assert_relative_eq!(t[FR], 5.0 - dt, epsilon = 1e-12);
        assert_relative_eq!(t[BR], 5.0 - dt, epsilon = 1e-12);
        alloc.allocate([20.0, 0.0, 0.4, 0.0], &mut t);
        assert!(
            t[FL] > 5.0 && t[FR] > 5.0 && t[BL] < 5.0 && t[BR] < 5.0,
            "{t:?}"
        );
        let w = alloc.wrench(&t);
        assert_relative_eq!(w[2], 0.4, epsilon = 1e-12);
    }

    #[test]
    fn drag_torque_opposes_spin() {
        // A rotor spinning right-handed about its axis (spin +1) is pushed back: its torque
        // along the axis is −spin·κ·T. With the axis up (−z) that is +spin·κ·T about +z
        // (FRD: nose right).
        for axis_z in [-1.0, 1.0] {
            for spin in [-1.0, 1.0] {
                let rotor = RotorGeometry {
                    position_m: Vector3::zeros(),
                    axis: Vector3::new(0.0, 0.0, axis_z),
                    spin,
                    torque_per_thrust_m: KAPPA_M,
                    min_thrust_n: 0.0,
                    max_thrust_n: MAX_N,
                };
                let col = rotor.effectiveness();
                let along_axis = col[3] * axis_z;
                assert_eq!(along_axis, -spin * KAPPA_M);
            }
        }
        // And through the allocator: a positive yaw command speeds up the spin +1 rotors.
        let alloc = Allocation::new(&x_quad()).unwrap();
        let mut t = [0.0; 4];
        alloc.allocate([20.0, 0.0, 0.0, 0.05], &mut t);
        let dt = 0.05 / (4.0 * KAPPA_M);
        assert_relative_eq!(t[FR], 5.0 + dt, epsilon = 1e-12);
        assert_relative_eq!(t[FL], 5.0 - dt, epsilon = 1e-12);
    }

    #[test]
    fn yaw_is_given_up_before_collective() {
        let alloc = Allocation::new(&x_quad()).unwrap();
        let mut t = [0.0; 4];
        // Unconstrained: BL = 9 + 0.707 + 1.25 > 10. Without yaw the port rotors sit at 9.707,
        // so only yaw has to go: α = (10 − 9.707) / 1.25.
        let cmd = [36.0, 0.5, 0.0, 0.1];
        let sat = alloc.allocate(cmd, &mut t);
        let d_roll = 0.5 / (4.0 * A_M);
        let alpha = (MAX_N - 9.0 - d_roll) / (0.1 / (4.0 * KAPPA_M));
        // The exact optimum of a one-variable linear program: only rounding (~1e-15) separates
        // them; 1e-10 leaves room for the 1e-11 N feasibility slack divided by 1.25 N.
        assert_relative_eq!(sat.yaw_scaled, alpha, epsilon = 1e-10);
        assert_eq!(sat.collective_shift_n, 0.0);
        assert_eq!(sat.attitude_scaled, 1.0);
        assert!(!sat.clamped);
        let w = alloc.wrench(&t);
        assert_relative_eq!(w[0], 36.0, epsilon = 1e-12);
        assert_relative_eq!(w[1], 0.5, epsilon = 1e-12);
        assert_relative_eq!(w[2], 0.0, epsilon = 1e-12);
        assert_relative_eq!(w[3], alpha * 0.1, epsilon = 1e-11);
        assert_relative_eq!(t[BL], MAX_N, epsilon = 1e-11); // at its bound, within the slack
    }

    #[test]
    fn yaw_that_relieves_the_saturated_rotor_keeps_the_collective() {
        let alloc = Allocation::new(&x_quad()).unwrap();
        let mut t = [0.0; 4];
        // Roll and pitch of 0.6 N per rotor each: FL = 9 + 1.2 > 10 without yaw, FR = BL = 9.
        // A positive yaw (FR, BL up, FL, BR down by d) fits for d in [0.2, 1.0] N, i.e. 16 % to
        // 80 % of the 1.25 N the command asks. The largest, 80 %, is kept at F = 36 N: moving
        // the collective is not needed (it would allow 96 % yaw at F = 35.2 N instead).
        let (l, m) = (0.6 * 4.0 * A_M, 0.6 * 4.0 * A_M);
        let sat = alloc.allocate([36.0, l, m, 0.1], &mut t);
        assert_eq!(sat.collective_shift_n, 0.0);
        assert_eq!(sat.attitude_scaled, 1.0);
        assert_relative_eq!(sat.yaw_scaled, 0.8, epsilon = 1e-10); // slack / 1.25 N
        let w = alloc.wrench(&t);
        assert_relative_eq!(w[0], 36.0, epsilon = 1e-12); // rounding of B·B⁺
        assert_relative_eq!(w[1], l, epsilon = 1e-12);
        assert_relative_eq!(w[2], m, epsilon = 1e-12);
        assert_relative_eq!(t[FR], MAX_N, epsilon = 1e-10);
    }

    #[test]
    fn too_much_thrust_keeps_roll_pitch_and_cuts_collective() {
        let alloc = Allocation::new(&x_quad()).unwrap();
        let mut t = [0.0; 4];
        // Port rotors would need 9.5 + 0.707 > 10 even without yaw: the collective drops by
        // 4·0.207 N; at that collective the port rotors are at max, and yaw (which would raise
        // BL) cannot come back.
        let cmd = [38.0, 0.5, 0.2, 0.1];
        let sat = alloc.allocate(cmd, &mut t);
        let d_roll = 0.5 / (4.0 * A_M);
        let d_pitch = 0.2 / (4.0 * A_M);
        let f_new = 4.0 * (MAX_N - d_roll - d_pitch); // FL has both roll and pitch increments
        let w = alloc.wrench(&t);
        // Roll and pitch exact (rounding ~1e-15); F reduced to the largest feasible value
        // (within the 1e-11 N slack per rotor, 4e-11 N on F).
        assert_relative_eq!(w[1], 0.5, epsilon = 1e-12);
        assert_relative_eq!(w[2], 0.2, epsilon = 1e-12);
        assert_relative_eq!(w[0], f_new, epsilon = 1e-10);
        assert_relative_eq!(sat.collective_shift_n, f_new - 38.0, epsilon = 1e-10);
        assert!(sat.collective_shift_n < 0.0);
        assert_eq!(sat.attitude_scaled, 1.0);
        // Yaw comes back only as far as it fits at the reduced collective: BL is the limit.
        let bl = f_new / 4.0 + d_roll - d_pitch;
        let alpha = (MAX_N - bl) / (0.1 / (4.0 * KAPPA_M));
        assert!(alpha < 1.0);
        assert_relative_eq!(sat.yaw_scaled, alpha, epsilon = 1e-10); // slack / 1.25 N
        assert_relative_eq!(w[3], alpha * 0.1, epsilon = 1e-11);
        assert!(t.iter().all(|&ti| (0.0..=MAX_N).contains(&ti)), "{t:?}");
        assert!(!sat.clamped);
    }

    #[test]
    fn too_little_thrust_raises_collective() {
        let alloc = Allocation::new(&x_quad()).unwrap();
        let mut t = [0.0; 4];
        // Starboard rotors would go below 0 at F = 1 N with L = 0.5 N m: F rises to 4·0.707.
        let sat = alloc.allocate([1.0, 0.5, 0.0, 0.0], &mut t);
        let d_roll = 0.5 / (4.0 * A_M);
        // Up to the 1e-11 N slack per rotor.
        assert_relative_eq!(sat.collective_shift_n, 4.0 * d_roll - 1.0, epsilon = 1e-10);
        assert_relative_eq!(alloc.wrench(&t)[1], 0.5, epsilon = 1e-12);
        assert_eq!(sat.attitude_scaled, 1.0);
    }

    #[test]
    fn roll_pitch_scaled_only_when_no_collective_fits() {
        let alloc = Allocation::new(&x_quad()).unwrap();
        let mut t = [0.0; 4];
        // L = 5 N m needs ±7.07 N about the mean: a spread of 14.1 N > the 10 N range, so roll
        // is scaled to β = 10 / 14.14 and F' = 20 N (port at 10, starboard at 0).
        let sat = alloc.allocate([30.0, 5.0, 0.0, 0.0], &mut t);
        let beta = MAX_N / (2.0 * 5.0 / (4.0 * A_M));
        // Bisection to 2^-60, but "feasible" admits the 1e-11 N slack on a 14 N spread:
        // β may exceed the exact value by ~1e-12.
        assert_relative_eq!(sat.attitude_scaled, beta, epsilon = 1e-11);
        assert_relative_eq!(sat.collective_shift_n, 20.0 - 30.0, epsilon = 1e-10);
        assert!(!sat.clamped);
        let w = alloc.wrench(&t);
        assert_relative_eq!(w[1], beta * 5.0, epsilon = 1e-10);
        assert_relative_eq!(t[FL], MAX_N, epsilon = 1e-10);
        assert_relative_eq!(t[FR], 0.0, epsilon = 1e-10);
    }

    #[test]
    fn hexarotor_allocates_and_inverts() {
        // Flat hexagon, alternating spins, arm 0.3 m.
        let rotors: Vec<RotorGeometry> = (0..6)
            .map(|k| {
                let ang = std::f64::consts::FRAC_PI_3 * k as f64 + std::f64::consts::FRAC_PI_6;
                RotorGeometry {
                    position_m: Vector3::new(0.3 * ang.cos(), 0.3 * ang.sin(), 0.0),
                    axis: Vector3::new(0.0, 0.0, -1.0),
                    spin: if k % 2 == 0 { 1.0 } else { -1.0 },
                    torque_per_thrust_m: KAPPA_M,
                    min_thrust_n: 0.0,
                    max_thrust_n: MAX_N,
                }
            })
            .collect();
        let alloc = Allocation::new(&rotors).unwrap();
        let cmd = [25.0, 0.3, -0.2, 0.05];
        let mut t = [0.0; 6];
        assert_eq!(alloc.allocate(cmd, &mut t), Saturation::NONE);
        let w = alloc.wrench(&t);
        for (wi, ci) in w.iter().zip(cmd) {
            assert_relative_eq!(*wi, ci, epsilon = 1e-12); // B·B⁺ = I up to rounding
        }
    }

    #[test]
    fn allocation_rejects_bad_geometry() {
        let mut q = x_quad();
        assert!(Allocation::new(&q[..3]).unwrap_err().contains("got 3"));
        // Same spin everywhere: N = κ·ΣT = κ·F, so the yaw row is parallel to the thrust row.
        for r in q.iter_mut() {
            r.spin = 1.0;
        }
        assert!(Allocation::new(&q).unwrap_err().contains("rank 3"));
        let mut q = x_quad();
        q[2].axis = Vector3::new(0.0, 0.0, -2.0);
        assert!(Allocation::new(&q).unwrap_err().contains("rotor 2: axis"));
        let mut q = x_quad();
        q[1].spin = 0.5;
        assert!(Allocation::new(&q).unwrap_err().contains("rotor 1: spin"));
        let mut q = x_quad();
        q[3].max_thrust_n = -1.0;
        assert!(
            Allocation::new(&q)
                .unwrap_err()
                .contains("rotor 3: thrust range")
        );
    }

    #[test]
    fn command_mixer_matches_hand_values() {
        // Acutus-like layout FL, FR, BL, BR: pitch +1 front, −1 rear; roll and yaw
        // coefficients with per-rotor signs (values here are arbitrary).
        let mixer = CommandMixer {
            rows: vec![
                [1.0, 0.5, 1.0, -0.2],
                [1.0, -0.5, 1.0, 0.2],
                [1.0, 0.5, -1.0, 0.2],
                [1.0, -0.5, -1.0, -0.2],
            ],
            scale: 1000.0,
            max_output: Some(5000.0),
            min_output: None,
        };
        mixer.validate().unwrap();
        let mut out = [0.0; 4];
        mixer.mix(4000.0, 0.2, 0.5, 0.5, &mut out);
        // FL: 4000 + 1000·(0.1 + 0.5 − 0.1) = 4500; FR: 4000 + 1000·(−0.1 + 0.5 + 0.1) = 4500;
        // BL: 4000 + 1000·(0.1 − 0.5 + 0.1) = 3700; BR: 4000 + 1000·(−0.1 − 0.5 − 0.1) = 3300.
        assert_relative_eq!(out[0], 4500.0, epsilon = 1e-9);
        assert_relative_eq!(out[1], 4500.0, epsilon = 1e-9);
        assert_relative_eq!(out[2], 3700.0, epsilon = 1e-9);
        assert_relative_eq!(out[3], 3300.0, epsilon = 1e-9);
        // Upper clip: FL 4800 + 1000·(0.5 + 0.5 − 0.1) = 5700 → 5000. No lower clip: BR at
        // throttle 0 is 1000·(−0.5 − 1 − 0.1) = −1600 and stays.
        mixer.mix(4800.0, 1.0, 0.5, 0.5, &mut out);
        assert_eq!(out[0], 5000.0);
        mixer.mix(0.0, 1.0, 1.0, 0.5, &mut out);
        assert_relative_eq!(out[3], -1600.0, epsilon = 1e-9);
        let with_min = CommandMixer {
            min_output: Some(0.0),
            ..mixer.clone()
        };
        with_min.mix(0.0, 1.0, 1.0, 0.5, &mut out);
        assert_eq!(out[3], 0.0);
        let bad = CommandMixer {
            min_output: Some(10.0),
            max_output: Some(1.0),
            ..mixer
        };
        assert!(bad.validate().unwrap_err().contains("min_output"));
    }
}
