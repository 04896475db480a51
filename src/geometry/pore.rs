//! Pore substrates: star-shaped closed curves `R(θ)` about a centre.
//!
//! Every pore is a chain of straight segments and circular arcs, ordered
//! counter-clockwise about the centre, so `R(θ)` is exact (a ray intersection) and
//! polygon corners are true corners.

use super::{Kind, Shape, Symmetry};
use std::f64::consts::{PI, TAU};

#[derive(Clone, Debug, PartialEq)]
enum Piece {
    /// Straight edge from `a` to `b` (relative to the centre).
    Segment { a: [f64; 2], b: [f64; 2] },
    /// Arc of the circle of centre `c` (relative to the pore centre) and radius `radius`.
    Arc { c: [f64; 2], radius: f64 },
}

impl Piece {
    /// Distance from the centre to this piece along the ray at angle `theta`.
    fn r(&self, theta: f64) -> f64 {
        let u = [theta.cos(), theta.sin()];
        match self {
            Piece::Segment { a, b } => {
                // Ray t·u meets the line a + λ(b − a): t = cross(a, b − a) / cross(u, b − a).
                let e = [b[0] - a[0], b[1] - a[1]];
                (a[0] * e[1] - a[1] * e[0]) / (u[0] * e[1] - u[1] * e[0])
            }
            Piece::Arc { c, radius } => {
                let p = c[0] * u[0] + c[1] * u[1];
                let q = c[0] * c[0] + c[1] * c[1] - radius * radius;
                p + (p * p - q).max(0.0).sqrt()
            }
        }
    }
}

/// Why a vertex list is not a pore this tool can parameterise by `R(θ)`.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StarShapeError {
    #[error("a polygon needs at least 3 vertices, got {0}")]
    TooFewVertices(usize),
    #[error("vertex {0} is not a finite number")]
    NonFinite(usize),
    #[error("the polygon has zero signed area: degenerate, or a self-intersecting figure-eight")]
    Degenerate,
    #[error("the edges wind {0:.3} times around the centre: the vertex list intersects itself")]
    SelfIntersecting(f64),
    #[error("edge {0} is not visible from the centre: the polygon is not star-shaped about ({1:.6}, {2:.6}), so r = R(θ) cannot describe it")]
    NotStarShaped(usize, f64, f64),
}

/// A star-shaped pore: pieces in counter-clockwise order with the angle each one starts at.
#[derive(Clone, Debug, PartialEq)]
pub struct PoreShape {
    centre: [f64; 2],
    /// Start angle of each piece, increasing, all within one turn of `starts[0]`.
    starts: Vec<f64>,
    pieces: Vec<Piece>,
    /// Vertices of the shape (absolute coordinates), for reporting.
    pub corners: Vec<[f64; 2]>,
    /// Rotational symmetry about the centre, where the constructor knows it.
    symmetry: Symmetry,
    /// Angle of one mirror line through the centre, where the constructor knows one.
    mirror: Option<f64>,
    /// The outline file it was traced from, if any.
    pub traced: Option<std::sync::Arc<super::outline::TracedFile>>,
}

impl PoreShape {
    /// Circle of radius `radius` centred at the origin.
    pub fn circle(radius: f64) -> Self {
        PoreShape {
            centre: [0.0, 0.0],
            starts: vec![0.0],
            pieces: vec![Piece::Arc {
                c: [0.0, 0.0],
                radius,
            }],
            corners: vec![],
            symmetry: Symmetry::Any,
            mirror: Some(0.0),
            traced: None,
        }
    }

    /// Half disk of radius `radius`, flat side down, parameterised about its centroid
    /// (which is placed at the origin): the diameter lies at `y = −4r/(3π)`.
    pub fn semicircle(radius: f64) -> Self {
        let yc = 4.0 * radius / (3.0 * PI);
        let left = [-radius, -yc];
        let right = [radius, -yc];
        let a0 = left[1].atan2(left[0]);
        let a1 = right[1].atan2(right[0]);
        PoreShape {
            centre: [0.0, 0.0],
            starts: vec![a0, a1],
            pieces: vec![
                Piece::Segment { a: left, b: right },
                Piece::Arc {
                    c: [0.0, -yc],
                    radius,
                },
            ],
            corners: vec![left, right],
            symmetry: Symmetry::Order(1),
            // The vertical through the centroid.
            mirror: Some(PI / 2.0),
            traced: None,
        }
    }

