//! Per-fragment and rasterization state: depth, stencil, blending, masks, alpha test,
//! culling, points, lines, polygons, scissor, viewport, depth range, clear values, hints.
//! The draw path reads it as one [`RasterState`] value ([`Context::raster_state`]).

use crate::context::Context;
use crate::error::GlError;
use crate::fixed_state::Group;
use crate::gl::{self, GLboolean, GLenum, GLfloat, GLint, GLsizei, GLuint};
use crate::lists::compiled;
use crate::macros::gl_enum;

/// Largest viewport width and height (`GL_MAX_VIEWPORT_DIMS`); larger requests are clamped.
pub const MAX_VIEWPORT_DIM: i32 = 16384;
/// Point sizes and line widths are clamped to this range when rasterized
/// (`GL_ALIASED_POINT_SIZE_RANGE`, `GL_POINT_SIZE_RANGE`, `GL_LINE_WIDTH_RANGE`).
pub const POINT_SIZE_RANGE: [f32; 2] = [1.0, 255.0];
/// See [`POINT_SIZE_RANGE`].
pub const LINE_WIDTH_RANGE: [f32; 2] = [1.0, 255.0];

gl_enum! {
    /// A comparison of the depth, stencil and alpha tests and of shadow textures.
    pub enum CompareFunc {
        /// Never passes.
        Never = gl::NEVER,
        /// Passes if incoming < stored.
        Less = gl::LESS,
        /// Passes if equal.
        Equal = gl::EQUAL,
        /// Passes if incoming <= stored.
        Lequal = gl::LEQUAL,
        /// Passes if incoming > stored.
        Greater = gl::GREATER,
        /// Passes if different.
        Notequal = gl::NOTEQUAL,
        /// Passes if incoming >= stored.
        Gequal = gl::GEQUAL,
        /// Always passes.
        Always = gl::ALWAYS,
    }
}

gl_enum! {
    /// A stencil buffer update.
    pub enum StencilOp {
        /// Keep the value.
        Keep = gl::KEEP,
        /// Set to 0.
        Zero = gl::ZERO,
        /// Set to the reference value.
        Replace = gl::REPLACE,
        /// Increment, saturating.
        Incr = gl::INCR,
        /// Decrement, saturating at 0.
        Decr = gl::DECR,
        /// Bitwise invert.
        Invert = gl::INVERT,
        /// Increment, wrapping.
        IncrWrap = gl::INCR_WRAP,
        /// Decrement, wrapping.
        DecrWrap = gl::DECR_WRAP,
    }
}

gl_enum! {
    /// A blend factor.
    pub enum BlendFactor {
        /// 0.
        Zero = gl::ZERO,
        /// 1.
        One = gl::ONE,
        /// Source colour.
        SrcColor = gl::SRC_COLOR,
        /// 1 - source colour.
        OneMinusSrcColor = gl::ONE_MINUS_SRC_COLOR,
        /// Destination colour.
        DstColor = gl::DST_COLOR,
        /// 1 - destination colour.
        OneMinusDstColor = gl::ONE_MINUS_DST_COLOR,
        /// Source alpha.
        SrcAlpha = gl::SRC_ALPHA,
        /// 1 - source alpha.
        OneMinusSrcAlpha = gl::ONE_MINUS_SRC_ALPHA,
        /// Destination alpha.
        DstAlpha = gl::DST_ALPHA,
        /// 1 - destination alpha.
        OneMinusDstAlpha = gl::ONE_MINUS_DST_ALPHA,
        /// The blend colour.
        ConstantColor = gl::CONSTANT_COLOR,
        /// 1 - the blend colour.
        OneMinusConstantColor = gl::ONE_MINUS_CONSTANT_COLOR,
        /// The blend colour's alpha.
        ConstantAlpha = gl::CONSTANT_ALPHA,
        /// 1 - the blend colour's alpha.
        OneMinusConstantAlpha = gl::ONE_MINUS_CONSTANT_ALPHA,
        /// min(As, 1 - Ad) for RGB, 1 for alpha.
        SrcAlphaSaturate = gl::SRC_ALPHA_SATURATE,
    }
}

gl_enum! {
    /// A blend equation.
    pub enum BlendEquation {
        /// s * S + d * D.
        Add = gl::FUNC_ADD,
        /// s * S - d * D.
        Subtract = gl::FUNC_SUBTRACT,
        /// d * D - s * S.
        ReverseSubtract = gl::FUNC_REVERSE_SUBTRACT,
        /// min(S, D), factors ignored.
        Min = gl::MIN,
        /// max(S, D), factors ignored.
        Max = gl::MAX,
    }
}

gl_enum! {
    /// Which polygons a face-selecting call affects.
    pub enum Face {
        /// Front-facing.
        Front = gl::FRONT,
        /// Back-facing.
        Back = gl::BACK,
        /// Both.
        FrontAndBack = gl::FRONT_AND_BACK,
    }
}

