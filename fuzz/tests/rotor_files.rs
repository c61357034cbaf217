//! The shortest run of the rotor-file fuzzer (`rotorbed-fuzz rotor-files`
//! runs the long one, `scripts/test` a short one; docs/reliability.md).

/// 100 random rotor files: every broken one refused naming what was broken,
/// every valid one parsed, its models built, its equilibria and modes free
/// of panics and NaN, its supports carrying its weight; and the run both
/// built models and refused files.
#[test]
fn random_rotor_files_parse_or_are_refused_naming_the_fault() {
    let report = rotorbed_fuzz::rotor_files::run(20265, 100, 0, 2, false);
    report.print();
    assert!(report.clean());
    assert!(report.parsed > 40 && report.converged > 40, "too few valid files");
    assert!(report.refused.values().sum::<u64>() > 20, "too few broken files");
}
