//! Fixed-function texture units: enables, texture environments (GL 2.1 section 3.9.13,
//! including `GL_COMBINE` of section 3.9.14) and texture coordinate generation (2.11.4).

use super::Textures;
use crate::context::Context;
use crate::error::GlError;
use crate::fixed_state::Group;
use crate::gl::{self, GLdouble, GLenum, GLfloat, GLint};
use crate::lists::compiled;
use crate::macros::gl_enum;
use crate::math::transform_plane;
use tessera_glsl::uniform_state::limits::MAX_TEXTURE_UNITS;

gl_enum! {
    /// `GL_TEXTURE_ENV_MODE`.
    pub enum EnvMode {
        /// Table 3.22 `MODULATE` (the default).
        Modulate = gl::MODULATE,
        /// `DECAL`.
        Decal = gl::DECAL,
        /// `BLEND` with `GL_TEXTURE_ENV_COLOR`.
        Blend = gl::BLEND,
        /// `REPLACE`.
        Replace = gl::REPLACE,
        /// `ADD`.
        Add = gl::ADD,
        /// `COMBINE` (table 3.24).
        Combine = gl::COMBINE,
    }
}

gl_enum! {
    /// A `GL_COMBINE_RGB` / `GL_COMBINE_ALPHA` function.
    pub enum CombineFn {
        /// Arg0.
        Replace = gl::REPLACE,
        /// Arg0 * Arg1.
        Modulate = gl::MODULATE,
        /// Arg0 + Arg1.
        Add = gl::ADD,
        /// Arg0 + Arg1 - 0.5.
        AddSigned = gl::ADD_SIGNED,
        /// Arg0 * Arg2 + Arg1 * (1 - Arg2).
        Interpolate = gl::INTERPOLATE,
        /// Arg0 - Arg1.
        Subtract = gl::SUBTRACT,
        /// 4 * dot(Arg0 - 0.5, Arg1 - 0.5) into RGB (RGB function only).
        Dot3Rgb = gl::DOT3_RGB,
        /// The same into RGBA, overriding the alpha function (RGB function only).
        Dot3Rgba = gl::DOT3_RGBA,
    }
}

/// A combiner argument source.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CombineSrc {
    /// This unit's texture.
    Texture,
    /// Unit `n`'s texture (`ARB_texture_env_crossbar`).
    TextureUnit(u8),
    /// `GL_TEXTURE_ENV_COLOR`.
    Constant,
    /// The fragment's primary colour.
    PrimaryColor,
    /// The previous unit's result (the primary colour for unit 0).
    Previous,
}

impl CombineSrc {
    fn from_gl(e: GLenum) -> Option<Self> {
        Some(match e {
            gl::TEXTURE => CombineSrc::Texture,
            gl::CONSTANT => CombineSrc::Constant,
            gl::PRIMARY_COLOR => CombineSrc::PrimaryColor,
            gl::PREVIOUS => CombineSrc::Previous,
            e if e.wrapping_sub(gl::TEXTURE0) < MAX_TEXTURE_UNITS => {
                CombineSrc::TextureUnit((e - gl::TEXTURE0) as u8)
            }
            _ => return None,
        })
    }

    fn to_gl(self) -> GLenum {
        match self {
            CombineSrc::Texture => gl::TEXTURE,
            CombineSrc::TextureUnit(n) => gl::TEXTURE0 + n as GLenum,
            CombineSrc::Constant => gl::CONSTANT,
            CombineSrc::PrimaryColor => gl::PRIMARY_COLOR,
            CombineSrc::Previous => gl::PREVIOUS,
        }
    }
}

gl_enum! {
    /// A combiner operand.
    pub enum Operand {
        /// C.
        SrcColor = gl::SRC_COLOR,
        /// 1 - C.
        OneMinusSrcColor = gl::ONE_MINUS_SRC_COLOR,
        /// A.
        SrcAlpha = gl::SRC_ALPHA,
        /// 1 - A.
        OneMinusSrcAlpha = gl::ONE_MINUS_SRC_ALPHA,
    }
}

