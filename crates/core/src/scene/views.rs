//! `[[views]]`: the measurement sets beside the `[cameras]` view (view 0).
//!
//! A further view is either the scene's stereo rig moved to another pose (`position`, with
//! `look_at` and `up` defaulting to `[cameras]`'s), simulated with the same `[sensor]` — its
//! points carry the rig's triangulation of `sensor.pixel_noise_px` — or a recorded cloud file
//! (`cloud`) with its unit (`cloud_scale`), its noise (a PLY's covariances, else
//! `noise_sigma_m`, else the filter's common σ) and the sensor position it was seen from
//! (`viewpoint`; none for touch: no visible-surface constraint). The filter weighs every set
//! in one likelihood ([`crate::estimation::scaling_series::scaling_series_sets`]).

use crate::params::ParamError;
use crate::perception::StereoRig;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// One further measurement set of the scene (`[[views]]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct ViewSpec {
    /// The rig moved here: the midpoint between the optical centres (world, m), for a
    /// simulated view with the scene's cameras and sensor. Give this or `cloud`.
    pub position: Option<[f64; 3]>,
    /// Point the moved rig looks at (world, m); default: `cameras.look_at`.
    pub look_at: Option<[f64; 3]>,
    /// World direction that appears up in the moved rig's images, a direction; default:
    /// `cameras.up`.
    pub up: Option<[f64; 3]>,
    /// A recorded cloud file (ply, pcd, xyz, csv, txt, off; relative to the scene) instead of a
    /// simulated view. A PLY's `cov_*` vertex properties give each point's noise.
    pub cloud: Option<String>,
    /// Where the cloud's sensor was (world, m), for the visible-surface constraint; unset for
    /// touch (contacts constrain the pose from every side).
    pub viewpoint: Option<[f64; 3]>,
    /// The factor that takes the cloud file's coordinates to metres (e.g. 0.001 for mm).
    pub cloud_scale: Option<f64>,
    /// Standard deviation (m) of each point of a cloud without covariances; default: the
    /// filter's `noise_sigma_m`.
    pub noise_sigma_m: Option<f64>,
}

/// A further view, validated and resolved.
#[derive(Debug, Clone, PartialEq)]
pub enum SceneView {
    /// The scene's rig at another pose, simulated.
    Simulated { rig: StereoRig },
    /// A recorded cloud.
    Cloud { path: PathBuf, viewpoint: Option<Vector3<f64>>, scale: f64, sigma_m: Option<f64> },
}

impl SceneView {
    /// The sensor position (world), `None` for touch.
    pub fn viewpoint(&self) -> Option<Vector3<f64>> {
        match self {
            Self::Simulated { rig } => Some(rig.viewpoint()),
            Self::Cloud { viewpoint, .. } => *viewpoint,
        }
    }
}

/// Whether `p` (world) lies inside `model` at `pose`.
fn inside(model: &crate::geometry::ObjectModel, pose: &crate::math::Pose, p: &Vector3<f64>) -> bool {
    let local = pose.inverse_transform_point(&nalgebra::Point3::from(*p)).coords;
    model.signed_distance_value(&local) < 0.0
}

/// Checks a moved rig's pose: finite, above the table, outside the object (at its true pose).
pub fn check_rig_position(
    field: &str,
    position: &Vector3<f64>,
    table_top: Option<f64>,
    model: &crate::geometry::ObjectModel,
    true_pose: &crate::math::Pose,
) -> Result<(), ParamError> {
    if !position.iter().all(|c| c.is_finite()) {
        return Err(ParamError::new(field, format!("{:?}", position.as_slice()), "finite coordinates (m)"));
    }
    if let Some(z) = table_top {
        if position.z <= z {
            return Err(ParamError::new(
                field,
                format!("{:?}", position.as_slice()),
                format!("a camera above the table top (z > {z} m): the table hides the object from below"),
            ));
        }
    }
    if inside(model, true_pose, position) {
        return Err(ParamError::new(field, format!("{:?}", position.as_slice()), "a camera outside the object"));
    }
    Ok(())
}

/// The scene's rig moved to `position`, looking at `look_at` with `up`.
pub fn moved_rig(
    base: &super::CameraSpec,
    field: &str,
    position: Vector3<f64>,
    look_at: Vector3<f64>,
    up: Vector3<f64>,
) -> Result<StereoRig, ParamError> {
    StereoRig::looking_at(base.intrinsics, position, look_at, up, base.baseline).ok_or_else(|| {
        ParamError::new(
            field,
            format!("{:?} looking at {:?}", position.as_slice(), look_at.as_slice()),
            "a look_at distinct from the position and a viewing direction not along up",
        )
    })
}

/// Validates and resolves `[[views]]` (relative cloud paths against `dir`).
pub fn resolve_views(
    file: &super::SceneFile,
    dir: &Path,
    model: &crate::geometry::ObjectModel,
    true_pose: &crate::math::Pose,
) -> Result<Vec<SceneView>, ParamError> {
    file.views.iter().enumerate().map(|(k, v)| resolve_view(file, k, v, dir, model, true_pose)).collect()
}

