//! What a fit estimates and how: its objective (the paper's ε or a likelihood) and its
//! free parameters, each with bounds and a scale, from the manifest's `fit:` section or
//! the command line (which wins).
//!
//! ```yaml
//! fit:
//!   objective: likelihood
//!   free:
//!     depletion_rate: {lower: 0.02, upper: 0.3}
//!     diffusivity: {lower: 1e-6, upper: 1e-2, scale: log}
//!     v0: {lower: 0.004, upper: 0.064, scale: log}
//!   profile: {points: 15}          # per free parameter; 0: no profiles
//!   hold_out: {day: 14}            # not fitted: predicted, with intervals
//!   refine: 4                      # residuals corrected to runs of 4× the cells
//! ```
//!
//! `v0 = kf0·rho0` is the initial normal speed: under every secretion law the interface
//! moves with `v = kf ρ` and `kf = kf0 χ(κ)`, so `u = kf0 ρ` obeys the density equation
//! with `u(0) = kf0 rho0` and the interface sees kf0 and rho0 only through their product.
//! The fit varies it through kf0 at the manifest's rho0.

use crate::experiment::locate::locate;
use crate::experiment::{registry, show, Manifest, SceneError};
use crate::measured::{AreaPoint, Measurements};
use crate::model::Physics;
use serde_yaml_ng::{Mapping, Value};

crate::named! {
    /// A parameter a fit can estimate.
    pub enum Free as "free parameter" {
        /// `physics.depletion_rate`, A.
        DepletionRate = "depletion_rate",
        /// `physics.diffusivity`, D.
        Diffusivity = "diffusivity",
        /// The initial normal speed `v0 = kf0·rho0` (mm/day).
        V0 = "v0",
    }
}

crate::named! {
    /// How a free parameter's range is searched: evenly in its value or in its logarithm.
    pub enum Scale as "scale" { Linear = "linear", Log = "log" }
}

crate::named! {
    /// What the fit minimises.
    pub enum Objective as "objective" {
        /// The paper's error function `ε = α ε_PTA + ε_κ` (α fixed by the grid).
        Epsilon = "epsilon",
        /// −2 log L of Gaussian area and front-distance residuals, noise levels profiled out.
        Likelihood = "likelihood",
    }
}

impl Free {
    /// The symbol reports print it with (`A = 0.31 1/day [0.27, 0.36]`).
    pub fn symbol(self) -> &'static str {
        match self {
            Free::DepletionRate => "A",
            Free::Diffusivity => "D",
            Free::V0 => "v0",
        }
    }

    /// The unit of its values.
    pub fn unit(self) -> &'static str {
        match self {
            Free::DepletionRate => registry::DEPLETION_RATE.unit,
            Free::Diffusivity => registry::DIFFUSIVITY.unit,
            // kf0 is dimensionless in the tool's units, so v0 is in rho0's.
            Free::V0 => registry::RHO0.unit,
        }
    }

    /// Its value in a run's physics.
    pub fn of(self, p: &Physics) -> f64 {
        match self {
            Free::DepletionRate => p.depletion_rate,
            Free::Diffusivity => p.diffusivity,
            Free::V0 => p.kf0 * p.rho0,
        }
    }

    /// Set it in a run's physics (v0 through kf0, rho0 kept).
    pub fn set(self, p: &mut Physics, v: f64) {
        match self {
            Free::DepletionRate => p.depletion_rate = v,
            Free::Diffusivity => p.diffusivity = v,
            Free::V0 => p.kf0 = v / p.rho0,
        }
    }

    /// Values it may take: A and D ≥ 0 (the manifest's rule), v0 > 0 (kf0 and rho0 > 0).
    fn admits(self, v: f64) -> bool {
        match self {
            Free::DepletionRate | Free::Diffusivity => v >= 0.0,
            Free::V0 => v > 0.0,
        }
    }
}

/// A free parameter with its search range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounded {
    pub free: Free,
    pub lower: f64,
    pub upper: f64,
    pub scale: Scale,
}

