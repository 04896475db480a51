//! The estimate's uncertainty (docs/fitting.md, "Uncertainty"): the profile likelihood
//! of each free parameter, its 95 % interval by the χ²₁ threshold, and predictions of
//! held-out areas with intervals.
//!
//! A profile fixes one parameter at a sequence of values walked out from the estimate on
//! each side, and at each re-optimises the other free parameters (bounded Nelder–Mead in
//! the unit cube, warm-started from the neighbouring point). The walk's step comes from
//! probes of the profile's curvature, so that about half the points of a side fall
//! inside the interval; a side ends once it has its share of points and has crossed
//! `min + 3.841`, or at the parameter's bound (the interval is then open on that side).
//! A side that crossed within fewer than half its share (a profile far from quadratic)
//! gets that many more points between the estimate and the crossing.
//! The interval's ends are the crossings, linear between the points either side on the
//! parameter's scale.
//!
//! The prediction of a held-out area is the range of the model's over the parameter sets
//! inside the profiles' intervals (each profile's points inside its interval, its ends
//! interpolated like the interval's, and the estimate), widened by ± z σ̂_A for a new
//! observation's noise.

use super::data::AreaPoint;
use super::discretisation;
use super::estimate::{evaluator, search};
use super::evaluate::Evaluator;
use super::optimise::{self, nelder_mead};
use super::settings::{Bounded, Objective, Settings};
use super::{compared_traces, Comparison, FitError, FitOptions, PointErrors};
use crate::experiment::PlannedRun;
use crate::measured::{
    Correction, ErrorMap, Estimate, IntervalEnd, Measurements, Predicted, Prediction, Profile,
    Uncertainty,
};
use crate::store::StoredRun;
use std::collections::HashSet;

/// χ²₁ at 0.95: the 95 % interval of one parameter is where −2 log L is within this of
/// its minimum.
pub const CHI2_1_95: f64 = 3.841_458_820_694_124;
/// The standard normal's 0.975 quantile: a prediction interval is the band ± this σ̂_A.
pub const Z_975: f64 = 1.959_963_984_540_054;

/// First curvature probe's distance from the estimate (unit range); each further probe is
/// 4 times as far, until −2 log L has risen by at least [`PROBE_RISE`].
const PROBE: f64 = 0.02;
const PROBE_RISE: f64 = 0.5;
/// A side's points at most, in units of its share.
const SIDE_BUDGET: usize = 4;

/// A profile point as walked.
#[derive(Clone, Debug)]
struct Point {
    /// The profiled parameter's unit coordinate.
    u: f64,
    /// Every free parameter's value.
    values: Vec<f64>,
    value: f64,
    errors: Option<PointErrors>,
    converged: bool,
}

/// The estimate, and its uncertainty when the settings ask for profiles (under the
/// likelihood) or hold data out; `None` when nothing is free. `held` are the held-out
/// areas (`data` has none of them).
pub fn estimate_with_uncertainty(
    planned: &[PlannedRun],
    runs: &[StoredRun],
    data: &Measurements,
    held: &[AreaPoint],
    map: &ErrorMap,
    s: &Settings,
    o: &FitOptions,
) -> Result<Option<(Estimate, Option<Uncertainty>)>, FitError> {
    let traces = compared_traces(data, o);
    let comparison = Comparison {
        data,
        shapes: &map.shapes,
        traces: &traces,
        kappa_window: o.kappa_window,
    };
    let Some(mut ev) = evaluator(planned, runs, map, s, o, &comparison, held)? else {
        return Ok(None);
    };
    let mut e = search(&mut ev, map, s, None)?;
    if s.refine > 1 {
        e = corrected(&mut ev, map, s, e)?;
    }
    let profiling = s.objective == Objective::Likelihood && s.profile_points > 0;
    if !profiling && held.is_empty() {
        return Ok(Some((e, None)));
    }
    match uncertainty(&mut ev, &e, held, s) {
        Ok(u) => Ok(Some((e, Some(u)))),
        // Interrupted during the profiles or predictions: the estimate is kept.
        Err(_) if ev.cancelled() => Ok(Some((e, None))),
        Err(err) => Err(err),
    }
}

