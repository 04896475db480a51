//! `scheme: auto`: the cheapest method and grid that meet an error tolerance.
//!
//! What the work-precision charts and stability maps of `experiments/accuracy/` and
//! `experiments/stability/` show, and this module therefore does:
//! * on the paper's scenes the spatial error dominates, every `kt` integrator reaches the
//!   same error per grid, and IMEX-SSP2 gets there in the least time (its step is bound
//!   by the hyperbolic limit alone) — so IMEX-SSP2 first, except where `plan`'s cost
//!   model puts SSP-RK3 below it on the grid the ladder usually reaches (revision 6: at
//!   small D the explicit diffusion limit barely binds, and an SSP-RK3 step costs well
//!   under half an IMEX-SSP2 one for the same largest errors; [`cheaper_explicit`]);
//! * IMEX-SSP2 oscillates on coarse grids at high D (32 cells), never from 128 cells at
//!   the default step — so the ladder starts at 128 cells; under the concave-only law
//!   the step is halved (safety 0.4), where the flicker on straight sides otherwise grows
//!   into an oscillation;
//! * the MC limiter gives 1.4–2.4× smaller errors than minmod at the same cost on the
//!   cosine and the square — so MC, except under the concave-only law, whose flicker on
//!   straight sides was mapped with minmod only;
//! * the Hamilton–Jacobi front converges at second order at kinks, in the mean and the
//!   maximum, where the slope front leaves a notch that does not shrink — so that front,
//!   except under the concave-only law, where it oscillates on straight sides;
//! * a scene that stays uniform along the interface (a circle, a flat trench) has no
//!   spatial error at all, so SSP-RK3 instead, whose third order the charts' circle shows,
//!   from 8 cells (the grid then only sets the step);
//! * the symmetric scenes are solved on one sector (`symmetry`), between mirror lines
//!   where the shape has them;
//! * under the concave-only law a scene with straight sides flickers (the stability
//!   maps: 75–98 % of the cells): its result follows the time step, not the grid, so the
//!   first solve is returned with `auto_met = false` and the reason;
//! * should a solve fail anyway, the same grid is solved with the other integrator
//!   (SSP-RK3 on an IMEX-SSP2 ladder, IMEX-SSP2 on an SSP-RK3 one), and should that fail
//!   too, the ladder goes on from the next grid (a triangle at 132 cells oscillates as it
//!   closes with either integrator, at 264 it does not); a uniform scene's SSP-RK3 ladder
//!   goes on from the next grid at once.
//!
//! The grid doubles until the error estimated from the last two solves is within the
//! tolerance: the estimate is Richardson's, `|r_N − r_2N|` (largest over the coarse cells
//! and the outputs, so that a notch at a kink counts) divided by `2^p − 1`, `p` the order observed over the last
//! three solves (clamped to [1/2, 3]; 1, the lowest the charts show for `kt` on a
//! resolved scene, until three solves exist), and on `kt` at most 1 until every order
//! observed is at least [`SECOND_ORDER_SHOWN`] (revision 5: at a moving kink the largest
//! error converges at first order, and the orders observed wander above it). A grid is
//! accepted when
//! * the estimate is within half the tolerance ([`ACCEPT`]), or
//! * the estimate is within the tolerance and the ladder is in its asymptotic range: the
//!   last two observed orders agree within [`ORDER_AGREEMENT`], so the estimate's own
//!   model holds (`make auto-cost` checks the estimate against 4× finer solves of the
//!   length sweep: 4.3e-4 and 3.8e-4 mm against true errors of at most 1.4e-4 and
//!   1.5e-4 mm at D = 0.1 and 1, revision 6), or
//! * (revision 6, on `kt` over a scene that is not uniform, not under the concave-only
//!   law) the estimate is within the tolerance where first order is assumed and observed
//!   ([`Rule::FirstOrder`]): the estimate is then the difference itself, a bound on the
//!   finer solve's error where that converges at first order or faster.
//!
//! The time error of an accepted grid `N` is then measured on the grid below
//! ([`time_check`]): the ladder's solve on `N/2` cells again at half the step, which is
//! `N`'s step; their largest difference, `e_t(2 dt) − e_t(dt)`, bounds `N`'s time error
//! for any time order of 1 or more, for half a solve of `N` (the same grid at half the
//! step, which revision 3 of `auto` solved, costs two, more than the whole ladder). Where
//! output times cut the steps, so that the check takes `k < 2` times the coarse solve's
//! steps, the difference is divided by `k − 1` ([`StepRatio`], revision 6, on `kt`'s
//! ladders over scenes that are not uniform). The
//! accepted solve is returned with the space and time estimates added. Where they exceed
//! the tolerance together, the accepted grid itself is solved at half the step
//! ([`same_grid_check`]): if that meets the tolerance it is returned, else the step is
//! halved once more where time takes more than half the tolerance, or the grid ladder
//! goes on, whose next check from below that half-step solve then is (the cosine at
//! D = 1e-5, 100 days, on revision 5's IMEX-SSP2 ladder: 2112 cells, space 8.6e-4 and
//! time 2.9e-4 mm; then 4224).
//!
//! An outline that is not star-shaped about its centroid has no `R(θ)`, so `kt` cannot
//! run it: there, and only there, the ladder runs `curve` ([`start_curve`]), from
//! [`START_CELLS`] points (doubled until every point of the outline is kept) to
//! [`CURVE_MAX_POINTS`], at `curve`'s default step. Its solves are compared by the
//! distance between their fronts ([`fronts::difference`]: the points of two `curve`
//! solves do not correspond), and accepted by the same Richardson estimate and rules;
//! `curve` converges at second order (`tests/curve.rs`), which the observed order then
//! shows. Its step is set by the motion (no vertex moves more than half an edge it
//! bounds), so it halves with the spacing as the hyperbolic limit of IMEX-SSP2 does, and
//! the same time check applies, measured by the same distance.

use super::{fronts, solve, RunRecord, RunSpec, Scheme};
use crate::geometry::{OutlinePore, Substrate};
use crate::model::SecretionLaw;
use crate::numerics::reconstruction::Limiter;
use crate::numerics::{Front, Integrator};
use std::ops::ControlFlow;
use std::sync::atomic::AtomicBool;

/// First grid of the ladder.
pub const START_CELLS: usize = 128;
/// Last grid of the ladder: past it the run is returned with `auto_met = false`.
pub const MAX_CELLS: usize = 32768;
/// Most points of a `curve` ladder: its step falls with the spacing, so a solve costs
/// about 4× the one on half the points (the hourglass of `experiments/outlines/` to 10
/// days: 0.7, 2.4, 10, 42 s at 1024 to 8192 points; the C-shaped pore to its closure at
/// 13.6 days: 0.6, 2.8, 15 s at 256, 512, 1024).
pub const CURVE_MAX_POINTS: usize = 8192;
const SAFETY: f64 = 0.8;
/// A grid is accepted when the estimate is within this fraction of the tolerance: the
/// observed order wanders between grids (1.1 to 1.5 on the trench), so the estimate
/// itself can be low by tens of percent.
pub const ACCEPT: f64 = 0.5;
/// Largest change between two successive observed orders for the ladder to count as
/// asymptotic: the slope front's ladders of the length sweep at high D showed 1.009, 1.012,
/// 1.006, 1.004.
pub const ORDER_AGREEMENT: f64 = 0.1;
const MIN_ORDER: f64 = 0.5;
const MAX_ORDER: f64 = 3.0;
/// [`Rule::FirstOrder`] accepts only where the ladder's last observed order is at least
/// this: first order shown, the premise of its bound.
pub const FIRST_ORDER_SHOWN: f64 = 1.0;
/// On `kt` the estimate assumes an order above 1 only where every order the ladder has
/// observed (the last two) is at least this: the largest error sits at a moving kink,
/// where it converges at first order, and the orders observed between kinked solves
/// wander above it (the length sweep at D = 6.3e-5: 1.02, 0.92, 0.82, 1.62 over 264 to
/// 4224 cells, and the true error of 4224 cells 0.93 of its difference from 2112; with
/// p = 1.62 revision 4's estimate was 1.41e-4 mm against a true 2.09e-4). At second
/// order, as on the length sweep at D ≥ 1e-3 (1.72, 1.92 ...), the observed order holds.
pub const SECOND_ORDER_SHOWN: f64 = 1.5;
const CONCAVE_ONLY_SAFETY: f64 = 0.4;
/// The time check from the grid below counts its step as halved when it takes at least
/// this many times the steps (on `curve`'s ladders and on uniform scenes: revision 4's
/// check).
pub const STEP_HALVED: f64 = 1.8;
/// On `kt`'s ladders over scenes that are not uniform (revision 6 of `auto`), the check
/// from below holds from this ratio of the steps up, its difference divided by the ratio
/// less one: output times cut the steps (the length sweep at D ≥ 0.06: 345 steps on 264
/// cells at safety 0.8, 615 at 0.4), and below 1.8 revision 4 solved the accepted grid
/// twice more instead (at half and a quarter of the step, four times the check's cost).
pub const STEP_RATIO_MIN: f64 = 1.5;
/// ... and as the accepted grid's when the accepted solve takes at least this fraction
/// of its steps.
pub const STEP_MATCH: f64 = 0.9;
/// Halvings of the step the time check tries before it declares the tolerance not met.
pub const TIME_HALVINGS: usize = 2;

