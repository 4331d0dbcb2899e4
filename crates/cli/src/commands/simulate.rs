//! `judder simulate`: time-domain simulation at one speed (Section 3.4,
//! Figs. 7–10), compared with the linear analysis.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use judder_api::{SimOutcome, SimPrepared, SimRequest};
use judder_results::format::engineering;
use judder_results::{
    HOTSPOTS_CSV, HotSpotRow, PROFILE_CSV, ProfileRow, RunWriter, SIMULATION_JSON, SIMULATION_RUN,
    SPECTRUM_CSV, SpectrumRow, WAVEFORM_CSV, WaveformRow,
};
use judder_sim::{DEFAULT_DTV_M, DEFAULT_DURATION_S, DEFAULT_INITIAL_X1_M};

use super::{ParamsArg, print_json};
use crate::failure::Failure;
use crate::output::{out, outln};
use crate::table::Table;

/// Integrate the delay equations in time at one speed and compare with the
/// linear analysis (Section 3.4, Figs. 7–10).
///
/// Runge–Kutta–Gill at a fixed step h = T/M (T = 1/f one revolution, M steps
/// per revolution), starting from a knock on the inner caliper x1(0) and zero
/// expansion history. Reads off the growth rate of x1 (fit of ln|x1| at its
/// extrema over the second half of the run), its spectral peak (Hann window
/// over the last 1 s, or the whole run if shorter), the number of hot spots
/// (maxima of u_i over the last revolution) and the phase of u_o against u_i,
/// next to the rightmost characteristic root over N = 1..hot-spots-max.
///
/// The model is linear: it fixes the shape of the expansion pattern, not its
/// size. The hot-spot map therefore scales the pattern to a disc thickness
/// variation (peak-to-peak of u_i + u_o) of --dtv-um and adds the implied
/// rise δT = u/(a·H/2) to the face temperature of the Section 2 thermal model
/// as the faces leave the pads at the end of the run.
///
/// With --out DIR, writes (atomically):
///   waveform.csv    t_s,x1_m,x2_m,x3_m,u_i_m,u_o_m (at most ~50 000 rows)
///   spectrum.csv    frequency_hz,amplitude (amplitude of x1 in m)
///   profile.csv     angle_deg,u_i_m,u_o_m (the last revolution)
///   hotspots.csv    angle_deg,temperature_inner_k,temperature_outer_k
///   simulation.json the --json output
#[derive(Debug, clap::Args)]
#[command(verbatim_doc_comment)]
pub struct Args {
    /// Rotation speed of the disc f, Hz (revolutions per second).
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    speed_hz: f64,
    /// Simulated time, s.
    #[arg(long, value_name = "S", default_value_t = DEFAULT_DURATION_S, allow_negative_numbers = true)]
    duration: f64,
    /// Steps per revolution M (step h = T/M); at least 20 steps per period of
    /// the highest undamped natural mode. Default: 40 steps per period of that
    /// mode (2219 at 41.39 Hz for the paper's parameters).
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    steps_per_rev: Option<i64>,
    /// Expansion rate α of Eq. (9), dimensionless (the paper uses 1). Default 1
    /// (also `--set rates.alpha=X`).
    #[arg(long, value_name = "X", allow_negative_numbers = true)]
    alpha: Option<f64>,
    /// Shrinkage rate β of Eq. (9), dimensionless (the paper uses 1). Default 1 (also
    /// `--set rates.beta=Y`).
    #[arg(long, value_name = "Y", allow_negative_numbers = true)]
    beta: Option<f64>,
    /// Initial displacement of the inner caliper block x1(0), m (everything
    /// else starts at 0, with zero expansion history).
    #[arg(long, value_name = "M", default_value_t = DEFAULT_INITIAL_X1_M, allow_negative_numbers = true)]
    initial_x1: f64,
    /// Largest hot-spot number N of the linear comparison (strips 1..=N).
    #[arg(long, value_name = "N", default_value_t = 30, allow_negative_numbers = true)]
    hot_spots_max: i64,
    /// Disc thickness variation the expansion pattern is scaled to for the
    /// hot-spot map, µm peak-to-peak.
    #[arg(long, value_name = "U", default_value_t = DEFAULT_DTV_M * 1e6, allow_negative_numbers = true)]
    dtv_um: f64,
    #[command(flatten)]
    params: ParamsArg,
    /// Write waveform.csv, spectrum.csv, profile.csv, hotspots.csv and
    /// simulation.json into DIR (created if missing).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Print JSON: {"speed_hz", "duration_s", "steps_per_rev", "growth_per_s",
    /// "peak_frequency_hz", "hot_spots", "u_phase_deg", "linear":
    /// {"growth_per_s", "frequency_hz", "hot_spots", …}, "max_surface_temp_k",
    /// "hot_spot_map": {…}, …}.
    #[arg(long)]
    json: bool,
}

