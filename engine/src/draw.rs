//! The draw path: `glDrawArrays`, `glDrawElements`, `glDrawRangeElements` and the primitive of
//! `glEnd`, from GL's draw-time validation to the rasterizer.
//!
//! Per draw: [`Context::prepare_draw`] (executable selection and state packing), the
//! executable's kernels (compiled by the context's [`Jit`] at its first draw and kept in the
//! executable), the JIT's per-draw prologue over the packed uniform block, the sampler table
//! from the texture objects the program's samplers name, the vertex fetch, and one
//! `tessera_raster::Draw` with the fragment input map of the program's varying links and the
//! raster state of the context. Nothing here allocates per draw once the scratch buffers have
//! grown, except the sampler table and the clip-plane list (both a few entries).
//!
//! GL errors are recorded as GL says; a failure GL has no error for (a kernel that exceeds
//! the loop budget, a program the JIT cannot compile) is kept as a message
//! ([`Context::last_draw_failure`]) and returned by the `*_checked` calls.

use std::sync::Arc;

use tessera_glsl::program::Program;
use tessera_glsl::Stage;
use tessera_jit::sample::{
    BoundTexture, CompareFunc as SCompare, DepthMode as SDepth, Filter, SamplerState, SamplerTable,
    Wrap as SWrap,
};
use tessera_jit::{CompiledProgram, Jit, JitOptions, Knobs, Precision, RegAlloc};
use tessera_raster::abi::{FragmentKernelFn, KernelEnv, VertexKernelFn};
use tessera_raster::pipeline_state as rs;
use tessera_raster::{
    Draw, DrawStats, Elements, FragInput, FragmentKernel, Framebuffer, VertexKernel, VertexOutputs,
};

use crate::attribs::{ImmediatePrimitive, Pointer, PrimitiveMode};
use crate::color_ops::LogicOp;
use crate::context::Context;
use crate::cull::{CullReport, ElementSource, Outcome, Triangles};
use crate::error::GlError;
use crate::fbo::DrawTarget;
use crate::feedback::{FedPrimitive, FedSlots, RenderMode};
use crate::fetch::{VertexInputs, VertexRange};
use crate::fixed_state::raster::{
    BlendEquation, BlendFactor, CompareFunc, Face, FrontFace, PolygonMode, ShadeModel, StencilFace,
    StencilOp,
};
use crate::gl::{self, GLenum, GLint, GLsizei, GLuint};
use crate::math::transform_plane;
use crate::pack::{Executable, Kernels};
use crate::reference::{self, RefEnv};
use crate::texture::object::TextureObject;
use crate::texture::params::{DepthMode, MagFilter, MinFilter, Wrap};

/// Loop back-edges one kernel task may take by default (a task shades 512 vertices or one
/// 64x64 tile): a thousand iterations for every fragment of a tile, and bounded time for an
/// endless loop. [`Context::set_loop_budget`] changes it.
pub const DEFAULT_LOOP_BUDGET: i64 = 1 << 24;

/// Why a draw did not complete.
enum Failure {
    /// A GL error (recorded), with what caused it.
    Gl(GlError, String),
    /// Something GL has no error for.
    Other(String),
}

impl Failure {
    fn gl(e: GlError, why: impl Into<String>) -> Self {
        Failure::Gl(e, why.into())
    }

    fn message(&self) -> String {
        match self {
            Failure::Gl(e, why) => format!("{e}: {why}"),
            Failure::Other(m) => m.clone(),
        }
    }
}

/// Buffers a draw reuses, so that steady-state draws allocate nothing.
#[derive(Debug, Default)]
pub(crate) struct Scratch {
    inputs: VertexInputs,
    indices: Vec<u32>,
    unique: Vec<u32>,
    remap: Vec<u32>,
    derived: Vec<f32>,
    frag_inputs: Vec<FragInput>,
    edge_flags: Vec<bool>,
    pub(crate) cull: crate::cull::CullScratch,
}

/// Which vertices a draw reads.
enum Source<'a> {
    /// `glDrawArrays`.
    Arrays { first: u32, count: u32 },
    /// `glDrawElements`: the indices are in `Scratch::indices`, read from `source` when
    /// that is an element buffer, or, when `deferred`, still only there: culling reads
    /// only the clusters it keeps (the list of a static mesh is read once, into its BVH).
    Elements {
        source: Option<ElementSource>,
        deferred: bool,
    },
    /// `glEnd`.
    Immediate(&'a ImmediatePrimitive),
}

impl Context {
    /// `glDrawArrays`. Errors are recorded as GL says; [`Context::draw_arrays_checked`]
    /// also reports failures GL has no error for.
    pub fn draw_arrays(&mut self, mode: GLenum, first: GLint, count: GLsizei) {
        let _ = self.draw_arrays_checked(mode, first, count);
    }

    /// `glDrawArrays`, returning `Err` with a message when the draw raised a GL error (which
    /// is recorded as well) or failed for a reason GL has no error for: a kernel that
    /// exceeded the loop budget ("loop iteration limit exceeded"), a program the JIT could
    /// not compile.
    pub fn draw_arrays_checked(
        &mut self,
        mode: GLenum,
        first: GLint,
        count: GLsizei,
    ) -> Result<(), String> {
        if self.lists.compiling() && !self.compile_draw_arrays(mode, first, count) {
            return Ok(());
        }
        let r = self.validated_arrays(mode, first, count);
        self.finish_draw(r)
    }

    fn validated_arrays(
        &mut self,
        mode: GLenum,
        first: GLint,
        count: GLsizei,
    ) -> Result<(), Failure> {
        let mode = parse_mode(mode)?;
        if count < 0 || first < 0 {
            return Err(Failure::gl(
                GlError::InvalidValue,
                format!("glDrawArrays with first {first} and count {count}"),
            ));
        }
        self.run(
            mode,
            Source::Arrays {
                first: first as u32,
                count: count as u32,
            },
        )
    }

    /// `glDrawElements` with `GL_UNSIGNED_BYTE`, `_SHORT` or `_INT` indices, read from the
    /// element array buffer at offset `Pointer::Offset` when one is bound, else from client
    /// memory. Errors are recorded as GL says.
    pub fn draw_elements(&mut self, mode: GLenum, count: GLsizei, ty: GLenum, indices: &Pointer) {
        let _ = self.draw_elements_checked(mode, count, ty, indices);
    }

