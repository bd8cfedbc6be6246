//! `[aerial.autopilot]` and `[aerial.mixer]`: the flight controller of a vehicle file.

use super::{ConfigError, Source, XColumn, load_table};
use crate::control::{PidGains, PidTiming};
use crate::math::{Extrapolation, Table};
use serde::Deserialize;

/// One PID loop: `u = Kp e + I + u_D`, `İ = Ki e`, `u_D = N (Kd e - x_f)`, `ẋ_f = u_D`.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PidConfig {
    /// Proportional gain Kp (loop units: output per error).
    pub kp: f64,
    /// Integral gain Ki (output per error·s, default 0).
    #[serde(default)]
    pub ki: f64,
    /// Derivative gain Kd (output·s per error, default 0).
    #[serde(default)]
    pub kd: f64,
    /// Derivative filter corner N, rad/s (default 100).
    #[serde(default = "default_n")]
    pub filter_n_rad_s: f64,
    /// Integral limits [lo, hi] (default unlimited).
    #[serde(default, deserialize_with = "super::exact::option")]
    pub integral_limits: Option<[f64; 2]>,
    /// Output limits [lo, hi] (default unlimited).
    #[serde(default, deserialize_with = "super::exact::option")]
    pub output_limits: Option<[f64; 2]>,
    /// Initial value of the integral term's output (default 0).
    #[serde(default)]
    pub initial_integral: f64,
}

fn default_n() -> f64 {
    100.0
}

impl PidConfig {
    pub(crate) fn gains(&self, src: &Source, key: &str) -> Result<PidGains, ConfigError> {
        let lim =
            |l: Option<[f64; 2]>| l.map_or((f64::NEG_INFINITY, f64::INFINITY), |[a, b]| (a, b));
        let g = PidGains {
            kp: self.kp,
            ki: self.ki,
            kd: self.kd,
            filter_n_rad_s: self.filter_n_rad_s,
            integral_limits: lim(self.integral_limits),
            output_limits: lim(self.output_limits),
            initial_integral: self.initial_integral,
        };
        crate::control::Pid::new(g).map_err(|m| src.invalid(key, "a valid PID", m))?;
        Ok(g)
    }
}

/// The flight controller (`kind = "direct"` or `"cascade"`).
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum AutopilotConfig {
    /// Single-loop PIDs as the published Acutus model has them: altitude error to throttle,
    /// angle errors to mixer commands, a throttle curve and a command-space mixer.
    Direct(Box<DirectConfig>),
    /// The cascaded PI-PID autopilot of commercial flight controllers: altitude PI → climb
    /// rate PID → collective thrust, attitude PI → body-rate PID → torques, and an allocation
    /// mixer from the rotor geometry.
    Cascade(Box<CascadeConfig>),
}

/// `kind = "direct"`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DirectConfig {
    /// Discrete controller rate, Hz (absent: continuous time, states integrated by the solver).
    pub rate_hz: Option<f64>,
    /// Throttle curve: CSV with columns `throttle_pct`, `rotor_rpm`.
    pub throttle_curve: String,
    /// Extrapolation of the throttle curve (default `linear`).
    #[serde(default = "linear")]
    pub extrapolation: Extrapolation,
    /// Altitude loop: error `z - z_ref` (m; = altitude setpoint - altitude), output throttle %.
    pub altitude: PidConfig,
    /// Roll loop: error `ref_deg - angle_error_scale_per_rad·φ`, output the mixer's roll input.
    pub roll: Option<PidConfig>,
    /// Pitch loop, as roll with θ.
    pub pitch: Option<PidConfig>,
    /// Yaw loop, as roll with ψ.
    pub yaw: Option<PidConfig>,
    /// Factor turning the measured angle (rad) into the error's unit (default 180/π: degrees;
    /// the published model uses 57.32).
    #[serde(default = "deg")]
    pub angle_error_scale_per_rad: f64,
    /// The command-space mixer: rotor rpm = row·[throttle rpm, scale·roll, scale·pitch,
    /// scale·yaw], clipped.
    pub mixer: CommandMixerConfig,
}

fn linear() -> Extrapolation {
    Extrapolation::Linear
}
fn deg() -> f64 {
    180.0 / std::f64::consts::PI
}

/// A command-space mixer.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CommandMixerConfig {
    /// One row per rotor, in rotor order: coefficients on [throttle, roll, pitch, yaw].
    #[serde(deserialize_with = "super::exact::rows")]
    pub rows: Vec<[f64; 4]>,
    /// Scale of the axis commands, rpm per unit command.
    pub scale_rpm: f64,
    /// Upper clip of each rotor's rpm (default none).
    pub max_rpm: Option<f64>,
    /// Lower clip of each rotor's rpm (default none).
    pub min_rpm: Option<f64>,
}

/// `kind = "cascade"`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CascadeConfig {
    /// Discrete controller rate, Hz (default 250; `continuous = true` integrates the states
    /// with the solver instead).
    #[serde(default = "rate250")]
    pub rate_hz: f64,
    /// Continuous-time PIDs instead of discrete ones (default false).
    #[serde(default)]
    pub continuous: bool,
    /// Altitude PI: altitude error (m) → climb-rate setpoint (m/s).
    pub altitude: PidConfig,
    /// Climb-rate PID: climb-rate error (m/s) → collective thrust correction (N).
    pub climb_rate: PidConfig,
    /// Roll, pitch, yaw angle PI: angle error (rad) → body-rate setpoint (rad/s).
    pub attitude: [PidConfig; 3],
    /// Roll, pitch, yaw rate PID: rate error (rad/s) → torque (N·m).
    pub rate: [PidConfig; 3],
}

