//! Least-squares fit of linear and quadratic damping coefficients, per force component, motion
//! axis and sign of the motion, with goodness-of-fit statistics.

use super::error::{EstimateError, FitProblem};
use super::table::{Axis, CfdRow, CfdTable, FORCE_LETTERS};
use crate::hydro::Damping;
use nalgebra::{DMatrix, Matrix6, SVD};
use std::fmt::{self, Write as _};
use std::path::{Path, PathBuf};

/// Which coefficients of `F_i = -(L ν_j + Q ν_j|ν_j|)` are fitted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FitModel {
    /// Both L and Q (needs, per axis and sign, runs at two or more different speeds).
    #[default]
    LinearAndQuadratic,
    /// L only; Q = 0 (`--linear-only`).
    LinearOnly,
    /// Q only; L = 0 (`--quadratic-only`).
    QuadraticOnly,
}

impl FitModel {
    fn fits_linear(self) -> bool {
        self != FitModel::QuadraticOnly
    }

    fn fits_quadratic(self) -> bool {
        self != FitModel::LinearOnly
    }

    fn describe(self) -> &'static str {
        match self {
            FitModel::LinearAndQuadratic => "L and Q",
            FitModel::LinearOnly => "L only (Q = 0)",
            FitModel::QuadraticOnly => "Q only (L = 0)",
        }
    }

    pub(super) fn unknowns(self) -> &'static str {
        match self {
            FitModel::LinearAndQuadratic => "L and Q",
            FitModel::LinearOnly => "L",
            FitModel::QuadraticOnly => "Q",
        }
    }
}

/// Options of [`DampingFit::fit`]. The default fits L and Q for every force component.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct FitOptions {
    /// Which coefficients to fit.
    pub model: FitModel,
    /// Fit only the diagonal terms i = j (X_u, Y_v, …, N_r); cross-coupling terms are zero.
    pub diagonal: bool,
}

/// The sign of ν_j a coefficient set applies to. Rows with ν_j = 0 enter both fits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Sign {
    /// ν_j > 0 (the set [`Damping`] uses for ν_j ≥ 0).
    Positive,
    /// ν_j < 0.
    Negative,
}

impl Sign {
    /// Both signs, positive first.
    pub const BOTH: [Sign; 2] = [Sign::Positive, Sign::Negative];

    /// Whether a row at velocity `v` enters this sign's fit (zero enters both).
    fn includes(self, v: f64) -> bool {
        match self {
            Sign::Positive => v >= 0.0,
            Sign::Negative => v <= 0.0,
        }
    }

    /// `+` or `-`.
    pub fn symbol(self) -> &'static str {
        match self {
            Sign::Positive => "+",
            Sign::Negative => "-",
        }
    }

    pub(super) fn relation(self) -> &'static str {
        match self {
            Sign::Positive => ">",
            Sign::Negative => "<",
        }
    }

    pub(super) fn word(self) -> &'static str {
        match self {
            Sign::Positive => "positive",
            Sign::Negative => "negative",
        }
    }
}

impl fmt::Display for Sign {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.symbol())
    }
}

/// The coefficient of determination of one term.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RSquared {
    /// `R² = 1 − SS_res / SS_tot` with the **uncentered** total sum of squares
    /// `SS_tot = Σ F_i²`: the model has no intercept (no force at rest), so the natural
    /// reference is the zero model, not the mean. 1 is a perfect fit; it can be negative only
    /// if the fit is worse than F = 0, which least squares never is.
    Value(f64),
    /// The force component is identically zero in every row of the fit; L = Q = 0 reproduce it
    /// exactly.
    ZeroForce,
}

impl fmt::Display for RSquared {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RSquared::Value(r2) => write!(f, "{r2:.6}"),
            RSquared::ZeroForce => f.write_str("exact (zero force)"),
        }
    }
}

