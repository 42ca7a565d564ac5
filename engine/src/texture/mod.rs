//! Texture objects, texture units and image specification (OpenGL 2.1 section 3.8).
//!
//! Binding: each of the [`MAX_COMBINED_TEXTURE_IMAGE_UNITS`] units has one binding per
//! target ([`TexTarget`]); name 0 is a per-target default object. The first eight units also
//! carry fixed-function state ([`env::FixedUnit`]: enables, environment, coordinate
//! generation). Images are stored as f32 RGBA ([`format`] explains the representation);
//! borders (`border = 1`) are stripped at specification, as Mesa's gallium drivers do.
//!
//! Sharing: the named objects live in the context's share group ([`crate::share`]) as
//! `Arc`s, and each binding holds the object it bound, so a draw reads its textures without
//! a lock and an object deleted while bound lives on in the bindings. An edit takes the
//! group's reference out for the duration ([`BoundMut`]), so that an object no other
//! context has bound is edited in place, and puts the edited object back. Another context
//! that has the object bound sees the edit when it binds the object again (GL 2.1 leaves
//! the timing to the implementation; later versions require exactly that rebind). The
//! default objects (name 0) are each context's own.

pub mod env;
pub mod format;
pub mod object;
pub mod params;

use std::sync::{Arc, MutexGuard};

use crate::buffer::{datum_size, UnpackSource};
use crate::context::Context;
use crate::error::{GlError, GlResult};
use crate::gl::{self, GLenum, GLfloat, GLint, GLsizei, GLuint};
use crate::lists::{compiled, OwnedPixels};
use crate::share::{ShareGroup, TextureNames};
use env::FixedUnit;
use format::{check_upload, internal_format, is_depth_stencil, unpack, PixelLayout, Pixels};
use object::{image_target, TexImage, TexTarget, TextureObject, MAX_LEVELS};
use params::SamplerParams;
use tessera_glsl::uniform_state::limits::{MAX_COMBINED_TEXTURE_IMAGE_UNITS, MAX_TEXTURE_UNITS};

/// `GL_MAX_TEXTURE_SIZE` (1D and 2D). Texels are stored as f32 RGBA, so one largest image
/// takes 256 MiB; the limits bound what a single call can allocate.
pub const MAX_TEXTURE_SIZE: u32 = 4096;
/// `GL_MAX_3D_TEXTURE_SIZE` (a largest 3D image also takes 256 MiB).
pub const MAX_3D_TEXTURE_SIZE: u32 = 256;
/// `GL_MAX_CUBE_MAP_TEXTURE_SIZE`.
pub const MAX_CUBE_MAP_TEXTURE_SIZE: u32 = 4096;
/// `GL_MAX_RECTANGLE_TEXTURE_SIZE`.
pub const MAX_RECTANGLE_TEXTURE_SIZE: u32 = 4096;
/// `GL_MAX_TEXTURE_LOD_BIAS`.
pub const MAX_TEXTURE_LOD_BIAS: f32 = 16.0;

/// Pack and unpack pixel storage state (`glPixelStore`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PixelStore {
    /// `GL_UNPACK_*`.
    pub unpack: PixelLayout,
    /// `GL_UNPACK_SWAP_BYTES`.
    pub unpack_swap_bytes: bool,
    /// `GL_UNPACK_LSB_FIRST` (bitmaps: `glBitmap`, and `GL_BITMAP` images).
    pub unpack_lsb_first: bool,
    /// `GL_PACK_*`, for `glReadPixels`.
    pub pack: PixelLayout,
    /// `GL_PACK_SWAP_BYTES`.
    pub pack_swap_bytes: bool,
    /// `GL_PACK_LSB_FIRST`.
    pub pack_lsb_first: bool,
}

/// Texture objects and units.
#[derive(Debug)]
pub(crate) struct Textures {
    active: usize,
    /// `units[u][target]`: the bound name (0 = the default object).
    units: Vec<[GLuint; 5]>,
    /// `bound[u][target]`: the object bound by a nonzero name.
    bound: Vec<[Option<Arc<TextureObject>>; 5]>,
    pub fixed: Vec<FixedUnit>,
    defaults: [TextureObject; 5],
    /// `GL_COLOR_SUM`.
    pub color_sum: bool,
}

impl Default for Textures {
    fn default() -> Self {
        Self {
            active: 0,
            units: vec![[0; 5]; MAX_COMBINED_TEXTURE_IMAGE_UNITS as usize],
            bound: vec![Default::default(); MAX_COMBINED_TEXTURE_IMAGE_UNITS as usize],
            fixed: vec![FixedUnit::default(); MAX_TEXTURE_UNITS as usize],
            defaults: TexTarget::ALL.map(|t| TextureObject::new(Some(t))),
            color_sum: false,
        }
    }
}

impl Textures {
    /// The active texture unit (`glActiveTexture` - `GL_TEXTURE0`).
    pub fn active_unit(&self) -> usize {
        self.active
    }

    /// The object bound to `target` on `unit`.
    pub fn bound(&self, unit: usize, target: TexTarget) -> &TextureObject {
        match self
            .bound
            .get(unit)
            .and_then(|u| u[target.index()].as_deref())
        {
            Some(t) => t,
            None => &self.defaults[target.index()],
        }
    }

    /// Unbinds the object `id` from this context's units, returning where it was bound, for
    /// an edit by name (`crate::fbo`) that puts it back with [`Textures::rebind`].
    pub(crate) fn release_bindings(&mut self, id: u64) -> Vec<(usize, usize)> {
        let mut held = Vec::new();
        for (u, unit) in self.bound.iter_mut().enumerate() {
            for (i, b) in unit.iter_mut().enumerate() {
                if b.as_ref().is_some_and(|o| o.id == id) {
                    *b = None;
                    held.push((u, i));
                }
            }
        }
        held
    }

