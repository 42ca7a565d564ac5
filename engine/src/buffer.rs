//! Buffer objects (`ARB_vertex_buffer_object`, core in GL 1.5) for vertex and index data.
//!
//! Sharing: the named objects live in the context's share group ([`crate::share`]); each
//! context keeps the objects it has bound (and that its arrays may source) in its own map,
//! which draws read without a lock. An edit of a bound buffer takes the group's reference
//! out for the duration so that an object no other context holds is edited in place, and
//! puts the result back; another context holding the object sees the edit when it binds the
//! name again, as for textures ([`crate::texture`]).

use std::collections::HashMap;
use std::sync::Arc;

use crate::context::Context;
use crate::error::GlError;
use crate::gl::{self, GLenum, GLint, GLintptr, GLsizei, GLsizeiptr, GLuint};

/// A buffer object's data store.
#[derive(Clone, Debug)]
pub(crate) struct BufferObject {
    pub data: Vec<u8>,
    pub usage: GLenum,
    /// The object's identity across its copy-on-write copies ([`crate::share`]).
    id: u64,
}

impl BufferObject {
    /// A new object: no data, `GL_STATIC_DRAW`.
    fn new() -> Self {
        Self {
            data: Vec::new(),
            usage: gl::STATIC_DRAW,
            id: crate::share::new_object_id(),
        }
    }
}

/// The buffer objects this context has bound, and the two binding points of GL 2.1.
#[derive(Debug, Default)]
pub(crate) struct Buffers {
    pub objects: HashMap<GLuint, Arc<BufferObject>>,
    /// `GL_ARRAY_BUFFER_BINDING`.
    pub array: GLuint,
    /// `GL_ELEMENT_ARRAY_BUFFER_BINDING`.
    pub element: GLuint,
}

impl Buffers {
    /// The data of buffer `name`, if it exists.
    pub fn data(&self, name: GLuint) -> Option<&[u8]> {
        self.objects.get(&name).map(|b| b.data.as_slice())
    }

    fn binding(&self, target: GLenum) -> Result<GLuint, GlError> {
        match target {
            gl::ARRAY_BUFFER => Ok(self.array),
            gl::ELEMENT_ARRAY_BUFFER => Ok(self.element),
            _ => Err(GlError::InvalidEnum),
        }
    }

    /// The object bound to `target`: `GL_INVALID_ENUM` for a bad target,
    /// `GL_INVALID_OPERATION` when 0 is bound.
    fn bound(&self, target: GLenum) -> Result<&BufferObject, GlError> {
        let name = self.binding(target)?;
        self.objects
            .get(&name)
            .filter(|_| name != 0)
            .map(|b| &**b)
            .ok_or(GlError::InvalidOperation)
    }
}

fn valid_usage(usage: GLenum) -> bool {
    matches!(
        usage,
        gl::STREAM_DRAW
            | gl::STREAM_READ
            | gl::STREAM_COPY
            | gl::STATIC_DRAW
            | gl::STATIC_READ
            | gl::STATIC_COPY
            | gl::DYNAMIC_DRAW
            | gl::DYNAMIC_READ
            | gl::DYNAMIC_COPY
    )
}

impl Context {
    /// `glGenBuffers`.
    pub fn gen_buffers(&mut self, n: GLsizei) -> Vec<GLuint> {
        if n < 0 {
            self.record(GlError::InvalidValue);
            return Vec::new();
        }
        if !self.check_outside_begin_end() {
            return Vec::new();
        }
        let mut b = self.share.buffers();
        let mut names = Vec::with_capacity(n as usize);
        for _ in 0..n {
            while b.next_name == 0 || b.objects.contains_key(&b.next_name) {
                b.next_name = b.next_name.wrapping_add(1);
            }
            let name = b.next_name;
            b.objects.insert(name, Arc::new(BufferObject::new()));
            names.push(name);
            b.next_name = b.next_name.wrapping_add(1);
        }
        names
    }

    /// `glBindBuffer` (`GL_ARRAY_BUFFER`, `GL_ELEMENT_ARRAY_BUFFER`); an unused name creates
    /// the object.
    pub fn bind_buffer(&mut self, target: GLenum, name: GLuint) {
        if !self.check_outside_begin_end() {
            return;
        }
        let b = &mut self.buffers;
        let slot = match target {
            gl::ARRAY_BUFFER => &mut b.array,
            gl::ELEMENT_ARRAY_BUFFER => &mut b.element,
            _ => return self.record(GlError::InvalidEnum),
        };
        *slot = name;
        if name != 0 {
            // The group's current object: edits other contexts made become visible here.
            let obj = self
                .share
                .buffers()
                .objects
                .entry(name)
                .or_insert_with(|| Arc::new(BufferObject::new()))
                .clone();
            b.objects.insert(name, obj);
        }
    }

