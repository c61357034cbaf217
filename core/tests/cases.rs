//! The measurement cases are the motions they are named for: the settled
//! 8000 rpm motion stays clear of the casing (the window that ended its
//! settling was not a lull inside the start-up's intermittent rubbing),
//! and the 3000 rpm one rubs.

use rotorbed_core::cases;
use rotorbed_core::params::RPM;

/// Internal steps of `sim` over `seconds` at `rpm` in contact with the casing.
fn steps_in_contact(sim: &mut rotorbed_core::Simulator, rpm: f64, seconds: f64) -> (u32, u32) {
    let h = sim.parameters().solver.time_step;
    let n = (seconds / h) as u32;
    let mut contact = 0;
    for _ in 0..n {
        sim.step(h, rpm * RPM).expect("step");
        contact += u32::from(sim.outputs().rub_contact);
    }
    (contact, n)
}

#[test]
fn the_steady_8000_rpm_motion_stays_clear_of_the_casing() {
    let mut sim = cases::steady_8000().expect("settles");
    assert!(sim.state().time >= 2.0);
    let (contact, n) = steps_in_contact(&mut sim, 8000.0, 2.0);
    assert_eq!(contact, 0, "{contact} of {n} steps in contact after settling at t = {}", sim.state().time);
}

#[test]
fn the_3000_rpm_motion_rubs() {
    let mut sim = cases::rubbing_3000().expect("settles");
    let (contact, n) = steps_in_contact(&mut sim, 3000.0, 0.2);
    assert!(contact > n / 2, "{contact} of {n} steps in contact");
}
