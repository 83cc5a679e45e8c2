//! The time-step policy: one rule, for Rust and Python users alike, for how a world's dt is held
//! against its two stability bounds and what happens when dt is above one.
//!
//! The bounds: `RAYLEIGH_FRACTION` × the smallest Rayleigh time of the particles (LIGGGHTS' 20 %
//! rule; it sees neither damping nor how many contacts act in parallel), checked whenever dt or
//! the particle count changed; and the stability limit of the contacts as they are
//! (`World::stability_limit`: their stiffness and damping linearised, the bound a loaded cluster
//! packing meets first), checked at every world step that is a multiple of `CHECK_EVERY`. The
//! limit costs about 6–32 steps' worth of work, so a check every 1000 steps costs at most 3 %.
//!
//! The policies: `Fixed` checks nothing; `Warn` reports a dt above a bound as a
//! [`TimeStepNotice`] (once per dt and bound), which the caller takes with
//! [`TimeStep::take_notices`]; `Refuse` refuses the step instead
//! ([`DemError::InvalidParameter`] naming `dt`); `Adaptive` treats the dt it is given as the
//! largest allowed, starts at `min(dt, start × the Rayleigh bound)`, and at every limit check
//! lowers dt to `to × limit` when it is above `above × limit`; it never raises it. The check
//! steps are multiples of `CHECK_EVERY` of the world's step count, so a run resumed from a
//! checkpoint adapts at the same steps as one that never stopped.

use crate::error::{check_range, DemError, DemResult};

/// The fraction of the smallest Rayleigh time a step may take (LIGGGHTS warns above 20 %).
pub const RAYLEIGH_FRACTION: f64 = 0.2;
/// World steps between two checks of the contacts' stability limit.
pub const CHECK_EVERY: u64 = 1000;

/// What an adaptive step does (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Adaptive {
    /// The starting step as a fraction of the Rayleigh bound.
    pub start: f64,
    /// A check lowers dt when it is above `above` × the limit …
    pub above: f64,
    /// … to `to` × the limit.
    pub to: f64,
}

impl Default for Adaptive {
    fn default() -> Self {
        Adaptive {
            start: 0.9,
            above: 0.9,
            to: 0.7,
        }
    }
}

impl Adaptive {
    fn validate(&self) -> DemResult<()> {
        check_range("start", self.start, 1e-6, 1.0)?;
        check_range("above", self.above, 1e-6, 1.0)?;
        check_range("to", self.to, 1e-6, self.above)?;
        Ok(())
    }
}

/// How a world's dt is checked and what is done when it is above a bound.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum TimeStepPolicy {
    /// dt as given; nothing checked.
    Fixed,
    /// Checked; a dt above a bound is reported ([`TimeStep::take_notices`]).
    #[default]
    Warn,
    /// Checked; a dt above a bound refuses the step.
    Refuse,
    /// Checked; dt lowered to stay below the contacts' limit (never raised).
    Adaptive(Adaptive),
}

impl TimeStepPolicy {
    /// The policy by its name: "fixed", "warn", "refuse" or "adaptive" (default fractions).
    pub fn from_name(name: &str) -> DemResult<Self> {
        Ok(match name {
            "fixed" => TimeStepPolicy::Fixed,
            "warn" => TimeStepPolicy::Warn,
            "refuse" => TimeStepPolicy::Refuse,
            "adaptive" => TimeStepPolicy::Adaptive(Adaptive::default()),
            _ => {
                return Err(DemError::invalid(
                    "time_step",
                    format!("{name:?}"),
                    "must be one of \"fixed\", \"warn\", \"refuse\", \"adaptive\"",
                ))
            }
        })
    }

    pub fn name(&self) -> &'static str {
        match self {
            TimeStepPolicy::Fixed => "fixed",
            TimeStepPolicy::Warn => "warn",
            TimeStepPolicy::Refuse => "refuse",
            TimeStepPolicy::Adaptive(_) => "adaptive",
        }
    }
}

/// One check of dt against the contacts' stability limit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LimitCheck {
    /// The world step it was made at.
    pub step: u64,
    pub dt: f64,
    pub limit: f64,
}

/// What a check found that the caller should hear of.
#[derive(Clone, Debug, PartialEq)]
pub enum TimeStepNotice {
    /// dt above `RAYLEIGH_FRACTION` × the Rayleigh time.
    AboveRayleigh { dt: f64, bound: f64, rayleigh: f64 },
    /// dt above the contacts' stability limit.
    AboveLimit { dt: f64, limit: f64 },
}

