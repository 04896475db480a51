//! `kt` with a Hamilton–Jacobi front (`numerics.front: hamilton-jacobi`): the cells by
//! the same conservative central finite volumes, the thickness by an upwind
//! Hamilton–Jacobi scheme, and no separate slope unknown.
//!
//! Why: the paper's conservative system evolves the slope `sigma` as a conservation law
//! of its own beside `r`. At a kink (a shock of `sigma`) the finite-volume `sigma` is
//! smeared over a cell or two, and the cells' flux and density there use the smeared
//! slope: those cells lag, a notch that does not shrink with the grid. Here the geometry
//! comes from `r` alone:
//! - face slopes `sigma_f = (r_k − r_{k−1})/Δs` and metrics `g_f = g(r_f, sigma_f)`;
//! - each cell's metric `ḡ_i = g(r_i, p*_i)` at its Godunov slope `p*` (of the ENO2
//!   one-sided slopes, [`super::hamilton_jacobi`]): the steeper side at a kink, the flat
//!   one at a crest, second order where `r` is smooth; `rho_i = eta_i / ḡ_i` and
//!   `L = Σ ḡ_i Δs`;
//! - the front moves by the Godunov Hamiltonian, `r_t = F(p*) = v ḡ` (trench) with
//!   `v = kf rho`, which with that `rho` is the paper's `r_t = kf eta` (`R_t = −kf eta/R`
//!   in a pore): the tissue area law `dA_T/dt = kf N` holds exactly in every cell;
//! - the cell flux at a face is the paper's `f_eta` at `(r_f, sigma_f, rho g_f)` with `rho`
//!   reconstructed (it is continuous through a kink, `eta` is not), the Rusanov
//!   dissipation with the coupled system's spectral radius (so the front–cell waves are
//!   damped as in `kt`), and the diffusive flux `D rho_s / g_f` (the paper's `q_eta`
//!   written in `rho`: the arc-length derivative of the density).
//!
//! Tried and dropped (measured on the charts' cosine, D = 0.0075, 25 d): the polyline
//! length `(g_{i−1/2} + g_{i+1/2})/2` as the cell metric with `r_t = v F(p*)` breaks the
//! area law at kinks and converged at order 1.6; the mean of the two one-sided metrics
//! blew up at D = 1. The Godunov metric converges at order 2.0 (mean and maximum).
//!
//! Cells are conserved to round-off as in `kt` (fluxes telescope; depletion by the
//! integrating factor `zeta = e^{A t} eta`).

use super::boundary::{fill_ghosts, pad, Ends, Parity, GHOSTS};
use super::driver::{Discretisation, Driver, Part, PhysicsParts, Speeds};
use super::hamilton_jacobi::{eno_regularisation, godunov_slope, half_corrections};
use super::imex::Matrix;
use super::integrators::Integrator;
use super::kt::{max_of, unit_kf, Secretion};
use super::reconstruction::{limited_slopes, Limiter};
use super::{
    health_bounds_of, health_of, CellBlock, CellState, Health, HealthBounds, InterfaceView,
};
use crate::geometry::{Grid, Sampled};
use crate::model::{Parameterisation, Physics};
use std::cell::{Ref, RefCell};

/// The system with the Hamilton–Jacobi front on one grid; its state is `[r | zeta]`,
/// each of `grid.cells`.
pub struct KtHjSystem<P: Parameterisation> {
    /// The exact cell lengths it started from, if it did ([`Sampled::arc`]): they do not
    /// depend on the ends, so [`Driver::with_ends`] keeps them.
    arc: Option<Vec<f64>>,
    p: P,
    physics: PhysicsParts,
    grid: Grid,
    flat: f64,
    ws: Workspace,
}

/// `kt` on the Hamilton–Jacobi front, stepped.
pub type KtHj<P> = Driver<KtHjSystem<P>>;

