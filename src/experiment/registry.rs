//! The parameter registry: every manifest parameter defined once, with its key, type,
//! default, unit, meaning, how it enters a run's id, how it is stored with the run and
//! whether it is a column of the file's summary. From this table follow the keys each
//! section accepts (and so the "unknown key" messages), which values are lists in their
//! own right, the run id's text ([`describe`](super::manifest)), the attributes written
//! for each run, the summary columns and `docs/manifest.md`'s table.
//!
//! The rule for the id: the parameters of the first layout enter through their fixed
//! slots, with the text they always had, so no existing id changes; a parameter added
//! from now on is [`Id::UnlessDefault`]: it enters only when its value differs from its
//! default, and so adding one never changes an existing id. A change of numerical method
//! that changes results enters through a revision entry ([`DERIVED`], as `numerics.auto`).
//! The same rule holds for its attribute ([`Stored::UnlessDefault`]): written only when
//! it differs from the default and read back as the default when absent, so that files
//! of earlier versions read as before.

use crate::simulation::{Numerics, RunSpec, Scheme};

/// An attribute value, as the result files store it.
#[derive(Clone, Debug, PartialEq)]
pub enum Attr {
    Num(f64),
    Int(i64),
    Text(String),
}

impl Attr {
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Attr::Num(v) => Some(*v),
            Attr::Int(v) => Some(*v as f64),
            Attr::Text(_) => None,
        }
    }
    pub fn as_text(&self) -> Option<&str> {
        match self {
            Attr::Text(s) => Some(s),
            _ => None,
        }
    }
}

/// The manifest's sections, in the order they are read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Section {
    Geometry,
    Physics,
    Numerics,
    Time,
}

impl Section {
    pub const ALL: [Section; 4] = [
        Section::Geometry,
        Section::Physics,
        Section::Numerics,
        Section::Time,
    ];
    pub fn name(self) -> &'static str {
        match self {
            Section::Geometry => "geometry",
            Section::Physics => "physics",
            Section::Numerics => "numerics",
            Section::Time => "time",
        }
    }
}

/// Which numbers a numeric parameter takes (the messages are [`super::params`]'s).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sign {
    Finite,
    Positive,
    NonNegative,
}

/// What a value is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Number(Sign),
    /// A whole number ≥ 0.
    Count,
    Flag,
    /// One of these names.
    Name(&'static [&'static str]),
    /// Any text (a file's path).
    Text,
    /// A list of numbers (a value in its own right, not a sweep).
    Numbers,
    /// A list of `[x, y]` pairs.
    Pairs,
    /// One `[x, y]` pair.
    Pair,
}

impl Kind {
    /// A value that is itself a list, so a list there is not a sweep axis.
    pub fn list_valued(self) -> bool {
        matches!(self, Kind::Numbers | Kind::Pairs | Kind::Pair)
    }
    fn describe(self) -> String {
        match self {
            Kind::Number(Sign::Finite) => "number".into(),
            Kind::Number(Sign::Positive) => "number > 0".into(),
            Kind::Number(Sign::NonNegative) => "number ≥ 0".into(),
            Kind::Count => "whole number".into(),
            Kind::Flag => "true or false".into(),
            Kind::Name(names) => crate::names::one_of(names),
            Kind::Text => "text".into(),
            Kind::Numbers => "list of numbers".into(),
            Kind::Pairs => "list of [x, y]".into(),
            Kind::Pair => "[x, y]".into(),
        }
    }
}

/// A parameter's default.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fallback {
    /// The manifest must give it (for its section, or its shape).
    Required,
    /// Absent unless given; the text says what that means.
    Absent(&'static str),
    /// This value.
    Value(&'static str),
}

/// What the run was computed with: the planned spec, and the numerics actually used
/// (for `scheme: auto`, its pick).
pub struct Computed<'a> {
    pub spec: &'a RunSpec,
    pub numerics: &'a Numerics,
    /// The run's `geometry.label`, if it has one.
    pub label: Option<&'a str>,
}

/// A parameter's text in the run id, from the resolved spec (`None`: not in the id).
pub type IdText = fn(&RunSpec) -> Option<String>;

/// How a parameter enters the run id.
#[derive(Clone, Copy)]
pub enum Id {
    /// Geometry: as written in the manifest, when written, in key order.
    Written,
    /// At this slot, with this text from the resolved spec (`None`: not in the id).
    Slot(u8, IdText),
    /// Only when its value differs from its default (every parameter added from now on).
    UnlessDefault,
    /// Through another entry (the output times enter as the resolved `time.outputs`).
    Never,
}

