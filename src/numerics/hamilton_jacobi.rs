//! Upwind pieces for the front as a Hamilton–Jacobi equation `u_t = F(u_s)` (Osher &
//! Shu 1991): `u = ±r` so that growth increases `u`, and `F(p) = |r_t|` at slope `p` is
//! even and convex in `p` (`v √(1 + p²)` on a trench, `v √(R² + p²)/R` in a pore).
//!
//! Where the front is concave towards the tissue, its characteristics collide and the
//! slope jumps (a kink). A scheme that updates `r` from a separately evolved, smeared slope
//! moves the kink's cells at the speed of the smeared slope, too slowly; the Godunov
//! Hamiltonian below takes the steeper one-sided slope there, which is the speed of the
//! envelope of the two sides' fronts (the viscosity solution), and the flat one at a crest.
//! [`super::kt_hj`] measures each cell's metric at that slope.

/// The smaller in magnitude: ENO's choice of stencil (unlike minmod it keeps a correction
/// where the two differ in sign, as at an inflection of `u`, where minmod would drop the
/// scheme to first order).
#[inline(always)]
fn smaller(a: f64, b: f64) -> f64 {
    if a.abs() < b.abs() {
        a
    } else {
        b
    }
}

/// The slope `p*` at which the Godunov flux of `u_t = F(p)` (`F` even, convex, growing
/// with `|p|`) is evaluated, from the one-sided slopes `p_minus`, `p_plus` of `u`:
/// `F̂ = max(F(p−), F(p+))` where `p− ≤ p+` (a kink), the minimum of `F` over
/// `[p+, p−]` otherwise (a crest; `F(0)` when it contains 0). Returned as `|p*|`.
#[inline(always)]
pub fn godunov_slope(p_minus: f64, p_plus: f64) -> f64 {
    let a = p_minus.min(0.0);
    let b = p_plus.max(0.0);
    (a * a).max(b * b).sqrt()
}

/// Second-order ENO one-sided slopes of `u` at a cell, from the face differences
/// `d[k] = (u_k − u_{k−1})/Δs` of the faces `k = i − 1 ..= i + 2` around cell `i`
/// (`d[1]` its left face, `d[2]` its right face): each one-sided slope is corrected by the
/// smaller (in magnitude) of the two second differences on its side, so the stencil never reaches across
/// a kink.
#[inline(always)]
pub fn eno2_slopes(d: [f64; 4]) -> (f64, f64) {
    let (c_left, c_mid, c_right) = (d[1] - d[0], d[2] - d[1], d[3] - d[2]);
    (
        d[1] + 0.5 * smaller(c_left, c_mid),
        d[2] - 0.5 * smaller(c_mid, c_right),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn godunov_takes_the_steeper_side_at_a_kink_and_flat_at_a_crest() {
        // A V (slope −2 then +1): the steeper side.
        assert_eq!(godunov_slope(-2.0, 1.0), 2.0);
        // A crest (slope +1 then −3): F(0).
        assert_eq!(godunov_slope(1.0, -3.0), 0.0);
        // Monotone: information comes from downwind of the characteristic.
        assert_eq!(godunov_slope(1.0, 2.0), 2.0);
        assert_eq!(godunov_slope(-2.0, -1.0), 2.0);
    }

    #[test]
    fn eno2_is_exact_on_a_parabola_and_one_sided_at_a_kink() {
        // u = s² at s = −2..2 (Δs = 1): face differences −3, −1, 1, 3 around cell 0.
        let (m, p) = eno2_slopes([-3.0, -1.0, 1.0, 3.0]);
        assert_eq!((m, p), (0.0, 0.0));
        // u = |s| with the kink at the cell: the one-sided slopes stay −1 and +1.
        let (m, p) = eno2_slopes([-1.0, -1.0, 1.0, 1.0]);
        assert_eq!((m, p), (-1.0, 1.0));
    }
}
