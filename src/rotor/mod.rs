//! A rotor as a file: the description of any rotor of rotorbed's class
//! (a flexible axisymmetric Timoshenko shaft with rigid discs, on two or
//! more journal or linear bearings, each on the ground or on a pedestal
//! that may be loose, with rub at any node), read from TOML
//! (docs/rotor-file.md is the schema, field by field), checked, and drawn.
//!
//! * [`Rotor`]: the checked description, SI units, nodes numbered from 0
//!   inside (a file numbers them from its `rotor.first_node`);
//! * `parse`: the file's tables into a [`Rotor`], every value checked, an
//!   error naming the file, line, element and field;
//! * `read`: the TOML reader that keeps every key's position;
//! * `draw`: the rotor to scale as a PNG, as rotordynamics tools draw it.
//!
//! The paper's rotor is `rotors/paper.toml`, [`Rotor::paper`].

mod draw;
mod error;
mod parse;
mod read;
pub mod ross;
pub mod ross_save;

use std::path::Path;

pub use draw::draw;
pub use error::RotorFileError;
use rotorbed_core::elements::{DiscElement, Material, ShaftElement};
use rotorbed_core::params::BearingParameters;

/// The text of `rotors/paper.toml`, the paper's rotor, built in.
pub const PAPER_TOML: &str = include_str!("../../rotors/paper.toml");

/// A named material.
#[derive(Clone, Debug, PartialEq)]
pub struct NamedMaterial {
    /// Its name in the file.
    pub name: String,
    /// ρ, E, ν.
    pub material: Material,
}

/// One shaft element, between nodes `i` and `i + 1` (0-based, `i` its index).
#[derive(Clone, Debug, PartialEq)]
pub struct Element {
    /// Length, m.
    pub length: f64,
    /// Outer diameter at the left and right end, m.
    pub outer: [f64; 2],
    /// Inner diameter at the left and right end, m (0: solid).
    pub inner: [f64; 2],
    /// Index into [`Rotor::materials`].
    pub material: usize,
    /// The file's tag, if any.
    pub tag: Option<String>,
    /// Its own damping `(α_e, β_e)`, 1/s and s: `C_e = α_e M_e + β_e K_e`
    /// of its first layer, on top of the rotor's [`Damping`] (ROSS's
    /// elemental damping; zero: none).
    pub damping: [f64; 2],
    /// Further layers of the section (a sleeve of another material …).
    pub layers: Vec<Layer>,
}

/// A further layer of an element's section, over its length: an element of
/// its own between the same nodes, whose matrices add to the element's
/// (ROSS's several `ShaftElement`s at one `n`): `M = Σ M_l`, `K = Σ K_l`,
/// `G = Σ G_l`, each layer a Timoshenko element with its own shear
/// coefficient and shear parameter `φ_l = 12 E_l I_l / (κ_l G_l A_l L²)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Layer {
    /// Outer diameter at the left and right end, m.
    pub outer: [f64; 2],
    /// Inner diameter at the left and right end, m.
    pub inner: [f64; 2],
    /// Index into [`Rotor::materials`].
    pub material: usize,
    /// Its own damping `(α_l, β_l)`, 1/s and s (as [`Element::damping`]).
    pub damping: [f64; 2],
}

/// The Timoshenko element of a section (solid and uniform: exactly the
/// paper's element).
fn timoshenko(length: f64, outer: [f64; 2], inner: [f64; 2], material: Material) -> ShaftElement {
    if inner == [0.0, 0.0] && outer[0] == outer[1] {
        ShaftElement::new(length, outer[0], material)
    } else {
        ShaftElement::tapered(length, outer, inner, material)
    }
}

impl Element {
    /// The Timoshenko element of its first (or only) layer.
    pub fn shaft_element(&self, materials: &[NamedMaterial]) -> ShaftElement {
        timoshenko(self.length, self.outer, self.inner, materials[self.material].material)
    }

