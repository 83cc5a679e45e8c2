//! Narrow-phase contact geometry.
//!
//! One shape pair per file. All functions return a [`ContactGeometry`] (or `None` when the
//! bodies are apart) in the world frame, with the normal pointing from body A to body B.

mod contact_ball_ball;
mod contact_ball_plane;
mod contact_convex_convex;
mod contact_gauge_frustum;
mod contact_gauge_polygon;
mod contact_sq_plane;
mod convex;
mod curvature;
mod geometry;
mod line_surface;
mod midway;
mod midway_dual;
mod support_gauge;

pub use contact_ball_ball::contact_ball_ball;
pub use contact_ball_plane::contact_ball_plane;
pub use contact_convex_convex::{contact_convex_convex, ConvexContact, WarmStart};
pub use contact_gauge_frustum::{contact_gauge_frustum, FrustumSide};
pub use contact_gauge_polygon::{contact_gauge_polygon, inside_polygon, PolygonFeature};
pub use contact_sq_plane::contact_sq_plane;
pub use convex::{BallPose, ConvexGauge, SqPose};
pub use curvature::{CurvatureMode, CurvatureRule};
pub use geometry::ContactGeometry;
pub use line_surface::line_surface_distance;
pub use midway::{solve_midway, MidwaySettings, MidwaySolution, LOOSE_AFTER};
pub use support_gauge::{
    feature_point_contact, segment_gauge_min, support_plane_contact, SupportGauge,
};
