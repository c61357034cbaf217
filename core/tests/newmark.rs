//! Verification of the generic Newmark-β / Newton–Raphson stepper
//! (`rotorbed_core::stepper`) against results derived here, independently of
//! the stepper's code:
//!
//! * closed-form responses of the damped single-DOF oscillator, both the
//!   continuous one and the *exact discrete* one of the trapezoidal rule
//!   (average acceleration is the trapezoidal rule on `(u, u̇)`, whose
//!   amplification factor is `z = (1 + hλ/2)/(1 − hλ/2)`);
//! * the second-order convergence of the scheme;
//! * conservation of `½u̇ᵀMu̇ + ½uᵀKu` by average acceleration for undamped
//!   linear systems, gyroscopic or not, and the exact discrete energy balance
//!   of a Duffing oscillator;
//! * the augmented-Lagrange loop on a unilateral wall;
//! * forward/backward whirl of a rigid spinning disc and the static fixed
//!   point of the `Ω̇ G` term;
//! * general β, γ against the textbook predictor–corrector form of Newmark's
//!   method (a different algebraic route to the same recurrence).
//!
//! Run with `--nocapture` to see the measured errors and counters.
use std::f64::consts::TAU;

use nalgebra::{Complex, SMatrix, SVector};
use rotorbed_core::linalg::Lu;
use rotorbed_core::stepper::{
    Kinematics, LinearDynamics, Newmark, NewmarkError, NonlinearForce, NonlinearLoad, StepOperator, StepStats,
};

type C64 = Complex<f64>;

const AVERAGE: Newmark = Newmark::AVERAGE_ACCELERATION;

/// `MULTIPLIER_MAX_PASSES` of the stepper (the constant is not re-exported
/// from the private `stepper::newmark` module).
const MULTIPLIER_MAX_PASSES: u32 = 20;

// ---------------------------------------------------------------------------
// Loads
// ---------------------------------------------------------------------------

fn zero_force<const NL: usize>() -> NonlinearForce<NL> {
    NonlinearForce { force: SVector::zeros(), d_position: SMatrix::zeros(), d_velocity: SMatrix::zeros() }
}

/// No nonlinear force at all: the step is the purely linear solve.
struct NoLoad;

impl<const NL: usize> NonlinearLoad<NL> for NoLoad {
    fn evaluate(&self, _: &SVector<f64, NL>, _: &SVector<f64, NL>, _: f64, _: f64) -> NonlinearForce<NL> {
        zero_force()
    }
}

/// *Linear* springs and dashpots handed to the stepper through the
/// nonlinear-load interface, so that the Newton path (the `NL × NL`
/// Schur-complement solve, `w(q)` and the `a₁ ∂f/∂w` tangent) is exercised on
/// a problem whose answer is known. Springs `ground[i]` and dashpots
/// `dashpots[i]` tie coordinate `i` to the ground; `coupling` ties
/// coordinates 0 and 1 (needs `NL ≥ 2`). The supplied tangents are the exact
/// ones times `tangent` (1: exact, 0: deliberately wrong).
#[derive(Clone, Copy)]
struct Springs<const NL: usize> {
    ground: [f64; NL],
    dashpots: [f64; NL],
    coupling: f64,
    tangent: f64,
}

impl<const NL: usize> Springs<NL> {
    fn stiffness(&self) -> SMatrix<f64, NL, NL> {
        let mut k = SMatrix::<f64, NL, NL>::zeros();
        for i in 0..NL {
            k[(i, i)] = self.ground[i];
        }
        if self.coupling != 0.0 {
            assert!(NL >= 2, "a coupling spring needs two nonlinear coordinates");
            k[(0, 0)] += self.coupling;
            k[(1, 1)] += self.coupling;
            k[(0, 1)] -= self.coupling;
            k[(1, 0)] -= self.coupling;
        }
        k
    }
    fn damping(&self) -> SMatrix<f64, NL, NL> {
        SMatrix::from_diagonal(&SVector::from(self.dashpots))
    }
    fn potential(&self, q: &SVector<f64, NL>) -> f64 {
        0.5 * q.dot(&(self.stiffness() * q))
    }
}

impl<const NL: usize> NonlinearLoad<NL> for Springs<NL> {
    fn evaluate(&self, q: &SVector<f64, NL>, w: &SVector<f64, NL>, _: f64, _: f64) -> NonlinearForce<NL> {
        let (k, c) = (self.stiffness(), self.damping());
        NonlinearForce { force: -(k * q) - c * w, d_position: -k * self.tangent, d_velocity: -c * self.tangent }
    }
}

/// Cubic (Duffing) spring `f = −k₃ q³` on coordinate 0, potential `k₃q⁴/4`;
/// the supplied tangent is `−3k₃q²` times `tangent`.
#[derive(Clone, Copy)]
struct Cubic {
    k3: f64,
    tangent: f64,
}

impl Cubic {
    fn potential(&self, q: f64) -> f64 {
        0.25 * self.k3 * q.powi(4)
    }
}

impl NonlinearLoad<1> for Cubic {
    fn evaluate(&self, q: &SVector<f64, 1>, _: &SVector<f64, 1>, _: f64, _: f64) -> NonlinearForce<1> {
        let x = q[0];
        NonlinearForce {
            force: SVector::from([-self.k3 * x * x * x]),
            d_position: SMatrix::from([[-3.0 * self.k3 * x * x * self.tangent]]),
            d_velocity: SMatrix::zeros(),
        }
    }
}

/// How the wall updates its multiplier.
#[derive(Clone, Copy, Debug)]
enum MultiplierRule {
    /// `λ ← max(0, λ + δ/(nᵀCn))` with the step's compliance `C` (the
    /// scheme of `RotorLoad::update_multiplier` in `simulator.rs`).
    Compliance,
    /// The paper's `λ ← max(0, λ + k_p δ)`.
    Plain,
}

/// A unilateral wall at `q = 0` (normal `n = +1`): penetration `δ = q`,
/// normal force `F_n = max(0, k_p δ + λ)`, force on the mass `−F_n`,
/// tolerance `ζ` on `|δ|` (the same law as `Rub::contact`).
#[derive(Clone, Copy, Debug)]
struct Wall {
    stiffness: f64,
    tolerance: f64,
    rule: MultiplierRule,
}

impl NonlinearLoad<1> for Wall {
    fn evaluate(&self, q: &SVector<f64, 1>, _: &SVector<f64, 1>, _: f64, lambda: f64) -> NonlinearForce<1> {
        let normal = (self.stiffness * q[0] + lambda).max(0.0);
        let k = if normal > 0.0 { self.stiffness } else { 0.0 };
        NonlinearForce {
            force: SVector::from([-normal]),
            d_position: SMatrix::from([[-k]]),
            d_velocity: SMatrix::zeros(),
        }
    }
    fn update_multiplier(
        &self,
        q: &SVector<f64, 1>,
        lambda: f64,
        _: u32,
        compliance: impl FnOnce() -> SMatrix<f64, 1, 1>,
    ) -> Option<f64> {
        let delta = q[0];
        let normal = (self.stiffness * delta + lambda).max(0.0);
        if normal <= 0.0 {
            return (lambda != 0.0).then_some(0.0);
        }
        if delta.abs() < self.tolerance {
            return None;
        }
        let stiffness = match self.rule {
            MultiplierRule::Compliance => {
                // As in `RotorLoad`: fall back on `k_p` if the stepper
                // hands a non-positive (e.g. zero for a singular Jacobian) compliance.
                let c = compliance()[(0, 0)];
                if c > 0.0 {
                    1.0 / c
                } else {
                    self.stiffness
                }
            }
            MultiplierRule::Plain => self.stiffness,
        };
        Some((lambda + stiffness * delta).max(0.0))
    }
}

// ---------------------------------------------------------------------------
// Driver
// ---------------------------------------------------------------------------

/// States `0..=steps`, the counters of each step and the multiplier after it.
struct Trajectory<const N: usize> {
    states: Vec<Kinematics<N>>,
    stats: Vec<StepStats>,
    lambdas: Vec<f64>,
}

impl<const N: usize> Trajectory<N> {
    fn newton_iterations(&self) -> u32 {
        self.stats.iter().map(|s| s.newton_iterations).sum()
    }
    fn max_newton_iterations(&self) -> u32 {
        self.stats.iter().map(|s| s.newton_iterations).max().unwrap_or(0)
    }
}

