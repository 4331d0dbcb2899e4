//! Sweep checkpoints: `Store::load(&plan, unit)` on the bytes of
//! `DIR/.partial/unit-000000.ckpt`, for two small fixed plans (fixed
//! rates: 40 and 41.39 Hz × N 9..=10; thermal rates: 30..31 Hz step 0.5 ×
//! N 1..=2), then `Store::load_with_rows` of an accepted checkpoint (what
//! the merge of a resumed or sharded sweep does with it). Three input forms, by the first byte:
//!
//! - anything but 0xFE/0xFF: the file's bytes as they are, loaded against
//!   both plans (the checksum turns nearly all away: this fuzzes the
//!   decoding of the binary format);
//! - 0xFE: the rest is parsed as a checkpoint file, given each plan's
//!   fingerprint and a recomputed checksum, written and loaded (mutations
//!   of real checkpoints that reach the shape checks);
//! - 0xFF: a unit generated for one plan (the first byte of the rest picks
//!   it; cells, speed indices, hot-spot numbers, roots at and across the σ
//!   region and strip edges, NaN, rates), with a true checksum.
//!
//! Checks beyond "no panic": an accepted checkpoint has the plan's shape
//! (cell count, indices, finite roots inside the region and strip, sorted,
//! positive finite rates in the thermal mode), and its rows block reads
//! back as roots.csv rows, one per root.
#![no_main]

use std::path::Path;
use std::sync::OnceLock;

use arbitrary::Unstructured;
use judder_fuzz::{CHECKPOINT_PLANS as PLANS, clear_dir, scratch_dir};
use judder_model::Branch;
use judder_results::{Cell, CellRoot, Checkpoint, RootRow, UnitResult, WorkStats};
use judder_sweep::{Plan, RatesSpec, Store, UnitId, parse_sweep};
use libfuzzer_sys::fuzz_target;

const UNIT: UnitId = UnitId { map: 0, index: 0 };

fn plans() -> &'static [Plan; 2] {
    static PLANS_: OnceLock<[Plan; 2]> = OnceLock::new();
    PLANS_.get_or_init(|| PLANS.map(|text| Plan::single(parse_sweep(text, "plan", Path::new(".")).unwrap())))
}

/// A number near the interesting `values`, or any f64 one time in eight.
fn near(u: &mut Unstructured, values: &[f64]) -> arbitrary::Result<f64> {
    let base = values[u.choose_index(values.len())?];
    Ok(match u.int_in_range(0..=7u8)? {
        0..=3 => base,
        4 => base.next_up(),
        5 => base.next_down(),
        6 => base + f64::from(u.int_in_range(-1000..=1000i32)?) * 1e-3,
        _ => f64::from_bits(u.arbitrary()?),
    })
}

fn rare(u: &mut Unstructured, n: u32) -> arbitrary::Result<bool> {
    Ok(u.int_in_range(0..=n - 1)? == n - 1)
}

/// A unit result for `plan`, mostly of the right shape.
fn generated_unit(plan: &Plan, u: &mut Unstructured) -> arbitrary::Result<UnitResult> {
    let map = &plan.maps()[0];
    let def = map.def();
    let speeds = map.unit_speeds(0);
    let strips = def.hot_spots();
    let (sigma_min, sigma_max) = def.sigma_range();
    let mut cells_count = speeds.len() * strips.len();
    if rare(u, 16)? {
        cells_count = u.int_in_range(0..=cells_count + 2)?;
    }
    let mut cells = Vec::with_capacity(cells_count);
    for i in 0..cells_count {
        let (strip, k) = (i / speeds.len(), i % speeds.len());
        let n = strips.get(strip).copied().unwrap_or(1);
        let speed_index = if rare(u, 32)? { u.arbitrary()? } else { (speeds.start + k) as u32 };
        let hot_spots = if rare(u, 32)? { u.arbitrary()? } else { n };
        let nf = f64::from(n);
        let mut roots = Vec::new();
        for _ in 0..u.int_in_range(0..=5u8)? {
            let sigma = near(u, &[sigma_min, sigma_max, 0.0, -0.1, 0.05])?;
            let im = near(u, &[nf, nf - 0.5, nf + 0.5, nf + 0.49])?;
            let branch = Branch::ALL[u.choose_index(Branch::ALL.len())?];
            roots.push(CellRoot { sigma, im, branch });
        }
        if !rare(u, 8)? {
            roots.sort_by(|a, b| b.sigma.total_cmp(&a.sigma));
        }
        cells.push(Cell { speed_index, hot_spots, certified: u.arbitrary()?, roots });
    }
    let thermal = matches!(def.rates(), RatesSpec::Thermal { .. });
    let mut rates_count = if thermal { speeds.len() } else { 0 };
    if rare(u, 16)? {
        rates_count = u.int_in_range(0..=speeds.len() + 1)?;
    }
    let mut rates = Vec::new();
    for _ in 0..rates_count {
        rates.push([near(u, &[1.00001, 1.0, 0.0])?, near(u, &[0.99999, 1.0, 0.0])?]);
    }
    let index = if rare(u, 32)? { u.arbitrary()? } else { map.first_unit() };
    let stats = if rare(u, 4)? {
        WorkStats { cells: u.arbitrary()?, newton_iterations: u.arbitrary()?, ..WorkStats::default() }
    } else {
        WorkStats { cells: cells_count as u64, ..WorkStats::default() }
    };
    Ok(UnitResult { index, cells, rates, stats })
}

