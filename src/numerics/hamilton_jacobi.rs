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
/// average `(a (b² + ε) + b (a² + ε))/(a² + b² + 2ε)`, each weighted by the other's square, which is the
/// smaller one where they differ much (one-sided at a kink) and their common value
/// where they agree (second order where `u` is smooth). Kept where they differ in sign,
/// as at an inflection of `u` (minmod would drop the scheme to first order there). With
/// `ε` (revision 3 of the front, [`INFLECTION_BOUND`]) each square is raised by `ε`:
/// where both are well below `√ε` the result is their mean, where one is far above `√ε`
/// (a kink) it is the smaller to within `ε`.
///
/// Why not ENO's choice (the one of smaller magnitude): at an inflection the two differ
/// in sign with nearly equal magnitudes, and which one is taken flips with round-off,
/// a jump of the correction from `a` to `−a`. Measured on the cosine at D = 1e-5
/// (`tests/kinks.rs`): an initial amplitude changed by 1e-13 relative moved the front by
/// 6e-4 mm at 14 days on 2112 and 4224 cells with that choice, 2e-11 and 2e-9 with this
/// one, whose largest error against a 16896-cell reference is also 10–45 % smaller.
#[inline(always)]
fn smaller(a: f64, b: f64, eps: f64) -> f64 {
    let (a2, b2) = (a * a + eps, b * b + eps);
    let sum = a2 + b2;
    if sum == 0.0 {
        0.0
    } else {
        (b2 * a + a2 * b) / sum
    }
}

/// Below this second derivative of `u` (1/mm on a trench's `h(x)`, mm per rad² in a
/// pore's `R(θ)`) ENO2's two second differences are averaged rather than chosen
/// between (revision 3 of the front): `ε = (INFLECTION_BOUND Δs)²` in [`smaller`].
///
/// Why: where `u` has an inflection the two second differences are both tiny and of
/// opposite sign, and van Albada's choice without `ε` swings from one stencil to the
/// other within a cell or two, steered by the thickness's own truncation errors: the cell
/// metric's error then changes by O(Δs) from cell to cell (on the initial cosine, its
/// largest cell-to-cell difference over Δs is 5.3e-2, 2.7e-2, 1.3e-2, 6.7e-3 on 44 to 352
/// cells per half sector, first order, against 3.3e-3 to 5.1e-5 for the central slope),
/// and the front's largest error on the cosine's flank before any kink forms (days 0–8,
/// D ≤ 1e-4) converged at order 1.1–1.5 from the inflection at s = π/6; with the mean
/// there it is second order (1.9–2.0). Near a kink the second differences are O(1), far
/// above `INFLECTION_BOUND Δs`, and the smaller is taken as before. The bound: 20 averaged
/// across the weak trough kink of the cosine at D = 1 (its trough gap 18–60× larger,
/// `tests/kinks.rs`) and lowered the largest error's order at D = 0.0075 to 1.45; 2 keeps
/// every test, and on the length sweep's grids (against 16896-cell references, largest
/// over the cells and 100 daily outputs) cuts the largest error 1.5–1.8× at D = 1e-5 on
/// 528–2112 cells (1056: 1.05e-3 → 6.5e-4 mm), 1.2–1.6× at D = 0.1 on 264–1056, and at
/// most 1.3× elsewhere (measured 2026-12-25 by a helper on a switch in the tool; the table
/// recomputed from its files).
pub const INFLECTION_BOUND: f64 = 2.0;