/// The estimate `e` searched again with the residuals corrected to runs `s.refine`× finer,
/// the correction made [`discretisation::ROUNDS`] times, each at the estimate before it.
fn corrected(
    ev: &mut Evaluator,
    map: &ErrorMap,
    s: &Settings,
    mut e: Estimate,
) -> Result<Estimate, FitError> {
    let values = |e: &Estimate| -> Vec<f64> { e.free.iter().map(|f| f.value).collect() };
    let started = std::time::Instant::now();
    let first_seconds = e.seconds;
    let mut record = Correction::new(s.refine, values(&e));
    for _ in 0..discretisation::ROUNDS {
        match discretisation::correct(ev, &values(&e), s.refine, &mut record) {
            None => {
                return Err(FitError(
                    "the estimate was interrupted; the grid's maps are stored".into(),
                ))
            }
            Some(Err(why)) => {
                return Err(FitError(format!(
                    "the runs {}× finer at the estimate could not be compared with the data ({}): correct with a smaller fit.refine, or none",
                    s.refine,
                    why.name()
                )))
            }
            Some(Ok(())) => {}
        }
        let start = values(&e);
        let again = search(ev, map, s, Some(&start))?;
        // The grid's start stays the estimate's start; the evaluations, their trace (each
        // round's points under its own correction) and the time are the whole search's.
        let starts: Vec<f64> = e.free.iter().map(|f| f.start).collect();
        let (start_value, mut trace) = (e.start_value, std::mem::take(&mut e.trace));
        trace.extend_from_slice(&again.trace);
        e = again;
        for (f, s0) in e.free.iter_mut().zip(starts) {
            f.start = s0;
        }
        e.start_value = start_value;
        e.evaluations = trace.len();
        e.trace = trace;
    }
    e.seconds = first_seconds + started.elapsed().as_secs_f64();
    e.correction = Some(record);
    Ok(e)
}

/// The profiles of the estimate `e` (when asked for), and the predictions of `held`.
fn uncertainty(
    ev: &mut Evaluator,
    e: &Estimate,
    held: &[AreaPoint],
    s: &Settings,
) -> Result<Uncertainty, FitError> {
    let profiling = s.objective == Objective::Likelihood && s.profile_points > 0;
    let started = std::time::Instant::now();
    let best: Vec<f64> = e.free.iter().map(|f| f.value).collect();
    let mut walked = Vec::new();
    if profiling {
        for i in 0..best.len() {
            walked.push(walk(ev, i, &best, e.value, s.profile_points)?);
        }
    }
    let minimum = walked
        .iter()
        .flat_map(|(p, _)| p.iter().map(|q| q.value))
        .filter(|v| !v.is_nan())
        .fold(e.value, f64::min);
    let free = ev.free().to_vec();
    let mut profiles = Vec::new();
    let mut sets: Vec<Set> = vec![Set::One(best.clone())];
    for (i, (points, evaluations)) in walked.iter().enumerate() {
        let (profile, inside) = summarise(&free, i, points, *evaluations, e, minimum);
        profiles.push(profile);
        sets.extend(inside);
    }
    let prediction = if held.is_empty() {
        None
    } else {
        Some(predict(ev, &sets, e.sigma_area)?)
    };
    let stats = ev.stats();
    Ok(Uncertainty {
        threshold: CHI2_1_95,
        estimate_value: e.value,
        minimum,
        profiles,
        prediction,
        runs_asked: stats.asked,
        runs_computed: stats.computed,
        cache_hits: stats.hits,
        seconds: started.elapsed().as_secs_f64(),
    })
}

/// The values of the unit point `u`, the estimate's own values where `u` is the
/// estimate's coordinate (so that its runs are the estimate's, from the cache).
fn values_of(free: &[Bounded], u: &[f64], best: &[f64], best_u: &[f64]) -> Vec<f64> {
    free.iter()
        .zip(u)
        .zip(best.iter().zip(best_u))
        .map(|((b, &x), (&v, &x0))| if x == x0 { v } else { b.from_unit(x) })
        .collect()
}

fn interrupted() -> FitError {
    FitError("the profiles were interrupted".into())
}