gl_enum! {
    /// Which winding is front-facing.
    pub enum FrontFace {
        /// Clockwise.
        Cw = gl::CW,
        /// Counter-clockwise (the default).
        Ccw = gl::CCW,
    }
}

gl_enum! {
    /// Flat or smooth shading of the built-in colours.
    pub enum ShadeModel {
        /// The provoking vertex's colour for the whole primitive.
        Flat = gl::FLAT,
        /// Interpolated.
        Smooth = gl::SMOOTH,
    }
}

gl_enum! {
    /// How polygons are rasterized.
    pub enum PolygonMode {
        /// Vertices as points.
        Point = gl::POINT,
        /// Edges as lines.
        Line = gl::LINE,
        /// Filled.
        Fill = gl::FILL,
    }
}

gl_enum! {
    /// A `glHint` mode.
    pub enum HintMode {
        /// No preference.
        DontCare = gl::DONT_CARE,
        /// Fastest.
        Fastest = gl::FASTEST,
        /// Best quality.
        Nicest = gl::NICEST,
    }
}

/// Stencil state of one face.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StencilFace {
    /// The test.
    pub func: CompareFunc,
    /// Reference value (unclamped; the rasterizer clamps to the buffer's bit depth).
    pub reference: i32,
    /// Mask applied to reference and stored values before comparing.
    pub value_mask: u32,
    /// Bits that may be written.
    pub write_mask: u32,
    /// Update when the stencil test fails.
    pub fail: StencilOp,
    /// Update when the stencil test passes and the depth test fails.
    pub depth_fail: StencilOp,
    /// Update when both pass.
    pub depth_pass: StencilOp,
}

impl Default for StencilFace {
    fn default() -> Self {
        Self {
            func: CompareFunc::Always,
            reference: 0,
            value_mask: u32::MAX,
            write_mask: u32::MAX,
            fail: StencilOp::Keep,
            depth_fail: StencilOp::Keep,
            depth_pass: StencilOp::Keep,
        }
    }
}

/// Point rasterization parameters (`glPointSize`, `glPointParameter`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointState {
    /// `glPointSize`.
    pub size: f32,
    /// `GL_POINT_SIZE_MIN`.
    pub size_min: f32,
    /// `GL_POINT_SIZE_MAX`.
    pub size_max: f32,
    /// `GL_POINT_FADE_THRESHOLD_SIZE`.
    pub fade_threshold: f32,
    /// `GL_POINT_DISTANCE_ATTENUATION`: constant, linear, quadratic.
    pub attenuation: [f32; 3],
    /// `GL_POINT_SPRITE` enabled.
    pub sprite: bool,
    /// `GL_POINT_SPRITE_COORD_ORIGIN` is `GL_LOWER_LEFT` (default upper left).
    pub sprite_origin_lower_left: bool,
    /// `GL_POINT_SMOOTH` enabled.
    pub smooth: bool,
}

impl PointState {
    /// Whether the point size depends on the eye distance.
    pub fn attenuated(&self) -> bool {
        self.attenuation != [1.0, 0.0, 0.0]
    }
}

