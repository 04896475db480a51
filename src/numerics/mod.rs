//! Discretisations of the model: finite volumes (`kt`), finite differences (`fd`), and
//! the pieces they are built from. Nothing here reads files or knows about threads.

pub mod boundary;
pub mod curve;
pub mod driver;
pub mod fd;
pub mod hamilton_jacobi;
pub mod imex;
pub mod integrators;
pub mod kt;
pub mod kt_hj;
pub mod reconstruction;
pub mod time_control;
pub mod tridiagonal;

pub use integrators::Integrator;

/// Smallest grid (or symmetry sector) a scheme is run on: the stencils reach two cells
/// each way.
pub const MIN_CELLS: usize = 8;
/// The finest grid a manifest may ask for: a bound against typing errors (2^24 cells, far
/// beyond any converged scene), not a limit of the schemes.
pub const MAX_CELLS: usize = 1 << 24;

crate::named! {
    /// How `kt` advances the front (the thickness `r`).
    #[derive(Default)]
    pub enum Front as "front update" {
        /// The paper's conservative system: the slope `sigma = r_s` is a conserved unknown
        /// of its own and `r_t = kf eta`. At kinks `sigma` is smeared and the cells there
        /// lag.
        #[default]
        Slope = "slope",
        /// `r` by an upwind Hamilton–Jacobi scheme from its own one-sided slopes, the
        /// cells' geometry from `r` alone ([`kt_hj`]): no notch at kinks.
        HamiltonJacobi = "hamilton-jacobi",
    }
}

crate::named! {
    /// What a finite-volume scheme starts its cells from: `eta = rho0 ×` each cell's
    /// length over its width.
    #[derive(Default)]
    pub enum StartingCells as "starting cells" {
        /// The scheme's own metric of the sampled cell (`g(r_i, sigma_i)`, or the Godunov
        /// metric on the Hamilton–Jacobi front). A corner inside a cell is counted as the
        /// steeper side over the whole cell: N0 and the cells' places are off by O(Δs)
        /// at every corner, with a sign that follows the corner's place in its cell.
        #[default]
        Metric = "metric",
        /// Each cell's exact arc length ([`crate::geometry::Sampled::with_arcs`]), the
        /// exact cell average of `eta = rho0 g`: N0 is exact whatever the grid.
        Exact = "exact",
    }
}

impl Front {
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

/// Bounds on a state's [`Health`] from a cheaper pass than the health check's: the
/// density and the metric in single precision (no double-precision square root or
/// division per cell), the sums, extrema of `r` and slopes exact. Enough to tell that a
/// state surely passes every check; when it may not, the caller checks the exact
/// [`Health`], so that every outcome is the one the exact check gives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HealthBounds {
    /// Every cell finite, and its `eta` and `g²` within the range where the single
    /// precision values keep their relative accuracy (the bounds below hold only then).
    pub in_range: bool,
    /// At most [`Health::min_rho`], and at least [`Health::max_rho`].
    pub min_rho_lo: f64,
    pub max_rho_hi: f64,
    /// `Health::g_sum` lies within these.
    pub g_sum_lo: f64,
    pub g_sum_hi: f64,
    /// At least [`Health::zigzag_fraction`]: cells that may be extrema are counted.
    pub zigzag_hi: f64,
    /// At least [`Health::max_slope_ratio`].
    pub slope_ratio_hi: f64,
    /// Exactly [`Health`]'s.
    pub eta_sum: f64,
    pub max_abs_slope: f64,
    pub min_r: f64,
}

/// A time-stepping scheme bound to one run's state.
pub trait Solver: Send {
    /// Advance from `t` by one step no longer than `max_dt`.
    fn step(&mut self, t: f64, policy: StepPolicy, max_dt: f64) -> StepInfo;
    /// Undo the last step (its result failed a check).
    fn rollback(&mut self);
    fn view(&self, t: f64) -> InterfaceView;
    fn health(&self, t: f64) -> Health;
    /// Cheaper bounds on [`Solver::health`], where the scheme has them.
    fn health_bounds(&self, _t: f64) -> Option<HealthBounds> {
        None
    }
    /// The whole state, for a step controller that tries a step and goes back.
    fn save(&self, into: &mut Vec<f64>);
    fn load(&mut self, from: &[f64]);
    /// The thickness `r` of the solved cells (what a time-error estimate compares).
    fn thickness(&self) -> &[f64];
    /// The interface's points, where the scheme tracks them itself (`curve`) rather than
    /// placing them at `r` along a grid in `s`.
    fn tracked(&self) -> Option<Tracked> {
        None
    }
    /// Cells that have left the interface (where the front met itself, or a void closed
    /// while others remain), decayed to now: `N = N0 e^{−At} − cells_left` exactly.
    fn cells_left(&self) -> f64 {
        0.0
    }
    /// What happened to the front's topology so far, in order.
    fn front_events(&self) -> &[FrontEvent] {
        &[]
    }
}

