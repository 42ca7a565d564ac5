//! Clusters of triangles and the BVH over them, and the per-draw traversal that classifies
//! each cluster as drawn or culled (and why). Geometry only: what the draw's state means for
//! the planes and facings is decided in [`super`].
//!
//! A cluster is [`CLUSTER_TRIANGLES`] consecutive triangles of the draw (the last one may be
//! shorter), with the bounding box of its vertices' attribute values (four components: a
//! vertex array of size 3 has w = 1 everywhere) and, when every triangle of the cluster is
//! well shaped, a cone holding all of their object-space normals. The BVH (`obvhs`, PLOC,
//! built on the rayon pool) indexes the clusters' xyz boxes; its nodes are tested with the
//! whole mesh's w range.

use std::time::{Duration, Instant};

use obvhs::aabb::Aabb;
use obvhs::bvh2::Bvh2;
use obvhs::BvhBuildParams;
use rayon::prelude::*;

/// Triangles per cluster: small enough that a cluster straddling the frustum costs little,
/// large enough that the per-draw traversal (a few planes per cluster) stays far below the
/// cost of shading the cluster's vertices.
pub const CLUSTER_TRIANGLES: usize = 128;

/// A triangle is "well shaped" for the normal cone when its doubled area exceeds this
/// fraction of its longest edge squared: slivers may change facing when their vertices are
/// snapped to the rasterizer's subpixel grid, so their clusters get no cone.
const MIN_SHAPE: f64 = 1e-3;

/// Largest cone half-angle kept (radians): a wider cone can never prove one facing.
const MAX_CONE: f64 = 1.5;

/// A normal cone: every triangle normal of the cluster is within `angle` of `axis`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Cone {
    axis: [f64; 3],
    angle: f64,
}

/// One cluster: triangles `index * CLUSTER_TRIANGLES ..` of the draw.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Cluster {
    pub lo: [f32; 4],
    pub hi: [f32; 4],
    pub cone: Option<Cone>,
}

/// The clusters of one mesh and their BVH.
pub(crate) struct ClusterBvh {
    pub clusters: Vec<Cluster>,
    bvh: Bvh2,
    /// The w range of every vertex (nodes are tested with it).
    w: [f32; 2],
    /// Every vertex has w = 1 (normal cones need it).
    pub unit_w: bool,
    /// Triangles in the mesh.
    pub triangles: usize,
    /// Build time (clusters and BVH).
    pub build_time: Duration,
}

/// Why a cluster is not drawn; [`Fate::Drawn`] when it is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub(crate) enum Fate {
    Drawn,
    Frustum,
    ClipPlane,
    Scissor,
    BackFace,
}

/// A half-space in attribute space: `q . a + d >= 0` keeps, with what dropping means.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Plane {
    pub q: [f64; 4],
    pub d: f64,
    pub fate: Fate,
}

/// The facing test of a draw: triangles whose `n . (det * x + eye) ` has sign `culled_sign`
/// for every vertex `x` of the cluster are culled (see `super::facing`).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Facing {
    pub det: f64,
    pub eye: [f64; 3],
    /// +1: clusters entirely of positive orientation are culled; -1: negative; 0: both.
    pub culled_sign: i8,
}

/// Relative margin on plane tests: a box is outside only if it is outside by this fraction
/// of the magnitude of the terms, far above the `f32` rounding of the vertex shader's
/// `M * a` (a few ulp, 1e-7) and of the coefficient products it forms.
const PLANE_MARGIN: f64 = 1e-4;

/// Margin of the cone test, in radians on the cone and relative on the magnitudes.
const CONE_MARGIN: f64 = 1e-3;

impl Plane {
    /// (max, min, magnitude) of the plane function over a box.
    fn range(&self, lo: &[f32; 4], hi: &[f32; 4]) -> (f64, f64, f64) {
        let (mut max, mut min, mut mag) = (self.d, self.d, self.d.abs());
        for i in 0..4 {
            let a = self.q[i] * lo[i] as f64;
            let b = self.q[i] * hi[i] as f64;
            max += a.max(b);
            min += a.min(b);
            mag += a.abs().max(b.abs());
        }
        (max, min, mag)
    }

    /// Whether every point of the box is outside (strictly, with the margin).
    fn excludes(&self, lo: &[f32; 4], hi: &[f32; 4]) -> bool {
        let (max, _, mag) = self.range(lo, hi);
        max < -PLANE_MARGIN * mag
    }

    /// Whether every point of the box is inside: the box's children need no more tests.
    fn includes(&self, lo: &[f32; 4], hi: &[f32; 4]) -> bool {
        let (_, min, mag) = self.range(lo, hi);
        min > PLANE_MARGIN * mag
    }
}

