//! Mesa's llvmpipe as an in-process reference renderer for the tutorial scenes.
//!
//! [`MesaGl`] opens `libEGL.so.1` at run time, creates a surfaceless EGL display
//! (`EGL_PLATFORM_SURFACELESS_MESA`) and a configless (`EGL_KHR_no_config_context`) desktop
//! OpenGL *compatibility* context, so that the tutorial's GLSL 1.10 shaders and the
//! fixed-function state they read are available (llvmpipe answers with "4.5 (Compatibility
//! Profile)"). There is no default framebuffer, so each [`Prepared`] scene renders into its own
//! FBO with an `RGBA8` colour and a `DEPTH_COMPONENT24` depth renderbuffer.
//!
//! The scene (the values [`TutorialScene`] derives from the scene file) is drawn the way a
//! GLUT program of the tutorial draws it: `gluPerspective` and `gluLookAt` are computed by hand
//! (`tessera_scene::math`) and multiplied on with `glMultMatrixd` /
//! `glMultMatrixf` + `glTranslated`, light 0 is specified while the view matrix is loaded (so GL
//! stores it in eye space), then the model's `glRotatef` calls (as one exact `glMultMatrixd`,
//! see `apply_scene_state`); material and light model through
//! `glMaterial` / `glLightModel`; the two textures on units 0 and 1 (`GL_LINEAR`, no mipmaps,
//! `GL_REPEAT`); uniforms `tex`, `l3d`, `lightDir`, `time` where the program has them; white
//! clear, `GL_LESS` depth, back faces culled with CCW front faces, dithering and blending off,
//! lighting disabled (the shaders only read the state). Vertices come from one VBO holding the
//! four fixed-function arrays and an index VBO. Shader sources are passed to GL unchanged.
//!
//! Timing: [`MesaGl::draw_frame`] times `glClear` + `glDrawElements` + `glFinish`. llvmpipe
//! compiles shader variants lazily at the first draw, and `MESA_SHADER_CACHE_DISABLE=true` is set
//! (see `env`), so the first frame after [`MesaGl::prepare`] carries the JIT cost:
//! [`Prepared::build_time`] plus that first frame is "program build to first pixel".
//!
//! Threads: `LP_NUM_THREADS` is read when the driver starts, so all Mesa renderers alive in one
//! process share one thread count ([`MesaError::ThreadCountConflict`] otherwise); the driver is
//! shut down (`eglTerminate`) when the last [`MesaGl`] is dropped, after which another count can
//! be chosen.
//!
//! Every EGL and GL call is checked (`eglGetError` / `glGetError` after each call) and a failure
//! is a [`MesaError`] naming the call. Missing libraries or EGL features name the Debian package
//! to install.

mod egl;
pub(crate) mod env;
mod gl;
mod probe;

use std::cell::Cell;
use std::error::Error;
use std::fmt;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use tessera_scene::format::Winding;
use tessera_scene::math;

use crate::rgba::RgbaImage;
use crate::scene::{SceneError, TutorialScene};
use gl::{GLint, GLuint, Gl};

/// What the driver reports about itself.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RendererInfo {
    /// `GL_RENDERER`, e.g. `llvmpipe (LLVM 15.0.6, 256 bits)`.
    pub renderer: String,
    /// `GL_VERSION`, e.g. `4.5 (Compatibility Profile) Mesa 22.3.6`.
    pub version: String,
    /// `GL_VENDOR`.
    pub vendor: String,
    /// `GL_SHADING_LANGUAGE_VERSION`.
    pub glsl_version: String,
    /// `EGL_VENDOR` and `EGL_VERSION` of the display.
    pub egl: String,
}

/// An OpenGL compatibility context on Mesa's llvmpipe.
///
/// Not `Send`: its context is current on the thread that created it.
pub struct MesaGl {
    ctx: egl::Context,
    gl: Gl,
    threads: usize,
    info: RendererInfo,
    /// The [`Prepared`] whose GL state is currently bound, if any.
    bound: Cell<Option<u64>>,
    next_id: Cell<u64>,
}