    /// Regular polygon with `sides` sides of length `side`, centred at the origin, with
    /// its bottom side horizontal, then turned by `rotation` radians counter-clockwise.
    pub fn regular_polygon(sides: usize, side: f64, rotation: f64) -> Self {
        let n = sides as f64;
        let circumradius = side / (2.0 * (PI / n).sin());
        let start = -PI / 2.0 - PI / n + rotation;
        let vertices: Vec<[f64; 2]> = (0..sides)
            .map(|k| {
                let a = start + TAU * k as f64 / n;
                [circumradius * a.cos(), circumradius * a.sin()]
            })
            .collect();
        let mut shape =
            Self::polygon_about(&vertices, [0.0, 0.0]).expect("a regular polygon is star-shaped");
        shape.symmetry = Symmetry::Order(sides);
        // The ray through the first vertex (the others follow every π / sides).
        shape.mirror = Some(start);
        shape
    }

    /// Plus-shaped pore centred at the origin: two perpendicular rectangular arms of
    /// width `width`, each reaching `arm_length` from the centre (total span `2 arm_length`).
    /// Arms shorter than half their width, or so short that an edge is degenerate, are
    /// refused.
    pub fn cross(arm_length: f64, width: f64) -> Result<Self, StarShapeError> {
        let (a, w) = (arm_length, width / 2.0);
        let vertices = [
            [a, -w],
            [a, w],
            [w, w],
            [w, a],
            [-w, a],
            [-w, w],
            [-a, w],
            [-a, -w],
            [-w, -w],
            [-w, -a],
            [w, -a],
            [w, -w],
        ];
        let mut shape = Self::polygon_about(&vertices, [0.0, 0.0])?;
        shape.symmetry = Symmetry::Order(4);
        // The x axis, along an arm.
        shape.mirror = Some(0.0);
        Ok(shape)
    }

    /// Any polygon that is star-shaped about `centre` (default: its area centroid).
    /// Vertices may be given clockwise or counter-clockwise, and closed as traced outlines
    /// are, by repeating the first as the last.
    pub fn star_polygon(
        vertices: &[[f64; 2]],
        centre: Option<[f64; 2]>,
    ) -> Result<Self, StarShapeError> {
        let vertices = match vertices {
            [first, inner @ .., last] if inner.len() >= 2 && first == last => {
                &vertices[..vertices.len() - 1]
            }
            _ => vertices,
        };
        if vertices.len() < 3 {
            return Err(StarShapeError::TooFewVertices(vertices.len()));
        }
        if let Some(i) = vertices
            .iter()
            .position(|v| !v[0].is_finite() || !v[1].is_finite())
        {
            return Err(StarShapeError::NonFinite(i));
        }
        let area2 = signed_area2(vertices);
        let scale = vertices
            .iter()
            .flat_map(|v| [v[0].abs(), v[1].abs()])
            .fold(0.0, f64::max);
        if area2.abs() <= 1e-12 * scale * scale {
            return Err(StarShapeError::Degenerate);
        }
        let mut v = vertices.to_vec();
        if area2 < 0.0 {
            v.reverse();
        }
        let centre = centre.unwrap_or_else(|| centroid(&v));
        Self::polygon_about(&v, centre)
    }