    /// The Timoshenko elements of its further layers.
    pub fn layer_elements<'a>(&'a self, materials: &'a [NamedMaterial]) -> impl Iterator<Item = ShaftElement> + 'a {
        self.layers.iter().map(|l| timoshenko(self.length, l.outer, l.inner, materials[l.material].material))
    }
}

/// A rigid disc at a node.
#[derive(Clone, Debug, PartialEq)]
pub struct Disc {
    /// Its name.
    pub name: String,
    /// Node (0-based).
    pub node: usize,
    /// Mass and inertias.
    pub element: DiscElement,
}

/// The linear coefficients of a bearing at one speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coefficients {
    /// Speed, rad/s.
    pub speed: f64,
    /// Stiffness `[[kxx, kxy], [kyx, kyy]]`, N/m: the force is `−K u − C u̇`.
    pub stiffness: [[f64; 2]; 2],
    /// Damping `[[cxx, cxy], [cyx, cyy]]`, N·s/m.
    pub damping: [[f64; 2]; 2],
}

/// How a bearing's coefficients vary between the speeds of its table.
///
/// The linear models (`modes`, `campbell`, `validate`) and the core's time
/// step (`rotorbed_core::layout::coefficients_in`, the same rule computed
/// without the heap) follow it alike.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interpolation {
    /// Linear between the speeds, held beyond the ends.
    Linear,
    /// ROSS's `interpolation = "linear"`: linear between the speeds and
    /// extrapolated beyond the ends (scipy's `interp1d`, `fill_value =
    /// "extrapolate"`).
    RossLinear,
    /// ROSS's `interpolation = "pchip"`: the monotone cubic (scipy's
    /// `PchipInterpolator`) between the speeds of three or more, continued
    /// beyond the ends along its end slopes; two speeds as
    /// [`Interpolation::RossLinear`].
    RossPchip,
}

/// `y(x)` by the rule `rule` through the points `(xs, ys)` (`xs`
/// ascending, two or more).
fn interpolate(rule: Interpolation, xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let n = xs.len();
    let k = xs.windows(2).position(|w| x <= w[1]).unwrap_or(n - 2);
    let (h, d) = (xs[k + 1] - xs[k], (ys[k + 1] - ys[k]) / (xs[k + 1] - xs[k]));
    match rule {
        Interpolation::Linear => {
            let x = x.clamp(xs[0], xs[n - 1]);
            ys[k] + (x - xs[k]) * d
        }
        Interpolation::RossLinear => ys[k] + (x - xs[k]) * d,
        Interpolation::RossPchip if n == 2 => ys[k] + (x - xs[k]) * d,
        Interpolation::RossPchip => {
            let slopes = pchip_slopes(xs, ys);
            if x < xs[0] {
                return ys[0] + (x - xs[0]) * slopes[0];
            }
            if x > xs[n - 1] {
                return ys[n - 1] + (x - xs[n - 1]) * slopes[n - 1];
            }
            // The cubic Hermite of the interval.
            let t = (x - xs[k]) / h;
            let (h00, h10) = ((1.0 + 2.0 * t) * (1.0 - t) * (1.0 - t), t * (1.0 - t) * (1.0 - t));
            let (h01, h11) = (t * t * (3.0 - 2.0 * t), t * t * (t - 1.0));
            h00 * ys[k] + h10 * h * slopes[k] + h01 * ys[k + 1] + h11 * h * slopes[k + 1]
        }
    }
}

