//! Tests of the Timoshenko shaft element against results derived here
//! independently of the element code: textbook closed-form matrices, exact
//! rigid-body energies, the analytic frequency equation of a simply
//! supported Timoshenko beam (at rest and spinning) and the rigid spinning
//! disc; for hollow and tapered sections the exact section integrals,
//! Euler–Bernoulli and Timoshenko frequencies of tubes, the analytic
//! flexibility of a tapered cantilever (exact for every mesh) and the
//! frequencies of tapered beams against a fine mesh of uniform steps; and,
//! bit for bit (by a hash of their bits), the solid uniform element's
//! matrices before hollow and tapered sections were added. Run with
//! `--nocapture` to see the measured errors.
use std::f64::consts::PI;

use nalgebra::{Complex, DMatrix, DVector, SMatrix};
use rotorbed_core::elements::{Material, ShaftElement};

type M8 = SMatrix<f64, 8, 8>;
type M4 = SMatrix<f64, 4, 4>;
type V8 = SMatrix<f64, 8, 1>;

/// Planar textbook DOF `(w_A, ψ_A, w_B, ψ_B)` of each bending plane as
/// (element DOF index, sign), from the DOF order
/// `[x_A, y_A, θx_A, θy_A, x_B, y_B, θx_B, θy_B]` and the right-handed
/// rotations `θy = dx/dz`, `θx = −dy/dz`.
const X_PLANE: [(usize, f64); 4] = [(0, 1.0), (3, 1.0), (4, 1.0), (7, 1.0)];
const Y_PLANE: [(usize, f64); 4] = [(1, 1.0), (2, -1.0), (5, 1.0), (6, -1.0)];

/// Elements covering slender to disc-like proportions (Φ from 0.01 to 20).
fn sample_elements() -> [ShaftElement; 4] {
    let aluminium = Material { density: 2700.0, youngs_modulus: 7.0e10, poisson_ratio: 0.33 };
    [
        ShaftElement::new(0.040, 0.020, Material::STEEL), // shaft element of the rotor
        ShaftElement::new(0.020, 0.060, Material::STEEL), // disc element of the rotor
        ShaftElement::new(0.300, 0.050, aluminium),
        ShaftElement::new(0.010, 0.020, Material::STEEL),
    ]
}

/// Diameter of a solid uniform element, m (what the solid-element tests use).
fn diameter(e: &ShaftElement) -> f64 {
    assert!(e.inner == [0.0; 2] && e.outer[0] == e.outer[1], "solid uniform element expected: {e:?}");
    e.outer[0]
}

/// Φ = 12EI/(κGAL²) with κ = 6(1+ν)/(7+6ν), G = E/(2(1+ν)), I/A = d²/16,
/// which for a solid circle reduces to Φ = (7+6ν) d² / (4 L²).
fn expected_phi(e: &ShaftElement) -> f64 {
    (7.0 + 6.0 * e.material.poisson_ratio) * diameter(e).powi(2) / (4.0 * e.length.powi(2))
}

fn area(e: &ShaftElement) -> f64 {
    PI * diameter(e).powi(2) / 4.0
}

fn second_moment(e: &ShaftElement) -> f64 {
    PI * diameter(e).powi(4) / 64.0
}

/// A planar 4×4 matrix placed in one plane of the 8 element DOF.
fn in_plane(planar: &M4, plane: &[(usize, f64); 4]) -> M8 {
    let mut m = M8::zeros();
    for (a, &(i, si)) in plane.iter().enumerate() {
        for (b, &(j, sj)) in plane.iter().enumerate() {
            m[(i, j)] = si * sj * planar[(a, b)];
        }
    }
    m
}

fn in_both_planes(planar: &M4) -> M8 {
    in_plane(planar, &X_PLANE) + in_plane(planar, &Y_PLANE)
}

/// Largest entry error relative to the largest expected entry, after
/// making the entries dimensionless (rotation DOF scaled by L), so that the
/// L- and L²-entries weigh as much as the others.
fn scaled_rel_err(actual: &M8, expected: &M8, length: f64) -> f64 {
    let s = |i: usize| if i % 4 >= 2 { 1.0 / length } else { 1.0 };
    let mut err: f64 = 0.0;
    let mut size: f64 = 0.0;
    for i in 0..8 {
        for j in 0..8 {
            err = err.max((actual[(i, j)] - expected[(i, j)]).abs() * s(i) * s(j));
            size = size.max(expected[(i, j)].abs() * s(i) * s(j));
        }
    }
    err / size
}

/// Rigid translation along x.
fn translation_x() -> V8 {
    V8::from_column_slice(&[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0])
}

/// Rigid translation along y.
fn translation_y() -> V8 {
    V8::from_column_slice(&[0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0])
}

/// Rigid rotation by 1 rad about the x axis through z0: θx = 1, y = −(z − z0).
fn rotation_about_x(length: f64, z0: f64) -> V8 {
    V8::from_column_slice(&[0.0, z0, 1.0, 0.0, 0.0, -(length - z0), 1.0, 0.0])
}

/// Rigid rotation by 1 rad about the y axis through z0: θy = 1, x = z − z0.
fn rotation_about_y(length: f64, z0: f64) -> V8 {
    V8::from_column_slice(&[-z0, 0.0, 0.0, 1.0, length - z0, 0.0, 0.0, 1.0])
}

#[test]
fn section_properties_and_shear_parameter() {
    let steel = ShaftElement::new(0.04, 0.02, Material::STEEL);
    // Cowper for ν = 0.3: 6·1.3/8.8 = 39/44.
    let kappa = steel.shear_coefficient();
    assert!((kappa - 39.0 / 44.0).abs() < 1e-15, "κ = {kappa}");
    let g = Material::STEEL.shear_modulus();
    assert!((g / (2.06e11 / 2.6) - 1.0).abs() < 1e-15, "G = {g}");
    let mut worst: f64 = 0.0;
    for e in sample_elements() {
        worst = worst.max((e.area() / area(&e) - 1.0).abs());
        worst = worst.max((e.second_moment() / second_moment(&e) - 1.0).abs());
        worst = worst.max((e.shear_parameter() / expected_phi(&e) - 1.0).abs());
    }
    println!("section properties and Φ: worst relative error {worst:e}");
    assert!(worst < 1e-14);
}

/// Przemieniecki's closed-form Timoshenko stiffness over (w_A, ψ_A, w_B, ψ_B).
fn przemieniecki_stiffness(e: &ShaftElement) -> M4 {
    let (l, phi) = (e.length, expected_phi(e));
    let ei = e.material.youngs_modulus * second_moment(e);
    #[rustfmt::skip]
    let k = M4::new(
        12.0,      6.0 * l,                 -12.0,     6.0 * l,
        6.0 * l,   (4.0 + phi) * l * l,     -6.0 * l,  (2.0 - phi) * l * l,
        -12.0,     -6.0 * l,                12.0,      -6.0 * l,
        6.0 * l,   (2.0 - phi) * l * l,     -6.0 * l,  (4.0 + phi) * l * l,
    );
    k * (ei / ((1.0 + phi) * l.powi(3)))
}

#[test]
fn stiffness_is_the_closed_form_timoshenko_stiffness() {
    let mut worst: f64 = 0.0;
    for e in sample_elements() {
        let expected = in_both_planes(&przemieniecki_stiffness(&e));
        worst = worst.max(scaled_rel_err(&e.stiffness(), &expected, e.length));
    }
    println!("stiffness vs Przemieniecki: worst relative error {worst:e}");
    assert!(worst < 1e-12);
}

/// Euler–Bernoulli consistent translational mass (Φ = 0).
fn euler_bernoulli_translational_mass(e: &ShaftElement) -> M4 {
    let l = e.length;
    #[rustfmt::skip]
    let m = M4::new(
        156.0,       22.0 * l,        54.0,        -13.0 * l,
        22.0 * l,    4.0 * l * l,     13.0 * l,    -3.0 * l * l,
        54.0,        13.0 * l,        156.0,       -22.0 * l,
        -13.0 * l,   -3.0 * l * l,    -22.0 * l,   4.0 * l * l,
    );
    m * (e.material.density * area(e) * l / 420.0)
}

/// Rayleigh rotary inertia of the Euler–Bernoulli shape functions (Φ = 0).
fn euler_bernoulli_rotary_mass(e: &ShaftElement) -> M4 {
    let l = e.length;
    #[rustfmt::skip]
    let m = M4::new(
        36.0,      3.0 * l,       -36.0,     3.0 * l,
        3.0 * l,   4.0 * l * l,   -3.0 * l,  -l * l,
        -36.0,     -3.0 * l,      36.0,      -3.0 * l,
        3.0 * l,   -l * l,        -3.0 * l,  4.0 * l * l,
    );
    m * (e.material.density * second_moment(e) / (30.0 * l))
}

#[test]
fn mass_tends_to_euler_bernoulli_when_shear_vanishes() {
    // For a solid circle Φ = (7+6ν)d²/(4L²) is set by the slenderness only,
    // so Φ → 0 is a very slender element: here Φ ≈ 2e-14.
    let e = ShaftElement::new(0.5, 0.5e-7, Material::STEEL);
    assert!(e.shear_parameter() < 1e-13);
    let translational =
        scaled_rel_err(&e.translational_mass(), &in_both_planes(&euler_bernoulli_translational_mass(&e)), e.length);
    let rotary = scaled_rel_err(&e.rotary_mass(), &in_both_planes(&euler_bernoulli_rotary_mass(&e)), e.length);
    let total = scaled_rel_err(
        &e.mass(),
        &in_both_planes(&(euler_bernoulli_translational_mass(&e) + euler_bernoulli_rotary_mass(&e))),
        e.length,
    );
    println!("Φ→0 mass vs Euler–Bernoulli: translational {translational:e}, rotary {rotary:e}, total {total:e}");
    assert!(translational < 1e-12 && rotary < 1e-12 && total < 1e-12);
}

