//! A scene: the parameter set of one run, as YAML.
//!
//! ```yaml
//! name: square-pore
//! geometry: {shape: square, perimeter: 9}     # mm
//! physics:  {diffusivity: 0.005, depletion_rate: 0, secretion_law: constant}
//! numerics: {scheme: kt, integrator: ssp-rk3, cells: 512}
//! time:     {end: 26, output_interval: 2.6}   # days
//! ```
//! Every key is checked before anything runs: unknown keys, wrong types, missing keys,
//! values out of range and impossible shapes are errors naming file, line and key.

use super::error::SceneError;
use super::locate::locate;
use crate::geometry::{PoreShape, Substrate, TrenchProfile};
use crate::model::{Physics, SecretionLaw};
use crate::numerics::Integrator;
use crate::simulation::{
    Numerics, RunSpec, Scheme, TimeSpec, DEFAULT_CLOSURE_FRACTION, DEFAULT_MAX_STEPS,
    DEFAULT_SAFETY,
};
use serde::Deserialize;
use std::f64::consts::TAU;
use std::path::Path;

/// A parsed, validated scene.
#[derive(Clone, Debug)]
pub struct Scene {
    pub name: String,
    pub spec: RunSpec,
    /// The file's text, verbatim.
    pub text: String,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct SceneDoc {
    name: Option<String>,
    description: Option<String>,
    geometry: GeometryDoc,
    physics: PhysicsDoc,
    numerics: NumericsDoc,
    time: TimeDoc,
}

/// All geometry keys of all shapes; which ones a shape takes is checked in `substrate`.
#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
struct GeometryDoc {
    shape: String,
    period: Option<f64>,
    mean: Option<f64>,
    amplitude: Option<f64>,
    wavenumber: Option<u32>,
    height: Option<f64>,
    points: Option<Vec<[f64; 2]>>,
    radius: Option<f64>,
    sides: Option<u32>,
    perimeter: Option<f64>,
    side: Option<f64>,
    rotation: Option<f64>,
    arm_length: Option<f64>,
    width: Option<f64>,
    vertices: Option<Vec<[f64; 2]>>,
    centre: Option<[f64; 2]>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct PhysicsDoc {
    diffusivity: f64,
    depletion_rate: Option<f64>,
    kf0: Option<f64>,
    rho0: Option<f64>,
    secretion_law: Option<String>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct NumericsDoc {
    scheme: String,
    cells: usize,
    integrator: Option<String>,
    safety: Option<f64>,
    dt: Option<f64>,
    max_steps: Option<u64>,
    closure_fraction: Option<f64>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct TimeDoc {
    end: f64,
    output_interval: Option<f64>,
    output_times: Option<Vec<f64>>,
}

/// Smallest grid a scheme is run on: the stencils reach two cells each way.
pub const MIN_CELLS: usize = 8;

/// Read and validate a scene file.
pub fn load_scene(path: &Path) -> Result<Scene, SceneError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| SceneError {
        file: file.clone(),
        position: None,
        key: String::new(),
        message: format!("cannot read the file: {e}"),
    })?;
    parse_scene(&text, &file)
}

/// Validate scene text; `file` names it in errors.
pub fn parse_scene(text: &str, file: &str) -> Result<Scene, SceneError> {
    let cx = Cx { text, file };
    if text.trim().is_empty() {
        return Err(cx.err(
            &[],
            "the file is empty: a scene needs geometry, physics, numerics and time".into(),
        ));
    }
    let doc: SceneDoc = serde_yaml_ng::from_str(text).map_err(|e| cx.yaml_error(&e))?;
    let _ = &doc.description;
    let substrate = cx.substrate(&doc.geometry)?;
    let physics = cx.physics(&doc.physics)?;
    let numerics = cx.numerics(&doc.numerics)?;
    let time = cx.time(&doc.time)?;
    Ok(Scene {
        name: doc.name.unwrap_or_else(|| file_stem(file)),
        spec: RunSpec {
            substrate,
            physics,
            numerics,
            time,
        },
        text: text.to_string(),
    })
}

fn file_stem(file: &str) -> String {
    Path::new(file)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "scene".into())
}

/// Error context: the text and its name.
struct Cx<'a> {
    text: &'a str,
    file: &'a str,
}

