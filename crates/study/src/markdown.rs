//! The reproduction report (docs/reproduction.md), generated from a sweep:
//! the study's size and cost, the phases and transitions, and for each
//! figure our plot, the paper's statement (from `paper.rs`) and our numbers
//! beside it with a verdict. Nothing in it is typed by hand.

use std::fmt::Write as _;
use std::path::{Component, Path, PathBuf};

use crate::merge::Merged;
use crate::paper::{self, reference};
use crate::phases::{self, Phase, Phases};
use crate::plot::Figure;
use crate::plot::figures::rate_fit;
use crate::points_data::{Group, SweepData};
use crate::segmented_spectrum::segmented_peak;
use crate::table::Table;

/// `to` relative to the folder `from` (both relative to the working folder
/// or absolute), for links.
pub fn relative(from: &Path, to: &Path) -> PathBuf {
    let abs = |p: &Path| {
        let p = if p.is_absolute() {
            p.to_path_buf()
        } else {
            std::env::current_dir().unwrap_or_default().join(p)
        };
        let mut out = PathBuf::new();
        for c in p.components() {
            match c {
                Component::CurDir => {}
                Component::ParentDir => {
                    out.pop();
                }
                c => out.push(c),
            }
        }
        out
    };
    let (f, t) = (abs(from), abs(to));
    let fc: Vec<_> = f.components().collect();
    let tc: Vec<_> = t.components().collect();
    let common = fc.iter().zip(&tc).take_while(|(a, b)| a == b).count();
    let mut out = PathBuf::new();
    for _ in common..fc.len() {
        out.push("..");
    }
    for c in &tc[common..] {
        out.push(c);
    }
    out
}

fn pm(m: Merged) -> String {
    num_err(m.mean, m.error)
}

/// `v ± e` with the error to two significant digits.
pub fn num_err(v: f64, e: f64) -> String {
    if !v.is_finite() {
        return "n/a".into();
    }
    if !(e.is_finite() && e > 0.0) {
        return sig(v, 4);
    }
    let digits = (-(e.log10().floor()) + 1.0).max(0.0) as usize;
    format!("{v:.digits$} ± {e:.digits$}")
}

fn sig(v: f64, n: i32) -> String {
    if !v.is_finite() {
        return "n/a".into();
    }
    if v == 0.0 {
        return "0".into();
    }
    let d = (n - 1 - v.abs().log10().floor() as i32).max(0) as usize;
    format!("{v:.d$}")
}

/// Agreement of ours (with error) and the paper's number: within two
/// standard errors or within `tol` relative (the paper gives 2-3 digits
/// and no error).
fn verdict(ours: Merged, paper: f64, tol: f64) -> String {
    if !ours.mean.is_finite() {
        return "not measured".into();
    }
    let d = ours.mean - paper;
    let z = if ours.error.is_finite() && ours.error > 0.0 {
        d / ours.error
    } else {
        f64::NAN
    };
    let rel = d / paper;
    let z_txt = if z.is_finite() {
        format!("{z:+.1} σ, ")
    } else {
        String::new()
    };
    let how = if z.abs() <= 2.0 {
        "**agrees** (within 2σ: "
    } else if rel.abs() <= tol {
        "**agrees** (within the paper's precision, taken as ±"
    } else {
        "**disagrees** ("
    };
    let tol_txt = if how.contains('±') {
        format!("{:.0} %: ", 100.0 * tol)
    } else {
        String::new()
    };
    format!("{how}{tol_txt}{z_txt}{:+.0} %)", 100.0 * rel)
}

fn at(data: &SweepData, l: f64, key: &str) -> Merged {
    data.at_lambda(l).map_or(
        Merged {
            mean: f64::NAN,
            error: f64::NAN,
            count: 0,
        },
        |g| g.get(key),
    )
}

fn quote(key: &str) -> String {
    let r = reference(key);
    format!("> *Paper ({})*: {}.\n\n", r.source, r.statement)
}

fn image(
    out: &mut String,
    figs: &[Figure],
    md: &Path,
    fig_dir: &Path,
    name: &str,
    alt: &str,
) -> bool {
    let Some(fig) = figs.iter().find(|f| f.name == name) else {
        let _ = writeln!(
            out,
            "*(figure {name} not drawn: its data are not in this sweep)*\n"
        );
        return false;
    };
    let rel = relative(
        md.parent().unwrap_or(Path::new("")),
        &fig_dir.join(format!("{name}.png")),
    );
    let svg = rel.with_extension("svg");
    if fig.vector {
        let _ = writeln!(
            out,
            "![{alt}]({}) ([SVG]({}))\n",
            rel.display(),
            svg.display()
        );
    } else {
        let _ = writeln!(out, "![{alt}]({})\n", rel.display());
    }
    true
}

fn run_params(data: &SweepData) -> (f64, f64, f64) {
    let s = &data.groups.first().map(|g| &g.first().summary);
    let Some(s) = s else {
        return (f64::NAN, f64::NAN, f64::NAN);
    };
    let relax = s["scene"]["run"]["relax_collisions_per_particle"]
        .as_f64()
        .unwrap_or(f64::NAN);
    let prod = s["scene"]["run"]["production_collisions_per_particle"]
        .as_f64()
        .unwrap_or(f64::NAN);
    let r = s["scene"]["collisions"]["restitution"]
        .as_f64()
        .unwrap_or(f64::NAN);
    (relax, prod, r)
}