    fn polygon_about(vertices: &[[f64; 2]], centre: [f64; 2]) -> Result<Self, StarShapeError> {
        let rel: Vec<[f64; 2]> = vertices
            .iter()
            .map(|v| [v[0] - centre[0], v[1] - centre[1]])
            .collect();
        let n = rel.len();
        let scale = rel.iter().map(|v| v[0].hypot(v[1])).fold(0.0, f64::max);
        let mut winding = 0.0;
        for k in 0..n {
            let (a, b) = (rel[k], rel[(k + 1) % n]);
            // Each edge must be seen from the centre turning counter-clockwise, at a
            // positive distance: otherwise some ray meets the boundary twice or tangentially.
            let cross = a[0] * b[1] - a[1] * b[0];
            let len = (b[0] - a[0]).hypot(b[1] - a[1]);
            if cross <= 1e-12 * scale * len.max(f64::MIN_POSITIVE) {
                return Err(StarShapeError::NotStarShaped(k, centre[0], centre[1]));
            }
            winding += cross.atan2(a[0] * b[0] + a[1] * b[1]);
        }
        let turns = winding / TAU;
        if (turns - 1.0).abs() > 1e-9 {
            return Err(StarShapeError::SelfIntersecting(turns));
        }
        let a0 = rel[0][1].atan2(rel[0][0]);
        let mut starts = Vec::with_capacity(n);
        let mut pieces = Vec::with_capacity(n);
        let mut angle = a0;
        for k in 0..n {
            let (a, b) = (rel[k], rel[(k + 1) % n]);
            starts.push(angle);
            angle += (a[0] * b[1] - a[1] * b[0]).atan2(a[0] * b[0] + a[1] * b[1]);
            pieces.push(Piece::Segment { a, b });
        }
        Ok(PoreShape {
            centre,
            starts,
            pieces,
            corners: vertices.to_vec(),
            symmetry: Symmetry::Order(1),
            mirror: None,
            traced: None,
        })
    }

    /// Perimeter of the initial shape.
    pub fn perimeter(&self) -> f64 {
        match self.pieces.as_slice() {
            [Piece::Arc { radius, .. }] => TAU * radius,
            _ => {
                let n = self.pieces.len();
                (0..n)
                    .map(|k| {
                        let end = if k + 1 < n {
                            self.starts[k + 1]
                        } else {
                            self.starts[0] + TAU
                        };
                        match &self.pieces[k] {
                            Piece::Segment { a, b } => (b[0] - a[0]).hypot(b[1] - a[1]),
                            Piece::Arc { c, radius } => {
                                let p0 = polar(self.pieces[k].r(self.starts[k]), self.starts[k]);
                                let p1 = polar(self.pieces[k].r(end), end);
                                let a0 = (p0[1] - c[1]).atan2(p0[0] - c[0]);
                                let a1 = (p1[1] - c[1]).atan2(p1[0] - c[0]);
                                radius * (a1 - a0).rem_euclid(TAU)
                            }
                        }
                    })
                    .sum()
            }
        }
    }

    /// `n` points on the boundary (absolute coordinates, counter-clockwise), every corner
    /// among them and the rest spaced evenly along each piece's length (a chord or an
    /// arc), each piece getting a share of the points as near its share of the perimeter
    /// as whole numbers allow: the starting polygon of `scheme: curve`. `None` when `n` is
    /// below the piece count.
    pub fn boundary(&self, n: usize) -> Option<Vec<[f64; 2]>> {
        let k = self.pieces.len();
        if n < k.max(3) {
            return None;
        }
        let end = |j: usize| {
            if j + 1 < k {
                self.starts[j + 1]
            } else {
                self.starts[0] + TAU
            }
        };
        // Each piece from its start point to its end point: chord or arc (about its own
        // centre, counter-clockwise like the boundary).
        let ends: Vec<([f64; 2], [f64; 2])> = (0..k)
            .map(|j| {
                let piece = &self.pieces[j];
                (
                    polar(piece.r(self.starts[j]), self.starts[j]),
                    polar(piece.r(end(j)), end(j)),
                )
            })
            .collect();
        let sweep = |j: usize| -> (f64, f64) {
            let Piece::Arc { c, .. } = &self.pieces[j] else {
                return (0.0, 0.0);
            };
            let (p0, p1) = ends[j];
            let a0 = (p0[1] - c[1]).atan2(p0[0] - c[0]);
            let a1 = (p1[1] - c[1]).atan2(p1[0] - c[0]);
            let turn = (a1 - a0).rem_euclid(TAU);
            (a0, if k == 1 || turn == 0.0 { TAU } else { turn })
        };
        let length: Vec<f64> = (0..k)
            .map(|j| match &self.pieces[j] {
                Piece::Segment { a, b } => (b[0] - a[0]).hypot(b[1] - a[1]),
                Piece::Arc { radius, .. } => radius * sweep(j).1,
            })
            .collect();
        let count = super::outline::shares(&length, n - k);
        let [cx, cy] = self.centre;
        let mut out = Vec::with_capacity(n);
        for j in 0..k {
            let parts = count[j] + 1;
            for i in 0..parts {
                let f = i as f64 / parts as f64;
                let q = match &self.pieces[j] {
                    Piece::Segment { .. } => {
                        let (p0, p1) = ends[j];
                        [p0[0] + f * (p1[0] - p0[0]), p0[1] + f * (p1[1] - p0[1])]
                    }
                    Piece::Arc { c, radius } => {
                        let (a0, turn) = sweep(j);
                        let a = a0 + f * turn;
                        [c[0] + radius * a.cos(), c[1] + radius * a.sin()]
                    }
                };
                out.push([q[0] + cx, q[1] + cy]);
            }
        }
        Some(out)
    }

