//! The fit's likelihood (docs/fitting.md, "The likelihood"): measured tissue areas and
//! traced interface points scatter about the model with independent Gaussian errors,
//!
//! * `A_T^data(t) = A_T^model(t) + e`, `e ~ N(0, σ_A²)`, one σ_A for every pore and day
//!   (a pore's void area is its known initial area minus A_T, so these are the void
//!   area's residuals too), and
//! * each traced point lies at a distance `d ~ |N(0, σ_x²)|` from the model's front on
//!   its day, the nearest point of the model's interface polyline;
//!
//! and the two noise levels are unknown. For fixed model parameters the likelihood is
//! largest at `σ̂² = RSS/n` of each part, and there
//! `−2 log L = n_A (ln(RSS_A/n_A) + 1 + ln 2π) + n_x (ln(RSS_x/n_x) + 1 + ln 2π)`:
//! the profile likelihood of the model parameters, in closed form.

use super::objective::{Excluded, ModelRun};
use std::f64::consts::TAU;

/// The residual sums of squares of a comparison and how many residuals each has.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Residuals {
    /// Σ (A_T^model − A_T^data)² (mm⁴) over the measured areas.
    pub rss_area: f64,
    pub n_area: usize,
    /// Σ d² (mm²) over the traced points, d the distance to the model's front.
    pub rss_distance: f64,
    pub n_distance: usize,
}

/// `n (ln(RSS/n) + 1 + ln 2π)`: −2 log L of `n` Gaussian residuals at their maximum
/// likelihood variance RSS/n (0 without residuals). Residuals that are all zero give −∞:
/// a model that meets the data exactly.
fn profiled(rss: f64, n: usize) -> f64 {
    if n == 0 {
        return 0.0;
    }
    let n = n as f64;
    n * ((rss / n).ln() + 1.0 + TAU.ln())
}

impl Residuals {
    pub fn add(&mut self, o: Residuals) {
        self.rss_area += o.rss_area;
        self.n_area += o.n_area;
        self.rss_distance += o.rss_distance;
        self.n_distance += o.n_distance;
    }

    /// −2 log L with both noise levels profiled out.
    pub fn neg2_log_likelihood(&self) -> f64 {
        profiled(self.rss_area, self.n_area) + profiled(self.rss_distance, self.n_distance)
    }

    /// The maximum likelihood σ_A (mm²), NaN without areas.
    pub fn sigma_area(&self) -> f64 {
        (self.rss_area / self.n_area as f64).sqrt()
    }

    /// The maximum likelihood σ_x (mm), NaN without traced points.
    pub fn sigma_distance(&self) -> f64 {
        (self.rss_distance / self.n_distance as f64).sqrt()
    }
}

/// Squared area residuals of one run against its shape's measured `(day, area)`.
pub fn area_residuals(model: &ModelRun, areas: &[(f64, f64)]) -> Residuals {
    Residuals {
        rss_area: areas
            .iter()
            .map(|&(day, a)| (model.area_at(day) - a).powi(2))
            .sum(),
        n_area: areas.len(),
        ..Residuals::default()
    }
}

/// Squared distances of one traced interface's points to the run's front on its day.
pub fn front_residuals(
    model: &ModelRun,
    day: f64,
    trace: &[[f64; 2]],
) -> Result<Residuals, Excluded> {
    let mut front = model.front_at(day)?;
    let closed = model.is_pore();
    if !closed {
        // A trench repeats along x: its neighbouring periods, so a point near x = 0 or
        // the period finds the front across the seam.
        let p = model.period();
        let one = front.clone();
        front = one
            .iter()
            .map(|q| [q[0] - p, q[1]])
            .chain(one.iter().copied())
            .chain(one.iter().map(|q| [q[0] + p, q[1]]))
            .collect();
    }
    Ok(Residuals {
        rss_distance: trace
            .iter()
            .map(|&q| distance_to_polyline(q, &front, closed).powi(2))
            .sum(),
        n_distance: trace.len(),
        ..Residuals::default()
    })
}

/// Distance from `q` to the nearest point of the polyline `p` (closed: the last point
/// joins the first).
pub fn distance_to_polyline(q: [f64; 2], p: &[[f64; 2]], closed: bool) -> f64 {
    let n = p.len();
    if n == 1 {
        return (q[0] - p[0][0]).hypot(q[1] - p[0][1]);
    }
    let segments = if closed { n } else { n - 1 };
    (0..segments)
        .map(|i| crate::geometry::outline::distance_to_segment(q, p[i], p[(i + 1) % n]))
        .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_profiled_likelihood_is_the_gaussian_at_the_estimated_variance() {
        // Direct: Σ over residuals of ln(2π σ²) + r²/σ² at σ² = RSS/n.
        let r = [0.3, -0.1, 0.25, -0.4, 0.05];
        let rss: f64 = r.iter().map(|v| v * v).sum();
        let s2 = rss / r.len() as f64;
        let direct: f64 = r.iter().map(|v| (TAU * s2).ln() + v * v / s2).sum();
        let res = Residuals {
            rss_area: rss,
            n_area: r.len(),
            ..Residuals::default()
        };
        assert!((res.neg2_log_likelihood() - direct).abs() < 1e-12);
        // And that σ² is the maximum: any other variance gives a larger −2 log L.
        for f in [0.5, 0.9, 1.1, 2.0] {
            let other: f64 = r
                .iter()
                .map(|v| (TAU * s2 * f).ln() + v * v / (s2 * f))
                .sum();
            assert!(other > direct);
        }
        assert!((res.sigma_area() - s2.sqrt()).abs() < 1e-15);
        assert_eq!(Residuals::default().neg2_log_likelihood(), 0.0);
    }

    #[test]
    fn distances_to_a_polyline_are_to_its_nearest_segment() {
        let square = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        assert!((distance_to_polyline([0.5, 0.2], &square, true) - 0.2).abs() < 1e-15);
        assert!((distance_to_polyline([-0.1, 0.5], &square, true) - 0.1).abs() < 1e-15);
        // Open: the closing side from (0, 1) to (0, 0) is not there.
        assert!(
            (distance_to_polyline([-0.1, 0.5], &square, false) - 0.5f64.hypot(0.1)).abs() < 1e-15
        );
        // Beyond a corner: to the corner.
        assert!((distance_to_polyline([2.0, 2.0], &square, true) - 2f64.sqrt()).abs() < 1e-15);
    }
}
