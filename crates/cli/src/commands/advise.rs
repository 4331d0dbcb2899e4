//! `judder advise`: what to change to stabilise a finished sweep's most
//! dangerous bands.

use std::path::{Path, PathBuf};

use judder_design::{Advice, AdviseOptions, BandAdvice, Goal, Proposal, StepCheck, advise};
use judder_results::format::engineering;
use judder_results::{
    BANDS_JSON, BandsFile, STUDY_JSON, SUMMARY_JSON, SWEEP_RUN, StudyDoc, Summary, verify_run,
};
use judder_sweep::SweepDefinition;

use super::print_json;
use crate::failure::{Failure, InputContext};
use crate::output::{out, outln};
use crate::table::Table;

/// Which single-parameter changes help a finished sweep's most dangerous bands most.
///
/// For each of the --top most dangerous bands (as `judder bands` ranks them): the predicted change
/// of the band's peak growth rate (1/s) and of its onset speed (Hz) for +1 % and −1 % of every
/// mechanical parameter (and α, β when the sweep fixes them), from the analytic sensitivities of
/// the characteristic roots (docs/model.md "Sensitivities"), each next to the change found by
/// re-solving the band at the changed parameter. Then, for the --proposals most effective
/// parameters, the change that makes the band's peak stable (growth < 0) and, with
/// --target-onset-hz, the change that moves its onset above that speed: the linear prediction,
/// the value found by re-solving (within a factor 10 of the present value), and a proposal rounded
/// to three significant digits, verified by re-solving the band over the whole speed grid. A
/// prediction that misses the re-solved figure by more than 20 % is flagged. Apply a proposal with
/// `judder sweep FILE --set KEY=VALUE`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Results directory of `judder sweep` (a sweep, or a study with --set).
    #[arg(value_name = "DIR")]
    dir: PathBuf,
    /// Advise on this many of the most dangerous bands.
    #[arg(long, value_name = "N", default_value_t = 3)]
    top: usize,
    /// Search and verify the goal-reaching change for this many of the most effective parameters
    /// per band.
    #[arg(long, value_name = "K", default_value_t = 3)]
    proposals: usize,
    /// Also find the change that moves each band's onset above this rotation speed, Hz.
    #[arg(long, value_name = "HZ")]
    target_onset_hz: Option<f64>,
    /// Of a study: advise on set N (its index in study.csv).
    #[arg(long = "set", value_name = "N")]
    set: Option<usize>,
    #[arg(long, value_name = "N", default_value_t = 0, hide_default_value = true,
          value_parser = super::parse_threads, help = super::THREADS_HELP)]
    threads: usize,
    /// Print the advice as JSON.
    #[arg(long)]
    json: bool,
}

/// The sweep directory DIR names: DIR itself, or set N of the study in DIR.
pub fn sweep_dir(dir: &Path, set: Option<usize>) -> Result<PathBuf, Failure> {
    if !dir.join(STUDY_JSON).exists() {
        if set.is_some() {
            return Err(anyhow::anyhow!(
                "{}: --set picks a set of a study, and this is a single sweep",
                dir.display()
            ))
            .input();
        }
        return Ok(dir.to_owned());
    }
    let doc = StudyDoc::read(dir).input()?;
    let Some(index) = set else {
        return Err(anyhow::anyhow!(
            "{} is a study of {} sets: pick one with --set N (see `judder bands {}`)",
            dir.display(),
            doc.sets.len(),
            dir.display()
        ))
        .input();
    };
    let set = doc.sets.iter().find(|s| s.index == index).ok_or_else(|| {
        Failure::Input(anyhow::anyhow!(
            "{}: the study has sets 0 to {}, not {index}",
            dir.display(),
            doc.sets.len().saturating_sub(1)
        ))
    })?;
    Ok(dir.join(&set.dir))
}

pub fn run(args: &Args) -> Result<(), Failure> {
    if let Some(f) = args.target_onset_hz
        && !(f.is_finite() && f > 0.0)
    {
        return Err(anyhow::anyhow!("--target-onset-hz must be a positive speed in Hz, got {f}")).input();
    }
    let dir = sweep_dir(&args.dir, args.set)?;
    verify_run(&dir, SWEEP_RUN, &[BANDS_JSON, SUMMARY_JSON]).input()?;
    let bands = BandsFile::read(&dir).input()?;
    let summary = Summary::read(&dir).input()?;
    let def = SweepDefinition::of_summary(&summary).input()?;
    let options = AdviseOptions {
        top_bands: args.top,
        proposals: args.proposals,
        target_onset_hz: args.target_onset_hz,
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads)
        .build()
        .map_err(|e| Failure::Runtime(anyhow::anyhow!("cannot start the worker threads: {e}")))?;
    let advice = pool.install(|| advise(&def, &bands, &options)).map_err(|e| Failure::Runtime(e.into()))?;
    if args.json {
        return print_json(&advice);
    }
    print_advice(&advice)
}

fn signed(x: f64) -> String {
    let text = engineering(x, 3);
    if x > 0.0 { format!("+{text}") } else { text }
}

