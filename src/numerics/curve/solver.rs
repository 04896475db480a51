//! [`Curve`] as a run's [`Solver`]: the front as one or more voids, cut where it meets
//! itself and dropped void by void as they close.

use super::topology::{near_pair, share_points, untangle, Scratch};
use super::{Curve, CurveState};
use crate::numerics::boundary::Ends;
use crate::numerics::{
    health_of, CellState, FrontEvent, FrontEventKind, Health, InterfaceView, Solver, StepInfo,
    StepPolicy, Tracked,
};

/// Halvings of a step in which the front met itself, to find when it first did: the
/// step shrinks by 2⁻⁶⁰, far below the round-off of the time itself.
const MAX_HALVINGS: usize = 60;

/// [`Curve`] as a run's [`Solver`]: its cells and lengths in the units of a grid of
/// `n` cells over one turn (`Δs = 2π/n`, so that `N = Σ eta Δs` and `L = Σ g Δs` as
/// for `kt`), `r` each point's distance from the pore's centre, and the area it
/// started with (for `A_T`).
///
/// When the front meets itself within a step, the step is shortened by bisection to the
/// first time it does (so the fronts overlap by round-off, not by a step's advance), the
/// polygon is cut there into its voids ([`untangle`]) and the cells on ground both
/// fronts reached leave the interface. A void whose area radius falls to the closure
/// radius while others remain is dropped with its cells. Every such event is recorded,
/// and the points stay `n` in all, shared among the voids by their lengths.
pub struct CurveSolver {
    parts: Vec<Curve>,
    /// The parts before the last step, if it changed them (for [`Solver::rollback`]).
    before: Option<Vec<Curve>>,
    events: Vec<FrontEvent>,
    events_before: usize,
    /// The time reached, and before the last step (what the cells that left the
    /// interface at the events have decayed to: [`crate::numerics::cells_left`]).
    time: f64,
    time_before: f64,
    ds: f64,
    points: usize,
    centre: [f64; 2],
    area0: f64,
    closure_radius: f64,
    r: Vec<f64>,
    scratch: Scratch,
}

impl CurveSolver {
    /// The run of `curve` about `centre`; a void closes at an area radius of
    /// `closure_radius`.
    pub fn new(curve: Curve, centre: [f64; 2], closure_radius: f64) -> Self {
        let n = curve.state().len();
        let area0 = curve.state().area();
        let mut solver = CurveSolver {
            parts: vec![curve],
            before: None,
            events: Vec::new(),
            events_before: 0,
            time: 0.0,
            time_before: 0.0,
            ds: std::f64::consts::TAU / n as f64,
            points: n,
            centre,
            area0,
            closure_radius,
            r: Vec::new(),
            scratch: Scratch::default(),
        };
        solver.update_r();
        solver
    }

    /// The voids' fronts.
    pub fn parts(&self) -> impl Iterator<Item = &CurveState> {
        self.parts.iter().map(Curve::state)
    }

    fn update_r(&mut self) {
        let [cx, cy] = self.centre;
        self.r.clear();
        for s in self.parts.iter().map(Curve::state) {
            self.r
                .extend(s.x.iter().zip(&s.y).map(|(x, y)| (x - cx).hypot(y - cy)));
        }
    }

    /// Every part advanced by one step of `policy`, no longer than `max_dt`, all by the
    /// same step (the smallest part's stable step sets it).
    fn advance(&mut self, policy: StepPolicy, max_dt: f64) -> StepInfo {
        if let [only] = self.parts.as_mut_slice() {
            return only.take_step(policy, max_dt);
        }
        let limit = self
            .parts
            .iter_mut()
            .map(Curve::limit)
            .fold(f64::INFINITY, f64::min);
        let dt = match policy {
            StepPolicy::Adaptive { safety } => safety * limit,
            StepPolicy::Fixed { dt } => dt,
        }
        .min(max_dt);
        self.step_all(dt);
        StepInfo {
            dt,
            dt_limit: limit,
        }
    }

    fn crosses(&mut self) -> bool {
        let scratch = &mut self.scratch;
        self.parts
            .iter()
            .any(|c| near_pair(c.state(), 0.0, scratch).is_some())
    }

    fn undo_parts(&mut self) {
        self.parts.iter_mut().for_each(Curve::rollback);
    }

