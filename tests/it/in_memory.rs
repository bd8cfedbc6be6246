//! Parsing and validation from text in memory (`Scenario::from_source`, `Source::from_text`
//! with `VehicleConfig`, `config::read_table`) give exactly what the file-based loaders
//! give: the same scenario, or the same message naming the same file and line. The fuzz targets
//! in `fuzz/` drive these entry points.

use acutus::config::{
    ConfigError, Overrides, Source, VehicleConfig, XColumn, load_table, load_vehicle, read_table,
};
use acutus::math::Extrapolation;
use acutus::scenario::Scenario;
use std::path::{Path, PathBuf};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The `.toml` files directly in `dir` whose name starts with `prefix`, sorted.
fn toml_files(dir: &Path, prefix: &str) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            p.is_file()
                && p.extension().is_some_and(|x| x == "toml")
                && p.file_name().unwrap().to_string_lossy().starts_with(prefix)
        })
        .collect();
    out.sort();
    out
}

fn text_of(path: &Path) -> Source {
    Source::from_text(path, std::fs::read_to_string(path).unwrap())
}

fn vehicle_from_text(path: &Path) -> Result<acutus::vehicle::Vehicle, ConfigError> {
    let src = text_of(path);
    src.parse::<VehicleConfig>()?.build(&src)
}

#[test]
fn scenarios_from_text_match_scenarios_from_files() {
    let mut paths = toml_files(&root().join("data/scenarios"), "");
    paths.extend(toml_files(&root().join("data/scenarios/icinco2019"), ""));
    paths.extend(toml_files(&root().join("tests/data/bad"), "s-"));
    assert!(paths.len() > 60, "{} scenario files", paths.len());
    let none = Overrides::default();
    for path in &paths {
        let from_file = Scenario::load(path, &none);
        let from_text = Scenario::from_source(&text_of(path), &none);
        match (from_file, from_text) {
            (Ok(a), Ok(b)) => {
                assert_eq!(a.name(), b.name(), "{}", path.display());
                assert_eq!(a.vehicle_path(), b.vehicle_path(), "{}", path.display());
                assert_eq!(a.total_steps(), b.total_steps(), "{}", path.display());
                assert_eq!(a.cases().len(), b.cases().len(), "{}", path.display());
            }
            (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string(), "{}", path.display()),
            (a, b) => panic!(
                "{}: the file gave {:?}, the text {:?}",
                path.display(),
                a.map(|s| s.name().to_string()),
                b.map(|s| s.name().to_string())
            ),
        }
    }
}

#[test]
fn overrides_apply_to_scenarios_from_text() {
    let path = root().join("data/scenarios/buoyant-ascent.toml");
    let bad_dt = Overrides {
        dt_s: Some(0.0),
        ..Overrides::default()
    };
    let a = Scenario::load(&path, &bad_dt).unwrap_err().to_string();
    let b = Scenario::from_source(&text_of(&path), &bad_dt)
        .unwrap_err()
        .to_string();
    assert_eq!(a, b);
    assert!(a.contains("--dt"), "{a}");
}

#[test]
fn the_default_vehicle_is_the_callers() {
    let path = root().join("data/scenarios/no-vehicle.toml");
    let text = "kind = \"schedule\"\nduration_s = 0.5\n";
    let e = Scenario::from_source(
        &Source::from_text(&path, text.into()),
        &Overrides::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.ends_with(
            "no-vehicle.toml: vehicle must be the path of a vehicle file, relative to the \
             scenario file (no default vehicle was supplied), got none"
        ),
        "{e}"
    );
    let cylinder = root().join("data/vehicles/cylinder/vehicle.toml");
    let with_default = Overrides {
        default_vehicle: Some(cylinder.clone()),
        ..Overrides::default()
    };
    let sc = Scenario::from_source(&Source::from_text(&path, text.into()), &with_default).unwrap();
    assert_eq!(sc.vehicle_path(), cylinder);
    assert_eq!(sc.vehicle().name(), "cylinder");
    // A scenario that names its vehicle uses it, whatever the default.
    let named = "kind = \"schedule\"\nvehicle = \"../vehicles/acutus/vehicle.toml\"\n\
                 duration_s = 0.5\n";
    let sc = Scenario::from_source(&Source::from_text(&path, named.into()), &with_default).unwrap();
    assert_eq!(sc.vehicle().name(), "acutus");
}

#[test]
fn a_scenario_validates_against_a_vehicle_given_in_memory() {
    let path = root().join("data/scenarios/icinco2019/zigzag.toml");
    let vehicle = load_vehicle(&root().join("data/vehicles/acutus/vehicle.toml")).unwrap();
    let sc = Scenario::from_source_with_vehicle(&text_of(&path), &Overrides::default(), vehicle)
        .unwrap();
    assert_eq!(sc.vehicle().name(), "acutus");
    // The path is the file the scenario names, which the given vehicle stands for.
    assert_eq!(
        sc.vehicle_path(),
        root().join("data/vehicles/acutus-icinco2019/vehicle.toml")
    );
}

#[test]
fn vehicles_from_text_match_vehicles_from_files() {
    let mut paths: Vec<PathBuf> = ["acutus", "acutus-icinco2019", "cylinder"]
        .iter()
        .map(|v| root().join("data/vehicles").join(v).join("vehicle.toml"))
        .collect();
    paths.extend(toml_files(&root().join("tests/data/bad"), "v-"));
    for path in &paths {
        match (load_vehicle(path), vehicle_from_text(path)) {
            (Ok(a), Ok(b)) => {
                assert_eq!(a.name(), b.name(), "{}", path.display());
                assert_eq!(
                    a.hull().mass_matrix(),
                    b.hull().mass_matrix(),
                    "{}",
                    path.display()
                );
            }
            (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string(), "{}", path.display()),
            (a, b) => panic!(
                "{}: the file gave {}, the text {}",
                path.display(),
                a.is_ok(),
                b.is_ok()
            ),
        }
    }
}

#[test]
fn tables_from_a_reader_match_tables_from_files() {
    let alpha = [
        XColumn {
            name: "alpha_deg",
            to_si: std::f64::consts::PI / 180.0,
        },
        XColumn {
            name: "alpha_rad",
            to_si: 1.0,
        },
    ];
    let volts = [XColumn {
        name: "voltage_v",
        to_si: 1.0,
    }];
    let mut checked = 0;
    for dir in ["data/vehicles/acutus/tables", "tests/data/bad/tables"] {
        for e in std::fs::read_dir(root().join(dir)).unwrap() {
            let path = e.unwrap().path();
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            let (x, y): (&[XColumn<'_>], &[&str]) = if name.starts_with("cl_cd") {
                (&alpha, &["cl", "cd"])
            } else if name.starts_with("thrust") || name.starts_with("t200") {
                (&volts, &["thrust_n", "torque_n_m"])
            } else {
                continue;
            };
            let bytes = std::fs::read(&path).unwrap();
            let a = load_table(&path, x, y, Extrapolation::Clamp);
            let b = read_table(&path, bytes.as_slice(), x, y, Extrapolation::Clamp);
            match (a, b) {
                (Ok(a), Ok(b)) => assert_eq!(a, b, "{name}"),
                (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string(), "{name}"),
                (a, b) => panic!("{name}: the file gave {a:?}, the reader {b:?}"),
            }
            checked += 1;
        }
    }
    assert!(checked >= 8, "only {checked} tables");
}
