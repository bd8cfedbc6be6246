//! Coefficients of an axisymmetric hull with fins from its geometry, by the semi-empirical
//! methods of the AUV literature (Prestero 2001, ch. 4, and the sources it draws on): the
//! profile (`profile.rs`), Lamb's factors of the spheroid (`lamb.rs`) and the added mass
//! (`added_mass.rs`).

mod added_mass;
mod lamb;
mod profile;

pub use added_mass::{AddedMassDerivatives, added_mass};
pub use lamb::KFactors;
pub use profile::{Myring, Profile};

/// The plane a pair of fins lies in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FinPlane {
    /// Above and below the hull (rudders): a side force, along body y.
    Vertical,
    /// Port and starboard (stern planes, flaps): a vertical force, along body z.
    Horizontal,
}

/// Two equal fins on opposite sides of the hull, each of planform area `area_m2` and span
/// `span_m` (root, at the hull, to tip), with its post (hinge and centre of pressure) at body
/// x `x_m`. Its root chord, `area_m2 / span_m` (a rectangular planform), is taken centred on
/// the post.
#[derive(Debug, Clone, PartialEq)]
pub struct FinPair {
    /// The control surface the pair is (its deflection's name in the derivative terms).
    pub name: String,
    /// The plane it lies in.
    pub plane: FinPlane,
    /// Planform area of one fin, m².
    pub area_m2: f64,
    /// Span of one fin, m.
    pub span_m: f64,
    /// Body x of the post, m.
    pub x_m: f64,
}

impl FinPair {
    /// Mean chord, m.
    pub fn chord_m(&self) -> f64 {
        self.area_m2 / self.span_m
    }

    /// Body x of the root chord's aft and fore ends, m.
    pub fn root_x_m(&self) -> (f64, f64) {
        let half = 0.5 * self.chord_m();
        (self.x_m - half, self.x_m + half)
    }
}

#[cfg(test)]
mod tests;
