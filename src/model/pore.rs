//! Polar parameterisation `γ(θ) = R(θ) (cos θ, sin θ)` (appendix `appx:polar`).
//!
//! The paper prints the curvature as `(R² − R R_θθ + 2R_θ²)/g³`, which is `+1/R` on a
//! circle; its own convention (`mcf-circle`, `kappa = −1/R` in a pore) needs the opposite
//! sign, and so do the density equation and the concave-only law. This module uses
//! `kappa = −(R² − R R_θθ + 2R_θ²)/g³`; the closed-form circle test confirms it.

use super::parameterisation::{ParabolicFlux, Parameterisation};
use std::f64::consts::TAU;

/// `period` is 2π for a whole pore, 2π/c for one of c sectors of a pore with c-fold
/// rotational symmetry (the formulas are local in θ; only the wrap knows the period).
#[derive(Clone, Copy, Debug)]
pub struct Polar {
    pub period: f64,
}

impl Polar {
    /// A whole pore.
    pub const WHOLE: Polar = Polar { period: TAU };
}

impl Parameterisation for Polar {
    fn period(&self) -> f64 {
        self.period
    }
    fn growth_sign(&self) -> f64 {
        -1.0
    }
    #[inline]
    fn metric_squared(&self, r: f64, sigma: f64) -> f64 {
        r * r + sigma * sigma
    }
    fn point(&self, s: f64, r: f64) -> [f64; 2] {
        [r * s.cos(), r * s.sin()]
    }
    fn wrap(&self, p: [f64; 2], turns: f64) -> [f64; 2] {
        if self.period == TAU {
            // A whole turn is the identity; rotating by 2π would only add round-off.
            return p;
        }
        let (sin, cos) = (turns * self.period).sin_cos();
        [p[0] * cos - p[1] * sin, p[0] * sin + p[1] * cos]
    }

    /// `sigma_t + [kf eta/R]_θ = 0`, `eta_t + [kf sigma eta²/(R(R²+sigma²))]_θ + … = 0`.
    #[inline]
    fn flux(&self, r: f64, sigma: f64, eta: f64, kf: f64) -> (f64, f64) {
        let a = kf * eta / r;
        (a, a * sigma * eta / (r * r + sigma * sigma))
    }
    /// Eigenvalues `kf eta (sigma ± R)/(R (R²+sigma²))` (R is carried by a source term,
    /// not a flux, so it adds a zero eigenvalue only).
    #[inline]
    fn spectral_radius(&self, r: f64, sigma: f64, eta: f64, kf: f64) -> f64 {
        kf * eta.abs() * (sigma.abs() + r.abs()) / (r.abs() * (r * r + sigma * sigma))
    }
    #[inline]
    fn flux_and_speed(&self, r: f64, sigma: f64, eta: f64, kf: f64) -> (f64, f64, f64) {
        let g2 = r * r + sigma * sigma;
        // One division, 1/(R g²), serves all three.
        let inv = 1.0 / (r * g2);
        let a = kf * eta;
        (
            a * g2 * inv,
            a * sigma * eta * inv,
            a.abs() * (sigma.abs() + r.abs()) * inv.abs(),
        )
    }
    #[inline]
    fn eta_flux_coefficients(&self, r: f64, sigma: f64) -> (f64, f64) {
        let inv = 1.0 / (r * (r * r + sigma * sigma));
        (sigma * inv, (sigma.abs() + r.abs()) * inv.abs())
    }
    const FLUX_USES_R: bool = true;
    const CAN_CLOSE: bool = true;
    /// `q_eta = D [eta_θ/(R²+sigma²) − sigma (R + sigma_θ) eta/(R²+sigma²)²]`.
    #[inline]
    fn parabolic_flux(
        &self,
        d: f64,
        r: f64,
        sigma: f64,
        sigma_s: f64,
        eta: f64,
        eta_s: f64,
    ) -> ParabolicFlux {
        let inv = 1.0 / (r * r + sigma * sigma);
        let diffusion = d * inv;
        let drift = diffusion * inv * sigma * (r + sigma_s);
        ParabolicFlux {
            flux: diffusion * eta_s - drift * eta,
            diffusion,
            drift,
        }
    }
    /// `R_t = −kf eta / R`.
    #[inline]
    fn source(&self, r: f64, eta: f64, kf: f64) -> f64 {
        -kf * eta / r
    }

