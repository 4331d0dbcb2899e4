//! Helpers shared by the judder-det test binaries.
#![allow(dead_code)]

use judder_det::{CharacteristicMatrix, Region};

/// Winding number of det A around the rectangle from 4000 samples of its
/// phase per edge; None when a step of the phase is too large to unwrap
/// safely (a root very close to the boundary).
pub fn winding_number(m: &CharacteristicMatrix, region: &Region) -> Option<i64> {
    let corners = region.corners();
    let samples = 4000;
    let mut total = 0.0;
    let mut previous = m.evaluate(corners[0]).ln_det.im;
    for k in 0..4 {
        let (a, b) = (corners[k], corners[(k + 1) % 4]);
        for j in 1..=samples {
            let z = a + (b - a) * (j as f64 / samples as f64);
            let phase = m.evaluate(z).ln_det.im;
            let mut step = phase - previous;
            step -= std::f64::consts::TAU * (step / std::f64::consts::TAU).round();
            if step.abs() > 1.0 {
                return None;
            }
            total += step;
            previous = phase;
        }
    }
    Some((total / std::f64::consts::TAU).round() as i64)
}