/// The derivatives of the monotone cubic through `(xs, ys)` at its points,
/// as scipy's `PchipInterpolator` takes them (Fritsch–Butland: zero where
/// the secant slopes change sign or one is zero, else their weighted
/// harmonic mean; the ends by the three-point formula, bounded).
fn pchip_slopes(xs: &[f64], ys: &[f64]) -> Vec<f64> {
    let n = xs.len();
    let h: Vec<f64> = xs.windows(2).map(|w| w[1] - w[0]).collect();
    let m: Vec<f64> = (0..n - 1).map(|k| (ys[k + 1] - ys[k]) / h[k]).collect();
    let mut d = vec![0.0; n];
    for k in 1..n - 1 {
        if m[k - 1] * m[k] > 0.0 {
            let (w1, w2) = (2.0 * h[k] + h[k - 1], h[k] + 2.0 * h[k - 1]);
            d[k] = (w1 + w2) / (w1 / m[k - 1] + w2 / m[k]);
        }
    }
    // (numpy's sign: 0 for 0)
    let sign = |x: f64| {
        if x > 0.0 {
            1
        } else if x < 0.0 {
            -1
        } else {
            0
        }
    };
    let edge = |h0: f64, h1: f64, m0: f64, m1: f64| {
        let d = ((2.0 * h0 + h1) * m0 - h0 * m1) / (h0 + h1);
        if sign(d) != sign(m0) {
            0.0
        } else if sign(m0) != sign(m1) && d.abs() > 3.0 * m0.abs() {
            3.0 * m0
        } else {
            d
        }
    };
    d[0] = edge(h[0], h[1], m[0], m[1]);
    d[n - 1] = edge(h[n - 2], h[n - 3], m[n - 2], m[n - 3]);
    d
}

/// What a bearing's film or support does.
#[derive(Clone, Debug, PartialEq)]
pub enum BearingLaw {
    /// The short-bearing oil film with its wall (paper eqs. (10)–(12)).
    Film(BearingParameters),
    /// Linear coefficients, constant or against speed (ascending).
    Linear {
        /// One entry for constant coefficients.
        table: Vec<Coefficients>,
        /// Between the entries.
        interpolation: Interpolation,
    },
}

impl BearingLaw {
    /// The linear coefficients at `speed` (rad/s), by the table's
    /// [`Interpolation`] between and beyond its speeds. `None` for a film
    /// (its coefficients come from linearising it).
    pub fn coefficients_at(&self, speed: f64) -> Option<Coefficients> {
        let BearingLaw::Linear { table, interpolation } = self else { return None };
        let (first, last) = (table[0], table[table.len() - 1]);
        if *interpolation == Interpolation::Linear || table.len() == 1 {
            if speed <= first.speed {
                return Some(Coefficients { speed, ..first });
            }
            if speed >= last.speed {
                return Some(Coefficients { speed, ..last });
            }
            let k = table.windows(2).position(|w| speed <= w[1].speed).expect("speed within the table");
            let (a, b) = (table[k], table[k + 1]);
            let t = (speed - a.speed) / (b.speed - a.speed);
            let mix = |x: [[f64; 2]; 2], y: [[f64; 2]; 2]| {
                std::array::from_fn(|i| std::array::from_fn(|j| x[i][j] + t * (y[i][j] - x[i][j])))
            };
            return Some(Coefficients {
                speed,
                stiffness: mix(a.stiffness, b.stiffness),
                damping: mix(a.damping, b.damping),
            });
        }
        let xs: Vec<f64> = table.iter().map(|c| c.speed).collect();
        let at = |of: fn(&Coefficients, usize, usize) -> f64, i: usize, j: usize| {
            let ys: Vec<f64> = table.iter().map(|c| of(c, i, j)).collect();
            interpolate(*interpolation, &xs, &ys, speed)
        };
        Some(Coefficients {
            speed,
            stiffness: std::array::from_fn(|i| std::array::from_fn(|j| at(|c, i, j| c.stiffness[i][j], i, j))),
            damping: std::array::from_fn(|i| std::array::from_fn(|j| at(|c, i, j| c.damping[i][j], i, j))),
        })
    }
}