/// How a parameter is stored with each run.
#[derive(Clone, Copy)]
pub enum Stored {
    /// Geometry: under its own name, a number when its text reads as one.
    Written,
    /// Under this name, from what the run was computed with (`None`: not written).
    Attr(&'static str, fn(&Computed) -> Option<Attr>),
    /// Under this name, only when its value differs from its default.
    UnlessDefault(&'static str),
    /// Not stored (its effect is: the `time` coordinate).
    Nothing,
}

/// A rule a value must satisfy beyond its kind (its sign, a whole number), and the
/// message when it does not; checked as the manifest is read, with the key's location.
#[derive(Clone, Copy)]
pub enum Check {
    Any,
    Number(fn(f64) -> Result<(), String>),
    Count(fn(u64) -> Result<(), String>),
}

/// One parameter.
#[derive(Clone, Copy)]
pub struct Param {
    /// `section.key`.
    pub key: &'static str,
    pub kind: Kind,
    pub default: Fallback,
    pub unit: &'static str,
    pub doc: &'static str,
    pub id: Id,
    pub stored: Stored,
    /// A column of the file's root summary (one value per run).
    pub summary: bool,
    /// What a value must satisfy beyond its kind.
    pub check: Check,
}

impl Param {
    pub fn section(&self) -> Section {
        let head = self.key.split('.').next().unwrap_or("");
        Section::ALL
            .into_iter()
            .find(|s| s.name() == head)
            .expect("every registry key starts with its section")
    }
    /// The key within its section.
    pub fn name(&self) -> &'static str {
        self.key.split_once('.').map_or(self.key, |(_, k)| k)
    }
    /// The attribute it is stored under, if any.
    pub fn attribute(&self) -> Option<&'static str> {
        match self.stored {
            Stored::Written => Some(self.name()),
            Stored::Attr(name, _) | Stored::UnlessDefault(name) => Some(name),
            Stored::Nothing => None,
        }
    }
}

fn num(x: f64) -> String {
    format!("{x:?}")
}

const fn geometry(
    key: &'static str,
    kind: Kind,
    default: Fallback,
    unit: &'static str,
    doc: &'static str,
    summary: bool,
) -> Param {
    Param {
        key,
        kind,
        default,
        unit,
        doc,
        id: Id::Written,
        stored: Stored::Written,
        summary,
        check: Check::Any,
    }
}

use Fallback::{Absent, Required, Value};
use Kind::{Count, Flag, Name, Number, Numbers, Pair, Pairs, Text};
use Sign::{Finite, NonNegative, Positive};

