//! Setup: from clip-space primitives to what the tile rasterizer needs.
//!
//! Per primitive: the viewport and depth-range transform, snapping to 8 sub-pixel bits,
//! facing from the signed area of the (clipped) polygon in window space, culling, two-sided
//! input selection, 64-bit edge functions with the top-left rule, a pixel bounding box, and
//! the FragPrim planes of `1/w`, `z` and `value/w`, computed in f64 about a reference pixel at
//! the bounding box's lower-left corner and stored as f32.
//!
//! Polygons of a face whose [`PolygonMode`] is not fill skip the unclipped fast path: after
//! clipping, facing and culling, the boundary edges (edge flags carried through clipping, the
//! fan diagonals of quads and polygons excluded) become line primitives, or the vertices
//! that begin them point primitives, with the polygon's facing, two-sided inputs and depth
//! offset. Wide aliased lines are offset in the minor direction and replicated there (GL 2.1
//! section 3.4.2.1); a stippled draw is set up in one task so that the stipple counter can
//! run on through strips and polygon outlines in order.
//!
//! Fill convention (GL window coordinates, y up): a pixel is covered when its centre is
//! strictly inside the triangle, or exactly on a *top* edge (horizontal, interior below) or a
//! *left* edge (interior to its right). Two triangles sharing an edge see it with opposite
//! directions, so exactly one of them owns the centres on it.

use crate::abi::Plane;
use crate::bin::Chunk;
use crate::clip::{clip_polygon, clip_segment, ClipPlanes, ClipVertex, Polygon};
use crate::draw::Elements;
use crate::framebuffer::saturate;
use crate::limits::{
    COORD_LIMIT, FIXED_ONE, MAX_CLIPPED_VERTICES, MAX_CLIP_PLANES, MAX_LINE_WIDTH, MAX_POINT_SIZE,
    SUBPIXEL_BITS,
};
use crate::pipeline_state::{
    CullFace, LineState, PointOrigin, PointState, PolygonMode, PolygonOffset, PrimitiveMode,
};
use crate::prim::{self, Shape};

const _: () = assert!(MASK_SIDE * MASK_SIDE <= 64, "a mask is one u64");
use crate::vertex::Shaded;

/// Half a pixel in fixed point: pixel `p`'s centre is at `p * FIXED_ONE + HALF`.
const HALF: i64 = FIXED_ONE / 2;

/// Triangles whose bounding box is at most this many pixels wide and high are rasterized by
/// setup into a [`Coverage::Mask`]. Most triangles of dense meshes are that small, and for
/// them evaluating the three edges at each pixel of the box is cheaper than any descent; a
/// triangle that covers no pixel centre (a third of the 200k-triangle torus) then costs no
/// planes, no binning and no tile work at all.
pub(crate) const MASK_SIDE: i32 = 8;

/// Outcode bit of a vertex with a non-finite position (above every clip equation's bit).
const NOT_FINITE: u32 = 1 << 31;

/// A shaded vertex after the window transform, computed once per vertex by the vertex
/// stage for triangle draws without user clip planes. Triangles whose three vertices have
/// `code == 0` need no clipping and take their window positions from here; the values are
/// exactly those [`Setup::window`] computes, so both paths give identical primitives.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct PostVertex {
    /// Window x and y in fixed point (meaningful when `code == 0`).
    pub x: i32,
    pub y: i32,
    /// Clip outcode (bit `k`: outside equation `k`), or [`NOT_FINITE`].
    pub code: u32,
    /// Window depth, clamped to [0, 1].
    pub z: f64,
    /// `1 / w_clip`.
    pub iw: f64,
}

/// A half-open pixel rectangle `[x0, x1) x [y0, y1)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct PixRect {
    pub x0: i32,
    pub y0: i32,
    pub x1: i32,
    pub y1: i32,
}

impl PixRect {
    pub fn intersect(&self, o: &PixRect) -> PixRect {
        PixRect {
            x0: self.x0.max(o.x0),
            y0: self.y0.max(o.y0),
            x1: self.x1.min(o.x1),
            y1: self.y1.min(o.y1),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.x0 >= self.x1 || self.y0 >= self.y1
    }
}

/// An edge function `c + a * px + b * py` over integer pixel coordinates; the pixel is on the
/// inner side when the value is `>= 0` (the top-left bias is folded into `c`).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Edge {
    pub c: i64,
    pub a: i64,
    pub b: i64,
}

impl Edge {
    #[inline]
    pub fn at(&self, px: i64, py: i64) -> i64 {
        self.c + self.a * px + self.b * py
    }
}

/// A window position: fixed-point x and y, depth, `1 / w_clip`.
type Win = (i64, i64, f64, f64);

/// An aliased segment in fixed point, rasterized by the diamond-exit rule; wider lines are
/// this segment moved down (left, if y-major) by `(width - 1) / 2` pixels, and each of its
/// fragments becomes `width` fragments up (right) from it.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Segment {
    pub xa: i64,
    pub ya: i64,
    pub xb: i64,
    pub yb: i64,
    /// Fragments per major-axis position (the rounded line width).
    pub width: i32,
    pub stipple: Option<StippleRun>,
}

/// Where a stippled line's fragments fall in the stipple sequence: the fragment at major
/// coordinate `m` is fragment number `counter + (m - first) * step`.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct StippleRun {
    pub first: i32,
    pub step: i32,
    pub counter: u32,
}

/// An antialiased line: a rectangle `2 * half_len` by `2 * half_width` centred on
/// `(cx, cy)` along the unit vector `(ux, uy)`, in window pixels.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct SmoothLine {
    pub cx: f32,
    pub cy: f32,
    pub ux: f32,
    pub uy: f32,
    pub half_len: f32,
    pub half_width: f32,
    /// For a stippled line: the stipple counter at the line's start (the rectangle is a row
    /// of 1-pixel-long pieces, piece `n` drawn by the pattern's bit for `counter + n`).
    pub stipple: Option<u32>,
}

