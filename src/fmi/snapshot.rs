//! FMU state: what an `fmi2FMUstate` points to, and its serialized form.
//!
//! A state is a deep copy of the model adapter plus the instance's clock
//! and state-machine state. Its byte form holds no pointers and no memory
//! layout: a fixed little-endian header, then a postcard payload (serde, so
//! the model structs define it). Header:
//!
//! | bytes | field |
//! |---|---|
//! | 8 | magic `EHSAstat` |
//! | 4 | format version (u32 LE) |
//! | 4 | FMI version of the interface that took it: 2 or 3 (u32 LE) |
//! | 4 | GUID length n (u32 LE) |
//! | n | model GUID (UTF-8) |
//! | 8 | payload length (u64 LE) |
//! | 4 | CRC-32 (IEEE) of every other byte, header and payload |
//! | … | payload: postcard of (interface, state, clock), then of the model adapter |
//!
//! Every field is checked before the payload is decoded; the GUID changes
//! with the model's interface and the crate version, so a state of another
//! model or another build is refused, and so is a state taken through the
//! other FMI version (its instance states are that standard's) or by an
//! instance of the other interface (Co-Simulation, Model Exchange).

use serde::{Deserialize, Serialize};

use model_description::{value_reference, Causality, Kind, Variable};

use super::state::{Func, Interface, State, Version};
use crate::registry::{Model, ModelEntry};

pub const MAGIC: [u8; 8] = *b"EHSAstat";
pub const FORMAT_VERSION: u32 = 5;
/// Marks memory as a live [`Snapshot`] of this library.
const TAG: u64 = 0x4548_5341_5354_4154;

/// The instance's time bookkeeping, part of the FMU state.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Clock {
    pub start_time: f64,
    pub stop_time: Option<f64>,
    /// Time of the current communication point [s].
    pub time: f64,
    pub last_successful_time: f64,
    pub rtol: Option<f64>,
}

impl Clock {
    fn is_finite(&self) -> bool {
        let opt = |x: Option<f64>| x.is_none_or(f64::is_finite);
        [self.start_time, self.time, self.last_successful_time].iter().all(|x| x.is_finite()) && opt(self.stop_time) && opt(self.rtol)
    }
}

/// What an `fmi2FMUstate` points to.
#[repr(C)]
pub struct Snapshot {
    tag: u64,
    pub entry: &'static ModelEntry,
    pub version: Version,
    pub interface: Interface,
    pub state: State,
    pub clock: Clock,
    pub model: Model,
}

impl Snapshot {
    pub fn new(entry: &'static ModelEntry, version: Version, interface: Interface, state: State, clock: Clock, model: Model) -> Self {
        Snapshot { tag: TAG, entry, version, interface, state, clock, model }
    }

    /// The snapshot behind a non-null state pointer.
    ///
    /// # Safety
    /// `p` must come from this library's `fmi2GetFMUstate` or
    /// `fmi2DeSerializeFMUstate` and not have been freed (the standard's
    /// contract); the tag only catches states of other FMUs.
    pub unsafe fn from_ptr<'a>(p: *mut std::ffi::c_void) -> Result<&'a mut Snapshot, String> {
        // SAFETY: a live `Snapshot` this library boxed (this function's contract).
        let s = unsafe { &mut *(p as *mut Snapshot) };
        if s.tag == TAG {
            Ok(s)
        } else {
            Err("the FMU state was not made by this FMU".into())
        }
    }

    pub fn serialize(&self) -> Vec<u8> {
        let mut payload = postcard::to_stdvec(&(self.interface, self.state, self.clock)).expect("serializing to a Vec cannot fail");
        self.model.save(&mut payload);
        let guid = self.entry.guid();
        let mut out = Vec::with_capacity(32 + guid.len() + payload.len());
        out.extend_from_slice(&MAGIC);
        out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        out.extend_from_slice(&fmi_number(self.version).to_le_bytes());
        out.extend_from_slice(&(guid.len() as u32).to_le_bytes());
        out.extend_from_slice(guid.as_bytes());
        out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        let crc = checksum(&out, &payload);
        out.extend_from_slice(&crc.to_le_bytes());
        out.extend_from_slice(&payload);
        out
    }

