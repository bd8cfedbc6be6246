//! `acutus trim`: a vehicle's steady cruise (or hover) from [`crate::analysis`], printed as a
//! table, as JSON, or as the `[initial]` block a scenario starts from. The operating point's
//! options ([`TrimPoint`]) are shared with `acutus linearize`.

use super::CliError;
use crate::analysis::{self, AnalysisError, Cruise, Hover, Thrust, Trim};
use crate::config::load_vehicle;
use crate::output::write_file;
use crate::vehicle::{IDX_VEL, Inputs, Vehicle};
use nalgebra::Vector3;
use std::io::Write;
use std::path::PathBuf;

/// The operating point of `acutus trim` and `acutus linearize`.
#[derive(Debug, clap::Args)]
pub struct TrimPoint {
    /// Vehicle file (TOML).
    pub vehicle: PathBuf,
    /// Speed through the water |v|, m/s: the thrusters' common command is solved for.
    #[arg(
        long,
        value_name = "M_S",
        group = "thrust",
        allow_negative_numbers = true
    )]
    pub speed: Option<f64>,
    /// Every thruster's command, V (a propeller's: rad/s of shaft speed): the speed follows.
    #[arg(
        long,
        value_name = "VOLTS",
        group = "thrust",
        allow_negative_numbers = true
    )]
    pub thruster_v: Option<f64>,
    /// Every thruster's command as a fraction of its max_command_v (0.75: the paper's 12 V).
    #[arg(
        long,
        value_name = "FRACTION",
        group = "thrust",
        allow_negative_numbers = true
    )]
    pub thruster_fraction: Option<f64>,
    /// Depth of the body origin, m (default 5).
    #[arg(
        long,
        value_name = "M",
        default_value_t = 5.0,
        conflicts_with = "hover",
        allow_negative_numbers = true
    )]
    pub depth: f64,
    /// Depth rate, m/s, positive down (default 0: level).
    #[arg(
        long,
        value_name = "M_S",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub depth_rate: f64,
    /// Turn rate, degrees per second (default 0: straight).
    #[arg(
        long,
        value_name = "DEG_S",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub turn_rate: f64,
    /// Heading, degrees (default 0: north).
    #[arg(
        long,
        value_name = "DEG",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub heading: f64,
    /// Trim the aerial model instead: a hover at rest with the rotors on.
    #[arg(long, conflicts_with_all = ["thrust", "depth_rate", "turn_rate"])]
    pub hover: bool,
    /// With --hover: the altitude, m (default 2).
    #[arg(
        long,
        value_name = "M",
        default_value_t = 2.0,
        requires = "hover",
        allow_negative_numbers = true
    )]
    pub altitude: f64,
}

/// Arguments of `acutus trim`.
#[derive(Debug, clap::Args)]
pub struct TrimArgs {
    /// The operating point.
    #[command(flatten)]
    pub point: TrimPoint,
    /// Print the trim as JSON instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Write the scenario block (`[initial]` with `[initial.trim]`) to this file (replaced
    /// atomically).
    #[arg(short, long, value_name = "FILE", conflicts_with = "hover")]
    pub output: Option<PathBuf>,
}

fn bad(option: &'static str, value: f64, constraint: &str) -> CliError {
    CliError::Acutus(
        AnalysisError::BadOption {
            option,
            value: value.to_string(),
            constraint: constraint.to_string(),
        }
        .into(),
    )
}

fn finite(option: &'static str, value: f64) -> Result<f64, CliError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(bad(option, value, "must be a finite number"))
    }
}

/// Loads the vehicle and solves its trim at the point; the point in words.
pub(super) fn solve(a: &TrimPoint) -> Result<(Vehicle, Trim, String), CliError> {
    let heading_rad = finite("--heading", a.heading)?.to_radians();
    if a.hover {
        let altitude = finite("--altitude", a.altitude)?;
        if altitude <= 0.0 {
            return Err(bad(
                "--altitude",
                altitude,
                "must be > 0 m (above the water)",
            ));
        }
        let vehicle = load_vehicle(&a.vehicle)?;
        let target = Hover {
            position_m: Vector3::new(0.0, 0.0, -altitude),
            heading_rad,
        };
        let trim = analysis::hover(&vehicle, &target).map_err(crate::Error::from)?;
        return Ok((vehicle, trim, format!("hover at {altitude} m altitude")));
    }
    let depth = finite("--depth", a.depth)?;
    if depth <= 0.0 {
        return Err(bad("--depth", depth, "must be > 0 m (under water)"));
    }
    let (depth_rate, turn_rate) = (
        finite("--depth-rate", a.depth_rate)?,
        finite("--turn-rate", a.turn_rate)?,
    );
    let vehicle = load_vehicle(&a.vehicle)?;
    let mut base = Inputs::default();
    let n = vehicle.thrusters().len();
    let (thrust, drive) = match (a.speed, a.thruster_v, a.thruster_fraction) {
        (Some(s), _, _) => {
            if !(s.is_finite() && s > 0.0) {
                return Err(bad("--speed", s, "must be a finite number of m/s > 0"));
            }
            (Thrust::Speed(s), format!("at {s} m/s"))
        }
        (None, Some(v), _) => {
            let v = finite("--thruster-v", v)?;
            base.thrusters_v[..n].fill(v);
            (Thrust::Given, format!("thrusters at {v} V"))
        }
        (None, None, Some(f)) => {
            if !(f.is_finite() && (-1.0..=1.0).contains(&f)) {
                return Err(bad("--thruster-fraction", f, "must be in [-1, 1]"));
            }
            for (k, th) in vehicle.thrusters().iter().enumerate() {
                base.thrusters_v[k] = f * th.max_command_v();
            }
            (Thrust::Given, format!("thrusters at {f} of their range"))
        }
        (None, None, None) => {
            return Err(CliError::Acutus(
                AnalysisError::BadOption {
                    option: "--speed",
                    value: "none".into(),
                    constraint: "give --speed, --thruster-v or --thruster-fraction".into(),
                }
                .into(),
            ));
        }
    };
    let target = Cruise {
        position_m: Vector3::new(0.0, 0.0, depth),
        heading_rad,
        depth_rate_m_s: depth_rate,
        turn_rate_rad_s: turn_rate.to_radians(),
        thrust,
    };
    let trim = analysis::cruise(&vehicle, &target, &base).map_err(crate::Error::from)?;
    let heading = format!(
        "cruise at {depth} m depth, {drive}, depth rate {depth_rate} m/s, turn rate {turn_rate} \
         deg/s"
    );
    Ok((vehicle, trim, heading))
}

