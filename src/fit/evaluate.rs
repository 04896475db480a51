//! The model at a parameter point, for the estimate, the profiles and the predictions:
//! one run per pore (the manifest's run of that pore at the grid's best point with the
//! free parameters changed, in memory), compared with the fitted data and read at the
//! held-out days. Every (parameter point, pore) is run at most once in a fit: a cache
//! keyed by the point's values (their bits) and the pore keeps what each run gave, so a
//! point the search, a profile or a prediction asks for again costs nothing, and the
//! cache counts how often that happened.

use super::data::AreaPoint;
use super::discretisation::PoreCorrection;
use super::objective::{Excluded, ModelRun};
use super::settings::Bounded;
use super::{Comparison, FitError, PointErrors, ShapeErrors};
use crate::experiment::PlannedRun;
use crate::store::StoredRun;
use rayon::prelude::*;
use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, Ordering};

/// What one pore's run at one parameter point gave.
#[derive(Clone, Debug)]
struct PoreOutcome {
    /// Its comparison with the fitted data (pores with held-out data only: nothing).
    errors: Result<ShapeErrors, Excluded>,
    /// The model's tissue area at each of its held-out rows (NaN: the run failed).
    held: Vec<f64>,
}

/// How the cache served the runs asked for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CacheStats {
    /// Pore runs asked for (a parameter point asks for one per pore it needs).
    pub asked: usize,
    /// Pore runs made.
    pub computed: usize,
    /// Pore runs served from the cache (asked − computed).
    pub hits: usize,
}

/// Runs the model at parameter points, each (point, pore) once.
pub(crate) struct Evaluator<'a> {
    /// The pores: the fitted ones (in the comparison's order) first, then those with
    /// held-out data only.
    pores: Vec<String>,
    templates: Vec<&'a PlannedRun>,
    fitted: usize,
    free: Vec<Bounded>,
    comparison: &'a Comparison<'a>,
    held: &'a [AreaPoint],
    /// For each pore, the indices of its held-out rows.
    held_of: Vec<Vec<usize>>,
    pool: rayon::ThreadPool,
    cancel: &'a AtomicBool,
    cache: HashMap<(Vec<u64>, usize), PoreOutcome>,
    stats: CacheStats,
    /// Per fitted pore, what its residuals are moved by (`super::discretisation`).
    corrections: Option<Vec<PoreCorrection>>,
}

