//! The command line's schema: the commands, their arguments and help (clap).

use clap::{Parser, Subcommand};
use std::path::PathBuf;

#[derive(Parser, Debug)]
#[command(
    name = "tissuegrowth",
    version,
    about = "Curvature-driven tissue growth in trenches and pores (Alias & Buenzli 2017)"
)]
pub struct Cli {
    #[command(subcommand)]
    pub(super) command: Command,
}

#[derive(Subcommand, Debug)]
pub(super) enum Command {
    /// Run every run of a manifest (a scene is a manifest of one run) into one HDF5 file.
    ///
    /// Runs already in the output file, or finished by an interrupted sweep, are reused;
    /// a run whose parameters changed has a new id and is computed afresh.
    Run(RunArgs),
    /// Merge the shard files of one manifest into one file, laid out as a whole sweep's.
    /// Refuses shards of different manifests or versions, overlapping and missing runs.
    Merge {
        /// Shard files.
        #[arg(required = true)]
        shards: Vec<PathBuf>,
        /// Merged file.
        #[arg(short, long)]
        output: PathBuf,
    },
    /// Write a Slurm job array (one shard per task) and a dependent merge job for a
    /// manifest, and print the command that submits them.
    Slurm(SlurmArgs),
    /// Fit the model to measured data: run the manifest's (A, D) grid (reusing finished
    /// runs), evaluate the paper's error function ε = α ε_PTA + ε_κ and the likelihood at
    /// every grid point, then minimise the objective over the free parameters (A, D,
    /// v0 = kf0·rho0) within their bounds from the grid's best point; store the maps and
    /// the estimate as `/fit` of the result file and print them.
    Fit(FitArgs),
    /// Print the runs a manifest expands to, with their estimated cost, without running.
    Plan { manifest: PathBuf },
    /// Check a result file: cell-number errors against a bound, runs that did not
    /// complete, and stored data that contradict themselves. Reads only.
    ///
    /// Exit status: 0 all within bounds, 1 a bound exceeded (or a numerical failure, or
    /// inconsistent data), 2 the file cannot be read.
    Check {
        file: PathBuf,
        /// Largest acceptable relative cell-number error |N(t) − N0 e^{−At}| / (N0 e^{−At}).
        #[arg(long, default_value_t = 1e-8)]
        max_cell_error: f64,
    },
}

#[derive(clap::Args, Debug)]
pub(super) struct RunArgs {
    /// Manifest or scene file (YAML).
    pub(super) manifest: PathBuf,
    /// Output file [default: results/<manifest name>.h5].
    #[arg(short, long)]
    pub(super) output: Option<PathBuf>,
    /// Worker threads [default: the machine's cores].
    #[arg(short, long)]
    pub(super) jobs: Option<usize>,
    /// Recompute every run.
    #[arg(long)]
    pub(super) force: bool,
    /// No progress output.
    #[arg(short, long)]
    pub(super) quiet: bool,
    /// Run only shard I of N (balanced by estimated cost) [default output:
    /// results/<name>.shard-I-of-N.h5]; `merge` joins the shards.
    #[arg(long, value_name = "I/N")]
    pub(super) shard: Option<String>,
    #[command(flatten)]
    pub(super) existing: ExistingArgs,
}

/// What may become of the runs already in the output file.
#[derive(clap::Args, Debug)]
pub(super) struct ExistingArgs {
    /// Write over a result file of another manifest (by default refused, the file left as
    /// it was); its runs are set aside like any this manifest does not have.
    #[arg(long)]
    pub(super) replace: bool,
    /// Drop the runs of the output file that this manifest does not have, instead of
    /// setting them aside in OUT.set-aside.h5.
    #[arg(long)]
    pub(super) prune: bool,
}

impl ExistingArgs {
    pub(super) fn existing(&self) -> tissuegrowth::runner::Existing {
        tissuegrowth::runner::Existing {
            replace: self.replace,
            prune: self.prune,
        }
    }
}

#[derive(clap::Args, Debug)]
pub(super) struct FitArgs {
    /// Manifest whose runs sweep A (`physics.depletion_rate`) and D
    /// (`physics.diffusivity`) over the measured shapes.
    pub(super) manifest: PathBuf,
    /// Measured tissue areas: CSV with columns shape, day, area_mm2.
    #[arg(long)]
    pub(super) data: PathBuf,
    /// Traced interfaces: CSV with columns shape, day, x_mm, y_mm, points in order.
    #[arg(long)]
    pub(super) interface: PathBuf,
    /// Result file [default: results/<manifest name>.h5].
    #[arg(short, long)]
    pub(super) output: Option<PathBuf>,
    /// Worker threads for the runs [default: the machine's cores].
    #[arg(short, long)]
    pub(super) jobs: Option<usize>,
    /// Weight α of ε_PTA in mm⁻³ [default: as the paper, mean ε_κ / mean ε_PTA].
    #[arg(long)]
    pub(super) alpha: Option<f64>,
    /// Arc length (mm) the curvature estimate of both interfaces spans.
    #[arg(long, default_value_t = tissuegrowth::fit::DEFAULT_KAPPA_WINDOW)]
    pub(super) kappa_window: f64,
    /// Compare every traced interface in ε_κ, not only each shape's last (the
    /// likelihood compares them all).
    #[arg(long)]
    pub(super) all_interface_days: bool,
    /// What the estimate minimises: `likelihood` (Gaussian area and front-distance
    /// residuals, noise levels estimated) or `epsilon` (the paper's error function)
    /// [default: the manifest's `fit.objective`, else likelihood].
    #[arg(long)]
    pub(super) objective: Option<String>,
    /// A free parameter of the estimate, NAME:LOWER:UPPER[:linear|log], NAME one of
    /// depletion_rate, diffusivity, v0 (repeat for each); replaces the manifest's
    /// `fit.free` [default: those the grid varies, over its extent].
    #[arg(long, value_name = "NAME:LOWER:UPPER[:SCALE]")]
    pub(super) free: Vec<String>,
    /// Points of each free parameter's profile likelihood, for its 95 % interval (0:
    /// none) [default: the manifest's `fit.profile.points`, else 15].
    #[arg(long)]
    pub(super) profile_points: Option<usize>,
    /// Leave the measured areas (and traced interfaces) of this day out of the fit and
    /// predict the areas with intervals [default: the manifest's `fit.hold_out.day`].
    #[arg(long)]
    pub(super) hold_out_day: Option<f64>,
    /// Only the grid: no estimate.
    #[arg(long)]
    pub(super) grid_only: bool,
    #[command(flatten)]
    pub(super) existing: ExistingArgs,
    /// No progress output.
    #[arg(short, long)]
    pub(super) quiet: bool,
}

#[derive(clap::Args, Debug)]
pub(super) struct SlurmArgs {
    pub(super) manifest: PathBuf,
    /// Number of shards (array tasks).
    #[arg(long)]
    pub(super) shards: usize,
    /// Wall-time limit per task (sbatch --time).
    #[arg(long, default_value = "04:00:00")]
    pub(super) time: String,
    /// Memory per task (sbatch --mem).
    #[arg(long, default_value = "2G")]
    pub(super) mem: String,
    /// Partition (sbatch --partition) [default: the cluster's].
    #[arg(long)]
    pub(super) partition: Option<String>,
    /// CPUs per task (sbatch --cpus-per-task); each task runs `-j` that many workers.
    #[arg(long, default_value_t = 2)]
    pub(super) cpus: usize,
    /// Directory for the scripts, shard files and logs [default: results/<name>.slurm].
    #[arg(long)]
    pub(super) dir: Option<PathBuf>,
}
