//! Linear analyses of the rotor on linear supports, full and reduced: the
//! natural frequencies and unbalance response that validate the reduction,
//! and the mode-count study behind the core's size (`docs/reduction.md`).

use std::fmt::Write;

use nalgebra::{Complex, DMatrix, DVector};
use rotorbed_core::geometry::{shaft_dof, NodeDof, DISC1_NODES, DISC2_NODES};
use rotorbed_core::params::{Parameters, RPM};

use crate::full::FullShaft;
use crate::linear::{damped_modes, natural_frequencies_hz, synchronous_response};
use crate::reduction::{boundary_dofs, Reduction};

/// Modes damped more than this are not vibration modes but the creeping
/// roots of the heavily (stiffness-proportionally) damped high-frequency
/// mesh modes, which the gyroscopic coupling gives a tiny imaginary part.
pub const OSCILLATORY_DAMPING_RATIO: f64 = 0.5;

/// Support stiffnesses of the study, N/m.
pub const SUPPORTS: [f64; 2] = [1e7, 1e9];

/// Frequencies below this are compared, Hz.
pub const FREQUENCY_LIMIT_HZ: f64 = 1500.0;

/// One linear rotor: M, C, G, K and the DOF of disc 2's nodes and node 25.
pub struct LinearRotor {
    /// Mass.
    pub m: DMatrix<f64>,
    /// Rayleigh damping.
    pub c: DMatrix<f64>,
    /// Gyroscopic.
    pub g: DMatrix<f64>,
    /// Stiffness with the supports.
    pub k: DMatrix<f64>,
    /// Index of the x DOF of nodes 7, 8, 18, 19, 25 (y follows each).
    pub x_of: Vec<usize>,
}

/// Nodes whose response the study reads: disc 1 (7, 8), disc 2 (18, 19), 25.
const READ_NODES: [usize; 5] = [DISC1_NODES[0], DISC1_NODES[1], DISC2_NODES[0], DISC2_NODES[1], 25];

impl LinearRotor {
    /// A shaft model `(M, K_free, G)` on supports `k_supported`, with the
    /// default Rayleigh damping of the free shaft and the index of each
    /// read node's x given by `x_of`.
    fn damped(
        shaft: &FullShaft,
        (m, k_free, g): (&DMatrix<f64>, &DMatrix<f64>, &DMatrix<f64>),
        k_supported: DMatrix<f64>,
        x_of: impl Fn(usize) -> usize,
    ) -> Self {
        let (a, b) = shaft.rayleigh(&Parameters::default());
        Self { m: m.clone(), c: m * a + k_free * b, g: g.clone(), k: k_supported, x_of: READ_NODES.map(x_of).to_vec() }
    }

    /// The full shaft on isotropic supports `k` at nodes 1 and 25, with the
    /// default Rayleigh damping.
    pub fn full(shaft: &FullShaft, k: f64) -> Self {
        let parts = (&shaft.mass, &shaft.stiffness, &shaft.gyroscopic);
        Self::damped(shaft, parts, shaft.stiffness_on_supports(k), |n| shaft_dof(n, NodeDof::X))
    }

    /// The reduced shaft on the same supports.
    pub fn reduced(shaft: &FullShaft, red: &Reduction, k: f64) -> Self {
        let b_dofs = boundary_dofs();
        let position = |n| b_dofs.iter().position(|&d| d == shaft_dof(n, NodeDof::X)).expect("read nodes are boundary");
        Self::damped(shaft, (&red.mass, &red.stiffness, &red.gyroscopic), red.stiffness_on_supports(k), position)
    }

    /// Natural frequencies at rest below the limit, Hz.
    pub fn frequencies_at_rest(&self) -> Vec<f64> {
        natural_frequencies_hz(&self.m, &self.k).into_iter().filter(|&f| f < FREQUENCY_LIMIT_HZ).collect()
    }

