//! What `judder plot` and `judder report` do with a result directory once
//! it reads: every chart the results allow (`judder_charts::figures`),
//! rendered, and the HTML report (`judder_charts::render_report`). The
//! input is the container of the `results_dir` target (the same seeds
//! apply), written and recorded by `judder_fuzz::results::write_dir`.
//! Charts are SVG, or PNG when bit 8 of the preamble's first byte is set
//! (slower: text goes through the raster wrapper); the sweep charts show
//! both branches, or one (bits 16, 32); speeds in Hz, rpm or km/h (bits 64,
//! 128: km/h needs the vehicle, so it may be refused as an input error).
//!
//! Checks: no panic; a chart or report that cannot be drawn is an error.
#![no_main]

use std::time::{Duration, SystemTime};

use judder_charts::{Branches, ImageFormat, PlotOptions, ReportOptions, Results, Size, render_report};
use judder_fuzz::results::write_dir;
use judder_fuzz::{clear_dir, scratch_dir};
use judder_results::SpeedUnit;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let dir = scratch_dir("report");
    clear_dir(dir);
    let written = write_dir(dir, data);
    let Ok(results) = Results::load(dir) else { return };
    let branches = match written.flags >> 4 & 3 {
        1 => Branches::AntiPhase,
        2 => Branches::InPhase,
        _ => Branches::Both,
    };
    let png = written.flags & 8 != 0;
    // A smaller size than the report's keeps PNG rendering quick.
    let size = if png { Size { width: 400, height: 300 } } else { Size::REPORT };
    let speed_unit = match written.flags >> 6 & 3 {
        1 => SpeedUnit::Rpm,
        2 => SpeedUnit::Kmh,
        _ => SpeedUnit::Hz,
    };
    let plot = PlotOptions { branches, size, formats: Vec::new(), speed_unit, ..PlotOptions::default() };
    let options = ReportOptions {
        plot,
        images: if png { ImageFormat::Png } else { ImageFormat::Svg },
        program: "judder fuzz".to_owned(),
    };
    let _ = render_report(&results, &options, SystemTime::UNIX_EPOCH + Duration::from_secs(1_700_000_000));
});
