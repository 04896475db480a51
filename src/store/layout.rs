//! Every name in the output files. Renaming any of them is a layout change: bump
//! [`LAYOUT_VERSION`] and the test that pins the layout.
//!
//! ```text
//! /                          attrs: layout_version, tool, tool_version, git_commit,
//!                                   created, manifest, manifest_file, name, run_count, axes
//!   run (run)                run index, dimension scale
//!   id (run)                 run id, string
//!   diffusivity, depletion_rate, kf0, rho0, cells, steps,
//!   wall_seconds, outcome_time, max_cell_error (run)         summary, numbers
//!   scheme, secretion_law, shape, outcome (run)             summary, strings
//!   L_final, N_final, tissue_area_final (run)               summary, last values (layout 3)
//!   time (time)              the union of every run's output times (layout 3)
//!   N, L, tissue_area, cell_number_error (run, time)        every run's series, NaN
//!                            where a run has no output (layout 3); coordinates: the
//!                            summary columns that vary and `outcome`
//!   runs/<id>/               attrs: every parameter, outcome, steps, wall_seconds, …
//!     time (time)            output times, day; dimension scale
//!     s (s)                  interface parameter (x in mm or θ in rad); dimension scale
//!     x, y, rho, eta, kappa, r (time, s)
//!     N, L, tissue_area, cell_number_error (time)
//!     component (time, s)    `curve` runs only (layout 3): the void each point is on
//!     event (event)          `curve` runs only (layout 3): changes of the front's
//!     event_time, event_kind, event_x, event_y, event_cells, event_area (event)
//!   fit/                     written by `tissuegrowth fit` (layout 2); attrs: alpha,
//!                            best_*, kappa_window, the data files verbatim, …
//!     depletion_rate (depletion_rate), diffusivity (diffusivity)   dimension scales
//!     epsilon, epsilon_pta, epsilon_kappa, excluded (depletion_rate, diffusivity)
//! ```

/// Version of this layout, stored in the root attribute `layout_version`.
/// 1: runs and summary. 2: adds the optional `/fit` group (nothing else changed).
/// 3: adds, to `curve` runs only, `component` and the front's events (a front that
/// pinches goes on as several voids), and at the root every run's series stacked over
/// (run, time) with the final values in the summary, and to `/fit` the likelihood's
/// maps, the bounded estimate and its search; every earlier name is unchanged.
pub const LAYOUT_VERSION: i64 = 3;
/// Oldest layout this build still reads (every later one only added to it).
pub const OLDEST_READABLE: i64 = 1;
/// Identifies files written by this tool.
pub const TOOL: &str = "tissuegrowth";

pub const RUNS: &str = "runs";
pub const TIME: &str = "time";
pub const S: &str = "s";
pub const RUN: &str = "run";
pub const ID: &str = "id";
pub const FIT: &str = "fit";
pub const FIT_A: &str = "depletion_rate"; // the attributes of physics.depletion_rate and physics.diffusivity, checked by a test
pub const FIT_D: &str = "diffusivity";

/// Per-run fields over (time, s), with their units.
pub const FIELDS: &[(&str, &str, &str)] = &[
    ("x", "mm", "interface point, x"),
    ("y", "mm", "interface point, y"),
    ("rho", "mm/day (kf0 = 1)", "cell density rho"),
    (
        "eta",
        "mm/day per unit s",
        "projected cell density eta = rho g",
    ),
    ("kappa", "1/mm", "signed curvature, negative where concave"),
    ("r", "mm", "thickness: trench height h or pore radius R"),
];
/// Per-point labels over (time, s) of a tracked front (`curve`).
pub const COMPONENT: (&str, &str, &str) = (
    "component",
    "1",
    "void the point is on (0, 1, ... in the order the front was cut); -1 past the last point",
);
/// The dimension of a tracked front's changes of topology, a scale of event indices.
pub const EVENT: &str = "event";
/// Numbers over `event`, in the order of [`crate::numerics::FrontEvent`]'s fields.
pub const EVENT_NUMBERS: &[(&str, &str, &str)] = &[
    (
        "event_time",
        "day",
        "time of the change of the front's topology",
    ),
    (
        "event_x",
        "mm",
        "where: the first cut (pinch) or the void's centre (closed)",
    ),
    (
        "event_y",
        "mm",
        "where: the first cut (pinch) or the void's centre (closed)",
    ),
    (
        "event_cells",
        "mm/day x mm (kf0 = 1)",
        "cells that left the interface with the event",
    ),
    ("event_area", "mm^2", "tissue area the event added at once"),
];
/// The kind of each event, a name (`pinch`, `closed`).
pub const EVENT_KIND: (&str, &str, &str) = ("event_kind", "", "pinch or closed");
/// Per-run series over time.
pub const SERIES: &[(&str, &str, &str)] = &[
    (
        "N",
        "mm/day x mm (kf0 = 1)",
        "total cells N = integral of eta ds",
    ),
    ("L", "mm", "interface length L = integral of g ds"),
    ("tissue_area", "mm^2", "tissue area produced A_T"),
    (
        "cell_number_error",
        "1",
        "|N - N0 exp(-A t)| / (N0 exp(-A t))",
    ),
];
/// The series whose last value is a summary column `<name>_final` (layout 3).
pub const FINAL_OF: &[&str] = &["L", "N", "tissue_area"];
/// The suffix of those columns.
pub const FINAL: &str = "_final";

/// Root summary variables over `run` that are results (the parameters' columns are the
/// registry's, [`crate::experiment::registry::summary_columns`]): numbers, then names.
const RESULT_NUMBERS: &[&str] = &["steps", "wall_seconds", "outcome_time", "max_cell_error"];
const RESULT_NAMES: &[&str] = &[OUTCOME];
/// How a run ended ([`crate::simulation::Outcome`]'s name): its attribute and summary column.
pub const OUTCOME: &str = "outcome";

/// Root summary variables over `run`: numbers, then strings; parameters first.
pub fn summary_columns() -> (Vec<&'static str>, Vec<&'static str>) {
    let (mut numbers, mut names) = crate::experiment::registry::summary_columns();
    numbers.extend(RESULT_NUMBERS);
    names.extend(RESULT_NAMES);
    (numbers, names)
}
