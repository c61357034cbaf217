//! FMI 3.0 Co-Simulation over any [`Model`]: the allowed-states table, the
//! logger, and one generic function per exported function (the common and
//! Co-Simulation functions of `fmi3Functions.h`). [`export_fmi3!`] writes
//! the `extern "C"` symbols of a model; their signatures are checked against
//! the standard's header types at compile time.
//!
//! Input timing (FMI 3.0, section 4.2): a value set before
//! `fmi3DoStep(tc, h)` is the input at `tc` and is held over the step.
//! FMI 3.0 has no input derivatives; in their place it offers intermediate
//! updates (`providesIntermediateUpdate`), which this FMU does not provide:
//! a master that wants a ramp within a step sets the input at finer
//! communication points, or uses the FMI 2.0 FMU with its input derivative.
#![allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]

use std::ffi::{c_char, CString};
use std::ptr;

pub use fmi_sys::fmi3 as sys;
use sys::*;

use crate::description;
use crate::ffi::{self, array, array_mut, call, guarded, state, text, ModeNames};
use crate::instance::{Instance, Mode, Modes, Res, Sink, Status};
use crate::model::Model;

/// FMI 3.0's names of the modes.
pub const MODE_NAMES: ModeNames =
    ["Instantiated", "InitializationMode", "StepMode", "StepDiscarded", "Terminated", "Error"];

const LIVE: Modes = Modes::ANY;
const SETTABLE: Modes = Modes::of(&[Mode::Instantiated, Mode::InitializationMode, Mode::Stepping]);
const READABLE: Modes = Modes::ANY;
const SAVABLE: Modes =
    Modes::of(&[Mode::Instantiated, Mode::InitializationMode, Mode::Stepping, Mode::StepFailed, Mode::Terminated]);
/// Functions of features this FMU does not offer (event mode, clocks,
/// configuration mode, derivatives, intermediate update).
const NEVER: Modes = Modes::NONE;

/// The allowed-states table (FMI 3.0, section 4.2.5), one mask a function.
pub mod allowed {
    use super::*;
    crate::__allowed_states! {
        fmi3SetDebugLogging: LIVE;
        fmi3EnterInitializationMode: Modes::of(&[Mode::Instantiated]);
        fmi3ExitInitializationMode: Modes::of(&[Mode::InitializationMode]);
        fmi3EnterEventMode: NEVER;
        fmi3Terminate: Modes::of(&[Mode::Stepping, Mode::StepFailed]);
        fmi3Reset: LIVE;
        fmi3GetFloat32: READABLE;
        fmi3GetFloat64: READABLE;
        fmi3GetInt8: READABLE;
        fmi3GetUInt8: READABLE;
        fmi3GetInt16: READABLE;
        fmi3GetUInt16: READABLE;
        fmi3GetInt32: READABLE;
        fmi3GetUInt32: READABLE;
        fmi3GetInt64: READABLE;
        fmi3GetUInt64: READABLE;
        fmi3GetBoolean: READABLE;
        fmi3GetString: READABLE;
        fmi3GetBinary: READABLE;
        fmi3GetClock: NEVER;
        fmi3SetFloat32: SETTABLE;
        fmi3SetFloat64: SETTABLE;
        fmi3SetInt8: SETTABLE;
        fmi3SetUInt8: SETTABLE;
        fmi3SetInt16: SETTABLE;
        fmi3SetUInt16: SETTABLE;
        fmi3SetInt32: SETTABLE;
        fmi3SetUInt32: SETTABLE;
        fmi3SetInt64: SETTABLE;
        fmi3SetUInt64: SETTABLE;
        fmi3SetBoolean: SETTABLE;
        fmi3SetString: SETTABLE;
        fmi3SetBinary: SETTABLE;
        fmi3SetClock: NEVER;
        fmi3GetNumberOfVariableDependencies: NEVER;
        fmi3GetVariableDependencies: NEVER;
        fmi3GetFMUState: SAVABLE;
        fmi3SetFMUState: LIVE;
        fmi3FreeFMUState: LIVE;
        fmi3SerializedFMUStateSize: LIVE;
        fmi3SerializeFMUState: LIVE;
        fmi3DeserializeFMUState: LIVE;
        fmi3GetDirectionalDerivative: NEVER;
        fmi3GetAdjointDerivative: NEVER;
        fmi3EnterConfigurationMode: NEVER;
        fmi3ExitConfigurationMode: NEVER;
        fmi3GetIntervalDecimal: NEVER;
        fmi3GetIntervalFraction: NEVER;
        fmi3GetShiftDecimal: NEVER;
        fmi3GetShiftFraction: NEVER;
        fmi3SetIntervalDecimal: NEVER;
        fmi3SetIntervalFraction: NEVER;
        fmi3SetShiftDecimal: NEVER;
        fmi3SetShiftFraction: NEVER;
        fmi3EvaluateDiscreteStates: NEVER;
        fmi3UpdateDiscreteStates: NEVER;
        fmi3EnterStepMode: NEVER;
        fmi3GetOutputDerivatives: NEVER;
        fmi3DoStep: Modes::of(&[Mode::Stepping]);
        fmi3EnterContinuousTimeMode: NEVER;
        fmi3CompletedIntegratorStep: NEVER;
        fmi3SetTime: NEVER;
        fmi3SetContinuousStates: NEVER;
        fmi3GetContinuousStateDerivatives: NEVER;
        fmi3GetEventIndicators: NEVER;
        fmi3GetContinuousStates: NEVER;
        fmi3GetNominalsOfContinuousStates: NEVER;
        fmi3GetNumberOfEventIndicators: NEVER;
        fmi3GetNumberOfContinuousStates: NEVER;
        fmi3ActivateModelPartition: NEVER;
    }
}