impl Bounded {
    /// Check the bounds: finite, lower < upper, admissible values, positive on a log
    /// scale. The error names the bound at fault (`lower` or `upper`) and why.
    pub fn new(
        free: Free,
        lower: f64,
        upper: f64,
        scale: Scale,
    ) -> Result<Bounded, (&'static str, String)> {
        for (at, v) in [("lower", lower), ("upper", upper)] {
            if !v.is_finite() {
                return Err((
                    at,
                    format!("the {at} bound must be a finite number, got {v}"),
                ));
            }
        }
        if lower >= upper {
            return Err((
                "upper",
                format!("the upper bound {upper} must be above the lower bound {lower}"),
            ));
        }
        if !free.admits(lower) {
            let rule = if free == Free::V0 { "> 0" } else { "≥ 0" };
            return Err((
                "lower",
                format!(
                    "{} must be {rule}, so the lower bound cannot be {lower}",
                    free.name()
                ),
            ));
        }
        if scale == Scale::Log && lower <= 0.0 {
            return Err((
                "lower",
                format!("a log scale needs bounds > 0, got the lower bound {lower}"),
            ));
        }
        Ok(Bounded {
            free,
            lower,
            upper,
            scale,
        })
    }

    /// Where `v` lies between the bounds, 0 to 1 on its scale (the optimiser's space).
    pub fn to_unit(&self, v: f64) -> f64 {
        match self.scale {
            Scale::Linear => (v - self.lower) / (self.upper - self.lower),
            Scale::Log => (v / self.lower).ln() / (self.upper / self.lower).ln(),
        }
    }

    /// The value at `u` of the unit range; the bounds themselves at 0 and 1 exactly.
    pub fn from_unit(&self, u: f64) -> f64 {
        if u <= 0.0 {
            return self.lower;
        }
        if u >= 1.0 {
            return self.upper;
        }
        match self.scale {
            Scale::Linear => self.lower + u * (self.upper - self.lower),
            Scale::Log => self.lower * (self.upper / self.lower).powf(u),
        }
    }

    /// `name [lower, upper] scale`, as reports print it.
    pub fn describe(&self) -> String {
        format!(
            "{} [{}, {}] {}",
            self.free.name(),
            self.lower,
            self.upper,
            self.scale.name()
        )
    }
}

/// Profile points per free parameter unless the settings say otherwise.
pub const DEFAULT_PROFILE_POINTS: usize = 15;
/// Fewest profile points a profile may ask for (0 asks for none): two each side of the
/// estimate, so that a threshold crossing can be bracketed.
pub const MIN_PROFILE_POINTS: usize = 5;

/// Observations left out of the fit and predicted from it: every measured area (and
/// traced interface) on one day.
#[derive(Clone, Debug, PartialEq)]
pub struct HoldOut {
    pub day: f64,
    /// Where it was set: the manifest's file and the key's (line, column), or the
    /// command line's flag, for errors about it.
    pub file: String,
    pub position: Option<(usize, usize)>,
}

/// A fit's settings. `free: None` lets the grid choose: the parameters it varies, over
/// its extent, on the scale its values are evenly spaced on.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    pub objective: Objective,
    pub free: Option<Vec<Bounded>>,
    /// Points of each free parameter's profile likelihood (0: no profiles).
    pub profile_points: usize,
    pub hold_out: Option<HoldOut>,
    /// The finer runs' cells over the fit's, which the likelihood's residuals are
    /// corrected to at the estimate (1: no correction; `super::discretisation`).
    pub refine: usize,
}

/// `fit.refine` at most: a correction's runs cost its square in time.
pub const MAX_REFINE: u64 = 16;

impl Default for Settings {
    fn default() -> Self {
        Settings {
            objective: Objective::Likelihood,
            free: None,
            profile_points: DEFAULT_PROFILE_POINTS,
            hold_out: None,
            refine: 1,
        }
    }
}

const FIT_KEYS: &[&str] = &["objective", "free", "profile", "hold_out", "refine"];
const BOUND_KEYS: &[&str] = &["lower", "upper", "scale"];
const PROFILE_KEYS: &[&str] = &["points"];
const HOLD_OUT_KEYS: &[&str] = &["day"];