/// Integrates `steps` steps of `h` at constant speed `speed` (and the
/// operator's `Ω̇ = accel`), with `f_ext(t)` evaluated at the end of each step.
#[allow(clippy::too_many_arguments)]
fn integrate<const N: usize, const NL: usize, L: NonlinearLoad<NL>>(
    dynamics: &LinearDynamics<N>,
    scheme: Newmark,
    h: f64,
    speed: f64,
    accel: f64,
    load: &L,
    start: Kinematics<N>,
    lambda0: f64,
    steps: usize,
    f_ext: impl Fn(f64) -> SVector<f64, N>,
) -> Trajectory<N> {
    let operator = StepOperator::new(dynamics, scheme, h, speed, accel).expect("regular step operator");
    assert!(operator.is_for(h, speed, accel));
    let mut trajectory = Trajectory { states: vec![start], stats: Vec::new(), lambdas: Vec::new() };
    let mut lambda = lambda0;
    for n in 0..steps {
        let t = (n + 1) as f64 * h;
        let state = trajectory.states[n];
        let (next, stats) = scheme
            .step(dynamics, &operator, load, &state, &f_ext(t), h, speed, &mut lambda)
            .unwrap_or_else(|e| panic!("step {} failed: {e:?}", n + 1));
        trajectory.states.push(next);
        trajectory.stats.push(stats);
        trajectory.lambdas.push(lambda);
    }
    trajectory
}

/// The state at `(u, v)` with the acceleration that satisfies the equations
/// of motion (the stepper takes the acceleration as given).
#[allow(clippy::too_many_arguments)]
fn consistent<const N: usize, const NL: usize, L: NonlinearLoad<NL>>(
    dynamics: &LinearDynamics<N>,
    load: &L,
    speed: f64,
    accel: f64,
    u: SVector<f64, N>,
    v: SVector<f64, N>,
    f: SVector<f64, N>,
    lambda: f64,
) -> Kinematics<N> {
    let d = dynamics;
    let mut rhs = f - (d.damping + d.gyroscopic * speed) * v - (d.stiffness + d.gyroscopic * accel) * u;
    let q: SVector<f64, NL> = u.fixed_rows::<NL>(0).into_owned();
    let w: SVector<f64, NL> = v.fixed_rows::<NL>(0).into_owned();
    let fnl = load.evaluate(&q, &w, speed, lambda).force;
    for i in 0..NL {
        rhs[i] += fnl[i];
    }
    Kinematics { displacement: u, velocity: v, acceleration: Lu::new(d.mass).unwrap().solve(&rhs) }
}

fn scalar(x: f64) -> SVector<f64, 1> {
    SVector::from([x])
}

fn matrix1(x: f64) -> SMatrix<f64, 1, 1> {
    SMatrix::from([[x]])
}

// ---------------------------------------------------------------------------
// The single-DOF oscillator m ü + c u̇ + k u = F₀ cos(Ω_f t)
// ---------------------------------------------------------------------------

#[derive(Clone, Copy, Debug)]
struct Oscillator {
    m: f64,
    c: f64,
    k: f64,
}

/// `F₀ cos(Ω_f t)`.
#[derive(Clone, Copy, Debug)]
struct Harmonic {
    amplitude: f64,
    frequency: f64,
}

impl Harmonic {
    const NONE: Self = Self { amplitude: 0.0, frequency: 0.0 };
    fn at(&self, t: f64) -> f64 {
        self.amplitude * (self.frequency * t).cos()
    }
}

impl Oscillator {
    fn omega(&self) -> f64 {
        (self.k / self.m).sqrt()
    }
    /// `λ = −ζω + iω√(1−ζ²)` (under-damped), `|λ| = ω`.
    fn eigenvalue(&self) -> C64 {
        let w = self.omega();
        let zeta = self.c / (2.0 * (self.k * self.m).sqrt());
        assert!(zeta < 1.0);
        C64::new(-zeta * w, w * (1.0 - zeta * zeta).sqrt())
    }
    /// `1/(k − mΩ² + icΩ)`.
    fn receptance(&self, w: f64) -> C64 {
        C64::new(1.0, 0.0) / C64::new(self.k - self.m * w * w, self.c * w)
    }
    /// `d/dΩ` of the receptance.
    fn receptance_slope(&self, w: f64) -> C64 {
        let r = self.receptance(w);
        -r * r * C64::new(-2.0 * self.m * w, self.c)
    }
    /// The `c` of the free response `u = 2 Re(c e^{λt})` (eigenvectors
    /// `(1, λ)`) with `u(0) = u0`, `u̇(0) = v0`.
    fn free_coefficient(&self, u0: f64, v0: f64) -> C64 {
        let l = self.eigenvalue();
        let p = 0.5 * u0;
        C64::new(p, (p * l.re - 0.5 * v0) / l.im)
    }
    /// Exact `u(t)` from `u(0) = u0`, `u̇(0) = v0`: steady state
    /// `Re(F₀ H(Ω_f) e^{iΩ_f t})` plus the free response that fixes the
    /// initial conditions.
    fn exact(&self, load: Harmonic, u0: f64, v0: f64, t: f64) -> f64 {
        let x = self.receptance(load.frequency) * load.amplitude;
        let c = self.free_coefficient(u0 - x.re, v0 + load.frequency * x.im);
        2.0 * (c * (self.eigenvalue() * t).exp()).re + (x * C64::new(0.0, load.frequency * t).exp()).re
    }
    /// Exact `u_n` of the trapezoidal rule (= Newmark average acceleration
    /// with the load at the end of each step). Free part: the rule keeps
    /// the eigenvectors and maps `e^{λh}` to `z = (1 + hλ/2)/(1 − hλ/2)`.
    /// Forced part: `x_n = X e^{iΩ_f t_n}` solves the recurrence when
    /// `iΩ̃ X = A X + b F₀` with `Ω̃ = (2/h) tan(Ω_f h/2)`, i.e. the continuous
    /// steady state at the shifted frequency `Ω̃`, sampled at `Ω_f t_n`.
    fn trapezoidal(&self, load: Harmonic, u0: f64, v0: f64, h: f64, n: usize) -> f64 {
        let shifted = 2.0 / h * (0.5 * load.frequency * h).tan();
        let x = self.receptance(shifted) * load.amplitude;
        let c = self.free_coefficient(u0 - x.re, v0 + shifted * x.im);
        let hl = self.eigenvalue() * (0.5 * h);
        let z = (C64::new(1.0, 0.0) + hl) / (C64::new(1.0, 0.0) - hl);
        let zn = C64::from_polar(z.norm().powi(n as i32), n as f64 * z.arg());
        2.0 * (c * zn).re + (x * C64::new(0.0, load.frequency * n as f64 * h).exp()).re
    }
    /// A priori bound of `max |u_n − u(t_n)|` for `t_n ≤ t_end` from the
    /// Newmark frequency error: the trapezoidal rule integrates each mode
    /// with `λ̃ = ln z / h = λ(1 − (λh)²/12 + …)`, so a free mode of size
    /// `2|c|` is off by at most `2|c| |λ| t (|λ|h)²/12` (the decay only helps),
    /// and the forced mode is `H(Ω̃)` instead of `H(Ω_f)` with
    /// `Ω̃ − Ω_f ≈ Ω_f(Ω_f h)²/12`; that amplitude error also seeds a transient of
    /// comparable size, hence its factor 3. 10 % margin for the
    /// higher-order terms.
    fn error_bound(&self, load: Harmonic, u0: f64, v0: f64, h: f64, t_end: f64) -> f64 {
        let w = self.omega();
        let x = self.receptance(load.frequency) * load.amplitude;
        let c = self.free_coefficient(u0 - x.re, v0 + load.frequency * x.im);
        let free = 2.0 * c.norm() * w * t_end * (w * h).powi(2) / 12.0;
        let wf = load.frequency;
        let dw = wf * (wf * h).powi(2) / 12.0;
        let forced = 3.0 * load.amplitude * (self.receptance_slope(wf).norm() + self.receptance(wf).norm()) * dw;
        1.1 * (free + forced)
    }
}

