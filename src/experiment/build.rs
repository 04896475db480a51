//! From one run's resolved parameters to a [`RunSpec`], checking every value.

use super::error::SceneError;
use super::params::{Params, Source};
use super::registry::Param;
use super::registry::{
    AMPLITUDE, ARM_LENGTH, CELLS, CELL_ERROR_LIMIT, CENTRE, CLOSURE_FRACTION, DEPLETION_RATE,
    DIFFUSIVITY, DT, END, FILE, FRONT, HEIGHT, INTEGRATOR, KAPPA0, KF0, LABEL, MAX_STEPS, MEAN,
    OUTPUT_INTERVAL, OUTPUT_TIMES, PERIMETER, PERIOD, POINTS, RADIUS, RECONSTRUCTION, RHO0,
    ROTATION, SAFETY, SCALE, SCHEME, SECRETION_LAW, SENSING_LENGTH, SHAPE, SIDE, SIDES,
    STARTING_CELLS, SYMMETRY, TIME_TOLERANCE, TOLERANCE, VERTICES, WAVENUMBER, WIDTH,
};
use crate::geometry::{
    outline, Kind, Outline, OutlinePore, PoreShape, ShapeName, StarShapeError, Substrate,
    TracedFile, TrenchProfile,
};
use crate::model::secretion::LawName;
use crate::model::{Physics, SecretionLaw};
use crate::numerics::reconstruction::Limiter;
use crate::numerics::{Front, Integrator, StartingCells};
use crate::simulation::{
    Numerics, RunSpec, Scheme, SchemeName, TimeSpec, DEFAULT_CELL_ERROR_LIMIT,
    DEFAULT_CLOSURE_FRACTION, DEFAULT_MAX_STEPS, DEFAULT_SAFETY,
};
use std::f64::consts::TAU;

/// Most output times one run may ask for (each keeps a full snapshot in memory).
pub const MAX_OUTPUTS: f64 = 100_000.0;

pub fn run_spec(p: &Params, src: Source) -> Result<RunSpec, SceneError> {
    let spec = RunSpec {
        substrate: substrate(p, src)?,
        physics: physics(p, src)?,
        numerics: numerics(p, src)?,
        time: time(p, src)?,
    };
    // `auto` runs an outline that is not star-shaped with `curve` (on as many points as
    // it needs), so what `curve` refuses it refuses too.
    let mut tracked = spec.numerics.scheme == Scheme::Curve;
    if let Substrate::Outline(o) = &spec.substrate {
        match spec.numerics.scheme {
            Scheme::Kt | Scheme::Fd => {
                let [x, y] = o.outline.centroid();
                let key = if p.has(FILE.key) {
                    FILE.key
                } else {
                    POINTS.key
                };
                return Err(p.fail(src, key, format!("the outline is not star-shaped about its centroid ({x:.6}, {y:.6}): `kt` and `fd` describe a pore by its radius R(θ) about one centre; run it with `numerics: {{scheme: curve}}` (or `scheme: auto`, which runs `curve` here)")));
            }
            Scheme::Curve => {
                if o.outline.resampled(spec.numerics.cells).is_none() {
                    return Err(p.fail(src, CELLS.key, format!("scheme `curve` keeps every point of the outline: give at least its {} points as cells", o.outline.points().len())));
                }
            }
            Scheme::Auto { .. } => {
                tracked = true;
                if p.has(STARTING_CELLS.key) {
                    return Err(p.fail(src, STARTING_CELLS.key, "`auto` runs this outline (not star-shaped) with `curve`, which starts each vertex from ρ0 × its dual length".into()));
                }
            }
        }
    }
    if tracked {
        if let Substrate::Trench(_) = spec.substrate {
            return Err(p.fail(
                src,
                SCHEME.key,
                "scheme `curve` runs pores (closed outlines) only; a trench is a graph h(x): use `kt`".into(),
            ));
        }
        if let Substrate::Pore(shape) = &spec.substrate {
            if shape.boundary(spec.numerics.cells).is_none() {
                return Err(p.fail(
                    src,
                    CELLS.key,
                    format!("scheme `curve` needs a point at each of the outline's {} corners and arcs: give at least that many cells", shape.corners.len().max(3)),
                ));
            }
        }
        if spec.physics.secretion_law.sensing_length() > 0.0 {
            let by = if spec.numerics.scheme.is_auto() {
                "`auto` runs this outline (not star-shaped) with `curve`, which"
            } else {
                "scheme `curve`"
            };
            return Err(p.fail(
                src,
                SENSING_LENGTH.key,
                format!("{by} senses curvature at its vertices only, not over a length yet"),
            ));
        }
    }
    if spec.numerics.scheme == Scheme::Fd
        && matches!(
            spec.physics.secretion_law,
            SecretionLaw::ConcaveSmooth { .. }
        )
    {
        // fd's step rule has no term for the curvature diffusion this law adds.
        return Err(p.fail(
            src,
            SECRETION_LAW.key,
            "`concave-smooth` runs with scheme `kt` only".into(),
        ));
    }
    Ok(spec)
}