/// −2 log L at `values` (NaN: not comparable), or `None` when interrupted.
fn likelihood_at(ev: &mut Evaluator, values: &[f64]) -> Option<(f64, Option<PointErrors>)> {
    let errors = ev.errors(values)?.ok();
    Some((
        errors.map_or(f64::NAN, |e| e.residuals.neg2_log_likelihood()),
        errors,
    ))
}

/// Where the next profile point's search starts: this point's optimum on the unit cube,
/// the profiled parameter `i` at `u`.
fn warm_start(free: &[Bounded], p: &Point, i: usize, u: f64) -> Vec<f64> {
    let mut warm: Vec<f64> = free
        .iter()
        .zip(&p.values)
        .map(|(b, &v)| b.to_unit(v))
        .collect();
    warm[i] = u;
    warm
}

/// Parameter `i` fixed at unit coordinate `ui`, the others re-optimised from `warm` (the
/// neighbouring point's unit coordinates); `step` is the walk's step, which sets the
/// re-optimisation's first simplex and tolerance.
#[allow(clippy::too_many_arguments)]
fn point_at(
    ev: &mut Evaluator,
    i: usize,
    ui: f64,
    warm: &[f64],
    step: f64,
    best: &[f64],
    best_u: &[f64],
    asked: &mut HashSet<Vec<u64>>,
) -> Result<Point, FitError> {
    let free = ev.free().to_vec();
    let n = free.len();
    let assemble = |x: &[f64]| -> Vec<f64> {
        let mut u = Vec::with_capacity(n);
        u.extend_from_slice(&x[..i]);
        u.push(ui);
        u.extend_from_slice(&x[i..]);
        u
    };
    let others: Vec<f64> = (0..n).filter(|&j| j != i).map(|j| warm[j]).collect();
    let mut stopped = false;
    let (x, converged) = if others.is_empty() {
        (Vec::new(), true)
    } else {
        let o = optimise::Options {
            x_tolerance: (step / 10.0).clamp(1e-4, 1e-3),
            max_evaluations: 150,
        };
        let steps = vec![(2.0 * step).clamp(0.01, 0.1); others.len()];
        let m = nelder_mead(
            |x| {
                let values = values_of(&free, &assemble(x), best, best_u);
                asked.insert(values.iter().map(|v| v.to_bits()).collect());
                match likelihood_at(ev, &values) {
                    Some((v, _)) => v,
                    None => {
                        stopped = true;
                        f64::NAN
                    }
                }
            },
            &others,
            &steps,
            &o,
        );
        (m.x, m.converged)
    };
    let u = assemble(&x);
    let values = values_of(&free, &u, best, best_u);
    asked.insert(values.iter().map(|v| v.to_bits()).collect());
    let (value, errors) = likelihood_at(ev, &values).ok_or_else(interrupted)?;
    if stopped || ev.cancelled() {
        return Err(interrupted());
    }
    Ok(Point {
        u: ui,
        values,
        value,
        errors,
        converged,
    })
}

