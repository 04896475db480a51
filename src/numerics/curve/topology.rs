//! Where the front meets itself, and how it is cut there into loops.
//!
//! When two parts of the front meet (the void pinching into two, or a pocket sealing
//! off), the polygon crosses itself. At a crossing of edges `a → a+1` and `b → b+1` at
//! the point `p`, it is two loops, `a+1 … b, p` and `b+1 … a, p`, and the shoelace sum
//! splits exactly at `p`: their signed areas add up to the polygon's. A loop that runs
//! clockwise is ground that both fronts have covered (the lens between two fronts that
//! overlapped within a step, or a swallowtail): it is tissue, and the cells on it leave
//! the interface. Cutting until no loop crosses itself leaves the voids.
//!
//! Fronts that meet along a stretch (two flat sides of a neck, advancing towards each
//! other) touch there all at once, to round-off: after the first cut, edges closer than
//! a contact distance ([`CONTACT`] × the mean spacing) count as met too, and the slivers
//! between them (loops no wider on average than that distance) are tissue. Without this
//! the cut would leave a slit of zero width, whose two sides are antiparallel edges.

use super::{edge_lengths_into, merge, project_area, split, CurveState, Rates};

/// Fronts closer than this fraction of the mean spacing have met (see the module's
/// documentation): far below any distance the scheme resolves, far above round-off.
pub const CONTACT: f64 = 1e-6;

/// The fewest points a loop keeps after its points are shared out (a quadrilateral:
/// [`merge`] needs four distinct neighbours).
pub const MIN_LOOP_POINTS: usize = 4;

/// The first crossing of two edges that are not neighbours, as the pair of their start
/// indices `(a, b)`, `a < b` (the smallest `a`, then the smallest `b`). Edges are binned
/// on a grid of the longest edge's size, so only edges in the same bin are compared:
/// O(n log n) for the sort of the bins, with no allocation once `scratch` has grown.
pub fn crossing_pair(s: &CurveState) -> Option<(usize, usize)> {
    near_pair(s, 0.0, &mut Scratch::default())
}

/// Buffers of [`near_pair`], kept between calls: a hash table of bins, each bucket a
/// list threaded through `entries`.
#[derive(Clone, Debug, Default)]
pub struct Scratch {
    len: Vec<f64>,
    head: Vec<u32>,
    /// (edge, next entry of its bucket) for every bin an edge's box touches.
    entries: Vec<(u32, u32)>,
}

const END: u32 = u32::MAX;