#[derive(Clone, Debug)]
struct Workspace {
    limiter: Limiter,
    ends: Ends,
    sec: Secretion,
    /// The geometry of the last thickness asked for ([`geometry`]).
    geo: RefCell<Geometry>,
    pad_rho: Vec<f64>,
    slope_rho: Vec<f64>,
    flux: Vec<f64>,
    wave: Vec<f64>,
    /// `1/g` at faces `0 ..= n`, kept by the face loop for the step's diffusion limit.
    inv_face_g: Vec<f64>,
    diffusion: Vec<f64>,
    /// The parabolic matrix's coefficient `D/(Δs² g)` at faces `0 ..= n`.
    face_c: Vec<f64>,
}

/// What the thickness `r` gives: face slopes and metrics, and each cell's metric at the
/// Godunov slope of its ENO2 one-sided slopes; with the `r` they are of. The right-hand
/// side, the parabolic matrix, the health check and the view of one state need the same
/// numbers (IMEX-SSP2 asked for them five times a step, for two thicknesses), so
/// [`geometry`] computes them once per thickness.
#[derive(Clone, Debug, Default)]
struct Geometry {
    /// The thickness these are of (empty before the first).
    of: Vec<f64>,
    pad_r: Vec<f64>,
    /// `(r_k − r_{k−1})/Δs` at faces `k = −1 ..= n + 1` (index `k + 1`).
    face_slope: Vec<f64>,
    /// Half the ENO2 correction of the one-sided slopes at faces `0 ..= n`
    /// ([`half_corrections`] of `face_slope`).
    correction: Vec<f64>,
    /// Metric at faces `0 ..= n`.
    face_g: Vec<f64>,
    /// Metric of each cell, at its upwind (Godunov) slope.
    cell_g: Vec<f64>,
    /// Each cell's steeper face slope: at a kink the health checks must see the corner's
    /// slope (a mean of the two sides would be about 0 there).
    steeper: Vec<f64>,
}

impl Workspace {
    fn new(grid: &Grid, kf0: f64) -> Self {
        let n = grid.cells;
        Workspace {
            limiter: Limiter::Minmod,
            ends: Ends::Periodic,
            sec: Secretion::new(grid, kf0),
            geo: RefCell::new(Geometry::new(n)),
            pad_rho: vec![0.0; n + 2 * GHOSTS],
            slope_rho: vec![0.0; n + 2],
            flux: vec![0.0; n + 1],
            wave: vec![0.0; n + 1],
            inv_face_g: vec![0.0; n + 1],
            diffusion: vec![0.0; n + 1],
            face_c: vec![0.0; n + 1],
        }
    }
}

/// The geometry of the thickness `r` ([`Geometry`]): the one kept if it is of the same
/// `r`, bit for bit, else computed into it. (`r` is the whole key: the grid, the ends and
/// the parameterisation are the workspace's, fixed for its life; `with_ends` builds a
/// new one.)
fn geometry<'a, P: Parameterisation>(
    geo: &'a RefCell<Geometry>,
    p: &P,
    r: &[f64],
    inv_ds: f64,
    ends: Ends,
) -> Ref<'a, Geometry> {
    {
        let mut g = geo.borrow_mut();
        let same =
            g.of.len() == r.len() && g.of.iter().zip(r).all(|(a, b)| a.to_bits() == b.to_bits());
        if !same {
            g.compute(p, r, inv_ds, ends);
        }
    }
    geo.borrow()
}

impl Geometry {
    /// For `n` cells, of no thickness yet.
    fn new(n: usize) -> Self {
        Geometry {
            of: Vec::new(),
            pad_r: vec![0.0; n + 2 * GHOSTS],
            face_slope: vec![0.0; n + 3],
            correction: vec![0.0; n + 1],
            face_g: vec![0.0; n + 1],
            cell_g: vec![0.0; n],
            steeper: vec![0.0; n],
        }
    }

