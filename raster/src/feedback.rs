//! Feedback and selection (GL 2.1 §5.2, §5.3): the front half of a draw — vertex shading,
//! primitive assembly, clipping, culling — with each surviving primitive handed to the
//! caller in window coordinates instead of being set up and rasterized.
//!
//! The stages are the drawing path's own (`vertex::shade`, `prim`, `Setup::gather`,
//! `clip`), so feedback sees exactly the vertices and clipped polygons a draw would. The one
//! difference is the x/y clip: a draw clips at a guard band and lets the viewport rectangle
//! cut the rest, while feedback must report vertices on the view volume, so here the guard
//! planes are the volume's own `-w <= x, y <= w`. Window coordinates are not snapped to the
//! sub-pixel grid (GL feedback returns them in floating point). `glPolygonMode` turns a
//! polygon into its boundary edges or their vertices, with the rasterizer's edge flags.

use crate::clip::{clip_polygon, clip_segment, ClipPlanes};
use crate::draw::{Draw, DrawError};
use crate::limits::{MAX_CLIPPED_VERTICES, MAX_CLIP_PLANES};
use crate::pipeline_state::{FrontFace, PolygonMode, PrimitiveMode, ShadeModel};
use crate::prim::{self, Shape};
use crate::setup::{Scratch, Setup, SlotRef};
use crate::vertex::{self, SpareVertices};

/// What a fed-back primitive is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FeedbackKind {
    /// A point inside the view volume.
    Point,
    /// A clipped line segment; `reset` when it starts a new stipple pattern (each segment of
    /// `GL_LINES`, the first segment of a strip or loop), GL's `GL_LINE_RESET_TOKEN`.
    Line {
        /// Whether the stipple counter restarts at this segment.
        reset: bool,
    },
    /// A clipped, unculled triangle (quads and polygons are fanned into triangles as the
    /// rasterizer draws them); `front` is its facing in window space.
    Polygon {
        /// Whether the polygon is front-facing under `glFrontFace`.
        front: bool,
    },
}

/// A vertex of a fed-back primitive.
#[derive(Clone, Copy, Debug)]
pub struct FeedbackVertex<'a> {
    /// Window x, y, z (after the viewport and depth-range transforms) and clip-space w.
    pub window: [f64; 4],
    /// Every vertex output slot of the vertex kernel, interpolated in clip space where the
    /// clipper cut an edge; colour slots of flat-shaded draws (the fragment inputs marked
    /// `color`) hold the provoking vertex's value.
    pub outputs: &'a [f32],
}

/// One primitive that survived clipping and culling.
#[derive(Clone, Copy, Debug)]
pub struct FeedbackPrimitive<'a> {
    /// Point, line or polygon.
    pub kind: FeedbackKind,
    /// Its vertices in order: 1, 2, or 3 and more for a clipped triangle.
    pub vertices: &'a [FeedbackVertex<'a>],
}

/// The empty pixel rectangle: feedback produces no fragments.
const NOWHERE: crate::setup::PixRect = crate::setup::PixRect {
    x0: 0,
    y0: 0,
    x1: 0,
    y1: 0,
};

