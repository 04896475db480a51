//! Parameter estimation on measured data. A first look over a manifest's (depletion rate
//! A, diffusivity D) grid: the paper's error map `ε(A, D) = α ε_PTA + ε_κ` and the
//! likelihood's `−2 log L(A, D)`, each grid point summing the discrepancies of its runs
//! (one per measured shape) with the measured tissue areas and traced interfaces. Then
//! the estimate: the chosen objective minimised over the free parameters within their
//! bounds, from the grid's best point, by runs made as the search asks for them.
//!
//! `data` reads the measurement files, `objective` compares one run with one shape's
//! data as the paper's ε does and `likelihood` as the likelihood does, `settings` says
//! what is free, `optimise` searches and `estimate` runs the model for it; this file
//! pairs runs with shapes and grid points and weighs the parts.

pub mod data;
pub mod discretisation;
pub mod estimate;
pub mod evaluate;
pub mod likelihood;
pub mod objective;
pub mod optimise;
pub mod profile;
pub mod settings;

use crate::experiment::locate::locate_value;
use crate::experiment::registry;
use crate::experiment::{Manifest, PlannedRun};
pub use crate::measured::ErrorMap;
use crate::store::StoredRun;
use data::Measurements;
use likelihood::{area_residuals, front_residuals, Residuals};
use objective::{epsilon_kappa, epsilon_pta, Excluded, ModelRun};
use std::collections::BTreeMap;
use std::fmt;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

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
    /// Compare every traced interface in ε_κ, not only each shape's last (the paper's
    /// choice). The likelihood compares every traced point whatever this says.
    pub all_interface_days: bool,
    /// Threads the estimate's runs use (one per shape at most).
    pub jobs: usize,
    /// Set (by SIGINT or SIGTERM) to abandon the estimate.
    pub cancel: Arc<AtomicBool>,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            alpha: None,
            kappa_window: DEFAULT_KAPPA_WINDOW,
            all_interface_days: false,
            jobs: 1,
            cancel: Arc::new(AtomicBool::new(false)),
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

