//! The stereo view's pictures, painted off the UI thread.
//!
//! How it works: the UI thread asks for the pictures of a run state (its artifacts are `Arc`s,
//! so the request is cheap) whenever the estimate, the cloud, the scene or the layers it shows
//! change; a painter thread renders both eyes on the window's device — each eye's capture and
//! true-pose silhouette once per scene and rig ([`Figures::stereo_base`]), the particles, the
//! points and the contour for each estimate — and sends the images back, waking the UI. While
//! a request is in flight the previous pictures stay on screen; requests that arrive meanwhile
//! collapse into the newest.

use super::worker::Fed;
use super::Layers;
use crate::pipeline::RunState;
use crate::render::views::{Eye, Figures, StereoBase};
use crate::render::RenderContext;
use std::sync::mpsc::{channel, Receiver};
use std::sync::Arc;
use std::time::Instant;

struct Request {
    id: u64,
    state: RunState,
    layers: Layers,
}

/// Both eyes' pictures of one request.
pub struct Painted {
    pub id: u64,
    pub images: Result<[image::RgbaImage; 2], String>,
    /// The painter's time for it (ms).
    pub ms: f64,
}

/// The painter thread and its channels.
pub struct StereoPainter {
    /// Joined when dropped, after the picture in hand.
    requests: Fed<Request>,
    pub painted: Receiver<Painted>,
}

/// What the drawable geometry depends on (the figures are rebuilt when it changes).
fn geometry_key(state: &RunState) -> String {
    let f = &state.scene.file;
    serde_json::to_string(&(&f.object, &f.robot, &f.hand, &f.table)).unwrap_or_default()
}

type Images = Option<Arc<crate::pipeline::images::ImageCloud>>;

/// What the captures and silhouettes depend on besides the geometry: the rig, the sensor, the
/// true pose and, with images perceived, the images.
fn base_key(state: &RunState) -> (String, Images) {
    let f = &state.scene.file;
    let images = state.cloud.as_ref().and_then(|c| c.images.clone());
    (serde_json::to_string(&(&f.cameras, &f.sensor, &f.object)).unwrap_or_default(), images)
}

fn same_base(a: &(String, Images), b: &(String, Images)) -> bool {
    a.0 == b.0
        && match (&a.1, &b.1) {
            (None, None) => true,
            (Some(x), Some(y)) => Arc::ptr_eq(x, y),
            _ => false,
        }
}

impl StereoPainter {
    /// Starts the painter on `ctx`'s device; `wake` is called after each painted request.
    pub fn start(ctx: &'static RenderContext, wake: Arc<dyn Fn() + Send + Sync>) -> Self {
        let (done, painted) = channel();
        let requests =
            Fed::spawn("posegrasp stereo view", "the stereo view's painter", move |incoming: Receiver<Request>| {
                super::worker::lower_priority();
                let mut figures: Option<(String, Figures<'static>)> = None;
                let mut bases: Option<((String, Images), [StereoBase; 2])> = None;
                while let Ok(mut req) = incoming.recv() {
                    while let Ok(newer) = incoming.try_recv() {
                        req = newer;
                    }
                    let t = Instant::now();
                    let images = paint(ctx, &req, &mut figures, &mut bases);
                    let ms = t.elapsed().as_secs_f64() * 1e3;
                    if done.send(Painted { id: req.id, images, ms }).is_err() {
                        break;
                    }
                    wake();
                }
            });
        Self { requests, painted }
    }

    /// Asks for the pictures of `state` with `layers` (tagged `id`); false if the painter is gone.
    pub fn request(&self, id: u64, state: &RunState, layers: Layers) -> bool {
        self.requests.send(Request { id, state: state.clone(), layers })
    }
}

fn paint(
    ctx: &'static RenderContext,
    req: &Request,
    figures: &mut Option<(String, Figures<'static>)>,
    bases: &mut Option<((String, Images), [StereoBase; 2])>,
) -> Result<[image::RgbaImage; 2], String> {
    let state = &req.state;
    let scene = &state.scene;
    let gk = geometry_key(state);
    if figures.as_ref().is_none_or(|(k, _)| *k != gk) {
        *figures = Some((gk.clone(), Figures::new(ctx, scene).map_err(|e| crate::report::chain(&e))?));
        *bases = None;
    }
    let figs = &figures.as_ref().ok_or("no figures")?.1;
    let run = super::Workbench::run_view(state, None);
    // The stereo view draws the 3-D view's particle and cloud layers, at its own sizes.
    let own = crate::render::layers::Layers::of_view(
        crate::render::views::View::Stereo,
        req.layers.particles.unwrap_or_default(),
    );
    let layers = crate::render::layers::Layers { cloud: req.layers.cloud, particles: req.layers.particles, ..own };
    let bk = base_key(state);
    if bases.as_ref().is_none_or(|(k, _)| !same_base(k, &bk)) {
        let base = |eye| figs.stereo_base(scene, &run, eye).map_err(|e| crate::report::chain(&e));
        *bases = Some((bk, [base(Eye::Left)?, base(Eye::Right)?]));
    }
    let [l, r] = &bases.as_ref().ok_or("no captures")?.1;
    let overlay =
        |eye, base| figs.stereo_overlay(&run, eye, base, &layers, false).map_err(|e| crate::report::chain(&e));
    Ok([overlay(Eye::Left, l)?, overlay(Eye::Right, r)?])
}
