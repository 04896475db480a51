//! Parameter estimation on measured data: the paper's error map
//! `ε(A, D) = α ε_PTA + ε_κ` over a manifest's (depletion rate A, diffusivity D) grid,
//! each grid point summing the discrepancies of its runs (one per measured shape) with
//! the measured tissue areas and traced interfaces, and the grid point that minimises it.
//!
//! `data` reads the measurement files, `objective` compares one run with one shape's
//! data; this file pairs runs with shapes and grid points and weighs the two parts.

pub mod data;
pub mod objective;

use crate::experiment::registry;
pub use crate::measured::ErrorMap;
use crate::store::StoredRun;
use data::Measurements;
use objective::{epsilon_kappa, epsilon_pta, Excluded, ModelRun};
use std::collections::BTreeMap;
use std::fmt;

/// Default arc length the curvature window spans (mm). Tracing noise of σ moves a
/// window's curvature by about 8σ/w², so with σ = 3 µm a 0.1 mm window has noise of
/// ~2.4 /mm, as large as the pores' curvatures, and a 0.2 mm one ~0.6 /mm; the corners'
/// rounding over weeks is on that scale. On the shipped synthetic data 0.1 mm lets ε_κ
/// alone pick the wrong (A, D) and 0.2 mm recovers both.
pub const DEFAULT_KAPPA_WINDOW: f64 = 0.2;

#[derive(Clone, Debug)]
pub struct FitOptions {
    /// Weight α of ε_PTA (mm⁻³); `None`: as the paper, the ratio of the mean ε_κ to the
    /// mean ε_PTA over the grid points compared.
    pub alpha: Option<f64>,
    /// Arc length spanned by the curvature estimate (mm).
    pub kappa_window: f64,
    /// Compare every traced interface, not only each shape's last (the paper's choice).
    pub all_interface_days: bool,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            alpha: None,
            kappa_window: DEFAULT_KAPPA_WINDOW,
            all_interface_days: false,
        }
    }
}

/// Problems that make a fit meaningless, named so the user can mend the manifest or data.
#[derive(Debug, Clone, PartialEq)]
pub struct FitError(pub String);

impl fmt::Display for FitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}
impl std::error::Error for FitError {}

fn sorted_unique(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

fn argmin(v: &[f64], nd: usize) -> Option<(usize, usize)> {
    v.iter()
        .enumerate()
        .filter(|(_, e)| e.is_finite())
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map(|(k, _)| (k / nd, k % nd))
}

/// Measured row, areas and interface points alike, with where it was read.
struct MeasuredRow<'a> {
    file: &'a str,
    line: usize,
    shape: &'a str,
    day: f64,
}

/// Runs by grid point (the bits of A and D) and shape.
type RunsByPoint<'a> = BTreeMap<(u64, u64, String), &'a StoredRun>;

/// What the data rows call a run: its label, or its shape when it has none (so that data
/// keyed by shape type keep working).
fn shape_of(r: &StoredRun) -> String {
    match r
        .param(&registry::LABEL)
        .and_then(|a| a.as_text().map(str::to_string))
    {
        Some(label) => label,
        None => r.name(&registry::SHAPE),
    }
}

