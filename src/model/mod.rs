//! The physics of the paper, independent of any discretisation.
//!
//! Symbols (Alias & Buenzli 2017, Sect. 2 and appendix A):
//! - `s`: interface parameter (`x` for a trench, `θ` for a pore); `r(s)`: thickness
//!   function (`h` or `R`); `sigma = r_s`.
//! - `g = |γ_s|`: metric, so `dℓ = g ds`.
//! - `rho`: surface density of tissue-making cells; `eta = rho g`: density projected on
//!   `s`, the conserved quantity; `N = ∫ eta ds`.
//! - `kf`: secretory rate, `v = kf rho` the normal velocity; `kappa`: signed curvature,
//!   negative where the substrate is concave.
//! - `D`: diffusivity along the interface; `A`: depletion rate.

mod curvature;
mod parameterisation;
mod pore;
pub mod secretion;
mod trench;

pub use curvature::{
    menger, menger_curvature, menger_curvature_between, sensed_curvature, SensedScratch,
};
pub use parameterisation::Parameterisation;
pub use pore::Polar;
pub use secretion::{SecretionLaw, FLAT_CURVATURE};
pub use trench::Cartesian;

/// Cell physics of one run.
#[derive(Clone, Debug, PartialEq)]
pub struct Physics {
    /// `D` (mm²/day), diffusivity of cells along the interface.
    pub diffusivity: f64,
    /// `A` (1/day), rate at which cells leave the active pool.
    pub depletion_rate: f64,
    /// `kf⁰`, secretory rate (dimensionless in the paper's units, so `rho` reads in mm/day).
    pub kf0: f64,
    /// Initial uniform cell density `rho0` (mm/day with `kf0 = 1`).
    pub rho0: f64,
    pub secretion_law: SecretionLaw,
}

impl Default for Physics {
    fn default() -> Self {
        Physics {
            diffusivity: 0.0,
            depletion_rate: 0.0,
            kf0: 1.0,
            rho0: 0.016,
            secretion_law: SecretionLaw::Constant,
        }
    }
}
