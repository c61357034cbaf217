//! The simulator's outputs: positions, rub force and contact, rotor angle,
//! and the drive torque with the bookkeeping of a step that gives it.

use heapless::Vec;

use super::load::BearingForce;
use super::model::rotate;
use super::{InternalStep, Model, Simulator};
use crate::forces::drive_torque::{bearing_drag, rub_torque, unbalance_torque_along, DriveTorque};
use crate::layout::{MAX_PROBES, MAX_RUBS, MAX_UNBALANCES, MAX_UNBALANCE_NODES};
use crate::state::State;
use crate::stepper::Kinematics;

/// The outputs, m unless stated (the FMU's output variables).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Outputs {
    /// Disc 1 centre (mean of nodes 7 and 8), x.
    pub disc1_x: f64,
    /// Disc 1 centre, y.
    pub disc1_y: f64,
    /// Disc 2 centre (mean of nodes 18 and 19), x.
    pub disc2_x: f64,
    /// Disc 2 centre, y.
    pub disc2_y: f64,
    /// Left journal (node 1), x.
    pub journal_left_x: f64,
    /// Left journal, y.
    pub journal_left_y: f64,
    /// Right journal (node 25, absolute), x.
    pub journal_right_x: f64,
    /// Right journal, y.
    pub journal_right_y: f64,
    /// Pedestal (node 26), x.
    pub pedestal_x: f64,
    /// Pedestal, y (lift from its seat).
    pub pedestal_y: f64,
    /// Rub normal force, N.
    pub rub_normal_force: f64,
    /// Whether disc 2 touches the casing.
    pub rub_contact: bool,
    /// Rotor angle φ, rad, wrapped to `[0, 2π)`.
    pub rotor_angle: f64,
    /// Mean torque the drive supplied over the last step, N·m (positive
    /// along `+z`, the sense of `Ω > 0`; docs/model.md, "Drive torque").
    pub drive_torque: f64,
}

impl Outputs {
    /// Number of outputs.
    pub const COUNT: usize = 14;
    /// The output names, in the order of [`Outputs::values`].
    pub const NAMES: [&'static str; Self::COUNT] = [
        "disc1.x",
        "disc1.y",
        "disc2.x",
        "disc2.y",
        "journal_left.x",
        "journal_left.y",
        "journal_right.x",
        "journal_right.y",
        "pedestal.x",
        "pedestal.y",
        "rub.normal_force",
        "rub.contact",
        "rotor_angle",
        "drive.torque",
    ];
    /// Their units (`1` for the Boolean contact flag).
    pub const UNITS: [&'static str; Self::COUNT] =
        ["m", "m", "m", "m", "m", "m", "m", "m", "m", "m", "N", "1", "rad", "N.m"];

    /// Every output as a number, in the order of [`Outputs::NAMES`]
    /// (`rub.contact` as 0 or 1).
    pub fn values(&self) -> [f64; Self::COUNT] {
        [
            self.disc1_x,
            self.disc1_y,
            self.disc2_x,
            self.disc2_y,
            self.journal_left_x,
            self.journal_left_y,
            self.journal_right_x,
            self.journal_right_y,
            self.pedestal_x,
            self.pedestal_y,
            self.rub_normal_force,
            if self.rub_contact { 1.0 } else { 0.0 },
            self.rotor_angle,
            self.drive_torque,
        ]
    }
}

/// What a rotor of any layout reports: each probe's position and each
/// rub's normal force and contact, m and N.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Readings {
    /// Each probe's `[x, y]`: the mean of its nodes (or its pedestal), m.
    pub probes: Vec<[f64; 2], MAX_PROBES>,
    /// Each rub's normal force in the equations of motion, N (the first
    /// rub's as the last step ended: with a rigid casing its step mean).
    pub rub_force: Vec<f64, MAX_RUBS>,
    /// Whether each rub's disc touches its casing.
    pub rub_contact: Vec<bool, MAX_RUBS>,
}

