//! Clipping in homogeneous clip space, in f64.
//!
//! Planes: near (`z >= -w`), far (`z <= w`), `w >= MIN_CLIP_W`, the four guard-band planes
//! in x and y (window coordinates within ±`GUARD_BAND`, so fixed-point setup cannot
//! overflow; the viewport itself is enforced by the raster rectangle, which gives the same
//! pixels as clipping at `±w`), and the user planes. Vertex attributes are interpolated
//! linearly in clip space, which is what makes them perspective-correct afterwards.
//!
//! Edge flags (GL 2.1 section 2.14.8): a vertex's flag says whether the polygon edge that
//! begins at it is a boundary edge. A cut edge keeps its flag on the part that remains, and
//! the new edge along a clip plane is a boundary edge.
//!
//! Watertightness: an edge shared by two triangles is cut at the same point in both, because
//! the intersection is always computed from the inside vertex towards the outside one.

use crate::limits::{MAX_CLIPPED_VERTICES, MAX_CLIP_EQUATIONS, MAX_CLIP_PLANES, MIN_CLIP_W};

/// Index of the first user plane among the clip equations.
const FIRST_USER_PLANE: usize = 7;

/// The clip equations of a draw.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ClipPlanes {
    /// Guard band in NDC: `x/w` in `[gx0, gx1]`, `y/w` in `[gy0, gy1]`.
    pub guard: [f64; 4],
    /// Number of user planes; their distances come with each vertex.
    pub n_user: usize,
}

/// A vertex being clipped: clip position and user-plane distances.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct ClipVertex {
    pub pos: [f64; 4],
    pub user: [f64; MAX_CLIP_PLANES],
}

impl ClipPlanes {
    /// Signed distance of `v` to equation `k`; inside is `>= 0`.
    #[inline]
    pub fn distance(&self, v: &ClipVertex, k: usize) -> f64 {
        let [x, y, z, w] = v.pos;
        match k {
            0 => z + w,
            1 => w - z,
            2 => w - MIN_CLIP_W,
            3 => x - self.guard[0] * w,
            4 => self.guard[1] * w - x,
            5 => y - self.guard[2] * w,
            6 => self.guard[3] * w - y,
            _ => v.user[k - FIRST_USER_PLANE],
        }
    }

    /// Puts `v`, cut from edge `a`-`b` by guard plane `k` (3..=6), exactly on the projection
    /// of the edge onto that plane. The interpolated point loses the plane offset when the
    /// edge's coordinates dwarf it (a vertex at 1e30 against a band of 1e3 leaves nothing of
    /// the 1e3 in `t`); the projected edge, as the cross product of its endpoints (2x2
    /// minors, accurate relative to their own size), does not. `w` and the attributes keep
    /// their interpolated values, which only need relative accuracy.
    fn snap_to_guard(&self, k: usize, a: &[f64; 4], b: &[f64; 4], v: &mut [f64; 4]) {
        let l0 = a[1] * b[3] - a[3] * b[1];
        let l1 = a[3] * b[0] - a[0] * b[3];
        let l2 = a[0] * b[1] - a[1] * b[0];
        let g = self.guard[k - 3];
        let (x, y) = if k <= 4 {
            (g, (l2 + g * l0) / -l1)
        } else {
            ((-g * l1 - l2) / l0, g)
        };
        if x.is_finite() && y.is_finite() {
            v[0] = x * v[3];
            v[1] = y * v[3];
        }
    }

    fn n_equations(&self) -> usize {
        FIRST_USER_PLANE + self.n_user
    }

    /// Bit `k` set: the vertex is outside equation `k`.
    #[inline]
    pub fn outcode(&self, v: &ClipVertex) -> u32 {
        let mut code = 0;
        for k in 0..self.n_equations() {
            let d = self.distance(v, k);
            if d.is_nan() || d < 0.0 {
                code |= 1 << k;
            }
        }
        code
    }

    /// [`ClipPlanes::outcode`] of a position when there are no user planes: the seven
    /// equations of [`ClipPlanes::distance`] spelled out, with the same arithmetic (the loop
    /// went through `distance`'s jump table once per equation, for every vertex of a draw).
    #[inline]
    pub fn view_outcode(&self, pos: &[f64; 4]) -> u32 {
        let [x, y, z, w] = *pos;
        let g = &self.guard;
        let d = [
            z + w,
            w - z,
            w - MIN_CLIP_W,
            x - g[0] * w,
            g[1] * w - x,
            y - g[2] * w,
            g[3] * w - y,
        ];
        // Outside when negative or NaN, as in `outcode`.
        d.iter().enumerate().fold(0, |code, (k, &d)| {
            code | u32::from(d.is_nan() || d < 0.0) << k
        })
    }

    /// Whether a point is inside GL's view volume (`|x|, |y|, |z| <= w`) and the user planes:
    /// points are not clipped, only kept or dropped.
    pub fn point_visible(&self, v: &ClipVertex) -> bool {
        let [x, y, _, w] = v.pos;
        self.outcode(v) & !(0b1111 << 3) == 0 && x.abs() <= w && y.abs() <= w
    }
}

