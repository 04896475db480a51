//! A bounded Nelder–Mead simplex search on the unit cube `[0, 1]^n`, the space each free
//! parameter is mapped to between its bounds (linearly or in its logarithm,
//! [`super::settings::Bounded`]).
//!
//! Why this method: each evaluation is a set of simulations whose outputs move with the
//! adaptive time step, and the paper's ε has absolute values in it, so the objective is
//! neither smooth nor cheap to differentiate; with one to three parameters a
//! derivative-free simplex needs a few tens of evaluations. Why our own: the crates'
//! Nelder–Mead (argmin's) has no bounds either, so the map to the unit cube is needed
//! regardless, and the method is a page that its tests pin down here. Bounds are kept by
//! projecting every trial point onto the cube, so no point outside is ever evaluated;
//! a simplex that a projection flattened onto a face can stall there, so the search is
//! restarted once from its minimum with a fresh simplex.

/// Where a search stopped.
#[derive(Clone, Debug, PartialEq)]
pub struct Minimum {
    /// The best point found, in the unit cube.
    pub x: Vec<f64>,
    pub value: f64,
    /// Calls of the objective: within the budget but for the last iteration's (at most
    /// n + 1 more).
    pub evaluations: usize,
    /// The simplex shrank below the tolerance (rather than the evaluation budget ending).
    pub converged: bool,
}

/// When a search stops.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Largest distance (max norm, unit cube) of a vertex from the best one at which the
    /// simplex counts as converged.
    pub x_tolerance: f64,
    pub max_evaluations: usize,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            // A thousandth of each range: far below a grid cell (an eighth of the range
            // on the shipped 9-point grids) and above the objective's step-size noise.
            x_tolerance: 1e-3,
            max_evaluations: 200,
        }
    }
}

fn project(x: &mut [f64]) {
    for v in x {
        *v = v.clamp(0.0, 1.0);
    }
}

/// NaN (a failed evaluation) ranks as the worst value.
fn rank(v: f64) -> f64 {
    if v.is_nan() {
        f64::INFINITY
    } else {
        v
    }
}

/// Minimise `f` over the unit cube from `start`, the first simplex's edges `step` along
/// each axis (towards the cube's inside where a step would leave it).
pub fn nelder_mead(
    mut f: impl FnMut(&[f64]) -> f64,
    start: &[f64],
    step: &[f64],
    o: &Options,
) -> Minimum {
    let mut evaluations = 0;
    let mut eval = |x: &[f64]| {
        evaluations += 1;
        rank(f(x))
    };
    let mut x0 = start.to_vec();
    project(&mut x0);
    let first = search(&mut eval, &x0, None, step, o, o.max_evaluations);
    let used = first.evaluations;
    if used >= o.max_evaluations {
        return Minimum {
            evaluations,
            converged: false,
            ..first
        };
    }
    // The restart: a fresh simplex about the minimum, to leave a face the first simplex
    // was flattened onto by the projection.
    let second = search(
        &mut eval,
        &first.x,
        Some(first.value),
        step,
        o,
        o.max_evaluations - used,
    );
    let (best, converged) = if second.value < first.value {
        (second.x, second.converged)
    } else {
        (first.x, first.converged && second.converged)
    };
    Minimum {
        value: second.value.min(first.value),
        x: best,
        evaluations,
        converged,
    }
}

