//! Every initial shape is sampled as described and runs: piecewise-linear trenches,
//! star polygons given by vertices, semicircles and crosses.
mod common;
use common::*;
use tissuegrowth::geometry::{sample, Grid, PoreShape, Shape, Substrate, TrenchProfile};
use tissuegrowth::simulation::{run, Outcome, Scheme};

#[test]
fn piecewise_linear_trench_interpolates_and_keeps_its_corners() {
    // A V-shaped trench: h = 1 at x = 0, 0 at x = π, back to 1 at 2π.
    let v = TrenchProfile::PiecewiseLinear {
        points: vec![[0.0, 1.0], [std::f64::consts::PI, 0.0]],
        period: TAU,
    };
    assert!((v.r(TAU / 4.0) - 0.5).abs() < 1e-15);
    assert!((v.r(3.0 * TAU / 4.0) - 0.5).abs() < 1e-15);
    assert!((v.r(TAU + 0.1) - v.r(0.1)).abs() < 1e-15);
    let grid = Grid::new(64, TAU);
    let s = sample(&v, &grid);
    // Slopes are exact cell averages: ±1/π everywhere, the corner cells' averages too,
    // since both corners fall on cell faces.
    for (i, sigma) in s.sigma.iter().enumerate() {
        let want = if i < 32 {
            -1.0 / std::f64::consts::PI
        } else {
            1.0 / std::f64::consts::PI
        };
        // Measured: at most 2.3e-15.
        assert!((sigma - want).abs() < 2e-14, "cell {i}: {sigma}");
    }
    let rec = run(&spec(
        Substrate::Trench(v),
        physics(1e-3, 0.0),
        Scheme::Kt,
        128,
        10.0,
        5.0,
    ));
    assert_eq!(rec.outcome, Outcome::Completed);
    // Measured: 7.9e-16.
    assert!(rec.max_cell_error() < 1e-14);
}

#[test]
fn star_polygon_from_vertices_is_the_regular_square() {
    let side = 2.25;
    let h = side / 2.0;
    let vertices = [[h, -h], [h, h], [-h, h], [-h, -h]];
    let star = PoreShape::star_polygon(&vertices, None).unwrap();
    let regular = PoreShape::regular_polygon(4, side, 0.0);
    for k in 0..100 {
        let theta = k as f64 * 0.0628;
        // Measured: at most 8.9e-16.
        assert!((star.r(theta) - regular.r(theta)).abs() < 5e-15);
    }
    let a = run(&spec(
        Substrate::Pore(star),
        physics(5e-3, 0.0),
        Scheme::Kt,
        128,
        10.0,
        5.0,
    ));
    let b = run(&spec(
        Substrate::Pore(regular),
        physics(5e-3, 0.0),
        Scheme::Kt,
        128,
        10.0,
        5.0,
    ));
    for (x, y) in a
        .snapshots
        .last()
        .unwrap()
        .r
        .iter()
        .zip(&b.snapshots.last().unwrap().r)
    {
        // Measured: at most 1.3e-15.
        assert!((x - y).abs() < 1e-14);
    }
}

/// The stored initial interface of a pore on 128 cells.
fn initial_interface(shape: PoreShape) -> tissuegrowth::simulation::Snapshot {
    let rec = run(&spec(
        Substrate::Pore(shape),
        physics(1e-3, 0.0),
        Scheme::Kt,
        128,
        1.0,
        1.0,
    ));
    rec.snapshots[0].clone()
}

#[test]
fn off_centre_star_polygon_keeps_its_coordinates() {
    // A triangle far from the origin: parameterised about its centroid, output in place.
    let vertices = [[10.0, 10.0], [13.0, 10.0], [11.5, 12.5]];
    let tri = PoreShape::star_polygon(&vertices, None).unwrap();
    // Measured: 8.9e-16.
    assert!((tri.area() - 3.75).abs() < 1e-14, "{}", tri.area());
    let s0 = &initial_interface(tri);
    let cx = s0.x.iter().sum::<f64>() / s0.x.len() as f64;
    assert!(cx > 10.0 && cx < 13.0 && s0.y.iter().all(|&y| (9.99..12.51).contains(&y)));
}

