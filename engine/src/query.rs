//! State queries (OpenGL 2.1 section 6.1): `glGet{Boolean,Integer,Float,Double}v` with the
//! conversions of section 6.1.2, `glGetString`, and the implementation limits (those that
//! size GLSL's built-ins come from `tessera_glsl::uniform_state::limits`, not repeated here).

use crate::context::Context;
use crate::error::GlError;
use crate::fixed_state::raster::{LINE_WIDTH_RANGE, MAX_VIEWPORT_DIM, POINT_SIZE_RANGE};
use crate::gl::{self, GLboolean, GLdouble, GLenum, GLfloat, GLint};
use crate::math::transpose;
use crate::matrix::{
    MAX_MODELVIEW_STACK_DEPTH, MAX_PROJECTION_STACK_DEPTH, MAX_TEXTURE_STACK_DEPTH,
};
use crate::texture::object::TexTarget;
use crate::texture::{
    MAX_3D_TEXTURE_SIZE, MAX_CUBE_MAP_TEXTURE_SIZE, MAX_RECTANGLE_TEXTURE_SIZE,
    MAX_TEXTURE_LOD_BIAS, MAX_TEXTURE_SIZE,
};
use tessera_glsl::uniform_state::limits;

/// `GL_VERSION`.
pub const VERSION: &str = concat!("2.1 Tessera ", env!("CARGO_PKG_VERSION"));
/// `GL_SHADING_LANGUAGE_VERSION`.
pub const SHADING_LANGUAGE_VERSION: &str = "1.20";
/// `GL_VENDOR`.
pub const VENDOR: &str = "Tessera";
/// `GL_RENDERER`.
pub const RENDERER: &str = "Tessera (CPU rasterizer, Cranelift JIT)";
/// `GL_EXTENSIONS`: the extensions whose API this context implements (most are core in 2.1;
/// listed because applications and piglit `[require]` sections test for the names).
pub const EXTENSIONS: &str = "GL_AMD_shader_trinary_minmax GL_ARB_color_buffer_float GL_ARB_depth_texture GL_ARB_draw_buffers \
GL_ARB_fragment_program GL_ARB_fragment_program_shadow GL_ARB_fragment_shader GL_ARB_framebuffer_object GL_ARB_multitexture GL_ARB_pixel_buffer_object \
GL_ARB_point_parameters GL_ARB_point_sprite GL_ARB_shader_objects GL_ARB_shader_texture_lod \
GL_ARB_shading_language_100 \
GL_ARB_shadow GL_ARB_texture_border_clamp GL_ARB_texture_cube_map GL_ARB_texture_env_add \
GL_ARB_texture_env_combine GL_ARB_texture_env_crossbar GL_ARB_texture_env_dot3 GL_ARB_texture_float \
GL_ARB_texture_mirrored_repeat GL_ARB_texture_non_power_of_two GL_ARB_texture_rectangle \
GL_ARB_transpose_matrix GL_ARB_vertex_buffer_object GL_ARB_vertex_program GL_ARB_vertex_shader GL_EXT_bgra \
GL_EXT_blend_color GL_EXT_blend_equation_separate GL_EXT_blend_func_separate GL_EXT_blend_minmax \
GL_EXT_blend_subtract GL_EXT_fog_coord GL_EXT_framebuffer_blit GL_EXT_framebuffer_multisample \
GL_EXT_framebuffer_object GL_EXT_packed_depth_stencil GL_EXT_pixel_buffer_object GL_EXT_rescale_normal GL_EXT_secondary_color \
GL_EXT_separate_specular_color GL_EXT_stencil_wrap GL_EXT_texture3D GL_EXT_texture_edge_clamp \
GL_EXT_texture_lod_bias GL_SGIS_generate_mipmap GL_SGIS_texture_edge_clamp GL_SGIS_texture_lod";
/// `GL_SUBPIXEL_BITS` of the rasterizer's fixed-point vertex positions.
pub const SUBPIXEL_BITS: i32 = 8;
/// `GL_MAX_ELEMENTS_VERTICES` / `GL_MAX_ELEMENTS_INDICES` (a recommendation, not a limit).
pub const MAX_ELEMENTS: i32 = 1 << 20;

