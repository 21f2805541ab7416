#!/usr/bin/env bash
# Today's engine against an older one (default: commit 6428d61, the
# baseline of issue 19) in one run, as ratios. See docs/perf.md, "Sessions
# 11 and 12: engine candidates, measured".
#
#   benches/compare_engines.sh [EVENTS] [ROUNDS]
#
# OLD and NEW are `profile` example binaries (crates/engine/examples); the
# defaults assume the old one built in its own worktree and target dir:
#   git worktree add --detach /work/scratch/wt-6428 6428d61
#   (cd /work/scratch/wt-6428 && CARGO_TARGET_DIR=/work/scratch/wt-6428-target \
#      cargo build --release -p edisks-engine --example profile)
#   cargo build --release -p edisks-engine --example profile
# Each binary relaxes its own states (paper system 200 collisions per
# particle at Lambda = 181.8, 250, 666.7; elastic box N = 4000, 20; with
# BIG=1 also the box at N = 1e6, 2), then the two run EVENTS events from
# them alternately, ROUNDS times, the old one first in even rounds and the
# new one first in odd ones (ABBA: a load drifting within a round favours
# neither; give an even ROUNDS). Printed per case: the median events/s of
# each, NEW / OLD, and whether the final state hashes agree (they must: a
# change that keeps the trajectory keeps them).
set -euo pipefail
events=${1:-2000000}
rounds=${2:-6}
target=${CARGO_TARGET_DIR:-target}
OLD=${OLD:-/work/scratch/wt-6428-target/release/examples/profile}
NEW=${NEW:-$target/release/examples/profile}
dir=${STATES:-/tmp/compare-engines}
mkdir -p "$dir/old" "$dir/new"

cases=("column 181.8 200" "column 250 200" "column 666.7 200" "box 4000 20")
if [[ ${BIG:-0} == 1 ]]; then cases+=("box 1000000 2"); fi

median() { sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }

printf '%-18s %12s %12s %8s  %s\n' case old_ev/s new_ev/s new/old hashes
for c in "${cases[@]}"; do
  read -r kind param cpp <<<"$c"
  name="$kind-$param"
  for side in old new; do
    bin=$OLD; [[ $side == new ]] && bin=$NEW
    st="$dir/$side/$name.json"
    [[ -s $st ]] || "$bin" relax "$kind" "$param" "$cpp" "$st" 2>/dev/null
  done
  : >"$dir/old.rates"; : >"$dir/new.rates"
  for ((k = 0; k < rounds; k++)); do
    order="old new"; ((k % 2)) && order="new old"
    for side in $order; do
      bin=$OLD; [[ $side == new ]] && bin=$NEW
      out=$("$bin" run "$kind" "$param" "$dir/$side/$name.json" "$events")
      awk '/events\/s/ {print $1}' <<<"$out" >>"$dir/$side.rates"
      awk '/state hash/ {print $3}' <<<"$out" >"$dir/$side.hash"
    done
  done
  o=$(median <"$dir/old.rates"); n=$(median <"$dir/new.rates")
  same=differ; cmp -s "$dir/old.hash" "$dir/new.hash" && same=equal
  printf '%-18s %12.4g %12.4g %8.3f  %s\n' "$name" "$o" "$n" "$(awk -v a="$n" -v b="$o" 'BEGIN {print a / b}')" "$same"
done
