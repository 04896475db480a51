//! Kurganov–Tadmor semi-discrete central finite volumes on the conservative system
//! (appendix `appx:num`, Eq. `kt-semi-discrete`, with the paper's slip corrected: flux
//! differences are divided by the cell width Δs, not by Δt).
//!
//! State per cell: thickness `r` (h or R), slope `sigma`, and `zeta = e^{A t} eta`.
//! Depletion `−A eta` is uniform, so it is integrated exactly by this integrating
//! factor: the fluxes telescope, `Σ zeta Δs` is constant to round-off in every
//! Runge–Kutta stage, and `N(t) = e^{−A t} Σ zeta Δs = N0 e^{−A t}` to round-off.

use super::boundary::{fill_ghosts, pad, Ends, Parity, GHOSTS};
use super::integrators::{advance, Integrator, Stages};
use super::reconstruction::{limited_slopes, Limiter};
use super::tridiagonal::{solve, solve_periodic, CyclicWorkspace};
use super::{health_of, CellState, Health, InterfaceView, Solver, StepInfo, StepPolicy};
use crate::geometry::{Grid, Sampled};
use crate::model::{menger_curvature_between, Parameterisation, Physics};

/// Largest step, as a fraction of `r / |r_t|`, so a closing pore is resolved in time
/// rather than stepped through zero radius.
const SOURCE_FRACTION: f64 = 0.1;

/// Speeds that bound the stable step, gathered while evaluating the right-hand side.
#[derive(Clone, Copy, Debug, Default)]
struct Speeds {
    /// Largest local wave speed at a face, `max(spectral radius) + |drift|`.
    wave: f64,
    /// Largest `D/g²` at a face.
    diffusion: f64,
    /// Largest `|r_t| / |r|`.
    source: f64,
}

pub struct Kt<P: Parameterisation> {
    p: P,
    phys: Physics,
    grid: Grid,
    integrator: Integrator,
    flat: f64,
    /// `[r | sigma | zeta]`, each of `grid.cells`.
    u: Vec<f64>,
    prev: Vec<f64>,
    du: Vec<f64>,
    stages: Stages,
    ws: Workspace,
    imex: Imex,
}

/// Buffers of the IMEX step.
#[derive(Clone, Debug, Default)]
struct Imex {
    /// The hyperbolic part's physics: the same with D = 0.
    hyperbolic: Option<Physics>,
    u1: Vec<f64>,
    h1: Vec<f64>,
    h2: Vec<f64>,
    p1: Vec<f64>,
    b: Vec<f64>,
    /// Stage 2's right-hand side before the solve, to recover P(U2) without a product.
    b0: Vec<f64>,
    lower: Vec<f64>,
    diag: Vec<f64>,
    upper: Vec<f64>,
    cyclic: CyclicWorkspace,
}

#[derive(Clone, Debug)]
struct Workspace {
    /// Slope limiter of the reconstruction.
    limiter: Limiter,
    ends: Ends,
    s: Vec<f64>,
    /// `kf` per cell, padded like the state (`kf[i + 2]` is cell i's; see `boundary`).
    kf: Vec<f64>,
    kappa: Vec<f64>,
    x: Vec<f64>,
    y: Vec<f64>,
    pad_r: Vec<f64>,
    pad_s: Vec<f64>,
    pad_e: Vec<f64>,
    slope_r: Vec<f64>,
    slope_s: Vec<f64>,
    slope_e: Vec<f64>,
    flux_s: Vec<f64>,
    flux_e: Vec<f64>,
    wave: Vec<f64>,
    diffusion: Vec<f64>,
}

