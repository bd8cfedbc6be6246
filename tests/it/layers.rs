//! The crate's layers run one way. Each top-level module of `src/` has a layer, and library
//! code may name (`crate::module`) only modules of its own layer or below:
//!
//! ```text
//! math → rigid_body, hydro, actuators → vehicle → integrator, stepping → control
//!      → estimate, analysis → config → output → scenario → error → reproduce, fixtures → cli
//! ```
//!
//! `output` (the CSV schema and recorder, the run reader, the figures) sits below `scenario`:
//! the runner writes through it, and it names no scenario type. `error` joins every layer's
//! error up to `scenario`; the jobs above it (`reproduce`, the CLI) return it. Unit tests (`#[cfg(test)]`
//! modules and `tests.rs` files) may use any layer to build their fixtures.

use std::collections::BTreeSet;
use std::path::Path;

/// The layer of each top-level module; a module may use modules of its layer or lower.
const LAYERS: &[(&str, u32)] = &[
    ("math", 0),
    ("rigid_body", 1),
    ("hydro", 1),
    ("actuators", 1),
    ("vehicle", 2),
    ("integrator", 3),
    ("stepping", 3),
    ("control", 4),
    ("estimate", 5),
    ("analysis", 5),
    ("config", 6),
    ("output", 7),
    ("scenario", 8),
    ("error", 9),
    ("reproduce", 10),
    ("fixtures", 10),
    ("cli", 11),
    ("lib", 12),
    ("main", 12),
];

fn layer(module: &str) -> Option<u32> {
    LAYERS.iter().find(|(m, _)| *m == module).map(|(_, l)| *l)
}

/// `text` without its `#[cfg(test)]` items (the item after the attribute, to its closing
/// brace or semicolon).
fn without_test_items(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(i) = rest.find("#[cfg(test)]") {
        out.push_str(&rest[..i]);
        let item = &rest[i..];
        let (mut depth, mut end) = (0usize, item.len());
        for (k, c) in item.char_indices() {
            match c {
                '{' => depth += 1,
                '}' => {
                    depth -= 1;
                    if depth == 0 {
                        end = k + 1;
                        break;
                    }
                }
                ';' if depth == 0 => {
                    end = k + 1;
                    break;
                }
                _ => {}
            }
        }
        rest = &item[end..];
    }
    out.push_str(rest);
    out
}

/// The top-level modules named in `text` as `crate::m` or inside `use crate::{m, ...}`, outside
/// comments (a doc link to a higher layer is no dependency).
fn named_modules(text: &str) -> BTreeSet<String> {
    let code: String = text
        .lines()
        .map(|line| line.find("//").map_or(line, |i| &line[..i]))
        .collect::<Vec<_>>()
        .join("\n");
    let text = code.as_str();
    let mut found = BTreeSet::new();
    let word = |s: &str| -> String {
        s.chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect()
    };
    for (i, _) in text.match_indices("crate::") {
        let after = &text[i + "crate::".len()..];
        if let Some(group) = after.strip_prefix('{') {
            let group = &group[..group.find('}').unwrap_or(group.len())];
            for part in group.split(',') {
                let name = word(part.trim());
                if !name.is_empty() {
                    found.insert(name);
                }
            }
        } else {
            found.insert(word(after));
        }
    }
    found
}

fn visit(dir: &Path, files: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("src is readable") {
        let path = entry.expect("a directory entry").path();
        if path.is_dir() {
            visit(&path, files);
        } else if path.extension().is_some_and(|e| e == "rs") {
            files.push(path);
        }
    }
}

#[test]
fn library_code_uses_only_its_own_layer_and_below() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    visit(&src, &mut files);
    let mut violations = Vec::new();
    for path in &files {
        if path.file_name().is_some_and(|n| n == "tests.rs") {
            continue;
        }
        let rel = path.strip_prefix(&src).expect("under src");
        let first = rel.components().next().expect("a component");
        let module = first.as_os_str().to_string_lossy();
        let module = module.trim_end_matches(".rs");
        let own = layer(module).unwrap_or_else(|| panic!("{module} has no layer in LAYERS"));
        let text = std::fs::read_to_string(path).expect("readable source");
        for used in named_modules(&without_test_items(&text)) {
            if used == module || used == "Error" || used == "Result" {
                // The crate's own `Error`/`Result` re-exports are checked as `error` below.
                if used != module && own < layer("error").expect("error has a layer") {
                    violations.push(format!("{}: crate::{used}", rel.display()));
                }
                continue;
            }
            match layer(&used) {
                Some(l) if l <= own => {}
                Some(_) => violations.push(format!("{}: crate::{used}", rel.display())),
                None => violations.push(format!("{}: crate::{used} has no layer", rel.display())),
            }
        }
    }
    assert!(
        violations.is_empty(),
        "uses of a higher layer:\n{}",
        violations.join("\n")
    );
}

#[test]
fn the_checker_sees_grouped_and_plain_paths_and_skips_tests() {
    let text = "use crate::{math::Table, vehicle};\nfn f() { crate::cli::run(); }\n\
                /// See [`crate::output`].\n#[cfg(test)]\nmod tests { use crate::scenario; }\n";
    let names = named_modules(&without_test_items(text));
    let want: BTreeSet<String> = ["math", "vehicle", "cli"].map(String::from).into();
    assert_eq!(names, want);
}
