//! The stability boundary σ = 0 of one thermal root in a (speed, parameter)
//! plane, traced by pseudo-arclength continuation.
//!
//! The boundary of the root of branch b in strip N is the curve
//! σ(f, θ) = 0. Seeds come from scans along the speed at a few slices of θ
//! (certified strip solves, the sweep's labels, Brent-refined sign
//! changes); from each seed the curve is followed both ways (Allgower &
//! Georg, *Introduction to Numerical Continuation Methods*, SIAM 2003,
//! §2.2): a predictor along the tangent, which is orthogonal to the
//! analytic gradient (∂σ/∂f, ∂σ/∂θ) of judder-det's sensitivities, and a
//! Newton corrector on {σ = 0, tᵀ(u − u_pred) = 0} in coordinates scaled by
//! the box, so that folds, where the curve turns back in θ, are followed
//! like any other point. Steps adapt to the corrector's work and to the
//! turning of the tangent, and are kept short against the root's motion.
//! Every few steps the followed root is checked against a certified strip
//! solve carrying the branch label; a curve stops where they part.

use judder_det::{
    Branch, CharacteristicMatrix, DEFAULT_SIGMA_RANGE, Parameter, RootDerivatives, RootOptions, follow_root,
    solve_strip,
};
use judder_model::{Group, MechanicalParams, ParamKey, Params, ThermalRates};
use num_complex::Complex64;
use serde::Serialize;

use judder_results::BoundaryRow;

use crate::DesignError;

/// Slices of θ scanned for seeds (both ends included).
pub const SEED_SLICES: usize = 9;
/// Speeds per seed scan.
pub const SCAN_SPEEDS: usize = 240;
/// Largest continuation step, in units of the box (speed range and
/// parameter range both 1).
pub const MAX_STEP: f64 = 0.02;
/// Smallest continuation step before a curve is given up.
pub const MIN_STEP: f64 = 1e-7;
/// Accepted steps between two label checks.
pub const LABEL_CHECK_EVERY: usize = 8;
/// Most points of one curve.
pub const MAX_POINTS: usize = 20_000;
/// Largest move of the root s per step.
const MAX_ROOT_MOVE: f64 = 0.01;
/// Largest turn of the tangent per step, rad.
const MAX_TURN: f64 = 0.15;

/// What to trace.
#[derive(Debug, Clone, PartialEq)]
pub struct BoundaryRequest {
    /// The mechanical parameters (the traced one is overwritten).
    pub params: MechanicalParams,
    /// Fixed α, β (the traced one, when a rate, is overwritten).
    pub rates: ThermalRates,
    /// Hot-spot number N.
    pub hot_spots: u32,
    /// The thermal branch whose σ = 0 is traced.
    pub branch: Branch,
    /// The parameter on the vertical axis (mechanical, or a rate).
    pub key: ParamKey,
    /// Its range [from, to], from < to.
    pub range: (f64, f64),
    /// The speed range, Hz.
    pub speed_range_hz: (f64, f64),
}

/// Which side of a boundary point is unstable, along the speed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// σ > 0 just above this speed (the band begins: an onset).
    Above,
    /// σ > 0 just below it (the band ends).
    Below,
}

impl Side {
    /// `above` or `below`, as in boundary.csv.
    pub fn name(self) -> &'static str {
        match self {
            Side::Above => "above",
            Side::Below => "below",
        }
    }
}

/// One point of the boundary (σ = 0 there to ~1e-13).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BoundaryPoint {
    /// The parameter's value, SI.
    pub param_value: f64,
    /// The critical speed, Hz.
    pub speed_hz: f64,
    /// ∂σ/∂f there, per Hz: its sign gives the unstable side, and it
    /// vanishes at a fold.
    pub sigma_per_hz: f64,
    /// The judder frequency of the root, Hz.
    pub frequency_hz: f64,
    #[serde(skip)]
    s: Complex64,
}

impl BoundaryPoint {
    /// The unstable side.
    pub fn side(&self) -> Side {
        if self.sigma_per_hz > 0.0 { Side::Above } else { Side::Below }
    }
}

/// How a curve ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CurveEnd {
    /// It leaves the box (speed or parameter range).
    Box,
    /// It closes on itself.
    Closed,
    /// The root no longer carries the branch label (or the solve there is
    /// not certified): it meets another root's path.
    LabelLost,
    /// The corrector failed even with the smallest step (a double root).
    Stalled,
    /// [`MAX_POINTS`] reached.
    TooLong,
}