    /// After a step of `dt` in which the front met itself: the shortest step (to
    /// [`MAX_HALVINGS`] bisections) after which it does, taken.
    fn shorten_to_meeting(&mut self, dt: f64) -> f64 {
        let (mut lo, mut hi) = (0.0, dt);
        for _ in 0..MAX_HALVINGS {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            self.undo_parts();
            self.step_all(mid);
            if self.crosses() {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        self.undo_parts();
        self.step_all(hi);
        hi
    }

    fn step_all(&mut self, dt: f64) {
        for c in &mut self.parts {
            c.take_step(StepPolicy::Fixed { dt }, dt);
        }
    }

    /// Cut every part that crosses itself into its voids, at time `t`.
    fn cut_crossings(&mut self, t: f64) {
        let mut parts = Vec::with_capacity(self.parts.len() + 1);
        for c in self.parts.drain(..) {
            match untangle(c.state()) {
                None => parts.push(c),
                Some(u) => {
                    for p in &u.pinches {
                        self.events.push(FrontEvent {
                            time: t,
                            kind: FrontEventKind::Pinch,
                            x: p.at[0],
                            y: p.at[1],
                            cells: p.removed,
                            area: p.area,
                        });
                    }
                    let (phys, flat) = (c.phys.clone(), c.flat);
                    parts.extend(
                        u.loops
                            .into_iter()
                            .map(|l| Curve::from_state(l, phys.clone(), flat)),
                    );
                }
            }
        }
        self.parts = parts;
    }

    /// Whether the void of `c` has closed.
    fn closed(&self, c: &Curve) -> bool {
        area_radius(c.state()) <= self.closure_radius
    }

    /// The parts as they were before the step just taken (each part's own rollback).
    fn as_before_step(&self) -> Vec<Curve> {
        self.parts
            .iter()
            .map(|c| {
                let mut c = c.clone();
                c.rollback();
                c
            })
            .collect()
    }

    /// Drop, at time `t`, every void that has closed but the largest (if every one has,
    /// the run ends on that one).
    fn drop_closed(&mut self, t: f64) {
        let largest = (0..self.parts.len())
            .max_by(|&i, &j| {
                let area = |k: usize| self.parts[k].state().area();
                area(i).total_cmp(&area(j))
            })
            .unwrap_or(0);
        let parts = std::mem::take(&mut self.parts);
        for (i, c) in parts.into_iter().enumerate() {
            if i != largest && self.closed(&c) {
                let s = c.state();
                let n = s.len() as f64;
                let cells = s.cells();
                self.events.push(FrontEvent {
                    time: t,
                    kind: FrontEventKind::Closed,
                    x: s.x.iter().sum::<f64>() / n,
                    y: s.y.iter().sum::<f64>() / n,
                    cells,
                    area: s.area(),
                });
            } else {
                self.parts.push(c);
            }
        }
    }

    /// The parts' points shared out again after an event.
    fn share_points(&mut self) {
        let mut states: Vec<CurveState> = self.parts.iter().map(|c| c.state().clone()).collect();
        share_points(&mut states, self.points);
        for (c, s) in self.parts.iter_mut().zip(states) {
            c.state = s;
        }
    }

    /// The smallest area radius of the voids: what closes the run.
    fn min_area_radius(&self) -> f64 {
        self.parts
            .iter()
            .map(|c| area_radius(c.state()))
            .fold(f64::INFINITY, f64::min)
    }
}

/// The radius of the circle with the void's area.
fn area_radius(s: &CurveState) -> f64 {
    (s.area().max(0.0) / std::f64::consts::PI).sqrt()
}

impl Solver for CurveSolver {
    fn step(&mut self, t: f64, policy: StepPolicy, max_dt: f64) -> StepInfo {
        self.before = None;
        self.events_before = self.events.len();
        self.time_before = t;
        let mut info = self.advance(policy, max_dt);
        let mut changed = false;
        if self.crosses() {
            self.before = Some(self.as_before_step());
            info.dt = self.shorten_to_meeting(info.dt);
            self.cut_crossings(t + info.dt);
            changed = true;
        }
        self.time = t + info.dt;
        if self.parts.len() > 1 && self.parts.iter().any(|c| self.closed(c)) {
            if self.before.is_none() {
                self.before = Some(self.as_before_step());
            }
            self.drop_closed(t + info.dt);
            changed = true;
        }
        if changed {
            self.share_points();
        }
        self.update_r();
        info
    }

    fn rollback(&mut self) {
        match self.before.take() {
            Some(parts) => self.parts = parts,
            None => self.undo_parts(),
        }
        self.events.truncate(self.events_before);
        self.time = self.time_before;
        self.update_r();
    }

    fn view(&self, _t: f64) -> InterfaceView {
        let mut v = InterfaceView {
            r: self.r.clone(),
            eta: Vec::with_capacity(self.points),
            rho: Vec::with_capacity(self.points),
            g: Vec::with_capacity(self.points),
        };
        for s in self.parts() {
            let h = s.dual_lengths();
            v.eta.extend(s.m.iter().map(|m| m / self.ds));
            v.rho.extend(s.m.iter().zip(&h).map(|(m, h)| m / h));
            v.g.extend(h.iter().map(|h| h / self.ds));
        }
        v
    }

    fn health(&self, _t: f64) -> Health {
        let radius = self.min_area_radius();
        let check = |m: &[f64], h: &[f64]| {
            health_of(
                m.len(),
                |i| CellState {
                    r: radius,
                    r_s: 0.0,
                    eta: m[i] / self.ds,
                    rho: m[i] / h[i],
                    g: h[i] / self.ds,
                },
                true,
                Ends::Periodic,
            )
        };
        let finite = self
            .parts()
            .all(|s| s.x.iter().chain(&s.y).all(|v| v.is_finite()));
        let mut health = if let [only] = self.parts.as_slice() {
            check(&only.state.m, &only.state.dual_lengths())
        } else {
            let (mut m, mut h) = (Vec::with_capacity(self.points), Vec::new());
            for s in self.parts() {
                m.extend_from_slice(&s.m);
                h.extend(s.dual_lengths());
            }
            check(&m, &h)
        };
        health.finite &= finite;
        // Each void is periodic on its own.
        let zigzags: usize = self.parts().map(|s| zigzag_points(&s.density())).sum();
        health.zigzag_fraction = zigzags as f64 / self.points as f64;
        health
    }

    fn save(&self, into: &mut Vec<f64>) {
        // Only `time_tolerance` saves and loads, and `curve` refuses it.
        into.clear();
        for s in self.parts() {
            into.extend_from_slice(&s.x);
            into.extend_from_slice(&s.y);
            into.extend_from_slice(&s.m);
        }
    }

    fn load(&mut self, from: &[f64]) {
        debug_assert_eq!(self.parts.len(), 1, "a saved state of one void");
        let n = from.len() / 3;
        let s = &mut self.parts[0].state;
        s.x.clear();
        s.x.extend_from_slice(&from[..n]);
        s.y.clear();
        s.y.extend_from_slice(&from[n..2 * n]);
        s.m.clear();
        s.m.extend_from_slice(&from[2 * n..]);
        self.update_r();
    }

    fn thickness(&self) -> &[f64] {
        &self.r
    }

    fn tracked(&self) -> Option<Tracked> {
        let mut t = Tracked {
            tissue_area: self.area0,
            ..Tracked::default()
        };
        for (k, s) in self.parts().enumerate() {
            t.x.extend_from_slice(&s.x);
            t.y.extend_from_slice(&s.y);
            t.kappa.extend(s.curvature());
            t.component
                .extend(std::iter::repeat(k as i32).take(s.len()));
            t.tissue_area -= s.area();
        }
        Some(t)
    }

    fn cells_left(&self) -> f64 {
        let a = self.parts[0].phys.depletion_rate;
        crate::numerics::cells_left(&self.events, a, self.time)
    }

    fn front_events(&self) -> &[FrontEvent] {
        &self.events
    }
}

/// Strict extrema of ρ that follow one another over at least this many points are an
/// oscillation on a polygon. A corner is resolved by one to three vertices, whose dual
/// cells differ after merges, and makes up to three in a row; a grid-scale zigzag makes
/// them all along a stretch.
pub const ZIGZAG_RUN: usize = 4;

/// The points of a closed polygon's densities `rho` that lie in runs of at least
/// [`ZIGZAG_RUN`] successive strict extrema (by more than round-off, as for `kt`).
fn zigzag_points(rho: &[f64]) -> usize {
    let n = rho.len();
    if n < 3 {
        return 0;
    }
    let at = |i: usize| rho[i % n];
    let marked: Vec<bool> = (0..n)
        .map(|i| crate::numerics::extremum(at(i + n - 1), rho[i], at(i + 1)))
        .collect();
    let Some(start) = marked.iter().position(|m| !m) else {
        return n;
    };
    // From the point after an unmarked one round to it, so that no run wraps unseen.
    let (mut count, mut run) = (0, 0);
    for k in 1..=n {
        if marked[(start + k) % n] {
            run += 1;
        } else {
            if run >= ZIGZAG_RUN {
                count += run;
            }
            run = 0;
        }
    }
    count
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_corner_is_no_zigzag_and_a_grid_scale_oscillation_is() {
        // Peaks of three at two corners of a smooth density: no run of four.
        let corners = [
            1.0, 1.0, 1.2, 1.1, 1.2, 1.0, 1.0, 1.0, 1.3, 1.25, 1.3, 1.0, 1.0, 1.0,
        ];
        assert_eq!(zigzag_points(&corners), 0);
        // Alternating over six points (wrapping round the seam), and everywhere.
        let mut stretch = vec![1.0; 12];
        for (k, i) in [10, 11, 0, 1, 2, 3].into_iter().enumerate() {
            stretch[i] = if k % 2 == 0 { 1.1 } else { 0.9 };
        }
        assert_eq!(zigzag_points(&stretch), 6);
        let everywhere: Vec<f64> = (0..10).map(|i| 1.0 + 0.1 * (i % 2) as f64).collect();
        assert_eq!(zigzag_points(&everywhere), 10);
    }
}