/// What `auto` picked and why, stored with the run.
#[derive(Clone, Debug, PartialEq)]
pub struct AutoInfo {
    pub tolerance: f64,
    /// `kt/imex-ssp2, 512 cells (3 sectors of 171), safety 0.8`; on an outline that is
    /// not star-shaped `curve/strang-trbdf2-ssprk3, 512 points, safety 0.8`.
    pub choice: String,
    pub reason: String,
    /// Estimated interface-position error of the returned solve (mm).
    pub error_estimate: f64,
    pub met: bool,
    /// Every solve of the ladder: `cells:integrator:outcome:seconds:difference`.
    pub ladder: String,
}

/// The interface-position difference between a solve and one on twice the cells, at
/// every output both reached, r_2N averaged over the two fine cells of each coarse cell:
/// `(mean, max)`, the mean over the coarse cells of |r_N − r_2N| and its largest value
/// over the cells, each the largest over the outputs.
pub fn difference(coarse: &RunRecord, fine: &RunRecord) -> (f64, f64) {
    let (mut mean_worst, mut max_worst) = (0.0f64, 0.0f64);
    for (a, b) in coarse.snapshots.iter().zip(&fine.snapshots) {
        if (a.t - b.t).abs() > 1e-9 * a.t.abs().max(1.0) || b.r.len() != 2 * a.r.len() {
            continue;
        }
        let gaps =
            a.r.iter()
                .enumerate()
                .map(|(i, r)| (r - 0.5 * (b.r[2 * i] + b.r[2 * i + 1])).abs());
        let (sum, max) = gaps.fold((0.0, 0.0f64), |(s, m), g| (s + g, m.max(g)));
        mean_worst = mean_worst.max(sum / a.r.len() as f64);
        max_worst = max_worst.max(max);
    }
    (mean_worst, max_worst)
}

/// How two solves of a ladder are compared.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Compare {
    /// `kt`: cell by cell, each cell of the coarse grid against the two it splits into
    /// ([`difference`]), and on one grid cell by cell ([`same_grid_difference`]).
    Cells,
    /// `curve`: by the distance between the fronts ([`fronts::difference`]), whose points
    /// do not correspond between solves.
    Fronts,
}

impl Compare {
    /// The largest difference between a solve and one on twice its cells or points.
    fn grids(self, coarse: &RunRecord, fine: &RunRecord) -> f64 {
        match self {
            // The largest difference over the interface: a mean would not see a notch at
            // a kink (a few cells lagging by tenths of a mm on the slope front).
            Compare::Cells => difference(coarse, fine).1,
            Compare::Fronts => fronts::difference(coarse, fine),
        }
    }
    /// The largest difference between two solves on one grid.
    fn same_grid(self, a: &RunRecord, b: &RunRecord) -> f64 {
        match self {
            Compare::Cells => same_grid_difference(a, b),
            Compare::Fronts => fronts::difference(a, b),
        }
    }
    /// What the grid is made of, as the reasons say.
    fn unit(self) -> &'static str {
        match self {
            Compare::Cells => "cells",
            Compare::Fronts => "points",
        }
    }
    /// The difference between two grids' solves, as the reasons write it.
    fn between_grids(self) -> &'static str {
        match self {
            Compare::Cells => "|r_N - r_2N|",
            Compare::Fronts => "d(front_N, front_2N)",
        }
    }
    /// The difference between two steps' solves on one grid, as the reasons write it.
    fn between_steps(self) -> &'static str {
        match self {
            Compare::Cells => "max |r(dt) - r(dt/2)|",
            Compare::Fronts => "max d(front(dt), front(dt/2))",
        }
    }
}

/// Run `spec` (a [`Scheme::Auto`] one) by the ladder above; `None` if cancelled.
pub fn run_auto(spec: &RunSpec, cancel: &AtomicBool) -> Option<RunRecord> {
    let Scheme::Auto { tolerance } = spec.numerics.scheme else {
        return solve(spec, cancel);
    };
    // The start's own work (its choice of integrator estimates two solves' cost) counts
    // in the run's wall time with the solves'.
    let clock = std::time::Instant::now();
    let start = Start::of(spec, tolerance);
    climb_from(start, tolerance, clock.elapsed().as_secs_f64(), cancel)
}

/// The ladder from `start`, `seconds` already spent on choosing it.
fn climb_from(
    start: Start,
    tolerance: f64,
    seconds: f64,
    cancel: &AtomicBool,
) -> Option<RunRecord> {
    let mut ladder = Ladder::new(start, tolerance);
    ladder.total += seconds;
    loop {
        ladder.s.numerics.cells = ladder.cells;
        let rec = solve(&ladder.s, cancel)?;
        ladder.total += rec.wall_seconds;
        if let ControlFlow::Break(done) = ladder.climb(rec, cancel)? {
            return Some(done);
        }
    }
}

/// Where the ladder stands between two solves.
struct Ladder {
    /// The spec solved next (its cells set from `cells` before each solve).
    s: RunSpec,
    first_choice: Integrator,
    /// The integrator a failing solve is tried again with on its grid ([`Start`]).
    fallback: Option<Integrator>,
    reason: String,
    /// The ladder's first grid.
    first: usize,
    /// The grid solved next.
    cells: usize,
    tolerance: f64,
    /// Every solve so far, as [`AutoInfo::ladder`] lists them.
    entries: Vec<String>,
    /// Seconds of every solve so far.
    total: f64,
    /// The last solve that did not fail, which the next grid's is compared with.
    prev: Option<RunRecord>,
    /// `prev` at half its step, if a time check solved it ([`time_check`]).
    coarse_half: Option<RunRecord>,
    /// The difference and observed order of the comparison before.
    prev_diff: Option<f64>,
    prev_order: Option<f64>,
    compare: Compare,
    /// The ladder's last grid.
    max_cells: usize,
    /// Whether [`Rule::FirstOrder`] may accept (revision 6: `kt` over a scene that is not
    /// uniform).
    first_order_bound: bool,
}

impl Ladder {
    fn new(start: Start, tolerance: f64) -> Self {
        // Not under the concave-only law: its slope front leaves a notch that does not
        // shrink, so first order is not its premise.
        let first_order_bound =
            kinked_kt(&start.spec) && start.spec.physics.secretion_law != SecretionLaw::ConcaveOnly;
        Ladder {
            s: start.spec,
            first_choice: start.first_choice,
            fallback: start.fallback,
            reason: start.reason,
            first: start.cells,
            cells: start.cells,
            tolerance,
            entries: Vec::new(),
            total: 0.0,
            prev: None,
            coarse_half: None,
            prev_diff: None,
            prev_order: None,
            first_order_bound,
            compare: start.compare,
            max_cells: start.max_cells,
        }
    }

    fn entry(&self, rec: &RunRecord, diff: f64) -> String {
        format!(
            "{}:{}:{}:{:.3}:{diff:.3e}",
            self.cells,
            rec.numerics.stepping(),
            rec.outcome.name(),
            rec.wall_seconds
        )
    }

