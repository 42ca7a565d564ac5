//! The GL context: all state, the error flag, and `glEnable`/`glDisable`/`glIsEnabled`.
//!
//! The API is spread over the modules by concern, each adding `impl Context` blocks (as
//! Mesa's `main/` spreads `gl_context`): [`crate::objects`] (shaders and programs),
//! [`crate::uniforms`], [`crate::attribs`] (current values, immediate mode, vertex arrays),
//! [`crate::buffer`], [`crate::matrix`], [`crate::fixed_state`] (lighting, fog, raster state),
//! [`crate::texture`], [`crate::query`], [`crate::lists`] (display lists, and the line that
//! compiles each call into one), [`crate::share`].

use crate::attribs::{Arrays, Current, Immediate, ImmediatePrimitive};
use crate::buffer::Buffers;
use crate::error::GlError;
use crate::fbo::Fbos;
use crate::fixed::FixedCache;
use crate::fixed_state::fog::Fog;
use crate::fixed_state::lighting::Lighting;
use crate::fixed_state::raster::{Hints, RasterState};
use crate::fixed_state::{Generations, Group};
use crate::gl::{self, GLboolean, GLenum};
use crate::lists::{compiled, ListState};
use crate::matrix::Transform;
use crate::objects::Objects;
use crate::options::Output;
use crate::share::ShareGroup;
use crate::texture::{PixelStore, Textures};
use tessera_glsl::uniform_state::limits::{MAX_CLIP_PLANES, MAX_LIGHTS};

/// An OpenGL 2.1 compatibility context.
///
/// Create one with [`Context::new`]; every GL call is a method. Calls never panic: invalid
/// arguments record an error that [`Context::get_error`] returns, exactly as in C. Where C
/// passes a pointer and a count, Rust passes a slice; a slice shorter than the count the
/// call would read is `GL_INVALID_VALUE` (C would read past the end).
pub struct Context {
    pub(crate) error: Option<GlError>,
    pub(crate) immediate: Option<Immediate>,
    /// The primitive of the last `glEnd`, for the draw path.
    pub(crate) submitted: Option<ImmediatePrimitive>,
    pub(crate) objects: Objects,
    pub(crate) arb: crate::arb_program::ArbState,
    pub(crate) transform: Transform,
    pub(crate) lighting: Lighting,
    pub(crate) fog: Fog,
    pub(crate) raster: RasterState,
    pub(crate) hints: Hints,
    pub(crate) textures: Textures,
    pub(crate) pixel_store: PixelStore,
    pub(crate) arrays: Arrays,
    pub(crate) buffers: Buffers,
    pub(crate) current: Current,
    pub(crate) gens: Generations,
    pub(crate) fixed: FixedCache,
    pub(crate) output: Output,
    pub(crate) fbo: Fbos,
    pub(crate) lists: ListState,
    pub(crate) share: ShareGroup,
    pub(crate) pixel: crate::pixel::PixelState,
    pub(crate) render: crate::feedback::RenderState,
    pub(crate) eval: crate::eval::EvalState,
    pub(crate) color_ops: crate::color_ops::ColorOps,
    pub(crate) color_clamp: crate::color_clamp::ColorClamp,
    pub(crate) queries: crate::queries::Queries,
    pub(crate) attrib_stacks: crate::attrib_stack::AttribStacks,
}

impl Default for Context {
    fn default() -> Self {
        Self::new()
    }
}

impl Context {
    /// A context in GL's initial state with no surface: draws are validated and prepared
    /// (errors, state packing, fixed-function generation) but rasterize nothing, and the
    /// viewport and scissor box are (0, 0, 0, 0). [`Context::with_framebuffer`] makes one
    /// that renders.
    pub fn new() -> Self {
        Self {
            error: None,
            immediate: None,
            submitted: None,
            objects: Objects::default(),
            arb: Default::default(),
            transform: Transform::default(),
            lighting: Lighting::default(),
            fog: Fog::default(),
            raster: RasterState::default(),
            hints: Hints::default(),
            textures: Textures::default(),
            pixel_store: PixelStore::default(),
            arrays: Arrays::default(),
            buffers: Buffers::default(),
            current: Current::default(),
            gens: Generations::default(),
            fixed: FixedCache::default(),
            output: Output::default(),
            fbo: Fbos::default(),
            lists: ListState::default(),
            share: ShareGroup::default(),
            pixel: crate::pixel::PixelState::default(),
            render: crate::feedback::RenderState::default(),
            eval: crate::eval::EvalState::default(),
            color_ops: Default::default(),
            color_clamp: Default::default(),
            queries: Default::default(),
            attrib_stacks: Default::default(),
        }
    }

