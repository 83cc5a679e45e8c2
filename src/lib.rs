//! dem_shapes: a Discrete Element Method engine for superquadric (SQ), multi-sphere (MS) and
//! spherical particles.
//!
//! Layout (one domain per folder, one type or shape pair per file; no module imports, directly
//! or through others, a module that imports it: `tests/layout.rs`):
//! - [`shape`]: particle shapes and their exact mass properties.
//! - [`contact`]: narrow-phase contact geometry as functions of shapes and poses (SQ midway-point
//!   Newton solve, sphere and cluster pairs, parry-backed walls), the dispatcher where two shapes
//!   meet, and contact keys.
//! - [`force`]: the force laws as composable sub-models (Hertz normal + viscous damping,
//!   Mindlin tangential spring with history and Coulomb cap, rolling resistance, the
//!   multi-sphere rule).
//! - [`dynamics`]: rigid-body integration (velocity Verlet + splitting quaternion integrator).
//! - [`pipeline`]: the Rayon-parallel step: neighbour list, broad phase, contact pass, contact
//!   history, reduction, integration.
//! - [`apparatus`]: walls and their motion and servo, meshes, the periodic cell, regions,
//!   insertion and removal.
//! - [`world`]: the state (structure-of-arrays particles, shapes, materials, contacts), the
//!   scene's settings and effects, and checkpoints.
//! - `python` (feature `python`): the PyO3 bindings; physics code never imports pyo3.

pub mod apparatus;
pub mod contact;
pub mod dynamics;
pub mod error;
pub mod force;
pub mod material;
pub mod math;
pub mod pipeline;
pub mod shape;
pub mod world;

#[cfg(feature = "python")]
mod python;

pub use error::{DemError, DemResult};