/// `geometry.shape`.
pub const SHAPE: Param = geometry(
    "geometry.shape",
    Name(crate::geometry::ShapeName::NAMES),
    Required,
    "",
    "the substrate's shape (the shapes table above): trenches are h(x), pores R(θ)",
    true,
);
/// `geometry.period`.
pub const PERIOD: Param = geometry(
    "geometry.period",
    Number(Positive),
    Value("2π"),
    "mm",
    "trench period",
    true,
);
/// `geometry.mean`.
pub const MEAN: Param = geometry(
    "geometry.mean",
    Number(Finite),
    Required,
    "mm",
    "cosine trench: mean height",
    true,
);
/// `geometry.amplitude`.
pub const AMPLITUDE: Param = geometry(
    "geometry.amplitude",
    Number(Finite),
    Required,
    "mm",
    "cosine trench: amplitude",
    true,
);
/// `geometry.wavenumber`.
pub const WAVENUMBER: Param = Param {
    check: Check::Count(|n| {
        if n == 0 || n > u64::from(u32::MAX) {
            Err(format!(
                "must be a whole number ≥ 1 (use shape `flat` for a flat trench), got {n}"
            ))
        } else {
            Ok(())
        }
    }),
    ..geometry(
        "geometry.wavenumber",
        Count,
        Value("1"),
        "",
        "cosine trench: waves per period",
        true,
    )
};
/// `geometry.height`.
pub const HEIGHT: Param = geometry(
    "geometry.height",
    Number(Finite),
    Value("0"),
    "mm",
    "flat trench: height",
    true,
);
/// `geometry.points`.
pub const POINTS: Param = geometry(
    "geometry.points",
    Pairs,
    Required,
    "mm",
    "piecewise-linear trench: [x, h] with x increasing in [0, period); outline: [x, y] along a pore's boundary, either way round",
    false,
);
/// `geometry.radius`.
pub const RADIUS: Param = geometry(
    "geometry.radius",
    Number(Positive),
    Required,
    "mm",
    "circle and semicircle: radius",
    true,
);
/// `geometry.sides`.
pub const SIDES: Param = Param {
    check: Check::Count(|n| {
        if (3..=100_000).contains(&n) {
            Ok(())
        } else {
            Err(format!("a polygon needs 3 to 100000 sides, got {n}"))
        }
    }),
    ..geometry(
        "geometry.sides",
        Count,
        Required,
        "",
        "polygon: number of sides (3 to 100000)",
        true,
    )
};
/// `geometry.perimeter`.
pub const PERIMETER: Param = geometry(
    "geometry.perimeter",
    Number(Positive),
    Absent("give side or perimeter"),
    "mm",
    "polygon: perimeter",
    true,
);
/// `geometry.side`.
pub const SIDE: Param = geometry(
    "geometry.side",
    Number(Positive),
    Absent("give side or perimeter"),
    "mm",
    "polygon: side length",
    true,
);
/// `geometry.rotation`.
pub const ROTATION: Param = geometry(
    "geometry.rotation",
    Number(Finite),
    Value("0"),
    "degrees",
    "polygon: rotation (0: bottom side horizontal)",
    true,
);
/// `geometry.arm_length`.
pub const ARM_LENGTH: Param = geometry(
    "geometry.arm_length",
    Number(Positive),
    Required,
    "mm",
    "cross: centre to arm tip",
    true,
);
/// `geometry.width`.
pub const WIDTH: Param = geometry(
    "geometry.width",
    Number(Positive),
    Required,
    "mm",
    "cross: width of an arm",
    true,
);
/// `geometry.vertices`.
pub const VERTICES: Param = geometry(
    "geometry.vertices",
    Pairs,
    Required,
    "mm",
    "star polygon: [x, y] vertices, either orientation",
    false,
);
/// `geometry.centre`.
pub const CENTRE: Param = geometry(
    "geometry.centre",
    Pair,
    Absent("the area centroid"),
    "mm",
    "star polygon: the centre it is star-shaped about",
    false,
);
/// `geometry.label`.
pub const LABEL: Param = Param {
    id: Id::Never,
    stored: Stored::Attr("label", |c| c.label.map(|l| Attr::Text(l.into()))),
    ..geometry(
        "geometry.label",
        Text,
        Absent("the shape's name names it"),
        "",
        "any shape: a name for the run (a traced pore's id), which a fit's data rows use; not in the run id",
        true,
    )
};
/// `geometry.file`.
pub const FILE: Param = geometry(
    "geometry.file",
    Text,
    Absent("give points or file"),
    "",
    "outline: a file of `x y` lines (whitespace or comma, `#` comments), relative to the manifest; its bytes enter the run id and are stored with the run",
    false,
);
/// `geometry.scale`.
pub const SCALE: Param = geometry(
    "geometry.scale",
    Number(Positive),
    Value("1"),
    "mm per unit",
    "outline: what the points are multiplied by (0.001 for µm)",
    true,
);
/// `physics.diffusivity`.
pub const DIFFUSIVITY: Param = Param {
    key: "physics.diffusivity",
    kind: Number(NonNegative),
    default: Required,
    unit: "mm²/day",
    doc: "cell diffusivity D along the interface",
    id: Id::Slot(1, |s| Some(num(s.physics.diffusivity))),
    stored: Stored::Attr("diffusivity", |c| {
        Some(Attr::Num(c.spec.physics.diffusivity))
    }),
    summary: true,
    check: Check::Any,
};
/// `physics.depletion_rate`.
pub const DEPLETION_RATE: Param = Param {
    key: "physics.depletion_rate",
    kind: Number(NonNegative),
    default: Value("0"),
    unit: "1/day",
    doc: "depletion rate A of the cells",
    id: Id::Slot(2, |s| Some(num(s.physics.depletion_rate))),
    stored: Stored::Attr("depletion_rate", |c| {
        Some(Attr::Num(c.spec.physics.depletion_rate))
    }),
    summary: true,
    check: Check::Any,
};
/// `physics.kf0`.
pub const KF0: Param = Param {
    key: "physics.kf0",
    kind: Number(Positive),
    default: Value("1"),
    unit: "",
    doc: "secretory rate kf0 (normal speed v = kf ρ)",
    id: Id::Slot(3, |s| Some(num(s.physics.kf0))),
    stored: Stored::Attr("kf0", |c| Some(Attr::Num(c.spec.physics.kf0))),
    summary: true,
    check: Check::Any,
};
/// `physics.rho0`.
pub const RHO0: Param = Param {
    key: "physics.rho0",
    kind: Number(Positive),
    default: Value("0.016"),
    unit: "mm/day",
    doc: "initial uniform cell density ρ0",
    id: Id::Slot(4, |s| Some(num(s.physics.rho0))),
    stored: Stored::Attr("rho0", |c| Some(Attr::Num(c.spec.physics.rho0))),
    summary: true,
    check: Check::Any,
};
/// `physics.secretion_law`.
pub const SECRETION_LAW: Param = Param {
    key: "physics.secretion_law",
    kind: Name(crate::model::secretion::LawName::NAMES),
    default: Value("constant"),
    unit: "",
    doc: "kf0 everywhere; kf0 where κ < 0 only (the paper's); or rising smoothly across kappa0",
    id: Id::Slot(5, |s| Some(s.physics.secretion_law.name().into())),
    stored: Stored::Attr("secretion_law", |c| {
        Some(Attr::Text(c.spec.physics.secretion_law.name().into()))
    }),
    summary: true,
    check: Check::Any,
};
/// `physics.kappa0`.
pub const KAPPA0: Param = Param {
    key: "physics.kappa0",
    kind: Number(Positive),
    default: Absent("required by concave-smooth, refused otherwise"),
    unit: "1/mm",
    doc: "concave-smooth: kf rises from 0 at κ ≥ kappa0 to kf0 at κ ≤ −kappa0",
    id: Id::Slot(19, |s| match s.physics.secretion_law {
        crate::model::SecretionLaw::ConcaveSmooth { kappa0, .. } => Some(num(kappa0)),
        _ => None,
    }),
    stored: Stored::Attr("kappa0", |c| match c.spec.physics.secretion_law {
        crate::model::SecretionLaw::ConcaveSmooth { kappa0, .. } => Some(Attr::Num(kappa0)),
        _ => None,
    }),
    summary: false,
    check: Check::Any,
};
/// `physics.sensing_length`.
pub const SENSING_LENGTH: Param = Param {
    key: "physics.sensing_length",
    kind: Number(NonNegative),
    default: Value("0"),
    unit: "mm",
    doc: "concave-smooth: the length over which cells sense curvature (0: at a point, from the three neighbouring cells)",
    id: Id::UnlessDefault,
    stored: Stored::UnlessDefault("sensing_length"),
    summary: false,
    check: Check::Any,
};
/// `numerics.scheme`.
pub const SCHEME: Param = Param {
    key: "numerics.scheme",
    kind: Name(crate::simulation::SchemeName::NAMES),
    default: Required,
    unit: "",
    doc: "finite volumes (kt), the paper's finite differences (fd), front tracking of a pore's outline as a polygon (curve), or the cheapest kt that meets `tolerance` (auto; curve on an outline that is not star-shaped)",
    id: Id::Slot(6, |s| Some(s.numerics.scheme.name().into())),
    stored: Stored::Attr("scheme", |c| Some(Attr::Text(c.numerics.scheme.name().into()))),
    summary: true,
    check: Check::Any,
};
/// `numerics.cells`.
pub const CELLS: Param = Param {
    key: "numerics.cells",
    kind: Count,
    default: Required,
    unit: "",
    doc: "grid cells along the interface (8 to 2^24; auto chooses)",
    id: Id::Slot(9, |s| Some(s.numerics.cells.to_string())),
    stored: Stored::Attr("cells", |c| Some(Attr::Int(c.numerics.cells as i64))),
    summary: true,
    check: Check::Count(|n| {
        let (min, max) = (crate::numerics::MIN_CELLS, crate::numerics::MAX_CELLS);
        if (min as u64..=max as u64).contains(&n) {
            Ok(())
        } else {
            Err(format!("must be between {min} and {max}, got {n}"))
        }
    }),
};
/// `numerics.integrator`.
pub const INTEGRATOR: Param = Param {
    key: "numerics.integrator",
    kind: Name(crate::numerics::Integrator::NAMES),
    default: Value("ssp-rk3"),
    unit: "",
    doc: "kt only: time integrator (euler is the paper's)",
    id: Id::Slot(8, |s| Some(s.numerics.stepping().into())),
    stored: Stored::Attr("integrator", |c| {
        Some(Attr::Text(c.numerics.stepping().into()))
    }),
    summary: false,
    check: Check::Any,
};
/// `numerics.safety`.
pub const SAFETY: Param = Param {
    key: "numerics.safety",
    kind: Number(Positive),
    default: Value("0.8"),
    unit: "",
    doc: "fraction of the stability limit (above 1, up to 16, only to map failures)",
    id: Id::Slot(10, |s| Some(num(s.numerics.safety))),
    stored: Stored::Attr("safety", |c| Some(Attr::Num(c.numerics.safety))),
    summary: false,
    check: Check::Number(|v| {
        let max = crate::simulation::MAX_SAFETY;
        if v > max {
            Err(format!("is the fraction of the stability limit to use: ≤ 1 for results, up to {max} to map where a method fails; got {v}"))
        } else {
            Ok(())
        }
    }),
};
/// `numerics.dt`.
pub const DT: Param = Param {
    key: "numerics.dt",
    kind: Number(Positive),
    default: Absent("the adaptive step"),
    unit: "day",
    doc: "a forced step (reported if unstable)",
    id: Id::Slot(11, |s| Some(s.numerics.dt.map_or("adaptive".into(), num))),
    stored: Stored::Attr("forced_dt", |c| {
        Some(Attr::Num(c.numerics.dt.unwrap_or(f64::NAN)))
    }),
    summary: false,
    check: Check::Any,
};
/// `numerics.max_steps`.
pub const MAX_STEPS: Param = Param {
    key: "numerics.max_steps",
    kind: Count,
    default: Value("20000000"),
    unit: "",
    doc: "step budget, then outcome step_limit",
    id: Id::Slot(12, |s| Some(s.numerics.max_steps.to_string())),
    stored: Stored::Attr("max_steps", |c| {
        Some(Attr::Int(c.numerics.max_steps as i64))
    }),
    summary: false,
    check: Check::Count(|n| {
        if n == 0 {
            Err("must be ≥ 1, got 0".into())
        } else {
            Ok(())
        }
    }),
};
/// `numerics.closure_fraction`.
pub const CLOSURE_FRACTION: Param = Param {
    key: "numerics.closure_fraction",
    kind: Number(Positive),
    default: Value("0.001"),
    unit: "",
    doc: "a pore is closed when its smallest R is below this × its initial mean R",
    id: Id::Slot(13, |s| Some(num(s.numerics.closure_fraction))),
    stored: Stored::Attr("closure_fraction", |c| {
        Some(Attr::Num(c.numerics.closure_fraction))
    }),
    summary: false,
    check: Check::Number(|v| {
        if v >= 1.0 {
            Err(format!("must be < 1, got {v}"))
        } else {
            Ok(())
        }
    }),
};
/// `numerics.cell_error_limit`.
pub const CELL_ERROR_LIMIT: Param = Param {
    key: "numerics.cell_error_limit",
    kind: Number(Positive),
    default: Value("0.01"),
    unit: "",
    doc: "relative cell-number error that ends a run (cells_not_conserved)",
    id: Id::Slot(14, |s| Some(num(s.numerics.cell_error_limit))),
    stored: Stored::Attr("cell_error_limit", |c| {
        Some(Attr::Num(c.numerics.cell_error_limit))
    }),
    summary: false,
    check: Check::Any,
};
/// `numerics.symmetry`.
pub const SYMMETRY: Param = Param {
    key: "numerics.symmetry",
    kind: Flag,
    default: Value("false"),
    unit: "",
    doc: "solve one (mirror half) sector of a symmetric scene and unfold it",
    id: Id::Slot(15, |s| Some(s.numerics.symmetry.to_string())),
    // What it did is stored: `symmetry_copies`.
    stored: Stored::Nothing,
    summary: false,
    check: Check::Any,
};
/// `numerics.tolerance`.
pub const TOLERANCE: Param = Param {
    key: "numerics.tolerance",
    kind: Number(Positive),
    default: Absent("required by auto, refused otherwise"),
    unit: "mm",
    doc: "auto: the interface-position error to meet, largest over the interface and the outputs",
    id: Id::Slot(7, |s| {
        Some(s.numerics.scheme.tolerance().map_or("none".into(), num))
    }),
    // Stored with what auto picked and why, as `auto_tolerance`.
    stored: Stored::Nothing,
    summary: false,
    check: Check::Any,
};
/// `numerics.reconstruction`.
pub const RECONSTRUCTION: Param = Param {
    key: "numerics.reconstruction",
    kind: Name(crate::numerics::reconstruction::Limiter::NAMES),
    default: Value("minmod"),
    unit: "",
    doc: "kt only: slope limiter (minmod is the paper's)",
    id: Id::Slot(16, |s| Some(s.numerics.limiter.name().into())),
    stored: Stored::Attr("reconstruction", |c| {
        Some(Attr::Text(match c.numerics.scheme {
            Scheme::Fd => "finite-differences".into(),
            Scheme::Curve => "polygon".into(),
            Scheme::Kt | Scheme::Auto { .. } => c.numerics.limiter.name().into(),
        }))
    }),
    summary: false,
    check: Check::Any,
};
/// `numerics.front`.
pub const FRONT: Param = Param {
    key: "numerics.front",
    kind: Name(crate::numerics::Front::NAMES),
    default: Value("slope"),
    unit: "",
    doc:
        "kt only: how the front moves (slope is the paper's; hamilton-jacobi has no notch at kinks)",
    id: Id::Slot(20, |s| {
        (s.numerics.front != crate::numerics::Front::Slope).then(|| s.numerics.front.name().into())
    }),
    stored: Stored::Attr("front", |c| {
        (c.numerics.front != crate::numerics::Front::Slope)
            .then(|| Attr::Text(c.numerics.front.name().into()))
    }),
    summary: false,
    check: Check::Any,
};
/// `numerics.time_tolerance`.
pub const TIME_TOLERANCE: Param = Param {
    key: "numerics.time_tolerance",
    kind: Number(Positive),
    default: Absent("the step is set by stability alone"),
    unit: "mm",
    doc: "step-doubling control of the time error of the interface over the run",
    id: Id::Slot(21, |s| s.numerics.time_tolerance.map(num)),
    stored: Stored::Attr("time_tolerance", |c| {
        c.numerics.time_tolerance.map(Attr::Num)
    }),
    summary: false,
    check: Check::Any,
};
/// `numerics.starting_cells`.
pub const STARTING_CELLS: Param = Param {
    key: "numerics.starting_cells",
    kind: Name(crate::numerics::StartingCells::NAMES),
    default: Value("metric"),
    unit: "",
    doc: "kt only: cells start as ρ0 times the scheme's metric of each sampled cell, or times its exact arc length",
    id: Id::UnlessDefault,
    stored: Stored::UnlessDefault("starting_cells"),
    summary: false,
    check: Check::Any,
};
/// `time.end`.
pub const END: Param = Param {
    key: "time.end",
    kind: Number(Positive),
    default: Required,
    unit: "day",
    doc: "end time",
    id: Id::Slot(17, |s| Some(num(s.time.end))),
    stored: Stored::Attr("end_time", |c| Some(Attr::Num(c.spec.time.end))),
    summary: false,
    check: Check::Any,
};
/// `time.output_interval`.
pub const OUTPUT_INTERVAL: Param = Param {
    key: "time.output_interval",
    kind: Number(Positive),
    default: Absent("no outputs between 0 and end"),
    unit: "day",
    doc: "outputs every this many days (or output_times, not both)",
    id: Id::Never,
    stored: Stored::Nothing,
    summary: false,
    check: Check::Any,
};
/// `time.output_times`.
pub const OUTPUT_TIMES: Param = Param {
    key: "time.output_times",
    kind: Numbers,
    default: Absent("no outputs between 0 and end"),
    unit: "day",
    doc: "outputs at these times, in [0, end] (at most 100000)",
    id: Id::Never,
    stored: Stored::Nothing,
    summary: false,
    check: Check::Any,
};