/// `GL_COMBINE` state of a unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Combine {
    /// `GL_COMBINE_RGB`.
    pub rgb: CombineFn,
    /// `GL_COMBINE_ALPHA`.
    pub alpha: CombineFn,
    /// `GL_SRCn_RGB`.
    pub src_rgb: [CombineSrc; 3],
    /// `GL_SRCn_ALPHA`.
    pub src_alpha: [CombineSrc; 3],
    /// `GL_OPERANDn_RGB`.
    pub op_rgb: [Operand; 3],
    /// `GL_OPERANDn_ALPHA`.
    pub op_alpha: [Operand; 3],
    /// `GL_RGB_SCALE` (1, 2 or 4).
    pub rgb_scale: f32,
    /// `GL_ALPHA_SCALE` (1, 2 or 4).
    pub alpha_scale: f32,
}

impl Default for Combine {
    fn default() -> Self {
        use CombineSrc::*;
        Self {
            rgb: CombineFn::Modulate,
            alpha: CombineFn::Modulate,
            src_rgb: [Texture, Previous, Constant],
            src_alpha: [Texture, Previous, Constant],
            op_rgb: [Operand::SrcColor, Operand::SrcColor, Operand::SrcAlpha],
            op_alpha: [Operand::SrcAlpha; 3],
            rgb_scale: 1.0,
            alpha_scale: 1.0,
        }
    }
}

gl_enum! {
    /// `GL_TEXTURE_GEN_MODE`.
    pub enum TexGenMode {
        /// Plane equation in object coordinates.
        ObjectLinear = gl::OBJECT_LINEAR,
        /// Plane equation in eye coordinates (the default).
        EyeLinear = gl::EYE_LINEAR,
        /// Sphere map (s and t only).
        SphereMap = gl::SPHERE_MAP,
        /// Eye-space reflection vector (s, t, r).
        ReflectionMap = gl::REFLECTION_MAP,
        /// Eye-space normal (s, t, r).
        NormalMap = gl::NORMAL_MAP,
    }
}

/// Coordinate generation for one of s, t, r, q.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TexGen {
    /// `GL_TEXTURE_GEN_*` enabled.
    pub enabled: bool,
    /// The mode.
    pub mode: TexGenMode,
    /// `GL_OBJECT_PLANE`.
    pub object_plane: [f32; 4],
    /// `GL_EYE_PLANE` in eye coordinates (transformed by the inverse modelview at the call).
    pub eye_plane: [f32; 4],
}

/// Fixed-function state of one texture unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FixedUnit {
    /// `GL_TEXTURE_1D`, `_2D`, `_3D`, `_CUBE_MAP`, `_RECTANGLE` enables, by target index.
    pub enabled: [bool; 5],
    /// `GL_TEXTURE_ENV_MODE`.
    pub env_mode: EnvMode,
    /// `GL_TEXTURE_ENV_COLOR`, clamped to [0, 1].
    pub env_color: [f32; 4],
    /// `GL_COMBINE` state.
    pub combine: Combine,
    /// `GL_TEXTURE_FILTER_CONTROL` / `GL_TEXTURE_LOD_BIAS`.
    pub lod_bias: f32,
    /// `GL_COORD_REPLACE` (point sprites).
    pub coord_replace: bool,
    /// s, t, r, q generation.
    pub texgen: [TexGen; 4],
}

impl Default for FixedUnit {
    fn default() -> Self {
        let gen = |i: usize| {
            let mut plane = [0.0; 4];
            if i < 2 {
                plane[i] = 1.0;
            }
            TexGen {
                enabled: false,
                mode: TexGenMode::EyeLinear,
                object_plane: plane,
                eye_plane: plane,
            }
        };
        Self {
            enabled: [false; 5],
            env_mode: EnvMode::Modulate,
            env_color: [0.0; 4],
            combine: Combine::default(),
            lod_bias: 0.0,
            coord_replace: false,
            texgen: std::array::from_fn(gen),
        }
    }
}

fn clamp01(v: f32) -> f32 {
    if v >= 1.0 {
        1.0
    } else if v > 0.0 {
        v
    } else {
        0.0
    }
}

/// An enumerant passed as a float parameter.
fn as_enum(v: f32) -> Option<GLenum> {
    (v >= 0.0 && v.fract() == 0.0 && v <= u32::MAX as f32).then_some(v as GLenum)
}

