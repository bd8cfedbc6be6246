//! Square matrices in input files: either the diagonal (`[a, b, c]`) or every row
//! (`[[a, b, c], [d, e, f], [g, h, i]]`).

use nalgebra::SMatrix;
use serde::Deserialize;
use serde::de::{self, Deserializer, SeqAccess, Visitor};
use std::fmt;

/// An N×N matrix read from TOML as N numbers (a diagonal matrix) or N rows of N numbers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SquareMatrix<const N: usize>(pub SMatrix<f64, N, N>);

impl<const N: usize> Default for SquareMatrix<N> {
    fn default() -> Self {
        Self(SMatrix::zeros())
    }
}

#[derive(Deserialize)]
#[serde(untagged)]
enum Item {
    Number(f64),
    Row(Vec<f64>),
}

impl<'de, const N: usize> Deserialize<'de> for SquareMatrix<N> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V<const N: usize>;
        impl<'de, const N: usize> Visitor<'de> for V<N> {
            type Value = SquareMatrix<N>;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(f, "{N} numbers (the diagonal) or {N} rows of {N} numbers")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
                let mut items = Vec::with_capacity(N);
                while let Some(item) = seq.next_element::<Item>()? {
                    items.push(item);
                }
                if items.len() != N {
                    return Err(de::Error::custom(format!(
                        "expected {N} numbers (the diagonal) or {N} rows of {N} numbers, got {} items",
                        items.len()
                    )));
                }
                let mut m = SMatrix::<f64, N, N>::zeros();
                for (i, item) in items.into_iter().enumerate() {
                    match item {
                        Item::Number(x) => m[(i, i)] = x,
                        Item::Row(r) if r.len() == N => {
                            for (j, x) in r.into_iter().enumerate() {
                                m[(i, j)] = x;
                            }
                        }
                        Item::Row(r) => {
                            return Err(de::Error::custom(format!(
                                "row {i} has {} numbers, expected {N}",
                                r.len()
                            )));
                        }
                    }
                }
                Ok(SquareMatrix(m))
            }
        }
        d.deserialize_seq(V::<N>)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Deserialize)]
    struct T {
        m: SquareMatrix<3>,
    }

    #[test]
    fn diagonal_and_full_forms() {
        let t: T = toml::from_str("m = [1, 2, 3]").unwrap();
        assert_eq!(
            t.m.0,
            SMatrix::<f64, 3, 3>::from_diagonal(&[1.0, 2.0, 3.0].into())
        );
        let t: T = toml::from_str("m = [[1, 0, 0], [0, 2, 5], [0, 5, 3]]").unwrap();
        assert_eq!(t.m.0[(1, 2)], 5.0);
    }

    #[test]
    fn wrong_sizes_are_explained() {
        let e = toml::from_str::<T>("m = [1, 2]").err().unwrap().to_string();
        assert!(
            e.contains("expected 3 numbers (the diagonal) or 3 rows of 3 numbers, got 2"),
            "{e}"
        );
        let e = toml::from_str::<T>("m = [[1, 2, 3], [1, 2], [1, 2, 3]]")
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("row 1 has 2 numbers"), "{e}");
    }
}
