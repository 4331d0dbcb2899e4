//! Helpers shared by the CLI test binaries (each uses a subset).
#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

/// Runs the `judder` binary with `args`.
pub fn judder(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_judder")).args(args).output().unwrap()
}

/// Runs `judder`, asserts success and returns stdout.
pub fn ok(args: &[&str]) -> String {
    let out = judder(args);
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Runs `judder`, asserts success and parses stdout as JSON.
pub fn json(args: &[&str]) -> serde_json::Value {
    serde_json::from_str(&ok(args)).unwrap()
}

/// A number of a JSON value: a field name, or a JSON pointer ("/a/b").
pub fn number(v: &serde_json::Value, key: &str) -> f64 {
    let field = if key.starts_with('/') { v.pointer(key) } else { v.get(key) };
    field.and_then(serde_json::Value::as_f64).unwrap_or_else(|| panic!("{key} is not a number: {v}"))
}

/// Asserts exit code 2, one line on stderr containing `needle`, no panic and
/// nothing on stdout.
pub fn assert_input_error(args: &[&str], needle: &str) {
    let out = judder(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
    assert!(stderr.contains(needle), "{args:?}: {stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "one line: {stderr}");
    assert!(!stderr.contains("panicked"));
    assert!(out.stdout.is_empty(), "{args:?}");
}

/// Writes `text` to `dir/name`; returns the path as a string.
pub fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_owned()
}

/// Reads `dir/name`, naming it on failure.
pub fn read(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Finished checkpoints in `dir/.partial` (not their temporary files).
pub fn checkpoints(dir: &Path) -> usize {
    std::fs::read_dir(dir.join(".partial"))
        .map(|entries| {
            entries
                .filter_map(Result::ok)
                .filter(|e| {
                    let name = e.file_name().to_string_lossy().into_owned();
                    name.starts_with("unit-") && name.ends_with(".ckpt")
                })
                .count()
        })
        .unwrap_or(0)
}
