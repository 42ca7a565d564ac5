//! The draw driver: validation, then three parallel phases on a rayon pool — vertex
//! shading, setup and binning in chunks of primitives, and rasterization of one tile per
//! task. Phases meet at barriers; within a phase tasks share nothing mutable except the
//! disjoint tiles of the framebuffer, so results do not depend on the thread count or on
//! the order in which tiles run.

use crate::bin::Chunk;
use crate::blend::IntBlend;
use crate::clip::ClipPlanes;
use crate::draw::{Draw, DrawError, DrawStats};
use crate::framebuffer::DepthFormat;
use crate::framebuffer::{saturate, Framebuffer};
use crate::limits::{
    GUARD_BAND, MAX_CLIP_PLANES, MAX_DRAW_BUFFERS, MAX_DRAW_VERTICES, MAX_FRAGMENT_INPUTS,
    MAX_LINE_WIDTH, MAX_VERTEX_SLOTS, MAX_VIEWPORT_SIZE, PRIMS_PER_SETUP_TASK, TILE_ORDER,
    TILE_SIZE,
};
use crate::pipeline_state::{FrontFace, LineStipple, PolygonMode, RasterState, ShadeModel};
use crate::prim::{self, Shape};
use crate::setup::{DepthOffset, InputRef, PixRect, Scratch, Setup, SlotRef};
use crate::stencil::Face;
use crate::tile::{render_tile, FragOps, Job};
use crate::vertex;
use rayon::prelude::*;

/// Upper bound on setup chunks per draw: each holds one bin offset per tile.
const MAX_CHUNKS: usize = 256;

/// The order tiles are handed to the pool. Results are identical for every order (that is
/// tested); the knob exists to prove it and to study cache behaviour.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum TileOrder {
    /// Bottom row first, left to right.
    #[default]
    RowMajor,
    /// The reverse of `RowMajor`.
    Reversed,
    /// A pseudo-random permutation from the seed.
    Shuffled(u64),
}

/// A rayon pool of a chosen size that draws.
pub struct Renderer {
    pool: rayon::ThreadPool,
    tile_order: TileOrder,
}

impl std::fmt::Debug for Renderer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Renderer")
            .field("threads", &self.pool.current_num_threads())
            .field("tile_order", &self.tile_order)
            .finish()
    }
}

impl Renderer {
    /// A renderer with `threads` worker threads (0: one per core).
    pub fn new(threads: usize) -> Result<Self, rayon::ThreadPoolBuildError> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .thread_name(|i| format!("tessera-raster-{i}"))
            .build()?;
        Ok(Self {
            pool,
            tile_order: TileOrder::RowMajor,
        })
    }

    /// Number of worker threads.
    pub fn threads(&self) -> usize {
        self.pool.current_num_threads()
    }

    /// Sets the order in which tiles are scheduled.
    pub fn set_tile_order(&mut self, order: TileOrder) {
        self.tile_order = order;
    }

    /// Executes `draw` into `fb` on this renderer's pool.
    pub fn draw(&self, fb: &mut Framebuffer, draw: &Draw) -> Result<DrawStats, DrawError> {
        self.pool.install(|| execute(fb, draw, self.tile_order))
    }
}

/// Executes `draw` into `fb` on `pool`, or on rayon's global pool when `None`.
pub fn draw(
    fb: &mut Framebuffer,
    draw: &Draw,
    pool: Option<&rayon::ThreadPool>,
) -> Result<DrawStats, DrawError> {
    match pool {
        Some(p) => p.install(|| execute(fb, draw, TileOrder::RowMajor)),
        None => execute(fb, draw, TileOrder::RowMajor),
    }
}

