//! dem_shapes: a Discrete Element Method engine for superquadric (SQ), multi-sphere (MS) and
//! spherical particles.
//!
//! Layout (one domain per folder, one type or shape pair per file):
//! - [`shape`]: particle shapes and their exact mass properties.
//! - [`contact`]: narrow-phase contact geometry (SQ midway-point Newton solve, sphere pairs,
//!   parry-backed walls) and contact history keys.
//! - [`force`]: the force laws as composable sub-models (Hertz normal + viscous damping,
//!   Mindlin tangential spring with history and Coulomb cap).
//! - [`dynamics`]: rigid-body integration (velocity Verlet + splitting quaternion integrator).
//! - [`world`]: structure-of-arrays particle state, materials, walls, broad phase and the
//!   Rayon-parallel step.
//! - `python` (feature `python`): the PyO3 bindings; physics code never imports pyo3.

pub mod contact;
pub mod dynamics;
pub mod error;
pub mod force;
pub mod material;
pub mod math;
pub mod shape;
pub mod world;

#[cfg(feature = "python")]
mod python;

pub use error::{DemError, DemResult};
