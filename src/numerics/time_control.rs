//! Time-error control by step doubling (`numerics.time_tolerance`): every step is taken
//! once with `dt` and again as two steps of `dt/2`; the difference of the thickness,
//! `|r_dt − r_dt/2|_max / (2^p − 1)` for an integrator of order `p`, estimates the local
//! error of the two half steps, which are kept. A step is accepted when that is within
//! the tolerance's share of the step, `tolerance × dt / end` (so the errors of all steps
//! add up to at most about the tolerance), and the next step is chosen from the ratio by
//! the usual controller, `dt × min(2, max(1/5, 0.9 (allowed/error)^(1/(p+1))))`. The
//! stability limit still caps every step, so the controller only ever shrinks it.
//!
//! Why step doubling and not an embedded pair: it works for every integrator here
//! (SSP-RK2/3 have no embedded partner that keeps their strong stability, IMEX-SSP2
//! none at all, and `fd` is first order), costs 1.5 × the half steps, and each half step
//! conserves cells as the scheme does.

use super::{Health, HealthBounds, InterfaceView, Solver, StepInfo, StepPolicy};

/// Smallest step the controller tries, as a fraction of the run: a tolerance below
/// round-off would otherwise shrink the step for ever.
const MIN_FRACTION: f64 = 1e-12;

pub struct TimeControlled {
    inner: Box<dyn Solver>,
    tolerance: f64,
    end: f64,
    order: f64,
    /// The step the controller wants next (infinite until the first error is known).
    next: f64,
    before: Vec<f64>,
    full: Vec<f64>,
}

impl TimeControlled {
    pub fn new(inner: Box<dyn Solver>, tolerance: f64, end: f64, order: usize) -> Self {
        TimeControlled {
            inner,
            tolerance,
            end,
            order: order as f64,
            next: f64::INFINITY,
            before: Vec::new(),
            full: Vec::new(),
        }
    }
}

impl Solver for TimeControlled {
    fn step(&mut self, t: f64, policy: StepPolicy, max_dt: f64) -> StepInfo {
        self.inner.save(&mut self.before);
        loop {
            // The full step, at the stability limit or the controller's choice.
            let full = self.inner.step(t, policy, max_dt.min(self.next));
            let dt = full.dt;
            self.full.clear();
            self.full.extend_from_slice(self.inner.thickness());
            self.inner.load(&self.before);
            let half = StepPolicy::Fixed { dt: 0.5 * dt };
            self.inner.step(t, half, 0.5 * dt);
            self.inner.step(t + 0.5 * dt, half, 0.5 * dt);
            // The largest difference; any NaN makes it NaN (f64::max would drop it).
            let diff = self
                .inner
                .thickness()
                .iter()
                .zip(&self.full)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, |m: f64, d| {
                    if d.is_nan() || m.is_nan() {
                        f64::NAN
                    } else {
                        m.max(d)
                    }
                });
            let error = diff / (2f64.powf(self.order) - 1.0);
            let allowed = self.tolerance * dt / self.end;
            let factor = if error > 0.0 {
                (0.9 * (allowed / error).powf(1.0 / (self.order + 1.0))).clamp(0.2, 2.0)
            } else {
                2.0
            };
            let floor = MIN_FRACTION * self.end;
            // A step cut short to land on an output says nothing about the next one.
            let capped = dt >= max_dt;
            let proposed = (dt * factor).max(floor);
            // A NaN error (a failed step) is accepted, for the health check to name.
            if error <= allowed || dt <= floor || error.is_nan() {
                self.next = if capped {
                    self.next.max(proposed)
                } else {
                    proposed
                };
                return StepInfo {
                    dt,
                    dt_limit: full.dt_limit,
                };
            }
            self.inner.load(&self.before);
            self.next = proposed;
        }
    }

    fn rollback(&mut self) {
        self.inner.load(&self.before);
    }

    fn view(&self, t: f64) -> InterfaceView {
        self.inner.view(t)
    }

    fn health(&self, t: f64) -> Health {
        self.inner.health(t)
    }

    fn health_bounds(&self, t: f64) -> Option<HealthBounds> {
        self.inner.health_bounds(t)
    }

    fn save(&self, into: &mut Vec<f64>) {
        self.inner.save(into);
    }

    fn load(&mut self, from: &[f64]) {
        self.inner.load(from);
    }

    fn tracked(&self) -> Option<super::Tracked> {
        self.inner.tracked()
    }
    fn cells_left(&self) -> f64 {
        self.inner.cells_left()
    }
    fn front_events(&self) -> &[super::FrontEvent] {
        self.inner.front_events()
    }
    fn thickness(&self) -> &[f64] {
        self.inner.thickness()
    }
}