/// Everything the rasterizer needs besides the shaders, textures and vertices.
#[derive(Clone, Debug, PartialEq)]
pub struct RasterState {
    /// `GL_DEPTH_TEST`.
    pub depth_test: bool,
    /// `glDepthFunc`.
    pub depth_func: CompareFunc,
    /// `glDepthMask`.
    pub depth_mask: bool,
    /// `GL_STENCIL_TEST`.
    pub stencil_test: bool,
    /// Front and back stencil state.
    pub stencil: [StencilFace; 2],
    /// `GL_BLEND`.
    pub blend: bool,
    /// Source factors (RGB, alpha).
    pub blend_src: [BlendFactor; 2],
    /// Destination factors (RGB, alpha).
    pub blend_dst: [BlendFactor; 2],
    /// Equations (RGB, alpha).
    pub blend_equation: [BlendEquation; 2],
    /// `glBlendColor`, clamped to [0, 1].
    pub blend_color: [f32; 4],
    /// `glColorMask`.
    pub color_mask: [bool; 4],
    /// `GL_ALPHA_TEST`.
    pub alpha_test: bool,
    /// `glAlphaFunc` function.
    pub alpha_func: CompareFunc,
    /// `glAlphaFunc` reference, clamped to [0, 1].
    pub alpha_ref: f32,
    /// `GL_CULL_FACE`.
    pub cull: bool,
    /// `glCullFace`.
    pub cull_face: Face,
    /// `glFrontFace`.
    pub front_face: FrontFace,
    /// `glShadeModel`.
    pub shade_model: ShadeModel,
    /// Point parameters.
    pub point: PointState,
    /// `GL_VERTEX_PROGRAM_POINT_SIZE`: a vertex shader's `gl_PointSize` is used.
    pub program_point_size: bool,
    /// `GL_VERTEX_PROGRAM_TWO_SIDE`: back faces take the back colours.
    pub program_two_side: bool,
    /// `glLineWidth`.
    pub line_width: f32,
    /// `GL_LINE_SMOOTH`.
    pub line_smooth: bool,
    /// `GL_LINE_STIPPLE`.
    pub line_stipple: bool,
    /// `glLineStipple` factor, clamped to [1, 256].
    pub line_stipple_repeat: i32,
    /// `glLineStipple` pattern.
    pub line_stipple_pattern: u16,
    /// `GL_POLYGON_STIPPLE`.
    pub polygon_stipple: bool,
    /// `glPolygonStipple`: row `y` (bottom row first), bit `x` is window column `x % 32`.
    pub polygon_stipple_pattern: [u32; 32],
    /// `GL_POLYGON_SMOOTH`.
    pub polygon_smooth: bool,
    /// `glPolygonMode` (front, back).
    pub polygon_mode: [PolygonMode; 2],
    /// `glPolygonOffset` factor.
    pub offset_factor: f32,
    /// `glPolygonOffset` units.
    pub offset_units: f32,
    /// `GL_POLYGON_OFFSET_POINT`, `_LINE`, `_FILL`.
    pub offset_enable: [bool; 3],
    /// `GL_SCISSOR_TEST`.
    pub scissor_test: bool,
    /// `glScissor` (x, y, width, height).
    pub scissor: [i32; 4],
    /// `glViewport` (x, y, width, height); width and height clamped to the maximum.
    pub viewport: [i32; 4],
    /// `glDepthRange` (near, far), clamped to [0, 1].
    pub depth_range: [f64; 2],
    /// `glClearColor`, clamped to [0, 1].
    pub clear_color: [f32; 4],
    /// `glClearDepth`, clamped to [0, 1].
    pub clear_depth: f64,
    /// `glClearStencil`.
    pub clear_stencil: i32,
    /// `GL_DITHER` (default on; Tessera never dithers, the value is only reported).
    pub dither: bool,
    /// `GL_MULTISAMPLE` (default on). This and the four below act only on a multisample
    /// framebuffer object (`crate::fbo`); the surface has `GL_SAMPLE_BUFFERS` 0.
    pub multisample: bool,
    /// `GL_SAMPLE_ALPHA_TO_COVERAGE`.
    pub alpha_to_coverage: bool,
    /// `GL_SAMPLE_ALPHA_TO_ONE`.
    pub alpha_to_one: bool,
    /// `GL_SAMPLE_COVERAGE`.
    pub sample_coverage: bool,
    /// `glSampleCoverage`: the value (clamped to [0, 1]) and whether it is inverted.
    pub sample_coverage_value: f32,
    /// See `sample_coverage_value`.
    pub sample_coverage_invert: bool,
    /// `GL_FRAGMENT_SHADER_DERIVATIVE_HINT`.
    pub derivative_hint: HintMode,
}

impl Default for RasterState {
    fn default() -> Self {
        Self {
            depth_test: false,
            depth_func: CompareFunc::Less,
            depth_mask: true,
            stencil_test: false,
            stencil: [StencilFace::default(); 2],
            blend: false,
            blend_src: [BlendFactor::One; 2],
            blend_dst: [BlendFactor::Zero; 2],
            blend_equation: [BlendEquation::Add; 2],
            blend_color: [0.0; 4],
            color_mask: [true; 4],
            alpha_test: false,
            alpha_func: CompareFunc::Always,
            alpha_ref: 0.0,
            cull: false,
            cull_face: Face::Back,
            front_face: FrontFace::Ccw,
            shade_model: ShadeModel::Smooth,
            point: PointState {
                size: 1.0,
                size_min: 0.0,
                size_max: POINT_SIZE_RANGE[1],
                fade_threshold: 1.0,
                attenuation: [1.0, 0.0, 0.0],
                sprite: false,
                sprite_origin_lower_left: false,
                smooth: false,
            },
            program_point_size: false,
            program_two_side: false,
            line_width: 1.0,
            line_smooth: false,
            line_stipple: false,
            line_stipple_repeat: 1,
            line_stipple_pattern: 0xffff,
            polygon_stipple: false,
            polygon_stipple_pattern: [!0; 32],
            polygon_smooth: false,
            polygon_mode: [PolygonMode::Fill; 2],
            offset_factor: 0.0,
            offset_units: 0.0,
            offset_enable: [false; 3],
            scissor_test: false,
            scissor: [0, 0, 0, 0],
            viewport: [0, 0, 0, 0],
            depth_range: [0.0, 1.0],
            clear_color: [0.0; 4],
            clear_depth: 1.0,
            clear_stencil: 0,
            dither: true,
            multisample: true,
            alpha_to_coverage: false,
            alpha_to_one: false,
            sample_coverage: false,
            sample_coverage_value: 1.0,
            sample_coverage_invert: false,
            derivative_hint: HintMode::DontCare,
        }
    }
}