/// Which pixels of its bounding box a primitive covers.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Coverage {
    Triangle([Edge; 3]),
    /// A triangle whose bounding box is at most [`MASK_SIDE`] pixels square, rasterized by
    /// setup: bit `MASK_SIDE * j + i` is pixel `(bbox.x0 + i, bbox.y0 + j)`.
    Mask(u64),
    Line(Segment),
    /// An antialiased line: coverage is the pixel's area inside the rectangle.
    SmoothLine(SmoothLine),
    /// Every pixel of the bounding box (points).
    Rect,
    /// An antialiased point: a disc of radius `r` about `(cx, cy)` (window pixels).
    Disc {
        cx: f32,
        cy: f32,
        r: f32,
    },
}

/// A primitive ready for the tile rasterizer.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Prim {
    pub bbox: PixRect,
    pub coverage: Coverage,
    pub front: bool,
    /// A filled polygon of a draw with the polygon stipple on.
    pub stippled: bool,
    pub ref_x: i32,
    pub ref_y: i32,
    pub w: Plane,
    pub z: Plane,
    pub point_coord: [Plane; 2],
    /// Index of the first input plane in the chunk's plane array.
    pub planes: u32,
}

/// A vertex output slot gathered for setup.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct SlotRef {
    pub slot: u32,
    pub clamp: bool,
    /// Take the provoking vertex's value (colour under flat shading).
    pub flat: bool,
}

/// A fragment input: indices into the gathered slots.
#[derive(Clone, Copy, Debug)]
pub(crate) struct InputRef {
    pub front: usize,
    pub back: usize,
    pub flat: bool,
    /// `FragInput::sprite_coord`.
    pub sprite: Option<u8>,
}

/// The polygon offset of a draw, with the depth buffer's minimum resolvable difference.
#[derive(Clone, Copy, Debug)]
pub(crate) struct DepthOffset {
    pub state: PolygonOffset,
    /// The depth buffer stores floats (`r` depends on the polygon's depth), else 24-bit.
    pub float_depth: bool,
}

impl DepthOffset {
    /// `factor * slope + r * units` for a polygon whose largest depth is `z_max`.
    pub fn value(&self, slope: f64, z_max: f64) -> f64 {
        let r = if self.float_depth {
            // 2^(e - 23) for the exponent e of z_max (GL 4.x's rule for float buffers, which
            // llvmpipe follows; GL 2.1 has none); zero depth takes the smallest normal's.
            let e = if z_max > 0.0 {
                z_max.log2().floor().max(-126.0)
            } else {
                -126.0
            };
            (e - 23.0).exp2()
        } else {
            1.0 / f64::from((1u32 << 24) - 1)
        };
        f64::from(self.state.factor) * slope + r * f64::from(self.state.units)
    }
}

/// Per-draw constants of setup.
pub(crate) struct Setup {
    pub mode: PrimitiveMode,
    /// Viewport transform: window = ndc * scale + offset, for x, y, z.
    pub scale: [f64; 3],
    pub offset: [f64; 3],
    /// Where triangles and lines may produce fragments (viewport, scissor, framebuffer).
    pub rect: PixRect,
    /// Where points may (scissor, framebuffer: wide points may leave the viewport).
    pub point_rect: PixRect,
    /// The viewport: lines wider than a pixel are cut to it before they are widened.
    pub viewport: PixRect,
    pub clip: ClipPlanes,
    pub user_planes: [[f64; 4]; MAX_CLIP_PLANES],
    pub cull: Option<CullFace>,
    pub ccw_is_front: bool,
    pub two_side: bool,
    pub slots: Vec<SlotRef>,
    pub inputs: Vec<InputRef>,
    pub position: u32,
    pub point_size: Option<u32>,
    pub clip_vertex: Option<u32>,
    pub point: PointState,
    pub line: LineState,
    /// The aliased line width: `line.width` rounded, at least 1.
    pub line_width: i64,
    /// Line stipple on: setup runs as one task, in primitive order.
    pub stippled: bool,
    /// Front and back.
    pub polygon_mode: [PolygonMode; 2],
    pub depth_offset: DepthOffset,
    /// `GL_POLYGON_STIPPLE` is on: filled polygons are marked `stippled`.
    pub polygon_stipple: bool,
    pub tiles_x: u32,
}

/// Per-task scratch: two clipping buffers, the provoking vertex's attributes and the line
/// stipple counter.
pub(crate) struct Scratch {
    poly: Polygon,
    tmp: Polygon,
    flat: Vec<f32>,
    stipple: u32,
}

impl Scratch {
    pub fn new(n_attr: usize) -> Self {
        Self {
            poly: Polygon::new(n_attr),
            tmp: Polygon::new(n_attr),
            flat: vec![0.0; n_attr],
            stipple: 0,
        }
    }

    /// The clip polygon `gather` loads and its clipping scratch, for feedback.
    pub(crate) fn polygons(&mut self) -> (&mut Polygon, &mut Polygon) {
        (&mut self.poly, &mut self.tmp)
    }
}

#[inline]
fn floor_div(a: i64, b: i64) -> i64 {
    a.div_euclid(b)
}

/// Window coordinate to fixed point. The clamp only acts on values the guard band already
/// excluded up to rounding; NaN cannot reach here (clip drops it) but would map to 0.
#[inline]
fn snap(v: f64) -> i64 {
    let x = v.clamp(-COORD_LIMIT, COORD_LIMIT) * FIXED_ONE as f64;
    // `x.round()` without the libm call it is on baseline x86-64: truncate, then step by
    // the exact remainder (|x| < 2^25, so `x - t` is exact).
    let t = x as i64;
    let r = x - t as f64;
    t + i64::from(r >= 0.5) - i64::from(r <= -0.5)
}

