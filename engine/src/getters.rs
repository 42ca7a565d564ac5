//! The integer and double forms of the parameter getters (GL 2.1 section 6.1.3) over their
//! float forms, with section 6.1.2's conversions: a colour (`GL_AMBIENT`, `GL_DIFFUSE`,
//! `GL_SPECULAR`, `GL_EMISSION`, `GL_TEXTURE_ENV_COLOR`) maps [-1, 1] linearly onto the
//! integer range, every other float is rounded to the nearest integer (enumerants are
//! exact in `f32`, all being below 2^24). Each returns an empty vector on error, like its
//! float form, with the same error recorded.
//!
//! Mesa truncates the non-colour values instead of rounding (`(GLint)` casts in
//! `get_lightiv` and friends); the specification's rule is used here.

use crate::context::Context;
use crate::gl::{self, GLdouble, GLenum, GLint, GLuint};
use crate::query::float_to_int_color;

/// §6.1.2 for one value of parameter `pname`.
fn to_int(pname: GLenum, v: f32) -> GLint {
    match pname {
        gl::AMBIENT | gl::DIFFUSE | gl::SPECULAR | gl::EMISSION | gl::TEXTURE_ENV_COLOR => {
            float_to_int_color(v)
        }
        // `as` saturates, and NaN (never stored) would become 0.
        _ => v.round() as GLint,
    }
}

fn ints(pname: GLenum, v: Vec<f32>) -> Vec<GLint> {
    v.into_iter().map(|x| to_int(pname, x)).collect()
}

impl Context {
    /// `glGetLightiv`.
    pub fn get_light_iv(&mut self, light: GLenum, pname: GLenum) -> Vec<GLint> {
        let v = self.get_light_fv(light, pname);
        ints(pname, v)
    }

    /// `glGetMaterialiv`.
    pub fn get_material_iv(&mut self, face: GLenum, pname: GLenum) -> Vec<GLint> {
        let v = self.get_material_fv(face, pname);
        ints(pname, v)
    }

    /// `glGetTexEnviv`.
    pub fn get_tex_env_iv(&mut self, target: GLenum, pname: GLenum) -> Vec<GLint> {
        let v = self.get_tex_env_fv(target, pname);
        ints(pname, v)
    }

    /// `glGetTexGeniv`.
    pub fn get_tex_gen_iv(&mut self, coord: GLenum, pname: GLenum) -> Vec<GLint> {
        let v = self.get_tex_gen_fv(coord, pname);
        ints(pname, v)
    }

    /// `glGetTexGendv`: the stored single-precision values, widened.
    pub fn get_tex_gen_dv(&mut self, coord: GLenum, pname: GLenum) -> Vec<GLdouble> {
        let v = self.get_tex_gen_fv(coord, pname);
        v.into_iter().map(f64::from).collect()
    }

    /// `glGetTexLevelParameterfv`: the integer values of
    /// [`Context::get_tex_level_parameter_iv`] as floats.
    pub fn get_tex_level_parameter_fv(
        &mut self,
        target: GLenum,
        level: GLint,
        pname: GLenum,
    ) -> Option<f32> {
        self.get_tex_level_parameter_iv(target, level, pname)
            .map(|v| v as f32)
    }

    /// `glGetVertexAttribdv`: the values of [`Context::get_vertex_attrib_fv`], widened.
    pub fn get_vertex_attrib_dv(&mut self, index: GLuint, pname: GLenum) -> Vec<GLdouble> {
        let v = self.get_vertex_attrib_fv(index, pname);
        v.into_iter().map(f64::from).collect()
    }
}
