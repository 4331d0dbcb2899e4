//! The linear analysis a run is compared with: the rightmost characteristic
//! root over a range of hot-spot strips (judder-det).

use std::ops::RangeInclusive;

use judder_det::{CharacteristicMatrix, DEFAULT_SIGMA_RANGE, RootOptions, StripRoot, solve_strip};
use judder_model::{MechanicalParams, ThermalRates};

use crate::SimError;

/// Default hot-spot range of the comparison, 1..=30 (docs/model.md §5: far out
/// the neutral chain of roots, not pad contact, sets the real part).
pub const DEFAULT_HOT_SPOT_RANGE: RangeInclusive<u32> = 1..=30;

/// The rightmost characteristic root over the strips of a hot-spot range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearReference {
    /// Hot-spot number N of the strip that holds the root.
    pub hot_spots: u32,
    /// The root, with growth rate σω (1/s), frequency Im(s)·f (Hz), branch
    /// and complex mode.
    pub root: StripRoot,
    /// Whether every strip of the range was certified (all its roots found).
    pub certified: bool,
    /// First and last hot-spot number searched.
    pub range: (u32, u32),
}

/// The root with the largest σ over the strips `hot_spots` at `speed_hz`,
/// each searched over judder-det's default σ range.
pub fn rightmost_root(
    params: &MechanicalParams,
    speed_hz: f64,
    rates: ThermalRates,
    hot_spots: RangeInclusive<u32>,
) -> Result<LinearReference, SimError> {
    let (first, last) = (*hot_spots.start(), *hot_spots.end());
    if first == 0 || first > last {
        return Err(SimError::HotSpotRange { first, last });
    }
    let matrix = CharacteristicMatrix::new(params, speed_hz, rates)?;
    let options = RootOptions::default();
    let mut best: Option<(u32, StripRoot)> = None;
    let mut certified = true;
    for n in hot_spots {
        let strip = solve_strip(&matrix, n, DEFAULT_SIGMA_RANGE, &[], &options)?;
        certified &= strip.certified();
        if let Some(root) = strip.rightmost()
            && best.is_none_or(|(_, b)| root.s.re > b.s.re)
        {
            best = Some((n, *root));
        }
    }
    let (hot_spots, root) = best.ok_or(SimError::NoRoot { first, last, speed_hz })?;
    Ok(LinearReference { hot_spots, root, certified, range: (first, last) })
}
