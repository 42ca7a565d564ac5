//! Buffer objects (`ARB_vertex_buffer_object`, core in GL 1.5) for vertex and index data,
//! and pixel buffer objects (`ARB_pixel_buffer_object`, core in GL 2.1) for pixel data.
//!
//! Sharing: the named objects live in the context's share group ([`crate::share`]); each
//! context keeps the objects it has bound (and that its arrays may source) in its own map,
//! which draws read without a lock. An edit of a bound buffer takes the group's reference
//! out for the duration so that an object no other context holds is edited in place, and
//! puts the result back; another context holding the object sees the edit when it binds the
//! name again, as for textures ([`crate::texture`]).
//!
//! Mapping: `glMapBuffer` hands out the address of the data store of this context's copy of
//! the object, made unique first, and flags the group's version as mapped too. Until
//! `glUnmapBuffer` publishes the copy back to the group, the copy stays in place: rebinding
//! the name keeps it, and the calls that would replace it (`glBufferSubData`,
//! `glGetBufferSubData`, drawing from it) are `GL_INVALID_OPERATION` as GL 2.1 section 2.9.1
//! says; `glBufferData` and `glDeleteBuffers` unmap (the address is then invalid, as in GL).
//! While a buffer is mapped `Buffers::data` does not see it, which is how draws that
//! source it fail.
//!
//! Pixel buffers: with a nonzero `GL_PIXEL_UNPACK_BUFFER` the commands that unpack an image
//! read it from that buffer at an offset, with a nonzero `GL_PIXEL_PACK_BUFFER` the
//! commands that pack one write it there ([`crate::pixel::pbo`]). Both go through
//! `Context::unpack_buffer` and `Context::pack_into_buffer`, which hold the checks of
//! the ARB text (section 3.6.4 and 4.3.2 as amended): `GL_INVALID_OPERATION` when the buffer
//! is mapped, when the offset is not a multiple of the size of the type's datum, or when
//! the bytes the command addresses pass the end of the store. Packing writes into a copy of
//! the addressed bytes which then replaces them through the same edit as
//! `glBufferSubData`, so that a buffer shared with another context is edited as that call
//! edits it.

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
    /// `GL_BUFFER_MAPPED`.
    pub mapped: bool,
    /// `GL_BUFFER_ACCESS`: `GL_READ_WRITE` initially and after `glBufferData`, else the
    /// access of the last `glMapBuffer` (unmapping keeps it).
    pub access: GLenum,
    /// The object's identity across its copy-on-write copies ([`crate::share`]).
    id: u64,
    /// A stamp that changes with every edit of the data (a fresh [`crate::share::new_object_id`]),
    /// so that what was derived from the data can tell it is stale.
    generation: u64,
    /// The culling BVHs of meshes in this buffer ([`crate::cull`]), emptied by every edit.
    pub cull: crate::cull::CacheSlot,
}

impl BufferObject {
    /// A new object: no data, `GL_STATIC_DRAW`.
    fn new() -> Self {
        Self {
            data: Vec::new(),
            usage: gl::STATIC_DRAW,
            mapped: false,
            access: gl::READ_WRITE,
            id: crate::share::new_object_id(),
            generation: crate::share::new_object_id(),
            cull: Default::default(),
        }
    }

    /// The object's identity and the generation of its data.
    pub fn stamp(&self) -> (u64, u64) {
        (self.id, self.generation)
    }

    /// Records that the data changed (or may have: a mapping hands out its address).
    fn touched(&mut self) {
        self.generation = crate::share::new_object_id();
        self.cull.clear();
    }
}

/// The buffer objects this context has bound, and the four binding points of GL 2.1.
#[derive(Debug, Default)]
pub(crate) struct Buffers {
    pub objects: HashMap<GLuint, Arc<BufferObject>>,
    /// `GL_ARRAY_BUFFER_BINDING`.
    pub array: GLuint,
    /// `GL_ELEMENT_ARRAY_BUFFER_BINDING`.
    pub element: GLuint,
    /// `GL_PIXEL_PACK_BUFFER_BINDING`.
    pub pack: GLuint,
    /// `GL_PIXEL_UNPACK_BUFFER_BINDING`.
    pub unpack: GLuint,
    /// The buffers this context has mapped: their copies here are the mappings' stores.
    mapped_here: Vec<GLuint>,
}

impl Buffers {
    /// The data of buffer `name`, if it exists and is not mapped (GL forbids sourcing a
    /// mapped buffer).
    pub fn data(&self, name: GLuint) -> Option<&[u8]> {
        self.objects
            .get(&name)
            .filter(|b| !b.mapped)
            .map(|b| b.data.as_slice())
    }

