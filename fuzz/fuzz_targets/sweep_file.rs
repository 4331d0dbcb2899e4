//! Sweep files: `judder_sweep::parse_sweep(text, origin, base_dir)`, then
//! `Plan::single` and `check_size` (what `judder sweep FILE` does before
//! any work). Raw bytes (read as `load_sweep` reads them: lossy UTF-8), or
//! (first byte 0xFF) a generated sweep file with the real keys, inline
//! `params` and a `params_file` among files of the base directory: a valid
//! one, malformed ones, one beyond the size cap, a directory, a missing one.
//!
//! Checks beyond "no panic": an accepted sweep has at least one speed, all
//! finite, positive and strictly increasing (sampled), hot-spot numbers in
//! 1..=10000, a σ range across 0, valid parameters and rates, and a plan of
//! ⌈speeds/64⌉ units.
#![no_main]

use std::path::Path;
use std::sync::OnceLock;

use judder_fuzz::{json, scratch_dir, split_mode};
use judder_sweep::{DEFAULT_MAX_CELLS, Plan, RatesSpec, RunOptions, check_size, parse_sweep};
use libfuzzer_sys::fuzz_target;

/// The files a generated `params_file` may name (relative to the base).
const PARAMS_FILES: &[&str] = &[
    "p.json",
    "bad.json",
    "negative.json",
    "array.json",
    "empty.json",
    "big.json",
    "sub",
    "sub/../p.json",
    "missing.json",
    "",
    ".",
    "/dev/null",
    "/dev/zero",
];

/// The base directory, with the files of [`PARAMS_FILES`].
fn base() -> &'static Path {
    static READY: OnceLock<()> = OnceLock::new();
    let dir = scratch_dir("sweep_file");
    READY.get_or_init(|| {
        let write = |name: &str, bytes: &[u8]| std::fs::write(dir.join(name), bytes).unwrap();
        write("p.json", br#"{"mechanical": {"ko": 5e6}, "thermal": {"mu": 0.35, "n_elements": 101}}"#);
        write("bad.json", br#"{"mechanical": {"ko": "#);
        write("negative.json", br#"{"mechanical": {"m1": -2.2}}"#);
        write("array.json", br#"{"mechanical": [1, 2]}"#);
        write("empty.json", b"");
        write("big.json", &vec![b' '; (judder_io::MAX_PARAMS_BYTES + 1) as usize]);
        std::fs::create_dir_all(dir.join("sub")).unwrap();
    });
    dir
}

fuzz_target!(|data: &[u8]| {
    let base = base();
    let text = match split_mode(data) {
        Ok(rest) => {
            static SHAPE: OnceLock<json::Shape> = OnceLock::new();
            json::generate(SHAPE.get_or_init(|| json::sweep_shape(PARAMS_FILES)), rest)
        }
        Err(raw) => String::from_utf8_lossy(raw).into_owned(),
    };
    let Ok(def) = parse_sweep(&text, "fuzz.json", base) else { return };

    let speeds = def.speeds();
    let n = speeds.len();
    assert!(n >= 1, "a sweep without speeds");
    let samples = (0..256).map(|i| i * (n / 256).max(1)).chain([n.saturating_sub(2)]);
    for k in samples.filter(|&k| k < n) {
        let v = speeds.at(k);
        assert!(v.is_finite() && v > 0.0, "speed {k} = {v}");
        if k + 1 < n {
            let next = speeds.at(k + 1);
            assert!(next > v, "speeds {k}, {} = {v}, {next} do not increase", k + 1);
        }
    }
    let hot = def.hot_spots();
    assert!(!hot.is_empty() && hot[0] >= 1 && i64::from(*hot.last().unwrap()) <= judder_det::MAX_HOT_SPOTS);
    assert!(hot.windows(2).all(|w| w[1] == w[0] + 1));
    let (lo, hi) = def.sigma_range();
    assert!(lo.is_finite() && hi.is_finite() && lo < 0.0 && hi > 0.0, "σ range [{lo}, {hi}]");
    def.params().validate().expect("an accepted sweep has valid parameters");
    match def.rates() {
        RatesSpec::Fixed { alpha, beta } => {
            assert!(alpha.is_finite() && beta.is_finite() && alpha > 0.0 && beta > 0.0)
        }
        RatesSpec::Thermal { braking_time_s, refine } => {
            assert!(braking_time_s.is_finite() && braking_time_s > 0.0 && refine >= 1)
        }
    }
    assert!(!def.name().is_empty() && !def.name().contains('/'));
    assert_eq!(def.cells(), n as u64 * hot.len() as u64);

    let options =
        RunOptions { threads: 1, max_cells: DEFAULT_MAX_CELLS, ..RunOptions::in_dir(base.join("out")) };
    let sized = check_size(&def, &options);
    assert_eq!(sized.is_ok(), def.cells() <= DEFAULT_MAX_CELLS);
    let plan = Plan::single(def);
    let map = &plan.maps()[0];
    assert_eq!(map.units(), n.div_ceil(judder_sweep::plan::SPEEDS_PER_UNIT));
    assert_eq!(map.unit_speeds(map.units() - 1).end, n);
    assert_eq!(map.fingerprint().len(), 64);
});
