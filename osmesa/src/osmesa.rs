//! The 13 functions of Mesa's `GL/osmesa.h`, over one [`OsContext`] per OSMesa context.
//!
//! An `OSMesaContext` handle is the address of a boxed [`OsContext`], so
//! `OSMesaGetCurrentContext` returns exactly the handle `OSMesaCreateContext*` gave. The
//! engine renders into its own surface (RGBA8, or RGBA32F for `GL_UNSIGNED_SHORT` and
//! `GL_FLOAT` buffers); [`crate::buffer`] converts it into the caller's buffer at the points
//! where OSMesa promises the image is there (`glFinish`, `glFlush`, `OSMesaMakeCurrent` of
//! another buffer or context, `OSMesaDestroyContext`), and loads the caller's buffer into
//! the surface when it is bound, so that what was in it is the colour buffer's content.

use std::ffi::{c_char, c_void, CStr};
use std::ptr;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, OnceLock};

use tessera_engine::share::ShareGroup;
use tessera_engine::{ColorFormat, Context, ContextOptions, DepthFormat, MAX_SURFACE_SIZE};
use tessera_jit::{Jit, JitOptions};

use crate::buffer::{self, Layout, PixelType};
use crate::current::{current, set_current};
use crate::types::*;

/// `OSMESA_COLOR_INDEX` (unsupported: GL 2.1 contexts here are RGBA).
const OSMESA_COLOR_INDEX: GLenum = 0x1900;
/// `OSMESA_RGBA` (`GL_RGBA`).
pub const OSMESA_RGBA: GLenum = 0x1908;
/// `OSMESA_BGRA`.
pub const OSMESA_BGRA: GLenum = 0x1;
/// `OSMESA_ARGB`.
pub const OSMESA_ARGB: GLenum = 0x2;
/// `OSMESA_RGB` (`GL_RGB`).
pub const OSMESA_RGB: GLenum = 0x1907;
/// `OSMESA_BGR`.
pub const OSMESA_BGR: GLenum = 0x4;
/// `OSMESA_RGB_565`.
pub const OSMESA_RGB_565: GLenum = 0x5;

const OSMESA_ROW_LENGTH: GLint = 0x10;
const OSMESA_Y_UP: GLint = 0x11;
const OSMESA_WIDTH: GLint = 0x20;
const OSMESA_HEIGHT: GLint = 0x21;
const OSMESA_FORMAT: GLint = 0x22;
const OSMESA_TYPE: GLint = 0x23;
const OSMESA_MAX_WIDTH: GLint = 0x24;
const OSMESA_MAX_HEIGHT: GLint = 0x25;
const OSMESA_DEPTH_BITS: GLint = 0x30;
const OSMESA_STENCIL_BITS: GLint = 0x31;
const OSMESA_ACCUM_BITS: GLint = 0x32;
const OSMESA_PROFILE: GLint = 0x33;
const OSMESA_CORE_PROFILE: GLint = 0x34;
const OSMESA_COMPAT_PROFILE: GLint = 0x35;
const OSMESA_CONTEXT_MAJOR_VERSION: GLint = 0x36;
const OSMESA_CONTEXT_MINOR_VERSION: GLint = 0x37;

/// The one JIT of the process: every context compiles with it and shares its cache.
fn jit() -> Option<Arc<Jit>> {
    static JIT: OnceLock<Option<Arc<Jit>>> = OnceLock::new();
    JIT.get_or_init(|| match Jit::new(JitOptions::default()) {
        Ok(j) => Some(Arc::new(j)),
        Err(e) => {
            eprintln!("libOSMesa (Tessera): no JIT for this CPU: {e}");
            None
        }
    })
    .clone()
}

/// A small number per thread, for [`OsContext::owner`] (0 is "no thread").
fn thread_number() -> u64 {
    static NEXT: AtomicU64 = AtomicU64::new(1);
    thread_local! {
        static ID: u64 = NEXT.fetch_add(1, Ordering::Relaxed);
    }
    ID.with(|id| *id)
}

/// The caller's buffer a context is bound to.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Bound {
    pub ptr: *mut c_void,
    pub ty: PixelType,
    pub width: u32,
    pub height: u32,
}