impl Setup {
    /// Whether the vertex stage should compute [`PostVertex`]es for this draw: triangles
    /// without user clip planes (their outcodes need per-vertex distances, and the clipped
    /// path is rare enough that they go the general way).
    pub fn wants_post_vertices(&self) -> bool {
        prim::shape(self.mode) == Shape::Triangle && self.clip.n_user == 0 && !self.unfilled()
    }

    /// Some face's polygons are drawn as points or lines.
    fn unfilled(&self) -> bool {
        self.polygon_mode != [PolygonMode::Fill; 2]
    }

    /// The window transform and outcode of a vertex at clip position `pos`.
    #[inline]
    pub fn post_vertex(&self, pos: [f32; 4]) -> PostVertex {
        let v = ClipVertex {
            pos: pos.map(f64::from),
            ..ClipVertex::default()
        };
        let finite = v.pos.iter().all(|p| p.is_finite());
        let outside = if self.clip.n_user == 0 {
            self.clip.view_outcode(&v.pos)
        } else {
            self.clip.outcode(&v)
        };
        let code = outside | if finite { 0 } else { NOT_FINITE };
        let (x, y, z, iw) = self.window(&v);
        PostVertex {
            // `snap` keeps fixed-point coordinates within ±2^24.
            x: x as i32,
            y: y as i32,
            code,
            z,
            iw,
        }
    }

    /// Sets up primitives `range` into `chunk`; `edge_flags` is [`crate::Draw::edge_flags`].
    pub fn run(
        &self,
        shaded: &Shaded,
        elements: &Elements,
        edge_flags: Option<&[bool]>,
        range: std::ops::Range<usize>,
        sc: &mut Scratch,
        chunk: &mut Chunk,
    ) {
        let n_elem = elements.len();
        let shape = prim::shape(self.mode);
        let nv = match shape {
            Shape::Point => 1,
            Shape::Line => 2,
            Shape::Triangle => 3,
        };
        let post = shaded.post_vertices();
        chunk.prims.reserve(range.len());
        chunk.planes.reserve(range.len() * self.inputs.len());
        for i in range {
            let a = prim::get(self.mode, n_elem, i);
            chunk.stats.primitives += 1;
            let before = chunk.stats.primitives_rasterized;
            let triangle = post.map(|post| {
                // Arrays spelled out: `[T; 3]::map` was not inlined here and cost about 9 %
                // of a vertex-bound frame in its closure calls.
                let vertex = |k: usize| shaded.vertex_of(elements, a.verts[k]);
                let v = [vertex(0), vertex(1), vertex(2)];
                let p = [
                    &post[v[0] as usize],
                    &post[v[1] as usize],
                    &post[v[2] as usize],
                ];
                (v, p)
            });
            // All three vertices outside one clip plane: nothing of the triangle is
            // visible (the trivial reject), so its attributes are not gathered for clipping.
            if triangle.is_some_and(|(_, p)| p[0].code & p[1].code & p[2].code != 0) {
                chunk.stats.primitives_dropped += 1;
                continue;
            }
            let unclipped = triangle.filter(|(_, p)| p[0].code | p[1].code | p[2].code == 0);
            if let Some((v, p)) = unclipped {
                self.unclipped_triangle(shaded, elements, &a, v, p, chunk);
            } else if self.gather(shaded, elements, &a, nv, sc) {
                // GL 2.1 section 3.4.2: the stipple restarts with each glBegin and each
                // separate segment; a polygon outline restarts it with each polygon.
                let restart = match shape {
                    Shape::Line => self.mode == PrimitiveMode::Lines || i == 0,
                    Shape::Triangle => prim::starts_polygon(self.mode, i),
                    Shape::Point => false,
                };
                if restart {
                    sc.stipple = 0;
                }
                match shape {
                    Shape::Point => self.point(sc, chunk),
                    Shape::Line => self.line(sc, chunk),
                    Shape::Triangle => {
                        if self.unfilled() {
                            self.mark_edges(&a, i, n_elem, edge_flags, sc);
                        }
                        self.polygon(sc, chunk)
                    }
                }
            }
            if chunk.stats.primitives_rasterized == before {
                chunk.stats.primitives_dropped += 1;
            }
        }
    }

    /// Sets the edge flags of the gathered triangle `i`: its polygon's boundary edges that
    /// the elements' flags do not turn off.
    #[inline(never)]
    pub(crate) fn mark_edges(
        &self,
        a: &prim::Assembled,
        i: usize,
        n_elem: usize,
        edge_flags: Option<&[bool]>,
        sc: &mut Scratch,
    ) {
        let (boundary, flagged) = prim::boundary_edges(self.mode, n_elem, i);
        for (k, e) in sc.poly.edge[..3].iter_mut().enumerate() {
            let flag = match edge_flags {
                Some(f) if flagged => f.get(a.verts[k]).copied().unwrap_or(true),
                _ => true,
            };
            *e = boundary[k] && flag;
        }
    }

    /// A triangle inside every clip plane, straight from the shaded vertices: what
    /// `gather` and `polygon` do for it, without the copies into a clip polygon.
    fn unclipped_triangle(
        &self,
        shaded: &Shaded,
        elements: &Elements,
        a: &prim::Assembled,
        v: [u32; 3],
        p: [&PostVertex; 3],
        chunk: &mut Chunk,
    ) {
        let win = |q: &PostVertex| (i64::from(q.x), i64::from(q.y), q.z, q.iw);
        let win = [win(p[0]), win(p[1]), win(p[2])];
        let area = cross(&win[0], &win[1], &win[2]);
        if area == 0 {
            return;
        }
        let front = (area > 0) == self.ccw_is_front;
        if self.culled(front) {
            return;
        }
        let provoking = shaded.vertex_of(elements, a.provoking);
        let attr = |k: usize, s: usize| {
            let slot = &self.slots[s];
            let x = shaded.get(if slot.flat { provoking } else { v[k] }, slot.slot);
            if slot.clamp {
                saturate(x)
            } else {
                x
            }
        };
        self.triangle(win, attr, front, self.two_side && !front, chunk);
    }

