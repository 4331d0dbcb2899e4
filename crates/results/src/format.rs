//! How numbers and names are written: every float in its shortest text that
//! reads back as exactly the same number (Rust's `{:?}` for f64: plain
//! digits from 1e-5 to 1e16, an exponent outside), branch names as in
//! [`Branch::name`].

use judder_model::Branch;
use serde::{Deserialize, Deserializer, Serializer};

/// Shortest round-trip text of `x`, by Ryū: plain decimals from 1e-5 to
/// below 1e16, an exponent outside (`1e-7`, `1.5e16`). About 3× faster
/// than `{:?}`, which matters for the rows of a big sweep.
pub fn write_shortest(x: f64, buffer: &mut ryu::Buffer) -> &str {
    buffer.format(x)
}

/// serde `with` module: an f64 as its shortest round-trip text.
pub mod shortest {
    use super::*;

    /// Serialises `x` as a string field (a plain number in CSV).
    pub fn serialize<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(write_shortest(*x, &mut ryu::Buffer::new()))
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
            Some(x) => s.serialize_str(write_shortest(*x, &mut ryu::Buffer::new())),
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

/// A number for people: `significant` significant digits, trailing zeros
/// dropped; plain from 0.001 to 100 000, otherwise in engineering notation
/// (an exponent that is a multiple of 3: `1.9e6`, `6.29246e-6`,
/// `934e-12`). Files always use the shortest round-trip form instead.
pub fn engineering(x: f64, significant: usize) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == 0.0 {
        return "0".to_owned();
    }
    let significant = significant.clamp(1, 17);
    let magnitude = x.abs().log10().floor() as i32;
    let trim = |text: String| -> String {
        if text.contains('.') { text.trim_end_matches('0').trim_end_matches('.').to_owned() } else { text }
    };
    if (-3..5).contains(&magnitude) {
        let decimals = (significant as i32 - 1 - magnitude).max(0) as usize;
        return trim(format!("{x:.decimals$}"));
    }
    let exponent = 3 * magnitude.div_euclid(3);
    let mantissa = x / 10f64.powi(exponent);
    let decimals = (significant as i32 - 1 - (magnitude - exponent)).max(0) as usize;
    let text = trim(format!("{mantissa:.decimals$}"));
    // Rounding may carry the mantissa to 1000.
    if text.trim_start_matches('-').starts_with("1000") {
        return engineering(x.signum() * 10f64.powi(exponent + 3), significant);
    }
    format!("{text}e{exponent}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn engineering_notation() {
        assert_eq!(engineering(1.9e6, 4), "1.9e6");
        assert_eq!(engineering(6.292459068956534e-6, 6), "6.29246e-6");
        assert_eq!(engineering(9.34e-10, 4), "934e-12");
        assert_eq!(engineering(96.0, 4), "96");
        assert_eq!(engineering(32695.3809, 6), "32695.4");
        assert_eq!(engineering(0.00123456, 3), "0.00123");
        assert_eq!(engineering(-36e6, 4), "-36e6");
        assert_eq!(engineering(999999.9, 3), "1e6");
        assert_eq!(engineering(0.0, 3), "0");
        assert_eq!(engineering(41.389492308017786, 6), "41.3895");
    }

    #[test]
    fn shortest_round_trips() {
        let cases = [
            (0.0, "0.0"),
            (-0.0, "-0.0"),
            (41.39, "41.39"),
            (1e-5, "0.00001"),
            (1e-7, "1e-7"),
            (1e16, "1e16"),
            (1.2345678901234567e17, "1.2345678901234566e17"),
            (6.62e6, "6620000.0"),
            (-3.3e-308, "-3.3e-308"),
        ];
        for (x, want) in cases {
            let text = write_shortest(x, &mut ryu::Buffer::new()).to_owned();
            assert_eq!(text, want);
            assert_eq!(text.parse::<f64>().unwrap().to_bits(), x.to_bits());
        }
    }
}
