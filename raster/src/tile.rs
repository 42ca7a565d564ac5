//! Tile rasterization: one task per 64x64 tile walks the tile's primitives in draw order,
//! finds covered 4x2 blocks (triangles by a 64 → 16 → 4 trivial accept/reject descent,
//! lines by the diamond-exit rule, points as rectangles), and runs each block through the
//! fragment pipeline in GL's order: (scissor, by the raster rectangle), early or late
//! stencil and depth, the fragment kernel, alpha test, blending, colour mask, store.
//!
//! Wide aliased lines replicate each diamond-exit fragment in the minor direction; line
//! stipple drops the fragments (whole columns of a wide line) whose count along the line
//! selects a zero bit of the pattern; polygon stipple masks the blocks of filled polygons.
//! Antialiased lines and points compute each pixel's coverage and multiply it into the alpha
//! of every colour output after the kernel: lines exactly (the area of the pixel square
//! inside the line's rectangle, by clipping the square), points by an 8x8 grid of samples
//! per pixel (the fraction of sample positions inside the disc; a multiple of 1/64).
//!
//! Nothing here allocates: a tile's state is a `FragQuad` and a 512-byte line bitmap.
//!
//! Two block paths: [`Job::block_path`] states (opaque geometry with 24-bit or no depth into
//! RGBA8, and blended geometry under the `integer_color` knob) move whole blocks with the
//! vectorized `block` functions; everything else, and the blocks that cross the
//! framebuffer's edge, goes one lane at a time. With [`Job::coarse`], opaque block-path
//! triangles go by 8x4 coarse regions, one kernel lane per 2x2 pixels
//! ([`TileRaster::shade_region`], `docs/raster.md`).

use crate::abi::{FragPrim, FragQuad, FragmentKernelFn, KernelEnv, Plane, ThreadCtx, LANES};
use crate::bin::Chunk;
use crate::blend::{blend, IntBlend};
use crate::block;
use crate::depth;
use crate::draw::DrawStats;
use crate::fpenv::FtzGuard;
use crate::framebuffer::{saturate, unorm8, ColorTarget, DepthTarget, Targets};
use crate::limits::{
    BLOCK_SIZE, COARSE_PIXEL, FIXED_ONE, MAX_DRAW_BUFFERS, MAX_FRAGMENT_INPUTS, SUBTILE_SIZE,
    TILE_SIZE,
};
use crate::pipeline_state::{AlphaTest, BlendState, DepthState, LineStipple, LogicOp};
use crate::setup::{Coverage, Edge, PixRect, Prim, Segment, SmoothLine};
use crate::stencil::Face;

/// The fragment pipeline of a draw, prepared once.
pub(crate) struct FragOps {
    /// Stencil and depth run before the kernel (it neither discards nor writes depth and
    /// there is no alpha test, so the order cannot be observed).
    pub early: bool,
    pub alpha: Option<AlphaTest>,
    /// [`crate::pipeline_state::RasterState::alpha_to_coverage`]'s threshold (never with
    /// `early`).
    pub alpha_coverage: Option<f32>,
    /// [`crate::pipeline_state::RasterState::alpha_to_one`].
    pub alpha_to_one: bool,
    /// Front and back faces; `None` when disabled or without a stencil buffer.
    pub stencil: Option<[Face; 2]>,
    pub depth: Option<DepthState>,
    pub blend: Option<BlendState>,
    /// `blend` in unorm8 arithmetic for RGBA8 targets, under the `integer_color` knob (never
    /// with `logic_op`); the whole-block path then takes blended draws too.
    pub int_blend: Option<IntBlend>,
    /// The `integer_color` knob: whole-block RGBA8 stores convert by `block::rgba8_nearest`.
    pub integer_color: bool,
    /// Replaces `blend` on RGBA8 targets.
    pub logic_op: Option<LogicOp>,
    /// The blend constant clamped to [0, 1], for fixed-point buffers.
    pub blend_color_clamped: [f32; 4],
    /// Float buffers take clamped colours too
    /// ([`crate::pipeline_state::RasterState::clamp_fragment_color`]).
    pub clamp_float: bool,
    pub color_mask: [bool; 4],
    /// `(colour buffer, kernel output)` pairs to write.
    pub writes: [(usize, usize); MAX_DRAW_BUFFERS],
    pub n_writes: usize,
    pub writes_depth: bool,
    /// The kernel's colour outputs (antialiasing scales the alpha of each).
    pub color_outputs: usize,
}

/// Everything a tile task needs, shared by all tiles of a draw.
pub(crate) struct Job<'a> {
    pub targets: Targets,
    pub chunks: &'a [Chunk],
    pub ops: FragOps,
    /// The whole-block path of [`TileRaster::shade`] applies (see [`Job::block_path`]).
    pub block_path: bool,
    /// Triangles and point rectangles are shaded by coarse regions
    /// ([`TileRaster::shade_region`]): the kernel allows it (`FragmentKernel::coarse`), `block_path` holds and the tests run
    /// before the kernel.
    pub coarse: bool,
    pub kernel: FragmentKernelFn,
    pub env: &'a KernelEnv,
    pub n_inputs: u32,
    pub loop_budget: i64,
    pub tiles_x: u32,
    /// `GL_LINE_STIPPLE`'s pattern, for the lines setup gave a [`crate::setup::StippleRun`].
    pub line_stipple: LineStipple,
    /// `GL_POLYGON_STIPPLE`'s pattern (row `y % 32`, bit `x % 32`), for the primitives setup
    /// marked `stippled`.
    pub polygon_stipple: [u32; 32],
}

impl Job<'_> {
    /// Whether every block can run through `block` functions: no stencil, depth absent or
    /// 24-bit, no alpha test, no blending (or blending in unorm8, `FragOps::int_blend`),
    /// all channels written, RGBA8 targets only, depth
    /// from the plane. That is the common state of opaque geometry, and the one the
    /// benchmarks measure; everything else takes the per-lane path.
    pub fn block_path(ops: &FragOps, targets: &Targets) -> bool {
        let depth_ok = match (&ops.depth, targets.depth) {
            (None, _) => true,
            (Some(_), DepthTarget::D24(_)) => true,
            (Some(_), _) => false,
        };
        ops.stencil.is_none()
            && ops.alpha.is_none()
            && ops.alpha_coverage.is_none()
            && !ops.alpha_to_one
            && (ops.blend.is_none() || ops.int_blend.is_some())
            && ops.logic_op.is_none()
            && ops.color_mask == [true; 4]
            && !ops.writes_depth
            && depth_ok
            && ops.writes[..ops.n_writes]
                .iter()
                .all(|&(buf, _)| matches!(targets.colors[buf], ColorTarget::Rgba8(_)))
    }
}

/// Renders tile `tile`; returns its counters and kernel status bits.
pub(crate) fn render_tile(job: &Job, tile: usize) -> (DrawStats, u32) {
    let tx = (tile % job.tiles_x as usize) as i32 * TILE_SIZE;
    let ty = (tile / job.tiles_x as usize) as i32 * TILE_SIZE;
    let bounds = PixRect {
        x0: tx,
        y0: ty,
        x1: (tx + TILE_SIZE).min(job.targets.width as i32),
        y1: (ty + TILE_SIZE).min(job.targets.height as i32),
    };
    let _ftz = FtzGuard::new();
    let mut r = TileRaster {
        job,
        quad: FragQuad::default(),
        tc: ThreadCtx {
            loop_budget: job.loop_budget,
            status: 0,
            reserved: 0,
        },
        stats: DrawStats::default(),
        tile: bounds,
        coarse_planes: [Plane::default(); MAX_FRAGMENT_INPUTS],
    };
    for chunk in job.chunks {
        for &p in chunk.bin(tile) {
            let prim = &chunk.prims[p as usize];
            let clip = prim.bbox.intersect(&bounds);
            if clip.is_empty() {
                continue;
            }
            let fp = FragPrim {
                ref_x: prim.ref_x,
                ref_y: prim.ref_y,
                w_plane: prim.w,
                z_plane: prim.z,
                point_coord: prim.point_coord,
                inputs: chunk.planes[prim.planes as usize..].as_ptr(),
                n_inputs: job.n_inputs,
                front_facing: u32::from(prim.front),
            };
            match &prim.coverage {
                // The polygon stipple is chosen per primitive, not tested per block.
                Coverage::Triangle(edges) if prim.stippled => {
                    r.triangle::<true>(prim, &fp, edges, &clip)
                }
                Coverage::Triangle(edges) => r.triangle::<false>(prim, &fp, edges, &clip),
                Coverage::Mask(mask) if prim.stippled => r.mask::<true>(prim, &fp, *mask, &clip),
                Coverage::Mask(mask) => r.mask::<false>(prim, &fp, *mask, &clip),
                Coverage::Line(seg) => r.line(prim, &fp, seg, &clip),
                Coverage::Rect => r.full::<false>(prim, &fp, tx, ty, TILE_SIZE, &clip),
                Coverage::SmoothLine(line) => {
                    let stipple = job.line_stipple;
                    r.smooth(prim, &fp, &clip, |x, y| line_coverage(line, stipple, x, y))
                }
                Coverage::Disc { cx, cy, r: radius } => r.smooth(prim, &fp, &clip, |x, y| {
                    disc_coverage(*cx, *cy, *radius, x, y)
                }),
            }
        }
    }
    (r.stats, r.tc.status)
}

