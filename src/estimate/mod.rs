//! Estimation of model parameters from data: damping coefficients from CFD tables.
//!
//! `acutus estimate damping CFD.csv [-o damping.toml]` and the `cfd_table` key of a vehicle's
//! `[damping]` section both go through [`fit_file`].
//!
//! # The CFD table
//!
//! A CSV file (also described in `docs/cfd-table.md`) with exactly this header:
//!
//! ```text
//! axis,velocity,x_n,y_n,z_n,k_n_m,m_n_m,n_n_m
//! ```
//!
//! - One row per CFD run. `axis` is the single body-frame velocity component imposed in that
//!   run, one of `u v w p q r` (all other components of ν are zero); `velocity` is its value,
//!   m/s for u, v, w and rad/s for p, q, r.
//! - `x_n, y_n, z_n` (N) and `k_n_m, m_n_m, n_n_m` (N·m) are the hydrodynamic force and
//!   moment measured **on** the body, in the body frame {b} (FRD: x forward, y starboard,
//!   z down), about the body origin of the vehicle file. A body towed forward (u > 0) feels
//!   X < 0.
//! - Lines whose first non-blank character is `#` are comments: use them for provenance (solver, mesh, fluid,
//!   reference point). Blank lines are ignored; spaces around fields are trimmed.
//! - Every number must be finite. Any other header is rejected with a message giving the
//!   expected one; errors name the file, the line (counting the header and comment lines, from
//!   1), the column and the value.
//!
//! # The model and the fit
//!
//! For each motion axis j present in the table, each sign of ν_j and each force component i,
//! the coefficients of
//!
//! ```text
//! F_i = −(L_ij ν_j + Q_ij ν_j |ν_j|)        (i.e. F = −D(ν)ν,  D_ij(ν) = L_ij + Q_ij |ν_j|)
//! ```
//!
//! are found by linear least squares over the rows with `axis = j` and ν_j of that sign; rows
//! at ν_j = 0 enter both signs' fits. This is exactly the form of [`crate::hydro::Damping`]:
//! the positive set applies for ν_j ≥ 0, the negative for ν_j < 0, and a diagonal term i = j
//! is Fossen's X_u + X_{u|u|}|u| (2021, eqs. 6.62-6.66) while i ≠ j are cross-coupling terms
//! (a heave force from surge, a yaw moment from sway). Units: L in N·s/m, N·s or N·m·s, Q in
//! N·s²/m², N·s²/rad or N·m·s²/rad², by block.
//!
//! Statistics per term: the uncentered coefficient of determination
//! `R² = 1 − Σ r² / Σ F_i²` (the model has no intercept, so the reference model is F = 0,
//! not the mean force; a centered R² would be meaningless for a force that is, say, always
//! negative), the RMS residual (N or N·m) and the number of rows. A force that is zero in
//! every row gives L = Q = 0 and "exact (zero force)".
//!
//! Errors ([`EstimateError::Fit`], with a [`FitProblem`]): an axis that has rows but fewer than
//! 2 with nonzero velocity of one sign; all runs of an axis and sign at the same |ν_j| (then ν_j
//! and ν_j|ν_j| are proportional and L, Q cannot be separated; fit one of them with
//! [`FitModel::LinearOnly`] or [`FitModel::QuadraticOnly`]). An axis with no rows at all is
//! not an error: its columns are zero and [`DampingFit::axes_without_data`] lists it. A table
//! that cannot be read or parsed is [`EstimateError::Io`] or [`EstimateError::Table`]. This
//! module uses the hydrodynamic [`Damping`](crate::hydro::Damping) it fits and nothing of the
//! config layer, which wraps these errors when a vehicle file names a CFD table.
//!
//! # Example
//! ```
//! use acutus::estimate::{CfdTable, DampingFit, FitOptions, Sign};
//! use approx::assert_relative_eq;
//! use std::path::Path;
//! // Surge runs of a hull with X = -(2 u + 3 u|u|), both directions.
//! let csv = "# synthetic\naxis,velocity,x_n,y_n,z_n,k_n_m,m_n_m,n_n_m\n\
//!            u,0.5,-1.75,0,0,0,0,0\nu,1,-5,0,0,0,0,0\nu,2,-16,0,0,0,0,0\n\
//!            u,-0.5,1.75,0,0,0,0,0\nu,-1,5,0,0,0,0,0\n";
//! let table = CfdTable::from_reader(Path::new("surge.csv"), csv.as_bytes())?;
//! let fit = DampingFit::fit(&table, &FitOptions::default())?;
//! assert_relative_eq!(fit.linear(Sign::Positive)[(0, 0)], 2.0, max_relative = 1e-12);
//! assert_relative_eq!(fit.quadratic(Sign::Negative)[(0, 0)], 3.0, max_relative = 1e-12);
//! assert!(fit.to_toml().contains("[damping]"));
//! # Ok::<(), acutus::estimate::EstimateError>(())
//! ```

