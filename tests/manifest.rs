//! Manifest expansion: lists multiply, ranges and geometry lists and cases expand, the
//! order is deterministic, ids are stable and follow the parameters, and bad grids are
//! refused before anything runs.
use tissuegrowth::experiment::{parse_manifest, Manifest, SceneError};

const SWEEP: &str = "\
name: sweep
geometry: {shape: cosine, mean: 2, amplitude: 0.5, wavenumber: 3}
physics:
  diffusivity: [1e-4, 0.0075, 0.015, 1]
  depletion_rate: [0, 0.1]
numerics: {scheme: kt, cells: 64}
time: {end: 1, output_interval: 0.5}
";

fn ok(text: &str) -> Manifest {
    parse_manifest(text, "m.yaml").unwrap_or_else(|e| panic!("{e}"))
}

fn err(text: &str) -> SceneError {
    match parse_manifest(text, "m.yaml") {
        Ok(m) => panic!("accepted {} runs", m.runs.len()),
        Err(e) => e,
    }
}

fn param<'a>(m: &'a Manifest, run: usize, key: &str) -> &'a str {
    &m.runs[run]
        .params
        .iter()
        .find(|(k, _)| k == key)
        .unwrap_or_else(|| panic!("{key}"))
        .1
}

#[test]
fn lists_expand_as_a_cartesian_product_first_axis_slowest() {
    let m = ok(SWEEP);
    assert_eq!(m.runs.len(), 8);
    assert_eq!(
        m.axes
            .iter()
            .map(|a| (a.key.as_str(), a.len))
            .collect::<Vec<_>>(),
        vec![("physics.diffusivity", 4), ("physics.depletion_rate", 2)]
    );
    let got: Vec<(f64, f64)> = m
        .runs
        .iter()
        .map(|r| (r.spec.physics.diffusivity, r.spec.physics.depletion_rate))
        .collect();
    assert_eq!(got[0], (1e-4, 0.0));
    assert_eq!(got[1], (1e-4, 0.1));
    assert_eq!(got[7], (1.0, 0.1));
    assert_eq!(param(&m, 2, "physics.diffusivity"), "0.0075");
}

#[test]
fn ids_are_stable_unique_and_follow_the_parameters() {
    let (a, b) = (ok(SWEEP), ok(SWEEP));
    let ids: Vec<&str> = a.runs.iter().map(|r| r.id.as_str()).collect();
    assert_eq!(
        ids,
        b.runs.iter().map(|r| r.id.as_str()).collect::<Vec<_>>()
    );
    let mut unique = ids.clone();
    unique.sort();
    unique.dedup();
    assert_eq!(unique.len(), 8);
    // The same run written alone has the same id.
    let alone = ok(&SWEEP
        .replace("[1e-4, 0.0075, 0.015, 1]", "0.015")
        .replace("[0, 0.1]", "0.1"));
    assert_eq!(alone.runs[0].id, a.runs[5].id);
    // Change one parameter (the grid) and every id changes.
    let finer = ok(&SWEEP.replace("cells: 64", "cells: 128"));
    assert!(finer.runs.iter().all(|r| !ids.contains(&r.id.as_str())));
    // Ids are pinned: a change of hashing would silently orphan every existing file.
    assert_eq!(a.runs[0].id.len(), 13);
    assert!(a.runs[0].id.starts_with('r'));
}

#[test]
fn ranges_expand_linear_and_log_with_exact_end_points() {
    let m = ok(&SWEEP
        .replace(
            "[1e-4, 0.0075, 0.015, 1]",
            "{start: 1e-5, stop: 10, count: 31, spacing: log}",
        )
        .replace("[0, 0.1]", "{start: 0, stop: 0.2, count: 3}"));
    assert_eq!(m.runs.len(), 93);
    let d: Vec<f64> = m
        .runs
        .iter()
        .step_by(3)
        .map(|r| r.spec.physics.diffusivity)
        .collect();
    assert_eq!(d[0], 1e-5);
    assert_eq!(d[30], 10.0);
    assert!((d[5] / d[4] - 10f64.powf(0.2)).abs() < 1e-12);
    let a: Vec<f64> = m.runs[..3]
        .iter()
        .map(|r| r.spec.physics.depletion_rate)
        .collect();
    assert_eq!(a[0], 0.0);
    assert!((a[1] - 0.1).abs() < 1e-15);
    assert_eq!(a[2], 0.2);
}

#[test]
fn geometry_lists_and_cases() {
    let text = "\
geometry:
  - {shape: circle, radius: [0.5, 1.0]}
  - {shape: square, side: 1}
  - {shape: cross, arm_length: 0.75, width: 0.5}
physics: {diffusivity: 1e-4}
numerics: {scheme: kt, cells: 64}
time: {end: 1}
cases:
  - {physics.depletion_rate: 0.1, physics.secretion_law: concave-only}
  - {physics.depletion_rate: 0.0, numerics.scheme: fd}
";
    let m = ok(text);
    assert_eq!(m.runs.len(), 8);
    assert_eq!(param(&m, 0, "geometry.shape"), "\"circle\"");
    assert_eq!(param(&m, 2, "geometry.radius"), "1.0");
    assert_eq!(param(&m, 1, "numerics.scheme"), "fd");
    assert_eq!(param(&m, 0, "physics.secretion_law"), "concave-only");
    assert_eq!(param(&m, 7, "geometry.shape"), "\"cross\"");
}

