//! Parameters of the simulator (docs/model.md), their defaults and validation.
//!
//! Every parameter has a dotted name (`bearing.clearance`), the name the FMU
//! and the CLI use too. [`REAL_PARAMETERS`] and [`BOOLEAN_PARAMETERS`] list
//! them once, with unit and meaning, so that every front end reads one table.

use core::fmt;

/// rpm to rad/s.
pub const RPM: f64 = core::f64::consts::PI / 30.0;

/// The reference penetration tolerance ζ of the rigid casing, m (the
/// default casing is compliant, `rub.tolerance = ∞`).
pub const RIGID_CASING_TOLERANCE: f64 = 1e-6;

/// Oil film of one short journal bearing (both bearings are alike).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BearingParameters {
    /// Bearing length L, m.
    pub length: f64,
    /// Bearing diameter D, m.
    pub diameter: f64,
    /// Radial clearance c, m.
    pub clearance: f64,
    /// Oil viscosity η, Pa·s.
    pub viscosity: f64,
    /// Stiffness of the bearing wall the journal meets at eccentricity 1, N/m.
    pub wall_stiffness: f64,
}

/// Disc-casing rub at disc 2 (node 19).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RubParameters {
    /// Whether the casing is there at all.
    pub enabled: bool,
    /// Radial clearance c_r, m.
    pub clearance: f64,
    /// Contact stiffness k_r, N/m.
    pub stiffness: f64,
    /// Friction coefficient f.
    pub friction: f64,
    /// Penetration tolerance ζ of the augmented-Lagrange loop, m.
    /// `f64::INFINITY` (the default) is the compliant casing: the contact
    /// is the spring k_r of the paper's eq. (5), the plain penalty law. A
    /// finite ζ makes the casing rigid (penetration below ζ, with the
    /// plastic impact law of docs/model.md); [`RIGID_CASING_TOLERANCE`] is
    /// its reference value.
    pub tolerance: f64,
    /// Centre the casing on node 19's static equilibrium with faults off at
    /// [`Self::casing_reference_speed`], found once when the simulator is
    /// built (`true`), or at [`Self::casing_centre`] (`false`).
    pub casing_auto: bool,
    /// Speed of the reference equilibrium of an automatic casing, rad/s.
    pub casing_reference_speed: f64,
    /// Casing centre `[x, y]` when not automatic, m.
    pub casing_centre: [f64; 2],
}

/// Loose right pedestal (vertical support law, paper eqs. (1)–(2)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoosenessParameters {
    /// Whether the bolt is loose; when not, the pedestal stands on k_f3 alone.
    pub enabled: bool,
    /// Foundation stiffness k_f3, N/m (also the horizontal support).
    pub foundation_stiffness: f64,
    /// Stiffness of the sound bolts k_f2, N/m.
    pub bolt_stiffness: f64,
    /// Gap δ of the loose bolt, m.
    pub gap: f64,
}

/// The right bearing's pedestal (node 26).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PedestalParameters {
    /// Mass m_p, kg.
    pub mass: f64,
    /// Damper d to the foundation in x and y, N·s/m.
    pub damping: f64,
}

/// Numerical integration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolverParameters {
    /// Internal time step h, s: every interval is split into equal steps ≤ h.
    pub time_step: f64,
    /// Newmark β.
    pub beta: f64,
    /// Newmark γ.
    pub gamma: f64,
}

/// Everything that defines a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Parameters {
    /// Unbalance of each disc, kg·m (both discs in phase, along +x at φ = 0).
    pub unbalance: f64,
    /// Both journal bearings.
    pub bearing: BearingParameters,
    /// Rub at disc 2.
    pub rub: RubParameters,
    /// Pedestal looseness.
    pub looseness: LoosenessParameters,
    /// Right pedestal.
    pub pedestal: PedestalParameters,
    /// Rayleigh damping ratio of the shaft's first bending mode, ξ1.
    pub rayleigh_xi1: f64,
    /// Rayleigh damping ratio of the shaft's second bending mode, ξ2.
    pub rayleigh_xi2: f64,
    /// Gravitational acceleration, m/s², acting in −y.
    pub gravity: f64,
    /// Speed at which the simulator starts, at rest in its static
    /// equilibrium, rad/s.
    pub initial_speed: f64,
    /// Integrator.
    pub solver: SolverParameters,
}

