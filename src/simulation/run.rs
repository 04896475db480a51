//! The time loop of one run: step to each output, check the state after every step, stop
//! at the first event with a named outcome, record diagnostics.

use super::factory::{build, Layout};
use super::{diagnostics, outcome, Outcome, RunRecord, RunSpec, Series, Snapshot, SolverStatus};
use super::{FLICKER_CHECK_STEPS, FLICKER_FRACTION};
use crate::numerics::{Solver, StepInfo, StepPolicy};
use std::ops::ControlFlow;
use std::time::Instant;

/// Steps between two looks at the cancel flag: frequent enough to stop within a
/// fraction of a second, rare enough to cost nothing.
const CANCEL_CHECK_STEPS: u64 = 64;

/// Solve `spec` once with the scheme, grid and step it names (not `auto`, which
/// [`super::run_cancellable`] dispatches); `None` as soon as `cancel` is set.
pub fn solve(spec: &RunSpec, cancel: &std::sync::atomic::AtomicBool) -> Option<RunRecord> {
    debug_assert!(
        !spec.numerics.scheme.is_auto(),
        "auto searches; it is not solved once"
    );
    let start = Instant::now();
    let (solver, layout) = build(spec);
    let decay_rate = spec.physics.depletion_rate;
    let mut snapshots = Vec::new();
    let mut series = Series::default();
    // N0 is the discrete initial cell number, so the error measures the scheme alone.
    let (snap0, n0, l0, a0) = record(&*solver, &layout, 0.0);
    series.push(0.0, n0, l0, a0, 0.0);
    snapshots.push(snap0);
    let mut run = TimeLoop::new(spec, solver, layout, n0);
    let mut stop = Stop {
        outcome: Outcome::Completed,
        time: spec.time.end,
        detail: String::new(),
    };
    for &target in &spec.time.outputs {
        if let ControlFlow::Break(s) = run.step_to(target, cancel)? {
            stop = s;
            break;
        }
        let t = run.t;
        let (snap, n, l, a) = run.record();
        if run.flickers {
            note_flicker(&mut run.status, &snap.kappa, l, t);
        }
        let left = run.solver.cells_left();
        series.push(t, n, l, a, cell_error(n + left, n0, decay_rate, t));
        snapshots.push(snap);
    }
    let t = run.t;
    if stop.outcome != Outcome::Completed && series.time.last() != Some(&t) {
        // Keep the last state that passed every check.
        let (snap, n, l, a) = run.record();
        let left = run.solver.cells_left();
        series.push(t, n, l, a, cell_error(n + left, n0, decay_rate, t));
        snapshots.push(snap);
    }
    let events = run.solver.front_events().to_vec();
    let mut status = run.status;
    if status.steps == 0 {
        status.dt_min = 0.0;
    }
    Some(RunRecord {
        snapshots,
        series,
        outcome: stop.outcome,
        outcome_time: stop.time,
        detail: stop.detail,
        status,
        wall_seconds: start.elapsed().as_secs_f64(),
        n0,
        numerics: spec.numerics.clone(),
        sector_cells: spec.numerics.cells / run.layout.reduction.factor(),
        auto: None,
        events,
    })
}

/// The outputs' record of the solver's state at `t`: on the whole interface, however
/// many sectors the solver steps.
fn record(solver: &dyn Solver, layout: &Layout, t: f64) -> (Snapshot, f64, f64, f64) {
    let v = solver.view(t);
    if let Some(points) = solver.tracked() {
        return diagnostics::measure_tracked(&v, points, t, layout);
    }
    let red = layout.reduction;
    if red.factor() == 1 {
        diagnostics::measure(&v, t, layout)
    } else {
        let whole = crate::numerics::InterfaceView {
            r: red.unfold(&v.r),
            eta: red.unfold(&v.eta),
            rho: red.unfold(&v.rho),
            g: red.unfold(&v.g),
        };
        diagnostics::measure(&whole, t, layout)
    }
}

/// The event that ended a run early, or its completion.
struct Stop {
    outcome: Outcome,
    time: f64,
    detail: String,
}

/// The time loop's state: the solver at time `t`, what its checks compare with, and the
/// counters of its steps.
struct TimeLoop<'a> {
    spec: &'a RunSpec,
    solver: Box<dyn Solver>,
    layout: Layout,
    policy: StepPolicy,
    n0: f64,
    r_mean0: f64,
    slope0: f64,
    /// The secretion law can switch on and off, so the loop watches for flicker.
    flickers: bool,
    status: SolverStatus,
    t: f64,
}