/// One OSMesa context: the engine's GL state and what OSMesa adds to it.
pub struct OsContext {
    /// The GL state.
    pub(crate) gl: Context,
    /// `OSMESA_RGBA`, ... as created.
    pub(crate) format: GLenum,
    /// `OSMesaColorClamp`: clamp the colours of a float buffer when writing it.
    pub(crate) clamp: bool,
    /// The buffer of the last successful `OSMesaMakeCurrent`.
    pub(crate) bound: Option<Bound>,
    /// `OSMESA_ROW_LENGTH` in pixels (0: the buffer's width).
    pub(crate) row_length: u32,
    /// `OSMESA_Y_UP`: the first row in memory is the bottom one.
    pub(crate) y_up: bool,
    /// Whether the surface has been given a size yet (the first `OSMesaMakeCurrent` sets
    /// the viewport and scissor box, later ones leave them).
    pub(crate) sized: bool,
    /// The thread this context is current on (0: none).
    owner: AtomicU64,
    /// What `OSMesaGetDepthBuffer` last returned, kept alive for the caller.
    pub(crate) depth_values: Vec<u32>,
    /// The context's share group, for contexts created with this one as their sharelist.
    group: ShareGroup,
    /// The `gl*Pointer` calls, for the draws and `glGetPointerv`.
    pub(crate) arrays: crate::gl::ClientArrays,
    /// The caller's `glSelectBuffer`/`glFeedbackBuffer` memory (null before the call).
    pub(crate) select_buffer: *mut GLuint,
    pub(crate) feedback_buffer: *mut GLfloat,
    /// Per `glPushClientAttrib`, the arrays it saved (`None` without the vertex-array bit).
    pub(crate) client_stack: Vec<Option<crate::gl::ClientArrays>>,
}

impl OsContext {
    /// The layout of the bound buffer.
    pub(crate) fn layout(&self) -> Option<Layout> {
        let b = self.bound?;
        Some(Layout {
            format: self.format,
            ty: b.ty,
            width: b.width,
            height: b.height,
            row_length: if self.row_length == 0 {
                b.width
            } else {
                self.row_length
            },
            y_up: self.y_up,
        })
    }

    /// Stops drawing into the caller's buffer (it keeps the last image): before the buffer
    /// may go away, at release, and when its layout stops being the surface's.
    pub(crate) fn unlend(&mut self) {
        if let Some(fb) = self.gl.surface_mut() {
            fb.reclaim_rgba8(0);
        }
    }

    /// Writes the image into the bound buffer (`glFinish`, `glFlush`, release, destroy);
    /// nothing to do when the rasterizer draws into it.
    pub(crate) fn present(&mut self) {
        if let (Some(b), Some(layout), Some(fb)) = (self.bound, self.layout(), self.gl.surface()) {
            if fb.is_lent(0) {
                return;
            }
            // SAFETY: the caller promised `OSMesaMakeCurrent` a buffer of this layout that
            // stays valid while it is bound.
            unsafe { buffer::store(fb, &layout, b.ptr, self.clamp) };
        }
    }
}

/// The attributes of a new context.
struct Attribs {
    format: GLenum,
    depth_bits: GLint,
    stencil_bits: GLint,
    accum_bits: GLint,
}

fn create(a: Attribs, share: *mut OsContext) -> *mut OsContext {
    let format_ok = matches!(
        a.format,
        OSMESA_RGBA | OSMESA_BGRA | OSMESA_ARGB | OSMESA_RGB | OSMESA_BGR | OSMESA_RGB_565
    );
    if !format_ok || a.depth_bits < 0 || a.stencil_bits < 0 || a.accum_bits < 0 {
        if a.format == OSMESA_COLOR_INDEX {
            eprintln!("libOSMesa (Tessera): colour-index contexts are not supported");
        }
        return ptr::null_mut();
    }
    // SAFETY: a non-null sharelist is a live handle (the contract of the create calls); its
    // group handle is set at creation and never changes, so reading it races with nothing.
    let group = (!share.is_null()).then(|| unsafe { (*share).group.clone() });
    // 1..=24 bits of depth are a 24-bit buffer, more a 32-bit float one: GL's bit counts
    // are minimums, and the rasterizer has these two depth formats.
    let depth = match a.depth_bits {
        0 => None,
        1..=24 => Some(DepthFormat::D24),
        _ => Some(DepthFormat::F32),
    };
    let stencil = a.stencil_bits > 0;
    let opts = ContextOptions {
        color: ColorFormat::Rgba8,
        depth,
        stencil,
        jit: jit(),
        share: group,
        ..ContextOptions::new(1, 1)
    };
    let Ok(mut gl) = Context::with_options(opts) else {
        return ptr::null_mut();
    };
    if a.accum_bits > 0 {
        // 16 bits per channel whatever was asked, as Mesa's; it follows the surface's size.
        gl.set_accum_bits(16);
    }
    let group = gl.share_group();
    Box::into_raw(Box::new(OsContext {
        group,
        gl,
        format: a.format,
        clamp: false,
        bound: None,
        row_length: 0,
        y_up: true,
        sized: false,
        owner: AtomicU64::new(0),
        depth_values: Vec::new(),
        arrays: Default::default(),
        client_stack: Vec::new(),
        select_buffer: ptr::null_mut(),
        feedback_buffer: ptr::null_mut(),
    }))
}

