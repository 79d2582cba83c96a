//! FMU state for every model: bit-identical replay after fmi2SetFMUstate and
//! after a serialize → deserialize round trip into another instance, and
//! refusal (fmi2Error + message, no out-of-bounds read) of every corrupted
//! buffer: wrong magic, version, model, size, checksum, payload. Each model
//! is driven through its own first input (`common::Io`: an absorber's v,
//! the quarter car's F_absorber, its road generated inside).

mod common;

use common::{euler_run, Host, Io};
use ehsa::fmi::exports::*;
use ehsa::fmi::snapshot::{checksum, Clock, Snapshot, FORMAT_VERSION};
use ehsa::fmi::state::{Interface, State, Version};
use ehsa::fmi::types::*;
use ehsa::registry::{self, Model, ModelEntry};

const H: f64 = 1e-3;

fn outputs(entry: &ModelEntry) -> Vec<u32> {
    (entry.variables)()
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == model_description::Causality::Output && matches!(v.kind, model_description::Kind::Real { .. }))
        .map(|(i, _)| model_description::value_reference(i))
        .collect()
}

/// `n` steps of the reference drive; every Real output's bits after each.
fn run(host: &mut Host, entry: &ModelEntry, n: usize) -> Vec<u64> {
    let (io, outs) = (Io::of(entry), outputs(entry));
    let mut bits = Vec::new();
    for _ in 0..n {
        assert_eq!(host.set(io.drive, io.drive_at(host.time)), 0);
        assert_eq!(host.step(H), 0);
        bits.extend(host.get(&outs).iter().map(|x| x.to_bits()));
    }
    bits
}

#[test]
fn restoring_a_state_replays_bit_identically() {
    for entry in registry::all() {
        let mut host = Host::started(entry, "replay");
        run(&mut host, entry, 300);
        let (state, t0) = (host.get_state(), host.time);
        let first = run(&mut host, entry, 200);
        for _ in 0..2 {
            // SAFETY: host.c is the Host's live instance; state is a live
            // state from its fmi2GetFMUstate, freed only after the loop.
            assert_eq!(unsafe { fmi2SetFMUstate(host.c, state) }, 0);
            host.time = t0;
            assert_eq!(run(&mut host, entry, 200), first, "{}: replay differs", entry.identifier);
        }
        host.free_state(state);
    }
}

#[test]
fn a_serialized_state_replays_bit_identically_in_a_fresh_instance() {
    for entry in registry::all() {
        let mut a = Host::started(entry, "a");
        run(&mut a, entry, 300);
        let state = a.get_state();
        let bytes = a.serialize(state);
        a.free_state(state);
        let t0 = a.time;
        let expected = run(&mut a, entry, 200);

        let mut b = Host::new(entry, "b"); // not even initialised: the state carries everything
        let s = deserialized(&b, &bytes).expect("a state this library serialized");
        // SAFETY: b.c is live; s is the live state just deserialized.
        assert_eq!(unsafe { fmi2SetFMUstate(b.c, s) }, 0);
        b.time = t0;
        assert_eq!(run(&mut b, entry, 200), expected, "{}", entry.identifier);
        let mut last = 0.0;
        // SAFETY: b.c is live; &mut last is a local the FMU writes one Real to.
        assert_eq!(unsafe { fmi2GetRealStatus(b.c, fmi2LastSuccessfulTime, &mut last) }, 0);
        assert_eq!(last, b.time);
        b.free_state(s);
    }
}