impl FixedUnit {
    fn set_env(&mut self, pname: GLenum, v: &[f32]) -> Result<(), GlError> {
        let need = if pname == gl::TEXTURE_ENV_COLOR { 4 } else { 1 };
        if v.len() < need {
            return Err(GlError::InvalidValue);
        }
        let e = as_enum(v[0]);
        let c = &mut self.combine;
        let idx = |base: GLenum| (pname - base) as usize;
        match pname {
            gl::TEXTURE_ENV_MODE => {
                self.env_mode = e.and_then(EnvMode::from_gl).ok_or(GlError::InvalidEnum)?
            }
            gl::TEXTURE_ENV_COLOR => self.env_color = [v[0], v[1], v[2], v[3]].map(clamp01),
            gl::COMBINE_RGB => {
                c.rgb = e.and_then(CombineFn::from_gl).ok_or(GlError::InvalidEnum)?
            }
            gl::COMBINE_ALPHA => {
                let f = e.and_then(CombineFn::from_gl).ok_or(GlError::InvalidEnum)?;
                if matches!(f, CombineFn::Dot3Rgb | CombineFn::Dot3Rgba) {
                    return Err(GlError::InvalidEnum);
                }
                c.alpha = f;
            }
            gl::SRC0_RGB..=gl::SRC2_RGB => {
                c.src_rgb[idx(gl::SRC0_RGB)] = e
                    .and_then(CombineSrc::from_gl)
                    .ok_or(GlError::InvalidEnum)?
            }
            gl::SRC0_ALPHA..=gl::SRC2_ALPHA => {
                c.src_alpha[idx(gl::SRC0_ALPHA)] = e
                    .and_then(CombineSrc::from_gl)
                    .ok_or(GlError::InvalidEnum)?
            }
            gl::OPERAND0_RGB..=gl::OPERAND2_RGB => {
                c.op_rgb[idx(gl::OPERAND0_RGB)] =
                    e.and_then(Operand::from_gl).ok_or(GlError::InvalidEnum)?
            }
            gl::OPERAND0_ALPHA..=gl::OPERAND2_ALPHA => {
                let op = e.and_then(Operand::from_gl).ok_or(GlError::InvalidEnum)?;
                if matches!(op, Operand::SrcColor | Operand::OneMinusSrcColor) {
                    return Err(GlError::InvalidEnum);
                }
                c.op_alpha[idx(gl::OPERAND0_ALPHA)] = op;
            }
            gl::RGB_SCALE | gl::ALPHA_SCALE => {
                if ![1.0, 2.0, 4.0].contains(&v[0]) {
                    return Err(GlError::InvalidValue);
                }
                if pname == gl::RGB_SCALE {
                    c.rgb_scale = v[0];
                } else {
                    c.alpha_scale = v[0];
                }
            }
            _ => return Err(GlError::InvalidEnum),
        }
        Ok(())
    }

    fn get_env(&self, pname: GLenum) -> Result<Vec<f32>, GlError> {
        let c = &self.combine;
        let en = |e: GLenum| vec![e as f32];
        let idx = |base: GLenum| (pname - base) as usize;
        Ok(match pname {
            gl::TEXTURE_ENV_MODE => en(self.env_mode.to_gl()),
            gl::TEXTURE_ENV_COLOR => self.env_color.to_vec(),
            gl::COMBINE_RGB => en(c.rgb.to_gl()),
            gl::COMBINE_ALPHA => en(c.alpha.to_gl()),
            gl::SRC0_RGB..=gl::SRC2_RGB => en(c.src_rgb[idx(gl::SRC0_RGB)].to_gl()),
            gl::SRC0_ALPHA..=gl::SRC2_ALPHA => en(c.src_alpha[idx(gl::SRC0_ALPHA)].to_gl()),
            gl::OPERAND0_RGB..=gl::OPERAND2_RGB => en(c.op_rgb[idx(gl::OPERAND0_RGB)].to_gl()),
            gl::OPERAND0_ALPHA..=gl::OPERAND2_ALPHA => {
                en(c.op_alpha[idx(gl::OPERAND0_ALPHA)].to_gl())
            }
            gl::RGB_SCALE => vec![c.rgb_scale],
            gl::ALPHA_SCALE => vec![c.alpha_scale],
            _ => return Err(GlError::InvalidEnum),
        })
    }
}

impl Textures {
    /// The fixed-function unit of the active texture unit; `GL_INVALID_OPERATION` above
    /// `GL_MAX_TEXTURE_UNITS`.
    pub(crate) fn fixed_unit_mut(&mut self) -> Result<&mut FixedUnit, GlError> {
        let a = self.active_unit();
        self.fixed.get_mut(a).ok_or(GlError::InvalidOperation)
    }