/// One simplex search within `budget` evaluations (`at_start`: the start's value when
/// known).
fn search(
    eval: &mut impl FnMut(&[f64]) -> f64,
    start: &[f64],
    at_start: Option<f64>,
    step: &[f64],
    o: &Options,
    budget: usize,
) -> Minimum {
    let n = start.len();
    let mut used = 0;
    let mut value = |x: &[f64], used: &mut usize| {
        *used += 1;
        eval(x)
    };
    let f0 = match at_start {
        Some(v) => v,
        None => value(start, &mut used),
    };
    let mut simplex: Vec<(Vec<f64>, f64)> = vec![(start.to_vec(), f0)];
    for i in 0..n {
        let mut x = start.to_vec();
        let h = step[i].abs().max(o.x_tolerance);
        x[i] = if x[i] + h <= 1.0 { x[i] + h } else { x[i] - h };
        project(&mut x);
        let v = value(&x, &mut used);
        simplex.push((x, v));
    }
    let mut converged = false;
    loop {
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        let size = simplex[1..]
            .iter()
            .flat_map(|(x, _)| x.iter().zip(&simplex[0].0).map(|(a, b)| (a - b).abs()))
            .fold(0.0, f64::max);
        if size <= o.x_tolerance {
            converged = true;
            break;
        }
        if used >= budget {
            break;
        }
        let worst = simplex[n].clone();
        let centroid: Vec<f64> = (0..n)
            .map(|j| simplex[..n].iter().map(|(x, _)| x[j]).sum::<f64>() / n as f64)
            .collect();
        let towards = |t: f64, from: &[f64]| {
            let mut x: Vec<f64> = centroid
                .iter()
                .zip(from)
                .map(|(c, w)| c + t * (w - c))
                .collect();
            project(&mut x);
            x
        };
        // Reflection, expansion, contraction (outside, inside), shrink: coefficients
        // 1, 2, 1/2, 1/2 (the method's usual ones).
        let xr = towards(-1.0, &worst.0);
        let fr = value(&xr, &mut used);
        if fr < simplex[0].1 {
            let xe = towards(-2.0, &worst.0);
            let fe = value(&xe, &mut used);
            simplex[n] = if fe < fr { (xe, fe) } else { (xr, fr) };
            continue;
        }
        if fr < simplex[n - 1].1 {
            simplex[n] = (xr, fr);
            continue;
        }
        let (xc, fc) = if fr < worst.1 {
            let xc = towards(-0.5, &worst.0);
            let fc = value(&xc, &mut used);
            (xc, fc)
        } else {
            let xc = towards(0.5, &worst.0);
            let fc = value(&xc, &mut used);
            (xc, fc)
        };
        if fc < fr.min(worst.1) {
            simplex[n] = (xc, fc);
            continue;
        }
        let best = simplex[0].0.clone();
        for vertex in simplex.iter_mut().skip(1) {
            let mut x: Vec<f64> = best
                .iter()
                .zip(&vertex.0)
                .map(|(b, v)| b + 0.5 * (v - b))
                .collect();
            project(&mut x);
            let v = value(&x, &mut used);
            *vertex = (x, v);
        }
    }
    simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
    let (x, value) = simplex.swap_remove(0);
    Minimum {
        x,
        value,
        evaluations: used,
        converged,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quadratic(centre: Vec<f64>) -> impl Fn(&[f64]) -> f64 {
        move |x: &[f64]| {
            x.iter()
                .zip(&centre)
                .enumerate()
                .map(|(i, (a, c))| (i as f64 + 1.0) * (a - c).powi(2))
                .sum()
        }
    }

    #[test]
    fn finds_an_interior_minimum_to_the_tolerance() {
        for centre in [vec![0.37], vec![0.61, 0.23], vec![0.3, 0.8, 0.55]] {
            let n = centre.len();
            let m = nelder_mead(
                quadratic(centre.clone()),
                &vec![0.9; n],
                &vec![0.125; n],
                &Options::default(),
            );
            assert!(m.converged, "{m:?}");
            for (x, c) in m.x.iter().zip(&centre) {
                assert!((x - c).abs() < 2e-3, "{m:?} vs {centre:?}");
            }
            assert!(m.evaluations < 200, "{}", m.evaluations);
        }
    }

    /// A minimum beyond a face: the search ends on the face, at the constrained minimum,
    /// and never evaluates outside the cube.
    #[test]
    fn a_minimum_outside_the_cube_ends_on_its_face_and_never_leaves_it() {
        let f = quadratic(vec![1.4, 0.3]);
        let mut outside = 0;
        let m = nelder_mead(
            |x: &[f64]| {
                outside += x.iter().filter(|v| !(0.0..=1.0).contains(*v)).count();
                f(x)
            },
            &[0.5, 0.5],
            &[0.125, 0.125],
            &Options::default(),
        );
        assert_eq!(outside, 0);
        assert_eq!(m.x[0], 1.0);
        assert!((m.x[1] - 0.3).abs() < 2e-3, "{m:?}");
    }

    /// Rosenbrock's valley, (1, 1) mapped to (0.75, 0.75) of the cube.
    #[test]
    fn follows_a_curved_valley() {
        let rosenbrock = |u: &[f64]| {
            let (x, y) = (4.0 * u[0] - 2.0, 4.0 * u[1] - 2.0);
            (1.0 - x).powi(2) + 100.0 * (y - x * x).powi(2)
        };
        let o = Options {
            x_tolerance: 1e-5,
            max_evaluations: 2000,
        };
        let m = nelder_mead(rosenbrock, &[0.2, 0.6], &[0.1, 0.1], &o);
        assert!(
            (m.x[0] - 0.75).abs() < 1e-3 && (m.x[1] - 0.75).abs() < 1e-3,
            "{m:?}"
        );
    }

    #[test]
    fn failed_evaluations_rank_last_and_the_budget_is_kept() {
        // NaN beyond 0.5 in x: the minimum at 0.7 is out of reach, 0.5 is the best.
        let f = |x: &[f64]| {
            if x[0] > 0.5 {
                f64::NAN
            } else {
                (x[0] - 0.7).powi(2)
            }
        };
        let m = nelder_mead(f, &[0.1], &[0.125], &Options::default());
        assert!(m.value.is_finite() && (m.x[0] - 0.5).abs() < 2e-3, "{m:?}");
        let o = Options {
            x_tolerance: 1e-12,
            max_evaluations: 30,
        };
        let m = nelder_mead(quadratic(vec![0.4, 0.6]), &[0.0, 0.0], &[0.1, 0.1], &o);
        assert!(!m.converged);
        assert!(m.evaluations <= 30 + 3, "{}", m.evaluations);
    }
}
