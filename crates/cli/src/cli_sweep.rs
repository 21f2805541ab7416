//! The command-line faces of `edisks sweep`, `edisks report` and
//! `edisks plot`: arguments and exit statuses.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use crate::exit;
use crate::sweep::{self, SweepOptions, SweepOutcome};
use edisks_study::sweep_spec::CliSweep;

/// `edisks sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// A scene file (with --param and --values or --range), or a sweep file
    /// (a `[sweep]` table; see scenes/sweeps/).
    file: PathBuf,
    /// The dotted scene key to sweep, e.g. gravity.lambda.
    #[arg(long, value_name = "KEY")]
    param: Option<String>,
    /// Comma-separated values, e.g. 25,100,250 or thermal,specular
    /// (numbers, true/false, or strings; "25" in quotes is a string).
    #[arg(long, value_name = "LIST", conflicts_with = "range")]
    values: Option<String>,
    /// start:stop:step (stop included when on the grid).
    #[arg(long, value_name = "A:B:S")]
    range: Option<String>,
    /// One axis of a grid (repeatable): KEY=a,b,c or KEY=start:stop:step;
    /// the sweep runs the Cartesian product, first axis outermost (after
    /// --param/--values, if given). Values may be numbers, true/false or
    /// strings, e.g. --grid gravity.g=0.004,0.002 --grid
    /// box.floor.rule=thermal,specular. Replaces a sweep file's axes.
    #[arg(long, value_name = "KEY=LIST")]
    grid: Vec<String>,
    /// Independent runs (own seeds) per value [default: 1 or the file's].
    #[arg(long, value_name = "K")]
    replicas: Option<u32>,
    /// Sweep folder [default: the file's `out`, or runs/<file stem>].
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Points run at once (each single-threaded) [default: all cores].
    #[arg(long, short, value_name = "J")]
    jobs: Option<usize>,
    /// Override a scene key for every point (repeatable; after the file's).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
    /// Checkpoint interval of each point in wall seconds [default: 60].
    #[arg(long, value_name = "S")]
    checkpoint_seconds: Option<f64>,
    /// Write manifest.json and commands.txt only.
    #[arg(long)]
    dry_run: bool,
    /// Also write a scheduler's script and run nothing: `slurm` writes
    /// DIR/sweep.slurm, a job array over the lines of commands.txt.
    #[arg(long, value_name = "SCHEDULER", value_parser = ["slurm"])]
    emit: Option<String>,
    /// Print nothing but errors.
    #[arg(long, short)]
    quiet: bool,
}

/// Runs `edisks sweep`: 0 all done, 1 some point failed, 2 bad input,
/// 130/143 interrupted (run it again to resume).
pub fn sweep(a: SweepArgs) -> ExitCode {
    let cli = CliSweep {
        file: a.file,
        param: a.param,
        values: a.values,
        range: a.range,
        grid: a.grid,
        replicas: a.replicas,
        out: a.out,
        sets: a.sets,
        checkpoint_seconds: a.checkpoint_seconds,
    };
    let opts = SweepOptions {
        jobs: a.jobs,
        dry_run: a.dry_run,
        quiet: a.quiet,
        emit_slurm: a.emit.as_deref() == Some("slurm"),
    };
    match sweep::sweep(&cli, &opts) {
        Ok(SweepOutcome::Done) => ExitCode::from(exit::EXIT_OK),
        Ok(SweepOutcome::Failed(n)) => {
            eprintln!("error: {n} point(s) failed; see their run.log");
            ExitCode::from(exit::EXIT_RUNTIME)
        }
        Ok(SweepOutcome::Interrupted(sig)) => {
            eprintln!("interrupted: run the same sweep command again to resume");
            ExitCode::from(crate::signals::exit_status(sig))
        }
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(exit::exit_status(&e))
        }
    }
}