impl MesaGl {
    /// Starts llvmpipe with `threads` rasterizer threads (`LP_NUM_THREADS`; 0 rasterizes on the
    /// calling thread) and makes a compatibility context current on this thread.
    pub fn new(threads: usize) -> Result<MesaGl, MesaError> {
        let ctx = egl::Context::new(threads)?;
        let gl = Gl::load(|name| ctx.proc_address(name))?;
        let (egl_vendor, egl_version) = ctx.egl_vendor_version();
        let info = RendererInfo {
            renderer: gl.get_string(gl::RENDERER)?,
            version: gl.get_string(gl::VERSION)?,
            vendor: gl.get_string(gl::VENDOR)?,
            glsl_version: gl.get_string(gl::SHADING_LANGUAGE_VERSION)?,
            egl: format!("{egl_vendor} {egl_version}"),
        };
        if !info.renderer.starts_with("llvmpipe") {
            return Err(MesaError::NotLlvmpipe {
                renderer: info.renderer,
            });
        }
        let [profile] = gl.get_integers::<1>(gl::CONTEXT_PROFILE_MASK)?;
        if profile & gl::CONTEXT_COMPATIBILITY_PROFILE_BIT == 0 {
            return Err(MesaError::NotCompatibilityProfile {
                version: info.version,
            });
        }
        Ok(MesaGl {
            ctx,
            gl,
            threads,
            info,
            bound: Cell::new(None),
            next_id: Cell::new(0),
        })
    }

    /// The driver's identification strings.
    pub fn info(&self) -> &RendererInfo {
        &self.info
    }

    /// The rasterizer thread count this renderer was started with.
    pub fn threads(&self) -> usize {
        self.threads
    }

    /// The GL functions, with this context current on the calling thread.
    fn gl(&self) -> Result<&Gl, MesaError> {
        self.ctx.make_current()?;
        Ok(&self.gl)
    }

    /// Uploads `scene` (mesh, textures, program, a `width x height` framebuffer) and sets its GL
    /// state. The first [`MesaGl::draw_frame`] afterwards includes llvmpipe's shader JIT.
    pub fn prepare(
        &self,
        scene: &TutorialScene,
        width: u32,
        height: u32,
    ) -> Result<Prepared<'_>, MesaError> {
        let gl = self.gl()?;
        let (w, h) = self.check_size(width, height)?;
        let mesh = scene.build_mesh()?;
        let vertices = mesh.vertex_count();
        if mesh.indices.iter().any(|&i| i as usize >= vertices) {
            return Err(MesaError::BadArgument {
                call: "glDrawElements",
                reason: "a mesh index is out of range",
            });
        }
        let index_count =
            i32::try_from(mesh.indices.len()).map_err(|_| MesaError::BadArgument {
                call: "glDrawElements",
                reason: "more than 2^31 - 1 indices",
            })?;
        let (vs, fs) = scene.shader_sources()?;
        let id = self.next_id.get();
        self.next_id.set(id + 1);
        let mut p = Prepared {
            owner: self,
            id,
            scene: scene.clone(),
            size: (w, h),
            program: 0,
            textures: [0; 2],
            vbo: 0,
            ibo: 0,
            fbo: 0,
            renderbuffers: [0; 2],
            offsets: [0; 4],
            index_count,
            time_location: None,
            time: scene.uniforms.time,
            build_time: Duration::ZERO,
        };
        // `p` owns every name as soon as it exists, so an error below deletes what was made.
        let start = Instant::now();
        p.program = build_program(
            gl,
            (&vs, &scene.vertex_shader),
            (&fs, &scene.fragment_shader),
        )?;
        p.build_time = start.elapsed();

        p.fbo = gl.gen_framebuffer()?;
        gl.bind_framebuffer(p.fbo)?;
        p.renderbuffers[0] = gl.attach_renderbuffer(gl::COLOR_ATTACHMENT0, gl::RGBA8, (w, h))?;
        p.renderbuffers[1] =
            gl.attach_renderbuffer(gl::DEPTH_ATTACHMENT, gl::DEPTH_COMPONENT24, (w, h))?;
        let status = gl.framebuffer_status()?;
        if status != gl::FRAMEBUFFER_COMPLETE {
            return Err(MesaError::FramebufferIncomplete { status });
        }

        gl.pixel_store(gl::UNPACK_ALIGNMENT, 1)?;
        for (unit, image) in scene.textures.iter().enumerate() {
            gl.active_texture(gl::TEXTURE0 + unit as u32)?;
            p.textures[unit] = gl.gen_texture()?;
            gl.bind_texture(p.textures[unit])?;
            gl.tex_image_rgba8(image.width, image.height, &image.rgba)?;
            gl.tex_parameter(gl::TEXTURE_MIN_FILTER, gl::LINEAR)?;
            gl.tex_parameter(gl::TEXTURE_MAG_FILTER, gl::LINEAR)?;
            gl.tex_parameter(gl::TEXTURE_WRAP_S, gl::REPEAT)?;
            gl.tex_parameter(gl::TEXTURE_WRAP_T, gl::REPEAT)?;
        }

