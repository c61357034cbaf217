//! The values of a layout's elements, one table: each field of a bearing,
//! pedestal, rub or unbalance with its unit, meaning and valid range, read
//! and written by element index. [`Layout::validate`] checks every value
//! against it, and front ends (the FMU's per-element parameters) list it,
//! so that a value is named and ranged once.
//!
//! What the table leaves out is structural: where an element sits, a
//! linear bearing's coefficient table, whether a casing is rigid. Those
//! change the model's coordinates or its reduction.

use core::fmt;

use super::{BearingLaw, CasingCentre, Layout};
use crate::params::Requirement;

/// A kind of element of a layout.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ElementKind {
    /// [`Layout::bearings`].
    Bearing,
    /// [`Layout::pedestals`].
    Pedestal,
    /// [`Layout::rubs`].
    Rub,
    /// [`Layout::unbalances`] (a group of nodes of one magnitude and phase).
    Unbalance,
}

impl ElementKind {
    /// Its name, as the rotor file's tables have it.
    pub const fn name(self) -> &'static str {
        match self {
            ElementKind::Bearing => "bearing",
            ElementKind::Pedestal => "pedestal",
            ElementKind::Rub => "rub",
            ElementKind::Unbalance => "unbalance",
        }
    }
}

/// A real value of an element.
#[derive(Clone, Copy)]
pub struct ElementField {
    /// The element kind it belongs to.
    pub element: ElementKind,
    /// Its name (`clearance`).
    pub name: &'static str,
    /// SI unit (FMI unit name).
    pub unit: &'static str,
    /// One line for people.
    pub description: &'static str,
    /// What a valid value is.
    pub requirement: Requirement,
    /// Reads element `i`'s value; `None` where that element has no such
    /// value (a linear bearing's clearance, a rub's casing centre when it
    /// is found).
    pub get: fn(&Layout, usize) -> Option<f64>,
    /// Writes it (where `get` reads one; unchecked: [`Layout::validate`]).
    pub set: fn(&mut Layout, usize, f64),
}

/// A Boolean value of an element.
#[derive(Clone, Copy)]
pub struct ElementSwitch {
    /// The element kind it belongs to.
    pub element: ElementKind,
    /// Its name.
    pub name: &'static str,
    /// One line for people.
    pub description: &'static str,
    /// Reads element `i`'s value.
    pub get: fn(&Layout, usize) -> bool,
    /// Writes it.
    pub set: fn(&mut Layout, usize, bool),
}

/// A film bearing's field: `$f` of its [`crate::forces::oil_film::ShortBearing`].
macro_rules! film {
    ($name:literal, $unit:literal, $req:ident, $desc:literal, $f:ident) => {
        ElementField {
            element: ElementKind::Bearing,
            name: $name,
            unit: $unit,
            description: $desc,
            requirement: Requirement::$req,
            get: |l, i| match l.bearings[i].law {
                BearingLaw::Film(f) => Some(f.$f),
                BearingLaw::Linear { .. } => None,
            },
            set: |l, i, v| {
                if let BearingLaw::Film(f) = &mut l.bearings[i].law {
                    f.$f = v;
                }
            },
        }
    };
}

/// A field every element of a kind has: `|l, i| <place>`.
macro_rules! field {
    ($kind:ident, $name:literal, $unit:literal, $req:ident, $desc:literal, |$l:ident, $i:ident| $place:expr) => {
        ElementField {
            element: ElementKind::$kind,
            name: $name,
            unit: $unit,
            description: $desc,
            requirement: Requirement::$req,
            get: |$l: &Layout, $i: usize| Some($place),
            set: |$l: &mut Layout, $i: usize, v: f64| $place = v,
        }
    };
}

/// The casing centre's coordinate `k` of a rub whose centre is given.
fn centre(l: &Layout, i: usize, k: usize) -> Option<f64> {
    match l.rubs[i].centre {
        CasingCentre::Fixed(c) => Some(c[k]),
        CasingCentre::Auto(_) => None,
    }
}

fn set_centre(l: &mut Layout, i: usize, k: usize, v: f64) {
    if let CasingCentre::Fixed(c) = &mut l.rubs[i].centre {
        c[k] = v;
    }
}

/// The unbalance's phase ψ, rad, from its `(cos ψ, sin ψ)`.
fn phase(l: &Layout, i: usize) -> f64 {
    let [c, s] = l.unbalances[i].phase;
    libm::atan2(s, c)
}