/// Largest element (at least 0), ignoring NaN: a state with NaNs is caught by the
/// health check after the step, and the step size should stay finite until then.
/// Eight independent lanes, so the reduction vectorises (a single running maximum is a
/// loop-carried dependency the compiler may not reorder).
fn max_of(v: &[f64]) -> f64 {
    let mut lanes = [0.0f64; 8];
    let chunks = v.chunks_exact(8);
    let rest = chunks.remainder();
    for c in chunks {
        for (m, &x) in lanes.iter_mut().zip(c) {
            *m = if x > *m { x } else { *m };
        }
    }
    lanes
        .iter()
        .chain(rest)
        .fold(0.0f64, |m, &x| if x > m { x } else { m })
}

impl<P: Parameterisation> Kt<P> {
    /// The same scheme with another slope limiter (minmod unless set).
    pub fn with_limiter(mut self, limiter: Limiter) -> Self {
        self.ws.limiter = limiter;
        self
    }

    /// The same scheme on a sector bounded by mirror lines (periodic unless set).
    pub fn with_ends(mut self, ends: Ends) -> Self {
        self.ws.ends = ends;
        self
    }

    /// Cells start with uniform density `rho0` on the discrete interface: `eta = rho0 g`.
    pub fn new(p: P, phys: Physics, grid: Grid, init: &Sampled, integrator: Integrator) -> Self {
        let n = grid.cells;
        let mut u = Vec::with_capacity(3 * n);
        u.extend_from_slice(&init.r);
        u.extend_from_slice(&init.sigma);
        u.extend((0..n).map(|i| phys.rho0 * p.metric(init.r[i], init.sigma[i])));
        let length: f64 = (0..n)
            .map(|i| p.metric(init.r[i], init.sigma[i]))
            .sum::<f64>()
            * grid.ds;
        let z = vec![0.0; n];
        let ws = Workspace {
            limiter: Limiter::Minmod,
            ends: Ends::Periodic,
            s: grid.centres(),
            kf: vec![phys.kf0; n + 2 * GHOSTS],
            kappa: z.clone(),
            x: z.clone(),
            y: z.clone(),
            pad_r: vec![0.0; n + 2 * GHOSTS],
            pad_s: vec![0.0; n + 2 * GHOSTS],
            pad_e: vec![0.0; n + 2 * GHOSTS],
            slope_r: vec![0.0; n + 2],
            slope_s: vec![0.0; n + 2],
            slope_e: vec![0.0; n + 2],
            flux_s: vec![0.0; n + 1],
            flux_e: vec![0.0; n + 1],
            wave: vec![0.0; n + 1],
            diffusion: vec![0.0; n + 1],
        };
        Kt {
            p,
            flat: crate::model::secretion::FLAT_CURVATURE / length,
            phys,
            grid,
            integrator,
            prev: u.clone(),
            du: vec![0.0; 3 * n],
            u,
            stages: Stages::default(),
            ws,
            imex: Imex::default(),
        }
    }

    fn limit(&self, sp: Speeds) -> (f64, f64) {
        let ds = self.grid.ds;
        // Forward Euler on the minmod KT scheme is TVD up to a Courant number of 1/2;
        // central explicit diffusion is stable up to D dt/Δs² = 1/2. The sum of rates
        // bounds the combined operator.
        let stability = 1.0 / (2.0 * sp.wave / ds + 2.0 * sp.diffusion / (ds * ds));
        let accuracy = if sp.source > 0.0 {
            SOURCE_FRACTION / sp.source
        } else {
            f64::INFINITY
        };
        (stability, accuracy)
    }
}

