//! The edisks command-line program.
//!
//! `edisks run SCENE` runs a scene file into an output folder (summary.json,
//! CSV tables, final.xyz, state.json, checkpoint.bin); `edisks run --resume
//! DIR` continues an interrupted run bit for bit. Exit status: 0 done, 1 the
//! run failed, 2 bad input, 130 interrupted by SIGINT (checkpoint written).
//! `edisks sweep` runs one scene over a list of parameter values (each point
//! an `edisks run`), `edisks report DIR` merges a sweep's points into
//! sweep.csv, figures and the reproduction report, `edisks plot DIR` draws
//! the figures only.

mod cli_movie;
mod cli_sweep;
mod exit;
mod progress;
mod say;
mod signals;
mod sweep;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

use edisks_run::{Options, Outcome};

use crate::progress::Terminal;

/// Event-driven molecular dynamics of inelastic hard disks under gravity.
/// Reduced units: disk diameter d = mass m = floor temperature kT_w = 1.
#[derive(Debug, Parser)]
#[command(name = "edisks", version)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a scene file (or continue a run with --resume DIR).
    Run(RunArgs),
    /// Run a scene over a list of values of one parameter (resumable).
    Sweep(cli_sweep::SweepArgs),
    /// Merge a sweep's finished points: sweep.csv, phases, figures, report.
    Report(cli_sweep::ReportArgs),
    /// Draw a sweep's figures only.
    Plot(cli_sweep::PlotArgs),
    /// Copy what a report reads of a sweep's finished points into a folder
    /// to commit (large tables compressed; no checkpoints or snapshots).
    Pack(cli_sweep::PackArgs),
    /// Render a run's trajectory.xyz to an animated GIF (disks to scale,
    /// coloured by speed, v_x or height).
    Movie(cli_movie::MovieArgs),
    /// Print a shell completion script, e.g.
    /// `edisks completions bash > ~/.local/share/bash-completion/completions/edisks`.
    Completions {
        /// bash, zsh, fish, elvish or powershell.
        shell: clap_complete::Shell,
    },
    /// Print the man page (roff), e.g. `edisks man > edisks.1; man ./edisks.1`.
    Man,
}

#[derive(Debug, Args)]
struct RunArgs {
    /// The scene file (TOML; see scenes/ for documented examples).
    #[arg(required_unless_present = "resume", conflicts_with = "resume")]
    scene: Option<PathBuf>,
    /// Output folder [default: runs/<scene file stem>].
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Override a scene key by its dotted path, e.g. --set gravity.lambda=181.8
    /// (the value is TOML; a bare word is a string). Repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
    /// No progress lines: stdout keeps the one result line, stderr only
    /// errors.
    #[arg(long, short)]
    quiet: bool,
    /// Write DIR/checkpoint.bin every S wall-clock seconds (overrides
    /// run.checkpoint_seconds; 0 = after every chunk of events).
    #[arg(long, value_name = "S")]
    checkpoint_seconds: Option<f64>,
    /// Continue the interrupted run in DIR from DIR/checkpoint.bin (or an
    /// earlier version's DIR/checkpoint.json).
    #[arg(long, value_name = "DIR", conflicts_with_all = ["out", "sets"])]
    resume: Option<PathBuf>,
    /// Start afresh even if the output folder holds an unfinished run.
    #[arg(long)]
    force: bool,
    /// Safe to repeat (a scheduler's re-queued job): skip this scene's
    /// finished run in the output folder, continue its interrupted one,
    /// start otherwise. The lines of a sweep's commands.txt use it.
    #[arg(long, conflicts_with_all = ["force", "resume"])]
    idempotent: bool,
}

/// Large arrays on huge pages: +20-27 % events/s at 1e5-1e6 disks, nothing
/// measurable below (docs/perf.md, "Memory at large N").
#[global_allocator]
static ALLOC: edisks_memory::HugePageAlloc = edisks_memory::HugePageAlloc;

fn main() -> ExitCode {
    signals::survive_file_size_limit();
    let cli = Cli::parse();
    let args = match cli.command {
        Command::Run(args) => args,
        Command::Sweep(a) => return cli_sweep::sweep(a),
        Command::Report(a) => return cli_sweep::report(a),
        Command::Plot(a) => return cli_sweep::plot(a),
        Command::Pack(a) => return cli_sweep::pack(a),
        Command::Movie(a) => return cli_movie::movie(a),
        Command::Completions { shell } => {
            let mut cmd = <Cli as clap::CommandFactory>::command();
            // Into a buffer: clap_complete panics on a failed write.
            let mut script = Vec::new();
            clap_complete::generate(shell, &mut cmd, "edisks", &mut script);
            say::say_bytes(&script);
            return ExitCode::from(exit::EXIT_OK);
        }
        Command::Man => {
            let cmd = <Cli as clap::CommandFactory>::command();
            let mut page = Vec::new();
            return match clap_mangen::Man::new(cmd).render(&mut page) {
                Ok(()) => {
                    say::say_bytes(&page);
                    ExitCode::from(exit::EXIT_OK)
                }
                Err(e) => {
                    eprintln!("error: writing the man page: {e}");
                    ExitCode::from(exit::EXIT_RUNTIME)
                }
            };
        }
    };
    let result = run(args);
    match result {
        Ok(Outcome::Complete(done)) => {
            say::say(&done.line);
            ExitCode::from(exit::EXIT_OK)
        }
        Ok(Outcome::Interrupted(stop)) => ExitCode::from(signals::exit_status(stop.code)),
        Ok(Outcome::AlreadyComplete(summary)) => {
            say::say(&format!(
                "{}: complete for this scene; nothing to run",
                summary.display()
            ));
            ExitCode::from(exit::EXIT_OK)
        }
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(exit::exit_status(&e))
        }
    }
}

fn run(args: RunArgs) -> anyhow::Result<Outcome> {
    let opts = Options {
        checkpoint_seconds: args.checkpoint_seconds,
        force: args.force,
    };
    if let Some(dir) = &args.resume {
        let mut terminal = Terminal::new(args.quiet)?;
        return Ok(edisks_run::resume(dir, &opts, &mut terminal)?);
    }
    let path = args.scene.expect("clap requires a scene without --resume");
    let loaded = edisks_run::load(&path, &args.sets)?;
    let out = args.out.unwrap_or_else(|| {
        let stem = path.file_stem().unwrap_or_default();
        PathBuf::from("runs").join(stem)
    });
    let mut terminal = Terminal::new(args.quiet)?;
    if args.idempotent {
        return Ok(edisks_run::run_idempotent(
            loaded,
            &out,
            &opts,
            &mut terminal,
        )?);
    }
    Ok(edisks_run::run_new(loaded, &out, &opts, &mut terminal)?)
}
