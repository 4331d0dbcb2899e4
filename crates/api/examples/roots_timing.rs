//! Time of one `judder roots` computation in Rust, for scripts/bench-python.sh
//! (the Python module's overhead is its time per call minus this).
//!
//!     cargo run --release -p judder-api --example roots_timing [CALLS]
//!
//! Prints the mean µs per call of `judder_api::roots` (41.39 Hz, N = 10, the
//! paper's parameters) alone and with `to_json` (what `judder.roots` does
//! before converting to Python objects), best of 5 rounds.

use std::time::Instant;

use judder_api::{ParamsInput, RootsRequest, roots};

fn main() {
    let calls: u32 = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(20_000);
    let input = ParamsInput::default();
    let request = RootsRequest::new(41.39, 10);
    let time = |json: bool| {
        (0..5)
            .map(|_| {
                let started = Instant::now();
                for _ in 0..calls {
                    let outcome = roots(&input, &request).expect("the paper's strip solves");
                    if json {
                        std::hint::black_box(outcome.to_json());
                    } else {
                        std::hint::black_box(outcome);
                    }
                }
                started.elapsed().as_secs_f64() * 1e6 / f64::from(calls)
            })
            .fold(f64::INFINITY, f64::min)
    };
    println!("rust_roots_us {:.3}", time(false));
    println!("rust_roots_json_us {:.3}", time(true));
}