fn study(out: &mut String, data: &SweepData) {
    let m = &data.manifest;
    let (relax, prod, r) = run_params(data);
    let runs: Vec<&crate::points_data::Run> = data.groups.iter().flat_map(|g| &g.runs).collect();
    let wall: Vec<f64> = runs
        .iter()
        .filter_map(|r| r.scalars.get("wall_seconds").map(|v| v.0))
        .collect();
    let cps: Vec<f64> = runs
        .iter()
        .filter_map(|r| r.scalars.get("collisions_per_second").map(|v| v.0))
        .collect();
    let cpp: Vec<f64> = runs
        .iter()
        .filter_map(|r| r.scalars.get("collisions_per_particle").map(|v| v.0))
        .collect();
    // (Lambda, collisions/s) of the slowest and the fastest point.
    let rates: Vec<(f64, f64)> = data
        .groups
        .iter()
        .flat_map(|g| {
            g.runs.iter().filter_map(move |r| {
                r.scalars
                    .get("collisions_per_second")
                    .map(|v| (g.lambda, v.0))
            })
        })
        .collect();
    let slowest = rates.iter().copied().min_by(|a, b| a.1.total_cmp(&b.1));
    let fastest = rates.iter().copied().max_by(|a, b| a.1.total_cmp(&b.1));
    let extremes = match (slowest, fastest) {
        (Some(s), Some(f)) => format!(
            " (slowest at Λ = {:.1}, fastest at Λ = {:.1}; the rate includes every observable the point measures)",
            s.0, f.0
        ),
        _ => String::new(),
    };
    let total: f64 = wall.iter().sum();
    // Elapsed: from the earliest start (summary time minus its wall time)
    // to the last summary written.
    let stamps: Vec<(f64, f64)> = runs
        .iter()
        .filter_map(|r| {
            let t = crate::pack::summary_written(&r.dir)?;
            Some((t - r.scalars.get("wall_seconds")?.0, t))
        })
        .collect();
    let elapsed = stamps.iter().map(|s| s.1).fold(f64::NEG_INFINITY, f64::max)
        - stamps.iter().map(|s| s.0).fold(f64::INFINITY, f64::min);
    let mn = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
    let mx = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let lams: Vec<f64> = data.groups.iter().map(|g| g.lambda).collect();
    let _ = writeln!(out, "## The study\n");
    let _ = writeln!(
        out,
        "- System: N = {} disks, L_x = N_w = {} d (N_h = {:.0}), restitution r = {}, thermal floor at T_w = 1, open top; reduced units d = m = kT_w = 1, τ = √(m d²/kT_w), Λ = 1/g.",
        m.n,
        m.width,
        m.n as f64 / m.width,
        r
    );
    let (w_lo, w_hi) = data.point_widths();
    if w_lo < w_hi {
        let _ = writeln!(
            out,
            "- The points differ in L_x ({w_lo} to {w_hi} d): each point's scalars (the correlation's minimum against its own L_x/2, which the phase rule reads) use its own L_x; the text and figures that need one L_x use the base scene's ({} d) and are for its points only.",
            m.width
        );
    }
    let _ = writeln!(
        out,
        "- Sweep: {} values of Λ from {:.1} to {:.1} (`{}` over {}), {} replica(s) each{}; {} points finished, {} not. Seeds: {}.",
        data.groups.len(),
        mn(&lams),
        mx(&lams),
        m.sweep.param,
        m.sweep.scene.display(),
        m.sweep.replicas,
        more_replicas(&m.sweep),
        runs.len(),
        data.unfinished,
        m.seed_rule
    );
    let paper_len = reference("run_length").value;
    let _ = writeln!(
        out,
        "- Run length: relaxation {relax:.0} collisions per particle (nothing measured), then production {:.0} collisions per particle (measured: {:.0} to {:.0}). The paper ran {paper_len:.0} per particle after relaxation: ours are {:.1} % of that, {:.1} times shorter, so our statistical errors are about √{:.1} = {:.1} times the paper's (for the same correlation times).",
        prod,
        mn(&cpp),
        mx(&cpp),
        100.0 * prod / paper_len,
        paper_len / prod,
        paper_len / prod,
        (paper_len / prod).sqrt()
    );
    let _ = writeln!(
        out,
        "- Cost on the machine that ran the sweep (wall times: they depend on its cores and on what else it ran): {:.0} s elapsed for the sweep, {:.0} s of wall time summed over points ({:.2} core-hours), {:.0} to {:.0} s per point, {:.2e} to {:.2e} disk-disk collisions per second per point{extremes}. The paper's length would take about {:.0} core-hours at these speeds.",
        elapsed,
        total,
        total / 3600.0,
        mn(&wall),
        mx(&wall),
        mn(&cps),
        mx(&cps),
        total / 3600.0 * (relax + paper_len) / (relax + prod)
    );
    let _ = writeln!(
        out,
        "- Statistical errors: every time average is sampled on a uniform time grid and its standard error comes from Flyvbjerg-Petersen block averaging (plateau rule; docs/observables.md); ratios (μ, f, T) by the delta method. Replicas of one Λ are merged by the larger of the combined block error √(Σe²)/K and the spread s/√K. Errors are 1σ.\n"
    );
}

fn phase_section(out: &mut String, data: &SweepData, ph: &Phases) {
    let _ = writeln!(out, "## Phases and transition points\n");
    let _ = writeln!(
        out,
        "Rule (crates/study/src/phases.rs): CP below the onset, fluidized from it on; the onset is the lowest Λ with f(H_fmax) − 2σ > {} (between the CP level, 3 to 7, and the LFP level, about 20: the paper's \"sharp rise of f ... is clear evidence of the appearance of the fluidized holes\"; the exponential PDF's 6 is reached inside CP near the transition, and f falls again in GTP as the layer dissolves, so it marks the onset only). A fluidized point is GTP if C_vxvx(R)/C_vxvx(0) at H_Amax has its minimum over 0 < R ≤ L_x/2 at R ≥ {} L_x/2 and that minimum is negative (no negative minimum inside the range, C(L_x/2) < 0: Sec. III.D, IV.C), else LFP. Each transition is bracketed by the last point of the lower phase below the first point of the upper phase, and the first point from which all higher points are in the upper phase (points of both phases inside the bracket, from noise near the transition, widen it: then the estimate is its middle and the uncertainty half its width); otherwise the estimate interpolates the signal's crossing of its threshold (log f for CL, the position of the minimum for LG); the uncertainty is half the bracket or the shift of the crossing when the signals move by 1σ, whichever is larger. Cross-check: the breaks of the best three-segment piecewise-linear least-squares fit of A_max(Λ) and of μ(Λ) (the paper's cusps).\n",
        phases::F_THRESHOLD,
        phases::ARGMIN_THRESHOLD
    );
    let _ = writeln!(
        out,
        "| Λ | phase | f(H_fmax) | holes per sample | holes fraction | longest hole (τ) | C(L_x/2)/C(0) | R_min/(L_x/2) | A_max | μ |\n|---|---|---|---|---|---|---|---|---|---|"
    );
    for (g, p) in data.groups.iter().zip(&ph.phase) {
        let _ = writeln!(
            out,
            "| {:.1} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            g.lambda,
            p.name(),
            pm(g.get("flatness_max")),
            pm(g.get("holes_count_mean")),
            pm(g.get("holes_fraction_mean")),
            sig(g.get("hole_lifetime_max").mean, 3),
            pm(g.get("vx_corr_half")),
            sig(g.get("vx_corr_argmin_over_half").mean, 2),
            pm(g.get("a_max")),
            pm(g.get("mu")),
        );
    }
    out.push('\n');
    let tr = |t: Option<phases::Transition>| {
        t.map_or("not found in this sweep".to_string(), |t| {
            format!(
                "{:.0} ± {:.0} (between Λ = {:.1} and {:.1})",
                t.estimate, t.error, t.below, t.above
            )
        })
    };
    let cmp = |t: Option<phases::Transition>, p: f64| {
        t.map_or(String::new(), |t| {
            let z = (t.estimate - p) / t.error;
            format!(
                "; paper {p}: {}",
                if z.abs() <= 1.0 {
                    "**agrees** (within our uncertainty)".to_string()
                } else {
                    format!("**disagrees** ({z:+.1} uncertainties)")
                }
            )
        })
    };
    let _ = writeln!(
        out,
        "- Λ_CL (CP → LFP): {}{}.",
        tr(ph.cl),
        cmp(ph.cl, paper::LAMBDA_CL)
    );
    let _ = writeln!(
        out,
        "- Λ_LG (LFP → GTP): {}{}.",
        tr(ph.lg),
        cmp(ph.lg, paper::LAMBDA_LG)
    );
    let cusp = |c: Option<(f64, f64)>| {
        c.map_or("n/a".to_string(), |(a, b)| format!("Λ = {a:.1} and {b:.1}"))
    };
    let _ = writeln!(
        out,
        "- Cusps (three-segment fits): A_max at {}, μ at {}; the paper sees cusps of both at Λ ≈ {} and {}.",
        cusp(ph.cusps_a),
        cusp(ph.cusps_mu),
        reference("cusp_cl").value,
        reference("cusp_lg").value
    );
    out.push_str(&lg_signals_text(data, ph));
    out.push_str(&replica_agreement(data));
    let _ = writeln!(
        out,
        "- The C(R) rule depends on N_w: at Λ = 454.5 the minimum of C/C(0) lies at R ≈ 80-110 d, just beyond L_x/2 = 100 at N_w = 200 (read GTP) and inside L_x/2 = 200 at N_w = 400 (read LFP; `scenes/sweeps/correlation-size.toml`, docs/observables.md). So the rule finds where the velocity pattern outgrows half the box, and Λ_LG from it moves with N_w; the other signals above do not depend on that reading."
    );
    if !ph.out_of_order.is_empty() {
        let _ = writeln!(
            out,
            "- Out of order (a lower phase above a higher one; noise near a transition or a rule that does not fit): Λ = {}.",
            ph.out_of_order
                .iter()
                .map(|l| format!("{l:.1}"))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    out.push('\n');
}

fn groups_in<'a>(data: &'a SweepData, ph: &Phases, phase: Phase) -> Vec<&'a Group> {
    data.groups
        .iter()
        .zip(&ph.phase)
        .filter(|(_, p)| **p == phase)
        .map(|(g, _)| g)
        .collect()
}