/// Model Exchange: a state taken in continuous-time mode carries the
/// continuous states, the time and the discrete states (the diode's side,
/// the limit flags), so restoring it, in the instance or serialized into a
/// fresh one, replays an integration bit for bit; an instance of the other
/// interface refuses it.
#[test]
fn a_model_exchange_state_replays_bit_identically_and_keeps_to_its_interface() {
    const H_ME: f64 = 1e-6;
    for entry in registry::all() {
        let mut a = Host::started_as(entry, "a", Interface::ModelExchange);
        a.settle_events();
        euler_run(&mut a, entry, 300, H_ME);
        let (state, t0) = (a.get_state(), a.time);
        let bytes = a.serialize(state);
        let expected = euler_run(&mut a, entry, 200, H_ME);
        // SAFETY: a.c is the Host's live instance; state is its live state.
        assert_eq!(unsafe { fmi2SetFMUstate(a.c, state) }, 0);
        a.time = t0;
        assert_eq!(euler_run(&mut a, entry, 200, H_ME), expected, "{}: replay differs", entry.identifier);
        a.free_state(state);

        let mut b = Host::new_as(entry, "b", Interface::ModelExchange);
        let s = deserialized(&b, &bytes).expect("an instance of the same interface takes the state");
        // SAFETY: b.c is the Host's live instance; s is the live state just deserialized.
        assert_eq!(unsafe { fmi2SetFMUstate(b.c, s) }, 0);
        b.time = t0;
        assert_eq!(euler_run(&mut b, entry, 200, H_ME), expected, "{}: the serialized state differs", entry.identifier);
        b.free_state(s);

        let cs = Host::new(entry, "cs");
        assert!(deserialized(&cs, &bytes).is_none(), "{}: a Co-Simulation instance took a Model Exchange state", entry.identifier);
        assert!(cs.messages().iter().any(|(s, m)| *s == 3 && m.contains("Model Exchange")), "{:?}", cs.messages());
    }
}

/// `bytes` deserialized by `host` into a new FMU state, if it takes them.
fn deserialized(host: &Host, bytes: &[u8]) -> Option<fmi2FMUstate> {
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: host.c is the Host's live instance; bytes holds bytes.len()
    // bytes; &mut s is a local slot holding NULL, so the FMU allocates into it.
    let status = unsafe { fmi2DeSerializeFMUstate(host.c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), &mut s) };
    (status == 0).then_some(s)
}

#[test]
fn get_fmu_state_reuses_the_state_it_is_handed() {
    for entry in registry::all() {
        let mut host = Host::started(entry, "reuse");
        let state = host.get_state();
        run(&mut host, entry, 10);
        let mut again = state;
        // SAFETY: host.c is the Host's live instance; &mut again is a local
        // slot holding the live state from get_state, which the FMU overwrites.
        assert_eq!(unsafe { fmi2GetFMUstate(host.c, &mut again) }, 0);
        assert_eq!(again, state, "the handed state must be overwritten, not leaked");
        let t0 = host.time;
        let expected = run(&mut host, entry, 20);
        // SAFETY: host.c is live; state is still a live state (overwritten in
        // place above, not freed).
        assert_eq!(unsafe { fmi2SetFMUstate(host.c, state) }, 0);
        host.time = t0;
        assert_eq!(run(&mut host, entry, 20), expected);
        let mut s = state;
        // SAFETY: host.c is live; &mut s is a local slot holding the live
        // state, freed here once (the FMU sets the slot to NULL).
        assert_eq!(unsafe { fmi2FreeFMUstate(host.c, &mut s) }, 0);
        assert!(s.is_null(), "fmi2FreeFMUstate sets the pointer to NULL");
        // SAFETY: host.c is live; &mut s is a local slot, now holding NULL,
        // which the FMU must treat as nothing to free.
        assert_eq!(unsafe { fmi2FreeFMUstate(host.c, &mut s) }, 0, "freeing NULL is a no-op");
    }
}

