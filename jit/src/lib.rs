//! `tessera-jit`: compiles the typed IR of a linked [`tessera_glsl::Program`] with Cranelift into
//! native kernels with the signatures of [`tessera_raster::abi`]: a fragment kernel that shades one
//! 4x2 block (8 lanes, each value two `f32x4`), a vertex kernel that shades `count` groups of
//! 8 vertices (the loop is inside the kernel), and a scalar per-draw prologue that evaluates
//! the uniform-only expressions once per draw into the `derived` block.
//!
//! ```text
//! let jit = Jit::new(JitOptions::default())?;          // checks the CPU, builds the ISA
//! let prog = jit.compile(&program)?;                   // Arc<CompiledProgram>, cached
//! prog.prepare(&uniform_block, &mut derived)?;         // once per draw
//! let table = SamplerTable::new(prog.samplers(), |s| engine_binding(s));
//! // KernelEnv { uniforms, derived: derived.as_ptr(), samplers: table.as_ptr() }
//! unsafe { (prog.fragment)(&env, &mut tc, &prim, &mut quad) }   // under tessera_raster::fpenv::FtzGuard
//! ```
//!
//! Design (measured choices in `docs/cranelift.md`, more in `docs/jit.md`): values the
//! uniformity analysis proves lane-invariant stay scalar and are splatted at their use;
//! divergent control flow runs under execution masks, uniform control flow is plain branches;
//! transcendentals are inline polynomials (`math`), never libm calls; textures are one call
//! per 8 lanes into Rust (`sample`); `min`/`max`/`clamp` lower to one `minps`/`maxps`.
//! Defaults: `opt_level=none`, backtracking register allocation.
//!
//! Modules: `layout` (ABI offsets, uniform and derived slots), `lower` (IR to CLIF), `math`
//! (polynomials by precision tier), [`sample`] (textures), `cache`, `isa` (options and CPU
//! features). More in `docs/jit.md`; accuracy in `docs/accuracy.md`.
//!
//! Non-goals: vectors wider than 128 bits (Cranelift lowers none on x86-64), targets other
//! than x86-64, an optimiser of its own (the front-end's `tessera_glsl::opt` does constant folding,
//! inlining, unrolling, CSE and DCE), GLSL 1.30+ texture functions.
//!
//! Measured (thread CPU time on a shared 2-core Sapphire Rapids VM, load average 8-11;
//! `docs/jit.md` has the tables and commands): IR to kernels takes 2.1 ms median for the
//! tutorial programs with the default backtracking allocator and 1.0-1.1 ms with
//! [`JitOptions::quick_compile`]; the median piglit shader_test program 0.87 / 0.54 ms. The
//! spotlight_pixel fragment kernel, 1094 CLIF instructions per 8 fragments, shades 125 M
//! fragments/s on one thread, 200-470x the reference interpreter (`cargo test --release -p
//! tessera-jit --test measure -- --ignored --nocapture --test-threads 1`).

#![warn(missing_docs)]

mod cache;
mod contract;
mod error;
mod isa;
mod knobs;
mod layout;
mod lower;
mod math;
pub mod sample;

use std::sync::{Arc, OnceLock};
use std::time::{Duration, Instant};

use cranelift_codegen::Context;
use cranelift_frontend::FunctionBuilderContext;
use cranelift_jit::JITModule;
use cranelift_module::Module as _;
use tessera_glsl::Program;
use tessera_raster::abi::{FragmentKernelFn, VertexKernelFn};

pub use cache::CacheStats;
pub use error::JitError;
pub use isa::{baseline_forced, CpuLevel, JitOptions, OptLevel, RegAlloc, FORCE_BASELINE_VAR};
pub use knobs::Knobs;
pub use math::Precision;
pub use sample::{SamplerTable, SamplerUse};

thread_local! {
    /// A compiling thread's Cranelift contexts, taken while a compile runs (an error on the way
    /// drops them, and the next compile starts afresh).
    static SCRATCH: std::cell::Cell<Option<(Context, FunctionBuilderContext)>> =
        const { std::cell::Cell::new(None) };
}

/// The prologue's signature: `(uniform block, derived block)`.
type PrologueFn = unsafe extern "C" fn(*const f32, *mut f32);

/// The compiler. Cheap to share: [`Jit::compile`] takes `&self` and may be called from many
/// threads at once; identical programs compile once.
pub struct Jit {
    opts: JitOptions,
    target: isa::Target,
    cache: cache::Cache,
    /// [`Jit::single_pass`], made on first use.
    single_pass: OnceLock<Option<Box<Jit>>>,
}

/// Sizes of what was generated.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// CLIF instructions of the vertex kernel and its callees.
    pub vertex_insts: usize,
    /// CLIF instructions of the fragment kernel and its callees.
    pub fragment_insts: usize,
    /// CLIF instructions of the two prologues.
    pub prologue_insts: usize,
    /// Words of the derived block.
    pub derived_words: usize,
    /// Wall time of building and compiling all functions.
    pub compile_time: Duration,
}

/// Machine code owned by a compiled program.
struct Code(Option<JITModule>);

