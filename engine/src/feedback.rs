//! Render modes (OpenGL 2.1 sections 5.2 and 5.3): `glRenderMode`, selection
//! (`glSelectBuffer`, the name stack: `glInitNames`, `glPushName`, `glPopName`,
//! `glLoadName`) and feedback (`glFeedbackBuffer`, `glPassThrough`).
//!
//! **Where primitives come from.** In `GL_SELECT` and `GL_FEEDBACK` a draw runs the drawing
//! path up to setup — the same fetch, the same vertex kernels (JIT or reference
//! interpreter, so fixed-function lighting and texture matrices are the real ones), the
//! rasterizer's own assembly and clipper — through `tessera_raster::feedback::feedback`,
//! and the primitives that survive clipping and culling come here as [`FedPrimitive`]s
//! instead of being rasterized. Quads and polygons reach feedback as the triangles the
//! rasterizer draws (Mesa's feedback also reports triangles). `glBitmap`, `glDrawPixels`
//! and `glCopyPixels` with a valid raster position report it as their one vertex.
//!
//! **The buffers.** GL writes to client memory given by pointer; the engine owns the buffer
//! instead: [`Context::select_buffer`] and [`Context::feedback_buffer`] take its size, and
//! [`Context::selection_values`] and [`Context::feedback_values`] return what the last
//! session wrote, for a C binding to copy to the application's pointer when
//! [`Context::render_mode`] returns (GL leaves the buffer's contents undefined before).
//!
//! `glPolygonMode` applies as in drawing: outlines are reported as the boundary edges the
//! edge flags leave (`GL_LINE_RESET_TOKEN` first), points as their vertices.
//!
//! **Deviations.** A vertex stage that writes no `gl_FrontColor` or `gl_TexCoord[0]`
//! reports (0, 0, 0, 1) for them; in particular the generated fixed-function stage writes
//! the coordinates of texture units that sample a complete texture only (Mesa makes its
//! fixed-function stage write set 0 in feedback mode). Polygon outlines and points of
//! two-sided lit polygons report the front colour. Colour-index mode does not exist.

use crate::context::Context;
use crate::error::GlError;
use crate::gl::{self, GLenum, GLfloat, GLint, GLsizei, GLuint};
use crate::lists::compiled;

/// `GL_MAX_NAME_STACK_DEPTH`.
pub const MAX_NAME_STACK_DEPTH: usize = 64;

/// `glRenderMode`'s modes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum RenderMode {
    /// `GL_RENDER`: primitives are rasterized.
    #[default]
    Render,
    /// `GL_SELECT`: primitives make hit records.
    Select,
    /// `GL_FEEDBACK`: primitives are written to the feedback buffer.
    Feedback,
}

impl RenderMode {
    fn to_gl(self) -> GLenum {
        match self {
            RenderMode::Render => gl::RENDER,
            RenderMode::Select => gl::SELECT,
            RenderMode::Feedback => gl::FEEDBACK,
        }
    }
}

/// One vertex of a primitive in window coordinates, with the values feedback reports.
#[derive(Clone, Copy, Debug)]
pub(crate) struct FedVertex {
    /// Window x, y, z and clip w.
    pub window: [f32; 4],
    /// The colour after lighting, clamped.
    pub color: [f32; 4],
    /// Texture coordinate set 0 after the texture matrix.
    pub tex: [f32; 4],
}

/// A primitive that reached the render-mode sink.
#[derive(Clone, Debug)]
pub(crate) struct FedPrimitive {
    /// `GL_POINT_TOKEN`, `GL_LINE_TOKEN`, `GL_LINE_RESET_TOKEN`, `GL_POLYGON_TOKEN`,
    /// `GL_BITMAP_TOKEN`, `GL_DRAW_PIXEL_TOKEN` or `GL_COPY_PIXEL_TOKEN`.
    pub token: GLenum,
    pub vertices: Vec<FedVertex>,
}

/// The render-mode state of a context.
#[derive(Debug, Default)]
pub(crate) struct RenderState {
    pub mode: RenderMode,
    /// `glSelectBuffer`'s size, and the values of the current or last session.
    select_size: Option<usize>,
    select: Vec<GLuint>,
    /// Values a session tried to write (more than the size on overflow).
    select_count: usize,
    hits: i64,
    names: Vec<GLuint>,
    hit: Option<(f32, f32)>,
    /// `glFeedbackBuffer`'s size and type.
    feedback_size: Option<usize>,
    feedback_type: GLenum,
    feedback: Vec<GLfloat>,
    feedback_count: usize,
}

impl RenderState {
    fn write_select(&mut self, v: GLuint) {
        if self.select_size.is_some_and(|n| self.select.len() < n) {
            self.select.push(v);
        }
        self.select_count += 1;
    }

