//! The multi-sphere rule: how the sub-contacts of a pair with a cluster combine.

/// How the sub-contacts of a multi-sphere pair combine.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum MsRule {
    /// Sum of the sub-contact forces ("standard MS").
    #[default]
    Standard,
    /// The sum divided by the number of simultaneous sub-contacts of the pair
    /// (Kruggel-Emden et al. 2008, "advanced MS").
    Advanced,
}

/// The factor on each of a pair's `n_sub` sub-contacts: 1 / n_sub under the advanced MS rule
/// for a pair with a cluster, else 1 (also read by the stability limit, `pipeline/stability.rs`).
#[inline]
pub(crate) fn ms_scale(rule: MsRule, ms_pair: bool, n_sub: usize) -> f64 {
    if ms_pair && rule == MsRule::Advanced && n_sub > 1 {
        1.0 / n_sub as f64
    } else {
        1.0
    }
}
