"""Blocking curves of the event series of a finished or checkpointed run:
the standard error of the mean at every block size, as the stop rule sees
them (docs/accuracy.md, part 4, floor_power).

    python3 examples/blocking_curves.py RUN_DIR [NAME ...]
    python3 examples/blocking_curves.py --replicas data/paper-100k/points

NAME: collision_rate, collision_loss_rate, floor_power, floor_hit_rate
(default: collision_loss_rate floor_power). Reads the JSON header of
RUN_DIR/checkpoint.bin (the events accumulator's block sums; the run needs
`[observables.events]`), and checks its means against RUN_DIR/summary.json
where there is one, so that a change of the layout fails here instead of
printing wrong curves. With --replicas, the replica pairs (-r0, -r1) of a
sweep folder: mean z^2 of floor_power's difference with its quoted errors,
and with hypot(loss error, |floor - loss|) in their place. Standard library
only.
"""
import glob
import json
import math
import os
import struct
import sys

# The event series' components (crates/observables/src/events.rs).
COMPONENTS = {"collision_rate": 0, "collision_loss_rate": 4, "floor_power": 5, "floor_hit_rate": 6}
K = 11


def header(path):
    with open(path, "rb") as f:
        if f.read(8) != b"EDISKSCK":
            sys.exit(f"{path}: not a binary edisks checkpoint")
        f.read(4)
        (tag,) = struct.unpack("<I", f.read(4))
        f.read(tag)
        (size,) = struct.unpack("<Q", f.read(8))
        return json.loads(f.read(size))


def levels(b, a):
    """(block size, blocks, error) of component a at every level with 2+ blocks."""
    tri = K * (K + 1) // 2
    diag = a * K - a * (a - 1) // 2  # index of (a, a) in the upper triangle
    out = []
    for level, n in enumerate(b["n"]):
        if n < 2:
            break
        s = b["sum"][level * K + a]
        c = b["cross"][level * tri + diag]
        var = max(c / n - (s / n) ** 2, 0.0)
        out.append((1 << level, n, math.sqrt(var / (n - 1))))
    return out


def replicas(points):
    def load(f):
        e = json.load(open(f))["estimates"]
        fp, loss = e["floor_power"], e["collision_loss_rate"]
        return fp["value"], fp["error"], math.hypot(loss["error"], fp["value"] - loss["value"])
    pts = {os.path.basename(os.path.dirname(f)): load(f)
           for f in sorted(glob.glob(os.path.join(points, "*", "summary.json")))}
    own, loss = [], []
    for name, (v0, o0, l0) in pts.items():
        if name.endswith("-r0") and name[:-1] + "1" in pts:
            v1, o1, l1 = pts[name[:-1] + "1"]
            own.append(((v0 - v1) / math.hypot(o0, o1)) ** 2)
            loss.append(((v0 - v1) / math.hypot(l0, l1)) ** 2)
    print(f"{len(own)} replica pairs: mean z^2 {sum(own) / len(own):.2f} with floor_power's errors, "
          f"{sum(loss) / len(loss):.2f} with the loss's")


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    if sys.argv[1] == "--replicas":
        return replicas(sys.argv[2])
    run = sys.argv[1]
    names = sys.argv[2:] or ["collision_loss_rate", "floor_power"]
    events = header(os.path.join(run, "checkpoint.bin"))["observables"].get("events")
    b = (events or {}).get("series")
    if b is None or b["k"] != K:
        sys.exit(f"{run}: no event series of {K} components (is [observables.events] on?)")
    mean = {x: b["shift"][a] + b["sum"][a] / b["n"][0] for x, a in COMPONENTS.items()}
    summary = os.path.join(run, "summary.json")
    if os.path.exists(summary):
        est = json.load(open(summary))["estimates"]
        for x in names:
            if abs(est[x]["value"] - mean[x]) > 1e-9 * abs(mean[x]):
                sys.exit(f"{x}: mean {mean[x]} here, {est[x]['value']} in summary.json: the layout changed")
    curves = {x: levels(b, COMPONENTS[x]) for x in names}
    print("block_size,blocks," + ",".join(f"{x}_rel_error" for x in names))
    for i, (size, n, _) in enumerate(curves[names[0]]):
        row = ",".join(f"{curves[x][i][2] / abs(mean[x]):.4e}" for x in names)
        print(f"{size},{n},{row}")


if __name__ == "__main__":
    main()
