//! Rigid disc lumped at one shaft node.
//!
//! A thin disc much stiffer than the shaft moves with the node it sits on:
//! its centre of mass follows the node's `(x, y)` (m) and its plane tilts
//! with the node's `(θx, θy)` (rad). Over the node's DOF `[x, y, θx, θy]`
//! it adds
//!
//! ```text
//! M_d = diag(m, m, Id, Id),   G_d = Ip [0 0 0 0; 0 0 0 0; 0 0 0 1; 0 0 −1 0]
//! ```
//!
//! to the rotor's `M ü + (C + Ω G) u̇ + (K + Ω̇ G) u = F`, so that
//! `m ẍ = Fx`, `m ÿ = Fy` and, as for a rigid section of
//! [`ShaftElement::gyroscopic`](super::ShaftElement::gyroscopic), the
//! spinning-disc law `Id θ̈x + Ip Ω θ̇y = Mx`, `Id θ̈y − Ip Ω θ̇x = My`
//! (Ω in rad/s about `+z`, turning `x` towards `y`).
use core::f64::consts::PI;

use nalgebra::{SMatrix, SVector};

use super::Material;

/// Rigid disc at one node with its centre of mass on the node.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiscElement {
    /// Mass m, kg.
    pub mass: f64,
    /// Polar moment of inertia Ip about the rotation axis, kg·m².
    pub polar_inertia: f64,
    /// Diametral moment of inertia Id about an axis through the centre of
    /// mass, normal to the rotation axis, kg·m².
    pub diametral_inertia: f64,
}

impl DiscElement {
    /// Disc of `mass` m (kg), `polar_inertia` Ip (kg·m²) and
    /// `diametral_inertia` Id (kg·m², about its centre of mass).
    pub const fn new(mass: f64, polar_inertia: f64, diametral_inertia: f64) -> Self {
        Self { mass, polar_inertia, diametral_inertia }
    }

    /// Annular disc (a hollow cylinder) of `outer_diameter` d_o, bore
    /// `inner_diameter` d_i (0 for a full disc) and axial `width` w (all m)
    /// of `material` (only its density ρ, kg/m³, enters), with
    /// `r_o = d_o/2`, `r_i = d_i/2`:
    ///
    /// ```text
    /// m  = ρ π (d_o² − d_i²)/4 · w,
    /// Ip = m (r_o² + r_i²)/2,
    /// Id = m (3 (r_o² + r_i²) + w²)/12,
    /// ```
    ///
    /// `Id` about the diameter through the disc's centre of mass. The `w²`
    /// term is the disc's own axial extent; it is small for a thin disc.
    pub const fn from_dimensions(outer_diameter: f64, inner_diameter: f64, width: f64, material: Material) -> Self {
        let (r_o, r_i) = (outer_diameter / 2.0, inner_diameter / 2.0);
        let mass =
            material.density * PI * (outer_diameter * outer_diameter - inner_diameter * inner_diameter) / 4.0 * width;
        let radii = r_o * r_o + r_i * r_i;
        Self::new(mass, mass * radii / 2.0, mass * (3.0 * radii + width * width) / 12.0)
    }

    /// Mass matrix `diag(m, m, Id, Id)` over `[x, y, θx, θy]`
    /// (kg, kg, kg·m², kg·m²).
    pub fn mass(&self) -> SMatrix<f64, 4, 4> {
        let (m, id) = (self.mass, self.diametral_inertia);
        SMatrix::<f64, 4, 4>::from_diagonal(&SVector::<f64, 4>::new(m, m, id, id))
    }

    /// Gyroscopic matrix over `[x, y, θx, θy]` (kg·m²; multiply by Ω in
    /// rad/s), skew-symmetric, with the sign convention of
    /// [`ShaftElement::gyroscopic`](super::ShaftElement::gyroscopic):
    /// `G[θx, θy] = +Ip`, `G[θy, θx] = −Ip`, all else 0, so that
    /// `Id θ̈x + Ip Ω θ̇y = Mx` and `Id θ̈y − Ip Ω θ̇x = My`.
    pub fn gyroscopic(&self) -> SMatrix<f64, 4, 4> {
        let mut g = SMatrix::<f64, 4, 4>::zeros();
        g[(2, 3)] = self.polar_inertia;
        g[(3, 2)] = -self.polar_inertia;
        g
    }

    /// Nodal load of the disc's weight, `[0, −m g, 0, 0]` over
    /// `[x, y, θx, θy]` (N, N, N·m, N·m), for `gravity` g (m/s²) acting in
    /// `−y`; the same as `M_d` times a rigid translation of `−g` in `y`, as
    /// the shaft's weight is assembled.
    pub fn weight(&self, gravity: f64) -> SVector<f64, 4> {
        SVector::<f64, 4>::new(0.0, -self.mass * gravity, 0.0, 0.0)
    }
}
