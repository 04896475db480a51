//! What one run is asked to do: its scheme and numerics with their defaults, its output
//! times, and the whole spec (substrate, physics, numerics, time).

use super::auto;
use crate::geometry::Substrate;
use crate::model::Physics;
use crate::numerics::reconstruction::Limiter;
use crate::numerics::{Front, Integrator, StartingCells};

/// Which discretisation a run uses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Scheme {
    /// Kurganov–Tadmor finite volumes on the conservative system.
    Kt,
    /// Semi-implicit finite differences on the non-conservative system.
    Fd,
    /// Front tracking on a polygon ([`crate::numerics::curve`]): any closed outline of a
    /// pore, star-shaped or not.
    Curve,
    /// The cheapest `kt` method and grid that meet `tolerance`, the interface-position
    /// error (mm, largest over the interface and the outputs): [`auto::run_auto`], which
    /// starts from the rest of [`Numerics`] (set by [`Numerics::auto`]) and solves with
    /// [`Scheme::Kt`].
    Auto { tolerance: f64 },
}

impl Scheme {
    pub fn kind(self) -> SchemeName {
        match self {
            Scheme::Kt => SchemeName::Kt,
            Scheme::Fd => SchemeName::Fd,
            Scheme::Curve => SchemeName::Curve,
            Scheme::Auto { .. } => SchemeName::Auto,
        }
    }
    pub fn name(self) -> &'static str {
        self.kind().name()
    }
    pub fn tolerance(self) -> Option<f64> {
        match self {
            Scheme::Auto { tolerance } => Some(tolerance),
            _ => None,
        }
    }
    pub fn is_auto(self) -> bool {
        self.tolerance().is_some()
    }
    /// `kt` or `auto` (whose solves are `kt`'s): the finite-volume family, with its
    /// integrators, limiters, fronts and mirror reductions.
    pub fn finite_volume(self) -> bool {
        matches!(self, Scheme::Kt | Scheme::Auto { .. })
    }
}

crate::named! {
    /// What `numerics.scheme` may say: a scheme, or `auto`, which picks one.
    pub enum SchemeName as "scheme" { Kt = "kt", Fd = "fd", Curve = "curve", Auto = "auto" }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Numerics {
    pub scheme: Scheme,
    /// Time integrator of `kt` (the semi-implicit `fd` scheme has its own).
    pub integrator: Integrator,
    /// Number of grid cells along the interface.
    pub cells: usize,
    /// Fraction of the stability limit used by the adaptive step.
    pub safety: f64,
    /// Forced time step; `None` for the adaptive step.
    pub dt: Option<f64>,
    pub max_steps: u64,
    /// A pore counts as closed when its smallest radius falls below this fraction of
    /// its initial mean radius.
    pub closure_fraction: f64,
    /// Largest relative cell-number error before the run ends as `cells_not_conserved`.
    pub cell_error_limit: f64,
    /// Solve one sector of a symmetric scene and repeat it (see [`symmetry_copies`]).
    pub symmetry: bool,
    /// Slope limiter of `kt`'s reconstruction.
    pub limiter: Limiter,
    /// How `kt` advances the front.
    pub front: Front,
    /// Step-doubling control of the time error (mm of interface position over the
    /// run; see [`crate::numerics::time_control`]); `None`: the step is set by
    /// stability alone.
    pub time_tolerance: Option<f64>,
    /// What `kt` starts its cells from (`fd` starts from `rho0` at points).
    pub starting_cells: StartingCells,
}

impl Numerics {
    /// The time stepping as ids and files name it: the integrator of `kt` (and `auto`),
    /// `fd`'s and `curve`'s own otherwise.
    pub fn stepping(&self) -> &'static str {
        match self.scheme {
            Scheme::Fd => crate::numerics::fd::STEPPING,
            Scheme::Curve => crate::numerics::curve::STEPPING,
            Scheme::Kt | Scheme::Auto { .. } => self.integrator.name(),
        }
    }

    /// Right-hand-side evaluations per step (`fd`: one; `curve`: its motion's three).
    pub fn stages(&self) -> usize {
        match self.scheme {
            Scheme::Fd => 1,
            Scheme::Curve => 3,
            Scheme::Kt | Scheme::Auto { .. } => self.integrator.stages(),
        }
    }

    /// Order of the time stepping (`fd`: first; `curve`: second, by its splitting).
    pub fn order(&self) -> usize {
        match self.scheme {
            Scheme::Fd => 1,
            Scheme::Curve => 2,
            Scheme::Kt | Scheme::Auto { .. } => self.integrator.order(),
        }
    }

    pub fn new(scheme: Scheme, cells: usize) -> Self {
        Numerics {
            scheme,
            integrator: Integrator::SspRk3,
            cells,
            safety: DEFAULT_SAFETY,
            dt: None,
            max_steps: DEFAULT_MAX_STEPS,
            closure_fraction: DEFAULT_CLOSURE_FRACTION,
            cell_error_limit: DEFAULT_CELL_ERROR_LIMIT,
            symmetry: false,
            limiter: Limiter::Minmod,
            front: Front::Slope,
            time_tolerance: None,
            starting_cells: StartingCells::Metric,
        }
    }

    /// `scheme: auto` with `tolerance` (mm), from the start of its grid ladder.
    pub fn auto(tolerance: f64) -> Self {
        let mut n = Numerics::new(Scheme::Auto { tolerance }, auto::START_CELLS);
        n.integrator = Integrator::ImexSsp2;
        n.symmetry = true;
        n
    }
}

pub const DEFAULT_SAFETY: f64 = 0.8;
pub const DEFAULT_MAX_STEPS: u64 = 20_000_000;
pub const DEFAULT_CLOSURE_FRACTION: f64 = 1e-3;
/// Relative cell-number error beyond which a run ends as `cells_not_conserved`: the
/// paper's own scheme lost 3 %, and `kt` stays at round-off.
pub const DEFAULT_CELL_ERROR_LIMIT: f64 = 0.01;
/// Largest `safety` accepted: above 1 only to map where methods fail.
pub const MAX_SAFETY: f64 = 16.0;

/// Output times: always `0`, then the requested times up to `end`, then `end`.
#[derive(Clone, Debug, PartialEq)]
pub struct TimeSpec {
    pub end: f64,
    pub outputs: Vec<f64>,
}

impl TimeSpec {
    /// `0, every, 2·every, …, end`.
    pub fn every(end: f64, every: f64) -> Self {
        let count = (end / every - 1e-9).floor() as usize;
        let mut outputs: Vec<f64> = (1..=count).map(|k| k as f64 * every).collect();
        outputs.push(end);
        TimeSpec { end, outputs }
    }
    pub fn at(end: f64, times: &[f64]) -> Self {
        let mut outputs: Vec<f64> = times
            .iter()
            .copied()
            .filter(|&t| t > 0.0 && t < end)
            .collect();
        outputs.sort_by(f64::total_cmp);
        outputs.dedup();
        outputs.push(end);
        TimeSpec { end, outputs }
    }
}

/// Everything one run needs.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSpec {
    pub substrate: Substrate,
    pub physics: Physics,
    pub numerics: Numerics,
    pub time: TimeSpec,
}