/// A bearing at a shaft node.
#[derive(Clone, Debug, PartialEq)]
pub struct Bearing {
    /// Its name.
    pub name: String,
    /// Journal node (0-based).
    pub node: usize,
    /// Film or linear coefficients.
    pub law: BearingLaw,
    /// The pedestal its housing sits on (index into [`Rotor::pedestals`]),
    /// or `None`: a rigid housing on the ground.
    pub pedestal: Option<usize>,
}

/// The looseness law of a pedestal's vertical support (paper eqs. (1)–(2)):
/// the foundation's stiffness below the seat and above the gap, the sound
/// bolts' within it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Looseness {
    /// Whether the bolt is loose (else the pedestal stands on its linear
    /// support alone).
    pub enabled: bool,
    /// Stiffness of the sound bolts k_f2, N/m.
    pub bolt_stiffness: f64,
    /// Gap of the loose bolt δ, m.
    pub gap: f64,
}

/// A bearing pedestal: a mass on springs and dampers to the foundation.
#[derive(Clone, Debug, PartialEq)]
pub struct Pedestal {
    /// Its name.
    pub name: String,
    /// Mass, kg.
    pub mass: f64,
    /// Support stiffness in x and y, N/m (in y the foundation k_f3 of the
    /// looseness law when loose).
    pub stiffness: [f64; 2],
    /// Damping in x and y, N·s/m.
    pub damping: [f64; 2],
    /// The vertical support's looseness, if it has one.
    pub looseness: Option<Looseness>,
}

/// Where a casing is centred.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CasingCentre {
    /// On the node's static equilibrium with faults off at this speed, rad/s.
    Auto {
        /// rad/s.
        reference_speed: f64,
    },
    /// At `[x, y]`, m.
    Fixed([f64; 2]),
}

/// A rub point: a casing around a node.
#[derive(Clone, Debug, PartialEq)]
pub struct Rub {
    /// Its name.
    pub name: String,
    /// Node (0-based).
    pub node: usize,
    /// Whether the casing is there.
    pub enabled: bool,
    /// Radial clearance c_r, m.
    pub clearance: f64,
    /// Contact stiffness k_r, N/m.
    pub stiffness: f64,
    /// Friction coefficient f.
    pub friction: f64,
    /// Contact radius (the friction's lever arm and surface speed), m.
    pub radius: f64,
    /// Penetration tolerance ζ, m: `∞` is the compliant casing (paper eq. (5)).
    pub tolerance: f64,
    /// Casing centre.
    pub centre: CasingCentre,
}

/// An unbalance at a node.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Unbalance {
    /// Node (0-based).
    pub node: usize,
    /// Magnitude m·e, kg·m.
    pub magnitude: f64,
    /// Phase from the rotor's reference line, rad.
    pub phase: f64,
}

/// What a probe reads.
#[derive(Clone, Debug, PartialEq)]
pub enum ProbeAt {
    /// The mean of these shaft nodes (0-based).
    Nodes(Vec<usize>),
    /// A pedestal (index into [`Rotor::pedestals`]).
    Pedestal(usize),
}

/// A displacement probe: an output per direction (`NAME.x`, `NAME.y`).
#[derive(Clone, Debug, PartialEq)]
pub struct Probe {
    /// Its name.
    pub name: String,
    /// Where it reads.
    pub at: ProbeAt,
    /// Which of x, y it reads.
    pub directions: [bool; 2],
}

/// The shaft's damping `C = α M + β K` (paper eqs. (8)–(9)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Damping {
    /// Ratios ξ₁, ξ₂ at the shaft's first two bending modes on isotropic
    /// springs of `support_stiffness` N/m at every bearing, at rest.
    Rayleigh {
        /// `[ξ₁, ξ₂]`.
        xi: [f64; 2],
        /// N/m.
        support_stiffness: f64,
    },
    /// α (1/s) and β (s) given.
    Coefficients {
        /// 1/s.
        alpha: f64,
        /// s.
        beta: f64,
    },
}

