//! The fit's runs corrected to finer runs (docs/fitting.md, "Discretisation"). D is read
//! from the shape of a pore's corners at the µm level, where the error of the fit's own
//! runs is of the same order as D's signal: on the real outlines, halving or doubling D
//! moves the day-7 fronts by 3 µm at most, a 256-cell run's front is 0.4 µm from a
//! 2048-cell one's at worst, and a fit at 256 cells of data made at 1024 finds D 11 %
//! high with an interval of a few per cent when there is no noise. So at the estimate
//! each fitted pore is run again on `refine`× its cells, and from then on each residual
//! of the fit's runs is moved by the difference the finer run makes there: the signed
//! distance of each traced point, and each area. The correction is held fixed while the
//! search and the profiles move (a deferred correction: the discretisation error changes
//! slowly with the parameters), and made again at the corrected estimate, [`ROUNDS`] in
//! all.

use super::evaluate::Evaluator;
use super::likelihood::signed_distances;
use super::objective::{Excluded, ModelRun};
use super::Comparison;
use crate::measured::Correction;
use crate::store::StoredRun;

/// Corrections made, each at the estimate the one before it gave.
pub const ROUNDS: usize = 2;

/// What one fitted pore's residuals are moved by: its finer run's minus its own, at the
/// point the correction was made.
#[derive(Clone, Debug, PartialEq)]
pub struct PoreCorrection {
    /// Per measured area of the pore, in the data's order (mm²).
    pub areas: Vec<f64>,
    /// Per traced interface of the pore (in the data's order), per point (mm).
    pub fronts: Vec<Vec<f64>>,
}

impl PoreCorrection {
    /// The correction of `shape`'s residuals: `fine` minus `coarse`, both run at the same
    /// parameters.
    pub(crate) fn of(
        comparison: &Comparison,
        shape: &str,
        coarse: &StoredRun,
        fine: &StoredRun,
    ) -> Result<Self, Excluded> {
        let (c, f) = (ModelRun::new(coarse), ModelRun::new(fine));
        if c.failed() || f.failed() {
            return Err(Excluded::Failed);
        }
        let areas = comparison
            .shape_areas(shape)
            .iter()
            .map(|&(day, _)| f.area_at(day) - c.area_at(day))
            .collect();
        let mut fronts = Vec::new();
        for t in comparison.shape_traces(shape) {
            let (sc, sf) = (
                signed_distances(&c, t.day, &t.points)?,
                signed_distances(&f, t.day, &t.points)?,
            );
            fronts.push(sf.iter().zip(&sc).map(|(f, c)| f - c).collect());
        }
        Ok(PoreCorrection { areas, fronts })
    }
}

/// Correct `ev`'s residuals to runs `factor`× finer at `values`; `None` when interrupted.
pub(crate) fn correct(
    ev: &mut Evaluator,
    values: &[f64],
    factor: usize,
    record: &mut Correction,
) -> Option<Result<(), Excluded>> {
    let pores = ev.corrections_at(values, factor)?;
    Some(pores.map(|pores| {
        measure(record, &pores);
        ev.set_corrections(pores);
    }))
}

/// Record a round's corrections in `record`.
fn measure(record: &mut Correction, pores: &[PoreCorrection]) {
    let distances = || pores.iter().flat_map(|p| p.fronts.iter().flatten());
    let n = distances().count().max(1) as f64;
    record.rms_distance = (distances().map(|c| c * c).sum::<f64>() / n).sqrt();
    record.max_distance = distances().fold(0.0, |m, c| m.max(c.abs()));
    record.max_area = pores
        .iter()
        .flat_map(|p| p.areas.iter())
        .fold(0.0, |m, c| m.max(c.abs()));
    record.rounds += 1;
}
