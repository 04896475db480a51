//! The two discrepancies of the paper's error function (appendix "Error function for
//! parameter estimation") between one stored run and the measurements of its shape:
//!
//! * `ε_PTA = Σ_t |A_T^model(t) − A_T^data(t)|` over the data days (mm²), and
//! * `ε_κ = Σ_i |κ^model_i − κ^data_i|² Δℓ_i` over the points of a traced interface
//!   (1/mm), `Δℓ_i` the length of the data segment from point i to i + 1.
//!
//! The paper does not say how κ is taken from a traced interface, nor where on the model
//! interface point i lies. Here the model interface is resampled at each data point's
//! parameter (its polar angle about the pore centre, or its x in a trench), and both
//! polylines get the same curvature estimate: the signed circle through the points k
//! before and k after (Menger curvature), k set so that the window spans a chosen arc
//! length. Estimating both the same way keeps the estimator's own bias out of ε_κ, and
//! the window keeps tracing noise of a few µm from dominating it.

use crate::geometry::{kind_of_shape, Kind};
use crate::model::menger;

use crate::store::{Field, Series, StoredRun};
use std::f64::consts::TAU;

/// Why a run cannot be compared with the data.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Excluded {
    /// The pore closed before a day with a traced interface: no model interface to
    /// compare, while the data still has one.
    Closed,
    /// The run ended with a numerical failure: its numbers are not a model prediction.
    Failed,
    /// The manifest has no run of a measured shape at this (A, D).
    Missing,
}

impl Excluded {
    /// Code stored in the `excluded` dataset (0 means included).
    pub fn code(self) -> u8 {
        match self {
            Excluded::Closed => 1,
            Excluded::Failed => 2,
            Excluded::Missing => 3,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Excluded::Closed => "pore closed before the traced interface's day",
            Excluded::Failed => "numerical failure",
            Excluded::Missing => "no run of a measured shape",
        }
    }
}

/// A stored run seen as a function of time: tissue area and interface.
pub struct ModelRun<'a> {
    run: &'a StoredRun,
    polar: bool,
    /// Centre of the polar frame (pores).
    centre: [f64; 2],
    period: f64,
    n: usize,
}

impl<'a> ModelRun<'a> {
    pub fn new(run: &'a StoredRun) -> Self {
        let shape = run.name(&crate::experiment::registry::SHAPE);
        let polar = kind_of_shape(&shape) == Kind::Pore;
        let n = run.s.len();
        let period = if n > 1 {
            (run.s[1] - run.s[0]) * n as f64
        } else {
            TAU
        };
        let mut centre = [0.0, 0.0];
        if polar && n > 0 {
            // Read the frame from the data: x = c_x + R cos θ at every point.
            let (x, y, r) = (
                run.field(Field::X),
                run.field(Field::Y),
                run.field(Field::R),
            );
            for j in 0..n {
                centre[0] += (x[j] - r[j] * run.s[j].cos()) / n as f64;
                centre[1] += (y[j] - r[j] * run.s[j].sin()) / n as f64;
            }
        }
        ModelRun {
            run,
            polar,
            centre,
            period,
            n,
        }
    }

    pub fn is_pore(&self) -> bool {
        self.polar
    }

    pub fn failed(&self) -> bool {
        self.run.results().failed()
    }

    /// The last stored time.
    pub fn last_time(&self) -> f64 {
        self.run.time.last().copied().unwrap_or(f64::NAN)
    }

    /// Frames and weight bracketing `day`, or `None` past the last frame.
    fn bracket(&self, day: f64) -> Option<(usize, usize, f64)> {
        let t = &self.run.time;
        let last = *t.last()?;
        if day > last + 1e-9 * last.abs().max(1.0) {
            return None;
        }
        let j = t.partition_point(|&v| v < day).min(t.len() - 1);
        if j == 0 || t[j] == day {
            return Some((j, j, 0.0));
        }
        let w = (day - t[j - 1]) / (t[j] - t[j - 1]);
        Some((j - 1, j, w))
    }