/// An off-centre quadrilateral (whose vertex mean is not its area centroid): the pore is
/// parameterised about the area centroid by default (against the shoelace formula), and
/// every stored point of the initial interface lies on the polygon's edges.
#[test]
fn off_centre_polygon_is_centred_on_its_area_centroid_and_sampled_on_its_edges() {
    let v = [[10.0, 10.0], [14.0, 10.0], [13.0, 12.0], [10.5, 11.0]];
    let shape = PoreShape::star_polygon(&v, None).unwrap();
    // Shoelace area centroid.
    let (mut a, mut cx, mut cy) = (0.0, 0.0, 0.0);
    for k in 0..4 {
        let (p, q) = (v[k], v[(k + 1) % 4]);
        let w = p[0] * q[1] - q[0] * p[1];
        a += 0.5 * w;
        cx += (p[0] + q[0]) * w;
        cy += (p[1] + q[1]) * w;
    }
    let (cx, cy) = (cx / (6.0 * a), cy / (6.0 * a));
    let mean = [11.875, 10.75];
    assert!(
        (cx - mean[0]).abs() > 0.01,
        "the vertex mean would pass too"
    );
    let c = shape.centre();
    // Measured: equal to round-off.
    assert!(
        (c[0] - cx).abs() < 1e-12 && (c[1] - cy).abs() < 1e-12,
        "{c:?} vs ({cx}, {cy})"
    );
    assert!((shape.area() - a).abs() < 1e-12);
    let s0 = &initial_interface(shape);
    let on_edges = s0.x.iter().zip(&s0.y).map(|(&x, &y)| {
        (0..4)
            .map(|k| {
                let (p, q) = (v[k], v[(k + 1) % 4]);
                let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
                let t = (((x - p[0]) * dx + (y - p[1]) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
                (x - p[0] - t * dx).hypot(y - p[1] - t * dy)
            })
            .fold(f64::INFINITY, f64::min)
    });
    let worst = on_edges.fold(0.0, f64::max);
    // Measured: 1.8e-15 (on the quadrilateral).
    assert!(worst < 1e-13, "a point {worst:.1e} off the edges");
}

#[test]
fn semicircle_and_cross_have_their_areas_and_run() {
    let semi = PoreShape::semicircle(0.75);
    // Measured: 1.1e-16 and 1.8e-15.
    assert!((semi.area() - std::f64::consts::PI * 0.75 * 0.75 / 2.0).abs() < 1e-15);
    let cross = PoreShape::cross(0.75, 0.5).unwrap();
    assert!((cross.area() - (2.0 * 1.5 * 0.5 - 0.25)).abs() < 1e-14);
    for shape in [semi, cross] {
        let rec = run(&spec(
            Substrate::Pore(shape),
            concave_only(physics(1e-4, 0.1)),
            Scheme::Kt,
            256,
            21.0,
            7.0,
        ));
        assert_eq!(rec.outcome, Outcome::Completed);
        // Concave-only secretion: tissue is only ever added, so A_T increases.
        assert!(rec.series.tissue_area.windows(2).all(|w| w[1] > w[0]));
    }
}

/// κ and L of non-circular shapes against geometry, not against the program: the cosine
/// trench's curvature `κ = −h''/(1 + h'²)^{3/2}` sampled analytically, its arc length by
/// a fine quadrature, and the square's perimeter; both fronts, converging with the grid.
#[test]
fn curvature_and_length_of_the_initial_shapes_match_geometry() {
    use tissuegrowth::numerics::Front;
    let h1 = |x: f64| -1.5 * (3.0 * x).sin();
    let kappa = |x: f64| 4.5 * (3.0 * x).cos() / (1.0 + h1(x).powi(2)).powf(1.5);
    let m = 1_000_000;
    let length: f64 = (0..m)
        .map(|j| (1.0 + h1((j as f64 + 0.5) * TAU / m as f64).powi(2)).sqrt())
        .sum::<f64>()
        * TAU
        / m as f64;
    for front in [Front::Slope, Front::HamiltonJacobi] {
        let at = |substrate, cells| {
            let mut s = spec(substrate, physics(1e-3, 0.0), Scheme::Kt, cells, 1e-9, 1e-9);
            s.numerics.front = front;
            run(&s)
        };
        let (mut k_err, mut l_err, mut p_err) = (vec![], vec![], vec![]);
        for cells in [256, 512] {
            let rec = at(cosine(), cells);
            let s0 = &rec.snapshots[0];
            let worst =
                s0.x.iter()
                    .zip(&s0.kappa)
                    .map(|(&x, &k)| (k - kappa(x)).abs())
                    .fold(0.0, f64::max);
            k_err.push(worst);
            l_err.push((rec.series.length[0] - length).abs() / length);
            let square = at(polygon9(4), cells);
            p_err.push((square.series.length[0] - 9.0).abs() / 9.0);
        }
        // Measured at 256 and 512 cells, both fronts alike in κ (the points are the same):
        // curvature 1.6e-2, 3.9e-3 (1/mm; second order); the cosine's length 1.1e-4,
        // 2.8e-5 (slope front) and 2.2e-4, 5.5e-5 (Hamilton–Jacobi front); the square's
        // perimeter 5.6e-5, 1.4e-5 and 4.3e-4, 1.1e-4 (a corner cell's metric is its
        // steeper side's). All second order.
        println!("{front:?}: kappa {k_err:?} length {l_err:?} perimeter {p_err:?}");
        assert!(
            k_err[1] < 1e-2 && k_err[1] < 0.3 * k_err[0],
            "{front:?} kappa {k_err:?}"
        );
        assert!(
            l_err[1] < 1e-4 && l_err[1] < 0.3 * l_err[0],
            "{front:?} L {l_err:?}"
        );
        assert!(
            p_err[1] < 3e-4 && p_err[1] < 0.3 * p_err[0],
            "{front:?} perimeter {p_err:?}"
        );
    }
}

/// The starting polygon of `scheme: curve`: every corner among the points, the others on
/// the boundary (on the circle's arcs, on the polygons' sides), counter-clockwise, with the
/// shape's perimeter and area as the polygon's to second order in the spacing.
#[test]
fn boundary_points_keep_the_corners_and_lie_on_the_shape() {
    let shapes = [
        ("circle", PoreShape::circle(0.5)),
        ("semicircle", PoreShape::semicircle(0.75)),
        ("square", PoreShape::regular_polygon(4, 1.0, 0.3)),
        ("cross", PoreShape::cross(0.75, 0.5).expect("a cross")),
        (
            "off-centre quadrilateral",
            PoreShape::star_polygon(
                &[[10.0, 10.0], [14.0, 10.5], [13.0, 13.0], [10.5, 12.0]],
                None,
            )
            .expect("star-shaped"),
        ),
    ];
    for (name, shape) in shapes {
        let n = 400;
        let p = shape.boundary(n).expect("enough points");
        assert_eq!(p.len(), n, "{name}");
        for c in &shape.corners {
            let nearest = p
                .iter()
                .map(|q| (q[0] - c[0]).hypot(q[1] - c[1]))
                .fold(f64::INFINITY, f64::min);
            // Measured: at most 5.6e-16 (a corner is a piece's end, from its ray).
            assert!(nearest < 5e-15, "{name}: corner {c:?} off by {nearest:.1e}");
        }
        let centre = tissuegrowth::geometry::Shape::centre(&shape);
        let mut worst = 0.0f64;
        for q in &p {
            let (dx, dy) = (q[0] - centre[0], q[1] - centre[1]);
            let r = tissuegrowth::geometry::Shape::r(&shape, dy.atan2(dx));
            worst = worst.max((dx.hypot(dy) - r).abs());
        }
        // Measured: at most 2.2e-15 (the off-centre quadrilateral, 14 mm from the origin).
        assert!(
            worst < 2e-14,
            "{name}: a point off the boundary by {worst:.1e}"
        );
        let outline = tissuegrowth::geometry::Outline::new(&p).expect("a simple polygon");
        assert_eq!(
            outline.points(),
            &p[..],
            "{name}: counter-clockwise already"
        );
        let (da, dl) = (
            (outline.area() - shape.area()).abs() / shape.area(),
            (outline.perimeter() - shape.perimeter()).abs() / shape.perimeter(),
        );
        match name {
            // The regular 400-gon in the circle: area n sin(2π/n)/(2π), perimeter
            // n sin(π/n)/π of the circle's (both −4.1e-5 and −1.0e-5 measured).
            "circle" => {
                let k = n as f64;
                let area = k * (TAU / k).sin() / TAU;
                let perimeter = k * (TAU / 2.0 / k).sin() / (TAU / 2.0);
                assert!(
                    (outline.area() / shape.area() - area).abs() < 1e-13,
                    "{name}"
                );
                assert!((outline.perimeter() / shape.perimeter() - perimeter).abs() < 1e-13);
            }
            // Measured: 2.8e-5 (area) and 4.2e-6 (perimeter): the chords of its arc.
            "semicircle" => assert!(da < 1e-4 && dl < 2e-5, "{name}: {da:.1e} {dl:.1e}"),
            // Polygons are their own boundary. Measured: at most 7.4e-15.
            _ => assert!(da < 5e-14 && dl < 5e-14, "{name}: {da:.1e} {dl:.1e}"),
        }
    }
    assert!(PoreShape::cross(0.75, 0.5)
        .expect("a cross")
        .boundary(11)
        .is_none());
}