    pub(crate) fn culled(&self, front: bool) -> bool {
        match self.cull {
            Some(CullFace::FrontAndBack) => true,
            Some(CullFace::Front) => front,
            Some(CullFace::Back) => !front,
            None => false,
        }
    }

    /// Loads the primitive's vertices into `sc.poly`; false if a position is not finite.
    pub(crate) fn gather(
        &self,
        shaded: &Shaded,
        elements: &Elements,
        a: &prim::Assembled,
        nv: usize,
        sc: &mut Scratch,
    ) -> bool {
        let poly = &mut sc.poly;
        poly.n = nv;
        // Points, and the vertices of polygons that may be drawn as points, need their sizes.
        let sizes = nv == 1 || self.polygon_mode.contains(&PolygonMode::Point);
        for k in 0..nv {
            let v = shaded.vertex_of(elements, a.verts[k]);
            let cv = &mut poly.verts[k];
            for j in 0..4 {
                cv.pos[j] = f64::from(shaded.get(v, self.position + j as u32));
            }
            if !cv.pos.iter().all(|p| p.is_finite()) {
                return false;
            }
            if sizes {
                poly.point_size[k] = self.point_size_of(shaded, v);
            }
            if self.clip.n_user > 0 {
                let src = self.clip_vertex.unwrap_or(self.position);
                let e: [f64; 4] = std::array::from_fn(|j| f64::from(shaded.get(v, src + j as u32)));
                for (u, plane) in self.user_planes[..self.clip.n_user].iter().enumerate() {
                    // NaN distances are outside (see `ClipPlanes::outcode`).
                    cv.user[u] =
                        plane[0] * e[0] + plane[1] * e[1] + plane[2] * e[2] + plane[3] * e[3];
                }
            }
            let attrs = poly.attr_mut(k);
            for (d, s) in attrs.iter_mut().zip(&self.slots) {
                let x = shaded.get(v, s.slot);
                *d = if s.clamp { saturate(x) } else { x };
            }
        }
        if self.slots.iter().any(|s| s.flat) {
            let v = shaded.vertex_of(elements, a.provoking);
            for (d, s) in sc.flat.iter_mut().zip(&self.slots) {
                let x = shaded.get(v, s.slot);
                *d = if s.clamp { saturate(x) } else { x };
            }
            for k in 0..nv {
                let attrs = poly.attr_mut(k);
                for ((d, s), &f) in attrs.iter_mut().zip(&self.slots).zip(&sc.flat) {
                    if s.flat {
                        *d = f;
                    }
                }
            }
        }
        true
    }

    /// The size of the point at shaded vertex `v`: its `gl_PointSize` under
    /// `GL_VERTEX_PROGRAM_POINT_SIZE`, else `glPointSize`; clamped to the supported range.
    fn point_size_of(&self, shaded: &Shaded, v: u32) -> f32 {
        let size = match self.point_size {
            Some(slot) if self.point.program_size => shaded.get(v, slot),
            _ => self.point.size,
        };
        if size.is_nan() {
            1.0
        } else {
            size.clamp(1.0, MAX_POINT_SIZE)
        }
    }

    /// Window position of a clip vertex: fixed-point x, y; depth; 1/w.
    #[inline]
    fn window(&self, v: &ClipVertex) -> (i64, i64, f64, f64) {
        let iw = 1.0 / v.pos[3];
        let x = v.pos[0] * iw * self.scale[0] + self.offset[0];
        let y = v.pos[1] * iw * self.scale[1] + self.offset[1];
        let z = (v.pos[2] * iw * self.scale[2] + self.offset[2]).clamp(0.0, 1.0);
        (snap(x), snap(y), z, iw)
    }

    fn polygon(&self, sc: &mut Scratch, chunk: &mut Chunk) {
        let poly = &mut sc.poly;
        let mut any_out = 0;
        let mut all_out = !0;
        for k in 0..3 {
            let code = self.clip.outcode(&poly.verts[k]);
            any_out |= code;
            all_out &= code;
        }
        if all_out != 0 {
            return;
        }
        if any_out != 0 {
            clip_polygon(&self.clip, any_out, poly, &mut sc.tmp);
            if poly.n < 3 {
                return;
            }
        }
        let n = poly.n;
        let mut win = [(0i64, 0i64, 0f64, 0f64); MAX_CLIPPED_VERTICES];
        for (w, v) in win.iter_mut().zip(&poly.verts[..n]) {
            *w = self.window(v);
        }
        // Twice the polygon's signed area in fixed point; each term is below 2^52.
        let mut area: i128 = 0;
        for i in 1..n - 1 {
            area += i128::from(cross(&win[0], &win[i], &win[i + 1]));
        }
        if area == 0 {
            return;
        }
        let front = (area > 0) == self.ccw_is_front;
        if self.culled(front) {
            return;
        }
        let back_inputs = self.two_side && !front;
        let mode = self.polygon_mode[usize::from(!front)];
        if mode != PolygonMode::Fill {
            let enabled = match mode {
                PolygonMode::Point => self.depth_offset.state.point,
                _ => self.depth_offset.state.line,
            };
            let z_offset = if enabled {
                let z_max = win[..n].iter().fold(0.0f64, |m, w| m.max(w.2));
                self.depth_offset.value(polygon_slope(&win[..n]), z_max)
            } else {
                0.0
            };
            for k in 0..n {
                if !poly.edge[k] {
                    continue;
                }
                if mode == PolygonMode::Point {
                    let v = &poly.verts[k];
                    let (attrs, size) = (poly.attr(k), poly.point_size[k]);
                    self.emit_point(v, attrs, size, back_inputs, front, z_offset, chunk);
                } else {
                    let j = (k + 1) % n;
                    let (aa, ab) = (poly.attr(k), poly.attr(j));
                    let ends = (win[k], win[j]);
                    let stipple = &mut sc.stipple;
                    self.segment(ends, aa, ab, back_inputs, front, z_offset, stipple, chunk);
                }
            }
            return;
        }
        for i in 1..n - 1 {
            let idx = [0, i, i + 1];
            let attr = |k: usize, s: usize| poly.attr(idx[k])[s];
            self.triangle(idx.map(|k| win[k]), attr, front, back_inputs, chunk);
        }
    }