/// The master's `fmi3LogMessageCallback` (plain text messages).
struct Logger {
    callback: fmi3LogMessageCallback,
    environment: fmi3InstanceEnvironment,
}

impl Sink for Logger {
    fn emit(&self, status: Status, category: &str, message: &str) {
        let Some(callback) = self.callback else { return };
        let text = CString::new(message.replace('\0', "")).unwrap_or_default();
        let category = CString::new(category).unwrap_or_default();
        // SAFETY: NUL-terminated strings alive for the call.
        unsafe { callback(self.environment, status as fmi3Status, category.as_ptr(), text.as_ptr()) };
    }
}

unsafe fn run<M: Model>(c: fmi3Instance, f: &ffi::Function, body: impl FnOnce(&mut Instance<M>) -> Res) -> fmi3Status {
    unsafe { call::<M>(c, f, &MODE_NAMES, body) as fmi3Status }
}

/// The model's instantiation token (a hash of its FMI 3.0 model description).
pub fn token<M: Model>(def: &'static M::Definition) -> String {
    description::fmi3_token::<M>(def)
}

pub fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

pub unsafe fn fmi3SetDebugLogging<M: Model>(
    c: fmi3Instance,
    loggingOn: fmi3Boolean,
    nCategories: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    unsafe {
        run::<M>(c, &allowed::fmi3SetDebugLogging, |i| {
            let cats = array("categories", categories, nCategories)?;
            let names =
                cats.iter().map(|&p| text(p)).collect::<Option<Vec<_>>>().ok_or("a category name is a null pointer")?;
            let names: Vec<&str> = names.iter().map(String::as_str).collect();
            i.set_debug_logging(loggingOn, &names)
        })
    }
}

/// Refuses an instantiation with a logged reason.
fn refuse(logger: &Logger, function: &str, why: &str) -> fmi3Instance {
    logger.emit(Status::Error, "logStatusError", &format!("{function}: {why}"));
    ptr::null_mut()
}

pub unsafe fn fmi3InstantiateModelExchange<M: Model>(
    _instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
) -> fmi3Instance {
    let logger = Logger { callback: logMessage, environment: instanceEnvironment };
    guarded(ptr::null_mut(), || refuse(&logger, "fmi3InstantiateModelExchange", "this FMU is Co-Simulation only"))
}

pub unsafe fn fmi3InstantiateScheduledExecution<M: Model>(
    _instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _clockUpdate: fmi3ClockUpdateCallback,
    _lockPreemption: fmi3LockPreemptionCallback,
    _unlockPreemption: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    let logger = Logger { callback: logMessage, environment: instanceEnvironment };
    guarded(ptr::null_mut(), || refuse(&logger, "fmi3InstantiateScheduledExecution", "this FMU is Co-Simulation only"))
}

pub unsafe fn fmi3InstantiateCoSimulation<M: Model>(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    _visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    eventModeUsed: fmi3Boolean,
    _earlyReturnAllowed: fmi3Boolean,
    _requiredIntermediateVariables: *const fmi3ValueReference,
    _nRequiredIntermediateVariables: usize,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _intermediateUpdate: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    let logger = Logger { callback: logMessage, environment: instanceEnvironment };
    guarded(ptr::null_mut(), || unsafe {
        const F: &str = "fmi3InstantiateCoSimulation";
        let name = text(instanceName).unwrap_or_default();
        if name.trim().is_empty() {
            return refuse(&logger, F, "instanceName must be a non-empty string");
        }
        let resources = text(resourcePath).filter(|p| !p.is_empty()).map(std::path::PathBuf::from);
        let def = match M::define(resources.as_deref()) {
            Ok(def) => def,
            Err(why) => return refuse(&logger, F, &why),
        };
        let expected = token::<M>(def);
        let given = text(instantiationToken).unwrap_or_default();
        if given != expected {
            return refuse(&logger, F, &format!("instantiationToken `{given}` is not this FMU's `{expected}`"));
        }
        if eventModeUsed {
            return refuse(
                &logger,
                F,
                "this FMU has no event mode (hasEventMode is false): eventModeUsed must be false",
            );
        }
        let inst = Instance::<M>::new(def, Box::new(logger), loggingOn);
        inst.event(&format!("{F}: `{name}`"));
        ffi::register(inst)
    })
}