/// The other `glHint` targets, kept for `glGet`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Hints {
    pub perspective_correction: HintMode,
    pub point_smooth: HintMode,
    pub line_smooth: HintMode,
    pub polygon_smooth: HintMode,
    pub fog: HintMode,
    pub generate_mipmap: HintMode,
    pub texture_compression: HintMode,
}

impl Default for Hints {
    fn default() -> Self {
        Self {
            perspective_correction: HintMode::DontCare,
            point_smooth: HintMode::DontCare,
            line_smooth: HintMode::DontCare,
            polygon_smooth: HintMode::DontCare,
            fog: HintMode::DontCare,
            generate_mipmap: HintMode::DontCare,
            texture_compression: HintMode::DontCare,
        }
    }
}

/// Where the bits of a 32x32 `GL_BITMAP` image lie in client memory (GL 2.1 section 3.6.4:
/// rows of `row_length` (or 32) bits, each starting at a multiple of the alignment; the
/// skipped pixels are bits).
struct BitmapLayout {
    row_bytes: usize,
    first_bit: usize,
    lsb_first: bool,
}

impl BitmapLayout {
    fn new(l: &crate::texture::format::PixelLayout, lsb_first: bool) -> Self {
        let bits = if l.row_length > 0 { l.row_length } else { 32 } as usize;
        let align = l.alignment.max(1) as usize;
        let row_bytes = bits.div_ceil(8 * align).saturating_mul(align);
        // Saturating: absurd skips make `end` huge, which the callers refuse.
        let skipped_rows =
            (l.skip_rows.max(0) as usize).saturating_mul(row_bytes.saturating_mul(8));
        Self {
            row_bytes,
            first_bit: skipped_rows.saturating_add(l.skip_pixels.max(0) as usize),
            lsb_first,
        }
    }

    /// Byte and bit (0 = least significant) of pixel `(x, y)`.
    fn bit(&self, x: usize, y: usize) -> (usize, u32) {
        let at = self
            .first_bit
            .saturating_add(y.saturating_mul(self.row_bytes.saturating_mul(8)))
            .saturating_add(x);
        let bit = (at % 8) as u32;
        (at / 8, if self.lsb_first { bit } else { 7 - bit })
    }

    /// One past the last byte the image touches.
    fn end(&self) -> usize {
        self.bit(31, 31).0.saturating_add(1)
    }
}

fn clamp01(v: f32) -> f32 {
    // NaN becomes 0: a clamped GL value is never NaN.
    if v >= 1.0 {
        1.0
    } else if v > 0.0 {
        v
    } else {
        0.0
    }
}

fn clamp01d(v: f64) -> f64 {
    if v >= 1.0 {
        1.0
    } else if v > 0.0 {
        v
    } else {
        0.0
    }
}

/// Faces a `*Separate` call names: indices into `[front, back]`.
fn face_indices(face: GLenum) -> Option<&'static [usize]> {
    match Face::from_gl(face)? {
        Face::Front => Some(&[0]),
        Face::Back => Some(&[1]),
        Face::FrontAndBack => Some(&[0, 1]),
    }
}

impl Context {
    /// The rasterization and per-fragment state, for the draw path.
    pub fn raster_state(&self) -> &RasterState {
        &self.raster
    }

    /// `glDepthFunc`.
    pub fn depth_func(&mut self, func: GLenum) {
        compiled!(self, move |c| c.depth_func(func));
        if self.check_outside_begin_end() {
            match CompareFunc::from_gl(func) {
                Some(f) => self.raster.depth_func = f,
                None => self.record(GlError::InvalidEnum),
            }
        }
    }

    /// `glDepthMask`.
    pub fn depth_mask(&mut self, flag: GLboolean) {
        compiled!(self, move |c| c.depth_mask(flag));
        if self.check_outside_begin_end() {
            self.raster.depth_mask = flag;
        }
    }

    /// `glStencilFunc`: both faces.
    pub fn stencil_func(&mut self, func: GLenum, reference: GLint, mask: GLuint) {
        compiled!(self, move |c| c.stencil_func(func, reference, mask));
        self.stencil_func_separate(gl::FRONT_AND_BACK, func, reference, mask);
    }