/// Try `bytes`; it must be refused with fmi2Error and a message containing `why`.
fn assert_refused(entry: &ModelEntry, bytes: &[u8], why: &str) {
    let host = Host::started(entry, "refuse");
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: host.c is the Host's live instance; bytes is a slice of
    // bytes.len() bytes (corrupted in content only, so the FMU must refuse it
    // without reading past its end); &mut s is a local slot holding NULL.
    let status = unsafe { fmi2DeSerializeFMUstate(host.c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), &mut s) };
    assert_eq!(status, 3, "{}: a corrupted buffer ({why}) was accepted", entry.identifier);
    assert!(s.is_null(), "no state may be handed out for a refused buffer");
    let messages = host.messages();
    assert!(messages.iter().any(|(st, m)| *st == 3 && m.contains(why)), "{why}: {messages:?}");
}

struct Layout {
    guid: std::ops::Range<usize>,
    crc: usize,
    payload: usize,
}

fn layout(bytes: &[u8]) -> Layout {
    let n = u32::from_le_bytes(bytes[16..20].try_into().unwrap()) as usize;
    Layout { guid: 20..20 + n, crc: 28 + n, payload: 32 + n }
}

/// Recompute the CRC so that only the field under test is wrong.
fn reseal(mut bytes: Vec<u8>) -> Vec<u8> {
    let l = layout(&bytes);
    let crc = checksum(&bytes[..l.crc], &bytes[l.payload..]);
    bytes[l.crc..l.payload].copy_from_slice(&crc.to_le_bytes());
    bytes
}

fn valid(entry: &ModelEntry) -> Vec<u8> {
    let mut host = Host::started(entry, "src");
    run(&mut host, entry, 50);
    let s = host.get_state();
    let bytes = host.serialize(s);
    host.free_state(s);
    bytes
}

#[test]
fn corrupted_buffers_are_refused() {
    for entry in registry::all() {
        let good = valid(entry);
        let l = layout(&good);

        let mut b = good.clone();
        b[0] ^= 0x20;
        assert_refused(entry, &b, "wrong magic");

        let mut b = good.clone();
        b[8..12].copy_from_slice(&(FORMAT_VERSION + 1).to_le_bytes());
        assert_refused(entry, &reseal(b), "format version");

        let mut b = good.clone();
        b[12..16].copy_from_slice(&3u32.to_le_bytes());
        assert_refused(entry, &reseal(b), "taken through FMI 3; this instance is FMI 2.0");

        let mut b = good.clone();
        b[l.guid.start + 1] = if b[l.guid.start + 1] == b'0' { b'1' } else { b'0' };
        assert_refused(entry, &reseal(b), "belongs to the model with GUID");

        let mut b = good.clone();
        b.push(0);
        assert_refused(entry, &b, "header announces");

        let mut b = good.clone();
        b[l.crc] ^= 1;
        assert_refused(entry, &b, "checksum mismatch");

        // Payload that passes the checksum but is not a state.
        let mut b = good.clone();
        b.truncate(l.payload + 3);
        let n = (b.len() - l.payload) as u64;
        b[l.crc - 8..l.crc].copy_from_slice(&n.to_le_bytes());
        assert_refused(entry, &reseal(b), "does not decode");
    }
}

/// A Co-Simulation state as `fmi2GetFMUstate` would hold it, serialized:
/// `model` and the instance fields as given.
fn written(entry: &'static ModelEntry, version: Version, state: State, clock: Clock, model: Model) -> Vec<u8> {
    Snapshot::new(entry, version, Interface::CoSimulation, state, clock, model).serialize()
}