/// How the oscillator's `k` and `c` are handed to the stepper.
#[derive(Clone, Copy, Debug)]
enum Split {
    /// All in `K` and `C`, with a zero nonlinear load.
    Linear,
    /// 40 % of `k` as a spring in the nonlinear load (Newton path).
    Spring,
    /// 40 % of `k` and 50 % of `c` in the nonlinear load (Newton path with
    /// the velocity tangent `a₁ ∂f/∂w`).
    SpringAndDashpot,
}

const SPLITS: [Split; 3] = [Split::Linear, Split::Spring, Split::SpringAndDashpot];

struct SdofRun {
    displacements: Vec<f64>,
    newton_iterations: u32,
    max_newton_iterations: u32,
}

/// Simulates the oscillator for `steps` steps from `(u0, v0)`.
fn simulate_sdof(
    o: Oscillator,
    split: Split,
    scheme: Newmark,
    load: Harmonic,
    (u0, v0): (f64, f64),
    h: f64,
    steps: usize,
) -> SdofRun {
    let (kn, cn) = match split {
        Split::Linear => (0.0, 0.0),
        Split::Spring => (0.4 * o.k, 0.0),
        Split::SpringAndDashpot => (0.4 * o.k, 0.5 * o.c),
    };
    let springs = Springs::<1> { ground: [kn], dashpots: [cn], coupling: 0.0, tangent: 1.0 };
    let dynamics = LinearDynamics {
        mass: matrix1(o.m),
        damping: matrix1(o.c - cn),
        gyroscopic: matrix1(0.0),
        stiffness: matrix1(o.k - kn),
    };
    let start = consistent(&dynamics, &springs, 0.0, 0.0, scalar(u0), scalar(v0), scalar(load.at(0.0)), 0.0);
    let run = integrate(&dynamics, scheme, h, 0.0, 0.0, &springs, start, 0.0, steps, |t| scalar(load.at(t)));
    SdofRun {
        displacements: run.states.iter().map(|s| s.displacement[0]).collect(),
        newton_iterations: run.newton_iterations(),
        max_newton_iterations: run.max_newton_iterations(),
    }
}

/// `T = 1 s`, 5 % damping.
const OSCILLATOR: Oscillator = Oscillator { m: 1.0, c: 2.0 * 0.05 * TAU, k: TAU * TAU };
/// Static deflection 1, away from resonance (Ω_f = 0.6 ω).
const FORCING: Harmonic = Harmonic { amplitude: TAU * TAU, frequency: 0.6 * TAU };

/// Max over the run of `|u_n − u(t_n)|` against the continuous solution and
/// the exact discrete one, and the response amplitude.
fn sdof_errors(run: &SdofRun, o: Oscillator, load: Harmonic, (u0, v0): (f64, f64), h: f64) -> (f64, f64, f64) {
    let (mut continuous, mut discrete, mut amplitude) = (0.0f64, 0.0f64, 0.0f64);
    for (n, &u) in run.displacements.iter().enumerate() {
        let exact = o.exact(load, u0, v0, n as f64 * h);
        continuous = continuous.max((u - exact).abs());
        discrete = discrete.max((u - o.trapezoidal(load, u0, v0, h, n)).abs());
        amplitude = amplitude.max(exact.abs());
    }
    (continuous, discrete, amplitude)
}

/// **Damped free vibration** `u(0) = 1`, `u̇(0) = 0`, ζ = 0.05, `h = T/200`,
/// two periods, with the oscillator given to the stepper as plain `K, C`,
/// with 40 % of `k` as a spring in the nonlinear load, and with also half of
/// `c` as a dashpot in the load.
///
/// Proves: (i) the stepper *is* the trapezoidal rule — it reproduces the
/// exact discrete solution `u_n = 2 Re(c zⁿ)`, `z = (1 + hλ/2)/(1 − hλ/2)`,
/// to 1e-10, and with the linear load and its exact tangents Newton takes
/// exactly 2 iterations per step (solve, confirm); (ii) the error against the exact
/// `u = e^{−ζωt}(cos ω_d t + ζω/ω_d sin ω_d t)` is within the a priori bound
/// `2|c| ω t (ωh)²/12` (≈ 1e-3 of the amplitude); a sign error or a wrong
/// coefficient gives O(1) errors.
#[test]
fn damped_free_vibration_matches_closed_form() {
    let (o, h, steps, ic) = (OSCILLATOR, 1.0 / 200.0, 400, (1.0, 0.0));
    let bound = o.error_bound(Harmonic::NONE, ic.0, ic.1, h, steps as f64 * h);
    for split in SPLITS {
        let run = simulate_sdof(o, split, AVERAGE, Harmonic::NONE, ic, h, steps);
        let (continuous, discrete, amplitude) = sdof_errors(&run, o, Harmonic::NONE, ic, h);
        println!(
            "free {split:?}: max error vs exact {continuous:.3e} (bound {bound:.3e}, relative {:.3e}), \
             vs exact trapezoidal {discrete:.3e}; Newton iterations {} (max {} per step)",
            continuous / amplitude,
            run.newton_iterations,
            run.max_newton_iterations
        );
        assert!(discrete < 1e-10 * amplitude, "{split:?}: not the trapezoidal rule: {discrete:e}");
        assert!(continuous < bound, "{split:?}: error {continuous:e} above the bound {bound:e}");
        assert!(continuous < 1.2e-3 * amplitude, "{split:?}: {continuous:e}");
        // Linear load, exact tangents: Newton solves in one iteration and
        // confirms in the second (a mis-assembled `∂g/∂q` needs more).
        assert_eq!(run.max_newton_iterations, 2, "{split:?}");
    }
}

/// **Harmonically forced response** from rest, `F₀ cos(0.6 ω t)` evaluated at
/// the end of each step, ζ = 0.05, `h = T/200`, two periods, the three ways
/// of handing the oscillator to the stepper.
///
/// Analytic result: `u = Re(F₀ H(Ω_f) e^{iΩ_f t}) + 2 Re(c e^{λt})`,
/// `H(Ω) = 1/(k − mΩ² + icΩ)`, `c` fixed by `u(0) = u̇(0) = 0`; and the exact
/// discrete solution with `Ω̃ = (2/h) tan(Ω_f h/2)` in `H`. Proves that the load
/// enters at the end of the step and with the right sign and scale.
#[test]
fn forced_response_matches_closed_form() {
    let (o, h, steps, ic) = (OSCILLATOR, 1.0 / 200.0, 400, (0.0, 0.0));
    let bound = o.error_bound(FORCING, ic.0, ic.1, h, steps as f64 * h);
    for split in SPLITS {
        let run = simulate_sdof(o, split, AVERAGE, FORCING, ic, h, steps);
        let (continuous, discrete, amplitude) = sdof_errors(&run, o, FORCING, ic, h);
        println!(
            "forced {split:?}: max error vs exact {continuous:.3e} (bound {bound:.3e}, relative {:.3e}, \
             amplitude {amplitude:.3}), vs exact trapezoidal {discrete:.3e}; Newton iterations {}",
            continuous / amplitude,
            run.newton_iterations
        );
        assert!(discrete < 1e-10 * amplitude, "{split:?}: not the trapezoidal rule: {discrete:e}");
        assert!(continuous < bound, "{split:?}: error {continuous:e} above the bound {bound:e}");
        assert!(continuous < 1e-3 * amplitude, "{split:?}: {continuous:e}");
        assert_eq!(run.max_newton_iterations, 2, "{split:?}");
    }
}

/// **Second-order convergence**: the forced response over two periods at
/// `h = T/100, T/200, T/400`; the max error against the closed form falls by
/// 4 per halving (Newmark average acceleration is second order), so the
/// observed order `log₂(e_h/e_{h/2})` is in [1.9, 2.1]. A first-order slip
/// (e.g. the load taken at the start of the step, or a wrong `a₃`/`a₅`) gives 1.
#[test]
fn average_acceleration_is_second_order() {
    let (o, ic, t_end) = (OSCILLATOR, (0.0, 0.0), 2.0);
    for split in [Split::Linear, Split::SpringAndDashpot] {
        let errors: Vec<f64> = [100, 200, 400]
            .iter()
            .map(|&per_period| {
                let h = 1.0 / per_period as f64;
                let steps = (t_end / h).round() as usize;
                let run = simulate_sdof(o, split, AVERAGE, FORCING, ic, h, steps);
                sdof_errors(&run, o, FORCING, ic, h).0
            })
            .collect();
        let orders: Vec<f64> = errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
        println!(
            "convergence {split:?}: errors {:.3e} {:.3e} {:.3e}, observed orders {orders:.4?}",
            errors[0], errors[1], errors[2]
        );
        for p in orders {
            assert!((1.9..=2.1).contains(&p), "{split:?}: observed order {p}");
        }
    }
}

