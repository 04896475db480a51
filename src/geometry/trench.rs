//! Trench substrates: periodic height profiles `h(x)`.

use super::{Kind, Shape, Symmetry};
use std::f64::consts::PI;

/// Initial height of a trench-like cavity, periodic on `[0, period)`.
#[derive(Clone, Debug, PartialEq)]
pub enum TrenchProfile {
    /// `h(x) = mean + amplitude cos(2π k x / period)`: `cos(k x)` on the paper's `[0, 2π)`.
    Cosine {
        mean: f64,
        amplitude: f64,
        wavenumber: u32,
        period: f64,
    },
    /// `h(x) = height`.
    Flat { height: f64, period: f64 },
    /// Periodic piecewise-linear interpolation of `(x, h)` points with strictly
    /// increasing `x` in `[0, period)`; the last point joins the first across the period.
    PiecewiseLinear { points: Vec<[f64; 2]>, period: f64 },
}

impl Shape for TrenchProfile {
    fn kind(&self) -> Kind {
        Kind::Trench
    }
    fn symmetry(&self) -> Symmetry {
        match self {
            TrenchProfile::Cosine { wavenumber, .. } => Symmetry::Order(*wavenumber as usize),
            TrenchProfile::Flat { .. } => Symmetry::Any,
            TrenchProfile::PiecewiseLinear { .. } => Symmetry::Order(1),
        }
    }
    fn mirror_axis(&self) -> Option<f64> {
        match self {
            // A crest of the cosine.
            TrenchProfile::Cosine { .. } | TrenchProfile::Flat { .. } => Some(0.0),
            TrenchProfile::PiecewiseLinear { .. } => None,
        }
    }
    fn period(&self) -> f64 {
        match self {
            TrenchProfile::Cosine { period, .. }
            | TrenchProfile::Flat { period, .. }
            | TrenchProfile::PiecewiseLinear { period, .. } => *period,
        }
    }
    fn r(&self, x: f64) -> f64 {
        match self {
            TrenchProfile::Cosine {
                mean,
                amplitude,
                wavenumber,
                period,
            } => mean + amplitude * (2.0 * PI * f64::from(*wavenumber) * x / period).cos(),
            TrenchProfile::Flat { height, .. } => *height,
            TrenchProfile::PiecewiseLinear { points, period } => {
                let x = x.rem_euclid(*period);
                let n = points.len();
                // The segment after the last point wraps to the first point one period on.
                let k = points.partition_point(|p| p[0] <= x);
                let (a, b) = if k == 0 {
                    let last = points[n - 1];
                    ([last[0] - period, last[1]], points[0])
                } else if k == n {
                    let first = points[0];
                    (points[n - 1], [first[0] + period, first[1]])
                } else {
                    (points[k - 1], points[k])
                };
                a[1] + (b[1] - a[1]) * (x - a[0]) / (b[0] - a[0])
            }
        }
    }
    fn arc_length(&self, a: f64, b: f64) -> f64 {
        match self {
            TrenchProfile::Flat { .. } => b - a,
            TrenchProfile::Cosine {
                amplitude,
                wavenumber,
                period,
                ..
            } => {
                // Smooth: composite Gauss–Legendre of the metric, to round-off over a cell.
                let k = 2.0 * PI * f64::from(*wavenumber) / period;
                let g = |x: f64| (1.0 + (amplitude * k * (k * x).sin()).powi(2)).sqrt();
                let parts = 8;
                let h = (b - a) / parts as f64;
                (0..parts)
                    .map(|j| {
                        let x0 = a + j as f64 * h;
                        super::quadrature::gauss_legendre(g, x0, x0 + h)
                    })
                    .sum()
            }
            TrenchProfile::PiecewiseLinear { points, period } => {
                // Chords between the breaks inside [a, b]: exact on each straight piece.
                let cuts = super::periodic_cuts(a, b, points.iter().map(|p| p[0]), *period);
                cuts.windows(2)
                    .map(|w| (w[1] - w[0]).hypot(self.r(w[1]) - self.r(w[0])))
                    .sum()
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arc_lengths_are_exact_on_straight_pieces_and_converged_on_the_cosine() {
        let zigzag = TrenchProfile::PiecewiseLinear {
            points: vec![[1.0, 0.0], [2.0, 1.0]],
            period: 3.0,
        };
        // From x = 0.5 (h = 0.25, on the piece wrapping from x = 2 − 3) over both corners
        // to x = 2.5 (h = 0.75).
        let exact = 2.0 * 0.5f64.hypot(0.25) + 2f64.sqrt();
        assert!((zigzag.arc_length(0.5, 2.5) - exact).abs() < 1e-14);
        let cosine = TrenchProfile::Cosine {
            mean: 2.0,
            amplitude: 0.5,
            wavenumber: 3,
            period: 2.0 * PI,
        };
        // Against a fine polyline, whose error is (Δx)² / 24 of the curvature's order.
        let m = 200_000;
        let h = 0.7 / m as f64;
        let poly: f64 = (0..m)
            .map(|j| {
                let (a, b) = (0.1 + j as f64 * h, 0.1 + (j + 1) as f64 * h);
                h.hypot(cosine.r(b) - cosine.r(a))
            })
            .sum();
        assert!((cosine.arc_length(0.1, 0.8) - poly).abs() < 1e-10);
    }
}