/// Every real value of every element kind.
pub const ELEMENT_FIELDS: [ElementField; 21] = [
    film!("length", "m", Positive, "Film length L", length),
    film!("diameter", "m", Positive, "Journal diameter D", diameter),
    film!("clearance", "m", Positive, "Radial clearance c", clearance),
    film!("viscosity", "Pa.s", NonNegative, "Oil viscosity eta", viscosity),
    film!("wall_stiffness", "N/m", Positive, "Bearing wall stiffness beyond eccentricity 1", wall_stiffness),
    field!(Pedestal, "mass", "kg", Positive, "Pedestal mass m_p", |l, i| l.pedestals[i].mass),
    field!(Pedestal, "stiffness_x", "N/m", Positive, "Horizontal support stiffness", |l, i| l.pedestals[i].stiffness_x),
    field!(Pedestal, "damping_x", "N.s/m", NonNegative, "Horizontal damper to the foundation", |l, i| l.pedestals[i]
        .damping[0]),
    field!(Pedestal, "damping_y", "N.s/m", NonNegative, "Vertical damper to the foundation", |l, i| l.pedestals[i]
        .damping[1]),
    field!(Pedestal, "stiffness_y", "N/m", Positive, "Vertical support stiffness (foundation k_f3)", |l, i| l
        .pedestals[i]
        .support
        .foundation_stiffness),
    field!(Pedestal, "bolt_stiffness", "N/m", NonNegative, "Stiffness of the sound bolts k_f2 (when loose)", |l, i| l
        .pedestals[i]
        .support
        .bolt_stiffness),
    field!(Pedestal, "gap", "m", NonNegative, "Gap of the loose bolt delta (when loose)", |l, i| l.pedestals[i]
        .support
        .gap),
    field!(Rub, "clearance", "m", Positive, "Radial clearance c_r to the casing", |l, i| l.rubs[i].rub.clearance),
    field!(Rub, "stiffness", "N/m", Positive, "Contact stiffness k_r", |l, i| l.rubs[i].rub.stiffness),
    field!(Rub, "friction", "1", NonNegative, "Friction coefficient f", |l, i| l.rubs[i].rub.friction),
    field!(Rub, "radius", "m", Positive, "Radius of the rubbing surface R_d", |l, i| l.rubs[i].rub.disc_radius),
    ElementField {
        element: ElementKind::Rub,
        name: "reference_speed",
        unit: "rad/s",
        description: "Speed of the faults-off static equilibrium the casing is centred on",
        requirement: Requirement::Finite,
        get: |l, i| match l.rubs[i].centre {
            CasingCentre::Auto(w) => Some(w),
            CasingCentre::Fixed(_) => None,
        },
        set: |l, i, v| {
            if let CasingCentre::Auto(w) = &mut l.rubs[i].centre {
                *w = v;
            }
        },
    },
    ElementField {
        element: ElementKind::Rub,
        name: "centre_x",
        unit: "m",
        description: "Casing centre, x",
        requirement: Requirement::Finite,
        get: |l, i| centre(l, i, 0),
        set: |l, i, v| set_centre(l, i, 0, v),
    },
    ElementField {
        element: ElementKind::Rub,
        name: "centre_y",
        unit: "m",
        description: "Casing centre, y",
        requirement: Requirement::Finite,
        get: |l, i| centre(l, i, 1),
        set: |l, i, v| set_centre(l, i, 1, v),
    },
    field!(Unbalance, "magnitude", "kg.m", NonNegative, "Unbalance m e at each of its nodes", |l, i| l.unbalances[i]
        .magnitude),
    ElementField {
        element: ElementKind::Unbalance,
        name: "phase",
        unit: "rad",
        description: "Phase from the rotor's reference line",
        requirement: Requirement::Finite,
        get: |l, i| Some(phase(l, i)),
        // The same phase leaves (cos ψ, sin ψ) as they are, to the bit.
        set: |l, i, v| {
            if v != phase(l, i) {
                l.unbalances[i].phase = [libm::cos(v), libm::sin(v)];
            }
        },
    },
];

