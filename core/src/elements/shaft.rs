//! Timoshenko beam element of a circular shaft section: solid or hollow,
//! uniform or tapered.
//!
//! Two nodes, A at `z = 0` and B at `z = L`, four DOF each, in the order
//! `[x_A, y_A, θx_A, θy_A, x_B, y_B, θx_B, θy_B]` (m, m, rad, rad, …).
//! The element enters the rotor equations of motion
//!
//! ```text
//! M ü + (C + Ω G) u̇ + (K + Ω̇ G) u = F
//! ```
//!
//! through [`ShaftElement::mass`] (M), [`ShaftElement::stiffness`] (K) and
//! [`ShaftElement::gyroscopic`] (G).
//!
//! ## Section
//! The outer and inner diameters (m) are linear in `ξ = z/L` between their
//! values at A and B,
//!
//! ```text
//! d_o(ξ) = (1−ξ) d_oA + ξ d_oB,   d_i(ξ) = (1−ξ) d_iA + ξ d_iB,   0 ≤ d_i < d_o,
//! A(ξ) = π (d_o² − d_i²) / 4,   I(ξ) = π (d_o⁴ − d_i⁴) / 64,   J(ξ) = 2 I(ξ),
//! ```
//!
//! so `A` is quadratic and `I` quartic in `ξ`. A solid shaft has `d_i = 0`, a
//! uniform one equal diameters at both ends. The section constants of the
//! element as a whole are the length means, exact for linear diameters
//! (`⟨a, b⟩₂ = (a² + ab + b²)/3`, `⟨a, b⟩₄ = (a⁴ + a³b + a²b² + ab³ + b⁴)/5`):
//!
//! ```text
//! Ā = (1/L) ∫₀ᴸ A dz = π (⟨d_oA, d_oB⟩₂ − ⟨d_iA, d_iB⟩₂) / 4,
//! Ī = (1/L) ∫₀ᴸ I dz = π (⟨d_oA, d_oB⟩₄ − ⟨d_iA, d_iB⟩₄) / 64.
//! ```
//!
//! ## Bending planes
//! Each plane is the textbook planar Timoshenko element with DOF
//! `(w_A, ψ_A, w_B, ψ_B)`, `w` the deflection and `ψ` the section rotation in
//! the sense of the slope (`ψ = dw/dz` without shear):
//! * x–z plane: `(w, ψ) = (x, θy)`,
//! * y–z plane: `(w, ψ) = (y, −θx)`,
//!
//! because `θy = dx/dz` and `θx = −dy/dz` for a right-handed rotation about
//! `x` and `y` when the section does not shear.
//!
//! ## Interpolation
//! The exact (static, homogeneous) Timoshenko shape functions of Friedman &
//! Kosmatka, "An improved two-node Timoshenko beam finite element",
//! Computers & Structures 47 (1993) 473–481, with the shear parameter of
//! the mean section `Φ = 12 E Ī / (κ G Ā L²)`:
//!
//! ```text
//! N_w = 1/(1+Φ) [ 2ξ³−3ξ²−Φξ+1+Φ,   L(ξ³−(2+Φ/2)ξ²+(1+Φ/2)ξ),
//!                 −(2ξ³−3ξ²−Φξ),     L(ξ³−(1−Φ/2)ξ²−(Φ/2)ξ) ]
//! N_ψ = 1/(1+Φ) [ (6/L)(ξ²−ξ),       3ξ²−(4+Φ)ξ+1+Φ,
//!                 −(6/L)(ξ²−ξ),      3ξ²−(2−Φ)ξ ]
//! ```
//!
//! They reproduce rigid-body motion exactly and give a constant shear strain
//! `γ = w' − ψ` for any `Φ`. For a uniform section they are the exact static
//! solution, so the stiffness they give is the closed-form Timoshenko
//! stiffness. For a tapered section they are the uniform element's with the
//! mean section's `Φ`, no longer the exact static solution: a tapered
//! element interpolates with them for its mass and gyroscopic matrices
//! only, and takes its stiffness from its exact flexibility instead (below).
//!
//! ## Integrals
//!
//! ```text
//! M_T = ∫₀ᴸ ρ A N_wᵀ N_w dz,   M_R = ∫₀ᴸ ρ I N_ψᵀ N_ψ dz,
//! G   from ∫₀ᴸ ρ J N_ψᵀ N_ψ dz,
//! K   = ∫₀ᴸ E I N_ψ'ᵀ N_ψ' + κ G A (N_w' − N_ψ)ᵀ (N_w' − N_ψ) dz   (uniform section),
//! ```
//!
//! by Gauss–Legendre quadrature in `ξ`:
//! * uniform section: `ρA`, `ρI`, `EI`, `κGA` leave the integrals, whose
//!   integrands have degree ≤ 6, so the 4-point rule (exact to degree 7)
//!   is exact. This path computes, operation for operation, what the
//!   solid uniform element did before hollow and tapered sections were
//!   added, so [`ShaftElement::new`] gives the same matrices bit for bit;
//! * tapered section, mass and gyroscopic matrices: `A(ξ)` (degree 2) and
//!   `I(ξ)` (degree 4) stay inside, the integrands reach degree 8
//!   (`I N_ψᵀ N_ψ`, `A N_wᵀ N_w`), so the 5-point rule (exact to degree 9)
//!   is exact: the varying section is integrated exactly, with the shape
//!   functions above (the uniform element's, with the mean section's Φ).
//!
//! The shear strain is constant over an element, so where shear matters
//! (short wavelengths, stocky shafts) natural frequencies converge as h²
//! with the element length h, rather than h⁴ as for Euler–Bernoulli.
//!
//! ## Stiffness of a tapered element: exact flexibility
//! Clamp A and load B by a shear force `V` (along `w`) and a moment `M`
//! (conjugate to `ψ`). Equilibrium gives the bending moment
//! `V (L−z) + M = E I ψ'` and the shear force `V = κ G A γ`,
//! `γ = w' − ψ`, so with `ψ(0) = w(0) = 0` and `w_B = ∫₀ᴸ ψ dz + ∫₀ᴸ γ dz =
//! ∫₀ᴸ (L−z) ψ' dz + ∫₀ᴸ γ dz` the tip displacements are `(w_B, ψ_B) = F (V, M)`,
//!
//! ```text
//! F = [ ∫₀ᴸ (L−z)²/(E I) dz + ∫₀ᴸ 1/(κ G A) dz    ∫₀ᴸ (L−z)/(E I) dz ]
//!     [ ∫₀ᴸ (L−z)/(E I) dz                         ∫₀ᴸ 1/(E I) dz     ],
//! ```
//!
//! with `I(z)`, `A(z)` the varying section and `κ(z)` Cowper's coefficient
//! of the local diameter ratio `d_i(z)/d_o(z)` (so the limit of a fine
//! mesh of short uniform steps, each with its own κ). The free element's
//! stiffness follows from the tip stiffness `F⁻¹` by the rigid-body
//! (equilibrium) transformation: B's displacement relative to the rigid
//! motion of A is `δ = T q`, and the end forces are `Tᵀ F⁻¹ δ`,
//!
//! ```text
//! T = [ −1  −L  1  0 ]      K = Tᵀ F⁻¹ T,
//!     [  0  −1  0  1 ],
//! ```
//!
//! that is, with `F⁻¹ = [[a, b], [b, c]]`, `p = L a + b`, `s = L b + c`,
//! `K = [[a, p, −a, −b], [p, L p + s, −p, −s], [−a, −p, a, b], [−b, −s, b, c]]`,
//! symmetric by construction and strain-free under rigid motion. It is the
//! exact stiffness of the tapered Timoshenko beam for loads at its ends, so
//! a mesh of tapered elements gives the exact nodal displacements under
//! nodal loads whatever the mesh (one element included). Natural
//! frequencies converge with the mesh, as h², through the mass, which uses
//! the shape functions above (measured in `tests/shaft_element.rs` on
//! simply supported frustums up to the taper slope 0.125: the first mode
//! within 1e-4 from 16 elements on; modes 2 and 3 of a stocky one within
//! 3.1e-4 and 1.2e-3 at 32, as on uniform steps). For a uniform section `F⁻¹` is the closed-form
//! Timoshenko stiffness (`a = 12 E I/((1+Φ) L³)`, …), so the construction is
//! continuous with the uniform element; the uniform element itself keeps
//! its own path (above).
//!
//! The flexibility integrals, in `ξ` (`∫₀ᴸ (L−z)^k/(E I) dz = L^{k+1}/E ·
//! ∫₀¹ (1−ξ)^k/I dξ`), are not polynomials: `1/I` has poles where one of
//! the linear factors of `d_o⁴ − d_i⁴ = (d_o − d_i)(d_o + d_i)(d_o + i d_i)(d_o − i d_i)`
//! vanishes (`1/A` where one of the first two does), in the complex plane
//! outside `[0, 1]`. They are integrated by a composite 10-point
//! Gauss–Legendre rule on panels graded so that every factor `g` changes
//! over a panel of length h by at most half its smallest modulus there,
//! `h |Δg| ≤ ½ min |g|` (`Δg` its change over the element), taken as
//! `h = ½ |g(ξ₀)| / (1.5 |Δg|)` from the panel's start ξ₀. Each pole is
//! then at least 2 panel lengths from the panel, outside the Bernstein
//! ellipse of parameter `ρ = 4 + √17 ≈ 8.1` around it (foci at the panel's
//! ends), so the rule's relative error is of order `ρ⁻²⁰ ≈ 1e-18`, below
//! rounding (measured in
//! 40-digit arithmetic with these panels: ≤ 5e-17 for solid frustums of end
//! ratio up to 100 either way and for 60 random tubes; the tests check the
//! double-precision result against the closed forms of the solid frustum
//! to 1e-14). A uniform element takes one panel, a 2:1 frustum 2 or 3, a
//! 100:1 one 12 to 17: the panel count grows with the logarithm of each
//! factor's end ratio.
use core::f64::consts::PI;