    /// [`Context::draw_elements`], returning failures as [`Context::draw_arrays_checked`]
    /// does.
    pub fn draw_elements_checked(
        &mut self,
        mode: GLenum,
        count: GLsizei,
        ty: GLenum,
        indices: &Pointer,
    ) -> Result<(), String> {
        if self.lists.compiling() && !self.compile_draw_elements(mode, None, count, ty, indices) {
            return Ok(());
        }
        let r = self.validated_elements(mode, None, count, ty, indices);
        self.finish_draw(r)
    }

    /// `glDrawRangeElements`: as [`Context::draw_elements`], with `end < start`
    /// `GL_INVALID_VALUE`. Indices outside `start..=end` are drawn (GL leaves them
    /// undefined).
    pub fn draw_range_elements(
        &mut self,
        mode: GLenum,
        start: GLuint,
        end: GLuint,
        count: GLsizei,
        ty: GLenum,
        indices: &Pointer,
    ) {
        let range = Some((start, end));
        if self.lists.compiling() && !self.compile_draw_elements(mode, range, count, ty, indices) {
            return;
        }
        let r = self.validated_elements(mode, range, count, ty, indices);
        let _ = self.finish_draw(r);
    }

    fn validated_elements(
        &mut self,
        mode: GLenum,
        range: Option<(GLuint, GLuint)>,
        count: GLsizei,
        ty: GLenum,
        indices: &Pointer,
    ) -> Result<(), Failure> {
        let mode = parse_mode(mode)?;
        if count < 0 {
            return Err(Failure::gl(
                GlError::InvalidValue,
                format!("glDrawElements with count {count}"),
            ));
        }
        if let Some((start, end)) = range {
            if end < start {
                return Err(Failure::gl(
                    GlError::InvalidValue,
                    format!("glDrawRangeElements with end {end} < start {start}"),
                ));
            }
        }
        if !matches!(
            ty,
            gl::UNSIGNED_BYTE | gl::UNSIGNED_SHORT | gl::UNSIGNED_INT
        ) {
            return Err(Failure::gl(
                GlError::InvalidEnum,
                format!("index type {ty:#x} is not GL_UNSIGNED_BYTE, _SHORT or _INT"),
            ));
        }
        if self.immediate.is_some() {
            return Err(inside_begin_end());
        }
        let mut list = std::mem::take(&mut self.output.scratch.indices);
        let source = match indices {
            Pointer::Offset(offset) if self.buffers.element != 0 => Some(ElementSource {
                buffer: self.buffers.element,
                offset: *offset,
                ty,
                count: count.max(0) as usize,
            }),
            _ => None,
        };
        // A large triangle list in an element buffer, which culling may take: checked but
        // not read (see `Source::Elements`).
        let deferred = source.is_some()
            && self.output.cull
            && mode == PrimitiveMode::Triangles
            && self.raster.polygon_mode == [PolygonMode::Fill; 2]
            && count as usize >= 3 * crate::cull::MIN_TRIANGLES;
        let read = if deferred {
            list.clear();
            self.index_bytes(count, ty, indices).map(|_| ())
        } else {
            self.read_indices(count, ty, indices, &mut list)
        };
        self.output.scratch.indices = list;
        read.map_err(|e| {
            Failure::gl(
                e,
                "the indices lie outside their buffer, or the pointer kind does not match the \
                 GL_ELEMENT_ARRAY_BUFFER binding",
            )
        })?;
        self.run(mode, Source::Elements { source, deferred })
    }

    /// `glEnd`'s draw.
    pub(crate) fn draw_immediate(&mut self, prim: &ImmediatePrimitive) {
        let r = self.run(prim.mode, Source::Immediate(prim));
        let _ = self.finish_draw(r);
    }

    /// Records the outcome of a draw.
    fn finish_draw(&mut self, r: Result<(), Failure>) -> Result<(), String> {
        match r {
            Ok(()) => {
                self.output.last_failure = None;
                Ok(())
            }
            Err(f) => {
                if let Failure::Gl(e, _) = f {
                    self.record(e);
                }
                let m = f.message();
                self.output.last_failure = Some(m.clone());
                Err(m)
            }
        }
    }

    /// Why the last draw call (including `glEnd`) failed, if it did: the GL error it raised
    /// and its cause, or a failure GL has no error for, such as
    /// "loop iteration limit exceeded".
    pub fn last_draw_failure(&self) -> Option<&str> {
        self.output.last_failure.as_deref()
    }

    /// Loop back-edges each kernel task of a draw may take before the draw fails with
    /// "loop iteration limit exceeded" (default [`DEFAULT_LOOP_BUDGET`]; a task shades up
    /// to 512 vertices or one 64x64 tile). Values below 1 are taken as 1.
    pub fn set_loop_budget(&mut self, budget: i64) {
        self.output.loop_budget = budget.max(1);
    }

    /// The common path of every draw after its argument checks.
    fn run(&mut self, mode: PrimitiveMode, source: Source) -> Result<(), Failure> {
        if self.immediate.is_some() {
            return Err(inside_begin_end());
        }
        self.output.scratch.cull.report = CullReport {
            skipped: Some("the draw did not reach the vertex fetch".into()),
            ..CullReport::default()
        };
        let cur = self.objects.current;
        if cur != 0
            && self
                .objects
                .programs
                .get(&cur)
                .is_none_or(|p| p.linked.is_none())
        {
            return Err(Failure::gl(
                GlError::InvalidOperation,
                format!("the current program {cur} is not successfully linked"),
            ));
        }
        self.prepare_draw().map_err(|e| {
            Failure::gl(
                e,
                "two samplers of different types use one texture unit, or the generated \
                 fixed-function stage failed to build",
            )
        })?;
        self.check_draw_framebuffer()
            .map_err(|e| Failure::gl(e, "the draw framebuffer is incomplete"))?;
        let empty = match source {
            Source::Arrays { count, .. } => count == 0 || !self.arrays_emit_vertices(),
            Source::Elements {
                deferred: true,
                source,
            } => source.is_none_or(|s| s.count == 0) || !self.arrays_emit_vertices(),
            Source::Elements { .. } => {
                self.output.scratch.indices.is_empty() || !self.arrays_emit_vertices()
            }
            Source::Immediate(p) => p.vertex_count() == 0,
        };
        if empty || !self.has_draw_target() {
            return Ok(());
        }
        let compiled = self.compile_current()?;
        let target = self
            .take_draw_target()
            .map_err(|e| Failure::gl(e, "the draw framebuffer is incomplete"))?;
        let Some(mut target) = target else {
            return Ok(());
        };
        let mut scratch = std::mem::take(&mut self.output.scratch);
        let mut fed = (self.render.mode != RenderMode::Render).then(Vec::new);
        let r = self.rasterize(
            mode,
            source,
            &compiled,
            &mut scratch,
            &mut target,
            fed.as_mut(),
        );
        self.put_draw_target(target);
        self.output.scratch = scratch;
        let stats = r?;
        if let Some(fed) = fed {
            fed.iter().for_each(|p| self.render.take(p));
            return Ok(());
        }
        self.queries.count(stats.fragments);
        if let Some(exe) = self.current_executable_mut() {
            if exe.compiled.as_ref().is_some_and(|k| k.quick) {
                exe.quick_work += stats.fragment_calls + stats.vertices_shaded.div_ceil(8);
            }
        }
        Ok(())
    }