struct TileRaster<'a> {
    job: &'a Job<'a>,
    quad: FragQuad,
    tc: ThreadCtx,
    stats: DrawStats,
    tile: PixRect,
    /// The input planes of the current primitive on the coarse grid
    /// ([`TileRaster::coarse_prim`]).
    coarse_planes: [Plane; MAX_FRAGMENT_INPUTS],
}

/// Coarse pixel size in x and y ([`COARSE_PIXEL`]).
const CX: i32 = COARSE_PIXEL.0;
const CY: i32 = COARSE_PIXEL.1;
/// A coarse region, the pixels one coarse kernel call shades: 4x2 coarse pixels.
const REGION_W: i32 = 4 * CX;
const REGION_H: i32 = 2 * CY;

// Regions tile the tiles and the 16x16 blocks of the descent, which are aligned.
const _: () = assert!(SUBTILE_SIZE % REGION_W == 0 && SUBTILE_SIZE % REGION_H == 0);
const _: () = assert!(TILE_SIZE % SUBTILE_SIZE == 0);

/// 4x2 pixel blocks in a coarse region.
const COARSE_BLOCKS: usize = (CX * CY) as usize;

/// The lower-left pixel of pixel block `b` of the region at `(x, y)`: blocks are numbered
/// along rows of `CX`, from the bottom.
#[inline]
fn region_block(x: i32, y: i32, b: usize) -> (i32, i32) {
    (x + 4 * (b as i32 % CX), y + 2 * (b as i32 / CX))
}

/// `COARSE_LANE[b][l]`: the coarse lane that covers lane `l` of the region's 4x2 pixel block
/// `b` (block `b` is at `(4 * (b % CX), 2 * (b / CX))` pixels from the region's corner).
const COARSE_LANE: [[usize; LANES]; COARSE_BLOCKS] = {
    let mut t = [[0; LANES]; COARSE_BLOCKS];
    let mut b = 0;
    while b < t.len() {
        let mut l = 0;
        while l < LANES {
            let px = 4 * (b as i32 % CX) + (l & 3) as i32;
            let py = 2 * (b as i32 / CX) + (l >> 2) as i32;
            t[b][l] = (px / CX + 4 * (py / CY)) as usize;
            l += 1;
        }
        b += 1;
    }
    t
};

/// `COARSE_BITS[b][m]`: the coarse lanes that cover a pixel of mask `m` of pixel block `b`.
const COARSE_BITS: [[u8; 256]; COARSE_BLOCKS] = {
    let mut t = [[0; 256]; COARSE_BLOCKS];
    let mut b = 0;
    while b < COARSE_BLOCKS {
        let mut m = 0;
        while m < 256 {
            let mut l = 0;
            while l < LANES {
                if m & (1 << l) != 0 {
                    t[b][m] |= 1 << COARSE_LANE[b][l];
                }
                l += 1;
            }
            m += 1;
        }
        b += 1;
    }
    t
};

/// `p` on the coarse grid whose pixel `(i, j)` covers pixels `(CX * i.., CY * j..)`: the
/// value at coarse pixel `(i, j)` is `p` at that pixel's centre, `(CX * i + (CX - 1) / 2,
/// CY * j + (CY - 1) / 2)` in the pixel-index coordinates of the ABI (pixel centres at
/// integers), relative to the coarse reference `(rx, ry)` returned by [`coarse_ref`].
#[inline]
fn coarse_plane(p: &Plane, ox: f32, oy: f32) -> Plane {
    Plane {
        a: p.a + p.dx * ox + p.dy * oy,
        dx: p.dx * CX as f32,
        dy: p.dy * CY as f32,
    }
}

/// The coarse grid's reference pixel for a primitive whose reference pixel is `(x, y)`, and
/// the offsets (in pixels) from `(x, y)` to that coarse pixel's centre, which
/// [`coarse_plane`] folds into each plane's constant.
#[inline]
fn coarse_ref(x: i32, y: i32) -> (i32, i32, f32, f32) {
    let (rx, ry) = (x.div_euclid(CX), y.div_euclid(CY));
    let ox = (rx * CX - x) as f32 + (CX - 1) as f32 / 2.0;
    let oy = (ry * CY - y) as f32 + (CY - 1) as f32 / 2.0;
    (rx, ry, ox, oy)
}

/// Bits of the 4x2 block at `(x, y)` inside `clip`.
#[inline]
fn rect_mask(x: i32, y: i32, clip: &PixRect) -> u32 {
    let lo = (clip.x0 - x).clamp(0, 4);
    let hi = (clip.x1 - x).clamp(0, 4);
    let cols = (0xfu32 >> (4 - hi)) & !((1u32 << lo) - 1);
    let row = |yy: i32| clip.y0 <= yy && yy < clip.y1;
    (if row(y) { cols } else { 0 }) | (if row(y + 1) { cols << 4 } else { 0 })
}

/// Per edge, the largest and smallest change of the edge function from a block's lower-left
/// pixel over a block, per pixel of the block's side minus one: a block of side `s` at
/// value `v` is outside the edge when `v + hi * (s - 1) < 0` and inside when
/// `v + lo * (s - 1) >= 0`.
struct TriBounds {
    hi: [i64; 3],
    lo: [i64; 3],
}

impl TriBounds {
    fn new(edges: &[Edge; 3]) -> Self {
        Self {
            hi: edges.map(|e| e.a.max(0) + e.b.max(0)),
            lo: edges.map(|e| e.a.min(0) + e.b.min(0)),
        }
    }
}

/// The edge tests of the 4x4 grid of `sub`-square blocks at `(x, y)`: bit `4 * j + i` is
/// block `(x + i * sub, y + j * sub)`.
pub(crate) struct Classes {
    /// Some edge has the whole block outside.
    pub reject: u32,
    /// Per edge, the edge has the whole block inside (edges of the caller's `inside` are left
    /// out: the caller knows).
    pub accept: [u32; 3],
}

/// [`Classes`] of the grid at `(x, y)`, testing the edges not in `inside`, on the widest build
/// this CPU runs.
#[inline]
fn classify(
    edges: &[Edge; 3],
    bounds: &TriBounds,
    x: i32,
    y: i32,
    sub: i32,
    inside: u32,
) -> Classes {
    #[cfg(target_arch = "x86_64")]
    if crate::avx2::enabled() {
        // SAFETY: `enabled` checked that the CPU has AVX2.
        return unsafe { crate::avx2::classify(edges, &bounds.hi, &bounds.lo, x, y, sub, inside) };
    }
    classify_grid(edges, &bounds.hi, &bounds.lo, x, y, sub, inside)
}

