//! Tile rasterization: one task per 64x64 tile walks the tile's primitives in draw order,
//! finds covered 4x2 blocks (triangles by a 64 → 16 → 4 trivial accept/reject descent,
//! lines by the diamond-exit rule, points as rectangles), and runs each block through the
//! fragment pipeline in GL's order: (scissor, by the raster rectangle), early or late
//! stencil and depth, the fragment kernel, alpha test, blending, colour mask, store.
//!
//! Nothing here allocates: a tile's state is a `FragQuad` and a 512-byte line bitmap.

use crate::abi::{FragPrim, FragQuad, FragmentKernelFn, KernelEnv, ThreadCtx, LANES};
use crate::bin::Chunk;
use crate::blend::blend;
use crate::depth;
use crate::draw::DrawStats;
use crate::fpenv::FtzGuard;
use crate::framebuffer::{depth_to_d24, saturate, unorm8, ColorTarget, DepthTarget, Targets};
use crate::limits::{BLOCK_SIZE, FIXED_ONE, MAX_DRAW_BUFFERS, SUBTILE_SIZE, TILE_SIZE};
use crate::setup::{Coverage, Edge, PixRect, Prim, Segment};
use crate::state::{AlphaTest, BlendState, CompareFunc, DepthState};
use crate::stencil::Face;

/// The fragment pipeline of a draw, prepared once.
pub(crate) struct FragOps {
    /// Stencil and depth run before the kernel (it neither discards nor writes depth and
    /// there is no alpha test, so the order cannot be observed).
    pub early: bool,
    pub alpha: Option<AlphaTest>,
    /// Front and back faces; `None` when disabled or without a stencil buffer.
    pub stencil: Option<[Face; 2]>,
    pub depth: Option<DepthState>,
    pub blend: Option<BlendState>,
    /// The blend constant clamped to [0, 1], for fixed-point buffers.
    pub blend_color_clamped: [f32; 4],
    pub color_mask: [bool; 4],
    /// `(colour buffer, kernel output)` pairs to write.
    pub writes: [(usize, usize); MAX_DRAW_BUFFERS],
    pub n_writes: usize,
    pub writes_depth: bool,
}

/// Everything a tile task needs, shared by all tiles of a draw.
pub(crate) struct Job<'a> {
    pub targets: Targets,
    pub chunks: &'a [Chunk],
    pub ops: FragOps,
    pub kernel: FragmentKernelFn,
    pub env: &'a KernelEnv,
    pub n_inputs: u32,
    pub loop_budget: i64,
    pub tiles_x: u32,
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
                Coverage::Triangle(edges) => r.triangle(prim, &fp, edges, &clip),
                Coverage::Line(seg) => r.line(prim, &fp, seg, &clip),
                Coverage::Rect => r.full(prim, &fp, tx, ty, TILE_SIZE, &clip),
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

