//! What a model gives the FMI shell: its variables, how to build it from its
//! parameters, one communication step, and its state as bytes.
//!
//! The shell ([`crate::instance`], [`crate::fmi2`], [`crate::fmi3`]) does
//! everything FMI: the state machine, value references, start values,
//! logging, FMU states, the model description. A model implements
//! [`Model`] and is an FMU: `export_fmi2!(MyModel);` in a `staticlib` crate
//! (see `fmu/fmi2/`), packaged by `cargo xtask fmu`.

/// Why a step did not complete.
#[derive(Clone, Debug, PartialEq)]
pub enum StepFailure {
    /// The solver could not complete the step; the model is as it was before
    /// the step (the master may retry from a saved state with a smaller step).
    Discard(String),
    /// The step is impossible (an argument the model refuses).
    Error(String),
}

/// Reads a value of type `V` from a `T`.
pub type Get<T, V> = Box<dyn Fn(&T) -> V + Send + Sync>;
/// Writes a value of type `V` into a `T`.
pub type Set<T, V> = Box<dyn Fn(&mut T, V) + Send + Sync>;

/// How a variable is read and written, by kind. The accessors map FMI
/// values onto the model's own types (closures: a table made from a
/// definition reads element `i`'s field).
pub enum Kind<M: Model> {
    /// A Real (Float64) parameter, fixed after initialization.
    RealParameter {
        /// Unit (`"1"`: dimensionless).
        unit: &'static str,
        /// Reads the value.
        get: Get<M::Parameters, f64>,
        /// Writes the value (checked when the model is built).
        set: Set<M::Parameters, f64>,
    },
    /// A Boolean parameter, fixed after initialization.
    BooleanParameter {
        /// Reads the value.
        get: Get<M::Parameters, bool>,
        /// Writes the value.
        set: Set<M::Parameters, bool>,
    },
    /// A continuous Real input. The value set before a step is the input at
    /// the step's start; the shell passes its first time derivative too
    /// (FMI 2.0 input interpolation; 0 when the input is held).
    RealInput {
        /// Unit.
        unit: &'static str,
        /// Display unit (one of [`ModelInfo::display_units`]).
        display_unit: Option<&'static str>,
        /// Reads the value.
        get: Get<M::Inputs, f64>,
        /// Writes the value (the shell refuses NaN and infinities).
        set: Set<M::Inputs, f64>,
    },
    /// A discrete Boolean input, held over a step.
    BooleanInput {
        /// Reads the value.
        get: Get<M::Inputs, bool>,
        /// Writes the value.
        set: Set<M::Inputs, bool>,
    },
    /// A continuous Real output.
    RealOutput {
        /// Unit.
        unit: &'static str,
        /// Reads the value from the model.
        get: Get<M, f64>,
    },
    /// A discrete Boolean output.
    BooleanOutput {
        /// Reads the value from the model.
        get: Get<M, bool>,
    },
}

/// One variable of the model.
pub struct Variable<M: Model> {
    /// FMI name (structured naming: `disc1.x`).
    pub name: &'static str,
    /// Value reference, unique over all variables of the model (FMI 3.0
    /// requires it; FMI 2.0 uses the same numbers). Value reference
    /// [`TIME_VALUE_REFERENCE`] is the shell's independent variable `time`.
    pub value_reference: u32,
    /// One line for people.
    pub description: &'static str,
    /// Kind and access.
    pub kind: Kind<M>,
}

/// Value reference of the independent variable `time`, s, which the shell
/// declares and serves for every model.
pub const TIME_VALUE_REFERENCE: u32 = 0;

/// A display unit of a unit: `value_in_display_unit = factor * value`.
pub struct DisplayUnit {
    /// The unit it displays (`rad/s`).
    pub unit: &'static str,
    /// Its name (`rpm`).
    pub name: &'static str,
    /// Factor from the unit to the display unit.
    pub factor: f64,
}

/// The default experiment, s.
pub struct Experiment {
    /// Start time.
    pub start: f64,
    /// Stop time.
    pub stop: f64,
    /// Communication step.
    pub step: f64,
}