/// A profile's point count: 0 (none) or at least [`MIN_PROFILE_POINTS`].
pub fn check_profile_points(n: usize) -> Result<usize, String> {
    if n != 0 && n < MIN_PROFILE_POINTS {
        return Err(format!(
            "a profile needs at least {MIN_PROFILE_POINTS} points (or 0 for none), got {n}"
        ));
    }
    Ok(n)
}

/// The settings of a manifest's `fit:` section (the defaults where it has none).
pub fn from_manifest(m: &Manifest) -> Result<Settings, SceneError> {
    let err = |path: &[&str], message: String| SceneError {
        file: m.file.clone(),
        position: locate(&m.text, path),
        key: path.join("."),
        message,
    };
    let root: Value =
        serde_yaml_ng::from_str(&m.text).map_err(|e| err(&[], format!("not valid YAML: {e}")))?;
    let mut s = Settings::default();
    let Some(section) = root.get("fit") else {
        return Ok(s);
    };
    let Value::Mapping(section) = section else {
        return Err(err(
            &["fit"],
            format!(
                "expected a mapping of {}, got {}",
                FIT_KEYS.join(", "),
                show(section)
            ),
        ));
    };
    for (k, v) in section {
        let k = k
            .as_str()
            .ok_or_else(|| err(&["fit"], "keys must be names".into()))?;
        match k {
            "objective" => {
                let name = v.as_str().ok_or_else(|| {
                    err(
                        &["fit", k],
                        format!(
                            "expected {}, got {}",
                            crate::names::one_of(Objective::NAMES),
                            show(v)
                        ),
                    )
                })?;
                s.objective = name
                    .parse()
                    .map_err(|e: crate::names::UnknownName| err(&["fit", k], e.to_string()))?;
            }
            "free" => s.free = Some(free_section(v, &err)?),
            "profile" => {
                let points = one_key(v, &["fit", k], PROFILE_KEYS, &err)?;
                let n = points
                    .as_u64()
                    .ok_or_else(|| {
                        err(
                            &["fit", k, "points"],
                            format!("expected a whole number of points, got {}", show(points)),
                        )
                    })
                    .and_then(|n| {
                        check_profile_points(n as usize).map_err(|e| err(&["fit", k, "points"], e))
                    })?;
                s.profile_points = n;
            }
            "hold_out" => {
                let day = one_key(v, &["fit", k], HOLD_OUT_KEYS, &err)?;
                let at = &["fit", k, "day"];
                let d = day.as_f64().filter(|d| d.is_finite() && *d >= 0.0);
                let Some(d) = d else {
                    return Err(err(at, format!("expected a day ≥ 0, got {}", show(day))));
                };
                s.hold_out = Some(HoldOut {
                    day: d,
                    file: m.file.clone(),
                    position: locate(&m.text, at),
                });
            }
            "refine" => {
                let n = v.as_u64().filter(|n| (1..=MAX_REFINE).contains(n));
                let Some(n) = n else {
                    return Err(err(
                        &["fit", k],
                        format!(
                            "expected a whole factor of cells from 1 (no correction) to {MAX_REFINE}, got {}",
                            show(v)
                        ),
                    ));
                };
                s.refine = n as usize;
            }
            other => {
                return Err(err(
                    &["fit", other],
                    format!(
                        "unknown key `{other}`; expected one of {}",
                        FIT_KEYS.join(", ")
                    ),
                ))
            }
        }
    }
    if s.refine > 1 && s.objective != Objective::Likelihood {
        return Err(err(
            &["fit", "refine"],
            "corrects the likelihood's residuals: it needs `objective: likelihood`".into(),
        ));
    }
    Ok(s)
}

/// The one key `keys[0]` of a mapping `{key: value}` (the only key its section has).
fn one_key<'v>(
    v: &'v Value,
    path: &[&str],
    keys: &[&str],
    err: &dyn Fn(&[&str], String) -> SceneError,
) -> Result<&'v Value, SceneError> {
    let Value::Mapping(m) = v else {
        return Err(err(
            path,
            format!("expected {{{}: …}}, got {}", keys.join(", "), show(v)),
        ));
    };
    for (key, _) in m {
        let key = key.as_str().unwrap_or("");
        if !keys.contains(&key) {
            let mut at = path.to_vec();
            at.push(key);
            return Err(err(
                &at,
                format!("unknown key `{key}`; expected one of {}", keys.join(", ")),
            ));
        }
    }
    m.get(keys[0])
        .ok_or_else(|| err(path, format!("missing key `{}`", keys[0])))
}