use nalgebra::{SMatrix, SVector};

/// 4×4 matrix of one bending plane over `(w_A, ψ_A, w_B, ψ_B)`.
type PlanarMatrix = SMatrix<f64, 4, 4>;
/// The four planar shape functions (or their derivatives) at one point.
type PlanarShape = SVector<f64, 4>;
/// Selection `q = T u` of the planar DOF `q` of one plane from the 8 element DOF `u`.
type PlaneSelection = SMatrix<f64, 4, 8>;

/// x–z plane: `(w_A, ψ_A, w_B, ψ_B) = (x_A, θy_A, x_B, θy_B)`, as
/// (element DOF index, sign).
const XZ_PLANE: [(usize, f64); 4] = [(0, 1.0), (3, 1.0), (4, 1.0), (7, 1.0)];
/// y–z plane: `(w_A, ψ_A, w_B, ψ_B) = (y_A, −θx_A, y_B, −θx_B)`, as
/// (element DOF index, sign).
const YZ_PLANE: [(usize, f64); 4] = [(1, 1.0), (2, -1.0), (5, 1.0), (6, -1.0)];

/// 4-point Gauss–Legendre rule on `ξ ∈ [0, 1]` as `(ξ_i, w_i)`, with
/// `Σ w_i = 1`; exact for polynomials of degree ≤ 7.
const GAUSS_LEGENDRE_4: [(f64, f64); 4] = {
    // Nodes ±x and weights w of the rule on [−1, 1]:
    // x = √(3/7 ∓ (2/7)√(6/5)), w = (18 ± √30)/36.
    const X_INNER: f64 = 0.339_981_043_584_856_26;
    const X_OUTER: f64 = 0.861_136_311_594_052_6;
    const W_INNER: f64 = 0.652_145_154_862_546_1;
    const W_OUTER: f64 = 0.347_854_845_137_453_85;
    [
        ((1.0 - X_OUTER) / 2.0, W_OUTER / 2.0),
        ((1.0 - X_INNER) / 2.0, W_INNER / 2.0),
        ((1.0 + X_INNER) / 2.0, W_INNER / 2.0),
        ((1.0 + X_OUTER) / 2.0, W_OUTER / 2.0),
    ]
};

