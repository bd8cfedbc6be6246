//! One-dimensional lookup tables: linear interpolation, an explicit extrapolation policy, O(1)
//! lookup on uniform grids and binary search otherwise, and no allocation per lookup. Tables are
//! built from columns in memory and validated there ([`TableError`]); reading them from CSV
//! files, with line numbers in the messages, is the config layer's (`config::load_table`).

mod column_pair;
mod error;

pub use column_pair::ColumnPair;
pub use error::{NeighbourFault, TableError, TableProblem};

use serde::Deserialize;
use std::path::{Path, PathBuf};

/// What a table returns outside its breakpoints.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Extrapolation {
    /// Hold the end values.
    Clamp,
    /// Continue the first or last segment's line (Simulink's "linear extrapolation").
    Linear,
}

/// Where x falls in a table: segment index and the fraction along it (outside [0, 1] when
/// extrapolating linearly). Obtained from [`Table::locate`] and reused for every column.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cursor {
    i: usize,
    s: f64,
}

/// A table y_k(x) of one or more columns over strictly increasing x (at least 2 rows, every
/// value finite, neighbouring values close enough that interpolation stays finite: see
/// [`NeighbourFault`]). Stored row-major; x in SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    source: PathBuf,
    x_name: String,
    columns: Vec<String>,
    x: Vec<f64>,
    y: Vec<f64>,
    uniform: Option<(f64, f64)>,
    // 1 / (x[i+1] - x[i]) for each segment: a lookup multiplies instead of dividing (the
    // division sat on the critical path of every control-surface evaluation).
    inv_width: Vec<f64>,
    extrapolation: Extrapolation,
}

/// The largest segment index a table may have: [`Table::locate`] converts to `u32`.
const MAX_SEGMENT: usize = u32::MAX as usize;

impl Table {
    /// Builds a table from columns in memory: x in SI units, named `x_name`, and the value
    /// columns with their names. `source` names the table in messages ([`TableError::table`])
    /// and is returned by [`Table::source`]. Rows in messages count from 1.
    ///
    /// ```
    /// use acutus::math::{Extrapolation, Table};
    /// use std::path::Path;
    ///
    /// let thrust = vec![("thrust_n".to_string(), vec![0.0, 30.0])];
    /// let t = Table::from_columns(
    ///     Path::new("thrust"),
    ///     "voltage_v",
    ///     vec![0.0, 12.0],
    ///     thrust,
    ///     Extrapolation::Clamp,
    /// )?;
    /// assert_eq!(t.eval(0, 6.0), 15.0);
    ///
    /// let e = Table::from_columns(
    ///     Path::new("thrust"),
    ///     "voltage_v",
    ///     vec![0.0, 12.0, 6.0],
    ///     vec![("thrust_n".to_string(), vec![0.0, 30.0, 15.0])],
    ///     Extrapolation::Clamp,
    /// )
    /// .unwrap_err();
    /// assert_eq!(
    ///     e.to_string(),
    ///     "thrust: column voltage_v must be strictly increasing: row 3 has 6 after 12"
    /// );
    /// # Ok::<(), acutus::math::TableError>(())
    /// ```
    pub fn from_columns(
        source: &Path,
        x_name: &str,
        x: Vec<f64>,
        columns: Vec<(String, Vec<f64>)>,
        extrapolation: Extrapolation,
    ) -> Result<Self, TableError> {
        let err = |problem: TableProblem| TableError {
            table: source.to_path_buf(),
            problem,
        };
        if x.len() < 2 {
            return Err(err(TableProblem::TooFewRows { rows: x.len() }));
        }
        if x.len() - 2 > MAX_SEGMENT {
            return Err(err(TableProblem::TooManyRows {
                rows: x.len(),
                max: MAX_SEGMENT + 2,
            }));
        }
        for (k, w) in x.windows(2).enumerate() {
            if w[1] <= w[0] {
                return Err(err(TableProblem::NotIncreasing {
                    column: x_name.to_string(),
                    row: k + 2,
                    value: w[1],
                    previous: w[0],
                }));
            }
        }
        let n = x.len();
        let ncols = columns.len();
        let mut y = vec![0.0; n * ncols];
        for (c, (name, col)) in columns.iter().enumerate() {
            if col.len() != n {
                return Err(err(TableProblem::LengthMismatch {
                    column: name.clone(),
                    len: col.len(),
                    expected: n,
                }));
            }
            for (r, v) in col.iter().enumerate() {
                y[r * ncols + c] = *v;
            }
        }
        let named = std::iter::once((x_name, &x)).chain(columns.iter().map(|(n, c)| (&n[..], c)));
        for (name, col) in named {
            if let Some(r) = col.iter().position(|v| !v.is_finite()) {
                return Err(err(TableProblem::NonFinite {
                    column: name.to_string(),
                    row: r + 1,
                    value: col[r],
                }));
            }
        }
        let neighbours = |name: &str, k: usize, w: &[f64], fault| {
            err(TableProblem::Neighbours {
                column: name.to_string(),
                row: k + 2,
                fault,
                value: w[1],
                previous: w[0],
            })
        };
        for (k, w) in x.windows(2).enumerate() {
            if let Some(fault) = NeighbourFault::of_breakpoints(w[0], w[1]) {
                return Err(neighbours(x_name, k, w, fault));
            }
        }
        for (name, col) in &columns {
            for (k, w) in col.windows(2).enumerate() {
                if let Some(fault) = NeighbourFault::of_values(w[0], w[1]) {
                    return Err(neighbours(name, k, w, fault));
                }
            }
        }
        let dx = x[1] - x[0];
        // A grid counts as uniform when every spacing matches the first to 1e-9 relative:
        // breakpoints typed as decimals (0.1, 0.2, ...) differ from exact multiples by ~1e-16.
        let uniform = x
            .windows(2)
            .all(|w| ((w[1] - w[0]) - dx).abs() <= 1e-9 * dx)
            .then_some((x[0], 1.0 / dx));
        let inv_width = x.windows(2).map(|w| 1.0 / (w[1] - w[0])).collect();
        Ok(Self {
            source: source.to_path_buf(),
            x_name: x_name.to_string(),
            columns: columns.into_iter().map(|(n, _)| n).collect(),
            x,
            y,
            uniform,
            inv_width,
            extrapolation,
        })
    }