/// `free: {name: {lower, upper, scale}, …}`.
fn free_section(
    v: &Value,
    err: &dyn Fn(&[&str], String) -> SceneError,
) -> Result<Vec<Bounded>, SceneError> {
    let Value::Mapping(m) = v else {
        return Err(err(
            &["fit", "free"],
            format!(
                "expected a mapping of free parameters ({}) to {{lower, upper, scale}}, got {}",
                Free::NAMES.join(", "),
                show(v)
            ),
        ));
    };
    if m.is_empty() {
        return Err(err(&["fit", "free"], "names no free parameter".into()));
    }
    let mut out = Vec::new();
    for (k, b) in m {
        let k = k
            .as_str()
            .ok_or_else(|| err(&["fit", "free"], "keys must be names".into()))?;
        let free: Free = k
            .parse()
            .map_err(|e: crate::names::UnknownName| err(&["fit", "free", k], e.to_string()))?;
        out.push(bounds(free, k, b, err)?);
    }
    Ok(out)
}

fn bounds(
    free: Free,
    k: &str,
    v: &Value,
    err: &dyn Fn(&[&str], String) -> SceneError,
) -> Result<Bounded, SceneError> {
    let Value::Mapping(m): &Value = v else {
        return Err(err(
            &["fit", "free", k],
            format!("expected {{lower, upper, scale}}, got {}", show(v)),
        ));
    };
    let m: &Mapping = m;
    for (key, _) in m {
        let key = key.as_str().unwrap_or("");
        if !BOUND_KEYS.contains(&key) {
            return Err(err(
                &["fit", "free", k, key],
                format!(
                    "unknown key `{key}`; expected one of {}",
                    BOUND_KEYS.join(", ")
                ),
            ));
        }
    }
    let number = |key: &str| -> Result<f64, SceneError> {
        match m.get(key) {
            None => Err(err(&["fit", "free", k], format!("missing key `{key}`"))),
            Some(x) => x.as_f64().ok_or_else(|| {
                err(
                    &["fit", "free", k, key],
                    format!("expected a number, got {}", show(x)),
                )
            }),
        }
    };
    let (lower, upper) = (number("lower")?, number("upper")?);
    let scale = match m.get("scale") {
        None => Scale::Linear,
        Some(x) => x
            .as_str()
            .ok_or_else(|| crate::names::UnknownName {
                what: "scale",
                got: show(x),
                expected: Scale::NAMES,
            })
            .and_then(str::parse)
            .map_err(|e| err(&["fit", "free", k, "scale"], e.to_string()))?,
    };
    Bounded::new(free, lower, upper, scale)
        .map_err(|(at, message)| err(&["fit", "free", k, at], message))
}

/// The data split by `h`: what the fit compares (every row but the held-out day's) and
/// the held-out areas it predicts (the day's traced interfaces are held out and not
/// predicted). Refused, naming where the day was set, when no measured area is on the
/// day or nothing would be left to fit.
pub fn split(
    data: Measurements,
    h: &HoldOut,
) -> Result<(Measurements, Vec<AreaPoint>), SceneError> {
    let err = |message: String| SceneError {
        file: h.file.clone(),
        position: h.position,
        key: "fit.hold_out.day".into(),
        message,
    };
    let (held, areas): (Vec<AreaPoint>, Vec<AreaPoint>) =
        data.areas.into_iter().partition(|a| a.day == h.day);
    if held.is_empty() {
        let mut days: Vec<f64> = areas.iter().map(|a| a.day).collect();
        days.sort_by(f64::total_cmp);
        days.dedup();
        let days: Vec<String> = days.iter().map(f64::to_string).collect();
        return Err(err(format!(
            "no measured area of {} is on day {} to hold out (its days: {})",
            data.areas_file,
            h.day,
            days.join(", ")
        )));
    }
    let traces: Vec<_> = data.traces.into_iter().filter(|t| t.day != h.day).collect();
    if areas.is_empty() && traces.is_empty() {
        return Err(err(format!(
            "holding out day {} leaves no measured area or traced interface to fit",
            h.day
        )));
    }
    Ok((
        Measurements {
            areas,
            traces,
            ..data
        },
        held,
    ))
}