/// States written field by field under a valid checksum: each clock field
/// non-finite in turn, a mode the interface has not (Model Exchange's event
/// mode in a Co-Simulation state), a mode no state is taken in (fatal), a
/// state of the FMI 3.0 interface. Each is refused; the same state with its
/// fields in range is taken.
#[test]
fn a_state_whose_clock_mode_or_version_is_not_the_instance_s_is_refused() {
    let ok = Clock::default();
    let clocks = [
        Clock { start_time: f64::NAN, ..ok },
        Clock { time: f64::INFINITY, ..ok },
        Clock { last_successful_time: f64::NEG_INFINITY, ..ok },
        Clock { stop_time: Some(f64::NAN), ..ok },
        Clock { rtol: Some(f64::INFINITY), ..ok },
    ];
    for entry in registry::all() {
        let host = Host::started(entry, "written");
        let good = written(entry, Version::Fmi2, State::StepComplete, ok, (entry.create)());
        assert_eq!(good[12..16], 2u32.to_le_bytes(), "{}: the header's FMI version", entry.identifier);
        let s =
            deserialized(&host, &good).unwrap_or_else(|| panic!("{}: an in-range state refused: {:?}", entry.identifier, host.messages()));
        host.free_state(s);
        for clock in clocks {
            assert_refused(
                entry,
                &written(entry, Version::Fmi2, State::StepComplete, clock, (entry.create)()),
                "instance state out of range",
            );
        }
        for state in [State::EventMode, State::Fatal] {
            assert_refused(entry, &written(entry, Version::Fmi2, state, ok, (entry.create)()), "instance state out of range");
        }
        let fmi3 = written(entry, Version::Fmi3, State::StepComplete, ok, (entry.create)());
        assert_refused(entry, &fmi3, "taken through FMI 3; this instance is FMI 2.0");
    }
}

/// A state whose model holds a non-finite output under a valid checksum
/// (every copy of one output's bits in the payload set to NaN) is refused
/// and names the variable: no set could have put it there.
#[test]
fn a_state_holding_a_non_finite_output_is_refused() {
    for entry in registry::all() {
        let mut host = Host::started(entry, "src");
        run(&mut host, entry, 50);
        let outs = outputs(entry);
        let values = host.get(&outs);
        let s = host.get_state();
        let good = host.serialize(s);
        host.free_state(s);
        let l = layout(&good);
        let in_payload = |x: f64| good[l.payload..].windows(8).any(|w| w == x.to_le_bytes());
        let (vr, x) = outs
            .iter()
            .zip(values)
            .find(|&(_, x)| x != 0.0 && in_payload(x))
            .unwrap_or_else(|| panic!("{}: no output's bits in the payload", entry.identifier));
        let mut b = good.clone();
        let mut i = l.payload;
        while i + 8 <= b.len() {
            if b[i..i + 8] == x.to_le_bytes() {
                b[i..i + 8].copy_from_slice(&f64::NAN.to_le_bytes());
                i += 8;
            } else {
                i += 1;
            }
        }
        let name = common::name_of(entry, *vr);
        assert_refused(entry, &reseal(b), &format!("variable '{name}' would be NaN"));
    }
}

/// A state whose parameter or input lies just outside its declared range
/// under a valid checksum, in the instantiated state (where no
/// initialisation would catch it): refused, naming the variable; at the bound
/// itself it is taken, as a set would take it.
#[test]
fn a_state_with_a_value_outside_its_declared_range_is_refused() {
    use model_description::{value_reference, Causality, Kind};
    for entry in registry::all() {
        let host = Host::new(entry, "range");
        let with = |vr, x| {
            let mut model = (entry.create)();
            assert!(model.set_real(vr, x), "{}: vr {vr} takes no Real", entry.identifier);
            written(entry, Version::Fmi2, State::Instantiated, Clock::default(), model)
        };
        let writable = |v: &&model_description::Variable| {
            matches!(v.causality, Causality::Parameter | Causality::Input) && matches!(v.kind, Kind::Real { .. })
        };
        let mut bounds = 0;
        for (i, v) in (entry.variables)().iter().enumerate().filter(|(_, v)| writable(v)) {
            let (min, max) = v.bounds();
            for (bound, beyond) in [(min, min.next_down()), (max, max.next_up())].into_iter().filter(|(b, _)| b.is_finite()) {
                let s = deserialized(&host, &with(value_reference(i), bound));
                let s = s.unwrap_or_else(|| panic!("{}: {} = {bound} refused: {:?}", entry.identifier, v.name, host.messages()));
                host.free_state(s);
                assert_refused(
                    entry,
                    &with(value_reference(i), beyond),
                    &format!("variable '{}' would be Some({beyond:?}), outside", v.name),
                );
                bounds += 1;
            }
        }
        assert!(bounds > 0, "{}: no declared bound to cross", entry.identifier);
    }
}

