//! One run's resolved parameters: dotted keys (`physics.diffusivity`) to scalar YAML
//! values, each remembering where in the file it came from, read by their registry
//! entries: [`Params::get`] checks a value against its parameter's kind and rule, with
//! errors that name the file, line and key.

use super::error::SceneError;
use super::locate::locate;
use super::registry::{Check, Kind, Param, Sign};
use serde_yaml_ng::Value;
use std::collections::BTreeMap;

/// A parameter value and the key path in the file it was written under.
#[derive(Clone, Debug, PartialEq)]
pub struct Entry {
    pub value: Value,
    pub origin: Vec<String>,
}

/// The resolved parameters of one run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Params {
    pub entries: BTreeMap<String, Entry>,
}

/// Where errors point: the file's name and text.
#[derive(Clone, Copy)]
pub struct Source<'a> {
    pub file: &'a str,
    pub text: &'a str,
}

impl Source<'_> {
    pub fn error(&self, origin: &[String], key: &str, message: String) -> SceneError {
        let path: Vec<&str> = origin.iter().map(String::as_str).collect();
        SceneError {
            file: self.file.to_string(),
            position: if path.is_empty() {
                None
            } else {
                // A list written in flow style has no item lines: the key's first place.
                locate(self.text, &path).or_else(|| {
                    let keys: Vec<&str> = path
                        .iter()
                        .copied()
                        .filter(|k| !k.starts_with('['))
                        .collect();
                    locate(self.text, &keys)
                })
            },
            key: key.to_string(),
            message,
        }
    }
    pub fn at(&self, key: &str, message: String) -> SceneError {
        let origin: Vec<String> = key.split('.').map(str::to_string).collect();
        self.error(&origin, key, message)
    }
}

/// Text of a scalar for messages.
pub fn show(v: &Value) -> String {
    match v {
        Value::String(s) => format!("\"{s}\""),
        Value::Number(n) => n.to_string(),
        Value::Bool(b) => b.to_string(),
        Value::Null => "null".into(),
        other => serde_yaml_ng::to_string(other)
            .map(|s| s.trim().replace('\n', " "))
            .unwrap_or_default(),
    }
}

/// A value of the kind its parameter declares.
#[derive(Clone, Debug, PartialEq)]
pub enum Typed {
    Number(f64),
    Count(u64),
    Flag(bool),
    Text(String),
    Numbers(Vec<f64>),
    Pairs(Vec<[f64; 2]>),
    Pair([f64; 2]),
}

impl Typed {
    /// Its text in a run's id.
    pub fn id_text(&self) -> String {
        match self {
            Typed::Number(v) => format!("{v:?}"),
            Typed::Count(n) => n.to_string(),
            Typed::Flag(b) => b.to_string(),
            Typed::Text(s) => s.clone(),
            Typed::Numbers(v) => format!("{v:?}"),
            Typed::Pairs(v) => format!("{v:?}"),
            Typed::Pair(v) => format!("{v:?}"),
        }
    }
}

/// The Rust type of a kind's values.
pub trait FromTyped: Sized {
    fn from_typed(v: Typed) -> Option<Self>;
}

macro_rules! from_typed {
    ($($t:ty => $variant:ident),+ $(,)?) => {$(
        impl FromTyped for $t {
            fn from_typed(v: Typed) -> Option<Self> {
                match v {
                    Typed::$variant(x) => Some(x),
                    _ => None,
                }
            }
        }
    )+};
}

from_typed! {
    f64 => Number,
    u64 => Count,
    bool => Flag,
    String => Text,
    Vec<f64> => Numbers,
    Vec<[f64; 2]> => Pairs,
    [f64; 2] => Pair,
}

/// A getter asked for another kind than its registry entry declares: a slip in the
/// program, not in the manifest.
fn wrong_kind(q: &Param) -> ! {
    panic!("`{}` is read as another kind than the registry's", q.key)
}

impl Params {
    /// `q`'s value, checked against its kind (a number's sign, a whole number, a name, a
    /// list of pairs, …) and then its rule ([`Param::check`]); `None` when absent.
    pub fn get(&self, src: Source, q: &Param) -> Result<Option<Typed>, SceneError> {
        let key = q.key;
        let value = match q.kind {
            Kind::Number(Sign::Finite) => self.finite(src, key)?.map(Typed::Number),
            Kind::Number(Sign::Positive) => self.positive(src, key)?.map(Typed::Number),
            Kind::Number(Sign::NonNegative) => self.non_negative(src, key)?.map(Typed::Number),
            Kind::Count => self.count(src, key)?.map(Typed::Count),
            Kind::Flag => self.boolean(src, key)?.map(Typed::Flag),
            Kind::Name(_) | Kind::Text => self.text(src, key)?.map(Typed::Text),
            Kind::Numbers => self.numbers(src, key)?.map(Typed::Numbers),
            Kind::Pairs => self.pairs(src, key)?.map(Typed::Pairs),
            Kind::Pair => self.pair(src, key)?.map(Typed::Pair),
        };
        let rule = match (&value, q.check) {
            (Some(Typed::Number(v)), Check::Number(rule)) => rule(*v),
            (Some(Typed::Count(n)), Check::Count(rule)) => rule(*n),
            _ => Ok(()),
        };
        rule.map_err(|message| self.fail(src, key, message))?;
        Ok(value)
    }

    /// `q`'s value as the Rust type of its kind (`f64`, `u64`, `bool`, `String`,
    /// `Vec<f64>`, `Vec<[f64; 2]>`, `[f64; 2]`).
    pub fn value<T: FromTyped>(&self, src: Source, q: &Param) -> Result<Option<T>, SceneError> {
        Ok(self
            .get(src, q)?
            .map(|v| T::from_typed(v).unwrap_or_else(|| wrong_kind(q))))
    }

