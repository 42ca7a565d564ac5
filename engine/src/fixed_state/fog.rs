//! Fog (OpenGL 2.1 section 3.10).

use crate::context::Context;
use crate::error::GlError;
use crate::fixed_state::Group;
use crate::gl::{self, GLenum, GLfloat, GLint};
use crate::lists::compiled;
use crate::macros::gl_enum;

gl_enum! {
    /// The fog equation.
    pub enum FogMode {
        /// `f = (end - c) / (end - start)`.
        Linear = gl::LINEAR,
        /// `f = exp(-density * c)` (the default).
        Exp = gl::EXP,
        /// `f = exp(-(density * c)^2)`.
        Exp2 = gl::EXP2,
    }
}

gl_enum! {
    /// Where the fog coordinate `c` comes from.
    pub enum FogSource {
        /// The fog-coordinate attribute.
        FogCoord = gl::FOG_COORD,
        /// The fragment's eye distance, approximated by |z_eye| (the default).
        FragmentDepth = gl::FRAGMENT_DEPTH,
    }
}

/// The fog state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fog {
    /// `GL_FOG`.
    pub enabled: bool,
    /// `GL_FOG_MODE`.
    pub mode: FogMode,
    /// `GL_FOG_DENSITY`.
    pub density: f32,
    /// `GL_FOG_START`.
    pub start: f32,
    /// `GL_FOG_END`.
    pub end: f32,
    /// `GL_FOG_COLOR`, clamped to [0, 1].
    pub color: [f32; 4],
    /// `GL_FOG_INDEX` (kept for queries; colour-index mode does not exist).
    pub index: f32,
    /// `GL_FOG_COORD_SRC`.
    pub source: FogSource,
}

impl Default for Fog {
    fn default() -> Self {
        Self {
            enabled: false,
            mode: FogMode::Exp,
            density: 1.0,
            start: 0.0,
            end: 1.0,
            color: [0.0; 4],
            index: 0.0,
            source: FogSource::FragmentDepth,
        }
    }
}

impl Fog {
    /// `gl_Fog.scale = 1 / (end - start)`. Mesa replaces the infinity of `end == start` by a
    /// large finite value (infinities are undefined in GLSL 1.x arithmetic); so do we, but we
    /// keep the sign of a negative scale, which Mesa's clamp to [FLT_MIN/2, FLT_MAX/2] loses.
    pub fn scale(&self) -> f32 {
        let s = 1.0 / (self.end - self.start);
        if s.is_nan() {
            0.0
        } else {
            s.clamp(-f32::MAX / 2.0, f32::MAX / 2.0)
        }
    }
}

impl Context {
    /// `glFogf`.
    pub fn fog_f(&mut self, pname: GLenum, param: GLfloat) {
        compiled!(self, move |c| c.fog_f(pname, param));
        if pname == gl::FOG_COLOR {
            return self.record(GlError::InvalidEnum);
        }
        self.fog_fv(pname, &[param]);
    }

    /// `glFogfv`. Enumerant parameters (`GL_FOG_MODE`, `GL_FOG_COORD_SRC`) are passed as
    /// their numeric value, as in C.
    pub fn fog_fv(&mut self, pname: GLenum, params: &[GLfloat]) {
        compiled!(self, {
            let params = params.to_vec();
            move |c| c.fog_fv(pname, &params)
        });
        if !self.check_outside_begin_end() {
            return;
        }
        let need = if pname == gl::FOG_COLOR { 4 } else { 1 };
        if params.len() < need {
            return self.record(GlError::InvalidValue);
        }
        let v = params[0];
        let f = &mut self.fog;
        match pname {
            gl::FOG_MODE => match FogMode::from_gl(v as GLenum) {
                Some(m) if m.to_gl() as f32 == v => f.mode = m,
                _ => return self.record(GlError::InvalidEnum),
            },
            gl::FOG_COORD_SRC => match FogSource::from_gl(v as GLenum) {
                Some(s) if s.to_gl() as f32 == v => f.source = s,
                _ => return self.record(GlError::InvalidEnum),
            },
            gl::FOG_DENSITY => {
                if !(v >= 0.0) {
                    return self.record(GlError::InvalidValue);
                }
                f.density = v;
            }
            gl::FOG_START => f.start = v,
            gl::FOG_END => f.end = v,
            gl::FOG_INDEX => f.index = v,
            gl::FOG_COLOR => {
                f.color = [params[0], params[1], params[2], params[3]].map(|c| {
                    if c >= 1.0 {
                        1.0
                    } else if c > 0.0 {
                        c
                    } else {
                        0.0
                    }
                })
            }
            _ => return self.record(GlError::InvalidEnum),
        }
        self.bump(Group::Fog);
    }

    /// `glFogi`.
    pub fn fog_i(&mut self, pname: GLenum, param: GLint) {
        compiled!(self, move |c| c.fog_i(pname, param));
        self.fog_f(pname, param as f32);
    }

    /// `glFogiv`: the colour is converted per GL's signed-integer rule.
    pub fn fog_iv(&mut self, pname: GLenum, params: &[GLint]) {
        compiled!(self, {
            let params = params.to_vec();
            move |c| c.fog_iv(pname, &params)
        });
        let f: Vec<f32> = params
            .iter()
            .take(4)
            .map(|&v| {
                if pname == gl::FOG_COLOR {
                    crate::fixed_state::lighting::int_to_float(v)
                } else {
                    v as f32
                }
            })
            .collect();
        self.fog_fv(pname, &f);
    }
}