const _: () = assert!(FIRST_USER_PLANE + MAX_CLIP_PLANES == MAX_CLIP_EQUATIONS);
const _: () = assert!(MAX_CLIP_EQUATIONS <= 32);

/// A convex polygon with `n_attr` attributes per vertex, and what polygons drawn as points or
/// lines need of each vertex (apart from `ClipVertex`, which the unclipped fast path builds
/// for every vertex of a draw).
pub(crate) struct Polygon {
    pub n: usize,
    pub verts: [ClipVertex; MAX_CLIPPED_VERTICES],
    /// `edge[i]`: the edge from vertex `i` to the next is a boundary edge.
    pub edge: [bool; MAX_CLIPPED_VERTICES],
    /// Point sizes, for polygons drawn as points.
    pub point_size: [f32; MAX_CLIPPED_VERTICES],
    pub attrs: Vec<f32>,
    pub n_attr: usize,
}

impl Polygon {
    pub fn new(n_attr: usize) -> Self {
        Self {
            n: 0,
            verts: [ClipVertex::default(); MAX_CLIPPED_VERTICES],
            edge: [false; MAX_CLIPPED_VERTICES],
            point_size: [1.0; MAX_CLIPPED_VERTICES],
            attrs: vec![0.0; n_attr * MAX_CLIPPED_VERTICES],
            n_attr,
        }
    }

    /// Attributes of vertex `i`.
    #[inline]
    pub fn attr(&self, i: usize) -> &[f32] {
        &self.attrs[i * self.n_attr..(i + 1) * self.n_attr]
    }

    /// Attributes of vertex `i`, mutably.
    #[inline]
    pub fn attr_mut(&mut self, i: usize) -> &mut [f32] {
        &mut self.attrs[i * self.n_attr..(i + 1) * self.n_attr]
    }

    /// Appends the point `inside + t * (outside - inside)` of `src`'s vertices.
    fn push_lerp(&mut self, src: &Polygon, inside: usize, outside: usize, t: f64) {
        let (a, b) = (&src.verts[inside], &src.verts[outside]);
        let v = &mut self.verts[self.n];
        for k in 0..4 {
            v.pos[k] = a.pos[k] + t * (b.pos[k] - a.pos[k]);
        }
        for k in 0..MAX_CLIP_PLANES {
            v.user[k] = a.user[k] + t * (b.user[k] - a.user[k]);
        }
        let tf = t as f32;
        let (sa, sb) = (src.point_size[inside], src.point_size[outside]);
        self.point_size[self.n] = sa + tf * (sb - sa);
        let n_attr = self.n_attr;
        let dst = &mut self.attrs[self.n * n_attr..(self.n + 1) * n_attr];
        for ((d, &x), &y) in dst.iter_mut().zip(src.attr(inside)).zip(src.attr(outside)) {
            *d = x + tf * (y - x);
        }
        self.n += 1;
    }

    fn push_copy(&mut self, src: &Polygon, i: usize) {
        self.verts[self.n] = src.verts[i];
        self.edge[self.n] = src.edge[i];
        self.point_size[self.n] = src.point_size[i];
        let n_attr = self.n_attr;
        self.attrs[self.n * n_attr..(self.n + 1) * n_attr].copy_from_slice(src.attr(i));
        self.n += 1;
    }
}

/// Clips `poly` against the equations in `mask`, using `tmp` as scratch; the result is in
/// `poly`. Leaves `poly.n < 3` when nothing remains.
pub(crate) fn clip_polygon(planes: &ClipPlanes, mask: u32, poly: &mut Polygon, tmp: &mut Polygon) {
    for k in 0..planes.n_equations() {
        if mask & (1 << k) == 0 {
            continue;
        }
        tmp.n = 0;
        let n = poly.n;
        for i in 0..n {
            let j = (i + 1) % n;
            let di = planes.distance(&poly.verts[i], k);
            let dj = planes.distance(&poly.verts[j], k);
            let (in_i, in_j) = (di >= 0.0, dj >= 0.0);
            if in_i {
                tmp.push_copy(poly, i);
            }
            if in_i != in_j {
                if in_i {
                    tmp.push_lerp(poly, i, j, di / (di - dj));
                    // Leaving: the next edge runs along the clip plane.
                    tmp.edge[tmp.n - 1] = true;
                } else {
                    tmp.push_lerp(poly, j, i, dj / (dj - di));
                    // Entering: the rest of edge i -> j follows.
                    tmp.edge[tmp.n - 1] = poly.edge[i];
                }
                if (3..=6).contains(&k) {
                    let v = &mut tmp.verts[tmp.n - 1].pos;
                    planes.snap_to_guard(k, &poly.verts[i].pos, &poly.verts[j].pos, v);
                }
            }
        }
        std::mem::swap(poly, tmp);
        if poly.n < 3 {
            poly.n = 0;
            return;
        }
    }
}

