//! How a context is made and where it runs: [`ContextOptions`] (surface size, depth and
//! stencil, [`Threads`], a shared JIT, the precision tier), [`Context::with_framebuffer`] and
//! [`Context::with_options`], the thread choice, the JIT and the precision tiers of the
//! context and of each program. The surface itself, `glClear` and the read-backs are in
//! [`crate::framebuffer`].

use std::fmt;
use std::sync::Arc;

use tessera_jit::{Jit, Knobs, Precision};
use tessera_raster::limits::MAX_TARGET_SIZE;
use tessera_raster::{ColorFormat, DepthFormat, Framebuffer, Renderer};

use crate::context::Context;
use crate::draw::{Scratch, DEFAULT_LOOP_BUDGET};
use crate::gl::GLuint;
use crate::share::ShareGroup;

/// The largest surface side a context accepts ([`Context::with_options`]), the rasterizer's
/// target limit (`GL_MAX_VIEWPORT_DIMS`).
pub const MAX_SURFACE_SIZE: u32 = MAX_TARGET_SIZE;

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
    /// The colour buffer's format.
    pub color: ColorFormat,
    /// The depth buffer's format, `None` for none.
    pub depth: Option<DepthFormat>,
    /// Whether the framebuffer has an 8-bit stencil buffer.
    pub stencil: bool,
    /// Where draws run.
    pub threads: Threads,
    /// The JIT, shared with other contexts so that they share its compile cache; `None`
    /// creates one with default options at the first draw.
    pub jit: Option<Arc<Jit>>,
    /// The precision tier of the context's programs (each program can choose its own with
    /// [`Context::set_program_precision`]); it overrides the tier in the JIT's options.
    pub precision: Precision,
    /// The approximations every draw makes, in place of its tier's ([`Knobs::of`]); `None`
    /// follows the tier. For measuring one knob at a time.
    pub knobs: Option<Knobs>,
    /// The share group to join (`OSMesaCreateContext`'s `sharelist`): the context sees the
    /// group's display lists ([`crate::share`]). `None`: a group of its own.
    pub share: Option<ShareGroup>,
    /// Whether `glLinkProgram` starts compiling a linked GLSL program's kernels on a
    /// background thread, as GL drivers compile at link: the application's uploads between
    /// link and first draw then hide the compile, and the first draw takes the kernels from
    /// the JIT's cache (or waits for the compile in flight). Draws give the same result
    /// either way; a runner that links many programs it never draws turns this off.
    pub compile_ahead: bool,
    /// Whether draws of static triangle meshes from buffer objects skip, before vertex
    /// shading, the clusters of triangles that provably produce no fragment ([`crate::cull`]);
    /// images are identical either way. On by default.
    pub cull: bool,
}

impl ContextOptions {
    /// A `width` x `height` RGBA8 surface with 24-bit depth and 8-bit stencil, drawn on the
    /// caller's pool, with a JIT of its own.
    pub fn new(width: u32, height: u32) -> Self {
        Self {
            width,
            height,
            color: ColorFormat::Rgba8,
            depth: Some(DepthFormat::D24),
            stencil: true,
            threads: Threads::Caller,
            jit: None,
            precision: Precision::Precise,
            knobs: None,
            share: None,
            compile_ahead: true,
            cull: true,
        }
    }
}

