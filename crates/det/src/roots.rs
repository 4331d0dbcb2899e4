//! Every root in a rectangle, with a count certified by the argument principle.
//!
//! 1. Integrate the argument-principle moments on the rectangle; if a root
//!    lies on or near an edge, move that edge outwards and try again (the
//!    roots found are filtered back to the requested rectangle at the end,
//!    so growing the contour never loses a root).
//! 2. Seeds: any caller hints (e.g. continuation predictions) first, then the
//!    zeros of the polynomial whose power sums are the moments.
//! 3. Polish every seed by Newton on f deflated by the roots already found.
//! 4. Certify: as many distinct roots as the count, all inside the contour,
//!    and their power sums equal to the moments. Otherwise split the
//!    rectangle (off-centre, so that a split line does not run through the
//!    thermal pair near Im s = N) and solve the halves, whose counts must add
//!    up to the parent's.

use num_complex::Complex64;

use crate::contour::{
    self, ContourFailure, ContourIntegrals, ContourOptions, ContourReuse, EdgeQuadrature, MAX_MOMENT,
};
use crate::newton::{self, LogDerivative, NewtonOptions};
use crate::region::Region;

/// Settings of [`find_roots`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RootOptions {
    /// Quadrature of the argument-principle integrals.
    pub contour: ContourOptions,
    /// Newton polishing.
    pub newton: NewtonOptions,
    /// Deepest recursive subdivision of the rectangle. Default 12.
    pub max_depth: u32,
    /// Tolerance on |Σζ_jᵏ − μ_k| in the certificate (ζ normalised to the
    /// contour, |ζ| ≤ √2), on top of the moments' estimated quadrature error
    /// ([`crate::contour::ContourIntegrals::error`]). Default 1e-6: a
    /// missing or foreign root changes a power sum by O(|ζ|ᵏ).
    pub power_sum_tolerance: f64,
}

impl Default for RootOptions {
    fn default() -> Self {
        Self {
            contour: ContourOptions::default(),
            newton: NewtonOptions::default(),
            max_depth: 12,
            power_sum_tolerance: 1e-6,
        }
    }
}

/// Work done by a solve: evaluation counts for benchmarks and summaries.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SolveStats {
    /// Evaluations of f'/f on contours.
    pub contour_evaluations: usize,
    /// Evaluations of f'/f in Newton iterations.
    pub newton_evaluations: usize,
    /// Newton steps.
    pub newton_iterations: usize,
    /// Rectangles integrated successfully.
    pub contours: usize,
    /// Contours refused because a root lay near an edge (and moved).
    pub contour_moves: usize,
    /// Rectangles split in two.
    pub subdivisions: usize,
}

impl SolveStats {
    /// Adds another solve's counts.
    pub fn add(&mut self, other: &SolveStats) {
        self.contour_evaluations += other.contour_evaluations;
        self.newton_evaluations += other.newton_evaluations;
        self.newton_iterations += other.newton_iterations;
        self.contours += other.contours;
        self.contour_moves += other.contour_moves;
        self.subdivisions += other.subdivisions;
    }

    /// All evaluations of f'/f.
    pub fn evaluations(&self) -> usize {
        self.contour_evaluations + self.newton_evaluations
    }
}

/// Why a root set is, or is not, certified.
#[derive(Debug, Clone, PartialEq)]
pub enum Certificate {
    /// The argument-principle count is established and every counted root
    /// was found: as many distinct roots as the count, inside the contour,
    /// with power sums equal to the moments (in every sub-rectangle when the
    /// rectangle was subdivided).
    Certified,
    /// No contour around the region could be integrated, even after moving
    /// its edges outwards: the reason of the last attempt.
    ContourRefused {
        /// Why the last contour was refused.
        reason: ContourFailure,
    },
    /// The roots found in a (sub-)rectangle do not match its count, or their
    /// power sums disagree with its moments, and it could not be split into
    /// halves with consistent counts.
    CountMismatch {
        /// Roots counted in that rectangle by the argument principle.
        counted: usize,
        /// Distinct roots found there by Newton.
        found: usize,
    },
    /// A sub-rectangle still holds more roots than the moments locate
    /// ([`MAX_MOMENT`]) at the deepest subdivision allowed.
    DepthExceeded {
        /// The subdivision depth reached.
        depth: u32,
        /// Roots counted in that sub-rectangle.
        counted: usize,
    },
}

