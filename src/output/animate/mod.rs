//! Animations of a finished run (`acutus animate DIR`): one case's pose over time as an
//! animated GIF, read from the run directory's `summary.json` and that case's CSV.
//!
//! Each frame shows, under a fixed oblique camera ([`scene`]): the water surface z = 0 as a
//! grid, the NED axes (N, E, and D pointing down), the track so far (blue in water, orange in
//! air), a grey drop line from the vehicle to the surface, and the vehicle's wireframe
//! ([`outline`]: hull, control surfaces at their deflection, thruster, rotor arms) at its
//! position and ZYX attitude, enlarged by a 1-2-5 factor when it would otherwise be too small
//! to see. The labels give the scenario and case, the enlargement, the grid step, the speed,
//! and per frame the time t and the medium (ζ of the CSV: water, air, or the blend's value).
//!
//! Timing ([`FrameTiming`]): with `--speed X` (simulated seconds per second shown), each frame
//! is shown for d = ⌊10 / X⌋ centiseconds, clamped to [2, 10] (GIF viewers show delays under
//! 2 cs as 10 cs), and the frames are r = 100 / (d X) simulated seconds⁻¹ apart, so r ≥ 10
//! frames per simulated second; X must be in (0, [`MAX_SPEED`]]. A run of duration T gives
//! ⌈T r⌉ + 1 frames, at t₀ + k / r and the last at the final row. The state between CSV rows
//! is interpolated linearly (angles along the shorter way round).
//!
//! The frames are streamed into the encoder: each is drawn, mapped onto a fixed 216-colour
//! palette, and only the rectangle that changed since the previous frame is written, so memory
//! stays at a few frame buffers whatever the run's length. The file is written under a
//! temporary name and renamed into place when complete ([`PendingFile`]).

mod outline;
mod scene;

pub use outline::{GENERIC_HULL_LENGTH_M, GENERIC_HULL_RADIUS_M};
pub use scene::{CAMERA_AZIMUTH_DEG, CAMERA_ELEVATION_DEG, HEIGHT_PX, LABEL_BAND_PX, WIDTH_PX};

use super::run::{CaseColumns, RunIndex};
use super::schema::{self, SURFACE_DEFLECTION};
use super::{OutputError, PendingFile};
use crate::config::{VehicleConfig, is_safe_name};
use nalgebra::Vector3;
use outline::Outline;
use scene::{Camera, Pose};
use std::borrow::Cow;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The fastest `--speed`: at 2 cs per frame (the shortest delay GIF viewers honour) and 10
/// frames per simulated second, 5 simulated seconds pass per second shown.
pub const MAX_SPEED: f64 = 5.0;
/// The fewest frames per simulated second.
pub const MIN_FRAMES_PER_SIM_S: f64 = 10.0;
/// The most frames an animation may have (a guard against a tiny `--speed` on a long run).
pub const MAX_FRAMES: usize = 100_000;

/// How frames are spaced in simulated time and how long each is shown.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameTiming {
    /// Delay of each frame, centiseconds (the GIF's unit), in [2, 10].
    pub delay_cs: u16,
    /// Frames per simulated second r = 100 / (delay_cs · speed), ≥ 10.
    pub frames_per_sim_s: f64,
}

impl FrameTiming {
    /// The timing for `speed` simulated seconds per second shown: finite, > 0 and ≤
    /// [`MAX_SPEED`], else [`OutputError::BadOption`].
    pub fn for_speed(speed: f64) -> Result<Self, OutputError> {
        if !(speed.is_finite() && speed > 0.0 && speed <= MAX_SPEED) {
            return Err(OutputError::BadOption {
                option: "--speed",
                value: cut(&speed.to_string()),
                constraint: format!(
                    "must be a finite number > 0 and <= {MAX_SPEED} (simulated seconds per second shown; faster would show fewer than {MIN_FRAMES_PER_SIM_S} frames per simulated second)"
                ),
            });
        }
        let delay_cs = (10.0 / speed).floor().clamp(2.0, 10.0) as u16;
        Ok(FrameTiming {
            delay_cs,
            frames_per_sim_s: 100.0 / (f64::from(delay_cs) * speed),
        })
    }

