//! EGL, opened at run time: a surfaceless Mesa display and a desktop-GL compatibility context.
//!
//! `libEGL.so.1` (GLVND) is opened once per process and never closed: Mesa's driver and its
//! rasterizer threads may outlive any one user, and unloading GL libraries is not reliably safe.
//! Every GL function, core or legacy, comes from `eglGetProcAddress`, which GLVND answers for
//! all of them (`EGL_KHR_client_get_all_proc_addresses`); `libGL.so.1` itself is not needed.

use std::ffi::{c_char, c_void, CStr};
use std::ptr;
use std::sync::{Arc, Mutex, Weak};

use libloading::Library;

use super::env::EnvLease;
use super::MesaError;

type EglDisplay = *mut c_void;
type EglContext = *mut c_void;
type EglInt = i32;
type EglBoolean = u32;
type EglEnum = u32;

const EGL_SUCCESS: EglInt = 0x3000;
const EGL_VENDOR: EglInt = 0x3053;
const EGL_VERSION: EglInt = 0x3054;
const EGL_EXTENSIONS: EglInt = 0x3055;
const EGL_NONE: EglInt = 0x3038;
const EGL_OPENGL_API: EglEnum = 0x30A2;
const EGL_PLATFORM_SURFACELESS_MESA: EglEnum = 0x31DD;
const EGL_CONTEXT_MAJOR_VERSION: EglInt = 0x3098;
const EGL_CONTEXT_MINOR_VERSION: EglInt = 0x30FB;
const EGL_CONTEXT_OPENGL_PROFILE_MASK: EglInt = 0x30FD;
const EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT: EglInt = 0x2;

/// The EGL library name opened with `dlopen`.
const LIBEGL: &str = "libEGL.so.1";

/// The EGL entry points used here.
struct EglFns {
    get_proc_address: unsafe extern "system" fn(*const c_char) -> *const c_void,
    query_string: unsafe extern "system" fn(EglDisplay, EglInt) -> *const c_char,
    get_error: unsafe extern "system" fn() -> EglInt,
    initialize: unsafe extern "system" fn(EglDisplay, *mut EglInt, *mut EglInt) -> EglBoolean,
    terminate: unsafe extern "system" fn(EglDisplay) -> EglBoolean,
    bind_api: unsafe extern "system" fn(EglEnum) -> EglBoolean,
    create_context:
        unsafe extern "system" fn(EglDisplay, *mut c_void, EglContext, *const EglInt) -> EglContext,
    destroy_context: unsafe extern "system" fn(EglDisplay, EglContext) -> EglBoolean,
    make_current:
        unsafe extern "system" fn(EglDisplay, *mut c_void, *mut c_void, EglContext) -> EglBoolean,
    get_current_context: unsafe extern "system" fn() -> EglContext,
    get_platform_display_ext:
        unsafe extern "system" fn(EglEnum, *mut c_void, *const EglInt) -> EglDisplay,
}

/// The loaded library, shared for the rest of the process once loading succeeded.
static FNS: Mutex<Option<&'static EglFns>> = Mutex::new(None);

/// The display currently initialized, shared by every [`Context`] of the process.
static DISPLAY: Mutex<Weak<Display>> = Mutex::new(Weak::new());

