//! Result directories, as `judder plot`, `judder report` and `judder bands`
//! read them: `judder_charts::Results::load(dir)` (roots.csv, bands.json,
//! summary.json, rates.csv; thermal.csv, revolutions.csv; simulation.json,
//! waveform.csv, spectrum.csv, profile.csv, hotspots.csv), and
//! `verify_run(dir, "sweep", ["bands.json"])` + `BandsFile::read(dir)`, plus
//! `Summary::read`, `SimulationDoc::read`, `Manifest::read` and the sweep
//! definition's rates (`RatesSpec::of_definition`, the report's).
//!
//! The input is a container of files (`judder_fuzz::container`: `=== NAME
//! ===` header lines, `xN` to repeat a content), written and recorded in
//! the manifest by `judder_fuzz::results::write_dir` so that the readers
//! get past the manifest check to the parsers; a `manifest.json` in the
//! container is written over the recorded one, to fuzz the manifest itself;
//! flags in the preamble record nothing, record files under foreign runs,
//! or record a file as changed.
//!
//! Checks beyond "no panic": everything loaded is finite (no NaN or
//! infinity accepted as a value), series and tables increase strictly where
//! they must, parameters resolve, and a file recorded as changed is refused.
#![no_main]

use std::path::Path;

use judder_charts::Results;
use judder_fuzz::results::write_dir;
use judder_fuzz::{clear_dir, scratch_dir};
use judder_results::{
    BANDS_JSON, BandsFile, Manifest, RatesSpec, SWEEP_RUN, SimulationDoc, Summary, THERMAL_RUN, verify_run,
};
use libfuzzer_sys::fuzz_target;

fn finite(what: &str, values: impl IntoIterator<Item = f64>) {
    for v in values {
        assert!(v.is_finite(), "{what}: {v} accepted");
    }
}

fn increasing(what: &str, values: impl IntoIterator<Item = f64>) {
    let values: Vec<f64> = values.into_iter().collect();
    assert!(values.windows(2).all(|w| w[1] > w[0]), "{what} does not increase");
}

fn check_loaded(results: &Results) {
    if let Some(sweep) = &results.sweep {
        for s in &sweep.series {
            assert!(s.hot_spots >= 1 && s.branch.is_thermal() && !s.points.is_empty());
            increasing("series speeds", s.points.iter().map(|p| p.speed_hz));
            for p in &s.points {
                finite("roots.csv", [p.speed_hz, p.sigma, p.im, p.growth_per_s, p.frequency_hz]);
            }
        }
        sweep.params.validate().expect("loaded parameters are valid");
        if let Some(rates) = &sweep.rates {
            assert!(!rates.is_empty());
            increasing("rates.csv speeds", rates.iter().map(|r| r.speed_hz));
            finite("rates.csv", rates.iter().flat_map(|r| [r.speed_hz, r.alpha, r.beta]));
        }
        for band in &sweep.bands.bands {
            finite(
                "bands.json",
                band.peak.iter().chain(&band.peaks).flat_map(|p| [p.speed_hz, p.growth_per_s]),
            );
        }
        let _ = RatesSpec::of_definition(&sweep.summary.sweep.definition);
        let _ = (sweep.hot_spot_range(), sweep.speed_range());
    }
    if let Some(thermal) = &results.thermal {
        assert!(thermal.samples.len() >= 2);
        increasing("thermal.csv times", thermal.samples.iter().map(|r| r.t_s));
        finite(
            "thermal.csv",
            thermal
                .samples
                .iter()
                .flat_map(|r| [r.t_s, r.surface_inner_k, r.surface_outer_k, r.mean_k, r.thickness_m]),
        );
        if let Some(revolutions) = &thermal.revolutions {
            increasing("revolutions.csv entries", revolutions.iter().map(|r| r.t_entry_s));
            finite(
                "revolutions.csv",
                revolutions.iter().flat_map(|r| [r.t_entry_s, r.u_in_m, r.u_out_m, r.alpha, r.beta]),
            );
        }
    }
    if let Some(sim) = &results.sim {
        assert!(sim.waveform.len() >= 2 && sim.spectrum.len() >= 2);
        increasing("waveform.csv times", sim.waveform.iter().map(|r| r.t_s));
        finite(
            "waveform.csv",
            sim.waveform.iter().flat_map(|r| [r.t_s, r.x1_m, r.x2_m, r.x3_m, r.u_i_m, r.u_o_m]),
        );
        finite("spectrum.csv", sim.spectrum.iter().flat_map(|r| [r.frequency_hz, r.amplitude]));
        finite("profile.csv", sim.profile.iter().flat_map(|r| [r.angle_deg, r.u_i_m, r.u_o_m]));
        finite(
            "hotspots.csv",
            sim.hot_spots.iter().flat_map(|r| [r.angle_deg, r.temperature_inner_k, r.temperature_outer_k]),
        );
    }
}

fn run(dir: &Path, data: &[u8]) {
    let written = write_dir(dir, data);
    let loaded = Results::load(dir);
    if let Ok(results) = &loaded {
        check_loaded(results);
        if !written.manifest_given {
            for &(kind, name) in &written.changed {
                let read = match kind {
                    SWEEP_RUN => results.sweep.is_some(),
                    THERMAL_RUN => results.thermal.is_some(),
                    _ => results.sim.is_some(),
                };
                assert!(!read, "{name} of the {kind} run was recorded as changed, yet read");
            }
        }
    }
    // `judder bands DIR`.
    if verify_run(dir, SWEEP_RUN, &[BANDS_JSON]).is_ok()
        && let Ok(bands) = BandsFile::read(dir)
    {
        for band in &bands.bands {
            finite(
                "bands.json",
                band.peak.iter().chain(&band.peaks).flat_map(|p| [p.speed_hz, p.growth_per_s]),
            );
        }
    }
    if let Ok(summary) = Summary::read(dir) {
        let _ = summary.params.resolve();
        let _ = RatesSpec::of_definition(&summary.sweep.definition);
    }
    let _ = SimulationDoc::read(dir);
    if let Ok(manifest) = Manifest::read(dir) {
        for kind in manifest.runs.keys() {
            let _ = verify_run(dir, kind, &[]);
        }
    }
}

fuzz_target!(|data: &[u8]| {
    let dir = scratch_dir("results_dir");
    clear_dir(dir);
    run(dir, data);
});
