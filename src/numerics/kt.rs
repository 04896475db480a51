//! Kurganov–Tadmor semi-discrete central finite volumes on the conservative system
//! (appendix `appx:num`, Eq. `kt-semi-discrete`, with the paper's slip corrected: flux
//! differences are divided by the cell width Δs, not by Δt).
//!
//! State per cell: thickness `r` (h or R), slope `sigma`, and `zeta = e^{A t} eta`.
//! Depletion `−A eta` is uniform, so it is integrated exactly by this integrating
//! factor: the fluxes telescope, `Σ zeta Δs` is constant to round-off in every
//! Runge–Kutta stage, and `N(t) = e^{−A t} Σ zeta Δs = N0 e^{−A t}` to round-off.

use super::boundary::{edges, fill_ghosts, Edges, Ends, Parity, GHOSTS};
use super::driver::{Discretisation, Driver, Part, PhysicsParts, Speeds};
use super::imex::Matrix;
use super::integrators::Integrator;
use super::reconstruction::{minmod, Limiter};
use super::{
    health_bounds_of, health_of, CellBlock, CellState, Health, HealthBounds, InterfaceView,
};
use crate::geometry::{Grid, Sampled};
use crate::model::{
    menger_curvature_between, sensed_curvature, Parameterisation, Physics, SensedScratch,
};

/// The paper's conservative system on one grid; its state is `[r | sigma | zeta]`, each
/// of `grid.cells`.
pub struct KtSystem<P: Parameterisation> {
    p: P,
    physics: PhysicsParts,
    grid: Grid,
    flat: f64,
    ws: Workspace,
}

/// `kt` on the paper's slope front, stepped.
pub type Kt<P> = Driver<KtSystem<P>>;

#[derive(Clone, Debug)]
struct Workspace {
    /// Slope limiter of the reconstruction.
    limiter: Limiter,
    ends: Ends,
    sec: Secretion,
    /// `eta = e^{−At} zeta`, padded by its ghosts (`r` and `sigma` are read in place).
    pad_e: Vec<f64>,
    /// Half each cell's limited slope (padded by one cell each side).
    slope_r: Vec<f64>,
    slope_s: Vec<f64>,
    slope_e: Vec<f64>,
    flux_s: Vec<f64>,
    flux_e: Vec<f64>,
    wave: Vec<f64>,
    diffusion: Vec<f64>,
    /// `|r_t / r|` per cell, for the step of a closing pore.
    rate: Vec<f64>,
    /// Each cell's metric, for a law that senses curvature over a length.
    metric: Vec<f64>,
    /// The parabolic matrix's diffusion and drift coefficients at faces `0 ..= n`.
    face_d: Vec<f64>,
    face_c: Vec<f64>,
}

/// The secretory rate per cell and what it is computed from: the interface points and
/// their curvature (for a law that depends on it).
#[derive(Clone, Debug)]
pub(super) struct Secretion {
    s: Vec<f64>,
    x: Vec<f64>,
    y: Vec<f64>,
    kappa: Vec<f64>,
    /// `kf` per cell, padded like the state (`kf[i + 2]` is cell i's; see `boundary`).
    pub(super) kf: Vec<f64>,
    /// For a law with a sensing length: the cells' points and lengths continued `halo`
    /// cells beyond each end (and one more), each cell's length, and scratch space.
    ex: Vec<f64>,
    ey: Vec<f64>,
    eg: Vec<f64>,
    halo: usize,
    arc: Vec<f64>,
    scratch: SensedScratch,
}

impl Secretion {
    /// `kf0` everywhere, as the constant law keeps it.
    pub(super) fn new(grid: &Grid, kf0: f64) -> Self {
        let n = grid.cells;
        Secretion {
            s: grid.centres(),
            x: vec![0.0; n],
            y: vec![0.0; n],
            kappa: vec![0.0; n],
            kf: vec![kf0; n + 2 * GHOSTS],
            ex: Vec::new(),
            ey: Vec::new(),
            eg: Vec::new(),
            halo: 2,
            arc: vec![0.0; n],
            scratch: SensedScratch::default(),
        }
    }

