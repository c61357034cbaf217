//! The simulator's outputs: positions, rub force and contact, rotor angle,
//! and the drive torque with the bookkeeping of a step that gives it.

use super::{InternalStep, Model, Simulator};
use crate::forces::drive_torque::{bearing_drag, rub_torque, unbalance_torque_along, DriveTorque, SHAFT_POLAR_INERTIA};
use crate::reduced::{LEFT_JOURNAL, PEDESTAL, RIGHT_JOURNAL, RUB_NODE};
use crate::state::State;
use crate::stepper::Kinematics;

/// The outputs, m unless stated (the FMU's output variables).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Outputs {
    /// Disc 1 centre (mean of nodes 7 and 8), x.
    pub disk1_x: f64,
    /// Disc 1 centre, y.
    pub disk1_y: f64,
    /// Disc 2 centre (mean of nodes 18 and 19), x.
    pub disk2_x: f64,
    /// Disc 2 centre, y.
    pub disk2_y: f64,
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
        "disk1.x",
        "disk1.y",
        "disk2.x",
        "disk2.y",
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
            self.disk1_x,
            self.disk1_y,
            self.disk2_x,
            self.disk2_y,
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

impl<const N: usize, const H: usize> Simulator<N, H> {
    /// The outputs at the present state.
    pub fn outputs(&self) -> Outputs {
        let (model, state) = (&self.model, &self.state);
        let u = &state.kinematics.displacement;
        let mean = |a: [usize; 2], k: usize| 0.5 * (u[a[0] + k] + u[a[1] + k]);
        let [a, b, c, d] = model.disc_nodes;
        let (d1, d2) = ([a, b], [c, d]);
        // Touching: the step's contact carried load, or the persisting one does.
        let touching = match &model.load.rub {
            Some(rub) => rub.contact(model.load.rub_position(u), state.multiplier).normal_force > 0.0,
            None => false,
        };
        Outputs {
            disk1_x: mean(d1, 0),
            disk1_y: mean(d1, 1),
            disk2_x: mean(d2, 0),
            disk2_y: mean(d2, 1),
            journal_left_x: u[LEFT_JOURNAL],
            journal_left_y: u[LEFT_JOURNAL + 1],
            journal_right_x: u[RIGHT_JOURNAL],
            journal_right_y: u[RIGHT_JOURNAL + 1],
            pedestal_x: u[PEDESTAL],
            pedestal_y: u[PEDESTAL + 1],
            rub_normal_force: state.contact_force,
            rub_contact: touching || state.contact_force > 0.0,
            rotor_angle: state.rotor_angle,
            drive_torque: state.drive_torque,
        }
    }
}

/// The torque terms of the spin equation at one instant (N·m, the inertia
/// left at 0): both journals' drag, the rub's friction (compliant casing;
/// `λ` the rub multiplier; none clear of the casing) and both discs'
/// unbalances (half of each on each of its two nodes, as the lateral
/// unbalance force), at the kinematics `k`, speed `speed` (rad/s) and the
/// unbalances' direction `(cos φ, sin φ)` of the rotor angle φ.
fn torque_terms<const N: usize, const H: usize>(
    model: &Model<H>,
    k: &Kinematics<N>,
    speed: f64,
    direction: [f64; 2],
    lambda: f64,
) -> DriveTorque {
    let load = &model.load;
    let (u, v, a) = (&k.displacement, &k.velocity, &k.acceleration);
    let pair = |x: &nalgebra::SVector<f64, N>, i: usize| [x[i], x[i + 1]];
    let relative =
        |x: &nalgebra::SVector<f64, N>| [x[RIGHT_JOURNAL] - x[PEDESTAL], x[RIGHT_JOURNAL + 1] - x[PEDESTAL + 1]];
    let bearings = bearing_drag(&load.bearing, pair(u, LEFT_JOURNAL), pair(v, LEFT_JOURNAL), speed)
        + bearing_drag(&load.bearing, relative(u), relative(v), speed);
    let rub = match &load.rub {
        Some(rub) => {
            let position = load.rub_position(u);
            let normal = rub.contact(position, lambda).normal_force;
            rub_torque(rub, position, pair(v, RUB_NODE), speed, normal)
        }
        None => 0.0,
    };
    // The torque is linear in the accelerations: all four half unbalances at
    // the mean acceleration of their nodes.
    let mut sum = [0.0; 2];
    for &i in &model.disc_nodes {
        sum = [sum[0] + a[i], sum[1] + a[i + 1]];
    }
    let n = model.disc_nodes.len() as f64;
    let mean = [sum[0] / n, sum[1] / n];
    let unbalance = unbalance_torque_along(0.5 * n * model.params.unbalance, direction, mean, model.params.gravity);
    DriveTorque { inertia: 0.0, bearings, rub, unbalance }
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
    /// The terms at the start of the next internal step.
    start: DriveTorque,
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
    pub(super) fn close_step<const N: usize, const H: usize>(
        &mut self,
        model: &Model<H>,
        k: &mut Kinematics<N>,
        step: &InternalStep,
        lambda: f64,
    ) -> f64 {
        let (h, speed, direction) = (step.h, step.speed, step.direction);
        let end = torque_terms(model, k, speed, direction, lambda);
        let before: [[f64; 2]; 4] = model.disc_nodes.map(|i| [k.velocity[i], k.velocity[i + 1]]);
        let rub_velocity = [k.velocity[RUB_NODE], k.velocity[RUB_NODE + 1]];
        let contact_force = model.close_contact(k, h, speed, lambda);
        let sum = &mut self.sum;
        sum.bearings += 0.5 * h * (self.start.bearings + end.bearings);
        sum.unbalance += 0.5 * h * (self.start.unbalance + end.unbalance);
        sum.rub += match &model.load.rub {
            Some(rub) if model.load.rub_tolerance.is_finite() => {
                let position = model.load.rub_position(&k.displacement);
                // f R_d s per newton of normal force (the law is linear in
                // it), at the velocity before the impulse, as `Rub::impulse`.
                h * contact_force * rub_torque(rub, position, rub_velocity, speed, 1.0)
            }
            _ => 0.5 * h * (self.start.rub + end.rub),
        };
        let after: [[f64; 2]; 4] = model.disc_nodes.map(|i| [k.velocity[i], k.velocity[i + 1]]);
        self.start = if after == before {
            end
        } else {
            // An impact: the unbalances' share of it, and the terms at the
            // velocities the next step starts from.
            let half = 0.5 * model.params.unbalance;
            let [c, s] = direction;
            for (b, a) in before.iter().zip(after.iter()) {
                sum.unbalance += half * (c * (a[1] - b[1]) - s * (a[0] - b[0]));
            }
            torque_terms(model, k, speed, direction, lambda)
        };
        contact_force
    }

    /// The drive torque at the state the sum started from, with `Ω̇ = 0`,
    /// N·m (the output before any step).
    pub(super) fn at_start(&self) -> f64 {
        self.start.total()
    }

    /// The mean drive torque over a step of `interval` seconds in which the
    /// speed changed by `speed_change` (rad/s, a jump at its start
    /// included), N·m.
    pub(super) fn mean(&self, interval: f64, speed_change: f64) -> f64 {
        let s = &self.sum;
        (SHAFT_POLAR_INERTIA * speed_change + s.bearings + s.rub + s.unbalance) / interval
    }
}