    /// The kernels of the current executable, compiling them on first use: with the JIT's
    /// single-pass twin ([`Jit::single_pass`]) first when the context's JIT uses the
    /// backtracking allocator, and again with the context's JIT once the program has done
    /// [`crate::pack::TIER_UP_WORK`] blocks of work (both kernels compute the same values;
    /// only their speed differs).
    /// [`Self::compile_current`] for the pixel path, with failures as messages.
    pub(crate) fn compiled_current(&mut self) -> Result<Arc<CompiledProgram>, String> {
        self.compile_current().map_err(|f| f.message())
    }

    /// The context's JIT, started with default options on first use.
    fn context_jit(&mut self) -> Result<Arc<Jit>, Failure> {
        match &self.output.jit {
            Some(j) => Ok(j.clone()),
            None => {
                let j = Jit::new(JitOptions::default())
                    .map(Arc::new)
                    .map_err(|e| Failure::Other(format!("the JIT cannot start: {e}")))?;
                self.output.jit = Some(j.clone());
                Ok(j)
            }
        }
    }

    /// The approximations draws of program `name` (0: fixed function) make: the context's
    /// override, else their tier's.
    pub(crate) fn draw_knobs(&self, name: GLuint) -> Knobs {
        self.output.knobs.unwrap_or_else(|| {
            let tier = match name {
                0 => None,
                n => self.objects.programs.get(&n).and_then(|p| p.precision),
            };
            Knobs::of(tier.unwrap_or(self.output.precision))
        })
    }

    /// The math tier draws of program `name` compile with.
    fn draw_precision(&self, name: GLuint) -> Precision {
        self.draw_knobs(name).math()
    }

    /// [`ContextOptions::compile_ahead`](crate::ContextOptions::compile_ahead) for program
    /// `name`, just linked into `program`: compiles on a background thread what its first
    /// draw would (the single-pass twin's kernels, at the draw's tier), into the JIT's cache.
    /// Nothing to do for the reference interpreter; a failed compile is found again, and
    /// reported, by that draw, as is a JIT that cannot start.
    pub(crate) fn compile_ahead(&mut self, name: GLuint, program: &Arc<Program>) {
        if !self.output.compile_ahead || self.output.reference {
            return;
        }
        let Ok(jit) = self.context_jit() else {
            return;
        };
        let precision = self.draw_precision(name);
        let program = program.clone();
        ahead::submit(Box::new(move || {
            let _ = first_compiler(&jit).compile_with(&program, precision);
        }));
    }

    fn compile_current(&mut self) -> Result<Arc<CompiledProgram>, Failure> {
        let jit = self.context_jit()?;
        let precision = self.draw_precision(self.objects.current);
        let exe = self
            .current_executable_mut()
            .ok_or_else(|| Failure::Other("no executable after draw preparation".into()))?;
        if exe
            .compiled
            .as_ref()
            .is_some_and(|k| k.precision != precision)
        {
            let current = exe.compiled.take().map(|k| (k, exe.quick_work));
            (exe.compiled, exe.quick_work) = match std::mem::replace(&mut exe.other_tier, current) {
                Some((k, work)) => (Some(k), work),
                None => (None, 0),
            };
        }
        let first = exe
            .compiled
            .as_ref()
            .is_none_or(|k| k.precision != precision);
        let tier_up = exe.compiled.as_ref().is_some_and(|k| {
            k.quick && k.result.is_ok() && exe.quick_work >= crate::pack::TIER_UP_WORK
        });
        if first || tier_up {
            let compiler = if first { first_compiler(&jit) } else { &jit };
            let quick = !std::ptr::eq(compiler, &*jit);
            let result = compiler
                .compile_with(&exe.program, precision)
                .map_err(|e| e.to_string());
            match (result, exe.compiled.as_mut()) {
                // A full compile that fails after the quick one worked keeps the quick
                // kernels (and stops trying): slower is better than a draw that fails.
                (Err(_), Some(k)) if tier_up => k.quick = false,
                (result, _) => {
                    exe.compiled = Some(Kernels {
                        precision,
                        quick,
                        result,
                    })
                }
            }
            exe.quick_work = 0;
        }
        match exe.compiled.as_ref().map(|k| &k.result) {
            Some(Ok(c)) => Ok(c.clone()),
            Some(Err(m)) => Err(Failure::Other(format!("kernel build failed: {m}"))),
            None => Err(Failure::Other("no kernels after compiling".into())),
        }
    }

