//! What a run produced: its snapshots and series, outcome, and the counters of its time
//! stepping.

use super::Numerics;
use super::{Outcome, Series, Snapshot};

/// Counters of the time stepping, as Clawpack reports them per solve.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SolverStatus {
    pub steps: u64,
    pub dt_min: f64,
    pub dt_max: f64,
    /// Largest `dt / (stability limit)` taken.
    pub stability_ratio_max: f64,
    /// Steps whose forced `dt` exceeded the stability limit.
    pub stability_violations: u64,
    /// Largest [`diagnostics::flicker_fraction`] seen (concave-only law; sampled every
    /// [`FLICKER_CHECK_STEPS`] steps and at outputs), and when it first passed
    /// [`FLICKER_FRACTION`].
    pub flicker_max: f64,
    pub flicker_time: Option<f64>,
}

/// Steps between two flicker checks (each costs one curvature evaluation).
pub const FLICKER_CHECK_STEPS: u64 = 16;
/// Fraction of isolated secretion states from which a run is reported as flickering.
pub const FLICKER_FRACTION: f64 = 0.01;

/// What a run produced.
#[derive(Clone, Debug)]
pub struct RunRecord {
    pub snapshots: Vec<Snapshot>,
    pub series: Series,
    pub outcome: Outcome,
    /// Time the outcome was detected (the end time when completed).
    pub outcome_time: f64,
    pub detail: String,
    pub status: SolverStatus,
    pub wall_seconds: f64,
    pub n0: f64,
    /// The numerics this record was computed with (for `auto`: what it picked).
    pub numerics: Numerics,
    /// Cells of the solved sector (`numerics.cells` unless reduced by symmetry).
    pub sector_cells: usize,
    /// What `scheme: auto` picked and why.
    pub auto: Option<super::auto::AutoInfo>,
    /// Changes of the front's topology (`curve`), in order.
    pub events: Vec<crate::numerics::FrontEvent>,
}

impl RunRecord {
    /// Largest relative cell-number error over the recorded times.
    pub fn max_cell_error(&self) -> f64 {
        self.series.cell_error.iter().copied().fold(0.0, f64::max)
    }
    pub fn final_cell_error(&self) -> f64 {
        self.series.cell_error.last().copied().unwrap_or(0.0)
    }
}
