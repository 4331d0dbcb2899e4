//! The plan of a run: the maps to compute (one per parameter set), each cut
//! into units, with a fingerprint of everything that changes the bytes of
//! the results.

use std::sync::Arc;

use judder_det::RootOptions;
use judder_io::ParamsDocument;
use sha2::{Digest, Sha256};

use crate::SweepDefinition;
use crate::bands::{EDGE_TOLERANCE_HZ, PEAK_SEARCH_TOLERANCE_HZ, PEAK_TOLERANCE_HZ};
use crate::compute::ThermalRuns;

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
    /// Shared by clones: they are the same map.
    thermal_runs: SharedThermalRuns,
}

/// [`ThermalRuns`] behind an `Arc`; a cache, so it plays no part in a
/// map's equality.
#[derive(Debug, Clone, Default)]
struct SharedThermalRuns(Arc<ThermalRuns>);

impl PartialEq for SharedThermalRuns {
    fn eq(&self, _: &Self) -> bool {
        true
    }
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

    /// The thermal model's runs at this map's speeds, shared by its units
    /// in this process (thermal-rates sweeps; empty otherwise).
    pub fn thermal_runs(&self) -> &ThermalRuns {
        &self.thermal_runs.0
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
                let map = MapPlan {
                    fingerprint: fingerprint(&def),
                    units,
                    first_unit,
                    def,
                    thermal_runs: SharedThermalRuns::default(),
                };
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

    /// The units of one shard, in global order (see [`Shard`]).
    pub fn shard_units(&self, shard: Shard) -> impl Iterator<Item = UnitId> + '_ {
        (shard.index..self.units).step_by(shard.count).map(|global| self.unit(global))
    }

    /// The fingerprint of a study of these maps (study.json's): the SHA-256
    /// of the maps' fingerprints, one a line.
    pub fn study_fingerprint(&self) -> String {
        let lines: Vec<&str> = self.maps.iter().map(|m| m.fingerprint.as_str()).collect();
        judder_results::sha256_hex(lines.join("\n").as_bytes())
    }

    /// Cells over all maps.
    pub fn cells(&self) -> u64 {
        self.maps.iter().map(|m| m.def.cells()).sum()
    }
}

/// Most shards of one run.
pub const MAX_SHARDS: usize = 100_000;

/// One shard of a plan: shard `index` of `count`, 0 ≤ index < count.
///
/// Units are dealt round-robin by global index: shard I computes the units
/// I, I + N, I + 2N, … of the plan (over every map of a study). Units are
/// equal-sized (but for the last of each map), so the shards' cell counts
/// differ by at most one unit (plus one short unit per map of a study);
/// and since neighbouring units cost about the same while the cost per
/// speed changes along the grid (in the thermal-rates mode it grows with
/// the speed, the thermal model running f × t revolutions), dealing them
/// round-robin balances the shards' time too, where contiguous blocks would
/// give the last shard the most expensive speeds. The merge streams the
/// units in order whatever the dealing, reading unit k from shard k mod N.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Shard {
    index: usize,
    count: usize,
}

impl Shard {
    /// Shard `index` of `count`: needs 1 ≤ count ≤ [`MAX_SHARDS`] and
    /// index < count.
    pub fn new(index: usize, count: usize) -> Result<Self, String> {
        if count == 0 {
            return Err("the shard count N must be at least 1".to_owned());
        }
        if count > MAX_SHARDS {
            return Err(format!("the shard count N = {count} is beyond {MAX_SHARDS}"));
        }
        if index >= count {
            return Err(format!(
                "shard index {index} is not below the shard count {count} (shards are 0 to N-1)"
            ));
        }
        Ok(Self { index, count })
    }

    /// `I/N` as given to `--shard`.
    pub fn parse(text: &str) -> Result<Self, String> {
        let (i, n) = text.split_once('/').ok_or_else(|| format!("expected I/N (e.g. 0/4), got {text:?}"))?;
        let number = |s: &str, what: &str| {
            s.trim()
                .parse::<usize>()
                .map_err(|_| format!("{what} must be a whole number ≥ 0 in I/N, got {s:?}"))
        };
        Self::new(number(i, "the shard index I")?, number(n, "the shard count N")?)
    }