    /// `glStencilFuncSeparate`.
    pub fn stencil_func_separate(
        &mut self,
        face: GLenum,
        func: GLenum,
        reference: GLint,
        mask: GLuint,
    ) {
        compiled!(self, move |c| c
            .stencil_func_separate(face, func, reference, mask));
        if !self.check_outside_begin_end() {
            return;
        }
        let (Some(faces), Some(func)) = (face_indices(face), CompareFunc::from_gl(func)) else {
            return self.record(GlError::InvalidEnum);
        };
        for &f in faces {
            let s = &mut self.raster.stencil[f];
            s.func = func;
            s.reference = reference;
            s.value_mask = mask;
        }
    }

    /// `glStencilOp`: both faces.
    pub fn stencil_op(&mut self, fail: GLenum, depth_fail: GLenum, depth_pass: GLenum) {
        compiled!(self, move |c| c.stencil_op(fail, depth_fail, depth_pass));
        self.stencil_op_separate(gl::FRONT_AND_BACK, fail, depth_fail, depth_pass);
    }

    /// `glStencilOpSeparate`.
    pub fn stencil_op_separate(
        &mut self,
        face: GLenum,
        fail: GLenum,
        depth_fail: GLenum,
        depth_pass: GLenum,
    ) {
        compiled!(self, move |c| c
            .stencil_op_separate(face, fail, depth_fail, depth_pass));
        if !self.check_outside_begin_end() {
            return;
        }
        let ops = (
            face_indices(face),
            StencilOp::from_gl(fail),
            StencilOp::from_gl(depth_fail),
            StencilOp::from_gl(depth_pass),
        );
        let (Some(faces), Some(a), Some(b), Some(c)) = ops else {
            return self.record(GlError::InvalidEnum);
        };
        for &f in faces {
            let s = &mut self.raster.stencil[f];
            s.fail = a;
            s.depth_fail = b;
            s.depth_pass = c;
        }
    }

    /// `glStencilMask`: both faces.
    pub fn stencil_mask(&mut self, mask: GLuint) {
        compiled!(self, move |c| c.stencil_mask(mask));
        self.stencil_mask_separate(gl::FRONT_AND_BACK, mask);
    }

    /// `glStencilMaskSeparate`.
    pub fn stencil_mask_separate(&mut self, face: GLenum, mask: GLuint) {
        compiled!(self, move |c| c.stencil_mask_separate(face, mask));
        if !self.check_outside_begin_end() {
            return;
        }
        let Some(faces) = face_indices(face) else {
            return self.record(GlError::InvalidEnum);
        };
        for &f in faces {
            self.raster.stencil[f].write_mask = mask;
        }
    }

    /// `glBlendFunc`.
    pub fn blend_func(&mut self, src: GLenum, dst: GLenum) {
        compiled!(self, move |c| c.blend_func(src, dst));
        self.blend_func_separate(src, dst, src, dst);
    }

    /// `glBlendFuncSeparate`. `GL_SRC_ALPHA_SATURATE` is a source factor only in GL 2.1.
    pub fn blend_func_separate(
        &mut self,
        src_rgb: GLenum,
        dst_rgb: GLenum,
        src_alpha: GLenum,
        dst_alpha: GLenum,
    ) {
        compiled!(self, move |c| c
            .blend_func_separate(src_rgb, dst_rgb, src_alpha, dst_alpha));
        if !self.check_outside_begin_end() {
            return;
        }
        let f = (
            BlendFactor::from_gl(src_rgb),
            BlendFactor::from_gl(dst_rgb),
            BlendFactor::from_gl(src_alpha),
            BlendFactor::from_gl(dst_alpha),
        );
        match f {
            (Some(sr), Some(dr), Some(sa), Some(da))
                if dr != BlendFactor::SrcAlphaSaturate && da != BlendFactor::SrcAlphaSaturate =>
            {
                self.raster.blend_src = [sr, sa];
                self.raster.blend_dst = [dr, da];
            }
            _ => self.record(GlError::InvalidEnum),
        }
    }

    /// `glBlendEquation`.
    pub fn blend_equation(&mut self, mode: GLenum) {
        compiled!(self, move |c| c.blend_equation(mode));
        self.blend_equation_separate(mode, mode);
    }

    /// `glBlendEquationSeparate`.
    pub fn blend_equation_separate(&mut self, rgb: GLenum, alpha: GLenum) {
        compiled!(self, move |c| c.blend_equation_separate(rgb, alpha));
        if !self.check_outside_begin_end() {
            return;
        }
        match (BlendEquation::from_gl(rgb), BlendEquation::from_gl(alpha)) {
            (Some(r), Some(a)) => self.raster.blend_equation = [r, a],
            _ => self.record(GlError::InvalidEnum),
        }
    }

    /// `glBlendColor` (clamped to [0, 1], as GL 2.1 specifies).
    pub fn blend_color(&mut self, r: GLfloat, g: GLfloat, b: GLfloat, a: GLfloat) {
        compiled!(self, move |c| c.blend_color(r, g, b, a));
        if self.check_outside_begin_end() {
            self.raster.blend_color = [r, g, b, a].map(clamp01);
        }
    }

