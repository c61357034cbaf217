//! Where a rotor's bearings, pedestals, rubs, unbalances and probes act, in
//! the coordinates of its model, with the laws and values of each: what
//! makes one rotor of the class another, beside its shaft's matrices
//! ([`crate::RotorModel`]).
//!
//! ## The model's coordinates
//! A model of `H` shaft pairs and `Q` pedestals has `N = 2(H + Q)`
//! coordinates, in pairs (x then y): first the `P` shaft pairs a nonlinear
//! force acts on (journals and rub nodes), then the `Q` pedestals, then the
//! other shaft pairs. The first `NL = 2(P + Q)` coordinates are those the
//! nonlinear forces act on, as the stepper expects. A bearing acts between
//! its journal's pair and its pedestal's (or the ground), a rub on its
//! node's pair, each pedestal's vertical support on its own y.
//!
//! ## Capacities
//! The lists are `heapless` vectors of fixed capacity ([`MAX_BEARINGS`] …):
//! a simulator's size is known at compile time, in flash and RAM alike. A
//! rotor needing more is refused when its layout is made. The feature
//! `compact` sizes them to the paper rotor's needs ([`Capacities::COMPACT`]: two
//! bearings, one pedestal, one rub, one group of unbalances, five probes): what a
//! microcontroller's RAM holds for that rotor (the firmware builds with it).

use heapless::Vec;

use crate::forces::looseness::Looseness;
use crate::forces::oil_film::ShortBearing;
use crate::forces::rub::Rub;

/// The capacity of each list of a [`Layout`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Capacities {
    /// Bearings.
    pub bearings: usize,
    /// Pedestals.
    pub pedestals: usize,
    /// Rub points.
    pub rubs: usize,
    /// Groups of unbalances.
    pub unbalances: usize,
    /// Nodes of one group of unbalances.
    pub unbalance_nodes: usize,
    /// Rows of all linear bearings' coefficient tables together.
    pub coefficients: usize,
    /// Probes.
    pub probes: usize,
    /// Nodes one probe averages.
    pub probe_nodes: usize,
}

impl Capacities {
    /// Without the feature `compact`.
    pub const FULL: Self = Self {
        bearings: 4,
        pedestals: 4,
        rubs: 2,
        unbalances: 4,
        unbalance_nodes: 8,
        coefficients: 16,
        probes: 8,
        probe_nodes: 4,
    };
    /// With the feature `compact`: the paper rotor's needs.
    pub const COMPACT: Self = Self {
        bearings: 2,
        pedestals: 1,
        rubs: 1,
        unbalances: 1,
        unbalance_nodes: 4,
        coefficients: 1,
        probes: 5,
        probe_nodes: 2,
    };
    /// This build's.
    pub const BUILT: Self = if cfg!(feature = "compact") { Self::COMPACT } else { Self::FULL };
}

/// A list of a layout longer than a build's capacity for it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Overflow {
    /// The list, in words ("bearings", "nodes of a probe" ...).
    pub list: &'static str,
    /// Its length in the layout.
    pub length: usize,
    /// The capacity it exceeds.
    pub capacity: usize,
}

impl core::fmt::Display for Overflow {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "{} {} where there is room for {}", self.length, self.list, self.capacity)
    }
}

/// Bearings a rotor may have.
pub const MAX_BEARINGS: usize = Capacities::BUILT.bearings;
/// Pedestals a rotor may have.
pub const MAX_PEDESTALS: usize = Capacities::BUILT.pedestals;
/// Rub points a rotor may have.
pub const MAX_RUBS: usize = Capacities::BUILT.rubs;
/// Groups of unbalances (nodes that share a magnitude and phase).
pub const MAX_UNBALANCES: usize = Capacities::BUILT.unbalances;
/// Nodes of one group of unbalances.
pub const MAX_UNBALANCE_NODES: usize = Capacities::BUILT.unbalance_nodes;
/// Rows of all linear bearings' coefficient tables together.
pub const MAX_COEFFICIENTS: usize = Capacities::BUILT.coefficients;
/// Probes a rotor may have.
pub const MAX_PROBES: usize = Capacities::BUILT.probes;
/// Nodes one probe averages.
pub const MAX_PROBE_NODES: usize = Capacities::BUILT.probe_nodes;
/// Shaft pairs a nonlinear force may act on.
pub const MAX_NONLINEAR_PAIRS: usize = MAX_BEARINGS + MAX_RUBS;

/// A linear bearing's coefficients at one speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coefficients {
    /// Speed, rad/s.
    pub speed: f64,
    /// `[[kxx, kxy], [kyx, kyy]]`, N/m: the force on the journal is
    /// `−K u − C u̇` (journal relative to its housing).
    pub stiffness: [[f64; 2]; 2],
    /// `[[cxx, cxy], [cyx, cyy]]`, N·s/m.
    pub damping: [[f64; 2]; 2],
}

/// What a bearing's film or support does.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BearingLaw {
    /// The short-bearing oil film with its wall.
    Film(ShortBearing),
    /// Linear coefficients: rows `first .. first + count` of
    /// [`Layout::coefficients`], ascending in speed, between and beyond
    /// which `interpolation` gives them ([`coefficients_in`]).
    Linear {
        /// First row.
        first: u8,
        /// Rows.
        count: u8,
        /// The rule between and beyond the rows.
        interpolation: Interpolation,
    },
}

