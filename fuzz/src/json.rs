//! A structure-aware JSON generator driven by `arbitrary`.
//!
//! A [`Shape`] describes a document as the program expects it (the keys of
//! each object, the numbers worth trying at each place); [`generate`] writes
//! JSON text that mostly follows it and sometimes does not: keys left out,
//! repeated, misspelt or unknown; an array where an object belongs and the
//! other way round; numbers at, just inside and just beyond every limit,
//! negative zero, subnormals, integers past 2^53 and u64, tokens that are
//! not JSON (`NaN`, `Infinity`, `1e999`, `0x10`); strings with lone
//! surrogates or raw control characters; nesting thousands deep. The text
//! is written directly, not through `serde_json::Value`, so duplicate keys
//! and invalid tokens survive.
//!
//! Decisions are taken so that an exhausted input yields the conforming
//! choice: short inputs give plausible documents.

use std::fmt::Write as _;

use arbitrary::{Result, Unstructured};

/// What a document is expected to look like.
#[derive(Debug, Clone)]
pub enum Shape {
    /// A number; the values worth trying there (limits, the paper's value).
    Number(Vec<f64>),
    /// A string; the values worth trying there.
    Str(Vec<String>),
    /// `true` or `false`.
    Bool,
    /// An array whose elements have one shape.
    Array(Box<Shape>),
    /// An object with these keys, each with its shape.
    Object(Vec<(String, Shape)>),
    /// One of several shapes.
    OneOf(Vec<Shape>),
    /// Any JSON value.
    Any,
}

impl Shape {
    /// An object from `(key, shape)` pairs.
    pub fn object<'a>(entries: impl IntoIterator<Item = (&'a str, Shape)>) -> Self {
        Shape::Object(entries.into_iter().map(|(k, s)| (k.to_owned(), s)).collect())
    }

    /// A string with these values worth trying.
    pub fn strings<'a>(values: impl IntoIterator<Item = &'a str>) -> Self {
        Shape::Str(values.into_iter().map(str::to_owned).collect())
    }
}

/// Longest text generated, bytes (past it every value is a plain `0`).
const MAX_OUTPUT: usize = 256 << 10;
/// Nesting of the shape followed before values turn minimal.
const MAX_DEPTH: u32 = 24;

/// Numbers that break parsers, as text.
const EXTREME_NUMBERS: &[&str] = &[
    "0",
    "-0",
    "-0.0",
    "0e0",
    "1e308",
    "1.7976931348623157e308",
    "1e309",
    "-1e309",
    "5e-324",
    "2.2250738585072014e-308",
    "1e-400",
    "18446744073709551615",
    "18446744073709551616",
    "-9223372036854775808",
    "-9223372036854775809",
    "9007199254740993",
    "4294967295",
    "4294967296",
    "1e15",
    "1e16",
    "0.1",
    "1E3",
    "1e+2",
    "123456789012345678901234567890",
    "0.000000000000000000000000000001",
];

/// Tokens that are not JSON (or not a number), in places where a value belongs.
const JUNK: &[&str] = &[
    "NaN",
    "-NaN",
    "Infinity",
    "-Infinity",
    "nan",
    "inf",
    "1e999",
    "0x10",
    "+1",
    ".5",
    "1.",
    "01",
    "1e",
    "1e+",
    "--1",
    "1_000",
    "\"",
    "}",
    "]",
    ",",
    "//",
    "/*",
    "\u{feff}0",
    "tru",
    "nul",
    "",
    "\"\\ud800\"",
    "\"\\u00\"",
];

/// JSON text for `shape` from the bytes of `data`.
pub fn generate(shape: &Shape, data: &[u8]) -> String {
    let mut u = Unstructured::new(data);
    let mut g = Gen { u: &mut u, out: String::new() };
    // Running out of input is not an error: every choice falls back to the
    // conforming one.
    let _ = g.value(shape, 0);
    g.out
}

/// The `n`-th value of `values`, or `fallback` when there is none.
fn pick<T: Clone>(u: &mut Unstructured, values: &[T], fallback: T) -> Result<T> {
    if values.is_empty() { Ok(fallback) } else { Ok(values[u.choose_index(values.len())?].clone()) }
}

/// Whether a one-in-`n` event happens (never on an exhausted input).
fn rare(u: &mut Unstructured, n: u32) -> Result<bool> {
    Ok(u.int_in_range(0..=n - 1)? == n - 1)
}

/// `x` as JSON would most often write it (Rust's shortest round-trip form;
/// `NaN`/`inf` for non-finite values, which JSON has no token for).
fn number_text(x: f64) -> String {
    format!("{x:?}")
}

