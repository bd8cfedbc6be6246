//! What a figure is, independent of the backend that draws it: a titled figure of stacked
//! panels or one 3-D box, its series (points already thinned, in the plotted units), their
//! colours and labels, and the axis options. `output::render` draws these; it adds no data.
//!
//! A panel's legend lists [`Panel::legend_entries`]: none for a single series (unless its
//! label says it is zero throughout), a shading only where [`Shading::in_legend`] is set (once
//! per figure). A figure's [`Figure::notes`] say what it leaves out (a case without a steady
//! turn, turns after the first two, the time outside `--from`/`--to`).

/// A colour as 8-bit sRGB.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Colour(pub u8, pub u8, pub u8);

/// Colours of the measured series, in order (matplotlib's "tab10" without its grey).
const PALETTE: [Colour; 9] = [
    Colour(31, 119, 180),
    Colour(255, 127, 14),
    Colour(44, 160, 44),
    Colour(214, 39, 40),
    Colour(148, 103, 189),
    Colour(140, 86, 75),
    Colour(227, 119, 194),
    Colour(188, 189, 34),
    Colour(23, 190, 207),
];
/// Setpoints and references.
pub(crate) const REFERENCE: Colour = Colour(40, 40, 40);
/// The water surface z = 0.
pub(crate) const SURFACE: Colour = Colour(120, 170, 220);
/// Shading of the time in air.
pub(crate) const AIR_SHADE: Colour = Colour(205, 225, 245);
/// Shading of a hold at the surface (arms moving).
pub(crate) const HOLD_SHADE: Colour = Colour(250, 215, 160);
/// Appended to the label of a series that is 0 at every sample.
pub(crate) const ZERO: &str = " (0 throughout)";

/// The `i`-th colour of the palette (cycling).
pub(crate) fn colour(i: usize) -> Colour {
    PALETTE[i % PALETTE.len()]
}

/// One figure: written as `<stem>.png` and `<stem>.svg`.
pub(crate) struct Figure {
    /// File name without extension: `<case>-<figure>`.
    pub stem: String,
    /// The title above the chart.
    pub title: String,
    /// Lines under the title: what the figure leaves out, and why.
    pub notes: Vec<String>,
    /// Width and height, px.
    pub size: (u32, u32),
    /// What is drawn under the title.
    pub body: Body,
}

/// The content of a figure.
pub(crate) enum Body {
    /// Panels stacked top to bottom, each as tall as the others.
    Panels(Vec<Panel>),
    /// Tracks in a 3-D box.
    Track3d(Track3d),
}

/// Tracks in a 3-D box: plotters' x ← east y, its vertical ← −z (drawn up, ticks showing z),
/// its depth axis ← north x.
pub(crate) struct Track3d {
    /// The tracks, in [`Series::points3`].
    pub series: Vec<Series>,
    /// Axis titles: east, north, vertical.
    pub axes: [&'static str; 3],
}

/// How tick values of a vertical axis are labelled.
#[derive(Clone, Copy, PartialEq)]
pub(crate) enum YAxis {
    /// The values as plotted.
    Plain,
    /// The series hold −z (so up is drawn up); ticks show z.
    Depth,
}

/// One chart: axes, a grid, series and a legend.
pub(crate) struct Panel {
    /// The horizontal axis title, with its unit.
    pub x_desc: String,
    /// The vertical axis title, with its unit.
    pub y_desc: String,
    /// How the vertical ticks are labelled.
    pub y_axis: YAxis,
    /// The lines, in drawing order.
    pub series: Vec<Series>,
    /// Scale both axes alike (tracks: circles stay round).
    pub equal_aspect: bool,
    /// Fixed x range (a shared time axis), else from the data.
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range, else from the data.
    pub y_range: Option<(f64, f64)>,
    /// Shaded x intervals, in drawing order.
    pub shading: Vec<Shading>,
}

/// Shaded intervals of the horizontal axis, under the series.
#[derive(Clone)]
pub(crate) struct Shading {
    /// The legend label.
    pub label: String,
    /// The fill colour (drawn at 70 % opacity).
    pub colour: Colour,
    /// The `[x0, x1]` intervals.
    pub intervals: Vec<(f64, f64)>,
    /// Listed in this panel's legend (one panel of a figure lists it).
    pub in_legend: bool,
}

/// One line. 2-D points are `(x, y)`; the 3-D track uses `points3`.
pub(crate) struct Series {
    /// The legend label.
    pub label: String,
    /// The line colour.
    pub colour: Colour,
    /// The points of a 2-D panel.
    pub points: Vec<(f64, f64)>,
    /// The points of a 3-D track: (east, −z, north).
    pub points3: Vec<(f64, f64, f64)>,
    /// A filled circle at every point.
    pub markers: bool,
    /// Line width, px: 2 for measured series, 1 for references drawn over them.
    pub width: u32,
}

impl Series {
    /// A measured series, 2 px wide.
    pub fn line(label: impl Into<String>, colour: Colour, points: Vec<(f64, f64)>) -> Self {
        Series {
            label: label.into(),
            colour,
            points,
            points3: Vec::new(),
            markers: false,
            width: 2,
        }
    }

