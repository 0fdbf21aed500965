//! The cloud as the filter takes it: checked (finite, in range, not degenerate), its barycentre
//! and radius, and reduced to the points the search weighs (farthest-point order, isolated
//! points left for last).

use super::{EstimationError, MAX_COORDINATE_M};
use nalgebra::Vector3;
use rayon::prelude::*;

/// Checks a cloud for the filter and ICP: enough finite, non-coincident points.
pub fn validate_cloud(cloud: &[Vector3<f64>]) -> Result<(), EstimationError> {
    if cloud.is_empty() {
        return Err(EstimationError::EmptyCloud);
    }
    if let Some(index) = cloud.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
        return Err(EstimationError::NonFinite { index });
    }
    if let Some(index) = cloud.iter().position(|p| p.amax() > MAX_COORDINATE_M) {
        return Err(EstimationError::OutOfRange { index, value: cloud[index].amax() });
    }
    if cloud.len() < 3 {
        return Err(EstimationError::TooFewPoints { count: cloud.len() });
    }
    let c = barycentre(cloud);
    let spread = cloud.iter().map(|p| (p - c).norm()).fold(0.0, f64::max);
    if spread < 1e-6 {
        return Err(EstimationError::Degenerate { spread_m: spread });
    }
    Ok(())
}

/// Largest distance of a point from the cloud's barycentre (m).
pub fn cloud_radius(cloud: &[Vector3<f64>]) -> f64 {
    let c = barycentre(cloud);
    cloud.iter().map(|p| (p - c).norm()).fold(0.0, f64::max)
}

/// Mean of the points.
pub fn barycentre(cloud: &[Vector3<f64>]) -> Vector3<f64> {
    cloud.iter().sum::<Vector3<f64>>() / cloud.len().max(1) as f64
}

/// Deterministic farthest-point sampling of `k` points, starting from the point nearest the
/// barycentre.
pub fn farthest_point_subset(cloud: &[Vector3<f64>], k: usize) -> Vec<Vector3<f64>> {
    fps(cloud, k, |_| true).into_iter().map(|i| cloud[i]).collect()
}

/// Neighbours whose distance measures how isolated a point is.
const ISOLATION_NEIGHBOURS: usize = 4;

/// Reduces a cloud to `k` points by farthest-point sampling that passes over isolated points.
///
/// Farthest-point order puts the points farthest from everything first — and false stereo matches
/// floating off the surface are exactly those. So in a cloud larger than `k`, a point is only
/// taken when the distance to its 4th nearest neighbour is at most max(m + 3·1.4826·MAD, 2.5·m),
/// with m and MAD the median and median absolute deviation of that distance over an even sample
/// of up to 256 points (robust while false matches are fewer than half); the floor of 2.5·m keeps
/// the corners of a sampled surface, whose neighbours all lie on one side (up to 2·m). Clouds of
/// at most `k` points are returned as they are (the trimmed likelihood deals with their false
/// matches).
pub fn reduce_cloud(cloud: &[Vector3<f64>], k: usize) -> Vec<Vector3<f64>> {
    reduce_cloud_indices(cloud, k).into_iter().map(|i| cloud[i]).collect()
}

/// The indices of the points [`reduce_cloud`] keeps, in its order.
pub fn reduce_cloud_indices(cloud: &[Vector3<f64>], k: usize) -> Vec<usize> {
    if cloud.len() <= k || cloud.len() <= 2 * ISOLATION_NEIGHBOURS {
        return fps(cloud, k, |_| true);
    }
    let kth = |p: &Vector3<f64>| {
        let mut best = [f64::INFINITY; ISOLATION_NEIGHBOURS + 1];
        for q in cloud {
            let d = (q - p).norm_squared();
            if d < best[ISOLATION_NEIGHBOURS] {
                let mut i = ISOLATION_NEIGHBOURS;
                while i > 0 && best[i - 1] > d {
                    best[i] = best[i - 1];
                    i -= 1;
                }
                best[i] = d;
            }
        }
        // best[0] is the point itself (distance 0).
        best[ISOLATION_NEIGHBOURS].sqrt()
    };
    let stride = cloud.len().div_ceil(256);
    let mut sample: Vec<f64> = cloud.par_iter().step_by(stride).map(kth).collect();
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let m = median(&mut sample);
    let mut dev: Vec<f64> = sample.iter().map(|d| (d - m).abs()).collect();
    let mad = median(&mut dev);
    let limit = (m + 3.0 * 1.4826 * mad).max(2.5 * m);
    fps(cloud, k, |p| kth(p) <= limit)
}

/// Every point of `cloud` in farthest-point order from the point nearest the barycentre (a
/// prefix of any length is spread over the whole cloud).
pub fn spread_order(cloud: &[Vector3<f64>]) -> Vec<usize> {
    if cloud.is_empty() {
        return Vec::new();
    }
    let c = barycentre(cloud);
    let first = (0..cloud.len())
        .min_by(|&a, &b| (cloud[a] - c).norm_squared().total_cmp(&(cloud[b] - c).norm_squared()).then(a.cmp(&b)))
        .unwrap_or(0);
    let mut order = crate::math::farthest_point_order(cloud, first, cloud.len(), |_| true);
    // Points that coincide with one taken end the order; they follow in input order.
    let mut taken = vec![false; cloud.len()];
    order.iter().for_each(|&i| taken[i] = true);
    order.extend((0..cloud.len()).filter(|&i| !taken[i]));
    order
}

/// Farthest-point sampling of up to `k` points from the point nearest the barycentre, taking only
/// the points `accept` admits (each candidate is asked once, in farthest-point order).
fn fps(cloud: &[Vector3<f64>], k: usize, accept: impl Fn(&Vector3<f64>) -> bool) -> Vec<usize> {
    if cloud.len() <= k {
        return (0..cloud.len()).collect();
    }
    let c = barycentre(cloud);
    let mut order: Vec<usize> = (0..cloud.len()).collect();
    order.sort_by(|&a, &b| (cloud[a] - c).norm_squared().total_cmp(&(cloud[b] - c).norm_squared()).then(a.cmp(&b)));
    let Some(first) = order.into_iter().find(|&i| accept(&cloud[i])) else { return Vec::new() };
    crate::math::farthest_point_order(cloud, first, k, |i| accept(&cloud[i]))
}