    fn write_feedback(&mut self, v: GLfloat) {
        if self.feedback_size.is_some_and(|n| self.feedback.len() < n) {
            self.feedback.push(v);
        }
        self.feedback_count += 1;
    }

    /// Section 5.2: the hit record of the names on the stack, written when the stack
    /// changes or selection ends after a hit.
    fn flush_hit(&mut self) {
        let Some((lo, hi)) = self.hit.take() else {
            return;
        };
        // Window z in [0, 1] scaled to [0, 2^32 - 1], rounded (section 5.2 says "scaled",
        // Mesa rounds too).
        let scale = |z: f32| (f64::from(z.clamp(0.0, 1.0)) * 4294967295.0).round() as GLuint;
        let names = std::mem::take(&mut self.names);
        self.write_select(names.len() as GLuint);
        self.write_select(scale(lo));
        self.write_select(scale(hi));
        for &n in &names {
            self.write_select(n);
        }
        self.names = names;
        self.hits += 1;
    }

    fn hit_z(&mut self, z: f32) {
        let (lo, hi) = self.hit.get_or_insert((z, z));
        *lo = lo.min(z);
        *hi = hi.max(z);
    }

    fn feedback_vertex(&mut self, v: &FedVertex) {
        let ty = self.feedback_type;
        let n_pos = match ty {
            gl::TWO_D => 2,
            gl::FOUR_D_COLOR_TEXTURE => 4,
            _ => 3,
        };
        for &x in &v.window[..n_pos] {
            self.write_feedback(x);
        }
        if matches!(
            ty,
            gl::THREE_D_COLOR | gl::THREE_D_COLOR_TEXTURE | gl::FOUR_D_COLOR_TEXTURE
        ) {
            for &c in &v.color {
                self.write_feedback(c);
            }
        }
        if matches!(ty, gl::THREE_D_COLOR_TEXTURE | gl::FOUR_D_COLOR_TEXTURE) {
            for &t in &v.tex {
                self.write_feedback(t);
            }
        }
    }

    /// Takes one primitive in the current render mode.
    pub fn take(&mut self, p: &FedPrimitive) {
        match self.mode {
            RenderMode::Render => {}
            RenderMode::Select => {
                for v in &p.vertices {
                    self.hit_z(v.window[2]);
                }
            }
            RenderMode::Feedback => {
                self.write_feedback(p.token as GLfloat);
                if p.token == gl::POLYGON_TOKEN {
                    self.write_feedback(p.vertices.len() as GLfloat);
                }
                for v in &p.vertices {
                    self.feedback_vertex(v);
                }
            }
        }
    }
}

impl Context {
    /// `glRenderMode`: switches to `mode` and returns, for the mode left, the number of hit
    /// records (`GL_SELECT`) or of values (`GL_FEEDBACK`) written, -1 when the buffer
    /// overflowed, 0 for `GL_RENDER`. `GL_INVALID_ENUM` for another mode,
    /// `GL_INVALID_OPERATION` inside `glBegin`/`glEnd` or when entering a mode whose buffer
    /// was never specified; an erroneous call returns 0 and changes nothing.
    pub fn render_mode(&mut self, mode: GLenum) -> GLint {
        if !self.check_outside_begin_end() {
            return 0;
        }
        let new = match mode {
            gl::RENDER => RenderMode::Render,
            gl::SELECT => RenderMode::Select,
            gl::FEEDBACK => RenderMode::Feedback,
            _ => {
                self.record(GlError::InvalidEnum);
                return 0;
            }
        };
        let r = &mut self.render;
        let missing = match new {
            RenderMode::Select => r.select_size.is_none(),
            RenderMode::Feedback => r.feedback_size.is_none(),
            RenderMode::Render => false,
        };
        if missing {
            self.record(GlError::InvalidOperation);
            return 0;
        }
        let result = match r.mode {
            RenderMode::Render => 0,
            RenderMode::Select => {
                r.flush_hit();
                let over = r.select_size.is_some_and(|n| r.select_count > n);
                let hits = if over { -1 } else { r.hits };
                r.names.clear();
                hits.clamp(-1, i64::from(GLint::MAX)) as GLint
            }
            RenderMode::Feedback => {
                let over = r.feedback_size.is_some_and(|n| r.feedback_count > n);
                if over {
                    -1
                } else {
                    r.feedback_count.min(GLint::MAX as usize) as GLint
                }
            }
        };
        match new {
            RenderMode::Select => {
                r.select.clear();
                r.select_count = 0;
                r.hits = 0;
                r.hit = None;
            }
            RenderMode::Feedback => {
                r.feedback.clear();
                r.feedback_count = 0;
            }
            RenderMode::Render => {}
        }
        r.mode = new;
        result
    }

