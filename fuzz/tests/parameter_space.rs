//! The short run of the parameter-space fuzzer (`rotorbed-fuzz params`
//! runs the long one; docs/reliability.md).

/// 400 parameter sets with their speed programs: every invalid value is
/// refused naming its parameter, no valid one is refused as invalid, no
/// panic, no `Ok` step with a NaN, a wrong time or speed, no failed step
/// that changed the state; and the run both built and stepped simulators
/// and met step errors.
#[test]
fn random_parameter_sets_build_or_name_the_parameter_and_step_finite_or_fail() {
    let report = rotorbed_fuzz::parameter_space::run(20261, 400);
    report.print();
    assert!(report.clean());
    assert!(report.refused_named > 30, "too few invalid sets");
    assert!(report.built > 150 && report.internal_steps > 100_000);
    assert!(report.step_errors.values().sum::<u64>() > 0);
}