/// `OSMesaCreateContext(format, sharelist)`: [`OSMesaCreateContextExt`] with 24 bits of
/// depth, 8 of stencil and no accumulation buffer, as Mesa's.
#[no_mangle]
pub extern "C" fn OSMesaCreateContext(format: GLenum, sharelist: *mut OsContext) -> *mut OsContext {
    OSMesaCreateContextExt(format, 24, 8, 0, sharelist)
}

/// `OSMesaCreateContextExt`: a GL 2.1 compatibility context with the colour format and at
/// least the given depth and stencil bits; NULL for an unknown format or negative sizes.
#[no_mangle]
pub extern "C" fn OSMesaCreateContextExt(
    format: GLenum,
    depth_bits: GLint,
    stencil_bits: GLint,
    accum_bits: GLint,
    sharelist: *mut OsContext,
) -> *mut OsContext {
    let a = Attribs {
        format,
        depth_bits,
        stencil_bits,
        accum_bits,
    };
    guard("OSMesaCreateContextExt", ptr::null_mut(), || {
        create(a, sharelist)
    })
}

/// `OSMesaCreateContextAttribs`: a zero-terminated list of attribute/value pairs. NULL for
/// an unknown attribute, a core profile, or a version above 2.1.
///
/// # Safety
/// `attrib_list` is NULL or a zero-terminated list of pairs, as the header says.
#[no_mangle]
pub unsafe extern "C" fn OSMesaCreateContextAttribs(
    attrib_list: *const GLint,
    sharelist: *mut OsContext,
) -> *mut OsContext {
    let mut a = Attribs {
        format: OSMESA_RGBA,
        depth_bits: 24,
        stencil_bits: 8,
        accum_bits: 0,
    };
    let (mut major, mut minor) = (1, 0);
    let mut p = attrib_list;
    // SAFETY: per the contract, each read is inside the terminated list.
    while !p.is_null() && unsafe { *p } != 0 {
        let (name, value) = unsafe { (*p, *p.add(1)) };
        match name {
            OSMESA_FORMAT => a.format = value as GLenum,
            OSMESA_DEPTH_BITS => a.depth_bits = value,
            OSMESA_STENCIL_BITS => a.stencil_bits = value,
            OSMESA_ACCUM_BITS => a.accum_bits = value,
            OSMESA_PROFILE if value == OSMESA_COMPAT_PROFILE => {}
            OSMESA_PROFILE if value == OSMESA_CORE_PROFILE => return ptr::null_mut(),
            OSMESA_CONTEXT_MAJOR_VERSION => major = value,
            OSMESA_CONTEXT_MINOR_VERSION => minor = value,
            _ => return ptr::null_mut(),
        }
        p = unsafe { p.add(2) };
    }
    if (major, minor) > (2, 1) || major < 1 || minor < 0 {
        return ptr::null_mut();
    }
    guard("OSMesaCreateContextAttribs", ptr::null_mut(), || {
        create(a, sharelist)
    })
}