/// Every parameter, section by section, in the order the "expected one of" messages
/// list them.
pub const PARAMS: &[Param] = &[
    SHAPE,
    PERIOD,
    MEAN,
    AMPLITUDE,
    WAVENUMBER,
    HEIGHT,
    POINTS,
    RADIUS,
    SIDES,
    PERIMETER,
    SIDE,
    ROTATION,
    ARM_LENGTH,
    WIDTH,
    VERTICES,
    CENTRE,
    FILE,
    SCALE,
    LABEL,
    DIFFUSIVITY,
    DEPLETION_RATE,
    KF0,
    RHO0,
    SECRETION_LAW,
    KAPPA0,
    SENSING_LENGTH,
    SCHEME,
    CELLS,
    INTEGRATOR,
    SAFETY,
    DT,
    MAX_STEPS,
    CLOSURE_FRACTION,
    CELL_ERROR_LIMIT,
    SYMMETRY,
    TOLERANCE,
    RECONSTRUCTION,
    FRONT,
    TIME_TOLERANCE,
    STARTING_CELLS,
    END,
    OUTPUT_INTERVAL,
    OUTPUT_TIMES,
];

/// What `scheme: auto` does, as it enters the id of its runs.
pub const AUTO_REVISION: &str =
    "4: hamilton-jacobi front unless concave-only, maximum-norm estimate, time check from the grid below";