    fn fixed_unit(&self) -> Result<&FixedUnit, GlError> {
        self.fixed
            .get(self.active_unit())
            .ok_or(GlError::InvalidOperation)
    }
}

/// The index of s, t, r, q.
fn coord_index(coord: GLenum) -> Option<usize> {
    match coord {
        gl::S => Some(0),
        gl::T => Some(1),
        gl::R => Some(2),
        gl::Q => Some(3),
        _ => None,
    }
}

impl Context {
    /// `glTexEnvf` (enumerant values passed numerically).
    pub fn tex_env_f(&mut self, target: GLenum, pname: GLenum, param: GLfloat) {
        compiled!(self, move |c| c.tex_env_f(target, pname, param));
        if pname == gl::TEXTURE_ENV_COLOR {
            return self.record(GlError::InvalidEnum);
        }
        self.tex_env_fv(target, pname, &[param]);
    }

    /// `glTexEnvfv`: targets `GL_TEXTURE_ENV`, `GL_TEXTURE_FILTER_CONTROL`
    /// (`GL_TEXTURE_LOD_BIAS`) and `GL_POINT_SPRITE` (`GL_COORD_REPLACE`).
    pub fn tex_env_fv(&mut self, target: GLenum, pname: GLenum, params: &[GLfloat]) {
        compiled!(self, {
            let params = params.to_vec();
            move |c| c.tex_env_fv(target, pname, &params)
        });
        if !self.check_outside_begin_end() {
            return;
        }
        let r = (|| {
            let unit = self.textures.fixed_unit_mut()?;
            match target {
                gl::TEXTURE_ENV => unit.set_env(pname, params),
                gl::TEXTURE_FILTER_CONTROL if pname == gl::TEXTURE_LOD_BIAS => {
                    unit.lod_bias = *params.first().ok_or(GlError::InvalidValue)?;
                    Ok(())
                }
                gl::POINT_SPRITE if pname == gl::COORD_REPLACE => {
                    unit.coord_replace = *params.first().ok_or(GlError::InvalidValue)? != 0.0;
                    Ok(())
                }
                _ => Err(GlError::InvalidEnum),
            }
        })();
        match r {
            Ok(()) => self.bump(Group::TexEnv),
            Err(e) => self.record(e),
        }
    }

    /// `glTexEnvi`.
    pub fn tex_env_i(&mut self, target: GLenum, pname: GLenum, param: GLint) {
        compiled!(self, move |c| c.tex_env_i(target, pname, param));
        self.tex_env_f(target, pname, param as f32);
    }

    /// `glTexEnviv` (the colour by GL's signed-integer rule).
    pub fn tex_env_iv(&mut self, target: GLenum, pname: GLenum, params: &[GLint]) {
        compiled!(self, {
            let params = params.to_vec();
            move |c| c.tex_env_iv(target, pname, &params)
        });
        let f: Vec<f32> = params
            .iter()
            .take(4)
            .map(|&v| {
                if pname == gl::TEXTURE_ENV_COLOR {
                    crate::fixed_state::lighting::int_to_float(v)
                } else {
                    v as f32
                }
            })
            .collect();
        self.tex_env_fv(target, pname, &f);
    }

    /// `glGetTexEnvfv`; empty on error.
    pub fn get_tex_env_fv(&mut self, target: GLenum, pname: GLenum) -> Vec<GLfloat> {
        let r = self
            .textures
            .fixed_unit()
            .and_then(|u| match (target, pname) {
                (gl::TEXTURE_ENV, _) => u.get_env(pname),
                (gl::TEXTURE_FILTER_CONTROL, gl::TEXTURE_LOD_BIAS) => Ok(vec![u.lod_bias]),
                (gl::POINT_SPRITE, gl::COORD_REPLACE) => Ok(vec![u.coord_replace as u8 as f32]),
                _ => Err(GlError::InvalidEnum),
            });
        r.unwrap_or_else(|e| {
            self.record(e);
            Vec::new()
        })
    }