/// Closed-form Timoshenko consistent mass for any Φ (Przemieniecki, "Theory
/// of Matrix Structural Analysis", 1968; tabulated e.g. in Friswell et al.,
/// "Dynamics of Rotating Machines", 2010, ch. 5): translational part.
fn timoshenko_translational_mass(e: &ShaftElement) -> M4 {
    let (l, p) = (e.length, expected_phi(e));
    let m1 = 312.0 + 588.0 * p + 280.0 * p * p;
    let m2 = (44.0 + 77.0 * p + 35.0 * p * p) * l;
    let m3 = 108.0 + 252.0 * p + 140.0 * p * p;
    let m4 = -(26.0 + 63.0 * p + 35.0 * p * p) * l;
    let m5 = (8.0 + 14.0 * p + 7.0 * p * p) * l * l;
    let m6 = -(6.0 + 14.0 * p + 7.0 * p * p) * l * l;
    #[rustfmt::skip]
    let m = M4::new(
        m1,  m2,  m3,  m4,
        m2,  m5, -m4,  m6,
        m3, -m4,  m1, -m2,
        m4,  m6, -m2,  m5,
    );
    m * (e.material.density * area(e) * l / (840.0 * (1.0 + p).powi(2)))
}

/// Rotary part of the same closed-form Timoshenko mass.
fn timoshenko_rotary_mass(e: &ShaftElement) -> M4 {
    let (l, p) = (e.length, expected_phi(e));
    let m7 = 36.0;
    let m8 = (3.0 - 15.0 * p) * l;
    let m9 = (4.0 + 5.0 * p + 10.0 * p * p) * l * l;
    let m10 = (-1.0 - 5.0 * p + 5.0 * p * p) * l * l;
    #[rustfmt::skip]
    let m = M4::new(
        m7,   m8,  -m7,  m8,
        m8,   m9,  -m8,  m10,
        -m7, -m8,   m7, -m8,
        m8,   m10, -m8,  m9,
    );
    m * (e.material.density * second_moment(e) / (30.0 * l * (1.0 + p).powi(2)))
}

#[test]
fn mass_is_the_closed_form_timoshenko_mass_for_any_shear_parameter() {
    let mut worst: f64 = 0.0;
    for e in sample_elements() {
        let t = in_both_planes(&timoshenko_translational_mass(&e));
        let r = in_both_planes(&timoshenko_rotary_mass(&e));
        worst = worst.max(scaled_rel_err(&e.translational_mass(), &t, e.length));
        worst = worst.max(scaled_rel_err(&e.rotary_mass(), &r, e.length));
        worst = worst.max(scaled_rel_err(&e.mass(), &(t + r), e.length));
    }
    println!("mass vs closed-form Timoshenko: worst relative error {worst:e}");
    assert!(worst < 1e-12);
}

#[test]
fn rigid_motion_carries_the_exact_kinetic_energy() {
    let mut worst: f64 = 0.0;
    for e in sample_elements() {
        let m = e.mass();
        let (l, rho) = (e.length, e.material.density);
        let element_mass = rho * area(&e) * l;
        for u in [translation_x(), translation_y()] {
            worst = worst.max(((u.transpose() * m * u)[0] / element_mass - 1.0).abs());
        }
        for z0 in [0.0, 0.3 * l, 0.5 * l, l] {
            // ∫ ρI θ² dz + ∫ ρA (z − z0)² dz for θ = 1.
            let inertia = rho * second_moment(&e) * l + rho * area(&e) * ((l - z0).powi(3) + z0.powi(3)) / 3.0;
            for u in [rotation_about_x(l, z0), rotation_about_y(l, z0)] {
                worst = worst.max(((u.transpose() * m * u)[0] / inertia - 1.0).abs());
            }
        }
    }
    println!("rigid-body kinetic energy: worst relative error {worst:e}");
    assert!(worst < 1e-13);
}

#[test]
fn rigid_body_motion_has_no_strain_energy() {
    let mut worst: f64 = 0.0;
    for e in sample_elements() {
        let k = e.stiffness();
        let l = e.length;
        for u in [
            translation_x(),
            translation_y(),
            rotation_about_x(l, 0.0),
            rotation_about_y(l, 0.0),
            rotation_about_x(l, 0.7 * l),
            rotation_about_y(l, 0.7 * l),
        ] {
            worst = worst.max((k * u).norm() / (k.norm() * u.norm()));
        }
        // Exactly four rigid-body modes: the other four eigenvalues are positive.
        let mut eig: Vec<f64> = k.symmetric_eigenvalues().iter().copied().collect();
        eig.sort_by(|a, b| a.total_cmp(b));
        assert!(eig[4] > 1e-6 * eig[7], "flexible modes {eig:?}");
    }
    println!("K u_rigid: worst relative residual {worst:e}");
    assert!(worst < 1e-14);
}

#[test]
fn mass_and_stiffness_are_symmetric_gyroscopic_is_skew_and_mass_is_positive_definite() {
    let mut worst: f64 = 0.0;
    for e in sample_elements() {
        let (m, k, g) = (e.mass(), e.stiffness(), e.gyroscopic());
        worst = worst.max((m - m.transpose()).norm() / m.norm());
        worst = worst.max((k - k.transpose()).norm() / k.norm());
        worst = worst.max((g + g.transpose()).norm() / g.norm());
        let eig = m.symmetric_eigenvalues();
        assert!(eig.min() > 1e-9 * eig.max(), "M eigenvalues {eig}");
        assert!(m.cholesky().is_some());
    }
    println!("symmetry of M, K and skew-symmetry of G: worst relative error {worst:e}");
    assert!(worst < 1e-15);
}

#[test]
fn gyroscopic_matrix_couples_the_planes_with_polar_rotary_inertia() {
    // G_ij = ∫ρJ (Nθx_i Nθy_j − Nθy_i Nθx_j) dz with θy = ψ of the x-plane,
    // θx = −ψ of the y-plane and ∫ N_ψᵀ N_ψ dz = (closed-form rotary mass)/ρI.
    let mut worst: f64 = 0.0;
    for e in sample_elements() {
        let rho_j = e.material.density * PI * diameter(&e).powi(4) / 32.0;
        let r = timoshenko_rotary_mass(&e) / (e.material.density * second_moment(&e));
        // Coefficient of ψ_a in θx and θy for each element DOF.
        let mut theta_x = [[0.0; 4]; 8];
        let mut theta_y = [[0.0; 4]; 8];
        for a in 0..4 {
            let (i, s) = Y_PLANE[a];
            theta_x[i][a] = -s;
            let (i, s) = X_PLANE[a];
            theta_y[i][a] = s;
        }
        let mut expected = M8::zeros();
        for i in 0..8 {
            for j in 0..8 {
                for a in 0..4 {
                    for b in 0..4 {
                        expected[(i, j)] +=
                            rho_j * r[(a, b)] * (theta_x[i][a] * theta_y[j][b] - theta_y[i][a] * theta_x[j][b]);
                    }
                }
            }
        }
        worst = worst.max(scaled_rel_err(&e.gyroscopic(), &expected, e.length));
    }
    println!("G vs closed form: worst relative error {worst:e}");
    assert!(worst < 1e-12);
}

#[test]
fn gyroscopic_matrix_of_a_rigid_spin_is_the_polar_inertia() {
    let mut worst: f64 = 0.0;
    for e in sample_elements() {
        let g = e.gyroscopic();
        let l = e.length;
        let polar_inertia = e.material.density * PI * diameter(&e).powi(4) / 32.0 * l; // ρJL
        for z0 in [0.0, 0.5 * l, 0.8 * l] {
            let (rx, ry) = (rotation_about_x(l, z0), rotation_about_y(l, z0));
            // Disc limit: row θx couples to θy with +Ip, row θy to θx with −Ip.
            worst = worst.max(((rx.transpose() * g * ry)[0] / polar_inertia - 1.0).abs());
            worst = worst.max(((ry.transpose() * g * rx)[0] / polar_inertia + 1.0).abs());
        }
        // A translating section does not rotate: no gyroscopic moment.
        for u in [translation_x(), translation_y()] {
            worst = worst.max((g * u).norm() * l / (g.norm()));
        }
    }
    println!("rigid spin: worst relative error {worst:e}");
    assert!(worst < 1e-13);
}

/// Cholesky-reduced natural frequencies (rad/s) of K φ = ω² M φ, ascending.
fn natural_frequencies(k: &DMatrix<f64>, m: &DMatrix<f64>) -> Vec<f64> {
    let l = m.clone().cholesky().expect("M positive definite").l();
    let l_inv = l.try_inverse().expect("regular Cholesky factor");
    let a = &l_inv * k * l_inv.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let mut w: Vec<f64> = a.symmetric_eigenvalues().iter().map(|&x| x.sqrt()).collect();
    w.sort_by(|a, b| a.total_cmp(b));
    w
}

/// Uniform beam of `n` equal elements with 4 DOF per node, all DOF free.
fn assemble(e: &ShaftElement, n: usize) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    assemble_chain(&vec![*e; n])
}

/// Beam of the `elements` in order along z, with 4 DOF per node, all DOF
/// free: (M, K, G).
fn assemble_chain(elements: &[ShaftElement]) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let size = 4 * (elements.len() + 1);
    let (mut m, mut k, mut g) = (DMatrix::zeros(size, size), DMatrix::zeros(size, size), DMatrix::zeros(size, size));
    for (el, e) in elements.iter().enumerate() {
        let (me, ke, ge) = (e.mass(), e.stiffness(), e.gyroscopic());
        for i in 0..8 {
            for j in 0..8 {
                let (gi, gj) = (4 * el + i, 4 * el + j);
                m[(gi, gj)] += me[(i, j)];
                k[(gi, gj)] += ke[(i, j)];
                g[(gi, gj)] += ge[(i, j)];
            }
        }
    }
    (m, k, g)
}

/// Keep only the DOF in `keep`.
fn restrict(a: &DMatrix<f64>, keep: &[usize]) -> DMatrix<f64> {
    DMatrix::from_fn(keep.len(), keep.len(), |i, j| a[(keep[i], keep[j])])
}

/// Lowest (bending) root ω² of the simply supported Timoshenko beam, mode
/// `n`: with w = W sin kz, ψ = Ψ cos kz, k = nπ/L, the equations
/// ρA ẅ = κGA (w'' − ψ'), ρI ψ̈ = EI ψ'' + κGA (w' − ψ) give
/// (κGAk² − ρAω²)(EIk² + κGA − ρIω²) − (κGAk)² = 0.
fn timoshenko_simply_supported(e: &ShaftElement, total_length: f64, n: usize) -> f64 {
    let nu = e.material.poisson_ratio;
    let (a, i) = (area(e), second_moment(e));
    let kappa = 6.0 * (1.0 + nu) / (7.0 + 6.0 * nu);
    timoshenko_simply_supported_section(&e.material, a, i, kappa, total_length, n)
}