    /// Binds `obj` where [`Textures::release_bindings`] found it.
    pub(crate) fn rebind(&mut self, at: &[(usize, usize)], obj: &Arc<TextureObject>) {
        for &(u, i) in at {
            if let Some(b) = self.bound.get_mut(u).and_then(|unit| unit.get_mut(i)) {
                *b = Some(obj.clone());
            }
        }
    }

    /// The name bound to `target` on `unit` (0 for the default object).
    pub fn bound_name(&self, unit: usize, target: TexTarget) -> GLuint {
        self.units.get(unit).map_or(0, |u| u[target.index()])
    }

    /// The names bound on every unit (index by [`TexTarget::index`]), for the attribute
    /// stack.
    pub(crate) fn bindings(&self) -> Vec<[GLuint; 5]> {
        self.units.clone()
    }

    /// Restores bindings from [`Textures::bindings`] and the active unit, binding each
    /// name's current object in the group as `glBindTexture` would; a name that no longer
    /// names a texture of its target binds the default object instead, as deletion does.
    pub(crate) fn restore_bindings(
        &mut self,
        units: Vec<[GLuint; 5]>,
        active: usize,
        share: &ShareGroup,
    ) {
        let names = share.textures();
        for ((slot, bound), saved) in self.units.iter_mut().zip(&mut self.bound).zip(units) {
            for (t, name) in saved.into_iter().enumerate() {
                let obj = names
                    .objects
                    .get(&name)
                    .filter(|o| name != 0 && o.target == Some(TexTarget::ALL[t]))
                    .cloned();
                slot[t] = if obj.is_some() { name } else { 0 };
                bound[t] = obj;
            }
        }
        self.active = active.min(self.units.len().saturating_sub(1));
    }

    /// Sets the sampler state of the object bound to `target` on `unit`, as
    /// `glTexParameter` edits it (the group sees the edit).
    pub(crate) fn set_bound_params(
        &mut self,
        unit: usize,
        target: TexTarget,
        params: SamplerParams,
        share: &ShareGroup,
    ) {
        if unit >= self.units.len() {
            return;
        }
        let active = std::mem::replace(&mut self.active, unit);
        self.bound_mut(target, share).params = params;
        self.active = active;
    }

    /// Sets `GL_TEXTURE_PRIORITY` of texture `name` (not 0), bound or not: the group's
    /// object, and this context's bindings of it, take the edit.
    pub(crate) fn set_priority(&mut self, name: GLuint, priority: f32, share: &ShareGroup) {
        let mut names = share.textures();
        let Some(obj) = names.objects.get_mut(&name).filter(|_| name != 0) else {
            return;
        };
        Arc::make_mut(obj).params.priority = priority;
        let (id, obj) = (obj.id, obj.clone());
        for b in self.bound.iter_mut().flatten() {
            if b.as_ref().is_some_and(|o| o.id == id) {
                *b = Some(obj.clone());
            }
        }
    }

    /// The object bound to `target` on the active unit, for an edit that the group sees
    /// when the guard drops.
    pub(crate) fn bound_mut<'a>(
        &'a mut self,
        target: TexTarget,
        share: &'a ShareGroup,
    ) -> BoundMut<'a> {
        let (unit, t) = (self.active, target.index());
        let name = self.units[unit][t];
        let Some(id) = self.bound[unit][t].as_ref().map(|o| o.id) else {
            return BoundMut {
                textures: self,
                unit,
                target: t,
                group: None,
                others: Vec::new(),
            };
        };
        let mut names = share.textures();
        // The edit applies to the group's latest version of the object, if the name still
        // names it (another context may have deleted it, or made a new object under the
        // name), so that edits made through several contexts add up.
        let latest = match names.objects.get(&name) {
            Some(o) if o.id == id => names.objects.remove(&name),
            _ => None,
        };
        // This context's bindings of the object let go of it, so that it is unique unless
        // another context has it bound.
        let mut own = None;
        let mut others = Vec::new();
        for (u, unit_bound) in self.bound.iter_mut().enumerate() {
            for (i, b) in unit_bound.iter_mut().enumerate() {
                if b.as_ref().is_some_and(|o| o.id == id) {
                    own = b.take();
                    if (u, i) != (unit, t) {
                        others.push((u, i));
                    }
                }
            }
        }
        let publish = latest.is_some().then_some(name);
        self.bound[unit][t] = latest.or(own);
        BoundMut {
            textures: self,
            unit,
            target: t,
            group: Some((names, publish)),
            others,
        }
    }

    /// The fixed-function target of `unit`: the highest-priority enabled target (cube map,
    /// 3D, rectangle, 2D, 1D) whose texture is complete, as Mesa selects it. `None` means
    /// texturing is off for the unit.
    pub fn fixed_target(&self, unit: usize) -> Option<TexTarget> {
        let f = self.fixed.get(unit)?;
        [
            TexTarget::Cube,
            TexTarget::D3,
            TexTarget::Rect,
            TexTarget::D2,
            TexTarget::D1,
        ]
        .into_iter()
        .find(|&t| f.enabled[t.index()] && self.bound(unit, t).is_complete())
    }

    fn cap_slot(&self, cap: GLenum) -> Option<CapSlot> {
        if let Some(t) = TexTarget::from_gl(cap) {
            return Some(CapSlot::Target(t.index()));
        }
        match cap {
            gl::TEXTURE_GEN_S..=gl::TEXTURE_GEN_Q => {
                Some(CapSlot::Gen((cap - gl::TEXTURE_GEN_S) as usize))
            }
            _ => None,
        }
    }

    /// `glIsEnabled` of a per-unit capability.
    pub fn unit_capability(&self, cap: GLenum) -> GlResult<bool> {
        let slot = self.cap_slot(cap).ok_or(GlError::InvalidEnum)?;
        let u = self
            .fixed
            .get(self.active)
            .ok_or(GlError::InvalidOperation)?;
        Ok(match slot {
            CapSlot::Target(i) => u.enabled[i],
            CapSlot::Gen(i) => u.texgen[i].enabled,
        })
    }

    /// `glEnable`/`glDisable` of a per-unit capability.
    pub fn set_unit_capability(&mut self, cap: GLenum, on: bool) -> GlResult<()> {
        let slot = self.cap_slot(cap).ok_or(GlError::InvalidEnum)?;
        let u = self.fixed_unit_mut()?;
        match slot {
            CapSlot::Target(i) => u.enabled[i] = on,
            CapSlot::Gen(i) => u.texgen[i].enabled = on,
        }
        Ok(())
    }
}

