//! The core's model of any rotor file: its reduced shaft as a
//! [`RotorModel`] of one plane's matrices and its [`Layout`] (bearings,
//! pedestals, rubs, unbalances, probes in the model's coordinates), padded
//! to a size the harness is compiled for, so that the core's own step runs
//! it ([`GeneralSimulator`]).
//!
//! ## Padding
//! The core's sizes are constants: a rotor of `H` shaft pairs, `P`
//! nonlinear shaft pairs and `Q` pedestals runs in a simulator compiled for
//! `H_MAX ≥ H`, `P_MAX ≥ P`, `Q_MAX ≥ Q` with the difference made of
//! uncoupled unit oscillators that nothing excites: shaft pairs of unit
//! mass and stiffness with no gyroscopic coupling and no weight, and
//! pedestals of negligible mass (1e-30 kg: no weight to speak of) on a unit
//! spring that no bearing sits on. They stay at rest, exactly (their forces
//! and states are zeros), and cost only the arithmetic of their size.

use nalgebra::{DMatrix, DVector, SMatrix, SVector};
use rotorbed_core::forces::looseness::Looseness;
use rotorbed_core::forces::oil_film::ShortBearing;
use rotorbed_core::forces::rub::Rub;
use rotorbed_core::layout::{
    self, Bearing, BearingLaw as CoreLaw, CasingCentre as CoreCentre, Coefficients, Interpolation as CoreInterpolation,
    Layout,
};
use rotorbed_core::layout::{Pedestal as CorePedestal, Probe, RubSite, Unbalance};
use rotorbed_core::params::Parameters;
use rotorbed_core::{RotorModel, Simulator};

use crate::full::FullShaft;
use crate::reduction::Reduction;
use crate::rotor::{BearingLaw, CasingCentre, Damping, Interpolation, ProbeAt, Rotor};

/// Shaft pairs of the compiled general simulator.
pub const H_MAX: usize = rotorbed_core::simulator::GENERAL_PAIRS;
/// Nonlinear shaft pairs it holds.
pub const P_MAX: usize = layout::MAX_BEARINGS + layout::MAX_RUBS;
/// Pedestals it holds.
pub const Q_MAX: usize = layout::MAX_PEDESTALS;
/// Its coordinates, `2(H + Q)`.
pub const N_MAX: usize = 2 * (H_MAX + Q_MAX);
/// Its nonlinear coordinates, `2(P + Q)`.
pub const NL_MAX: usize = 2 * (P_MAX + Q_MAX);

/// The simulator of any rotor file's reduction that fits the compiled sizes.
pub use rotorbed_core::GeneralSimulator;

/// Shaft pairs of the compiled full-order simulator (64 nodes).
pub const H_FULL_MAX: usize = 128;
/// The full-order simulator of a rotor file, for the validation of its
/// reduction.
pub type FullGeneralSimulator = Simulator<{ 2 * (H_FULL_MAX + Q_MAX) }, H_FULL_MAX, NL_MAX>;

/// A rotor file's model for the core (`HM` shaft pairs, padded), and the
/// run parameters it implies.
pub struct CoreModel<const HM: usize> {
    /// The shaft, padded.
    pub rotor: &'static RotorModel<HM>,
    /// The layout, padded.
    pub layout: Layout,
    /// The run's parameters (the Rayleigh ratios of the file's damping).
    pub params: Parameters,
    /// The probes' names, in the layout's order.
    pub probes: Vec<String>,
    /// The rubs' names, in the layout's order.
    pub rubs: Vec<String>,
}

fn sizes_error(what: &str, n: usize, max: usize) -> String {
    format!("the rotor has {n} {what}: the simulator is compiled for at most {max}")
}

