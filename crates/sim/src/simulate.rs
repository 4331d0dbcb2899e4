//! Fixed-step Runge–Kutta–Gill integration of the delay equations (10)–(14).
//!
//! # The scheme
//! The ODE state is y = (x1, x2, x3, x1', x2', x3'), m and m/s. The face
//! expansions u_i, u_o are algebraic (Eqs. 13, 14): after every step they are
//! computed from the new state and the delayed values, and stored on a ring
//! buffer holding one revolution of samples per side.
//!
//! With h = T/M the delayed time of a grid point t_n − T is the grid point
//! n − M, so delayed values at the Runge–Kutta–Gill stages c = 0 and c = 1 are
//! stored samples, and only the two stages at c = ½ fall between samples:
//!
//! - **Values at half steps**: cubic (four-point Lagrange) interpolation,
//!   u(k + ½) ≈ (−u_{k−1} + 9u_k + 9u_{k+1} − u_{k+2})/16, error
//!   (3/128)·h⁴·u⁗: fourth order like the integrator, so the interpolation
//!   does not lower the order of the method.
//! - **Derivatives u'(t − T)**: centred differences of the history, fourth
//!   order, at grid points (u_{k−2} − 8u_{k−1} + 8u_{k+1} − u_{k+2})/(12h) and at
//!   half points (u_{k−1} − 27u_k + 27u_{k+1} − u_{k+2})/(24h) (the derivative
//!   of the same cubic). Centred stencils have a purely imaginary symbol, so
//!   they change the phase of the fed-back derivative but not its gain; a
//!   one-sided difference has a real part ∝ h·ω² that acts as extra feedback
//!   and biases the growth rate at first order in h. Measured at 41.39 Hz
//!   (growth 1.694 1/s): a backward difference adds +1.6e-3 1/s at M = 1111
//!   and +0.8e-3 1/s at M = 2219; second-order centred differences leave
//!   3e-6 relative at M = 1111; the fourth-order stencils change the growth
//!   by less than 1e-8 relative between M = 2219 and 2M.
//!
//! The stencils reach from the delayed sample n − M − 2 to n − M + 3, all in
//! the past when M ≥ 3 ([`crate::MIN_STEPS_PER_REV`] is 6); the ring
//! therefore holds M + 3 samples (one revolution plus the stencil's reach),
//! stored twice so that every stencil reads a contiguous slice. Before t = 0 the history is the constant of
//! [`crate::InitialState::history`]; the jump from it to u(0) is part of the
//! initial disturbance.

use judder_model::MechanicalParams;

use crate::config::{Plan, SimConfig};
use crate::{SimError, rkg};

/// The state of the caliper/disc and the face expansions at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Time t, s.
    pub time_s: f64,
    /// Displacements (x1, x2, x3), m.
    pub x: [f64; 3],
    /// Velocities (x1', x2', x3'), m/s.
    pub v: [f64; 3],
    /// Expansion of the inner face u_i, m.
    pub u_i: f64,
    /// Expansion of the outer face u_o, m.
    pub u_o: f64,
}

/// One row of the decimated waveform.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveformSample {
    /// Time t, s.
    pub time_s: f64,
    /// Displacements (x1, x2, x3), m.
    pub x: [f64; 3],
    /// Expansion of the inner face u_i, m.
    pub u_i: f64,
    /// Expansion of the outer face u_o, m.
    pub u_o: f64,
}

/// The face expansions over the last revolution of a run: the expansion
/// pattern around the disc at the end (sample j passed the pads at
/// `start_s + j·step_s`, at disc angle 360°·j/M from the point that passed
/// them at `start_s`).
#[derive(Debug, Clone, PartialEq)]
pub struct Revolution {
    /// Time of the first sample, s (the last sample is at the end of the run).
    pub start_s: f64,
    /// Sample spacing h, s.
    pub step_s: f64,
    /// Inner face expansion u_i, m, M samples.
    pub u_i: Vec<f64>,
    /// Outer face expansion u_o, m, M samples.
    pub u_o: Vec<f64>,
}

impl Revolution {
    /// Disc angle of sample j, degrees: 360·j/M.
    pub fn angle_deg(&self, j: usize) -> f64 {
        360.0 * j as f64 / self.u_i.len() as f64
    }
}

