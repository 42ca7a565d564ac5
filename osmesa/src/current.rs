//! The current context of each thread, and the wrapper every `gl*` entry point runs in.
//!
//! A context is current on at most one thread ([`crate::osmesa::OsContext::owner`]), so the
//! thread that has it current has it to itself: an entry point takes the thread's pointer and
//! uses the context without a lock. A call with no current context does nothing and returns
//! zero, as Mesa's no-op dispatch does. A panic inside the engine is caught here, so none
//! crosses into C: it prints one line on stderr and records `GL_OUT_OF_MEMORY` when it came
//! from an allocation that could not be made, `GL_INVALID_OPERATION` otherwise.

use std::cell::Cell;
use std::panic::{self, AssertUnwindSafe};
use std::ptr;

use tessera_engine::{Context, GlError};

use crate::osmesa::OsContext;

thread_local! {
    static CURRENT: Cell<*mut OsContext> = const { Cell::new(ptr::null_mut()) };
}

/// The calling thread's current context (null for none).
pub(crate) fn current() -> *mut OsContext {
    CURRENT.with(Cell::get)
}

/// Makes `ctx` (or nothing, for null) the calling thread's current context.
pub(crate) fn set_current(ctx: *mut OsContext) {
    CURRENT.with(|c| c.set(ctx));
}

/// Runs `f` on the current OSMesa context; `R::default()` without one or after a panic.
pub(crate) fn with_os<R: Default>(name: &str, f: impl FnOnce(&mut OsContext) -> R) -> R {
    let ctx = current();
    if ctx.is_null() {
        return R::default();
    }
    // SAFETY: a current context is owned by this thread until it is released on this
    // thread (`OSMesaMakeCurrent` refuses a context current elsewhere, and
    // `OSMesaDestroyContext` one current on another thread), and no entry point reenters
    // another while it holds the reference.
    let os = unsafe { &mut *ctx };
    match panic::catch_unwind(AssertUnwindSafe(|| f(os))) {
        Ok(r) => r,
        Err(payload) => {
            let msg = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            eprintln!("libOSMesa (Tessera): internal error in {name}: {msg}");
            let e = if msg.contains("capacity overflow") || msg.contains("alloc") {
                GlError::OutOfMemory
            } else {
                GlError::InvalidOperation
            };
            // SAFETY: as above; the closure that held the reference has unwound.
            unsafe { (*ctx).gl.record_error(e) };
            R::default()
        }
    }
}

/// Runs `f` on the current context's engine state ([`with_os`]).
pub(crate) fn with<R: Default>(name: &str, f: impl FnOnce(&mut Context) -> R) -> R {
    with_os(name, |os| f(&mut os.gl))
}