impl Cx<'_> {
    fn err(&self, path: &[&str], message: String) -> SceneError {
        SceneError {
            file: self.file.to_string(),
            position: if path.is_empty() {
                None
            } else {
                locate(self.text, path)
            },
            key: path.join("."),
            message,
        }
    }

    fn yaml_error(&self, e: &serde_yaml_ng::Error) -> SceneError {
        let full = e.to_string();
        // serde_yaml_ng writes "path.to.key: message at line L column C".
        let body = match full.rfind(" at line ") {
            Some(p) => &full[..p],
            None => &full,
        };
        let (key, message) = match body.split_once(": ") {
            Some((k, m)) if !k.contains(' ') => (k.to_string(), m.to_string()),
            _ => (String::new(), body.to_string()),
        };
        let key = match unknown_or_missing(&message) {
            Some(field) if key.is_empty() => field,
            Some(field) => format!("{key}.{field}"),
            None => key,
        };
        SceneError {
            file: self.file.to_string(),
            position: e.location().map(|l| (l.line(), l.column())),
            key,
            message,
        }
    }

    fn finite(&self, path: &[&str], v: f64) -> Result<f64, SceneError> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.err(path, format!("must be a finite number, got {v}")))
        }
    }
    fn positive(&self, path: &[&str], v: f64) -> Result<f64, SceneError> {
        if self.finite(path, v)? > 0.0 {
            Ok(v)
        } else {
            Err(self.err(path, format!("must be > 0, got {v}")))
        }
    }
    fn non_negative(&self, path: &[&str], v: f64) -> Result<f64, SceneError> {
        if self.finite(path, v)? >= 0.0 {
            Ok(v)
        } else {
            Err(self.err(path, format!("must be ≥ 0, got {v}")))
        }
    }
    fn required<T: Copy>(&self, path: &[&str], shape: &str, v: Option<T>) -> Result<T, SceneError> {
        v.ok_or_else(|| {
            let mut e = self.err(
                &path[..1],
                format!("shape `{shape}` needs the key `{}`", path[1]),
            );
            e.key = path.join(".");
            e
        })
    }

    fn substrate(&self, g: &GeometryDoc) -> Result<Substrate, SceneError> {
        let shape = g.shape.as_str();
        let allowed: &[&str] = match shape {
            "cosine" => &["mean", "amplitude", "wavenumber", "period"],
            "flat" => &["height", "period"],
            "piecewise-linear" => &["points", "period"],
            "circle" | "semicircle" => &["radius"],
            "polygon" => &["sides", "perimeter", "side", "rotation"],
            "triangle" | "square" | "hexagon" => &["perimeter", "side", "rotation"],
            "cross" => &["arm_length", "width"],
            "star-polygon" => &["vertices", "centre"],
            other => {
                return Err(self.err(
                    &["geometry", "shape"],
                    format!("unknown shape `{other}`; expected one of cosine, flat, piecewise-linear (trenches), circle, semicircle, polygon, triangle, square, hexagon, cross, star-polygon (pores)"),
                ))
            }
        };
        let present = [
            ("period", g.period.is_some()),
            ("mean", g.mean.is_some()),
            ("amplitude", g.amplitude.is_some()),
            ("wavenumber", g.wavenumber.is_some()),
            ("height", g.height.is_some()),
            ("points", g.points.is_some()),
            ("radius", g.radius.is_some()),
            ("sides", g.sides.is_some()),
            ("perimeter", g.perimeter.is_some()),
            ("side", g.side.is_some()),
            ("rotation", g.rotation.is_some()),
            ("arm_length", g.arm_length.is_some()),
            ("width", g.width.is_some()),
            ("vertices", g.vertices.is_some()),
            ("centre", g.centre.is_some()),
        ];
        if let Some((key, _)) = present.iter().find(|(k, p)| *p && !allowed.contains(k)) {
            return Err(self.err(
                &["geometry", key],
                format!(
                    "shape `{shape}` does not take `{key}`; it takes {}",
                    allowed.join(", ")
                ),
            ));
        }
        let period = match g.period {
            Some(p) => self.positive(&["geometry", "period"], p)?,
            None => TAU,
        };
        let key = |k: &'static str| ["geometry", k];
        Ok(match shape {
            "cosine" => {
                let mean =
                    self.finite(&key("mean"), self.required(&key("mean"), shape, g.mean)?)?;
                let amplitude = self.finite(
                    &key("amplitude"),
                    self.required(&key("amplitude"), shape, g.amplitude)?,
                )?;
                let wavenumber = g.wavenumber.unwrap_or(1);
                if wavenumber == 0 {
                    return Err(self.err(
                        &key("wavenumber"),
                        "must be ≥ 1 (use shape `flat` for a flat trench)".into(),
                    ));
                }
                Substrate::Trench(TrenchProfile::Cosine {
                    mean,
                    amplitude,
                    wavenumber,
                    period,
                })
            }
            "flat" => Substrate::Trench(TrenchProfile::Flat {
                height: self.finite(&key("height"), g.height.unwrap_or(0.0))?,
                period,
            }),
            "piecewise-linear" => {
                let points = g.points.clone().ok_or_else(|| {
                    self.err(
                        &["geometry"],
                        format!("shape `{shape}` needs the key `points`"),
                    )
                })?;
                if points.len() < 2 {
                    return Err(self.err(
                        &key("points"),
                        format!("needs at least 2 points, got {}", points.len()),
                    ));
                }
                for (i, p) in points.iter().enumerate() {
                    if !p[0].is_finite() || !p[1].is_finite() {
                        return Err(
                            self.err(&key("points"), format!("point {i} is not finite: {p:?}"))
                        );
                    }
                    if p[0] < 0.0 || p[0] >= period {
                        return Err(self.err(
                            &key("points"),
                            format!("point {i} has x = {} outside [0, period = {period})", p[0]),
                        ));
                    }
                    if i > 0 && p[0] <= points[i - 1][0] {
                        return Err(self.err(
                            &key("points"),
                            format!(
                                "x must increase strictly: point {i} has x = {} after {}",
                                p[0],
                                points[i - 1][0]
                            ),
                        ));
                    }
                }
                Substrate::Trench(TrenchProfile::PiecewiseLinear { points, period })
            }
            "circle" => Substrate::Pore(PoreShape::circle(self.positive(
                &key("radius"),
                self.required(&key("radius"), shape, g.radius)?,
            )?)),
            "semicircle" => Substrate::Pore(PoreShape::semicircle(self.positive(
                &key("radius"),
                self.required(&key("radius"), shape, g.radius)?,
            )?)),
            "polygon" | "triangle" | "square" | "hexagon" => {
                let sides = match shape {
                    "triangle" => 3,
                    "square" => 4,
                    "hexagon" => 6,
                    _ => self.required(&key("sides"), shape, g.sides)?,
                };
                if sides < 3 {
                    return Err(self.err(
                        &key("sides"),
                        format!("a polygon needs at least 3 sides, got {sides}"),
                    ));
                }
                let side = match (g.side, g.perimeter) {
                    (Some(_), Some(_)) => {
                        return Err(
                            self.err(&key("side"), "give `side` or `perimeter`, not both".into())
                        )
                    }
                    (Some(s), None) => self.positive(&key("side"), s)?,
                    (None, Some(p)) => self.positive(&key("perimeter"), p)? / f64::from(sides),
                    (None, None) => {
                        return Err(self.err(
                            &["geometry"],
                            format!("shape `{shape}` needs `side` or `perimeter`"),
                        ))
                    }
                };
                let rotation = self.finite(&key("rotation"), g.rotation.unwrap_or(0.0))?;
                Substrate::Pore(PoreShape::regular_polygon(
                    sides as usize,
                    side,
                    rotation.to_radians(),
                ))
            }
            "cross" => {
                let arm = self.positive(
                    &key("arm_length"),
                    self.required(&key("arm_length"), shape, g.arm_length)?,
                )?;
                let width =
                    self.positive(&key("width"), self.required(&key("width"), shape, g.width)?)?;
                if arm <= width / 2.0 {
                    return Err(self.err(
                        &key("arm_length"),
                        format!(
                            "must exceed width/2 = {} for the arms to exist, got {arm}",
                            width / 2.0
                        ),
                    ));
                }
                Substrate::Pore(PoreShape::cross(arm, width))
            }
            "star-polygon" => {
                let vertices = g.vertices.clone().ok_or_else(|| {
                    self.err(
                        &["geometry"],
                        format!("shape `{shape}` needs the key `vertices`"),
                    )
                })?;
                if let Some(c) = g.centre {
                    if !c[0].is_finite() || !c[1].is_finite() {
                        return Err(self.err(&key("centre"), format!("must be finite, got {c:?}")));
                    }
                }
                Substrate::Pore(
                    PoreShape::star_polygon(&vertices, g.centre)
                        .map_err(|e| self.err(&key("vertices"), e.to_string()))?,
                )
            }
            _ => unreachable!("shape names were checked above"),
        })
    }

    fn physics(&self, p: &PhysicsDoc) -> Result<Physics, SceneError> {
        let d = Physics::default();
        let secretion_law = match p.secretion_law.as_deref() {
            None | Some("constant") => SecretionLaw::Constant,
            Some("concave-only") => SecretionLaw::ConcaveOnly,
            Some(other) => {
                return Err(self.err(
                    &["physics", "secretion_law"],
                    format!("unknown secretion law `{other}`; expected constant or concave-only"),
                ))
            }
        };
        Ok(Physics {
            diffusivity: self.non_negative(&["physics", "diffusivity"], p.diffusivity)?,
            depletion_rate: self.non_negative(
                &["physics", "depletion_rate"],
                p.depletion_rate.unwrap_or(d.depletion_rate),
            )?,
            kf0: self.positive(&["physics", "kf0"], p.kf0.unwrap_or(d.kf0))?,
            rho0: self.positive(&["physics", "rho0"], p.rho0.unwrap_or(d.rho0))?,
            secretion_law,
        })
    }

    fn numerics(&self, n: &NumericsDoc) -> Result<Numerics, SceneError> {
        let scheme = match n.scheme.as_str() {
            "kt" => Scheme::Kt,
            "fd" => Scheme::Fd,
            other => {
                return Err(self.err(
                    &["numerics", "scheme"],
                    format!("unknown scheme `{other}`; expected kt or fd"),
                ))
            }
        };
        let integrator = match (scheme, n.integrator.as_deref()) {
            (_, None) => Integrator::SspRk3,
            (Scheme::Fd, Some(_)) => {
                return Err(self.err(
                    &["numerics", "integrator"],
                    "scheme `fd` is semi-implicit with its own time stepping; `integrator` applies to `kt` only".into(),
                ))
            }
            (_, Some("euler")) => Integrator::Euler,
            (_, Some("ssp-rk2")) => Integrator::SspRk2,
            (_, Some("ssp-rk3")) => Integrator::SspRk3,
            (_, Some(other)) => {
                return Err(self.err(&["numerics", "integrator"], format!("unknown integrator `{other}`; expected euler, ssp-rk2 or ssp-rk3")))
            }
        };
        if n.cells < MIN_CELLS {
            return Err(self.err(
                &["numerics", "cells"],
                format!("must be at least {MIN_CELLS}, got {}", n.cells),
            ));
        }
        let safety = self.positive(&["numerics", "safety"], n.safety.unwrap_or(DEFAULT_SAFETY))?;
        if safety > 1.0 {
            return Err(self.err(
                &["numerics", "safety"],
                format!("is the fraction of the stability limit to use and must be ≤ 1, got {safety} (force a step with `dt` instead)"),
            ));
        }
        let dt = match n.dt {
            Some(dt) => Some(self.positive(&["numerics", "dt"], dt)?),
            None => None,
        };
        let max_steps = n.max_steps.unwrap_or(DEFAULT_MAX_STEPS);
        if max_steps == 0 {
            return Err(self.err(&["numerics", "max_steps"], "must be ≥ 1, got 0".into()));
        }
        let closure_fraction = self.positive(
            &["numerics", "closure_fraction"],
            n.closure_fraction.unwrap_or(DEFAULT_CLOSURE_FRACTION),
        )?;
        if closure_fraction >= 1.0 {
            return Err(self.err(
                &["numerics", "closure_fraction"],
                format!("must be < 1, got {closure_fraction}"),
            ));
        }
        Ok(Numerics {
            scheme,
            integrator,
            cells: n.cells,
            safety,
            dt,
            max_steps,
            closure_fraction,
        })
    }

    fn time(&self, t: &TimeDoc) -> Result<TimeSpec, SceneError> {
        let end = self.positive(&["time", "end"], t.end)?;
        match (t.output_interval, &t.output_times) {
            (Some(_), Some(_)) => Err(self.err(
                &["time", "output_times"],
                "give `output_interval` or `output_times`, not both".into(),
            )),
            (Some(every), None) => {
                let every = self.positive(&["time", "output_interval"], every)?;
                if end / every > 1e6 {
                    return Err(self.err(
                        &["time", "output_interval"],
                        format!("asks for {:.0} outputs; at most 1e6", end / every),
                    ));
                }
                Ok(TimeSpec::every(end, every))
            }
            (None, Some(times)) => {
                for &v in times {
                    let v = self.finite(&["time", "output_times"], v)?;
                    if !(0.0..=end).contains(&v) {
                        return Err(self.err(
                            &["time", "output_times"],
                            format!("{v} lies outside [0, end = {end}]"),
                        ));
                    }
                }
                Ok(TimeSpec::at(end, times))
            }
            (None, None) => Ok(TimeSpec::at(end, &[])),
        }
    }
}

/// The field named in serde's "unknown field `x`" / "missing field `x`" / "duplicate field `x`".
fn unknown_or_missing(message: &str) -> Option<String> {
    for prefix in ["unknown field `", "missing field `", "duplicate field `"] {
        if let Some(rest) = message.strip_prefix(prefix) {
            return rest.split('`').next().map(str::to_string);
        }
    }
    None
}