    /// `R_t = −v sqrt(R² + R_θ²)/R`.
    fn front_rate(&self, v: f64, r: f64, r_s: f64) -> f64 {
        -v * (r * r + r_s * r_s).sqrt() / r
    }
    /// `γ_t·τ/g = −v R_θ/(R g)`.
    fn tangential(&self, v: f64, r: f64, r_s: f64) -> f64 {
        -v * r_s / (r * (r * r + r_s * r_s).sqrt())
    }
    /// `g_θ = R_θ (R + R_θθ)/g`.
    fn metric_derivative(&self, r: f64, r_s: f64, r_ss: f64) -> f64 {
        r_s * (r + r_ss) / (r * r + r_s * r_s).sqrt()
    }
    fn area_density(&self, r0: f64, r: f64) -> f64 {
        0.5 * (r0 * r0 - r * r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Wrapping by a period is the point one period on: a rotation for a sector, the
    /// identity (exactly) for a whole pore.
    #[test]
    fn wrap_is_the_point_one_period_on() {
        let sector = Polar { period: TAU / 6.0 };
        for (s, r) in [(0.1, 1.2), (0.9, 0.4)] {
            for turns in [-1.0, 1.0] {
                let w = sector.wrap(sector.point(s, r), turns);
                let q = sector.point(s + turns * sector.period, r);
                assert!((w[0] - q[0]).abs() < 1e-15 && (w[1] - q[1]).abs() < 1e-15);
            }
            let p = Polar::WHOLE.point(s, r);
            assert_eq!(Polar::WHOLE.wrap(p, 1.0), p);
        }
    }

    /// The closed-form spectral radius is the largest |eigenvalue| of the flux Jacobian,
    /// checked against a finite-difference Jacobian.
    #[test]
    fn spectral_radius_matches_numerical_jacobian() {
        for &(p, r, sigma, eta) in &[
            (Polar::WHOLE, 1.3, 0.4, 0.02),
            (Polar::WHOLE, 0.7, -2.0, 0.5),
        ] {
            let h = 1e-7;
            let f = |s: f64, e: f64| p.flux(r, s, e, 1.0);
            let (a11, a21) = {
                let (f1, f2) = f(sigma + h, eta);
                let (g1, g2) = f(sigma - h, eta);
                ((f1 - g1) / (2.0 * h), (f2 - g2) / (2.0 * h))
            };
            let (a12, a22) = {
                let (f1, f2) = f(sigma, eta + h);
                let (g1, g2) = f(sigma, eta - h);
                ((f1 - g1) / (2.0 * h), (f2 - g2) / (2.0 * h))
            };
            let tr = a11 + a22;
            let det = a11 * a22 - a12 * a21;
            let disc = (tr * tr - 4.0 * det).sqrt();
            let lmax = ((tr + disc) / 2.0).abs().max(((tr - disc) / 2.0).abs());
            let exact = p.spectral_radius(r, sigma, eta, 1.0);
            assert!((lmax - exact).abs() < 1e-6 * exact, "{lmax} vs {exact}");
            let (fs, fe, a) = p.flux_and_speed(r, sigma, eta, 1.0);
            let (cf, ca) = p.eta_flux_coefficients(r, sigma);
            assert!(
                (cf * 0.7 * eta * eta - p.flux(r, sigma, eta, 0.7).1).abs()
                    <= 1e-14 * cf.abs().max(1.0)
            );
            assert!(
                (ca * 0.7 * eta.abs() - p.spectral_radius(r, sigma, eta, 0.7)).abs()
                    <= 1e-14 * exact.max(1.0)
            );
            let (gs, ge) = p.flux(r, sigma, eta, 1.0);
            assert!(
                (fs - gs).abs() < 1e-14 * gs.abs()
                    && (fe - ge).abs() < 1e-14 * ge.abs()
                    && (a - exact).abs() < 1e-14 * exact
            );
        }
    }
}