impl<P: Parameterisation> Kt<P> {
    /// Coefficients of the parabolic operator `(P zeta)_i = lower_i zeta_{i−1} + diag_i
    /// zeta_i + upper_i zeta_{i+1}`, the central parabolic flux of `rhs` written as a
    /// matrix, from the thickness and slope of `u`. In flux form, so every column sums to
    /// zero and an implicit solve conserves cells. Linear in `eta`, and so in `zeta`:
    /// depletion's integrating factor passes through it unchanged.
    fn parabolic_matrix(&mut self, u: &[f64]) {
        let n = self.grid.cells;
        let inv_ds = 1.0 / self.grid.ds;
        let (r, sigma) = (&u[..n], &u[n..2 * n]);
        let m = &mut self.imex;
        m.lower.resize(n, 0.0);
        m.diag.resize(n, 0.0);
        m.upper.resize(n, 0.0);
        let mirror = self.ws.ends == Ends::Mirror;
        // Face k between cells k − 1 and k: flux = d (zeta_k − zeta_{k−1})/Δs − c (zeta_{k−1} + zeta_k)/2.
        // No cells cross a mirror end: its face has no parabolic flux.
        let face = |k: usize| {
            if mirror && (k == 0 || k == n) {
                return (0.0, 0.0);
            }
            let km = (k + n - 1) % n;
            let q = self.p.parabolic_flux(
                self.phys.diffusivity,
                0.5 * (r[km] + r[k]),
                0.5 * (sigma[km] + sigma[k]),
                (sigma[k] - sigma[km]) * inv_ds,
                0.0,
                0.0,
            );
            (q.diffusion * inv_ds, q.drift)
        };
        let (mut dl, mut cl) = face(0);
        for i in 0..n {
            let (dr, cr) = face(if mirror { i + 1 } else { (i + 1) % n });
            m.lower[i] = (dl + 0.5 * cl) * inv_ds;
            m.diag[i] = (-dr - 0.5 * cr - dl + 0.5 * cl) * inv_ds;
            m.upper[i] = (dr - 0.5 * cr) * inv_ds;
            (dl, cl) = (dr, cr);
        }
    }

    /// Solve `(I − gamma dt P) x = b` for the zeta block in place.
    fn implicit_solve(&mut self, gamma_dt: f64, zeta: &mut [f64]) {
        let m = &mut self.imex;
        let n = zeta.len();
        for i in 0..n {
            m.lower[i] *= -gamma_dt;
            m.upper[i] *= -gamma_dt;
            m.diag[i] = 1.0 - gamma_dt * m.diag[i];
        }
        match self.ws.ends {
            Ends::Periodic => solve_periodic(&m.lower, &m.diag, &m.upper, zeta, &mut m.cyclic),
            // The end faces carry no flux, so the system is plainly tridiagonal.
            Ends::Mirror => solve(&m.lower, &m.diag, &m.upper, zeta, &mut m.cyclic),
        }
    }