// ---------------------------------------------------------------------------
// Energy
// ---------------------------------------------------------------------------

/// A 4-mass chain: spring `springs[0]` from the ground to mass 0,
/// `springs[i]` between masses `i−1` and `i`.
fn chain(masses: [f64; 4], springs: [f64; 4]) -> (SMatrix<f64, 4, 4>, SMatrix<f64, 4, 4>) {
    let mut k = SMatrix::<f64, 4, 4>::zeros();
    k[(0, 0)] += springs[0];
    for i in 1..4 {
        let s = springs[i];
        k[(i - 1, i - 1)] += s;
        k[(i, i)] += s;
        k[(i - 1, i)] -= s;
        k[(i, i - 1)] -= s;
    }
    (SMatrix::from_diagonal(&SVector::from(masses)), k)
}

/// A skew-symmetric "gyroscopic" matrix coupling all four coordinates.
fn skew4(g: f64) -> SMatrix<f64, 4, 4> {
    let upper = [(0, 1, 1.0), (2, 3, 0.5), (0, 2, 0.3), (1, 3, -0.7), (0, 3, 0.2)];
    let mut m = SMatrix::<f64, 4, 4>::zeros();
    for (i, j, v) in upper {
        m[(i, j)] = g * v;
        m[(j, i)] = -g * v;
    }
    m
}

const MASSES: [f64; 4] = [1.0, 2.0, 1.5, 0.5];
const CHAIN_SPRINGS: [f64; 4] = [100.0, 50.0, 80.0, 30.0];

/// Max relative deviation of `½u̇ᵀMu̇ + ½uᵀKu + V_nl(q)` from its initial
/// value over `steps` undamped steps at constant `speed`.
fn energy_drift<const NL: usize>(
    dynamics: &LinearDynamics<4>,
    speed: f64,
    load: &Springs<NL>,
    h: f64,
    steps: usize,
) -> (f64, Trajectory<4>) {
    let u = SVector::<f64, 4>::new(0.1, -0.2, 0.3, 0.05);
    let v = SVector::<f64, 4>::new(0.0, 1.0, 0.0, -0.5);
    let start = consistent(dynamics, load, speed, 0.0, u, v, SVector::zeros(), 0.0);
    let run = integrate(dynamics, AVERAGE, h, speed, 0.0, load, start, 0.0, steps, |_| SVector::zeros());
    let energy = |k: &Kinematics<4>| {
        let q: SVector<f64, NL> = k.displacement.fixed_rows::<NL>(0).into_owned();
        0.5 * k.velocity.dot(&(dynamics.mass * k.velocity))
            + 0.5 * k.displacement.dot(&(dynamics.stiffness * k.displacement))
            + load.potential(&q)
    };
    let e0 = energy(&run.states[0]);
    let drift = run.states.iter().map(|k| ((energy(k) - e0) / e0).abs()).fold(0.0, f64::max);
    (drift, run)
}

/// **Energy conservation, undamped linear 4-DOF chain**, 10⁴ steps of
/// `h = 0.01 s` (ω_max h ≈ 0.13), without and with a skew-symmetric
/// gyroscopic `ΩG` (Ω = 30 rad/s, `|ΩG| ~ √(KM)`), and with part of the
/// stiffness (40 of the 100 N/m ground spring of mass 0, 30 of the 50 N/m
/// spring 0–1) moved into the nonlinear load with exact tangents, `NL = 1`
/// and `NL = 2` (a full 2 × 2 Newton Jacobian).
///
/// Analytic result: the trapezoidal rule with `Mü + ΩGu̇ + Ku = 0` gives
/// `E_{n+1} − E_n = −(h/4)(u̇_n + u̇_{n+1})ᵀ ΩG (u̇_n + u̇_{n+1}) = 0` for skew `G`,
/// so `E = ½u̇ᵀMu̇ + ½uᵀKu` is conserved exactly: drift < 1e-10 (round-off). A
/// wrong sign of `G` in either `J` or `b`, a non-trapezoidal coefficient or an
/// inconsistent Newton update makes `E` drift by orders of magnitude more.
#[test]
fn undamped_linear_chain_conserves_energy() {
    let (mass, stiffness) = chain(MASSES, CHAIN_SPRINGS);
    let (h, steps) = (0.01, 10_000);
    for (gyro, speed) in [(0.0, 0.0), (0.2, 30.0)] {
        let full = LinearDynamics { mass, damping: SMatrix::zeros(), gyroscopic: skew4(gyro), stiffness };
        let none = Springs::<1> { ground: [0.0], dashpots: [0.0], coupling: 0.0, tangent: 1.0 };
        let (drift, _) = energy_drift(&full, speed, &none, h, steps);
        // Newton path, NL = 1: 40 N/m of the ground spring in the load.
        let ground = Springs::<1> { ground: [40.0], dashpots: [0.0], coupling: 0.0, tangent: 1.0 };
        let mut part = full;
        part.stiffness[(0, 0)] -= 40.0;
        let (drift1, run1) = energy_drift(&part, speed, &ground, h, steps);
        // NL = 2: and 30 N/m of the 0–1 spring.
        let both = Springs::<2> { ground: [40.0, 0.0], dashpots: [0.0; 2], coupling: 30.0, tangent: 1.0 };
        let mut part2 = part;
        part2.stiffness -= chain(MASSES, [0.0, 30.0, 0.0, 0.0]).1;
        let (drift2, run2) = energy_drift(&part2, speed, &both, h, steps);
        println!(
            "energy, |ΩG| = {}: drift linear {drift:.2e}, NL=1 {drift1:.2e} ({} Newton iterations, max {}/step), \
             NL=2 {drift2:.2e} ({} iterations, max {}/step)",
            gyro * speed,
            run1.newton_iterations(),
            run1.max_newton_iterations(),
            run2.newton_iterations(),
            run2.max_newton_iterations()
        );
        assert_eq!((run1.max_newton_iterations(), run2.max_newton_iterations()), (2, 2));
        for d in [drift, drift1, drift2] {
            assert!(d < 1e-10, "energy drift {d:e} with ΩG = {}", gyro * speed);
        }
    }
}

/// **Sanity of the energy measure**: the same chain with a little damping
/// (`C = 0.01 K`) loses energy monotonically — average acceleration adds no
/// energy and the damping power `−u̇ᵀCu̇ ≤ 0` is the only sink — so the
/// conservation above is not an artefact of an insensitive measure.
#[test]
fn damped_chain_loses_energy_monotonically() {
    let (mass, stiffness) = chain(MASSES, CHAIN_SPRINGS);
    let dynamics = LinearDynamics { mass, damping: stiffness * 0.01, gyroscopic: skew4(0.2), stiffness };
    let u = SVector::<f64, 4>::new(0.1, -0.2, 0.3, 0.05);
    let start = consistent::<4, 1, _>(&dynamics, &NoLoad, 30.0, 0.0, u, SVector::zeros(), SVector::zeros(), 0.0);
    let run =
        integrate::<4, 1, _>(&dynamics, AVERAGE, 0.01, 30.0, 0.0, &NoLoad, start, 0.0, 2000, |_| SVector::zeros());
    let energy = |k: &Kinematics<4>| {
        0.5 * k.velocity.dot(&(mass * k.velocity)) + 0.5 * k.displacement.dot(&(stiffness * k.displacement))
    };
    let e: Vec<f64> = run.states.iter().map(energy).collect();
    // Exact discrete balance: E_{n+1} − E_n = −(h/4)(u̇_n+u̇_{n+1})ᵀC(u̇_n+u̇_{n+1}).
    let mut worst = 0.0f64;
    for n in 0..e.len() - 1 {
        let s = run.states[n].velocity + run.states[n + 1].velocity;
        let expected = -0.25 * 0.01 * s.dot(&(dynamics.damping * s));
        worst = worst.max((e[n + 1] - e[n] - expected).abs() / e[0]);
        assert!(e[n + 1] <= e[n] * (1.0 + 1e-14));
    }
    println!("damped chain: energy {:.4e} → {:.4e}, balance residual {worst:.2e}", e[0], e[e.len() - 1]);
    assert!(worst < 1e-12, "discrete energy balance off by {worst:e}");
    assert!(e[e.len() - 1] < 0.5 * e[0]);
}

