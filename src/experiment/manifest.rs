//! Manifests: a scene whose parameters may be lists, ranges, lists of geometries and
//! explicit cases, expanded into a deterministic grid of runs with stable ids.
//!
//! ```yaml
//! name: diffusivity-sweep
//! geometry: [{shape: circle, radius: 0.5}, {shape: square, side: 1}]   # an axis
//! physics:
//!   diffusivity: {start: 1e-5, stop: 10, count: 30, spacing: log}     # an axis
//!   depletion_rate: [0, 0.1]                                           # an axis
//! numerics: {scheme: kt, cells: 512}
//! time: {end: 21, output_times: [4, 7, 14, 21]}
//! cases:                                                               # vary together
//!   - {physics.secretion_law: constant, numerics.cells: 256}
//!   - {physics.secretion_law: concave-only, numerics.cells: 512}
//! max_runs: 10000
//! ```
//! Axes multiply in the order they appear (geometry first, cases last; the first axis
//! varies slowest). A run's id is a hash of all its resolved parameters, defaults
//! included, so the same run has the same id in every manifest and a changed run a new one.

use super::build::run_spec;
use super::error::SceneError;
use super::params::{show, Params, Source, Typed};
use super::registry::{self, keys, list_valued, Fallback, Id, Kind, Section};
use super::text::{Interner, Text};
use crate::simulation::RunSpec;
use serde_yaml_ng::{Mapping, Value};
use std::path::Path;

/// Largest grid a manifest may expand to unless it sets `max_runs`.
pub const DEFAULT_MAX_RUNS: u64 = 10_000;
/// Largest `max_runs` accepted.
pub const MAX_RUNS_LIMIT: u64 = 1_000_000;

const TOP_KEYS: &[&str] = &[
    "name",
    "description",
    "geometry",
    "physics",
    "numerics",
    "time",
    "cases",
    "max_runs",
    // What `tissuegrowth fit` estimates (`fit::settings`); no run's parameter.
    "fit",
];

/// One run of a manifest.
#[derive(Clone, Debug)]
pub struct PlannedRun {
    pub id: String,
    pub spec: RunSpec,
    /// What its id is hashed from, as `(dotted key, text)` ([`describe`]): every resolved
    /// parameter of the first layout, defaults included, the geometry as written, and
    /// the parameters added since when not at their defaults.
    /// Its texts are shared with the manifest's other runs ([`Text`]).
    pub params: Box<[(Text, Text)]>,
    /// Its `geometry.label`: a name that is not part of its id.
    pub label: Option<String>,
}

/// A sweep axis: a key, how many values it takes, and the parameters it sets.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    pub key: String,
    pub len: usize,
    pub sets: Vec<String>,
}

/// A manifest with every run expanded ([`PlannedRun`]s in memory: for the fit and the
/// tests; a sweep and `plan` take its [`Grid`], which builds them one at a time).
#[derive(Clone, Debug)]
pub struct Manifest {
    pub name: String,
    pub file: String,
    /// The file's text, verbatim.
    pub text: String,
    pub axes: Vec<Axis>,
    pub runs: Vec<PlannedRun>,
    grid: Grid,
}

impl AsRef<Grid> for Manifest {
    fn as_ref(&self) -> &Grid {
        &self.grid
    }
}

/// A manifest's runs, each built when asked for from its indices along the axes
/// ([`Grid::planned`]), so that what a sweep holds does not grow with the runs'
/// parameters: 8 bytes a run (its id), and 4 more in a shard (its place in the grid).
/// Every run was built and checked once when the manifest was parsed, so building one
/// again cannot fail and gives the same run.
#[derive(Clone, Debug)]
pub struct Grid {
    pub name: String,
    pub file: String,
    /// The file's text, verbatim.
    pub text: String,
    pub axes: Vec<Axis>,
    base: Params,
    choices: Axes,
    /// Each run's id, as the number its text shows ([`id_text`]).
    ids: Vec<u64>,
    /// Each run's place in the whole grid, for a shard (`None`: the whole grid, in order).
    places: Option<Vec<u32>>,
}

