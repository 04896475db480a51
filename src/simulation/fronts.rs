//! The distance between two stored fronts of a tracked run (`curve`): what `scheme:
//! auto` measures between two solves of an outline, and what its tests measure against a
//! finer one.
//!
//! `curve`'s points do not correspond between two solves (different counts, edges merged
//! and split at different times, voids cut at different steps), so the fronts are
//! compared as curves: the Hausdorff distance between their polygons, each vertex's
//! distance to the other front's edges, the largest of both ways. A one-way distance
//! would not see a void that one front has and the other has not. A void that closed
//! (its `closed` event) counts as the point it closed at: at an output between two solves'
//! closing times the later one's small void is then as far from the earlier one's front
//! as it is wide, not as far as the nearest other void.

use super::diagnostics::NO_POINT;
use super::{RunRecord, Snapshot};
use crate::numerics::{FrontEvent, FrontEventKind};

/// The largest distance between the fronts of `a` and `b` over the outputs both reached
/// (the same times, in order; mm). Zero if they share none.
pub fn difference(a: &RunRecord, b: &RunRecord) -> f64 {
    a.snapshots
        .iter()
        .zip(&b.snapshots)
        .filter(|(x, y)| (x.t - y.t).abs() <= 1e-9 * x.t.abs().max(1.0))
        .map(|(x, y)| distance(&front(x, &a.events), &front(y, &b.events)))
        .fold(0.0, f64::max)
}

/// A front as closed polygons: one per void (a run of equal `component`, padding
/// skipped; the whole snapshot when it has no labels), and one point per void that closed
/// by the snapshot's time.
fn front(s: &Snapshot, events: &[FrontEvent]) -> Vec<Vec<[f64; 2]>> {
    let mut loops: Vec<Vec<[f64; 2]>> = Vec::new();
    let mut last = None;
    for (i, (&x, &y)) in s.x.iter().zip(&s.y).enumerate() {
        let c = s.component.get(i).copied().unwrap_or(0);
        if c == NO_POINT || !(x.is_finite() && y.is_finite()) {
            continue;
        }
        if last != Some(c) {
            loops.push(Vec::new());
            last = Some(c);
        }
        loops.last_mut().expect("pushed").push([x, y]);
    }
    loops.extend(
        events
            .iter()
            .filter(|e| e.kind == FrontEventKind::Closed && e.time <= s.t)
            .map(|e| vec![[e.x, e.y]]),
    );
    loops
}

/// Hausdorff distance between two fronts, over their vertices.
fn distance(a: &[Vec<[f64; 2]>], b: &[Vec<[f64; 2]>]) -> f64 {
    one_way(a, &Edges::new(b)).max(one_way(b, &Edges::new(a)))
}

/// The largest distance from a vertex of `a` to the edges of the other front.
fn one_way(a: &[Vec<[f64; 2]>], to: &Edges) -> f64 {
    a.iter()
        .flatten()
        .map(|&p| to.nearest(p))
        .fold(0.0, f64::max)
}

/// A front's edges binned on a square grid, so that a vertex's nearest edge is found
/// among a few bins (a front of N points against one of 2N costs O(N), not O(N²)).
struct Edges {
    edges: Vec<[[f64; 2]; 2]>,
    origin: [f64; 2],
    bin: f64,
    nx: usize,
    ny: usize,
    /// The edges of bin `k` are `members[start[k]..start[k + 1]]`.
    start: Vec<usize>,
    members: Vec<u32>,
}

impl Edges {
    fn new(front: &[Vec<[f64; 2]>]) -> Self {
        let edges: Vec<[[f64; 2]; 2]> = front
            .iter()
            .flat_map(|l| (0..l.len()).map(move |i| [l[i], l[(i + 1) % l.len()]]))
            .collect();
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        let mut length = 0.0;
        for [p, q] in &edges {
            for d in 0..2 {
                lo[d] = lo[d].min(p[d]).min(q[d]);
                hi[d] = hi[d].max(p[d]).max(q[d]);
            }
            length += (q[0] - p[0]).hypot(q[1] - p[1]);
        }
        let extent = (hi[0] - lo[0]).max(hi[1] - lo[1]);
        // A few edges per bin, and no more bins than edges: the front is a curve, so
        // most bins of a finer grid would be empty.
        let m = edges.len().max(1) as f64;
        let bin = (4.0 * length / m)
            .max(extent / m.sqrt())
            .max(f64::MIN_POSITIVE);
        let count = |d: usize| ((hi[d] - lo[d]) / bin).floor() as usize + 1;
        let (nx, ny) = if edges.is_empty() {
            (1, 1)
        } else {
            (count(0), count(1))
        };
        let mut e = Edges {
            edges,
            origin: lo,
            bin,
            nx,
            ny,
            start: vec![0; nx * ny + 1],
            members: Vec::new(),
        };
        // Each edge in every bin its bounding box touches: counted, then placed.
        let boxes: Vec<[usize; 4]> = e.edges.iter().map(|&[p, q]| e.bounds(p, q)).collect();
        for &[x0, x1, y0, y1] in &boxes {
            for j in y0..=y1 {
                for i in x0..=x1 {
                    e.start[j * nx + i + 1] += 1;
                }
            }
        }
        for k in 0..nx * ny {
            e.start[k + 1] += e.start[k];
        }
        let mut fill = e.start.clone();
        e.members = vec![0; e.start[nx * ny]];
        for (n, &[x0, x1, y0, y1]) in boxes.iter().enumerate() {
            for j in y0..=y1 {
                for i in x0..=x1 {
                    e.members[fill[j * nx + i]] = n as u32;
                    fill[j * nx + i] += 1;
                }
            }
        }
        e
    }