    /// `glTexGenf`: `GL_TEXTURE_GEN_MODE` only.
    pub fn tex_gen_f(&mut self, coord: GLenum, pname: GLenum, param: GLfloat) {
        compiled!(self, move |c| c.tex_gen_f(coord, pname, param));
        if pname != gl::TEXTURE_GEN_MODE {
            return self.record(GlError::InvalidEnum);
        }
        self.tex_gen_fv(coord, pname, &[param]);
    }

    /// `glTexGenfv`. `GL_EYE_PLANE` is transformed by the inverse of the current modelview
    /// matrix now; `GL_SPHERE_MAP` is only for s and t, the cube-map modes not for q.
    pub fn tex_gen_fv(&mut self, coord: GLenum, pname: GLenum, params: &[GLfloat]) {
        compiled!(self, {
            let params = params.to_vec();
            move |c| c.tex_gen_fv(coord, pname, &params)
        });
        if !self.check_outside_begin_end() {
            return;
        }
        let Some(c) = coord_index(coord) else {
            return self.record(GlError::InvalidEnum);
        };
        let need = if pname == gl::TEXTURE_GEN_MODE { 1 } else { 4 };
        if params.len() < need {
            return self.record(GlError::InvalidValue);
        }
        let plane = || [params[0], params[1], params[2], params[3]];
        let inv = match pname {
            gl::EYE_PLANE => Some(*self.transform.modelview.top_mut().inverse()),
            _ => None,
        };
        let unit = match self.textures.fixed_unit_mut() {
            Ok(u) => u,
            Err(e) => return self.record(e),
        };
        let g = &mut unit.texgen[c];
        match pname {
            gl::TEXTURE_GEN_MODE => {
                let mode = as_enum(params[0]).and_then(TexGenMode::from_gl);
                match mode {
                    Some(TexGenMode::SphereMap) if c >= 2 => {
                        return self.record(GlError::InvalidEnum)
                    }
                    Some(TexGenMode::ReflectionMap | TexGenMode::NormalMap) if c == 3 => {
                        return self.record(GlError::InvalidEnum)
                    }
                    Some(m) => g.mode = m,
                    None => return self.record(GlError::InvalidEnum),
                }
            }
            gl::OBJECT_PLANE => g.object_plane = plane(),
            gl::EYE_PLANE => {
                if let Some(inv) = inv {
                    g.eye_plane = transform_plane(plane(), &inv);
                }
            }
            _ => return self.record(GlError::InvalidEnum),
        }
        self.bump(Group::TexGen);
    }

    /// `glTexGeni`.
    pub fn tex_gen_i(&mut self, coord: GLenum, pname: GLenum, param: GLint) {
        compiled!(self, move |c| c.tex_gen_i(coord, pname, param));
        self.tex_gen_f(coord, pname, param as f32);
    }

    /// `glTexGeniv`.
    pub fn tex_gen_iv(&mut self, coord: GLenum, pname: GLenum, params: &[GLint]) {
        compiled!(self, {
            let params = params.to_vec();
            move |c| c.tex_gen_iv(coord, pname, &params)
        });
        let f: Vec<f32> = params.iter().take(4).map(|&v| v as f32).collect();
        self.tex_gen_fv(coord, pname, &f);
    }

    /// `glTexGendv`.
    pub fn tex_gen_dv(&mut self, coord: GLenum, pname: GLenum, params: &[GLdouble]) {
        compiled!(self, {
            let params = params.to_vec();
            move |c| c.tex_gen_dv(coord, pname, &params)
        });
        let f: Vec<f32> = params.iter().take(4).map(|&v| v as f32).collect();
        self.tex_gen_fv(coord, pname, &f);
    }

    /// `glGetTexGenfv`; empty on error.
    pub fn get_tex_gen_fv(&mut self, coord: GLenum, pname: GLenum) -> Vec<GLfloat> {
        let r = coord_index(coord)
            .ok_or(GlError::InvalidEnum)
            .and_then(|c| Ok((c, self.textures.fixed_unit()?)))
            .and_then(|(c, u)| {
                let g = &u.texgen[c];
                match pname {
                    gl::TEXTURE_GEN_MODE => Ok(vec![g.mode.to_gl() as f32]),
                    gl::OBJECT_PLANE => Ok(g.object_plane.to_vec()),
                    gl::EYE_PLANE => Ok(g.eye_plane.to_vec()),
                    _ => Err(GlError::InvalidEnum),
                }
            });
        r.unwrap_or_else(|e| {
            self.record(e);
            Vec::new()
        })
    }
}
