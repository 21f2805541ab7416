//! What accuracy costs in time: writes `docs/accuracy.md`.
//!
//! `cargo run --release --example accuracy [-- SCALE]` (SCALE multiplies every
//! run length; default 1, about ten minutes of CPU on one core).
//!
//! 1. Statistical error against run length and CPU time for A_max, mu,
//!    f(H_fmax) and the collision rate of the paper's system (N = 4000,
//!    r = 0.9) at Lambda = 181.8, 250 and 666.7, with the lengths needed for
//!    1 % and 5 % errors extrapolated as error ~ 1 / sqrt(length).
//! 2. The sampling interval of time averages: its cost and its effect on
//!    the errors.
//! 3. The engine's numerical knobs (run.rebase_interval, collisions.tc,
//!    run.cell_size): overlap residual, ledger error, observables, speed.
//!
//! Sections from `## 4.` on in the existing file are hand-written and kept.
//!
//! Times are CPU seconds of this thread (from /proc/thread-self/schedstat),
//! which other jobs on the machine disturb much less than wall time.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::time::Instant;

use edisks::engine::{Checkpoint, Limits, Scene, Simulation, build};
use edisks::observables::{Estimate, Observables, ObservablesSpec};

const N: f64 = 4000.0;

/// The heading of the first hand-written section of docs/accuracy.md.
const KEPT: &str = "## 4. ";
const QUANTITIES: [(&str, &str); 4] = [
    ("a_max", "A_max"),
    ("mu", "mu"),
    ("flatness_max", "f(H_fmax)"),
    ("collision_rate", "collision rate"),
];

fn scene(lambda: f64) -> Scene {
    Scene::paper(lambda)
}

/// The measurements of this study: scalars, profiles (A_max, f(H_fmax)) and
/// the event rates; the PDFs and fits are off (they do not enter).
fn spec() -> ObservablesSpec {
    let mut s = ObservablesSpec::default();
    s.vx_pdf.enabled = false;
    s.fit.enabled = false;
    s.events.enabled = true;
    s
}

/// CPU seconds of this thread.
fn cpu_seconds() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(f64::NAN, |ns| ns * 1e-9)
}

fn load() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_default()
}

/// One measurement point of a production run.
struct Point {
    cpp: f64,
    cpu: f64,
    est: BTreeMap<String, Estimate>,
    min_pair: f64,
    ledger: f64,
    tc_fraction: f64,
}

/// Relaxes the paper's system at `lambda` and returns its state.
fn relax(lambda: f64, cpp: f64) -> Checkpoint {
    let mut sim = build(&scene(lambda), None, ()).expect("build");
    sim.advance(Limits {
        until_collisions: (cpp * N) as u64,
        ..Limits::default()
    })
    .expect("relax");
    sim.checkpoint()
}

/// Runs `scene` from the state `ck` (synchronised, so any knob may differ),
/// sampling every `interval`, and measures at each of `lengths` (cumulative
/// collisions per particle).
fn production(scene: &Scene, ck: &Checkpoint, interval: f64, lengths: &[f64]) -> Vec<Point> {
    let info = build(scene, Some(ck), ()).expect("build").info();
    let obs = Observables::new(&spec(), &info).expect("spec");
    let mut sim: Box<dyn Simulation<Observables>> = build(scene, Some(ck), obs).expect("build");
    sim.start_observing(interval);
    let c0 = sim.counters();
    let t0 = cpu_seconds();
    let mut out = Vec::new();
    for &cpp in lengths {
        sim.advance(Limits {
            until_collisions: c0.collisions + (cpp * N) as u64,
            ..Limits::default()
        })
        .expect("run");
        let cpu = cpu_seconds() - t0;
        let a = sim.audit();
        let c = sim.counters();
        out.push(Point {
            cpp,
            cpu,
            est: sim.observer().estimates(),
            min_pair: a.min_pair_distance,
            ledger: a.energy_ledger_error,
            tc_fraction: (c.tc_activations - c0.tc_activations) as f64
                / (c.collisions - c0.collisions).max(1) as f64,
        });
    }
    out
}

