//! `scheme: auto` on pore outlines: `curve` where the outline is not star-shaped about its
//! centroid (no `R(θ)` describes it), error-controlled by the same ladder as `kt`'s and
//! meeting its tolerance against a much finer `curve` solve; `kt` where it is star-shaped.
use tissuegrowth::experiment::{parse_manifest, parse_scene};
use tissuegrowth::geometry::Substrate;
use tissuegrowth::numerics::curve::STEPPING;
use tissuegrowth::simulation::{estimate, fronts, run, Numerics, Outcome, RunSpec, Scheme};

const NON_STAR: &str = include_str!("../experiments/outlines/non-star.yaml");

/// A pore of `experiments/outlines/non-star.yaml` under `scheme: auto` with `tolerance`
/// (mm), to `end` days with daily outputs.
fn non_star(label: &str, tolerance: f64, end: f64) -> RunSpec {
    let text = NON_STAR
        .replacen(
            "numerics: {scheme: curve, cells: 512}",
            &format!("numerics: {{scheme: auto, tolerance: {tolerance}}}"),
            1,
        )
        .replacen(
            "time: {end: 21, output_interval: 1}",
            &format!("time: {{end: {end}, output_interval: 1}}"),
            1,
        );
    assert!(
        text.contains("scheme: auto"),
        "the manifest's numerics moved"
    );
    let m = parse_manifest(&text, "experiments/outlines/non-star.yaml").expect("a manifest");
    m.runs
        .into_iter()
        .find(|r| r.label.as_deref() == Some(label))
        .expect("a pore of that label")
        .spec
}

/// The C-shaped pore (an annular sector over 270°) to 10 days, before it closes: `auto`
/// climbs `curve`'s ladder and returns a solve whose true error, its front's largest
/// distance to one on 4 × the points at half the step over the outputs, is within the
/// tolerance and within the estimate. Measured (2026-12-14, `curve` revision 2):
/// differences 2.0e-2, 4.2e-3, 1.5e-3, 2.6e-4 mm from 128 to 2048 points (observed
/// orders 2.27, 1.52, 2.48), 2048 accepted with time 1.7e-4 mm (from 1024 points at
/// safety 0.4), estimate 2.2e-4 against a true error of 8.5e-5 mm. The reference's own
/// error is some 1e-5 (space at second order, a sixteenth of 2048's; time an eighth of
/// the step).
#[test]
fn auto_runs_curve_on_a_pore_that_is_not_star_shaped_and_meets_its_tolerance() {
    let tolerance = 1e-3;
    let s = non_star("c-shape", tolerance, 10.0);
    assert!(matches!(s.substrate, Substrate::Outline(_)));
    // `plan` estimates the ladder of `curve` solves it usually climbs (kt could not build it).
    let cost = estimate(&s);
    assert!(cost.steps.is_finite() && cost.steps >= 1.0, "{cost:?}");
    assert!(cost.cell_updates.is_finite() && cost.cell_updates > 0.0);
    let rec = run(&s);
    let info = rec.auto.clone().expect("auto info");
    println!(
        "C shape, tolerance {tolerance:.0e}: {}\n  {}\n  ladder {}\n  estimate {:.2e}",
        info.choice, info.reason, info.ladder, info.error_estimate
    );
    assert_eq!(rec.numerics.scheme, Scheme::Curve);
    let points = rec.numerics.cells;
    assert!(
        info.choice.starts_with("curve/") && info.choice.contains(&format!("{points} points")),
        "{}",
        info.choice
    );
    assert!(
        info.ladder
            .split(' ')
            .all(|e| e.split(':').nth(1) == Some(STEPPING)),
        "{}",
        info.ladder
    );
    assert!(
        info.met && info.error_estimate <= tolerance,
        "{}",
        info.reason
    );
    assert_eq!(rec.outcome, Outcome::Completed);
    assert_eq!(rec.snapshots.len(), 11);
    assert!(rec.max_cell_error() < 1e-13, "{:.1e}", rec.max_cell_error());
    let mut fine = s.clone();
    fine.numerics = Numerics::new(Scheme::Curve, 4 * points);
    fine.numerics.safety = 0.4;
    let reference = run(&fine);
    assert_eq!(reference.outcome, Outcome::Completed);
    let err = fronts::difference(&rec, &reference);
    println!(
        "  true error {err:.2e} against {} points at safety 0.4",
        4 * points
    );
    assert!(err <= tolerance, "true error {err:.2e} > {tolerance:.0e}");
    assert!(
        err <= info.error_estimate,
        "the estimate {:.2e} misses the true error {err:.2e}",
        info.error_estimate
    );
}

/// An outline that is star-shaped about its centroid is read as a pore shape, and `auto`
/// runs it with `kt` as it did before `curve` could run any outline: the same ladder, the
/// same choice, no `curve` solve.
#[test]
fn a_star_shaped_outline_under_auto_still_runs_kt() {
    let text = "geometry: {shape: outline, points: [[0, 0], [2, 0], [2, 1], [1, 1.6], [0, 1]]}\n\
                physics: {diffusivity: 0.005, depletion_rate: 0}\n\
                numerics: {scheme: auto, tolerance: 1e-3}\n\
                time: {end: 2, output_interval: 1}\n";
    let scene = parse_scene(text, "house.yaml").expect("a scene");
    assert!(matches!(scene.spec.substrate, Substrate::Pore(_)));
    let rec = run(&scene.spec);
    let info = rec.auto.clone().expect("auto info");
    println!("house: {}\n  {}", info.choice, info.ladder);
    assert_eq!(rec.numerics.scheme, Scheme::Kt);
    assert!(
        info.choice.starts_with("kt-hj/imex-ssp2+mc"),
        "{}",
        info.choice
    );
    assert!(!info.reason.contains("curve") && !info.ladder.contains(STEPPING));
    assert!(info.met, "{}", info.reason);
    assert!(rec.snapshots.iter().all(|s| s.component.is_empty()));
}