pub(crate) fn validate(draw: &Draw) -> Result<(), DrawError> {
    let vk = draw.program.vertex();
    let fk = draw.program.fragment();
    let slot = |what: &str, s: u32, width: u32| {
        if u64::from(s) + u64::from(width) > u64::from(vk.n_outputs) {
            Err(DrawError::BadSlot(format!(
                "{what} slot {s} (+{width}) is beyond the vertex kernel's {} outputs",
                vk.n_outputs
            )))
        } else {
            Ok(())
        }
    };
    if vk.n_inputs > MAX_VERTEX_SLOTS || vk.n_outputs > MAX_VERTEX_SLOTS {
        return Err(DrawError::BadSlot(format!(
            "vertex kernel has {} inputs and {} outputs; at most {MAX_VERTEX_SLOTS} each",
            vk.n_inputs, vk.n_outputs
        )));
    }
    slot("position", draw.outputs.position, 4)?;
    if let Some(s) = draw.outputs.point_size {
        slot("point size", s, 1)?;
    }
    if let Some(s) = draw.outputs.clip_vertex {
        slot("clip vertex", s, 4)?;
    }
    for (i, inp) in draw.inputs.iter().enumerate() {
        slot(&format!("fragment input {i} front"), inp.front, 1)?;
        if let Some(b) = inp.back {
            slot(&format!("fragment input {i} back"), b, 1)?;
        }
    }
    if draw.inputs.len() > MAX_FRAGMENT_INPUTS {
        return Err(DrawError::BadSlot(format!(
            "{} fragment inputs; at most {MAX_FRAGMENT_INPUTS}",
            draw.inputs.len()
        )));
    }
    if fk.n_inputs as usize != draw.inputs.len() {
        return Err(DrawError::InputCountMismatch {
            kernel: fk.n_inputs,
            draw: draw.inputs.len(),
        });
    }
    if fk.color_outputs as usize > MAX_DRAW_BUFFERS {
        return Err(DrawError::BadSlot(format!(
            "{} colour outputs; at most {MAX_DRAW_BUFFERS}",
            fk.color_outputs
        )));
    }
    if vk.n_inputs > 0 && !draw.vertices.len().is_multiple_of(vk.n_inputs as usize) {
        return Err(DrawError::RaggedVertexData {
            len: draw.vertices.len(),
            n_inputs: vk.n_inputs,
        });
    }
    if draw.elements.len() > MAX_DRAW_VERTICES {
        return Err(DrawError::TooManyVertices(draw.elements.len()));
    }
    if let Some(f) = draw.edge_flags {
        if f.len() != draw.elements.len() {
            return Err(DrawError::BadState(format!(
                "{} edge flags for {} elements",
                f.len(),
                draw.elements.len()
            )));
        }
    }
    let st = draw.state;
    if st.clip_planes.len() > MAX_CLIP_PLANES {
        return Err(DrawError::BadState(format!(
            "{} user clip planes; at most {MAX_CLIP_PLANES}",
            st.clip_planes.len()
        )));
    }
    Ok(())
}

fn rect_of(r: crate::pipeline_state::Rect) -> PixRect {
    let x1 = i64::from(r.x) + i64::from(r.width.max(0));
    let y1 = i64::from(r.y) + i64::from(r.height.max(0));
    let c = |v: i64| v.clamp(i64::from(i32::MIN / 2), i64::from(i32::MAX / 2)) as i32;
    PixRect {
        x0: c(i64::from(r.x)),
        y0: c(i64::from(r.y)),
        x1: c(x1),
        y1: c(y1),
    }
}

/// The viewport and depth-range transform: window = ndc * scale + offset, for x, y, z.
pub(crate) fn viewport_transform(st: &RasterState) -> ([f64; 3], [f64; 3]) {
    let vp = st.viewport;
    let vw = f64::from(vp.width.clamp(0, MAX_VIEWPORT_SIZE as i32));
    let vh = f64::from(vp.height.clamp(0, MAX_VIEWPORT_SIZE as i32));
    let (n, f) = (
        st.depth_range.near.clamp(0.0, 1.0),
        st.depth_range.far.clamp(0.0, 1.0),
    );
    let scale = [vw / 2.0, vh / 2.0, (f - n) / 2.0];
    let offset = [
        f64::from(vp.x) + vw / 2.0 + f64::from(st.window_offset[0]),
        f64::from(vp.y) + vh / 2.0 + f64::from(st.window_offset[1]),
        (f + n) / 2.0,
    ];
    (scale, offset)
}

