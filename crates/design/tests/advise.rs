//! `advise` on the paper's parameters (issue "Root sensitivities, design
//! advice"): the re-solved ±1 % changes match the linear predictions
//! within 20 %, and the proposals, applied as `--set` to the sweep, give
//! bands.json files where the goal is reached.

use std::path::Path;

use judder_design::{AdviseOptions, Goal, advise};
use judder_io::parse_setting;
use judder_results::{Band, BandsFile};
use judder_sweep::{Overrides, Run, RunOptions, SweepDefinition, parse_run, run_sweep};

/// The paper's parameters around the most dangerous band of the paper
/// sweep (N = 5, anti-phase, peak at 82.79 Hz), on a coarser grid.
const SWEEP: &str = r#"{"name": "advise", "speed_hz": {"from": 60.0, "to": 100.0, "step": 0.1},
    "hot_spots": {"from": 4, "to": 6}}"#;

fn definition(settings: &[String]) -> SweepDefinition {
    let overrides = Overrides {
        settings: settings.iter().map(|s| parse_setting(s).unwrap()).collect(),
        ..Overrides::default()
    };
    match parse_run(SWEEP, "test", Path::new("."), &overrides).unwrap() {
        Run::Sweep(def) => *def,
        Run::Study(_) => panic!("not a study"),
    }
}

fn sweep(def: &SweepDefinition) -> BandsFile {
    let dir = tempfile::tempdir().unwrap();
    let options = RunOptions { threads: 2, max_cells: 1_000_000, ..RunOptions::in_dir(dir.path()) };
    run_sweep(def, &options, &|_| {}).unwrap().bands
}

fn band<'a>(bands: &'a BandsFile, n: u32, branch: &str) -> &'a Band {
    bands.bands.iter().find(|b| b.hot_spots == n && b.branch == branch).unwrap()
}

#[test]
fn predictions_hold_and_the_proposals_work_when_applied() {
    let def = definition(&[]);
    let bands = sweep(&def);
    let target = 86.0;
    let options = AdviseOptions { top_bands: 1, proposals: 3, target_onset_hz: Some(target) };
    let advice = advise(&def, &bands, &options).unwrap();
    assert_eq!(advice.bands.len(), 1);
    let advised = &advice.bands[0];
    assert_eq!((advised.hot_spots, advised.branch.as_str()), (5, "anti-phase"));
    assert!((advised.peak_speed_hz - 82.79).abs() < 0.01, "{}", advised.peak_speed_hz);
    assert_eq!(advised.effects.len(), 16, "14 mechanical parameters, α and β");
    for effect in &advised.effects {
        for step in [&effect.plus_one_percent, &effect.minus_one_percent] {
            let actual = step.actual_growth_change_per_s.expect("the peak is re-solved");
            assert!(!step.growth_prediction_off, "{}: {step:?}", effect.param);
            assert!(
                (step.predicted_growth_change_per_s - actual).abs() <= 0.2 * actual.abs() + 1e-6,
                "{}: {step:?}",
                effect.param
            );
            assert!(step.actual_onset_change_hz.is_some(), "{}: the onset is re-solved", effect.param);
            assert!(!step.onset_prediction_off, "{}: {step:?}", effect.param);
        }
    }
    let stable: Vec<_> = advised.proposals.iter().filter(|p| p.goal == Goal::StablePeak).collect();
    let onset: Vec<_> = advised.proposals.iter().filter(|p| p.goal != Goal::StablePeak).collect();
    assert_eq!((stable.len(), onset.len()), (3, 3));
    let mut applied = 0;
    for proposal in stable.iter().chain(&onset) {
        let (Some(value), Some(verified)) = (proposal.value, &proposal.verified) else { continue };
        assert!(verified.reached, "{proposal:?}");
        let after = sweep(&definition(&[format!("{}={value}", proposal.param)]));
        let band = band(&after, 5, "anti-phase");
        match proposal.goal {
            Goal::StablePeak => {
                // The followed peak, in the sweep of the changed parameter.
                let peak = band
                    .peaks
                    .iter()
                    .chain(band.peak.iter())
                    .min_by(|a, b| {
                        (a.speed_hz - verified.peak_speed_hz)
                            .abs()
                            .total_cmp(&(b.speed_hz - verified.peak_speed_hz).abs())
                    })
                    .unwrap();
                assert!(peak.growth_per_s < 0.0, "{}={value}: {band:?}", proposal.param);
                assert!(
                    (peak.growth_per_s - verified.peak_growth_per_s).abs() < 1e-9,
                    "{peak:?} vs {verified:?}"
                );
                assert!((peak.speed_hz - verified.peak_speed_hz).abs() < 1e-5, "{peak:?} vs {verified:?}");
            }
            Goal::OnsetAbove { target_hz } => {
                // No unstable interval of the band begins between the old
                // onset and the target.
                let old = advised.onset_hz.unwrap();
                assert!(
                    band.unstable.iter().all(|i| i.from_hz.is_none_or(|f| f > target_hz || f < old - 1.0)),
                    "{}={value}: {band:?}",
                    proposal.param
                );
            }
        }
        applied += 1;
    }
    assert!(applied >= 2, "at least β and one other parameter reach a goal: {:?}", advised.proposals);
}

#[test]
fn proposals_are_rounded_away_from_the_present_value() {
    use judder_design::advise::round_away;
    assert_eq!(round_away(0.95918, false), 0.959);
    assert_eq!(round_away(0.95918, true), 0.96);
    assert_eq!(round_away(4.1234e6, true), 4.13e6);
    assert_eq!(round_away(4.1234e6, false), 4.12e6);
    assert_eq!(round_away(9.34e-10, true), 9.34e-10);
}
