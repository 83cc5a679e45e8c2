//! Removal rules and the log of removed particles that a world keeps.

use super::region::Region;

/// Remove particles whose centre is inside (or outside) `region`, every `every` steps.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RemovalRule {
    pub region: Region,
    /// true: remove centres inside the region; false: remove centres outside it.
    pub inside: bool,
    pub every: u64,
}

/// The log of removals: one row per removal event that removed at least one particle.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RemovalLog {
    pub time: Vec<f64>,
    pub mass: Vec<f64>,
    pub count: Vec<u64>,
    /// Ids of the removed particles, in event order; `event[k]` is the row of `ids[k]`.
    pub ids: Vec<u64>,
    pub event: Vec<u64>,
    /// Total mass removed so far.
    pub total_mass: f64,
}

#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct Removal {
    pub rules: Vec<RemovalRule>,
    pub log: RemovalLog,
}