struct Gen<'a, 'b> {
    u: &'a mut Unstructured<'b>,
    out: String,
}

impl Gen<'_, '_> {
    fn full(&self) -> bool {
        self.out.len() > MAX_OUTPUT
    }

    fn value(&mut self, shape: &Shape, depth: u32) -> Result<()> {
        if self.full() || depth > MAX_DEPTH {
            self.out.push('0');
            return Ok(());
        }
        match self.u.int_in_range(0..=39u8)? {
            0..=33 => self.conforming(shape, depth),
            34 => self.any(depth),
            35 => self.other_container(shape, depth),
            36 => self.deep(shape),
            37 => {
                let junk = pick(self.u, JUNK, "NaN")?;
                self.out.push_str(junk);
                Ok(())
            }
            38 => {
                self.out.push_str("null");
                Ok(())
            }
            _ => {
                // A number where anything else belongs, a string where a number does.
                match shape {
                    Shape::Number(values) => self.string_of_number(values),
                    _ => self.number(&[]),
                }
            }
        }
    }

    fn conforming(&mut self, shape: &Shape, depth: u32) -> Result<()> {
        match shape {
            Shape::Number(values) => self.number(values),
            Shape::Str(values) => self.string(values),
            Shape::Bool => {
                let b = self.u.arbitrary::<bool>()?;
                self.out.push_str(if b { "true" } else { "false" });
                Ok(())
            }
            Shape::Array(element) => self.array(element, depth),
            Shape::Object(entries) => self.object(entries, depth),
            Shape::OneOf(shapes) => match shapes.len() {
                0 => self.any(depth),
                n => {
                    let i = self.u.choose_index(n)?;
                    self.value(&shapes[i], depth + 1)
                }
            },
            Shape::Any => self.any(depth),
        }
    }

    fn number(&mut self, values: &[f64]) -> Result<()> {
        let base = pick(self.u, values, 1.0)?;
        let text = match self.u.int_in_range(0..=15u8)? {
            0..=5 => number_text(base),
            6 => number_text(base.next_up()),
            7 => number_text(base.next_down()),
            8 => number_text(-base),
            9 => {
                let exponent = self.u.int_in_range(-12..=12i32)?;
                number_text(base * 10f64.powi(exponent))
            }
            10 => self.u.arbitrary::<i64>()?.to_string(),
            11 => number_text(f64::from_bits(self.u.arbitrary::<u64>()?)),
            12 => pick(self.u, EXTREME_NUMBERS, "0")?.to_owned(),
            13 => self.u.int_in_range(0..=20u8)?.to_string(),
            14 => format!("{base:e}"),
            _ => {
                let digits = self.u.int_in_range(1..=400usize)?;
                format!("1{}", "0".repeat(digits))
            }
        };
        self.out.push_str(&text);
        Ok(())
    }

    fn string_of_number(&mut self, values: &[f64]) -> Result<()> {
        let base = pick(self.u, values, 1.0)?;
        write!(self.out, "\"{}\"", number_text(base)).expect("writing to a String cannot fail");
        Ok(())
    }

    fn string(&mut self, values: &[String]) -> Result<()> {
        let base = pick(self.u, values, String::new())?;
        let text = match self.u.int_in_range(0..=15u8)? {
            0..=9 => quoted(&base),
            10 => quoted(&self.u.arbitrary::<String>()?),
            11 => "\"\\ud800\"".to_owned(),
            12 => format!("\"{base}\u{1}\t\n\""),
            13 => {
                let n = self.u.int_in_range(1..=5000usize)?;
                quoted(&base.repeat(n.min(MAX_OUTPUT / base.len().max(1))))
            }
            14 => quoted(&format!("{base}{}", self.u.arbitrary::<String>()?)),
            _ => "\"\"".to_owned(),
        };
        self.out.push_str(&text);
        Ok(())
    }

    fn array(&mut self, element: &Shape, depth: u32) -> Result<()> {
        let n = if rare(self.u, 16)? {
            self.u.int_in_range(0..=4000usize)?
        } else {
            self.u.int_in_range(1..=6usize)?
        };
        self.out.push('[');
        for i in 0..n {
            if self.full() {
                break;
            }
            if i > 0 {
                self.out.push(',');
            }
            self.value(element, depth + 1)?;
        }
        self.out.push(']');
        Ok(())
    }

