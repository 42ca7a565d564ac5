//! The OpenGL entry points `MesaGl` uses, loaded through `eglGetProcAddress`, with thin wrappers
//! that check `glGetError` after every call and name the call in the error.
//!
//! Safety model: a [`Gl`] is handed out only after its context was made current on the calling
//! thread (see `MesaGl::gl`), so every wrapper may call into GL; a wrapper that passes memory to
//! GL takes a slice and passes its exact length, or documents what GL reads.

use std::ffi::{c_char, c_void, CStr, CString};

use super::MesaError;

pub(super) type GLenum = u32;
pub(super) type GLuint = u32;
pub(super) type GLint = i32;

pub(super) const NO_ERROR: GLenum = 0;
pub(super) const VENDOR: GLenum = 0x1F00;
pub(super) const RENDERER: GLenum = 0x1F01;
pub(super) const VERSION: GLenum = 0x1F02;
pub(super) const SHADING_LANGUAGE_VERSION: GLenum = 0x8B8C;
pub(super) const CONTEXT_PROFILE_MASK: GLenum = 0x9126;
pub(super) const CONTEXT_COMPATIBILITY_PROFILE_BIT: GLint = 0x2;
pub(super) const MAX_RENDERBUFFER_SIZE: GLenum = 0x84E8;
pub(super) const MAX_VIEWPORT_DIMS: GLenum = 0x0D3A;

pub(super) const DEPTH_TEST: GLenum = 0x0B71;
pub(super) const CULL_FACE: GLenum = 0x0B44;
pub(super) const DITHER: GLenum = 0x0BD0;
pub(super) const BLEND: GLenum = 0x0BE2;
pub(super) const LIGHTING: GLenum = 0x0B50;
pub(super) const LESS: GLenum = 0x0201;
pub(super) const BACK: GLenum = 0x0405;
pub(super) const CW: GLenum = 0x0900;
pub(super) const CCW: GLenum = 0x0901;
pub(super) const COLOR_BUFFER_BIT: u32 = 0x4000;
pub(super) const DEPTH_BUFFER_BIT: u32 = 0x0100;

pub(super) const PROJECTION: GLenum = 0x1701;
pub(super) const MODELVIEW: GLenum = 0x1700;
pub(super) const LIGHT0: GLenum = 0x4000;
pub(super) const AMBIENT: GLenum = 0x1200;
pub(super) const DIFFUSE: GLenum = 0x1201;
pub(super) const SPECULAR: GLenum = 0x1202;
pub(super) const POSITION: GLenum = 0x1203;
pub(super) const SPOT_DIRECTION: GLenum = 0x1204;
pub(super) const SPOT_EXPONENT: GLenum = 0x1205;
pub(super) const SPOT_CUTOFF: GLenum = 0x1206;
pub(super) const CONSTANT_ATTENUATION: GLenum = 0x1207;
pub(super) const LINEAR_ATTENUATION: GLenum = 0x1208;
pub(super) const QUADRATIC_ATTENUATION: GLenum = 0x1209;
pub(super) const EMISSION: GLenum = 0x1600;
pub(super) const SHININESS: GLenum = 0x1601;
pub(super) const FRONT_AND_BACK: GLenum = 0x0408;
pub(super) const LIGHT_MODEL_AMBIENT: GLenum = 0x0B53;
pub(super) const LIGHT_MODEL_LOCAL_VIEWER: GLenum = 0x0B51;
pub(super) const LIGHT_MODEL_TWO_SIDE: GLenum = 0x0B52;

pub(super) const TEXTURE_2D: GLenum = 0x0DE1;
pub(super) const TEXTURE0: GLenum = 0x84C0;
pub(super) const TEXTURE_MIN_FILTER: GLenum = 0x2801;
pub(super) const TEXTURE_MAG_FILTER: GLenum = 0x2800;
pub(super) const TEXTURE_WRAP_S: GLenum = 0x2802;
pub(super) const TEXTURE_WRAP_T: GLenum = 0x2803;
pub(super) const LINEAR: GLint = 0x2601;
pub(super) const REPEAT: GLint = 0x2901;
pub(super) const RGBA: GLenum = 0x1908;
pub(super) const RGBA8: GLenum = 0x8058;
pub(super) const RGBA32F: GLenum = 0x8814;
pub(super) const DEPTH_COMPONENT24: GLenum = 0x81A6;
pub(super) const UNSIGNED_BYTE: GLenum = 0x1401;
pub(super) const UNSIGNED_INT: GLenum = 0x1405;
pub(super) const FLOAT: GLenum = 0x1406;
pub(super) const UNPACK_ALIGNMENT: GLenum = 0x0CF5;
pub(super) const PACK_ALIGNMENT: GLenum = 0x0D05;

