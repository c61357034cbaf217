//! Tests of the rigid disc element against results derived here
//! independently of the element code: the annulus as a solid cylinder less
//! its bore, the rigid-body limit of a thick shaft element (whose
//! gyroscopic matrix is checked against the Timoshenko analytic solutions in
//! `shaft_element.rs`), and the forward and backward whirl of a spinning
//! disc on springs. Run with `--nocapture` to see the measured errors.
use std::f64::consts::PI;

use nalgebra::{Complex, DMatrix, DVector, SMatrix, SVector};
use rotorbed_core::elements::{DiscElement, Material, ShaftElement};

type M4 = SMatrix<f64, 4, 4>;

/// `(outer diameter, inner diameter, width)`, m: a full disc, a thin disc,
/// an annulus and a thick ring.
const SAMPLE_DISCS: [(f64, f64, f64); 4] =
    [(0.060, 0.0, 0.020), (0.300, 0.0, 0.002), (0.150, 0.040, 0.025), (0.080, 0.060, 0.100)];

/// Solid cylinder of radius `r` and length `w`: (m, Ip, Id about the centre),
/// m = ρπr²w, Ip = m r²/2, Id = m (3r² + w²)/12.
fn solid_cylinder(density: f64, r: f64, w: f64) -> (f64, f64, f64) {
    let m = density * PI * r * r * w;
    (m, m * r * r / 2.0, m * (3.0 * r * r + w * w) / 12.0)
}

/// Largest entry difference relative to the largest expected entry.
fn rel_err<const R: usize, const C: usize>(actual: &SMatrix<f64, R, C>, expected: &SMatrix<f64, R, C>) -> f64 {
    (actual - expected).amax() / expected.amax()
}

#[test]
fn from_dimensions_is_the_solid_cylinder_less_its_bore() {
    let mut worst: f64 = 0.0;
    for (d_o, d_i, w) in SAMPLE_DISCS {
        let disc = DiscElement::from_dimensions(d_o, d_i, w, Material::STEEL);
        let rho = Material::STEEL.density;
        let (m_o, ip_o, id_o) = solid_cylinder(rho, d_o / 2.0, w);
        let (m_i, ip_i, id_i) = solid_cylinder(rho, d_i / 2.0, w);
        for (actual, expected) in
            [(disc.mass, m_o - m_i), (disc.polar_inertia, ip_o - ip_i), (disc.diametral_inertia, id_o - id_i)]
        {
            worst = worst.max((actual / expected - 1.0).abs());
        }
        // Perpendicular-axis theorem: Ip ≤ 2 Id, with equality for a flat disc.
        assert!(disc.polar_inertia <= 2.0 * disc.diametral_inertia);
    }
    let flat = DiscElement::from_dimensions(0.3, 0.1, 1e-7, Material::STEEL);
    assert!((2.0 * flat.diametral_inertia / flat.polar_inertia - 1.0).abs() < 1e-9);
    println!("disc from dimensions: worst relative error {worst:e}");
    assert!(worst < 1e-14);
}

#[test]
fn mass_gyroscopic_and_weight_over_the_node_dof() {
    let disc = DiscElement::new(2.5, 0.01, 0.006);
    #[rustfmt::skip]
    let mass = M4::new(
        2.5, 0.0, 0.0,   0.0,
        0.0, 2.5, 0.0,   0.0,
        0.0, 0.0, 0.006, 0.0,
        0.0, 0.0, 0.0,   0.006,
    );
    // Rows θx: Id θ̈x + Ip Ω θ̇y = Mx; θy: Id θ̈y − Ip Ω θ̇x = My.
    #[rustfmt::skip]
    let gyroscopic = M4::new(
        0.0, 0.0, 0.0,   0.0,
        0.0, 0.0, 0.0,   0.0,
        0.0, 0.0, 0.0,   0.01,
        0.0, 0.0, -0.01, 0.0,
    );
    assert_eq!(disc.mass(), mass);
    assert_eq!(disc.gyroscopic(), gyroscopic);
    let g = 9.81;
    assert_eq!(disc.weight(g), SVector::<f64, 4>::new(0.0, -2.5 * g, 0.0, 0.0));
    // Consistent with the mass, as the shaft's weight is: M times a rigid fall of −g in y.
    let fall = SVector::<f64, 4>::new(0.0, -g, 0.0, 0.0);
    assert!((disc.mass() * fall - disc.weight(g)).norm() < 1e-15 * disc.weight(g).norm());
}

