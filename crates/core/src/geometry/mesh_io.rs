//! Triangle meshes from OBJ (tobj), STL ascii/binary (stl_io), PLY ascii/binary (ply-rs-bw) and
//! OFF (read here: a plain text format). Polygons are fan-triangulated. Units are taken as they are
//! in the file, multiplied by `scale`.

use super::mesh::TriMesh;
use nalgebra::Vector3;
use std::path::{Path, PathBuf};

/// Vertices and triangles as read from a file, before validation.
pub(crate) type RawMesh = (Vec<Vector3<f64>>, Vec<[u32; 3]>);

/// Why a mesh or point file could not be read. Every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum FileError {
    #[error("{path}: cannot read")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("{path}: unsupported file extension {ext:?} (allowed: {allowed})")]
    Extension { path: PathBuf, ext: String, allowed: &'static str },
    #[error("{path}: {detail}")]
    Malformed { path: PathBuf, detail: String },
}

impl FileError {
    pub(crate) fn malformed(path: &Path, detail: impl Into<String>) -> Self {
        FileError::Malformed { path: path.to_path_buf(), detail: detail.into() }
    }
    pub(crate) fn io(path: &Path, source: std::io::Error) -> Self {
        FileError::Io { path: path.to_path_buf(), source }
    }
}

pub(crate) fn extension(path: &Path) -> String {
    path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase()
}

/// Reads a triangle mesh (`.obj`, `.stl`, `.ply`, `.off`, `.dae`), scaling coordinates by `scale`
/// (COLLADA files are also scaled by their own `<unit meter>`).
pub fn load_mesh(path: &Path, scale: f64) -> Result<TriMesh, FileError> {
    let (vertices, triangles) = match extension(path).as_str() {
        "obj" => read_obj(path)?,
        "stl" => read_stl(path)?,
        "ply" => read_ply_raw(path)?,
        "off" => read_off(path)?,
        "dae" => read_dae(path)?,
        ext => {
            return Err(FileError::Extension { path: path.into(), ext: ext.into(), allowed: "obj, stl, ply, off, dae" })
        }
    };
    let vertices = vertices.into_iter().map(|v| v * scale).collect();
    TriMesh::new(vertices, triangles).map_err(|e| FileError::malformed(path, e.to_string()))
}

fn read_obj(path: &Path) -> Result<RawMesh, FileError> {
    if !path.exists() {
        return Err(FileError::io(path, std::io::Error::new(std::io::ErrorKind::NotFound, "no such file")));
    }
    let opts = tobj::LoadOptions { triangulate: true, single_index: false, ..Default::default() };
    let (models, _) = tobj::load_obj(path, &opts).map_err(|e| FileError::malformed(path, format!("OBJ: {e}")))?;
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for m in models {
        let base = vertices.len() as u32;
        let pos = &m.mesh.positions;
        for c in pos.chunks_exact(3) {
            vertices.push(Vector3::new(c[0] as f64, c[1] as f64, c[2] as f64));
        }
        for t in m.mesh.indices.chunks_exact(3) {
            triangles.push([base + t[0], base + t[1], base + t[2]]);
        }
    }
    Ok((vertices, triangles))
}

/// COLLADA (as URDFs from ROS often use) through mesh-loader: every mesh of the document, merged,
/// in metres.
fn read_dae(path: &Path) -> Result<RawMesh, FileError> {
    let bytes = std::fs::read(path).map_err(|e| FileError::io(path, e))?;
    let scene =
        mesh_loader::collada::from_slice(&bytes).map_err(|e| FileError::malformed(path, format!("COLLADA: {e}")))?;
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for m in scene.meshes {
        let base = vertices.len() as u32;
        vertices.extend(m.vertices.iter().map(|v| Vector3::new(v[0] as f64, v[1] as f64, v[2] as f64)));
        triangles.extend(m.faces.iter().map(|f| f.map(|i| base + i)));
    }
    if triangles.is_empty() {
        return Err(FileError::malformed(path, "COLLADA: no triangles".to_string()));
    }
    Ok((vertices, triangles))
}

