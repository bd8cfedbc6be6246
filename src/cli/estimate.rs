//! `acutus estimate`: model parameters from data. `estimate damping` fits damping coefficients
//! to a CFD table (see [`crate::estimate`]); `estimate hull` estimates a hull's derivatives
//! from its geometry ([`crate::estimate::hull`]).

use super::CliError;
use crate::config::{derivatives_toml, load_geometry};
use crate::estimate::{FitModel, FitOptions, fit_file};
use crate::output::write_file;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Arguments of `acutus estimate`.
#[derive(Debug, clap::Args)]
pub struct EstimateArgs {
    /// What to estimate.
    #[command(subcommand)]
    pub what: EstimateCommand,
}

/// Subcommands of `acutus estimate`.
#[derive(Debug, clap::Subcommand)]
pub enum EstimateCommand {
    /// Fit damping coefficients F_i = -(L nu_j + Q nu_j|nu_j|), per force i, motion axis j and
    /// sign of nu_j, to a CFD table; print L, Q, R² and RMS residual per term and write a
    /// `[damping]` section for vehicle.toml.
    ///
    /// The table is a CSV with header `axis,velocity,x_n,y_n,z_n,k_n_m,m_n_m,n_n_m` (one row
    /// per CFD run; see docs/cfd-table.md). Without -o the TOML section is printed after the
    /// report.
    ///
    /// Example: acutus estimate damping cfd/hull.csv -o damping.toml
    Damping(EstimateDampingArgs),
    /// Estimate the added mass, drag and lift derivatives of an axisymmetric hull with fins
    /// from its geometry (a Myring profile or a radius table, and fin pairs), by the
    /// semi-empirical methods of Prestero 2001 (strip theory corrected by Lamb's spheroid,
    /// cross-flow drag, Hoerner's body lift, Whicker and Fehlner's fin lift, the ITTC friction
    /// line): print each with its unit and method and write a `[hydrodynamic_derivatives]`
    /// section for vehicle.toml (docs/estimate.md).
    ///
    /// Without -o the section is printed after the report.
    ///
    /// Example: acutus estimate hull data/geometry/remus100.toml -o hull.toml
    Hull(EstimateHullArgs),
}

/// Arguments of `acutus estimate hull`.
#[derive(Debug, clap::Args)]
pub struct EstimateHullArgs {
    /// Hull geometry (TOML; see docs/estimate.md).
    pub geometry: PathBuf,
    /// Write the `[hydrodynamic_derivatives]` section to this file (replaced atomically); `-o -`
    /// writes only the section to standard output and the report to standard error.
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,
}

/// Arguments of `acutus estimate damping`.
#[derive(Debug, clap::Args)]
pub struct EstimateDampingArgs {
    /// CFD table (CSV).
    pub table: PathBuf,
    /// Write the `[damping]` section to this file (replaced atomically; a symbolic link is
    /// followed and kept; a directory, device or FIFO is refused). `-o -` writes only the
    /// section to standard output and the report to standard error.
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Fit only the diagonal terms X_u, Y_v, ..., N_r; cross-coupling terms are zero.
    #[arg(long)]
    pub diagonal: bool,
    /// Fit only the linear coefficients L (Q = 0).
    #[arg(long, conflicts_with = "quadratic_only")]
    pub linear_only: bool,
    /// Fit only the quadratic coefficients Q (L = 0).
    #[arg(long)]
    pub quadratic_only: bool,
}

pub(super) fn estimate(a: EstimateArgs, out: &mut dyn Write) -> Result<(), CliError> {
    match a.what {
        EstimateCommand::Damping(d) => damping(d, out),
        EstimateCommand::Hull(h) => hull(h, out),
    }
}

fn hull(a: EstimateHullArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let geometry = load_geometry(&a.geometry).map_err(crate::Error::from)?;
    // The geometry's checks (L ≥ 1.01 d) leave a spheroid to every hull they pass.
    let estimates = geometry.estimate().unwrap_or_default();
    let toml = derivatives_toml(&geometry, &estimates, &a.geometry);
    let mut report = format!(
        "{}: {} derivatives\n",
        a.geometry.display(),
        estimates.len()
    );
    for e in &estimates {
        report.push_str(&format!(
            "  {:<22} {:>14.6e}  {}\n",
            e.name, e.value, e.method
        ));
    }
    emit(a.output.as_deref(), &toml, &report, out)
}

/// Writes `toml` to `output` (`-`: standard output, with `report` on standard error) and
/// `report` to `out`, or both to `out` when there is no output file.
fn emit(
    output: Option<&Path>,
    toml: &str,
    report: &str,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    match output {
        Some(path) if path == Path::new("-") => {
            // The section alone on stdout, so that it can be redirected or piped whole.
            out.write_all(toml.as_bytes())?;
            out.flush()?;
            let _ = std::io::stderr().write_all(report.as_bytes());
        }
        Some(path) => {
            // Write the file before printing, so a closed stdout cannot lose it.
            write_file(path, toml.as_bytes()).map_err(crate::Error::from)?;
            out.write_all(report.as_bytes())?;
            writeln!(out, "\nwrote {}", path.display())?;
        }
        None => {
            out.write_all(report.as_bytes())?;
            write!(out, "\n{toml}")?;
        }
    }
    Ok(())
}

fn damping(a: EstimateDampingArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let model = if a.linear_only {
        FitModel::LinearOnly
    } else if a.quadratic_only {
        FitModel::QuadraticOnly
    } else {
        FitModel::LinearAndQuadratic
    };
    let options = FitOptions {
        model,
        diagonal: a.diagonal,
    };
    let fit = fit_file(&a.table, &options).map_err(crate::Error::from)?;
    emit(a.output.as_deref(), &fit.to_toml(), &fit.report(), out)
}

#[cfg(test)]
mod tests {
    use crate::cli::{Cli, run};
    use clap::Parser;

    #[test]
    fn writes_the_section_and_prints_the_report() {
        let dir = tempfile::tempdir().unwrap();
        let table = dir.path().join("cfd.csv");
        std::fs::write(
            &table,
            "axis,velocity,x_n,y_n,z_n,k_n_m,m_n_m,n_n_m\n\
             u,0.5,-1.75,0,0,0,0,0\nu,1,-5,0,0,0,0,0\nu,-0.5,1.75,0,0,0,0,0\nu,-1,5,0,0,0,0,0\n",
        )
        .unwrap();
        let dest = dir.path().join("damping.toml");
        let cli = Cli::try_parse_from([
            "acutus".as_ref(),
            "estimate".as_ref(),
            "damping".as_ref(),
            table.as_os_str(),
            "-o".as_ref(),
            dest.as_os_str(),
            "--diagonal".as_ref(),
        ])
        .unwrap();
        let mut out = Vec::new();
        run(cli, &mut out).unwrap();
        let out = String::from_utf8(out).unwrap();
        assert!(out.contains("X_u"), "{out}");
        assert!(out.contains("wrote "), "{out}");
        let written = std::fs::read_to_string(&dest).unwrap();
        assert!(written.starts_with("# Fitted by `acutus estimate damping`"));
        assert!(written.contains("[damping]\nlinear_si = [\n"), "{written}");
        // Only the destination remains: the temporary file was renamed.
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);

        let both = Cli::try_parse_from([
            "acutus",
            "estimate",
            "damping",
            "t.csv",
            "--linear-only",
            "--quadratic-only",
        ]);
        assert!(both.is_err());
    }
}