crate::named! {
    /// A change of the tracked front's topology.
    pub enum FrontEventKind as "front event" {
        /// Two parts of the front met: it was cut there into separate voids.
        Pinch = "pinch",
        /// A void closed while others remain; it is dropped with its cells.
        Closed = "closed",
    }
}

/// `Σ cells e^{−A(t − time)}` over the events up to `t`: the cells that have left the
/// interface by then, decayed (what [`Solver::cells_left`] tracks step by step).
pub fn cells_left(events: &[FrontEvent], depletion_rate: f64, t: f64) -> f64 {
    events
        .iter()
        .filter(|e| e.time <= t)
        .map(|e| e.cells * (-depletion_rate * (t - e.time)).exp())
        .sum()
}

/// One change of the front's topology: when, where, the cells that left the interface
/// with it, and the tissue area it added at once (a closed void's last area; at a pinch,
/// minus the area both fronts had covered, which the bisection to the first meeting
/// keeps at round-off). With them, `A_T(t) = kf ∫ N dt + Σ area` and
/// `N(t) = N0 e^{−At} − Σ cells e^{−A(t − time)}`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrontEvent {
    pub time: f64,
    pub kind: FrontEventKind,
    pub x: f64,
    pub y: f64,
    pub cells: f64,
    pub area: f64,
}

impl FrontEvent {
    /// From its numbers in the order of the layout's `EVENT_NUMBERS` (time, x, y, cells,
    /// area), as a file stores them.
    pub fn from_numbers(kind: FrontEventKind, [time, x, y, cells, area]: [f64; 5]) -> Self {
        FrontEvent {
            time,
            kind,
            x,
            y,
            cells,
            area,
        }
    }
}

/// An interface tracked as points ([`Solver::tracked`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Tracked {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// Curvature at each point (1/mm), negative where concave.
    pub kappa: Vec<f64>,
    /// `A_T`, the tissue area produced since the start.
    pub tissue_area: f64,
    /// Which void each point is on (0, 1, … in the order the front was cut).
    pub component: Vec<i32>,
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
///
/// Cells are taken in blocks on the stack and each check is a separate pass over the
/// block, so that every pass vectorises: one pass over all cells with a running minimum,
/// sum and zigzag count is a chain of loop-carried dependencies, and cost as much as a
/// whole Runge–Kutta stage. The sums run in four lanes; they feed only the
/// conservation and blow-up checks, whose thresholds are far above the round-off by
/// which that order differs.
pub(crate) fn health_of(
    n: usize,
    cell: impl Fn(usize) -> CellState,
    polar: bool,
    ends: boundary::Ends,
) -> Health {
    const BLOCK: usize = 64;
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
    let (mut eta_lanes, mut g_lanes) = ([0.0f64; 4], [0.0f64; 4]);
    // `rho[0..2]` carry the two cells before the block, to find extrema across blocks.
    let mut rho = [0.0f64; BLOCK + 2];
    let (mut r, mut r_s, mut eta, mut g) = ([0.0; BLOCK], [0.0; BLOCK], [0.0; BLOCK], [0.0; BLOCK]);
    let (mut first, mut second) = (0.0, 0.0);
    let mut zigzags = 0usize;
    for start in (0..n).step_by(BLOCK) {
        let len = BLOCK.min(n - start);
        for j in 0..len {
            let c = cell(start + j);
            (r[j], r_s[j], eta[j], g[j], rho[j + 2]) = (c.r, c.r_s, c.eta, c.g, c.rho);
        }
        if start == 0 {
            (first, second) = (rho[2], rho[3.min(len + 1)]);
        }
        let (r, r_s, eta, g) = (&r[..len], &r_s[..len], &eta[..len], &g[..len]);
        h.bounds_of_block(r, r_s, eta, &rho[2..len + 2], polar);
        for (j, (e, g)) in eta.iter().zip(g).enumerate() {
            eta_lanes[j % 4] += e;
            g_lanes[j % 4] += g;
        }
        // Strict extrema of cells start + j, j ≥ 2 − start (the first two cells have
        // their neighbours before them only through the periodic wrap, below).
        let from = 2usize.saturating_sub(start);
        zigzags += rho
            .windows(3)
            .take(len)
            .skip(from)
            .map(|w| usize::from(extremum(w[0], w[1], w[2])))
            .sum::<usize>();
        (rho[0], rho[1]) = (rho[len], rho[len + 1]);
    }
    h.eta_sum = (eta_lanes[0] + eta_lanes[1]) + (eta_lanes[2] + eta_lanes[3]);
    h.g_sum = (g_lanes[0] + g_lanes[1]) + (g_lanes[2] + g_lanes[3]);
    if n >= 3 {
        // The periodic wrap: extrema at the last and the first cell. Beyond a mirror end
        // lies the end cell's own reflection, so no end cell is a strict extremum.
        let (before, prev) = (rho[0], rho[1]);
        if ends == boundary::Ends::Periodic {
            zigzags += usize::from(extremum(before, prev, first));
            zigzags += usize::from(extremum(prev, first, second));
        }
        h.zigzag_fraction = zigzags as f64 / n as f64;
    }
    h
}