    /// The curvature sensed over `half` on either side ([`sensed_curvature`]) from the
    /// cells' points, continued beyond the ends as far as the window reaches: by the
    /// period's wrap, or by reflection at a mirror end, as many times as needed (a
    /// window longer than a closing pore).
    fn sensed<P: Parameterisation>(
        &mut self,
        p: &P,
        period: f64,
        ends: Ends,
        r: &[f64],
        metric: &[f64],
        half: f64,
    ) {
        let n = r.len();
        let s = &self.s;
        let mut half = half;
        // Point `j` (any integer) and the cell it is.
        let at = |j: isize| -> ([f64; 2], usize) {
            match ends {
                Ends::Periodic => {
                    let nn = n as isize;
                    let (m, k) = (j.rem_euclid(nn) as usize, j.div_euclid(nn));
                    let q = p.point(s[m], r[m]);
                    if k == 0 {
                        (q, m)
                    } else {
                        (p.wrap(q, k as f64), m)
                    }
                }
                Ends::Mirror => {
                    let n2 = 2 * n as isize;
                    let (m, k) = (j.rem_euclid(n2) as usize, j.div_euclid(n2));
                    let shift = 2.0 * period * k as f64;
                    if m < n {
                        (p.point(s[m] + shift, r[m]), m)
                    } else {
                        let i = 2 * n - 1 - m;
                        (p.point(2.0 * period - s[i] + shift, r[i]), i)
                    }
                }
            }
        };
        let ds = if n > 1 { s[1] - s[0] } else { period };
        loop {
            let h = self.halo;
            let m = n + 2 * h + 2;
            self.ex.resize(m, 0.0);
            self.ey.resize(m, 0.0);
            self.eg.resize(m, 0.0);
            for e in 0..m {
                let ([x, y], cell) = at(e as isize - h as isize - 1);
                (self.ex[e], self.ey[e]) = (x, y);
                self.eg[e] = metric[cell] * ds;
            }
            if sensed_curvature(
                &self.ex,
                &self.ey,
                Some(&self.eg),
                h + 1,
                half,
                &mut self.kappa,
                &mut self.arc,
                &mut self.scratch,
            ) {
                return;
            }
            if h < 64 * n.max(8) {
                self.halo = 2 * h;
            } else {
                // Only a pore about to close is 32 times shorter than the window: its
                // curvature is then far beyond −kappa0, and the window's length moot.
                half *= 0.5;
            }
        }
    }