    /// The shard of a Slurm job-array task, from the variables Slurm sets
    /// (`var` reads one): index = (SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN)
    /// / SLURM_ARRAY_TASK_STEP (1 when unset), count = SLURM_ARRAY_TASK_COUNT.
    /// `--array=1-7:2` has the tasks 1, 3, 5, 7 (min 1, step 2, count 4):
    /// shards 0 to 3. None when SLURM_ARRAY_TASK_ID is unset (not an array
    /// task); an error when the variables do not describe an evenly spaced
    /// array holding the task (a missing MIN or COUNT, a task off the step,
    /// MAX not MIN + (COUNT − 1) × STEP).
    pub fn from_slurm(var: impl Fn(&str) -> Option<String>) -> Result<Option<Self>, String> {
        let Some(id) = var("SLURM_ARRAY_TASK_ID") else {
            return Ok(None);
        };
        let number = |name: &str, text: &str| {
            text.trim().parse::<usize>().map_err(|_| format!("{name}={text:?} is not a whole number ≥ 0"))
        };
        let required = |name: &str| {
            var(name)
                .ok_or_else(|| format!("SLURM_ARRAY_TASK_ID is set but {name} is not"))
                .and_then(|text| number(name, &text))
        };
        let id = number("SLURM_ARRAY_TASK_ID", &id)?;
        let min = required("SLURM_ARRAY_TASK_MIN")?;
        let count = required("SLURM_ARRAY_TASK_COUNT")?;
        let step = match var("SLURM_ARRAY_TASK_STEP") {
            Some(text) => number("SLURM_ARRAY_TASK_STEP", &text)?,
            None => 1,
        };
        let context = || {
            format!(
                "SLURM_ARRAY_TASK_ID={id}, _MIN={min}, _STEP={step}, _COUNT={count}: not an evenly spaced \
                 job array holding this task"
            )
        };
        if step == 0 || id < min || (id - min) % step != 0 {
            return Err(context());
        }
        if let Some(max) = var("SLURM_ARRAY_TASK_MAX") {
            let max = number("SLURM_ARRAY_TASK_MAX", &max)?;
            let last =
                count.checked_sub(1).and_then(|c| c.checked_mul(step)).and_then(|d| d.checked_add(min));
            if last != Some(max) {
                return Err(format!("{} (_MAX={max})", context()));
            }
        }
        Self::new((id - min) / step, count).map(Some).map_err(|e| format!("{}: {e}", context()))
    }

    /// Index I of the shard.
    pub fn index(&self) -> usize {
        self.index
    }

    /// Number N of shards.
    pub fn count(&self) -> usize {
        self.count
    }

    /// The shard (index) of the unit with global index `global` among
    /// `count` shards.
    pub fn owner(global: usize, count: usize) -> usize {
        global % count
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// The fingerprint of a map (see [`MapPlan::fingerprint`]).
fn fingerprint(def: &SweepDefinition) -> String {
    let mut canonical = serde_json::json!({
        "version": env!("CARGO_PKG_VERSION"),
        "params": ParamsDocument::full(def.params()),
        "speeds_hz": def.speeds(),
        "hot_spots": def.hot_spots(),
        "rates": def.rates(),
        "sigma_range": [def.sigma_range().0, def.sigma_range().1],
        "speeds_per_unit": SPEEDS_PER_UNIT,
        "root_options": format!("{:?}", RootOptions::default()),
        "band_tolerances_hz": [EDGE_TOLERANCE_HZ, PEAK_TOLERANCE_HZ, PEAK_SEARCH_TOLERANCE_HZ],
    });
    if matches!(def.rates(), crate::RatesSpec::Thermal { .. }) {
        canonical["rates_interpolation"] = serde_json::json!({
            "node_spacing": crate::compute::RATE_NODE_SPACING,
            "intervals_of": "the map's speed grid",
            "check_tolerance": crate::compute::RATE_CHECK_TOLERANCE,
            "split_by": "revolutions and steps per revolution",
            "min_regime_speeds": crate::compute::MIN_INTERPOLATED_REGIME,
            "bisections": crate::compute::RATE_BISECTIONS,
        });
    }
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
