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
    print_rows(&vehicles, out)?;
    writeln!(out, "scenarios:")?;
    print_rows(&scenarios, out)?;
    Ok(())
}

/// Rows of (path, name or kind, description), each column as wide as its widest entry (in
/// characters) plus a space, so that long paths keep the columns aligned.
fn print_rows(rows: &[(PathBuf, String, String)], out: &mut dyn Write) -> std::io::Result<()> {
    let shown: Vec<(String, &str, &str)> = rows
        .iter()
        .map(|(p, n, d)| (p.display().to_string(), n.as_str(), d.as_str()))
        .collect();
    let width = |f: &dyn Fn(&(String, &str, &str)) -> usize| shown.iter().map(f).max().unwrap_or(0);
    let wp = width(&|r| r.0.chars().count());
    let wn = width(&|r| r.1.chars().count());
    for (p, n, d) in &shown {
        writeln!(out, "  {:<wp$} {:<wn$} {}", p, n, d.trim_end())?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_are_as_wide_as_their_longest_entry() {
        let long = "data/vehicles/a-vehicle-with-a-name-much-longer-than-usual/vehicle.toml";
        let rows = vec![
            (
                PathBuf::from("data/vehicles/a/vehicle.toml"),
                "a".into(),
                "first".into(),
            ),
            (PathBuf::from(long), "vehicle-b".into(), "second".into()),
        ];
        let mut out = Vec::new();
        print_rows(&rows, &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        // The names and descriptions start in the same column on every line.
        let col = |l: &str, w: &str| l.find(w).unwrap();
        assert_eq!(col(lines[0], " a "), col(lines[1], " vehicle-b "), "{text}");
        assert_eq!(col(lines[0], "first"), col(lines[1], "second"), "{text}");
        assert_eq!(lines[1], format!("  {long} vehicle-b second"));
    }
}