/// Every Boolean value of every element kind.
pub const ELEMENT_SWITCHES: [ElementSwitch; 2] = [
    ElementSwitch {
        element: ElementKind::Pedestal,
        name: "loose",
        description: "The pedestal's bolt is loose (else it stands on its vertical stiffness alone)",
        get: |l, i| l.pedestals[i].loose,
        set: |l, i, v| l.pedestals[i].loose = v,
    },
    ElementSwitch {
        element: ElementKind::Rub,
        name: "enabled",
        description: "The casing is there",
        get: |l, i| l.rubs[i].enabled,
        set: |l, i, v| l.rubs[i].enabled = v,
    },
];

/// A layout's value out of range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LayoutError {
    /// The element's kind.
    pub element: ElementKind,
    /// Its index in the layout's list.
    pub index: usize,
    /// The field.
    pub field: &'static str,
    /// The value refused.
    pub value: f64,
    /// What it must be.
    pub requirement: &'static str,
}

impl fmt::Display for LayoutError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} {} {} = {}: must be {}",
            self.element.name(),
            self.index,
            self.field,
            self.value,
            self.requirement
        )
    }
}

impl Layout {
    /// Elements of `kind`.
    pub fn count(&self, kind: ElementKind) -> usize {
        match kind {
            ElementKind::Bearing => self.bearings.len(),
            ElementKind::Pedestal => self.pedestals.len(),
            ElementKind::Rub => self.rubs.len(),
            ElementKind::Unbalance => self.unbalances.len(),
        }
    }

    /// Checks every element's values ([`ELEMENT_FIELDS`]), every linear
    /// bearing's table (finite, ascending in speed) and the first rub's
    /// tolerance.
    pub fn validate(&self) -> Result<(), LayoutError> {
        for field in &ELEMENT_FIELDS {
            for index in 0..self.count(field.element) {
                if let Some(value) = (field.get)(self, index) {
                    field.requirement.check(value).map_err(|requirement| LayoutError {
                        element: field.element,
                        index,
                        field: field.name,
                        value,
                        requirement,
                    })?;
                }
            }
        }
        for (index, b) in self.bearings.iter().enumerate() {
            if let BearingLaw::Linear { first, count, .. } = b.law {
                let rows = &self.coefficients[first as usize..(first + count) as usize];
                for (k, row) in rows.iter().enumerate() {
                    let values = [row.stiffness, row.damping].into_iter().flatten().flatten();
                    let bad = values.chain([row.speed]).find(|v| !v.is_finite());
                    let descending = k > 0 && row.speed <= rows[k - 1].speed;
                    if bad.is_some() || descending {
                        let (value, requirement) = match bad {
                            Some(v) => (v, "finite"),
                            None => (row.speed, "above the speed of the row before"),
                        };
                        return Err(LayoutError {
                            element: ElementKind::Bearing,
                            index,
                            field: "coefficients",
                            value,
                            requirement,
                        });
                    }
                }
            }
        }
        if Requirement::PositiveOrInfinite.check(self.rub_tolerance).is_err() {
            let requirement = "positive (infinity: the compliant casing)";
            return Err(LayoutError {
                element: ElementKind::Rub,
                index: 0,
                field: "tolerance",
                value: self.rub_tolerance,
                requirement,
            });
        }
        Ok(())
    }

    /// Whether every index the layout holds is in range for a model of
    /// `h` shaft pairs: journals and rubs among the first
    /// [`Layout::nonlinear_pairs`], pedestals among its own, coefficient
    /// rows among its table's, coordinates (even: an x, its y after it)
    /// among the `2(h + Q)` — what [`crate::Simulator::with_layout`]
    /// needs to index safely.
    pub fn indices_fit(&self, h: usize) -> bool {
        let (p, q) = (self.nonlinear_pairs as usize, self.pedestals.len());
        let n = 2 * (h + q);
        let coordinate = |c: &u8| (*c as usize).is_multiple_of(2) && (*c as usize) + 1 < n;
        p <= h
            && self.bearings.iter().all(|b| {
                (b.journal as usize) < p
                    && b.pedestal.is_none_or(|j| (j as usize) < q)
                    && match b.law {
                        BearingLaw::Film(_) => true,
                        BearingLaw::Linear { first, count, .. } => {
                            count > 0 && first as usize + count as usize <= self.coefficients.len()
                        }
                    }
            })
            && self.rubs.iter().all(|r| (r.pair as usize) < p)
            && self.unbalances.iter().all(|u| u.coordinates.iter().all(coordinate))
            && self.probes.iter().all(|pr| !pr.coordinates.is_empty() && pr.coordinates.iter().all(coordinate))
    }
}