/// `edisks report`.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// The sweep folder (holds manifest.json).
    dir: PathBuf,
    /// Write the reproduction report here (Markdown).
    #[arg(long, value_name = "FILE")]
    markdown: Option<PathBuf>,
    /// Figure folder [default: DIR/figures].
    #[arg(long, value_name = "DIR")]
    figures: Option<PathBuf>,
    /// Write sweep.csv (and the report) without figures.
    #[arg(long)]
    no_figures: bool,
    /// PNG figures only.
    #[arg(long)]
    no_svg: bool,
    /// A size-study sweep folder (N_w = 400 or 1000,
    /// scenes/sweeps/paper-size.toml) for Figs. 16 and 17; repeat for
    /// several sizes.
    #[arg(long, value_name = "DIR")]
    size: Vec<PathBuf>,
}

/// `edisks plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// The sweep folder (holds manifest.json).
    dir: PathBuf,
    /// Figure folder [default: DIR/figures].
    #[arg(long, value_name = "DIR")]
    figures: Option<PathBuf>,
    /// PNG figures only.
    #[arg(long)]
    no_svg: bool,
}

/// `edisks pack`.
#[derive(Debug, Args)]
pub struct PackArgs {
    /// The sweep folder (holds manifest.json).
    sweep: PathBuf,
    /// The packed folder (made if absent; points already there are kept).
    dest: PathBuf,
    /// Compressed tables larger than this many MB are dropped, except at
    /// --full-at.
    #[arg(long, value_name = "MB", default_value_t = 1.5)]
    max_mb: f64,
    /// Comma-separated values of the swept parameter whose points keep
    /// every table (e.g. the figures' panels); in a grid, the points where
    /// any parameter has one of them.
    #[arg(long, value_name = "LIST")]
    full_at: Option<String>,
    /// A table kept whatever its size (repeatable): NAME at every point, or
    /// NAME@v1,v2 at replica 0 of those values (of any parameter, in a
    /// grid), or NAME@KEY=v1,v2 of parameter KEY (or its last part, e.g.
    /// lambda); `*` matches any text, e.g. --keep holes_pattern.csv --keep
    /// 'displacement_t*.csv@0.04,0.004' --keep 'surface_*@lambda=250'.
    #[arg(long, value_name = "FILE")]
    keep: Vec<String>,
}

/// Runs `edisks pack`: 0 done, 2 bad input.
pub fn pack(a: PackArgs) -> ExitCode {
    let full_at = match a
        .full_at
        .as_deref()
        .map(edisks_study::sweep_spec::parse_list)
    {
        Some(Ok(v)) => v,
        Some(Err(e)) => return finish(Err(e.into())),
        None => Vec::new(),
    };
    let opts = edisks_study::pack::PackOptions {
        max_bytes: (a.max_mb * 1e6) as u64,
        full_at,
        keep: a.keep,
    };
    finish(edisks_study::pack::pack(&a.sweep, &a.dest, &opts).map_err(Into::into))
}

fn finish(r: anyhow::Result<String>) -> ExitCode {
    match r {
        Ok(line) => {
            crate::say::say(&line);
            ExitCode::from(exit::EXIT_OK)
        }
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(exit::exit_status(&e))
        }
    }
}

fn command_line() -> String {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    args.insert(0, "edisks".into());
    args.join(" ")
}

/// Runs `edisks report`.
pub fn report(a: ReportArgs) -> ExitCode {
    let opts = edisks_study::report::ReportOptions {
        markdown: a.markdown,
        figures: a.figures,
        no_figures: a.no_figures,
        no_svg: a.no_svg,
        command: command_line(),
        size: a.size,
    };
    finish(edisks_study::report::report(&a.dir, &opts).map_err(Into::into))
}

/// Runs `edisks plot`.
pub fn plot(a: PlotArgs) -> ExitCode {
    finish((|| {
        let data = edisks_study::points_data::load(&a.dir)?;
        edisks_study::report::paper_shaped(&data).map_err(|why| {
            edisks_study::input(format!("{}: no figures: {why}", a.dir.display()))
        })?;
        let phases = edisks_study::phases::classify(&data);
        let out = a.figures.unwrap_or_else(|| a.dir.join("figures"));
        let figs = edisks_study::report::draw(&data, &phases, &out, !a.no_svg)?;
        Ok(format!("{}: {} figures", out.display(), figs.len()))
    })())
}
