//! The context's framebuffer and how it renders: creation with a surface
//! ([`Context::with_framebuffer`], [`Context::with_options`]), the thread choice, the shared
//! JIT, `glClear`, `glReadPixels` and the image/PNG output.
//!
//! The framebuffer is one RGBA8 colour buffer with an optional 24-bit depth and 8-bit stencil
//! buffer, stored bottom row first as GL's window coordinates are. Draws complete before
//! the call returns, so `glFinish` has nothing to wait for.

use std::fmt;
use std::path::Path;
use std::sync::Arc;

use tessera_jit::{Jit, Precision};
use tessera_raster::limits::MAX_TARGET_SIZE;
use tessera_raster::state::Rect;
use tessera_raster::{ColorFormat, DepthFormat, Framebuffer, Renderer};

use crate::context::Context;
use crate::draw::{Scratch, DEFAULT_LOOP_BUDGET};
use crate::error::GlError;
use crate::gl::{self, GLbitfield, GLenum, GLint, GLsizei, GLuint};

/// Where a context's draws run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Threads {
    /// On the rayon pool of the calling thread: the pool the caller runs in, or rayon's
    /// global pool outside any. Many contexts can share one pool this way (a test runner
    /// with hundreds of contexts creates no pool per context).
    #[default]
    Caller,
    /// On a pool of this many threads that the context owns (0: one per core).
    Own(usize),
}

/// How [`Context::with_options`] makes a context.
#[derive(Clone)]
pub struct ContextOptions {
    /// Framebuffer width in pixels (1 to 8192).
    pub width: u32,
    /// Framebuffer height in pixels (1 to 8192).
    pub height: u32,
    /// Whether the framebuffer has a 24-bit depth and an 8-bit stencil buffer.
    pub depth_stencil: bool,
    /// Where draws run.
    pub threads: Threads,
    /// The JIT, shared with other contexts so that they share its compile cache; `None`
    /// creates one with default options at the first draw.
    pub jit: Option<Arc<Jit>>,
    /// The precision tier of the context's programs (each program can choose its own with
    /// [`Context::set_program_precision`]); it overrides the tier in the JIT's options.
    pub precision: Precision,
}

impl ContextOptions {
    /// A `width` x `height` surface with depth and stencil, drawn on the caller's pool, with
    /// a JIT of its own.
    pub fn new(width: u32, height: u32) -> Self {
        Self {
            width,
            height,
            depth_stencil: true,
            threads: Threads::Caller,
            jit: None,
            precision: Precision::Precise,
        }
    }
}

impl fmt::Debug for ContextOptions {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("ContextOptions")
            .field("width", &self.width)
            .field("height", &self.height)
            .field("depth_stencil", &self.depth_stencil)
            .field("threads", &self.threads)
            .field("shared_jit", &self.jit.is_some())
            .field("precision", &self.precision)
            .finish()
    }
}

/// Why a context could not be made.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ContextError {
    /// The framebuffer size is outside 1..=8192 in a dimension.
    BadSize {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
    },
    /// The thread pool could not be built.
    ThreadPool(String),
}

impl fmt::Display for ContextError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ContextError::BadSize { width, height } => write!(
                f,
                "framebuffer size {width}x{height} is outside 1..={MAX_TARGET_SIZE} in each \
                 dimension"
            ),
            ContextError::ThreadPool(m) => write!(f, "cannot build the thread pool: {m}"),
        }
    }
}

impl std::error::Error for ContextError {}

/// The output side of a context.
pub(crate) struct Output {
    pub fb: Option<Framebuffer>,
    /// `Some` for [`Threads::Own`].
    pub renderer: Option<Renderer>,
    pub jit: Option<Arc<Jit>>,
    /// The context's precision tier.
    pub precision: Precision,
    /// Draws shade on the reference interpreter (`crate::reference`).
    pub reference: bool,
    pub scratch: Scratch,
    pub last_failure: Option<String>,
    pub loop_budget: i64,
}

impl Default for Output {
    fn default() -> Self {
        Self {
            fb: None,
            renderer: None,
            jit: None,
            precision: Precision::Precise,
            reference: false,
            scratch: Scratch::default(),
            last_failure: None,
            loop_budget: DEFAULT_LOOP_BUDGET,
        }
    }
}

impl fmt::Debug for Output {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Output")
            .field("fb", &self.fb)
            .field("renderer", &self.renderer)
            .field("last_failure", &self.last_failure)
            .finish_non_exhaustive()
    }
}

