#!/bin/sh
# Regenerates the figures shown in README.md and docs/reproduction.md. Each is what
# `acutus run SCENARIO --plot` writes for a shipped scenario, byte for byte.
# Run from the repository root after `cargo build --release`.
set -eu
acutus=${ACUTUS:-target/release/acutus}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

# figures SCENARIO FIGURE...: run SCENARIO (under data/scenarios) with --plot, copy the PNGs.
figures() {
    scenario=$1
    shift
    dir="$out/$(echo "$scenario" | tr / -)"
    "$acutus" run "data/scenarios/$scenario" -q -o "$dir" --plot
    for f in "$@"; do
        cp "$dir/plots/$f.png" docs/figures/
    done
}

figures icinco2019/zigzag.toml zigzag-icinco2019-heading zigzag-icinco2019-3d
figures icinco2019/turning-circle.toml turning-circle-icinco2019-diameter turning-circle-icinco2019-3d
figures water-to-air.toml water-to-air-states water-to-air-altitude
figures pitch.toml pitch-drift
