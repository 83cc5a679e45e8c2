//! The physics a scene calls for. The step is specialised to the chosen set: each combination of
//! tangential and rolling model is its own monomorphised force kernel (see `pipeline/pair_forces.rs`), so a
//! disabled effect costs no branch per contact, stores no history, and (rotation off) does no
//! torque work.

use crate::error::{check_range, DemResult};

/// Tangential (friction) model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum Tangential {
    /// No tangential force at all; no history stored.
    None,
    /// Viscous tangential force −γ_t v_t capped by Coulomb; no history stored
    /// (LIGGGHTS `tangential no_history`).
    NoHistory,
    /// Mindlin spring with history and Coulomb cap (LIGGGHTS `tangential history`).
    #[default]
    History,
    /// The same spring capped as LIGGGHTS caps it: the spring force alone against μ |F_n|, no
    /// damping while capped (`force::mindlin_tangential_spring_capped`).
    HistoryLiggghts,
}

/// Rolling resistance model (Ai et al. 2011).
#[derive(Clone, Copy, Debug, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub enum Rolling {
    #[default]
    None,
    /// Constant directional torque (type A): M_r = −μ_r R_r |F_n| ω̂_r.
    Cdt,
    /// Elastic–plastic spring–dashpot (type C) with viscous damping ratio `damping` (η_r).
    Epsd { damping: f64 },
    /// Type A as LIGGGHTS-PUBLIC computes it: M_r = −μ_r R_r k_n δ ω̂ (the whole relative ω),
    /// its normal part removed (`force::rolling::cdt_torque_whole_omega`).
    CdtLiggghts,
}

/// The effects of a scene. Defaults follow the study's Table 1: Mindlin friction with history,
/// no rolling resistance, free rotation. (Gravity is the world's vector; a zero vector skips the
/// gravity update entirely.)
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Effects {
    pub tangential: Tangential,
    pub rolling: Rolling,
    /// false: no particle rotates; torques are neither computed nor integrated.
    pub rotation: bool,
}

impl Default for Effects {
    fn default() -> Self {
        Effects {
            tangential: Tangential::History,
            rolling: Rolling::None,
            rotation: true,
        }
    }
}

impl Effects {
    pub fn validate(&self) -> DemResult<()> {
        if let Rolling::Epsd { damping } = self.rolling {
            check_range("rolling_damping", damping, 0.0, 10.0)?;
        }
        Ok(())
    }
    /// Whether the tangential model keeps a spring per contact.
    pub fn tangential_history(&self) -> bool {
        matches!(
            self.tangential,
            Tangential::History | Tangential::HistoryLiggghts
        )
    }
    pub fn rolling_history(&self) -> bool {
        matches!(self.rolling, Rolling::Epsd { .. })
    }
}
