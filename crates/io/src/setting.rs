//! `--set KEY=VALUE`: one parameter changed on the command line.
//!
//! KEY is a registry key (`mechanical.ki`, `thermal.mu`, `rates.alpha`);
//! VALUE a number in SI units (`8e6`, `53.9`, `221` for `thermal.n_elements`).
//! The value is checked against the parameter's rule when it is applied.

use judder_model::ParamKey;

use crate::IoError;

/// Longest `--set` argument, bytes.
const MAX_SETTING_BYTES: usize = 256;

/// One `KEY=VALUE`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setting {
    /// The parameter.
    pub key: ParamKey,
    /// Its new value, SI units.
    pub value: f64,
}

/// Parses `KEY=VALUE`; the error names what is wrong (an unknown key with a
/// suggestion, a value that is not a finite number).
pub fn parse_setting(text: &str) -> Result<Setting, IoError> {
    let invalid = |message: String| IoError::Setting { text: text.chars().take(80).collect(), message };
    if text.len() > MAX_SETTING_BYTES {
        return Err(invalid(format!("longer than {MAX_SETTING_BYTES} bytes")));
    }
    let Some((key, value)) = text.split_once('=') else {
        return Err(invalid("expected KEY=VALUE, e.g. mechanical.ki=8e6".to_owned()));
    };
    let key = ParamKey::parse(key.trim()).map_err(|e| invalid(e.to_string()))?;
    let value: f64 = value.trim().parse().map_err(|_| {
        invalid(format!("the value {:?} of `{}` is not a number", value.trim(), key.info().key))
    })?;
    if !value.is_finite() {
        return Err(invalid(format!("the value of `{}` must be a finite number", key.info().key)));
    }
    Ok(Setting { key, value })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_parse_and_errors_name_the_problem() {
        assert_eq!(parse_setting("mechanical.ki=8e6").unwrap(), Setting { key: ParamKey::Ki, value: 8e6 });
        assert_eq!(parse_setting(" rates.alpha = 1.00001 ").unwrap().key, ParamKey::Alpha);
        for (text, needle) in [
            ("mechanical.ki", "KEY=VALUE"),
            ("ki=8e6", "did you mean `mechanical.ki`"),
            ("mechanical.ki=fast", "not a number"),
            ("mechanical.ki=inf", "finite"),
            ("mechanical.ki=NaN", "finite"),
        ] {
            let err = parse_setting(text).unwrap_err().to_string();
            assert!(err.contains(needle), "{text}: {err}");
        }
        assert!(parse_setting(&"x".repeat(1000)).is_err());
    }
}
