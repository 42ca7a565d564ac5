//! The vertex stage: shades every vertex a draw references exactly once, on the pool.
//!
//! Reuse: a dense index range (every `glDrawArrays`, and index buffers whose range is at most
//! twice their length) is shaded as the range; a sparse index buffer is reduced to its sorted
//! unique indices first. Either way each element maps to one shaded vertex, so strips and
//! indexed meshes shade each vertex once, with no post-transform cache to miss.

use crate::abi::{KernelEnv, ThreadCtx, VertexBatch, LANES, STATUS_LOOP_LIMIT};
use crate::draw::{Draw, DrawError, Elements};
use crate::fpenv::FtzGuard;
use crate::limits::VERTEX_GROUPS_PER_TASK;
use crate::setup::{PostVertex, Setup};
use rayon::prelude::*;
use std::mem::MaybeUninit;

/// How an element position finds its shaded vertex.
enum VertexMap {
    /// Shaded vertex `i` is vertex `base + i`.
    Dense { base: u32 },
    /// Element `e`'s shaded vertex is `map[e]`; shaded vertex `i` is vertex `unique[i]`.
    Sparse { map: Vec<u32>, unique: Vec<u32> },
}

/// The shaded vertices of a draw: output slot `s` of shaded vertex `v` is at
/// `outputs[(v / 8) * stride + s * 8 + v % 8]`, the layout the kernel wrote.
pub(crate) struct Shaded {
    outputs: Vec<f32>,
    stride: usize,
    map: VertexMap,
    /// Window positions and outcodes per shaded vertex (padding lanes included), when setup
    /// asked for them.
    post: Option<Vec<PostVertex>>,
    /// Number of real (not padding) shaded vertices.
    pub count: usize,
}

/// The buffers of the last draw's [`Shaded`], emptied, for the next draw into the same
/// framebuffer: 100,000 vertices are megabytes of fresh pages otherwise (page faults and their
/// zeroing were 6 % of a vertex-bound frame).
#[derive(Default)]
pub(crate) struct SpareVertices {
    outputs: Vec<f32>,
    post: Vec<PostVertex>,
}

impl Shaded {
    /// Gives the buffers back for the next draw.
    pub fn into_spare(self) -> SpareVertices {
        SpareVertices {
            outputs: self.outputs,
            post: self.post.unwrap_or_default(),
        }
    }

    /// The shaded vertex of element position `e`.
    #[inline]
    pub fn vertex_of(&self, elements: &Elements, e: usize) -> u32 {
        match &self.map {
            VertexMap::Dense { base } => elements.get(e) - base,
            VertexMap::Sparse { map, .. } => map[e],
        }
    }

    /// The post-transform vertices, indexed by shaded vertex, if computed.
    #[inline]
    pub fn post_vertices(&self) -> Option<&[PostVertex]> {
        self.post.as_deref()
    }

    /// Output slot `slot` of shaded vertex `v`.
    #[inline]
    pub fn get(&self, v: u32, slot: u32) -> f32 {
        let v = v as usize;
        self.outputs[(v / LANES) * self.stride + slot as usize * LANES + v % LANES]
    }
}

/// Checks the element list against the vertex data; returns the inclusive index range.
fn index_range(elements: &Elements, vertex_count: usize) -> Result<(u32, u32), DrawError> {
    if let Elements::Range { first, count } = *elements {
        let last = u64::from(first) + u64::from(count) - 1;
        if last >= vertex_count as u64 {
            return Err(DrawError::IndexOutOfRange {
                position: (vertex_count as u64).saturating_sub(u64::from(first)) as usize,
                index: last.min(u64::from(u32::MAX)) as u32,
                vertex_count,
            });
        }
        return Ok((first, last as u32));
    }
    let (mut lo, mut hi) = (u32::MAX, 0u32);
    for e in 0..elements.len() {
        let i = elements.get(e);
        lo = lo.min(i);
        hi = hi.max(i);
    }
    if hi as usize >= vertex_count {
        // Report the first offending element: that is the one a user wants to find.
        let position = (0..elements.len()).find(|&e| elements.get(e) as usize >= vertex_count);
        return Err(DrawError::IndexOutOfRange {
            position: position.unwrap_or(0),
            index: position.map_or(hi, |e| elements.get(e)),
            vertex_count,
        });
    }
    Ok((lo, hi))
}