/// Loads the checkpoint in `store` against `plan` and checks what it accepts.
fn load_and_check(plan: &Plan, store: &Store) {
    let Some(checkpoint) = store.load(plan, UNIT) else { return };
    let map = &plan.maps()[0];
    let def = map.def();
    let unit = &checkpoint.unit;
    let speeds = map.unit_speeds(0);
    let (sigma_min, sigma_max) = def.sigma_range();
    assert_eq!(checkpoint.fingerprint, map.fingerprint());
    assert!(checkpoint.intact());
    assert_eq!(unit.cells.len(), speeds.len() * def.hot_spots().len());
    let mut roots = 0;
    for cell in &unit.cells {
        assert!(speeds.contains(&(cell.speed_index as usize)));
        assert!(def.hot_spots().contains(&cell.hot_spots));
        let n = f64::from(cell.hot_spots);
        for r in &cell.roots {
            assert!(r.sigma.is_finite() && r.im.is_finite(), "{r:?}");
            assert!((sigma_min..=sigma_max).contains(&r.sigma) && (r.im - n).abs() <= 0.5, "{r:?}");
        }
        assert!(cell.roots.windows(2).all(|w| w[0].sigma >= w[1].sigma));
        roots += cell.roots.len();
    }
    match def.rates() {
        RatesSpec::Fixed { .. } => assert!(unit.rates.is_empty()),
        RatesSpec::Thermal { .. } => {
            assert_eq!(unit.rates.len(), speeds.len());
            assert!(unit.rates.iter().flatten().all(|x| x.is_finite() && *x > 0.0));
        }
    }
    // merge_map adds these up over every unit of a map (up to 2^24 units):
    // what load accepts must be consistent with the cells and small enough
    // that the sums cannot overflow.
    assert_eq!(unit.stats.cells, unit.cells.len() as u64, "stats.cells disagrees with the cells");
    for (name, count) in work_counters(&unit.stats) {
        assert!(count <= MAX_UNIT_COUNT, "stats.{name} = {count} accepted");
    }
    let (_, block) = store.load_with_rows(plan, UNIT).expect("an accepted unit loads with its rows");
    // The block reads back as roots.csv would (header added).
    let (fresh, count) = judder_sweep::store::unit_rows(plan, UNIT, unit);
    assert_eq!(count as usize, roots);
    assert_eq!(checkpoint.rows, count, "the checkpoint's row count disagrees with its cells");
    assert!(block == fresh, "Store::load_with_rows gave a block that is not the unit's rows");
    {
        let path = store.dir().join("check.csv");
        let mut text = format!("{}\n", <RootRow as judder_results::Row>::header_line()).into_bytes();
        text.extend_from_slice(&block);
        std::fs::write(&path, text).unwrap();
        let read = judder_results::read_csv(&path, |row: RootRow| {
            assert!(row.speed_hz.is_finite() && row.growth_per_s.is_finite() && row.frequency_hz.is_finite());
            Ok(())
        })
        .expect("formatted rows read back");
        assert_eq!(read, count);
    }
}

/// Largest value of a work counter of one unit that merge can add up over
/// 2^24 units (a billion speeds) without overflowing u64.
const MAX_UNIT_COUNT: u64 = 1 << 39;

fn work_counters(s: &WorkStats) -> [(&'static str, u64); 13] {
    [
        ("cells", s.cells),
        ("uncertified_cells", s.uncertified_cells),
        ("contour_refused_cells", s.contour_refused_cells),
        ("count_mismatch_cells", s.count_mismatch_cells),
        ("depth_exceeded_cells", s.depth_exceeded_cells),
        ("missing_thermal_roots", s.missing_thermal_roots),
        ("unlabelled_roots", s.unlabelled_roots),
        ("unstable_mechanical_cells", s.unstable_mechanical_cells),
        ("newton_iterations", s.newton_iterations),
        ("newton_evaluations", s.newton_evaluations),
        ("argument_principle_evaluations", s.argument_principle_evaluations),
        ("contour_moves", s.contour_moves),
        ("subdivisions", s.subdivisions),
    ]
}

fuzz_target!(|data: &[u8]| {
    let plans = plans();
    let dir = scratch_dir("checkpoint");
    clear_dir(dir);
    let store = Store::in_dir(dir);
    std::fs::create_dir_all(store.dir()).unwrap();
    let path = store.checkpoint_path(0);
    match data.split_first() {
        Some((0xFE, rest)) => {
            let Some(mut checkpoint) = Checkpoint::from_bytes(rest) else { return };
            for plan in plans {
                checkpoint.fingerprint = plan.maps()[0].fingerprint().to_owned();
                checkpoint.checksum = Checkpoint::checksum_of(&checkpoint.unit);
                std::fs::write(&path, checkpoint.to_bytes()).unwrap();
                load_and_check(plan, &store);
            }
        }
        Some((0xFF, rest)) => {
            let mut u = Unstructured::new(rest);
            let Ok(which) = u.int_in_range(0..=1usize) else { return };
            let plan = &plans[which];
            let Ok(unit) = generated_unit(plan, &mut u) else { return };
            let rows: Vec<u8> = u.arbitrary().unwrap_or_default();
            let mut fingerprint = plan.maps()[0].fingerprint().to_owned();
            if rare(&mut u, 32).unwrap_or(false) {
                fingerprint = u.arbitrary().unwrap_or_default();
            }
            let count = u.arbitrary().unwrap_or(0);
            let checkpoint = Checkpoint::new(&fingerprint, unit, &rows, count);
            std::fs::write(&path, checkpoint.to_bytes()).unwrap();
            load_and_check(plan, &store);
        }
        _ => {
            std::fs::write(&path, data).unwrap();
            for plan in plans {
                load_and_check(plan, &store);
            }
        }
    }
});