/// An edit of a bound texture object ([`Textures::bound_mut`]): derefs to the object, and
/// puts it back into the group and into this context's other bindings when dropped.
pub(crate) struct BoundMut<'a> {
    textures: &'a mut Textures,
    unit: usize,
    target: usize,
    /// The group's lock, and the name to put the object back under (`None` when the name
    /// no longer names it); `None` for a default object.
    group: Option<(MutexGuard<'a, TextureNames>, Option<GLuint>)>,
    others: Vec<(usize, usize)>,
}

impl std::ops::Deref for BoundMut<'_> {
    type Target = TextureObject;
    fn deref(&self) -> &TextureObject {
        self.textures.bound(self.unit, TexTarget::ALL[self.target])
    }
}

impl std::ops::DerefMut for BoundMut<'_> {
    fn deref_mut(&mut self) -> &mut TextureObject {
        let t = &mut *self.textures;
        match t.bound[self.unit][self.target].as_mut() {
            // Unique unless another context has it bound: then this edit is on a copy.
            Some(obj) => Arc::make_mut(obj),
            None => &mut t.defaults[self.target],
        }
    }
}

impl Drop for BoundMut<'_> {
    fn drop(&mut self) {
        let Some((names, name)) = self.group.as_mut() else {
            return;
        };
        let Some(obj) = self.textures.bound[self.unit][self.target].clone() else {
            return;
        };
        for &(u, i) in &self.others {
            self.textures.bound[u][i] = Some(obj.clone());
        }
        if let Some(name) = name {
            names.objects.insert(*name, obj);
        }
    }
}

enum CapSlot {
    Target(usize),
    Gen(usize),
}

/// The largest size a level may have for a target.
pub(crate) fn max_size(target: TexTarget) -> u32 {
    match target {
        TexTarget::D1 | TexTarget::D2 => MAX_TEXTURE_SIZE,
        TexTarget::D3 => MAX_3D_TEXTURE_SIZE,
        TexTarget::Cube => MAX_CUBE_MAP_TEXTURE_SIZE,
        TexTarget::Rect => MAX_RECTANGLE_TEXTURE_SIZE,
    }
}

/// The arguments of one `glTexImage*`/`glTexSubImage*` call, normalised to three dimensions.
struct Upload<'a> {
    dims: u8,
    target: GLenum,
    level: GLint,
    size: [GLsizei; 3],
    format: GLenum,
    ty: GLenum,
    pixels: Pixels<'a>,
}

impl Context {
    /// `glActiveTexture`.
    pub fn active_texture(&mut self, texture: GLenum) {
        compiled!(self, move |c| c.active_texture(texture));
        if !self.check_outside_begin_end() {
            return;
        }
        let u = texture.wrapping_sub(gl::TEXTURE0);
        if u >= MAX_COMBINED_TEXTURE_IMAGE_UNITS {
            return self.record(GlError::InvalidEnum);
        }
        self.textures.active = u as usize;
    }

    /// `glGenTextures`.
    pub fn gen_textures(&mut self, n: GLsizei) -> Vec<GLuint> {
        if n < 0 {
            self.record(GlError::InvalidValue);
            return Vec::new();
        }
        if !self.check_outside_begin_end() {
            return Vec::new();
        }
        let mut t = self.share.textures();
        let mut names = Vec::with_capacity(n as usize);
        for _ in 0..n {
            while t.objects.contains_key(&t.next_name) || t.next_name == 0 {
                t.next_name = t.next_name.wrapping_add(1);
            }
            let name = t.next_name;
            t.objects.insert(name, Arc::new(TextureObject::new(None)));
            names.push(name);
            t.next_name = t.next_name.wrapping_add(1);
        }
        names
    }

    /// `glBindTexture`. Binding an unused name creates the object (GL 2.1 allows names that
    /// `glGenTextures` did not return); binding an object to a target other than its first
    /// one is `GL_INVALID_OPERATION`.
    pub fn bind_texture(&mut self, target: GLenum, name: GLuint) {
        compiled!(self, move |c| c.bind_texture(target, name));
        if !self.check_outside_begin_end() {
            return;
        }
        let Some(target) = TexTarget::from_gl(target) else {
            return self.record(GlError::InvalidEnum);
        };
        let obj = match name {
            0 => None,
            _ => {
                let mut names = self.share.textures();
                let obj = names
                    .objects
                    .entry(name)
                    .or_insert_with(|| Arc::new(TextureObject::new(None)));
                match obj.target {
                    // Never bound, so held by the group alone: set in place.
                    None => Arc::make_mut(obj).bind_target(target),
                    Some(existing) if existing != target => {
                        drop(names);
                        return self.record(GlError::InvalidOperation);
                    }
                    Some(_) => {}
                }
                Some(obj.clone())
            }
        };
        let t = &mut self.textures;
        t.units[t.active][target.index()] = name;
        t.bound[t.active][target.index()] = obj;
    }