/// Validates and resolves view `k` of `[[views]]`, `v` (its errors name `views[k]`).
pub fn resolve_view(
    file: &super::SceneFile,
    k: usize,
    v: &ViewSpec,
    dir: &Path,
    model: &crate::geometry::ObjectModel,
    true_pose: &crate::math::Pose,
) -> Result<SceneView, ParamError> {
    let table_top = file.table.enabled.then_some(file.table.top_z);
    let field = |name: &str| format!("views[{k}].{name}");
    let finite = |name: &str, x: &Option<[f64; 3]>| match x {
        Some(x) if !x.iter().all(|c| c.is_finite()) => {
            Err(ParamError::new(field(name), format!("{x:?}"), "finite coordinates"))
        }
        _ => Ok(()),
    };
    finite("look_at", &v.look_at)?;
    finite("up", &v.up)?;
    finite("viewpoint", &v.viewpoint)?;
    match (&v.position, &v.cloud) {
        (Some(p), None) => {
            for (name, set) in [("viewpoint", v.viewpoint.is_some()), ("cloud_scale", v.cloud_scale.is_some())] {
                if set {
                    return Err(ParamError::new(
                        field(name),
                        "set",
                        "unset for a simulated view (it is a cloud file's field)",
                    ));
                }
            }
            if v.noise_sigma_m.is_some() {
                return Err(ParamError::new(
                    field("noise_sigma_m"),
                    "set",
                    "unset for a simulated view (its noise is sensor.pixel_noise_px through the rig)",
                ));
            }
            let p = Vector3::from(*p);
            check_rig_position(&field("position"), &p, table_top, model, true_pose)?;
            let look = Vector3::from(v.look_at.unwrap_or(file.cameras.look_at));
            let up = Vector3::from(v.up.unwrap_or(file.cameras.up));
            Ok(SceneView::Simulated { rig: moved_rig(&file.cameras, &field("position"), p, look, up)? })
        }
        (None, Some(c)) => {
            if v.look_at.is_some() || v.up.is_some() {
                return Err(ParamError::new(
                    field("look_at"),
                    "set",
                    "unset for a cloud file (give its sensor position as viewpoint)",
                ));
            }
            let scale = v.cloud_scale.unwrap_or(1.0);
            crate::params::in_range_open_low(&field("cloud_scale"), scale, 0.0, 1e6)?;
            if let Some(s) = v.noise_sigma_m {
                crate::params::in_range(
                    &field("noise_sigma_m"),
                    s,
                    crate::estimation::scaling_series::MIN_SIGMA_M,
                    1.0,
                )?;
            }
            Ok(SceneView::Cloud {
                path: dir.join(c),
                viewpoint: v.viewpoint.map(Vector3::from),
                scale,
                sigma_m: v.noise_sigma_m,
            })
        }
        (Some(_), Some(_)) => Err(ParamError::new(
            field("position"),
            "set with cloud",
            "either position (a simulated view) or cloud (a recorded one), not both",
        )),
        (None, None) => Err(ParamError::new(
            field("position"),
            "unset",
            "position (a simulated view) or cloud (a recorded cloud file)",
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::SceneFile;

    fn file(views: &str) -> SceneFile {
        toml::from_str(&format!("{}{views}", SceneFile::MINIMAL)).unwrap()
    }

    fn resolve(views: &str) -> Result<Vec<SceneView>, ParamError> {
        let f = file(views);
        let model = crate::scene::build_model(&f.object, Path::new(".")).unwrap();
        let pose = crate::math::pose(Vector3::from(f.object.position), nalgebra::UnitQuaternion::identity());
        resolve_views(&f, Path::new("/scenes"), &model, &pose)
    }

    #[test]
    fn a_moved_rig_and_a_cloud_resolve_and_bad_views_name_their_field() {
        let v = resolve("[[views]]\nposition = [0.3, 0.3, 0.3]\n[[views]]\ncloud = \"touch.ply\"\n").unwrap();
        match &v[0] {
            SceneView::Simulated { rig } => assert!((rig.viewpoint() - Vector3::new(0.3, 0.3, 0.3)).norm() < 1e-12),
            other => panic!("{other:?}"),
        }
        assert_eq!(
            v[1],
            SceneView::Cloud { path: PathBuf::from("/scenes/touch.ply"), viewpoint: None, scale: 1.0, sigma_m: None }
        );
        for (views, field, says) in [
            ("[[views]]\nposition = [0.3, 0.0, -0.1]\n", "views[0].position", "above the table"),
            ("[[views]]\nposition = [0.3, 0.0, 0.05]\n", "views[0].position", "outside the object"),
            ("[[views]]\nposition = [0.3, 0.0, 0.3]\nlook_at = [0.3, 0.0, 0.3]\n", "views[0].position", "distinct"),
            ("[[views]]\nlook_at = [0.3, 0.0, 0.3]\n", "views[0].position", "position"),
            ("[[views]]\ncloud = \"a.ply\"\nnoise_sigma_m = 0.0\n", "views[0].noise_sigma_m", "0.000001"),
            ("[[views]]\nposition = [0.0, 0.0, 0.3]\ncloud = \"a.ply\"\n", "views[0].position", "not both"),
        ] {
            let e = resolve(views).unwrap_err();
            assert_eq!(e.field, field, "{views}");
            assert!(e.to_string().contains(says), "{views}: {e}");
        }
    }
}
