//! The native examples, run small: each summary is checked against what must hold.
// Each example includes the shared bed module itself, so it is loaded once per example here.
#![allow(clippy::duplicate_mod)]

#[path = "../examples/profile_bed.rs"]
#[allow(dead_code)]
mod profile_example;

/// Spheres need no Newton solve; SQs do, with a bounded iteration count.
#[test]
fn profile_bed_example_summary() {
    let (_, cpp_s, solves_s, _) = profile_example::run("sphere", (6, 6, 4), 12_000, 10);
    assert!(cpp_s > 0.3, "{cpp_s}");
    assert_eq!(solves_s, 0);
    let (_, cpp, solves, its) = profile_example::run("SQ(N4)", (6, 6, 4), 12_000, 10);
    assert!(cpp > 0.3, "{cpp}");
    assert!(solves > 0);
    assert!((0.0..=120.0).contains(&its), "{its} iterations per solve");
}

#[path = "../examples/scaling.rs"]
#[allow(dead_code)]
mod scaling_example;

/// A settled bed laid 3 × 3 side by side is the same packing: nine times the particles, the
/// same contacts per particle up to the seams (where two wall contacts become one pair contact).
#[test]
fn scaling_example_summary() {
    let dims = (6, 6, 4);
    let mut base = scaling_example::common::bed("sphere", dims);
    base.step(12_000).unwrap();
    // Interleaved rounds: every bed gets one window per round, and timing changes no state
    // (a bed stepped in rounds is the bed stepped straight through).
    let mut beds: Vec<_> = [1, 3]
        .into_iter()
        .map(|k| scaling_example::Bed::new("sphere", &base, dims, k, 20, 10, 0))
        .collect();
    let mut straight = scaling_example::Bed::new("sphere", &base, dims, 3, 20, 10, 0);
    scaling_example::interleaved(&mut beds, 3);
    straight.w.step(3 * straight.timed).unwrap();
    let (one, nine) = (beds[0].size(), beds[1].size());
    assert_eq!(one.n, 144);
    assert_eq!(nine.n, 9 * 144);
    let r = nine.contacts_per_particle / one.contacts_per_particle;
    assert!(
        one.contacts_per_particle > 0.3 && (0.75..1.25).contains(&r),
        "{r}"
    );
    for b in &beds {
        assert_eq!(b.windows.len(), 3);
        assert!(b.size().us.is_finite() && b.size().us > 0.0);
    }
    assert_eq!(beds[1].w.particles.pos, straight.w.particles.pos);
}

#[path = "../examples/insertion_speed.rs"]
#[allow(dead_code)]
mod insertion_example;

/// Random insertion places every particle without overlap: no contact right after it.
#[test]
fn insertion_example_summary() {
    for (name, n, contacts, _) in insertion_example::run(500) {
        assert_eq!(n, 500, "{name}");
        assert_eq!(contacts, 0, "{name}");
    }
}
