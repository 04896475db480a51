//! A run's expected cost without running it, for ranking and balancing sweeps.

use super::factory::build;
use super::{symmetry_copies, RunSpec};
use crate::numerics::StepPolicy;

/// A run's expected cost, from the stability limit of its initial state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    pub steps: f64,
    /// Cell updates: cells × stages × steps.
    pub cell_updates: f64,
}

/// Estimate a run's cost without running it: one step of a throwaway solver gives the
/// initial stability limit. Closing pores and forming cusps shrink the step later, so
/// this is a lower bound, good for ranking and balancing runs. An `auto` run costs at
/// least its ladder's first solve: the auto spec itself where that is `kt` (it starts
/// from `kt`'s numerics), the `curve` solve it starts with on an outline that is not
/// star-shaped (which `kt` cannot build).
pub fn estimate(spec: &RunSpec) -> Estimate {
    if let Some(first) = super::auto::first_curve_solve(spec) {
        return estimate(&first);
    }
    let (mut solver, _) = build(spec);
    let policy = match spec.numerics.dt {
        Some(dt) => StepPolicy::Fixed { dt },
        None => StepPolicy::Adaptive {
            safety: spec.numerics.safety,
        },
    };
    let info = solver.step(0.0, policy, spec.time.end);
    let dt0 = info.dt.max(f64::MIN_POSITIVE);
    let steps = (spec.time.end / dt0)
        .ceil()
        .min(spec.numerics.max_steps as f64);
    let stages = spec.numerics.stages() as f64;
    Estimate {
        steps,
        cell_updates: steps * stages * (spec.numerics.cells / symmetry_copies(spec)) as f64,
    }
}
