//! Where things go in a panel: the axis ranges (padded data spans, equal scales for tracks)
//! and the corner of the legend, chosen where it hides no data or given room above the data
//! (below it on a depth axis); and the text of tick labels.
//!
//! Every range handed to the backend passes [`finite_range`]: finite, ordered, no wider than
//! [`MAX_ABS`] either side and at least a millionth of its magnitude wide, so the backend's
//! tick search (which loops until a tick spacing fits) always ends.

use super::LEGEND_FONT;
use crate::output::figures::{Panel, YAxis};
use plotters::chart::SeriesLabelPosition;

/// A tick label for a value on an axis spanning `span`: as many decimals as the tick spacing
/// needs, trailing zeros dropped; in scientific notation (`1.5e9`) when the spacing is 10⁶ or
/// more, so a label stays short at any magnitude.
pub(super) fn tick(v: f64, span: f64) -> String {
    let step = span / 8.0;
    if step >= 1e6 && v != 0.0 {
        let s = format!("{v:.2e}");
        let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
        let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
        return format!("{mantissa}e{exponent}");
    }
    let decimals = if step > 0.0 && step.is_finite() {
        (1.0 - step.log10().floor()).clamp(0.0, 8.0) as usize
    } else {
        3
    };
    let mut s = format!("{v:.decimals$}");
    if s.contains('.') {
        s = s.trim_end_matches('0').trim_end_matches('.').to_owned();
    }
    if s == "-0" { "0".to_owned() } else { s }
}

/// The largest magnitude an axis reaches: a quarter of `f64::MAX`, so a span (`hi − lo`) and
/// the padding and legend room added to it stay finite.
pub(super) const MAX_ABS: f64 = f64::MAX / 4.0;

/// `[lo, hi]` as an axis the backend can tick: NaN or reversed bounds give `[-1, 1]`, each
/// bound is clamped to ±[`MAX_ABS`], and a span below a millionth of the values' magnitude
/// (or of 1) is opened to that width around its middle. Computed without overflow.
pub(crate) fn finite_range((lo, hi): (f64, f64)) -> (f64, f64) {
    if lo.is_nan() || hi.is_nan() || lo > hi {
        return (-1.0, 1.0);
    }
    let (lo, hi) = (lo.clamp(-MAX_ABS, MAX_ABS), hi.clamp(-MAX_ABS, MAX_ABS));
    let min_half = 0.5e-6 * lo.abs().max(hi.abs()).max(1.0);
    // Halves first: (hi − lo) / 2 cannot overflow after the clamp, but stay with the rule.
    let (mid, half) = (lo / 2.0 + hi / 2.0, hi / 2.0 - lo / 2.0);
    if half >= min_half {
        return (lo, hi);
    }
    (mid - min_half, mid + min_half)
}

/// `[lo, hi]` widened by `pad` of its span on each side; a flat range is opened around its
/// value. Non-finite bounds (no finite data) give `[-1, 1]`; the result passes
/// [`finite_range`].
pub(super) fn padded((lo, hi): (f64, f64), pad: f64) -> (f64, f64) {
    if !lo.is_finite() || !hi.is_finite() {
        return (-1.0, 1.0);
    }
    // Half the span, so values near ±f64::MAX do not overflow.
    let half = hi / 2.0 - lo / 2.0;
    // Spans below 1e-6 of the plotted unit (m, deg, V, rpm) or of the values are rounding
    // noise (a roll of 1e-12 deg in a pitch step): drawn flat, not magnified to fill the panel.
    if 2.0 * half <= 1e-6 * lo.abs().max(hi.abs()).max(1.0) {
        let d = (0.1 * lo.abs()).max(1.0);
        return finite_range((lo - d, hi + d));
    }
    finite_range((lo - 2.0 * pad * half, hi + 2.0 * pad * half))
}

pub(super) fn data_span<'a>(points: impl Iterator<Item = &'a f64>) -> (f64, f64) {
    points
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        })
}

/// The axis ranges of a panel and where its legend goes.
pub(super) struct Ranges {
    /// The horizontal axis.
    pub x: (f64, f64),
    /// The vertical axis.
    pub y: (f64, f64),
    /// The legend's corner.
    pub legend: SeriesLabelPosition,
}

