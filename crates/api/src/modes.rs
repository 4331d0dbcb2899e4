//! `judder modes --json`: the undamped natural modes (Table 3).

use judder_model::{MechanicalParams, natural_modes};
use serde::Serialize;

/// Version of the `judder modes --json` layout; raised when a field changes
/// meaning or goes away.
const MODES_SCHEMA_VERSION: u32 = 1;

#[derive(Serialize)]
struct ModesJson {
    schema_version: u32,
    modes: Vec<ModeJson>,
}

#[derive(Serialize)]
struct ModeJson {
    frequency_hz: f64,
    shape: ShapeJson,
}

#[derive(Serialize)]
struct ShapeJson {
    x1: f64,
    x2: f64,
    x3: f64,
}

/// `{"schema_version": 1, "modes": [{"frequency_hz", "shape": {"x1", "x2",
/// "x3"}}, …]}`: the undamped natural modes sorted by frequency (Hz), shapes
/// normalised to x1 = 1 (dimensionless).
pub fn modes_json(params: &MechanicalParams) -> serde_json::Value {
    let doc = ModesJson {
        schema_version: MODES_SCHEMA_VERSION,
        modes: natural_modes(params)
            .iter()
            .map(|m| ModeJson {
                frequency_hz: m.frequency_hz,
                shape: ShapeJson { x1: m.shape[0], x2: m.shape[1], x3: m.shape[2] },
            })
            .collect(),
    };
    serde_json::to_value(doc).expect("plain numbers serialise")
}
