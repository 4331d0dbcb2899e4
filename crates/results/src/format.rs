//! How numbers and names are written: every float in its shortest text that
//! reads back as exactly the same number (Rust's `{:?}` for f64: plain
//! digits from 1e-5 to 1e16, an exponent outside), branch names as in
//! [`Branch::name`].

use judder_model::Branch;
use serde::{Deserialize, Deserializer, Serializer};

/// Shortest round-trip text of `x` into `buffer`, without allocating.
fn write_shortest(x: f64, buffer: &mut [u8; 32]) -> &str {
    use std::io::Write as _;
    let mut cursor = std::io::Cursor::new(&mut buffer[..]);
    write!(cursor, "{x:?}").expect("an f64 prints in 32 bytes");
    let len = cursor.position() as usize;
    std::str::from_utf8(&buffer[..len]).expect("f64 text is ASCII")
}

/// serde `with` module: an f64 as its shortest round-trip text.
pub mod shortest {
    use super::*;

    /// Serialises `x` as a string field (a plain number in CSV).
    pub fn serialize<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(write_shortest(*x, &mut [0; 32]))
    }

    /// Reads a finite number.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        let x = f64::deserialize(d)?;
        if x.is_finite() {
            Ok(x)
        } else {
            Err(serde::de::Error::custom(format!("{x} is not a finite number")))
        }
    }
}

/// serde `with` module: an optional f64, empty when absent.
pub mod shortest_option {
    use super::*;

    /// Serialises `Some(x)` as its shortest text, `None` as an empty field.
    pub fn serialize<S: Serializer>(x: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
        match x {
            Some(x) => s.serialize_str(write_shortest(*x, &mut [0; 32])),
            None => s.serialize_str(""),
        }
    }

    /// Reads an empty field as `None`, else a finite number.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
        let text = <std::borrow::Cow<'de, str>>::deserialize(d)?;
        if text.is_empty() {
            return Ok(None);
        }
        match text.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(Some(x)),
            _ => Err(serde::de::Error::custom(format!("{text:?} is not a finite number"))),
        }
    }
}

/// serde `with` module: a [`Branch`] by its file name (`anti-phase`).
pub mod branch_name {
    use super::*;

    /// Writes [`Branch::name`].
    pub fn serialize<S: Serializer>(b: &Branch, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(b.name())
    }

    /// Reads a branch name.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Branch, D::Error> {
        let text = <std::borrow::Cow<'de, str>>::deserialize(d)?;
        Branch::from_name(&text).ok_or_else(|| {
            let names: Vec<&str> = Branch::ALL.iter().map(|b| b.name()).collect();
            serde::de::Error::custom(format!("unknown branch {text:?} (one of {})", names.join(", ")))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shortest_is_rusts_round_trip_form() {
        for x in [0.0, -0.0, 1.0, 41.39, 1e-5, 1.5e-5, 0.0001, 1e16, 1.2345678901234567e17, 6.62e6, -3.3e-308]
        {
            let text = write_shortest(x, &mut [0; 32]).to_owned();
            assert_eq!(text, format!("{x:?}"));
            assert_eq!(text.parse::<f64>().unwrap().to_bits(), x.to_bits());
        }
    }
}