impl AsRef<Grid> for Grid {
    fn as_ref(&self) -> &Grid {
        self
    }
}

impl Grid {
    /// How many runs.
    pub fn len(&self) -> usize {
        self.ids.len()
    }

    pub fn is_empty(&self) -> bool {
        self.ids.is_empty()
    }

    /// Run `i`'s id.
    pub fn id(&self, i: usize) -> String {
        id_text(self.ids[i])
    }

    /// Run `i`'s id as a number ([`Grid::key_of`] of its text).
    pub fn key(&self, i: usize) -> u64 {
        self.ids[i]
    }

    /// The number of an id's text `r` + 12 hex digits, as this tool makes ids (`None`
    /// for any other text, which is no run of a grid).
    pub fn key_of(id: &str) -> Option<u64> {
        let hex = id.strip_prefix('r')?;
        if hex.len() != 12 || !hex.bytes().all(|b| matches!(b, b'0'..=b'9' | b'a'..=b'f')) {
            return None;
        }
        u64::from_str_radix(hex, 16).ok()
    }

    /// Run `i`, built again from its indices along the axes.
    pub fn planned(&self, i: usize) -> PlannedRun {
        let place = match &self.places {
            Some(p) => u64::from(p[i]),
            None => i as u64,
        };
        let src = Source {
            file: &self.file,
            text: &self.text,
        };
        let built = build_run(src, &self.base, &self.choices, place)
            .expect("every run of the grid was built and checked when it was parsed");
        let run = built.planned(&mut Interner::default());
        debug_assert_eq!(run.id, self.id(i));
        run
    }

    /// The runs `keep` (indices of this grid, in the order given): a shard.
    pub fn select(&self, keep: &[usize]) -> Grid {
        let place = |i: usize| match &self.places {
            Some(p) => p[i],
            None => i as u32,
        };
        Grid {
            ids: keep.iter().map(|&i| self.ids[i]).collect(),
            places: Some(keep.iter().map(|&i| place(i)).collect()),
            ..self.without_runs()
        }
    }

    fn without_runs(&self) -> Grid {
        Grid {
            name: self.name.clone(),
            file: self.file.clone(),
            text: self.text.clone(),
            axes: self.axes.clone(),
            base: self.base.clone(),
            choices: self.choices.clone(),
            ids: Vec::new(),
            places: None,
        }
    }

    /// Every run expanded ([`Manifest`]).
    pub fn manifest(&self) -> Manifest {
        let mut texts = Interner::default();
        let src = Source {
            file: &self.file,
            text: &self.text,
        };
        let runs = (0..self.len())
            .map(|i| {
                let place = self.places.as_ref().map_or(i as u64, |p| u64::from(p[i]));
                build_run(src, &self.base, &self.choices, place)
                    .expect("every run of the grid was built and checked when it was parsed")
                    .planned(&mut texts)
            })
            .collect();
        Manifest {
            name: self.name.clone(),
            file: self.file.clone(),
            text: self.text.clone(),
            axes: self.axes.clone(),
            runs,
            grid: self.clone(),
        }
    }
}

fn read_file(path: &Path) -> Result<(String, String), SceneError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| SceneError {
        file: file.clone(),
        position: None,
        key: String::new(),
        message: format!("cannot read the file: {e}"),
    })?;
    Ok((text, file))
}

pub fn load_manifest(path: &Path) -> Result<Manifest, SceneError> {
    let (text, file) = read_file(path)?;
    parse_manifest(&text, &file)
}

/// [`load_manifest`]'s runs as a [`Grid`]: each built and checked, then only its id
/// kept.
pub fn load_grid(path: &Path) -> Result<Grid, SceneError> {
    let (text, file) = read_file(path)?;
    parse_grid(&text, &file)
}

/// The values one axis takes: each a set of entries (key, value, origin).
type Choice = Vec<(String, Value, Vec<String>)>;

/// The sweep axes, each a key and its values, in the order they multiply.
type Axes = Vec<(String, Vec<Choice>)>;