/// A queried value in its natural type, before the conversion the `glGet*` variant asks.
enum Value {
    Bools(Vec<bool>),
    /// Integers and enumerants.
    Ints(Vec<i64>),
    Floats(Vec<f64>),
    /// Colours and other normalised values: mapped linearly to the integer range.
    Normalized(Vec<f64>),
}

/// GL 2.1 section 6.1.2: a normalised float to an integer, `1.0` to the largest integer.
pub(crate) fn float_to_int_color(v: f32) -> GLint {
    (2147483647.0 * v as f64).clamp(i32::MIN as f64, i32::MAX as f64) as GLint
}

fn ints<T: Into<i64> + Copy>(v: &[T]) -> Value {
    Value::Ints(v.iter().map(|&x| x.into()).collect())
}

fn floats(v: &[f32]) -> Value {
    Value::Floats(v.iter().map(|&x| x as f64).collect())
}

fn one(v: impl Into<i64>) -> Value {
    Value::Ints(vec![v.into()])
}

impl Context {
    fn query(&mut self, pname: GLenum) -> Result<Value, GlError> {
        use Value::*;
        if let Some(v) = self.pixel_query(pname) {
            use crate::pixel::PixelValue as P;
            return Ok(match v {
                P::Bool(b) => Bools(vec![b]),
                P::Int(i) => Ints(vec![i]),
                P::Floats(f) => Floats(f),
                P::Color(c) => Normalized(c),
            });
        }
        if let Some(v) = self.render_mode_query(pname) {
            return Ok(Ints(vec![v]));
        }
        if let Some(v) = self.eval_query(pname) {
            return Ok(Floats(v));
        }
        if let Some(v) = self.framebuffer_integer(pname) {
            return Ok(Ints(v));
        }
        let r = &self.raster;
        let e = |v: GLenum| one(v);
        Ok(match pname {
            gl::MAX_LIGHTS => one(limits::MAX_LIGHTS),
            gl::MAX_CLIP_PLANES => one(limits::MAX_CLIP_PLANES),
            gl::MAX_TEXTURE_UNITS => one(limits::MAX_TEXTURE_UNITS),
            gl::MAX_TEXTURE_COORDS => one(limits::MAX_TEXTURE_COORDS),
            gl::MAX_TEXTURE_IMAGE_UNITS => one(limits::MAX_TEXTURE_IMAGE_UNITS),
            gl::MAX_VERTEX_TEXTURE_IMAGE_UNITS => one(limits::MAX_VERTEX_TEXTURE_IMAGE_UNITS),
            gl::MAX_COMBINED_TEXTURE_IMAGE_UNITS => one(limits::MAX_COMBINED_TEXTURE_IMAGE_UNITS),
            gl::MAX_VERTEX_ATTRIBS => one(limits::MAX_VERTEX_ATTRIBS),
            gl::MAX_VERTEX_UNIFORM_COMPONENTS => one(limits::MAX_VERTEX_UNIFORM_COMPONENTS),
            gl::MAX_FRAGMENT_UNIFORM_COMPONENTS => one(limits::MAX_FRAGMENT_UNIFORM_COMPONENTS),
            gl::MAX_VARYING_FLOATS => one(limits::MAX_VARYING_FLOATS),
            gl::MAX_DRAW_BUFFERS => one(limits::MAX_DRAW_BUFFERS),
            gl::MAX_TEXTURE_SIZE => one(MAX_TEXTURE_SIZE),
            gl::MAX_3D_TEXTURE_SIZE => one(MAX_3D_TEXTURE_SIZE),
            gl::MAX_CUBE_MAP_TEXTURE_SIZE => one(MAX_CUBE_MAP_TEXTURE_SIZE),
            gl::MAX_RECTANGLE_TEXTURE_SIZE => one(MAX_RECTANGLE_TEXTURE_SIZE),
            gl::MAX_TEXTURE_LOD_BIAS => floats(&[MAX_TEXTURE_LOD_BIAS]),
            gl::MAX_VIEWPORT_DIMS => ints(&[MAX_VIEWPORT_DIM, MAX_VIEWPORT_DIM]),
            gl::MAX_MODELVIEW_STACK_DEPTH => one(MAX_MODELVIEW_STACK_DEPTH as i64),
            gl::MAX_PROJECTION_STACK_DEPTH => one(MAX_PROJECTION_STACK_DEPTH as i64),
            gl::MAX_TEXTURE_STACK_DEPTH => one(MAX_TEXTURE_STACK_DEPTH as i64),
            gl::MAX_ELEMENTS_VERTICES | gl::MAX_ELEMENTS_INDICES => one(MAX_ELEMENTS),
            gl::SUBPIXEL_BITS => one(SUBPIXEL_BITS),
            gl::POINT_SIZE_RANGE | gl::ALIASED_POINT_SIZE_RANGE => floats(&POINT_SIZE_RANGE),
            gl::LINE_WIDTH_RANGE | gl::ALIASED_LINE_WIDTH_RANGE => floats(&LINE_WIDTH_RANGE),

            gl::VIEWPORT => ints(&r.viewport),
            gl::SCISSOR_BOX => ints(&r.scissor),
            gl::DEPTH_RANGE => Normalized(r.depth_range.to_vec()),
            gl::COLOR_CLEAR_VALUE => Normalized(r.clear_color.iter().map(|&c| c as f64).collect()),
            gl::DEPTH_CLEAR_VALUE => Normalized(vec![r.clear_depth]),
            gl::STENCIL_CLEAR_VALUE => one(r.clear_stencil),
            gl::DEPTH_FUNC => e(r.depth_func.to_gl()),
            gl::DEPTH_WRITEMASK => Bools(vec![r.depth_mask]),
            gl::SAMPLE_COVERAGE_VALUE => floats(&[r.sample_coverage_value]),
            gl::SAMPLE_COVERAGE_INVERT => Bools(vec![r.sample_coverage_invert]),
            gl::COLOR_WRITEMASK => Bools(r.color_mask.to_vec()),
            gl::BLEND_SRC | gl::BLEND_SRC_RGB => e(r.blend_src[0].to_gl()),
            gl::BLEND_DST | gl::BLEND_DST_RGB => e(r.blend_dst[0].to_gl()),
            gl::BLEND_SRC_ALPHA => e(r.blend_src[1].to_gl()),
            gl::BLEND_DST_ALPHA => e(r.blend_dst[1].to_gl()),
            gl::BLEND_EQUATION_RGB => e(r.blend_equation[0].to_gl()),
            gl::BLEND_EQUATION_ALPHA => e(r.blend_equation[1].to_gl()),
            gl::BLEND_COLOR => Normalized(r.blend_color.iter().map(|&c| c as f64).collect()),
            gl::ALPHA_TEST_FUNC => e(r.alpha_func.to_gl()),
            gl::ALPHA_TEST_REF => Normalized(vec![r.alpha_ref as f64]),
            gl::CULL_FACE_MODE => e(r.cull_face.to_gl()),
            gl::FRONT_FACE => e(r.front_face.to_gl()),
            gl::SHADE_MODEL => e(r.shade_model.to_gl()),
            gl::POINT_SIZE => floats(&[r.point.size]),
            gl::POINT_SIZE_MIN => floats(&[r.point.size_min]),
            gl::POINT_SIZE_MAX => floats(&[r.point.size_max]),
            gl::POINT_FADE_THRESHOLD_SIZE => floats(&[r.point.fade_threshold]),
            gl::POINT_DISTANCE_ATTENUATION => floats(&r.point.attenuation),
            gl::POINT_SPRITE_COORD_ORIGIN => e(if r.point.sprite_origin_lower_left {
                gl::LOWER_LEFT
            } else {
                gl::UPPER_LEFT
            }),
            gl::LINE_WIDTH => floats(&[r.line_width]),
            gl::LINE_STIPPLE_PATTERN => one(i32::from(r.line_stipple_pattern)),
            gl::LINE_STIPPLE_REPEAT => one(r.line_stipple_repeat),
            gl::EDGE_FLAG => Bools(vec![self.current.edge_flag]),
            gl::EDGE_FLAG_ARRAY_STRIDE => one(self.arrays.edge_flag.stride),
            gl::POLYGON_MODE => ints(&r.polygon_mode.map(|m| m.to_gl())),
            gl::POLYGON_OFFSET_FACTOR => floats(&[r.offset_factor]),
            gl::POLYGON_OFFSET_UNITS => floats(&[r.offset_units]),
            gl::STENCIL_FUNC => e(r.stencil[0].func.to_gl()),
            gl::STENCIL_REF => one(r.stencil[0].reference),
            gl::STENCIL_VALUE_MASK => one(r.stencil[0].value_mask as i32),
            gl::STENCIL_WRITEMASK => one(r.stencil[0].write_mask as i32),
            gl::STENCIL_FAIL => e(r.stencil[0].fail.to_gl()),
            gl::STENCIL_PASS_DEPTH_FAIL => e(r.stencil[0].depth_fail.to_gl()),
            gl::STENCIL_PASS_DEPTH_PASS => e(r.stencil[0].depth_pass.to_gl()),
            gl::STENCIL_BACK_FUNC => e(r.stencil[1].func.to_gl()),
            gl::STENCIL_BACK_REF => one(r.stencil[1].reference),
            gl::STENCIL_BACK_VALUE_MASK => one(r.stencil[1].value_mask as i32),
            gl::STENCIL_BACK_WRITEMASK => one(r.stencil[1].write_mask as i32),
            gl::STENCIL_BACK_FAIL => e(r.stencil[1].fail.to_gl()),
            gl::STENCIL_BACK_PASS_DEPTH_FAIL => e(r.stencil[1].depth_fail.to_gl()),
            gl::STENCIL_BACK_PASS_DEPTH_PASS => e(r.stencil[1].depth_pass.to_gl()),
            gl::FRAGMENT_SHADER_DERIVATIVE_HINT => e(r.derivative_hint.to_gl()),
            gl::PERSPECTIVE_CORRECTION_HINT => e(self.hints.perspective_correction.to_gl()),
            gl::POINT_SMOOTH_HINT => e(self.hints.point_smooth.to_gl()),
            gl::LINE_SMOOTH_HINT => e(self.hints.line_smooth.to_gl()),
            gl::POLYGON_SMOOTH_HINT => e(self.hints.polygon_smooth.to_gl()),
            gl::FOG_HINT => e(self.hints.fog.to_gl()),
            gl::GENERATE_MIPMAP_HINT => e(self.hints.generate_mipmap.to_gl()),
            gl::TEXTURE_COMPRESSION_HINT => e(self.hints.texture_compression.to_gl()),

            gl::MATRIX_MODE => e(match self.transform.mode {
                crate::matrix::MatrixMode::ModelView => gl::MODELVIEW,
                crate::matrix::MatrixMode::Projection => gl::PROJECTION,
                crate::matrix::MatrixMode::Texture => gl::TEXTURE,
                crate::matrix::MatrixMode::Program(i) => gl::MATRIX0_ARB + GLenum::from(i),
            }),
            gl::CURRENT_MATRIX_ARB => floats(
                self.current_stack_ref()
                    .ok_or(GlError::InvalidOperation)?
                    .top()
                    .cols(),
            ),
            gl::TRANSPOSE_CURRENT_MATRIX_ARB => floats(&transpose(
                self.current_stack_ref()
                    .ok_or(GlError::InvalidOperation)?
                    .top()
                    .cols(),
            )),
            gl::CURRENT_MATRIX_STACK_DEPTH_ARB => one(self
                .current_stack_ref()
                .ok_or(GlError::InvalidOperation)?
                .depth() as i64),
            gl::MAX_PROGRAM_MATRIX_STACK_DEPTH_ARB => {
                one(crate::matrix::MAX_PROGRAM_MATRIX_STACK_DEPTH as i64)
            }
            gl::MODELVIEW_MATRIX => floats(self.transform.modelview.top().cols()),
            gl::PROJECTION_MATRIX => floats(self.transform.projection.top().cols()),
            gl::TEXTURE_MATRIX => floats(self.texture_stack()?.top().cols()),
            gl::TRANSPOSE_MODELVIEW_MATRIX => {
                floats(&transpose(self.transform.modelview.top().cols()))
            }
            gl::TRANSPOSE_PROJECTION_MATRIX => {
                floats(&transpose(self.transform.projection.top().cols()))
            }
            gl::TRANSPOSE_TEXTURE_MATRIX => floats(&transpose(self.texture_stack()?.top().cols())),
            gl::MODELVIEW_STACK_DEPTH => one(self.transform.modelview.depth() as i64),
            gl::PROJECTION_STACK_DEPTH => one(self.transform.projection.depth() as i64),
            gl::TEXTURE_STACK_DEPTH => one(self.texture_stack()?.depth() as i64),

            gl::CURRENT_COLOR => Normalized(self.current.color.iter().map(|&c| c as f64).collect()),
            gl::CURRENT_SECONDARY_COLOR => Normalized(
                self.current
                    .secondary_color
                    .iter()
                    .map(|&c| c as f64)
                    .collect(),
            ),
            gl::CURRENT_NORMAL => {
                Normalized(self.current.normal.iter().map(|&c| c as f64).collect())
            }
            gl::CURRENT_TEXTURE_COORDS => {
                let u = self.textures.active_unit();
                floats(
                    self.current
                        .tex_coord
                        .get(u)
                        .ok_or(GlError::InvalidOperation)?,
                )
            }
            gl::CURRENT_FOG_COORD => floats(&[self.current.fog_coord]),
            gl::CURRENT_PROGRAM => one(self.objects.current),
            gl::PROGRAM_ERROR_POSITION_ARB => one(self.arb.error_position),
            gl::MAX_PROGRAM_MATRICES_ARB => one(crate::matrix::MAX_PROGRAM_MATRICES as i64),
            gl::ACTIVE_TEXTURE => e(gl::TEXTURE0 + self.textures.active_unit() as GLenum),
            gl::CLIENT_ACTIVE_TEXTURE => e(gl::TEXTURE0 + self.arrays.client_active as GLenum),
            gl::TEXTURE_BINDING_1D => one(self.binding(TexTarget::D1)),
            gl::TEXTURE_BINDING_2D => one(self.binding(TexTarget::D2)),
            gl::TEXTURE_BINDING_3D => one(self.binding(TexTarget::D3)),
            gl::TEXTURE_BINDING_CUBE_MAP => one(self.binding(TexTarget::Cube)),
            gl::TEXTURE_BINDING_RECTANGLE => one(self.binding(TexTarget::Rect)),
            gl::ARRAY_BUFFER_BINDING => one(self.buffers.array),
            gl::ELEMENT_ARRAY_BUFFER_BINDING => one(self.buffers.element),
            gl::PIXEL_PACK_BUFFER_BINDING => one(self.buffers.pack),
            gl::PIXEL_UNPACK_BUFFER_BINDING => one(self.buffers.unpack),

            gl::LIGHT_MODEL_AMBIENT => Normalized(
                self.lighting
                    .model_ambient
                    .iter()
                    .map(|&c| c as f64)
                    .collect(),
            ),
            gl::LIGHT_MODEL_LOCAL_VIEWER => Bools(vec![self.lighting.local_viewer]),
            gl::LIGHT_MODEL_TWO_SIDE => Bools(vec![self.lighting.two_side]),
            gl::LIGHT_MODEL_COLOR_CONTROL => e(if self.lighting.separate_specular {
                gl::SEPARATE_SPECULAR_COLOR
            } else {
                gl::SINGLE_COLOR
            }),
            gl::COLOR_MATERIAL_FACE => e(match self.lighting.color_material_faces {
                [true, false] => gl::FRONT,
                [false, true] => gl::BACK,
                _ => gl::FRONT_AND_BACK,
            }),
            gl::COLOR_MATERIAL_PARAMETER => e(self.lighting.color_material_mode.to_gl()),
            gl::FOG_MODE => e(self.fog.mode.to_gl()),
            gl::FOG_DENSITY => floats(&[self.fog.density]),
            gl::FOG_START => floats(&[self.fog.start]),
            gl::FOG_END => floats(&[self.fog.end]),
            gl::FOG_INDEX => floats(&[self.fog.index]),
            gl::FOG_COLOR => Normalized(self.fog.color.iter().map(|&c| c as f64).collect()),
            gl::FOG_COORD_SRC => e(self.fog.source.to_gl()),

            gl::UNPACK_ALIGNMENT => one(self.pixel_store.unpack.alignment),
            gl::UNPACK_ROW_LENGTH => one(self.pixel_store.unpack.row_length),
            gl::UNPACK_SKIP_ROWS => one(self.pixel_store.unpack.skip_rows),
            gl::UNPACK_SKIP_PIXELS => one(self.pixel_store.unpack.skip_pixels),
            gl::UNPACK_IMAGE_HEIGHT => one(self.pixel_store.unpack.image_height),
            gl::UNPACK_SKIP_IMAGES => one(self.pixel_store.unpack.skip_images),
            gl::UNPACK_SWAP_BYTES => Bools(vec![self.pixel_store.unpack_swap_bytes]),
            gl::UNPACK_LSB_FIRST => Bools(vec![self.pixel_store.unpack_lsb_first]),
            gl::PACK_ALIGNMENT => one(self.pixel_store.pack.alignment),
            gl::PACK_ROW_LENGTH => one(self.pixel_store.pack.row_length),
            gl::PACK_SKIP_ROWS => one(self.pixel_store.pack.skip_rows),
            gl::PACK_SKIP_PIXELS => one(self.pixel_store.pack.skip_pixels),
            gl::PACK_IMAGE_HEIGHT => one(self.pixel_store.pack.image_height),
            gl::PACK_SKIP_IMAGES => one(self.pixel_store.pack.skip_images),
            gl::PACK_SWAP_BYTES => Bools(vec![self.pixel_store.pack_swap_bytes]),
            gl::PACK_LSB_FIRST => Bools(vec![self.pixel_store.pack_lsb_first]),

            other => match (
                self.rest_query(other),
                self.list_query(other),
                self.client_capability(other),
            ) {
                (Some(v), _, _) => v,
                (_, Some(v), _) => one(v),
                (_, _, Some(v)) => Bools(vec![v]),
                _ => Bools(vec![self.capability(other)?]),
            },
        })
    }