#[test]
fn every_truncation_and_every_flipped_payload_byte_is_refused() {
    for entry in registry::all() {
        let good = valid(entry);
        let l = layout(&good);
        for n in 0..good.len() {
            let why = if n < l.payload { "truncated" } else { "header announces" };
            assert_refused(entry, &good[..n], why);
        }
        for i in l.payload..good.len() {
            let mut b = good.clone();
            b[i] ^= 0x01;
            assert_refused(entry, &b, "checksum mismatch");
        }
    }
}

/// Each entry with the next (absorbers and systems alike); the library has
/// six models, so a shorter registry is a failure, not a reason to skip.
fn neighbours() -> Vec<(&'static ModelEntry, &'static ModelEntry)> {
    let entries: Vec<&ModelEntry> = registry::all().collect();
    assert!(entries.len() >= 2, "{} model(s) registered: these tests need two", entries.len());
    entries.windows(2).map(|w| (w[0], w[1])).collect()
}

#[test]
fn a_state_of_another_model_is_refused_by_set_fmu_state() {
    for (a, b) in neighbours() {
        let (ha, hb) = (Host::started(a, "a"), Host::started(b, "b"));
        let s = ha.get_state();
        // SAFETY: hb.c is a live instance; s is a live state of this library
        // (from ha, of model a), which hb must refuse by its entry, not misuse.
        assert_eq!(unsafe { fmi2SetFMUstate(hb.c, s) }, 3);
        assert!(hb.messages().iter().any(|(_, m)| m.contains("is of model")), "{} in {}", a.identifier, b.identifier);
        ha.free_state(s);
        let bytes = valid(a);
        assert_refused(b, &bytes, "belongs to the model with GUID");
    }
}

#[test]
fn a_state_whose_model_is_not_of_its_entry_is_refused() {
    // An instance's variable table is its entry's: its model must stay of
    // that type, so SetFMUstate refuses a state whose model is another's.
    for (a, b) in neighbours() {
        let host = Host::started(a, "a");
        let forged = Snapshot::new(a, Version::Fmi2, Interface::CoSimulation, State::StepComplete, Clock::default(), (b.create)());
        let mut s = Box::into_raw(Box::new(forged)) as fmi2FMUstate;
        // SAFETY: host.c is a live instance; s is a boxed Snapshot, exactly what
        // fmi2GetFMUstate hands out (only its model is of the wrong type, which
        // the FMU must refuse).
        assert_eq!(unsafe { fmi2SetFMUstate(host.c, s) }, 3);
        assert!(host.messages().iter().any(|(_, m)| m.contains("holds a model of another type")), "{:?}", host.messages());
        // SAFETY: as above; &mut s is a local slot holding that box, freed once.
        unsafe { fmi2FreeFMUstate(host.c, &mut s) };
    }
}

