//! Lights, materials, the light model and colour material (OpenGL 2.1 section 2.14).
//!
//! Positions and spot directions are stored in eye coordinates, transformed by the modelview
//! matrix current at the `glLight` call, as GL requires; the half vector and the cosine of the
//! cutoff are computed at the call too, with Mesa's arithmetic, because that is what the
//! built-in uniforms `gl_LightSource[i].halfVector` and `.spotCosCutoff` expose.

use crate::context::Context;
use crate::error::GlError;
use crate::fixed_state::Group;
use crate::gl::{self, GLenum, GLfloat, GLint};
use crate::lists::{compiled, compiled_in_begin};
use crate::macros::gl_enum;
use crate::math::{normalize3, transform_direction, transform_point};
use tessera_glsl::uniform_state::limits::MAX_LIGHTS;

/// Largest `GL_SPOT_EXPONENT` and `GL_SHININESS`.
pub const MAX_SPOT_EXPONENT: f32 = 128.0;
/// See [`MAX_SPOT_EXPONENT`].
pub const MAX_SHININESS: f32 = 128.0;

/// One light source, in eye coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    /// `GL_LIGHTi` enabled.
    pub enabled: bool,
    /// `GL_AMBIENT`.
    pub ambient: [f32; 4],
    /// `GL_DIFFUSE`.
    pub diffuse: [f32; 4],
    /// `GL_SPECULAR`.
    pub specular: [f32; 4],
    /// `GL_POSITION` in eye coordinates; w = 0 for a directional light.
    pub position: [f32; 4],
    /// Mesa's infinite-viewer half vector, `normalize(normalize(P.xyz) + (0, 0, 1))`, w = 1
    /// (also for positional lights: it is what `gl_LightSource[i].halfVector` holds).
    pub half_vector: [f32; 4],
    /// `GL_SPOT_DIRECTION` in eye coordinates (not normalised).
    pub spot_direction: [f32; 3],
    /// `GL_SPOT_EXPONENT`.
    pub spot_exponent: f32,
    /// `GL_SPOT_CUTOFF` in degrees (180 = not a spot light).
    pub spot_cutoff: f32,
    /// `max(cos(spot_cutoff), 0)`.
    pub spot_cos_cutoff: f32,
    /// Constant, linear and quadratic attenuation.
    pub attenuation: [f32; 3],
}

impl Light {
    fn new(index: u32) -> Self {
        let bright = if index == 0 {
            [1.0; 4]
        } else {
            [0.0, 0.0, 0.0, 1.0]
        };
        let mut l = Self {
            enabled: false,
            ambient: [0.0, 0.0, 0.0, 1.0],
            diffuse: bright,
            specular: bright,
            position: [0.0; 4],
            half_vector: [0.0; 4],
            spot_direction: [0.0, 0.0, -1.0],
            spot_exponent: 0.0,
            spot_cutoff: 180.0,
            spot_cos_cutoff: 0.0,
            attenuation: [1.0, 0.0, 0.0],
        };
        l.set_position([0.0, 0.0, 1.0, 0.0]);
        l.set_cutoff(180.0);
        l
    }

    fn set_position(&mut self, p: [f32; 4]) {
        self.position = p;
        let mut h = [p[0], p[1], p[2]];
        normalize3(&mut h);
        h[2] += 1.0;
        normalize3(&mut h);
        self.half_vector = [h[0], h[1], h[2], 1.0];
    }

    fn set_cutoff(&mut self, degrees: f32) {
        self.spot_cutoff = degrees;
        // In double precision, rounded to float, as the rotation angles (see `math::Matrix::rotate`).
        let rad = degrees as f64 * std::f64::consts::PI / 180.0;
        self.spot_cos_cutoff = (rad.cos() as f32).max(0.0);
    }

    /// Whether the light is positional (w != 0).
    pub fn is_positional(&self) -> bool {
        self.position[3] != 0.0
    }

    /// Whether the light is a spot light (cutoff != 180).
    pub fn is_spot(&self) -> bool {
        self.spot_cutoff != 180.0
    }
}

/// Material parameters of one face.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// `GL_EMISSION`.
    pub emission: [f32; 4],
    /// `GL_AMBIENT`.
    pub ambient: [f32; 4],
    /// `GL_DIFFUSE`.
    pub diffuse: [f32; 4],
    /// `GL_SPECULAR`.
    pub specular: [f32; 4],
    /// `GL_SHININESS`.
    pub shininess: f32,
}

