"""Tables of docs/accuracy.md part 4 from examples/until_coverage.sh's runs.

    python3 examples/until_coverage.py DIR [REFERENCE]

REFERENCE (default: the repository's data/paper-100k/points) holds the paper-length runs
(1e5 collisions per particle, 1-2 replicas per point) used as the
reference value of each estimate. Standard library only.
"""
import glob
import json
import math
import os
import statistics as st
import sys

LAMBDAS = {"0.0055": "181.8", "0.004": "250", "0.0015": "666.7"}
# Estimates blocked in base blocks of observables.block = 16 samples,
# whose block sizes counted those base blocks before commit d6cdfa9.
PROFILE = {"a_max", "flatness_max", "flatness_at_h_amax", "packing_fraction_at_h_fmax"}
PILOT_CPP = 40000


def chi2_sf(x, k):
    """P(chi^2_k >= x): 1 - the regularised lower gamma P(k/2, x/2), by its series."""
    a, h = k / 2, x / 2
    term = total = 1 / a
    n = 0
    while term > 1e-15 * total:
        n += 1
        term *= h / (a + n)
        total += term
    return 1 - math.exp(-h + a * math.log(h) - math.lgamma(a)) * total


def estimate(summary, name):
    if name in summary["estimates"]:
        e = summary["estimates"][name]
        return e["value"], e["error"]
    return summary[name], summary["errors"][name]


def reference(ref_dir, g, name):
    """Weighted mean of the replicas at g, and its error."""
    vals = [estimate(json.load(open(f)), name)
            for f in sorted(glob.glob(f"{ref_dir}/*-g{g}-r*/summary.json"))]
    w = [1 / e ** 2 for _, e in vals]
    mean = sum(wi * v for wi, (v, _) in zip(w, vals)) / sum(w)
    return mean, 1 / math.sqrt(sum(w)), len(vals)


def predicted(pilot, runs):
    """Lengths (cpp) the pilot predicts: by 1/sqrt(length) to the target,
    and by the rule's 32 blocks at the pilot's block size."""
    tau_per_cpp = pilot["sim_time"] / pilot["collisions_per_particle"]
    by_error = by_blocks = 0.0
    for name, e in runs[0]["until"]["estimates"].items():
        p = pilot["until"]["estimates"][name]
        target = e["target"] / abs(e["value"])
        c = p["error"] / abs(p["value"]) * math.sqrt(pilot["collisions_per_particle"])
        by_error = max(by_error, (c / target) ** 2)
        by_blocks = max(by_blocks, 32 * samples_per_block(pilot, name, p) / tau_per_cpp)
    return by_error, by_blocks


def samples_per_block(pilot, name, p):
    """The block size in samples. Profile estimates gave it in base blocks
    of 16 before d6cdfa9; the length the blocks cover tells which: at least
    half the production's samples in samples, about a sixteenth in base
    blocks."""
    if name not in PROFILE:
        return p["block_size"]
    interval = pilot["scene"]["run"]["sample_interval"]
    samples = (pilot["sim_time"] - pilot["production"]["start_time"]) / interval
    covered = p["block_size"] * p["blocks"]
    return p["block_size"] * (16 if covered < samples / 4 else 1)


def main():
    root = sys.argv[1]
    here = os.path.dirname(os.path.abspath(__file__))
    default = os.path.join(here, "..", "data", "paper-100k", "points")
    ref_dir = sys.argv[2] if len(sys.argv) > 2 else default
    print("| Lambda | runs | stopped by | cpp: median (range) | predicted: by error, by 32 blocks |")
    print("|---|---|---|---|---|")
    rows = []
    for g, lam in LAMBDAS.items():
        runs = [json.load(open(f)) for f in sorted(glob.glob(f"{root}/cov/g{g}-s*/summary.json"))]
        if len(runs) < 2:
            continue
        pilot = json.load(open(f"{root}/pilot/g{g}/summary.json"))
        cpp = sorted(r["collisions_per_particle"] for r in runs)
        by = {}
        for r in runs:
            by[r["until"]["stopped_by"]] = by.get(r["until"]["stopped_by"], 0) + 1
        pe, pb = predicted(pilot, runs)
        stops = ", ".join(f"{v} {k}" for k, v in sorted(by.items()))
        print(f"| {lam} | {len(runs)} | {stops} | {st.median(cpp):.0f} ({cpp[0]:.0f}-{cpp[-1]:.0f}) | {pe:.0f}, {pb:.0f} |")
        stopped = [r for r in runs if r["until"]["stopped_by"] == "accuracy"]
        for name in runs[0]["until"]["estimates"]:
            rows.append((lam, g, name, runs, "all"))
            if 1 < len(stopped) < len(runs):
                rows.append((lam, g, name, stopped, "accuracy stops"))
    print()
    print("| Lambda | estimate | runs | target | spread / quoted | chi^2/dof (p) | reference (1e5 cpp) | mean z^2 | \\|z\\| <= 1 | \\|z\\| <= 2 | within target of reference | plateau |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for lam, g, name, runs, which in rows:
        est = [r["until"]["estimates"][name] for r in runs]
        v = [e["value"] for e in est]
        err = [e["error"] for e in est]
        tgt = [e["target"] for e in est]
        n = len(v)
        ref, ref_err, nref = reference(ref_dir, g, name)
        z = [(a - ref) / math.hypot(b, ref_err) for a, b in zip(v, err)]
        w = [1 / b ** 2 for b in err]
        mw = sum(wi * a for wi, a in zip(w, v)) / sum(w)
        chi2 = sum(((a - mw) / b) ** 2 for a, b in zip(v, err)) / (n - 1)
        mean = st.mean(v)
        print(f"| {lam} | {name} | {which} ({n}) | {100 * tgt[0] / abs(v[0]):.2f} % "
              f"| {100 * st.stdev(v) / abs(mean):.3f} % / {100 * st.median(err) / abs(mean):.3f} % "
              f"| {chi2:.2f} ({chi2_sf(chi2 * (n - 1), n - 1):.2f}) | {ref:.5g} +- {100 * ref_err / abs(ref):.3f} % ({nref}) "
              f"| {st.mean(x * x for x in z):.2f} | {sum(abs(x) <= 1 for x in z)}/{n} "
              f"| {sum(abs(x) <= 2 for x in z)}/{n} "
              f"| {sum(abs(a - ref) <= t for a, t in zip(v, tgt))}/{n} "
              f"| {sum(e['plateau_check'] == 'reached' for e in est)}/{n} |")


if __name__ == "__main__":
    main()