#[test]
fn bad_grids_are_refused_with_file_line_and_key() {
    let e = err(&SWEEP.replace("[0, 0.1]", "[]"));
    assert_eq!(
        (e.key.as_str(), e.position.map(|p| p.0)),
        ("physics.depletion_rate", Some(5)),
        "{e}"
    );
    assert!(e.to_string().contains("empty"));
    let e = err(&SWEEP.replace("[0, 0.1]", "[0, -0.1]"));
    assert_eq!(e.key, "physics.depletion_rate");
    assert!(e.to_string().contains("-0.1"), "{e}");
    let big = format!(
        "{}max_runs: 100\n",
        SWEEP.replace("[0, 0.1]", "{start: 0, stop: 1, count: 1000}")
    );
    let e = err(&big);
    assert!(
        e.to_string().contains("expands to 4000 runs") && e.to_string().contains("max_runs = 100"),
        "{e}"
    );
    let huge = SWEEP
        .replace("[0, 0.1]", "{start: 0, stop: 1, count: 1000000}")
        .replace("cells: 64", "cells: {start: 8, stop: 1000, count: 1000}");
    assert!(err(&huge).to_string().contains("more than max_runs"));
    let e = err(&SWEEP.replace("  depletion_rate", "  depletion: [1]\n  depletion_rate"));
    assert_eq!(e.key, "physics.depletion", "{e}");
    let e = err(&SWEEP.replace("[0, 0.1]", "[0, 0]"));
    assert!(e.to_string().contains("identical parameters"), "{e}");
    let e = err(&format!("{SWEEP}physics: {{diffusivity: 1}}\n"));
    assert!(e.to_string().contains("duplicate"), "{e}");
    let e = err("just a string");
    assert!(e.to_string().contains("expected a mapping"), "{e}");
    let e = err(&SWEEP.replace("time:", "times:"));
    assert!(e.to_string().contains("unknown key `times`"), "{e}");
}

/// `numerics.front` enters the id only when it is not the paper's: naming the paper's
/// front keeps every id (files of earlier versions resume), the Hamilton–Jacobi front
/// changes every id (its numbers differ, so an old file recomputes). The first id is
/// pinned to its value: a deliberate change of what enters the id (or of the hash)
/// updates it here, and says so in docs/running.md.
#[test]
fn the_front_enters_the_id_only_when_not_the_papers() {
    let paper = ok(SWEEP);
    let ids: Vec<&str> = paper.runs.iter().map(|r| r.id.as_str()).collect();
    assert_eq!(ids[0], "r9d4a04961629");
    let named = ok(&SWEEP.replace("cells: 64", "cells: 64, front: slope"));
    assert_eq!(
        named.runs.iter().map(|r| r.id.as_str()).collect::<Vec<_>>(),
        ids
    );
    let hj = ok(&SWEEP.replace("cells: 64", "cells: 64, front: hamilton-jacobi"));
    assert!(hj.runs.iter().all(|r| !ids.contains(&r.id.as_str())));
    // So does a time tolerance (the step, and so every number, changes).
    let timed = ok(&SWEEP.replace("cells: 64", "cells: 64, time_tolerance: 1e-4"));
    assert!(timed.runs.iter().all(|r| !ids.contains(&r.id.as_str())));
    assert_eq!(
        hj.runs[0].spec.numerics.front,
        tissuegrowth::numerics::Front::HamiltonJacobi
    );
}

/// `physics.kappa0` enters the id of `concave-smooth` runs (and only theirs).
#[test]
fn kappa0_enters_the_id_of_smooth_law_runs() {
    let smooth = |k: &str| {
        ok(&SWEEP.replace(
            "depletion_rate: [0, 0.1]",
            &format!("depletion_rate: [0, 0.1]\n  secretion_law: concave-smooth\n  kappa0: {k}"),
        ))
    };
    let (a, b) = (smooth("1"), smooth("2"));
    let paper = ok(SWEEP);
    for (x, (y, z)) in a.runs.iter().zip(b.runs.iter().zip(&paper.runs)) {
        assert_ne!(x.id, y.id);
        assert_ne!(x.id, z.id);
    }
}

/// `physics.sensing_length` and `numerics.starting_cells` came after the first layout:
/// each enters the id only away from its default (0, `metric`), so a manifest that
/// writes the default keeps every earlier id.
#[test]
fn sensing_length_and_starting_cells_enter_the_id_only_away_from_their_defaults() {
    let smooth = |extra: &str| {
        ok(&SWEEP.replace(
            "depletion_rate: [0, 0.1]",
            &format!(
                "depletion_rate: [0, 0.1]\n  secretion_law: concave-smooth\n  kappa0: 2{extra}"
            ),
        ))
    };
    let plain = smooth("");
    let zero = smooth("\n  sensing_length: 0");
    let sensed = smooth("\n  sensing_length: 0.2");
    let metric = ok(&SWEEP.replace("cells: 64", "cells: 64, starting_cells: metric"));
    let exact = ok(&SWEEP.replace("cells: 64", "cells: 64, starting_cells: exact"));
    let paper = ok(SWEEP);
    for i in 0..plain.runs.len() {
        assert_eq!(plain.runs[i].id, zero.runs[i].id);
        assert_ne!(plain.runs[i].id, sensed.runs[i].id);
        assert_eq!(param(&sensed, i, "physics.sensing_length"), "0.2");
        assert_eq!(paper.runs[i].id, metric.runs[i].id);
        assert_ne!(paper.runs[i].id, exact.runs[i].id);
        assert_eq!(param(&exact, i, "numerics.starting_cells"), "exact");
    }
    let swept = smooth("\n  sensing_length: [0, 0.1, 0.2]");
    assert_eq!(swept.runs.len(), 3 * plain.runs.len());
}