/// [`crossing_pair`] of edges that cross or come closer than `within`.
pub fn near_pair(s: &CurveState, within: f64, scratch: &mut Scratch) -> Option<(usize, usize)> {
    let n = s.len();
    if n < 4 {
        return None;
    }
    edge_lengths_into(s, &mut scratch.len);
    let size = scratch.len.iter().copied().fold(0.0f64, f64::max) + within;
    if size.is_nan() || size <= 0.0 {
        return None;
    }
    let (x0, y0) = (
        s.x.iter().copied().fold(f64::INFINITY, f64::min) - within,
        s.y.iter().copied().fold(f64::INFINITY, f64::min) - within,
    );
    let bin = |x: f64, y: f64| (((x - x0) / size) as u32, ((y - y0) / size) as u32);
    let next = |i: usize| if i + 1 == n { 0 } else { i + 1 };
    // Edges in one bucket share a bin or collide in the table: either way they are
    // compared, which costs a test and changes no answer.
    let buckets = (4 * n).next_power_of_two();
    let mask = buckets - 1;
    let Scratch { head, entries, .. } = scratch;
    head.clear();
    head.resize(buckets, END);
    entries.clear();
    for i in 0..n {
        // An edge is no longer than a bin, so its box (grown by `within`) spans at most
        // two bins each way.
        let (ax, ay) = (s.x[i].min(s.x[next(i)]), s.y[i].min(s.y[next(i)]));
        let (bx, by) = (s.x[i].max(s.x[next(i)]), s.y[i].max(s.y[next(i)]));
        let (lo, hi) = (bin(ax, ay), bin(bx + within, by + within));
        for gx in lo.0..=hi.0 {
            for gy in lo.1..=hi.1 {
                let h =
                    (gx.wrapping_mul(0x9E37_79B1) ^ gy.wrapping_mul(0x85EB_CA77)) as usize & mask;
                entries.push((i as u32, head[h]));
                head[h] = (entries.len() - 1) as u32;
            }
        }
    }
    let point = |i: usize| [s.x[i], s.y[i]];
    let mut first: Option<(usize, usize)> = None;
    for &start in head.iter() {
        let mut e = start;
        while e != END {
            let (a, rest) = entries[e as usize];
            let mut f = rest;
            while f != END {
                let (b, after) = entries[f as usize];
                f = after;
                let (a, b) = (a as usize, b as usize);
                if a == b || next(a) == b || next(b) == a {
                    continue;
                }
                let (a0, a1, b0, b1) = (point(a), point(next(a)), point(b), point(next(b)));
                let meet = crate::geometry::outline::segments_meet(a0, a1, b0, b1)
                    || (within > 0.0 && closest(a0, a1, b0, b1).0 < within);
                if meet {
                    let pair = (a.min(b), a.max(b));
                    first = Some(first.map_or(pair, |f| f.min(pair)));
                }
            }
            e = rest;
        }
    }
    first
}

/// The distance between segments `a0 a1` and `b0 b1` that do not cross, and the
/// midpoint of their closest points.
fn closest(a0: [f64; 2], a1: [f64; 2], b0: [f64; 2], b1: [f64; 2]) -> (f64, [f64; 2]) {
    // The closest points of two segments that do not cross include an end of one.
    let foot = |p: [f64; 2], q0: [f64; 2], q1: [f64; 2]| {
        let f = crate::geometry::outline::nearest_on_segment(p, q0, q1);
        (
            (p[0] - f[0]).hypot(p[1] - f[1]),
            [0.5 * (p[0] + f[0]), 0.5 * (p[1] + f[1])],
        )
    };
    [
        foot(a0, b0, b1),
        foot(a1, b0, b1),
        foot(b0, a0, a1),
        foot(b1, a0, a1),
    ]
    .into_iter()
    .fold(
        (f64::INFINITY, a0),
        |best, c| if c.0 < best.0 { c } else { best },
    )
}

/// Where edges `a → a+1` and `b → b+1` of `s` meet (for collinear edges that overlap,
/// the middle of the overlap; for edges that only come close, midway between their
/// closest points).
pub fn meeting_point(s: &CurveState, a: usize, b: usize) -> [f64; 2] {
    let n = s.len();
    let p = |i: usize| [s.x[i % n], s.y[i % n]];
    let (p0, p1, q0, q1) = (p(a), p(a + 1), p(b), p(b + 1));
    if !crate::geometry::outline::segments_meet(p0, p1, q0, q1) {
        return closest(p0, p1, q0, q1).1;
    }
    let u = [p1[0] - p0[0], p1[1] - p0[1]];
    let v = [q1[0] - q0[0], q1[1] - q0[1]];
    let w = [q0[0] - p0[0], q0[1] - p0[1]];
    let den = u[0] * v[1] - u[1] * v[0];
    let scale = u[0].hypot(u[1]) * v[0].hypot(v[1]);
    if den.abs() > 1e-12 * scale {
        let t = ((w[0] * v[1] - w[1] * v[0]) / den).clamp(0.0, 1.0);
        return [p0[0] + t * u[0], p0[1] + t * u[1]];
    }
    // Collinear: the two middle ones of the four ends along the line.
    let mut ends = [p0, p1, q0, q1];
    let along = |q: &[f64; 2]| (q[0] - p0[0]) * u[0] + (q[1] - p0[1]) * u[1];
    ends.sort_by(|a, b| along(a).total_cmp(&along(b)));
    [
        0.5 * (ends[1][0] + ends[2][0]),
        0.5 * (ends[1][1] + ends[2][1]),
    ]
}

