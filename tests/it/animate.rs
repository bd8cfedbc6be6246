//! `acutus animate DIR` through the built binary, on a small run directory made here: the
//! GIF's frame count is the duration times the documented rate, its size is the documented
//! one, the picture moves, the time label changes from frame to frame, only the GIF is
//! written, and bad input (no run directory, an unknown case, a bad speed) exits with code 2
//! and a message that says what is wrong.

use super::cli::acutus;
use acutus::output::STATE_COLUMNS;
use acutus::output::animate::{HEIGHT_PX, LABEL_BAND_PX, WIDTH_PX};
use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::Output;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// A run directory with two cases, `dive` and `leap`, each `duration_s` long with rows every
/// 0.05 s: `leap` rises from 1 m deep to 1 m up (water, then air) while turning, heading north
/// east at 1 m/s, with the rudder swinging.
fn make_run(duration_s: f64) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let vehicle = root().join("data/vehicles/acutus/vehicle.toml");
    let summary = serde_json::json!({
        "scenario": "made",
        "kind": "schedule",
        "vehicle": vehicle.display().to_string(),
        "cases": [
            {"name": "dive", "csv": "dive.csv", "parameters": {}, "metrics": {}},
            {"name": "leap", "csv": "leap.csv", "parameters": {}, "metrics": {}},
        ],
    });
    std::fs::write(dir.path().join("summary.json"), summary.to_string()).unwrap();
    let header: Vec<&str> = STATE_COLUMNS
        .iter()
        .copied()
        .chain(["rudder_deg"])
        .collect();
    for (name, rise) in [("dive", -1.0), ("leap", 1.0)] {
        let mut text = header.join(",") + "\n";
        let rows = (duration_s / 0.05).round() as usize;
        for k in 0..=rows {
            let t = (k as f64 * 0.05).min(duration_s);
            let z = rise * (1.0 - 2.0 * t / duration_s);
            let zeta = if z < 0.0 { 1.0 } else { 0.0 };
            let row = [
                t,
                0.7 * t,
                0.7 * t,
                z,
                0.0,
                0.2 * t,
                0.5 * t,
                1.0,
                0.0,
                0.0,
                0.0,
                0.2,
                0.5,
                zeta,
                20.0 * (3.0 * t).sin(),
            ];
            let cells: Vec<String> = row.iter().map(f64::to_string).collect();
            text += &(cells.join(",") + "\n");
        }
        std::fs::write(dir.path().join(format!("{name}.csv")), text).unwrap();
    }
    dir
}

fn animate(dir: &Path, extra: &[&str]) -> Output {
    let mut args: Vec<&OsStr> = vec![OsStr::new("animate"), dir.as_os_str()];
    args.extend(extra.iter().map(OsStr::new));
    acutus(args)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A decoded GIF: its logical size, each frame's delay (cs) and each frame composited onto
/// the frames before it (palette indices; the animation's frames keep what they do not cover).
struct Decoded {
    width: u16,
    height: u16,
    delays_cs: Vec<u16>,
    frames: Vec<Vec<u8>>,
}

fn decode(path: &Path) -> Decoded {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::Indexed);
    let mut d = options.read_info(file).unwrap();
    let (width, height) = (d.width(), d.height());
    let mut canvas = vec![0u8; usize::from(width) * usize::from(height)];
    let (mut delays_cs, mut frames) = (Vec::new(), Vec::new());
    while let Some(f) = d.read_next_frame().unwrap() {
        for r in 0..usize::from(f.height) {
            let src = &f.buffer[r * usize::from(f.width)..(r + 1) * usize::from(f.width)];
            let at = (usize::from(f.top) + r) * usize::from(width) + usize::from(f.left);
            canvas[at..at + src.len()].copy_from_slice(src);
        }
        delays_cs.push(f.delay);
        frames.push(canvas.clone());
    }
    Decoded {
        width,
        height,
        delays_cs,
        frames,
    }
}

/// The label band (top rows) of a composited frame.
fn band(frame: &[u8]) -> &[u8] {
    &frame[..LABEL_BAND_PX as usize * WIDTH_PX as usize]
}

