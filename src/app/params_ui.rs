//! The parameter panel: every field of a scene-file section as a widget of its type.
//!
//! How it works: a section (`[filter]`, `[grasp]`, …) is edited as its serde JSON value, so every
//! field the scene format has appears without a hand-written widget per field and new fields
//! appear by themselves: numbers as drag values, booleans as checkboxes, strings as text fields
//! (enums as combo boxes), arrays of numbers as rows of drag values, nested tables as collapsing
//! groups, an optional field as a checkbox (set or unset) beside the widget of what it holds (its
//! Rust type, `Option<T>`, comes from the core's `build.rs` too), anything else (lists of tables, an unset
//! optional table) as a JSON text field that is parsed when it is valid. Fields are listed in the
//! order the format declares them (the paper's for the filter: N, M, δ₀, δ*, σ, …), each with a
//! readable label (`scene::docs::field_label`) and its name as the file writes it. What a widget knows of its field comes from the code itself: the
//! tooltip gives the field's doc comment (extracted by the core's `build.rs`), its path and its default (the
//! paper's value where the paper gives one); a reset button appears where the value differs.
//! [`FieldMeta::probe`] asks the scene format about each field once: an enum's variants are the
//! ones serde lists when it refuses an unknown one, and a number's range is the interval the
//! stage's `validate()` returns as data (`ParamError::range`, set by the range checks of
//! `params`) when it refuses a huge value — so the drag values stop at the ranges
//! `validate()` enforces and the combo boxes offer exactly the variants serde accepts. The caller
//! deserialises the edited value and validates it with the stage's own `validate()`; the error it
//! returns names the field, and that field shows the message inline.

use eframe::egui;
use serde_json::Value;
use std::collections::HashMap;

pub use crate::scene::docs::{field_doc, field_docs};
use crate::scene::docs::{field_label, field_order, optional_inner};

/// Why a probed scene was refused.
pub enum Refusal {
    /// Deserialisation failed (serde's message).
    Format(String),
    /// `validate()` refused `field`; `allowed` is its allowed range in words, `range` the
    /// interval as numbers when it is one.
    Param { field: String, allowed: String, range: Option<[f64; 2]> },
}

/// What the panel knows of each field beyond its value (see the module docs).
#[derive(Debug, Default, Clone)]
pub struct FieldMeta {
    /// Enum fields: their variants.
    pub choices: HashMap<String, Vec<String>>,
    /// Numbers: the range `validate()` enforces, and its words.
    pub ranges: HashMap<String, (f64, f64, String)>,
}

/// The variants in serde's "unknown variant `x`, expected one of `a`, `b`" (or "`a` or `b`").
fn parse_variants(message: &str) -> Option<Vec<String>> {
    let tail = &message[message.find("unknown variant")?..];
    let tail = &tail[tail.find("expected")?..];
    let v: Vec<String> = tail.split('`').skip(1).step_by(2).map(str::to_string).collect();
    (!v.is_empty()).then_some(v)
}

impl FieldMeta {
    /// Probes every field under `sections` of `scene` (a scene file as JSON); `check` deserialises
    /// and validates a probed copy.
    pub fn probe(scene: &Value, sections: &[&str], check: impl Fn(&Value) -> Result<(), Refusal>) -> Self {
        let mut meta = FieldMeta::default();
        let mut leaves = Vec::new();
        for s in sections {
            if let Some(v) = scene.get(*s) {
                collect_leaves(v, &mut vec![s.to_string()], &mut leaves);
            }
        }
        for (path, value) in leaves {
            let dotted = dotted(&path);
            let with = |probe: Value| {
                let mut copy = scene.clone();
                set_path(&mut copy, &path, probe);
                check(&copy)
            };
            // A string is probed for an enum's variants, a number for its range; an unset
            // optional field as the value it holds when set.
            let held = match &value {
                Value::String(_) => Held::Choice,
                Value::Number(n) => Held::Number { integer: !n.is_f64() },
                Value::Null => optional_inner(&dotted).map_or(Held::Other, Held::of),
                _ => Held::Other,
            };
            match held {
                Held::Choice => {
                    if let Err(Refusal::Format(m)) = with(Value::from("\u{1}probe")) {
                        if let Some(v) = parse_variants(&m) {
                            meta.choices.insert(dotted, v);
                        }
                    }
                }
                Held::Number { integer } => {
                    let probes: Vec<Value> = if integer {
                        vec![Value::from(4_000_000_000u64), Value::from(255u64)]
                    } else {
                        vec![Value::from(1e300)]
                    };
                    for p in probes {
                        if let Err(Refusal::Param { field, allowed, range }) = with(p) {
                            if field == dotted {
                                if let Some([lo, hi]) = range {
                                    meta.ranges.insert(dotted.clone(), (lo, hi, allowed));
                                }
                            }
                            break;
                        }
                    }
                }
                _ => {}
            }
        }
        meta
    }
}

