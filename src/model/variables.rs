//! The one declaration of a struct's variables: `#[derive(Variables)]`
//! (crate `ehsa-derive`) on the struct, one `#[var(..)]` row per variable on
//! its field, `#[flatten]` for a component that declares its own rows. The
//! derive writes this trait: the rows, and get/set as a `match` on the
//! index. Indices count from 0 within the struct; the adapter places the
//! model's rows after the common ones.

use model_description::Variable;

pub trait Variables {
    /// What the rows of a reusable component depend on: its defaults and
    /// their sources, which differ between the models that embed it
    /// (`()` for a model).
    type Spec;
    /// Number of rows, flattened components included.
    const COUNT: u32;
    /// Append the rows in index order.
    fn rows(spec: &Self::Spec, out: &mut Vec<Variable>);
    /// The Real at `index`, `None` if that row is not a Real (or absent).
    fn get_real(&self, index: u32) -> Option<f64>;
    /// Write the Real at `index`; false if that row is not a Real. No
    /// checks: which values may be written, and when, is the caller's rule.
    fn set_real(&mut self, index: u32, x: f64) -> bool;
    fn get_boolean(&self, index: u32) -> Option<bool>;
    fn set_boolean(&mut self, index: u32, b: bool) -> bool;
}