impl Certificate {
    /// Whether the root set is certified.
    pub fn is_certified(&self) -> bool {
        *self == Certificate::Certified
    }

    /// The status name used in output files: `certified`,
    /// `contour_refused`, `count_mismatch`, `depth_exceeded`.
    pub fn status(&self) -> &'static str {
        match self {
            Certificate::Certified => "certified",
            Certificate::ContourRefused { .. } => "contour_refused",
            Certificate::CountMismatch { .. } => "count_mismatch",
            Certificate::DepthExceeded { .. } => "depth_exceeded",
        }
    }

    /// The reason in words, for people.
    pub fn reason(&self) -> String {
        match self {
            Certificate::Certified => {
                "argument-principle count established and every counted root found".to_owned()
            }
            Certificate::ContourRefused { reason } => format!("no contour could be integrated: {reason}"),
            Certificate::CountMismatch { counted, found } => format!(
                "a rectangle counted {counted} root(s) by the argument principle but {found} were found, \
                 and no split gave consistent counts"
            ),
            Certificate::DepthExceeded { depth, counted } => format!(
                "a sub-rectangle still held {counted} roots (more than the {MAX_MOMENT} the moments locate) \
                 after {depth} subdivisions"
            ),
        }
    }
}

/// The roots of one rectangle.
#[derive(Debug, Clone, PartialEq)]
pub struct RootSet {
    /// The rectangle asked for.
    pub region: Region,
    /// Roots owned by the region ([`Region::owns`]), sorted by σ, largest
    /// first; a root of multiplicity m appears m times. All of them when the
    /// set is certified; otherwise the roots found before the solve gave up
    /// (each a converged Newton root, but the list may be incomplete).
    pub roots: Vec<Complex64>,
    /// Number of roots in the region by the argument principle; None when no
    /// contour could be integrated. Counted on the (possibly moved)
    /// contour and reduced by the roots found outside the region, so it
    /// equals `roots.len()` when certified.
    pub count: Option<usize>,
    /// Whether, and why not, the count is certified and all roots found.
    pub certificate: Certificate,
    /// Work done.
    pub stats: SolveStats,
}

impl RootSet {
    /// Whether the count is certified and every counted root was found.
    pub fn certified(&self) -> bool {
        self.certificate.is_certified()
    }
}

/// Outward moves tried, as fractions of the rectangle's smaller side, when a
/// root lies near the requested rectangle's edge.
const OUTWARD_MOVES: [f64; 5] = [0.013, 0.031, 0.057, 0.093, 0.151];
/// Split positions tried along the longer side; never ½, where the thermal
/// pair of a strip (Im s ≈ N, σ ≈ 0) would lie on the split line.
const SPLIT_FRACTIONS: [f64; 5] = [0.5 + 0.137, 0.5 - 0.113, 0.5 + 0.071, 0.5 - 0.193, 0.5 + 0.233];

/// Every root of f in `region`, certified by the argument principle.
///
/// `hints` are optional seeds tried before the moment-based ones (for
/// instance roots predicted by continuation); they cost nothing when wrong.
pub fn find_roots<F: LogDerivative + ?Sized>(
    f: &F,
    region: &Region,
    hints: &[Complex64],
    options: &RootOptions,
) -> RootSet {
    find_roots_sharing(f, region, hints, options, ContourReuse::default()).0
}

