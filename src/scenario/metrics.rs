//! Metrics computed from the state after every step: track extrema and path lengths for
//! every kind, and the turning-circle analysis (circle fit, advance, transfer, tactical
//! diameter).

use super::runner::{Observer, Sample};
use crate::math::ssa;
use crate::output::OutputError;
use crate::vehicle::{IDX_VEL, State, StateVector};
use nalgebra::{Matrix3, Vector3};
use serde_json::{Value, json};

/// Running extrema and path lengths of the track (constant memory), kept for every kind.
#[derive(Debug, Clone)]
pub struct TrackMetrics {
    min_depth: (f64, f64),
    max_depth: (f64, f64),
    min_pitch: (f64, f64),
    max_pitch: (f64, f64),
    max_speed: f64,
    path_xz: f64,
    path_3d: f64,
    last: Option<(f64, Vector3<f64>)>,
    crossings: Vec<f64>,
    samples: u64,
}

impl Default for TrackMetrics {
    fn default() -> Self {
        Self {
            min_depth: (f64::INFINITY, 0.0),
            max_depth: (f64::NEG_INFINITY, 0.0),
            min_pitch: (f64::INFINITY, 0.0),
            max_pitch: (f64::NEG_INFINITY, 0.0),
            max_speed: 0.0,
            path_xz: 0.0,
            path_3d: 0.0,
            last: None,
            crossings: Vec::new(),
            samples: 0,
        }
    }
}

impl Observer for TrackMetrics {
    fn observe(&mut self, s: &Sample<'_>) -> Result<(), OutputError> {
        let p = Vector3::new(s.x[0], s.x[1], s.x[2]);
        let z = p.z;
        if z < self.min_depth.0 {
            self.min_depth = (z, s.t_s);
        }
        if z > self.max_depth.0 {
            self.max_depth = (z, s.t_s);
        }
        let theta = State::from_vector(s.x).euler().pitch;
        if theta < self.min_pitch.0 {
            self.min_pitch = (theta, s.t_s);
        }
        if theta > self.max_pitch.0 {
            self.max_pitch = (theta, s.t_s);
        }
        self.max_speed = self.max_speed.max(s.x.fixed_rows::<3>(IDX_VEL).norm());
        if let Some((t0, p0)) = self.last {
            let d = p - p0;
            self.path_3d += d.norm();
            self.path_xz += (d.x * d.x + d.z * d.z).sqrt();
            // The surface z = 0 crossed between samples: linear interpolation of the time. A
            // sample exactly at z = 0 (a vehicle placed at the surface) is on neither side.
            if p0.z * z < 0.0 {
                self.crossings.push(t0 + (s.t_s - t0) * p0.z / (p0.z - z));
            }
        }
        self.last = Some((s.t_s, p));
        self.samples += 1;
        Ok(())
    }
}

impl TrackMetrics {
    /// Times at which z changed sign between consecutive steps, s (linear interpolation).
    pub fn surface_crossings_s(&self) -> &[f64] {
        &self.crossings
    }

    /// JSON object of the track metrics.
    pub fn to_json(&self) -> Value {
        json!({
            "min_depth_m": self.min_depth.0,
            "min_depth_time_s": self.min_depth.1,
            "max_depth_m": self.max_depth.0,
            "max_depth_time_s": self.max_depth.1,
            "min_pitch_deg": self.min_pitch.0.to_degrees(),
            "min_pitch_time_s": self.min_pitch.1,
            "max_pitch_deg": self.max_pitch.0.to_degrees(),
            "max_pitch_time_s": self.max_pitch.1,
            "max_speed_m_s": self.max_speed,
            "path_length_xz_m": self.path_xz,
            "path_length_m": self.path_3d,
            "surface_crossing_times_s": self.crossings,
        })
    }
}

/// One sample of a turning track.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurnSample {
    /// Time, s.
    pub t_s: f64,
    /// North, east, down, m.
    pub p_n_m: Vector3<f64>,
    /// Heading, unwrapped (continuous), rad.
    pub psi_unwrapped_rad: f64,
    /// Pitch θ, rad.
    pub theta_rad: f64,
    /// Horizontal speed over ground |(ẋ, ẏ)|, m/s.
    pub horizontal_speed_m_s: f64,
    /// Heading rate ψ̇ = (q sin φ + r cos φ)/cos θ, rad/s.
    pub psi_rate_rad_s: f64,
    /// Speed |v_b|, m/s.
    pub speed_m_s: f64,
}

/// Records a turning track every step and analyses it at the end.
#[derive(Debug, Clone, Default)]
pub struct TurnTrack {
    samples: Vec<TurnSample>,
}