/// How far a run has got, reported once per revolution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Progress {
    /// Steps done.
    pub steps_done: usize,
    /// Steps of the whole run.
    pub steps_total: usize,
}

/// A finished simulation.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// The step plan that was run.
    pub plan: Plan,
    /// x1 at every step, t_k = k·h for k = 0..=steps, m.
    pub x1: Vec<f64>,
    /// Every `waveform_stride`-th step, starting at t = 0.
    pub waveform: Vec<WaveformSample>,
    /// Steps between two waveform rows.
    pub waveform_stride: usize,
    /// u_i and u_o over the last revolution, ending at the last step.
    pub last_revolution: Revolution,
    /// The state at the end of the run.
    pub final_state: State,
}

impl Run {
    /// Time of step k, s.
    pub fn time_s(&self, k: usize) -> f64 {
        k as f64 * self.plan.step_s
    }
}

/// Integrates Eqs. (10)–(14) with the Runge–Kutta–Gill method
/// (see the module documentation).
pub fn simulate(params: &MechanicalParams, config: &SimConfig) -> Result<Run, SimError> {
    simulate_with_progress(params, config, |_| {})
}

/// As [`simulate`], calling `progress` after every revolution and at the end.
pub fn simulate_with_progress(
    params: &MechanicalParams,
    config: &SimConfig,
    mut progress: impl FnMut(Progress),
) -> Result<Run, SimError> {
    let plan = config.plan(params)?;
    let system = System::new(params, config, &plan);
    let m = plan.steps_per_rev;
    let h = plan.step_s;
    let initial = &config.initial;
    let mut y = [initial.x[0], initial.x[1], initial.x[2], initial.v[0], initial.v[1], initial.v[2]];
    let mut history = History::new(m, initial.history);
    let u0 = system.expansion(&y, &system.delayed_at_grid(history.window(), 2));
    history.push(u0);

    let stride = (plan.steps + 1).div_ceil(config.waveform_rows).max(1);
    let mut x1 = Vec::with_capacity(plan.steps + 1);
    let mut waveform = Vec::with_capacity(plan.steps / stride + 1);
    x1.push(y[0]);
    waveform.push(WaveformSample { time_s: 0.0, x: [y[0], y[1], y[2]], u_i: u0[0], u_o: u0[1] });
    let mut u = u0;
    // Countdowns instead of k % stride and k % M: a division per step costs
    // as much as a quarter of the step.
    let (mut to_row, mut to_check) = (stride, m);
    for k in 1..=plan.steps {
        let w = history.window();
        let now = system.delayed_at_grid(w, 2);
        let half = system.delayed_at_half(w);
        let next = system.delayed_at_grid(w, 3);
        y = system.step(&y, [&now, &half, &half, &next]);
        u = system.expansion(&y, &next);
        history.push(u);
        x1.push(y[0]);
        to_row -= 1;
        if to_row == 0 {
            to_row = stride;
            waveform.push(WaveformSample {
                time_s: k as f64 * h,
                x: [y[0], y[1], y[2]],
                u_i: u[0],
                u_o: u[1],
            });
        }
        to_check -= 1;
        if to_check == 0 || k == plan.steps {
            to_check = m;
            if !(y.iter().chain(&u).all(|v| v.is_finite())) {
                return Err(SimError::NotFinite { time_s: k as f64 * h });
            }
            progress(Progress { steps_done: k, steps_total: plan.steps });
        }
    }
    let (u_i, u_o) = history.last_revolution();
    let last_revolution =
        Revolution { start_s: (plan.steps as f64 - (m - 1) as f64) * h, step_s: h, u_i, u_o };
    let final_state =
        State { time_s: plan.duration_s, x: [y[0], y[1], y[2]], v: [y[3], y[4], y[5]], u_i: u[0], u_o: u[1] };
    Ok(Run { plan, x1, waveform, waveform_stride: stride, last_revolution, final_state })
}

/// Delayed expansions, already multiplied by β: β·u(t − T) and β·u'(t − T),
/// m and m/s, inner and outer face.
#[derive(Debug, Clone, Copy)]
struct Delayed {
    u: [f64; 2],
    du: [f64; 2],
}

/// The coefficients of Eqs. (10)–(14) for one run.
struct System {
    p: MechanicalParams,
    inv_mass: [f64; 3],
    beta: f64,
    /// α·v, m/N (v per revolution, and the expansion is per revolution).
    alpha_v: f64,
    h: f64,
}

