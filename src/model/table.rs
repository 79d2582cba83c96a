//! A variable table row: the model-description metadata plus how to read and
//! write the value on the model struct. Declared once per variable.

use std::marker::PhantomData;

use model_description::Variable;

/// Reads a Real of a struct `M`.
pub type Getter<M> = fn(&M) -> f64;
/// Writes a Real of a struct `M`.
pub type Setter<M> = fn(&mut M, f64);

/// Where a plain `f64` field sits in a struct `M`, so that a host's
/// per-step get or set is a load or a store rather than a call.
pub struct Field<M> {
    offset: usize,
    _of: PhantomData<fn(&M)>,
}

impl<M> Clone for Field<M> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<M> Copy for Field<M> {}

impl<M> Field<M> {
    /// # Safety
    /// `offset` is `offset_of!(M, path)` of a field of type `f64`
    /// ([`field!`] and [`output!`] make it so).
    pub const unsafe fn at(offset: usize) -> Self {
        Field { offset, _of: PhantomData }
    }

    /// The same field seen from a struct that holds an `M` at `at`.
    ///
    /// # Safety
    /// `at` is `offset_of!(Outer, path)` of a field of type `M`.
    pub const unsafe fn within<Outer>(self, at: usize) -> Field<Outer> {
        Field { offset: at + self.offset, _of: PhantomData }
    }

    #[inline(always)]
    pub fn read(self, m: &M) -> f64 {
        // SAFETY: an f64 field of `M` at this offset (see `at`), inside `*m`.
        unsafe { *(m as *const M as *const u8).add(self.offset).cast::<f64>() }
    }

    #[inline(always)]
    pub fn write(self, m: &mut M, x: f64) {
        // SAFETY: as in `read`; `m` is borrowed uniquely.
        unsafe { *(m as *mut M as *mut u8).add(self.offset).cast::<f64>() = x }
    }
}

/// The accessors of a Real: getter, setter if settable, and the field if
/// the variable is a plain field (then the functions read and write it too).
pub type RealAccessors<M> = (Getter<M>, Option<Setter<M>>, Option<Field<M>>);

/// Accessors of one variable on a model struct `M`.
pub enum Access<M: 'static> {
    Real { get: Getter<M>, set: Option<Setter<M>>, field: Option<Field<M>> },
    Boolean { get: fn(&M) -> bool, set: Option<fn(&mut M, bool)> },
    /// Read-only: no Integer variable is settable yet.
    Integer { get: fn(&M) -> i32 },
    /// Read-only: no String variable is settable yet.
    String { get: fn(&M) -> &'static str },
}

impl<M> Access<M> {
    /// Getter, setter and field of a Real.
    pub fn real(&self) -> Option<RealAccessors<M>> {
        match *self {
            Access::Real { get, set, field } => Some((get, set, field)),
            _ => None,
        }
    }
}

pub struct Var<M: 'static> {
    pub meta: Variable,
    pub access: Access<M>,
}

impl<M> Var<M> {
    /// A read-only Real.
    pub const fn real(meta: Variable, get: fn(&M) -> f64) -> Self {
        Var { meta, access: Access::Real { get, set: None, field: None } }
    }

    /// A settable Real (parameter or input).
    pub const fn real_mut(meta: Variable, get: fn(&M) -> f64, set: fn(&mut M, f64)) -> Self {
        Var { meta, access: Access::Real { get, set: Some(set), field: None } }
    }

    /// A Real that is the plain field `field` (the macros below).
    pub const fn real_field(meta: Variable, get: fn(&M) -> f64, set: Option<fn(&mut M, f64)>, field: Field<M>) -> Self {
        Var { meta, access: Access::Real { get, set, field: Some(field) } }
    }

    /// A read-only Boolean.
    pub const fn boolean(meta: Variable, get: fn(&M) -> bool) -> Self {
        Var { meta, access: Access::Boolean { get, set: None } }
    }

    /// A read-only Integer.
    pub const fn integer(meta: Variable, get: fn(&M) -> i32) -> Self {
        Var { meta, access: Access::Integer { get } }
    }

    /// A read-only String.
    pub const fn string(meta: Variable, get: fn(&M) -> &'static str) -> Self {
        Var { meta, access: Access::String { get } }
    }

    /// A settable Boolean (parameter).
    pub const fn boolean_mut(meta: Variable, get: fn(&M) -> bool, set: fn(&mut M, bool)) -> Self {
        Var { meta, access: Access::Boolean { get, set: Some(set) } }
    }
}

/// A settable Real field: `field!(Model, name, Variable::real(...).parameter(...))`.
#[macro_export]
macro_rules! field {
    ($M:ty, $($f:ident).+, $meta:expr) => {
        $crate::model::Var::real_field($meta, |m: &$M| m.$($f).+, Some(|m: &mut $M, x| m.$($f).+ = x), $crate::field_at!($M, $($f).+))
    };
}

/// A read-only Real field: `output!(Model, name, Variable::real(...).output())`.
#[macro_export]
macro_rules! output {
    ($M:ty, $($f:ident).+, $meta:expr) => {
        $crate::model::Var::real_field($meta, |m: &$M| m.$($f).+, None, $crate::field_at!($M, $($f).+))
    };
}

/// The [`Field`] of `$M.$f`; does not compile unless that field is an `f64`.
#[doc(hidden)]
#[macro_export]
macro_rules! field_at {
    ($M:ty, $($f:ident).+) => {{
        let _is_f64: fn(&$M) -> f64 = |m: &$M| m.$($f).+;
        // SAFETY: the line above compiles only if the field is an f64, and
        // `offset_of!` reaches it without a deref.
        unsafe { $crate::model::Field::<$M>::at(::core::mem::offset_of!($M, $($f).+)) }
    }};
}
