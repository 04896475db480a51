//! How a run ended.

use crate::numerics::{Health, HealthBounds};

crate::named! {
    /// How a run ended, as result files store it.
    pub enum Outcome as "outcome" {
        Completed = "completed",
        /// The pore radius reached (near) zero, or the polar parameterisation broke down.
        PoreClosed = "pore_closed",
        /// A NaN or infinity appeared in the state.
        NonFinite = "non_finite",
        /// Cell density went negative.
        NegativeDensity = "negative_density",
        /// Density or slope grew without bound.
        Unstable = "unstable",
        /// The run used its step budget before the end time.
        StepLimit = "step_limit",
        /// ρ oscillates from cell to cell over much of the interface (an unstable step
        /// caught before it blows up).
        Oscillating = "oscillating",
        /// The cell number drifted from N0 e^{−At} by more than
        /// `numerics.cell_error_limit` (a non-conservative scheme losing or making cells).
        NotConserved = "cells_not_conserved",
    }
}

impl Outcome {
    /// A numerical failure: anything but a completed run or a pore that closed, which is
    /// a physical event.
    pub fn is_failure(self) -> bool {
        !matches!(self, Outcome::Completed | Outcome::PoreClosed)
    }
}

/// Whether the outcome named `name` (as stored in result files) is a numerical failure;
/// a name that is no outcome's counts as one.
pub fn is_failure(name: &str) -> bool {
    name.parse::<Outcome>().map_or(true, Outcome::is_failure)
}

/// `max rho / mean rho` beyond which a run is declared to have blown up.
pub const BLOWUP_RATIO: f64 = 1e6;
/// `|r_s| / R` beyond which the polar parameterisation is no longer usable (the tangent
/// is within 0.06° of a ray from the centre).
pub const RADIAL_TANGENT: f64 = 1e3;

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
    /// Largest relative cell-number error a run may reach.
    pub cell_error_limit: f64,
}

/// Fraction of zigzagging cells from which a run counts as oscillating: a grid-scale
/// oscillation makes about every other cell an extremum (1/2); resolved states have a
/// handful of extrema (the paper's scenes reach 0.03 at most, at shock corners).
pub const OSCILLATION_FRACTION: f64 = 0.25;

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
    if h.zigzag_fraction > OSCILLATION_FRACTION {
        return Some((
            Outcome::Oscillating,
            format!(
                "ρ zigzags from cell to cell at {:.0} % of the cells",
                100.0 * h.zigzag_fraction
            ),
        ));
    }
    let drift = (h.eta_sum - x.eta_sum) / x.eta_sum;
    if drift.abs() > x.cell_error_limit {
        return Some((
            Outcome::NotConserved,
            format!(
                "the scheme has {} {:.2} % of the cells (limit {} %)",
                if drift < 0.0 { "lost" } else { "made" },
                100.0 * drift.abs(),
                100.0 * x.cell_error_limit
            ),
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

/// Whether a state with these bounds on its health surely passes every check of
/// [`judge`] (`judge` of its exact [`Health`] would give `None`). `false` says nothing:
/// the caller then judges the exact health, so that every outcome, its time and its
/// words are the exact check's.
pub(super) fn surely_passes(b: &HealthBounds, x: &Expect) -> bool {
    let usable = b.in_range && b.eta_sum.is_finite() && x.eta_sum > 0.0 && x.eta_sum.is_finite();
    if !usable || b.g_sum_lo <= 0.0 {
        return false;
    }
    // At most the mean density `judge` computes (0 < g_sum ≤ g_sum_hi), with a margin far
    // above the rounding of its threshold products.
    let mean_lo = x.eta_sum / b.g_sum_hi * (1.0 - 1e-9);
    let drift = (b.eta_sum - x.eta_sum) / x.eta_sum;
    // Each of `judge`'s checks in its order, as it may fail given the bounds (the exact
    // values' checks written as `judge` writes them).
    let may_fail = [
        b.min_rho_lo < -NEGATIVE_TOLERANCE * mean_lo,
        b.max_rho_hi > BLOWUP_RATIO * mean_lo,
        b.eta_sum > CELL_GROWTH_LIMIT * x.eta_sum,
        b.max_abs_slope > BLOWUP_RATIO * (1.0 + x.slope0),
        b.zigzag_hi > OSCILLATION_FRACTION,
        drift.abs() > x.cell_error_limit,
        x.polar && b.min_r <= x.closure_radius,
        x.polar && b.slope_ratio_hi > RADIAL_TANGENT,
    ];
    !may_fail.contains(&true)
}
