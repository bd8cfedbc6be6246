//! A parsed TOML source kept beside its text so that validation errors can point at lines.

use super::ConfigError;
use serde::de::DeserializeOwned;
use std::fmt::Display;
use std::path::{Path, PathBuf};
use toml::Spanned;
use toml::de::{DeTable, DeValue};

/// One input file: its path, text and span tree. Built by [`Source::load`].
#[derive(Debug)]
pub struct Source {
    path: PathBuf,
    text: String,
}

impl Source {
    /// Reads a file.
    pub fn load(path: &Path) -> Result<Self, ConfigError> {
        let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Ok(Self::from_text(path, text))
    }

    /// Wraps text already in memory (tests, fuzzing); `path` is used in messages and to resolve
    /// relative paths.
    pub fn from_text(path: &Path, text: String) -> Self {
        Self {
            path: path.to_path_buf(),
            text,
        }
    }

    /// The file's text.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The file's path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The directory relative paths inside this file are resolved against.
    pub fn dir(&self) -> &Path {
        self.path.parent().unwrap_or_else(|| Path::new("."))
    }

    /// Resolves a path written in this file (relative to the file's directory).
    pub fn resolve(&self, p: &str) -> PathBuf {
        let p = Path::new(p);
        let joined = if p.is_absolute() {
            p.to_path_buf()
        } else {
            self.dir().join(p)
        };
        normalize_lexically(&joined)
    }

    /// Parses into `T` (serde, deny_unknown_fields in `T`), then rejects any non-finite
    /// number anywhere in the file, naming its key.
    pub fn parse<T: DeserializeOwned>(&self) -> Result<T, ConfigError> {
        let value: T = toml::from_str(&self.text).map_err(|e| ConfigError::Parse {
            path: self.path.clone(),
            message: e.to_string().trim_end().to_string(),
        })?;
        if let Ok(doc) = DeTable::parse(&self.text) {
            let mut key = String::new();
            if let Some((k, v, span)) = first_non_finite_table(doc.get_ref(), &mut key) {
                return Err(ConfigError::Invalid {
                    path: self.path.clone(),
                    line: Some(self.line_of(span)),
                    key: k,
                    constraint: "a finite number".into(),
                    value: v,
                });
            }
        }
        Ok(value)
    }

    fn line_of(&self, offset: usize) -> usize {
        self.text[..offset.min(self.text.len())]
            .matches('\n')
            .count()
            + 1
    }

    /// The 1-based line of a dotted key path such as `rigid_body.mass_kg` or
    /// `control_surface[1].area_m2`, if present in the file.
    pub fn line(&self, key: &str) -> Option<usize> {
        let doc = DeTable::parse(&self.text).ok()?;
        let span = locate(doc.get_ref(), key)?;
        Some(self.line_of(span))
    }

    /// A validation error for `key`, with its line when found.
    pub fn invalid(&self, key: &str, constraint: impl Display, value: impl Display) -> ConfigError {
        ConfigError::Invalid {
            path: self.path.clone(),
            line: self.line(key),
            key: key.to_string(),
            constraint: constraint.to_string(),
            value: value.to_string(),
        }
    }
}

/// Removes `.` and `name/..` pairs without touching the file system (so messages show
/// `data/vehicles/x.toml`, not `data/scenarios/../vehicles/x.toml`).
fn normalize_lexically(p: &Path) -> PathBuf {
    use std::path::Component;
    let mut out: Vec<Component<'_>> = Vec::new();
    for c in p.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir if matches!(out.last(), Some(Component::Normal(_))) => {
                out.pop();
            }
            other => out.push(other),
        }
    }
    if out.is_empty() {
        PathBuf::from(".")
    } else {
        out.iter().collect()
    }
}

fn segments(key: &str) -> Vec<Segment<'_>> {
    let mut out = Vec::new();
    for part in key.split('.') {
        let (name, rest) = part.split_once('[').map_or((part, ""), |(n, r)| (n, r));
        if !name.is_empty() {
            out.push(Segment::Key(name));
        }
        for idx in rest.split('[') {
            if let Some(i) = idx
                .trim_end_matches(']')
                .parse::<usize>()
                .ok()
                .filter(|_| !idx.is_empty())
            {
                out.push(Segment::Index(i));
            }
        }
    }
    out
}