    /// Edge functions, bounding box, coverage and planes of one triangle in window space;
    /// `attr(k, s)` is gathered slot `s` of vertex `k` (already clamped, and the provoking
    /// vertex's value for flat slots).
    fn triangle(
        &self,
        win: [(i64, i64, f64, f64); 3],
        attr: impl Fn(usize, usize) -> f32,
        front: bool,
        back_inputs: bool,
        chunk: &mut Chunk,
    ) {
        let area = cross(&win[0], &win[1], &win[2]);
        if area == 0 {
            return;
        }
        // Counter-clockwise from here on, so that the inside of every edge is its left.
        let ids = if area < 0 { [0, 2, 1] } else { [0, 1, 2] };
        let v = [win[ids[0]], win[ids[1]], win[ids[2]]];
        let mut edges = [Edge::default(); 3];
        for (k, e) in edges.iter_mut().enumerate() {
            let (xa, ya) = (v[k].0, v[k].1);
            let (xb, yb) = (v[(k + 1) % 3].0, v[(k + 1) % 3].1);
            let (dx, dy) = (xb - xa, yb - ya);
            let top_left = dy < 0 || (dy == 0 && dx < 0);
            *e = Edge {
                a: -dy * FIXED_ONE,
                b: dx * FIXED_ONE,
                c: dx * (HALF - ya) - dy * (HALF - xa) - i64::from(!top_left),
            };
        }
        let (xmin, xmax) = (
            v[0].0.min(v[1].0).min(v[2].0),
            v[0].0.max(v[1].0).max(v[2].0),
        );
        let (ymin, ymax) = (
            v[0].1.min(v[1].1).min(v[2].1),
            v[0].1.max(v[1].1).max(v[2].1),
        );
        let bbox = PixRect {
            x0: (floor_div(xmin - HALF - 1, FIXED_ONE) + 1) as i32,
            y0: (floor_div(ymin - HALF - 1, FIXED_ONE) + 1) as i32,
            x1: (floor_div(xmax - HALF, FIXED_ONE) + 1) as i32,
            y1: (floor_div(ymax - HALF, FIXED_ONE) + 1) as i32,
        }
        .intersect(&self.rect);
        if bbox.is_empty() {
            return;
        }
        let coverage = if bbox.x1 - bbox.x0 <= MASK_SIDE && bbox.y1 - bbox.y0 <= MASK_SIDE {
            let mask = small_coverage(&edges, &bbox);
            if mask == 0 {
                // Rasterized here, and no pixel centre is inside.
                chunk.stats.primitives_rasterized += 1;
                return;
            }
            Coverage::Mask(mask)
        } else {
            Coverage::Triangle(edges)
        };
        let (rx, ry) = (bbox.x0, bbox.y0);
        let to_px = |f: i64| f as f64 / FIXED_ONE as f64;
        let (x0, y0) = (to_px(v[0].0), to_px(v[0].1));
        let (ex1, ey1) = (to_px(v[1].0) - x0, to_px(v[1].1) - y0);
        let (ex2, ey2) = (to_px(v[2].0) - x0, to_px(v[2].1) - y0);
        let inv_area = 1.0 / (ex1 * ey2 - ex2 * ey1);
        let (fx, fy) = (f64::from(rx) + 0.5 - x0, f64::from(ry) + 0.5 - y0);
        let plane = |f0: f64, f1: f64, f2: f64| -> Plane {
            let (d1, d2) = (f1 - f0, f2 - f0);
            let dx = (d1 * ey2 - d2 * ey1) * inv_area;
            let dy = (d2 * ex1 - d1 * ex2) * inv_area;
            Plane {
                a: (f0 + dx * fx + dy * fy) as f32,
                dx: dx as f32,
                dy: dy as f32,
            }
        };
        let iw = [v[0].3, v[1].3, v[2].3];
        let w = plane(iw[0], iw[1], iw[2]);
        let z = plane(v[0].2, v[1].2, v[2].2);
        let first_plane = chunk.planes.len() as u32;
        for inp in &self.inputs {
            let s = if back_inputs { inp.back } else { inp.front };
            let p = if inp.flat {
                let c = attr(ids[0], s);
                Plane {
                    a: c * w.a,
                    dx: c * w.dx,
                    dy: c * w.dy,
                }
            } else {
                let f = [
                    f64::from(attr(ids[0], s)),
                    f64::from(attr(ids[1], s)),
                    f64::from(attr(ids[2], s)),
                ];
                plane(f[0] * iw[0], f[1] * iw[1], f[2] * iw[2])
            };
            chunk.planes.push(p);
        }
        chunk.push(
            Prim {
                bbox,
                coverage,
                front,
                stippled: self.polygon_stipple,
                ref_x: rx,
                ref_y: ry,
                w,
                z,
                point_coord: [Plane::default(); 2],
                planes: first_plane,
            },
            self.tiles_x,
        );
    }

