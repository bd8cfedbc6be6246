//! The vehicle's wireframe in the body frame {b} (FRD, m): the hull as a capsule along body
//! x, each control surface as a flat plate turned by its deflection about its hinge, each
//! thruster as a short duct, and each rotor as an arm from the hull axis to its hub with a
//! disc. Built from a vehicle file ([`VehicleConfig`]) when one is at hand, else a generic
//! capsule ([`GENERIC_HULL_LENGTH_M`] × [`GENERIC_HULL_RADIUS_M`]) with nothing on it.

use crate::config::VehicleConfig;
use nalgebra::{Unit, UnitQuaternion, Vector3};

/// Hull length drawn when the vehicle file gives no `transition.hull_length_m`, or when no
/// vehicle file is found, m.
pub const GENERIC_HULL_LENGTH_M: f64 = 0.6;
/// Hull radius drawn when the vehicle file gives no `transition.hull_radius_m`, m.
pub const GENERIC_HULL_RADIUS_M: f64 = 0.06;

/// What a segment belongs to (its colour).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Part {
    Hull,
    Surface,
    Thruster,
    Rotor,
}

/// One line of the wireframe, {b}, m.
pub(crate) type Segment = (Part, Vector3<f64>, Vector3<f64>);

struct Plate {
    /// The surface's name, as its CSV column `<name>_deg` spells it.
    name: String,
    hinge: Vector3<f64>,
    axis: Unit<Vector3<f64>>,
    /// Hinge to trailing edge at zero deflection, m.
    chord: Vector3<f64>,
    half_span_m: f64,
}

struct Arm {
    /// Where the arm leaves the hull (the hub's x on the hull axis), m.
    root: Vector3<f64>,
    /// The hub with the arm extended, m.
    hub: Vector3<f64>,
    axis: Unit<Vector3<f64>>,
    /// Disc radius, m.
    radius_m: f64,
}

/// The vehicle's wireframe.
pub(crate) struct Outline {
    hull: Vec<Segment>,
    plates: Vec<Plate>,
    arms: Vec<Arm>,
    /// Largest distance of a point of the wireframe from the body origin, arms extended, m.
    pub reach_m: f64,
}

/// Points on a circle of `radius` about `centre`, normal to `normal`.
fn ring(centre: Vector3<f64>, normal: &Vector3<f64>, radius: f64, n: usize) -> Vec<Vector3<f64>> {
    let t = if normal.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let a = normal.cross(&t).normalize();
    let b = normal.normalize().cross(&a);
    (0..n)
        .map(|k| {
            let phi = std::f64::consts::TAU * k as f64 / n as f64;
            centre + radius * (phi.cos() * a + phi.sin() * b)
        })
        .collect()
}

/// A direction that can be normalised: finite and not zero.
fn usable(v: &Vector3<f64>) -> bool {
    v.iter().all(|c| c.is_finite()) && v.norm() > 1e-9
}

fn closed(points: &[Vector3<f64>], part: Part, out: &mut Vec<Segment>) {
    for (k, p) in points.iter().enumerate() {
        out.push((part, *p, points[(k + 1) % points.len()]));
    }
}

