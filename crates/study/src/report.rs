//! `edisks report DIR`: merges the finished points of a sweep into
//! DIR/sweep.csv (one row per value, replicas merged), classifies the
//! phases, draws the figures and, with --markdown, writes the
//! reproduction report.

use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use edisks_run::envelope::write_atomic;

use crate::error::{Result, StudyError};
use crate::keys::Key;
use crate::phases::{self, Phases};
use crate::plot::{Figure, figures};
use crate::points_data::{self, SweepData};

/// What to write.
#[derive(Clone, Debug, Default)]
pub struct ReportOptions {
    /// The reproduction report (Markdown).
    pub markdown: Option<PathBuf>,
    /// Figure folder [default DIR/figures].
    pub figures: Option<PathBuf>,
    /// Skip the figures.
    pub no_figures: bool,
    /// PNG only.
    pub no_svg: bool,
    /// The command line, for the report's header.
    pub command: String,
    /// Size-study sweeps (N_w = 400, 1000) for Figs. 16 and 17.
    pub size: Vec<PathBuf>,
}

/// The figure folder for `dir`.
pub fn figure_dir(dir: &Path, opts: &ReportOptions) -> PathBuf {
    opts.figures.clone().unwrap_or_else(|| dir.join("figures"))
}

/// Runs the report; returns a one-line result.
pub fn report(dir: &Path, opts: &ReportOptions) -> Result<String> {
    let data = points_data::load(dir)?;
    let phases = phases::classify(&data);
    let csv = sweep_csv(&data, &phases);
    write_atomic(&dir.join("sweep.csv"), csv.as_bytes())?;
    let mut sizes = opts
        .size
        .iter()
        .map(|s| points_data::load(s))
        .collect::<Result<Vec<_>>>()?;
    sizes.sort_by(|a, b| a.width().total_cmp(&b.width()));
    let mut figs = Vec::new();
    if !opts.no_figures {
        figs = draw(&data, &phases, &figure_dir(dir, opts), !opts.no_svg)?;
        for f in crate::plot::size_figs::size_figures(&data, &sizes) {
            f.save(&figure_dir(dir, opts), !opts.no_svg)?;
            figs.push(f);
        }
    }
    if let Some(md) = &opts.markdown {
        let text = crate::markdown::report(
            &sizes,
            &data,
            &phases,
            &figs,
            md,
            &figure_dir(dir, opts),
            &opts.command,
        );
        if let Some(parent) = md.parent().filter(|p| !p.as_os_str().is_empty()) {
            std::fs::create_dir_all(parent)
                .map_err(|e| StudyError::io(format!("creating {}", parent.display()), e))?;
        }
        write_atomic(md, text.as_bytes())?;
    }
    Ok(format!(
        "{}: {} values ({} points finished, {} not), {} figures{}",
        dir.join("sweep.csv").display(),
        data.groups.len(),
        data.groups.iter().map(|g| g.runs.len()).sum::<usize>(),
        data.unfinished,
        figs.len(),
        opts.markdown
            .as_ref()
            .map_or(String::new(), |m| format!(", report {}", m.display()))
    ))
}

/// Draws every figure into `out`; returns the figures drawn.
pub fn draw(data: &SweepData, phases: &Phases, out: &Path, svg: bool) -> Result<Vec<Figure>> {
    let mut figs = figures::sweep_figures(data, phases);
    figs.extend(figures::run_figures(data));
    for f in &figs {
        f.save(out, svg)?;
    }
    Ok(figs)
}

fn cell(x: f64) -> String {
    if x.is_finite() {
        format!("{x}")
    } else {
        String::new()
    }
}

/// sweep.csv: `<param>, lambda, phase, replicas`, then `key, key_err` for
/// every scalar of any point (empty where unknown).
pub fn sweep_csv(data: &SweepData, phases: &Phases) -> String {
    let keys: BTreeSet<&String> = data
        .groups
        .iter()
        .flat_map(|g| g.merged.keys())
        .filter(|k| **k != Key::Lambda.name())
        .collect();
    let mut s = format!("{},lambda,phase,replicas", data.manifest.sweep.param);
    for k in &keys {
        let _ = write!(s, ",{k},{k}_err");
    }
    s.push('\n');
    for (g, p) in data.groups.iter().zip(&phases.phase) {
        let _ = write!(
            s,
            "{},{},{},{}",
            g.value,
            cell(g.lambda),
            p.name(),
            g.runs.len()
        );
        for k in &keys {
            let m = g.get_named(k);
            let _ = write!(s, ",{},{}", cell(m.mean), cell(m.error));
        }
        s.push('\n');
    }
    s
}
