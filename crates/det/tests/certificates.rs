//! One test per [`Certificate`] variant, each provoked by a strip of the
//! paper's operating point (41.39 Hz, N = 10: two thermal roots and the
//! damped 400 Hz mode) solved with settings that make it fail that way.

use judder_det::contour::ContourOptions;
use judder_det::newton::NewtonOptions;
use judder_det::{
    Certificate, CharacteristicMatrix, ContourFailure, DEFAULT_SIGMA_RANGE, Region, RootOptions, StripSolver,
    find_roots,
};
use judder_model::{MechanicalParams, ThermalRates};

fn paper_point() -> CharacteristicMatrix {
    CharacteristicMatrix::new(&MechanicalParams::paper(), 41.39, ThermalRates::UNIT).unwrap()
}

fn strip_10() -> Region {
    Region::strip(10, DEFAULT_SIGMA_RANGE.0, DEFAULT_SIGMA_RANGE.1).unwrap()
}

/// Newton that never takes a step: no seed converges.
fn no_newton() -> NewtonOptions {
    NewtonOptions { max_iterations: 0, ..NewtonOptions::default() }
}

#[test]
fn certified_strip_counts_and_finds_three_roots() {
    let set = find_roots(&paper_point(), &strip_10(), &[], &RootOptions::default());
    assert_eq!(set.certificate, Certificate::Certified);
    assert_eq!(set.certificate.status(), "certified");
    assert_eq!(set.count, Some(3));
    assert_eq!(set.roots.len(), 3);
}

/// Starting the quadrature from the edge divisions of the same strips at
/// the previous speed (as a sweep does) gives the same certified roots, to
/// round-off, for no more evaluations, over strips that need bisections.
#[test]
fn strips_started_from_the_previous_speeds_layouts_agree() {
    let options = RootOptions::default();
    let at = |f: f64| CharacteristicMatrix::new(&MechanicalParams::paper(), f, ThermalRates::UNIT).unwrap();
    let (before, now) = (at(41.38), at(41.39));
    let (mut plain_evaluations, mut layout_evaluations) = (0, 0);
    let mut previous = StripSolver::new(&before, DEFAULT_SIGMA_RANGE, &options);
    let mut plain = StripSolver::new(&now, DEFAULT_SIGMA_RANGE, &options);
    let mut started = StripSolver::new(&now, DEFAULT_SIGMA_RANGE, &options);
    for n in 1..=30 {
        let layouts = previous.solve(n, &[]).unwrap().layouts;
        assert_eq!(layouts.len(), 4);
        let a = plain.solve(n, &[]).unwrap();
        let b = started.solve_from(n, &[], &layouts).unwrap();
        assert!(a.certified() && b.certified(), "N = {n}");
        assert_eq!(a.roots.len(), b.roots.len(), "N = {n}");
        for (x, y) in a.roots.iter().zip(&b.roots) {
            assert!((x.s - y.s).norm() < 1e-13, "N = {n}: {} vs {}", x.s, y.s);
            assert_eq!(x.branch, y.branch);
        }
        plain_evaluations += a.stats.contour_evaluations;
        layout_evaluations += b.stats.contour_evaluations;
    }
    assert!(layout_evaluations < plain_evaluations, "{layout_evaluations} vs {plain_evaluations}");
}

#[test]
fn a_contour_that_cannot_be_integrated_is_refused_with_its_reason() {
    // Every integrand value counts as "next to a root".
    let options = RootOptions {
        contour: ContourOptions { near_root_ratio: 1e-9, ..ContourOptions::default() },
        ..RootOptions::default()
    };
    let set = find_roots(&paper_point(), &strip_10(), &[], &options);
    let Certificate::ContourRefused { reason } = &set.certificate else {
        panic!("{:?}", set.certificate);
    };
    assert!(matches!(reason, ContourFailure::NearRoot { .. }), "{reason:?}");
    assert_eq!(set.certificate.status(), "contour_refused");
    assert!(set.certificate.reason().contains("edge"), "{}", set.certificate.reason());
    assert_eq!(set.count, None);
    assert!(set.roots.is_empty());
    assert!(set.stats.contour_moves >= 5, "{:?}", set.stats);
}

#[test]
fn roots_not_found_give_a_count_mismatch_with_the_count() {
    let options = RootOptions { newton: no_newton(), max_depth: 0, ..RootOptions::default() };
    let set = find_roots(&paper_point(), &strip_10(), &[], &options);
    assert_eq!(set.certificate, Certificate::CountMismatch { counted: 3, found: 0 });
    assert_eq!(set.certificate.status(), "count_mismatch");
    // The count survives the failure (it used to be reported as 0).
    assert_eq!(set.count, Some(3));
    assert!(set.roots.is_empty());
}

#[test]
fn more_roots_than_the_moments_locate_exceed_the_depth() {
    // Strips 1..=12 at once: more than MAX_MOMENT = 8 roots, and no
    // subdivision allowed.
    let region = Region::new(DEFAULT_SIGMA_RANGE.0, DEFAULT_SIGMA_RANGE.1, 0.5, 12.5).unwrap();
    let options = RootOptions { max_depth: 0, ..RootOptions::default() };
    let set = find_roots(&paper_point(), &region, &[], &options);
    let Certificate::DepthExceeded { depth, counted } = set.certificate else {
        panic!("{:?}", set.certificate);
    };
    assert_eq!(depth, 0);
    assert!(counted > 8, "{counted}");
    assert_eq!(set.count, Some(counted));
    assert_eq!(set.certificate.status(), "depth_exceeded");
    // With subdivision allowed the same region is certified.
    let set = find_roots(&paper_point(), &region, &[], &RootOptions::default());
    assert!(set.certified(), "{:?}", set.certificate);
    assert_eq!(set.count, Some(counted));
    assert_eq!(set.roots.len(), counted);
}