/// [`timoshenko_simply_supported`] for a section of area `a` (m²), second
/// moment `i` (m⁴) and shear coefficient `kappa`.
fn timoshenko_simply_supported_section(
    material: &Material,
    a: f64,
    i: f64,
    kappa: f64,
    total_length: f64,
    n: usize,
) -> f64 {
    let k = n as f64 * PI / total_length;
    let rho = material.density;
    let ei = material.youngs_modulus * i;
    let nu = material.poisson_ratio;
    let kga = kappa * material.youngs_modulus / (2.0 * (1.0 + nu)) * a;
    let qa = rho * a * rho * i;
    let qb = rho * a * (ei * k * k + kga) + rho * i * kga * k * k;
    let qc = kga * ei * k.powi(4);
    // Smaller root of qa ω⁴ − qb ω² + qc = 0, without cancellation.
    (2.0 * qc / (qb + (qb * qb - 4.0 * qa * qc).sqrt())).sqrt()
}

#[test]
fn simply_supported_stocky_beam_has_timoshenko_frequencies() {
    // L/d = 5, steel. The shear strain of a two-node element is constant, so
    // where shear matters the frequency error falls only as h²: mode 3 is
    // 0.2 % high with 24 elements, hence 60.
    let (total_length, diameter, n_el) = (1.0, 0.2, 60);
    let e = ShaftElement::new(total_length / n_el as f64, diameter, Material::STEEL);
    let (m, k, _) = assemble(&e, n_el);
    let rho_a = Material::STEEL.density * area(&e);
    let ei = Material::STEEL.youngs_modulus * second_moment(&e);
    let mut worst: f64 = 0.0;
    for (name, plane) in [("x–z", [0, 3]), ("y–z", [1, 2])] {
        // One plane, pinned: deflection fixed at both end nodes.
        let keep: Vec<usize> = (0..=n_el)
            .flat_map(|node| plane.map(|d| 4 * node + d))
            .filter(|&dof| dof != plane[0] && dof != 4 * n_el + plane[0])
            .collect();
        let w = natural_frequencies(&restrict(&k, &keep), &restrict(&m, &keep));
        for mode in 1..=3 {
            let exact = timoshenko_simply_supported(&e, total_length, mode);
            let euler_bernoulli = (mode as f64 * PI / total_length).powi(2) * (ei / rho_a).sqrt();
            let err = (w[mode - 1] / exact - 1.0).abs();
            let shear_and_rotary = 1.0 - w[mode - 1] / euler_bernoulli;
            println!(
                "{name} mode {mode}: FE {:.3} rad/s, Timoshenko {exact:.3}, error {err:.2e}, \
                 below Euler–Bernoulli by {:.2} %",
                w[mode - 1],
                100.0 * shear_and_rotary
            );
            worst = worst.max(err);
            // The shear and rotary terms matter here (4.5 % already for mode 1),
            // so losing either would fail the 0.1 % check.
            assert!(shear_and_rotary > 0.04, "mode {mode} too close to Euler–Bernoulli");
        }
    }
    println!("simply supported Timoshenko beam: worst relative error {worst:e}");
    assert!(worst < 1e-3);
}

/// Positive whirl frequencies (rad/s) of M q̈ + Ω G q̇ + K q = 0, ascending,
/// from the eigenvalues λ = ±iω of the first-order form.
fn whirl_frequencies(m: &DMatrix<f64>, g: &DMatrix<f64>, k: &DMatrix<f64>, spin: f64) -> Vec<f64> {
    let n = m.nrows();
    let m_inv = m.clone().cholesky().expect("M positive definite").inverse();
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    a.view_mut((0, n), (n, n)).fill_with_identity();
    a.view_mut((n, 0), (n, n)).copy_from(&(-&m_inv * k));
    a.view_mut((n, n), (n, n)).copy_from(&(-&m_inv * g * spin));
    let eig = a.complex_eigenvalues();
    let mut w: Vec<f64> = eig.iter().filter(|l| l.im > 0.0).map(|l| l.im).collect();
    assert_eq!(w.len(), n, "undamped whirl eigenvalues {eig}");
    w.sort_by(|a, b| a.total_cmp(b));
    w
}

/// Mode φ at whirl frequency ω > 0: the null vector of K − ω² M + iωΩ G, so
/// that q(t) = Re(φ e^{iωt}).
fn whirl_mode(m: &DMatrix<f64>, g: &DMatrix<f64>, k: &DMatrix<f64>, spin: f64, omega: f64) -> DVector<Complex<f64>> {
    let d = DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| {
        Complex::new(k[(i, j)] - omega * omega * m[(i, j)], omega * spin * g[(i, j)])
    });
    let svd = d.svd(false, true);
    let smallest = svd.singular_values.imin();
    svd.v_t.expect("V requested").row(smallest).adjoint()
}

/// Sense of whirl of q(t) = Re(φ e^{iωt}), ω > 0, over the DOF pairs
/// (a, b): the mean of q_a q̇_b − q_b q̇_a is ω Im(φ_a φ̄_b), positive when
/// the orbit turns from a towards b. Normalised to ±1 for circular orbits.
fn whirl_sense(phi: &DVector<Complex<f64>>, pairs: &[(usize, usize)]) -> f64 {
    let areal: f64 = pairs.iter().map(|&(a, b)| (phi[a] * phi[b].conj()).im).sum();
    let size: f64 = pairs.iter().map(|&(a, b)| (phi[a].norm_sqr() + phi[b].norm_sqr()) / 2.0).sum();
    areal / size
}

#[test]
fn rigid_rotor_forward_whirl_rises_with_speed_and_turns_with_the_spin() {
    // The disc element of the rotor (L = 20 mm, d = 60 mm), moving rigidly:
    // q = T r with r = (x, y, θx, θy) of the section at mid-length.
    let e = ShaftElement::new(0.020, 0.060, Material::STEEL);
    let l = e.length;
    let t = DMatrix::from_columns(&[
        DVector::from_column_slice(translation_x().as_slice()),
        DVector::from_column_slice(translation_y().as_slice()),
        DVector::from_column_slice(rotation_about_x(l, l / 2.0).as_slice()),
        DVector::from_column_slice(rotation_about_y(l, l / 2.0).as_slice()),
    ]);
    let to_dyn = |a: M8| DMatrix::from_column_slice(8, 8, a.as_slice());
    let project = |a: M8| t.transpose() * to_dyn(a) * &t;
    let (m, g) = (project(e.mass()), project(e.gyroscopic()));
    // Rigid disc: m = ρAL, Id = ρIL + ρAL³/12 about the centre, Ip = ρJL.
    let rho = e.material.density;
    let mass = rho * area(&e) * l;
    let id = rho * second_moment(&e) * l + rho * area(&e) * l.powi(3) / 12.0;
    let ip = rho * PI * diameter(&e).powi(4) / 32.0 * l;
    // Linear springs on the centre and angular springs on the tilt, added to
    // the (rigid, so vanishing) element stiffness.
    let (k_linear, k_angular) = (1.0e6, 5.0e4);
    let k = project(e.stiffness())
        + DMatrix::from_diagonal(&DVector::from_column_slice(&[k_linear, k_linear, k_angular, k_angular]));
    let translational = (k_linear / mass).sqrt();

    let mut worst: f64 = 0.0;
    let (mut last_forward, mut last_backward) = (0.0, f64::INFINITY);
    for spin in [0.0, 500.0, 1000.0, 3000.0, 10000.0] {
        // Id ω² ∓ Ip Ω ω − k = 0: forward (−) and backward (+) tilt whirl.
        let root = ((ip * spin).powi(2) + 4.0 * id * k_angular).sqrt();
        let forward = (ip * spin + root) / (2.0 * id);
        let backward = (-ip * spin + root) / (2.0 * id);
        let w = whirl_frequencies(&m, &g, &k, spin);
        // Translational pair first (well below the tilt modes), then the tilt modes.
        worst = worst.max((w[0] / translational - 1.0).abs());
        worst = worst.max((w[1] / translational - 1.0).abs());
        let tilt = [w[2], w[3]];
        if spin == 0.0 {
            worst = worst.max((tilt[0] / forward - 1.0).abs().max((tilt[1] / forward - 1.0).abs()));
            continue;
        }
        // Tell the modes apart by how (θx, θy) turns.
        let sense = tilt.map(|w| whirl_sense(&whirl_mode(&m, &g, &k, spin, w), &[(2, 3)]));
        let (fw, bw) = if sense[0] > 0.0 { (tilt[0], tilt[1]) } else { (tilt[1], tilt[0]) };
        println!(
            "Ω = {spin:>6} rad/s: forward {fw:.3} rad/s (analytic {forward:.3}), \
             backward {bw:.3} (analytic {backward:.3}), senses {sense:?}"
        );
        assert!(sense[0] * sense[1] < 0.0, "one forward and one backward mode");
        assert!(sense.iter().all(|s| (s.abs() - 1.0).abs() < 1e-9), "circular tilt orbits");
        worst = worst.max((fw / forward - 1.0).abs());
        worst = worst.max((bw / backward - 1.0).abs());
        assert!(fw > last_forward && bw < last_backward, "forward rises, backward falls");
        (last_forward, last_backward) = (fw, bw);
    }
    println!("rigid rotor whirl: worst relative error {worst:e}");
    assert!(worst < 1e-8);
}

