//! `acutus check`: validate a file and print what a designer wants to see at a glance.

use super::CliError;
use crate::actuators::AdvanceSpeed;
use crate::config::{Overrides, Source, VehicleFile, load_vehicle_file};
use crate::integrator::Method;
use crate::math::Number;
use crate::rigid_body::Coriolis;
use crate::scenario::{Integrator, RunSettings, Scenario};
use crate::vehicle::Vehicle;
use nalgebra::{Matrix6, SymmetricEigen, Vector3, Vector6};
use std::io::Write;
use std::path::Path;

/// Checks `path`; a scenario is loaded with `overrides` (the CLI's default vehicle).
pub(super) fn check(
    path: &Path,
    overrides: &Overrides,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let src = Source::load(path)?;
    // A scenario is recognised by its `kind` key; anything else is checked as a vehicle, so a
    // malformed file gets the vehicle parser's message with its line and column.
    let is_scenario =
        toml::from_str::<toml::Table>(src.text()).is_ok_and(|t| t.contains_key("kind"));
    if is_scenario {
        let sc = Scenario::load(path, overrides)?;
        writeln!(out, "{}: valid scenario", path.display())?;
        writeln!(out, "  name {}, kind {}", sc.name(), sc.kind().as_str())?;
        let s = sc.settings();
        writeln!(
            out,
            "  {} ({} steps), inputs {}, every {} step(s) recorded",
            describe_integration(s),
            s.steps(),
            match s.input_timing() {
                crate::config::InputTiming::Held => "held over each step",
                crate::config::InputTiming::Stage => "evaluated at stage times",
            },
            s.decimation()
        )?;
        writeln!(out, "  vehicle {}", sc.vehicle_path().display())?;
        if let Integrator::Fixed(m) = s.integrator()
            && let Some((line, _)) = stable_step(sc.vehicle(), m, Some(s.dt_s()))
        {
            writeln!(out, "  {line}")?;
        }
        if let Some(t) = sc.cases().first().map(|c| &c.parameters()["trim"])
            && t.is_object()
        {
            let controls: Vec<String> = t["controls"]
                .as_object()
                .into_iter()
                .flatten()
                .map(|(k, v)| format!("{k} {:.4}", v.as_f64().unwrap_or(f64::NAN)))
                .collect();
            writeln!(
                out,
                "  starts from trim: {:.4} m/s, roll {:.3} deg, pitch {:.3} deg, {} (residual \
                 {:.1e})",
                t["speed_m_s"].as_f64().unwrap_or(f64::NAN),
                t["roll_deg"].as_f64().unwrap_or(f64::NAN),
                t["pitch_deg"].as_f64().unwrap_or(f64::NAN),
                controls.join(", "),
                t["residual"].as_f64().unwrap_or(f64::NAN)
            )?;
        }
        describe_vehicle(sc.vehicle_file(), out)?;
    } else {
        let v = load_vehicle_file(path)?;
        writeln!(out, "{}: valid vehicle", path.display())?;
        describe_vehicle(&v, out)?;
        if let Some((line, _)) = stable_step(v.vehicle(), Method::Rk4, None) {
            writeln!(out, "  {line}")?;
        }
    }
    Ok(())
}

/// The largest step `method` takes stably on `vehicle` ([`crate::analysis::vehicle_step_limit`])
/// in words, with whether `dt_s` exceeds it.
pub(super) fn stable_step(
    vehicle: &Vehicle,
    method: Method,
    dt_s: Option<f64>,
) -> Option<(String, bool)> {
    let limit = crate::analysis::vehicle_step_limit(vehicle, &method.tableau())?;
    let exceeds = dt_s.is_some_and(|dt| dt > limit.step_s);
    let verdict = match dt_s {
        Some(dt) if exceeds => format!("; dt = {dt} s exceeds it"),
        Some(dt) => format!("; dt = {dt} s is within it"),
        None => String::new(),
    };
    let l = limit.mode.eigenvalue;
    let lambda = if limit.mode.oscillatory {
        format!("{:.3} ± {:.3}i", l.re, l.im)
    } else {
        format!("{:.3}", l.re)
    };
    let line = format!(
        "largest stable {method} step {:.4} s (the {} mode, {}, λ = {lambda} /s){verdict}",
        limit.step_s, limit.mode.motion, limit.at
    );
    Some((line, exceeds))
}

