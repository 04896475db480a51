//! Discretisations of the model: finite volumes (`kt`), finite differences (`fd`), and
//! the pieces they are built from. Nothing here reads files or knows about threads.

pub mod boundary;
pub mod driver;
pub mod fd;
pub mod hamilton_jacobi;
pub mod imex;
pub mod integrators;
pub mod kt;
pub mod kt_hj;
pub mod quadrature;
pub mod reconstruction;
pub mod time_control;
pub mod tridiagonal;

pub use integrators::Integrator;

/// How `kt` advances the front (the thickness `r`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Front {
    /// The paper's conservative system: the slope `sigma = r_s` is a conserved unknown of
    /// its own and `r_t = kf eta`. At kinks `sigma` is smeared and the cells there lag.
    #[default]
    Slope,
    /// `r` by an upwind Hamilton–Jacobi scheme from its own one-sided slopes, the cells'
    /// geometry from `r` alone ([`kt_hj`]): no notch at kinks.
    HamiltonJacobi,
}

impl Front {
    pub const ALL: [Front; 2] = [Front::Slope, Front::HamiltonJacobi];
    pub fn name(self) -> &'static str {
        match self {
            Front::Slope => "slope",
            Front::HamiltonJacobi => "hamilton-jacobi",
        }
    }
    /// The scheme's short name on this front, as reports and charts label it.
    pub fn scheme_label(self) -> &'static str {
        match self {
            Front::Slope => "kt",
            Front::HamiltonJacobi => "kt-hj",
        }
    }
}

/// How the time step is chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StepPolicy {
    /// `dt = safety × (stability limit)`, recomputed every step from the current state.
    Adaptive { safety: f64 },
    /// A forced step; the solver still computes its stability limit so a run that
    /// exceeds it can say so.
    Fixed { dt: f64 },
}

/// What one step did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepInfo {
    pub dt: f64,
    /// The step the scheme's stability analysis allows at the start of this step.
    pub dt_limit: f64,
}

/// The interface as every scheme can report it: thickness `r`, projected density `eta`,
/// density `rho` and metric `g` at the cell centres.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct InterfaceView {
    pub r: Vec<f64>,
    pub eta: Vec<f64>,
    pub rho: Vec<f64>,
    /// The metric `g = |γ_s|` of each cell as the scheme measures it (`L = Σ g Δs`).
    pub g: Vec<f64>,
}

/// Cheap checks on the state after a step, for outcome detection.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Health {
    pub finite: bool,
    pub min_rho: f64,
    pub max_rho: f64,
    pub min_r: f64,
    pub max_abs_slope: f64,
    /// `max |r_s| / r`: how close the polar parameterisation is to a radial tangent.
    pub max_slope_ratio: f64,
    /// `Σ eta_i` and `Σ g_i` over the cells (times Δs: N and L).
    pub eta_sum: f64,
    pub g_sum: f64,
    /// Fraction of the cells where ρ has a strict local extremum of more than round-off
    /// on both sides: near 1/2 for a grid-scale zigzag, a few cells in a resolved state.
    pub zigzag_fraction: f64,
}

/// A time-stepping scheme bound to one run's state.
pub trait Solver: Send {
    fn scheme(&self) -> &'static str;
    /// Advance from `t` by one step no longer than `max_dt`.
    fn step(&mut self, t: f64, policy: StepPolicy, max_dt: f64) -> StepInfo;
    /// Undo the last step (its result failed a check).
    fn rollback(&mut self);
    fn view(&self, t: f64) -> InterfaceView;
    fn health(&self, t: f64) -> Health;
    /// The whole state, for a step controller that tries a step and goes back.
    fn save(&self, into: &mut Vec<f64>);
    fn load(&mut self, from: &[f64]);
    /// The thickness `r` of the solved cells (what a time-error estimate compares).
    fn thickness(&self) -> &[f64];
}

/// One cell as the health check sees it: thickness, slope, projected density, density
/// and metric.
pub(crate) struct CellState {
    pub r: f64,
    pub r_s: f64,
    pub eta: f64,
    pub rho: f64,
    pub g: f64,
}

/// Accumulates `Health` over the `n` cells that `cell` describes, without building a
/// view: it runs after every step.
pub(crate) fn health_of(
    n: usize,
    cell: impl Fn(usize) -> CellState,
    polar: bool,
    ends: boundary::Ends,
) -> Health {
    let mut h = Health {
        finite: true,
        min_rho: f64::INFINITY,
        max_rho: f64::NEG_INFINITY,
        min_r: f64::INFINITY,
        max_abs_slope: 0.0,
        max_slope_ratio: 0.0,
        eta_sum: 0.0,
        g_sum: 0.0,
        zigzag_fraction: 0.0,
    };
    // ρ of the two cells before the current one, to find extrema in one pass.
    let (mut first, mut second) = (0.0, 0.0);
    let (mut before, mut prev) = (0.0, 0.0);
    let mut zigzags = 0usize;
    let extremum = |a: f64, b: f64, c: f64| {
        let tol = ZIGZAG_TOLERANCE * a.abs().max(b.abs()).max(c.abs());
        let (l, r) = (b - a, c - b);
        (l > tol && r < -tol) || (l < -tol && r > tol)
    };
    for i in 0..n {
        let c = cell(i);
        match i {
            0 => first = c.rho,
            1 => second = c.rho,
            _ => zigzags += usize::from(extremum(before, prev, c.rho)),
        }
        (before, prev) = (prev, c.rho);
        h.finite &= c.r.is_finite() && c.r_s.is_finite() && c.rho.is_finite() && c.eta.is_finite();
        h.min_rho = h.min_rho.min(c.rho);
        h.max_rho = h.max_rho.max(c.rho);
        h.min_r = h.min_r.min(c.r);
        h.max_abs_slope = h.max_abs_slope.max(c.r_s.abs());
        if polar {
            h.max_slope_ratio = h.max_slope_ratio.max(c.r_s.abs() / c.r.abs());
        }
        h.eta_sum += c.eta;
        h.g_sum += c.g;
    }
    if n >= 3 {
        // The periodic wrap: extrema at the last and the first cell. Beyond a mirror end
        // lies the end cell's own reflection, so no end cell is a strict extremum.
        if ends == boundary::Ends::Periodic {
            zigzags += usize::from(extremum(before, prev, first));
            zigzags += usize::from(extremum(prev, first, second));
        }
        h.zigzag_fraction = zigzags as f64 / n as f64;
    }
    h
}

/// Relative size of a step in ρ that counts towards an oscillation: far above round-off
/// (~1e-16 in a uniform state), and above the 0.2 % ripple the concave-only law leaves on
/// flat sides (reported separately as flicker); an unstable step passes it within steps.
const ZIGZAG_TOLERANCE: f64 = 1e-2;