/// As [`find_roots`], reusing edge quadratures of a neighbouring rectangle
/// and first divisions of the edges (see [`contour::integrate_sharing`]);
/// also returns the quadratures of the region's own four edges, or none
/// when its contour had to be moved.
pub fn find_roots_sharing<F: LogDerivative + ?Sized>(
    f: &F,
    region: &Region,
    hints: &[Complex64],
    options: &RootOptions,
    reuse: ContourReuse<'_>,
) -> (RootSet, Vec<EdgeQuadrature>) {
    let mut stats = SolveStats::default();
    let side = region.width().min(region.height());
    let mut outcome = Err(ContourFailure::NotInteger { value: Complex64::default() });
    let mut edges = Vec::new();
    let mut contour = *region;
    // Only the first attempt, on the region itself, can reuse anything.
    let mut reuse = Some(reuse);
    for attempt in 0..=OUTWARD_MOVES.len() {
        let reuse = reuse.take().unwrap_or_default();
        match contour::integrate_sharing(f, &contour, &options.contour, &mut stats.contour_evaluations, reuse)
        {
            Ok((ints, own)) => {
                stats.contours += 1;
                if attempt == 0 {
                    edges = own;
                }
                outcome = Ok(ints);
                break;
            }
            Err(failure) => {
                if attempt < OUTWARD_MOVES.len() {
                    stats.contour_moves += 1;
                    contour = failure.edge().map_or_else(
                        || contour.grown(OUTWARD_MOVES[attempt] * side),
                        |edge| contour.with_edge_moved(edge, OUTWARD_MOVES[attempt] * side),
                    );
                }
                outcome = Err(failure);
            }
        }
    }
    let ints = match outcome {
        Ok(ints) => ints,
        Err(reason) => {
            let certificate = Certificate::ContourRefused { reason };
            return (RootSet { region: *region, roots: Vec::new(), count: None, certificate, stats }, edges);
        }
    };
    let mut solver = Solver { f, options, stats: &mut stats };
    let outcome = solver.solve_cell(&ints, hints, 0);
    let mut roots = outcome.roots;
    // The contour may have been moved outwards: only the region's own roots
    // count, and the count shrinks by the roots found beyond the region.
    let inside = roots.len();
    roots.retain(|&r| region.owns(r));
    let count = ints.count - (inside - roots.len()).min(ints.count);
    sort_roots(&mut roots);
    let certificate = outcome.failure.unwrap_or(Certificate::Certified);
    (RootSet { region: *region, roots, count: Some(count), certificate, stats }, edges)
}

/// Sorts by σ, largest first, then by Im s.
pub fn sort_roots(roots: &mut [Complex64]) {
    roots.sort_by(|a, b| b.re.total_cmp(&a.re).then(a.im.total_cmp(&b.im)));
}

struct Solver<'a, F: ?Sized> {
    f: &'a F,
    options: &'a RootOptions,
    stats: &'a mut SolveStats,
}

/// What solving one (sub-)rectangle gave: the roots found, and the reason
/// the rectangle could not be certified, if it could not.
struct CellOutcome {
    roots: Vec<Complex64>,
    failure: Option<Certificate>,
}