impl Outline {
    /// A capsule of length `length_m` and radius `radius_m` along body x, centred at
    /// `centre_x_m`, with nothing on it.
    pub fn capsule(length_m: f64, radius_m: f64, centre_x_m: f64) -> Self {
        const AROUND: usize = 16;
        const LONGERONS: usize = 8;
        let r = radius_m.min(0.5 * length_m);
        let half = 0.5 * length_m;
        // Stations along x (from the tail to the nose) and the radius there: the cylinder,
        // then hemispherical caps of radius r.
        let mut stations = Vec::new();
        for k in 0..=4 {
            let a = std::f64::consts::FRAC_PI_2 * k as f64 / 4.0;
            stations.push((-half + r - r * a.cos(), r * a.sin()));
        }
        stations.push((half - r, r));
        for k in (0..4).rev() {
            let a = std::f64::consts::FRAC_PI_2 * k as f64 / 4.0;
            stations.push((half - r + r * a.cos(), r * a.sin()));
        }
        let mut hull = Vec::new();
        let rings: Vec<Vec<Vector3<f64>>> = stations
            .iter()
            .map(|&(x, rho)| {
                ring(
                    Vector3::new(centre_x_m + x, 0.0, 0.0),
                    &Vector3::x(),
                    rho,
                    AROUND,
                )
            })
            .collect();
        for (k, ring) in rings.iter().enumerate() {
            if stations[k].1 > 1e-9 && (k % 2 == 0 || k == 5) {
                closed(ring, Part::Hull, &mut hull);
            }
        }
        for j in (0..AROUND).step_by(AROUND / LONGERONS) {
            for w in rings.windows(2) {
                hull.push((Part::Hull, w[0][j], w[1][j]));
            }
        }
        Outline {
            hull,
            plates: Vec::new(),
            arms: Vec::new(),
            reach_m: half + centre_x_m.abs(),
        }
    }

    /// The generic capsule.
    pub fn generic() -> Self {
        Self::capsule(GENERIC_HULL_LENGTH_M, GENERIC_HULL_RADIUS_M, 0.0)
    }

    /// The wireframe of a vehicle file: the hull from `transition.hull_length_m` and
    /// `hull_radius_m` (centred at the CB's x, as the blend rule places it; the generic size
    /// where absent), the surfaces from their hinge, hinge axis, area and centre-of-pressure arm
    /// (chord c = 4 |cp_arm| with the CP at the quarter chord, else c = √A; span A / c), the
    /// thrusters from position and direction, the rotors from their hub positions (disc radius:
    /// a third of the shortest distance between two hubs, or the hull radius × 2 for one rotor).
    pub fn from_config(cfg: &VehicleConfig) -> Self {
        let length = cfg
            .transition
            .hull_length_m
            .filter(|l| l.is_finite() && *l > 0.0)
            .unwrap_or(GENERIC_HULL_LENGTH_M);
        let radius = cfg
            .transition
            .hull_radius_m
            .filter(|r| r.is_finite() && *r > 0.0)
            .unwrap_or(GENERIC_HULL_RADIUS_M);
        let centre_x = cfg.restoring.cb_m[0];
        let mut o = Self::capsule(
            length,
            radius,
            if centre_x.is_finite() { centre_x } else { 0.0 },
        );
        for s in &cfg.control_surface {
            let axis = Vector3::from(s.hinge_axis);
            if !usable(&axis) || !s.area_m2.is_finite() || s.area_m2 <= 0.0 {
                continue;
            }
            let axis = Unit::new_normalize(axis);
            // The chord at zero deflection: body -x, perpendicular to the hinge.
            let back = -Vector3::x();
            let dir = back - axis.into_inner() * axis.dot(&back);
            if dir.norm() < 1e-6 {
                continue;
            }
            let cp_arm = s.cp_arm_m.map(Vector3::from);
            let chord_m = match cp_arm {
                Some(a) if a.norm() > 1e-9 => 4.0 * a.norm(),
                _ => s.area_m2.sqrt(),
            };
            let hinge = match (s.hinge_point_m, s.centre_of_pressure_m) {
                (Some(h), _) => Vector3::from(h),
                // A fixed centre of pressure: the plate's quarter chord there.
                (None, Some(cp)) => Vector3::from(cp) - 0.25 * chord_m * dir.normalize(),
                (None, None) => continue,
            };
            o.plates.push(Plate {
                name: s.name.clone(),
                hinge,
                axis,
                chord: chord_m * dir.normalize(),
                half_span_m: 0.5 * s.area_m2 / chord_m,
            });
        }
        for t in &cfg.thruster {
            let p = Vector3::from(t.position_m);
            let d = Vector3::from(t.direction);
            if !usable(&d) || !p.iter().all(|v| v.is_finite()) {
                continue;
            }
            let d = d.normalize();
            let r = 0.8 * radius;
            let front = ring(p, &d, r, 12);
            let back = ring(p - 1.2 * r * d, &d, r, 12);
            closed(&front, Part::Thruster, &mut o.hull);
            closed(&back, Part::Thruster, &mut o.hull);
            for k in (0..12).step_by(3) {
                o.hull.push((Part::Thruster, front[k], back[k]));
            }
            o.reach_m = o.reach_m.max(p.norm() + 1.2 * r);
        }
        let hubs: Vec<Vector3<f64>> = cfg
            .rotor
            .iter()
            .map(|r| Vector3::from(r.position_m))
            .collect();
        let mut closest = f64::INFINITY;
        for (i, a) in hubs.iter().enumerate() {
            for b in &hubs[i + 1..] {
                closest = closest.min((a - b).norm());
            }
        }
        let disc = if closest.is_finite() && closest > 1e-6 {
            closest / 3.0
        } else {
            2.0 * radius
        };
        for r in &cfg.rotor {
            let hub = Vector3::from(r.position_m);
            let axis = Vector3::from(r.axis);
            if !hub.iter().all(|v| v.is_finite()) || !usable(&axis) {
                continue;
            }
            o.arms.push(Arm {
                root: Vector3::new(hub.x, 0.0, 0.0),
                hub,
                axis: Unit::new_normalize(axis),
                radius_m: disc,
            });
            o.reach_m = o.reach_m.max(hub.norm() + disc);
        }
        for p in &o.plates {
            o.reach_m = o
                .reach_m
                .max((p.hinge + p.chord).norm() + p.half_span_m)
                .max(p.hinge.norm() + p.half_span_m);
        }
        o
    }

