//! [`TesseraGl`]: the tutorial scenes through Tessera's Rust API (`tessera_engine::Context`),
//! set up by [`tessera_scene::Scene::setup_in_buffers`] from the same scene file `tessera render`
//! draws (with culling on, its default).
//! Its GL state is the one [`crate::mesa::MesaGl`] sets on llvmpipe from the derived
//! [`TutorialScene`] (the same GLUT order: projection, view, light 0 under the view matrix,
//! model, material), so that the two differ only in the implementation.

use std::error::Error;
use std::fmt;
use std::sync::Arc;
use std::time::{Duration, Instant};

use tessera_engine::{gl, Context, ContextError, ContextOptions, Pointer};
use tessera_engine::{GlError, Threads};
use tessera_jit::{Jit, JitOptions};

use crate::rgba::RgbaImage;
use crate::scene::TutorialScene;

/// Tessera with a fixed thread count and one JIT shared by every scene it prepares.
pub struct TesseraGl {
    threads: usize,
    jit: Arc<Jit>,
}

impl TesseraGl {
    /// A renderer drawing on a pool of `threads` threads of its own, with the default JIT
    /// options (the backtracking allocator: long frames pay back its compile time).
    pub fn new(threads: usize) -> Result<TesseraGl, TesseraError> {
        let jit = Jit::new(JitOptions::default()).map_err(|e| TesseraError::Draw {
            message: format!("JIT: {e}"),
        })?;
        Ok(TesseraGl {
            threads: threads.max(1),
            jit: Arc::new(jit),
        })
    }

    /// A renderer whose JIT is `jit` (to measure builds without or with its cache).
    pub fn with_jit(threads: usize, jit: Arc<Jit>) -> TesseraGl {
        TesseraGl {
            threads: threads.max(1),
            jit,
        }
    }

    /// The thread count.
    pub fn threads(&self) -> usize {
        self.threads
    }

    /// Makes a context of `width x height` and sets `scene` up on it with
    /// [`tessera_scene::Scene::setup`], the code `tessera render` uses. The first
    /// [`TesseraGl::draw_frame`] afterwards includes the JIT build of the program.
    pub fn prepare(
        &self,
        scene: &TutorialScene,
        width: u32,
        height: u32,
    ) -> Result<Prepared, TesseraError> {
        let mut ctx = Context::with_options(ContextOptions {
            threads: Threads::Own(self.threads),
            jit: Some(self.jit.clone()),
            ..ContextOptions::new(width, height)
        })?;
        // The mesh in buffer objects, as the Mesa and Vulkan drivers draw it (and as culling
        // needs it).
        let setup = scene.source.setup_in_buffers(&mut ctx, width, height)?;
        let index_count = i32::try_from(setup.indices.len()).map_err(|_| TesseraError::Draw {
            message: "more than 2^31 - 1 indices".into(),
        })?;
        // The harness sets `time` itself, to absolute values (0 for the first frame, then one
        // per timed frame) that `Prepared::set_frame`'s `start + frame * per_frame` cannot
        // express for the scenes' start of 100; a program without `time` gets location -1,
        // which GL ignores.
        let time_location = ctx.get_uniform_location(setup.program, "time");
        if let Some(e) = ctx.get_error() {
            return Err(TesseraError::Gl {
                call: "glGetUniformLocation(time)",
                error: e,
            });
        }
        Ok(Prepared {
            ctx,
            indices: Pointer::Offset(0),
            index_count,
            time_location,
            time: scene.uniforms.time,
            build_time: setup.build_time,
        })
    }

    /// Draws one frame of `p` (clear, draw, finish) and returns its wall time.
    pub fn draw_frame(&self, p: &mut Prepared) -> Result<Duration, TesseraError> {
        let start = Instant::now();
        p.ctx.uniform_1f(p.time_location, p.time);
        p.ctx.clear(gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT);
        p.ctx
            .draw_elements_checked(gl::TRIANGLES, p.index_count, gl::UNSIGNED_INT, &p.indices)
            .map_err(|message| TesseraError::Draw { message })?;
        p.ctx.finish();
        Ok(start.elapsed())
    }

    /// The last frame of `p`, top row first.
    pub fn read_rgba(&self, p: &Prepared) -> RgbaImage {
        let (w, h) = p.ctx.framebuffer_size().unwrap_or((0, 0));
        RgbaImage::from_bottom_up(w, h, &p.ctx.read_pixels_rgba8(0, 0, w, h))
    }
}

