//! Traced outlines: a pore's boundary as a closed polygon of points, as image tracing
//! gives it (in a manifest, or a file of `x y` lines), cleaned of what tracing leaves
//! behind and checked to be a simple closed curve.
//!
//! What is unambiguous is accepted: either orientation (kept counter-clockwise), a last
//! point that repeats the first, repeated consecutive points. What is not is refused:
//! fewer than three distinct points, a non-finite coordinate, no enclosed area, an
//! outline that crosses or touches itself (named by its first two meeting edges).

use super::pore::signed_area2;
use std::fmt;

/// The file a pore was traced from: its text, stored with each run, and a digest of its
/// bytes, which enters the run id (a changed file is a new run).
#[derive(Clone, Debug, PartialEq)]
pub struct TracedFile {
    pub text: String,
    pub digest: u64,
}

/// A simple closed polygon, counter-clockwise, with no repeated points.
#[derive(Clone, Debug, PartialEq)]
pub struct Outline {
    points: Vec<[f64; 2]>,
    /// For each kept point, its index among the points as given.
    given: Vec<usize>,
}

/// Why points are not an outline; indices are those of the points as given.
#[derive(Clone, Debug, PartialEq)]
pub enum OutlineError {
    TooFewPoints(usize),
    NonFinite(usize),
    NoArea,
    /// Edges `(a0 → a1)` and `(b0 → b1)` cross or touch.
    Crossing([usize; 2], [usize; 2]),
}

impl OutlineError {
    /// The message, naming points by `at` (e.g. "point 3", or "line 12" of a file).
    pub fn describe(&self, at: impl Fn(usize) -> String) -> String {
        match self {
            OutlineError::TooFewPoints(n) => {
                format!("an outline needs at least 3 distinct points, got {n}")
            }
            OutlineError::NonFinite(i) => format!("{} is not a finite number", at(*i)),
            OutlineError::NoArea => "the outline encloses no area: its points lie on a line".into(),
            OutlineError::Crossing(a, b) => format!(
                "the outline crosses itself: the edge from {} to {} meets the edge from {} to {}",
                at(a[0]),
                at(a[1]),
                at(b[0]),
                at(b[1])
            ),
        }
    }
}

impl fmt::Display for OutlineError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.describe(|i| format!("point {i}")))
    }
}

impl std::error::Error for OutlineError {}

impl Outline {
    pub fn new(given: &[[f64; 2]]) -> Result<Self, OutlineError> {
        if let Some(i) = given
            .iter()
            .position(|p| !p[0].is_finite() || !p[1].is_finite())
        {
            return Err(OutlineError::NonFinite(i));
        }
        let mut kept: Vec<usize> = Vec::with_capacity(given.len());
        for (i, p) in given.iter().enumerate() {
            if kept.last().map_or(true, |&j| given[j] != *p) {
                kept.push(i);
            }
        }
        // A traced outline closes by repeating its first point.
        while kept.len() > 1 && given[kept[0]] == given[kept[kept.len() - 1]] {
            kept.pop();
        }
        if kept.len() < 3 {
            return Err(OutlineError::TooFewPoints(kept.len()));
        }
        let mut points: Vec<[f64; 2]> = kept.iter().map(|&i| given[i]).collect();
        let size = extent(&points);
        let on_a_line = points
            .iter()
            .all(|&q| orient(points[0], points[1], q).abs() <= 1e-12 * size * size);
        if on_a_line {
            return Err(OutlineError::NoArea);
        }
        // Before the area: a figure-eight has none, and its crossing says why.
        if let Some((a, b)) = first_crossing(&points) {
            let edge = |k: usize| [kept[k], kept[(k + 1) % kept.len()]];
            return Err(OutlineError::Crossing(edge(a), edge(b)));
        }
        let area2 = signed_area2(&points);
        if area2.abs() <= 1e-12 * size * size {
            return Err(OutlineError::NoArea);
        }
        if area2 < 0.0 {
            points.reverse();
            kept.reverse();
        }
        Ok(Outline {
            points,
            given: kept,
        })
    }

    /// The points, counter-clockwise.
    pub fn points(&self) -> &[[f64; 2]] {
        &self.points
    }

    /// Each point's index among the points as given.
    pub fn given_indices(&self) -> &[usize] {
        &self.given
    }

    pub fn area(&self) -> f64 {
        0.5 * signed_area2(&self.points)
    }

    /// The centroid of the enclosed area.
    pub fn centroid(&self) -> [f64; 2] {
        let p = &self.points;
        let n = p.len();
        let (mut cx, mut cy, mut a2) = (0.0, 0.0, 0.0);
        for i in 0..n {
            let (a, b) = (p[i], p[(i + 1) % n]);
            let cross = a[0] * b[1] - b[0] * a[1];
            cx += (a[0] + b[0]) * cross;
            cy += (a[1] + b[1]) * cross;
            a2 += cross;
        }
        [cx / (3.0 * a2), cy / (3.0 * a2)]
    }