    fn compute<P: Parameterisation>(&mut self, p: &P, r: &[f64], inv_ds: f64, ends: Ends) {
        let n = r.len();
        self.of.clear();
        self.of.extend_from_slice(r);
        pad(r, &mut self.pad_r, ends, Parity::Even);
        for (d, w) in self.face_slope.iter_mut().zip(self.pad_r.windows(2)) {
            *d = (w[1] - w[0]) * inv_ds;
        }
        // Face k (0..=n) lies between padded k + 1 and k + 2; its slope is face_slope[k + 1].
        // Equal-length views, so that the loops carry no bounds checks.
        let m = n + 1;
        let (r_l, r_r) = (&self.pad_r[1..m + 1], &self.pad_r[2..m + 2]);
        let sigma = &self.face_slope[1..m + 1];
        for (((g, &a), &b), &s) in self.face_g.iter_mut().zip(r_l).zip(r_r).zip(sigma) {
            *g = p.metric(0.5 * (a + b), s);
        }
        // Each ENO2 correction serves the cells on both sides of its face: computed once.
        half_corrections(
            &self.face_slope,
            eno_regularisation(inv_ds),
            &mut self.correction,
        );
        let (d1, d2) = (&self.face_slope[1..n + 1], &self.face_slope[2..n + 2]);
        let (h_l, h_r) = (&self.correction[..n], &self.correction[1..n + 1]);
        for (i, (g, &r)) in self.cell_g.iter_mut().zip(r).enumerate() {
            *g = upwind_metric_from(p, r, d1[i] + h_l[i], d2[i] - h_r[i]);
        }
        for ((s, &left), &right) in self.steeper.iter_mut().zip(d1).zip(d2) {
            *s = if left.abs() > right.abs() {
                left
            } else {
                right
            };
        }
    }
}

/// A cell's metric at the Godunov slope of its one-sided slopes of `r`.
#[inline(always)]
fn upwind_metric_from<P: Parameterisation>(p: &P, r: f64, minus: f64, plus: f64) -> f64 {
    // `u = sign r` grows; its one-sided slopes are the sign times r's.
    let sign = p.growth_sign();
    p.metric(r, godunov_slope(sign * minus, sign * plus))
}

impl<P: Parameterisation> Driver<KtHjSystem<P>> {
    /// Cells start with uniform density `rho0` on the discrete interface: `eta = rho0 ḡ`.
    pub fn new(p: P, phys: Physics, grid: Grid, init: &Sampled, integrator: Integrator) -> Self {
        Self::build(
            p,
            phys,
            grid,
            init,
            integrator,
            Limiter::Minmod,
            Ends::Periodic,
        )
    }

    /// The same scheme with another slope limiter for `rho` (minmod unless set).
    pub fn with_limiter(mut self, limiter: Limiter) -> Self {
        self.d.ws.limiter = limiter;
        self
    }

    /// The same scheme on a sector bounded by mirror lines (periodic unless set). The
    /// initial cells depend on the ends (the metric of the end faces), so they are made
    /// again.
    pub fn with_ends(self, ends: Ends) -> Self {
        let n = self.d.grid.cells;
        let init = Sampled {
            r: self.u[..n].to_vec(),
            sigma: vec![0.0; n],
            arc: self.d.arc.clone(),
        };
        let (integrator, limiter) = (self.integrator, self.d.ws.limiter);
        let d = self.d;
        Self::build(
            d.p,
            d.physics.whole,
            d.grid,
            &init,
            integrator,
            limiter,
            ends,
        )
    }

    fn build(
        p: P,
        phys: Physics,
        grid: Grid,
        init: &Sampled,
        integrator: Integrator,
        limiter: Limiter,
        ends: Ends,
    ) -> Self {
        let n = grid.cells;
        let mut ws = Workspace::new(&grid, phys.kf0);
        ws.limiter = limiter;
        ws.ends = ends;
        let geo = geometry(&ws.geo, &p, &init.r, 1.0 / grid.ds, ends);
        let mut u = Vec::with_capacity(2 * n);
        u.extend_from_slice(&init.r);
        match &init.arc {
            Some(arc) => u.extend(arc.iter().map(|a| phys.rho0 * a)),
            None => u.extend(geo.cell_g.iter().map(|g| phys.rho0 * g)),
        }
        let length = geo.cell_g.iter().sum::<f64>() * grid.ds;
        drop(geo);
        let system = KtHjSystem {
            arc: init.arc.clone(),
            p,
            flat: crate::model::secretion::FLAT_CURVATURE / length,
            physics: PhysicsParts::new(phys),
            grid,
            ws,
        };
        Driver::from_state(system, u, integrator)
    }
}

