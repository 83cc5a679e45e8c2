//! Rigid-body time integration: velocity Verlet for translation, and for rotation a symplectic
//! splitting of the free rigid body (exact rotations about the principal axes, in the order
//! x(h/2) y(h/2) z(h) y(h/2) x(h/2)) between half kicks of the angular momentum by the torque.
//! Angular momentum is conserved exactly by every sub-step; energy to second order.

mod rotation;
mod verlet;

pub use rotation::{free_rotation, rotation_quat, DofLocks};
pub use verlet::VerletBody;
