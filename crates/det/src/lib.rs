//! The characteristic determinant of the hot-judder delay system and its
//! certified roots.
//!
//! [`CharacteristicMatrix`] forms A(s) of docs/model.md §5 for one operating point
//! (rotation speed, thermal rates α, β) and evaluates ln det A and the
//! logarithmic derivative tr(A⁻¹ dA/ds) without overflow. [`find_roots`]
//! returns every root in a rectangle with a count certified by the argument
//! principle; [`solve_strip`] does so for the strip of one hot-spot number and
//! labels each root's [`Branch`] and [`ComplexMode`].
//!
//! s is dimensionless (time scaled by the rotation, one revolution = 2π):
//! σ·ω is the growth rate in 1/s and Im(s)·f the vibration frequency in Hz.
//! This crate does no I/O.

mod branch;
mod closed_form;
pub mod contour;
mod error;
mod exponential;
mod labels;
mod lu;
mod matrix;
pub mod newton;
mod region;
mod roots;
mod rounding;
mod sensitivity;
#[cfg(test)]
mod test_functions;
mod turns;

pub use branch::{ComplexMode, Phasor};
pub use contour::ContourFailure;
pub use error::DetError;
pub use judder_model::Branch;
pub use labels::{MECHANICAL_CLEAR, THERMAL_CLEAR, WEAK_COUPLING, classify, continued_labels};
pub use matrix::{CharacteristicMatrix, DIM, Evaluation};
pub use newton::{LogDerivative, NewtonOptions, NewtonResult, SquaredSize, Termination};
pub use region::{Edge, Region};
pub use roots::{Certificate, RootOptions, RootSet, SolveStats, find_roots, find_roots_sharing, sort_roots};
pub use sensitivity::{
    ILL_CONDITIONED, LevelSpeedDerivatives, NotDifferentiable, PEAK_SPEED_STEP, Parameter,
    ParameterSensitivity, PeakDerivatives, RootDerivatives, SpeedLine, follow_root, level_speed_derivatives,
    peak_derivatives,
};

use num_complex::Complex64;

/// Largest hot-spot number accepted. Beyond a few thousand the neutral chain
/// of roots (real part ~ ln|s|/2π) dominates and the model says nothing
/// useful about pad/disc contact (docs/model.md §5).
pub const MAX_HOT_SPOTS: i64 = 10_000;

/// Default search range of σ for a strip, docs/model.md §5 and the CLI contract.
pub const DEFAULT_SIGMA_RANGE: (f64, f64) = (-0.5, 0.5);

/// One root of a strip with everything a user reads off it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StripRoot {
    /// The root s = σ + iN, dimensionless.
    pub s: Complex64,
    /// Growth rate σω, 1/s.
    pub growth_per_s: f64,
    /// Vibration (judder) frequency Im(s)·f, Hz.
    pub frequency_hz: f64,
    /// Thermal in-phase, thermal anti-phase, or mechanical.
    pub branch: Branch,
    /// Complex mode normalised to x1 = 1∠0°.
    pub mode: ComplexMode,
}

/// One root of a strip and its family, without its mode: what a sweep keeps
/// of each root.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LabelledRoot {
    /// The root s = σ + iN, dimensionless.
    pub s: Complex64,
    /// Thermal in-phase, thermal anti-phase, mechanical or unlabelled.
    pub branch: Branch,
}

/// A root as a [`Strip`] keeps it: [`StripRoot`] or [`LabelledRoot`].
pub trait BranchRoot {
    /// The family the root belongs to.
    fn branch(&self) -> Branch;
}

impl BranchRoot for StripRoot {
    fn branch(&self) -> Branch {
        self.branch
    }
}

impl BranchRoot for LabelledRoot {
    fn branch(&self) -> Branch {
        self.branch
    }
}

/// All roots of the strip of one hot-spot number, each root as `R`.
#[derive(Debug, Clone, PartialEq)]
pub struct Strip<R> {
    /// Hot-spot number N.
    pub hot_spots: u32,
    /// The rectangle searched: σ range × [N − ½, N + ½).
    pub region: Region,
    /// Roots in the region by the argument principle; None when no contour
    /// could be integrated ([`RootSet::count`]).
    pub count: Option<usize>,
    /// Whether, and why not, the count is certified and all roots found.
    pub certificate: Certificate,
    /// Roots sorted by σ, largest first.
    pub roots: Vec<R>,
    /// Work done.
    pub stats: SolveStats,
    /// How the quadrature divided the four edges of the strip's contour,
    /// in [`Edge::ALL`] order: the first division to try for the same
    /// strip at a neighbouring speed ([`StripSolver::solve_from`]). Empty
    /// when the contour had to be moved.
    pub layouts: Vec<contour::EdgeLayout>,
}

/// A strip's roots with their complex modes, growth rates and frequencies
/// ([`solve_strip`], [`StripSolver::solve_from`]).
pub type StripSolution = Strip<StripRoot>;

/// A strip's roots labelled but without their complex modes
/// ([`StripSolver::solve_labelled_from`]: what a sweep keeps); the roots,
/// certificate, statistics and layouts are those of the [`StripSolution`]
/// of the same solve.
pub type LabelledStrip = Strip<LabelledRoot>;

impl<R: BranchRoot> Strip<R> {
    /// Whether the count is certified and every counted root was found.
    pub fn certified(&self) -> bool {
        self.certificate.is_certified()
    }