    fn rasterize(
        &self,
        mode: PrimitiveMode,
        source: Source,
        compiled: &CompiledProgram,
        scratch: &mut Scratch,
        target: &mut DrawTarget,
        fed: Option<&mut Vec<FedPrimitive>>,
    ) -> Result<DrawStats, Failure> {
        let exe = self
            .current_executable()
            .ok_or_else(|| Failure::Other("no executable after draw preparation".into()))?;
        let program: &Program = &exe.program;
        compiled
            .prepare(exe.uniform_block(), &mut scratch.derived)
            .map_err(|e| Failure::Other(format!("uniform prologue: {e}")))?;
        let bound = self.bound_samplers(exe);
        let knobs = self.draw_knobs(self.objects.current);
        let coarse = knobs.coarse_shading
            && coarse_pays(
                compiled.stats().fragment_insts,
                !program.fragment.samplers.is_empty(),
            )
            && coarse_allowed(exe, &bound);
        let mut bound = bound.into_iter();
        let samplers = SamplerTable::new(compiled.samplers(), |_| bound.next().flatten())
            .with_fixed_filter(knobs.fixed_filter);

        let fetch_error = |e: GlError| {
            Failure::gl(
                e,
                "an enabled array is unset, or too short for the vertices drawn",
            )
        };
        // Before the indices are renumbered for the fetch: the flags are per original index.
        let edge_flags = self
            .edge_flags(mode, &source, &scratch.indices, &mut scratch.edge_flags)
            .map_err(fetch_error)?;
        let state = self.raster_for_draw(program, &target.fb);
        // A multisample framebuffer is drawn once per sample, each pass with its pixel
        // centres on that sample's position (`crate::fbo`). With GL_MULTISAMPLE on, the
        // samples antialias: GL_LINE_SMOOTH and GL_POINT_SMOOTH are ignored (GL 2.1
        // sections 3.3.3 and 3.4.4).
        let sample_states: Vec<rs::RasterState> = if !target.multisample() {
            Vec::new()
        } else {
            let on = self.raster.multisample;
            target
                .offsets
                .iter()
                .enumerate()
                .map(|(sample, &window_offset)| rs::RasterState {
                    window_offset,
                    point: rs::PointState {
                        smooth: state.point.smooth && !on,
                        ..state.point
                    },
                    line: rs::LineState {
                        smooth: state.line.smooth && !on,
                        ..state.line
                    },
                    alpha_to_coverage: target.alpha_to_coverage.then(|| {
                        // Sample s is covered from alpha (s + 1/2) / n on: k of n samples
                        // for alpha k / n.
                        (sample as f32 + 0.5) / target.offsets.len() as f32
                    }),
                    alpha_to_one: target.alpha_to_one,
                    ..state.clone()
                })
                .collect()
        };
        let tris = match source {
            Source::Arrays { first, count } => Some(Triangles::Arrays { first, count }),
            Source::Elements { source, deferred } => Some(Triangles::Elements { source, deferred }),
            Source::Immediate(_) => None,
        };
        let mut source = source;
        let mut compacted = false;
        if let Some(tris) = tris {
            let outcome = self
                .cull_draw(
                    mode == PrimitiveMode::Triangles,
                    fed.is_some(),
                    tris,
                    program,
                    crate::cull::affinity(&exe.affinity, program),
                    exe.uniform_block(),
                    &state,
                    &mut scratch.indices,
                    &mut scratch.cull,
                )
                .map_err(|e| Failure::gl(e, "the indices lie outside their buffer"))?;
            match outcome {
                Outcome::Unchanged => {}
                Outcome::Compacted => {
                    source = Source::Elements {
                        source: None,
                        deferred: false,
                    };
                    compacted = true;
                }
                Outcome::Empty => return Ok(DrawStats::default()),
            }
        } else {
            scratch.cull.report = CullReport {
                skipped: Some("immediate mode".into()),
                ..CullReport::default()
            };
        }
        let elements = match source {
            Source::Arrays { first, count } => {
                self.fetch_vertices(
                    program,
                    VertexRange::Range { first, count },
                    &mut scratch.inputs,
                )
                .map_err(fetch_error)?;
                Elements::Range { first: 0, count }
            }
            Source::Immediate(prim) => {
                self.fetch_immediate(program, prim, &mut scratch.inputs)
                    .map_err(fetch_error)?;
                Elements::Range {
                    first: 0,
                    count: prim.vertex_count() as u32,
                }
            }
            Source::Elements { .. } => {
                let ix = &mut scratch.indices;
                let (lo, hi) = ix
                    .iter()
                    .fold((u32::MAX, 0), |(lo, hi), &i| (lo.min(i), hi.max(i)));
                let span = (hi - lo) as usize + 1;
                // Fetch each referenced vertex once: the index range when it is dense, else
                // the sorted distinct indices, and renumber the elements to match. A list
                // culling compacted is never taken as dense: its gaps are the culled
                // clusters' vertices, which would be shaded for nothing.
                if span <= 2 * ix.len() + 64 && !compacted {
                    self.fetch_vertices(
                        program,
                        VertexRange::Range {
                            first: lo,
                            count: span as u32,
                        },
                        &mut scratch.inputs,
                    )
                    .map_err(fetch_error)?;
                    ix.iter_mut().for_each(|i| *i -= lo);
                } else if span <= 16 * ix.len() + 4096 {
                    // Sparse within a bounded span (what culling's compaction leaves): the
                    // same distinct indices in the same order as sorting them, through a
                    // table over the span instead of a sort and a search per element.
                    let map = &mut scratch.remap;
                    map.clear();
                    map.resize(span, u32::MAX);
                    for &i in ix.iter() {
                        map[(i - lo) as usize] = 0;
                    }
                    let u = &mut scratch.unique;
                    u.clear();
                    for (k, m) in map.iter_mut().enumerate() {
                        if *m == 0 {
                            *m = u.len() as u32;
                            u.push(lo + k as u32);
                        }
                    }
                    self.fetch_vertices(program, VertexRange::Indices(u), &mut scratch.inputs)
                        .map_err(fetch_error)?;
                    for i in ix.iter_mut() {
                        *i = map[(*i - lo) as usize];
                    }
                } else {
                    let u = &mut scratch.unique;
                    u.clear();
                    u.extend_from_slice(ix);
                    u.sort_unstable();
                    u.dedup();
                    self.fetch_vertices(program, VertexRange::Indices(u), &mut scratch.inputs)
                        .map_err(fetch_error)?;
                    for i in ix.iter_mut() {
                        *i = u.binary_search(i).unwrap_or(0) as u32;
                    }
                }
                Elements::U32(&scratch.indices)
            }
        };

        if program.varyings.len() != program.fragment.inputs.len() {
            return Err(Failure::Other(format!(
                "the link maps {} varyings but the fragment stage reads {} inputs",
                program.varyings.len(),
                program.fragment.inputs.len()
            )));
        }
        scratch.frag_inputs.clear();
        let fixed_units = &self.textures.fixed;
        let (clamp_vertex, _) = self.draw_clamps();
        scratch.frag_inputs.extend(program.varyings.iter().map(|v| {
            FragInput {
                front: v.front,
                back: v.back,
                color: v.is_color,
                clamp: v.is_color && clamp_vertex,
                sprite_coord: program
                    .fragment
                    .inputs
                    .get(v.frag_slot as usize)
                    .and_then(|i| tex_coord_component(&i.name))
                    .filter(|&(unit, _)| fixed_units.get(unit).is_some_and(|u| u.coord_replace))
                    .map(|(_, c)| c),
            }
        }));

        let reference = self.output.reference.then(|| RefEnv {
            program,
            words: exe.uniform_block().iter().map(|f| f.to_bits()).collect(),
            samplers: &samplers,
        });
        let (vertex_fn, fragment_fn): (VertexKernelFn, FragmentKernelFn) = match &reference {
            Some(_) => (reference::vertex, reference::fragment),
            None => (compiled.vertex, compiled.fragment),
        };
        let env = KernelEnv {
            uniforms: exe.uniform_block().as_ptr(),
            // The reference kernels find their interpreter state where the JIT's kernels
            // find their prologue values.
            derived: match &reference {
                Some(r) => (r as *const RefEnv).cast(),
                None => scratch.derived.as_ptr(),
            },
            samplers: samplers.as_ptr(),
        };
        let vertex = VertexKernel {
            func: vertex_fn,
            n_inputs: program.vertex.inputs.len() as u32,
            n_outputs: program.vertex.outputs.len() as u32,
        };
        let fragment = FragmentKernel {
            func: fragment_fn,
            n_inputs: program.fragment.inputs.len() as u32,
            color_outputs: program.color_outputs,
            writes_depth: program.frag_depth_slot.is_some(),
            discards: program.discards,
            broadcast: program.broadcast_color,
            coarse,
        };
        // SAFETY: the kernels were compiled by the JIT from `program`, whose vertex module
        // has exactly these input and output slot counts and whose fragment module reads
        // `fragment.inputs.len()` planes (the ABI of docs/kernel-abi.md); `env` points at
        // the packed block of `program.block_words` words, the prologue's output and the
        // sampler table, all of which outlive the draw below.
        let kernels = unsafe { tessera_raster::Program::new(vertex, fragment, env) };
        let mut draw = Draw {
            program: &kernels,
            vertices: scratch.inputs.data.as_slice(),
            elements,
            mode: raster_mode(mode),
            edge_flags: edge_flags.then_some(scratch.edge_flags.as_slice()),
            outputs: VertexOutputs {
                position: program.position_slot,
                point_size: program.point_size_slot,
                clip_vertex: program.clip_vertex_slot,
            },
            inputs: &scratch.frag_inputs,
            state: &state,
            loop_budget: self.output.loop_budget,
        };
        if let Some(fed) = fed {
            // Selection and feedback: the primitives setup would get, not rasterized.
            let slots = FedSlots::of(program, state.two_side, clamp_vertex);
            tessera_raster::feedback::feedback(&draw, &mut |p| fed.push(slots.primitive(p)))
                .map_err(|e| Failure::Other(e.to_string()))?;
            return Ok(DrawStats::default());
        }
        let run = |fb: &mut Framebuffer, draw: &Draw| {
            match &self.output.renderer {
                Some(r) => r.draw(fb, draw),
                None => tessera_raster::draw(fb, draw, None),
            }
            .map_err(|e| Failure::Other(e.to_string()))
        };
        if !target.multisample() {
            return run(&mut target.fb, &draw);
        }
        let coverage = target.coverage;
        let mut stats = DrawStats::default();
        for (sample, fb) in target.planes_mut().enumerate() {
            if coverage & (1 << sample) == 0 {
                continue;
            }
            let Some(st) = sample_states.get(sample) else {
                break;
            };
            draw.state = st;
            stats.add(&run(fb, &draw)?);
        }
        Ok(stats)
    }