    /// `kf` from the curvature of the cell centres' points of thickness `r`: Menger's
    /// at each point, or sensed over the law's length with arc lengths from the cells'
    /// `metric` (the polyline's chords cut a corner short by about a third of a cell,
    /// which would shift every window reaching across it: first order).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn update<P: Parameterisation>(
        &mut self,
        p: &P,
        phys: &Physics,
        period: f64,
        flat: f64,
        ends: Ends,
        r: &[f64],
        metric: &[f64],
    ) {
        let n = r.len();
        for (((x, y), &s), &r) in self.x.iter_mut().zip(self.y.iter_mut()).zip(&self.s).zip(r) {
            [*x, *y] = p.point(s, r);
        }
        let (before, after) = match ends {
            Ends::Periodic => (
                p.wrap([self.x[n - 1], self.y[n - 1]], -1.0),
                p.wrap([self.x[0], self.y[0]], 1.0),
            ),
            // The neighbours across a mirror end are the end cells' reflections.
            Ends::Mirror => (
                p.point(-self.s[0], r[0]),
                p.point(2.0 * period - self.s[n - 1], r[n - 1]),
            ),
        };
        let half = 0.5 * phys.secretion_law.sensing_length();
        if half > 0.0 {
            self.sensed(p, period, ends, r, metric, half);
        } else {
            menger_curvature_between(&self.x, &self.y, before, after, &mut self.kappa);
        }
        for (k, kappa) in self.kf[2..n + 2].iter_mut().zip(&self.kappa) {
            *k = phys.secretion_law.kf(phys.kf0, *kappa, flat);
        }
        fill_ghosts(&mut self.kf, ends, Parity::Even);
    }

    /// Largest `|dkf/dkappa| |eta_i| / g_i³` over the cells (0 for a law that does not
    /// vary smoothly with `kappa`), from the curvature of the last [`Secretion::update`].
    /// `weight(i)` is `|eta_i| / g_i³` of the scheme's cells.
    pub(super) fn stiffness(
        &self,
        phys: &Physics,
        cells: usize,
        weight: impl Fn(usize) -> f64,
    ) -> f64 {
        if !matches!(
            phys.secretion_law,
            crate::model::SecretionLaw::ConcaveSmooth { .. }
        ) {
            return 0.0;
        }
        let law = phys.secretion_law;
        let half = 0.5 * law.sensing_length();
        // Sensed over a length, the curvature answers a wiggle of the grid's scale as a
        // second difference over `half`, not over a cell: the rate falls by about
        // (cell / half)² / 2 (the triangle's peak); twice that, for margin.
        let reach = |i: usize| {
            if half > 0.0 {
                (2.0 * (self.arc[i] / half).powi(2)).min(1.0)
            } else {
                1.0
            }
        };
        (0..cells)
            .map(|i| law.kf_slope(phys.kf0, self.kappa[i]) * weight(i) * reach(i))
            .fold(0.0, f64::max)
    }
}

