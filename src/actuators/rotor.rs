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
    // For a quadratic rotor, the wrench per ω²: [k_T â ; k_T r × â - spin k_Q â].
    wrench_per_speed2: Option<Vector6<f64>>,
    // h per ω: J_r spin â, N·m·s².
    momentum_per_speed: Vector3<f64>,
}

/// Which way a rotor turns about its thrust axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Spin {
    /// Right-handed about the axis: `spin = +1` in the equations.
    RightHanded,
    /// Left-handed about the axis: `spin = -1`.
    LeftHanded,
}

impl Spin {
    /// +1 or -1, the factor of the equations.
    pub fn sign(self) -> f64 {
        match self {
            Spin::RightHanded => 1.0,
            Spin::LeftHanded => -1.0,
        }
    }
}

/// What a [`Rotor`] is built from.
#[derive(Debug, Clone)]
pub struct RotorParams {
    /// The name used in files and CSV columns.
    pub name: String,
    /// Position in {b}, m.
    pub r_m: Vector3<f64>,
    /// Thrust direction â in {b}.
    pub axis: Unit<Vector3<f64>>,
    /// Which way it turns about `axis`.
    pub spin: Spin,
    /// Thrust and drag torque against speed.
    pub curve: RotorCurve,
    /// Lowest commanded speed ω_min, rad/s (≥ 0).
    pub min_speed_rad_s: f64,
    /// Highest commanded speed ω_max, rad/s (≥ ω_min).
    pub max_speed_rad_s: f64,
    /// Motor lag T_m, s (0: none).
    pub time_constant_s: f64,
    /// Rotor inertia about its axis J_r, kg·m² (≥ 0).
    pub inertia_kg_m2: f64,
}

impl Rotor {
    /// Builds a rotor from checked values (0 ≤ ω_min ≤ ω_max, T_m ≥ 0, J_r ≥ 0).
    pub fn new(params: RotorParams) -> Self {
        let RotorParams {
            name,
            r_m,
            axis,
            spin,
            curve,
            min_speed_rad_s,
            max_speed_rad_s,
            time_constant_s,
            inertia_kg_m2,
        } = params;
        let spin = spin.sign();
        let a = axis.into_inner();
        let wrench_per_speed2 = match &curve {
            RotorCurve::Quadratic { k_t, k_q } => {
                let (f, m) = (*k_t * a, *k_t * r_m.cross(&a) - spin * *k_q * a);
                Some(Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z))
            }
            RotorCurve::Tables { .. } => None,
        };
        Self {
            name,
            r_m,
            axis,
            spin,
            curve,
            wrench_per_speed2,
            momentum_per_speed: inertia_kg_m2 * spin * a,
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
    /// all rotors and the body rate, see [`Rotor::angular_momentum`]). For a quadratic rotor,
    /// ω² [k_T â ; k_T r × â - spin k_Q â] with the bracket worked out when the rotor is built.
    #[inline]
    pub fn wrench(&self, omega: f64) -> Vector6<f64> {
        // Quadratic: ω² times the wrench per ω², worked out once (the same products, in
        // another order: equal to rounding).
        if let Some(w) = &self.wrench_per_speed2 {
            return (omega * omega) * w;
        }
        let (t, q) = self.thrust_torque(omega);
        let a = self.axis.into_inner();
        let f = t * a;
        let m = self.r_m.cross(&f) - self.spin * q * a;
        Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z)
    }

