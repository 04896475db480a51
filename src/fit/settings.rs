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
//! ```
//!
//! `v0 = kf0·rho0` is the initial normal speed: under every secretion law the interface
//! moves with `v = kf ρ` and `kf = kf0 χ(κ)`, so `u = kf0 ρ` obeys the density equation
//! with `u(0) = kf0 rho0` and the interface sees kf0 and rho0 only through their product.
//! The fit varies it through kf0 at the manifest's rho0.

use crate::experiment::locate::locate;
use crate::experiment::{registry, show, Manifest, SceneError};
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

/// A fit's settings. `free: None` lets the grid choose: the parameters it varies, over
/// its extent, on the scale its values are evenly spaced on.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    pub objective: Objective,
    pub free: Option<Vec<Bounded>>,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            objective: Objective::Likelihood,
            free: None,
        }
    }
}

const FIT_KEYS: &[&str] = &["objective", "free"];
const BOUND_KEYS: &[&str] = &["lower", "upper", "scale"];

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
    Ok(s)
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

/// The settings of the command line over the manifest's: `--objective` replaces its
/// objective and any `--free` its whole list; a parameter named twice is refused.
pub fn overridden(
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
        let s = overridden(
            Settings::default(),
            Some("epsilon"),
            &["v0:1:2".into(), "v0:1:3".into()],
        );
        assert!(s.unwrap_err().contains("v0 twice"));
        assert!(overridden(Settings::default(), Some("chi2"), &[])
            .unwrap_err()
            .contains("unknown objective \"chi2\""));
    }
}