impl Default for Material {
    fn default() -> Self {
        Self {
            emission: [0.0, 0.0, 0.0, 1.0],
            ambient: [0.2, 0.2, 0.2, 1.0],
            diffuse: [0.8, 0.8, 0.8, 1.0],
            specular: [0.0, 0.0, 0.0, 1.0],
            shininess: 0.0,
        }
    }
}

gl_enum! {
    /// Which material colours track the current colour under `GL_COLOR_MATERIAL`.
    pub enum ColorMaterialMode {
        /// Emission.
        Emission = gl::EMISSION,
        /// Ambient.
        Ambient = gl::AMBIENT,
        /// Diffuse.
        Diffuse = gl::DIFFUSE,
        /// Specular.
        Specular = gl::SPECULAR,
        /// Ambient and diffuse (the default).
        AmbientAndDiffuse = gl::AMBIENT_AND_DIFFUSE,
    }
}

/// A material face selection as a pair of flags (front, back).
pub(crate) fn material_faces(face: GLenum) -> Option<[bool; 2]> {
    match face {
        gl::FRONT => Some([true, false]),
        gl::BACK => Some([false, true]),
        gl::FRONT_AND_BACK => Some([true, true]),
        _ => None,
    }
}

/// The lighting state.
#[derive(Clone, Debug, PartialEq)]
pub struct Lighting {
    /// `GL_LIGHTING`.
    pub enabled: bool,
    /// The lights.
    pub lights: [Light; MAX_LIGHTS as usize],
    /// `GL_LIGHT_MODEL_AMBIENT`.
    pub model_ambient: [f32; 4],
    /// `GL_LIGHT_MODEL_LOCAL_VIEWER`.
    pub local_viewer: bool,
    /// `GL_LIGHT_MODEL_TWO_SIDE`.
    pub two_side: bool,
    /// `GL_LIGHT_MODEL_COLOR_CONTROL` is `GL_SEPARATE_SPECULAR_COLOR`.
    pub separate_specular: bool,
    /// Front and back materials.
    pub material: [Material; 2],
    /// `GL_COLOR_MATERIAL`.
    pub color_material: bool,
    /// `glColorMaterial` faces (front, back).
    pub color_material_faces: [bool; 2],
    /// `glColorMaterial` mode.
    pub color_material_mode: ColorMaterialMode,
    /// `GL_NORMALIZE`.
    pub normalize: bool,
    /// `GL_RESCALE_NORMAL`.
    pub rescale_normal: bool,
}

impl Default for Lighting {
    fn default() -> Self {
        Self {
            enabled: false,
            lights: std::array::from_fn(|i| Light::new(i as u32)),
            model_ambient: [0.2, 0.2, 0.2, 1.0],
            local_viewer: false,
            two_side: false,
            separate_specular: false,
            material: [Material::default(); 2],
            color_material: false,
            color_material_faces: [true, true],
            color_material_mode: ColorMaterialMode::AmbientAndDiffuse,
            normalize: false,
            rescale_normal: false,
        }
    }
}

impl Lighting {
    /// Copies `color` into the material colours `glColorMaterial` selects.
    pub(crate) fn apply_color_material(&mut self, color: [f32; 4]) {
        for (face, on) in self.color_material_faces.into_iter().enumerate() {
            if !on {
                continue;
            }
            let m = &mut self.material[face];
            match self.color_material_mode {
                ColorMaterialMode::Emission => m.emission = color,
                ColorMaterialMode::Ambient => m.ambient = color,
                ColorMaterialMode::Diffuse => m.diffuse = color,
                ColorMaterialMode::Specular => m.specular = color,
                ColorMaterialMode::AmbientAndDiffuse => {
                    m.ambient = color;
                    m.diffuse = color;
                }
            }
        }
    }

    /// Whether `GL_COLOR_MATERIAL` currently overrides material parameter `pname` of `face`
    /// (0 front, 1 back); Mesa ignores `glMaterial` for those.
    fn tracked(&self, face: usize, pname: GLenum) -> bool {
        if !self.color_material || !self.color_material_faces[face] {
            return false;
        }
        use ColorMaterialMode::*;
        matches!(
            (self.color_material_mode, pname),
            (Emission, gl::EMISSION)
                | (Ambient, gl::AMBIENT)
                | (Diffuse, gl::DIFFUSE)
                | (Specular, gl::SPECULAR)
                | (AmbientAndDiffuse, gl::AMBIENT | gl::DIFFUSE)
        )
    }
}

/// GL 2.1 table 2.9: a signed integer colour component to [-1, 1].
pub(crate) fn int_to_float(i: i32) -> f32 {
    ((2.0 * i as f64 + 1.0) / 4294967295.0) as f32
}

