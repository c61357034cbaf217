//! A long run at constant speed with both faults, and its energy balance.
//!
//! The rotor's mechanical energy is `E = ½ u̇ᵀM u̇ + ½ uᵀK u − wᵀu` (kinetic,
//! linear elastic including the pedestal's horizontal spring, and the
//! weight `w`'s potential). Every other force does work on it: the
//! unbalance, the two oil films (with their walls), the casing, the loose
//! pedestal's support, and the damping `C` (the gyroscopic `ΩG` does none).
//! For the trapezoidal rule (Newmark β = 1/4, γ = 1/2) with `M`, `K`
//! constant the balance over one step is exact:
//!
//! ```text
//!   E(n+1) − E(n) = (u(n+1) − u(n)) · (f(n) + f(n+1)) / 2,
//!   f = f_unbalance + f_films + f_casing + f_support − (C + ΩG) u̇,
//! ```
//!
//! (because `u(n+1) − u(n) = h (u̇(n) + u̇(n+1))/2` and `ü` averages the same
//! way), so the energy is bounded by the work supplied:
//! `E(t) ≤ E(0) + W(t)`, with `W` summed from the force laws evaluated
//! here, independently of the stepper, at each step's state. With the
//! compliant casing the bound holds as an equality, to the Newton
//! tolerance. With the rigid casing a step that ends with the contact
//! carrying load is closed by the plastic impact law (docs/model.md): the
//! velocity jumps and the next step starts from the contact-free
//! acceleration, so that step's casing force at its start is 0; the
//! impacts only take energy out, so `E` stays below `E(0) + W`.
//! A NaN, a blow-up, energy made by the integrator or a state that does not
//! satisfy the equations of motion breaks it.

use nalgebra::SVector;
use rotorbed_core::forces::looseness::Looseness;
use rotorbed_core::forces::oil_film::ShortBearing;
use rotorbed_core::forces::rub::Rub;
use rotorbed_core::forces::unbalance::unbalance_force;
use rotorbed_core::geometry::DISC_RADIUS;
use rotorbed_core::params::{RIGID_CASING_TOLERANCE, RPM};
use rotorbed_core::reduced::{DISC1, DISC2, LEFT_JOURNAL, N_DOF, PEDESTAL, RIGHT_JOURNAL, RUB_NODE};
use rotorbed_core::{Parameters, Simulator, State};
use std::time::Instant;

type V = SVector<f64, N_DOF>;

/// The casing models.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Casing {
    /// `rub.tolerance = ∞` (the default).
    Compliant,
    /// `rub.tolerance = RIGID_CASING_TOLERANCE`.
    Rigid,
}

/// The outcome of a soak.
#[derive(Debug)]
pub struct Report {
    /// Casing model.
    pub casing: Casing,
    /// Internal steps run.
    pub steps: u64,
    /// Steps whose outputs and state were all finite.
    pub finite_steps: u64,
    /// The first step error, if any.
    pub error: Option<String>,
    /// Least and greatest energy, J.
    pub energy_range: [f64; 2],
    /// Work over the run by the unbalance, films, casing, support and damping, J.
    pub work: [f64; 5],
    /// Sum of `|work|` over the steps (the balance's scale), J.
    pub throughput: f64,
    /// Greatest `E(t) − E(0) − W(t)` over the run, J (≤ 0 up to round-off).
    pub worst_excess: f64,
    /// Least `E(t) − E(0) − W(t)`, J (0 for the compliant casing; the
    /// energy the impacts took for the rigid one).
    pub worst_deficit: f64,
    /// Steps in which disc 2 touched the casing.
    pub contact_steps: u64,
    /// Largest rub normal force, N.
    pub max_rub_force: f64,
    /// Wall time, s.
    pub seconds: f64,
}

impl Report {
    /// The bound `E(t) ≤ E(0) + W(t)`, to `tolerance` of the throughput,
    /// and (compliant casing) its equality.
    pub fn holds(&self, tolerance: f64) -> bool {
        let tol = tolerance * self.throughput;
        let equality = self.casing == Casing::Rigid || self.worst_deficit >= -tol;
        self.error.is_none() && self.finite_steps == self.steps && self.worst_excess <= tol && equality
    }

    /// Prints the report.
    pub fn print(&self) {
        let [u, f, c, s, d] = self.work;
        println!(
            "soak ({:?} casing): {} internal steps, {} finite, error {:?}, {:.1} s",
            self.casing, self.steps, self.finite_steps, self.error, self.seconds
        );
        println!("  energy in [{:.6e}, {:.6e}] J", self.energy_range[0], self.energy_range[1]);
        println!("  work: unbalance {u:.4e}, films {f:.4e}, casing {c:.4e}, support {s:.4e}, damping {d:.4e} J");
        println!(
            "  E(t) - E(0) - W(t): max {:.3e}, min {:.3e} J (throughput {:.4e} J)",
            self.worst_excess, self.worst_deficit, self.throughput
        );
        println!(
            "  disc 2 on the casing in {} steps, largest rub force {:.4e} N",
            self.contact_steps, self.max_rub_force
        );
    }
}

/// The force laws of the simulator's parameters, evaluated here.
struct Laws {
    bearing: ShortBearing,
    rub: Option<Rub>,
    support: Looseness,
    centre: [f64; 2],
    weight: V,
    unbalance: f64,
}

