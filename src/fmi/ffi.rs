//! What both standards' exports share where C pointers come in: arrays,
//! strings and FMU-state handles, each checked before use, and the six
//! FMU-state calls, which take the same arguments in FMI 2.0 and 3.0.

use std::ffi::{c_char, c_void, CStr};

use super::guard::guarded;
use super::instance::{Failure, FmiResult, Instance};
use super::snapshot::Snapshot;
use super::state::Func;
use super::types::Status;

/// `n` elements at `p`, or a failure naming the argument if `p` is NULL.
///
/// # Safety
/// A non-null `p` points to `n` initialised elements, valid and not
/// written elsewhere for `'a` (the host's side of every FMI call).
#[inline(always)]
pub unsafe fn slice<'a, T>(p: *const T, n: usize, arg: &'static str) -> Result<&'a [T], Failure> {
    if n == 0 {
        Ok(&[])
    } else if p.is_null() {
        Err(null_argument(arg))
    } else {
        // SAFETY: non-null, and `n` elements by this function's contract.
        Ok(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// As [`slice`], for an output array.
///
/// # Safety
/// As [`slice`], and no other reference to the elements exists for `'a`.
#[inline(always)]
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, arg: &'static str) -> Result<&'a mut [T], Failure> {
    if n == 0 {
        Ok(&mut [])
    } else if p.is_null() {
        Err(null_argument(arg))
    } else {
        // SAFETY: non-null, `n` elements, unaliased by this function's contract.
        Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

/// The one element at `p` (an output argument), or a failure naming the
/// argument if `p` is NULL.
///
/// # Safety
/// A non-null `p` points to an initialised element, valid for `'a` and
/// not referenced elsewhere meanwhile.
#[inline(always)]
pub unsafe fn element_mut<'a, T>(p: *mut T, arg: &'static str) -> Result<&'a mut T, Failure> {
    // SAFETY: NULL or one element by this function's contract.
    unsafe { p.as_mut() }.ok_or_else(|| null_argument(arg))
}

#[cold]
#[inline(never)]
fn null_argument(arg: &str) -> Failure {
    Failure::error(format!("argument {arg} is NULL"))
}

/// The C string at `p` as UTF-8, `None` if NULL or not UTF-8.
///
/// # Safety
/// A non-null `p` is a NUL-terminated string valid for `'a`.
pub unsafe fn text<'a>(p: *const c_char) -> Option<&'a str> {
    if p.is_null() {
        None
    } else {
        // SAFETY: non-null and NUL-terminated by this function's contract.
        unsafe { CStr::from_ptr(p) }.to_str().ok()
    }
}

/// The snapshot behind a state pointer, or a failure naming `inst`'s call `func`.
///
/// # Safety
/// As [`Snapshot::from_ptr`] for a non-null `p`.
unsafe fn snapshot<'a>(inst: &Instance, func: Func, p: *mut c_void) -> Result<&'a mut Snapshot, Failure> {
    if p.is_null() {
        return Err(inst.fail(func, "the FMU state is NULL"));
    }
    // SAFETY: non-null, and a state of this library by this function's contract.
    unsafe { Snapshot::from_ptr(p) }.map_err(|e| inst.fail(func, e))
}

/// Store `new` in `*slot`: reuse the state there if any (the standard lets
/// the master hand back a state to overwrite), else allocate one.
///
/// # Safety
/// `slot` is NULL or points to a state pointer that is NULL or one of this
/// library's live states.
unsafe fn put(inst: &Instance, func: Func, slot: *mut *mut c_void, new: Snapshot) -> FmiResult {
    // SAFETY: one element at `slot` by this function's contract.
    let slot = unsafe { element_mut(slot, "FMUstate") }?;
    if slot.is_null() {
        *slot = Box::into_raw(Box::new(new)) as *mut c_void;
    } else {
        // SAFETY: a live state of this library by this function's contract.
        *unsafe { snapshot(inst, func, *slot) }? = new;
    }
    Ok(Status::Ok)
}

/// Free the state in `*slot` (if any) and set it NULL.
///
/// # Safety
/// As [`put`].
unsafe fn free_state(inst: &Instance, func: Func, slot: *mut *mut c_void) -> FmiResult {
    // SAFETY: one element at `slot` by this function's contract.
    let slot = unsafe { element_mut(slot, "FMUstate") }?;
    if !slot.is_null() {
        // SAFETY: a live state of this library by this function's contract;
        // checked to be one before it is freed.
        unsafe {
            snapshot(inst, func, *slot)?;
            drop(Box::from_raw(*slot as *mut Snapshot));
        }
        *slot = std::ptr::null_mut();
    }
    Ok(Status::Ok)
}

/// The serialized form of the state at `state`, into `bytes[..size]`.
///
/// # Safety
/// As [`snapshot`] for `state`; `bytes` is NULL or holds `size` writable bytes.
unsafe fn serialize_into(inst: &Instance, func: Func, state: *mut c_void, bytes: *mut u8, size: usize) -> FmiResult {
    // SAFETY: by this function's contract.
    let data = unsafe { snapshot(inst, func, state) }?.serialize();
    if size != data.len() {
        let size_call = inst.name(Func::SerializedFMUstateSize);
        return Err(inst.fail(func, format!("size is {size} bytes, {size_call} gives {}", data.len())));
    }
    // SAFETY: by this function's contract.
    let out = unsafe { slice_mut(bytes, size, "serializedState") }?;
    out.copy_from_slice(&data);
    Ok(Status::Ok)
}

/// `fmi2GetFMUstate`, `fmi3GetFMUState`.
///
/// # Safety
/// `c` is NULL or a live instance; `slot` as in [`put`].
pub unsafe fn get_fmu_state(c: *mut c_void, slot: *mut *mut c_void) -> u32 {
    // SAFETY: by this function's contract.
    guarded(c, Func::GetFMUstate, |inst| unsafe { put(inst, Func::GetFMUstate, slot, inst.snapshot()) })
}

/// `fmi2SetFMUstate`, `fmi3SetFMUState`.
///
/// # Safety
/// `c` is NULL or a live instance; `state` as in [`snapshot`].
pub unsafe fn set_fmu_state(c: *mut c_void, state: *mut c_void) -> u32 {
    // SAFETY: by this function's contract.
    guarded(c, Func::SetFMUstate, |inst| unsafe { inst.restore(snapshot(inst, Func::SetFMUstate, state)?) })
}

/// `fmi2FreeFMUstate`, `fmi3FreeFMUState`.
///
/// # Safety
/// `c` is NULL or a live instance; `slot` as in [`put`].
pub unsafe fn free_fmu_state(c: *mut c_void, slot: *mut *mut c_void) -> u32 {
    // SAFETY: by this function's contract.
    guarded(c, Func::FreeFMUstate, |inst| unsafe { free_state(inst, Func::FreeFMUstate, slot) })
}

/// `fmi2SerializedFMUstateSize`, `fmi3SerializedFMUStateSize`.
///
/// # Safety
/// `c` is NULL or a live instance; `state` as in [`snapshot`]; `size` NULL or one element.
pub unsafe fn serialized_size(c: *mut c_void, state: *mut c_void, size: *mut usize) -> u32 {
    // SAFETY: by this function's contract.
    guarded(c, Func::SerializedFMUstateSize, |inst| unsafe {
        *element_mut(size, "size")? = snapshot(inst, Func::SerializedFMUstateSize, state)?.serialize().len();
        Ok(Status::Ok)
    })
}

/// `fmi2SerializeFMUstate`, `fmi3SerializeFMUState`.
///
/// # Safety
/// As [`serialize_into`], `c` NULL or a live instance.
pub unsafe fn serialize(c: *mut c_void, state: *mut c_void, bytes: *mut u8, size: usize) -> u32 {
    // SAFETY: by this function's contract.
    guarded(c, Func::SerializeFMUstate, |inst| unsafe { serialize_into(inst, Func::SerializeFMUstate, state, bytes, size) })
}

/// `fmi2DeSerializeFMUstate`, `fmi3DeserializeFMUState`.
///
/// # Safety
/// `c` is NULL or a live instance; `bytes` NULL or `size` bytes; `slot` as in [`put`].
pub unsafe fn deserialize(c: *mut c_void, bytes: *const u8, size: usize, slot: *mut *mut c_void) -> u32 {
    // SAFETY: by this function's contract.
    guarded(c, Func::DeSerializeFMUstate, |inst| unsafe {
        let new = inst.deserialize(slice(bytes, size, "serializedState")?)?;
        put(inst, Func::DeSerializeFMUstate, slot, new)
    })
}