/// What `auto`'s ladder on `kt` assumes of the order (revision 5 of `auto`), as it enters
/// the id of the runs whose numbers it can change ([`auto_on_kt`]). Absent from the ids of
/// earlier revisions and of the runs it does not change, so those keep theirs.
pub const AUTO_ORDER_REVISION: &str = "5: first order on kt unless second is observed";

/// What revision 6 of `auto` changed on `kt`'s ladders over scenes that are not uniform
/// (the time check from below read by its ratio of steps, SSP-RK3 where `plan`'s cost
/// model puts it below IMEX-SSP2, an estimate at first order accepted within the whole
/// tolerance), as it enters the id of those runs ([`auto_on_kt`]).
/// Absent from the ids of earlier revisions and of the runs it does not change (`curve`'s
/// ladders and uniform scenes keep revision 4's check), so those keep theirs.
pub const AUTO_KT_REVISION: &str =
    "6: time check from below divided by its step ratio less one, ssp-rk3 where cheaper by revision 6's cost constants, a first-order bound accepted within the tolerance";

/// What `scheme: curve` does, as it enters the id of the runs it computes (those of
/// `scheme: curve`, and of `auto` on an outline that only `curve` runs). Absent from the
/// ids of its first version, so those keep theirs.
pub const CURVE_REVISION: &str =
    "2: tissue-convex corners on Huygens' arc, splits on the arc, zigzags in runs of four";