mod error;
mod fit;
pub mod hull;
mod table;

pub(crate) use error::Line;
pub use error::{EstimateError, FitProblem};
pub use fit::{DampingFit, FitModel, FitOptions, RSquared, Sign, TermFit};
pub(crate) use table::content_lines;
pub use table::{Axis, CFD_HEADER, CfdRow, CfdTable, FORCE_LETTERS, MAX_TABLE_BYTES};

use std::path::Path;

/// Reads a CFD table and fits it: [`CfdTable::load`] then [`DampingFit::fit`].
pub fn fit_file(path: &Path, options: &FitOptions) -> Result<DampingFit, EstimateError> {
    let table = CfdTable::load(path)?;
    DampingFit::fit(&table, options)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hydro::Damping;
    use approx::assert_relative_eq;
    use nalgebra::{Matrix6, Vector6};
    use std::io::Write;

    /// Speeds at which the synthetic CFD runs are made, per sign (m/s or rad/s).
    const SPEEDS: [f64; 6] = [0.1, 0.25, 0.5, 1.0, 1.5, 2.5];

    fn csv_header() -> String {
        format!("# synthesized in a test\n{}\n", CFD_HEADER.join(","))
    }

    /// One CFD row per axis and speed (both signs, plus a run at rest per axis), the force on
    /// the body being −D(ν)ν, plus a fresh `noise()` added to every force value.
    fn synthesize(d: &Damping, axes: &[Axis], noise: impl FnMut() -> f64) -> String {
        synthesize_at(&SPEEDS, d, axes, noise)
    }

    /// [`synthesize`] at the given speeds (each used with both signs).
    fn synthesize_at(
        speeds_per_sign: &[f64],
        d: &Damping,
        axes: &[Axis],
        noise: impl FnMut() -> f64,
    ) -> String {
        crate::fixtures::synthetic_cfd_table(d, axes, speeds_per_sign, noise)
    }

    fn write_temp(text: &str) -> tempfile::NamedTempFile {
        let mut f = tempfile::Builder::new().suffix(".csv").tempfile().unwrap();
        f.write_all(text.as_bytes()).unwrap();
        f.flush().unwrap();
        f
    }

    fn fit_text(text: &str, options: &FitOptions) -> Result<DampingFit, EstimateError> {
        let f = write_temp(text);
        fit_file(f.path(), options)
    }

    use crate::fixtures::coupled_damping as coupled;

    // Exact data: the only error is rounding in the synthesized forces and the SVD, ~1e-15
    // relative to the largest coefficient in a column; 1e-10 leaves a wide margin.
    const EXACT: f64 = 1e-10;

    #[test]
    fn recovers_known_coupled_coefficients_exactly() {
        let (l, q) = coupled();
        let d = Damping::new(l, q);
        let fit = fit_text(&synthesize(&d, &Axis::ALL, || 0.0), &FitOptions::default()).unwrap();
        for sign in Sign::BOTH {
            assert_relative_eq!(*fit.linear(sign), l, epsilon = EXACT);
            assert_relative_eq!(*fit.quadratic(sign), q, epsilon = EXACT);
        }
        assert!(fit.axes_without_data().is_empty());
        assert_eq!(fit.terms().len(), 6 * 2 * 6);
        let z_u = fit.term(2, Axis::U, Sign::Positive).unwrap();
        assert_eq!(z_u.name(), "Z_u");
        assert_eq!(z_u.points, 1 + SPEEDS.len());
        match z_u.r_squared {
            RSquared::Value(r2) => assert_relative_eq!(r2, 1.0, epsilon = 1e-12),
            RSquared::ZeroForce => panic!("Z_u has data"),
        }
        assert!(z_u.rms_residual < 1e-12);
        // Y from surge is zero in every row.
        let y_u = fit.term(1, Axis::U, Sign::Negative).unwrap();
        assert_eq!(y_u.r_squared, RSquared::ZeroForce);
        assert_eq!(
            (y_u.linear, y_u.quadratic, y_u.rms_residual),
            (0.0, 0.0, 0.0)
        );
        // The runtime damping reproduces the source wrench.
        let nu = Vector6::new(0.7, -0.3, 0.2, 0.0, 0.1, -0.4);
        assert_relative_eq!(fit.damping().wrench(&nu), d.wrench(&nu), epsilon = 1e-9);
        let report = fit.report();
        assert!(report.contains("exact (zero force)"), "{report}");
        assert!(report.contains("Z_u"), "{report}");
    }

    #[test]
    fn recovers_asymmetric_coefficients_per_sign() {
        let (lp, qp) = coupled();
        let mut ln = lp * 1.5;
        let mut qn = qp * 0.5;
        ln[(2, 0)] = -0.4; // heave force from reversing differs in sign
        qn[(0, 0)] = 9.0;
        let d = Damping::asymmetric(lp, qp, ln, qn);
        let fit = fit_text(&synthesize(&d, &Axis::ALL, || 0.0), &FitOptions::default()).unwrap();
        assert_relative_eq!(*fit.linear(Sign::Positive), lp, epsilon = EXACT);
        assert_relative_eq!(*fit.quadratic(Sign::Positive), qp, epsilon = EXACT);
        assert_relative_eq!(*fit.linear(Sign::Negative), ln, epsilon = EXACT);
        assert_relative_eq!(*fit.quadratic(Sign::Negative), qn, epsilon = EXACT);
        let d_fit = fit.damping();
        assert_relative_eq!(*d_fit.negative().1, qn, epsilon = EXACT);
    }

    #[test]
    fn axes_without_rows_give_zero_columns_and_a_note() {
        let (l, q) = coupled();
        let d = Damping::new(l, q);
        let fit = fit_text(
            &synthesize(&d, &[Axis::U, Axis::R], || 0.0),
            &FitOptions::default(),
        )
        .unwrap();
        assert_eq!(
            fit.axes_without_data(),
            &[Axis::V, Axis::W, Axis::P, Axis::Q]
        );
        for j in [1, 2, 3, 4] {
            assert_eq!(fit.linear(Sign::Positive).column(j).amax(), 0.0);
            assert_eq!(fit.quadratic(Sign::Negative).column(j).amax(), 0.0);
        }
        assert_relative_eq!(fit.linear(Sign::Positive)[(2, 0)], 0.75, epsilon = EXACT);
        assert_relative_eq!(fit.quadratic(Sign::Negative)[(3, 5)], 0.2, epsilon = EXACT);
        let report = fit.report();
        assert!(
            report.contains("axis v: no rows in the table; columns v of L and Q are zero"),
            "{report}"
        );
        assert!(fit.to_toml().contains("# no CFD rows for axes v, w, p, q"));
    }

    #[test]
    fn diagonal_linear_only_and_quadratic_only_options() {
        let (l, q) = coupled();
        let diag = FitOptions {
            diagonal: true,
            ..FitOptions::default()
        };
        let fit = fit_text(&synthesize(&Damping::new(l, q), &Axis::ALL, || 0.0), &diag).unwrap();
        assert_relative_eq!(
            *fit.linear(Sign::Positive),
            Matrix6::from_diagonal(&l.diagonal()),
            epsilon = EXACT
        );
        assert_eq!(fit.terms().len(), 6 * 2);
        assert!(fit.terms().iter().all(|t| t.is_diagonal()));

        // Purely linear data fitted with L only; purely quadratic with Q only.
        let lin = FitOptions {
            model: FitModel::LinearOnly,
            ..FitOptions::default()
        };
        let d = Damping::new(l, Matrix6::zeros());
        let fit = fit_text(&synthesize(&d, &Axis::ALL, || 0.0), &lin).unwrap();
        assert_relative_eq!(*fit.linear(Sign::Negative), l, epsilon = EXACT);
        assert_eq!(*fit.quadratic(Sign::Negative), Matrix6::zeros());
        let quad = FitOptions {
            model: FitModel::QuadraticOnly,
            diagonal: false,
        };
        let d = Damping::new(Matrix6::zeros(), q);
        let fit = fit_text(&synthesize(&d, &Axis::ALL, || 0.0), &quad).unwrap();
        assert_relative_eq!(*fit.quadratic(Sign::Positive), q, epsilon = EXACT);
        assert_eq!(*fit.linear(Sign::Positive), Matrix6::zeros());
        let report = fit.report();
        assert!(report.contains("fitted Q only (L = 0)"), "{report}");
    }

    #[test]
    fn noisy_data_gives_r_squared_below_one_and_rms_near_the_noise() {
        // Deterministic uniform pseudo-noise in [-a, a) (xorshift64), standard deviation
        // a/sqrt(3) = SIGMA.
        const SIGMA: f64 = 0.05;
        let a = SIGMA * 3f64.sqrt();
        let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
        let noise = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            a * (2.0 * (state >> 11) as f64 / (1u64 << 53) as f64 - 1.0)
        };
        // 20 speeds per sign, 0.1 to 2.0: 21 rows per fit with the run at rest.
        let speeds: Vec<f64> = (1..=20).map(|k| 0.1 * k as f64).collect();
        let (l, q) = coupled();
        let fit = fit_text(
            &synthesize_at(&speeds, &Damping::new(l, q), &Axis::ALL, noise),
            &FitOptions::default(),
        )
        .unwrap();
        let x_u = fit.term(0, Axis::U, Sign::Positive).unwrap();
        let RSquared::Value(r2) = x_u.r_squared else {
            panic!("X_u has data")
        };
        assert!(r2 < 1.0 && r2 > 0.999, "R² = {r2}");
        // Each term: n = 21 rows, 2 unknowns, so E[RMS²] = SIGMA²·19/21 (RMS ≈ 0.95 SIGMA) with
        // a relative scatter of about 1/sqrt(2·19) = 16%; 0.4 to 1.6 SIGMA is ~4 standard
        // deviations, wide enough for the smallest and largest of 72 terms.
        let expected = (19.0f64 / 21.0).sqrt();
        let mut sum_sq = 0.0;
        for t in fit.terms() {
            assert!(
                t.rms_residual > 0.4 * SIGMA && t.rms_residual < 1.6 * SIGMA,
                "{}: RMS {}",
                t.name(),
                t.rms_residual
            );
            assert_eq!(t.points, 21);
            sum_sq += t.rms_residual.powi(2);
        }
        // Pooled over 72 terms the relative scatter is ~2%, so 0.1 is about five deviations.
        let pooled = (sum_sq / fit.terms().len() as f64).sqrt();
        assert!(
            (pooled / SIGMA - expected).abs() < 0.1,
            "pooled RMS {pooled}"
        );
        // Large diagonal coefficients are still recovered to a few percent.
        assert_relative_eq!(
            fit.quadratic(Sign::Positive)[(1, 1)],
            40.0,
            max_relative = 0.02
        );
    }

    #[test]
    fn report_names_terms_and_flags_energy_adding_fits() {
        // Surge with L = -1 < 0: at low speed L + Q|u| < 0, the fitted force pushes the body.
        let mut l = Matrix6::zeros();
        let mut q = Matrix6::zeros();
        l[(0, 0)] = -1.0;
        q[(0, 0)] = 3.0;
        l[(5, 1)] = 0.5;
        let fit = fit_text(
            &synthesize(&Damping::new(l, q), &[Axis::U, Axis::V], || 0.0),
            &FitOptions::default(),
        )
        .unwrap();
        let report = fit.report();
        assert!(
            report.contains("note: X_u (+): L + Q|u| < 0 for part of 0 < |u| <= 2.5 m/s"),
            "{report}"
        );
        assert!(report.contains("note: X_u (-)"), "{report}");
        assert!(!report.contains("note: Y_v"), "{report}");
        let header = report
            .lines()
            .find(|l| l.starts_with("term"))
            .expect("a header row");
        for col in ["sign", "L", "Q", "R^2", "RMS", "n"] {
            assert!(header.split_whitespace().any(|c| c == col), "{header}");
        }
        assert!(report.lines().any(|l| l.starts_with("N_v ")), "{report}");
    }

    #[test]
    fn too_few_points_are_rejected_with_axis_sign_and_count() {
        let text = format!(
            "{}u,1,-5,0,0,0,0,0\nu,2,-16,0,0,0,0,0\nu,0,0,0,0,0,0,0\nu,-1,5,0,0,0,0,0\n",
            csv_header()
        );
        let e = fit_text(&text, &FitOptions::default())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(
                "axis u, sign - (u < 0): 1 row(s) with nonzero velocity, at least 2 are needed \
                 to fit L and Q for this sign (add CFD runs at negative u)"
            ),
            "{e}"
        );
        assert!(matches!(
            fit_text(&text, &FitOptions::default()),
            Err(EstimateError::Fit {
                axis: Axis::U,
                sign: Sign::Negative,
                problem: FitProblem::TooFewRows {
                    moving: 1,
                    model: FitModel::LinearAndQuadratic
                },
                ..
            })
        ));
    }

    #[test]
    fn equal_magnitudes_cannot_separate_l_and_q() {
        let text = format!(
            "{}w,1,0,0,-5,0,0,0\nw,1,0,0,-5.1,0,0,0\nw,-0.5,0,0,1,0,0,0\nw,-1.5,0,0,9,0,0,0\n",
            csv_header()
        );
        let e = fit_text(&text, &FitOptions::default())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("axis w, sign + (w > 0): every run has |w| = 1 m/s"),
            "{e}"
        );
        assert!(e.contains("--linear-only or --quadratic-only"), "{e}");
        // Nearly equal speeds are caught by the conditioning check.
        let text = format!(
            "{}w,1,0,0,-5,0,0,0\nw,1.0000000000001,0,0,-5.1,0,0,0\nw,-0.5,0,0,1,0,0,0\nw,-1.5,0,0,9,0,0,0\n",
            csv_header()
        );
        let e = fit_text(&text, &FitOptions::default())
            .unwrap_err()
            .to_string();
        assert!(e.contains("nearly equal"), "{e}");
        // One coefficient can be fitted from equal magnitudes.
        let lin = FitOptions {
            model: FitModel::LinearOnly,
            diagonal: true,
        };
        let text = format!(
            "{}w,1,0,0,-5,0,0,0\nw,1,0,0,-5,0,0,0\nw,-1,0,0,4,0,0,0\nw,-1,0,0,4,0,0,0\n",
            csv_header()
        );
        let fit = fit_text(&text, &lin).unwrap();
        assert_eq!(fit.linear(Sign::Positive)[(2, 2)], 5.0);
        assert_eq!(fit.linear(Sign::Negative)[(2, 2)], 4.0);
    }

    #[test]
    fn huge_values_are_an_error_not_a_panic() {
        let text = format!(
            "{}u,1e200,-1,0,0,0,0,0\nu,2e200,-1,0,0,0,0,0\nu,-1,1,0,0,0,0,0\nu,-2,3,0,0,0,0,0\n",
            csv_header()
        );
        let e = fit_text(&text, &FitOptions::default())
            .unwrap_err()
            .to_string();
        assert!(e.contains("too large or too small"), "{e}");
    }

    #[test]
    fn parse_errors_carry_line_numbers_through_fit_file() {
        let text = format!("{}u,1,0,0,0,0,0,0\nu,2,0,0,nan,0,0,0\n", csv_header());
        let f = write_temp(&text);
        let e = fit_file(f.path(), &FitOptions::default()).unwrap_err();
        assert!(
            matches!(e, EstimateError::Table { line: Some(4), .. }),
            "{e}"
        );
        assert!(
            e.to_string()
                .ends_with(":4: column z_n: expected a finite number, got nan"),
            "{e}"
        );
    }
}