/// The axis ranges for a plotting area of `w` × `h` pixels, with room for the legend in a
/// corner free of data: the emptiest corner when one is empty, else space made above the
/// data (below it on a depth axis).
pub(super) fn ranges(panel: &Panel, w: f64, h: f64) -> Ranges {
    let all = || panel.series.iter().flat_map(|s| s.points.iter());
    let mut xr = finite_range(
        panel
            .x_range
            .unwrap_or_else(|| padded(data_span(all().map(|p| &p.0)), 0.04)),
    );
    let mut yr = finite_range(
        panel
            .y_range
            .unwrap_or_else(|| padded(data_span(all().map(|p| &p.1)), 0.06)),
    );
    if panel.equal_aspect {
        (xr, yr) = equal_scales(xr, yr, w, h);
    }
    let (legend_w, legend_h) = legend_size(panel);
    let (fw, fh) = ((legend_w / w).min(0.9), (legend_h / h).min(0.9));
    let corners = [
        (
            SeriesLabelPosition::UpperRight,
            1.0 - fw,
            1.0,
            1.0 - fh,
            1.0,
        ),
        (SeriesLabelPosition::UpperLeft, 0.0, fw, 1.0 - fh, 1.0),
        (SeriesLabelPosition::LowerRight, 1.0 - fw, 1.0, 0.0, fh),
        (SeriesLabelPosition::LowerLeft, 0.0, fw, 0.0, fh),
    ];
    let normalised = normalised_samples(panel, xr, yr);
    let count = |&(_, x0, x1, y0, y1): &(SeriesLabelPosition, f64, f64, f64, f64)| {
        normalised
            .iter()
            .filter(|(x, y)| *x >= x0 && *x <= x1 && *y >= y0 && *y <= y1)
            .count()
    };
    let counts: Vec<usize> = corners.iter().map(count).collect();
    let best = (0..4).min_by_key(|&i| counts[i]).unwrap_or(0);
    if counts[best] == 0
        || panel.equal_aspect
        || panel.y_range.is_some()
        || panel.legend_entries().is_empty()
    {
        return Ranges {
            x: finite_range(xr),
            y: finite_range(yr),
            legend: corners[best].0.clone(),
        };
    }
    let grow = 1.0 / (1.0 - fh.min(0.5));
    let legend = if panel.y_axis == YAxis::Depth {
        // Below the data: a depth axis should not reach into the air.
        yr.0 = yr.1 - (yr.1 - yr.0) * grow;
        SeriesLabelPosition::LowerRight
    } else {
        yr.1 = yr.0 + (yr.1 - yr.0) * grow;
        SeriesLabelPosition::UpperRight
    };
    Ranges {
        x: finite_range(xr),
        y: finite_range(yr),
        legend,
    }
}

/// `xr` and `yr` with the narrower widened about its middle so that both axes have the same
/// units per pixel on a `w` × `h` plotting area (halves, so nothing overflows).
pub(super) fn equal_scales(
    xr: (f64, f64),
    yr: (f64, f64),
    w: f64,
    h: f64,
) -> ((f64, f64), (f64, f64)) {
    let (hx, hy) = (xr.1 / 2.0 - xr.0 / 2.0, yr.1 / 2.0 - yr.0 / 2.0);
    let (mx, my) = (xr.0 / 2.0 + xr.1 / 2.0, yr.0 / 2.0 + yr.1 / 2.0);
    if hx / w > hy / h {
        let hy = (hx / w * h).min(MAX_ABS);
        (xr, (my - hy, my + hy))
    } else {
        let hx = (hy / h * w).min(MAX_ABS);
        ((mx - hx, mx + hx), yr)
    }
}

/// The legend box's size, px, estimated from its longest label and its number of entries.
fn legend_size(panel: &Panel) -> (f64, f64) {
    let labels = panel.legend_entries();
    let chars = labels.iter().map(|l| l.chars().count()).max().unwrap_or(0);
    let w = 60.0 + 0.6 * LEGEND_FONT as f64 * chars as f64;
    let h = 20.0 + labels.len() as f64 * (LEGEND_FONT as f64 + 8.0);
    (w, h)
}