/// `OSMesaDestroyContext`: writes the image into the bound buffer, releases the context if
/// it is current on this thread, and frees it. A context current on another thread is not
/// destroyed (that thread is still using it): a line on stderr says so.
///
/// # Safety
/// `ctx` is NULL or a handle from `OSMesaCreateContext*` not yet destroyed.
#[no_mangle]
pub unsafe extern "C" fn OSMesaDestroyContext(ctx: *mut OsContext) {
    if ctx.is_null() {
        return;
    }
    // SAFETY: per the contract.
    let os = unsafe { &mut *ctx };
    let owner = os.owner.load(Ordering::Acquire);
    if owner != 0 && owner != thread_number() {
        eprintln!("libOSMesa (Tessera): OSMesaDestroyContext of a context current on another thread; not destroyed");
        return;
    }
    guard("OSMesaDestroyContext", (), || os.present());
    if current() == ctx {
        set_current(ptr::null_mut());
    }
    // SAFETY: the handle came from `Box::into_raw` in `create` and nothing else holds it.
    drop(unsafe { Box::from_raw(ctx) });
}

/// `OSMesaMakeCurrent`: binds `buffer` (`width` x `height` pixels of `ty`, laid out as the
/// context's format, `OSMESA_ROW_LENGTH` and `OSMESA_Y_UP` say) and makes the context
/// current on this thread. `(NULL, NULL, ..)` releases the current context and returns
/// TRUE. GL_FALSE for a NULL buffer, a size of 0 or above the maximum, a type the format
/// does not take, or a context current on another thread.
///
/// # Safety
/// `ctx` is NULL or a live handle, and `buffer` holds at least the bytes the layout needs
/// for as long as it is bound.
#[no_mangle]
pub unsafe extern "C" fn OSMesaMakeCurrent(
    ctx: *mut OsContext,
    buffer: *mut c_void,
    ty: GLenum,
    width: GLsizei,
    height: GLsizei,
) -> GLboolean {
    let me = thread_number();
    let previous = current();
    if ctx.is_null() {
        if buffer.is_null() {
            release(previous);
            return GL_TRUE;
        }
        return GL_FALSE;
    }
    // SAFETY: per the contract.
    let os = unsafe { &mut *ctx };
    let Some(ty) = PixelType::for_format(os.format, ty) else {
        return GL_FALSE;
    };
    let max = MAX_SURFACE_SIZE as GLsizei;
    if buffer.is_null() || width <= 0 || height <= 0 || width > max || height > max {
        return GL_FALSE;
    }
    if os
        .owner
        .compare_exchange(0, me, Ordering::AcqRel, Ordering::Acquire)
        .is_err_and(|o| o != me)
    {
        eprintln!("libOSMesa (Tessera): OSMesaMakeCurrent of a context current on another thread");
        return GL_FALSE;
    }
    if previous != ctx {
        release(previous);
    } else {
        guard("OSMesaMakeCurrent", (), || os.present());
    }
    let ok = guard("OSMesaMakeCurrent", false, || {
        bind(os, buffer, ty, width as u32, height as u32)
    });
    if !ok {
        os.owner.store(0, Ordering::Release);
        return GL_FALSE;
    }
    set_current(ctx);
    GL_TRUE
}

/// Gives `os` the buffer: the surface takes its size (and, the first time, the viewport
/// and scissor box) and its content.
fn bind(os: &mut OsContext, ptr: *mut c_void, ty: PixelType, width: u32, height: u32) -> bool {
    let color = ty.surface_format();
    let same = os.gl.surface().is_some_and(|fb| {
        fb.width() == width && fb.height() == height && fb.color_formats().first() == Some(&color)
    });
    if !same && os.gl.resize_surface(width, height, color).is_err() {
        return false;
    }
    if !os.sized {
        let (w, h) = (width as GLint, height as GLint);
        os.gl.viewport(0, 0, w, h);
        os.gl.scissor(0, 0, w, h);
        os.sized = true;
    }
    os.bound = Some(Bound {
        ptr,
        ty,
        width,
        height,
    });
    if let (Some(layout), Some(fb)) = (os.layout(), os.gl.surface_mut()) {
        // SAFETY: the caller's buffer has this layout and stays valid while bound (the
        // contract of OSMesaMakeCurrent); it is reclaimed at release and destruction.
        let lent = layout.is_surface_layout() && unsafe { fb.lend_rgba8(0, ptr.cast()) };
        if !lent {
            fb.reclaim_rgba8(0);
            // SAFETY: as above.
            unsafe { buffer::load(fb, &layout, ptr) };
        }
    }
    true
}