impl std::fmt::Debug for ClusterBvh {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ClusterBvh")
            .field("clusters", &self.clusters.len())
            .field("nodes", &self.bvh.nodes.len())
            .field("triangles", &self.triangles)
            .finish_non_exhaustive()
    }
}

impl ClusterBvh {
    /// Builds the clusters of `triangles` triangles whose corner `k` is vertex
    /// `corner(k)`, with vertex `v`'s attribute at `position(v)`, and their BVH.
    pub fn build(
        triangles: usize,
        corner: &(dyn Fn(usize) -> usize + Sync),
        position: &(dyn Fn(usize) -> [f32; 4] + Sync),
    ) -> Self {
        let start = Instant::now();
        let n_clusters = triangles.div_ceil(CLUSTER_TRIANGLES);
        let clusters: Vec<Cluster> = (0..n_clusters)
            .into_par_iter()
            .map(|c| {
                let tris = c * CLUSTER_TRIANGLES..((c + 1) * CLUSTER_TRIANGLES).min(triangles);
                cluster(tris, corner, position)
            })
            .collect();
        let mut w = [f32::INFINITY, f32::NEG_INFINITY];
        for c in &clusters {
            w[0] = w[0].min(c.lo[3]);
            w[1] = w[1].max(c.hi[3]);
        }
        let unit_w = w == [1.0, 1.0];
        let aabbs: Vec<Aabb> = clusters
            .iter()
            .map(|c| {
                Aabb::new(
                    glam::Vec3A::new(c.lo[0], c.lo[1], c.lo[2]),
                    glam::Vec3A::new(c.hi[0], c.hi[1], c.hi[2]),
                )
            })
            .collect();
        let bvh = obvhs::bvh2::builder::build_bvh2(
            &aabbs,
            BvhBuildParams::fast_build(),
            &mut Duration::default(),
        );
        Self {
            clusters,
            bvh,
            w,
            unit_w,
            triangles,
            build_time: start.elapsed(),
        }
    }

    /// Heap bytes held.
    pub fn bytes(&self) -> usize {
        self.clusters.capacity() * std::mem::size_of::<Cluster>()
            + self.bvh.nodes.capacity() * std::mem::size_of::<obvhs::bvh2::node::Bvh2Node>()
            + self.bvh.primitive_indices.capacity() * 4
            + self.bvh.parents.capacity() * 4
            + self.bvh.primitives_to_nodes.capacity() * 4
            + std::mem::size_of::<Self>()
    }

    /// Classifies every cluster into `fates` (one per cluster, in cluster order) against
    /// `planes` (a cluster outside any one of them is culled with that plane's fate) and,
    /// for the clusters that survive, `facing`. Returns the number of clusters whose own
    /// box or cone was tested (the rest were decided by a BVH node).
    pub fn classify(
        &self,
        planes: &[Plane],
        facing: Option<&Facing>,
        fates: &mut Vec<Fate>,
    ) -> usize {
        fates.clear();
        fates.resize(self.clusters.len(), Fate::Drawn);
        let nodes = &self.bvh.nodes;
        if nodes.is_empty() || self.clusters.is_empty() {
            return 0;
        }
        let all = (1u32 << planes.len()) - 1;
        let mut tested = 0;
        // (node, planes still to test as a bit mask)
        let mut stack = vec![(0usize, all)];
        while let Some((i, mut open)) = stack.pop() {
            let Some(node) = nodes.get(i) else { continue };
            let b = node.aabb();
            let lo = [b.min.x, b.min.y, b.min.z, self.w[0]];
            let hi = [b.max.x, b.max.y, b.max.z, self.w[1]];
            let mut dropped = None;
            for (k, p) in planes.iter().enumerate() {
                if open & (1 << k) == 0 {
                    continue;
                }
                if p.excludes(&lo, &hi) {
                    dropped = Some(p.fate);
                    break;
                }
                if p.includes(&lo, &hi) {
                    open &= !(1 << k);
                }
            }
            let first = node.first_index as usize;
            if node.is_leaf() {
                let prims = first..first + node.prim_count as usize;
                for &c in self.bvh.primitive_indices.get(prims).unwrap_or(&[]) {
                    let c = c as usize;
                    let Some(cl) = self.clusters.get(c) else {
                        continue;
                    };
                    tested += 1;
                    fates[c] = dropped.unwrap_or_else(|| cluster_fate(cl, planes, open, facing));
                }
            } else if let Some(fate) = dropped {
                self.mark(i, fate, fates);
            } else {
                stack.push((first, open));
                stack.push((first + 1, open));
            }
        }
        tested
    }