fn renderer(threads: Threads) -> Result<Option<Renderer>, ContextError> {
    match threads {
        Threads::Caller => Ok(None),
        Threads::Own(n) => Renderer::new(n)
            .map(Some)
            .map_err(|e| ContextError::ThreadPool(e.to_string())),
    }
}

impl Context {
    /// A context made current on a `width` x `height` offscreen surface (RGBA8, with 24-bit
    /// depth and 8-bit stencil when `depth_stencil`): the viewport and scissor box are the
    /// whole surface, draws run on the caller's rayon pool ([`Threads::Caller`]) and the
    /// context has its own JIT. Sizes outside 1..=8192 are clamped into that range;
    /// [`Context::with_options`] reports them as an error instead.
    pub fn with_framebuffer(width: u32, height: u32, depth_stencil: bool) -> Context {
        let clamp = |v: u32| v.clamp(1, MAX_TARGET_SIZE);
        let opts = ContextOptions {
            depth_stencil,
            ..ContextOptions::new(clamp(width), clamp(height))
        };
        // Cannot fail: the size is in range and `Threads::Caller` builds no pool (were it
        // to, a context without a surface is still a working context).
        Self::with_options(opts).unwrap_or_default()
    }

    /// A context with a surface as [`Context::with_framebuffer`], with the thread choice and
    /// an optional shared JIT.
    pub fn with_options(opts: ContextOptions) -> Result<Context, ContextError> {
        let mut fb = Framebuffer::new(
            opts.width,
            opts.height,
            &[ColorFormat::Rgba8],
            opts.depth_stencil.then_some(DepthFormat::D24),
            opts.depth_stencil,
        )
        .map_err(|_| ContextError::BadSize {
            width: opts.width,
            height: opts.height,
        })?;
        // A new surface holds GL's clear values (black, depth 1, stencil 0).
        fb.clear_depth(1.0, None);
        let mut ctx = Context::new();
        ctx.output.renderer = renderer(opts.threads)?;
        ctx.output.jit = opts.jit;
        ctx.output.precision = opts.precision;
        ctx.output.fb = Some(fb);
        // The size was checked above, so it fits an i32.
        let (w, h) = (opts.width as i32, opts.height as i32);
        ctx.viewport(0, 0, w, h);
        ctx.scissor(0, 0, w, h);
        Ok(ctx)
    }

    /// Changes where this context's draws run (building the pool for [`Threads::Own`]).
    pub fn set_threads(&mut self, threads: Threads) -> Result<(), ContextError> {
        self.output.renderer = renderer(threads)?;
        Ok(())
    }

    /// The JIT this context compiles with (created at the first draw if none was given).
    pub fn jit(&self) -> Option<&Arc<Jit>> {
        self.output.jit.as_ref()
    }

    /// The precision tier of programs that have not chosen their own, and of the
    /// fixed-function programs.
    pub fn precision(&self) -> Precision {
        self.output.precision
    }

    /// Sets the context's precision tier; the next draw of each program recompiles it (or
    /// takes the other tier's kernels from the JIT's cache).
    pub fn set_precision(&mut self, precision: Precision) {
        self.output.precision = precision;
    }

    /// The tier `program` chose, `None` when it follows the context's.
    /// `GL_INVALID_VALUE`/`GL_INVALID_OPERATION` as `glGetProgramiv` for a bad name.
    pub fn program_precision(&mut self, program: GLuint) -> Option<Precision> {
        match self.objects.program(program) {
            Ok(p) => p.precision,
            Err(e) => {
                self.record(e);
                None
            }
        }
    }

    /// Chooses the tier of `program` (`None`: follow the context's), kept across relinks.
    /// `GL_INVALID_VALUE` for a name that is no object, `GL_INVALID_OPERATION` for a shader.
    pub fn set_program_precision(&mut self, program: GLuint, precision: Option<Precision>) {
        match self.objects.program_mut(program) {
            Ok(p) => p.precision = precision,
            Err(e) => self.record(e),
        }
    }

    /// The surface size, or `None` for a context made with [`Context::new`], which has no
    /// surface: its draws are validated and prepared but rasterize nothing.
    pub fn framebuffer_size(&self) -> Option<(u32, u32)> {
        self.output.fb.as_ref().map(|f| (f.width(), f.height()))
    }

