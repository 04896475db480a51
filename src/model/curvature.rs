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

/// Scratch space of [`sensed_curvature`], kept between calls.
#[derive(Clone, Debug, Default)]
pub struct SensedScratch {
    /// Arc length at each point.
    arc: Vec<f64>,
    /// Prefix sums of the turning angle `α`, of `α S`, of the dual length `λ` and of `λ S`.
    a0: Vec<f64>,
    a1: Vec<f64>,
    l0: Vec<f64>,
    l1: Vec<f64>,
}

/// Curvature sensed over a length: at each of the points `first .. first + count` of the
/// polyline `(x, y)`, the turning of the polyline's tangent averaged with a triangular
/// weight `w(d) = max(0, 1 − |d|/half)` of the arc-length distance `d` (support
/// `2 half`), `κ_i = Σ_j w α_j / Σ_j w λ_j`, where `α_j` is the signed turning angle at
/// point `j` (a left turn negative, as [`menger`]) and `λ_j` half the two segments
/// beside it. A polyline's turning sits at its points, so this is the polyline's exact
/// turning per length under the weight: zero on a straight line, `α/λ` (≥ 1/R in
/// magnitude, → 1/R) at every point of a regular polygon inscribed in a circle, and at a
/// corner of angle `α` about `α/half` at the corner, spread over `2 half` whatever the
/// spacing of the points. The triangle is a box convolved with itself, so its Fourier
/// transform (a squared sinc) is positive: the sensed curvature damps every wavelength a
/// local curvature does (a box window alone would amplify some). `arc_cell[k]` is set to
/// the dual length of point `first + k`. The points must reach `half` in arc length
/// beyond both ends of the range (and one point more); returns false where they do not.
///
/// `lengths`, if given, is the length of the interface each point stands for (a cell's
/// `g Δs`, as the scheme measures it): the arc length between two points is then the
/// mean of theirs, and `λ_j` point j's own, rather than the chords of the polyline,
/// which cut a corner short by about a third of a cell and would shift every window
/// that reaches across it by as much.
#[allow(clippy::too_many_arguments)]
pub fn sensed_curvature(
    x: &[f64],
    y: &[f64],
    lengths: Option<&[f64]>,
    first: usize,
    half: f64,
    out: &mut [f64],
    arc_cell: &mut [f64],
    ws: &mut SensedScratch,
) -> bool {
    let m = x.len();
    let count = out.len();
    debug_assert!(first >= 1 && first + count < m && y.len() == m);
    ws.arc.resize(m, 0.0);
    for v in [&mut ws.a0, &mut ws.a1, &mut ws.l0, &mut ws.l1] {
        v.resize(m + 1, 0.0);
    }
    ws.arc[0] = 0.0;
    for j in 1..m {
        let step = match lengths {
            Some(g) => 0.5 * (g[j - 1] + g[j]),
            None => {
                let (dx, dy) = (x[j] - x[j - 1], y[j] - y[j - 1]);
                (dx * dx + dy * dy).sqrt()
            }
        };
        ws.arc[j] = ws.arc[j - 1] + step;
    }
    if ws.arc[first] - ws.arc[1] < half || ws.arc[m - 2] - ws.arc[first + count - 1] < half {
        return false;
    }
    // Prefix sums over the points 1 ..= m − 2 that have a turning angle: index j + 1
    // holds the sums over points 1 ..= j.
    ws.a0[1] = 0.0;
    ws.a1[1] = 0.0;
    ws.l0[1] = 0.0;
    ws.l1[1] = 0.0;
    for j in 1..m - 1 {
        let (ax, ay) = (x[j] - x[j - 1], y[j] - y[j - 1]);
        let (bx, by) = (x[j + 1] - x[j], y[j + 1] - y[j]);
        let alpha = -(ax * by - ay * bx).atan2(ax * bx + ay * by);
        let lambda = 0.5 * (ws.arc[j + 1] - ws.arc[j - 1]);
        let s = ws.arc[j];
        ws.a0[j + 1] = ws.a0[j] + alpha;
        ws.a1[j + 1] = ws.a1[j] + alpha * s;
        ws.l0[j + 1] = ws.l0[j] + lambda;
        ws.l1[j + 1] = ws.l1[j] + lambda * s;
    }
    // Sum over points lo ..= hi (1 ≤ lo ≤ hi + 1) of v_j and v_j S_j.
    let range =
        |p0: &[f64], p1: &[f64], lo: usize, hi: usize| (p0[hi + 1] - p0[lo], p1[hi + 1] - p1[lo]);
    let inv = 1.0 / half;
    // The window of point i is lo ..= hi: S_i − half < S_j < S_i + half.
    let (mut lo, mut hi) = (1usize, first);
    for (k, (o, a)) in out.iter_mut().zip(arc_cell.iter_mut()).enumerate() {
        let i = first + k;
        let si = ws.arc[i];
        while ws.arc[lo] <= si - half {
            lo += 1;
        }
        if hi < i {
            hi = i;
        }
        while hi + 1 < m - 1 && ws.arc[hi + 1] < si + half {
            hi += 1;
        }
        // Left of i (lo ..= i): w = 1 − (S_i − S_j)/half; right (i+1 ..= hi): 1 − (S_j − S_i)/half.
        let (la0, la1) = range(&ws.a0, &ws.a1, lo, i);
        let (ra0, ra1) = range(&ws.a0, &ws.a1, i + 1, hi);
        let (ll0, ll1) = range(&ws.l0, &ws.l1, lo, i);
        let (rl0, rl1) = range(&ws.l0, &ws.l1, i + 1, hi);
        let turning = (1.0 - si * inv) * la0 + la1 * inv + (1.0 + si * inv) * ra0 - ra1 * inv;
        let length = (1.0 - si * inv) * ll0 + ll1 * inv + (1.0 + si * inv) * rl0 - rl1 * inv;
        *o = turning / length;
        *a = 0.5 * (ws.arc[i + 1] - ws.arc[i - 1]);
    }
    true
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

    #[test]
    fn sensed_curvature_is_exact_on_lines_and_polygons_and_spreads_a_corner() {
        let mut ws = SensedScratch::default();
        // A regular 200-gon of radius 0.5, traversed counter-clockwise, three turns.
        let n = 200;
        let (x, y): (Vec<f64>, Vec<f64>) = (0..3 * n)
            .map(|i| {
                let t = TAU * i as f64 / n as f64;
                (0.5 * t.cos(), 0.5 * t.sin())
            })
            .unzip();
        let (mut k, mut a) = (vec![0.0; n], vec![0.0; n]);
        assert!(sensed_curvature(
            &x, &y, None, n, 0.3, &mut k, &mut a, &mut ws
        ));
        let exact = -(TAU / n as f64) / (2.0 * 0.5 * (std::f64::consts::PI / n as f64).sin());
        for v in &k {
            assert!((v - exact).abs() < 1e-12 * exact.abs(), "{v} vs {exact}");
        }
        // A straight line: zero.
        let x: Vec<f64> = (0..100).map(|i| 0.01 * i as f64).collect();
        let y: Vec<f64> = x.iter().map(|v| 0.3 * v + 1.0).collect();
        let (mut k, mut a) = (vec![0.0; 40], vec![0.0; 40]);
        assert!(sensed_curvature(
            &x, &y, None, 30, 0.2, &mut k, &mut a, &mut ws
        ));
        assert!(k.iter().all(|v| v.abs() < 1e-13));
        // A right-angle corner (left turn) at the middle point, spacing 0.01: the
        // turning π/2 spread over ±half, the largest value (π/2)/half at the corner.
        let mut pts: Vec<[f64; 2]> = (0..=100).map(|i| [0.01 * i as f64 - 1.0, 0.0]).collect();
        pts.extend((1..=100).map(|i| [0.0, 0.01 * i as f64]));
        let (x, y): (Vec<f64>, Vec<f64>) = pts.iter().map(|p| (p[0], p[1])).unzip();
        let (mut k, mut a) = (vec![0.0; 61], vec![0.0; 61]);
        assert!(sensed_curvature(
            &x, &y, None, 70, 0.2, &mut k, &mut a, &mut ws
        ));
        let peak = k.iter().cloned().fold(0.0f64, f64::min);
        assert!(
            (peak + std::f64::consts::FRAC_PI_2 / 0.2).abs() < 1e-9,
            "{peak}"
        );
        // Its integral over the arc length is the turning (each point carries its λ = 0.01).
        let total: f64 = k.iter().map(|v| v * 0.01).sum();
        assert!(
            (total + std::f64::consts::FRAC_PI_2).abs() < 1e-9,
            "{total}"
        );
        // Too short a polyline is refused.
        let (mut k, mut a) = (vec![0.0; 61], vec![0.0; 61]);
        assert!(!sensed_curvature(
            &x, &y, None, 70, 0.9, &mut k, &mut a, &mut ws
        ));
    }
}