fn build_setup(fb: &Framebuffer, draw: &Draw, st: &RasterState) -> Setup {
    let vp = st.viewport;
    let vw = f64::from(vp.width.clamp(0, MAX_VIEWPORT_SIZE as i32));
    let vh = f64::from(vp.height.clamp(0, MAX_VIEWPORT_SIZE as i32));
    let (scale, offset) = viewport_transform(st);
    let guard = [
        (-GUARD_BAND - offset[0]) / scale[0],
        (GUARD_BAND - offset[0]) / scale[0],
        (-GUARD_BAND - offset[1]) / scale[1],
        (GUARD_BAND - offset[1]) / scale[1],
    ];
    let fb_rect = PixRect {
        x0: 0,
        y0: 0,
        x1: fb.width() as i32,
        y1: fb.height() as i32,
    };
    let scissor = st.scissor.map_or(fb_rect, rect_of);
    let viewport = PixRect {
        x0: vp.x.clamp(i32::MIN / 2, i32::MAX / 2),
        y0: vp.y.clamp(i32::MIN / 2, i32::MAX / 2),
        x1: (f64::from(vp.x) + vw).clamp(f64::from(i32::MIN / 2), f64::from(i32::MAX / 2)) as i32,
        y1: (f64::from(vp.y) + vh).clamp(f64::from(i32::MIN / 2), f64::from(i32::MAX / 2)) as i32,
    };
    let flat = st.shade_model == ShadeModel::Flat;
    let mut slots: Vec<SlotRef> = Vec::new();
    let mut slot_index = |s: SlotRef| match slots.iter().position(|x| *x == s) {
        Some(i) => i,
        None => {
            slots.push(s);
            slots.len() - 1
        }
    };
    let inputs: Vec<InputRef> = draw
        .inputs
        .iter()
        .map(|inp| {
            let flat = inp.color && flat;
            let front = slot_index(SlotRef {
                slot: inp.front,
                clamp: inp.clamp,
                flat,
            });
            let back = match inp.back {
                Some(b) if st.two_side => slot_index(SlotRef {
                    slot: b,
                    clamp: inp.clamp,
                    flat,
                }),
                _ => front,
            };
            InputRef {
                front,
                back,
                flat,
                sprite: inp.sprite_coord,
            }
        })
        .collect();
    let mut user_planes = [[0.0f64; 4]; MAX_CLIP_PLANES];
    for (d, p) in user_planes.iter_mut().zip(&st.clip_planes) {
        *d = p.map(f64::from);
    }
    Setup {
        mode: draw.mode,
        scale,
        offset,
        rect: fb_rect.intersect(&scissor).intersect(&viewport),
        point_rect: fb_rect.intersect(&scissor),
        viewport,
        clip: ClipPlanes {
            guard,
            n_user: st.clip_planes.len(),
        },
        user_planes,
        cull: st.cull,
        ccw_is_front: st.front_face == FrontFace::Ccw,
        two_side: st.two_side,
        slots,
        inputs,
        position: draw.outputs.position,
        point_size: draw.outputs.point_size,
        clip_vertex: draw.outputs.clip_vertex,
        point: st.point,
        line: st.line,
        line_width: f64::from(st.line.width.clamp(1.0, MAX_LINE_WIDTH)).round() as i64,
        // Only lines count fragments: points and filled polygons ignore the line stipple.
        stippled: st.line.stipple.is_some()
            && match prim::shape(draw.mode) {
                Shape::Line => true,
                Shape::Triangle => st.polygon_mode.contains(&PolygonMode::Line),
                Shape::Point => false,
            },
        polygon_mode: st.polygon_mode,
        polygon_stipple: st.polygon_stipple.is_some(),
        depth_offset: DepthOffset {
            state: st.polygon_offset,
            float_depth: fb.depth_format() == Some(DepthFormat::F32),
        },
        tiles_x: fb.width().div_ceil(TILE_SIZE as u32),
    }
}

fn build_ops(fb: &Framebuffer, draw: &Draw) -> FragOps {
    let st = draw.state;
    let fk = draw.program.fragment();
    let mut writes = [(0, 0); MAX_DRAW_BUFFERS];
    let mut n_writes = 0;
    for buf in 0..fb.color_buffer_count() {
        let out = if fk.broadcast { 0 } else { buf };
        if st.draw_buffers & (1 << buf) != 0 && out < fk.color_outputs as usize {
            writes[n_writes] = (buf, out);
            n_writes += 1;
        }
    }
    FragOps {
        early: crate::draw::early_fragment_tests(
            fk.discards,
            fk.writes_depth,
            st.alpha_test.is_some() || st.alpha_to_coverage.is_some(),
        ),
        alpha_coverage: st.alpha_to_coverage,
        alpha_to_one: st.alpha_to_one,
        alpha: st.alpha_test.map(|mut a| {
            a.reference = saturate(a.reference);
            a
        }),
        stencil: st
            .stencil
            .filter(|_| fb.has_stencil())
            .map(|s| [Face::new(&s.front), Face::new(&s.back)]),
        depth: st.depth.filter(|_| fb.depth_format().is_some()),
        blend: st.blend,
        // Logic ops replace blending on RGBA8 buffers; float buffers blend in float.
        int_blend: st
            .blend
            .filter(|_| st.integer_color && st.logic_op.is_none())
            .map(|b| IntBlend::new(&b, &b.color.map(saturate))),
        integer_color: st.integer_color,
        logic_op: st.logic_op,
        blend_color_clamped: st.blend.map_or([0.0; 4], |b| b.color.map(saturate)),
        clamp_float: st.clamp_fragment_color,
        color_mask: st.color_mask,
        writes,
        n_writes,
        writes_depth: fk.writes_depth,
        color_outputs: fk.color_outputs as usize,
    }
}

