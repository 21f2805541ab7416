#!/usr/bin/env bash
# Real tools read what edisks writes: ASE and OVITO (from PyPI, in a
# virtual environment this script makes under target/) read final.xyz, a
# trajectory in both formats and a LAMMPS dump, and their numbers are
# compared with edisks' own (state.json, an independent path).
#
#   bash tests/python/run.sh [EDISKS_BINARY]
#
# Default binary: target/debug/edisks (built here if missing).
set -euo pipefail
cd "$(dirname "$0")/../.."
bin="${1:-target/debug/edisks}"
[ -x "$bin" ] || cargo build --bin edisks
venv=target/python-venv
if ! "$venv/bin/python" -c "import ase, ovito" 2>/dev/null; then
    rm -rf "$venv"
    # Debian's python3 lacks venv without python3-venv.
    python3 -m venv "$venv" 2>/dev/null || {
        apt-get install -y -q python3-venv > /dev/null && python3 -m venv "$venv"
    }
    # The venv takes ~0.9 GB (OVITO 259 MB, PySide6 246 MB, SciPy for
    # ASE 113 MB), and pip downloads ~0.3 GB of wheels into $TMPDIR on the
    # way: a wheel cache would keep them. One CI run ran out of disk here:
    # say so plainly when the disk is too small (a warning only).
    need_mb=1500
    free_mb=$(df -Pm target 2> /dev/null | awk 'NR == 2 { print $4 }') || free_mb=
    if [ -n "$free_mb" ] && [ "$free_mb" -lt "$need_mb" ]; then
        echo "tests/python/run.sh: $free_mb MB free under target/, ASE and OVITO need about $need_mb MB" >&2
    fi
    "$venv/bin/pip" install --quiet --no-cache-dir --disable-pip-version-check \
        -r tests/python/requirements.txt
fi
work=target/python-check
rm -rf "$work" && mkdir -p "$work"
scene="$work/small.toml"
cat > "$scene" <<'TOML'
[box]
width = 10
layers = 3

[gravity]
lambda = 25

[collisions]
restitution = 0.9

[run]
seed = 7
relax_collisions_per_particle = 20
production_collisions_per_particle = 100
sample_interval = 2.0
TOML
for run in "xyz extxyz true" "xyz-unwrapped extxyz false" "lammps lammps true"; do
    set -- $run
    "$bin" run "$scene" --out "$work/$1" -q \
        --set "output.trajectory={ interval = 4.0, format = \"$2\", wrap = $3 }" > /dev/null
done
"$venv/bin/python" tests/python/check_readers.py "$work"
# Configurations in: ASE writes a start (positions only, as a user's
# structure usually is: a loose lattice of 30 disks, 1.2 d apart; ASE's
# 8 decimals would round touching disks into overlap, which edisks
# refuses), edisks starts from it, and its first frame is that
# configuration.
"$venv/bin/python" - "$work" <<'PY'
import sys
import ase
import ase.io
pos = [[0.6 + 1.2 * (k % 8), 0.7 + 1.2 * (k // 8), 0.0] for k in range(30)]
a = ase.Atoms("X30", positions=pos, cell=[10.0, 40.0, 1.0], pbc=[True, False, False])
ase.io.write(sys.argv[1] + "/ase-start.xyz", a, format="extxyz")
PY
"$bin" run "$scene" --out "$work/from-ase" -q \
    --set 'start={ kind = "xyz", file = "ase-start.xyz" }' \
    --set run.relax_collisions_per_particle=0 \
    --set 'output.trajectory={ interval = 4.0 }' > /dev/null
"$venv/bin/python" - "$work" <<'PY'
import sys
import numpy as np
import ase.io
w = sys.argv[1]
given = ase.io.read(w + "/ase-start.xyz")
first = ase.io.read(w + "/from-ase/trajectory.xyz", index=0)
d = np.abs(first.get_positions() - given.get_positions()).max()
print(("ok   " if d < 1e-12 else "FAIL ") + f"a run started from ASE's file begins there (max diff {d:.1e})")
sys.exit(0 if d < 1e-12 else 1)
PY
