//! Traced pore outlines (`shape: outline`): as points or a file, cleaned of what tracing
//! leaves, refused with file, line and key where they are not a simple closed curve, the
//! file's bytes in the run id, and the real traced pores of experiments/data run to 21
//! days with their cells conserved.
mod common;
use common::Scratch;
use tissuegrowth::experiment::{parse_manifest, Manifest, SceneError};
use tissuegrowth::geometry::Outline;
use tissuegrowth::simulation::{run, Outcome};

const DATA: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/experiments/data/scaffold-pores"
);

fn scene(geometry: &str) -> String {
    format!(
        "name: outline\ngeometry: {geometry}\nphysics: {{diffusivity: 0.001, depletion_rate: 0.1}}\n\
         numerics: {{scheme: kt, front: hamilton-jacobi, integrator: imex-ssp2, cells: 128}}\n\
         time: {{end: 2, output_interval: 1}}\n"
    )
}

/// The manifest as if it were the file `dir/outline.yaml` (outline files resolve beside it).
fn parse_in(dir: &std::path::Path, text: &str) -> Result<Manifest, SceneError> {
    let file = dir.join("outline.yaml");
    parse_manifest(text, file.to_str().expect("a UTF-8 path"))
}

fn tissue_area(m: &Manifest) -> Vec<f64> {
    run(&m.runs[0].spec).series.tissue_area
}

#[test]
fn an_outline_of_a_square_runs_as_the_square_does() {
    let dir = Scratch::new("outline-square");
    let square = parse_in(&dir.0, &scene("{shape: square, side: 1}")).expect("the square");
    // The same square as traced: clockwise, in µm, its first point repeated, one point
    // doubled.
    let traced = "{shape: outline, scale: 0.001, points: [[-500, -500], [-500, 500], [-500, 500], [500, 500], [500, -500], [-500, -500]]}";
    let outline = parse_in(&dir.0, &scene(traced)).expect("the traced square");
    let (a, b) = (tissue_area(&square), tissue_area(&outline));
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        // Measured: 1.4e-17 mm² at most (the same R(θ) sampled at the same angles).
        assert!((x - y).abs() <= 1e-15 * x.abs().max(1e-3), "{x} {y}");
    }
}

#[test]
fn an_outline_file_is_read_beside_the_manifest_and_its_bytes_enter_the_id() {
    let dir = Scratch::new("outline-file");
    dir.write(
        "pore.dat",
        "# x y in µm\n0 0\n1000, 0\n1000 1000\n0 1000\n0 0\n",
    );
    let geometry = "{shape: outline, file: pore.dat, scale: 0.001}";
    let first = parse_in(&dir.0, &scene(geometry)).expect("the file");
    let again = parse_in(&dir.0, &scene(geometry)).expect("the same file");
    assert_eq!(first.runs[0].id, again.runs[0].id);
    let points = parse_in(
        &dir.0,
        &scene("{shape: outline, points: [[0, 0], [1, 0], [1, 1], [0, 1]]}"),
    )
    .expect("the points");
    assert_eq!(tissue_area(&first), tissue_area(&points));
    // The same path with other bytes (a comment only) is another run.
    dir.write(
        "pore.dat",
        "# x y in micrometres\n0 0\n1000, 0\n1000 1000\n0 1000\n0 0\n",
    );
    let changed = parse_in(&dir.0, &scene(geometry)).expect("the changed file");
    assert_ne!(first.runs[0].id, changed.runs[0].id);
    let digest = |m: &Manifest| {
        m.runs[0]
            .params
            .iter()
            .find(|(k, _)| k == "geometry.file_fnv1a")
            .map(|(_, v)| v.clone())
    };
    assert!(digest(&first).is_some());
    assert_ne!(digest(&first), digest(&changed));
    // Shapes without a file have no digest, so no existing id changed.
    let square = parse_in(&dir.0, &scene("{shape: square, side: 1}")).expect("the square");
    assert_eq!(digest(&square), None);
}

/// Asserts the error names `key`, sits on line 2 (the geometry), and says each of `words`.
fn refused(dir: &std::path::Path, geometry: &str, key: &str, words: &[&str]) {
    let e = parse_in(dir, &scene(geometry)).expect_err(geometry);
    let shown = e.to_string();
    assert_eq!(e.key, key, "{shown}");
    assert_eq!(e.position.map(|p| p.0), Some(2), "{shown}");
    for w in words {
        assert!(shown.contains(w), "`{w}` missing from: {shown}");
    }
}

