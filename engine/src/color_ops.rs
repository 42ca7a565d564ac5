//! The logical operation on colour buffers (`glLogicOp`, `GL_COLOR_LOGIC_OP`, GL 2.1
//! section 4.1.10) and the colour-index state an RGBA context still keeps: `glIndex*`
//! (`GL_CURRENT_INDEX`), `glIndexMask`, `glClearIndex`, `GL_INDEX_LOGIC_OP`, and texture
//! residency (`glAreTexturesResident`, `glPrioritizeTextures`).
//!
//! In an RGBA context the colour-index values are state only: GL 2.1 section 2.7 and 4.2.2
//! say they have no effect on rendering there, so nothing but `glGet` and the attribute
//! stacks reads them. The index array (`glIndexPointer`, `GL_INDEX_ARRAY`) lives with the
//! other vertex arrays ([`crate::attribs::Arrays::index`]) and is never fetched.

use crate::attribs::{AttribType, Pointer};
use crate::context::Context;
use crate::error::GlError;
use crate::gl::{self, GLboolean, GLenum, GLfloat, GLsizei, GLuint};
use crate::lists::{compiled, compiled_in_begin};
use crate::macros::gl_enum;

gl_enum! {
    /// A `glLogicOp` operation (table 4.5: `s` the fragment's colour, `d` the buffer's).
    pub enum LogicOp {
        /// 0.
        Clear = gl::CLEAR,
        /// s & d.
        And = gl::AND,
        /// s & !d.
        AndReverse = gl::AND_REVERSE,
        /// s (the initial value).
        Copy = gl::COPY,
        /// !s & d.
        AndInverted = gl::AND_INVERTED,
        /// d.
        Noop = gl::NOOP,
        /// s ^ d.
        Xor = gl::XOR,
        /// s | d.
        Or = gl::OR,
        /// !(s | d).
        Nor = gl::NOR,
        /// !(s ^ d).
        Equiv = gl::EQUIV,
        /// !d.
        Invert = gl::INVERT,
        /// s | !d.
        OrReverse = gl::OR_REVERSE,
        /// !s.
        CopyInverted = gl::COPY_INVERTED,
        /// !s | d.
        OrInverted = gl::OR_INVERTED,
        /// !(s & d).
        Nand = gl::NAND,
        /// All ones.
        Set = gl::SET,
    }
}

/// Logic-op and colour-index state (the colour-buffer and current groups own these
/// values; they are kept together here because nothing else in the engine reads them).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ColorOps {
    /// `GL_COLOR_LOGIC_OP`.
    pub logic_op: bool,
    /// `glLogicOp`.
    pub logic_op_mode: LogicOp,
    /// `GL_INDEX_LOGIC_OP` (no effect in RGBA).
    pub index_logic_op: bool,
    /// `glIndexMask` (no effect in RGBA).
    pub index_mask: u32,
    /// `glClearIndex` (no effect in RGBA).
    pub clear_index: f32,
    /// `GL_CURRENT_INDEX` (no effect in RGBA).
    pub current_index: f32,
}

impl Default for ColorOps {
    fn default() -> Self {
        Self {
            logic_op: false,
            logic_op_mode: LogicOp::Copy,
            index_logic_op: false,
            index_mask: u32::MAX,
            clear_index: 0.0,
            current_index: 1.0,
        }
    }
}

impl Context {
    /// The logic-op and colour-index state.
    pub fn color_ops(&self) -> &ColorOps {
        &self.color_ops
    }

    /// `glLogicOp`.
    pub fn logic_op(&mut self, opcode: GLenum) {
        compiled!(self, move |c| c.logic_op(opcode));
        if !self.check_outside_begin_end() {
            return;
        }
        match LogicOp::from_gl(opcode) {
            Some(op) => self.color_ops.logic_op_mode = op,
            None => self.record(GlError::InvalidEnum),
        }
    }

    /// `glIndexMask`.
    pub fn index_mask(&mut self, mask: GLuint) {
        compiled!(self, move |c| c.index_mask(mask));
        if self.check_outside_begin_end() {
            self.color_ops.index_mask = mask;
        }
    }

    /// `glClearIndex`.
    pub fn clear_index(&mut self, c: GLfloat) {
        compiled!(self, move |ctx| ctx.clear_index(c));
        if self.check_outside_begin_end() {
            self.color_ops.clear_index = c;
        }
    }

    /// `glIndexf` (and the other `glIndex*` forms, converted to float as GL does: the
    /// index is a value, not a normalised colour). Allowed between `glBegin` and `glEnd`.
    pub fn index_f(&mut self, c: GLfloat) {
        compiled_in_begin!(self, move |ctx| ctx.index_f(c));
        self.color_ops.current_index = c;
    }

    /// `glIndexd`.
    pub fn index_d(&mut self, c: f64) {
        self.index_f(c as f32);
    }

    /// `glIndexi`.
    pub fn index_i(&mut self, c: i32) {
        self.index_f(c as f32);
    }

    /// `glIndexs`.
    pub fn index_s(&mut self, c: i16) {
        self.index_f(f32::from(c));
    }

    /// `glIndexub`.
    pub fn index_ub(&mut self, c: u8) {
        self.index_f(f32::from(c));
    }

    /// `glIndexPointer` (unsigned byte, short, int, float, double). State only: an RGBA
    /// context never reads the index array.
    pub fn index_pointer(&mut self, ty: GLenum, stride: GLsizei, ptr: Pointer) {
        use AttribType::*;
        self.set_pointer(
            |a| &mut a.index,
            &[1],
            &[UnsignedByte, Short, Int, Float, Double],
            1,
            ty,
            false,
            stride,
            ptr,
        );
    }

    /// `glPrioritizeTextures`: sets `GL_TEXTURE_PRIORITY` (clamped to [0, 1]) of each named
    /// texture; names that are 0 or not textures are skipped, as GL says. `priorities`
    /// shorter than `textures` is `GL_INVALID_VALUE`.
    pub fn prioritize_textures(&mut self, textures: &[GLuint], priorities: &[GLfloat]) {
        if self.lists.compiling() {
            let (t, p) = (textures.to_vec(), priorities.to_vec());
            compiled!(self, move |c| c.prioritize_textures(&t, &p));
        }
        if !self.check_outside_begin_end() {
            return;
        }
        if priorities.len() < textures.len() {
            return self.record(GlError::InvalidValue);
        }
        for (&name, &p) in textures.iter().zip(priorities) {
            // NaN becomes 0, like every clamped GL value.
            let p = if p >= 1.0 {
                1.0
            } else if p > 0.0 {
                p
            } else {
                0.0
            };
            self.textures.set_priority(name, p, &self.share);
        }
    }

    /// `glAreTexturesResident`: every texture is resident (all live in memory the
    /// rasterizer reads directly), so this returns true and leaves `residences` alone, as GL
    /// specifies for an all-resident answer. A name that is 0 or not a texture is
    /// `GL_INVALID_VALUE` (and false).
    pub fn are_textures_resident(
        &mut self,
        textures: &[GLuint],
        _residences: &mut [GLboolean],
    ) -> GLboolean {
        if !self.check_outside_begin_end() {
            return false;
        }
        if textures.iter().any(|&t| !self.is_texture(t)) {
            self.record(GlError::InvalidValue);
            return false;
        }
        true
    }
}