    /// The texture and sampler state of every sampler of `exe`, in sampler-table order
    /// (vertex stage first); `None` for an incomplete texture, which samples as (0, 0, 0, 1).
    pub(crate) fn bound_samplers(&self, exe: &Executable) -> Vec<Option<BoundTexture>> {
        let p = &exe.program;
        let mut out = Vec::with_capacity(p.vertex.samplers.len() + p.fragment.samplers.len());
        for (stage, module) in [(Stage::Vertex, &p.vertex), (Stage::Fragment, &p.fragment)] {
            for i in 0..module.samplers.len() {
                out.push(
                    self.sampler_binding(exe, stage, i as u32)
                        .and_then(|(unit, t)| self.bind(t, unit)),
                );
            }
        }
        out
    }

    /// `texture` as the sampler sees it on texture unit `unit`.
    fn bind(&self, texture: &TextureObject, unit: usize) -> Option<BoundTexture> {
        let sampled = texture.sampled()?;
        let p = &texture.params;
        let unit_bias = self.textures.fixed.get(unit).map_or(0.0, |u| u.lod_bias);
        let (base, last) = sampled.levels;
        let state = SamplerState {
            wrap: p.wrap.map(sampler_wrap),
            min_filter: match p.min_filter {
                MinFilter::Nearest => Filter::Nearest,
                MinFilter::Linear => Filter::Linear,
                MinFilter::NearestMipmapNearest => Filter::NearestMipmapNearest,
                MinFilter::LinearMipmapNearest => Filter::LinearMipmapNearest,
                MinFilter::NearestMipmapLinear => Filter::NearestMipmapLinear,
                MinFilter::LinearMipmapLinear => Filter::LinearMipmapLinear,
            },
            mag_filter: match p.mag_filter {
                MagFilter::Nearest => Filter::Nearest,
                MagFilter::Linear => Filter::Linear,
            },
            border: p.border_color,
            lod_bias: p.lod_bias + unit_bias,
            min_lod: p.min_lod,
            max_lod: p.max_lod,
            // The sampler's level 0 is the base level (`TextureObject::sampled`), and GL's
            // LOD range is relative to the base level, so this shift changes nothing.
            base_level: 0,
            max_level: (last - base) as u32,
            compare: p.compare.then(|| sampler_compare(p.compare_func)),
            depth_mode: match p.depth_mode {
                DepthMode::Luminance => SDepth::Luminance,
                DepthMode::Intensity => SDepth::Intensity,
                DepthMode::Alpha => SDepth::Alpha,
            },
        };
        let b = BoundTexture::new(sampled.texture, state);
        b.is_complete().then_some(b)
    }