/// What the Hamilton–Jacobi front does, as it enters the id of the runs it computes
/// (`front: hamilton-jacobi`, and `auto` where it solves on that front:
/// [`auto_on_hamilton_jacobi`]). Absent from the ids of its first version (ENO's choice of second
/// difference, which flipped with round-off at inflections), so those keep theirs.
pub const HAMILTON_JACOBI_REVISION: &str =
    "3: one-sided second differences chosen smoothly (van Albada), averaged below 2 cell widths of slope change (an inflection)";

/// Id entries that are no manifest key: the resolved output times, and revisions of a
/// method whose numbers changed.
pub const DERIVED: &[(u8, &str, IdText)] = &[
    (18, "time.outputs", |s| {
        Some(
            s.time
                .outputs
                .iter()
                .map(|t| num(*t))
                .collect::<Vec<_>>()
                .join(","),
        )
    }),
    (22, "numerics.auto", |s| {
        s.numerics.scheme.is_auto().then(|| AUTO_REVISION.into())
    }),
    (23, "geometry.file_fnv1a", |s| {
        traced(s).map(|t| format!("{:016x}", t.digest))
    }),
    (24, "numerics.curve", |s| {
        let scheme = s.numerics.scheme;
        let outline = matches!(s.substrate, crate::geometry::Substrate::Outline(_));
        (scheme == Scheme::Curve || (scheme.is_auto() && outline)).then(|| CURVE_REVISION.into())
    }),
    (25, "numerics.hamilton_jacobi", |s| {
        let explicit = s.numerics.front == crate::numerics::Front::HamiltonJacobi;
        (explicit || auto_on_hamilton_jacobi(s)).then(|| HAMILTON_JACOBI_REVISION.into())
    }),
    (26, "numerics.auto_order", |s| {
        auto_on_kt(s).then(|| AUTO_ORDER_REVISION.into())
    }),
    (27, "numerics.auto_kt", |s| {
        auto_on_kt(s).then(|| AUTO_KT_REVISION.into())
    }),
];

/// Whether revisions 5 and 6 can change the run's numbers: `auto` on `kt` (not on an
/// outline that is not star-shaped, which `curve` solves, whose ladder they do not
/// change), and not on a scene that stays uniform along the interface (a circle's ladder
/// accepts on its second solve, before any order is observed, where revisions 4 and 5
/// both assume 1: compared bit for bit on experiments/auto/circle-validation; revision 6
/// changes neither its integrator nor its time check).
fn auto_on_kt(s: &RunSpec) -> bool {
    use crate::simulation::auto;
    s.numerics.scheme.is_auto() && auto::kinked_kt(s)
}

/// Whether `auto` solves the run on the Hamilton–Jacobi front with numbers that its
/// revision 2 changed: not under the concave-only law (the slope front), not on an
/// outline that is not star-shaped (`curve`), and not on a scene that stays uniform
/// along the interface (a circle: its second differences are all zero, and revision 2's
/// numbers are revision 1's to the bit, compared on circles of radius 0.2 and 1 at two
/// D and two tolerances).
fn auto_on_hamilton_jacobi(s: &RunSpec) -> bool {
    auto_on_kt(s) && crate::simulation::auto::kt_front(s) == crate::numerics::Front::HamiltonJacobi
}

/// The outline file a run's pore was traced from, if any.
fn traced(s: &RunSpec) -> Option<&crate::geometry::TracedFile> {
    s.substrate.traced()
}

/// An attribute's value from what a run was computed with (`None`: not written).
type AttrOf = fn(&Computed) -> Option<Attr>;

/// Attributes of a run that are no parameter's: the text of the outline file its pore was
/// traced from (its digest is in the id, and so stored as `file_fnv1a`).
const DERIVED_ATTRS: &[(&str, AttrOf)] = &[("outline_text", |c| {
    traced(c.spec).map(|t| Attr::Text(t.text.clone()))
})];

#[cfg(not(test))]
const EXTRA: &[Param] = &[];
#[cfg(test)]
const EXTRA: &[Param] = &[tests::DUMMY];