    /// `glDeleteTextures`: bindings of deleted objects revert to 0; name 0 and unused names
    /// are ignored.
    pub fn delete_textures(&mut self, names: &[GLuint]) {
        if !self.check_outside_begin_end() {
            return;
        }
        for &name in names {
            self.detach_texture(name);
        }
        let mut group = self.share.textures();
        let t = &mut self.textures;
        for &name in names {
            if name == 0 || group.objects.remove(&name).is_none() {
                continue;
            }
            // Only this context's bindings revert; other contexts keep the object.
            for (unit, objs) in t.units.iter_mut().zip(t.bound.iter_mut()) {
                for (b, o) in unit.iter_mut().zip(objs.iter_mut()) {
                    if *b == name {
                        *b = 0;
                        *o = None;
                    }
                }
            }
        }
    }

    /// `glIsTexture`: true for a name that has been bound.
    pub fn is_texture(&self, name: GLuint) -> bool {
        self.share
            .textures()
            .objects
            .get(&name)
            .is_some_and(|t| t.target.is_some())
    }

    /// The object bound to `target` on texture unit `unit` (the default object for name 0
    /// or a unit out of range), for the draw path's samplers.
    pub fn bound_texture(&self, unit: usize, target: TexTarget) -> &TextureObject {
        self.textures.bound(unit, target)
    }

    /// Fixed-function state of texture unit `unit` (`None` at or above
    /// `GL_MAX_TEXTURE_UNITS`).
    pub fn fixed_texture_unit(&self, unit: usize) -> Option<&FixedUnit> {
        self.textures.fixed.get(unit)
    }

    /// The target fixed-function texturing uses on `unit`, if any (see
    /// [`Textures::fixed_target`]).
    pub fn fixed_texture_target(&self, unit: usize) -> Option<TexTarget> {
        self.textures.fixed_target(unit)
    }

    /// `glTexImage1D`.
    #[allow(clippy::too_many_arguments)] // GL's signature
    pub fn tex_image_1d(
        &mut self,
        target: GLenum,
        level: GLint,
        internal_format: GLint,
        width: GLsizei,
        border: GLint,
        format: GLenum,
        ty: GLenum,
        pixels: Pixels,
    ) {
        compiled!(self, {
            let (pixels, store) = (
                self.owned_pixels(&pixels, [width, 1, 1], format, ty),
                self.pixel_store,
            );
            move |c| {
                let pixels = match &pixels {
                    Ok(p) => p,
                    Err(e) => return c.record_error(*e),
                };
                c.unpacked(store, |c| {
                    c.tex_image_1d(
                        target,
                        level,
                        internal_format,
                        width,
                        border,
                        format,
                        ty,
                        pixels.get(),
                    )
                })
            }
        });
        let up = Upload {
            dims: 1,
            target,
            level,
            size: [width, 1, 1],
            format,
            ty,
            pixels,
        };
        self.tex_image(up, internal_format, border);
    }

    /// `glTexImage2D` (also cube-map faces and rectangle textures).
    #[allow(clippy::too_many_arguments)] // GL's signature
    pub fn tex_image_2d(
        &mut self,
        target: GLenum,
        level: GLint,
        internal_format: GLint,
        width: GLsizei,
        height: GLsizei,
        border: GLint,
        format: GLenum,
        ty: GLenum,
        pixels: Pixels,
    ) {
        compiled!(self, {
            let (pixels, store) = (
                self.owned_pixels(&pixels, [width, height, 1], format, ty),
                self.pixel_store,
            );
            move |c| {
                let pixels = match &pixels {
                    Ok(p) => p,
                    Err(e) => return c.record_error(*e),
                };
                c.unpacked(store, |c| {
                    c.tex_image_2d(
                        target,
                        level,
                        internal_format,
                        width,
                        height,
                        border,
                        format,
                        ty,
                        pixels.get(),
                    )
                })
            }
        });
        let up = Upload {
            dims: 2,
            target,
            level,
            size: [width, height, 1],
            format,
            ty,
            pixels,
        };
        self.tex_image(up, internal_format, border);
    }

    /// `glTexImage3D`.
    #[allow(clippy::too_many_arguments)] // GL's signature
    pub fn tex_image_3d(
        &mut self,
        target: GLenum,
        level: GLint,
        internal_format: GLint,
        width: GLsizei,
        height: GLsizei,
        depth: GLsizei,
        border: GLint,
        format: GLenum,
        ty: GLenum,
        pixels: Pixels,
    ) {
        compiled!(self, {
            let (pixels, store) = (
                self.owned_pixels(&pixels, [width, height, depth], format, ty),
                self.pixel_store,
            );
            move |c| {
                let pixels = match &pixels {
                    Ok(p) => p,
                    Err(e) => return c.record_error(*e),
                };
                c.unpacked(store, |c| {
                    c.tex_image_3d(
                        target,
                        level,
                        internal_format,
                        width,
                        height,
                        depth,
                        border,
                        format,
                        ty,
                        pixels.get(),
                    )
                })
            }
        });
        let up = Upload {
            dims: 3,
            target,
            level,
            size: [width, height, depth],
            format,
            ty,
            pixels,
        };
        self.tex_image(up, internal_format, border);
    }

