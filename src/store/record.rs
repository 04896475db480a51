//! A run as stored: what the writer takes and the reader gives back.

use crate::experiment::PlannedRun;
use crate::simulation::auto::AutoInfo;
use crate::simulation::{RunRecord, SolverStatus};

pub use crate::experiment::registry::Attr;
use crate::experiment::registry::{self, Computed};

/// One run's group: attributes, coordinates and data.
#[derive(Clone, Debug, PartialEq)]
pub struct StoredRun {
    pub id: String,
    pub attrs: Vec<(String, Attr)>,
    pub time: Vec<f64>,
    pub s: Vec<f64>,
    /// Fields over (time, s), row-major, in the order of `layout::FIELDS`.
    pub fields: Vec<Vec<f64>>,
    /// Series over time, in the order of `layout::SERIES`.
    pub series: Vec<Vec<f64>>,
    /// What a tracked front (`curve`) adds.
    pub front: Option<StoredFront>,
}

/// A tracked front's labels and events, as stored.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StoredFront {
    /// The void each point is on, over (time, s), row-major; −1 where no point is.
    pub component: Vec<i32>,
    pub events: Vec<crate::numerics::FrontEvent>,
}

/// A per-run field over (time, s), in the order of `layout::FIELDS`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Field {
    X,
    Y,
    Rho,
    Eta,
    Kappa,
    R,
}

/// A per-run series over time, in the order of `layout::SERIES`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Series {
    N,
    Length,
    TissueArea,
    CellError,
}

/// A stored run's results (what [`StoredRun::new`] wrote of its record), typed; a value
/// the file lacks reads as NaN, 0 or empty.
#[derive(Clone, Debug, PartialEq)]
pub struct Results {
    /// The outcome's name as stored (a file of a later version may name one this
    /// version does not know).
    pub outcome: String,
    pub outcome_time: f64,
    pub detail: String,
    /// The counters of its time stepping, as the run reported them.
    pub status: SolverStatus,
    pub wall_seconds: f64,
    pub n0: f64,
    pub max_cell_error: f64,
    /// What `scheme: auto` picked and why.
    pub auto: Option<AutoInfo>,
}

impl Results {
    /// A numerical failure (a closed pore is a physical event, not one; an outcome this
    /// version does not know counts as one).
    pub fn failed(&self) -> bool {
        crate::simulation::is_failure(&self.outcome)
    }
}

impl StoredRun {
    pub fn attr(&self, name: &str) -> Option<&Attr> {
        self.attrs.iter().find(|(k, _)| k == name).map(|(_, v)| v)
    }

    /// A parameter as stored; a parameter added to the registry since the file was
    /// written reads as its default.
    pub fn param(&self, p: &registry::Param) -> Option<Attr> {
        registry::stored_or_default(p, &self.attrs)
    }

    /// A numeric parameter (NaN when the file lacks it).
    pub fn number(&self, p: &registry::Param) -> f64 {
        self.param(p).and_then(|a| a.as_f64()).unwrap_or(f64::NAN)
    }

    /// A named parameter (empty when the file lacks it).
    pub fn name(&self, p: &registry::Param) -> String {
        self.param(p)
            .and_then(|a| a.as_text().map(str::to_string))
            .unwrap_or_default()
    }

    pub fn field(&self, f: Field) -> &[f64] {
        &self.fields[f as usize]
    }

    pub fn series_of(&self, s: Series) -> &[f64] {
        &self.series[s as usize]
    }

    /// The results, typed.
    pub fn results(&self) -> Results {
        let num = |k: &str| self.attr(k).and_then(Attr::as_f64).unwrap_or(f64::NAN);
        let count = |k: &str| self.attr(k).and_then(Attr::as_f64).map_or(0, |v| v as u64);
        let text = |k: &str| {
            self.attr(k)
                .and_then(Attr::as_text)
                .unwrap_or("")
                .to_string()
        };
        let flicker_time = num("secretion_flicker_time");
        Results {
            outcome: text(crate::store::layout::OUTCOME),
            outcome_time: num("outcome_time"),
            detail: text("outcome_detail"),
            status: SolverStatus {
                steps: count("steps"),
                dt_min: num("dt_min"),
                dt_max: num("dt_max"),
                stability_ratio_max: num("stability_ratio_max"),
                stability_violations: count("stability_violations"),
                flicker_max: num("secretion_flicker_max"),
                flicker_time: flicker_time.is_finite().then_some(flicker_time),
            },
            wall_seconds: num("wall_seconds"),
            n0: num("n0"),
            max_cell_error: num("max_cell_error"),
            auto: self.attr("auto_choice").map(|_| AutoInfo {
                tolerance: num("auto_tolerance"),
                choice: text("auto_choice"),
                reason: text("auto_reason"),
                error_estimate: num("auto_error_estimate"),
                met: num("auto_met") == 1.0,
                ladder: text("auto_ladder"),
            }),
        }
    }

