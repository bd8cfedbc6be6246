//! CSV lookup tables: any bytes are read with the column layouts the vehicle files use (surface
//! coefficients, thruster, rotor and throttle curves) and either extrapolation policy; a table
//! that loads is evaluated inside, at and beyond its breakpoints and at NaN and ±∞. Errors are
//! fine; a panic is a finding.

#![no_main]

use acutus::config::{XColumn, read_table};
use acutus::math::{Extrapolation, Table};
use libfuzzer_sys::fuzz_target;
use std::f64::consts::PI;
use std::path::Path;

const ALPHA: &[XColumn<'static>] = &[
    XColumn {
        name: "alpha_deg",
        to_si: PI / 180.0,
    },
    XColumn {
        name: "alpha_rad",
        to_si: 1.0,
    },
];
const VOLTS: &[XColumn<'static>] = &[XColumn {
    name: "voltage_v",
    to_si: 1.0,
}];
const SPEED: &[XColumn<'static>] = &[
    XColumn {
        name: "rotor_rpm",
        to_si: PI / 30.0,
    },
    XColumn {
        name: "rotor_rad_s",
        to_si: 1.0,
    },
];
const THROTTLE: &[XColumn<'static>] = &[XColumn {
    name: "throttle_pct",
    to_si: 1.0,
}];

/// The layouts of the tables a vehicle file names: x columns and value columns.
const LAYOUTS: &[(&[XColumn<'static>], &[&str])] = &[
    (ALPHA, &["cl", "cd"]),
    (VOLTS, &["thrust_n", "torque_n_m"]),
    (SPEED, &["thrust_n"]),
    (SPEED, &["torque_n_m"]),
    (THROTTLE, &["rotor_rpm"]),
];

fuzz_target!(|data: &[u8]| {
    // Reading a table builds the CSV parser's state machine, which dominates an execution: so
    // each input is read with the layouts whose x column it names (the first layout when it
    // names none, which exercises the header checks), and its length's parity picks the
    // extrapolation policy.
    let named: Vec<_> = LAYOUTS
        .iter()
        .filter(|(x, _)| x.iter().any(|c| contains(data, c.name.as_bytes())))
        .collect();
    let layouts = if named.is_empty() {
        vec![&LAYOUTS[0]]
    } else {
        named
    };
    let policy = if data.len().is_multiple_of(2) {
        Extrapolation::Clamp
    } else {
        Extrapolation::Linear
    };
    for (x, y) in layouts {
        if let Ok(table) = read_table(Path::new("fuzz.csv"), data, x, y, policy) {
            evaluate(&table);
        }
    }
});

fn contains(haystack: &[u8], needle: &[u8]) -> bool {
    haystack.windows(needle.len()).any(|w| w == needle)
}

/// Every column at the breakpoints, between them, beyond both ends and at non-finite x.
fn evaluate(table: &Table) {
    let xs = table.x();
    let (first, last) = (xs[0], xs[xs.len() - 1]);
    let span = last - first;
    let mut queries = vec![
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::MAX,
        f64::MIN,
        0.0,
        -0.0,
        first - span,
        last + span,
        first - 1.0,
        last + 1.0,
    ];
    queries.extend(xs.windows(2).flat_map(|w| [w[0], 0.5 * (w[0] + w[1])]));
    queries.push(last);
    for col in 0..table.columns().len() {
        std::hint::black_box(table.range(col));
        for &q in &queries {
            let c = table.locate(q);
            std::hint::black_box(table.value(c, col));
            std::hint::black_box(table.eval(col, q));
        }
    }
}
