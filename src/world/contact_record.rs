//! One live contact as a world keeps it: its key, geometry, force and couple.

use crate::contact::geometry::ContactGeometry;
use crate::contact::key::ContactKey;
use crate::math::Vec3;

/// One live contact: geometry and the force on body B. Only what every contact has: the SQ
/// warm start lives with the springs in the `HistoryStore` (SQ pairs only), and a periodic pair's
/// image shift is recomputed where it is needed (`Periodic::shift` of the
/// contact point to body B), so a sphere bed moves 144 bytes a contact, not 200.
#[derive(Clone, Copy, Debug, serde::Serialize, serde::Deserialize)]
pub struct ContactRecord {
    pub key: ContactKey,
    pub geom: ContactGeometry,
    /// Force on body B (body A gets the opposite).
    pub force: Vec3,
    /// Rolling-resistance couple on body A (body B gets the opposite); zero without rolling.
    pub couple: Vec3,
    /// Newton iterations of the midway solve (0 for closed-form pairs).
    pub iterations: u32,
    pub fallback: bool,
    /// Kind of pair: true when a midway solve was needed.
    pub newton: bool,
}