        let arrays: [&[f32]; 4] = [
            mesh.positions.as_flattened(),
            mesh.normals.as_flattened(),
            mesh.texcoords.as_flattened(),
            mesh.colors.as_flattened(),
        ];
        let mut offset = 0;
        for (k, a) in arrays.iter().enumerate() {
            p.offsets[k] = offset;
            offset += std::mem::size_of_val(*a);
        }
        p.vbo = gl.gen_buffer()?;
        gl.bind_buffer(gl::ARRAY_BUFFER, p.vbo)?;
        gl.buffer_data(gl::ARRAY_BUFFER, &arrays.concat())?;
        p.ibo = gl.gen_buffer()?;
        gl.bind_buffer(gl::ELEMENT_ARRAY_BUFFER, p.ibo)?;
        gl.buffer_data(gl::ELEMENT_ARRAY_BUFFER, &mesh.indices)?;

        gl.use_program(p.program)?;
        let u = &scene.uniforms;
        if let Some(loc) = gl.uniform_location(p.program, "tex")? {
            gl.uniform1i(loc, u.tex)?;
        }
        if let Some(loc) = gl.uniform_location(p.program, "l3d")? {
            gl.uniform1i(loc, u.l3d)?;
        }
        if let Some(loc) = gl.uniform_location(p.program, "lightDir")? {
            gl.uniform3f(loc, u.light_dir)?;
        }
        p.time_location = gl.uniform_location(p.program, "time")?;
        self.bind(&p)?;
        Ok(p)
    }

    /// Draws one frame of `p` (clear, draw, `glFinish`) and returns its wall time.
    pub fn draw_frame(&self, p: &mut Prepared<'_>) -> Result<Duration, MesaError> {
        let gl = self.gl_for(p)?;
        if let Some(loc) = p.time_location {
            gl.uniform1f(loc, p.time)?;
        }
        let start = Instant::now();
        gl.clear(gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT)?;
        // The element buffer bound by `bind` holds `index_count` indices, all checked in
        // `prepare` to be below the vertex count of the bound array buffer.
        gl.draw_triangles(p.index_count)?;
        gl.finish()?;
        Ok(start.elapsed())
    }

    /// Reads back the colour buffer of `p`, top row first.
    pub fn read_rgba(&self, p: &Prepared<'_>) -> Result<RgbaImage, MesaError> {
        let gl = self.gl_for(p)?;
        let (w, h) = p.size;
        let mut data = vec![0u8; w as usize * h as usize * 4];
        gl.pixel_store(gl::PACK_ALIGNMENT, 1)?;
        gl.read_pixels((w, h), (gl::RGBA, gl::UNSIGNED_BYTE, 4), &mut data)?;
        Ok(RgbaImage::from_bottom_up(w as u32, h as u32, &data))
    }

    /// The GL functions with `p`'s state bound.
    fn gl_for(&self, p: &Prepared<'_>) -> Result<&Gl, MesaError> {
        if !std::ptr::eq(p.owner, self) {
            return Err(MesaError::ForeignPrepared);
        }
        let gl = self.gl()?;
        if self.bound.get() != Some(p.id) {
            self.bind(p)?;
        }
        Ok(gl)
    }

    /// Binds `p`'s framebuffer, state, program, textures and arrays (the context may have drawn
    /// another scene since).
    fn bind(&self, p: &Prepared<'_>) -> Result<(), MesaError> {
        let gl = &self.gl;
        self.bound.set(None);
        gl.bind_framebuffer(p.fbo)?;
        gl.viewport(p.size.0, p.size.1)?;
        apply_scene_state(gl, &p.scene, p.size)?;
        gl.use_program(p.program)?;
        for (unit, &tex) in p.textures.iter().enumerate() {
            gl.active_texture(gl::TEXTURE0 + unit as u32)?;
            gl.bind_texture(tex)?;
        }
        gl.bind_buffer(gl::ARRAY_BUFFER, p.vbo)?;
        gl.client_active_texture(gl::TEXTURE0)?;
        for array in [
            gl::VERTEX_ARRAY,
            gl::NORMAL_ARRAY,
            gl::TEXTURE_COORD_ARRAY,
            gl::COLOR_ARRAY,
        ] {
            gl.enable_client_state(array)?;
        }
        gl.vertex_pointers(p.offsets)?;
        gl.bind_buffer(gl::ELEMENT_ARRAY_BUFFER, p.ibo)?;
        self.bound.set(Some(p.id));
        Ok(())
    }

    /// Checks a framebuffer size against the driver's limits.
    fn check_size(&self, width: u32, height: u32) -> Result<(i32, i32), MesaError> {
        let gl = &self.gl;
        let [max_rb] = gl.get_integers::<1>(gl::MAX_RENDERBUFFER_SIZE)?;
        let [max_w, max_h] = gl.get_integers::<2>(gl::MAX_VIEWPORT_DIMS)?;
        let max = max_rb.min(max_w).min(max_h).max(0) as u32;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(MesaError::BadSize { width, height, max });
        }
        Ok((width as i32, height as i32))
    }
}