    /// `glSelectBuffer` with a buffer of `size` values the engine owns (read it with
    /// [`Context::selection_values`]). `GL_INVALID_VALUE` for a negative size,
    /// `GL_INVALID_OPERATION` in `GL_SELECT` mode or inside `glBegin`/`glEnd`.
    pub fn select_buffer(&mut self, size: GLsizei) {
        if !self.check_outside_begin_end() {
            return;
        }
        if size < 0 {
            return self.record(GlError::InvalidValue);
        }
        if self.render.mode == RenderMode::Select {
            return self.record(GlError::InvalidOperation);
        }
        let r = &mut self.render;
        r.select_size = Some(size as usize);
        r.select.clear();
        r.select_count = 0;
    }

    /// The values selection wrote since `GL_SELECT` was entered (at most the buffer's
    /// size): hit records of the name count, the minimum and maximum window z scaled to
    /// `[0, 2^32 - 1]`, and the names, bottom of the stack first.
    pub fn selection_values(&self) -> &[GLuint] {
        &self.render.select
    }

    /// `glFeedbackBuffer` with a buffer of `size` values the engine owns (read it with
    /// [`Context::feedback_values`]) and vertex type `ty` (`GL_2D`, `GL_3D`, `GL_3D_COLOR`,
    /// `GL_3D_COLOR_TEXTURE`, `GL_4D_COLOR_TEXTURE`; `gl::TWO_D` ... in Rust).
    /// `GL_INVALID_ENUM` for another type,
    /// `GL_INVALID_VALUE` for a negative size, `GL_INVALID_OPERATION` in `GL_FEEDBACK` mode
    /// or inside `glBegin`/`glEnd`.
    pub fn feedback_buffer(&mut self, size: GLsizei, ty: GLenum) {
        if !self.check_outside_begin_end() {
            return;
        }
        if !matches!(
            ty,
            gl::TWO_D
                | gl::THREE_D
                | gl::THREE_D_COLOR
                | gl::THREE_D_COLOR_TEXTURE
                | gl::FOUR_D_COLOR_TEXTURE
        ) {
            return self.record(GlError::InvalidEnum);
        }
        if size < 0 {
            return self.record(GlError::InvalidValue);
        }
        if self.render.mode == RenderMode::Feedback {
            return self.record(GlError::InvalidOperation);
        }
        let r = &mut self.render;
        r.feedback_size = Some(size as usize);
        r.feedback_type = ty;
        r.feedback.clear();
        r.feedback_count = 0;
    }

    /// The values feedback wrote since `GL_FEEDBACK` was entered (at most the buffer's
    /// size), tokens as floats.
    pub fn feedback_values(&self) -> &[GLfloat] {
        &self.render.feedback
    }

    /// `glPassThrough`: in `GL_FEEDBACK` mode writes `GL_PASS_THROUGH_TOKEN` and `token`;
    /// ignored in the other modes.
    pub fn pass_through(&mut self, token: GLfloat) {
        compiled!(self, move |c| c.pass_through(token));
        if !self.check_outside_begin_end() {
            return;
        }
        if self.render.mode == RenderMode::Feedback {
            self.render
                .write_feedback(gl::PASS_THROUGH_TOKEN as GLfloat);
            self.render.write_feedback(token);
        }
    }

    /// `glInitNames`: empties the name stack (writing the pending hit record); ignored
    /// outside `GL_SELECT`.
    pub fn init_names(&mut self) {
        compiled!(self, move |c| c.init_names());
        if self.name_stack_call() {
            self.render.flush_hit();
            self.render.names.clear();
        }
    }

    /// `glPushName`: `GL_STACK_OVERFLOW` when the stack holds `GL_MAX_NAME_STACK_DEPTH`
    /// names; ignored outside `GL_SELECT`.
    pub fn push_name(&mut self, name: GLuint) {
        compiled!(self, move |c| c.push_name(name));
        if self.name_stack_call() {
            self.render.flush_hit();
            if self.render.names.len() >= MAX_NAME_STACK_DEPTH {
                return self.record(GlError::StackOverflow);
            }
            self.render.names.push(name);
        }
    }

    /// `glPopName`: `GL_STACK_UNDERFLOW` on an empty stack; ignored outside `GL_SELECT`.
    pub fn pop_name(&mut self) {
        compiled!(self, move |c| c.pop_name());
        if self.name_stack_call() {
            self.render.flush_hit();
            if self.render.names.pop().is_none() {
                self.record(GlError::StackUnderflow);
            }
        }
    }