impl System {
    fn new(params: &MechanicalParams, config: &SimConfig, plan: &Plan) -> Self {
        Self {
            p: *params,
            inv_mass: [1.0 / params.m1, 1.0 / params.m2, 1.0 / params.m3],
            beta: config.rates.beta,
            alpha_v: config.rates.alpha * params.v,
            h: plan.step_s,
        }
    }

    /// Delayed values at the grid point `w[j]` of the window (j = 2: the
    /// delayed time of the step's start, j = 3: of its end).
    #[inline(always)]
    fn delayed_at_grid(&self, w: &[[f64; 2]], j: usize) -> Delayed {
        let scale = self.beta / (12.0 * self.h);
        let d = |s: usize| (w[j - 2][s] - 8.0 * w[j - 1][s] + 8.0 * w[j + 1][s] - w[j + 2][s]) * scale;
        Delayed { u: [self.beta * w[j][0], self.beta * w[j][1]], du: [d(0), d(1)] }
    }

    /// Delayed values half way between `w[2]` and `w[3]`.
    #[inline(always)]
    fn delayed_at_half(&self, w: &[[f64; 2]]) -> Delayed {
        let value = |s: usize| (-w[1][s] + 9.0 * (w[2][s] + w[3][s]) - w[4][s]) * (self.beta / 16.0);
        let slope =
            |s: usize| (w[1][s] - 27.0 * w[2][s] + 27.0 * w[3][s] - w[4][s]) * (self.beta / (24.0 * self.h));
        Delayed { u: [value(0), value(1)], du: [slope(0), slope(1)] }
    }

    /// Contact forces of the inner and outer pad, N: the braces of
    /// Eqs. (10) and (11), ci{x1' − x3' − βu_i'(t−T)} + ki{x1 − x3 − βu_i(t−T)}
    /// and co{x2' − x3' + βu_o'(t−T)} + ko{x2 − x3 + βu_o(t−T)}.
    #[inline(always)]
    fn contact_forces(&self, y: &[f64; 6], d: &Delayed) -> [f64; 2] {
        let p = &self.p;
        let inner = p.ci * (y[3] - y[5] - d.du[0]) + p.ki * (y[0] - y[2] - d.u[0]);
        let outer = p.co * (y[4] - y[5] + d.du[1]) + p.ko * (y[1] - y[2] + d.u[1]);
        [inner, outer]
    }

    /// y' of Eqs. (10)–(12).
    #[inline(always)]
    fn rhs(&self, y: &[f64; 6], d: &Delayed) -> [f64; 6] {
        let p = &self.p;
        let [fi, fo] = self.contact_forces(y, d);
        let bridge = p.c2 * (y[3] - y[4]) + p.k2 * (y[0] - y[1]);
        let a1 = (-p.c1 * y[3] - p.k1 * y[0] - fi - bridge) * self.inv_mass[0];
        let a2 = (-fo + bridge) * self.inv_mass[1];
        let a3 = (-p.c3 * y[5] - p.k3 * y[2] + fi + fo) * self.inv_mass[2];
        [y[3], y[4], y[5], a1, a2, a3]
    }

    /// Expansions (u_i, u_o) of Eqs. (13), (14) at the state y.
    #[inline(always)]
    fn expansion(&self, y: &[f64; 6], d: &Delayed) -> [f64; 2] {
        let [fi, fo] = self.contact_forces(y, d);
        [d.u[0] - self.alpha_v * fi, d.u[1] + self.alpha_v * fo]
    }

    /// One Runge–Kutta–Gill step with the delayed values of the four stages.
    #[inline(always)]
    fn step(&self, y: &[f64; 6], delayed: [&Delayed; 4]) -> [f64; 6] {
        let h = self.h;
        let stage = |k: &[[f64; 6]], j: usize| -> [f64; 6] {
            std::array::from_fn(|i| y[i] + h * (0..j).map(|l| rkg::A[j][l] * k[l][i]).sum::<f64>())
        };
        let mut k = [[0.0; 6]; 4];
        for j in 0..4 {
            let yj = stage(&k, j);
            k[j] = self.rhs(&yj, delayed[j]);
        }
        std::array::from_fn(|i| y[i] + h * (0..4).map(|j| rkg::B[j] * k[j][i]).sum::<f64>())
    }
}

