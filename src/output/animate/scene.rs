//! The picture of one frame: a fixed oblique camera on the NED scene, the water surface
//! z = 0 as a grid, the NED axes, the track so far (kept on a layer that only grows), the
//! vehicle's wireframe at its pose and the labels, drawn with plotters into an RGB buffer and
//! mapped onto the GIF's fixed palette.
//!
//! Camera: an orthographic view looking along the horizontal heading
//! [`CAMERA_AZIMUTH_DEG`] (from north, clockwise), tilted [`CAMERA_ELEVATION_DEG`] below the
//! horizon, so a point p_n (NED, m) lands at
//!
//! ```text
//! d = (cos α, sin α, 0)            horizontal looking direction
//! r = (−sin α, cos α, 0)           screen right
//! u = (cos α sin β, sin α sin β, −cos β)   screen up (−z, depth, is drawn down)
//! column = c₀ + s (p_n · r),  row = r₀ − s (p_n · u)
//! ```
//!
//! with the scale s and the offsets chosen once, so that the box around the whole track (and
//! the surface z = 0) fills the scene area: nothing moves but the vehicle.

use super::outline::{Part, Segment};
use crate::output::render::{FONT, register_font};
use nalgebra::{Rotation3, Vector3};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Frame width, px.
pub const WIDTH_PX: u32 = 800;
/// Frame height, px.
pub const HEIGHT_PX: u32 = 600;
/// Height of the band at the top that holds the labels (title, time, medium); the scene is
/// drawn below it, px.
pub const LABEL_BAND_PX: u32 = 64;
/// The camera's horizontal looking direction, degrees from north towards east.
pub const CAMERA_AZIMUTH_DEG: f64 = 45.0;
/// The camera's tilt below the horizon, degrees.
pub const CAMERA_ELEVATION_DEG: f64 = 30.0;
const MARGIN_PX: f64 = 18.0;
/// Length of the drawn N, E, D axes, as a fraction of the water grid's longer side.
const AXIS_FRACTION: f64 = 0.1;

/// Drawing colours, all on the palette's 6×6×6 colour cube (levels 0, 51, …, 255) so that
/// they map onto it exactly.
const BACKGROUND: RGBColor = RGBColor(255, 255, 255);
const GRID: RGBColor = RGBColor(153, 204, 255);
const AXES: RGBColor = RGBColor(102, 102, 102);
const TRACK_WATER: RGBColor = RGBColor(0, 102, 204);
const TRACK_AIR: RGBColor = RGBColor(255, 102, 0);
const DROP: RGBColor = RGBColor(204, 204, 204);
const HULL: RGBColor = RGBColor(51, 51, 51);
const SURFACE: RGBColor = RGBColor(204, 0, 0);
const THRUSTER: RGBColor = RGBColor(102, 0, 153);
const ROTOR: RGBColor = RGBColor(0, 153, 0);
const TEXT: RGBColor = RGBColor(0, 0, 0);

/// The GIF's global palette: the 6×6×6 cube, index 36 r + 6 g + b for levels r, g, b in
/// 0..6 (value 51 × level), padded with black to 256 entries.
pub(crate) fn palette() -> Vec<u8> {
    let mut p = Vec::with_capacity(768);
    for i in 0..256u32 {
        let (r, g, b) = if i < 216 {
            (i / 36, (i / 6) % 6, i % 6)
        } else {
            (0, 0, 0)
        };
        p.extend([(r * 51) as u8, (g * 51) as u8, (b * 51) as u8]);
    }
    p
}

/// Maps an RGB buffer onto [`palette`] (nearest cube level per channel).
pub(crate) fn quantise(rgb: &[u8], out: &mut [u8]) {
    let level = |v: u8| (u16::from(v) + 25) / 51;
    for (o, px) in out.iter_mut().zip(rgb.chunks_exact(3)) {
        *o = (36 * level(px[0]) + 6 * level(px[1]) + level(px[2])) as u8;
    }
}

/// The fixed camera (see the module docs).
pub(crate) struct Camera {
    right: Vector3<f64>,
    up: Vector3<f64>,
    scale: f64,
    col0: f64,
    row0: f64,
}