/// The run's integration in words: `100 s at dt = 0.01 s with rk4`, or for Dormand-Prince
/// `100 s sampled every 0.01 s with dopri5 (rtol = 1e-8, atol = 1e-10)`.
pub(super) fn describe_integration(s: &RunSettings) -> String {
    match s.integrator() {
        Integrator::Fixed(m) => format!("{} s at dt = {} s with {m}", s.duration_s(), s.dt_s()),
        Integrator::Dopri5(tol) => format!(
            "{} s sampled every {} s with dopri5 (rtol = {}, atol = {})",
            s.duration_s(),
            s.dt_s(),
            Number(tol.rtol),
            Number(tol.atol)
        ),
    }
}

fn v3(v: &Vector3<f64>) -> String {
    format!("[{:.4}, {:.4}, {:.4}]", v.x, v.y, v.z)
}

fn describe_vehicle(file: &VehicleFile, out: &mut dyn Write) -> Result<(), CliError> {
    let v = file.vehicle();
    let hull = v.hull();
    let rb = hull.rigid_body();
    let rs = hull.restoring();
    let (w, b) = (rs.weight_n(), rs.buoyancy_n());
    writeln!(out, "  name {}", v.name())?;
    writeln!(out, "  mass m = {} kg", rb.mass_kg())?;
    if let Some(d) = file.max_depth_m() {
        writeln!(
            out,
            "  depth rating max_depth_m = {d} m (recorded in each run's depth_rating)"
        )?;
    }
    let sense = if w < b {
        "positively buoyant: rises at rest"
    } else if w > b {
        "negatively buoyant: sinks at rest"
    } else {
        "neutrally buoyant"
    };
    writeln!(
        out,
        "  weight W = {w:.4} N, buoyancy B = {b:.4} N, W - B = {:.4} N ({sense})",
        w - b
    )?;
    writeln!(
        out,
        "  centre of gravity r_g = {} m, centre of buoyancy r_b = {} m (body FRD)",
        v3(&rs.r_g_m()),
        v3(&rs.r_b_m())
    )?;
    let bg = rs.r_g_m() - rs.r_b_m();
    writeln!(out, "  CB to CG r_g - r_b = {} m", v3(&bg))?;
    match rs.static_trim() {
        Some((roll, pitch)) => writeln!(
            out,
            "  static trim at rest: roll {:.3} deg, pitch {:.3} deg",
            roll.to_degrees() + 0.0,
            pitch.to_degrees() + 0.0
        )?,
        None => writeln!(
            out,
            "  static trim at rest: none (W r_g = B r_b: neutral in every attitude)"
        )?,
    }
    let m: Matrix6<f64> = *hull.mass_matrix();
    writeln!(
        out,
        "  total mass matrix M = M_RB + M_A (SI: kg, kg m, kg m^2):"
    )?;
    for i in 0..6 {
        let row: Vec<String> = (0..6).map(|j| format!("{:>10.4}", m[(i, j)])).collect();
        writeln!(out, "    {}", row.join(" "))?;
    }
    let eig = SymmetricEigen::new(m).eigenvalues;
    let (lo, hi) = (eig.min(), eig.max());
    writeln!(
        out,
        "  eigenvalues of M in [{lo:.4e}, {hi:.4e}], condition number {:.3e}",
        hi / lo
    )?;
    writeln!(
        out,
        "  Coriolis-centripetal terms: C_RB {}, C_A {}",
        on_off(rb.coriolis() == Coriolis::Included),
        hull.added_mass().coriolis().as_str()
    )?;
    dissipation("damping", hull.damping(), 3.0, 3.0, out)?;
    if let Some(drag) = hull.drag() {
        describe_drag(drag, out)?;
    }
    describe_derivatives(file, out)?;
    for s in v.surfaces() {
        let (lo, hi) = s.limits_rad();
        let (hinge_pt, arm, rot) = s.arm();
        writeln!(
            out,
            "  control surface {} ({}): area {} m^2, centre of pressure {} m (hinge point {}, arm {}, turning with {}), hinge axis {}, limits [{:.1}, {:.1}] deg, {}",
            s.name(),
            s.kind().as_str(),
            s.area_m2(),
            v3(&s.r_cp_m()),
            v3(&hinge_pt),
            v3(&arm),
            match rot {
                crate::actuators::CpArm::Deflection => "the deflection",
                crate::actuators::CpArm::FlowAngleEq9 => "the flow angle (paper eq. 9)",
                crate::actuators::CpArm::FlowAngleSideways => "the flow angle, sideways only",
            },
            v3(&s.hinge()),
            lo.to_degrees(),
            hi.to_degrees(),
            match &s.options().analytic {
                None => format!("table {}", s.coefficients().source().display()),
                Some(m) => format!(
                    "analytic lift: C_L_alpha {:.6} /rad, C_D0 {}, k {:.6}{}",
                    m.lift_slope_per_rad,
                    m.cd0,
                    m.induced_drag_factor,
                    m.stall.map_or(String::new(), |st| format!(
                        ", stall at {:.1} deg",
                        st.angle_rad.to_degrees()
                    ))
                ),
            }
        )?;
    }
    let rho = v.environment().water_density_kg_m3;
    for t in v.thrusters() {
        let vmax = t.max_command_v();
        let still = nalgebra::Vector3::zeros();
        let (fwd, _) = t.thrust_torque(vmax, &still, rho);
        let (rev, _) = t.thrust_torque(-vmax, &still, rho);
        let Some(table) = t.table() else {
            let p = t
                .propeller()
                .expect("a thruster without a table is a propeller");
            let (w, td) = p.fractions();
            let (kt, kq) = p.coefficients();
            let advance = match p.advance_speed() {
                AdvanceSpeed::Surge => "U_a = axial speed",
                AdvanceSpeed::Speed => "U_a = |v|",
            };
            writeln!(
                out,
                "  propeller {}: position {} m, direction {}, diameter {} m, speed +/-{:.1} rpm, thrust at rest {:.2} N at +max and {:.2} N at -max, K_T(J) = {}, K_Q(J) = {}, {advance}, wake {}, thrust deduction {}, lag {} s",
                t.name(),
                v3(&t.r_m()),
                v3(&t.axis()),
                p.diameter_m(),
                vmax * 30.0 / std::f64::consts::PI,
                fwd,
                rev,
                polynomial(&kt),
                polynomial(&kq),
                w,
                td,
                t.time_constant_s(),
            )?;
            continue;
        };
        writeln!(
            out,
            "  thruster {}: position {} m, direction {}, command +/-{} V, thrust {:.2} N at +{} V and {:.2} N at -{} V, lag {} s, table {}",
            t.name(),
            v3(&t.r_m()),
            v3(&t.axis()),
            vmax,
            fwd,
            vmax,
            rev,
            vmax,
            t.time_constant_s(),
            table.source().display()
        )?;
        if let Some(a) = t.table_advance() {
            let at = |u: f64| t.thrust_torque(vmax, &(u * t.axis()), rho).0;
            writeln!(
                out,
                "    advance-speed correction: diameter {} m, K_T(J)/K_T(0) = {}, {}, {}, wake {}, thrust deduction {}; thrust at +{} V: {:.2} N at 1 m/s, {:.2} N at 2 m/s ahead",
                a.diameter_m,
                polynomial(&a.kt_shape),
                a.kq_shape
                    .map_or("torque uncorrected".to_string(), |q| format!(
                        "K_Q(J)/K_Q(0) = {}",
                        polynomial(&q)
                    )),
                match a.advance_speed {
                    AdvanceSpeed::Surge => "U_a = axial speed",
                    AdvanceSpeed::Speed => "U_a = |v|",
                },
                a.wake_fraction,
                a.thrust_deduction,
                vmax,
                at(1.0),
                at(2.0),
            )?;
        }
    }
    describe_aerial(file, out)
}

