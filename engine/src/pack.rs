//! State packing: a linked program's uniform block, and the rewriting of the built-in state
//! entries it reads when that state changed.
//!
//! The block is `Program::block_words` f32 words, 16-byte aligned, initialised from
//! `Program::initial_block`. User entries are written by the `glUniform*` calls directly
//! (ints and bools as i32 bits). State entries
//! (`UniformSource::State`) are listed once per program at link ([`StateSlot`]), each with
//! the state groups it depends on; [`Executable::pack`] rewrites only the slots whose
//! groups changed since the block was last packed. Packing allocates nothing.

use std::sync::Arc;

use tessera_glsl::coarse::{Eligible, Ineligible};
use tessera_glsl::ir::UniformSource;
use tessera_glsl::uniform_state::StateField;
use tessera_glsl::Program;
use tessera_jit::{CompiledProgram, Precision};

use crate::aligned::AlignedF32;
use crate::derived::{dependencies, write_field, StateView};
use crate::fixed_state::GroupMask;

/// One built-in state entry of a program's block.
#[derive(Clone, Debug)]
pub(crate) struct StateSlot {
    pub field: StateField,
    /// Word offset of element 0.
    pub offset: u32,
    /// Words per element.
    pub components: u32,
    /// Elements (from `field.element` on).
    pub count: u32,
    pub groups: GroupMask,
}

/// The state slots of `program`, in entry order.
pub(crate) fn state_slots(program: &Program) -> Vec<StateSlot> {
    program
        .uniforms
        .iter()
        .filter_map(|e| match &e.source {
            UniformSource::State(field) => Some(StateSlot {
                field: *field,
                offset: e.offset,
                components: e.components.min(field.ty().components()),
                count: e.array_len.max(1),
                groups: dependencies(field.var),
            }),
            UniformSource::User => None,
        })
        .collect()
}

/// A linked program ready to draw with: the IR program, its uniform block, and what the
/// packer needs to keep the block's state entries current.
#[derive(Clone, Debug)]
pub struct Executable {
    /// The linked program (shared with the JIT's cache).
    pub program: Arc<Program>,
    pub(crate) block: AlignedF32,
    pub(crate) state: Vec<StateSlot>,
    /// The generation counter value of the last packing (0: never packed).
    pub(crate) packed_at: u64,
    /// The JIT's kernels for `program`, compiled at the first draw (or why that failed, so
    /// that a program the JIT rejects is not recompiled at every draw).
    pub(crate) compiled: Option<Kernels>,
    /// The kernels of the tier drawn before `compiled`'s, kept so that a context switching
    /// tiers back and forth (the accuracy harness, a preview toggle) swaps them back instead
    /// of starting again from quick kernels; with their `quick_work`.
    pub(crate) other_tier: Option<(Kernels, u64)>,
    /// Work done with quick kernels since they were built: 4x2 fragment blocks plus groups
    /// of 8 vertices. Past [`TIER_UP_WORK`] the program is rebuilt with the full allocator.
    pub(crate) quick_work: u64,
    /// Whether the vertex stage's position is an affine map of one attribute, proved at the
    /// first draw that asks ([`crate::cull`]).
    pub(crate) affinity: std::sync::OnceLock<tessera_glsl::affine::VertexAffinity>,
    /// Whether the fragment stage may be shaded at a coarse rate (`tessera_glsl::coarse`),
    /// found at the first draw with `Knobs::coarse_shading` on.
    pub(crate) coarse: std::sync::OnceLock<Result<Eligible, Ineligible>>,
}

/// An executable's kernels and how they were built.
#[derive(Clone, Debug)]
pub(crate) struct Kernels {
    /// The precision tier.
    pub precision: Precision,
    /// Built by the single-pass register allocator (`JitOptions::quick_compile`) and to be
    /// rebuilt once the program has shaded [`TIER_UP_WORK`] blocks (false for full kernels,
    /// and for quick ones whose rebuild failed, which are kept).
    pub quick: bool,
    /// The kernels, or the JIT's message.
    pub result: Result<Arc<CompiledProgram>, String>,
}

/// Blocks (4x2 fragments, or 8 vertices) after which quick kernels are rebuilt with the
/// backtracking allocator. The single-pass allocator compiles about twice as fast but its
/// kernels run 1.4-2.8x slower; the break-even measured on the tutorial programs lies between
/// 13,000 blocks (toon1) and 120,000 (hello), `docs/jit.md`. A piglit draw of 250x250 pixels
/// is about 7,800 blocks and never tiers up; a 1920x1080 frame is 259,200.
pub(crate) const TIER_UP_WORK: u64 = 20_000;

impl Executable {
    /// The executable of a freshly linked program: the block starts as the linker left it
    /// (GLSL 1.20 uniform initialisers, zero elsewhere), which is what `glLinkProgram`
    /// resets user uniforms to.
    pub(crate) fn new(program: Program) -> Self {
        let state = state_slots(&program);
        let mut block = AlignedF32::zeroed(program.block_words as usize);
        for (w, &bits) in block.as_mut_slice().iter_mut().zip(&program.initial_block) {
            *w = f32::from_bits(bits);
        }
        Self {
            program: Arc::new(program),
            block,
            state,
            packed_at: 0,
            compiled: None,
            other_tier: None,
            quick_work: 0,
            affinity: std::sync::OnceLock::new(),
            coarse: std::sync::OnceLock::new(),
        }
    }

    /// The packed uniform block (`KernelEnv::uniforms` points at its first word).
    pub fn uniform_block(&self) -> &[f32] {
        self.block.as_slice()
    }

    /// Rewrites the state entries whose state changed since the last packing.
    pub(crate) fn pack(&mut self, view: &mut StateView) {
        let since = self.packed_at;
        let words = self.block.as_mut_slice();
        for slot in &self.state {
            if !view.gens.changed_since(slot.groups, since) {
                continue;
            }
            let n = slot.components as usize;
            for k in 0..slot.count {
                let at = slot.offset as usize + k as usize * n;
                if let Some(out) = words.get_mut(at..at + n) {
                    write_field(view, slot.field, slot.field.element + k, out);
                }
            }
        }
        self.packed_at = view.gens.now();
    }

    /// The names of the state fields the block holds (`gl_LightSource[0].position`, ...).
    pub fn state_fields(&self) -> impl Iterator<Item = String> + '_ {
        self.state.iter().flat_map(|s| {
            (0..s.count).map(move |k| {
                StateField {
                    element: s.field.element + k,
                    ..s.field
                }
                .name()
            })
        })
    }
}