// ---------------------------------------------------------------------------
// Duffing
// ---------------------------------------------------------------------------

/// Duffing oscillator `ü + u + k₃u³ = 0`, `u(0) = A = 0.5`, `k₃A² = 0.2`.
const DUFFING_K3: f64 = 0.8;
const DUFFING_A: f64 = 0.5;

fn duffing(cubic: Cubic, amplitude: f64, h: f64, steps: usize) -> Trajectory<1> {
    let dynamics =
        LinearDynamics { mass: matrix1(1.0), damping: matrix1(0.0), gyroscopic: matrix1(0.0), stiffness: matrix1(1.0) };
    let start = consistent(&dynamics, &cubic, 0.0, 0.0, scalar(amplitude), scalar(0.0), scalar(0.0), 0.0);
    integrate(&dynamics, AVERAGE, h, 0.0, 0.0, &cubic, start, 0.0, steps, |_| scalar(0.0))
}

/// `E = ½u̇² + ½u² + k₃u⁴/4` along the run, and the residual of the exact
/// discrete balance (relative to `E₀`).
fn duffing_energy(run: &Trajectory<1>, k3: f64) -> (Vec<f64>, f64) {
    let cubic = Cubic { k3, tangent: 1.0 };
    let e: Vec<f64> = run
        .states
        .iter()
        .map(|s| {
            let (u, v) = (s.displacement[0], s.velocity[0]);
            0.5 * v * v + 0.5 * u * u + cubic.potential(u)
        })
        .collect();
    let mut defect = 0.0;
    let mut residual = 0.0f64;
    for n in 0..run.states.len() - 1 {
        let (a, b) = (run.states[n].displacement[0], run.states[n + 1].displacement[0]);
        defect += -k3 * (b - a).powi(3) * (a + b) / 4.0;
        residual = residual.max((e[n + 1] - e[0] - defect).abs() / e[0]);
    }
    (e, residual)
}

/// **Nonlinear Newton path, Duffing oscillator** (`k₃A²/k = 0.2`,
/// `h = 0.005 s ≈ T/1170`, 2000 steps ≈ 1.7 periods), cubic spring in the
/// nonlinear load with its tangent.
///
/// Analytic results used: (i) the exact discrete energy balance of the
/// trapezoidal rule — `ΔKE = ½(F_n + F_{n+1})Δu`, so
/// `E_{n+1} − E_n = ½(f_n + f_{n+1})Δu − ∫f du = −k₃(Δu)³(u_n + u_{n+1})/4` for
/// `f = −k₃u³` — must hold to round-off (3e-11 of `E`; measured ~6e-12: the
/// Newmark updates `u̇' = 2Δu/h − u̇`, `ü' = 4Δu/h² − 4u̇/h − ü` cancel terms
/// `4/(ωh) ≈ 740` times larger than `ü`, and that round-off accumulates): it does for the
/// *converged* nonlinear force whatever the tangent, and breaks at once
/// if the force used in the step is not `f(u_{n+1})`; (ii) summing it
/// along `u ≈ A cos ωt` gives `E(t) − E₀ ≈ k₃(ωh)²A⁴ sin⁴(ωt)/8 ≥ 0`, a bounded
/// oscillation (no drift) whose maximum the measured one must match to
/// 30 % (≈ 1.3e-6 of `E₀`).
#[test]
fn duffing_energy_balance_is_exact_and_small() {
    let (h, steps) = (0.005, 2000);
    let run = duffing(Cubic { k3: DUFFING_K3, tangent: 1.0 }, DUFFING_A, h, steps);
    let (e, residual) = duffing_energy(&run, DUFFING_K3);
    let max_dev = e.iter().map(|x| x - e[0]).fold(f64::MIN, f64::max);
    let min_dev = e.iter().map(|x| x - e[0]).fold(f64::MAX, f64::min);
    // Linearised frequency of the Duffing oscillator, ω² ≈ 1 + ¾k₃A².
    let w2 = 1.0 + 0.75 * DUFFING_K3 * DUFFING_A * DUFFING_A;
    let predicted = DUFFING_K3 * w2 * h * h * DUFFING_A.powi(4) / 8.0;
    println!(
        "duffing: energy deviation in [{:.3e}, {:.3e}] of E0 (predicted max {:.3e}), balance residual \
         {residual:.2e}; Newton iterations {} (max {}/step)",
        min_dev / e[0],
        max_dev / e[0],
        predicted / e[0],
        run.newton_iterations(),
        run.max_newton_iterations()
    );
    assert!(residual < 3e-11, "discrete energy balance off by {residual:e}");
    assert!(min_dev > -3e-11 * e[0], "energy fell below E0: {min_dev:e}");
    assert!((max_dev / predicted - 1.0).abs() < 0.3, "max deviation {max_dev:e} vs predicted {predicted:e}");
    assert!(max_dev / e[0] < 2e-6);

    // The balance is sensitive: a stepper whose force were 1e-4 off the
    // potential's (here: a load 1e-4 stiffer than the energy assumes)
    // misses it by many orders of magnitude more than round-off.
    let off = duffing(Cubic { k3: DUFFING_K3 * (1.0 + 1e-4), tangent: 1.0 }, DUFFING_A, h, steps);
    let (_, off_residual) = duffing_energy(&off, DUFFING_K3);
    println!("duffing: balance residual with a 1e-4 force error {off_residual:.2e}");
    assert!(off_residual > 1e-7);
}

/// **A wrong tangent only costs iterations**: a strongly nonlinear Duffing
/// oscillator (`k₃ = 8`, `A = 0.5`: `k₃A²/k = 2`) with a long step `h = 0.25 s`
/// (≈ T/16), so that the tangent matters: `|S f'| ≈ 3k₃A²βh²/m ≈ 0.09`. With the
/// tangent set to zero Newton degenerates into the fixed-point iteration
/// `q ← q₀ + S f(q)`, with it doubled into a chord method; both converge to
/// the same trajectory as the exact tangent to 1e-9 (the exact residual is
/// used, so the converged step does not depend on the tangent), and both
/// keep the exact discrete energy balance, but they need more iterations.
#[test]
fn wrong_tangent_converges_to_the_same_answer_with_more_iterations() {
    let (k3, amplitude, h, steps) = (8.0, 0.5, 0.25, 400);
    let exact = duffing(Cubic { k3, tangent: 1.0 }, amplitude, h, steps);
    let (_, exact_balance) = duffing_energy(&exact, k3);
    println!(
        "strong duffing, exact tangent: {} Newton iterations (max {}/step), energy balance residual {exact_balance:.1e}",
        exact.newton_iterations(),
        exact.max_newton_iterations()
    );
    assert!(exact_balance < 1e-12);
    for tangent in [0.0, 2.0] {
        let wrong = duffing(Cubic { k3, tangent }, amplitude, h, steps);
        let diff = exact
            .states
            .iter()
            .zip(&wrong.states)
            .map(|(a, b)| (a.displacement[0] - b.displacement[0]).abs().max((a.velocity[0] - b.velocity[0]).abs()))
            .fold(0.0, f64::max);
        let (_, balance) = duffing_energy(&wrong, k3);
        println!(
            "strong duffing, tangent × {tangent}: max difference {diff:.2e}; Newton iterations {} (max {}/step), \
             energy balance residual {balance:.1e}",
            wrong.newton_iterations(),
            wrong.max_newton_iterations()
        );
        assert!(diff < 1e-9 * amplitude, "tangent × {tangent}: trajectories differ by {diff:e}");
        assert!(balance < 1e-11);
        assert!(wrong.newton_iterations() > exact.newton_iterations());
    }

    // Same on a problem where the tangent matters more: the linear 4-DOF
    // gyroscopic chain with 40 N/m of its ground spring in the load and a
    // long step h = 0.2 s, where the fixed-point iteration of the zero
    // tangent contracts only by ρ = |S k| (S = (J⁻¹)₀₀): it still converges,
    // to the same energy-conserving answer.
    let h = 0.2;
    let (mass, stiffness) = chain(MASSES, CHAIN_SPRINGS);
    let mut part = LinearDynamics { mass, damping: SMatrix::zeros(), gyroscopic: skew4(0.2), stiffness };
    part.stiffness[(0, 0)] -= 40.0;
    let (a0, a1) = (1.0 / (0.25 * h * h), 0.5 / (0.25 * h));
    let j = part.mass * a0 + part.gyroscopic * (30.0 * a1) + part.stiffness;
    let rho = 40.0 * Lu::new(j).unwrap().inverse()[(0, 0)].abs();
    let ground = |tangent| Springs::<1> { ground: [40.0], dashpots: [0.0], coupling: 0.0, tangent };
    let (drift_exact, run_exact) = energy_drift(&part, 30.0, &ground(1.0), h, 2000);
    let (drift_zero, run_zero) = energy_drift(&part, 30.0, &ground(0.0), h, 2000);
    let diff = run_exact
        .states
        .iter()
        .zip(&run_zero.states)
        .map(|(a, b)| (a.displacement - b.displacement).amax())
        .fold(0.0, f64::max);
    println!(
        "chain h = {h}, ρ = |S k| = {rho:.3}: exact tangent {} iterations (max {}/step, drift {drift_exact:.1e}), \
         zero tangent {} (max {}/step, drift {drift_zero:.1e}), max difference {diff:.1e}",
        run_exact.newton_iterations(),
        run_exact.max_newton_iterations(),
        run_zero.newton_iterations(),
        run_zero.max_newton_iterations()
    );
    assert!(rho > 0.1, "the test wants a weakly contracting fixed point, ρ = {rho}");
    assert!(diff < 1e-9);
    assert!(drift_exact < 1e-10 && drift_zero < 1e-10);
    assert!(run_zero.newton_iterations() > run_exact.newton_iterations());
}