/// `ε` of [`smaller`] on a grid of spacing `1/inv_ds`.
#[inline]
pub fn eno_regularisation(inv_ds: f64) -> f64 {
    let bound = INFLECTION_BOUND / inv_ds;
    bound * bound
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
/// a kink ([`smaller`], regularised by `eps`).
#[inline(always)]
pub fn eno2_slopes(d: [f64; 4], eps: f64) -> (f64, f64) {
    (
        d[1] + half_correction(d[0], d[1], d[2], eps),
        d[2] - half_correction(d[1], d[2], d[3], eps),
    )
}

/// Half the smaller second difference of three successive face slopes `d0, d1, d2`: the
/// correction [`eno2_slopes`] adds to the left one-sided slope of the cell right of face
/// 1 and takes from the right one-sided slope of the cell left of it, the same number for
/// both, so that a kernel may compute it once per face ([`half_corrections`]).
#[inline(always)]
pub fn half_correction(d0: f64, d1: f64, d2: f64, eps: f64) -> f64 {
    0.5 * smaller(d1 - d0, d2 - d1, eps)
}

/// [`half_correction`] of every three successive face slopes: `out[j]` from
/// `d[j..=j + 2]`; cell `i` of face slopes `d[i..=i + 3]` then has the one-sided slopes
/// `d[i + 1] + out[i]` and `d[i + 2] − out[i + 1]`, its [`eno2_slopes`] to the bit.
pub fn half_corrections(d: &[f64], eps: f64, out: &mut [f64]) {
    let m = out.len();
    let (d0, d1, d2) = (&d[..m], &d[1..m + 1], &d[2..m + 2]);
    for (((h, &a), &b), &c) in out.iter_mut().zip(d0).zip(d1).zip(d2) {
        *h = half_correction(a, b, c, eps);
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
        let eps = 1e-4;
        half_corrections(&d, eps, &mut h);
        for i in 0..d.len() - 3 {
            let (minus, plus) = eno2_slopes([d[i], d[i + 1], d[i + 2], d[i + 3]], eps);
            assert_eq!(minus.to_bits(), (d[i + 1] + h[i]).to_bits());
            assert_eq!(plus.to_bits(), (d[i + 2] - h[i + 1]).to_bits());
        }
    }

    #[test]
    fn eno2_is_exact_on_a_parabola_and_one_sided_at_a_kink() {
        // u = s² at s = −2..2 (Δs = 1): face differences −3, −1, 1, 3 around cell 0.
        for eps in [0.0, 0.25] {
            let (m, p) = eno2_slopes([-3.0, -1.0, 1.0, 3.0], eps);
            assert_eq!((m, p), (0.0, 0.0));
        }
        // u = |s| with the kink at the cell: the one-sided slopes stay −1 and +1, and
        // within ε/4 of them where the kink's second difference (2) is far above √ε.
        let (m, p) = eno2_slopes([-1.0, -1.0, 1.0, 1.0], 0.0);
        assert_eq!((m, p), (-1.0, 1.0));
        let eps = 1e-4;
        let (m, p) = eno2_slopes([-1.0, -1.0, 1.0, 1.0], eps);
        assert!(
            (m + 1.0).abs() <= eps / 4.0 && (p - 1.0).abs() <= eps / 4.0,
            "{m} {p}"
        );
    }

    /// Below the bound, an inflection's two second differences of opposite sign are
    /// averaged (a correction of about 0 whichever is a little larger), not chosen
    /// between; above it, at a kink, the smaller is taken as without the bound.
    #[test]
    fn the_regularised_choice_averages_at_an_inflection_only() {
        let inv_ds = 100.0;
        let eps = eno_regularisation(inv_ds);
        // u'' of about ±0.5 (below the bound 2): second differences of ±5e-3 = u'' Δs.
        let (a, b) = (5.0e-3, -5.2e-3);
        assert!((smaller(a, b, eps) - 0.5 * (a + b)).abs() < 0.07 * a.abs());
        assert!((smaller(a, b, 0.0) - b).abs() > 0.4 * a.abs());
        // A kink beside a smooth side: 1 against 1e-3, the smaller to within ε (a
        // correction off by (2 Δs)² at most, second order).
        assert!((smaller(1.0, 1e-3, eps) - 1e-3).abs() <= 1.01 * eps);
        assert!((smaller(1.0, 1e-3, 0.0) - 1e-3).abs() <= 1e-6);
    }

    /// At an inflection the two second differences differ in sign with nearly equal
    /// magnitudes: ENO's choice jumped from one to the other (a correction of `a` or
    /// `−a`) with the last bit; the smooth choice moves by about as much as its inputs.
    #[test]
    fn the_choice_is_continuous_where_the_differences_differ_in_sign() {
        let a = 3.0e-5;
        // The inputs differ by 2e-12 a; ENO's outputs by 2a.
        let (x, y) = (
            smaller(a, -a * (1.0 + 1e-12), 0.0),
            smaller(a, -a * (1.0 - 1e-12), 0.0),
        );
        assert!((x - y).abs() <= 2e-12 * a, "{x} {y}");
        // Far apart: the smaller one, to within its square over the other.
        let (small, large) = (1e-4, 0.5);
        assert!((smaller(small, large, 0.0) - small).abs() <= small * small / large * 1.01);
        assert!((smaller(large, -small, 0.0) + small).abs() <= small * small / large * 1.01);
        assert_eq!(smaller(0.0, 0.0, 0.0), 0.0);
        assert_eq!(smaller(0.0, 2.0, 0.0), 0.0);
        assert_eq!(smaller(0.0, 0.0, 1e-4), 0.0);
    }
}
