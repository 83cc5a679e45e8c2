//! The simulation world: structure-of-arrays particle state, shapes, materials, walls, contact
//! history, and the Rayon-parallel step.

mod broadphase;
mod contacts;
mod effects;
mod kernel;
mod narrow;
mod neighbours;
mod particles;
mod reduce;
mod settings;
mod step;
mod wall;
#[allow(clippy::module_inception)]
mod world;

pub use contacts::{find as find_history, ContactKey, ContactRecord, HistoryStore, WALL_FLAG};
pub use effects::{Effects, Rolling, Tangential};
pub use neighbours::NeighbourList;
pub use particles::Particles;
pub use settings::{ContactSettings, MsRule, StepStats};
pub use wall::{Wall, WallKind};
pub use world::{ShapeEntry, World};
