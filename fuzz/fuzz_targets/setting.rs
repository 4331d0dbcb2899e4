//! `--set KEY=VALUE`: `judder_io::parse_setting(text)`, then the value
//! applied with `ParamKey::set_param` (mechanical, thermal) or
//! `ParamKey::set_rate` (rates), and through a parameter document.
//! Raw UTF-8 text (what clap hands over), or (first byte 0xFF) a generated
//! `KEY=VALUE` from the registry's keys (near misses included) and numbers
//! at and beyond each parameter's limits.
//!
//! Checks beyond "no panic": an accepted value is finite, an applied value
//! reads back exactly and leaves valid parameters.
#![no_main]

use arbitrary::Unstructured;
use judder_fuzz::{json, split_mode};
use judder_io::{ParamsDocument, parse_setting};
use judder_model::{Group, ParamKey, Params, ThermalRates};
use libfuzzer_sys::fuzz_target;

/// A generated `KEY=VALUE`.
fn generated(data: &[u8]) -> arbitrary::Result<String> {
    let mut u = Unstructured::new(data);
    let key = ParamKey::ALL[u.choose_index(ParamKey::ALL.len())?];
    let info = key.info();
    let key_text = match u.int_in_range(0..=7u8)? {
        0..=4 => info.key.to_owned(),
        5 => info.name.to_owned(),
        6 => info.key.to_uppercase(),
        _ => format!("{}{}", info.key, u.arbitrary::<String>()?),
    };
    // The value as JSON would write it (the same number text generator);
    // JSON-only forms such as `"2.2"` are just more text that is not a number.
    let value = json::generate(&json::Shape::Number(json::param_values(key)), u.take_rest());
    let space = |b: bool| if b { " " } else { "" };
    Ok(format!(
        "{}{key_text}{}={}{value}",
        space(value.len() % 3 == 0),
        space(value.len() % 5 == 0),
        space(value.len() % 7 == 0)
    ))
}

fuzz_target!(|data: &[u8]| {
    let text = match split_mode(data) {
        Ok(rest) => match generated(rest) {
            Ok(text) => text,
            Err(_) => return,
        },
        Err(raw) => match std::str::from_utf8(raw) {
            Ok(text) => text.to_owned(),
            Err(_) => return,
        },
    };
    let Ok(setting) = parse_setting(&text) else { return };
    let (key, value) = (setting.key, setting.value);
    assert!(value.is_finite(), "{text:?} gave {value}");

    let mut params = Params::paper();
    let mut rates = ThermalRates::UNIT;
    let applied_param = key.set_param(&mut params, value);
    let applied_rate = key.set_rate(&mut rates, value);
    match key.group() {
        Group::Rates => {
            assert!(matches!(applied_param, Ok(false)), "a rate is no parameter");
            if let Ok(changed) = applied_rate {
                assert!(changed);
                assert_eq!(key.of_rates(&rates), Some(value));
                rates.validate().expect("applied rates are valid");
            } else {
                assert_eq!(rates, ThermalRates::UNIT, "a refused rate changes nothing");
            }
        }
        Group::Mechanical | Group::Thermal => {
            assert!(matches!(applied_rate, Ok(false)), "a parameter is no rate");
            if let Ok(changed) = applied_param {
                assert!(changed);
                assert_eq!(key.of_params(&params), Some(value), "{text:?}");
                params.validate().expect("applied parameters are valid");
            } else {
                assert_eq!(params, Params::paper(), "a refused value changes nothing");
            }
            // The same value through a parameter document (a params file
            // with --set on top).
            let mut doc = ParamsDocument::default();
            doc.set(key, value);
            assert_eq!(doc.resolve().is_ok(), applied_param.is_ok(), "{text:?}");
        }
    }
});