fn read_stl(path: &Path) -> Result<RawMesh, FileError> {
    let mut f = std::fs::File::open(path).map_err(|e| FileError::io(path, e))?;
    let mesh = stl_io::read_stl(&mut f).map_err(|e| FileError::malformed(path, format!("STL: {e}")))?;
    let vertices = mesh.vertices.iter().map(|v| Vector3::new(v[0] as f64, v[1] as f64, v[2] as f64)).collect();
    let triangles = mesh.faces.iter().map(|f| f.vertices.map(|i| i as u32)).collect();
    Ok((vertices, triangles))
}

fn fan(poly: &[u32], out: &mut Vec<[u32; 3]>) {
    for k in 1..poly.len().saturating_sub(1) {
        out.push([poly[0], poly[k], poly[k + 1]]);
    }
}

/// Reads an OFF file: `OFF`, counts, vertices, then faces (`n i₁ … iₙ`).
pub(crate) fn parse_off(path: &Path, text: &str, want_faces: bool) -> Result<RawMesh, FileError> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.split('#').next().unwrap_or("").trim()))
        .filter(|(_, l)| !l.is_empty());
    let (ln, header) = lines.next().ok_or_else(|| FileError::malformed(path, "empty file (expected an OFF header)"))?;
    let mut rest_of_header = header;
    if let Some(r) = header.strip_prefix("OFF") {
        rest_of_header = r.trim();
    } else if !header.chars().next().is_some_and(|c| c.is_ascii_digit()) {
        return Err(FileError::malformed(path, format!("line {ln}: expected the OFF header, found {header:?}")));
    }
    let counts_line = if rest_of_header.is_empty() {
        lines.next().ok_or_else(|| FileError::malformed(path, "missing the vertex/face count line"))?
    } else {
        (ln, rest_of_header)
    };
    let counts: Vec<usize> =
        counts_line.1.split_whitespace().map(|t| t.parse::<usize>()).collect::<Result<_, _>>().map_err(|_| {
            FileError::malformed(path, format!("line {}: bad counts {:?}", counts_line.0, counts_line.1))
        })?;
    if counts.len() < 2 {
        return Err(FileError::malformed(path, format!("line {}: expected vertex and face counts", counts_line.0)));
    }
    let (nv, nf) = (counts[0], counts[1]);
    let mut vertices = Vec::with_capacity(nv);
    for _ in 0..nv {
        let (ln, l) = lines.next().ok_or_else(|| {
            FileError::malformed(path, format!("expected {nv} vertices, file ends after {}", vertices.len()))
        })?;
        let v: Vec<f64> = l
            .split_whitespace()
            .take(3)
            .map(|t| t.parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|_| FileError::malformed(path, format!("line {ln}: bad vertex {l:?}")))?;
        if v.len() < 3 || !v.iter().all(|c| c.is_finite()) {
            return Err(FileError::malformed(
                path,
                format!("line {ln}: a vertex needs three finite coordinates, found {l:?}"),
            ));
        }
        vertices.push(Vector3::new(v[0], v[1], v[2]));
    }
    let mut triangles = Vec::new();
    if want_faces {
        for f in 0..nf {
            let (ln, l) = lines
                .next()
                .ok_or_else(|| FileError::malformed(path, format!("expected {nf} faces, file ends after {f}")))?;
            let ids: Vec<u32> = l
                .split_whitespace()
                .map(|t| t.parse::<u32>())
                .collect::<Result<_, _>>()
                .map_err(|_| FileError::malformed(path, format!("line {ln}: bad face {l:?}")))?;
            let n = *ids.first().unwrap_or(&0) as usize;
            if n < 3 || ids.len() < n + 1 {
                return Err(FileError::malformed(
                    path,
                    format!("line {ln}: a face needs a count ≥ 3 and that many indices, found {l:?}"),
                ));
            }
            fan(&ids[1..=n], &mut triangles);
        }
    }
    Ok((vertices, triangles))
}