/// Sets the fixed-function state of `scene` for a `width x height` viewport, in the order of a
/// GLUT program: projection, view, light 0 (so GL stores it in eye space), model rotations,
/// light model, material, current colour, raster state.
fn apply_scene_state(
    gl: &Gl,
    scene: &TutorialScene,
    (width, height): (i32, i32),
) -> Result<(), MesaError> {
    gl.disable(gl::DITHER)?;
    gl.disable(gl::BLEND)?;
    gl.disable(gl::LIGHTING)?;
    gl.enable(gl::DEPTH_TEST)?;
    gl.depth_func(gl::LESS)?;
    gl.enable(gl::CULL_FACE)?;
    gl.cull_face(gl::BACK)?;
    gl.front_face(match scene.front_face {
        Winding::Ccw => gl::CCW,
        Winding::Cw => gl::CW,
    })?;
    gl.clear_color(scene.clear_color)?;
    gl.clear_depth(1.0)?;

    let cam = &scene.camera;
    gl.matrix_mode(gl::PROJECTION)?;
    gl.load_identity()?;
    gl.mult_matrixd(&cam.projection(width as u32, height as u32))?;
    gl.matrix_mode(gl::MODELVIEW)?;
    gl.load_identity()?;
    let light = &scene.light;
    if light.spot.is_none() {
        // GL's initial spot state, restored in case another scene of this context set a spot:
        // specified under the identity modelview, the direction is exactly the default
        // (0,0,-1) in eye space.
        gl.light_spot_direction([0.0, 0.0, -1.0])?;
        gl.lightf(gl::SPOT_CUTOFF, 180.0)?;
        gl.lightf(gl::SPOT_EXPONENT, 0.0)?;
    }
    // gluLookAt: GLU multiplies its rotation as floats, then translates by -eye in double.
    gl.mult_matrixf(&math::look_at_rotation(cam.eye, cam.center, cam.up).map(|x| x as f32))?;
    gl.translated(cam.eye.map(|x| -x))?;

    gl.light4(gl::POSITION, light.position)?;
    gl.light4(gl::AMBIENT, light.ambient)?;
    gl.light4(gl::DIFFUSE, light.diffuse)?;
    gl.light4(gl::SPECULAR, light.specular)?;
    gl.lightf(gl::CONSTANT_ATTENUATION, light.attenuation[0])?;
    gl.lightf(gl::LINEAR_ATTENUATION, light.attenuation[1])?;
    gl.lightf(gl::QUADRATIC_ATTENUATION, light.attenuation[2])?;
    if let Some(spot) = light.spot {
        gl.light_spot_direction(spot.direction)?;
        gl.lightf(gl::SPOT_CUTOFF, spot.cutoff_deg)?;
        gl.lightf(gl::SPOT_EXPONENT, spot.exponent)?;
    }
    // The model's glRotatef calls, multiplied on as one exact (f64) product (as
    // tessera_scene's setup does): that is what
    // scene.json's probes show, to the bit. Mesa's own glRotatef takes sinf/cosf of the
    // float-rounded angle and rounds after each call, 1-2 ulp off in three elements here.
    gl.mult_matrixd(&scene.model_matrix())?;

    gl.light_model_ambient(scene.light_model_ambient)?;
    gl.light_modeli(gl::LIGHT_MODEL_LOCAL_VIEWER, 0)?;
    gl.light_modeli(gl::LIGHT_MODEL_TWO_SIDE, 0)?;
    let m = &scene.material;
    gl.material4(gl::AMBIENT, m.ambient)?;
    gl.material4(gl::DIFFUSE, m.diffuse)?;
    gl.material4(gl::SPECULAR, m.specular)?;
    gl.material4(gl::EMISSION, m.emission)?;
    gl.materialf(gl::SHININESS, m.shininess)?;
    gl.color4f(scene.current_color)
}