    /// The number of frames for a run lasting `duration_s`: ⌈T r⌉ + 1 (one for T = 0).
    pub fn frame_count(&self, duration_s: f64) -> usize {
        if duration_s > 0.0 {
            (duration_s * self.frames_per_sim_s - 1e-9).ceil().max(0.0) as usize + 1
        } else {
            1
        }
    }
}

/// What to animate and how.
#[derive(Debug, Clone)]
pub struct AnimateOptions {
    /// The case to draw (default: the first of `summary.json`).
    pub case: Option<String>,
    /// Simulated seconds per second shown (default 1).
    pub speed: f64,
    /// The GIF's path (default `DIR/animation.gif` for a one-case run, else
    /// `DIR/animation-CASE.gif`).
    pub output: Option<PathBuf>,
    /// The vehicle to draw (default: the file `summary.json` names, if it reads; else the
    /// generic capsule).
    pub vehicle: Option<VehicleConfig>,
}

impl Default for AnimateOptions {
    fn default() -> Self {
        AnimateOptions {
            case: None,
            speed: 1.0,
            output: None,
            vehicle: None,
        }
    }
}

/// Where the drawn outline came from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum OutlineSource {
    /// The vehicle given in [`AnimateOptions::vehicle`].
    Given,
    /// The vehicle file `summary.json` names.
    File(PathBuf),
    /// The generic capsule ([`GENERIC_HULL_LENGTH_M`] × [`GENERIC_HULL_RADIUS_M`]): no
    /// vehicle file was named or it did not read.
    Generic,
}

/// An animation written.
#[derive(Debug, Clone, PartialEq)]
pub struct Animation {
    /// The GIF file.
    pub path: PathBuf,
    /// The case drawn.
    pub case: String,
    /// Frames written.
    pub frames: usize,
    /// The timing used.
    pub timing: FrameTiming,
    /// The vehicle drawn.
    pub outline: OutlineSource,
}

/// A name cut to about 80 characters for a message.
fn cut(text: &str) -> String {
    if text.chars().count() > 80 {
        format!("{}...", text.chars().take(77).collect::<String>())
    } else {
        text.to_owned()
    }
}

/// The outline to draw and where it came from.
fn outline_for(index: &RunIndex, given: Option<&VehicleConfig>) -> (Outline, OutlineSource) {
    if let Some(cfg) = given {
        return (Outline::from_config(cfg), OutlineSource::Given);
    }
    if let Some(path) = index.vehicle.as_deref().map(PathBuf::from)
        && let Ok((cfg, _)) = VehicleConfig::load(&path)
    {
        return (Outline::from_config(&cfg), OutlineSource::File(path));
    }
    (Outline::generic(), OutlineSource::Generic)
}

