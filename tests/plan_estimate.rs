//! `plan`'s estimate of a `scheme: auto` run: the solves its ladder usually runs, which
//! cost at least its first solve and at most every grid of the ladder. Structure only:
//! no timings (the seconds are the cell updates at a fixed rate).
use tissuegrowth::experiment::parse_manifest;
use tissuegrowth::simulation::auto::{ladder_solves, Climb, USUAL_DOUBLINGS};
use tissuegrowth::simulation::{estimate, ladder_estimate, RunSpec, Scheme};

/// A trench, a polygon pore, a circle (uniform) and the hourglass of
/// experiments/outlines/non-star.yaml (not star-shaped: `curve`), at a tolerance.
fn scenes(tolerance: f64, law: &str) -> Vec<RunSpec> {
    let text = format!(
        "name: scenes
geometry:
  - {{shape: cosine, mean: 2, amplitude: 0.5, wavenumber: 3}}
  - {{shape: square, perimeter: 9}}
  - {{shape: circle, radius: 1}}
  - {{shape: outline, points: [[0, 0], [1, 0], [1, 0.4], [1.4, 0.4], [1.4, 0], [2.4, 0], [2.4, 1], [1.4, 1], [1.4, 0.6], [1, 0.6], [1, 1], [0, 1]]}}
physics: {{diffusivity: 0.005, depletion_rate: 0, secretion_law: {law}}}
numerics: {{scheme: auto, tolerance: {tolerance}}}
time: {{end: 10, output_interval: 1}}
"
    );
    let m = parse_manifest(&text, "scenes.yaml").expect("a manifest");
    m.runs.into_iter().map(|r| r.spec).collect()
}

fn grids(s: &RunSpec, climb: Climb) -> Vec<usize> {
    ladder_solves(s, climb)
        .iter()
        .map(|s| s.numerics.cells)
        .collect()
}

#[test]
fn an_auto_runs_estimate_lies_between_its_first_solve_and_its_whole_ladder() {
    for s in scenes(1e-3, "constant") {
        let (first, usual, last) = (
            ladder_estimate(&s, Climb::First),
            ladder_estimate(&s, Climb::Usual),
            ladder_estimate(&s, Climb::Last),
        );
        assert_eq!(estimate(&s), usual, "plan's estimate is the usual ladder's");
        for e in [first, usual, last] {
            assert!(e.seconds > 0.0 && e.seconds.is_finite(), "{e:?}");
            assert!(e.steps >= 1.0 && e.cell_updates > 0.0, "{e:?}");
        }
        assert!(
            first.seconds < usual.seconds && usual.seconds < last.seconds,
            "{first:?} {usual:?} {last:?}"
        );
        // The first solve is the ladder's start grid, estimated as a fixed run of it.
        let start = &ladder_solves(&s, Climb::First)[0];
        assert!(!start.numerics.scheme.is_auto());
        assert_eq!(estimate(start), first);
        // The usual ladder: its grid doubled (one doubling on the uniform circle), then the
        // time check on the grid below the accepted one at half the step.
        let g = grids(&s, Climb::Usual);
        let doublings = if s.substrate.symmetry() == tissuegrowth::geometry::Symmetry::Any {
            1
        } else {
            USUAL_DOUBLINGS
        };
        let accepted = g[0] << doublings;
        let mut want: Vec<usize> = (0..=doublings).map(|d| g[0] << d).collect();
        want.push(accepted / 2);
        assert_eq!(g, want, "{:?}", s.substrate);
        let check = ladder_solves(&s, Climb::Usual).pop().unwrap();
        assert_eq!(check.numerics.safety, 0.5 * start.numerics.safety);
        // The whole ladder goes to its last grid and both halvings of the step there.
        let all = grids(&s, Climb::Last);
        let top = *all.last().unwrap();
        assert!(
            2 * top
                > if start.numerics.scheme == Scheme::Curve {
                    8192
                } else {
                    32768
                }
        );
        assert!(all.ends_with(&[top / 2, top, top]), "{all:?}");
    }
}

#[test]
fn a_tighter_tolerance_climbs_further_and_a_flickering_law_stops_at_the_first_solve() {
    let (loose, tight) = (scenes(1e-3, "constant"), scenes(1e-4, "constant"));
    for (a, b) in loose.iter().zip(&tight) {
        let (ga, gb) = (grids(a, Climb::Usual), grids(b, Climb::Usual));
        if a.substrate.symmetry() == tissuegrowth::geometry::Symmetry::Any {
            assert_eq!(ga, gb, "a uniform scene has no spatial error to refine");
        } else {
            // A tenth of the tolerance: log2(10) more doublings at first order, up to
            // the ladder's last grid.
            let (top, accepted) = (*grids(b, Climb::Last).last().unwrap(), ga[ga.len() - 2]);
            assert_eq!(gb[gb.len() - 2], (accepted << 3).min(top), "{ga:?} {gb:?}");
            assert!(estimate(b).seconds > estimate(a).seconds);
        }
    }
    // Under the concave-only law a scene that is not uniform flickers, and auto returns
    // its first solve; the uniform circle still climbs one grid.
    for s in scenes(1e-3, "concave-only") {
        let uniform = s.substrate.symmetry() == tissuegrowth::geometry::Symmetry::Any;
        assert_eq!(grids(&s, Climb::Usual).len(), if uniform { 3 } else { 1 });
    }
    // A fixed method has no ladder.
    let mut fixed = loose[0].clone();
    fixed.numerics.scheme = Scheme::Kt;
    assert!(ladder_solves(&fixed, Climb::Usual).is_empty());
}