    /// Model tissue area produced at `day` (mm²), linear in time between outputs. After
    /// a pore closed the pore is full: its area stays at the last stored value.
    pub fn area_at(&self, day: f64) -> f64 {
        let a = self.run.series_of(Series::TissueArea);
        match self.bracket(day) {
            Some((i, j, w)) => a[i] + w * (a[j] - a[i]),
            None => a.last().copied().unwrap_or(f64::NAN),
        }
    }

    /// Thickness r(s) (h or R) at `day`, linear in time between outputs.
    pub fn thickness_at(&self, day: f64) -> Result<Vec<f64>, Excluded> {
        let (i, j, w) = self.bracket(day).ok_or(Excluded::Closed)?;
        let r = self.run.field(Field::R);
        let n = self.n;
        Ok((0..n)
            .map(|k| r[i * n + k] + w * (r[j * n + k] - r[i * n + k]))
            .collect())
    }

    /// The model interface at `day` as a polyline (closed for a pore), its points linear
    /// in time between outputs.
    pub fn front_at(&self, day: f64) -> Result<Vec<[f64; 2]>, Excluded> {
        let (i, j, w) = self.bracket(day).ok_or(Excluded::Closed)?;
        let (x, y) = (self.run.field(Field::X), self.run.field(Field::Y));
        let n = self.n;
        let at = |v: &[f64], k: usize| v[i * n + k] + w * (v[j * n + k] - v[i * n + k]);
        Ok((0..n).map(|k| [at(x, k), at(y, k)]).collect())
    }

    /// The trench's period (its x repeats with it); a pore's polar period is 2π.
    pub fn period(&self) -> f64 {
        self.period
    }

    /// The model interface point at the parameter of data point `p`: same polar angle
    /// about the centre (pores), same x (trenches).
    pub fn point_at(&self, thickness: &[f64], p: [f64; 2]) -> [f64; 2] {
        let s = if self.polar {
            (p[1] - self.centre[1]).atan2(p[0] - self.centre[0])
        } else {
            p[0]
        };
        let r = periodic_interpolate(&self.run.s, thickness, self.period, s);
        if self.polar {
            [self.centre[0] + r * s.cos(), self.centre[1] + r * s.sin()]
        } else {
            [p[0], r]
        }
    }
}

/// Linear interpolation of samples `v` at cell centres `s` (uniform, period `period`).
fn periodic_interpolate(s: &[f64], v: &[f64], period: f64, at: f64) -> f64 {
    let n = s.len();
    let ds = period / n as f64;
    let u = ((at - s[0]) / ds).rem_euclid(n as f64);
    let i = (u.floor() as usize).min(n - 1);
    let w = u - i as f64;
    v[i] + w * (v[(i + 1) % n] - v[i])
}

/// Signed curvature at each point of a polyline from the circle through the points `k`
/// before and after it; the paper's sign (a left turn, concave for the tissue, is
/// negative). On an open polyline the first and last `k` points have none.
pub fn windowed_curvature(p: &[[f64; 2]], closed: bool, k: usize) -> Vec<Option<f64>> {
    let n = p.len();
    (0..n)
        .map(|i| {
            let (a, c) = if closed {
                ((i + n - k % n) % n, (i + k) % n)
            } else if i >= k && i + k < n {
                (i - k, i + k)
            } else {
                return None;
            };
            Some(menger(p[a], p[i], p[c]))
        })
        .collect()
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (b[0] - a[0]).hypot(b[1] - a[1])
}

/// Points either side that make the curvature window span about `window` mm of the
/// polyline (at least one; at most what the polyline has).
pub fn window_points(p: &[[f64; 2]], closed: bool, window: f64) -> usize {
    let n = p.len();
    let segs = if closed { n } else { n - 1 };
    let length: f64 = (0..segs).map(|i| dist(p[i], p[(i + 1) % n])).sum();
    let mean = length / segs as f64;
    // The window is the chord from i − k to i + k: 2k segments.
    let k = (window / (2.0 * mean)).round() as usize;
    let cap = (n - 1) / 2;
    k.clamp(1, cap.max(1))
}

