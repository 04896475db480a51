//! The estimate: the fit's objective minimised over its free parameters, within their
//! bounds, by [`optimise::nelder_mead`] started at the grid's best point. Each point the
//! search asks for is a set of new runs, one per measured shape, made from the manifest's
//! run of that shape at the grid's best point with the free parameters changed (in
//! memory: they are not stored), and compared with the data exactly as the grid's runs.

use super::data::AreaPoint;
use super::evaluate::Evaluator;
use super::optimise::{self, nelder_mead};
use super::settings::{Bounded, Free, Objective, Scale, Settings};
use super::{shape_of, Comparison, FitError, FitOptions, PointErrors};
use crate::experiment::{registry, PlannedRun};
use crate::measured::{ErrorMap, Estimate, FreeEstimate};
use crate::store::StoredRun;
use std::collections::HashMap;

/// The free parameters: the settings', or the grid's (those it varies, over its extent,
/// on the scale its values are evenly spaced on).
pub fn free_parameters(s: &Settings, map: &ErrorMap) -> Vec<Bounded> {
    if let Some(list) = &s.free {
        return list.clone();
    }
    [
        (Free::DepletionRate, &map.depletion_rate),
        (Free::Diffusivity, &map.diffusivity),
    ]
    .into_iter()
    .filter_map(|(free, values)| {
        let (lower, upper) = (*values.first()?, *values.last()?);
        Bounded::new(free, lower, upper, spacing_of(values)).ok()
    })
    .collect()
}

/// `log` when the values are positive and evenly spaced in their logarithm but not in
/// themselves (a range with `spacing: log`), else `linear`.
pub fn spacing_of(values: &[f64]) -> Scale {
    let even = |v: Vec<f64>| {
        let steps: Vec<f64> = v.windows(2).map(|w| w[1] - w[0]).collect();
        let mean = steps.iter().sum::<f64>() / steps.len().max(1) as f64;
        steps.iter().all(|s| (s - mean).abs() <= 1e-6 * mean.abs())
    };
    let positive = values.iter().all(|&v| v > 0.0);
    if values.len() > 2
        && positive
        && even(values.iter().map(|v| v.ln()).collect())
        && !even(values.to_vec())
    {
        Scale::Log
    } else {
        Scale::Linear
    }
}

/// The runs whose parameters the search changes: for each pore of `pores`, the
/// manifest's run at the grid point `at` (indices into the map's A and D).
fn templates<'a>(
    planned: &'a [PlannedRun],
    runs: &[StoredRun],
    map: &ErrorMap,
    at: (usize, usize),
    pores: &[String],
) -> Result<Vec<&'a PlannedRun>, FitError> {
    let (a, d) = (map.depletion_rate[at.0], map.diffusivity[at.1]);
    pores
        .iter()
        .map(|shape| {
            let stored = runs
                .iter()
                .find(|r| {
                    &shape_of(r) == shape
                        && r.number(&registry::DEPLETION_RATE) == a
                        && r.number(&registry::DIFFUSIVITY) == d
                })
                .ok_or_else(|| FitError(format!("no run of `{shape}` at A = {a}, D = {d}")))?;
            planned.iter().find(|p| p.id == stored.id).ok_or_else(|| {
                FitError(format!(
                    "run {} of the result file is not one of the manifest's",
                    stored.id
                ))
            })
        })
        .collect()
}

/// The search's first simplex edge for `b`, in its unit range: the distance to the grid's
/// nearest other value where the grid varies it (a grid cell), else a tenth.
fn first_step(b: &Bounded, start: f64, map: &ErrorMap) -> f64 {
    let grid = match b.free {
        Free::DepletionRate => &map.depletion_rate,
        Free::Diffusivity => &map.diffusivity,
        Free::V0 => return 0.1,
    };
    let u0 = b.to_unit(start);
    grid.iter()
        .map(|&v| (b.to_unit(v.clamp(b.lower, b.upper)) - u0).abs())
        .filter(|&d| d > 1e-9)
        .fold(None, |m: Option<f64>, d| Some(m.map_or(d, |m| m.min(d))))
        .unwrap_or(0.1)
        .min(0.5)
}

/// The estimate, or `None` when nothing is free.
pub fn estimate(
    planned: &[PlannedRun],
    runs: &[StoredRun],
    data: &crate::measured::Measurements,
    map: &ErrorMap,
    s: &Settings,
    o: &FitOptions,
) -> Result<Option<Estimate>, FitError> {
    // The estimate alone is the first half of the one with its uncertainty.
    let alone = Settings {
        profile_points: 0,
        ..s.clone()
    };
    let e = super::profile::estimate_with_uncertainty(planned, runs, data, &[], map, &alone, o)?;
    Ok(e.map(|(e, _)| e))
}

/// The model at the free parameters' points for `comparison` (and for the `held` rows),
/// from the runs at the grid's best point; `None` when nothing is free.
pub(crate) fn evaluator<'a>(
    planned: &'a [PlannedRun],
    runs: &[StoredRun],
    map: &ErrorMap,
    s: &Settings,
    o: &'a FitOptions,
    comparison: &'a Comparison<'a>,
    held: &'a [AreaPoint],
) -> Result<Option<Evaluator<'a>>, FitError> {
    let free = free_parameters(s, map);
    if free.is_empty() {
        return Ok(None);
    }
    let grid_best = match s.objective {
        Objective::Epsilon => map.best,
        Objective::Likelihood => map.best_likelihood,
    }
    .ok_or_else(|| FitError("no grid point to start the estimate from".into()))?;
    let mut pores = map.shapes.clone();
    for h in held {
        if !pores.contains(&h.shape) {
            pores.push(h.shape.clone());
        }
    }
    let templates = templates(planned, runs, map, grid_best, &pores)?;
    Evaluator::new(pores, templates, free, comparison, held, o.jobs, &o.cancel).map(Some)
}

