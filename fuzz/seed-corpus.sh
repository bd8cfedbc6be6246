#!/usr/bin/env bash
# Seeds fuzz/corpus/<target>/ from the shipped data and the broken-input corpus:
#   vehicle_toml   data/vehicles/*/vehicle.toml, tests/data/bad/v-*.toml, tests/data/bad/vehicles/
#   scenario_toml  data/scenarios/**/*.toml (each also cut to 2 s), tests/data/bad/s-*.toml
#   table_csv      every CSV table under data/vehicles/ and tests/data/bad/tables/
# The targets read every vehicle as data/vehicles/acutus/vehicle.toml and every scenario as
# data/scenarios/fuzz.toml, so the relative paths a seed names (tables, `vehicle`) are rewritten
# to point from there at the file they meant. Existing corpus entries are kept.
set -euo pipefail
fuzz="$(cd "$(dirname "$0")" && pwd)"
root="$(dirname "$fuzz")"
cd "$root"

# seed FILE TARGET BASE: copies FILE into corpus/TARGET, rewriting each quoted relative path
# ending in .toml or .csv (resolved against FILE's directory) to be relative to BASE.
seed() {
    local file="$1" target="$2" base="$3" dir out line
    dir="$(dirname "$file")"
    out="$fuzz/corpus/$target/$(echo "${file#./}" | tr '/' '_')"
    mkdir -p "$fuzz/corpus/$target"
    : >"$out"
    while IFS= read -r line || [[ -n "$line" ]]; do
        if [[ "$line" =~ ^([[:space:]]*[a-z_]+[[:space:]]*=[[:space:]]*\")([^\"/][^\"]*\.(toml|csv))(\".*)$ ]]; then
            local rel
            rel="$(realpath -m --relative-to="$base" "$dir/${BASH_REMATCH[2]}")"
            line="${BASH_REMATCH[1]}${rel}${BASH_REMATCH[4]}"
        fi
        printf '%s\n' "$line" >>"$out"
    done <"$file"
}

count=0
for f in data/vehicles/*/vehicle.toml tests/data/bad/v-*.toml tests/data/bad/vehicles/*.toml; do
    seed "$f" vehicle_toml data/vehicles/acutus
    count=$((count + 1))
done
while IFS= read -r f; do
    seed "$f" scenario_toml data/scenarios
    count=$((count + 1))
    if [[ "$f" == data/scenarios/* ]]; then
        # A 2 s version of each shipped scenario: within the target's step budget, so that it
        # and its mutants are simulated, not only validated.
        short="$fuzz/corpus/scenario_toml/short_$(echo "$f" | tr '/' '_')"
        sed -E 's/^duration_s[[:space:]]*=.*/duration_s = 2.0/' \
            "$fuzz/corpus/scenario_toml/$(echo "$f" | tr '/' '_')" >"$short"
        count=$((count + 1))
    fi
done < <(find data/scenarios tests/data/bad -maxdepth 2 -name '*.toml' \
    \( -path 'data/scenarios/*' -o -name 's-*.toml' \) | sort)
mkdir -p "$fuzz/corpus/table_csv"
while IFS= read -r f; do
    cp "$f" "$fuzz/corpus/table_csv/$(echo "$f" | tr '/' '_')"
    count=$((count + 1))
done < <(find data/vehicles tests/data/bad/tables -name '*.csv' | sort)
echo "seeded $count files into $fuzz/corpus/{vehicle_toml,scenario_toml,table_csv}"