pub unsafe fn fmi3FreeInstance<M: Model>(c: fmi3Instance) {
    unsafe { ffi::free_instance::<M>(c, "fmi3FreeInstance") }
}

pub unsafe fn fmi3EnterInitializationMode<M: Model>(
    c: fmi3Instance,
    _toleranceDefined: fmi3Boolean,
    _tolerance: fmi3Float64,
    startTime: fmi3Float64,
    stopTimeDefined: fmi3Boolean,
    stopTime: fmi3Float64,
) -> fmi3Status {
    unsafe {
        run::<M>(c, &allowed::fmi3EnterInitializationMode, |i| {
            i.set_experiment(startTime, stopTimeDefined.then_some(stopTime))?;
            i.enter_initialization_mode()
        })
    }
}

pub unsafe fn fmi3ExitInitializationMode<M: Model>(c: fmi3Instance) -> fmi3Status {
    unsafe { run::<M>(c, &allowed::fmi3ExitInitializationMode, |i| i.exit_initialization_mode()) }
}

pub unsafe fn fmi3Terminate<M: Model>(c: fmi3Instance) -> fmi3Status {
    unsafe { run::<M>(c, &allowed::fmi3Terminate, |i| i.terminate()) }
}

pub unsafe fn fmi3Reset<M: Model>(c: fmi3Instance) -> fmi3Status {
    unsafe { run::<M>(c, &allowed::fmi3Reset, |i| i.reset()) }
}

/// The value references of a get/set of scalars: `nValues` must be
/// `nValueReferences`.
unsafe fn scalars<'a>(vr: *const fmi3ValueReference, nvr: usize, n_values: usize) -> Res<&'a [u32]> {
    if nvr != n_values {
        return Err(format!(
            "nValues = {n_values} but nValueReferences = {nvr}: every variable of this FMU is a scalar"
        ));
    }
    unsafe { array("valueReferences", vr, nvr) }
}

/// The generic get/set functions of FMI 3.0's value types, all alike but
/// for what they do with the value references and the values:
/// `name(values: pointer type) => |instance, value references| body;`.
macro_rules! values_functions {
    ($($name:ident($values:ident: $ptr:ty, $n:ident) => |$i:pat_param, $vrs:ident| $body:expr;)*) => {$(
        pub unsafe fn $name<M: Model>(
            c: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: usize,
            $values: $ptr,
            $n: usize,
        ) -> fmi3Status {
            unsafe {
                run::<M>(c, &allowed::$name, |$i| {
                    let $vrs = scalars(valueReferences, nValueReferences, $n)?;
                    $body
                })
            }
        }
    )*};
}

