//! A manifest's `fit:` section: what it sets, and bad settings refused with the file, the
//! line and the key, before anything runs. The section is no run's parameter: it leaves
//! every run id as it was.
use tissuegrowth::experiment::{parse_manifest, SceneError};
use tissuegrowth::fit::settings::{
    from_manifest, split, Bounded, Free, Objective, Scale, Settings,
};
use tissuegrowth::measured::{AreaPoint, Measurements, Trace};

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

#[test]
fn the_section_sets_the_profiles_and_the_held_out_day() {
    let s = settings(&format!(
        "{GRID}fit:\n  profile: {{points: 21}}\n  hold_out:\n    day: 14\n"
    ))
    .unwrap();
    assert_eq!(s.profile_points, 21);
    let h = s.hold_out.expect("a held-out day");
    assert_eq!(
        (h.day, h.file.as_str(), h.position),
        (14.0, "m.yaml", Some((11, 5)))
    );
    // Without: 15 points, nothing held out; 0 points asks for no profile.
    assert_eq!(Settings::default().profile_points, 15);
    assert_eq!(Settings::default().hold_out, None);
    let s = settings(&format!("{GRID}fit:\n  profile: {{points: 0}}\n")).unwrap();
    assert_eq!(s.profile_points, 0);
}

#[test]
fn bad_profile_and_hold_out_settings_are_refused_with_file_line_and_key() {
    refused(
        "fit:\n  profile: {points: 3}\n",
        "fit.profile.points",
        9,
        &["at least 5 points (or 0 for none), got 3"],
    );
    refused(
        "fit:\n  profile: {points: many}\n",
        "fit.profile.points",
        9,
        &["expected a whole number of points"],
    );
    refused(
        "fit:\n  profile: {step: 0.1}\n",
        "fit.profile.step",
        9,
        &["unknown key `step`; expected one of points"],
    );
    refused(
        "fit:\n  profile: 15\n",
        "fit.profile",
        9,
        &["expected {points: …}"],
    );
    refused(
        "fit:\n  hold_out:\n    day: -7\n",
        "fit.hold_out.day",
        10,
        &["expected a day ≥ 0, got -7"],
    );
    refused(
        "fit:\n  hold_out: {shape: circle}\n",
        "fit.hold_out.shape",
        9,
        &["unknown key `shape`; expected one of day"],
    );
}

fn measured(days: &[f64]) -> Measurements {
    Measurements {
        areas: days
            .iter()
            .enumerate()
            .map(|(i, &day)| AreaPoint {
                shape: "circle".into(),
                day,
                area: 0.1,
                line: i + 2,
            })
            .collect(),
        traces: vec![Trace {
            shape: "circle".into(),
            day: 14.0,
            points: vec![[0.0, 0.0]; 8],
            line: 2,
        }],
        areas_file: "areas.csv".into(),
        areas_text: String::new(),
        interface_file: "interface.csv".into(),
        interface_text: String::new(),
    }
}

#[test]
fn a_held_out_day_splits_the_data_or_is_refused_where_it_was_set() {
    let s = settings(&format!("{GRID}fit:\n  hold_out: {{day: 14}}\n")).unwrap();
    let h = s.hold_out.unwrap();
    let (fitted, held) = split(measured(&[7.0, 14.0]), &h).unwrap();
    assert_eq!(
        fitted.areas.iter().map(|a| a.day).collect::<Vec<_>>(),
        [7.0]
    );
    assert!(
        fitted.traces.is_empty(),
        "the day's interfaces are held out too"
    );
    assert_eq!(held.len(), 1);
    assert_eq!((held[0].day, held[0].line), (14.0, 3));
    // No area on the day: refused at the manifest's key, with the data's days.
    let e = split(measured(&[7.0, 21.0]), &h).unwrap_err().to_string();
    assert!(
        e.starts_with("m.yaml:9:")
            && e.contains("key `fit.hold_out.day`")
            && e.contains(
                "no measured area of areas.csv is on day 14 to hold out (its days: 7, 21)"
            ),
        "{e}"
    );
    // Nothing left to fit.
    let e = split(measured(&[14.0]), &h).unwrap_err().to_string();
    assert!(
        e.contains("leaves no measured area or traced interface to fit"),
        "{e}"
    );
}

#[test]
fn refine_sets_the_correction_and_bad_values_are_refused_with_file_line_and_key() {
    let s = settings(&format!("{GRID}fit:\n  refine: 4\n")).unwrap();
    assert_eq!(s.refine, 4);
    // Without: no correction.
    assert_eq!(Settings::default().refine, 1);
    for bad in ["0", "17", "2.5", "fine"] {
        refused(
            &format!("fit:\n  refine: {bad}\n"),
            "fit.refine",
            9,
            &["expected a whole factor of cells from 1 (no correction) to 16"],
        );
    }
    refused(
        "fit:\n  objective: epsilon\n  refine: 2\n",
        "fit.refine",
        10,
        &["corrects the likelihood's residuals: it needs `objective: likelihood`"],
    );
}
