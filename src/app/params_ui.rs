//! The parameter panel: every field of a scene-file section as a widget of its type.
//!
//! How it works: a section (`[filter]`, `[grasp]`, …) is edited as its serde JSON value, so every
//! field the scene format has appears without a hand-written widget per field and new fields
//! appear by themselves: numbers as drag values, booleans as checkboxes, strings as text fields,
//! arrays of numbers as rows of drag values, nested tables as collapsing groups, anything else
//! (optional values left unset, lists of tables) as a JSON text field that is parsed when it is
//! valid. The tooltip names the field and its default (the paper's value where the paper gives
//! one); a reset button appears where the value differs. The caller deserialises the edited value
//! and validates it with the stage's own `validate()`; the error it returns names the field, and
//! that field shows the message inline.

use eframe::egui;
use serde_json::Value;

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
) -> bool {
    let Value::Object(map) = value else { return false };
    let mut changed = false;
    let keys: Vec<String> = map.keys().cloned().collect();
    for key in keys {
        let field = format!("{path}.{key}");
        let def = default.and_then(|d| d.get(&key));
        let v = map.get_mut(&key).expect("key taken from the map");
        if v.is_object() {
            egui::CollapsingHeader::new(&key).id_salt(&field).show(ui, |ui| {
                changed |= edit_object(ui, &field, v, def, error);
            });
            continue;
        }
        ui.horizontal(|ui| {
            let label = ui.label(&key);
            let tip = match def {
                Some(d) => format!("{field}\ndefault: {}", compact(d)),
                None => field.clone(),
            };
            label.on_hover_text(&tip);
            changed |= edit_value(ui, &field, v);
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

fn edit_number(ui: &mut egui::Ui, field: &str, n: &mut Value) -> bool {
    let Value::Number(num) = n else { return false };
    // Integers stay integers (non-negative where they are unsigned).
    if let Some(i) = num.as_i64() {
        let mut x = i;
        let lo = if num.is_u64() { 0 } else { i64::MIN };
        let drag = egui::DragValue::new(&mut x).speed(speed(i as f64).max(0.05)).range(lo..=i64::MAX);
        if ui.add(drag).on_hover_text(field).changed() {
            *n = if num.is_u64() { Value::from(x.max(0) as u64) } else { Value::from(x) };
            return true;
        }
        return false;
    }
    let mut x = num.as_f64().unwrap_or(0.0);
    let step = speed(x);
    let r = ui.add(egui::DragValue::new(&mut x).speed(step).max_decimals(6)).on_hover_text(field);
    if r.changed() {
        if let Some(v) = serde_json::Number::from_f64(x) {
            *n = Value::Number(v);
            return true;
        }
    }
    false
}

fn edit_value(ui: &mut egui::Ui, field: &str, v: &mut Value) -> bool {
    match v {
        Value::Bool(b) => ui.checkbox(b, "").changed(),
        Value::Number(_) => edit_number(ui, field, v),
        Value::String(s) => ui.add(egui::TextEdit::singleline(s).desired_width(160.0)).changed(),
        Value::Array(a) if a.iter().all(Value::is_number) && !a.is_empty() => {
            let mut changed = false;
            for (k, x) in a.iter_mut().enumerate() {
                changed |= edit_number(ui, &format!("{field}[{k}]"), x);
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