/// Walk parameter `i`'s profile out from the estimate `best` (−2 log L `at_best`) on both
/// sides: the points, sorted by the parameter, and how many distinct points it asked for.
fn walk(
    ev: &mut Evaluator,
    i: usize,
    best: &[f64],
    at_best: f64,
    points: usize,
) -> Result<(Vec<Point>, usize), FitError> {
    let free = ev.free().to_vec();
    let best_u: Vec<f64> = free.iter().zip(best).map(|(b, &v)| b.to_unit(v)).collect();
    let c = best_u[i];
    let share = points / 2;
    let mut asked = HashSet::new();
    let centre_errors = ev.errors(best).ok_or_else(interrupted)?.ok();
    let mut out = vec![Point {
        u: c,
        values: best.to_vec(),
        value: at_best,
        errors: centre_errors,
        converged: true,
    }];
    // Probes of the curvature, towards the side with room.
    let dir = if c + PROBE <= 1.0 { 1.0 } else { -1.0 };
    let mut delta = PROBE;
    let mut width = None;
    loop {
        let p = point_at(
            ev,
            i,
            c + dir * delta,
            &best_u,
            delta,
            best,
            &best_u,
            &mut asked,
        )?;
        let rise = p.value - at_best;
        out.push(p);
        let further = c + dir * 4.0 * delta;
        if rise.is_nan() {
            break;
        }
        if rise >= PROBE_RISE || !(0.0..=1.0).contains(&further) {
            if rise > 0.0 {
                // −2 log L ≈ at_best + rise (x/delta)²: the threshold at this distance.
                width = Some(delta * (CHI2_1_95 / rise).sqrt());
            }
            break;
        }
        delta *= 4.0;
    }
    // A quarter more than the interval's half-width over the share of points: the
    // crossing falls near the share's end.
    let step = width.map_or(1.0 / share as f64, |w| {
        (1.25 * w / share as f64).clamp(1e-4, 1.0 / share as f64)
    });
    for side in [-1.0, 1.0] {
        let bound = if side > 0.0 { 1.0 } else { 0.0 };
        let room = (bound - c).abs();
        if room == 0.0 {
            continue;
        }
        let mut h = if share as f64 * step >= room {
            room / share as f64
        } else {
            step
        };
        let (mut u, mut warm) = (c, best_u.clone());
        let mut crossed = false;
        for j in 1..=SIDE_BUDGET * share {
            u += side * h;
            let last = side * (u - bound) >= -1e-12;
            if last {
                u = bound;
            }
            let p = point_at(ev, i, u, &warm, h, best, &best_u, &mut asked)?;
            let rise = p.value - at_best;
            warm = warm_start(&free, &p, i, u);
            out.push(p);
            crossed |= rise >= CHI2_1_95;
            if rise.is_nan() || last || (j >= share && crossed) {
                break;
            }
            // Past its share without crossing: widen the step, to reach the crossing or
            // the bound within the budget.
            if j >= share {
                h *= 1.5;
            }
        }
    }
    // A side whose crossing came within fewer than half its share of points (the
    // probes misjudged a profile that is not quadratic): more points between the
    // estimate and the crossing, so that the interval's end and the predictions' band
    // rest on points inside it.
    let inside_wanted = share / 2;
    for side in [-1.0, 1.0] {
        let mut outward: Vec<&Point> = out.iter().filter(|p| side * (p.u - c) > 0.0).collect();
        outward.sort_by(|a, b| (side * a.u).total_cmp(&(side * b.u)));
        let Some(k) = outward
            .iter()
            .position(|p| p.value.is_nan() || p.value - at_best >= CHI2_1_95)
        else {
            continue;
        };
        if k >= inside_wanted || outward[k].value.is_nan() {
            continue;
        }
        let (cross, have): (f64, Vec<f64>) =
            (outward[k].u, outward[..k].iter().map(|p| p.u).collect());
        let h = (cross - c).abs() / (inside_wanted + 1) as f64;
        let mut warm = best_u.clone();
        for j in 1..=inside_wanted {
            let u = c + side * h * j as f64;
            if have.iter().any(|&v| (v - u).abs() < 0.25 * h) {
                continue;
            }
            let p = point_at(ev, i, u, &warm, h, best, &best_u, &mut asked)?;
            warm = warm_start(&free, &p, i, u);
            out.push(p);
        }
    }
    out.sort_by(|a, b| a.u.total_cmp(&b.u));
    out.dedup_by(|a, b| a.u == b.u);
    Ok((out, asked.len()))
}

/// A parameter set the predictions range over: a point, or the interpolation between two
/// points at fraction `f` (an interval's end).
enum Set {
    One(Vec<f64>),
    Between(Vec<f64>, Vec<f64>, f64),
}

