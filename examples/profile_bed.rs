//! Steps the cost bed of one shape (for profilers):
//!     cargo run --release --example profile_bed -- SQ(N4) 3000 500

#[path = "../benches/common/mod.rs"]
mod common;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let label = args.get(1).map(String::as_str).unwrap_or("SQ(N4)");
    let settle: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(3000);
    let timed: u64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(500);
    let mut w = common::bed(label, (15, 15, 9));
    w.step(settle).unwrap();
    let t = std::time::Instant::now();
    w.step(timed).unwrap();
    let dt = t.elapsed().as_secs_f64();
    let n = w.particles.len() as f64;
    println!(
        "profile_bed: {label} {:.3} us/particle-step, {:.2} contacts/particle, {} newton solves, {:.2} it/solve",
        dt / (n * timed as f64) * 1e6,
        w.stats.contacts as f64 / n,
        w.stats.newton_solves,
        w.stats.newton_iterations as f64 / w.stats.newton_solves.max(1) as f64
    );
}