    /// Adds the polygon offset to the depth planes of the filled triangles among `prims`
    /// (called after [`Setup::run`] when `GL_POLYGON_OFFSET_FILL` is on), so that the
    /// triangle path is the same with and without it. The largest depth (which `r` depends
    /// on for float buffers only) is approximated by the depth plane's largest value at the
    /// centres of the bounding box's corner pixels, clamped to [0, 1]: within the plane's
    /// slope times a pixel or so of the vertices' largest, so `r` may be one power of two
    /// off where that depth is near a power of two.
    #[cold]
    #[inline(never)]
    pub fn offset_filled(&self, prims: &mut [Prim]) {
        for p in prims {
            if !matches!(p.coverage, Coverage::Triangle(_) | Coverage::Mask(_)) {
                continue;
            }
            let z = &mut p.z;
            let (w, h) = (
                (p.bbox.x1 - p.bbox.x0 - 1) as f32,
                (p.bbox.y1 - p.bbox.y0 - 1) as f32,
            );
            let corners = [z.at(0.0, 0.0), z.at(w, 0.0), z.at(0.0, h), z.at(w, h)];
            let z_max = corners.iter().fold(0.0f32, |m, &c| m.max(c)).min(1.0);
            let slope = f64::from(z.dx.abs().max(z.dy.abs()));
            z.a = (f64::from(z.a) + self.depth_offset.value(slope, f64::from(z_max))) as f32;
        }
    }

    fn line(&self, sc: &mut Scratch, chunk: &mut Chunk) {
        let poly = &mut sc.poly;
        let c0 = self.clip.outcode(&poly.verts[0]);
        let c1 = self.clip.outcode(&poly.verts[1]);
        if c0 & c1 != 0 {
            return;
        }
        if (c0 | c1) != 0 && !clip_segment(&self.clip, c0 | c1, poly, &mut sc.tmp) {
            return;
        }
        let ends = (self.window(&poly.verts[0]), self.window(&poly.verts[1]));
        let poly = &sc.poly;
        let stipple = &mut sc.stipple;
        self.segment(
            ends,
            poly.attr(0),
            poly.attr(1),
            false,
            true,
            0.0,
            stipple,
            chunk,
        );
    }

    /// A line from `ends.0` to `ends.1` with the gathered attributes of its two ends:
    /// aliased of the rounded width (diamond exit, replicated in the minor direction) or
    /// antialiased, stippled from `*stipple` on (which it advances by its fragment count).
    #[allow(clippy::too_many_arguments)]
    #[inline(never)]
    fn segment(
        &self,
        ends: (Win, Win),
        attr_a: &[f32],
        attr_b: &[f32],
        back_inputs: bool,
        front: bool,
        z_offset: f64,
        stipple: &mut u32,
        chunk: &mut Chunk,
    ) {
        let (a, b) = ends;
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        if dx == 0 && dy == 0 {
            return;
        }
        // GL clips the segment to the view volume and widens what remains, so a wide line's
        // fragments may leave the viewport (not the scissor or the window). Width-1 lines
        // keep the viewport as their raster rectangle, which gives the same pixels.
        let wide = self.line.smooth || self.line_width > 1;
        let (ca, cb, rect) = if wide {
            match self.clip_to_viewport(a, b) {
                Some((ca, cb)) => (ca, cb, self.point_rect),
                None => return,
            }
        } else {
            (a, b, self.rect)
        };
        let to_px = |f: i64| f as f64 / FIXED_ONE as f64;
        let (coverage, bbox) = if self.line.smooth {
            let (a, b) = (ca, cb);
            let width = f64::from(self.line.width).clamp(1.0, f64::from(MAX_LINE_WIDTH));
            let (ax, ay, bx, by) = (to_px(a.0), to_px(a.1), to_px(b.0), to_px(b.1));
            let len = (bx - ax).hypot(by - ay);
            let reach = width / 2.0 + 1.0;
            let bbox = PixRect {
                x0: (ax.min(bx) - reach).floor() as i32,
                y0: (ay.min(by) - reach).floor() as i32,
                x1: (ax.max(bx) + reach).ceil() as i32,
                y1: (ay.max(by) + reach).ceil() as i32,
            };
            let run = self.stippled.then(|| {
                let start = *stipple;
                *stipple = stipple.wrapping_add(len.ceil() as u32);
                start
            });
            let line = SmoothLine {
                cx: ((ax + bx) / 2.0) as f32,
                cy: ((ay + by) / 2.0) as f32,
                ux: ((bx - ax) / len) as f32,
                uy: ((by - ay) / len) as f32,
                half_len: (len / 2.0) as f32,
                half_width: (width / 2.0) as f32,
                stipple: run,
            };
            (Coverage::SmoothLine(line), bbox)
        } else {
            let (a, b) = (ca, cb);
            let w = self.line_width;
            let y_major = dy.abs() > dx.abs();
            // (w - 1) / 2 pixels is a whole number of sub-pixel steps (FIXED_ONE is even).
            let shift = (w - 1) * FIXED_ONE / 2;
            let (sx, sy) = if y_major { (shift, 0) } else { (0, shift) };
            let mut seg = Segment {
                xa: a.0 - sx,
                ya: a.1 - sy,
                xb: b.0 - sx,
                yb: b.1 - sy,
                width: w as i32,
                stipple: None,
            };
            if self.stippled {
                let (first, count) = crate::tile::produced_run(&seg, y_major);
                seg.stipple = Some(StippleRun {
                    first: first as i32,
                    step: if y_major {
                        (seg.yb - seg.ya).signum() as i32
                    } else {
                        (seg.xb - seg.xa).signum() as i32
                    },
                    counter: *stipple,
                });
                *stipple = stipple.wrapping_add(count);
            }
            // Fragments lie within one pixel of the segment's extent, and the replicated
            // ones up to w - 1 further in the minor direction.
            let (ex, ey) = if y_major { (w - 1, 0) } else { (0, w - 1) };
            let bbox = PixRect {
                x0: floor_div(seg.xa.min(seg.xb), FIXED_ONE) as i32 - 1,
                y0: floor_div(seg.ya.min(seg.yb), FIXED_ONE) as i32 - 1,
                x1: (floor_div(seg.xa.max(seg.xb), FIXED_ONE) + 2 + ex) as i32,
                y1: (floor_div(seg.ya.max(seg.yb), FIXED_ONE) + 2 + ey) as i32,
            };
            (Coverage::Line(seg), bbox)
        };
        let bbox = bbox.intersect(&rect);
        if bbox.is_empty() {
            return;
        }
        let (rx, ry) = (bbox.x0, bbox.y0);
        // t = ((p - a) . (b - a)) / |b - a|^2 at pixel centres (GL 2.1 eq. 3.5), of the
        // unshifted segment.
        let (fdx, fdy) = (to_px(dx), to_px(dy));
        let len2 = fdx * fdx + fdy * fdy;
        let (px, py) = (
            f64::from(rx) + 0.5 - to_px(a.0),
            f64::from(ry) + 0.5 - to_px(a.1),
        );
        let (t0, tdx, tdy) = ((px * fdx + py * fdy) / len2, fdx / len2, fdy / len2);
        let plane = |fa: f64, fb: f64| -> Plane {
            let d = fb - fa;
            Plane {
                a: (fa + d * t0) as f32,
                dx: (d * tdx) as f32,
                dy: (d * tdy) as f32,
            }
        };
        let w = plane(a.3, b.3);
        let z = plane(a.2 + z_offset, b.2 + z_offset);
        let first_plane = chunk.planes.len() as u32;
        for inp in &self.inputs {
            let s = if back_inputs { inp.back } else { inp.front };
            let p = if inp.flat {
                let c = attr_a[s];
                Plane {
                    a: c * w.a,
                    dx: c * w.dx,
                    dy: c * w.dy,
                }
            } else {
                plane(f64::from(attr_a[s]) * a.3, f64::from(attr_b[s]) * b.3)
            };
            chunk.planes.push(p);
        }
        chunk.push(
            Prim {
                bbox,
                coverage,
                front,
                stippled: false,
                ref_x: rx,
                ref_y: ry,
                w,
                z,
                point_coord: [Plane::default(); 2],
                planes: first_plane,
            },
            self.tiles_x,
        );
    }

