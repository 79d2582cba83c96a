//! The C types of the FMI 3.0 headers (`fmi3PlatformTypes.h`,
//! `fmi3FunctionTypes.h`).
//!
//! Defined here, as the FMI 2.0 ones are in [`super::types`], so that
//! building an FMU needs no libclang; `importers/tests/abi_types.rs` holds every
//! exported `fmi3*` function to its `fmi3…TYPE` in fmi-sys's bindings of
//! the official headers.
#![allow(non_camel_case_types, non_upper_case_globals, non_snake_case)]

use std::os::raw::{c_char, c_void};

pub type fmi3Instance = *mut c_void;
pub type fmi3InstanceEnvironment = *mut c_void;
pub type fmi3FMUState = *mut c_void;
pub type fmi3ValueReference = u32;
pub type fmi3Float32 = f32;
pub type fmi3Float64 = f64;
pub type fmi3Int8 = i8;
pub type fmi3UInt8 = u8;
pub type fmi3Int16 = i16;
pub type fmi3UInt16 = u16;
pub type fmi3Int32 = i32;
pub type fmi3UInt32 = u32;
pub type fmi3Int64 = i64;
pub type fmi3UInt64 = u64;
/// C `bool`. Arrays of it that the host fills are read as bytes (any
/// non-zero byte is true), never as Rust `bool`, which admits 0 and 1 only.
pub type fmi3Boolean = bool;
pub type fmi3Char = c_char;
pub type fmi3String = *const fmi3Char;
pub type fmi3Byte = u8;
pub type fmi3Binary = *const fmi3Byte;
pub type fmi3Clock = bool;
/// C enums (`fmi3Status`, `fmi3DependencyKind`, `fmi3IntervalQualifier`).
pub type fmi3Status = u32;
pub type fmi3DependencyKind = u32;
pub type fmi3IntervalQualifier = u32;

pub type fmi3LogMessageCallback = Option<
    unsafe extern "C" fn(instanceEnvironment: fmi3InstanceEnvironment, status: fmi3Status, category: fmi3String, message: fmi3String),
>;
pub type fmi3IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        instanceEnvironment: fmi3InstanceEnvironment,
        intermediateUpdateTime: fmi3Float64,
        intermediateVariableSetRequested: fmi3Boolean,
        intermediateVariableGetAllowed: fmi3Boolean,
        intermediateStepFinished: fmi3Boolean,
        canReturnEarly: fmi3Boolean,
        earlyReturnRequested: *mut fmi3Boolean,
        earlyReturnTime: *mut fmi3Float64,
    ),
>;
pub type fmi3ClockUpdateCallback = Option<unsafe extern "C" fn(instanceEnvironment: fmi3InstanceEnvironment)>;
pub type fmi3LockPreemptionCallback = Option<unsafe extern "C" fn()>;
pub type fmi3UnlockPreemptionCallback = Option<unsafe extern "C" fn()>;
