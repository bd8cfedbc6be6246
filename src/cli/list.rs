//! `acutus list`: the shipped vehicles and scenarios with their names and descriptions.

use super::CliError;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The crate's own data directory (where the shipped files live in a source checkout).
pub fn crate_data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data")
}

fn toml_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut paths: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
    paths.sort();
    for p in paths {
        if p.is_dir() {
            toml_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "toml") {
            out.push(p);
        }
    }
}

fn field(t: &toml::Table, key: &str) -> String {
    t.get(key)
        .and_then(|v| v.as_str())
        .unwrap_or("")
        .to_string()
}

/// `./data` when it holds vehicles, else the crate's data directory.
pub fn default_data_dir() -> PathBuf {
    let local = PathBuf::from("data");
    if local.join("vehicles").is_dir() {
        local
    } else {
        crate_data_dir()
    }
}

pub(super) fn list(dir: Option<PathBuf>, out: &mut dyn Write) -> Result<(), CliError> {
    let dir = dir.unwrap_or_else(default_data_dir);
    // A directory that cannot be listed is bad input, not an empty list.
    if let Err(source) = std::fs::read_dir(&dir) {
        return Err(crate::config::ConfigError::Io { path: dir, source }.into());
    }
    let mut files = Vec::new();
    toml_files(&dir, &mut files);
    let (mut vehicles, mut scenarios) = (Vec::new(), Vec::new());
    for f in files {
        let Ok(text) = std::fs::read_to_string(&f) else {
            continue;
        };
        let Ok(t) = toml::from_str::<toml::Table>(&text) else {
            continue;
        };
        let shown = f.strip_prefix(&dir).map_or(f.clone(), |p| dir.join(p));
        if t.contains_key("kind") {
            scenarios.push((shown, field(&t, "kind"), field(&t, "description")));
        } else if t.contains_key("rigid_body") {
            vehicles.push((shown, field(&t, "name"), field(&t, "description")));
        }
    }
    writeln!(out, "vehicles in {}:", dir.display())?;
    for (p, name, d) in &vehicles {
        writeln!(out, "  {:<48} {:<18} {}", p.display(), name, d)?;
    }
    writeln!(out, "scenarios:")?;
    for (p, kind, d) in &scenarios {
        writeln!(out, "  {:<48} {:<15} {}", p.display(), kind, d)?;
    }
    Ok(())
}