impl std::fmt::Display for TimeStepNotice {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            TimeStepNotice::AboveRayleigh {
                dt,
                bound,
                rayleigh,
            } if bound > 0.0 => write!(
                f,
                "dt = {dt:.3e} s is above the stable limit {bound:.3e} s ({:.0}% of the Rayleigh \
                 time {rayleigh:.3e} s): use dt <= {bound:.3e}",
                RAYLEIGH_FRACTION * 100.0
            ),
            TimeStepNotice::AboveRayleigh { dt, rayleigh, .. } => write!(
                f,
                "dt = {dt:.3e} s: the Rayleigh time of these particles is {rayleigh:.3e} s, so \
                 no step is stable (a density or Young's modulus so extreme that sqrt(density / \
                 shear modulus) underflows in f64?)"
            ),
            TimeStepNotice::AboveLimit { dt, limit } => write!(
                f,
                "dt = {dt:.3e} s is above the stability limit {limit:.3e} s of the current \
                 contacts (their damping and stiffness, World.dt_limit): a mode of the packing \
                 grows each step; use dt <= {:.3e}",
                0.7 * limit
            ),
        }
    }
}

/// A world's time-step policy and the record of its checks (the world holds dt itself).
///
/// Not part of a checkpoint: it is how a run is driven, like a thread count, and its check
/// steps depend on the world's step count alone, so a resumed run checks (and adapts) at the
/// same steps as one that never stopped. `World::load_checkpoint` in Python keeps the loading
/// world's policy.
#[derive(Clone, Debug)]
pub struct TimeStep {
    policy: TimeStepPolicy,
    /// The (dt bits, particle count) the Rayleigh bound was last checked for.
    rayleigh_checked: Option<(u64, usize)>,
    /// The dt last reported above the limit (reported once per dt).
    limit_reported: Option<u64>,
    /// The last limit check.
    last_check: Option<LimitCheck>,
    /// The largest dt / limit of the checks since `ratio_since` (NaN: none yet).
    ratio_max: f64,
    ratio_since: u64,
    /// (time, new dt) of every lowering by the adaptive policy.
    changes: Vec<(f64, f64)>,
    notices: Vec<TimeStepNotice>,
}

impl Default for TimeStep {
    fn default() -> Self {
        TimeStep {
            policy: TimeStepPolicy::default(),
            rayleigh_checked: None,
            limit_reported: None,
            last_check: None,
            ratio_max: f64::NAN,
            ratio_since: 0,
            changes: Vec::new(),
            notices: Vec::new(),
        }
    }
}

impl TimeStep {
    pub fn policy(&self) -> TimeStepPolicy {
        self.policy
    }

    pub fn set_policy(&mut self, policy: TimeStepPolicy) -> DemResult<()> {
        if let TimeStepPolicy::Adaptive(a) = &policy {
            a.validate()?;
        }
        self.policy = policy;
        self.rayleigh_checked = None;
        Ok(())
    }

    /// The last limit check.
    pub fn last_check(&self) -> Option<LimitCheck> {
        self.last_check
    }

    /// The largest dt / limit of the checks from world step `ratio_since()` on (NaN: none).
    pub fn ratio_max(&self) -> f64 {
        self.ratio_max
    }

    pub fn ratio_since(&self) -> u64 {
        self.ratio_since
    }

    /// Start the dt / limit record afresh from world step `step`.
    pub fn reset_record(&mut self, step: u64) {
        self.ratio_max = f64::NAN;
        self.ratio_since = step;
        self.changes.clear();
    }

    /// (time, new dt) of every lowering by the adaptive policy.
    pub fn changes(&self) -> &[(f64, f64)] {
        &self.changes
    }

    /// The notices of the checks since the last call.
    pub fn take_notices(&mut self) -> Vec<TimeStepNotice> {
        std::mem::take(&mut self.notices)
    }

    /// Whether the limit is checked before the world step `step`.
    pub fn limit_due(&self, step: u64) -> bool {
        self.policy != TimeStepPolicy::Fixed && step % CHECK_EVERY == 0
    }

    /// The Rayleigh check, made before a run when dt or the particle count changed since the
    /// last one. `rayleigh` is the smallest Rayleigh time of the particles.
    pub fn check_rayleigh(
        &mut self,
        dt: &mut f64,
        rayleigh: f64,
        particles: usize,
    ) -> DemResult<()> {
        let key = (dt.to_bits(), particles);
        if self.policy == TimeStepPolicy::Fixed || self.rayleigh_checked == Some(key) {
            return Ok(());
        }
        let bound = RAYLEIGH_FRACTION * rayleigh;
        if let TimeStepPolicy::Adaptive(a) = self.policy {
            if bound > 0.0 && *dt > a.start * bound {
                *dt = a.start * bound;
            }
        } else if *dt > bound {
            self.report(TimeStepNotice::AboveRayleigh {
                dt: *dt,
                bound,
                rayleigh,
            })?;
        }
        self.rayleigh_checked = Some((dt.to_bits(), particles));
        Ok(())
    }

