//! The text each command prints: plan tables, run and sweep summaries, the check and
//! fit reports.

use tissuegrowth::experiment::registry;
use tissuegrowth::experiment::{Grid, Manifest};
use tissuegrowth::fit::settings::{Free, Objective, Settings};
use tissuegrowth::fit::ErrorMap;
use tissuegrowth::measured::{Estimate, IntervalEnd, Profile, Uncertainty};
use tissuegrowth::runner::Report;
use tissuegrowth::simulation::auto::{ladder_solves, Climb, USUAL_DOUBLINGS, USUAL_TOLERANCE};
use tissuegrowth::simulation::{estimate, ladder_estimate, Outcome, SchemeName};
use tissuegrowth::store::check::RunCheck;
use tissuegrowth::store::{Series, StoredRun};

/// The `fit` report: the grid's minimisers, how α was set, what was left out, the map of
/// the objective, and the estimate.
pub(super) fn fit_summary(
    m: &Manifest,
    rep: &Report,
    map: &ErrorMap,
    estimate: Option<&Estimate>,
    uncertainty: Option<&Uncertainty>,
    settings: &Settings,
    out: &std::path::Path,
) -> String {
    let objective = settings.objective;
    let (na, nd) = (map.depletion_rate.len(), map.diffusivity.len());
    let mut s = format!(
        "fit          {}: {na} × {nd} grid (A × D), shapes {}, {} runs ({} computed, {} reused)\n",
        m.name,
        map.shapes.join(" "),
        rep.total,
        rep.computed,
        rep.reused
    );
    s += &format!(
        "interfaces   {}\n",
        map.interfaces
            .iter()
            .map(|(sh, d)| format!("{sh} day {d}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    s += &format!("alpha        {:.4} mm^-3 ({})\n", map.alpha, map.alpha_rule);
    s += &format!("kappa window {} mm\n", map.kappa_window);
    s += &excluded_line(map);
    s += &minima(map);
    s += &match objective {
        Objective::Epsilon => table(map, &map.epsilon, map.best, "eps"),
        Objective::Likelihood => table(
            map,
            &map.neg2_log_likelihood,
            map.best_likelihood,
            "-2 log L",
        ),
    };
    if let Some(e) = estimate {
        s += &estimate_lines(e);
        if m.runs
            .iter()
            .any(|r| r.spec.physics.secretion_law == tissuegrowth::model::SecretionLaw::ConcaveOnly)
        {
            s += "  note           the concave-only law's answer moves with the time step on straight sides: the estimate is rough at the scale it resolves (docs/fitting.md)\n";
        }
        if objective == Objective::Epsilon && settings.profile_points > 0 {
            s += "  intervals      none: eps is not a likelihood, so no chi-square threshold applies (objective likelihood for profiles)\n";
        }
    }
    if let Some(u) = uncertainty {
        s += &uncertainty_lines(u);
    }
    s += &format!("output       {} (group /fit)\n", out.display());
    s
}

/// The estimate: each free parameter with its range, the fixed ones, the objective and
/// the noise levels, and how the search went.
fn estimate_lines(e: &Estimate) -> String {
    let mut s = format!(
        "estimate     minimising {} from the grid's best point\n",
        e.objective
    );
    for f in &e.free {
        // On a bound the data would have it beyond: say so, it is no interior minimum.
        let bound = if f.value == f.lower {
            ", AT ITS LOWER BOUND"
        } else if f.value == f.upper {
            ", AT ITS UPPER BOUND"
        } else {
            ""
        };
        s += &format!(
            "  {:<14} = {:.6e} {} (start {:.6e}; free in [{:?}, {:?}], {} scale{bound})\n",
            f.name, f.value, f.unit, f.start, f.lower, f.upper, f.scale
        );
    }
    let fixed: Vec<String> = Free::ALL
        .iter()
        .filter(|f| !e.free.iter().any(|x| x.name == f.name()))
        .map(|&f| {
            let v = match f {
                Free::DepletionRate => e.depletion_rate,
                Free::Diffusivity => e.diffusivity,
                Free::V0 => e.v0,
            };
            format!("{} = {v} {}", f.name(), f.unit())
        })
        .collect();
    if !fixed.is_empty() {
        s += &format!("  fixed          {}\n", fixed.join(", "));
    }
    s += &format!(
        "  objective      {:.6e} (grid's best point {:.6e}); -2 log L = {:.6e}, eps = {:.6e}\n",
        e.value, e.start_value, e.neg2_log_likelihood, e.epsilon
    );
    s += &format!(
        "  noise          sigma_area = {:.3e} mm^2, sigma_front = {:.3e} mm (maximum likelihood)\n",
        e.sigma_area, e.sigma_distance
    );
    s += &format!(
        "  search         {} parameter points run, {}, {:.2} s\n",
        e.evaluations,
        if e.converged {
            "converged"
        } else {
            "NOT converged (evaluation budget spent)"
        },
        e.seconds
    );
    if let Some(c) = &e.correction {
        let before: Vec<String> = e
            .free
            .iter()
            .zip(&c.uncorrected)
            .map(|(f, v)| format!("{} = {v:.6e}", f.name))
            .collect();
        s += &format!(
            "  corrected      to runs of {}x the cells, {} rounds: points moved {:.2e} mm rms, {:.2e} at most; areas {:.2e} mm^2 at most; before it {}\n",
            c.factor,
            c.rounds,
            c.rms_distance,
            c.max_distance,
            c.max_area,
            before.join(", ")
        );
    }
    s
}

/// `v` to `digits` significant digits: plain between 1e-3 and 1e4, else in e-notation.
fn sig(v: f64, digits: usize) -> String {
    if !v.is_finite() || v == 0.0 {
        return format!("{v}");
    }
    let e = v.abs().log10().floor() as i32;
    if (-3..4).contains(&e) {
        let decimals = (digits as i32 - 1 - e).max(0) as usize;
        format!("{v:.decimals$}")
    } else {
        format!("{v:.*e}", digits.saturating_sub(1))
    }
}

/// Significant digits that resolve a tenth of an interval's width at `v` (at least 2).
fn digits_for(v: f64, width: f64) -> usize {
    if !(width.is_finite() && width > 0.0 && v != 0.0) {
        return 3;
    }
    ((v.abs() / width).log10().ceil() as i64 + 2).clamp(2, 8) as usize
}

/// `A = 0.31 1/day [0.27, 0.36]`, an open end said as such.
pub(super) fn interval_line(p: &Profile) -> String {
    let width = p.upper.value() - p.lower.value();
    let width = if width.is_finite() {
        width
    } else {
        [p.lower.value(), p.upper.value()]
            .iter()
            .filter(|v| v.is_finite())
            .map(|v| 2.0 * (v - p.estimate).abs())
            .fold(f64::NAN, f64::min)
    };
    let n = digits_for(p.estimate, width);
    let end = |e: IntervalEnd, side: &str| match e {
        IntervalEnd::At(v) => sig(v, n),
        IntervalEnd::Open {
            at_bound: true,
            last,
        } => {
            format!("open: within the threshold up to its {side} bound {last}")
        }
        IntervalEnd::Open {
            at_bound: false,
            last,
        } => {
            format!(
                "open: within the threshold as far as the profile went, {}",
                sig(last, n)
            )
        }
    };
    format!(
        "{} = {} {} [{}, {}]",
        p.symbol,
        sig(p.estimate, n),
        p.unit,
        end(p.lower, "lower"),
        end(p.upper, "upper")
    )
}

/// The intervals, the held-out predictions and how the runs were reused.
fn uncertainty_lines(u: &Uncertainty) -> String {
    let mut s = String::new();
    if !u.profiles.is_empty() {
        s += &format!(
            "intervals    95 % profile likelihood (-2 log L within {:.3} of its minimum {:.6e})\n",
            u.threshold, u.minimum
        );
        for p in &u.profiles {
            s += &format!(
                "  {}   ({} points, {} parameter points run)\n",
                interval_line(p),
                p.values.len(),
                p.evaluations
            );
            if p.returns_below {
                s += &format!(
                    "  note           {}'s profile falls below the threshold again outside its interval: it is rough (or has another minimum), and the interval's ends are its first crossings, not to be trusted as they stand\n",
                    p.symbol
                );
            }
        }
        if u.minimum < u.estimate_value {
            s += &format!(
                "  note           a profile found -2 log L = {:.6e}, {:.3e} below the estimate's: the search stopped short of the optimum\n",
                u.minimum,
                u.estimate_value - u.minimum
            );
        }
    }
    if let Some(p) = &u.prediction {
        let inside = p.rows.iter().filter(|r| r.inside()).count();
        s += &format!(
            "held out     day {}: {} of {} measured areas inside their 95 % prediction intervals (band over {} parameter sets, +/- {:.3} sigma_area = {:.3e} mm^2; tissue area A_T, the void area being the pore's area minus it)\n",
            p.day,
            inside,
            p.rows.len(),
            p.parameter_sets,
            p.z,
            p.sigma_area
        );
        for r in &p.rows {
            s += &format!(
                "  {:<14} A_T measured {:.5} predicted {:.5} [{:.5}, {:.5}] prediction [{:.5}, {:.5}] mm^2{}\n",
                r.shape,
                r.measured,
                r.at_estimate,
                r.confidence.0,
                r.confidence.1,
                r.prediction.0,
                r.prediction.1,
                if r.inside() { "" } else { "  OUTSIDE" }
            );
        }
    }
    s += &format!(
        "runs         {} pore runs asked for by the estimate, profiles and predictions: {} made, {} from the cache; uncertainty {:.2} s\n",
        u.runs_asked, u.runs_computed, u.cache_hits, u.seconds
    );
    s
}

/// How many grid points were left out, by reason; nothing when none was.
fn excluded_line(map: &ErrorMap) -> String {
    use tissuegrowth::fit::objective::Excluded;
    let excluded: Vec<u8> = map.excluded.iter().copied().filter(|&c| c != 0).collect();
    if excluded.is_empty() {
        return String::new();
    }
    let mut parts = Vec::new();
    for e in [Excluded::Closed, Excluded::Failed, Excluded::Missing] {
        let n = excluded.iter().filter(|&&c| c == e.code()).count();
        if n > 0 {
            parts.push(format!("{n} {}", e.name()));
        }
    }
    format!(
        "excluded     {} of {} grid points: {}\n",
        excluded.len(),
        map.depletion_rate.len() * map.diffusivity.len(),
        parts.join("; ")
    )
}

/// The minimiser of ε, with its two parts, and the minimisers of each part alone.
fn minima(map: &ErrorMap) -> String {
    let at = |b: Option<(usize, usize)>| {
        b.map_or("none".to_string(), |(i, j)| {
            format!(
                "A = {} /day, D = {:.4e} mm^2/day (ln D = {:.2})",
                map.depletion_rate[i],
                map.diffusivity[j],
                map.diffusivity[j].ln()
            )
        })
    };
    let mut s = format!("minimum      {}", at(map.best));
    if let Some(b) = map.best {
        s += &format!(
            ", eps = {:.4e} (alpha eps_pta = {:.4e}, eps_kappa = {:.4e})",
            map.at(&map.epsilon, b),
            map.alpha * map.at(&map.epsilon_pta, b),
            map.at(&map.epsilon_kappa, b)
        );
    }
    s += "\n";
    s += &format!("  eps_pta alone   {}\n", at(map.best_pta));
    s += &format!("  eps_kappa alone {}\n", at(map.best_kappa));
    s += &format!(
        "  likelihood      {}{}\n",
        at(map.best_likelihood),
        map.best_likelihood.map_or(String::new(), |b| format!(
            ", -2 log L = {:.4e} ({} areas, {} traced points)",
            map.at(&map.neg2_log_likelihood, b),
            map.n_area,
            map.n_distance
        ))
    );
    s
}

/// `values` (named `what`) over the grid, one row per A; `best` marked.
fn table(map: &ErrorMap, values: &[f64], best: Option<(usize, usize)>, what: &str) -> String {
    let mut s =
        format!("{what} over A (rows) and D (columns); * marks the minimum, - an excluded point\n");
    s += &format!("{:>10}", "A \\ D");
    for d in &map.diffusivity {
        s += &format!(" {d:>10.3e}");
    }
    s += "\n";
    for (i, a) in map.depletion_rate.iter().enumerate() {
        s += &format!("{a:>10.4}");
        for j in 0..map.diffusivity.len() {
            let v = map.at(values, (i, j));
            let mark = if best == Some((i, j)) { "*" } else { " " };
            if v.is_finite() {
                s += &format!(" {v:>9.3e}{mark}");
            } else {
                s += &format!(" {:>9} ", "-");
            }
        }
        s += "\n";
    }
    s
}

/// The `check` report and whether everything is within bounds.
pub(super) fn check(file: &std::path::Path, checks: &[RunCheck], bound: f64) -> (String, bool) {
    let runs = checks;
    let worst =
        checks
            .iter()
            .map(|c| c.cell_error)
            .fold(0.0f64, |m, e| if e > m || e.is_nan() { e } else { m });
    let mut s = format!(
        "{}: {} runs, worst cell-number error {worst:.3e} (bound {bound:.1e})\n",
        file.display(),
        runs.len()
    );
    s += &format!("  {:13}  {:16}  {:>11}\n", "run", "outcome", "cell error");
    for c in checks {
        s += &format!("  {:13}  {:16}  {:>11.3e}\n", c.id, c.outcome, c.cell_error);
    }
    let mut bad = 0;
    for c in checks {
        let mut lines = Vec::new();
        if c.failed() {
            lines.push(format!(
                "failed: {} at t = {:.6} day ({})",
                c.outcome, c.outcome_time, c.detail
            ));
        } else if c.outcome != Outcome::Completed.name() {
            lines.push(format!(
                "ended early: {} at t = {:.6} day ({})",
                c.outcome, c.outcome_time, c.detail
            ));
        }
        if c.cell_error > bound {
            lines.push(format!(
                "cell-number error {:.3e} exceeds {bound:.1e}",
                c.cell_error
            ));
        }
        for p in &c.problems {
            lines.push(format!("inconsistent: {p}"));
        }
        let is_bad = c.failed() || c.cell_error > bound || !c.problems.is_empty();
        bad += usize::from(is_bad);
        for l in lines {
            s += &format!("  {}  {l}\n", c.id);
        }
    }
    s += &if bad == 0 {
        "result: ok\n".to_string()
    } else {
        format!(
            "result: FAILED ({bad} of {} runs out of bounds)\n",
            runs.len()
        )
    };
    (s, bad == 0)
}

/// Seconds as the plan prints them: two decimals, or two digits where that shows 0.00.
fn secs(x: f64) -> String {
    if x >= 0.01 || x == 0.0 {
        format!("{x:.2}")
    } else {
        format!("{x:.2e}")
    }
}

/// The plan of `g`'s runs, handed to `out` a few hundred lines at a time as each run is
/// built, so that a plan of any size holds one run.
pub(super) fn plan(m: &Grid, out: &mut dyn FnMut(&str)) {
    /// Bytes of text gathered before they are handed on.
    const CHUNK: usize = 64 << 10;
    let mut s = format!("{}: {} runs", m.name, m.len());
    if !m.axes.is_empty() {
        let axes: Vec<String> = m
            .axes
            .iter()
            .map(|a| format!("{} ({})", a.key, a.len))
            .collect();
        s += &format!(" over {}", axes.join(" × "));
    }
    s += "\n";
    let varying: Vec<&str> = m
        .axes
        .iter()
        .flat_map(|a| a.sets.iter().map(String::as_str))
        .collect();
    s += &format!(
        "{:>5}  {:13}  {:9}  {:>10}  {:>11}  {:>9}  parameters\n",
        "#", "id", "scheme", "cells", "est. steps", "est. s"
    );
    let mut total = 0.0;
    // The auto runs' least and most: their first solves, and every grid of their ladders.
    let (mut autos, mut fewest, mut most) = (0, 0.0, 0.0);
    for i in 0..m.len() {
        if s.len() >= CHUNK {
            out(&s);
            s.clear();
        }
        let r = &m.planned(i);
        let e = estimate(&r.spec);
        total += e.seconds;
        let shown: Vec<String> = r
            .params
            .iter()
            .filter(|(k, _)| {
                varying.iter().any(|v| {
                    k == v || (*v == "geometry" && k.starts_with("geometry.")) || *v == "cases"
                })
            })
            .map(|(k, v)| {
                format!(
                    "{}={}",
                    k.rsplit('.').next().unwrap_or(k),
                    v.trim_matches('"')
                )
            })
            .collect();
        let (scheme, cells) = match r.spec.numerics.scheme.tolerance() {
            // The grids its ladder usually climbs, first to accepted.
            Some(t) => {
                autos += 1;
                fewest += ladder_estimate(&r.spec, Climb::First).seconds;
                most += ladder_estimate(&r.spec, Climb::Last).seconds;
                let grids: Vec<usize> = ladder_solves(&r.spec, Climb::Usual)
                    .iter()
                    .map(|s| s.numerics.cells)
                    .collect();
                let (first, last) = (grids[0], grids.iter().copied().max().unwrap_or(0));
                let cells = if first == last {
                    first.to_string()
                } else {
                    format!("{first}-{last}")
                };
                (format!("auto {t:.0e}"), cells)
            }
            None => (
                format!(
                    "{}/{}",
                    r.spec.numerics.scheme.name(),
                    if r.spec.numerics.scheme.finite_volume() {
                        r.spec.numerics.integrator.name()
                    } else {
                        ""
                    }
                ),
                r.spec.numerics.cells.to_string(),
            ),
        };
        s += &format!(
            "{i:>5}  {:13}  {:9}  {cells:>10}  {:>11.3e}  {:>9}  {}\n",
            r.id,
            scheme.trim_end_matches('/'),
            e.steps,
            secs(e.seconds),
            shown.join(" ")
        );
    }
    s += &format!(
        "estimated total: {} s on one core (steps at each solve's initial stability limit, \
         at a cost per update fitted to the paper's manifests; low where pores close: \
         docs/performance.md)\n",
        secs(total)
    );
    if autos > 0 {
        s += &format!(
            "auto: the grids its ladder usually climbs ({USUAL_DOUBLINGS} doublings at \
             {USUAL_TOLERANCE:.0e} mm, one more per halving of the tolerance; none under the \
             concave-only law, one on a uniform scene) and its time check; its {autos} runs \
             cost at least {} s (first solves alone) and at most {} s (every grid of the \
             ladder)\n",
            secs(fewest),
            secs(most)
        );
    }
    out(&s);
}

fn run_summary(r: &StoredRun) -> String {
    let res = r.results();
    let mut s = String::new();
    let scheme = r.name(&registry::SCHEME);
    let scheme = if scheme == SchemeName::Kt.name() {
        format!("{scheme}/{}", r.name(&registry::INTEGRATOR))
    } else {
        scheme
    };
    s += &format!("run          {}\n", r.id);
    s += &format!(
        "scheme       {scheme}, {} cells\n",
        r.number(&registry::CELLS)
    );
    if let Some(auto) = &res.auto {
        s += &format!(
            "auto         {}: estimated error {:.2e} mm for tolerance {:.1e} ({})\n",
            auto.choice,
            auto.error_estimate,
            auto.tolerance,
            if auto.met { "met" } else { "NOT met" }
        );
    }
    s += &format!("outcome      {}", res.outcome);
    if res.outcome != Outcome::Completed.name() {
        s += &format!(" at t = {:.6} day ({})", res.outcome_time, res.detail);
    }
    s += "\n";
    s += &format!(
        "steps        {} (dt {:.3e} … {:.3e} day, max dt/limit {:.3})\n",
        res.status.steps, res.status.dt_min, res.status.dt_max, res.status.stability_ratio_max
    );
    if res.status.stability_violations > 0 {
        s += &format!("WARNING      the forced dt exceeded the stability limit in {} steps: results may be noise\n", res.status.stability_violations);
    }
    if let Some(t) = res.status.flicker_time {
        s += &format!("WARNING      the concave-only law flickers from cell to cell (at up to {:.1} % of the cells, from t = {t:.3} day): results depend on the time step\n", 100.0 * res.status.flicker_max);
    }
    let last = |v: &[f64]| v.last().copied().unwrap_or(f64::NAN);
    s += &format!("final time   {:.6} day\n", last(&r.time));
    s += &format!(
        "N error      {:.3e} final, {:.3e} max (relative to N0 e^(-A t), N0 = {:.6e})\n",
        last(r.series_of(Series::CellError)),
        res.max_cell_error,
        res.n0
    );
    s += &format!(
        "L            {:.6} mm final\n",
        last(r.series_of(Series::Length))
    );
    s += &format!(
        "A_T          {:.6} mm^2 final\n",
        last(r.series_of(Series::TissueArea))
    );
    s += &format!("wall time    {:.3} s\n", res.wall_seconds);
    s
}

pub(super) fn summary(name: &str, rep: &Report, out: &std::path::Path) -> String {
    let mut s = String::new();
    if let Some(run) = &rep.single {
        s += &format!("scene        {name}\n");
        s += &run_summary(run);
    } else {
        let worst = rep.worst_cell_error;
        s += &format!("manifest     {name} ({} runs)\n", rep.total);
        s += &format!(
            "computed     {} runs, reused {}\n",
            rep.computed, rep.reused
        );
        s += &format!("failures     {}", rep.failures.len());
        // A stability map fails hundreds of runs on purpose; the file has them all.
        const SHOWN: usize = 8;
        for (id, o) in rep.failures.iter().take(SHOWN) {
            s += &format!(" {id}:{o}");
        }
        if rep.failures.len() > SHOWN {
            s += &format!(
                " … and {} more (outcomes in the file)",
                rep.failures.len() - SHOWN
            );
        }
        s += "\n";
        s += &format!("worst N err  {worst:.3e}\n");
    }
    match (&rep.set_aside_in, rep.not_in_manifest) {
        (_, 0) => {}
        (Some(path), n) => {
            s += &format!(
                "set aside    {n} runs this manifest no longer has, in {} (--prune drops them)\n",
                path.display()
            );
        }
        (None, n) => s += &format!("pruned       {n} runs this manifest no longer has\n"),
    }
    s += &format!("output       {}\n", out.display());
    s += &format!(
        "sweep time   {:.3} s wall, {:.3} s writing HDF5 ({:.1} %), {:.3} s journal beside the computing\n",
        rep.wall_seconds,
        rep.write_seconds,
        100.0 * rep.write_seconds / rep.wall_seconds.max(1e-12),
        rep.journal_seconds,
    );
    s
}
