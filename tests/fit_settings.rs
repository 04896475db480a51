//! A manifest's `fit:` section: what it sets, and bad settings refused with the file, the
//! line and the key, before anything runs. The section is no run's parameter: it leaves
//! every run id as it was.
use tissuegrowth::experiment::{parse_manifest, SceneError};
use tissuegrowth::fit::settings::{from_manifest, Bounded, Free, Objective, Scale, Settings};

const GRID: &str = "\
name: grid
geometry: {shape: circle, radius: 0.5}
physics:
  depletion_rate: [0.05, 0.1]
  diffusivity: 1e-4
numerics: {scheme: kt, cells: 64}
time: {end: 7, output_times: [7]}
";

const FIT: &str = "\
fit:
  objective: epsilon
  free:
    depletion_rate: {lower: 0.02, upper: 0.3}
    diffusivity:
      lower: 1e-6
      upper: 1e-2
      scale: log
    v0: {lower: 0.004, upper: 0.064, scale: log}
";

fn settings(text: &str) -> Result<Settings, SceneError> {
    let m = parse_manifest(text, "m.yaml").expect("the runs parse");
    from_manifest(&m)
}

#[test]
fn the_section_sets_the_objective_and_the_free_parameters() {
    let s = settings(&format!("{GRID}{FIT}")).unwrap();
    assert_eq!(s.objective, Objective::Epsilon);
    let b = |f, l, u, sc| Bounded::new(f, l, u, sc).unwrap();
    assert_eq!(
        s.free,
        Some(vec![
            b(Free::DepletionRate, 0.02, 0.3, Scale::Linear),
            b(Free::Diffusivity, 1e-6, 1e-2, Scale::Log),
            b(Free::V0, 0.004, 0.064, Scale::Log),
        ])
    );
    // Without one: the likelihood, the grid's parameters.
    assert_eq!(settings(GRID).unwrap(), Settings::default());
    assert_eq!(Settings::default().objective, Objective::Likelihood);
}

#[test]
fn the_section_changes_no_run_id() {
    let plain = parse_manifest(GRID, "m.yaml").unwrap();
    let with = parse_manifest(&format!("{GRID}{FIT}"), "m.yaml").unwrap();
    let ids = |m: &tissuegrowth::experiment::Manifest| {
        m.runs.iter().map(|r| r.id.clone()).collect::<Vec<_>>()
    };
    assert_eq!(ids(&plain), ids(&with));
}

/// The error names `key`, sits on `line` of m.yaml, and its text has each of `words`.
fn refused(fit: &str, key: &str, line: usize, words: &[&str]) {
    let text = format!("{GRID}{fit}");
    let e = settings(&text).expect_err("bad settings");
    let shown = e.to_string();
    assert_eq!(e.key, key, "{shown}");
    assert_eq!(e.position.map(|p| p.0), Some(line), "{shown}");
    assert!(shown.starts_with(&format!("m.yaml:{line}:")), "{shown}");
    for w in words {
        assert!(shown.contains(w), "`{w}` missing from: {shown}");
    }
}

#[test]
fn bad_settings_are_refused_with_file_line_and_key() {
    // GRID has 7 lines: `fit:` is line 8.
    refused(
        "fit:\n  free:\n    kf0: {lower: 1, upper: 2}\n",
        "fit.free.kf0",
        10,
        &[
            "unknown free parameter \"kf0\"",
            "depletion_rate, diffusivity or v0",
        ],
    );
    refused(
        "fit:\n  free:\n    depletion_rate: {lower: 0.3, upper: 0.3}\n",
        "fit.free.depletion_rate.upper",
        10,
        &["upper bound 0.3 must be above the lower bound 0.3"],
    );
    refused(
        "fit:\n  free:\n    diffusivity:\n      lower: 0\n      upper: 1e-2\n      scale: log\n",
        "fit.free.diffusivity.lower",
        11,
        &["log scale needs bounds > 0"],
    );
    refused(
        "fit:\n  free:\n    v0: {lower: -1, upper: 2}\n",
        "fit.free.v0.lower",
        10,
        &["v0 must be > 0"],
    );
    refused(
        "fit:\n  free:\n    v0: {lower: 0.01, upper: 0.02, scale: cubic}\n",
        "fit.free.v0.scale",
        10,
        &["unknown scale \"cubic\"; expected linear or log"],
    );
    refused(
        "fit:\n  free:\n    v0: {lower: 0.01}\n",
        "fit.free.v0",
        10,
        &["missing key `upper`"],
    );
    refused(
        "fit:\n  free:\n    v0: {lower: 0.01, upper: a lot}\n",
        "fit.free.v0.upper",
        10,
        &["expected a number"],
    );
    refused(
        "fit:\n  free:\n    v0: {lower: 0.01, upper: 0.02, step: 1}\n",
        "fit.free.v0.step",
        10,
        &["unknown key `step`"],
    );
    refused(
        "fit:\n  objective: chi2\n",
        "fit.objective",
        9,
        &["unknown objective \"chi2\"; expected epsilon or likelihood"],
    );
    refused(
        "fit:\n  method: nm\n",
        "fit.method",
        9,
        &["unknown key `method`"],
    );
    refused("fit: [v0]\n", "fit", 8, &["expected a mapping"]);
}