impl Laws {
    fn new(sim: &Simulator) -> Self {
        let p = sim.parameters();
        let b = p.bearing;
        let l = p.looseness;
        let loose =
            Looseness { foundation_stiffness: l.foundation_stiffness, bolt_stiffness: l.bolt_stiffness, gap: l.gap };
        let weight = sim.weight();
        Self {
            bearing: ShortBearing {
                length: b.length,
                diameter: b.diameter,
                clearance: b.clearance,
                viscosity: b.viscosity,
                wall_stiffness: b.wall_stiffness,
            },
            rub: p.rub.enabled.then_some(Rub {
                clearance: p.rub.clearance,
                stiffness: p.rub.stiffness,
                friction: p.rub.friction,
                disc_radius: DISC_RADIUS,
            }),
            support: if l.enabled { loose } else { Looseness { bolt_stiffness: l.foundation_stiffness, ..loose } },
            centre: sim.casing_centre(),
            weight,
            unbalance: p.unbalance,
        }
    }

    /// The forces by source at state `s`: unbalance, films, casing, support.
    fn forces(&self, s: &State) -> [V; 4] {
        let (u, v) = (&s.kinematics.displacement, &s.kinematics.velocity);
        let pair = |x: &V, i: usize| [x[i], x[i + 1]];
        let mut f = [V::zeros(); 4];
        let [ux, uy] = unbalance_force(0.5 * self.unbalance, s.rotor_angle, s.speed, 0.0);
        for i in [DISC1[0], DISC1[1], DISC2[0], DISC2[1]] {
            f[0][i] += ux;
            f[0][i + 1] += uy;
        }
        let left = self.bearing.force(pair(u, LEFT_JOURNAL), pair(v, LEFT_JOURNAL), s.speed);
        let (j, p) = (RIGHT_JOURNAL, PEDESTAL);
        let right = self.bearing.force([u[j] - u[p], u[j + 1] - u[p + 1]], [v[j] - v[p], v[j + 1] - v[p + 1]], s.speed);
        for k in 0..2 {
            f[1][LEFT_JOURNAL + k] += left[k];
            f[1][j + k] += right[k];
            f[1][p + k] -= right[k];
        }
        if let Some(rub) = &self.rub {
            let q = pair(u, RUB_NODE);
            let r = rub.force([q[0] - self.centre[0], q[1] - self.centre[1]], pair(v, RUB_NODE), s.speed, s.multiplier);
            f[2][RUB_NODE] += r.tangent.force[0];
            f[2][RUB_NODE + 1] += r.tangent.force[1];
        }
        f[3][PEDESTAL + 1] += self.support.force(u[PEDESTAL + 1]).0;
        f
    }
}

fn finite(sim: &Simulator) -> bool {
    let s = sim.state();
    let k = &s.kinematics;
    sim.outputs().values().iter().all(|v| v.is_finite())
        && k.displacement.iter().chain(k.velocity.iter()).chain(k.acceleration.iter()).all(|v| v.is_finite())
}

/// `steps` internal steps at `rpm` with both faults, from the static
/// equilibrium at that speed.
pub fn run(casing: Casing, rpm: f64, steps: u64) -> Report {
    let start = Instant::now();
    let mut p = Parameters::default();
    p.rub.enabled = true;
    p.looseness.enabled = true;
    p.initial_speed = rpm * RPM;
    if casing == Casing::Rigid {
        p.rub.tolerance = RIGID_CASING_TOLERANCE;
    }
    let mut sim = Simulator::new(p).expect("default parameters build");
    let laws = Laws::new(&sim);
    let d = sim.dynamics();
    let h = p.solver.time_step;
    let energy = |s: &State| {
        let (u, v) = (&s.kinematics.displacement, &s.kinematics.velocity);
        0.5 * v.dot(&(d.mass * v)) + 0.5 * u.dot(&(d.stiffness * u)) - laws.weight.dot(u)
    };
    let damping = |s: &State| -(d.damping + d.gyroscopic * s.speed) * s.kinematics.velocity;
    let mut s0 = sim.state();
    let e0 = energy(&s0);
    let rigid = casing == Casing::Rigid;
    let (mut f0, mut c0) = (laws.forces(&s0), damping(&s0));
    let mut report = Report {
        casing,
        steps: 0,
        finite_steps: 0,
        error: None,
        energy_range: [e0, e0],
        work: [0.0; 5],
        throughput: 0.0,
        worst_excess: 0.0,
        worst_deficit: 0.0,
        contact_steps: 0,
        max_rub_force: 0.0,
        seconds: 0.0,
    };
    let mut supplied = 0.0;
    for _ in 0..steps {
        if let Err(e) = sim.step(h, p.initial_speed) {
            report.error = Some(e.to_string());
            break;
        }
        report.steps += 1;
        report.finite_steps += finite(&sim) as u64;
        let s1 = sim.state();
        let (f1, c1) = (laws.forces(&s1), damping(&s1));
        let du = s1.kinematics.displacement - s0.kinematics.displacement;
        for k in 0..4 {
            let w = 0.5 * du.dot(&(f0[k] + f1[k]));
            report.work[k] += w;
            supplied += w;
            report.throughput += w.abs();
        }
        let w = 0.5 * du.dot(&(c0 + c1));
        report.work[4] += w;
        supplied += w;
        report.throughput += w.abs();
        let e = energy(&s1);
        report.energy_range = [report.energy_range[0].min(e), report.energy_range[1].max(e)];
        let excess = e - e0 - supplied;
        report.worst_excess = report.worst_excess.max(excess);
        report.worst_deficit = report.worst_deficit.min(excess);
        let o = sim.outputs();
        report.contact_steps += o.rub_contact as u64;
        report.max_rub_force = report.max_rub_force.max(o.rub_normal_force);
        (s0, f0, c0) = (s1, f1, c1);
        // A rigid contact that carries load is closed by the plastic impact
        // law, and the next step starts from the contact-free acceleration.
        if rigid && f0[2].norm() > 0.0 {
            f0[2] = V::zeros();
        }
    }
    report.seconds = start.elapsed().as_secs_f64();
    report
}
