//! The figures of the flight kinds (`hover`, `flight`): altitude against its setpoint, the
//! three attitude angles against theirs, and the rotor speeds.

use super::samples::{degrees, time_series, unwrapped_degrees};
use super::{ALTITUDE, Figure, Panel, Series, TIME, actuator_lines, colour, panel_figure};
use crate::output::OutputError;
use crate::output::run::CaseData;
use crate::output::schema;

/// One attitude panel: the legend label, the angle's column (rad), its setpoint's column
/// (deg), the axis title, and whether the angle is the wrapped heading.
type AnglePanel = (&'static str, &'static str, &'static str, &'static str, bool);

const ANGLES: [AnglePanel; 3] = [
    (
        "roll φ",
        schema::PHI_RAD,
        schema::ROLL_REF_DEG,
        "roll φ (deg)",
        false,
    ),
    (
        "pitch θ",
        schema::THETA_RAD,
        schema::PITCH_REF_DEG,
        "pitch θ (deg)",
        false,
    ),
    (
        "yaw ψ",
        schema::PSI_RAD,
        schema::YAW_REF_DEG,
        "yaw ψ (deg)",
        true,
    ),
];

/// `<case>-altitude`, `<case>-attitude` (three panels) and `<case>-rotors`. Fails when the
/// CSV lacks a setpoint column or the roll column.
pub(super) fn flight(case: &CaseData, out: &mut Vec<Figure>) -> Result<(), OutputError> {
    let c = &case.columns;
    let t = c.t();
    let z = c.col(schema::Z_M);
    let reference = c.column(schema::ALTITUDE_REF_M)?;
    out.push(panel_figure(
        format!("{}-altitude", case.name),
        format!("{}: altitude", case.name),
        vec![
            Panel::new(
                TIME,
                ALTITUDE,
                vec![
                    Series::line("altitude −z", colour(0), time_series(t, |i| -z[i])),
                    Series::reference("altitude reference", time_series(t, |i| reference[i])),
                ],
            )
            .over(t),
        ],
    ));
    let mut panels = Vec::new();
    for (label, column, ref_column, desc, heading) in ANGLES {
        let actual = if heading {
            unwrapped_degrees(c.column(column)?)
        } else {
            degrees(c.column(column)?)
        };
        let reference = c.column(ref_column)?;
        panels.push(
            Panel::new(
                TIME,
                desc,
                vec![
                    Series::line(label, colour(0), time_series(t, |i| actual[i])),
                    Series::reference(
                        format!("{} reference", label.split(' ').next().unwrap_or(label)),
                        time_series(t, |i| reference[i]),
                    ),
                ],
            )
            .over(t),
        );
    }
    out.push(panel_figure(
        format!("{}-attitude", case.name),
        format!("{}: attitude", case.name),
        panels,
    ));
    let rotors = actuator_lines(t, c.actuators(schema::ROTOR_SPEED), "ω", 0);
    out.push(panel_figure(
        format!("{}-rotors", case.name),
        format!("{}: rotor speeds", case.name),
        vec![Panel::new(TIME, "rotor speed ω (rpm)", rotors).over(t)],
    ));
    Ok(())
}