/// Cells `start .. start + len` as [`health_bounds_of`] sees them besides their
/// thickness and slope: projected density and the metric squared (`g = sqrt(g2)`), each
/// in `[..len]`.
pub(crate) struct CellBlock {
    pub eta: [f64; BOUNDS_BLOCK],
    pub g2: [f64; BOUNDS_BLOCK],
}

/// Cells per block of [`health_bounds_of`]: its arrays fit in the first-level cache
/// beside the state, and its reductions to scalars are rare.
pub(crate) const BOUNDS_BLOCK: usize = 256;

/// Largest `|eta|` (and smallest nonzero one) and the range of `g²` within which the
/// single-precision `g = sqrt(g²)` and `rho = eta / g` of [`health_bounds_of`] are normal
/// numbers, so within 4 single-precision roundings (2.4e-7) of the exact ones.
const BOUNDS_ETA: (f64, f64) = (1e-25, 1e20);
const BOUNDS_G2: (f64, f64) = (1e-20, 1e20);
/// Relative margin of the bounds on `rho` and `Σ g`: far above their errors (2.4e-7 and
/// 2.2e-6).
const BOUNDS_SLACK: f64 = 1e-5;
/// A cell may be a strict extremum of ρ if it is one by this tolerance on the single
/// precision values, 1 % below [`ZIGZAG_TOLERANCE`]: that margin is far above their
/// error, so every cell the exact check counts is counted.
const ZIGZAG_TOLERANCE_LOW: f32 = (0.99 * ZIGZAG_TOLERANCE) as f32;
/// `|r_s| ≤ this × |r|` bounds the ratio below [`HealthBounds::slope_ratio_hi`].
const SLOPE_RATIO_SURE: f64 = 999.0;