    /// The root of the given branch, if the strip has one.
    pub fn branch(&self, branch: Branch) -> Option<&R> {
        self.roots.iter().find(|r| r.branch() == branch)
    }

    /// The rightmost root (largest σ).
    pub fn rightmost(&self) -> Option<&R> {
        self.roots.first()
    }
}

impl LabelledStrip {
    /// The same solution with the roots' complex modes, growth rates and
    /// frequencies at `matrix` (the matrix the strip was solved for).
    pub fn with_modes(self, matrix: &CharacteristicMatrix) -> StripSolution {
        let roots = self
            .roots
            .iter()
            .map(|&LabelledRoot { s, branch }| StripRoot {
                s,
                growth_per_s: matrix.growth_per_s(s),
                frequency_hz: matrix.frequency_hz(s),
                branch,
                mode: ComplexMode::at(matrix, s),
            })
            .collect();
        Strip {
            hot_spots: self.hot_spots,
            region: self.region,
            count: self.count,
            certificate: self.certificate,
            roots,
            stats: self.stats,
            layouts: self.layouts,
        }
    }
}

/// Every root of the strip N − ½ ≤ Im s < N + ½, σ_min ≤ σ ≤ σ_max, certified,
/// classified and with its complex mode. `hints` are optional seeds (e.g.
/// from continuation) tried before the argument-principle ones.
pub fn solve_strip(
    matrix: &CharacteristicMatrix,
    hot_spots: u32,
    sigma_range: (f64, f64),
    hints: &[Complex64],
    options: &RootOptions,
) -> Result<StripSolution, DetError> {
    StripSolver::new(matrix, sigma_range, options).solve(hot_spots, hints)
}

/// Solves the strips of one operating point one after another, reusing the
/// quadrature of the edge Im s = N + ½ shared by strips N and N + 1: solving
/// N = 1, 2, 3, … in order saves a quarter of the contour evaluations and
/// gives the same roots as [`solve_strip`] (to round-off, 1e-13).
pub struct StripSolver<'a> {
    matrix: &'a CharacteristicMatrix,
    sigma_range: (f64, f64),
    options: &'a RootOptions,
    /// Quadrature of the top edge of the last strip solved.
    last_top: Option<contour::EdgeQuadrature>,
    /// The vectors of the other edges, for the next strip's quadrature.
    storage: contour::QuadratureStorage,
}

impl<'a> StripSolver<'a> {
    /// A solver for one operating point and σ range.
    pub fn new(matrix: &'a CharacteristicMatrix, sigma_range: (f64, f64), options: &'a RootOptions) -> Self {
        Self { matrix, sigma_range, options, last_top: None, storage: contour::QuadratureStorage::default() }
    }

    /// All roots of strip `hot_spots`; see [`solve_strip`].
    pub fn solve(&mut self, hot_spots: u32, hints: &[Complex64]) -> Result<StripSolution, DetError> {
        self.solve_from(hot_spots, hints, &[])
    }

    /// As [`Self::solve`], the quadrature starting from the division
    /// `layouts` of the edges ([`StripSolution::layouts`] of the same strip
    /// at a neighbouring speed, where the integrand is much the same): that
    /// skips the segments the adaptive quadrature would try and reject on
    /// its way down, and every segment is still accepted only within its
    /// error budget.
    pub fn solve_from(
        &mut self,
        hot_spots: u32,
        hints: &[Complex64],
        layouts: &[contour::EdgeLayout],
    ) -> Result<StripSolution, DetError> {
        Ok(self.solve_labelled_from(hot_spots, hints, layouts.to_vec())?.with_modes(self.matrix))
    }

    /// As [`Self::solve_from`] without the complex modes: the labels need
    /// only the face phases ([`CharacteristicMatrix::face_phase_deg`]), so
    /// a sweep, which keeps roots and labels, forms no null vector. The
    /// `layouts` are taken by value and the strip's own come back in the
    /// same storage ([`StripSolution::layouts`]): a sweep passes each
    /// strip's layouts from one speed to the next without allocating.
    pub fn solve_labelled_from(
        &mut self,
        hot_spots: u32,
        hints: &[Complex64],
        mut layouts: Vec<contour::EdgeLayout>,
    ) -> Result<LabelledStrip, DetError> {
        let region = Region::strip(hot_spots, self.sigma_range.0, self.sigma_range.1)?;
        let reuse = contour::ContourReuse {
            shared: self.last_top.take(),
            layouts: &layouts,
            storage: Some(&mut self.storage),
        };
        let (set, mut edges) = find_roots_sharing(self.matrix, &region, hints, self.options, reuse);
        layouts.resize_with(edges.len(), contour::EdgeLayout::default);
        for (layout, edge) in layouts.iter_mut().zip(&edges) {
            edge.update_layout(layout);
        }
        // Edge::ALL order: bottom, right, top, left.
        self.last_top = (edges.len() == 4).then(|| edges.swap_remove(2));
        self.storage.recycle(edges);
        let branches = classify(self.matrix, &set.roots);
        let roots = set.roots.iter().zip(branches).map(|(&s, branch)| LabelledRoot { s, branch }).collect();
        Ok(LabelledStrip {
            hot_spots,
            region,
            count: set.count,
            certificate: set.certificate,
            roots,
            stats: set.stats,
            layouts,
        })
    }
}