/// The number of values a light parameter takes.
fn light_param_len(pname: GLenum) -> Option<usize> {
    match pname {
        gl::AMBIENT | gl::DIFFUSE | gl::SPECULAR | gl::POSITION => Some(4),
        gl::SPOT_DIRECTION => Some(3),
        gl::SPOT_EXPONENT
        | gl::SPOT_CUTOFF
        | gl::CONSTANT_ATTENUATION
        | gl::LINEAR_ATTENUATION
        | gl::QUADRATIC_ATTENUATION => Some(1),
        _ => None,
    }
}

impl Context {
    fn light_index(light: GLenum) -> Option<usize> {
        let i = light.wrapping_sub(gl::LIGHT0);
        (i < MAX_LIGHTS).then_some(i as usize)
    }

    /// `glLightf`: the scalar parameters only (`GL_INVALID_ENUM` for the vector ones).
    pub fn light_f(&mut self, light: GLenum, pname: GLenum, param: GLfloat) {
        compiled!(self, move |c| c.light_f(light, pname, param));
        if light_param_len(pname).is_some_and(|n| n > 1) {
            return self.record(GlError::InvalidEnum);
        }
        self.light_fv(light, pname, &[param]);
    }

    /// `glLightfv`. `GL_POSITION` is transformed by the current modelview matrix and
    /// `GL_SPOT_DIRECTION` by its upper 3x3, now.
    pub fn light_fv(&mut self, light: GLenum, pname: GLenum, params: &[GLfloat]) {
        compiled!(self, {
            let params = params.to_vec();
            move |c| c.light_fv(light, pname, &params)
        });
        if !self.check_outside_begin_end() {
            return;
        }
        let (Some(i), Some(n)) = (Self::light_index(light), light_param_len(pname)) else {
            return self.record(GlError::InvalidEnum);
        };
        if params.len() < n {
            return self.record(GlError::InvalidValue);
        }
        let v = params[0];
        match pname {
            gl::SPOT_EXPONENT if !(0.0..=MAX_SPOT_EXPONENT).contains(&v) => {
                return self.record(GlError::InvalidValue)
            }
            gl::SPOT_CUTOFF if !((0.0..=90.0).contains(&v) || v == 180.0) => {
                return self.record(GlError::InvalidValue)
            }
            gl::CONSTANT_ATTENUATION | gl::LINEAR_ATTENUATION | gl::QUADRATIC_ATTENUATION
                if !(v >= 0.0) =>
            {
                return self.record(GlError::InvalidValue)
            }
            _ => {}
        }
        let four = |p: &[f32]| [p[0], p[1], p[2], p.get(3).copied().unwrap_or(0.0)];
        let mv = *self.transform.modelview().cols();
        let l = &mut self.lighting.lights[i];
        match pname {
            gl::AMBIENT => l.ambient = four(params),
            gl::DIFFUSE => l.diffuse = four(params),
            gl::SPECULAR => l.specular = four(params),
            gl::POSITION => l.set_position(transform_point(&mv, four(params))),
            gl::SPOT_DIRECTION => {
                l.spot_direction = transform_direction(&mv, [params[0], params[1], params[2]])
            }
            gl::SPOT_EXPONENT => l.spot_exponent = v,
            gl::SPOT_CUTOFF => l.set_cutoff(v),
            gl::CONSTANT_ATTENUATION => l.attenuation[0] = v,
            gl::LINEAR_ATTENUATION => l.attenuation[1] = v,
            _ => l.attenuation[2] = v,
        }
        self.bump(Group::Lights);
    }

    /// `glLighti`.
    pub fn light_i(&mut self, light: GLenum, pname: GLenum, param: GLint) {
        compiled!(self, move |c| c.light_i(light, pname, param));
        self.light_f(light, pname, param as f32);
    }

    /// `glLightiv`: colours are converted per GL's signed-integer rule, the rest as numbers.
    pub fn light_iv(&mut self, light: GLenum, pname: GLenum, params: &[GLint]) {
        compiled!(self, {
            let params = params.to_vec();
            move |c| c.light_iv(light, pname, &params)
        });
        let mut f = [0.0f32; 4];
        let n = params.len().min(4);
        for (d, &s) in f.iter_mut().zip(&params[..n]) {
            *d = match pname {
                gl::AMBIENT | gl::DIFFUSE | gl::SPECULAR => int_to_float(s),
                _ => s as f32,
            };
        }
        self.light_fv(light, pname, &f[..n]);
    }

