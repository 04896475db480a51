//! Bad scenes fail before any stepping, with an error naming the file, the line, the key
//! and the offending value.
mod common;
use common::Scratch;
use tissuegrowth::experiment::{parse_scene, SceneError};

const GOOD: &str = "\
geometry:
  shape: square
  perimeter: 9
physics:
  diffusivity: 0.005
  depletion_rate: 0.1
numerics:
  scheme: kt
  cells: 64
time:
  end: 1
  output_interval: 0.5
";

fn with(from: &str, to: &str) -> String {
    assert!(GOOD.contains(from), "{from}");
    GOOD.replacen(from, to, 1)
}

fn error(text: &str) -> SceneError {
    match parse_scene(text, "scene.yaml") {
        Ok(s) => panic!("accepted a bad scene: {:?}", s.spec),
        Err(e) => e,
    }
}

/// Asserts the error names `key`, sits on `line`, and its text contains each of `words`.
fn check(text: &str, key: &str, line: usize, words: &[&str]) {
    let e = error(text);
    let shown = e.to_string();
    assert_eq!(e.key, key, "{shown}");
    assert_eq!(e.position.map(|p| p.0), Some(line), "{shown}");
    assert!(shown.starts_with("scene.yaml:"), "{shown}");
    for w in words {
        assert!(shown.contains(w), "`{w}` missing from: {shown}");
    }
}

#[test]
fn the_good_scene_parses() {
    let s = parse_scene(GOOD, "scene.yaml").unwrap();
    assert_eq!(s.name, "scene");
    assert_eq!(s.spec.numerics.cells, 64);
    assert_eq!(s.spec.time.outputs, vec![0.5, 1.0]);
}

#[test]
fn negative_diffusivity_and_depletion() {
    check(
        &with("diffusivity: 0.005", "diffusivity: -0.5"),
        "physics.diffusivity",
        5,
        &["-0.5", "≥ 0"],
    );
    check(
        &with("depletion_rate: 0.1", "depletion_rate: -1"),
        "physics.depletion_rate",
        6,
        &["-1"],
    );
}

#[test]
fn non_finite_values() {
    check(
        &with("diffusivity: 0.005", "diffusivity: .nan"),
        "physics.diffusivity",
        5,
        &["NaN", "finite"],
    );
    check(&with("end: 1", "end: .inf"), "time.end", 11, &["inf"]);
}

#[test]
fn zero_cells_and_sizes() {
    check(
        &with("cells: 64", "cells: 0"),
        "numerics.cells",
        9,
        &["between 8", "got 0"],
    );
    check(
        &with("perimeter: 9", "perimeter: 0"),
        "geometry.perimeter",
        3,
        &["> 0", "got 0"],
    );
    check(
        &with("cells: 64", "cells: -4"),
        "numerics.cells",
        9,
        &["-4"],
    );
}

