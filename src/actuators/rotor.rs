//! An aerial rotor: thrust and drag torque from its speed, motor lag, gyroscopic effect.

use crate::math::Table;
use nalgebra::{Unit, Vector3, Vector6};

/// How a rotor's thrust and drag torque depend on its speed ω (rad/s).
#[derive(Debug, Clone)]
pub enum RotorCurve {
    /// T = k_T ω², Q = k_Q ω² (momentum theory with constant coefficients).
    Quadratic {
        /// k_T, N·s².
        k_t: f64,
        /// k_Q, N·m·s².
        k_q: f64,
    },
    /// T(ω), Q(ω) from tables over rotor speed (x in rad/s after conversion from rpm).
    Tables {
        /// Thrust table, column 0 in N.
        thrust: Box<Table>,
        /// Drag-torque table, column 0 in N·m.
        torque: Box<Table>,
    },
}

/// A rotor at `r` (m, {b}) pushing along the unit `axis` ({b}; [0, 0, -1] for a rotor lifting
/// a level vehicle), spinning right-handed about `axis` when `spin = +1` (left-handed for -1).
///
/// ```text
/// F = T(ω) â,   τ = r × F - spin·Q(ω) â          (the drag torque opposes the rotor's spin)
/// h = J_r spin ω â                                 angular momentum of the rotor
/// τ_gyro = -ω_b × Σ h_i                            Bouabdallah et al. 2004; paper eq. (11b)
/// ```
/// For four rotors on a common axis with spins -1, +1, -1, +1, Σ h = J_r (Ω2 + Ω4 - Ω1 - Ω3) â:
/// the paper's net rotor speed Ω. The commanded speed is limited to [ω_min, ω_max]; with a motor
/// time constant T_m > 0 the speed follows the command through `ω̇ = (ω_cmd - ω)/T_m`.
#[derive(Debug, Clone)]
pub struct Rotor {
    name: String,
    r_m: Vector3<f64>,
    axis: Unit<Vector3<f64>>,
    spin: f64,
    curve: RotorCurve,
    min_speed_rad_s: f64,
    max_speed_rad_s: f64,
    time_constant_s: f64,
    // 1 / T_m (0 without a lag), for the lag's derivative.
    inv_time_constant: f64,
    inertia_kg_m2: f64,
}

