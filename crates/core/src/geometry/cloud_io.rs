//! Point clouds from files: PLY (ascii and binary, via ply-rs-bw), PCD (ascii and binary, via
//! pcd-rs; fields named x, y, z), XYZ / CSV / TXT (one point a line, the first three numbers,
//! separated by spaces, tabs, commas or semicolons; `#` starts a comment; one non-numeric header
//! line allowed) and OFF (its vertices). Every point must be finite and within ±10⁶ m; an empty cloud is an error.
//!
//! A PLY cloud may carry each point's noise covariance (world frame, m²) as the vertex properties
//! `cov_xx cov_xy cov_xz cov_yy cov_yz cov_zz` (the upper triangle; `posegrasp stereo` writes
//! them, [`load_cloud_with_covariance`] reads them): every vertex has all six, or none has.

use super::mesh_io::{extension, parse_off, read_ply_raw, FileError};
use nalgebra::Vector3;
use std::path::Path;

/// Reads a point cloud; the error names the file and, for text formats, the line.
pub fn load_cloud(path: &Path) -> Result<Vec<Vector3<f64>>, FileError> {
    let points = match extension(path).as_str() {
        "ply" => read_ply_raw(path)?.0,
        "pcd" => read_pcd(path)?,
        "xyz" | "csv" | "txt" | "pts" => {
            let text = std::fs::read_to_string(path).map_err(|e| FileError::io(path, e))?;
            parse_xyz(path, &text)?
        }
        "off" => {
            let text = std::fs::read_to_string(path).map_err(|e| FileError::io(path, e))?;
            parse_off(path, &text, false)?.0
        }
        ext => {
            return Err(FileError::Extension {
                path: path.into(),
                ext: ext.into(),
                allowed: "ply, pcd, xyz, csv, txt, pts, off",
            })
        }
    };
    if points.is_empty() {
        return Err(FileError::malformed(path, "the cloud has no points"));
    }
    if let Some(i) = points.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
        return Err(FileError::malformed(path, format!("point {i} has a non-finite coordinate")));
    }
    let limit = super::MAX_COORDINATE_M;
    if let Some(i) = points.iter().position(|p| p.amax() > limit) {
        return Err(FileError::malformed(
            path,
            format!(
                "point {i} ({:e}, {:e}, {:e}) lies beyond ±{limit:e} m: coordinates are metres (a wrong unit or a corrupt file?)",
                points[i].x, points[i].y, points[i].z
            ),
        ));
    }
    Ok(points)
}

/// The names of the covariance properties of a PLY vertex, upper triangle row by row.
pub const COVARIANCE_PROPERTIES: [&str; 6] = ["cov_xx", "cov_xy", "cov_xz", "cov_yy", "cov_yz", "cov_zz"];

/// A cloud's points and, when its file gives them, each point's noise covariance (m²).
pub type CloudWithNoise = (Vec<Vector3<f64>>, Option<Vec<nalgebra::Matrix3<f64>>>);

/// Reads a point cloud with each point's noise covariance when the file has one (PLY with the
/// [`COVARIANCE_PROPERTIES`]); `None` for files without. A PLY with the properties on some
/// vertices only, or with a non-finite entry, is an error naming the file and the vertex.
pub fn load_cloud_with_covariance(path: &Path) -> Result<CloudWithNoise, FileError> {
    let points = load_cloud(path)?;
    if extension(path) != "ply" {
        return Ok((points, None));
    }
    let mut f = std::fs::File::open(path).map_err(|e| FileError::io(path, e))?;
    let parser = ply_rs_bw::parser::Parser::<ply_rs_bw::ply::DefaultElement>::new();
    let ply = parser.read_ply(&mut f).map_err(|e| FileError::malformed(path, format!("PLY: {e}")))?;
    let Some(verts) = ply.payload.get("vertex") else { return Ok((points, None)) };
    let has = |v: &ply_rs_bw::ply::DefaultElement| COVARIANCE_PROPERTIES.iter().any(|k| v.contains_key(*k));
    if !verts.iter().any(has) {
        return Ok((points, None));
    }
    let mut out = Vec::with_capacity(verts.len());
    for (i, v) in verts.iter().enumerate() {
        let mut c = [0.0; 6];
        for (k, name) in COVARIANCE_PROPERTIES.iter().enumerate() {
            c[k] = match v.get(*name).and_then(super::mesh_io::ply_number) {
                Some(x) if x.is_finite() => x,
                Some(_) => return Err(FileError::malformed(path, format!("PLY: vertex {i}: {name} is not finite"))),
                None => {
                    return Err(FileError::malformed(
                        path,
                        format!("PLY: vertex {i} lacks {name} (the noise covariance is given for other vertices: give all six cov_* on every vertex, or none)"),
                    ))
                }
            };
        }
        out.push(nalgebra::Matrix3::new(c[0], c[1], c[2], c[1], c[3], c[4], c[2], c[4], c[5]));
    }
    Ok((points, Some(out)))
}