impl CurveEnd {
    /// The name in boundary.json.
    pub fn name(self) -> &'static str {
        match self {
            CurveEnd::Box => "box",
            CurveEnd::Closed => "closed",
            CurveEnd::LabelLost => "label_lost",
            CurveEnd::Stalled => "stalled",
            CurveEnd::TooLong => "too_long",
        }
    }
}

/// One connected piece of the boundary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BoundaryCurve {
    /// Its points in order along the curve.
    pub points: Vec<BoundaryPoint>,
    /// How each end ends (first, last).
    pub ends: [CurveEnd; 2],
}

/// A point where the curve turns back in θ (∂σ/∂f = 0): on one side of it
/// the band exists, on the other it does not.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Fold {
    /// The parameter's value, SI.
    pub param_value: f64,
    /// The speed, Hz.
    pub speed_hz: f64,
}

/// Work done.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct BoundaryStats {
    /// Certified strip solves (scans and label checks).
    pub strip_solves: usize,
    /// Accepted continuation steps.
    pub steps: usize,
    /// Rejected (halved) steps.
    pub rejected_steps: usize,
    /// Root corrections (Newton on det A).
    pub root_solves: usize,
}

/// The boundary of one request.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Boundary {
    /// The curves.
    pub curves: Vec<BoundaryCurve>,
    /// Every fold found.
    pub folds: Vec<Fold>,
    /// The θ slices scanned for seeds.
    pub slices: Vec<f64>,
    /// Work done.
    pub stats: BoundaryStats,
}

impl Boundary {
    /// Every critical speed at θ = `value` with its unstable side, in
    /// increasing speed, each corrected to σ = 0 by Newton in f.
    pub fn critical_speeds_at(
        &self,
        request: &BoundaryRequest,
        value: f64,
    ) -> Result<Vec<(f64, Side)>, DesignError> {
        let tracer = Tracer::new(request)?;
        let mut out = Vec::new();
        for curve in &self.curves {
            for pair in curve.points.windows(2) {
                let (a, b) = (&pair[0], &pair[1]);
                let (da, db) = (a.param_value - value, b.param_value - value);
                if da == 0.0 && (out.last().is_none_or(|&(f, _): &(f64, Side)| f != a.speed_hz)) {
                    out.push((a.speed_hz, a.side()));
                    continue;
                }
                if da * db < 0.0 {
                    let t = da / (da - db);
                    let f = a.speed_hz + t * (b.speed_hz - a.speed_hz);
                    let s = a.s + (b.s - a.s) * t;
                    if let Some(p) = tracer.correct_speed(f, value, s) {
                        out.push((p.speed_hz, p.side()));
                    }
                }
            }
            if let Some(last) = curve.points.last()
                && last.param_value == value
            {
                out.push((last.speed_hz, last.side()));
            }
        }
        out.sort_by(|a, b| a.0.total_cmp(&b.0));
        out.dedup_by(|a, b| (a.0 - b.0).abs() <= 1e-9 * b.0.abs());
        Ok(out)
    }

    /// The unstable speed intervals at θ = `value`, Hz, increasing: from
    /// each onset (side `above`) to the next end (side `below`), from the
    /// lowest speed of the request to an end without an onset before it,
    /// and to the highest speed from an onset without an end after it. With
    /// no critical speed at all the verdict of the certified strip at the
    /// lowest speed decides (one interval over the whole range, or none);
    /// None when that strip has no root of the branch.
    pub fn unstable_speeds_at(
        &self,
        request: &BoundaryRequest,
        value: f64,
    ) -> Result<Option<Vec<(f64, f64)>>, DesignError> {
        let (lowest, highest) = request.speed_range_hz;
        let critical = self.critical_speeds_at(request, value)?;
        if critical.is_empty() {
            let tracer = Tracer::new(request)?;
            let u = [0.0, (value - request.range.0) / tracer.param_scale];
            return Ok(tracer
                .labelled_root(u, None)
                .map(|s| if s.re > 0.0 { vec![(lowest, highest)] } else { Vec::new() }));
        }
        let mut intervals = Vec::new();
        let mut open = None;
        for (i, &(speed, side)) in critical.iter().enumerate() {
            match side {
                Side::Above => open = Some(speed),
                Side::Below => {
                    let from = open.take().unwrap_or(if i == 0 { lowest } else { speed });
                    if from < speed {
                        intervals.push((from, speed));
                    }
                }
            }
        }
        if let Some(from) = open {
            intervals.push((from, highest));
        }
        Ok(Some(intervals))
    }