/// Compute the error map of `runs` against `data`.
pub fn error_map(
    runs: &[StoredRun],
    data: &Measurements,
    o: &FitOptions,
) -> Result<ErrorMap, FitError> {
    check_options(o)?;
    let grid = runs_by_grid_point(runs)?;
    let shapes = measured_shapes(runs, data)?;
    let traces = compared_traces(data, o);
    let comparison = Comparison {
        grid: &grid,
        data,
        shapes: &shapes,
        traces: &traces,
        kappa_window: o.kappa_window,
    };

    let a_values = sorted_unique(
        runs.iter()
            .map(|r| r.number(&registry::DEPLETION_RATE))
            .collect(),
    );
    let d_values = sorted_unique(
        runs.iter()
            .map(|r| r.number(&registry::DIFFUSIVITY))
            .collect(),
    );
    let (na, nd) = (a_values.len(), d_values.len());
    let (pta, kap, excluded) = comparison.over_grid(&a_values, &d_values);
    let compared: Vec<usize> = (0..na * nd).filter(|&k| excluded[k] == 0).collect();
    if compared.is_empty() {
        return Err(FitError(
            "no grid point could be compared with the data: every one has a failed, missing or closed run".into(),
        ));
    }
    let (alpha, alpha_rule) = weight_of_pta(o.alpha, &pta, &kap, &compared);
    let epsilon: Vec<f64> = (0..na * nd).map(|k| alpha * pta[k] + kap[k]).collect();
    Ok(ErrorMap {
        best: argmin(&epsilon, nd),
        best_pta: argmin(&pta, nd),
        best_kappa: argmin(&kap, nd),
        depletion_rate: a_values,
        diffusivity: d_values,
        epsilon_pta: pta,
        epsilon_kappa: kap,
        epsilon,
        excluded,
        alpha,
        alpha_rule,
        kappa_window: o.kappa_window,
        interfaces: traces.iter().map(|t| (t.shape.clone(), t.day)).collect(),
        area_days: area_days(data, &shapes),
        shapes,
    })
}

fn check_options(o: &FitOptions) -> Result<(), FitError> {
    if !(o.kappa_window.is_finite() && o.kappa_window >= 0.0) {
        return Err(FitError(format!(
            "--kappa-window must be a length ≥ 0 in mm, got {}",
            o.kappa_window
        )));
    }
    if let Some(a) = o.alpha {
        if !(a.is_finite() && a >= 0.0) {
            return Err(FitError(format!("--alpha must be ≥ 0, got {a}")));
        }
    }
    Ok(())
}

/// Two runs for one grid point and shape mean the manifest varies something else too,
/// and the map would silently mix them.
fn runs_by_grid_point(runs: &[StoredRun]) -> Result<RunsByPoint<'_>, FitError> {
    let mut grid: RunsByPoint = BTreeMap::new();
    for r in runs {
        let key = (
            r.number(&registry::DEPLETION_RATE).to_bits(),
            r.number(&registry::DIFFUSIVITY).to_bits(),
            shape_of(r),
        );
        if let Some(other) = grid.insert(key.clone(), r) {
            return Err(FitError(format!(
                "runs {} and {} both have shape `{}` at A = {}, D = {}: the manifest varies something besides A, D and the shape, so the error map would mix them",
                other.id, r.id, key.2, f64::from_bits(key.0), f64::from_bits(key.1)
            )));
        }
    }
    Ok(grid)
}

fn measured_rows(data: &Measurements) -> Vec<MeasuredRow<'_>> {
    let areas = data.areas.iter().map(|a| MeasuredRow {
        file: &data.areas_file,
        line: a.line,
        shape: &a.shape,
        day: a.day,
    });
    let traces = data.traces.iter().map(|t| MeasuredRow {
        file: &data.interface_file,
        line: t.line,
        shape: &t.shape,
        day: t.day,
    });
    areas.chain(traces).collect()
}

/// The measured shapes, sorted, once every measured row is known to have a run that
/// reaches its day. A run that stopped early because its pore closed is handled per grid
/// point instead.
fn measured_shapes(runs: &[StoredRun], data: &Measurements) -> Result<Vec<String>, FitError> {
    let mut run_shapes: Vec<String> = runs.iter().map(shape_of).collect();
    run_shapes.sort();
    run_shapes.dedup();
    let rows = measured_rows(data);
    let mut shapes: Vec<String> = rows.iter().map(|r| r.shape.to_string()).collect();
    shapes.sort();
    shapes.dedup();
    if let Some(row) = rows
        .iter()
        .find(|r| !run_shapes.iter().any(|s| s == r.shape))
    {
        return Err(FitError(format!(
            "{}:{}: shape `{}` has no run in the manifest (its shapes: {})",
            row.file,
            row.line,
            row.shape,
            run_shapes.join(", ")
        )));
    }
    for r in runs.iter().filter(|r| shapes.contains(&shape_of(r))) {
        let end = r.number(&registry::END);
        let shape = shape_of(r);
        let late = rows
            .iter()
            .find(|row| row.shape == shape && row.day > end * (1.0 + 1e-12));
        if let Some(row) = late {
            return Err(FitError(format!(
                "{}:{}: day {} is after the end time of run {} ({end} days); extend the manifest's `time.end`",
                row.file, row.line, row.day, r.id
            )));
        }
    }
    Ok(shapes)
}

