//! How numbers and names are written: every float in its shortest text that
//! reads back as exactly the same number (Rust's `{:?}` for f64: plain
//! digits from 1e-5 to 1e16, an exponent outside), branch names as in
//! [`Branch::name`].

use judder_model::Branch;
use serde::{Deserialize, Deserializer, Serializer};

/// A buffer for the shortest round-trip text of floats ([`Self::format`]).
pub struct Shortest {
    digits: zmij::Buffer,
    /// The text with an exponent's "+" dropped (`1e16`, not `1e+16`).
    unsigned_exponent: [u8; 32],
}

impl Default for Shortest {
    fn default() -> Self {
        Self::new()
    }
}

impl Shortest {
    /// An empty buffer.
    pub fn new() -> Self {
        Self { digits: zmij::Buffer::new(), unsigned_exponent: [0; 32] }
    }

    /// Shortest round-trip text of `x`: plain decimals from 1e-5 to below
    /// 1e16, an exponent outside (`1e-7`, `1.5e16`); `NaN`, `inf`, `-inf`.
    /// By Żmij (zmij, ~1.8× faster than Ryū, which matters for the rows of a
    /// big sweep), with Ryū's text: zmij writes a positive exponent with a
    /// sign (`1e+16`), which is dropped; the texts are otherwise the same
    /// (test `zmij_gives_the_text_of_ryu`).
    pub fn format(&mut self, x: f64) -> &str {
        let text = self.digits.format(x);
        // Only |x| ≥ 1e16 (and ±inf) is written with a positive exponent.
        if x.is_nan() || x.abs() < 1e16 {
            return text;
        }
        let Some(plus) = text.bytes().position(|b| b == b'+') else { return text };
        let (mantissa, exponent) = (&text.as_bytes()[..plus], &text.as_bytes()[plus + 1..]);
        let length = mantissa.len() + exponent.len();
        self.unsigned_exponent[..mantissa.len()].copy_from_slice(mantissa);
        self.unsigned_exponent[mantissa.len()..length].copy_from_slice(exponent);
        std::str::from_utf8(&self.unsigned_exponent[..length]).expect("float text is ASCII")
    }
}

/// Shortest round-trip text of `x` ([`Shortest::format`]).
pub fn write_shortest(x: f64, buffer: &mut Shortest) -> &str {
    buffer.format(x)
}

/// Appends [`write_shortest`] of `x` to `out`.
pub fn append_shortest(out: &mut Vec<u8>, x: f64) {
    out.extend_from_slice(Shortest::new().format(x).as_bytes());
}

/// serde `with` module: an f64 as its shortest round-trip text.
pub mod shortest {
    use super::*;

    /// Serialises `x` as a string field (a plain number in CSV).
    pub fn serialize<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(write_shortest(*x, &mut Shortest::new()))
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
            Some(x) => s.serialize_str(write_shortest(*x, &mut Shortest::new())),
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

    /// Reads a branch name, without copying it (a checkpoint holds one per
    /// root).
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Branch, D::Error> {
        d.deserialize_str(BranchVisitor)
    }

    struct BranchVisitor;

    impl serde::de::Visitor<'_> for BranchVisitor {
        type Value = Branch;

        fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str("a branch name")
        }

        fn visit_str<E: serde::de::Error>(self, text: &str) -> Result<Branch, E> {
            Branch::from_name(text).ok_or_else(|| {
                let names: Vec<&str> = Branch::ALL.iter().map(|b| b.name()).collect();
                E::custom(format!("unknown branch {text:?} (one of {})", names.join(", ")))
            })
        }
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
            let text = write_shortest(x, &mut Shortest::new()).to_owned();
            assert_eq!(text, want);
            assert_eq!(text.parse::<f64>().unwrap().to_bits(), x.to_bits());
        }
    }

    /// The file text of floats is Ryū's: zmij (with the exponent's "+"
    /// dropped) gives the same bytes on random bit patterns, on the sizes
    /// found in result files (1e-9..1e5, either sign) and on grid-like short
    /// decimals. A zmij release that changed its text would fail here.
    #[test]
    fn zmij_gives_the_text_of_ryu() {
        let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let (mut shortest, mut ryu) = (Shortest::new(), ryu::Buffer::new());
        let mut compared = 0;
        for _ in 0..300_000 {
            let unit = (next() >> 11) as f64 / (1u64 << 53) as f64;
            let sign = if next() & 1 == 0 { 1.0 } else { -1.0 };
            let grid = (next() % 10_000_000) as f64 / 100.0;
            for x in [f64::from_bits(next()), sign * 10f64.powf(-9.0 + 14.0 * unit), grid] {
                assert_eq!(shortest.format(x), ryu.format(x), "{x:e}");
                compared += 1;
            }
        }
        for x in [1e16, 1.5e16, 9.999999999999998e15, 1e-5, 9.99e-6, 5e-324, f64::MAX, -1e300, f64::NAN] {
            assert_eq!(shortest.format(x), ryu.format(x), "{x:e}");
        }
        assert_eq!(compared, 900_000);
    }
}
