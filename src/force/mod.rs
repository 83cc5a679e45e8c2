//! Contact force laws as composable sub-models (as LAMMPS GRANULAR / LIGGGHTS `pair gran`):
//! a normal model (Hertz spring + viscous damping), a tangential model (none, viscous, or the
//! Mindlin spring with history and Coulomb cap), a rolling-resistance model (none, CDT, EPSD)
//! and the multi-sphere rule. Each law is a plain function of the contact's kinematics; the
//! normal, tangential and rolling models are also traits (`normal_model.rs`,
//! `tangential_model.rs`, `rolling_model.rs`) that the force kernel takes as compile-time
//! parameters.

pub(crate) mod damping;
pub(crate) mod hertz;
pub(crate) mod mindlin;
pub(crate) mod ms_rule;
pub(crate) mod normal_model;
pub(crate) mod reduced;
pub(crate) mod rolling;
pub(crate) mod rolling_model;
pub(crate) mod tangential_model;

pub use damping::damping;
pub use hertz::{hertz_normal, normal_stiffness, NormalForce};
pub use mindlin::{
    mindlin_tangential, mindlin_tangential_spring_capped, rotate_history, tangential_no_history,
    tangential_stiffness,
};
pub use ms_rule::MsRule;
pub use reduced::reduced;
pub use rolling::{cdt_torque, cdt_torque_whole_omega, epsd_torque, EpsdInput};