    /// The name the table was built with: its file, for a table read from one.
    pub fn source(&self) -> &Path {
        &self.source
    }

    /// Name of the x column as written in the file (its values are stored in SI).
    pub fn x_name(&self) -> &str {
        &self.x_name
    }

    /// Names of the value columns, in lookup order.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// Breakpoints, SI.
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    /// Whether lookups use the O(1) uniform-grid path.
    pub fn is_uniform(&self) -> bool {
        self.uniform.is_some()
    }

    /// The extrapolation policy.
    pub fn extrapolation(&self) -> Extrapolation {
        self.extrapolation
    }

    /// Finds the segment for `x` (SI): O(1) on a uniform grid, binary search otherwise.
    /// Always inlined: it sits on the critical path of every surface and thruster evaluation.
    #[inline(always)]
    pub fn locate(&self, x: f64) -> Cursor {
        let i = segment_index(&self.x, self.uniform, x);
        let s = fraction(
            x,
            (self.x[i], self.x[i + 1]),
            self.inv_width[i],
            self.extrapolation,
        );
        Cursor { i, s }
    }

    /// Column `col` at a located x.
    #[inline]
    pub fn value(&self, c: Cursor, col: usize) -> f64 {
        let nc = self.columns.len();
        let y0 = self.y[c.i * nc + col];
        let y1 = self.y[(c.i + 1) * nc + col];
        y0 + (y1 - y0) * c.s
    }

    /// Column `col` at `x` (SI).
    #[inline]
    pub fn eval(&self, col: usize, x: f64) -> f64 {
        self.value(self.locate(x), col)
    }

    /// The values of column `col` at the breakpoints, in row order, as given.
    pub fn column(&self, col: usize) -> impl Iterator<Item = f64> + '_ {
        let nc = self.columns.len();
        self.y.iter().skip(col).step_by(nc.max(1)).copied()
    }

    /// The smallest and largest values of column `col`.
    pub fn range(&self, col: usize) -> (f64, f64) {
        let nc = self.columns.len();
        self.y
            .iter()
            .skip(col)
            .step_by(nc)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            })
    }
}

/// The segment of `x` (SI) in breakpoints `xs`: O(1) on a uniform grid `(x_0, 1/Δx)`, binary
/// search otherwise; clamped to the first and last segments (so NaN falls in the first).
#[inline(always)]
fn segment_index(xs: &[f64], uniform: Option<(f64, f64)>, x: f64) -> usize {
    let n = xs.len();
    match uniform {
        Some((x0, inv_dx)) => {
            let f = (x - x0) * inv_dx;
            // `as u32` truncates toward zero and saturates (negatives and NaN to 0, beyond
            // u32::MAX to it), so for f ≥ 0 it is floor(f) and below 0 it gives 0 as clamping
            // would: the same index as `f.floor().max(0.0)` without the call to `floor` (a
            // libm call on x86-64 without SSE4.1). The min keeps the last segment, which is at
            // most u32::MAX (checked at construction), so saturating there changes nothing. A
            // u32 conversion is one unsigned conversion, where a usize's saturating one needs
            // two signed ones.
            ((f as u32) as usize).min(n - 2)
        }
        None => xs
            .partition_point(|&xi| xi <= x)
            .saturating_sub(1)
            .min(n - 2),
    }
}

