//! Two columns of a [`Table`] laid out segment by segment ([`ColumnPair`]), for the loops that
//! read both at every lookup; the lookup itself is the table's (`segment_index`, `fraction`).

use super::{Extrapolation, Table, fraction, segment_index};

impl Table {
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
    use super::super::{Extrapolation, Table};
    use proptest::prelude::*;
    use std::path::Path;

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
            // pairs of columns (2, 0) and (1, 2) of a three-column table.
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
                for (ca, cb) in [(2, 0), (1, 2)] {
                    let pair = t.pair(ca, cb);
                    let near = xs.iter().flat_map(|&x| [x.next_down(), x, x.next_up()]);
                    let special =
                        [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -1e300, 1e300, -0.0];
                    for q in queries.iter().copied().chain(near).chain(special) {
                        let (a, b) = pair.eval(q);
                        let bits = |v: f64| if v.is_nan() { u64::MAX } else { v.to_bits() };
                        prop_assert_eq!(bits(a), bits(t.eval(ca, q)), "{:?} at {}", ext, q);
                        prop_assert_eq!(bits(b), bits(t.eval(cb, q)), "{:?} at {}", ext, q);
                    }
                }
            }
        }
    }
}