/// `s` cut at the crossing of its edges `a → a+1` and `b → b+1` (`a < b`, not
/// neighbours) at `p`: the loops `a+1 … b, p` and `b+1 … a, p`. The cells of the four
/// ends of the cut edges are shared among them and the two copies of `p` in proportion
/// to their dual lengths after the cut (one density over the six, which were one
/// neighbourhood before it); every other vertex keeps its own.
pub fn cut(s: &CurveState, a: usize, b: usize, p: [f64; 2]) -> [CurveState; 2] {
    let n = s.len();
    debug_assert!(
        a + 2 <= b && (b + 1) % n != a,
        "the edges are not neighbours"
    );
    let mut loops = [CurveState::default(), CurveState::default()];
    let take = |into: &mut CurveState, i: usize| {
        into.x.push(s.x[i]);
        into.y.push(s.y[i]);
        into.m.push(s.m[i]);
    };
    for i in a + 1..=b {
        take(&mut loops[0], i);
    }
    for i in (b + 1..n).chain(0..=a) {
        take(&mut loops[1], i);
    }
    for l in &mut loops {
        l.x.push(p[0]);
        l.y.push(p[1]);
        l.m.push(0.0);
    }
    // (loop, index) of a+1, b, p in the first; of b+1, a, p in the second.
    let (k0, k1) = (loops[0].len(), loops[1].len());
    let group = [
        (0, 0),
        (0, k0 - 2),
        (0, k0 - 1),
        (1, 0),
        (1, k1 - 2),
        (1, k1 - 1),
    ];
    let cells: f64 = [a, a + 1, b, (b + 1) % n].iter().map(|&i| s.m[i]).sum();
    let duals = [loops[0].dual_lengths(), loops[1].dual_lengths()];
    let h: Vec<f64> = group.iter().map(|&(l, i)| duals[l][i]).collect();
    let total: f64 = h.iter().sum();
    let mut given = 0.0;
    for (j, &(l, i)) in group.iter().enumerate() {
        // The last takes what is left, so that the six hold exactly the four's cells.
        let m = if j + 1 == group.len() {
            cells - given
        } else if total > 0.0 {
            cells * h[j] / total
        } else {
            cells / group.len() as f64
        };
        given += m;
        loops[l].m[i] = m;
    }
    loops
}

/// Where the front met itself, as one event: the cuts made within [`SAME_PINCH`]
/// mean spacings of one another (a neck zipped along its length is one pinch; four
/// pockets cut off at once are four).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pinch {
    /// The first cut.
    pub at: [f64; 2],
    /// Cells on the loops dropped at its cuts (clockwise, slivers, fewer than three
    /// points): they leave the interface.
    pub removed: f64,
    /// The signed area of those loops and of the slivers of void closed between fronts
    /// that touched: what the tissue area changes by at once.
    pub area: f64,
}

/// Cuts closer than this many mean spacings belong to one [`Pinch`].
pub const SAME_PINCH: f64 = 4.0;

/// What [`untangle`] made of a front that crossed itself.
#[derive(Clone, Debug, PartialEq)]
pub struct Untangled {
    /// The voids: loops that run counter-clockwise, wider than the contact distance,
    /// and that cross nothing.
    pub loops: Vec<CurveState>,
    /// Where it met itself, in the order found.
    pub pinches: Vec<Pinch>,
}

impl Untangled {
    /// Cells that left the interface.
    pub fn removed(&self) -> f64 {
        self.pinches.iter().map(|p| p.removed).sum()
    }
}

