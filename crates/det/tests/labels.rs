//! Root labels across the parameter space (issue: a stability verdict that
//! never depends on a label). Each case is checked against an independent
//! reference: a brute-force natural-parameter continuation of every root in
//! the coupling v → εv on a fixed grid of 4000 linear steps down to
//! ε = 1e-6 (secant predictor, plain Newton corrector), a root being thermal
//! when it ends within 1e-3 of a zero i·k of the uncoupled thermal factor
//! (β = 1), and the phase of u_o against u_i at ε = 1 (anti-phase: the
//! faces opposite, |∠| > 90°).

use judder_det::newton::{NewtonOptions, newton};
use judder_det::{Branch, CharacteristicMatrix, DEFAULT_SIGMA_RANGE, Region, RootOptions, solve_strip};
use judder_model::{MechanicalParams, ThermalRates};
use num_complex::Complex64;

/// Whether the root `s` of `params` continues to the thermal lattice.
fn thermal_by_brute_force(params: &MechanicalParams, speed: f64, s: Complex64) -> bool {
    let steps = 4000;
    let region = Region::new(-30.0, 30.0, s.im - 6.0, s.im + 6.0).unwrap();
    let options = NewtonOptions::default();
    let (mut prev, mut root) = (s, s);
    for k in 1..=steps {
        let epsilon = 1.0 - (1.0 - 1e-6) * f64::from(k) / f64::from(steps);
        let mut p = *params;
        p.v = params.v * epsilon;
        let m = CharacteristicMatrix::new(&p, speed, ThermalRates::UNIT).unwrap();
        let predicted = if k == 1 { root } else { root + (root - prev) };
        let result = newton(&m, predicted, &[], &region, &options);
        assert!(result.converged(), "{speed} Hz, root {s}: Newton failed at ε = {epsilon}");
        (prev, root) = (root, result.root);
    }
    (root - Complex64::new(0.0, root.im.round())).norm() < 1e-3
}

fn scaled(f: impl Fn(&mut MechanicalParams)) -> MechanicalParams {
    let mut p = MechanicalParams::paper();
    f(&mut p);
    p
}

/// (name, parameters, speeds, hot-spot numbers) of the regimes.
fn cases() -> Vec<(&'static str, MechanicalParams, Vec<f64>, Vec<u32>)> {
    let stiffer = |factor: f64| {
        scaled(move |p| {
            for k in [&mut p.k1, &mut p.k2, &mut p.k3, &mut p.ki, &mut p.ko] {
                *k *= factor;
            }
        })
    };
    vec![
        ("paper", MechanicalParams::paper(), vec![20.0, 41.39, 80.0], vec![5, 10, 20]),
        // Reproducer 1: k1, k2, k3 and the contacts 1000× stiffer.
        ("stiff", stiffer(1000.0), vec![40.0, 41.0, 42.0], vec![9, 10, 11]),
        ("v x 100", scaled(|p| p.v *= 100.0), vec![20.0, 30.0, 45.0, 60.0], vec![8, 10]),
        ("v x 1000", scaled(|p| p.v *= 1000.0), vec![20.0, 30.0, 60.0], vec![8, 10]),
        (
            "masses x 0.001",
            scaled(|p| {
                p.m1 *= 1e-3;
                p.m2 *= 1e-3;
                p.m3 *= 1e-3;
            }),
            vec![41.39, 80.0],
            vec![5, 10],
        ),
        (
            "ci = co = 0",
            scaled(|p| {
                p.ci = 0.0;
                p.co = 0.0;
            }),
            vec![30.0, 41.39],
            vec![10, 13],
        ),
    ]
}

#[test]
fn labels_agree_with_brute_force_continuation_and_the_phase_criterion() {
    for (name, params, speeds, strips) in cases() {
        for &speed in &speeds {
            let m = CharacteristicMatrix::new(&params, speed, ThermalRates::UNIT).unwrap();
            for &n in &strips {
                let strip = solve_strip(&m, n, DEFAULT_SIGMA_RANGE, &[], &RootOptions::default()).unwrap();
                assert!(strip.certified(), "{name} {speed} Hz N = {n}");
                let thermal: Vec<_> = strip.roots.iter().filter(|r| r.branch.is_thermal()).collect();
                for r in &strip.roots {
                    let at = format!("{name}, {speed} Hz, N = {n}, root {}", r.s);
                    assert_ne!(r.branch, Branch::Unlabelled, "{at}");
                    assert_eq!(
                        r.branch.is_thermal(),
                        thermal_by_brute_force(&params, speed, r.s),
                        "{at}: {r:?}"
                    );
                    let opposite = r.mode.u_phase_deg().abs() > 90.0;
                    match (r.branch, thermal.len()) {
                        (Branch::AntiPhase, 1) => assert!(opposite, "{at}"),
                        (Branch::InPhase, 1) => assert!(!opposite, "{at}"),
                        _ => {}
                    }
                }
                if let [a, b] = thermal.as_slice() {
                    let (anti, inphase) = if a.branch == Branch::AntiPhase { (a, b) } else { (b, a) };
                    assert_eq!((anti.branch, inphase.branch), (Branch::AntiPhase, Branch::InPhase), "{name}");
                    assert!(
                        anti.mode.u_phase_deg().abs() > inphase.mode.u_phase_deg().abs(),
                        "{name} {speed} {n}"
                    );
                }
            }
        }
    }
}

/// The reproducers: the unstable root whose faces move opposite is
/// anti-phase, not mechanical.
#[test]
fn reproducers_name_their_unstable_anti_phase_root() {
    let mut stiff = MechanicalParams::paper();
    for k in [&mut stiff.k1, &mut stiff.k2, &mut stiff.k3, &mut stiff.ki, &mut stiff.ko] {
        *k *= 1000.0;
    }
    let mut coupled = MechanicalParams::paper();
    coupled.v *= 100.0;
    for (params, speed, n, sigma) in [(stiff, 41.0, 10, 0.0895), (coupled, 30.0, 10, -0.0926)] {
        let m = CharacteristicMatrix::new(&params, speed, ThermalRates::UNIT).unwrap();
        let strip = solve_strip(&m, n, DEFAULT_SIGMA_RANGE, &[], &RootOptions::default()).unwrap();
        let anti = strip.branch(Branch::AntiPhase).unwrap_or_else(|| panic!("{:?}", strip.roots));
        assert!((anti.s.re - sigma).abs() < 1e-3, "{:?}", strip.roots);
        assert!(anti.mode.u_phase_deg().abs() > 170.0);
    }
}
