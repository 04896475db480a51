//! Cartesian parameterisation `γ(x) = (x, h(x))` (appendix `appx:cartesian`).

use super::parameterisation::{ParabolicFlux, Parameterisation};

#[derive(Clone, Copy, Debug)]
pub struct Cartesian {
    pub period: f64,
}

impl Parameterisation for Cartesian {
    fn period(&self) -> f64 {
        self.period
    }
    fn growth_sign(&self) -> f64 {
        1.0
    }
    #[inline]
    fn metric_squared(&self, _r: f64, sigma: f64) -> f64 {
        1.0 + sigma * sigma
    }
    fn point(&self, s: f64, r: f64) -> [f64; 2] {
        [s, r]
    }
    fn wrap(&self, p: [f64; 2], turns: f64) -> [f64; 2] {
        [p[0] + turns * self.period, p[1]]
    }

    /// `sigma_t + [−kf eta]_x = 0`, `eta_t + [−kf sigma eta²/(1+sigma²)]_x + … = 0`.
    #[inline]
    fn flux(&self, _r: f64, sigma: f64, eta: f64, kf: f64) -> (f64, f64) {
        (-kf * eta, -kf * sigma * eta * eta / (1.0 + sigma * sigma))
    }
    /// Eigenvalues `kf eta (−sigma ± 1)/(1+sigma²)`.
    #[inline]
    fn spectral_radius(&self, _r: f64, sigma: f64, eta: f64, kf: f64) -> f64 {
        kf * eta.abs() * (1.0 + sigma.abs()) / (1.0 + sigma * sigma)
    }
    #[inline]
    fn flux_and_speed(&self, _r: f64, sigma: f64, eta: f64, kf: f64) -> (f64, f64, f64) {
        let inv = 1.0 / (1.0 + sigma * sigma);
        let a = kf * eta;
        (
            -a,
            -a * sigma * eta * inv,
            a.abs() * (1.0 + sigma.abs()) * inv,
        )
    }
    #[inline]
    fn eta_flux_coefficients(&self, _r: f64, sigma: f64) -> (f64, f64) {
        let inv = 1.0 / (1.0 + sigma * sigma);
        (-sigma * inv, (1.0 + sigma.abs()) * inv)
    }
    const FLUX_USES_R: bool = false;
    const CAN_CLOSE: bool = false;
    /// `q_eta = D [eta_x/(1+sigma²) − sigma sigma_x eta/(1+sigma²)²]`.
    #[inline]
    fn parabolic_flux(
        &self,
        d: f64,
        _r: f64,
        sigma: f64,
        sigma_s: f64,
        eta: f64,
        eta_s: f64,
    ) -> ParabolicFlux {
        let inv = 1.0 / (1.0 + sigma * sigma);
        let diffusion = d * inv;
        let drift = diffusion * inv * sigma * sigma_s;
        ParabolicFlux {
            flux: diffusion * eta_s - drift * eta,
            diffusion,
            drift,
        }
    }
    /// `h_t = kf eta`.
    #[inline]
    fn source(&self, _r: f64, eta: f64, kf: f64) -> f64 {
        kf * eta
    }

    /// `h_t = v sqrt(1 + h_x²)`.
    fn front_rate(&self, v: f64, _r: f64, r_s: f64) -> f64 {
        v * (1.0 + r_s * r_s).sqrt()
    }
    /// `γ_t·τ/g = v h_x / g`.
    fn tangential(&self, v: f64, _r: f64, r_s: f64) -> f64 {
        v * r_s / (1.0 + r_s * r_s).sqrt()
    }
    /// `g_x = h_x h_xx / g`.
    fn metric_derivative(&self, _r: f64, r_s: f64, r_ss: f64) -> f64 {
        r_s * r_ss / (1.0 + r_s * r_s).sqrt()
    }
    fn area_density(&self, r0: f64, r: f64) -> f64 {
        r - r0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed-form spectral radius is the largest |eigenvalue| of the flux Jacobian,
    /// and `flux_and_speed` agrees with `flux` and `spectral_radius`.
    #[test]
    fn spectral_radius_matches_numerical_jacobian() {
        let p = Cartesian { period: 1.0 };
        for &(sigma, eta) in &[(0.4, 0.02), (-2.0, 0.5), (0.0, 1.0)] {
            let h = 1e-7;
            let f = |s: f64, e: f64| p.flux(0.0, s, e, 1.0);
            let d =
                |a: (f64, f64), b: (f64, f64)| ((a.0 - b.0) / (2.0 * h), (a.1 - b.1) / (2.0 * h));
            let (a11, a21) = d(f(sigma + h, eta), f(sigma - h, eta));
            let (a12, a22) = d(f(sigma, eta + h), f(sigma, eta - h));
            let (tr, det) = (a11 + a22, a11 * a22 - a12 * a21);
            let disc = (tr * tr - 4.0 * det).sqrt();
            let lmax = ((tr + disc) / 2.0).abs().max(((tr - disc) / 2.0).abs());
            let exact = p.spectral_radius(0.0, sigma, eta, 1.0);
            assert!((lmax - exact).abs() < 1e-6 * exact, "{lmax} vs {exact}");
            let (fs, fe, a) = p.flux_and_speed(0.0, sigma, eta, 1.0);
            let (cf, ca) = p.eta_flux_coefficients(0.0, sigma);
            assert!(
                (cf * 0.7 * eta * eta - p.flux(0.0, sigma, eta, 0.7).1).abs()
                    <= 1e-14 * cf.abs().max(1.0)
            );
            assert!(
                (ca * 0.7 * eta.abs() - p.spectral_radius(0.0, sigma, eta, 0.7)).abs()
                    <= 1e-14 * exact.max(1.0)
            );
            let (gs, ge) = p.flux(0.0, sigma, eta, 1.0);
            assert!(
                (fs - gs).abs() < 1e-15 && (fe - ge).abs() < 1e-15 && (a - exact).abs() < 1e-15
            );
        }
    }
}
