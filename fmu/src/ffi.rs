//! The C side shared by both FMI versions: handles a master gets for
//! instances and FMU states, array arguments, and [`call`], which every
//! exported function goes through (handle and mode checks, panics caught,
//! errors logged).

use std::any::{Any, TypeId};
use std::collections::BTreeMap;
use std::ffi::{c_void, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Mutex;

use crate::instance::{Instance, Modes, Res, Status};
use crate::model::Model;

/// The live handles of this library: address → type of what it points to.
/// A call with any other pointer (freed, foreign, of another kind) is
/// refused without reading through it.
static LIVE: Mutex<BTreeMap<usize, TypeId>> = Mutex::new(BTreeMap::new());

fn live() -> std::sync::MutexGuard<'static, BTreeMap<usize, TypeId>> {
    // A panic never happens while the lock is held; a poisoned map is still valid.
    LIVE.lock().unwrap_or_else(|e| e.into_inner())
}

/// Boxes `value` and returns its handle.
pub fn register<T: Any>(value: T) -> *mut c_void {
    let p = Box::into_raw(Box::new(value));
    live().insert(p as usize, TypeId::of::<T>());
    p as *mut c_void
}

/// The value behind a live handle of type `T`.
///
/// # Safety
/// The master must not use the handle on another thread meanwhile.
pub unsafe fn get<'a, T: Any>(p: *const c_void) -> Option<&'a mut T> {
    let ok = live().get(&(p as usize)) == Some(&TypeId::of::<T>());
    // SAFETY: registered by `register::<T>` and not yet released.
    ok.then(|| unsafe { &mut *(p as *mut T) })
}

/// Takes back the value of a live handle of type `T` (the handle is dead after).
///
/// # Safety
/// As [`get`].
pub unsafe fn release<T: Any>(p: *const c_void) -> Option<Box<T>> {
    let mut map = live();
    if map.get(&(p as usize)) != Some(&TypeId::of::<T>()) {
        return None;
    }
    map.remove(&(p as usize));
    // SAFETY: registered by `register::<T>`, removed from the map just now.
    Some(unsafe { Box::from_raw(p as *mut T) })
}