    /// The curves' ends, as in boundary.json.
    pub fn end_names(curve: &BoundaryCurve) -> [String; 2] {
        curve.ends.map(|e| e.name().to_owned())
    }

    /// Every point of every curve, as boundary.csv rows.
    pub fn rows(&self, branch: Branch) -> Vec<BoundaryRow> {
        self.curves
            .iter()
            .enumerate()
            .flat_map(|(curve, c)| {
                c.points.iter().map(move |p| BoundaryRow {
                    param_value: p.param_value,
                    speed_hz: p.speed_hz,
                    branch: branch.name().to_owned(),
                    side: p.side().name().to_owned(),
                    curve,
                })
            })
            .collect()
    }
}

/// Traces the boundary of `request`.
pub fn trace(request: &BoundaryRequest) -> Result<Boundary, DesignError> {
    let tracer = Tracer::new(request)?;
    tracer.trace()
}

/// A point of the plane with its root and derivatives.
#[derive(Debug, Clone, Copy)]
struct State {
    /// Scaled coordinates (speed, parameter), the box is [0, 1]².
    u: [f64; 2],
    s: Complex64,
    /// ∂σ/∂u (scaled).
    gradient: [f64; 2],
    /// ds/du (scaled).
    ds: [Complex64; 2],
}

struct Tracer<'a> {
    request: &'a BoundaryRequest,
    speed_scale: f64,
    param_scale: f64,
    stats: std::cell::Cell<BoundaryStats>,
}

fn bump(stats: &std::cell::Cell<BoundaryStats>, f: impl FnOnce(&mut BoundaryStats)) {
    let mut s = stats.get();
    f(&mut s);
    stats.set(s);
}

impl<'a> Tracer<'a> {
    fn new(request: &'a BoundaryRequest) -> Result<Self, DesignError> {
        let (a, b) = request.range;
        let (fa, fb) = request.speed_range_hz;
        if !(a.is_finite() && b.is_finite() && a < b) {
            return Err(DesignError::Invalid(format!(
                "the parameter range must be increasing, got {a} to {b}"
            )));
        }
        if !(fa.is_finite() && fb.is_finite() && 0.0 < fa && fa < fb) {
            return Err(DesignError::Invalid(format!(
                "the speed range must be increasing and positive, got {fa} to {fb} Hz"
            )));
        }
        if !request.branch.is_thermal() {
            return Err(DesignError::Invalid("the boundary is traced for a thermal branch".into()));
        }
        if request.key.group() == Group::Thermal {
            return Err(DesignError::Invalid(format!(
                "{} does not enter A(s): it acts through α, β",
                request.key.info().key
            )));
        }
        let tracer = Self { request, speed_scale: fb - fa, param_scale: b - a, stats: Default::default() };
        // Both ends of the range must be valid parameter values.
        tracer.matrix(fa, a)?;
        tracer.matrix(fa, b)?;
        Ok(tracer)
    }

    fn speed(&self, x: f64) -> f64 {
        self.request.speed_range_hz.0 + x * self.speed_scale
    }

    fn param(&self, y: f64) -> f64 {
        self.request.range.0 + y * self.param_scale
    }

    fn matrix(&self, f: f64, theta: f64) -> Result<CharacteristicMatrix, DesignError> {
        let key = self.request.key;
        let mut rates = self.request.rates;
        let mut params = Params { mechanical: self.request.params, ..Params::paper() };
        if !key.set_param(&mut params, theta)? {
            key.set_rate(&mut rates, theta)?;
        }
        Ok(CharacteristicMatrix::new(&params.mechanical, f, rates)?)
    }

    /// The followed root at u from a guess, with its derivatives.
    fn state(&self, u: [f64; 2], guess: Complex64) -> Option<State> {
        let matrix = self.matrix(self.speed(u[0]), self.param(u[1])).ok()?;
        bump(&self.stats, |s| s.root_solves += 1);
        let s = follow_root(&matrix, guess)?;
        let derivatives = RootDerivatives::at(&matrix, s);
        if derivatives.ill_conditioned() {
            return None;
        }
        let ds = [
            derivatives.ds(Parameter::SpeedHz) * self.speed_scale,
            derivatives.ds(Parameter::Key(self.request.key)) * self.param_scale,
        ];
        Some(State { u, s, gradient: [ds[0].re, ds[1].re], ds })
    }