/// 5-point Gauss–Legendre rule on `ξ ∈ [0, 1]` as `(ξ_i, w_i)`, with
/// `Σ w_i = 1`; exact for polynomials of degree ≤ 9.
const GAUSS_LEGENDRE_5: [(f64, f64); 5] = {
    // Nodes 0, ±x and weights w of the rule on [−1, 1]:
    // x = (1/3)√(5 ∓ 2√(10/7)), w = (322 ± 13√70)/900, and 128/225 at 0.
    const X_INNER: f64 = 0.538_469_310_105_683_1;
    const X_OUTER: f64 = 0.906_179_845_938_664;
    const W_CENTRE: f64 = 128.0 / 225.0;
    const W_INNER: f64 = 0.478_628_670_499_366_47;
    const W_OUTER: f64 = 0.236_926_885_056_189_08;
    [
        ((1.0 - X_OUTER) / 2.0, W_OUTER / 2.0),
        ((1.0 - X_INNER) / 2.0, W_INNER / 2.0),
        (0.5, W_CENTRE / 2.0),
        ((1.0 + X_INNER) / 2.0, W_INNER / 2.0),
        ((1.0 + X_OUTER) / 2.0, W_OUTER / 2.0),
    ]
};

/// 10-point Gauss–Legendre rule on `ξ ∈ [0, 1]` as `(ξ_i, w_i)`, with
/// `Σ w_i = 1`; exact for polynomials of degree ≤ 19. The panel rule of the
/// flexibility integrals (module doc).
const GAUSS_LEGENDRE_10: [(f64, f64); 10] = {
    // Nodes ±x_k and weights w_k of the rule on [−1, 1] (roots of P₁₀ and
    // 2/((1−x²) P₁₀'(x)²), computed to 60 digits and rounded).
    const X: [f64; 5] = [
        0.148_874_338_981_631_22,
        0.433_395_394_129_247_2,
        0.679_409_568_299_024_4,
        0.865_063_366_688_984_5,
        0.973_906_528_517_171_7,
    ];
    const W: [f64; 5] = [
        0.295_524_224_714_752_87,
        0.269_266_719_309_996_35,
        0.219_086_362_515_982_04,
        0.149_451_349_150_580_6,
        0.066_671_344_308_688_14,
    ];
    [
        ((1.0 - X[4]) / 2.0, W[4] / 2.0),
        ((1.0 - X[3]) / 2.0, W[3] / 2.0),
        ((1.0 - X[2]) / 2.0, W[2] / 2.0),
        ((1.0 - X[1]) / 2.0, W[1] / 2.0),
        ((1.0 - X[0]) / 2.0, W[0] / 2.0),
        ((1.0 + X[0]) / 2.0, W[0] / 2.0),
        ((1.0 + X[1]) / 2.0, W[1] / 2.0),
        ((1.0 + X[2]) / 2.0, W[2] / 2.0),
        ((1.0 + X[3]) / 2.0, W[3] / 2.0),
        ((1.0 + X[4]) / 2.0, W[4] / 2.0),
    ]
};

/// Largest change `h |Δg|` of a linear factor `g` of the section over one
/// panel of the flexibility integrals, relative to its smallest modulus
/// there (module doc): ½.
const PANEL_FACTOR_CHANGE: f64 = 0.5;

/// Isotropic, linear-elastic shaft material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Density ρ, kg/m³.
    pub density: f64,
    /// Young's modulus E, Pa.
    pub youngs_modulus: f64,
    /// Poisson's ratio ν (dimensionless).
    pub poisson_ratio: f64,
}

impl Material {
    /// The rotor steel of the paper: ρ = 7850 kg/m³, E = 2.06e11 Pa, ν = 0.3.
    pub const STEEL: Material = Material { density: 7850.0, youngs_modulus: 2.06e11, poisson_ratio: 0.3 };

    /// Shear modulus `G = E / (2 (1 + ν))`, Pa.
    pub fn shear_modulus(&self) -> f64 {
        self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))
    }
}

/// Timoshenko shaft element with a circular section, solid or hollow, whose
/// outer and inner diameters are linear along the element (see the module
/// doc). Every diameter is in m; `0 ≤ inner < outer` at both ends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShaftElement {
    /// Element length L, m.
    pub length: f64,
    /// Outer diameter `[d_oA, d_oB]` at the left end A (`z = 0`) and the
    /// right end B (`z = L`), m.
    pub outer: [f64; 2],
    /// Inner (bore) diameter `[d_iA, d_iB]` at A and B, m; `[0, 0]` for a
    /// solid shaft.
    pub inner: [f64; 2],
    /// Shaft material.
    pub material: Material,
}

/// How the element matrices are evaluated (module doc, "Integrals" and
/// "Stiffness of a tapered element").
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Quadrature {
    /// Constant section: the section constants leave the integrals, 4-point rule.
    Uniform,
    /// Section varying along the element: mass and gyroscopic matrices with
    /// the section inside the integrals, 5-point rule; stiffness from the
    /// exact flexibility, composite 10-point rule.
    Varying,
}

/// The flexibility integrals of the element in `ξ = z/L` (module doc):
/// `∫₀¹ (1−ξ)^k / I(ξ) dξ` for `k = 0, 1, 2` (1/m⁴) and `∫₀¹ 1/(κ A) dξ`
/// (1/m²).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Compliance {
    /// `∫₀¹ 1/I dξ`.
    bending_0: f64,
    /// `∫₀¹ (1−ξ)/I dξ`.
    bending_1: f64,
    /// `∫₀¹ (1−ξ)²/I dξ`.
    bending_2: f64,
    /// `∫₀¹ 1/(κ A) dξ`.
    shear: f64,
}

/// Section constants at one point of the element.
struct Section {
    /// A, m².
    area: f64,
    /// I, m⁴.
    second_moment: f64,
}

impl ShaftElement {
    /// Uniform element of `length` L (m) and solid `diameter` d (m); its
    /// matrices are bit for bit those of the element before hollow and
    /// tapered sections were added.
    pub const fn new(length: f64, diameter: f64, material: Material) -> Self {
        Self { length, outer: [diameter; 2], inner: [0.0; 2], material }
    }

    /// Uniform tube of `length` L, `outer` diameter d_o and `inner` diameter
    /// d_i (m), `0 ≤ d_i < d_o`.
    pub const fn hollow(length: f64, outer: f64, inner: f64, material: Material) -> Self {
        Self::tapered(length, [outer; 2], [inner; 2], material)
    }

