//! Quantities recorded at each output time.

use super::factory::Layout;
use crate::model::menger_curvature;
use crate::numerics::{InterfaceView, Tracked};

/// The interface at one output time.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Snapshot {
    pub t: f64,
    /// Interface points γ = (x, y) in mm.
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// Cell density rho (mm/day with kf0 = 1).
    pub rho: Vec<f64>,
    /// Projected density eta = rho g.
    pub eta: Vec<f64>,
    /// Signed curvature (1/mm), negative where concave.
    pub kappa: Vec<f64>,
    /// Thickness h or R (mm).
    pub r: Vec<f64>,
    /// Which void each point is on, for a tracked front (`curve`; empty otherwise);
    /// [`NO_POINT`] past the last point when there are fewer points than the grid's.
    pub component: Vec<i32>,
}

/// The `component` of a padding entry (the other fields there are NaN).
pub const NO_POINT: i32 = -1;

/// Scalars over the output times.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Series {
    pub time: Vec<f64>,
    /// Total cells `N = ∫ eta ds`.
    pub n: Vec<f64>,
    /// Interface length `L = ∫ g ds`.
    pub length: Vec<f64>,
    /// Tissue area produced `A_T`.
    pub tissue_area: Vec<f64>,
    /// `|N − N0 e^{−A t}| / (N0 e^{−A t})`.
    pub cell_error: Vec<f64>,
}

impl Series {
    pub fn push(&mut self, t: f64, n: f64, l: f64, a: f64, err: f64) {
        self.time.push(t);
        self.n.push(n);
        self.length.push(l);
        self.tissue_area.push(a);
        self.cell_error.push(err);
    }
}

/// Fraction of the cells whose concave-only secretion state (on where κ < −flat) differs
/// from both neighbours': the law switching on and off from cell to cell, where κ hovers
/// about zero. Resolved activation fronts give a few such cells, flicker many.
pub fn flicker_fraction(kappa: &[f64], flat: f64) -> f64 {
    let n = kappa.len();
    if n < 3 {
        return 0.0;
    }
    let on = |i: usize| kappa[i] < -flat;
    let isolated = (0..n)
        .filter(|&i| {
            let (l, r) = (on((i + n - 1) % n), on((i + 1) % n));
            on(i) != l && on(i) != r
        })
        .count();
    isolated as f64 / n as f64
}

/// Snapshot plus `(N, L, A_T)` of an interface.
pub(super) fn measure(v: &InterfaceView, t: f64, layout: &Layout) -> (Snapshot, f64, f64, f64) {
    let p = layout.param;
    let [cx, cy] = layout.centre;
    let (x, y): (Vec<f64>, Vec<f64>) = layout
        .s
        .iter()
        .zip(&v.r)
        .map(|(&s, &r)| {
            let [x, y] = p.point(s, r);
            (x + cx, y + cy)
        })
        .unzip();
    let mut kappa = vec![0.0; x.len()];
    menger_curvature(&x, &y, |q, t| p.wrap(q, t), &mut kappa);
    let ds = layout.grid.ds;
    let n: f64 = v.eta.iter().sum::<f64>() * ds;
    let l: f64 = v.g.iter().sum::<f64>() * ds;
    let a: f64 = layout
        .r0
        .iter()
        .zip(&v.r)
        .map(|(&r0, &r)| p.area_density(r0, r))
        .sum::<f64>()
        * ds;
    let snapshot = Snapshot {
        t,
        x,
        y,
        rho: v.rho.clone(),
        eta: v.eta.clone(),
        kappa,
        r: v.r.clone(),
        component: Vec::new(),
    };
    (snapshot, n, l, a)
}

/// [`measure`] of a scheme that tracks its points itself (`curve`): the points,
/// curvature and tissue area as it tracks them.
pub(super) fn measure_tracked(
    v: &InterfaceView,
    points: Tracked,
    t: f64,
    layout: &Layout,
) -> (Snapshot, f64, f64, f64) {
    let ds = layout.grid.ds;
    let n: f64 = v.eta.iter().sum::<f64>() * ds;
    let l: f64 = v.g.iter().sum::<f64>() * ds;
    // The file's width is the grid's: a front with fewer points is padded.
    let width = layout.grid.cells;
    let pad = |mut v: Vec<f64>| {
        v.resize(width.max(v.len()), f64::NAN);
        v
    };
    let mut component = points.component;
    component.resize(width.max(component.len()), NO_POINT);
    let snapshot = Snapshot {
        t,
        x: pad(points.x),
        y: pad(points.y),
        rho: pad(v.rho.clone()),
        eta: pad(v.eta.clone()),
        kappa: pad(points.kappa),
        r: pad(v.r.clone()),
        component,
    };
    (snapshot, n, l, points.tissue_area)
}
