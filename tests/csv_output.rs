//! The CSV recorder writes rows itself (numbers formatted into one buffer, no per-field quoting
//! checks, a column's text reused while its value repeats) but must write exactly the bytes the
//! `csv` crate writes for the same header and rows: checked on awkward doubles, on rows shaped
//! like a manoeuvre, and on the files of whole runs of shipped scenarios, read back and written
//! again through the `csv` crate.

use acutus::config::Overrides;
use acutus::fixtures;
use acutus::output::{CsvRecorder, STATE_COLUMNS};
use acutus::scenario::Scenario;
use std::path::Path;

/// What the `csv` crate writes for this header and these rows (the recorder's former writer:
/// `write_record` for the header, `serialize` of each `&[f64]` row).
fn through_csv_crate(names: &[String], rows: &[Vec<f64>]) -> Vec<u8> {
    let mut w = csv::WriterBuilder::new().from_writer(Vec::new());
    w.write_record(names).unwrap();
    for row in rows {
        w.serialize(row.as_slice()).unwrap();
    }
    w.into_inner().unwrap()
}

/// What the recorder writes (to a file in `dir`) for `extra` columns after the state columns.
fn through_recorder(dir: &Path, extra: &[String], rows: &[Vec<f64>]) -> Vec<u8> {
    let dest = dir.join("rows.csv");
    let mut rec = CsvRecorder::create(&dest, extra).unwrap();
    assert_eq!(rec.width(), STATE_COLUMNS.len() + extra.len());
    for row in rows {
        rec.write_row(row).unwrap();
    }
    assert_eq!(rec.rows(), rows.len() as u64);
    rec.finish().unwrap();
    std::fs::read(&dest).unwrap()
}

fn header(extra: &[String]) -> Vec<String> {
    STATE_COLUMNS
        .iter()
        .map(|s| s.to_string())
        .chain(extra.iter().cloned())
        .collect()
}

fn assert_same_bytes(extra: &[String], rows: &[Vec<f64>]) {
    let dir = tempfile::tempdir().unwrap();
    let ours = through_recorder(dir.path(), extra, rows);
    let reference = through_csv_crate(&header(extra), rows);
    if ours != reference {
        let (a, b) = (
            String::from_utf8_lossy(&ours),
            String::from_utf8_lossy(&reference),
        );
        let line = a
            .lines()
            .zip(b.lines())
            .position(|(x, y)| x != y)
            .unwrap_or(a.lines().count().min(b.lines().count()));
        panic!(
            "the recorder and the csv crate differ at line {}:\n  recorder: {:?}\n  csv:      {:?}",
            line + 1,
            a.lines().nth(line),
            b.lines().nth(line)
        );
    }
}

#[test]
fn awkward_doubles_are_written_as_the_csv_crate_writes_them() {
    let width = fixtures::ACUTUS_CSV_WIDTH;
    let extra: Vec<String> = (STATE_COLUMNS.len()..width)
        .map(|k| format!("c{k}_deg"))
        .collect();
    // Every awkward value in every column (the list rotated once per row), and NaN too,
    // although a run never writes one.
    let mut values = fixtures::AWKWARD_FLOATS.to_vec();
    values.push(f64::NAN);
    // Each row twice: the second copy comes from the recorder's per-column memory of the
    // previous value, which must tell 0.0 from -0.0 and write every value as formatted.
    let rows: Vec<Vec<f64>> = (0..2 * values.len())
        .map(|r| {
            (0..width)
                .map(|c| values[(r / 2 + c) % values.len()])
                .collect()
        })
        .collect();
    assert_same_bytes(&extra, &rows);
    // The shortest round-trip forms, spelled out, so that a change of format on both sides
    // at once is noticed too.
    let dir = tempfile::tempdir().unwrap();
    let row: Vec<f64> = [0.0, -0.0, 1e21, 1e-7, 5e-324, 0.1, 12.0, f64::INFINITY]
        .into_iter()
        .chain(std::iter::repeat_n(1.5, 6))
        .collect();
    let text = String::from_utf8(through_recorder(dir.path(), &[], &[row])).unwrap();
    assert_eq!(
        text.lines().nth(1).unwrap(),
        "0.0,-0.0,1e21,1e-7,5e-324,0.1,12.0,inf,1.5,1.5,1.5,1.5,1.5,1.5"
    );
    assert!(text.ends_with("1.5\n"));
}

#[test]
fn a_row_of_the_wrong_width_is_an_error_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let dest = dir.path().join("rows.csv");
    let mut rec = CsvRecorder::create(&dest, &["a_deg"]).unwrap();
    let ok = vec![1.0; STATE_COLUMNS.len() + 1];
    rec.write_row(&ok).unwrap();
    for bad in [&ok[1..], &[ok.as_slice(), &[2.0]].concat()[..]] {
        let e = rec.write_row(bad).unwrap_err().to_string();
        assert!(e.contains("cannot write"), "{e}");
    }
    assert_eq!(rec.rows(), 1);
    rec.finish().unwrap();
    assert_eq!(std::fs::read_to_string(&dest).unwrap().lines().count(), 2);
}

#[test]
fn manoeuvre_rows_and_column_names_needing_quotes_match_the_csv_crate() {
    let width = fixtures::ACUTUS_CSV_WIDTH;
    let flat = fixtures::csv_rows(2_000, width);
    let rows: Vec<Vec<f64>> = flat.chunks_exact(width).map(<[f64]>::to_vec).collect();
    // The header still goes through the csv crate: a name with a comma or a quote is quoted.
    let mut extra: Vec<String> = (STATE_COLUMNS.len()..width)
        .map(|k| format!("c{k}"))
        .collect();
    extra[0] = "a,b".into();
    extra[1] = "say \"x\"".into();
    assert_same_bytes(&extra, &rows);
    assert_same_bytes(&[], &[]);
}

/// Reads a CSV file as its header and rows of numbers.
fn read_back(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let names = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|rec| {
            rec.unwrap()
                .iter()
                .map(|f| f.parse::<f64>().unwrap())
                .collect()
        })
        .collect();
    (names, rows)
}

#[test]
fn shipped_runs_are_written_as_the_csv_crate_writes_them() {
    // Every row at full precision: each number read back is the double that was written
    // (shortest round-trip form), so writing the rows again through the csv crate must give
    // the file's bytes.
    let root = fixtures::crate_dir();
    for rel in [
        "data/scenarios/icinco2019/zigzag.toml",
        "data/scenarios/water-to-air.toml",
        "data/scenarios/hover.toml",
    ] {
        let sc = Scenario::load(&root.join(rel), &Overrides::default()).unwrap();
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("run");
        sc.run(&dir).unwrap();
        for case in sc.cases() {
            let path = dir.join(format!("{}.csv", case.name()));
            let bytes = std::fs::read(&path).unwrap();
            let (names, rows) = read_back(&path);
            assert!(rows.len() > 100, "{rel}: {} rows", rows.len());
            assert!(
                bytes == through_csv_crate(&names, &rows),
                "{rel}: {} is not what the csv crate writes",
                path.display()
            );
        }
    }
}
