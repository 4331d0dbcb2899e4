//! Strict JSON shapes for input files: an object where an object belongs.
//!
//! serde's derived `Deserialize` for a struct also accepts a JSON array,
//! filling the fields by position (`{"mechanical": [1, 2]}` would set m1 and
//! m2); input files are written by people, so an array there is a mistake
//! to report, not to guess at. Use [`object`] as `deserialize_with` on a
//! struct-typed field, or [`from_object_str`] for a whole document.

use std::fmt;
use std::marker::PhantomData;

use serde::de::value::MapAccessDeserializer;
use serde::de::{Deserialize, Deserializer, MapAccess, Visitor};

struct ObjectVisitor<T>(PhantomData<T>);

impl<'de, T: Deserialize<'de>> Visitor<'de> for ObjectVisitor<T> {
    type Value = T;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("an object {\"key\": value, ...}")
    }

    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<T, A::Error> {
        T::deserialize(MapAccessDeserializer::new(map))
    }
}

/// Deserialises `T` from a JSON object only (arrays and scalars refused).
pub fn object<'de, D: Deserializer<'de>, T: Deserialize<'de>>(d: D) -> Result<T, D::Error> {
    d.deserialize_map(ObjectVisitor(PhantomData))
}

/// As [`object`], for an optional field.
pub fn optional_object<'de, D: Deserializer<'de>, T: Deserialize<'de>>(d: D) -> Result<Option<T>, D::Error> {
    object(d).map(Some)
}

/// Parses a whole JSON document that must be an object.
pub fn from_object_str<'de, T: Deserialize<'de>>(text: &'de str) -> serde_json::Result<T> {
    let mut deserializer = serde_json::Deserializer::from_str(text);
    let value = object(&mut deserializer)?;
    deserializer.end()?;
    Ok(value)
}

#[cfg(test)]
mod tests {
    use serde::Deserialize;

    use super::*;

    #[derive(Debug, Deserialize, PartialEq)]
    #[serde(deny_unknown_fields)]
    struct Pair {
        a: f64,
        b: f64,
    }

    #[test]
    fn objects_only() {
        assert_eq!(from_object_str::<Pair>(r#"{"a": 1, "b": 2}"#).unwrap(), Pair { a: 1.0, b: 2.0 });
        assert!(serde_json::from_str::<Pair>("[1, 2]").is_ok(), "serde's default, refused below");
        let err = from_object_str::<Pair>("[1, 2]").unwrap_err().to_string();
        assert!(err.contains("expected an object"), "{err}");
        assert!(from_object_str::<Pair>(r#"{"a": 1, "b": 2} x"#).is_err());
        assert!(
            from_object_str::<Pair>(r#"{"a": 1, "a": 2, "b": 3}"#)
                .unwrap_err()
                .to_string()
                .contains("duplicate")
        );
    }
}
