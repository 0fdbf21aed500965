//! Where a URDF's meshes are found.
//!
//! Mesh URIs are resolved as pybullet, yourdfpy and urdf-viz do ([`MeshSearch`]):
//! `package://NAME/PATH` is looked up (1) under each `--package-path` root as `ROOT/NAME/PATH`,
//! and as `ROOT/PATH` when the root is itself the package (its directory is named `NAME` or its
//! `package.xml` says so); (2) under each `ROS_PACKAGE_PATH` root the same way and under each
//! `AMENT_PREFIX_PATH` prefix as `PREFIX/share/NAME/PATH` (ROS 1 and ROS 2); (3) in the URDF's own
//! directory and each of its parents as `DIR/NAME/PATH` and `DIR/PATH`. `file://` URIs and absolute
//! paths are taken as they are, other relative paths against the URDF's directory. A mesh found
//! nowhere is an error naming the link and listing every place tried.

use std::path::{Path, PathBuf};

/// Where `package://` mesh URIs are looked for (see the module docs for the order).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MeshSearch {
    /// Roots given by the user (`--package-path`), searched first.
    pub package_path: Vec<PathBuf>,
    /// `ROS_PACKAGE_PATH` entries (ROS 1): roots holding package directories.
    pub ros_package_path: Vec<PathBuf>,
    /// `AMENT_PREFIX_PATH` entries (ROS 2): install prefixes holding `share/NAME`.
    pub ament_prefix_path: Vec<PathBuf>,
}

impl MeshSearch {
    /// `package_path` first, then `ROS_PACKAGE_PATH` and `AMENT_PREFIX_PATH` from the environment.
    pub fn from_env(package_path: &[PathBuf]) -> Self {
        let split = |var: &str| std::env::var_os(var).map(|v| std::env::split_paths(&v).collect()).unwrap_or_default();
        Self {
            package_path: package_path.to_vec(),
            ros_package_path: split("ROS_PACKAGE_PATH"),
            ament_prefix_path: split("AMENT_PREFIX_PATH"),
        }
    }

    /// Every candidate file for `package://pkg/rel`, in search order, for a URDF in `dir`.
    pub fn candidates(&self, pkg: &str, rel: &str, dir: &Path) -> Vec<PathBuf> {
        let mut out = Vec::new();
        let root = |out: &mut Vec<PathBuf>, r: &Path| {
            out.push(r.join(pkg).join(rel));
            if is_package_dir(r, pkg) {
                out.push(r.join(rel));
            }
        };
        for r in self.package_path.iter().chain(&self.ros_package_path) {
            root(&mut out, r);
        }
        for p in &self.ament_prefix_path {
            out.push(p.join("share").join(pkg).join(rel));
        }
        let dir = if dir.as_os_str().is_empty() { Path::new(".") } else { dir };
        let start = dir.canonicalize().unwrap_or_else(|_| dir.to_path_buf());
        for a in start.ancestors() {
            out.push(a.join(pkg).join(rel));
            out.push(a.join(rel));
        }
        out
    }

    /// Resolves a mesh URI of a URDF in `dir` to an existing file of a supported format.
    pub fn resolve(&self, uri: &str, dir: &Path) -> Result<PathBuf, String> {
        let path = if let Some(rest) = uri.strip_prefix("package://") {
            let (pkg, rel) = rest.split_once('/').ok_or_else(|| "has no path after the package name".to_string())?;
            let tried = self.candidates(pkg, rel, dir);
            match tried.iter().find(|p| p.is_file()) {
                Some(p) => p.clone(),
                None => {
                    return Err(format!(
                        "not found: package `{pkg}`, file `{rel}`; tried {} (add a root with --package-path, ROS_PACKAGE_PATH or AMENT_PREFIX_PATH)",
                        tried.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", ")
                    ))
                }
            }
        } else if let Some(rest) = uri.strip_prefix("file://") {
            PathBuf::from(rest)
        } else {
            dir.join(uri)
        };
        if !path.is_file() {
            return Err(format!("not found at {}", path.display()));
        }
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
        if !["stl", "obj", "dae", "ply", "off"].contains(&ext.as_str()) {
            return Err(format!("has the unsupported extension {ext:?} (stl, obj, dae, ply, off)"));
        }
        Ok(path)
    }
}

/// Whether `dir` is the package `name` itself: named so, or its `package.xml` says so.
fn is_package_dir(dir: &Path, name: &str) -> bool {
    dir.file_name().is_some_and(|n| n == name)
        || std::fs::read_to_string(dir.join("package.xml")).is_ok_and(|x| x.contains(&format!("<name>{name}</name>")))
}
