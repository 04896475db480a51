//! Measured pore data and the error map a fit makes of them: the types only, below both
//! the fit that computes them ([`crate::fit`]) and the store that writes them
//! ([`crate::store`]), so that neither room reaches into the other.

/// Measured tissue area produced, A_T, of one shape on one day.
#[derive(Clone, Debug, PartialEq)]
pub struct AreaPoint {
    pub shape: String,
    pub day: f64,
    pub area: f64,
    pub line: usize,
}

/// A traced interface: points in order along it, in the run's frame (mm; for a pore the
/// origin is the pore's centre as the tool places it, see docs/fitting.md).
#[derive(Clone, Debug, PartialEq)]
pub struct Trace {
    pub shape: String,
    pub day: f64,
    pub points: Vec<[f64; 2]>,
    /// Line of its first point.
    pub line: usize,
}

/// Everything measured, with the files' text kept for the record.
#[derive(Clone, Debug, PartialEq)]
pub struct Measurements {
    pub areas: Vec<AreaPoint>,
    pub traces: Vec<Trace>,
    pub areas_file: String,
    pub areas_text: String,
    pub interface_file: String,
    pub interface_text: String,
}

/// The error map over the grid, row-major in (A, D): the paper's ε and its parts, and
/// the likelihood's residual sums and −2 log L.
#[derive(Clone, Debug, PartialEq)]
pub struct ErrorMap {
    /// Depletion rates A (1/day), increasing.
    pub depletion_rate: Vec<f64>,
    /// Diffusivities D (mm²/day), increasing.
    pub diffusivity: Vec<f64>,
    pub epsilon_pta: Vec<f64>,
    pub epsilon_kappa: Vec<f64>,
    pub epsilon: Vec<f64>,
    /// Σ (A_T^model − A_T^data)² over the measured areas (mm⁴).
    pub rss_area: Vec<f64>,
    /// Σ d² over the traced points, d the distance to the model's front (mm²).
    pub rss_distance: Vec<f64>,
    /// −2 log L with the noise levels profiled out (`fit::likelihood`).
    pub neg2_log_likelihood: Vec<f64>,
    /// How many areas and traced points the likelihood compares.
    pub n_area: usize,
    pub n_distance: usize,
    /// 0 where compared, else the code of why not (`fit::objective::Excluded::code`).
    pub excluded: Vec<u8>,
    pub alpha: f64,
    pub alpha_rule: String,
    pub kappa_window: f64,
    /// Measured shapes, sorted.
    pub shapes: Vec<String>,
    /// (shape, day) of each traced interface compared.
    pub interfaces: Vec<(String, f64)>,
    /// Data days compared per shape, as `shape:day,day,…`.
    pub area_days: Vec<String>,
    /// Grid index (i_A, i_D) of the smallest ε, and of ε_PTA and ε_κ alone.
    pub best: Option<(usize, usize)>,
    pub best_pta: Option<(usize, usize)>,
    pub best_kappa: Option<(usize, usize)>,
    /// Grid index of the smallest −2 log L.
    pub best_likelihood: Option<(usize, usize)>,
}

impl ErrorMap {
    pub fn at(&self, v: &[f64], i: (usize, usize)) -> f64 {
        v[i.0 * self.diffusivity.len() + i.1]
    }
}

/// A free parameter of an estimate: its search range, where the search began and ended.
#[derive(Clone, Debug, PartialEq)]
pub struct FreeEstimate {
    /// `depletion_rate`, `diffusivity` or `v0`.
    pub name: &'static str,
    pub unit: &'static str,
    pub lower: f64,
    pub upper: f64,
    /// `linear` or `log`.
    pub scale: &'static str,
    /// The grid's best point (clamped into the bounds).
    pub start: f64,
    pub value: f64,
}

/// The estimate: the objective minimised over the free parameters, from the grid's best
/// point, by runs made for it.
#[derive(Clone, Debug, PartialEq)]
pub struct Estimate {
    /// `epsilon` or `likelihood`.
    pub objective: &'static str,
    pub free: Vec<FreeEstimate>,
    /// A (1/day), D (mm²/day) and v0 = kf0·rho0 (mm/day) at the estimate, the fixed ones
    /// at the grid's best point (v0 of the first measured shape's run).
    pub depletion_rate: f64,
    pub diffusivity: f64,
    pub v0: f64,
    /// The objective at the estimate, and at the start as the estimate's runs give it.
    pub value: f64,
    pub start_value: f64,
    /// Both objectives and the noise levels (σ̂_A in mm², σ̂_x in mm) at the estimate.
    pub epsilon: f64,
    pub neg2_log_likelihood: f64,
    pub sigma_area: f64,
    pub sigma_distance: f64,
    /// Distinct parameter points run.
    pub evaluations: usize,
    pub converged: bool,
    pub seconds: f64,
    /// Each distinct point run, in order: `[A, D, v0, objective]` (NaN: left out).
    pub trace: Vec<[f64; 4]>,
    /// With `fit.refine` above 1: how the runs were corrected.
    pub correction: Option<Correction>,
}