    /// Tapered element of `length` L (m) whose `outer` and `inner` diameters
    /// (m) go linearly from `[0]` at A (`z = 0`) to `[1]` at B (`z = L`),
    /// `0 ≤ inner < outer` at both ends. With equal ends it is the uniform
    /// element ([`Self::hollow`], or [`Self::new`] when `inner = [0, 0]`),
    /// computed on the uniform path.
    pub const fn tapered(length: f64, outer: [f64; 2], inner: [f64; 2], material: Material) -> Self {
        debug_assert!(length > 0.0, "element length must be positive");
        debug_assert!(0.0 <= inner[0] && inner[0] < outer[0], "need 0 ≤ inner < outer at A");
        debug_assert!(0.0 <= inner[1] && inner[1] < outer[1], "need 0 ≤ inner < outer at B");
        Self { length, outer, inner, material }
    }

    /// Whether the section is the same at both ends (then it is constant
    /// along the element).
    pub fn is_uniform(&self) -> bool {
        self.outer[0] == self.outer[1] && self.inner[0] == self.inner[1]
    }

    /// Outer and inner diameter `(d_o, d_i)` at `ξ = z/L ∈ [0, 1]`, m.
    pub fn diameters_at(&self, xi: f64) -> (f64, f64) {
        let lerp = |[a, b]: [f64; 2]| (1.0 - xi) * a + xi * b;
        (lerp(self.outer), lerp(self.inner))
    }

    /// Cross-section area `A(ξ) = π (d_o² − d_i²) / 4` at `ξ = z/L`, m².
    pub fn area_at(&self, xi: f64) -> f64 {
        let (d_o, d_i) = self.diameters_at(xi);
        PI * (d_o * d_o - d_i * d_i) / 4.0
    }

    /// Second moment of area about a diameter, `I(ξ) = π (d_o⁴ − d_i⁴) / 64`,
    /// at `ξ = z/L`, m⁴.
    pub fn second_moment_at(&self, xi: f64) -> f64 {
        let (d_o, d_i) = self.diameters_at(xi);
        let (o2, i2) = (d_o * d_o, d_i * d_i);
        PI * (o2 * o2 - i2 * i2) / 64.0
    }

    /// Cross-section area, m²: `A = π d² / 4` for a solid uniform section,
    /// `π (d_o² − d_i²) / 4` for a uniform tube, and for a tapered element
    /// the length mean `Ā = (1/L) ∫₀ᴸ A dz` (module doc), which is not the
    /// area of the mid-length section. So `ρ Ā L` is always the element's
    /// mass ([`Self::mass_total`]).
    pub fn area(&self) -> f64 {
        if !self.is_uniform() {
            return PI * (mean_square(self.outer) - mean_square(self.inner)) / 4.0;
        }
        let (d, d_i) = (self.outer[0], self.inner[0]);
        if d_i == 0.0 {
            // The solid element's expression, bit for bit.
            PI * d * d / 4.0
        } else {
            PI * (d * d - d_i * d_i) / 4.0
        }
    }

    /// Second moment of area about a diameter, m⁴: `I = π d⁴ / 64` for a
    /// solid uniform section, `π (d_o⁴ − d_i⁴) / 64` for a uniform tube, and
    /// for a tapered element the length mean `Ī = (1/L) ∫₀ᴸ I dz` (module
    /// doc). So `2 ρ Ī L` is always the polar inertia ([`Self::polar_inertia`]).
    pub fn second_moment(&self) -> f64 {
        if !self.is_uniform() {
            return PI * (mean_fourth(self.outer) - mean_fourth(self.inner)) / 64.0;
        }
        let (d, d_i) = (self.outer[0], self.inner[0]);
        if d_i == 0.0 {
            // The solid element's expression, bit for bit.
            let d2 = d * d;
            PI * d2 * d2 / 64.0
        } else {
            let (o2, i2) = (d * d, d_i * d_i);
            PI * (o2 * o2 - i2 * i2) / 64.0
        }
    }

    /// Mass of the element `∫₀ᴸ ρ A dz = ρ Ā L`, kg (exact for a tapered
    /// element: `Ā` is the exact length mean).
    pub fn mass_total(&self) -> f64 {
        self.material.density * self.area() * self.length
    }

    /// Polar mass moment of inertia about the shaft axis,
    /// `∫₀ᴸ ρ J dz = 2 ρ Ī L`, kg·m² (exact for a tapered element).
    pub fn polar_inertia(&self) -> f64 {
        self.material.density * 2.0 * self.second_moment() * self.length
    }

    /// Cowper's shear coefficient of a circular section, dimensionless:
    /// for a hollow circular tube with `m = d_i / d_o`,
    /// `κ = 6(1+ν)(1+m²)² / ((7+6ν)(1+m²)² + (20+12ν)m²)`, which is
    /// `κ = 6(1+ν)/(7+6ν)` for a solid circle (`m = 0`, computed as such)
    /// and `2(1+ν)/(4+3ν)` for a thin-walled tube (`m → 1`).
    /// For a tapered element `m` is the ratio of the mean section's
    /// (mid-length) diameters, `m = (d_iA + d_iB)/(d_oA + d_oB)`: the κ of
    /// the mean section, in `Φ` ([`Self::shear_parameter`]) and so in the
    /// shape functions of the mass and gyroscopic matrices. The stiffness of
    /// a tapered element takes the local κ instead
    /// ([`Self::shear_coefficient_at`]). Cite: G. R. Cowper, "The shear
    /// coefficient in Timoshenko's beam theory", J. Appl. Mech. 33 (1966)
    /// 335–340.
    pub fn shear_coefficient(&self) -> f64 {
        // Exact for a uniform section: (d_i + d_i)/(d_o + d_o) = d_i/d_o.
        let m = (self.inner[0] + self.inner[1]) / (self.outer[0] + self.outer[1]);
        cowper(self.material.poisson_ratio, m)
    }

    /// Cowper's shear coefficient ([`Self::shear_coefficient`]) of the local
    /// section at `ξ = z/L`, with `m = d_i(ξ)/d_o(ξ)`, dimensionless: the κ
    /// of the shear flexibility `∫₀ᴸ 1/(κ G A) dz` of a tapered element.
    pub fn shear_coefficient_at(&self, xi: f64) -> f64 {
        let (d_o, d_i) = self.diameters_at(xi);
        cowper(self.material.poisson_ratio, d_i / d_o)
    }