/// One `--free NAME:LOWER:UPPER[:SCALE]` of the command line.
pub fn parse_free_arg(text: &str) -> Result<Bounded, String> {
    let parts: Vec<&str> = text.split(':').map(str::trim).collect();
    let form = "--free NAME:LOWER:UPPER[:linear|log]";
    if !(3..=4).contains(&parts.len()) {
        return Err(format!("{form}: expected 3 or 4 fields, got `{text}`"));
    }
    let free: Free = parts[0]
        .parse()
        .map_err(|e: crate::names::UnknownName| format!("{form}: {e}"))?;
    let number = |s: &str| {
        s.parse::<f64>()
            .map_err(|_| format!("{form}: `{s}` is not a number (in `{text}`)"))
    };
    let scale = match parts.get(3) {
        None => Scale::Linear,
        Some(s) => s
            .parse()
            .map_err(|e: crate::names::UnknownName| format!("{form}: {e}"))?,
    };
    Bounded::new(free, number(parts[1])?, number(parts[2])?, scale)
        .map_err(|(_, m)| format!("--free {text}: {m}"))
}

/// What the command line says about a fit, over the manifest's `fit:` section.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CommandLine<'a> {
    pub objective: Option<&'a str>,
    pub free: &'a [String],
    pub profile_points: Option<usize>,
    pub hold_out_day: Option<f64>,
}

/// The settings of the command line over the manifest's: `--objective` replaces its
/// objective, any `--free` its whole list, `--profile-points` and `--hold-out-day` their
/// keys; a parameter named twice is refused.
pub fn overridden(s: Settings, c: &CommandLine) -> Result<Settings, String> {
    let mut s = overridden_free(s, c.objective, c.free)?;
    if let Some(n) = c.profile_points {
        s.profile_points = check_profile_points(n).map_err(|e| format!("--profile-points: {e}"))?;
    }
    if let Some(day) = c.hold_out_day {
        if !(day.is_finite() && day >= 0.0) {
            return Err(format!("--hold-out-day: expected a day ≥ 0, got {day}"));
        }
        s.hold_out = Some(HoldOut {
            day,
            file: "--hold-out-day".into(),
            position: None,
        });
    }
    Ok(s)
}