/// The smallest value's grid index; NaN marks an excluded point (−∞, a likelihood whose
/// model meets the data exactly, is a minimum like any other).
fn argmin(v: &[f64], nd: usize) -> Option<(usize, usize)> {
    v.iter()
        .enumerate()
        .filter(|(_, e)| !e.is_nan())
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
pub fn shape_of(r: &StoredRun) -> String {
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
    let over = comparison.over_grid(&grid, &a_values, &d_values);
    let compared: Vec<usize> = (0..na * nd).filter(|&k| over.excluded[k] == 0).collect();
    if compared.is_empty() {
        return Err(FitError(
            "no grid point could be compared with the data: every one has a failed, missing or closed run".into(),
        ));
    }
    let (pta, kap) = (over.pta, over.kappa);
    let (alpha, alpha_rule) = weight_of_pta(o.alpha, &pta, &kap, &compared);
    let epsilon: Vec<f64> = (0..na * nd).map(|k| alpha * pta[k] + kap[k]).collect();
    let neg2_log_likelihood: Vec<f64> = over
        .residuals
        .iter()
        .map(|r| r.map_or(f64::NAN, |r| r.neg2_log_likelihood()))
        .collect();
    let counts = compared
        .first()
        .and_then(|&k| over.residuals[k])
        .unwrap_or_default();
    Ok(ErrorMap {
        best: argmin(&epsilon, nd),
        best_pta: argmin(&pta, nd),
        best_kappa: argmin(&kap, nd),
        best_likelihood: argmin(&neg2_log_likelihood, nd),
        depletion_rate: a_values,
        diffusivity: d_values,
        epsilon_pta: pta,
        epsilon_kappa: kap,
        epsilon,
        rss_area: over
            .residuals
            .iter()
            .map(|r| r.map_or(f64::NAN, |r| r.rss_area))
            .collect(),
        rss_distance: over
            .residuals
            .iter()
            .map(|r| r.map_or(f64::NAN, |r| r.rss_distance))
            .collect(),
        neg2_log_likelihood,
        n_area: counts.n_area,
        n_distance: counts.n_distance,
        excluded: over.excluded,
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

/// A run as the data rows see it: what they call it ([`shape_of`]), how far it goes and
/// its id; from a stored run or from a manifest's planned one, so that the data can be
/// checked against a manifest before anything runs.
pub struct RunKey {
    pub shape: String,
    pub end: f64,
    pub id: String,
}

impl RunKey {
    pub fn stored(r: &StoredRun) -> Self {
        RunKey {
            shape: shape_of(r),
            end: r.number(&registry::END),
            id: r.id.clone(),
        }
    }

    pub fn planned(r: &PlannedRun) -> Self {
        let shape = r.label.clone().unwrap_or_else(|| {
            r.params
                .iter()
                .find(|(k, _)| k == registry::SHAPE.key)
                // As the id describes it: a string in quotes.
                .map(|(_, v)| v.trim_matches('"').to_string())
                .unwrap_or_default()
        });
        RunKey {
            shape,
            end: r.spec.time.end,
            id: r.id.clone(),
        }
    }
}

/// The measured shapes, sorted, once every measured row is known to have a run that
/// reaches its day. A run that stopped early because its pore closed is handled per grid
/// point instead.
pub fn measured_shapes(runs: &[StoredRun], data: &Measurements) -> Result<Vec<String>, FitError> {
    let keys: Vec<RunKey> = runs.iter().map(RunKey::stored).collect();
    shapes_with_runs(&keys, data)
}

fn shapes_with_runs(runs: &[RunKey], data: &Measurements) -> Result<Vec<String>, FitError> {
    let mut run_shapes: Vec<&str> = runs.iter().map(|r| r.shape.as_str()).collect();
    run_shapes.sort();
    run_shapes.dedup();
    let rows = measured_rows(data);
    let mut shapes: Vec<String> = rows.iter().map(|r| r.shape.to_string()).collect();
    shapes.sort();
    shapes.dedup();
    if let Some(row) = rows.iter().find(|r| !run_shapes.contains(&r.shape)) {
        // Name a few: a manifest of many traced pores would fill the screen.
        const NAMED: usize = 8;
        let mut named = run_shapes[..run_shapes.len().min(NAMED)].join(", ");
        if run_shapes.len() > NAMED {
            named += &format!(", … ({} in all)", run_shapes.len());
        }
        return Err(FitError(format!(
            "{}:{}: column `shape`: shape `{}` has no run in the manifest (its shapes: {named})",
            row.file, row.line, row.shape
        )));
    }
    for r in runs.iter().filter(|r| shapes.contains(&r.shape)) {
        let late = rows
            .iter()
            .find(|row| row.shape == r.shape && row.day > r.end * (1.0 + 1e-12));
        if let Some(row) = late {
            return Err(FitError(format!(
                "{}:{}: column `day`: day {} is after the end time of run {} ({} days); extend the manifest's `time.end`",
                row.file, row.line, row.day, r.id, r.end
            )));
        }
    }
    Ok(shapes)
}

/// The data checked against a manifest before anything runs: every row names a pore (a
/// label, or a shape type) that the manifest has, on a day its runs reach, and every pore
/// of the manifest has data (a pore without any would be run for nothing, and is more
/// likely a label misspelt in the data); the last is named by the manifest's line and
/// column of the pore's `label` (or `shape`).
pub fn check_data(m: &Manifest, data: &Measurements) -> Result<(), FitError> {
    let keys: Vec<RunKey> = m.runs.iter().map(RunKey::planned).collect();
    let measured = shapes_with_runs(&keys, data)?;
    let mut pores: Vec<&RunKey> = keys.iter().collect();
    pores.sort_by(|a, b| a.shape.cmp(&b.shape));
    pores.dedup_by(|a, b| a.shape == b.shape);
    if let Some(k) = pores.iter().find(|k| !measured.contains(&k.shape)) {
        let labelled = m.runs.iter().any(|r| r.label.as_deref() == Some(&k.shape));
        let key = if labelled { "label" } else { "shape" };
        let at = locate_value(&m.text, key, &k.shape)
            .map(|(l, c)| format!(":{l}:{c}"))
            .unwrap_or_default();
        return Err(FitError(format!(
            "{}{at}: pore `{}` has no data: no row of {} or {} names it; give it rows, or take it out of the manifest",
            m.file, k.shape, data.areas_file, data.interface_file
        )));
    }
    Ok(())
}

/// The traced interfaces compared: each shape's last, unless asked for all.
pub(crate) fn compared_traces<'a>(data: &'a Measurements, o: &FitOptions) -> Vec<&'a data::Trace> {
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

/// What the runs of one parameter point are compared with.
pub(crate) struct Comparison<'a> {
    pub(crate) data: &'a Measurements,
    /// The measured shapes, which a point's runs are aligned with.
    pub(crate) shapes: &'a [String],
    /// The traced interfaces ε_κ compares.
    pub(crate) traces: &'a [&'a data::Trace],
    pub(crate) kappa_window: f64,
}

/// The discrepancies of one parameter point with the data.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct PointErrors {
    pub(crate) pta: f64,
    pub(crate) kappa: f64,
    pub(crate) residuals: Residuals,
}