/// The traced interfaces compared: each shape's last, unless asked for all.
fn compared_traces<'a>(data: &'a Measurements, o: &FitOptions) -> Vec<&'a data::Trace> {
    data.traces
        .iter()
        .filter(|t| {
            o.all_interface_days
                || data
                    .traces
                    .iter()
                    .filter(|u| u.shape == t.shape)
                    .all(|u| u.day <= t.day)
        })
        .collect()
}

/// What one grid point is compared with.
struct Comparison<'a> {
    grid: &'a RunsByPoint<'a>,
    data: &'a Measurements,
    shapes: &'a [String],
    traces: &'a [&'a data::Trace],
    kappa_window: f64,
}

impl Comparison<'_> {
    /// `(ε_PTA, ε_κ, excluded)` over the grid, row-major in (A, D): NaN errors and the
    /// code of why where a grid point is left out.
    fn over_grid(&self, a_values: &[f64], d_values: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<u8>) {
        let (na, nd) = (a_values.len(), d_values.len());
        let mut pta = vec![f64::NAN; na * nd];
        let mut kap = vec![f64::NAN; na * nd];
        let mut excluded = vec![0u8; na * nd];
        for (ia, &a) in a_values.iter().enumerate() {
            for (id, &d) in d_values.iter().enumerate() {
                let k = ia * nd + id;
                match self.errors_at(a, d) {
                    Ok((p, q)) => {
                        pta[k] = p;
                        kap[k] = q;
                    }
                    Err(e) => excluded[k] = e.code(),
                }
            }
        }
        (pta, kap, excluded)
    }

    /// `(ε_PTA, ε_κ)` at (A, D), summed over the measured shapes, or why the grid point
    /// is left out.
    fn errors_at(&self, a: f64, d: f64) -> Result<(f64, f64), Excluded> {
        let mut e_pta = 0.0;
        let mut e_kap = 0.0;
        for shape in self.shapes {
            let run = self
                .grid
                .get(&(a.to_bits(), d.to_bits(), shape.clone()))
                .ok_or(Excluded::Missing)?;
            let model = ModelRun::new(run);
            if model.failed() {
                return Err(Excluded::Failed);
            }
            let areas: Vec<(f64, f64)> = self
                .data
                .areas
                .iter()
                .filter(|p| &p.shape == shape)
                .map(|p| (p.day, p.area))
                .collect();
            e_pta += epsilon_pta(&model, &areas);
            for t in self.traces.iter().filter(|t| &t.shape == shape) {
                e_kap += epsilon_kappa(&model, t.day, &t.points, self.kappa_window)?;
            }
        }
        Ok((e_pta, e_kap))
    }
}

/// The weight α of ε_PTA and the rule that set it.
fn weight_of_pta(
    given: Option<f64>,
    pta: &[f64],
    kap: &[f64],
    compared: &[usize],
) -> (f64, String) {
    let mean = |v: &[f64]| compared.iter().map(|&k| v[k]).sum::<f64>() / compared.len() as f64;
    match given {
        Some(a) => (a, "given".to_string()),
        None => {
            let (mk, mp) = (mean(kap), mean(pta));
            if mp > 0.0 {
                (
                    mk / mp,
                    "mean eps_kappa / mean eps_pta over the compared grid points (as the paper)"
                        .to_string(),
                )
            } else {
                (
                    1.0,
                    "1: eps_pta is zero at every compared grid point".to_string(),
                )
            }
        }
    }
}

/// Data days compared per shape, as `shape:day,day,…`.
fn area_days(data: &Measurements, shapes: &[String]) -> Vec<String> {
    shapes
        .iter()
        .map(|s| {
            let days: Vec<String> = data
                .areas
                .iter()
                .filter(|a| &a.shape == s)
                .map(|a| a.day.to_string())
                .collect();
            format!("{s}:{}", days.join(","))
        })
        .collect()
}