    /// `glClear`: the buffers of `mask` (`GL_COLOR_BUFFER_BIT`, `GL_DEPTH_BUFFER_BIT`,
    /// `GL_STENCIL_BUFFER_BIT`; `GL_ACCUM_BUFFER_BIT` is accepted, there is no accumulation
    /// buffer) take the clear values, inside the scissor box when the scissor test is on,
    /// through the colour, depth and front stencil write masks. Other bits are
    /// `GL_INVALID_VALUE`; inside `glBegin`/`glEnd` `GL_INVALID_OPERATION`.
    pub fn clear(&mut self, mask: GLbitfield) {
        if !self.check_outside_begin_end() {
            return;
        }
        const ACCUM_BUFFER_BIT: GLbitfield = 0x200;
        let known =
            gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT | gl::STENCIL_BUFFER_BIT | ACCUM_BUFFER_BIT;
        if mask & !known != 0 {
            return self.record(GlError::InvalidValue);
        }
        let r = &self.raster;
        let Some(fb) = self.output.fb.as_mut() else {
            return;
        };
        let scissor = r
            .scissor_test
            .then(|| Rect::new(r.scissor[0], r.scissor[1], r.scissor[2], r.scissor[3]));
        if mask & gl::COLOR_BUFFER_BIT != 0 {
            fb.clear_color(0, r.clear_color, r.color_mask, scissor);
        }
        if mask & gl::DEPTH_BUFFER_BIT != 0 && r.depth_mask {
            fb.clear_depth(r.clear_depth, scissor);
        }
        if mask & gl::STENCIL_BUFFER_BIT != 0 {
            fb.clear_stencil(r.clear_stencil, r.stencil[0].write_mask, scissor);
        }
    }

    /// `glFinish`. Draws complete before they return, so there is nothing to wait for.
    pub fn finish(&mut self) {}

    /// `glFlush`; see [`Context::finish`].
    pub fn flush(&mut self) {}

    /// `glReadPixels(x, y, w, h, GL_RGBA, GL_UNSIGNED_BYTE)`: `w * h * 4` bytes, bottom row
    /// first. Pixels outside the surface (and every pixel of a context without one) read as
    /// zero, where GL leaves them undefined.
    pub fn read_pixels_rgba8(&self, x: u32, y: u32, w: u32, h: u32) -> Vec<u8> {
        let mut out = vec![0u8; w as usize * h as usize * 4];
        let Some(fb) = &self.output.fb else {
            return out;
        };
        let (fw, fh) = (fb.width(), fb.height());
        let (x1, y1) = (x.saturating_add(w).min(fw), y.saturating_add(h).min(fh));
        if x >= x1 || y >= y1 {
            return out;
        }
        let rect = Rect::new(x as i32, y as i32, (x1 - x) as i32, (y1 - y) as i32);
        let Some(inside) = fb.read_rgba8(0, rect) else {
            return out;
        };
        let row = (x1 - x) as usize * 4;
        for (r, src) in inside.chunks_exact(row).enumerate() {
            let at = r * w as usize * 4;
            out[at..at + row].copy_from_slice(src);
        }
        out
    }

    /// The depth in [0, 1] at window pixel (x, y) (`glReadPixels` of `GL_DEPTH_COMPONENT`,
    /// `GL_FLOAT`); NaN without a depth buffer or outside the surface.
    pub fn read_depth(&self, x: u32, y: u32) -> f32 {
        let rect = Rect::new(
            i32::try_from(x).unwrap_or(-1),
            i32::try_from(y).unwrap_or(-1),
            1,
            1,
        );
        self.output
            .fb
            .as_ref()
            .and_then(|fb| fb.read_depth(rect))
            .and_then(|v| v.first().copied())
            .unwrap_or(f32::NAN)
    }

    /// The stencil value at window pixel (x, y); `None` without a stencil buffer or outside
    /// the surface.
    pub fn read_stencil(&self, x: u32, y: u32) -> Option<u8> {
        let rect = Rect::new(i32::try_from(x).ok()?, i32::try_from(y).ok()?, 1, 1);
        self.output
            .fb
            .as_ref()?
            .read_stencil(rect)?
            .first()
            .copied()
    }

    /// `glReadPixels` in C's shape for the formats and types piglit reads: `GL_RGBA` or
    /// `GL_RGB` as `GL_UNSIGNED_BYTE` or `GL_FLOAT`, `GL_DEPTH_COMPONENT` as `GL_FLOAT`,
    /// `GL_STENCIL_INDEX` as `GL_UNSIGNED_BYTE`. Returns the bytes (floats in native byte
    /// order), rows bottom first, each row padded to `GL_PACK_ALIGNMENT`; pixels outside the
    /// surface read as zero. Negative sizes are `GL_INVALID_VALUE`, other formats and types
    /// `GL_INVALID_ENUM`, a missing depth or stencil buffer (or no surface)
    /// `GL_INVALID_OPERATION`; on error the result is empty.
    pub fn read_pixels(
        &mut self,
        x: GLint,
        y: GLint,
        width: GLsizei,
        height: GLsizei,
        format: GLenum,
        ty: GLenum,
    ) -> Vec<u8> {
        match self.try_read_pixels(x, y, width, height, format, ty) {
            Ok(v) => v,
            Err(e) => {
                self.record(e);
                Vec::new()
            }
        }
    }

