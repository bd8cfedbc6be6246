//! Fixed-size arrays of the input files, read at exactly their size: `cg_m = [0.1, 0.2, 0.3,
//! 99]` is an error naming the size expected and the size given, never a vector truncated to
//! its first three numbers. Used through `#[serde(deserialize_with = "...")]` on the config
//! structs' fixed-size fields; the TOML parser adds the file's line and the key.

use serde::de::{Deserialize, Deserializer, Error, SeqAccess, Visitor};
use std::fmt;

/// N numbers, no more and no fewer.
struct Exact<const N: usize>([f64; N]);

impl<'de, const N: usize> Deserialize<'de> for Exact<N> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Numbers<const N: usize>;

        impl<'de, const N: usize> Visitor<'de> for Numbers<N> {
            type Value = Exact<N>;

            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(f, "an array of exactly {N} numbers")
            }

            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Exact<N>, A::Error> {
                let mut out = [0.0; N];
                let mut given = 0usize;
                while let Some(x) = seq.next_element::<f64>()? {
                    if given < N {
                        out[given] = x;
                    }
                    given += 1;
                }
                if given != N {
                    return Err(A::Error::invalid_length(given, &self));
                }
                Ok(Exact(out))
            }
        }

        d.deserialize_seq(Numbers::<N>)
    }
}

/// `[f64; N]` at exactly its size.
pub(crate) fn array<'de, D: Deserializer<'de>, const N: usize>(d: D) -> Result<[f64; N], D::Error> {
    Exact::<N>::deserialize(d).map(|e| e.0)
}

/// `Option<[f64; N]>` at exactly its size when given (pair with `#[serde(default)]`).
pub(crate) fn option<'de, D: Deserializer<'de>, const N: usize>(
    d: D,
) -> Result<Option<[f64; N]>, D::Error> {
    Option::<Exact<N>>::deserialize(d).map(|o| o.map(|e| e.0))
}

/// `Vec<[f64; N]>`, each entry at exactly its size.
pub(crate) fn rows<'de, D: Deserializer<'de>, const N: usize>(
    d: D,
) -> Result<Vec<[f64; N]>, D::Error> {
    Vec::<Exact<N>>::deserialize(d).map(|v| v.into_iter().map(|e| e.0).collect())
}

/// `Option<Vec<[f64; N]>>`, each entry at exactly its size when given (pair with
/// `#[serde(default)]`).
pub(crate) fn option_rows<'de, D: Deserializer<'de>, const N: usize>(
    d: D,
) -> Result<Option<Vec<[f64; N]>>, D::Error> {
    Option::<Vec<Exact<N>>>::deserialize(d).map(|o| o.map(|v| v.into_iter().map(|e| e.0).collect()))
}

#[cfg(test)]
mod tests {
    use serde::Deserialize;

    #[derive(Debug, Deserialize)]
    struct Probe {
        #[serde(deserialize_with = "super::array")]
        v: [f64; 3],
        #[serde(default, deserialize_with = "super::option")]
        w: Option<[f64; 2]>,
        #[serde(default, deserialize_with = "super::option_rows")]
        points: Option<Vec<[f64; 2]>>,
    }

    fn parse(text: &str) -> Result<Probe, String> {
        toml::from_str(text).map_err(|e| e.to_string())
    }

    #[test]
    fn exactly_the_size_is_read() {
        let p = parse("v = [1, 2.5, 3]\nw = [-1, 1]\npoints = [[0, 1], [2, 3]]").unwrap();
        assert_eq!(p.v, [1.0, 2.5, 3.0]);
        assert_eq!(p.w, Some([-1.0, 1.0]));
        assert_eq!(p.points, Some(vec![[0.0, 1.0], [2.0, 3.0]]));
        let p = parse("v = [0, 0, 0]").unwrap();
        assert_eq!((p.w, p.points), (None, None));
    }

    #[test]
    fn longer_and_shorter_arrays_name_both_sizes() {
        for (text, given) in [
            ("v = [0.1, 0.2, 0.3, 99, 98]", "5"),
            ("v = [0.1, 0.2]", "2"),
            ("v = [0, 0, 0]\nw = [-35, 0, 35]", "3"),
            ("v = [0, 0, 0]\npoints = [[0, 1], [2, 3, 4]]", "3"),
        ] {
            let e = parse(text).unwrap_err();
            assert!(e.contains(&format!("invalid length {given}")), "{e}");
            assert!(e.contains("an array of exactly"), "{e}");
        }
    }
}
