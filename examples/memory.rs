//! Heap memory per particle on the cost bed, contact history included:
//!     cargo run --release --example memory -- [label] [settle steps]
//! A counting global allocator tracks live heap bytes; the world's share is the live bytes after
//! settling minus those before it was built. Prints one summary line per label.

#[path = "../benches/common/mod.rs"]
mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicIsize, Ordering};

struct Counting;
static LIVE: AtomicIsize = AtomicIsize::new(0);
static PEAK: AtomicIsize = AtomicIsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        let now = LIVE.fetch_add(l.size() as isize, Ordering::Relaxed) + l.size() as isize;
        PEAK.fetch_max(now, Ordering::Relaxed);
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        LIVE.fetch_sub(l.size() as isize, Ordering::Relaxed);
        unsafe { System.dealloc(p, l) }
    }
}

#[global_allocator]
static A: Counting = Counting;

/// (label, particles, contacts per particle, live bytes per particle, peak bytes per particle).
pub fn run(
    label: &str,
    dims: (usize, usize, usize),
    settle: u64,
) -> (String, usize, f64, f64, f64) {
    let before = LIVE.load(Ordering::Relaxed);
    PEAK.store(before, Ordering::Relaxed);
    let mut w = common::bed(label, dims);
    w.step(settle).unwrap();
    let n = w.particles.len();
    let live = (LIVE.load(Ordering::Relaxed) - before) as f64 / n as f64;
    let peak = (PEAK.load(Ordering::Relaxed) - before) as f64 / n as f64;
    let cpp = w.contacts.len() as f64 / n as f64;
    drop(w);
    (label.to_string(), n, cpp, live, peak)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let settle: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(30_000);
    let labels: Vec<&str> = match args.get(1) {
        Some(l) => vec![l.as_str()],
        None => vec!["sphere", "SQ(N4)", "SQ(N10)", "MS(27)"],
    };
    for label in labels {
        let (l, n, cpp, live, peak) = run(label, (15, 15, 9), settle);
        println!(
            "memory: {l} n={n} contacts_per_particle={cpp:.2} bytes_per_particle={live:.0} \
             peak_bytes_per_particle={peak:.0}"
        );
    }
}