/// The fit of one term: force component i, motion axis j, one sign of ν_j.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TermFit {
    /// Force component i: 0..3 are X, Y, Z (N), 3..6 are K, M, N (N·m).
    pub force: usize,
    /// Motion axis j.
    pub axis: Axis,
    /// The sign of ν_j.
    pub sign: Sign,
    /// L_ij, SI (N or N·m per m/s or rad/s). Zero when not fitted.
    pub linear: f64,
    /// Q_ij, SI (N or N·m per (m/s)² or (rad/s)²). Zero when not fitted.
    pub quadratic: f64,
    /// Uncentered R².
    pub r_squared: RSquared,
    /// Root mean square of the residuals `F_i + L ν_j + Q ν_j|ν_j|` over the rows of the fit,
    /// N or N·m.
    pub rms_residual: f64,
    /// Number of rows in the fit (including rows at ν_j = 0).
    pub points: usize,
    /// Largest |ν_j| among those rows, m/s or rad/s.
    pub max_abs_velocity: f64,
}

impl TermFit {
    /// The SNAME name of the term, force letter and motion symbol: `X_u`, `N_v`, ….
    pub fn name(&self) -> String {
        format!("{}_{}", FORCE_LETTERS[self.force], self.axis.symbol())
    }

    /// Whether this is a diagonal term (i = j).
    pub fn is_diagonal(&self) -> bool {
        self.force == self.axis.index()
    }
}

/// Damping coefficients fitted to a CFD table, with the statistics of every term.
///
/// For each motion axis j present in the table, each sign s of ν_j and each force component i,
/// the fit solves
///
/// ```text
/// min over (L, Q) of  Σ_rows (F_i + L ν_j + Q ν_j |ν_j|)²
/// ```
///
/// over the rows with `axis = j` and ν_j of sign s or zero, that is F_i = −(L ν_j + Q ν_j|ν_j|)
/// in the least-squares sense (the measured force is the negative of Fossen's D(ν)ν). The
/// regressor columns are scaled to unit norm and the problem is solved by singular value
/// decomposition, which avoids squaring the condition number as the normal equations would.
/// The coefficients become column j of L and Q for that sign in [`Damping`]; columns of axes
/// without rows are zero.
#[derive(Debug, Clone, PartialEq)]
pub struct DampingFit {
    source: PathBuf,
    options: FitOptions,
    rows: usize,
    linear: [Matrix6<f64>; 2],
    quadratic: [Matrix6<f64>; 2],
    terms: Vec<TermFit>,
    axes_without_data: Vec<Axis>,
}

/// Below this ratio of smallest to largest singular value of the column-scaled regressor
/// matrix [ν, ν|ν|], L and Q are treated as not separable: the fitted pair would be dominated
/// by rounding (in double precision a ratio of 1e-10 already loses ten of the sixteen digits).
const MIN_SINGULAR_RATIO: f64 = 1e-10;

fn sign_index(sign: Sign) -> usize {
    match sign {
        Sign::Positive => 0,
        Sign::Negative => 1,
    }
}

impl DampingFit {
    /// Fits the table. Errors ([`EstimateError::Fit`], naming the table) when an axis that has
    /// rows has fewer than 2 rows with nonzero velocity of some sign, when L and Q are not
    /// separable for an axis and sign (every run at the same |ν_j|), or when the numbers are too
    /// large to square in double precision.
    pub fn fit(table: &CfdTable, options: &FitOptions) -> Result<Self, EstimateError> {
        let path = table.path();
        let mut linear = [Matrix6::zeros(); 2];
        let mut quadratic = [Matrix6::zeros(); 2];
        let mut terms = Vec::new();
        let mut axes_without_data = Vec::new();
        for axis in Axis::ALL {
            let rows: Vec<&CfdRow> = table.rows().iter().filter(|r| r.axis == axis).collect();
            if rows.is_empty() {
                axes_without_data.push(axis);
                continue;
            }
            for sign in Sign::BOTH {
                let set: Vec<&CfdRow> = rows
                    .iter()
                    .copied()
                    .filter(|r| sign.includes(r.velocity))
                    .collect();
                let fitted = fit_axis_sign(path, axis, sign, &set, options)?;
                let s = sign_index(sign);
                for t in fitted {
                    linear[s][(t.force, axis.index())] = t.linear;
                    quadratic[s][(t.force, axis.index())] = t.quadratic;
                    terms.push(t);
                }
            }
        }
        Ok(Self {
            source: path.to_path_buf(),
            options: *options,
            rows: table.rows().len(),
            linear,
            quadratic,
            terms,
            axes_without_data,
        })
    }