// ---------------------------------------------------------------------------
// Augmented Lagrange
// ---------------------------------------------------------------------------

const WALL_H: f64 = 1e-3;
/// `m/(βh²)` for `m = 1`, `h = 1 ms`: the step's effective stiffness.
const WALL_K_EFF: f64 = 4e6;
const WALL_TOLERANCE: f64 = 1e-9;

fn wall_dynamics() -> LinearDynamics<1> {
    LinearDynamics { mass: matrix1(1.0), damping: matrix1(0.0), gyroscopic: matrix1(0.0), stiffness: matrix1(0.0) }
}

/// Pushes a unit mass against the wall with `F(t) = 100 + 50 sin(2π·5t)` N
/// from the exactly constrained state (`u = u̇ = ü = 0`, `λ = F(0)`).
fn pressed_mass(wall: Wall, steps: usize) -> Result<Trajectory<1>, (usize, NewmarkError)> {
    let dynamics = wall_dynamics();
    let force = |t: f64| 100.0 + 50.0 * (TAU * 5.0 * t).sin();
    let operator = StepOperator::new(&dynamics, AVERAGE, WALL_H, 0.0, 0.0).unwrap();
    let mut lambda = force(0.0);
    let mut run = Trajectory { states: vec![Kinematics::zero()], stats: vec![], lambdas: vec![] };
    for n in 0..steps {
        let f = scalar(force((n + 1) as f64 * WALL_H));
        let (next, stats) = AVERAGE
            .step(&dynamics, &operator, &wall, &run.states[n], &f, WALL_H, 0.0, &mut lambda)
            .map_err(|e| (n + 1, e))?;
        run.states.push(next);
        run.stats.push(stats);
        run.lambdas.push(lambda);
    }
    Ok(run)
}

/// **Augmented Lagrange, persistent contact**: a unit mass pressed against a
/// unilateral penalty wall (`k_p = 4e3 N/m = 1e-3 m/(βh²)`) by
/// `F(t) = 100 + 50 sin(2π·5t)` N, `h = 1 ms`, `ζ = 1 nm`, starting in the
/// exactly constrained state.
///
/// Analytic result: with the constraint met the trapezoidal solution is
/// `u = u̇ = ü = 0` and `λ_n = F(t_n)` exactly. The compliance update
/// `λ ← max(0, λ + δ/C)` is a Newton step on `δ(λ) = 0` (exact here, the
/// contact is linear): every step ends with `|δ| < ζ` after 2 passes and
/// `λ_n = F(t_n)`. The paper's `λ += k_p δ` removes only
/// `k_p/(k_p + k_eff) = 1e-3` of the penetration per pass and hits the pass
/// limit (`Err(MultiplierDiverged)`); with a stiff wall (`k_p = 4 k_eff`) it
/// converges, but in more passes than the compliance update.
#[test]
fn augmented_lagrange_meets_the_tolerance_in_few_passes() {
    let steps = 200;
    let wall = |stiffness, rule| Wall { stiffness, tolerance: WALL_TOLERANCE, rule };
    let run = pressed_mass(wall(1e-3 * WALL_K_EFF, MultiplierRule::Compliance), steps).expect("compliance update");
    let force = |t: f64| 100.0 + 50.0 * (TAU * 5.0 * t).sin();
    let mut worst = (0.0f64, 0.0f64, 0u32);
    for n in 0..steps {
        let (delta, stats) = (run.states[n + 1].displacement[0], run.stats[n]);
        let lambda_error = (run.lambdas[n] - force((n + 1) as f64 * WALL_H)).abs();
        worst = (worst.0.max(delta.abs()), worst.1.max(lambda_error), worst.2.max(stats.multiplier_passes));
        assert!(delta.abs() < WALL_TOLERANCE, "step {}: penetration {delta:e}", n + 1);
        assert!(stats.multiplier_passes <= 4, "step {}: {} passes", n + 1, stats.multiplier_passes);
        assert!(lambda_error < 1e-6 * 100.0, "step {}: λ off F by {lambda_error:e}", n + 1);
    }
    let passes: u32 = run.stats.iter().map(|s| s.multiplier_passes).sum();
    println!(
        "AL compliance (k_p = 1e-3 k_eff): max |δ| {:.1e} m, max |λ − F| {:.1e} N, max {} passes/step, \
         {passes} passes and {} Newton iterations in {steps} steps",
        worst.0,
        worst.1,
        worst.2,
        run.newton_iterations()
    );

    // The paper's update with the same soft wall: the pass limit.
    let plain = pressed_mass(wall(1e-3 * WALL_K_EFF, MultiplierRule::Plain), steps);
    println!("AL plain (k_p = 1e-3 k_eff): {:?}", plain.as_ref().err());
    assert_eq!(plain.err(), Some((1, NewmarkError::MultiplierDiverged)));

    // A stiff wall: the plain update converges, but slower.
    let stiff = 4.0 * WALL_K_EFF;
    let fast = pressed_mass(wall(stiff, MultiplierRule::Compliance), steps).unwrap();
    let slow = pressed_mass(wall(stiff, MultiplierRule::Plain), steps).expect("plain update with k_p = 4 k_eff");
    let total = |r: &Trajectory<1>| r.stats.iter().map(|s| s.multiplier_passes).sum::<u32>();
    let max = |r: &Trajectory<1>| r.stats.iter().map(|s| s.multiplier_passes).max().unwrap();
    println!(
        "AL k_p = 4 k_eff: compliance {} passes (max {}/step), plain {} passes (max {}/step)",
        total(&fast),
        max(&fast),
        total(&slow),
        max(&slow)
    );
    assert!(max(&fast) <= 4);
    assert!(max(&slow) > max(&fast) && total(&slow) > total(&fast));
    assert!(max(&slow) < MULTIPLIER_MAX_PASSES);
    for r in [&fast, &slow] {
        assert!(r.states.iter().all(|s| s.displacement[0].abs() < WALL_TOLERANCE));
    }
}