    /// The run returned, with what the ladder found.
    fn finish(&mut self, rec: RunRecord, estimate: f64, met: bool, why: &str) -> RunRecord {
        let ladder = std::mem::take(&mut self.entries);
        finish(rec, self.tolerance, estimate, met, why, ladder, self.total)
    }

    /// Take the solve on `self.cells`: return a run, or set up the next solve.
    fn climb(&mut self, rec: RunRecord, cancel: &AtomicBool) -> Option<ControlFlow<RunRecord>> {
        if rec.status.flicker_max > super::FLICKER_FRACTION {
            return Some(ControlFlow::Break(self.flickering(rec)));
        }
        let kt = self.s.numerics.scheme == Scheme::Kt;
        let untried = self.fallback.filter(|f| *f != self.s.numerics.integrator);
        if let Some(other) = untried.filter(|_| rec.outcome.is_failure() && kt) {
            self.entries.push(self.entry(&rec, f64::NAN));
            self.reason += &format!(
                "; {} ended `{}` at {} cells, so {} from there",
                self.s.numerics.integrator.name(),
                rec.outcome.name(),
                self.cells,
                other.name()
            );
            self.s.numerics.integrator = other;
            self.prev = None;
            self.coarse_half = None;
            self.prev_diff = None;
            self.prev_order = None;
            return Some(ControlFlow::Continue(()));
        }
        match self.prev.take() {
            None => Some(self.first_of_pair(rec)),
            Some(coarse) => self.compare(&coarse, rec, cancel),
        }
    }

    /// The concave-only law switching on and off on flat sides: the active region then
    /// spreads about a cell per step, so the result follows the step, and a grid ladder
    /// at a fixed step ratio converges to the wrong limit.
    fn flickering(&mut self, rec: RunRecord) -> RunRecord {
        self.entries.push(self.entry(&rec, f64::NAN));
        let why = format!(
            "{}; the concave-only law flickers at {:.0} % of the {unit} at {} {unit} \
             (straight sides): the result depends on the time step, so no grid meets a \
             tolerance; returned as solved, not met",
            self.reason,
            100.0 * rec.status.flicker_max,
            self.cells,
            unit = self.compare.unit(),
        );
        self.finish(rec, f64::NAN, false, &why)
    }

    /// A solve with none to compare with: kept for the next grid's.
    fn first_of_pair(&mut self, rec: RunRecord) -> ControlFlow<RunRecord> {
        self.entries.push(self.entry(&rec, f64::NAN));
        let cells = self.cells;
        if rec.outcome.is_failure() && 2 * cells <= self.max_cells {
            // Both integrators failed on this grid: a coarse-grid failure (the
            // stability maps show IMEX oscillating on coarse grids only), so refine.
            // `curve` has one stepping, and fails on coarse grids where a closing void
            // has too few points (the C-shaped pore and the hourglass oscillate as
            // they close at 128 points, not at 256).
            self.reason += &match self.compare {
                Compare::Cells => format!(
                    "; {} ended `{}` at {cells} cells, so {} from {} cells",
                    self.s.numerics.integrator.name(),
                    rec.outcome.name(),
                    self.first_choice.name(),
                    2 * cells
                ),
                Compare::Fronts => format!(
                    "; ended `{}` at {cells} points, so from {} points",
                    rec.outcome.name(),
                    2 * cells
                ),
            };
            self.s.numerics.integrator = self.first_choice;
            self.cells *= 2;
            return ControlFlow::Continue(());
        }
        if rec.outcome.is_failure() {
            let why = self.reason.clone();
            return ControlFlow::Break(self.finish(rec, f64::NAN, false, &why));
        }
        self.prev = Some(rec);
        self.cells *= 2;
        ControlFlow::Continue(())
    }

    /// A solve compared with the one on half its cells: accepted (after the time check),
    /// the last of the ladder, or kept for the next grid's.
    fn compare(
        &mut self,
        coarse: &RunRecord,
        rec: RunRecord,
        cancel: &AtomicBool,
    ) -> Option<ControlFlow<RunRecord>> {
        let (cells, first, tolerance) = (self.cells, self.first, self.tolerance);
        let (compare, unit) = (self.compare, self.compare.unit());
        let diff = compare.grids(coarse, &rec);
        self.entries.push(self.entry(&rec, diff));
        let Richardson {
            observed,
            order,
            estimate,
            accepted,
        } = self.richardson(diff);
        if let Some(rule) = accepted.filter(|_| !rec.outcome.is_failure()) {
            let why = format!(
                "{}; grid doubled from {first} {unit} until {}, p = {order:.2}",
                self.reason,
                rule.text(compare)
            );
            let coarse_half = self.coarse_half.take();
            let refinable = 2 * cells <= self.max_cells;
            let checked = time_check(
                compare,
                &self.s,
                Budget {
                    space: estimate,
                    tolerance,
                    refinable,
                },
                coarse,
                coarse_half,
                &rec,
                cancel,
            )?;
            self.total += checked.seconds;
            let time = checked.estimate;
            // Space took most of the budget and time the rest: a finer grid (whose step is
            // smaller too) may meet both.
            let refine = !checked.met && time <= ACCEPT * tolerance && refinable;
            if !refine {
                let why = format!("{why}; {}", checked.reason);
                let rec = checked.rec.unwrap_or(rec);
                let done = self.finish(rec, estimate + time, checked.met, &why);
                return Some(ControlFlow::Break(done));
            }
            self.reason += &format!(
                "; at {cells} {unit} space ({estimate:.2e}) and time ({time:.2e}) together exceed \
                 the tolerance, so the grid goes on"
            );
            // This grid at half the step: the next grid's time check from below.
            self.coarse_half = checked.half;
        } else if 2 * cells > self.max_cells || rec.outcome.is_failure() {
            let why = format!(
                "{}; grid doubled from {first} {unit}: not met by the last grid of the \
                 ladder, p = {order:.2}",
                self.reason
            );
            return Some(ControlFlow::Break(self.finish(rec, estimate, false, &why)));
        }
        self.prev_diff = Some(diff);
        self.prev_order = observed;
        self.prev = Some(rec);
        self.cells *= 2;
        Some(ControlFlow::Continue(()))
    }

    /// Richardson's estimate from `diff`, the difference of the last two solves, and
    /// the rule by which it accepts the finer grid, if one does.
    fn richardson(&self, diff: f64) -> Richardson {
        let observed = self
            .prev_diff
            .filter(|d| *d > 0.0 && diff > 0.0)
            .map(|d| (d / diff).log2());
        let order = assumed_order(self.compare, self.prev_order, observed);
        let estimate = diff / (2f64.powf(order) - 1.0);
        let asymptotic = matches!(
            (self.prev_order, observed),
            (Some(a), Some(b)) if (a - b).abs() <= ORDER_AGREEMENT
        );
        // First order assumed and observed: the estimate is the difference itself, which
        // bounds the finer solve's error where the error converges at first order or
        // faster ([`Rule::FirstOrder`]).
        let bound = self.first_order_bound
            && order <= 1.0
            && observed.is_some_and(|p| p >= FIRST_ORDER_SHOWN);
        let accepted = if estimate <= ACCEPT * self.tolerance {
            Some(Rule::HalfTolerance)
        } else if estimate <= self.tolerance && asymptotic {
            Some(Rule::SteadyOrder)
        } else if estimate <= self.tolerance && bound {
            Some(Rule::FirstOrder)
        } else {
            None
        };
        Richardson {
            observed,
            order,
            estimate,
            accepted,
        }
    }
}

/// The order Richardson's estimate assumes, from the orders observed over the last three
/// solves (`observed`) and the three before (`prev`): the observed one clamped to
/// [`MIN_ORDER`, `MAX_ORDER`] (1 until one is observed), and on `kt` at most 1 unless
/// every order observed is at least [`SECOND_ORDER_SHOWN`].
fn assumed_order(compare: Compare, prev: Option<f64>, observed: Option<f64>) -> f64 {
    let order = observed.map_or(1.0, |p| p.clamp(MIN_ORDER, MAX_ORDER));
    let shown = [prev, observed]
        .iter()
        .flatten()
        .all(|p| *p >= SECOND_ORDER_SHOWN);
    if compare == Compare::Cells && !shown {
        order.min(1.0)
    } else {
        order
    }
}

