//! `curve`: the model on any simple closed outline, star-shaped or not (front tracking).
//!
//! The interface is a closed polygon, counter-clockwise about the void it grows into.
//! Each vertex `i` carries the cells `M_i` of its dual cell, the half of each edge that
//! touches it (length `h_i = (ℓ_{i−1} + ℓ_i)/2`), so `ρ_i = M_i / h_i`. Three choices make
//! the discrete model keep the continuum's two balances exactly:
//!
//! - **Cells** change only by fluxes through the edge midpoints (diffusion along the
//!   interface, `J = D (ρ_i − ρ_{i+1}) / ℓ_i`) and by depletion, integrated exactly
//!   (`M e^{−A dt}`): `N = Σ M_i` is conserved to round-off. Crowding needs no term of its
//!   own: a concave stretch of the polygon shortens as it advances, its dual cells with
//!   it, and `ρ = M/h` rises.
//! - **Area**: where the tissue is concave (the polygon turns left), a vertex moves
//!   along the bisector of its two edges' normals by
//!   `w_i = s_i (n_{i−1} + n_i) / (1 + n_{i−1}·n_i)`, `s_i = kf ρ_i`, so that each of its
//!   two edges sees it advance by exactly `s_i` along that edge's normal. Were every
//!   vertex so moved, the void would shrink at `dA/dt = −Σ_i h_i s_i`: the tissue area
//!   law `dA_T/dt = ∫ kf ρ ds` of the continuum. Tissue-convex vertices move otherwise
//!   (below): under the concave-only law they do not move at all (`kf = 0` there), so
//!   the semi-discrete law holds; under the constant law each step is projected onto
//!   `dA_T/dt = kf N` (see `Curve::motion`), which then holds to round-off.
//! - **Corners**: at a tissue-concave corner that rule is Huygens' construction: the
//!   vertex follows the bisector at `s / cos(θ/2)` (θ its turning angle) and the two sides
//!   stay straight, which is where the exact front puts a kink (a shock). The cells
//!   running into it gather in the corner's dual cell, which shrinks with its two edges.
//!   Where the tissue is convex (the polygon turns right) the exact front has no kink: a
//!   corner opens at once into an arc about it (a fan), on which the cells thin out. The
//!   mitre would keep such a corner sharp and ahead of the arc; there a vertex moves by
//!   `s_i` along its bisector instead, onto the arc, and the edges beside it, which
//!   lengthen, are split on the arc (below) until the fan is resolved.
//!
//! The vertex count stays fixed: an edge shorter than [`MERGE`] × the mean spacing has
//! its two vertices merged (cells added, the new vertex where the neighbouring edges'
//! lines meet, moved along the line that keeps the polygon's area), and the longest edge
//! is split: the new vertex on the arc its ends' curvatures describe (the mean of the
//! two between right turns; the smaller between left turns, and the chord beside a
//! kink), each new half-edge at the density of the vertex it touches. Both keep `N` to
//! round-off; the area a split on an arc adds is given back by the projection above.
//!
//! Time: Strang splitting of diffusion (TR-BDF2, implicit, so D sets no step limit) and
//! the front's motion (SSP-RK3, the cells riding on their vertices), the step limited so
//! that no vertex moves more than half of an edge it bounds; depletion exact, through
//! the motion's own time (see `Curve::take_step`).

mod solver;
pub mod topology;

pub use solver::CurveSolver;

use crate::model::{Physics, FLAT_CURVATURE};
use crate::numerics::tridiagonal::CyclicFactor;
use crate::numerics::{StepInfo, StepPolicy};

/// The time stepping as ids and files name it.
pub const STEPPING: &str = "strang-trbdf2-ssprk3";