/// The lines of the panel sampled every 1 % of the panel size, in the unit square of
/// the ranges, to find a corner where the legend hides no data.
fn normalised_samples(panel: &Panel, xr: (f64, f64), yr: (f64, f64)) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut add = |points: &[(f64, f64)], yr: (f64, f64)| {
        let unit = |&(x, y): &(f64, f64)| ((x - xr.0) / (xr.1 - xr.0), (y - yr.0) / (yr.1 - yr.0));
        let mut previous: Option<(f64, f64)> = None;
        for p in points.iter().map(unit) {
            if let Some(a) = previous {
                let steps = ((p.0 - a.0).hypot(p.1 - a.1) / 0.01)
                    .ceil()
                    .clamp(1.0, 200.0);
                for k in 1..steps as usize {
                    let f = k as f64 / steps;
                    out.push((a.0 + f * (p.0 - a.0), a.1 + f * (p.1 - a.1)));
                }
            }
            out.push(p);
            previous = Some(p);
        }
    };
    for s in &panel.series {
        add(&s.points, yr);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_have_the_decimals_the_spacing_needs() {
        assert_eq!(tick(25.0, 200.0), "25");
        assert_eq!(tick(0.25, 2.0), "0.25");
        assert_eq!(tick(0.30000000000000004, 2.0), "0.3");
        assert_eq!(tick(-0.0, 10.0), "0");
        assert_eq!(tick(-1e-12, 10.0), "0");
        // Huge axes: short labels.
        assert_eq!(tick(1.5e9, 1e10), "1.5e9");
        assert_eq!(tick(-1e308, 1.5e308), "-1e308");
        assert_eq!(tick(0.0, 1.5e308), "0");
        assert_eq!(tick(2_500_000.0, 1e6), "2500000");
    }

    /// The backend ticks only ranges whose span is finite and not lost in rounding.
    fn assert_tickable((lo, hi): (f64, f64)) {
        assert!(lo.is_finite() && hi.is_finite() && lo < hi, "{lo} {hi}");
        let span = hi - lo;
        assert!(span.is_finite(), "span of {lo} {hi}");
        assert!(span >= 0.9e-6 * lo.abs().max(hi.abs()), "{lo} {hi}");
    }

    #[test]
    fn ranges_stay_finite_for_any_data() {
        let cases = [
            (-1e308, 1e308),
            (-f64::MAX, f64::MAX),
            (1e308, 1e308),
            (f64::NAN, 1.0),
            (f64::NEG_INFINITY, f64::INFINITY),
            (1e16, 1e16 + 2.0),
            (0.0, 0.0),
            (3.0, -3.0),
        ];
        for r in cases {
            assert_tickable(finite_range(r));
            assert_tickable(padded(r, 0.06));
        }
        // A span of ±1e308 overflows when subtracted; halves do not.
        let (lo, hi) = padded((-1e308, 1e308), 0.06);
        assert!(lo <= -1e308 / 4.0 && hi >= 1e308 / 4.0, "{lo} {hi}");
    }

    #[test]
    fn a_panel_of_huge_values_gets_finite_ranges() {
        use crate::output::figures::{Series, colour};
        let s = Series::line(
            "rudder",
            colour(0),
            vec![
                (0.0, -1e308),
                (1.0, 1e308),
                (2.0, f64::NAN),
                (3.0, f64::INFINITY),
            ],
        );
        let mut p = Panel::new("t", "y", vec![s]);
        for equal in [false, true] {
            p.equal_aspect = equal;
            let r = ranges(&p, 1000.0, 500.0);
            assert_tickable(r.x);
            assert_tickable(r.y);
        }
    }

    #[test]
    fn equal_scales_give_both_axes_the_same_units_per_pixel() {
        for (xr, yr) in [((0.0, 10.0), (0.0, 1.0)), ((-1.0, 1.0), (5.0, 105.0))] {
            let (w, h) = (900.0, 600.0);
            let (x, y) = equal_scales(xr, yr, w, h);
            let (ux, uy) = ((x.1 - x.0) / w, (y.1 - y.0) / h);
            assert!((ux - uy).abs() <= 1e-12 * ux, "{ux} {uy}");
            // The data's own range stays inside.
            assert!(x.0 <= xr.0 && x.1 >= xr.1 && y.0 <= yr.0 && y.1 >= yr.1);
        }
    }
}