/// The estimate's correction of its runs to finer runs (`crate::fit::discretisation`):
/// how large the last round's corrections were, and what the estimate was before.
#[derive(Clone, Debug, PartialEq)]
pub struct Correction {
    /// The finer runs' cells over the fit's.
    pub factor: usize,
    pub rounds: usize,
    /// Root mean square and largest |correction| of the traced points' distances (mm),
    /// and the largest of the areas' (mm²).
    pub rms_distance: f64,
    pub max_distance: f64,
    pub max_area: f64,
    /// The free parameters' values before any correction, in the estimate's order.
    pub uncorrected: Vec<f64>,
}

impl Correction {
    pub fn new(factor: usize, uncorrected: Vec<f64>) -> Self {
        Correction {
            factor,
            rounds: 0,
            rms_distance: 0.0,
            max_distance: 0.0,
            max_area: 0.0,
            uncorrected,
        }
    }
}

/// One end of a profile-likelihood interval.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum IntervalEnd {
    /// Where the profile crosses the threshold (linear between the points either side).
    At(f64),
    /// The profile stays below the threshold as far as it was walked: up to the
    /// parameter's bound (`at_bound`), or to the last point (`at_bound` false: the walk's
    /// point budget ran out, or beyond it the model could not be compared). `last` is the
    /// parameter's value there. There is no number for this end.
    Open { at_bound: bool, last: f64 },
}

impl IntervalEnd {
    /// The end's value, NaN when open.
    pub fn value(self) -> f64 {
        match self {
            IntervalEnd::At(v) => v,
            IntervalEnd::Open { .. } => f64::NAN,
        }
    }
    pub fn is_open(self) -> bool {
        matches!(self, IntervalEnd::Open { .. })
    }
}

/// The profile likelihood of one free parameter: at each point the parameter is fixed
/// and the other free parameters re-optimised.
#[derive(Clone, Debug, PartialEq)]
pub struct Profile {
    /// `depletion_rate`, `diffusivity` or `v0`, its symbol and unit.
    pub name: &'static str,
    pub symbol: &'static str,
    pub unit: &'static str,
    /// The parameter's values, increasing (the estimate's among them).
    pub values: Vec<f64>,
    /// −2 log L at each, the others re-optimised (NaN: not comparable).
    pub neg2_log_likelihood: Vec<f64>,
    /// The other free parameters' re-optimised values: (name, unit, values).
    pub others: Vec<(&'static str, &'static str, Vec<f64>)>,
    pub sigma_area: Vec<f64>,
    pub sigma_distance: Vec<f64>,
    /// Whether each point's re-optimisation converged (always, with nothing else free).
    pub converged: Vec<bool>,
    /// The estimate's value of the parameter.
    pub estimate: f64,
    /// The 95 % interval.
    pub lower: IntervalEnd,
    pub upper: IntervalEnd,
    /// A point outside the interval is below the threshold again: the profile is rough
    /// or has another minimum, and the interval (from the first crossings) is not to be
    /// trusted as it stands.
    pub returns_below: bool,
    /// Distinct parameter points the profile asked for (its re-optimisations').
    pub evaluations: usize,
}

/// A held-out area and what the fit predicts for it.
#[derive(Clone, Debug, PartialEq)]
pub struct Predicted {
    pub shape: String,
    pub day: f64,
    /// Measured tissue area A_T (mm²).
    pub measured: f64,
    /// The model's at the estimate.
    pub at_estimate: f64,
    /// The range of the model's over the parameter sets inside the profiles' 95 %
    /// intervals (the confidence band), and that widened by the observation noise
    /// (± z σ̂_A: the prediction interval).
    pub confidence: (f64, f64),
    pub prediction: (f64, f64),
}

impl Predicted {
    pub fn inside(&self) -> bool {
        self.prediction.0 <= self.measured && self.measured <= self.prediction.1
    }
}

/// Predictions of the held-out areas.
#[derive(Clone, Debug, PartialEq)]
pub struct Prediction {
    /// The day held out.
    pub day: f64,
    pub rows: Vec<Predicted>,
    /// σ̂_A at the estimate (mm²) and the normal quantile the noise is widened by.
    pub sigma_area: f64,
    pub z: f64,
    /// Parameter sets the band is the range over (the estimate, the profile points
    /// inside the intervals and the interpolated ends).
    pub parameter_sets: usize,
}

/// A fit's uncertainty: the profiles and intervals, the held-out predictions, and how the
/// runs were reused.
#[derive(Clone, Debug, PartialEq)]
pub struct Uncertainty {
    /// χ²₁(0.95): an interval is where −2 log L is within this of its minimum.
    pub threshold: f64,
    /// −2 log L at the estimate, and the least over the estimate and every profile
    /// point (below the estimate's only if a profile found a better point).
    pub estimate_value: f64,
    pub minimum: f64,
    pub profiles: Vec<Profile>,
    pub prediction: Option<Prediction>,
    /// Pore runs asked for, made, and served by the cache over the whole fit (estimate,
    /// profiles and predictions).
    pub runs_asked: usize,
    pub runs_computed: usize,
    pub cache_hits: usize,
    pub seconds: f64,
}
