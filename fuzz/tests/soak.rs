//! The short soak (`rotorbed-fuzz soak` runs 10⁷ internal steps per casing;
//! docs/reliability.md): 40000 internal steps of the default 62.5 µs
//! (2.5 s) at 10000 rpm with both faults, both casing models, every output
//! finite, and the energy bound `E(t) ≤ E(0) + W(t)` of
//! `rotorbed_fuzz::soak`: an equality to 1e-9 of the work throughput for
//! the compliant casing, and for the rigid one with the impacts taking
//! energy out. Disc 2 must rub, or the casing work would
//! not be tested.
use rotorbed_fuzz::soak::{run, Casing};

#[test]
fn short_soak_at_10000_rpm_is_finite_and_keeps_the_energy_bound() {
    for casing in [Casing::Compliant, Casing::Rigid] {
        let report = run(casing, 10000.0, 40_000);
        report.print();
        assert!(report.holds(1e-9), "{casing:?}: {report:?}");
        assert!(report.contact_steps > 1000 && report.work[2] < 0.0);
        if casing == Casing::Rigid {
            assert!(report.worst_deficit < -1e-3 * report.throughput, "the impacts took no energy: {report:?}");
        }
    }
}