/// An edge shorter than this fraction of the mean spacing `L/n` is merged away.
pub const MERGE: f64 = 0.3;
/// While the longest edge is longer than this multiple of the mean spacing, the shortest
/// one is merged and the longest split, if the shortest is below [`TRADE`].
pub const SPLIT: f64 = 2.0;
/// See [`SPLIT`].
pub const TRADE: f64 = 0.7;
/// A left turn sharper than this (radians, about 29°) at a vertex is a corner the
/// points do not resolve as a curve: a split beside two of them stays on the chord.
pub const KINK_TURN: f64 = 0.5;

/// Vertex velocities at one state, and the edges' tangents and lengths they came from.
#[derive(Clone, Debug, Default)]
struct Rates {
    wx: Vec<f64>,
    wy: Vec<f64>,
    tx: Vec<f64>,
    ty: Vec<f64>,
    len: Vec<f64>,
}

/// The polygon and its cells.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CurveState {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// Cells on each vertex's dual cell.
    pub m: Vec<f64>,
}

impl CurveState {
    pub fn len(&self) -> usize {
        self.x.len()
    }

    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    fn resize(&mut self, n: usize) {
        self.x.resize(n, 0.0);
        self.y.resize(n, 0.0);
        self.m.resize(n, 0.0);
    }

    /// `ℓ_i`, the length of edge `i → i+1`.
    pub fn edge_lengths(&self) -> Vec<f64> {
        let mut len = Vec::new();
        edge_lengths_into(self, &mut len);
        len
    }

    /// `h_i`, each vertex's dual length.
    pub fn dual_lengths(&self) -> Vec<f64> {
        let l = self.edge_lengths();
        let n = l.len();
        (0..n).map(|i| 0.5 * (l[(i + n - 1) % n] + l[i])).collect()
    }

    /// The density `ρ_i = M_i / h_i` at each vertex.
    pub fn density(&self) -> Vec<f64> {
        self.dual_lengths()
            .iter()
            .zip(&self.m)
            .map(|(h, m)| m / h)
            .collect()
    }

    /// Curvature at each vertex, `−θ_i / h_i` (negative where the interface is concave
    /// seen from the tissue, as on a circular pore: −1/R).
    pub fn curvature(&self) -> Vec<f64> {
        let n = self.len();
        let h = self.dual_lengths();
        (0..n)
            .map(|i| -turning(self, (i + n - 1) % n, i, (i + 1) % n) / h[i])
            .collect()
    }

    /// `N = Σ M_i`.
    pub fn cells(&self) -> f64 {
        self.m.iter().sum()
    }

    /// `L = Σ ℓ_i`.
    pub fn length(&self) -> f64 {
        self.edge_lengths().iter().sum()
    }

    /// The void's area (shoelace, positive counter-clockwise).
    pub fn area(&self) -> f64 {
        let n = self.len();
        0.5 * (0..n)
            .map(|i| {
                let j = (i + 1) % n;
                self.x[i] * self.y[j] - self.x[j] * self.y[i]
            })
            .sum::<f64>()
    }
}

/// Signed turning angle at vertex `i` from edge `a → i` to edge `i → b` (positive left).
fn turning(s: &CurveState, a: usize, i: usize, b: usize) -> f64 {
    let (ux, uy) = (s.x[i] - s.x[a], s.y[i] - s.y[a]);
    let (vx, vy) = (s.x[b] - s.x[i], s.y[b] - s.y[i]);
    (ux * vy - uy * vx).atan2(ux * vx + uy * vy)
}

/// The `curve` scheme bound to one run's state.
#[derive(Clone, Debug)]
pub struct Curve {
    state: CurveState,
    previous: CurveState,
    stage: [CurveState; 2],
    rates: Rates,
    diffusion: Diffusion,
    phys: Physics,
    /// Curvature treated as zero by the concave-only law (1/length units, as `kt`).
    flat: f64,
    /// Merges and splits so far.
    remeshes: usize,
}

/// Why points cannot start a `curve` run.
#[derive(Clone, Debug, PartialEq)]
pub enum CurveError {
    TooFewPoints(usize),
    /// The points run clockwise (or enclose no area): the void must be on their left.
    NotCounterClockwise,
}