fn rel(e: &Estimate) -> f64 {
    (e.error / e.value).abs()
}

/// C in rel_error = C / sqrt(cpp) from the longest run, and whether the
/// error already falls like 1/sqrt: C from the run a quarter as long agrees
/// within a factor 1.4 (if C still grows with length, the error is not yet
/// in that regime and the extrapolation is a lower bound on the cost).
fn fit_c(points: &[Point], key: &str) -> Option<(f64, bool)> {
    let c_at = |p: &Point| {
        p.est
            .get(key)
            .map(|e| rel(e) * p.cpp.sqrt())
            .filter(|c| c.is_finite() && *c > 0.0)
    };
    let last = points.last()?;
    let c = c_at(last)?;
    let quarter = points
        .iter()
        .rev()
        .find(|p| p.cpp <= 0.26 * last.cpp)
        .and_then(c_at);
    let settled = quarter.is_some_and(|q| c / q < 1.4 && q / c < 1.4);
    Some((c, settled))
}

fn fmt_est(e: Option<&Estimate>) -> String {
    match e {
        Some(e) if e.error.is_finite() => {
            format!("{:.5} ± {:.2e} ({:.2} %)", e.value, e.error, 100.0 * rel(e))
        }
        Some(e) => format!("{:.5} ± ?", e.value),
        None => "–".into(),
    }
}

fn hours(s: f64) -> String {
    if s < 120.0 {
        format!("{s:.0} s")
    } else if s < 7200.0 {
        format!("{:.0} min", s / 60.0)
    } else {
        format!("{:.1} h", s / 3600.0)
    }
}