    fn guess(from: &State, u: [f64; 2]) -> Complex64 {
        from.s + from.ds[0] * (u[0] - from.u[0]) + from.ds[1] * (u[1] - from.u[1])
    }

    fn point(&self, state: &State) -> BoundaryPoint {
        let f = self.speed(state.u[0]);
        BoundaryPoint {
            param_value: self.param(state.u[1]),
            speed_hz: f,
            sigma_per_hz: state.gradient[0] / self.speed_scale,
            frequency_hz: state.s.im * f,
            s: state.s,
        }
    }

    /// The branch root of a certified strip solve at u, if any.
    fn labelled_root(&self, u: [f64; 2], hint: Option<Complex64>) -> Option<Complex64> {
        let matrix = self.matrix(self.speed(u[0]), self.param(u[1])).ok()?;
        bump(&self.stats, |s| s.strip_solves += 1);
        let hints: Vec<Complex64> = hint.into_iter().collect();
        let strip = solve_strip(
            &matrix,
            self.request.hot_spots,
            DEFAULT_SIGMA_RANGE,
            &hints,
            &RootOptions::default(),
        )
        .ok()?;
        if !strip.certified() {
            return None;
        }
        strip.branch(self.request.branch).map(|r| r.s)
    }

    /// Newton in one coordinate (`axis`: 0 speed, 1 parameter) to σ = 0,
    /// the other fixed.
    fn correct_along(&self, mut state: State, axis: usize) -> Option<State> {
        for _ in 0..30 {
            let g = state.gradient[axis];
            if g == 0.0 {
                return None;
            }
            let delta = -state.s.re / g;
            let mut u = state.u;
            u[axis] += delta;
            state = self.state(u, Self::guess(&state, u))?;
            if delta.abs() <= 1e-13 && state.s.re.abs() <= 1e-12 {
                return Some(state);
            }
        }
        (state.s.re.abs() <= 1e-11).then_some(state)
    }

    /// The critical speed near f at θ = `theta` from the root guess `s`.
    fn correct_speed(&self, f: f64, theta: f64, s: Complex64) -> Option<BoundaryPoint> {
        let u = [
            (f - self.request.speed_range_hz.0) / self.speed_scale,
            (theta - self.request.range.0) / self.param_scale,
        ];
        let start = self.state(u, s)?;
        self.correct_along(start, 0).map(|st| self.point(&st))
    }

    /// Seeds: on each slice, the σ sign changes of the labelled root along
    /// a scan of the speed, refined.
    fn seeds(&self, slices: &[f64]) -> Vec<(usize, State)> {
        let mut seeds = Vec::new();
        for (j, &y) in slices.iter().enumerate() {
            let mut previous: Option<State> = None;
            for k in 0..=SCAN_SPEEDS {
                let u = [k as f64 / SCAN_SPEEDS as f64, y];
                let current = self
                    .labelled_root(u, previous.map(|p| Self::guess(&p, u)))
                    .and_then(|s| self.state(u, s));
                if let (Some(a), Some(b)) = (previous, current)
                    && (a.s.re > 0.0) != (b.s.re > 0.0)
                {
                    // Interpolated start, then Newton along the speed.
                    let t = a.s.re / (a.s.re - b.s.re);
                    let u = [a.u[0] + t * (b.u[0] - a.u[0]), y];
                    let guess = a.s + (b.s - a.s) * t;
                    if let Some(seed) = self.state(u, guess).and_then(|st| self.correct_along(st, 0))
                        && seed.u[0] >= a.u[0] - 1e-9
                        && seed.u[0] <= b.u[0] + 1e-9
                    {
                        seeds.push((j, seed));
                    }
                }
                previous = current;
            }
        }
        seeds
    }