pub(super) const VERTEX_SHADER: GLenum = 0x8B31;
pub(super) const FRAGMENT_SHADER: GLenum = 0x8B30;
pub(super) const COMPILE_STATUS: GLenum = 0x8B81;
pub(super) const LINK_STATUS: GLenum = 0x8B82;
pub(super) const INFO_LOG_LENGTH: GLenum = 0x8B84;

pub(super) const ARRAY_BUFFER: GLenum = 0x8892;
pub(super) const ELEMENT_ARRAY_BUFFER: GLenum = 0x8893;
pub(super) const STATIC_DRAW: GLenum = 0x88E4;
pub(super) const VERTEX_ARRAY: GLenum = 0x8074;
pub(super) const NORMAL_ARRAY: GLenum = 0x8075;
pub(super) const COLOR_ARRAY: GLenum = 0x8076;
pub(super) const TEXTURE_COORD_ARRAY: GLenum = 0x8078;
pub(super) const TRIANGLES: GLenum = 0x0004;

pub(super) const FRAMEBUFFER: GLenum = 0x8D40;
pub(super) const RENDERBUFFER: GLenum = 0x8D41;
pub(super) const COLOR_ATTACHMENT0: GLenum = 0x8CE0;
pub(super) const DEPTH_ATTACHMENT: GLenum = 0x8D00;
pub(super) const FRAMEBUFFER_COMPLETE: GLenum = 0x8CD5;

/// Declares the function table: field, GL name, signature.
macro_rules! gl_functions {
    ($($field:ident = $name:literal : fn($($ty:ty),*) $(-> $ret:ty)?;)*) => {
        #[allow(non_snake_case)]
        struct Fns {
            $($field: unsafe extern "system" fn($($ty),*) $(-> $ret)?,)*
        }

        impl Fns {
            fn load(lookup: impl Fn(&CStr) -> *const c_void) -> Result<Fns, MesaError> {
                Ok(Fns {
                    $($field: {
                        let name: &CStr = $name;
                        let p = lookup(name);
                        if p.is_null() {
                            return Err(MesaError::EntryPointMissing {
                                name: name.to_string_lossy().into_owned(),
                                library: "libEGL.so.1 (eglGetProcAddress)",
                            });
                        }
                        // SAFETY: eglGetProcAddress returned the non-null address of the GL
                        // function of that name, whose C signature (from the GL registry) is
                        // the field's type.
                        unsafe {
                            std::mem::transmute::<
                                *const c_void,
                                unsafe extern "system" fn($($ty),*) $(-> $ret)?,
                            >(p)
                        }
                    },)*
                })
            }
        }
    };
}

