//! Value-reference dispatch resolved once per instance from the variable
//! tables, so that the per-step `fmi2SetReal`/`fmi2GetReal` of a host is
//! an index, a range test and a load or store of a plain field (a call
//! for the few Reals with derived accessors); the tables stay the one source.

use model_description::{Causality, Initial, Variability, Variable};

use std::mem::offset_of;

use super::table::{Access, Field, Getter, Setter};
use super::{Absorber, Fmu, Io, COMMON, EXTRA};

/// Whether a variable may be set now: before initialisation ends
/// (`running == false`) or between steps (standard §4.2.4, the notes on
/// the state table: exact/approx start values early, then inputs and
/// tunable parameters only).
pub fn settable(meta: &Variable, running: bool) -> bool {
    let now = if running {
        meta.causality == Causality::Input || meta.variability == Variability::Tunable
    } else {
        meta.causality == Causality::Input || matches!(meta.initial, Some(Initial::Exact | Initial::Approx))
    };
    writable(meta) && now
}

/// Settable in some state: parameters and inputs that are not constant.
pub fn writable(meta: &Variable) -> bool {
    matches!(meta.causality, Causality::Parameter | Causality::Input) && meta.variability != Variability::Constant
}

/// Where a Real lives: on the common [`Io`] or on the model struct.
pub enum RealAccess<A: 'static> {
    Io { get: Getter<Io>, set: Option<Setter<Io>> },
    Model { get: Getter<A>, set: Option<Setter<A>> },
}

impl<A> Clone for RealAccess<A> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<A> Copy for RealAccess<A> {}

impl<A> RealAccess<A> {
    #[inline(always)]
    pub fn read(self, io: &Io, model: &A) -> f64 {
        match self {
            RealAccess::Io { get, .. } => get(io),
            RealAccess::Model { get, .. } => get(model),
        }
    }

    /// Write through the setter; false if the variable has none.
    #[inline(always)]
    pub fn write(self, io: &mut Io, model: &mut A, x: f64) -> bool {
        match self {
            RealAccess::Io { set: Some(set), .. } => set(io, x),
            RealAccess::Model { set: Some(set), .. } => set(model, x),
            _ => return false,
        }
        true
    }
}

/// One value reference, resolved.
pub struct Slot<A: Absorber> {
    pub meta: &'static Variable,
    /// `None` for a variable that is not a Real.
    pub real: Option<RealAccess<A>>,
    /// The value's place in the [`Fmu`] if it is a plain field: then a get
    /// or set is a load or a store instead of a call.
    pub place: Option<Field<Fmu<A>>>,
    /// A set that passes these is valid: settable now (index: `running`)
    /// with a setter, and `min <= x <= max` (false for NaN and ±inf).
    pub settable: [bool; 2],
    pub min: f64,
    pub max: f64,
}

impl<A: Absorber> Clone for Slot<A> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<A: Absorber> Copy for Slot<A> {}

impl<A: Absorber> Slot<A> {
    /// The slot of a variable of a struct `M` that sits at `at` in the [`Fmu`].
    ///
    /// # Safety
    /// `at` is `offset_of!(Fmu<A>, path)` of the field of type `M`.
    unsafe fn of<M>(meta: &'static Variable, access: &Access<M>, at: usize, real: fn(Getter<M>, Option<Setter<M>>) -> RealAccess<A>) -> Self {
        let Some((get, set, field)) = access.real() else { return Self::unread(meta) };
        // Finite bounds, so that the one range test also refuses ±inf.
        let (min, max) = meta.bounds();
        let (min, max) = (min.max(-f64::MAX), max.min(f64::MAX));
        let settable = [false, true].map(|running| set.is_some() && settable(meta, running));
        // SAFETY: an `M` sits at `at` in `Fmu<A>` (this function's contract).
        let place = field.map(|f| unsafe { f.within(at) });
        Slot { meta, real: Some(real(get, set)), place, settable, min, max }
    }

    /// Whether `x` may be set now (`running`: between steps): a settable
    /// Real and `min <= x <= max`.
    #[inline(always)]
    pub fn admits(&self, x: f64, running: bool) -> bool {
        self.settable[running as usize] && self.min <= x && x <= self.max
    }

    /// A variable that is not a Real.
    fn unread(meta: &'static Variable) -> Self {
        Slot { meta, real: None, place: None, settable: [false; 2], min: 0.0, max: 0.0 }
    }
}

/// The resolved table of one model type.
#[derive(Clone)]
pub struct Dispatch<A: Absorber> {
    /// Indexed by value reference.
    pub slots: Vec<Slot<A>>,
    /// Getters of the model's outputs and locals: with [`Io`], everything
    /// a step can change, so the check after each step need not walk the
    /// parameters (calculated ones are checked at initialisation).
    pub computed: Vec<Getter<A>>,
}