    /// A measured series whose label says when it is 0 at every sample (see [`ZERO`]).
    pub fn measured(label: impl Into<String>, colour: Colour, points: Vec<(f64, f64)>) -> Self {
        let mut label = label.into();
        if !points.is_empty() && points.iter().all(|p| p.1 == 0.0) {
            label.push_str(ZERO);
        }
        Series::line(label, colour, points)
    }

    /// The series is 0 at every sample (its label says so).
    pub fn is_zero(&self) -> bool {
        self.label.ends_with(ZERO)
    }

    /// A reference or setpoint: thin and dark, drawn over the measured series so both stay
    /// visible where they coincide.
    pub fn reference(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series {
            width: 1,
            ..Series::line(label, REFERENCE, points)
        }
    }
}

impl Panel {
    /// A panel with plain axes ranged on its data.
    pub fn new(x_desc: &str, y_desc: &str, series: Vec<Series>) -> Self {
        Panel {
            x_desc: x_desc.into(),
            y_desc: y_desc.into(),
            y_axis: YAxis::Plain,
            series,
            equal_aspect: false,
            x_range: None,
            y_range: None,
            shading: Vec::new(),
        }
    }

    /// The labels of the legend, in order: the listed shadings, then the series. Empty when
    /// that would be one series only, unless the series is zero throughout (the legend says
    /// so).
    pub fn legend_entries(&self) -> Vec<&str> {
        let entries: Vec<&str> = self
            .shading
            .iter()
            .filter(|s| s.in_legend)
            .map(|s| s.label.as_str())
            .chain(self.series.iter().map(|s| s.label.as_str()))
            .collect();
        match (entries.len(), self.series.first()) {
            (1, Some(s)) if !s.is_zero() => Vec::new(),
            _ => entries,
        }
    }

    /// The vertical axis holds −z: ticks labelled with z.
    pub fn depth(mut self) -> Self {
        self.y_axis = YAxis::Depth;
        self
    }

    /// The horizontal axis spans the whole time column `t`.
    pub fn over(mut self, t: &[f64]) -> Self {
        self.x_range = Some((t[0], t[t.len() - 1]));
        self
    }

    /// Both axes drawn to the same scale (a track from above or from the side).
    pub fn equal(mut self) -> Self {
        self.equal_aspect = true;
        self
    }
}

impl Figure {
    /// The panels of a figure of panels (none for a 3-D figure).
    #[cfg(test)]
    pub fn panels(&self) -> &[Panel] {
        match &self.body {
            Body::Panels(p) => p,
            Body::Track3d(_) => &[],
        }
    }
}
