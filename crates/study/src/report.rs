//! `edisks report DIR`: merges the finished points of a sweep into
//! DIR/sweep.csv (one row per value, replicas merged), classifies the
//! phases, draws the figures and, with --markdown, writes the
//! reproduction report.

use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use edisks_run::envelope::write_atomic;

use crate::error::{Result, StudyError, input};
use crate::keys::Key;
use crate::phases::{self, Phase, Phases};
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
    if let Err(why) = paper_shaped(&data) {
        // A grid, or values that are not numbers: the table only.
        let phases = unclassified(&data);
        let csv = sweep_csv(&data, &phases);
        write_atomic(&dir.join("sweep.csv"), csv.as_bytes())?;
        let line = format!(
            "{}: {} values ({} points finished, {} not); no figures or report: {why}",
            dir.join("sweep.csv").display(),
            data.groups.len(),
            data.groups.iter().map(|g| g.runs.len()).sum::<usize>(),
            data.unfinished,
        );
        if opts.markdown.is_some() || !opts.size.is_empty() {
            return Err(input(format!(
                "{line}; --markdown and --size need such a sweep"
            )));
        }
        return Ok(line);
    }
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
        if opts.no_svg {
            // The report links an SVG only where one was written.
            for f in &mut figs {
                f.vector = false;
            }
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

/// Whether the paper's classification, figures and report apply: a sweep
/// of one parameter over numbers (gravity.g or gravity.lambda for the
/// paper's Lambda axis; other numeric parameters as the size study's
/// box.width). Err says why not, for a grid or non-numeric values.
pub fn paper_shaped(data: &SweepData) -> std::result::Result<(), String> {
    let s = &data.manifest.sweep;
    if s.is_grid() {
        return Err(format!(
            "the sweep is a grid over {}, and the paper's figures and report are for a sweep of one \
             numeric parameter (gravity.g or gravity.lambda)",
            s.params()
        ));
    }
    if s.numeric_values().is_none() {
        return Err(format!(
            "{} takes values that are not numbers, and the paper's figures and report are for a \
             sweep of one numeric parameter (gravity.g or gravity.lambda)",
            s.params()
        ));
    }
    Ok(())
}

/// Every group's phase unknown (sweeps the paper's rule does not read).
fn unclassified(data: &SweepData) -> Phases {
    Phases {
        phase: vec![Phase::Unknown; data.groups.len()],
        cl: None,
        lg: None,
        cusps_a: None,
        cusps_mu: None,
        out_of_order: Vec::new(),
    }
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

/// A CSV field, quoted when it holds a comma, a quote or a line break.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// sweep.csv: one column per swept parameter (`<param>`; in a grid one per
/// axis, in the axes' order), `lambda, phase, replicas`, then `key,
/// key_err` for every scalar of any point (empty where unknown), and
/// `key_no_plateau` after those whose summaries record the plateau test
/// (`error_checks`): how many replicas quote an error still short of its
/// plateau, a lower bound. Phase is `?` for a sweep the paper's rule does
/// not classify (a grid, strings).
pub fn sweep_csv(data: &SweepData, phases: &Phases) -> String {
    let keys: BTreeSet<&String> = data
        .groups
        .iter()
        .flat_map(|g| g.merged.keys())
        .filter(|k| **k != Key::Lambda.name())
        .collect();
    // Old summaries have no checks: their sweep.csv keeps its columns.
    let checked: BTreeSet<&String> = data
        .groups
        .iter()
        .flat_map(|g| &g.runs)
        .flat_map(|r| r.checked_errors())
        .collect();
    let params: Vec<String> = data
        .manifest
        .sweep
        .axes
        .iter()
        .map(|a| csv_field(&a.param))
        .collect();
    let mut s = format!("{},lambda,phase,replicas", params.join(","));
    for k in &keys {
        let _ = write!(s, ",{k},{k}_err");
        if checked.contains(k) {
            let _ = write!(s, ",{k}_no_plateau");
        }
    }
    s.push('\n');
    for (g, p) in data.groups.iter().zip(&phases.phase) {
        let values: Vec<String> = g
            .point_value
            .values()
            .iter()
            .map(|v| csv_field(&v.to_string()))
            .collect();
        let _ = write!(
            s,
            "{},{},{},{}",
            values.join(","),
            cell(g.lambda),
            p.name(),
            g.runs.len()
        );
        for k in &keys {
            let m = g.get_named(k);
            let _ = write!(s, ",{},{}", cell(m.mean), cell(m.error));
            if checked.contains(k) {
                s.push(',');
                if let Some(n) = g.short_of_plateau(k) {
                    let _ = write!(s, "{n}");
                }
            }
        }
        s.push('\n');
    }
    s
}

#[cfg(test)]
mod tests {
    use super::sweep_csv;
    use crate::{phases, points_data};
    use std::path::Path;

    #[test]
    fn a_study_from_before_error_checks_keeps_its_sweep_csv() {
        // Its summaries record no plateau tests: no `_no_plateau` columns,
        // and the committed table comes back byte for byte.
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/paper-100k");
        let data = points_data::load(&dir).unwrap();
        assert!(
            data.groups
                .iter()
                .all(|g| g.short_of_plateau("a_max").is_none())
        );
        let csv = sweep_csv(&data, &phases::classify(&data));
        assert!(!csv.lines().next().unwrap().contains("_no_plateau"));
        assert_eq!(csv, std::fs::read_to_string(dir.join("sweep.csv")).unwrap());
    }
}
