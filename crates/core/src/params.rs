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
    /// The allowed range as numbers `[lo, hi]`, when it is an interval (the range checks below
    /// set it): what the workbench's number widgets are bounded by.
    pub range: Option<[f64; 2]>,
}

impl ParamError {
    pub fn new(field: impl Into<String>, value: impl std::fmt::Display, allowed: impl Into<String>) -> Self {
        Self { field: field.into(), value: value.to_string(), allowed: allowed.into(), range: None }
    }

    /// The same error with its allowed interval as numbers.
    pub fn with_range(self, lo: f64, hi: f64) -> Self {
        Self { range: Some([lo, hi]), ..self }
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
        Err(ParamError::new(field, number(v), format!("a finite number in [{lo}, {hi}]")).with_range(lo, hi))
    }
}

/// `lo < v ≤ hi` and finite.
pub fn in_range_open_low(field: &str, v: f64, lo: f64, hi: f64) -> Result<(), ParamError> {
    if v.is_finite() && v > lo && v <= hi {
        Ok(())
    } else {
        Err(ParamError::new(field, number(v), format!("a finite number in ({lo}, {hi}]")).with_range(lo, hi))
    }
}

/// An integer in `[lo, hi]`.
pub fn count_in_range(field: &str, v: usize, lo: usize, hi: usize) -> Result<(), ParamError> {
    if (lo..=hi).contains(&v) {
        Ok(())
    } else {
        Err(ParamError::new(field, v, format!("an integer in [{lo}, {hi}]")).with_range(lo as f64, hi as f64))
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

/// The named presets a scene or parameter file may ask for with `preset = "…"` at its top.
pub const PRESETS: [&str; 1] = ["paper"];

/// Parses a scene or parameter file, applying its `preset` first: `preset = "paper"` gives the
/// `[filter]` fields the file does not set the paper's values
/// ([`crate::estimation::ScalingSeriesParams::paper`]: σ = 5 mm, 80 % trimming, its fixed
/// schedule, no evidence likelihood, polish or global check), so that the paper's claims can be
/// reproduced beside the defaults. Without a preset the file is read as it is.
pub fn parse_toml_with_preset<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, String> {
    let mut table: toml::Table = match text.parse() {
        Ok(t) => t,
        Err(e) => return Err(e.to_string()),
    };
    let Some(preset) = table.remove("preset") else {
        return toml::from_str(text).map_err(|e| crate::report::chain(&e));
    };
    let base = match preset.as_str() {
        Some("paper") => crate::estimation::ScalingSeriesParams::paper(),
        _ => {
            return Err(format!(
                "preset = {preset}: must be one of {}",
                PRESETS.iter().map(|p| format!("\"{p}\"")).collect::<Vec<_>>().join(", ")
            ))
        }
    };
    let toml::Value::Table(base) = toml::Value::try_from(base).map_err(|e| crate::report::chain(&e))? else {
        unreachable!("the filter's parameters serialise to a table")
    };
    let filter = table.entry("filter").or_insert_with(|| toml::Value::Table(toml::Table::new()));
    let toml::Value::Table(filter) = filter else {
        return Err("filter: must be a table ([filter])".into());
    };
    for (k, v) in base {
        filter.entry(k).or_insert(v);
    }
    toml::Value::Table(table).try_into().map_err(|e: toml::de::Error| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Deserialize, Debug)]
    #[serde(deny_unknown_fields)]
    struct File {
        #[serde(default)]
        filter: crate::estimation::ScalingSeriesParams,
        #[serde(default)]
        other: Option<i64>,
    }

    #[test]
    fn the_paper_preset_fills_the_fields_a_file_does_not_set() {
        use crate::estimation::ScalingSeriesParams;
        let plain: File = parse_toml_with_preset("other = 3\n[filter]\niterations = 30\n").unwrap();
        assert_eq!(plain.filter, ScalingSeriesParams { iterations: 30, ..Default::default() });
        let paper: File = parse_toml_with_preset("preset = \"paper\"\nother = 3\n").unwrap();
        assert_eq!(paper.filter, ScalingSeriesParams::paper());
        assert_ne!(paper.filter, ScalingSeriesParams::default());
        assert_eq!((paper.filter.global_starts, paper.filter.evidence_cap_sigma), (0, 0.0));
        assert!(!paper.filter.polish_all_points && !paper.filter.noise_schedule);
        assert_eq!(paper.other, Some(3));
        // What the file sets wins over the preset.
        let mixed: File = parse_toml_with_preset("preset = \"paper\"\n[filter]\nglobal_starts = 24\n").unwrap();
        assert_eq!(mixed.filter, ScalingSeriesParams { global_starts: 24, ..ScalingSeriesParams::paper() });
        let e = parse_toml_with_preset::<File>("preset = \"papr\"\n").unwrap_err();
        assert!(e.contains("preset = \"papr\"") && e.contains("\"paper\""), "{e}");
        let e = parse_toml_with_preset::<File>("preset = \"paper\"\n[filter]\nbogus = 1\n").unwrap_err();
        assert!(e.contains("bogus"), "{e}");
    }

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