    /// A name parameter's value as its enum (whose `FromStr` error is the message).
    pub fn named<T>(&self, src: Source, q: &Param) -> Result<Option<T>, SceneError>
    where
        T: std::str::FromStr,
        T::Err: std::fmt::Display,
    {
        self.value::<String>(src, q)?
            .map(|t| {
                t.parse::<T>()
                    .map_err(|e| self.fail(src, q.key, e.to_string()))
            })
            .transpose()
    }

    pub fn insert(&mut self, key: String, value: Value, origin: Vec<String>) {
        self.entries.insert(key, Entry { value, origin });
    }

    fn entry(&self, key: &str) -> Option<&Entry> {
        self.entries.get(key)
    }

    pub fn has(&self, key: &str) -> bool {
        self.entries.contains_key(key)
    }

    pub fn fail(&self, src: Source, key: &str, message: String) -> SceneError {
        match self.entry(key) {
            Some(e) => src.error(&e.origin, key, message),
            None => src.at(key, message),
        }
    }

    /// A number (integers are numbers too); `None` when absent.
    fn f64(&self, src: Source, key: &str) -> Result<Option<f64>, SceneError> {
        let Some(e) = self.entry(key) else {
            return Ok(None);
        };
        match &e.value {
            Value::Number(n) => Ok(n.as_f64()),
            other => Err(src.error(
                &e.origin,
                key,
                format!("expected a number, got {}", show(other)),
            )),
        }
    }

    fn finite(&self, src: Source, key: &str) -> Result<Option<f64>, SceneError> {
        match self.f64(src, key)? {
            Some(v) if !v.is_finite() => {
                Err(self.fail(src, key, format!("must be a finite number, got {v}")))
            }
            v => Ok(v),
        }
    }

    fn positive(&self, src: Source, key: &str) -> Result<Option<f64>, SceneError> {
        match self.finite(src, key)? {
            Some(v) if v <= 0.0 => Err(self.fail(src, key, format!("must be > 0, got {v}"))),
            v => Ok(v),
        }
    }

    fn non_negative(&self, src: Source, key: &str) -> Result<Option<f64>, SceneError> {
        match self.finite(src, key)? {
            Some(v) if v < 0.0 => Err(self.fail(src, key, format!("must be ≥ 0, got {v}"))),
            v => Ok(v),
        }
    }

    /// A whole number ≥ 0.
    fn count(&self, src: Source, key: &str) -> Result<Option<u64>, SceneError> {
        let Some(e) = self.entry(key) else {
            return Ok(None);
        };
        match &e.value {
            Value::Number(n) if n.as_u64().is_some() => Ok(n.as_u64()),
            other => Err(src.error(
                &e.origin,
                key,
                format!("expected a whole number ≥ 0, got {}", show(other)),
            )),
        }
    }

    fn text(&self, src: Source, key: &str) -> Result<Option<String>, SceneError> {
        let Some(e) = self.entry(key) else {
            return Ok(None);
        };
        match &e.value {
            Value::String(s) => Ok(Some(s.clone())),
            other => Err(src.error(
                &e.origin,
                key,
                format!("expected a name, got {}", show(other)),
            )),
        }
    }

    fn boolean(&self, src: Source, key: &str) -> Result<Option<bool>, SceneError> {
        let Some(e) = self.entry(key) else {
            return Ok(None);
        };
        match &e.value {
            Value::Bool(b) => Ok(Some(*b)),
            other => Err(src.error(
                &e.origin,
                key,
                format!("expected true or false, got {}", show(other)),
            )),
        }
    }

    /// The items of a list-valued parameter, each converted by `item`; `what` names the
    /// expected form in the error.
    fn list<T>(
        &self,
        src: Source,
        key: &str,
        what: &str,
        item: impl Fn(&Value) -> Option<T>,
    ) -> Result<Option<Vec<T>>, SceneError> {
        let Some(e) = self.entry(key) else {
            return Ok(None);
        };
        let bad = || {
            src.error(
                &e.origin,
                key,
                format!("expected {what}, got {}", show(&e.value)),
            )
        };
        let Value::Sequence(items) = &e.value else {
            return Err(bad());
        };
        items
            .iter()
            .map(|v| item(v).ok_or_else(bad))
            .collect::<Result<Vec<_>, _>>()
            .map(Some)
    }

    /// A list of `[a, b]` pairs of numbers.
    fn pairs(&self, src: Source, key: &str) -> Result<Option<Vec<[f64; 2]>>, SceneError> {
        self.list(src, key, "a list of [x, y] pairs", |p| match p {
            Value::Sequence(xy) if xy.len() == 2 => Some([xy[0].as_f64()?, xy[1].as_f64()?]),
            _ => None,
        })
    }

    /// A list of numbers.
    fn numbers(&self, src: Source, key: &str) -> Result<Option<Vec<f64>>, SceneError> {
        self.list(src, key, "a list of numbers", Value::as_f64)
    }

    /// A pair `[x, y]`.
    fn pair(&self, src: Source, key: &str) -> Result<Option<[f64; 2]>, SceneError> {
        let Some(e) = self.entry(key) else {
            return Ok(None);
        };
        match &e.value {
            Value::Sequence(xy)
                if xy.len() == 2 && xy[0].as_f64().is_some() && xy[1].as_f64().is_some() =>
            {
                Ok(Some([
                    xy[0].as_f64().unwrap_or(0.0),
                    xy[1].as_f64().unwrap_or(0.0),
                ]))
            }
            other => Err(src.error(
                &e.origin,
                key,
                format!("expected [x, y], got {}", show(other)),
            )),
        }
    }
}