impl<'a> TimeLoop<'a> {
    fn new(spec: &'a RunSpec, solver: Box<dyn Solver>, layout: Layout, n0: f64) -> Self {
        let policy = match spec.numerics.dt {
            Some(dt) => StepPolicy::Fixed { dt },
            None => StepPolicy::Adaptive {
                safety: spec.numerics.safety,
            },
        };
        let r_mean0 = layout.r0.iter().sum::<f64>() / layout.r0.len() as f64;
        let slope0 = solver.health(0.0).max_abs_slope;
        TimeLoop {
            spec,
            solver,
            layout,
            policy,
            n0,
            r_mean0,
            slope0,
            flickers: spec.physics.secretion_law.switches(),
            status: SolverStatus {
                dt_min: f64::INFINITY,
                ..Default::default()
            },
            t: 0.0,
        }
    }

    fn record(&self) -> (Snapshot, f64, f64, f64) {
        record(&*self.solver, &self.layout, self.t)
    }

    /// Step to the output time `target`, unless an event stops the run first; `None`
    /// as soon as `cancel` is set.
    fn step_to(
        &mut self,
        target: f64,
        cancel: &std::sync::atomic::AtomicBool,
    ) -> Option<ControlFlow<Stop>> {
        let max_steps = self.spec.numerics.max_steps;
        while self.t < target {
            let t = self.t;
            if self.status.steps % CANCEL_CHECK_STEPS == 0
                && cancel.load(std::sync::atomic::Ordering::Relaxed)
            {
                return None;
            }
            if self.status.steps >= max_steps {
                return Some(ControlFlow::Break(Stop {
                    outcome: Outcome::StepLimit,
                    time: t,
                    detail: format!("reached max_steps = {max_steps} at t = {t:.6}"),
                }));
            }
            let info = self.solver.step(t, self.policy, target - t);
            let t_new = if info.dt >= target - t {
                target
            } else {
                t + info.dt
            };
            count_step(&mut self.status, &info);
            let expect = self.expect(t_new);
            // The cheap bounds clear almost every state; any other is judged exactly.
            let sure = self
                .solver
                .health_bounds(t_new)
                .is_some_and(|b| outcome::surely_passes(&b, &expect));
            let verdict = if sure {
                debug_assert_eq!(
                    outcome::judge(&self.solver.health(t_new), &expect),
                    None,
                    "a state the bounds cleared fails the exact check"
                );
                None
            } else {
                outcome::judge(&self.solver.health(t_new), &expect)
            };
            if let Some((o, why)) = verdict {
                self.solver.rollback();
                return Some(ControlFlow::Break(Stop {
                    outcome: o,
                    time: t_new,
                    detail: why,
                }));
            }
            self.t = t_new;
            if self.flickers && self.status.steps % FLICKER_CHECK_STEPS == 0 {
                let (snap, _, l, _) = self.record();
                note_flicker(&mut self.status, &snap.kappa, l, t_new);
            }
        }
        Some(ControlFlow::Continue(()))
    }

    /// What the state after a step to `t_new` is checked against.
    fn expect(&self, t_new: f64) -> outcome::Expect {
        let decay_rate = self.spec.physics.depletion_rate;
        outcome::Expect {
            // The solver's sums run over one sector.
            eta_sum: (self.n0 * (-decay_rate * t_new).exp() - self.solver.cells_left())
                / self.layout.grid.ds
                / self.layout.reduction.factor() as f64,
            polar: self.layout.polar(),
            closure_radius: self.r_mean0 * self.spec.numerics.closure_fraction,
            slope0: self.slope0,
            cell_error_limit: self.spec.numerics.cell_error_limit,
        }
    }
}

/// The step in the counters [`SolverStatus`] reports.
fn count_step(status: &mut SolverStatus, info: &StepInfo) {
    status.steps += 1;
    status.dt_min = status.dt_min.min(info.dt);
    status.dt_max = status.dt_max.max(info.dt);
    let ratio = info.dt / info.dt_limit;
    status.stability_ratio_max = status.stability_ratio_max.max(ratio);
    // A step past the limit, forced or asked for with safety > 1.
    if ratio > 1.0 + 1e-12 {
        status.stability_violations += 1;
    }
}

fn note_flicker(status: &mut SolverStatus, kappa: &[f64], length: f64, t: f64) {
    let f = diagnostics::flicker_fraction(kappa, crate::model::FLAT_CURVATURE / length);
    status.flicker_max = status.flicker_max.max(f);
    if f > FLICKER_FRACTION && status.flicker_time.is_none() {
        status.flicker_time = Some(t);
    }
}

/// `|N − N0 e^{−A t}| / (N0 e^{−A t})`, with `n` the cells on the interface plus those
/// that left it (decayed), where a front changes its topology.
pub fn cell_error(n: f64, n0: f64, a: f64, t: f64) -> f64 {
    let exact = n0 * (-a * t).exp();
    (n - exact).abs() / exact
}
