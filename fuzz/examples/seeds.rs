//! Writes the seed inputs of every fuzz target from real files, into
//! `OUT/<target>/` (then `cargo fuzz cmin` folds them into the corpora):
//!
//! ```sh
//! J=target/release/judder
//! $J sweep sweeps/resonance-zoom.json --out /tmp/x
//! $J sweep THERMAL_RATES_SWEEP --out /tmp/w      # a small sweep with "rates": {"mode": "thermal"}
//! $J thermal --omega 251 --out /tmp/y
//! $J simulate --speed-hz 41.39 --duration 1 --out /tmp/z
//! $J params --json > /tmp/params.json
//! cd fuzz && cargo run --example seeds -- /tmp/seeds /tmp/x /tmp/w /tmp/y /tmp/z /tmp/params.json
//! ```
//!
//! Result files are cut to their first rows (a corpus stays small) and
//! recorded in a manifest of their own; checkpoints are computed for the
//! checkpoint target's plans.

use std::path::{Path, PathBuf};

use judder_fuzz::{CHECKPOINT_PLANS, MANIFEST_DIR_FILES, RESULT_FILES, STRUCTURED, container};
use judder_model::ParamKey;
use judder_results::{FileEntry, MANIFEST_JSON, finish_run};
use judder_sweep::{Plan, Store, UnitId, parse_sweep};

/// Rows kept of each CSV file (after the header).
const ROWS: usize = 24;

fn write(out: &Path, target: &str, name: &str, bytes: &[u8]) {
    let dir = out.join(target);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join(name), bytes).unwrap();
}

/// `bytes` cut to the header and the first `ROWS` rows when it is a CSV file.
fn cut(name: &str, bytes: Vec<u8>) -> Vec<u8> {
    if !name.ends_with(".csv") {
        return bytes;
    }
    let mut lines = 0;
    let end = bytes.iter().position(|&b| {
        lines += usize::from(b == b'\n');
        lines > ROWS
    });
    end.map_or(bytes.clone(), |e| bytes[..=e].to_vec())
}

/// The result files of `dirs`, cut, as (name, bytes).
fn results(dirs: &[&Path]) -> Vec<(&'static str, Vec<u8>)> {
    let mut files = Vec::new();
    for dir in dirs {
        for &(name, owner) in RESULT_FILES {
            if owner.is_some()
                && let Ok(bytes) = std::fs::read(dir.join(name))
            {
                files.push((name, cut(name, bytes)));
            }
        }
    }
    files
}