/// What an optional field holds when it is set, from its Rust type (`Option<T>`'s `T`).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Held {
    Number {
        integer: bool,
    },
    Flag,
    Text,
    /// Numbers in a fixed-length array.
    Numbers(usize),
    /// A variant of an enum (its variants probed from serde).
    Choice,
    /// A table or a list: edited as JSON text.
    Other,
}

impl Held {
    fn of(inner: &str) -> Self {
        match inner {
            "f64" | "f32" => Held::Number { integer: false },
            "usize" | "u64" | "u32" | "u16" | "u8" | "i64" | "i32" => Held::Number { integer: true },
            "bool" => Held::Flag,
            "String" | "PathBuf" => Held::Text,
            t if t.starts_with('[') => {
                let n = t.rsplit_once("; ").and_then(|(_, n)| n.trim_end_matches(']').parse().ok());
                match n {
                    Some(n) if t.starts_with("[f64;") => Held::Numbers(n),
                    _ => Held::Other,
                }
            }
            t if t.contains('<') || t.contains('(') => Held::Other,
            // A named type: an enum when serde lists variants for it, else a table.
            _ => Held::Choice,
        }
    }

    /// The value a newly set field starts from: inside the range `validate()` allows, the first
    /// variant of an enum.
    fn first_value(self, field: &str, meta: &FieldMeta) -> Option<Value> {
        let inside = |lo: f64, hi: f64| if (lo..=hi).contains(&1.0) { 1.0 } else { lo.max(-1e300).min(hi) };
        Some(match self {
            Held::Number { integer } => {
                let x = meta.ranges.get(field).map_or(1.0, |(lo, hi, _)| inside(*lo, *hi));
                if integer {
                    Value::from(x.ceil() as u64)
                } else {
                    Value::from(x)
                }
            }
            Held::Flag => Value::Bool(false),
            Held::Text => Value::String(String::new()),
            Held::Numbers(n) => Value::Array(vec![Value::from(0.0); n]),
            Held::Choice => Value::String(meta.choices.get(field)?.first()?.clone()),
            Held::Other => return None,
        })
    }
}

/// A path step: a key or an array index.
#[derive(Clone)]
enum Step {
    Key(String),
    Index(usize),
}

fn dotted(path: &[Step]) -> String {
    let mut s = String::new();
    for (k, step) in path.iter().enumerate() {
        match step {
            Step::Key(key) if k == 0 => s.push_str(key),
            Step::Key(key) => {
                s.push('.');
                s.push_str(key);
            }
            Step::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

fn collect_leaves(v: &Value, prefix: &mut Vec<String>, out: &mut Vec<(Vec<Step>, Value)>) {
    let base: Vec<Step> = prefix.iter().cloned().map(Step::Key).collect();
    match v {
        Value::Object(map) => {
            for (k, x) in map {
                prefix.push(k.clone());
                collect_leaves(x, prefix, out);
                prefix.pop();
            }
        }
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                if x.is_number() {
                    let mut p = base.clone();
                    p.push(Step::Index(i));
                    out.push((p, x.clone()));
                }
            }
        }
        other => out.push((base, other.clone())),
    }
}

fn set_path(v: &mut Value, path: &[Step], new: Value) {
    let mut at = v;
    for step in path {
        at = match step {
            Step::Key(k) => match at.get_mut(k) {
                Some(x) => x,
                None => return,
            },
            Step::Index(i) => match at.get_mut(*i) {
                Some(x) => x,
                None => return,
            },
        };
    }
    *at = new;
}

/// A validation error to show beside its field.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldError {
    /// Dotted path, as `validate()` names it (`filter.inlier_fraction`, `filter.noise_sigma_m[0]`).
    pub field: String,
    pub message: String,
}