pub(super) fn trim(a: TrimArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let (vehicle, trim, heading) = solve(&a.point)?;
    report(&vehicle, &a, &trim, &heading, out)
}

/// Prints the trim (table or JSON) and writes the scenario block where asked.
fn report(
    vehicle: &Vehicle,
    a: &TrimArgs,
    trim: &Trim,
    heading: &str,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let block = (!a.point.hover).then(|| scenario_block(&a.point, trim));
    if let (Some(path), Some(block)) = (&a.output, &block) {
        write_file(path, block.as_bytes()).map_err(crate::Error::from)?;
    }
    if a.json {
        let mut v = trim.to_json();
        v["vehicle"] = serde_json::json!(vehicle.name());
        return print_json(&v, out);
    }
    describe(vehicle, trim, heading, out)?;
    if let Some(block) = block {
        match &a.output {
            Some(path) => writeln!(out, "wrote the scenario block to {}", path.display())?,
            None => write!(out, "\n{block}")?,
        }
    }
    Ok(())
}

/// Prints `v` as pretty JSON.
pub(super) fn print_json(v: &serde_json::Value, out: &mut dyn Write) -> Result<(), CliError> {
    writeln!(
        out,
        "{}",
        serde_json::to_string_pretty(v).unwrap_or_default()
    )?;
    Ok(())
}

/// The trim as lines of text: the point, the residual, the state and the controls.
pub(super) fn describe(
    vehicle: &Vehicle,
    trim: &Trim,
    heading: &str,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let e = trim.euler();
    let s = trim.state.as_slice();
    let nu = &s[IDX_VEL..IDX_VEL + 6];
    writeln!(out, "trim of {}: {heading}", vehicle.name())?;
    writeln!(
        out,
        "  residual {:.2e} after {} iterations",
        trim.residual, trim.iterations
    )?;
    writeln!(
        out,
        "  speed {:.4} m/s: u {:.4}, v {:.4}, w {:.4} m/s",
        Vector3::new(nu[0], nu[1], nu[2]).norm(),
        nu[0],
        nu[1],
        nu[2]
    )?;
    writeln!(
        out,
        "  rates p {:.3e}, q {:.3e}, r {:.3e} rad/s",
        nu[3], nu[4], nu[5]
    )?;
    writeln!(
        out,
        "  roll {:.3} deg, pitch {:.3} deg",
        e.roll.to_degrees(),
        e.pitch.to_degrees()
    )?;
    for c in &trim.controls {
        let (value, unit) = c.display_value();
        writeln!(out, "  {:<12} {value:.4} {unit}", c.name)?;
    }
    Ok(())
}

/// The block a scenario starts from: `[initial]` at the trim's position and heading, and
/// `[initial.trim]` with what was asked; the scenario's own section gives the thrust.
fn scenario_block(a: &TrimPoint, trim: &Trim) -> String {
    let thrust = trim
        .controls
        .iter()
        .find(|c| c.name == "thrusters")
        .map(|c| {
            if c.unit == "V" {
                format!("thruster_v = {}", c.value)
            } else {
                format!("thruster_fraction = {}", c.value / c.range.1)
            }
        })
        .or(a.thruster_v.map(|v| format!("thruster_v = {v}")))
        .or(a
            .thruster_fraction
            .map(|f| format!("thruster_fraction = {f}")))
        .unwrap_or_default();
    format!(
        "# Start from this trim; the scenario's section gives the thrust: {thrust}.\n\
         [initial]\n\
         position_m = [0.0, 0.0, {:?}]\n\
         euler_deg = [0.0, 0.0, {:?}]\n\n\
         [initial.trim]\n\
         depth_rate_m_s = {:?}\n\
         turn_rate_deg_s = {:?}\n",
        a.depth, a.heading, a.depth_rate, a.turn_rate
    )
}