#[test]
fn unknown_shape_scheme_law_and_key() {
    check(
        &with("shape: square", "shape: dodecahedron"),
        "geometry.shape",
        2,
        &["dodecahedron", "circle"],
    );
    check(
        &with("scheme: kt", "scheme: weno"),
        "numerics.scheme",
        8,
        &["weno", "kt, fd, curve or auto"],
    );
    check(
        &with(
            "depletion_rate: 0.1",
            "depletion_rate: 0.1\n  secretion_law: convex",
        ),
        "physics.secretion_law",
        7,
        &["convex"],
    );
    check(
        &with("diffusivity: 0.005", "difusivity: 0.005"),
        "physics.difusivity",
        5,
        &["unknown key", "expected one of"],
    );
    check(
        &with(
            "depletion_rate: 0.1",
            "depletion_rate: 0.1\n  secretion_law: concave-smooth",
        ),
        "physics.secretion_law",
        7,
        &["needs `kappa0`", "1/mm"],
    );
    check(
        &with("depletion_rate: 0.1", "depletion_rate: 0.1\n  kappa0: 2"),
        "physics.kappa0",
        7,
        &["concave-smooth"],
    );
    check(
        &with(
            "depletion_rate: 0.1",
            "depletion_rate: 0.1\n  secretion_law: concave-smooth\n  kappa0: -1",
        ),
        "physics.kappa0",
        8,
        &["-1"],
    );
    check(
        &with("scheme: kt", "scheme: fd").replace(
            "depletion_rate: 0.1",
            "depletion_rate: 0.1\n  secretion_law: concave-smooth\n  kappa0: 2",
        ),
        "physics.secretion_law",
        7,
        &["`kt` only"],
    );
    check(
        &with("cells: 64", "cells: 64\n  front: level-set"),
        "numerics.front",
        10,
        &["level-set", "slope or hamilton-jacobi"],
    );
    check(
        &with("scheme: kt", "scheme: fd\n  front: hamilton-jacobi"),
        "numerics.front",
        9,
        &["applies to `kt` only"],
    );
    check(
        &with("perimeter: 9", "perimeter: 9\n  radius: 1"),
        "geometry.radius",
        4,
        &["does not take"],
    );
}

#[test]
fn missing_keys() {
    let e = error(&with("  diffusivity: 0.005\n", ""));
    assert_eq!(e.key, "physics.diffusivity", "{e}");
    assert!(e.to_string().contains("missing key `diffusivity`"));
    let e = error(&with("  perimeter: 9\n", ""));
    assert!(e.to_string().contains("`side` or `perimeter`"), "{e}");
    let e = error("");
    assert!(e.to_string().contains("empty"));
}

#[test]
fn wrong_types_and_tabs() {
    check(
        &with("diffusivity: 0.005", "diffusivity: fast"),
        "physics.diffusivity",
        5,
        &["expected a number", "fast"],
    );
    let e = error(&with("  cells: 64", "\tcells: 64"));
    assert_eq!(e.position.map(|p| p.0), Some(9), "{e}");
}

#[test]
fn star_polygons_that_are_not() {
    let bowtie = with(
        "shape: square\n  perimeter: 9",
        "shape: star-polygon\n  vertices: [[0, 0], [1, 1], [1, 0], [0, 1]]",
    );
    let e = error(&bowtie);
    assert_eq!(e.key, "geometry.vertices", "{e}");
    assert_eq!(e.position.map(|p| p.0), Some(3));
    let c_shape = with(
        "shape: square\n  perimeter: 9",
        "shape: star-polygon\n  vertices: [[0, 0], [3, 0], [3, 0.5], [0.5, 0.5], [0.5, 2.5], [3, 2.5], [3, 3], [0, 3]]",
    );
    assert!(error(&c_shape).to_string().contains("not star-shaped"));
}

/// The command line: exit status 2, the message on stderr, nothing on stdout.
#[test]
fn cli_reports_bad_scene_with_exit_status_2() {
    let dir = Scratch::new("scene");
    let path = dir.write("bad.yaml", &with("diffusivity: 0.005", "diffusivity: -2"));
    let out = dir.run(&path);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.yaml:5:3: key `physics.diffusivity`: must be ≥ 0, got -2"),
        "{err}"
    );
    assert!(out.stdout.is_empty());
    let missing = dir.run(&dir.0.join("absent.yaml"));
    assert_eq!(missing.status.code(), Some(2));
    let path = dir.write("bad.yaml", GOOD);
    let ok = dir.run(&path);
    assert_eq!(
        ok.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    let text = String::from_utf8_lossy(&ok.stdout);
    assert!(
        text.contains("outcome      completed") && text.contains("N error"),
        "{text}"
    );
}