/// `s` cut at its crossings, then where its edges come within the contact distance,
/// until no loop crosses or touches itself; `None` if it crosses nothing.
pub fn untangle(s: &CurveState) -> Option<Untangled> {
    let mut scratch = Scratch::default();
    let (a, b) = near_pair(s, 0.0, &mut scratch)?;
    let at = meeting_point(s, a, b);
    let spacing = s.length() / s.len() as f64;
    let within = CONTACT * spacing;
    let mut pinches = vec![Pinch {
        at,
        removed: 0.0,
        area: 0.0,
    }];
    // Each cut's place, and the pinch it belongs to.
    let mut cuts: Vec<([f64; 2], usize)> = vec![(at, 0)];
    let mut todo: Vec<(CurveState, usize)> = cut(s, a, b, at).into_iter().map(|l| (l, 0)).collect();
    let mut loops = Vec::new();
    // Each cut leaves loops of fewer points than it took, so this ends.
    let mut rates = Rates::default();
    while let Some((mut l, pinch)) = todo.pop() {
        // The loop's area as cut: the loops' areas add up to the polygon's exactly.
        let area = l.area();
        drop_short(&mut l, within);
        if l.len() < 3 || l.area() <= within * l.length() {
            pinches[pinch].removed += l.cells();
            pinches[pinch].area += area;
            continue;
        }
        // Dropping a vertex moves the area by about `within` × an edge: given back.
        project_area(&mut l, area, &mut rates);
        match near_pair(&l, within, &mut scratch) {
            None => loops.push(l),
            Some((a, b)) => {
                let p = meeting_point(&l, a, b);
                let near = cuts
                    .iter()
                    .find(|(q, _)| (p[0] - q[0]).hypot(p[1] - q[1]) <= SAME_PINCH * spacing);
                let k = match near {
                    Some(&(_, k)) => k,
                    None => {
                        pinches.push(Pinch {
                            at: p,
                            removed: 0.0,
                            area: 0.0,
                        });
                        pinches.len() - 1
                    }
                };
                cuts.push((p, k));
                // Edges that only touch (within the contact distance) do not pass
                // through `p`: the sliver of void between them becomes tissue here.
                let pieces = cut(&l, a, b, p);
                pinches[k].area += l.area() - pieces.iter().map(CurveState::area).sum::<f64>();
                todo.extend(pieces.into_iter().map(|l| (l, k)));
            }
        }
    }
    // The first cut's first loop first (the stack gave them last).
    loops.reverse();
    Some(Untangled { loops, pinches })
}

/// Merge each vertex closer than `within` to its predecessor into it (a cut through or
/// beside a vertex makes an edge of about zero length), keeping the cells.
fn drop_short(s: &mut CurveState, within: f64) {
    let mut i = 0;
    while s.len() > 1 && i < s.len() {
        let j = if i + 1 == s.len() { 0 } else { i + 1 };
        if j != i && (s.x[j] - s.x[i]).hypot(s.y[j] - s.y[i]) <= within {
            s.m[i] += s.m[j];
            s.x.remove(j);
            s.y.remove(j);
            s.m.remove(j);
            if j < i {
                i -= 1;
            }
        } else {
            i += 1;
        }
    }
}

/// Share `total` points among the loops by their lengths (at least
/// [`MIN_LOOP_POINTS`] each), splitting the longest edges of a loop that has too few and
/// merging the shortest of one that has too many: cells kept to round-off. Left as they
/// are when there are too few points to go round.
pub fn share_points(loops: &mut [CurveState], total: usize) {
    let k = loops.len();
    if k == 0 || total < MIN_LOOP_POINTS * k {
        return;
    }
    let lengths: Vec<f64> = loops.iter().map(CurveState::length).collect();
    let targets = crate::geometry::outline::shares(&lengths, total - MIN_LOOP_POINTS * k);
    let mut len = Vec::new();
    let mut rates = Rates::default();
    for (l, extra) in loops.iter_mut().zip(targets) {
        let target = MIN_LOOP_POINTS + extra;
        // A split on an arc leaves the chord (see `split`): the area is given back.
        let area = l.area();
        while l.len() < target {
            edge_lengths_into(l, &mut len);
            let j = longest(&len);
            split(l, j, &len);
        }
        while l.len() > target {
            edge_lengths_into(l, &mut len);
            let j = shortest(&len);
            merge(l, j);
        }
        project_area(l, area, &mut rates);
    }
}