    /// Angular momentum of the spinning rotor in {b}, h = J_r·spin·ω·â = ω (J_r spin â), N·m·s.
    #[inline]
    pub fn angular_momentum(&self, omega: f64) -> Vector3<f64> {
        omega * self.momentum_per_speed
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    fn rotor(x: f64, y: f64, spin: f64) -> Rotor {
        Rotor::new(RotorParams {
            name: "r".into(),
            r_m: Vector3::new(x, y, -0.05),
            axis: Unit::new_normalize(Vector3::new(0.0, 0.0, -1.0)),
            spin: if spin > 0.0 {
                Spin::RightHanded
            } else {
                Spin::LeftHanded
            },
            curve: RotorCurve::Quadratic {
                k_t: 6.4e-5,
                k_q: 1.3e-6,
            },
            min_speed_rad_s: 0.0,
            max_speed_rad_s: 1000.0,
            time_constant_s: 0.0,
            inertia_kg_m2: 4e-4,
        })
    }

    #[test]
    fn a_table_rotor_finds_the_speed_of_a_thrust_by_bisection() {
        // T(ω) = 6.4e-5 ω² tabulated every 50 rad/s to 1000 rad/s (linear between points):
        // the speed found gives the asked thrust back to the bisection's 1e-13 rad/s, and a
        // thrust beyond the table's ends is held at the speed limits.
        use crate::math::Extrapolation;
        let speeds: Vec<f64> = (0..=20).map(|k| 50.0 * k as f64).collect();
        let column = |k: f64| speeds.iter().map(|w| k * w * w).collect::<Vec<f64>>();
        let table = |name: &str, k: f64| {
            Box::new(
                Table::from_columns(
                    std::path::Path::new("t"),
                    "speed_rad_s",
                    speeds.clone(),
                    vec![(name.into(), column(k))],
                    Extrapolation::Clamp,
                )
                .unwrap(),
            )
        };
        let r = Rotor::new(RotorParams {
            name: "r".into(),
            r_m: Vector3::new(0.2, 0.0, -0.05),
            axis: Unit::new_normalize(Vector3::new(0.0, 0.0, -1.0)),
            spin: Spin::RightHanded,
            curve: RotorCurve::Tables {
                thrust: table("thrust_n", 6.4e-5),
                torque: table("torque_n_m", 1.3e-6),
            },
            min_speed_rad_s: 100.0,
            max_speed_rad_s: 900.0,
            time_constant_s: 0.0,
            inertia_kg_m2: 4e-4,
        });
        for t in [1.0, 7.3, 20.0, 51.0] {
            let w = r.speed_for_thrust(t);
            assert!((r.thrust_torque(w).0 - t).abs() < 1e-9, "T {t}: ω {w}");
        }
        assert!((r.speed_for_thrust(0.0) - 100.0).abs() < 1e-9);
        assert!((r.speed_for_thrust(1e3) - 900.0).abs() < 1e-9);
        assert_eq!(r.speed_limits_rad_s(), (100.0, 900.0));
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

    proptest! {
        #[test]
        fn a_quadratic_rotor_gives_the_defining_wrench_and_momentum(
            r in prop::array::uniform3(-0.5f64..0.5),
            axis in prop::array::uniform3(-1.0f64..1.0),
            spin in prop::bool::ANY.prop_map(|s| if s { 1.0 } else { -1.0 }),
            omega in 0.0f64..1200.0,
        ) {
            // The wrench is ω² times a bracket worked out when the rotor is built: it must be
            // F = T â, τ = r × F - spin Q â, h = J_r spin ω â as written, to rounding.
            let a = Vector3::from(axis);
            prop_assume!(a.norm() > 0.1);
            let (k_t, k_q, j_r) = (6.4e-5, 1.3e-6, 4e-4);
            let rotor = Rotor::new(RotorParams {
                name: "r".into(),
                r_m: Vector3::from(r),
                axis: Unit::new_normalize(a),
                spin: if spin > 0.0 { Spin::RightHanded } else { Spin::LeftHanded },
                curve: RotorCurve::Quadratic { k_t, k_q },
                min_speed_rad_s: 0.0,
                max_speed_rad_s: 1200.0,
                time_constant_s: 0.0,
                inertia_kg_m2: j_r,
            });
            let a = a.normalize();
            let f = k_t * omega * omega * a;
            let m = Vector3::from(r).cross(&f) - spin * k_q * omega * omega * a;
            let w = rotor.wrench(omega);
            let scale = 1e-14 * (1.0 + k_t * omega * omega);
            for i in 0..3 {
                prop_assert!((w[i] - f[i]).abs() <= scale, "F_{i}: {} vs {}", w[i], f[i]);
                prop_assert!((w[i + 3] - m[i]).abs() <= scale, "tau_{i}: {} vs {}", w[i + 3], m[i]);
            }
            let h = rotor.angular_momentum(omega);
            prop_assert!((h - j_r * spin * omega * a).norm() <= 1e-15 * (1.0 + j_r * omega));
        }
    }
}