/// A shaft for the core: its matrices, and which of its coordinates make
/// each pair (x in one plane, the same DOF in the other with its sign),
/// the nonlinear nodes' translations first, in [`Rotor::nonlinear_nodes`]'
/// order.
struct Shaft<'a> {
    mass: &'a DMatrix<f64>,
    stiffness: &'a DMatrix<f64>,
    gyroscopic: &'a DMatrix<f64>,
    element_damping: &'a DMatrix<f64>,
    weight_per_g: &'a DVector<f64>,
    /// Each pair's x-plane and y-plane coordinate and the y one's sign.
    pairs: Vec<(usize, usize, f64)>,
    /// The pair of each shaft node's translation, where it has one.
    node_pair: Vec<Option<usize>>,
}

/// The shaft of the reduction: boundary translations (the nonlinear nodes
/// first) and mode twins, x then y in each pair.
fn reduced_shaft<'a>(rotor: &Rotor, red: &'a Reduction) -> Shaft<'a> {
    let boundary = rotor.boundary_nodes();
    Shaft {
        mass: &red.mass,
        stiffness: &red.stiffness,
        gyroscopic: &red.gyroscopic,
        element_damping: &red.element_damping,
        weight_per_g: &red.weight_per_g,
        pairs: (0..red.len() / 2).map(|i| (2 * i, 2 * i + 1, 1.0)).collect(),
        node_pair: (0..rotor.n_nodes()).map(|n| boundary.iter().position(|&b| b == n)).collect(),
    }
}

/// The full-order shaft: every node's `(x, y)` and `(θy, −θx)` (the same
/// DOF in the x–z and the y–z plane), the nonlinear nodes' translations
/// first, then every node's pairs in order.
fn full_shaft<'a>(rotor: &Rotor, full: &'a FullShaft) -> Shaft<'a> {
    let nonlinear = rotor.nonlinear_nodes();
    let mut pairs: Vec<(usize, usize, f64)> = nonlinear.iter().map(|&n| (4 * n, 4 * n + 1, 1.0)).collect();
    let mut node_pair: Vec<Option<usize>> = vec![None; rotor.n_nodes()];
    for (k, &n) in nonlinear.iter().enumerate() {
        node_pair[n] = Some(k);
    }
    for n in 0..rotor.n_nodes() {
        if node_pair[n].is_none() {
            node_pair[n] = Some(pairs.len());
            pairs.push((4 * n, 4 * n + 1, 1.0));
        }
        pairs.push((4 * n + 3, 4 * n + 2, -1.0));
    }
    Shaft {
        mass: &full.mass,
        stiffness: &full.stiffness,
        gyroscopic: &full.gyroscopic,
        element_damping: &full.element_damping,
        weight_per_g: &full.weight_per_g,
        pairs,
        node_pair,
    }
}

/// The core's model of `rotor`'s reduction, with the run's values of
/// `run` (gravity, initial speed, solver).
pub fn core_model(rotor: &Rotor, run: &Parameters) -> Result<CoreModel<H_MAX>, String> {
    let full = FullShaft::of(rotor);
    let red = Reduction::of_rotor(&full, rotor);
    build(rotor, run, &full, &reduced_shaft(rotor, &red), "reduced shaft pairs", (P_MAX, Q_MAX))
}

/// The core's model of `rotor`'s reduction with no padding: its own sizes,
/// which must be `H` shaft pairs, `P` nonlinear shaft pairs and `Q`
/// pedestals (the paper's rotor: 12, 3, 1, the core's own reduced
/// simulator, run bit for bit as its committed reduction).
pub fn exact_core_model<const H: usize>(
    rotor: &Rotor,
    run: &Parameters,
    (p, q): (usize, usize),
) -> Result<CoreModel<H>, String> {
    let full = FullShaft::of(rotor);
    let red = Reduction::of_rotor(&full, rotor);
    let (h, np, nq) = (red.len() / 2, rotor.nonlinear_nodes().len(), rotor.pedestals.len());
    if (h, np, nq) != (H, p, q) {
        return Err(format!(
            "the rotor's reduction has {h} shaft pairs, {np} nonlinear nodes and {nq} pedestals, not {H}, {p} and {q}"
        ));
    }
    build(rotor, run, &full, &reduced_shaft(rotor, &red), "reduced shaft pairs", (p, q))
}