values_functions! {
    fmi3GetFloat64(values: *mut fmi3Float64, n) => |i, vrs| i.get_real(vrs, array_mut("values", values, n)?);
    fmi3SetFloat64(values: *const fmi3Float64, n) => |i, vrs| i.set_real(vrs, array("values", values, n)?);
    // Booleans as bytes: written 0/1, read non-zero as true (the master's
    // memory need not hold valid bools).
    fmi3GetBoolean(values: *mut fmi3Boolean, n) =>
        |i, vrs| ffi::get_booleans(i, vrs, array_mut("values", values as *mut u8, n)?, |b| b as u8);
    fmi3SetBoolean(values: *const fmi3Boolean, n) =>
        |i, vrs| ffi::set_booleans(i, vrs, array("values", values as *const u8, n)?, |x| x != 0);
    // The types this FMU has no variables of.
    fmi3GetFloat32(_v: *mut fmi3Float32, n) => |_, vrs| ffi::no_variables(vrs);
    fmi3GetInt8(_v: *mut fmi3Int8, n) => |_, vrs| ffi::no_variables(vrs);
    fmi3GetUInt8(_v: *mut fmi3UInt8, n) => |_, vrs| ffi::no_variables(vrs);
    fmi3GetInt16(_v: *mut fmi3Int16, n) => |_, vrs| ffi::no_variables(vrs);
    fmi3GetUInt16(_v: *mut fmi3UInt16, n) => |_, vrs| ffi::no_variables(vrs);
    fmi3GetInt32(_v: *mut fmi3Int32, n) => |_, vrs| ffi::no_variables(vrs);
    fmi3GetUInt32(_v: *mut fmi3UInt32, n) => |_, vrs| ffi::no_variables(vrs);
    fmi3GetInt64(_v: *mut fmi3Int64, n) => |_, vrs| ffi::no_variables(vrs);
    fmi3GetUInt64(_v: *mut fmi3UInt64, n) => |_, vrs| ffi::no_variables(vrs);
    fmi3GetString(_v: *mut fmi3String, n) => |_, vrs| ffi::no_variables(vrs);
    fmi3SetFloat32(_v: *const fmi3Float32, n) => |_, vrs| ffi::no_variables(vrs);
    fmi3SetInt8(_v: *const fmi3Int8, n) => |_, vrs| ffi::no_variables(vrs);
    fmi3SetUInt8(_v: *const fmi3UInt8, n) => |_, vrs| ffi::no_variables(vrs);
    fmi3SetInt16(_v: *const fmi3Int16, n) => |_, vrs| ffi::no_variables(vrs);
    fmi3SetUInt16(_v: *const fmi3UInt16, n) => |_, vrs| ffi::no_variables(vrs);
    fmi3SetInt32(_v: *const fmi3Int32, n) => |_, vrs| ffi::no_variables(vrs);
    fmi3SetUInt32(_v: *const fmi3UInt32, n) => |_, vrs| ffi::no_variables(vrs);
    fmi3SetInt64(_v: *const fmi3Int64, n) => |_, vrs| ffi::no_variables(vrs);
    fmi3SetUInt64(_v: *const fmi3UInt64, n) => |_, vrs| ffi::no_variables(vrs);
    fmi3SetString(_v: *const fmi3String, n) => |_, vrs| ffi::no_variables(vrs);
}

pub unsafe fn fmi3GetBinary<M: Model>(
    c: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _valueSizes: *mut usize,
    _values: *mut fmi3Binary,
    nValues: usize,
) -> fmi3Status {
    unsafe {
        run::<M>(c, &allowed::fmi3GetBinary, |_| {
            ffi::no_variables(scalars(valueReferences, nValueReferences, nValues)?)
        })
    }
}

pub unsafe fn fmi3SetBinary<M: Model>(
    c: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _valueSizes: *const usize,
    _values: *const fmi3Binary,
    nValues: usize,
) -> fmi3Status {
    unsafe {
        run::<M>(c, &allowed::fmi3SetBinary, |_| {
            ffi::no_variables(scalars(valueReferences, nValueReferences, nValues)?)
        })
    }
}

/// Generic functions refused by their empty mask (features this FMU does
/// not declare): `name(arguments);`.
macro_rules! never {
    ($($name:ident($($arg:ident: $ty:ty),*);)*) => {$(
        pub unsafe fn $name<M: Model>(c: fmi3Instance, $(_: $ty),*) -> fmi3Status {
            unsafe { run::<M>(c, &allowed::$name, |_| Ok(Status::Ok)) }
        }
    )*};
}