pub fn parse_manifest(text: &str, file: &str) -> Result<Manifest, SceneError> {
    let mut runs = Vec::new();
    let grid = parse(text, file, &mut |run| runs.push(run))?;
    Ok(Manifest {
        name: grid.name.clone(),
        file: grid.file.clone(),
        text: grid.text.clone(),
        axes: grid.axes.clone(),
        runs,
        grid,
    })
}

/// [`parse_manifest`]'s runs as a [`Grid`]: each is built and checked (the errors are
/// [`parse_manifest`]'s), then only its id kept.
pub fn parse_grid(text: &str, file: &str) -> Result<Grid, SceneError> {
    parse(text, file, &mut |_| {})
}

/// The manifest's grid, each of its runs handed to `keep` once checked.
fn parse(text: &str, file: &str, keep: &mut dyn FnMut(PlannedRun)) -> Result<Grid, SceneError> {
    let src = Source { file, text };
    let root = root_mapping(src)?;
    let name = match root.get("name") {
        None => file_stem(file),
        Some(Value::String(s)) => s.clone(),
        Some(other) => return Err(src.at("name", format!("expected a name, got {}", show(other)))),
    };
    let max_runs = max_runs(src, &root)?;
    let (base, axes) = parameters(src, &root)?;
    let total = grid_size(src, &axes, max_runs)?;
    let ids = expand(src, &base, &axes, total, keep)?;
    Ok(Grid {
        name,
        file: file.to_string(),
        text: text.to_string(),
        axes: axes
            .iter()
            .map(|(k, c)| {
                let mut sets: Vec<String> =
                    c.iter().flatten().map(|(key, _, _)| key.clone()).collect();
                sets.sort();
                sets.dedup();
                Axis {
                    key: k.clone(),
                    len: c.len(),
                    sets,
                }
            })
            .collect(),
        base,
        choices: axes,
        ids,
        places: None,
    })
}

/// An error of the whole file, with no key or line.
fn file_error(file: &str, message: String) -> SceneError {
    SceneError {
        file: file.to_string(),
        position: None,
        key: String::new(),
        message,
    }
}

/// The file's top-level mapping, with no unknown key and every section there.
fn root_mapping(src: Source) -> Result<Mapping, SceneError> {
    if src.text.trim().is_empty() {
        return Err(file_error(
            src.file,
            "the file is empty: a manifest needs geometry, physics, numerics and time".into(),
        ));
    }
    let root: Value = serde_yaml_ng::from_str(src.text).map_err(|e| yaml_error(src.file, &e))?;
    let Value::Mapping(root) = root else {
        return Err(file_error(
            src.file,
            format!(
                "expected a mapping of geometry, physics, numerics and time, got {}",
                show(&root)
            ),
        ));
    };
    for (k, _) in &root {
        let k = key_name(src, k, &[])?;
        if !TOP_KEYS.contains(&k.as_str()) {
            return Err(src.at(
                &k,
                format!("unknown key `{k}`; expected one of {}", TOP_KEYS.join(", ")),
            ));
        }
    }
    for required in ["geometry", "physics", "numerics", "time"] {
        if !root.contains_key(required) {
            return Err(SceneError {
                key: required.into(),
                ..file_error(src.file, format!("missing key `{required}`"))
            });
        }
    }
    Ok(root)
}

fn max_runs(src: Source, root: &Mapping) -> Result<u64, SceneError> {
    let Some(v) = root.get("max_runs") else {
        return Ok(DEFAULT_MAX_RUNS);
    };
    match v.as_u64() {
        Some(n) if (1..=MAX_RUNS_LIMIT).contains(&n) => Ok(n),
        _ => Err(src.at(
            "max_runs",
            format!(
                "must be a whole number from 1 to {MAX_RUNS_LIMIT}, got {}",
                show(v)
            ),
        )),
    }
}

