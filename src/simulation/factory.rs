//! The solver a spec asks for, built on its sampled initial shape (on one sector when the
//! scene is reduced), and the layout its diagnostics need.

use super::{symmetry_reduction, Reduction, RunSpec, Scheme};
use crate::geometry::{sample, sample_from, Grid, Substrate};
use crate::model::{Cartesian, Parameterisation, Polar};
use crate::numerics::boundary::Ends;
use crate::numerics::curve::{Curve, CurveSolver};
use crate::numerics::fd::Fd;
use crate::numerics::kt::Kt;
use crate::numerics::kt_hj::KtHj;
use crate::numerics::time_control::TimeControlled;
use crate::numerics::{Front, Solver, StartingCells};

/// The parameterisation of a run, for the diagnostics (the schemes are generic over it).
#[derive(Clone, Copy)]
pub(super) enum Param {
    Cartesian(Cartesian),
    Polar(Polar),
}

impl Param {
    pub(super) fn point(self, s: f64, r: f64) -> [f64; 2] {
        match self {
            Param::Cartesian(p) => p.point(s, r),
            Param::Polar(p) => p.point(s, r),
        }
    }
    pub(super) fn area_density(self, r0: f64, r: f64) -> f64 {
        match self {
            Param::Cartesian(p) => p.area_density(r0, r),
            Param::Polar(p) => p.area_density(r0, r),
        }
    }
    pub(super) fn wrap(self, q: [f64; 2], turns: f64) -> [f64; 2] {
        match self {
            Param::Cartesian(p) => p.wrap(q, turns),
            Param::Polar(p) => p.wrap(q, turns),
        }
    }
}

/// The grid and parameterisation facts diagnostics need, without the scheme.
pub(crate) struct Layout {
    pub(super) grid: Grid,
    pub(super) s: Vec<f64>,
    pub(super) r0: Vec<f64>,
    pub(super) param: Param,
    pub(super) centre: [f64; 2],
    /// How the solver's sector unfolds into the whole interface.
    pub(super) reduction: Reduction,
}

impl Layout {
    pub(super) fn polar(&self) -> bool {
        matches!(self.param, Param::Polar(_))
    }
}

/// Build the scheme a spec asks for, on its sampled initial shape: on one sector of
/// [`symmetry_reduction`] when the scene is reduced, while the layout (for the recorded
/// outputs) always describes the whole interface.
pub(super) fn build(spec: &RunSpec) -> (Box<dyn Solver>, Layout) {
    if spec.numerics.scheme == Scheme::Curve {
        return build_curve(spec);
    }
    let shape = spec.substrate.shape().expect(
        "kt and fd run a graph h(x) or R(θ) (an outline that is none is refused when read)",
    );
    let reduction = symmetry_reduction(spec);
    let factor = reduction.factor();
    let full = Grid::new(spec.numerics.cells, shape.period());
    let grid = Grid::new(spec.numerics.cells / factor, shape.period() / factor as f64);
    let origin = reduction.offset as f64 * full.ds;
    let mut init = sample_from(shape, &grid, origin);
    if spec.numerics.starting_cells == StartingCells::Exact {
        init = init.with_arcs(shape, &grid, origin);
    }
    let ends = if reduction.mirror {
        Ends::Mirror
    } else {
        Ends::Periodic
    };
    let (solver, param) = match &spec.substrate {
        Substrate::Trench(_) => {
            let p = Cartesian {
                period: grid.period,
            };
            let whole = Cartesian {
                period: full.period,
            };
            (make(p, spec, &grid, &init, ends), Param::Cartesian(whole))
        }
        Substrate::Pore(_) | Substrate::Outline(_) => {
            let p = Polar {
                period: grid.period,
            };
            (
                make(p, spec, &grid, &init, ends),
                Param::Polar(Polar::WHOLE),
            )
        }
    };
    let solver: Box<dyn Solver> = match spec.numerics.time_tolerance {
        None => solver,
        Some(tolerance) => {
            let order = spec.numerics.order();
            Box::new(TimeControlled::new(solver, tolerance, spec.time.end, order))
        }
    };
    let r0 = if factor == 1 {
        init.r
    } else {
        sample(shape, &full).r
    };
    let layout = Layout {
        s: full.centres(),
        grid: full,
        r0,
        param,
        centre: shape.centre(),
        reduction,
    };
    (solver, layout)
}

/// `curve` on the pore's boundary: `cells` points, every corner among them. Its layout
/// is a grid of as many cells over one turn, which is how its sums are scaled
/// ([`CurveSolver`]); its points come from the solver ([`Solver::tracked`]).
fn build_curve(spec: &RunSpec) -> (Box<dyn Solver>, Layout) {
    let n = spec.numerics.cells;
    let (points, centre) = match &spec.substrate {
        Substrate::Pore(shape) => (shape.boundary(n), crate::geometry::Shape::centre(shape)),
        Substrate::Outline(o) => (o.outline.resampled(n), o.outline.centroid()),
        Substrate::Trench(_) => {
            panic!("scheme `curve` runs pores only (refused when the manifest is read)")
        }
    };
    let points =
        points.expect("enough points for every corner (checked when the manifest is read)");
    let curve = Curve::new(&points, spec.physics.clone())
        .expect("a pore boundary runs counter-clockwise about its void");
    let radius = (curve.state().area() / std::f64::consts::PI).sqrt();
    let grid = Grid::new(n, std::f64::consts::TAU);
    let layout = Layout {
        s: grid.centres(),
        grid,
        r0: vec![radius; n],
        param: Param::Polar(Polar::WHOLE),
        centre,
        reduction: super::Reduction::NONE,
    };
    let closure = radius * spec.numerics.closure_fraction;
    (
        Box::new(CurveSolver::new(curve, layout.centre, closure)),
        layout,
    )
}

fn make<P: Parameterisation>(
    p: P,
    spec: &RunSpec,
    grid: &Grid,
    init: &crate::geometry::Sampled,
    ends: Ends,
) -> Box<dyn Solver> {
    // An auto spec reaches here only through `plan`'s cost model: its starting point.
    match spec.numerics.scheme {
        Scheme::Kt | Scheme::Auto { .. } if spec.numerics.front == Front::HamiltonJacobi => {
            Box::new(
                KtHj::new(
                    p,
                    spec.physics.clone(),
                    grid.clone(),
                    init,
                    spec.numerics.integrator,
                )
                .with_limiter(spec.numerics.limiter)
                .with_ends(ends),
            )
        }
        Scheme::Kt | Scheme::Auto { .. } => Box::new(
            Kt::new(
                p,
                spec.physics.clone(),
                grid.clone(),
                init,
                spec.numerics.integrator,
            )
            .with_limiter(spec.numerics.limiter)
            .with_ends(ends),
        ),
        Scheme::Fd => Box::new(Fd::new(p, spec.physics.clone(), grid.clone(), init)),
        Scheme::Curve => unreachable!("curve is built by build_curve"),
    }
}