/// Every parameter: [`PARAMS`], and in the crate's own tests a dummy one added to the
/// registry alone.
pub fn params() -> impl Iterator<Item = &'static Param> {
    PARAMS.iter().chain(EXTRA)
}

/// The parameter of a dotted key.
pub fn find(key: &str) -> Option<&'static Param> {
    params().find(|p| p.key == key)
}

/// The keys a section accepts, in the registry's order.
pub fn keys(section: Section) -> Vec<&'static str> {
    params()
        .filter(|p| p.section() == section)
        .map(|p| p.name())
        .collect()
}

/// Whether the dotted key's value is itself a list.
pub fn list_valued(key: &str) -> bool {
    find(key).is_some_and(|p| p.kind.list_valued())
}

/// The attributes of a run's parameters (not the geometry's, which are stored as
/// written), from what it was computed with and its generic values (`params` of the
/// planned run: a parameter added to the registry alone is there when not at its default).
pub fn attributes(c: &Computed, planned: &[(super::Text, super::Text)]) -> Vec<(String, Attr)> {
    let mut out = Vec::new();
    for p in params() {
        match p.stored {
            Stored::Attr(name, f) => {
                if let Some(v) = f(c) {
                    out.push((name.to_string(), v));
                }
            }
            Stored::UnlessDefault(name) => {
                if let Some((_, text)) = planned.iter().find(|(k, _)| k == p.key) {
                    out.push((name.to_string(), generic_attr(p.kind, text)));
                }
            }
            Stored::Written | Stored::Nothing => {}
        }
    }
    for (name, f) in DERIVED_ATTRS {
        if let Some(v) = f(c) {
            out.push((name.to_string(), v));
        }
    }
    out
}

/// A generic value's attribute, from its id text.
fn generic_attr(kind: Kind, text: &str) -> Attr {
    match kind {
        Kind::Number(_) => text.parse().map_or(Attr::Text(text.into()), Attr::Num),
        Kind::Count => text.parse().map_or(Attr::Text(text.into()), Attr::Int),
        _ => Attr::Text(text.into()),
    }
}

/// A parameter's value as stored; one added to the registry since ([`Stored::UnlessDefault`],
/// written only when not at its default) reads as its default when absent. Any other
/// parameter that is absent is missing (`None`).
pub fn stored_or_default(p: &Param, attrs: &[(String, Attr)]) -> Option<Attr> {
    let name = p.attribute()?;
    let stored = attrs
        .iter()
        .find(|(k, _)| k == name)
        .map(|(_, v)| v.clone());
    match (stored, p.stored, p.default) {
        (Some(v), _, _) => Some(v),
        (None, Stored::UnlessDefault(_), Fallback::Value(text)) => Some(generic_attr(p.kind, text)),
        _ => None,
    }
}

/// The root summary's columns that are parameters, numbers and names, in the registry's
/// order (the results' columns follow them, see `store::layout`).
pub fn summary_columns() -> (Vec<&'static str>, Vec<&'static str>) {
    let (mut numbers, mut names) = (Vec::new(), Vec::new());
    for p in params().filter(|p| p.summary) {
        let name = p.attribute().expect("a summary column is stored");
        match p.kind {
            Kind::Name(_) | Kind::Text => names.push(name),
            _ => numbers.push(name),
        }
    }
    (numbers, names)
}