/// A permutation of `0..n` for the tile order.
fn tile_sequence(n: usize, order: TileOrder) -> Vec<usize> {
    let mut v: Vec<usize> = (0..n).collect();
    match order {
        TileOrder::RowMajor => {}
        TileOrder::Reversed => v.reverse(),
        TileOrder::Shuffled(seed) => {
            // Fisher-Yates with SplitMix64: reproducible from the seed.
            let mut s = seed;
            for i in (1..n).rev() {
                s = s.wrapping_add(0x9e37_79b9_7f4a_7c15);
                let mut z = s;
                z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
                z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
                z ^= z >> 31;
                v.swap(i, (z % (i as u64 + 1)) as usize);
            }
        }
    }
    v
}

fn execute(fb: &mut Framebuffer, draw: &Draw, order: TileOrder) -> Result<DrawStats, DrawError> {
    validate(draw)?;
    let n_elem = draw.elements.len();
    let n_prims = prim::count(draw.mode, n_elem);
    if n_prims == 0 {
        return Ok(DrawStats::default());
    }
    let env = draw.program.env();
    let setup = build_setup(fb, draw, draw.state);
    let post = setup.wants_post_vertices().then_some(&setup);
    let shaded = vertex::shade(draw, env, post, &mut fb.spare_vertices)?;

    let tiles_x = setup.tiles_x;
    let n_tiles = tiles_x as usize * fb.height().div_ceil(TILE_SIZE as u32) as usize;
    // A stippled draw's stipple counter runs through its primitives in order.
    let per_chunk = if setup.stippled {
        n_prims
    } else {
        PRIMS_PER_SETUP_TASK.max(n_prims.div_ceil(MAX_CHUNKS))
    };
    let n_attr = setup.slots.len();
    let n_chunks = n_prims.div_ceil(per_chunk);
    let mut spare = std::mem::take(&mut fb.spare_chunks);
    let mut chunks: Vec<Chunk> = (0..n_chunks)
        .map(|_| spare.pop().unwrap_or_default())
        .collect();
    chunks.par_iter_mut().enumerate().for_each(|(c, chunk)| {
        let range = c * per_chunk..((c + 1) * per_chunk).min(n_prims);
        chunk.clear();
        let mut scratch = Scratch::new(n_attr);
        setup.run(
            &shaded,
            &draw.elements,
            draw.edge_flags,
            range,
            &mut scratch,
            chunk,
        );
        if setup.depth_offset.state.fill {
            setup.offset_filled(&mut chunk.prims);
        }
        chunk.finish(n_tiles);
    });

    let fk = draw.program.fragment();
    let targets = fb.targets();
    let ops = build_ops(fb, draw);
    let block_path = Job::block_path(&ops, &targets);
    let job = Job {
        targets,
        chunks: &chunks,
        block_path,
        // Opaque only: the block path also takes blended draws under `integer_color`, and
        // a coarse region's broadcast colour is meant for opaque stores.
        coarse: fk.coarse && block_path && ops.early && ops.blend.is_none(),
        ops,
        kernel: fk.func,
        env,
        n_inputs: fk.n_inputs,
        loop_budget: draw.loop_budget,
        tiles_x,
        line_stipple: draw.state.line.stipple.unwrap_or(LineStipple {
            factor: 1,
            pattern: !0,
        }),
        polygon_stipple: draw.state.polygon_stipple.unwrap_or([!0; 32]),
    };
    let tiles = tile_sequence(n_tiles, order);
    let (mut stats, status) = tiles
        .par_iter()
        .with_max_len(1)
        .map(|&t| render_tile(&job, t))
        .reduce(
            || (DrawStats::default(), 0),
            |(mut a, sa), (b, sb)| {
                a.add(&b);
                (a, sa | sb)
            },
        );
    for c in &chunks {
        stats.add(&c.stats);
    }
    stats.vertices_shaded = shaded.count as u64;
    chunks.append(&mut spare);
    fb.spare_chunks = chunks;
    fb.spare_vertices = shaded.into_spare();
    if status & crate::abi::STATUS_LOOP_LIMIT != 0 {
        return Err(DrawError::LoopLimit);
    }
    Ok(stats)
}

const _: () = assert!(TILE_SIZE == 1 << TILE_ORDER);