gl_functions! {
    GetError = c"glGetError": fn() -> GLenum;
    GetString = c"glGetString": fn(GLenum) -> *const u8;
    GetIntegerv = c"glGetIntegerv": fn(GLenum, *mut GLint);
    Enable = c"glEnable": fn(GLenum);
    Disable = c"glDisable": fn(GLenum);
    DepthFunc = c"glDepthFunc": fn(GLenum);
    CullFace = c"glCullFace": fn(GLenum);
    FrontFace = c"glFrontFace": fn(GLenum);
    ClearColor = c"glClearColor": fn(f32, f32, f32, f32);
    ClearDepth = c"glClearDepth": fn(f64);
    Clear = c"glClear": fn(u32);
    Viewport = c"glViewport": fn(GLint, GLint, i32, i32);
    PixelStorei = c"glPixelStorei": fn(GLenum, GLint);
    ReadPixels = c"glReadPixels": fn(GLint, GLint, i32, i32, GLenum, GLenum, *mut c_void);
    Finish = c"glFinish": fn();
    MatrixMode = c"glMatrixMode": fn(GLenum);
    LoadIdentity = c"glLoadIdentity": fn();
    MultMatrixd = c"glMultMatrixd": fn(*const f64);
    MultMatrixf = c"glMultMatrixf": fn(*const f32);
    Translated = c"glTranslated": fn(f64, f64, f64);
    Lightfv = c"glLightfv": fn(GLenum, GLenum, *const f32);
    Lightf = c"glLightf": fn(GLenum, GLenum, f32);
    LightModelfv = c"glLightModelfv": fn(GLenum, *const f32);
    LightModeli = c"glLightModeli": fn(GLenum, GLint);
    Materialfv = c"glMaterialfv": fn(GLenum, GLenum, *const f32);
    Materialf = c"glMaterialf": fn(GLenum, GLenum, f32);
    Color4f = c"glColor4f": fn(f32, f32, f32, f32);
    Rectf = c"glRectf": fn(f32, f32, f32, f32);
    GenTextures = c"glGenTextures": fn(i32, *mut GLuint);
    DeleteTextures = c"glDeleteTextures": fn(i32, *const GLuint);
    BindTexture = c"glBindTexture": fn(GLenum, GLuint);
    ActiveTexture = c"glActiveTexture": fn(GLenum);
    TexImage2D = c"glTexImage2D":
        fn(GLenum, GLint, GLint, i32, i32, GLint, GLenum, GLenum, *const c_void);
    TexParameteri = c"glTexParameteri": fn(GLenum, GLenum, GLint);
    CreateShader = c"glCreateShader": fn(GLenum) -> GLuint;
    DeleteShader = c"glDeleteShader": fn(GLuint);
    ShaderSource = c"glShaderSource": fn(GLuint, i32, *const *const c_char, *const GLint);
    CompileShader = c"glCompileShader": fn(GLuint);
    GetShaderiv = c"glGetShaderiv": fn(GLuint, GLenum, *mut GLint);
    GetShaderInfoLog = c"glGetShaderInfoLog": fn(GLuint, i32, *mut i32, *mut c_char);
    CreateProgram = c"glCreateProgram": fn() -> GLuint;
    DeleteProgram = c"glDeleteProgram": fn(GLuint);
    AttachShader = c"glAttachShader": fn(GLuint, GLuint);
    LinkProgram = c"glLinkProgram": fn(GLuint);
    GetProgramiv = c"glGetProgramiv": fn(GLuint, GLenum, *mut GLint);
    GetProgramInfoLog = c"glGetProgramInfoLog": fn(GLuint, i32, *mut i32, *mut c_char);
    UseProgram = c"glUseProgram": fn(GLuint);
    GetUniformLocation = c"glGetUniformLocation": fn(GLuint, *const c_char) -> GLint;
    Uniform1i = c"glUniform1i": fn(GLint, GLint);
    Uniform1f = c"glUniform1f": fn(GLint, f32);
    Uniform3f = c"glUniform3f": fn(GLint, f32, f32, f32);
    GenBuffers = c"glGenBuffers": fn(i32, *mut GLuint);
    DeleteBuffers = c"glDeleteBuffers": fn(i32, *const GLuint);
    BindBuffer = c"glBindBuffer": fn(GLenum, GLuint);
    BufferData = c"glBufferData": fn(GLenum, isize, *const c_void, GLenum);
    EnableClientState = c"glEnableClientState": fn(GLenum);
    ClientActiveTexture = c"glClientActiveTexture": fn(GLenum);
    VertexPointer = c"glVertexPointer": fn(GLint, GLenum, i32, *const c_void);
    NormalPointer = c"glNormalPointer": fn(GLenum, i32, *const c_void);
    TexCoordPointer = c"glTexCoordPointer": fn(GLint, GLenum, i32, *const c_void);
    ColorPointer = c"glColorPointer": fn(GLint, GLenum, i32, *const c_void);
    DrawElements = c"glDrawElements": fn(GLenum, i32, GLenum, *const c_void);
    GenFramebuffers = c"glGenFramebuffers": fn(i32, *mut GLuint);
    DeleteFramebuffers = c"glDeleteFramebuffers": fn(i32, *const GLuint);
    BindFramebuffer = c"glBindFramebuffer": fn(GLenum, GLuint);
    GenRenderbuffers = c"glGenRenderbuffers": fn(i32, *mut GLuint);
    DeleteRenderbuffers = c"glDeleteRenderbuffers": fn(i32, *const GLuint);
    BindRenderbuffer = c"glBindRenderbuffer": fn(GLenum, GLuint);
    RenderbufferStorage = c"glRenderbufferStorage": fn(GLenum, GLenum, i32, i32);
    FramebufferRenderbuffer = c"glFramebufferRenderbuffer": fn(GLenum, GLenum, GLenum, GLuint);
    CheckFramebufferStatus = c"glCheckFramebufferStatus": fn(GLenum) -> GLenum;
}

/// The loaded GL functions of one context.
pub(super) struct Gl {
    f: Fns,
}