/// What the last two solves of the ladder say of the finer one's spatial error.
struct Richardson {
    /// The order observed over the last three solves (`None` until three exist).
    observed: Option<f64>,
    /// The order the estimate assumes: the observed one, clamped.
    order: f64,
    estimate: f64,
    accepted: Option<Rule>,
}

/// By which rule a grid was accepted.
#[derive(Clone, Copy)]
enum Rule {
    /// The estimate within [`ACCEPT`] × the tolerance.
    HalfTolerance,
    /// Within the tolerance, the observed order steady ([`ORDER_AGREEMENT`]).
    SteadyOrder,
    /// Within the tolerance, the order assumed at most 1 and the one observed at least
    /// [`FIRST_ORDER_SHOWN`] (revision 6, on `kt` over a scene that is not uniform, not
    /// under the concave-only law). The estimate is then `d = |r_N − r_2N|`, and in the
    /// largest norm `d ≥ e(N) − e(2N) ≥ e(2N)` wherever `e(N) ≥ 2 e(2N)`: a bound on the
    /// finer solve's error where the error converges at first order or faster, which the
    /// observed order indicates but does not prove (the errors' own orders on the length
    /// sweep's ladders go as low as 0.5 between two grids), so `make length-grids` checks
    /// it against references at 31 D (`d` is 1.0–3.2× the finer grid's true error on the
    /// six D of its errors table: no margin to spare where it is 1.0, at D = 1e-4 and
    /// 4e-5). The margin of [`ACCEPT`] stays for orders above 1, which wander.
    FirstOrder,
}

impl Rule {
    fn text(self, compare: Compare) -> String {
        let d = compare.between_grids();
        match self {
            Rule::HalfTolerance => format!("{d} / (2^p - 1) <= tolerance / 2"),
            Rule::SteadyOrder => {
                format!("{d} / (2^p - 1) <= tolerance with p steady over the last four grids")
            }
            Rule::FirstOrder => format!(
                "{d} / (2^p - 1) <= tolerance with p = 1 observed, a bound where the error converges at first order or faster"
            ),
        }
    }
}

/// Where the ladder starts: the method the charts and stability maps choose for the
/// scene (see the module's notes), why, and its first grid.
struct Start {
    spec: RunSpec,
    first_choice: Integrator,
    /// The integrator a failing solve is tried again with on its grid: SSP-RK3 on an
    /// IMEX-SSP2 ladder, IMEX-SSP2 on an SSP-RK3 one that [`cheaper_explicit`] chose;
    /// none on a uniform scene's or on `curve`'s.
    fallback: Option<Integrator>,
    reason: String,
    cells: usize,
    compare: Compare,
    max_cells: usize,
}

impl Start {
    /// The ladder's start for `spec`: `curve`'s on an outline that is not star-shaped,
    /// else `kt`'s, at `tolerance`.
    fn of(spec: &RunSpec, tolerance: f64) -> Start {
        match &spec.substrate {
            Substrate::Outline(o) => start_curve(spec, o),
            Substrate::Trench(_) | Substrate::Pore(_) => start(spec, tolerance),
        }
    }

    /// The doublings from the first grid to the ladder's last (the ladder goes on while
    /// twice the grid is at most `max_cells`).
    fn doublings(&self) -> usize {
        doublings_to(self.cells, self.max_cells)
    }
}

/// A circle or a flat trench: the scene stays uniform along the interface.
pub(crate) fn uniform(spec: &RunSpec) -> bool {
    spec.substrate.symmetry() == crate::geometry::Symmetry::Any
}

/// The front `auto` solves a run on with `kt`. The Hamilton–Jacobi front converges at
/// second order also at kinks (charts: cosine and square), the slope front at first
/// order with a notch that does not shrink; under the concave-only law the
/// Hamilton–Jacobi front oscillates on straight sides (tests/kinks.rs), so the slope
/// front stays there.
pub(crate) fn kt_front(spec: &RunSpec) -> Front {
    if spec.physics.secretion_law == SecretionLaw::ConcaveOnly {
        Front::Slope
    } else {
        Front::HamiltonJacobi
    }
}

/// Whether `auto` solves the run with `kt`, not `curve` (which alone runs an outline
/// that is not star-shaped, [`start_curve`]).
pub(crate) fn runs_kt(spec: &RunSpec) -> bool {
    !matches!(spec.substrate, Substrate::Outline(_))
}

/// `kt` over a scene that is not uniform: where revisions 5 and 6 of `auto` act (and so
/// whose ids they enter, `registry::DERIVED`).
pub(crate) fn kinked_kt(spec: &RunSpec) -> bool {
    runs_kt(spec) && !uniform(spec)
}

/// The integrator a `kt` ladder on `integrator` falls back to on a failing grid.
fn other(integrator: Integrator) -> Integrator {
    match integrator {
        Integrator::SspRk3 => Integrator::ImexSsp2,
        _ => Integrator::SspRk3,
    }
}

/// Why the Hamilton–Jacobi front and MC, as the reasons say.
const HJ_MC: &str = "; Hamilton-Jacobi front: second order at kinks; MC limiter";

fn start(spec: &RunSpec, tolerance: f64) -> Start {
    let mut s = spec.clone();
    s.numerics.scheme = Scheme::Kt;
    s.numerics.symmetry = true;
    // A circle or a flat trench stays uniform along the interface: no spatial error, so
    // the integrator's order decides (the charts' circle: SSP-RK3 at 1e-7 mm where
    // IMEX-SSP2 is at 1e-4).
    let uniform = uniform(spec);
    s.numerics.integrator = if uniform {
        Integrator::SspRk3
    } else {
        Integrator::ImexSsp2
    };
    let concave = spec.physics.secretion_law == SecretionLaw::ConcaveOnly;
    s.numerics.safety = if concave { CONCAVE_ONLY_SAFETY } else { SAFETY };
    s.numerics.limiter = if concave {
        Limiter::Minmod
    } else {
        Limiter::Mc
    };
    s.numerics.front = kt_front(spec);
    let front = s.numerics.front.scheme_label();
    let mut reason = if uniform {
        format!("{front}/ssp-rk3: the scene stays uniform along the interface, so only the time integrator errs, and its third order is cheapest (work-precision charts: circle)")
    } else {
        format!(
            "{front}/imex-ssp2: cheapest per error on the paper's scenes (work-precision charts)"
        )
    };
    if concave {
        reason += "; minmod, safety 0.4 and the slope front under the concave-only law (flicker grows into an oscillation at 0.8, and on the Hamilton-Jacobi front at any step)";
    } else {
        reason += HJ_MC;
    }
    // Start on the grid of [start, 2 start) that is cheapest once reduced (cost ∝
    // solved cells × steps ∝ cells² / sectors); the ladder doubles it and so keeps the
    // reduction: a cosine of wavenumber 3 splits into 6 mirror halves from 132 cells,
    // a triangle's mirror lines fall on faces of multiples of 12 cells.
    // A uniform scene has no spatial error, and its grid only sets the step (SSP-RK3's
    // diffusion limit ∝ Δs²): the coarsest grid is the cheapest.
    let start = if uniform {
        crate::numerics::MIN_CELLS
    } else {
        spec.numerics.cells.max(crate::numerics::MIN_CELLS)
    };
    let cost = |cells: usize| {
        let mut t = s.clone();
        t.numerics.cells = cells;
        (cells * cells) as f64 / super::symmetry_copies(&t) as f64
    };
    // The first of the cheapest.
    let (mut cells, mut cheapest) = (start, cost(start));
    for c in start + 1..2 * start {
        let k = cost(c);
        if k < cheapest {
            (cells, cheapest) = (c, k);
        }
    }
    // Under the concave-only law the flicker was mapped with IMEX-SSP2 at safety 0.4 only.
    if !uniform && !concave {
        if let Some(why) = cheaper_explicit(&mut s, cells, tolerance) {
            reason = format!("{front}/ssp-rk3: {why}{HJ_MC}");
        }
    }
    let first_choice = s.numerics.integrator;
    let fallback = (!uniform).then_some(other(first_choice));
    Start {
        spec: s,
        first_choice,
        fallback,
        reason,
        cells,
        compare: Compare::Cells,
        max_cells: MAX_CELLS,
    }
}

