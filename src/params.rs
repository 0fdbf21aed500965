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

/// A number as a message shows it: as written for ordinary magnitudes, in exponent form for
/// huge and tiny ones (`1e300`, not three hundred digits).
pub fn number(v: f64) -> String {
    let a = v.abs();
    if a.is_finite() && a != 0.0 && !(1e-4..1e7).contains(&a) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}

/// `lo ≤ v ≤ hi` and finite.
pub fn in_range(field: &str, v: f64, lo: f64, hi: f64) -> Result<(), ParamError> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        Err(ParamError::new(field, number(v), format!("a finite number in [{lo}, {hi}]")))
    }
}

/// `lo < v ≤ hi` and finite.
pub fn in_range_open_low(field: &str, v: f64, lo: f64, hi: f64) -> Result<(), ParamError> {
    if v.is_finite() && v > lo && v <= hi {
        Ok(())
    } else {
        Err(ParamError::new(field, number(v), format!("a finite number in ({lo}, {hi}]")))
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_huge_or_tiny_value_is_shown_in_exponent_form_and_an_ordinary_one_as_written() {
        let e = in_range("object.size[0]", 1e300, 0.0, 10.0).unwrap_err();
        assert_eq!(e.to_string(), "`object.size[0]` = 1e300: must be a finite number in [0, 10]");
        let e = in_range_open_low("filter.noise_sigma_m", -2.5e-9, 0.0, 1.0).unwrap_err();
        assert_eq!(e.value, "-2.5e-9");
        assert_eq!(in_range("a", 12.5, 0.0, 10.0).unwrap_err().value, "12.5");
        assert_eq!(in_range("a", -0.003, 0.0, 10.0).unwrap_err().value, "-0.003");
        assert_eq!(in_range("a", f64::NAN, 0.0, 10.0).unwrap_err().value, "NaN");
        assert_eq!(in_range("a", f64::INFINITY, 0.0, 10.0).unwrap_err().value, "inf");
    }
}