/// Shades the draw's vertices (the caller validated slot counts and element count, and
/// that `elements` is not empty); with `setup`, also computes each vertex's
/// [`PostVertex`] in the same task, while its outputs are in cache.
pub(crate) fn shade(
    draw: &Draw,
    env: &KernelEnv,
    setup: Option<&Setup>,
    spare: &mut SpareVertices,
) -> Result<Shaded, DrawError> {
    let vk = draw.program.vertex();
    let n_in = vk.n_inputs as usize;
    // Without inputs any index is valid: the kernel reads nothing per vertex.
    let vertex_count = draw
        .vertices
        .len()
        .checked_div(n_in)
        .unwrap_or(u32::MAX as usize + 1);
    let elements = &draw.elements;
    let (lo, hi) = index_range(elements, vertex_count)?;
    let span = (hi - lo) as usize + 1;
    let map = if span <= 2 * elements.len() + 64 {
        VertexMap::Dense { base: lo }
    } else {
        let mut unique: Vec<u32> = (0..elements.len()).map(|e| elements.get(e)).collect();
        unique.par_sort_unstable();
        unique.dedup();
        let map = (0..elements.len())
            .into_par_iter()
            .map(|e| unique.binary_search(&elements.get(e)).unwrap_or(0) as u32)
            .collect();
        VertexMap::Sparse { map, unique }
    };
    let count = match &map {
        VertexMap::Dense { .. } => span,
        VertexMap::Sparse { unique, .. } => unique.len(),
    };
    let source = |i: usize| -> usize {
        match &map {
            VertexMap::Dense { base } => *base as usize + i,
            VertexMap::Sparse { unique, .. } => unique[i] as usize,
        }
    };

    let n_out = vk.n_outputs as usize;
    let stride = n_out * LANES;
    let groups = count.div_ceil(LANES);
    let position = draw.outputs.position as usize;
    // Each task initializes its own part of both arrays (in parallel, and just before the
    // kernel writes there), so neither is zeroed by one thread up front.
    let mut outputs = std::mem::take(&mut spare.outputs);
    outputs.clear();
    outputs.reserve(groups * stride);
    let mut post = std::mem::take(&mut spare.post);
    post.clear();
    post.reserve(if setup.is_some() { groups * LANES } else { 0 });
    let task = |task: usize, out: &mut [MaybeUninit<f32>], post: &mut [MaybeUninit<PostVertex>]| {
        let first_group = task * VERTEX_GROUPS_PER_TASK;
        let n_groups = out.len() / stride;
        // Gather the task's vertices into the kernel's SoA layout; padding lanes copy the
        // last real vertex so they compute finite values.
        let mut input = vec![0.0f32; n_groups * n_in * LANES];
        for g in 0..n_groups {
            for l in 0..LANES {
                let v = ((first_group + g) * LANES + l).min(count - 1);
                let src = &draw.vertices[source(v) * n_in..][..n_in];
                for (s, &x) in src.iter().enumerate() {
                    input[g * n_in * LANES + s * LANES + l] = x;
                }
            }
        }
        out.fill(MaybeUninit::new(0.0));
        // SAFETY: every element was just initialized.
        let out: &mut [f32] = unsafe { &mut *(out as *mut [MaybeUninit<f32>] as *mut [f32]) };
        let batch = VertexBatch {
            inputs: input.as_ptr(),
            outputs: out.as_mut_ptr(),
            count: n_groups as u32,
            in_stride: (n_in * LANES) as u32,
            out_stride: stride as u32,
            reserved: 0,
        };
        let mut tc = ThreadCtx {
            loop_budget: draw.loop_budget,
            status: 0,
            reserved: 0,
        };
        {
            let _ftz = FtzGuard::new();
            // SAFETY: `Program::new`'s contract: the kernel reads `n_inputs` slots of the
            // `n_groups` groups at `input` and writes `n_outputs` slots of as many groups in
            // `out`, both of which are that large; `env` and `tc` are live for the call.
            unsafe { (vk.func)(env, &mut tc, &batch) };
        }
        if let Some(setup) = setup {
            for (i, p) in post.iter_mut().enumerate() {
                let (g, l) = (i / LANES, i % LANES);
                let pos = std::array::from_fn(|j| out[g * stride + (position + j) * LANES + l]);
                p.write(setup.post_vertex(pos));
            }
        }
        tc.status
    };
    let task_floats = VERTEX_GROUPS_PER_TASK * stride;
    let out_parts = outputs.spare_capacity_mut()[..groups * stride].par_chunks_mut(task_floats);
    let status = if setup.is_some() {
        let post_parts = post.spare_capacity_mut()[..groups * LANES]
            .par_chunks_mut(VERTEX_GROUPS_PER_TASK * LANES);
        out_parts
            .zip(post_parts)
            .enumerate()
            .map(|(t, (out, post))| task(t, out, post))
            .reduce(|| 0, |a, b| a | b)
    } else {
        out_parts
            .enumerate()
            .map(|(t, out)| task(t, out, &mut []))
            .reduce(|| 0, |a, b| a | b)
    };
    // SAFETY: the tasks above initialized every element of both arrays: the chunks cover
    // `groups * stride` outputs and (with a setup) `groups * LANES` post vertices.
    unsafe {
        outputs.set_len(groups * stride);
        if setup.is_some() {
            post.set_len(groups * LANES);
        }
    }
    if status & STATUS_LOOP_LIMIT != 0 {
        return Err(DrawError::LoopLimit);
    }
    Ok(Shaded {
        outputs,
        stride,
        map,
        post: setup.map(|_| post),
        count,
    })
}