    fn point(&self, sc: &mut Scratch, chunk: &mut Chunk) {
        let poly = &sc.poly;
        let v = &poly.verts[0];
        self.emit_point(v, poly.attr(0), poly.point_size[0], false, true, 0.0, chunk);
    }

    /// The part of the window-space segment `a`-`b` inside the viewport (Liang-Barsky on its
    /// four sides, in sub-pixel units), or `None`; depth and `1/w` are left alone (the
    /// attribute planes come from the whole segment).
    fn clip_to_viewport(&self, a: Win, b: Win) -> Option<(Win, Win)> {
        let f = FIXED_ONE as f64;
        let v = &self.viewport;
        let (ax, ay) = (a.0 as f64, a.1 as f64);
        let (dx, dy) = ((b.0 - a.0) as f64, (b.1 - a.1) as f64);
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for (p, q) in [
            (-dx, ax - f64::from(v.x0) * f),
            (dx, f64::from(v.x1) * f - ax),
            (-dy, ay - f64::from(v.y0) * f),
            (dy, f64::from(v.y1) * f - ay),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    return None;
                }
            } else if p < 0.0 {
                t0 = t0.max(q / p);
            } else {
                t1 = t1.min(q / p);
            }
        }
        if t0 >= t1 {
            return None;
        }
        let at = |t: f64, e: Win| {
            let x = (ax + t * dx).round() as i64;
            let y = (ay + t * dy).round() as i64;
            (x, y, e.2, e.3)
        };
        let (ca, cb) = (at(t0, a), at(t1, b));
        (ca.0 != cb.0 || ca.1 != cb.1).then_some((ca, cb))
    }

    /// A point at clip vertex `v` (dropped unless inside the view volume) of diameter
    /// `size` with gathered attributes `attrs`.
    #[allow(clippy::too_many_arguments)]
    #[inline(never)]
    fn emit_point(
        &self,
        v: &ClipVertex,
        attrs: &[f32],
        size: f32,
        back_inputs: bool,
        front: bool,
        z_offset: f64,
        chunk: &mut Chunk,
    ) {
        if !self.clip.point_visible(v) {
            return;
        }
        let (x, y, z, iw) = self.window(v);
        let (xw, yw) = (x as f64 / FIXED_ONE as f64, y as f64 / FIXED_ONE as f64);
        let size = f64::from(size);
        let smooth = self.point.smooth && !self.point.sprite;
        let (x0, y0, side_x, side_y) = if self.point.sprite {
            // Pixels whose centres lie in the square [c - size/2, c + size/2), per axis.
            let lo = |c: f64| (c - size / 2.0 - 0.5).ceil();
            let hi = |c: f64| (c + size / 2.0 - 0.5).ceil();
            (lo(xw), lo(yw), hi(xw) - lo(xw), hi(yw) - lo(yw))
        } else if smooth {
            // Every pixel the disc may touch.
            let lo = |c: f64| (c - size / 2.0).floor();
            let hi = |c: f64| (c + size / 2.0).ceil();
            (lo(xw), lo(yw), hi(xw) - lo(xw), hi(yw) - lo(yw))
        } else {
            // GL 2.1 section 3.3: the size is rounded; odd sizes centre on the pixel holding
            // the point, even sizes on the nearest pixel corner.
            let w = size.round().max(1.0);
            let start = |c: f64| {
                if w % 2.0 == 1.0 {
                    c.floor() - (w - 1.0) / 2.0
                } else {
                    (c + 0.5).floor() - w / 2.0
                }
            };
            (start(xw), start(yw), w, w)
        };
        let bbox = PixRect {
            x0: x0 as i32,
            y0: y0 as i32,
            x1: (x0 + side_x) as i32,
            y1: (y0 + side_y) as i32,
        }
        .intersect(&self.point_rect);
        if bbox.is_empty() {
            return;
        }
        let (rx, ry) = (bbox.x0, bbox.y0);
        let point_coord = if self.point.sprite {
            // GL 2.1 eq. 3.4: s = 1/2 + (x_f + 1/2 - x_w) / size, t likewise with the sign
            // chosen by the coordinate origin.
            let s = Plane {
                a: (0.5 + (f64::from(rx) + 0.5 - xw) / size) as f32,
                dx: (1.0 / size) as f32,
                dy: 0.0,
            };
            let sign = match self.point.origin {
                PointOrigin::UpperLeft => -1.0,
                PointOrigin::LowerLeft => 1.0,
            };
            let t = Plane {
                a: (0.5 + sign * (f64::from(ry) + 0.5 - yw) / size) as f32,
                dx: 0.0,
                dy: (sign / size) as f32,
            };
            [s, t]
        } else {
            [Plane::default(); 2]
        };
        let w = Plane::constant(iw as f32);
        let first_plane = chunk.planes.len() as u32;
        for inp in &self.inputs {
            let p = match inp.sprite {
                // `(s, t, 0, 1)` as value / w: the screen-linear planes times the constant 1/w.
                Some(c) if self.point.sprite => match c {
                    0 | 1 => {
                        let q = point_coord[usize::from(c)];
                        let iw = iw as f32;
                        Plane {
                            a: q.a * iw,
                            dx: q.dx * iw,
                            dy: q.dy * iw,
                        }
                    }
                    2 => Plane::constant(0.0),
                    _ => w,
                },
                _ => {
                    let s = if back_inputs { inp.back } else { inp.front };
                    Plane::constant((f64::from(attrs[s]) * iw) as f32)
                }
            };
            chunk.planes.push(p);
        }
        let coverage = if smooth {
            Coverage::Disc {
                cx: xw as f32,
                cy: yw as f32,
                r: (size / 2.0) as f32,
            }
        } else {
            Coverage::Rect
        };
        chunk.push(
            Prim {
                bbox,
                coverage,
                front,
                stippled: false,
                ref_x: rx,
                ref_y: ry,
                w,
                z: Plane::constant((z + z_offset) as f32),
                point_coord,
                planes: first_plane,
            },
            self.tiles_x,
        );
    }
}