impl std::fmt::Display for CurveError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CurveError::TooFewPoints(n) => write!(f, "a curve needs at least 8 points, got {n}"),
            CurveError::NotCounterClockwise => {
                f.write_str("the points must run counter-clockwise about the void")
            }
        }
    }
}

impl std::error::Error for CurveError {}

impl Curve {
    /// A front on `points` (counter-clockwise about the void) with uniform density `rho0`.
    pub fn new(points: &[[f64; 2]], phys: Physics) -> Result<Self, CurveError> {
        if points.len() < crate::numerics::MIN_CELLS {
            return Err(CurveError::TooFewPoints(points.len()));
        }
        let mut state = CurveState {
            x: points.iter().map(|p| p[0]).collect(),
            y: points.iter().map(|p| p[1]).collect(),
            m: vec![0.0; points.len()],
        };
        if state.area() <= 0.0 {
            return Err(CurveError::NotCounterClockwise);
        }
        state.m = state.dual_lengths().iter().map(|h| phys.rho0 * h).collect();
        let flat = FLAT_CURVATURE / state.length();
        Ok(Curve::from_state(state, phys, flat))
    }

    /// A front on `state` as it is (a part of a front that pinched, with its parent's
    /// `flat`).
    fn from_state(state: CurveState, phys: Physics, flat: f64) -> Self {
        Curve {
            previous: state.clone(),
            stage: [state.clone(), state.clone()],
            state,
            rates: Rates::default(),
            diffusion: Diffusion::default(),
            phys,
            flat,
            remeshes: 0,
        }
    }

    /// A front on a closed curve sampled at `n` points of equal parameter spacing.
    pub fn sampled(
        n: usize,
        curve: impl Fn(f64) -> [f64; 2],
        phys: Physics,
    ) -> Result<Self, CurveError> {
        let points: Vec<[f64; 2]> = (0..n).map(|i| curve(i as f64 / n as f64)).collect();
        Curve::new(&points, phys)
    }

    pub fn state(&self) -> &CurveState {
        &self.state
    }

    /// Merges (each paired with a split) since the start.
    pub fn remeshes(&self) -> usize {
        self.remeshes
    }

    /// Advance by one step no longer than `max_dt`, at `safety` × the stable step; returns
    /// the step taken.
    pub fn advance(&mut self, safety: f64, max_dt: f64) -> f64 {
        self.take_step(StepPolicy::Adaptive { safety }, max_dt).dt
    }

    /// One step by `policy`, no longer than `max_dt`.
    fn take_step(&mut self, policy: StepPolicy, max_dt: f64) -> StepInfo {
        self.previous.clone_from(&self.state);
        let limit = rates(&self.state, &self.phys, self.flat, &mut self.rates);
        let dt = match policy {
            StepPolicy::Adaptive { safety } => safety * limit,
            StepPolicy::Fixed { dt } => dt,
        }
        .min(max_dt);
        // Strang splitting: diffusion over dt/2, motion over dt, diffusion over dt/2.
        // Depletion scales every M by e^(−At) and the velocities with them (they are
        // linear in M), so it commutes with diffusion, and the motion under it is the
        // motion with the cells fixed over σ = (1 − e^(−A dt))/A: exact, whatever dt.
        let d = self.phys.diffusivity;
        self.diffusion.advance(&mut self.state, d, 0.5 * dt);
        let a = self.phys.depletion_rate;
        let sigma = if a == 0.0 {
            dt
        } else {
            -(-a * dt).exp_m1() / a
        };
        self.motion(sigma);
        self.diffusion.advance(&mut self.state, d, 0.5 * dt);
        self.deplete(dt);
        let (pairs, added) = remesh(&mut self.state, &mut self.rates.len);
        if added != 0.0 {
            // A split on an arc moves its new vertex off the chord; the area it adds is
            // given back uniformly, so remeshing keeps the area law.
            let target = self.state.area() - added;
            project_area(&mut self.state, target, &mut self.rates);
        }
        self.remeshes += pairs;
        StepInfo {
            dt,
            dt_limit: limit,
        }
    }

