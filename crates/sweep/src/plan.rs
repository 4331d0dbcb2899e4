//! The plan of a run: the maps to compute (one per parameter set), each cut
//! into units, with a fingerprint of everything that changes the bytes of
//! the results.

use judder_det::RootOptions;
use judder_io::ParamsDocument;
use sha2::{Digest, Sha256};

use crate::SweepDefinition;
use crate::bands::{EDGE_TOLERANCE_HZ, PEAK_TOLERANCE_HZ};

/// Consecutive speeds per unit. Part of the result's identity (and of the
/// fingerprint): the first speed of each unit is solved without
/// continuation hints.
pub const SPEEDS_PER_UNIT: usize = 64;

/// One stability map of a plan: a validated sweep of one parameter set.
#[derive(Debug, Clone, PartialEq)]
pub struct MapPlan {
    def: SweepDefinition,
    fingerprint: String,
    units: usize,
    first_unit: usize,
}

impl MapPlan {
    /// The sweep of this map.
    pub fn def(&self) -> &SweepDefinition {
        &self.def
    }

    /// Fingerprint of everything that determines this map's files: program
    /// version, parameters, grid, rates, σ range, unit size, solver options
    /// and band tolerances. Checkpoints carry it; a checkpoint with another
    /// fingerprint belongs to another sweep.
    pub fn fingerprint(&self) -> &str {
        &self.fingerprint
    }

    /// Number of units of this map.
    pub fn units(&self) -> usize {
        self.units
    }

    /// Global index of this map's first unit.
    pub fn first_unit(&self) -> usize {
        self.first_unit
    }

    /// Speed indices of this map's unit `index` (local to the map).
    pub fn unit_speeds(&self, index: usize) -> std::ops::Range<usize> {
        let start = index * SPEEDS_PER_UNIT;
        start..(start + SPEEDS_PER_UNIT).min(self.def.speeds().len())
    }
}

/// A unit of a plan: unit `index` of map `map`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct UnitId {
    /// Index of the map in the plan.
    pub map: usize,
    /// Index of the unit within its map.
    pub index: usize,
}

/// Everything a run computes: maps × units, each unit with a stable global
/// index (maps in order, units in speed order within a map).
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    maps: Vec<MapPlan>,
    units: usize,
}

impl Plan {
    /// The plan of one sweep.
    pub fn single(def: SweepDefinition) -> Self {
        Self::of_maps(vec![def])
    }

    /// The plan of several maps, computed in this order.
    pub fn of_maps(defs: Vec<SweepDefinition>) -> Self {
        let mut first_unit = 0;
        let maps = defs
            .into_iter()
            .map(|def| {
                let units = def.speeds().len().div_ceil(SPEEDS_PER_UNIT);
                let map = MapPlan { fingerprint: fingerprint(&def), units, first_unit, def };
                first_unit += units;
                map
            })
            .collect();
        Self { maps, units: first_unit }
    }

    /// The maps, in order.
    pub fn maps(&self) -> &[MapPlan] {
        &self.maps
    }

    /// Number of units over all maps.
    pub fn unit_count(&self) -> usize {
        self.units
    }

    /// The unit of a global index (< [`Self::unit_count`]).
    pub fn unit(&self, global: usize) -> UnitId {
        let map = self.maps.partition_point(|m| m.first_unit + m.units <= global);
        UnitId { map, index: global - self.maps[map].first_unit }
    }

    /// Every unit, in global order.
    pub fn all_units(&self) -> impl Iterator<Item = UnitId> + '_ {
        self.maps.iter().enumerate().flat_map(|(map, m)| (0..m.units).map(move |index| UnitId { map, index }))
    }

    /// Cells of one unit.
    pub fn unit_cells(&self, unit: UnitId) -> u64 {
        let m = &self.maps[unit.map];
        m.unit_speeds(unit.index).len() as u64 * m.def.hot_spots().len() as u64
    }

    /// Cells over all maps.
    pub fn cells(&self) -> u64 {
        self.maps.iter().map(|m| m.def.cells()).sum()
    }
}

/// The fingerprint of a map (see [`MapPlan::fingerprint`]).
fn fingerprint(def: &SweepDefinition) -> String {
    let canonical = serde_json::json!({
        "version": env!("CARGO_PKG_VERSION"),
        "params": ParamsDocument::full(def.params()),
        "speeds_hz": def.speeds(),
        "hot_spots": def.hot_spots(),
        "rates": def.rates(),
        "sigma_range": [def.sigma_range().0, def.sigma_range().1],
        "speeds_per_unit": SPEEDS_PER_UNIT,
        "root_options": format!("{:?}", RootOptions::default()),
        "band_tolerances_hz": [EDGE_TOLERANCE_HZ, PEAK_TOLERANCE_HZ],
    });
    Sha256::digest(canonical.to_string().as_bytes()).iter().map(|b| format!("{b:02x}")).collect()
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;
    use crate::parse_sweep;

    fn def(text: &str) -> SweepDefinition {
        parse_sweep(text, "t", Path::new(".")).unwrap()
    }

    #[test]
    fn fingerprint_changes_with_the_grid_and_parameters() {
        let a = def(r#"{"speed_hz": {"values": [40]}, "hot_spots": {"from": 1, "to": 2}}"#);
        let b = def(r#"{"speed_hz": {"values": [40]}, "hot_spots": {"from": 1, "to": 3}}"#);
        let c = def(
            r#"{"speed_hz": {"values": [40]}, "hot_spots": {"from": 1, "to": 2}, "params": {"mechanical": {"ki": 7e6}}}"#,
        );
        let prints: Vec<String> = [a.clone(), b, c]
            .into_iter()
            .map(|d| Plan::single(d).maps()[0].fingerprint().to_owned())
            .collect();
        assert_ne!(prints[0], prints[1]);
        assert_ne!(prints[0], prints[2]);
        assert_eq!(prints[0], Plan::single(a).maps()[0].fingerprint());
    }

    #[test]
    fn global_unit_indices_run_over_the_maps_in_order() {
        let small = def(
            r#"{"speed_hz": {"from": 10, "to": 11.99, "step": 0.01}, "hot_spots": {"from": 1, "to": 2}}"#,
        );
        let one = def(r#"{"speed_hz": {"values": [40]}, "hot_spots": {"from": 1, "to": 2}}"#);
        let plan = Plan::of_maps(vec![small, one]);
        assert_eq!(plan.maps()[0].units(), 4); // 200 speeds in units of 64
        assert_eq!(plan.unit_count(), 5);
        assert_eq!(plan.unit(3), UnitId { map: 0, index: 3 });
        assert_eq!(plan.unit(4), UnitId { map: 1, index: 0 });
        assert_eq!(plan.all_units().count(), 5);
        assert_eq!(plan.unit_cells(UnitId { map: 0, index: 3 }), 8 * 2);
        assert_eq!(plan.cells(), 402);
    }
}