/// The 8 shaft-element DOF of a rigid motion of the section at z0 with
/// `(x, y, θx, θy)` = the columns' unit values: x and y follow the section
/// with the lever arm, θy = dx/dz, θx = −dy/dz.
fn rigid_about(length: f64, z0: f64) -> SMatrix<f64, 8, 4> {
    let (a, b) = (-z0, length - z0);
    #[rustfmt::skip]
    let t = SMatrix::<f64, 8, 4>::from_row_slice(&[
        // x    y    θx    θy
        1.0, 0.0, 0.0,  a,   // x_A
        0.0, 1.0, -a,   0.0, // y_A
        0.0, 0.0, 1.0,  0.0, // θx_A
        0.0, 0.0, 0.0,  1.0, // θy_A
        1.0, 0.0, 0.0,  b,   // x_B
        0.0, 1.0, -b,   0.0, // y_B
        0.0, 0.0, 1.0,  0.0, // θx_B
        0.0, 0.0, 0.0,  1.0, // θy_B
    ]);
    t
}

#[test]
fn disc_is_the_rigid_motion_of_a_thick_shaft_element() {
    // A shaft element of the disc's dimensions moving rigidly about its
    // mid-plane carries exactly the disc's inertia: m = ρAw,
    // Id = ρIw + ρAw³/12 = m(3(r_o² + r_i²) + w²)/12, Ip = ρJw.
    let mut worst: f64 = 0.0;
    for (d_o, d_i, w) in SAMPLE_DISCS {
        let disc = DiscElement::from_dimensions(d_o, d_i, w, Material::STEEL);
        let shaft = ShaftElement::hollow(w, d_o, d_i, Material::STEEL);
        let t = rigid_about(w, w / 2.0);
        worst = worst.max(rel_err(&(t.transpose() * shaft.mass() * t), &disc.mass()));
        worst = worst.max(rel_err(&(t.transpose() * shaft.gyroscopic() * t), &disc.gyroscopic()));
    }
    println!("disc vs rigid thick shaft element: worst relative error {worst:e}");
    assert!(worst < 1e-12);
}

#[test]
fn rotational_part_of_a_short_shaft_element_gyroscopic_matrix_tends_to_the_disc() {
    // Tilting both nodes of a shaft element by the same (θx, θy) without
    // translating them: as L → 0 the section barely shears out of that
    // (Φ ∝ 1/L² → ∞) and the 8×8 gyroscopic matrix, summed over its
    // rotation DOF of A and B, tends to the disc's with Ip = ρJL. The
    // remainder is analytic: ρJL (Φ² + 1/5)/(1 + Φ)², so ~2/Φ ∝ L².
    let (d_o, d_i) = (0.06, 0.02);
    let mut last = f64::INFINITY;
    for length in [2e-2, 2e-3, 2e-4] {
        let shaft = ShaftElement::hollow(length, d_o, d_i, Material::STEEL);
        let mut tilt = SMatrix::<f64, 8, 4>::zeros();
        for node in [0, 4] {
            tilt[(node + 2, 2)] = 1.0; // θx of A and B
            tilt[(node + 3, 3)] = 1.0; // θy of A and B
        }
        let lumped: M4 = tilt.transpose() * shaft.gyroscopic() * tilt;
        let ip = Material::STEEL.density * PI * (d_o.powi(4) - d_i.powi(4)) / 32.0 * length;
        let disc = DiscElement::new(1.0, ip, 1.0);
        let err = rel_err(&lumped, &disc.gyroscopic());
        let phi = shaft.shear_parameter();
        println!("L = {length:e} m (Φ = {phi:.3e}): lumped rotation block vs disc, relative error {err:.3e}");
        assert!((lumped[(2, 3)] / ip - (phi * phi + 0.2) / (1.0 + phi).powi(2)).abs() < 1e-12);
        assert!(lumped[(2, 3)] > 0.0 && lumped[(3, 2)] < 0.0, "same sign convention as the disc");
        assert!(err < last / 50.0, "error falls as L²");
        last = err;
    }
    assert!(last < 1e-4);
}