// SAFETY: after `finalize_definitions` the module is never used again except to free its
// memory in `drop`, which needs exclusive access; the code it owns is immutable and may run on
// any thread.
unsafe impl Send for Code {}
// SAFETY: as above; shared references never touch the module.
unsafe impl Sync for Code {}

impl Drop for Code {
    fn drop(&mut self) {
        if let Some(m) = self.0.take() {
            // SAFETY: the kernels are only reachable through the `CompiledProgram` being
            // dropped; callers must not keep copies of its function pointers beyond its life
            // (documented on the fields).
            unsafe { m.free_memory() };
        }
    }
}

/// A compiled program. The kernel function pointers are valid while this value lives (keep
/// the `Arc` alive for as long as kernels may run).
pub struct CompiledProgram {
    /// The vertex kernel.
    pub vertex: VertexKernelFn,
    /// The fragment kernel. It reads the program's fragment inputs from `FragPrim::inputs`,
    /// which must hold at least `Program::fragment.inputs.len()` planes.
    pub fragment: FragmentKernelFn,
    prologues: [Option<PrologueFn>; 2],
    derived_words: usize,
    block_words: usize,
    samplers: Vec<SamplerUse>,
    stats: Stats,
    clif: Option<String>,
    _code: Code,
}

impl std::fmt::Debug for CompiledProgram {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CompiledProgram")
            .field("stats", &self.stats)
            .finish_non_exhaustive()
    }
}

impl CompiledProgram {
    /// Runs the per-draw prologues: fills `derived` (resized to [`Self::derived_words`]) from
    /// the program's uniform block. Call once per draw, after the uniforms changed.
    pub fn prepare(&self, uniforms: &[f32], derived: &mut Vec<f32>) -> Result<(), JitError> {
        if uniforms.len() < self.block_words {
            return Err(JitError::UniformBlockTooShort {
                needed: self.block_words,
                given: uniforms.len(),
            });
        }
        derived.clear();
        derived.resize(self.derived_words, 0.0);
        // The kernels flush denormals (docs/kernel-abi.md); the per-draw part of their
        // arithmetic must too, or a value would depend on whether it was hoisted.
        let _ftz = tessera_raster::fpenv::FtzGuard::new();
        for p in self.prologues.iter().flatten() {
            // SAFETY: the prologue reads only uniform words below `block_words` (indices are
            // clamped) and writes only derived words below `derived_words`; both slices are
            // at least that long.
            unsafe { p(uniforms.as_ptr(), derived.as_mut_ptr()) };
        }
        Ok(())
    }

    /// Words of the derived block `prepare` fills.
    pub fn derived_words(&self) -> usize {
        self.derived_words
    }

    /// The samplers, in sampler-table order (vertex stage first).
    pub fn samplers(&self) -> &[SamplerUse] {
        &self.samplers
    }

    /// Sizes and timing.
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// The CLIF text of all functions, if [`JitOptions::keep_clif`] was set.
    pub fn clif(&self) -> Option<&str> {
        self.clif.as_deref()
    }
}

impl Jit {
    /// Whether the kernels compute `fma` with one rounding (the target has AVX and FMA and
    /// the CPU level allows them, see [`CpuLevel`] and [`baseline_forced`]); otherwise they
    /// round the product and the sum separately.
    pub fn fuses_multiply_add(&self) -> bool {
        self.target.native_fma
    }

    /// A JIT for the host CPU with `opts`.
    pub fn new(opts: JitOptions) -> Result<Self, JitError> {
        let target = isa::target(&opts)?;
        let cache = cache::Cache::new(opts.cache_capacity);
        Ok(Jit {
            opts,
            target,
            cache,
            single_pass: OnceLock::new(),
        })
    }

    /// The options.
    pub fn options(&self) -> &JitOptions {
        &self.opts
    }

    /// A JIT with these options but the single-pass register allocator, for first compiles
    /// that a caller replaces with this JIT's once a program has done enough work (the
    /// engine's tier-up): `self` if that is already the allocator, otherwise a twin made on
    /// first use and kept, so that everyone sharing this JIT shares the twin's cache too.
    /// `None` if the twin cannot be built.
    pub fn single_pass(&self) -> Option<&Jit> {
        if self.opts.regalloc == RegAlloc::SinglePass {
            return Some(self);
        }
        self.single_pass
            .get_or_init(|| {
                let opts = JitOptions {
                    regalloc: RegAlloc::SinglePass,
                    ..self.opts.clone()
                };
                Jit::new(opts).ok().map(Box::new)
            })
            .as_deref()
    }

    /// Compiles `program` with the options' precision tier (or returns the cached result of
    /// an identical earlier request).
    pub fn compile(&self, program: &Program) -> Result<Arc<CompiledProgram>, JitError> {
        self.compile_with(program, self.opts.precision)
    }

    /// Compiles `program` with the precision tier `precision` in place of the options' one
    /// (the tier is part of the cache key, so both tiers of a program can be cached).
    pub fn compile_with(
        &self,
        program: &Program,
        precision: Precision,
    ) -> Result<Arc<CompiledProgram>, JitError> {
        let precision = precision.math();
        let opts = JitOptions {
            precision,
            ..self.opts.clone()
        };
        let key = cache::key(program, &opts);
        self.cache.get_or_compile(key, || {
            self.compile_uncached(program, precision).map(Arc::new)
        })
    }