/// The array argument `name` of `n` elements at `p`: empty when `n == 0`;
/// refused for a null pointer with `n > 0` or a length no array can have.
///
/// # Safety
/// A non-null `p` must point to `n` elements.
pub unsafe fn array<'a, T>(name: &str, p: *const T, n: usize) -> Res<&'a [T]> {
    if n == 0 {
        Ok(&[])
    } else if p.is_null() || n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        Err(null_array(name, n))
    } else {
        // SAFETY: the caller's promise.
        Ok(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// As [`array`], writable.
///
/// # Safety
/// As [`array`].
pub unsafe fn array_mut<'a, T>(name: &str, p: *mut T, n: usize) -> Res<&'a mut [T]> {
    // SAFETY: the caller's promise; `array` checked the pointer and length.
    unsafe { array(name, p as *const T, n).map(|a| std::slice::from_raw_parts_mut(a.as_ptr() as *mut T, a.len())) }
}

/// Reads Booleans into the master's array of its version's Boolean type.
pub fn get_booleans<M: Model, B>(i: &mut Instance<M>, vrs: &[u32], out: &mut [B], to: fn(bool) -> B) -> Res {
    let mut b = vec![false; vrs.len()];
    let s = i.get_boolean(vrs, &mut b)?;
    for (o, v) in out.iter_mut().zip(b) {
        *o = to(v);
    }
    Ok(s)
}

/// Sets Booleans from the master's array of its version's Boolean type.
pub fn set_booleans<M: Model, B: Copy>(i: &mut Instance<M>, vrs: &[u32], values: &[B], from: fn(B) -> bool) -> Res {
    i.set_boolean(vrs, &values.iter().map(|&x| from(x)).collect::<Vec<_>>())
}

/// Get/set of a type the model has no variable of: fine for no value
/// reference, refused for any.
pub fn no_variables(vrs: &[u32]) -> Res {
    match vrs.first() {
        None => Ok(Status::Ok),
        Some(v) => Err(format!("this FMU has no variable of this type (value reference {v})")),
    }
}

/// A C string argument (`None` for a null pointer), lossy UTF-8.
///
/// # Safety
/// A non-null `p` must be NUL-terminated.
pub unsafe fn text(p: *const std::ffi::c_char) -> Option<String> {
    // SAFETY: the caller's promise.
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}

/// The folder of an FMI 2.0 `fmuResourceLocation` URI (`file:///C:/x`,
/// `file:/x`, `file://localhost/x`, percent-encoded), or `None` for a URI
/// that is not a local file's.
pub fn resource_folder(uri: &str) -> Option<std::path::PathBuf> {
    let rest = uri.strip_prefix("file:")?;
    let rest = match rest.strip_prefix("//") {
        // An authority: empty or localhost.
        Some(r) => r.strip_prefix("localhost").unwrap_or(r),
        None => rest,
    };
    if !rest.starts_with('/') {
        return None;
    }
    let mut bytes = Vec::with_capacity(rest.len());
    let mut it = rest.bytes();
    while let Some(b) = it.next() {
        if b == b'%' {
            let hex = [it.next()?, it.next()?];
            bytes.push(u8::from_str_radix(std::str::from_utf8(&hex).ok()?, 16).ok()?);
        } else {
            bytes.push(b);
        }
    }
    let path = String::from_utf8(bytes).ok()?;
    // `/C:/x` is the drive path `C:/x`.
    let drive = path.len() >= 3 && path.as_bytes()[2] == b':' && path.as_bytes()[1].is_ascii_alphabetic();
    Some(std::path::PathBuf::from(if drive { &path[1..] } else { &path[..] }))
}

/// The message for a null pointer where an array of `n > 0` was expected.
pub fn null_array(name: &str, n: usize) -> String {
    format!("`{name}` is a null pointer (or the length {n} is impossible) but {n} elements were announced")
}

/// A function of an FMI version: its name and where it may be called.
pub struct Function {
    /// C name (`fmi2DoStep`).
    pub name: &'static str,
    /// The modes the FMI version allows it in.
    pub allowed: Modes,
}

/// The names an FMI version gives the modes, in the order of
/// [`crate::instance::Mode`].
pub type ModeNames = [&'static str; 6];

fn panic_message(p: &(dyn Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Runs `body` on the instance behind `c` after checking the handle and
/// that `f` is allowed in its mode. A call that succeeds is logged as an
/// event (`logEvents`); an `Err`, a refused mode or a panic is logged under
/// the function's name and enters the Error mode.
///
/// # Safety
/// `body` must uphold the safety of the raw arguments it captures.
pub unsafe fn call<M: Model>(
    c: *const c_void,
    f: &Function,
    names: &ModeNames,
    body: impl FnOnce(&mut Instance<M>) -> Res,
) -> Status {
    // SAFETY: the handle is checked against the live ones.
    let Some(inst) = (unsafe { get::<Instance<M>>(c) }) else { return Status::Error };
    let result = catch_unwind(AssertUnwindSafe(move || {
        if !f.allowed.contains(inst.mode()) {
            let allowed: Vec<&str> = f.allowed.iter().map(|m| names[m as usize]).collect();
            let why = if allowed.is_empty() {
                "never allowed: this FMU does not offer the feature (see its model description)".to_string()
            } else {
                format!("not allowed in {} (only in {})", names[inst.mode() as usize], allowed.join(", "))
            };
            return inst.fail(f.name, &why);
        }
        match body(inst) {
            Ok(s) => {
                inst.event(f.name);
                s
            }
            Err(m) => inst.fail(f.name, &m),
        }
    }));
    result.unwrap_or_else(|p| {
        let msg = format!("internal error (panic): {}", panic_message(&*p));
        // SAFETY: as above; the panicked closure no longer holds the instance.
        let inst = unsafe { get::<Instance<M>>(c) }.expect("still live");
        catch_unwind(AssertUnwindSafe(|| inst.fail(f.name, &msg))).unwrap_or(Status::Error)
    })
}

/// Frees the instance behind `c` (`FreeInstance` of either version): a
/// handle that is not a live instance is ignored.
///
/// # Safety
/// As [`get`].
pub unsafe fn free_instance<M: Model>(c: *const c_void, function: &str) {
    guarded((), || {
        // SAFETY: only a live instance handle is released.
        if let Some(inst) = unsafe { release::<Instance<M>>(c) } {
            inst.event(function);
        }
    })
}

/// Runs `f`, turning a panic into `fallback` (for functions without an
/// instance to log to).
pub fn guarded<R>(fallback: R, f: impl FnOnce() -> R) -> R {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or(fallback)
}

/// FMU states behind handles, shared by both FMI versions: the functions
/// take the master's raw pointers; a state handle that is not a live state
/// of this model is refused without being read.
///
/// Safety of every function: non-null pointers point to what the FMI
/// function's argument says (a state handle, a `size_t`, `size` bytes).
#[allow(clippy::missing_safety_doc)]
pub mod state {
    use std::ffi::c_void;
    use std::ptr;

    use super::{array, array_mut, get, register, release};
    use crate::instance::{Instance, Res, Snapshot, Status};
    use crate::model::Model;

    /// `GetFMUstate`: into `*out`, reusing a live state there.
    pub unsafe fn save<M: Model>(i: &mut Instance<M>, out: *mut *mut c_void) -> Res {
        if out.is_null() {
            return Err("FMUstate is a null pointer".into());
        }
        let snapshot = i.snapshot();
        unsafe { put(out, snapshot) };
        Ok(Status::Ok)
    }

    unsafe fn put<M: Model>(out: *mut *mut c_void, snapshot: Snapshot<M>) {
        unsafe {
            match get::<Snapshot<M>>(*out) {
                Some(s) => *s = snapshot,
                None => *out = register(snapshot),
            }
        }
    }

    fn refused() -> String {
        "not an FMU state of this FMU (null, freed, or foreign)".into()
    }

    pub unsafe fn restore<M: Model>(i: &mut Instance<M>, s: *mut c_void) -> Res {
        let snapshot = unsafe { get::<Snapshot<M>>(s) }.ok_or_else(refused)?.clone();
        i.restore(&snapshot)
    }

    pub unsafe fn free<M: Model>(s: *mut *mut c_void) -> Res {
        unsafe {
            if s.is_null() || (*s).is_null() {
                return Ok(Status::Ok);
            }
            release::<Snapshot<M>>(*s).ok_or_else(refused)?;
            *s = ptr::null_mut();
        }
        Ok(Status::Ok)
    }

    pub unsafe fn size<M: Model>(s: *mut c_void, size: *mut usize) -> Res {
        unsafe {
            get::<Snapshot<M>>(s).ok_or_else(refused)?;
            if size.is_null() {
                return Err("size is a null pointer".into());
            }
            *size = get::<Snapshot<M>>(s).ok_or_else(refused)?.bytes();
        }
        Ok(Status::Ok)
    }

    pub unsafe fn serialize<M: Model>(s: *mut c_void, out: *mut u8, size: usize) -> Res {
        let snapshot = unsafe { get::<Snapshot<M>>(s) }.ok_or_else(refused)?;
        let n = snapshot.bytes();
        if size < n {
            return Err(format!("the buffer must hold {n} bytes (got {size})"));
        }
        let buffer = unsafe { array_mut("serializedState", out, n) }?;
        buffer.copy_from_slice(&snapshot.to_bytes());
        Ok(Status::Ok)
    }

    pub unsafe fn deserialize<M: Model>(
        def: &'static M::Definition,
        bytes: *const u8,
        size: usize,
        out: *mut *mut c_void,
    ) -> Res {
        let bytes = unsafe { array("serializedState", bytes, size) }?;
        if out.is_null() {
            return Err("FMUstate is a null pointer".into());
        }
        unsafe { put(out, Snapshot::<M>::from_bytes(def, bytes)?) };
        Ok(Status::Ok)
    }
}

/// The allowed-states table of an FMI version: one [`Function`] constant
/// per function, named as the function, with the modes it may be called in.
#[macro_export]
#[doc(hidden)]
macro_rules! __allowed_states {
    ($($name:ident: $modes:expr;)*) => {
        $(
            #[allow(non_upper_case_globals)]
            #[doc = concat!("`", stringify!($name), "`")]
            pub const $name: $crate::ffi::Function =
                $crate::ffi::Function { name: stringify!($name), allowed: $modes };
        )*
    };
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi2::{self, allowed, sys::*, MODE_NAMES};
    use crate::instance::Mode;
    use crate::rotorbed::Rotorbed;

    #[test]
    fn a_resource_uri_is_its_local_folder() {
        let folder = |uri: &str| resource_folder(uri).map(|p| p.to_string_lossy().into_owned());
        assert_eq!(folder("file:///tmp/fmu%20x/resources/").as_deref(), Some("/tmp/fmu x/resources/"));
        assert_eq!(folder("file:/tmp/r").as_deref(), Some("/tmp/r"));
        assert_eq!(folder("file://localhost/tmp/r").as_deref(), Some("/tmp/r"));
        assert_eq!(folder("file:///C:/Users/a%C3%A9/r/").as_deref(), Some("C:/Users/aé/r/"));
        for bad in ["", "/tmp/r", "http://host/r", "file://host/r", "file:///bad%2", "file:///bad%zz"] {
            assert_eq!(folder(bad), None, "{bad}");
        }
    }

    #[test]
    fn a_panic_inside_a_call_becomes_an_error_and_the_error_mode() {
        let functions = fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        };
        let guid = std::ffi::CString::new(fmi2::guid::<Rotorbed>(&())).unwrap();
        unsafe {
            let c =
                fmi2::fmi2Instantiate::<Rotorbed>(c"t".as_ptr(), 1, guid.as_ptr(), std::ptr::null(), &functions, 0, 0);
            assert!(!c.is_null());
            let s = call::<Rotorbed>(c, &allowed::fmi2Reset, &MODE_NAMES, |_| panic!("boom"));
            assert_eq!(s, Status::Error);
            assert_eq!(get::<Instance<Rotorbed>>(c).unwrap().mode(), Mode::Error);
            assert_eq!(fmi2::fmi2Reset::<Rotorbed>(c), 0);
            assert_eq!(fmi2::fmi2EnterInitializationMode::<Rotorbed>(c), 0);
            fmi2::fmi2FreeInstance::<Rotorbed>(c);
            // Freed: refused without reading through the pointer.
            assert_eq!(fmi2::fmi2Reset::<Rotorbed>(c), 3);
        }
    }

    #[test]
    fn handles_are_typed() {
        let p = register(5u32);
        unsafe {
            assert!(get::<u64>(p).is_none());
            assert_eq!(get::<u32>(p).copied(), Some(5));
            assert!(release::<u64>(p).is_none());
            assert_eq!(release::<u32>(p).map(|b| *b), Some(5));
            assert!(get::<u32>(p).is_none());
        }
    }
}
