//! Rendering: the figure specifications of `output::figures` drawn with plotters, each as an
//! SVG (one `<polyline>` per series) and a PNG, written under a temporary name and renamed
//! into place (see [`PendingFile`]). Axis ranges and the legend's corner come from
//! [`layout`].
//!
//! Text is rasterised from DejaVu Sans, embedded in the binary (crate `dejavu`) and registered
//! once with plotters' `ab_glyph` support: no system font library is needed. SVG files name
//! the font family `sans-serif` and leave the glyphs to the viewer.

mod layout;

use super::figures::{Body, Colour, Figure, Panel, Series, Track3d, YAxis};
use super::{OutputError, PendingFile};
use layout::{Ranges, data_span, padded, tick};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::{CoordTranslate, Shift};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The font family name the embedded font is registered under (and SVG files ask for).
pub(super) const FONT: &str = "sans-serif";

const MARGIN: u32 = 12;
const MARGIN_RIGHT: u32 = 30;
const X_LABEL_AREA: u32 = 62;
const Y_LABEL_AREA: u32 = 96;
const TICK_FONT: u32 = 17;
const DESC_FONT: u32 = 20;
const LEGEND_FONT: u32 = 17;
/// The notes under a figure's title.
const NOTE_FONT: u32 = 17;
/// Axis lines and their ticks.
const AXIS: RGBColor = RGBColor(60, 60, 60);

/// Registers the embedded DejaVu Sans (regular and bold) as [`FONT`], once per process.
pub(super) fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let regular =
            plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular());
        let bold = plotters::style::register_font(FONT, FontStyle::Bold, dejavu::sans::bold());
        assert!(
            regular.is_ok() && bold.is_ok(),
            "the DejaVu Sans files embedded by the dejavu crate are valid TrueType fonts"
        );
    });
}

/// One figure written: the same chart as PNG and SVG.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct WrittenFigure {
    /// The PNG file.
    pub png: PathBuf,
    /// The SVG file.
    pub svg: PathBuf,
}

fn rgb(Colour(r, g, b): Colour) -> RGBColor {
    RGBColor(r, g, b)
}

/// A PNG under a temporary name ending in `.png` (the encoder picks the format from the
/// extension), removed on drop unless committed.
struct PendingPng {
    temp: PathBuf,
    dest: PathBuf,
    done: bool,
}

impl PendingPng {
    fn new(dest: &Path) -> Self {
        let name = dest.file_name().and_then(|n| n.to_str()).unwrap_or("plot");
        let temp = dest.with_file_name(format!(".{name}.partial-{}.png", std::process::id()));
        PendingPng {
            temp,
            dest: dest.to_path_buf(),
            done: false,
        }
    }

    fn commit(mut self) -> Result<(), OutputError> {
        std::fs::rename(&self.temp, &self.dest).map_err(|e| {
            OutputError::io(&self.temp, format!("rename to {}", self.dest.display()), e)
        })?;
        self.done = true;
        Ok(())
    }
}

impl Drop for PendingPng {
    fn drop(&mut self) {
        if !self.done {
            let _ = std::fs::remove_file(&self.temp);
        }
    }
}

/// Draws `fig` on `root` and finishes the backend's output; a failure names `path`.
fn render<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    fig: &Figure,
    lines: Lines,
    path: &Path,
) -> Result<(), OutputError>
where
    DB::ErrorType: 'static,
{
    let draw_error = |e: DrawingAreaErrorKind<DB::ErrorType>| OutputError::Draw {
        path: path.to_path_buf(),
        source: Box::new(e),
    };
    draw_figure(&root, fig, lines).map_err(draw_error)?;
    root.present().map_err(draw_error)
}

/// Writes `fig` as `plots/<stem>.svg` and `plots/<stem>.png`.
pub(crate) fn write_figure(plots: &Path, fig: &Figure) -> Result<WrittenFigure, OutputError> {
    register_font();
    let svg = plots.join(format!("{}.svg", fig.stem));
    let png = plots.join(format!("{}.png", fig.stem));

    let mut text = String::new();
    render(
        SVGBackend::with_string(&mut text, fig.size).into_drawing_area(),
        fig,
        Lines::Polylines,
        &svg,
    )?;
    let (pending, mut file) = PendingFile::create(&svg)?;
    file.write_all(text.as_bytes())
        .and_then(|_| file.flush())
        .map_err(|e| OutputError::io(pending.temp_path(), "write", e))?;
    drop(file);
    pending.commit()?;

    let pending = PendingPng::new(&png);
    render(
        BitMapBackend::new(&pending.temp, fig.size).into_drawing_area(),
        fig,
        Lines::Segments,
        &png,
    )?;
    pending.commit()?;
    Ok(WrittenFigure { png, svg })
}

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// How a line series reaches the backend.
#[derive(Clone, Copy, PartialEq)]
enum Lines {
    /// One polyline per series (SVG: `<polyline>` with a stroke width).
    Polylines,
    /// One two-point path per segment (bitmaps). plotters fills a thick polyline as one
    /// polygon with mitred joins whose inner corners are not limited, so a sharp turn between
    /// short segments (a rotor spinning up in one step) throws a spike across the chart;
    /// separate segments have no joins.
    Segments,
}

