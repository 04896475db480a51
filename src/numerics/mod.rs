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
    /// Where a tracked front meets itself (`curve`: the void pinching into two), if it does.
    pub crossing: Option<[f64; 2]>,
}

/// A time-stepping scheme bound to one run's state.
pub trait Solver: Send {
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
    /// The interface's points, where the scheme tracks them itself (`curve`) rather than
    /// placing them at `r` along a grid in `s`.
    fn tracked(&self) -> Option<Tracked> {
        None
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
        crossing: None,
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
fn extremum(a: f64, b: f64, c: f64) -> bool {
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
            crossing: None,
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
}