    /// `glTexSubImage1D`.
    #[allow(clippy::too_many_arguments)] // GL's signature
    pub fn tex_sub_image_1d(
        &mut self,
        target: GLenum,
        level: GLint,
        xoffset: GLint,
        width: GLsizei,
        format: GLenum,
        ty: GLenum,
        pixels: Pixels,
    ) {
        compiled!(self, {
            let (pixels, store) = (
                self.owned_pixels(&pixels, [width, 1, 1], format, ty),
                self.pixel_store,
            );
            move |c| {
                let pixels = match &pixels {
                    Ok(p) => p,
                    Err(e) => return c.record_error(*e),
                };
                c.unpacked(store, |c| {
                    c.tex_sub_image_1d(target, level, xoffset, width, format, ty, pixels.get())
                })
            }
        });
        let up = Upload {
            dims: 1,
            target,
            level,
            size: [width, 1, 1],
            format,
            ty,
            pixels,
        };
        self.tex_sub_image(up, [xoffset, 0, 0]);
    }

    /// `glTexSubImage2D`.
    #[allow(clippy::too_many_arguments)] // GL's signature
    pub fn tex_sub_image_2d(
        &mut self,
        target: GLenum,
        level: GLint,
        xoffset: GLint,
        yoffset: GLint,
        width: GLsizei,
        height: GLsizei,
        format: GLenum,
        ty: GLenum,
        pixels: Pixels,
    ) {
        compiled!(self, {
            let (pixels, store) = (
                self.owned_pixels(&pixels, [width, height, 1], format, ty),
                self.pixel_store,
            );
            move |c| {
                let pixels = match &pixels {
                    Ok(p) => p,
                    Err(e) => return c.record_error(*e),
                };
                c.unpacked(store, |c| {
                    c.tex_sub_image_2d(
                        target,
                        level,
                        xoffset,
                        yoffset,
                        width,
                        height,
                        format,
                        ty,
                        pixels.get(),
                    )
                })
            }
        });
        let up = Upload {
            dims: 2,
            target,
            level,
            size: [width, height, 1],
            format,
            ty,
            pixels,
        };
        self.tex_sub_image(up, [xoffset, yoffset, 0]);
    }

    /// `glTexSubImage3D`.
    #[allow(clippy::too_many_arguments)] // GL's signature
    pub fn tex_sub_image_3d(
        &mut self,
        target: GLenum,
        level: GLint,
        xoffset: GLint,
        yoffset: GLint,
        zoffset: GLint,
        width: GLsizei,
        height: GLsizei,
        depth: GLsizei,
        format: GLenum,
        ty: GLenum,
        pixels: Pixels,
    ) {
        compiled!(self, {
            let (pixels, store) = (
                self.owned_pixels(&pixels, [width, height, depth], format, ty),
                self.pixel_store,
            );
            move |c| {
                let pixels = match &pixels {
                    Ok(p) => p,
                    Err(e) => return c.record_error(*e),
                };
                c.unpacked(store, |c| {
                    c.tex_sub_image_3d(
                        target,
                        level,
                        xoffset,
                        yoffset,
                        zoffset,
                        width,
                        height,
                        depth,
                        format,
                        ty,
                        pixels.get(),
                    )
                })
            }
        });
        let up = Upload {
            dims: 3,
            target,
            level,
            size: [width, height, depth],
            format,
            ty,
            pixels,
        };
        self.tex_sub_image(up, [xoffset, yoffset, zoffset]);
    }

    /// The pixels a compiled upload keeps: a copy of client data, or of the bytes the
    /// unpack buffer holds at a [`Pixels::Buffer`] offset now (a display list keeps the
    /// image, not the binding). The error of a buffer that cannot be read is raised when
    /// the list executes, as for the arrays of a compiled draw.
    fn owned_pixels(
        &self,
        pixels: &Pixels,
        size: [GLsizei; 3],
        format: GLenum,
        ty: GLenum,
    ) -> GlResult<OwnedPixels> {
        match pixels {
            Pixels::None => Ok(OwnedPixels::None),
            Pixels::U8(b) => Ok(OwnedPixels::U8(b.to_vec())),
            Pixels::F32(f) => Ok(OwnedPixels::F32(f.to_vec())),
            &Pixels::Buffer(offset) => {
                let dims = size.map(|v| usize::try_from(v).unwrap_or(0));
                // Arguments GL rejects address nothing; the executed call reports them.
                let len = self
                    .pixel_store
                    .unpack
                    .client_len((dims[0], dims[1], dims[2]), format, ty)
                    .unwrap_or(0);
                self.unpack_buffer(offset, len, datum_size(ty))
                    .map(|src| OwnedPixels::U8(src.bytes().to_vec()))
            }
        }
    }

    /// The bytes of the unpack buffer a [`Pixels::Buffer`] upload reads (`None` for other
    /// pixels, and for a format or type GL rejects, which the upload reports).
    fn upload_source(&self, up: &Upload) -> GlResult<Option<UnpackSource>> {
        let Pixels::Buffer(offset) = up.pixels else {
            return Ok(None);
        };
        let Ok((f, t)) = crate::pixel::codec::parse(up.format, up.ty) else {
            return Ok(None);
        };
        let ps = &self.pixel_store;
        let client = crate::pixel::codec::Store {
            layout: &ps.unpack,
            swap_bytes: ps.unpack_swap_bytes,
            lsb_first: ps.unpack_lsb_first,
        };
        let dims = up.size.map(|v| usize::try_from(v).unwrap_or(0));
        // A span that overflows passes the end of any buffer.
        let len = crate::pixel::codec::volume(&client, (dims[0], dims[1], dims[2]), f, t)
            .map_or(usize::MAX, |v| v.end);
        self.unpack_buffer(offset, len, datum_size(up.ty)).map(Some)
    }