    fn deplete(&mut self, dt: f64) {
        if self.phys.depletion_rate != 0.0 {
            let decay = (-self.phys.depletion_rate * dt).exp();
            self.state.m.iter_mut().for_each(|m| *m *= decay);
        }
    }

    /// The front's motion over `dt` with the cells fixed on their vertices: SSP-RK3 in
    /// Shu–Osher form.
    fn motion(&mut self, dt: f64) {
        let [s1, s2] = &mut self.stage;
        rates(&self.state, &self.phys, self.flat, &mut self.rates);
        euler(&self.state, &self.rates, dt, s1);
        rates(s1, &self.phys, self.flat, &mut self.rates);
        euler(s1, &self.rates, dt, s2);
        combine(0.75, &self.state, 0.25, s2, s1);
        rates(s1, &self.phys, self.flat, &mut self.rates);
        euler(s1, &self.rates, dt, s2);
        let u = std::mem::take(&mut self.state);
        combine(1.0 / 3.0, &u, 2.0 / 3.0, s2, &mut self.state);
        if !self.phys.secretion_law.needs_curvature() {
            // With one kf the exact motion takes `kf N dt` off the area, whatever the
            // shape; Runge–Kutta keeps that only to its own order.
            let target = u.area() - self.phys.kf0 * u.cells() * dt;
            project_area(&mut self.state, target, &mut self.rates);
        }
        self.stage[1] = u;
    }

    /// Undo the last step.
    pub fn rollback(&mut self) {
        self.state.clone_from(&self.previous);
    }

    /// The stable step of the current state (see [`rates`]).
    fn limit(&mut self) -> f64 {
        rates(&self.state, &self.phys, self.flat, &mut self.rates)
    }
}

/// Diffusion along the interface on a fixed polygon,
/// `h_i ρ_i' = D [(ρ_{i−1} − ρ_i)/ℓ_{i−1} + (ρ_{i+1} − ρ_i)/ℓ_i]`, by TR-BDF2 (second
/// order and L-stable, so a step far beyond the explicit limit damps the fastest modes
/// instead of ringing). Each stage solves a cyclic tridiagonal system, and the cells
/// after it are the cells before plus each edge's flux given to one side and taken from
/// the other, so that `N = Σ M` is kept to round-off, not to the solve's residual.
#[derive(Clone, Debug, Default)]
struct Diffusion {
    rho: Vec<f64>,
    start: Vec<f64>,
    h: Vec<f64>,
    inv_l: Vec<f64>,
    a: Vec<f64>,
    b: Vec<f64>,
    c: Vec<f64>,
    matrix: CyclicFactor,
}

/// TR-BDF2's split point `γ = 2 − √2`: L-stable, and both stages solve with the same
/// matrix `H − (1 − 1/√2) dt K`, factored once.
const GAMMA: f64 = 2.0 - std::f64::consts::SQRT_2;