/// The experiment whose results the FMU carries (`extra/`, fmi-ls-ref):
/// the parameters at their start values, the inputs constant.
pub struct ReferenceExperiment {
    /// What it shows.
    pub description: &'static str,
    /// Stop time, s (start 0).
    pub stop: f64,
    /// Communication step, s.
    pub step: f64,
    /// Values of the Real inputs, by name (the others at their start values).
    pub inputs: &'static [(&'static str, f64)],
}

/// The model's name, identifier and documentation.
pub struct ModelInfo {
    /// `modelName`.
    pub name: &'static str,
    /// `modelIdentifier`: the file name of the shared library.
    pub identifier: &'static str,
    /// One sentence for people.
    pub description: &'static str,
    /// Version of the model.
    pub version: &'static str,
    /// `DefaultExperiment`.
    pub experiment: Experiment,
    /// The reference experiment.
    pub reference: ReferenceExperiment,
    /// Display units offered.
    pub display_units: &'static [DisplayUnit],
    /// Whether an output at a communication point depends on the inputs set
    /// at that point (`false`: they act over the next step only).
    pub direct_feedthrough: bool,
    /// The model's part of `documentation/index.html`, as HTML (headings
    /// from `<h2>`); the shell adds the interface, the variables and the
    /// log categories.
    pub documentation: &'static str,
}

/// A model the FMI shell can export.
///
/// A model is made over a [`Model::Definition`], read when an instance is
/// made: `()` for a model whose variables are written in its code, a rotor
/// read from the FMU's `resources/` for one whose variables come from a
/// file. Definitions are `'static`: a model keeps each one it reads for
/// the life of the process (one per FMU a process loads).
pub trait Model: Sized + 'static {
    /// The parameters, in the model's own type.
    type Parameters: Clone;
    /// The inputs at a communication point, in the model's own type.
    type Inputs: Clone + Copy;
    /// What the model is made over.
    type Definition: Sync + 'static;

    /// Name, identifier, documentation.
    const INFO: ModelInfo;

    /// Reads the definition from the FMU's resources folder (`None`: the
    /// master gave none); the error says what is missing or wrong.
    fn define(resources: Option<&std::path::Path>) -> Result<&'static Self::Definition, String>;

    /// The `modelName` of a definition (by default [`ModelInfo::name`]).
    fn name(_definition: &Self::Definition) -> String {
        Self::INFO.name.into()
    }

    /// The model description's one sentence of a definition (by default
    /// [`ModelInfo::description`]).
    fn description(_definition: &Self::Definition) -> String {
        Self::INFO.description.into()
    }

    /// The model's part of the documentation page of a definition (by
    /// default [`ModelInfo::documentation`]).
    fn documentation(_definition: &Self::Definition) -> String {
        Self::INFO.documentation.into()
    }

    /// Size of [`Model::state`], bytes.
    fn state_bytes(definition: &Self::Definition) -> usize;

    /// Every variable (without the shell's `time`).
    fn variables(definition: &'static Self::Definition) -> &'static [Variable<Self>];

    /// The parameters' start values.
    fn default_parameters(definition: &Self::Definition) -> Self::Parameters;

    /// The inputs' start values.
    fn default_inputs() -> Self::Inputs;

    /// Builds the model at its initial state; the error names the parameter
    /// that is wrong and why.
    fn new(definition: &'static Self::Definition, parameters: &Self::Parameters) -> Result<Self, String>;

    /// Advances the model by `h` seconds (positive, finite). `inputs` are the
    /// inputs at the step's start; `rates` hold, in the Real inputs' fields,
    /// their first time derivatives over the step (0: held), so that a Real
    /// input is `u + u̇ (t − t_c)` over the step. On failure the model must
    /// be as it was before the call, and its outputs finite.
    fn step(&mut self, h: f64, inputs: &Self::Inputs, rates: &Self::Inputs) -> Result<(), StepFailure>;

    /// The dynamic state, [`Model::state_bytes`] portable bytes: with the
    /// parameters, everything needed to continue bit for bit.
    fn state(&self) -> Vec<u8>;

    /// Continues from bytes of [`Model::state`] (of a model built from the
    /// same parameters); the error says why the bytes are refused.
    fn set_state(&mut self, bytes: &[u8]) -> Result<(), String>;
}