    /// Fills `out` with the edge flag of each element of a draw whose polygons GL draws by
    /// their edge flags (separate triangles, quads and polygons, some face not filled);
    /// returns whether it did. The flags come from the immediate-mode vertices, the enabled
    /// `GL_EDGE_FLAG_ARRAY` (a byte per vertex, nonzero = boundary), or the current flag.
    fn edge_flags(
        &self,
        mode: PrimitiveMode,
        source: &Source,
        indices: &[u32],
        out: &mut Vec<bool>,
    ) -> Result<bool, GlError> {
        let flagged = matches!(
            mode,
            PrimitiveMode::Triangles | PrimitiveMode::Quads | PrimitiveMode::Polygon
        );
        if !flagged || self.raster.polygon_mode == [PolygonMode::Fill; 2] {
            return Ok(false);
        }
        out.clear();
        if let Source::Immediate(p) = source {
            out.extend_from_slice(&p.edge_flags);
            return Ok(true);
        }
        let spec = &self.arrays.edge_flag;
        let n = match source {
            Source::Arrays { count, .. } => *count as usize,
            _ => indices.len(),
        };
        if !spec.enabled {
            out.resize(n, self.current.edge_flag);
            return Ok(!self.current.edge_flag);
        }
        let (bytes, offset) = self.array_bytes(spec)?;
        let stride = spec.effective_stride();
        let index = |e: usize| match source {
            Source::Arrays { first, .. } => *first as usize + e,
            _ => indices[e] as usize,
        };
        for e in 0..n {
            let at = (index(e) as u128 * stride as u128 + offset as u128).min(usize::MAX as u128);
            match bytes.get(at as usize) {
                Some(&b) => out.push(b != 0),
                None => return Err(GlError::InvalidOperation),
            }
        }
        Ok(true)
    }

    /// The rasterizer's state for a draw of `program` into `fb`.
    pub(crate) fn raster_for_draw(&self, program: &Program, fb: &Framebuffer) -> rs::RasterState {
        let r = &self.raster;
        let config = self.draw_config();
        let rect = |v: [i32; 4]| rs::Rect::new(v[0], v[1], v[2], v[3]);
        // Without gl_ClipVertex the planes apply to the clip-space position: carried there by
        // the inverse projection (p_eye = P^-1 p_clip, so plane_clip = plane_eye P^-1), as
        // Mesa does for vertex programs.
        let inverse_projection = (program.clip_vertex_slot.is_none()
            && config.clip_planes.iter().any(Option::is_some))
        .then(|| *self.transform.projection.top().clone().inverse());
        let clip_planes = config
            .clip_planes
            .iter()
            .flatten()
            .map(|&p| match &inverse_projection {
                Some(inv) => transform_plane(p, inv),
                None => p,
            })
            .collect();
        rs::RasterState {
            viewport: rect(r.viewport),
            // Set per sample for a multisample framebuffer (`Context::rasterize`), as are
            // the alpha-to-coverage and alpha-to-one operations.
            window_offset: [0.0; 2],
            alpha_to_coverage: None,
            alpha_to_one: false,
            depth_range: rs::DepthRange {
                near: r.depth_range[0],
                far: r.depth_range[1],
            },
            cull: r.cull.then_some(match r.cull_face {
                Face::Front => rs::CullFace::Front,
                Face::Back => rs::CullFace::Back,
                Face::FrontAndBack => rs::CullFace::FrontAndBack,
            }),
            front_face: match r.front_face {
                FrontFace::Ccw => rs::FrontFace::Ccw,
                FrontFace::Cw => rs::FrontFace::Cw,
            },
            shade_model: match r.shade_model {
                ShadeModel::Smooth => rs::ShadeModel::Smooth,
                ShadeModel::Flat => rs::ShadeModel::Flat,
            },
            two_side: config.back_colors,
            clip_planes,
            point: rs::PointState {
                smooth: r.point.smooth,
                // GL 2.1 section 3.3: the derived size is clamped to [POINT_SIZE_MIN,
                // POINT_SIZE_MAX] (a generated stage with attenuation clamps its gl_PointSize
                // itself; a shader's size is not clamped by them).
                size: r.point.size.max(r.point.size_min).min(r.point.size_max),
                program_size: config.shader_point_size,
                sprite: r.point.sprite,
                origin: if r.point.sprite_origin_lower_left {
                    rs::PointOrigin::LowerLeft
                } else {
                    rs::PointOrigin::UpperLeft
                },
            },
            line: rs::LineState {
                width: r.line_width,
                smooth: r.line_smooth,
                stipple: r.line_stipple.then_some(rs::LineStipple {
                    factor: r.line_stipple_repeat as u32,
                    pattern: r.line_stipple_pattern,
                }),
            },
            polygon_mode: r.polygon_mode.map(|m| match m {
                PolygonMode::Point => rs::PolygonMode::Point,
                PolygonMode::Line => rs::PolygonMode::Line,
                PolygonMode::Fill => rs::PolygonMode::Fill,
            }),
            polygon_offset: rs::PolygonOffset {
                factor: r.offset_factor,
                units: r.offset_units,
                point: r.offset_enable[0],
                line: r.offset_enable[1],
                fill: r.offset_enable[2],
            },
            polygon_stipple: r.polygon_stipple.then_some(r.polygon_stipple_pattern),
            scissor: r.scissor_test.then(|| rect(r.scissor)),
            alpha_test: r.alpha_test.then_some(rs::AlphaTest {
                func: compare(r.alpha_func),
                reference: r.alpha_ref,
            }),
            // GL: without a stencil (depth) buffer the test always passes and nothing is
            // written, which is the test disabled.
            stencil: (r.stencil_test && fb.has_stencil()).then(|| rs::StencilState {
                front: stencil_face(&r.stencil[0]),
                back: stencil_face(&r.stencil[1]),
            }),
            depth: (r.depth_test && fb.depth_format().is_some()).then_some(rs::DepthState {
                func: compare(r.depth_func),
                write: r.depth_mask,
            }),
            blend: r.blend.then_some(rs::BlendState {
                src_rgb: blend_factor(r.blend_src[0]),
                dst_rgb: blend_factor(r.blend_dst[0]),
                src_alpha: blend_factor(r.blend_src[1]),
                dst_alpha: blend_factor(r.blend_dst[1]),
                eq_rgb: blend_equation(r.blend_equation[0]),
                eq_alpha: blend_equation(r.blend_equation[1]),
                color: r.blend_color,
            }),
            logic_op: self
                .color_ops
                .logic_op
                .then_some(logic_op(self.color_ops.logic_op_mode)),
            // Colour buffers without alpha keep alpha 1 (`crate::fbo`).
            color_mask: [
                r.color_mask[0],
                r.color_mask[1],
                r.color_mask[2],
                r.color_mask[3] && self.fbo.alpha_writes,
            ],
            draw_buffers: self.fbo.draw_mask,
            clamp_fragment_color: self.draw_clamps().1,
            integer_color: self.draw_knobs(self.objects.current).integer_color,
        }
    }
}