    /// Marks every cluster under node `i` with `fate`.
    fn mark(&self, i: usize, fate: Fate, fates: &mut [Fate]) {
        let mut stack = vec![i];
        while let Some(i) = stack.pop() {
            let Some(node) = self.bvh.nodes.get(i) else {
                continue;
            };
            let first = node.first_index as usize;
            if node.is_leaf() {
                let prims = first..first + node.prim_count as usize;
                for &c in self.bvh.primitive_indices.get(prims).unwrap_or(&[]) {
                    if let Some(f) = fates.get_mut(c as usize) {
                        *f = fate;
                    }
                }
            } else {
                stack.push(first);
                stack.push(first + 1);
            }
        }
    }
}

/// The fate of one cluster against the planes still open and the facing test.
fn cluster_fate(cl: &Cluster, planes: &[Plane], open: u32, facing: Option<&Facing>) -> Fate {
    for (k, p) in planes.iter().enumerate() {
        if open & (1 << k) != 0 && p.excludes(&cl.lo, &cl.hi) {
            return p.fate;
        }
    }
    match (facing, cl.cone) {
        (Some(f), Some(cone)) if one_facing(f, &cone, cl) => Fate::BackFace,
        _ => Fate::Drawn,
    }
}

/// Whether every triangle of the cluster has the orientation `f` culls: the sign of
/// `n . w` with `n` in the cone and `w = det * x + eye` for `x` in the box (centre `c`,
/// half extents `h`). Two bounds on `max/min n . w`, the tighter is used:
///
/// - a sphere around the box: `|c| cos(theta -+ angle) +- |h|`, with theta the angle
///   between the axis and `c`;
/// - at the axis `a` exactly `a . c +- sum |a_i| h_i`, and `n . w` is Lipschitz in `n` with
///   constant `|c| + |h|` over the box, `n` being within `2 sin(angle / 2)` of `a`.
fn one_facing(f: &Facing, cone: &Cone, cl: &Cluster) -> bool {
    let mut c = [0.0; 3];
    let mut h = [0.0; 3];
    for i in 0..3 {
        let (a, b) = (
            f.det * cl.lo[i] as f64 + f.eye[i],
            f.det * cl.hi[i] as f64 + f.eye[i],
        );
        c[i] = 0.5 * (a + b);
        h[i] = (0.5 * (a - b)).abs();
    }
    let radius = dot(&h, &h).sqrt();
    let len = dot(&c, &c).sqrt();
    if !(len.is_finite() && radius.is_finite()) || len == 0.0 {
        return false;
    }
    let angle = cone.angle + CONE_MARGIN;
    let theta = (dot(&cone.axis, &c) / len).clamp(-1.0, 1.0).acos();
    let sphere_max = len * (theta - angle).max(0.0).cos() + radius;
    let sphere_min = len * (theta + angle).min(std::f64::consts::PI).cos() - radius;
    let a = &cone.axis;
    let spread = a[0].abs() * h[0] + a[1].abs() * h[1] + a[2].abs() * h[2];
    let lipschitz = 2.0 * (angle / 2.0).sin() * (len + radius);
    let axis_max = dot(a, &c) + spread + lipschitz;
    let axis_min = dot(a, &c) - spread - lipschitz;
    let margin = CONE_MARGIN * (len + radius);
    let negative = sphere_max.min(axis_max) < -margin;
    let positive = sphere_min.max(axis_min) > margin;
    match f.culled_sign {
        1 => positive,
        -1 => negative,
        _ => positive || negative,
    }
}

fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// One cluster's box and cone.
fn cluster(
    tris: std::ops::Range<usize>,
    corner: &(dyn Fn(usize) -> usize + Sync),
    position: &(dyn Fn(usize) -> [f32; 4] + Sync),
) -> Cluster {
    let mut lo = [f32::INFINITY; 4];
    let mut hi = [f32::NEG_INFINITY; 4];
    let mut normals = Vec::with_capacity(tris.len());
    let mut well_shaped = true;
    for t in tris {
        let p = [0, 1, 2].map(|k| position(corner(3 * t + k)));
        for v in &p {
            for i in 0..4 {
                // NaN never lowers or raises a bound: make the box infinite instead, so
                // that no plane excludes it.
                if v[i].is_nan() {
                    lo[i] = f32::NEG_INFINITY;
                    hi[i] = f32::INFINITY;
                }
                lo[i] = lo[i].min(v[i]);
                hi[i] = hi[i].max(v[i]);
            }
        }
        let q = p.map(|v| [v[0] as f64, v[1] as f64, v[2] as f64]);
        let e1 = [q[1][0] - q[0][0], q[1][1] - q[0][1], q[1][2] - q[0][2]];
        let e2 = [q[2][0] - q[0][0], q[2][1] - q[0][1], q[2][2] - q[0][2]];
        let e3 = [q[2][0] - q[1][0], q[2][1] - q[1][1], q[2][2] - q[1][2]];
        let n = cross(&e1, &e2);
        let longest = dot(&e1, &e1).max(dot(&e2, &e2)).max(dot(&e3, &e3));
        let len = dot(&n, &n).sqrt();
        if !(len > MIN_SHAPE * longest && len.is_finite()) {
            well_shaped = false;
        } else {
            normals.push([n[0] / len, n[1] / len, n[2] / len]);
        }
    }
    Cluster {
        lo,
        hi,
        cone: if well_shaped { cone(&normals) } else { None },
    }
}