/// The parameters every run shares, and the axes: lists and ranges in the sections, a
/// list of geometries, the cases.
fn parameters(src: Source, root: &Mapping) -> Result<(Params, Axes), SceneError> {
    let mut base = Params::default();
    let mut axes: Axes = Vec::new();
    match root.get("geometry") {
        Some(Value::Sequence(shapes)) => axes.push(("geometry".into(), geometries(src, shapes)?)),
        Some(Value::Mapping(m)) => section(
            src,
            "geometry",
            m,
            &keys(Section::Geometry),
            &mut base,
            &mut axes,
        )?,
        Some(other) => {
            return Err(src.at(
                "geometry",
                format!(
                    "expected a mapping or a list of mappings, got {}",
                    show(other)
                ),
            ))
        }
        None => unreachable!("root_mapping refuses a manifest without geometry"),
    }
    for s in [Section::Physics, Section::Numerics, Section::Time] {
        let name = s.name();
        match root.get(name) {
            Some(Value::Mapping(m)) => section(src, name, m, &keys(s), &mut base, &mut axes)?,
            Some(other) => {
                return Err(src.at(name, format!("expected a mapping, got {}", show(other))))
            }
            None => unreachable!("root_mapping refuses a manifest without {name}"),
        }
    }
    if let Some(cases) = root.get("cases") {
        axes.push(("cases".into(), parse_cases(src, cases)?));
    }
    Ok((base, axes))
}

/// A list of geometries: one axis over shapes (each may itself sweep).
fn geometries(src: Source, shapes: &[Value]) -> Result<Vec<Choice>, SceneError> {
    if shapes.is_empty() {
        return Err(src.at("geometry", "the list of geometries is empty".into()));
    }
    let mut choices = Vec::new();
    for (item, g) in shapes.iter().enumerate() {
        let Value::Mapping(m) = g else {
            return Err(src.at(
                "geometry",
                format!("each geometry must be a mapping, got {}", show(g)),
            ));
        };
        choices.extend(expand_section(
            src,
            "geometry",
            item,
            m,
            &keys(Section::Geometry),
        )?);
    }
    Ok(choices)
}

/// The number of runs the axes multiply to, refused beyond `max_runs`.
fn grid_size(src: Source, axes: &Axes, max_runs: u64) -> Result<u64, SceneError> {
    let total = axes
        .iter()
        .try_fold(1u64, |acc, (_, c)| acc.checked_mul(c.len() as u64))
        .unwrap_or(u64::MAX);
    if total > max_runs {
        let sizes: Vec<String> = axes
            .iter()
            .map(|(k, c)| format!("{k} ({})", c.len()))
            .collect();
        return Err(src.at(
            axes.first().map(|(k, _)| k.as_str()).unwrap_or("max_runs"),
            format!(
                "the grid expands to {total} runs ({}), more than max_runs = {max_runs}",
                sizes.join(" × ")
            ),
        ));
    }
    Ok(total)
}

/// Every run of the grid, the last axis varying fastest, each checked and given its id,
/// and handed to `keep` (its texts shared with the runs before: [`Text`]); their ids, two
/// runs with one id refused.
fn expand(
    src: Source,
    base: &Params,
    axes: &Axes,
    total: u64,
    keep: &mut dyn FnMut(PlannedRun),
) -> Result<Vec<u64>, SceneError> {
    let mut ids = Vec::with_capacity(total as usize);
    let mut seen = std::collections::HashMap::with_capacity(total as usize);
    let mut repeat = None;
    let mut texts = Interner::default();
    for place in 0..total {
        let built = build_run(src, base, axes, place)?;
        if let Some(j) = seen.insert(built.key, place) {
            repeat.get_or_insert((j, place, built.key));
        }
        ids.push(built.key);
        keep(built.planned(&mut texts));
    }
    // Two runs with one id would be one run stored twice: a list repeats a value.
    if let Some((j, i, key)) = repeat {
        return Err(file_error(
            src.file,
            format!(
                "runs {j} and {i} have identical parameters (id {}): a list repeats a value",
                id_text(key)
            ),
        ));
    }
    Ok(ids)
}

/// A run built from its parameters, before its texts are shared.
struct Built {
    key: u64,
    spec: RunSpec,
    params: Vec<(String, String)>,
    label: Option<String>,
}

