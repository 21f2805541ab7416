#!/bin/sh
# Coverage of run.until's stops on the paper's system (issue 19, item 1;
# docs/accuracy.md, part 4). From the repository root:
#
#   sh examples/until_coverage.sh DIR [SEED ...]
#
# First a pilot per Lambda (seed 1, 40000 collisions per particle, every
# candidate name with an unreachable target, so it runs to the maximum and
# records each name's error, block size and plateau check), then one run
# per seed and Lambda with the targets below and a maximum of 60000 cpp.
# Seeds default to 1-8 (run seeds 101-108: independent of the pilot).
# Then: python3 examples/until_coverage.py DIR
# Costs (one core at load 3-6): pilot ~10 min; per seed ~1 min at 181.8 and
# 250, 4-7 min at 666.7. BIN: a release edisks, else built now.
set -e
dir=${1:?usage: until_coverage.sh DIR [SEED ...]}
shift
seeds=${*:-1 2 3 4 5 6 7 8}
if [ -z "$BIN" ]; then
    cargo build --release --bin edisks -q
    BIN=${CARGO_TARGET_DIR:-target}/release/edisks
fi
scene=scenes/ihshg.toml
common="--set observables.vx_pdf.enabled=false --set observables.fit.enabled=false
 --set observables.events.enabled=true --set run.relax_collisions_per_particle=1000
 --set run.until_min_collisions_per_particle=200"
targets() {
    case $1 in
        0.0055) echo 'run.until={ mean_height = 0.001, floor_power = 0.004, collision_rate = 0.003 }' ;;
        0.004) echo 'run.until={ floor_power = 0.004 }' ;;
        0.0015) echo 'run.until={ a_max = 0.015, mu = 0.005 }' ;;
    esac
}
all='run.until={ a_max = 1e-9, mu = 1e-9, mean_height = 1e-9, kinetic_energy_per_disk = 1e-9, collision_rate = 1e-9, floor_power = 1e-9, potential_energy_per_disk = 1e-9, temperature_x = 1e-9, flatness_at_h_amax = 1e-9 }'
mkdir -p "$dir/pilot" "$dir/cov"
for g in 0.0055 0.004 0.0015; do
    d=$dir/pilot/g$g
    [ -f "$d/summary.json" ] && continue
    rm -rf "$d"
    # shellcheck disable=SC2086
    "$BIN" run $scene --out "$d" -q --set "gravity={ g = $g }" --set run.seed=1 \
        $common --set "$all" --set run.production_collisions_per_particle=40000
done
for seed in $seeds; do
    for g in 0.0055 0.004 0.0015; do
        d=$dir/cov/g$g-s$seed
        [ -f "$d/summary.json" ] && continue
        rm -rf "$d"
        # shellcheck disable=SC2086
        "$BIN" run $scene --out "$d" -q --set "gravity={ g = $g }" \
            --set run.seed=$((100 + seed)) $common --set "$(targets $g)" \
            --set run.production_collisions_per_particle=60000
        echo "g=$g seed=$seed done"
    done
done
