//! Cost of whole runs, on the shipped turning-circle sweep (`fixtures::turning_circle_sweep`: the
//! corrected Acutus, seven rudder angles, 300 s at dt = 0.01 s with RK4):
//!
//! - `scenario/*`: the seven cases without files (`simulate_all`), and with CSV and
//!   `summary.json` written into a temporary directory (`Scenario::run`), at the shipped
//!   decimation (10) and at decimation 1 (one row per step), which shows what the CSV costs;
//! - `run_length/*`: one case (35°) over 10³, 10⁴ and 10⁵ steps (throughput: steps);
//! - `sweep_cases/*`: 1, 2, 4 and 7 of the cases on the default thread pool (throughput: steps);
//! - `threads/*`: the seven cases in a pool of 1 and of 2 worker threads;
//! - `csv/*`: the CSV recorder alone, rows of the corrected Acutus's width (throughput: rows).
//!
//! `cargo bench --bench scenario -- --warm-up-time 1 --measurement-time 3`

use acutus::config::{Overrides, Source};
use acutus::fixtures;
use acutus::output::CsvRecorder;
use acutus::scenario::Scenario;
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;

/// Runs every case without files and checks that each completed.
fn simulate(sc: &Scenario) -> u64 {
    sc.simulate_all()
        .into_iter()
        .map(|r| r.expect("the shipped scenario runs").outcome.steps)
        .sum()
}

fn whole_scenario(c: &mut Criterion) {
    let sc = fixtures::turning_circle_sweep();
    let every_step = sc.clone().with_decimation(1).expect("a valid decimation");
    let tmp = tempfile::tempdir().expect("temporary directory");
    // A directory inside the temporary one, so its lock file (`.run.lock`) stays inside too.
    let dir = tmp.path().join("run");
    let mut g = c.benchmark_group("scenario");
    // One iteration is 210 000 steps (0.1-0.3 s): ten samples give a median.
    g.sample_size(10);
    g.bench_function("turning_circle_7x300s/simulate", |b| {
        b.iter(|| simulate(black_box(&sc)))
    });
    g.bench_function("turning_circle_7x300s/run_csv", |b| {
        b.iter(|| sc.run(&dir).expect("the shipped scenario runs"))
    });
    g.bench_function("turning_circle_7x300s/simulate_decimation_1", |b| {
        b.iter(|| simulate(black_box(&every_step)))
    });
    g.bench_function("turning_circle_7x300s/run_csv_decimation_1", |b| {
        b.iter(|| every_step.run(&dir).expect("the shipped scenario runs"))
    });
    g.finish();
}

/// The 35° case alone over `steps` steps of 0.01 s: the shipped sweep with its duration so set
/// (before validation, as every check must see it), and its last case kept.
fn one_case(steps: u64) -> Scenario {
    let path = fixtures::crate_dir().join("data/scenarios/turning-circle.toml");
    let text = std::fs::read_to_string(&path)
        .expect("the shipped turning-circle scenario")
        .replace(
            "duration_s = 300.0",
            &format!("duration_s = {:?}", steps as f64 * 0.01),
        );
    let mut sc = Scenario::from_source(&Source::from_text(&path, text), &Overrides::default())
        .expect("the shipped turning-circle scenario is valid");
    let last = sc.cases().len() - 1;
    let mut k = 0;
    sc.retain_cases(|_| {
        k += 1;
        k > last
    });
    assert_eq!(sc.total_steps(), steps);
    sc
}

fn run_length(c: &mut Criterion) {
    let mut g = c.benchmark_group("run_length");
    g.sample_size(10);
    for steps in [1_000u64, 10_000, 100_000] {
        let sc = one_case(steps);
        g.throughput(Throughput::Elements(steps));
        g.bench_with_input(
            BenchmarkId::new("turning_circle_35deg", steps),
            &sc,
            |b, sc| b.iter(|| simulate(black_box(sc))),
        );
    }
    g.finish();
}

fn sweep_cases(c: &mut Criterion) {
    let all = fixtures::turning_circle_sweep();
    let mut g = c.benchmark_group("sweep_cases");
    g.sample_size(10);
    for n in [1usize, 2, 4, 7] {
        let mut sc = all.clone();
        let mut k = 0;
        sc.retain_cases(|_| {
            k += 1;
            k <= n
        });
        g.throughput(Throughput::Elements(sc.total_steps()));
        g.bench_with_input(BenchmarkId::new("turning_circle_300s", n), &sc, |b, sc| {
            b.iter(|| simulate(black_box(sc)))
        });
    }
    g.finish();
}

fn threads(c: &mut Criterion) {
    let sc = fixtures::turning_circle_sweep();
    let mut g = c.benchmark_group("threads");
    g.sample_size(10);
    for n in [1usize, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .expect("thread pool");
        g.bench_with_input(
            BenchmarkId::new("turning_circle_7x300s", n),
            &sc,
            |b, sc| b.iter(|| pool.install(|| simulate(black_box(sc)))),
        );
    }
    g.finish();
}

fn csv(c: &mut Criterion) {
    const ROWS: usize = 10_000;
    let width = fixtures::ACUTUS_CSV_WIDTH;
    let rows = fixtures::csv_rows(ROWS, width);
    let extra: Vec<String> = (acutus::output::STATE_COLUMNS.len()..width)
        .map(|k| format!("c{k}"))
        .collect();
    let dir = tempfile::tempdir().expect("temporary directory");
    let dest = dir.path().join("rows.csv");
    let mut g = c.benchmark_group("csv");
    g.throughput(Throughput::Elements(ROWS as u64));
    g.bench_function(format!("write_{ROWS}_rows_of_{width}"), |b| {
        b.iter(|| {
            let mut rec = CsvRecorder::create(&dest, &extra).expect("create");
            for row in rows.chunks_exact(width) {
                rec.write_row(black_box(row)).expect("write");
            }
            rec.finish().expect("finish")
        })
    });
    g.finish();
}

criterion_group!(
    benches,
    whole_scenario,
    run_length,
    sweep_cases,
    threads,
    csv
);
criterion_main!(benches);