enum Segment<'a> {
    Key(&'a str),
    Index(usize),
}

fn locate(table: &DeTable<'_>, key: &str) -> Option<usize> {
    let mut span: Option<usize> = None;
    let mut current: Option<&DeValue<'_>> = None;
    let mut root = Some(table);
    for seg in segments(key) {
        let next: &Spanned<DeValue<'_>> = match seg {
            Segment::Key(k) => {
                let t = match current {
                    None => root.take()?,
                    Some(v) => v.as_table()?,
                };
                let (name, value) = t.iter().find(|(name, _)| name.get_ref().as_ref() == k)?;
                span = Some(name.span().start);
                value
            }
            Segment::Index(i) => {
                let arr = current?.as_array()?;
                let v = arr.get(i)?;
                span = Some(v.span().start);
                v
            }
        };
        current = Some(next.get_ref());
    }
    span
}

fn first_non_finite_table(t: &DeTable<'_>, key: &mut String) -> Option<(String, String, usize)> {
    for (name, value) in t.iter() {
        let len = key.len();
        if !key.is_empty() {
            key.push('.');
        }
        key.push_str(name.get_ref());
        if let Some(hit) = first_non_finite(value, key) {
            return Some(hit);
        }
        key.truncate(len);
    }
    None
}

fn first_non_finite(v: &Spanned<DeValue<'_>>, key: &mut String) -> Option<(String, String, usize)> {
    match v.get_ref() {
        DeValue::Float(f) => {
            let text = f.as_str();
            let lower = text.to_ascii_lowercase();
            (lower.contains("nan") || lower.contains("inf"))
                .then(|| (key.clone(), text.to_string(), v.span().start))
        }
        DeValue::Array(a) => {
            for (i, item) in a.iter().enumerate() {
                let len = key.len();
                key.push_str(&format!("[{i}]"));
                if let Some(hit) = first_non_finite(item, key) {
                    return Some(hit);
                }
                key.truncate(len);
            }
            None
        }
        DeValue::Table(t) => first_non_finite_table(t, key),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn src(text: &str) -> Source {
        Source::from_text(Path::new("v.toml"), text.to_string())
    }

    #[test]
    fn relative_paths_resolve_against_the_file() {
        let s = Source::from_text(Path::new("data/scenarios/a.toml"), String::new());
        assert_eq!(
            s.resolve("../vehicles/v.toml"),
            PathBuf::from("data/vehicles/v.toml")
        );
        assert_eq!(
            s.resolve("./b.toml"),
            PathBuf::from("data/scenarios/b.toml")
        );
        let s = Source::from_text(Path::new("a.toml"), String::new());
        assert_eq!(s.resolve("../v.toml"), PathBuf::from("../v.toml"));
    }

    #[test]
    fn locates_nested_keys_and_array_items() {
        let s = src(
            "a = 1\n[rigid_body]\nmass_kg = -3\n\n[[surf]]\nx = 1\n[[surf]]\narea_m2 = [1, 2]\n",
        );
        assert_eq!(s.line("rigid_body.mass_kg"), Some(3));
        assert_eq!(s.line("surf[1].area_m2"), Some(8));
        assert_eq!(s.line("surf[1].area_m2[1]"), Some(8));
        assert_eq!(s.line("nope"), None);
    }

    #[test]
    fn rejects_nan_and_infinity_by_key() {
        #[derive(Debug, serde::Deserialize)]
        #[allow(dead_code)]
        struct T {
            a: [f64; 2],
        }
        let e = src("\n\na = [1.0, nan]\n")
            .parse::<T>()
            .unwrap_err()
            .to_string();
        assert_eq!(e, "v.toml:3: a[1] must be a finite number, got nan");
        let e = src("a = [-inf, 1.0]\n")
            .parse::<T>()
            .unwrap_err()
            .to_string();
        assert!(e.contains("a[0] must be a finite number, got -inf"), "{e}");
    }
}
