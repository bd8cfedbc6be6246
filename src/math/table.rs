//! One-dimensional lookup tables read from CSV: linear interpolation, an explicit
//! extrapolation policy, O(1) lookup on uniform grids and binary search otherwise, and no
//! allocation per lookup.

use crate::config::ConfigError;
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

/// A column accepted as the table's x, with the factor converting its unit to SI
/// (for example `("alpha_deg", π/180)` or `("alpha_rad", 1.0)`).
#[derive(Debug, Clone, Copy)]
pub struct XColumn<'a> {
    /// Header name, with unit suffix.
    pub name: &'a str,
    /// Multiplier to SI.
    pub to_si: f64,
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
/// `width_fault` and `step_fault`). Stored row-major; x in SI units.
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

/// What keeps neighbouring breakpoints `a` then `b` (SI, finite, a < b) from being used, if
/// anything: [`Table::locate`] computes s = (x − a)·(1 / (b − a)), so the width and its
/// reciprocal must be finite. The reciprocal is then positive, and s is never NaN for a
/// non-NaN x (±∞ beyond the ends, which clamping turns into 0 or 1).
fn width_fault(a: f64, b: f64) -> Option<&'static str> {
    let w = b - a;
    if !w.is_finite() {
        Some("the difference of neighbouring values must be finite")
    } else if !(1.0 / w).is_finite() {
        Some("the difference of neighbouring values, in SI units, must have a finite reciprocal")
    } else {
        None
    }
}

/// What keeps neighbouring values `a` then `b` (finite) of a column from being interpolated,
/// if anything: [`Table::value`] computes a + (b − a)·s. With b − a finite and a + (b − a)
/// finite (the subtraction may round up, so the sum can overflow where b does not), every
/// s in [0, 1] gives a finite value, as rounding is monotonic: |(b − a)·s| ≤ |b − a|, and the
/// rounded sum lies between a and the rounded a + (b − a). Linear extrapolation takes s
/// beyond [0, 1], where the line itself may leave the range of `f64`: no check on the table
/// can bound that.
fn step_fault(a: f64, b: f64) -> Option<&'static str> {
    let d = b - a;
    if !d.is_finite() {
        Some("the difference of neighbouring values must be finite")
    } else if !(a + d).is_finite() {
        Some("interpolating between neighbouring values must stay finite")
    } else {
        None
    }
}

/// A value for a message: as `Display` writes it for ordinary magnitudes, in exponent form
/// for huge and tiny ones (`1e308`, not 309 digits).
fn num(v: f64) -> String {
    if v == 0.0 || (1e-5..1e16).contains(&v.abs()) {
        v.to_string()
    } else {
        format!("{v:e}")
    }
}

