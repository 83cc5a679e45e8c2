//! Step cost against particle count on the cost bed (spheres by default):
//!     cargo run --release --example scaling -- [label] [settle steps] [timed steps]
//! Prints µs per particle-step for ~1e3 … 2e5 particles. Run it with RAYON_NUM_THREADS=1 and 2
//! (and two 1-thread copies at once) for the thread speed-up against the machine's own
//! two-process throughput (scripts/scaling.sh does all three).

#[path = "../benches/common/mod.rs"]
mod common;

/// (particles, µs per particle-step, contacts per particle) of one bed.
pub fn run(label: &str, dims: (usize, usize, usize), settle: u64, timed: u64) -> (usize, f64, f64) {
    let mut w = common::bed(label, dims);
    w.step(settle).unwrap();
    let n = w.particles.len() as f64;
    let t = std::time::Instant::now();
    w.step(timed).unwrap();
    let us = t.elapsed().as_secs_f64() / (n * timed as f64) * 1e6;
    (n as usize, us, w.stats.contacts as f64 / n)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let label = args.get(1).map(String::as_str).unwrap_or("sphere");
    let settle: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(2000);
    let timed: u64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(200);
    for dims in [(10, 10, 10), (22, 22, 21), (47, 47, 45), (59, 59, 58)] {
        let (n, us, cpp) = run(label, dims, settle, timed);
        println!(
            "scaling: {label} n={n} us_per_particle_step={us:.4} contacts_per_particle={cpp:.2}"
        );
    }
}