    /// The image target of an upload, checked against the call's dimensionality.
    pub(crate) fn upload_target(dims: u8, target: GLenum) -> GlResult<(TexTarget, usize)> {
        let (t, face) = image_target(target).ok_or(GlError::InvalidEnum)?;
        let ok = match dims {
            1 => t == TexTarget::D1,
            2 => matches!(t, TexTarget::D2 | TexTarget::Cube | TexTarget::Rect),
            _ => t == TexTarget::D3,
        };
        if ok {
            Ok((t, face))
        } else {
            Err(GlError::InvalidEnum)
        }
    }

    pub(crate) fn check_level(target: TexTarget, level: GLint) -> GlResult<usize> {
        let max_level = max_size(target).ilog2() as i32;
        if level < 0 || level > max_level || (target == TexTarget::Rect && level != 0) {
            return Err(GlError::InvalidValue);
        }
        Ok(level as usize)
    }

    fn tex_image(&mut self, up: Upload, internal: GLint, border: GLint) {
        if !self.check_outside_begin_end() {
            return;
        }
        self.resolve_rendered_textures();
        if let Err(e) = self.try_tex_image(up, internal, border) {
            self.record(e);
        }
    }

    fn try_tex_image(&mut self, up: Upload, internal: GLint, border: GLint) -> GlResult<()> {
        let (target, face) = Self::upload_target(up.dims, up.target)?;
        let level = Self::check_level(target, up.level)?;
        let (base, storage) = internal_format(internal).ok_or(GlError::InvalidValue)?;
        if !matches!(border, 0 | 1) || (target == TexTarget::Rect && border != 0) {
            return Err(GlError::InvalidValue);
        }
        // Borders are part of the given size; they are dropped, the interior kept.
        let mut size = [0u32; 3];
        for (i, &s) in up.size.iter().enumerate() {
            let b = if (i as u8) < up.dims { border } else { 0 };
            let inner = s
                .checked_sub(2 * b)
                .filter(|&v| v >= 0)
                .ok_or(GlError::InvalidValue)?;
            if inner as u32 > (max_size(target) >> level) && (i as u8) < up.dims {
                return Err(GlError::InvalidValue);
            }
            size[i] = inner as u32;
        }
        if target == TexTarget::Cube && size[0] != size[1] {
            return Err(GlError::InvalidValue);
        }
        let ft = check_upload(base, up.format, up.ty, &up.pixels)?;
        let src = self.upload_source(&up)?;
        let pixels = src.as_ref().map_or(up.pixels, |s| Pixels::U8(s.bytes()));
        let stencil = is_depth_stencil(internal as GLenum);
        let mut image = TexImage::new(
            (size[0], size[1], size[2]),
            internal as GLenum,
            base,
            storage,
        )?;
        let b = border as usize;
        let ps = &self.pixel_store;
        let client = crate::pixel::codec::Store {
            layout: &ps.unpack,
            swap_bytes: ps.unpack_swap_bytes,
            lsb_first: ps.unpack_lsb_first,
        };
        let full = (
            up.size[0] as usize,
            up.size[1] as usize,
            up.size[2] as usize,
        );
        let strip = |i: usize, v: usize| {
            if (i as u8) < up.dims {
                v.checked_sub(b)
            } else {
                Some(v)
            }
        };
        unpack(
            &client,
            full,
            ft,
            &pixels,
            (base, storage, stencil),
            |i| self.pixel.transfer.index_to_color(&self.pixel.maps, i),
            |x, y, z, t| {
                if let (Some(x), Some(y), Some(z)) = (strip(0, x), strip(1, y), strip(2, z)) {
                    if x < size[0] as usize && y < size[1] as usize && z < size[2] as usize {
                        let i = (z * size[1] as usize + y) * size[0] as usize + x;
                        image.texels[i] = t;
                    }
                }
            },
        )?;
        let mut obj = self.textures.bound_mut(target, &self.share);
        obj.set_image(face, level, image);
        if obj.params.generate_mipmap
            && target != TexTarget::Rect
            && level as i32 == obj.params.base_level
        {
            obj.generate_mipmaps()?;
        }
        Ok(())
    }

    fn tex_sub_image(&mut self, up: Upload, offset: [GLint; 3]) {
        if !self.check_outside_begin_end() {
            return;
        }
        self.resolve_rendered_textures();
        if let Err(e) = self.try_tex_sub_image(up, offset) {
            self.record(e);
        }
    }

