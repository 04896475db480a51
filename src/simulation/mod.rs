//! One run: its settings, the solver built for them, the time loop that steps it to the
//! output times and stops at the first event with a named outcome, and what it records.
//! `auto` sits above the single-run loop: [`run_cancellable`] dispatches to it, and it
//! solves through [`solve`].
//!
//! Rooms: [`settings`] (the spec and its defaults), [`factory`] (scheme and layout for a
//! spec), [`symmetry`] (sector reduction), [`run`](mod@run) (the time loop), [`outcome`]
//! (the checks after each step), [`diagnostics`] (what an output records), [`result`]
//! (the run record), [`cost`] (the cost model), [`auto`] (the search for a method and grid),
//! [`fronts`] (the distance between two tracked fronts, which `auto` compares `curve`'s by).

pub mod auto;
mod cost;
mod diagnostics;
mod factory;
pub mod fronts;
mod outcome;
mod result;
pub mod run;
mod settings;
mod symmetry;

pub use cost::{estimate, ladder_estimate, ns_per_cell_update, Estimate};
pub use diagnostics::{Series, Snapshot};
pub use outcome::{is_failure, Outcome};
pub use result::{RunRecord, SolverStatus, FLICKER_CHECK_STEPS, FLICKER_FRACTION};
pub use run::{cell_error, solve};
pub use settings::*;
pub use symmetry::{symmetry_copies, symmetry_reduction, Reduction};

/// Run one simulation to its end time or its first event.
pub fn run(spec: &RunSpec) -> RunRecord {
    run_cancellable(spec, &std::sync::atomic::AtomicBool::new(false)).expect("never cancelled")
}

/// [`run`], abandoned (`None`) as soon as `cancel` is set: `scheme: auto` searches
/// ([`auto::run_auto`]), every other scheme is solved once ([`solve`]).
pub fn run_cancellable(
    spec: &RunSpec,
    cancel: &std::sync::atomic::AtomicBool,
) -> Option<RunRecord> {
    if spec.numerics.scheme.is_auto() {
        auto::run_auto(spec, cancel)
    } else {
        solve(spec, cancel)
    }
}