/// [`classify`] in baseline x86-64: per edge, the tests `TileRaster::descend` makes of one
/// block, `v + hi * (sub - 1) < 0` (reject) and `v + lo * (sub - 1) >= 0` (accept), for the 16
/// blocks, with `v` the edge at each block's corner (`c + a * x + b * y` stepped by
/// `a * sub`, `b * sub`: the same integers).
#[inline]
pub(crate) fn classify_grid(
    edges: &[Edge; 3],
    hi: &[i64; 3],
    lo: &[i64; 3],
    x: i32,
    y: i32,
    sub: i32,
    inside: u32,
) -> Classes {
    let last = i64::from(sub - 1);
    let mut c = Classes {
        reject: 0,
        accept: [0; 3],
    };
    for (k, e) in edges.iter().enumerate() {
        if inside & (1 << k) != 0 {
            continue;
        }
        let v = e.at(i64::from(x), i64::from(y));
        let (sa, sb) = (e.a * i64::from(sub), e.b * i64::from(sub));
        let (h, l) = (hi[k] * last, lo[k] * last);
        for j in 0..4 {
            for i in 0..4 {
                let w = v + sa * i + sb * j;
                let bit = 4 * j + i;
                c.reject |= u32::from(w + h < 0) << bit;
                c.accept[k] |= u32::from(w + l >= 0) << bit;
            }
        }
    }
    c
}

/// Bits (as in [`Classes`]) of the `sub`-square blocks of the grid at `(x, y)` that meet `clip`.
#[inline]
fn grid_mask(x: i32, y: i32, sub: i32, clip: &PixRect) -> u32 {
    let span = |origin: i32, lo: i32, hi: i32| {
        (0..4).fold(0u32, |m, i| {
            let start = origin + i * sub;
            m | u32::from(start + sub > lo && start < hi) << i
        })
    };
    let cols = span(x, clip.x0, clip.x1);
    let rows = span(y, clip.y0, clip.y1);
    (0..4).fold(0, |m, j| {
        m | if rows & (1 << j) != 0 {
            cols << (4 * j)
        } else {
            0
        }
    })
}

/// Bit `4 * j + i`: pixel `(x + i, y + j)` is inside all three edges, on the widest build
/// this CPU runs.
#[inline]
fn coverage(edges: &[Edge; 3], x: i32, y: i32) -> u32 {
    #[cfg(target_arch = "x86_64")]
    if crate::avx2::enabled() {
        // SAFETY: `enabled` checked that the CPU has AVX2.
        return unsafe { crate::avx2::coverage_4x4(edges, x, y) };
    }
    coverage_4x4(edges, x, y)
}

/// [`coverage`] in baseline x86-64.
#[inline]
pub(crate) fn coverage_4x4(edges: &[Edge; 3], x: i32, y: i32) -> u32 {
    // The OR of the three edge values at each pixel is negative when any of them is. Written
    // as whole-array adds (no multiply, no per-bit branch) so that it vectorises: the scalar
    // per-pixel loop was a third of a simple scene's frame.
    let mut any_negative = [0i64; 16];
    for e in edges {
        let v = e.at(i64::from(x), i64::from(y));
        let col = [v, v + e.a, v + 2 * e.a, v + 3 * e.a];
        for (j, row) in any_negative.chunks_exact_mut(4).enumerate() {
            let dy = e.b * j as i64;
            for (acc, c) in row.iter_mut().zip(col) {
                *acc |= c + dy;
            }
        }
    }
    let mut mask = 0u32;
    for (bit, &n) in any_negative.iter().enumerate() {
        mask |= (((!n as u64) >> 63) as u32) << bit;
    }
    mask
}

/// Whether point `(px, py)` lies in the diamond of pixel `(i, j)`, perturbed as GL 2.1
/// section 3.4.1 prescribes (endpoints moved by `(-e, -e^2)`): on the boundary the point is
/// inside exactly when it is right of the centre.
#[inline]
fn in_diamond(px: i64, py: i64, i: i64, j: i64) -> bool {
    let u = px - (i * FIXED_ONE + FIXED_ONE / 2);
    let v = py - (j * FIXED_ONE + FIXED_ONE / 2);
    let s = u.abs() + v.abs();
    s < FIXED_ONE / 2 || (s == FIXED_ONE / 2 && u > 0)
}

/// The diamond-exit fragment of an x-major segment in column `i`: its row, if produced.
/// For y-major segments call with x and y swapped and `y_major` set.
#[inline]
fn diamond_exit(s: &Segment, i: i64, y_major: bool) -> Option<i64> {
    let (xa, ya, xb, yb) = if y_major {
        (s.ya, s.xa, s.yb, s.xb)
    } else {
        (s.xa, s.ya, s.xb, s.yb)
    };
    let c = i * FIXED_ONE + FIXED_ONE / 2;
    let (lx, ly, rx, ry) = if xa <= xb {
        (xa, ya, xb, yb)
    } else {
        (xb, yb, xa, ya)
    };
    let (dx, dy) = (rx - lx, ry - ly);
    // The row whose diamond the (perturbed) line crosses at the column's centre: the line's
    // height there is n / d pixels; on an exact boundary the perturbation decides.
    let n = ly * dx + (c - lx) * dy;
    let d = FIXED_ONE * dx;
    let mut j = n.div_euclid(d);
    if n.rem_euclid(d) == 0 {
        // x-major: the perturbed line is higher by e*slope - e^2 (above iff rising);
        // y-major (axes swapped): the perturbed x is lower by e, always.
        if y_major || dy <= 0 {
            j -= 1;
        }
    }
    let (pi, pj) = (i, j);
    let inside = |px: i64, py: i64| {
        if y_major {
            in_diamond(py, px, pj, pi)
        } else {
            in_diamond(px, py, pi, pj)
        }
    };
    let crosses = xa.min(xb) <= c && c < xa.max(xb);
    ((crosses || inside(xa, ya)) && !inside(xb, yb)).then_some(j)
}

/// The first fragment of segment `s` in its direction of travel (the major coordinate of
/// its column, or row if `y_major`) and how many major positions produce one (the produced
/// positions are consecutive: every position strictly between the ends crosses its diamond).
pub(crate) fn produced_run(s: &Segment, y_major: bool) -> (i64, u32) {
    let (a, b) = if y_major { (s.ya, s.yb) } else { (s.xa, s.xb) };
    let lo = a.min(b).div_euclid(FIXED_ONE) - 1;
    let hi = a.max(b).div_euclid(FIXED_ONE) + 1;
    let produced = |i: &i64| diamond_exit(s, *i, y_major).is_some();
    let (Some(first), Some(last)) = ((lo..=hi).find(produced), (lo..=hi).rev().find(produced))
    else {
        return (0, 0);
    };
    let count = (last - first + 1) as u32;
    (if a <= b { first } else { last }, count)
}

/// Whether the stipple pattern draws fragment `n` of a line.
#[inline]
fn stipple_bit(p: LineStipple, n: u32) -> bool {
    let factor = p.factor.clamp(1, 256);
    (p.pattern >> ((n / factor) % 16)) & 1 != 0
}

/// The area of pixel `(x, y)`'s square inside the line's rectangle (and, stippled, inside its
/// drawn 1-pixel pieces, by the piece under the pixel's centre).
fn line_coverage(l: &SmoothLine, stipple: LineStipple, x: i32, y: i32) -> f32 {
    let (px, py) = (x as f32 + 0.5 - l.cx, y as f32 + 0.5 - l.cy);
    if let Some(counter) = l.stipple {
        let along = px * l.ux + py * l.uy + l.half_len;
        if along >= 0.0 && !stipple_bit(stipple, counter.wrapping_add(along as u32)) {
            return 0.0;
        }
    }
    // The pixel square about its centre (relative to the line's centre), clipped by the
    // rectangle's four sides: |p . u| <= half_len, |p . n| <= half_width.
    let mut poly = [[0.0f32; 2]; 8];
    let mut tmp = [[0.0f32; 2]; 8];
    let mut n = 4;
    poly[..4].copy_from_slice(&[
        [px - 0.5, py - 0.5],
        [px + 0.5, py - 0.5],
        [px + 0.5, py + 0.5],
        [px - 0.5, py + 0.5],
    ]);
    let (nx, ny) = (-l.uy, l.ux);
    let sides = [
        (l.ux, l.uy, l.half_len),
        (-l.ux, -l.uy, l.half_len),
        (nx, ny, l.half_width),
        (-nx, -ny, l.half_width),
    ];
    for (dx, dy, d) in sides {
        let mut m = 0;
        for i in 0..n {
            let (p, q) = (poly[i], poly[(i + 1) % n]);
            let (dp, dq) = (d - (p[0] * dx + p[1] * dy), d - (q[0] * dx + q[1] * dy));
            // A convex polygon gains at most one vertex per side (8 in all); the bounds
            // checks only guard against rounding making it look otherwise.
            if dp >= 0.0 && m < tmp.len() {
                tmp[m] = p;
                m += 1;
            }
            if (dp >= 0.0) != (dq >= 0.0) && m < tmp.len() {
                let t = dp / (dp - dq);
                tmp[m] = [p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])];
                m += 1;
            }
        }
        n = m;
        poly = tmp;
        if n < 3 {
            return 0.0;
        }
    }
    let mut area = 0.0;
    for i in 0..n {
        let (p, q) = (poly[i], poly[(i + 1) % n]);
        area += p[0] * q[1] - q[0] * p[1];
    }
    (area / 2.0).abs().min(1.0)
}

