//! Rendering a scene file: the `tessera render` command and the timing it reports.
//!
//! [`render`] makes a context with its own framebuffer and JIT, sets the scene up, measures the
//! program build, renders one warm-up frame (whose image is the result) and then the timed
//! frames. Times:
//!
//! - **build**: source to callable kernels, i.e. `glCompileShader` + `glLinkProgram` (the GLSL
//!   front-end and linker; zero for fixed function) plus the first draw of one degenerate
//!   triangle, which makes the engine JIT-compile the program's kernels (or, for fixed
//!   function, generate and compile its GLSL) and rasterizes nothing;
//! - **frame**: `glClear(COLOR|DEPTH)` + `glDrawElements` + `glFinish`, wall time;
//! - **Mpix/s**: framebuffer pixels per median frame time.
//!
//! Animated uniforms take their frame-0 value in the warm-up frame and advance by one frame per
//! timed frame, so the image never depends on `--frames`.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use tessera_engine::{gl, ClientArray, Context, ContextOptions, Pointer, Precision, Threads};

use crate::{Scene, SceneError};

/// What went wrong rendering a scene.
#[derive(Debug)]
pub enum RenderError {
    /// The scene could not be loaded or set up.
    Scene(SceneError),
    /// The context could not be made (size or thread pool).
    Context(String),
    /// A draw failed (a GL error or a failure GL has no error for).
    Draw {
        /// The scene file.
        scene: PathBuf,
        /// The engine's message.
        message: String,
    },
    /// The image could not be written.
    Write {
        /// The output file.
        path: PathBuf,
        /// Why.
        message: String,
    },
}

impl std::fmt::Display for RenderError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RenderError::Scene(e) => write!(f, "{e}"),
            RenderError::Context(m) => write!(f, "cannot create the context: {m}"),
            RenderError::Draw { scene, message } => {
                write!(f, "{}: draw failed: {message}", scene.display())
            }
            RenderError::Write { path, message } => {
                write!(f, "{}: cannot write the image: {message}", path.display())
            }
        }
    }
}

impl std::error::Error for RenderError {}

impl From<SceneError> for RenderError {
    fn from(e: SceneError) -> Self {
        RenderError::Scene(e)
    }
}

/// How to render.
#[derive(Clone, Debug, Default)]
pub struct RenderOptions {
    /// Framebuffer size; `None` takes the scene's `size`.
    pub size: Option<(u32, u32)>,
    /// Timed frames after the warm-up (0: only the warm-up frame).
    pub frames: u32,
    /// Rasterizer threads; `None` uses the caller's rayon pool (one thread per core).
    pub threads: Option<usize>,
    /// The JIT precision tier, in place of the scene's own `precision` key; `None` takes the
    /// scene's (precise if it has none). See [`effective_precision`].
    pub precision: Option<Precision>,
    /// `None`: the mesh in client arrays, as the gallery and the llvmpipe comparison draw
    /// it. `Some(on)`: the mesh in buffer objects ([`Scene::setup_in_buffers`]) with culling
    /// before vertex shading on or off (`tessera render --cull on|off`).
    pub cull: Option<bool>,
    /// The approximations in place of the tier's ([`tessera_engine::Knobs`]); `None` follows
    /// the tier (`tessera render --knobs`).
    pub knobs: Option<tessera_engine::Knobs>,
}

/// The tier a scene renders with: the explicit choice (`--precision`) if any, else the scene
/// file's `precision`, else precise.
pub fn effective_precision(scene: &Scene, explicit: Option<Precision>) -> Precision {
    explicit.or(scene.precision()).unwrap_or_default()
}

/// The result of [`render`].
#[derive(Debug)]
pub struct RenderReport {
    /// Scene name (file stem).
    pub name: String,
    /// Framebuffer width.
    pub width: u32,
    /// Framebuffer height.
    pub height: u32,
    /// Triangles per frame.
    pub triangles: usize,
    /// The JIT precision tier the frames were shaded with.
    pub precision: Precision,
    /// The approximations the draws made.
    pub knobs: tessera_engine::Knobs,
    /// `glCompileShader` + `glLinkProgram`.
    pub compile_link: Duration,
    /// The first draw (JIT compilation of the kernels).
    pub kernels: Duration,
    /// The warm-up frame (clear + draw + finish, kernels already built).
    pub warm_up: Duration,
    /// Each timed frame.
    pub frames: Vec<Duration>,
    /// The warm-up frame's image, top row first.
    pub image: image::RgbaImage,
    /// Non-fatal notes from the scene setup.
    pub warnings: Vec<String>,
    /// What culling did in the last frame's draw.
    pub cull: tessera_engine::cull::CullReport,
}

impl RenderReport {
    /// Source to callable kernels: compile, link and the first (JIT) draw.
    pub fn build_time(&self) -> Duration {
        self.compile_link + self.kernels
    }

    /// The frame times sorted.
    fn sorted(&self) -> Vec<Duration> {
        let mut v = self.frames.clone();
        v.sort();
        v
    }

    /// Median frame time (the mean of the two middle ones for an even count); `None` without
    /// timed frames.
    pub fn median(&self) -> Option<Duration> {
        let v = self.sorted();
        let n = v.len();
        match n {
            0 => None,
            _ if n % 2 == 1 => Some(v[n / 2]),
            _ => Some((v[n / 2 - 1] + v[n / 2]) / 2),
        }
    }

    /// Fastest frame.
    pub fn min(&self) -> Option<Duration> {
        self.frames.iter().min().copied()
    }

    /// Slowest frame.
    pub fn max(&self) -> Option<Duration> {
        self.frames.iter().max().copied()
    }