/// [`HealthBounds`] over the `n` cells that `cell` describes: the passes of
/// [`health_of`], with the density and the metric in single precision (8 lanes to a
/// vector, and square roots and divisions several times faster than in double).
///
/// `r` and `r_s` are the cells' thickness and slope; `fill(start, len, block)` writes
/// the rest of cells `start .. start + len` into `block` (by slices, so that it
/// vectorises).
pub(crate) fn health_bounds_of(
    r: &[f64],
    r_s: &[f64],
    mut fill: impl FnMut(usize, usize, &mut CellBlock),
    polar: bool,
    ends: boundary::Ends,
) -> HealthBounds {
    const BLOCK: usize = BOUNDS_BLOCK;
    let mut in_range = true;
    let (mut min_rho, mut max_rho) = (f32::INFINITY, f32::NEG_INFINITY);
    let (mut min_r, mut max_abs_slope) = (f64::INFINITY, 0.0f64);
    let mut slopes_sure = true;
    let (mut eta_lanes, mut g_sum) = ([0.0f64; 4], 0.0f64);
    // `rho[0..2]` carry the two cells before the block, as in `health_of`.
    let mut rho = [0.0f32; BLOCK + 2];
    let n = r.len();
    let (all_r, all_r_s) = (r, &r_s[..n]);
    let mut block = CellBlock {
        eta: [0.0; BLOCK],
        g2: [0.0; BLOCK],
    };
    let mut g = [0.0f32; BLOCK];
    let (mut first, mut second) = (0.0f32, 0.0f32);
    let mut zigzags = 0usize;
    for start in (0..n).step_by(BLOCK) {
        let len = BLOCK.min(n - start);
        fill(start, len, &mut block);
        let b = &block;
        let cells = start..start + len;
        let (r, r_s) = (&all_r[cells.clone()], &all_r_s[cells]);
        let (eta, g2) = (&b.eta[..len], &b.g2[..len]);
        in_range &= r
            .iter()
            .zip(r_s)
            .zip(eta)
            .zip(g2)
            .fold(true, |ok, (((r, s), e), q)| {
                let a = e.abs();
                ok & r.is_finite()
                    & s.is_finite()
                    & ((a == 0.0) | ((a >= BOUNDS_ETA.0) & (a <= BOUNDS_ETA.1)))
                    & (*q >= BOUNDS_G2.0)
                    & (*q <= BOUNDS_G2.1)
            });
        for ((g, p), (e, q)) in g[..len]
            .iter_mut()
            .zip(&mut rho[2..len + 2])
            .zip(eta.iter().zip(g2))
        {
            *g = (*q as f32).sqrt();
            *p = *e as f32 / *g;
        }
        // Every reduction in independent lanes (see `lanes`), so that each vectorises.
        min_rho = lanes(&rho[2..len + 2], min_rho, |m, x| if x < m { x } else { m });
        max_rho = lanes(&rho[2..len + 2], max_rho, |m, x| if x > m { x } else { m });
        min_r = lanes(r, min_r, |m, x| if x < m { x } else { m });
        max_abs_slope = lanes(
            r_s,
            max_abs_slope,
            |m, x| {
                if x.abs() > m {
                    x.abs()
                } else {
                    m
                }
            },
        );
        if polar {
            slopes_sure &= r_s.iter().zip(r).fold(true, |ok, (s, r)| {
                ok & (s.abs() <= SLOPE_RATIO_SURE * r.abs())
            });
        }
        // Cell `start + j` into lane `j % 4`, as `health_of` sums (the block is a multiple
        // of 4 cells), so that `eta_sum` is `Health`'s to the bit.
        let eta4 = eta.chunks_exact(4);
        let rest = eta4.remainder();
        for e in eta4 {
            for (l, e) in eta_lanes.iter_mut().zip(e) {
                *l += e;
            }
        }
        for (l, e) in eta_lanes.iter_mut().zip(rest) {
            *l += e;
        }
        // The block's `Σ g` in single precision, 8 lanes of at most 32 cells: within
        // 31 roundings (1.9e-6) of the exact sum, all terms being positive.
        g_sum += f64::from(lanes(&g[..len], 0.0f32, |m, x| m + x));
        if start == 0 {
            (first, second) = (rho[2], rho[3.min(len + 1)]);
        }
        let from = 2usize.saturating_sub(start);
        let (a, b, c) = (
            &rho[from..len],
            &rho[from + 1..len + 1],
            &rho[from + 2..len + 2],
        );
        zigzags += a
            .iter()
            .zip(b)
            .zip(c)
            .map(|((a, b), c)| u32::from(maybe_extremum(*a, *b, *c)))
            .sum::<u32>() as usize;
        (rho[0], rho[1]) = (rho[len], rho[len + 1]);
    }
    let mut zigzag_hi = 0.0;
    if n >= 3 {
        let (before, prev) = (rho[0], rho[1]);
        if ends == boundary::Ends::Periodic {
            zigzags += usize::from(maybe_extremum(before, prev, first));
            zigzags += usize::from(maybe_extremum(prev, first, second));
        }
        zigzag_hi = zigzags as f64 / n as f64;
    }
    let (lo, hi) = (f64::from(min_rho), f64::from(max_rho));
    HealthBounds {
        in_range,
        min_rho_lo: lo - BOUNDS_SLACK * lo.abs(),
        max_rho_hi: hi + BOUNDS_SLACK * hi.abs(),
        g_sum_lo: g_sum * (1.0 - BOUNDS_SLACK),
        g_sum_hi: g_sum * (1.0 + BOUNDS_SLACK),
        zigzag_hi,
        slope_ratio_hi: if !polar {
            0.0
        } else if slopes_sure {
            // |r_s| / |r| ≤ 999 (1 + 2⁻⁵²) once rounded twice.
            SLOPE_RATIO_SURE * (1.0 + 1e-12)
        } else {
            f64::INFINITY
        },
        eta_sum: (eta_lanes[0] + eta_lanes[1]) + (eta_lanes[2] + eta_lanes[3]),
        max_abs_slope,
        min_r,
    }
}