    pub fn perimeter(&self) -> f64 {
        let n = self.points.len();
        (0..n)
            .map(|k| {
                let (a, b) = (self.points[k], self.points[(k + 1) % n]);
                (b[0] - a[0]).hypot(b[1] - a[1])
            })
            .sum()
    }

    /// `n` points on the outline, counter-clockwise from its first point, keeping every
    /// point of the outline (its corners stay corners) and spacing the others evenly on
    /// each edge: edge `k` gets a share of the `n` points as near its share of the
    /// perimeter as whole numbers allow (largest remainders), and at least its start.
    /// `None` when `n` is below the outline's point count.
    pub fn resampled(&self, n: usize) -> Option<Vec<[f64; 2]>> {
        let k = self.points.len();
        if n < k {
            return None;
        }
        let p = &self.points;
        let len: Vec<f64> = (0..k)
            .map(|i| {
                let (a, b) = (p[i], p[(i + 1) % k]);
                (b[0] - a[0]).hypot(b[1] - a[1])
            })
            .collect();
        // Each edge keeps its first point; the n − k others go by length.
        let count = shares(&len, n - k);
        let mut out = Vec::with_capacity(n);
        for i in 0..k {
            let (a, b) = (p[i], p[(i + 1) % k]);
            let parts = count[i] + 1;
            for j in 0..parts {
                let f = j as f64 / parts as f64;
                out.push([a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])]);
            }
        }
        Some(out)
    }
}

/// `points` whole points shared among pieces of the given lengths as near their shares
/// of the total as whole numbers allow (largest remainders, ties to the earlier piece).
pub(crate) fn shares(lengths: &[f64], points: usize) -> Vec<usize> {
    let total: f64 = lengths.iter().sum();
    let want: Vec<f64> = lengths.iter().map(|l| points as f64 * l / total).collect();
    let mut count: Vec<usize> = want.iter().map(|w| w.floor() as usize).collect();
    let mut order: Vec<usize> = (0..lengths.len()).collect();
    order.sort_by(|&a, &b| {
        let (ra, rb) = (want[a] - want[a].floor(), want[b] - want[b].floor());
        rb.total_cmp(&ra).then(a.cmp(&b))
    });
    let missing = points - count.iter().sum::<usize>();
    for &i in order.iter().take(missing) {
        count[i] += 1;
    }
    count
}

fn extent(p: &[[f64; 2]]) -> f64 {
    let (lo, hi) = p.iter().fold(
        ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]),
        |(lo, hi), q| {
            (
                [lo[0].min(q[0]), lo[1].min(q[1])],
                [hi[0].max(q[0]), hi[1].max(q[1])],
            )
        },
    );
    (hi[0] - lo[0]).max(hi[1] - lo[1])
}

/// The first pair of edges (by index: edge k runs from point k to k + 1) that cross or
/// touch, other than neighbours meeting at their shared point. All pairs: real outlines
/// have tens to a few thousand points, and a missed crossing would make a run that means
/// nothing.
fn first_crossing(p: &[[f64; 2]]) -> Option<(usize, usize)> {
    let n = p.len();
    let edge = |k: usize| (p[k], p[(k + 1) % n]);
    for a in 0..n {
        for b in a + 1..n {
            let neighbours = b == a + 1 || (a == 0 && b == n - 1);
            let (a0, a1) = edge(a);
            let (b0, b1) = edge(b);
            let meet = if neighbours {
                // Neighbours share a point; they meet elsewhere only by doubling back
                // along each other.
                let (shared, x, y) = if b == a + 1 {
                    (a1, a0, b1)
                } else {
                    (a0, a1, b0)
                };
                orient(shared, x, y) == 0.0 && dot(x, shared, y) > 0.0
            } else {
                segments_meet(a0, a1, b0, b1)
            };
            if meet {
                return Some((a, b));
            }
        }
    }
    None
}

fn orient(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// (x − o)·(y − o): positive when x and y lie on the same side of o along a line.
fn dot(x: [f64; 2], o: [f64; 2], y: [f64; 2]) -> f64 {
    (x[0] - o[0]) * (y[0] - o[0]) + (x[1] - o[1]) * (y[1] - o[1])
}

/// The point of segment `[a, b]` nearest to `p` (`a` when the segment is a point).
pub fn nearest_on_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    point_on_segment(a, b, segment_parameter(p, a, b))
}

/// The point at parameter `t` of segment `[a, b]` (0 at `a`, 1 at `b`).
pub fn point_on_segment(a: [f64; 2], b: [f64; 2], t: f64) -> [f64; 2] {
    [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]
}

/// Where along segment `[a, b]` the point nearest `p` lies: 0 at `a`, 1 at `b`.
pub fn segment_parameter(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    if len2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    }
}

/// The distance from `p` to segment `[a, b]`.
pub fn distance_to_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let f = nearest_on_segment(p, a, b);
    (p[0] - f[0]).hypot(p[1] - f[1])
}