impl<A: Absorber> Default for Dispatch<A> {
    /// From the tables in value-reference order: common, model, extra.
    fn default() -> Self {
        // SAFETY: the offsets of the `Io` and the `A` in `Fmu<A>`.
        let io = COMMON.iter().map(|v| unsafe { Slot::of(&v.meta, &v.access, offset_of!(Fmu<A>, io), |get, set| RealAccess::Io { get, set }) });
        let own = A::VARIABLES.iter().map(|v| unsafe { Slot::of(&v.meta, &v.access, offset_of!(Fmu<A>, model), |get, set| RealAccess::Model { get, set }) });
        let extra = EXTRA.iter().map(|v| Slot::unread(&v.meta));
        let computed = A::VARIABLES
            .iter()
            .filter(|v| matches!(v.meta.causality, Causality::Output | Causality::Local))
            .filter_map(|v| v.access.real().map(|(get, ..)| get))
            .collect();
        Dispatch { slots: io.chain(own).chain(extra).collect(), computed }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::absorber::rack_pinion::RackPinion;
    use crate::model::{DynModel, Fmu, VarError};

    fn vr(name: &str) -> u32 {
        Fmu::<RackPinion>::variables().iter().position(|v| v.name == name).unwrap() as u32
    }

    #[test]
    fn one_slot_per_variable_in_value_reference_order() {
        let slots = Dispatch::<RackPinion>::default().slots;
        let names: Vec<_> = slots.iter().map(|s| s.meta.name).collect();
        let table: Vec<_> = Fmu::<RackPinion>::variables().iter().map(|v| v.name).collect();
        assert_eq!(names, table);
    }

    /// Each place is its variable's field: a distinct value stored through
    /// every place reads back, each through its own getter.
    fn places_are_the_fields<A: Absorber>() {
        let mut fmu = Fmu::<A>::new();
        let slots = Dispatch::<A>::default().slots;
        let placed: Vec<_> = slots.iter().enumerate().filter_map(|(i, s)| s.place.map(|p| (i, p, s.real.unwrap()))).collect();
        assert!(placed.len() > COMMON.len(), "{}: only {} Reals are plain fields", A::IDENTIFIER, placed.len());
        for (i, place, _) in &placed {
            place.write(&mut fmu, 1000.0 + *i as f64);
        }
        for (i, place, access) in &placed {
            let name = slots[*i].meta.name;
            assert_eq!(access.read(&fmu.io, &fmu.model), 1000.0 + *i as f64, "{}: {name}", A::IDENTIFIER);
            assert_eq!(place.read(&fmu), 1000.0 + *i as f64, "{}: {name}", A::IDENTIFIER);
        }
    }

    #[test]
    fn every_place_is_its_own_field_in_every_model() {
        use crate::absorber::{ball_screw::BallScrew, cable::Cable, hydraulic::Hydraulic, pneumatic::Pneumatic};
        places_are_the_fields::<RackPinion>();
        places_are_the_fields::<BallScrew>();
        places_are_the_fields::<Cable>();
        places_are_the_fields::<Hydraulic>();
        places_are_the_fields::<Pneumatic>();
    }

    #[test]
    fn the_state_rule_of_the_standard() {
        let slots = Dispatch::<RackPinion>::default().slots;
        let slot = |name| slots[vr(name) as usize];
        assert_eq!(slot("v").settable, [true, true], "input: always");
        assert_eq!(slot("R_load_compression").settable, [true, true], "tunable parameter");
        assert_eq!(slot("ke").settable, [true, false], "fixed parameter: only before initialisation ends");
        assert_eq!(slot("F").settable, [false, false], "output");
        assert_eq!(slot("m_eq").settable, [false, false], "calculated parameter");
    }

    #[test]
    fn sets_refuse_non_finite_and_out_of_range_values_even_without_bounds() {
        let mut fmu = Fmu::<RackPinion>::new();
        let r_load = vr("R_load"); // min 0, no max
        assert_eq!(fmu.set_reals(&[r_load], &[12.5], true), Ok(()));
        assert_eq!(fmu.get_real(r_load), Ok(12.5));
        for bad in [f64::INFINITY, f64::NAN, -1.0] {
            assert!(fmu.set_reals(&[r_load], &[bad], true).is_err(), "{bad}");
            assert_eq!(fmu.get_real(r_load), Ok(12.5), "a refused value leaves the old one");
        }
        assert!(matches!(fmu.set_reals(&[vr("ke")], &[0.2], true), Err(VarError::NotSettableNow(_))));
        assert_eq!(fmu.set_reals(&[vr("ke")], &[0.2], false), Ok(()));
        assert!(matches!(fmu.set_reals(&[999], &[0.0], false), Err(VarError::Unknown(999))));
    }
}