fn load_fns() -> Result<&'static EglFns, MesaError> {
    let mut slot = FNS.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    if let Some(fns) = *slot {
        return Ok(fns);
    }
    // SAFETY: libEGL's initialisers only set up GLVND's dispatch tables; they have no
    // preconditions on the caller.
    let lib = unsafe { Library::new(LIBEGL) }.map_err(|err| MesaError::LibraryMissing {
        library: LIBEGL,
        package: "libegl1 libegl-mesa0 libgl1-mesa-dri",
        reason: err.to_string(),
    })?;
    let lib: &'static Library = Box::leak(Box::new(lib));
    macro_rules! sym {
        ($name:literal) => {
            // SAFETY: the symbol is the EGL 1.4 entry point of that name, whose C signature is
            // the field's type; the library is leaked, so the pointer stays valid.
            *unsafe { lib.get(concat!($name, "\0").as_bytes()) }.map_err(|_| {
                MesaError::EntryPointMissing {
                    name: $name.to_owned(),
                    library: LIBEGL,
                }
            })?
        };
    }
    let get_proc_address: unsafe extern "system" fn(*const c_char) -> *const c_void =
        sym!("eglGetProcAddress");
    let query_string: unsafe extern "system" fn(EglDisplay, EglInt) -> *const c_char =
        sym!("eglQueryString");
    let client = egl_string(query_string, ptr::null_mut(), EGL_EXTENSIONS);
    for (ext, what) in [
        ("EGL_EXT_platform_base", "eglGetPlatformDisplayEXT"),
        (
            "EGL_MESA_platform_surfaceless",
            "a display without a window system",
        ),
        (
            "EGL_KHR_client_get_all_proc_addresses",
            "GL entry points from eglGetProcAddress",
        ),
    ] {
        if !has_extension(&client, ext) {
            return Err(MesaError::ExtensionMissing {
                extension: ext,
                what,
            });
        }
    }
    // SAFETY: eglGetProcAddress takes a NUL-terminated name and has no other precondition.
    let platform_display = unsafe { get_proc_address(c"eglGetPlatformDisplayEXT".as_ptr()) };
    if platform_display.is_null() {
        return Err(MesaError::EntryPointMissing {
            name: "eglGetPlatformDisplayEXT".into(),
            library: LIBEGL,
        });
    }
    let fns = EglFns {
        get_proc_address,
        query_string,
        get_error: sym!("eglGetError"),
        initialize: sym!("eglInitialize"),
        terminate: sym!("eglTerminate"),
        bind_api: sym!("eglBindAPI"),
        create_context: sym!("eglCreateContext"),
        destroy_context: sym!("eglDestroyContext"),
        make_current: sym!("eglMakeCurrent"),
        get_current_context: sym!("eglGetCurrentContext"),
        // SAFETY: EGL_EXT_platform_base (checked above) defines eglGetPlatformDisplayEXT with
        // exactly this signature; the pointer is non-null.
        get_platform_display_ext: unsafe {
            std::mem::transmute::<
                *const c_void,
                unsafe extern "system" fn(EglEnum, *mut c_void, *const EglInt) -> EglDisplay,
            >(platform_display)
        },
    };
    let fns: &'static EglFns = Box::leak(Box::new(fns));
    *slot = Some(fns);
    Ok(fns)
}

/// Reads an EGL string (empty when EGL returns none).
fn egl_string(
    query: unsafe extern "system" fn(EglDisplay, EglInt) -> *const c_char,
    display: EglDisplay,
    name: EglInt,
) -> String {
    // SAFETY: eglQueryString accepts EGL_NO_DISPLAY for client extensions and any initialized
    // display; it returns null or a static NUL-terminated string.
    let s = unsafe { query(display, name) };
    if s.is_null() {
        return String::new();
    }
    // SAFETY: non-null results are NUL-terminated strings owned by EGL for the display's life.
    unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned()
}

fn has_extension(list: &str, name: &str) -> bool {
    list.split_ascii_whitespace().any(|e| e == name)
}

/// The initialized surfaceless display; terminated when the last context using it is gone.
struct Display {
    fns: &'static EglFns,
    handle: EglDisplay,
    /// Keeps `LP_NUM_THREADS` fixed while the driver runs.
    lease: EnvLease,
}

// SAFETY: EGLDisplay handles are process-wide and EGL calls on them are thread-safe (EGL 1.5
// section 3: "EGL and its client APIs must be threadsafe"); `fns` points to leaked, immutable data.
unsafe impl Send for Display {}
// SAFETY: as for Send; `Display` has no interior mutability.
unsafe impl Sync for Display {}

