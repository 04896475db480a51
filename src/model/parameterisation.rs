//! What a scheme needs to know about a parameterisation of the interface.

/// A parameterisation `γ(s, t)` of the interface by a thickness function `r(s, t)`.
///
/// Conservative system (appendix A, `h_t_cons`–`eta_t_cons_polar`), per cell:
/// `r_t = source(r, eta, kf)`, `sigma_t + [f_sigma]_s = 0`,
/// `eta_t + [f_eta − q_eta]_s = −A eta`, where `(f_sigma, f_eta)` is the hyperbolic flux
/// and `q_eta` the parabolic (diffusive) flux.
///
/// Non-conservative system (`h_t_appx`, `rho_t_appx`, and the polar pair), for finite
/// differences: `r_t = front_rate(v, r, r_s)`,
/// `rho_t = tangential(v, r, r_s) rho_s − rho v kappa + D rho_ll − A rho`.
pub trait Parameterisation: Send + Sync + Copy + 'static {
    /// Period of `s`.
    fn period(&self) -> f64;
    /// `+1` where growth increases `r` (trench floor rises), `−1` where it decreases it
    /// (pore radius shrinks). Upwinding is written once for the increasing case.
    fn growth_sign(&self) -> f64;
    /// Metric `g = |γ_s|`: the square root of [`Parameterisation::metric_squared`], so
    /// that a check may bound `g` from `g²` without the root.
    #[inline]
    fn metric(&self, r: f64, sigma: f64) -> f64 {
        self.metric_squared(r, sigma).sqrt()
    }
    /// `g² = |γ_s|²`.
    fn metric_squared(&self, r: f64, sigma: f64) -> f64;
    /// Interface point `γ(s)`, relative to the parameterisation's origin.
    fn point(&self, s: f64, r: f64) -> [f64; 2];
    /// The point `γ(s ± period)` from `γ(s) = p`, `turns` = ±1: a trench repeats shifted
    /// along x; a pore (or one sector of a symmetric pore) repeats rotated about its centre.
    fn wrap(&self, p: [f64; 2], turns: f64) -> [f64; 2];

    /// Hyperbolic flux `(f_sigma, f_eta)`.
    fn flux(&self, r: f64, sigma: f64, eta: f64, kf: f64) -> (f64, f64);
    /// Largest |eigenvalue| of the Jacobian of the hyperbolic flux with respect to
    /// `(sigma, eta)` (in closed form: the system is strictly hyperbolic).
    fn spectral_radius(&self, r: f64, sigma: f64, eta: f64, kf: f64) -> f64;
    /// `(f_sigma, f_eta, spectral radius)` together: the hot loop of `kt`, where the
    /// two share their reciprocals.
    #[inline]
    fn flux_and_speed(&self, r: f64, sigma: f64, eta: f64, kf: f64) -> (f64, f64, f64) {
        let (a, b) = self.flux(r, sigma, eta, kf);
        (a, b, self.spectral_radius(r, sigma, eta, kf))
    }
    /// `(c_f, c_a)` with `f_eta = c_f kf eta²` and spectral radius `c_a kf |eta|` at
    /// `(r, sigma)`: both parameterisations' cell flux is quadratic in `eta` and their
    /// eigenvalues linear in it, so a face whose geometry is fixed (`kt_hj`) needs these
    /// once for its two sides.
    #[inline]
    fn eta_flux_coefficients(&self, r: f64, sigma: f64) -> (f64, f64) {
        let (_, f, a) = self.flux_and_speed(r, sigma, 1.0, 1.0);
        (f, a)
    }
    /// Whether the hyperbolic and parabolic fluxes depend on `r` (so `kt` must
    /// reconstruct it at faces).
    const FLUX_USES_R: bool;
    /// Whether the interface can close (a pore's radius reaching zero), so the step must
    /// also resolve `r / |r_t|`.
    const CAN_CLOSE: bool;
    /// Parabolic flux `q_eta` of the `eta` equation at a face, from face values and face
    /// derivatives; also returns the effective diffusion coefficient `D/g²` and the drift
    /// speed (the part of `q_eta` proportional to `eta`), which bound the stable step.
    fn parabolic_flux(
        &self,
        d: f64,
        r: f64,
        sigma: f64,
        sigma_s: f64,
        eta: f64,
        eta_s: f64,
    ) -> ParabolicFlux;
    /// Rate of change of the thickness `r_t` in the conservative system.
    fn source(&self, r: f64, eta: f64, kf: f64) -> f64;

    /// `r_t` of the non-conservative system given the normal speed and an upwind `r_s`.
    fn front_rate(&self, v: f64, r: f64, r_s: f64) -> f64;
    /// `(γ_t·τ)/g`: coefficient of `rho_s` in the non-conservative density equation.
    fn tangential(&self, v: f64, r: f64, r_s: f64) -> f64;
    /// `g_s` from `r`, `r_s`, `r_ss`, for the Laplace–Beltrami operator
    /// `rho_ll = rho_ss/g² − g_s rho_s/g³`.
    fn metric_derivative(&self, r: f64, r_s: f64, r_ss: f64) -> f64;
    /// Tissue area produced, per unit `s`, between thickness `r0` and `r`.
    fn area_density(&self, r0: f64, r: f64) -> f64;
}

/// Parabolic flux at a face; see [`Parameterisation::parabolic_flux`].
#[derive(Clone, Copy, Debug)]
pub struct ParabolicFlux {
    pub flux: f64,
    pub diffusion: f64,
    pub drift: f64,
}
