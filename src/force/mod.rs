//! Contact force laws as composable sub-models (as LAMMPS GRANULAR / LIGGGHTS `pair gran`):
//! a normal model (Hertz spring + viscous damping) and a tangential model (Mindlin spring with
//! history, Coulomb cap). Each is a plain function of the contact's kinematics.

mod damping;
mod hertz;
mod mindlin;
mod reduced;
mod rolling;

pub use damping::damping;
pub use hertz::{hertz_normal, normal_stiffness, NormalForce};
pub use mindlin::{
    mindlin_tangential, rotate_history, tangential_no_history, tangential_stiffness,
};
pub use reduced::reduced;
pub use rolling::{cdt_torque, epsd_torque, EpsdInput};