    /// Φ = 12 E Ī / (κ G Ā L²): ratio of bending to shear flexibility of the
    /// (mean) section (dimensionless; Φ = 0 is the Euler–Bernoulli beam).
    /// `Ī`, `Ā` are [`Self::second_moment`] and [`Self::area`].
    pub fn shear_parameter(&self) -> f64 {
        12.0 * self.material.youngs_modulus * self.second_moment()
            / (self.shear_stiffness() * self.length * self.length)
    }

    /// Consistent mass matrix (kg, kg·m, kg·m² by DOF pair):
    /// `M = M_T + M_R`, see [`Self::translational_mass`] and
    /// [`Self::rotary_mass`].
    pub fn mass(&self) -> SMatrix<f64, 8, 8> {
        self.mass_by(self.quadrature())
    }

    /// Translational inertia `M_T = ∫₀ᴸ ρ A N_wᵀ N_w dz` in each plane, so
    /// that `½ u̇ᵀ M_T u̇ = ½ ∫ ρ A (ẋ² + ẏ²) dz`.
    pub fn translational_mass(&self) -> SMatrix<f64, 8, 8> {
        self.translational_mass_by(self.quadrature())
    }

    /// Rotary (diametral) inertia `M_R = ∫₀ᴸ ρ I N_ψᵀ N_ψ dz` in each plane,
    /// so that `½ u̇ᵀ M_R u̇ = ½ ∫ ρ I (θ̇x² + θ̇y²) dz`.
    pub fn rotary_mass(&self) -> SMatrix<f64, 8, 8> {
        self.rotary_mass_by(self.quadrature())
    }

    /// Stiffness matrix (N/m, N, N·m by DOF pair), bending plus shear, in
    /// each plane: for a uniform section
    /// `K = ∫₀ᴸ E I N_ψ'ᵀ N_ψ' + κ G A (N_w' − N_ψ)ᵀ (N_w' − N_ψ) dz`, the
    /// closed-form Timoshenko stiffness; for a tapered one `K = Tᵀ F⁻¹ T`
    /// from the exact flexibility `F` of the tapered Timoshenko cantilever
    /// (module doc), exact for loads at the element's ends.
    pub fn stiffness(&self) -> SMatrix<f64, 8, 8> {
        self.stiffness_by(self.quadrature())
    }

    /// Gyroscopic matrix (kg·m² by rotation pair; multiply by Ω in rad/s),
    /// skew-symmetric:
    /// `G_ij = ∫₀ᴸ ρ J (Nθx_i Nθy_j − Nθy_i Nθx_j) dz`, `J = 2 I`
    /// (`π d⁴/32` for a solid section), where `Nθx`, `Nθy` interpolate θx
    /// and θy from the 8 element DOF.
    ///
    /// It enters the equations of motion as `Ω G u̇ + Ω̇ G u`. For a rigid
    /// section it is the spinning-disc law
    /// `Id θ̈x + Ip Ω θ̇y = Mx`, `Id θ̈y − Ip Ω θ̇x = My`. With
    /// `θy = N_ψ T_x u` and `θx = −N_ψ T_y u` (`T_x`, `T_y` the plane
    /// selections) it is `G = T_xᵀ R_J T_y − T_yᵀ R_J T_x`,
    /// `R_J = ∫₀ᴸ ρ J N_ψᵀ N_ψ dz`.
    pub fn gyroscopic(&self) -> SMatrix<f64, 8, 8> {
        self.gyroscopic_by(self.quadrature())
    }

    /// Shear stiffness κ G Ā, N.
    fn shear_stiffness(&self) -> f64 {
        self.shear_coefficient() * self.material.shear_modulus() * self.area()
    }

    /// Which path evaluates the element integrals.
    fn quadrature(&self) -> Quadrature {
        if self.is_uniform() {
            Quadrature::Uniform
        } else {
            Quadrature::Varying
        }
    }

    fn mass_by(&self, quadrature: Quadrature) -> SMatrix<f64, 8, 8> {
        self.translational_mass_by(quadrature) + self.rotary_mass_by(quadrature)
    }

    fn translational_mass_by(&self, quadrature: Quadrature) -> SMatrix<f64, 8, 8> {
        let rho = self.material.density;
        let planar = match quadrature {
            Quadrature::Uniform => self.integrate(|s| s.w * s.w.transpose()) * (rho * self.area()),
            Quadrature::Varying => self.integrate_varying(|s, section| s.w * s.w.transpose() * (rho * section.area)),
        };
        both_planes(&planar)
    }

    fn rotary_mass_by(&self, quadrature: Quadrature) -> SMatrix<f64, 8, 8> {
        let rho = self.material.density;
        let planar = match quadrature {
            Quadrature::Uniform => self.rotation_gram() * (rho * self.second_moment()),
            Quadrature::Varying => self.inertia_gram() * rho,
        };
        both_planes(&planar)
    }

    fn stiffness_by(&self, quadrature: Quadrature) -> SMatrix<f64, 8, 8> {
        let planar = match quadrature {
            Quadrature::Uniform => {
                let ei = self.material.youngs_modulus * self.second_moment();
                let kga = self.shear_stiffness();
                self.integrate(|s| {
                    let shear_strain = s.dw - s.psi;
                    s.dpsi * s.dpsi.transpose() * ei + shear_strain * shear_strain.transpose() * kga
                })
            }
            Quadrature::Varying => self.flexibility_stiffness(),
        };
        both_planes(&planar)
    }

    /// Planar stiffness `K = Tᵀ F⁻¹ T` from the exact flexibility `F` of the
    /// cantilever clamped at A and loaded at B (module doc, "Stiffness of a
    /// tapered element").
    fn flexibility_stiffness(&self) -> PlanarMatrix {
        let (l, e, g) = (self.length, self.material.youngs_modulus, self.material.shear_modulus());
        let integrals = self.compliance();
        // F = [[f_ww, f_wψ], [f_wψ, f_ψψ]]: (w_B, ψ_B) = F (V, M).
        let f_ww = l * l * l * integrals.bending_2 / e + l * integrals.shear / g;
        let f_wpsi = l * l * integrals.bending_1 / e;
        let f_psipsi = l * integrals.bending_0 / e;
        let det = f_ww * f_psipsi - f_wpsi * f_wpsi;
        // F⁻¹ = [[a, b], [b, c]].
        let (a, b, c) = (f_psipsi / det, -f_wpsi / det, f_ww / det);
        // End forces Tᵀ F⁻¹ T q, with T q = (w_B − w_A − L ψ_A, ψ_B − ψ_A).
        let (p, s) = (l * a + b, l * b + c);
        #[rustfmt::skip]
        let k = PlanarMatrix::new(
            a,  p,         -a, -b,
            p,  l * p + s, -p, -s,
            -a, -p,        a,  b,
            -b, -s,        b,  c,
        );
        k
    }

