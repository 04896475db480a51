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
//!   block, member (run)      where each run's data are: blocks/<block>, member (layout 4)
//!   <attribute> (run)        every per-run attribute as a column (layout 4): the
//!                            summary's columns above, and the others by their names
//!                            (i64, f64 or strings); `<name>_text` / `<name>_number` hold
//!                            values of another kind than the column's, if any
//!   attribute (attribute), attribute_name (attribute)   the attributes' names, sorted
//!   attribute_kind (run, attribute)   0 absent, 1 number, 2 integer, 3 text
//!   blocks/<k>/              runs of one grid `s` (and, for `curve`, tracked fronts)
//!     member (member), output (output), s (s)             dimension scales
//!     id, outputs (member)   run id; its number of outputs (the rest is padding)
//!     output_time (member, output)                        day, NaN past `outputs`
//!     x, y, rho, eta, kappa, r (member, output, s)
//!     N, L, tissue_area, cell_number_error (member, output)
//!     component (member, output, s)                       `curve` blocks only
//!     event (event), event_member (event)                 `curve` blocks only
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
/// 4: the per-run groups `runs/<id>` are gone: each run's data are a member of a block
/// of runs on one grid (`blocks/<k>`), its attributes columns over `run` at the root;
/// every stored number is the same, bit for bit, where it now lives.
/// 5: adds to `/fit`, for an estimate corrected to finer runs (`fit.refine`), `refine`,
/// `refine_rounds`, `refine_rms_distance`, `refine_max_distance`, `refine_max_area` and
/// `<name>_uncorrected`; every earlier name is unchanged.
pub const LAYOUT_VERSION: i64 = 5;
/// The last layout with one group per run (`runs/<id>`); files up to it are read as such,
/// and the part files of sweeps before the journal are of it.
pub const LAYOUT_RUN_GROUPS: i64 = 3;
/// Oldest layout this build still reads (every later one only added to it).
pub const OLDEST_READABLE: i64 = 1;
/// Identifies files written by this tool.
pub const TOOL: &str = "tissuegrowth";

/// The group of one group per run, layouts 1 to 3 (and part files).
pub const RUNS: &str = "runs";
/// The group of the blocks of runs that share a grid (layout 4).
pub const BLOCKS: &str = "blocks";
/// A block's run dimension, and the root column of each run's place in its block.
pub const MEMBER: &str = "member";
/// The root column of each run's block (the group `blocks/<block>`).
pub const BLOCK: &str = "block";
/// A block's dimension of output indices.
pub const OUTPUT: &str = "output";
/// A block's output times over (member, output); NaN past a member's outputs.
pub const OUTPUT_TIME: &str = "output_time";
/// A block's number of outputs of each member.
pub const OUTPUTS: &str = "outputs";
/// The member of a block each event is of.
pub const EVENT_MEMBER: &str = "event_member";
/// The root dimension of the per-run attributes' names.
pub const ATTRIBUTE: &str = "attribute";
/// The names of the per-run attributes, over `attribute`.
pub const ATTRIBUTE_NAME: &str = "attribute_name";
/// Which kind each run's attribute is, over (run, attribute): the codes below.
pub const ATTRIBUTE_KIND: &str = "attribute_kind";
/// [`ATTRIBUTE_KIND`]'s codes: absent, a number (f64), an integer (i64), a text.
pub const KIND_ABSENT: i8 = 0;
pub const KIND_NUMBER: i8 = 1;
pub const KIND_INTEGER: i8 = 2;
pub const KIND_TEXT: i8 = 3;
/// The column of an attribute's texts where its column is of numbers.
pub const TEXT_SUFFIX: &str = "_text";
/// The column of an attribute's numbers where its column is of texts.
pub const NUMBER_SUFFIX: &str = "_number";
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
