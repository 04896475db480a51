//! Shared, immutable text for the parameters of a manifest's runs: every run of a sweep
//! holds the same few dozen keys and mostly the same values, so [`PlannedRun::params`]
//! holds them as [`Text`] (a reference-counted `str`, 16 bytes) interned once per
//! manifest, instead of two heap strings per parameter per run (about 4 KB a run before:
//! most of a 20 000-run sweep's memory). It reads as a `str`: it dereferences to one,
//! prints and compares as one.
//!
//! [`PlannedRun::params`]: super::PlannedRun::params

use std::collections::HashSet;
use std::fmt;
use std::ops::Deref;
use std::sync::Arc;

/// An immutable string, cheap to clone and shared between the runs that hold it.
#[derive(Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Text(Arc<str>);

impl Text {
    pub fn as_str(&self) -> &str {
        &self.0
    }
}

impl Deref for Text {
    type Target = str;
    fn deref(&self) -> &str {
        &self.0
    }
}

impl AsRef<str> for Text {
    fn as_ref(&self) -> &str {
        &self.0
    }
}

impl std::borrow::Borrow<str> for Text {
    fn borrow(&self) -> &str {
        &self.0
    }
}

impl fmt::Display for Text {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(&*self.0, f)
    }
}

impl fmt::Debug for Text {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(&*self.0, f)
    }
}

impl From<&str> for Text {
    fn from(s: &str) -> Self {
        Text(Arc::from(s))
    }
}

impl From<String> for Text {
    fn from(s: String) -> Self {
        Text(Arc::from(s))
    }
}

impl From<Text> for String {
    fn from(t: Text) -> Self {
        t.0.to_string()
    }
}

impl PartialEq<str> for Text {
    fn eq(&self, other: &str) -> bool {
        &*self.0 == other
    }
}

impl PartialEq<&str> for Text {
    fn eq(&self, other: &&str) -> bool {
        &*self.0 == *other
    }
}

impl PartialEq<String> for Text {
    fn eq(&self, other: &String) -> bool {
        *self.0 == **other
    }
}

impl PartialEq<Text> for str {
    fn eq(&self, other: &Text) -> bool {
        self == &*other.0
    }
}

impl PartialEq<Text> for &str {
    fn eq(&self, other: &Text) -> bool {
        *self == &*other.0
    }
}

impl PartialEq<Text> for String {
    fn eq(&self, other: &Text) -> bool {
        **self == *other.0
    }
}

/// One copy of each distinct text of a manifest.
#[derive(Default)]
pub struct Interner(HashSet<Text>);

impl Interner {
    pub fn get(&mut self, s: &str) -> Text {
        if let Some(t) = self.0.get(s) {
            return t.clone();
        }
        let t = Text::from(s);
        self.0.insert(t.clone());
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interned_texts_are_shared_and_read_as_their_str() {
        let mut i = Interner::default();
        let a = i.get("physics.diffusivity");
        let b = i.get(&String::from("physics.diffusivity"));
        assert!(Arc::ptr_eq(&a.0, &b.0), "one copy for equal texts");
        assert_eq!(
            Arc::strong_count(&a.0),
            3,
            "the interner's and the two handed out"
        );
        let c = i.get("physics.depletion_rate");
        assert!(!Arc::ptr_eq(&a.0, &c.0));
        assert_eq!(a, "physics.diffusivity");
        assert_eq!(&a, &"physics.diffusivity");
        assert_eq!(
            format!("{a}={c}"),
            "physics.diffusivity=physics.depletion_rate"
        );
        assert_eq!(a.trim_matches('p'), "hysics.diffusivity");
        assert!(a != c);
        assert_eq!(a.as_str() < c.as_str(), a < c, "ordered as their texts");
    }
}
