//! Property tests: the analytic derivative against finite differences, the
//! argument-principle count against the roots found, asymmetric pads.

use judder_det::{CharacteristicMatrix, Region, RootOptions, find_roots};
use judder_model::{MechanicalParams, ThermalRates};
use num_complex::Complex64;
use proptest::prelude::*;

/// Paper parameters with the inner and outer pad contacts varied
/// independently (asymmetric pads) and α, β off 1.
fn params() -> impl Strategy<Value = (MechanicalParams, ThermalRates)> {
    (0.3f64..3.0, 0.3f64..3.0, 0.3f64..3.0, 0.3f64..3.0, -2e-5f64..2e-5, -2e-5f64..0.0).prop_map(
        |(fki, fko, fci, fco, da, db)| {
            let mut p = MechanicalParams::paper();
            p.ki *= fki;
            p.ko *= fko;
            p.ci *= fci;
            p.co *= fco;
            (p, ThermalRates { alpha: 1.0 + da.abs(), beta: 1.0 + db })
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// (det A)'/det A from the closed form equals the central difference of
    /// ln det A, and the LU trace tr(A⁻¹ dA/ds) of faer.
    #[test]
    fn log_derivative_matches_finite_differences(
        (p, rates) in params(),
        speed in 10.0f64..100.0,
        sigma in -0.5f64..0.5,
        im in 0.6f64..30.0,
    ) {
        let m = CharacteristicMatrix::new(&p, speed, rates).unwrap();
        let s = Complex64::new(sigma, im);
        let analytic = m.log_derivative(s);
        let h = 1e-6;
        let fd_re = (m.evaluate(s + h).ln_det - m.evaluate(s - h).ln_det) / (2.0 * h);
        // ln det is multivalued in its phase: unwrap the imaginary part.
        let tau = std::f64::consts::TAU;
        let unwrap = |x: f64| x - tau * (x * 2.0 * h / tau).round() / (2.0 * h);
        let fd = Complex64::new(fd_re.re, unwrap(fd_re.im));
        prop_assert!((fd - analytic).norm() <= 1e-4 * analytic.norm().max(1.0),
            "s = {s}: fd {fd} vs {analytic}");
        let lu = m.log_derivative_faer(s);
        prop_assert!((lu - analytic).norm() <= 1e-8 * analytic.norm().max(1.0));
    }

    /// On random rectangles the argument-principle count equals the number of
    /// roots found, and every root found is a root.
    #[test]
    fn count_matches_roots_on_random_rectangles(
        (p, rates) in params(),
        speed in 10.0f64..100.0,
        lo in -0.6f64..0.2,
        width in 0.05f64..0.8,
        im_lo in 0.3f64..25.0,
        height in 0.05f64..2.5,
    ) {
        let m = CharacteristicMatrix::new(&p, speed, rates).unwrap();
        let region = Region::new(lo, lo + width, im_lo, im_lo + height).unwrap();
        let set = find_roots(&m, &region, &[], &RootOptions::default());
        prop_assert!(set.certified, "{region:?}: {set:?}");
        prop_assert_eq!(set.count, set.roots.len());
        for &r in &set.roots {
            prop_assert!(region.owns(r));
            let (_, pivot_ratio) = m.null_vector(r);
            prop_assert!(pivot_ratio < 1e-9, "{r}: {pivot_ratio}");
        }
        // An independent count: the winding of arg det A along the boundary,
        // sampled densely (no log-derivative quadrature involved).
        if let Some(winding) = winding_number(&m, &region) {
            let on_closed = set.roots.len();
            prop_assert_eq!(winding, on_closed as i64, "{:?}", set.roots);
        }
    }
}

/// Winding number of det A around the rectangle from 4000 samples of its
/// phase per edge; None when a step of the phase is too large to unwrap
/// safely (a root very close to the boundary).
fn winding_number(m: &CharacteristicMatrix, region: &Region) -> Option<i64> {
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