/// Revision 6's choice of integrator, frozen here: it enters its runs' ids, so it must
/// not move when `plan`'s calibration (`cost.rs`, `make plan-check`) or `plan`'s usual
/// ladder ([`USUAL_DOUBLINGS`]) is retuned. The values are `plan`'s of 2026-12-25.
mod choice {
    /// Nanoseconds per cell update of `kt` with SSP-RK3 and with IMEX-SSP2.
    pub const NS_EXPLICIT: f64 = 20.0;
    pub const NS_IMEX: f64 = 50.0;
    /// Doublings of the first grid to the grid the two are compared on, at
    /// [`AT_TOLERANCE`], and one more per halving of the tolerance below it.
    pub const DOUBLINGS: f64 = 4.0;
    pub const AT_TOLERANCE: f64 = 1e-3;
}

/// SSP-RK3 in place of IMEX-SSP2 for the whole ladder of `s` (first grid `cells`) where
/// the cost of `plan`'s estimate ([`super::cost::estimate`]: the steps of the initial
/// step limit, at [`choice`]'s cost per cell update) puts it below IMEX-SSP2's on the
/// grid the ladder usually reaches ([`choice_grid`]): at small D, where the explicit diffusion
/// limit barely binds and an explicit step costs less than half an IMEX one (no
/// parabolic matrices, no tridiagonal solves). The length sweep at D ≤ 1e-4: the same
/// largest errors on 528–4224 cells (within 25 %, either way) for 30–65 % of IMEX-SSP2's
/// wall time (docs/validation.md). One integrator for the whole ladder, so that its
/// solves differ by the grid alone and the time check from below is the accepted
/// solve's integrator's. Returns why, if it switched `s` to SSP-RK3.
fn cheaper_explicit(s: &mut RunSpec, cells: usize, tolerance: f64) -> Option<String> {
    let grid = choice_grid(cells, tolerance);
    let on = |integrator: Integrator, ns: f64| {
        let mut t = s.clone();
        t.numerics.cells = grid;
        t.numerics.integrator = integrator;
        super::cost::estimate(&t).cell_updates * ns * 1e-9
    };
    let explicit = on(Integrator::SspRk3, choice::NS_EXPLICIT);
    let imex = on(Integrator::ImexSsp2, choice::NS_IMEX);
    if explicit < imex {
        s.numerics.integrator = Integrator::SspRk3;
        Some(format!(
            "cheaper than imex-ssp2 on {grid} cells, the grid the ladder usually reaches (estimated {explicit:.3} s against {imex:.3} s: the explicit diffusion limit barely binds)"
        ))
    } else {
        None
    }
}

/// The grid [`cheaper_explicit`] compares on: the ladder's from `cells` after
/// [`choice::DOUBLINGS`] at `tolerance`, at most [`MAX_CELLS`].
fn choice_grid(cells: usize, tolerance: f64) -> usize {
    let d = doublings_at(choice::DOUBLINGS, choice::AT_TOLERANCE, tolerance);
    cells << d.min(doublings_to(cells, MAX_CELLS))
}

/// `base` doublings at the tolerance `at`, and one more per halving of `tolerance` below
/// it, at least one.
fn doublings_at(base: f64, at: f64, tolerance: f64) -> usize {
    (base + (at / tolerance).log2()).round().max(1.0) as usize
}

/// The doublings from `cells` to the most cells up to `max` (none past it).
fn doublings_to(cells: usize, max: usize) -> usize {
    (max / cells.max(1)).checked_ilog2().unwrap_or(0) as usize
}

/// Where the ladder starts on an outline that is not star-shaped about its centroid:
/// `curve`, the one scheme that runs it, on [`START_CELLS`] points (or the auto spec's
/// grid) doubled until the outline's every point is kept, at `curve`'s default step.
/// A star-shaped outline never comes here: it is read as a pore shape, which [`start`]
/// gives to `kt`.
fn start_curve(spec: &RunSpec, outline: &OutlinePore) -> Start {
    let mut s = spec.clone();
    let mut numerics = super::Numerics::new(Scheme::Curve, spec.numerics.cells);
    // What ends a run is the manifest's, as for every scheme; the rest is `curve`'s own.
    numerics.max_steps = spec.numerics.max_steps;
    numerics.closure_fraction = spec.numerics.closure_fraction;
    numerics.cell_error_limit = spec.numerics.cell_error_limit;
    numerics.safety = SAFETY;
    let mut cells = spec.numerics.cells.max(crate::numerics::MIN_CELLS);
    while outline.outline.resampled(cells).is_none() {
        cells *= 2;
    }
    numerics.cells = cells;
    let first_choice = numerics.integrator;
    s.numerics = numerics;
    let [x, y] = outline.outline.centroid();
    let reason = format!(
        "curve/{}: the outline is not star-shaped about its centroid ({x:.6}, {y:.6}), so no \
         R(θ) describes it and kt cannot run it; front tracking on a polygon, second order \
         (tests/curve.rs)",
        s.numerics.stepping()
    );
    Start {
        spec: s,
        first_choice,
        fallback: None,
        reason,
        cells,
        compare: Compare::Fronts,
        max_cells: CURVE_MAX_POINTS,
    }
}

/// The grid doublings after which the ladder is assumed to accept at [`USUAL_TOLERANCE`],
/// for `plan`'s estimate, on a scene that is neither uniform nor under the concave-only
/// law: the paper's 44 such runs of `experiments/auto/` (cosine-length-sweep,
/// cosine-trench, polygon-pores) accept after 1 to 5 doublings (2, 11, 19, 5, 7 runs;
/// median 3), and a ladder's cost grows about 4× per doubling (twice the cells, twice the
/// steps), so their mean cost is that of about 4 (the mean of 4^d is 4^3.9): the estimate
/// is the mean, which a sweep's total needs. The C-shaped pore's `curve` ladder
/// (`tests/auto_curve.rs`) accepts after 4 (2048 points, `curve` revision 2).
pub const USUAL_DOUBLINGS: usize = 4;
/// The tolerance [`USUAL_DOUBLINGS`] was counted at (mm).
pub const USUAL_TOLERANCE: f64 = 1e-3;

/// How far up its ladder an `auto` run is assumed to go, for `plan`'s estimate of its
/// cost ([`ladder_solves`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Climb {
    /// The first solve alone: the least any ladder costs.
    First,
    /// The grids it usually needs ([`usual_doublings`]) and the time check from below.
    Usual,
    /// Every grid to the ladder's last, the time check from below and both halvings of
    /// the step on the last grid: the most, but for a failing integrator's second solves.
    Last,
}

/// The doublings of the first grid after which `spec`'s ladder (that of `start`) usually
/// accepts: none under the concave-only law on a scene that is not uniform (the paper's
/// 12 such runs flicker and return their first solve); one on a uniform scene (no spatial
/// error: every circle of the paper accepts 16 cells, its second grid); else
/// [`USUAL_DOUBLINGS`], and one more per halving of the tolerance below
/// [`USUAL_TOLERANCE`] (first order, what the ladder itself assumes before it observes an
/// order) — at most up to the ladder's last grid.
fn usual_doublings(spec: &RunSpec, tolerance: f64, start: &Start) -> usize {
    let uniform = start.compare == Compare::Cells && uniform(spec);
    if spec.physics.secretion_law == SecretionLaw::ConcaveOnly && !uniform {
        return 0;
    }
    if uniform {
        return 1;
    }
    doublings_at(USUAL_DOUBLINGS as f64, USUAL_TOLERANCE, tolerance).min(start.doublings())
}

/// The solves the ladder of `spec` runs if it climbs as `climb` says, each as the spec
/// [`solve`] is given (what `plan`'s cost model estimates, [`super::cost`]): the grids
/// from its first, doubling, then the time check from the grid below (that grid at half
/// the step), and for [`Climb::Last`] the last grid at half and a quarter of the step.
/// Empty for a spec that is not [`Scheme::Auto`].
pub fn ladder_solves(spec: &RunSpec, climb: Climb) -> Vec<RunSpec> {
    let Scheme::Auto { tolerance } = spec.numerics.scheme else {
        return Vec::new();
    };
    let start = Start::of(spec, tolerance);
    let doublings = match climb {
        Climb::First => 0,
        Climb::Usual => usual_doublings(spec, tolerance, &start),
        Climb::Last => start.doublings(),
    };
    let on = |cells: usize, safety: f64| {
        let mut s = start.spec.clone();
        s.numerics.cells = cells;
        s.numerics.safety *= safety;
        s
    };
    let last = start.cells << doublings;
    let mut solves: Vec<RunSpec> = (0..=doublings).map(|d| on(start.cells << d, 1.0)).collect();
    if doublings > 0 {
        solves.push(on(last / 2, 0.5));
    }
    if climb == Climb::Last {
        solves.extend((1..=TIME_HALVINGS).map(|k| on(last, 0.5f64.powi(k as i32))));
    }
    solves
}