/// The report.
pub fn report(
    sizes: &[SweepData],
    data: &SweepData,
    ph: &Phases,
    figs: &[Figure],
    md: &Path,
    fig_dir: &Path,
    command: &str,
) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "# Reproduction of M. Isobe, \"Bifurcations of a driven granular system under gravity\"\n\n\
         *Generated by `{command}` from the sweep in `{}` ({}); do not edit: re-run the command. \
         The paper's numbers come from crates/study/src/paper.rs, with their sections.*\n",
        data.dir.display(),
        data.manifest.program
    );
    study(&mut o, data);
    phase_section(&mut o, data, ph);
    let _ = writeln!(o, "## Figures\n");

    // Fig. 1
    let _ = writeln!(o, "### Fig. 1: A_max and μ against Λ\n");
    image(&mut o, figs, md, fig_dir, "fig01-amax-mu", "A_max and mu");
    o.push_str(&quote("a_at_lg"));
    o.push_str(&quote("cusp_cl"));
    let a = at(data, 357.1, "a_max");
    let _ = writeln!(
        o,
        "Ours: A_max(357.1) = {} against 0.48: {}. μ(357.1) = {}. Cusps: see the phase section (A_max breaks at {}).\n",
        pm(a),
        verdict(a, 0.48, 0.1),
        pm(at(data, 357.1, "mu")),
        ph.cusps_a
            .map_or("n/a".into(), |(x, y)| format!("{x:.1} and {y:.1}"))
    );

    // Fig. 2
    let _ = writeln!(
        o,
        "### Fig. 2: snapshots (Λ = 181.8, 250, 666.7; 100 τ apart)\n"
    );
    for t in ["a", "b", "c"] {
        image(
            &mut o,
            figs,
            md,
            fig_dir,
            &format!("fig02{t}-snapshots"),
            "snapshots",
        );
    }
    let _ = writeln!(
        o,
        "Disks drawn to scale (diameter 1, equal aspect), positions at the start of production and 100 τ and 200 τ later (from the displacement tables). The paper: a nearly close-packed bed with collective surface motion at 181.8 (CP), one hole blowing fast disks up at 250 (LFP), a destroyed layer with large density fluctuations at 666.7 (GTP).\n"
    );

    // Fig. 3
    let _ = writeln!(o, "### Fig. 3: collision rate\n");
    image(
        &mut o,
        figs,
        md,
        fig_dir,
        "fig03-collision-rate",
        "collision rate",
    );
    o.push_str(&quote("collision_rate"));
    let l = rate_fit(data, ph, Phase::Lfp);
    let g = rate_fit(data, ph, Phase::Gtp);
    let txt = |f: Option<(f64, f64, f64, f64)>| {
        f.map_or("n/a (fewer than 2 points)".to_string(), |(_, b, lo, hi)| {
            format!("exp({b:.3e} Λ) over Λ = {lo:.1} to {hi:.1}")
        })
    };
    let differ = match (l, g) {
        (Some(l), Some(g)) => {
            let ok = l.1 < 0.0 && g.1 < 0.0 && (l.1 / g.1 - 1.0).abs() > 0.2;
            format!(
                "{}: both decrease, with exponents in the ratio {:.2}",
                if ok { "**agrees**" } else { "**disagrees**" },
                l.1 / g.1
            )
        }
        _ => "cannot tell".into(),
    };
    let _ = writeln!(
        o,
        "Ours: LFP {}; GTP {}; {}. In CP the rate rises steeply as Λ falls ({} at Λ = 25).\n",
        txt(l),
        txt(g),
        differ,
        pm(at(data, 25.0, "collision_rate"))
    );

    // Fig. 4
    let _ = writeln!(o, "### Fig. 4: v_x PDFs at H_Amax\n");
    image(&mut o, figs, md, fig_dir, "fig04-vx-pdf", "vx pdf");
    let _ = writeln!(
        o,
        "> *Paper (Sec. III.B.4, Fig. 4)*: at 250 and 666.7 the PDFs deviate from a Gaussian, with more or less exponential tails; at 250 a narrow central part (the dense layer) and a wide tail (the holes); the centres are close to Gaussian.\n"
    );
    let _ = writeln!(
        o,
        "Ours: flatness of the H_Amax layer f(H_Amax) = {} (181.8), {} (250), {} (666.7), against 3 for a Gaussian.\n",
        pm(at(data, 181.8, "flatness_at_h_amax")),
        pm(at(data, 250.0, "flatness_at_h_amax")),
        pm(at(data, 666.7, "flatness_at_h_amax"))
    );

    // Fig. 5
    let _ = writeln!(o, "### Fig. 5: flatness f(H_fmax)\n");
    image(&mut o, figs, md, fig_dir, "fig05-flatness", "flatness");
    o.push_str(&quote("f_lfp"));
    let f250 = at(data, 250.0, "flatness_max");
    let lfp = groups_in(data, ph, Phase::Lfp);
    let best = lfp
        .iter()
        .map(|g| (g.lambda, g.get("flatness_max")))
        .max_by(|a, b| a.1.mean.total_cmp(&b.1.mean));
    let _ = writeln!(
        o,
        "Ours: f(250) = {} against 19.0: {}. Largest f in LFP: {}. In CP f(H_fmax) = {} (Λ = 25) to {} (Λ = 181.8).\n",
        pm(f250),
        verdict(f250, 19.0, 0.1),
        best.map_or("n/a".into(), |(l, m)| format!("{} at Λ = {l:.1}", pm(m))),
        pm(at(data, 25.0, "flatness_max")),
        pm(at(data, 181.8, "flatness_max"))
    );

    // Fig. 6
    let _ = writeln!(
        o,
        "### Fig. 6: PDFs and two-component fits (Λ = 250, 476.2)\n"
    );
    image(&mut o, figs, md, fig_dir, "fig06-pdf-fits", "pdf fits");
    o.push_str(&quote("f_250"));
    o.push_str(&quote("p_476"));
    let _ = writeln!(
        o,
        "| Λ = 250, all four free | ours | paper | verdict |\n|---|---|---|---|\n\
         | σ_G | {} | 0.048 | {} |\n| x0/σ_G | {} | 1.7 | {} |\n| β | {} | 0.85 | {} |\n| p | {} | 0.25 | {} |\n| f of the fit | {} | 19.0 | {} |\n",
        pm(at(data, 250.0, "fit_sigma_g")),
        verdict(at(data, 250.0, "fit_sigma_g"), 0.048, 0.1),
        pm(at(data, 250.0, "fit_x0_over_sigma_g")),
        verdict(at(data, 250.0, "fit_x0_over_sigma_g"), 1.7, 0.1),
        pm(at(data, 250.0, "fit_beta")),
        verdict(at(data, 250.0, "fit_beta"), 0.85, 0.1),
        pm(at(data, 250.0, "fit_p")),
        verdict(at(data, 250.0, "fit_p"), 0.25, 0.1),
        pm(at(data, 250.0, "fit_flatness")),
        verdict(at(data, 250.0, "fit_flatness"), 19.0, 0.1),
    );
    let _ = writeln!(
        o,
        "With x0/σ_G = 1.7 and β = 0.85 held: p(250) = {} against 0.25: {}; p(476.2) = {} against 0.49: {}.\n",
        pm(at(data, 250.0, "fit_fixed_p")),
        verdict(at(data, 250.0, "fit_fixed_p"), 0.25, 0.1),
        pm(at(data, 476.2, "fit_fixed_p")),
        verdict(at(data, 476.2, "fit_fixed_p"), 0.49, 0.1)
    );
    o.push_str(
        "*Why the shapes differ while f agrees*: many (σ_G, x0/σ_G, β, p) give the same flatness (Eq. for f), and the four fitted values are strongly correlated. Ours is a binned maximum-likelihood fit of the whole histogram (the tails to |v_x| = 2 included; crates/observables/src/fit.rs); the paper does not say how it fitted, and a fit by eye or by least squares on log φ weighs the centre and the tails differently. With the paper's shape held, p takes up the difference of shape, so p(250) is not comparable one to one; its growth with Λ (Fig. 7) is.\n\n",
    );

    // Fig. 7
    let _ = writeln!(o, "### Fig. 7: weight p against Λ\n");
    image(&mut o, figs, md, fig_dir, "fig07-weight-p", "weight p");
    o.push_str(&quote("p_plateau"));
    let gtp = groups_in(data, ph, Phase::Gtp);
    let pl: Vec<String> = gtp
        .iter()
        .map(|g| format!("{} ({:.1})", pm(g.get("fit_fixed_p")), g.lambda))
        .collect();
    let pf: Vec<String> = lfp
        .iter()
        .map(|g| format!("{} ({:.1})", pm(g.get("fit_fixed_p")), g.lambda))
        .collect();
    let gp: Vec<f64> = gtp
        .iter()
        .map(|g| g.get("fit_fixed_p").mean)
        .filter(|p| p.is_finite())
        .collect();
    if !gp.is_empty() {
        let lo = gp.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = gp.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let plateau = gp.iter().all(|p| (p - 0.5).abs() <= 0.1);
        let _ = writeln!(
            o,
            "In GTP our p runs from {lo:.2} to {hi:.2} over {} points: {} with the paper's plateau p ≈ 0.5 (taken as 0.4 to 0.6 at every GTP point).\n",
            gp.len(),
            if plateau {
                "**agrees**"
            } else {
                "**disagrees**"
            }
        );
    }
    o.push_str(&weight_readings(data));
    let _ = writeln!(
        o,
        "Ours (held shape): LFP {}; GTP {}.\n",
        if pf.is_empty() {
            "none".into()
        } else {
            pf.join(", ")
        },
        if pl.is_empty() {
            "none".into()
        } else {
            pl.join(", ")
        }
    );

    // Fig. 8
    let _ = writeln!(o, "### Fig. 8: H_fmax and H_Amax\n");
    image(&mut o, figs, md, fig_dir, "fig08-heights", "heights");
    let _ = writeln!(
        o,
        "> *Paper (Sec. III.C, Fig. 8)*: H_fmax ≈ H_Amax in LFP and GTP; H_fmax < H_Amax in CP.\n"
    );
    let cp = groups_in(data, ph, Phase::Cp);
    let below = cp
        .iter()
        .filter(|g| g.get("h_fmax").mean < g.get("h_amax").mean)
        .count();
    let fl: Vec<&Group> = lfp.iter().chain(gtp.iter()).copied().collect();
    let mean_gap = fl
        .iter()
        .map(|g| (g.get("h_fmax").mean - g.get("h_amax").mean).abs())
        .sum::<f64>()
        / fl.len().max(1) as f64;
    let _ = writeln!(
        o,
        "Ours: H_fmax < H_Amax at {below} of {} CP points; in LFP and GTP the mean |H_fmax − H_Amax| is {mean_gap:.1} d over {} points.\n",
        cp.len(),
        fl.len()
    );
    // The mean hides the points where the two part (the review found 16
    // and 23 d at 833 and 909): list every fluidized point's gap.
    let gaps: Vec<String> = fl
        .iter()
        .map(|g| {
            format!(
                "{:+.1} ({:.1})",
                g.get("h_fmax").mean - g.get("h_amax").mean,
                g.lambda
            )
        })
        .collect();
    if !gaps.is_empty() {
        let _ = writeln!(
            o,
            "H_fmax − H_Amax (d) per fluidized point (Λ): {}.\n",
            gaps.join(", ")
        );
    }

    // Fig. 9
    let _ = writeln!(o, "### Fig. 9: A_max and A(H_fmax) in CP\n");
    image(&mut o, figs, md, fig_dir, "fig09-cp-packing", "cp packing");
    o.push_str(&quote("a_hfmax_cp"));
    let ah: Vec<(f64, f64)> = cp
        .iter()
        .map(|g| {
            (
                g.get("packing_fraction_at_h_fmax").mean,
                g.get("packing_fraction_at_h_fmax").error,
            )
        })
        .filter(|p| p.0.is_finite())
        .collect();
    let ah_mean = crate::merge::merge(&ah);
    let _ = writeln!(
        o,
        "Ours: A(H_fmax) averaged over the {} CP points = {} (spread of the points as error) against 0.7: {}.\n",
        ah.len(),
        pm(ah_mean),
        verdict(ah_mean, 0.7, 0.1)
    );

    // Fig. 10
    let _ = writeln!(o, "### Fig. 10: C_vxvx(R) at H_Amax\n");
    image(
        &mut o,
        figs,
        md,
        fig_dir,
        "fig10-velocity-correlation",
        "velocity correlation",
    );
    o.push_str(&quote("svcf"));
    let _ = writeln!(
        o,
        "Ours: min over R of C/C(0) = {} at 175.4, {} at 250, {} at 333.3, {} at 400, {} at 666.7; at R = L_x/2: {}, {}, {}, {}, {}.\n",
        pm(at(data, 175.4, "vx_corr_min")),
        pm(at(data, 250.0, "vx_corr_min")),
        pm(at(data, 333.3, "vx_corr_min")),
        pm(at(data, 400.0, "vx_corr_min")),
        pm(at(data, 666.7, "vx_corr_min")),
        pm(at(data, 175.4, "vx_corr_half")),
        pm(at(data, 250.0, "vx_corr_half")),
        pm(at(data, 333.3, "vx_corr_half")),
        pm(at(data, 400.0, "vx_corr_half")),
        pm(at(data, 666.7, "vx_corr_half")),
    );
    o.push_str(&correlation_readings(data));
    let _ = writeln!(
        o,
        "*Note*: near R = L_x/2 the errors of C/C(0) are 0.005 to 0.03 here, and a shallow minimum moves with the noise; where the classification is mixed near Λ_LG (phase table) the bracket of Λ_LG widens accordingly. The paper's runs are {:.1} times longer.\n",
        reference("run_length").value / run_params(data).1
    );

    // Figs. 11, 12
    let _ = writeln!(o, "### Figs. 11 and 12: displacement fields\n");
    image(
        &mut o,
        figs,
        md,
        fig_dir,
        "fig11-displacement",
        "displacements 25",
    );
    image(
        &mut o,
        figs,
        md,
        fig_dir,
        "fig12-displacement",
        "displacements",
    );
    let _ = writeln!(
        o,
        "> *Paper (Sec. III.E)*: at Λ = 25 domains of collective motion in one direction, with feedback between 200 τ and 400 τ; at 175.4 smaller domains and convection; in LFP vortex-like convection at the hole; in GTP disks from the broken layer reach across the periodic boundary.\n\n\
         Ours: one segment per disk from its position at the start of production (dark: moving right, light: left), over the elapsed time in each title.\n"
    );
    o.push_str(&drift_text(data, figs, md, fig_dir));

    // Fig. 13
    let _ = writeln!(o, "### Fig. 13: particle current in CP\n");
    image(&mut o, figs, md, fig_dir, "fig13-current", "current");
    let _ = writeln!(
        o,
        "> *Paper (Sec. III.F)*: in CP the current in the packed region keeps one sign over short times and fluctuates around zero over long times; the feedback time grows towards Λ_CL.\n\n\
         Ours: mean j_x over the run = {} (Λ = 25), {} (Λ = 175.4) (band 1 ≤ y < N_h, the default: the paper's region (ii) is only known after the run).\n",
        pm(at(data, 25.0, "current_x_mean")),
        pm(at(data, 175.4, "current_x_mean"))
    );

    // Fig. 14
    let _ = writeln!(o, "### Fig. 14: surface height pattern and S(k, ω) in CP\n");
    image(
        &mut o,
        figs,
        md,
        fig_dir,
        "fig14-surface-pattern",
        "surface pattern",
    );
    image(
        &mut o,
        figs,
        md,
        fig_dir,
        "fig14b-surface-peak",
        "surface peak",
    );
    o.push_str(&quote("sk_peak_omega"));
    let k = at(data, 188.7, "sk_omega_peak_k");
    let w = at(data, 188.7, "sk_omega_peak_omega");
    let _ = writeln!(
        o,
        "Ours at Λ = 188.7: peak at k = {} (paper 2π/(L_x/2) = 0.0628: {}), ω = {} (paper 0.0065: {}); the frequency resolution is 2π/T of the stored record. Roughness (rms of h − <h>_x): {} at 25, {} at 188.7.\n",
        if k.error.is_finite() {
            pm(k)
        } else {
            sig(k.mean, 3)
        },
        verdict(k, std::f64::consts::TAU / 100.0, 0.1),
        if w.error.is_finite() {
            pm(w)
        } else {
            sig(w.mean, 3)
        },
        verdict(w, 0.0065, 0.25),
        pm(at(data, 25.0, "surface_height_rms")),
        pm(at(data, 188.7, "surface_height_rms"))
    );
    // The same pattern averaged over segments: does S have a peak at all?
    if let Some(p) = data
        .at_lambda(188.7)
        .and_then(|g| Table::read_opt(&g.first().dir.join("surface_pattern.csv")))
        .and_then(|t| segmented_peak(&t, data.width(), 8))
    {
        let _ = writeln!(
            o,
            "At Λ = 188.7: {}\n",
            p.describe(reference("sk_peak_omega").value)
        );
    }
    o.push_str(
        "*Caveat*: the paper does not define h(x, t); ours is the observables crate's reading (per column of width d, cells averaged over 3 columns, the highest layer whose area fraction reaches half of A_max; docs/observables.md). S(k, ω) is computed from that field as drawn. With one segment (`observables.surface.structure_factor.segments = 1`, the default and the paper's method) its peak is the largest cell of a single periodogram, whose values scatter by their own size, and the spectrum is red (largest at the lowest frequencies): ω_max is then a noisy estimator that jumps between neighbouring Λ, and the roughness is the steadier signal. `segments = K` averages K segments (Welch) and gives the peak errors, at K times coarser frequency resolution.\n\n",
    );

    // Fig. 15
    o.push_str(&surface_readings_text(data));
    let _ = writeln!(o, "### Fig. 15: fluidized holes (N_w = 200)\n");
    image(&mut o, figs, md, fig_dir, "fig15-hole-pattern", "holes");
    let _ = writeln!(
        o,
        "> *Paper (Sec. III.H, IV.B, IV.C)*: near Λ_CL (188.7 < Λ < 204.1) holes live shorter than the run; for 204.1 < Λ < 357.1 they persist; in GTP the holes are destabilised by fast small clusters and the longest hole lifetime drops sharply.\n"
    );
    let hl: Vec<String> = data
        .groups
        .iter()
        .filter(|g| g.get("hole_lifetime_max").mean.is_finite())
        .map(|g| format!("{:.0} τ ({:.1})", g.get("hole_lifetime_max").mean, g.lambda))
        .collect();
    let _ = writeln!(
        o,
        "Ours, longest completed hole lifetime per Λ: {}.\n",
        if hl.is_empty() {
            "n/a".into()
        } else {
            hl.join(", ")
        }
    );
    o.push_str(
        "*Reading*: the patterns are the paper's rule as it stands (a column of width d holding fewer than N_h disks is black). The mean count of a column is exactly N_h, so in a condensed bed count fluctuations alone put about 40 % of the columns below it, scattered as one- and two-column fragments; holes are therefore counted and tracked (holes per sample, fraction and lifetimes in the phase table) after dropping runs of hole columns narrower than `observables.holes.min_width` and then closing gaps narrower than it (set in the sweep file; docs/observables.md). At the largest Λ the bed is so dilute that most columns hold fewer than N_h disks and the holes merge into one: there the criterion no longer tells holes from the gas.\n\n",
    );

    o.push_str(&hole_readings_text(data));

    // Size study.
    let _ = writeln!(o, "### Figs. 16 and 17: size dependence\n");
    o.push_str(&quote("f_250_400"));
    // The paper states beta twice for N_w = 400: say which gives its f.
    let (x0, p) = (paper::HELD_X0_OVER_SIGMA_G, 0.25);
    let _ = writeln!(
        o,
        "*The paper contradicts itself here*: the text gives β = 0.82 for N_w = 400 (Sec. IV.A), the caption of Fig. 16 β = 0.80. With x0/σ_G = {x0} and p = {p}, the flatness formula gives f = {:.1} for β = 0.82 and {:.1} for β = 0.80; only the caption's value gives the stated f ≈ 23. Our figure draws the text's 0.82.\n",
        edisks_observables::flatness(x0, 0.82, p),
        edisks_observables::flatness(x0, 0.80, p),
    );
    if sizes.is_empty() {
        let _ = writeln!(
            o,
            "Not run in this study (N = {} only): the sweep file scenes/sweeps/paper-size.toml runs N_w = 400 at Λ = 200, 250, 333.3, 454.5, 588.2 and 833.3; `edisks report DIR --size runs/paper-size` adds its figures and numbers here.\n",
            data.manifest.n
        );
    } else {
        image(&mut o, figs, md, fig_dir, "fig16-size-pdf", "size pdf");
    }
    let w0 = data.width();
    for sz in sizes {
        let w = sz.width();
        image(
            &mut o,
            figs,
            md,
            fig_dir,
            &format!("fig17-hole-pattern-{w:.0}"),
            &format!("holes {w:.0}"),
        );
        let (relax, prod, _) = run_params(sz);
        let f4 = at(sz, 250.0, "flatness_max");
        // The paper's number at N_w = 400 only; other sizes are compared
        // with N_w = 200 (f grows with N_w, Sec. IV.A).
        let against = if (w - 400.0).abs() < 0.5 {
            format!(
                "against the paper's 23.0 at N_w = 400: {}",
                verdict(f4, 23.0, 0.1)
            )
        } else {
            "(the paper gives no number at this size; it finds f larger for larger N_w)".into()
        };
        let _ = writeln!(
            o,
            "Size study N_w = {w:.0}: N = {}, {} values, relaxation {relax:.0} and production {prod:.0} collisions per particle (the paper: 30,000 at N_w = 400, 10,000 at N_w = 1000). f(H_fmax) at 250: {} {against}; N_w = {w0:.0}: {}. A_max at 250: {} (N_w = {w:.0}), {} (N_w = {w0:.0}); the paper finds A_max and μ independent of N_w. Holes per sample (mean) and longest hole lifetime at N_w = {w:.0}: {}.\n",
            sz.manifest.n,
            sz.groups.len(),
            pm(f4),
            pm(at(data, 250.0, "flatness_max")),
            pm(at(sz, 250.0, "a_max")),
            pm(at(data, 250.0, "a_max")),
            sz.groups
                .iter()
                .map(|g| format!(
                    "{:.2}, {:.0} τ ({:.1})",
                    g.get("holes_count_mean").mean,
                    g.get("hole_lifetime_max").mean,
                    g.lambda
                ))
                .collect::<Vec<_>>()
                .join("; ")
        );
    }

    // All points.
    let _ = writeln!(o, "## Every point\n");
    let _ = writeln!(
        o,
        "| Λ | replicas | collisions per particle | sim time (τ) | wall (s) | collisions/s | collision rate (1/τ) | floor hits (1/τ) | energy ledger error |\n|---|---|---|---|---|---|---|---|---|"
    );
    for g in &data.groups {
        let s = |k: &str| g.get(k).mean;
        let _ = writeln!(
            o,
            "| {:.1} | {} | {:.0} | {:.0} | {:.0} | {:.3e} | {} | {} | {:.1e} |",
            g.lambda,
            g.runs.len(),
            s("collisions_per_particle"),
            s("sim_time"),
            s("wall_seconds"),
            s("collisions_per_second"),
            pm(g.get("collision_rate")),
            pm(g.get("floor_hit_rate")),
            s("energy_ledger_error")
        );
    }
    o.push('\n');
    o
}