/// Calls a GL function and checks `glGetError` afterwards.
macro_rules! call {
    ($gl:expr, $field:ident, $name:literal $(, $arg:expr)*) => {{
        // SAFETY: see the module docs: the context is current on this thread; the arguments are
        // plain values here, and pointer arguments are justified at each call site.
        let result = unsafe { ($gl.f.$field)($($arg),*) };
        $gl.check($name).map(|()| result)
    }};
}

impl Gl {
    /// Loads every function of the table through `lookup`.
    pub(super) fn load(lookup: impl Fn(&CStr) -> *const c_void) -> Result<Gl, MesaError> {
        Ok(Gl {
            f: Fns::load(lookup)?,
        })
    }

    /// Turns a pending GL error into [`MesaError::Gl`] naming `call`, clearing all flags.
    pub(super) fn check(&self, call: &'static str) -> Result<(), MesaError> {
        // SAFETY: glGetError only reads context state.
        let code = unsafe { (self.f.GetError)() };
        if code == NO_ERROR {
            return Ok(());
        }
        // GL may hold several error flags; drain them so the next check starts clean. The loop
        // is bounded because each call clears one flag (and a lost context reports forever).
        for _ in 0..8 {
            // SAFETY: as above.
            if unsafe { (self.f.GetError)() } == NO_ERROR {
                break;
            }
        }
        Err(MesaError::Gl { call, code })
    }

    pub(super) fn get_string(&self, name: GLenum) -> Result<String, MesaError> {
        let s = call!(self, GetString, "glGetString", name)?;
        if s.is_null() {
            return Err(MesaError::GlNullResult {
                call: "glGetString",
            });
        }
        // SAFETY: glGetString returns a static NUL-terminated string owned by the context.
        Ok(unsafe { CStr::from_ptr(s.cast()) }
            .to_string_lossy()
            .into_owned())
    }

    /// `glGetIntegerv` for a query returning `N` values.
    pub(super) fn get_integers<const N: usize>(
        &self,
        pname: GLenum,
    ) -> Result<[GLint; N], MesaError> {
        let mut out = [0; N];
        // The callers pass queries that return exactly N values into the N-element array.
        call!(self, GetIntegerv, "glGetIntegerv", pname, out.as_mut_ptr())?;
        Ok(out)
    }

    pub(super) fn enable(&self, cap: GLenum) -> Result<(), MesaError> {
        call!(self, Enable, "glEnable", cap)
    }

    pub(super) fn disable(&self, cap: GLenum) -> Result<(), MesaError> {
        call!(self, Disable, "glDisable", cap)
    }

    pub(super) fn depth_func(&self, func: GLenum) -> Result<(), MesaError> {
        call!(self, DepthFunc, "glDepthFunc", func)
    }

    pub(super) fn cull_face(&self, mode: GLenum) -> Result<(), MesaError> {
        call!(self, CullFace, "glCullFace", mode)
    }

    pub(super) fn front_face(&self, mode: GLenum) -> Result<(), MesaError> {
        call!(self, FrontFace, "glFrontFace", mode)
    }

    pub(super) fn clear_color(&self, c: [f32; 4]) -> Result<(), MesaError> {
        call!(self, ClearColor, "glClearColor", c[0], c[1], c[2], c[3])
    }

    pub(super) fn clear_depth(&self, d: f64) -> Result<(), MesaError> {
        call!(self, ClearDepth, "glClearDepth", d)
    }

    pub(super) fn clear(&self, mask: u32) -> Result<(), MesaError> {
        call!(self, Clear, "glClear", mask)
    }

    pub(super) fn viewport(&self, width: i32, height: i32) -> Result<(), MesaError> {
        call!(self, Viewport, "glViewport", 0, 0, width, height)
    }

    pub(super) fn pixel_store(&self, pname: GLenum, value: GLint) -> Result<(), MesaError> {
        call!(self, PixelStorei, "glPixelStorei", pname, value)
    }

