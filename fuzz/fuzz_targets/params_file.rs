//! Parameter files: `judder_io::document_from_json(text)` then `.resolve()`
//! (what `--params FILE`, a sweep's `params` and summary.json's `params` go
//! through). Raw bytes, or (first byte 0xFF) a generated document with the
//! registry's keys.
//!
//! Checks beyond "no panic": a resolved document gives valid parameters
//! whose every value is finite (and a valid vehicle), the document written
//! out reads back as itself, and `ParamsDocument::full` of the parameters
//! reads back as the same parameters.
#![no_main]

use judder_fuzz::{json, split_mode};
use judder_io::{ParamsDocument, document_from_json, params_from_json};
use judder_model::ParamKey;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = match split_mode(data) {
        Ok(rest) => {
            static SHAPE: std::sync::OnceLock<json::Shape> = std::sync::OnceLock::new();
            json::generate(SHAPE.get_or_init(json::params_shape), rest)
        }
        // load_document refuses text that is not UTF-8.
        Err(raw) => match std::str::from_utf8(raw) {
            Ok(text) => text.to_owned(),
            Err(_) => return,
        },
    };
    let Ok(doc) = document_from_json(&text, "fuzz.json") else { return };
    for (key, value) in doc.values() {
        assert!(value.is_finite(), "{} = {value} accepted", key.info().key);
    }
    let Ok(params) = doc.resolve() else { return };
    params.validate().expect("resolved parameters are valid");
    for &key in ParamKey::ALL {
        if let Some(value) = key.of_params(&params) {
            assert!(value.is_finite() && key.check(value).is_ok(), "{}: {value}", key.info().key);
        }
    }
    assert!(params.thermal.diffusivity().is_finite());
    if let Some(vehicle) = doc.vehicle() {
        vehicle.validate().expect("a resolved document has a valid vehicle");
    }
    // The document itself, written and read back, is the same document.
    let text = serde_json::to_string(&doc).expect("documents serialise");
    let reread = document_from_json(&text, "written").expect("a written document parses");
    assert_eq!(reread, doc, "{text}");
    let written = serde_json::to_string(&ParamsDocument::full(&params)).expect("documents serialise");
    let again = params_from_json(&written, "written").expect("a written document reads back");
    assert_eq!(again, params, "{written}");
});
