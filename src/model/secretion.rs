//! Secretion laws `kf(kappa)`.

/// Curvature below which an interface counts as flat for the concave-only law, in units
/// of 1/(interface length). Round-off makes the curvature of a straight side ±1e-13
/// rather than 0; without this margin flat sides would switch secretion on and off at random.
pub const FLAT_CURVATURE: f64 = 1e-9;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SecretionLaw {
    /// `kf = kf0` everywhere.
    Constant,
    /// `kf = kf0` where `kappa < 0` (concave), else 0 (paper Eq. `kform2`).
    ConcaveOnly,
}

impl SecretionLaw {
    pub fn name(self) -> &'static str {
        match self {
            SecretionLaw::Constant => "constant",
            SecretionLaw::ConcaveOnly => "concave-only",
        }
    }

    pub fn needs_curvature(self) -> bool {
        matches!(self, SecretionLaw::ConcaveOnly)
    }

    /// `kf` at a point of curvature `kappa`; `flat` is the curvature treated as zero.
    #[inline]
    pub fn kf(self, kf0: f64, kappa: f64, flat: f64) -> f64 {
        match self {
            SecretionLaw::Constant => kf0,
            SecretionLaw::ConcaveOnly => {
                if kappa < -flat {
                    kf0
                } else {
                    0.0
                }
            }
        }
    }
}