    /// The bin of a point, clamped to the grid.
    fn cell(&self, p: [f64; 2]) -> (usize, usize) {
        let at = |d: usize, n: usize| {
            (((p[d] - self.origin[d]) / self.bin).floor().max(0.0) as usize).min(n - 1)
        };
        (at(0, self.nx), at(1, self.ny))
    }

    /// `[x0, x1, y0, y1]`: the bins of an edge's bounding box.
    fn bounds(&self, p: [f64; 2], q: [f64; 2]) -> [usize; 4] {
        let (a, b) = (self.cell(p), self.cell(q));
        [a.0.min(b.0), a.0.max(b.0), a.1.min(b.1), a.1.max(b.1)]
    }

    /// Distance from `p` to the nearest edge (infinite for a front with none). Rings of
    /// bins about `p`'s are searched outwards until the nearest edge found is nearer than
    /// any edge of the next ring can be (`k` bins away after ring `k`).
    fn nearest(&self, p: [f64; 2]) -> f64 {
        let (ci, cj) = (self.cell(p).0 as i64, self.cell(p).1 as i64);
        let mut best = f64::INFINITY;
        for k in 0..=(self.nx.max(self.ny) as i64) {
            for j in cj - k..=cj + k {
                // The ring only: whole rows at its top and bottom, its two ends between.
                let step = if (j - cj).abs() == k {
                    1
                } else {
                    (2 * k).max(1)
                };
                for i in (ci - k..=ci + k).step_by(step as usize) {
                    if i < 0 || j < 0 || i >= self.nx as i64 || j >= self.ny as i64 {
                        continue;
                    }
                    let b = j as usize * self.nx + i as usize;
                    for &n in &self.members[self.start[b]..self.start[b + 1]] {
                        best = best.min(to_segment(p, self.edges[n as usize]));
                    }
                }
            }
            if best <= k as f64 * self.bin {
                break;
            }
        }
        best
    }
}

/// Distance from `p` to the segment `[a, b]` (a point when `a == b`).
fn to_segment(p: [f64; 2], [a, b]: [[f64; 2]; 2]) -> f64 {
    crate::geometry::outline::distance_to_segment(p, a, b)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn circle(n: usize, r: f64, c: [f64; 2]) -> Vec<[f64; 2]> {
        (0..n)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / n as f64;
                [c[0] + r * a.cos(), c[1] + r * a.sin()]
            })
            .collect()
    }

    /// Brute force over every edge, against which the binned search is checked.
    fn brute(a: &[Vec<[f64; 2]>], b: &[Vec<[f64; 2]>]) -> f64 {
        let way = |a: &[Vec<[f64; 2]>], b: &[Vec<[f64; 2]>]| {
            a.iter()
                .flatten()
                .map(|&p| {
                    b.iter()
                        .flat_map(|l| (0..l.len()).map(move |i| [l[i], l[(i + 1) % l.len()]]))
                        .map(|e| to_segment(p, e))
                        .fold(f64::INFINITY, f64::min)
                })
                .fold(0.0, f64::max)
        };
        way(a, b).max(way(b, a))
    }

    #[test]
    fn concentric_circles_are_their_radii_apart() {
        let a = vec![circle(256, 1.0, [0.0; 2])];
        let b = vec![circle(512, 1.01, [0.0; 2])];
        let d = distance(&a, &b);
        // The fine one's vertices midway between the coarse one's lie 0.01 plus the
        // coarse chords' sagitta, 1 − cos(π/256) = 7.5e-5, from the coarse front.
        let sagitta = 1.0 - (std::f64::consts::PI / 256.0).cos();
        assert!((d - 0.01 - sagitta).abs() < 1e-12, "{d}");
        assert_eq!(d, brute(&a, &b));
    }

    #[test]
    fn a_void_one_front_lacks_counts_both_ways() {
        let one = vec![circle(64, 1.0, [0.0; 2])];
        let two = vec![circle(64, 1.0, [0.0; 2]), circle(16, 0.1, [3.0, 0.0])];
        // From the small void's far vertex (3.1, 0) to the big circle's vertex (1, 0).
        let d = distance(&one, &two);
        assert!((d - 2.1).abs() < 1e-12, "{d}");
        assert_eq!(d, distance(&two, &one));
        assert_eq!(d, brute(&one, &two));
        // A closed void as the point it closed at, beside a small void there.
        let closed = vec![circle(64, 1.0, [0.0; 2]), vec![[3.0, 0.0]]];
        let d = distance(&closed, &two);
        assert!((d - 0.1).abs() < 1e-12, "{d}");
    }

    #[test]
    fn the_binned_search_finds_what_brute_force_does() {
        // A wavy outline against a shifted, coarser copy with a second void.
        let wavy = |n: usize, shift: f64| -> Vec<[f64; 2]> {
            (0..n)
                .map(|i| {
                    let a = std::f64::consts::TAU * i as f64 / n as f64;
                    let r = 1.0 + 0.3 * (7.0 * a).sin();
                    [shift + r * a.cos(), r * a.sin()]
                })
                .collect()
        };
        let a = vec![wavy(1000, 0.0)];
        let b = vec![wavy(333, 0.02), circle(40, 0.05, [0.2, 0.1])];
        assert_eq!(distance(&a, &b), brute(&a, &b));
    }
}