    /// Cache counters.
    pub fn cache_stats(&self) -> CacheStats {
        self.cache.stats()
    }

    /// Drops every cached program (running kernels keep theirs alive through their `Arc`).
    pub fn clear_cache(&self) {
        self.cache.clear()
    }

    fn compile_uncached(
        &self,
        program: &Program,
        precision: Precision,
    ) -> Result<CompiledProgram, JitError> {
        let start = Instant::now();
        let contracted;
        let program = if precision == Precision::Fast {
            let mut p = program.clone();
            contract::contract_fma(&mut p.vertex);
            contract::contract_fma(&mut p.fragment);
            contracted = p;
            &contracted
        } else {
            program
        };
        // The lowering relies on the validator's invariants (dominance, types, index ranges).
        for m in [&program.vertex, &program.fragment] {
            if let Err(e) = tessera_glsl::valid::validate(m) {
                return Err(JitError::InvalidModule {
                    stage: m.stage,
                    what: tessera_glsl::valid::render(&e),
                });
            }
        }
        let uni_v = tessera_glsl::analysis::uniformity(&program.vertex);
        let uni_f = tessera_glsl::analysis::uniformity(&program.fragment);
        let dl_v = layout::DerivedLayout::new(&program.vertex, &uni_v, 0);
        let dl_f = layout::DerivedLayout::new(&program.fragment, &uni_f, dl_v.words);
        let mut jm = JITModule::new(isa::jit_builder(&self.target.isa));
        // Cranelift's contexts keep their allocations (the register allocator's among them)
        // between functions; reusing them across programs saves that setup on every compile.
        let (mut ctx, mut fctx) = SCRATCH
            .with(|s| s.take())
            .unwrap_or_else(|| (jm.make_context(), FunctionBuilderContext::new()));
        jm.clear_context(&mut ctx);
        let math = math::MathCtx {
            precision,
            fma: self.target.native_fma,
        };
        let n_vs = program.vertex.samplers.len() as u32;
        let vs = lower::compile_stage(
            &mut jm,
            &mut ctx,
            &mut fctx,
            &lower::StageInput {
                module: &program.vertex,
                uni: &uni_v,
                derived: &dl_v,
                sampler_base: 0,
                color_outputs: 0,
                depth_slot: None,
                math,
                keep_clif: self.opts.keep_clif,
            },
        )?;
        let fs = lower::compile_stage(
            &mut jm,
            &mut ctx,
            &mut fctx,
            &lower::StageInput {
                module: &program.fragment,
                uni: &uni_f,
                derived: &dl_f,
                sampler_base: n_vs,
                color_outputs: program.color_outputs,
                depth_slot: program.frag_depth_slot,
                math,
                keep_clif: self.opts.keep_clif,
            },
        )?;
        SCRATCH.with(|s| s.set(Some((ctx, fctx))));
        jm.finalize_definitions()?;
        let ptr = |id| jm.get_finalized_function(id);
        // SAFETY: the functions were declared with exactly these signatures (SystemV, the
        // parameter types of `tessera_raster::abi`'s kernel types and `PrologueFn`).
        let vertex: VertexKernelFn =
            unsafe { std::mem::transmute::<*const u8, VertexKernelFn>(ptr(vs.kernel)) };
        // SAFETY: as above.
        let fragment: FragmentKernelFn =
            unsafe { std::mem::transmute::<*const u8, FragmentKernelFn>(ptr(fs.kernel)) };
        let prologue = |id: Option<cranelift_module::FuncId>| {
            // SAFETY: as above, `(i64, i64) -> ()` is `PrologueFn`.
            id.map(|id| unsafe { std::mem::transmute::<*const u8, PrologueFn>(ptr(id)) })
        };
        let prologues = [prologue(vs.prologue), prologue(fs.prologue)];
        let samplers = [&program.vertex, &program.fragment]
            .iter()
            .flat_map(|m| {
                m.samplers.iter().map(move |s| SamplerUse {
                    stage: m.stage,
                    name: s.name.clone(),
                    unit_entry: s.unit_entry,
                    element: s.element,
                    dim: s.dim,
                    shadow: s.shadow,
                })
            })
            .collect();
        let derived_words = (dl_v.words + dl_f.words) as usize;
        let clif = self
            .opts
            .keep_clif
            .then(|| format!("{}{}", vs.clif, fs.clif));
        Ok(CompiledProgram {
            vertex,
            fragment,
            prologues,
            derived_words,
            block_words: program.block_words as usize,
            samplers,
            stats: Stats {
                vertex_insts: vs.kernel_insts,
                fragment_insts: fs.kernel_insts,
                prologue_insts: vs.prologue_insts + fs.prologue_insts,
                derived_words,
                compile_time: start.elapsed(),
            },
            clif,
            _code: Code(Some(jm)),
        })
    }
}