    /// `glColorMask`.
    pub fn color_mask(&mut self, r: GLboolean, g: GLboolean, b: GLboolean, a: GLboolean) {
        compiled!(self, move |c| c.color_mask(r, g, b, a));
        if self.check_outside_begin_end() {
            self.raster.color_mask = [r, g, b, a];
        }
    }

    /// `glSampleCoverage` (the value is clamped to [0, 1]).
    pub fn sample_coverage(&mut self, value: GLfloat, invert: GLboolean) {
        compiled!(self, move |c| c.sample_coverage(value, invert));
        if self.check_outside_begin_end() {
            self.raster.sample_coverage_value = value.clamp(0.0, 1.0);
            self.raster.sample_coverage_invert = invert;
        }
    }

    /// `glAlphaFunc` (the reference is clamped to [0, 1]).
    pub fn alpha_func(&mut self, func: GLenum, reference: GLfloat) {
        compiled!(self, move |c| c.alpha_func(func, reference));
        if !self.check_outside_begin_end() {
            return;
        }
        match CompareFunc::from_gl(func) {
            Some(f) => {
                self.raster.alpha_func = f;
                self.raster.alpha_ref = clamp01(reference);
            }
            None => self.record(GlError::InvalidEnum),
        }
    }

    /// `glCullFace`.
    pub fn cull_face(&mut self, mode: GLenum) {
        compiled!(self, move |c| c.cull_face(mode));
        if !self.check_outside_begin_end() {
            return;
        }
        match Face::from_gl(mode) {
            Some(f) => self.raster.cull_face = f,
            None => self.record(GlError::InvalidEnum),
        }
    }

    /// `glFrontFace`.
    pub fn front_face(&mut self, mode: GLenum) {
        compiled!(self, move |c| c.front_face(mode));
        if !self.check_outside_begin_end() {
            return;
        }
        match FrontFace::from_gl(mode) {
            Some(f) => self.raster.front_face = f,
            None => self.record(GlError::InvalidEnum),
        }
    }

    /// `glShadeModel`.
    pub fn shade_model(&mut self, mode: GLenum) {
        compiled!(self, move |c| c.shade_model(mode));
        if !self.check_outside_begin_end() {
            return;
        }
        match ShadeModel::from_gl(mode) {
            Some(m) => self.raster.shade_model = m,
            None => self.record(GlError::InvalidEnum),
        }
    }

    /// `glPointSize`: sizes <= 0 are `GL_INVALID_VALUE`.
    pub fn point_size(&mut self, size: GLfloat) {
        compiled!(self, move |c| c.point_size(size));
        if !self.check_outside_begin_end() {
            return;
        }
        if !(size > 0.0) {
            return self.record(GlError::InvalidValue);
        }
        self.raster.point.size = size;
        self.bump(Group::Point);
    }

    /// `glPointParameterf`: the scalar parameters only (`GL_INVALID_ENUM` for
    /// `GL_POINT_DISTANCE_ATTENUATION`, like the other scalar forms of vector parameters).
    pub fn point_parameter_f(&mut self, pname: GLenum, param: GLfloat) {
        compiled!(self, move |c| c.point_parameter_f(pname, param));
        if pname == gl::POINT_DISTANCE_ATTENUATION {
            return self.record(GlError::InvalidEnum);
        }
        self.point_parameter_fv(pname, &[param]);
    }

    /// `glPointParameterfv`.
    pub fn point_parameter_fv(&mut self, pname: GLenum, params: &[GLfloat]) {
        compiled!(self, {
            let params = params.to_vec();
            move |c| c.point_parameter_fv(pname, &params)
        });
        if !self.check_outside_begin_end() {
            return;
        }
        let need = if pname == gl::POINT_DISTANCE_ATTENUATION {
            3
        } else {
            1
        };
        if params.len() < need {
            return self.record(GlError::InvalidValue);
        }
        let p = &mut self.raster.point;
        match pname {
            gl::POINT_SIZE_MIN | gl::POINT_SIZE_MAX | gl::POINT_FADE_THRESHOLD_SIZE => {
                let v = params[0];
                if !(v >= 0.0) {
                    return self.record(GlError::InvalidValue);
                }
                match pname {
                    gl::POINT_SIZE_MIN => p.size_min = v,
                    gl::POINT_SIZE_MAX => p.size_max = v,
                    _ => p.fade_threshold = v,
                }
            }
            gl::POINT_DISTANCE_ATTENUATION => {
                if params[..3].iter().any(|v| !v.is_finite()) {
                    return self.record(GlError::InvalidValue);
                }
                p.attenuation = [params[0], params[1], params[2]];
            }
            gl::POINT_SPRITE_COORD_ORIGIN => match params[0] as GLenum {
                gl::LOWER_LEFT => p.sprite_origin_lower_left = true,
                gl::UPPER_LEFT => p.sprite_origin_lower_left = false,
                _ => return self.record(GlError::InvalidEnum),
            },
            _ => return self.record(GlError::InvalidEnum),
        }
        self.bump(Group::Point);
    }