fn rate250() -> f64 {
    250.0
}

impl CascadeConfig {
    pub(crate) fn timing(&self) -> PidTiming {
        if self.continuous {
            PidTiming::Continuous
        } else {
            PidTiming::Discrete {
                rate_hz: self.rate_hz,
            }
        }
    }
}

impl DirectConfig {
    pub(crate) fn throttle_table(&self, src: &Source) -> Result<Table, ConfigError> {
        load_table(
            &super::actuators::table_path(
                src,
                "aerial.autopilot.throttle_curve",
                &self.throttle_curve,
            )?,
            &[XColumn {
                name: "throttle_pct",
                to_si: 1.0,
            }],
            &["rotor_rpm"],
            self.extrapolation,
        )
    }
}

/// Builds the runtime autopilot for the vehicle's aerial model.
pub(crate) fn build(
    src: &Source,
    cfg: &AutopilotConfig,
    aerial: &crate::vehicle::Aerial,
) -> Result<crate::control::Autopilot, ConfigError> {
    use crate::control::{
        Allocation, Autopilot, Cascade, CascadeAutopilot, CascadeGains, CommandMixer,
        DirectAutopilot, Pid, RotorGeometry,
    };
    let rotors = aerial.rotors();
    if rotors.is_empty() {
        return Err(src.invalid(
            "aerial.autopilot",
            "used with a vehicle that has [[rotor]] entries",
            "no rotors",
        ));
    }
    match cfg {
        AutopilotConfig::Direct(d) => {
            let timing = match d.rate_hz {
                None => PidTiming::Continuous,
                Some(r) if r > 0.0 && r.is_finite() => PidTiming::Discrete { rate_hz: r },
                Some(r) => return Err(src.invalid("aerial.autopilot.rate_hz", "> 0", r)),
            };
            let pid = |c: &Option<PidConfig>, name: &str| -> Result<Option<Pid>, ConfigError> {
                match c {
                    Some(c) => {
                        let key = format!("aerial.autopilot.{name}");
                        let g = c.gains(src, &key)?;
                        Ok(Some(
                            Pid::new(g).map_err(|m| src.invalid(&key, "a valid PID", m))?,
                        ))
                    }
                    None => Ok(None),
                }
            };
            let loops = [
                pid(&Some(d.altitude), "altitude")?,
                pid(&d.roll, "roll")?,
                pid(&d.pitch, "pitch")?,
                pid(&d.yaw, "yaw")?,
            ];
            let m = &d.mixer;
            if m.rows.len() != rotors.len() {
                return Err(src.invalid(
                    "aerial.autopilot.mixer.rows",
                    format!("one row per rotor ({} rotors)", rotors.len()),
                    format!("{} rows", m.rows.len()),
                ));
            }
            let mixer = CommandMixer {
                rows: m.rows.clone(),
                scale: m.scale_rpm,
                max_output: m.max_rpm,
                min_output: m.min_rpm,
            };
            mixer
                .validate()
                .map_err(|e| src.invalid("aerial.autopilot.mixer", "a valid mixer", e))?;
            Ok(Autopilot::Direct(Box::new(DirectAutopilot::new(
                timing,
                loops,
                d.angle_error_scale_per_rad,
                d.throttle_table(src)?,
                mixer,
            ))))
        }
        AutopilotConfig::Cascade(c) => {
            if !(c.rate_hz > 0.0 && c.rate_hz.is_finite()) {
                return Err(src.invalid("aerial.autopilot.rate_hz", "> 0", c.rate_hz));
            }
            let g = |p: &PidConfig, key: &str| p.gains(src, &format!("aerial.autopilot.{key}"));
            let gains = CascadeGains {
                altitude: g(&c.altitude, "altitude")?,
                climb_rate: g(&c.climb_rate, "climb_rate")?,
                attitude: [
                    g(&c.attitude[0], "attitude[0]")?,
                    g(&c.attitude[1], "attitude[1]")?,
                    g(&c.attitude[2], "attitude[2]")?,
                ],
                rate: [
                    g(&c.rate[0], "rate[0]")?,
                    g(&c.rate[1], "rate[1]")?,
                    g(&c.rate[2], "rate[2]")?,
                ],
            };
            let hover = aerial.hull().restoring().weight_n();
            let timing = c.timing();
            let cascade = Cascade::new(gains, hover, timing)
                .map_err(|e| src.invalid("aerial.autopilot", "a valid cascade", e))?;
            let geometry: Vec<RotorGeometry> = rotors
                .iter()
                .map(|r| {
                    let (lo, hi) = r.speed_limits_rad_s();
                    let w_ref = 0.5 * (lo + hi).max(1.0);
                    let (t, q) = r.thrust_torque(w_ref);
                    RotorGeometry {
                        position_m: r.r_m(),
                        axis: r.axis(),
                        spin: r.spin(),
                        torque_per_thrust_m: if t > 0.0 { q / t } else { 0.0 },
                        min_thrust_n: r.thrust_torque(lo).0,
                        max_thrust_n: r.thrust_torque(hi).0,
                    }
                })
                .collect();
            let allocation = Allocation::new(&geometry)
                .map_err(|e| src.invalid("rotor", "a rotor layout with full authority", e))?;
            Ok(Autopilot::Cascade(Box::new(CascadeAutopilot::new(
                cascade, timing, allocation,
            ))))
        }
    }
}
