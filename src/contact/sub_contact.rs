//! One (sub-)contact as the dispatcher finds it, before forces.

use super::contact_convex_convex::WarmStart;
use super::geometry::ContactGeometry;
use super::key::ContactKey;

/// Geometry-stage output of one (sub-)contact, before forces.
pub(crate) struct Sub {
    pub key: ContactKey,
    pub geom: ContactGeometry,
    pub warm: WarmStart,
    pub iterations: u32,
    pub fallback: bool,
    pub newton: bool,
}

/// `g`, if there is a contact, as the closed-form sub-contact `key` (no midway solve).
#[inline]
pub(crate) fn ball_sub(key: ContactKey, g: Option<ContactGeometry>, out: &mut Vec<Sub>) {
    if let Some(geom) = g {
        out.push(Sub {
            key,
            geom,
            warm: WarmStart::default(),
            iterations: 0,
            fallback: false,
            newton: false,
        });
    }
}