/// The core's model of `rotor`'s full-order shaft with no padding: `H`
/// shaft pairs (two a node), `P` nonlinear shaft pairs, `Q` pedestals (the
/// paper's rotor: 50, 3, 1, the harness's full-order simulator of it).
pub fn exact_full_core_model<const H: usize>(
    rotor: &Rotor,
    run: &Parameters,
    (p, q): (usize, usize),
) -> Result<CoreModel<H>, String> {
    let full = FullShaft::of(rotor);
    let shaft = full_shaft(rotor, &full);
    let (h, np, nq) = (shaft.pairs.len(), rotor.nonlinear_nodes().len(), rotor.pedestals.len());
    if (h, np, nq) != (H, p, q) {
        return Err(format!(
            "the rotor has {h} shaft pairs, {np} nonlinear nodes and {nq} pedestals, not {H}, {p} and {q}"
        ));
    }
    build(rotor, run, &full, &shaft, "full-order shaft pairs", (p, q))
}

/// The core's model of `rotor`'s full-order shaft (every node), for the
/// validation of its reduction.
pub fn full_core_model(rotor: &Rotor, run: &Parameters) -> Result<CoreModel<H_FULL_MAX>, String> {
    let full = FullShaft::of(rotor);
    build(rotor, run, &full, &full_shaft(rotor, &full), "full-order shaft pairs", (P_MAX, Q_MAX))
}