    /// The surfaces' names, in the order [`Outline::segments`] takes their deflections.
    pub fn surface_names(&self) -> impl Iterator<Item = &str> {
        self.plates.iter().map(|p| p.name.as_str())
    }

    /// Whether the vehicle has rotor arms.
    pub fn has_arms(&self) -> bool {
        !self.arms.is_empty()
    }

    /// Writes the wireframe into `out` (cleared first): the surfaces turned by `deflections_rad`
    /// (one per [`Outline::surface_names`], right-hand rule about the hinge axis), the arms
    /// extended by the fraction `arms` (0 retracted into the hull, 1 extended).
    pub fn segments(&self, deflections_rad: &[f64], arms: f64, out: &mut Vec<Segment>) {
        out.clear();
        out.extend_from_slice(&self.hull);
        for (p, &delta) in self.plates.iter().zip(deflections_rad) {
            let turn = UnitQuaternion::from_axis_angle(&p.axis, delta);
            let chord = turn * p.chord;
            let s = p.half_span_m * p.axis.into_inner();
            let c = [
                p.hinge - s,
                p.hinge + s,
                p.hinge + s + chord,
                p.hinge - s + chord,
            ];
            for k in 0..4 {
                out.push((Part::Surface, c[k], c[(k + 1) % 4]));
            }
        }
        let f = arms.clamp(0.0, 1.0);
        if f > 0.0 {
            for a in &self.arms {
                let hub = a.root + f * (a.hub - a.root);
                out.push((Part::Rotor, a.root, hub));
                let disc = ring(hub, &a.axis, f * a.radius_m, 16);
                for k in 0..disc.len() {
                    out.push((Part::Rotor, disc[k], disc[(k + 1) % disc.len()]));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_capsule_spans_its_length_and_radius() {
        let o = Outline::capsule(1.0, 0.1, 0.0);
        let mut segs = Vec::new();
        o.segments(&[], 0.0, &mut segs);
        let xs = segs.iter().flat_map(|(_, a, b)| [a.x, b.x]);
        let (lo, hi) = xs.fold((f64::MAX, f64::MIN), |(l, h), x| (l.min(x), h.max(x)));
        assert!(
            (lo + 0.5).abs() < 1e-12 && (hi - 0.5).abs() < 1e-12,
            "{lo} {hi}"
        );
        let r = segs
            .iter()
            .map(|(_, a, _)| a.y.hypot(a.z))
            .fold(0.0, f64::max);
        assert!((r - 0.1).abs() < 1e-12, "{r}");
    }
}
