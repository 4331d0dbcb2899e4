//! α and β of Eq. 9 at a braking time, for one speed or many in parallel.

use std::cmp::Ordering;
use std::f64::consts::PI;

use judder_model::{ThermalParams, ThermalRates};
use rayon::prelude::*;

use crate::solver::{Observer, Problem};
use crate::{Revolution, Sample, ThermalError, ThermalRun};

/// α and β of the last complete revolution that ends at or before
/// `braking_time_s` (s), at angular speed `omega_rad_s` (rad/s), with the
/// default step times `refine` (K ≥ 1; [`ThermalRun::DEFAULT_REFINE`] is
/// the default) and symmetric heating. Runs only up to the end of that
/// revolution and keeps no per-step series. The same numbers as
/// [`crate::simulate`]'s last revolution for the same run.
pub fn rates_at(
    params: &ThermalParams,
    omega_rad_s: f64,
    braking_time_s: f64,
    refine: u32,
) -> Result<ThermalRates, ThermalError> {
    let run = ThermalRun::new(omega_rad_s, braking_time_s).with_refine(refine);
    let problem = Problem::new(params, &run)?;
    let plan = problem.plan;
    let complete = plan.complete_revolutions();
    if complete == 0 {
        return Err(ThermalError::NoCompleteRevolution {
            duration_s: braking_time_s,
            period_s: plan.period_s,
        });
    }
    let mut last = LastRevolution(None);
    problem.solve(complete * plan.steps_per_rev, &mut last)?;
    let revolution = last.0.expect("a complete revolution was run");
    Ok(revolution.rates())
}

/// [`rates_at`] for every rotation speed in `speeds_hz` (Hz, ω = 2πf), in
/// input order. Each distinct speed is computed once; the distinct speeds
/// are spread over rayon's thread pool and gathered by index, so the result
/// is the same for any number of threads. An invalid speed or a failed run
/// is reported for the first offending speed in input order.
pub fn rates_for_speeds(
    params: &ThermalParams,
    speeds_hz: &[f64],
    braking_time_s: f64,
    refine: u32,
) -> Result<Vec<ThermalRates>, ThermalError> {
    params.validate()?;
    if let Some(&bad) = speeds_hz.iter().find(|f| !(f.is_finite() && **f > 0.0)) {
        return Err(ThermalError::Speed(bad));
    }
    let mut distinct = speeds_hz.to_vec();
    distinct.sort_by(f64::total_cmp);
    distinct.dedup();
    let results: Vec<Result<ThermalRates, ThermalError>> = distinct
        .par_iter()
        .with_max_len(1)
        .map(|&f| rates_at(params, 2.0 * PI * f, braking_time_s, refine))
        .collect();
    speeds_hz
        .iter()
        .map(|f| {
            let k = distinct
                .binary_search_by(|probe| probe.partial_cmp(f).unwrap_or(Ordering::Less))
                .expect("every speed is among the distinct speeds");
            results[k].clone()
        })
        .collect()
}

/// Keeps only the last complete revolution.
struct LastRevolution(Option<Revolution>);

impl Observer for LastRevolution {
    fn next_sample(&self) -> u64 {
        u64::MAX
    }

    fn sample(&mut self, _: Sample) {}

    fn revolution(&mut self, revolution: Revolution) {
        self.0 = Some(revolution);
    }
}