    fn texture_stack(&self) -> Result<&crate::matrix::Stack, GlError> {
        self.transform
            .texture
            .get(self.textures.active_unit())
            .ok_or(GlError::InvalidOperation)
    }

    fn binding(&self, target: TexTarget) -> u32 {
        self.textures
            .bound_name(self.textures.active_unit(), target)
    }

    fn query_or_record(&mut self, pname: GLenum) -> Option<Value> {
        if !self.check_outside_begin_end() {
            return None;
        }
        self.query(pname).map_err(|e| self.record(e)).ok()
    }

    /// `glGetBooleanv`; empty (and `GL_INVALID_ENUM`) for an unknown parameter.
    pub fn get_booleanv(&mut self, pname: GLenum) -> Vec<GLboolean> {
        match self.query_or_record(pname) {
            Some(Value::Bools(v)) => v,
            Some(Value::Ints(v)) => v.into_iter().map(|x| x != 0).collect(),
            Some(Value::Floats(v) | Value::Normalized(v)) => {
                v.into_iter().map(|x| x != 0.0).collect()
            }
            None => Vec::new(),
        }
    }

    /// `glGetIntegerv`: floats rounded to the nearest integer, normalised values (colours,
    /// depth range) mapped to the full integer range.
    pub fn get_integerv(&mut self, pname: GLenum) -> Vec<GLint> {
        match self.query_or_record(pname) {
            Some(Value::Bools(v)) => v.into_iter().map(GLint::from).collect(),
            Some(Value::Ints(v)) => v
                .into_iter()
                .map(|x| x.clamp(i32::MIN as i64, i32::MAX as i64) as GLint)
                .collect(),
            Some(Value::Floats(v)) => v
                .into_iter()
                .map(|x| x.round().clamp(i32::MIN as f64, i32::MAX as f64) as GLint)
                .collect(),
            Some(Value::Normalized(v)) => v
                .into_iter()
                .map(|x| float_to_int_color(x as f32))
                .collect(),
            None => Vec::new(),
        }
    }