/// `v` folded by `f` from `init` in 8 independent lanes, then across them: for a fold
/// whose order does not matter (a minimum or maximum of numbers without NaN), and
/// which a single running value would keep from vectorising.
#[inline(always)]
fn lanes<T: Copy>(v: &[T], init: T, f: impl Fn(T, T) -> T) -> T {
    let mut acc = [init; 8];
    let chunks = v.chunks_exact(8);
    let rest = chunks.remainder();
    for c in chunks {
        for (m, &x) in acc.iter_mut().zip(c) {
            *m = f(*m, x);
        }
    }
    acc.iter().chain(rest).fold(init, |m, &x| f(m, x))
}

/// Whether `b` may be a strict extremum between `a` and `c` as [`extremum`] counts it,
/// from values within [`BOUNDS_SLACK`] of the exact ones.
#[inline(always)]
fn maybe_extremum(a: f32, b: f32, c: f32) -> bool {
    let max = |x: f32, y: f32| if x > y { x } else { y };
    let tol = ZIGZAG_TOLERANCE_LOW * max(max(a.abs(), b.abs()), c.abs());
    let (l, r) = (b - a, c - b);
    ((l > tol) & (r < -tol)) | ((l < -tol) & (r > tol))
}

impl Health {
    /// Folds one block of cells into the finiteness, extrema and slope checks, each a
    /// separate pass (see [`health_of`]).
    #[inline(always)]
    fn bounds_of_block(&mut self, r: &[f64], r_s: &[f64], eta: &[f64], rho: &[f64], polar: bool) {
        self.finite &= r
            .iter()
            .zip(r_s)
            .zip(eta)
            .zip(rho)
            .fold(true, |ok, (((r, s), e), p)| {
                ok & r.is_finite() & s.is_finite() & e.is_finite() & p.is_finite()
            });
        self.min_rho = rho.iter().fold(self.min_rho, |m, &x| m.min(x));
        self.max_rho = rho.iter().fold(self.max_rho, |m, &x| m.max(x));
        self.min_r = r.iter().fold(self.min_r, |m, &x| m.min(x));
        self.max_abs_slope = r_s.iter().fold(self.max_abs_slope, |m, &x| m.max(x.abs()));
        if polar {
            self.max_slope_ratio = r_s
                .iter()
                .zip(r)
                .fold(self.max_slope_ratio, |m, (s, r)| m.max(s.abs() / r.abs()));
        }
    }
}

/// Whether `b` is a strict extremum between `a` and `c` by more than round-off. Written
/// without short-circuits, so a pass over many cells needs no branches.
#[inline(always)]
pub(crate) fn extremum(a: f64, b: f64, c: f64) -> bool {
    let tol = ZIGZAG_TOLERANCE * a.abs().max(b.abs()).max(c.abs());
    let (l, r) = (b - a, c - b);
    ((l > tol) & (r < -tol)) | ((l < -tol) & (r > tol))
}

/// Relative size of a step in ρ that counts towards an oscillation: far above round-off
/// (~1e-16 in a uniform state), and above the 0.2 % ripple the concave-only law leaves on
/// flat sides (reported separately as flicker); an unstable step passes it within steps.
const ZIGZAG_TOLERANCE: f64 = 1e-2;

#[cfg(test)]
mod tests {
    use super::*;
    use boundary::Ends;

