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

/// The smaller in magnitude of two second differences, chosen smoothly: van Albada's
/// average `a b (a + b)/(a² + b²)`, each weighted by the other's square, which is the
/// smaller one where they differ much (one-sided at a kink) and their common value
/// where they agree (second order where `u` is smooth). Kept where they differ in sign,
/// as at an inflection of `u` (minmod would drop the scheme to first order there).
///
/// Why not ENO's choice (the one of smaller magnitude): at an inflection the two differ
/// in sign with nearly equal magnitudes, and which one is taken flips with round-off,
/// a jump of the correction from `a` to `−a`. Measured on the cosine at D = 1e-5
/// (`tests/kinks.rs`): an initial amplitude changed by 1e-13 relative moved the front by
/// 6e-4 mm at 14 days on 2112 and 4224 cells with that choice, 2e-11 and 2e-9 with this
/// one, whose largest error against a 16896-cell reference is also 10–45 % smaller.
#[inline(always)]
fn smaller(a: f64, b: f64) -> f64 {
    let (a2, b2) = (a * a, b * b);
    let sum = a2 + b2;
    if sum == 0.0 {
        0.0
    } else {
        (b2 * a + a2 * b) / sum
    }
}

/// The slope `p*` at which the Godunov flux of `u_t = F(p)` (`F` even, convex, growing
/// with `|p|`) is evaluated, from the one-sided slopes `p_minus`, `p_plus` of `u`:
/// `F̂ = max(F(p−), F(p+))` where `p− ≤ p+` (a kink), the minimum of `F` over
/// `[p+, p−]` otherwise (a crest; `F(0)` when it contains 0). Returned as `|p*|`.
///
/// Written `max(|a|, |b|)`: the same number, to the bit, as `sqrt(max(a², b²))` (which
/// this function computed until 2026-12-22), without a square root per cell. In binary
/// floating point rounding to nearest, `sqrt(a ⊗ a) = |a|` wherever `a²` does not
/// underflow, and `a ⊗ a` grows strictly with `|a|` there (the test below checks the
/// result on 1.2e5 slopes from 1e-150 to 1e150). Face slopes are 0 or at least an ulp of `r` per
/// cell, far above the underflow at 1e-154; below it only `p*²` would differ, by less
/// than 1e-300, which the metric `√(1 + p²)` or `√(R² + p²)` does not see.
#[inline(always)]
pub fn godunov_slope(p_minus: f64, p_plus: f64) -> f64 {
    let a = p_minus.min(0.0);
    let b = p_plus.max(0.0);
    (-a).max(b)
}

/// Second-order ENO one-sided slopes of `u` at a cell, from the face differences
/// `d[k] = (u_k − u_{k−1})/Δs` of the faces `k = i − 1 ..= i + 2` around cell `i`
/// (`d[1]` its left face, `d[2]` its right face): each one-sided slope is corrected by the
/// smaller (in magnitude) of the two second differences on its side, so the stencil never reaches across
/// a kink.
#[inline(always)]
pub fn eno2_slopes(d: [f64; 4]) -> (f64, f64) {
    (
        d[1] + half_correction(d[0], d[1], d[2]),
        d[2] - half_correction(d[1], d[2], d[3]),
    )
}

/// Half the smaller second difference of three successive face slopes `d0, d1, d2`: the
/// correction [`eno2_slopes`] adds to the left one-sided slope of the cell right of face
/// 1 and takes from the right one-sided slope of the cell left of it, the same number for
/// both, so that a kernel may compute it once per face ([`half_corrections`]).
#[inline(always)]
pub fn half_correction(d0: f64, d1: f64, d2: f64) -> f64 {
    0.5 * smaller(d1 - d0, d2 - d1)
}

/// [`half_correction`] of every three successive face slopes: `out[j]` from
/// `d[j..=j + 2]`; cell `i` of face slopes `d[i..=i + 3]` then has the one-sided slopes
/// `d[i + 1] + out[i]` and `d[i + 2] − out[i + 1]`, its [`eno2_slopes`] to the bit.
pub fn half_corrections(d: &[f64], out: &mut [f64]) {
    let m = out.len();
    let (d0, d1, d2) = (&d[..m], &d[1..m + 1], &d[2..m + 2]);
    for (((h, &a), &b), &c) in out.iter_mut().zip(d0).zip(d1).zip(d2) {
        *h = half_correction(a, b, c);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `godunov_slope` is the square root of the larger square, bit for bit, from
    /// slopes of 1e-150 to 1e150 and their neighbours one ulp away.
    #[test]
    fn godunov_slope_is_the_root_of_the_larger_square() {
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        for e in (-498..498).step_by(5) {
            for _ in 0..200 {
                // A cheap generator (xorshift) for mantissas in [1, 2).
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                let m = 1.0 + (state >> 11) as f64 / (1u64 << 53) as f64;
                let x = m * 2f64.powi(e);
                for a in [x, x.next_down(), x.next_up()] {
                    for (pm, pp) in [(-a, 0.5 * a), (-0.5 * a, a), (-a, a)] {
                        let (l, r) = (pm.min(0.0), pp.max(0.0));
                        let root = (l * l).max(r * r).sqrt();
                        assert_eq!(
                            godunov_slope(pm, pp).to_bits(),
                            root.to_bits(),
                            "{pm:e} {pp:e}"
                        );
                    }
                }
            }
        }
    }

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

    /// A kernel's shared corrections give each cell its own slopes, bit for bit.
    #[test]
    fn shared_corrections_are_each_cells_eno2_slopes() {
        let d: Vec<f64> = (0..12)
            .map(|k| (0.7 * k as f64).sin() + 0.01 * k as f64)
            .collect();
        let mut h = vec![0.0; d.len() - 2];
        half_corrections(&d, &mut h);
        for i in 0..d.len() - 3 {
            let (minus, plus) = eno2_slopes([d[i], d[i + 1], d[i + 2], d[i + 3]]);
            assert_eq!(minus.to_bits(), (d[i + 1] + h[i]).to_bits());
            assert_eq!(plus.to_bits(), (d[i + 2] - h[i + 1]).to_bits());
        }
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

    /// At an inflection the two second differences differ in sign with nearly equal
    /// magnitudes: ENO's choice jumped from one to the other (a correction of `a` or
    /// `−a`) with the last bit; the smooth choice moves by about as much as its inputs.
    #[test]
    fn the_choice_is_continuous_where_the_differences_differ_in_sign() {
        let a = 3.0e-5;
        // The inputs differ by 2e-12 a; ENO's outputs by 2a.
        let (x, y) = (
            smaller(a, -a * (1.0 + 1e-12)),
            smaller(a, -a * (1.0 - 1e-12)),
        );
        assert!((x - y).abs() <= 2e-12 * a, "{x} {y}");
        // Far apart: the smaller one, to within its square over the other.
        let (small, large) = (1e-4, 0.5);
        assert!((smaller(small, large) - small).abs() <= small * small / large * 1.01);
        assert!((smaller(large, -small) + small).abs() <= small * small / large * 1.01);
        assert_eq!(smaller(0.0, 0.0), 0.0);
        assert_eq!(smaller(0.0, 2.0), 0.0);
    }
}
