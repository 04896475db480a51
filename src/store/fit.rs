//! The maps and the estimate of a fit, stored as group `/fit` of the manifest's result
//! file.
//!
//! Written into a copy of the file that then replaces it in one rename, so the result
//! file is never seen half-written; a second fit replaces the first.

use super::dimscale;
use super::layout::*;
use super::record::Attr;
use super::write::{describe, index_scale, io, put_attr, replace_whole, text};
use crate::measured::{ErrorMap, Estimate, IntervalEnd, Measurements, Prediction, Uncertainty};
use hdf5::types::VarLenUnicode;
use hdf5::{Dataset, File, Group, H5Type, Result};
use ndarray::{Array2, ArrayView1};
use std::path::Path;

/// The group of the estimate's search within `/fit`, and its dimension: one entry per
/// parameter point run.
const FIT_SEARCH: &str = "search";
const FIT_EVALUATION: &str = "evaluation";
/// The group of the profiles within `/fit` (one subgroup per free parameter, named by
/// it), and their dimension.
const FIT_PROFILE: &str = "profile";
const FIT_PROFILE_POINT: &str = "profile_point";
/// The group of the held-out predictions within `/fit`, and its dimension: one entry per
/// held-out area.
const FIT_PREDICTION: &str = "prediction";
const FIT_HELD_OUT: &str = "held_out";

/// Store `map`, the `estimate` and its `uncertainty` if there are, and the data they
/// were computed from (verbatim) as `/fit` of `path`.
pub fn write_fit(
    path: &Path,
    map: &ErrorMap,
    estimate: Option<&Estimate>,
    uncertainty: Option<&Uncertainty>,
    data: &Measurements,
) -> Result<()> {
    replace_whole(path, |tmp| {
        std::fs::copy(path, tmp).map_err(io)?;
        let f = File::open_rw(tmp)?;
        if f.link_exists(FIT) {
            f.unlink(FIT)?;
        }
        let g = f.create_group(FIT)?;
        write_maps(&g, map)?;
        for (k, v) in fit_attrs(map, data) {
            put_attr(&g, &k, &v)?;
        }
        if let Some(e) = estimate {
            write_trace(&g, e)?;
            for (k, v) in estimate_attrs(e) {
                put_attr(&g, &k, &v)?;
            }
        }
        if let Some(u) = uncertainty {
            write_uncertainty(&g, u)?;
        }
        f.close()
    })
}

/// The (A, D) grid as two netCDF coordinates, and the maps over it.
fn write_maps(g: &Group, map: &ErrorMap) -> Result<()> {
    let a = write_axis(
        g,
        FIT_A,
        &map.depletion_rate,
        "1/day",
        "depletion rate of active cells A",
    )?;
    let d = write_axis(g, FIT_D, &map.diffusivity, "mm^2/day", "cell diffusivity D")?;
    let grid = Grid {
        g,
        a: &a,
        d: &d,
        shape: (map.depletion_rate.len(), map.diffusivity.len()),
    };
    grid.write(
        "epsilon",
        &map.epsilon,
        "1/mm",
        "total error alpha eps_pta + eps_kappa (NaN where excluded)",
    )?;
    grid.write(
        "epsilon_pta",
        &map.epsilon_pta,
        "mm^2",
        "sum over shapes and days of |A_T model - A_T data|",
    )?;
    grid.write(
        "epsilon_kappa",
        &map.epsilon_kappa,
        "1/mm",
        "sum over traced points of |kappa model - kappa data|^2 dl",
    )?;
    grid.write(
        "rss_area",
        &map.rss_area,
        "mm^4",
        "sum over shapes and days of (A_T model - A_T data)^2",
    )?;
    grid.write(
        "rss_distance",
        &map.rss_distance,
        "mm^2",
        "sum over traced points of their squared distance to the model front",
    )?;
    grid.write(
        "neg2_log_likelihood",
        &map.neg2_log_likelihood,
        "1",
        "-2 log L of Gaussian area and front-distance residuals, noise levels profiled out (NaN where excluded)",
    )?;
    grid.write(
        "excluded",
        &map.excluded,
        "1",
        "0 compared; 1 pore closed before the traced interface's day; 2 numerical failure; 3 no run of a measured shape",
    )
}

