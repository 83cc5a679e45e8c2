//! The simulation world's state: structure-of-arrays particles, shapes, materials, walls,
//! contacts and their history, the scene's settings and effects, and checkpoints of it all.
//! The step lives in `pipeline`; the controls of walls, the periodic cell, insertion and
//! removal in `apparatus`.
//!
//! - `world.rs`: [`World`] and [`ShapeEntry`]; `particles.rs`: [`Particles`].
//! - `settings.rs`: [`ContactSettings`] and [`StepStats`]; `effects.rs`: [`Effects`].
//! - `contact_record.rs`, `contact_list.rs`: the live contacts.
//! - `time_step.rs`: the time-step policy ([`TimeStepPolicy`]) and the record of its checks.
//! - `checkpoint.rs`: checkpoint and restart; `format.rs`: its format version.

pub(crate) mod checkpoint;
pub(crate) mod contact_list;
pub(crate) mod contact_record;
pub(crate) mod effects;
pub(crate) mod format;
pub(crate) mod particles;
pub(crate) mod settings;
pub(crate) mod time_step;
#[allow(clippy::module_inception)]
pub(crate) mod world;

pub use contact_list::ContactList;
pub use contact_record::ContactRecord;
pub use effects::{Effects, Rolling, Tangential};
pub use particles::Particles;
pub use settings::{ContactSettings, StepStats};
pub use time_step::{
    Adaptive, LimitCheck, TimeStep, TimeStepNotice, TimeStepPolicy, CHECK_EVERY, RAYLEIGH_FRACTION,
};
pub use world::{ShapeEntry, World};
