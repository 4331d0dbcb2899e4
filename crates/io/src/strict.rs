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

/// A number that a person wrote for `key` (`mechanical.m1`, `speed_hz.from`):
/// a value of another type is refused as "`key` must be a number, got …"
/// rather than serde's "invalid type: string \"x\", expected f64". Use with
/// `MapAccess::next_value_seed`, or [`number_value`].
#[derive(Debug, Clone, Copy)]
pub struct Number<'a>(pub &'a str);

impl<'de> serde::de::DeserializeSeed<'de> for Number<'_> {
    type Value = f64;

    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<f64, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Number<'_> {
    type Value = f64;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "`{}` as a number", self.0)
    }

    fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<f64, E> {
        Ok(v)
    }

    fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<f64, E> {
        Ok(v as f64)
    }

    fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<f64, E> {
        Ok(v as f64)
    }

    fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<f64, E> {
        Err(E::custom(format_args!("`{}` must be a number, got the text {v:?}", self.0)))
    }

    fn visit_bool<E: serde::de::Error>(self, v: bool) -> Result<f64, E> {
        Err(E::custom(format_args!("`{}` must be a number, got {v}", self.0)))
    }

    fn visit_unit<E: serde::de::Error>(self) -> Result<f64, E> {
        Err(E::custom(format_args!("`{}` must be a number, got null", self.0)))
    }

    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, _: A) -> Result<f64, A::Error> {
        Err(serde::de::Error::custom(format_args!("`{}` must be a number, got a list", self.0)))
    }

    fn visit_map<A: MapAccess<'de>>(self, _: A) -> Result<f64, A::Error> {
        Err(serde::de::Error::custom(format_args!("`{}` must be a number, got an object", self.0)))
    }
}

/// The next value of `map` as a [`Number`] named `key`.
pub fn number_value<'de, A: MapAccess<'de>>(map: &mut A, key: &str) -> Result<f64, A::Error> {
    map.next_value_seed(Number(key))
}

/// A list of numbers that a person wrote for `key`: each element as a
/// [`Number`] named `key[i]`.
#[derive(Debug, Clone, Copy)]
pub struct Numbers<'a>(pub &'a str);

impl<'de> serde::de::DeserializeSeed<'de> for Numbers<'_> {
    type Value = Vec<f64>;

    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Vec<f64>, D::Error> {
        d.deserialize_seq(self)
    }
}

impl<'de> Visitor<'de> for Numbers<'_> {
    type Value = Vec<f64>;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "`{}` as a list of numbers", self.0)
    }

    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Vec<f64>, A::Error> {
        let mut values = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(1 << 16));
        while let Some(v) = seq.next_element_seed(Number(&format!("{}[{}]", self.0, values.len())))? {
            values.push(v);
        }
        Ok(values)
    }
}

/// For `deserialize_with` of an optional number field: null is None, any
/// other type is refused as [`Number`] does, naming the field by `key`.
pub fn optional_number<'de, D: Deserializer<'de>>(d: D, key: &str) -> Result<Option<f64>, D::Error> {
    struct Optional<'a>(&'a str);
    impl<'de> Visitor<'de> for Optional<'_> {
        type Value = Option<f64>;
        fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
            write!(f, "`{}` as a number", self.0)
        }
        fn visit_none<E: serde::de::Error>(self) -> Result<Option<f64>, E> {
            Ok(None)
        }
        fn visit_unit<E: serde::de::Error>(self) -> Result<Option<f64>, E> {
            Ok(None)
        }
        fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Option<f64>, D::Error> {
            serde::de::DeserializeSeed::deserialize(Number(self.0), d).map(Some)
        }
    }
    d.deserialize_option(Optional(key))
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