/// The fraction of an 8x8 grid of sample positions of pixel `(x, y)` (at odd sixteenths)
/// inside the disc of radius `r` about `(cx, cy)`.
fn disc_coverage(cx: f32, cy: f32, r: f32, x: i32, y: i32) -> f32 {
    let r2 = r * r;
    let mut inside = 0u32;
    for j in 0..8 {
        let dy = y as f32 + (2 * j + 1) as f32 / 16.0 - cy;
        for i in 0..8 {
            let dx = x as f32 + (2 * i + 1) as f32 / 16.0 - cx;
            inside += u32::from(dx * dx + dy * dy <= r2);
        }
    }
    inside as f32 / 64.0
}

impl TileRaster<'_> {
    /// Starts the descent at the smallest aligned block (4, 16 or 64) that holds the
    /// primitive's part of the tile, so that small triangles skip the upper levels.
    fn triangle<const STIPPLE: bool>(
        &mut self,
        prim: &Prim,
        fp: &FragPrim,
        edges: &[Edge; 3],
        clip: &PixRect,
    ) {
        let differ = (clip.x0 ^ (clip.x1 - 1)) | (clip.y0 ^ (clip.y1 - 1));
        let size = if differ < BLOCK_SIZE {
            BLOCK_SIZE
        } else if differ < SUBTILE_SIZE {
            SUBTILE_SIZE
        } else {
            TILE_SIZE
        };
        let bounds = TriBounds::new(edges);
        let (x, y) = (clip.x0 & !(size - 1), clip.y0 & !(size - 1));
        self.descend::<STIPPLE>(prim, fp, edges, &bounds, x, y, size, 0, clip);
    }

    /// Visits the `size`-square block at `(x, y)`; bit `k` of `inside` says edge `k` is
    /// already known to contain the whole block.
    #[allow(clippy::too_many_arguments)]
    fn descend<const STIPPLE: bool>(
        &mut self,
        prim: &Prim,
        fp: &FragPrim,
        edges: &[Edge; 3],
        bounds: &TriBounds,
        x: i32,
        y: i32,
        size: i32,
        mut inside: u32,
        clip: &PixRect,
    ) {
        let last = i64::from(size - 1);
        for (k, e) in edges.iter().enumerate() {
            if inside & (1 << k) != 0 {
                continue;
            }
            let v = e.at(i64::from(x), i64::from(y));
            if v + bounds.hi[k] * last < 0 {
                return;
            }
            if v + bounds.lo[k] * last >= 0 {
                inside |= 1 << k;
            }
        }
        self.visit::<STIPPLE>(prim, fp, edges, bounds, x, y, size, inside, clip);
    }

    /// The `size`-square block at `(x, y)`, which no edge rejects, with `inside` its edges
    /// that contain it: filled, tested per pixel (4x4), or split into a 4x4 grid of blocks.
    #[allow(clippy::too_many_arguments)]
    fn visit<const STIPPLE: bool>(
        &mut self,
        prim: &Prim,
        fp: &FragPrim,
        edges: &[Edge; 3],
        bounds: &TriBounds,
        x: i32,
        y: i32,
        size: i32,
        inside: u32,
        clip: &PixRect,
    ) {
        if inside == 0b111 {
            self.full::<STIPPLE>(prim, fp, x, y, size, clip);
            return;
        }
        if size == BLOCK_SIZE {
            self.partial_block::<STIPPLE>(prim, fp, edges, x, y, clip);
            return;
        }
        // All 16 sub-blocks are tested against the edges at once, and visited in rows from
        // the top, as a loop over them testing each would.
        let sub = size / 4;
        let classes = classify(edges, bounds, x, y, sub, inside);
        let mut live = grid_mask(x, y, sub, clip) & !classes.reject;
        if sub == BLOCK_SIZE && !STIPPLE && self.job.coarse {
            // The live 4x4 blocks' coverage, gathered into the coarse regions of this 16x16
            // block (`shade_region` decides which go coarse).
            let whole = (0..3).fold(live, |m, k| {
                if inside & (1 << k) != 0 {
                    m
                } else {
                    m & classes.accept[k]
                }
            });
            const ACROSS: usize = (SUBTILE_SIZE / REGION_W) as usize;
            let mut regions = [[0u32; COARSE_BLOCKS]; ACROSS * (SUBTILE_SIZE / REGION_H) as usize];
            while live != 0 {
                let b = live.trailing_zeros() as i32;
                live &= live - 1;
                let (sx, sy) = ((b & 3) * sub, (b >> 2) * sub);
                let mask16 = if whole & (1 << b) != 0 {
                    0xffff
                } else {
                    coverage(edges, x + sx, y + sy)
                };
                for half in 0..2 {
                    let by = sy + 2 * half;
                    let m = (mask16 >> (8 * half)) & 0xff & rect_mask(x + sx, y + by, clip);
                    let r = (sx / REGION_W) as usize + ACROSS * (by / REGION_H) as usize;
                    regions[r][((sx % REGION_W) / 4 + CX * ((by % REGION_H) / 2)) as usize] = m;
                }
            }
            let cfp = self.coarse_prim(fp);
            for (r, masks) in regions.iter().enumerate() {
                if masks.iter().any(|&m| m != 0) {
                    let rx = x + (r % ACROSS) as i32 * REGION_W;
                    let ry = y + (r / ACROSS) as i32 * REGION_H;
                    self.shade_region(prim, fp, &cfp, rx, ry, masks);
                }
            }
            return;
        }
        while live != 0 {
            let b = live.trailing_zeros();
            live &= live - 1;
            let accepted = (0..3).fold(0, |m, k| m | ((classes.accept[k] >> b) & 1) << k);
            let (sx, sy) = (x + (b & 3) as i32 * sub, y + (b >> 2) as i32 * sub);
            self.visit::<STIPPLE>(
                prim,
                fp,
                edges,
                bounds,
                sx,
                sy,
                sub,
                inside | accepted,
                clip,
            );
        }
    }

    /// A 4x4 block that some edge crosses: the edges at all 16 pixels (edges known to
    /// contain the block pass everywhere, so they need no special case).
    #[allow(clippy::too_many_arguments)]
    fn partial_block<const STIPPLE: bool>(
        &mut self,
        prim: &Prim,
        fp: &FragPrim,
        edges: &[Edge; 3],
        x: i32,
        y: i32,
        clip: &PixRect,
    ) {
        let mask16 = coverage(edges, x, y);
        for half in 0..2 {
            let by = y + 2 * half;
            let mask = (mask16 >> (8 * half)) & 0xff & rect_mask(x, by, clip);
            if mask != 0 {
                self.shade::<STIPPLE>(prim, fp, x, by, mask);
            }
        }
    }

    /// Every pixel of the `size`-square block at `(x, y)` that lies in `clip`.
    fn full<const STIPPLE: bool>(
        &mut self,
        prim: &Prim,
        fp: &FragPrim,
        x: i32,
        y: i32,
        size: i32,
        clip: &PixRect,
    ) {
        let (xs, xe) = (x.max(clip.x0), (x + size).min(clip.x1));
        let (ys, ye) = (y.max(clip.y0), (y + size).min(clip.y1));
        self.fill::<STIPPLE>(prim, fp, xs, xe, ys, ye);
    }

    /// Every pixel of the rectangle `[xs, xe) x [ys, ye)`, which the primitive covers whole:
    /// with [`Job::coarse`], by the coarse regions it meets ([`TileRaster::shade_region`]).
    fn fill<const STIPPLE: bool>(
        &mut self,
        prim: &Prim,
        fp: &FragPrim,
        xs: i32,
        xe: i32,
        ys: i32,
        ye: i32,
    ) {
        // The polygon stipple masks pixels inside a region, so stippled primitives stay at
        // full rate.
        if STIPPLE || !self.job.coarse {
            self.full_rate::<STIPPLE>(prim, fp, xs, xe, ys, ye);
            return;
        }
        let rect = PixRect {
            x0: xs,
            y0: ys,
            x1: xe,
            y1: ye,
        };
        let cfp = self.coarse_prim(fp);
        let mut ry = ys.div_euclid(REGION_H) * REGION_H;
        while ry < ye {
            let mut rx = xs.div_euclid(REGION_W) * REGION_W;
            while rx < xe {
                let masks = std::array::from_fn(|b| {
                    let (bx, by) = region_block(rx, ry, b);
                    rect_mask(bx, by, &rect)
                });
                self.shade_region(prim, fp, &cfp, rx, ry, &masks);
                rx += REGION_W;
            }
            ry += REGION_H;
        }
    }

    /// Every pixel of the rectangle `[xs, xe) x [ys, ye)` (empty if either is reversed), one
    /// 4x2 block at a time.
    fn full_rate<const STIPPLE: bool>(
        &mut self,
        prim: &Prim,
        fp: &FragPrim,
        xs: i32,
        xe: i32,
        ys: i32,
        ye: i32,
    ) {
        if xs >= xe || ys >= ye {
            return;
        }
        let mut by = ys & !1;
        while by < ye {
            // Rows of the block pair inside the rectangle: low nibble row `by`, high `by + 1`.
            let rows = (if by >= ys { 0x0f } else { 0 }) | (if by + 1 < ye { 0xf0 } else { 0 });
            let mut bx = xs & !3;
            while bx < xe {
                let lo = (xs - bx).max(0);
                let hi = (xe - bx).min(4);
                let cols = (0xfu32 >> (4 - hi)) & !((1u32 << lo) - 1);
                self.shade::<STIPPLE>(prim, fp, bx, by, rows & (cols * 0x11));
                bx += 4;
            }
            by += 2;
        }
    }

    /// A primitive whose coverage setup found: `mask` bit `8 * j + i` is pixel
    /// `(bbox.x0 + i, bbox.y0 + j)`.
    #[inline]
    fn mask<const STIPPLE: bool>(&mut self, prim: &Prim, fp: &FragPrim, mask: u64, clip: &PixRect) {
        let shift = prim.bbox.x0 - self.tile.x0;
        let y_start = clip.y0 & !1;
        // At most 8 rows plus one for the alignment of the first pair.
        let mut rows = [0u64; 10];
        for y in clip.y0..clip.y1 {
            let bits = (mask >> (8 * (y - prim.bbox.y0))) & 0xff;
            // Bits that leave the tile on either side fall off the word.
            rows[(y - y_start) as usize] = if shift >= 0 {
                bits << shift
            } else {
                bits >> -shift
            };
        }
        let rows = &rows[..(clip.y1 - y_start) as usize];
        if !STIPPLE && self.job.coarse {
            self.emit_regions(prim, fp, rows, y_start);
        } else {
            self.emit_rows::<STIPPLE>(prim, fp, rows, y_start);
        }
    }

    /// [`TileRaster::emit_rows`] by coarse regions ([`TileRaster::shade_region`]).
    fn emit_regions(&mut self, prim: &Prim, fp: &FragPrim, rows: &[u64], y0: i32) {
        let cfp = self.coarse_prim(fp);
        let y1 = y0 + rows.len() as i32;
        let row = |y: i32| {
            if (y0..y1).contains(&y) {
                rows[(y - y0) as usize]
            } else {
                0
            }
        };
        // Tiles are aligned to regions, so tile-relative columns align as absolute ones do.
        let mut ry = y0.div_euclid(REGION_H) * REGION_H;
        while ry < y1 {
            let mut cols = (ry..ry + REGION_H).fold(0, |m, y| m | row(y));
            while cols != 0 {
                let rc = cols.trailing_zeros() as i32 & !(REGION_W - 1);
                cols &= !((u64::MAX >> (64 - REGION_W)) << rc);
                let masks = std::array::from_fn(|b| {
                    let (bx, by) = region_block(rc, ry, b);
                    let nibble = |y: i32| ((row(y) >> bx) & 0xf) as u32;
                    nibble(by) | nibble(by + 1) << 4
                });
                self.shade_region(prim, fp, &cfp, self.tile.x0 + rc, ry, &masks);
            }
            ry += REGION_H;
        }
    }

    /// Shades the 4x2 blocks of a coverage bitmap: `rows[r]` bit `c` is pixel
    /// `(tile.x0 + c, y0 + r)`, with `y0` even.
    #[inline]
    fn emit_rows<const STIPPLE: bool>(
        &mut self,
        prim: &Prim,
        fp: &FragPrim,
        rows: &[u64],
        y0: i32,
    ) {
        for (pair, r) in rows.chunks(2).zip((y0..).step_by(2)) {
            let lo = pair[0];
            let hi = pair.get(1).copied().unwrap_or(0);
            let mut cols = lo | hi;
            while cols != 0 {
                let c = cols.trailing_zeros() & !3;
                let mask = ((lo >> c) & 0xf) | (((hi >> c) & 0xf) << 4);
                self.shade::<STIPPLE>(prim, fp, self.tile.x0 + c as i32, r, mask as u32);
                cols &= !(0xfu64 << c);
            }
        }
    }

    fn line(&mut self, prim: &Prim, fp: &FragPrim, seg: &Segment, clip: &PixRect) {
        let y_major = (seg.yb - seg.ya).abs() > (seg.xb - seg.xa).abs();
        // Row r of the tile, bit c: pixel (tile.x0 + c, tile.y0 + r) is a fragment.
        let mut rows = [0u64; TILE_SIZE as usize];
        let (major0, major1, minor0, minor1) = if y_major {
            (clip.y0, clip.y1, clip.x0, clip.x1)
        } else {
            (clip.x0, clip.x1, clip.y0, clip.y1)
        };
        let width = i64::from(seg.width.max(1));
        for i in major0..major1 {
            let Some(j) = diamond_exit(seg, i64::from(i), y_major) else {
                continue;
            };
            if let Some(run) = &seg.stipple {
                let n = (i - run.first) * run.step;
                if !stipple_bit(self.job.line_stipple, run.counter.wrapping_add(n as u32)) {
                    continue;
                }
            }
            // The column (row, if y-major) of `width` fragments from j up, inside the clip.
            let lo = j.max(i64::from(minor0));
            let hi = (j + width).min(i64::from(minor1));
            if lo >= hi {
                continue;
            }
            if y_major {
                let bits = (u64::MAX >> (64 - (hi - lo))) << (lo - i64::from(self.tile.x0));
                rows[(i - self.tile.y0) as usize] |= bits;
            } else {
                for py in lo..hi {
                    rows[(py - i64::from(self.tile.y0)) as usize] |= 1 << (i - self.tile.x0);
                }
            }
        }
        let first = ((clip.y0 - self.tile.y0) & !1) as usize;
        let end = (clip.y1 - self.tile.y0) as usize;
        self.emit_rows::<false>(prim, fp, &rows[first..end], self.tile.y0 + first as i32);
    }

    /// An antialiased primitive: each 4x2 block of `clip` with the coverage `cov(x, y)` of
    /// its pixels.
    fn smooth(
        &mut self,
        prim: &Prim,
        fp: &FragPrim,
        clip: &PixRect,
        cov: impl Fn(i32, i32) -> f32,
    ) {
        let mut by = clip.y0 & !1;
        while by < clip.y1 {
            let mut bx = clip.x0 & !3;
            while bx < clip.x1 {
                let inside = rect_mask(bx, by, clip);
                let mut c = [0.0f32; LANES];
                let mut mask = 0;
                for (l, cl) in c.iter_mut().enumerate() {
                    if inside & (1 << l) != 0 {
                        *cl = cov(bx + (l & 3) as i32, by + (l >> 2) as i32);
                        mask |= u32::from(*cl > 0.0) << l;
                    }
                }
                if mask != 0 {
                    self.shade_lanes(prim, fp, bx, by, mask, Some(&c));
                }
                bx += 4;
            }
            by += 2;
        }
    }

    /// Runs one covered 4x2 block through the fragment pipeline.
    #[inline]
    fn shade<const STIPPLE: bool>(
        &mut self,
        prim: &Prim,
        fp: &FragPrim,
        x: i32,
        y: i32,
        mut mask: u32,
    ) {
        if STIPPLE {
            let pattern = &self.job.polygon_stipple;
            // Rows y and y + 1 (y is even, so both in one 32-row period), columns x..x + 4.
            let row = |r: i32| (pattern[(r & 31) as usize] >> (x & 31)) & 0xf;
            mask &= row(y) | (row(y + 1) << 4);
            if mask == 0 {
                return;
            }
        }
        let t = &self.job.targets;
        if self.job.block_path && x as usize + 4 <= t.width && y as usize + 2 <= t.height {
            self.shade_block(prim, fp, x, y, mask);
        } else {
            self.shade_lanes(prim, fp, x, y, mask, None);
        }
    }

    /// The kernel call, with its counters.
    #[inline]
    fn run_kernel(&mut self, fp: &FragPrim, x: i32, y: i32, mask: u32) -> u32 {
        let job = self.job;
        self.quad.x = x;
        self.quad.y = y;
        self.quad.mask = mask;
        // SAFETY: `Program::new`'s contract: the kernel reads `n_inputs` planes, which
        // setup stored at `fp.inputs`, and writes only `self.quad`.
        unsafe { (job.kernel)(job.env, &mut self.tc, fp, &mut self.quad) };
        self.stats.fragment_calls += 1;
        mask & self.quad.mask
    }

    /// [`Job::block_path`] for a block inside the framebuffer: depth and colour move as
    /// whole blocks (two rows of four pixels), with no per-lane branch.
    fn shade_block(&mut self, prim: &Prim, fp: &FragPrim, x: i32, y: i32, mut mask: u32) {
        let job = self.job;
        let ops = &job.ops;
        let t = &job.targets;
        let base = y as usize * t.width + x as usize;
        let depth = match (&ops.depth, t.depth) {
            // SAFETY: the block lies inside the buffer (checked by `shade`) and inside this
            // task's tile, which no other task touches.
            (Some(d), DepthTarget::D24(p)) => Some((d, unsafe { p.add(base) })),
            _ => None,
        };
        let (fx, fy) = ((x - prim.ref_x) as f32, (y - prim.ref_y) as f32);
        // SAFETY (both): as above.
        let test = |(d, p): (&DepthState, *mut u32), mask| unsafe {
            block::depth_plane_d24(d.func, d.write, p, t.width, mask, &prim.z, fx, fy)
        };
        if ops.early {
            if let Some(d) = depth {
                mask = test(d, mask);
                if mask == 0 {
                    return;
                }
            }
        }
        mask = self.run_kernel(fp, x, y, mask);
        if !ops.early {
            if let Some(d) = depth {
                mask = test(d, mask);
            }
        }
        if mask == 0 {
            return;
        }
        self.stats.fragments += u64::from(mask.count_ones());
        for &(buf, out) in &ops.writes[..ops.n_writes] {
            if let ColorTarget::Rgba8(p) = t.colors[buf] {
                let color = &self.quad.color[out * 4..out * 4 + 4];
                // SAFETY (all three): as above, for the colour buffer; `[u8; 4]` pixels are
                // one word.
                let p = unsafe { p.add(base) }.cast::<u32>();
                match &ops.int_blend {
                    Some(b) => unsafe { block::blend_rgba8(p, t.width, color, mask, b) },
                    None => unsafe {
                        block::store_rgba8(p, t.width, color, mask, ops.integer_color)
                    },
                }
            }
        }
    }

    /// `fp` on the coarse grid: its planes (inputs in [`TileRaster::coarse_planes`]) scaled
    /// by the coarse pixel size about the coarse reference pixel, so that lane `l` of a call
    /// for the region at pixel `(X, Y)` (with `quad.x = X / CX`, `quad.y = Y / CY`) evaluates
    /// every plane at the centre of the coarse pixel it covers.
    fn coarse_prim(&mut self, fp: &FragPrim) -> FragPrim {
        let (rx, ry, ox, oy) = coarse_ref(fp.ref_x, fp.ref_y);
        let n = fp.n_inputs as usize;
        if n > 0 {
            // SAFETY: setup stored `n_inputs` planes at `fp.inputs` (the kernel's contract),
            // and `n_inputs <= MAX_FRAGMENT_INPUTS` (checked by `sched::validate`).
            let inputs = unsafe { std::slice::from_raw_parts(fp.inputs, n) };
            for (c, p) in self.coarse_planes.iter_mut().zip(inputs) {
                *c = coarse_plane(p, ox, oy);
            }
        }
        FragPrim {
            ref_x: rx,
            ref_y: ry,
            w_plane: coarse_plane(&fp.w_plane, ox, oy),
            z_plane: coarse_plane(&fp.z_plane, ox, oy),
            point_coord: fp.point_coord.map(|p| coarse_plane(&p, ox, oy)),
            inputs: self.coarse_planes.as_ptr(),
            n_inputs: fp.n_inputs,
            front_facing: fp.front_facing,
        }
    }

    /// The region of [`REGION_W`] x [`REGION_H`] pixels at `(x, y)` (aligned), with the
    /// coverage `masks[b]` of its pixel block `b` ([`region_block`]). With two or more
    /// covered blocks, all inside the framebuffer, at the coarse rate: the depth test of each
    /// block at full rate, one kernel call on the coarse grid (`cfp`, from
    /// [`TileRaster::coarse_prim`]) for the coarse pixels with a passing pixel (the others run
    /// as helpers), and each coarse lane's colour stored to the passing pixels it covers.
    /// Otherwise (one block costs a call either way) each block at full rate.
    fn shade_region(
        &mut self,
        prim: &Prim,
        fp: &FragPrim,
        cfp: &FragPrim,
        x: i32,
        y: i32,
        masks: &[u32; COARSE_BLOCKS],
    ) {
        let job = self.job;
        let ops = &job.ops;
        let t = &job.targets;
        let covered = masks.iter().filter(|&&m| m != 0).count();
        let in_buffer = (0..COARSE_BLOCKS).all(|b| {
            let (bx, by) = region_block(x, y, b);
            masks[b] == 0 || (bx as usize + 4 <= t.width && by as usize + 2 <= t.height)
        });
        if covered < 2 || !in_buffer {
            for (b, &m) in masks.iter().enumerate() {
                if m != 0 {
                    let (bx, by) = region_block(x, y, b);
                    self.shade::<false>(prim, fp, bx, by, m);
                }
            }
            return;
        }
        let mut pass = *masks;
        if let (Some(d), DepthTarget::D24(p)) = (&ops.depth, t.depth) {
            for (b, m) in pass.iter_mut().enumerate() {
                if *m == 0 {
                    continue;
                }
                let (bx, by) = region_block(x, y, b);
                let (fx, fy) = ((bx - prim.ref_x) as f32, (by - prim.ref_y) as f32);
                // SAFETY: the block lies inside the framebuffer (checked above) and inside
                // this task's tile (it has covered pixels), which no other task touches.
                *m = unsafe {
                    let p = p.add(by as usize * t.width + bx as usize);
                    block::depth_plane_d24(d.func, d.write, p, t.width, *m, &prim.z, fx, fy)
                };
            }
        }
        let lanes = pass.iter().enumerate().fold(0, |acc, (b, &m)| {
            acc | u32::from(COARSE_BITS[b][m as usize])
        });
        if lanes == 0 {
            return;
        }
        let shaded = self.run_kernel(cfp, x / CX, y / CY, lanes);
        if shaded != lanes {
            // A coarse lane the kernel dropped drops every pixel it covers (eligible
            // programs do not discard, so this is only for kernels that break the promise).
            for (b, m) in pass.iter_mut().enumerate() {
                for (l, &c) in COARSE_LANE[b].iter().enumerate() {
                    *m &= !((((shaded >> c) & 1) ^ 1) << l);
                }
            }
        }
        let mut color = [[0.0f32; LANES]; 4];
        for (b, &mask) in pass.iter().enumerate() {
            if mask == 0 {
                continue;
            }
            self.stats.fragments += u64::from(mask.count_ones());
            let (bx, by) = region_block(x, y, b);
            let base = by as usize * t.width + bx as usize;
            for &(buf, out) in &ops.writes[..ops.n_writes] {
                if let ColorTarget::Rgba8(p) = t.colors[buf] {
                    for (k, dst) in color.iter_mut().enumerate() {
                        let src = &self.quad.color[out * 4 + k];
                        for (d, &c) in dst.iter_mut().zip(&COARSE_LANE[b]) {
                            *d = src[c];
                        }
                    }
                    // SAFETY: as for the depth test, for the colour buffer; `[u8; 4]` pixels
                    // are one word.
                    unsafe {
                        block::store_rgba8(
                            p.add(base).cast::<u32>(),
                            t.width,
                            &color,
                            mask,
                            ops.integer_color,
                        )
                    };
                }
            }
        }
    }

    /// The general path, one lane at a time: every state and format, and blocks that
    /// cross the framebuffer's edge.
    /// `coverage`, for antialiased primitives, multiplies each lane's alpha after the kernel.
    fn shade_lanes(
        &mut self,
        prim: &Prim,
        fp: &FragPrim,
        x: i32,
        y: i32,
        mut mask: u32,
        coverage: Option<&[f32; LANES]>,
    ) {
        let job = self.job;
        let ops = &job.ops;
        let t = &job.targets;
        let lane_index = |l: usize| pixel_index(t, x, y, l);
        let mut z = block::plane(&prim.z, (x - prim.ref_x) as f32, (y - prim.ref_y) as f32);
        if ops.early {
            mask = self.stencil_depth(mask, &z, prim.front, x, y);
            if mask == 0 {
                return;
            }
        }
        mask = self.run_kernel(fp, x, y, mask);
        if let Some(c) = coverage {
            // GL 2.1 section 3.12: the coverage multiplies the fragment's alpha.
            for out in 0..ops.color_outputs {
                for (a, &cl) in self.quad.color[out * 4 + 3].iter_mut().zip(c) {
                    *a *= cl;
                }
            }
        }
        // GL 2.1 section 4.1.3, before the alpha test: alpha to coverage, alpha to one.
        if let Some(threshold) = ops.alpha_coverage {
            for (l, &a) in self.quad.color[3].iter().enumerate() {
                if saturate(a) < threshold {
                    mask &= !(1 << l);
                }
            }
        }
        if ops.alpha_to_one {
            for out in 0..ops.color_outputs {
                self.quad.color[out * 4 + 3] = [1.0; LANES];
            }
        }
        if !ops.early {
            if let Some(at) = &ops.alpha {
                let alpha = &self.quad.color[3];
                for (l, &a) in alpha.iter().enumerate() {
                    if !at.func.test(saturate(a), at.reference) {
                        mask &= !(1 << l);
                    }
                }
            }
            if ops.writes_depth {
                z = self.quad.depth;
            }
            mask = self.stencil_depth(mask, &z, prim.front, x, y);
        }
        if mask == 0 {
            return;
        }
        self.stats.fragments += u64::from(mask.count_ones());
        for &(buf, out) in &ops.writes[..ops.n_writes] {
            let color = &self.quad.color[out * 4..out * 4 + 4];
            let mut m = mask;
            while m != 0 {
                let l = m.trailing_zeros() as usize;
                m &= m - 1;
                let src = [color[0][l], color[1][l], color[2][l], color[3][l]];
                let i = lane_index(l);
                match t.colors[buf] {
                    // SAFETY (both arms): lane `l` is covered, so pixel `i` is inside the
                    // framebuffer and inside this task's tile, which no other task touches.
                    ColorTarget::Rgba8(p) => unsafe { store_rgba8(ops, &mut *p.add(i), src) },
                    ColorTarget::Rgba32f(p) => unsafe { store_rgba32f(ops, &mut *p.add(i), src) },
                    ColorTarget::None => {}
                }
            }
        }
    }

    /// The stencil and depth tests of the lanes in `mask`; returns the lanes that pass.
    fn stencil_depth(&self, mut mask: u32, z: &[f32; LANES], front: bool, x: i32, y: i32) -> u32 {
        let ops = &self.job.ops;
        if ops.stencil.is_none() && ops.depth.is_none() {
            return mask;
        }
        let t = &self.job.targets;
        if let (None, Some(d), DepthTarget::D24(p)) = (&ops.stencil, &ops.depth, t.depth) {
            if x as usize + 4 <= t.width && y as usize + 2 <= t.height {
                // SAFETY: the block lies inside the buffer and inside this task's tile.
                let p = unsafe { p.add(pixel_index(t, x, y, 0)) };
                // SAFETY: as above.
                return unsafe { block::depth_d24(d.func, d.write, p, t.width, mask, z) };
            }
        }
        let mut m = mask;
        while m != 0 {
            let l = m.trailing_zeros() as usize;
            m &= m - 1;
            let i = pixel_index(t, x, y, l);
            let face = ops.stencil.as_ref().map(|f| &f[usize::from(!front)]);
            if let Some(f) = face {
                // SAFETY: lane `l` is covered, so pixel `i` is in the buffers and in our tile.
                let stored = unsafe { *t.stencil.add(i) };
                if !f.test(stored) {
                    // SAFETY: as above.
                    unsafe { *t.stencil.add(i) = f.update(f.fail, stored) };
                    mask &= !(1 << l);
                    continue;
                }
            }
            // SAFETY: as above.
            let pass = ops
                .depth
                .as_ref()
                .is_none_or(|d| unsafe { depth::test(d, t.depth, i, z[l]) });
            if let Some(f) = face {
                // SAFETY: as above; the depth test does not touch the stencil buffer.
                unsafe {
                    let s = t.stencil.add(i);
                    *s = f.update(if pass { f.depth_pass } else { f.depth_fail }, *s);
                }
            }
            if !pass {
                mask &= !(1 << l);
            }
        }
        mask
    }
}