    /// The health check cell by cell, as plainly as it can be written.
    fn plain(rho: &[f64], r: &[f64], polar: bool, ends: Ends) -> Health {
        let n = rho.len();
        let at = |i: usize| rho[i % n];
        let mut zigzags = (1..n - 1)
            .filter(|&i| extremum(rho[i - 1], rho[i], rho[i + 1]))
            .count();
        if ends == Ends::Periodic {
            zigzags += usize::from(extremum(at(n - 2), at(n - 1), at(0)));
            zigzags += usize::from(extremum(at(n - 1), at(0), at(1)));
        }
        let fold =
            |v: &[f64], f: fn(f64, f64) -> f64, start: f64| v.iter().fold(start, |m, &x| f(m, x));
        let slope: Vec<f64> = r.iter().map(|x| (0.3 * x).sin()).collect();
        Health {
            finite: true,
            min_rho: fold(rho, f64::min, f64::INFINITY),
            max_rho: fold(rho, f64::max, f64::NEG_INFINITY),
            min_r: fold(r, f64::min, f64::INFINITY),
            max_abs_slope: slope.iter().fold(0.0, |m: f64, s| m.max(s.abs())),
            max_slope_ratio: if polar {
                slope
                    .iter()
                    .zip(r)
                    .fold(0.0, |m: f64, (s, r)| m.max(s.abs() / r.abs()))
            } else {
                0.0
            },
            eta_sum: rho.iter().zip(r).map(|(p, g)| p * g).sum(),
            g_sum: r.iter().sum(),
            zigzag_fraction: zigzags as f64 / n as f64,
        }
    }

    /// The blocked passes of `health_of` agree with the plain loop at every block
    /// boundary (grids around multiples of the block), with zigzags placed across them.
    #[test]
    fn blocked_health_matches_the_plain_loop() {
        for n in [3, 4, 63, 64, 65, 66, 127, 128, 129, 200] {
            // A smooth density with a zigzag over cells 60..70 and near both ends.
            let rho: Vec<f64> = (0..n)
                .map(|i| {
                    let zig = if (60..70).contains(&i) || i < 3 || i + 3 >= n {
                        if i % 2 == 0 {
                            0.2
                        } else {
                            -0.2
                        }
                    } else {
                        0.0
                    };
                    1.0 + 0.1 * (i as f64 * 0.05).sin() + zig
                })
                .collect();
            let r: Vec<f64> = (0..n).map(|i| 1.5 + 0.01 * i as f64).collect();
            for (polar, ends) in [(false, Ends::Periodic), (true, Ends::Mirror)] {
                let cell = |i: usize| CellState {
                    r: r[i],
                    r_s: (0.3 * r[i]).sin(),
                    eta: rho[i] * r[i],
                    rho: rho[i],
                    g: r[i],
                };
                let got = health_of(n, cell, polar, ends);
                let want = plain(&rho, &r, polar, ends);
                let close = |a: f64, b: f64| (a - b).abs() <= 1e-14 * b.abs();
                assert!(got.finite);
                assert_eq!(
                    got.zigzag_fraction, want.zigzag_fraction,
                    "n = {n}, {ends:?}"
                );
                assert_eq!(
                    [
                        got.min_rho,
                        got.max_rho,
                        got.min_r,
                        got.max_abs_slope,
                        got.max_slope_ratio
                    ],
                    [
                        want.min_rho,
                        want.max_rho,
                        want.min_r,
                        want.max_abs_slope,
                        want.max_slope_ratio
                    ],
                    "n = {n}"
                );
                assert!(
                    close(got.eta_sum, want.eta_sum) && close(got.g_sum, want.g_sum),
                    "n = {n}"
                );
            }
        }
        // A NaN anywhere, here in the last block, is seen.
        let cell = |i: usize| CellState {
            r: 1.0,
            r_s: 0.0,
            eta: if i == 129 { f64::NAN } else { 1.0 },
            rho: 1.0,
            g: 1.0,
        };
        assert!(!health_of(130, cell, false, Ends::Periodic).finite);
    }

