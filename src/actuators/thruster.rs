//! A propeller thruster driven by a voltage command.

use crate::math::Table;
use nalgebra::{Unit, Vector3, Vector6};

/// A thruster at `r_m` (m, {b}) pushing along the unit axis `d̂` ({b}). Thrust T(V) and the
/// reaction torque Q(V) about the axis come from a table over the command voltage V:
///
/// ```text
/// F = T(V) d̂,   τ = [F ; r × F + Q(V) d̂]          paper §3.2: "thrust and torque versus input voltage"
/// ```
/// The command is limited to the symmetric range [-V_max, V_max]; a command may also be given as
/// a fraction of V_max (the paper's "75 % of maximum thrust" is 0.75·16 V = 12 V). With a time
/// constant T_m > 0 the applied voltage follows the command through a first-order lag
/// `V̇ = (V_cmd - V)/T_m`, integrated as a state; with T_m = 0 it follows immediately.
/// Acts only when submerged.
#[derive(Debug, Clone)]
pub struct Thruster {
    name: String,
    r_m: Vector3<f64>,
    axis: Unit<Vector3<f64>>,
    table: Table,
    thrust_col: usize,
    torque_col: usize,
    max_command_v: f64,
    time_constant_s: f64,
    // 1 / T_m (0 without a lag), for the lag's derivative.
    inv_time_constant: f64,
}

/// What a [`Thruster`] is built from.
#[derive(Debug, Clone)]
pub struct ThrusterParams {
    /// The name used in files and CSV columns.
    pub name: String,
    /// Position in {b}, m.
    pub r_m: Vector3<f64>,
    /// Thrust direction d̂ in {b}.
    pub axis: Unit<Vector3<f64>>,
    /// Thrust (N) and torque (N·m) over the command voltage (x in V).
    pub table: Table,
    /// The column of `table` holding the thrust.
    pub thrust_column: usize,
    /// The column of `table` holding the torque.
    pub torque_column: usize,
    /// Command limit V_max, V (> 0).
    pub max_command_v: f64,
    /// First-order lag T_m, s (0: none).
    pub time_constant_s: f64,
}

impl Thruster {
    /// Builds a thruster from checked values: a table over voltage (x in V) with thrust (N)
    /// and torque (N·m) columns, V_max > 0, T_m ≥ 0.
    pub fn new(params: ThrusterParams) -> Self {
        let ThrusterParams {
            name,
            r_m,
            axis,
            table,
            thrust_column: thrust_col,
            torque_column: torque_col,
            max_command_v,
            time_constant_s,
        } = params;
        Self {
            name,
            r_m,
            axis,
            table,
            thrust_col,
            torque_col,
            max_command_v,
            time_constant_s,
            inv_time_constant: if time_constant_s > 0.0 {
                1.0 / time_constant_s
            } else {
                0.0
            },
        }
    }

    /// The thruster's name.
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

    /// V_max, V: commands are limited to [-V_max, V_max].
    pub fn max_command_v(&self) -> f64 {
        self.max_command_v
    }

    /// Motor time constant T_m, s (0: no lag).
    pub fn time_constant_s(&self) -> f64 {
        self.time_constant_s
    }

    /// 1 / T_m, 1/s (0 without a lag): the lag's derivative is (command - state) / T_m.
    #[inline]
    pub(crate) fn inv_time_constant(&self) -> f64 {
        self.inv_time_constant
    }

    /// The thrust/torque table.
    pub fn table(&self) -> &Table {
        &self.table
    }

    /// Limits a command to the symmetric range, V.
    #[inline]
    pub fn clamp(&self, v: f64) -> f64 {
        v.clamp(-self.max_command_v, self.max_command_v)
    }

    /// Thrust T(V), N, and reaction torque Q(V), N·m, at applied voltage V.
    #[inline]
    pub fn thrust_torque(&self, volts: f64) -> (f64, f64) {
        let c = self.table.locate(volts);
        (
            self.table.value(c, self.thrust_col),
            self.table.value(c, self.torque_col),
        )
    }

    /// The wrench about o_b in {b} at applied voltage V.
    #[inline]
    pub fn wrench(&self, volts: f64) -> Vector6<f64> {
        let (t, q) = self.thrust_torque(volts);
        let d = self.axis.into_inner();
        let f = t * d;
        let m = self.r_m.cross(&f) + q * d;
        Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Extrapolation;
    use approx::assert_relative_eq;
    use std::path::Path;

    fn thruster(r: Vector3<f64>, axis: Vector3<f64>) -> Thruster {
        let t = Table::from_columns(
            Path::new("t"),
            "voltage_v",
            vec![-16.0, 0.0, 16.0],
            vec![
                ("thrust_n".into(), vec![-40.0, 0.0, 51.4]),
                ("torque_n_m".into(), vec![-0.5, 0.0, 0.6]),
            ],
            Extrapolation::Clamp,
        )
        .unwrap();
        Thruster::new(ThrusterParams {
            name: "main".into(),
            r_m: r,
            axis: Unit::new_normalize(axis),
            table: t,
            thrust_column: 0,
            torque_column: 1,
            max_command_v: 16.0,
            time_constant_s: 0.0,
        })
    }

    #[test]
    fn thrust_along_axis_with_moment_from_offset() {
        let th = thruster(Vector3::new(-0.3, 0.0, 0.05), Vector3::x());
        let w = th.wrench(8.0);
        assert_relative_eq!(w[0], 25.7, epsilon = 1e-12);
        // r × F: a thrust line 5 cm below the origin pitches the nose up (M = z·X > 0).
        assert_relative_eq!(w[4], 0.05 * 25.7, epsilon = 1e-12);
        assert_relative_eq!(w[3], 0.3, epsilon = 1e-12); // reaction torque about +x
        assert_eq!(th.clamp(20.0), 16.0);
        assert_eq!(th.clamp(-20.0), -16.0);
    }
}
