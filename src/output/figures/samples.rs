//! The data of the figures' series: long series thinned to at most
//! [`MAX_POINTS_PER_SERIES`] points (min and max per bucket for time series, every k-th point
//! for paths), and the conversions the figures draw (degrees, the heading unwrapped, −z, the
//! intervals in air).

/// The most points drawn for one series; longer series are thinned (min and max per bucket
/// for time series, every k-th point for paths) so plotting stays fast and files stay small.
pub const MAX_POINTS_PER_SERIES: usize = 5000;

/// A time series, thinned to [`MAX_POINTS_PER_SERIES`] points by keeping the minimum and the
/// maximum of each bucket (in time order), so spikes and reversals stay visible.
pub(crate) fn time_series(t: &[f64], y: impl Fn(usize) -> f64) -> Vec<(f64, f64)> {
    let n = t.len();
    if n <= MAX_POINTS_PER_SERIES {
        return (0..n).map(|i| (t[i], y(i))).collect();
    }
    let buckets = MAX_POINTS_PER_SERIES / 2 - 1;
    let mut out = Vec::with_capacity(MAX_POINTS_PER_SERIES);
    out.push((t[0], y(0)));
    for b in 0..buckets {
        let lo = 1 + b * (n - 2) / buckets;
        let hi = 1 + (b + 1) * (n - 2) / buckets;
        if lo >= hi {
            continue;
        }
        let (mut imin, mut imax) = (lo, lo);
        for i in lo..hi {
            if y(i) < y(imin) {
                imin = i;
            }
            if y(i) > y(imax) {
                imax = i;
            }
        }
        let (a, b) = (imin.min(imax), imin.max(imax));
        out.push((t[a], y(a)));
        if b != a {
            out.push((t[b], y(b)));
        }
    }
    out.push((t[n - 1], y(n - 1)));
    out
}

/// Every k-th index of `0..n` and the last, at most [`MAX_POINTS_PER_SERIES`] of them (for
/// paths, where min-max thinning has no meaning).
pub(crate) fn path_indices(n: usize) -> impl Iterator<Item = usize> {
    let step = n.div_ceil(MAX_POINTS_PER_SERIES - 1).max(1);
    (0..n)
        .step_by(step)
        .chain((!(n - 1).is_multiple_of(step)).then_some(n - 1))
}

/// The points `(xs[i], ys[i])` of a path, thinned by [`path_indices`].
pub(crate) fn path(xs: &[f64], ys: &[f64]) -> Vec<(f64, f64)> {
    path_indices(xs.len()).map(|i| (xs[i], ys[i])).collect()
}

/// −v, element by element (z → height).
pub(crate) fn negated(v: &[f64]) -> Vec<f64> {
    v.iter().map(|z| -z).collect()
}

/// Radians to degrees, element by element.
pub(crate) fn degrees(v: &[f64]) -> Vec<f64> {
    v.iter().map(|a| a.to_degrees()).collect()
}

/// ψ in degrees without the ±180° jumps of the wrapped CSV column.
pub(crate) fn unwrapped_degrees(psi: &[f64]) -> Vec<f64> {
    let tau = std::f64::consts::TAU;
    let mut offset = 0.0;
    let mut previous = psi.first().copied().unwrap_or(0.0);
    psi.iter()
        .map(|&p| {
            let d = p - previous;
            if d > std::f64::consts::PI {
                offset -= tau;
            } else if d < -std::f64::consts::PI {
                offset += tau;
            }
            previous = p;
            (p + offset).to_degrees()
        })
        .collect()
}

/// The intervals where ζ ≥ 0.5: the vehicle's dynamics are those of air.
pub(crate) fn air_intervals(t: &[f64], zeta: &[f64]) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, (&ti, &z)) in t.iter().zip(zeta).enumerate() {
        match (start, z >= 0.5) {
            (None, true) => start = Some(ti),
            (Some(s), false) => {
                out.push((s, ti));
                start = None;
            }
            _ => {}
        }
        if i + 1 == t.len()
            && let Some(s) = start
        {
            out.push((s, ti));
        }
    }
    out
}

/// The least and the greatest value of `v`.
pub(crate) fn span_of(v: &[f64]) -> (f64, f64) {
    v.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
            (lo.min(x), hi.max(x))
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_series_keeps_extremes_and_respects_the_cap() {
        let n = 30_001;
        let t: Vec<f64> = (0..n).map(|i| i as f64 * 0.01).collect();
        // A single spike must survive the thinning.
        let y = |i: usize| {
            if i == 12_345 {
                10.0
            } else {
                (i as f64 * 0.001).sin()
            }
        };
        let pts = time_series(&t, y);
        assert!(pts.len() <= MAX_POINTS_PER_SERIES);
        assert!(pts.iter().any(|p| p.1 == 10.0));
        assert_eq!(pts[0], (0.0, 0.0));
        assert_eq!(pts.last().unwrap().0, t[n - 1]);
        assert!(pts.windows(2).all(|w| w[0].0 <= w[1].0));
    }

    #[test]
    fn paths_are_thinned_and_keep_the_last_point() {
        for n in [1, 2, 4999, 5000, 5001, 30_001] {
            let idx: Vec<usize> = path_indices(n).collect();
            assert!(idx.len() <= MAX_POINTS_PER_SERIES, "{n}: {}", idx.len());
            assert_eq!(idx[0], 0);
            assert_eq!(*idx.last().unwrap(), n - 1);
            assert!(idx.windows(2).all(|w| w[0] < w[1]));
        }
    }

    #[test]
    fn heading_is_unwrapped() {
        let psi = [3.0, 3.1, -3.1, -3.0, 3.1];
        let d = unwrapped_degrees(&psi);
        assert!(d.windows(2).all(|w| (w[1] - w[0]).abs() < 30.0), "{d:?}");
        assert!((d[2] - (std::f64::consts::TAU - 3.1).to_degrees()).abs() < 1e-9);
    }

    #[test]
    fn air_intervals_follow_zeta() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        let zeta = [0.0, 1.0, 1.0, 0.0, 0.0, 1.0];
        assert_eq!(air_intervals(&t, &zeta), vec![(1.0, 3.0), (5.0, 5.0)]);
    }
}