/// The limits that end a run are checked alike under `scheme: auto` (they were not), and
/// both ways of giving output times share one cap.
#[test]
fn run_limits_and_output_caps_hold_for_every_scheme() {
    let auto = with(
        "  scheme: kt\n  cells: 64",
        "  scheme: auto\n  tolerance: 1e-3",
    );
    check(
        &auto.replace("tolerance: 1e-3", "tolerance: 1e-3\n  max_steps: 0"),
        "numerics.max_steps",
        10,
        &["must be ≥ 1, got 0"],
    );
    check(
        &auto.replace("tolerance: 1e-3", "tolerance: 1e-3\n  closure_fraction: 2"),
        "numerics.closure_fraction",
        10,
        &["must be < 1, got 2"],
    );
    for scheme in ["kt", "fd"] {
        let s = with("scheme: kt", &format!("scheme: {scheme}"));
        check(
            &s.replace("cells: 64", "cells: 64\n  max_steps: 0"),
            "numerics.max_steps",
            10,
            &["must be ≥ 1"],
        );
    }
    check(
        &with("output_interval: 0.5", "output_interval: 0.000005"),
        "time.output_interval",
        12,
        &["asks for 200000 outputs; at most 100000"],
    );
}

/// Each rule a parameter's registry entry states beyond its kind refuses the value at its
/// line, at both ends of its range where it has two.
#[test]
fn the_registry_rules_refuse_out_of_range_values() {
    for (cells, words) in [
        ("7", &["between 8 and 16777216", "got 7"]),
        ("16777217", &["between 8 and 16777216", "got 16777217"]),
    ] {
        check(
            &with("cells: 64", &format!("cells: {cells}")),
            "numerics.cells",
            9,
            words,
        );
    }
    check(
        &with("cells: 64", "cells: 64\n  safety: 17"),
        "numerics.safety",
        10,
        &["up to 16", "got 17"],
    );
    let polygon = with("shape: square", "shape: polygon\n  sides: 2");
    check(&polygon, "geometry.sides", 3, &["3 to 100000 sides, got 2"]);
    check(
        &polygon.replace("sides: 2", "sides: 100001"),
        "geometry.sides",
        3,
        &["got 100001"],
    );
    let cosine = with(
        "  shape: square\n  perimeter: 9",
        "  shape: cosine\n  mean: 2\n  amplitude: 0.5\n  wavenumber: 0",
    );
    check(
        &cosine,
        "geometry.wavenumber",
        5,
        &["≥ 1", "shape `flat`", "got 0"],
    );
}

/// The sensing length and the starting cells: refused where they do not apply, at their
/// own line; a bad value names itself.
#[test]
fn sensing_length_and_starting_cells_where_they_apply() {
    let smooth = |extra: &str| {
        with(
            "depletion_rate: 0.1",
            &format!("depletion_rate: 0.1\n  secretion_law: concave-smooth\n  kappa0: 2{extra}"),
        )
    };
    assert!(parse_scene(&smooth("\n  sensing_length: 0.2"), "scene.yaml").is_ok());
    check(
        &smooth("\n  sensing_length: -0.1"),
        "physics.sensing_length",
        9,
        &["-0.1", "≥ 0"],
    );
    check(
        &smooth("\n  sensing_length: short"),
        "physics.sensing_length",
        9,
        &["expected a number", "short"],
    );
    // The paper's law jumps at κ = 0, which a sensing length does not smooth; the
    // constant law reads no curvature.
    for law in [
        "",
        "\n  secretion_law: concave-only",
        "\n  secretion_law: constant",
    ] {
        check(
            &with(
                "depletion_rate: 0.1",
                &format!("depletion_rate: 0.1{law}\n  sensing_length: 0.2"),
            ),
            "physics.sensing_length",
            if law.is_empty() { 7 } else { 8 },
            &["applies to `secretion_law: concave-smooth` only"],
        );
    }
    assert!(parse_scene(
        &with("cells: 64", "cells: 64\n  starting_cells: exact"),
        "s.yaml"
    )
    .is_ok());
    check(
        &with("cells: 64", "cells: 64\n  starting_cells: midpoint"),
        "numerics.starting_cells",
        10,
        &["unknown starting cells \"midpoint\"", "metric or exact"],
    );
    check(
        &with("scheme: kt", "scheme: fd\n  starting_cells: exact"),
        "numerics.starting_cells",
        9,
        &["applies to `kt` only"],
    );
    let auto = with(
        "  scheme: kt\n  cells: 64",
        "  scheme: auto\n  tolerance: 1e-3\n  starting_cells: exact",
    );
    let s = parse_scene(&auto, "scene.yaml").expect("auto takes the starting cells");
    assert_eq!(
        s.spec.numerics.starting_cells,
        tissuegrowth::numerics::StartingCells::Exact
    );
}