impl Diffusion {
    fn advance(&mut self, s: &mut CurveState, d: f64, dt: f64) {
        if d == 0.0 || dt == 0.0 {
            return;
        }
        let n = s.len();
        edge_lengths_into(s, &mut self.inv_l);
        self.h.resize(n, 0.0);
        for i in 0..n {
            self.h[i] = 0.5 * (self.inv_l[if i == 0 { n - 1 } else { i - 1 }] + self.inv_l[i]);
        }
        self.inv_l.iter_mut().for_each(|l| *l = 1.0 / *l);
        // Trapezoid to γ dt: (H − τK) ρ* = Mⁿ + τ K ρⁿ, τ = γ dt / 2; then BDF2 to dt:
        // (H − τK) ρⁿ⁺¹ = (M* − (1−γ)² Mⁿ) / (γ(2−γ)), the same τ = (1−γ) dt/(2−γ).
        let tau = 0.5 * GAMMA * dt;
        self.factor(d, tau);
        self.start.clone_from(&s.m);
        self.rho.clear();
        self.rho.extend(s.m.iter().zip(&self.h).map(|(m, h)| m / h));
        self.add_flux(d, tau, &mut s.m);
        self.solve(&s.m);
        self.add_flux(d, tau, &mut s.m);
        // M* + q (M* − Mⁿ), q = (1−γ)²/(γ(2−γ)): the weights' sum is 1 exactly, where
        // 1/(γ(2−γ)) − q rounds away from it and would bias N every step.
        let q = (1.0 - GAMMA) * (1.0 - GAMMA) / (GAMMA * (2.0 - GAMMA));
        for (m, m0) in s.m.iter_mut().zip(&self.start) {
            *m += q * (*m - m0);
        }
        self.solve(&s.m);
        self.add_flux(d, tau, &mut s.m);
    }

    /// `m += c K ρ` with `ρ = self.rho`, through each edge's flux (added to one side and
    /// taken from the other, so `Σ m` is kept to round-off): after a solve of
    /// `(H − cK) ρ = m`, this turns `m` into the cells `H ρ` of the solution.
    fn add_flux(&self, d: f64, c: f64, m: &mut [f64]) {
        let n = m.len();
        for i in 0..n {
            let j = if i + 1 == n { 0 } else { i + 1 };
            let flux = c * d * (self.rho[i] - self.rho[j]) * self.inv_l[i];
            m[i] -= flux;
            m[j] += flux;
        }
    }

    /// Factor `H − cK` on the current polygon.
    fn factor(&mut self, d: f64, c: f64) {
        let n = self.h.len();
        self.a.resize(n, 0.0);
        self.b.resize(n, 0.0);
        self.c.resize(n, 0.0);
        for i in 0..n {
            let im = if i == 0 { n - 1 } else { i - 1 };
            self.a[i] = -c * d * self.inv_l[im];
            self.c[i] = -c * d * self.inv_l[i];
            self.b[i] = self.h[i] - self.a[i] - self.c[i];
        }
        self.matrix.factor(&self.a, &self.b, &self.c);
    }

    /// `self.rho` = the solution of `(H − cK) ρ = rhs` with the factored matrix.
    fn solve(&mut self, rhs: &[f64]) {
        self.rho.clear();
        self.rho.extend_from_slice(rhs);
        self.matrix.solve(&mut self.rho);
    }
}

/// `out = a·u + b·v` for the vertices; the cells are those of `u` (the motion does not
/// change them, and `a·m + b·m` would round away from `m`).
fn combine(a: f64, u: &CurveState, b: f64, v: &CurveState, out: &mut CurveState) {
    out.resize(u.len());
    for (o, (p, q)) in [(&mut out.x, (&u.x, &v.x)), (&mut out.y, (&u.y, &v.y))] {
        for ((o, p), q) in o.iter_mut().zip(p).zip(q) {
            *o = a * p + b * q;
        }
    }
    out.m.copy_from_slice(&u.m);
}

/// `out = s + dt · rates` (the cells ride along unchanged).
fn euler(s: &CurveState, r: &Rates, dt: f64, out: &mut CurveState) {
    out.resize(s.len());
    for i in 0..s.len() {
        out.x[i] = s.x[i] + dt * r.wx[i];
        out.y[i] = s.y[i] + dt * r.wy[i];
        out.m[i] = s.m[i];
    }
}