impl Camera {
    /// The camera that shows the box `lo..hi` (NED, m) whole in the scene area.
    pub fn fit(lo: &Vector3<f64>, hi: &Vector3<f64>) -> Self {
        let (a, b) = (
            CAMERA_AZIMUTH_DEG.to_radians(),
            CAMERA_ELEVATION_DEG.to_radians(),
        );
        let right = Vector3::new(-a.sin(), a.cos(), 0.0);
        let up = Vector3::new(a.cos() * b.sin(), a.sin() * b.sin(), -b.cos());
        let (mut c_lo, mut c_hi, mut r_lo, mut r_hi) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for k in 0..8 {
            let p = Vector3::new(
                if k & 1 == 0 { lo.x } else { hi.x },
                if k & 2 == 0 { lo.y } else { hi.y },
                if k & 4 == 0 { lo.z } else { hi.z },
            );
            let (c, r) = (p.dot(&right), p.dot(&up));
            (c_lo, c_hi, r_lo, r_hi) = (c_lo.min(c), c_hi.max(c), r_lo.min(r), r_hi.max(r));
        }
        let w = f64::from(WIDTH_PX) - 2.0 * MARGIN_PX;
        let h = f64::from(HEIGHT_PX - LABEL_BAND_PX) - 2.0 * MARGIN_PX;
        let scale = (w / (c_hi - c_lo).max(1e-9)).min(h / (r_hi - r_lo).max(1e-9));
        let mid_row = f64::from(LABEL_BAND_PX) + 0.5 * f64::from(HEIGHT_PX - LABEL_BAND_PX);
        Camera {
            right,
            up,
            scale,
            col0: 0.5 * f64::from(WIDTH_PX) - scale * 0.5 * (c_lo + c_hi),
            row0: mid_row + scale * 0.5 * (r_lo + r_hi),
        }
    }

    /// The pixel of the NED point `p` (m).
    pub fn project(&self, p: &Vector3<f64>) -> (i32, i32) {
        let c = self.col0 + self.scale * p.dot(&self.right);
        let r = self.row0 - self.scale * p.dot(&self.up);
        (c.round() as i32, r.round() as i32)
    }
}

/// A step of a 1-2-5 sequence near `span / 8`.
pub(crate) fn grid_step(span: f64) -> f64 {
    let raw = (span / 8.0).max(1e-3);
    let mag = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|k| k * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag)
}

type Backend<'a> = BitMapBackend<'a>;
/// A drawing failure of the bitmap backend.
pub(crate) type DrawError = Box<dyn std::error::Error + Send + Sync>;