    /// `glGetLightfv`: the stored (eye-space) values; empty on error.
    pub fn get_light_fv(&mut self, light: GLenum, pname: GLenum) -> Vec<GLfloat> {
        let Some(i) = Self::light_index(light) else {
            self.record(GlError::InvalidEnum);
            return Vec::new();
        };
        let l = &self.lighting.lights[i];
        match pname {
            gl::AMBIENT => l.ambient.to_vec(),
            gl::DIFFUSE => l.diffuse.to_vec(),
            gl::SPECULAR => l.specular.to_vec(),
            gl::POSITION => l.position.to_vec(),
            gl::SPOT_DIRECTION => l.spot_direction.to_vec(),
            gl::SPOT_EXPONENT => vec![l.spot_exponent],
            gl::SPOT_CUTOFF => vec![l.spot_cutoff],
            gl::CONSTANT_ATTENUATION => vec![l.attenuation[0]],
            gl::LINEAR_ATTENUATION => vec![l.attenuation[1]],
            gl::QUADRATIC_ATTENUATION => vec![l.attenuation[2]],
            _ => {
                self.record(GlError::InvalidEnum);
                Vec::new()
            }
        }
    }

    /// `glLightModelf`.
    pub fn light_model_f(&mut self, pname: GLenum, param: GLfloat) {
        compiled!(self, move |c| c.light_model_f(pname, param));
        if pname == gl::LIGHT_MODEL_AMBIENT {
            return self.record(GlError::InvalidEnum);
        }
        self.light_model_fv(pname, &[param]);
    }

    /// `glLightModelfv`.
    pub fn light_model_fv(&mut self, pname: GLenum, params: &[GLfloat]) {
        compiled!(self, {
            let params = params.to_vec();
            move |c| c.light_model_fv(pname, &params)
        });
        if !self.check_outside_begin_end() {
            return;
        }
        let need = if pname == gl::LIGHT_MODEL_AMBIENT {
            4
        } else {
            1
        };
        if params.len() < need {
            return self.record(GlError::InvalidValue);
        }
        let lm = &mut self.lighting;
        match pname {
            gl::LIGHT_MODEL_AMBIENT => {
                lm.model_ambient = [params[0], params[1], params[2], params[3]];
                self.bump(Group::LightModel);
            }
            gl::LIGHT_MODEL_LOCAL_VIEWER => lm.local_viewer = params[0] != 0.0,
            gl::LIGHT_MODEL_TWO_SIDE => lm.two_side = params[0] != 0.0,
            gl::LIGHT_MODEL_COLOR_CONTROL => {
                let v = params[0];
                if v == gl::SINGLE_COLOR as f32 {
                    lm.separate_specular = false;
                } else if v == gl::SEPARATE_SPECULAR_COLOR as f32 {
                    lm.separate_specular = true;
                } else {
                    self.record(GlError::InvalidEnum);
                }
            }
            _ => self.record(GlError::InvalidEnum),
        }
    }

    /// `glLightModeli`.
    pub fn light_model_i(&mut self, pname: GLenum, param: GLint) {
        compiled!(self, move |c| c.light_model_i(pname, param));
        self.light_model_f(pname, param as f32);
    }

    /// `glLightModeliv`.
    pub fn light_model_iv(&mut self, pname: GLenum, params: &[GLint]) {
        compiled!(self, {
            let params = params.to_vec();
            move |c| c.light_model_iv(pname, &params)
        });
        let f: Vec<f32> = params
            .iter()
            .take(4)
            .map(|&v| {
                if pname == gl::LIGHT_MODEL_AMBIENT {
                    int_to_float(v)
                } else {
                    v as f32
                }
            })
            .collect();
        self.light_model_fv(pname, &f);
    }

    /// `glMaterialf`: `GL_SHININESS` only.
    pub fn material_f(&mut self, face: GLenum, pname: GLenum, param: GLfloat) {
        compiled_in_begin!(self, move |c| c.material_f(face, pname, param));
        if pname != gl::SHININESS {
            return self.record(GlError::InvalidEnum);
        }
        self.material_fv(face, pname, &[param]);
    }