    /// The table the coefficients were fitted to.
    pub fn source(&self) -> &Path {
        &self.source
    }

    /// The options used.
    pub fn options(&self) -> &FitOptions {
        &self.options
    }

    /// Linear coefficients L for one sign of ν_j (column j from the runs along axis j), SI.
    pub fn linear(&self, sign: Sign) -> &Matrix6<f64> {
        &self.linear[sign_index(sign)]
    }

    /// Quadratic coefficients Q for one sign of ν_j, SI.
    pub fn quadratic(&self, sign: Sign) -> &Matrix6<f64> {
        &self.quadratic[sign_index(sign)]
    }

    /// Every fitted term, ordered by axis j, then sign (+ first), then force component i.
    pub fn terms(&self) -> &[TermFit] {
        &self.terms
    }

    /// The term for force `force` (0..6), axis and sign, if it was fitted.
    pub fn term(&self, force: usize, axis: Axis, sign: Sign) -> Option<&TermFit> {
        self.terms
            .iter()
            .find(|t| t.force == force && t.axis == axis && t.sign == sign)
    }

    /// Axes with no rows in the table: their columns of L and Q are zero.
    pub fn axes_without_data(&self) -> &[Axis] {
        &self.axes_without_data
    }

    /// The runtime damping term D(ν) with these coefficients (the positive set is used for
    /// ν_j ≥ 0, as [`Damping`] does).
    pub fn damping(&self) -> Damping {
        Damping::asymmetric(
            self.linear[0],
            self.quadratic[0],
            self.linear[1],
            self.quadratic[1],
        )
    }