impl Built {
    fn planned(self, texts: &mut Interner) -> PlannedRun {
        PlannedRun {
            id: id_text(self.key),
            spec: self.spec,
            params: self
                .params
                .iter()
                .map(|(k, v)| (texts.get(k), texts.get(v)))
                .collect(),
            label: self.label,
        }
    }
}

/// The run at `place` of the grid (the last axis varying fastest), checked and given
/// its id.
fn build_run(src: Source, base: &Params, axes: &Axes, place: u64) -> Result<Built, SceneError> {
    let mut index = vec![0usize; axes.len()];
    let mut rest = place;
    for (a, (_, choices)) in axes.iter().enumerate().rev() {
        let n = choices.len() as u64;
        index[a] = (rest % n) as usize;
        rest /= n;
    }
    let mut p = base.clone();
    for (a, (_, choices)) in axes.iter().enumerate() {
        for (k, v, origin) in &choices[index[a]] {
            p.insert(k.clone(), v.clone(), origin.clone());
        }
    }
    let spec = run_spec(&p, src)?;
    let generic = generic_values(&p, src)?;
    let params = describe(&p, &spec, generic);
    Ok(Built {
        key: run_key(&params),
        spec,
        params,
        label: p.value(src, &registry::LABEL)?,
    })
}

fn yaml_error(file: &str, e: &serde_yaml_ng::Error) -> SceneError {
    let full = e.to_string();
    let body = match full.rfind(" at line ") {
        Some(p) => &full[..p],
        None => &full,
    };
    let (key, message) = match body.split_once(": ") {
        Some((k, m)) if !k.contains(' ') => (k.to_string(), m.to_string()),
        _ => (String::new(), body.to_string()),
    };
    SceneError {
        file: file.to_string(),
        position: e.location().map(|l| (l.line(), l.column())),
        key,
        message: format!("not valid YAML: {message}"),
    }
}

fn file_stem(file: &str) -> String {
    Path::new(file)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "manifest".into())
}

fn key_name(src: Source, k: &Value, within: &[&str]) -> Result<String, SceneError> {
    match k {
        Value::String(s) => Ok(s.clone()),
        other => Err(src.at(
            &within.join("."),
            format!("keys must be names, got {}", show(other)),
        )),
    }
}

/// Values of one parameter: a scalar, a list (an axis), or a range mapping (an axis).
fn values(src: Source, key: &str, v: &Value) -> Result<Option<Vec<Value>>, SceneError> {
    if list_valued(key) {
        return Ok(None);
    }
    match v {
        Value::Sequence(items) => {
            if items.is_empty() {
                return Err(src.at(key, "the list of values is empty".into()));
            }
            if let Some(bad) = items
                .iter()
                .find(|i| matches!(i, Value::Sequence(_) | Value::Mapping(_)))
            {
                return Err(src.at(
                    key,
                    format!("a list of values must hold scalars, got {}", show(bad)),
                ));
            }
            Ok(Some(items.clone()))
        }
        Value::Mapping(m) => range(src, key, m).map(Some),
        _ => Ok(None),
    }
}