    /// One IMEX-SSP2(2,2,2) step (Pareschi & Russo 2005), `gamma = 1 − 1/√2`:
    /// `U1 = u + gamma dt P(U1)`;
    /// `U2 = u + dt H(U1) + dt [(1 − 2 gamma) P(U1) + gamma P(U2)]`;
    /// `u+ = u + dt/2 [H(U1) + H(U2)] + dt/2 [P(U1) + P(U2)]`.
    /// `P` acts on zeta only, so `U1` keeps `u`'s thickness and slope.
    fn step_imex(&mut self, t: f64, policy: StepPolicy, max_dt: f64) -> StepInfo {
        let n = self.grid.cells;
        let gamma = 1.0 - std::f64::consts::FRAC_1_SQRT_2;
        let hyper = self
            .imex
            .hyperbolic
            .get_or_insert_with(|| Physics {
                diffusivity: 0.0,
                ..self.phys.clone()
            })
            .clone();
        // The hyperbolic limit at u sets the step; the parabolic one no longer binds.
        let sp = rhs(
            &self.p,
            &hyper,
            &self.grid,
            self.flat,
            t,
            &self.u,
            &mut self.du,
            &mut self.ws,
        );
        let (stability, accuracy) = self.limit(Speeds {
            diffusion: 0.0,
            ..sp
        });
        let dt = match policy {
            StepPolicy::Adaptive { safety } => (safety * stability).min(accuracy),
            StepPolicy::Fixed { dt } => dt,
        }
        .min(max_dt);
        let mut u1 = std::mem::take(&mut self.imex.u1);
        let (mut h1, mut h2, mut p1, mut b) = (
            std::mem::take(&mut self.imex.h1),
            std::mem::take(&mut self.imex.h2),
            std::mem::take(&mut self.imex.p1),
            std::mem::take(&mut self.imex.b),
        );
        for v in [&mut u1, &mut h1, &mut h2, &mut b] {
            v.resize(3 * n, 0.0);
        }
        p1.resize(n, 0.0);
        // Stage 1.
        u1.copy_from_slice(&self.u);
        let u = std::mem::take(&mut self.u);
        self.parabolic_matrix(&u);
        self.implicit_solve(gamma * dt, &mut u1[2 * n..]);
        for i in 0..n {
            p1[i] = (u1[2 * n + i] - u[2 * n + i]) / (gamma * dt);
        }
        rhs(
            &self.p,
            &hyper,
            &self.grid,
            self.flat,
            t,
            &u1,
            &mut h1,
            &mut self.ws,
        );
        // Stage 2: explicit part, then the implicit solve with U2's own thickness and slope.
        for i in 0..3 * n {
            b[i] = u[i] + dt * h1[i];
        }
        for i in 0..n {
            b[2 * n + i] += dt * (1.0 - 2.0 * gamma) * p1[i];
        }
        let mut rhs2 = std::mem::take(&mut self.imex.b0);
        rhs2.clear();
        rhs2.extend_from_slice(&b[2 * n..]);
        self.parabolic_matrix(&b);
        self.implicit_solve(gamma * dt, &mut b[2 * n..]);
        rhs(
            &self.p,
            &hyper,
            &self.grid,
            self.flat,
            t + dt,
            &b,
            &mut h2,
            &mut self.ws,
        );
        // Final combination, written into `prev`, then swapped as in the explicit step.
        for i in 0..3 * n {
            self.prev[i] = u[i] + 0.5 * dt * (h1[i] + h2[i]);
        }
        for i in 0..n {
            let p2 = (b[2 * n + i] - rhs2[i]) / (gamma * dt);
            self.prev[2 * n + i] += 0.5 * dt * (p1[i] + p2);
        }
        self.u = u;
        std::mem::swap(&mut self.u, &mut self.prev);
        self.imex.u1 = u1;
        self.imex.b0 = rhs2;
        (self.imex.h1, self.imex.h2, self.imex.p1, self.imex.b) = (h1, h2, p1, b);
        StepInfo {
            dt,
            dt_limit: stability,
        }
    }
}