/// ε_PTA of one run against the measured areas of its shape.
pub fn epsilon_pta(model: &ModelRun, areas: &[(f64, f64)]) -> f64 {
    areas
        .iter()
        .map(|&(day, a)| (model.area_at(day) - a).abs())
        .sum()
}

/// ε_κ of one run against one traced interface.
pub fn epsilon_kappa(
    model: &ModelRun,
    day: f64,
    trace: &[[f64; 2]],
    window: f64,
) -> Result<f64, Excluded> {
    let thickness = model.thickness_at(day)?;
    let closed = model.is_pore();
    let on_model: Vec<[f64; 2]> = trace
        .iter()
        .map(|&p| model.point_at(&thickness, p))
        .collect();
    let k = window_points(trace, closed, window);
    let kd = windowed_curvature(trace, closed, k);
    let km = windowed_curvature(&on_model, closed, k);
    let n = trace.len();
    let segs = if closed { n } else { n - 1 };
    Ok((0..segs)
        .filter_map(|i| {
            let (d, m) = (kd[i]?, km[i]?);
            Some((m - d).powi(2) * dist(trace[i], trace[(i + 1) % n]))
        })
        .sum())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn circle(n: usize, r: f64, c: [f64; 2]) -> Vec<[f64; 2]> {
        (0..n)
            .map(|i| {
                let t = TAU * i as f64 / n as f64;
                [c[0] + r * t.cos(), c[1] + r * t.sin()]
            })
            .collect()
    }

    #[test]
    fn windowed_curvature_of_a_circle_is_exact_in_either_sense() {
        let p = circle(60, 0.4, [0.1, -0.2]);
        for k in [1, 3, 7] {
            for v in windowed_curvature(&p, true, k) {
                assert!((v.unwrap() + 1.0 / 0.4).abs() < 1e-12);
            }
        }
        let mut q = p.clone();
        q.reverse();
        for v in windowed_curvature(&q, true, 2) {
            assert!((v.unwrap() - 1.0 / 0.4).abs() < 1e-12);
        }
    }

    #[test]
    fn open_polylines_have_no_curvature_within_the_window_of_their_ends() {
        let p: Vec<[f64; 2]> = (0..10).map(|i| [i as f64, 0.0]).collect();
        let k = windowed_curvature(&p, false, 2);
        assert!(k[0].is_none() && k[1].is_none() && k[8].is_none() && k[9].is_none());
        assert!(k[2..8].iter().all(|v| *v == Some(0.0)));
    }

    #[test]
    fn window_spans_the_asked_arc_length() {
        let p = circle(100, 1.0, [0.0, 0.0]);
        let seg = TAU / 100.0;
        assert_eq!(window_points(&p, true, 10.0 * seg), 5);
        assert_eq!(window_points(&p, true, 0.0), 1);
        assert_eq!(window_points(&p, true, 1e6), 49);
    }

    #[test]
    fn periodic_interpolation_wraps_and_is_exact_at_centres() {
        let n = 8;
        let s: Vec<f64> = (0..n).map(|i| (i as f64 + 0.5) * TAU / n as f64).collect();
        let v: Vec<f64> = (0..n).map(|i| i as f64).collect();
        assert_eq!(periodic_interpolate(&s, &v, TAU, s[3]), 3.0);
        // Halfway between the last centre and the first, across the seam, either way.
        assert!((periodic_interpolate(&s, &v, TAU, 0.0) - 3.5).abs() < 1e-12);
        assert!((periodic_interpolate(&s, &v, TAU, TAU) - 3.5).abs() < 1e-12);
        // −Δs/2 is the last centre, one period back.
        assert!((periodic_interpolate(&s, &v, TAU, -TAU / 16.0) - 7.0).abs() < 1e-9);
    }
}