/// What the check of the time error found.
struct TimeChecked {
    /// The solve returned: `None` for the accepted one at the ladder's step (also when
    /// the check failed on it), else the accepted grid at the smallest step tried.
    rec: Option<RunRecord>,
    /// The accepted grid at half the ladder's step, if the check solved it: the next
    /// grid's check from the grid below is then free.
    half: Option<RunRecord>,
    /// The time error of the solve returned (mm, largest over the cells and outputs; NaN
    /// if unknown).
    estimate: f64,
    met: bool,
    seconds: f64,
    reason: String,
}

/// What the time check may spend: the tolerance less the space estimate.
#[derive(Clone, Copy)]
struct Budget {
    /// The accepted grid's spatial error estimate (mm).
    space: f64,
    tolerance: f64,
    /// Whether the ladder may go on to the next grid.
    refinable: bool,
}

/// The time error of the accepted grid `N` at its step `dt`, first from the grid below:
/// `coarse` (`N/2` cells, the ladder's previous solve, at its step `2 dt`) again at half
/// the safety (`coarse_half`, if the previous check solved it already), whose step is
/// then `dt` again (the hyperbolic limit of IMEX-SSP2 ∝ Δs; under a parabolic limit
/// ∝ Δs², `2 dt`). The largest difference of the two over the cells and outputs is
/// `e_t(2 dt) − e_t(dt)`, at least `e_t(dt)` for any time order of 1 or more (the most
/// cautious of the observed ones), as long as the time error depends on the step more
/// than on the grid: on the length sweep the difference from safety 0.8 to 0.4 is
/// smaller on the finer grid (cosine D = 0.1: 4.4e-5, 1.7e-5, 6.4e-6, 2.2e-6 mm at 528
/// to 4224 cells, largest over the cells and daily outputs; D = 4e-5: 5.4e-4, 3.4e-4,
/// 1.3e-4, 2.7e-5), except at D = 1e-5, where it stays near 4e-4 mm from 1056 to 4224
/// cells (3.5e-4, 4.0e-4, 4.1e-4): a jitter at the forming kinks, which the ladder's
/// differences hold too (4224 cells: estimate 9.3e-4 against a true error of 4.8e-4).
/// It costs half a solve of the accepted grid (`N/2` cells, as many steps as `N`), and
/// the accepted solve is returned as it is. Where space and time so estimated exceed the
/// tolerance, the accepted grid itself is solved at half the step ([`same_grid_check`]),
/// as the ladder would need for the next grid's check anyway.
fn time_check(
    compare: Compare,
    spec: &RunSpec,
    budget: Budget,
    coarse: &RunRecord,
    coarse_half: Option<RunRecord>,
    accepted: &RunRecord,
    cancel: &AtomicBool,
) -> Option<TimeChecked> {
    let Budget {
        space, tolerance, ..
    } = budget;
    let rule = StepRatio::of(spec);
    let mut c = spec.clone();
    c.numerics.cells = coarse.numerics.cells;
    c.numerics.safety *= 0.5;
    let mut seconds = 0.0;
    let reused = coarse_half.filter(|h| {
        (h.numerics.cells, h.numerics.integrator, h.numerics.safety)
            == (c.numerics.cells, c.numerics.integrator, c.numerics.safety)
    });
    let was_reused = reused.is_some();
    let half = match reused {
        Some(h) => h,
        None => {
            let h = solve(&c, cancel)?;
            seconds += h.wall_seconds;
            h
        }
    };
    let below = if half.outcome.is_failure() {
        format!(
            "time: {} {} at safety {} ended `{}`",
            c.numerics.cells,
            compare.unit(),
            c.numerics.safety,
            half.outcome.name()
        )
    } else if !steps_follow_the_grid(coarse, &half, accepted, rule.min_ratio()) {
        format!(
            "time: the steps do not follow the grid ({} steps on {} {}, {} at half the \
             step, {} on this grid)",
            coarse.status.steps,
            c.numerics.cells,
            compare.unit(),
            half.status.steps,
            accepted.status.steps
        )
    } else {
        // A check step up to 1/STEP_MATCH longer than the accepted one's: its error
        // scaled by the ratio, which covers every time order of 1 or more.
        let longer = (half.status.steps as f64 / accepted.status.steps as f64).max(1.0);
        let ratio = half.status.steps as f64 / coarse.status.steps as f64;
        let diff = compare.same_grid(coarse, &half) * longer / rule.divisor(ratio);
        let found = format!(
            "time: {} = {diff:.2e} on {} {} at safety {} (whose dt/2 \
             is this grid's dt{})",
            compare.between_steps(),
            c.numerics.cells,
            compare.unit(),
            c.numerics.safety,
            if was_reused {
                "; solved by the check there"
            } else {
                ""
            }
        );
        if space + diff <= tolerance {
            return Some(TimeChecked {
                rec: None,
                half: None,
                estimate: diff,
                met: true,
                seconds,
                reason: format!("{found}, within the tolerance with the space estimate"),
            });
        }
        format!("{found}: with space above the tolerance")
    };
    let mut checked = same_grid_check(compare, spec, budget, accepted, cancel)?;
    checked.seconds += seconds;
    checked.reason = format!("{below}, so on this grid: {}", checked.reason);
    Some(checked)
}

/// The check from below holds where halving the safety about halves the step (a step
/// bound by the stability limit, not by a closing pore's accuracy limit) and the check's
/// step is about the accepted grid's: at least `min_ratio` times the coarse solve's
/// steps, and the accepted solve at least [`STEP_MATCH`] times the check's (on the length
/// sweep 6590 steps for 2112 cells at safety 0.4 against 6547 for 4224 at 0.8).
fn steps_follow_the_grid(
    coarse: &RunRecord,
    half: &RunRecord,
    accepted: &RunRecord,
    min_ratio: f64,
) -> bool {
    let (c, h, a) = (
        coarse.status.steps as f64,
        half.status.steps as f64,
        accepted.status.steps as f64,
    );
    h >= min_ratio * c && a >= STEP_MATCH * h
}

/// How the check from below reads the ratio `k` of its steps to the coarse solve's.
#[derive(Clone, Copy)]
enum StepRatio {
    /// Revision 4, on `curve`'s ladders and on uniform scenes: `k` ≥ [`STEP_HALVED`], the
    /// difference taken as it is.
    Halved,
    /// Revision 6, on `kt`'s ladders over scenes that are not uniform: `k` ≥
    /// [`STEP_RATIO_MIN`], the difference divided by `min(k − 1, 1)`, since
    /// `e_t(k dt) − e_t(dt) ≥ (k − 1) e_t(dt)` for every time order of 1 or more (at
    /// `k = 2` the same as revision 4's; below, revision 4's was short by up to 1.25× at
    /// first order in time).
    Scaled,
}

impl StepRatio {
    fn of(spec: &RunSpec) -> Self {
        if kinked_kt(spec) {
            StepRatio::Scaled
        } else {
            StepRatio::Halved
        }
    }

    fn min_ratio(self) -> f64 {
        match self {
            StepRatio::Halved => STEP_HALVED,
            StepRatio::Scaled => STEP_RATIO_MIN,
        }
    }

    /// What the difference is divided by at a ratio `k` of the steps.
    fn divisor(self, k: f64) -> f64 {
        match self {
            StepRatio::Halved => 1.0,
            StepRatio::Scaled => (k - 1.0).min(1.0),
        }
    }
}