impl Default for Parameters {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl Parameters {
    /// The defaults (docs/model.md), as a constant.
    pub const DEFAULT: Self = Self {
        unbalance: 156e-6,
        bearing: BearingParameters {
            length: 0.010,
            diameter: 0.020,
            clearance: 0.3e-3,
            viscosity: 0.04,
            wall_stiffness: 1e9,
        },
        rub: RubParameters {
            enabled: true,
            clearance: 200e-6,
            stiffness: 2e7,
            friction: 0.3,
            tolerance: f64::INFINITY,
            casing_auto: true,
            casing_reference_speed: 3000.0 * RPM,
            casing_centre: [0.0, 0.0],
        },
        looseness: LoosenessParameters { enabled: true, foundation_stiffness: 1e9, bolt_stiffness: 8e5, gap: 10e-6 },
        pedestal: PedestalParameters { mass: 1.0, damping: 2e3 },
        rayleigh_xi1: 0.02,
        rayleigh_xi2: 0.02,
        gravity: 9.81,
        initial_speed: 0.0,
        solver: SolverParameters { time_step: DEFAULT_TIME_STEP, beta: 0.25, gamma: 0.5 },
    };
}

/// Default internal step h, s: 1/16 000 s, five steps to the 3.2 kHz output
/// interval of a run-up, and the longest such step that keeps the accuracy
/// contract (step halving changes ½X, 1X and 2X by < 0.5 % at every
/// validation speed; 78.1 µs misses it; the study is in
/// docs/performance.md).
pub const DEFAULT_TIME_STEP: f64 = 6.25e-5;

/// A parameter value that makes the model meaningless.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamError {
    /// Dotted name of the parameter.
    pub name: &'static str,
    /// The value refused.
    pub value: f64,
    /// What it must be.
    pub requirement: &'static str,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "parameter `{}` = {} is invalid: it must be {}", self.name, self.value, self.requirement)
    }
}

#[cfg(feature = "std")]
impl std::error::Error for ParamError {}

/// What a real parameter must satisfy.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Requirement {
    /// Finite and > 0.
    Positive,
    /// Finite and ≥ 0.
    NonNegative,
    /// > 0, `+∞` allowed.
    PositiveOrInfinite,
    /// Finite.
    Finite,
    /// In `[0, 1)`.
    DampingRatio,
}

impl Requirement {
    pub fn check(self, v: f64) -> Result<(), &'static str> {
        let ok = match self {
            Requirement::Positive => v.is_finite() && v > 0.0,
            Requirement::NonNegative => v.is_finite() && v >= 0.0,
            Requirement::PositiveOrInfinite => v > 0.0 && !v.is_nan(),
            Requirement::Finite => v.is_finite(),
            Requirement::DampingRatio => v.is_finite() && (0.0..1.0).contains(&v),
        };
        if ok {
            Ok(())
        } else {
            Err(match self {
                Requirement::Positive => "finite and positive",
                Requirement::NonNegative => "finite and not negative",
                Requirement::PositiveOrInfinite => "positive (infinity allowed)",
                Requirement::Finite => "finite",
                Requirement::DampingRatio => "a damping ratio in [0, 1)",
            })
        }
    }
}

/// A real parameter: its name, unit, meaning, default, and how to read and
/// write it.
#[derive(Clone, Copy)]
pub struct RealParameter {
    /// Dotted name.
    pub name: &'static str,
    /// SI unit (FMI unit name).
    pub unit: &'static str,
    /// One line for people.
    pub description: &'static str,
    /// What a valid value is.
    pub requirement: Requirement,
    /// Reads the value.
    pub get: fn(&Parameters) -> f64,
    /// Writes the value (unchecked; [`Parameters::validate`] checks).
    pub set: fn(&mut Parameters, f64),
}

/// A Boolean parameter.
#[derive(Clone, Copy)]
pub struct BooleanParameter {
    /// Dotted name.
    pub name: &'static str,
    /// One line for people.
    pub description: &'static str,
    /// Reads the value.
    pub get: fn(&Parameters) -> bool,
    /// Writes the value.
    pub set: fn(&mut Parameters, bool),
}

macro_rules! real {
    ($name:literal, $unit:literal, $req:ident, $desc:literal, |$p:ident| $field:expr) => {
        RealParameter {
            name: $name,
            unit: $unit,
            description: $desc,
            requirement: Requirement::$req,
            get: |$p: &Parameters| $field,
            set: |$p: &mut Parameters, v: f64| $field = v,
        }
    };
}

