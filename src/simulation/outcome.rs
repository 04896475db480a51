//! How a run ended.

use super::{BLOWUP_RATIO, RADIAL_TANGENT};
use crate::numerics::Health;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    Completed,
    /// The pore radius reached (near) zero, or the polar parameterisation broke down.
    PoreClosed,
    /// A NaN or infinity appeared in the state.
    NonFinite,
    /// Cell density went negative.
    NegativeDensity,
    /// Density or slope grew without bound.
    Unstable,
    /// The run used its step budget before the end time.
    StepLimit,
}

impl Outcome {
    pub fn name(self) -> &'static str {
        match self {
            Outcome::Completed => "completed",
            Outcome::PoreClosed => "pore_closed",
            Outcome::NonFinite => "non_finite",
            Outcome::NegativeDensity => "negative_density",
            Outcome::Unstable => "unstable",
            Outcome::StepLimit => "step_limit",
        }
    }
}

/// Whether the outcome named `name` (as stored in result files) is a numerical failure:
/// anything but a completed run or a pore that closed, which is a physical event.
pub fn is_failure(name: &str) -> bool {
    !matches!(name, "completed" | "pore_closed")
}

/// Relative size of a negative density that is more than round-off.
const NEGATIVE_TOLERANCE: f64 = 1e-12;

/// Factor by which a non-conservative scheme may create cells before the run counts as
/// blown up (its cell-number error is measured and reported below that).
const CELL_GROWTH_LIMIT: f64 = 100.0;

/// What the checks compare against: the closed-form cell number and the limits.
pub(super) struct Expect {
    /// `N0 e^{−A t} / Δs`, comparable with `Health::eta_sum`.
    pub eta_sum: f64,
    pub polar: bool,
    pub closure_radius: f64,
    pub slope0: f64,
}

/// The first check the state fails, in order of severity, with the reason in words.
pub(super) fn judge(h: &Health, x: &Expect) -> Option<(Outcome, String)> {
    // The mean density the cells should have: the exact N over the current length.
    let mean_rho = x.eta_sum / h.g_sum;
    if !h.finite || !h.eta_sum.is_finite() || !h.g_sum.is_finite() {
        return Some((
            Outcome::NonFinite,
            "the state holds a NaN or an infinity".into(),
        ));
    }
    if h.min_rho < -NEGATIVE_TOLERANCE * mean_rho.abs() {
        return Some((
            Outcome::NegativeDensity,
            format!("cell density fell to {:.3e}", h.min_rho),
        ));
    }
    if h.max_rho > BLOWUP_RATIO * mean_rho {
        return Some((
            Outcome::Unstable,
            format!("max density is {:.3e} times the mean", h.max_rho / mean_rho),
        ));
    }
    if h.eta_sum > CELL_GROWTH_LIMIT * x.eta_sum {
        return Some((
            Outcome::Unstable,
            format!(
                "the scheme has multiplied the cells by {:.3e}",
                h.eta_sum / x.eta_sum
            ),
        ));
    }
    if h.max_abs_slope > BLOWUP_RATIO * (1.0 + x.slope0) {
        return Some((
            Outcome::Unstable,
            format!("the interface slope grew to {:.3e}", h.max_abs_slope),
        ));
    }
    if x.polar && h.min_r <= x.closure_radius {
        return Some((
            Outcome::PoreClosed,
            format!("the pore radius fell to {:.3e} mm", h.min_r),
        ));
    }
    if x.polar && h.max_slope_ratio > RADIAL_TANGENT {
        return Some((
            Outcome::PoreClosed,
            format!(
                "|R_θ|/R reached {:.3e}: the interface is no longer a graph over θ",
                h.max_slope_ratio
            ),
        ));
    }
    None
}
