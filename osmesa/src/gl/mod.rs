//! The hand-written `gl*` entry points, by area, and the helpers they share.
//!
//! Each entry point is one line in an [`entries!`] block: the C signature (checked against
//! the header by the build script) and the engine call it becomes. Pointers are read with
//! the helpers below, which treat NULL as "no values" (GL leaves NULL undefined where it
//! does not allow it; here it never crashes).

use std::ffi::{c_char, CStr};

use tessera_engine::Context;

/// Defines `#[no_mangle] pub unsafe extern "C"` entry points. `= gl |c| body` runs `body`
/// on the current context's `tessera_engine::Context`; `= os |o| body` on the whole
/// OSMesa context (for the calls that touch the caller's buffer or the C-side state).
macro_rules! entries {
    ($( fn $name:ident($($p:ident: $t:ty),* $(,)?) $(-> $r:ty)? = $kind:ident |$c:ident| $body:expr; )*) => {$(
        #[doc = concat!("`", stringify!($name), "`.")]
        #[no_mangle]
        pub unsafe extern "C" fn $name($($p: $t),*) $(-> $r)? {
            entries!(@$kind $name, $c, $body)
        }
    )*};
    (@os $name:ident, $c:ident, $body:expr) => {
        $crate::current::with_os(stringify!($name), |$c| $body)
    };
    (@gl $name:ident, $c:ident, $body:expr) => {
        $crate::current::with(stringify!($name), |$c| $body)
    };
}

mod arb_program;
mod core;
mod draw;
mod eval;
mod fbo;
mod lists;
mod objects;
mod pixel;
mod query;
mod state;
mod texture;
mod vertex;

pub use arb_program::*;
pub use core::*;
pub use draw::*;
pub use eval::*;
pub use fbo::*;
pub use lists::*;
pub use objects::*;
pub use pixel::*;
pub use query::*;
pub use state::*;
pub use texture::*;
pub use vertex::*;

/// `N` values at `p`, or `None` for NULL.
///
/// # Safety
/// `p` is NULL or addresses `N` values.
pub(crate) unsafe fn arr<T: Copy, const N: usize>(p: *const T) -> Option<[T; N]> {
    // SAFETY: per the contract.
    (!p.is_null()).then(|| unsafe { p.cast::<[T; N]>().read_unaligned() })
}

/// `n` values at `p` (empty for NULL or `n <= 0`).
///
/// # Safety
/// `p` is NULL or addresses `n` values that outlive the use.
pub(crate) unsafe fn slice<'a, T>(p: *const T, n: impl TryInto<usize>) -> &'a [T] {
    let n = n.try_into().unwrap_or(0);
    if p.is_null() || n == 0 {
        return &[];
    }
    // SAFETY: per the contract.
    unsafe { std::slice::from_raw_parts(p, n) }
}

/// Writes `values` to `p` (nothing for NULL).
///
/// # Safety
/// `p` is NULL or has room for `values.len()` values.
pub(crate) unsafe fn out<T: Copy>(p: *mut T, values: &[T]) {
    if !p.is_null() {
        // SAFETY: per the contract.
        unsafe { std::ptr::copy_nonoverlapping(values.as_ptr(), p, values.len()) };
    }
}

/// Writes `v` to `p` (nothing for NULL).
///
/// # Safety
/// `p` is NULL or writable.
pub(crate) unsafe fn out1<T>(p: *mut T, v: T) {
    if !p.is_null() {
        // SAFETY: per the contract.
        unsafe { p.write(v) };
    }
}

/// A NUL-terminated string, or `None` for NULL or invalid UTF-8 (GLSL sources and names are
/// ASCII; anything else is lossily decoded).
///
/// # Safety
/// `p` is NULL or NUL-terminated.
pub(crate) unsafe fn cstr(p: *const c_char) -> Option<String> {
    // SAFETY: per the contract.
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}

/// Copies `s` into a C buffer of `size` bytes with a terminating NUL, as
/// `glGetShaderInfoLog` and friends do, writing the length without the NUL to `length`.
///
/// # Safety
/// `buf` is NULL or has room for `size` bytes; `length` is NULL or writable.
pub(crate) unsafe fn out_str(s: &str, size: i32, length: *mut i32, buf: *mut c_char) {
    let n = if buf.is_null() || size <= 0 {
        0
    } else {
        let n = s.len().min(size as usize - 1);
        // SAFETY: per the contract.
        unsafe {
            std::ptr::copy_nonoverlapping(s.as_ptr().cast(), buf, n);
            *buf.add(n) = 0;
        }
        n
    };
    // SAFETY: per the contract.
    unsafe { out1(length, n as i32) };
}

/// The first value of `glGetIntegerv(pname)` (0 if there is none).
pub(crate) fn integer(c: &mut Context, pname: u32) -> i32 {
    c.get_integerv(pname).first().copied().unwrap_or(0)
}

/// Runs `f` on the engine and says whether it raised no error, keeping GL's one error flag:
/// an error pending before the call stays the one `glGetError` returns. For bindings that
/// keep C-side state only when the engine accepted the call.
pub(crate) fn accepted(c: &mut Context, f: impl FnOnce(&mut Context)) -> bool {
    let pending = c.get_error();
    f(c);
    let failed = c.get_error();
    if let Some(e) = pending.or(failed) {
        c.record_error(e);
    }
    failed.is_none()
}