/// Compiles and links a program; each source comes with the file it was read from (for errors).
fn build_program(
    gl: &Gl,
    (vs, vs_path): (&str, &std::path::Path),
    (fs, fs_path): (&str, &std::path::Path),
) -> Result<GLuint, MesaError> {
    let program = gl.create_program()?;
    let result = (|| {
        for (ty, src, path) in [
            (gl::VERTEX_SHADER, vs, vs_path),
            (gl::FRAGMENT_SHADER, fs, fs_path),
        ] {
            let shader = gl.create_shader(ty)?;
            let compiled = (|| {
                gl.shader_source(shader, src)?;
                gl.compile_shader(shader)?;
                if gl.shader_param(shader, gl::COMPILE_STATUS)? == 0 {
                    return Err(MesaError::Compile {
                        path: path.to_owned(),
                        log: gl.shader_info_log(shader)?,
                    });
                }
                gl.attach_shader(program, shader)
            })();
            // Attached shaders live on with the program; deleting now only drops our name.
            gl.delete_shader(shader)?;
            compiled?;
        }
        gl.link_program(program)?;
        if gl.program_param(program, gl::LINK_STATUS)? == 0 {
            return Err(MesaError::Link {
                shaders: [vs_path.to_owned(), fs_path.to_owned()],
                log: gl.program_info_log(program)?,
            });
        }
        Ok(())
    })();
    match result {
        Ok(()) => Ok(program),
        Err(e) => {
            // The build error is the one to report; a failing delete would only hide it.
            let _ = gl.delete_program(program);
            Err(e)
        }
    }
}

/// A scene uploaded to a [`MesaGl`], ready to draw; its GL objects are deleted on drop.
pub struct Prepared<'gl> {
    owner: &'gl MesaGl,
    id: u64,
    scene: TutorialScene,
    size: (i32, i32),
    program: GLuint,
    textures: [GLuint; 2],
    vbo: GLuint,
    ibo: GLuint,
    fbo: GLuint,
    renderbuffers: [GLuint; 2],
    /// Byte offsets of positions, normals, texcoords and colours in the VBO.
    offsets: [usize; 4],
    index_count: i32,
    time_location: Option<GLint>,
    time: f32,
    build_time: Duration,
}

impl Prepared<'_> {
    /// Sets the `time` uniform for the following frames (scenes without it ignore it).
    pub fn set_time(&mut self, time: f32) {
        self.time = time;
    }

    /// Wall time of compiling and linking the program (llvmpipe's JIT happens at the first draw).
    pub fn build_time(&self) -> Duration {
        self.build_time
    }

    /// Framebuffer size in pixels.
    pub fn size(&self) -> (u32, u32) {
        (self.size.0 as u32, self.size.1 as u32)
    }
}

impl Drop for Prepared<'_> {
    fn drop(&mut self) {
        let owner = self.owner;
        if owner.bound.get() == Some(self.id) {
            owner.bound.set(None);
        }
        // Nothing can be reported from drop: if the context cannot be made current the objects
        // go with the context, and a failing delete leaves nothing more to do.
        let Ok(gl) = owner.gl() else { return };
        if self.program != 0 {
            let _ = gl.delete_program(self.program);
        }
        for &t in self.textures.iter().filter(|&&t| t != 0) {
            let _ = gl.delete_texture(t);
        }
        for &b in [self.vbo, self.ibo].iter().filter(|&&b| b != 0) {
            let _ = gl.delete_buffer(b);
        }
        if self.fbo != 0 {
            let _ = gl.bind_framebuffer(0);
            let _ = gl.delete_framebuffer(self.fbo);
        }
        for &r in self.renderbuffers.iter().filter(|&&r| r != 0) {
            let _ = gl.delete_renderbuffer(r);
        }
    }
}