/// Shades and clips `draw` as [`crate::draw()`] would and calls `sink` with every primitive
/// that reaches setup, in primitive order, on the calling thread; nothing is rasterized.
/// Errors are those of a draw (bad slots, indices beyond the vertex data, the loop limit).
pub fn feedback(
    draw: &Draw,
    sink: &mut dyn FnMut(&FeedbackPrimitive<'_>),
) -> Result<(), DrawError> {
    crate::sched::validate(draw)?;
    let n_elem = draw.elements.len();
    let n_prims = prim::count(draw.mode, n_elem);
    if n_prims == 0 {
        return Ok(());
    }
    let st = draw.state;
    let (scale, offset) = crate::sched::viewport_transform(st);
    let n_out = draw.program.vertex().n_outputs;
    let flat = st.shade_model == ShadeModel::Flat;
    let is_flat = |s: u32| {
        flat && draw
            .inputs
            .iter()
            .any(|i| i.color && (i.front == s || i.back == Some(s)))
    };
    let mut user_planes = [[0.0f64; 4]; MAX_CLIP_PLANES];
    for (d, p) in user_planes.iter_mut().zip(&st.clip_planes) {
        *d = p.map(f64::from);
    }
    let setup = Setup {
        mode: draw.mode,
        scale,
        offset,
        rect: NOWHERE,
        point_rect: NOWHERE,
        viewport: NOWHERE,
        clip: ClipPlanes {
            guard: [-1.0, 1.0, -1.0, 1.0],
            n_user: st.clip_planes.len(),
        },
        user_planes,
        cull: st.cull,
        ccw_is_front: st.front_face == FrontFace::Ccw,
        two_side: st.two_side,
        slots: (0..n_out)
            .map(|slot| SlotRef {
                slot,
                clamp: false,
                flat: is_flat(slot),
            })
            .collect(),
        inputs: Vec::new(),
        position: draw.outputs.position,
        point_size: draw.outputs.point_size,
        clip_vertex: draw.outputs.clip_vertex,
        point: st.point,
        // Rasterization-only state: feedback reports geometry, not fragments.
        line: st.line,
        line_width: 1,
        stippled: false,
        polygon_mode: st.polygon_mode,
        depth_offset: crate::setup::DepthOffset {
            state: st.polygon_offset,
            float_depth: false,
        },
        polygon_stipple: false,
        tiles_x: 0,
    };
    let shaded = vertex::shade(
        draw,
        draw.program.env(),
        None,
        &mut SpareVertices::default(),
    )?;
    let shape = prim::shape(draw.mode);
    let nv = match shape {
        Shape::Point => 1,
        Shape::Line => 2,
        Shape::Triangle => 3,
    };
    let mut sc = Scratch::new(n_out as usize);
    let window = |pos: &[f64; 4]| {
        let iw = 1.0 / pos[3];
        [
            pos[0] * iw * scale[0] + offset[0],
            pos[1] * iw * scale[1] + offset[1],
            (pos[2] * iw * scale[2] + offset[2]).clamp(0.0, 1.0),
            pos[3],
        ]
    };
    for i in 0..n_prims {
        let a = prim::get(draw.mode, n_elem, i);
        if !setup.gather(&shaded, &draw.elements, &a, nv, &mut sc) {
            continue;
        }
        let unfilled = shape == Shape::Triangle && setup.polygon_mode != [PolygonMode::Fill; 2];
        if unfilled {
            setup.mark_edges(&a, i, n_elem, draw.edge_flags, &mut sc);
        }
        let (poly, tmp) = sc.polygons();
        // What to report: primitives over indices into `poly`'s vertices.
        let mut out: Vec<(FeedbackKind, Vec<usize>)> = Vec::new();
        match shape {
            Shape::Point => {
                if !setup.clip.point_visible(&poly.verts[0]) {
                    continue;
                }
                out.push((FeedbackKind::Point, vec![0]));
            }
            Shape::Line => {
                let mask = setup.clip.outcode(&poly.verts[0]) | setup.clip.outcode(&poly.verts[1]);
                if mask != 0 && !clip_segment(&setup.clip, mask, poly, tmp) {
                    continue;
                }
                let reset = draw.mode == PrimitiveMode::Lines || i == 0;
                out.push((FeedbackKind::Line { reset }, vec![0, 1]));
            }
            Shape::Triangle => {
                let codes: Vec<u32> = (0..3).map(|k| setup.clip.outcode(&poly.verts[k])).collect();
                if codes.iter().fold(!0, |a, c| a & c) != 0 {
                    continue;
                }
                let any = codes.iter().fold(0, |a, c| a | c);
                if any != 0 {
                    clip_polygon(&setup.clip, any, poly, tmp);
                    if poly.n < 3 {
                        continue;
                    }
                }
                let n = poly.n.min(MAX_CLIPPED_VERTICES);
                let w: Vec<[f64; 4]> = (0..n).map(|k| window(&poly.verts[k].pos)).collect();
                let mut area = 0.0;
                for k in 1..n - 1 {
                    let (a, b, c) = (w[0], w[k], w[k + 1]);
                    area += (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
                }
                // A zero-area triangle draws nothing, so it reaches neither sink.
                if area == 0.0 || area.is_nan() {
                    continue;
                }
                let front = (area > 0.0) == setup.ccw_is_front;
                if setup.culled(front) {
                    continue;
                }
                // glPolygonMode: the boundary edges (edge flags and clipping kept) as lines,
                // or their first vertices as points, as the rasterizer draws them.
                let edges = (0..n).filter(|&k| poly.edge[k]);
                match setup.polygon_mode[usize::from(!front)] {
                    PolygonMode::Fill => {
                        out.push((FeedbackKind::Polygon { front }, (0..n).collect()))
                    }
                    PolygonMode::Line => {
                        let first = prim::starts_polygon(draw.mode, i);
                        for (e, k) in edges.enumerate() {
                            let reset = first && e == 0;
                            out.push((FeedbackKind::Line { reset }, vec![k, (k + 1) % n]));
                        }
                    }
                    PolygonMode::Point => {
                        out.extend(edges.map(|k| (FeedbackKind::Point, vec![k])));
                    }
                }
            }
        }
        for (kind, idx) in out {
            let verts: Vec<FeedbackVertex<'_>> = idx
                .iter()
                .map(|&k| FeedbackVertex {
                    window: window(&poly.verts[k].pos),
                    outputs: poly.attr(k),
                })
                .collect();
            sink(&FeedbackPrimitive {
                kind,
                vertices: &verts,
            });
        }
    }
    Ok(())
}