/// The `[hydrodynamic_derivatives]`: each force term with its unit, each added-mass one with
/// its entry of M_A (already in M above).
fn describe_derivatives(file: &VehicleFile, out: &mut dyn Write) -> Result<(), CliError> {
    let v = file.vehicle();
    let surfaces: Vec<String> = v.surfaces().iter().map(|s| s.name().to_owned()).collect();
    if let Some(d) = v.derivatives() {
        writeln!(
            out,
            "  hydrodynamic derivatives ({} terms, added to tau in water, {{b}} about the origin):",
            d.terms().len()
        )?;
        for t in d.terms() {
            let name = crate::hydro::TermName {
                term: t,
                surfaces: &surfaces,
            };
            writeln!(out, "    {name} = {} {}", t.coefficient, t.unit())?;
        }
    }
    for a in file.added_mass_derivatives() {
        let (i, j) = (a.row, a.column);
        let entry = if i == j {
            format!("M_A[{i}][{i}]")
        } else {
            format!("M_A[{i}][{j}] = M_A[{j}][{i}]")
        };
        writeln!(
            out,
            "  added-mass derivative {} = {} {} ({entry} = {}, in M above)",
            a.name,
            a.value,
            a.unit(),
            -a.value
        )?;
    }
    Ok(())
}

