//! The short run of the state-bytes fuzzer (`rotorbed-fuzz state-bytes`
//! runs the long one; docs/reliability.md).

/// 20000 blobs: no panic, no NaN after an accepted state's step, no state
/// changed by a failed step, accepted bytes are exactly a state's bytes;
/// and the run reached every outcome (refusals of each kind, accepted
/// states that step and accepted states whose step fails), so it tests
/// what it claims to.
#[test]
fn mutated_state_bytes_never_panic_and_step_finite_or_fail() {
    let report = rotorbed_fuzz::state_bytes::run(20260, 20_000);
    report.print();
    assert!(report.clean());
    for kind in ["Length", "Header", "NotFinite"] {
        assert!(report.refused.get(kind).copied().unwrap_or(0) > 100, "too few refusals of kind {kind}");
    }
    assert!(report.accepted > 5_000 && report.steps_ok > 5_000);
    assert!(report.step_errors.values().sum::<u64>() > 1_000);
}