impl<'a> Evaluator<'a> {
    /// `pores` and `templates` aligned, the comparison's shapes first.
    pub(crate) fn new(
        pores: Vec<String>,
        templates: Vec<&'a PlannedRun>,
        free: Vec<Bounded>,
        comparison: &'a Comparison<'a>,
        held: &'a [AreaPoint],
        jobs: usize,
        cancel: &'a AtomicBool,
    ) -> Result<Self, FitError> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(jobs.max(1))
            .build()
            .map_err(|e| FitError(format!("cannot start the fit's threads: {e}")))?;
        let held_of = pores
            .iter()
            .map(|p| (0..held.len()).filter(|&i| &held[i].shape == p).collect())
            .collect();
        Ok(Evaluator {
            fitted: comparison.shapes.len(),
            pores,
            templates,
            free,
            comparison,
            held,
            held_of,
            pool,
            cancel,
            cache: HashMap::new(),
            stats: CacheStats::default(),
            corrections: None,
        })
    }

    /// The physics of the first pore's run at the grid's best point: where the search
    /// starts, and what a parameter that is not free keeps.
    pub fn template_physics(&self) -> &crate::model::Physics {
        &self.templates[0].spec.physics
    }

    pub fn free(&self) -> &[Bounded] {
        &self.free
    }

    pub fn stats(&self) -> CacheStats {
        self.stats
    }

    pub fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }

    /// The held-out rows the predictions are of.
    pub fn held(&self) -> &[AreaPoint] {
        self.held
    }

    /// The pores `which` run at `values`, on `factor`× the manifest's cells; `None` when
    /// interrupted.
    fn run(&self, values: &[f64], which: &[usize], factor: usize) -> Option<Vec<StoredRun>> {
        let (templates, free, cancel) = (&self.templates, &self.free, self.cancel);
        self.pool.install(|| {
            which
                .par_iter()
                .map(|&p| {
                    let mut planned = templates[p].clone();
                    for (b, &v) in free.iter().zip(values) {
                        b.free.set(&mut planned.spec.physics, v);
                    }
                    planned.spec.numerics.cells *= factor;
                    crate::simulation::run_cancellable(&planned.spec, cancel)
                        .map(|rec| StoredRun::new(&planned, &rec))
                })
                .collect()
        })
    }

    /// Each fitted pore's correction to runs `factor`× finer at `values` (`Err` when a
    /// pore cannot be compared there), or `None` when interrupted.
    pub(crate) fn corrections_at(
        &self,
        values: &[f64],
        factor: usize,
    ) -> Option<Result<Vec<PoreCorrection>, Excluded>> {
        let which: Vec<usize> = (0..self.fitted).collect();
        let coarse = self.run(values, &which, 1)?;
        let fine = self.run(values, &which, factor)?;
        Some(
            which
                .iter()
                .map(|&p| PoreCorrection::of(self.comparison, &self.pores[p], &coarse[p], &fine[p]))
                .collect(),
        )
    }

    /// Move the fitted pores' residuals by `corrections` from now on. The runs made so
    /// far were compared without them, so they are forgotten (and made again if asked
    /// for).
    pub(crate) fn set_corrections(&mut self, corrections: Vec<PoreCorrection>) {
        self.corrections = Some(corrections);
        self.cache.clear();
    }

    /// Make sure the pores `which` are run at `values`; false when interrupted.
    fn ensure(&mut self, values: &[f64], which: &[usize]) -> bool {
        let key: Vec<u64> = values.iter().map(|v| v.to_bits()).collect();
        self.stats.asked += which.len();
        let missing: Vec<usize> = which
            .iter()
            .copied()
            .filter(|&p| !self.cache.contains_key(&(key.clone(), p)))
            .collect();
        self.stats.hits += which.len() - missing.len();
        if missing.is_empty() {
            return true;
        }
        // Interrupted: nothing remembered.
        let Some(made) = self.run(values, &missing, 1) else {
            return false;
        };
        self.stats.computed += missing.len();
        for (&p, run) in missing.iter().zip(&made) {
            let model = ModelRun::new(run);
            let errors = if p < self.fitted {
                let correction = self.corrections.as_ref().map(|c| &c[p]);
                self.comparison
                    .compare_shape(&self.pores[p], Some(run), correction)
            } else {
                Err(Excluded::Missing)
            };
            let held = self.held_of[p]
                .iter()
                .map(|&i| {
                    if model.failed() {
                        f64::NAN
                    } else {
                        model.area_at(self.held[i].day)
                    }
                })
                .collect();
            self.cache
                .insert((key.clone(), p), PoreOutcome { errors, held });
        }
        true
    }

    /// The fitted data's discrepancies at `values` (`Err` why the point is not
    /// comparable), or `None` when interrupted.
    pub(crate) fn errors(&mut self, values: &[f64]) -> Option<Result<PointErrors, Excluded>> {
        let which: Vec<usize> = (0..self.fitted).collect();
        if !self.ensure(values, &which) {
            return None;
        }
        let key: Vec<u64> = values.iter().map(|v| v.to_bits()).collect();
        let parts = which.iter().map(|&p| {
            self.cache[&(key.clone(), p)]
                .errors
                .as_ref()
                .map_err(|e| *e)
        });
        Some(super::combine(parts))
    }

    /// The model's tissue area at each held-out row at `values` (aligned with
    /// [`Self::held`]), or `None` when interrupted.
    pub fn predictions(&mut self, values: &[f64]) -> Option<Vec<f64>> {
        let which: Vec<usize> = (0..self.pores.len())
            .filter(|&p| !self.held_of[p].is_empty())
            .collect();
        if !self.ensure(values, &which) {
            return None;
        }
        let key: Vec<u64> = values.iter().map(|v| v.to_bits()).collect();
        let mut out = vec![f64::NAN; self.held.len()];
        for &p in &which {
            let o = &self.cache[&(key.clone(), p)];
            for (&i, &v) in self.held_of[p].iter().zip(&o.held) {
                out[i] = v;
            }
        }
        Some(out)
    }
}
