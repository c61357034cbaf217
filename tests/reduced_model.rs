//! The committed reduced matrices of the core against a fresh Craig-Bampton
//! reduction of the full model, and the reduction's accuracy targets.

use nalgebra::DMatrix;
use rotorbed::full::FullShaft;
use rotorbed::reduction::{Reduction, N_MODES};
use rotorbed::study::{self, LinearRotor, SUPPORTS};
use rotorbed_core::reduced::{matrices, N_SHAFT};

fn table(t: &[[f64; N_SHAFT]; N_SHAFT]) -> DMatrix<f64> {
    DMatrix::from_fn(N_SHAFT, N_SHAFT, |i, j| t[i][j])
}

fn assert_same(name: &str, committed: &DMatrix<f64>, fresh: &DMatrix<f64>) {
    let scale = fresh.amax();
    let diff = (committed - fresh).amax();
    assert!(diff <= 1e-12 * scale, "{name} drifted: max |Δ| = {diff:e} of {scale:e}; rerun `cargo run --release -p rotorbed --bin rotorbed-reduce`");
}

/// Fails when `core/src/reduced/matrices.rs` no longer matches what the full
/// model and the reduction give today.
#[test]
fn committed_reduced_matrices_match_a_fresh_reduction() {
    let shaft = FullShaft::new();
    let red = Reduction::new(&shaft, N_MODES);
    assert_same("SHAFT_MASS", &table(&matrices::SHAFT_MASS), &red.mass);
    assert_same("SHAFT_STIFFNESS", &table(&matrices::SHAFT_STIFFNESS), &red.stiffness);
    assert_same("SHAFT_GYROSCOPIC", &table(&matrices::SHAFT_GYROSCOPIC), &red.gyroscopic);
    let w = red.weight_per_g.iter().zip(matrices::SHAFT_WEIGHT_PER_G.iter());
    assert!(w.into_iter().all(|(a, b)| (a - b).abs() <= 1e-12 * red.weight_per_g.amax()));
    let omega = shaft.rayleigh_omega();
    for k in 0..2 {
        assert!((omega[k] - matrices::RAYLEIGH_OMEGA[k]).abs() <= 1e-12 * omega[k]);
    }
}

/// The reduction keeps what the validation needs: natural frequencies below
/// 1.5 kHz within 0.5 % of the full model on 1e7 and 1e9 N/m supports, at
/// rest and at 10000 rpm, and the unbalance response at disc 2 and node 25
/// within 2 % over 500–10000 rpm.
#[test]
fn reduction_meets_frequency_and_response_targets() {
    let shaft = FullShaft::new();
    let red = Reduction::new(&shaft, N_MODES);
    for &k in &SUPPORTS {
        let full = LinearRotor::full(&shaft, k);
        let reduced = LinearRotor::reduced(&shaft, &red, k);
        let rest = study::worst_frequency_error(&full.frequencies_at_rest(), &reduced.frequencies_at_rest());
        let w = 10000.0 * rotorbed_core::params::RPM;
        let spin = study::worst_frequency_error(&full.frequencies_at(w), &reduced.frequencies_at(w));
        let resp = study::worst_response_error(&full, &reduced);
        println!(
            "supports {k:e}: frequency error {rest:.2e} at rest, {spin:.2e} at 10000 rpm; response error {resp:.2e}"
        );
        assert!(rest < 5e-3 && spin < 5e-3 && resp < 2e-2);
    }
}

/// Mass is conserved by the reduction: a rigid translation of the reduced
/// shaft (all boundary x = 1, modes 0; the static modes carry the interior
/// along exactly) has the full shaft's mass, and the weight vector sums to it.
#[test]
fn reduction_conserves_mass() {
    let shaft = FullShaft::new();
    let red = Reduction::new(&shaft, N_MODES);
    let mut rigid = nalgebra::DVector::zeros(red.len());
    for i in (0..12).step_by(2) {
        rigid[i] = 1.0;
    }
    let mass_full: f64 =
        rotorbed_core::assembly::shaft_elements().iter().map(|e| e.area() * e.length * e.material.density).sum();
    let m = (rigid.transpose() * &red.mass * &rigid)[(0, 0)];
    assert!((m - mass_full).abs() < 1e-10 * mass_full, "{m} vs {mass_full}");
    let weight_y: f64 = (1..12).step_by(2).map(|i| red.weight_per_g[i]).sum();
    assert!((-weight_y - mass_full).abs() < 1e-10 * mass_full, "boundary weight {weight_y} vs mass {mass_full}");
}