impl<F: LogDerivative + ?Sized> Solver<'_, F> {
    /// All roots inside `ints.contour`, certified, or those found before the
    /// reason it could not be.
    fn solve_cell(&mut self, ints: &ContourIntegrals, hints: &[Complex64], depth: u32) -> CellOutcome {
        if ints.count == 0 {
            return CellOutcome { roots: Vec::new(), failure: None };
        }
        let mut found = Vec::new();
        if ints.count <= MAX_MOMENT {
            match self.locate(ints, hints) {
                Ok(roots) => return CellOutcome { roots, failure: None },
                Err(partial) => found = partial,
            }
        }
        let give_up = |found: Vec<Complex64>| {
            let failure = if ints.count > MAX_MOMENT {
                Certificate::DepthExceeded { depth, counted: ints.count }
            } else {
                Certificate::CountMismatch { counted: ints.count, found: found.len() }
            };
            CellOutcome { roots: found, failure: Some(failure) }
        };
        if depth >= self.options.max_depth {
            return give_up(found);
        }
        self.subdivide(ints, hints, depth).unwrap_or_else(|| give_up(found))
    }

    /// Seeds, polishing and the certificate for one contour: the roots, or
    /// the roots found when they do not satisfy the certificate.
    fn locate(
        &mut self,
        ints: &ContourIntegrals,
        hints: &[Complex64],
    ) -> Result<Vec<Complex64>, Vec<Complex64>> {
        let mut found: Vec<Complex64> = Vec::with_capacity(ints.count);
        // Newton may wander a little outside the contour before it settles.
        let allowed = ints.contour.grown(0.25 * ints.scale);
        let inside = hints.iter().copied().filter(|&h| ints.contour.contains(h));
        self.polish(ints, inside, &allowed, &mut found);
        if found.len() < ints.count {
            let Some(seeds) = moment_seeds(ints, &found) else { return Err(found) };
            self.polish(ints, seeds, &allowed, &mut found);
        }
        if found.len() == ints.count && power_sums_match(ints, &found, self.options.power_sum_tolerance) {
            Ok(found)
        } else {
            Err(found)
        }
    }

    fn polish(
        &mut self,
        ints: &ContourIntegrals,
        seeds: impl IntoIterator<Item = Complex64>,
        allowed: &Region,
        found: &mut Vec<Complex64>,
    ) {
        for seed in seeds {
            if found.len() == ints.count {
                return;
            }
            let result = newton::newton(self.f, seed, found, allowed, &self.options.newton);
            self.stats.newton_evaluations += result.evaluations;
            self.stats.newton_iterations += result.iterations;
            if result.converged() && ints.contour.contains(result.root) {
                found.push(result.root);
            }
        }
    }

    /// Splits the rectangle into two with consistent counts and solves both;
    /// None when no split position gives consistent counts.
    fn subdivide(&mut self, ints: &ContourIntegrals, hints: &[Complex64], depth: u32) -> Option<CellOutcome> {
        for fraction in SPLIT_FRACTIONS {
            let (a, b) = ints.contour.split(fraction);
            let evaluations = &mut self.stats.contour_evaluations;
            let options = &self.options.contour;
            let (Ok(ia), Ok(ib)) = (
                contour::integrate(self.f, &a, options, evaluations),
                contour::integrate(self.f, &b, options, evaluations),
            ) else {
                self.stats.contour_moves += 1;
                continue;
            };
            self.stats.contours += 2;
            if ia.count + ib.count != ints.count {
                // Inconsistent counts: the quadrature cannot be trusted here.
                continue;
            }
            self.stats.subdivisions += 1;
            let mut first = self.solve_cell(&ia, hints, depth + 1);
            if first.failure.is_some() {
                return Some(first);
            }
            let second = self.solve_cell(&ib, hints, depth + 1);
            first.roots.extend(second.roots);
            first.failure = second.failure;
            return Some(first);
        }
        None
    }
}

/// Seeds for the roots inside the contour not yet `found` (roots inside it,
/// at most `ints.count`): the zeros of Π(ζ − ζ_j) over those roots, mapped
/// back to z. Their power sums are the moments less those of the roots
/// found, and the polynomial's coefficients follow from them by Newton's
/// identities: with the two thermal roots found from their hints, the
/// third root of a strip is the first moment less the two, with no
/// polynomial solved.
fn moment_seeds(ints: &ContourIntegrals, found: &[Complex64]) -> Option<Vec<Complex64>> {
    let k = ints.count.checked_sub(found.len())?;
    // Power sums of the roots left, p_1..p_k.
    let mut sums = [Complex64::default(); MAX_MOMENT + 1];
    sums[1..=k].copy_from_slice(&ints.moments[1..=k]);
    for &root in found {
        let zeta = ints.normalise(root);
        let mut power = zeta;
        for sum in &mut sums[1..=k] {
            *sum -= power;
            power *= zeta;
        }
    }
    // e_0 = 1, j e_j = Σ_{i=1..j} (−1)^{i−1} e_{j−i} p_i.
    let mut e = [Complex64::default(); MAX_MOMENT + 1];
    e[0] = Complex64::new(1.0, 0.0);
    for j in 1..=k {
        let mut sum = Complex64::default();
        for i in 1..=j {
            let sign = if i % 2 == 1 { 1.0 } else { -1.0 };
            sum += e[j - i] * sums[i] * sign;
        }
        e[j] = sum / j as f64;
    }
    // Monic polynomial ζ^k − e1 ζ^{k−1} + e2 ζ^{k−2} − …; coefficients
    // c[i] of ζ^i, c[k] = 1.
    let mut coefficients = vec![Complex64::default(); k + 1];
    for (j, ej) in e.iter().enumerate().take(k + 1) {
        let sign = if j % 2 == 0 { 1.0 } else { -1.0 };
        coefficients[k - j] = ej * sign;
    }
    let zetas = polynomial_roots(&coefficients)?;
    Some(zetas.into_iter().map(|z| ints.denormalise(z)).collect())
}