/// The cone around the mean direction of unit normals, if narrow enough to be useful.
fn cone(normals: &[[f64; 3]]) -> Option<Cone> {
    let mut sum = [0.0; 3];
    for n in normals {
        for i in 0..3 {
            sum[i] += n[i];
        }
    }
    let len = dot(&sum, &sum).sqrt();
    if normals.is_empty() || len < 1e-6 * normals.len() as f64 {
        return None;
    }
    let axis = sum.map(|s| s / len);
    let angle = normals
        .iter()
        .map(|n| dot(n, &axis).clamp(-1.0, 1.0).acos())
        .fold(0.0, f64::max);
    (angle < MAX_CONE).then_some(Cone { axis, angle })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A grid of `n * n` quads in the plane z = 0 (two CCW triangles each, normal +z).
    fn grid(n: usize) -> (Vec<[f32; 4]>, Vec<usize>) {
        let mut v = Vec::new();
        for y in 0..=n {
            for x in 0..=n {
                v.push([x as f32, y as f32, 0.0, 1.0]);
            }
        }
        let mut ix = Vec::new();
        for y in 0..n {
            for x in 0..n {
                let a = y * (n + 1) + x;
                ix.extend([a, a + 1, a + n + 2, a, a + n + 2, a + n + 1]);
            }
        }
        (v, ix)
    }

    #[test]
    fn every_cluster_is_classified_by_its_own_box() {
        let (v, ix) = grid(64);
        let b = ClusterBvh::build(ix.len() / 3, &|k| ix[k], &|i| v[i]);
        assert_eq!(b.clusters.len(), 64 * 64 * 2 / CLUSTER_TRIANGLES);
        assert!(b.unit_w);
        // A cluster is a row of quads. Keep y >= 32.5: clusters wholly below it are culled,
        // the others drawn; the reference is each cluster's largest y, computed here from
        // the triangles directly.
        let plane = Plane {
            q: [0.0, 1.0, 0.0, 0.0],
            d: -32.5,
            fate: Fate::Frustum,
        };
        let mut fates = Vec::new();
        b.classify(&[plane], None, &mut fates);
        for (c, f) in fates.iter().enumerate() {
            let tris = c * CLUSTER_TRIANGLES..(c + 1) * CLUSTER_TRIANGLES;
            let max_y = tris
                .flat_map(|t| (0..3).map(move |k| 3 * t + k))
                .map(|k| v[ix[k]][1])
                .fold(f32::MIN, f32::max);
            let want = if max_y < 32.5 {
                Fate::Frustum
            } else {
                Fate::Drawn
            };
            assert_eq!(*f, want, "cluster {c}");
        }
        assert!(fates.contains(&Fate::Frustum) && fates.contains(&Fate::Drawn));
    }

    #[test]
    fn cones_prove_one_facing_only_when_the_eye_is_on_one_side() {
        let (v, ix) = grid(16);
        let b = ClusterBvh::build(ix.len() / 3, &|k| ix[k], &|i| v[i]);
        let mut fates = Vec::new();
        // Normals +z: with the eye at z = 5 (w = x - e with det = 1: eye = -e) every
        // triangle has n . (x - e) = -5 < 0, negative; at z = -5 positive.
        for (ez, sign, culled) in [(5.0, -1, true), (5.0, 1, false), (-5.0, 1, true)] {
            let f = Facing {
                det: 1.0,
                eye: [-8.0, -8.0, -ez],
                culled_sign: sign,
            };
            b.classify(&[], Some(&f), &mut fates);
            let all = fates.iter().all(|&x| x == Fate::BackFace);
            let none = fates.iter().all(|&x| x == Fate::Drawn);
            assert!(
                if culled { all } else { none },
                "eye z {ez} sign {sign}: {fates:?}"
            );
        }
        // The eye in the plane of the grid: no facing is provable.
        let f = Facing {
            det: 1.0,
            eye: [-8.0, -8.0, 0.0],
            culled_sign: 0,
        };
        b.classify(&[], Some(&f), &mut fates);
        assert!(fates.iter().all(|&x| x == Fate::Drawn));
    }
}