/// Draws the fields of `value` (an object) under `path`; returns whether anything was edited.
pub fn edit_object(
    ui: &mut egui::Ui,
    path: &str,
    value: &mut Value,
    default: Option<&Value>,
    error: Option<&FieldError>,
    meta: &FieldMeta,
) -> bool {
    let Value::Object(map) = value else { return false };
    let mut changed = false;
    // In the order the format declares its fields (the paper's for the filter), not the map's.
    let mut keys: Vec<String> = map.keys().cloned().collect();
    keys.sort_by_key(|k| field_order(&format!("{path}.{k}")));
    for key in keys {
        let field = format!("{path}.{key}");
        let def = default.and_then(|d| d.get(&key));
        let v = map.get_mut(&key).expect("key taken from the map");
        if v.is_object() {
            let header = egui::CollapsingHeader::new(&key).id_salt(&field).show(ui, |ui| {
                changed |= edit_object(ui, &field, v, def, error, meta);
            });
            if let Some(doc) = field_doc(&field) {
                header.header_response.on_hover_text(doc);
            }
            continue;
        }
        ui.horizontal(|ui| {
            // The readable label, the field's name beside it (as the file writes it).
            let label = ui.label(field_label(&field));
            ui.label(egui::RichText::new(&key).monospace().small().weak());
            let mut tip = field_doc(&field).map(|d| format!("{d}\n\n")).unwrap_or_default();
            tip.push_str(&field);
            if let Some(d) = def {
                tip.push_str(&format!("\ndefault: {}", compact(d)));
            }
            if let Some((_, _, allowed)) = meta.ranges.get(&field) {
                tip.push_str(&format!("\nallowed: {allowed}"));
            }
            let label = label.on_hover_text(&tip).id;
            // A named type is an enum when serde listed its variants; else a table (JSON text).
            let held = optional_inner(&field)
                .map(Held::of)
                .filter(|h| *h != Held::Other && (*h != Held::Choice || meta.choices.contains_key(&field)));
            changed |= match held {
                Some(held) => edit_optional(ui, &field, v, held, meta, label),
                None => edit_value(ui, &field, v, meta, label),
            };
            if let Some(d) = def {
                if d != v && ui.small_button("↺").on_hover_text(format!("reset to {}", compact(d))).clicked() {
                    *v = d.clone();
                    changed = true;
                }
            }
        });
        if let Some(e) = error.filter(|e| e.field == field || e.field.starts_with(&format!("{field}["))) {
            ui.colored_label(egui::Color32::from_rgb(220, 50, 50), &e.message);
        }
    }
    changed
}

fn compact(v: &Value) -> String {
    match v {
        Value::Number(n) => n.as_f64().map(|x| format!("{x}")).unwrap_or_else(|| n.to_string()),
        other => other.to_string(),
    }
}

/// A speed for a drag value of magnitude `x`: about 1/200 of it.
fn speed(x: f64) -> f64 {
    if x == 0.0 {
        0.001
    } else {
        (x.abs() / 200.0).max(1e-6)
    }
}

/// A number's drag value; `label` names it (for accessibility and the UI tests).
fn edit_number(ui: &mut egui::Ui, field: &str, n: &mut Value, meta: &FieldMeta, label: egui::Id) -> bool {
    let Value::Number(num) = n else { return false };
    let range = meta.ranges.get(field);
    // Integers stay integers (non-negative where they are unsigned).
    if let Some(i) = num.as_i64() {
        let mut x = i;
        let (lo, hi) = match range {
            Some((lo, hi, _)) => (lo.ceil() as i64, hi.floor() as i64),
            None => (if num.is_u64() { 0 } else { i64::MIN }, i64::MAX),
        };
        let drag =
            egui::DragValue::new(&mut x).speed(speed(i as f64).max(0.05)).range(lo..=hi).clamp_existing_to_range(false);
        if ui.add(drag).labelled_by(label).on_hover_text(field).changed() {
            *n = if num.is_u64() { Value::from(x.max(0) as u64) } else { Value::from(x) };
            return true;
        }
        return false;
    }
    let mut x = num.as_f64().unwrap_or(0.0);
    let step = speed(x);
    let mut drag = egui::DragValue::new(&mut x).speed(step).custom_formatter(shown);
    if let Some((lo, hi, _)) = range {
        drag = drag.range(*lo..=*hi).clamp_existing_to_range(false);
    }
    let r = ui.add(drag).labelled_by(label).on_hover_text(field);
    if r.changed() {
        if let Some(v) = serde_json::Number::from_f64(x) {
            *n = Value::Number(v);
            return true;
        }
    }
    false
}