    fn trace(&self) -> Result<Boundary, DesignError> {
        let slices_y: Vec<f64> = (0..SEED_SLICES).map(|j| j as f64 / (SEED_SLICES - 1) as f64).collect();
        let seeds = self.seeds(&slices_y);
        let mut visited = vec![false; seeds.len()];
        let mut curves = Vec::new();
        for i in 0..seeds.len() {
            if visited[i] {
                continue;
            }
            visited[i] = true;
            let (forward, forward_end) = self.follow(seeds[i].1, 1.0, &seeds, &slices_y, &mut visited);
            let mut points: Vec<State> = Vec::new();
            let mut ends = [CurveEnd::Closed, forward_end];
            if forward_end != CurveEnd::Closed {
                let (backward, backward_end) = self.follow(seeds[i].1, -1.0, &seeds, &slices_y, &mut visited);
                points.extend(backward.into_iter().skip(1).rev());
                ends[0] = backward_end;
            }
            points.extend(forward);
            curves.push(BoundaryCurve { points: points.iter().map(|s| self.point(s)).collect(), ends });
        }
        let folds = curves.iter().flat_map(|c| self.folds(c)).collect();
        Ok(Boundary {
            curves,
            folds,
            slices: slices_y.iter().map(|&y| self.param(y)).collect(),
            stats: self.stats.get(),
        })
    }

    /// The unit tangent at a state, oriented by `sign` (+1: the parameter
    /// component of (−∂σ/∂θ, ∂σ/∂f) positive or, at a fold, the speed one).
    fn tangent(state: &State) -> [f64; 2] {
        let [gx, gy] = state.gradient;
        let norm = gx.hypot(gy);
        [-gy / norm, gx / norm]
    }

    /// Follows the curve from `start` in direction `sign` until it leaves
    /// the box, closes, or fails; marks the seeds it passes.
    fn follow(
        &self,
        start: State,
        sign: f64,
        seeds: &[(usize, State)],
        slices: &[f64],
        visited: &mut [bool],
    ) -> (Vec<State>, CurveEnd) {
        let mut points = vec![start];
        let mut current = start;
        let mut direction = Self::tangent(&start).map(|t| t * sign);
        let mut h = 0.25 * MAX_STEP;
        let mut since_check = 0;
        let mut travelled = 0.0;
        loop {
            if points.len() >= MAX_POINTS {
                return (points, CurveEnd::TooLong);
            }
            let predicted = [current.u[0] + h * direction[0], current.u[1] + h * direction[1]];
            let Some((next, iterations)) = self.corrector(&current, predicted, direction) else {
                bump(&self.stats, |s| s.rejected_steps += 1);
                h *= 0.5;
                if h < MIN_STEP {
                    return (points, CurveEnd::Stalled);
                }
                continue;
            };
            let mut tangent = Self::tangent(&next);
            if tangent[0] * direction[0] + tangent[1] * direction[1] < 0.0 {
                tangent = tangent.map(|t| -t);
            }
            let turn = (tangent[0] * direction[1] - tangent[1] * direction[0]).abs().asin();
            let root_move = (next.s - current.s).norm();
            if (turn > MAX_TURN || root_move > MAX_ROOT_MOVE) && h > MIN_STEP {
                bump(&self.stats, |s| s.rejected_steps += 1);
                h *= 0.5;
                continue;
            }
            bump(&self.stats, |s| s.steps += 1);
            // Leaving the box: end on its edge.
            let outside = |u: [f64; 2]| !(0.0..=1.0).contains(&u[0]) || !(0.0..=1.0).contains(&u[1]);
            if outside(next.u) {
                if let Some(edge) = self.exit_point(&current, &next) {
                    self.mark(&current, &edge, seeds, slices, visited);
                    points.push(edge);
                }
                return (points, CurveEnd::Box);
            }
            self.mark(&current, &next, seeds, slices, visited);
            let step = ((next.u[0] - current.u[0]).powi(2) + (next.u[1] - current.u[1]).powi(2)).sqrt();
            travelled += step;
            points.push(next);
            current = next;
            direction = tangent;
            // Back at the start: a closed curve.
            let to_start = ((current.u[0] - start.u[0]).powi(2) + (current.u[1] - start.u[1]).powi(2)).sqrt();
            if travelled > 4.0 * MAX_STEP && to_start < 1.5 * step.max(h) {
                points.push(start);
                return (points, CurveEnd::Closed);
            }
            since_check += 1;
            if since_check >= LABEL_CHECK_EVERY {
                since_check = 0;
                match self.labelled_root(current.u, Some(current.s)) {
                    Some(s) if (s - current.s).norm() <= 1e-7 * (1.0 + s.norm()) => {}
                    _ => {
                        // Keep the points up to the last agreeing check.
                        points.truncate(points.len().saturating_sub(LABEL_CHECK_EVERY));
                        return (points, CurveEnd::LabelLost);
                    }
                }
            }
            h = match iterations {
                0..=2 => (h * 1.5).min(MAX_STEP),
                3 => h,
                _ => h * 0.5,
            };
        }
    }