    /// The stored form of a finished run.
    pub fn new(planned: &PlannedRun, rec: &RunRecord) -> Self {
        let spec = &planned.spec;
        let mut attrs = geometry_attrs(planned);
        // What the run was computed with: for `scheme: auto`, what it picked.
        let nu = &rec.numerics;
        attrs.push(("id".into(), Attr::Text(planned.id.clone())));
        // Every other parameter as the registry stores it.
        let computed = Computed {
            spec,
            numerics: nu,
            label: planned.label.as_deref(),
        };
        attrs.extend(registry::attributes(&computed, &planned.params));
        attrs.extend(result_attrs(rec));
        if let Some(a) = &rec.auto {
            attrs.extend(auto_attrs(a));
        }
        let grid = crate::geometry::Grid::new(nu.cells, spec.substrate.period());
        let flat = |f: &dyn Fn(&crate::simulation::Snapshot) -> &Vec<f64>| {
            rec.snapshots
                .iter()
                .flat_map(|s| f(s).iter().copied())
                .collect::<Vec<f64>>()
        };
        StoredRun {
            id: planned.id.clone(),
            attrs,
            time: rec.series.time.clone(),
            s: grid.centres(),
            fields: vec![
                flat(&|s| &s.x),
                flat(&|s| &s.y),
                flat(&|s| &s.rho),
                flat(&|s| &s.eta),
                flat(&|s| &s.kappa),
                flat(&|s| &s.r),
            ],
            series: vec![
                rec.series.n.clone(),
                rec.series.length.clone(),
                rec.series.tissue_area.clone(),
                rec.series.cell_error.clone(),
            ],
            front: rec
                .snapshots
                .iter()
                .all(|s| !s.component.is_empty())
                .then(|| StoredFront {
                    component: rec
                        .snapshots
                        .iter()
                        .flat_map(|s| s.component.iter().copied())
                        .collect(),
                    events: rec.events.clone(),
                }),
        }
    }
}

/// Geometry parameters under their own names (`shape`, `radius`, …).
fn geometry_attrs(planned: &PlannedRun) -> Vec<(String, Attr)> {
    let mut attrs = Vec::new();
    for (k, v) in &planned.params {
        if let Some(g) = k.strip_prefix("geometry.") {
            let value = v.trim_matches('"');
            attrs.push((
                g.to_string(),
                value
                    .parse::<f64>()
                    .map(Attr::Num)
                    .unwrap_or_else(|_| Attr::Text(value.to_string())),
            ));
        }
    }
    attrs
}

/// What the run did: its outcome and the counters of its time stepping.
fn result_attrs(rec: &RunRecord) -> Vec<(String, Attr)> {
    let st = &rec.status;
    vec![
        (
            "symmetry_copies".into(),
            Attr::Int((rec.numerics.cells / rec.sector_cells.max(1)) as i64),
        ),
        (
            crate::store::layout::OUTCOME.into(),
            Attr::Text(rec.outcome.name().into()),
        ),
        ("outcome_time".into(), Attr::Num(rec.outcome_time)),
        ("outcome_detail".into(), Attr::Text(rec.detail.clone())),
        ("steps".into(), Attr::Int(st.steps as i64)),
        ("dt_min".into(), Attr::Num(st.dt_min)),
        ("dt_max".into(), Attr::Num(st.dt_max)),
        (
            "stability_ratio_max".into(),
            Attr::Num(st.stability_ratio_max),
        ),
        (
            "stability_violations".into(),
            Attr::Int(st.stability_violations as i64),
        ),
        ("secretion_flicker_max".into(), Attr::Num(st.flicker_max)),
        (
            "secretion_flicker_time".into(),
            Attr::Num(st.flicker_time.unwrap_or(f64::NAN)),
        ),
        ("wall_seconds".into(), Attr::Num(rec.wall_seconds)),
        ("n0".into(), Attr::Num(rec.n0)),
        ("max_cell_error".into(), Attr::Num(rec.max_cell_error())),
    ]
}

/// What `scheme: auto` picked and why.
fn auto_attrs(a: &AutoInfo) -> Vec<(String, Attr)> {
    vec![
        ("auto_tolerance".into(), Attr::Num(a.tolerance)),
        ("auto_choice".into(), Attr::Text(a.choice.clone())),
        ("auto_reason".into(), Attr::Text(a.reason.clone())),
        ("auto_error_estimate".into(), Attr::Num(a.error_estimate)),
        ("auto_met".into(), Attr::Int(i64::from(a.met))),
        ("auto_ladder".into(), Attr::Text(a.ladder.clone())),
    ]
}

#[cfg(test)]
mod tests {
    use super::{Field, Series};
    use crate::store::layout::{FIELDS, SERIES};

    /// The typed field and series follow the layout's order, by which they index.
    #[test]
    fn typed_fields_and_series_name_the_layouts_entries() {
        let fields = [
            (Field::X, "x"),
            (Field::Y, "y"),
            (Field::Rho, "rho"),
            (Field::Eta, "eta"),
            (Field::Kappa, "kappa"),
            (Field::R, "r"),
        ];
        for (f, name) in fields {
            assert_eq!(FIELDS[f as usize].0, name);
        }
        assert_eq!(FIELDS.len(), fields.len());
        let series = [
            (Series::N, "N"),
            (Series::Length, "L"),
            (Series::TissueArea, "tissue_area"),
            (Series::CellError, "cell_number_error"),
        ];
        for (s, name) in series {
            assert_eq!(SERIES[s as usize].0, name);
        }
        assert_eq!(SERIES.len(), series.len());
    }
}