/// Vertex velocities of `s` into `out`; returns the stable step: no vertex moves more
/// than half of either edge it bounds.
fn rates(s: &CurveState, phys: &Physics, flat: f64, out: &mut Rates) -> f64 {
    let n = s.len();
    for v in [
        &mut out.wx,
        &mut out.wy,
        &mut out.tx,
        &mut out.ty,
        &mut out.len,
    ] {
        v.resize(n, 0.0);
    }
    // Edge i: unit tangent (its left normal (−t_y, t_x) points into the void) and length.
    for i in 0..n {
        let j = if i + 1 == n { 0 } else { i + 1 };
        let (dx, dy) = (s.x[j] - s.x[i], s.y[j] - s.y[i]);
        let l = (dx * dx + dy * dy).sqrt();
        (out.tx[i], out.ty[i], out.len[i]) = (dx / l, dy / l, l);
    }
    let law = phys.secretion_law;
    let curvature = law.needs_curvature();
    let (tx, ty, len) = (&out.tx, &out.ty, &out.len);
    for i in 0..n {
        let im = if i == 0 { n - 1 } else { i - 1 };
        let h = 0.5 * (len[im] + len[i]);
        let dot = tx[im] * tx[i] + ty[im] * ty[i];
        let cross = tx[im] * ty[i] - ty[im] * tx[i];
        let kf = if curvature {
            law.kf(phys.kf0, -cross.atan2(dot) / h, flat)
        } else {
            phys.kf0
        };
        // Tissue-concave (left turn): w = s (n_{i−1} + n_i) / (1 + n_{i−1}·n_i), the
        // mitre. Tissue-convex (right turn): w = s (n_{i−1} + n_i) / |n_{i−1} + n_i|,
        // speed s along the bisector, which puts the vertex on Huygens' arc about the
        // corner instead of ahead of it.
        // A cusp (antiparallel edges, as a cut can leave for a step) gets the largest
        // finite speed rather than a division by zero: the step limit then keeps its
        // vertex within its edges.
        let den = if cross < 0.0 {
            (2.0 * (1.0 + dot)).sqrt()
        } else {
            1.0 + dot
        };
        let scale = kf * s.m[i] / h / den.max(f64::EPSILON);
        out.wx[i] = -scale * (ty[im] + ty[i]);
        out.wy[i] = scale * (tx[im] + tx[i]);
    }
    let speed = |i: usize| (out.wx[i] * out.wx[i] + out.wy[i] * out.wy[i]).sqrt();
    len.iter().enumerate().fold(f64::INFINITY, |limit, (i, l)| {
        let j = if i + 1 == n { 0 } else { i + 1 };
        limit.min(0.5 * l / (speed(i) + speed(j)))
    })
}

/// Move every vertex along its corner's bisector, `(n₋ + n₊)/(1 + n₋·n₊)` (each edge
/// then moves by the same distance along its normal), by the one distance that brings
/// the area to `target`: the motion projected back onto the area law (Hairer, Lubich
/// & Wanner, *Geometric Numerical Integration*, §IV.4). The distance is of the order of
/// the step's time error (or of a split's sagitta); Newton steps until what is left is
/// round-off (each leaves about the square of the last).
fn project_area(s: &mut CurveState, target: f64, r: &mut Rates) {
    let tiny = 4.0 * f64::EPSILON * target.abs();
    for _ in 0..PROJECTION_STEPS {
        let excess = s.area() - target;
        if excess.abs() <= tiny {
            return;
        }
        project_once(s, excess, r);
        // What a Newton step leaves is of order excess²/A: round-off from here.
        if excess.abs() <= f64::EPSILON.sqrt() * target.abs() {
            return;
        }
    }
}

/// Newton steps [`project_area`] takes at most: two reach round-off from any excess a
/// step or a split leaves; the third is a margin.
const PROJECTION_STEPS: usize = 3;