    fn try_tex_sub_image(&mut self, up: Upload, offset: [GLint; 3]) -> GlResult<()> {
        let (target, face) = Self::upload_target(up.dims, up.target)?;
        let level = Self::check_level(target, up.level)?;
        if up.size.iter().any(|&s| s < 0) {
            return Err(GlError::InvalidValue);
        }
        // Read before the texture is borrowed for writing; its errors come after the
        // upload's own (Mesa's order).
        let src = self.upload_source(&up);
        let ps = self.pixel_store;
        let client = crate::pixel::codec::Store {
            layout: &ps.unpack,
            swap_bytes: ps.unpack_swap_bytes,
            lsb_first: ps.unpack_lsb_first,
        };
        let mut obj = self.textures.bound_mut(target, &self.share);
        let image = obj
            .image_mut(face, level)
            .ok_or(GlError::InvalidOperation)?;
        let dims = [image.width, image.height, image.depth];
        for i in 0..3 {
            let end = offset[i] as i64 + up.size[i] as i64;
            if offset[i] < 0 || end > dims[i] as i64 {
                return Err(GlError::InvalidValue);
            }
        }
        let ft = check_upload(image.base, up.format, up.ty, &up.pixels)?;
        let src = src?;
        let pixels = src.as_ref().map_or(up.pixels, |s| Pixels::U8(s.bytes()));
        let stencil = is_depth_stencil(image.internal_format);
        let (base, storage) = (image.base, image.storage);
        let size = (
            up.size[0] as usize,
            up.size[1] as usize,
            up.size[2] as usize,
        );
        let o = offset.map(|v| v as usize);
        let (w, h) = (image.width as usize, image.height as usize);
        unpack(
            &client,
            size,
            ft,
            &pixels,
            (base, storage, stencil),
            |i| self.pixel.transfer.index_to_color(&self.pixel.maps, i),
            |x, y, z, t| {
                image.texels[((z + o[2]) * h + y + o[1]) * w + x + o[0]] = t;
            },
        )?;
        if obj.params.generate_mipmap
            && target != TexTarget::Rect
            && level as i32 == obj.params.base_level
        {
            obj.generate_mipmaps()?;
        }
        Ok(())
    }

    /// `glGenerateMipmap` (`ARB_framebuffer_object`): `GL_INVALID_OPERATION` without a base
    /// level image, or for a cube map whose base faces differ.
    pub fn generate_mipmap(&mut self, target: GLenum) {
        if !self.check_outside_begin_end() {
            return;
        }
        let Some(t) = TexTarget::from_gl(target).filter(|&t| t != TexTarget::Rect) else {
            return self.record(GlError::InvalidEnum);
        };
        self.resolve_rendered_textures();
        let obj = self.textures.bound(self.textures.active, t);
        if t == TexTarget::Cube {
            let base = usize::try_from(obj.params.base_level).unwrap_or(MAX_LEVELS);
            let first = obj
                .image(0, base)
                .map(|i| (i.width, i.height, i.internal_format));
            let same = (0..6).all(|f| {
                obj.image(f, base)
                    .map(|i| (i.width, i.height, i.internal_format))
                    == first
            });
            if first.is_none() || !same {
                return self.record(GlError::InvalidOperation);
            }
        }
        let r = self.textures.bound_mut(t, &self.share).generate_mipmaps();
        if let Err(e) = r {
            self.record(e);
        }
    }

    /// `glTexParameterf`.
    pub fn tex_parameter_f(&mut self, target: GLenum, pname: GLenum, param: GLfloat) {
        compiled!(self, move |c| c.tex_parameter_f(target, pname, param));
        if pname == gl::TEXTURE_BORDER_COLOR {
            return self.record(GlError::InvalidEnum);
        }
        self.tex_parameter_fv(target, pname, &[param]);
    }

    /// `glTexParameterfv`.
    pub fn tex_parameter_fv(&mut self, target: GLenum, pname: GLenum, params: &[GLfloat]) {
        compiled!(self, {
            let params = params.to_vec();
            move |c| c.tex_parameter_fv(target, pname, &params)
        });
        if !self.check_outside_begin_end() {
            return;
        }
        let Some(t) = TexTarget::from_gl(target) else {
            return self.record(GlError::InvalidEnum);
        };
        let r = (self.textures.bound_mut(t, &self.share).params).set(
            pname,
            params,
            t == TexTarget::Rect,
        );
        if let Err(e) = r {
            self.record(e);
        }
    }

    /// `glTexParameteri`.
    pub fn tex_parameter_i(&mut self, target: GLenum, pname: GLenum, param: GLint) {
        compiled!(self, move |c| c.tex_parameter_i(target, pname, param));
        self.tex_parameter_f(target, pname, param as f32);
    }

    /// `glTexParameteriv` (the border colour by GL's signed-integer rule).
    pub fn tex_parameter_iv(&mut self, target: GLenum, pname: GLenum, params: &[GLint]) {
        compiled!(self, {
            let params = params.to_vec();
            move |c| c.tex_parameter_iv(target, pname, &params)
        });
        let f: Vec<f32> = params
            .iter()
            .take(4)
            .map(|&v| {
                if pname == gl::TEXTURE_BORDER_COLOR {
                    crate::fixed_state::lighting::int_to_float(v)
                } else {
                    v as f32
                }
            })
            .collect();
        self.tex_parameter_fv(target, pname, &f);
    }

    /// `glGetTexParameterfv`; empty on error.
    pub fn get_tex_parameter_fv(&mut self, target: GLenum, pname: GLenum) -> Vec<GLfloat> {
        let r = TexTarget::from_gl(target)
            .ok_or(GlError::InvalidEnum)
            .and_then(|t| {
                self.textures
                    .bound(self.textures.active, t)
                    .params
                    .get(pname)
            });
        r.unwrap_or_else(|e| {
            self.record(e);
            Vec::new()
        })
    }

    /// `glGetTexParameteriv`; empty on error.
    pub fn get_tex_parameter_iv(&mut self, target: GLenum, pname: GLenum) -> Vec<GLint> {
        let f = self.get_tex_parameter_fv(target, pname);
        if pname == gl::TEXTURE_BORDER_COLOR {
            f.into_iter()
                .map(crate::query::float_to_int_color)
                .collect()
        } else {
            f.into_iter().map(|v| v.round() as GLint).collect()
        }
    }