/// Why Mesa could not render.
#[derive(Debug)]
pub enum MesaError {
    /// A shared library could not be opened.
    LibraryMissing {
        /// The library file name.
        library: &'static str,
        /// The Debian packages that provide it and the driver.
        package: &'static str,
        /// The loader's message.
        reason: String,
    },
    /// A function is missing from a library.
    EntryPointMissing {
        /// The function.
        name: String,
        /// Where it was looked up.
        library: &'static str,
    },
    /// An EGL extension the context needs is not offered.
    ExtensionMissing {
        /// The extension.
        extension: &'static str,
        /// What it is needed for.
        what: &'static str,
    },
    /// An EGL call failed.
    Egl {
        /// The call.
        call: &'static str,
        /// `eglGetError()` after it.
        code: i32,
    },
    /// A GL call raised an error flag.
    Gl {
        /// The call.
        call: &'static str,
        /// `glGetError()` after it.
        code: u32,
    },
    /// A GL call returned null or 0 without raising an error flag.
    GlNullResult {
        /// The call.
        call: &'static str,
    },
    /// An argument was rejected before reaching GL.
    BadArgument {
        /// The call it was meant for.
        call: &'static str,
        /// Why.
        reason: &'static str,
    },
    /// The EGL display is driven by something other than llvmpipe.
    NotLlvmpipe {
        /// `GL_RENDERER`.
        renderer: String,
    },
    /// The context has no compatibility profile (the tutorial needs the fixed-function state).
    NotCompatibilityProfile {
        /// `GL_VERSION`.
        version: String,
    },
    /// Another Mesa renderer of this process runs with a different `LP_NUM_THREADS`.
    ThreadCountConflict {
        /// The count in force.
        active: usize,
        /// The count asked for.
        requested: usize,
    },
    /// The framebuffer size is zero or beyond the driver's limit.
    BadSize {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
        /// The driver's limit per side.
        max: u32,
    },
    /// A shader did not compile.
    Compile {
        /// The shader file (or a description of a built-in source).
        path: PathBuf,
        /// The driver's info log.
        log: String,
    },
    /// The program did not link.
    Link {
        /// Vertex and fragment shader files.
        shaders: [PathBuf; 2],
        /// The driver's info log.
        log: String,
    },
    /// `glCheckFramebufferStatus` did not return `GL_FRAMEBUFFER_COMPLETE`.
    FramebufferIncomplete {
        /// The status returned.
        status: u32,
    },
    /// A [`Prepared`] was passed to a renderer other than the one that made it.
    ForeignPrepared,
    /// The scene's files could not be read, or its mesh could not be built.
    Scene(SceneError),
}

impl fmt::Display for MesaError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        const INSTALL: &str = "apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri";
        match self {
            MesaError::LibraryMissing {
                library,
                package,
                reason,
            } => write!(
                f,
                "cannot load {library} ({reason}); install Mesa: apt-get install {package}"
            ),
            MesaError::EntryPointMissing { name, library } => {
                write!(f, "{name} not found in {library}; install Mesa: {INSTALL}")
            }
            MesaError::ExtensionMissing { extension, what } => write!(
                f,
                "EGL lacks {extension} (needed for {what}); Mesa's EGL provides it: {INSTALL}"
            ),
            MesaError::Egl { call, code } => {
                write!(
                    f,
                    "{call} failed: {} (0x{code:04X})",
                    egl::egl_error_name(*code)
                )?;
                if *call == "eglInitialize" || *call == "eglGetPlatformDisplayEXT" {
                    write!(
                        f,
                        "; the surfaceless platform needs Mesa's EGL and llvmpipe: {INSTALL}"
                    )?;
                }
                Ok(())
            }
            MesaError::Gl { call, code } => {
                write!(
                    f,
                    "{call} failed: {} (0x{code:04X})",
                    gl::gl_error_name(*code)
                )
            }
            MesaError::GlNullResult { call } => write!(f, "{call} returned no result"),
            MesaError::BadArgument { call, reason } => write!(f, "{call}: {reason}"),
            MesaError::NotLlvmpipe { renderer } => write!(
                f,
                "EGL chose the renderer {renderer:?}, not llvmpipe (is LIBGL_ALWAYS_SOFTWARE \
                 overridden?); install Mesa's software driver: apt-get install libgl1-mesa-dri"
            ),
            MesaError::NotCompatibilityProfile { version } => {
                write!(
                    f,
                    "no compatibility-profile context (GL_VERSION {version:?})"
                )
            }
            MesaError::ThreadCountConflict { active, requested } => write!(
                f,
                "Mesa already runs with LP_NUM_THREADS={active} in this process; {requested} \
                 threads need a separate process (or dropping every Mesa renderer first)"
            ),
            MesaError::BadSize { width, height, max } => {
                write!(
                    f,
                    "framebuffer {width}x{height}: each side must be 1..={max}"
                )
            }
            MesaError::Compile { path, log } => {
                write!(f, "{}: compile failed:\n{}", path.display(), log.trim_end())
            }
            MesaError::Link { shaders, log } => write!(
                f,
                "link of {} + {} failed:\n{}",
                shaders[0].display(),
                shaders[1].display(),
                log.trim_end()
            ),
            MesaError::FramebufferIncomplete { status } => {
                write!(f, "framebuffer incomplete: status 0x{status:04X}")
            }
            MesaError::ForeignPrepared => {
                write!(
                    f,
                    "a Prepared scene was used with another renderer than its own"
                )
            }
            MesaError::Scene(e) => e.fmt(f),
        }
    }
}

