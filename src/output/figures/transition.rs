//! The figures of a `transition`: the inputs (thruster voltages, moving surfaces, rotor
//! speeds), altitude with each flight phase's reference above the medium ζ, the path seen
//! from the side, and the position (north x, east y), depth and attitude (roll, pitch,
//! heading). Time in air (ζ ≥ 0.5) is shaded, and so is a hold at the surface while the arms
//! move; each shading is listed once per figure, in its first panel's legend.

use super::samples::{air_intervals, degrees, span_of, time_series, unwrapped_degrees};
use super::spec::{AIR_SHADE, HOLD_SHADE};
use super::{
    ALTITUDE, DEPTH, Figure, Panel, Series, Shading, TIME, actuator_lines, colour, panel_figure,
    surface_lines, water_surface, xz_path_panel,
};
use crate::output::run::CaseData;
use crate::output::schema;
use serde_json::Value;

/// The altitude reference of each flight phase of a transition over the phase's time span:
/// the CSV's [`schema::ALTITUDE_REF_M`] there (row by row, so a ramp or a step inside the
/// phase shows), or, in a CSV written before the column existed or where the column has a gap
/// inside the phase, the phase's final reference from the metrics as one level.
fn altitude_references(case: &CaseData, t_span: (f64, f64)) -> Vec<Series> {
    let t = case.columns.t();
    let column = case.columns.get(schema::ALTITUDE_REF_M);
    final_altitude_references(case, t_span)
        .into_iter()
        .map(|(name, r, (a, b))| {
            // The rows of the phase with a reference: the column is NaN outside flight
            // phases, so the rows at a boundary shared with another phase drop out.
            let rows = column.and_then(|c| {
                let inside: Vec<usize> = (0..t.len())
                    .filter(|&i| t[i] >= a && t[i] <= b && c[i].is_finite())
                    .collect();
                let (&i0, &i1) = (inside.first()?, inside.last()?);
                (inside.len() == i1 - i0 + 1).then_some((c, i0, i1 + 1))
            });
            match rows {
                Some((c, i0, i1)) => Series::reference(
                    format!("altitude reference ({name})"),
                    time_series(&t[i0..i1], |i| c[i0 + i]),
                ),
                None => Series::reference(
                    format!("final altitude reference ({name})"),
                    vec![(a, r), (b, r)],
                ),
            }
        })
        .collect()
}

/// The final altitude reference of each flight phase of a transition, over the phase's time
/// span, from the metrics and the `start`/`end` events: one level per phase.
/// Phases are cut to the plotted time `t_start..=t_end`.
fn final_altitude_references(
    case: &CaseData,
    (t_start, t_end): (f64, f64),
) -> Vec<(String, f64, (f64, f64))> {
    let events = case.metrics.get("events").and_then(Value::as_array);
    let time_of = |what: &str| {
        events.and_then(|ev| {
            ev.iter().find_map(|e| {
                (e.get("event")?.as_str()? == what).then(|| e.get("t_s")?.as_f64())?
            })
        })
    };
    let Some(phases) = case.metrics.get("flight").and_then(Value::as_array) else {
        return Vec::new();
    };
    phases
        .iter()
        .filter_map(|p| {
            let name = p.get("phase")?.as_str()?;
            let r = p
                .get("metrics")?
                .get("altitude")?
                .get("final_reference")?
                .as_f64()?;
            let start = time_of(&format!("start {name}"))?.max(t_start);
            let end = time_of(&format!("end {name}")).unwrap_or(t_end).min(t_end);
            (start <= end).then(|| (name.to_owned(), r, (start, end)))
        })
        .collect()
}

/// The arm motions of the metrics, cut to `t_span`, each labelled: a hold when the vehicle
/// does not move meanwhile (the published model's surface phase), else the motion alone.
fn holds(case: &CaseData, (t0, t1): (f64, f64)) -> Vec<((f64, f64), String)> {
    let c = &case.columns;
    let t = c.t();
    let (x, z) = (c.col(schema::X_M), c.col(schema::Z_M));
    let motions = case.metrics.get("arm_motions").and_then(Value::as_array);
    motions
        .into_iter()
        .flatten()
        .filter_map(|m| {
            let a = m.get("start_s")?.as_f64()?.max(t0);
            let b = m.get("end_s")?.as_f64()?.min(t1);
            let what = m.get("motion")?.as_str()?;
            if a >= b {
                return None;
            }
            let rows: Vec<usize> = (0..t.len()).filter(|&i| t[i] >= a && t[i] <= b).collect();
            let still = rows
                .windows(2)
                .all(|w| x[w[0]] == x[w[1]] && z[w[0]] == z[w[1]]);
            let label = if still {
                format!("hold at the surface, arms {what} ({a:.1}-{b:.1} s)")
            } else {
                format!("arms {what} ({a:.1}-{b:.1} s)")
            };
            Some(((a, b), label))
        })
        .collect()
}

/// The shadings of a transition's time panels, built once: in air, and each hold.
struct Shadings(Vec<Shading>);