    /// A `[damping]` section that `vehicle.toml` accepts, with a comment header naming the
    /// table and the options. Numbers are written in Rust's shortest round-trip form, so
    /// parsing the section gives back exactly these matrices.
    pub fn to_toml(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "# Fitted by `acutus estimate damping` from {}",
            comment_safe(&self.source.display().to_string())
        );
        let _ = writeln!(
            s,
            "# model: F_i = -(L_ij nu_j + Q_ij nu_j |nu_j|) per sign of nu_j, least squares over {} CFD rows",
            self.rows
        );
        let _ = writeln!(
            s,
            "# fitted: {}, {}",
            self.options.model.describe(),
            if self.options.diagonal {
                "diagonal terms only (cross-coupling set to zero)"
            } else {
                "every force component (cross-coupling included)"
            }
        );
        if !self.axes_without_data.is_empty() {
            let _ = writeln!(
                s,
                "# no CFD rows for axes {}: their columns are zero",
                join_axes(&self.axes_without_data)
            );
        }
        if let Some(worst) = self.worst_term() {
            let _ = writeln!(
                s,
                "# lowest R^2: {} ({}) = {}",
                worst.name(),
                worst.sign,
                worst.r_squared
            );
        }
        s.push_str("[damping]\n");
        for (key, m) in [
            ("linear_si", &self.linear[0]),
            ("quadratic_si", &self.quadratic[0]),
            ("linear_negative_si", &self.linear[1]),
            ("quadratic_negative_si", &self.quadratic[1]),
        ] {
            let _ = writeln!(s, "{key} = [");
            for i in 0..6 {
                let row: Vec<String> = (0..6).map(|j| exact(m[(i, j)])).collect();
                let _ = writeln!(s, "    [{}],", row.join(", "));
            }
            s.push_str("]\n");
        }
        s
    }

    fn worst_term(&self) -> Option<&TermFit> {
        self.terms
            .iter()
            .filter_map(|t| match t.r_squared {
                RSquared::Value(r) => Some((r, t)),
                RSquared::ZeroForce => None,
            })
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, t)| t)
    }

    /// A human-readable report: one line per term with the SNAME name, sign, L, Q, R², RMS
    /// residual and number of rows, then notes (axes without data, terms that would add energy
    /// over the measured speed range).
    pub fn report(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "damping fit of {} ({} rows)",
            self.source.display(),
            self.rows
        );
        let _ = writeln!(
            s,
            "model: F_i = -(L nu_j + Q nu_j|nu_j|) for each sign of nu_j; fitted {}, {}",
            self.options.model.describe(),
            if self.options.diagonal {
                "diagonal terms only"
            } else {
                "all force components"
            }
        );
        let _ = writeln!(
            s,
            "units: SI; L in N (X, Y, Z) or N m (K, M, N) per m/s or rad/s, Q per (m/s)^2 or (rad/s)^2; RMS in N or N m"
        );
        let _ = writeln!(
            s,
            "R^2 = 1 - SS_res / sum F^2 (uncentered: the model has no intercept); rows at nu_j = 0 enter both signs"
        );
        for a in &self.axes_without_data {
            let _ = writeln!(
                s,
                "axis {a}: no rows in the table; columns {a} of L and Q are zero"
            );
        }
        let _ = writeln!(s);
        let _ = writeln!(
            s,
            "{:<5} {:>4} {:>15} {:>15} {:>18} {:>12} {:>5}",
            "term", "sign", "L", "Q", "R^2", "RMS", "n"
        );
        let model = self.options.model;
        for t in &self.terms {
            let l = if model.fits_linear() {
                format!("{:.6e}", t.linear)
            } else {
                "-".into()
            };
            let q = if model.fits_quadratic() {
                format!("{:.6e}", t.quadratic)
            } else {
                "-".into()
            };
            let _ = writeln!(
                s,
                "{:<5} {:>4} {:>15} {:>15} {:>18} {:>12.4e} {:>5}",
                t.name(),
                t.sign.symbol(),
                l,
                q,
                t.r_squared.to_string(),
                t.rms_residual,
                t.points
            );
        }
        for t in self.terms.iter().filter(|t| t.is_diagonal()) {
            // D_jj(ν) = L + Q|ν_j| is linear in |ν_j|: negative somewhere on (0, max] iff
            // negative at one end.
            let at_max = t.linear + t.quadratic * t.max_abs_velocity;
            if t.linear < 0.0 || at_max < 0.0 {
                let _ = writeln!(
                    s,
                    "note: {} ({}): L + Q|{}| < 0 for part of 0 < |{}| <= {} {}: the fitted force adds energy there",
                    t.name(),
                    t.sign,
                    t.axis,
                    t.axis,
                    t.max_abs_velocity,
                    t.axis.unit()
                );
            }
        }
        s
    }
}

