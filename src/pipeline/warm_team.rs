//! The pool's other workers kept awake through a run of steps.
//!
//! A step is a dozen parallel loops with serial work between them. A worker of rayon's pool
//! that finds nothing to do spins briefly and then sleeps, and waking it costs tens of µs: each
//! loop paid that at its start, and a loop of a few tens of µs (the integration, the
//! displacement check, the odometers) ran on the calling worker alone. `with_warm_team` runs a
//! closure on a worker while every other worker of the pool spins in `rayon::yield_now`, taking
//! each loop's split-off halves as soon as they are pushed, until the closure returns: the way
//! an OpenMP team waits actively at its barriers. Which worker runs which half never changes a
//! result (every loop is thread-count independent).

use super::task_size::PARTICLES_PER_TASK;
use std::cell::Cell;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

thread_local! {
    /// Whether this worker is running a team's closure or spinning for a team: a helper job
    /// that lands on such a worker returns at once (spinning there would hold the worker's own
    /// work up, and two teams' callers could each end up waiting on the other).
    static BUSY: Cell<bool> = const { Cell::new(false) };
}

/// The particle count from which a run of steps keeps the team awake: the per-particle loops
/// split into two tasks from here on. Below, a loop runs on one worker and the others are woken
/// only for a contact pass large enough to split.
pub(crate) const TEAM_PARTICLES: usize = 2 * PARTICLES_PER_TASK;

/// How long the caller waits for the helpers to start spinning before it starts alone (a
/// sleeping worker wakes well within this; one that does not join just stays out).
const JOIN_WAIT: Duration = Duration::from_millis(2);

/// Idle rounds between two yields of the spinning helper's CPU to the OS scheduler, so that a
/// pool with more threads than cores does not starve the caller.
const SPINS_PER_YIELD: u32 = 64;

/// Sets the stop flag and the caller's `BUSY` back when dropped, also if the closure panics
/// (the helpers must end for the scope to end).
struct Finish<'a> {
    stop: &'a AtomicBool,
    was_busy: bool,
}

impl Drop for Finish<'_> {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Release);
        BUSY.with(|b| b.set(self.was_busy));
    }
}

/// `f` on a worker of the current pool (the calling thread if it is one), with the other
/// workers kept awake (`with_warm_team`) if `team`.
pub(crate) fn on_worker<R: Send>(team: bool, f: impl FnOnce() -> R + Send) -> R {
    if team {
        with_warm_team(f)
    } else if rayon::current_thread_index().is_none() {
        rayon::scope(|_| f())
    } else {
        f()
    }
}

/// `f` on a worker of the current pool (the calling thread if it is one) with every other worker
/// spinning for the pool's work until `f` returns. With one thread, just `f` on the worker.
pub(crate) fn with_warm_team<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    let stop = AtomicBool::new(false);
    let joined = AtomicUsize::new(0);
    rayon::scope(|s| {
        let finish = Finish {
            stop: &stop,
            was_busy: BUSY.with(|b| b.replace(true)),
        };
        let helpers = rayon::current_num_threads().saturating_sub(1);
        let (stop, joined) = (&stop, &joined);
        for _ in 0..helpers {
            s.spawn(move |_| spin(stop, joined));
        }
        let t0 = Instant::now();
        while joined.load(Ordering::Acquire) < helpers && t0.elapsed() < JOIN_WAIT {
            std::hint::spin_loop();
        }
        let out = f();
        drop(finish);
        out
    })
}

/// A helper: run whatever work the pool has, spin when there is none, until `stop`.
fn spin(stop: &AtomicBool, joined: &AtomicUsize) {
    if BUSY.with(|b| b.replace(true)) {
        return;
    }
    joined.fetch_add(1, Ordering::AcqRel);
    let mut idle = 0u32;
    while !stop.load(Ordering::Acquire) {
        if rayon::yield_now() == Some(rayon::Yield::Executed) {
            idle = 0;
        } else {
            idle += 1;
            if idle % SPINS_PER_YIELD == 0 {
                std::thread::yield_now();
            } else {
                std::hint::spin_loop();
            }
        }
    }
    BUSY.with(|b| b.set(false));
}

#[cfg(test)]
mod tests {
    use super::*;
    use rayon::prelude::*;
    use std::sync::mpsc;

    /// Parallel sums of a known closed form, three loops one after the other in one team (as a
    /// step's loops are), each split into many small tasks.
    fn team_sum(n: u64) -> u64 {
        with_warm_team(|| {
            let sum = || {
                (0..n as usize)
                    .into_par_iter()
                    .with_min_len(16)
                    .map(|k| (k * k) as u64)
                    .sum::<u64>()
            };
            let (a, b, c) = (sum(), sum(), sum());
            assert!(a == b && b == c);
            a
        })
    }

    fn squares(n: u64) -> u64 {
        (n - 1) * n * (2 * n - 1) / 6
    }

    /// Runs `f` on its own thread and waits for it at most `secs`: a team that never ends
    /// fails the test instead of hanging it.
    fn within<T: Send + 'static>(secs: u64, f: impl FnOnce() -> T + Send + 'static) -> T {
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            let _ = tx.send(f());
        });
        rx.recv_timeout(Duration::from_secs(secs))
            .expect("the team did not end")
    }

    /// Two callers each running a team in the same two-thread pool at once, many times over:
    /// each worker is the other's would-be helper, and neither may wait on the other.
    #[test]
    fn two_teams_in_one_pool_at_once_both_end_with_right_results() {
        let pool = std::sync::Arc::new(
            rayon::ThreadPoolBuilder::new()
                .num_threads(2)
                .build()
                .unwrap(),
        );
        let sums = within(60, move || {
            let callers: Vec<_> = (0..2)
                .map(|c| {
                    let pool = pool.clone();
                    std::thread::spawn(move || {
                        (0..200)
                            .map(|k| pool.install(|| team_sum(1000 + 100 * c + k)))
                            .collect::<Vec<u64>>()
                    })
                })
                .collect();
            callers
                .into_iter()
                .map(|h| h.join().unwrap())
                .collect::<Vec<_>>()
        });
        for (c, s) in sums.iter().enumerate() {
            for (k, v) in s.iter().enumerate() {
                assert_eq!(*v, squares(1000 + 100 * c as u64 + k as u64));
            }
        }
    }

    /// A panic in the closure reaches the caller, and the helpers stop (the scope ends): the
    /// pool then runs the next team as usual.
    #[test]
    fn a_panic_in_the_team_reaches_the_caller_and_the_pool_goes_on() {
        let out = within(60, || {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(3)
                .build()
                .unwrap();
            let caught = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                pool.install(|| with_warm_team(|| panic!("inside the team")))
            }));
            (caught.is_err(), pool.install(|| team_sum(5000)))
        });
        assert!(out.0, "the panic must reach the caller");
        assert_eq!(out.1, squares(5000));
    }

    /// From outside any pool, a team runs on the global pool's worker; one thread or many, the
    /// result is the same.
    #[test]
    fn a_team_from_outside_the_pool_and_in_a_one_thread_pool() {
        assert_eq!(within(60, || team_sum(3000)), squares(3000));
        let one = within(60, || {
            rayon::ThreadPoolBuilder::new()
                .num_threads(1)
                .build()
                .unwrap()
                .install(|| team_sum(3000))
        });
        assert_eq!(one, squares(3000));
    }
}
