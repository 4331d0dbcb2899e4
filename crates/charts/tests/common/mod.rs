//! Fixtures: a small real sweep (run through judder-sweep) and small
//! thermal and simulation result files in the formats `judder thermal --out`
//! and `judder simulate --out` write.

#![allow(dead_code)]

use std::fmt::Write as _;
use std::path::Path;

use judder_sweep::{RunOptions, parse_sweep, run_sweep};

/// 101 speeds around the n = 10 peak at 41.39 Hz × n = 9..11: 303 cells.
pub const SMALL_SWEEP: &str = r#"{"name": "small", "speed_hz": {"from": 39.0, "to": 44.0, "step": 0.05}, "hot_spots": {"from": 9, "to": 11}}"#;

/// Runs `sweep` (JSON text) into `dir`.
pub fn sweep_into(dir: &Path, sweep: &str) {
    let def = parse_sweep(sweep, "test sweep", dir).unwrap();
    let options = RunOptions {
        out_dir: dir.to_owned(),
        resume: false,
        restart: false,
        threads: 1,
        max_cells: 1_000_000,
        force: false,
    };
    run_sweep(&def, &options, &|_| {}).unwrap();
}

fn write(dir: &Path, name: &str, text: &str) {
    std::fs::write(dir.join(name), text).unwrap();
}

/// thermal.csv and revolutions.csv of a 2 s run at 41.39 Hz: a rising
/// sawtooth of the face temperature, the mean and thickness following it.
pub fn thermal_into(dir: &Path) {
    let period = 1.0 / 41.39;
    let mut csv = String::from("t_s,surface_inner_k,surface_outer_k,mean_k,thickness_m\n");
    for k in 0..=2000 {
        let t = k as f64 * 1e-3;
        let phase = (t / period).fract();
        let mean = 293.0 + 120.0 * t;
        let surface = mean
            + 40.0 * t.sqrt()
            + if phase < 1.0 / 6.0 { 60.0 * phase * 6.0 } else { 60.0 * (1.0 - phase) };
        let thickness = 0.028 * (1.0 + 11e-6 * (mean - 293.0));
        writeln!(csv, "{t},{surface},{surface},{mean},{thickness}").unwrap();
    }
    write(dir, "thermal.csv", &csv);
    let mut csv = String::from("index,t_entry_s,u_in_m,u_out_m,alpha,beta\n");
    for k in 0..80 {
        let t = k as f64 * period;
        let u_in = 0.028 + 1e-7 * k as f64;
        writeln!(csv, "{k},{t},{u_in},{},{},{}", u_in * 1.0000095, 1.0000095, 0.9999972).unwrap();
    }
    write(dir, "revolutions.csv", &csv);
}

/// The five files of a 2 s simulation at 41.39 Hz with 10 hot spots: x1
/// growing at 1.69 1/s at 414 Hz, its spectrum, u_i, u_o and the face
/// temperatures over the last revolution.
pub fn sim_into(dir: &Path) {
    let (growth, f) = (1.694, 414.14);
    let mut csv = String::from("t_s,x1_m,x2_m,x3_m,u_i_m,u_o_m\n");
    for k in 0..=8000 {
        let t = k as f64 * 2.5e-4;
        let x1 = 1e-6 * (growth * t).exp() * (std::f64::consts::TAU * f * t).cos();
        writeln!(csv, "{t},{x1},{},{},{},{}", 0.85 * x1, -0.066 * x1, 0.13 * x1, -0.115 * x1).unwrap();
    }
    write(dir, "waveform.csv", &csv);
    let mut csv = String::from("frequency_hz,amplitude\n");
    for k in 0..4000 {
        let fk = k as f64 * 0.5;
        writeln!(csv, "{fk},{}", 3e-5 / (1.0 + ((fk - f) / 1.5).powi(2))).unwrap();
    }
    write(dir, "spectrum.csv", &csv);
    let mut profile = String::from("angle_deg,u_i_m,u_o_m\n");
    let mut hot = String::from("angle_deg,temperature_inner_k,temperature_outer_k\n");
    for k in 0..720 {
        let a = k as f64 * 0.5;
        let s = (10.0 * a.to_radians()).sin();
        writeln!(profile, "{a},{},{}", 4e-5 * s, -3.5e-5 * s).unwrap();
        writeln!(hot, "{a},{},{}", 836.0 + 200.0 * s, 836.0 - 180.0 * s).unwrap();
    }
    write(dir, "profile.csv", &profile);
    write(dir, "hotspots.csv", &hot);
    write(
        dir,
        "simulation.json",
        r#"{"schema_version": 1, "speed_hz": 41.39, "duration_s": 2.0, "growth_per_s": 1.694,
            "peak_frequency_hz": 414.14, "hot_spots": 10,
            "linear": {"growth_per_s": 1.694067, "frequency_hz": 414.1395, "hot_spots": 10},
            "growth_fit": {"start_s": 1.0, "end_s": 2.0}, "spectrum": {"start_s": 1.0, "end_s": 2.0}}"#,
    );
}

/// Width and height of a PNG from its IHDR chunk.
pub fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    assert_eq!(&bytes[12..16], b"IHDR");
    let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
    (be(&bytes[16..20]), be(&bytes[20..24]))
}