/// The aerial part: the body in air, each rotor, what hover asks of the rotors, the autopilot.
fn describe_aerial(file: &VehicleFile, out: &mut dyn Write) -> Result<(), CliError> {
    let v = file.vehicle();
    let air = v.aerial().hull();
    let rb = air.rigid_body();
    let w = air.restoring().weight_n();
    let m = air.mass_matrix();
    writeln!(
        out,
        "  in air: mass {} kg, weight W = {w:.4} N, centre of gravity {} m, M diagonal [{}] (kg, kg m^2)",
        rb.mass_kg(),
        v3(&air.restoring().r_g_m()),
        (0..6)
            .map(|i| format!("{:.4}", m[(i, i)]))
            .collect::<Vec<_>>()
            .join(", ")
    )?;
    dissipation("aerial drag", air.damping(), 10.0, 5.0, out)?;
    let rpm = 30.0 / std::f64::consts::PI;
    let rotors = v.rotors();
    for r in rotors {
        let (lo, hi) = r.speed_limits_rad_s();
        let (t_max, q_max) = r.thrust_torque(hi);
        let curve = match r.curve() {
            crate::actuators::RotorCurve::Quadratic { k_t, k_q } => {
                format!("k_T = {k_t:e} N s^2, k_Q = {k_q:e} N m s^2")
            }
            crate::actuators::RotorCurve::Tables { thrust, torque } => format!(
                "tables {} and {}",
                thrust.source().display(),
                torque.source().display()
            ),
        };
        writeln!(
            out,
            "  rotor {}: position {} m, thrust axis {}, spin {} about it, speed {:.1} to {:.1} rad/s ({:.0} to {:.0} rpm), at full speed thrust {t_max:.2} N and drag torque {q_max:.4} N m, lag {} s, inertia {} kg m^2, {curve}",
            r.name(),
            v3(&r.r_m()),
            v3(&r.axis()),
            if r.spin() > 0.0 {
                "right-handed"
            } else {
                "left-handed"
            },
            lo,
            hi,
            lo * rpm,
            hi * rpm,
            r.time_constant_s(),
            r.inertia_kg_m2(),
        )?;
    }
    if rotors.is_empty() {
        writeln!(out, "  rotors: none (the vehicle cannot fly)")?;
    } else {
        let full: f64 = rotors
            .iter()
            .map(|r| r.thrust_torque(r.speed_limits_rad_s().1).0)
            .sum();
        writeln!(
            out,
            "  rotors together: {full:.2} N at full speed, thrust-to-weight {:.2}",
            full / w
        )?;
        // Hover, level: each rotor carries W / n along body -z. That is the trim when every
        // axis is -z, the rotors' centroid is above the CG (no roll or pitch moment) and the
        // drag torques cancel (no yaw moment).
        let n = rotors.len() as f64;
        let share = w / n;
        let speeds: Vec<f64> = rotors.iter().map(|r| r.speed_for_thrust(share)).collect();
        let centroid = rotors.iter().map(|r| r.r_m()).sum::<Vector3<f64>>() / n;
        let r_g = air.restoring().r_g_m();
        let yaw: f64 = rotors
            .iter()
            .zip(&speeds)
            .map(|(r, &o)| r.spin() * r.thrust_torque(o).1)
            .sum();
        let torque_scale: f64 = rotors
            .iter()
            .zip(&speeds)
            .map(|(r, &o)| r.thrust_torque(o).1.abs())
            .sum();
        let balanced = rotors.iter().all(|r| r.axis().z < -1.0 + 1e-9)
            && (centroid.x - r_g.x).abs() < 1e-9
            && (centroid.y - r_g.y).abs() < 1e-9
            && yaw.abs() <= 1e-9 * torque_scale.max(f64::MIN_POSITIVE);
        if balanced {
            for (r, &omega) in rotors.iter().zip(&speeds) {
                let hi = r.speed_limits_rad_s().1;
                let reached = r.thrust_torque(omega).0 >= share * (1.0 - 1e-9);
                writeln!(
                    out,
                    "  hover, level, {}: W / {n} = {share:.2} N at {omega:.1} rad/s ({:.0} rpm), {:.0} % of full speed, {:.0} % of full thrust{}",
                    r.name(),
                    omega * rpm,
                    100.0 * omega / hi,
                    100.0 * share / r.thrust_torque(hi).0,
                    if reached {
                        ""
                    } else {
                        " (NOT reached at full speed)"
                    }
                )?;
            }
        } else {
            writeln!(
                out,
                "  hover: the rotors do not share the weight equally (thrust axes not all body -z, their centroid not above the CG, or drag torques that do not cancel), so no hover speed is given"
            )?;
        }
    }
    match file.autopilot() {
        None => writeln!(
            out,
            "  autopilot: none (hover and flight scenarios need one)"
        )?,
        Some(a) => writeln!(
            out,
            "  autopilot: {}, {}",
            match a {
                crate::control::Autopilot::Direct(_) =>
                    "direct (single-loop PIDs, throttle curve, mixer)",
                crate::control::Autopilot::Cascade(_) => "cascade (PI-PID with allocation)",
            },
            match a.rate_hz() {
                Some(hz) => format!("discrete at {hz} Hz"),
                None => "continuous".to_string(),
            }
        )?,
    }
    let t = file.transition();
    writeln!(
        out,
        "  transition: arms extend in {} s and retract in {} s, at the surface {}, medium rule {}, minimum dwell {} s, {}",
        t.extend_s,
        t.retract_s,
        format!("{:?}", t.surface).to_lowercase(),
        format!("{:?}", t.medium).to_lowercase(),
        t.min_dwell_s,
        match v.immersion().map(|i| i.size_m()) {
            Some((l, r)) => format!("hull cylinder {l} m long, radius {r} m (for blend)"),
            None => "no hull cylinder (blend unavailable)".to_string(),
        }
    )?;
    Ok(())
}