    /// `glGetError`: the oldest error recorded since the last call, or `None`
    /// (`GL_NO_ERROR`); clears it.
    pub fn get_error(&mut self) -> Option<GlError> {
        self.error.take()
    }

    /// Records `e` unless an unread error is pending (GL keeps the first).
    pub(crate) fn record(&mut self, e: GlError) {
        if self.error.is_none() {
            self.error = Some(e);
        }
    }

    /// Records `e` as a GL call would (unless an unread error is pending): for bindings
    /// that detect an error outside the engine, such as a panic caught at a C boundary or
    /// an entry point the engine does not provide.
    pub fn record_error(&mut self, e: GlError) {
        self.record(e);
    }

    /// Whether a `glBegin` is open.
    pub fn in_begin_end(&self) -> bool {
        self.immediate.is_some()
    }

    /// For calls GL forbids between `glBegin` and `glEnd`: records `GL_INVALID_OPERATION` and
    /// returns false inside, true outside.
    pub(crate) fn check_outside_begin_end(&mut self) -> bool {
        if self.immediate.is_some() {
            self.record(GlError::InvalidOperation);
            false
        } else {
            true
        }
    }

    /// `glEnable`.
    pub fn enable(&mut self, cap: GLenum) {
        self.set_capability(cap, true);
    }

    /// `glDisable`.
    pub fn disable(&mut self, cap: GLenum) {
        self.set_capability(cap, false);
    }

    /// `glIsEnabled`: false (and `GL_INVALID_ENUM`) for an unknown capability; the
    /// client-array capabilities (`GL_VERTEX_ARRAY`, ...) are answered too.
    pub fn is_enabled(&mut self, cap: GLenum) -> GLboolean {
        if !self.check_outside_begin_end() {
            return false;
        }
        if let Some(v) = self.client_capability(cap) {
            return v;
        }
        match self.capability(cap) {
            Ok(v) => v,
            Err(e) => {
                self.record(e);
                false
            }
        }
    }

    fn set_capability(&mut self, cap: GLenum, on: bool) {
        compiled!(self, move |c| c.set_capability(cap, on));
        if !self.check_outside_begin_end() {
            return;
        }
        if let Err(e) = self.write_capability(cap, on) {
            self.record(e);
        }
    }

    /// The value of server capability `cap`.
    pub(crate) fn capability(&self, cap: GLenum) -> Result<bool, GlError> {
        if let Some(v) = self.eval.capability(cap) {
            return Ok(v);
        }
        if let Some(v) = self.arb_capability(cap) {
            return Ok(v);
        }
        let r = &self.raster;
        let l = &self.lighting;
        Ok(match cap {
            gl::DEPTH_TEST => r.depth_test,
            gl::STENCIL_TEST => r.stencil_test,
            gl::BLEND => r.blend,
            gl::ALPHA_TEST => r.alpha_test,
            gl::CULL_FACE => r.cull,
            gl::SCISSOR_TEST => r.scissor_test,
            gl::DITHER => r.dither,
            gl::MULTISAMPLE => r.multisample,
            gl::SAMPLE_ALPHA_TO_COVERAGE => r.alpha_to_coverage,
            gl::SAMPLE_ALPHA_TO_ONE => r.alpha_to_one,
            gl::SAMPLE_COVERAGE => r.sample_coverage,
            gl::POINT_SMOOTH => r.point.smooth,
            gl::POINT_SPRITE => r.point.sprite,
            gl::LINE_SMOOTH => r.line_smooth,
            gl::LINE_STIPPLE => r.line_stipple,
            gl::POLYGON_STIPPLE => r.polygon_stipple,
            gl::POLYGON_SMOOTH => r.polygon_smooth,
            gl::POLYGON_OFFSET_POINT => r.offset_enable[0],
            gl::POLYGON_OFFSET_LINE => r.offset_enable[1],
            gl::POLYGON_OFFSET_FILL => r.offset_enable[2],
            gl::VERTEX_PROGRAM_POINT_SIZE => r.program_point_size,
            gl::VERTEX_PROGRAM_TWO_SIDE => r.program_two_side,
            gl::LIGHTING => l.enabled,
            gl::COLOR_MATERIAL => l.color_material,
            gl::NORMALIZE => l.normalize,
            gl::RESCALE_NORMAL => l.rescale_normal,
            gl::FOG => self.fog.enabled,
            gl::COLOR_SUM => self.textures.color_sum,
            gl::COLOR_LOGIC_OP => self.color_ops.logic_op,
            gl::INDEX_LOGIC_OP => self.color_ops.index_logic_op,
            c if c.wrapping_sub(gl::LIGHT0) < MAX_LIGHTS => {
                l.lights[(c - gl::LIGHT0) as usize].enabled
            }
            c if c.wrapping_sub(gl::CLIP_PLANE0) < MAX_CLIP_PLANES => {
                self.transform.clip_enabled[(c - gl::CLIP_PLANE0) as usize]
            }
            _ => return self.textures.unit_capability(cap),
        })
    }

