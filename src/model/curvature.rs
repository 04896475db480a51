//! Signed curvature of a sampled interface.

/// Signed curvature at each point of a closed (or periodic) polyline, by the circle
/// through each point and its two neighbours (Menger curvature): exact for points on a
/// circle, exactly zero (to round-off) for collinear points, second order on smooth
/// curves sampled smoothly. Sign convention of the paper: traversing in the direction of
/// increasing `s`, a left turn (tissue concave, cells crowd) is negative.
///
/// `wrap(p, ±1)` gives the neighbour one period on (or back) from point `p` when the
/// polyline wraps from its last point to its first: a shift along x for a trench, the
/// identity for a whole pore, a rotation for one sector of a symmetric pore.
pub fn menger_curvature(
    x: &[f64],
    y: &[f64],
    wrap: impl Fn([f64; 2], f64) -> [f64; 2],
    out: &mut [f64],
) {
    let n = x.len();
    let before = wrap([x[n - 1], y[n - 1]], -1.0);
    let after = wrap([x[0], y[0]], 1.0);
    menger_curvature_between(x, y, before, after, out);
}

/// [`menger_curvature`] of an open polyline given the neighbours `before` its first
/// point and `after` its last (on a sector between mirror lines: their reflections).
pub fn menger_curvature_between(
    x: &[f64],
    y: &[f64],
    before: [f64; 2],
    after: [f64; 2],
    out: &mut [f64],
) {
    let n = x.len();
    debug_assert!(n >= 3 && y.len() == n && out.len() == n);
    let at = |i: isize| -> [f64; 2] {
        if i < 0 {
            before
        } else if i as usize >= n {
            after
        } else {
            [x[i as usize], y[i as usize]]
        }
    };
    for (i, k) in out.iter_mut().enumerate() {
        *k = menger(at(i as isize - 1), at(i as isize), at(i as isize + 1));
    }
}

/// Signed curvature of the circle through `p`, `q`, `r` (in that order), with the sign
/// above; zero for coincident points.
#[inline]
pub fn menger(p: [f64; 2], q: [f64; 2], r: [f64; 2]) -> f64 {
    let (ax, ay) = (q[0] - p[0], q[1] - p[1]);
    let (bx, by) = (r[0] - q[0], r[1] - q[1]);
    let (cx, cy) = (r[0] - p[0], r[1] - p[1]);
    let cross = ax * by - ay * bx;
    // Lengths of mm-sized segments: plain square roots, no need for hypot's range care.
    let denom = ((ax * ax + ay * ay) * (bx * bx + by * by) * (cx * cx + cy * cy))
        .sqrt()
        .max(f64::MIN_POSITIVE);
    -2.0 * cross / denom
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    #[test]
    fn circle_traversed_counter_clockwise_is_concave_minus_one_over_r() {
        let n = 37;
        let r = 2.5;
        let x: Vec<f64> = (0..n)
            .map(|i| r * (TAU * i as f64 / n as f64).cos())
            .collect();
        let y: Vec<f64> = (0..n)
            .map(|i| r * (TAU * i as f64 / n as f64).sin())
            .collect();
        let mut k = vec![0.0; n];
        menger_curvature(&x, &y, |p, _| p, &mut k);
        for v in k {
            assert!((v + 1.0 / r).abs() < 1e-13);
        }
    }

    #[test]
    fn straight_line_is_flat_and_valley_is_concave() {
        let x = [0.0, 1.0, 2.0, 3.0];
        let mut k = [0.0; 4];
        let shift = |p: [f64; 2], t: f64| [p[0] + 4.0 * t, p[1] + 2.0 * t];
        menger_curvature(&x, &[1.0, 1.5, 2.0, 2.5], shift, &mut k);
        assert!(k.iter().all(|v| v.abs() < 1e-15));
        // h = x^2-like valley around x = 1: concave for the tissue below it.
        let shift = |p: [f64; 2], t: f64| [p[0] + 4.0 * t, p[1]];
        menger_curvature(&x, &[1.0, 0.0, 1.0, 4.0], shift, &mut k);
        assert!(k[1] < 0.0);
    }
}