/// `{start, stop, count, spacing: linear|log}`: `count` values from start to stop inclusive.
fn range(src: Source, key: &str, m: &Mapping) -> Result<Vec<Value>, SceneError> {
    for (k, _) in m {
        let k = key_name(src, k, &[key])?;
        if !["start", "stop", "count", "spacing"].contains(&k.as_str()) {
            return Err(src.at(
                &format!("{key}.{k}"),
                format!("unknown key `{k}` in a range; expected start, stop, count, spacing"),
            ));
        }
    }
    let num = |k: &str| -> Result<f64, SceneError> {
        match m.get(k).and_then(Value::as_f64) {
            Some(v) if v.is_finite() => Ok(v),
            Some(v) => Err(src.at(&format!("{key}.{k}"), format!("must be finite, got {v}"))),
            None => Err(src.at(key, format!("a range needs a numeric `{k}`"))),
        }
    };
    let (start, stop) = (num("start")?, num("stop")?);
    let count = match m.get("count").and_then(Value::as_u64) {
        Some(c) if (1..=MAX_RUNS_LIMIT).contains(&c) => c as usize,
        _ => {
            return Err(src.at(
                &format!("{key}.count"),
                format!("a range needs a whole `count` from 1 to {MAX_RUNS_LIMIT}"),
            ))
        }
    };
    let log = match m.get("spacing") {
        None => false,
        Some(Value::String(s)) if s == "linear" => false,
        Some(Value::String(s)) if s == "log" => true,
        Some(other) => {
            return Err(src.at(
                &format!("{key}.spacing"),
                format!("expected linear or log, got {}", show(other)),
            ))
        }
    };
    if log && (start <= 0.0 || stop <= 0.0) {
        return Err(src.at(
            &format!("{key}.start"),
            format!("log spacing needs start and stop > 0, got {start} and {stop}"),
        ));
    }
    Ok((0..count)
        .map(|i| {
            let f = if count == 1 {
                0.0
            } else {
                i as f64 / (count - 1) as f64
            };
            let x = if log {
                (start.ln() + f * (stop.ln() - start.ln())).exp()
            } else {
                start + f * (stop - start)
            };
            // The end points exactly as written, whatever the rounding of exp/ln.
            let x = if i == 0 {
                start
            } else if i + 1 == count {
                stop
            } else {
                x
            };
            Value::from(x)
        })
        .collect())
}

fn section(
    src: Source,
    name: &str,
    m: &Mapping,
    keys: &[&str],
    base: &mut Params,
    axes: &mut Vec<(String, Vec<Choice>)>,
) -> Result<(), SceneError> {
    for (k, v) in m {
        let (key, origin) = section_key(src, name, k, keys)?;
        match values(src, &key, v)? {
            Some(list) => axes.push((
                key.clone(),
                list.into_iter()
                    .map(|v| vec![(key.clone(), v, origin.clone())])
                    .collect(),
            )),
            None => base.insert(key, v.clone(), origin),
        }
    }
    Ok(())
}

/// The dotted key and origin of key `k` of section `name`, if the section takes it.
fn section_key(
    src: Source,
    name: &str,
    k: &Value,
    keys: &[&str],
) -> Result<(String, Vec<String>), SceneError> {
    let k = key_name(src, k, &[name])?;
    let key = format!("{name}.{k}");
    if !keys.contains(&k.as_str()) {
        return Err(src.at(
            &key,
            format!("unknown key `{k}`; expected one of {}", keys.join(", ")),
        ));
    }
    Ok((key, vec![name.to_string(), k]))
}

/// Expand mapping `item` of a geometry list: its own lists multiply within it. Its keys'
/// origins name the item ([`locate`]'s `[i]`), so that an error in the 30th pore of a
/// list points at the 30th pore.
fn expand_section(
    src: Source,
    name: &str,
    item: usize,
    m: &Mapping,
    keys: &[&str],
) -> Result<Vec<Choice>, SceneError> {
    let mut out: Vec<Choice> = vec![Vec::new()];
    for (k, v) in m {
        let (key, mut origin) = section_key(src, name, k, keys)?;
        origin.insert(1, format!("[{item}]"));
        let list = values(src, &key, v)?.unwrap_or_else(|| vec![v.clone()]);
        if out.len().saturating_mul(list.len()) as u64 > MAX_RUNS_LIMIT {
            return Err(src.at(
                &key,
                format!("this geometry alone expands to more than {MAX_RUNS_LIMIT} shapes"),
            ));
        }
        let mut next = Vec::with_capacity(out.len() * list.len());
        for c in &out {
            for v in &list {
                let mut c = c.clone();
                c.push((key.clone(), v.clone(), origin.clone()));
                next.push(c);
            }
        }
        out = next;
    }
    Ok(out)
}