/// A number as its drag value shows it: tiny and huge ones in exponent form (`1e-7`, which six
/// decimals would show as 0), the others with egui's decimals for the drag speed.
pub fn shown(v: f64, decimals: std::ops::RangeInclusive<usize>) -> String {
    let a = v.abs();
    if a.is_finite() && a != 0.0 && !(1e-3..1e7).contains(&a) {
        format!("{v:e}")
    } else {
        egui::emath::format_with_decimals_in_range(v, decimals)
    }
}

/// An optional field: a checkbox (set or not) and, when set, the widget of what it holds.
fn edit_optional(ui: &mut egui::Ui, field: &str, v: &mut Value, held: Held, meta: &FieldMeta, label: egui::Id) -> bool {
    let mut set = !v.is_null();
    let mut changed = false;
    let r = ui.checkbox(&mut set, "").labelled_by(label).on_hover_text("set (unticked: unset, the automatic choice)");
    if r.changed() {
        if set {
            if let Some(first) = held.first_value(field, meta) {
                *v = first;
                changed = true;
            }
        } else {
            *v = Value::Null;
            changed = true;
        }
    }
    if v.is_null() {
        ui.weak("unset");
    } else {
        changed |= edit_value(ui, field, v, meta, label);
    }
    changed
}

fn edit_value(ui: &mut egui::Ui, field: &str, v: &mut Value, meta: &FieldMeta, label: egui::Id) -> bool {
    match v {
        Value::Bool(b) => ui.checkbox(b, "").labelled_by(label).changed(),
        Value::Number(_) => edit_number(ui, field, v, meta, label),
        Value::String(s) => match meta.choices.get(field) {
            Some(choices) => {
                let mut changed = false;
                egui::ComboBox::from_id_salt(field)
                    .selected_text(s.as_str())
                    .show_ui(ui, |ui| {
                        for c in choices {
                            if ui.selectable_label(s == c, c).clicked() && s != c {
                                s.clone_from(c);
                                changed = true;
                            }
                        }
                    })
                    .response
                    .labelled_by(label);
                changed
            }
            None => ui.add(egui::TextEdit::singleline(s).desired_width(160.0)).labelled_by(label).changed(),
        },
        Value::Array(a) if a.iter().all(Value::is_number) && !a.is_empty() => {
            let mut changed = false;
            for (k, x) in a.iter_mut().enumerate() {
                changed |= edit_number(ui, &format!("{field}[{k}]"), x, meta, label);
            }
            changed
        }
        other => {
            // Unset options and lists of tables: edited as JSON, applied when it parses.
            let id = ui.make_persistent_id(("json", field));
            let mut text = ui.data_mut(|d| d.get_temp::<String>(id)).unwrap_or_else(|| other.to_string());
            let r = ui
                .add(egui::TextEdit::singleline(&mut text).desired_width(160.0))
                .on_hover_text("JSON: null for automatic, a number, true/false, [..] or {..}");
            let mut changed = false;
            if r.changed() {
                if let Ok(parsed) = serde_json::from_str::<Value>(&text) {
                    if parsed != *other {
                        *other = parsed;
                        changed = true;
                    }
                }
            }
            ui.data_mut(|d| d.insert_temp(id, text));
            changed
        }
    }
}

#[cfg(test)]
mod tests {
    use super::shown;

    #[test]
    fn tiny_and_huge_numbers_are_shown_in_exponent_form_the_others_with_their_decimals() {
        assert_eq!(shown(1e-7, 0..=6), "1e-7");
        assert_eq!(shown(-2.5e-5, 0..=6), "-2.5e-5");
        assert_eq!(shown(3e9, 0..=6), "3e9");
        assert_eq!(shown(0.0, 0..=6), egui::emath::format_with_decimals_in_range(0.0, 0..=6));
        assert_eq!(shown(0.1732050807, 6..=6), "0.173205");
        assert_eq!(shown(0.005, 5..=5), "0.00500");
        assert_eq!(shown(35.0, 1..=1), "35.0");
    }
}