    /// `glReadPixels` of the `width x height` rectangle at the origin into `out`, which must
    /// hold exactly `width * height` pixels of `bytes_per_pixel` (checked), with
    /// `GL_PACK_ALIGNMENT` 1 set by the caller.
    pub(super) fn read_pixels<T: Copy>(
        &self,
        (width, height): (i32, i32),
        (format, ty, bytes_per_pixel): (GLenum, GLenum, usize),
        out: &mut [T],
    ) -> Result<(), MesaError> {
        let needed = width.max(0) as usize * height.max(0) as usize * bytes_per_pixel;
        if std::mem::size_of_val(out) != needed {
            return Err(MesaError::BadArgument {
                call: "glReadPixels",
                reason: "buffer size",
            });
        }
        // GL writes width*height*bytes_per_pixel bytes (pack alignment 1, no pack buffer bound),
        // which is exactly the size of `out`.
        call!(
            self,
            ReadPixels,
            "glReadPixels",
            0,
            0,
            width,
            height,
            format,
            ty,
            out.as_mut_ptr().cast()
        )
    }

    pub(super) fn finish(&self) -> Result<(), MesaError> {
        call!(self, Finish, "glFinish")
    }

    pub(super) fn matrix_mode(&self, mode: GLenum) -> Result<(), MesaError> {
        call!(self, MatrixMode, "glMatrixMode", mode)
    }

    pub(super) fn load_identity(&self) -> Result<(), MesaError> {
        call!(self, LoadIdentity, "glLoadIdentity")
    }

    pub(super) fn mult_matrixd(&self, m: &[f64; 16]) -> Result<(), MesaError> {
        // GL reads 16 doubles.
        call!(self, MultMatrixd, "glMultMatrixd", m.as_ptr())
    }

    pub(super) fn mult_matrixf(&self, m: &[f32; 16]) -> Result<(), MesaError> {
        // GL reads 16 floats.
        call!(self, MultMatrixf, "glMultMatrixf", m.as_ptr())
    }

    pub(super) fn translated(&self, t: [f64; 3]) -> Result<(), MesaError> {
        call!(self, Translated, "glTranslated", t[0], t[1], t[2])
    }

    /// `glLightfv` for a four-component parameter (position, colours).
    pub(super) fn light4(&self, pname: GLenum, v: [f32; 4]) -> Result<(), MesaError> {
        // GL reads 4 floats for these parameters.
        call!(self, Lightfv, "glLightfv", LIGHT0, pname, v.as_ptr())
    }

    /// `glLightfv(GL_LIGHT0, GL_SPOT_DIRECTION)`.
    pub(super) fn light_spot_direction(&self, v: [f32; 3]) -> Result<(), MesaError> {
        // GL reads 3 floats for GL_SPOT_DIRECTION.
        call!(
            self,
            Lightfv,
            "glLightfv",
            LIGHT0,
            SPOT_DIRECTION,
            v.as_ptr()
        )
    }

    pub(super) fn lightf(&self, pname: GLenum, v: f32) -> Result<(), MesaError> {
        call!(self, Lightf, "glLightf", LIGHT0, pname, v)
    }

    pub(super) fn light_model_ambient(&self, v: [f32; 4]) -> Result<(), MesaError> {
        // GL reads 4 floats for GL_LIGHT_MODEL_AMBIENT.
        call!(
            self,
            LightModelfv,
            "glLightModelfv",
            LIGHT_MODEL_AMBIENT,
            v.as_ptr()
        )
    }

    pub(super) fn light_modeli(&self, pname: GLenum, v: GLint) -> Result<(), MesaError> {
        call!(self, LightModeli, "glLightModeli", pname, v)
    }

    pub(super) fn material4(&self, pname: GLenum, v: [f32; 4]) -> Result<(), MesaError> {
        // GL reads 4 floats for the colour parameters.
        call!(
            self,
            Materialfv,
            "glMaterialfv",
            FRONT_AND_BACK,
            pname,
            v.as_ptr()
        )
    }

    pub(super) fn materialf(&self, pname: GLenum, v: f32) -> Result<(), MesaError> {
        call!(self, Materialf, "glMaterialf", FRONT_AND_BACK, pname, v)
    }

    pub(super) fn color4f(&self, c: [f32; 4]) -> Result<(), MesaError> {
        call!(self, Color4f, "glColor4f", c[0], c[1], c[2], c[3])
    }

    pub(super) fn rectf(&self, x0: f32, y0: f32, x1: f32, y1: f32) -> Result<(), MesaError> {
        call!(self, Rectf, "glRectf", x0, y0, x1, y1)
    }

    pub(super) fn gen_texture(&self) -> Result<GLuint, MesaError> {
        let mut name = 0;
        // GL writes one name.
        call!(self, GenTextures, "glGenTextures", 1, &mut name)?;
        Ok(name)
    }

    pub(super) fn delete_texture(&self, name: GLuint) -> Result<(), MesaError> {
        // GL reads one name.
        call!(self, DeleteTextures, "glDeleteTextures", 1, &name)
    }