impl Table {
    /// Builds a table from columns in memory. `source` names it in messages.
    pub fn from_columns(
        source: &Path,
        x_name: &str,
        x: Vec<f64>,
        columns: Vec<(String, Vec<f64>)>,
        extrapolation: Extrapolation,
    ) -> Result<Self, ConfigError> {
        let err = |line: Option<usize>, message: String| ConfigError::Table {
            path: source.to_path_buf(),
            line,
            message,
        };
        if x.len() < 2 {
            return Err(err(
                None,
                format!("needs at least 2 data rows, got {}", x.len()),
            ));
        }
        if x.len() - 2 > MAX_SEGMENT {
            return Err(err(
                None,
                format!(
                    "may have at most {} data rows, got {}",
                    MAX_SEGMENT + 2,
                    x.len()
                ),
            ));
        }
        for (k, w) in x.windows(2).enumerate() {
            if w[1] <= w[0] {
                // Data row k+1 (0-based) is at line k + 3 when the header is line 1 and there
                // are no comments; callers with line numbers check before this.
                return Err(err(
                    None,
                    format!(
                        "column {x_name} must be strictly increasing: row {} has {} after {}",
                        k + 2,
                        w[1],
                        w[0]
                    ),
                ));
            }
        }
        let n = x.len();
        let ncols = columns.len();
        let mut y = vec![0.0; n * ncols];
        for (c, (name, col)) in columns.iter().enumerate() {
            if col.len() != n {
                return Err(err(
                    None,
                    format!("column {name} has {} values, expected {n}", col.len()),
                ));
            }
            for (r, v) in col.iter().enumerate() {
                y[r * ncols + c] = *v;
            }
        }
        if let Some(v) = x.iter().chain(y.iter()).find(|v| !v.is_finite()) {
            return Err(err(None, format!("every value must be finite, got {v}")));
        }
        let row_fault = |name: &str, k: usize, w: &[f64], fault: &str| {
            err(
                None,
                format!(
                    "column {name}: {fault}: row {} has {} after {}",
                    k + 2,
                    num(w[1]),
                    num(w[0])
                ),
            )
        };
        for (k, w) in x.windows(2).enumerate() {
            if let Some(fault) = width_fault(w[0], w[1]) {
                return Err(row_fault(x_name, k, w, fault));
            }
        }
        for (name, col) in &columns {
            for (k, w) in col.windows(2).enumerate() {
                if let Some(fault) = step_fault(w[0], w[1]) {
                    return Err(row_fault(name, k, w, fault));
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

    /// Reads a CSV table whose header names the columns with units. `x` lists the accepted x
    /// columns (the first present is used, converted to SI); `y` the required value columns
    /// (returned in that order; other columns are ignored). Lines starting with `#` are
    /// comments. Errors name the file, the line and the column. The parsing and checks are
    /// those of [`Table::from_csv_reader`].
    pub fn from_csv(
        path: &Path,
        x: &[XColumn<'_>],
        y: &[&str],
        extrapolation: Extrapolation,
    ) -> Result<Self, ConfigError> {
        let file = std::fs::File::open(path).map_err(|source| ConfigError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_csv_reader(path, file, x, y, extrapolation)
    }

    /// [`Table::from_csv`] on text from any reader (a buffer in memory, for tests and fuzzing):
    /// the same columns, checks and messages, with `path` naming the table in them.
    ///
    /// ```
    /// use acutus::math::{Extrapolation, Table, XColumn};
    /// use std::path::Path;
    ///
    /// let volts = [XColumn { name: "voltage_v", to_si: 1.0 }];
    /// let csv = "voltage_v,thrust_n\n0,0\n12,30\n";
    /// let t = Table::from_csv_reader(
    ///     Path::new("thrust.csv"),
    ///     csv.as_bytes(),
    ///     &volts,
    ///     &["thrust_n"],
    ///     Extrapolation::Clamp,
    /// )?;
    /// assert_eq!(t.eval(0, 6.0), 15.0);
    ///
    /// let bad = "voltage_v,thrust_n\n0,0\n12,lots\n";
    /// let e = Table::from_csv_reader(
    ///     Path::new("thrust.csv"),
    ///     bad.as_bytes(),
    ///     &volts,
    ///     &["thrust_n"],
    ///     Extrapolation::Clamp,
    /// )
    /// .unwrap_err();
    /// assert_eq!(
    ///     e.to_string(),
    ///     "thrust.csv:3: column thrust_n: expected a finite number, got \"lots\""
    /// );
    /// # Ok::<(), acutus::config::ConfigError>(())
    /// ```
    pub fn from_csv_reader(
        path: &Path,
        reader: impl std::io::Read,
        x: &[XColumn<'_>],
        y: &[&str],
        extrapolation: Extrapolation,
    ) -> Result<Self, ConfigError> {
        let err = |line: Option<u64>, message: String| ConfigError::Table {
            path: path.to_path_buf(),
            line: line.map(|l| l as usize),
            message,
        };
        let mut rdr = csv::ReaderBuilder::new()
            .comment(Some(b'#'))
            .trim(csv::Trim::All)
            .has_headers(true)
            .from_reader(reader);
        let header = rdr
            .headers()
            .map_err(|e| {
                err(
                    e.position().map(|p| p.line()),
                    format!("cannot read the header: {e}"),
                )
            })?
            .clone();
        let header_line = header.position().map_or(1, |p| p.line());
        let want = || {
            let xs: Vec<&str> = x.iter().map(|c| c.name).collect();
            format!("{} and {}", xs.join(" or "), y.join(", "))
        };
        if header.is_empty() || header.iter().all(|h| h.is_empty()) {
            return Err(err(
                Some(1),
                format!("empty table: expected a header naming {}", want()),
            ));
        }
        let found = header.iter().collect::<Vec<_>>().join(",");
        let (x_idx, x_col) = x
            .iter()
            .find_map(|c| header.iter().position(|h| h == c.name).map(|i| (i, *c)))
            .ok_or_else(|| {
                err(
                    Some(header_line),
                    format!("header must name columns {}, got {found}", want()),
                )
            })?;
        let mut y_idx = Vec::with_capacity(y.len());
        for name in y {
            let i = header.iter().position(|h| h == *name).ok_or_else(|| {
                err(
                    Some(header_line),
                    format!("header must name columns {}, got {found}", want()),
                )
            })?;
            y_idx.push(i);
        }
        let mut xs = Vec::new();
        // The previous x as written in the file, for messages: converting back from SI would
        // show `29.999999999999996` for a `30` in degrees.
        let mut prev_raw = f64::NAN;
        let mut cols: Vec<Vec<f64>> = vec![Vec::new(); y.len()];
        for rec in rdr.records() {
            let rec = rec.map_err(|e| {
                err(
                    e.position().map(|p| p.line()),
                    format!("malformed row: {e}"),
                )
            })?;
            let line = rec.position().map(|p| p.line());
            let parse = |idx: usize, name: &str| -> Result<f64, ConfigError> {
                let raw = rec.get(idx).unwrap_or("");
                match raw.parse::<f64>() {
                    Ok(v) if v.is_finite() => Ok(v),
                    _ => Err(err(
                        line,
                        format!("column {name}: expected a finite number, got {raw:?}"),
                    )),
                }
            };
            let raw = parse(x_idx, x_col.name)?;
            let xv = raw * x_col.to_si;
            if let Some(&prev) = xs.last()
                && xv <= prev
            {
                return Err(err(
                    line,
                    format!(
                        "column {}: must be strictly increasing, got {raw} after {prev_raw}",
                        x_col.name,
                    ),
                ));
            }
            if let Some(&prev) = xs.last()
                && let Some(fault) = width_fault(prev, xv)
            {
                return Err(err(
                    line,
                    format!(
                        "column {}: {fault}, got {} after {}",
                        x_col.name,
                        num(raw),
                        num(prev_raw)
                    ),
                ));
            }
            xs.push(xv);
            prev_raw = raw;
            for (k, (&i, name)) in y_idx.iter().zip(y).enumerate() {
                let v = parse(i, name)?;
                if let Some(&prev) = cols[k].last()
                    && let Some(fault) = step_fault(prev, v)
                {
                    return Err(err(
                        line,
                        format!("column {name}: {fault}, got {} after {}", num(v), num(prev)),
                    ));
                }
                cols[k].push(v);
            }
        }
        if xs.len() < 2 {
            return Err(err(
                None,
                format!("needs at least 2 data rows, got {}", xs.len()),
            ));
        }
        let columns = y.iter().map(|s| s.to_string()).zip(cols).collect();
        Self::from_columns(path, x_col.name, xs, columns, extrapolation)
    }

    /// The file the table came from.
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

    /// Columns `a` and `b` laid out segment by segment ([`ColumnPair`]), for a loop that
    /// reads both at every lookup. Panics if either is not a column of the table.
    pub fn pair(&self, a: usize, b: usize) -> ColumnPair {
        let nc = self.columns.len();
        assert!(a < nc && b < nc, "columns {a} and {b} of a table of {nc}");
        let at = |row: usize| [self.y[row * nc + a], self.y[row * nc + b]];
        ColumnPair {
            x: self.x.clone(),
            uniform: self.uniform,
            extrapolation: self.extrapolation,
            segments: (0..self.x.len() - 1)
                .map(|i| PairSegment {
                    x: (self.x[i], self.x[i + 1]),
                    inv_width: self.inv_width[i],
                    y0: at(i),
                    dy: {
                        let (y0, y1) = (at(i), at(i + 1));
                        [y1[0] - y0[0], y1[1] - y0[1]]
                    },
                })
                .collect(),
        }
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
            // u32 takes half the instructions of a usize, whose saturating conversion needs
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

/// Two columns of a [`Table`], laid out segment by segment for a loop that reads both at every
/// lookup (a control surface's C_D and C_L, twelve times per RK4 step): each segment's
/// breakpoints, reciprocal width and the two columns' end values sit in one record, read
/// with one bounds check where the table's own lookup makes six and two index products.
/// Values are those of [`Table::eval`] for the same columns, bit for bit. Made by
/// [`Table::pair`].
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnPair {
    x: Vec<f64>,
    uniform: Option<(f64, f64)>,
    extrapolation: Extrapolation,
    segments: Vec<PairSegment>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct PairSegment {
    x: (f64, f64),
    inv_width: f64,
    y0: [f64; 2],
    // y1 - y0 for each column, the difference `Table::value` takes at every lookup.
    dy: [f64; 2],
}

impl ColumnPair {
    /// Both columns at `x` (SI): `(table.eval(a, x), table.eval(b, x))`.
    #[inline(always)]
    pub fn eval(&self, x: f64) -> (f64, f64) {
        let g = &self.segments[segment_index(&self.x, self.uniform, x)];
        let s = fraction(x, g.x, g.inv_width, self.extrapolation);
        (g.y0[0] + g.dy[0] * s, g.y0[1] + g.dy[1] * s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;
    use std::io::Write;

    fn write(text: &str) -> tempfile::NamedTempFile {
        let mut f = tempfile::NamedTempFile::new().unwrap();
        f.write_all(text.as_bytes()).unwrap();
        f
    }

    const DEG: XColumn<'static> = XColumn {
        name: "alpha_deg",
        to_si: std::f64::consts::PI / 180.0,
    };
    const RAD: XColumn<'static> = XColumn {
        name: "alpha_rad",
        to_si: 1.0,
    };

    #[test]
    fn interpolates_with_units_and_policies() {
        let f = write("# comment\nalpha_deg,cl,cd\n0,0,1\n10,1,2\n20,1.5,4\n");
        let t =
            Table::from_csv(f.path(), &[DEG, RAD], &["cd", "cl"], Extrapolation::Clamp).unwrap();
        assert!(t.is_uniform());
        let x = 5f64.to_radians();
        assert_relative_eq!(t.eval(0, x), 1.5, epsilon = 1e-12);
        assert_relative_eq!(t.eval(1, x), 0.5, epsilon = 1e-12);
        assert_eq!(t.eval(1, 1.0), 1.5); // beyond 20°: held
        assert_eq!(t.eval(1, -1.0), 0.0);
        let t = Table::from_csv(f.path(), &[DEG], &["cl"], Extrapolation::Linear).unwrap();
        assert_relative_eq!(t.eval(0, 30f64.to_radians()), 2.0, epsilon = 1e-12);
        assert_relative_eq!(t.eval(0, -10f64.to_radians()), -1.0, epsilon = 1e-12);
    }

    /// Reference interpolation by scanning every segment (linear extrapolation).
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
    fn reader_gives_the_file_path_results() {
        // The same text through a file and through a reader: the same table, or the same
        // message naming the same path and line.
        let texts = [
            "# comment\nalpha_deg,cl,cd\n0,0,1\n10,1,2\n20,1.5,4\n",
            "alpha_deg,cl,cd\n0,0,1\n10,x,2\n",
            "alpha_deg,cl,cd\n0,0,1\n10,1,2\n5,1,1\n",
            "a,b\n0,1\n1,2\n",
            "alpha_deg,cl,cd\n0,0,1\n10,1\n",
            "alpha_deg,cl\n0,1\n",
            "",
        ];
        for text in texts {
            let f = write(text);
            let from_file =
                Table::from_csv(f.path(), &[DEG, RAD], &["cl", "cd"], Extrapolation::Clamp);
            let from_reader = Table::from_csv_reader(
                f.path(),
                text.as_bytes(),
                &[DEG, RAD],
                &["cl", "cd"],
                Extrapolation::Clamp,
            );
            match (from_file, from_reader) {
                (Ok(a), Ok(b)) => assert_eq!(a, b, "{text:?}"),
                (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string(), "{text:?}"),
                (a, b) => panic!("{text:?}: file gave {a:?}, reader gave {b:?}"),
            }
        }
    }

    #[test]
    fn errors_name_file_line_and_column() {
        let f = write("alpha_deg,cl,cd\n0,0,1\n10,x,2\n");
        let e = Table::from_csv(f.path(), &[DEG], &["cl", "cd"], Extrapolation::Clamp)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(":3: column cl: expected a finite number, got \"x\""),
            "{e}"
        );
        let f = write("alpha_deg,cl,cd\n0,0,1\n10,1,2\n5,1,1\n");
        let e = Table::from_csv(f.path(), &[DEG], &["cl"], Extrapolation::Clamp)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(":4: column alpha_deg: must be strictly increasing, got 5 after 10"),
            "{e}"
        );
        // The values as written, not converted to SI and back (30° would read 29.999999999999996).
        let f = write("alpha_deg,cl\n0,0\n45,1\n30,1\n");
        let e = Table::from_csv(f.path(), &[DEG], &["cl"], Extrapolation::Clamp)
            .unwrap_err()
            .to_string();
        assert!(
            e.ends_with("must be strictly increasing, got 30 after 45"),
            "{e}"
        );
        let f = write("a,b\n0,1\n1,2\n");
        let e = Table::from_csv(f.path(), &[DEG, RAD], &["cl"], Extrapolation::Clamp)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(":1: header must name columns alpha_deg or alpha_rad and cl, got a,b"),
            "{e}"
        );
        let f = write("alpha_deg,cl\n0,1\n");
        let e = Table::from_csv(f.path(), &[DEG], &["cl"], Extrapolation::Clamp)
            .unwrap_err()
            .to_string();
        assert!(e.contains("at least 2 data rows, got 1"), "{e}");
        let f = write("");
        let e = Table::from_csv(f.path(), &[DEG], &["cl"], Extrapolation::Clamp)
            .unwrap_err()
            .to_string();
        assert!(e.contains("empty table"), "{e}");
        let f = write("alpha_deg,cl\n0,1\n1,inf\n");
        let e = Table::from_csv(f.path(), &[DEG], &["cl"], Extrapolation::Clamp)
            .unwrap_err()
            .to_string();
        assert!(e.contains(":3: column cl: expected a finite number"), "{e}");
    }

    fn csv_error(text: &str, x: &[XColumn<'_>], y: &[&str]) -> String {
        Table::from_csv_reader(
            Path::new("t.csv"),
            text.as_bytes(),
            x,
            y,
            Extrapolation::Clamp,
        )
        .unwrap_err()
        .to_string()
    }

    #[test]
    fn overflowing_differences_are_rejected_with_line_column_and_values() {
        // Each value finite, the difference of two neighbours not: y0 + (y1 - y0)·s would be
        // inf or NaN.
        let e = csv_error(
            "# comment\nalpha_deg,cl,cd\n0,0,1\n10,-1e308,2\n20,1e308,4\n",
            &[DEG],
            &["cl", "cd"],
        );
        assert_eq!(
            e,
            "t.csv:5: column cl: the difference of neighbouring values must be finite, \
             got 1e308 after -1e308"
        );
        // A finite difference that overflows when added back: at the segment's end the
        // interpolation computes y0 + (y1 - y0) = inf (the subtraction rounds up).
        let y0 = 3.0 * 2f64.powi(970);
        let e = csv_error(
            &format!("alpha_rad,cl\n0,{y0:e}\n1,{:e}\n", f64::MAX),
            &[RAD],
            &["cl"],
        );
        assert_eq!(
            e,
            format!(
                "t.csv:3: column cl: interpolating between neighbouring values must stay \
                 finite, got {:e} after {y0:e}",
                f64::MAX
            )
        );
        // Breakpoints 2e308 apart: the width is inf, 1 / width is 0.
        let volts = [XColumn {
            name: "voltage_v",
            to_si: 1.0,
        }];
        let e = csv_error(
            "voltage_v,thrust_n\n-1e308,0\n1e308,1\n",
            &volts,
            &["thrust_n"],
        );
        assert_eq!(
            e,
            "t.csv:3: column voltage_v: the difference of neighbouring values must be finite, \
             got 1e308 after -1e308"
        );
        // In degrees the same numbers are 3.5e306 rad apart in SI: a finite width, accepted.
        let t = Table::from_csv_reader(
            Path::new("t.csv"),
            "alpha_deg,cl\n-1e308,0\n1e308,1\n".as_bytes(),
            &[DEG],
            &["cl"],
            Extrapolation::Clamp,
        )
        .unwrap();
        assert_relative_eq!(t.eval(0, 0.0), 0.5, epsilon = 1e-12);
    }

    #[test]
    fn subnormal_widths_whose_reciprocal_overflows_are_rejected() {
        let volts = [XColumn {
            name: "voltage_v",
            to_si: 1.0,
        }];
        let e = csv_error(
            "voltage_v,thrust_n\n0,0\n1e-320,1\n1,2\n",
            &volts,
            &["thrust_n"],
        );
        assert_eq!(
            e,
            "t.csv:3: column voltage_v: the difference of neighbouring values, in SI units, \
             must have a finite reciprocal, got 1e-320 after 0"
        );
        // The width is checked in SI: 1e-307° is 1.7e-309 rad, whose reciprocal overflows.
        let e = csv_error("alpha_deg,cl\n0,0\n1e-307,1\n", &[DEG], &["cl"]);
        assert!(
            e.ends_with("must have a finite reciprocal, got 1e-307 after 0"),
            "{e}"
        );
        // A subnormal width with a finite reciprocal interpolates.
        let t = Table::from_csv_reader(
            Path::new("t.csv"),
            "voltage_v,thrust_n\n0,0\n1e-308,1\n".as_bytes(),
            &volts,
            &["thrust_n"],
            Extrapolation::Clamp,
        )
        .unwrap();
        assert_relative_eq!(t.eval(0, 5e-309), 0.5, epsilon = 1e-12);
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
        fn a_column_pair_gives_the_tables_values_to_the_bit(
            steps in prop::collection::vec(0.01f64..2.0, 1..12),
            uniform in any::<bool>(),
            x0 in -2.0f64..2.0,
            ys in prop::collection::vec(-50.0f64..50.0, 39),
            queries in prop::collection::vec(-30.0f64..30.0, 24),
        ) {
            // On uniform and irregular grids, under both policies, at random points, at every
            // breakpoint and just either side of it, beyond both ends and at NaN and ±∞: the
            // pair of columns 2 and 0 of a three-column table.
            let n = steps.len() + 1;
            let mut xs = vec![x0];
            for (k, d) in steps.iter().enumerate() {
                xs.push(xs[k] + if uniform { steps[0] } else { *d });
            }
            let columns: Vec<(String, Vec<f64>)> = (0..3)
                .map(|c| (format!("y{c}"), ys[c * 13..c * 13 + n].to_vec()))
                .collect();
            for ext in [Extrapolation::Clamp, Extrapolation::Linear] {
                let t = Table::from_columns(Path::new("t"), "x", xs.clone(), columns.clone(), ext)
                    .unwrap();
                let pair = t.pair(2, 0);
                let near = xs.iter().flat_map(|&x| [x.next_down(), x, x.next_up()]);
                let special = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -1e300, 1e300, -0.0];
                for q in queries.iter().copied().chain(near).chain(special) {
                    let (a, b) = pair.eval(q);
                    let bits = |v: f64| if v.is_nan() { u64::MAX } else { v.to_bits() };
                    prop_assert_eq!(bits(a), bits(t.eval(2, q)), "{:?} at {}", ext, q);
                    prop_assert_eq!(bits(b), bits(t.eval(0, q)), "{:?} at {}", ext, q);
                }
            }
        }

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
