//! Tests only (`tests/`): the EHSA library and its archives as other
//! people's Rust FMI code sees them. `rust_importer` runs every archive in
//! dist/ through the `fmi` crate's importers, bit for bit the library run
//! in-process; `schema_readback` reads every generated FMI 2.0 model
//! description back with fmi-schema's parser; `abi_types` holds the
//! library's C types and exported signatures to fmi-sys's bindgen output of
//! the official headers.
