//! Command-line interface: [`args`] (the schema clap parses), the dispatch of each command
//! here, and [`report`] (the text each command prints).

mod args;
mod report;

pub use args::Cli;
use args::{Command, FitArgs, RunArgs, SlurmArgs};
use report::{check, fit_summary, plan, summary};
use signal_hook::consts::{SIGINT, SIGTERM};
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use tissuegrowth::experiment::{load_grid, Grid};
use tissuegrowth::runner::{sweep, Options, Report, SweepError};

/// What `main` turns into an exit status.
pub enum Status {
    /// Every run completed, or ended with a physical event (pore closed).
    Ok,
    /// Some run ended with a numerical failure.
    RunFailed,
    /// Stopped by SIGINT or SIGTERM after saving the finished runs.
    Interrupted,
}

pub fn try_main(cli: Cli) -> Result<Status, Box<dyn std::error::Error>> {
    match cli.command {
        Command::Run(args) => run(args),
        Command::Fit(args) => fit(args),
        Command::Plan { manifest } => {
            // Run by run, each line written as it is made: memory is one run's.
            let g = load_grid(&manifest)?;
            plan(&g, &mut |text| emit(text));
            Ok(Status::Ok)
        }
        Command::Merge { shards, output } => {
            let n = tissuegrowth::runner::merge(&shards, &output)?;
            emit(&format!(
                "merged {} shard files, {n} runs, into {}\n",
                shards.len(),
                output.display()
            ));
            Ok(Status::Ok)
        }
        Command::Slurm(args) => slurm(args),
        Command::Check {
            file,
            max_cell_error,
        } => {
            if max_cell_error.is_nan() || max_cell_error < 0.0 {
                return Err(format!("--max-cell-error must be ≥ 0, got {max_cell_error}").into());
            }
            // Run by run: memory is one run's, whatever the file's size.
            let reader = tissuegrowth::store::Reader::open(&file)?;
            let checks = reader
                .ids()?
                .iter()
                .map(|id| {
                    reader
                        .run(id)
                        .map(|r| tissuegrowth::store::check::check_run(&r))
                })
                .collect::<Result<Vec<_>, _>>()?;
            let (text, ok) = check(&file, &checks, max_cell_error);
            emit(&text);
            Ok(if ok { Status::Ok } else { Status::RunFailed })
        }
    }
}

/// `run`: the sweep of a manifest (or one shard of it) into its file.
fn run(a: RunArgs) -> Result<Status, Box<dyn std::error::Error>> {
    let g = load_grid(&a.manifest)?;
    let shard = a
        .shard
        .map(|s| tissuegrowth::experiment::shard::parse_shard(&s))
        .transpose()?;
    let g = match shard {
        Some((i, n)) => tissuegrowth::runner::shard(&g, i, n),
        None => g,
    };
    let default_name = match shard {
        Some((i, n)) => format!("{}.shard-{i}-of-{n}.h5", g.name),
        None => format!("{}.h5", g.name),
    };
    let mut opts = sweep_options(a.output, &default_name, a.jobs, a.force, a.quiet, shard)?;
    opts.existing = a.existing.existing();
    let out = opts.out.clone();
    let Some(report) = sweep_unless_interrupted(&g, &opts)? else {
        return Ok(Status::Interrupted);
    };
    emit(&summary(&g.name, &report, &out));
    Ok(status_of(&report))
}