fn project_once(s: &mut CurveState, excess: f64, r: &mut Rates) {
    let n = s.len();
    edge_lengths_into(s, &mut r.len);
    let length: f64 = r.len.iter().sum();
    // Moving every edge inwards by δ takes δ L off the area (to first order in δ).
    let delta = excess / length;
    r.tx.resize(n, 0.0);
    r.ty.resize(n, 0.0);
    for i in 0..n {
        let j = if i + 1 == n { 0 } else { i + 1 };
        (r.tx[i], r.ty[i]) = ((s.x[j] - s.x[i]) / r.len[i], (s.y[j] - s.y[i]) / r.len[i]);
    }
    for i in 0..n {
        let im = if i == 0 { n - 1 } else { i - 1 };
        let dot = r.tx[im] * r.tx[i] + r.ty[im] * r.ty[i];
        let scale = delta / (1.0 + dot).max(f64::EPSILON);
        s.x[i] -= scale * (r.ty[im] + r.ty[i]);
        s.y[i] += scale * (r.tx[im] + r.tx[i]);
    }
}

/// Keep the vertices spread: merge edges much shorter than the mean spacing, split the
/// longest. Returns how many merge–split pairs it made and the area its splits added.
fn remesh(s: &mut CurveState, len: &mut Vec<f64>) -> (usize, f64) {
    let n = s.len();
    let (mut pairs, mut added) = (0, 0.0);
    // Each pair moves one vertex; n pairs is more than any step needs.
    for _ in 0..n {
        edge_lengths_into(s, len);
        let mean = len.iter().sum::<f64>() / n as f64;
        let (shortest, longest) = len.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &l| {
            (lo.min(l), hi.max(l))
        });
        let short = shortest < MERGE * mean;
        let trade = longest > SPLIT * mean && shortest < TRADE * mean;
        if !(short || trade) {
            break;
        }
        let (k, _) = extreme(len, |a, b| a < b);
        merge(s, k);
        edge_lengths_into(s, len);
        let (j, _) = extreme(len, |a, b| a > b);
        added += split(s, j, len);
        pairs += 1;
    }
    (pairs, added)
}

/// `ℓ_i` of every edge into `len`.
fn edge_lengths_into(s: &CurveState, len: &mut Vec<f64>) {
    let n = s.len();
    len.resize(n, 0.0);
    for (i, l) in len.iter_mut().enumerate() {
        let j = if i + 1 == n { 0 } else { i + 1 };
        let (dx, dy) = (s.x[j] - s.x[i], s.y[j] - s.y[i]);
        *l = (dx * dx + dy * dy).sqrt();
    }
}

/// Index and value of the extreme entry of `v` by `better`.
fn extreme(v: &[f64], better: impl Fn(f64, f64) -> bool) -> (usize, f64) {
    v.iter().enumerate().fold(
        (0, v[0]),
        |(k, b), (i, &x)| if better(x, b) { (i, x) } else { (k, b) },
    )
}

/// Merge the two ends of edge `k` into one vertex carrying both their cells.
fn merge(s: &mut CurveState, k: usize) {
    let n = s.len();
    let (a, b) = (k, (k + 1) % n);
    let (before, after) = ((k + n - 1) % n, (k + 2) % n);
    let p = |i: usize| [s.x[i], s.y[i]];
    let (pa, pb, p0, p3) = (p(a), p(b), p(before), p(after));
    let mid = [0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1])];
    // Where the lines of the neighbouring edges meet: the corner the short edge cuts.
    let ideal = meet(p0, pa, pb, p3)
        .filter(|q| {
            (q[0] - mid[0]).hypot(q[1] - mid[1]) <= 2.0 * (pb[0] - pa[0]).hypot(pb[1] - pa[1])
        })
        .unwrap_or(mid);
    // The area is linear in the merged vertex q: ½ q × (p3 − p0) + const. Keep it by
    // moving `ideal` along (p3 − p0) onto the line of the area before the merge.
    let e = [p3[0] - p0[0], p3[1] - p0[1]];
    let cross = |u: [f64; 2], v: [f64; 2]| u[0] * v[1] - u[1] * v[0];
    // Before: ½ (p0 × pa + pa × pb + pb × p3); after: ½ (p0 × q + q × p3) = ½ q × e' …
    let before_area = cross(p0, pa) + cross(pa, pb) + cross(pb, p3);
    let normal = [-e[1], e[0]];
    let nn = normal[0] * normal[0] + normal[1] * normal[1];
    let q = if nn > 0.0 {
        // p0 × q + q × p3 = q × (p3 − p0) = cross(q, e); solve cross(q, e) = before_area
        // for q = ideal + t·normal: cross(normal, e) = −|e|².
        let t = (cross(ideal, e) - before_area) / nn;
        [ideal[0] + t * normal[0], ideal[1] + t * normal[1]]
    } else {
        ideal
    };
    s.x[a] = q[0];
    s.y[a] = q[1];
    s.m[a] += s.m[b];
    s.x.remove(b);
    s.y.remove(b);
    s.m.remove(b);
}