pub fn run(args: &Args) -> Result<(), Failure> {
    let request = SimRequest {
        speed_hz: args.speed_hz,
        duration_s: args.duration,
        steps_per_rev: args.steps_per_rev,
        alpha: args.alpha,
        beta: args.beta,
        initial_x1_m: args.initial_x1,
        hot_spots_max: args.hot_spots_max,
        dtv_um: args.dtv_um,
    };
    let prepared = judder_api::prepare_simulation(&args.params.input(), &request)?;
    if let Some(dir) = &args.out {
        super::create_output_dir(dir)?;
    }
    let outcome = simulate(&prepared)?;
    if let Some(dir) = &args.out {
        write_files(dir, &outcome)?;
    }
    if args.json {
        return print_json(&outcome.json);
    }
    print_summary(&outcome, args.out.as_deref())?;
    Ok(())
}

/// Runs the simulation with a progress bar on a terminal.
fn simulate(prepared: &SimPrepared) -> Result<SimOutcome, Failure> {
    let plan = &prepared.plan;
    let bar = ProgressBar::new(plan.steps as u64);
    if std::io::stderr().is_terminal() {
        bar.set_style(
            ProgressStyle::with_template("{spinner} simulating {msg} [{bar:40}] {percent:>3}%  ETA {eta}")
                .expect("valid template")
                .progress_chars("=> "),
        );
        bar.set_message(format!("{:.3} s at {} Hz", plan.duration_s, plan.speed_hz));
    } else {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    let outcome = prepared.run(|p| bar.set_position(p.steps_done as u64))?;
    bar.finish_and_clear();
    Ok(outcome)
}

fn write_files(dir: &Path, outcome: &SimOutcome) -> Result<(), Failure> {
    let _lock = super::lock(dir, "judder simulate")?;
    let runtime = |e: judder_results::ResultsError| Failure::Runtime(e.into());
    let mut writer = RunWriter::begin(dir, SIMULATION_RUN).map_err(runtime)?;
    let run = &outcome.run;
    let waveform: Vec<WaveformRow> = run
        .waveform
        .iter()
        .map(|s| WaveformRow {
            t_s: s.time_s,
            x1_m: s.x[0],
            x2_m: s.x[1],
            x3_m: s.x[2],
            u_i_m: s.u_i,
            u_o_m: s.u_o,
        })
        .collect();
    writer.csv(WAVEFORM_CSV, &waveform).map_err(runtime)?;
    let spectrum = &outcome.analysis.spectrum;
    let rows: Vec<SpectrumRow> = spectrum
        .amplitude
        .iter()
        .enumerate()
        .map(|(k, &amplitude)| SpectrumRow { frequency_hz: spectrum.frequency_hz(k), amplitude })
        .collect();
    writer.csv(SPECTRUM_CSV, &rows).map_err(runtime)?;
    let revolution = &run.last_revolution;
    let profile: Vec<ProfileRow> = (0..revolution.u_i.len())
        .map(|j| ProfileRow {
            angle_deg: revolution.angle_deg(j),
            u_i_m: revolution.u_i[j],
            u_o_m: revolution.u_o[j],
        })
        .collect();
    writer.csv(PROFILE_CSV, &profile).map_err(runtime)?;
    let map = &outcome.map;
    let hot_spots: Vec<HotSpotRow> = (0..map.angle_deg.len())
        .map(|j| HotSpotRow {
            angle_deg: map.angle_deg[j],
            temperature_inner_k: map.inner_k[j],
            temperature_outer_k: map.outer_k[j],
        })
        .collect();
    writer.csv(HOTSPOTS_CSV, &hot_spots).map_err(runtime)?;
    writer.json(SIMULATION_JSON, &outcome.json).map_err(runtime)?;
    let json = &outcome.json;
    writer
        .finish(&format!("{} Hz, {} s, M = {}", json.speed_hz, json.duration_s, json.steps_per_rev))
        .map_err(runtime)
}

fn print_summary(outcome: &SimOutcome, out: Option<&Path>) -> Result<(), Failure> {
    let j = &outcome.json;
    let l = &j.linear;
    outln!(
        "Simulation at {} Hz for {} s: M = {} steps per revolution (h = {} s, {} steps, {:.1} per \
         period of the highest mode), alpha = {}, beta = {}, x1(0) = {} m",
        j.speed_hz,
        engineering(j.duration_s, 6),
        j.steps_per_rev,
        engineering(j.step_s, 4),
        j.steps,
        j.steps_per_mode_period,
        engineering(j.alpha, 12),
        engineering(j.beta, 12),
        engineering(j.initial_x1_m, 6)
    )?;
    let phase = |p: Option<f64>| p.map_or("n/a".into(), |p| format!("{p:.2}°"));
    let mut table = Table::new(&[
        "",
        "simulation",
        &format!("linear (rightmost root, N = {}..{})", l.hot_spot_range[0], l.hot_spot_range[1]),
        "difference",
    ]);
    table.row(vec![
        "growth rate 1/s".into(),
        format!("{:.6}", j.growth_per_s),
        format!("{:.6}", l.growth_per_s),
        format!("{:+.2e} relative", j.agreement.growth_relative_difference),
    ]);
    table.row(vec![
        "frequency Hz".into(),
        format!("{:.4}", j.peak_frequency_hz),
        format!("{:.4}", l.frequency_hz),
        format!("{:+.4} Hz", j.agreement.frequency_difference_hz),
    ]);
    table.row(vec![
        "hot spots".into(),
        format!("{} inner, {} outer", j.hot_spots, j.hot_spots_outer),
        l.hot_spots.to_string(),
        String::new(),
    ]);
    table.row(vec![
        "phase u_o vs u_i".into(),
        phase(j.u_phase_deg),
        format!("{:.2}° ({} root)", l.u_phase_deg, l.branch),
        String::new(),
    ]);
    out!("{}", table.render())?;
    outln!(
        "growth fit over {:.2}–{:.2} s ({} extrema); spectrum over {:.2}–{:.2} s; linear roots {}",
        j.growth_fit.start_s,
        j.growth_fit.end_s,
        j.growth_fit.extrema,
        j.spectrum.start_s,
        j.spectrum.end_s,
        if l.certified { "certified" } else { "NOT all certified" }
    )?;
    let m = &j.hot_spot_map;
    outln!(
        "Hot-spot map (Fig. 10): the linear model fixes only the shape of u, not its size; scaled to a \
         thickness variation of {} µm (faces {:.1} / {:.1} µm peak-to-peak) on the Section 2 face \
         temperature at pad exit ({:.1} K / {:.1} K at {:.3} s): max {:.1} K inner, {:.1} K outer",
        m.dtv_um,
        m.face_expansion_pp_inner_um,
        m.face_expansion_pp_outer_um,
        m.face_temperature_inner_k,
        m.face_temperature_outer_k,
        m.pad_exit_s,
        m.max_inner_k,
        m.max_outer_k
    )?;
    if let Some(dir) = out {
        outln!(
            "wrote {}/{{waveform.csv,spectrum.csv,profile.csv,hotspots.csv,simulation.json}}",
            dir.display()
        )?;
    }
    Ok(())
}
