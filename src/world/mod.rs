//! The simulation world: structure-of-arrays particle state, shapes, materials, walls, contact
//! history, and the Rayon-parallel step.

mod apparatus;
mod broadphase;
mod buffers;
mod checkpoint;
mod contact_list;
mod contacts;
mod effects;
mod history;
mod insertion;
mod kernel;
mod mesh;
mod mesh_contacts;
mod narrow;
mod narrow_ms;
mod narrow_sep;
mod narrow_wall;
mod neighbours;
mod particles;
mod periodic;
mod reduce;
mod region;
mod removal;
mod settings;
mod stability;
mod step;
mod wall;
mod wall_motion;
#[allow(clippy::module_inception)]
mod world;

pub use contact_list::ContactList;
pub use contacts::{find as find_history, ContactKey, ContactRecord, WALL_FLAG};
pub use effects::{Effects, Rolling, Tangential};
pub use history::{HistoryList, HistoryStore, HistoryView};
pub use mesh::MeshWall;
pub use neighbours::NeighbourList;
pub use particles::Particles;
pub use periodic::Periodic;
pub use region::Region;
pub use removal::{Removal, RemovalLog, RemovalRule};
pub use settings::{ContactSettings, MsRule, StepStats};
pub use stability::StabilityLimit;
pub use wall::{Wall, WallKind};
pub use wall_motion::{MotionKey, Servo, WallMotion};
pub use world::{ShapeEntry, World};