/// `fit`: the manifest's (A, D) grid, the maps against the measured data, then the
/// estimate.
fn fit(a: FitArgs) -> Result<Status, Box<dyn std::error::Error>> {
    use tissuegrowth::fit::settings;
    let g = load_grid(&a.manifest)?;
    // The fit takes every run at once.
    let m = g.manifest();
    // The settings and data are read before anything runs: a typo there should not
    // cost a sweep.
    let fs = settings::overridden(
        settings::from_manifest(&m)?,
        &settings::CommandLine {
            objective: a.objective.as_deref(),
            free: &a.free,
            profile_points: a.profile_points,
            hold_out_day: a.hold_out_day,
        },
    )?;
    let measured = tissuegrowth::fit::data::load(&a.data, &a.interface)?;
    // Every row, the held-out ones too, must name a pore the manifest has on a day its
    // runs reach, and every pore must have data.
    tissuegrowth::fit::check_data(&m, &measured)?;
    let (fitted, held) = match &fs.hold_out {
        Some(h) => settings::split(measured.clone(), h)?,
        None => (measured.clone(), Vec::new()),
    };
    let mut opts = sweep_options(
        a.output,
        &format!("{}.h5", m.name),
        a.jobs,
        false,
        a.quiet,
        None,
    )?;
    opts.existing = a.existing.existing();
    let out = opts.out.clone();
    let Some(report) = sweep_unless_interrupted(&g, &opts)? else {
        return Ok(Status::Interrupted);
    };
    let (_, runs) = tissuegrowth::store::read_file(&out)?;
    let fo = tissuegrowth::fit::FitOptions {
        alpha: a.alpha,
        kappa_window: a.kappa_window,
        all_interface_days: a.all_interface_days,
        jobs: opts.jobs,
        cancel: Arc::clone(&opts.cancel),
    };
    let map = tissuegrowth::fit::error_map(&runs, &fitted, &fo)?;
    let estimate = if a.grid_only {
        Ok(None)
    } else {
        tissuegrowth::fit::profile::estimate_with_uncertainty(
            &m.runs, &runs, &fitted, &held, &map, &fs, &fo,
        )
    };
    // Stopped during the estimate: the grid's maps are kept all the same.
    let interrupted = opts.cancel.load(std::sync::atomic::Ordering::Relaxed);
    let estimate = match estimate {
        Err(e) if interrupted => {
            eprintln!("tissuegrowth: {e}");
            None
        }
        other => other?,
    };
    let (estimate, uncertainty) = match estimate {
        Some((e, u)) => (Some(e), u),
        None => (None, None),
    };
    tissuegrowth::store::write_fit(
        &out,
        &map,
        estimate.as_ref(),
        uncertainty.as_ref(),
        &measured,
    )?;
    emit(&fit_summary(
        &m,
        &report,
        &map,
        estimate.as_ref(),
        uncertainty.as_ref(),
        &fs,
        &out,
    ));
    Ok(if interrupted {
        Status::Interrupted
    } else {
        status_of(&report)
    })
}

/// `slurm`: the job array and merge job for a manifest, and the command that submits them.
fn slurm(a: SlurmArgs) -> Result<Status, Box<dyn std::error::Error>> {
    let m = load_grid(&a.manifest)?;
    let dir = a
        .dir
        .unwrap_or_else(|| PathBuf::from("results").join(format!("{}.slurm", m.name)));
    let job = tissuegrowth::runner::slurm::Job {
        manifest: a.manifest,
        name: m.name.clone(),
        shards: a.shards,
        time: a.time,
        mem: a.mem,
        partition: a.partition,
        cpus: a.cpus,
        dir,
        binary: std::env::current_exe()?,
    };
    let submit = tissuegrowth::runner::slurm::write_scripts(&job)?;
    emit(&format!("{submit}\n"));
    Ok(Status::Ok)
}

/// Write a report to standard output. A reader that has gone away (`plan | head`) is
/// not an error of the tool: what it did not read is dropped, as `head` asked.
fn emit(text: &str) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        if e.kind() != std::io::ErrorKind::BrokenPipe {
            eprintln!("tissuegrowth: writing to standard output: {e}");
        }
    }
}

/// The sweep, or `None` when SIGINT/SIGTERM stopped it (the message says how to resume).
fn sweep_unless_interrupted(g: &Grid, opts: &Options) -> Result<Option<Report>, SweepError> {
    match sweep(g, opts) {
        Err(e @ SweepError::Interrupted { .. }) => {
            eprintln!("tissuegrowth: {e}");
            Ok(None)
        }
        other => other.map(Some),
    }
}

/// Exit status of a finished sweep: a numerical failure in any run is exit 1.
fn status_of(report: &Report) -> Status {
    if report.failures.is_empty() {
        Status::Ok
    } else {
        Status::RunFailed
    }
}

/// Output path, workers and signal handling of a sweep.
fn sweep_options(
    output: Option<PathBuf>,
    default_name: &str,
    jobs: Option<usize>,
    force: bool,
    quiet: bool,
    shard: Option<(usize, usize)>,
) -> Result<Options, Box<dyn std::error::Error>> {
    let out = output.unwrap_or_else(|| PathBuf::from("results").join(default_name));
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        if !dir.is_dir() {
            if dir == std::path::Path::new("results") {
                std::fs::create_dir_all(dir)?;
            } else {
                return Err(format!("output directory {} does not exist", dir.display()).into());
            }
        }
    }
    let jobs = jobs.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
    if jobs == 0 {
        return Err("-j/--jobs must be at least 1".into());
    }
    let cancel = Arc::new(AtomicBool::new(false));
    for signal in [SIGINT, SIGTERM] {
        // A second Ctrl-C while the finished runs are being written ends at once.
        signal_hook::flag::register_conditional_shutdown(signal, 130, Arc::clone(&cancel))?;
        signal_hook::flag::register(signal, Arc::clone(&cancel))?;
    }
    Ok(Options {
        out,
        jobs,
        force,
        quiet,
        cancel,
        shard,
        existing: tissuegrowth::runner::Existing::default(),
    })
}