impl TurnTrack {
    /// Appends the state at time `t_s`.
    pub fn push(&mut self, t_s: f64, x: &StateVector) {
        let s = State::from_vector(x);
        let e = s.euler();
        let v_n = s.attitude.r_nb() * s.v_b_m_s;
        let psi = match self.samples.last() {
            Some(prev) => prev.psi_unwrapped_rad + ssa(e.yaw - prev.psi_unwrapped_rad),
            None => e.yaw,
        };
        let w = s.omega_b_rad_s;
        self.samples.push(TurnSample {
            t_s,
            p_n_m: s.p_n_m,
            psi_unwrapped_rad: psi,
            theta_rad: e.pitch,
            horizontal_speed_m_s: (v_n.x * v_n.x + v_n.y * v_n.y).sqrt(),
            psi_rate_rad_s: (w.y * e.roll.sin() + w.z * e.roll.cos()) / e.pitch.cos(),
            speed_m_s: s.v_b_m_s.norm(),
        });
    }

    /// The recorded samples.
    pub fn samples(&self) -> &[TurnSample] {
        &self.samples
    }

    /// Turning-circle metrics:
    ///
    /// - `steady_turning_diameter_m`: diameter of the least-squares circle (algebraic fit,
    ///   Kåsa 1976) through the x-y track over the last full 360° of heading change;
    ///   `steady_turning_diameter_2u_r_m`: 2·mean(U_h)/mean|ψ̇| over the same window;
    /// - `advance_m`, `transfer_m`: displacement along and across the initial heading when the
    ///   heading has changed by 90°; `tactical_diameter_m`: transfer at 180° (linear
    ///   interpolation between steps);
    /// - `descent_rate_m_s`, `steady_speed_m_s`, `mean_pitch_deg`: means over the window.
    ///
    /// A case whose heading changes by less than 360° reports `null` diameters and a `note`.
    pub fn to_json(&self) -> Value {
        let Some(first) = self.samples.first() else {
            return json!({ "note": "no samples" });
        };
        let last = *self.samples.last().unwrap_or(first);
        let psi0 = first.psi_unwrapped_rad;
        let total = last.psi_unwrapped_rad - psi0;
        let turn = total.signum();
        let (c, s) = (psi0.cos(), psi0.sin());
        let along_across = |p: &Vector3<f64>| {
            let d = p - first.p_n_m;
            (c * d.x + s * d.y, turn * (-s * d.x + c * d.y))
        };
        let at_change = |angle: f64| -> Option<(f64, f64)> {
            let w = self.samples.windows(2).find(|w| {
                turn * (w[1].psi_unwrapped_rad - psi0) >= angle
                    && turn * (w[0].psi_unwrapped_rad - psi0) < angle
            })?;
            let (a0, a1) = (
                turn * (w[0].psi_unwrapped_rad - psi0),
                turn * (w[1].psi_unwrapped_rad - psi0),
            );
            let f = (angle - a0) / (a1 - a0);
            let p = w[0].p_n_m + (w[1].p_n_m - w[0].p_n_m) * f;
            Some(along_across(&p))
        };
        let ninety = at_change(std::f64::consts::FRAC_PI_2);
        let one_eighty = at_change(std::f64::consts::PI);
        let mut out = json!({
            "heading_change_deg": total.to_degrees(),
            "advance_m": ninety.map(|a| a.0),
            "transfer_m": ninety.map(|a| a.1),
            "tactical_diameter_m": one_eighty.map(|a| a.1),
        });
        let map = out.as_object_mut().expect("json object");
        if total.abs() < std::f64::consts::TAU {
            for key in [
                "steady_turning_diameter_m",
                "steady_turning_diameter_2u_r_m",
                "descent_rate_m_s",
                "steady_speed_m_s",
                "mean_pitch_deg",
                "steady_window_s",
            ] {
                map.insert(key.into(), Value::Null);
            }
            map.insert(
                "note".into(),
                json!(format!(
                    "less than one full turn ({:.1} deg of heading change in {:.1} s): no steady diameter",
                    total.abs().to_degrees(),
                    last.t_s - first.t_s
                )),
            );
            return out;
        }
        let start = self
            .samples
            .iter()
            .rposition(|p| {
                (last.psi_unwrapped_rad - p.psi_unwrapped_rad).abs() >= std::f64::consts::TAU
            })
            .unwrap_or(0);
        let window = &self.samples[start..];
        let n = window.len() as f64;
        let mean = |f: &dyn Fn(&TurnSample) -> f64| window.iter().map(f).sum::<f64>() / n;
        let (_, radius) = fit_circle(window.iter().map(|p| (p.p_n_m.x, p.p_n_m.y)));
        let u_h = mean(&|p| p.horizontal_speed_m_s);
        let rate = mean(&|p| p.psi_rate_rad_s.abs());
        let w0 = window[0];
        map.insert("steady_turning_diameter_m".into(), json!(2.0 * radius));
        map.insert(
            "steady_turning_diameter_2u_r_m".into(),
            json!(2.0 * u_h / rate),
        );
        map.insert(
            "descent_rate_m_s".into(),
            json!((last.p_n_m.z - w0.p_n_m.z) / (last.t_s - w0.t_s)),
        );
        map.insert("steady_speed_m_s".into(), json!(mean(&|p| p.speed_m_s)));
        map.insert(
            "mean_pitch_deg".into(),
            json!(mean(&|p| p.theta_rad).to_degrees()),
        );
        map.insert("steady_window_s".into(), json!([w0.t_s, last.t_s]));
        out
    }
}