/// The time error of the accepted grid measured on itself: the same grid again at half
/// the safety, and the largest difference of `r` over the cells and outputs between the
/// two. The ladder refines the step with the grid, so its estimate already holds part of
/// the time error; this measures what the accepted step itself leaves, which matters
/// where the step does not follow the grid (a closing pore's accuracy limit) or where the
/// scheme is sensitive to the step (the MC limiter with the Hamilton–Jacobi front at
/// D = 1e-5: the difference from safety 0.8 to 0.4 at 1056 cells is 3.5e-4 mm, and from
/// 0.4 to 0.2 still 3.7e-4). The smaller step's error is taken as that whole difference
/// (order 1, the most cautious of the observed ones), and the step is halved again while
/// space (`space`) and time together exceed the tolerance and time takes more than half
/// of it (else the ladder goes on, for the same cost), at most [`TIME_HALVINGS`] times.
/// It costs two solves of the accepted grid or more, so [`time_check`] asks the grid
/// below first.
///
/// A global estimate rather than `numerics.time_tolerance`'s controller: that one bounds
/// each step's local error by its share of the tolerance, which on the cosine at D = 1
/// (256 cells) takes 21× the steps for a global error the uncontrolled run already has.
fn same_grid_check(
    compare: Compare,
    spec: &RunSpec,
    budget: Budget,
    accepted: &RunRecord,
    cancel: &AtomicBool,
) -> Option<TimeChecked> {
    let Budget {
        space,
        tolerance,
        refinable,
    } = budget;
    let mut s = spec.clone();
    let mut seconds = 0.0;
    let mut found = Vec::new();
    let (mut last, mut diff): (Option<RunRecord>, f64) = (None, f64::NAN);
    let mut half = None;
    for _ in 0..TIME_HALVINGS {
        s.numerics.safety *= 0.5;
        let rec = solve(&s, cancel)?;
        seconds += rec.wall_seconds;
        if rec.outcome.is_failure() {
            let reason = format!(
                "the same grid at safety {} ended `{}`, so the time error is unknown",
                s.numerics.safety,
                rec.outcome.name()
            );
            return Some(TimeChecked {
                rec: last,
                half,
                estimate: f64::NAN,
                met: false,
                seconds,
                reason,
            });
        }
        diff = compare.same_grid(last.as_ref().unwrap_or(accepted), &rec);
        found.push(format!("{diff:.2e} at safety {}", s.numerics.safety));
        if half.is_none() {
            half = Some(rec.clone());
        }
        last = Some(rec);
        // Met; or time within half the tolerance, so the ladder goes on to the next grid,
        // which costs what a second halving would (twice the cells at the ladder's step
        // against the same cells at a quarter of it) and refines space and step together.
        if space + diff <= tolerance || (refinable && diff <= ACCEPT * tolerance) {
            break;
        }
    }
    let met = space + diff <= tolerance;
    let reason = format!(
        "{} = {}{}",
        compare.between_steps(),
        found.join(", then "),
        if met {
            ", within the tolerance with the space estimate"
        } else {
            ": space and time together exceed the tolerance"
        }
    );
    Some(TimeChecked {
        rec: last,
        half,
        estimate: diff,
        met,
        seconds,
        reason,
    })
}

/// Largest |r_a − r_b| over the cells and the outputs both reached, on one grid.
fn same_grid_difference(a: &RunRecord, b: &RunRecord) -> f64 {
    a.snapshots
        .iter()
        .zip(&b.snapshots)
        .filter(|(x, y)| (x.t - y.t).abs() <= 1e-9 * x.t.abs().max(1.0) && x.r.len() == y.r.len())
        .flat_map(|(x, y)| x.r.iter().zip(&y.r).map(|(p, q)| (p - q).abs()))
        .fold(0.0, f64::max)
}

