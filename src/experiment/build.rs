//! From one run's resolved parameters to a [`RunSpec`], checking every value.

use super::error::SceneError;
use super::params::{Params, Source};
use super::registry::{
    AMPLITUDE, ARM_LENGTH, CELLS, CELL_ERROR_LIMIT, CENTRE, CLOSURE_FRACTION, DEPLETION_RATE,
    DIFFUSIVITY, DT, END, FRONT, HEIGHT, INTEGRATOR, KAPPA0, KF0, MAX_STEPS, MEAN, OUTPUT_INTERVAL,
    OUTPUT_TIMES, PERIMETER, PERIOD, POINTS, RADIUS, RECONSTRUCTION, RHO0, ROTATION, SAFETY,
    SCHEME, SECRETION_LAW, SENSING_LENGTH, SHAPE, SIDE, SIDES, STARTING_CELLS, SYMMETRY,
    TIME_TOLERANCE, TOLERANCE, VERTICES, WAVENUMBER, WIDTH,
};
use crate::geometry::{Kind, PoreShape, ShapeName, Substrate, TrenchProfile};
use crate::model::secretion::LawName;
use crate::model::{Physics, SecretionLaw};
use crate::numerics::reconstruction::Limiter;
use crate::numerics::{Front, Integrator, StartingCells, MIN_CELLS};
use crate::simulation::{
    Numerics, RunSpec, Scheme, SchemeName, TimeSpec, DEFAULT_CELL_ERROR_LIMIT,
    DEFAULT_CLOSURE_FRACTION, DEFAULT_MAX_STEPS, DEFAULT_SAFETY, MAX_SAFETY,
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

fn required<T>(src: Source, key: &str, v: Option<T>, why: &str) -> Result<T, SceneError> {
    v.ok_or_else(|| {
        let section = key.split('.').next().unwrap_or(key);
        let mut e = src.at(
            section,
            format!(
                "missing key `{}`{why}",
                key.rsplit('.').next().unwrap_or(key)
            ),
        );
        e.key = key.to_string();
        e
    })
}

fn substrate(p: &Params, src: Source) -> Result<Substrate, SceneError> {
    let name = required(src, SHAPE.key, p.text(src, SHAPE.key)?, "")?;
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
        .filter(|k| **k != "shape")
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
    let why = format!(" (shape `{shape}` needs it)");
    let period = p.positive(src, PERIOD.key)?.unwrap_or(TAU);
    Ok(match shape {
        ShapeName::Cosine => {
            let mean = required(src, MEAN.key, p.finite(src, MEAN.key)?, &why)?;
            let amplitude = required(src, AMPLITUDE.key, p.finite(src, AMPLITUDE.key)?, &why)?;
            let wavenumber = p.count(src, WAVENUMBER.key)?.unwrap_or(1);
            if wavenumber == 0 || wavenumber > u64::from(u32::MAX) {
                return Err(p.fail(src, WAVENUMBER.key, format!("must be a whole number ≥ 1 (use shape `flat` for a flat trench), got {wavenumber}")));
            }
            Substrate::Trench(TrenchProfile::Cosine {
                mean,
                amplitude,
                wavenumber: wavenumber as u32,
                period,
            })
        }
        ShapeName::Flat => Substrate::Trench(TrenchProfile::Flat {
            height: p.finite(src, HEIGHT.key)?.unwrap_or(0.0),
            period,
        }),
        ShapeName::PiecewiseLinear => {
            let points = required(src, POINTS.key, p.pairs(src, POINTS.key)?, &why)?;
            let key = POINTS.key;
            if points.len() < 2 {
                return Err(p.fail(
                    src,
                    key,
                    format!("needs at least 2 points, got {}", points.len()),
                ));
            }
            for (i, pt) in points.iter().enumerate() {
                if !pt[0].is_finite() || !pt[1].is_finite() {
                    return Err(p.fail(src, key, format!("point {i} is not finite: {pt:?}")));
                }
                if pt[0] < 0.0 || pt[0] >= period {
                    return Err(p.fail(
                        src,
                        key,
                        format!("point {i} has x = {} outside [0, period = {period})", pt[0]),
                    ));
                }
                if i > 0 && pt[0] <= points[i - 1][0] {
                    return Err(p.fail(
                        src,
                        key,
                        format!(
                            "x must increase strictly: point {i} has x = {} after {}",
                            pt[0],
                            points[i - 1][0]
                        ),
                    ));
                }
            }
            Substrate::Trench(TrenchProfile::PiecewiseLinear { points, period })
        }
        ShapeName::Circle | ShapeName::Semicircle => {
            let r = required(src, RADIUS.key, p.positive(src, RADIUS.key)?, &why)?;
            Substrate::Pore(if shape == ShapeName::Circle {
                PoreShape::circle(r)
            } else {
                PoreShape::semicircle(r)
            })
        }
        ShapeName::Polygon | ShapeName::Triangle | ShapeName::Square | ShapeName::Hexagon => {
            let sides = match shape {
                ShapeName::Triangle => 3,
                ShapeName::Square => 4,
                ShapeName::Hexagon => 6,
                _ => required(src, SIDES.key, p.count(src, SIDES.key)?, &why)?,
            };
            if !(3..=100_000).contains(&sides) {
                return Err(p.fail(
                    src,
                    SIDES.key,
                    format!("a polygon needs 3 to 100000 sides, got {sides}"),
                ));
            }
            let side = match (p.positive(src, SIDE.key)?, p.positive(src, PERIMETER.key)?) {
                (Some(_), Some(_)) => {
                    return Err(p.fail(
                        src,
                        SIDE.key,
                        "give `side` or `perimeter`, not both".into(),
                    ))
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
            let rotation = p.finite(src, ROTATION.key)?.unwrap_or(0.0);
            Substrate::Pore(PoreShape::regular_polygon(
                sides as usize,
                side,
                rotation.to_radians(),
            ))
        }
        ShapeName::Cross => {
            let arm = required(src, ARM_LENGTH.key, p.positive(src, ARM_LENGTH.key)?, &why)?;
            let width = required(src, WIDTH.key, p.positive(src, WIDTH.key)?, &why)?;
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
        ShapeName::StarPolygon => {
            let vertices = required(src, VERTICES.key, p.pairs(src, VERTICES.key)?, &why)?;
            let centre = p.pair(src, CENTRE.key)?;
            if let Some(c) = centre {
                if !c[0].is_finite() || !c[1].is_finite() {
                    return Err(p.fail(src, CENTRE.key, format!("must be finite, got {c:?}")));
                }
            }
            Substrate::Pore(
                PoreShape::star_polygon(&vertices, centre)
                    .map_err(|e| p.fail(src, VERTICES.key, e.to_string()))?,
            )
        }
    })
}

fn physics(p: &Params, src: Source) -> Result<Physics, SceneError> {
    let d = Physics::default();
    let kappa0 = p.positive(src, KAPPA0.key)?;
    let sensing_length = p.non_negative(src, SENSING_LENGTH.key)?;
    let law = p
        .text(src, SECRETION_LAW.key)?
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
        diffusivity: required(
            src,
            DIFFUSIVITY.key,
            p.non_negative(src, DIFFUSIVITY.key)?,
            "",
        )?,
        depletion_rate: p
            .non_negative(src, DEPLETION_RATE.key)?
            .unwrap_or(d.depletion_rate),
        kf0: p.positive(src, KF0.key)?.unwrap_or(d.kf0),
        rho0: p.positive(src, RHO0.key)?.unwrap_or(d.rho0),
        secretion_law,
    })
}

fn numerics(p: &Params, src: Source) -> Result<Numerics, SceneError> {
    let name = required(src, SCHEME.key, p.text(src, SCHEME.key)?, "")?;
    let named = name
        .parse::<SchemeName>()
        .map_err(|e| p.fail(src, SCHEME.key, e.to_string()))?;
    let scheme = match named {
        SchemeName::Kt | SchemeName::Auto => Scheme::Kt,
        SchemeName::Fd => Scheme::Fd,
    };
    let tolerance = p.positive(src, TOLERANCE.key)?;
    let starting_cells = match p.text(src, STARTING_CELLS.key)?.as_deref() {
        None => StartingCells::Metric,
        Some(_) if scheme == Scheme::Fd => {
            return Err(p.fail(
                src,
                STARTING_CELLS.key,
                "applies to `kt` only (`fd` starts from ρ0 at points, not from cells)".into(),
            ))
        }
        Some(name) => name
            .parse::<StartingCells>()
            .map_err(|e| p.fail(src, STARTING_CELLS.key, e.to_string()))?,
    };
    if named == SchemeName::Auto {
        // The tool picks the method, grid and step; asking for them as well is a mistake.
        for key in [
            "integrator",
            "cells",
            "dt",
            "safety",
            "symmetry",
            "reconstruction",
            "front",
            "time_tolerance",
        ] {
            let key = format!("numerics.{key}");
            if p.has(&key) {
                return Err(p.fail(src, &key, "is chosen by `scheme: auto`; give `tolerance` only (and `max_steps`, `closure_fraction`, `cell_error_limit` if needed)".into()));
            }
        }
        let Some(tolerance) = tolerance else {
            return Err(p.fail(src, TOLERANCE.key, "`scheme: auto` needs `tolerance`: the interface-position error to meet, in mm (largest over the interface of |r − r_exact| at every output)".into()));
        };
        let mut n = Numerics::auto(tolerance);
        (n.max_steps, n.closure_fraction, n.cell_error_limit) = limits(p, src)?;
        n.starting_cells = starting_cells;
        return Ok(n);
    }
    if tolerance.is_some() {
        return Err(p.fail(src, TOLERANCE.key, format!("applies to `scheme: auto` only; scheme `{name}` runs the grid and step it is given")));
    }
    let integrator = match (scheme, p.text(src, INTEGRATOR.key)?.as_deref()) {
        (_, None) => Integrator::SspRk3,
        (Scheme::Fd, Some(_)) => {
            return Err(p.fail(
                src,
                INTEGRATOR.key,
                "scheme `fd` is semi-implicit with its own time stepping; `integrator` applies to `kt` only".into(),
            ))
        }
        (_, Some(name)) => name
            .parse::<Integrator>()
            .map_err(|e| p.fail(src, INTEGRATOR.key, e.to_string()))?,
    };
    let cells = required(src, CELLS.key, p.count(src, CELLS.key)?, "")?;
    if cells < MIN_CELLS as u64 || cells > 1 << 24 {
        return Err(p.fail(
            src,
            CELLS.key,
            format!("must be between {MIN_CELLS} and {}, got {cells}", 1 << 24),
        ));
    }
    let safety = p.positive(src, SAFETY.key)?.unwrap_or(DEFAULT_SAFETY);
    if safety > MAX_SAFETY {
        return Err(p.fail(
            src,
            SAFETY.key,
            format!("is the fraction of the stability limit to use: ≤ 1 for results, up to {MAX_SAFETY} to map where a method fails; got {safety}"),
        ));
    }
    let dt = p.positive(src, DT.key)?;
    let (max_steps, closure_fraction, cell_error_limit) = limits(p, src)?;
    let limiter = match (scheme, p.text(src, RECONSTRUCTION.key)?.as_deref()) {
        (_, None) => Limiter::Minmod,
        (Scheme::Fd, Some(_)) => {
            return Err(p.fail(
                src,
                RECONSTRUCTION.key,
                "applies to `kt` only (`fd` is finite differences)".into(),
            ))
        }
        (_, Some(name)) => name
            .parse::<Limiter>()
            .map_err(|e| p.fail(src, RECONSTRUCTION.key, e.to_string()))?,
    };
    let front = match (scheme, p.text(src, FRONT.key)?.as_deref()) {
        (_, None) => Front::Slope,
        (Scheme::Fd, Some(_)) => {
            return Err(p.fail(
                src,
                FRONT.key,
                "applies to `kt` only (`fd` updates the front by upwind differences already)"
                    .into(),
            ))
        }
        (_, Some(name)) => name
            .parse::<Front>()
            .map_err(|e| p.fail(src, FRONT.key, e.to_string()))?,
    };
    Ok(Numerics {
        scheme,
        front,
        time_tolerance: p.positive(src, TIME_TOLERANCE.key)?,
        integrator,
        cells: cells as usize,
        safety,
        dt,
        max_steps,
        closure_fraction,
        cell_error_limit,
        symmetry: p.boolean(src, SYMMETRY.key)?.unwrap_or(false),
        limiter,
        starting_cells,
    })
}

/// `(max_steps, closure_fraction, cell_error_limit)`: the limits that end a run, which
/// every scheme and `auto` take alike.
fn limits(p: &Params, src: Source) -> Result<(u64, f64, f64), SceneError> {
    let max_steps = p.count(src, MAX_STEPS.key)?.unwrap_or(DEFAULT_MAX_STEPS);
    if max_steps == 0 {
        return Err(p.fail(src, MAX_STEPS.key, "must be ≥ 1, got 0".into()));
    }
    let closure_fraction = p
        .positive(src, CLOSURE_FRACTION.key)?
        .unwrap_or(DEFAULT_CLOSURE_FRACTION);
    if closure_fraction >= 1.0 {
        return Err(p.fail(
            src,
            CLOSURE_FRACTION.key,
            format!("must be < 1, got {closure_fraction}"),
        ));
    }
    let cell_error_limit = p
        .positive(src, CELL_ERROR_LIMIT.key)?
        .unwrap_or(DEFAULT_CELL_ERROR_LIMIT);
    Ok((max_steps, closure_fraction, cell_error_limit))
}

fn time(p: &Params, src: Source) -> Result<TimeSpec, SceneError> {
    let end = required(src, END.key, p.positive(src, END.key)?, "")?;
    match (
        p.positive(src, OUTPUT_INTERVAL.key)?,
        p.numbers(src, OUTPUT_TIMES.key)?,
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
            for &v in &times {
                if !v.is_finite() || !(0.0..=end).contains(&v) {
                    return Err(p.fail(
                        src,
                        OUTPUT_TIMES.key,
                        format!("{v} lies outside [0, end = {end}]"),
                    ));
                }
            }
            Ok(TimeSpec::at(end, &times))
        }
        (None, None) => Ok(TimeSpec::at(end, &[])),
    }
}