fn required<T>(src: Source, q: &Param, v: Option<T>, why: &str) -> Result<T, SceneError> {
    v.ok_or_else(|| {
        let mut e = src.at(
            q.section().name(),
            format!("missing key `{}`{why}", q.name()),
        );
        e.key = q.key.to_string();
        e
    })
}

fn substrate(p: &Params, src: Source) -> Result<Substrate, SceneError> {
    let shape = shape(p, src)?;
    let why = format!(" (shape `{shape}` needs it)");
    let need = |q: &Param| -> Result<f64, SceneError> { required(src, q, p.value(src, q)?, &why) };
    let period = p.value(src, &PERIOD)?.unwrap_or(TAU);
    Ok(match shape {
        ShapeName::Cosine => Substrate::Trench(TrenchProfile::Cosine {
            mean: need(&MEAN)?,
            amplitude: need(&AMPLITUDE)?,
            wavenumber: p.value::<u64>(src, &WAVENUMBER)?.unwrap_or(1) as u32,
            period,
        }),
        ShapeName::Flat => Substrate::Trench(TrenchProfile::Flat {
            height: p.value(src, &HEIGHT)?.unwrap_or(0.0),
            period,
        }),
        ShapeName::PiecewiseLinear => {
            let points: Vec<[f64; 2]> = required(src, &POINTS, p.value(src, &POINTS)?, &why)?;
            check_profile(&points, period).map_err(|e| p.fail(src, POINTS.key, e))?;
            Substrate::Trench(TrenchProfile::PiecewiseLinear { points, period })
        }
        ShapeName::Circle => Substrate::Pore(PoreShape::circle(need(&RADIUS)?)),
        ShapeName::Semicircle => Substrate::Pore(PoreShape::semicircle(need(&RADIUS)?)),
        ShapeName::Polygon | ShapeName::Triangle | ShapeName::Square | ShapeName::Hexagon => {
            polygon(p, src, shape, &why)?
        }
        ShapeName::Cross => {
            let (arm, width) = (need(&ARM_LENGTH)?, need(&WIDTH)?);
            if arm <= width / 2.0 {
                return Err(p.fail(
                    src,
                    ARM_LENGTH.key,
                    format!(
                        "must exceed width/2 = {} for the arms to exist, got {arm}",
                        width / 2.0
                    ),
                ));
            }
            Substrate::Pore(PoreShape::cross(arm, width).map_err(|e| {
                p.fail(
                    src,
                    ARM_LENGTH.key,
                    format!("arm_length {arm} and width {width} make no cross: {e}"),
                )
            })?)
        }
        ShapeName::Outline => outline(p, src)?,
        ShapeName::StarPolygon => {
            let vertices: Vec<[f64; 2]> = required(src, &VERTICES, p.value(src, &VERTICES)?, &why)?;
            let centre: Option<[f64; 2]> = p.value(src, &CENTRE)?;
            if let Some(c) = centre.filter(|c| !c[0].is_finite() || !c[1].is_finite()) {
                return Err(p.fail(src, CENTRE.key, format!("must be finite, got {c:?}")));
            }
            Substrate::Pore(
                PoreShape::star_polygon(&vertices, centre)
                    .map_err(|e| p.fail(src, VERTICES.key, e.to_string()))?,
            )
        }
    })
}

