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
use crate::geometry::outline::{distance_to_segment, point_on_segment, segment_parameter};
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

/// Squared area residuals of one run against its shape's measured `(day, area)`, each
/// model area moved by its `correction` when there is one (aligned with `areas`).
pub fn area_residuals(
    model: &ModelRun,
    areas: &[(f64, f64)],
    correction: Option<&[f64]>,
) -> Residuals {
    let corrected = |k: usize, a: f64| correction.map_or(a, |c| a + c[k]);
    Residuals {
        rss_area: areas
            .iter()
            .enumerate()
            .map(|(k, &(day, a))| (corrected(k, model.area_at(day)) - a).powi(2))
            .sum(),
        n_area: areas.len(),
        ..Residuals::default()
    }
}

/// The run's front on `day` as the distances are taken to it: a pore's closed polyline,
/// a trench's with its neighbouring periods (so a point near x = 0 or the period finds
/// the front across the seam); and whether it is closed.
fn front_for_distances(model: &ModelRun, day: f64) -> Result<(Vec<[f64; 2]>, bool), Excluded> {
    let front = model.front_at(day)?;
    let closed = model.is_pore();
    if closed {
        return Ok((front, closed));
    }
    let p = model.period();
    let repeated = front
        .iter()
        .map(|q| [q[0] - p, q[1]])
        .chain(front.iter().copied())
        .chain(front.iter().map(|q| [q[0] + p, q[1]]))
        .collect();
    Ok((repeated, closed))
}

/// Squared distances of one traced interface's points to the run's front on its day.
/// With a `correction` (one per point) the residual is the point's signed distance moved
/// by it, `s + c`, instead of the distance `|s|`: how [`crate::fit`] corrects its runs'
/// discretisation error to that of finer runs (docs/fitting.md, "Discretisation").
pub fn front_residuals(
    model: &ModelRun,
    day: f64,
    trace: &[[f64; 2]],
    correction: Option<&[f64]>,
) -> Result<Residuals, Excluded> {
    let (front, closed) = front_for_distances(model, day)?;
    let rss_distance = match correction {
        None => trace
            .iter()
            .map(|&q| distance_to_polyline(q, &front, closed).powi(2))
            .sum(),
        Some(c) => trace
            .iter()
            .zip(c)
            .map(|(&q, &c)| (signed_distance_to_polyline(q, &front, closed) + c).powi(2))
            .sum(),
    };
    Ok(Residuals {
        rss_distance,
        n_distance: trace.len(),
        ..Residuals::default()
    })
}

/// The signed distances of a traced interface's points to the run's front on its day.
pub fn signed_distances(
    model: &ModelRun,
    day: f64,
    trace: &[[f64; 2]],
) -> Result<Vec<f64>, Excluded> {
    let (front, closed) = front_for_distances(model, day)?;
    Ok(trace
        .iter()
        .map(|&q| signed_distance_to_polyline(q, &front, closed))
        .collect())
}

/// The distance from `q` to the polyline `p`, positive on the left of its direction of
/// travel and negative on its right. Where the nearest point is a vertex, the side is
/// taken from the sum of its two segments' unit normals (the angle-weighted
/// pseudo-normal), which tells the sides apart on both sides of a corner.
pub fn signed_distance_to_polyline(q: [f64; 2], p: &[[f64; 2]], closed: bool) -> f64 {
    let n = p.len();
    if n < 2 {
        return distance_to_polyline(q, p, closed);
    }
    let segments = if closed { n } else { n - 1 };
    let mut best = (f64::INFINITY, 0usize, 0.0f64);
    for i in 0..segments {
        let (a, b) = (p[i], p[(i + 1) % n]);
        let t = segment_parameter(q, a, b);
        // As `distance_to_segment` takes it (from the same foot), so that |s| is the
        // distance bit for bit.
        let f = point_on_segment(a, b, t);
        let d = (q[0] - f[0]).hypot(q[1] - f[1]);
        if d < best.0 {
            best = (d, i, t);
        }
    }
    let (d, i, t) = best;
    let left_normal = |k: usize| -> [f64; 2] {
        let (a, b) = (p[k % n], p[(k + 1) % n]);
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let l = dx.hypot(dy);
        if l > 0.0 {
            [-dy / l, dx / l]
        } else {
            [0.0, 0.0]
        }
    };
    let (foot_vertex, before, after) = if t <= 0.0 {
        (i, (i + segments - 1) % segments, i)
    } else if t >= 1.0 {
        ((i + 1) % n, i, (i + 1) % segments)
    } else {
        let m = left_normal(i);
        let a = p[i];
        let side = (q[0] - a[0]) * m[0] + (q[1] - a[1]) * m[1];
        return if side < 0.0 { -d } else { d };
    };
    // An open polyline's end vertex has one segment.
    let ends = !closed && ((t <= 0.0 && i == 0) || (t >= 1.0 && i + 1 == segments));
    let m = if ends {
        left_normal(i)
    } else {
        let (na, nb) = (left_normal(before), left_normal(after));
        [na[0] + nb[0], na[1] + nb[1]]
    };
    let v = p[foot_vertex];
    let side = (q[0] - v[0]) * m[0] + (q[1] - v[1]) * m[1];
    if side < 0.0 {
        -d
    } else {
        d
    }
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
        .map(|i| distance_to_segment(q, p[i], p[(i + 1) % n]))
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
    fn signed_distances_are_the_distances_with_the_side_of_the_polyline() {
        // Counter-clockwise: the left is inside.
        let square = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let points = [
            [0.5, 0.2],
            [-0.1, 0.5],
            [2.0, 2.0],
            [0.9, 0.95],
            [1.1, -0.3],
            [0.5, 0.5],
            [0.02, 0.01],
        ];
        for q in points {
            let d = distance_to_polyline(q, &square, true);
            let s = signed_distance_to_polyline(q, &square, true);
            let inside = (0.0..=1.0).contains(&q[0]) && (0.0..=1.0).contains(&q[1]);
            assert_eq!(s.abs(), d, "{q:?}");
            assert_eq!(s > 0.0, inside, "{q:?}: {s}");
        }
        // Outside beyond a corner, where the nearest point is the vertex itself.
        assert!(signed_distance_to_polyline([1.5, 1.2], &square, true) < 0.0);
        // Clockwise: the sides swap.
        let cw: Vec<[f64; 2]> = square.iter().rev().copied().collect();
        assert!(signed_distance_to_polyline([0.5, 0.2], &cw, true) < 0.0);
        // A reflex corner (an L): inside and outside near its inner vertex (1, 1).
        let l = [
            [0.0, 0.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [1.0, 1.0],
            [1.0, 2.0],
            [0.0, 2.0],
        ];
        assert!(signed_distance_to_polyline([0.9, 0.9], &l, true) > 0.0);
        assert!(signed_distance_to_polyline([1.1, 1.1], &l, true) < 0.0);
        // Open: a line along x, the left above it, past its ends too.
        let line = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]];
        assert!(signed_distance_to_polyline([0.5, 0.3], &line, false) > 0.0);
        assert!(signed_distance_to_polyline([1.0, -0.3], &line, false) < 0.0);
        assert!(signed_distance_to_polyline([2.5, 0.1], &line, false) > 0.0);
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