impl<P: Parameterisation> KtHjSystem<P> {
    /// [`geometry`] of the state `u`'s thickness (for the view and the health checks,
    /// which take `&self`).
    fn geometry_of(&self, u: &[f64]) -> Ref<'_, Geometry> {
        let n = self.grid.cells;
        geometry(
            &self.ws.geo,
            &self.p,
            &u[..n],
            1.0 / self.grid.ds,
            self.ws.ends,
        )
    }
}

/// Right-hand side of the semi-discrete system at time `t`, and with `SPEEDS` the speeds
/// that bound the step (zero without: the same `du`, without the stores and reductions);
/// with `UNIT_KF` ([`unit_kf`]) `kf = 1` as a literal.
///
/// Longer than the other functions on purpose: it is the kernel, three passes over one
/// workspace's buffers (the cells' reconstruction, the faces' fluxes and speeds, the
/// cells' updates) that read as one piece beside the scheme's equations.
#[allow(clippy::too_many_arguments)]
fn rhs<P: Parameterisation, const SPEEDS: bool, const UNIT_KF: bool>(
    p: &P,
    phys: &Physics,
    grid: &Grid,
    flat: f64,
    t: f64,
    u: &[f64],
    du: &mut [f64],
    ws: &mut Workspace,
) -> Speeds {
    let n = grid.cells;
    let inv_ds = 1.0 / grid.ds;
    let ends = ws.ends;
    let (r, zeta) = u.split_at(n);
    let decay = (-phys.depletion_rate * t).exp();
    let geo = geometry(&ws.geo, p, r, inv_ds, ends);
    for ((rho, z), g) in ws.pad_rho[GHOSTS..n + GHOSTS]
        .iter_mut()
        .zip(zeta)
        .zip(&geo.cell_g)
    {
        *rho = decay * z / g;
    }
    fill_ghosts(&mut ws.pad_rho, ends, Parity::Even);
    let mut secretion = 0.0;
    if phys.secretion_law.needs_curvature() {
        ws.sec
            .update(p, phys, grid.period, flat, ends, r, &geo.cell_g);
    }
    if SPEEDS && phys.secretion_law.needs_curvature() {
        let g = &geo.cell_g;
        // |eta| / g³ = |rho| / g².
        let rho = &ws.pad_rho[GHOSTS..n + GHOSTS];
        secretion = ws.sec.stiffness(phys, n, |i| rho[i].abs() / (g[i] * g[i]));
    }
    limited_slopes(&ws.pad_rho, &mut ws.slope_rho, ws.limiter);

    let d = phys.diffusivity;
    let kf = &ws.sec.kf;
    // Face k lies between cells k − 1 (padded k + 1) and k (padded k + 2), k = 0..=n;
    // equal-length views, so that the face loop carries no bounds checks.
    let m = n + 1;
    let (rho_l, rho_r) = (&ws.pad_rho[1..m + 1], &ws.pad_rho[2..m + 2]);
    let (d_l, d_r) = (&ws.slope_rho[0..m], &ws.slope_rho[1..m + 1]);
    let (r_l, r_r) = (&geo.pad_r[1..m + 1], &geo.pad_r[2..m + 2]);
    let (k_l, k_r) = (&kf[1..m + 1], &kf[2..m + 2]);
    let (sigma, face_g) = (&geo.face_slope[1..m + 1], &geo.face_g[0..m]);
    let (flux, wave) = (&mut ws.flux[0..m], &mut ws.wave[0..m]);
    let inv_face_g = &mut ws.inv_face_g[0..m];
    for k in 0..m {
        let rl = rho_l[k] + 0.5 * d_l[k];
        let rr = rho_r[k] - 0.5 * d_r[k];
        let g = face_g[k];
        let inv_g = 1.0 / g;
        let (c_flux, c_speed) = p.eta_flux_coefficients(0.5 * (r_l[k] + r_r[k]), sigma[k]);
        let (el, er) = (rl * g, rr * g);
        let (ql, qr) = if UNIT_KF {
            (el, er)
        } else {
            (k_l[k] * el, k_r[k] * er)
        };
        let a = c_speed * ql.abs().max(qr.abs());
        let diffusive = d * inv_ds * (rho_r[k] - rho_l[k]) * inv_g;
        flux[k] = 0.5 * c_flux * (ql * el + qr * er) - 0.5 * a * (er - el) - diffusive;
        if SPEEDS {
            wave[k] = a;
            inv_face_g[k] = inv_g;
        }
    }
    let mut sp = Speeds::default();
    if SPEEDS {
        // The explicit diffusion limit of each cell's row of the operator:
        // D (1/g_{i−1/2} + 1/g_{i+1/2}) / (2 ḡ_i), which is D/g² where the metric is
        // uniform and larger at a sharp crest, where the cell's Godunov metric is below
        // its faces'.
        let (inv_l, inv_r) = (&ws.inv_face_g[..n], &ws.inv_face_g[1..n + 1]);
        for (((rate, &il), &ir), &g) in ws.diffusion[..n]
            .iter_mut()
            .zip(inv_l)
            .zip(inv_r)
            .zip(&geo.cell_g)
        {
            *rate = d * 0.5 * (il + ir) / g;
        }
        sp = Speeds {
            wave: max_of(&ws.wave),
            diffusion: max_of(&ws.diffusion[..n]),
            source: 0.0,
            secretion,
        };
    }
    if ends == Ends::Mirror {
        // No cells cross a mirror line; set exactly, so that no round-off moves any.
        ws.flux[0] = 0.0;
        ws.flux[n] = 0.0;
    }
    let (dr, dzeta) = du.split_at_mut(n);
    let grow = 1.0 / decay;
    for i in 0..n {
        let kf = if UNIT_KF { 1.0 } else { kf[i + GHOSTS] };
        dr[i] = p.source(r[i], decay * zeta[i], kf);
        dzeta[i] = -(ws.flux[i + 1] - ws.flux[i]) * (inv_ds * grow);
    }
    if SPEEDS && P::CAN_CLOSE {
        for i in 0..n {
            ws.wave[i] = (dr[i] / r[i]).abs();
        }
        sp.source = max_of(&ws.wave[..n]);
    }
    sp
}