impl<const N: usize, const H: usize, const NL: usize> Simulator<N, H, NL> {
    /// What the probes and rubs read at the present state, for any layout.
    pub fn readings(&self) -> Readings {
        readings(&self.model, &self.state)
    }

    /// The outputs at the present state: the paper rotor's
    /// ([`crate::layout::Layout::paper`]: its probes disc 1, disc 2, both
    /// journals and the pedestal, its one rub). For another layout the
    /// first five probes and the first rub fill these fields (those it
    /// lacks read 0); [`Simulator::readings`] reads any layout.
    pub fn outputs(&self) -> Outputs {
        let r = self.readings();
        let probe = |i: usize| r.probes.get(i).copied().unwrap_or([0.0; 2]);
        let [d1, d2, jl, jr, ped] = [0, 1, 2, 3, 4].map(probe);
        Outputs {
            disc1_x: d1[0],
            disc1_y: d1[1],
            disc2_x: d2[0],
            disc2_y: d2[1],
            journal_left_x: jl[0],
            journal_left_y: jl[1],
            journal_right_x: jr[0],
            journal_right_y: jr[1],
            pedestal_x: ped[0],
            pedestal_y: ped[1],
            rub_normal_force: r.rub_force.first().copied().unwrap_or(0.0),
            rub_contact: r.rub_contact.first().copied().unwrap_or(false),
            rotor_angle: self.state.rotor_angle,
            drive_torque: self.state.drive_torque,
        }
    }
}

/// What the probes and rubs of `model` read at `state`.
#[inline(never)]
pub(super) fn readings<const N: usize, const H: usize>(model: &Model<H>, state: &State<N>) -> Readings {
    let u = &state.kinematics.displacement;
    let mut out = Readings::default();
    for p in &model.layout.probes {
        let n = p.coordinates.len() as f64;
        let sum = |k: usize| p.coordinates.iter().map(|&i| u[i as usize + k]).fold(0.0, |a, b| a + b);
        let mean = if p.coordinates.len() == 2 {
            // (½(a + b), as the paper rotor's disc outputs have it)
            let [a, b] = [p.coordinates[0] as usize, p.coordinates[1] as usize];
            [0.5 * (u[a] + u[b]), 0.5 * (u[a + 1] + u[b + 1])]
        } else if p.coordinates.len() == 1 {
            let a = p.coordinates[0] as usize;
            [u[a], u[a + 1]]
        } else {
            [sum(0) / n, sum(1) / n]
        };
        let _ = out.probes.push(mean);
    }
    // The layout's rubs; those switched off read nothing.
    let mut active = model.load.rubs.iter().enumerate();
    let mut next = active.next();
    for site in &model.layout.rubs {
        let (force, contact) = match next {
            Some((r, load)) if load.at == 2 * site.pair as usize && site.enabled => {
                next = active.next();
                let lambda = if r == 0 && model.load.rub_tolerance.is_finite() { state.multiplier } else { 0.0 };
                let normal = load.rub.contact(load.position(u), lambda).normal_force;
                // The first rub's force is the step's (the state's); the
                // others' are springs, read off their penetration.
                let force = if r == 0 { state.contact_force } else { normal };
                (force, normal > 0.0 || force > 0.0)
            }
            _ => (0.0, false),
        };
        let _ = out.rub_force.push(force);
        let _ = out.rub_contact.push(contact);
    }
    out
}

/// `a + b`, or `b` where there is no `a` yet (a sum of terms bit for bit
/// the terms' own sum, whatever the sign of a zero).
fn plus(a: Option<f64>, b: f64) -> Option<f64> {
    Some(a.map_or(b, |a| a + b))
}