#[test]
fn null_arguments_are_refused_not_dereferenced() {
    for entry in registry::all() {
        let host = Host::started(entry, "null");
        // SAFETY: host.c is a live instance; the state slot is NULL on
        // purpose: the FMU must refuse it without dereferencing.
        unsafe {
            assert_eq!(fmi2GetFMUstate(host.c, std::ptr::null_mut()), 3);
        }
        let host = Host::started(entry, "null");
        // SAFETY: host.c is a live instance; the state is NULL on purpose:
        // the FMU must refuse it without dereferencing.
        unsafe {
            assert_eq!(fmi2SetFMUstate(host.c, std::ptr::null_mut()), 3);
        }
        let host = Host::started(entry, "null");
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: host.c is a live instance; &mut s is a local slot; the
        // buffer is NULL on purpose (with size 10): the FMU must refuse it
        // without dereferencing.
        unsafe {
            assert_eq!(fmi2DeSerializeFMUstate(host.c, std::ptr::null(), 10, &mut s), 3);
        }
        let host = Host::started(entry, "null");
        let st = host.get_state();
        let mut n = 0;
        // SAFETY: host.c is a live instance; st is its live state; &mut n is
        // a local; the buffer of the second call is NULL on purpose: the FMU
        // must refuse it without dereferencing.
        unsafe {
            assert_eq!(fmi2SerializedFMUstateSize(host.c, st, &mut n), 0);
            assert_eq!(fmi2SerializeFMUstate(host.c, st, std::ptr::null_mut(), n), 3);
        }
        let host2 = Host::started(entry, "size");
        let mut small = vec![0u8; n - 1];
        // SAFETY: host2.c is a live instance; st is still a live state of
        // this library (not freed; host is alive too); small holds n - 1
        // bytes, the size passed, one too few: the FMU must refuse without
        // writing past it.
        unsafe {
            assert_eq!(fmi2SerializeFMUstate(host2.c, st, small.as_mut_ptr() as *mut fmi2Byte, n - 1), 3);
        }
        host2.free_state(st);
    }
}

/// States a buggy tool or anyone could write: valid checksums over altered
/// payloads (1 to 4 bytes changed, or an 8-byte field set to a NaN, an
/// infinity or a huge number), EHSA_STATE_FUZZ per model (default 1 000;
/// the acceptance run takes 10 000). Each is refused with fmi2Error and a
/// message, or taken; a taken one steps on with a status no worse than
/// fmi2Error, never hands out a non-finite value with fmi2OK, and nothing
/// panics (the guard would log it).
#[test]
fn states_with_valid_checksums_and_altered_contents_are_refused_or_safe() {
    let per_model: usize = std::env::var("EHSA_STATE_FUZZ").map_or(1000, |s| s.parse().expect("EHSA_STATE_FUZZ: a number"));
    let mut rng = 0x2545_f491_4f6c_dd1d_u64;
    let mut next = move || {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        rng
    };
    for entry in registry::all() {
        let good = valid(entry);
        let (l, outs, io) = (layout(&good), outputs(entry), Io::of(entry));
        let (mut taken, mut refused, mut stepped) = (0, 0, 0);
        let mut host = Host::started(entry, "mutant");
        for _ in 0..per_model {
            let mut b = good.clone();
            let span = b.len() - l.payload;
            if next() % 2 == 0 {
                for _ in 0..1 + next() % 4 {
                    let i = l.payload + (next() as usize) % span;
                    b[i] = next() as u8;
                }
            } else if span >= 8 {
                let i = l.payload + (next() as usize) % (span - 7);
                let x = [f64::NAN, f64::INFINITY, -1e300, 1e300, -0.0][(next() % 5) as usize];
                b[i..i + 8].copy_from_slice(&x.to_le_bytes());
            }
            let b = reseal(b);
            let mut s: fmi2FMUstate = std::ptr::null_mut();
            host.log.lock().unwrap().clear();
            // SAFETY: host.c is the Host's live instance; b holds b.len()
            // bytes; &mut s is a local slot holding NULL.
            let status = unsafe { fmi2DeSerializeFMUstate(host.c, b.as_ptr() as *const fmi2Byte, b.len(), &mut s) };
            if status != 0 {
                assert!(status == 3 && s.is_null(), "{}: status {status}", entry.identifier);
                assert!(host.messages().iter().any(|(st, _)| *st == 3), "{}: a refusal without a message", entry.identifier);
                refused += 1;
                // SAFETY: host.c is live; a refusal put it in the error state, from which Reset is allowed.
                assert_eq!(unsafe { fmi2Reset(host.c) }, 0);
                continue;
            }
            taken += 1;
            // SAFETY: host.c is live; s is the live state just deserialized, freed below.
            let set = unsafe { fmi2SetFMUstate(host.c, s) };
            host.free_state(s);
            assert_eq!(set, 0, "{}: a state it deserialized was not set", entry.identifier);
            // The clock the state holds; a state altered into another mode
            // than step complete has none to step from (refused, reset).
            // SAFETY: host.c is live; &mut host.time is a field the FMU writes one Real to.
            let clock = unsafe { fmi2GetRealStatus(host.c, fmi2LastSuccessfulTime, &mut host.time) };
            for _ in 0..if clock == 0 { 5 } else { 0 } {
                let t = host.time;
                host.set(io.drive, io.drive_at(t));
                // SAFETY: host.c is live; a step from wherever the state put the clock.
                let st = unsafe { fmi2DoStep(host.c, t, 1e-3, fmi2True) };
                assert!(st <= 3, "{}: step status {st}", entry.identifier);
                let mut y = vec![0.0; outs.len()];
                // SAFETY: host.c is live; outs and y hold outs.len() elements.
                let got = unsafe { fmi2GetReal(host.c, outs.as_ptr(), outs.len(), y.as_mut_ptr()) };
                assert!(got != 0 || y.iter().all(|v| v.is_finite()), "{}: non-finite output with fmi2OK: {y:?}", entry.identifier);
                if st != 0 {
                    break;
                }
                stepped += 1;
                host.time = t + 1e-3;
            }
            assert!(!host.messages().iter().any(|(_, m)| m.contains("panic")), "{}: {:?}", entry.identifier, host.messages());
            // SAFETY: host.c is live; Reset is allowed in every state the steps leave.
            assert_eq!(unsafe { fmi2Reset(host.c) }, 0);
            host.time = 0.0;
        }
        eprintln!("{}: {taken} altered states taken ({stepped} steps from them with fmi2OK), {refused} refused", entry.identifier);
        assert!(refused > 0 && taken + refused == per_model && stepped > 2 * taken, "{}", entry.identifier);
    }
}