impl<P: Parameterisation> Discretisation for KtHjSystem<P> {
    fn ds(&self) -> f64 {
        self.grid.ds
    }
    fn cells(&self) -> usize {
        self.grid.cells
    }
    fn zeta_start(&self) -> usize {
        self.grid.cells
    }
    fn ends(&self) -> Ends {
        self.ws.ends
    }
    fn rhs_and_speeds(&mut self, t: f64, u: &[f64], du: &mut [f64], part: Part) -> Speeds {
        let phys = self.physics.of(part);
        let (p, g, f, ws) = (&self.p, &self.grid, self.flat, &mut self.ws);
        if unit_kf(phys) {
            rhs::<P, true, true>(p, phys, g, f, t, u, du, ws)
        } else {
            rhs::<P, true, false>(p, phys, g, f, t, u, du, ws)
        }
    }
    fn rhs(&mut self, t: f64, u: &[f64], du: &mut [f64], part: Part) {
        let phys = self.physics.of(part);
        let (p, g, f, ws) = (&self.p, &self.grid, self.flat, &mut self.ws);
        if unit_kf(phys) {
            rhs::<P, false, true>(p, phys, g, f, t, u, du, ws);
        } else {
            rhs::<P, false, false>(p, phys, g, f, t, u, du, ws);
        }
    }