    /// Whether the object bound to `target` is mapped (false on any error).
    fn bound_mapped(&self, target: GLenum) -> bool {
        self.bound(target).is_ok_and(|b| b.mapped)
    }

    fn binding(&self, target: GLenum) -> Result<GLuint, GlError> {
        match target {
            gl::ARRAY_BUFFER => Ok(self.array),
            gl::ELEMENT_ARRAY_BUFFER => Ok(self.element),
            gl::PIXEL_PACK_BUFFER => Ok(self.pack),
            gl::PIXEL_UNPACK_BUFFER => Ok(self.unpack),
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
            while b.next_name == 0
                || b.objects.contains_key(&b.next_name)
                || b.reserved.contains(&b.next_name)
            {
                b.next_name = b.next_name.wrapping_add(1);
            }
            let name = b.next_name;
            b.reserved.insert(name);
            names.push(name);
            b.next_name = b.next_name.wrapping_add(1);
        }
        names
    }

    /// `glBindBuffer` (`GL_ARRAY_BUFFER`, `GL_ELEMENT_ARRAY_BUFFER`, `GL_PIXEL_PACK_BUFFER`,
    /// `GL_PIXEL_UNPACK_BUFFER`); an unused name creates the object.
    pub fn bind_buffer(&mut self, target: GLenum, name: GLuint) {
        if !self.check_outside_begin_end() {
            return;
        }
        let b = &mut self.buffers;
        let slot = match target {
            gl::ARRAY_BUFFER => &mut b.array,
            gl::ELEMENT_ARRAY_BUFFER => &mut b.element,
            gl::PIXEL_PACK_BUFFER => &mut b.pack,
            gl::PIXEL_UNPACK_BUFFER => &mut b.unpack,
            _ => return self.record(GlError::InvalidEnum),
        };
        *slot = name;
        // This context's mapped copy stays until it is unmapped (its address is in use).
        if name != 0 && !b.mapped_here.contains(&name) {
            // The group's current object: edits other contexts made become visible here.
            let mut names = self.share.buffers();
            names.reserved.remove(&name);
            let obj = names
                .objects
                .entry(name)
                .or_insert_with(|| Arc::new(BufferObject::new()))
                .clone();
            drop(names);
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
        let editing = Arc::make_mut(&mut obj);
        let r = edit(editing);
        editing.touched();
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
            let removed = {
                let mut group = self.share.buffers();
                let reserved = group.reserved.remove(&name);
                group.objects.remove(&name).is_some() || reserved
            };
            if name == 0 || !removed {
                continue;
            }
            // Other contexts keep the object while they have it bound.
            self.buffers.objects.remove(&name);
            self.buffers.mapped_here.retain(|&n| n != name);
            if self.buffers.array == name {
                self.buffers.array = 0;
            }
            if self.buffers.element == name {
                self.buffers.element = 0;
            }
            if self.buffers.pack == name {
                self.buffers.pack = 0;
            }
            if self.buffers.unpack == name {
                self.buffers.unpack = 0;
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
            b.mapped = false;
            b.access = gl::READ_WRITE;
            Ok(())
        });
        match r {
            Ok(()) => {
                let name = self.buffers.binding(target).unwrap_or(0);
                self.buffers.mapped_here.retain(|&n| n != name);
            }
            Err(e) => self.record(e),
        }
    }