/// Writes `ctx`'s image out and makes no context current on this thread.
fn release(ctx: *mut OsContext) {
    if ctx.is_null() {
        return;
    }
    // SAFETY: the thread's current context is live and owned by this thread.
    let os = unsafe { &mut *ctx };
    guard("OSMesaMakeCurrent", (), || os.present());
    os.unlend();
    os.owner.store(0, Ordering::Release);
    set_current(ptr::null_mut());
}

/// `OSMesaGetCurrentContext`: this thread's current context, NULL for none.
#[no_mangle]
pub extern "C" fn OSMesaGetCurrentContext() -> *mut OsContext {
    current()
}

/// `OSMesaPixelStore`: `OSMESA_ROW_LENGTH` (pixels per row of the buffer, 0 for its width)
/// and `OSMESA_Y_UP` (non-zero: the first row is the bottom one, the default) of the current
/// context. Applies from the next `glFinish`/`glFlush`; other names and negative row
/// lengths are ignored with a line on stderr, as Mesa records an error no one can query.
#[no_mangle]
pub extern "C" fn OSMesaPixelStore(pname: GLint, value: GLint) {
    crate::current::with_os("OSMesaPixelStore", |os| {
        match pname {
            OSMESA_ROW_LENGTH if value >= 0 => os.row_length = value as u32,
            OSMESA_Y_UP => os.y_up = value != 0,
            _ => eprintln!("libOSMesa (Tessera): OSMesaPixelStore({pname:#x}, {value}) is invalid"),
        }
        if !os.layout().is_some_and(|l| l.is_surface_layout()) {
            os.unlend();
        }
    })
}

/// `OSMesaGetIntegerv`: the current context's buffer size, format and type, row length and
/// orientation, and the largest buffer size. Unknown names leave `value` unchanged.
///
/// # Safety
/// `value` is NULL or points to a writable `GLint`.
#[no_mangle]
pub unsafe extern "C" fn OSMesaGetIntegerv(pname: GLint, value: *mut GLint) {
    let v = crate::current::with_os("OSMesaGetIntegerv", |os| {
        let b = os.bound;
        Some(match pname {
            OSMESA_WIDTH => b.map_or(0, |b| b.width as GLint),
            OSMESA_HEIGHT => b.map_or(0, |b| b.height as GLint),
            OSMESA_FORMAT => os.format as GLint,
            OSMESA_TYPE => b.map_or(0, |b| b.ty.gl_type() as GLint),
            OSMESA_ROW_LENGTH => os.row_length as GLint,
            OSMESA_Y_UP => GLint::from(os.y_up),
            OSMESA_MAX_WIDTH | OSMESA_MAX_HEIGHT => MAX_SURFACE_SIZE as GLint,
            _ => return None,
        })
    });
    if let (Some(v), false) = (v, value.is_null()) {
        // SAFETY: per the contract.
        unsafe { *value = v };
    }
}

/// `OSMesaGetDepthBuffer`: the depth buffer of `c` as Mesa gives it: one 32-bit value per
/// pixel, bottom row first, `width` per row (24-bit depth in the low bits with the stencil
/// value in the top 8 when there is stencil; a 32-bit float buffer as 32-bit unsigned
/// normalized). The pointer stays valid until the next call for this context or its
/// destruction. GL_FALSE (and zeros) without a depth buffer or a bound buffer.
///
/// # Safety
/// `c` is NULL or a live handle not current on another thread; the out-pointers are NULL or
/// writable.
#[no_mangle]
pub unsafe extern "C" fn OSMesaGetDepthBuffer(
    c: *mut OsContext,
    width: *mut GLint,
    height: *mut GLint,
    bytes_per_value: *mut GLint,
    buffer: *mut *mut c_void,
) -> GLboolean {
    let mut out = (0, 0, 0, ptr::null_mut());
    if !c.is_null() {
        // SAFETY: per the contract.
        let os = unsafe { &mut *c };
        guard("OSMesaGetDepthBuffer", (), || {
            if let Some(fb) = os.gl.surface() {
                if buffer::depth_values(fb, &mut os.depth_values) {
                    out = (
                        fb.width() as GLint,
                        fb.height() as GLint,
                        4,
                        os.depth_values.as_mut_ptr().cast(),
                    );
                }
            }
        });
    }
    // SAFETY: per the contract.
    unsafe { write_out(width, height, bytes_per_value, buffer, out) };
    GLboolean::from(!out.3.is_null())
}