/// The torque terms of the spin equation at one instant (N·m, the inertia
/// left at 0): every film's drag (a linear bearing passes no moment), every
/// rub's friction (`λ` the first rub's multiplier; none clear of the
/// casing; the first rub's own term apart too) and every unbalance (as the
/// lateral unbalance force), at the kinematics `k`, speed `speed` (rad/s)
/// and the rotor angle's direction `(cos φ, sin φ)`.
#[inline(never)]
fn torque_terms<const N: usize, const H: usize>(
    model: &Model<H>,
    k: &Kinematics<N>,
    speed: f64,
    direction: [f64; 2],
    lambda: f64,
) -> (DriveTorque, f64) {
    let load = &model.load;
    let (u, v, a) = (&k.displacement, &k.velocity, &k.acceleration);
    let pair = |x: &nalgebra::SVector<f64, N>, i: usize| [x[i], x[i + 1]];
    let mut bearings = None;
    for b in &load.bearings {
        let BearingForce::Film(film) = b.law else { continue };
        let relative = |x: &nalgebra::SVector<f64, N>| match b.housing {
            Some(p) => [x[b.journal] - x[p], x[b.journal + 1] - x[p + 1]],
            None => pair(x, b.journal),
        };
        bearings = plus(bearings, bearing_drag(&film, relative(u), relative(v), speed));
    }
    let (mut rub, mut first) = (None, 0.0);
    for (r, site) in load.rubs.iter().enumerate() {
        let position = site.position(u);
        let lambda = if r == 0 && load.rub_tolerance.is_finite() { lambda } else { 0.0 };
        let normal = site.rub.contact(position, lambda).normal_force;
        let t = rub_torque(&site.rub, position, pair(v, site.at), speed, normal);
        if r == 0 {
            first = t;
        }
        rub = plus(rub, t);
    }
    // The torque is linear in the accelerations: each group's unbalances
    // at the mean acceleration of their nodes.
    let mut unbalance = None;
    for g in &model.layout.unbalances {
        let mut sum = [0.0; 2];
        for &i in &g.coordinates {
            let i = i as usize;
            sum = [sum[0] + a[i], sum[1] + a[i + 1]];
        }
        let n = g.coordinates.len() as f64;
        let mean = [sum[0] / n, sum[1] / n];
        let t = unbalance_torque_along(n * g.magnitude, rotate(direction, g.phase), mean, model.params.gravity);
        unbalance = plus(unbalance, t);
    }
    let torque = DriveTorque {
        inertia: 0.0,
        bearings: bearings.unwrap_or(0.0),
        rub: rub.unwrap_or(0.0),
        unbalance: unbalance.unwrap_or(0.0),
    };
    (torque, first)
}

/// The velocities of every unbalance's nodes.
type UnbalanceVelocities = Vec<[f64; 2], { MAX_UNBALANCES * MAX_UNBALANCE_NODES }>;

#[inline(never)]
fn unbalance_velocities<const N: usize, const H: usize>(model: &Model<H>, k: &Kinematics<N>) -> UnbalanceVelocities {
    let mut out = Vec::new();
    for g in &model.layout.unbalances {
        for &i in &g.coordinates {
            let _ = out.push([k.velocity[i as usize], k.velocity[i as usize + 1]]);
        }
    }
    out
}

/// The drive's angular impulse over one call of `step`, summed internal
/// step by internal step with the quadrature of the Newmark step (the
/// trapezoidal rule, average acceleration), so that the spin momentum
/// balances over the step:
///
/// ```text
///   T̄ h_c = I_p (Ω(t_c + h_c) − Ω(t_c⁻)) + ∫ (T_b + T_r + T_u) dt,
/// ```
///
/// `Ω(t_c⁻)` the speed before a jump at the step's start
/// ([`Simulator::step_from`]). Each internal step adds
/// `h/2 (T(start) + T(end))` of the drag and the unbalance, with the
/// accelerations the Newmark step integrates. With the rigid casing the
/// impact law closes a loaded step with an impulse `Π` at node 19 (module
/// `contact`): the rub's angular impulse is then `f R_d s h F̄_n`, with
/// `F̄_n = F_n/2 + P/h` the step's mean normal force (the Newmark step
/// delivers `h F_n/2` at its end, the start's acceleration holds no rub
/// force after an impact, and `P` is the impulse's normal part), and the
/// velocity change `Δv = M⁻¹E Π` of the unbalance's disc nodes adds
/// `(m e/2) u⊥·Δv` each.
pub(super) struct SpinImpulse {
    /// The terms at the start of the next internal step, and the first
    /// rub's share of them.
    start: (DriveTorque, f64),
    /// `∫ (T_b + T_r + T_u) dt` so far, N·m·s, term by term.
    sum: DriveTorque,
}