/// The shape, and the refusal of every geometry key it does not take.
fn shape(p: &Params, src: Source) -> Result<ShapeName, SceneError> {
    let name = required(src, &SHAPE, p.value::<String>(src, &SHAPE)?, "")?;
    let shape = name.parse::<ShapeName>().map_err(|_| {
        let of = |kind| {
            ShapeName::ALL
                .iter()
                .filter(|s| s.kind() == kind)
                .map(|s| s.name())
                .collect::<Vec<_>>()
                .join(", ")
        };
        p.fail(
            src,
            SHAPE.key,
            format!(
                "unknown shape \"{name}\"; expected one of {} (trenches), {} (pores)",
                of(Kind::Trench),
                of(Kind::Pore)
            ),
        )
    })?;
    let allowed = shape.keys();
    for key in super::registry::keys(super::registry::Section::Geometry)
        .iter()
        .filter(|k| **k != "shape" && **k != LABEL.name())
    {
        if p.has(&format!("geometry.{key}")) && !allowed.contains(key) {
            return Err(p.fail(
                src,
                &format!("geometry.{key}"),
                format!(
                    "shape `{shape}` does not take `{key}`; it takes {}",
                    allowed.join(", ")
                ),
            ));
        }
    }
    Ok(shape)
}

/// A piecewise-linear trench's points: at least two, finite, with x increasing strictly
/// within one period.
fn check_profile(points: &[[f64; 2]], period: f64) -> Result<(), String> {
    if points.len() < 2 {
        return Err(format!("needs at least 2 points, got {}", points.len()));
    }
    for (i, pt) in points.iter().enumerate() {
        if !pt[0].is_finite() || !pt[1].is_finite() {
            return Err(format!("point {i} is not finite: {pt:?}"));
        }
        if pt[0] < 0.0 || pt[0] >= period {
            return Err(format!(
                "point {i} has x = {} outside [0, period = {period})",
                pt[0]
            ));
        }
        if i > 0 && pt[0] <= points[i - 1][0] {
            return Err(format!(
                "x must increase strictly: point {i} has x = {} after {}",
                pt[0],
                points[i - 1][0]
            ));
        }
    }
    Ok(())
}

/// A pore traced as an outline, from `points` or a `file` (relative to the manifest),
/// scaled by `scale`.
/// A traced outline: a pore shape where it is star-shaped about its centroid (every
/// scheme runs it), else an outline only `curve` runs (refused for the others in
/// [`run_spec`]).
fn outline(p: &Params, src: Source) -> Result<Substrate, SceneError> {
    let scale: f64 = p.value(src, &SCALE)?.unwrap_or(1.0);
    let points: Option<Vec<[f64; 2]>> = p.value(src, &POINTS)?;
    let file: Option<String> = p.value(src, &FILE)?;
    let (outline, traced, key) = match (points, file) {
        (Some(_), Some(_)) => {
            return Err(p.fail(src, FILE.key, "give `points` or `file`, not both".into()))
        }
        (None, None) => {
            return Err(src.at(
                "geometry",
                "shape `outline` needs `points` or `file`".into(),
            ))
        }
        (Some(points), None) => {
            let scaled: Vec<[f64; 2]> = points
                .iter()
                .map(|q| [q[0] * scale, q[1] * scale])
                .collect();
            let outline = Outline::new(&scaled)
                .map_err(|e| p.fail(src, POINTS.key, e.describe(|i| format!("point {i}"))))?;
            (outline, None, POINTS.key)
        }
        (None, Some(file)) => {
            let (outline, traced) = outline_file(&file, scale, src)
                .map_err(|message| p.fail(src, FILE.key, message))?;
            (outline, Some(traced), FILE.key)
        }
    };
    let traced = traced.map(std::sync::Arc::new);
    match PoreShape::star_polygon(outline.points(), None) {
        Ok(mut shape) => {
            shape.traced = traced;
            Ok(Substrate::Pore(shape))
        }
        Err(StarShapeError::NotStarShaped(..)) => {
            Ok(Substrate::Outline(OutlinePore { outline, traced }))
        }
        Err(other) => Err(p.fail(src, key, other.to_string())),
    }
}