/// Right-hand side of the semi-discrete system at time `t`.
#[allow(clippy::too_many_arguments)]
fn rhs<P: Parameterisation>(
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
    let ds = grid.ds;
    let inv_ds = 1.0 / ds;
    let (limiter, ends) = (ws.limiter, ws.ends);
    let (r, rest) = u.split_at(n);
    let (sigma, zeta) = rest.split_at(n);
    let decay = (-phys.depletion_rate * t).exp();
    // eta = e^{−At} zeta, written straight into its padded copy.
    for (e, z) in ws.pad_e[2..n + 2].iter_mut().zip(zeta) {
        *e = decay * z;
    }
    fill_ghosts(&mut ws.pad_e, ends, Parity::Even);
    let variable_kf = phys.secretion_law.needs_curvature();
    if variable_kf {
        for (((x, y), &s), &r) in ws.x.iter_mut().zip(ws.y.iter_mut()).zip(&ws.s).zip(r) {
            [*x, *y] = p.point(s, r);
        }
        let (before, after) = match ends {
            Ends::Periodic => (
                p.wrap([ws.x[n - 1], ws.y[n - 1]], -1.0),
                p.wrap([ws.x[0], ws.y[0]], 1.0),
            ),
            // The neighbours across a mirror end are the end cells' reflections.
            Ends::Mirror => (
                p.point(-ws.s[0], r[0]),
                p.point(2.0 * grid.period - ws.s[n - 1], r[n - 1]),
            ),
        };
        menger_curvature_between(&ws.x, &ws.y, before, after, &mut ws.kappa);
        for (k, kappa) in ws.kf[2..n + 2].iter_mut().zip(&ws.kappa) {
            *k = phys.secretion_law.kf(phys.kf0, *kappa, flat);
        }
        fill_ghosts(&mut ws.kf, ends, Parity::Even);
    }
    pad(r, &mut ws.pad_r, ends, Parity::Even);
    pad(sigma, &mut ws.pad_s, ends, Parity::Odd);
    if P::FLUX_USES_R {
        limited_slopes(&ws.pad_r, &mut ws.slope_r, limiter);
    }
    limited_slopes(&ws.pad_s, &mut ws.slope_s, limiter);
    limited_slopes(&ws.pad_e, &mut ws.slope_e, limiter);

    let d = phys.diffusivity;
    let mut sp = Speeds::default();
    // Face k lies between cells k − 1 (left, padded index k + 1) and k (right, k + 2),
    // k = 0..=n: on a periodic grid face n repeats face 0 from the same numbers, so the
    // fluxes telescope exactly.
    // Equal-length views let the compiler drop every bounds check in the face loop.
    let m = n + 1;
    let (r_l, r_r) = (&ws.pad_r[1..m + 1], &ws.pad_r[2..m + 2]);
    let (s_l, s_r) = (&ws.pad_s[1..m + 1], &ws.pad_s[2..m + 2]);
    let (e_l, e_r) = (&ws.pad_e[1..m + 1], &ws.pad_e[2..m + 2]);
    let (k_l, k_r) = (&ws.kf[1..m + 1], &ws.kf[2..m + 2]);
    let (dr_l, dr_r) = (&ws.slope_r[0..m], &ws.slope_r[1..m + 1]);
    let (ds_l, ds_r) = (&ws.slope_s[0..m], &ws.slope_s[1..m + 1]);
    let (de_l, de_r) = (&ws.slope_e[0..m], &ws.slope_e[1..m + 1]);
    let (flux_s, flux_e) = (&mut ws.flux_s[0..m], &mut ws.flux_e[0..m]);
    let (wave, diffusion) = (&mut ws.wave[0..m], &mut ws.diffusion[0..m]);
    for k in 0..m {
        let (rl, rr) = if P::FLUX_USES_R {
            (r_l[k] + 0.5 * dr_l[k], r_r[k] - 0.5 * dr_r[k])
        } else {
            (r_l[k], r_r[k])
        };
        let sl = s_l[k] + 0.5 * ds_l[k];
        let sr = s_r[k] - 0.5 * ds_r[k];
        let el = e_l[k] + 0.5 * de_l[k];
        let er = e_r[k] - 0.5 * de_r[k];
        let (fsl, fel, al) = p.flux_and_speed(rl, sl, el, k_l[k]);
        let (fsr, fer, ar) = p.flux_and_speed(rr, sr, er, k_r[k]);
        let a = al.max(ar);
        // Rusanov (local Lax–Friedrichs) flux: the KT flux with the one local speed.
        let h_s = 0.5 * (fsl + fsr) - 0.5 * a * (sr - sl);
        let h_e = 0.5 * (fel + fer) - 0.5 * a * (er - el);
        let q = p.parabolic_flux(
            d,
            0.5 * (r_l[k] + r_r[k]),
            0.5 * (s_l[k] + s_r[k]),
            (s_r[k] - s_l[k]) * inv_ds,
            0.5 * (e_l[k] + e_r[k]),
            (e_r[k] - e_l[k]) * inv_ds,
        );
        flux_s[k] = h_s;
        flux_e[k] = h_e - q.flux;
        wave[k] = a + q.drift.abs();
        diffusion[k] = q.diffusion;
    }
    // Reduced apart from the face loop, which then has no loop-carried dependency.
    sp.wave = max_of(wave);
    sp.diffusion = max_of(diffusion);
    if ends == Ends::Mirror {
        // The cell flux is odd under the reflection, so it vanishes at a mirror end; set
        // it exactly, so that no round-off moves cells across it.
        ws.flux_e[0] = 0.0;
        ws.flux_e[n] = 0.0;
    }

    let (dr, rest) = du.split_at_mut(n);
    let (dsig, dzeta) = rest.split_at_mut(n);
    let grow = 1.0 / decay;
    let kf = &ws.kf[2..n + 2];
    let eta = &ws.pad_e[2..n + 2];
    for i in 0..n {
        dr[i] = p.source(r[i], eta[i], kf[i]);
    }
    if P::CAN_CLOSE {
        let rate = &mut ws.wave[0..n];
        for i in 0..n {
            rate[i] = (dr[i] / r[i]).abs();
        }
        sp.source = max_of(rate);
    }
    let (fs_l, fs_r) = (&ws.flux_s[0..n], &ws.flux_s[1..n + 1]);
    let (fe_l, fe_r) = (&ws.flux_e[0..n], &ws.flux_e[1..n + 1]);
    for i in 0..n {
        dsig[i] = -(fs_r[i] - fs_l[i]) * inv_ds;
        dzeta[i] = -(fe_r[i] - fe_l[i]) * (inv_ds * grow);
    }
    sp
}

