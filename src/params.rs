//! Parameter validation shared by every stage: one error type that names the field, the value
//! and the allowed range, so a user can fix a scene file without reading code.

/// A parameter outside its allowed range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("`{field}` = {value}: must be {allowed}")]
pub struct ParamError {
    /// Dotted path of the field in the scene file, e.g. `filter.iterations`.
    pub field: String,
    /// The offending value as written.
    pub value: String,
    /// The allowed range, in words.
    pub allowed: String,
}

impl ParamError {
    pub fn new(field: impl Into<String>, value: impl std::fmt::Display, allowed: impl Into<String>) -> Self {
        Self { field: field.into(), value: value.to_string(), allowed: allowed.into() }
    }
}

/// `lo ≤ v ≤ hi` and finite.
pub fn in_range(field: &str, v: f64, lo: f64, hi: f64) -> Result<(), ParamError> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        Err(ParamError::new(field, v, format!("a finite number in [{lo}, {hi}]")))
    }
}

/// `lo < v ≤ hi` and finite.
pub fn in_range_open_low(field: &str, v: f64, lo: f64, hi: f64) -> Result<(), ParamError> {
    if v.is_finite() && v > lo && v <= hi {
        Ok(())
    } else {
        Err(ParamError::new(field, v, format!("a finite number in ({lo}, {hi}]")))
    }
}

/// An integer in `[lo, hi]`.
pub fn count_in_range(field: &str, v: usize, lo: usize, hi: usize) -> Result<(), ParamError> {
    if (lo..=hi).contains(&v) {
        Ok(())
    } else {
        Err(ParamError::new(field, v, format!("an integer in [{lo}, {hi}]")))
    }
}

/// Every component finite.
pub fn finite_vec(field: &str, v: &[f64]) -> Result<(), ParamError> {
    if v.iter().all(|c| c.is_finite()) {
        Ok(())
    } else {
        Err(ParamError::new(field, format!("{v:?}"), "finite numbers"))
    }
}
