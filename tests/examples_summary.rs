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

#[test]
fn scaling_example_summary() {
    let (n, us, _) = scaling_example::run("sphere", (5, 4, 3), 100, 10);
    assert_eq!(n, 60);
    assert!(us.is_finite() && us > 0.0);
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
