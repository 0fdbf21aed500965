//! The scene format's field docs: every field's dotted path and its doc comment, extracted from
//! the format's structs by `build.rs` — what the workbench shows as tooltips and the generated
//! scene-format page lists.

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