/// A scene uploaded to a [`TesseraGl`]: its own context, ready to draw.
pub struct Prepared {
    ctx: Context,
    indices: Pointer,
    index_count: i32,
    time_location: i32,
    time: f32,
    build_time: Duration,
}

impl Prepared {
    /// What culling did in the last frame's draw.
    pub fn cull_report(&self) -> &tessera_engine::cull::CullReport {
        self.ctx.last_cull_report()
    }

    /// Chooses the JIT's precision tier for the following frames.
    pub fn set_precision(&mut self, precision: tessera_engine::Precision) {
        self.ctx.set_precision(precision);
    }

    /// Sets the approximations of the following frames in place of the tier's (`None`: the
    /// tier's).
    pub fn set_knobs(&mut self, knobs: Option<tessera_engine::Knobs>) {
        self.ctx.set_knobs(knobs);
    }

    /// Shades the following frames on the reference interpreter in f64 (about 100x slower;
    /// for accuracy measurements on small images).
    pub fn set_reference_shading(&mut self, on: bool) {
        self.ctx.set_reference_shading(on);
    }

    /// Sets the `time` uniform for the following frames (scenes without it ignore it).
    pub fn set_time(&mut self, time: f32) {
        self.time = time;
    }

    /// Wall time of compiling and linking (the JIT runs at the first draw).
    pub fn build_time(&self) -> Duration {
        self.build_time
    }
}

/// What can go wrong preparing or drawing a scene on Tessera.
#[derive(Debug)]
pub enum TesseraError {
    /// The scene setup (mesh, textures, shader compile or link errors, GL errors), from
    /// [`tessera_scene::Scene::setup`].
    Setup(tessera_scene::SceneError),
    /// The context (framebuffer size, thread pool).
    Context(ContextError),
    /// A GL error was recorded.
    Gl {
        /// What was being done.
        call: &'static str,
        /// The error.
        error: GlError,
    },
    /// A draw failed (loop budget, kernel build, GL error during the draw).
    Draw {
        /// The engine's message.
        message: String,
    },
}

impl fmt::Display for TesseraError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TesseraError::Setup(e) => write!(f, "{e}"),
            TesseraError::Context(e) => write!(f, "{e}"),
            TesseraError::Gl { call, error } => write!(f, "{call}: {error:?}"),
            TesseraError::Draw { message } => write!(f, "draw failed: {message}"),
        }
    }
}

impl Error for TesseraError {}

impl From<tessera_scene::SceneError> for TesseraError {
    fn from(e: tessera_scene::SceneError) -> Self {
        TesseraError::Setup(e)
    }
}

impl From<ContextError> for TesseraError {
    fn from(e: ContextError) -> Self {
        TesseraError::Context(e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::TutorialSet;

    #[test]
    fn the_harness_sets_time_and_reads_the_frame_back() {
        let set = TutorialSet::load(&TutorialSet::default_dir()).unwrap();
        let wave = set.scene("wave").unwrap();
        let r = TesseraGl::new(2).unwrap();
        let mut p = r.prepare(wave, 64, 48).unwrap();
        assert!(p.build_time() > Duration::ZERO);
        r.draw_frame(&mut p).unwrap();
        let at_start = r.read_rgba(&p);
        assert_eq!((at_start.width, at_start.height), (64, 48));
        p.set_time(257.0);
        r.draw_frame(&mut p).unwrap();
        assert_ne!(r.read_rgba(&p), at_start, "the wave moves with time");
        // The scene's own start value (100) is what the first frame uses.
        p.set_time(100.0);
        r.draw_frame(&mut p).unwrap();
        assert_eq!(r.read_rgba(&p), at_start);
    }

    #[test]
    fn setup_errors_name_the_scene_file() {
        let set = TutorialSet::load(&TutorialSet::default_dir()).unwrap();
        let mut source = set.scene("hello").unwrap().source.clone();
        if let Some(p) = &mut source.file.program {
            p.fragment = Some("missing.frag".into());
        }
        let scene = TutorialScene::from_scene(source).unwrap();
        let err = TesseraGl::new(1)
            .unwrap()
            .prepare(&scene, 8, 8)
            .err()
            .unwrap();
        assert!(matches!(err, TesseraError::Setup(_)), "{err}");
        assert!(err.to_string().contains("hello.toml"), "{err}");
    }
}