    /// `glPointParameteri`.
    pub fn point_parameter_i(&mut self, pname: GLenum, param: GLint) {
        compiled!(self, move |c| c.point_parameter_i(pname, param));
        self.point_parameter_f(pname, param as f32);
    }

    /// `glPointParameteriv`.
    pub fn point_parameter_iv(&mut self, pname: GLenum, params: &[GLint]) {
        compiled!(self, {
            let params = params.to_vec();
            move |c| c.point_parameter_iv(pname, &params)
        });
        let f: Vec<f32> = params.iter().take(3).map(|&v| v as f32).collect();
        self.point_parameter_fv(pname, &f);
    }

    /// `glLineWidth`: widths <= 0 are `GL_INVALID_VALUE`.
    pub fn line_width(&mut self, width: GLfloat) {
        compiled!(self, move |c| c.line_width(width));
        if !self.check_outside_begin_end() {
            return;
        }
        if !(width > 0.0) {
            return self.record(GlError::InvalidValue);
        }
        self.raster.line_width = width;
    }

    /// `glPolygonMode`. GL 2.1 accepts `GL_FRONT`, `GL_BACK` and `GL_FRONT_AND_BACK`.
    pub fn polygon_mode(&mut self, face: GLenum, mode: GLenum) {
        compiled!(self, move |c| c.polygon_mode(face, mode));
        if !self.check_outside_begin_end() {
            return;
        }
        let (Some(faces), Some(mode)) = (face_indices(face), PolygonMode::from_gl(mode)) else {
            return self.record(GlError::InvalidEnum);
        };
        for &f in faces {
            self.raster.polygon_mode[f] = mode;
        }
    }

    /// `glLineStipple`: the factor is clamped to [1, 256].
    pub fn line_stipple(&mut self, factor: GLint, pattern: u16) {
        compiled!(self, move |c| c.line_stipple(factor, pattern));
        if self.check_outside_begin_end() {
            self.raster.line_stipple_repeat = factor.clamp(1, 256);
            self.raster.line_stipple_pattern = pattern;
        }
    }

    /// `glPolygonStipple`: a 32x32 `GL_BITMAP` image unpacked from `mask` under the
    /// `GL_UNPACK_*` state (alignment, row length, skipped rows and pixels, `LSB_FIRST`; swap
    /// bytes does not apply to bitmaps). A `mask` too short for the image is
    /// `GL_INVALID_OPERATION` (GL reads client memory unchecked).
    pub fn polygon_stipple(&mut self, mask: &[u8]) {
        // Unpacked now, also when compiled into a display list (GL 2.1 section 5.4: a list
        // holds the image, not the pixel-store state).
        let Some(rows) = self.unpack_polygon_stipple(mask) else {
            return self.record(GlError::InvalidOperation);
        };
        compiled!(self, move |c| c.set_polygon_stipple(rows));
        self.set_polygon_stipple(rows);
    }

    fn set_polygon_stipple(&mut self, rows: [u32; 32]) {
        if self.check_outside_begin_end() {
            self.raster.polygon_stipple_pattern = rows;
        }
    }

    /// The 32 rows of a `glPolygonStipple` image, `None` if `mask` is too short.
    fn unpack_polygon_stipple(&self, mask: &[u8]) -> Option<[u32; 32]> {
        let store = &self.pixel_store;
        let layout = BitmapLayout::new(&store.unpack, store.unpack_lsb_first);
        if layout.end() > mask.len() {
            return None;
        }
        let mut rows = [0u32; 32];
        for (y, row) in rows.iter_mut().enumerate() {
            for x in 0..32 {
                let (byte, bit) = layout.bit(x, y);
                *row |= u32::from((mask[byte] >> bit) & 1) << x;
            }
        }
        Some(rows)
    }

    /// The bytes `glPolygonStipple` reads (`pack` false) or `glGetPolygonStipple` writes
    /// (`pack` true) under the current pixel-store state: the length of the client memory a C
    /// binding hands to [`Context::polygon_stipple`] or [`Context::get_polygon_stipple`]
    /// (saturated at `usize::MAX` for absurd skips, which those calls then refuse).
    pub fn polygon_stipple_len(&self, pack: bool) -> usize {
        let store = &self.pixel_store;
        let layout = if pack {
            BitmapLayout::new(&store.pack, store.pack_lsb_first)
        } else {
            BitmapLayout::new(&store.unpack, store.unpack_lsb_first)
        };
        layout.end()
    }