never! {
    fmi3EnterEventMode();
    fmi3GetClock(vr: *const fmi3ValueReference, n: usize, v: *mut fmi3Clock);
    fmi3SetClock(vr: *const fmi3ValueReference, n: usize, v: *const fmi3Clock);
    fmi3GetNumberOfVariableDependencies(vr: fmi3ValueReference, n: *mut usize);
    fmi3GetVariableDependencies(vr: fmi3ValueReference, e: *mut usize, i: *mut fmi3ValueReference,
        ei: *mut usize, k: *mut fmi3DependencyKind, n: usize);
    fmi3GetDirectionalDerivative(u: *const fmi3ValueReference, nu: usize, k: *const fmi3ValueReference, nk: usize,
        s: *const fmi3Float64, ns: usize, o: *mut fmi3Float64, no: usize);
    fmi3GetAdjointDerivative(u: *const fmi3ValueReference, nu: usize, k: *const fmi3ValueReference, nk: usize,
        s: *const fmi3Float64, ns: usize, o: *mut fmi3Float64, no: usize);
    fmi3EnterConfigurationMode();
    fmi3ExitConfigurationMode();
    fmi3GetIntervalDecimal(vr: *const fmi3ValueReference, n: usize, i: *mut fmi3Float64, q: *mut fmi3IntervalQualifier);
    fmi3GetIntervalFraction(vr: *const fmi3ValueReference, n: usize, c: *mut fmi3UInt64, r: *mut fmi3UInt64,
        q: *mut fmi3IntervalQualifier);
    fmi3GetShiftDecimal(vr: *const fmi3ValueReference, n: usize, s: *mut fmi3Float64);
    fmi3GetShiftFraction(vr: *const fmi3ValueReference, n: usize, c: *mut fmi3UInt64, r: *mut fmi3UInt64);
    fmi3SetIntervalDecimal(vr: *const fmi3ValueReference, n: usize, i: *const fmi3Float64);
    fmi3SetIntervalFraction(vr: *const fmi3ValueReference, n: usize, c: *const fmi3UInt64, r: *const fmi3UInt64);
    fmi3SetShiftDecimal(vr: *const fmi3ValueReference, n: usize, s: *const fmi3Float64);
    fmi3SetShiftFraction(vr: *const fmi3ValueReference, n: usize, c: *const fmi3UInt64, r: *const fmi3UInt64);
    fmi3EvaluateDiscreteStates();
    fmi3UpdateDiscreteStates(a: *mut fmi3Boolean, b: *mut fmi3Boolean, c: *mut fmi3Boolean, d: *mut fmi3Boolean,
        e: *mut fmi3Boolean, t: *mut fmi3Float64);
    fmi3EnterStepMode();
    fmi3GetOutputDerivatives(vr: *const fmi3ValueReference, n: usize, o: *const fmi3Int32, v: *mut fmi3Float64,
        nv: usize);
    // Model Exchange and Scheduled Execution: an instance of this FMU is
    // never of those interface types.
    fmi3EnterContinuousTimeMode();
    fmi3CompletedIntegratorStep(no_set_prior: fmi3Boolean, enter_event_mode: *mut fmi3Boolean, terminate: *mut fmi3Boolean);
    fmi3SetTime(time: fmi3Float64);
    fmi3SetContinuousStates(x: *const fmi3Float64, n: usize);
    fmi3GetContinuousStateDerivatives(dx: *mut fmi3Float64, n: usize);
    fmi3GetEventIndicators(z: *mut fmi3Float64, n: usize);
    fmi3GetContinuousStates(x: *mut fmi3Float64, n: usize);
    fmi3GetNominalsOfContinuousStates(x: *mut fmi3Float64, n: usize);
    fmi3GetNumberOfEventIndicators(n: *mut usize);
    fmi3GetNumberOfContinuousStates(n: *mut usize);
    fmi3ActivateModelPartition(clock: fmi3ValueReference, time: fmi3Float64);
}

pub unsafe fn fmi3GetFMUState<M: Model>(c: fmi3Instance, FMUState: *mut fmi3FMUState) -> fmi3Status {
    unsafe { run::<M>(c, &allowed::fmi3GetFMUState, |i| state::save(i, FMUState)) }
}

pub unsafe fn fmi3SetFMUState<M: Model>(c: fmi3Instance, FMUState: fmi3FMUState) -> fmi3Status {
    unsafe { run::<M>(c, &allowed::fmi3SetFMUState, |i| state::restore(i, FMUState)) }
}

pub unsafe fn fmi3FreeFMUState<M: Model>(c: fmi3Instance, FMUState: *mut fmi3FMUState) -> fmi3Status {
    unsafe { run::<M>(c, &allowed::fmi3FreeFMUState, |_| state::free::<M>(FMUState)) }
}

pub unsafe fn fmi3SerializedFMUStateSize<M: Model>(
    c: fmi3Instance,
    FMUState: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    unsafe { run::<M>(c, &allowed::fmi3SerializedFMUStateSize, |_| state::size::<M>(FMUState, size)) }
}

pub unsafe fn fmi3SerializeFMUState<M: Model>(
    c: fmi3Instance,
    FMUState: fmi3FMUState,
    serializedState: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    unsafe { run::<M>(c, &allowed::fmi3SerializeFMUState, |_| state::serialize::<M>(FMUState, serializedState, size)) }
}

pub unsafe fn fmi3DeserializeFMUState<M: Model>(
    c: fmi3Instance,
    serializedState: *const fmi3Byte,
    size: usize,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    unsafe {
        run::<M>(c, &allowed::fmi3DeserializeFMUState, |i| {
            state::deserialize::<M>(i.definition(), serializedState, size, FMUState)
        })
    }
}

pub unsafe fn fmi3DoStep<M: Model>(
    c: fmi3Instance,
    currentCommunicationPoint: fmi3Float64,
    communicationStepSize: fmi3Float64,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    eventHandlingNeeded: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    earlyReturn: *mut fmi3Boolean,
    lastSuccessfulTime: *mut fmi3Float64,
) -> fmi3Status {
    unsafe {
        run::<M>(c, &allowed::fmi3DoStep, |i| {
            let flags = [eventHandlingNeeded, terminateSimulation, earlyReturn];
            if flags.iter().any(|p| p.is_null()) || lastSuccessfulTime.is_null() {
                return Err("eventHandlingNeeded, terminateSimulation, earlyReturn and lastSuccessfulTime must \
                            point to where the FMU writes them"
                    .into());
            }
            let s = i.do_step(currentCommunicationPoint, communicationStepSize)?;
            for p in flags {
                *(p as *mut u8) = 0;
            }
            *lastSuccessfulTime = i.time();
            Ok(s)
        })
    }
}

