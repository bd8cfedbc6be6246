//! Lookup tables read from CSV files: the header names the columns with their units, the x
//! column is converted to SI, and every problem is reported with the file, the line and the
//! column. Owns the file side of [`Table`]; the table's own checks ([`TableError`](crate::math::TableError)) are
//! math's, applied here row by row so that each message carries its line.

use super::ConfigError;
use super::source::{MAX_TABLE_BYTES, read_bounded};
use crate::estimate::content_lines;
use crate::math::{Extrapolation, NeighbourFault, Number, Table, cut};
use std::path::Path;

/// A column accepted as the table's x, with the factor converting its unit to SI
/// (for example `("alpha_deg", π/180)` or `("alpha_rad", 1.0)`).
#[derive(Debug, Clone, Copy)]
pub struct XColumn<'a> {
    /// Header name, with unit suffix.
    pub name: &'a str,
    /// Multiplier to SI.
    pub to_si: f64,
}

/// Reads a CSV table whose header names the columns with units. `x` lists the accepted x
/// columns (the first present is used, converted to SI); `y` the required value columns
/// (returned in that order; other columns are ignored). Lines starting with `#` are
/// comments. Errors name the file, the line and the column. The parsing and checks are
/// those of [`read_table`].
pub fn load_table(
    path: &Path,
    x: &[XColumn<'_>],
    y: &[&str],
    extrapolation: Extrapolation,
) -> Result<Table, ConfigError> {
    let text = read_bounded(path, MAX_TABLE_BYTES, "a CSV table")?;
    read_table(path, text.as_bytes(), x, y, extrapolation)
}

/// [`load_table`] on text from any reader (a buffer in memory, for tests and fuzzing): the
/// same columns, checks and messages, with `path` naming the table in them.
///
/// ```
/// use acutus::config::{XColumn, read_table};
/// use acutus::math::Extrapolation;
/// use std::path::Path;
///
/// let volts = [XColumn { name: "voltage_v", to_si: 1.0 }];
/// let csv = "voltage_v,thrust_n\n0,0\n12,30\n";
/// let t = read_table(
///     Path::new("thrust.csv"),
///     csv.as_bytes(),
///     &volts,
///     &["thrust_n"],
///     Extrapolation::Clamp,
/// )?;
/// assert_eq!(t.eval(0, 6.0), 15.0);
///
/// let bad = "voltage_v,thrust_n\n0,0\n12,lots\n";
/// let e = read_table(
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
pub fn read_table(
    path: &Path,
    reader: impl std::io::Read,
    x: &[XColumn<'_>],
    y: &[&str],
    extrapolation: Extrapolation,
) -> Result<Table, ConfigError> {
    use std::io::Read;
    let mut bytes = Vec::new();
    reader
        .take(MAX_TABLE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|source| ConfigError::Io {
            path: path.to_path_buf(),
            source,
        })?;
    if bytes.len() as u64 > MAX_TABLE_BYTES {
        return Err(ConfigError::TooLarge {
            path: path.to_path_buf(),
            what: "a CSV table",
            limit: MAX_TABLE_BYTES,
            size: None,
        });
    }
    let text = String::from_utf8_lossy(&bytes);
    // csv's own comment skipping loses the physical line numbers (a record's position is where
    // the comments before it start), so comment and blank lines are dropped here and each kept
    // line remembers its line in the file.
    let (text, physical) = content_lines(&text);
    let physical_line = |p: Option<&csv::Position>| {
        p.and_then(|p| physical.get((p.line() as usize).checked_sub(1)?).copied())
    };
    let err = |line: Option<u64>, message: String| ConfigError::Table {
        path: path.to_path_buf(),
        line: line.map(|l| l as usize),
        message,
    };
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .has_headers(true)
        .from_reader(text.as_bytes());
    let header = rdr
        .headers()
        .map_err(|e| {
            err(
                physical_line(e.position()),
                format!("cannot read the header: {}", cut(&e.to_string())),
            )
        })?
        .clone();
    let header_line = physical_line(header.position()).unwrap_or(1);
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
    let found = cut(&header.iter().collect::<Vec<_>>().join(","));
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
                physical_line(e.position()),
                format!("malformed row: {}", cut(&e.to_string())),
            )
        })?;
        let line = physical_line(rec.position());
        let parse = |idx: usize, name: &str| -> Result<f64, ConfigError> {
            let raw = rec.get(idx).unwrap_or("");
            match raw.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(err(
                    line,
                    format!(
                        "column {name}: expected a finite number, got {:?}",
                        cut(raw)
                    ),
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
                    "column {}: must be strictly increasing, got {} after {}",
                    x_col.name,
                    Number(raw),
                    Number(prev_raw),
                ),
            ));
        }
        if let Some(&prev) = xs.last()
            && let Some(fault) = NeighbourFault::of_breakpoints(prev, xv)
        {
            return Err(err(
                line,
                format!(
                    "column {}: {fault}, got {} after {}",
                    x_col.name,
                    Number(raw),
                    Number(prev_raw)
                ),
            ));
        }
        xs.push(xv);
        prev_raw = raw;
        for (k, (&i, name)) in y_idx.iter().zip(y).enumerate() {
            let v = parse(i, name)?;
            if let Some(&prev) = cols[k].last()
                && let Some(fault) = NeighbourFault::of_values(prev, v)
            {
                return Err(err(
                    line,
                    format!(
                        "column {name}: {fault}, got {} after {}",
                        Number(v),
                        Number(prev)
                    ),
                ));
            }
            cols[k].push(v);
        }
    }
    let columns = y.iter().map(|s| s.to_string()).zip(cols).collect();
    // The values' checks of `Table::from_columns` have been made above, line by line; what
    // remains is the number of rows, which names the file and no line.
    Ok(Table::from_columns(
        path,
        x_col.name,
        xs,
        columns,
        extrapolation,
    )?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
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
        let t = load_table(f.path(), &[DEG, RAD], &["cd", "cl"], Extrapolation::Clamp).unwrap();
        assert!(t.is_uniform());
        let x = 5f64.to_radians();
        assert_relative_eq!(t.eval(0, x), 1.5, epsilon = 1e-12);
        assert_relative_eq!(t.eval(1, x), 0.5, epsilon = 1e-12);
        assert_eq!(t.eval(1, 1.0), 1.5); // beyond 20°: held
        assert_eq!(t.eval(1, -1.0), 0.0);
        let t = load_table(f.path(), &[DEG], &["cl"], Extrapolation::Linear).unwrap();
        assert_relative_eq!(t.eval(0, 30f64.to_radians()), 2.0, epsilon = 1e-12);
        assert_relative_eq!(t.eval(0, -10f64.to_radians()), -1.0, epsilon = 1e-12);
    }

    /// Reference interpolation by scanning every segment (linear extrapolation).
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
            let from_file = load_table(f.path(), &[DEG, RAD], &["cl", "cd"], Extrapolation::Clamp);
            let from_reader = read_table(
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
    fn lines_count_the_comments_before_the_header_and_between_rows() {
        let f = write("# a table\n# of lift\n\nalpha,cl\n0,0\n");
        let e = load_table(f.path(), &[DEG], &["cl"], Extrapolation::Clamp)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(":4: header must name columns alpha_deg and cl"),
            "{e}"
        );
        let f = write("# a table\nalpha_deg,cl\n0,0\n# stall\n\n10,x\n");
        let e = load_table(f.path(), &[DEG], &["cl"], Extrapolation::Clamp)
            .unwrap_err()
            .to_string();
        assert!(e.contains(":6: column cl: expected a finite number"), "{e}");
    }

    #[test]
    fn echoes_are_cut_and_huge_numbers_short() {
        let long = "9".repeat(400);
        let f = write(&format!("alpha_deg,cl\n0,0\n10,{long}x\n"));
        let e = load_table(f.path(), &[DEG], &["cl"], Extrapolation::Clamp)
            .unwrap_err()
            .to_string();
        assert!(e.len() < 250, "{} characters: {e}", e.len());
        assert!(e.contains("more characters)"), "{e}");
        let f = write("alpha_deg,cl\n1e300,0\n1e200,1\n");
        let e = load_table(f.path(), &[DEG], &["cl"], Extrapolation::Clamp)
            .unwrap_err()
            .to_string();
        assert!(
            e.ends_with(":3: column alpha_deg: must be strictly increasing, got 1e200 after 1e300"),
            "{e}"
        );
    }

    #[test]
    fn errors_name_file_line_and_column() {
        let f = write("alpha_deg,cl,cd\n0,0,1\n10,x,2\n");
        let e = load_table(f.path(), &[DEG], &["cl", "cd"], Extrapolation::Clamp)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(":3: column cl: expected a finite number, got \"x\""),
            "{e}"
        );
        let f = write("alpha_deg,cl,cd\n0,0,1\n10,1,2\n5,1,1\n");
        let e = load_table(f.path(), &[DEG], &["cl"], Extrapolation::Clamp)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(":4: column alpha_deg: must be strictly increasing, got 5 after 10"),
            "{e}"
        );
        // The values as written, not converted to SI and back (30° would read 29.999999999999996).
        let f = write("alpha_deg,cl\n0,0\n45,1\n30,1\n");
        let e = load_table(f.path(), &[DEG], &["cl"], Extrapolation::Clamp)
            .unwrap_err()
            .to_string();
        assert!(
            e.ends_with("must be strictly increasing, got 30 after 45"),
            "{e}"
        );
        let f = write("a,b\n0,1\n1,2\n");
        let e = load_table(f.path(), &[DEG, RAD], &["cl"], Extrapolation::Clamp)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(":1: header must name columns alpha_deg or alpha_rad and cl, got a,b"),
            "{e}"
        );
        let f = write("alpha_deg,cl\n0,1\n");
        let e = load_table(f.path(), &[DEG], &["cl"], Extrapolation::Clamp)
            .unwrap_err()
            .to_string();
        assert!(e.contains("at least 2 data rows, got 1"), "{e}");
        let f = write("");
        let e = load_table(f.path(), &[DEG], &["cl"], Extrapolation::Clamp)
            .unwrap_err()
            .to_string();
        assert!(e.contains("empty table"), "{e}");
        let f = write("alpha_deg,cl\n0,1\n1,inf\n");
        let e = load_table(f.path(), &[DEG], &["cl"], Extrapolation::Clamp)
            .unwrap_err()
            .to_string();
        assert!(e.contains(":3: column cl: expected a finite number"), "{e}");
    }

    fn csv_error(text: &str, x: &[XColumn<'_>], y: &[&str]) -> String {
        read_table(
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
        let t = read_table(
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
        let t = read_table(
            Path::new("t.csv"),
            "voltage_v,thrust_n\n0,0\n1e-308,1\n".as_bytes(),
            &volts,
            &["thrust_n"],
            Extrapolation::Clamp,
        )
        .unwrap();
        assert_relative_eq!(t.eval(0, 5e-309), 0.5, epsilon = 1e-12);
    }
}
