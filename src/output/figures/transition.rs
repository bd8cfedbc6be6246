//! The figures of a `transition`: the inputs (thruster voltages, moving surfaces, rotor
//! speeds), altitude with each flight phase's reference and the medium ζ, the path in the x-z
//! plane, and north x, depth and pitch; time in air (ζ ≥ 0.5) shaded.

use super::samples::{air_intervals, degrees, span_of, time_series};
use super::spec::AIR_SHADE;
use super::{
    ALTITUDE, DEPTH, Figure, NORTH, Panel, Secondary, Series, Shading, TIME, actuator_lines,
    colour, panel_figure, surface_lines, water_surface, xz_path_panel,
};
use crate::output::run::CaseData;
use crate::output::schema;
use serde_json::Value;

/// The altitude reference of each flight phase of a transition over the phase's time span:
/// the CSV's [`schema::ALTITUDE_REF_M`] there (row by row, so a ramp or a step inside the
/// phase shows), or, in a CSV written before the column existed or where the column has a gap
/// inside the phase, the phase's final reference from the metrics as one level.
fn altitude_references(case: &CaseData, t_end: f64) -> Vec<Series> {
    let t = case.columns.t();
    let column = case.columns.get(schema::ALTITUDE_REF_M);
    final_altitude_references(case, t_end)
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
fn final_altitude_references(case: &CaseData, t_end: f64) -> Vec<(String, f64, (f64, f64))> {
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
            let start = time_of(&format!("start {name}"))?;
            let end = time_of(&format!("end {name}")).unwrap_or(t_end);
            Some((name.to_owned(), r, (start, end)))
        })
        .collect()
}

/// `<case>-inputs` (when the vehicle has actuators), `<case>-altitude`, `<case>-path` and
/// `<case>-states`.
pub(super) fn transition(case: &CaseData, out: &mut Vec<Figure>) {
    let c = &case.columns;
    let t = c.t();
    let t_span = (t[0], t[t.len() - 1]);
    let zeta = c.col(schema::ZETA);
    let air = air_intervals(t, zeta);
    let shaded = |mut p: Panel| {
        if !air.is_empty() {
            p.shading = Some(Shading {
                label: "in air (ζ ≥ 0.5)".into(),
                colour: AIR_SHADE,
                intervals: air.clone(),
            });
        }
        p
    };

    let mut inputs = Vec::new();
    let thrusters = actuator_lines(t, c.actuators(schema::THRUSTER_VOLTAGE), "V", 0);
    if !thrusters.is_empty() {
        inputs.push(shaded(
            Panel::new(TIME, "thruster voltage V (V)", thrusters).over(t),
        ));
    }
    let surfaces = surface_lines(c);
    if !surfaces.is_empty() {
        inputs.push(shaded(
            Panel::new(TIME, "deflection δ (deg)", surfaces).over(t),
        ));
    }
    let rotors = actuator_lines(t, c.actuators(schema::ROTOR_SPEED), "ω", 4);
    if !rotors.is_empty() {
        inputs.push(shaded(
            Panel::new(TIME, "rotor speed ω (rpm)", rotors).over(t),
        ));
    }
    if !inputs.is_empty() {
        out.push(panel_figure(
            format!("{}-inputs", case.name),
            format!("{}: inputs", case.name),
            inputs,
        ));
    }

    let z = c.col(schema::Z_M);
    let mut series = vec![Series::line(
        "altitude −z",
        colour(0),
        time_series(t, |i| -z[i]),
    )];
    series.extend(altitude_references(case, t_span.1));
    series.push(water_surface(t_span));
    let mut altitude = Panel::new(TIME, ALTITUDE, series).over(t);
    altitude.secondary = Some(Secondary {
        y_desc: "medium ζ (1 air, 0 water)".into(),
        range: (-0.05, 1.05),
        series: Series::line("medium ζ", colour(2), time_series(t, |i| zeta[i])),
    });
    out.push(panel_figure(
        format!("{}-altitude", case.name),
        format!("{}: altitude and medium", case.name),
        vec![altitude],
    ));

    let x = c.col(schema::X_M);
    let mut xz = xz_path_panel(case, ALTITUDE, 0);
    xz.series.push(water_surface(span_of(x)));
    out.push(panel_figure(
        format!("{}-path", case.name),
        format!("{}: path in the x-z plane", case.name),
        vec![xz],
    ));

    let theta = degrees(c.col(schema::THETA_RAD));
    let north = Series::line("north x", colour(0), time_series(t, |i| x[i]));
    let depth = Series::line("depth z", colour(1), time_series(t, |i| -z[i]));
    let pitch = Series::line("pitch θ", colour(3), time_series(t, |i| theta[i]));
    out.push(panel_figure(
        format!("{}-states", case.name),
        format!("{}: position and pitch", case.name),
        vec![
            shaded(Panel::new(TIME, NORTH, vec![north]).over(t)),
            shaded(Panel::new(TIME, DEPTH, vec![depth]).depth().over(t)),
            shaded(Panel::new(TIME, "pitch θ (deg)", vec![pitch]).over(t)),
        ],
    ));
}
