//! `check`: re-derive what a result file claims and compare. Reads only the file.

use super::layout::{FIELDS, SERIES};
use super::record::{Field, Series, StoredRun};

/// The verdict on one run.
#[derive(Clone, Debug, PartialEq)]
pub struct RunCheck {
    pub id: String,
    pub outcome: String,
    pub outcome_time: f64,
    pub detail: String,
    /// Worst |N(t) − N0 e^{−At}| / (N0 e^{−At}) recomputed from the stored N(t).
    pub cell_error: f64,
    /// Internal inconsistencies found, in words.
    pub problems: Vec<String>,
}

impl RunCheck {
    /// A numerical failure (a closed pore is a physical event, not one).
    pub fn failed(&self) -> bool {
        crate::simulation::is_failure(&self.outcome)
    }
}

/// Check one stored run.
pub fn check_run(r: &StoredRun) -> RunCheck {
    let res = r.results();
    let mut problems = Vec::new();
    let n = r.series_of(Series::N);
    let stored_err = r.series_of(Series::CellError);
    let eta = r.field(Field::Eta);
    let (nt, ns) = (r.time.len(), r.s.len());
    if nt == 0 || ns < 2 {
        problems.push(format!("empty run: {nt} output times, {ns} cells"));
    }
    if r.time
        .windows(2)
        .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
    {
        problems.push("time is not strictly increasing".into());
    }
    for ((name, _, _), v) in FIELDS
        .iter()
        .zip(&r.fields)
        .chain(SERIES.iter().zip(&r.series))
    {
        let want = if FIELDS.iter().any(|(f, _, _)| f == name) {
            nt * ns
        } else {
            nt
        };
        // A tracked front with fewer points than the grid is padded with NaN there.
        let padding = |i: usize| {
            want == nt * ns
                && r.front
                    .as_ref()
                    .is_some_and(|f| f.component.get(i).is_some_and(|&c| c < 0))
        };
        if v.len() != want {
            problems.push(format!("{name} holds {} values, expected {want}", v.len()));
        } else if let Some(i) = (0..v.len()).find(|&i| !v[i].is_finite() && !padding(i)) {
            problems.push(format!(
                "{name} has a non-finite value ({}) at index {i}",
                v[i]
            ));
        }
    }
    let a = r.number(&crate::experiment::registry::DEPLETION_RATE);
    if !a.is_finite() {
        problems.push("attribute depletion_rate is missing".into());
    }
    let mut cell_error = 0.0f64;
    if problems.is_empty() && nt > 0 {
        // The grid is uniform: Δs from the stored cell centres.
        let ds = r.s[1] - r.s[0];
        let n0 = n[0];
        let events = r.front.as_ref().map_or(&[][..], |f| &f.events[..]);
        for k in 0..nt {
            // The cells a front that changed its topology left behind count as kept.
            let left = crate::numerics::cells_left(events, a, r.time[k]);
            let exact = n0 * (-a * r.time[k]).exp();
            let err = (n[k] + left - exact).abs() / exact;
            cell_error = cell_error.max(err);
            if (err - stored_err[k]).abs() > 1e-9 * err.max(1e-300) + 1e-15 {
                problems.push(format!("stored cell_number_error {:.3e} at t = {} differs from the recomputed {err:.3e}", stored_err[k], r.time[k]));
                break;
            }
            let from_eta: f64 = eta[k * ns..(k + 1) * ns]
                .iter()
                .filter(|v| v.is_finite())
                .sum::<f64>()
                * ds;
            if (from_eta - n[k]).abs() > 1e-10 * n[k].abs() {
                problems.push(format!(
                    "N from the stored eta is {from_eta:.12e}, stored N is {:.12e} at t = {}",
                    n[k], r.time[k]
                ));
                break;
            }
        }
    } else {
        cell_error = f64::NAN;
    }
    RunCheck {
        id: r.id.clone(),
        outcome: res.outcome,
        outcome_time: res.outcome_time,
        detail: res.detail,
        cell_error,
        problems,
    }
}