/// Least-squares circle through points (algebraic fit, Kåsa 1976): minimises
/// Σ (x² + y² + D x + E y + F)², on coordinates centred at their mean for conditioning.
/// Returns the centre and the radius.
pub fn fit_circle(points: impl Iterator<Item = (f64, f64)> + Clone) -> ((f64, f64), f64) {
    let n = points.clone().count() as f64;
    let (mx, my) = points
        .clone()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x / n, b + y / n));
    let mut ata = Matrix3::zeros();
    let mut atb = Vector3::zeros();
    for (x, y) in points {
        let (x, y) = (x - mx, y - my);
        let row = Vector3::new(x, y, 1.0);
        ata += row * row.transpose();
        atb += row * -(x * x + y * y);
    }
    let sol = ata.lu().solve(&atb).unwrap_or_else(Vector3::zeros);
    let (cx, cy) = (-sol.x / 2.0, -sol.y / 2.0);
    let r = (cx * cx + cy * cy - sol.z).max(0.0).sqrt();
    ((cx + mx, cy + my), r)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// A track on an exact circle of radius R, starting at the origin heading north and turning
    /// to starboard: advance and transfer at 90° are R, the tactical diameter 2R.
    #[test]
    fn turning_metrics_of_an_exact_circle() {
        use crate::math::{Attitude, EulerZyx};
        let r = 20.0;
        let omega = 0.1; // rad/s
        let mut track = TurnTrack::default();
        for k in 0..=1000 {
            let t = k as f64 * 0.1;
            let psi = omega * t;
            let s = State {
                p_n_m: Vector3::new(r * psi.sin(), r * (1.0 - psi.cos()), 3.0 + 0.1 * t),
                attitude: Attitude::from_euler_zyx(EulerZyx {
                    roll: 0.0,
                    pitch: 0.0,
                    yaw: psi,
                }),
                v_b_m_s: Vector3::new(omega * r, 0.0, 0.0),
                omega_b_rad_s: Vector3::new(0.0, 0.0, omega),
            };
            track.push(t, &s.to_vector());
        }
        let m = track.to_json();
        let get = |k: &str| m[k].as_f64().unwrap();
        // Linear interpolation between 0.1 s samples of a 20 m circle: 1e-3 m.
        assert_relative_eq!(get("advance_m"), r, epsilon = 1e-3);
        assert_relative_eq!(get("transfer_m"), r, epsilon = 1e-3);
        assert_relative_eq!(get("tactical_diameter_m"), 2.0 * r, epsilon = 1e-3);
        assert_relative_eq!(get("steady_turning_diameter_m"), 2.0 * r, epsilon = 1e-9);
        assert_relative_eq!(
            get("steady_turning_diameter_2u_r_m"),
            2.0 * r,
            epsilon = 1e-9
        );
        assert_relative_eq!(get("descent_rate_m_s"), 0.1, epsilon = 1e-12);
        assert_relative_eq!(
            get("heading_change_deg"),
            100.0f64.to_degrees() * omega,
            epsilon = 1e-9
        );
    }

    #[test]
    fn circle_fit_recovers_centre_and_radius() {
        let pts: Vec<(f64, f64)> = (0..300)
            .map(|k| {
                let a = k as f64 * 0.021;
                (1000.0 + 43.65 * a.cos(), -250.0 + 43.65 * a.sin())
            })
            .collect();
        let ((cx, cy), r) = fit_circle(pts.iter().copied());
        assert_relative_eq!(r, 43.65, epsilon = 1e-9);
        assert_relative_eq!(cx, 1000.0, epsilon = 1e-8);
        assert_relative_eq!(cy, -250.0, epsilon = 1e-8);
    }
}