/// ", 2 at Λ = 175.4, 181.8, ..." for the values an extra repeats more.
fn more_replicas(s: &crate::sweep_spec::SweepSpec) -> String {
    let mut out = String::new();
    for e in &s.extra {
        if let Some(r) = e.replicas.filter(|&r| r > s.replicas) {
            let lambda = |v: f64| if s.param == "gravity.g" { 1.0 / v } else { v };
            let lams: Vec<String> = e
                .values
                .iter()
                .map(|&v| format!("{:.1}", lambda(v)))
                .collect();
            out.push_str(&format!(", {r} at Λ = {}", lams.join(", ")));
        }
    }
    out
}

/// Fig. 10's two readings side by side at every Λ, when the study
/// measured the relative one (empty otherwise).
fn correlation_readings(data: &SweepData) -> String {
    if !data
        .groups
        .iter()
        .any(|g| g.get("vx_corr_rel_min").mean.is_finite())
    {
        return String::new();
    }
    let mut o = String::from(
        "Two readings of v_x in C(R) = ⟨v_x(x + R) v_x(x)⟩ (Sec. III.D): the paper's formula on the raw velocities, and (ours) v_x less the mean v_x of its layer in each sample, which takes out a drift of the whole layer. The second makes the pair sum negative somewhere in every phase (the deviations of a layer sum to zero, so the pairs must cancel the self term: C ≈ −C(0)/n_layer on average), so it cannot give the paper's CP statement \"positive value for all R\"; the raw reading can, and is the one the phase rule uses. C/C(0) at H_Amax; R_min/(L_x/2) is where the minimum lies; replicas merged.\n\n\
         | Λ | runs | raw: min C/C(0) | R_min/(L_x/2) | raw: C(L_x/2)/C(0) | relative: min | R_min/(L_x/2) | relative: C(L_x/2)/C(0) |\n|---|---|---|---|---|---|---|---|\n",
    );
    for g in &data.groups {
        let r = |k: &str| g.get(k);
        let _ = writeln!(
            o,
            "| {:.1} | {} | {} | {:.2} | {} | {} | {:.2} | {} |",
            g.lambda,
            g.runs.len(),
            pm(r("vx_corr_min")),
            r("vx_corr_argmin_over_half").mean,
            pm(r("vx_corr_half")),
            pm(r("vx_corr_rel_min")),
            r("vx_corr_rel_argmin_over_half").mean,
            pm(r("vx_corr_rel_half")),
        );
    }
    o.push('\n');
    o
}