impl Drop for Display {
    fn drop(&mut self) {
        // SAFETY: the handle was initialized by this Display and every context on it is gone
        // (each holds an Arc to it). A failure here leaves nothing to clean up.
        unsafe { (self.fns.terminate)(self.handle) };
    }
}

impl Display {
    fn egl_error(&self, call: &'static str) -> MesaError {
        // SAFETY: eglGetError has no preconditions.
        let code = unsafe { (self.fns.get_error)() };
        MesaError::Egl { call, code }
    }

    /// The display of this process for `threads` rasterizer threads, initialized on first use.
    fn shared(threads: usize) -> Result<Arc<Display>, MesaError> {
        let mut slot = DISPLAY
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        if let Some(display) = slot.upgrade() {
            if display.lease.threads() != threads {
                return Err(MesaError::ThreadCountConflict {
                    active: display.lease.threads(),
                    requested: threads,
                });
            }
            return Ok(display);
        }
        let lease =
            EnvLease::acquire(threads).map_err(|active| MesaError::ThreadCountConflict {
                active,
                requested: threads,
            })?;
        let fns = load_fns()?;
        let attribs = [EGL_NONE];
        // SAFETY: the platform enum is the surfaceless one (its extension was checked), whose
        // native display must be EGL_DEFAULT_DISPLAY (null); the attribute list is terminated.
        let handle = unsafe {
            (fns.get_platform_display_ext)(
                EGL_PLATFORM_SURFACELESS_MESA,
                ptr::null_mut(),
                attribs.as_ptr(),
            )
        };
        if handle.is_null() {
            // SAFETY: eglGetError has no preconditions.
            let code = unsafe { (fns.get_error)() };
            return Err(MesaError::Egl {
                call: "eglGetPlatformDisplayEXT",
                code,
            });
        }
        let (mut major, mut minor) = (0, 0);
        // SAFETY: the handle is a valid display; the out-pointers point to live locals.
        if unsafe { (fns.initialize)(handle, &mut major, &mut minor) } == 0 {
            // SAFETY: eglGetError has no preconditions.
            let code = unsafe { (fns.get_error)() };
            return Err(MesaError::Egl {
                call: "eglInitialize",
                code,
            });
        }
        let display = Arc::new(Display { fns, handle, lease });
        let exts = egl_string(fns.query_string, handle, EGL_EXTENSIONS);
        for (ext, what) in [
            (
                "EGL_KHR_no_config_context",
                "a context without an EGLConfig",
            ),
            (
                "EGL_KHR_surfaceless_context",
                "a context current without a surface",
            ),
            (
                "EGL_KHR_create_context",
                "the compatibility-profile attribute",
            ),
        ] {
            if !has_extension(&exts, ext) {
                return Err(MesaError::ExtensionMissing {
                    extension: ext,
                    what,
                });
            }
        }
        *slot = Arc::downgrade(&display);
        Ok(display)
    }
}

/// A desktop OpenGL compatibility-profile context on the surfaceless display.
///
/// Not `Send`: the context is made current on the thread that created it.
pub(super) struct Context {
    display: Arc<Display>,
    handle: EglContext,
}

