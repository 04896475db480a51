//! The maps and the estimate of a fit, stored as group `/fit` of the manifest's result
//! file.
//!
//! Written into a copy of the file that then replaces it in one rename, so the result
//! file is never seen half-written; a second fit replaces the first.

use super::dimscale;
use super::layout::*;
use super::record::Attr;
use super::write::{describe, io, put_attr, replace_whole};
use crate::measured::{ErrorMap, Estimate, Measurements};
use hdf5::{Dataset, File, Group, H5Type, Result};
use ndarray::{Array2, ArrayView1};
use std::path::Path;

/// The group of the estimate's search within `/fit`, and its dimension: one entry per
/// parameter point run.
const FIT_SEARCH: &str = "search";
const FIT_EVALUATION: &str = "evaluation";

/// Store `map`, the `estimate` if there is one, and the data they were computed from
/// (verbatim) as `/fit` of `path`.
pub fn write_fit(
    path: &Path,
    map: &ErrorMap,
    estimate: Option<&Estimate>,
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
    let index: Vec<i64> = (0..e.trace.len() as i64).collect();
    let scale = g
        .new_dataset_builder()
        .with_data(ArrayView1::from(&index))
        .create(FIT_EVALUATION)?;
    dimscale::set_scale(&scale, FIT_EVALUATION)?;
    describe(
        &scale,
        "1",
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
    for f in &e.free {
        out.push((format!("{}_lower", f.name), Attr::Num(f.lower)));
        out.push((format!("{}_upper", f.name), Attr::Num(f.upper)));
        out.push((format!("{}_scale", f.name), text(f.scale)));
        out.push((format!("{}_start", f.name), Attr::Num(f.start)));
    }
    out
}