/// Fig. 7's readings of p at every Λ: the held-shape maximum-likelihood
/// fit, the flatness inversion (our reading of the paper's), the free fit.
fn weight_readings(data: &SweepData) -> String {
    if !data
        .groups
        .iter()
        .any(|g| g.get("p_from_flatness").mean.is_finite())
    {
        return String::new();
    }
    let mut o = String::from(
        "Three readings of p. The paper gives no fitting method; its round values, \"fitted by changing p\" and, for N_w = 400, \"we change β ... the other fitting parameters remain the same\" point to a fit of the tails with the shape held. (a) Ours, held-shape maximum likelihood: x0/σ_G = 1.7 and β = 0.85 held, σ_G and p fitted to the whole histogram at H_Amax, so the centre of the PDF rules it. (b) Our reading of the paper's: p at which the held law has the measured flatness f(H_fmax) (the root above the maximum of f(p); none where f is below the stretched law's own 7.71 or above the largest f(p)), i.e. the weight with which the held shape reproduces the fourth moment, the tails; its error is f's block error carried through. (c) All four free (maximum likelihood). Errors of (a) and (c) are the jackknife's over segments of the run where the study measured them (`fit.segments`), else the Fisher matrix's, which treats time-correlated counts as independent and is too small (Fig. 6).\n\n\
         | Λ | runs | (a) held, ML | (b) held, from f(H_fmax) | f(H_fmax) | (c) free |\n|---|---|---|---|---|---|\n",
    );
    for g in &data.groups {
        let _ = writeln!(
            o,
            "| {:.1} | {} | {} | {} | {} | {} |",
            g.lambda,
            g.runs.len(),
            pm(g.get("fit_fixed_p")),
            pm(g.get("p_from_flatness")),
            pm(g.get("flatness_max")),
            pm(g.get("fit_p")),
        );
    }
    let _ = writeln!(
        o,
        "\nReading (b) against the paper: p(250) = {} (paper 0.25: {}), p(476.2) = {} (paper 0.49: {}).\n",
        pm(at(data, 250.0, "p_from_flatness")),
        verdict(at(data, 250.0, "p_from_flatness"), 0.25, 0.1),
        pm(at(data, 476.2, "p_from_flatness")),
        verdict(at(data, 476.2, "p_from_flatness"), 0.49, 0.1),
    );
    o
}