    /// The flexibility integrals (module doc) by the composite 10-point
    /// Gauss–Legendre rule on panels graded against the poles of `1/I` and
    /// `1/A`: one panel for a uniform section.
    fn compliance(&self) -> Compliance {
        let (d_o, d_i) = (self.outer, self.inner);
        let (dd_o, dd_i) = (d_o[1] - d_o[0], d_i[1] - d_i[0]);
        // |Δg| of the linear factors d_o − d_i, d_o + d_i and d_o ± i d_i
        // (the last two of equal modulus).
        let changes = [libm::fabs(dd_o - dd_i), libm::fabs(dd_o + dd_i), libm::hypot(dd_o, dd_i)];
        let mut sum = Compliance { bending_0: 0.0, bending_1: 0.0, bending_2: 0.0, shear: 0.0 };
        let mut start = 0.0;
        while start < 1.0 {
            let (o, i) = self.diameters_at(start);
            let moduli = [o - i, o + i, libm::hypot(o, i)];
            let mut h = 1.0 - start;
            for (modulus, change) in moduli.into_iter().zip(changes) {
                if change > 0.0 {
                    h = h.min(PANEL_FACTOR_CHANGE * modulus / ((1.0 + PANEL_FACTOR_CHANGE) * change));
                }
            }
            let mut end = if h >= 1.0 - start { 1.0 } else { start + h };
            // A section that vanishes (to rounding) inside the element makes
            // no progress: end in one panel rather than loop, as the
            // constructor's checks are debug-only too.
            debug_assert!(end > start, "shaft section vanishes at ξ = {start}");
            if end <= start {
                end = 1.0;
            }
            let width = end - start;
            for &(x, weight) in &GAUSS_LEGENDRE_10 {
                let xi = start + width * x;
                let w = weight * width;
                let (flexural, arm) = (w / self.second_moment_at(xi), 1.0 - xi);
                sum.bending_0 += flexural;
                sum.bending_1 += flexural * arm;
                sum.bending_2 += flexural * arm * arm;
                sum.shear += w / (self.shear_coefficient_at(xi) * self.area_at(xi));
            }
            start = end;
        }
        sum
    }

    fn gyroscopic_by(&self, quadrature: Quadrature) -> SMatrix<f64, 8, 8> {
        // R_J = ρJ R for a uniform section, 2ρ ∫ I N_ψᵀ N_ψ dz for a varying one.
        let (r, rho_j) = match quadrature {
            Quadrature::Uniform => (self.rotation_gram(), self.material.density * 2.0 * self.second_moment()),
            Quadrature::Varying => (self.inertia_gram(), self.material.density * 2.0),
        };
        let tx = selection(&XZ_PLANE);
        let ty = selection(&YZ_PLANE);
        (tx.transpose() * r * ty - ty.transpose() * r * tx) * rho_j
    }

    /// `R = ∫₀ᴸ N_ψᵀ N_ψ dz` (m), shared by the uniform rotary inertia and
    /// gyroscopic matrix.
    fn rotation_gram(&self) -> PlanarMatrix {
        self.integrate(|s| s.psi * s.psi.transpose())
    }

    /// `∫₀ᴸ I N_ψᵀ N_ψ dz` (m⁵) of the varying section, shared by its rotary
    /// inertia and gyroscopic matrix.
    fn inertia_gram(&self) -> PlanarMatrix {
        self.integrate_varying(|s, section| s.psi * s.psi.transpose() * section.second_moment)
    }

    /// `∫₀ᴸ f(N(z)) dz` by the 4-point Gauss–Legendre rule (uniform section).
    fn integrate(&self, f: impl Fn(&Shapes) -> PlanarMatrix) -> PlanarMatrix {
        GAUSS_LEGENDRE_4
            .iter()
            .fold(PlanarMatrix::zeros(), |sum, &(xi, weight)| sum + f(&self.shapes(xi)) * (weight * self.length))
    }

    /// `∫₀ᴸ f(N(z), A(z), I(z)) dz` by the 5-point Gauss–Legendre rule
    /// (varying section).
    fn integrate_varying(&self, f: impl Fn(&Shapes, &Section) -> PlanarMatrix) -> PlanarMatrix {
        GAUSS_LEGENDRE_5.iter().fold(PlanarMatrix::zeros(), |sum, &(xi, weight)| {
            let section = Section { area: self.area_at(xi), second_moment: self.second_moment_at(xi) };
            sum + f(&self.shapes(xi), &section) * (weight * self.length)
        })
    }

    /// Timoshenko shape functions (exact for a uniform section) and their
    /// z-derivatives at `ξ = z/L`.
    fn shapes(&self, xi: f64) -> Shapes {
        let l = self.length;
        let phi = self.shear_parameter();
        let s = 1.0 / (1.0 + phi);
        let (xi2, xi3) = (xi * xi, xi * xi * xi);
        Shapes {
            w: PlanarShape::new(
                2.0 * xi3 - 3.0 * xi2 - phi * xi + 1.0 + phi,
                l * (xi3 - (2.0 + phi / 2.0) * xi2 + (1.0 + phi / 2.0) * xi),
                -(2.0 * xi3 - 3.0 * xi2 - phi * xi),
                l * (xi3 - (1.0 - phi / 2.0) * xi2 - (phi / 2.0) * xi),
            ) * s,
            dw: PlanarShape::new(
                (6.0 * xi2 - 6.0 * xi - phi) / l,
                3.0 * xi2 - (4.0 + phi) * xi + 1.0 + phi / 2.0,
                -(6.0 * xi2 - 6.0 * xi - phi) / l,
                3.0 * xi2 - (2.0 - phi) * xi - phi / 2.0,
            ) * s,
            psi: PlanarShape::new(
                6.0 / l * (xi2 - xi),
                3.0 * xi2 - (4.0 + phi) * xi + 1.0 + phi,
                -6.0 / l * (xi2 - xi),
                3.0 * xi2 - (2.0 - phi) * xi,
            ) * s,
            dpsi: PlanarShape::new(
                6.0 / (l * l) * (2.0 * xi - 1.0),
                (6.0 * xi - (4.0 + phi)) / l,
                -6.0 / (l * l) * (2.0 * xi - 1.0),
                (6.0 * xi - (2.0 - phi)) / l,
            ) * s,
        }
    }
}

