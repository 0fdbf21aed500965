//! A scene's drawable geometry, tessellated once: the object model, its feature edges, the
//! table, every robot link's `<visual>` elements, the open hand and the unit shapes the views
//! scale (cube, spheres, frame); and the instances that place them.

use crate::math::Pose;
use crate::render::camera::model_matrix;
use crate::render::context::RenderError;
use crate::render::geometry::{frame_lines, MeshData};
use crate::render::gpu::MeshInstance;
use crate::render::renderer::MeshBatch;
use crate::render::srgb;
use crate::scene::Scene;
use nalgebra::Vector3;
use std::sync::Arc;

/// A scene's drawable geometry, tessellated once.
pub struct SceneGraphics {
    pub(super) object: Arc<MeshData>,
    /// The object's feature edges (white; tinted per instance).
    pub(super) wire: Arc<Vec<crate::render::gpu::LineVertex>>,
    pub(super) table: Option<(Arc<MeshData>, Pose)>,
    /// Per robot link, its visuals (link frame).
    pub(super) links: Vec<Option<Arc<MeshData>>>,
    /// The open hand in the palm frame.
    pub(super) hand: Arc<MeshData>,
    pub(super) texture: Option<([f64; 3], [f64; 3])>,
    pub(super) object_radius: f64,
    /// Unit shapes drawn scaled: a cube of side 1 (axis bars), spheres for the ellipsoid and the
    /// path's beads, and a white frame (particles).
    pub(super) cube: Arc<MeshData>,
    pub(super) sphere: Arc<MeshData>,
    pub(super) bead: Arc<MeshData>,
    pub(super) frame: Arc<Vec<crate::render::gpu::LineVertex>>,
}

pub(super) const TABLE: (u8, u8, u8) = (170, 170, 166);
pub(super) const ROBOT: (u8, u8, u8) = (200, 204, 212);
pub(super) const OBJECT: (u8, u8, u8) = (226, 214, 190);

/// An untextured instance at `pose`, scaled per axis.
pub(super) fn scaled_inst(pose: &Pose, scale: Vector3<f64>, colour: [f32; 4]) -> MeshInstance {
    MeshInstance { model: model_matrix(pose, scale), colour, tex_min: [0.0; 4], tex_max: [0.0; 4] }
}

pub(super) fn inst(pose: &Pose, colour: [f32; 4]) -> MeshInstance {
    scaled_inst(pose, Vector3::repeat(1.0), colour)
}

impl SceneGraphics {
    pub fn new(scene: &Scene) -> Result<Self, RenderError> {
        let setup = &scene.grasp_setup;
        let links = setup
            .robot
            .links
            .iter()
            .map(|l| {
                let mut m = MeshData::default();
                for v in &l.visuals {
                    let part = MeshData::from_spec(&v.shape, &Pose::identity()).map_err(RenderError::Invalid)?;
                    m.append(&part, &v.origin);
                }
                Ok((!m.vertices.is_empty()).then(|| Arc::new(m)))
            })
            .collect::<Result<Vec<_>, RenderError>>()?;
        let hand_robot = &setup.hand.robot;
        let poses = hand_robot.forward_from(setup.hand.palm, &Pose::identity(), &setup.hand.q_open);
        let mut hand = MeshData::default();
        for &l in setup.hand.links() {
            if let Some(p) = poses[l] {
                for v in &hand_robot.links[l].visuals {
                    let part = MeshData::from_spec(&v.shape, &Pose::identity()).map_err(RenderError::Invalid)?;
                    hand.append(&part, &(p * v.origin));
                }
            }
        }
        let table = setup.table.as_ref().map(|(m, p)| (Arc::new(MeshData::from_shape(&m.shape)), *p));
        let s = &scene.file.sensor;
        let texture = match (s.texture_min, s.texture_max) {
            (Some(a), Some(b)) => Some((a, b)),
            _ => None,
        };
        let object = MeshData::from_shape(&scene.model.shape);
        Ok(Self {
            wire: Arc::new(crate::render::geometry::feature_edges(&object, 20.0)),
            object: Arc::new(object),
            table,
            links,
            hand: Arc::new(hand),
            texture,
            object_radius: scene.model.shape.bounding_radius(),
            cube: Arc::new(MeshData::cuboid(Vector3::repeat(0.5))),
            sphere: Arc::new(MeshData::sphere(1.0, 0.0, 32)),
            bead: Arc::new(MeshData::sphere(1.0, 0.0, 6)),
            frame: Arc::new(
                frame_lines().iter().map(|v| crate::render::gpu::LineVertex { colour: [1.0; 4], ..*v }).collect(),
            ),
        })
    }

    pub(super) fn object_instance(&self, pose: &Pose, textured: bool, alpha: f32) -> MeshInstance {
        let (a, b) = self.texture.unwrap_or(([-1e3; 3], [1e3; 3]));
        let mut i = inst(pose, srgb(OBJECT.0, OBJECT.1, OBJECT.2, alpha));
        if textured {
            // One 8 × 8-patch texture tile per 12 cm: 1.5 cm patches on the object.
            i.tex_min = [a[0] as f32, a[1] as f32, a[2] as f32, 1.0];
            i.tex_max = [b[0] as f32, b[1] as f32, b[2] as f32, 1.0 / 0.12];
        }
        i
    }

    pub(super) fn table_batch(&self) -> Option<MeshBatch> {
        self.table.as_ref().map(|(m, p)| MeshBatch {
            mesh: m.clone(),
            instances: vec![inst(p, srgb(TABLE.0, TABLE.1, TABLE.2, 1.0))],
            translucent: false,
        })
    }

    /// The robot's links at configuration `q` (one batch per link); with `arm_only`, only the
    /// links along the chain (for ghosts along a path).
    pub(super) fn robot_batches(
        &self,
        scene: &Scene,
        q: &[f64],
        colour: [f32; 4],
        translucent: bool,
        arm_only: bool,
    ) -> Vec<MeshBatch> {
        let s = &scene.grasp_setup;
        let poses = s.robot.forward(&s.base, q);
        let chain_links: Vec<usize> = s.chain.joints.iter().map(|&j| s.robot.joints[j].child).collect();
        let mut out: Vec<MeshBatch> = self
            .links
            .iter()
            .zip(&poses)
            .enumerate()
            .filter(|(l, _)| !arm_only || chain_links.contains(l))
            .filter_map(|(_, (m, p))| {
                m.as_ref().map(|m| MeshBatch { mesh: m.clone(), instances: vec![inst(p, colour)], translucent })
            })
            .collect();
        out.push(MeshBatch {
            mesh: self.hand.clone(),
            instances: vec![inst(&(poses[s.chain.tip] * s.mount), colour)],
            translucent,
        });
        out
    }
}
