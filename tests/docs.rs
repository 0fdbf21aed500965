//! The generated part of `docs/scene-format.md` — the table of every scene-file field with its
//! default, allowed values and doc comment — is what the code says: the doc comments that feed
//! the workbench's tooltips (extracted by `crates/core/build.rs`), the defaults serde fills in, and the ranges
//! `validate()` enforces (probed as the workbench probes them). `POSEGRASP_UPDATE_DOCS=1 cargo
//! test --test docs` rewrites it.

use serde_json::Value;

const BEGIN: &str = "<!-- generated: scene fields (tests/docs.rs; do not edit by hand) -->";
const END: &str = "<!-- end of generated scene fields -->";

/// A scene with nothing but what the format requires (a seed and an object's shape, size and
/// position): every other field at its default.
fn defaults() -> Value {
    let file: posegrasp::scene::SceneFile =
        toml::from_str(posegrasp::scene::SceneFile::MINIMAL).expect("the minimal scene parses");
    serde_json::to_value(&file).unwrap()
}

fn at<'a>(v: &'a Value, path: &str) -> Option<&'a Value> {
    path.split('.').try_fold(v, |v, k| v.get(k))
}

/// A default as it would be written in the scene file (TOML-like); unset options read "unset".
fn shown(v: Option<&Value>) -> String {
    match v {
        None | Some(Value::Null) => "unset".into(),
        Some(Value::String(s)) => format!("`{s:?}`"),
        Some(Value::Object(m)) if m.is_empty() => "`{}`".into(),
        Some(other) => format!("`{other}`").replace(',', ", "),
    }
}

fn cell(text: &str) -> String {
    text.replace('|', "\\|").replace('\n', " ")
}

/// What editing a section re-runs, from the stage graph's table.
fn reruns(key: &str) -> String {
    use posegrasp::pipeline::Rebuild;
    let Some(s) = posegrasp::pipeline::section(key) else { return String::new() };
    let what = match s.rebuild {
        Rebuild::Scene => " (the scene is rebuilt)",
        Rebuild::GraspSetup => " (the robot and hand are rebuilt)",
        Rebuild::Parameters => "",
    };
    match s.first_stage {
        Some(st) => format!("Editing it re-runs the `{st}` stage and every stage after it{what}."),
        None => "Editing it re-runs no stage.".to_string(),
    }
}

fn generated_table() -> String {
    let draft = defaults();
    let meta = posegrasp::app::probe_fields(&draft);
    let docs = posegrasp::app::params_ui::field_docs();
    let mut out = String::from("\n### Top level\n\n| field | default | allowed | meaning |\n|---|---|---|---|\n");
    for (path, doc) in docs {
        let top = path.split_once('.').map(|(s, _)| s);
        let has_fields = docs.iter().any(|(q, _)| q.starts_with(&format!("{path}.")));
        // A section: its heading, its doc and what an edit re-runs, then its fields.
        if top.is_none() && has_fields {
            let what = doc.trim_start_matches(&format!("`[{path}]`: "));
            let mut c = what.chars();
            let what: String = c.next().map(|f| f.to_uppercase().chain(c).collect()).unwrap_or_default();
            out.push_str(&format!(
                "\n### `[{path}]`\n\n{what} {}\n\n| field | default | allowed | meaning |\n|---|---|---|---|\n",
                reruns(path)
            ));
            continue;
        }
        // What the minimal scene had to set is required (the size only for a box).
        let value = match *path {
            "seed" | "object.shape" | "object.position" => "required".to_string(),
            "object.size" => "unset (a box needs it)".to_string(),
            // A table of its own: its fields follow.
            _ if has_fields && at(&draft, path).is_none_or(|v| v.is_object() || v.is_null()) => {
                if at(&draft, path).is_some_and(|v| v.is_null()) {
                    "unset (the fields below)"
                } else {
                    "the fields below"
                }
                .to_string()
            }
            _ => shown(at(&draft, path)),
        };
        // A range probed on the field itself, or on each element of an array field.
        let mut allowed: Vec<String> = Vec::new();
        if let Some(c) = meta.choices.get(*path) {
            allowed.push(c.iter().map(|c| format!("`{c:?}`")).collect::<Vec<_>>().join(", "));
        }
        if let Some((_, _, words)) = meta.ranges.get(*path) {
            allowed.push(words.clone());
        } else if let Some((_, _, words)) = meta.ranges.get(&format!("{path}[0]")) {
            allowed.push(format!("each {words}"));
        }
        let allowed = if allowed.is_empty() { "—".to_string() } else { allowed.join("; ") };
        out.push_str(&format!("| `{path}` | {} | {} | {} |\n", cell(&value), cell(&allowed), cell(doc)));
    }
    out
}

#[test]
fn every_scene_field_has_a_doc_comment() {
    let docs = posegrasp::app::params_ui::field_docs();
    assert!(docs.len() > 80, "{} fields: the extraction lost the format's structs", docs.len());
    let missing: Vec<&str> = docs.iter().filter(|(_, d)| d.trim().is_empty()).map(|(p, _)| *p).collect();
    assert!(missing.is_empty(), "scene fields without a doc comment: {missing:?}");
}

#[test]
fn the_committed_scene_field_reference_is_generated_from_the_code() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/scene-format.md");
    let page = std::fs::read_to_string(&path).unwrap();
    let table = generated_table();
    let (before, rest) = page.split_once(BEGIN).expect("docs/scene-format.md has the generated section's start marker");
    let (committed, after) = rest.split_once(END).expect("and its end marker");
    if std::env::var_os("POSEGRASP_UPDATE_DOCS").is_some() {
        std::fs::write(&path, format!("{before}{BEGIN}\n{table}\n{END}{after}")).unwrap();
    } else {
        assert!(
            committed.trim() == table.trim(),
            "docs/scene-format.md's field table is stale: run `POSEGRASP_UPDATE_DOCS=1 cargo test --test docs` and commit it"
        );
    }
}
