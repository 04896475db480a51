//! The time stepping both finite-volume fronts share (`kt`, `kt_hj`): the state and its
//! copy for a rollback, the explicit Runge–Kutta step or the IMEX step, and the step
//! size from the right-hand side's speeds. A [`Discretisation`] says what the state
//! means; the [`Driver`] steps it.

use super::boundary::Ends;
use super::imex::{self, Matrix};
use super::integrators::{advance, Integrator, Stages};
use super::{Health, HealthBounds, InterfaceView, Solver, StepInfo, StepPolicy};
use crate::model::Physics;

/// Largest step, as a fraction of `r / |r_t|`, so a closing pore is resolved in time
/// rather than stepped through zero radius.
const SOURCE_FRACTION: f64 = 0.1;

/// Speeds that bound the stable step, gathered while evaluating the right-hand side.
#[derive(Clone, Copy, Debug, Default)]
pub struct Speeds {
    /// Largest local wave speed at a face, `max(spectral radius) + |drift|`.
    pub wave: f64,
    /// Largest `D/g²` at a face.
    pub diffusion: f64,
    /// Largest `|r_t| / |r|`.
    pub source: f64,
    /// Largest coefficient of the curvature diffusion a smooth secretion law adds to the
    /// front (`|dkf/dkappa| |eta| / g³`, per unit `s`²); explicit in every integrator.
    pub secretion: f64,
}

/// `(stability, accuracy)` limits of the step for the speeds of a right-hand side.
pub fn step_limits(sp: Speeds, ds: f64) -> (f64, f64) {
    // Forward Euler on the minmod KT scheme is TVD up to a Courant number of 1/2;
    // central explicit diffusion is stable up to D dt/Δs² = 1/2. The sum of rates
    // bounds the combined operator.
    let stability = 1.0 / (2.0 * sp.wave / ds + 2.0 * (sp.diffusion + sp.secretion) / (ds * ds));
    let accuracy = if sp.source > 0.0 {
        SOURCE_FRACTION / sp.source
    } else {
        f64::INFINITY
    };
    (stability, accuracy)
}

/// Which part of the right-hand side to evaluate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Part {
    Whole,
    /// Without cell diffusion: IMEX's explicit part.
    Hyperbolic,
}

/// The physics of a run and of its hyperbolic part (the same with D = 0, IMEX's
/// explicit part), so that a right-hand side can evaluate either.
#[derive(Clone, Debug)]
pub struct PhysicsParts {
    pub whole: Physics,
    hyperbolic: Physics,
}

impl PhysicsParts {
    pub fn new(whole: Physics) -> Self {
        let hyperbolic = Physics {
            diffusivity: 0.0,
            ..whole.clone()
        };
        PhysicsParts { whole, hyperbolic }
    }
    pub fn of(&self, part: Part) -> &Physics {
        match part {
            Part::Whole => &self.whole,
            Part::Hyperbolic => &self.hyperbolic,
        }
    }
}

/// A finite-volume discretisation of the model on one grid: what its state holds and its
/// right-hand side.
pub trait Discretisation: Send {
    /// Cell width `Δs`.
    fn ds(&self) -> f64;
    /// Cells of the grid.
    fn cells(&self) -> usize;
    /// Where the cell block (`zeta`) starts in the state; it runs to the end, and the
    /// thickness `r` is the state's first block.
    fn zeta_start(&self) -> usize;
    fn ends(&self) -> Ends;
    /// `du = L(t, u)`, or its hyperbolic part, and the speeds that bound the step at `u`.
    fn rhs_and_speeds(&mut self, t: f64, u: &[f64], du: &mut [f64], part: Part) -> Speeds;
    /// The same `du` without the speeds, for the stages after a step's first: no step size
    /// is chosen from them, so their reductions would be wasted.
    fn rhs(&mut self, t: f64, u: &[f64], du: &mut [f64], part: Part);
    /// The parabolic operator on the cells at the geometry of `u` (see [`imex`]).
    fn parabolic_matrix(&mut self, u: &[f64], m: &mut Matrix);
    fn view(&self, u: &[f64], t: f64) -> InterfaceView;
    fn health(&self, u: &[f64], t: f64) -> Health;
    /// Cheaper bounds on [`Discretisation::health`] (see [`HealthBounds`]), if any.
    fn health_bounds(&self, _u: &[f64], _t: f64) -> Option<HealthBounds> {
        None
    }
}

/// A discretisation with its state, stepped by one integrator.
pub struct Driver<D> {
    pub(crate) d: D,
    pub(crate) integrator: Integrator,
    pub(crate) u: Vec<f64>,
    prev: Vec<f64>,
    du: Vec<f64>,
    stages: Stages,
    imex: imex::Buffers,
}

impl<D: Discretisation> Driver<D> {
    pub(crate) fn from_state(d: D, u: Vec<f64>, integrator: Integrator) -> Self {
        Driver {
            d,
            integrator,
            prev: u.clone(),
            du: vec![0.0; u.len()],
            u,
            stages: Stages::default(),
            imex: imex::Buffers::default(),
        }
    }
}

impl<D: Discretisation> Solver for Driver<D> {
    fn step(&mut self, t: f64, policy: StepPolicy, max_dt: f64) -> StepInfo {
        if self.integrator == Integrator::ImexSsp2 {
            return imex::step(
                &mut self.d,
                &mut self.imex,
                &mut self.u,
                &mut self.prev,
                t,
                policy,
                max_dt,
            );
        }
        let sp = self.d.rhs_and_speeds(t, &self.u, &mut self.du, Part::Whole);
        let (stability, accuracy) = step_limits(sp, self.d.ds());
        let dt = match policy {
            StepPolicy::Adaptive { safety } => (safety * stability).min(accuracy),
            StepPolicy::Fixed { dt } => dt,
        }
        .min(max_dt);
        let d = &mut self.d;
        advance(
            self.integrator,
            t,
            dt,
            &self.u,
            &self.du,
            &mut self.prev,
            &mut self.stages,
            |t, u, du| {
                d.rhs(t, u, du, Part::Whole);
            },
        );
        // The new state is in `prev`: swap, so `prev` holds the old one for a rollback.
        std::mem::swap(&mut self.u, &mut self.prev);
        StepInfo {
            dt,
            dt_limit: stability,
        }
    }

    fn rollback(&mut self) {
        std::mem::swap(&mut self.u, &mut self.prev);
    }

    fn view(&self, t: f64) -> InterfaceView {
        self.d.view(&self.u, t)
    }

    fn health(&self, t: f64) -> Health {
        self.d.health(&self.u, t)
    }

    fn health_bounds(&self, t: f64) -> Option<HealthBounds> {
        self.d.health_bounds(&self.u, t)
    }

    fn save(&self, into: &mut Vec<f64>) {
        into.clear();
        into.extend_from_slice(&self.u);
    }

    fn load(&mut self, from: &[f64]) {
        self.u.copy_from_slice(from);
    }

    fn thickness(&self) -> &[f64] {
        &self.u[..self.d.cells()]
    }
}
