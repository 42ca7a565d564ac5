//! The compiled-program cache. The key is the program's full canonical text (both modules,
//! the uniform layout and the output interface, in `Debug` form) plus the JIT options (flags,
//! precision tier) and the crate version; a 64-bit hash buckets it and the full key is compared,
//! so a hash collision can never hand out the wrong program. Concurrent requests for one key
//! compile once: the others wait on the entry's `OnceLock`.

use std::collections::hash_map::DefaultHasher;
use std::collections::{HashMap, VecDeque};
use std::hash::{Hash, Hasher};
use std::sync::{Arc, Mutex, OnceLock};

use glsl::Program;

use crate::{CompiledProgram, JitError, JitOptions};

type Cell = Arc<OnceLock<Result<Arc<CompiledProgram>, JitError>>>;

/// Hit and miss counts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CacheStats {
    /// Requests answered by an existing (or in-flight) compilation.
    pub hits: u64,
    /// Requests that compiled.
    pub misses: u64,
    /// Programs held.
    pub entries: usize,
}

#[derive(Default)]
struct Inner {
    map: HashMap<u64, Vec<(Arc<str>, Cell)>>,
    order: VecDeque<(u64, Arc<str>)>,
    stats: CacheStats,
}

pub(crate) struct Cache {
    capacity: usize,
    inner: Mutex<Inner>,
}

/// The canonical key text of compiling `p` with `opts`.
pub(crate) fn key(p: &Program, opts: &JitOptions) -> String {
    format!(
        "tessera-jit {}\n{:?}\n{:?}\n{:?}\n{:?}\n{} {:?} {} {}",
        env!("CARGO_PKG_VERSION"),
        (
            opts.opt_level,
            opts.regalloc,
            opts.precision,
            opts.verify,
            opts.keep_clif,
            opts.cpu
        ),
        p.vertex,
        p.fragment,
        p.uniforms,
        p.block_words,
        p.frag_depth_slot,
        p.color_outputs,
        p.broadcast_color,
    )
}

impl Cache {
    pub fn new(capacity: usize) -> Self {
        Cache {
            capacity,
            inner: Mutex::new(Inner::default()),
        }
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Inner> {
        // A panic while holding the lock cannot leave the map inconsistent (every update is
        // a single insert or remove), so a poisoned lock is still usable.
        self.inner.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// The cached result for `key`, compiling it with `f` on a miss.
    pub fn get_or_compile(
        &self,
        key: String,
        f: impl FnOnce() -> Result<Arc<CompiledProgram>, JitError>,
    ) -> Result<Arc<CompiledProgram>, JitError> {
        if self.capacity == 0 {
            self.lock().stats.misses += 1;
            return f();
        }
        let mut h = DefaultHasher::new();
        key.hash(&mut h);
        let hash = h.finish();
        let cell = {
            let mut inner = self.lock();
            let found = inner.map.get(&hash).and_then(|bucket| {
                bucket
                    .iter()
                    .find(|(k, _)| **k == *key)
                    .map(|(_, c)| Arc::clone(c))
            });
            match found {
                Some(c) => {
                    inner.stats.hits += 1;
                    c
                }
                None => {
                    inner.stats.misses += 1;
                    let k: Arc<str> = key.into();
                    let c: Cell = Arc::new(OnceLock::new());
                    inner
                        .map
                        .entry(hash)
                        .or_default()
                        .push((Arc::clone(&k), Arc::clone(&c)));
                    inner.order.push_back((hash, k));
                    while inner.order.len() > self.capacity {
                        if let Some((oh, ok)) = inner.order.pop_front() {
                            if let Some(bucket) = inner.map.get_mut(&oh) {
                                bucket.retain(|(k, _)| *k != ok);
                                if bucket.is_empty() {
                                    inner.map.remove(&oh);
                                }
                            }
                        }
                    }
                    c
                }
            }
        };
        cell.get_or_init(f).clone()
    }

    pub fn stats(&self) -> CacheStats {
        let inner = self.lock();
        CacheStats {
            entries: inner.order.len(),
            ..inner.stats
        }
    }

    pub fn clear(&self) {
        let mut inner = self.lock();
        inner.map.clear();
        inner.order.clear();
    }
}
