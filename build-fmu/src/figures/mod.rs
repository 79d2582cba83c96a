//! Figures of `documentation/index.html`, computed at build time by the
//! model itself through the library's Rust API (the `ehsa` crate the FMU
//! binary is built from), so they cannot drift from what the FMU does.

pub mod absorber;
mod run;
pub mod vehicle;

use ehsa::registry::ModelEntry;

/// The figures of `entry` as HTML, if it has any: an absorber's loops and
/// load sweep, the QuarterCar's road response; another system, none.
pub fn html(entry: &ModelEntry) -> Result<Option<String>, String> {
    match entry.module {
        "quarter_car" => vehicle::html(entry).map(Some),
        _ if crate::docs::is_system(entry) => Ok(None),
        _ => absorber::Figures::compute(entry, &[])?.html().map(Some),
    }
}