/// Bending-branch whirl frequency of the spinning simply supported
/// Timoshenko shaft, mode `n`, forward (`direction = 1`) or backward (−1).
/// With w = x + iy, ψ = ψx + iψy = θy − iθx, the rotary equation gains
/// −iρJΩψ̇, so for w ∝ sin kz e^{iνt} (ν > 0 forward, ν < 0 backward):
/// (κGAk² − ρAν²)(EIk² + κGA − ρIν² + ρJΩν) − (κGAk)² = 0.
fn spinning_timoshenko_simply_supported(
    e: &ShaftElement,
    total_length: f64,
    n: usize,
    spin: f64,
    direction: f64,
) -> f64 {
    let k = n as f64 * PI / total_length;
    let rho = e.material.density;
    let (a, i) = (area(e), second_moment(e));
    let ei = e.material.youngs_modulus * i;
    let nu = e.material.poisson_ratio;
    let kga = 6.0 * (1.0 + nu) / (7.0 + 6.0 * nu) * e.material.youngs_modulus / (2.0 * (1.0 + nu)) * a;
    let f = |w: f64| {
        let s = direction * w;
        (kga * k * k - rho * a * s * s) * (ei * k * k + kga - rho * i * s * s + rho * 2.0 * i * spin * s)
            - (kga * k).powi(2)
    };
    // f > 0 at rest; bracket the first sign change, then bisect.
    let step = (ei / (rho * a)).sqrt() * k * k / 1000.0;
    let mut hi = step;
    while f(hi) > 0.0 {
        hi += step;
    }
    let mut lo = hi - step;
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn spinning_simply_supported_shaft_whirls_as_the_timoshenko_analytic_solution() {
    // L/d = 10, so that 32 elements (kept few for the eigen solver) reach
    // 0.1 % on three modes.
    let (total_length, diameter, n_el) = (1.0, 0.1, 32);
    let e = ShaftElement::new(total_length / n_el as f64, diameter, Material::STEEL);
    let (m, k, g) = assemble(&e, n_el);
    // Pinned: x and y fixed at both end nodes.
    let fixed = [0, 1, 4 * n_el, 4 * n_el + 1];
    let keep: Vec<usize> = (0..4 * (n_el + 1)).filter(|d| !fixed.contains(d)).collect();
    let (m, k, g) = (restrict(&m, &keep), restrict(&k, &keep), restrict(&g, &keep));
    // (x, y) of every free-deflection node, in the restricted numbering.
    let xy: Vec<(usize, usize)> = (1..n_el).map(|node| (4 * node - 2, 4 * node - 1)).collect();
    let spin = 4000.0; // rad/s, about three times the first critical speed
    let w = whirl_frequencies(&m, &g, &k, spin);
    let (mut forward, mut backward) = (Vec::new(), Vec::new());
    for &wi in w.iter().take(6) {
        let sense = whirl_sense(&whirl_mode(&m, &g, &k, spin, wi), &xy);
        assert!((sense.abs() - 1.0).abs() < 1e-6, "circular whirl, sense {sense}");
        if sense > 0.0 {
            forward.push(wi)
        } else {
            backward.push(wi)
        }
    }
    assert_eq!((forward.len(), backward.len()), (3, 3));
    let mut worst: f64 = 0.0;
    for mode in 1..=3 {
        let fw = spinning_timoshenko_simply_supported(&e, total_length, mode, spin, 1.0);
        let bw = spinning_timoshenko_simply_supported(&e, total_length, mode, spin, -1.0);
        let (fe_fw, fe_bw) = (forward[mode - 1], backward[mode - 1]);
        println!(
            "mode {mode}: forward FE {fe_fw:.3} / analytic {fw:.3}, backward FE {fe_bw:.3} / analytic {bw:.3} rad/s"
        );
        worst = worst.max((fe_fw / fw - 1.0).abs()).max((fe_bw / bw - 1.0).abs());
        // The gyroscopic split is far larger than the tolerance.
        assert!(fw / bw - 1.0 > 0.01, "split of mode {mode}");
    }
    println!("spinning simply supported shaft: worst relative error {worst:e}");
    assert!(worst < 1e-3);
}

// ---------------------------------------------------------------------------
// Hollow and tapered sections.

/// Cowper (1966), hollow circular tube of diameter ratio m = d_i/d_o:
/// κ = 6(1+ν)(1+m²)² / ((7+6ν)(1+m²)² + (20+12ν)m²).
fn cowper_tube(nu: f64, m: f64) -> f64 {
    let s = (1.0 + m * m).powi(2);
    6.0 * (1.0 + nu) * s / ((7.0 + 6.0 * nu) * s + (20.0 + 12.0 * nu) * m * m)
}

fn tube_area(d_o: f64, d_i: f64) -> f64 {
    PI * (d_o.powi(2) - d_i.powi(2)) / 4.0
}

fn tube_second_moment(d_o: f64, d_i: f64) -> f64 {
    PI * (d_o.powi(4) - d_i.powi(4)) / 64.0
}

fn aluminium() -> Material {
    Material { density: 2700.0, youngs_modulus: 7.0e10, poisson_ratio: 0.33 }
}

/// Uniform tubes from thick- to thin-walled.
fn sample_tubes() -> [ShaftElement; 3] {
    [
        ShaftElement::hollow(0.040, 0.020, 0.012, Material::STEEL),
        ShaftElement::hollow(0.020, 0.060, 0.054, Material::STEEL), // thin wall, disc-like proportions
        ShaftElement::hollow(0.300, 0.050, 0.010, aluminium()),
    ]
}

/// Tapered elements: a solid frustum, a tube widening outside while its
/// bore narrows, and a conical bore closing at B.
fn sample_tapered() -> [ShaftElement; 3] {
    [
        ShaftElement::tapered(0.040, [0.030, 0.020], [0.0, 0.0], Material::STEEL),
        ShaftElement::tapered(0.020, [0.060, 0.080], [0.030, 0.020], Material::STEEL),
        ShaftElement::tapered(0.300, [0.050, 0.020], [0.040, 0.0], aluminium()),
    ]
}

/// Polynomial in z as coefficients of ascending powers.
type Poly = Vec<f64>;

fn poly_mul(p: &[f64], q: &[f64]) -> Poly {
    let mut r = vec![0.0; p.len() + q.len() - 1];
    for (i, a) in p.iter().enumerate() {
        for (j, b) in q.iter().enumerate() {
            r[i + j] += a * b;
        }
    }
    r
}

fn poly_sub(p: &[f64], q: &[f64]) -> Poly {
    (0..p.len().max(q.len())).map(|i| p.get(i).unwrap_or(&0.0) - q.get(i).unwrap_or(&0.0)).collect()
}

fn poly_scale(p: &[f64], s: f64) -> Poly {
    p.iter().map(|c| c * s).collect()
}

/// `∫₀ᴸ p(z) dz`, exactly.
fn poly_integral(p: &[f64], length: f64) -> f64 {
    p.iter().enumerate().map(|(k, c)| c * length.powi(k as i32 + 1) / (k as f64 + 1.0)).sum()
}

/// `d(z)` linear from `d[0]` at z = 0 to `d[1]` at z = L.
fn linear(d: [f64; 2], length: f64) -> Poly {
    vec![d[0], (d[1] - d[0]) / length]
}

/// `A(z) = π (d_o² − d_i²)/4` of the element's linear diameters, m².
fn area_poly(e: &ShaftElement) -> Poly {
    let (o, i) = (linear(e.outer, e.length), linear(e.inner, e.length));
    poly_scale(&poly_sub(&poly_mul(&o, &o), &poly_mul(&i, &i)), PI / 4.0)
}

/// `I(z) = π (d_o⁴ − d_i⁴)/64` of the element's linear diameters, m⁴.
fn second_moment_poly(e: &ShaftElement) -> Poly {
    let (o, i) = (linear(e.outer, e.length), linear(e.inner, e.length));
    let (o2, i2) = (poly_mul(&o, &o), poly_mul(&i, &i));
    poly_scale(&poly_sub(&poly_mul(&o2, &o2), &poly_mul(&i2, &i2)), PI / 64.0)
}

/// Volume of a cone frustum of end diameters `a`, `b` and length `l`:
/// `π l (R² + R r + r²)/3`.
fn frustum_volume(a: f64, b: f64, l: f64) -> f64 {
    let (r1, r2) = (a / 2.0, b / 2.0);
    PI * l * (r1 * r1 + r1 * r2 + r2 * r2) / 3.0
}

#[test]
fn hollow_tube_section_and_shear_coefficient() {
    // The reference formula typed here against Cowper's two limits: the solid
    // circle, 6(1+ν)/(7+6ν) = 39/44 at ν = 0.3, and the thin-walled tube,
    // 2(1+ν)/(4+3ν) at m = 1.
    assert!((cowper_tube(0.3, 0.0) - 39.0 / 44.0).abs() < 1e-15);
    assert!((cowper_tube(0.3, 1.0) - 2.6 / 4.9).abs() < 1e-15);
    let mut worst: f64 = 0.0;
    for e in sample_tubes() {
        let (d_o, d_i, l) = (e.outer[0], e.inner[0], e.length);
        let mat = e.material;
        let (a, i) = (tube_area(d_o, d_i), tube_second_moment(d_o, d_i));
        let kappa = cowper_tube(mat.poisson_ratio, d_i / d_o);
        let g = mat.youngs_modulus / (2.0 * (1.0 + mat.poisson_ratio));
        let phi = 12.0 * mat.youngs_modulus * i / (kappa * g * a * l * l);
        for (actual, expected) in [
            (e.area(), a),
            (e.second_moment(), i),
            (e.shear_coefficient(), kappa),
            (e.shear_parameter(), phi),
            (e.mass_total(), mat.density * a * l),
            (e.polar_inertia(), mat.density * PI * (d_o.powi(4) - d_i.powi(4)) / 32.0 * l),
        ] {
            worst = worst.max((actual / expected - 1.0).abs());
        }
        // A tube is well below the solid section's κ (0.55 against 0.89 for the thin wall).
        assert!(e.shear_coefficient() < 0.99 * ShaftElement::new(l, d_o, mat).shear_coefficient());
    }
    println!("tube section constants, κ and Φ: worst relative error {worst:e}");
    assert!(worst < 1e-14);
}

/// Checks the rigid-body inertia of `e` against the exact integrals of its
/// section polynomials; returns the worst relative error.
fn rigid_inertia_error(e: &ShaftElement) -> f64 {
    let (l, rho) = (e.length, e.material.density);
    let (a, i) = (area_poly(e), second_moment_poly(e));
    let mass = rho * poly_integral(&a, l);
    let first = rho * poly_integral(&poly_mul(&a, &[0.0, 1.0]), l);
    let second = rho * poly_integral(&poly_mul(&a, &[0.0, 0.0, 1.0]), l);
    let rotary = rho * poly_integral(&i, l);
    let polar = 2.0 * rotary;
    let (m, m_t, m_r, g) = (e.mass(), e.translational_mass(), e.rotary_mass(), e.gyroscopic());
    let quad = |a: &M8, u: &V8, v: &V8| (u.transpose() * a * v)[0];
    let mut worst: f64 = 0.0;
    let mut check = |actual: f64, expected: f64| worst = worst.max((actual / expected - 1.0).abs());
    check(e.mass_total(), mass);
    check(e.polar_inertia(), polar);
    for u in [translation_x(), translation_y()] {
        // 1ᵀ M_T 1 per plane is the element mass; the rotary inertia does not see a translation.
        check(quad(&m_t, &u, &u), mass);
        check(quad(&m, &u, &u), mass);
        assert!(quad(&m_r, &u, &u).abs() < 1e-14 * mass, "rotary inertia of a translation");
        // A translating section does not rotate: no gyroscopic moment.
        assert!((g * u).norm() * l < 1e-13 * g.norm(), "gyroscopic moment of a translation");
    }
    for z0 in [0.0, 0.3 * l, 0.5 * l, l] {
        // ∫ ρI θ² dz + ∫ ρA (z − z0)² dz for θ = 1.
        let inertia = rotary + second - 2.0 * z0 * first + z0 * z0 * mass;
        let (rx, ry) = (rotation_about_x(l, z0), rotation_about_y(l, z0));
        for u in [rx, ry] {
            check(quad(&m_r, &u, &u), rotary);
            check(quad(&m, &u, &u), inertia);
        }
        // Rigid spin: row θx couples to θy with +Ip, row θy to θx with −Ip.
        check(quad(&g, &rx, &ry), polar);
        check(-quad(&g, &ry, &rx), polar);
    }
    worst
}

#[test]
fn hollow_tube_rigid_motion_carries_its_mass_and_inertia() {
    let mut worst: f64 = 0.0;
    for e in sample_tubes() {
        // The tube's closed forms, ρπ(d_o² − d_i²)/4·L and ρπ(d_o⁴ − d_i⁴)/32·L,
        // before the general polynomial integrals.
        let (d_o, d_i, l, rho) = (e.outer[0], e.inner[0], e.length, e.material.density);
        let mass = rho * PI * (d_o * d_o - d_i * d_i) / 4.0 * l;
        let tx = translation_x();
        worst = worst.max(((tx.transpose() * e.translational_mass() * tx)[0] / mass - 1.0).abs());
        let polar = rho * PI * (d_o.powi(4) - d_i.powi(4)) / 32.0 * l;
        let (rx, ry) = (rotation_about_x(l, 0.5 * l), rotation_about_y(l, 0.5 * l));
        worst = worst.max(((rx.transpose() * e.gyroscopic() * ry)[0] / polar - 1.0).abs());
        worst = worst.max(rigid_inertia_error(&e));
    }
    println!("tube rigid-body inertia: worst relative error {worst:e}");
    assert!(worst < 1e-13);
}

#[test]
fn tapered_element_carries_the_frustum_mass_and_inertia() {
    let mut worst: f64 = 0.0;
    for e in sample_tapered() {
        assert!(!e.is_uniform());
        let (l, rho) = (e.length, e.material.density);
        // Frustum volumes, outer minus bore.
        let volume = frustum_volume(e.outer[0], e.outer[1], l) - frustum_volume(e.inner[0], e.inner[1], l);
        let mut check = |actual: f64, expected: f64| worst = worst.max((actual / expected - 1.0).abs());
        check(e.mass_total(), rho * volume);
        let tx = translation_x();
        check((tx.transpose() * e.translational_mass() * tx)[0], rho * volume);
        // The section: its ends, its middle and its length means.
        for xi in [0.0, 0.5, 1.0] {
            let d_o = (1.0 - xi) * e.outer[0] + xi * e.outer[1];
            let d_i = (1.0 - xi) * e.inner[0] + xi * e.inner[1];
            check(e.area_at(xi), tube_area(d_o, d_i));
            check(e.second_moment_at(xi), tube_second_moment(d_o, d_i));
        }
        check(e.area(), poly_integral(&area_poly(&e), l) / l);
        check(e.second_moment(), poly_integral(&second_moment_poly(&e), l) / l);
        worst = worst.max(rigid_inertia_error(&e));
    }
    println!("tapered element mass and rigid-body inertia: worst relative error {worst:e}");
    assert!(worst < 1e-13);
}

#[test]
fn tapered_matrices_are_symmetric_and_rigid_motion_is_strain_free() {
    let mut worst: f64 = 0.0;
    for e in sample_tapered() {
        let (m, k, g) = (e.mass(), e.stiffness(), e.gyroscopic());
        worst = worst.max((m - m.transpose()).norm() / m.norm());
        worst = worst.max((k - k.transpose()).norm() / k.norm());
        worst = worst.max((g + g.transpose()).norm() / g.norm());
        assert!(m.cholesky().is_some(), "M positive definite");
        let l = e.length;
        for u in [
            translation_x(),
            translation_y(),
            rotation_about_x(l, 0.0),
            rotation_about_y(l, 0.0),
            rotation_about_x(l, 0.7 * l),
            rotation_about_y(l, 0.7 * l),
        ] {
            worst = worst.max((k * u).norm() / (k.norm() * u.norm()));
        }
        let mut eig: Vec<f64> = k.symmetric_eigenvalues().iter().copied().collect();
        eig.sort_by(|a, b| a.total_cmp(b));
        assert!(eig[4] > 1e-6 * eig[7], "flexible modes {eig:?}");
    }
    println!("tapered symmetry and rigid-body strain: worst relative error {worst:e}");
    assert!(worst < 1e-14);
}

#[test]
fn tapered_element_is_continuous_with_the_uniform_element() {
    // Equal ends: the uniform element itself (the solid one bit for bit).
    let solid = ShaftElement::new(0.04, 0.02, Material::STEEL);
    let as_tapered = ShaftElement::tapered(0.04, [0.02; 2], [0.0; 2], Material::STEEL);
    assert_eq!(as_tapered, solid);
    assert_eq!(as_tapered.mass(), solid.mass());
    assert_eq!(as_tapered.stiffness(), solid.stiffness());
    assert_eq!(as_tapered.gyroscopic(), solid.gyroscopic());
    // Ends a relative 1e-9 apart take the varying-section path (5-point rule,
    // A and I inside the integrals, for the mass and gyroscopic matrices; the
    // exact flexibility for the stiffness), whose matrices must then be
    // within about 1e-9 of the uniform path's (4-point rule, constants outside).
    let eps = 1e-9;
    let mut worst: f64 = 0.0;
    for uniform in [sample_elements().as_slice(), sample_tubes().as_slice()].concat() {
        let (d_o, d_i) = (uniform.outer[0], uniform.inner[0]);
        let e =
            ShaftElement::tapered(uniform.length, [d_o, d_o * (1.0 + eps)], [d_i, d_i * (1.0 + eps)], uniform.material);
        assert!(!e.is_uniform());
        for (a, b) in [
            (e.translational_mass(), uniform.translational_mass()),
            (e.rotary_mass(), uniform.rotary_mass()),
            (e.stiffness(), uniform.stiffness()),
            (e.gyroscopic(), uniform.gyroscopic()),
        ] {
            worst = worst.max(scaled_rel_err(&a, &b, e.length));
        }
    }
    println!("tapered path with ends 1e-9 apart vs uniform path: worst relative difference {worst:e}");
    assert!(worst < 10.0 * eps);
}

/// Simply supported frequencies (rad/s, ascending) of one bending plane of a
/// beam of `elements`: deflection fixed at both end nodes.
fn simply_supported_frequencies(elements: &[ShaftElement], plane: [usize; 2]) -> Vec<f64> {
    let n_el = elements.len();
    let (m, k, _) = assemble_chain(elements);
    let keep: Vec<usize> = (0..=n_el)
        .flat_map(|node| plane.map(|d| 4 * node + d))
        .filter(|&dof| dof != plane[0] && dof != 4 * n_el + plane[0])
        .collect();
    natural_frequencies(&restrict(&k, &keep), &restrict(&m, &keep))
}

#[test]
fn slender_hollow_tube_has_euler_bernoulli_frequencies() {
    // L/d_o = 300: shear and rotary inertia lower mode 3 by only 0.03 %.
    let (total_length, d_o, d_i, n_el) = (6.0, 0.020, 0.015, 40);
    let e = ShaftElement::hollow(total_length / n_el as f64, d_o, d_i, Material::STEEL);
    let mat = Material::STEEL;
    let (rho_a, ei) = (mat.density * tube_area(d_o, d_i), mat.youngs_modulus * tube_second_moment(d_o, d_i));
    let (solid_rho_a, solid_ei) =
        (mat.density * tube_area(d_o, 0.0), mat.youngs_modulus * tube_second_moment(d_o, 0.0));
    let mut worst: f64 = 0.0;
    for (name, plane) in [("x–z", [0, 3]), ("y–z", [1, 2])] {
        let w = simply_supported_frequencies(&vec![e; n_el], plane);
        for mode in 1..=3 {
            // ω_n = (nπ/L)² √(EI/ρA).
            let k2 = (mode as f64 * PI / total_length).powi(2);
            let exact = k2 * (ei / rho_a).sqrt();
            let err = (w[mode - 1] / exact - 1.0).abs();
            println!("{name} mode {mode}: FE {:.4} rad/s, Euler–Bernoulli {exact:.4}, error {err:.2e}", w[mode - 1]);
            worst = worst.max(err);
            // The bore matters: the solid section of the same outer diameter is 20 % lower.
            assert!(exact / (k2 * (solid_ei / solid_rho_a).sqrt()) > 1.2);
        }
    }
    println!("slender simply supported tube: worst relative error {worst:e}");
    assert!(worst < 1e-3);
}

#[test]
fn stocky_hollow_tube_has_timoshenko_frequencies_with_the_tube_shear_coefficient() {
    // L/d_o = 8, m = 0.8: shear and rotary inertia lower mode 3 by 20 %, and
    // the solid section's κ would put it 2 % off, so the 0.1 % check sees the
    // tube's κ. 80 elements: the error falls as h² where shear matters.
    let (total_length, d_o, d_i, n_el) = (1.0, 0.125, 0.1, 80);
    let mat = Material::STEEL;
    let e = ShaftElement::hollow(total_length / n_el as f64, d_o, d_i, mat);
    let (a, i) = (tube_area(d_o, d_i), tube_second_moment(d_o, d_i));
    let kappa = cowper_tube(mat.poisson_ratio, d_i / d_o);
    let kappa_solid = cowper_tube(mat.poisson_ratio, 0.0);
    let mut worst: f64 = 0.0;
    for (name, plane) in [("x–z", [0, 3]), ("y–z", [1, 2])] {
        let w = simply_supported_frequencies(&vec![e; n_el], plane);
        for mode in 1..=3 {
            let exact = timoshenko_simply_supported_section(&mat, a, i, kappa, total_length, mode);
            let with_solid_kappa = timoshenko_simply_supported_section(&mat, a, i, kappa_solid, total_length, mode);
            let euler_bernoulli =
                (mode as f64 * PI / total_length).powi(2) * (i * mat.youngs_modulus / (a * mat.density)).sqrt();
            let err = (w[mode - 1] / exact - 1.0).abs();
            println!(
                "{name} mode {mode}: FE {:.3} rad/s, Timoshenko {exact:.3}, error {err:.2e}; \
                 with the solid κ {:.2} % off, Euler–Bernoulli {:.2} % off",
                w[mode - 1],
                100.0 * (with_solid_kappa / exact - 1.0),
                100.0 * (euler_bernoulli / exact - 1.0),
            );
            worst = worst.max(err);
            if mode >= 2 {
                assert!(with_solid_kappa / exact - 1.0 > 3e-3, "κ must matter at mode {mode}");
            }
        }
    }
    println!("stocky simply supported tube: worst relative error {worst:e}");
    assert!(worst < 1e-3);
}

/// `∫ₐᵇ f dz` by composite Simpson with `n` (even) intervals, summed with
/// Kahan–Babuška compensation so that the many terms add no rounding of
/// their own.
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let (mut sum, mut carry) = (0.0_f64, 0.0_f64);
    for j in 0..=n {
        let weight = if j == 0 || j == n {
            1.0
        } else if j % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let term = weight * f(a + j as f64 * h);
        let t = sum + term;
        carry += if sum.abs() >= term.abs() { (sum - t) + term } else { (term - t) + sum };
        sum = t;
    }
    (sum + carry) * h / 3.0
}