/// The speed-decayed linear damping and the cross-flow strips of a hull that has them.
fn describe_drag(drag: &crate::vehicle::HullDrag, out: &mut dyn Write) -> Result<(), CliError> {
    if let Some(d) = &drag.speed_decayed {
        let l = d.linear();
        let matrix = if *l == Matrix6::from_diagonal(&l.diagonal()) {
            format!(
                "diagonal [{}]",
                l.diagonal()
                    .iter()
                    .map(|v| format!("{v:.4}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        } else {
            "a full 6x6 matrix".to_string()
        };
        let lowest = SymmetricEigen::new(0.5 * (l + l.transpose()))
            .eigenvalues
            .min();
        writeln!(
            out,
            "  speed-decayed linear damping exp(-k U) L_s nu: k = {} s/m (factor {:.4} at 1 m/s), L_s {matrix} (SI), {}",
            d.decay_s_m(),
            (-d.decay_s_m()).exp(),
            if lowest >= 0.0 {
                "dissipative (L_s + L_s' positive semidefinite)".to_string()
            } else {
                format!(
                    "NOT dissipative for every nu (smallest eigenvalue of (L_s + L_s')/2 is {lowest:.4e})"
                )
            }
        )?;
    }
    if let Some(c) = &drag.cross_flow {
        let planes = [
            (
                "horizontal (Y, N from v + x r)",
                "heights",
                c.horizontal(),
                1,
                5,
            ),
            ("vertical (Z, M from w - x q)", "widths", c.vertical(), 2, 4),
        ];
        for (plane, sizes, strips, force, moment) in planes {
            if strips.is_empty() {
                writeln!(out, "  cross-flow drag, {plane}: off")?;
                continue;
            }
            let range = |f: fn(&crate::hydro::Strip) -> f64| {
                strips
                    .iter()
                    .map(f)
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                        (lo.min(v), hi.max(v))
                    })
            };
            let (x_lo, x_hi) = range(|s| s.x_m);
            let (s_lo, s_hi) = range(|s| s.size_m);
            let (c_lo, c_hi) = range(|s| s.cd);
            let covered: f64 = strips.iter().map(|s| s.dx_m).sum();
            let unit = |i: usize| Vector6::from_fn(|k, _| if k == i { 1.0 } else { 0.0 });
            writeln!(
                out,
                "  cross-flow drag, {plane}: {} strips, stations x in [{x_lo:.4}, {x_hi:.4}] m, total strip length {covered:.4} m, {sizes} {s_lo:.4} to {s_hi:.4} m, C_D {c_lo:.4} to {c_hi:.4}; force {:.4} N at 1 m/s, moment {:.4} N m at 1 rad/s",
                strips.len(),
                c.wrench(&unit(force))[force],
                c.wrench(&unit(moment))[moment],
            )?;
        }
    }
    Ok(())
}

/// Whether `damping` dissipates on the grid |u, v, w| <= `linear` m/s, |p, q, r| <= `angular`
/// rad/s (7 points per axis), as one line named `what`.
fn dissipation(
    what: &str,
    damping: &crate::hydro::Damping,
    linear: f64,
    angular: f64,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let (p, nu) = crate::hydro::worst_dissipation(damping, linear, angular, 7);
    if p >= 0.0 {
        writeln!(
            out,
            "  {what}: dissipative on the grid |u,v,w| <= {linear} m/s, |p,q,r| <= {angular} rad/s (min nu'D(nu)nu = {p:.4} W)"
        )?;
    } else {
        writeln!(
            out,
            "  {what}: NOT dissipative: nu'D(nu)nu = {p:.4} W < 0 at nu = [{}]",
            nu.iter()
                .map(|v| format!("{v:.2}"))
                .collect::<Vec<_>>()
                .join(", ")
        )?;
    }
    Ok(())
}

fn on_off(b: bool) -> &'static str {
    if b { "on" } else { "off" }
}