/// Cowper's shear coefficient of a circular tube of diameter ratio
/// `m = d_i/d_o` and Poisson's ratio `nu` ([`ShaftElement::shear_coefficient`]).
fn cowper(nu: f64, m: f64) -> f64 {
    if m == 0.0 {
        // The solid element's expression, bit for bit.
        6.0 * (1.0 + nu) / (7.0 + 6.0 * nu)
    } else {
        let m2 = m * m;
        let s = (1.0 + m2) * (1.0 + m2);
        6.0 * (1.0 + nu) * s / ((7.0 + 6.0 * nu) * s + (20.0 + 12.0 * nu) * m2)
    }
}

/// `∫₀¹ d(ξ)² dξ = (a² + ab + b²)/3` for `d` linear from `a` to `b`.
fn mean_square([a, b]: [f64; 2]) -> f64 {
    (a * a + a * b + b * b) / 3.0
}

/// `∫₀¹ d(ξ)⁴ dξ = (a⁴ + a³b + a²b² + ab³ + b⁴)/5` for `d` linear from `a` to `b`.
fn mean_fourth([a, b]: [f64; 2]) -> f64 {
    let (a2, ab, b2) = (a * a, a * b, b * b);
    (a2 * a2 + ab * (a2 + ab + b2) + b2 * b2) / 5.0
}

/// Planar shape functions at one point: deflection `w = N_w·q` and section
/// rotation `ψ = N_ψ·q`, with their derivatives along z (1/m).
struct Shapes {
    w: PlanarShape,
    dw: PlanarShape,
    psi: PlanarShape,
    dpsi: PlanarShape,
}

/// Selection matrix `T` of one plane (`q = T u`).
fn selection(plane: &[(usize, f64); 4]) -> PlaneSelection {
    let mut t = PlaneSelection::zeros();
    for (row, &(dof, sign)) in plane.iter().enumerate() {
        t[(row, dof)] = sign;
    }
    t
}