    /// Face k carries `D (rho_k − rho_{k−1}) / (Δs g_f)` with `rho = zeta e^{−At} / ḡ`;
    /// linear in `zeta`, so depletion's factor passes through.
    fn parabolic_matrix(&mut self, u: &[f64], m: &mut Matrix) {
        let n = self.grid.cells;
        let inv_ds = 1.0 / self.grid.ds;
        let geo = geometry(&self.ws.geo, &self.p, &u[..n], inv_ds, self.ws.ends);
        let (g, gbar) = (&geo.face_g, &geo.cell_g);
        m.lower.resize(n, 0.0);
        m.diag.resize(n, 0.0);
        m.upper.resize(n, 0.0);
        let d = self.physics.whole.diffusivity;
        // Each face's coefficient once, for the cells on both its sides; none at a mirror
        // end, which no cells cross.
        let cf = &mut self.ws.face_c;
        cf.resize(n + 1, 0.0);
        for (c, &g) in cf.iter_mut().zip(&g[..n + 1]) {
            *c = d * inv_ds * inv_ds / g;
        }
        if self.ws.ends == Ends::Mirror {
            (cf[0], cf[n]) = (0.0, 0.0);
        }
        let row = |left: f64, right: f64, gm: f64, g: f64, gp: f64| {
            (left / gm, -(left + right) / g, right / gp)
        };
        // Cells 1..n − 1 over equal-length views (no bounds checks, so it vectorises),
        // then the end cells with the periodic wrap (a mirror end's face has no
        // coefficient, so the wrap's entry is zero there).
        let k = n.saturating_sub(2);
        let (c_l, c_r) = (&cf[1..k + 1], &cf[2..k + 2]);
        let (g_m, g_c, g_p) = (&gbar[0..k], &gbar[1..k + 1], &gbar[2..k + 2]);
        let (lo, di, up) = (
            &mut m.lower[1..k + 1],
            &mut m.diag[1..k + 1],
            &mut m.upper[1..k + 1],
        );
        for i in 0..k {
            (lo[i], di[i], up[i]) = row(c_l[i], c_r[i], g_m[i], g_c[i], g_p[i]);
        }
        for &i in &[0, n - 1][..n.min(2)] {
            let (im, ip) = ((i + n - 1) % n, (i + 1) % n);
            (m.lower[i], m.diag[i], m.upper[i]) =
                row(cf[i], cf[i + 1], gbar[im], gbar[i], gbar[ip]);
        }
    }

    fn view(&self, u: &[f64], t: f64) -> InterfaceView {
        let n = self.grid.cells;
        let decay = (-self.physics.whole.depletion_rate * t).exp();
        let g = self.geometry_of(u).cell_g.clone();
        let r = u[..n].to_vec();
        let eta: Vec<f64> = u[n..].iter().map(|z| decay * z).collect();
        let rho = eta.iter().zip(&g).map(|(e, g)| e / g).collect();
        InterfaceView { r, eta, rho, g }
    }

    fn health(&self, u: &[f64], t: f64) -> Health {
        let n = self.grid.cells;
        let decay = (-self.physics.whole.depletion_rate * t).exp();
        let geo = self.geometry_of(u);
        let cell = |i: usize| {
            let g = geo.cell_g[i];
            let eta = decay * u[n + i];
            CellState {
                r: u[i],
                r_s: geo.steeper[i],
                eta,
                rho: eta / g,
                g,
            }
        };
        health_of(n, cell, self.p.growth_sign() < 0.0, self.ws.ends)
    }

