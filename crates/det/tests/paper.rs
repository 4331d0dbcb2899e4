//! Reference values from the paper (docs/model.md §8) and from an independent
//! NumPy implementation (dense LU of A(s), Gauss–Legendre contour moments,
//! Newton polishing) for cases the paper does not give.

mod common;

use common::winding_number;
use judder_det::{Branch, CharacteristicMatrix, DEFAULT_SIGMA_RANGE, RootOptions, solve_strip};
use judder_model::{MechanicalParams, ThermalRates};
use num_complex::Complex64;

fn matrix(params: &MechanicalParams, speed_hz: f64) -> CharacteristicMatrix {
    CharacteristicMatrix::new(params, speed_hz, ThermalRates::UNIT).unwrap()
}

/// Phase difference modulo 360°, in [0, 180].
fn phase_gap(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(360.0);
    d.min(360.0 - d)
}

/// Fig. 6 and Table 4: at 41.39 Hz the n = 10 root is anti-phase, judder at
/// 413.9 Hz (414.14 Hz exactly; the paper reads a 1 Hz-resolution spectrum),
/// with the complex mode of Table 4.
#[test]
fn table_4_complex_mode_at_41_39_hz() {
    let m = matrix(&MechanicalParams::paper(), 41.39);
    let strip = solve_strip(&m, 10, DEFAULT_SIGMA_RANGE, &[], &RootOptions::default()).unwrap();
    assert!(strip.certified());
    // Two thermal roots and the damped 400 Hz mode (NumPy reference: 3).
    assert_eq!(strip.count, Some(3));
    assert_eq!(strip.roots.len(), 3);
    let top = strip.rightmost().unwrap();
    assert_eq!(top.branch, Branch::AntiPhase);
    assert!(top.growth_per_s > 0.0);
    assert!((top.frequency_hz - 414.0).abs() < 0.5, "{}", top.frequency_hz);
    let mode = top.mode;
    // Table 4: amplitude ratio, phase (degrees).
    let table = [
        (mode.x2(), 0.8520, 0.65),
        (mode.x3(), 0.06629, -177.0),
        (mode.u_i(), 0.1336, -223.8),
        (mode.u_o(), 0.1151, -43.1),
    ];
    for (got, amplitude, phase) in table {
        assert!((got.amplitude - amplitude).abs() < 0.0015, "{got:?} vs {amplitude}");
        // x3's phase is printed to the degree in Table 4.
        let tolerance = if phase == -177.0 { 0.5 + 0.5 } else { 0.5 };
        assert!(phase_gap(got.phase_deg, phase) < tolerance, "{got:?} vs {phase}°");
    }
    assert_eq!(mode.x1().amplitude, 1.0);
    assert_eq!(mode.x1().phase_deg, 0.0);
}

/// Every strip at three speeds holds exactly one in-phase and one anti-phase
/// root, certified, and reports all the roots it counted.
#[test]
fn every_strip_has_one_root_of_each_thermal_branch() {
    let options = RootOptions::default();
    for speed in [20.0, 41.39, 80.0] {
        let m = matrix(&MechanicalParams::paper(), speed);
        for n in 1..=30 {
            let strip = solve_strip(&m, n, DEFAULT_SIGMA_RANGE, &[], &options).unwrap();
            assert!(strip.certified(), "{speed} Hz, N = {n}");
            // The count against an independent winding number of arg det A.
            let winding = winding_number(&m, &strip.region).expect("no root near the strip's edges");
            assert_eq!(strip.count, Some(winding as usize), "{speed} Hz, N = {n}");
            assert_eq!(strip.roots.len(), winding as usize, "{speed} Hz, N = {n}");
            let count = |b| strip.roots.iter().filter(|r| r.branch == b).count();
            assert_eq!(count(Branch::InPhase), 1, "{speed} Hz, N = {n}: {:?}", strip.roots);
            assert_eq!(count(Branch::AntiPhase), 1, "{speed} Hz, N = {n}: {:?}", strip.roots);
            for r in &strip.roots {
                assert!(r.s.im >= n as f64 - 0.5 && r.s.im < n as f64 + 0.5);
                assert!(r.mode.residual < 1e-10, "{r:?}");
            }
        }
    }
}

/// Weaker thermal coupling (v/10, v/100) brings the two thermal roots of a
/// strip within 1e-4 and 1e-5 of each other at low speed; both must be found.
/// References: NumPy implementation (see module docs).
#[test]
fn thermal_pair_closer_than_1e_4() {
    let cases = [
        (
            9.34e-11,
            [
                Complex64::new(9.019380340366693e-05, 1.000000044665315),
                Complex64::new(1.2044261413910494e-05, 1.000000095021157),
            ],
        ),
        (
            9.34e-12,
            [
                Complex64::new(9.021680419741542e-06, 1.000000004468802),
                Complex64::new(1.2044670532745315e-06, 1.0000000095026484),
            ],
        ),
    ];
    for (v, reference) in cases {
        let mut params = MechanicalParams::paper();
        params.v = v;
        let m = matrix(&params, 10.0);
        let strip = solve_strip(&m, 1, DEFAULT_SIGMA_RANGE, &[], &RootOptions::default()).unwrap();
        assert!(strip.certified(), "v = {v}");
        assert_eq!(strip.count, Some(2));
        assert_eq!(strip.roots.len(), 2);
        let gap = (strip.roots[0].s - strip.roots[1].s).norm();
        assert!(gap < 1e-4, "gap {gap}");
        for (got, want) in strip.roots.iter().zip(reference) {
            assert!((got.s - want).norm() < 1e-10 * (1.0 + want.norm()), "v = {v}: {} vs {want}", got.s);
        }
        assert_eq!(strip.roots[0].branch, Branch::InPhase);
        assert_eq!(strip.roots[1].branch, Branch::AntiPhase);
    }
}

/// Known mechanical root: the 400 Hz mode, damped, sits in strip 10 at 41.39 Hz.
#[test]
fn mechanical_root_of_the_400_hz_mode() {
    let m = matrix(&MechanicalParams::paper(), 41.39);
    let strip = solve_strip(&m, 10, DEFAULT_SIGMA_RANGE, &[], &RootOptions::default()).unwrap();
    let mech = strip.branch(Branch::Mechanical).expect("a mechanical root");
    // NumPy reference −0.30903012203955005 + 9.656467928982327i.
    let want = Complex64::new(-0.30903012203955005, 9.656467928982327);
    assert!((mech.s - want).norm() < 1e-10);
    assert!((mech.frequency_hz - 399.68).abs() < 0.01);
}

/// Hints from continuation are used and change nothing.
#[test]
fn hints_give_the_same_roots() {
    let m = matrix(&MechanicalParams::paper(), 41.39);
    let options = RootOptions::default();
    let cold = solve_strip(&m, 10, DEFAULT_SIGMA_RANGE, &[], &options).unwrap();
    let hints: Vec<Complex64> = cold.roots.iter().map(|r| r.s + Complex64::new(1e-6, -1e-6)).collect();
    let warm = solve_strip(&m, 10, DEFAULT_SIGMA_RANGE, &hints, &options).unwrap();
    assert!(warm.certified());
    for (a, b) in cold.roots.iter().zip(&warm.roots) {
        assert!((a.s - b.s).norm() < 1e-12);
        assert_eq!(a.branch, b.branch);
    }
}
