//! Colour clamping, `ARB_color_buffer_float` (`glClampColorARB`): whether vertex colours,
//! fragment colours and the colours `glReadPixels` returns are clamped to [0, 1].
//!
//! GL 2.1 clamps all three. The extension makes each a choice of `GL_TRUE`, `GL_FALSE` or
//! `GL_FIXED_ONLY` (clamp only when the buffers involved are fixed-point), with the defaults
//! `GL_TRUE` for vertex colours and `GL_FIXED_ONLY` for the other two, which is GL 2.1's
//! behaviour on every fixed-point buffer. It matters for floating-point colour buffers
//! (`GL_RGBA16F`/`GL_RGBA32F` renderbuffers and textures attached to a framebuffer object):
//! - the vertex clamp applies to the colour varyings (`gl_FrontColor` and the others)
//!   before interpolation ([`tessera_raster::FragInput::clamp`]);
//! - the fragment clamp to the fragment colours before blending and the store
//!   (`tessera_raster::pipeline_state::RasterState::clamp_fragment_color`); fixed-point
//!   buffers are clamped by their conversion whatever it says;
//! - the read clamp to the colours `glReadPixels` returns (its final conversion,
//!   [`crate::pixel`]).
//!
//! `GL_FIXED_ONLY` looks at the draw framebuffer's colour buffers for the first two (any
//! floating-point buffer turns clamping off) and at the read buffer for the third. The state
//! is in the colour-buffer (fragment, read), lighting (vertex) and enable (vertex, fragment)
//! attribute groups, as Mesa keeps it, and `glClampColorARB` is compiled into display lists.

use crate::context::Context;
use crate::error::GlError;
use crate::gl::{self, GLenum};
use crate::lists::compiled;
use crate::macros::gl_enum;

gl_enum! {
    /// A `glClampColorARB` mode.
    pub enum ClampMode {
        /// Always clamp.
        True = gl::TRUE,
        /// Never clamp.
        False = gl::FALSE,
        /// Clamp when the buffers involved are all fixed-point.
        FixedOnly = gl::FIXED_ONLY,
    }
}

impl ClampMode {
    /// Whether colours are clamped, `float` saying whether a buffer involved is
    /// floating-point.
    pub fn applies(self, float: bool) -> bool {
        match self {
            ClampMode::True => true,
            ClampMode::False => false,
            ClampMode::FixedOnly => !float,
        }
    }
}

/// The three clamps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ColorClamp {
    /// `GL_CLAMP_VERTEX_COLOR`.
    pub vertex: ClampMode,
    /// `GL_CLAMP_FRAGMENT_COLOR`.
    pub fragment: ClampMode,
    /// `GL_CLAMP_READ_COLOR`.
    pub read: ClampMode,
}

impl Default for ColorClamp {
    fn default() -> Self {
        Self {
            vertex: ClampMode::True,
            fragment: ClampMode::FixedOnly,
            read: ClampMode::FixedOnly,
        }
    }
}

impl Context {
    /// `glClampColorARB`: `GL_INVALID_ENUM` for a target or mode outside the three of each,
    /// `GL_INVALID_OPERATION` inside `glBegin`/`glEnd`.
    pub fn clamp_color(&mut self, target: GLenum, clamp: GLenum) {
        compiled!(self, move |c| c.clamp_color(target, clamp));
        if !self.check_outside_begin_end() {
            return;
        }
        let Some(mode) = ClampMode::from_gl(clamp) else {
            return self.record(GlError::InvalidEnum);
        };
        match target {
            gl::CLAMP_VERTEX_COLOR => self.color_clamp.vertex = mode,
            gl::CLAMP_FRAGMENT_COLOR => self.color_clamp.fragment = mode,
            gl::CLAMP_READ_COLOR => self.color_clamp.read = mode,
            _ => self.record(GlError::InvalidEnum),
        }
    }

    /// The colour-clamping state.
    pub fn color_clamp(&self) -> ColorClamp {
        self.color_clamp
    }

    /// Whether the vertex and fragment colours of the draw in flight are clamped (after
    /// [`Context::take_draw_target`]).
    pub(crate) fn draw_clamps(&self) -> (bool, bool) {
        let float = self.fbo.draw_float;
        (
            self.color_clamp.vertex.applies(float),
            self.color_clamp.fragment.applies(float),
        )
    }

    /// Whether `glReadPixels` clamps the colours it reads from the read buffer.
    pub(crate) fn read_clamps(&self) -> bool {
        self.color_clamp.read.applies(self.read_color_is_float())
    }
}
