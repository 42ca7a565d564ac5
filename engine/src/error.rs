//! GL's error model: every API call that fails records one error code and has no other effect
//! (section 2.5 of the OpenGL 2.1 specification); `get_error` returns the oldest unread error
//! and clears it. GL keeps one flag per error code; an implementation with a single flag, as
//! here, is explicitly allowed ("an implementation may choose to have one flag").

use std::fmt;

use crate::gl::{self, GLenum};

/// A GL error code.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u32)]
pub enum GlError {
    /// `GL_INVALID_ENUM`: an enumerant outside the set the call accepts.
    InvalidEnum = gl::INVALID_ENUM,
    /// `GL_INVALID_VALUE`: a numeric argument out of range.
    InvalidValue = gl::INVALID_VALUE,
    /// `GL_INVALID_OPERATION`: the call is not allowed in the current state.
    InvalidOperation = gl::INVALID_OPERATION,
    /// `GL_STACK_OVERFLOW`: a push onto a full matrix stack.
    StackOverflow = gl::STACK_OVERFLOW,
    /// `GL_STACK_UNDERFLOW`: a pop from a stack holding one entry.
    StackUnderflow = gl::STACK_UNDERFLOW,
    /// `GL_OUT_OF_MEMORY`: an allocation failed; the state is unchanged.
    OutOfMemory = gl::OUT_OF_MEMORY,
    /// `GL_INVALID_FRAMEBUFFER_OPERATION` (`ARB_framebuffer_object`): a draw, clear, read
    /// or blit with an incomplete framebuffer bound.
    InvalidFramebufferOperation = gl::INVALID_FRAMEBUFFER_OPERATION,
}

impl GlError {
    /// The GL enumerant (`GL_INVALID_ENUM`, ...).
    pub fn as_enum(self) -> GLenum {
        self as GLenum
    }

    /// GL's name of the error.
    pub fn name(self) -> &'static str {
        match self {
            GlError::InvalidEnum => "GL_INVALID_ENUM",
            GlError::InvalidValue => "GL_INVALID_VALUE",
            GlError::InvalidOperation => "GL_INVALID_OPERATION",
            GlError::StackOverflow => "GL_STACK_OVERFLOW",
            GlError::StackUnderflow => "GL_STACK_UNDERFLOW",
            GlError::OutOfMemory => "GL_OUT_OF_MEMORY",
            GlError::InvalidFramebufferOperation => "GL_INVALID_FRAMEBUFFER_OPERATION",
        }
    }
}

impl fmt::Display for GlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl std::error::Error for GlError {}

/// The result type of the crate's internal validation helpers: `Err` carries the error that
/// the API entry point records.
pub(crate) type GlResult<T> = Result<T, GlError>;