    /// Newton on {σ = 0, tᵀ(u − predicted) = 0}; the state and the
    /// iterations taken, or None when it does not converge.
    fn corrector(&self, from: &State, predicted: [f64; 2], t: [f64; 2]) -> Option<(State, usize)> {
        let mut state = self.state(predicted, Self::guess(from, predicted))?;
        for iteration in 1..=8 {
            let [gx, gy] = state.gradient;
            let residual =
                [state.s.re, t[0] * (state.u[0] - predicted[0]) + t[1] * (state.u[1] - predicted[1])];
            let det = gx * t[1] - gy * t[0];
            if det == 0.0 || !det.is_finite() {
                return None;
            }
            let delta = [
                -(residual[0] * t[1] - gy * residual[1]) / det,
                -(gx * residual[1] - residual[0] * t[0]) / det,
            ];
            let u = [state.u[0] + delta[0], state.u[1] + delta[1]];
            state = self.state(u, Self::guess(&state, u))?;
            if delta[0].hypot(delta[1]) <= 1e-12 && state.s.re.abs() <= 1e-12 {
                return Some((state, iteration));
            }
        }
        None
    }

    /// Where the segment from `inside` to `outside` leaves the box, on the
    /// curve: the crossed edge's coordinate fixed, Newton in the other.
    fn exit_point(&self, inside: &State, outside: &State) -> Option<State> {
        let mut best: Option<(f64, usize, f64)> = None;
        for axis in 0..2 {
            for bound in [0.0, 1.0] {
                let (a, b) = (inside.u[axis] - bound, outside.u[axis] - bound);
                if a * b < 0.0 || (b == 0.0 && a != 0.0) {
                    let t = a / (a - b);
                    if best.is_none_or(|(tb, _, _)| t < tb) {
                        best = Some((t, axis, bound));
                    }
                }
            }
        }
        let (t, axis, bound) = best?;
        let mut u =
            [inside.u[0] + t * (outside.u[0] - inside.u[0]), inside.u[1] + t * (outside.u[1] - inside.u[1])];
        u[axis] = bound;
        let start = self.state(u, Self::guess(inside, u))?;
        let other = 1 - axis;
        let end = self.correct_along(start, other)?;
        (0.0..=1.0).contains(&end.u[other]).then_some(end)
    }

    /// Marks the seeds on any slice the segment a → b crosses, near the
    /// crossing.
    fn mark(&self, a: &State, b: &State, seeds: &[(usize, State)], slices: &[f64], visited: &mut [bool]) {
        for (i, (j, seed)) in seeds.iter().enumerate() {
            let y = slices[*j];
            let (da, db) = (a.u[1] - y, b.u[1] - y);
            if visited[i] || da * db > 0.0 || da == db {
                continue;
            }
            let t = da / (da - db);
            let x = a.u[0] + t * (b.u[0] - a.u[0]);
            if (x - seed.u[0]).abs() <= 1e-3 && (seed.s - (a.s + (b.s - a.s) * t)).norm() <= 0.05 {
                visited[i] = true;
            }
        }
    }

    /// The folds of a curve: where ∂σ/∂f changes sign between two points,
    /// at the interpolated speed with θ corrected to σ = 0.
    fn folds(&self, curve: &BoundaryCurve) -> Vec<Fold> {
        curve
            .points
            .windows(2)
            .filter(|p| (p[0].sigma_per_hz > 0.0) != (p[1].sigma_per_hz > 0.0))
            .filter_map(|p| {
                let (a, b) = (&p[0], &p[1]);
                let t = a.sigma_per_hz / (a.sigma_per_hz - b.sigma_per_hz);
                let f = a.speed_hz + t * (b.speed_hz - a.speed_hz);
                let theta = a.param_value + t * (b.param_value - a.param_value);
                let u = [
                    (f - self.request.speed_range_hz.0) / self.speed_scale,
                    (theta - self.request.range.0) / self.param_scale,
                ];
                let state = self.state(u, a.s + (b.s - a.s) * t)?;
                let corrected = self.correct_along(state, 1)?;
                let point = self.point(&corrected);
                Some(Fold { param_value: point.param_value, speed_hz: point.speed_hz })
            })
            .collect()
    }
}