    /// The piece the ray at `theta` meets.
    fn piece_at(&self, theta: f64) -> usize {
        let t = self.starts[0] + (theta - self.starts[0]).rem_euclid(TAU);
        self.starts.partition_point(|&s| s <= t).saturating_sub(1)
    }

    /// Area enclosed by the initial shape.
    pub fn area(&self) -> f64 {
        // ½∮R² dθ by composite Gauss–Legendre on each piece: exact enough for any piece.
        let n = self.pieces.len();
        let mut total = 0.0;
        for k in 0..n {
            let end = if k + 1 < n {
                self.starts[k + 1]
            } else {
                self.starts[0] + TAU
            };
            let m = 64;
            let h = (end - self.starts[k]) / m as f64;
            for j in 0..m {
                let (a, b) = (
                    self.starts[k] + j as f64 * h,
                    self.starts[k] + (j + 1) as f64 * h,
                );
                total +=
                    super::quadrature::gauss_legendre(|t| 0.5 * self.pieces[k].r(t).powi(2), a, b);
            }
        }
        total
    }
}

fn polar(r: f64, theta: f64) -> [f64; 2] {
    [r * theta.cos(), r * theta.sin()]
}

/// Twice the signed area of a polygon (positive counter-clockwise).
pub(super) fn signed_area2(v: &[[f64; 2]]) -> f64 {
    let n = v.len();
    (0..n)
        .map(|k| {
            let (a, b) = (v[k], v[(k + 1) % n]);
            a[0] * b[1] - a[1] * b[0]
        })
        .sum()
}

fn centroid(v: &[[f64; 2]]) -> [f64; 2] {
    let n = v.len();
    let (mut cx, mut cy, mut a2) = (0.0, 0.0, 0.0);
    for k in 0..n {
        let (a, b) = (v[k], v[(k + 1) % n]);
        let cr = a[0] * b[1] - a[1] * b[0];
        a2 += cr;
        cx += (a[0] + b[0]) * cr;
        cy += (a[1] + b[1]) * cr;
    }
    [cx / (3.0 * a2), cy / (3.0 * a2)]
}

impl Shape for PoreShape {
    fn kind(&self) -> Kind {
        Kind::Pore
    }
    fn symmetry(&self) -> Symmetry {
        self.symmetry
    }
    fn mirror_axis(&self) -> Option<f64> {
        self.mirror
    }
    fn period(&self) -> f64 {
        TAU
    }
    fn r(&self, theta: f64) -> f64 {
        let t = self.starts[0] + (theta - self.starts[0]).rem_euclid(TAU);
        let k = self.starts.partition_point(|&s| s <= t).saturating_sub(1);
        self.pieces[k].r(t)
    }
    /// Length of the boundary between the rays at `a` and `b ≥ a` (radians, any turn),
    /// split at the pieces' starts so that each part is a whole segment's chord or a
    /// circle's arc: exact to round-off, corners included.
    fn arc_length(&self, a: f64, b: f64) -> f64 {
        let cuts = super::periodic_cuts(a, b, self.starts.iter().copied(), TAU);
        cuts.windows(2)
            .map(|w| {
                let piece = &self.pieces[self.piece_at(0.5 * (w[0] + w[1]))];
                // The piece's own ray distance at both ends, so that a part that ends on
                // a corner ends on the piece.
                let (p0, p1) = (polar(piece.r(w[0]), w[0]), polar(piece.r(w[1]), w[1]));
                match piece {
                    Piece::Segment { .. } => (p1[0] - p0[0]).hypot(p1[1] - p0[1]),
                    Piece::Arc { c, radius } => {
                        let (u, v) = ([p0[0] - c[0], p0[1] - c[1]], [p1[0] - c[0], p1[1] - c[1]]);
                        radius * (u[0] * v[1] - u[1] * v[0]).atan2(u[0] * v[0] + u[1] * v[1])
                    }
                }
            })
            .sum()
    }