    fn object(&mut self, entries: &[(String, Shape)], depth: u32) -> Result<()> {
        let mut keys: Vec<(String, &Shape)> = Vec::new();
        for (key, shape) in entries {
            // Each known key three times in four (all of them on an exhausted input).
            if !rare(self.u, 4)? {
                keys.push((key.clone(), shape));
            }
        }
        if rare(self.u, 8)? {
            keys.reverse();
        }
        for _ in 0..3 {
            if !rare(self.u, 5)? {
                continue;
            }
            let extra = match self.u.int_in_range(0..=3u8)? {
                // A key given twice.
                0 => match entries.len() {
                    0 => continue,
                    n => {
                        let (k, s) = &entries[self.u.choose_index(n)?];
                        (k.clone(), s)
                    }
                },
                // A key of the right spelling in the wrong case, or nearly.
                1 => match entries.len() {
                    0 => continue,
                    n => {
                        let (k, s) = &entries[self.u.choose_index(n)?];
                        let near = match self.u.int_in_range(0..=3u8)? {
                            0 => k.to_uppercase(),
                            1 => format!("{k}s"),
                            2 => format!(" {k}"),
                            _ => k.chars().skip(1).collect(),
                        };
                        (near, s)
                    }
                },
                2 => (self.u.arbitrary::<String>()?, &Shape::Any),
                _ => (String::new(), &Shape::Any),
            };
            let at = self.u.int_in_range(0..=keys.len())?;
            keys.insert(at, extra);
        }
        self.out.push('{');
        for (i, (key, shape)) in keys.into_iter().enumerate() {
            if self.full() {
                break;
            }
            if i > 0 {
                self.out.push(',');
            }
            self.out.push_str(&quoted(&key));
            self.out.push(':');
            self.value(shape, depth + 1)?;
        }
        self.out.push('}');
        Ok(())
    }

    /// An array where an object belongs (the values in order: serde's
    /// positional form), an object where an array or a scalar belongs.
    fn other_container(&mut self, shape: &Shape, depth: u32) -> Result<()> {
        match shape {
            Shape::Object(entries) => {
                self.out.push('[');
                for (i, (_, s)) in entries.iter().enumerate() {
                    if i > 0 {
                        self.out.push(',');
                    }
                    self.value(s, depth + 1)?;
                }
                self.out.push(']');
            }
            Shape::Array(element) => {
                self.out.push_str("{\"0\":");
                self.value(element, depth + 1)?;
                self.out.push('}');
            }
            other => {
                self.out.push('[');
                self.value(other, depth + 1)?;
                self.out.push(']');
            }
        }
        Ok(())
    }

    /// A value nested hundreds or thousands deep.
    fn deep(&mut self, shape: &Shape) -> Result<()> {
        if self.full() {
            self.out.push('0');
            return Ok(());
        }
        let n = if rare(self.u, 4)? {
            self.u.int_in_range(1..=20_000usize)?
        } else {
            self.u.int_in_range(1..=200usize)?
        };
        let objects = self.u.arbitrary::<bool>()?;
        let (open, close) = if objects { ("{\"a\":", "}") } else { ("[", "]") };
        for _ in 0..n {
            self.out.push_str(open);
        }
        // At the depth limit: a minimal value, never another deep nest.
        self.value(shape, MAX_DEPTH + 1)?;
        for _ in 0..n {
            self.out.push_str(close);
        }
        Ok(())
    }

    fn any(&mut self, depth: u32) -> Result<()> {
        if self.full() || depth > MAX_DEPTH {
            self.out.push('0');
            return Ok(());
        }
        match self.u.int_in_range(0..=6u8)? {
            0 => self.out.push_str("null"),
            1 => self.out.push_str(if self.u.arbitrary::<bool>()? { "true" } else { "false" }),
            2 => self.number(&[])?,
            3 => self.string(&[])?,
            4 => {
                let n = self.u.int_in_range(0..=4usize)?;
                self.out.push('[');
                for i in 0..n {
                    if i > 0 {
                        self.out.push(',');
                    }
                    self.any(depth + 1)?;
                }
                self.out.push(']');
            }
            5 => {
                let n = self.u.int_in_range(0..=4usize)?;
                self.out.push('{');
                for i in 0..n {
                    if i > 0 {
                        self.out.push(',');
                    }
                    let key = self.u.arbitrary::<String>()?;
                    self.out.push_str(&quoted(&key));
                    self.out.push(':');
                    self.any(depth + 1)?;
                }
                self.out.push('}');
            }
            _ => self.deep(&Shape::Any)?,
        }
        Ok(())
    }
}

/// `text` as a JSON string literal.
fn quoted(text: &str) -> String {
    serde_json::to_string(text).expect("strings serialise")
}