/// The model of `shaft` with room for `pm` nonlinear shaft pairs and `qm`
/// pedestals (the differences padded).
fn build<const HM: usize>(
    rotor: &Rotor,
    run: &Parameters,
    full: &FullShaft,
    shaft: &Shaft,
    what: &str,
    (pm, qm): (usize, usize),
) -> Result<CoreModel<HM>, String> {
    let nonlinear = rotor.nonlinear_nodes();
    let (p, q) = (nonlinear.len(), rotor.pedestals.len());
    let h = shaft.pairs.len();
    if h + pm - p > HM {
        return Err(sizes_error(what, h, HM - (pm - p)));
    }
    if p > pm {
        return Err(sizes_error("nodes with a bearing or a rub", p, pm));
    }
    if q > qm {
        return Err(sizes_error("pedestals", q, qm));
    }
    for (what, n, max) in [
        ("bearings", rotor.bearings.len(), layout::MAX_BEARINGS),
        ("rubs", rotor.rubs.len(), layout::MAX_RUBS),
        ("probes", rotor.probes.len(), layout::MAX_PROBES),
    ] {
        if n > max {
            return Err(sizes_error(what, n, max));
        }
    }
    // The padded shaft's pairs: the P nonlinear pairs, pm − P dummies,
    // the rest of the shaft's pairs, dummies to HM.
    let slot = |k: usize| if k < p { k } else { k + (pm - p) };
    let mut model = Box::new(RotorModel {
        mass: SMatrix::<f64, HM, HM>::identity(),
        stiffness: SMatrix::<f64, HM, HM>::identity(),
        gyroscopic: SMatrix::zeros(),
        element_damping: SMatrix::zeros(),
        weight_per_g: SVector::zeros(),
        rayleigh_omega: full.rayleigh_omega(),
        polar_inertia: polar_inertia(rotor),
        disc1: [0, 0],
        disc2: [0, 0],
    });
    let scale = shaft.stiffness.amax().max(shaft.mass.amax()).max(shaft.gyroscopic.amax());
    let same = |a: f64, b: f64| (a - b).abs() <= 1e-9 * scale;
    let damping_scale = shaft.element_damping.amax();
    let same_damping = |a: f64, b: f64| (a - b).abs() <= 1e-9 * damping_scale;
    for (i, &(xi, yi, si)) in shaft.pairs.iter().enumerate() {
        for (j, &(xj, yj, sj)) in shaft.pairs.iter().enumerate() {
            let (a, b) = (slot(i), slot(j));
            model.mass[(a, b)] = shaft.mass[(xi, xj)];
            model.stiffness[(a, b)] = shaft.stiffness[(xi, xj)];
            model.gyroscopic[(a, b)] = sj * shaft.gyroscopic[(xi, yj)];
            model.element_damping[(a, b)] = shaft.element_damping[(xi, xj)];
            let isotropic = same(si * sj * shaft.mass[(yi, yj)], shaft.mass[(xi, xj)])
                && same(si * sj * shaft.stiffness[(yi, yj)], shaft.stiffness[(xi, xj)])
                && same_damping(si * sj * shaft.element_damping[(yi, yj)], shaft.element_damping[(xi, xj)])
                && same(si * shaft.gyroscopic[(yi, xj)], -sj * shaft.gyroscopic[(xi, yj)]);
            if !isotropic {
                return Err("the shaft is not isotropic (its planes differ)".into());
            }
        }
        model.weight_per_g[slot(i)] = si * shaft.weight_per_g[yi];
    }
    let model: &'static RotorModel<HM> = Box::leak(model);

    // Model coordinates: shaft pair k at model pair k (k < pm) or k + qm.
    let pairs = |k: usize| if k < pm { k } else { k + qm };
    let x_of_node = |node: usize| -> usize {
        let b = shaft.node_pair[node].expect("a layout's node is on the boundary");
        2 * pairs(slot(b))
    };
    let pedestal_x = |j: usize| 2 * (pm + j);
    let byte = |i: usize| u8::try_from(i).expect("coordinates fit a byte");

    let mut coefficients = heapless::Vec::<Coefficients, { layout::MAX_COEFFICIENTS }>::new();
    let mut bearings = heapless::Vec::new();
    for b in &rotor.bearings {
        let law = match &b.law {
            BearingLaw::Film(film) => CoreLaw::Film(ShortBearing::from(film)),
            BearingLaw::Linear { table, interpolation } => {
                let first = coefficients.len();
                for c in table {
                    coefficients
                        .push(Coefficients { speed: c.speed, stiffness: c.stiffness, damping: c.damping })
                        .map_err(|_| {
                            sizes_error("rows of linear coefficients", first + table.len(), layout::MAX_COEFFICIENTS)
                        })?;
                }
                let interpolation = match interpolation {
                    Interpolation::Linear => CoreInterpolation::Linear,
                    Interpolation::RossLinear => CoreInterpolation::LinearExtended,
                    Interpolation::RossPchip => CoreInterpolation::Pchip,
                };
                CoreLaw::Linear { first: byte(first), count: byte(table.len()), interpolation }
            }
        };
        let journal = nonlinear.iter().position(|&n| n == b.node).expect("a bearing's node is nonlinear");
        let _ = bearings.push(Bearing { journal: byte(journal), pedestal: b.pedestal.map(byte), law });
    }
    let mut pedestals = heapless::Vec::new();
    for ped in &rotor.pedestals {
        let (loose, bolt, gap) = match ped.looseness {
            Some(l) => (l.enabled, l.bolt_stiffness, l.gap),
            None => (false, ped.stiffness[1], 0.0),
        };
        let support = Looseness { foundation_stiffness: ped.stiffness[1], bolt_stiffness: bolt, gap };
        let _ = pedestals.push(CorePedestal {
            mass: ped.mass,
            damping: ped.damping,
            stiffness_x: ped.stiffness[0],
            support,
            loose,
        });
    }
    for _ in q..qm {
        let unit = Looseness { foundation_stiffness: 1.0, bolt_stiffness: 1.0, gap: 0.0 };
        let _ = pedestals.push(CorePedestal {
            mass: 1e-30,
            damping: [0.0; 2],
            stiffness_x: 1.0,
            support: unit,
            loose: false,
        });
    }
    // The rigid casing (at most one) is the first rub.
    let rigid: Vec<usize> = (0..rotor.rubs.len()).filter(|&r| rotor.rubs[r].tolerance.is_finite()).collect();
    if rigid.len() > 1 {
        return Err(format!(
            "the rotor has {} rigid casings: the simulator takes one (the others compliant)",
            rigid.len()
        ));
    }
    let mut order: Vec<usize> = rigid.clone();
    order.extend((0..rotor.rubs.len()).filter(|r| !rigid.contains(r)));
    let mut rubs = heapless::Vec::new();
    for &r in &order {
        let rub = &rotor.rubs[r];
        let pair = nonlinear.iter().position(|&n| n == rub.node).expect("a rub's node is nonlinear");
        let centre = match rub.centre {
            CasingCentre::Auto { reference_speed } => CoreCentre::Auto(reference_speed),
            CasingCentre::Fixed(xy) => CoreCentre::Fixed(xy),
        };
        let law =
            Rub { clearance: rub.clearance, stiffness: rub.stiffness, friction: rub.friction, disc_radius: rub.radius };
        let _ = rubs.push(RubSite { pair: byte(pair), rub: law, enabled: rub.enabled, centre });
    }
    let rub_tolerance = rigid.first().map_or(f64::INFINITY, |&r| rotor.rubs[r].tolerance);
    // Unbalances of one magnitude and phase share a group.
    let mut unbalances: heapless::Vec<Unbalance, { layout::MAX_UNBALANCES }> = heapless::Vec::new();
    for u in &rotor.unbalances {
        let phase = if u.phase == 0.0 { [1.0, 0.0] } else { [u.phase.cos(), u.phase.sin()] };
        let x = byte(x_of_node(u.node));
        match unbalances.iter_mut().find(|g| g.magnitude == u.magnitude && g.phase == phase && !g.coordinates.is_full())
        {
            Some(g) => {
                let _ = g.coordinates.push(x);
            }
            None => {
                let mut coordinates = heapless::Vec::new();
                let _ = coordinates.push(x);
                unbalances
                    .push(Unbalance { magnitude: u.magnitude, phase, coordinates })
                    .map_err(|_| sizes_error("distinct unbalances", rotor.unbalances.len(), layout::MAX_UNBALANCES))?;
            }
        }
    }
    let mut probes = heapless::Vec::new();
    for pr in &rotor.probes {
        let coordinates: Vec<usize> = match &pr.at {
            ProbeAt::Nodes(nodes) => nodes.iter().map(|&n| x_of_node(n)).collect(),
            ProbeAt::Pedestal(j) => vec![pedestal_x(*j)],
        };
        if coordinates.len() > layout::MAX_PROBE_NODES {
            return Err(sizes_error(
                &format!("nodes in probe {}", pr.name),
                coordinates.len(),
                layout::MAX_PROBE_NODES,
            ));
        }
        let _ = probes.push(Probe { coordinates: coordinates.into_iter().map(byte).collect() });
    }
    let layout = Layout {
        nonlinear_pairs: byte(pm),
        bearings,
        coefficients,
        pedestals,
        rubs,
        rub_tolerance,
        unbalances,
        probes,
    };
    let mut params = *run;
    match rotor.damping {
        Damping::Rayleigh { xi, .. } => (params.rayleigh_xi1, params.rayleigh_xi2) = (xi[0], xi[1]),
        // ξ(ω) = α/(2ω) + βω/2 at the two reference frequencies.
        Damping::Coefficients { alpha, beta } => {
            let [w1, w2] = model.rayleigh_omega;
            params.rayleigh_xi1 = alpha / (2.0 * w1) + beta * w1 / 2.0;
            params.rayleigh_xi2 = alpha / (2.0 * w2) + beta * w2 / 2.0;
        }
    }
    Ok(CoreModel {
        rotor: model,
        layout,
        params,
        probes: rotor.probes.iter().map(|p| p.name.clone()).collect(),
        rubs: order.iter().map(|&r| rotor.rubs[r].name.clone()).collect(),
    })
}

