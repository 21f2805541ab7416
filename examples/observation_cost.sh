#!/bin/sh
# Instructions of production with and without the study's observables on
# the points of scenes/sweeps/paper-100k.toml (issue 19, item 2), counted by
# callgrind (repeatable on a loaded machine). From the repository root:
#
#   sh examples/observation_cost.sh DIR [RELAX_CPP [PROD_CPP [G ...]]]
#
# Relaxes each point RELAX_CPP (default 100) collisions per particle once
# (kept in DIR), then for each case prints: g, case, instructions of the
# production (PROD_CPP per particle, default 20), the state hash.
# CASES="engine all" runs only those cases; WARM=W first runs W cpp of the
# production unmeasured (same trajectory in every case), so that the count
# is of the production under way rather than of its start.
set -e
dir=${1:?usage: observation_cost.sh DIR [RELAX_CPP [PROD_CPP [G ...]]]}
relax=${2:-100}
prod=${3:-20}
shift $(( $# < 3 ? $# : 3 ))
gs=${*:-0.04 0.01 0.0055 0.004 0.0025 0.0015 0.0011}
# BIN: a binary built before (e.g. a copy of the old one), else built now.
if [ -z "$BIN" ]; then
    cargo build --release --example observation_cost -q
    BIN=${CARGO_TARGET_DIR:-target}/release/examples/observation_cost
fi
bin=$BIN
mkdir -p "$dir"
for g in $gs; do
    [ -f "$dir/g$g.json" ] || "$bin" prepare "$dir" "$relax" "$g"
done
for g in $gs; do
    for case in ${CASES:-$("$bin" cases "$g")}; do
        out=$dir/cg.$g.$case
        valgrind --tool=callgrind --callgrind-out-file="$out" \
            --toggle-collect='*observation_cost*measured*' \
            "$bin" run "$dir" "$g" "$case" "$prod" ${WARM:-0} > "$out.txt" 2> "$out.err"
        ir=$(sed -n 's/^summary: *//p;s/^totals: *//p' "$out" | head -1)
        hash=$(sed -n 's/.*state hash \([0-9a-f]*\).*/\1/p' "$out.txt")
        echo "$g $case $ir $hash"
    done
done