    /// Framebuffer megapixels per second at the median frame time.
    pub fn mpix_per_s(&self) -> Option<f64> {
        let m = self.median()?.as_secs_f64();
        (m > 0.0).then(|| f64::from(self.width) * f64::from(self.height) / m / 1e6)
    }
}

/// `d` in milliseconds.
pub fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

/// Renders `scene` (see the module docs).
pub fn render(scene: &Scene, opts: &RenderOptions) -> Result<RenderReport, RenderError> {
    let (width, height) = opts.size.unwrap_or_else(|| scene.size());
    let threads = match opts.threads {
        Some(n) => Threads::Own(n),
        None => Threads::Caller,
    };
    let precision = effective_precision(scene, opts.precision);
    let mut ctx = Context::with_options(ContextOptions {
        threads,
        precision,
        knobs: opts.knobs,
        cull: opts.cull.unwrap_or(true),
        ..ContextOptions::new(width, height)
    })
    .map_err(|e| RenderError::Context(e.to_string()))?;
    let prepared = match opts.cull {
        Some(_) => scene.setup_in_buffers(&mut ctx, width, height)?,
        None => scene.setup(&mut ctx, width, height)?,
    };
    let draw_failed = |message: String| RenderError::Draw {
        scene: scene.path.clone(),
        message,
    };

    // Client indices need element buffer 0 bound (GL 2.1 section 2.9.2).
    let degenerate = Pointer::Client(ClientArray::from_slice(&[0u32, 0, 0]));
    ctx.bind_buffer(gl::ELEMENT_ARRAY_BUFFER, 0);
    let start = Instant::now();
    ctx.draw_elements_checked(gl::TRIANGLES, 3, gl::UNSIGNED_INT, &degenerate)
        .map_err(draw_failed)?;
    let kernels = start.elapsed();

    let indices = match prepared.element_buffer {
        Some(e) => {
            ctx.bind_buffer(gl::ELEMENT_ARRAY_BUFFER, e);
            Pointer::Offset(0)
        }
        None => Pointer::Client(ClientArray::from_slice(&prepared.indices)),
    };
    let count = i32::try_from(prepared.indices.len())
        .map_err(|_| draw_failed("more than 2^31 - 1 indices".into()))?;
    let frame = |ctx: &mut Context, k: u64| -> Result<Duration, RenderError> {
        prepared.set_frame(ctx, k);
        let start = Instant::now();
        ctx.clear(gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT);
        ctx.draw_elements_checked(gl::TRIANGLES, count, gl::UNSIGNED_INT, &indices)
            .map_err(draw_failed)?;
        ctx.finish();
        let t = start.elapsed();
        match ctx.get_error() {
            None => Ok(t),
            Some(e) => Err(draw_failed(format!("GL error {e:?}"))),
        }
    };
    let warm_up = frame(&mut ctx, 0)?;
    let image = ctx.image();
    let mut frames = Vec::with_capacity(opts.frames as usize);
    for k in 1..=u64::from(opts.frames) {
        frames.push(frame(&mut ctx, k)?);
    }
    Ok(RenderReport {
        name: scene.name.clone(),
        width,
        height,
        triangles: prepared.triangle_count(),
        precision,
        knobs: opts.knobs.unwrap_or(tessera_engine::Knobs::of(precision)),
        compile_link: prepared.build_time,
        kernels,
        warm_up,
        frames,
        image,
        warnings: prepared.warnings,
        cull: ctx.last_cull_report().clone(),
    })
}

/// Parses `WxH` (e.g. `512x512`).
pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let bad = || format!("bad size `{s}`: expected WIDTHxHEIGHT, e.g. 512x512");
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let w: u32 = w.trim().parse().map_err(|_| bad())?;
    let h: u32 = h.trim().parse().map_err(|_| bad())?;
    if w == 0 || h == 0 || w > crate::MAX_SIZE || h > crate::MAX_SIZE {
        return Err(format!(
            "bad size `{s}`: each side must be 1..={}",
            crate::MAX_SIZE
        ));
    }
    Ok((w, h))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_and_bad_ones_are_errors() {
        assert_eq!(parse_size("512x256"), Ok((512, 256)));
        assert_eq!(parse_size("64X64"), Ok((64, 64)));
        for bad in ["512", "0x5", "ax5", "5x", "99999x1", "-1x4"] {
            let e = parse_size(bad).unwrap_err();
            assert!(e.contains(bad), "{e}");
        }
    }

    fn report(frames: &[u64]) -> RenderReport {
        RenderReport {
            name: "t".into(),
            width: 1000,
            height: 1000,
            triangles: 0,
            precision: Precision::Precise,
            knobs: Default::default(),
            compile_link: Duration::ZERO,
            kernels: Duration::ZERO,
            warm_up: Duration::ZERO,
            frames: frames.iter().map(|&m| Duration::from_millis(m)).collect(),
            image: image::RgbaImage::new(1, 1),
            warnings: Vec::new(),
            cull: Default::default(),
        }
    }

    #[test]
    fn statistics() {
        let r = report(&[5, 1, 4, 2, 3]);
        assert_eq!(r.median(), Some(Duration::from_millis(3)));
        assert_eq!(r.min(), Some(Duration::from_millis(1)));
        assert_eq!(r.max(), Some(Duration::from_millis(5)));
        // 1e6 pixels in 3 ms.
        assert!((r.mpix_per_s().unwrap() - 1000.0 / 3.0).abs() < 1e-9);
        assert_eq!(report(&[4, 2]).median(), Some(Duration::from_millis(3)));
        assert_eq!(report(&[]).median(), None);
    }
}
