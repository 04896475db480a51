//! Command-line interface: argument parsing and the text each command prints.

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use tissuegrowth::experiment::load_scene;
use tissuegrowth::simulation::{run, Outcome, RunRecord};

#[derive(Parser, Debug)]
#[command(
    name = "tissuegrowth",
    version,
    about = "Curvature-driven tissue growth in trenches and pores (Alias & Buenzli 2017)"
)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run the single scene described by a YAML file and print a summary.
    Run {
        /// Scene file (geometry, physics, numerics, time).
        scene: PathBuf,
    },
}

/// What `main` turns into an exit status.
pub enum Status {
    /// The run completed, or ended with a physical event (pore closed).
    Ok,
    /// The run ended with a numerical failure.
    RunFailed,
}

pub fn try_main(cli: Cli) -> Result<Status, Box<dyn std::error::Error>> {
    match cli.command {
        Command::Run { scene } => {
            let scene = load_scene(&scene)?;
            let rec = run(&scene.spec);
            print!("{}", summary(&scene.name, &scene.spec, &rec));
            Ok(match rec.outcome {
                Outcome::Completed | Outcome::PoreClosed => Status::Ok,
                _ => Status::RunFailed,
            })
        }
    }
}

fn summary(name: &str, spec: &tissuegrowth::simulation::RunSpec, rec: &RunRecord) -> String {
    let n = &spec.numerics;
    let mut s = String::new();
    let scheme = match n.scheme {
        tissuegrowth::simulation::Scheme::Kt => format!("kt/{}", n.integrator.name()),
        tissuegrowth::simulation::Scheme::Fd => "fd".to_string(),
    };
    s += &format!("scene        {name}\n");
    s += &format!("scheme       {scheme}, {} cells\n", n.cells);
    s += &format!("outcome      {}", rec.outcome.name());
    if rec.outcome != Outcome::Completed {
        s += &format!(" at t = {:.6} day ({})", rec.outcome_time, rec.detail);
    }
    s += "\n";
    let st = &rec.status;
    s += &format!(
        "steps        {} (dt {:.3e} … {:.3e} day, max dt/limit {:.3})\n",
        st.steps, st.dt_min, st.dt_max, st.stability_ratio_max
    );
    if st.stability_violations > 0 {
        s += &format!(
            "WARNING      the forced dt exceeded the stability limit in {} steps (first at t = {:.6} day): results may be noise\n",
            st.stability_violations,
            st.first_violation_time.unwrap_or(0.0)
        );
    }
    let last = |v: &[f64]| v.last().copied().unwrap_or(f64::NAN);
    s += &format!("final time   {:.6} day\n", last(&rec.series.time));
    s += &format!(
        "N error      {:.3e} final, {:.3e} max (relative to N0 e^(-A t), N0 = {:.6e})\n",
        rec.final_cell_error(),
        rec.max_cell_error(),
        rec.n0
    );
    s += &format!("L            {:.6} mm final\n", last(&rec.series.length));
    s += &format!(
        "A_T          {:.6} mm^2 final\n",
        last(&rec.series.tissue_area)
    );
    s += &format!("wall time    {:.3} s\n", rec.wall_seconds);
    s
}