/// The profile, its interval against `minimum`, and the parameter sets inside it.
fn summarise(
    free: &[Bounded],
    i: usize,
    points: &[Point],
    evaluations: usize,
    e: &Estimate,
    minimum: f64,
) -> (Profile, Vec<Set>) {
    let b = free[i];
    let centre = points
        .iter()
        .position(|p| p.values[i] == e.free[i].value)
        .unwrap_or(0);
    let rise = |p: &Point| p.value - minimum;
    let mut sets = Vec::new();
    let mut end = |range: Vec<usize>, bound: f64| -> IntervalEnd {
        let mut prev = centre;
        for k in range {
            let (p, q) = (&points[prev], &points[k]);
            let r = rise(q);
            if r.is_nan() {
                return IntervalEnd::Open {
                    at_bound: false,
                    last: p.values[i],
                };
            }
            if r >= CHI2_1_95 {
                let rp = rise(p);
                let f = ((CHI2_1_95 - rp) / (r - rp)).clamp(0.0, 1.0);
                sets.push(Set::Between(p.values.clone(), q.values.clone(), f));
                return IntervalEnd::At(b.from_unit(p.u + f * (q.u - p.u)));
            }
            sets.push(Set::One(q.values.clone()));
            prev = k;
        }
        let last = &points[prev];
        IntervalEnd::Open {
            at_bound: last.u == bound,
            last: last.values[i],
        }
    };
    let lower = end((0..centre).rev().collect(), 0.0);
    let upper = end((centre + 1..points.len()).collect(), 1.0);
    // Points outside the interval but below the threshold: the profile came back down
    // past an end (rough, or a second minimum), and the end is where it first crossed.
    let (lo, hi) = (
        lower.value().max(f64::NEG_INFINITY),
        upper.value().min(f64::INFINITY),
    );
    let returns_below = points
        .iter()
        .any(|p| !(lo..=hi).contains(&p.values[i]) && rise(p) < CHI2_1_95);
    let others = free
        .iter()
        .enumerate()
        .filter(|&(j, _)| j != i)
        .map(|(j, o)| {
            (
                o.free.name(),
                o.free.unit(),
                points.iter().map(|p| p.values[j]).collect(),
            )
        })
        .collect();
    let sigma = |f: fn(&PointErrors) -> f64| -> Vec<f64> {
        points
            .iter()
            .map(|p| p.errors.as_ref().map_or(f64::NAN, f))
            .collect()
    };
    let profile = Profile {
        name: b.free.name(),
        symbol: b.free.symbol(),
        unit: b.free.unit(),
        values: points.iter().map(|p| p.values[i]).collect(),
        neg2_log_likelihood: points.iter().map(|p| p.value).collect(),
        others,
        sigma_area: sigma(|e| e.residuals.sigma_area()),
        sigma_distance: sigma(|e| e.residuals.sigma_distance()),
        converged: points.iter().map(|p| p.converged).collect(),
        estimate: e.free[i].value,
        lower,
        upper,
        returns_below,
        evaluations,
    };
    (profile, sets)
}

/// The held-out areas' band over `sets` and their prediction intervals.
fn predict(ev: &mut Evaluator, sets: &[Set], sigma_area: f64) -> Result<Prediction, FitError> {
    let n = ev.held().len();
    let mut lo = vec![f64::INFINITY; n];
    let mut hi = vec![f64::NEG_INFINITY; n];
    let mut at_estimate = Vec::new();
    for (k, set) in sets.iter().enumerate() {
        let p = match set {
            Set::One(v) => ev.predictions(v).ok_or_else(interrupted)?,
            Set::Between(a, b, f) => {
                let pa = ev.predictions(a).ok_or_else(interrupted)?;
                let pb = ev.predictions(b).ok_or_else(interrupted)?;
                pa.iter().zip(&pb).map(|(x, y)| x + f * (y - x)).collect()
            }
        };
        if k == 0 {
            at_estimate = p.clone();
        }
        for (j, v) in p.iter().enumerate() {
            // A failed run (NaN) says nothing of the band; one NaN prediction at the
            // estimate is shown as such.
            if !v.is_nan() {
                lo[j] = lo[j].min(*v);
                hi[j] = hi[j].max(*v);
            }
        }
    }
    let rows = ev
        .held()
        .iter()
        .enumerate()
        .map(|(j, h)| {
            let band = if lo[j] <= hi[j] {
                (lo[j], hi[j])
            } else {
                (f64::NAN, f64::NAN)
            };
            Predicted {
                shape: h.shape.clone(),
                day: h.day,
                measured: h.area,
                at_estimate: at_estimate[j],
                confidence: band,
                prediction: (band.0 - Z_975 * sigma_area, band.1 + Z_975 * sigma_area),
            }
        })
        .collect();
    Ok(Prediction {
        day: ev.held().first().map_or(f64::NAN, |h| h.day),
        rows,
        sigma_area,
        z: Z_975,
        parameter_sets: sets.len(),
    })
}