/// Numbers worth trying for a parameter of the registry: its paper value,
/// the plausible range's ends and just beyond, zero, the integer limits.
pub fn param_values(key: judder_model::ParamKey) -> Vec<f64> {
    let info = key.info();
    let f = judder_model::PLAUSIBLE_FACTOR;
    let mut values = vec![info.paper, info.paper * f, info.paper / f, 0.0, -0.0, 1.0, -info.paper];
    if let judder_model::Rule::Integer { min, max } = info.rule {
        values.extend([f64::from(min), f64::from(max), f64::from(min) - 1.0, f64::from(max) + 1.0, 4.5]);
    }
    values
}

/// The shape of a parameter file (`judder_io::document_from_json`): every
/// mechanical and thermal key of the registry, `thermal.kappa`, and the
/// vehicle section.
pub fn params_shape() -> Shape {
    use judder_model::{DIFFUSIVITY, Group, ParamKey};
    let section = |group: Group| {
        let mut keys: Vec<(String, Shape)> = ParamKey::in_group(group)
            .map(|k| (k.info().name.to_owned(), Shape::Number(param_values(k))))
            .collect();
        if group == Group::Thermal {
            let kappa = DIFFUSIVITY.paper;
            keys.push((DIFFUSIVITY.name.to_owned(), Shape::Number(vec![kappa, kappa * 1.01, kappa * 0.98])));
        }
        Shape::Object(keys)
    };
    let radius = Shape::Number(vec![0.31, 0.05, 2.0, 0.0, -0.31, 1e300]);
    Shape::object([
        ("mechanical", section(Group::Mechanical)),
        ("thermal", section(Group::Thermal)),
        ("vehicle", Shape::object([("rolling_radius_m", radius)])),
    ])
}

/// The shape of a sweep file (`judder_sweep::parse_sweep`); `params_files`
/// are the names worth trying for `params_file`.
pub fn sweep_shape(params_files: &[&str]) -> Shape {
    let speed = || Shape::Number(vec![40.0, 41.39, 10.0, 100.0, 1e-3, 1e3, 0.0, 1e-6, 0.01, 999.999]);
    let step = Shape::Number(vec![0.01, 0.5, 1e-6, 1e-7, 1e3, 0.0]);
    let hot_spot = || Shape::Number(vec![1.0, 9.0, 30.0, 0.0, 10_000.0, 10_001.0, 1e15, 1e16, 1.5]);
    let rate = || Shape::Number(vec![1.0, 1.00001, 0.99999, 0.0, 1e6, 1e-6]);
    let speed_hz = Shape::OneOf(vec![
        Shape::object([("from", speed()), ("to", speed()), ("step", step)]),
        Shape::object([("values", Shape::Array(Box::new(speed())))]),
    ]);
    let rates = Shape::OneOf(vec![
        Shape::object([("mode", Shape::strings(["fixed"])), ("alpha", rate()), ("beta", rate())]),
        Shape::object([
            ("mode", Shape::strings(["thermal", "magic"])),
            ("braking_time_s", Shape::Number(vec![10.0, 600.0, 0.0, 1e-3, 601.0])),
            ("refine", Shape::Number(vec![4.0, 1.0, 16.0, 0.0, 17.0, 4294967296.0])),
        ]),
    ]);
    let sigma = || Shape::Number(vec![-0.5, 0.5, 0.0, -5.0, 5.0, 0.2, 5.0000001]);
    Shape::object([
        ("name", Shape::strings(["paper-fig6", "x", ".", "..", "a/b", "a\\b", "", "tab\tname", "ünïcödé"])),
        ("params", params_shape()),
        ("params_file", Shape::strings(params_files.iter().copied())),
        ("speed_hz", speed_hz),
        ("hot_spots", Shape::object([("from", hot_spot()), ("to", hot_spot())])),
        ("rates", rates),
        ("region", Shape::object([("sigma_min", sigma()), ("sigma_max", sigma())])),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_inputs_give_conforming_documents() {
        let text = generate(&params_shape(), &[]);
        let doc: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert!(doc.get("mechanical").is_some_and(|m| m.get("ki").is_some()), "{text}");
        let text = generate(&sweep_shape(&["p.json"]), &[]);
        assert!(serde_json::from_str::<serde_json::Value>(&text).is_ok(), "{text}");
    }

    #[test]
    fn generation_terminates_on_any_input() {
        for seed in 0..200u32 {
            let data: Vec<u8> = (0..4096u32).map(|i| (i.wrapping_mul(2654435761) ^ seed) as u8).collect();
            let text = generate(&sweep_shape(&["p.json"]), &data);
            assert!(text.len() <= MAX_OUTPUT + 200_000);
        }
    }
}