    /// `glMaterialfv` (allowed between `glBegin` and `glEnd`). Parameters that
    /// `GL_COLOR_MATERIAL` currently tracks are left alone, as in Mesa.
    pub fn material_fv(&mut self, face: GLenum, pname: GLenum, params: &[GLfloat]) {
        compiled_in_begin!(self, {
            let params = params.to_vec();
            move |c| c.material_fv(face, pname, &params)
        });
        let Some(faces) = material_faces(face) else {
            return self.record(GlError::InvalidEnum);
        };
        let need = match pname {
            gl::AMBIENT | gl::DIFFUSE | gl::SPECULAR | gl::EMISSION | gl::AMBIENT_AND_DIFFUSE => 4,
            gl::SHININESS => 1,
            gl::COLOR_INDEXES => 3,
            _ => return self.record(GlError::InvalidEnum),
        };
        if params.len() < need {
            return self.record(GlError::InvalidValue);
        }
        if pname == gl::SHININESS && !(0.0..=MAX_SHININESS).contains(&params[0]) {
            return self.record(GlError::InvalidValue);
        }
        if pname == gl::COLOR_INDEXES {
            // Colour-index lighting does not exist in an RGBA-only implementation.
            return;
        }
        // Only the colour parameters (checked to have 4 values) read `c`.
        let c = match params {
            [r, g, b, a, ..] => [*r, *g, *b, *a],
            _ => [0.0; 4],
        };
        for f in (0..2).filter(|&f| faces[f]) {
            let set_amb = matches!(pname, gl::AMBIENT | gl::AMBIENT_AND_DIFFUSE)
                && !self.lighting.tracked(f, gl::AMBIENT);
            let set_dif = matches!(pname, gl::DIFFUSE | gl::AMBIENT_AND_DIFFUSE)
                && !self.lighting.tracked(f, gl::DIFFUSE);
            let set_other = !self.lighting.tracked(f, pname);
            let m = &mut self.lighting.material[f];
            match pname {
                gl::AMBIENT | gl::DIFFUSE | gl::AMBIENT_AND_DIFFUSE => {
                    if set_amb {
                        m.ambient = c;
                    }
                    if set_dif {
                        m.diffuse = c;
                    }
                }
                gl::SPECULAR if set_other => m.specular = c,
                gl::EMISSION if set_other => m.emission = c,
                gl::SHININESS => m.shininess = params[0],
                _ => {}
            }
        }
        self.bump(Group::Material);
    }

    /// `glMateriali`.
    pub fn material_i(&mut self, face: GLenum, pname: GLenum, param: GLint) {
        compiled_in_begin!(self, move |c| c.material_i(face, pname, param));
        self.material_f(face, pname, param as f32);
    }

    /// `glMaterialiv`.
    pub fn material_iv(&mut self, face: GLenum, pname: GLenum, params: &[GLint]) {
        compiled_in_begin!(self, {
            let params = params.to_vec();
            move |c| c.material_iv(face, pname, &params)
        });
        let f: Vec<f32> = params
            .iter()
            .take(4)
            .map(|&v| match pname {
                gl::SHININESS | gl::COLOR_INDEXES => v as f32,
                _ => int_to_float(v),
            })
            .collect();
        self.material_fv(face, pname, &f);
    }

    /// `glGetMaterialfv` (`GL_FRONT` or `GL_BACK`); empty on error.
    pub fn get_material_fv(&mut self, face: GLenum, pname: GLenum) -> Vec<GLfloat> {
        let f = match face {
            gl::FRONT => 0,
            gl::BACK => 1,
            _ => {
                self.record(GlError::InvalidEnum);
                return Vec::new();
            }
        };
        let m = &self.lighting.material[f];
        match pname {
            gl::AMBIENT => m.ambient.to_vec(),
            gl::DIFFUSE => m.diffuse.to_vec(),
            gl::SPECULAR => m.specular.to_vec(),
            gl::EMISSION => m.emission.to_vec(),
            gl::SHININESS => vec![m.shininess],
            _ => {
                self.record(GlError::InvalidEnum);
                Vec::new()
            }
        }
    }

    /// `glColorMaterial`. While `GL_COLOR_MATERIAL` is enabled the selected material
    /// colours follow the current colour from now on.
    pub fn color_material(&mut self, face: GLenum, mode: GLenum) {
        compiled!(self, move |c| c.color_material(face, mode));
        if !self.check_outside_begin_end() {
            return;
        }
        let (Some(faces), Some(mode)) = (material_faces(face), ColorMaterialMode::from_gl(mode))
        else {
            return self.record(GlError::InvalidEnum);
        };
        self.lighting.color_material_faces = faces;
        self.lighting.color_material_mode = mode;
        self.sync_color_material();
    }

    /// Applies the current colour to the tracked material colours if `GL_COLOR_MATERIAL` is on.
    pub(crate) fn sync_color_material(&mut self) {
        if self.lighting.color_material {
            let c = self.current.color;
            self.lighting.apply_color_material(c);
            self.bump(Group::Material);
        }
    }
}