/// `(unit, component)` of a fragment input slot named `gl_TexCoord[unit].c`.
/// The background compiles of [`Context::compile_ahead`]: a queue served by a few threads
/// of the process, started at the first link, so that an application linking hundreds of
/// programs at start-up queues them instead of starting hundreds of threads.
mod ahead {
    use std::sync::mpsc::{channel, Receiver, Sender};
    use std::sync::{Arc, Mutex, OnceLock};

    /// A compile to run.
    pub type Job = Box<dyn FnOnce() + Send>;

    /// Threads serving the queue (at most; fewer on fewer cores).
    const WORKERS: usize = 2;

    /// Queues `job`. Without a worker (no thread could start) it is dropped: the draw then
    /// compiles, as without compiling ahead.
    pub fn submit(job: Job) {
        static QUEUE: OnceLock<Option<Mutex<Sender<Job>>>> = OnceLock::new();
        let queue = QUEUE.get_or_init(|| {
            let (tx, rx) = channel::<Job>();
            let rx = Arc::new(Mutex::new(rx));
            let n = std::thread::available_parallelism().map_or(1, |n| n.get().min(WORKERS));
            let started = (0..n)
                .filter(|_| {
                    let rx = rx.clone();
                    std::thread::Builder::new()
                        .name("tessera-compile".into())
                        .spawn(move || serve(&rx))
                        .is_ok()
                })
                .count();
            (started > 0).then(|| Mutex::new(tx))
        });
        if let Some(tx) = queue {
            // Sending fails only when every worker is gone; the draw compiles then.
            let _ = tx.lock().map(|tx| tx.send(job));
        }
    }

    fn serve(rx: &Mutex<Receiver<Job>>) {
        loop {
            // The lock is held only to take a job, not while it runs.
            let job = match rx.lock() {
                Ok(rx) => rx.recv(),
                Err(_) => return,
            };
            match job {
                Ok(job) => job(),
                Err(_) => return,
            }
        }
    }
}

/// The JIT a program's first kernels come from: the single-pass twin of a backtracking
/// JIT ([`Jit::single_pass`]), tiered up later; without a twin, the JIT itself, which compiles
/// every program once, fully.
fn first_compiler(jit: &Jit) -> &Jit {
    match jit.options().regalloc {
        RegAlloc::Backtracking => jit.single_pass().unwrap_or(jit),
        RegAlloc::SinglePass => jit,
    }
}

/// CLIF instructions (of the 8-lane fragment kernel) below which a program without texture
/// lookups is not shaded coarsely: such a kernel costs about what the coarse path's bookkeeping
/// does (a region's masks and depth tests, the colour broadcast), so coarse shading would buy
/// its error for nothing. On the tutorial scenes at 1920x1080 (docs/raster.md), programs of
/// 4-39 instructions per fragment ran 0.96-1.03x as fast with it and those of 61 and more
/// 1.2-1.75x; textured ones (13-37 instructions plus their lookups) 1.3-1.5x.
pub const COARSE_MIN_FRAGMENT_INSTS: usize = 48 * 8;

/// Whether coarse shading (`Knobs::coarse_shading`) pays for a fragment kernel of
/// `fragment_insts` CLIF instructions that does or does not sample textures
/// ([`COARSE_MIN_FRAGMENT_INSTS`]). Tools that report on a program (`tessera check --report`)
/// call this too, so their answer is the engine's.
pub fn coarse_pays(fragment_insts: usize, samples_textures: bool) -> bool {
    samples_textures || fragment_insts >= COARSE_MIN_FRAGMENT_INSTS
}

/// Whether a draw of `exe` with the textures `bound` (in sampler-table order, from
/// [`Context::bound_samplers`]) may be shaded at a coarse rate: the fragment stage is
/// eligible (`tessera_glsl::coarse`, decided once per executable) and every sampler its
/// implicit-LOD lookups read has a texture whose lookups the LOD cannot change
/// ([`BoundTexture::lod_independent`]; an incomplete texture samples a constant). The
/// texture half is checked here, at each draw, because the bound texture and its filters are
/// draw-time state that the same program meets with different values.
fn coarse_allowed(exe: &Executable, bound: &[Option<BoundTexture>]) -> bool {
    let p = &exe.program;
    let Ok(eligible) = exe
        .coarse
        .get_or_init(|| tessera_glsl::coarse::coarse_shading(p))
    else {
        return false;
    };
    let first = p.vertex.samplers.len();
    eligible.lod_samplers.iter().all(|&s| {
        bound
            .get(first + s as usize)
            .is_some_and(|b| b.as_ref().is_none_or(BoundTexture::lod_independent))
    })
}

fn tex_coord_component(name: &str) -> Option<(usize, u8)> {
    let rest = name.strip_prefix("gl_TexCoord[")?;
    let (unit, c) = rest.split_once("].")?;
    let c = match c {
        "x" => 0,
        "y" => 1,
        "z" => 2,
        "w" => 3,
        _ => return None,
    };
    Some((unit.parse().ok()?, c))
}

fn inside_begin_end() -> Failure {
    Failure::gl(
        GlError::InvalidOperation,
        "draw call between glBegin and glEnd",
    )
}

fn parse_mode(mode: GLenum) -> Result<PrimitiveMode, Failure> {
    PrimitiveMode::from_gl(mode).ok_or_else(|| {
        Failure::gl(
            GlError::InvalidEnum,
            format!("mode {mode:#x} is not a primitive type"),
        )
    })
}