    pub(crate) fn write_capability(&mut self, cap: GLenum, on: bool) -> Result<(), GlError> {
        if self.eval.set_capability(cap, on) || self.set_arb_capability(cap, on) {
            return Ok(());
        }
        let r = &mut self.raster;
        match cap {
            gl::DEPTH_TEST => r.depth_test = on,
            gl::STENCIL_TEST => r.stencil_test = on,
            gl::BLEND => r.blend = on,
            gl::ALPHA_TEST => r.alpha_test = on,
            gl::CULL_FACE => r.cull = on,
            gl::SCISSOR_TEST => r.scissor_test = on,
            gl::DITHER => r.dither = on,
            gl::MULTISAMPLE => r.multisample = on,
            gl::SAMPLE_ALPHA_TO_COVERAGE => r.alpha_to_coverage = on,
            gl::SAMPLE_ALPHA_TO_ONE => r.alpha_to_one = on,
            gl::SAMPLE_COVERAGE => r.sample_coverage = on,
            gl::POINT_SMOOTH => r.point.smooth = on,
            gl::POINT_SPRITE => r.point.sprite = on,
            gl::LINE_SMOOTH => r.line_smooth = on,
            gl::LINE_STIPPLE => r.line_stipple = on,
            gl::POLYGON_STIPPLE => r.polygon_stipple = on,
            gl::POLYGON_SMOOTH => r.polygon_smooth = on,
            gl::POLYGON_OFFSET_POINT => r.offset_enable[0] = on,
            gl::POLYGON_OFFSET_LINE => r.offset_enable[1] = on,
            gl::POLYGON_OFFSET_FILL => r.offset_enable[2] = on,
            gl::VERTEX_PROGRAM_POINT_SIZE => r.program_point_size = on,
            gl::VERTEX_PROGRAM_TWO_SIDE => r.program_two_side = on,
            gl::LIGHTING => self.lighting.enabled = on,
            gl::COLOR_MATERIAL => {
                self.lighting.color_material = on;
                self.sync_color_material();
            }
            gl::NORMALIZE => self.lighting.normalize = on,
            gl::RESCALE_NORMAL => self.lighting.rescale_normal = on,
            gl::FOG => self.fog.enabled = on,
            gl::COLOR_SUM => self.textures.color_sum = on,
            gl::COLOR_LOGIC_OP => self.color_ops.logic_op = on,
            gl::INDEX_LOGIC_OP => self.color_ops.index_logic_op = on,
            c if c.wrapping_sub(gl::LIGHT0) < MAX_LIGHTS => {
                self.lighting.lights[(c - gl::LIGHT0) as usize].enabled = on;
                self.bump(Group::Lights);
            }
            c if c.wrapping_sub(gl::CLIP_PLANE0) < MAX_CLIP_PLANES => {
                self.transform.clip_enabled[(c - gl::CLIP_PLANE0) as usize] = on;
            }
            _ => return self.textures.set_unit_capability(cap, on),
        }
        Ok(())
    }
}