/// A state taken in the error state that a failed initialisation left
/// (a parameter the set takes and the model's checks refuse) is a genuine
/// state: it deserializes into a fresh instance, which a reset then serves.
#[test]
fn a_state_of_a_failed_initialisation_deserializes() {
    let with_l: Vec<_> = registry::all().filter(|e| (e.variables)().iter().any(|v| v.name == "L")).collect();
    assert!(!with_l.is_empty(), "no model with a generator inductance L");
    for entry in with_l {
        let host = Host::new(entry, "failed");
        assert_eq!(host.set(common::vr(entry, "L"), -1e-3), 0, "{}", entry.identifier);
        // SAFETY: host.c is the Host's live instance; these calls take no other pointer.
        let exit = unsafe {
            assert_eq!(fmi2SetupExperiment(host.c, fmi2False, 0.0, 0.0, fmi2False, 0.0), 0);
            assert_eq!(fmi2EnterInitializationMode(host.c), 0);
            fmi2ExitInitializationMode(host.c)
        };
        assert_eq!(exit, 3, "{}: L < 0 initialised", entry.identifier);
        let s = host.get_state();
        let bytes = host.serialize(s);
        host.free_state(s);
        let fresh = Host::started(entry, "fresh");
        let t = deserialized(&fresh, &bytes).unwrap_or_else(|| panic!("{}: {:?}", entry.identifier, fresh.messages()));
        // SAFETY: fresh.c is live; t is the state just deserialized, freed below.
        let set = unsafe { fmi2SetFMUstate(fresh.c, t) };
        fresh.free_state(t);
        assert_eq!(set, 0, "{}: {:?}", entry.identifier, fresh.messages());
        // SAFETY: fresh.c is live and, restored, in the error state, from which Reset is allowed.
        assert_eq!(unsafe { fmi2Reset(fresh.c) }, 0, "{}", entry.identifier);
    }
}