/// Fits every force component for one axis and sign.
fn fit_axis_sign(
    path: &Path,
    axis: Axis,
    sign: Sign,
    set: &[&CfdRow],
    options: &FitOptions,
) -> Result<Vec<TermFit>, EstimateError> {
    let err = |problem: FitProblem| EstimateError::Fit {
        path: path.to_path_buf(),
        axis,
        sign,
        problem,
    };
    let model = options.model;
    let moving: Vec<f64> = set
        .iter()
        .map(|r| r.velocity)
        .filter(|&v| v != 0.0)
        .collect();
    if moving.len() < 2 {
        return Err(err(FitProblem::TooFewRows {
            moving: moving.len(),
            model,
        }));
    }
    if model == FitModel::LinearAndQuadratic {
        let first = moving[0].abs();
        if moving.iter().all(|v| v.abs() == first) {
            return Err(err(FitProblem::EqualSpeeds { speed: first }));
        }
    }

    let mut regressors: Vec<fn(f64) -> f64> = Vec::with_capacity(2);
    if model.fits_linear() {
        regressors.push(|v| v);
    }
    if model.fits_quadratic() {
        regressors.push(|v| v * v.abs());
    }
    let n = set.len();
    let k = regressors.len();
    let mut x = DMatrix::<f64>::from_fn(n, k, |r, c| regressors[c](set[r].velocity));
    let too_large = || err(FitProblem::OutOfRange);
    let mut scale = Vec::with_capacity(k);
    for c in 0..k {
        let norm = x.column(c).norm();
        if !(norm.is_finite() && norm > 0.0) {
            return Err(too_large());
        }
        x.column_mut(c).unscale_mut(norm);
        scale.push(norm);
    }
    // The iteration cap only guards against non-convergence, which finite, normalised input
    // does not produce.
    let svd = SVD::try_new(x.clone(), true, true, f64::EPSILON, 10_000).ok_or_else(too_large)?;
    let sv = &svd.singular_values;
    if sv.min() <= MIN_SINGULAR_RATIO * sv.max() {
        return Err(err(FitProblem::NearlyEqualSpeeds {
            ratio: sv.min() / sv.max(),
        }));
    }

    let forces: Vec<usize> = if options.diagonal {
        vec![axis.index()]
    } else {
        (0..6).collect()
    };
    // Right-hand side −F_i: the model is −F = D(ν)ν.
    let y = DMatrix::<f64>::from_fn(n, forces.len(), |r, c| -set[r].wrench[forces[c]]);
    let solve = |rhs: &DMatrix<f64>| {
        svd.solve(rhs, 0.0)
            .map_err(|e| err(FitProblem::Solve(e.to_string())))
    };
    let mut beta = solve(&y)?;
    // One step of iterative refinement removes most of the SVD's rounding, so exact data give
    // coefficients within an ulp or two of the source values.
    beta += solve(&(&y - &x * &beta))?;
    let residual = &y - &x * &beta;
    let max_abs_velocity = set.iter().map(|r| r.velocity.abs()).fold(0.0, f64::max);

    let mut out = Vec::with_capacity(forces.len());
    for (c, &i) in forces.iter().enumerate() {
        let ss_tot: f64 = y.column(c).norm_squared();
        let mut coef = [0.0; 2];
        let (r_squared, rms_residual) = if ss_tot == 0.0 {
            (RSquared::ZeroForce, 0.0)
        } else {
            let ss_res = residual.column(c).norm_squared();
            if !(ss_tot.is_finite() && ss_res.is_finite()) {
                return Err(too_large());
            }
            for (m, s) in scale.iter().enumerate() {
                coef[m] = beta[(m, c)] / s;
            }
            (
                RSquared::Value(1.0 - ss_res / ss_tot),
                (ss_res / n as f64).sqrt(),
            )
        };
        let (linear, quadratic) = match model {
            FitModel::LinearAndQuadratic => (coef[0], coef[1]),
            FitModel::LinearOnly => (coef[0], 0.0),
            FitModel::QuadraticOnly => (0.0, coef[0]),
        };
        if !(linear.is_finite() && quadratic.is_finite()) {
            return Err(too_large());
        }
        out.push(TermFit {
            force: i,
            axis,
            sign,
            // Adding 0.0 turns −0.0 into 0.0, so the TOML shows no "-0.0".
            linear: linear + 0.0,
            quadratic: quadratic + 0.0,
            r_squared,
            rms_residual,
            points: n,
            max_abs_velocity,
        });
    }
    Ok(out)
}

/// Shortest representation that parses back to the same f64 (Rust's `{:?}`), valid TOML.
fn exact(x: f64) -> String {
    format!("{x:?}")
}

fn comment_safe(s: &str) -> String {
    s.chars()
        .map(|c| if c.is_control() { '?' } else { c })
        .collect()
}

fn join_axes(axes: &[Axis]) -> String {
    axes.iter()
        .map(|a| a.symbol())
        .collect::<Vec<_>>()
        .join(", ")
}