    fn try_read_pixels(
        &self,
        x: GLint,
        y: GLint,
        width: GLsizei,
        height: GLsizei,
        format: GLenum,
        ty: GLenum,
    ) -> Result<Vec<u8>, GlError> {
        if self.immediate.is_some() {
            return Err(GlError::InvalidOperation);
        }
        if width < 0 || height < 0 {
            return Err(GlError::InvalidValue);
        }
        let (channels, float) = match (format, ty) {
            (gl::RGBA, gl::UNSIGNED_BYTE) => (4, false),
            (gl::RGBA, gl::FLOAT) => (4, true),
            (gl::RGB, gl::UNSIGNED_BYTE) => (3, false),
            (gl::RGB, gl::FLOAT) => (3, true),
            (gl::DEPTH_COMPONENT, gl::FLOAT) => (1, true),
            (gl::STENCIL_INDEX, gl::UNSIGNED_BYTE) => (1, false),
            _ => return Err(GlError::InvalidEnum),
        };
        let fb = self.output.fb.as_ref().ok_or(GlError::InvalidOperation)?;
        if format == gl::DEPTH_COMPONENT && fb.depth_format().is_none()
            || format == gl::STENCIL_INDEX && !fb.has_stencil()
        {
            return Err(GlError::InvalidOperation);
        }
        let (w, h) = (width as usize, height as usize);
        let pixel = channels * if float { 4 } else { 1 };
        let align = self.pixel_store.pack.alignment.clamp(1, 8) as usize;
        let row = (w * pixel).div_ceil(align) * align;
        let total = row.checked_mul(h).ok_or(GlError::OutOfMemory)?;
        let mut out = Vec::new();
        out.try_reserve_exact(total)
            .map_err(|_| GlError::OutOfMemory)?;
        out.resize(total, 0);
        // The part of the rectangle inside the surface, read in one piece.
        let x0 = i64::from(x).max(0);
        let y0 = i64::from(y).max(0);
        let x1 = (i64::from(x) + w as i64).min(i64::from(fb.width()));
        let y1 = (i64::from(y) + h as i64).min(i64::from(fb.height()));
        if x0 >= x1 || y0 >= y1 {
            return Ok(out);
        }
        let rect = Rect::new(x0 as i32, y0 as i32, (x1 - x0) as i32, (y1 - y0) as i32);
        let iw = (x1 - x0) as usize;
        let bytes: Vec<u8> = match (format, float) {
            (gl::DEPTH_COMPONENT, _) => fb
                .read_depth(rect)
                .unwrap_or_default()
                .iter()
                .flat_map(|d| d.to_ne_bytes())
                .collect(),
            (gl::STENCIL_INDEX, _) => fb.read_stencil(rect).unwrap_or_default(),
            (_, true) => fb
                .read_rgba_f32(0, rect)
                .unwrap_or_default()
                .chunks_exact(4)
                .flat_map(|c| c[..channels].iter().flat_map(|v| v.to_ne_bytes()))
                .collect(),
            (_, false) => fb
                .read_rgba8(0, rect)
                .unwrap_or_default()
                .chunks_exact(4)
                .flat_map(|c| c[..channels].to_vec())
                .collect(),
        };
        let src_row = iw * pixel;
        let dx = (x0 - i64::from(x)) as usize * pixel;
        for (j, src) in bytes.chunks_exact(src_row).enumerate() {
            let at = (j + (y0 - i64::from(y)) as usize) * row + dx;
            out[at..at + src_row].copy_from_slice(src);
        }
        Ok(out)
    }

    /// The colour buffer as an image, top row first (a 1x1 black image for a context
    /// without a surface).
    pub fn image(&self) -> image::RgbaImage {
        self.output
            .fb
            .as_ref()
            .and_then(|fb| {
                let px = fb.image_top_down(0)?;
                image::RgbaImage::from_raw(fb.width(), fb.height(), px)
            })
            .unwrap_or_else(|| image::RgbaImage::new(1, 1))
    }

    /// Writes [`Context::image`] to `path` as PNG.
    pub fn save_png(&self, path: impl AsRef<Path>) -> Result<(), image::ImageError> {
        self.image().save_with_format(path, image::ImageFormat::Png)
    }
}