/// Zeros of the monic polynomial Σ c_i ζ^i (c[k] = 1): closed form up to
/// degree 2, otherwise the eigenvalues of the companion matrix (faer).
fn polynomial_roots(c: &[Complex64]) -> Option<Vec<Complex64>> {
    let k = c.len() - 1;
    match k {
        0 => Some(Vec::new()),
        1 => Some(vec![-c[0]]),
        2 => {
            // ζ² + bζ + c0 with the cancellation-free form of the roots.
            let (b, c0) = (c[1], c[0]);
            let disc = (b * b - 4.0 * c0).sqrt();
            let q = if (b.conj() * disc).re >= 0.0 { -0.5 * (b + disc) } else { -0.5 * (b - disc) };
            if q == Complex64::default() {
                return Some(vec![Complex64::default(); 2]);
            }
            Some(vec![q, c0 / q])
        }
        _ => companion_eigenvalues(c),
    }
}

/// Zeros of the monic polynomial Σ c_i ζ^i (c[k] = 1) as the eigenvalues of
/// its companion matrix (faer).
fn companion_eigenvalues(c: &[Complex64]) -> Option<Vec<Complex64>> {
    let k = c.len() - 1;
    let companion = faer::Mat::<Complex64>::from_fn(k, k, |i, j| {
        if i == 0 {
            -c[k - 1 - j]
        } else if i == j + 1 {
            Complex64::new(1.0, 0.0)
        } else {
            Complex64::default()
        }
    });
    companion.eigenvalues().ok()
}