/// The polar moment of inertia of the shaft and discs, kg·m²: `Σ ½ m r²`
/// of each solid uniform element (as the core's constant for the paper's
/// rotor sums it), `∫ ρ 2I dz` of the others, `I_p` of each disc.
fn polar_inertia(rotor: &Rotor) -> f64 {
    let mut sum = 0.0;
    for (element, e) in rotor.shaft_elements().iter().zip(&rotor.elements) {
        sum += if e.inner == [0.0; 2] && e.outer[0] == e.outer[1] {
            let r = 0.5 * e.outer[0];
            0.5 * element.material.density * std::f64::consts::PI * r * r * r * r * e.length
        } else {
            element.polar_inertia()
        };
    }
    let layers = rotor.layer_elements().iter().map(|(_, l)| l.polar_inertia()).sum::<f64>();
    sum + layers + rotor.discs.iter().map(|d| d.element.polar_inertia).sum::<f64>()
}

impl CoreModel<H_MAX> {
    /// The simulator of this model, at rest in its static equilibrium at
    /// `params.initial_speed`.
    pub fn simulator(&self) -> Result<Box<GeneralSimulator>, String> {
        GeneralSimulator::with_layout(self.params, self.rotor, self.layout.clone())
            .map(Box::new)
            .map_err(|e| e.to_string())
    }
}

