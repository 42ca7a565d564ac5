//! The process environment Mesa reads when a driver starts.
//!
//! llvmpipe and lavapipe read `LP_NUM_THREADS` when their screen is created (at `eglInitialize`
//! or `vkEnumeratePhysicalDevices`), so the variable must be set before, and every Mesa renderer
//! alive in the process shares one value. An [`EnvLease`] records that value; a renderer holds
//! one for its lifetime, and a request for another thread count while any lease is alive fails.

use std::sync::Mutex;

/// `(thread count, live leases)` of the Mesa environment of this process.
static STATE: Mutex<Option<(usize, usize)>> = Mutex::new(None);

/// Proof that the Mesa environment holds a given thread count; released on drop.
#[derive(Debug)]
pub(crate) struct EnvLease {
    threads: usize,
}

impl EnvLease {
    /// Sets up the environment for `threads` llvmpipe rasterizer threads, or returns the thread
    /// count already in force when it differs.
    ///
    /// Besides `LP_NUM_THREADS` this sets `MESA_SHADER_CACHE_DISABLE=true` (so that llvmpipe
    /// compiles at first draw every time, which the build-to-first-pixel figure measures, and no
    /// cache is written under `$HOME`), and `LIBGL_ALWAYS_SOFTWARE=true` with
    /// `GALLIUM_DRIVER=llvmpipe` (so that EGL picks llvmpipe on a machine with a GPU).
    ///
    /// Changing the environment while other threads read it is racy in C; the variables are set
    /// only when no Mesa renderer is alive, which callers should do before starting threads.
    pub(crate) fn acquire(threads: usize) -> Result<EnvLease, usize> {
        let mut state = STATE
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        match *state {
            Some((active, _)) if active != threads => return Err(active),
            Some((active, users)) => *state = Some((active, users + 1)),
            None => {
                std::env::set_var("LP_NUM_THREADS", threads.to_string());
                std::env::set_var("MESA_SHADER_CACHE_DISABLE", "true");
                std::env::set_var("LIBGL_ALWAYS_SOFTWARE", "true");
                std::env::set_var("GALLIUM_DRIVER", "llvmpipe");
                *state = Some((threads, 1));
            }
        }
        Ok(EnvLease { threads })
    }

    /// The thread count this lease holds.
    pub(crate) fn threads(&self) -> usize {
        self.threads
    }
}

impl Drop for EnvLease {
    fn drop(&mut self) {
        let mut state = STATE
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        *state = match *state {
            Some((threads, users)) if users > 1 => Some((threads, users - 1)),
            _ => None,
        };
    }
}

/// Serializes the tests that start Mesa drivers: they share this process's thread count, and
/// some count the `llvmpipe-N` threads, which llvmpipe and lavapipe both name that way.
#[cfg(test)]
pub(crate) fn test_lock() -> std::sync::MutexGuard<'static, ()> {
    static LOCK: Mutex<()> = Mutex::new(());
    LOCK.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}