fn overridden_free(
    mut s: Settings,
    objective: Option<&str>,
    free: &[String],
) -> Result<Settings, String> {
    if let Some(o) = objective {
        s.objective = o
            .parse()
            .map_err(|e: crate::names::UnknownName| format!("--objective: {e}"))?;
    }
    if !free.is_empty() {
        let list = free
            .iter()
            .map(|f| parse_free_arg(f))
            .collect::<Result<Vec<_>, _>>()?;
        s.free = Some(list);
    }
    if let Some(list) = &s.free {
        for (i, b) in list.iter().enumerate() {
            if list[..i].iter().any(|c| c.free == b.free) {
                return Err(format!("--free names {} twice", b.free.name()));
            }
        }
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn free_parameters_are_named_as_the_registry_names_them() {
        assert_eq!(Free::DepletionRate.name(), registry::DEPLETION_RATE.name());
        assert_eq!(Free::Diffusivity.name(), registry::DIFFUSIVITY.name());
    }

    #[test]
    fn v0_is_set_through_kf0_at_the_given_rho0() {
        let mut p = Physics {
            rho0: 0.016,
            kf0: 1.0,
            ..Physics::default()
        };
        assert_eq!(Free::V0.of(&p), 0.016);
        Free::V0.set(&mut p, 0.024);
        assert_eq!(p.rho0, 0.016);
        assert!((p.kf0 - 1.5).abs() < 1e-15);
        assert!((Free::V0.of(&p) - 0.024).abs() < 1e-15);
    }

    #[test]
    fn the_unit_range_maps_onto_the_bounds_on_either_scale() {
        let lin = Bounded::new(Free::DepletionRate, 0.04, 0.2, Scale::Linear).unwrap();
        let log = Bounded::new(Free::Diffusivity, 1e-6, 1e-2, Scale::Log).unwrap();
        assert_eq!((lin.from_unit(0.0), lin.from_unit(1.0)), (0.04, 0.2));
        assert_eq!((log.from_unit(0.0), log.from_unit(1.0)), (1e-6, 1e-2));
        assert!((log.from_unit(0.5) - 1e-4).abs() < 1e-16);
        assert!((lin.from_unit(0.5) - 0.12).abs() < 1e-15);
        for u in [0.1, 0.37, 0.9] {
            assert!((lin.to_unit(lin.from_unit(u)) - u).abs() < 1e-12);
            assert!((log.to_unit(log.from_unit(u)) - u).abs() < 1e-12);
        }
        // Outside the unit range: the bounds, so the optimiser never leaves them.
        assert_eq!((log.from_unit(-0.3), log.from_unit(1.2)), (1e-6, 1e-2));
    }

    #[test]
    fn bad_bounds_are_refused_with_the_reason() {
        let e = |f, l, u, s| Bounded::new(f, l, u, s).unwrap_err();
        let (at, m) = e(Free::DepletionRate, 0.2, 0.1, Scale::Linear);
        assert!(at == "upper" && m.contains("above the lower bound"), "{m}");
        assert_eq!(e(Free::DepletionRate, 0.2, 0.2, Scale::Linear).0, "upper");
        let (at, m) = e(Free::Diffusivity, 0.0, 1e-2, Scale::Log);
        assert!(at == "lower" && m.contains("log scale"), "{m}");
        assert!(e(Free::Diffusivity, -1.0, 1e-2, Scale::Linear)
            .1
            .contains("≥ 0"));
        assert!(e(Free::V0, 0.0, 1.0, Scale::Linear).1.contains("> 0"));
        let (at, m) = e(Free::V0, 0.1, f64::INFINITY, Scale::Linear);
        assert!(at == "upper" && m.contains("finite"), "{m}");
    }

    #[test]
    fn the_command_line_form_parses_and_refuses() {
        let b = parse_free_arg("diffusivity:1e-6:1e-2:log").unwrap();
        assert_eq!(
            b,
            Bounded::new(Free::Diffusivity, 1e-6, 1e-2, Scale::Log).unwrap()
        );
        let b = parse_free_arg("v0:0.01:0.03").unwrap();
        assert_eq!(b.scale, Scale::Linear);
        assert!(parse_free_arg("kf0:1:2")
            .unwrap_err()
            .contains("unknown free parameter \"kf0\""));
        assert!(parse_free_arg("v0:0.01")
            .unwrap_err()
            .contains("3 or 4 fields"));
        assert!(parse_free_arg("v0:a:1")
            .unwrap_err()
            .contains("`a` is not a number"));
        assert!(parse_free_arg("v0:1:2:cubic")
            .unwrap_err()
            .contains("unknown scale"));
        let free = ["v0:1:2".to_string(), "v0:1:3".to_string()];
        let s = overridden(
            Settings::default(),
            &CommandLine {
                objective: Some("epsilon"),
                free: &free,
                ..CommandLine::default()
            },
        );
        assert!(s.unwrap_err().contains("v0 twice"));
        let chi2 = CommandLine {
            objective: Some("chi2"),
            ..CommandLine::default()
        };
        assert!(overridden(Settings::default(), &chi2)
            .unwrap_err()
            .contains("unknown objective \"chi2\""));
        let few = CommandLine {
            profile_points: Some(3),
            ..CommandLine::default()
        };
        assert!(overridden(Settings::default(), &few)
            .unwrap_err()
            .contains("at least 5 points"));
        let none = CommandLine {
            profile_points: Some(0),
            hold_out_day: Some(14.0),
            ..CommandLine::default()
        };
        let s = overridden(Settings::default(), &none).unwrap();
        assert_eq!(s.profile_points, 0);
        assert_eq!(s.hold_out.map(|h| h.day), Some(14.0));
    }
}
