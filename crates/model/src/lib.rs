//! Parameters of the hot-judder model, their registry, the families of
//! roots, and the undamped modal analysis.
//!
//! Everything here is plain data and pure functions: no I/O, no serialisation
//! (file formats live in `judder-io`). The numbers of the paper's parameter set
//! come with the table they are taken from; units are SI throughout and are
//! stated in every field's documentation.

mod branch;
mod error;
mod modal;
mod params;
mod registry;

pub use branch::Branch;
pub use error::ParamError;
pub use modal::{NaturalMode, natural_modes};
pub use params::{MechanicalParams, Params, ThermalParams, ThermalRates, Vehicle};
pub use registry::{DIFFUSIVITY, Group, PLAUSIBLE_FACTOR, ParamInfo, ParamKey, Rule, UnknownKey};