    /// Edits the buffer bound to `target` (see the module documentation): the group's
    /// latest version of it while the name still names it, so that edits made through
    /// several contexts add up, else this context's own.
    fn edit_bound(
        &mut self,
        target: GLenum,
        edit: impl FnOnce(&mut BufferObject) -> Result<(), GlError>,
    ) -> Result<(), GlError> {
        let name = self.buffers.binding(target)?;
        let own = match name {
            0 => None,
            n => self.buffers.objects.remove(&n),
        }
        .ok_or(GlError::InvalidOperation)?;
        let mut group = self.share.buffers();
        let latest = match group.objects.get(&name) {
            Some(o) if o.id == own.id => group.objects.remove(&name),
            _ => None,
        };
        let publish = latest.is_some();
        let mut obj = match latest {
            Some(l) => {
                drop(own);
                l
            }
            None => own,
        };
        let r = edit(Arc::make_mut(&mut obj));
        if publish {
            group.objects.insert(name, obj.clone());
        }
        self.buffers.objects.insert(name, obj);
        r
    }

    /// `glDeleteBuffers`: bound buffers are unbound, and vertex arrays that sourced them
    /// lose their pointer (drawing with such an array enabled is then an error).
    pub fn delete_buffers(&mut self, names: &[GLuint]) {
        if !self.check_outside_begin_end() {
            return;
        }
        for &name in names {
            if name == 0 || self.share.buffers().objects.remove(&name).is_none() {
                continue;
            }
            // Other contexts keep the object while they have it bound.
            self.buffers.objects.remove(&name);
            if self.buffers.array == name {
                self.buffers.array = 0;
            }
            if self.buffers.element == name {
                self.buffers.element = 0;
            }
            self.arrays.forget_buffer(name);
        }
    }

    /// `glIsBuffer`.
    pub fn is_buffer(&self, name: GLuint) -> bool {
        name != 0 && self.share.buffers().objects.contains_key(&name)
    }

    /// `glBufferData`: `size` bytes, initialised from `data` if given (which must hold at
    /// least `size` bytes), otherwise zeroed.
    pub fn buffer_data(
        &mut self,
        target: GLenum,
        size: GLsizeiptr,
        data: Option<&[u8]>,
        usage: GLenum,
    ) {
        if !self.check_outside_begin_end() {
            return;
        }
        if let Err(e) = self.buffers.binding(target) {
            return self.record(e);
        }
        if size < 0 {
            return self.record(GlError::InvalidValue);
        }
        if !valid_usage(usage) {
            return self.record(GlError::InvalidEnum);
        }
        let size = size as usize;
        if data.is_some_and(|d| d.len() < size) {
            return self.record(GlError::InvalidValue);
        }
        let mut store = Vec::new();
        if store.try_reserve_exact(size).is_err() {
            return self.record(GlError::OutOfMemory);
        }
        match data {
            Some(d) => store.extend_from_slice(&d[..size]),
            None => store.resize(size, 0),
        }
        let r = self.edit_bound(target, |b| {
            b.data = store;
            b.usage = usage;
            Ok(())
        });
        if let Err(e) = r {
            self.record(e);
        }
    }

    /// `glBufferSubData`.
    pub fn buffer_sub_data(&mut self, target: GLenum, offset: GLintptr, data: &[u8]) {
        if !self.check_outside_begin_end() {
            return;
        }
        let r = self.edit_bound(target, |b| {
            let range = usize::try_from(offset)
                .ok()
                .and_then(|o| Some(o..o.checked_add(data.len())?))
                .filter(|r| r.end <= b.data.len())
                .ok_or(GlError::InvalidValue)?;
            b.data[range].copy_from_slice(data);
            Ok(())
        });
        if let Err(e) = r {
            self.record(e);
        }
    }

    /// `glGetBufferSubData`: fills `out` from `offset`.
    pub fn get_buffer_sub_data(&mut self, target: GLenum, offset: GLintptr, out: &mut [u8]) {
        let b = match self.buffers.bound(target) {
            Ok(b) => b,
            Err(e) => return self.record(e),
        };
        match usize::try_from(offset)
            .ok()
            .and_then(|o| b.data.get(o..o.checked_add(out.len())?))
        {
            Some(src) => out.copy_from_slice(src),
            None => self.record(GlError::InvalidValue),
        }
    }

    /// `glGetBufferParameteriv` (`GL_BUFFER_SIZE`, `GL_BUFFER_USAGE`).
    pub fn get_buffer_parameter_iv(&mut self, target: GLenum, pname: GLenum) -> Option<GLint> {
        let r = self.buffers.bound(target).and_then(|b| match pname {
            gl::BUFFER_SIZE => Ok(GLint::try_from(b.data.len()).unwrap_or(GLint::MAX)),
            gl::BUFFER_USAGE => Ok(b.usage as GLint),
            _ => Err(GlError::InvalidEnum),
        });
        r.map_err(|e| self.record(e)).ok()
    }
}