/// The grid's discrepancies, row-major in (A, D): NaN (and `None`) where a point is left
/// out, with the code of why.
struct OverGrid {
    pta: Vec<f64>,
    kappa: Vec<f64>,
    residuals: Vec<Option<Residuals>>,
    excluded: Vec<u8>,
}

impl Comparison<'_> {
    /// A shape's measured `(day, area)`, in the data's order.
    pub(crate) fn shape_areas(&self, shape: &str) -> Vec<(f64, f64)> {
        self.data
            .areas
            .iter()
            .filter(|p| p.shape == shape)
            .map(|p| (p.day, p.area))
            .collect()
    }

    /// A shape's traced interfaces, in the data's order.
    pub(crate) fn shape_traces<'s>(
        &'s self,
        shape: &'s str,
    ) -> impl Iterator<Item = &'s data::Trace> + 's {
        self.data.traces.iter().filter(move |t| t.shape == shape)
    }

    fn over_grid(&self, grid: &RunsByPoint, a_values: &[f64], d_values: &[f64]) -> OverGrid {
        let (na, nd) = (a_values.len(), d_values.len());
        let mut out = OverGrid {
            pta: vec![f64::NAN; na * nd],
            kappa: vec![f64::NAN; na * nd],
            residuals: vec![None; na * nd],
            excluded: vec![0u8; na * nd],
        };
        for (ia, &a) in a_values.iter().enumerate() {
            for (id, &d) in d_values.iter().enumerate() {
                let k = ia * nd + id;
                let runs: Vec<Option<&StoredRun>> = self
                    .shapes
                    .iter()
                    .map(|shape| {
                        grid.get(&(a.to_bits(), d.to_bits(), shape.clone()))
                            .copied()
                    })
                    .collect();
                match self.compare(&runs) {
                    Ok(e) => {
                        out.pta[k] = e.pta;
                        out.kappa[k] = e.kappa;
                        out.residuals[k] = Some(e.residuals);
                    }
                    Err(e) => out.excluded[k] = e.code(),
                }
            }
        }
        out
    }

    /// The discrepancies of one point's runs, one per measured shape in the order of
    /// `shapes`, summed over the shapes; or why the point is left out.
    pub(crate) fn compare(&self, runs: &[Option<&StoredRun>]) -> Result<PointErrors, Excluded> {
        combine(
            self.shapes
                .iter()
                .zip(runs)
                .map(|(shape, run)| self.compare_shape(shape, *run, None)),
        )
    }

    /// The discrepancies of one shape's run with its data, each part apart (so that
    /// [`combine`] sums them in one order whether the runs are compared together or one
    /// at a time); the likelihood's residuals moved by `correction` when there is one.
    pub(crate) fn compare_shape(
        &self,
        shape: &str,
        run: Option<&StoredRun>,
        correction: Option<&discretisation::PoreCorrection>,
    ) -> Result<ShapeErrors, Excluded> {
        let model = ModelRun::new(run.ok_or(Excluded::Missing)?);
        if model.failed() {
            return Err(Excluded::Failed);
        }
        let areas = self.shape_areas(shape);
        let mut kappa = Vec::new();
        for t in self.traces.iter().filter(|t| t.shape == shape) {
            kappa.push(epsilon_kappa(&model, t.day, &t.points, self.kappa_window)?);
        }
        let mut fronts = Vec::new();
        for (k, t) in self.shape_traces(shape).enumerate() {
            let c = correction.map(|c| &c.fronts[k][..]);
            fronts.push(front_residuals(&model, t.day, &t.points, c)?);
        }
        Ok(ShapeErrors {
            pta: epsilon_pta(&model, &areas),
            area: area_residuals(&model, &areas, correction.map(|c| &c.areas[..])),
            kappa,
            fronts,
        })
    }
}

/// One shape's discrepancies, each part as computed.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct ShapeErrors {
    pta: f64,
    area: Residuals,
    kappa: Vec<f64>,
    fronts: Vec<Residuals>,
}

/// The sum over shapes, in their order (the first shape left out leaves the point out).
pub(crate) fn combine<S: std::borrow::Borrow<ShapeErrors>>(
    parts: impl Iterator<Item = Result<S, Excluded>>,
) -> Result<PointErrors, Excluded> {
    let mut e = PointErrors {
        pta: 0.0,
        kappa: 0.0,
        residuals: Residuals::default(),
    };
    for part in parts {
        let part = part?;
        let part = part.borrow();
        e.pta += part.pta;
        e.residuals.add(part.area);
        for k in &part.kappa {
            e.kappa += k;
        }
        for f in &part.fronts {
            e.residuals.add(*f);
        }
    }
    Ok(e)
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
