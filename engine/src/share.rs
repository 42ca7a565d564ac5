//! Share groups: the GL objects several contexts see under one set of names.
//!
//! `OSMesaCreateContext(format, sharelist)` (like `glXCreateContext`) makes a context that
//! shares objects with another. What a group shares lives behind a [`ShareGroup`], a
//! cloneable handle every member holds; everything else (bindings, the current program, all
//! other state) stays in each [`Context`]. Contexts of one group run on different threads at
//! once, so the shared part is behind a mutex, locked once per call that touches it and
//! never across a call back into the context (executing a display list clones the list out
//! of the store first, so a list that deletes or calls lists cannot deadlock).
//!
//! A context made without [`ContextOptions::share`](crate::ContextOptions::share) has a
//! group of its own; the lock is then never contended.
//!
//! Shared here: display lists ([`crate::lists`]), texture objects ([`crate::texture`]) and
//! buffer objects ([`crate::buffer`]). Shader and program objects are still kept per
//! context.

use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};

use crate::buffer::BufferObject;
use crate::context::Context;
use crate::gl::GLuint;
use crate::lists::ListStore;
use crate::texture::object::TextureObject;

/// A handle on the objects a group of contexts shares. Clone it into
/// [`ContextOptions::share`](crate::ContextOptions::share) to make a context of the group.
#[derive(Clone, Default)]
pub struct ShareGroup(Arc<Shared>);

/// The namespaces of a group.
#[derive(Default)]
pub(crate) struct Shared {
    lists: Mutex<ListStore>,
    textures: Mutex<TextureNames>,
    buffers: Mutex<BufferNames>,
}

/// The named buffer objects of a group ([`crate::buffer`]).
#[derive(Default)]
pub(crate) struct BufferNames {
    pub objects: HashMap<GLuint, Arc<BufferObject>>,
    /// Names `glGenBuffers` returned that no bind has made objects yet (`glIsBuffer` is
    /// false for them, as GL 2.1 section 2.9 says).
    pub reserved: std::collections::HashSet<GLuint>,
    /// Where `glGenBuffers` looks for an unused name next (0 is skipped).
    pub next_name: GLuint,
}

/// The named texture objects of a group; bindings hold the objects themselves
/// ([`crate::texture`]).
#[derive(Default)]
pub(crate) struct TextureNames {
    pub objects: HashMap<GLuint, Arc<TextureObject>>,
    /// Where `glGenTextures` looks for an unused name next (0 is skipped).
    pub next_name: GLuint,
}

/// A new object identity. Objects are edited copy-on-write, and every copy keeps the
/// identity of the object it copies, so that an edit can tell whether the object a name
/// names in the group is still the one a context has bound.
pub(crate) fn new_object_id() -> u64 {
    static NEXT: AtomicU64 = AtomicU64::new(1);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

impl std::fmt::Debug for ShareGroup {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ShareGroup")
            .field("contexts", &Arc::strong_count(&self.0))
            .finish()
    }
}

impl ShareGroup {
    /// A group of its own, for a context that shares nothing.
    pub fn new() -> Self {
        Self::default()
    }

    /// Whether `self` and `other` are handles on the same group.
    pub fn same_group(&self, other: &ShareGroup) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }

    /// The display lists, locked. A panic while another thread held the lock leaves the
    /// store as that call left it (each store operation is one insertion or removal), so a
    /// poisoned lock is taken over rather than propagated.
    pub(crate) fn lists(&self) -> MutexGuard<'_, ListStore> {
        self.0.lists.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// The buffer objects, locked (a poisoned lock as for [`ShareGroup::lists`]).
    pub(crate) fn buffers(&self) -> MutexGuard<'_, BufferNames> {
        self.0.buffers.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// The texture objects, locked (a poisoned lock as for [`ShareGroup::lists`]).
    pub(crate) fn textures(&self) -> MutexGuard<'_, TextureNames> {
        self.0.textures.lock().unwrap_or_else(|p| p.into_inner())
    }
}

impl Context {
    /// The share group of this context: pass a clone in
    /// [`ContextOptions::share`](crate::ContextOptions::share) to make a context that shares
    /// this one's display lists.
    pub fn share_group(&self) -> ShareGroup {
        self.share.clone()
    }
}