/// Clips the segment `poly.verts[0..2]` against the equations in `mask`; returns false
/// when nothing remains.
pub(crate) fn clip_segment(
    planes: &ClipPlanes,
    mask: u32,
    poly: &mut Polygon,
    tmp: &mut Polygon,
) -> bool {
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for k in 0..planes.n_equations() {
        if mask & (1 << k) == 0 {
            continue;
        }
        let d0 = planes.distance(&poly.verts[0], k);
        let d1 = planes.distance(&poly.verts[1], k);
        match (d0 >= 0.0, d1 >= 0.0) {
            (false, false) => return false,
            (false, true) => t0 = t0.max(d0 / (d0 - d1)),
            (true, false) => t1 = t1.min(d0 / (d0 - d1)),
            (true, true) => {}
        }
    }
    if t0.is_nan() || t1.is_nan() || t0 >= t1 {
        return false;
    }
    tmp.n = 0;
    tmp.push_lerp(poly, 0, 1, t0);
    tmp.push_lerp(poly, 0, 1, t1);
    std::mem::swap(poly, tmp);
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    fn planes() -> ClipPlanes {
        ClipPlanes {
            guard: [-1e9, 1e9, -1e9, 1e9],
            n_user: 0,
        }
    }

    fn poly_of(pos: &[[f64; 4]], attrs: &[f32]) -> Polygon {
        let mut p = Polygon::new(1);
        for (i, q) in pos.iter().enumerate() {
            p.verts[i].pos = *q;
            p.attr_mut(i)[0] = attrs[i];
        }
        p.n = pos.len();
        p
    }

    #[test]
    fn view_outcode_equals_outcode() {
        let c = planes();
        let values = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.5,
            -2.5,
            1e-30,
            -1e-30,
            3e5,
            -3e5,
            1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        let mut seen = 0u32;
        for &x in &values {
            for &y in &values {
                for &z in &values {
                    for &w in &values {
                        let v = ClipVertex {
                            pos: [x, y, z, w],
                            ..ClipVertex::default()
                        };
                        let code = c.outcode(&v);
                        assert_eq!(c.view_outcode(&v.pos), code, "{:?}", v.pos);
                        seen |= code;
                    }
                }
            }
        }
        assert_eq!(seen, 0b111_1111, "every equation rejects some position");
    }

    #[test]
    fn near_plane_cut_interpolates_in_clip_space() {
        // Edge from z/w = -3 (behind the near plane) to z/w = 0; the near plane z = -w is
        // reached at t = 2/3 of the way from the outside vertex; attribute 0 -> 3 gives 2.
        let mut p = poly_of(
            &[
                [0.0, 0.0, -3.0, 1.0],
                [0.0, 0.0, 0.0, 1.0],
                [1.0, 0.0, 0.0, 1.0],
            ],
            &[0.0, 3.0, 3.0],
        );
        let mut tmp = Polygon::new(1);
        let mask = planes().outcode(&p.verts[0]);
        assert_eq!(mask, 1);
        clip_polygon(&planes(), mask, &mut p, &mut tmp);
        assert_eq!(p.n, 4);
        for i in 0..p.n {
            let [_, _, z, w] = p.verts[i].pos;
            assert!(z >= -w - 1e-12);
        }
        let cut: Vec<f32> = (0..p.n)
            .filter(|&i| p.verts[i].pos[2] < -0.5)
            .map(|i| p.attr(i)[0])
            .collect();
        assert_eq!(cut.len(), 2);
        for a in cut {
            assert!((a - 2.0).abs() < 1e-6, "{a}");
        }
    }

    #[test]
    fn shared_edge_is_cut_identically_from_both_sides() {
        let a = [0.3, 0.1, -5.0, 1.0];
        let b = [0.7, 0.9, 0.5, 1.0];
        let mut p1 = poly_of(&[a, b, [0.0, 1.0, 0.0, 1.0]], &[0.0, 1.0, 0.0]);
        let mut p2 = poly_of(&[b, a, [1.0, 0.0, 0.0, 1.0]], &[1.0, 0.0, 0.0]);
        let mut tmp = Polygon::new(1);
        clip_polygon(&planes(), 1, &mut p1, &mut tmp);
        clip_polygon(&planes(), 1, &mut p2, &mut tmp);
        let on_plane = |p: &Polygon| -> Vec<[f64; 4]> {
            (0..p.n)
                .map(|i| p.verts[i].pos)
                .filter(|q| q[2] == -q[3])
                .collect()
        };
        let (c1, c2) = (on_plane(&p1), on_plane(&p2));
        assert!(c1.iter().any(|q| c2.contains(q)), "{c1:?} vs {c2:?}");
    }

    #[test]
    fn segment_clipping_keeps_the_inside_part() {
        let mut p = poly_of(&[[0.0, 0.0, -2.0, 1.0], [0.0, 0.0, 2.0, 1.0]], &[0.0, 4.0]);
        let mut tmp = Polygon::new(1);
        assert!(clip_segment(&planes(), 0b11, &mut p, &mut tmp));
        assert_eq!((p.verts[0].pos[2], p.verts[1].pos[2]), (-1.0, 1.0));
        assert_eq!((p.attr(0)[0], p.attr(1)[0]), (1.0, 3.0));
    }
}