impl Context {
    /// Creates a context asking for OpenGL 2.1 with the compatibility-profile bit (Mesa answers
    /// with its highest compatibility version, 4.5 on llvmpipe) and makes it current.
    pub(super) fn new(threads: usize) -> Result<Context, MesaError> {
        let display = Display::shared(threads)?;
        let fns = display.fns;
        // SAFETY: EGL_OPENGL_API is a valid API enum; the call only changes thread state.
        if unsafe { (fns.bind_api)(EGL_OPENGL_API) } == 0 {
            return Err(display.egl_error("eglBindAPI"));
        }
        let attribs = [
            EGL_CONTEXT_MAJOR_VERSION,
            2,
            EGL_CONTEXT_MINOR_VERSION,
            1,
            EGL_CONTEXT_OPENGL_PROFILE_MASK,
            EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT,
            EGL_NONE,
        ];
        // SAFETY: the display is initialized; EGL_NO_CONFIG_KHR (null) is allowed by
        // EGL_KHR_no_config_context (checked); no share context; the list is EGL_NONE-terminated.
        let handle = unsafe {
            (fns.create_context)(
                display.handle,
                ptr::null_mut(),
                ptr::null_mut(),
                attribs.as_ptr(),
            )
        };
        if handle.is_null() {
            return Err(display.egl_error("eglCreateContext"));
        }
        let context = Context { display, handle };
        context.make_current()?;
        Ok(context)
    }

    /// Makes the context current on this thread unless it already is.
    pub(super) fn make_current(&self) -> Result<(), MesaError> {
        let fns = self.display.fns;
        // SAFETY: eglGetCurrentContext has no preconditions.
        if unsafe { (fns.get_current_context)() } == self.handle {
            return Ok(());
        }
        // SAFETY: display and context are valid; EGL_NO_SURFACE for both surfaces is allowed by
        // EGL_KHR_surfaceless_context (checked).
        let ok = unsafe {
            (fns.make_current)(
                self.display.handle,
                ptr::null_mut(),
                ptr::null_mut(),
                self.handle,
            )
        };
        if ok == 0 {
            return Err(self.display.egl_error("eglMakeCurrent"));
        }
        Ok(())
    }

    /// Looks up a GL function (null when EGL does not know it).
    pub(super) fn proc_address(&self, name: &CStr) -> *const c_void {
        // SAFETY: the name is NUL-terminated; eglGetProcAddress has no other precondition.
        unsafe { (self.display.fns.get_proc_address)(name.as_ptr()) }
    }

    /// EGL vendor and version strings of the display, e.g. `("Mesa Project", "1.5")`.
    pub(super) fn egl_vendor_version(&self) -> (String, String) {
        let d = &self.display;
        (
            egl_string(d.fns.query_string, d.handle, EGL_VENDOR),
            egl_string(d.fns.query_string, d.handle, EGL_VERSION),
        )
    }
}

impl Drop for Context {
    fn drop(&mut self) {
        let fns = self.display.fns;
        // SAFETY: releasing the current context (when it is ours) and destroying it are valid on
        // an initialized display; failures leave nothing more to clean up.
        unsafe {
            if (fns.get_current_context)() == self.handle {
                (fns.make_current)(
                    self.display.handle,
                    ptr::null_mut(),
                    ptr::null_mut(),
                    ptr::null_mut(),
                );
            }
            (fns.destroy_context)(self.display.handle, self.handle);
        }
    }
}

/// The symbolic name of an EGL error code.
pub(super) fn egl_error_name(code: i32) -> &'static str {
    match code {
        EGL_SUCCESS => "EGL_SUCCESS",
        0x3001 => "EGL_NOT_INITIALIZED",
        0x3002 => "EGL_BAD_ACCESS",
        0x3003 => "EGL_BAD_ALLOC",
        0x3004 => "EGL_BAD_ATTRIBUTE",
        0x3005 => "EGL_BAD_CONFIG",
        0x3006 => "EGL_BAD_CONTEXT",
        0x3007 => "EGL_BAD_CURRENT_SURFACE",
        0x3008 => "EGL_BAD_DISPLAY",
        0x3009 => "EGL_BAD_MATCH",
        0x300A => "EGL_BAD_NATIVE_PIXMAP",
        0x300B => "EGL_BAD_NATIVE_WINDOW",
        0x300C => "EGL_BAD_PARAMETER",
        0x300D => "EGL_BAD_SURFACE",
        0x300E => "EGL_CONTEXT_LOST",
        _ => "unknown EGL error",
    }
}
