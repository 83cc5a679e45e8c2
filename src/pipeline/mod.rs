//! The per-step pipeline: velocity-Verlet integration around a force evaluation that updates
//! the neighbour list (broad phase), runs the parallel contact pass (the dispatcher and the
//! force kernel per candidate pair), keeps the contact history, and reduces the forces onto
//! the particles and walls in a fixed order.
//!
//! - `step.rs`: `World::step` and the force evaluation specialised to the scene's effects;
//!   `integration.rs`: the half steps over the particle arrays.
//! - `contact_pass.rs`: the parallel contact pass; `narrow.rs`: a candidate pair of the world
//!   handed to the dispatcher and the force kernel; `pair_forces.rs`: the force kernel;
//!   `task_output.rs`: what one task of the pass produces.
//! - `neighbour_list.rs`, `neighbours.rs`: the Verlet neighbour list and its update;
//!   `broadphase.rs`: the cell-grid broad phase; `grid.rs`: the cell grid; `odometer.rs`: how
//!   far each particle has travelled (for the separation budgets).
//! - `history.rs`: the contact history between evaluations; `reduce.rs`: the deterministic
//!   reduction; `block_starts.rs`: where each task's run of a sorted list starts.
//! - `buffers.rs`, `capacity.rs`, `task_size.rs`: the buffers kept between evaluations, their
//!   room, and the size of a parallel task.
//! - `stability.rs`: the stability limit of the time step from the live contacts.
//! - `warm_team.rs`: the pool's other workers kept awake through a `step(n)` call.

pub(crate) mod block_starts;
pub(crate) mod broadphase;
pub(crate) mod buffers;
pub(crate) mod capacity;
pub(crate) mod contact_pass;
pub(crate) mod grid;
pub(crate) mod history;
pub(crate) mod integration;
pub(crate) mod narrow;
pub(crate) mod neighbour_list;
pub(crate) mod neighbours;
pub(crate) mod odometer;
pub(crate) mod pair_forces;
pub(crate) mod reduce;
pub(crate) mod stability;
pub(crate) mod step;
pub(crate) mod task_output;
pub(crate) mod task_size;
pub(crate) mod warm_team;

pub use history::{HistoryList, HistoryStore, HistoryView};
pub use neighbour_list::NeighbourList;
pub use stability::StabilityLimit;