/// Buffer index of lane `l` of the block at `(x, y)`.
#[inline]
fn pixel_index(t: &Targets, x: i32, y: i32, l: usize) -> usize {
    (y as usize + (l >> 2)) * t.width + x as usize + (l & 3)
}

#[inline]
fn store_rgba8(ops: &FragOps, dst: &mut [u8; 4], src: [f32; 4]) {
    let clamped = src.map(saturate);
    let out = match (&ops.logic_op, &ops.blend) {
        (Some(op), _) => logic_op(*op, clamped, dst),
        (None, Some(b)) => {
            let d = dst.map(|c| f32::from(c) / 255.0);
            blend(b, &clamped, &d, &ops.blend_color_clamped).map(unorm8)
        }
        (None, None) => clamped.map(unorm8),
    };
    if ops.color_mask == [true; 4] {
        *dst = out;
    } else {
        for k in 0..4 {
            if ops.color_mask[k] {
                dst[k] = out[k];
            }
        }
    }
}

/// `op` on the source's 8-bit value and the stored one. Kept out of line: it is rare, and
/// inlined it made the common paths of `shade` longer.
#[inline(never)]
fn logic_op(op: LogicOp, src: [f32; 4], dst: &[u8; 4]) -> [u8; 4] {
    let s = src.map(unorm8);
    [0, 1, 2, 3].map(|k| op.apply(s[k], dst[k]))
}