    pub(super) fn bind_texture(&self, name: GLuint) -> Result<(), MesaError> {
        call!(self, BindTexture, "glBindTexture", TEXTURE_2D, name)
    }

    pub(super) fn active_texture(&self, unit: GLenum) -> Result<(), MesaError> {
        call!(self, ActiveTexture, "glActiveTexture", unit)
    }

    /// `glTexImage2D` of level 0 as `GL_RGBA8` from `width * height` RGBA8 texels (checked),
    /// with `GL_UNPACK_ALIGNMENT` 1 set by the caller.
    pub(super) fn tex_image_rgba8(
        &self,
        width: u32,
        height: u32,
        rgba: &[u8],
    ) -> Result<(), MesaError> {
        let (w, h) = (to_glsizei(width)?, to_glsizei(height)?);
        if rgba.len() != width as usize * height as usize * 4 {
            return Err(MesaError::BadArgument {
                call: "glTexImage2D",
                reason: "texel count",
            });
        }
        // GL reads width*height*4 bytes (unpack alignment 1, no unpack buffer bound): `rgba`.
        call!(
            self,
            TexImage2D,
            "glTexImage2D",
            TEXTURE_2D,
            0,
            RGBA8 as GLint,
            w,
            h,
            0,
            RGBA,
            UNSIGNED_BYTE,
            rgba.as_ptr().cast()
        )
    }

    pub(super) fn tex_parameter(&self, pname: GLenum, value: GLint) -> Result<(), MesaError> {
        call!(
            self,
            TexParameteri,
            "glTexParameteri",
            TEXTURE_2D,
            pname,
            value
        )
    }

    pub(super) fn create_shader(&self, ty: GLenum) -> Result<GLuint, MesaError> {
        let name = call!(self, CreateShader, "glCreateShader", ty)?;
        if name == 0 {
            return Err(MesaError::GlNullResult {
                call: "glCreateShader",
            });
        }
        Ok(name)
    }

    pub(super) fn delete_shader(&self, shader: GLuint) -> Result<(), MesaError> {
        call!(self, DeleteShader, "glDeleteShader", shader)
    }

    pub(super) fn shader_source(&self, shader: GLuint, source: &str) -> Result<(), MesaError> {
        let ptr = source.as_ptr().cast::<c_char>();
        let len = GLint::try_from(source.len()).map_err(|_| MesaError::BadArgument {
            call: "glShaderSource",
            reason: "source too long",
        })?;
        // GL reads one string of `len` bytes (explicit length, no NUL needed).
        call!(self, ShaderSource, "glShaderSource", shader, 1, &ptr, &len)
    }

    pub(super) fn compile_shader(&self, shader: GLuint) -> Result<(), MesaError> {
        call!(self, CompileShader, "glCompileShader", shader)
    }

    pub(super) fn shader_param(&self, shader: GLuint, pname: GLenum) -> Result<GLint, MesaError> {
        let mut v = 0;
        // GL writes one integer for COMPILE_STATUS / INFO_LOG_LENGTH.
        call!(self, GetShaderiv, "glGetShaderiv", shader, pname, &mut v)?;
        Ok(v)
    }

    pub(super) fn shader_info_log(&self, shader: GLuint) -> Result<String, MesaError> {
        let len = self.shader_param(shader, INFO_LOG_LENGTH)?;
        let mut buf = vec![0u8; len.max(1) as usize];
        let mut written = 0;
        // GL writes at most buf.len() bytes including the NUL.
        call!(
            self,
            GetShaderInfoLog,
            "glGetShaderInfoLog",
            shader,
            buf.len() as i32,
            &mut written,
            buf.as_mut_ptr().cast()
        )?;
        buf.truncate(written.max(0) as usize);
        Ok(String::from_utf8_lossy(&buf).into_owned())
    }

    pub(super) fn create_program(&self) -> Result<GLuint, MesaError> {
        let name = call!(self, CreateProgram, "glCreateProgram")?;
        if name == 0 {
            return Err(MesaError::GlNullResult {
                call: "glCreateProgram",
            });
        }
        Ok(name)
    }

    pub(super) fn delete_program(&self, program: GLuint) -> Result<(), MesaError> {
        call!(self, DeleteProgram, "glDeleteProgram", program)
    }

    pub(super) fn attach_shader(&self, program: GLuint, shader: GLuint) -> Result<(), MesaError> {
        call!(self, AttachShader, "glAttachShader", program, shader)
    }