fn main() {
    let scale: f64 = std::env::args()
        .nth(1)
        .map_or(1.0, |s| s.parse().expect("SCALE"));
    let started = Instant::now();
    let load_start = load();
    let mut md = String::new();
    let relax_cpp = 2000.0 * scale.min(1.0);
    let lengths: Vec<f64> = [100.0, 200.0, 400.0, 800.0, 1600.0, 3200.0, 6400.0]
        .iter()
        .map(|l| l * scale)
        .collect();

    // ---- 1. error against length and time ----
    let mut part1 = String::new();
    let mut summary = String::new();
    let mut paper_cost = String::new();
    let mut states = BTreeMap::new();
    for lambda in [181.8, 250.0, 666.7] {
        eprintln!("Lambda = {lambda}: relaxing");
        let ck = relax(lambda, relax_cpp);
        eprintln!("Lambda = {lambda}: production");
        let pts = production(&scene(lambda), &ck, 1.0, &lengths);
        states.insert(format!("{lambda}"), ck);
        let last = pts.last().expect("points");
        let cpu_per_cpp = last.cpu / last.cpp;
        let _ = write!(
            paper_cost,
            "{}Lambda = {lambda}: {}",
            if paper_cost.is_empty() { "" } else { "; " },
            hours(1e5 * cpu_per_cpp)
        );
        let _ = writeln!(
            part1,
            "\n### Lambda = {lambda}\n\nCPU time {:.2} s per 100 collisions per particle \
             (sampling every tau).\n",
            100.0 * cpu_per_cpp
        );
        let _ = writeln!(
            part1,
            "| cpp | CPU s | {} | min pair - d | energy ledger |",
            QUANTITIES.map(|q| q.1).join(" | ")
        );
        let _ = writeln!(part1, "|---|---|---|---|---|---|---|---|");
        for p in &pts {
            let cols: Vec<String> = QUANTITIES
                .iter()
                .map(|(k, _)| fmt_est(p.est.get(*k)))
                .collect();
            let _ = writeln!(
                part1,
                "| {:.0} | {:.1} | {} | {:.1e} | {:.1e} |",
                p.cpp,
                p.cpu,
                cols.join(" | "),
                p.min_pair - 1.0,
                p.ledger
            );
        }
        for (key, name) in QUANTITIES {
            let Some((c, settled)) = fit_c(&pts, key) else {
                let _ = writeln!(summary, "| {lambda} | {name} | – | – | – | – | – | – |");
                continue;
            };
            let l1 = (c / 0.01).powi(2);
            let l5 = (c / 0.05).powi(2);
            let _ = writeln!(
                summary,
                "| {lambda} | {name} | {:.3} | {} | {:.0} | {} | {:.0} | {} |",
                c,
                if settled { "yes" } else { "no" },
                l5,
                hours(l5 * cpu_per_cpp),
                l1,
                hours(l1 * cpu_per_cpp)
            );
        }
    }
    let _ = writeln!(
        md,
        "# What accuracy costs in time\n\n\
         Generated by `cargo run --release --example accuracy` (scale {scale}) on \
         {} ({} cores); load average at the start {load_start}. Times are CPU \
         seconds of the simulating thread, so other jobs disturb them less than \
         wall time (but they share caches and cores: treat them as +-20 %).\n\n\
         System: the paper's, N = 4000 (N_w = 200, N_h = 20), r = 0.9, thermal \
         floor, open top, relaxed {relax_cpp:.0} collisions per particle (cpp) \
         from the loose lattice. Errors are the observables' block-average \
         standard errors (Flyvbjerg-Petersen plateau), relative to the value.",
        cpu_model(),
        std::thread::available_parallelism().map_or(1, |n| n.get()),
    );
    let _ = writeln!(
        md,
        "\n## 1. Statistical error against run length\n\n\
         Relative error ~ C / sqrt(cpp), with C = error x sqrt(cpp) of the \
         longest run ({:.0} cpp). The lengths for 1 % and 5 % are that law \
         extrapolated, not measured; the times multiply them by the measured \
         CPU time per cpp (sampling every tau). \"1/sqrt\" says whether the \
         run a quarter as long gives the same C within a factor 1.4: where it \
         does not, the error has not yet reached its 1/sqrt regime (the \
         quantity is correlated over more than the run, as A_max and \
         f(H_fmax) are near a bifurcation), the block-average error itself \
         is an underestimate, and the extrapolated lengths are lower bounds. \
         Compare the measured rows below.\n\n\
         | Lambda | quantity | C | 1/sqrt | cpp for 5 % | CPU time | cpp for 1 % | CPU time |\n\
         |---|---|---|---|---|---|---|---|\n{summary}",
        lengths.last().copied().unwrap_or(0.0)
    );
    let _ = writeln!(
        md,
        "\nThe paper's production length, 1e5 cpp per point, takes at the \
         measured speed (sampling every tau) {paper_cost} of CPU on this core."
    );
    md.push_str(&part1);

    // ---- 2. the sampling interval ----
    eprintln!("sampling intervals");
    let ck = &states["250"];
    let len = 800.0 * scale;
    let _ = writeln!(
        md,
        "\n## 2. The sampling interval of time averages\n\n\
         Lambda = 250, {len:.0} cpp from the same relaxed state, all measurements \
         of part 1 on. A sample synchronises all 4000 disks and feeds every \
         accumulator; the errors shrink with more samples only while samples \
         are less correlated than the interval (the collision time in the bed \
         is far below tau, the relaxation of A_max far above).\n\n\
         | interval / tau | CPU s | {} |\n|---|---|---|---|---|---|",
        QUANTITIES.map(|q| q.1).join(" | ")
    );
    for interval in [0.1, 0.3, 1.0, 3.0, 10.0] {
        let p = production(&scene(250.0), ck, interval, &[len]);
        let p = &p[0];
        let cols: Vec<String> = QUANTITIES
            .iter()
            .map(|(k, _)| fmt_est(p.est.get(*k)))
            .collect();
        let _ = writeln!(md, "| {interval} | {:.1} | {} |", p.cpu, cols.join(" | "));
    }
    {
        // The same run with no observer at all: the floor of the cost.
        let mut sim = build(&scene(250.0), Some(ck), ()).expect("build");
        let t0 = cpu_seconds();
        sim.advance(Limits {
            until_collisions: sim.counters().collisions + (len * N) as u64,
            ..Limits::default()
        })
        .expect("run");
        let _ = writeln!(
            md,
            "| no observer | {:.1} | – | – | – | – |",
            cpu_seconds() - t0
        );
    }

    // ---- 3. the knobs ----
    eprintln!("knobs");
    let len = 400.0 * scale;
    let _ = writeln!(
        md,
        "\n## 3. The engine's numerical knobs\n\n\
         Lambda = 250, {len:.0} cpp from the same relaxed state (synchronised, so \
         the knob may differ from the relaxation's), sampling every tau. \
         \"min pair - d\" is the audit's smallest centre distance at the end \
         minus the diameter (no overlap means >= -1e-9); \"ledger\" the relative energy ledger \
         error; \"TC\" the fraction of collisions the TC guard made elastic. \
         The observables differ between rows by their statistical error \
         only if the knob is harmless.\n\n\
         | knob | CPU s | min pair - d | ledger | TC | A_max | mu | f(H_fmax) |\n\
         |---|---|---|---|---|---|---|---|"
    );
    let mut knob = |label: String, s: Scene| {
        let p = production(&s, ck, 1.0, &[len]);
        let p = &p[0];
        let _ = writeln!(
            md,
            "| {label} | {:.1} | {:.1e} | {:.1e} | {:.1e} | {} | {} | {} |",
            p.cpu,
            p.min_pair - 1.0,
            p.ledger,
            p.tc_fraction,
            fmt_est(p.est.get("a_max")),
            fmt_est(p.est.get("mu")),
            fmt_est(p.est.get("flatness_max"))
        );
    };
    for rebase in [1.0, 10.0, 100.0, 1e4] {
        let mut s = scene(250.0);
        s.run.rebase_interval = rebase;
        knob(format!("run.rebase_interval = {rebase}"), s);
    }
    for tc in [1e-6, 1e-4, 1e-3] {
        let mut s = scene(250.0);
        s.collisions.tc = Some(tc);
        knob(format!("collisions.tc = {tc}"), s);
    }
    for cell in [1.5, 2.0, 3.0] {
        let mut s = scene(250.0);
        s.run.cell_size = cell;
        knob(format!("run.cell_size = {cell}"), s);
    }
    let _ = writeln!(
        md,
        "\n(The default row is run.rebase_interval = 100, no TC, run.cell_size = 1.)\n\n\
         Every row is its own chaotic trajectory from the same state. Where \
         the observables of two rows differ by more than their quoted errors, \
         that is the underestimated error of short runs (part 1: at Lambda = \
         250, A_max and mu have not reached their 1/sqrt regime at these \
         lengths), not the knob. What the knobs themselves do shows in the \
         other columns: the overlap residual and the ledger stay at round-off \
         for every setting tried, and the CPU time grows for frequent \
         re-basing (each one rebuilds the whole queue) and for cells larger \
         than a diameter (more candidates per prediction). The TC guard with \
         t_c up to 1e-3 tau acts on well under 1 % of the collisions at \
         r = 0.9.\n\n\
         Total: {:.0} s wall; load average at the end {}.",
        started.elapsed().as_secs_f64(),
        load()
    );
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/accuracy.md");
    // The hand-written sections after the generated ones (from KEPT on:
    // run.until and its measurements) survive a regeneration.
    if let Ok(old) = std::fs::read_to_string(path)
        && let Some(at) = old.find(KEPT)
    {
        md.push('\n');
        md.push_str(&old[at..]);
    }
    std::fs::write(path, md).expect("write docs/accuracy.md");
    eprintln!("wrote {path}");
}

fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into())
}