/// `docs/manifest.md`'s table of every parameter.
pub fn markdown() -> String {
    let mut s = String::new();
    for section in Section::ALL {
        s += &format!("\n### `{}`\n\n", section.name());
        s += "| key | type | default | unit | meaning | stored as | in the id |\n";
        s += "|---|---|---|---|---|---|---|\n";
        for p in params().filter(|p| p.section() == section) {
            let default = match p.default {
                Fallback::Required => "required".to_string(),
                Fallback::Absent(why) => format!("— ({why})"),
                Fallback::Value(v) => format!("`{v}`"),
            };
            let stored = match (p.attribute(), p.summary) {
                (Some(a), true) => format!("`{a}` (and a summary column)"),
                (Some(a), false) => format!("`{a}`"),
                (None, _) => "—".into(),
            };
            let id = match p.id {
                Id::Written => "as written",
                Id::Slot(..) => "yes",
                Id::UnlessDefault => "when not the default",
                Id::Never => "through the output times",
            };
            s += &format!(
                "| `{}` | {} | {default} | {} | {} | {stored} | {id} |\n",
                p.name(),
                p.kind.describe(),
                p.unit,
                p.doc
            );
        }
    }
    s
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A parameter that exists only in this test build, added to the registry alone.
    pub(crate) const DUMMY: Param = Param {
        key: "physics.test_dummy",
        kind: Number(Positive),
        default: Value("1.0"),
        unit: "",
        doc: "a dummy of the tests",
        id: Id::UnlessDefault,
        stored: Stored::UnlessDefault("test_dummy"),
        summary: false,
        check: Check::Number(|v| {
            if v > 10.0 {
                Err(format!("must be ≤ 10, got {v}"))
            } else {
                Ok(())
            }
        }),
    };

    const SCENE: &str = "\
name: dummy
geometry: {shape: circle, radius: 1}
physics:
  diffusivity: 0.01
numerics: {scheme: kt, cells: 8}
time: {end: 0.01, output_interval: 0.005}
";

    fn with_dummy(value: &str) -> String {
        SCENE.replace(
            "  diffusivity: 0.01\n",
            &format!("  diffusivity: 0.01\n  test_dummy: {value}\n"),
        )
    }

    fn parse(text: &str) -> Result<crate::experiment::Manifest, crate::experiment::SceneError> {
        crate::experiment::parse_manifest(text, "dummy.yaml")
    }

    /// A parameter added to the registry alone parses, is validated (its kind and its
    /// rule) with a located error, enters the id only away from its default, sweeps, is written with the run
    /// and reads back (as its default where a file lacks it).
    #[test]
    fn a_parameter_added_to_the_registry_alone_works_end_to_end() {
        let plain = parse(SCENE).expect("the scene");
        let at_default = parse(&with_dummy("1.0")).expect("the default");
        let other = parse(&with_dummy("2")).expect("another value");
        assert_eq!(plain.runs[0].id, at_default.runs[0].id);
        assert_ne!(plain.runs[0].id, other.runs[0].id);
        assert!(other.runs[0]
            .params
            .contains(&("physics.test_dummy".into(), "2.0".into())));
        let e = parse(&with_dummy("-1")).expect_err("negative");
        assert_eq!(e.key, "physics.test_dummy");
        assert_eq!(e.position.map(|p| p.0), Some(5));
        assert!(e.to_string().contains("must be > 0, got -1"), "{e}");
        // Its rule (`check`) too, with the same location.
        let e = parse(&with_dummy("11")).expect_err("above its rule's bound");
        assert_eq!(e.position.map(|p| p.0), Some(5));
        assert!(e.to_string().contains("must be ≤ 10, got 11"), "{e}");
        let swept = parse(&with_dummy("[1, 2, 3]")).expect("a sweep");
        assert_eq!(swept.runs.len(), 3);
        assert_eq!(swept.axes[0].key, "physics.test_dummy");
        let unknown =
            parse(&SCENE.replace("diffusivity: 0.01", "diffusivity: 0.01\n  test_dumy: 2"))
                .expect_err("a misspelt key");
        assert!(unknown.to_string().contains("test_dummy"), "{unknown}");

        // Written with the run, and read back from the file.
        let dir = std::env::temp_dir().join(format!("tg-dummy-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("a temporary directory");
        let path = dir.join("dummy.h5");
        let runs: Vec<crate::store::StoredRun> = [&plain.runs[0], &other.runs[0]]
            .iter()
            .map(|p| crate::store::StoredRun::new(p, &crate::simulation::run(&p.spec)))
            .collect();
        let info = crate::store::FileInfo {
            name: "dummy".into(),
            manifest: SCENE.into(),
            manifest_file: "dummy.yaml".into(),
            axes: vec![],
            created: String::new(),
            shard: None,
            tool_version: String::new(),
        };
        crate::store::write_file(&path, &info, &runs).expect("writing");
        let (_, back) = crate::store::read_file(&path).expect("reading");
        let by_id = |id: &str| back.iter().find(|r| r.id == id).expect("the run");
        let (p, o) = (by_id(&plain.runs[0].id), by_id(&other.runs[0].id));
        assert_eq!(o.attr("test_dummy"), Some(&Attr::Num(2.0)));
        assert_eq!(o.number(&DUMMY), 2.0);
        assert_eq!(p.attr("test_dummy"), None);
        assert_eq!(p.number(&DUMMY), 1.0);
        // The run's other parameters read back typed, by their registry entries.
        assert_eq!(o.number(&DIFFUSIVITY), 0.01);
        assert_eq!(o.name(&SHAPE), "circle");
        assert_eq!(o.results().outcome, "completed");
        std::fs::remove_dir_all(&dir).ok();
    }

    /// The defaults the table shows are the ones the program applies: a manifest that
    /// leaves a parameter out gets, in its id text, the value the table names (a slot
    /// that is absent at the default, as `numerics.front`, is absent).
    #[test]
    fn the_defaults_shown_are_the_defaults_applied() {
        let m = parse(SCENE).expect("the scene");
        let params = &m.runs[0].params;
        let mut checked = 0;
        for q in PARAMS.iter().filter(|q| matches!(q.id, Id::Slot(..))) {
            let (Fallback::Value(shown), false) = (q.default, SCENE.contains(q.name())) else {
                continue;
            };
            let applied = params
                .iter()
                .find(|(k, _)| k == q.key)
                .map(|(_, v)| v.as_str());
            match (applied, shown.parse::<f64>()) {
                (None, _) => assert!(q.key == "numerics.front", "{} has no id text", q.key),
                (Some(v), Ok(x)) => assert_eq!(v.parse::<f64>().ok(), Some(x), "{}", q.key),
                (Some(v), Err(_)) => assert_eq!(v, shown, "{}", q.key),
            }
            checked += 1;
        }
        assert!(checked >= 10, "{checked}");
    }

    #[test]
    fn slots_are_unique_and_new_parameters_have_defaults() {
        let mut slots: Vec<u8> = params()
            .filter_map(|p| match p.id {
                Id::Slot(n, _) => Some(n),
                _ => None,
            })
            .chain(DERIVED.iter().map(|d| d.0))
            .collect();
        slots.sort();
        assert_eq!(slots, (1..=27).collect::<Vec<u8>>());
        for p in params().filter(|p| matches!(p.id, Id::UnlessDefault)) {
            assert!(matches!(p.default, Fallback::Value(_)), "{}", p.key);
            assert!(matches!(p.stored, Stored::UnlessDefault(_)), "{}", p.key);
        }
    }
}
