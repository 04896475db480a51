//! `curve` through changes of topology: a void that pinches into two goes on as two,
//! each closing on its own; every event is recorded, and the balances of cells and of
//! tissue area hold across them.

use tissuegrowth::experiment::parse_scene;
use tissuegrowth::numerics::{FrontEvent, FrontEventKind};
use tissuegrowth::simulation::{run, Outcome, RunRecord};

/// Two 1 mm squares joined by a neck 0.2 mm wide and 0.4 mm long.
const HOURGLASS: &str = "[[0, 0], [1, 0], [1, 0.4], [1.4, 0.4], [1.4, 0], [2.4, 0], [2.4, 1], [1.4, 1], [1.4, 0.6], [1, 0.6], [1, 1], [0, 1]]";

/// The same neck between a 1 mm square and a 0.8 mm one: the two voids close apart
/// (the symmetric hourglass's close together, in one step).
const LOPSIDED: &str = "[[0, 0], [1, 0], [1, 0.4], [1.4, 0.4], [1.4, 0.1], [2.2, 0.1], [2.2, 0.9], [1.4, 0.9], [1.4, 0.6], [1, 0.6], [1, 1], [0, 1]]";

fn hourglass(cells: usize, d: f64, a: f64, end: f64, every: f64) -> RunRecord {
    pore(HOURGLASS, cells, d, a, end, every)
}

fn pore(points: &str, cells: usize, d: f64, a: f64, end: f64, every: f64) -> RunRecord {
    let text = format!(
        "geometry: {{shape: outline, points: {points}}}\n\
         physics: {{diffusivity: {d}, depletion_rate: {a}}}\n\
         numerics: {{scheme: curve, cells: {cells}}}\n\
         time: {{end: {end}, output_interval: {every}}}\n"
    );
    let scene = parse_scene(&text, "hourglass.yaml").expect("a scene");
    run(&scene.spec)
}

/// `kf ∫₀ᵗ N ds` in closed form from the events: the cells on the interface are
/// `N0 e^{−As}` less each event's cells, decayed from its time.
fn produced(rec: &RunRecord, kf: f64, a: f64, t: f64) -> f64 {
    let integral = |from: f64| {
        let span = (t - from).max(0.0);
        if a == 0.0 {
            span
        } else {
            -(-a * span).exp_m1() / a
        }
    };
    let lost: f64 = rec
        .events
        .iter()
        .filter(|e| e.time <= t)
        .map(|e| e.cells * integral(e.time))
        .sum();
    kf * (rec.n0 * integral(0.0) - lost)
}

/// `A_T` against `kf ∫ N dt + Σ area` at every output: the largest relative gap.
fn area_law(rec: &RunRecord, kf: f64, a: f64) -> f64 {
    rec.series
        .time
        .iter()
        .zip(&rec.series.tissue_area)
        .filter(|(t, _)| **t > 0.0)
        .map(|(&t, &at)| {
            let jumps: f64 = rec
                .events
                .iter()
                .filter(|e| e.time <= t)
                .map(|e| e.area)
                .sum();
            let want = produced(rec, kf, a, t) + jumps;
            (at - want).abs() / want
        })
        .fold(0.0, f64::max)
}

fn kinds(events: &[FrontEvent]) -> Vec<FrontEventKind> {
    events.iter().map(|e| e.kind).collect()
}

/// The neck's flat sides meet first; the run goes on with the two squares, the smaller
/// void closes first and is dropped, and the run ends `pore_closed` when the last one
/// closes.
#[test]
fn an_hourglass_pinches_into_two_voids_that_close_one_by_one() {
    let a = 0.05;
    let rec = pore(LOPSIDED, 480, 0.001, a, 30.0, 0.25);
    for e in &rec.events {
        println!(
            "{:?} at {:.6} d, ({:.4}, {:.4}) mm: {:.3e} cells, area {:.3e} mm²",
            e.kind, e.time, e.x, e.y, e.cells, e.area
        );
    }
    println!(
        "hourglass: {:?} at {:.4} d ({} steps), N balance {:.1e}, area law {:.1e}",
        rec.outcome,
        rec.outcome_time,
        rec.status.steps,
        rec.max_cell_error(),
        area_law(&rec, 1.0, a)
    );
    assert_eq!(rec.outcome, Outcome::PoreClosed, "{}", rec.detail);
    assert_eq!(
        kinds(&rec.events),
        [FrontEventKind::Pinch, FrontEventKind::Closed]
    );
    let pinch = rec.events[0];
    // The neck is 0.2 mm across and its flat sides move at v0 e^(−At) at most
    // (v0 = 0.016 mm/day), so they meet when v0 (1 − e^(−At))/A = 0.1 mm or later.
    let earliest = -(1.0 - 0.1 * a / 0.016f64).ln() / a;
    assert!(
        pinch.time > earliest && pinch.time < earliest + 0.5,
        "{} (earliest {earliest})",
        pinch.time
    );
    assert!((pinch.y - 0.5).abs() < 1e-3, "{:?}", pinch);
    assert!(pinch.x > 1.0 && pinch.x < 1.4, "{:?}", pinch);
    // Two voids between the events, one after.
    for snap in &rec.snapshots {
        let voids = snap.component.iter().copied().max().unwrap_or(0) + 1;
        let want = if snap.t < pinch.time {
            1
        } else if snap.t < rec.events[1].time {
            2
        } else {
            1
        };
        assert_eq!(voids, want, "t = {}", snap.t);
        assert_eq!(snap.x.len(), 480);
        assert!(snap.x.iter().all(|v| v.is_finite()), "no padding needed");
    }
    assert!(rec.max_cell_error() < 1e-10, "{:.1e}", rec.max_cell_error());
    assert!(area_law(&rec, 1.0, a) < 1e-8);
}

/// The pinch time converges as the points double: the hourglass at 240, 480, 960 and
/// 1920 points (D = 1e-3, A = 0). Measured: 6.3976, 6.3827, 6.3744, 6.3728 days, the
/// differences 1.5e-2, 8.2e-3, 1.7e-3 (orders 0.86 and 2.3: the pinch is where the
/// neck's sides are flattest, between the fans its mouths' corners open into, which
/// the points resolve at first to second order); the two finest 0.03 % apart.
#[test]
fn the_pinch_time_converges() {
    let times: Vec<f64> = [240, 480, 960, 1920]
        .iter()
        .map(|&n| {
            let rec = hourglass(n, 0.001, 0.0, 7.0, 7.0);
            let pinch = rec.events.first().expect("the neck pinches before 7 days");
            assert_eq!(pinch.kind, FrontEventKind::Pinch);
            assert!(rec.max_cell_error() < 1e-12, "{:.1e}", rec.max_cell_error());
            pinch.time
        })
        .collect();
    let diffs: Vec<f64> = times.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
    println!("pinch times {times:.6?}, successive differences {diffs:?}");
    for w in diffs.windows(2) {
        assert!(w[1] < w[0], "{diffs:?}");
    }
    // At least first order over the three doublings, and the finest within 2.5e-3 days.
    assert!(diffs[2] < 0.25 * diffs[0], "{diffs:?}");
    assert!(diffs[2] < 2.5e-3, "{diffs:?}");
}