/// s = (x - x_i) / (x_{i+1} - x_i) along the segment `(x_i, x_{i+1})`, with the reciprocal
/// width given; exactly 1 at x_{i+1} (the last breakpoint), where the product may round just
/// below; within [0, 1] when the table clamps.
#[inline(always)]
fn fraction(x: f64, (x_i, x_next): (f64, f64), inv_width: f64, policy: Extrapolation) -> f64 {
    let s = if x == x_next {
        1.0
    } else {
        (x - x_i) * inv_width
    };
    match policy {
        Extrapolation::Clamp => s.clamp(0.0, 1.0),
        Extrapolation::Linear => s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    fn brute(x: &[f64], y: &[f64], q: f64) -> f64 {
        let n = x.len();
        let i = (0..n - 1).rev().find(|&i| x[i] <= q).unwrap_or(0);
        y[i] + (y[i + 1] - y[i]) * (q - x[i]) / (x[i + 1] - x[i])
    }

    #[test]
    fn uniform_and_binary_search_paths_match_brute_force() {
        let xs: Vec<f64> = (0..50).map(|i| i as f64 * 0.1).collect();
        let mut xn = xs.clone();
        xn[10] += 0.01; // breaks uniformity
        for grid in [xs, xn] {
            let ys: Vec<f64> = grid.iter().map(|x| x * x).collect();
            let t = Table::from_columns(
                Path::new("t"),
                "x",
                grid.clone(),
                vec![("y".into(), ys.clone())],
                Extrapolation::Linear,
            )
            .unwrap();
            for k in 0..400 {
                let q = -0.5 + k as f64 * 0.0137;
                assert_relative_eq!(t.eval(0, q), brute(&grid, &ys, q), epsilon = 1e-12);
            }
        }
    }

    #[test]
    fn breakpoints_give_their_values_exactly() {
        // The stored reciprocal widths must not move the table's own points, first to last,
        // on a uniform grid in degrees (stored in radians) and on an irregular one.
        let deg: Vec<f64> = (0..=90).map(|d| (d as f64).to_radians()).collect();
        let irregular: Vec<f64> = (0..40).map(|i| (i as f64).powf(1.3) * 0.37).collect();
        for (grid, ext) in [
            (deg, Extrapolation::Clamp),
            (irregular, Extrapolation::Linear),
        ] {
            let ys: Vec<f64> = grid.iter().map(|x| (3.0 * x).sin() + 0.1 * x).collect();
            let t = Table::from_columns(
                Path::new("t"),
                "x",
                grid.clone(),
                vec![("y".into(), ys.clone())],
                ext,
            )
            .unwrap();
            for (x, y) in grid.iter().zip(&ys) {
                assert_eq!(t.eval(0, *x), *y, "at x = {x}");
            }
        }
    }

    #[test]
    fn uniform_segment_index_is_the_clamped_floor() {
        // The truncating cast in `locate` picks the segment floor(f) would, clamped to the
        // table: below it, at and between breakpoints, beyond it, for ±0, NaN and ±inf.
        let xs: Vec<f64> = (0..11).map(|i| i as f64 * 0.25).collect();
        let t = Table::from_columns(
            Path::new("t"),
            "x",
            xs,
            vec![("y".into(), vec![0.0; 11])],
            Extrapolation::Linear,
        )
        .unwrap();
        let (x0, inv_dx) = t.uniform.unwrap();
        let special = [
            -1e300,
            -3.0,
            -0.26,
            -0.25,
            -1e-300,
            -0.0,
            0.0,
            1e-300,
            0.25,
            2.5,
            // f just below and beyond 2³², where a u32 saturates.
            1.07e9,
            1.08e9,
            1e300,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        let grid = (0..1000).map(|k| -1.0 + k as f64 * 0.0043);
        for q in special.into_iter().chain(grid) {
            let f = (q - x0) * inv_dx;
            let floor = (f.floor().max(0.0) as usize).min(t.x.len() - 2);
            assert_eq!(t.locate(q).i, floor, "x = {q}");
        }
    }

    #[test]
    fn columns_in_memory_get_the_same_checks() {
        let build = |x: Vec<f64>, y: Vec<f64>| {
            Table::from_columns(
                Path::new("t"),
                "x",
                x,
                vec![("y".into(), y)],
                Extrapolation::Clamp,
            )
            .unwrap_err()
            .to_string()
        };
        assert_eq!(
            build(vec![0.0, 1.0, 2.0], vec![0.0, -1e308, 1e308]),
            "t: column y: the difference of neighbouring values must be finite: \
             row 3 has 1e308 after -1e308"
        );
        assert_eq!(
            build(vec![0.0, 1.0], vec![3.0 * 2f64.powi(970), f64::MAX]),
            format!(
                "t: column y: interpolating between neighbouring values must stay finite: \
                 row 2 has {:e} after {:e}",
                f64::MAX,
                3.0 * 2f64.powi(970)
            )
        );
        assert_eq!(
            build(vec![-1e308, 1e308], vec![0.0, 1.0]),
            "t: column x: the difference of neighbouring values must be finite: \
             row 2 has 1e308 after -1e308"
        );
        assert_eq!(
            build(vec![0.0, 1e-320], vec![0.0, 1.0]),
            "t: column x: the difference of neighbouring values, in SI units, must have a \
             finite reciprocal: row 2 has 1e-320 after 0"
        );
        // A non-finite value is reported at its row, counted from 1.
        assert!(
            build(vec![0.0, 1.0, 2.0], vec![0.0, 1.0, f64::NAN]).contains("row 3"),
            "{}",
            build(vec![0.0, 1.0, 2.0], vec![0.0, 1.0, f64::NAN])
        );
    }

    #[test]
    fn a_table_keeps_its_x_name_and_each_column_s_range() {
        // Two columns interleaved row by row in storage: each range is its own column's.
        let t = Table::from_columns(
            Path::new("t"),
            "speed_m_s",
            vec![0.0, 1.0, 2.0],
            vec![
                ("a".into(), vec![3.0, -1.0, 2.0]),
                ("b".into(), vec![10.0, 20.0, 15.0]),
            ],
            Extrapolation::Clamp,
        )
        .unwrap();
        assert_eq!(t.x_name(), "speed_m_s");
        assert_eq!((t.range(0), t.range(1)), ((-1.0, 3.0), (10.0, 20.0)));
    }

    /// Finite values of every magnitude, with the extremes and near neighbours common enough
    /// that overflowing differences and subnormal widths turn up.
    fn extreme() -> impl Strategy<Value = f64> {
        prop_oneof![
            Just(0.0),
            Just(f64::MAX),
            Just(f64::MIN),
            Just(1e308),
            Just(-1e308),
            Just(3.0 * 2f64.powi(970)),
            Just(1e-320),
            Just(2e-320),
            Just(f64::MIN_POSITIVE),
            -10.0f64..10.0,
            prop::num::f64::NORMAL | prop::num::f64::SUBNORMAL | prop::num::f64::ZERO,
        ]
    }

    proptest! {
        #[test]
        fn accepted_tables_interpolate_to_finite_values(
            mut xs in prop::collection::vec(extreme(), 2..8),
            ys in prop::collection::vec(extreme(), 8),
            queries in prop::collection::vec(extreme(), 16),
        ) {
            xs.sort_by(f64::total_cmp);
            xs.dedup_by(|a, b| a == b);
            prop_assume!(xs.len() >= 2);
            let n = xs.len();
            let columns = vec![("y".to_string(), ys[..n].to_vec())];
            for ext in [Extrapolation::Clamp, Extrapolation::Linear] {
                let Ok(t) = Table::from_columns(Path::new("t"), "x", xs.clone(), columns.clone(), ext)
                else {
                    continue;
                };
                // Both ends under either policy.
                for q in [xs[0], xs[n - 1]] {
                    prop_assert!(t.eval(0, q).is_finite(), "{ext:?} at {q}: {xs:?} {ys:?}");
                }
                if ext == Extrapolation::Clamp {
                    let mids = xs.windows(2).map(|w| w[0] + (w[1] - w[0]) / 2.0);
                    let all = queries.iter().copied().chain(xs.iter().copied()).chain(mids);
                    for q in all.chain([f64::INFINITY, f64::NEG_INFINITY]) {
                        prop_assert!(t.eval(0, q).is_finite(), "at {q}: {xs:?} {ys:?}");
                    }
                }
            }
        }
    }
}