/// Writes the animation of one case of the run in `dir` and returns what it wrote.
///
/// Fails with [`OutputError::BadOption`] for a speed out of range, [`OutputError::UnknownCase`]
/// for a case the run does not have (the message lists the cases), [`OutputError::Io`] or
/// [`OutputError::Run`] when `summary.json` or the case CSV cannot be read or lack what
/// `acutus run` writes, and [`OutputError::Draw`] when drawing or encoding fails. Only the
/// GIF's path is written.
pub fn animate_dir(dir: &Path, opts: &AnimateOptions) -> Result<Animation, OutputError> {
    let timing = FrameTiming::for_speed(opts.speed)?;
    let index = RunIndex::load(dir)?;
    let entry = match &opts.case {
        None => &index.cases[0],
        Some(name) => index
            .cases
            .iter()
            .find(|c| &c.name == name)
            .ok_or_else(|| OutputError::UnknownCase {
                summary: index.summary.clone(),
                case: cut(name),
                cases: index
                    .cases
                    .iter()
                    .map(|c| c.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            })?,
    };
    let path = match &opts.output {
        Some(p) => p.clone(),
        None if index.cases.len() == 1 && opts.case.is_none() => dir.join("animation.gif"),
        None => {
            if !is_safe_name(&entry.name) {
                return Err(OutputError::UnsafeName {
                    dir: dir.to_path_buf(),
                    name: cut(&entry.name),
                });
            }
            dir.join(format!("animation-{}.gif", entry.name))
        }
    };
    let columns = CaseColumns::read(&entry.csv)?;
    let (outline, source) = outline_for(&index, opts.vehicle.as_ref());
    let series = Series::new(&columns, &outline, opts.vehicle.as_ref());
    let frames = timing.frame_count(series.duration_s());
    if frames > MAX_FRAMES {
        return Err(OutputError::BadOption {
            option: "--speed",
            value: cut(&opts.speed.to_string()),
            constraint: format!(
                "gives {frames} frames for this {} s run, more than {MAX_FRAMES}: raise it",
                series.duration_s()
            ),
        });
    }
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent)
            .map_err(|e| OutputError::io(parent, "create directory", e))?;
    }
    let title = format!("{} / {}", index.scenario, entry.name);
    let job = Job {
        series: &series,
        outline: &outline,
        timing,
        frames,
        title: &title,
        speed: opts.speed,
    };
    job.write(&path)?;
    Ok(Animation {
        path,
        case: entry.name.clone(),
        frames,
        timing,
        outline: source,
    })
}