/// The names [`export_fmi3!`] exports: every function of `fmi3Functions.h`
/// (importers such as fmpy load them all; those of other interface types
/// return `fmi3Error`).
pub const EXPORTS: [&str; 75] = [
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3ActivateModelPartition",
];

/// Exports the FMI 3.0 Co-Simulation functions of a [`Model`] from the
/// crate it is invoked in (as [`crate::export_fmi2!`]).
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        mod fmi3_exports {
            #[allow(unused_imports)]
            use super::*;
            #[allow(unused_imports)]
            use $crate::fmi3::sys::*;
            $crate::__export_each! { $crate::fmi3, $model;
            fmi3GetVersion: fmi3GetVersionTYPE() -> *const ::std::ffi::c_char;
            fmi3SetDebugLogging: fmi3SetDebugLoggingTYPE(c: fmi3Instance, on: fmi3Boolean, n: usize, categories: *const fmi3String) -> fmi3Status;
            fmi3InstantiateModelExchange: fmi3InstantiateModelExchangeTYPE(name: fmi3String, token: fmi3String, path: fmi3String, visible: fmi3Boolean,
                on: fmi3Boolean, env: fmi3InstanceEnvironment, log: fmi3LogMessageCallback) -> fmi3Instance;
            fmi3InstantiateCoSimulation: fmi3InstantiateCoSimulationTYPE(name: fmi3String, token: fmi3String, path: fmi3String, visible: fmi3Boolean,
                on: fmi3Boolean, event_mode: fmi3Boolean, early_return: fmi3Boolean, required: *const fmi3ValueReference,
                n_required: usize, env: fmi3InstanceEnvironment, log: fmi3LogMessageCallback,
                update: fmi3IntermediateUpdateCallback) -> fmi3Instance;
            fmi3InstantiateScheduledExecution: fmi3InstantiateScheduledExecutionTYPE(name: fmi3String, token: fmi3String, path: fmi3String, visible: fmi3Boolean,
                on: fmi3Boolean, env: fmi3InstanceEnvironment, log: fmi3LogMessageCallback, clock: fmi3ClockUpdateCallback,
                lock: fmi3LockPreemptionCallback, unlock: fmi3UnlockPreemptionCallback) -> fmi3Instance;
            fmi3FreeInstance: fmi3FreeInstanceTYPE(c: fmi3Instance) -> ();
            fmi3EnterInitializationMode: fmi3EnterInitializationModeTYPE(c: fmi3Instance, tol_defined: fmi3Boolean, tol: fmi3Float64, start: fmi3Float64,
                stop_defined: fmi3Boolean, stop: fmi3Float64) -> fmi3Status;
            fmi3ExitInitializationMode: fmi3ExitInitializationModeTYPE(c: fmi3Instance) -> fmi3Status;
            fmi3EnterEventMode: fmi3EnterEventModeTYPE(c: fmi3Instance) -> fmi3Status;
            fmi3Terminate: fmi3TerminateTYPE(c: fmi3Instance) -> fmi3Status;
            fmi3Reset: fmi3ResetTYPE(c: fmi3Instance) -> fmi3Status;
            fmi3GetFloat32: fmi3GetFloat32TYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *mut fmi3Float32, nv: usize) -> fmi3Status;
            fmi3GetFloat64: fmi3GetFloat64TYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *mut fmi3Float64, nv: usize) -> fmi3Status;
            fmi3GetInt8: fmi3GetInt8TYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *mut fmi3Int8, nv: usize) -> fmi3Status;
            fmi3GetUInt8: fmi3GetUInt8TYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *mut fmi3UInt8, nv: usize) -> fmi3Status;
            fmi3GetInt16: fmi3GetInt16TYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *mut fmi3Int16, nv: usize) -> fmi3Status;
            fmi3GetUInt16: fmi3GetUInt16TYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *mut fmi3UInt16, nv: usize) -> fmi3Status;
            fmi3GetInt32: fmi3GetInt32TYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *mut fmi3Int32, nv: usize) -> fmi3Status;
            fmi3GetUInt32: fmi3GetUInt32TYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *mut fmi3UInt32, nv: usize) -> fmi3Status;
            fmi3GetInt64: fmi3GetInt64TYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *mut fmi3Int64, nv: usize) -> fmi3Status;
            fmi3GetUInt64: fmi3GetUInt64TYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *mut fmi3UInt64, nv: usize) -> fmi3Status;
            fmi3GetBoolean: fmi3GetBooleanTYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *mut fmi3Boolean, nv: usize) -> fmi3Status;
            fmi3GetString: fmi3GetStringTYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *mut fmi3String, nv: usize) -> fmi3Status;
            fmi3GetBinary: fmi3GetBinaryTYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, sizes: *mut usize, v: *mut fmi3Binary, nv: usize) -> fmi3Status;
            fmi3GetClock: fmi3GetClockTYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *mut fmi3Clock) -> fmi3Status;
            fmi3SetFloat32: fmi3SetFloat32TYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *const fmi3Float32, nv: usize) -> fmi3Status;
            fmi3SetFloat64: fmi3SetFloat64TYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *const fmi3Float64, nv: usize) -> fmi3Status;
            fmi3SetInt8: fmi3SetInt8TYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *const fmi3Int8, nv: usize) -> fmi3Status;
            fmi3SetUInt8: fmi3SetUInt8TYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *const fmi3UInt8, nv: usize) -> fmi3Status;
            fmi3SetInt16: fmi3SetInt16TYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *const fmi3Int16, nv: usize) -> fmi3Status;
            fmi3SetUInt16: fmi3SetUInt16TYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *const fmi3UInt16, nv: usize) -> fmi3Status;
            fmi3SetInt32: fmi3SetInt32TYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *const fmi3Int32, nv: usize) -> fmi3Status;
            fmi3SetUInt32: fmi3SetUInt32TYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *const fmi3UInt32, nv: usize) -> fmi3Status;
            fmi3SetInt64: fmi3SetInt64TYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *const fmi3Int64, nv: usize) -> fmi3Status;
            fmi3SetUInt64: fmi3SetUInt64TYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *const fmi3UInt64, nv: usize) -> fmi3Status;
            fmi3SetBoolean: fmi3SetBooleanTYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *const fmi3Boolean, nv: usize) -> fmi3Status;
            fmi3SetString: fmi3SetStringTYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *const fmi3String, nv: usize) -> fmi3Status;
            fmi3SetBinary: fmi3SetBinaryTYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, sizes: *const usize, v: *const fmi3Binary, nv: usize) -> fmi3Status;
            fmi3SetClock: fmi3SetClockTYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *const fmi3Clock) -> fmi3Status;
            fmi3GetNumberOfVariableDependencies: fmi3GetNumberOfVariableDependenciesTYPE(c: fmi3Instance, vr: fmi3ValueReference, n: *mut usize) -> fmi3Status;
            fmi3GetVariableDependencies: fmi3GetVariableDependenciesTYPE(c: fmi3Instance, vr: fmi3ValueReference, e: *mut usize, i: *mut fmi3ValueReference,
                ei: *mut usize, k: *mut fmi3DependencyKind, n: usize) -> fmi3Status;
            fmi3GetFMUState: fmi3GetFMUStateTYPE(c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status;
            fmi3SetFMUState: fmi3SetFMUStateTYPE(c: fmi3Instance, s: fmi3FMUState) -> fmi3Status;
            fmi3FreeFMUState: fmi3FreeFMUStateTYPE(c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status;
            fmi3SerializedFMUStateSize: fmi3SerializedFMUStateSizeTYPE(c: fmi3Instance, s: fmi3FMUState, size: *mut usize) -> fmi3Status;
            fmi3SerializeFMUState: fmi3SerializeFMUStateTYPE(c: fmi3Instance, s: fmi3FMUState, bytes: *mut fmi3Byte, size: usize) -> fmi3Status;
            fmi3DeserializeFMUState: fmi3DeserializeFMUStateTYPE(c: fmi3Instance, bytes: *const fmi3Byte, size: usize, s: *mut fmi3FMUState) -> fmi3Status;
            fmi3GetDirectionalDerivative: fmi3GetDirectionalDerivativeTYPE(c: fmi3Instance, u: *const fmi3ValueReference, nu: usize, k: *const fmi3ValueReference, nk: usize, s: *const fmi3Float64,
                ns: usize, o: *mut fmi3Float64, no: usize) -> fmi3Status;
            fmi3GetAdjointDerivative: fmi3GetAdjointDerivativeTYPE(c: fmi3Instance, u: *const fmi3ValueReference, nu: usize, k: *const fmi3ValueReference, nk: usize, s: *const fmi3Float64,
                ns: usize, o: *mut fmi3Float64, no: usize) -> fmi3Status;
            fmi3EnterConfigurationMode: fmi3EnterConfigurationModeTYPE(c: fmi3Instance) -> fmi3Status;
            fmi3ExitConfigurationMode: fmi3ExitConfigurationModeTYPE(c: fmi3Instance) -> fmi3Status;
            fmi3GetIntervalDecimal: fmi3GetIntervalDecimalTYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, i: *mut fmi3Float64, q: *mut fmi3IntervalQualifier) -> fmi3Status;
            fmi3GetIntervalFraction: fmi3GetIntervalFractionTYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, k: *mut fmi3UInt64, r: *mut fmi3UInt64,
                q: *mut fmi3IntervalQualifier) -> fmi3Status;
            fmi3GetShiftDecimal: fmi3GetShiftDecimalTYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, s: *mut fmi3Float64) -> fmi3Status;
            fmi3GetShiftFraction: fmi3GetShiftFractionTYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, k: *mut fmi3UInt64, r: *mut fmi3UInt64) -> fmi3Status;
            fmi3SetIntervalDecimal: fmi3SetIntervalDecimalTYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, i: *const fmi3Float64) -> fmi3Status;
            fmi3SetIntervalFraction: fmi3SetIntervalFractionTYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, k: *const fmi3UInt64, r: *const fmi3UInt64) -> fmi3Status;
            fmi3SetShiftDecimal: fmi3SetShiftDecimalTYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, s: *const fmi3Float64) -> fmi3Status;
            fmi3SetShiftFraction: fmi3SetShiftFractionTYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, k: *const fmi3UInt64, r: *const fmi3UInt64) -> fmi3Status;
            fmi3EvaluateDiscreteStates: fmi3EvaluateDiscreteStatesTYPE(c: fmi3Instance) -> fmi3Status;
            fmi3UpdateDiscreteStates: fmi3UpdateDiscreteStatesTYPE(c: fmi3Instance, a: *mut fmi3Boolean, b: *mut fmi3Boolean, d: *mut fmi3Boolean,
                e: *mut fmi3Boolean, f: *mut fmi3Boolean, t: *mut fmi3Float64) -> fmi3Status;
            fmi3EnterStepMode: fmi3EnterStepModeTYPE(c: fmi3Instance) -> fmi3Status;
            fmi3GetOutputDerivatives: fmi3GetOutputDerivativesTYPE(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, o: *const fmi3Int32, v: *mut fmi3Float64,
                nv: usize) -> fmi3Status;
            fmi3DoStep: fmi3DoStepTYPE(c: fmi3Instance, t: fmi3Float64, h: fmi3Float64, no_set_prior: fmi3Boolean,
                event: *mut fmi3Boolean, terminate: *mut fmi3Boolean, early: *mut fmi3Boolean, last: *mut fmi3Float64) -> fmi3Status;
            fmi3EnterContinuousTimeMode: fmi3EnterContinuousTimeModeTYPE(c: fmi3Instance) -> fmi3Status;
            fmi3CompletedIntegratorStep: fmi3CompletedIntegratorStepTYPE(c: fmi3Instance, no_set_prior: fmi3Boolean, enter_event_mode: *mut fmi3Boolean, terminate: *mut fmi3Boolean) -> fmi3Status;
            fmi3SetTime: fmi3SetTimeTYPE(c: fmi3Instance, time: fmi3Float64) -> fmi3Status;
            fmi3SetContinuousStates: fmi3SetContinuousStatesTYPE(c: fmi3Instance, x: *const fmi3Float64, n: usize) -> fmi3Status;
            fmi3GetContinuousStateDerivatives: fmi3GetContinuousStateDerivativesTYPE(c: fmi3Instance, dx: *mut fmi3Float64, n: usize) -> fmi3Status;
            fmi3GetEventIndicators: fmi3GetEventIndicatorsTYPE(c: fmi3Instance, z: *mut fmi3Float64, n: usize) -> fmi3Status;
            fmi3GetContinuousStates: fmi3GetContinuousStatesTYPE(c: fmi3Instance, x: *mut fmi3Float64, n: usize) -> fmi3Status;
            fmi3GetNominalsOfContinuousStates: fmi3GetNominalsOfContinuousStatesTYPE(c: fmi3Instance, x: *mut fmi3Float64, n: usize) -> fmi3Status;
            fmi3GetNumberOfEventIndicators: fmi3GetNumberOfEventIndicatorsTYPE(c: fmi3Instance, n: *mut usize) -> fmi3Status;
            fmi3GetNumberOfContinuousStates: fmi3GetNumberOfContinuousStatesTYPE(c: fmi3Instance, n: *mut usize) -> fmi3Status;
            fmi3ActivateModelPartition: fmi3ActivateModelPartitionTYPE(c: fmi3Instance, clock: fmi3ValueReference, time: fmi3Float64) -> fmi3Status;
            }
        }
    };
}