/// `OSMesaGetColorBuffer`: the bound buffer of `c`, its size and its format. The buffer
/// holds the image after `glFinish`/`glFlush`. GL_FALSE (and zeros) with none bound.
///
/// # Safety
/// As [`OSMesaGetDepthBuffer`].
#[no_mangle]
pub unsafe extern "C" fn OSMesaGetColorBuffer(
    c: *mut OsContext,
    width: *mut GLint,
    height: *mut GLint,
    format: *mut GLint,
    buffer: *mut *mut c_void,
) -> GLboolean {
    let mut out = (0, 0, 0, ptr::null_mut());
    if !c.is_null() {
        // SAFETY: per the contract.
        let os = unsafe { &*c };
        if let Some(b) = os.bound {
            out = (
                b.width as GLint,
                b.height as GLint,
                os.format as GLint,
                b.ptr,
            );
        }
    }
    // SAFETY: per the contract.
    unsafe { write_out(width, height, format, buffer, out) };
    GLboolean::from(!out.3.is_null())
}

unsafe fn write_out(
    a: *mut GLint,
    b: *mut GLint,
    c: *mut GLint,
    d: *mut *mut c_void,
    (va, vb, vc, vd): (GLint, GLint, GLint, *mut c_void),
) {
    // SAFETY: the callers pass NULL or writable pointers.
    unsafe {
        if !a.is_null() {
            *a = va;
        }
        if !b.is_null() {
            *b = vb;
        }
        if !c.is_null() {
            *c = vc;
        }
        if !d.is_null() {
            *d = vd;
        }
    }
}

/// `OSMesaGetProcAddress`: any exported function by name (the OSMesa functions and every
/// `gl*` entry point), NULL for other names.
///
/// # Safety
/// `name` is NULL or a NUL-terminated string.
#[no_mangle]
pub unsafe extern "C" fn OSMesaGetProcAddress(name: *const c_char) -> *const c_void {
    if name.is_null() {
        return ptr::null();
    }
    // SAFETY: per the contract.
    let Ok(name) = unsafe { CStr::from_ptr(name) }.to_str() else {
        return ptr::null();
    };
    crate::EXPORTS
        .binary_search_by(|(n, _)| (*n).cmp(name))
        .map_or(ptr::null(), |i| crate::EXPORTS[i].1 .0)
}

/// `OSMesaColorClamp`: whether the colours written into a `GL_FLOAT` buffer of the current
/// context are clamped to [0, 1] (off by default, as `GL/osmesa.h` says; the other buffer
/// types hold [0, 1] by their range).
#[no_mangle]
pub extern "C" fn OSMesaColorClamp(enable: GLboolean) {
    crate::current::with_os("OSMesaColorClamp", |os| os.clamp = enable != GL_FALSE)
}

/// `OSMesaPostprocess`: Mesa's post-processing filters (`pp_*`) are not provided; a
/// documented no-op that says so on stderr, as Mesa does for an unknown filter.
///
/// # Safety
/// `filter` is NULL or a NUL-terminated string.
#[no_mangle]
pub unsafe extern "C" fn OSMesaPostprocess(
    _osmesa: *mut OsContext,
    filter: *const c_char,
    _enable_value: GLuint,
) {
    let name = if filter.is_null() {
        String::new()
    } else {
        // SAFETY: per the contract.
        unsafe { CStr::from_ptr(filter) }
            .to_string_lossy()
            .into_owned()
    };
    eprintln!("libOSMesa (Tessera): OSMesaPostprocess filter {name:?} is not available");
}

/// Runs `f`, turning a panic into `fallback` and one line on stderr.
fn guard<R>(name: &str, fallback: R, f: impl FnOnce() -> R) -> R {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).unwrap_or_else(|_| {
        eprintln!("libOSMesa (Tessera): internal error in {name}");
        fallback
    })
}

pub(crate) const GL_TRUE: GLboolean = 1;
pub(crate) const GL_FALSE: GLboolean = 0;