/// The list of Λ_LG signals and their combination (empty without any).
fn lg_signals_text(data: &SweepData, ph: &Phases) -> String {
    let sig = crate::lg_signals::signals(data, ph);
    if sig.is_empty() {
        return String::new();
    }
    let mut o = String::from(
        "- Λ_LG from each signal (crates/study/src/lg_signals.rs; a cusp's error is the spread of the break over fits of the points redrawn within their errors, a crossing's the larger of half its bracket and its shift under a 1σ move):\n",
    );
    for s in &sig {
        let _ = writeln!(o, "  - {}: {}", s.name, num_err(s.estimate, s.error));
    }
    // Inverse-variance mean over the signals with an error, its error
    // scaled by sqrt(chi^2/dof) where they disagree (the PDG's rule).
    let w: Vec<(f64, f64)> = sig
        .iter()
        .filter(|s| s.error.is_finite() && s.error > 0.0)
        .map(|s| (s.estimate, 1.0 / (s.error * s.error)))
        .collect();
    if w.len() >= 2 {
        let sw: f64 = w.iter().map(|x| x.1).sum();
        let mean = w.iter().map(|x| x.0 * x.1).sum::<f64>() / sw;
        let chi2: f64 = w.iter().map(|x| (x.0 - mean).powi(2) * x.1).sum();
        let dof = (w.len() - 1) as f64;
        let scale = (chi2 / dof).sqrt().max(1.0);
        let _ = writeln!(
            o,
            "  - Combined ({} signals with an error): Λ_LG = {} (χ²/dof = {:.2}{}); the paper: {}.",
            w.len(),
            num_err(mean, scale / sw.sqrt()),
            chi2 / dof,
            if scale > 1.0 {
                ", error scaled by √(χ²/dof): the signals disagree beyond their errors"
            } else {
                ""
            },
            paper::LAMBDA_LG
        );
    }
    o
}