    fn centre(&self) -> [f64; 2] {
        self.centre
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_radius_at_side_midpoint_and_corner() {
        let sq = PoreShape::regular_polygon(4, 2.0, 0.0);
        assert!((sq.r(0.0) - 1.0).abs() < 1e-14);
        assert!((sq.r(PI / 4.0) - 2f64.sqrt()).abs() < 1e-14);
        assert!((sq.r(-PI / 2.0) - 1.0).abs() < 1e-14);
        assert!((sq.perimeter() - 8.0).abs() < 1e-12);
        assert!((sq.area() - 4.0).abs() < 1e-12);
    }

    #[test]
    fn arc_lengths_are_exact_through_corners_and_along_arcs() {
        // Side 2 about the origin: the corner at π/4 is (1, 1), and a cell across it has
        // the two legs from the sides' points to the corner.
        let sq = PoreShape::regular_polygon(4, 2.0, 0.0);
        let (a, b) = (PI / 4.0 - 0.1, PI / 4.0 + 0.05);
        let legs = (1.0 - a.tan()) + (1.0 - (PI / 2.0 - b).tan());
        assert!((sq.arc_length(a, b) - legs).abs() < 1e-14);
        assert!((sq.arc_length(-7.0, -7.0 + TAU) - 8.0).abs() < 1e-13);
        let s = PoreShape::semicircle(1.0);
        let whole: f64 = (0..37)
            .map(|i| {
                s.arc_length(
                    0.3 + i as f64 * TAU / 37.0,
                    0.3 + (i + 1) as f64 * TAU / 37.0,
                )
            })
            .sum();
        assert!((whole - (PI + 2.0)).abs() < 1e-13, "{whole}");
        assert!((PoreShape::circle(0.5).arc_length(1.0, 1.25) - 0.125).abs() < 1e-15);
    }

    #[test]
    fn semicircle_area_and_perimeter() {
        let s = PoreShape::semicircle(1.0);
        assert!((s.area() - PI / 2.0).abs() < 1e-10, "{}", s.area());
        assert!((s.perimeter() - (PI + 2.0)).abs() < 1e-12);
    }

    #[test]
    fn cross_area() {
        let c = PoreShape::cross(1.0, 0.5).unwrap();
        // Two 2 x 0.5 rectangles overlapping in a 0.5 x 0.5 square.
        assert!(
            (c.area() - (2.0 * 1.0 - 0.25)).abs() < 1e-12,
            "{}",
            c.area()
        );
    }

    #[test]
    fn star_polygon_rejects_bowtie_and_non_star() {
        let bowtie = [[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]];
        assert!(PoreShape::star_polygon(&bowtie, None).is_err());
        // A C-shape: not star-shaped about its centroid.
        let c = [
            [0.0, 0.0],
            [3.0, 0.0],
            [3.0, 0.5],
            [0.5, 0.5],
            [0.5, 2.5],
            [3.0, 2.5],
            [3.0, 3.0],
            [0.0, 3.0],
        ];
        assert!(matches!(
            PoreShape::star_polygon(&c, None),
            Err(StarShapeError::NotStarShaped(..))
        ));
        let cw = [[1.0, 1.0], [1.0, -1.0], [-1.0, -1.0], [-1.0, 1.0]];
        let sq = PoreShape::star_polygon(&cw, None).unwrap();
        assert!((sq.area() - 4.0).abs() < 1e-12);
    }
}