impl fmt::Debug for ContextOptions {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("ContextOptions")
            .field("width", &self.width)
            .field("height", &self.height)
            .field("color", &self.color)
            .field("depth", &self.depth)
            .field("stencil", &self.stencil)
            .field("threads", &self.threads)
            .field("shared_jit", &self.jit.is_some())
            .field("precision", &self.precision)
            .field("knobs", &self.knobs)
            .field("share", &self.share)
            .field("compile_ahead", &self.compile_ahead)
            .field("cull", &self.cull)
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
    /// [`ContextOptions::knobs`].
    pub knobs: Option<Knobs>,
    /// Draws shade on the reference interpreter (`crate::reference`).
    pub reference: bool,
    /// [`ContextOptions::compile_ahead`].
    pub compile_ahead: bool,
    /// [`ContextOptions::cull`].
    pub cull: bool,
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
            knobs: None,
            reference: false,
            compile_ahead: false,
            cull: true,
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

/// A surface holding GL's clear values (black, depth 1, stencil 0).
fn surface(
    width: u32,
    height: u32,
    color: ColorFormat,
    depth: Option<DepthFormat>,
    stencil: bool,
) -> Result<Framebuffer, ContextError> {
    let mut fb = Framebuffer::new(width, height, &[color], depth, stencil)
        .map_err(|_| ContextError::BadSize { width, height })?;
    fb.clear_depth(1.0, None);
    Ok(fb)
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
            depth: depth_stencil.then_some(DepthFormat::D24),
            stencil: depth_stencil,
            ..ContextOptions::new(clamp(width), clamp(height))
        };
        // Cannot fail: the size is in range and `Threads::Caller` builds no pool (were it
        // to, a context without a surface is still a working context).
        Self::with_options(opts).unwrap_or_default()
    }

    /// A context with a surface as [`Context::with_framebuffer`], with the thread choice and
    /// an optional shared JIT.
    pub fn with_options(opts: ContextOptions) -> Result<Context, ContextError> {
        let fb = surface(
            opts.width,
            opts.height,
            opts.color,
            opts.depth,
            opts.stencil,
        )?;
        let mut ctx = Context::new();
        ctx.output.renderer = renderer(opts.threads)?;
        ctx.output.jit = opts.jit;
        ctx.output.precision = opts.precision;
        ctx.output.knobs = opts.knobs;
        ctx.output.compile_ahead = opts.compile_ahead;
        ctx.output.cull = opts.cull;
        ctx.share = opts.share.unwrap_or_default();
        ctx.output.fb = Some(fb);
        // The size was checked above, so it fits an i32.
        let (w, h) = (opts.width as i32, opts.height as i32);
        ctx.viewport(0, 0, w, h);
        ctx.scissor(0, 0, w, h);
        Ok(ctx)
    }

    /// Gives the surface a new size and colour format, keeping its depth and stencil
    /// buffers' formats; its contents are GL's clear values (black, depth 1, stencil 0), as
    /// a new window's are. The viewport and scissor box keep their values, as GL leaves
    /// them to the application. `BadSize` (and no change) outside 1..=8192; a context
    /// without a surface gets one with 24-bit depth and 8-bit stencil.
    pub fn resize_surface(
        &mut self,
        width: u32,
        height: u32,
        color: ColorFormat,
    ) -> Result<(), ContextError> {
        let (depth, stencil) = match &self.output.fb {
            Some(fb) => (fb.depth_format(), fb.has_stencil()),
            None => (Some(DepthFormat::D24), true),
        };
        self.output.fb = Some(surface(width, height, color, depth, stencil)?);
        Ok(())
    }

    /// The surface, for bindings that present it in their own layout (an OSMesa buffer):
    /// its colour, depth and stencil buffers are read and written through the
    /// `tessera_raster::Framebuffer` accessors. `None` without a surface.
    pub fn surface(&self) -> Option<&Framebuffer> {
        self.output.fb.as_ref()
    }

    /// [`Context::surface`] for writing (loading an application's image into the colour
    /// buffer before it draws over it).
    pub fn surface_mut(&mut self) -> Option<&mut Framebuffer> {
        self.output.fb.as_mut()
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

    /// The approximations set in place of the tiers' (`None`: each draw makes its tier's,
    /// [`Knobs::of`]).
    pub fn knobs(&self) -> Option<Knobs> {
        self.output.knobs
    }

    /// Sets the approximations every draw makes whatever its tier (`None`: each draw follows
    /// its tier); programs whose math changes recompile at their next draw.
    pub fn set_knobs(&mut self, knobs: Option<Knobs>) {
        self.output.knobs = knobs;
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
}