/// **Augmented Lagrange, impact and release**: the unit mass arrives at the
/// wall (`u = 0`) with `V = 0.1 m/s` under `F = 1 N` (consistent start:
/// `ü = F/m`, `λ = 0`). Analytic impact step of the trapezoidal rule with
/// `u₁ = 0`: `ü₁ = 4(u₁ − u₀)/h² − 4V/h − ü₀ = −4V/h − F/m`, so
/// `λ₁ = F − mü₁ = 2F + 4mV/h = 402 N`, `u̇₁ = −V`. The next step moves away
/// from the wall, so the multiplier must be released to `λ = 0`. Both
/// steps need ≤ 4 passes; the plain update fails at the impact.
#[test]
fn augmented_lagrange_impact_and_release() {
    let (m, f, v) = (1.0, 1.0, 0.1);
    let dynamics = wall_dynamics();
    let operator = StepOperator::new(&dynamics, AVERAGE, WALL_H, 0.0, 0.0).unwrap();
    let start = Kinematics { displacement: scalar(0.0), velocity: scalar(v), acceleration: scalar(f / m) };
    for rule in [MultiplierRule::Compliance, MultiplierRule::Plain] {
        let wall = Wall { stiffness: 1e-3 * WALL_K_EFF, tolerance: WALL_TOLERANCE, rule };
        let mut lambda = 0.0;
        let impact = AVERAGE.step(&dynamics, &operator, &wall, &start, &scalar(f), WALL_H, 0.0, &mut lambda);
        let (s1, stats1) = match (rule, impact) {
            (MultiplierRule::Plain, r) => {
                println!("impact, plain update: {:?}", r.as_ref().err());
                assert_eq!(r.err(), Some(NewmarkError::MultiplierDiverged));
                continue;
            }
            (_, r) => r.expect("impact step"),
        };
        let lambda1 = lambda;
        let expected = 2.0 * f + 4.0 * m * v / WALL_H;
        let (s2, stats2) =
            AVERAGE.step(&dynamics, &operator, &wall, &s1, &scalar(f), WALL_H, 0.0, &mut lambda).expect("release");
        println!(
            "impact: δ₁ = {:.1e} m, λ₁ = {lambda1:.9} N (expected {expected}), u̇₁ = {:.9}, {} passes, {} Newton \
             iterations; release: u₂ = {:.3e} m, λ₂ = {lambda}, {} passes",
            s1.displacement[0],
            s1.velocity[0],
            stats1.multiplier_passes,
            stats1.newton_iterations,
            s2.displacement[0],
            stats2.multiplier_passes
        );
        assert!(s1.displacement[0].abs() < WALL_TOLERANCE);
        assert!((lambda1 - expected).abs() < 1e-6 * expected);
        assert!((s1.velocity[0] + v).abs() < 1e-9);
        assert!(stats1.multiplier_passes <= 4 && stats2.multiplier_passes <= 4);
        assert_eq!(lambda, 0.0);
        assert!(s2.displacement[0] < -WALL_TOLERANCE);
    }
}

// ---------------------------------------------------------------------------
// Rigid spinning disc
// ---------------------------------------------------------------------------

/// Rigid disc on isotropic angular springs, `(θx, θy)`:
/// `Id θ̈ + Ω G θ̇ + k θ = 0`, `G = Ip [[0, 1], [−1, 0]]`.
const ID: f64 = 0.5;
const IP: f64 = 1.0;
const DISC_K: f64 = 50.0;
const SPIN: f64 = 20.0;

fn disc(damping: f64) -> LinearDynamics<2> {
    LinearDynamics {
        mass: SMatrix::identity() * ID,
        damping: SMatrix::identity() * damping,
        gyroscopic: SMatrix::<f64, 2, 2>::new(0.0, IP, -IP, 0.0),
        stiffness: SMatrix::identity() * DISC_K,
    }
}

/// **Forward and backward whirl of a spinning rigid disc** at Ω = 20 rad/s
/// (`Ip = 2 Id`), 10 periods at `h = T/200`, both as plain `K` and with the
/// isotropic stiffness in the nonlinear load (`NL = 2`).
///
/// Analytic result: `θ = A(cos ωt, ±sin ωt)` solves the equations when
/// `Id ω² ∓ IpΩω − k = 0`, i.e. `ω_f,b = (±IpΩ + √(Ip²Ω² + 4Id k))/(2Id)`
/// (42.36 and 2.36 rad/s). Such a start is a real eigen-solution, which the
/// trapezoidal rule keeps with `|z| = 1`: the orbit stays exactly circular
/// (radius constant to round-off) and turns by `2 atan(ωh/2)` per step, a
/// period `T̃/T = ωh/(2 atan(ωh/2)) ≈ 1 + (ωh)²/12`. A wrong sign of `G` swaps
/// the two frequencies, and the start then excites both whirls: an O(1)
/// radius change.
#[test]
fn spinning_disc_whirls_circularly_with_newmark_period() {
    let root = (IP * IP * SPIN * SPIN + 4.0 * ID * DISC_K).sqrt();
    let springs = Springs::<2> { ground: [DISC_K; 2], dashpots: [0.0; 2], coupling: 0.0, tangent: 1.0 };
    for (name, sense, omega) in
        [("forward", 1.0, (IP * SPIN + root) / (2.0 * ID)), ("backward", -1.0, (-IP * SPIN + root) / (2.0 * ID))]
    {
        let h = TAU / omega / 200.0;
        let steps = 2000;
        let u = SVector::<f64, 2>::new(1e-3, 0.0);
        let v = SVector::<f64, 2>::new(0.0, sense * 1e-3 * omega);
        for in_load in [false, true] {
            let mut dynamics = disc(0.0);
            let run = if in_load {
                dynamics.stiffness = SMatrix::zeros();
                let start = consistent(&dynamics, &springs, SPIN, 0.0, u, v, SVector::zeros(), 0.0);
                integrate(&dynamics, AVERAGE, h, SPIN, 0.0, &springs, start, 0.0, steps, |_| SVector::zeros())
            } else {
                let start = consistent::<2, 1, _>(&dynamics, &NoLoad, SPIN, 0.0, u, v, SVector::zeros(), 0.0);
                integrate::<2, 1, _>(&dynamics, AVERAGE, h, SPIN, 0.0, &NoLoad, start, 0.0, steps, |_| SVector::zeros())
            };
            let expected_turn = 2.0 * (0.5 * omega * h).atan();
            let (mut radius_error, mut turn_error, mut total) = (0.0f64, 0.0f64, 0.0);
            for pair in run.states.windows(2) {
                let (a, b) = (pair[0].displacement, pair[1].displacement);
                let turn = sense * (a[0] * b[1] - a[1] * b[0]).atan2(a.dot(&b));
                total += turn;
                turn_error = turn_error.max((turn - expected_turn).abs());
                radius_error = radius_error.max((b.norm() / 1e-3 - 1.0).abs());
            }
            let period_ratio = TAU * steps as f64 * h / total / (TAU / omega);
            let elongation = (omega * h).powi(2) / 12.0;
            println!(
                "{name} whirl ω = {omega:.4} rad/s (stiffness in load: {in_load}): radius deviation {radius_error:.1e}, \
                 turn/step error {turn_error:.1e} rad, period ratio − 1 = {:.4e} (Newmark (ωh)²/12 = {elongation:.4e}); \
                 {} Newton iterations",
                period_ratio - 1.0,
                run.newton_iterations()
            );
            assert!(radius_error < 1e-10, "{name}: orbit not circular: {radius_error:e}");
            assert!(turn_error < 1e-10, "{name}: turn per step off by {turn_error:e}");
            assert!(((period_ratio - 1.0) / elongation - 1.0).abs() < 0.01, "{name}: period ratio {period_ratio}");
        }
    }
}

