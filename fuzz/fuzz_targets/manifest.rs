//! The manifest of a result directory (manifest.json): `Manifest::read`,
//! `verify_run(dir, kind, files)` for every kind and several file lists,
//! then the writer's side on top of whatever was there (`begin_run`,
//! `finish_run`). Raw bytes, or (first byte 0xFF) a generated manifest with
//! the real layout, the directory's file names and each file's true length
//! and SHA-256 among the values tried (so that verification gets past the
//! lookups to the length and hash checks).
//!
//! Checks beyond "no panic": a verified file has exactly its recorded
//! length and SHA-256; after `finish_run` records a file as it is, it
//! verifies, whatever the manifest held before.
#![no_main]

use std::path::Path;
use std::sync::OnceLock;

use judder_fuzz::{MANIFEST_DIR_FILES as FILES, json, scratch_dir, split_mode};
use judder_results::{FileEntry, MANIFEST_JSON, Manifest, begin_run, finish_run, sha256_hex, verify_run};
use libfuzzer_sys::fuzz_target;

const KINDS: &[&str] = &["sweep", "thermal", "simulation", "study", ""];

const LISTS: &[&[&str]] = &[
    &[],
    &["roots.csv"],
    &["roots.csv", "bands.json"],
    &["thermal.csv"],
    &["waveform.csv", "bands.json"],
    &["missing.csv"],
    &["sub"],
];

fn dir() -> &'static Path {
    static READY: OnceLock<()> = OnceLock::new();
    let dir = scratch_dir("manifest");
    READY.get_or_init(|| {
        for (name, bytes) in FILES {
            std::fs::write(dir.join(name), bytes).unwrap();
        }
        std::fs::create_dir_all(dir.join("sub")).unwrap();
    });
    dir
}

fn shape() -> json::Shape {
    use json::Shape;
    let mut names: Vec<&str> = FILES.iter().map(|f| f.0).collect();
    names.extend(["missing.csv", "sub", "", "../roots.csv", "./roots.csv"]);
    let mut hashes: Vec<String> = FILES.iter().map(|f| sha256_hex(f.1)).collect();
    hashes.push(hashes[0].to_uppercase());
    hashes.push(hashes[0][..63].to_owned());
    hashes.push(String::new());
    let lengths: Vec<f64> = FILES.iter().map(|f| f.1.len() as f64).chain([u64::MAX as f64, 0.0]).collect();
    let entry = Shape::object([
        ("name", Shape::strings(names)),
        ("bytes", Shape::Number(lengths)),
        ("sha256", Shape::Str(hashes)),
        ("rows", Shape::Number(vec![0.0, 1.0, 2.0, u64::MAX as f64])),
    ]);
    let run = Shape::object([
        ("program", Shape::strings(["judder 0.1.0"])),
        ("generation", Shape::strings(["g1", ""])),
        ("files", Shape::Array(Box::new(entry))),
    ]);
    let runs = Shape::Object(KINDS.iter().map(|k| (k.to_string(), run.clone())).collect());
    Shape::object([("schema_version", Shape::Number(vec![1.0, 0.0, 2.0, 4294967296.0])), ("runs", runs)])
}

fuzz_target!(|data: &[u8]| {
    let dir = dir();
    let bytes = match split_mode(data) {
        Ok(rest) => {
            static SHAPE: OnceLock<json::Shape> = OnceLock::new();
            json::generate(SHAPE.get_or_init(shape), rest).into_bytes()
        }
        Err(raw) => raw.to_vec(),
    };
    std::fs::write(dir.join(MANIFEST_JSON), &bytes).unwrap();

    let _ = Manifest::read(dir);
    for &kind in KINDS {
        for &list in LISTS {
            let Ok(entry) = verify_run(dir, kind, list) else { continue };
            for &name in list {
                let content = std::fs::read(dir.join(name)).expect("a verified file is readable");
                let recorded =
                    entry.files.iter().find(|f| f.name == name).expect("a verified file is recorded");
                assert_eq!(recorded.bytes, content.len() as u64, "{name}");
                assert_eq!(recorded.sha256, sha256_hex(&content), "{name}");
            }
        }
    }

    // A writer starting over whatever manifest is there.
    begin_run(dir, "sweep").expect("begin_run replaces any manifest");
    let manifest = Manifest::read(dir).expect("begin_run leaves a readable manifest");
    assert!(!manifest.runs.contains_key("sweep"));
    let entry = FileEntry::of_file(dir, "thermal.csv").unwrap();
    finish_run(dir, "thermal", "fuzz", vec![entry]).expect("finish_run records a run");
    verify_run(dir, "thermal", &["thermal.csv"]).expect("a just-recorded file verifies");
});
