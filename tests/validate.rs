//! `rotorbed validate`, asserted: every target of both casings.
//!
//! The default compliant casing (`rub.tolerance = inf`, the penalty law)
//! moves periodically at every faulted speed and is held to the detailed
//! targets everywhere. The rigid casing (`--casing rigid`, ζ = 1 µm) is held
//! to the same at 3000 and 8000 rpm; at 4500 rpm its grazing orbit is chaotic
//! (docs/validation.md), and its targets are those such a motion keeps: 1X
//! within 5 % and the same classification, reduced against full and h
//! against h/2.

use rotorbed::cli::validate::{checks, Args, Casing, Check};

fn run(casing: Option<Casing>) -> Vec<Check> {
    let all =
        checks(&Args { settle: 2.0, record: 2.0, params: None, casing, rotor: None, speeds_rpm: Vec::new() }).unwrap();
    for c in &all {
        println!("{:<30} {:<52} error {:.3e} limit {:.1e}", c.target, c.case, c.error, c.limit);
    }
    assert_eq!(all.len(), 44);
    all
}

fn assert_all_met(all: &[Check]) {
    let missed: Vec<_> = all.iter().filter(|c| !c.passed()).collect();
    assert!(missed.is_empty(), "missed: {missed:#?}");
}

#[test]
fn reduced_core_meets_every_target_with_the_default_compliant_casing() {
    let all = run(None);
    // Periodic targets at every faulted speed.
    assert_eq!(all.iter().filter(|c| c.target == "Poincaré period, both faults").count(), 3);
    assert_all_met(&all);
}

#[test]
fn reduced_core_meets_every_target_with_the_rigid_casing() {
    let all = run(Some(Casing::Rigid));
    // 3000 and 8000 rpm as periodic motions, 4500 rpm as a chaotic one.
    assert_eq!(all.iter().filter(|c| c.target == "Poincaré period, both faults").count(), 2);
    assert_eq!(all.iter().filter(|c| c.target == "classification, chaotic").count(), 3);
    assert!(all.iter().filter(|c| c.target == "peaks, both faults").all(|c| !c.case.starts_with("4500")));
    assert_all_met(&all);
}
