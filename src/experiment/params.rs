//! One run's resolved parameters: dotted keys (`physics.diffusivity`) to scalar YAML
//! values, each remembering where in the file it came from, with typed getters whose
//! errors name the file, line and key.

use super::error::SceneError;
use super::locate::locate;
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
                locate(self.text, &path)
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

impl Params {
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
    pub fn f64(&self, src: Source, key: &str) -> Result<Option<f64>, SceneError> {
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

    pub fn finite(&self, src: Source, key: &str) -> Result<Option<f64>, SceneError> {
        match self.f64(src, key)? {
            Some(v) if !v.is_finite() => {
                Err(self.fail(src, key, format!("must be a finite number, got {v}")))
            }
            v => Ok(v),
        }
    }

    pub fn positive(&self, src: Source, key: &str) -> Result<Option<f64>, SceneError> {
        match self.finite(src, key)? {
            Some(v) if v <= 0.0 => Err(self.fail(src, key, format!("must be > 0, got {v}"))),
            v => Ok(v),
        }
    }

    pub fn non_negative(&self, src: Source, key: &str) -> Result<Option<f64>, SceneError> {
        match self.finite(src, key)? {
            Some(v) if v < 0.0 => Err(self.fail(src, key, format!("must be ≥ 0, got {v}"))),
            v => Ok(v),
        }
    }

    /// A whole number ≥ 0.
    pub fn count(&self, src: Source, key: &str) -> Result<Option<u64>, SceneError> {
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

    pub fn text(&self, src: Source, key: &str) -> Result<Option<String>, SceneError> {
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

    pub fn boolean(&self, src: Source, key: &str) -> Result<Option<bool>, SceneError> {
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
    pub fn pairs(&self, src: Source, key: &str) -> Result<Option<Vec<[f64; 2]>>, SceneError> {
        self.list(src, key, "a list of [x, y] pairs", |p| match p {
            Value::Sequence(xy) if xy.len() == 2 => Some([xy[0].as_f64()?, xy[1].as_f64()?]),
            _ => None,
        })
    }

    /// A list of numbers.
    pub fn numbers(&self, src: Source, key: &str) -> Result<Option<Vec<f64>>, SceneError> {
        self.list(src, key, "a list of numbers", Value::as_f64)
    }

    /// A pair `[x, y]`.
    pub fn pair(&self, src: Source, key: &str) -> Result<Option<[f64; 2]>, SceneError> {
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