/// Positive whirl frequencies (rad/s) of M q̈ + Ω G q̇ + K q = 0, ascending.
fn whirl_frequencies(m: &DMatrix<f64>, g: &DMatrix<f64>, k: &DMatrix<f64>, spin: f64) -> Vec<f64> {
    let n = m.nrows();
    let m_inv = m.clone().try_inverse().expect("M regular");
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    a.view_mut((0, n), (n, n)).fill_with_identity();
    a.view_mut((n, 0), (n, n)).copy_from(&(-&m_inv * k));
    a.view_mut((n, n), (n, n)).copy_from(&(-&m_inv * g * spin));
    let mut w: Vec<f64> = a.complex_eigenvalues().iter().filter(|l| l.im > 0.0).map(|l| l.im).collect();
    assert_eq!(w.len(), n);
    w.sort_by(|a, b| a.total_cmp(b));
    w
}

/// Sense of whirl of the (θx, θy) orbit of the mode at ω: the null vector φ
/// of K − ω² M + iωΩ G gives q(t) = Re(φ e^{iωt}), whose mean
/// θx θ̇y − θy θ̇x is ω Im(φ_θx φ̄_θy): positive when the tilt turns from x
/// towards y, the sense of the spin.
fn tilt_whirl_sense(m: &DMatrix<f64>, g: &DMatrix<f64>, k: &DMatrix<f64>, spin: f64, omega: f64) -> f64 {
    let d =
        DMatrix::from_fn(4, 4, |i, j| Complex::new(k[(i, j)] - omega * omega * m[(i, j)], omega * spin * g[(i, j)]));
    let svd = d.svd(false, true);
    let phi: DVector<Complex<f64>> = svd.v_t.expect("V requested").row(svd.singular_values.imin()).adjoint();
    (phi[2] * phi[3].conj()).im / ((phi[2].norm_sqr() + phi[3].norm_sqr()) / 2.0)
}

#[test]
fn spinning_disc_on_springs_whirls_forward_faster_and_with_the_spin() {
    // A full disc on linear springs k and tilt springs kθ. Translation is
    // untouched by the spin; tilt whirls at Id ω² ∓ Ip Ω ω − kθ = 0, the
    // forward mode (turning with the spin, x towards y) the faster one.
    let disc = DiscElement::from_dimensions(0.3, 0.0, 0.02, Material::STEEL);
    let (k_linear, k_angular) = (2.0e6, 4.0e4);
    let to_dyn = |a: M4| DMatrix::from_column_slice(4, 4, a.as_slice());
    let (m, g) = (to_dyn(disc.mass()), to_dyn(disc.gyroscopic()));
    let k = DMatrix::from_diagonal(&DVector::from_column_slice(&[k_linear, k_linear, k_angular, k_angular]));
    let (ip, id) = (disc.polar_inertia, disc.diametral_inertia);
    let translational = (k_linear / disc.mass).sqrt();
    let mut worst: f64 = 0.0;
    for spin in [300.0, 1000.0, 5000.0] {
        let root = ((ip * spin).powi(2) + 4.0 * id * k_angular).sqrt();
        let (forward, backward) = ((ip * spin + root) / (2.0 * id), (-ip * spin + root) / (2.0 * id));
        let w = whirl_frequencies(&m, &g, &k, spin);
        // The tilt pair may lie on either side of the translational pair:
        // pick it out by value.
        let mut tilt: Vec<f64> = w.iter().copied().filter(|x| (x / translational - 1.0).abs() > 1e-6).collect();
        assert_eq!(tilt.len(), 2, "two translational modes at √(k/m): {w:?}");
        tilt.sort_by(|a, b| a.total_cmp(b));
        let (bw, fw) = (tilt[0], tilt[1]);
        let senses = [tilt_whirl_sense(&m, &g, &k, spin, fw), tilt_whirl_sense(&m, &g, &k, spin, bw)];
        println!(
            "Ω = {spin:>5} rad/s: forward {fw:.3} rad/s (analytic {forward:.3}), backward {bw:.3} \
             (analytic {backward:.3}), senses {senses:?}"
        );
        worst = worst.max((fw / forward - 1.0).abs()).max((bw / backward - 1.0).abs());
        assert!(senses[0] > 0.999 && senses[1] < -0.999, "the faster tilt mode turns with the spin");
    }
    println!("spinning disc whirl: worst relative error {worst:e}");
    assert!(worst < 1e-10);
}