fn text_style(size: f64, colour: &'static RGBColor) -> TextStyle<'static> {
    TextStyle::from((FONT, size).into_font()).color(colour)
}

fn line(
    b: &mut Backend,
    from: (i32, i32),
    to: (i32, i32),
    colour: RGBColor,
    width: u32,
) -> Result<(), DrawError> {
    Ok(b.draw_line(from, to, &ShapeStyle::from(&colour).stroke_width(width))?)
}

/// Draws the background into `rgb` (WIDTH_PX × HEIGHT_PX × 3): white, the `title` line, the water
/// surface z = 0 as a grid over `lo..hi` every `step_m` with its edges, and the N, E, D axes
/// ([`AXIS_FRACTION`] of the grid's longer side) at its south-west corner.
pub(crate) fn draw_background(
    rgb: &mut [u8],
    camera: &Camera,
    lo: &Vector3<f64>,
    hi: &Vector3<f64>,
    step_m: f64,
    title: &str,
) -> Result<(), DrawError> {
    register_font();
    let mut b = BitMapBackend::with_buffer(rgb, (WIDTH_PX, HEIGHT_PX));
    b.draw_rect(
        (0, 0),
        (WIDTH_PX as i32, HEIGHT_PX as i32),
        &BACKGROUND,
        true,
    )?;
    let first = |lo: f64| (lo / step_m).ceil() as i64;
    let last = |hi: f64| (hi / step_m).floor() as i64;
    // The lines at whole steps, and the grid's edges.
    let xs = (first(lo.x)..=last(hi.x)).map(|i| i as f64 * step_m);
    for x in xs.chain([lo.x, hi.x]) {
        let (a, c) = (Vector3::new(x, lo.y, 0.0), Vector3::new(x, hi.y, 0.0));
        line(&mut b, camera.project(&a), camera.project(&c), GRID, 1)?;
    }
    let ys = (first(lo.y)..=last(hi.y)).map(|j| j as f64 * step_m);
    for y in ys.chain([lo.y, hi.y]) {
        let (a, c) = (Vector3::new(lo.x, y, 0.0), Vector3::new(hi.x, y, 0.0));
        line(&mut b, camera.project(&a), camera.project(&c), GRID, 1)?;
    }
    let origin = Vector3::new(lo.x, lo.y, 0.0);
    let axis_m = AXIS_FRACTION * (hi.x - lo.x).max(hi.y - lo.y);
    let o = camera.project(&origin);
    let label = text_style(15.0, &AXES);
    for (axis, name) in [
        (Vector3::x(), "N"),
        (Vector3::y(), "E"),
        (Vector3::z(), "D"),
    ] {
        let tip = camera.project(&(origin + axis_m * axis));
        line(&mut b, o, tip, AXES, 2)?;
        let (dx, dy) = (tip.0 - o.0, tip.1 - o.1);
        let n = f64::from(dx * dx + dy * dy).sqrt().max(1.0);
        let at = (
            tip.0 + (10.0 * f64::from(dx) / n) as i32,
            tip.1 + (10.0 * f64::from(dy) / n) as i32,
        );
        b.draw_text(name, &label.pos(Pos::new(HPos::Center, VPos::Center)), at)?;
    }
    b.draw_text(title, &text_style(16.0, &TEXT), (10, 8))?;
    Ok(())
}

/// The track from `from` to `to` (NED, m) on the track layer, coloured by the medium ζ.
pub(crate) fn draw_track(
    rgb: &mut [u8],
    from: (i32, i32),
    to: (i32, i32),
    zeta: f64,
) -> Result<(), DrawError> {
    let mut b = BitMapBackend::with_buffer(rgb, (WIDTH_PX, HEIGHT_PX));
    let colour = if zeta >= 0.5 { TRACK_AIR } else { TRACK_WATER };
    line(&mut b, from, to, colour, 2)
}

/// The vehicle at one instant.
pub(crate) struct Pose<'a> {
    /// Body origin in NED, m.
    pub p_n: Vector3<f64>,
    /// ZYX Euler angles φ, θ, ψ, rad.
    pub euler_rad: [f64; 3],
    /// The wireframe in {b} at this instant, m.
    pub segments: &'a [Segment],
    /// How much larger than life the vehicle is drawn.
    pub magnification: f64,
}

/// Draws the vehicle, a drop line from it to the surface z = 0, and the frame's labels.
pub(crate) fn draw_vehicle(
    rgb: &mut [u8],
    camera: &Camera,
    pose: &Pose,
    labels: &str,
) -> Result<(), DrawError> {
    let mut b = BitMapBackend::with_buffer(rgb, (WIDTH_PX, HEIGHT_PX));
    let surface = Vector3::new(pose.p_n.x, pose.p_n.y, 0.0);
    line(
        &mut b,
        camera.project(&surface),
        camera.project(&pose.p_n),
        DROP,
        1,
    )?;
    let [phi, theta, psi] = pose.euler_rad;
    let r_nb = Rotation3::from_euler_angles(phi, theta, psi);
    let to_n = |p: &Vector3<f64>| pose.p_n + r_nb * (pose.magnification * p);
    for (part, a, c) in pose.segments {
        let (colour, width) = match part {
            Part::Hull => (HULL, 1),
            Part::Surface => (SURFACE, 2),
            Part::Thruster => (THRUSTER, 1),
            Part::Rotor => (ROTOR, 1),
        };
        line(
            &mut b,
            camera.project(&to_n(a)),
            camera.project(&to_n(c)),
            colour,
            width,
        )?;
    }
    b.draw_text(labels, &text_style(20.0, &TEXT), (10, 34))?;
    Ok(())
}