/// The depth slope `max(|dz/dx|, |dz/dy|)` of a window-space polygon, from the first of
/// its fan triangles with an area.
fn polygon_slope(win: &[Win]) -> f64 {
    for i in 1..win.len().saturating_sub(1) {
        let slope = triangle_slope(&[win[0], win[i], win[i + 1]]);
        if let Some(s) = slope {
            return s;
        }
    }
    0.0
}

/// `max(|dz/dx|, |dz/dy|)` of a triangle's depth plane, `None` if it has no area.
fn triangle_slope(v: &[Win; 3]) -> Option<f64> {
    let to_px = |f: i64| f as f64 / FIXED_ONE as f64;
    let (ex1, ey1) = (to_px(v[1].0 - v[0].0), to_px(v[1].1 - v[0].1));
    let (ex2, ey2) = (to_px(v[2].0 - v[0].0), to_px(v[2].1 - v[0].1));
    let det = ex1 * ey2 - ex2 * ey1;
    if det == 0.0 {
        return None;
    }
    let (d1, d2) = (v[1].2 - v[0].2, v[2].2 - v[0].2);
    let dzdx = (d1 * ey2 - d2 * ey1) / det;
    let dzdy = (d2 * ex1 - d1 * ex2) / det;
    Some(dzdx.abs().max(dzdy.abs()))
}
/// The coverage of a triangle within its (at most [`MASK_SIDE`]-square) bounding box, in
/// the layout of [`Coverage::Mask`], on the widest build this CPU runs.
#[inline]
fn small_coverage(edges: &[Edge; 3], b: &PixRect) -> u64 {
    #[cfg(target_arch = "x86_64")]
    if crate::avx2::enabled() {
        // SAFETY: `enabled` checked that the CPU has AVX2.
        return unsafe { crate::avx2::small_coverage(edges, b) };
    }
    small_coverage_steps(edges, b)
}

/// [`small_coverage`] in baseline x86-64: the edge functions stepped exactly, pixel by pixel.
pub(crate) fn small_coverage_steps(edges: &[Edge; 3], b: &PixRect) -> u64 {
    let mut row = edges.map(|e| e.at(i64::from(b.x0), i64::from(b.y0)));
    let mut mask = 0u64;
    for j in 0..b.y1 - b.y0 {
        let mut v = row;
        for i in 0..b.x1 - b.x0 {
            mask |= u64::from((v[0] | v[1] | v[2]) >= 0) << (MASK_SIDE * j + i);
            for (vk, e) in v.iter_mut().zip(edges) {
                *vk += e.a;
            }
        }
        for (rk, e) in row.iter_mut().zip(edges) {
            *rk += e.b;
        }
    }
    mask
}

/// Twice the signed area of a window-space triangle, in fixed point squared.
#[inline]
fn cross(a: &(i64, i64, f64, f64), b: &(i64, i64, f64, f64), c: &(i64, i64, f64, f64)) -> i64 {
    (b.0 - a.0) * (c.1 - a.1) - (c.0 - a.0) * (b.1 - a.1)
}

const _: () = assert!(
    SUBPIXEL_BITS == 8,
    "HALF and the fixed-point budget in limits assume 8 bits"
);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn snap_rounds_half_away_from_zero() {
        let cases: [f64; 11] = [
            0.0,
            1.0 / 512.0,
            -1.0 / 512.0,
            3.0 / 512.0,
            -3.0 / 512.0,
            0.3,
            -0.3,
            8191.998,
            -32768.5,
            1e9,
            -1e9,
        ];
        for v in cases {
            let want = (v.clamp(-COORD_LIMIT, COORD_LIMIT) * 256.0).round() as i64;
            assert_eq!(snap(v), want, "{v}");
        }
        assert_eq!(snap(f64::NAN), 0);
    }
}