/// The elements that draw the line through `points`: one path, or one per segment.
fn line_elements<P: Clone>(points: &[P], style: ShapeStyle, lines: Lines) -> Vec<PathElement<P>> {
    match lines {
        // As plotters' LineSeries: no element for an empty series.
        Lines::Polylines if points.is_empty() => Vec::new(),
        Lines::Polylines => vec![PathElement::new(points.to_vec(), style)],
        Lines::Segments => points
            .windows(2)
            .map(|w| PathElement::new(w.to_vec(), style))
            .collect(),
    }
}

fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
    lines: Lines,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    // FontDesc::style keeps the regular glyphs (plotters 0.3.7); a new FontDesc loads bold.
    let title =
        TextStyle::from(FontDesc::new(FontFamily::SansSerif, 26.0, FontStyle::Bold)).color(&BLACK);
    let mut body = root.margin(8, 0, 0, 0).titled(&fig.title, title)?;
    if !fig.notes.is_empty() {
        let note = TextStyle::from((FONT, NOTE_FONT).into_font())
            .color(&RGBColor(70, 70, 70))
            .pos(Pos::new(HPos::Center, VPos::Top));
        let x = body.dim_in_pixel().0 as i32 / 2;
        for (k, line) in fig.notes.iter().enumerate() {
            body.draw(&Text::new(
                line.as_str(),
                (x, k as i32 * (NOTE_FONT as i32 + 6)),
                note.clone(),
            ))?;
        }
        let used = fig.notes.len() as u32 * (NOTE_FONT + 6) + 4;
        body = body.margin(used, 0, 0, 0);
    }
    match &fig.body {
        Body::Panels(panels) => {
            let areas = body.split_evenly((panels.len(), 1));
            for (area, panel) in areas.iter().zip(panels) {
                draw_panel(area, panel, lines)?;
            }
        }
        Body::Track3d(track) => draw_track3d(&body, track, lines)?,
    }
    Ok(())
}

fn line_style(s: &Series) -> ShapeStyle {
    ShapeStyle {
        color: rgb(s.colour).to_rgba(),
        filled: false,
        stroke_width: s.width,
    }
}

fn legend_line(s: &Series) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> + use<> {
    let style = line_style(s);
    move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], style)
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
    lines: Lines,
) -> DrawResult<DB> {
    let (w, h) = area.dim_in_pixel();
    let plot_w = w
        .saturating_sub(MARGIN + MARGIN_RIGHT + Y_LABEL_AREA)
        .max(50) as f64;
    let plot_h = h.saturating_sub(2 * MARGIN + X_LABEL_AREA).max(50) as f64;
    let r = layout::ranges(p, plot_w, plot_h);
    let y_labels = ((plot_h / 45.0) as usize).clamp(3, 10);
    let mut chart = ChartBuilder::on(area)
        .margin(MARGIN)
        .margin_right(MARGIN_RIGHT)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(r.x.0..r.x.1, r.y.0..r.y.1)?;
    draw_primary(&mut chart, p, &r, y_labels, lines)?;
    if p.legend_entries().is_empty() {
        Ok(())
    } else {
        draw_legend(&mut chart, r.legend)
    }
}