/// c₀ + c₁ J + c₂ J², with the signs written out and zero terms left out ("0" when all are).
fn polynomial(c: &[f64; 3]) -> String {
    let mut text = String::new();
    for (k, &ck) in c.iter().enumerate() {
        if ck == 0.0 {
            continue;
        }
        let power = ["", " J", " J^2"][k];
        match (text.is_empty(), ck < 0.0) {
            (true, _) => text.push_str(&format!("{ck:.4}{power}")),
            (false, true) => text.push_str(&format!(" - {:.4}{power}", -ck)),
            (false, false) => text.push_str(&format!(" + {ck:.4}{power}")),
        }
    }
    if text.is_empty() { "0".into() } else { text }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_prints_the_coriolis_option_the_decayed_damping_and_the_strips() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("v.toml");
        std::fs::write(
            &path,
            "[environment]\nwater_density_kg_m3 = 1026.0\n\
             [rigid_body]\nmass_kg = 30.0\ninertia_kg_m2 = [0.1, 3.0, 3.0]\n\
             [restoring]\nbuoyancy_n = 294.3\n\
             [added_mass]\nmatrix_kg = [1.0, 30.0, 30.0, 0.0, 3.0, 3.0]\n\
             coriolis = \"without_munk\"\n\
             [damping]\nlinear_speed_decayed_si = [2.0, 14.0, 0.0, 0.0, 0.0, 0.0]\n\
             speed_decay_s_m = 3.0\n\
             [cross_flow_drag]\nplanes = [\"horizontal\"]\nlength_m = 1.6\nstrips = 20\n\
             width_m = 0.19\nheight_m = 0.19\ncd = \"hoerner\"\n",
        )
        .unwrap();
        let mut out = Vec::new();
        check(&path, &Overrides::default(), &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        // Y at 1 m/s = -½ρ h C_D L = -½·1026·0.19·1.19773·1.6 = -186.79 N; N at 1 rad/s is
        // -½ρ h C_D L⁴/32 less the midpoint rule's 2/n² = 0.5 %: -23.789 N m.
        for expected in [
            "C_RB on, C_A without_munk",
            "speed-decayed linear damping exp(-k U) L_s nu: k = 3 s/m (factor 0.0498 at 1 m/s)",
            "L_s diagonal [2.0000, 14.0000, 0.0000, 0.0000, 0.0000, 0.0000] (SI), dissipative",
            "cross-flow drag, horizontal (Y, N from v + x r): 20 strips, stations x in \
             [-0.7600, 0.7600] m, total strip length 1.6000 m, heights 0.1900 to 0.1900 m, \
             C_D 1.1977 to 1.1977; force -186.7882 N at 1 m/s, moment -23.7893 N m at 1 rad/s",
            "cross-flow drag, vertical (Z, M from w - x q): off",
        ] {
            assert!(text.contains(expected), "{expected:?} not in\n{text}");
        }
        // A vehicle without the terms prints none of them.
        std::fs::write(
            &path,
            "[rigid_body]\nmass_kg = 3.0\ninertia_kg_m2 = [0.1, 0.3, 0.3]\n\
             [restoring]\nbuoyancy_n = 29.0\n",
        )
        .unwrap();
        let mut out = Vec::new();
        check(&path, &Overrides::default(), &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert!(text.contains("C_RB on, C_A full"), "{text}");
        assert!(
            !text.contains("cross-flow") && !text.contains("speed-decayed"),
            "{text}"
        );
    }

    #[test]
    fn check_prints_the_propeller_model() {
        // Fossen's REMUS 100 propeller (data/README.md): D = 0.14 m, K_T = 0.4566 − 0.41737 J,
        // K_Q = 0.0070 − 0.00585 J, U_a the full speed, w = 0.056, t = 0.1. Bollard thrust at
        // 1525 rpm: (1 − t) ρ D⁴ K_T(0) n² = 0.9·1026·0.14⁴·0.4566·25.4167² = 104.63 N.
        let path =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("data/vehicles/remus100/vehicle.toml");
        let mut out = Vec::new();
        check(&path, &Overrides::default(), &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let expected = "direction [1.0000, 0.0000, 0.0000], diameter 0.14 m, speed +/-1525.0 rpm, \
             thrust at rest 104.63 N at +max and -104.63 N at -max, \
             K_T(J) = 0.4566 - 0.4174 J, K_Q(J) = 0.0070 - 0.0059 J, U_a = |v|, \
             wake 0.056, thrust deduction 0.1, lag";
        assert!(text.contains(expected), "{expected:?} not in\n{text}");
        // A table drive prints its table instead: the shipped Acutus's T200 at 16 V.
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/vehicles/acutus/vehicle.toml");
        let mut out = Vec::new();
        check(&path, &Overrides::default(), &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert!(
            text.contains("  thruster main: position [-0.3900, 0.0000, 0.0000] m"),
            "{text}"
        );
        assert!(text.contains("tables/t200_16v.csv"), "{text}");
        assert_eq!(polynomial(&[0.0, 0.0, 0.0]), "0");
        assert_eq!(polynomial(&[0.0, -0.5, 0.25]), "-0.5000 J + 0.2500 J^2");
    }

    #[test]
    fn check_prints_the_derivatives_and_the_analytic_fins() {
        // The derivatives of tests/data/vehicles/cylinder-derivatives.toml with their SI units
        // (hydro::Term::unit: N over the factors' units), and X_udot as its M_A entry.
        let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut out = Vec::new();
        let path = crate_dir.join("tests/data/vehicles/cylinder-derivatives.toml");
        check(&path, &Overrides::default(), &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        for expected in [
            "hydrodynamic derivatives (4 terms, added to tau in water",
            "    X_u|u| = -3 kg m^-1\n",
            "    N_r|r| = -4 kg m^2 rad^-2\n",
            "    Y_uu_delta_rudder = 2 kg m^-1 rad^-1\n",
            "    N_uu_delta_rudder = -1 kg rad^-1\n",
        ] {
            assert!(text.contains(expected), "{expected:?} not in\n{text}");
        }
        // REMUS 100's rudder: Fossen's C_L_alpha = 0.5 /rad given, k = 1/(π e AR) = 2 given,
        // C_D0 left at 0; the hull's lift slope from its aspect ratio.
        let mut out = Vec::new();
        let path = crate_dir.join("data/vehicles/remus100/vehicle.toml");
        check(&path, &Overrides::default(), &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let expected = "analytic lift: C_L_alpha 0.500000 /rad, C_D0 0, k 2.000000";
        assert!(text.contains(expected), "{expected:?} not in\n{text}");
        assert!(!text.contains("hydrodynamic derivatives"), "{text}");
    }
}