fn write_axis(g: &Group, name: &str, v: &[f64], units: &str, long: &str) -> Result<Dataset> {
    let ds = g
        .new_dataset_builder()
        .with_data(ArrayView1::from(v))
        .create(name)?;
    dimscale::set_scale(&ds, name)?;
    describe(&ds, units, long)?;
    Ok(ds)
}

/// Where the maps over the grid go: the group, and the axes their dimensions attach to.
struct Grid<'a> {
    g: &'a Group,
    a: &'a Dataset,
    d: &'a Dataset,
    shape: (usize, usize),
}

impl Grid<'_> {
    /// Write `v`, row-major in (A, D), as dataset `name` over the grid.
    fn write<T: H5Type + Clone>(&self, name: &str, v: &[T], units: &str, long: &str) -> Result<()> {
        let arr = Array2::from_shape_vec(self.shape, v.to_vec())
            .map_err(|e| hdf5::Error::from(e.to_string()))?;
        let ds = self.g.new_dataset_builder().with_data(&arr).create(name)?;
        describe(&ds, units, long)?;
        dimscale::attach(&ds, self.a, 0)?;
        dimscale::attach(&ds, self.d, 1)
    }
}

/// The fit's scalars and its record as `/fit`'s attributes: α and how it was set, the
/// minimisers (NaN where none), what was compared, and the data files verbatim.
fn fit_attrs(map: &ErrorMap, data: &Measurements) -> Vec<(String, Attr)> {
    let text = |s: &str| Attr::Text(s.to_string());
    let best = |b: Option<(usize, usize)>, v: &[f64]| {
        b.map_or((f64::NAN, f64::NAN, f64::NAN), |(i, j)| {
            (map.depletion_rate[i], map.diffusivity[j], map.at(v, (i, j)))
        })
    };
    let (ba, bd, be) = best(map.best, &map.epsilon);
    let (pa, pd, _) = best(map.best_pta, &map.epsilon_pta);
    let (ka, kd, _) = best(map.best_kappa, &map.epsilon_kappa);
    let (la, ld, le) = best(map.best_likelihood, &map.neg2_log_likelihood);
    let interfaces: Vec<String> = map
        .interfaces
        .iter()
        .map(|(s, d)| format!("{s}:{d}"))
        .collect();
    vec![
        ("alpha", Attr::Num(map.alpha)),
        ("alpha_rule", text(&map.alpha_rule)),
        ("kappa_window", Attr::Num(map.kappa_window)),
        ("best_depletion_rate", Attr::Num(ba)),
        ("best_diffusivity", Attr::Num(bd)),
        ("best_epsilon", Attr::Num(be)),
        ("best_pta_depletion_rate", Attr::Num(pa)),
        ("best_pta_diffusivity", Attr::Num(pd)),
        ("best_kappa_depletion_rate", Attr::Num(ka)),
        ("best_kappa_diffusivity", Attr::Num(kd)),
        ("best_likelihood_depletion_rate", Attr::Num(la)),
        ("best_likelihood_diffusivity", Attr::Num(ld)),
        ("best_neg2_log_likelihood", Attr::Num(le)),
        ("n_area", Attr::Int(map.n_area as i64)),
        ("n_distance", Attr::Int(map.n_distance as i64)),
        ("shapes", text(&map.shapes.join(" "))),
        ("area_days", text(&map.area_days.join(" "))),
        ("interfaces", text(&interfaces.join(" "))),
        ("areas_file", text(&data.areas_file)),
        ("areas_csv", text(&data.areas_text)),
        ("interface_file", text(&data.interface_file)),
        ("interface_csv", text(&data.interface_text)),
        ("created", text(&super::now_utc())),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect()
}

/// Every point the estimate's search ran, over dimension `evaluation`, in subgroup
/// `search` (so that `/fit` itself stays a dataset over the grid).
fn write_trace(fit: &Group, e: &Estimate) -> Result<()> {
    let g = fit.create_group(FIT_SEARCH)?;
    let scale = index_scale(
        &g,
        FIT_EVALUATION,
        e.trace.len(),
        "the estimate's search: each parameter point run, in order",
    )?;
    let columns = [
        ("evaluation_depletion_rate", "1/day", "depletion rate A"),
        ("evaluation_diffusivity", "mm^2/day", "cell diffusivity D"),
        (
            "evaluation_v0",
            "mm/day",
            "initial normal speed v0 = kf0 rho0",
        ),
        (
            "evaluation_objective",
            "1",
            "the objective minimised (NaN: not comparable)",
        ),
    ];
    for (c, (name, units, long)) in columns.into_iter().enumerate() {
        let v: Vec<f64> = e.trace.iter().map(|row| row[c]).collect();
        let ds = g
            .new_dataset_builder()
            .with_data(ArrayView1::from(&v))
            .create(name)?;
        describe(&ds, units, long)?;
        dimscale::attach(&ds, &scale, 0)?;
    }
    Ok(())
}

/// The estimate as attributes: what was minimised, A, D and v0 at the minimum, and per
/// free parameter its bounds, scale and start (`<name>_lower`, …).
fn estimate_attrs(e: &Estimate) -> Vec<(String, Attr)> {
    let text = |s: &str| Attr::Text(s.to_string());
    let mut out = vec![
        ("objective".to_string(), text(e.objective)),
        (
            "free_parameters".to_string(),
            text(&e.free.iter().map(|f| f.name).collect::<Vec<_>>().join(" ")),
        ),
        (
            "estimate_depletion_rate".into(),
            Attr::Num(e.depletion_rate),
        ),
        ("estimate_diffusivity".into(), Attr::Num(e.diffusivity)),
        ("estimate_v0".into(), Attr::Num(e.v0)),
        ("estimate_objective".into(), Attr::Num(e.value)),
        ("estimate_start_objective".into(), Attr::Num(e.start_value)),
        ("estimate_epsilon".into(), Attr::Num(e.epsilon)),
        (
            "estimate_neg2_log_likelihood".into(),
            Attr::Num(e.neg2_log_likelihood),
        ),
        ("estimate_sigma_area".into(), Attr::Num(e.sigma_area)),
        (
            "estimate_sigma_distance".into(),
            Attr::Num(e.sigma_distance),
        ),
        (
            "estimate_evaluations".into(),
            Attr::Int(e.evaluations as i64),
        ),
        (
            "estimate_converged".into(),
            Attr::Int(i64::from(e.converged)),
        ),
        ("estimate_seconds".into(), Attr::Num(e.seconds)),
    ];
    if let Some(c) = &e.correction {
        out.push(("refine".into(), Attr::Int(c.factor as i64)));
        out.push(("refine_rounds".into(), Attr::Int(c.rounds as i64)));
        out.push(("refine_rms_distance".into(), Attr::Num(c.rms_distance)));
        out.push(("refine_max_distance".into(), Attr::Num(c.max_distance)));
        out.push(("refine_max_area".into(), Attr::Num(c.max_area)));
        for (f, v) in e.free.iter().zip(&c.uncorrected) {
            out.push((format!("{}_uncorrected", f.name), Attr::Num(*v)));
        }
    }
    for f in &e.free {
        out.push((format!("{}_lower", f.name), Attr::Num(f.lower)));
        out.push((format!("{}_upper", f.name), Attr::Num(f.upper)));
        out.push((format!("{}_scale", f.name), text(f.scale)));
        out.push((format!("{}_start", f.name), Attr::Num(f.start)));
    }
    out
}

/// `v` as dataset `name` of `g` over `scale`.
fn column<T: H5Type>(
    g: &Group,
    scale: &Dataset,
    name: &str,
    v: &[T],
    units: &str,
    long: &str,
) -> Result<()> {
    let ds = g
        .new_dataset_builder()
        .with_data(ArrayView1::from(v))
        .create(name)?;
    describe(&ds, units, long)?;
    dimscale::attach(&ds, scale, 0)
}

/// The profiles in `/fit/profile/<name>` over `profile_point`, the intervals as `/fit`'s
/// attributes (`lower_<name>`, `upper_<name>`: NaN where open, `lower_<name>_open`,
/// `upper_<name>_open`: 1 where open), the predictions in `/fit/prediction` over
/// `held_out`, and how the runs were reused.
fn write_uncertainty(fit: &Group, u: &Uncertainty) -> Result<()> {
    let flag = |e: IntervalEnd| Attr::Int(i64::from(e.is_open()));
    let mut attrs = vec![
        ("runs_asked".to_string(), Attr::Int(u.runs_asked as i64)),
        ("runs_computed".into(), Attr::Int(u.runs_computed as i64)),
        ("cache_hits".into(), Attr::Int(u.cache_hits as i64)),
        ("uncertainty_seconds".into(), Attr::Num(u.seconds)),
    ];
    if !u.profiles.is_empty() {
        attrs.push(("profile_threshold".into(), Attr::Num(u.threshold)));
        attrs.push(("profile_minimum".into(), Attr::Num(u.minimum)));
        let profiles = fit.create_group(FIT_PROFILE)?;
        for p in &u.profiles {
            attrs.push((format!("lower_{}", p.name), Attr::Num(p.lower.value())));
            attrs.push((format!("upper_{}", p.name), Attr::Num(p.upper.value())));
            attrs.push((format!("lower_{}_open", p.name), flag(p.lower)));
            attrs.push((format!("upper_{}_open", p.name), flag(p.upper)));
            let g = profiles.create_group(p.name)?;
            let scale = index_scale(
                &g,
                FIT_PROFILE_POINT,
                p.values.len(),
                "a point of the profile, in increasing value of the parameter",
            )?;
            column(&g, &scale, "value", &p.values, p.unit, p.name)?;
            column(
                &g,
                &scale,
                "neg2_log_likelihood",
                &p.neg2_log_likelihood,
                "1",
                "-2 log L with the parameter fixed and the other free parameters re-optimised (NaN: not comparable)",
            )?;
            let rise: Vec<f64> = p
                .neg2_log_likelihood
                .iter()
                .map(|v| v - u.minimum)
                .collect();
            column(
                &g,
                &scale,
                "delta_neg2_log_likelihood",
                &rise,
                "1",
                "-2 log L above its minimum; the 95 % interval is where it is below profile_threshold",
            )?;
            for (name, unit, v) in &p.others {
                column(&g, &scale, name, v, unit, "re-optimised at the point")?;
            }
            column(
                &g,
                &scale,
                "sigma_area",
                &p.sigma_area,
                "mm^2",
                "sigma_A at the point",
            )?;
            column(
                &g,
                &scale,
                "sigma_distance",
                &p.sigma_distance,
                "mm",
                "sigma_x at the point",
            )?;
            let converged: Vec<u8> = p.converged.iter().map(|&c| u8::from(c)).collect();
            column(
                &g,
                &scale,
                "converged",
                &converged,
                "1",
                "1: the re-optimisation converged",
            )?;
            let open_reason = |e: IntervalEnd| match e {
                IntervalEnd::At(_) => "closed",
                IntervalEnd::Open { at_bound: true, .. } => {
                    "open: within the threshold up to the bound"
                }
                IntervalEnd::Open {
                    at_bound: false, ..
                } => "open: within the threshold as far as the profile went",
            };
            for (k, v) in [
                ("parameter", Attr::Text(p.name.to_string())),
                ("units", Attr::Text(p.unit.to_string())),
                ("estimate", Attr::Num(p.estimate)),
                ("lower", Attr::Num(p.lower.value())),
                ("upper", Attr::Num(p.upper.value())),
                ("lower_open", flag(p.lower)),
                ("upper_open", flag(p.upper)),
                ("lower_end", Attr::Text(open_reason(p.lower).into())),
                ("upper_end", Attr::Text(open_reason(p.upper).into())),
                ("returns_below", Attr::Int(i64::from(p.returns_below))),
                ("threshold", Attr::Num(u.threshold)),
                ("minimum", Attr::Num(u.minimum)),
                ("evaluations", Attr::Int(p.evaluations as i64)),
            ] {
                put_attr(&g, k, &v)?;
            }
        }
    }
    if let Some(p) = &u.prediction {
        attrs.extend(write_prediction(fit, p)?);
    }
    for (k, v) in attrs {
        put_attr(fit, &k, &v)?;
    }
    Ok(())
}

/// The held-out areas and their predictions over `held_out`; `/fit`'s attributes that
/// sum them up.
fn write_prediction(fit: &Group, p: &Prediction) -> Result<Vec<(String, Attr)>> {
    let g = fit.create_group(FIT_PREDICTION)?;
    let scale = index_scale(&g, FIT_HELD_OUT, p.rows.len(), "a held-out measured area")?;
    let shapes: Vec<VarLenUnicode> = p.rows.iter().map(|r| text(&r.shape)).collect();
    column(
        &g,
        &scale,
        "shape",
        &shapes,
        "",
        "the pore (its label, else its shape)",
    )?;
    let num =
        |f: fn(&crate::measured::Predicted) -> f64| -> Vec<f64> { p.rows.iter().map(f).collect() };
    let columns: [(&str, Vec<f64>, &str); 7] = [
        ("day", num(|r| r.day), "the day held out"),
        ("measured", num(|r| r.measured), "measured tissue area A_T"),
        (
            "predicted",
            num(|r| r.at_estimate),
            "the model's A_T at the estimate",
        ),
        (
            "confidence_lower",
            num(|r| r.confidence.0),
            "least model A_T over the parameter sets inside the profiles' 95 % intervals",
        ),
        (
            "confidence_upper",
            num(|r| r.confidence.1),
            "greatest model A_T over the parameter sets inside the profiles' 95 % intervals",
        ),
        (
            "prediction_lower",
            num(|r| r.prediction.0),
            "confidence_lower - z sigma_area: the 95 % prediction interval's lower end",
        ),
        (
            "prediction_upper",
            num(|r| r.prediction.1),
            "confidence_upper + z sigma_area: the 95 % prediction interval's upper end",
        ),
    ];
    for (name, v, long) in &columns {
        let units = if *name == "day" { "day" } else { "mm^2" };
        column(&g, &scale, name, v, units, long)?;
    }
    let inside: Vec<u8> = p.rows.iter().map(|r| u8::from(r.inside())).collect();
    column(
        &g,
        &scale,
        "inside",
        &inside,
        "1",
        "1: measured inside the prediction interval",
    )?;
    let n_inside = p.rows.iter().filter(|r| r.inside()).count();
    for (k, v) in [
        ("hold_out_day", Attr::Num(p.day)),
        ("sigma_area", Attr::Num(p.sigma_area)),
        ("z", Attr::Num(p.z)),
        ("parameter_sets", Attr::Int(p.parameter_sets as i64)),
        ("n_inside", Attr::Int(n_inside as i64)),
        ("n_held_out", Attr::Int(p.rows.len() as i64)),
    ] {
        put_attr(&g, k, &v)?;
    }
    Ok(vec![
        ("hold_out_day".into(), Attr::Num(p.day)),
        ("held_out_inside".into(), Attr::Int(n_inside as i64)),
        ("held_out_count".into(), Attr::Int(p.rows.len() as i64)),
    ])
}