/// How many interior modes the reduction keeps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ReductionChoice {
    /// This many (even: x/y twins).
    Modes(usize),
    /// Every fixed-interface mode up to this frequency, Hz.
    MaxFrequency(f64),
}

/// A rotor, checked: every index valid, every value in range.
#[derive(Clone, Debug, PartialEq)]
pub struct Rotor {
    /// Short name.
    pub name: String,
    /// One line.
    pub description: String,
    /// Where the design comes from.
    pub source: String,
    /// The file's number of node 0 (1 for the paper's numbering, 0 for ROSS's).
    pub first_node: usize,
    /// Materials.
    pub materials: Vec<NamedMaterial>,
    /// Shaft elements from the left end.
    pub elements: Vec<Element>,
    /// Rigid discs.
    pub discs: Vec<Disc>,
    /// Pedestals.
    pub pedestals: Vec<Pedestal>,
    /// Bearings (at least two).
    pub bearings: Vec<Bearing>,
    /// Rub points.
    pub rubs: Vec<Rub>,
    /// Unbalances.
    pub unbalances: Vec<Unbalance>,
    /// Probes.
    pub probes: Vec<Probe>,
    /// Shaft damping.
    pub damping: Damping,
    /// The reduction's choice.
    pub reduction: ReductionChoice,
}