/// A cone frustum of length `length` (m) whose outer and inner diameters
/// (m) go linearly from `[0]` at z = 0 to `[1]` at z = length.
#[derive(Clone, Copy, Debug)]
struct Cone {
    length: f64,
    outer: [f64; 2],
    inner: [f64; 2],
    material: Material,
}

/// Planar flexibility `[[f_ww, f_wψ], [f_wψ, f_ψψ]]` (m/N, 1/N, 1/(N·m)) of a
/// cantilever: `(w, ψ)` of its free end under an end force `V` (along w)
/// and moment `M` (conjugate to ψ) is `F (V, M)`.
type Flexibility = [[f64; 2]; 2];

impl Cone {
    fn diameters(&self, z: f64) -> (f64, f64) {
        let at = |d: [f64; 2]| d[0] + (d[1] - d[0]) * z / self.length;
        (at(self.outer), at(self.inner))
    }

    /// Constant `m = d_i/d_o` of a bore proportional to the outer diameter.
    fn proportional_bore(&self) -> Option<f64> {
        let m = self.inner[0] / self.outer[0];
        (self.inner[1] == m * self.outer[1]).then_some(m)
    }

    /// Flexibility of the part `[0, z]` clamped at z = 0, from the unit-load
    /// method: `f_ww = ∫₀ᶻ (z−s)²/(EI) ds + ∫₀ᶻ 1/(κGA) ds`,
    /// `f_wψ = ∫₀ᶻ (z−s)/(EI) ds`, `f_ψψ = ∫₀ᶻ 1/(EI) ds`, κ Cowper's of the local
    /// diameter ratio. For a proportional bore (solid included) in closed
    /// form: with `a = d_o(0)`, `b = d_o(z)`, `I = (1−m⁴)πd_o⁴/64`,
    /// `A = (1−m²)πd_o²/4` and κ constant,
    /// `∫₀ᶻ (z−s)²/d_o⁴ = z³/(3a³b)`, `∫₀ᶻ (z−s)/d_o⁴ = z²(a+2b)/(6a³b²)`,
    /// `∫₀ᶻ 1/d_o⁴ = z(a²+ab+b²)/(3a³b³)`, `∫₀ᶻ 1/d_o² = z/(ab)`
    /// (integrated by sympy); otherwise by Simpson (20 000 intervals).
    fn flexibility(&self, z: f64) -> Flexibility {
        let mat = self.material;
        let (e, g) = (mat.youngs_modulus, mat.youngs_modulus / (2.0 * (1.0 + mat.poisson_ratio)));
        if let Some(m) = self.proportional_bore() {
            let (a, b) = (self.outer[0], self.diameters(z).0);
            let bending = 64.0 / (PI * e * (1.0 - m.powi(4)));
            let shear = 4.0 / (PI * cowper_tube(mat.poisson_ratio, m) * g * (1.0 - m * m));
            let f_ww = bending * z.powi(3) / (3.0 * a.powi(3) * b) + shear * z / (a * b);
            let f_wpsi = bending * z * z * (a + 2.0 * b) / (6.0 * a.powi(3) * b * b);
            let f_psipsi = bending * z * (a * a + a * b + b * b) / (3.0 * a.powi(3) * b.powi(3));
            [[f_ww, f_wpsi], [f_wpsi, f_psipsi]]
        } else {
            self.simpson_flexibility(z)
        }
    }