#[test]
fn bad_outlines_are_refused_with_file_line_and_key() {
    let dir = Scratch::new("outline-bad");
    let f = "geometry.file";
    let p = "geometry.points";
    refused(
        &dir.0,
        "{shape: outline, file: missing.dat}",
        f,
        &["cannot read", "missing.dat"],
    );
    dir.write("words.dat", "0 0\n1 0\none 1\n");
    refused(
        &dir.0,
        "{shape: outline, file: words.dat}",
        f,
        &["words.dat:3:", "expected two numbers"],
    );
    dir.write("bowtie.dat", "# a bow tie\n0 0\n1 1\n1 0\n0 1\n");
    refused(
        &dir.0,
        "{shape: outline, file: bowtie.dat}",
        f,
        &[
            "crosses itself",
            "from line 2 to line 3",
            "from line 4 to line 5",
        ],
    );
    dir.write("two.dat", "0 0\n1 0\n0 0\n");
    refused(
        &dir.0,
        "{shape: outline, file: two.dat}",
        f,
        &["at least 3 distinct points, got 2"],
    );
    refused(
        &dir.0,
        "{shape: outline, points: [[0, 0], [1, 0], [2, 0]]}",
        p,
        &["encloses no area"],
    );
    refused(
        &dir.0,
        "{shape: outline, points: [[0, 0], [1, .nan], [1, 1]]}",
        p,
        &["point 1 is not a finite number"],
    );
    dir.write("nan.dat", "0 0\n1 nan\n1 1\n0 1\n");
    refused(
        &dir.0,
        "{shape: outline, file: nan.dat}",
        f,
        &["nan.dat: line 2 is not a finite number"],
    );
    // A C-shaped pore is a simple outline, but not one R(θ) can describe: `kt` and `fd`
    // refuse it and say which schemes run it (`curve`, and `auto`, which runs `curve`).
    let c_shape =
        "{shape: outline, points: [[0, 0], [3, 0], [3, 1], [1, 1], [1, 2], [3, 2], [3, 3], [0, 3]]}";
    refused(
        &dir.0,
        c_shape,
        p,
        &["not star-shaped about its centroid", "scheme: curve"],
    );
    refused(
        &dir.0,
        "{shape: outline, file: two.dat, points: [[0, 0], [1, 0], [1, 1]]}",
        f,
        &["not both"],
    );
    let e = parse_in(&dir.0, &scene("{shape: outline, scale: 2}")).expect_err("no outline");
    assert!(e.to_string().contains("needs `points` or `file`"), "{e}");
    refused(
        &dir.0,
        "{shape: square, side: 1, file: two.dat}",
        f,
        &["does not take `file`"],
    );
}