impl TileRaster<'_> {
    fn triangle(&mut self, prim: &Prim, fp: &FragPrim, edges: &[Edge; 3], clip: &PixRect) {
        self.descend(
            prim,
            fp,
            edges,
            self.tile.x0,
            self.tile.y0,
            TILE_SIZE,
            0,
            clip,
        );
    }

    /// Visits the `size`-square block at `(x, y)`; bit `k` of `inside` says edge `k` is
    /// already known to contain the whole block.
    #[allow(clippy::too_many_arguments)]
    fn descend(
        &mut self,
        prim: &Prim,
        fp: &FragPrim,
        edges: &[Edge; 3],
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
            if v + (e.a.max(0) + e.b.max(0)) * last < 0 {
                return;
            }
            if v + (e.a.min(0) + e.b.min(0)) * last >= 0 {
                inside |= 1 << k;
            }
        }
        if inside == 0b111 {
            self.full(prim, fp, x, y, size, clip);
        } else if size == BLOCK_SIZE {
            self.partial_block(prim, fp, edges, x, y, inside, clip);
        } else {
            let sub = if size == TILE_SIZE {
                SUBTILE_SIZE
            } else {
                BLOCK_SIZE
            };
            let mut sy = y;
            while sy < y + size {
                if sy + sub > clip.y0 && sy < clip.y1 {
                    let mut sx = x;
                    while sx < x + size {
                        if sx + sub > clip.x0 && sx < clip.x1 {
                            self.descend(prim, fp, edges, sx, sy, sub, inside, clip);
                        }
                        sx += sub;
                    }
                }
                sy += sub;
            }
        }
    }

    /// A 4x4 block that some edge crosses: evaluate the edges per pixel.
    #[allow(clippy::too_many_arguments)]
    fn partial_block(
        &mut self,
        prim: &Prim,
        fp: &FragPrim,
        edges: &[Edge; 3],
        x: i32,
        y: i32,
        inside: u32,
        clip: &PixRect,
    ) {
        let mut mask16 = 0xffffu32;
        for (k, e) in edges.iter().enumerate() {
            if inside & (1 << k) != 0 {
                continue;
            }
            let v0 = e.at(i64::from(x), i64::from(y));
            let mut m = 0u32;
            for bit in 0..16 {
                let v = v0 + e.a * i64::from(bit & 3) + e.b * i64::from(bit >> 2);
                m |= u32::from(v >= 0) << bit;
            }
            mask16 &= m;
        }
        for half in 0..2 {
            let by = y + 2 * half;
            let mask = (mask16 >> (8 * half)) & 0xff & rect_mask(x, by, clip);
            if mask != 0 {
                self.shade(prim, fp, x, by, mask);
            }
        }
    }

    /// Every pixel of the block that lies in `clip`.
    #[allow(clippy::too_many_arguments)]
    fn full(&mut self, prim: &Prim, fp: &FragPrim, x: i32, y: i32, size: i32, clip: &PixRect) {
        let y_end = (y + size).min(clip.y1);
        let x_end = (x + size).min(clip.x1);
        let mut by = y.max(clip.y0 & !1);
        while by < y_end {
            let mut bx = x.max(clip.x0 & !3);
            while bx < x_end {
                let mask = rect_mask(bx, by, clip);
                if mask != 0 {
                    self.shade(prim, fp, bx, by, mask);
                }
                bx += 4;
            }
            by += 2;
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
        for i in major0..major1 {
            if let Some(j) = diamond_exit(seg, i64::from(i), y_major) {
                if j >= i64::from(minor0) && j < i64::from(minor1) {
                    let (px, py) = if y_major {
                        (j as i32, i)
                    } else {
                        (i, j as i32)
                    };
                    rows[(py - self.tile.y0) as usize] |= 1 << (px - self.tile.x0);
                }
            }
        }
        let mut r = (clip.y0 - self.tile.y0) & !1;
        while r < clip.y1 - self.tile.y0 {
            let pair = rows[r as usize] | rows[r as usize + 1];
            let mut cols = pair;
            while cols != 0 {
                let c = (cols.trailing_zeros() as i32) & !3;
                let lo = (rows[r as usize] >> c) & 0xf;
                let hi = (rows[r as usize + 1] >> c) & 0xf;
                self.shade(
                    prim,
                    fp,
                    self.tile.x0 + c,
                    self.tile.y0 + r,
                    (lo | (hi << 4)) as u32,
                );
                cols &= !(0xfu64 << c);
            }
            r += 2;
        }
    }

    /// Runs one covered 4x2 block through the fragment pipeline.
    fn shade(&mut self, prim: &Prim, fp: &FragPrim, x: i32, y: i32, mut mask: u32) {
        let job = self.job;
        let ops = &job.ops;
        let t = &job.targets;
        let lane_index = |l: usize| pixel_index(t, x, y, l);
        let (fx, fy) = ((x - prim.ref_x) as f32, (y - prim.ref_y) as f32);
        let mut z = [0.0f32; LANES];
        for (l, zl) in z.iter_mut().enumerate() {
            *zl = prim.z.at(fx + (l & 3) as f32, fy + (l >> 2) as f32);
        }
        if ops.early {
            mask = self.stencil_depth(mask, &z, prim.front, x, y);
            if mask == 0 {
                return;
            }
        }
        self.quad.x = x;
        self.quad.y = y;
        self.quad.mask = mask;
        // SAFETY: `Program::new`'s contract: the kernel reads `n_inputs` planes, which
        // setup stored at `fp.inputs`, and writes only `self.quad`.
        unsafe { (job.kernel)(job.env, &mut self.tc, fp, &mut self.quad) };
        self.stats.fragment_calls += 1;
        mask &= self.quad.mask;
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
            if let (ColorTarget::Rgba8(p), None, [true, true, true, true]) =
                (t.colors[buf], &ops.blend, ops.color_mask)
            {
                // The common case without per-pixel branches: convert all lanes, store the
                // covered ones.
                let px: [[u8; 4]; LANES] = std::array::from_fn(|l| {
                    [
                        unorm8(color[0][l]),
                        unorm8(color[1][l]),
                        unorm8(color[2][l]),
                        unorm8(color[3][l]),
                    ]
                });
                let mut m = mask;
                while m != 0 {
                    let l = m.trailing_zeros() as usize;
                    m &= m - 1;
                    // SAFETY: lane `l` is covered, so its pixel is inside the framebuffer and
                    // inside this task's tile, which no other task touches.
                    unsafe { *p.add(lane_index(l)) = px[l] };
                }
                continue;
            }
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
                return depth_block_d24(d, p, t.width, pixel_index(t, x, y, 0), mask, z);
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

/// The depth test of a whole 4x2 block inside a 24-bit buffer, without stencil: all eight
/// stored values are loaded, compared with one function and rewritten where covered and
/// passing. Returns the lanes in `mask` that pass.
#[inline]
fn depth_block_d24(
    d: &DepthState,
    p: *mut u32,
    width: usize,
    base: usize,
    mask: u32,
    z: &[f32; LANES],
) -> u32 {
    let zf = z.map(depth_to_d24);
    let mut stored = [0u32; LANES];
    // SAFETY: the caller checked that the block lies inside the buffer, so rows `base` and
    // `base + width` hold four pixels each; the block is inside this task's tile.
    unsafe {
        std::ptr::copy_nonoverlapping(p.add(base), stored.as_mut_ptr(), 4);
        std::ptr::copy_nonoverlapping(p.add(base + width), stored.as_mut_ptr().add(4), 4);
    }
    fn bits(zf: &[u32; LANES], stored: &[u32; LANES], f: impl Fn(u32, u32) -> bool) -> u32 {
        (0..LANES).fold(0, |m, l| m | (u32::from(f(zf[l], stored[l])) << l))
    }
    let pass = mask
        & match d.func {
            CompareFunc::Never => 0,
            CompareFunc::Less => bits(&zf, &stored, |a, b| a < b),
            CompareFunc::Equal => bits(&zf, &stored, |a, b| a == b),
            CompareFunc::Lequal => bits(&zf, &stored, |a, b| a <= b),
            CompareFunc::Greater => bits(&zf, &stored, |a, b| a > b),
            CompareFunc::Notequal => bits(&zf, &stored, |a, b| a != b),
            CompareFunc::Gequal => bits(&zf, &stored, |a, b| a >= b),
            CompareFunc::Always => 0xff,
        };
    if d.write && pass != 0 {
        for l in 0..LANES {
            if pass & (1 << l) != 0 {
                stored[l] = zf[l];
            }
        }
        // SAFETY: as above.
        unsafe {
            std::ptr::copy_nonoverlapping(stored.as_ptr(), p.add(base), 4);
            std::ptr::copy_nonoverlapping(stored.as_ptr().add(4), p.add(base + width), 4);
        }
    }
    pass
}

/// Buffer index of lane `l` of the block at `(x, y)`.
#[inline]
fn pixel_index(t: &Targets, x: i32, y: i32, l: usize) -> usize {
    (y as usize + (l >> 2)) * t.width + x as usize + (l & 3)
}

#[inline]
fn store_rgba8(ops: &FragOps, dst: &mut [u8; 4], src: [f32; 4]) {
    let clamped = src.map(saturate);
    let out = match &ops.blend {
        Some(b) => {
            let d = dst.map(|c| f32::from(c) / 255.0);
            blend(b, &clamped, &d, &ops.blend_color_clamped).map(unorm8)
        }
        None => clamped.map(unorm8),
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

#[inline]
fn store_rgba32f(ops: &FragOps, dst: &mut [f32; 4], src: [f32; 4]) {
    let out = match &ops.blend {
        Some(b) => blend(b, &src, dst, &b.color),
        None => src,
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
                        let s = Segment { xa, ya, xb, yb };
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