    /// [`Self::flexibility`] by Simpson's rule whatever the bore.
    fn simpson_flexibility(&self, z: f64) -> Flexibility {
        let mat = self.material;
        let g = mat.youngs_modulus / (2.0 * (1.0 + mat.poisson_ratio));
        let ei = |s: f64| {
            let (d_o, d_i) = self.diameters(s);
            mat.youngs_modulus * tube_second_moment(d_o, d_i)
        };
        let kga = |s: f64| {
            let (d_o, d_i) = self.diameters(s);
            cowper_tube(mat.poisson_ratio, d_i / d_o) * g * tube_area(d_o, d_i)
        };
        let n = 20_000;
        let f_ww = simpson(|s| (z - s).powi(2) / ei(s), 0.0, z, n) + simpson(|s| 1.0 / kga(s), 0.0, z, n);
        let f_wpsi = simpson(|s| (z - s) / ei(s), 0.0, z, n);
        let f_psipsi = simpson(|s| 1.0 / ei(s), 0.0, z, n);
        [[f_ww, f_wpsi], [f_wpsi, f_psipsi]]
    }

    /// The frustum cut at the `breaks` (ascending, from 0 to its length)
    /// into tapered elements, each with the frustum's diameters at its ends.
    fn mesh(&self, breaks: &[f64]) -> Vec<ShaftElement> {
        breaks
            .windows(2)
            .map(|z| {
                let ((o_a, i_a), (o_b, i_b)) = (self.diameters(z[0]), self.diameters(z[1]));
                ShaftElement::tapered(z[1] - z[0], [o_a, o_b], [i_a, i_b], self.material)
            })
            .collect()
    }
}

/// Element boundaries of `n` equal elements over `length`.
fn equal_breaks(length: f64, n: usize) -> Vec<f64> {
    (0..=n).map(|k| length * k as f64 / n as f64).collect()
}

/// Element boundaries of `n` elements over `length`, lengths in the
/// irregular ratios 3 : 1 : 4 : 1 : 5 : 9 : 2 : 6 … (digits of π).
fn irregular_breaks(length: f64, n: usize) -> Vec<f64> {
    let digits = [3.0, 1.0, 4.0, 1.0, 5.0, 9.0, 2.0, 6.0, 5.0, 3.0, 5.0, 8.0, 9.0, 7.0];
    let weights: Vec<f64> = (0..n).map(|k| digits[k % digits.len()]).collect();
    let total: f64 = weights.iter().sum();
    let mut breaks = vec![0.0];
    for w in &weights[..n - 1] {
        breaks.push(breaks.last().unwrap() + length * w / total);
    }
    breaks.push(length);
    breaks
}

/// Largest error, relative to the free end's exact value, of the deflection
/// and rotation of every node of `cone` clamped at z = 0 and meshed at the
/// `breaks`, under an end force and, separately, an end moment, in both
/// bending planes. Exact, for the node at z under an end force V and
/// moment M at z = L: `ψ(z) = f_wψ(z) V + f_ψψ(z) ((L−z) V + M)`,
/// `w(z) = f_ww(z) V + f_wψ(z) ((L−z) V + M)`, with `F(z)` the flexibility of
/// the part `[0, z]` (the moment at z is `(L−z) V + M`, the shear force `V`).
fn cantilever_error(cone: &Cone, breaks: &[f64]) -> f64 {
    let n = breaks.len() - 1;
    let (_, k, _) = assemble_chain(&cone.mesh(breaks));
    let free: Vec<usize> = (4..4 * (n + 1)).collect();
    let k = restrict(&k, &free).cholesky().expect("clamped K positive definite");
    let l = cone.length;
    let exact_at = |z: f64, (v, m): (f64, f64)| {
        let f = cone.flexibility(z);
        let moment = (l - z) * v + m;
        (f[0][0] * v + f[0][1] * moment, f[1][0] * v + f[1][1] * moment)
    };
    let exact: Vec<Vec<(f64, f64)>> =
        [(1.0, 0.0), (0.0, 1.0)].iter().map(|&load| breaks[1..].iter().map(|&z| exact_at(z, load)).collect()).collect();
    let mut worst: f64 = 0.0;
    // x–z plane: (w, ψ) = (x, θy); y–z plane: (w, ψ) = (y, −θx).
    for (w_dof, psi_dof, psi_sign) in [(0, 3, 1.0), (1, 2, -1.0)] {
        for (load, exact) in exact.iter().enumerate() {
            let tip = 4 * (n - 1);
            let mut f = DVector::zeros(free.len());
            if load == 0 {
                f[tip + w_dof] = 1.0;
            } else {
                f[tip + psi_dof] = psi_sign;
            }
            let u = k.solve(&f);
            let (w_tip, psi_tip) = exact[n - 1];
            for (node, &(w, psi)) in exact.iter().enumerate() {
                worst = worst
                    .max((u[4 * node + w_dof] - w).abs() / w_tip.abs())
                    .max((psi_sign * u[4 * node + psi_dof] - psi).abs() / psi_tip.abs());
            }
        }
    }
    worst
}