/// Every traced pore and void of the public data set (41 each, 4 to 95 points, µm) is a
/// simple outline star-shaped about its centroid, and runs to 21 days (or closes) with its
/// cells conserved to round-off.
#[test]
fn the_real_traced_pores_run_with_their_cells_conserved() {
    let mut files: Vec<String> = std::fs::read_dir(DATA)
        .expect("experiments/data/scaffold-pores")
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.ends_with(".dat"))
        .collect();
    files.sort();
    assert_eq!(files.len(), 82, "{files:?}");
    let dir = std::path::Path::new(DATA);
    let (mut closed, mut worst_closure) = (0, 0.0f64);
    let (mut concave_closed, mut flickering) = (0, 0);
    for name in &files {
        let text = scene(&format!("{{shape: outline, file: {name}, scale: 0.001}}")).replace(
            "end: 2, output_interval: 1",
            "end: 21, output_times: [7, 14, 21]",
        );
        let m = parse_in(dir, &text).unwrap_or_else(|e| panic!("{name}: {e}"));
        let rec = run(&m.runs[0].spec);
        assert!(
            matches!(rec.outcome, Outcome::Completed | Outcome::PoreClosed),
            "{name}: {:?} {}",
            rec.outcome,
            rec.detail
        );
        closed += usize::from(rec.outcome == Outcome::PoreClosed);
        // Measured: at most 5.6e-15 over the 82.
        assert!(
            rec.max_cell_error() < 5e-14,
            "{name}: {}",
            rec.max_cell_error()
        );
        assert!(rec.series.tissue_area.iter().all(|a| a.is_finite()));
        // The same outline tracked as a polygon of as many points (`scheme: curve`).
        let tracked = text.replace(
            "scheme: kt, front: hamilton-jacobi, integrator: imex-ssp2",
            "scheme: curve",
        );
        let m = parse_in(dir, &tracked).unwrap_or_else(|e| panic!("{name}: {e}"));
        let curve = run(&m.runs[0].spec);
        assert_eq!(curve.outcome, rec.outcome, "{name}: {}", curve.detail);
        // Measured: at most 1.3e-14 over the 82.
        assert!(
            curve.max_cell_error() < 1e-13,
            "{name}: {}",
            curve.max_cell_error()
        );
        assert!(curve.series.tissue_area.iter().all(|a| a.is_finite()));
        worst_closure = worst_closure.max((curve.outcome_time - rec.outcome_time).abs());
        // The paper's concave-only law on the same front: it runs and keeps its cells,
        // but on these straight sides it flickers, and the run says so.
        let concave = tracked.replace(
            "depletion_rate: 0.1",
            "depletion_rate: 0.1, secretion_law: concave-only",
        );
        assert_ne!(concave, tracked, "the scene names its depletion rate");
        let m = parse_in(dir, &concave).unwrap_or_else(|e| panic!("{name}: {e}"));
        let c = run(&m.runs[0].spec);
        assert!(
            matches!(c.outcome, Outcome::Completed | Outcome::PoreClosed),
            "{name}: concave-only {:?} {}",
            c.outcome,
            c.detail
        );
        assert!(c.max_cell_error() < 1e-13, "{name}: {}", c.max_cell_error());
        assert!(c.series.tissue_area.iter().all(|a| a.is_finite()));
        concave_closed += usize::from(c.outcome == Outcome::PoreClosed);
        flickering += usize::from(c.status.flicker_time.is_some());
    }
    println!(
        "concave-only law with curve: {concave_closed} of 82 closed by 21 days, {flickering} flickered (more than {} % of the points switching)",
        100.0 * tissuegrowth::simulation::FLICKER_FRACTION
    );
    // Measured (128 points): 29 closed, the rest completed, all 82 flickered; with daily
    // outputs instead (other steps) 34 closed, the flicker fraction (points whose
    // secretion state differs from both neighbours') up to 0.75, median 0.34: the law's
    // answer on straight sides follows the step.
    assert!(flickering > files.len() / 2, "{flickering}");
    println!(
        "closure times of curve and kt at 128 points/cells: at most {worst_closure:.3} days apart"
    );
    // Measured: 0.32 days at most (0.13 at 512 points and cells), on voids of a few
    // points whose closure both schemes resolve coarsely at 128.
    assert!(worst_closure < 0.5, "{worst_closure}");
    // Pores about 0.5 mm across and the voids left in them close before 21 days at
    // v0 = kf0 ρ0 = 0.016 mm/day (measured: the pores at 14.9–19.8 days, the voids at
    // 4.0–18.0).
    assert_eq!(closed, files.len());
}

/// A label names a run (a traced pore's id) without entering its id, and is stored with
/// it; a star polygon given as traced, with its first point repeated, is accepted.
#[test]
fn a_label_names_a_run_without_changing_its_id() {
    let dir = Scratch::new("outline-label");
    let square = "{shape: outline, points: [[0, 0], [1, 0], [1, 1], [0, 1]]}";
    let labelled = "{shape: outline, label: PORE7, points: [[0, 0], [1, 0], [1, 1], [0, 1]]}";
    let plain = parse_in(&dir.0, &scene(square)).expect("unlabelled");
    let named = parse_in(&dir.0, &scene(labelled)).expect("labelled");
    assert_eq!(plain.runs[0].id, named.runs[0].id);
    assert_eq!(named.runs[0].label.as_deref(), Some("PORE7"));
    assert_eq!(plain.runs[0].label, None);
    let path = dir.0.join("labelled.h5");
    let stored = tissuegrowth::store::StoredRun::new(&named.runs[0], &run(&named.runs[0].spec));
    let info = tissuegrowth::store::FileInfo {
        name: "outline".into(),
        manifest: String::new(),
        manifest_file: String::new(),
        axes: vec![],
        created: String::new(),
        shard: None,
        tool_version: String::new(),
    };
    tissuegrowth::store::write_file(&path, &info, &[stored]).expect("written");
    let (_, back) = tissuegrowth::store::read_file(&path).expect("read");
    assert_eq!(
        back[0].attr("label"),
        Some(&tissuegrowth::store::Attr::Text("PORE7".into()))
    );
    // A star polygon traced with its closing point repeated.
    let closed = "{shape: star-polygon, vertices: [[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]]}";
    let m = parse_in(&dir.0, &scene(closed)).expect("a closed star polygon");
    assert_eq!(tissue_area(&m), tissue_area(&plain));
}