/// The hole pattern read five ways (Sec. III.H) at every Λ with a stored
/// pattern (empty without any).
fn hole_readings_text(data: &SweepData) -> String {
    use crate::points_data::HOLE_READINGS;
    let rows: Vec<_> = data
        .groups
        .iter()
        .filter(|g| g.get("holes_fraction_raw").mean.is_finite())
        .collect();
    if rows.is_empty() {
        return String::new();
    }
    let mut o = String::from(
        "Five readings of the stored pattern (its first 10,240 τ, the paper's T; crates/study/src/points_data.rs): **raw**, the paper's rule as written (a column with fewer than N_h disks is a hole column, a run of them a hole, tracked by overlap with the largest piece carrying on); **w9**, the study's in-run reading (runs narrower than 9 columns dropped, then gaps narrower than 9 closed; ours); **t20s** and **t48s**, counts averaged over 20 or 48 τ before the threshold and a hole ends when it splits (ours, for the paper's \"clusters divide the region of the fluidized hole ... the lifetime of the hole becomes shorter\"); **w3t20s**, t20s with runs narrower than 3 columns dropped (ours). Fraction of hole columns, then the longest completed lifetime (τ).\n\n| Λ | runs |",
    );
    for (t, ..) in HOLE_READINGS {
        let _ = write!(o, " fraction {t} |");
    }
    for (t, ..) in HOLE_READINGS {
        let _ = write!(o, " longest {t} |");
    }
    o.push_str("\n|---|---|");
    for _ in 0..2 * HOLE_READINGS.len() {
        o.push_str("---|");
    }
    o.push('\n');
    for g in rows {
        let _ = write!(o, "| {:.1} | {} |", g.lambda, g.runs.len());
        for (t, ..) in HOLE_READINGS {
            let _ = write!(o, " {} |", pm(g.get(&format!("holes_fraction_{t}"))));
        }
        for (t, ..) in HOLE_READINGS {
            let m = g.get(&format!("hole_lifetime_max_{t}"));
            let _ = write!(o, " {:.0} |", m.mean);
        }
        o.push('\n');
    }
    o.push_str("\nThe paper: the hole fraction is about 1/2 at Λ_LG, and in GTP the longest lifetime drops sharply (Sec. IV.C). Replicas are merged as elsewhere (a longest lifetime as their mean).\n\n");
    o
}

