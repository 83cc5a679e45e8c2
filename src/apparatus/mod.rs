//! The apparatus around the particles: walls (plane, box, frustum, triangle mesh) with their
//! prescribed motion and servo, the periodic cell, regions, random insertion, the check of
//! initial overlaps and removal.
//!
//! - `wall.rs`, `mesh.rs`, `wall_motion.rs`: walls, mesh walls, motion tables and the servo;
//!   `wall_control.rs`: a world's wall settings and the walls' advance each step.
//! - `periodic.rs`: the periodic axes; `periodic_control.rs`: a world's periodic cell.
//! - `region.rs`: regions of space; `insertion.rs`: random insertion without overlap;
//!   `initial_overlaps.rs`: the overlaps particles are placed with; `contact_probe.rs`: one
//!   particle's contacts outside a step, for both.
//! - `removal.rs`: removal rules and the log; `removal_control.rs`: removing particles.

pub(crate) mod contact_probe;
pub(crate) mod initial_overlaps;
pub(crate) mod insertion;
pub(crate) mod mesh;
pub(crate) mod periodic;
pub(crate) mod periodic_control;
pub(crate) mod region;
pub(crate) mod removal;
pub(crate) mod removal_control;
pub(crate) mod wall;
pub(crate) mod wall_control;
pub(crate) mod wall_motion;

pub use initial_overlaps::{InitialOverlap, Partner};
pub use mesh::MeshWall;
pub use periodic::Periodic;
pub use region::Region;
pub use removal::{Removal, RemovalLog, RemovalRule};
pub use wall::{Wall, WallKind};
pub use wall_motion::{MotionKey, Servo, WallMotion};