    pub(super) fn link_program(&self, program: GLuint) -> Result<(), MesaError> {
        call!(self, LinkProgram, "glLinkProgram", program)
    }

    pub(super) fn program_param(&self, program: GLuint, pname: GLenum) -> Result<GLint, MesaError> {
        let mut v = 0;
        // GL writes one integer for LINK_STATUS / INFO_LOG_LENGTH.
        call!(self, GetProgramiv, "glGetProgramiv", program, pname, &mut v)?;
        Ok(v)
    }

    pub(super) fn program_info_log(&self, program: GLuint) -> Result<String, MesaError> {
        let len = self.program_param(program, INFO_LOG_LENGTH)?;
        let mut buf = vec![0u8; len.max(1) as usize];
        let mut written = 0;
        // GL writes at most buf.len() bytes including the NUL.
        call!(
            self,
            GetProgramInfoLog,
            "glGetProgramInfoLog",
            program,
            buf.len() as i32,
            &mut written,
            buf.as_mut_ptr().cast()
        )?;
        buf.truncate(written.max(0) as usize);
        Ok(String::from_utf8_lossy(&buf).into_owned())
    }

    pub(super) fn use_program(&self, program: GLuint) -> Result<(), MesaError> {
        call!(self, UseProgram, "glUseProgram", program)
    }

    /// The location of uniform `name`, `None` when the linked program has no such active uniform.
    pub(super) fn uniform_location(
        &self,
        program: GLuint,
        name: &str,
    ) -> Result<Option<GLint>, MesaError> {
        let name = CString::new(name).map_err(|_| MesaError::BadArgument {
            call: "glGetUniformLocation",
            reason: "NUL in name",
        })?;
        // GL reads the NUL-terminated name.
        let loc = call!(
            self,
            GetUniformLocation,
            "glGetUniformLocation",
            program,
            name.as_ptr()
        )?;
        Ok((loc >= 0).then_some(loc))
    }

    pub(super) fn uniform1i(&self, loc: GLint, v: GLint) -> Result<(), MesaError> {
        call!(self, Uniform1i, "glUniform1i", loc, v)
    }

    pub(super) fn uniform1f(&self, loc: GLint, v: f32) -> Result<(), MesaError> {
        call!(self, Uniform1f, "glUniform1f", loc, v)
    }

    pub(super) fn uniform3f(&self, loc: GLint, v: [f32; 3]) -> Result<(), MesaError> {
        call!(self, Uniform3f, "glUniform3f", loc, v[0], v[1], v[2])
    }

    pub(super) fn gen_buffer(&self) -> Result<GLuint, MesaError> {
        let mut name = 0;
        // GL writes one name.
        call!(self, GenBuffers, "glGenBuffers", 1, &mut name)?;
        Ok(name)
    }

    pub(super) fn delete_buffer(&self, name: GLuint) -> Result<(), MesaError> {
        // GL reads one name.
        call!(self, DeleteBuffers, "glDeleteBuffers", 1, &name)
    }

    pub(super) fn bind_buffer(&self, target: GLenum, name: GLuint) -> Result<(), MesaError> {
        call!(self, BindBuffer, "glBindBuffer", target, name)
    }

    /// `glBufferData(target, data, GL_STATIC_DRAW)`.
    pub(super) fn buffer_data<T: Copy>(&self, target: GLenum, data: &[T]) -> Result<(), MesaError> {
        let size =
            isize::try_from(std::mem::size_of_val(data)).map_err(|_| MesaError::BadArgument {
                call: "glBufferData",
                reason: "size",
            })?;
        // GL copies `size` bytes from `data`, which holds exactly that many.
        call!(
            self,
            BufferData,
            "glBufferData",
            target,
            size,
            data.as_ptr().cast(),
            STATIC_DRAW
        )
    }

    pub(super) fn enable_client_state(&self, array: GLenum) -> Result<(), MesaError> {
        call!(self, EnableClientState, "glEnableClientState", array)
    }

    pub(super) fn client_active_texture(&self, unit: GLenum) -> Result<(), MesaError> {
        call!(self, ClientActiveTexture, "glClientActiveTexture", unit)
    }