impl Shadings {
    fn new(case: &CaseData, t_span: (f64, f64)) -> Self {
        let c = &case.columns;
        let mut out = Vec::new();
        let air = air_intervals(c.t(), c.col(schema::ZETA));
        if !air.is_empty() {
            out.push(Shading {
                label: "in air (ζ ≥ 0.5)".into(),
                colour: AIR_SHADE,
                intervals: air,
                in_legend: false,
            });
        }
        for (span, label) in holds(case, t_span) {
            out.push(Shading {
                label,
                colour: HOLD_SHADE,
                intervals: vec![span],
                in_legend: false,
            });
        }
        Shadings(out)
    }

    /// `panels` with the shadings, listed in the first panel's legend only.
    fn apply(&self, mut panels: Vec<Panel>) -> Vec<Panel> {
        for (k, p) in panels.iter_mut().enumerate() {
            p.shading = self.0.clone();
            for s in &mut p.shading {
                s.in_legend = k == 0;
            }
        }
        panels
    }
}

/// `<case>-inputs` (when the vehicle has actuators), `<case>-altitude` (altitude above the
/// medium ζ), `<case>-path` and `<case>-states`.
pub(super) fn transition(case: &CaseData, out: &mut Vec<Figure>) {
    let c = &case.columns;
    let t = c.t();
    let t_span = (t[0], t[t.len() - 1]);
    let zeta = c.col(schema::ZETA);
    let shadings = Shadings::new(case, t_span);

    let mut inputs = Vec::new();
    let thrusters = actuator_lines(t, c.actuators(schema::THRUSTER_VOLTAGE), "V", 0);
    let surfaces = surface_lines(c);
    let rotors = actuator_lines(t, c.actuators(schema::ROTOR_SPEED), "ω", 4);
    for (quantity, unit, lines) in [
        ("thruster voltage V", "V", thrusters),
        ("deflection δ", "deg", surfaces),
        ("rotor speed ω", "rpm", rotors),
    ] {
        // A single line has no legend: its axis names the actuator instead.
        let desc = match lines.as_slice() {
            [] => continue,
            [one] if !one.is_zero() => format!("{} ({unit})", one.label),
            _ => format!("{quantity} ({unit})"),
        };
        inputs.push(Panel::new(TIME, &desc, lines).over(t));
    }
    if !inputs.is_empty() {
        out.push(panel_figure(
            format!("{}-inputs", case.name),
            format!("{}: inputs", case.name),
            shadings.apply(inputs),
        ));
    }

    let z = c.col(schema::Z_M);
    let mut series = vec![Series::line(
        "altitude −z",
        colour(0),
        time_series(t, |i| -z[i]),
    )];
    series.extend(altitude_references(case, t_span));
    series.push(water_surface(t_span));
    let altitude = Panel::new(TIME, ALTITUDE, series).over(t);
    let mut medium = Panel::new(
        TIME,
        "medium ζ (1 air, 0 water)",
        vec![Series::line(
            "medium ζ",
            colour(2),
            time_series(t, |i| zeta[i]),
        )],
    )
    .over(t);
    medium.y_range = Some((-0.05, 1.05));
    out.push(panel_figure(
        format!("{}-altitude", case.name),
        format!("{}: altitude and medium", case.name),
        shadings.apply(vec![altitude, medium]),
    ));

    let x = c.col(schema::X_M);
    let mut xz = xz_path_panel(case, ALTITUDE, 0);
    xz.series.push(water_surface(span_of(x)));
    out.push(panel_figure(
        format!("{}-path", case.name),
        format!("{}: path seen from the side", case.name),
        vec![xz],
    ));

    let y = c.col(schema::Y_M);
    let position = vec![
        Series::measured("north x", colour(0), time_series(t, |i| x[i])),
        Series::measured("east y", colour(2), time_series(t, |i| y[i])),
    ];
    let depth = Series::line("depth z", colour(1), time_series(t, |i| -z[i]));
    let theta = degrees(c.col(schema::THETA_RAD));
    let heading = unwrapped_degrees(c.col(schema::PSI_RAD));
    let mut attitude = Vec::new();
    if let Some(phi) = c.get(schema::PHI_RAD) {
        let roll = degrees(phi);
        attitude.push(Series::measured(
            "roll φ",
            colour(4),
            time_series(t, |i| roll[i]),
        ));
    }
    attitude.push(Series::measured(
        "pitch θ",
        colour(3),
        time_series(t, |i| theta[i]),
    ));
    attitude.push(Series::measured(
        "heading ψ",
        colour(5),
        time_series(t, |i| heading[i]),
    ));
    out.push(panel_figure(
        format!("{}-states", case.name),
        format!("{}: position and attitude", case.name),
        shadings.apply(vec![
            Panel::new(TIME, "north x, east y (m)", position).over(t),
            Panel::new(TIME, DEPTH, vec![depth]).depth().over(t),
            Panel::new(TIME, "roll φ, pitch θ, heading ψ (deg)", attitude).over(t),
        ]),
    ));
}