    /// `glLoadName`: replaces the top of the stack; `GL_INVALID_OPERATION` on an empty
    /// stack; ignored outside `GL_SELECT`.
    pub fn load_name(&mut self, name: GLuint) {
        compiled!(self, move |c| c.load_name(name));
        if self.name_stack_call() {
            if self.render.names.is_empty() {
                return self.record(GlError::InvalidOperation);
            }
            self.render.flush_hit();
            if let Some(top) = self.render.names.last_mut() {
                *top = name;
            }
        }
    }

    /// For the name-stack calls: false (with `GL_INVALID_OPERATION` inside
    /// `glBegin`/`glEnd`) when the call does nothing.
    fn name_stack_call(&mut self) -> bool {
        self.check_outside_begin_end() && self.render.mode == RenderMode::Select
    }

    /// For `glBitmap`, `glDrawPixels` and `glCopyPixels` with a valid raster position:
    /// outside `GL_RENDER` reports the raster position as primitive `token` and returns
    /// true (the rectangle is not drawn).
    pub(crate) fn pixel_primitive(&mut self, token: GLenum) -> bool {
        if self.render.mode == RenderMode::Render {
            return false;
        }
        let rp = &self.pixel.raster;
        let p = FedPrimitive {
            token,
            vertices: vec![FedVertex {
                window: rp.window,
                color: rp.color,
                tex: rp.tex_coords[0],
            }],
        };
        self.render.take(&p);
        true
    }

    /// The `glGet` values of this module, if `pname` is one.
    pub(crate) fn render_mode_query(&self, pname: GLenum) -> Option<i64> {
        let r = &self.render;
        Some(match pname {
            gl::RENDER_MODE => i64::from(r.mode.to_gl()),
            gl::NAME_STACK_DEPTH => r.names.len() as i64,
            gl::MAX_NAME_STACK_DEPTH => MAX_NAME_STACK_DEPTH as i64,
            gl::SELECTION_BUFFER_SIZE => r.select_size.unwrap_or(0) as i64,
            gl::FEEDBACK_BUFFER_SIZE => r.feedback_size.unwrap_or(0) as i64,
            gl::FEEDBACK_BUFFER_TYPE => i64::from(if r.feedback_size.is_some() {
                r.feedback_type
            } else {
                gl::TWO_D
            }),
            _ => return None,
        })
    }
}

/// Where a program's vertex stage writes what feedback reports.
pub(crate) struct FedSlots {
    front: Option<usize>,
    back: Option<usize>,
    tex: Option<usize>,
    two_side: bool,
    /// `GL_CLAMP_VERTEX_COLOR` applies ([`crate::color_clamp`]).
    clamp: bool,
}

impl FedSlots {
    /// The slots of `program`'s vertex outputs; `two_side` as the draw's raster state says
    /// (back-facing polygons then report `gl_BackColor`), colours clamped when `clamp`.
    pub fn of(program: &tessera_glsl::program::Program, two_side: bool, clamp: bool) -> Self {
        let find = |name: &str| program.vertex.outputs.iter().position(|o| o.name == name);
        Self {
            front: find("gl_FrontColor.x"),
            back: find("gl_BackColor.x"),
            tex: find("gl_TexCoord[0].x"),
            two_side,
            clamp,
        }
    }

    /// `p` as the render-mode sink takes it.
    pub fn primitive(&self, p: &tessera_raster::feedback::FeedbackPrimitive<'_>) -> FedPrimitive {
        use tessera_raster::feedback::FeedbackKind as K;
        let (token, back) = match p.kind {
            K::Point => (gl::POINT_TOKEN, false),
            K::Line { reset: true } => (gl::LINE_RESET_TOKEN, false),
            K::Line { reset: false } => (gl::LINE_TOKEN, false),
            K::Polygon { front } => (gl::POLYGON_TOKEN, self.two_side && !front),
        };
        let color_slot = if back {
            self.back.or(self.front)
        } else {
            self.front
        };
        let four = |o: &[f32], s: Option<usize>| -> Option<[f32; 4]> {
            let s = s?;
            o.get(s..s + 4).map(|v| [v[0], v[1], v[2], v[3]])
        };
        let vertices = p
            .vertices
            .iter()
            .map(|v| FedVertex {
                window: v.window.map(|x| x as f32),
                color: four(v.outputs, color_slot).map_or([0.0, 0.0, 0.0, 1.0], |c| {
                    if self.clamp {
                        c.map(|x| x.clamp(0.0, 1.0))
                    } else {
                        c
                    }
                }),
                tex: four(v.outputs, self.tex).unwrap_or([0.0, 0.0, 0.0, 1.0]),
            })
            .collect();
        FedPrimitive { token, vertices }
    }
}