/// The estimate: the objective minimised from the grid's best point (or from `from`, the
/// free parameters' values, when given).
pub(crate) fn search(
    ev: &mut Evaluator,
    map: &ErrorMap,
    s: &Settings,
    from: Option<&[f64]>,
) -> Result<Estimate, FitError> {
    let started = std::time::Instant::now();
    let free = ev.free().to_vec();
    let physics0 = ev.template_physics().clone();
    let start: Vec<f64> = match from {
        Some(v) => v.to_vec(),
        None => free
            .iter()
            .map(|b| b.free.of(&physics0).clamp(b.lower, b.upper))
            .collect(),
    };
    // Every distinct point once, in the order first asked for (the projection onto the
    // bounds and the restart ask for some twice; the evaluator runs them once anyway).
    let mut seen: HashMap<Vec<u64>, (f64, Option<PointErrors>)> = HashMap::new();
    let mut trace: Vec<[f64; 4]> = Vec::new();
    let mut run_at = |values: &[f64]| -> (f64, Option<PointErrors>) {
        let key: Vec<u64> = values.iter().map(|v| v.to_bits()).collect();
        if let Some(hit) = seen.get(&key) {
            return *hit;
        }
        // Interrupted: no value, and nothing remembered (the search then ends at once,
        // each further point failing as fast).
        let Some(errors) = ev.errors(values) else {
            return (f64::NAN, None);
        };
        let errors = errors.ok();
        let value = errors.map_or(f64::NAN, |e| objective_of(s.objective, map.alpha, &e));
        let physics = |f: Free| {
            free.iter()
                .position(|b| b.free == f)
                .map_or_else(|| f.of(&physics0), |i| values[i])
        };
        trace.push([
            physics(Free::DepletionRate),
            physics(Free::Diffusivity),
            physics(Free::V0),
            value,
        ]);
        seen.insert(key, (value, errors));
        (value, errors)
    };
    let u0: Vec<f64> = free
        .iter()
        .zip(&start)
        .map(|(b, &v)| b.to_unit(v))
        .collect();
    // The start is the grid's point itself, not its round trip through the unit range,
    // so that the search's first runs are the grid's runs.
    let to_values = |u: &[f64]| -> Vec<f64> {
        free.iter()
            .zip(u)
            .zip(u0.iter().zip(&start))
            .map(|((b, &x), (&x0, &v0))| if x == x0 { v0 } else { b.from_unit(x) })
            .collect()
    };
    let step: Vec<f64> = free
        .iter()
        .zip(&start)
        .map(|(b, &v)| first_step(b, v, map))
        .collect();
    let start_value = run_at(&to_values(&u0)).0;
    let m = nelder_mead(
        |u| run_at(&to_values(u)).0,
        &u0,
        &step,
        &optimise::Options::default(),
    );
    let best = to_values(&m.x);
    let (value, errors) = run_at(&best);
    if ev.cancelled() {
        return Err(FitError(
            "the estimate was interrupted; the grid's maps are stored".into(),
        ));
    }
    let e = errors.ok_or_else(|| {
        FitError("the estimate's best point could not be compared with the data".into())
    })?;
    let evaluations = seen.len();
    let at = |f: Free| {
        free.iter()
            .position(|b| b.free == f)
            .map_or_else(|| f.of(&physics0), |i| best[i])
    };
    Ok(Estimate {
        objective: s.objective.name(),
        free: free
            .iter()
            .zip(&start)
            .zip(&best)
            .map(|((b, &start), &value)| FreeEstimate {
                name: b.free.name(),
                unit: b.free.unit(),
                lower: b.lower,
                upper: b.upper,
                scale: b.scale.name(),
                start,
                value,
            })
            .collect(),
        depletion_rate: at(Free::DepletionRate),
        diffusivity: at(Free::Diffusivity),
        v0: at(Free::V0),
        value,
        start_value,
        epsilon: objective_of(Objective::Epsilon, map.alpha, &e),
        neg2_log_likelihood: e.residuals.neg2_log_likelihood(),
        sigma_area: e.residuals.sigma_area(),
        sigma_distance: e.residuals.sigma_distance(),
        evaluations,
        converged: m.converged,
        seconds: started.elapsed().as_secs_f64(),
        trace,
        correction: None,
    })
}

/// The value the search minimises.
pub(crate) fn objective_of(o: Objective, alpha: f64, e: &PointErrors) -> f64 {
    match o {
        Objective::Epsilon => alpha * e.pta + e.kappa,
        Objective::Likelihood => e.residuals.neg2_log_likelihood(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_spacing_names_the_scale() {
        let log: Vec<f64> = (0..9).map(|i| 1e-6 * 10f64.powf(i as f64 / 2.0)).collect();
        assert_eq!(spacing_of(&log), Scale::Log);
        assert_eq!(spacing_of(&[0.04, 0.06, 0.08, 0.1, 0.12]), Scale::Linear);
        assert_eq!(spacing_of(&[1.0, 2.0]), Scale::Linear);
        assert_eq!(spacing_of(&[0.0, 1.0, 10.0]), Scale::Linear);
    }
}