    /// Decode bytes that [`Snapshot::serialize`] wrote for the model of
    /// `entry` through FMI `version` by an instance of `interface`; `model`
    /// is an instance of that model (it knows the type).
    pub fn deserialize(
        bytes: &[u8],
        entry: &'static ModelEntry,
        version: Version,
        interface: Interface,
        model: &Model,
    ) -> Result<Snapshot, String> {
        let mut r = Reader { bytes, at: 0 };
        if r.take(8)? != MAGIC {
            return Err("not a serialized FMU state of this library (wrong magic)".into());
        }
        let format = r.u32()?;
        if format != FORMAT_VERSION {
            return Err(format!("serialized-state format version {format}; this FMU reads version {FORMAT_VERSION}"));
        }
        let fmi = r.u32()?;
        if fmi != fmi_number(version) {
            return Err(format!("the state was taken through FMI {fmi}; this instance is {}", version.text()));
        }
        let guid_len = r.u32()? as usize;
        let guid = r.take(guid_len)?;
        let own = entry.guid();
        if guid != own.as_bytes() {
            let theirs = String::from_utf8_lossy(guid);
            return Err(format!("the state belongs to the model with GUID {theirs}, not to {} {own}", entry.identifier));
        }
        let payload_len = r.u64()?;
        let header_end = r.at;
        let crc = r.u32()?;
        let rest = bytes.len() - r.at;
        if payload_len != rest as u64 {
            return Err(format!("size {} bytes, but the header announces {} bytes", bytes.len(), r.at as u64 + payload_len));
        }
        let payload = &bytes[r.at..];
        if checksum(&bytes[..header_end], payload) != crc {
            return Err("checksum mismatch: the serialized state is corrupted".into());
        }
        let ((taken_by, state, clock), rest) =
            postcard::take_from_bytes::<(Interface, State, Clock)>(payload).map_err(|e| format!("instance state does not decode: {e}"))?;
        if taken_by != interface {
            return Err(format!("the state is of a {} instance, this one is {}", taken_by.text(), interface.text()));
        }
        if !Func::GetFMUstate.allowed_in(state, version) || !State::of(interface).contains(&state) || !clock.is_finite() {
            return Err("instance state out of range".into());
        }
        let model = model.load(rest)?;
        check_finite(&model)?;
        check_ranges(entry, &model)?;
        if !matches!(state, State::Instantiated | State::InitializationMode | State::Error) {
            // Past initialisation the parameters passed the model's own
            // checks, those between parameters too: so must a state's. The
            // error state is reached by failing them too, and is left by a
            // reset alone.
            model.clone().initialize().map_err(|e| format!("its parameters do not initialise the model: {e}"))?;
        }
        Ok(Snapshot::new(entry, version, interface, state, clock, model))
    }
}

impl Drop for Snapshot {
    fn drop(&mut self) {
        self.tag = 0; // a stale pointer to freed memory no longer looks live
    }
}

/// The version field of the header.
fn fmi_number(version: Version) -> u32 {
    match version {
        Version::Fmi2 => 2,
        Version::Fmi3 => 3,
    }
}

/// CRC-32 of the header (without the CRC field) and the payload.
pub fn checksum(header: &[u8], payload: &[u8]) -> u32 {
    let mut h = crc32fast::Hasher::new();
    h.update(header);
    h.update(payload);
    h.finalize()
}

/// A decoded state must not smuggle in non-finite values.
fn check_finite(model: &Model) -> Result<(), String> {
    match model.first_non_finite() {
        Some((name, x)) => Err(format!("variable '{name}' would be {x}")),
        None => Ok(()),
    }
}

/// A decoded state holds no Real parameter or input outside its declared
/// range: the rule every fmi2SetReal meets.
fn check_ranges(entry: &ModelEntry, model: &Model) -> Result<(), String> {
    let writable = |v: &Variable| matches!(v.causality, Causality::Parameter | Causality::Input) && matches!(v.kind, Kind::Real { .. });
    for (i, v) in (entry.variables)().iter().enumerate().filter(|(_, v)| writable(v)) {
        let (min, max) = v.bounds();
        match model.get_real(value_reference(i)) {
            Some(x) if min <= x && x <= max => {}
            x => return Err(format!("variable '{}' would be {x:?}, outside [{min}, {max}]", v.name)),
        }
    }
    Ok(())
}

/// Bounds-checked little-endian reads.
struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len());
        let end = end.ok_or_else(|| format!("truncated: {} bytes is too short for the header", self.bytes.len()))?;
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }

    fn u32(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(self.take(4)?.try_into().expect("4 bytes")))
    }

    fn u64(&mut self) -> Result<u64, String> {
        Ok(u64::from_le_bytes(self.take(8)?.try_into().expect("8 bytes")))
    }
}

#[cfg(test)]
mod tests {
    use std::mem::MaybeUninit;

    use super::*;

    /// A freed state must not pass for a live one: dropping clears the tag
    /// that [`Snapshot::from_ptr`] checks.
    #[test]
    fn a_dropped_snapshot_no_longer_carries_the_live_tag() {
        let entry = crate::registry::all().next().expect("a registered model");
        let live = Snapshot::new(entry, Version::Fmi2, Interface::CoSimulation, State::Instantiated, Clock::default(), (entry.create)());
        let mut slot = MaybeUninit::new(live);
        let p = slot.as_mut_ptr();
        // SAFETY: p points to the snapshot `slot` holds, initialised above and
        // dropped once, here; MaybeUninit never drops it again and keeps its
        // memory, so the tag (a plain u64) is read through the raw pointer
        // before and after, without a reference to the dropped whole.
        let (before, after) = unsafe {
            let before = (&raw const (*p).tag).read();
            std::ptr::drop_in_place(p);
            (before, (&raw const (*p).tag).read())
        };
        assert_eq!(before, TAG);
        assert_ne!(after, TAG);
    }
}