/// All real parameters, in the order of their FMI value references.
pub const REAL_PARAMETERS: [RealParameter; 25] = [
    real!("unbalance", "kg.m", NonNegative, "Unbalance of each disc (both in phase)", |p| p.unbalance),
    real!("bearing.length", "m", Positive, "Journal bearing length L", |p| p.bearing.length),
    real!("bearing.diameter", "m", Positive, "Journal bearing diameter D", |p| p.bearing.diameter),
    real!("bearing.clearance", "m", Positive, "Journal bearing radial clearance c", |p| p.bearing.clearance),
    real!("bearing.viscosity", "Pa.s", NonNegative, "Oil viscosity eta", |p| p.bearing.viscosity),
    real!("bearing.wall_stiffness", "N/m", Positive, "Bearing wall contact stiffness beyond eccentricity 1", |p| p
        .bearing
        .wall_stiffness),
    real!("rub.clearance", "m", Positive, "Radial clearance c_r between disc 2 and the casing", |p| p.rub.clearance),
    real!("rub.stiffness", "N/m", Positive, "Rub contact stiffness k_r", |p| p.rub.stiffness),
    real!("rub.friction", "1", NonNegative, "Rub friction coefficient f", |p| p.rub.friction),
    real!(
        "rub.tolerance",
        "m",
        PositiveOrInfinite,
        "Augmented-Lagrange penetration tolerance zeta (inf: penalty)",
        |p| p.rub.tolerance
    ),
    real!(
        "rub.casing_reference_speed",
        "rad/s",
        Finite,
        "Speed of the faults-off static equilibrium the casing is centred on (when rub.casing_auto)",
        |p| p.rub.casing_reference_speed
    ),
    real!("rub.casing_x", "m", Finite, "Casing centre x (when not rub.casing_auto)", |p| p.rub.casing_centre[0]),
    real!("rub.casing_y", "m", Finite, "Casing centre y (when not rub.casing_auto)", |p| p.rub.casing_centre[1]),
    real!("looseness.foundation_stiffness", "N/m", Positive, "Foundation stiffness k_f3", |p| p
        .looseness
        .foundation_stiffness),
    real!("looseness.bolt_stiffness", "N/m", NonNegative, "Stiffness of the sound bolts k_f2", |p| p
        .looseness
        .bolt_stiffness),
    real!("looseness.gap", "m", NonNegative, "Gap of the loose bolt delta", |p| p.looseness.gap),
    real!("pedestal.mass", "kg", Positive, "Right pedestal mass m_p", |p| p.pedestal.mass),
    real!("pedestal.damping", "N.s/m", NonNegative, "Pedestal damper d to the foundation", |p| p.pedestal.damping),
    real!("rayleigh.xi1", "1", DampingRatio, "Shaft damping ratio at its first bending mode", |p| p.rayleigh_xi1),
    real!("rayleigh.xi2", "1", DampingRatio, "Shaft damping ratio at its second bending mode", |p| p.rayleigh_xi2),
    real!("gravity", "m/s2", Finite, "Gravitational acceleration (acts in -y)", |p| p.gravity),
    real!("initial_speed", "rad/s", Finite, "Speed of the static equilibrium the run starts from", |p| p.initial_speed),
    real!("solver.time_step", "s", Positive, "Internal Newmark step h", |p| p.solver.time_step),
    real!("solver.newmark_beta", "1", Positive, "Newmark beta (stable for beta >= gamma/2)", |p| p.solver.beta),
    real!("solver.newmark_gamma", "1", Positive, "Newmark gamma (>= 1/2; 1/2 adds no numerical damping)", |p| p
        .solver
        .gamma),
];

/// All Boolean parameters, in the order of their FMI value references.
pub const BOOLEAN_PARAMETERS: [BooleanParameter; 3] = [
    BooleanParameter {
        name: "rub.enabled",
        description: "Disc 2 can rub on the casing",
        get: |p| p.rub.enabled,
        set: |p, v| p.rub.enabled = v,
    },
    BooleanParameter {
        name: "looseness.enabled",
        description: "The right pedestal's bolt is loose",
        get: |p| p.looseness.enabled,
        set: |p, v| p.looseness.enabled = v,
    },
    BooleanParameter {
        name: "rub.casing_auto",
        description: "Centre the casing on node 19's faults-off equilibrium at rub.casing_reference_speed",
        get: |p| p.rub.casing_auto,
        set: |p, v| p.rub.casing_auto = v,
    },
];

impl Parameters {
    /// The value of the named real parameter.
    pub fn real(&self, name: &str) -> Option<f64> {
        REAL_PARAMETERS.iter().find(|p| p.name == name).map(|p| (p.get)(self))
    }

    /// Sets the named real parameter without checking it ([`Self::validate`]
    /// checks); `false` when there is no such parameter.
    pub fn set_real(&mut self, name: &str, value: f64) -> bool {
        REAL_PARAMETERS.iter().find(|p| p.name == name).map(|p| (p.set)(self, value)).is_some()
    }

    /// Checks every value; the first bad one is named in the error.
    pub fn validate(&self) -> Result<(), ParamError> {
        for p in REAL_PARAMETERS.iter() {
            let value = (p.get)(self);
            p.requirement.check(value).map_err(|requirement| ParamError { name: p.name, value, requirement })?;
        }
        let SolverParameters { beta, gamma, .. } = self.solver;
        if !(gamma.is_finite() && gamma >= 0.5) {
            return Err(ParamError { name: "solver.newmark_gamma", value: gamma, requirement: "at least 1/2" });
        }
        if beta < 0.5 * gamma {
            return Err(ParamError {
                name: "solver.newmark_beta",
                value: beta,
                requirement: "at least gamma/2 (unconditional stability)",
            });
        }
        Ok(())
    }
}