fn finish(
    mut rec: RunRecord,
    tolerance: f64,
    estimate: f64,
    met: bool,
    reason: &str,
    ladder: Vec<String>,
    total: f64,
) -> RunRecord {
    let n = &rec.numerics;
    let copies = n.cells / rec.sector_cells.max(1);
    rec.wall_seconds = total;
    let choice = match n.scheme {
        Scheme::Curve => format!(
            "curve/{}, {} points, safety {}",
            n.stepping(),
            n.cells,
            n.safety
        ),
        _ => format!(
            "{}/{}+{}, {} cells ({copies} sectors of {}), safety {}",
            n.front.scheme_label(),
            n.integrator.name(),
            n.limiter.name(),
            n.cells,
            rec.sector_cells,
            n.safety
        ),
    };
    rec.auto = Some(AutoInfo {
        tolerance,
        choice,
        reason: reason.to_string(),
        error_estimate: estimate,
        met,
        ladder: ladder.join(" "),
    });
    rec
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Where space and time from the grid below exceed the tolerance, the accepted grid
    /// is solved at half the step once, and where that leaves time within half the
    /// tolerance the ladder goes on, the half-step solve then being the next grid's check
    /// from below (no solve of its own): the length sweep's cosine at D = 4e-5 over 100
    /// days on an IMEX-SSP2 ladder accepts 1056 cells, whose time from 1056 cells at
    /// safety 0.4 takes space and time over the tolerance, and meets it on 2112 cells at
    /// the ladder's step. (On revision 2 of the front and revision 5 of `auto`, the same
    /// at D = 1e-5 from 2112 to 4224 cells.) Since revision 6 `auto` solves that scene
    /// with SSP-RK3, whose time check there is within the tolerance with the space
    /// estimate (no ladder of the paper's manifests goes on any more), so the IMEX-SSP2
    /// ladder is started here by hand.
    #[test]
    fn an_imex_ladder_goes_on_from_a_same_grid_check_and_reuses_it() {
        let spec = auto_scene(COSINE, 4e-5, 100.0, 1.0);
        assert_eq!(Start::of(&spec, 1e-3).first_choice, Integrator::SspRk3);
        let start = started_on(&spec, Integrator::ImexSsp2);
        let rec = climb_from(start, 1e-3, 0.0, &AtomicBool::new(false)).expect("not cancelled");
        let info = rec.auto.clone().expect("auto info");
        println!("{} | {}\n{}", info.choice, info.ladder, info.reason);
        assert!(info.met, "{}", info.reason);
        assert_eq!((rec.numerics.cells, rec.numerics.safety), (2112, 0.8));
        assert!(
            info.reason.contains("at 1056 cells space")
                && info.reason.contains("so the grid goes on")
                && info.reason.contains("on 1056 cells at safety 0.4")
                && info.reason.contains("solved by the check there"),
            "{}",
            info.reason
        );
        // The ladder lists the grid solves only; the time checks are in the reason.
        assert_eq!(info.ladder.split(' ').count(), 5, "{}", info.ladder);
    }

    /// Largest |r − r_ref| over the outputs and `rec`'s cells, `reference` (whose cells
    /// nest in them) averaged over each.
    fn true_error(rec: &RunRecord, reference: &RunRecord) -> f64 {
        let mut worst = 0.0f64;
        for (a, b) in rec.snapshots.iter().zip(&reference.snapshots) {
            let k = b.r.len() / a.r.len();
            for (i, r) in a.r.iter().enumerate() {
                let mean = b.r[i * k..(i + 1) * k].iter().sum::<f64>() / k as f64;
                worst = worst.max((r - mean).abs());
            }
        }
        worst
    }

    /// An IMEX-SSP2 ladder's estimate covers the time error of its step, which at
    /// D = 1e-5 moves the cosine's interface at the 1e-4 mm level as the step halves
    /// (`tests/auto.rs` checks the same on the ladder `auto` now solves there, SSP-RK3's,
    /// whose time error is 1e-5 mm): started here by hand on IMEX-SSP2, against a
    /// reference on 8448 cells at an eighth of the step.
    #[test]
    fn an_imex_ladders_estimate_covers_its_time_error() {
        let start = started_on(&auto_scene(COSINE, 1e-5, 10.0, 2.0), Integrator::ImexSsp2);
        let mut fine = start.spec.clone();
        (fine.numerics.cells, fine.numerics.safety) = (8448, 0.1);
        let cancel = AtomicBool::new(false);
        let reference = solve(&fine, &cancel).expect("not cancelled");
        let rec = climb_from(start, 1e-3, 0.0, &cancel).expect("not cancelled");
        let info = rec.auto.clone().expect("auto info");
        let err = true_error(&rec, &reference);
        println!(
            "{} est {:.2e} true {err:.2e}; {}",
            info.choice, info.error_estimate, info.reason
        );
        assert_eq!(rec.numerics.integrator, Integrator::ImexSsp2);
        assert!(info.met && info.reason.contains("time: max |r(dt) - r(dt/2)|"));
        assert!(rec.numerics.cells * 4 <= 8448);
        assert!(
            err <= info.error_estimate,
            "true {err:.2e} above the estimate"
        );
    }

    /// The one run of a scene's text.
    fn spec_of(text: &str) -> RunSpec {
        let manifest = crate::experiment::parse_manifest(text, "scene.yaml").expect("scene");
        manifest.runs[0].spec.clone()
    }

    /// The length sweep's cosine trench.
    const COSINE: &str = "{shape: cosine, mean: 2.0, amplitude: 0.5, wavenumber: 3}";

    /// `geometry` at diffusivity `d` under `auto` at 1e-3 mm, to `end` days with outputs
    /// every `every`.
    fn auto_scene(geometry: &str, d: f64, end: f64, every: f64) -> RunSpec {
        spec_of(&format!(
            "geometry: {geometry}\nphysics: {{diffusivity: {d:e}, depletion_rate: 0}}\n\
             numerics: {{scheme: auto, tolerance: 1e-3}}\n\
             time: {{end: {end}, output_interval: {every}}}\n"
        ))
    }

    /// `spec`'s ladder at 1e-3 mm started by hand on `integrator`, falling back to the
    /// other as `start` would have it.
    fn started_on(spec: &RunSpec, integrator: Integrator) -> Start {
        let mut start = Start::of(spec, 1e-3);
        start.spec.numerics.integrator = integrator;
        (start.first_choice, start.fallback) = (integrator, Some(other(integrator)));
        start
    }

    fn scene(geometry: &str) -> RunSpec {
        auto_scene(geometry, 1e-5, 1.0, 1.0)
    }

    /// Which rule accepts a difference `diff` after `prev_diff` (none: the ladder's first
    /// comparison), the order observed before that being `prev_order`.
    fn rule(
        spec: &RunSpec,
        prev_diff: Option<f64>,
        prev_order: Option<f64>,
        diff: f64,
    ) -> Option<&'static str> {
        let mut ladder = Ladder::new(Start::of(spec, 1e-3), 1e-3);
        (ladder.prev_diff, ladder.prev_order) = (prev_diff, prev_order);
        ladder.richardson(diff).accepted.map(|r| match r {
            Rule::HalfTolerance => "half",
            Rule::SteadyOrder => "steady",
            Rule::FirstOrder => "first order",
        })
    }

    /// Revision 6 on `kt` over a scene that is not uniform: where first order is assumed
    /// and observed (a bound where the error converges at first order or faster) the
    /// estimate is accepted within the whole tolerance; at an order above 1 (second
    /// shown) the margin stays; not on a uniform scene, not under the concave-only law,
    /// not before an order is observed, nor where the one observed is below 1. The
    /// length sweep's ladder at D = 1e-5 (SSP-RK3): 1.400e-3 then 6.739e-4 mm on 1056 and
    /// 2112 cells, the orders 0.75 then 1.05.
    #[test]
    fn a_first_order_bound_is_accepted_within_the_tolerance() {
        let cosine = scene(COSINE);
        let first = Some("first order");
        assert_eq!(rule(&cosine, Some(1.400e-3), Some(0.75), 6.739e-4), first);
        // Above the tolerance: not accepted.
        assert_eq!(rule(&cosine, Some(2.4e-3), Some(0.75), 1.2e-3), None);
        // Orders of 1.72 then 1.92 (second shown): the estimate 6e-4 / (2^1.92 - 1) =
        // 2.2e-4 is within half the tolerance; 1.5e-3 / 2.78 = 5.4e-4 is not, nor within
        // the first-order rule, whose bound the estimate then is not.
        assert_eq!(rule(&cosine, Some(2.27e-3), Some(1.72), 6e-4), Some("half"));
        assert_eq!(rule(&cosine, Some(5.67e-3), Some(1.72), 1.5e-3), None);
        // An order observed below 1 (0.87: 9e-4 / (2^0.87 - 1) = 1.1e-3, and 7e-4 / 0.83
        // = 8.5e-4 within the tolerance): no bound.
        assert_eq!(rule(&cosine, Some(1.37e-3), Some(0.75), 7.5e-4), None);
        // The first comparison, no order observed: 8e-4 at p = 1, no bound.
        assert_eq!(rule(&cosine, None, None, 8e-4), None);
        // A uniform scene keeps revision 4's rules, and so does the concave-only law.
        let circle = scene("{shape: circle, radius: 1.0}");
        assert_eq!(rule(&circle, Some(1.400e-3), Some(0.75), 6.739e-4), None);
        let mut concave = cosine.clone();
        concave.physics.secretion_law = SecretionLaw::ConcaveOnly;
        assert_eq!(rule(&concave, Some(1.400e-3), Some(0.75), 6.739e-4), None);
    }

    /// The time check from below by its ratio of steps `k`: on `kt` over a scene that is
    /// not uniform from 1.5 on, the difference divided by `k − 1` below 2; elsewhere from
    /// 1.8 on, taken as it is.
    #[test]
    fn the_time_check_reads_its_step_ratio() {
        let cosine = scene(COSINE);
        let circle = scene("{shape: circle, radius: 1.0}");
        let (scaled, halved) = (StepRatio::of(&cosine), StepRatio::of(&circle));
        assert_eq!((scaled.min_ratio(), halved.min_ratio()), (1.5, 1.8));
        for (k, divisor) in [(1.5, 0.5), (1.8, 0.8), (2.0, 1.0), (2.5, 1.0)] {
            assert!((scaled.divisor(k) - divisor).abs() < 1e-12, "{k}");
            assert_eq!(halved.divisor(k), 1.0);
        }
    }

    /// An SSP-RK3 ladder that fails on a grid tries IMEX-SSP2 there, and where both fail
    /// goes on from the next grid with SSP-RK3: the triangle at D = 0.005 from 32 cells
    /// oscillates on 33 with either (`tests/auto.rs`, from IMEX-SSP2), started here with
    /// SSP-RK3 by hand.
    #[test]
    fn an_explicit_ladder_falls_back_to_imex_on_a_failing_grid() {
        let mut spec = auto_scene("{shape: triangle, perimeter: 9}", 0.005, 26.0, 13.0);
        spec.numerics.cells = 32;
        let start = started_on(&spec, Integrator::SspRk3);
        let rec = climb_from(start, 1e-3, 0.0, &AtomicBool::new(false)).expect("not cancelled");
        let info = rec.auto.clone().expect("auto info");
        println!("{}\n{}", info.ladder, info.reason);
        assert!(
            info.ladder.starts_with("33:ssp-rk3:oscillating")
                && info.ladder.contains("33:imex-ssp2:oscillating"),
            "{}",
            info.ladder
        );
        assert!(info
            .reason
            .contains("imex-ssp2 ended `oscillating` at 33 cells, so ssp-rk3 from 66 cells"));
        assert_eq!(rec.numerics.integrator, Integrator::SspRk3);
    }

    /// A `kt` ladder assumes first order until it has shown second: the length sweep's
    /// orders at D = 6.3e-5 (0.82 then 1.62, a kink) give 1, at D = 1e-3 (1.72, 1.92) 1.92;
    /// one observed order of 1.87 (three solves) counts as shown; below
    /// [`MIN_ORDER`] it is clamped; `curve`'s ladder keeps what it observes.
    #[test]
    fn kt_assumes_first_order_until_second_is_observed() {
        let cells = Compare::Cells;
        assert_eq!(assumed_order(cells, None, None), 1.0);
        assert_eq!(assumed_order(cells, Some(0.82), Some(1.62)), 1.0);
        assert_eq!(assumed_order(cells, Some(1.62), Some(1.38)), 1.0);
        assert_eq!(assumed_order(cells, Some(1.72), Some(1.92)), 1.92);
        assert_eq!(assumed_order(cells, None, Some(1.87)), 1.87);
        assert_eq!(assumed_order(cells, None, Some(0.2)), MIN_ORDER);
        assert_eq!(assumed_order(cells, Some(2.0), Some(4.0)), MAX_ORDER);
        assert_eq!(assumed_order(Compare::Fronts, Some(0.9), Some(1.4)), 1.4);
    }
}
