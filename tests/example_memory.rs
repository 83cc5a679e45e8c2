//! The memory example, alone in its test binary: its counting allocator sees every allocation of
//! the process, so no other test may run beside it.

#[path = "../examples/memory.rs"]
#[allow(dead_code)]
mod memory_example;

/// Heap per SQ particle, contact history included, is within the cost study's 1 KiB budget and
/// the tracked method's point move (8 bytes a warm start, kept in the read and the written
/// history with their room: 1024 + 32 bytes), and above what the particle arrays alone must
/// take (position, quaternion, velocity, angular velocity, force, torque, mass, inertia:
/// 7 × 24 + 32 bytes).
#[test]
fn memory_example_summary() {
    let (_, n, cpp, live, peak) = memory_example::run("SQ(N4)", (8, 8, 4), 15_000);
    assert_eq!(n, 256);
    assert!(
        cpp > 0.3,
        "the bed must be in contact: {cpp} contacts per particle"
    );
    assert!(
        live >= 200.0,
        "{live} bytes per particle is below the arrays' own size"
    );
    assert!(
        live <= 1056.0,
        "{live} bytes per particle, {cpp} contacts per particle"
    );
    assert!(peak >= live);
}
