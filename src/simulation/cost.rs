//! A run's expected cost without running it, for ranking and balancing sweeps and for
//! `plan`.

use super::auto::{ladder_solves, Climb};
use super::factory::build;
use super::{symmetry_copies, Numerics, RunSpec, Scheme};
use crate::numerics::{Integrator, StepPolicy};

/// A run's expected cost.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    pub steps: f64,
    /// Cell updates: cells × stages × steps.
    pub cell_updates: f64,
    /// Seconds on one core: the cell updates at their scheme's [`ns_per_cell_update`].
    pub seconds: f64,
}

impl Estimate {
    const ZERO: Estimate = Estimate {
        steps: 0.0,
        cell_updates: 0.0,
        seconds: 0.0,
    };

    fn plus(self, o: Estimate) -> Estimate {
        Estimate {
            steps: self.steps + o.steps,
            cell_updates: self.cell_updates + o.cell_updates,
            seconds: self.seconds + o.seconds,
        }
    }
}

/// Nanoseconds per estimated cell update of a whole run, by method: the CPU seconds of
/// the paper's manifests run one run at a time (`make plan-check`; CPU rather than wall
/// time, which other work on a shared machine inflates up to 5-fold) over the estimate's
/// cell updates, so that they hold what the estimate leaves out: health checks, outputs,
/// the steps a forming cusp adds below the initial limit. `make bench`'s stage kernels
/// alone cost 4–8 ns on `kt`. docs/performance.md ("What `plan` estimates") has how
/// close the estimate comes per manifest.
pub fn ns_per_cell_update(n: &Numerics) -> f64 {
    match n.scheme {
        Scheme::Kt | Scheme::Auto { .. } if n.integrator == Integrator::ImexSsp2 => NS_KT_IMEX,
        Scheme::Kt | Scheme::Auto { .. } => NS_KT_EXPLICIT,
        Scheme::Fd => NS_FD,
        Scheme::Curve => NS_CURVE,
    }
}

/// `kt` with an explicit integrator: the median of circle-validation, cosine-trench and
/// polygon-pores (55, 7, 20 ns; SSP-RK3; circle-validation's pores close, and the steps
/// before a closure shrink with the radius, which the estimate does not see).
const NS_KT_EXPLICIT: f64 = 20.0;
/// `kt` with IMEX-SSP2 (`auto` picks it on every scene but the uniform ones): the
/// manifests that run it for more than 0.6 s of CPU, `auto`'s included (in smaller ones
/// the tool's start and the file's writing weigh): concave-only-timestep 41, the auto
/// length sweep 48, the reference length sweep 36, auto polygon-pores 120 ns (its
/// triangle closes).
const NS_KT_IMEX: f64 = 50.0;
/// `fd`, which no paper manifest runs: `make bench`'s 44–63 ns per cell per step.
const NS_FD: f64 = 50.0;
/// `curve`, per point and stage: experiments/outlines/non-star.yaml, whose runs take
/// 63–89 times the steps of the initial limit (its step follows the shortest edge as the
/// voids shrink).
const NS_CURVE: f64 = 4500.0;

/// Estimate a run's cost without running it. A fixed method: one step of a throwaway
/// solver gives the initial stability limit, and the steps to the end at that limit (a
/// lower bound: closing pores and forming cusps shrink the step later). An `auto` run:
/// the sum of that estimate over the solves its ladder usually runs ([`Climb::Usual`]:
/// the grids it usually needs, then its time check), which may be several times off for
/// a scene that needs more or fewer grids than usual; [`ladder_estimate`] gives the least
/// and the most.
pub fn estimate(spec: &RunSpec) -> Estimate {
    if spec.numerics.scheme.is_auto() {
        return ladder_estimate(spec, Climb::Usual);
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
    let cell_updates = steps * stages * (spec.numerics.cells / symmetry_copies(spec)) as f64;
    Estimate {
        steps,
        cell_updates,
        seconds: cell_updates * ns_per_cell_update(&spec.numerics) * 1e-9,
    }
}

/// The cost of an `auto` run's ladder climbed as `climb` says: the sum of [`estimate`]
/// over its solves ([`ladder_solves`]); zero for a run that is not `auto`.
pub fn ladder_estimate(spec: &RunSpec, climb: Climb) -> Estimate {
    ladder_solves(spec, climb)
        .iter()
        .map(estimate)
        .fold(Estimate::ZERO, Estimate::plus)
}