#[test]
fn cantilever_references_agree() {
    // The closed forms of the proportional bore against Simpson's rule, which
    // is the reference of the other bores: both the exact integrals.
    let mut worst: f64 = 0.0;
    for (outer, m) in [([0.06, 0.03], 0.0), ([0.06, 0.03], 0.5), ([0.3, 0.05], 0.0), ([0.03, 0.06], 0.8)] {
        let cone = Cone { length: 0.2, outer, inner: [m * outer[0], m * outer[1]], material: Material::STEEL };
        assert!(cone.proportional_bore().is_some());
        for z in [0.05, 0.2] {
            let (a, b) = (cone.flexibility(z), cone.simpson_flexibility(z));
            for (i, j) in [(0, 0), (0, 1), (1, 1)] {
                worst = worst.max((a[i][j] / b[i][j] - 1.0).abs());
            }
        }
    }
    println!("frustum flexibility, closed form vs Simpson: worst relative difference {worst:e}");
    assert!(worst < 1e-13);
}

/// A stocky solid frustum, a conical tube of constant `m = 0.5`, both 0.2 m
/// long tapering from 60 to 30 mm (taper slope d' = 0.15, shear 2–4 % of
/// the deflection), and a tube whose bore closes from 40 mm to 10 mm while
/// the outside widens (κ varying along it).
fn stocky_cones() -> [(&'static str, Cone); 3] {
    let steel = Material::STEEL;
    [
        ("solid frustum", Cone { length: 0.2, outer: [0.06, 0.03], inner: [0.0; 2], material: steel }),
        ("conical tube", Cone { length: 0.2, outer: [0.06, 0.03], inner: [0.03, 0.015], material: steel }),
        ("closing bore", Cone { length: 0.2, outer: [0.05, 0.07], inner: [0.04, 0.01], material: aluminium() }),
    ]
}

/// Worst [`cantilever_error`] of `cone` over an equal and an irregular mesh
/// of `n` elements, and the same for the uniform cylinders of its root and
/// mid-length sections, whose stiffness is the closed form: the rounding
/// of assembling and solving `n` elements, which grows with `n` (the
/// clamped stiffness's condition number grows as n⁴) whatever the element.
fn mesh_errors(cone: &Cone, n: usize) -> (f64, f64) {
    let meshes = [equal_breaks(cone.length, n), irregular_breaks(cone.length, n)];
    let worst = |c: &Cone| meshes.iter().map(|b| cantilever_error(c, b)).fold(0.0, f64::max);
    let cylinder = |z: f64| {
        let (d_o, d_i) = cone.diameters(z);
        Cone { length: cone.length, outer: [d_o; 2], inner: [d_i; 2], material: cone.material }
    };
    (worst(cone), worst(&cylinder(0.0)).max(worst(&cylinder(0.5 * cone.length))))
}

/// Checks [`mesh_errors`] for `n` elements: within 1e-12 up to 10 elements,
/// and beyond within 1e-12 or 10 times the uniform cylinders' rounding.
fn check_mesh_errors(name: &str, cone: &Cone, n: usize) {
    let (tapered, uniform) = mesh_errors(cone, n);
    println!("{name}, {n:>3} elements: worst nodal error {tapered:.2e} (uniform cylinders: {uniform:.2e})");
    let tolerance = if n <= 10 { 1e-12 } else { 1e-12_f64.max(10.0 * uniform) };
    assert!(tapered < tolerance, "{name}, {n} elements: {tapered:e}, tolerance {tolerance:e}");
}

#[test]
fn tapered_cantilever_is_exact_at_every_node_for_any_mesh() {
    // The tapered element's stiffness is the exact stiffness of the tapered
    // Timoshenko beam for end loads, so every mesh, one element included,
    // equal or irregular, gives the exact deflections and rotations of every
    // node of the clamped frustum under an end force or moment, in both
    // planes, to the rounding of the solve. Measured: ≤ 3e-13 up to 10
    // elements, ≤ 3e-11 at 160 (as for uniform cylinders). The
    // shape-function stiffness with the mean section's Φ used before was
    // 0.15–0.18 off with one element and 1.3e-4 at 80 on these cones.
    for (name, cone) in stocky_cones() {
        let g = cone.material.youngs_modulus / (2.0 * (1.0 + cone.material.poisson_ratio));
        let (d_o, d_i) = cone.diameters(0.5 * cone.length);
        let kga = cowper_tube(cone.material.poisson_ratio, d_i / d_o) * g * tube_area(d_o, d_i);
        let shear = cone.length / kga / cone.flexibility(cone.length)[0][0];
        assert!(shear > 0.01, "{name}: shear share {shear}");
        for n in [1, 2, 3, 5, 10, 40, 160] {
            check_mesh_errors(name, &cone, n);
        }
    }
}

#[test]
fn slender_tapered_cantilever_is_exact_whatever_the_taper_slope() {
    // Solid frustums 2 m long with taper slopes d' = |dd/dz| of 0.0015, 0.015
    // and 0.125 (the steepest in the project's rotor files). The
    // shape-function stiffness with the mean section's Φ used before left
    // an error that refining did not remove while the elements were longer
    // than the diameter: 4e-6, 5e-4 and 2e-2 to 4e-2 with 20 elements, 8e-4
    // to 1.6e-3 still at 160 for d' = 0.125. Measured now: ≤ 1e-12 up to 10
    // elements, ≤ 6e-10 at 160, the order of the uniform cylinders' rounding.
    let steel = Material::STEEL;
    for outer in [[0.06, 0.057], [0.06, 0.03], [0.3, 0.05]] {
        let cone = Cone { length: 2.0, outer, inner: [0.0; 2], material: steel };
        let name = format!("slender frustum d' = {:.4}", (outer[0] - outer[1]) / cone.length);
        for n in [1, 2, 5, 10, 20, 80, 160] {
            check_mesh_errors(&name, &cone, n);
        }
    }
}

/// β = E Ī/(κ G Ā) = Φ L²/12 (m²) of the mean section of `e`, from the
/// exact length means and Cowper's κ of the mean diameter ratio.
fn mean_section_beta(e: &ShaftElement) -> f64 {
    let (l, mat) = (e.length, e.material);
    let (int_a, int_i) = (poly_integral(&area_poly(e), l), poly_integral(&second_moment_poly(e), l));
    let kappa = cowper_tube(mat.poisson_ratio, (e.inner[0] + e.inner[1]) / (e.outer[0] + e.outer[1]));
    let kg = kappa * mat.youngs_modulus / (2.0 * (1.0 + mat.poisson_ratio));
    mat.youngs_modulus * int_i / (kg * int_a)
}

/// Element DOF of the planar state `q = (w_A, ψ_A, w_B, ψ_B)` in `plane`.
fn in_plane_dof(q: [f64; 4], plane: &[(usize, f64); 4]) -> V8 {
    let mut u = V8::zeros();
    for (a, &(dof, sign)) in plane.iter().enumerate() {
        u[dof] = sign * q[a];
    }
    u
}

#[test]
fn tapered_mass_and_gyroscopic_integrate_the_varying_section_exactly() {
    // States the shape functions reproduce exactly: constant curvature
    // (w = z²/2, ψ = z) and linear curvature (w = z³/6 − βz, ψ = z²/2,
    // β = Φ L²/12 of the mean section). Their inertia integrals reach
    // degree 8 in z (A w², I ψ², J ψ ψ), as the element's do:
    //   uᵀ M_T u = ρ ∫ A w² dz,   uᵀ M_R u = ρ ∫ I ψ² dz,
    //   u_xᵀ G u_y = ρ ∫ J ψ_x ψ_y dz   (u_x in the x–z, u_y in the y–z plane).
    let mut worst: f64 = 0.0;
    for e in sample_tapered() {
        let (l, rho) = (e.length, e.material.density);
        let (a, i) = (area_poly(&e), second_moment_poly(&e));
        let beta = mean_section_beta(&e);
        // (w(z), ψ(z)) as polynomials.
        let states: [(Poly, Poly); 2] =
            [(vec![0.0, 0.0, 0.5], vec![0.0, 1.0]), (vec![0.0, -beta, 0.0, 1.0 / 6.0], vec![0.0, 0.0, 0.5])];
        let eval = |p: &Poly, z: f64| p.iter().rev().fold(0.0, |acc, c| acc * z + c);
        let nodal = |(w, psi): &(Poly, Poly)| [eval(w, 0.0), eval(psi, 0.0), eval(w, l), eval(psi, l)];
        let (m_t, m_r, g) = (e.translational_mass(), e.rotary_mass(), e.gyroscopic());
        for (s, state) in states.iter().enumerate() {
            let (w, psi) = state;
            let translational = rho * poly_integral(&poly_mul(&a, &poly_mul(w, w)), l);
            let rotary = rho * poly_integral(&poly_mul(&i, &poly_mul(psi, psi)), l);
            for plane in [&X_PLANE, &Y_PLANE] {
                let u = in_plane_dof(nodal(state), plane);
                worst = worst.max(((u.transpose() * m_t * u)[0] / translational - 1.0).abs());
                worst = worst.max(((u.transpose() * m_r * u)[0] / rotary - 1.0).abs());
            }
            for other in &states[s..] {
                let gyro = 2.0 * rho * poly_integral(&poly_mul(&i, &poly_mul(psi, &other.1)), l);
                let (ux, uy) = (in_plane_dof(nodal(state), &X_PLANE), in_plane_dof(nodal(other), &Y_PLANE));
                worst = worst.max(((ux.transpose() * g * uy)[0] / gyro - 1.0).abs());
                worst = worst.max((-(uy.transpose() * g * ux)[0] / gyro - 1.0).abs());
            }
        }
    }
    println!("tapered inertia of exact states: worst relative error {worst:e}");
    assert!(worst < 1e-12);
}

#[test]
fn tapered_element_stiffness_is_the_equilibrium_expansion_of_its_exact_flexibility() {
    // One element, by the definition of the module doc computed here
    // independently: the flexibility F of the element clamped at A (closed
    // form for the solid frustum, Simpson for the two tubes, whose bores are
    // not proportional to the outside), its inverse, and the rigid-body
    // transformation T q = (w_B − w_A − L ψ_A, ψ_B − ψ_A): K = Tᵀ F⁻¹ T in each plane.
    let mut worst: f64 = 0.0;
    for e in sample_tapered() {
        let l = e.length;
        let cone = Cone { length: l, outer: e.outer, inner: e.inner, material: e.material };
        let f = cone.flexibility(l);
        let f = SMatrix::<f64, 2, 2>::new(f[0][0], f[0][1], f[1][0], f[1][1]);
        let k_tip = f.try_inverse().expect("flexibility regular");
        #[rustfmt::skip]
        let t = SMatrix::<f64, 2, 4>::new(
            -1.0, -l,   1.0, 0.0,
            0.0,  -1.0, 0.0, 1.0,
        );
        let expected = in_both_planes(&(t.transpose() * k_tip * t));
        worst = worst.max(scaled_rel_err(&e.stiffness(), &expected, l));
    }
    println!("tapered element stiffness vs Tᵀ F⁻¹ T: worst relative error {worst:e}");
    assert!(worst < 1e-12);
}

/// The frustum as `n` uniform steps of equal length, each with the
/// frustum's diameters at its mid-length (and so its own κ).
fn stepped_mesh(cone: &Cone, n: usize) -> Vec<ShaftElement> {
    let h = cone.length / n as f64;
    (0..n)
        .map(|k| {
            let (d_o, d_i) = cone.diameters((k as f64 + 0.5) * h);
            ShaftElement::hollow(h, d_o, d_i, cone.material)
        })
        .collect()
}

#[test]
fn tapered_beam_frequencies_converge_to_a_fine_stepped_uniform_reference() {
    // Simply supported frustums: a slender solid one, 2 m from 80 to 30 mm;
    // the steepest taper of the project's rotor files, d' = 0.125, 0.8 m
    // from 130 to 30 mm; and a stocky tube (L/d ≈ 7, shear and rotary
    // inertia matter), 0.4 m from 80 to 40 mm, whose bore closes from 60 mm
    // to nothing (κ varying). The reference is an independent
    // discretisation: N short uniform steps with the frustum's mid-step
    // diameters, whose error is even in 1/N, extrapolated as
    // (4 ω(2N) − ω(N))/3 from N = 256 and 512; the same from N = 128 and
    // 256 bounds its error (≤ 1e-9 measured).
    //
    // The stiffness is exact, the mass consistent with the uniform
    // element's shape functions: modes 1–3 converge as h² (error ratio ≥ 3.5
    // per halving from 8 elements on), the first within 1e-4 from 16
    // elements on. Measured at 16 elements: 2e-6 / 4e-5 / 2e-4 (slender), 3e-5 /
    // 3e-4 / 1.5e-3 (steep), 1e-4 / 1.2e-3 / 4.8e-3 (stocky tube, where the
    // Timoshenko element's constant shear strain costs as much on uniform
    // steps). The shape-function stiffness used before was still 1.4e-4 to
    // 4.9e-4 off in all three modes of the first two at 64 elements.
    let mat = Material::STEEL;
    let cones = [
        ("slender frustum", Cone { length: 2.0, outer: [0.08, 0.03], inner: [0.0; 2], material: mat }),
        ("steep frustum", Cone { length: 0.8, outer: [0.13, 0.03], inner: [0.0; 2], material: mat }),
        ("stocky closing bore", Cone { length: 0.4, outer: [0.08, 0.04], inner: [0.06, 0.0], material: mat }),
    ];
    let modes = 3;
    let plane = [0, 3];
    for (name, cone) in cones {
        let stepped = |n: usize| simply_supported_frequencies(&stepped_mesh(&cone, n), plane);
        let (w128, w256, w512) = (stepped(128), stepped(256), stepped(512));
        let reference: Vec<f64> = (0..modes).map(|i| (4.0 * w512[i] - w256[i]) / 3.0).collect();
        let coarser: Vec<f64> = (0..modes).map(|i| (4.0 * w256[i] - w128[i]) / 3.0).collect();
        let reference_err = (0..modes).map(|i| (coarser[i] / reference[i] - 1.0).abs()).fold(0.0, f64::max);
        println!("{name}: reference {reference:.4?} rad/s, extrapolations 128/256 vs 256/512 {reference_err:.1e}");
        assert!(reference_err < 1e-8, "{name}: reference not converged, {reference_err:e}");
        let mut last: Option<Vec<f64>> = None;
        for n in [2, 4, 8, 16, 32, 64] {
            let mesh = cone.mesh(&equal_breaks(cone.length, n));
            let (w_xz, w_yz) =
                (simply_supported_frequencies(&mesh, plane), simply_supported_frequencies(&mesh, [1, 2]));
            let err: Vec<f64> = (0..modes).map(|i| (w_xz[i] / reference[i] - 1.0).abs()).collect();
            let steps = stepped(n);
            let steps_err: Vec<f64> = (0..modes).map(|i| (steps[i] / reference[i] - 1.0).abs()).collect();
            let list = |e: &[f64]| e.iter().map(|x| format!("{x:.2e}")).collect::<Vec<_>>().join(" / ");
            println!(
                "{name}, {n:>2} elements: error of modes 1–{modes} {}, uniform steps {}",
                list(&err),
                list(&steps_err)
            );
            for i in 0..modes {
                assert!((w_yz[i] / w_xz[i] - 1.0).abs() < 1e-12, "{name}: the planes differ at mode {}", i + 1);
                if let (Some(coarse), true) = (&last, n >= 16) {
                    let ratio = coarse[i] / err[i];
                    assert!(ratio > 3.5, "{name}, mode {}: error ratio {ratio} from {} to {n} elements", i + 1, n / 2);
                }
            }
            if n >= 16 {
                assert!(err[0] < 1e-4, "{name}, {n} elements: mode 1 error {:e}", err[0]);
            }
            last = Some(err);
        }
    }
}

// ---------------------------------------------------------------------------
// The solid uniform element, bit for bit.

/// The three distinct elements of the rotor (shaft, disc and end elements):
/// `(length, diameter)`, m, of `ShaftElement::new(length, diameter, Material::STEEL)`.
const BASELINE_ELEMENTS: [(f64, f64); 3] = [(0.04, 0.02), (0.02, 0.06), (0.01, 0.02)];

/// 64-bit FNV-1a hash of the bits (`f64::to_bits`) of the element before
/// hollow/tapered sections were added, at commit 474f0b0. For each of
/// [`BASELINE_ELEMENTS`] in order: `area`, `second_moment`,
/// `shear_coefficient`, `shear_parameter`, then the matrices `mass`,
/// `stiffness`, `gyroscopic`, `translational_mass`, `rotary_mass`, each
/// column-major as `SMatrix::as_slice`; each value fed as its 8 bytes,
/// little-endian (see [`fnv1a`]). It replaces the table of those 972 bit
/// patterns, printed by a throwaway program before the change (release and
/// debug builds printed the same bits): the table's hash is this value, as
/// was the hash of the code's bits, in release and debug builds, when the
/// table was replaced. Every step of FNV-1a, `h ← (h ⊕ byte) · p mod 2⁶⁴`
/// with p odd, is a bijection of h, so a change confined to one byte (any
/// single bit, any one entry's low bits) always changes the hash; other
/// changes go unnoticed with a probability of about 2⁻⁶⁴.
const BASELINE_FNV1A: u64 = 0x0d9f_bcab_075f_8bf0;

/// FNV-1a, 64 bits (offset basis 0xcbf29ce484222325, prime 0x100000001b3),
/// over the little-endian bytes of each `u64` of `values`, in order.
fn fnv1a(values: impl IntoIterator<Item = u64>) -> u64 {
    let mut hash = 0xcbf2_9ce4_8422_2325_u64;
    for value in values {
        for byte in value.to_le_bytes() {
            hash ^= u64::from(byte);
            hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    hash
}

/// The bits hashed into [`BASELINE_FNV1A`] of the element made by `make`
/// from each `(length, diameter)` of [`BASELINE_ELEMENTS`].
fn baseline_bits(make: impl Fn(f64, f64) -> ShaftElement) -> Vec<u64> {
    let mut bits = Vec::new();
    for (length, diameter) in BASELINE_ELEMENTS {
        let e = make(length, diameter);
        bits.extend([e.area(), e.second_moment(), e.shear_coefficient(), e.shear_parameter()].map(f64::to_bits));
        for matrix in [e.mass(), e.stiffness(), e.gyroscopic(), e.translational_mass(), e.rotary_mass()] {
            bits.extend(matrix.as_slice().iter().map(|x| x.to_bits()));
        }
    }
    bits
}

#[test]
fn fnv1a_is_the_reference_hash() {
    // Test vectors of the FNV reference: "", "a", "foobar".
    let bytes = |s: &str| -> u64 {
        let mut hash = 0xcbf2_9ce4_8422_2325_u64;
        for &b in s.as_bytes() {
            hash = (hash ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3);
        }
        hash
    };
    assert_eq!(bytes(""), 0xcbf2_9ce4_8422_2325);
    assert_eq!(bytes("a"), 0xaf63_dc4c_8601_ec8c);
    assert_eq!(bytes("foobar"), 0x8594_4171_f739_67e8);
    // fnv1a over u64 values is the byte hash of their little-endian bytes.
    assert_eq!(fnv1a([u64::from_le_bytes(*b"foobar\0\0")]), bytes("foobar\0\0"));
    assert_eq!(fnv1a([]), bytes(""));
}

#[test]
fn solid_uniform_element_is_bit_for_bit_the_element_before_hollow_and_tapered_sections() {
    // Through `new` and, with equal solid ends, through `tapered` and `hollow`.
    type Make = fn(f64, f64) -> ShaftElement;
    let makers: [(&str, Make); 3] = [
        ("new", |l, d| ShaftElement::new(l, d, Material::STEEL)),
        ("tapered", |l, d| ShaftElement::tapered(l, [d; 2], [0.0; 2], Material::STEEL)),
        ("hollow", |l, d| ShaftElement::hollow(l, d, 0.0, Material::STEEL)),
    ];
    for (name, make) in makers {
        let bits = baseline_bits(make);
        assert_eq!(bits.len(), BASELINE_ELEMENTS.len() * (4 + 5 * 64));
        let hash = fnv1a(bits);
        assert_eq!(hash, BASELINE_FNV1A, "through `{name}`: hash {hash:#018x}, the element's bits changed");
    }
}