/// The same planar matrix in both bending planes: `T_xᵀ P T_x + T_yᵀ P T_y`.
fn both_planes(planar: &PlanarMatrix) -> SMatrix<f64, 8, 8> {
    let tx = selection(&XZ_PLANE);
    let ty = selection(&YZ_PLANE);
    tx.transpose() * planar * tx + ty.transpose() * planar * ty
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Largest entry difference relative to the largest entry, with the
    /// rotation DOF scaled by L so that every entry is in the same units.
    fn scaled_rel_diff(a: &SMatrix<f64, 8, 8>, b: &SMatrix<f64, 8, 8>, length: f64) -> f64 {
        let s = |i: usize| if i % 4 >= 2 { 1.0 / length } else { 1.0 };
        let (mut diff, mut size) = (0.0_f64, 0.0_f64);
        for i in 0..8 {
            for j in 0..8 {
                diff = diff.max((a[(i, j)] - b[(i, j)]).abs() * s(i) * s(j));
                size = size.max(b[(i, j)].abs() * s(i) * s(j));
            }
        }
        diff / size
    }

    const ALUMINIUM: Material = Material { density: 2700.0, youngs_modulus: 7.0e10, poisson_ratio: 0.33 };

    /// Uniform elements from slender to disc-like (Φ from 0.01 to 20), solid
    /// and hollow, thin-walled included.
    const UNIFORM: [ShaftElement; 7] = [
        ShaftElement::new(0.04, 0.02, Material::STEEL),
        ShaftElement::new(0.02, 0.06, Material::STEEL),
        ShaftElement::new(0.3, 0.05, ALUMINIUM),
        ShaftElement::new(0.01, 0.02, Material::STEEL),
        ShaftElement::hollow(0.05, 0.06, 0.045, Material::STEEL),
        ShaftElement::hollow(0.3, 0.05, 0.01, ALUMINIUM),
        ShaftElement::tapered(0.01, [0.03; 2], [0.029; 2], ALUMINIUM),
    ];

    /// Relative difference of two numbers.
    fn rel(actual: f64, expected: f64) -> f64 {
        (actual / expected - 1.0).abs()
    }

    /// The varying-section path (5-point rule, A(ξ) and I(ξ) inside the
    /// integrals for the mass and gyroscopic matrices, the exact flexibility
    /// for the stiffness) on a section that does not vary agrees with the
    /// uniform path (4-point rule, constants outside). Only reachable from
    /// inside: an element with equal ends always takes the uniform path.
    #[test]
    fn varying_path_with_equal_ends_is_the_uniform_path() {
        let mut worst = 0.0_f64;
        for e in UNIFORM {
            assert_eq!(e.quadrature(), Quadrature::Uniform);
            let (u, v) = (Quadrature::Uniform, Quadrature::Varying);
            for (a, b) in [
                (e.translational_mass_by(v), e.translational_mass_by(u)),
                (e.rotary_mass_by(v), e.rotary_mass_by(u)),
                (e.mass_by(v), e.mass_by(u)),
                (e.stiffness_by(v), e.stiffness_by(u)),
                (e.gyroscopic_by(v), e.gyroscopic_by(u)),
            ] {
                worst = worst.max(scaled_rel_diff(&a, &b, e.length));
            }
        }
        assert!(worst < 1e-12, "varying vs uniform path: {worst:e}");
    }

    /// The flexibility path `Tᵀ F⁻¹ T` of a uniform section is the closed-form
    /// Timoshenko stiffness of the uniform path, entry by entry (rotation DOF
    /// scaled by L), in both planes.
    #[test]
    fn flexibility_stiffness_with_equal_ends_is_the_uniform_stiffness() {
        let mut worst = 0.0_f64;
        for e in UNIFORM {
            let flexibility = both_planes(&e.flexibility_stiffness());
            worst = worst.max(scaled_rel_diff(&flexibility, &e.stiffness_by(Quadrature::Uniform), e.length));
        }
        assert!(worst < 1e-12, "flexibility vs uniform stiffness: {worst:e}");
    }

    /// `∫₀¹ (1−ξ)^k / d⁴ dξ` and `∫₀¹ 1/d² dξ` for `d` linear from `a` to `b`
    /// (sympy, factored; free of cancellation): `(a² + ab + b²)/(3a³b³)`,
    /// `(a + 2b)/(6a³b²)`, `1/(3a³b)` and `1/(ab)`.
    fn frustum_integrals(a: f64, b: f64) -> [f64; 4] {
        [
            (a * a + a * b + b * b) / (3.0 * a.powi(3) * b.powi(3)),
            (a + 2.0 * b) / (6.0 * a.powi(3) * b * b),
            1.0 / (3.0 * a.powi(3) * b),
            1.0 / (a * b),
        ]
    }

    /// The composite rule against the closed-form integrals of a cone
    /// frustum: solid, and a conical tube of constant `m = d_i/d_o` (so
    /// `I = (1−m⁴) π d_o⁴/64`, `A = (1−m²) π d_o²/4` and κ constant), end
    /// ratios from 1 + 1e-6 to 100 either way.
    #[test]
    fn compliance_is_the_closed_form_of_the_cone_frustum() {
        let mut worst = 0.0_f64;
        for ratio in [1.0 + 1e-6, 1.001, 1.1, 1.5, 2.0, 3.0, 5.0, 10.0, 30.0, 100.0] {
            for (d_a, d_b) in [(0.05, 0.05 * ratio), (0.05 * ratio, 0.05)] {
                for m in [0.0, 0.5, 0.9] {
                    let e = ShaftElement::tapered(0.1, [d_a, d_b], [m * d_a, m * d_b], ALUMINIUM);
                    let [j0, j1, j2, s] = frustum_integrals(d_a, d_b);
                    let (m2, kappa) = (m * m, cowper(ALUMINIUM.poisson_ratio, m));
                    let (bending, area) = (64.0 / (PI * (1.0 - m2 * m2)), 4.0 / (PI * (1.0 - m2)));
                    let c = e.compliance();
                    for (actual, expected) in [
                        (c.bending_0, bending * j0),
                        (c.bending_1, bending * j1),
                        (c.bending_2, bending * j2),
                        (c.shear, area * s / kappa),
                    ] {
                        worst = worst.max(rel(actual, expected));
                    }
                }
            }
        }
        assert!(worst < 1e-14, "compliance vs frustum closed forms: {worst:e}");
    }

    /// The graded composite rule on tubes whose bore is not proportional to
    /// the outer diameter (κ varying, poles of `1/I` off the real axis)
    /// against the plain 10-point rule on 2000 equal panels (truncation error
    /// far below rounding for these sections), thin walls included.
    #[test]
    fn compliance_of_a_varying_tube_is_the_fine_composite_rule() {
        let tubes = [
            ShaftElement::tapered(0.2, [0.06, 0.03], [0.0, 0.02], Material::STEEL),
            ShaftElement::tapered(0.2, [0.06, 0.08], [0.03, 0.02], Material::STEEL),
            ShaftElement::tapered(0.3, [0.05, 0.02], [0.04, 0.0], ALUMINIUM),
            ShaftElement::tapered(0.1, [0.06, 0.05], [0.054, 0.02], Material::STEEL),
            ShaftElement::tapered(0.1, [0.06, 0.06], [0.0, 0.057], Material::STEEL),
            ShaftElement::tapered(0.1, [0.10, 0.05], [0.09, 0.04], Material::STEEL),
        ];
        let panels = 2000;
        let mut worst = 0.0_f64;
        for e in tubes {
            // Compensated (Kahan–Babuška) sums, so that the reference's 20 000
            // terms add no rounding of their own.
            let (mut sum, mut carry) = ([0.0_f64; 4], [0.0_f64; 4]);
            for p in 0..panels {
                for &(x, weight) in &GAUSS_LEGENDRE_10 {
                    let xi = (p as f64 + x) / panels as f64;
                    let w = weight / panels as f64;
                    let flexural = w / e.second_moment_at(xi);
                    let terms = [
                        flexural,
                        flexural * (1.0 - xi),
                        flexural * (1.0 - xi) * (1.0 - xi),
                        w / (e.shear_coefficient_at(xi) * e.area_at(xi)),
                    ];
                    for k in 0..4 {
                        let t = sum[k] + terms[k];
                        carry[k] += if sum[k].abs() >= terms[k].abs() {
                            (sum[k] - t) + terms[k]
                        } else {
                            (terms[k] - t) + sum[k]
                        };
                        sum[k] = t;
                    }
                }
            }
            let c = e.compliance();
            for (k, actual) in [c.bending_0, c.bending_1, c.bending_2, c.shear].into_iter().enumerate() {
                worst = worst.max(rel(actual, sum[k] + carry[k]));
            }
        }
        assert!(worst < 1e-14, "graded vs fine composite rule: {worst:e}");
    }

    #[test]
    fn gauss_legendre_10_integrates_degree_19_exactly() {
        assert!(GAUSS_LEGENDRE_10.windows(2).all(|p| p[0].0 < p[1].0), "nodes ascending");
        for k in 0..=19 {
            let sum: f64 = GAUSS_LEGENDRE_10.iter().map(|&(xi, w)| w * libm::pow(xi, k as f64)).sum();
            let exact = 1.0 / (k as f64 + 1.0);
            assert!((sum - exact).abs() < 1e-15, "∫ξ^{k}: {sum} vs {exact}");
        }
    }

    #[test]
    fn gauss_legendre_5_integrates_degree_9_exactly() {
        for k in 0..=9 {
            let sum: f64 = GAUSS_LEGENDRE_5.iter().map(|&(xi, w)| w * libm::pow(xi, k as f64)).sum();
            let exact = 1.0 / (k as f64 + 1.0);
            assert!((sum - exact).abs() < 1e-15, "∫ξ^{k}: {sum} vs {exact}");
        }
    }
}