impl SpinImpulse {
    /// Starts the sum at the state a step starts from (after any speed jump).
    pub(super) fn new<const N: usize, const H: usize>(model: &Model<H>, state: &State<N>) -> Self {
        let (sin, cos) = libm::sincos(state.rotor_angle);
        Self {
            start: torque_terms(model, &state.kinematics, state.speed, [cos, sin], state.multiplier),
            sum: DriveTorque::default(),
        }
    }

    /// Closes the internal step `step` that ended at `k` with the rub
    /// multiplier `lambda`: applies the impact law ([`Model::close_contact`],
    /// whose mean normal force it returns) and adds the step's angular
    /// impulse.
    #[inline(never)]
    pub(super) fn close_step<const N: usize, const H: usize, const NL: usize>(
        &mut self,
        model: &Model<H>,
        k: &mut Kinematics<N>,
        step: &InternalStep,
        lambda: f64,
    ) -> f64 {
        let (h, speed, direction) = (step.h, step.speed, step.direction);
        let end = torque_terms(model, k, speed, direction, lambda);
        let before = unbalance_velocities(model, k);
        let rigid = model.load.rigid().copied();
        let rub_velocity = rigid.map(|site| [k.velocity[site.at], k.velocity[site.at + 1]]);
        let contact_force = model.close_contact::<N, NL>(k, h, speed, lambda);
        let ((start, start_first), (end_terms, end_first)) = (self.start, end);
        let sum = &mut self.sum;
        sum.bearings += 0.5 * h * (start.bearings + end_terms.bearings);
        sum.unbalance += 0.5 * h * (start.unbalance + end_terms.unbalance);
        sum.rub += match (rigid, rub_velocity) {
            (Some(site), Some(velocity)) => {
                let position = site.position(&k.displacement);
                // f R_d s per newton of normal force (the law is linear in
                // it), at the velocity before the impulse, as `Rub::impulse`.
                let first = h * contact_force * rub_torque(&site.rub, position, velocity, speed, 1.0);
                if model.load.rubs.len() > 1 {
                    // The other (compliant) rubs by the trapezoidal rule.
                    first + 0.5 * h * ((start.rub - start_first) + (end_terms.rub - end_first))
                } else {
                    first
                }
            }
            _ => 0.5 * h * (start.rub + end_terms.rub),
        };
        let after = unbalance_velocities(model, k);
        self.start = if after == before {
            end
        } else {
            // An impact: the unbalances' share of it, and the terms at the
            // velocities the next step starts from.
            let mut n = 0;
            for g in &model.layout.unbalances {
                let [c, s] = rotate(direction, g.phase);
                for _ in &g.coordinates {
                    let (b, a) = (before[n], after[n]);
                    sum.unbalance += g.magnitude * (c * (a[1] - b[1]) - s * (a[0] - b[0]));
                    n += 1;
                }
            }
            torque_terms(model, k, speed, direction, lambda)
        };
        contact_force
    }

    /// The drive torque at the state the sum started from, with `Ω̇ = 0`,
    /// N·m (the output before any step).
    pub(super) fn at_start(&self) -> f64 {
        self.start.0.total()
    }

    /// The mean drive torque over a step of `interval` seconds in which the
    /// speed changed by `speed_change` (rad/s, a jump at its start
    /// included), N·m.
    pub(super) fn mean(&self, interval: f64, speed_change: f64, polar_inertia: f64) -> f64 {
        let s = &self.sum;
        (polar_inertia * speed_change + s.bearings + s.rub + s.unbalance) / interval
    }
}