    /// The limit check at world step `step` and time `time`, `limit` the contacts' stability
    /// limit now: recorded, then reported, refused or adapted to by the policy.
    pub fn check_limit(&mut self, dt: &mut f64, step: u64, time: f64, limit: f64) -> DemResult<()> {
        self.note_check(LimitCheck {
            step,
            dt: *dt,
            limit,
        });
        match self.policy {
            TimeStepPolicy::Fixed => Ok(()),
            TimeStepPolicy::Adaptive(a) => {
                if *dt > a.above * limit {
                    *dt = a.to * limit;
                    self.changes.push((time, *dt));
                    // dt changed: the Rayleigh bound is checked again (it can only hold).
                    self.rayleigh_checked = None;
                }
                Ok(())
            }
            TimeStepPolicy::Warn | TimeStepPolicy::Refuse => {
                if *dt <= limit || self.limit_reported == Some(dt.to_bits()) {
                    return Ok(());
                }
                self.limit_reported = Some(dt.to_bits());
                self.report(TimeStepNotice::AboveLimit { dt: *dt, limit })
            }
        }
    }

    /// Fold a check into the record (also one a caller made on its own schedule).
    pub fn note_check(&mut self, check: LimitCheck) {
        self.ratio_max = self.ratio_max.max(check.dt / check.limit);
        self.last_check = Some(check);
    }

    fn report(&mut self, notice: TimeStepNotice) -> DemResult<()> {
        if self.policy == TimeStepPolicy::Refuse {
            let dt = match notice {
                TimeStepNotice::AboveRayleigh { dt, .. }
                | TimeStepNotice::AboveLimit { dt, .. } => dt,
            };
            return Err(DemError::invalid(
                "dt",
                format!("{dt:e}"),
                &format!("refused (time_step = \"refuse\"): {notice}"),
            ));
        }
        self.notices.push(notice);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn adaptive_starts_below_the_rayleigh_bound_lowers_to_the_fraction_and_never_raises() {
        let (mut t, mut dt) = (TimeStep::default(), 1e-4);
        t.set_policy(TimeStepPolicy::Adaptive(Adaptive::default()))
            .unwrap();
        t.check_rayleigh(&mut dt, 1e-4, 10).unwrap();
        assert_eq!(dt, 0.9 * (0.2 * 1e-4));
        t.check_limit(&mut dt, 1000, 0.5, 1e-5).unwrap();
        assert_eq!(dt, 0.7 * 1e-5);
        t.check_limit(&mut dt, 2000, 1.0, 1e-3).unwrap();
        assert_eq!(dt, 0.7 * 1e-5);
        assert_eq!(t.changes(), &[(0.5, 0.7 * 1e-5)]);
        assert!((t.ratio_max() - 1.8).abs() < 1e-12);
        assert!(t.take_notices().is_empty());
    }

    #[test]
    fn warn_reports_once_per_dt_and_refuse_refuses_naming_dt() {
        let (mut t, mut dt) = (TimeStep::default(), 1e-5);
        t.check_limit(&mut dt, 0, 0.0, 5e-6).unwrap();
        t.check_limit(&mut dt, 1000, 0.0, 5e-6).unwrap();
        assert_eq!(t.take_notices().len(), 1);
        assert_eq!(dt, 1e-5);
        assert!((t.ratio_max() - 2.0).abs() < 1e-12);
        t.set_policy(TimeStepPolicy::Refuse).unwrap();
        dt = 2e-5;
        let e = t.check_limit(&mut dt, 2000, 0.0, 5e-6).unwrap_err();
        assert!(matches!(e, DemError::InvalidParameter { ref name, .. } if name == "dt"));
        let e = t.check_rayleigh(&mut dt, 1e-5, 3).unwrap_err();
        assert!(matches!(e, DemError::InvalidParameter { ref name, .. } if name == "dt"));
    }

    #[test]
    fn fixed_checks_nothing_and_the_names_round_trip() {
        let (mut t, mut dt) = (TimeStep::default(), 1.0);
        t.set_policy(TimeStepPolicy::Fixed).unwrap();
        t.check_rayleigh(&mut dt, 1e-9, 3).unwrap();
        t.check_limit(&mut dt, 0, 0.0, 1e-9).unwrap();
        assert!(t.take_notices().is_empty() && !t.limit_due(0));
        for n in ["fixed", "warn", "refuse", "adaptive"] {
            assert_eq!(TimeStepPolicy::from_name(n).unwrap().name(), n);
        }
        assert!(TimeStepPolicy::from_name("auto").is_err());
    }
}