#[test]
fn animate_writes_duration_times_rate_frames_that_move() {
    let run = make_run(2.05);
    let o = animate(run.path(), &["--case", "leap"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let gif_path = run.path().join("animation-leap.gif");
    let g = decode(&gif_path);
    // Speed 1: 10 frames per simulated second, 10 cs each; ceil(2.05 * 10) + 1 = 22 frames.
    assert_eq!(g.frames.len(), 22);
    assert!(g.delays_cs.iter().all(|&d| d == 10), "{:?}", g.delays_cs);
    assert_eq!(
        (u32::from(g.width), u32::from(g.height)),
        (WIDTH_PX, HEIGHT_PX)
    );
    assert_eq!((g.width, g.height), (800, 600));
    let (first, last) = (&g.frames[0], &g.frames[g.frames.len() - 1]);
    assert_ne!(
        first, last,
        "the first and last frames are the same picture"
    );
    // The scene below the labels changes too (the vehicle moves, the track grows).
    let below = LABEL_BAND_PX as usize * WIDTH_PX as usize;
    assert_ne!(first[below..], last[below..]);
    // The time label changes from every frame to the next.
    for (k, w) in g.frames.windows(2).enumerate() {
        assert_ne!(band(&w[0]), band(&w[1]), "frames {k} and {}", k + 1);
    }
    // Nothing but the GIF is added to the run directory.
    let mut names: Vec<String> = std::fs::read_dir(run.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        ["animation-leap.gif", "dive.csv", "leap.csv", "summary.json"]
    );
}

#[test]
fn animate_slow_motion_shows_more_frames_per_simulated_second() {
    let run = make_run(1.0);
    let out: PathBuf = run.path().join("sub/slow.gif");
    let o = animate(
        run.path(),
        &["--speed", "0.5", "-o", out.to_str().unwrap(), "--quiet"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(o.stdout.is_empty());
    let g = decode(&out);
    // Speed 0.5: 10 cs per frame, 100 / (10 * 0.5) = 20 frames per simulated second.
    assert_eq!(g.frames.len(), 21);
    assert!(g.delays_cs.iter().all(|&d| d == 10), "{:?}", g.delays_cs);
    // Speed 4: floor(10 / 4) = 2 cs, 100 / (2 * 4) = 12.5 frames per simulated s.
    let o = animate(run.path(), &["--speed", "4", "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let g = decode(&out);
    assert_eq!(g.frames.len(), 14);
    assert!(g.delays_cs.iter().all(|&d| d == 2), "{:?}", g.delays_cs);
}

#[test]
fn animate_bad_input_exits_2_with_what_is_wrong() {
    let run = make_run(0.5);
    let missing = run.path().join("nowhere");
    let o = animate(&missing, &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("summary.json"), "{}", stderr(&o));

    let o = animate(run.path(), &["--case", "hop"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("\"hop\"") && e.contains("dive, leap"), "{e}");

    for bad in ["0", "-1", "inf", "NaN", "5.5"] {
        let o = animate(run.path(), &["--speed", bad]);
        assert_eq!(o.status.code(), Some(2), "--speed {bad}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(e.contains("--speed") && e.contains("> 0"), "{bad}: {e}");
    }
    let o = animate(run.path(), &["--speed", "fast"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));

    std::fs::write(run.path().join("leap.csv"), "t_s,x_m\n0,1\n").unwrap();
    let o = animate(run.path(), &["--case", "leap"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("leap.csv"), "{}", stderr(&o));
    assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
    // None of the failures left a file behind.
    let gifs = std::fs::read_dir(run.path())
        .unwrap()
        .filter(|e| {
            let name = e.as_ref().unwrap().file_name();
            let name = name.to_string_lossy();
            name.contains("gif") || name.starts_with('.')
        })
        .count();
    assert_eq!(gifs, 0);
}

#[test]
fn animate_without_the_runs_vehicle_file_draws_the_generic_hull() {
    let run = make_run(0.5);
    let summary = run.path().join("summary.json");
    let text = std::fs::read_to_string(&summary).unwrap();
    let vehicle = root().join("data/vehicles/acutus/vehicle.toml");
    let moved = text.replace(&vehicle.display().to_string(), "/nonexistent/vehicle.toml");
    std::fs::write(&summary, moved).unwrap();
    let o = animate(run.path(), &[]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let said = String::from_utf8_lossy(&o.stdout);
    assert!(
        said.contains("generic hull") && said.contains("dive"),
        "{said}"
    );
    // The generic capsule is not the Acutus outline (surfaces, thruster) drawn from the
    // vehicle file given with --vehicle.
    let generic = decode(&run.path().join("animation-dive.gif"));
    let given = run.path().join("given.gif");
    let o = animate(
        run.path(),
        &[
            "--vehicle",
            vehicle.to_str().unwrap(),
            "-o",
            given.to_str().unwrap(),
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_ne!(generic.frames[0], decode(&given).frames[0]);

    let o = animate(run.path(), &["--vehicle", summary.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("summary.json"), "{}", stderr(&o));
}
