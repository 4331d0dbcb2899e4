//! Times `rates_for_speeds` on the paper sweep's 9001 speeds 10, 10.01, …,
//! 100 Hz (10 s braking, default refinement K = 4), the issue 4 target
//! (≤ 30 s on 2 cores). Run by `scripts/bench-thermal.sh`; the thread count
//! comes from `RAYON_NUM_THREADS`. With a path argument it also writes the
//! rates there as CSV (speed_hz,alpha,beta, shortest round-trip floats), the
//! reference `scripts/bench-thermal-rates.sh` checks a sweep's rates.csv
//! against.

use std::time::Instant;

use judder_model::ThermalParams;
use judder_thermal::{ThermalRun, rates_for_speeds};

fn main() {
    let params = ThermalParams::paper();
    let speeds: Vec<f64> = (0..=9000).map(|k| 10.0 + 0.01 * k as f64).collect();
    let threads = rayon::current_num_threads();
    let start = Instant::now();
    let rates = rates_for_speeds(&params, &speeds, 10.0, ThermalRun::DEFAULT_REFINE).expect("paper sweep");
    let elapsed = start.elapsed();
    let (alpha_min, alpha_max) =
        rates.iter().fold((f64::MAX, f64::MIN), |(lo, hi), r| (lo.min(r.alpha), hi.max(r.alpha)));
    let (beta_min, beta_max) =
        rates.iter().fold((f64::MAX, f64::MIN), |(lo, hi), r| (lo.min(r.beta), hi.max(r.beta)));
    println!(
        "rates_for_speeds: {} speeds 10..100 Hz, 10 s braking, K = {}, {} thread(s): {:.2} s wall",
        speeds.len(),
        ThermalRun::DEFAULT_REFINE,
        threads,
        elapsed.as_secs_f64()
    );
    println!(
        "alpha - 1 in [{:e}, {:e}], beta - 1 in [{:e}, {:e}]",
        alpha_min - 1.0,
        alpha_max - 1.0,
        beta_min - 1.0,
        beta_max - 1.0
    );
    let at = |f: f64| rates[((f - 10.0) / 0.01).round() as usize];
    for f in [10.0, 41.39, 100.0] {
        let r = at(f);
        println!("{f} Hz: alpha = {:.12}, beta = {:.12}", r.alpha, r.beta);
    }
    if let Some(path) = std::env::args().nth(1) {
        let mut csv = String::from("speed_hz,alpha,beta\n");
        for (f, r) in speeds.iter().zip(&rates) {
            csv.push_str(&format!("{f:?},{:?},{:?}\n", r.alpha, r.beta));
        }
        std::fs::write(&path, csv).unwrap_or_else(|e| panic!("writing {path}: {e}"));
    }
}