/// An outline file's outline and its provenance, or what is wrong with it (naming the
/// file as resolved and its line).
fn outline_file(file: &str, scale: f64, src: Source) -> Result<(Outline, TracedFile), String> {
    let path = std::path::Path::new(src.file)
        .parent()
        .unwrap_or(std::path::Path::new(""))
        .join(file);
    let bytes = std::fs::read(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let text = String::from_utf8(bytes)
        .map_err(|_| format!("{} is not a text file (UTF-8)", path.display()))?;
    let read = outline::parse_points(&text, scale)
        .map_err(|(line, why)| format!("{}:{line}: {why}", path.display()))?;
    let points: Vec<[f64; 2]> = read.iter().map(|(q, _)| *q).collect();
    let outline = Outline::new(&points).map_err(|e| {
        let at = |i: usize| format!("line {}", read.get(i).map_or(0, |r| r.1));
        format!("{}: {}", path.display(), e.describe(at))
    })?;
    let digest = super::hash::fnv1a(text.bytes());
    Ok((outline, TracedFile { text, digest }))
}

/// A regular polygon, by its side or its perimeter (not both).
fn polygon(p: &Params, src: Source, shape: ShapeName, why: &str) -> Result<Substrate, SceneError> {
    let sides = match shape {
        ShapeName::Triangle => 3,
        ShapeName::Square => 4,
        ShapeName::Hexagon => 6,
        _ => required(src, &SIDES, p.value(src, &SIDES)?, why)?,
    };
    let side = match (
        p.value::<f64>(src, &SIDE)?,
        p.value::<f64>(src, &PERIMETER)?,
    ) {
        (Some(_), Some(_)) => {
            return Err(p.fail(src, SIDE.key, "give `side` or `perimeter`, not both".into()))
        }
        (Some(s), None) => s,
        (None, Some(per)) => per / sides as f64,
        (None, None) => {
            return Err(src.at(
                "geometry",
                format!("shape `{shape}` needs `side` or `perimeter`"),
            ))
        }
    };
    let rotation: f64 = p.value(src, &ROTATION)?.unwrap_or(0.0);
    Ok(Substrate::Pore(PoreShape::regular_polygon(
        sides as usize,
        side,
        rotation.to_radians(),
    )))
}

fn physics(p: &Params, src: Source) -> Result<Physics, SceneError> {
    let d = Physics::default();
    let kappa0 = p.value(src, &KAPPA0)?;
    let sensing_length: Option<f64> = p.value(src, &SENSING_LENGTH)?;
    let law = p
        .value::<String>(src, &SECRETION_LAW)?
        .map(|name| name.parse::<LawName>());
    let secretion_law = match (law, kappa0) {
        (Some(Ok(LawName::ConcaveSmooth)), Some(kappa0)) => SecretionLaw::ConcaveSmooth {
            kappa0,
            sensing_length: sensing_length.unwrap_or(0.0),
        },
        (Some(Ok(LawName::ConcaveSmooth)), None) => {
            return Err(p.fail(
                src,
                SECRETION_LAW.key,
                "`secretion_law: concave-smooth` needs `kappa0`, the curvature scale (1/mm) over which secretion rises from 0 (κ ≥ kappa0) to kf0 (κ ≤ −kappa0)".into(),
            ))
        }
        (_, Some(_)) => {
            return Err(p.fail(
                src,
                KAPPA0.key,
                "applies to `secretion_law: concave-smooth` only".into(),
            ))
        }
        (None | Some(Ok(LawName::Constant)), None) => SecretionLaw::Constant,
        (Some(Ok(LawName::ConcaveOnly)), None) => SecretionLaw::ConcaveOnly,
        (Some(Err(e)), None) => return Err(p.fail(src, SECRETION_LAW.key, e.to_string())),
    };
    if sensing_length.is_some() && !matches!(secretion_law, SecretionLaw::ConcaveSmooth { .. }) {
        // The paper's law jumps at κ = 0, where a straight side's sensed curvature still is.
        return Err(p.fail(
            src,
            SENSING_LENGTH.key,
            "applies to `secretion_law: concave-smooth` only".into(),
        ));
    }
    Ok(Physics {
        diffusivity: required(src, &DIFFUSIVITY, p.value(src, &DIFFUSIVITY)?, "")?,
        depletion_rate: p.value(src, &DEPLETION_RATE)?.unwrap_or(d.depletion_rate),
        kf0: p.value(src, &KF0)?.unwrap_or(d.kf0),
        rho0: p.value(src, &RHO0)?.unwrap_or(d.rho0),
        secretion_law,
    })
}

/// The parameters `scheme: auto` chooses itself, so a manifest of it may not give them.
const CHOSEN_BY_AUTO: [&Param; 8] = [
    &INTEGRATOR,
    &CELLS,
    &DT,
    &SAFETY,
    &SYMMETRY,
    &RECONSTRUCTION,
    &FRONT,
    &TIME_TOLERANCE,
];

fn numerics(p: &Params, src: Source) -> Result<Numerics, SceneError> {
    let name = required(src, &SCHEME, p.value::<String>(src, &SCHEME)?, "")?;
    let named = name
        .parse::<SchemeName>()
        .map_err(|e| p.fail(src, SCHEME.key, e.to_string()))?;
    let tolerance = p.value(src, &TOLERANCE)?;
    let scheme = match named {
        SchemeName::Auto => return auto(p, src, tolerance),
        SchemeName::Kt => Scheme::Kt,
        SchemeName::Fd => Scheme::Fd,
        SchemeName::Curve => Scheme::Curve,
    };
    if tolerance.is_some() {
        return Err(p.fail(src, TOLERANCE.key, format!("applies to `scheme: auto` only; scheme `{name}` runs the grid and step it is given")));
    }
    // fd is the paper's finite differences, with its own time stepping and upwind front.
    let kt_only = |q: &Param, why: &str| -> Result<(), SceneError> {
        if scheme == Scheme::Fd && p.has(q.key) {
            return Err(p.fail(src, q.key, why.into()));
        }
        Ok(())
    };
    kt_only(&INTEGRATOR, "scheme `fd` is semi-implicit with its own time stepping; `integrator` applies to `kt` only")?;
    kt_only(
        &RECONSTRUCTION,
        "applies to `kt` only (`fd` is finite differences)",
    )?;
    kt_only(
        &FRONT,
        "applies to `kt` only (`fd` updates the front by upwind differences already)",
    )?;
    kt_only(
        &STARTING_CELLS,
        "applies to `kt` only (`fd` starts from ρ0 at points, not from cells)",
    )?;
    // curve tracks a polygon: no grid of cells in R(θ) to reconstruct, reduce or
    // start from, and a time stepping of its own.
    let curve_refuses = |q: &Param, why: &str| -> Result<(), SceneError> {
        if scheme == Scheme::Curve && p.has(q.key) {
            return Err(p.fail(
                src,
                q.key,
                format!("{why} (scheme `curve` tracks the outline as a polygon)"),
            ));
        }
        Ok(())
    };
    curve_refuses(
        &INTEGRATOR,
        "applies to `kt` only: `curve` splits implicit diffusion from its motion's SSP-RK3",
    )?;
    curve_refuses(&RECONSTRUCTION, "applies to `kt` only")?;
    curve_refuses(
        &FRONT,
        "applies to `kt` only: `curve` moves its vertices by Huygens' rule",
    )?;
    curve_refuses(
        &STARTING_CELLS,
        "applies to `kt` only: `curve` starts each vertex from ρ0 × its dual length",
    )?;
    curve_refuses(
        &SYMMETRY,
        "applies to `kt` and `fd` only: `curve` solves the whole outline",
    )?;
    curve_refuses(
        &TIME_TOLERANCE,
        "applies to `kt` and `fd` only: `curve` has no time-error control yet",
    )?;
    let integrator = p.named(src, &INTEGRATOR)?.unwrap_or(Integrator::SspRk3);
    let cells: u64 = required(src, &CELLS, p.value(src, &CELLS)?, "")?;
    let safety = p.value(src, &SAFETY)?.unwrap_or(DEFAULT_SAFETY);
    let dt = p.value(src, &DT)?;
    let (max_steps, closure_fraction, cell_error_limit) = limits(p, src)?;
    Ok(Numerics {
        scheme,
        front: p.named(src, &FRONT)?.unwrap_or(Front::Slope),
        time_tolerance: p.value(src, &TIME_TOLERANCE)?,
        integrator,
        cells: cells as usize,
        safety,
        dt,
        max_steps,
        closure_fraction,
        cell_error_limit,
        symmetry: p.value(src, &SYMMETRY)?.unwrap_or(false),
        limiter: p.named(src, &RECONSTRUCTION)?.unwrap_or(Limiter::Minmod),
        starting_cells: p
            .named(src, &STARTING_CELLS)?
            .unwrap_or(StartingCells::Metric),
    })
}

/// `scheme: auto`: the tool picks the method, grid and step; asking for them as well is a
/// mistake.
fn auto(p: &Params, src: Source, tolerance: Option<f64>) -> Result<Numerics, SceneError> {
    if let Some(q) = CHOSEN_BY_AUTO.iter().find(|q| p.has(q.key)) {
        return Err(p.fail(src, q.key, "is chosen by `scheme: auto`; give `tolerance` only (and `max_steps`, `closure_fraction`, `cell_error_limit`, `starting_cells` if needed)".into()));
    }
    let Some(tolerance) = tolerance else {
        return Err(p.fail(src, TOLERANCE.key, "`scheme: auto` needs `tolerance`: the interface-position error to meet, in mm (largest over the interface of |r − r_exact| at every output)".into()));
    };
    let mut n = Numerics::auto(tolerance);
    (n.max_steps, n.closure_fraction, n.cell_error_limit) = limits(p, src)?;
    // How the first cells are counted is the model's discretisation, which auto's solves share.
    n.starting_cells = p
        .named(src, &STARTING_CELLS)?
        .unwrap_or(StartingCells::Metric);
    Ok(n)
}

/// `(max_steps, closure_fraction, cell_error_limit)`: the limits that end a run, which
/// every scheme and `auto` take alike.
fn limits(p: &Params, src: Source) -> Result<(u64, f64, f64), SceneError> {
    Ok((
        p.value(src, &MAX_STEPS)?.unwrap_or(DEFAULT_MAX_STEPS),
        p.value(src, &CLOSURE_FRACTION)?
            .unwrap_or(DEFAULT_CLOSURE_FRACTION),
        p.value(src, &CELL_ERROR_LIMIT)?
            .unwrap_or(DEFAULT_CELL_ERROR_LIMIT),
    ))
}

fn time(p: &Params, src: Source) -> Result<TimeSpec, SceneError> {
    let end = required(src, &END, p.value(src, &END)?, "")?;
    match (
        p.value::<f64>(src, &OUTPUT_INTERVAL)?,
        p.value::<Vec<f64>>(src, &OUTPUT_TIMES)?,
    ) {
        (Some(_), Some(_)) => Err(p.fail(
            src,
            OUTPUT_TIMES.key,
            "give `output_interval` or `output_times`, not both".into(),
        )),
        (Some(every), None) => {
            if end / every > MAX_OUTPUTS {
                return Err(p.fail(
                    src,
                    OUTPUT_INTERVAL.key,
                    format!("asks for {:.0} outputs; at most {MAX_OUTPUTS}", end / every),
                ));
            }
            Ok(TimeSpec::every(end, every))
        }
        (None, Some(times)) => {
            if times.len() as f64 > MAX_OUTPUTS {
                return Err(p.fail(
                    src,
                    OUTPUT_TIMES.key,
                    format!("lists {} outputs; at most {MAX_OUTPUTS}", times.len()),
                ));
            }
            if let Some(v) = times
                .iter()
                .find(|v| !v.is_finite() || !(0.0..=end).contains(*v))
            {
                return Err(p.fail(
                    src,
                    OUTPUT_TIMES.key,
                    format!("{v} lies outside [0, end = {end}]"),
                ));
            }
            Ok(TimeSpec::at(end, &times))
        }
        (None, None) => Ok(TimeSpec::at(end, &[])),
    }
}