/// Writes points with their noise covariances as ASCII PLY (x, y, z and the
/// [`COVARIANCE_PROPERTIES`], doubles).
pub fn write_ply_with_covariance(
    path: &Path,
    points: &[Vector3<f64>],
    covariance: &[nalgebra::Matrix3<f64>],
) -> Result<(), FileError> {
    use std::fmt::Write;
    let mut s = format!(
        "ply\nformat ascii 1.0\ncomment posegrasp, metres; cov_*: each point's noise covariance (m^2, world frame)\nelement vertex {}\nproperty double x\nproperty double y\nproperty double z\n",
        points.len()
    );
    for name in COVARIANCE_PROPERTIES {
        let _ = writeln!(s, "property double {name}");
    }
    s.push_str("end_header\n");
    for (p, c) in points.iter().zip(covariance) {
        let _ = writeln!(
            s,
            "{} {} {} {:e} {:e} {:e} {:e} {:e} {:e}",
            p.x,
            p.y,
            p.z,
            c[(0, 0)],
            c[(0, 1)],
            c[(0, 2)],
            c[(1, 1)],
            c[(1, 2)],
            c[(2, 2)]
        );
    }
    std::fs::write(path, s).map_err(|e| FileError::io(path, e))
}

/// Parses XYZ/CSV text.
pub fn parse_xyz(path: &Path, text: &str) -> Result<Vec<Vector3<f64>>, FileError> {
    let mut out = Vec::new();
    let mut seen_data = false;
    for (i, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let toks: Vec<&str> =
            line.split(|c: char| c == ',' || c == ';' || c.is_whitespace()).filter(|t| !t.is_empty()).collect();
        let nums: Result<Vec<f64>, _> = toks.iter().take(3).map(|t| t.parse::<f64>()).collect();
        match nums {
            Ok(v) if v.len() == 3 => {
                if !v.iter().all(|c| c.is_finite()) {
                    return Err(FileError::malformed(
                        path,
                        format!("line {}: non-finite coordinate in {line:?}", i + 1),
                    ));
                }
                out.push(Vector3::new(v[0], v[1], v[2]));
                seen_data = true;
            }
            _ if !seen_data
                && out.is_empty()
                && toks.iter().any(|t| t.parse::<f64>().is_err())
                && i == first_content_line(text) =>
            {
                // A header such as "x,y,z".
            }
            _ => {
                return Err(FileError::malformed(
                    path,
                    format!("line {}: expected three numbers x y z, found {line:?}", i + 1),
                ));
            }
        }
    }
    Ok(out)
}

fn first_content_line(text: &str) -> usize {
    text.lines().position(|l| !l.split('#').next().unwrap_or("").trim().is_empty()).unwrap_or(0)
}

fn read_pcd(path: &Path) -> Result<Vec<Vector3<f64>>, FileError> {
    use pcd_rs::Field;
    let bytes = std::fs::read(path).map_err(|e| FileError::io(path, e))?;
    let reader = pcd_rs::DynReader::from_reader(std::io::Cursor::new(bytes))
        .map_err(|e| FileError::malformed(path, format!("PCD header: {e}")))?;
    let names: Vec<String> = reader.meta().field_defs.iter().map(|f| f.name.to_ascii_lowercase()).collect();
    let find = |n: &str| names.iter().position(|x| x == n);
    let (Some(ix), Some(iy), Some(iz)) = (find("x"), find("y"), find("z")) else {
        return Err(FileError::malformed(path, format!("PCD: fields x, y, z are required, found {names:?}")));
    };
    let scalar = |f: &Field| -> Option<f64> {
        Some(match f {
            Field::F32(v) => *v.first()? as f64,
            Field::F64(v) => *v.first()?,
            Field::I8(v) => *v.first()? as f64,
            Field::I16(v) => *v.first()? as f64,
            Field::I32(v) => *v.first()? as f64,
            Field::U8(v) => *v.first()? as f64,
            Field::U16(v) => *v.first()? as f64,
            Field::U32(v) => *v.first()? as f64,
        })
    };
    let mut out = Vec::new();
    for (i, rec) in reader.enumerate() {
        let rec = rec.map_err(|e| FileError::malformed(path, format!("PCD: point {i}: {e}")))?;
        let get = |k: usize| rec.0.get(k).and_then(scalar);
        match (get(ix), get(iy), get(iz)) {
            (Some(x), Some(y), Some(z)) => {
                // PCL marks invalid points with NaN; they are dropped, not errors.
                if x.is_nan() || y.is_nan() || z.is_nan() {
                    continue;
                }
                out.push(Vector3::new(x, y, z));
            }
            _ => return Err(FileError::malformed(path, format!("PCD: point {i} lacks x, y, z"))),
        }
    }
    Ok(out)
}

/// Writes points as XYZ text.
pub fn write_xyz(path: &Path, points: &[Vector3<f64>]) -> Result<(), FileError> {
    use std::fmt::Write;
    let mut s = String::from("# x y z (metres)\n");
    for p in points {
        let _ = writeln!(s, "{} {} {}", p.x, p.y, p.z);
    }
    std::fs::write(path, s).map_err(|e| FileError::io(path, e))
}

/// Writes points as ASCII PLY (double-precision x, y, z).
pub fn write_ply(path: &Path, points: &[Vector3<f64>]) -> Result<(), FileError> {
    use std::fmt::Write;
    let mut s = format!(
        "ply\nformat ascii 1.0\ncomment posegrasp, metres\nelement vertex {}\nproperty double x\nproperty double y\nproperty double z\nend_header\n",
        points.len()
    );
    for p in points {
        let _ = writeln!(s, "{} {} {}", p.x, p.y, p.z);
    }
    std::fs::write(path, s).map_err(|e| FileError::io(path, e))
}