/// The columns of the case that the frames are drawn from.
struct Series<'a> {
    t: &'a [f64],
    p: [&'a [f64]; 3],
    euler: [Option<&'a [f64]>; 3],
    zeta: &'a [f64],
    /// Per outline surface, its deflection column (deg), if the CSV has it.
    deflections_deg: Vec<Option<&'a [f64]>>,
    /// Arm extension per row, 0 (retracted) to 1 (extended).
    arms: Vec<f64>,
}

impl<'a> Series<'a> {
    fn new(c: &'a CaseColumns, outline: &Outline, vehicle: Option<&VehicleConfig>) -> Self {
        let zeta = c.col(schema::ZETA);
        let t = c.t();
        let (extend_s, retract_s) = vehicle
            .map(|v| (v.transition.extend_s, v.transition.retract_s))
            .unwrap_or((2.5, 2.0));
        let arms = match c.get(schema::ARMS) {
            // 0 retracted, 1 extending, 2 extended, 3 retracting: the motion's fraction from
            // the time the state began.
            Some(state) => {
                let mut since = t[0];
                let mut out = Vec::with_capacity(t.len());
                for (i, (&s, &ti)) in state.iter().zip(t).enumerate() {
                    if i > 0 && state[i - 1] != s {
                        since = ti;
                    }
                    let f = |d: f64| {
                        if d > 0.0 {
                            ((ti - since) / d).clamp(0.0, 1.0)
                        } else {
                            1.0
                        }
                    };
                    out.push(match s.round() as i64 {
                        1 => f(extend_s),
                        2 => 1.0,
                        3 => 1.0 - f(retract_s),
                        _ => 0.0,
                    });
                }
                out
            }
            // No arm state: arms out in air, in the hull in water.
            None => zeta
                .iter()
                .map(|&z| if z >= 0.5 { 1.0 } else { 0.0 })
                .collect(),
        };
        Series {
            t,
            p: [c.col(schema::X_M), c.col(schema::Y_M), c.col(schema::Z_M)],
            euler: [
                c.get(schema::PHI_RAD),
                Some(c.col(schema::THETA_RAD)),
                Some(c.col(schema::PSI_RAD)),
            ],
            zeta,
            deflections_deg: outline
                .surface_names()
                .map(|n| c.get(&format!("{n}{}", SURFACE_DEFLECTION.suffix)))
                .collect(),
            arms: if outline.has_arms() { arms } else { Vec::new() },
        }
    }

    fn duration_s(&self) -> f64 {
        self.t[self.t.len() - 1] - self.t[0]
    }

    /// The row at or before `t` (from `start`) and the weight of the next row.
    fn locate(&self, t: f64, start: usize) -> (usize, f64) {
        let mut i = start.min(self.t.len() - 1);
        while i + 1 < self.t.len() && self.t[i + 1] <= t {
            i += 1;
        }
        if i + 1 >= self.t.len() {
            return (i, 0.0);
        }
        let span = self.t[i + 1] - self.t[i];
        let w = if span > 0.0 {
            ((t - self.t[i]) / span).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (i, w)
    }

    fn lerp(col: &[f64], i: usize, w: f64) -> f64 {
        if w == 0.0 {
            col[i]
        } else {
            col[i] + w * (col[i + 1] - col[i])
        }
    }

    fn angle(col: &[f64], i: usize, w: f64) -> f64 {
        if w == 0.0 {
            return col[i];
        }
        let d = (col[i + 1] - col[i] + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
            - std::f64::consts::PI;
        col[i] + w * d
    }

    fn position(&self, i: usize, w: f64) -> Vector3<f64> {
        let v = |k: usize| {
            let x = Self::lerp(self.p[k], i, w);
            if x.is_finite() { x } else { 0.0 }
        };
        Vector3::new(v(0), v(1), v(2))
    }
}

/// One animation being written.
struct Job<'a> {
    series: &'a Series<'a>,
    outline: &'a Outline,
    timing: FrameTiming,
    frames: usize,
    title: &'a str,
    speed: f64,
}

/// The box around the track (NED, m) and the surface z = 0, at least `min_span_m` wide on
/// each axis.
fn track_box(s: &Series, min_span_m: f64) -> (Vector3<f64>, Vector3<f64>) {
    let mut lo = Vector3::new(f64::MAX, f64::MAX, 0.0);
    let mut hi = Vector3::new(f64::MIN, f64::MIN, 0.0);
    for k in 0..3 {
        for &v in s.p[k].iter().filter(|v| v.is_finite()) {
            lo[k] = lo[k].min(v);
            hi[k] = hi[k].max(v);
        }
        if lo[k] > hi[k] {
            (lo[k], hi[k]) = (0.0, 0.0);
        }
        let grow = (min_span_m - (hi[k] - lo[k])).max(0.0) / 2.0;
        lo[k] -= grow;
        hi[k] += grow;
    }
    (lo, hi)
}

/// The enlargement of the vehicle: the 1-2-5 value at or below span / (3 × size), at least 1,
/// so that the drawn vehicle spans at most a third of the scene.
fn magnification(span_m: f64, size_m: f64) -> f64 {
    let raw = span_m / (3.0 * size_m.max(1e-6));
    if raw <= 1.0 {
        return 1.0;
    }
    let mag = 10f64.powf(raw.log10().floor());
    [5.0, 2.0, 1.0]
        .into_iter()
        .map(|k| k * mag)
        .find(|m| *m <= raw)
        .unwrap_or(mag)
}

/// The medium label of ζ.
fn medium(zeta: f64) -> String {
    if zeta <= 1e-9 {
        "water".to_owned()
    } else if zeta >= 1.0 - 1e-9 {
        "air".to_owned()
    } else if zeta.is_finite() {
        format!("at the surface (zeta = {zeta:.2})")
    } else {
        "unknown".to_owned()
    }
}

/// Formats a length in metres for the labels.
fn metres(v: f64) -> String {
    if v >= 1.0 {
        format!("{v:.0} m")
    } else {
        format!("{v} m")
    }
}

impl Job<'_> {
    fn write(&self, path: &Path) -> Result<(), OutputError> {
        let draw_error = |e: Box<dyn std::error::Error + Send + Sync>| OutputError::Draw {
            path: path.to_path_buf(),
            source: e,
        };
        let s = self.series;
        let reach = self.outline.reach_m;
        let (lo0, hi0) = track_box(s, 4.0 * reach);
        let span = (hi0 - lo0).max();
        let mag = magnification(span, 2.0 * reach);
        let pad = Vector3::repeat(mag * reach);
        let (lo, hi) = (lo0 - pad, hi0 + pad);
        let camera = Camera::fit(&lo, &hi);
        let step = scene::grid_step((hi - lo).xy().max());

        let n = (WIDTH_PX * HEIGHT_PX) as usize;
        let mut track = vec![0u8; 3 * n];
        let mut frame = vec![0u8; 3 * n];
        let mut index = vec![0u8; n];
        let mut previous = vec![0u8; n];
        let mut patch = Vec::with_capacity(n);
        let title = format!(
            "{}   vehicle x{}   grid {}   speed x{} ({:.1} frames per simulated s)",
            self.title,
            mag,
            metres(step),
            self.speed,
            self.timing.frames_per_sim_s
        );
        scene::draw_background(&mut track, &camera, &lo, &hi, step, &title).map_err(draw_error)?;

        let (pending, file) = PendingFile::create(path)?;
        let gif_error = |e: gif::EncodingError| match e {
            gif::EncodingError::Io(e) => OutputError::io(pending.temp_path(), "write", e),
            e => draw_error(Box::new(e)),
        };
        let mut encoder = gif::Encoder::new(
            std::io::BufWriter::new(file),
            WIDTH_PX as u16,
            HEIGHT_PX as u16,
            &scene::palette(),
        )
        .map_err(gif_error)?;
        encoder
            .set_repeat(gif::Repeat::Infinite)
            .map_err(gif_error)?;

        let mut segments = Vec::new();
        let mut deflections = vec![0.0; s.deflections_deg.len()];
        let mut row = 0;
        let mut drawn_row = 0;
        let mut last_px = camera.project(&s.position(0, 0.0));
        let t0 = s.t[0];
        for k in 0..self.frames {
            let t = if k + 1 == self.frames {
                s.t[s.t.len() - 1]
            } else {
                t0 + k as f64 / self.timing.frames_per_sim_s
            };
            let (i, w) = s.locate(t, row);
            row = i;
            // The track up to t: every row passed, then the interpolated point.
            while drawn_row < i {
                drawn_row += 1;
                let px = camera.project(&s.position(drawn_row, 0.0));
                if px != last_px {
                    scene::draw_track(&mut track, last_px, px, s.zeta[drawn_row])
                        .map_err(draw_error)?;
                    last_px = px;
                }
            }
            let p_n = s.position(i, w);
            let px = camera.project(&p_n);
            if px != last_px {
                scene::draw_track(&mut track, last_px, px, s.zeta[i]).map_err(draw_error)?;
                last_px = px;
            }
            for (d, col) in deflections.iter_mut().zip(&s.deflections_deg) {
                *d = col.map_or(0.0, |c| Series::lerp(c, i, w).to_radians());
                if !d.is_finite() {
                    *d = 0.0;
                }
            }
            let arms = s.arms.get(i).map_or(0.0, |&a| {
                if w > 0.0 {
                    a + w * (s.arms[i + 1] - a)
                } else {
                    a
                }
            });
            self.outline.segments(&deflections, arms, &mut segments);
            let euler_rad = s.euler.map(|c| {
                let a = c.map_or(0.0, |c| Series::angle(c, i, w));
                if a.is_finite() { a } else { 0.0 }
            });
            frame.copy_from_slice(&track);
            let pose = Pose {
                p_n,
                euler_rad,
                segments: &segments,
                magnification: mag,
            };
            let labels = format!("t = {:.2} s    medium: {}", t, medium(s.zeta[i]));
            scene::draw_vehicle(&mut frame, &camera, &pose, &labels).map_err(draw_error)?;
            scene::quantise(&frame, &mut index);
            let rect = if k == 0 {
                (0, 0, WIDTH_PX as usize, HEIGHT_PX as usize)
            } else {
                changed(&previous, &index).unwrap_or((0, 0, 1, 1))
            };
            patch.clear();
            for r in rect.1..rect.1 + rect.3 {
                let start = r * WIDTH_PX as usize + rect.0;
                patch.extend_from_slice(&index[start..start + rect.2]);
            }
            let gif_frame = gif::Frame {
                delay: self.timing.delay_cs,
                dispose: gif::DisposalMethod::Keep,
                left: rect.0 as u16,
                top: rect.1 as u16,
                width: rect.2 as u16,
                height: rect.3 as u16,
                buffer: Cow::Borrowed(&patch),
                ..gif::Frame::default()
            };
            encoder.write_frame(&gif_frame).map_err(gif_error)?;
            std::mem::swap(&mut index, &mut previous);
        }
        let mut w = encoder.into_inner().map_err(gif_error)?;
        w.flush()
            .map_err(|e| OutputError::io(pending.temp_path(), "write", e))?;
        drop(w);
        pending.commit()
    }
}

/// The rectangle (left, top, width, height) of the pixels that differ between two frames of
/// [`WIDTH_PX`] × [`HEIGHT_PX`] indices, if any do.
fn changed(a: &[u8], b: &[u8]) -> Option<(usize, usize, usize, usize)> {
    let w = WIDTH_PX as usize;
    let rows = a.chunks_exact(w).zip(b.chunks_exact(w));
    let (mut top, mut bottom, mut left, mut right) = (usize::MAX, 0, usize::MAX, 0);
    for (r, (ra, rb)) in rows.enumerate() {
        if ra == rb {
            continue;
        }
        top = top.min(r);
        bottom = r;
        let first = ra.iter().zip(rb).position(|(x, y)| x != y).unwrap_or(0);
        let last = w
            - 1
            - ra.iter()
                .rev()
                .zip(rb.iter().rev())
                .position(|(x, y)| x != y)
                .unwrap_or(0);
        left = left.min(first);
        right = right.max(last);
    }
    (top != usize::MAX).then(|| (left, top, right + 1 - left, bottom + 1 - top))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn timing_keeps_ten_frames_per_simulated_second() {
        for speed in [0.05, 0.3, 1.0, 2.0, 3.0, 4.9, 5.0] {
            let t = FrameTiming::for_speed(speed).unwrap();
            assert!((2..=10).contains(&t.delay_cs), "{speed}: {t:?}");
            assert!(
                t.frames_per_sim_s >= MIN_FRAMES_PER_SIM_S - 1e-12,
                "{speed}: {t:?}"
            );
            // Shown speed: r frames per simulated s, 100 / d frames per s shown.
            let shown = 100.0 / f64::from(t.delay_cs) / t.frames_per_sim_s;
            assert!((shown - speed).abs() < 1e-12, "{speed}: {shown}");
        }
        assert_eq!(FrameTiming::for_speed(1.0).unwrap().frame_count(2.0), 21);
        assert_eq!(FrameTiming::for_speed(1.0).unwrap().frame_count(2.05), 22);
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY, 5.01] {
            assert!(FrameTiming::for_speed(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn the_changed_rectangle_bounds_every_difference() {
        let n = (WIDTH_PX * HEIGHT_PX) as usize;
        let a = vec![0u8; n];
        let mut b = a.clone();
        assert_eq!(changed(&a, &b), None);
        b[3 * WIDTH_PX as usize + 7] = 1;
        b[9 * WIDTH_PX as usize + 2] = 1;
        assert_eq!(changed(&a, &b), Some((2, 3, 6, 7)));
    }

    #[test]
    fn magnification_is_one_two_five() {
        assert_eq!(magnification(1.0, 1.0), 1.0);
        assert_eq!(magnification(100.0, 1.24), 20.0);
        assert_eq!(magnification(30.0, 1.0), 10.0);
        assert_eq!(magnification(15.0, 1.0), 5.0);
    }
}
