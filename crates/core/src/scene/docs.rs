//! The scene format's field docs: every field's dotted path, its doc comment and its Rust type,
//! extracted from the format's structs by `build.rs` — what the workbench shows as tooltips (and
//! which widget an optional field gets) and the generated scene-format page lists.

include!(concat!(env!("OUT_DIR"), "/field_docs.rs"));

/// Every scene-file field's dotted path and doc comment, in the order of the format's structs.
pub fn field_docs() -> &'static [(&'static str, &'static str)] {
    FIELD_DOCS
}

/// The doc comment of a scene-file field (`filter.iterations`; an array element takes its
/// array's).
pub fn field_doc(field: &str) -> Option<&'static str> {
    let field = field.split('[').next().unwrap_or(field);
    FIELD_DOCS.iter().find(|(p, d)| *p == field && !d.is_empty()).map(|(_, d)| *d)
}

/// The Rust type of a scene-file field as written (`Option<[f64; 3]>`; an array element takes
/// its array's).
pub fn field_type(field: &str) -> Option<&'static str> {
    let field = field.split('[').next().unwrap_or(field);
    FIELD_TYPES.iter().find(|(p, _)| *p == field).map(|(_, t)| *t)
}

/// What an optional field holds when set: `Option<T>` → `T`; `None` for a field that is not
/// optional.
pub fn optional_inner(field: &str) -> Option<&'static str> {
    field_type(field)?.strip_prefix("Option<")?.strip_suffix('>')
}

/// The field's position in the format (the order of its structs' fields), for listing fields as
/// the format declares them; unknown fields sort last.
pub fn field_order(field: &str) -> usize {
    FIELD_DOCS.iter().position(|(p, _)| *p == field).unwrap_or(usize::MAX)
}

/// A readable label for a field: its name in words, its unit (the name's suffix) in brackets,
/// and the paper's symbol where it has one (`filter.initial_radius_m` → "initial radius (m), δ₀").
pub fn field_label(field: &str) -> String {
    let name = field.rsplit('.').next().unwrap_or(field);
    let mut words: Vec<&str> = name.split('_').collect();
    let unit = match words.last().copied() {
        Some("m") => Some("m"),
        Some("deg") => Some("°"),
        Some("rad") => Some("rad"),
        Some("px") => Some("px"),
        Some("ms") => Some("ms"),
        Some("s") if words.len() > 1 => Some("s"),
        Some("mm") => Some("mm"),
        Some("n") if words.len() > 1 => Some("N"),
        _ => None,
    };
    if unit.is_some() {
        words.pop();
    }
    let mut label = words.join(" ");
    if let Some(u) = unit {
        label.push_str(&format!(" ({u})"));
    }
    // The paper's symbols (Alg. 2, App. A; Eq. 5).
    let symbol = match field {
        "filter.iterations" => Some("N"),
        "filter.particles_per_neighbourhood" => Some("M"),
        "filter.initial_radius_m" | "filter.initial_radius_deg" => Some("δ₀"),
        "filter.final_radius_m" | "filter.final_radius_deg" => Some("δ*"),
        "filter.noise_sigma_m" => Some("σ"),
        _ => None,
    };
    if let Some(s) = symbol {
        label.push_str(&format!(", {s}"));
    }
    label
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_say_the_name_in_words_its_unit_and_the_papers_symbol() {
        assert_eq!(field_label("filter.initial_radius_m"), "initial radius (m), δ₀");
        assert_eq!(field_label("filter.iterations"), "iterations, N");
        assert_eq!(field_label("robot.base_rpy_deg"), "base rpy (°)");
        assert_eq!(field_label("sensor.points"), "points");
    }

    #[test]
    fn optional_fields_and_the_formats_order_are_known() {
        assert_eq!(optional_inner("filter.outlier_cap_sigma"), Some("f64"));
        assert_eq!(optional_inner("object.size"), Some("[f64; 3]"));
        assert_eq!(optional_inner("filter.iterations"), None);
        // The filter's fields in the paper's order: N, M, δ₀ before δ*.
        let order: Vec<usize> = [
            "filter.iterations",
            "filter.particles_per_neighbourhood",
            "filter.initial_radius_m",
            "filter.final_radius_m",
        ]
        .iter()
        .map(|f| field_order(f))
        .collect();
        assert!(order.windows(2).all(|w| w[0] < w[1]), "{order:?}");
        assert_eq!(field_order("no.such.field"), usize::MAX);
    }
}

/// A number field's doc must say its unit: by the field's name (`_m`, `_deg`, …) or in its
/// words — a unit, or that the number is a fraction, a ratio, a count or a multiple of σ.
#[cfg(test)]
mod units {
    use super::*;

    const SUFFIXES: [&str; 10] = ["_m", "_deg", "_rad", "_px", "_ms", "_s", "_mm", "_m2", "_n", "_kg"];
    const WORDS: [&str; 34] = [
        "(m)",
        "(m,",
        "(m;",
        " m)",
        ", m;",
        "m²",
        "metre",
        "(°",
        "°)",
        "degree",
        "(rad",
        "radian",
        "(px",
        "pixel",
        "(s)",
        "second",
        "(ms",
        "(n)",
        "newton",
        "(kg",
        "nats",
        "fraction",
        "ratio",
        "share",
        "probabilit",
        "factor",
        "multiple",
        "σ",
        "unitless",
        "times",
        "×",
        "exponent",
        "direction",
        "coefficient",
    ];

    #[test]
    fn every_number_field_says_its_unit() {
        let missing: Vec<&str> = FIELD_TYPES
            .iter()
            .filter(|(_, t)| t.contains("f64") || t.contains("f32"))
            .filter(|(p, _)| !SUFFIXES.iter().any(|s| p.ends_with(s)))
            .filter(|(p, _)| {
                let doc = field_doc(p).unwrap_or("").to_lowercase();
                !WORDS.iter().any(|w| doc.contains(&w.to_lowercase()))
            })
            .map(|(p, _)| *p)
            .collect();
        assert!(missing.is_empty(), "number fields whose doc says no unit: {missing:?}");
    }
}