    /// The four fixed-function array pointers as float arrays at byte `offsets` into the bound
    /// `GL_ARRAY_BUFFER` (`offset` is a buffer offset, never dereferenced by the driver as a
    /// client pointer while a buffer is bound).
    pub(super) fn vertex_pointers(&self, offsets: [usize; 4]) -> Result<(), MesaError> {
        let at = |o: usize| o as *const c_void;
        call!(
            self,
            VertexPointer,
            "glVertexPointer",
            3,
            FLOAT,
            0,
            at(offsets[0])
        )?;
        call!(
            self,
            NormalPointer,
            "glNormalPointer",
            FLOAT,
            0,
            at(offsets[1])
        )?;
        call!(
            self,
            TexCoordPointer,
            "glTexCoordPointer",
            2,
            FLOAT,
            0,
            at(offsets[2])
        )?;
        call!(
            self,
            ColorPointer,
            "glColorPointer",
            4,
            FLOAT,
            0,
            at(offsets[3])
        )
    }

    /// `glDrawElements(GL_TRIANGLES, count, GL_UNSIGNED_INT, 0)` from the bound element buffer.
    ///
    /// The caller guarantees that the bound element buffer holds `count` indices, each below the
    /// vertex count of the bound array buffer (GL does not check either).
    pub(super) fn draw_triangles(&self, count: i32) -> Result<(), MesaError> {
        call!(
            self,
            DrawElements,
            "glDrawElements",
            TRIANGLES,
            count,
            UNSIGNED_INT,
            std::ptr::null()
        )
    }

    pub(super) fn gen_framebuffer(&self) -> Result<GLuint, MesaError> {
        let mut name = 0;
        // GL writes one name.
        call!(self, GenFramebuffers, "glGenFramebuffers", 1, &mut name)?;
        Ok(name)
    }

    pub(super) fn delete_framebuffer(&self, name: GLuint) -> Result<(), MesaError> {
        // GL reads one name.
        call!(self, DeleteFramebuffers, "glDeleteFramebuffers", 1, &name)
    }

    pub(super) fn bind_framebuffer(&self, name: GLuint) -> Result<(), MesaError> {
        call!(
            self,
            BindFramebuffer,
            "glBindFramebuffer",
            FRAMEBUFFER,
            name
        )
    }

    pub(super) fn gen_renderbuffer(&self) -> Result<GLuint, MesaError> {
        let mut name = 0;
        // GL writes one name.
        call!(self, GenRenderbuffers, "glGenRenderbuffers", 1, &mut name)?;
        Ok(name)
    }

    pub(super) fn delete_renderbuffer(&self, name: GLuint) -> Result<(), MesaError> {
        // GL reads one name.
        call!(self, DeleteRenderbuffers, "glDeleteRenderbuffers", 1, &name)
    }

    /// Creates a renderbuffer of `format` and attaches it to the bound framebuffer.
    pub(super) fn attach_renderbuffer(
        &self,
        attachment: GLenum,
        format: GLenum,
        (width, height): (i32, i32),
    ) -> Result<GLuint, MesaError> {
        let rb = self.gen_renderbuffer()?;
        call!(
            self,
            BindRenderbuffer,
            "glBindRenderbuffer",
            RENDERBUFFER,
            rb
        )?;
        call!(
            self,
            RenderbufferStorage,
            "glRenderbufferStorage",
            RENDERBUFFER,
            format,
            width,
            height
        )?;
        call!(
            self,
            FramebufferRenderbuffer,
            "glFramebufferRenderbuffer",
            FRAMEBUFFER,
            attachment,
            RENDERBUFFER,
            rb
        )?;
        Ok(rb)
    }

    pub(super) fn framebuffer_status(&self) -> Result<GLenum, MesaError> {
        call!(
            self,
            CheckFramebufferStatus,
            "glCheckFramebufferStatus",
            FRAMEBUFFER
        )
    }
}

/// A size as GL's signed `GLsizei`.
pub(super) fn to_glsizei(v: u32) -> Result<i32, MesaError> {
    i32::try_from(v).map_err(|_| MesaError::BadArgument {
        call: "GLsizei",
        reason: "size exceeds 2^31 - 1",
    })
}

/// The symbolic name of a GL error code.
pub(super) fn gl_error_name(code: GLenum) -> &'static str {
    match code {
        0x0500 => "GL_INVALID_ENUM",
        0x0501 => "GL_INVALID_VALUE",
        0x0502 => "GL_INVALID_OPERATION",
        0x0503 => "GL_STACK_OVERFLOW",
        0x0504 => "GL_STACK_UNDERFLOW",
        0x0505 => "GL_OUT_OF_MEMORY",
        0x0506 => "GL_INVALID_FRAMEBUFFER_OPERATION",
        _ => "unknown GL error",
    }
}
