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
}