/// The ring buffer of (u_i, u_o): M + 3 samples, stored twice so that the
/// six-sample stencil window starting at the oldest sample is contiguous.
struct History {
    len: usize,
    buffer: Vec<[f64; 2]>,
    /// Slot of the oldest sample, which the next push overwrites.
    next: usize,
}

impl History {
    fn new(steps_per_rev: usize, before: [f64; 2]) -> Self {
        let len = steps_per_rev + 3;
        Self { len, buffer: vec![before; 2 * len], next: 0 }
    }

    /// Samples n − M − 2 ..= n − M + 3 when the newest sample is n.
    #[inline(always)]
    fn window(&self) -> &[[f64; 2]] {
        &self.buffer[self.next..self.next + 6]
    }

    #[inline(always)]
    fn push(&mut self, u: [f64; 2]) {
        self.buffer[self.next] = u;
        self.buffer[self.next + self.len] = u;
        self.next += 1;
        if self.next == self.len {
            self.next = 0;
        }
    }

    /// The newest M samples, oldest first.
    fn last_revolution(&self) -> (Vec<f64>, Vec<f64>) {
        let m = self.len - 3;
        // The newest sample is in slot next − 1; the oldest of the last M
        // is M − 1 slots before it, i.e. next + 3 (mod len).
        let start = self.next + 3;
        let samples = (0..m).map(|j| self.buffer[(start + j) % self.len]);
        samples.map(|u| (u[0], u[1])).unzip()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ring_buffer_window_and_last_revolution() {
        let m = 7;
        let mut history = History::new(m, [-1.0, -2.0]);
        // Push samples 0..=20: u_k = (k, 10k).
        for k in 0..=20 {
            if k >= m + 3 {
                // Newest is k − 1: window starts at (k − 1) − M − 2.
                let start = (k - 1 - m - 2) as f64;
                let w = history.window();
                for (j, s) in w.iter().enumerate() {
                    assert_eq!(s[0], start + j as f64);
                    assert_eq!(s[1], 10.0 * (start + j as f64));
                }
            }
            history.push([k as f64, 10.0 * k as f64]);
        }
        let (ui, uo) = history.last_revolution();
        assert_eq!(ui, (14..=20).map(|k| k as f64).collect::<Vec<_>>());
        assert_eq!(uo, (14..=20).map(|k| 10.0 * k as f64).collect::<Vec<_>>());
    }

    #[test]
    fn window_before_t0_is_the_initial_history() {
        let mut history = History::new(6, [3.0, 4.0]);
        history.push([0.5, 0.25]);
        assert!(history.window().iter().all(|s| *s == [3.0, 4.0]));
    }

    /// The stencils are exact for cubics (interpolation, half-point slope)
    /// and quartics (grid-point slope).
    #[test]
    fn stencils_are_exact_for_low_degree_polynomials() {
        let params = MechanicalParams::paper();
        let config = SimConfig::new(41.39, 1.0);
        let plan = config.plan(&params).unwrap();
        let system = System::new(&params, &config, &plan);
        let h = plan.step_s;
        let cubic = |t: f64| 1.0 + 2.0 * t - 3.0 * t * t + 0.5 * t * t * t;
        let dcubic = |t: f64| 2.0 - 6.0 * t + 1.5 * t * t;
        let quartic = |t: f64| t.powi(4) - t;
        let dquartic = |t: f64| 4.0 * t.powi(3) - 1.0;
        // Samples at t = (j − 2)·H with H = 1000·h: the stencils divide by h,
        // so their slopes come out 1000 times too large.
        let scale = 1e3;
        let w: Vec<[f64; 2]> = (0..6)
            .map(|j| {
                let t = (j as f64 - 2.0) * h * scale;
                [cubic(t), quartic(t)]
            })
            .collect();
        let half = system.delayed_at_half(&w);
        let t_half = 0.5 * h * scale;
        assert!((half.u[0] - cubic(t_half)).abs() < 1e-12);
        assert!((half.du[0] / scale - dcubic(t_half)).abs() < 1e-9);
        for j in [2, 3] {
            let t = (j as f64 - 2.0) * h * scale;
            let grid = system.delayed_at_grid(&w, j);
            assert_eq!(grid.u[1], quartic(t));
            assert!((grid.du[1] / scale - dquartic(t)).abs() < 1e-9, "{j}");
        }
    }
}