    /// The bounds of `health_bounds_of` contain the exact health of the same cells, and
    /// its sums and extrema of `r` and the slope are the exact ones to the bit: on grids
    /// around its block, with density steps on either side of the zigzag tolerance (the
    /// cells the exact check may or may not count), negative densities and steep slopes.
    #[test]
    fn health_bounds_contain_the_exact_health() {
        let metric2 = |r: f64, s: f64, polar: bool| if polar { r * r + s * s } else { 1.0 + s * s };
        let mut checked = 0;
        for n in [3, 4, 9, 255, 256, 257, 700] {
            for (polar, ends) in [
                (false, Ends::Periodic),
                (true, Ends::Mirror),
                (true, Ends::Periodic),
            ] {
                for step in [0.0, 0.0099, 0.01, 0.0101, 0.0100001, 0.3] {
                    for negative in [false, true] {
                        // A smooth state with zigzags of relative size `step` in ρ.
                        let r: Vec<f64> = (0..n)
                            .map(|i| 1.5 + 0.4 * (i as f64 * 0.37).sin())
                            .collect();
                        let r_s: Vec<f64> = (0..n)
                            .map(|i| {
                                3.0 * (i as f64 * 0.11).cos() * if i == n / 2 { 400.0 } else { 1.0 }
                            })
                            .collect();
                        let g2: Vec<f64> = (0..n).map(|i| metric2(r[i], r_s[i], polar)).collect();
                        let rho: Vec<f64> = (0..n)
                            .map(|i| {
                                let zig = if i % 2 == 0 { 1.0 + step } else { 1.0 };
                                let base = 0.016 * (1.0 + 0.05 * (i as f64 * 0.05).sin()) * zig;
                                if negative && i == n / 3 {
                                    -1e-14
                                } else {
                                    base
                                }
                            })
                            .collect();
                        let eta: Vec<f64> = (0..n).map(|i| rho[i] * g2[i].sqrt()).collect();
                        let cell = |i: usize| {
                            let g = g2[i].sqrt();
                            CellState {
                                r: r[i],
                                r_s: r_s[i],
                                eta: eta[i],
                                rho: eta[i] / g,
                                g,
                            }
                        };
                        let exact = health_of(n, cell, polar, ends);
                        let fill = |start: usize, len: usize, b: &mut CellBlock| {
                            let c = start..start + len;
                            b.eta[..len].copy_from_slice(&eta[c.clone()]);
                            b.g2[..len].copy_from_slice(&g2[c]);
                        };
                        let b = health_bounds_of(&r, &r_s, fill, polar, ends);
                        let case = format!(
                            "n = {n}, polar {polar}, {ends:?}, step {step}, negative {negative}"
                        );
                        assert!(b.in_range && exact.finite, "{case}");
                        assert!(
                            b.min_rho_lo <= exact.min_rho && exact.max_rho <= b.max_rho_hi,
                            "{case}"
                        );
                        assert!(
                            b.g_sum_lo <= exact.g_sum && exact.g_sum <= b.g_sum_hi,
                            "{case}"
                        );
                        assert!(exact.zigzag_fraction <= b.zigzag_hi, "{case}");
                        assert!(exact.max_slope_ratio <= b.slope_ratio_hi, "{case}");
                        assert_eq!(
                            [b.eta_sum, b.max_abs_slope, b.min_r].map(f64::to_bits),
                            [exact.eta_sum, exact.max_abs_slope, exact.min_r].map(f64::to_bits),
                            "{case}"
                        );
                        // Tight enough to be of use: within 1e-4 of the exact values, and
                        // counting cells the exact check does not only near its tolerance.
                        assert!(
                            b.max_rho_hi - exact.max_rho <= 1e-4 * exact.max_rho,
                            "{case}"
                        );
                        if step == 0.0 || step == 0.3 {
                            assert_eq!(b.zigzag_hi, exact.zigzag_fraction, "{case}");
                        }
                        checked += 1;
                    }
                }
            }
        }
        assert_eq!(checked, 7 * 3 * 6 * 2);
        // Out of range (a NaN, a zero metric, a vanishing density): no bounds claimed.
        for (eta, g2) in [(f64::NAN, 1.0), (0.1, 0.0), (1e-30, 1.0), (1e25, 1.0)] {
            let fill = |_: usize, len: usize, b: &mut CellBlock| {
                b.eta[..len].fill(0.1);
                b.g2[..len].fill(1.0);
                (b.eta[len / 2], b.g2[len / 2]) = (eta, g2);
            };
            assert!(
                !health_bounds_of(&[1.0; 20], &[0.0; 20], fill, true, Ends::Periodic).in_range,
                "{eta} {g2}"
            );
        }
    }
}
