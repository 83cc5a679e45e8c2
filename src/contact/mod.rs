//! Narrow-phase contact geometry: what two shapes at their poses touch, as functions of the
//! shapes and poses alone.
//!
//! One shape pair per `contact_*` file. All functions return a [`ContactGeometry`] (or `None`
//! when the bodies are apart) in the world frame, with the normal pointing from body A to body
//! B. The dispatcher (`dispatch.rs`) is the one place where a particle pair or a particle–wall
//! pair is sent to its pair function by the shapes' kinds.
//!
//! - `geometry.rs`: [`ContactGeometry`]; `key.rs`: [`ContactKey`], the identity of a
//!   (sub-)contact across steps; `sub_contact.rs`: one (sub-)contact before forces.
//! - `body.rs`: a particle's shape and pose as the dispatcher sees it; `dispatch.rs`: the
//!   dispatch on the shapes.
//! - `convex.rs`, `support_gauge.rs`, `curvature.rs`: convex bodies as gauge functions, their
//!   support maps and the radii of curvature the force law uses.
//! - `midway.rs`, `midway_dual.rs`, `line_surface.rs`: the midway-point Newton solve of two
//!   convex bodies and its starts.
//! - `separation.rs`: the separating-axis tests (and their cache) of SQ–SQ pairs.
//! - `contact_*.rs`: one pair family each (sphere–sphere, sphere–plane, convex–convex, SQ–plane,
//!   cluster–cluster, convex body–polygon, –frustum, –mesh, –wall of each kind).

pub(crate) mod body;
pub(crate) mod contact_ball_ball;
pub(crate) mod contact_ball_plane;
pub(crate) mod contact_convex_convex;
pub(crate) mod contact_gauge_frustum;
pub(crate) mod contact_gauge_mesh;
pub(crate) mod contact_gauge_polygon;
pub(crate) mod contact_gauge_wall;
pub(crate) mod contact_ms_ms;
pub(crate) mod contact_sq_plane;
pub(crate) mod convex;
pub(crate) mod curvature;
pub(crate) mod dispatch;
pub(crate) mod geometry;
pub(crate) mod key;
pub(crate) mod line_surface;
pub(crate) mod midway;
pub(crate) mod midway_dual;
pub(crate) mod separation;
pub(crate) mod sub_contact;
pub(crate) mod support_gauge;

pub use contact_ball_ball::contact_ball_ball;
pub use contact_ball_plane::contact_ball_plane;
pub use contact_convex_convex::{contact_convex_convex, ConvexContact, WarmStart};
pub use contact_gauge_frustum::{contact_gauge_frustum, FrustumSide};
pub use contact_gauge_polygon::{contact_gauge_polygon, inside_polygon, PolygonFeature};
pub use contact_sq_plane::contact_sq_plane;
pub use convex::{BallPose, ConvexGauge, SqPose};
pub use curvature::{CurvatureMode, CurvatureRule};
pub use geometry::ContactGeometry;
pub use key::{find as find_history, ContactKey, WALL_FLAG};
pub use line_surface::line_surface_distance;
pub use midway::{
    solve_midway, solve_tracked, ContactMethod, MidwaySettings, MidwaySolution, TrackedMiss,
    TrackedSolution, LOOSE_AFTER, TRACKED_TOLERANCE,
};
pub use support_gauge::{
    feature_point_contact, segment_gauge_min, support_plane_contact, SupportGauge,
};