impl Rotor {
    /// Reads and checks the rotor file at `path`.
    pub fn from_file(path: &Path) -> Result<Self, RotorFileError> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| RotorFileError {
            file: name.clone(),
            line: None,
            element: None,
            field: None,
            message: format!("cannot be read: {e}"),
        })?;
        if ross::is_ross(&text) {
            let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
            return Self::from_ross(&text, &name, &stem);
        }
        Self::from_toml(&text, &name)
    }

    /// Reads a rotor ROSS saved (`Rotor.save`; [`ross`]) as the rotor file
    /// its import writes; `file` names it in errors, `stem` is the rotor's
    /// name.
    pub fn from_ross(text: &str, file: &str, stem: &str) -> Result<Self, RotorFileError> {
        let name = ross::identifier(stem, "rotor");
        let imported = ross::rotor_file(text, file, &name)?;
        Self::from_toml(&imported, &format!("{file} (imported from ROSS)"))
    }

    /// Reads and checks a rotor file's text; `file` names it in errors.
    pub fn from_toml(text: &str, file: &str) -> Result<Self, RotorFileError> {
        parse::rotor(read::Source { name: file, text })
    }

    /// The paper's rotor (`rotors/paper.toml`, built in).
    pub fn paper() -> Self {
        Self::from_toml(PAPER_TOML, "rotors/paper.toml").expect("rotors/paper.toml is a valid rotor file")
    }

    /// Number of shaft nodes.
    pub fn n_nodes(&self) -> usize {
        self.elements.len() + 1
    }

    /// The file's number of node `i` (0-based).
    pub fn node_number(&self, i: usize) -> usize {
        i + self.first_node
    }

    /// Axial position of every node, m (node 0 at z = 0).
    pub fn node_positions(&self) -> Vec<f64> {
        let mut z = vec![0.0];
        for e in &self.elements {
            z.push(z[z.len() - 1] + e.length);
        }
        z
    }

    /// Outer radius of the shaft at node `i`: the largest of its elements'
    /// (and their layers') ends there, m.
    pub fn radius_at(&self, i: usize) -> f64 {
        let outer = |e: &Element, end: usize| e.layers.iter().map(|l| l.outer[end]).fold(e.outer[end], f64::max);
        let left = i.checked_sub(1).map(|e| outer(&self.elements[e], 1));
        let right = self.elements.get(i).map(|e| outer(e, 0));
        left.into_iter().chain(right).fold(0.0, f64::max) / 2.0
    }

    /// The Timoshenko elements, from the left end (each element's first
    /// layer).
    pub fn shaft_elements(&self) -> Vec<ShaftElement> {
        self.elements.iter().map(|e| e.shaft_element(&self.materials)).collect()
    }

    /// The further layers' Timoshenko elements, each with the index of the
    /// element (between nodes `i`, `i + 1`) whose matrices it adds to.
    pub fn layer_elements(&self) -> Vec<(usize, ShaftElement)> {
        let layers = self.elements.iter().enumerate();
        layers.flat_map(|(i, e)| e.layer_elements(&self.materials).map(move |l| (i, l))).collect()
    }

    /// Every layer's Timoshenko element with its own damping `(α, β)` and
    /// the index of the element it belongs to (each element's first layer,
    /// then its further ones).
    pub fn damped_layers(&self) -> Vec<(usize, ShaftElement, [f64; 2])> {
        let mut out = Vec::new();
        for (i, e) in self.elements.iter().enumerate() {
            out.push((i, e.shaft_element(&self.materials), e.damping));
            out.extend(e.layer_elements(&self.materials).zip(&e.layers).map(|(l, layer)| (i, l, layer.damping)));
        }
        out
    }

    /// Whether any element (or layer) has damping of its own.
    pub fn has_element_damping(&self) -> bool {
        self.elements.iter().any(|e| e.damping != [0.0; 2] || e.layers.iter().any(|l| l.damping != [0.0; 2]))
    }

    /// Mass of the shaft and the discs, kg (the pedestals apart).
    pub fn rotor_mass(&self) -> f64 {
        let layers = self.layer_elements().iter().map(|(_, l)| l.mass_total()).sum::<f64>();
        let shaft: f64 = self.shaft_elements().iter().map(ShaftElement::mass_total).sum::<f64>() + layers;
        shaft + self.discs.iter().map(|d| d.element.mass).sum::<f64>()
    }

    /// The nodes a nonlinear force acts on, in the order bearings (films
    /// and linear: a linear bearing may be anisotropic or cross-coupled, so
    /// it acts outside the isotropic shaft), then rubs, each node once.
    pub fn nonlinear_nodes(&self) -> Vec<usize> {
        let mut nodes = Vec::new();
        for n in self.bearings.iter().map(|b| b.node).chain(self.rubs.iter().map(|r| r.node)) {
            if !nodes.contains(&n) {
                nodes.push(n);
            }
        }
        nodes
    }

    /// Coordinates of the full-order model: 4 a shaft node, 2 a pedestal.
    pub fn full_order_coordinates(&self) -> usize {
        4 * self.n_nodes() + 2 * self.pedestals.len()
    }

    /// Coordinates the nonlinear forces act on: x and y of each nonlinear
    /// node and of each pedestal.
    pub fn nonlinear_coordinates(&self) -> usize {
        2 * (self.nonlinear_nodes().len() + self.pedestals.len())
    }

    /// Pairs of fixed-interface modes the reduction can keep: in each plane
    /// the interior has a rotation of every node and a translation of every
    /// node off the boundary ([`Self::boundary_nodes`]), one mode each.
    pub fn interior_mode_pairs(&self) -> usize {
        2 * self.n_nodes() - self.boundary_nodes().len()
    }

    /// The shaft nodes the reduction keeps physical (Craig-Bampton's
    /// boundary): the nonlinear nodes, then every other node a disc,
    /// unbalance or probe names, each once.
    pub fn boundary_nodes(&self) -> Vec<usize> {
        let mut nodes = self.nonlinear_nodes();
        let probed = self.probes.iter().flat_map(|p| match &p.at {
            ProbeAt::Nodes(n) => n.clone(),
            ProbeAt::Pedestal(_) => Vec::new(),
        });
        let others = self.discs.iter().map(|d| d.node).chain(self.unbalances.iter().map(|u| u.node)).chain(probed);
        for n in others {
            if !nodes.contains(&n) {
                nodes.push(n);
            }
        }
        nodes
    }
}

#[cfg(test)]
mod tests;