/// Whether the power sums of `roots` (as many as `ints.count`, at most
/// [`MAX_MOMENT`]) equal the moments.
fn power_sums_match(ints: &ContourIntegrals, roots: &[Complex64], tolerance: f64) -> bool {
    let mut zetas = [Complex64::default(); MAX_MOMENT];
    let Some(zetas) = zetas.get_mut(..roots.len()) else { return false };
    for (zeta, &r) in zetas.iter_mut().zip(roots) {
        *zeta = ints.normalise(r);
    }
    let mut powers = [Complex64::default(); MAX_MOMENT];
    let powers = &mut powers[..roots.len()];
    powers.copy_from_slice(zetas);
    for k in 1..=ints.count.min(MAX_MOMENT) {
        let sum: Complex64 = powers.iter().sum();
        if (sum - ints.moments[k]).norm() > tolerance + ints.error {
            return false;
        }
        for (p, z) in powers.iter_mut().zip(zetas.iter()) {
            *p *= z;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_functions::Poly;

    fn c(re: f64, im: f64) -> Complex64 {
        Complex64::new(re, im)
    }

    #[test]
    fn finds_every_root_of_a_polynomial() {
        let roots = vec![c(0.1, 0.2), c(-0.3, -0.1), c(0.35, 0.4), c(0.0, 0.0), c(2.0, 0.0)];
        let region = Region::new(-0.5, 0.5, -0.5, 0.5).unwrap();
        let set = find_roots(&Poly(roots.clone()), &region, &[], &RootOptions::default());
        assert!(set.certified());
        assert_eq!(set.count, Some(4));
        for r in &roots[..4] {
            assert!(set.roots.iter().any(|z| (z - r).norm() < 1e-12), "{r} in {:?}", set.roots);
        }
    }

    #[test]
    fn separates_a_pair_1e_7_apart() {
        let roots = vec![c(0.001, 0.0), c(0.001 + 1e-7, 1e-8), c(0.3, 0.2)];
        let region = Region::new(-0.5, 0.5, -0.5, 0.5).unwrap();
        let set = find_roots(&Poly(roots.clone()), &region, &[], &RootOptions::default());
        assert!(set.certified(), "{set:?}");
        assert_eq!(set.roots.len(), 3);
        for r in &roots {
            assert!(set.roots.iter().any(|z| (z - r).norm() < 1e-11), "{r} in {:?}", set.roots);
        }
    }

    #[test]
    fn many_roots_force_a_subdivision() {
        let roots: Vec<Complex64> =
            (0..11).map(|k| c(-0.45 + 0.09 * k as f64, 0.03 * k as f64 - 0.2)).collect();
        let region = Region::new(-0.5, 0.5, -0.5, 0.5).unwrap();
        let set = find_roots(&Poly(roots.clone()), &region, &[], &RootOptions::default());
        assert!(set.certified(), "{set:?}");
        assert_eq!(set.count, Some(11));
        assert!(set.stats.subdivisions >= 1);
    }

    #[test]
    fn a_root_on_the_edge_moves_the_contour_and_is_kept_or_dropped_by_ownership() {
        // Root exactly on the top edge: the region owns Im < im_max only.
        let roots = vec![c(0.0, 0.5), c(0.2, -0.5), c(0.1, 0.1)];
        let region = Region::new(-0.5, 0.5, -0.5, 0.5).unwrap();
        let mut n = 0;
        assert!(
            contour::integrate(&Poly(roots.clone()), &region, &ContourOptions::default(), &mut n).is_err()
        );
        let set = find_roots(&Poly(roots.clone()), &region, &[], &RootOptions::default());
        assert!(set.certified(), "{set:?}");
        assert!(set.stats.contour_moves >= 1);
        assert_eq!(set.count, Some(2), "{:?}", set.roots);
        assert!(set.roots.iter().all(|z| z.im < 0.5));
    }

    /// Coefficients of Π(ζ − r), lowest power first.
    fn monic(roots: &[Complex64]) -> Vec<Complex64> {
        let mut coeffs = vec![c(1.0, 0.0)];
        for r in roots {
            let mut next = vec![Complex64::default(); coeffs.len() + 1];
            for (i, a) in coeffs.iter().enumerate() {
                next[i + 1] += a;
                next[i] -= a * r;
            }
            coeffs = next;
        }
        coeffs
    }

    #[test]
    fn quadratic_and_companion_roots_agree() {
        for k in 1..=6 {
            let roots: Vec<Complex64> = (0..k).map(|j| c(0.1 * j as f64, -0.05 * j as f64 + 0.01)).collect();
            let got = polynomial_roots(&monic(&roots)).unwrap();
            for r in &roots {
                assert!(got.iter().any(|z| (z - r).norm() < 1e-8), "degree {k}: {r} in {got:?}");
            }
        }
    }

    /// With roots already found, the seeds are the zeros of the roots
    /// left: the first moment less the two found gives the third root.
    #[test]
    fn moment_seeds_skip_the_roots_found() {
        let roots = vec![c(0.1, 0.2), c(-0.3, -0.1), c(0.35, -0.4), c(2.0, 0.0)];
        let region = Region::new(-0.5, 0.5, -0.5, 0.5).unwrap();
        let mut evaluations = 0;
        let ints =
            contour::integrate(&Poly(roots.clone()), &region, &ContourOptions::default(), &mut evaluations)
                .unwrap();
        assert_eq!(ints.count, 3);
        let near = |seeds: &[Complex64], r: Complex64| seeds.iter().any(|z| (z - r).norm() < 1e-9);
        let all = moment_seeds(&ints, &[]).unwrap();
        assert!(all.len() == 3 && roots[..3].iter().all(|&r| near(&all, r)), "{all:?}");
        let last = moment_seeds(&ints, &roots[..2]).unwrap();
        assert!(last.len() == 1 && near(&last, roots[2]), "{last:?}");
        let two = moment_seeds(&ints, &roots[1..2]).unwrap();
        assert!(two.len() == 2 && near(&two, roots[0]) && near(&two, roots[2]), "{two:?}");
        assert_eq!(moment_seeds(&ints, &roots[..3]), Some(Vec::new()));
        assert_eq!(moment_seeds(&ints, &roots), None);
    }
}
