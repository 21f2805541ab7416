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
    "$venv/bin/pip" install --quiet --disable-pip-version-check -r tests/python/requirements.txt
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