fn read_off(path: &Path) -> Result<RawMesh, FileError> {
    let text = std::fs::read_to_string(path).map_err(|e| FileError::io(path, e))?;
    parse_off(path, &text, true)
}

pub(crate) fn ply_number(p: &ply_rs_bw::ply::Property) -> Option<f64> {
    use ply_rs_bw::ply::Property as P;
    Some(match p {
        P::Char(v) => *v as f64,
        P::UChar(v) => *v as f64,
        P::Short(v) => *v as f64,
        P::UShort(v) => *v as f64,
        P::Int(v) => *v as f64,
        P::UInt(v) => *v as f64,
        P::Float(v) => *v as f64,
        P::Double(v) => *v,
        _ => return None,
    })
}

fn ply_index_list(p: &ply_rs_bw::ply::Property) -> Option<Vec<u32>> {
    use ply_rs_bw::ply::Property as P;
    let conv = |v: Vec<i64>| v.into_iter().map(|x| u32::try_from(x).ok()).collect::<Option<Vec<u32>>>();
    match p {
        P::ListChar(v) => conv(v.iter().map(|&x| x as i64).collect()),
        P::ListUChar(v) => conv(v.iter().map(|&x| x as i64).collect()),
        P::ListShort(v) => conv(v.iter().map(|&x| x as i64).collect()),
        P::ListUShort(v) => conv(v.iter().map(|&x| x as i64).collect()),
        P::ListInt(v) => conv(v.iter().map(|&x| x as i64).collect()),
        P::ListUInt(v) => conv(v.iter().map(|&x| x as i64).collect()),
        _ => None,
    }
}

/// Vertices (and faces when present) of a PLY file, ascii or binary.
pub(crate) fn read_ply_raw(path: &Path) -> Result<RawMesh, FileError> {
    let mut f = std::fs::File::open(path).map_err(|e| FileError::io(path, e))?;
    let parser = ply_rs_bw::parser::Parser::<ply_rs_bw::ply::DefaultElement>::new();
    let ply = parser.read_ply(&mut f).map_err(|e| FileError::malformed(path, format!("PLY: {e}")))?;
    let verts = ply.payload.get("vertex").ok_or_else(|| FileError::malformed(path, "PLY: no `vertex` element"))?;
    let mut vertices = Vec::with_capacity(verts.len());
    for (i, v) in verts.iter().enumerate() {
        let c = |k: &str| v.get(k).and_then(ply_number);
        match (c("x"), c("y"), c("z")) {
            (Some(x), Some(y), Some(z)) if x.is_finite() && y.is_finite() && z.is_finite() => {
                vertices.push(Vector3::new(x, y, z))
            }
            _ => return Err(FileError::malformed(path, format!("PLY: vertex {i} lacks finite x, y, z"))),
        }
    }
    let mut triangles = Vec::new();
    if let Some(faces) = ply.payload.get("face") {
        for (i, f) in faces.iter().enumerate() {
            let list = f
                .get("vertex_indices")
                .or_else(|| f.get("vertex_index"))
                .and_then(ply_index_list)
                .ok_or_else(|| FileError::malformed(path, format!("PLY: face {i} lacks a vertex_indices list")))?;
            if list.len() < 3 {
                return Err(FileError::malformed(path, format!("PLY: face {i} has fewer than 3 vertices")));
            }
            fan(&list, &mut triangles);
        }
    }
    Ok((vertices, triangles))
}

/// Writes a mesh as Wavefront OBJ (used to export models and by tests).
pub fn write_obj(path: &Path, mesh: &TriMesh) -> Result<(), FileError> {
    use std::fmt::Write;
    let mut s = String::new();
    for v in &mesh.vertices {
        let _ = writeln!(s, "v {} {} {}", v.x, v.y, v.z);
    }
    for t in &mesh.triangles {
        let _ = writeln!(s, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    std::fs::write(path, s).map_err(|e| FileError::io(path, e))
}