impl Error for MesaError {
    fn source(&self) -> Option<&(dyn Error + 'static)> {
        match self {
            MesaError::Scene(e) => Some(e),
            _ => None,
        }
    }
}

impl From<SceneError> for MesaError {
    fn from(e: SceneError) -> Self {
        MesaError::Scene(e)
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;
    use crate::mesa::env::test_lock as lock;
    use crate::rgba;
    use crate::scene::{MeshChoice, Reference, TutorialSet};

    fn set() -> TutorialSet {
        TutorialSet::load(&TutorialSet::default_dir()).unwrap()
    }

    fn render(gl: &MesaGl, scene: &TutorialScene, w: u32, h: u32) -> RgbaImage {
        let mut p = gl.prepare(scene, w, h).unwrap();
        gl.draw_frame(&mut p).unwrap();
        gl.read_rgba(&p).unwrap()
    }

    /// Names of this process's llvmpipe rasterizer threads (`llvmpipe-N`).
    fn llvmpipe_threads() -> usize {
        std::fs::read_dir("/proc/self/task")
            .unwrap()
            .filter_map(|t| std::fs::read_to_string(t.ok()?.path().join("comm")).ok())
            .filter(|comm| comm.starts_with("llvmpipe-"))
            .count()
    }

    #[test]
    fn hello_draws_its_constant_colour_on_white() {
        let _guard = lock();
        let gl = MesaGl::new(2).unwrap();
        assert!(
            gl.info().version.contains("Compatibility Profile"),
            "{:?}",
            gl.info()
        );
        let img = render(&gl, set().scene("hello").unwrap(), 96, 64);
        // hello.frag writes vec4(0.4, 0.4, 0.8, 1.0): 0.4*255 = 102, 0.8*255 = 204.
        let (mut blue, mut white) = (0, 0);
        for px in img.data.chunks_exact(4) {
            match px {
                [102, 102, 204, 255] => blue += 1,
                [255, 255, 255, 255] => white += 1,
                other => panic!("unexpected colour {other:?}"),
            }
        }
        assert!(blue > 500 && white > 500, "blue {blue}, white {white}");
        // The torus is centred: the middle row is covered somewhere, the corners are not.
        assert_eq!(img.pixel(0, 0), Some([255; 4]));
        assert!((0..96).any(|x| img.pixel(x, 32) == Some([102, 102, 204, 255])));
    }

    #[test]
    fn builtins_match_the_scene_json_probes_and_the_hand_computed_state() {
        let _guard = lock();
        let gl = MesaGl::new(2).unwrap();
        let set = set();
        let reference = Reference::load(&Reference::default_path()).unwrap();
        for probe in &reference.probes {
            let scene = set
                .scenes
                .iter()
                .find(|s| {
                    s.light_preset() == probe.light
                        && matches!(s.mesh, MeshChoice::FillQuad { .. }) == probe.fill_quad
                })
                .unwrap();
            let mesa = gl.builtin_state(scene, probe.size, probe.size).unwrap();
            let (d, at) = mesa.max_difference(&probe.state);
            assert_eq!(d, 0.0, "{}: {at} differs from scene.json by {d}", probe.key);
            let (d, at) = mesa.max_difference(&scene.builtin_state(probe.size, probe.size));
            assert!(
                d <= 2e-7,
                "{}: {at} differs from the hand-computed value by {d}",
                probe.key
            );
        }
        // At 1920x1080 the projection follows the aspect ratio (scene.json's matrices table).
        let torus = set.scene("dirlight2").unwrap();
        let mesa = gl.builtin_state(torus, 1920, 1080).unwrap();
        let want = &reference.matrices["1920x1080"];
        for (a, b) in mesa.mvp.unwrap().iter().zip(&want["mvp_torus"]) {
            assert!((a - b).abs() <= 2e-7 * b.abs().max(1.0), "{a} vs {b}");
        }
        assert_eq!(mesa.projection, want["projection"]);
    }

    #[test]
    fn thread_counts_give_identical_images() {
        let _guard = lock();
        let scene = set().scene("spotlight_pixel").unwrap().clone();
        let one = {
            let gl = MesaGl::new(1).unwrap();
            let img = render(&gl, &scene, 200, 150);
            assert_eq!(llvmpipe_threads(), 1);
            img
        };
        let gl = MesaGl::new(2).unwrap();
        let two = render(&gl, &scene, 200, 150);
        assert_eq!(llvmpipe_threads(), 2);
        assert_eq!(one, two);
        // While a driver runs, another thread count is refused rather than silently ignored.
        assert!(matches!(
            MesaGl::new(1),
            Err(MesaError::ThreadCountConflict {
                active: 2,
                requested: 1
            })
        ));
    }

    #[test]
    fn interleaved_scenes_rebind_their_own_state() {
        let _guard = lock();
        let gl = MesaGl::new(2).unwrap();
        let set = set();
        let (spot, toon) = (
            set.scene("spotlight_pixel").unwrap(),
            set.scene("toon3").unwrap(),
        );
        let alone_spot = render(&gl, spot, 80, 80);
        let alone_toon = render(&gl, toon, 64, 48);
        let mut ps = gl.prepare(spot, 80, 80).unwrap();
        let mut pt = gl.prepare(toon, 64, 48).unwrap();
        gl.draw_frame(&mut ps).unwrap();
        gl.draw_frame(&mut pt).unwrap();
        assert_eq!(gl.read_rgba(&ps).unwrap(), alone_spot);
        assert_eq!(gl.read_rgba(&pt).unwrap(), alone_toon);
    }

    #[test]
    fn bad_input_is_a_typed_error() {
        let _guard = lock();
        let gl = MesaGl::new(2).unwrap();
        let set = set();
        let hello = set.scene("hello").unwrap();
        assert!(matches!(
            gl.prepare(hello, 0, 10),
            Err(MesaError::BadSize { .. })
        ));
        assert!(matches!(
            gl.prepare(hello, 1 << 20, 10),
            Err(MesaError::BadSize { .. })
        ));

        let dir = std::env::temp_dir().join(format!("tessera-bench-mesa-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let bad = dir.join("bad.frag");
        std::fs::write(&bad, "void main() { gl_FragColor = undefined_thing; }\n").unwrap();
        // The shader is changed in the scene file and the view derived again, as for any
        // edit of a scene.
        let with_fragment = |file: &Path| {
            let mut source = hello.source.clone();
            if let Some(p) = &mut source.file.program {
                p.fragment = Some(file.display().to_string());
            }
            TutorialScene::from_scene(source).unwrap()
        };
        let scene = with_fragment(&bad);
        let err = gl.prepare(&scene, 8, 8).err().unwrap();
        let msg = err.to_string();
        assert!(matches!(err, MesaError::Compile { .. }), "{msg}");
        assert!(
            msg.contains("bad.frag") && msg.contains("undefined_thing"),
            "{msg}"
        );
        let scene = with_fragment(&dir.join("missing.frag"));
        assert!(matches!(gl.prepare(&scene, 8, 8), Err(MesaError::Scene(_))));
        std::fs::remove_dir_all(&dir).unwrap();
        // The context is still usable after the failures.
        render(&gl, hello, 8, 8);
    }

    #[test]
    fn missing_mesa_names_the_packages_to_install() {
        let e = MesaError::LibraryMissing {
            library: "libEGL.so.1",
            package: "libegl1 libegl-mesa0 libgl1-mesa-dri",
            reason: "cannot open shared object file".into(),
        };
        assert!(e.to_string().contains("apt-get install libegl1"), "{e}");
        let e = MesaError::Egl {
            call: "eglInitialize",
            code: 0x3001,
        };
        let msg = e.to_string();
        assert!(
            msg.contains("EGL_NOT_INITIALIZED") && msg.contains("apt-get install"),
            "{msg}"
        );
    }

    /// The committed reference images (`tests/reference/llvmpipe`, made by `mesa-ref` at
    /// 512x512) are reproduced: exactly on the Mesa they were made with; within the
    /// softpipe-vs-llvmpipe tolerance of the tutorial README (1 LSB except a handful of edge
    /// pixels) otherwise.
    #[test]
    fn committed_reference_images_are_reproduced() {
        let _guard = lock();
        let gl = MesaGl::new(2).unwrap();
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/reference/llvmpipe");
        for scene in &set().scenes {
            let want = RgbaImage::read_png(&dir.join(format!("{}.png", scene.name))).unwrap();
            let got = render(&gl, scene, want.width, want.height);
            let d = rgba::compare(&got, &want).unwrap();
            assert!(d.over_1 <= 16, "{}: {d:?}", scene.name);
        }
    }
}