/// Whether closed segments a0a1 and b0b1 share a point.
pub(crate) fn segments_meet(a0: [f64; 2], a1: [f64; 2], b0: [f64; 2], b1: [f64; 2]) -> bool {
    let (d1, d2) = (orient(b0, b1, a0), orient(b0, b1, a1));
    let (d3, d4) = (orient(a0, a1, b0), orient(a0, a1, b1));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    let on = |p: [f64; 2], q0: [f64; 2], q1: [f64; 2], d: f64| {
        d == 0.0
            && p[0] >= q0[0].min(q1[0])
            && p[0] <= q0[0].max(q1[0])
            && p[1] >= q0[1].min(q1[1])
            && p[1] <= q0[1].max(q1[1])
    };
    on(a0, b0, b1, d1) || on(a1, b0, b1, d2) || on(b0, a0, a1, d3) || on(b1, a0, a1, d4)
}

/// A point of an outline file and the line (1-based) it is on.
pub type LinePoint = ([f64; 2], usize);

/// Points of an outline file: one `x y` pair per line, separated by whitespace or a
/// comma, `#` starting a comment, blank lines ignored; each multiplied by `scale`.
/// Returns the points with the line (1-based) each came from, or the line and what is
/// wrong with it.
pub fn parse_points(text: &str, scale: f64) -> Result<Vec<LinePoint>, (usize, String)> {
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let content = line.split('#').next().unwrap_or("").trim();
        if content.is_empty() {
            continue;
        }
        let fields: Vec<&str> = content
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|f| !f.is_empty())
            .collect();
        let numbers: Vec<f64> = fields.iter().filter_map(|f| f.parse().ok()).collect();
        if fields.len() != 2 || numbers.len() != 2 {
            return Err((
                i + 1,
                format!("expected two numbers `x y`, got \"{}\"", content),
            ));
        }
        out.push(([numbers[0] * scale, numbers[1] * scale], i + 1));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const SQUARE: [[f64; 2]; 4] = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];

    #[test]
    fn a_traced_outline_is_cleaned_and_made_counter_clockwise() {
        // Clockwise, the first point repeated at the end, one point doubled.
        let traced = [
            [0.0, 0.0],
            [0.0, 1.0],
            [0.0, 1.0],
            [1.0, 1.0],
            [1.0, 0.0],
            [0.0, 0.0],
        ];
        let o = Outline::new(&traced).expect("a square");
        assert_eq!(o.points().len(), 4);
        assert_eq!(o.area(), 1.0);
        assert_eq!(o.perimeter(), 4.0);
        let plain = Outline::new(&SQUARE).expect("a square");
        assert_eq!(plain.area(), 1.0);
        // The kept points map back to the points as given.
        for (p, &i) in o.points().iter().zip(o.given_indices()) {
            assert_eq!(*p, traced[i]);
        }
    }

    #[test]
    fn what_is_not_a_simple_closed_outline_is_refused() {
        let two = [[0.0, 0.0], [1.0, 0.0], [0.0, 0.0]];
        assert_eq!(Outline::new(&two), Err(OutlineError::TooFewPoints(2)));
        let line = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]];
        assert_eq!(Outline::new(&line), Err(OutlineError::NoArea));
        let nan = [[0.0, 0.0], [1.0, f64::NAN], [1.0, 1.0]];
        assert_eq!(Outline::new(&nan), Err(OutlineError::NonFinite(1)));
        // A bow tie: edge 0 (0 → 1) crosses edge 2 (2 → 3).
        let bowtie = [[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]];
        let e = Outline::new(&bowtie).expect_err("a bow tie");
        assert_eq!(e, OutlineError::Crossing([0, 1], [2, 3]));
        assert!(e.to_string().contains("from point 0 to point 1"), "{e}");
        // A vertex touching another edge counts as crossing.
        let touching = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [1.0, 0.0], [0.0, 2.0]];
        assert!(matches!(
            Outline::new(&touching),
            Err(OutlineError::Crossing(..))
        ));
        // Doubling back along the previous edge.
        let spike = [[0.0, 0.0], [2.0, 0.0], [1.0, 0.0], [1.0, 1.0]];
        assert!(matches!(
            Outline::new(&spike),
            Err(OutlineError::Crossing(..))
        ));
    }

    #[test]
    fn a_concave_outline_that_is_simple_is_accepted() {
        // A C shape: simple, not star-shaped about its centroid.
        let c = [
            [0.0, 0.0],
            [3.0, 0.0],
            [3.0, 1.0],
            [1.0, 1.0],
            [1.0, 2.0],
            [3.0, 2.0],
            [3.0, 3.0],
            [0.0, 3.0],
        ];
        let o = Outline::new(&c).expect("simple");
        assert_eq!(o.area(), 7.0);
    }

    #[test]
    fn outline_files_are_read_with_their_lines() {
        let text = "# traced\n1 2\n3,4\n\n 5\t6 # last\n";
        let pts = parse_points(text, 0.5).expect("three points");
        assert_eq!(pts, vec![([0.5, 1.0], 2), ([1.5, 2.0], 3), ([2.5, 3.0], 5)]);
        assert_eq!(
            parse_points("1 2\n3 x\n", 1.0),
            Err((2, "expected two numbers `x y`, got \"3 x\"".into()))
        );
        assert!(parse_points("1 2 3\n", 1.0).is_err());
    }
}