/// Largest element (at least 0), ignoring NaN: a state with NaNs is caught by the
/// health check after the step, and the step size should stay finite until then.
/// Eight independent lanes, so the reduction vectorises (a single running maximum is a
/// loop-carried dependency the compiler may not reorder).
pub(super) fn max_of(v: &[f64]) -> f64 {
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

impl<P: Parameterisation> Driver<KtSystem<P>> {
    /// The same scheme with another slope limiter (minmod unless set).
    pub fn with_limiter(mut self, limiter: Limiter) -> Self {
        self.d.ws.limiter = limiter;
        self
    }

    /// The same scheme on a sector bounded by mirror lines (periodic unless set).
    pub fn with_ends(mut self, ends: Ends) -> Self {
        self.d.ws.ends = ends;
        self
    }

    /// Cells start with uniform density `rho0` on the discrete interface: `eta = rho0 g`.
    pub fn new(p: P, phys: Physics, grid: Grid, init: &Sampled, integrator: Integrator) -> Self {
        let n = grid.cells;
        // The kernel reads two cells at each end beside its ghosts (`boundary::edges`).
        assert!(n >= 2, "kt needs at least 2 cells, got {n}");
        let mut u = Vec::with_capacity(3 * n);
        u.extend_from_slice(&init.r);
        u.extend_from_slice(&init.sigma);
        match &init.arc {
            Some(arc) => u.extend(arc.iter().map(|a| phys.rho0 * a)),
            None => u.extend((0..n).map(|i| phys.rho0 * p.metric(init.r[i], init.sigma[i]))),
        }
        let length: f64 = (0..n)
            .map(|i| p.metric(init.r[i], init.sigma[i]))
            .sum::<f64>()
            * grid.ds;
        let ws = Workspace {
            limiter: Limiter::Minmod,
            ends: Ends::Periodic,
            sec: Secretion::new(&grid, phys.kf0),
            pad_e: vec![0.0; n + 2 * GHOSTS],
            slope_r: vec![0.0; n + 2],
            slope_s: vec![0.0; n + 2],
            slope_e: vec![0.0; n + 2],
            flux_s: vec![0.0; n + 1],
            flux_e: vec![0.0; n + 1],
            wave: vec![0.0; n + 1],
            diffusion: vec![0.0; n + 1],
            rate: vec![0.0; n],
            metric: Vec::new(),
            face_d: Vec::new(),
            face_c: Vec::new(),
        };
        let system = KtSystem {
            p,
            flat: crate::model::secretion::FLAT_CURVATURE / length,
            physics: PhysicsParts::new(phys),
            grid,
            ws,
        };
        Driver::from_state(system, u, integrator)
    }
}

impl<P: Parameterisation> Discretisation for KtSystem<P> {
    fn ds(&self) -> f64 {
        self.grid.ds
    }
    fn cells(&self) -> usize {
        self.grid.cells
    }
    fn zeta_start(&self) -> usize {
        2 * self.grid.cells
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

    /// The central parabolic flux of `rhs` written as a matrix, from the thickness and
    /// slope of `u`. Linear in `eta`, and so in `zeta`: depletion's integrating factor
    /// passes through it unchanged.
    fn parabolic_matrix(&mut self, u: &[f64], m: &mut Matrix) {
        let n = self.grid.cells;
        let inv_ds = 1.0 / self.grid.ds;
        let (r, sigma) = (&u[..n], &u[n..2 * n]);
        m.lower.resize(n, 0.0);
        m.diag.resize(n, 0.0);
        m.upper.resize(n, 0.0);
        // Face k between cells k − 1 and k: flux = d (zeta_k − zeta_{k−1})/Δs − c (zeta_{k−1} + zeta_k)/2.
        let (p, diffusivity) = (&self.p, self.physics.whole.diffusivity);
        let face = |r_l: f64, r_r: f64, s_l: f64, s_r: f64| {
            let q = p.parabolic_flux(
                diffusivity,
                0.5 * (r_l + r_r),
                0.5 * (s_l + s_r),
                (s_r - s_l) * inv_ds,
                0.0,
                0.0,
            );
            (q.diffusion * inv_ds, q.drift)
        };
        let (fd, fc) = (&mut self.ws.face_d, &mut self.ws.face_c);
        fd.resize(n + 1, 0.0);
        fc.resize(n + 1, 0.0);
        // Faces 1..n − 1 over equal-length views (no bounds checks: the division of each
        // vectorises); face 0 across the wrap, and face n the same numbers.
        let (r_l, r_r, s_l, s_r) = (&r[..n - 1], &r[1..], &sigma[..n - 1], &sigma[1..]);
        for k in 0..n - 1 {
            (fd[k + 1], fc[k + 1]) = face(r_l[k], r_r[k], s_l[k], s_r[k]);
        }
        (fd[0], fc[0]) = face(r[n - 1], r[0], sigma[n - 1], sigma[0]);
        (fd[n], fc[n]) = (fd[0], fc[0]);
        if self.ws.ends == Ends::Mirror {
            // No cells cross a mirror end: its face has no parabolic flux.
            (fd[0], fc[0], fd[n], fc[n]) = (0.0, 0.0, 0.0, 0.0);
        }
        let (dl, dr, cl, cr) = (&fd[..n], &fd[1..], &fc[..n], &fc[1..]);
        let (lower, diag, upper) = (&mut m.lower[..n], &mut m.diag[..n], &mut m.upper[..n]);
        for i in 0..n {
            lower[i] = (dl[i] + 0.5 * cl[i]) * inv_ds;
            diag[i] = (-dr[i] - 0.5 * cr[i] - dl[i] + 0.5 * cl[i]) * inv_ds;
            upper[i] = (dr[i] - 0.5 * cr[i]) * inv_ds;
        }
    }

    fn view(&self, u: &[f64], t: f64) -> InterfaceView {
        let n = self.grid.cells;
        let decay = (-self.physics.whole.depletion_rate * t).exp();
        let r = u[..n].to_vec();
        let sigma = &u[n..2 * n];
        let eta: Vec<f64> = u[2 * n..].iter().map(|z| decay * z).collect();
        let g: Vec<f64> = (0..n).map(|i| self.p.metric(r[i], sigma[i])).collect();
        let rho = (0..n).map(|i| eta[i] / g[i]).collect();
        InterfaceView { r, eta, rho, g }
    }

    fn health(&self, u: &[f64], t: f64) -> Health {
        let n = self.grid.cells;
        let decay = (-self.physics.whole.depletion_rate * t).exp();
        let (r, sigma, zeta) = (&u[..n], &u[n..2 * n], &u[2 * n..]);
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

    fn health_bounds(&self, u: &[f64], t: f64) -> Option<HealthBounds> {
        let n = self.grid.cells;
        let decay = (-self.physics.whole.depletion_rate * t).exp();
        let (r, sigma, zeta) = (&u[..n], &u[n..2 * n], &u[2 * n..]);
        let fill = |start: usize, len: usize, b: &mut CellBlock| {
            let cells = start..start + len;
            let (r, sigma, zeta) = (&r[cells.clone()], &sigma[cells.clone()], &zeta[cells]);
            for ((e, q), ((&r, &s), &z)) in b.eta[..len]
                .iter_mut()
                .zip(&mut b.g2[..len])
                .zip(r.iter().zip(sigma).zip(zeta))
            {
                (*e, *q) = (decay * z, self.p.metric_squared(r, s));
            }
        };
        Some(health_bounds_of(
            r,
            sigma,
            fill,
            self.p.growth_sign() < 0.0,
            self.ws.ends,
        ))
    }
}

/// Whether every cell's `kf` is 1 (the constant law with `kf0 = 1`, the paper's units):
/// the kernel then multiplies by the literal 1, which the compiler drops, and loads no
/// `kf` (`kf · x` is `x` to the bit).
pub(super) fn unit_kf(phys: &Physics) -> bool {
    !phys.secretion_law.needs_curvature() && phys.kf0 == 1.0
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
    // The speeds of the secretion law and of the source, found before the face loop.
    let mut secretion_and_source = (0.0, 0.0);
    if phys.secretion_law.needs_curvature() {
        if phys.secretion_law.sensing_length() > 0.0 {
            ws.metric.resize(n, 0.0);
            for ((g, &r), &s) in ws.metric.iter_mut().zip(r).zip(sigma) {
                *g = p.metric(r, s);
            }
        }
        ws.sec
            .update(p, phys, grid.period, flat, ends, r, &ws.metric);
    }
    if SPEEDS && phys.secretion_law.needs_curvature() {
        let eta = &ws.pad_e[2..n + 2];
        secretion_and_source.0 = ws
            .sec
            .stiffness(phys, n, |i| eta[i].abs() / p.metric(r[i], sigma[i]).powi(3));
    }
    // `r` and `sigma` are read in place; the ghosts beyond each end come from their
    // edges (what padded copies would hold there, without the copies).
    let edge_s = edges(sigma, ends, Parity::Odd);
    // A parameterisation whose fluxes ignore `r` gets it at the faces as zeros.
    let edge_r = if P::FLUX_USES_R {
        edges(r, ends, Parity::Even)
    } else {
        Edges::ZERO
    };
    let (dr, rest) = du.split_at_mut(n);
    let (dsig, dzeta) = rest.split_at_mut(n);
    // The slopes and the cells' `r_t` (a division per cell, and one more for the rate
    // of a closing pore) in one pass, so that the divisions overlap the limiters' work.
    match limiter {
        Limiter::Minmod => {
            cell_pass::<P, SPEEDS, UNIT_KF>(p, r, sigma, [&edge_r, &edge_s], ws, dr, minmod)
        }
        Limiter::Mc => {
            cell_pass::<P, SPEEDS, UNIT_KF>(p, r, sigma, [&edge_r, &edge_s], ws, dr, |a, b| {
                minmod(minmod(2.0 * a, 2.0 * b), 0.5 * (a + b))
            })
        }
    }
    if SPEEDS && P::CAN_CLOSE {
        secretion_and_source.1 = max_of(&ws.rate);
    }

    let d = phys.diffusivity;
    let mut sp = Speeds {
        secretion: secretion_and_source.0,
        source: secretion_and_source.1,
        ..Speeds::default()
    };
    // Face k lies between cells k − 1 and k, k = 0..=n; in the padded arrays (`eta`,
    // `kf`) those are k + 1 and k + 2, and their half slopes `slope_*[k]`, `[k + 1]`.
    // Faces 0 and n read a ghost from the edges; on a periodic grid face n repeats face
    // 0 from the same numbers, so the fluxes telescope exactly.
    let (pe, kf) = (&ws.pad_e, &ws.sec.kf);
    let (sr_, ss_, se_) = (&ws.slope_r, &ws.slope_s, &ws.slope_e);
    let side = |cell_r: f64, cell_s: f64, padded: usize| Side {
        r: cell_r,
        dr: if P::FLUX_USES_R { sr_[padded - 1] } else { 0.0 },
        s: cell_s,
        ds: ss_[padded - 1],
        e: pe[padded],
        de: se_[padded - 1],
        kf: if UNIT_KF { 1.0 } else { kf[padded] },
    };
    let first = face::<P, UNIT_KF>(
        p,
        d,
        inv_ds,
        side(edge_r.left[1], edge_s.left[1], 1),
        side(edge_r.left[2], edge_s.left[2], 2),
    );
    let last = face::<P, UNIT_KF>(
        p,
        d,
        inv_ds,
        side(edge_r.right[1], edge_s.right[1], n + 1),
        side(edge_r.right[2], edge_s.right[2], n + 2),
    );
    // Faces 1..n − 1 over equal-length views, so the compiler drops every bounds check.
    let m = n - 1;
    // (Read only where the fluxes use `r`.)
    let (r_l, r_r) = (&r[0..m], &r[1..m + 1]);
    let (s_l, s_r) = (&sigma[0..m], &sigma[1..m + 1]);
    let (e_l, e_r) = (&pe[2..m + 2], &pe[3..m + 3]);
    let (k_l, k_r) = (&kf[2..m + 2], &kf[3..m + 3]);
    let (dr_l, dr_r) = (&sr_[1..m + 1], &sr_[2..m + 2]);
    let (ds_l, ds_r) = (&ss_[1..m + 1], &ss_[2..m + 2]);
    let (de_l, de_r) = (&se_[1..m + 1], &se_[2..m + 2]);
    let (flux_s, flux_e) = (&mut ws.flux_s[..], &mut ws.flux_e[..]);
    let (wave, diffusion) = (&mut ws.wave[..], &mut ws.diffusion[..]);
    let mut store = |k: usize, f: Face| {
        flux_s[k] = f.flux_s;
        flux_e[k] = f.flux_e;
        if SPEEDS {
            wave[k] = f.wave;
            diffusion[k] = f.diffusion;
        }
    };
    store(0, first);
    store(n, last);
    let (fs, fe) = (&mut flux_s[1..m + 1], &mut flux_e[1..m + 1]);
    let (wv, df) = (&mut wave[1..m + 1], &mut diffusion[1..m + 1]);
    for k in 0..m {
        let at =
            |r: &[f64], dr: &[f64], s: &[f64], ds: &[f64], e: &[f64], de: &[f64], kf: &[f64]| {
                Side {
                    r: if P::FLUX_USES_R { r[k] } else { 0.0 },
                    dr: if P::FLUX_USES_R { dr[k] } else { 0.0 },
                    s: s[k],
                    ds: ds[k],
                    e: e[k],
                    de: de[k],
                    kf: if UNIT_KF { 1.0 } else { kf[k] },
                }
            };
        let f = face::<P, UNIT_KF>(
            p,
            d,
            inv_ds,
            at(r_l, dr_l, s_l, ds_l, e_l, de_l, k_l),
            at(r_r, dr_r, s_r, ds_r, e_r, de_r, k_r),
        );
        fs[k] = f.flux_s;
        fe[k] = f.flux_e;
        if SPEEDS {
            wv[k] = f.wave;
            df[k] = f.diffusion;
        }
    }
    if SPEEDS {
        // Reduced apart from the face loop, which then has no loop-carried dependency.
        sp.wave = max_of(wave);
        sp.diffusion = max_of(diffusion);
    }
    if ends == Ends::Mirror {
        // The cell flux is odd under the reflection, so it vanishes at a mirror end; set
        // it exactly, so that no round-off moves cells across it.
        ws.flux_e[0] = 0.0;
        ws.flux_e[n] = 0.0;
    }

    let grow = 1.0 / decay;
    let (fs_l, fs_r) = (&ws.flux_s[0..n], &ws.flux_s[1..n + 1]);
    let (fe_l, fe_r) = (&ws.flux_e[0..n], &ws.flux_e[1..n + 1]);
    let (dsig, dzeta) = (&mut dsig[..n], &mut dzeta[..n]);
    // Equal-length views: no bounds checks.
    for i in 0..n {
        dsig[i] = -(fs_r[i] - fs_l[i]) * inv_ds;
        dzeta[i] = -(fe_r[i] - fe_l[i]) * (inv_ds * grow);
    }
    sp
}

/// One cell's side of a face: its values and half slopes (`u ± slope/2` at its two
/// faces), and its `kf`.
#[derive(Clone, Copy)]
struct Side {
    r: f64,
    dr: f64,
    s: f64,
    ds: f64,
    e: f64,
    de: f64,
    kf: f64,
}

/// What a face gives its two cells: the fluxes of `sigma` and `eta` (hyperbolic less
/// parabolic), and the speeds that bound the step.
#[derive(Clone, Copy)]
struct Face {
    flux_s: f64,
    flux_e: f64,
    wave: f64,
    diffusion: f64,
}

/// The fluxes at the face between cells `l` and `r`: Rusanov's (local Lax–Friedrichs, the
/// KT flux with the one local speed) on the reconstructed values, and the central
/// parabolic flux on the cell values.
#[inline(always)]
fn face<P: Parameterisation, const UNIT_KF: bool>(
    p: &P,
    d: f64,
    inv_ds: f64,
    l: Side,
    r: Side,
) -> Face {
    // The parabolic flux first: the raw cell values it reads then need not stay live
    // (in registers or spilled) across the hyperbolic flux's work.
    let q = p.parabolic_flux(
        d,
        0.5 * (l.r + r.r),
        0.5 * (l.s + r.s),
        (r.s - l.s) * inv_ds,
        0.5 * (l.e + r.e),
        (r.e - l.e) * inv_ds,
    );
    let (rl, rr) = if P::FLUX_USES_R {
        (l.r + l.dr, r.r - r.dr)
    } else {
        (l.r, r.r)
    };
    let (sl, sr) = (l.s + l.ds, r.s - r.ds);
    let (el, er) = (l.e + l.de, r.e - r.de);
    let (kl, kr) = if UNIT_KF { (1.0, 1.0) } else { (l.kf, r.kf) };
    let (fsl, fel, al) = p.flux_and_speed(rl, sl, el, kl);
    let (fsr, fer, ar) = p.flux_and_speed(rr, sr, er, kr);
    let a = al.max(ar);
    let h_s = 0.5 * (fsl + fsr) - 0.5 * a * (sr - sl);
    let h_e = 0.5 * (fel + fer) - 0.5 * a * (er - el);
    Face {
        flux_s: h_s,
        flux_e: h_e - q.flux,
        wave: a + q.drift.abs(),
        diffusion: q.diffusion,
    }
}

/// Half the limited slopes of `r`, `sigma` (read in place, their ghosts from `edge`) and
/// the padded `eta` (as [`super::reconstruction::limited_slopes`] writes the slopes,
/// `slope` the limiter; halved once per cell rather than at each of its two faces) into
/// `ws.slope_*` (`slope_*[j]` is padded cell j + 1's), and each cell's `r_t` into `dr`,
/// with `SPEEDS` of a closing pore also `|r_t / r|` into `ws.rate`: one pass over the
/// cells 1..n − 1, then the two cells and two ghosts at each end.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn cell_pass<P: Parameterisation, const SPEEDS: bool, const UNIT_KF: bool>(
    p: &P,
    r: &[f64],
    sigma: &[f64],
    [edge_r, edge_s]: [&Edges; 2],
    ws: &mut Workspace,
    dr: &mut [f64],
    slope: impl Fn(f64, f64) -> f64,
) {
    let n = r.len();
    let with_r = P::FLUX_USES_R;
    let half = |v0: f64, v1: f64, v2: f64| 0.5 * slope(v1 - v0, v2 - v1);
    let source = |i: usize, e: f64| p.source(r[i], e, if UNIT_KF { 1.0 } else { ws.sec.kf[i + 2] });
    // Cells 1..n − 1 (m of them): cell i's neighbours in place, its `eta` at padded i + 2.
    let m = n - 2;
    let (r0, r1, r2) = (&r[0..m], &r[1..m + 1], &r[2..m + 2]);
    let (s0, s1, s2) = (&sigma[0..m], &sigma[1..m + 1], &sigma[2..m + 2]);
    let pe = &ws.pad_e;
    let (e0, e1, e2) = (&pe[2..m + 2], &pe[3..m + 3], &pe[4..m + 4]);
    let kf = &ws.sec.kf[3..m + 3];
    let (slope_r, slope_s, slope_e) = (
        &mut ws.slope_r[2..m + 2],
        &mut ws.slope_s[2..m + 2],
        &mut ws.slope_e[2..m + 2],
    );
    let (rate, dr_in) = (&mut ws.rate[1..m + 1], &mut dr[1..m + 1]);
    let r_in = &r[1..m + 1];
    for i in 0..m {
        if with_r {
            slope_r[i] = half(r0[i], r1[i], r2[i]);
        }
        slope_s[i] = half(s0[i], s1[i], s2[i]);
        slope_e[i] = half(e0[i], e1[i], e2[i]);
        dr_in[i] = p.source(r_in[i], e1[i], if UNIT_KF { 1.0 } else { kf[i] });
        if SPEEDS && P::CAN_CLOSE {
            rate[i] = (dr_in[i] / r_in[i]).abs();
        }
    }
    // The ends: slope[0], slope[1] from padded[0..=3], slope[n], slope[n + 1] from
    // padded[n..=n + 3]; the sources of cells 0 and n − 1.
    let ends = |v: &[f64; 4], w: &[f64; 4]| {
        [
            half(v[0], v[1], v[2]),
            half(v[1], v[2], v[3]),
            half(w[0], w[1], w[2]),
            half(w[1], w[2], w[3]),
        ]
    };
    let put = |out: &mut [f64], [a, b, c, d]: [f64; 4]| {
        (out[0], out[1], out[n], out[n + 1]) = (a, b, c, d);
    };
    if with_r {
        put(&mut ws.slope_r, ends(&edge_r.left, &edge_r.right));
    }
    put(&mut ws.slope_s, ends(&edge_s.left, &edge_s.right));
    let e_left = [pe[0], pe[1], pe[2], pe[3]];
    let e_right = [pe[n], pe[n + 1], pe[n + 2], pe[n + 3]];
    put(&mut ws.slope_e, ends(&e_left, &e_right));
    for i in [0, n - 1] {
        dr[i] = source(i, ws.pad_e[i + 2]);
        if SPEEDS && P::CAN_CLOSE {
            ws.rate[i] = (dr[i] / r[i]).abs();
        }
    }
}