    /// `glBufferSubData`.
    pub fn buffer_sub_data(&mut self, target: GLenum, offset: GLintptr, data: &[u8]) {
        if !self.check_outside_begin_end() {
            return;
        }
        if self.buffers.bound_mapped(target) {
            return self.record(GlError::InvalidOperation);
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

    /// `glGetBufferSubData`: fills `out` from `offset` (`GL_INVALID_OPERATION` while mapped).
    pub fn get_buffer_sub_data(&mut self, target: GLenum, offset: GLintptr, out: &mut [u8]) {
        let b = match self.buffers.bound(target) {
            Ok(b) if b.mapped => return self.record(GlError::InvalidOperation),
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

    /// `glGetBufferParameteriv` (`GL_BUFFER_SIZE`, `GL_BUFFER_USAGE`, `GL_BUFFER_ACCESS`,
    /// `GL_BUFFER_MAPPED`).
    pub fn get_buffer_parameter_iv(&mut self, target: GLenum, pname: GLenum) -> Option<GLint> {
        let r = self.buffers.bound(target).and_then(|b| match pname {
            gl::BUFFER_SIZE => Ok(GLint::try_from(b.data.len()).unwrap_or(GLint::MAX)),
            gl::BUFFER_USAGE => Ok(b.usage as GLint),
            gl::BUFFER_ACCESS => Ok(b.access as GLint),
            gl::BUFFER_MAPPED => Ok(GLint::from(b.mapped)),
            _ => Err(GlError::InvalidEnum),
        });
        r.map_err(|e| self.record(e)).ok()
    }
}

impl Context {
    /// This context's object bound to `target`, unique (copied from the share group's if
    /// shared), for the mapping calls; `GL_INVALID_ENUM` for a bad target,
    /// `GL_INVALID_OPERATION` when 0 is bound.
    fn bound_unique(&mut self, target: GLenum) -> Result<&mut BufferObject, GlError> {
        let name = self.buffers.binding(target)?;
        self.buffers
            .objects
            .get_mut(&name)
            .filter(|_| name != 0)
            .map(Arc::make_mut)
            .ok_or(GlError::InvalidOperation)
    }

    /// `glMapBuffer`: maps the data store of the buffer bound to `target` and returns its
    /// address, valid until `glUnmapBuffer`, `glBufferData` or `glDeleteBuffers` of that
    /// buffer (a binding hands it to C; Rust callers use [`Context::mapped_buffer_mut`]).
    /// `None` on error: `GL_INVALID_ENUM` for a bad target or access, `GL_INVALID_OPERATION`
    /// when 0 is bound or the buffer is already mapped. A zero-size store maps to a dangling,
    /// non-null address that must not be read.
    pub fn map_buffer(&mut self, target: GLenum, access: GLenum) -> Option<*mut u8> {
        if !self.check_outside_begin_end() {
            return None;
        }
        if let Err(e) = self.buffers.binding(target) {
            self.record(e);
            return None;
        }
        if !matches!(access, gl::READ_ONLY | gl::WRITE_ONLY | gl::READ_WRITE) {
            self.record(GlError::InvalidEnum);
            return None;
        }
        if self.buffers.bound_mapped(target) {
            self.record(GlError::InvalidOperation);
            return None;
        }
        // The group's latest version, flagged, becomes this context's; then this context's
        // copy is made unique, so that its store is the mapping's alone.
        let flagged = self.edit_bound(target, |b| {
            b.mapped = true;
            b.access = access;
            Ok(())
        });
        let r = flagged.and_then(|()| self.bound_unique(target).map(|b| b.data.as_mut_ptr()));
        if r.is_ok() {
            let name = self.buffers.binding(target).unwrap_or(0);
            self.buffers.mapped_here.push(name);
        }
        r.map_err(|e| self.record(e)).ok()
    }

    /// The data store of the mapped buffer bound to `target`, to read and write through
    /// while it is mapped; `None` (no error: this is not a GL call) when nothing mapped is
    /// bound there.
    pub fn mapped_buffer_mut(&mut self, target: GLenum) -> Option<&mut [u8]> {
        if !self.buffers.bound_mapped(target) {
            return None;
        }
        self.bound_unique(target)
            .ok()
            .map(|b| b.data.as_mut_slice())
    }

    /// `glUnmapBuffer`: true (the store is never corrupted here); false and
    /// `GL_INVALID_OPERATION` when the buffer is not mapped or 0 is bound,
    /// `GL_INVALID_ENUM` for a bad target. The written store becomes the group's version.
    pub fn unmap_buffer(&mut self, target: GLenum) -> bool {
        if !self.check_outside_begin_end() {
            return false;
        }
        let r = match self.buffers.bound(target) {
            Ok(b) if b.mapped => Ok(()),
            Ok(_) => Err(GlError::InvalidOperation),
            Err(e) => Err(e),
        };
        if let Err(e) = r {
            self.record(e);
            return false;
        }
        let Ok(name) = self.buffers.binding(target) else {
            return false;
        };
        self.buffers.mapped_here.retain(|&n| n != name);
        if let Some(own) = self.buffers.objects.get_mut(&name) {
            let own_mut = Arc::make_mut(own);
            own_mut.mapped = false;
            // Whatever was written through the mapping is in the data now.
            own_mut.touched();
            let own = own.clone();
            // Published where the group still holds this object under the name (another
            // context may have deleted it, or made a new one under the name meanwhile).
            let mut group = self.share.buffers();
            if group.objects.get(&name).is_some_and(|o| o.id == own.id) {
                group.objects.insert(name, own);
            }
        }
        true
    }

    /// `glGetBufferPointerv` (`GL_BUFFER_MAP_POINTER`): the mapping's address, or null
    /// when the buffer is not mapped; `None` on error (`GL_INVALID_ENUM` for a bad target or
    /// name, `GL_INVALID_OPERATION` when 0 is bound).
    pub fn get_buffer_pointer_v(&mut self, target: GLenum, pname: GLenum) -> Option<*mut u8> {
        if pname != gl::BUFFER_MAP_POINTER {
            self.record(GlError::InvalidEnum);
            return None;
        }
        let r = match self.buffers.bound(target) {
            Ok(b) if b.mapped => self.bound_unique(target).map(|b| b.data.as_mut_ptr()),
            Ok(_) => Ok(std::ptr::null_mut()),
            Err(e) => Err(e),
        };
        r.map_err(|e| self.record(e)).ok()
    }
}

/// The bytes of a pixel unpack buffer an unpacking command reads, held for the command (the
/// object is shared, not copied).
pub(crate) struct UnpackSource {
    object: Arc<BufferObject>,
    range: std::ops::Range<usize>,
}

impl UnpackSource {
    /// The addressed bytes: the image starts at the first.
    pub fn bytes(&self) -> &[u8] {
        &self.object.data[self.range.clone()]
    }
}

/// The size in bytes of one datum of pixel type `ty` (table 3.5), the alignment a pixel
/// buffer offset needs; 1 for `GL_BITMAP`, which has no such rule, and for a type GL rejects
/// (the command reports that itself).
pub(crate) fn datum_size(ty: GLenum) -> usize {
    use crate::pixel::codec::Type;
    match Type::parse(ty) {
        Ok(Type::Scalar { size, .. } | Type::Packed { size, .. }) => size,
        Ok(Type::DepthStencil24_8) => 4,
        Ok(Type::Bitmap) | Err(_) => 1,
    }
}

impl Context {
    /// Whether a nonzero buffer is bound to `GL_PIXEL_UNPACK_BUFFER` (`pack` false) or
    /// `GL_PIXEL_PACK_BUFFER`: a C binding then passes its pointer argument as an offset.
    pub fn pixel_buffer_bound(&self, pack: bool) -> bool {
        if pack {
            self.buffers.pack != 0
        } else {
            self.buffers.unpack != 0
        }
    }

    /// The object bound to a pixel target for a command that accesses `len` bytes at
    /// `offset` with datums of `align` bytes, and the addressed range; see the module
    /// documentation for the errors (also when 0 is bound).
    fn pixel_buffer_access(
        &self,
        name: GLuint,
        offset: usize,
        len: usize,
        align: usize,
    ) -> Result<(&Arc<BufferObject>, std::ops::Range<usize>), GlError> {
        let object = self
            .buffers
            .objects
            .get(&name)
            .filter(|_| name != 0)
            .ok_or(GlError::InvalidOperation)?;
        if object.mapped || !offset.is_multiple_of(align.max(1)) {
            return Err(GlError::InvalidOperation);
        }
        // An empty image addresses nothing, wherever the offset points.
        if len == 0 {
            return Ok((object, 0..0));
        }
        let range = offset
            .checked_add(len)
            .filter(|&end| end <= object.data.len())
            .map(|end| offset..end)
            .ok_or(GlError::InvalidOperation)?;
        Ok((object, range))
    }

    /// The `len` bytes at `offset` of the buffer bound to `GL_PIXEL_UNPACK_BUFFER`, for a
    /// command reading datums of `align` bytes.
    pub(crate) fn unpack_buffer(
        &self,
        offset: usize,
        len: usize,
        align: usize,
    ) -> Result<UnpackSource, GlError> {
        let (object, range) = self.pixel_buffer_access(self.buffers.unpack, offset, len, align)?;
        Ok(UnpackSource {
            object: object.clone(),
            range,
        })
    }

    /// Runs `fill` on the `len` bytes at `offset` of the buffer bound to
    /// `GL_PIXEL_PACK_BUFFER` (a copy of them, so that the bytes `fill` leaves alone keep
    /// their values) and stores them back if it succeeds, for a command writing datums of
    /// `align` bytes.
    pub(crate) fn pack_into_buffer(
        &mut self,
        offset: usize,
        len: usize,
        align: usize,
        fill: impl FnOnce(&mut Context, &mut [u8]) -> Result<(), GlError>,
    ) -> Result<(), GlError> {
        let (object, range) = self.pixel_buffer_access(self.buffers.pack, offset, len, align)?;
        let mut bytes = object.data[range.clone()].to_vec();
        fill(self, &mut bytes)?;
        if bytes.is_empty() {
            return Ok(());
        }
        self.edit_bound(gl::PIXEL_PACK_BUFFER, |b| {
            b.data
                .get_mut(range)
                .ok_or(GlError::InvalidOperation)?
                .copy_from_slice(&bytes);
            Ok(())
        })
    }
}