/// The manifest recording `files` as the runs that own them wrote them.
fn manifest_of(files: &[(&str, Vec<u8>)]) -> Vec<u8> {
    let tmp = std::env::temp_dir().join(format!("judder-seeds-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let _ = std::fs::remove_file(tmp.join(MANIFEST_JSON));
    for kind in ["sweep", "thermal", "simulation"] {
        let entries: Vec<FileEntry> = files
            .iter()
            .filter(|(name, _)| RESULT_FILES.iter().any(|&(n, o)| n == *name && o == Some(kind)))
            .map(|(name, bytes)| FileEntry::of_bytes(name, bytes))
            .collect();
        if !entries.is_empty() {
            finish_run(&tmp, kind, "seed", entries).unwrap();
        }
    }
    let bytes = std::fs::read(tmp.join(MANIFEST_JSON)).unwrap();
    std::fs::remove_dir_all(&tmp).unwrap();
    bytes
}

fn pack(files: &[(&str, Vec<u8>)]) -> Vec<u8> {
    let refs: Vec<(&str, &[u8])> = files.iter().map(|(n, b)| (*n, &b[..])).collect();
    container::encode(&refs)
}

fn main() {
    let args: Vec<PathBuf> = std::env::args_os().skip(1).map(PathBuf::from).collect();
    let [out, sweep, thermal_sweep, thermal, sim, params] = &args[..] else {
        eprintln!("usage: seeds OUT SWEEP_DIR THERMAL_RATES_SWEEP_DIR THERMAL_DIR SIM_DIR PARAMS_JSON");
        std::process::exit(2);
    };
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");

    // sweep_file: the shipped sweeps, the checkpoint plans, generated ones.
    for entry in std::fs::read_dir(repo.join("sweeps")).unwrap().flatten() {
        let name = entry.file_name().into_string().unwrap();
        write(out, "sweep_file", &name, &std::fs::read(entry.path()).unwrap());
    }
    for (i, plan) in CHECKPOINT_PLANS.iter().enumerate() {
        write(out, "sweep_file", &format!("plan-{i}.json"), plan.as_bytes());
    }
    write(
        out,
        "sweep_file",
        "params-file.json",
        br#"{"name": "p", "params_file": "p.json", "speed_hz": {"values": [40]}, "hot_spots": {"from": 1, "to": 1}}"#,
    );
    for (i, tail) in [&b""[..], b"\x01\x02\x03\x04", b"\xff\xfe\xfd\xfc\xfb\xfa"].iter().enumerate() {
        write(out, "sweep_file", &format!("structured-{i}"), &[&[STRUCTURED][..], tail].concat());
    }

    // params_file: `judder params --json`, partial documents, generated ones.
    write(out, "params_file", "params.json", &std::fs::read(params).unwrap());
    write(out, "params_file", "empty.json", b"{}");
    write(
        out,
        "params_file",
        "partial.json",
        br#"{"mechanical": {"ki": 5e6, "co": 60}, "thermal": {"F": 3000, "n_elements": 101, "kappa": 6.3e-6}}"#,
    );
    for (i, tail) in [&b""[..], b"\x07\x00\x11", b"\xfe\x01\x80\x40\x20"].iter().enumerate() {
        write(out, "params_file", &format!("structured-{i}"), &[&[STRUCTURED][..], tail].concat());
    }

    // setting: one KEY=VALUE per parameter, at its paper value.
    for &key in ParamKey::ALL {
        let info = key.info();
        write(out, "setting", info.key, format!("{}={:?}", info.key, info.paper).as_bytes());
    }
    for (i, tail) in [&b""[..], b"\x05\x09", b"\x1f\x80\x03\x03"].iter().enumerate() {
        write(out, "setting", &format!("structured-{i}"), &[&[STRUCTURED][..], tail].concat());
    }

    // results_dir: each run alone, all together, with a matching manifest.
    let runs: [(&str, Vec<&Path>); 5] = [
        ("sweep", vec![sweep.as_path()]),
        ("sweep-thermal-rates", vec![thermal_sweep.as_path()]),
        ("thermal", vec![thermal.as_path()]),
        ("simulation", vec![sim.as_path()]),
        ("all", vec![thermal_sweep.as_path(), thermal.as_path(), sim.as_path()]),
    ];
    for (name, dirs) in &runs {
        let files = results(dirs);
        write(out, "results_dir", &format!("{name}.txt"), &pack(&files));
        let mut with_manifest = files.clone();
        with_manifest.push((MANIFEST_JSON, manifest_of(&files)));
        write(out, "results_dir", &format!("{name}-manifest.txt"), &pack(&with_manifest));
        // report: the same directories, charts as SVG and as PNG (flag 8).
        write(out, "report", &format!("{name}-svg.txt"), &pack(&files));
        write(out, "report", &format!("{name}-png.txt"), &[&b"\x08\n"[..], &pack(&files)].concat());
        // The seed is a directory the readers accept.
        let tmp = std::env::temp_dir().join(format!("judder-seeds-results-{}", std::process::id()));
        std::fs::create_dir_all(&tmp).unwrap();
        for (file, bytes) in &with_manifest {
            std::fs::write(tmp.join(file), bytes).unwrap();
        }
        if let Err(e) = judder_charts::Results::load(&tmp) {
            panic!("seed {name}: {e}");
        }
        std::fs::remove_dir_all(&tmp).unwrap();
    }

    // manifest: the real ones, and one matching the target's directory.
    for (name, dir) in [("sweep", sweep), ("thermal", thermal), ("simulation", sim)] {
        write(out, "manifest", &format!("{name}.json"), &std::fs::read(dir.join(MANIFEST_JSON)).unwrap());
    }
    let files: Vec<(&str, Vec<u8>)> = MANIFEST_DIR_FILES.iter().map(|(n, b)| (*n, b.to_vec())).collect();
    write(out, "manifest", "matching.json", &manifest_of(&files));
    for (i, tail) in [&b""[..], b"\x00\x10\x20\x30\x40"].iter().enumerate() {
        write(out, "manifest", &format!("structured-{i}"), &[&[STRUCTURED][..], tail].concat());
    }

    // checkpoint: each plan's unit 0, computed, as written and as 0xFE input.
    let tmp = std::env::temp_dir().join(format!("judder-seeds-store-{}", std::process::id()));
    for (i, text) in CHECKPOINT_PLANS.iter().enumerate() {
        let plan = Plan::single(parse_sweep(text, "plan", Path::new(".")).unwrap());
        let unit = UnitId { map: 0, index: 0 };
        let result = judder_sweep::compute::compute_unit(&plan.maps()[0], unit).unwrap();
        let (rows, count) = judder_sweep::store::unit_rows(&plan, unit, &result);
        let store = Store::in_dir(&tmp);
        store.save(&plan, unit, &result, &rows, count).unwrap();
        let bytes = std::fs::read(store.checkpoint_path(0)).unwrap();
        assert!(store.load(&plan, unit).is_some(), "a saved checkpoint loads");
        write(out, "checkpoint", &format!("plan-{i}.ckpt"), &bytes);
        write(out, "checkpoint", &format!("plan-{i}-fixed-up"), &[&[0xFE][..], &bytes].concat());
        write(out, "checkpoint", &format!("structured-{i}"), &[STRUCTURED, i as u8]);
        store.remove().unwrap();
    }
    let _ = std::fs::remove_dir_all(&tmp);
    println!("seeds written to {}", out.display());
}