    /// `glGetFloatv`.
    pub fn get_floatv(&mut self, pname: GLenum) -> Vec<GLfloat> {
        self.get_doublev(pname)
            .into_iter()
            .map(|v| v as f32)
            .collect()
    }

    /// `glGetDoublev`.
    pub fn get_doublev(&mut self, pname: GLenum) -> Vec<GLdouble> {
        match self.query_or_record(pname) {
            Some(Value::Bools(v)) => v.into_iter().map(|b| b as u8 as f64).collect(),
            Some(Value::Ints(v)) => v.into_iter().map(|x| x as f64).collect(),
            Some(Value::Floats(v) | Value::Normalized(v)) => v,
            None => Vec::new(),
        }
    }

    /// `glGetString`: `None` (and `GL_INVALID_ENUM`) for an unknown name.
    pub fn get_string(&mut self, name: GLenum) -> Option<&'static str> {
        let s = match name {
            gl::VENDOR => VENDOR,
            gl::RENDERER => RENDERER,
            gl::VERSION => VERSION,
            gl::SHADING_LANGUAGE_VERSION => SHADING_LANGUAGE_VERSION,
            gl::EXTENSIONS => EXTENSIONS,
            _ => {
                self.record(GlError::InvalidEnum);
                return None;
            }
        };
        Some(s)
    }
}