fn parse_cases(src: Source, cases: &Value) -> Result<Vec<Choice>, SceneError> {
    let Value::Sequence(items) = cases else {
        return Err(src.at(
            "cases",
            format!(
                "expected a list of mappings of dotted keys, got {}",
                show(cases)
            ),
        ));
    };
    if items.is_empty() {
        return Err(src.at("cases", "the list of cases is empty".into()));
    }
    items
        .iter()
        .map(|item| {
            let Value::Mapping(m) = item else {
                return Err(src.at("cases", format!("each case must be a mapping of dotted keys, got {}", show(item))));
            };
            m.iter()
                .map(|(k, v)| {
                    let k = key_name(src, k, &["cases"])?;
                    let known = match k.split_once('.') {
                        Some((_, _)) => registry::find(&k).is_some(),
                        _ => false,
                    };
                    if !known {
                        return Err(src.error(&["cases".into(), k.clone()], &format!("cases.{k}"), format!("unknown key `{k}`; a case sets dotted keys such as physics.diffusivity")));
                    }
                    if matches!(v, Value::Mapping(_)) || (matches!(v, Value::Sequence(_)) && !list_valued(&k)) {
                        return Err(src.error(&["cases".into(), k.clone()], &k, format!("a case sets one value per key, got {}", show(v))));
                    }
                    Ok((k.clone(), v.clone(), vec!["cases".into(), k]))
                })
                .collect()
        })
        .collect()
}

/// The parameters a run's id is hashed from, in their fixed order: the geometry as
/// written, then every parameter's slot of the registry (and its derived entries) in slot
/// order, then the parameters added since, each only when not at its default (`generic`,
/// from [`generic_values`]), in key order.
fn describe(p: &Params, spec: &RunSpec, generic: Vec<(String, String)>) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = p
        .entries
        .iter()
        .filter(|(k, _)| {
            k.starts_with("geometry.")
                && !registry::find(k).is_some_and(|q| matches!(q.id, Id::Never))
        })
        .map(|(k, e)| (k.clone(), show(&e.value)))
        .collect();
    let mut slots: Vec<(u8, &str, Option<String>)> = registry::params()
        .filter_map(|q| match q.id {
            Id::Slot(n, text) => Some((n, q.key, text(spec))),
            _ => None,
        })
        .chain(
            registry::DERIVED
                .iter()
                .map(|(n, key, text)| (*n, *key, text(spec))),
        )
        .collect();
    slots.sort_by_key(|s| s.0);
    out.extend(
        slots
            .into_iter()
            .filter_map(|(_, key, text)| text.map(|t| (key.to_string(), t))),
    );
    out.extend(generic);
    out
}

/// The values of the parameters added to the registry alone ([`Id::UnlessDefault`]) that
/// differ from their defaults, as `(key, text)` in key order, validated by their kind.
fn generic_values(p: &Params, src: Source) -> Result<Vec<(String, String)>, SceneError> {
    let mut out = Vec::new();
    for q in registry::params().filter(|q| matches!(q.id, Id::UnlessDefault)) {
        let Some(value) = p.get(src, q)? else {
            continue;
        };
        if let (Typed::Text(t), Kind::Name(names)) = (&value, q.kind) {
            if !names.contains(&t.as_str()) {
                let e = crate::names::UnknownName {
                    what: q.name(),
                    got: t.clone(),
                    expected: names,
                };
                return Err(p.fail(src, q.key, e.to_string()));
            }
        }
        let text = value.id_text();
        let at_default = match (q.default, &value) {
            (Fallback::Value(d), Typed::Number(v)) => d.parse::<f64>().ok() == Some(*v),
            (Fallback::Value(d), _) => d == text,
            _ => false,
        };
        if !at_default {
            out.push((q.key.to_string(), text));
        }
    }
    out.sort();
    Ok(out)
}

/// The first 12 hex digits of the FNV-1a hash of the parameters: the run's id
/// ([`id_text`]).
fn run_key(params: &[(String, String)]) -> u64 {
    let h = super::hash::fnv1a(
        params
            .iter()
            .flat_map(|(k, v)| k.bytes().chain([b'=']).chain(v.bytes()).chain([b';'])),
    );
    h >> 16
}

/// A run's id: `r` and the 12 hex digits of its key.
fn id_text(key: u64) -> String {
    format!("r{key:012x}")
}