#[inline]
fn store_rgba32f(ops: &FragOps, dst: &mut [f32; 4], src: [f32; 4]) {
    let out = match (&ops.blend, ops.clamp_float) {
        (Some(b), false) => blend(b, &src, dst, &b.color),
        (Some(b), true) => blend(b, &src.map(saturate), dst, &ops.blend_color_clamped),
        (None, false) => src,
        (None, true) => src.map(saturate),
    };
    for k in 0..4 {
        if ops.color_mask[k] {
            dst[k] = out[k];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A coarse call's lane `l` for the region at `(x, y)` reads each plane at the centre of
    /// the coarse pixel covering `(x + CX * (l & 3), y + CY * (l >> 2))`, worked out in f64
    /// from the primitive's own reference, for references of either parity and sign.
    #[test]
    fn coarse_planes_sample_the_coarse_pixel_centres() {
        let p = Plane {
            a: 0.375,
            dx: 0.0625,
            dy: -0.03125,
        };
        for (ref_x, ref_y) in [(0, 0), (5, 3), (-7, -2), (130, 77)] {
            let (rx, ry, ox, oy) = coarse_ref(ref_x, ref_y);
            let c = coarse_plane(&p, ox, oy);
            for (x, y) in [(0, 0), (8, 4), (128, 60), (-16, -8)] {
                let (qx, qy) = (x / CX, y / CY);
                for l in 0..LANES as i32 {
                    let got = c.at((qx - rx + (l & 3)) as f32, (qy - ry + (l >> 2)) as f32);
                    // The coarse pixel's pixels, relative to the reference, and their mean.
                    let (px, py) = (x + CX * (l & 3), y + CY * (l >> 2));
                    let cx = f64::from(px - ref_x) + f64::from(CX - 1) / 2.0;
                    let cy = f64::from(py - ref_y) + f64::from(CY - 1) / 2.0;
                    let want = f64::from(p.a) + f64::from(p.dx) * cx + f64::from(p.dy) * cy;
                    assert!(
                        (f64::from(got) - want).abs() < 1e-6,
                        "ref ({ref_x}, {ref_y}) region ({x}, {y}) lane {l}: {got} vs {want}"
                    );
                }
            }
        }
        // Each coarse lane covers CX * CY pixels of the region.
        let mut count = [0; LANES];
        for b in COARSE_LANE {
            for c in b {
                count[c] += 1;
            }
        }
        assert_eq!(count, [CX * CY; LANES]);
    }

    #[test]
    fn rect_mask_cuts_columns_and_rows() {
        let clip = PixRect {
            x0: 5,
            y0: 3,
            x1: 7,
            y1: 10,
        };
        // Columns 5, 6 of block x = 4 are lanes 1, 2; row 2 is out, row 3 in.
        assert_eq!(rect_mask(4, 2, &clip), 0b0110 << 4);
        assert_eq!(rect_mask(8, 4, &clip), 0);
        assert_eq!(rect_mask(4, 4, &clip), 0b0110_0110);
    }

    /// The grid classification against the per-block tests it replaced: for each of the 16
    /// blocks, each edge not known inside evaluated at the block's corner, rejected when its
    /// largest value over the block is negative, accepted when its smallest is not; and the
    /// grid's clip mask against the sub-block loop bounds of the descent.
    #[test]
    fn classify_grid_matches_per_block_tests() {
        let mut seed = 0x5851_f42d_4c95_7f2du64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        };
        let mut mixed = 0;
        for _ in 0..20_000 {
            let sub = [4, 16][(next() % 2) as usize];
            let (x, y) = (
                (next() % 64) as i32 * 4 * sub,
                (next() % 64) as i32 * 4 * sub,
            );
            let edges: [Edge; 3] = std::array::from_fn(|_| {
                let a = (next() % 4096) as i64 - 2048;
                let b = (next() % 4096) as i64 - 2048;
                // Through a random point of the grid.
                let (px, py) = (
                    i64::from(x) + (next() % (4 * sub as u64)) as i64,
                    i64::from(y) + (next() % (4 * sub as u64)) as i64,
                );
                Edge {
                    a,
                    b,
                    c: -a * px - b * py,
                }
            });
            let bounds = TriBounds::new(&edges);
            let inside = (next() % 8) as u32;
            let got = classify_grid(&edges, &bounds.hi, &bounds.lo, x, y, sub, inside);
            let last = i64::from(sub - 1);
            for bit in 0..16 {
                let (sx, sy) = (x + (bit & 3) * sub, y + (bit >> 2) * sub);
                let mut reject = false;
                for (k, e) in edges.iter().enumerate() {
                    if inside & (1 << k) != 0 {
                        continue;
                    }
                    let v = e.at(i64::from(sx), i64::from(sy));
                    reject |= v + bounds.hi[k] * last < 0;
                    let accept = v + bounds.lo[k] * last >= 0;
                    assert_eq!(
                        got.accept[k] >> bit & 1 != 0,
                        accept,
                        "edge {k} block {bit}"
                    );
                }
                assert_eq!(got.reject >> bit & 1 != 0, reject, "block {bit}");
            }
            mixed += u32::from(got.reject != 0 && got.reject != 0xffff);
            let clip = PixRect {
                x0: x + (next() % (4 * sub as u64)) as i32,
                y0: y + (next() % (4 * sub as u64)) as i32,
                x1: x + 1 + (next() % (4 * sub as u64)) as i32,
                y1: y + 1 + (next() % (4 * sub as u64)) as i32,
            };
            let mut want = 0u32;
            let mut sy = y.max(clip.y0 & !(sub - 1));
            while sy < (y + 4 * sub).min(clip.y1) {
                let mut sx = x.max(clip.x0 & !(sub - 1));
                while sx < (x + 4 * sub).min(clip.x1) {
                    want |= 1 << ((sy - y) / sub * 4 + (sx - x) / sub);
                    sx += sub;
                }
                sy += sub;
            }
            assert_eq!(
                grid_mask(x, y, sub, &clip),
                want,
                "{clip:?} at ({x}, {y}) by {sub}"
            );
        }
        assert!(
            mixed > 5_000,
            "only {mixed} grids with both rejected and live blocks"
        );
    }

    /// Diamond exit for one pixel computed independently: the segment, with both endpoints
    /// moved by `(-e, -e^2)`, is clipped against the four open half-planes of the diamond in
    /// f64 (Liang-Barsky); the fragment exists iff something remains and the end is outside.
    fn reference(s: &Segment, i: i64, j: i64) -> bool {
        let (eps, eps2) = (1e-7, 1e-14);
        let f = FIXED_ONE as f64;
        let (ax, ay) = (s.xa as f64 / f - eps, s.ya as f64 / f - eps2);
        let (bx, by) = (s.xb as f64 / f - eps, s.yb as f64 / f - eps2);
        let (cx, cy) = (i as f64 + 0.5, j as f64 + 0.5);
        if (bx - cx).abs() + (by - cy).abs() < 0.5 {
            return false;
        }
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        for (nx, ny) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
            // n . (P(t) - C) < 1/2  <=>  t * p < q
            let p = nx * (bx - ax) + ny * (by - ay);
            let q = 0.5 - (nx * (ax - cx) + ny * (ay - cy));
            if p == 0.0 {
                if q <= 0.0 {
                    return false;
                }
            } else if p > 0.0 {
                hi = hi.min(q / p);
            } else {
                lo = lo.max(q / p);
            }
        }
        lo < hi
    }

    #[test]
    fn diamond_exit_matches_a_brute_force_reference() {
        // Endpoints on a coarse sub-pixel grid hit centres, diamond vertices and boundaries.
        let coords: Vec<i64> = (0..=12).map(|k| k * 32 + 256).collect();
        let mut checked = 0;
        for &xa in &coords {
            for &ya in coords.iter().step_by(3) {
                for &xb in coords.iter().step_by(2) {
                    for &yb in &coords {
                        if xa == xb && ya == yb {
                            continue;
                        }
                        let s = Segment {
                            xa,
                            ya,
                            xb,
                            yb,
                            ..Segment::default()
                        };
                        let y_major = (yb - ya).abs() > (xb - xa).abs();
                        for i in 0..4 {
                            for j in 0..4 {
                                let (major, minor) = if y_major { (j, i) } else { (i, j) };
                                let ours = diamond_exit(&s, major, y_major) == Some(minor);
                                assert_eq!(ours, reference(&s, i, j), "{s:?} pixel ({i}, {j})");
                                checked += 1;
                            }
                        }
                    }
                }
            }
        }
        assert!(checked > 10_000);
    }
}