/// A bearing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bearing {
    /// The journal's shaft pair (one of the first `P`).
    pub journal: u8,
    /// The pedestal its housing sits on, or `None` (the ground).
    pub pedestal: Option<u8>,
    /// Its law.
    pub law: BearingLaw,
}

/// A pedestal: a mass on a linear spring in x and, in y, the looseness law
/// (paper eqs. (1)–(2)), with dampers in both.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pedestal {
    /// Mass, kg.
    pub mass: f64,
    /// Dampers to the foundation, x and y, N·s/m.
    pub damping: [f64; 2],
    /// Linear support in x, N/m.
    pub stiffness_x: f64,
    /// The vertical support with its bolt loose: `k_f3`, `k_f2`, `δ`.
    pub support: Looseness,
    /// Whether the bolt is loose (else the pedestal stands on `k_f3` alone).
    pub loose: bool,
}

impl Pedestal {
    /// The vertical support law in force: the looseness law, or with the
    /// bolt sound (or the faults off) `k_f3` alone.
    pub fn vertical(&self, faults: bool) -> Looseness {
        let s = self.support;
        if self.loose && faults {
            s
        } else {
            Looseness { bolt_stiffness: s.foundation_stiffness, ..s }
        }
    }
}

/// Where a casing is centred.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CasingCentre {
    /// On the node's static equilibrium with faults off at this speed
    /// (rad/s), found once when the simulator is built.
    Auto(f64),
    /// At `[x, y]`, m.
    Fixed([f64; 2]),
}

/// A rub point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RubSite {
    /// The node's shaft pair (one of the first `P`).
    pub pair: u8,
    /// The contact law.
    pub rub: Rub,
    /// Whether the casing is there.
    pub enabled: bool,
    /// Where the casing is centred.
    pub centre: CasingCentre,
}

/// Unbalances of one magnitude and phase at one or more nodes.
#[derive(Clone, Debug, PartialEq)]
pub struct Unbalance {
    /// `m e` at each node, kg·m.
    pub magnitude: f64,
    /// `(cos ψ, sin ψ)` of its phase ψ from the rotor's reference line.
    pub phase: [f64; 2],
    /// The model index of each node's x (y follows).
    pub coordinates: Vec<u8, MAX_UNBALANCE_NODES>,
}

/// A displacement probe: the mean of its coordinates' x and y.
#[derive(Clone, Debug, PartialEq)]
pub struct Probe {
    /// The model index of each node's (or the pedestal's) x (y follows).
    pub coordinates: Vec<u8, MAX_PROBE_NODES>,
}

/// A rotor's layout (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// Shaft pairs a nonlinear force acts on: the first `P` model pairs.
    pub nonlinear_pairs: u8,
    /// Bearings.
    pub bearings: Vec<Bearing, MAX_BEARINGS>,
    /// Every linear bearing's coefficient table.
    pub coefficients: Vec<Coefficients, MAX_COEFFICIENTS>,
    /// Pedestals, in the order of their pairs.
    pub pedestals: Vec<Pedestal, MAX_PEDESTALS>,
    /// Rubs; only the first may be a rigid casing.
    pub rubs: Vec<RubSite, MAX_RUBS>,
    /// The first rub's penetration tolerance ζ, m: `∞` the compliant casing
    /// (every other rub's casing is compliant).
    pub rub_tolerance: f64,
    /// Unbalances.
    pub unbalances: Vec<Unbalance, MAX_UNBALANCES>,
    /// Probes.
    pub probes: Vec<Probe, MAX_PROBES>,
}

impl Layout {
    /// Whether every list fits the capacities `c` (another build's, such
    /// as [`Capacities::COMPACT`]): the first that does not, if any.
    pub fn fits(&self, c: &Capacities) -> Result<(), Overflow> {
        let nodes = |lists: &mut dyn Iterator<Item = usize>| lists.max().unwrap_or(0);
        let lists = [
            ("bearings", self.bearings.len(), c.bearings),
            ("pedestals", self.pedestals.len(), c.pedestals),
            ("rubs", self.rubs.len(), c.rubs),
            ("unbalance groups", self.unbalances.len(), c.unbalances),
            (
                "nodes of an unbalance group",
                nodes(&mut self.unbalances.iter().map(|u| u.coordinates.len())),
                c.unbalance_nodes,
            ),
            ("rows of linear coefficients", self.coefficients.len(), c.coefficients),
            ("probes", self.probes.len(), c.probes),
            ("nodes of a probe", nodes(&mut self.probes.iter().map(|p| p.coordinates.len())), c.probe_nodes),
        ];
        match lists.into_iter().find(|&(_, length, capacity)| length > capacity) {
            Some((list, length, capacity)) => Err(Overflow { list, length, capacity }),
            None => Ok(()),
        }
    }

    /// No rotor: storage for one.
    pub const EMPTY: Self = Self {
        nonlinear_pairs: 0,
        bearings: Vec::new(),
        coefficients: Vec::new(),
        pedestals: Vec::new(),
        rubs: Vec::new(),
        rub_tolerance: f64::INFINITY,
        unbalances: Vec::new(),
        probes: Vec::new(),
    };
}

mod fields;
mod table;

pub use fields::{ElementField, ElementKind, ElementSwitch, LayoutError, ELEMENT_FIELDS, ELEMENT_SWITCHES};
pub use table::{coefficients_in, pchip_slope, Interpolation};