#[test]
fn curve_refuses_what_it_does_not_do() {
    let curve = with("scheme: kt", "scheme: curve");
    assert!(parse_scene(&curve, "scene.yaml").is_ok());
    let trench = curve.replacen(
        "  shape: square\n  perimeter: 9",
        "  shape: cosine\n  mean: 2\n  amplitude: 0.5\n  wavenumber: 3",
        1,
    );
    check(&trench, "numerics.scheme", 10, &["pores", "trench"]);
    for (key, line) in [
        ("integrator: imex-ssp2", "numerics.integrator"),
        ("front: hamilton-jacobi", "numerics.front"),
        ("reconstruction: mc", "numerics.reconstruction"),
        ("symmetry: true", "numerics.symmetry"),
        ("time_tolerance: 1e-6", "numerics.time_tolerance"),
        ("starting_cells: exact", "numerics.starting_cells"),
    ] {
        let text = curve.replacen("  cells: 64", &format!("  cells: 64\n  {key}"), 1);
        check(&text, line, 10, &["`curve`"]);
    }
    // A cross has twelve corners: eight points cannot hold them.
    let cross = curve
        .replacen(
            "  shape: square\n  perimeter: 9",
            "  shape: cross\n  arm_length: 0.75\n  width: 0.5",
            1,
        )
        .replacen("cells: 64", "cells: 8", 1);
    check(&cross, "numerics.cells", 10, &["corners", "12"]);
}

/// An outline that is not star-shaped about its centroid: `kt` and `fd` refuse it and
/// name the schemes that run it; `auto` takes it (it runs `curve` there) and refuses, as
/// `curve` does, what `curve` does not do.
#[test]
fn an_outline_that_is_not_star_shaped_runs_with_curve_or_auto_only() {
    let c_shape = "  shape: outline\n  points: [[0, 0], [3, 0], [3, 1], [1, 1], [1, 2], [3, 2], [3, 3], [0, 3]]";
    let kt = with("  shape: square\n  perimeter: 9", c_shape);
    check(
        &kt,
        "geometry.points",
        3,
        &[
            "not star-shaped",
            "`kt` and `fd`",
            "scheme: curve",
            "scheme: auto",
        ],
    );
    check(
        &kt.replacen("scheme: kt", "scheme: fd", 1),
        "geometry.points",
        3,
        &["not star-shaped"],
    );
    let auto = kt.replacen(
        "  scheme: kt\n  cells: 64",
        "  scheme: auto\n  tolerance: 1e-3",
        1,
    );
    let s = parse_scene(&auto, "scene.yaml").expect("auto takes any outline");
    assert!(s.spec.numerics.scheme.is_auto());
    check(
        &auto.replacen(
            "tolerance: 1e-3",
            "tolerance: 1e-3\n  starting_cells: exact",
            1,
        ),
        "numerics.starting_cells",
        10,
        &["`auto` runs this outline", "`curve`"],
    );
    let sensed = auto.replacen(
        "  depletion_rate: 0.1",
        "  depletion_rate: 0.1\n  secretion_law: concave-smooth\n  kappa0: 1\n  sensing_length: 0.1",
        1,
    );
    check(
        &sensed,
        "physics.sensing_length",
        9,
        &["`auto` runs this outline", "`curve`", "over a length"],
    );
}