    /// The bounds of [`health_bounds_of`] from the same kept geometry (which the next
    /// step's first stage then finds ready).
    fn health_bounds(&self, u: &[f64], t: f64) -> Option<HealthBounds> {
        let n = self.grid.cells;
        let decay = (-self.physics.whole.depletion_rate * t).exp();
        let geo = self.geometry_of(u);
        let zeta = &u[n..];
        let fill = |start: usize, len: usize, b: &mut CellBlock| {
            let cells = start..start + len;
            let (zeta, g) = (&zeta[cells.clone()], &geo.cell_g[cells]);
            for ((e, q), (&z, &g)) in b.eta[..len]
                .iter_mut()
                .zip(&mut b.g2[..len])
                .zip(zeta.iter().zip(g))
            {
                (*e, *q) = (decay * z, g * g);
            }
        };
        Some(health_bounds_of(
            &u[..n],
            &geo.steeper,
            fill,
            self.p.growth_sign() < 0.0,
            self.ws.ends,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Cartesian, Polar};
    use crate::numerics::hamilton_jacobi::{eno2_slopes, eno_regularisation};

    /// A cell's metric at the Godunov slope of its ENO2 one-sided slopes, from the face
    /// slopes `d` of faces `i − 1 ..= i + 2` around it (`eno2_slopes`).
    #[inline(always)]
    fn upwind_metric<P: Parameterisation>(p: &P, r: f64, d: [f64; 4], inv_ds: f64) -> f64 {
        let (minus, plus) = eno2_slopes(d, eno_regularisation(inv_ds));
        upwind_metric_from(p, r, minus, plus)
    }

    /// A cell's face slope on the steeper side and its Godunov metric, computed for that
    /// cell alone from its four face slopes (`eno2_slopes`), with the ends' rule written
    /// out: what the kept [`Geometry`] must hold for it, bit for bit.
    fn by_hand<P: Parameterisation>(
        p: &P,
        r: &[f64],
        ends: Ends,
        inv_ds: f64,
        i: usize,
    ) -> (f64, f64) {
        let n = r.len() as isize;
        let at = |j: isize| -> f64 {
            let k = match ends {
                Ends::Periodic => j.rem_euclid(n),
                Ends::Mirror if j < 0 => -1 - j,
                Ends::Mirror if j >= n => 2 * n - 1 - j,
                Ends::Mirror => j,
            };
            r[k as usize]
        };
        let i = i as isize;
        let face = |k: isize| (at(k) - at(k - 1)) * inv_ds;
        let d = [face(i - 1), face(i), face(i + 1), face(i + 2)];
        let steeper = if d[1].abs() > d[2].abs() { d[1] } else { d[2] };
        (steeper, upwind_metric(p, at(i), d, inv_ds))
    }

    fn check<P: Parameterisation>(p: P, base: f64) -> usize {
        let mut checked = 0;
        for n in [3, 4, 7, 64] {
            // A kinked, wavy thickness: V-shaped troughs and smooth crests.
            let r: Vec<f64> = (0..n)
                .map(|i| {
                    let x = i as f64 / n as f64;
                    base + 0.3 * (6.0 * x).sin().abs() + 0.01 * (37.0 * x).cos()
                })
                .collect();
            let inv_ds = n as f64 / 2.0;
            for ends in [Ends::Periodic, Ends::Mirror] {
                let geo = RefCell::new(Geometry::new(n));
                let g = geometry(&geo, &p, &r, inv_ds, ends);
                for i in 0..n {
                    let (steeper, metric) = by_hand(&p, &r, ends, inv_ds, i);
                    assert_eq!(
                        g.steeper[i].to_bits(),
                        steeper.to_bits(),
                        "{n} {ends:?} {i}"
                    );
                    assert_eq!(g.cell_g[i].to_bits(), metric.to_bits(), "{n} {ends:?} {i}");
                    checked += 1;
                }
            }
        }
        checked
    }

    /// The kept geometry, which the health check and the view read, is each cell's own
    /// (as the health check computed it cell by cell before it was kept), bit for bit.
    #[test]
    fn kept_geometry_is_each_cells_own() {
        assert_eq!(check(Cartesian { period: 2.0 }, 2.0), 2 * (3 + 4 + 7 + 64));
        assert_eq!(check(Polar { period: 2.0 }, 1.2), 2 * (3 + 4 + 7 + 64));
    }

    /// A thickness changed in one bit is a new thickness: its geometry is computed again.
    #[test]
    fn geometry_is_kept_only_for_the_same_thickness() {
        let p = Cartesian { period: 1.0 };
        let n = 8;
        let geo = RefCell::new(Geometry::new(n));
        let mut r: Vec<f64> = (0..n).map(|i| 2.0 + 0.1 * (i % 3) as f64).collect();
        let before = geometry(&geo, &p, &r, 8.0, Ends::Periodic).cell_g.clone();
        r[3] = r[3].next_up();
        let after = geometry(&geo, &p, &r, 8.0, Ends::Periodic).cell_g.clone();
        assert_ne!(before, after);
        let mut fresh = Geometry::new(n);
        fresh.compute(&p, &r, 8.0, Ends::Periodic);
        assert_eq!(after, fresh.cell_g);
    }
}