/// "predicted → re-solved", with a flag when they disagree by > 20 %.
fn check(predicted: Option<f64>, actual: Option<f64>, off: bool) -> String {
    match (predicted, actual) {
        (None, _) => "-".into(),
        (Some(p), None) => format!("{} → ?", signed(p)),
        (Some(p), Some(a)) => {
            format!("{} → {}{}", signed(p), signed(a), if off { " (off > 20 %)" } else { "" })
        }
    }
}

fn print_advice(advice: &Advice) -> Result<(), Failure> {
    if advice.bands.is_empty() {
        return outln!(
            "No band's growth exceeds {} 1/s: nothing to stabilise.",
            engineering(advice.threshold_growth_per_s, 4)
        );
    }
    for (i, band) in advice.bands.iter().enumerate() {
        if i > 0 {
            outln!()?;
        }
        print_band(band)?;
    }
    Ok(())
}

fn print_band(band: &BandAdvice) -> Result<(), Failure> {
    let onset =
        band.onset_hz.map_or("from below the grid".to_owned(), |f| format!("from {} Hz", engineering(f, 6)));
    outln!(
        "N = {} {}: peak growth {} 1/s at {} Hz, unstable {onset}",
        band.hot_spots,
        band.branch,
        engineering(band.peak_growth_per_s, 4),
        engineering(band.peak_speed_hz, 6)
    )?;
    if let Some(note) = &band.note {
        return outln!("  {note}");
    }
    outln!("Effect of ±1 % of each parameter, predicted → re-solved:")?;
    let mut table =
        Table::new(&["parameter", "value", "peak growth +1 % (1/s)", "−1 %", "onset +1 % (Hz)", "−1 %"]);
    let growth = |c: &StepCheck| {
        check(Some(c.predicted_growth_change_per_s), c.actual_growth_change_per_s, c.growth_prediction_off)
    };
    let onset =
        |c: &StepCheck| check(c.predicted_onset_change_hz, c.actual_onset_change_hz, c.onset_prediction_off);
    for e in &band.effects {
        table.row(vec![
            e.param.clone(),
            with_unit(e.value, &e.unit),
            growth(&e.plus_one_percent),
            growth(&e.minus_one_percent),
            onset(&e.plus_one_percent),
            onset(&e.minus_one_percent),
        ]);
    }
    out!("{}", table.render())?;
    for goal in
        [Some(Goal::StablePeak), band.proposals.iter().map(|p| p.goal).find(|g| *g != Goal::StablePeak)]
            .into_iter()
            .flatten()
    {
        let proposals: Vec<&Proposal> = band.proposals.iter().filter(|p| p.goal == goal).collect();
        if proposals.is_empty() {
            continue;
        }
        match goal {
            Goal::StablePeak => outln!("To make the peak stable (growth < 0):")?,
            Goal::OnsetAbove { target_hz } => {
                outln!("To move the onset above {} Hz:", engineering(target_hz, 6))?
            }
        }
        for p in proposals {
            outln!("  {}", describe(p))?;
        }
    }
    Ok(())
}

fn with_unit(x: f64, unit: &str) -> String {
    if unit == "-" { engineering(x, 6) } else { format!("{} {unit}", engineering(x, 6)) }
}

fn percent(value: f64, from: f64) -> String {
    format!("{:+.1} %", 100.0 * (value - from) / from)
}

fn describe(p: &Proposal) -> String {
    let Some(linear) = p.linear_value else {
        return format!("{}: no first-order effect in the helpful direction", p.param);
    };
    let linear_text = format!("linear prediction {} ({})", engineering(linear, 3), percent(linear, p.from));
    let (Some(value), Some(boundary)) = (p.value, p.boundary_value) else {
        return format!(
            "{}: {linear_text}, but re-solving finds no such value within a factor 10 of {} (or the \
             parameter's limits)",
            p.param,
            engineering(p.from, 4)
        );
    };
    let mut text = format!(
        "{}: {} → {} ({})",
        p.param,
        with_unit(p.from, &p.unit),
        with_unit(value, &p.unit),
        percent(value, p.from)
    );
    if let Some(v) = &p.verified {
        let what = match p.goal {
            Goal::StablePeak => format!(
                "peak {} 1/s at {} Hz",
                engineering(v.peak_growth_per_s, 3),
                engineering(v.peak_speed_hz, 6)
            ),
            Goal::OnsetAbove { .. } => match v.onset_hz {
                Some(o) => format!("onset {} Hz", engineering(o, 6)),
                None => format!("band gone (peak {} 1/s)", engineering(v.peak_growth_per_s, 3)),
            },
        };
        text.push_str(&format!("; re-solved: {what}{}", if v.reached { "" } else { " — NOT reached" }));
    }
    if p.linear_off {
        text.push_str(&format!(
            "; the {linear_text} is off by more than 20 %: the change needed is {}",
            percent(boundary, p.from)
        ));
    } else {
        text.push_str(&format!("; {linear_text}"));
    }
    text
}
