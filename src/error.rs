//! The engine's error type. Every variant names what was wrong so that the Python layer can raise
//! a precise exception (`ValueError` subclasses for bad input).

use thiserror::Error;

#[derive(Debug, Error, Clone, PartialEq)]
pub enum DemError {
    /// A parameter outside its allowed range; `name` is the parameter as the user spells it.
    #[error("{name} = {value} is out of range: {allowed}")]
    InvalidParameter {
        name: String,
        value: String,
        allowed: String,
    },
    /// An index (particle, shape, material, wall) that does not exist.
    #[error("{kind} index {index} does not exist (have {count})")]
    UnknownIndex {
        kind: &'static str,
        index: usize,
        count: usize,
    },
    /// The simulation state became non-finite; the step is refused rather than propagating NaN.
    #[error("numerical failure: {0}")]
    Numerical(String),
    /// A checkpoint that cannot be written or read (I/O, truncated, corrupt, other version).
    #[error("checkpoint {path}: {reason}")]
    Checkpoint { path: String, reason: String },
}

pub type DemResult<T> = Result<T, DemError>;

impl DemError {
    pub fn invalid(name: &str, value: impl std::fmt::Display, allowed: &str) -> Self {
        DemError::InvalidParameter {
            name: name.to_string(),
            value: value.to_string(),
            allowed: allowed.to_string(),
        }
    }
}

/// Check that `value` is finite and strictly positive.
pub fn check_positive(name: &str, value: f64) -> DemResult<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(DemError::invalid(name, value, "must be finite and > 0"))
    }
}

/// Check that `value` is finite and lies in `[lo, hi]`.
pub fn check_range(name: &str, value: f64, lo: f64, hi: f64) -> DemResult<f64> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(value)
    } else {
        Err(DemError::invalid(
            name,
            value,
            &format!("must lie in [{lo}, {hi}]"),
        ))
    }
}

/// Check that every component of a vector is finite.
pub fn check_finite_vec(name: &str, v: &[f64]) -> DemResult<()> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(DemError::invalid(
            name,
            format!("{v:?}"),
            "every component must be finite",
        ))
    }
}
