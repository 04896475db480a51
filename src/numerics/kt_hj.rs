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
use super::hamilton_jacobi::{eno2_slopes, godunov_slope, half_corrections};
use super::imex::Matrix;
use super::integrators::Integrator;
use super::kt::{max_of, Secretion};
use super::reconstruction::{limited_slopes, Limiter};
use super::{health_of, CellState, Health, InterfaceView};
use crate::geometry::{Grid, Sampled};
use crate::model::{Parameterisation, Physics};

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
    pad_r: Vec<f64>,
    pad_rho: Vec<f64>,
    slope_rho: Vec<f64>,
    /// `(r_k − r_{k−1})/Δs` at faces `k = −1 ..= n + 1` (index `k + 1`).
    face_slope: Vec<f64>,
    /// Half the ENO2 correction of the one-sided slopes at faces `0 ..= n`
    /// ([`half_corrections`] of `face_slope`).
    correction: Vec<f64>,
    /// Metric at faces `0 ..= n`.
    face_g: Vec<f64>,
    /// Metric of each cell, at its upwind (Godunov) slope.
    cell_g: Vec<f64>,
    flux: Vec<f64>,
    wave: Vec<f64>,
    diffusion: Vec<f64>,
}

impl Workspace {
    fn new(grid: &Grid, kf0: f64) -> Self {
        let n = grid.cells;
        Workspace {
            limiter: Limiter::Minmod,
            ends: Ends::Periodic,
            sec: Secretion::new(grid, kf0),
            pad_r: vec![0.0; n + 2 * GHOSTS],
            pad_rho: vec![0.0; n + 2 * GHOSTS],
            slope_rho: vec![0.0; n + 2],
            face_slope: vec![0.0; n + 3],
            correction: vec![0.0; n + 1],
            face_g: vec![0.0; n + 1],
            cell_g: vec![0.0; n],
            flux: vec![0.0; n + 1],
            wave: vec![0.0; n + 1],
            diffusion: vec![0.0; n + 1],
        }
    }

    /// Face slopes and metrics of the thickness `r`, and each cell's metric at the
    /// Godunov slope of its ENO2 one-sided slopes.
    fn geometry<P: Parameterisation>(&mut self, p: &P, r: &[f64], inv_ds: f64) {
        let n = r.len();
        pad(r, &mut self.pad_r, self.ends, Parity::Even);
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
        half_corrections(&self.face_slope, &mut self.correction);
        let (d1, d2) = (&self.face_slope[1..n + 1], &self.face_slope[2..n + 2]);
        let (h_l, h_r) = (&self.correction[..n], &self.correction[1..n + 1]);
        for (i, (g, &r)) in self.cell_g.iter_mut().zip(r).enumerate() {
            *g = upwind_metric_from(p, r, d1[i] + h_l[i], d2[i] - h_r[i]);
        }
    }
}

/// A cell's metric at the Godunov slope of its ENO2 one-sided slopes, from the face
/// slopes `d` of faces `i − 1 ..= i + 2` around it ([`eno2_slopes`]).
#[inline(always)]
fn upwind_metric<P: Parameterisation>(p: &P, r: f64, d: [f64; 4]) -> f64 {
    let (minus, plus) = eno2_slopes(d);
    upwind_metric_from(p, r, minus, plus)
}

/// The same from the cell's one-sided slopes of `r`.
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
        ws.geometry(&p, &init.r, 1.0 / grid.ds);
        let mut u = Vec::with_capacity(2 * n);
        u.extend_from_slice(&init.r);
        match &init.arc {
            Some(arc) => u.extend(arc.iter().map(|a| phys.rho0 * a)),
            None => u.extend(ws.cell_g.iter().map(|g| phys.rho0 * g)),
        }
        let length = ws.cell_g.iter().sum::<f64>() * grid.ds;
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
    /// Thickness of cell `j` of the current state, `j` possibly beyond an end (periodic
    /// wrap, or the reflection at a mirror end).
    #[inline]
    fn r_at(&self, u: &[f64], j: isize) -> f64 {
        let n = self.grid.cells as isize;
        // Stencils reach at most two cells beyond an end.
        let k = match self.ws.ends {
            Ends::Periodic if j < 0 => j + n,
            Ends::Periodic if j >= n => j - n,
            Ends::Periodic => j,
            Ends::Mirror if j < 0 => -1 - j,
            Ends::Mirror if j >= n => 2 * n - 1 - j,
            Ends::Mirror => j,
        };
        u[k as usize]
    }

    /// `(central slope, metric)` of cell `i` of the current state, as [`Workspace::geometry`]
    /// computes them in the right-hand side, without its buffers (the view and the health
    /// check take `&self`, and the health check runs after every step).
    #[inline]
    fn cell_geometry(&self, u: &[f64], i: usize) -> (f64, f64) {
        let inv_ds = 1.0 / self.grid.ds;
        let i = i as isize;
        let face = |k: isize| (self.r_at(u, k) - self.r_at(u, k - 1)) * inv_ds;
        let d = [face(i - 1), face(i), face(i + 1), face(i + 2)];
        let g = upwind_metric(&self.p, self.r_at(u, i), d);
        // The steeper face slope: at a kink the health checks must see the corner's
        // slope (a mean of the two sides would be about 0 there).
        let steeper = if d[1].abs() > d[2].abs() { d[1] } else { d[2] };
        (steeper, g)
    }
}