impl CoreModel<H_FULL_MAX> {
    /// The full-order simulator of this model, at rest in its static
    /// equilibrium at `params.initial_speed` (large: run it on a thread
    /// with a big stack).
    pub fn simulator(&self) -> Result<Box<FullGeneralSimulator>, String> {
        FullGeneralSimulator::with_layout(self.params, self.rotor, self.layout.clone())
            .map(Box::new)
            .map_err(|e| e.to_string())
    }
}

/// The sizes a model image is written at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageSizes {
    /// The rotor's own: `H` its reduction's pairs, `P` its nonlinear
    /// nodes, `Q` its pedestals (what the firmware is compiled for).
    Exact,
    /// The compiled general simulator's ([`H_MAX`], [`P_MAX`], [`Q_MAX`]),
    /// padded as [`core_model`] pads (what the FMU runs, as `simulate
    /// --rotor` does).
    Padded,
}

/// The model image (`rotorbed_core::image`) of `rotor`'s reduction with
/// the run's values of `run`: its shaft, layout, parameters and names
/// (a padded pedestal's name is empty).
pub fn image(rotor: &Rotor, run: &Parameters, sizes: ImageSizes) -> Result<Vec<u8>, String> {
    let full = FullShaft::of(rotor);
    let red = Reduction::of_rotor(&full, rotor);
    let shaft = reduced_shaft(rotor, &red);
    let (p, q) = (rotor.nonlinear_nodes().len(), rotor.pedestals.len());
    let (room, pairs) = match sizes {
        ImageSizes::Exact => ((p, q), red.len() / 2),
        ImageSizes::Padded => ((P_MAX, Q_MAX), H_MAX),
    };
    // With room for exactly P and Q the padding is all after the shaft's
    // own pairs: the image of the exact model is the leading block.
    let model = build::<H_MAX>(rotor, run, &full, &shaft, "reduced shaft pairs", room)?;
    let mut bytes = Vec::new();
    let mut out = |b: &[u8]| bytes.extend_from_slice(b);
    let mut w = rotorbed_core::image::Writer::new(&mut out);
    w.header(pairs);
    let m = model.rotor;
    let matrices = [&m.mass, &m.stiffness, &m.gyroscopic, &m.element_damping];
    w.shaft_entries(pairs, |k, i, j| matrices[k][(i, j)], |i| m.weight_per_g[i], m.rayleigh_omega, m.polar_inertia);
    w.layout(&model.layout);
    w.parameters(&model.params);
    w.name(&rotor.name);
    model.probes.iter().chain(&model.rubs).for_each(|n| w.name(n));
    rotor.bearings.iter().for_each(|b| w.name(&b.name));
    for j in 0..model.layout.pedestals.len() {
        w.name(rotor.pedestals.get(j).map_or("", |p| p.name.as_str()));
    }
    (1..=model.layout.unbalances.len()).for_each(|g| w.name(&format!("unbalance{g}")));
    w.directions(rotor.probes.iter().map(|p| p.directions));
    Ok(bytes)
}
