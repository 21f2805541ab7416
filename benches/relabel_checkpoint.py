#!/usr/bin/env python3
"""Relabel the disks of an engine checkpoint: the same states in another
order, to measure what the order of the disk array costs at large N
(docs/perf.md, "Sessions 11 and 12: engine candidates, measured").

    benches/relabel_checkpoint.py IN.json OUT_PREFIX NX

writes OUT_PREFIX-row.json (disks sorted by their stored cell, row-major),
OUT_PREFIX-morton.json (by the Z-order of the cell's (cx, cy)) and
OUT_PREFIX-random.json (a fixed shuffle); ties keep the input order. NX is
the grid's cells per row (the box at N = 1e6, phi = 0.5: 1253). Python's
float repr and serde_json's parse round-trip every value: an unchanged
order restores to the same state hash. Refuses TC checkpoints, whose
last-collision times would need the same permutation.
"""
import json
import random
import sys


def morton(cell, nx):
    x, y = cell % nx, cell // nx
    z = 0
    for b in range(16):
        z |= ((x >> b) & 1) << (2 * b) | ((y >> b) & 1) << (2 * b + 1)
    return z


def main():
    src, prefix, nx = sys.argv[1], sys.argv[2], int(sys.argv[3])
    with open(src) as f:
        ck = json.load(f)
    if ck.get("last_collision") is not None:
        sys.exit("a TC checkpoint: its last_collision would need relabelling too")
    disks = ck["disks"]
    n = len(disks)
    shuffled = list(range(n))
    random.Random(12).shuffle(shuffled)
    orders = {
        "row": sorted(range(n), key=lambda i: disks[i]["cell"]),
        "morton": sorted(range(n), key=lambda i: morton(disks[i]["cell"], nx)),
        "random": shuffled,
    }
    # How far the input already is from row order.
    rank = {i: k for k, i in enumerate(orders["row"])}
    print("mean |row rank - index| of the input:", sum(abs(rank[i] - i) for i in range(n)) / n)
    for name, order in orders.items():
        ck["disks"] = [disks[i] for i in order]
        with open(f"{prefix}-{name}.json", "w") as f:
            json.dump(ck, f, separators=(",", ":"))


if __name__ == "__main__":
    main()