/// Right-hand side of the semi-discrete system at time `t`, and with `SPEEDS` the speeds
/// that bound the step (zero without: the same `du`, without the stores and reductions).
///
/// Longer than the other functions on purpose: it is the kernel, three passes over one
/// workspace's buffers (the cells' reconstruction, the faces' fluxes and speeds, the
/// cells' updates) that read as one piece beside the scheme's equations.
#[allow(clippy::too_many_arguments)]
fn rhs<P: Parameterisation, const SPEEDS: bool>(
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
    ws.geometry(p, r, inv_ds);
    for ((rho, z), g) in ws.pad_rho[GHOSTS..n + GHOSTS]
        .iter_mut()
        .zip(zeta)
        .zip(&ws.cell_g)
    {
        *rho = decay * z / g;
    }
    fill_ghosts(&mut ws.pad_rho, ends, Parity::Even);
    let mut secretion = 0.0;
    if phys.secretion_law.needs_curvature() {
        ws.sec
            .update(p, phys, grid.period, flat, ends, r, &ws.cell_g);
    }
    if SPEEDS && phys.secretion_law.needs_curvature() {
        let g = &ws.cell_g;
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
    let (r_l, r_r) = (&ws.pad_r[1..m + 1], &ws.pad_r[2..m + 2]);
    let (k_l, k_r) = (&kf[1..m + 1], &kf[2..m + 2]);
    let (sigma, face_g) = (&ws.face_slope[1..m + 1], &ws.face_g[0..m]);
    let (flux, wave) = (&mut ws.flux[0..m], &mut ws.wave[0..m]);
    for k in 0..m {
        let rl = rho_l[k] + 0.5 * d_l[k];
        let rr = rho_r[k] - 0.5 * d_r[k];
        let g = face_g[k];
        let inv_g = 1.0 / g;
        let (c_flux, c_speed) = p.eta_flux_coefficients(0.5 * (r_l[k] + r_r[k]), sigma[k]);
        let (el, er) = (rl * g, rr * g);
        let (ql, qr) = (k_l[k] * el, k_r[k] * er);
        let a = c_speed * ql.abs().max(qr.abs());
        let diffusive = d * inv_ds * (rho_r[k] - rho_l[k]) * inv_g;
        flux[k] = 0.5 * c_flux * (ql * el + qr * er) - 0.5 * a * (er - el) - diffusive;
        if SPEEDS {
            wave[k] = a;
        }
    }
    let mut sp = Speeds::default();
    if SPEEDS {
        // The explicit diffusion limit of each cell's row of the operator:
        // D (1/g_{i−1/2} + 1/g_{i+1/2}) / (2 ḡ_i), which is D/g² where the metric is
        // uniform and larger at a sharp crest, where the cell's Godunov metric is below
        // its faces'.
        for (i, rate) in ws.diffusion[..n].iter_mut().enumerate() {
            *rate = d * 0.5 * (1.0 / ws.face_g[i] + 1.0 / ws.face_g[i + 1]) / ws.cell_g[i];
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
        dr[i] = p.source(r[i], decay * zeta[i], kf[i + GHOSTS]);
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
        rhs::<P, true>(&self.p, phys, &self.grid, self.flat, t, u, du, &mut self.ws)
    }
    fn rhs(&mut self, t: f64, u: &[f64], du: &mut [f64], part: Part) {
        let phys = self.physics.of(part);
        rhs::<P, false>(&self.p, phys, &self.grid, self.flat, t, u, du, &mut self.ws);
    }

    /// Face k carries `D (rho_k − rho_{k−1}) / (Δs g_f)` with `rho = zeta e^{−At} / ḡ`;
    /// linear in `zeta`, so depletion's factor passes through.
    fn parabolic_matrix(&mut self, u: &[f64], m: &mut Matrix) {
        let n = self.grid.cells;
        let inv_ds = 1.0 / self.grid.ds;
        self.ws.geometry(&self.p, &u[..n], inv_ds);
        let (g, gbar) = (&self.ws.face_g, &self.ws.cell_g);
        m.lower.resize(n, 0.0);
        m.diag.resize(n, 0.0);
        m.upper.resize(n, 0.0);
        let mirror = self.ws.ends == Ends::Mirror;
        let c = |k: usize| {
            if mirror && (k == 0 || k == n) {
                0.0
            } else {
                self.physics.whole.diffusivity * inv_ds * inv_ds / g[k]
            }
        };
        for i in 0..n {
            let (left, right) = (c(i), c(i + 1));
            let (im, ip) = ((i + n - 1) % n, (i + 1) % n);
            m.lower[i] = left / gbar[im];
            m.diag[i] = -(left + right) / gbar[i];
            m.upper[i] = right / gbar[ip];
        }
    }

    fn view(&self, u: &[f64], t: f64) -> InterfaceView {
        let n = self.grid.cells;
        let decay = (-self.physics.whole.depletion_rate * t).exp();
        let g: Vec<f64> = (0..n).map(|i| self.cell_geometry(u, i).1).collect();
        let r = u[..n].to_vec();
        let eta: Vec<f64> = u[n..].iter().map(|z| decay * z).collect();
        let rho = eta.iter().zip(&g).map(|(e, g)| e / g).collect();
        InterfaceView { r, eta, rho, g }
    }

    fn health(&self, u: &[f64], t: f64) -> Health {
        let n = self.grid.cells;
        let decay = (-self.physics.whole.depletion_rate * t).exp();
        let cell = |i: usize| {
            let (r_s, g) = self.cell_geometry(u, i);
            let eta = decay * u[n + i];
            CellState {
                r: u[i],
                r_s,
                eta,
                rho: eta / g,
                g,
            }
        };
        health_of(
            self.grid.cells,
            cell,
            self.p.growth_sign() < 0.0,
            self.ws.ends,
        )
    }
}
