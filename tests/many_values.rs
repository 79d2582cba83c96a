//! A Get or a Set of several values is the Gets or Sets of each, in order:
//! the model's values, the clock's time among them, and a refused value
//! stopping the call after the values before it were written.

mod common;

use ehsa::fmi::exports::*;
use ehsa::registry::MODELS;

#[test]
fn a_get_of_many_values_reads_what_each_get_alone_reads_and_the_time_is_the_clocks() {
    for entry in MODELS {
        let c = common::initialized(entry);
        let vr = |name| common::vr(entry, name);
        let (v, h) = (vr("v"), 1e-3);
        let names = ["F", "time", "P_elec", "x", "v", "time", "E_mech"];
        let vrs: Vec<u32> = names.iter().map(|&n| vr(n)).collect();
        // SAFETY: c is a live instance from `initialized`, freed once, at the
        // end; each array is a local of as many elements as its count.
        unsafe {
            for k in 0..7 {
                let speed = 0.2 * (k as f64 - 3.0);
                assert_eq!(fmi2SetReal(c, &v, 1, &speed), 0);
                assert_eq!(fmi2DoStep(c, k as f64 * h, h, 0), 0, "{}", entry.identifier);
            }
            let mut together = vec![f64::NAN; vrs.len()];
            assert_eq!(fmi2GetReal(c, vrs.as_ptr(), vrs.len(), together.as_mut_ptr()), 0);
            for (k, (&r, name)) in vrs.iter().zip(names).enumerate() {
                let mut alone = f64::NAN;
                assert_eq!(fmi2GetReal(c, &r, 1, &mut alone), 0);
                assert_eq!(together[k].to_bits(), alone.to_bits(), "{} {name}", entry.identifier);
            }
            assert_eq!(together[1], 7.0 * h, "{}: the time is the end of the last step", entry.identifier);
            assert_eq!(together[4], 0.2 * 3.0, "{}: the last speed set", entry.identifier);
            fmi2FreeInstance(c);
        }
    }
}

#[test]
fn a_set_of_many_values_stops_at_the_first_refused_one_after_writing_those_before() {
    let entry = &MODELS[0];
    let c = common::initialized(entry);
    let (v, r_load, f) = (common::vr(entry, "v"), common::vr(entry, "R_load"), common::vr(entry, "F"));
    // SAFETY: c is a live instance from `initialized`, freed once, at the
    // end; each array is a local of as many elements as its count.
    unsafe {
        let mut before = [0.0; 2];
        assert_eq!(fmi2GetReal(c, [v, r_load].as_ptr(), 2, before.as_mut_ptr()), 0);
        common::take_log();
        // F is an output: refused, after v and before R_load.
        let (vrs, values) = ([v, f, r_load], [0.25, 1.0, before[1] + 7.0]);
        assert_eq!(fmi2SetReal(c, vrs.as_ptr(), 3, values.as_ptr()), 3);
        let log = common::take_log();
        assert!(log.iter().any(|(s, _, m)| *s == 3 && m.contains("'F'")), "{log:?}");
        // The error state still answers gets.
        let mut after = [0.0; 2];
        assert_eq!(fmi2GetReal(c, [v, r_load].as_ptr(), 2, after.as_mut_ptr()), 0);
        assert_eq!(after, [0.25, before[1]], "v written, R_load not");
        fmi2FreeInstance(c);
    }
}
