//! Instances run at once in 8 threads give bit for bit the results of the
//! same runs one after another: no global mutable state, no shared caches.

mod common;

use common::{Host, Io};
use ehsa::registry::{self, ModelEntry};

const STEPS: usize = 2000;
const THREADS: usize = 8;

/// Run `STEPS` steps with a per-run amplitude and second input (a load; the
/// quarter car's road height, which its generated road leaves unused),
/// save/restore the state half-way (the state path must be thread-safe
/// too); the bits of the first two outputs (`common::Io`).
fn run(entry: &ModelEntry, k: usize) -> Vec<u64> {
    let mut host = Host::started(entry, &format!("t{k}"));
    let io = Io::of(entry);
    assert_eq!(host.set(io.second, io.second_value(10.0 + 5.0 * k as f64)), 0);
    let scale = 1.0 + 0.1 * k as f64;
    let mut bits = Vec::with_capacity(2 * STEPS);
    for n in 0..STEPS {
        if n == STEPS / 2 {
            let s = host.get_state();
            let bytes = host.serialize(s);
            assert!(!bytes.is_empty());
            // SAFETY: host.c is this thread's live instance; s is its live
            // state from get_state, freed only on the next line.
            assert_eq!(unsafe { ehsa::fmi::exports::fmi2SetFMUstate(host.c, s) }, 0);
            host.free_state(s);
        }
        assert_eq!(host.set(io.drive, scale * io.drive_at(host.time)), 0);
        assert!(host.step(1e-3) <= 1);
        bits.extend(host.get(&io.outputs).iter().map(|x| x.to_bits()));
    }
    bits
}

#[test]
fn eight_threads_times_every_model_match_sequential_runs() {
    let jobs: Vec<(&'static ModelEntry, usize)> = registry::all().flat_map(|e| (0..THREADS).map(move |k| (e, k))).collect();
    let sequential: Vec<Vec<u64>> = jobs.iter().map(|&(e, k)| run(e, k)).collect();
    // Each thread runs every model, all threads at once.
    let parallel: Vec<Vec<(usize, Vec<u64>)>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..THREADS)
            .map(|k| {
                let jobs = &jobs;
                s.spawn(move || jobs.iter().enumerate().filter(|(_, j)| j.1 == k).map(|(i, &(e, k))| (i, run(e, k))).collect::<Vec<_>>())
            })
            .collect();
        handles.into_iter().map(|h| h.join().expect("thread panicked")).collect()
    });
    let mut seen = 0;
    for (i, bits) in parallel.into_iter().flatten() {
        assert_eq!(bits, sequential[i], "{} run {} differs when run in parallel", jobs[i].0.identifier, jobs[i].1);
        seen += 1;
    }
    assert_eq!(seen, jobs.len());
    // Different runs really differ (the comparison is not vacuous).
    assert_ne!(sequential[0], sequential[1]);
}