/// **The `Ω̇ G` term**: with `J = a₀M + a₁(C + ΩG) + K + Ω̇G`, the static
/// solution of the step is `(K + Ω̇G) u* = f` (ü = u̇ = 0 is a fixed point of
/// Newmark's recurrence exactly when the equations of motion hold there).
/// At Ω = 20 rad/s, Ω̇ = 10 rad/s² (`Ω̇Ip/k = 0.2`), with damping `c = 10`:
/// (i) one step from `(u*, 0, 0)` stays at `u*` to round-off, also with the
/// stiffness in the nonlinear load; (ii) from rest, the damped response
/// (all roots of `Id s² + (c − iIpΩ)s + k − iIpΩ̇ = 0` in the left half plane,
/// checked) settles on `u*`. A missing or sign-flipped `Ω̇G` moves the fixed
/// point by ~20 %. Also checks that the operator is keyed on `(h, Ω, Ω̇)`.
#[test]
fn angular_acceleration_term_gives_the_right_static_solution() {
    let (c, accel, h) = (10.0, 10.0, 1e-3);
    let dynamics = disc(c);
    let f = SVector::<f64, 2>::new(1.0, -0.5);
    let target = Lu::new(dynamics.stiffness + dynamics.gyroscopic * accel).unwrap().solve(&f);
    let wrong = Lu::new(dynamics.stiffness - dynamics.gyroscopic * accel).unwrap().solve(&f);
    assert!((target - wrong).norm() > 0.1 * target.norm());

    let operator = StepOperator::new(&dynamics, AVERAGE, h, SPIN, accel).unwrap();
    assert!(operator.is_for(h, SPIN, accel));
    assert!(
        !operator.is_for(h, SPIN, 0.0) && !operator.is_for(h, -SPIN, accel) && !operator.is_for(2.0 * h, SPIN, accel)
    );
    let at_rest = Kinematics { displacement: target, velocity: SVector::zeros(), acceleration: SVector::zeros() };
    let mut lambda = 0.0;
    let (next, _) = AVERAGE.step::<2, 1, _>(&dynamics, &operator, &NoLoad, &at_rest, &f, h, SPIN, &mut lambda).unwrap();
    let fixed_point = (next.displacement - target).amax().max(next.velocity.amax()) / target.amax();

    let springs = Springs::<2> { ground: [DISC_K; 2], dashpots: [0.0; 2], coupling: 0.0, tangent: 1.0 };
    let mut split = dynamics;
    split.stiffness = SMatrix::zeros();
    let op_split = StepOperator::new(&split, AVERAGE, h, SPIN, accel).unwrap();
    let (next_split, _) = AVERAGE.step(&split, &op_split, &springs, &at_rest, &f, h, SPIN, &mut lambda).unwrap();
    let fixed_point_split = (next_split.displacement - target).amax().max(next_split.velocity.amax()) / target.amax();

    // Stability of the damped spinning disc with the circulatory Ω̇G term:
    // z = θx + iθy obeys Id z̈ + (c − iIpΩ) ż + (k − iIpΩ̇) z = 0 (and the
    // conjugate equation for z̄).
    for sign in [1.0, -1.0] {
        let b = C64::new(c, -sign * IP * SPIN);
        let k = C64::new(DISC_K, -sign * IP * accel);
        let disc_root = (b * b - k * (4.0 * ID)).sqrt();
        for s in [(-b + disc_root) / (2.0 * ID), (-b - disc_root) / (2.0 * ID)] {
            assert!(s.re < -0.1, "unstable root {s}");
        }
    }
    let start = consistent::<2, 1, _>(&dynamics, &NoLoad, SPIN, accel, SVector::zeros(), SVector::zeros(), f, 0.0);
    let run = integrate::<2, 1, _>(&dynamics, AVERAGE, h, SPIN, accel, &NoLoad, start, 0.0, 40_000, |_| f);
    let settled = (run.states.last().unwrap().displacement - target).amax() / target.amax();
    println!(
        "Ω̇G: fixed point kept to {fixed_point:.1e} (stiffness in load {fixed_point_split:.1e}); settled to {settled:.1e} \
         of u* after 40 s; wrong-sign solution differs by {:.0} %",
        100.0 * (target - wrong).norm() / target.norm()
    );
    assert!(fixed_point < 1e-12 && fixed_point_split < 1e-12);
    assert!(settled < 1e-6, "settled {settled:e} away from (K + Ω̇G)⁻¹f");
}

// ---------------------------------------------------------------------------
// General β, γ
// ---------------------------------------------------------------------------

/// One step of the textbook (Newmark 1959) predictor–corrector form for
/// `M ü + D u̇ + K u = f`:
/// `ũ = u + h u̇ + h²(½ − β)ü`, `ṽ = u̇ + h(1 − γ)ü`,
/// `ü' = (M + γhD + βh²K)⁻¹(f' − Dṽ − Kũ)`, `u' = ũ + βh²ü'`, `u̇' = ṽ + γhü'`.
fn textbook_step<const N: usize>(
    (m, d, k): (&SMatrix<f64, N, N>, &SMatrix<f64, N, N>, &SMatrix<f64, N, N>),
    s: Newmark,
    h: f64,
    x: &Kinematics<N>,
    f: &SVector<f64, N>,
) -> Kinematics<N> {
    let (b, g) = (s.beta, s.gamma);
    let u_pred = x.displacement + x.velocity * h + x.acceleration * (h * h * (0.5 - b));
    let v_pred = x.velocity + x.acceleration * (h * (1.0 - g));
    let a = Lu::new(m + d * (g * h) + k * (b * h * h)).unwrap().solve(&(f - d * v_pred - k * u_pred));
    Kinematics { displacement: u_pred + a * (b * h * h), velocity: v_pred + a * (g * h), acceleration: a }
}

/// **General β, γ** — the coefficients `a₀ … a₅` and the Newton path are not
/// tied to average acceleration: on the damped, gyroscopic 4-DOF chain with
/// `Ω̇G`, a harmonic load and springs *and dashpots* in an `NL = 2`
/// nonlinear load, the stepper matches the textbook predictor–corrector form
/// (a different algebraic route to the same recurrence, linear springs of
/// the load folded into `K`, `C`) to 1e-10, for β = 0.3025, γ = 0.6
/// (dissipative), linear acceleration β = 1/6, γ = ½, and β = ¼, γ = ½.
/// With γ = 2β the terms in `a₅` vanish, so only these schemes can catch a
/// wrong `a₅` or `a₄`.
#[test]
fn general_newmark_parameters_match_the_textbook_recurrence() {
    let (mass, stiffness) = chain(MASSES, CHAIN_SPRINGS);
    let (speed, accel, h, steps) = (30.0, 5.0, 0.01, 500);
    let springs = Springs::<2> { ground: [40.0, 0.0], dashpots: [0.5, 0.3], coupling: 30.0, tangent: 1.0 };
    let (_, k_load) = chain(MASSES, [40.0, 30.0, 0.0, 0.0]);
    let mut dynamics =
        LinearDynamics { mass, damping: mass * 0.1 + stiffness * 0.01, gyroscopic: skew4(0.2), stiffness };
    dynamics.stiffness -= k_load;
    let mut d_full = dynamics.damping + dynamics.gyroscopic * speed;
    d_full[(0, 0)] += 0.5;
    d_full[(1, 1)] += 0.3;
    let k_full = stiffness + dynamics.gyroscopic * accel;
    let load = |t: f64| SVector::<f64, 4>::new(1.0, -2.0, 0.5, 3.0) * (3.0 * t).cos();
    let u0 = SVector::<f64, 4>::new(0.1, -0.2, 0.3, 0.05);
    for scheme in [Newmark { beta: 0.3025, gamma: 0.6 }, Newmark { beta: 1.0 / 6.0, gamma: 0.5 }, AVERAGE] {
        for (name, tangent) in [("exact tangent", 1.0), ("zero tangent", 0.0)] {
            let springs = Springs { tangent, ..springs };
            let start = consistent(&dynamics, &springs, speed, accel, u0, SVector::zeros(), load(0.0), 0.0);
            let run = integrate(&dynamics, scheme, h, speed, accel, &springs, start, 0.0, steps, load);
            let mut reference = start;
            let (mut worst, mut scale) = (0.0f64, 0.0f64);
            for n in 0..steps {
                reference = textbook_step((&mass, &d_full, &k_full), scheme, h, &reference, &load((n + 1) as f64 * h));
                let s = &run.states[n + 1];
                worst = worst
                    .max((s.displacement - reference.displacement).amax())
                    .max((s.velocity - reference.velocity).amax() * h)
                    .max((s.acceleration - reference.acceleration).amax() * h * h);
                scale = scale.max(reference.displacement.amax());
            }
            println!(
                "β = {:.4}, γ = {}, {name}: max deviation from the textbook recurrence {:.1e} of the amplitude, \
                 {} Newton iterations",
                scheme.beta,
                scheme.gamma,
                worst / scale,
                run.newton_iterations()
            );
            assert!(worst < 1e-10 * scale, "β = {}, γ = {}, {name}: {worst:e}", scheme.beta, scheme.gamma);
        }
    }
}