impl Rotor {
    /// Builds a rotor from checked values (spin ±1, 0 ≤ ω_min ≤ ω_max, T_m ≥ 0, J_r ≥ 0).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        name: impl Into<String>,
        r_m: Vector3<f64>,
        axis: Unit<Vector3<f64>>,
        spin: f64,
        curve: RotorCurve,
        (min_speed_rad_s, max_speed_rad_s): (f64, f64),
        time_constant_s: f64,
        inertia_kg_m2: f64,
    ) -> Self {
        Self {
            name: name.into(),
            r_m,
            axis,
            spin,
            curve,
            min_speed_rad_s,
            max_speed_rad_s,
            time_constant_s,
            inv_time_constant: if time_constant_s > 0.0 {
                1.0 / time_constant_s
            } else {
                0.0
            },
            inertia_kg_m2,
        }
    }

    /// The rotor's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Position in {b}, m.
    pub fn r_m(&self) -> Vector3<f64> {
        self.r_m
    }

    /// Thrust axis (unit, {b}).
    pub fn axis(&self) -> Vector3<f64> {
        self.axis.into_inner()
    }

    /// Spin sense about the axis: +1 right-handed, -1 left-handed.
    pub fn spin(&self) -> f64 {
        self.spin
    }

    /// Speed limits (ω_min, ω_max), rad/s.
    pub fn speed_limits_rad_s(&self) -> (f64, f64) {
        (self.min_speed_rad_s, self.max_speed_rad_s)
    }

    /// Motor time constant T_m, s (0: none).
    pub fn time_constant_s(&self) -> f64 {
        self.time_constant_s
    }

    /// 1 / T_m, 1/s (0 without a lag): the lag's derivative is (command - state) / T_m.
    #[inline]
    pub(crate) fn inv_time_constant(&self) -> f64 {
        self.inv_time_constant
    }

    /// Rotor inertia J_r about its axis, kg·m².
    pub fn inertia_kg_m2(&self) -> f64 {
        self.inertia_kg_m2
    }

    /// The thrust/torque curve.
    pub fn curve(&self) -> &RotorCurve {
        &self.curve
    }

    /// Limits a speed command, rad/s.
    #[inline]
    pub fn clamp(&self, omega: f64) -> f64 {
        omega.clamp(self.min_speed_rad_s, self.max_speed_rad_s)
    }

    /// Thrust T (N) and drag torque Q (N·m) at speed ω (rad/s).
    #[inline]
    pub fn thrust_torque(&self, omega: f64) -> (f64, f64) {
        match &self.curve {
            RotorCurve::Quadratic { k_t, k_q } => (k_t * omega * omega, k_q * omega * omega),
            RotorCurve::Tables { thrust, torque } => (thrust.eval(0, omega), torque.eval(0, omega)),
        }
    }

    /// The speed (rad/s, within the limits) at which the rotor gives thrust `t_n`: √(T/k_T) for a
    /// quadratic rotor, bisection on the (increasing) thrust table otherwise.
    pub fn speed_for_thrust(&self, t_n: f64) -> f64 {
        let (lo, hi) = (self.min_speed_rad_s, self.max_speed_rad_s);
        match &self.curve {
            RotorCurve::Quadratic { k_t, .. } => (t_n.max(0.0) / k_t).sqrt().clamp(lo, hi),
            RotorCurve::Tables { thrust, .. } => {
                let (mut a, mut b) = (lo, hi);
                // 60 halvings of a range below 1e5 rad/s: below 1e-13 rad/s.
                for _ in 0..60 {
                    let m = 0.5 * (a + b);
                    if thrust.eval(0, m) < t_n {
                        a = m;
                    } else {
                        b = m;
                    }
                }
                0.5 * (a + b)
            }
        }
    }

    /// The rotor's wrench about o_b in {b} at speed ω (gyroscopic torque excluded: it depends on
    /// all rotors and the body rate, see [`Rotor::angular_momentum`]).
    #[inline]
    pub fn wrench(&self, omega: f64) -> Vector6<f64> {
        let (t, q) = self.thrust_torque(omega);
        let a = self.axis.into_inner();
        let f = t * a;
        let m = self.r_m.cross(&f) - self.spin * q * a;
        Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z)
    }

    /// Angular momentum of the spinning rotor in {b}, h = J_r·spin·ω·â, N·m·s.
    #[inline]
    pub fn angular_momentum(&self, omega: f64) -> Vector3<f64> {
        self.inertia_kg_m2 * self.spin * omega * self.axis.into_inner()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn rotor(x: f64, y: f64, spin: f64) -> Rotor {
        Rotor::new(
            "r",
            Vector3::new(x, y, -0.05),
            Unit::new_normalize(Vector3::new(0.0, 0.0, -1.0)),
            spin,
            RotorCurve::Quadratic {
                k_t: 6.4e-5,
                k_q: 1.3e-6,
            },
            (0.0, 1000.0),
            0.0,
            4e-4,
        )
    }

    #[test]
    fn thrust_lifts_and_offsets_give_moments() {
        let w = rotor(0.25, -0.3, 1.0).wrench(400.0);
        let t = 6.4e-5 * 160_000.0;
        assert_relative_eq!(w[2], -t, epsilon = 1e-12); // up is -z
        // r × F with F = (0, 0, -T): L = -y T > 0 for a port rotor (y < 0): rolls to starboard
        // (right side down); M = x T > 0 for a front rotor: nose up.
        assert_relative_eq!(w[3], 0.3 * t, epsilon = 1e-12);
        assert_relative_eq!(w[4], 0.25 * t, epsilon = 1e-12);
    }

    #[test]
    fn drag_torque_opposes_the_spin() {
        // Spinning right-handed about -z (counter-clockwise seen from above): the air's drag
        // on the rotor is a torque about +z, opposing the spin, and the motor passes it to the
        // body.
        let q = 1.3e-6 * 160_000.0;
        assert_relative_eq!(rotor(0.0, 0.0, 1.0).wrench(400.0)[5], q, epsilon = 1e-15);
        assert_relative_eq!(rotor(0.0, 0.0, -1.0).wrench(400.0)[5], -q, epsilon = 1e-15);
    }
}