/// The other readings of h (`observables.surface.readings`) at every Λ
/// that measured them: roughness and S(k, ω) peak per reading (empty
/// without any).
fn surface_readings_text(data: &SweepData) -> String {
    let mut tags: Vec<String> = data
        .groups
        .iter()
        .flat_map(|g| g.merged.keys())
        .filter_map(|k| k.strip_prefix("surface_")?.strip_suffix("_height_rms"))
        .filter(|t| *t != "height")
        .map(String::from)
        .collect();
    tags.sort();
    tags.dedup();
    if tags.is_empty() {
        return String::new();
    }
    let mut o = String::from(
        "Readings of h (ours; the paper defines none): `rT_sS` is the highest layer reaching T of A_max after averaging over S columns (the main reading is r0.5_s3), `count` the column's disk area over A_max (a smooth column count). Per reading: roughness (rms of h − ⟨h⟩_x), and the S(k, ω) peak.\n\n| Λ | reading | roughness (d) | k_max | ω_max |\n|---|---|---|---|---|\n",
    );
    for g in &data.groups {
        if !g.get("surface_height_rms").mean.is_finite() {
            continue;
        }
        let _ = writeln!(
            o,
            "| {:.1} | r0.5_s3 (main) | {} | {} | {} |",
            g.lambda,
            pm(g.get("surface_height_rms")),
            pm(g.get("sk_omega_peak_k")),
            pm(g.get("sk_omega_peak_omega"))
        );
        for t in &tags {
            let get = |k: &str| g.get(&format!("surface_{t}_{k}"));
            let _ = writeln!(
                o,
                "| {:.1} | {t} | {} | {} | {} |",
                g.lambda,
                pm(get("height_rms")),
                pm(get("sk_omega_peak_k")),
                pm(get("sk_omega_peak_omega"))
            );
        }
    }
    o.push('\n');
    o
}

/// Fig. 11's bed drift: the mean horizontal displacement of the bed at
/// Λ = 25 over each panel's time against the spread about it, and the
/// panels drawn less that drift (empty without the tables).
fn drift_text(data: &SweepData, figs: &[Figure], md: &Path, fig_dir: &Path) -> String {
    let rows: Vec<String> = [100.0, 200.0, 300.0, 400.0]
        .into_iter()
        .filter_map(|t| {
            let (d, rms) = crate::plot::bed_drift(data, 25.0, t)?;
            Some(format!("{d:+.2} d (rms about it {rms:.2} d) over {t:.0} τ"))
        })
        .collect();
    if rows.is_empty() {
        return String::new();
    }
    let mut o = format!(
        "At Λ = 25 the bed's mean horizontal displacement (a drift of the bed as a whole, its horizontal momentum, which the thermal floor relaxes only slowly) is {}. Where the drift is as large as the spread about it, it paints the raw panels one way; the domains of collective motion and their reversals are what is left once it is taken out (ours, below: each displacement less the bed's mean). The paper draws raw displacements and does not say whether its bed drifted.\n\n",
        rows.join(", ")
    );
    image(
        &mut o,
        figs,
        md,
        fig_dir,
        "fig11b-displacement-relative",
        "displacements 25 relative",
    );
    o
}

/// Whether the replicas of each Λ read the same phase, each alone.
fn replica_agreement(data: &SweepData) -> String {
    let mut agree = Vec::new();
    let mut differ = Vec::new();
    for g in data.groups.iter().filter(|g| g.runs.len() >= 2) {
        let ph = crate::phases::replica_phases(g);
        let names: Vec<&str> = ph.iter().map(|p| p.map_or("n/a", |p| p.name())).collect();
        if ph.iter().all(|p| p.is_some() && *p == ph[0]) {
            agree.push(format!("{:.1}", g.lambda));
        } else {
            differ.push(format!("{:.1} ({})", g.lambda, names.join(" / ")));
        }
    }
    if agree.is_empty() && differ.is_empty() {
        return String::new();
    }
    let mut o = format!(
        "- Replicas read alone (the same tests per point): the same phase at Λ = {}",
        if agree.is_empty() {
            "none".into()
        } else {
            agree.join(", ")
        }
    );
    if differ.is_empty() {
        o.push_str(".\n");
    } else {
        let _ = writeln!(
            o,
            "; they differ at Λ = {}: there the phase cannot be decided at this run length.",
            differ.join(", ")
        );
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_links() {
        assert_eq!(
            relative(Path::new("docs"), Path::new("docs/figures/a.png")),
            PathBuf::from("figures/a.png")
        );
        assert_eq!(
            relative(Path::new("runs/x"), Path::new("docs/f/a.png")),
            PathBuf::from("../../docs/f/a.png")
        );
    }

    #[test]
    fn numbers_with_errors() {
        assert_eq!(num_err(0.48123, 0.0123), "0.481 ± 0.012");
        assert_eq!(num_err(19.04, 0.5), "19.04 ± 0.50");
        assert_eq!(num_err(f64::NAN, 1.0), "n/a");
    }
}
