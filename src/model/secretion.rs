//! Secretion laws `kf(kappa)`.

/// Curvature below which an interface counts as flat for the concave-only law, in units
/// of 1/(interface length). Round-off makes the curvature of a straight side ±1e-13
/// rather than 0; without this margin flat sides would switch secretion on and off at random.
pub const FLAT_CURVATURE: f64 = 1e-9;

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SecretionLaw {
    /// `kf = kf0` everywhere.
    Constant,
    /// `kf = kf0` where `kappa < 0` (concave), else 0 (paper Eq. `kform2`). Not well
    /// posed on straight sides: `kf` jumps at `kappa = 0`, where a flat side sits.
    ConcaveOnly,
    /// `kf = kf0 S(−kappa/kappa0)`, `S` the smoothstep rising from 0 at
    /// `kappa ≥ kappa0` to 1 at `kappa ≤ −kappa0` (1/2 on a straight side): the
    /// concave-only law with its jump spread over a curvature scale `kappa0` (1/mm), so
    /// that `kf` is Lipschitz in `kappa` and the front's response to curvature is a
    /// forward diffusion (well posed) of coefficient at most `(3/4) kf0 eta / (kappa0 g³)`.
    ///
    /// `sensing_length` ℓ (mm): 0 for the curvature at a point (the three neighbouring
    /// cells, [`crate::model::menger`]), else the interface's turning averaged over a
    /// length ℓ ([`crate::model::sensed_curvature`], a triangular weight of support ℓ).
    /// At a point, a corner's curvature is its angle over Δs, so the cells beside it
    /// secrete at kf0 over one cell's width whatever the grid: an O(Δs) error that no
    /// grid removes fast. Sensed over ℓ, a corner is spread over ℓ and the law is a
    /// functional of the interface alone, which a grid can converge to.
    ConcaveSmooth { kappa0: f64, sensing_length: f64 },
}

crate::named! {
    /// The names of the secretion laws, without their parameters.
    pub enum LawName as "secretion law" {
        Constant = "constant",
        ConcaveOnly = "concave-only",
        ConcaveSmooth = "concave-smooth",
    }
}

impl SecretionLaw {
    pub fn kind(self) -> LawName {
        match self {
            SecretionLaw::Constant => LawName::Constant,
            SecretionLaw::ConcaveOnly => LawName::ConcaveOnly,
            SecretionLaw::ConcaveSmooth { .. } => LawName::ConcaveSmooth,
        }
    }

    pub fn name(self) -> &'static str {
        self.kind().name()
    }

    /// The length over which the law senses curvature (0: at a point).
    pub fn sensing_length(self) -> f64 {
        match self {
            SecretionLaw::ConcaveSmooth { sensing_length, .. } => sensing_length,
            _ => 0.0,
        }
    }

    pub fn needs_curvature(self) -> bool {
        !matches!(self, SecretionLaw::Constant)
    }

    /// Whether `kf` switches between 0 and `kf0` (so flicker is worth measuring).
    pub fn switches(self) -> bool {
        matches!(self, SecretionLaw::ConcaveOnly)
    }

    /// `|dkf/dkappa|` at `kappa`: with the metric, the coefficient of the curvature
    /// diffusion that the law adds to the front, which an explicit step must resolve.
    #[inline]
    pub fn kf_slope(self, kf0: f64, kappa: f64) -> f64 {
        match self {
            SecretionLaw::Constant | SecretionLaw::ConcaveOnly => 0.0,
            SecretionLaw::ConcaveSmooth { kappa0, .. } => {
                let s = smooth_argument(kappa, kappa0);
                // dS/ds = 6 s (1 − s), ds/dkappa = −1/(2 kappa0).
                kf0 * 6.0 * s * (1.0 - s) / (2.0 * kappa0)
            }
        }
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
            SecretionLaw::ConcaveSmooth { kappa0, .. } => {
                let s = smooth_argument(kappa, kappa0);
                kf0 * s * s * (3.0 - 2.0 * s)
            }
        }
    }
}

/// `s = (1 − kappa/kappa0)/2` clamped to [0, 1]: 0 at `kappa ≥ kappa0`, 1 at `kappa ≤ −kappa0`.
#[inline]
fn smooth_argument(kappa: f64, kappa0: f64) -> f64 {
    (0.5 * (1.0 - kappa / kappa0)).clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_smooth_law_rises_from_zero_to_kf0_across_its_scale() {
        let law = SecretionLaw::ConcaveSmooth {
            kappa0: 2.0,
            sensing_length: 0.0,
        };
        assert_eq!(law.kf(1.0, 2.0, 0.0), 0.0);
        assert_eq!(law.kf(1.0, 5.0, 0.0), 0.0);
        assert_eq!(law.kf(1.0, -2.0, 0.0), 1.0);
        assert_eq!(law.kf(1.0, 0.0, 0.0), 0.5);
        // Its slope matches a difference quotient and peaks at 3 kf0 / (4 kappa0).
        for kappa in [-1.5, -0.3, 0.0, 0.7] {
            let h = 1e-6;
            let dq = (law.kf(1.0, kappa - h, 0.0) - law.kf(1.0, kappa + h, 0.0)) / (2.0 * h);
            assert!((dq - law.kf_slope(1.0, kappa)).abs() < 1e-8, "{kappa}");
        }
        assert!((law.kf_slope(1.0, 0.0) - 3.0 / 8.0).abs() < 1e-15);
        assert_eq!(SecretionLaw::ConcaveOnly.kf_slope(1.0, 0.0), 0.0);
    }
}