    /// Damped frequencies at `speed` below the limit, Hz, of the modes that
    /// oscillate (damping ratio below [`OSCILLATORY_DAMPING_RATIO`]).
    pub fn frequencies_at(&self, speed: f64) -> Vec<f64> {
        damped_modes(&self.m, &self.c, &self.g, &self.k, speed)
            .into_iter()
            .filter(|m| m.damping_ratio < OSCILLATORY_DAMPING_RATIO)
            .map(|m| m.frequency_hz)
            .filter(|&f| f < FREQUENCY_LIMIT_HZ)
            .collect()
    }

    /// Amplitudes (m) of x and y at disc 2 (mean of its nodes) and node 25
    /// under the default unbalance at `speed`.
    pub fn unbalance_amplitudes(&self, speed: f64) -> [f64; 4] {
        let me = Parameters::default().unbalance;
        let n = self.m.nrows();
        let mut f = DVector::from_element(n, Complex::new(0.0, 0.0));
        let load = 0.5 * me * speed * speed;
        for &i in &self.x_of[..4] {
            f[i] += Complex::new(load, 0.0);
            f[i + 1] += Complex::new(0.0, -load);
        }
        let u = synchronous_response(&self.m, &self.c, &self.g, &self.k, speed, &f);
        let disc = |k: usize| (u[self.x_of[2] + k] + u[self.x_of[3] + k]) * 0.5;
        [disc(0).norm(), disc(1).norm(), u[self.x_of[4]].norm(), u[self.x_of[4] + 1].norm()]
    }
}

/// Largest relative difference of two frequency lists, compared in order
/// over the shorter one; a missing frequency counts as 100 %.
pub fn worst_frequency_error(full: &[f64], reduced: &[f64]) -> f64 {
    let missing = if reduced.len() < full.len() { 1.0 } else { 0.0 };
    full.iter().zip(reduced).map(|(a, b)| ((b - a) / a).abs()).fold(missing, f64::max)
}

/// Speeds of the unbalance-response comparison, rad/s (500..10000 rpm).
pub fn response_speeds() -> Vec<f64> {
    (0..=38).map(|i| (500.0 + 250.0 * i as f64) * RPM).collect()
}

/// Worst relative error of the unbalance response amplitudes over the speeds.
pub fn worst_response_error(full: &LinearRotor, reduced: &LinearRotor) -> f64 {
    response_speeds()
        .iter()
        .map(|&w| {
            let (a, b) = (full.unbalance_amplitudes(w), reduced.unbalance_amplitudes(w));
            a.iter().zip(&b).map(|(x, y)| ((y - x) / x).abs()).fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

/// The convergence study as a Markdown table: for each mode count, the worst
/// relative error against the full model of (a) natural frequencies below
/// 1.5 kHz at rest and at 10000 rpm, (b) unbalance response amplitudes at
/// disc 2 and node 25 over 500–10000 rpm; on 1e7 and 1e9 N/m supports.
pub fn mode_count_study(shaft: &FullShaft) -> String {
    let mut out = String::new();
    writeln!(out, "| modes | highest interface mode (Hz) | freq. error at rest | freq. error at 10000 rpm | unbalance response error |").unwrap();
    writeln!(out, "|---|---|---|---|---|").unwrap();
    let fulls: Vec<LinearRotor> = SUPPORTS.iter().map(|&k| LinearRotor::full(shaft, k)).collect();
    for modes in [0, 2, 4, 6, 8, 10, 12, 16, 20] {
        let red = Reduction::new(shaft, modes);
        let (mut rest, mut spin, mut resp) = (0.0f64, 0.0f64, 0.0f64);
        for (full, &k) in fulls.iter().zip(&SUPPORTS) {
            let r = LinearRotor::reduced(shaft, &red, k);
            rest = rest.max(worst_frequency_error(&full.frequencies_at_rest(), &r.frequencies_at_rest()));
            spin =
                spin.max(worst_frequency_error(&full.frequencies_at(10000.0 * RPM), &r.frequencies_at(10000.0 * RPM)));
            resp = resp.max(worst_response_error(full, &r));
        }
        let top = red.interface_frequencies_hz.last().copied().unwrap_or(0.0);
        writeln!(out, "| {modes} | {top:.0} | {:.3} % | {:.3} % | {:.3} % |", rest * 100.0, spin * 100.0, resp * 100.0)
            .unwrap();
    }
    out
}