fn longest(len: &[f64]) -> usize {
    super::extreme(len, |a, b| a > b).0
}

fn shortest(len: &[f64]) -> usize {
    super::extreme(len, |a, b| a < b).0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn polygon(points: &[[f64; 2]], m: f64) -> CurveState {
        CurveState {
            x: points.iter().map(|p| p[0]).collect(),
            y: points.iter().map(|p| p[1]).collect(),
            m: vec![m; points.len()],
        }
    }

    /// A unit square and a half-unit one joined by a neck whose sides have crossed: a
    /// figure of eight cut into the two, the lens between the crossed sides dropped,
    /// no cell lost.
    #[test]
    fn a_crossed_neck_is_cut_into_two_voids_keeping_area_and_cells() {
        // Counter-clockwise about both squares; the neck's two sides cross at x = 1.
        let s = polygon(
            &[
                [0.0, 0.0],
                [0.5, 0.0],
                [1.0, 0.0],
                [1.2, 0.55],
                [1.5, 0.0],
                [2.0, 0.0],
                [2.0, 1.0],
                [1.5, 1.0],
                [1.2, 0.45],
                [1.0, 1.0],
                [0.5, 1.0],
                [0.0, 1.0],
            ],
            0.1,
        );
        let signed = s.area();
        let u = untangle(&s).expect("the neck's sides cross");
        let removed_area: f64 = signed - u.loops.iter().map(CurveState::area).sum::<f64>();
        let cells: f64 = u.loops.iter().map(CurveState::cells).sum::<f64>() + u.removed();
        assert!(
            (cells - s.cells()).abs() <= 1e-15 * s.cells(),
            "cells {cells}"
        );
        assert_eq!(u.loops.len(), 2, "{:?}", u.loops);
        // The lens between the crossed sides is the one clockwise loop.
        assert!(removed_area < 0.0 && removed_area > -0.2, "{removed_area}");
        assert!(u.removed() > 0.0);
        assert_eq!(u.pinches.len(), 1, "one neck, one pinch");
        assert!((u.pinches[0].area - removed_area).abs() < 1e-15);
        for l in &u.loops {
            assert!(crossing_pair(l).is_none());
            // The unit square and the half-unit one, each with its half of the neck.
            assert!(l.area() > 0.6, "{}", l.area());
        }
    }

    #[test]
    fn a_simple_polygon_is_left_alone() {
        let s = polygon(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]], 1.0);
        assert!(untangle(&s).is_none());
    }

    #[test]
    fn points_are_shared_by_length_keeping_cells_and_area() {
        let mut loops = vec![
            polygon(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]], 0.25),
            polygon(
                &[
                    [3.0, 0.0],
                    [3.5, 0.0],
                    [4.0, 0.0],
                    [4.0, 0.1],
                    [3.5, 0.1],
                    [3.0, 0.1],
                    [3.0, 0.05],
                ],
                0.1,
            ),
        ];
        let (cells, areas): (Vec<f64>, Vec<f64>) =
            loops.iter().map(|l| (l.cells(), l.area())).unzip();
        share_points(&mut loops, 30);
        assert_eq!(loops.iter().map(CurveState::len).sum::<usize>(), 30);
        assert!(loops[0].len() > loops[1].len());
        for (l, (c, a)) in loops.iter().zip(cells.iter().zip(&areas)) {
            assert!((l.cells() - c).abs() <= 1e-15 * c);
            assert!((l.area() - a).abs() <= 1e-12 * a, "{} {a}", l.area());
        }
    }
}