impl Context {
    /// The attribute-stack, logic-op, colour-index and vertex-array parameters.
    fn rest_query(&self, pname: GLenum) -> Option<Value> {
        use crate::attrib_stack::{MAX_ATTRIB_STACK_DEPTH, MAX_CLIENT_ATTRIB_STACK_DEPTH};
        use crate::attribs::{ArraySource, ArraySpec};
        let a = &self.arrays;
        let o = &self.color_ops;
        let size = |s: &ArraySpec| one(s.size);
        let ty = |s: &ArraySpec| one(s.ty.to_gl());
        let stride = |s: &ArraySpec| one(s.stride);
        let buffer = |s: &ArraySpec| match s.source {
            ArraySource::Buffer { name, .. } => one(name),
            _ => one(0),
        };
        let tex = a.tex_coord.get(a.client_active)?;
        let (depth, client_depth) = self.attrib_stack_depths();
        Some(match pname {
            gl::ATTRIB_STACK_DEPTH => one(depth as i64),
            gl::CLIENT_ATTRIB_STACK_DEPTH => one(client_depth as i64),
            gl::MAX_ATTRIB_STACK_DEPTH => one(MAX_ATTRIB_STACK_DEPTH as i64),
            gl::MAX_CLIENT_ATTRIB_STACK_DEPTH => one(MAX_CLIENT_ATTRIB_STACK_DEPTH as i64),
            gl::LOGIC_OP_MODE => one(o.logic_op_mode.to_gl()),
            gl::CLAMP_VERTEX_COLOR => one(self.color_clamp.vertex.to_gl()),
            gl::CLAMP_FRAGMENT_COLOR => one(self.color_clamp.fragment.to_gl()),
            gl::CLAMP_READ_COLOR => one(self.color_clamp.read.to_gl()),
            gl::CURRENT_INDEX => floats(&[o.current_index]),
            gl::INDEX_CLEAR_VALUE => floats(&[o.clear_index]),
            gl::INDEX_WRITEMASK => one(o.index_mask as i32),
            gl::VERTEX_ARRAY_SIZE => size(&a.vertex),
            gl::VERTEX_ARRAY_TYPE => ty(&a.vertex),
            gl::VERTEX_ARRAY_STRIDE => stride(&a.vertex),
            gl::VERTEX_ARRAY_BUFFER_BINDING => buffer(&a.vertex),
            gl::NORMAL_ARRAY_TYPE => ty(&a.normal),
            gl::NORMAL_ARRAY_STRIDE => stride(&a.normal),
            gl::NORMAL_ARRAY_BUFFER_BINDING => buffer(&a.normal),
            gl::COLOR_ARRAY_SIZE => size(&a.color),
            gl::COLOR_ARRAY_TYPE => ty(&a.color),
            gl::COLOR_ARRAY_STRIDE => stride(&a.color),
            gl::COLOR_ARRAY_BUFFER_BINDING => buffer(&a.color),
            gl::SECONDARY_COLOR_ARRAY_SIZE => size(&a.secondary_color),
            gl::SECONDARY_COLOR_ARRAY_TYPE => ty(&a.secondary_color),
            gl::SECONDARY_COLOR_ARRAY_STRIDE => stride(&a.secondary_color),
            gl::SECONDARY_COLOR_ARRAY_BUFFER_BINDING => buffer(&a.secondary_color),
            gl::FOG_COORD_ARRAY_TYPE => ty(&a.fog_coord),
            gl::FOG_COORD_ARRAY_STRIDE => stride(&a.fog_coord),
            gl::FOG_COORD_ARRAY_BUFFER_BINDING => buffer(&a.fog_coord),
            gl::TEXTURE_COORD_ARRAY_SIZE => size(tex),
            gl::TEXTURE_COORD_ARRAY_TYPE => ty(tex),
            gl::TEXTURE_COORD_ARRAY_STRIDE => stride(tex),
            gl::TEXTURE_COORD_ARRAY_BUFFER_BINDING => buffer(tex),
            gl::INDEX_ARRAY_TYPE => ty(&a.index),
            gl::INDEX_ARRAY_STRIDE => stride(&a.index),
            gl::INDEX_ARRAY_BUFFER_BINDING => buffer(&a.index),
            _ => return None,
        })
    }

    /// `glGetInteger64v` (GL 3.2, provided over the GL 2.1 state): as
    /// [`Context::get_integerv`] without the 32-bit clamp, normalised values mapped to the
    /// full 64-bit range (GL 3.2 equation 2.4).
    pub fn get_integer64v(&mut self, pname: GLenum) -> Vec<i64> {
        match self.query_or_record(pname) {
            Some(Value::Bools(v)) => v.into_iter().map(i64::from).collect(),
            Some(Value::Ints(v)) => v,
            // `as` saturates: out-of-range floats become the extreme integers.
            Some(Value::Floats(v)) => v.into_iter().map(|x| x.round() as i64).collect(),
            Some(Value::Normalized(v)) => v
                .into_iter()
                .map(|x| (x * i64::MAX as f64) as i64)
                .collect(),
            None => Vec::new(),
        }
    }
}