    /// `glGetTexLevelParameteriv`: size, format and component sizes of one image (zeros for
    /// a level without an image, as GL specifies).
    pub fn get_tex_level_parameter_iv(
        &mut self,
        target: GLenum,
        level: GLint,
        pname: GLenum,
    ) -> Option<GLint> {
        let r = (|| {
            let (t, face) = image_target(target).ok_or(GlError::InvalidEnum)?;
            let level = Self::check_level(t, level)?;
            let img = self
                .textures
                .bound(self.textures.active, t)
                .image(face, level);
            let bits = |present: bool| match img {
                Some(i) if present => i.storage.bits(),
                _ => 0,
            };
            use format::BaseFormat as B;
            let base = img.map(|i| i.base);
            let color = matches!(base, Some(B::Rgb | B::Rgba));
            Ok(match pname {
                gl::TEXTURE_WIDTH => img.map_or(0, |i| i.width as GLint),
                gl::TEXTURE_HEIGHT => img.map_or(0, |i| i.height as GLint),
                gl::TEXTURE_DEPTH => img.map_or(0, |i| i.depth as GLint),
                gl::TEXTURE_INTERNAL_FORMAT => img.map_or(1, |i| i.internal_format as GLint),
                gl::TEXTURE_BORDER => 0,
                gl::TEXTURE_RED_SIZE | gl::TEXTURE_GREEN_SIZE | gl::TEXTURE_BLUE_SIZE => {
                    bits(color)
                }
                gl::TEXTURE_ALPHA_SIZE => {
                    bits(matches!(base, Some(B::Alpha | B::LuminanceAlpha | B::Rgba)))
                }
                gl::TEXTURE_LUMINANCE_SIZE => {
                    bits(matches!(base, Some(B::Luminance | B::LuminanceAlpha)))
                }
                gl::TEXTURE_INTENSITY_SIZE => bits(base == Some(B::Intensity)),
                gl::TEXTURE_DEPTH_SIZE => bits(base == Some(B::Depth)),
                // A GL_DEPTH_STENCIL image keeps an 8-bit stencil index (`crate::fbo`).
                gl::TEXTURE_STENCIL_SIZE => match img.map(|i| i.internal_format) {
                    Some(gl::DEPTH_STENCIL | gl::DEPTH24_STENCIL8) => 8,
                    _ => 0,
                },
                // No compressed internal format exists.
                gl::TEXTURE_COMPRESSED => 0,
                gl::TEXTURE_COMPRESSED_IMAGE_SIZE => return Err(GlError::InvalidOperation),
                _ => return Err(GlError::InvalidEnum),
            })
        })();
        r.map_err(|e| self.record(e)).ok()
    }

    /// `glPixelStorei`.
    pub fn pixel_store_i(&mut self, pname: GLenum, param: GLint) {
        if !self.check_outside_begin_end() {
            return;
        }
        let ps = &mut self.pixel_store;
        match pname {
            gl::UNPACK_SWAP_BYTES => return ps.unpack_swap_bytes = param != 0,
            gl::UNPACK_LSB_FIRST => return ps.unpack_lsb_first = param != 0,
            gl::PACK_SWAP_BYTES => return ps.pack_swap_bytes = param != 0,
            gl::PACK_LSB_FIRST => return ps.pack_lsb_first = param != 0,
            _ => {}
        }
        let (layout, field) = match pname {
            gl::UNPACK_ALIGNMENT => (&mut ps.unpack, 0),
            gl::UNPACK_ROW_LENGTH => (&mut ps.unpack, 1),
            gl::UNPACK_SKIP_ROWS => (&mut ps.unpack, 2),
            gl::UNPACK_SKIP_PIXELS => (&mut ps.unpack, 3),
            gl::UNPACK_IMAGE_HEIGHT => (&mut ps.unpack, 4),
            gl::UNPACK_SKIP_IMAGES => (&mut ps.unpack, 5),
            gl::PACK_ALIGNMENT => (&mut ps.pack, 0),
            gl::PACK_ROW_LENGTH => (&mut ps.pack, 1),
            gl::PACK_SKIP_ROWS => (&mut ps.pack, 2),
            gl::PACK_SKIP_PIXELS => (&mut ps.pack, 3),
            gl::PACK_IMAGE_HEIGHT => (&mut ps.pack, 4),
            gl::PACK_SKIP_IMAGES => (&mut ps.pack, 5),
            _ => return self.record(GlError::InvalidEnum),
        };
        let valid = if field == 0 {
            matches!(param, 1 | 2 | 4 | 8)
        } else {
            param >= 0
        };
        if !valid {
            return self.record(GlError::InvalidValue);
        }
        match field {
            0 => layout.alignment = param,
            1 => layout.row_length = param,
            2 => layout.skip_rows = param,
            3 => layout.skip_pixels = param,
            4 => layout.image_height = param,
            _ => layout.skip_images = param,
        }
    }

    /// `glPixelStoref` (rounded to the nearest integer; booleans are "not zero").
    pub fn pixel_store_f(&mut self, pname: GLenum, param: GLfloat) {
        let v = match pname {
            gl::UNPACK_SWAP_BYTES
            | gl::UNPACK_LSB_FIRST
            | gl::PACK_SWAP_BYTES
            | gl::PACK_LSB_FIRST => (param != 0.0) as GLint,
            _ => param.round().clamp(i32::MIN as f32, i32::MAX as f32) as GLint,
        };
        self.pixel_store_i(pname, v);
    }

    /// The pixel storage state (`glReadPixels` will use the pack half).
    pub fn pixel_store(&self) -> &PixelStore {
        &self.pixel_store
    }
}