fn raster_mode(m: PrimitiveMode) -> rs::PrimitiveMode {
    match m {
        PrimitiveMode::Points => rs::PrimitiveMode::Points,
        PrimitiveMode::Lines => rs::PrimitiveMode::Lines,
        PrimitiveMode::LineLoop => rs::PrimitiveMode::LineLoop,
        PrimitiveMode::LineStrip => rs::PrimitiveMode::LineStrip,
        PrimitiveMode::Triangles => rs::PrimitiveMode::Triangles,
        PrimitiveMode::TriangleStrip => rs::PrimitiveMode::TriangleStrip,
        PrimitiveMode::TriangleFan => rs::PrimitiveMode::TriangleFan,
        PrimitiveMode::Quads => rs::PrimitiveMode::Quads,
        PrimitiveMode::QuadStrip => rs::PrimitiveMode::QuadStrip,
        PrimitiveMode::Polygon => rs::PrimitiveMode::Polygon,
    }
}

fn compare(f: CompareFunc) -> rs::CompareFunc {
    match f {
        CompareFunc::Never => rs::CompareFunc::Never,
        CompareFunc::Less => rs::CompareFunc::Less,
        CompareFunc::Equal => rs::CompareFunc::Equal,
        CompareFunc::Lequal => rs::CompareFunc::Lequal,
        CompareFunc::Greater => rs::CompareFunc::Greater,
        CompareFunc::Notequal => rs::CompareFunc::Notequal,
        CompareFunc::Gequal => rs::CompareFunc::Gequal,
        CompareFunc::Always => rs::CompareFunc::Always,
    }
}

fn sampler_compare(f: CompareFunc) -> SCompare {
    match f {
        CompareFunc::Never => SCompare::Never,
        CompareFunc::Less => SCompare::Less,
        CompareFunc::Equal => SCompare::Equal,
        CompareFunc::Lequal => SCompare::LEqual,
        CompareFunc::Greater => SCompare::Greater,
        CompareFunc::Notequal => SCompare::NotEqual,
        CompareFunc::Gequal => SCompare::GEqual,
        CompareFunc::Always => SCompare::Always,
    }
}

fn sampler_wrap(w: Wrap) -> SWrap {
    match w {
        Wrap::Clamp => SWrap::Clamp,
        Wrap::ClampToEdge => SWrap::ClampToEdge,
        Wrap::ClampToBorder => SWrap::ClampToBorder,
        Wrap::Repeat => SWrap::Repeat,
        Wrap::MirroredRepeat => SWrap::MirroredRepeat,
    }
}

fn stencil_op(o: StencilOp) -> rs::StencilOp {
    match o {
        StencilOp::Keep => rs::StencilOp::Keep,
        StencilOp::Zero => rs::StencilOp::Zero,
        StencilOp::Replace => rs::StencilOp::Replace,
        StencilOp::Incr => rs::StencilOp::Incr,
        StencilOp::Decr => rs::StencilOp::Decr,
        StencilOp::Invert => rs::StencilOp::Invert,
        StencilOp::IncrWrap => rs::StencilOp::IncrWrap,
        StencilOp::DecrWrap => rs::StencilOp::DecrWrap,
    }
}

fn stencil_face(s: &StencilFace) -> rs::StencilFace {
    rs::StencilFace {
        func: compare(s.func),
        reference: s.reference,
        value_mask: s.value_mask,
        write_mask: s.write_mask,
        fail: stencil_op(s.fail),
        depth_fail: stencil_op(s.depth_fail),
        depth_pass: stencil_op(s.depth_pass),
    }
}

fn blend_factor(f: BlendFactor) -> rs::BlendFactor {
    match f {
        BlendFactor::Zero => rs::BlendFactor::Zero,
        BlendFactor::One => rs::BlendFactor::One,
        BlendFactor::SrcColor => rs::BlendFactor::SrcColor,
        BlendFactor::OneMinusSrcColor => rs::BlendFactor::OneMinusSrcColor,
        BlendFactor::DstColor => rs::BlendFactor::DstColor,
        BlendFactor::OneMinusDstColor => rs::BlendFactor::OneMinusDstColor,
        BlendFactor::SrcAlpha => rs::BlendFactor::SrcAlpha,
        BlendFactor::OneMinusSrcAlpha => rs::BlendFactor::OneMinusSrcAlpha,
        BlendFactor::DstAlpha => rs::BlendFactor::DstAlpha,
        BlendFactor::OneMinusDstAlpha => rs::BlendFactor::OneMinusDstAlpha,
        BlendFactor::ConstantColor => rs::BlendFactor::ConstantColor,
        BlendFactor::OneMinusConstantColor => rs::BlendFactor::OneMinusConstantColor,
        BlendFactor::ConstantAlpha => rs::BlendFactor::ConstantAlpha,
        BlendFactor::OneMinusConstantAlpha => rs::BlendFactor::OneMinusConstantAlpha,
        BlendFactor::SrcAlphaSaturate => rs::BlendFactor::SrcAlphaSaturate,
    }
}

fn blend_equation(e: BlendEquation) -> rs::BlendEquation {
    match e {
        BlendEquation::Add => rs::BlendEquation::Add,
        BlendEquation::Subtract => rs::BlendEquation::Subtract,
        BlendEquation::ReverseSubtract => rs::BlendEquation::ReverseSubtract,
        BlendEquation::Min => rs::BlendEquation::Min,
        BlendEquation::Max => rs::BlendEquation::Max,
    }
}

fn logic_op(op: LogicOp) -> rs::LogicOp {
    match op {
        LogicOp::Clear => rs::LogicOp::Clear,
        LogicOp::And => rs::LogicOp::And,
        LogicOp::AndReverse => rs::LogicOp::AndReverse,
        LogicOp::Copy => rs::LogicOp::Copy,
        LogicOp::AndInverted => rs::LogicOp::AndInverted,
        LogicOp::Noop => rs::LogicOp::Noop,
        LogicOp::Xor => rs::LogicOp::Xor,
        LogicOp::Or => rs::LogicOp::Or,
        LogicOp::Nor => rs::LogicOp::Nor,
        LogicOp::Equiv => rs::LogicOp::Equiv,
        LogicOp::Invert => rs::LogicOp::Invert,
        LogicOp::OrReverse => rs::LogicOp::OrReverse,
        LogicOp::CopyInverted => rs::LogicOp::CopyInverted,
        LogicOp::OrInverted => rs::LogicOp::OrInverted,
        LogicOp::Nand => rs::LogicOp::Nand,
        LogicOp::Set => rs::LogicOp::Set,
    }
}
