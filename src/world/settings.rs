//! A scene's contact-detection and force-law choices, and the counters of the last force
//! evaluation.

use crate::contact::curvature::CurvatureRule;
use crate::contact::midway::MidwaySettings;
use crate::force::ms_rule::MsRule;

/// Contact-detection and force-law choices of a scene.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ContactSettings {
    pub midway: MidwaySettings,
    pub curvature: CurvatureRule,
    pub ms_rule: MsRule,
    /// Neighbour-list skin as a fraction of the largest bounding radius.
    pub skin_factor: f64,
    /// Keep the separating axis of SQ–SQ pairs proven apart and test it first next step.
    pub separation_cache: bool,
}

impl Default for ContactSettings {
    fn default() -> Self {
        ContactSettings {
            midway: MidwaySettings::default(),
            curvature: CurvatureRule::default(),
            ms_rule: MsRule::default(),
            skin_factor: 0.3,
            separation_cache: true,
        }
    }
}

/// Counters of the last force evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StepStats {
    pub candidate_pairs: usize,
    pub contacts: usize,
    /// Midway Newton solves and their iterations.
    pub newton_solves: usize,
    pub newton_iterations: usize,
    pub newton_max_iterations: u32,
    pub newton_fallbacks: usize,
    /// Of the midway solves, those the tracked method's correction settled alone (not in
    /// checkpoints: older ones load).
    #[serde(skip)]
    pub tracked_short_paths: usize,
    /// SQ–SQ pairs kept apart by their separation budget (no support evaluation) and by an
    /// exact support test (cached axis or line of centres).
    pub separation_budget_skips: usize,
    pub separation_support_tests: usize,
    /// Whether the neighbour list was rebuilt in this evaluation.
    pub neighbour_rebuild: bool,
}