type Chart2d<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The grid, axes, shading and series of the primary coordinates.
fn draw_primary<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart2d<'a, DB>,
    p: &Panel,
    r: &Ranges,
    y_labels: usize,
    lines: Lines,
) -> DrawResult<DB> {
    let (xspan, yspan) = (r.x.1 - r.x.0, r.y.1 - r.y.0);
    let x_fmt = |v: &f64| tick(*v, xspan);
    let y_fmt = |v: &f64| match p.y_axis {
        YAxis::Plain => tick(*v, yspan),
        YAxis::Depth => tick(-*v, yspan),
    };
    chart
        .configure_mesh()
        .x_desc(p.x_desc.as_str())
        .y_desc(p.y_desc.as_str())
        .axis_desc_style((FONT, DESC_FONT))
        .label_style((FONT, TICK_FONT))
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .x_labels(10)
        .y_labels(y_labels)
        .max_light_lines(4)
        .bold_line_style(RGBColor(205, 205, 205))
        .light_line_style(RGBColor(240, 240, 240))
        .axis_style(AXIS)
        .draw()?;
    for shading in &p.shading {
        let style = rgb(shading.colour).mix(0.7).filled();
        let (y0, y1) = r.y;
        let drawn = chart.draw_series(
            shading
                .intervals
                .iter()
                .map(|&(a, b)| Rectangle::new([(a, y0), (b, y1)], style)),
        )?;
        if shading.in_legend {
            drawn
                .label(shading.label.as_str())
                .legend(move |(x, y)| Rectangle::new([(x, y - 7), (x + 24, y + 7)], style));
        }
    }
    for s in &p.series {
        chart
            .draw_series(line_elements(&s.points, line_style(s), lines))?
            .label(s.label.as_str())
            .legend(legend_line(s));
        if s.markers {
            let fill = rgb(s.colour).filled();
            chart.draw_series(s.points.iter().map(|&pt| Circle::new(pt, 5, fill)))?;
        }
    }
    Ok(())
}

/// Tracks in a 3-D box: plotters' x ← east y, its vertical ← −z (drawn up, ticks showing
/// z), its depth axis ← north x.
fn draw_track3d<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    track: &Track3d,
    lines: Lines,
) -> DrawResult<DB> {
    let all = || track.series.iter().flat_map(|s| s.points3.iter());
    let er = padded(data_span(all().map(|p| &p.0)), 0.04);
    let hr = padded(data_span(all().map(|p| &p.1)), 0.1);
    let nr = padded(data_span(all().map(|p| &p.2)), 0.04);
    let mut chart = ChartBuilder::on(area)
        .margin(30)
        .margin_top(10)
        .build_cartesian_3d(er.0..er.1, hr.0..hr.1, nr.0..nr.1)?;
    chart.with_projection(|mut pb| {
        pb.yaw = 0.6;
        pb.pitch = 0.35;
        pb.scale = 0.8;
        pb.into_matrix()
    });
    let (espan, hspan, nspan) = (er.1 - er.0, hr.1 - hr.0, nr.1 - nr.0);
    let e_fmt = |v: &f64| tick(*v, espan);
    let h_fmt = |v: &f64| tick(-*v, hspan);
    let n_fmt = |v: &f64| tick(*v, nspan);
    chart
        .configure_axes()
        .label_style((FONT, 15))
        .x_formatter(&e_fmt)
        .y_formatter(&h_fmt)
        .z_formatter(&n_fmt)
        .x_labels(6)
        .y_labels(5)
        .z_labels(6)
        .light_grid_style(RGBColor(238, 238, 238))
        .bold_grid_style(RGBColor(200, 200, 200))
        .max_light_lines(2)
        .draw()?;
    // Seen from this projection, east runs along the front-left bottom edge (z = max), north
    // along the front-right one (x = max) and the vertical axis stands at x = min, z = max.
    let desc = TextStyle::from((FONT, DESC_FONT).into_font())
        .color(&BLACK)
        .pos(Pos::new(HPos::Center, VPos::Center));
    let [east, north, vertical] = track.axes;
    let axis_titles = [
        (
            east,
            (
                (er.0 + er.1) / 2.0,
                hr.0 - 0.12 * hspan,
                nr.1 + 0.25 * nspan,
            ),
        ),
        (
            north,
            (
                er.1 + 0.25 * espan,
                hr.0 - 0.12 * hspan,
                (nr.0 + nr.1) / 2.0,
            ),
        ),
        (vertical, (er.0, hr.1 + 0.1 * hspan, nr.1)),
    ];
    chart.draw_series(
        axis_titles
            .iter()
            .map(|&(text, pos)| Text::new(text, pos, desc.clone())),
    )?;
    for s in &track.series {
        chart
            .draw_series(line_elements(&s.points3, line_style(s), lines))?
            .label(s.label.as_str())
            .legend(legend_line(s));
    }
    if track.series.len() > 1 {
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    }
    Ok(())
}

fn draw_legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    at: SeriesLabelPosition,
) -> DrawResult<DB> {
    chart
        .configure_series_labels()
        .position(at)
        .margin(12)
        .label_font((FONT, LEGEND_FONT))
        .background_style(WHITE.mix(0.88))
        .border_style(RGBColor(150, 150, 150))
        .draw()
}