#[test]
fn resampling_keeps_every_point_and_spaces_the_rest_by_length() {
    // A 2 × 1 rectangle: 12 points put 3 on each long side and 1 on each short one
    // beyond the 4 corners.
    let r = Outline::new(&[[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]]).expect("a rectangle");
    let p = r.resampled(12).expect("enough points");
    assert_eq!(p.len(), 12);
    let want = [
        [0.0, 0.0],
        [0.5, 0.0],
        [1.0, 0.0],
        [1.5, 0.0],
        [2.0, 0.0],
        [2.0, 0.5],
        [2.0, 1.0],
        [1.5, 1.0],
        [1.0, 1.0],
        [0.5, 1.0],
        [0.0, 1.0],
        [0.0, 0.5],
    ];
    assert_eq!(p, want);
    // Every count from the outline's own points up: each corner kept, nothing repeated.
    for n in 4..40 {
        let p = r.resampled(n).expect("enough points");
        assert_eq!(p.len(), n);
        for corner in r.points() {
            assert!(p.contains(corner), "{n}: {corner:?} kept");
        }
        assert_eq!(Outline::new(&p).expect("still simple").points().len(), n);
    }
    assert_eq!(r.resampled(3), None);
}

/// An outline that is not star-shaped runs with `scheme: curve` from a manifest (the
/// C-shaped pore above): its cells kept, its tissue area law, and its stored points.
#[test]
fn a_pore_that_is_not_star_shaped_runs_with_curve() {
    let dir = Scratch::new("outline-curve");
    let c_shape =
        "{shape: outline, points: [[0, 0], [3, 0], [3, 1], [1, 1], [1, 2], [3, 2], [3, 3], [0, 3]], scale: 0.5}";
    let text = scene(c_shape)
        .replace(
            "scheme: kt, front: hamilton-jacobi, integrator: imex-ssp2, cells: 128",
            "scheme: curve, cells: 256",
        )
        .replace("depletion_rate: 0.1", "depletion_rate: 0")
        .replace("end: 2, output_interval: 1", "end: 10, output_interval: 5");
    let m = parse_in(&dir.0, &text).expect("curve runs any simple outline");
    let rec = run(&m.runs[0].spec);
    assert_eq!(rec.outcome, Outcome::Completed, "{}", rec.detail);
    let k = rec.series.time.len() - 1;
    let law = (rec.series.tissue_area[k] - rec.n0 * 10.0).abs() / (rec.n0 * 10.0);
    println!(
        "C outline by manifest: N error {:.1e}, area law {law:.1e}, {} steps",
        rec.max_cell_error(),
        rec.status.steps
    );
    // Measured: 1.5e-15, and the area law 1.7e-7 (the time integration where the cells
    // crowd into the C's inner corners).
    assert!(rec.max_cell_error() < 1e-14);
    assert!(law < 1e-6, "{law:.1e}");
    assert_eq!(rec.snapshots[k].x.len(), 256);
    // Fewer cells than the outline has points cannot keep them all.
    let few = text
        .replace("[3, 0], [3, 1]", "[1.5, 0], [3, 0], [3, 1]")
        .replace("[3, 3], [0, 3]", "[3, 3], [1.5, 3], [0, 3]")
        .replace("cells: 256", "cells: 9");
    let e = parse_in(&dir.0, &few).expect_err("too few points");
    assert!(e.to_string().contains("at least its 10 points"), "{e}");
    assert_eq!(e.key, "numerics.cells");
}
