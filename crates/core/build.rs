//! Extracts the doc comment of every field of the scene format (`SceneFile` and the structs its
//! fields hold, found by type name in `src/`) into `$OUT_DIR/field_docs.rs`, a table from the
//! dotted field path (`filter.iterations`) to its doc, for the workbench's tooltips and the
//! generated scene-format page, and one to its Rust type as written (`Option<f64>`: the
//! workbench's widget for an optional field); and sets `POSEGRASP_ROOT`, the repository's folder (the bundled
//! assets, scenes and test data), for `posegrasp_core::ROOT`.

use std::collections::BTreeMap;
use std::path::Path;

struct Field {
    name: String,
    /// The innermost named type (the struct its fields are found in).
    ty: String,
    /// The type as written (`Option<[f64; 3]>`).
    written: String,
    doc: String,
}

fn doc_of(attrs: &[syn::Attribute]) -> String {
    let mut lines = Vec::new();
    for a in attrs {
        if let syn::Meta::NameValue(nv) = &a.meta {
            if nv.path.is_ident("doc") {
                if let syn::Expr::Lit(syn::ExprLit { lit: syn::Lit::Str(s), .. }) = &nv.value {
                    lines.push(s.value().trim().to_string());
                }
            }
        }
    }
    lines.join(" ").trim().to_string()
}

/// The innermost named type: `Option<Vec<FooParams>>` → `FooParams`.
fn inner_type(ty: &syn::Type) -> String {
    if let syn::Type::Path(p) = ty {
        if let Some(seg) = p.path.segments.last() {
            if let syn::PathArguments::AngleBracketed(args) = &seg.arguments {
                if let Some(syn::GenericArgument::Type(t)) = args.args.first() {
                    if ["Option", "Vec", "Box", "Arc"].contains(&seg.ident.to_string().as_str()) {
                        return inner_type(t);
                    }
                }
            }
            return seg.ident.to_string();
        }
    }
    String::new()
}

/// A type as written (`Option<[f64; 3]>`, `Vec<Turn>`; lifetimes and const arguments left out).
fn written(ty: &syn::Type) -> String {
    match ty {
        syn::Type::Path(p) => p
            .path
            .segments
            .iter()
            .map(|seg| {
                let args = match &seg.arguments {
                    syn::PathArguments::AngleBracketed(a) => {
                        let inner: Vec<String> = a
                            .args
                            .iter()
                            .filter_map(|g| match g {
                                syn::GenericArgument::Type(t) => Some(written(t)),
                                _ => None,
                            })
                            .collect();
                        format!("<{}>", inner.join(", "))
                    }
                    _ => String::new(),
                };
                format!("{}{args}", seg.ident)
            })
            .collect::<Vec<_>>()
            .join("::"),
        syn::Type::Array(a) => {
            let n = match &a.len {
                syn::Expr::Lit(syn::ExprLit { lit: syn::Lit::Int(i), .. }) => i.base10_digits().to_string(),
                _ => "_".to_string(),
            };
            format!("[{}; {n}]", written(&a.elem))
        }
        syn::Type::Tuple(t) => format!("({})", t.elems.iter().map(written).collect::<Vec<_>>().join(", ")),
        _ => "_".to_string(),
    }
}

fn visit(dir: &Path, structs: &mut BTreeMap<String, Vec<Field>>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    let mut paths: Vec<_> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
    paths.sort();
    for p in paths {
        if p.is_dir() {
            visit(&p, structs);
        } else if p.extension().is_some_and(|e| e == "rs") {
            println!("cargo:rerun-if-changed={}", p.display());
            let Ok(text) = std::fs::read_to_string(&p) else { continue };
            let Ok(file) = syn::parse_file(&text) else { continue };
            for item in file.items {
                if let syn::Item::Struct(s) = item {
                    if let syn::Fields::Named(named) = &s.fields {
                        let fields = named
                            .named
                            .iter()
                            .filter_map(|f| {
                                Some(Field {
                                    name: f.ident.as_ref()?.to_string(),
                                    ty: inner_type(&f.ty),
                                    written: written(&f.ty),
                                    doc: doc_of(&f.attrs),
                                })
                            })
                            .collect();
                        structs.entry(s.ident.to_string()).or_insert(fields);
                    }
                }
            }
        }
    }
}

fn walk(
    structs: &BTreeMap<String, Vec<Field>>,
    ty: &str,
    prefix: &str,
    depth: usize,
    out: &mut Vec<(String, String, String)>,
) {
    let Some(fields) = structs.get(ty) else { return };
    if depth > 6 {
        return;
    }
    for f in fields {
        let path = if prefix.is_empty() { f.name.clone() } else { format!("{prefix}.{}", f.name) };
        // Every field, documented or not: a test fails on one without a doc comment.
        out.push((path.clone(), f.doc.clone(), f.written.clone()));
        walk(structs, &f.ty, &path, depth + 1, out);
    }
}

fn main() {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    let root = manifest.join("../..");
    let root = root.canonicalize().unwrap_or(root);
    println!("cargo:rustc-env=POSEGRASP_ROOT={}", root.display());
    let src = manifest.join("src");
    println!("cargo:rerun-if-changed=src");
    let mut structs = BTreeMap::new();
    visit(&src, &mut structs);
    let mut docs = Vec::new();
    walk(&structs, "SceneFile", "", 0, &mut docs);
    let mut code = String::from("/// Doc comment of each scene-file field, by dotted path (generated by build.rs).\npub const FIELD_DOCS: &[(&str, &str)] = &[\n");
    for (path, doc, _) in &docs {
        code.push_str(&format!("    ({path:?}, {doc:?}),\n"));
    }
    code.push_str("];\n");
    code.push_str("/// The Rust type of each scene-file field as written, by dotted path (generated by build.rs).\npub const FIELD_TYPES: &[(&str, &str)] = &[\n");
    for (path, _, ty) in &docs {
        code.push_str(&format!("    ({path:?}, {ty:?}),\n"));
    }
    code.push_str("];\n");
    let out = Path::new(&std::env::var("OUT_DIR").expect("cargo sets OUT_DIR")).join("field_docs.rs");
    std::fs::write(out, code).expect("OUT_DIR is writable");
}
