//! What one task of the contact pass produces.

use super::history::HistoryRun;
use super::reduce::Tally;
use crate::contact::key::ContactKey;
use crate::contact::separation::SepOut;
use crate::math::Vec3;
use crate::world::contact_record::ContactRecord;
use crate::world::settings::StepStats;

/// What a chunk of candidate pairs produces: the reduction's tally, springs in key order, the
/// contact records if they are kept, and counters. One per chunk, kept between
/// evaluations (`StepBuffers::outs`) and refilled: the per-pair work allocates nothing, and the
/// tally keeps its room from step to step (the lists `concat` moves out are allocated anew).
#[derive(Default)]
pub(crate) struct Out {
    /// Whether to keep the contact records (only the force evaluation whose contacts can be
    /// seen needs them: the last of a `step(n)` call; the forces come from the tally).
    pub keep: bool,
    pub recs: Vec<ContactRecord>,
    /// The first contact with a non-finite force or couple.
    pub bad: Option<ContactKey>,
    /// The block's history: springs where the models keep them, and the warm starts of the
    /// pairs that needed a midway solve.
    pub hist: HistoryRun,
    /// Separating axes (and budgets) of SQ–SQ pairs found apart (see `contact/separation.rs`).
    pub separations: SepOut,
    /// What the task's contacts give their bodies B and the walls (`reduce.rs`).
    pub tally: Tally,
    pub stats: StepStats,
}

impl AsRef<Tally> for Out {
    fn as_ref(&self) -> &Tally {
        &self.tally
    }
}

impl Out {
    /// Emptied, with room for `contacts` contacts, `walls` of them with walls (records if kept),
    /// and `springs` springs where the models keep them, so that a task's lists do not grow by
    /// reallocation (each a copy of everything so far).
    pub fn reset(
        &mut self,
        contacts: usize,
        springs: usize,
        walls: usize,
        keep: bool,
        tangential: bool,
        rolling: bool,
    ) {
        let reset_springs = |v: &mut Vec<(ContactKey, Vec3)>, on: bool| {
            v.clear();
            if on {
                v.reserve(springs);
            }
        };
        self.keep = keep;
        self.recs.clear();
        if keep {
            self.recs.reserve(contacts);
        }
        self.bad = None;
        reset_springs(&mut self.hist.tangential, tangential);
        reset_springs(&mut self.hist.rolling, rolling);
        self.hist.warm.clear();
        self.separations.axes.clear();
        self.separations.budgets.clear();
        self.tally.reset(contacts, walls);
        self.stats = Default::default();
    }

    /// The spare room of the tally cut back where it is far above what this pass used
    /// (`capacity::trim`), and the history run's to what the next pass reserves (`fit`).
    pub fn trim(&mut self) {
        self.tally.trim();
        self.hist.fit();
    }
}
