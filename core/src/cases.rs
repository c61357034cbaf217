//! The settled motions every cost measurement starts from (the criterion
//! benchmarks, the instruction counts of `examples/step_cost.rs` and the
//! firmware's timed runs): the default rotor, both faults, compliant casing.
//!
//! * [`steady_8000`]: 8000 rpm, clear of the casing. The start-up from the
//!   static equilibrium at 8000 rpm passes through seconds of chaotic
//!   intermittent rubbing whose end depends on the last bits of the start
//!   (it ended after about 1.2 s on one build, after about 2.4 s on another whose
//!   static solver converged along another path), so a fixed settling time
//!   can land inside it: the motion is settled for at least 2 s and then
//!   until half a second has passed clear of the casing.
//! * [`rubbing_3000`]: 3000 rpm after 1 s, disc 2 rubbing all round.

use crate::params::RPM;
use crate::{Parameters, Simulator};

/// Settling before a clear window is looked for, s.
const MIN_SETTLE: f64 = 2.0;
/// A window this long with no rub contact ends the settling, s.
const CLEAR_WINDOW: f64 = 0.5;
/// Longest settling, s.
const MAX_SETTLE: f64 = 20.0;

/// The default rotor at `rpm` (rev/min) after `settle` s from its static
/// equilibrium; `None` if the defaults fail to build or a step fails.
pub fn settled(rpm: f64, settle: f64) -> Option<Simulator> {
    let params = Parameters { initial_speed: rpm * RPM, ..Parameters::default() };
    let mut sim = Simulator::new(params).ok()?;
    sim.step(settle, rpm * RPM).ok()?;
    Some(sim)
}

/// The default rotor settled at 8000 rpm clear of the casing (see the
/// module's doc); `None` if no clear window came within 20 s.
pub fn steady_8000() -> Option<Simulator> {
    let omega = 8000.0 * RPM;
    let mut sim = settled(8000.0, MIN_SETTLE)?;
    let h = sim.parameters().solver.time_step;
    let (window, mut clear) = ((CLEAR_WINDOW / h) as u32, 0);
    while clear < window {
        if sim.state().time > MAX_SETTLE {
            return None;
        }
        sim.step(h, omega).ok()?;
        clear = if sim.outputs().rub_contact { 0 } else { clear + 1 };
    }
    Some(sim)
}

/// The default rotor after 1 s at 3000 rpm, rubbing.
pub fn rubbing_3000() -> Option<Simulator> {
    settled(3000.0, 1.0)
}