impl<P: Parameterisation> Solver for Kt<P> {
    fn scheme(&self) -> &'static str {
        "kt"
    }

    fn step(&mut self, t: f64, policy: StepPolicy, max_dt: f64) -> StepInfo {
        if self.integrator == Integrator::ImexSsp2 {
            return self.step_imex(t, policy, max_dt);
        }
        let sp = rhs(
            &self.p,
            &self.phys,
            &self.grid,
            self.flat,
            t,
            &self.u,
            &mut self.du,
            &mut self.ws,
        );
        let (stability, accuracy) = self.limit(sp);
        let dt = match policy {
            StepPolicy::Adaptive { safety } => (safety * stability).min(accuracy),
            StepPolicy::Fixed { dt } => dt,
        }
        .min(max_dt);
        let (p, phys, grid, flat, ws) = (&self.p, &self.phys, &self.grid, self.flat, &mut self.ws);
        advance(
            self.integrator,
            t,
            dt,
            &self.u,
            &self.du,
            &mut self.prev,
            &mut self.stages,
            |t, u, du| {
                rhs(p, phys, grid, flat, t, u, du, ws);
            },
        );
        // The new state is in `prev`: swap, so `prev` holds the old one for a rollback.
        std::mem::swap(&mut self.u, &mut self.prev);
        StepInfo {
            dt,
            dt_limit: stability,
        }
    }

    fn rollback(&mut self) {
        std::mem::swap(&mut self.u, &mut self.prev);
    }

    fn view(&self, t: f64) -> InterfaceView {
        let n = self.grid.cells;
        let decay = (-self.phys.depletion_rate * t).exp();
        let r = self.u[..n].to_vec();
        let r_s = self.u[n..2 * n].to_vec();
        let eta: Vec<f64> = self.u[2 * n..].iter().map(|z| decay * z).collect();
        let rho = (0..n)
            .map(|i| eta[i] / self.p.metric(r[i], r_s[i]))
            .collect();
        InterfaceView { r, r_s, eta, rho }
    }

    fn health(&self, t: f64) -> Health {
        let n = self.grid.cells;
        let decay = (-self.phys.depletion_rate * t).exp();
        let (r, sigma, zeta) = (&self.u[..n], &self.u[n..2 * n], &self.u[2 * n..]);
        let cell = |i: usize| {
            let (eta, g) = (decay * zeta[i], self.p.metric(r[i], sigma[i]));
            CellState {
                r: r[i],
                r_s: sigma[i],
                eta,
                rho: eta / g,
                g,
            }
        };
        health_of(n, cell, self.p.growth_sign() < 0.0, self.ws.ends)
    }
}
