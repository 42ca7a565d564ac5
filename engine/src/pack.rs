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

use tessera_glsl::ir::UniformSource;
use tessera_glsl::state::StateField;
use tessera_glsl::Program;
use tessera_jit::{CompiledProgram, Precision};

use crate::aligned::AlignedF32;
use crate::derived::{dependencies, write_field, StateView};
use crate::state::GroupMask;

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
    /// The JIT's kernels for `program` and the tier they were compiled with, compiled at the
    /// first draw (or why that failed, so that a program the JIT rejects is not recompiled at
    /// every draw).
    pub(crate) compiled: Option<(Precision, Result<Arc<CompiledProgram>, String>)>,
}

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