/// The point where the line through `p0, p1` meets the line through `p2, p3`, if they
/// are not nearly parallel.
fn meet(p0: [f64; 2], p1: [f64; 2], p2: [f64; 2], p3: [f64; 2]) -> Option<[f64; 2]> {
    let (u, v) = (
        [p1[0] - p0[0], p1[1] - p0[1]],
        [p3[0] - p2[0], p3[1] - p2[1]],
    );
    let den = u[0] * v[1] - u[1] * v[0];
    let size = u[0].hypot(u[1]) * v[0].hypot(v[1]);
    // Lines within about 6° of parallel meet far away or nowhere.
    if den.abs() <= 0.1 * size {
        return None;
    }
    let w = [p2[0] - p0[0], p2[1] - p0[1]];
    let t = (w[0] * v[1] - w[1] * v[0]) / den;
    Some([p0[0] + t * u[0], p0[1] + t * u[1]])
}

/// Split edge `j`; the new vertex takes a quarter of the edge from each end's dual cell,
/// at that end's density. Returns the area the polygon gained (none on the chord).
fn split(s: &mut CurveState, j: usize, len: &[f64]) -> f64 {
    let n = s.len();
    let (a, b) = (j, (j + 1) % n);
    let dual = |i: usize| 0.5 * (len[(i + n - 1) % n] + len[i]);
    let l = len[j];
    let (take_a, take_b) = (0.25 * l * s.m[a] / dual(a), 0.25 * l * s.m[b] / dual(b));
    let mut mid = [0.5 * (s.x[a] + s.x[b]), 0.5 * (s.y[a] + s.y[b])];
    let mut added = 0.0;
    // The new vertex goes on the arc the ends' curvatures describe, the sagitta κ ℓ²/8
    // off the chord: on the chord it would stay behind the front (or ahead) for good.
    // Where the tissue is concave (left turns) κ is the smaller of the two ends'
    // (minmod): next to a kink, whose turn is all at its vertex, the side's own
    // curvature, not the kink's; between two turns sharper than [`KINK_TURN`] (two
    // corners of a coarse polygon) the chord. Where it is convex (right turns) the front
    // has no kinks (a corner opens into a fan at once): their mean.
    let (ta, tb) = (
        turning(s, (a + n - 1) % n, a, b),
        turning(s, a, b, (b + 1) % n),
    );
    let (ka, kb) = (ta / dual(a), tb / dual(b));
    let resolved = ta.max(tb) <= KINK_TURN;
    if ka * kb > 0.0 && (ka < 0.0 || resolved) {
        let kappa = if ka < 0.0 {
            0.5 * (ka + kb)
        } else {
            ka.min(kb)
        };
        let sagitta = -kappa * l * l / 8.0;
        let normal = [-(s.y[b] - s.y[a]) / l, (s.x[b] - s.x[a]) / l];
        mid[0] += sagitta * normal[0];
        mid[1] += sagitta * normal[1];
        // The triangle a, mid, b: the vertex moved into the void takes it off.
        added = -0.5 * l * sagitta;
    }
    s.m[a] -= take_a;
    s.m[b] -= take_b;
    let at = j + 1;
    s.x.insert(at, mid[0]);
    s.y.insert(at, mid[1]);
    s.m.insert(at, take_a + take_b);
    added
}