    /// `glGetPolygonStipple`: the pattern packed into `out` as a 32x32 `GL_BITMAP` under the
    /// `GL_PACK_*` state; bits of `out` outside the image are left alone. `out` too short is
    /// `GL_INVALID_OPERATION`.
    pub fn get_polygon_stipple(&mut self, out: &mut [u8]) {
        if !self.check_outside_begin_end() {
            return;
        }
        let store = &self.pixel_store;
        let layout = BitmapLayout::new(&store.pack, store.pack_lsb_first);
        if layout.end() > out.len() {
            return self.record(GlError::InvalidOperation);
        }
        for (y, row) in self.raster.polygon_stipple_pattern.iter().enumerate() {
            for x in 0..32 {
                let (byte, bit) = layout.bit(x, y);
                let on = (row >> x) & 1 != 0;
                out[byte] = (out[byte] & !(1 << bit)) | (u8::from(on) << bit);
            }
        }
    }

    /// `glPolygonOffset`.
    pub fn polygon_offset(&mut self, factor: GLfloat, units: GLfloat) {
        compiled!(self, move |c| c.polygon_offset(factor, units));
        if self.check_outside_begin_end() {
            self.raster.offset_factor = factor;
            self.raster.offset_units = units;
        }
    }

    /// `glScissor`: a negative width or height is `GL_INVALID_VALUE`.
    pub fn scissor(&mut self, x: GLint, y: GLint, width: GLsizei, height: GLsizei) {
        compiled!(self, move |c| c.scissor(x, y, width, height));
        if !self.check_outside_begin_end() {
            return;
        }
        if width < 0 || height < 0 {
            return self.record(GlError::InvalidValue);
        }
        self.raster.scissor = [x, y, width, height];
    }

    /// `glViewport`: a negative width or height is `GL_INVALID_VALUE`; larger than
    /// `GL_MAX_VIEWPORT_DIMS` is clamped.
    pub fn viewport(&mut self, x: GLint, y: GLint, width: GLsizei, height: GLsizei) {
        compiled!(self, move |c| c.viewport(x, y, width, height));
        if !self.check_outside_begin_end() {
            return;
        }
        if width < 0 || height < 0 {
            return self.record(GlError::InvalidValue);
        }
        self.raster.viewport = [
            x,
            y,
            width.min(MAX_VIEWPORT_DIM),
            height.min(MAX_VIEWPORT_DIM),
        ];
    }

    /// `glDepthRange` (both clamped to [0, 1]).
    pub fn depth_range(&mut self, near: f64, far: f64) {
        compiled!(self, move |c| c.depth_range(near, far));
        if self.check_outside_begin_end() {
            self.raster.depth_range = [clamp01d(near), clamp01d(far)];
            self.bump(Group::DepthRange);
        }
    }

    /// `glClearColor` (clamped to [0, 1]).
    pub fn clear_color(&mut self, r: GLfloat, g: GLfloat, b: GLfloat, a: GLfloat) {
        compiled!(self, move |c| c.clear_color(r, g, b, a));
        if self.check_outside_begin_end() {
            self.raster.clear_color = [r, g, b, a].map(clamp01);
        }
    }

    /// `glClearDepth` (clamped to [0, 1]).
    pub fn clear_depth(&mut self, depth: f64) {
        compiled!(self, move |c| c.clear_depth(depth));
        if self.check_outside_begin_end() {
            self.raster.clear_depth = clamp01d(depth);
        }
    }

    /// `glClearStencil`.
    pub fn clear_stencil(&mut self, s: GLint) {
        compiled!(self, move |c| c.clear_stencil(s));
        if self.check_outside_begin_end() {
            self.raster.clear_stencil = s;
        }
    }

    /// `glHint`.
    pub fn hint(&mut self, target: GLenum, mode: GLenum) {
        compiled!(self, move |c| c.hint(target, mode));
        if !self.check_outside_begin_end() {
            return;
        }
        let Some(mode) = HintMode::from_gl(mode) else {
            return self.record(GlError::InvalidEnum);
        };
        let h = &mut self.hints;
        match target {
            gl::FRAGMENT_SHADER_DERIVATIVE_HINT => self.raster.derivative_hint = mode,
            gl::PERSPECTIVE_CORRECTION_HINT => h.perspective_correction = mode,
            gl::POINT_SMOOTH_HINT => h.point_smooth = mode,
            gl::LINE_SMOOTH_HINT => h.line_smooth = mode,
            gl::POLYGON_SMOOTH_HINT => h.polygon_smooth = mode,
            gl::FOG_HINT => h.fog = mode,
            gl::GENERATE_MIPMAP_HINT => h.generate_mipmap = mode,
            gl::TEXTURE_COMPRESSION_HINT => h.texture_compression = mode,
            _ => self.record(GlError::InvalidEnum),
        }
    }
}