/// A parameter value for [`configured`].
#[derive(Clone, Copy)]
enum Set {
    Real(f64),
    Boolean(bool),
}

/// An instance of `entry` with `values` set before initialisation, initialised at t = 0.
fn configured(entry: &ModelEntry, values: &[(&str, Set)]) -> Host {
    let host = Host::new(entry, "configured");
    for &(name, value) in values {
        let vr = common::vr(entry, name);
        // SAFETY: host.c is the Host's live instance; vr and the value are
        // one local each, matching nvr = 1.
        let status = unsafe {
            match value {
                Set::Real(x) => fmi2SetReal(host.c, &vr, 1, &x),
                Set::Boolean(b) => fmi2SetBoolean(host.c, &vr, 1, &(b as fmi2Boolean)),
            }
        };
        assert_eq!(status, 0, "{}.{name}: {:?}", entry.identifier, host.messages());
    }
    // SAFETY: host.c is live; these calls take no other pointer.
    unsafe {
        assert_eq!(fmi2SetupExperiment(host.c, 0, 0.0, 0.0, 0, 0.0), 0);
        assert_eq!(fmi2EnterInitializationMode(host.c), 0);
        assert_eq!(fmi2ExitInitializationMode(host.c), 0, "{}: {:?}", entry.identifier, host.messages());
    }
    host
}

/// The settings whose state a default run would not exercise: the quarter
/// car's absorber inertia and its road input, the diode circuit, each
/// published design of a model.
fn non_default_settings() -> Vec<(&'static ModelEntry, Vec<(&'static str, Set)>)> {
    let mut cases = Vec::new();
    let car = registry::by_identifier("QuarterCar").expect("registered");
    cases.push((car, vec![("m_absorber", Set::Real(119.0)), ("F_static", Set::Real(-300.0)), ("c_p", Set::Real(800.0))]));
    cases.push((car, vec![("road_input", Set::Boolean(true)), ("m_absorber", Set::Real(53.0)), ("z_road", Set::Real(0.01))]));
    for entry in registry::all().filter(|e| (e.variables)().iter().any(|v| v.name == "R_load_compression")) {
        cases.push((entry, vec![("R_load_compression", Set::Real(10.0))]));
    }
    for entry in registry::all() {
        for design in entry.designs {
            let values = design
                .values()
                .map(|(name, v)| match v {
                    model_description::Value::Real(x) => (name, Set::Real(x)),
                    model_description::Value::Boolean(b) => (name, Set::Boolean(b)),
                })
                .collect();
            cases.push((entry, values));
        }
    }
    cases
}

/// With non-default parameters too, a restored state replays bit for bit,
/// in the instance and serialized into a fresh one (an instance of default
/// parameters: the state carries its own).
#[test]
fn states_of_non_default_parameters_replay_bit_identically() {
    let cases = non_default_settings();
    assert!(cases.len() >= 8, "{} settings", cases.len());
    for (entry, values) in cases {
        let mut host = configured(entry, &values);
        run(&mut host, entry, 300);
        let (state, t0) = (host.get_state(), host.time);
        let bytes = host.serialize(state);
        let expected = run(&mut host, entry, 200);
        // SAFETY: host.c is live; state is its live state, freed below.
        assert_eq!(unsafe { fmi2SetFMUstate(host.c, state) }, 0);
        host.time = t0;
        assert_eq!(run(&mut host, entry, 200), expected, "{}: replay differs", entry.identifier);
        host.free_state(state);
        let mut fresh = Host::new(entry, "fresh");
        let s = deserialized(&fresh, &bytes).expect("a state this library serialized");
        // SAFETY: fresh.c is live; s is the live state just deserialized.
        assert_eq!(unsafe { fmi2SetFMUstate(fresh.c, s) }, 0);
        fresh.time = t0;
        assert_eq!(run(&mut fresh, entry, 200), expected, "{}: the serialized state differs", entry.identifier);
        fresh.free_state(s);
    }
}
