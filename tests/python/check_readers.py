"""ASE and OVITO read edisks' files as edisks means them.

Usage: check_readers.py WORK (the folder tests/python/run.sh fills: runs
xyz, xyz-unwrapped and lammps of one scene and seed, trajectories every
4 tau). Every check compares a reader's numbers with edisks' own from an
independent path: the final state (state.json, delayed per-disk states
flown to the final time) or the other format's frames.
"""

import json
import math
import sys
from pathlib import Path

import numpy as np
import ase.io
from ase.calculators.lammps import convert
from ovito.io import import_file

work = Path(sys.argv[1])
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def final_from_state(run):
    """Positions and velocities at the final time, from state.json."""
    s = json.loads((run / "state.json").read_text())["payload"]
    g, w, now = s["g"], s["width"], s["local_time"]
    r, v = [], []
    for d in s["disks"]:
        dt = now - d["t"]
        x = (d["r"][0] + d["v"][0] * dt) % w
        y = d["r"][1] + d["v"][1] * dt - 0.5 * g * dt * dt
        r.append([x, y, 0.0])
        v.append([d["v"][0], d["v"][1] - g * dt, 0.0])
    return np.array(r), np.array(v), s["time_origin"] + now, w


# final.xyz with ASE, against the state.
run = work / "xyz"
r, v, t_end, width = final_from_state(run)
a = ase.io.read(run / "final.xyz")
check(len(a) == len(r), f"ASE reads final.xyz: {len(a)} disks")
dx = np.abs(a.get_positions() - r)
dx[:, 0] = np.minimum(dx[:, 0], width - dx[:, 0])
check(dx.max() < 1e-9, f"ASE positions = state flown to t_end (max diff {dx.max():.1e})")
check(np.abs(a.arrays["velo"] - v).max() < 1e-9, "ASE velocities = the state's")
check(list(a.arrays["id"]) == list(range(1, len(r) + 1)), "ASE ids 1..N")
check(bool(a.pbc[0]) and not a.pbc[1], f"ASE pbc {a.pbc} (x periodic, open column)")
check(abs(a.cell[0][0] - width) < 1e-12, f"ASE cell L_x = {a.cell[0][0]}")
check(abs(a.info["Time"] - t_end) < 1e-9 * t_end, f"ASE Time = {a.info['Time']}")
check(set(a.get_chemical_symbols()) == {"X"} and a.get_masses()[0] == 1.0, "species X, mass 1")

# The trajectory with ASE: frames every 4 tau.
frames = ase.io.read(run / "trajectory.xyz", index=":")
times = [f.info["Time"] for f in frames]
steps = np.diff(times)
check(len(frames) > 5 and np.allclose(steps, 4.0, rtol=0, atol=1e-9),
      f"ASE reads {len(frames)} trajectory frames 4 tau apart")

# Unwrapped: the same disks, x differing by whole box widths.
unwrapped = ase.io.read(work / "xyz-unwrapped" / "trajectory.xyz", index=":")
shift = (unwrapped[-1].get_positions() - frames[-1].get_positions())[:, 0] / width
check(np.abs(shift - np.round(shift)).max() < 1e-9 and np.abs(shift).max() >= 1,
      f"unwrapped x = wrapped x + k L_x (|k| up to {int(np.abs(shift).max())})")

# The LAMMPS dump with ASE: the same frames (same scene and seed). ASE
# reads a dump in LAMMPS's metal units and converts velocities; edisks'
# are reduced units, so undo ASE's conversion before comparing.
dump = ase.io.read(work / "lammps" / "trajectory.lammpstrj", index=":",
                   format="lammps-dump-text")
check(len(dump) == len(frames), f"ASE reads {len(dump)} LAMMPS frames")
last, ref = dump[-1], frames[-1]
order = np.argsort(last.arrays["id"]) if "id" in last.arrays else np.arange(len(last))
check(np.abs(last.get_positions()[order] - ref.get_positions()).max() < 1e-12,
      "ASE LAMMPS positions = extxyz positions")
vel = convert(last.get_velocities()[order], "velocity", "ASE", "metal")
check(np.abs(vel - ref.arrays["velo"]).max() < 1e-9, "ASE LAMMPS velocities = extxyz velocities")

# OVITO: both trajectories, headless.
for name, path in [("extxyz", run / "trajectory.xyz"),
                   ("LAMMPS", work / "lammps" / "trajectory.lammpstrj")]:
    p = import_file(str(path), multiple_frames=True)
    check(p.source.num_frames == len(frames), f"OVITO {name}: {p.source.num_frames} frames")
    d = p.compute(p.source.num_frames - 1)
    ids = np.array(d.particles["Particle Identifier"])
    pos = np.array(d.particles.positions)[np.argsort(ids)]
    check(np.abs(pos - ref.get_positions()).max() < 1e-12, f"OVITO {name} positions")
    velo = np.array(d.particles["Velocity"])[np.argsort(ids)]
    check(np.abs(velo - ref.arrays["velo"]).max() < 1e-12, f"OVITO {name} velocities")
    check(abs(d.cell[0, 0] - width) < 1e-12 and bool(d.cell.pbc[0]), f"OVITO {name} cell")
    check(np.allclose(d.particles["Radius"], 0.5), f"OVITO {name} radius 0.5")

if failures:
    print(f"{len(failures)} check(s) failed")
    sys.exit(1)
print("all reader checks passed")
