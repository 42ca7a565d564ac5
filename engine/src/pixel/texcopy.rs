//! Texture images from and to pixel memory (GL 2.1 sections 3.8.2, 3.8.3 and 6.1.4):
//! `glCopyTexImage1D/2D`, `glCopyTexSubImage1D/2D/3D`, `glGetTexImage`, and the compressed
//! texture calls, which no advertised format can satisfy.
//!
//! Copies read the colour (or, for depth textures, depth) buffer through the pixel transfer
//! operations as `glCopyPixels` does, then store as a texture upload does
//! (`texture::format::store`). `glGetTexImage` maps the stored texels back to RGBA by table
//! 6.1 (luminance and intensity in R, green and blue 0) and packs them with
//! [`super::codec`] under the pack state; pixel transfer does not apply, as in Mesa.

use super::codec::{self, Format, Groups, Store};
use crate::context::Context;
use crate::error::GlError;
use crate::gl::{self, GLenum, GLint, GLsizei};
use crate::lists::compiled;
use crate::texture::format::{internal_format, is_depth_stencil, store, BaseFormat};
use crate::texture::max_size;
use crate::texture::object::{image_target, TexImage, TexTarget};

type GlResult<T> = Result<T, GlError>;

/// The source rectangle of a copy.
#[derive(Clone, Copy)]
struct Source {
    x: GLint,
    y: GLint,
    w: usize,
    h: usize,
}

impl Context {
    /// Reads `src` of the colour buffer (or of the depth buffer for a depth `base`, and of
    /// the stencil buffer too for a packed depth-stencil image, `stencil`) through pixel
    /// transfer, as texels of `base` quantised by `storage` (the stencil index in A).
    fn copy_texels(
        &self,
        src: Source,
        (base, storage, stencil): (BaseFormat, crate::texture::format::Storage, bool),
    ) -> GlResult<Vec<[f32; 4]>> {
        let depth = base == BaseFormat::Depth;
        let (fb, buffer) = self.read_framebuffer()?;
        if depth && fb.depth_format().is_none()
            || stencil && !fb.has_stencil()
            || !depth && buffer.is_none()
        {
            return Err(GlError::InvalidOperation);
        }
        let f = match (depth, stencil) {
            (true, true) => Format::DepthStencil,
            (true, false) => Format::Depth,
            _ => Format::Color(&[]),
        };
        let t = &self.pixel.transfer;
        let maps = &self.pixel.maps;
        let groups = self.read_region(src.x, src.y, src.w, src.h, f)?;
        Ok(match groups {
            Groups::Depth(v) => v
                .into_iter()
                .map(|d| store(base, storage, [t.depth(d) as f32, 0.0, 0.0, 1.0]))
                .collect(),
            Groups::Color(v) => v
                .into_iter()
                .map(|c| store(base, storage, t.color(maps, c).map(|x| x as f32)))
                .collect(),
            Groups::DepthStencil(v) => v
                .into_iter()
                .map(|(d, s)| {
                    let t0 = store(base, storage, [t.depth(d) as f32, 0.0, 0.0, 1.0]);
                    [t0[0], t0[1], t0[2], (t.stencil(maps, s) & 0xff) as f32]
                })
                .collect(),
            Groups::Index(_) => return Err(GlError::InvalidOperation),
        })
    }

    /// `glCopyTexImage1D`: as [`Context::copy_tex_image_2d`] with a one-row source.
    #[allow(clippy::too_many_arguments)] // GL's signature
    pub fn copy_tex_image_1d(
        &mut self,
        target: GLenum,
        level: GLint,
        internal_format: GLenum,
        x: GLint,
        y: GLint,
        width: GLsizei,
        border: GLint,
    ) {
        compiled!(self, move |c| c.copy_tex_image_1d(
            target,
            level,
            internal_format,
            x,
            y,
            width,
            border
        ));
        let r =
            self.try_copy_tex_image(1, target, level, internal_format, x, y, [width, 1], border);
        super::record_result(self, r);
    }

    /// `glCopyTexImage2D`: the `width x height` rectangle at window (x, y) (border
    /// included) of the colour buffer, or of the depth buffer for a depth internal format,
    /// becomes level `level` of the bound texture. Errors as `glTexImage2D` (target
    /// `GL_INVALID_ENUM`; level, internal format, border and sizes `GL_INVALID_VALUE`), plus
    /// `GL_INVALID_OPERATION` for a depth format without a depth buffer and inside
    /// `glBegin`/`glEnd`.
    #[allow(clippy::too_many_arguments)] // GL's signature
    pub fn copy_tex_image_2d(
        &mut self,
        target: GLenum,
        level: GLint,
        internal_format: GLenum,
        x: GLint,
        y: GLint,
        width: GLsizei,
        height: GLsizei,
        border: GLint,
    ) {
        compiled!(self, move |c| {
            c.copy_tex_image_2d(target, level, internal_format, x, y, width, height, border)
        });
        let r = self.try_copy_tex_image(
            2,
            target,
            level,
            internal_format,
            x,
            y,
            [width, height],
            border,
        );
        super::record_result(self, r);
    }

    #[allow(clippy::too_many_arguments)] // GL's signature with the dimensionality
    fn try_copy_tex_image(
        &mut self,
        dims: u8,
        target: GLenum,
        level: GLint,
        internal: GLenum,
        x: GLint,
        y: GLint,
        size: [GLsizei; 2],
        border: GLint,
    ) -> GlResult<()> {
        if self.in_begin_end() {
            return Err(GlError::InvalidOperation);
        }
        let (t, face) = Self::upload_target(dims, target)?;
        let level = Self::check_level(t, level)?;
        // The legacy component counts 1-4 name no format here (section 3.8.2).
        let (base, storage) = i32::try_from(internal)
            .ok()
            .filter(|&i| i > 4)
            .and_then(internal_format)
            .ok_or(GlError::InvalidValue)?;
        if !matches!(border, 0 | 1) || (t == TexTarget::Rect && border != 0) {
            return Err(GlError::InvalidValue);
        }
        let mut inner = [1u32; 2];
        for i in 0..dims as usize {
            let v = size[i]
                .checked_sub(2 * border)
                .filter(|&v| v >= 0)
                .ok_or(GlError::InvalidValue)?;
            if v as u32 > (max_size(t) >> level) {
                return Err(GlError::InvalidValue);
            }
            inner[i] = v as u32;
        }
        if t == TexTarget::Cube && inner[0] != inner[1] {
            return Err(GlError::InvalidValue);
        }
        let src = Source {
            x: x.saturating_add(border),
            y: if dims == 2 {
                y.saturating_add(border)
            } else {
                y
            },
            w: inner[0] as usize,
            h: inner[1] as usize,
        };
        // The read framebuffer's pixels, and every texture's rendered contents (`crate::fbo`).
        self.prepare_read()?;
        self.resolve_rendered_textures();
        let stencil = is_depth_stencil(internal);
        let texels = self.copy_texels(src, (base, storage, stencil))?;
        let mut image = TexImage::new((inner[0], inner[1], 1), internal, base, storage)?;
        image.texels = texels;
        let mut obj = self.textures.bound_mut(t, &self.share);
        obj.set_image(face, level, image);
        if obj.params.generate_mipmap
            && t != TexTarget::Rect
            && level as i32 == obj.params.base_level
        {
            obj.generate_mipmaps()?;
        }
        Ok(())
    }

    /// `glCopyTexSubImage1D`.
    pub fn copy_tex_sub_image_1d(
        &mut self,
        target: GLenum,
        level: GLint,
        xoffset: GLint,
        x: GLint,
        y: GLint,
        width: GLsizei,
    ) {
        compiled!(self, move |c| c
            .copy_tex_sub_image_1d(target, level, xoffset, x, y, width));
        let r = self.try_copy_tex_sub_image(1, target, level, [xoffset, 0, 0], x, y, [width, 1]);
        super::record_result(self, r);
    }

    /// `glCopyTexSubImage2D`: the `width x height` rectangle at window (x, y) replaces the
    /// texels from (`xoffset`, `yoffset`) of an existing level. No image there is
    /// `GL_INVALID_OPERATION`; a rectangle outside it, or negative sizes, `GL_INVALID_VALUE`.
    #[allow(clippy::too_many_arguments)] // GL's signature
    pub fn copy_tex_sub_image_2d(
        &mut self,
        target: GLenum,
        level: GLint,
        xoffset: GLint,
        yoffset: GLint,
        x: GLint,
        y: GLint,
        width: GLsizei,
        height: GLsizei,
    ) {
        compiled!(self, move |c| {
            c.copy_tex_sub_image_2d(target, level, xoffset, yoffset, x, y, width, height)
        });
        let r = self.try_copy_tex_sub_image(
            2,
            target,
            level,
            [xoffset, yoffset, 0],
            x,
            y,
            [width, height],
        );
        super::record_result(self, r);
    }

    /// `glCopyTexSubImage3D`: as 2D, into slice `zoffset` of a 3D level.
    #[allow(clippy::too_many_arguments)] // GL's signature
    pub fn copy_tex_sub_image_3d(
        &mut self,
        target: GLenum,
        level: GLint,
        xoffset: GLint,
        yoffset: GLint,
        zoffset: GLint,
        x: GLint,
        y: GLint,
        width: GLsizei,
        height: GLsizei,
    ) {
        compiled!(self, move |c| {
            c.copy_tex_sub_image_3d(
                target, level, xoffset, yoffset, zoffset, x, y, width, height,
            )
        });
        let r = self.try_copy_tex_sub_image(
            3,
            target,
            level,
            [xoffset, yoffset, zoffset],
            x,
            y,
            [width, height],
        );
        super::record_result(self, r);
    }

    #[allow(clippy::too_many_arguments)] // GL's signature with the dimensionality
    fn try_copy_tex_sub_image(
        &mut self,
        dims: u8,
        target: GLenum,
        level: GLint,
        offset: [GLint; 3],
        x: GLint,
        y: GLint,
        size: [GLsizei; 2],
    ) -> GlResult<()> {
        if self.in_begin_end() {
            return Err(GlError::InvalidOperation);
        }
        let (t, face) = Self::upload_target(dims, target)?;
        let level = Self::check_level(t, level)?;
        if size[0] < 0 || size[1] < 0 {
            return Err(GlError::InvalidValue);
        }
        let (base, storage, dims_of) = {
            let img = self
                .textures
                .bound(self.textures.active_unit(), t)
                .image(face, level)
                .ok_or(GlError::InvalidOperation)?;
            (
                img.base,
                (img.storage, is_depth_stencil(img.internal_format)),
                [img.width, img.height, img.depth],
            )
        };
        let (storage, stencil) = storage;
        let extent = [size[0], size[1], 1];
        for i in 0..3 {
            let end = i64::from(offset[i]) + i64::from(extent[i]);
            if offset[i] < 0 || end > i64::from(dims_of[i]) {
                return Err(GlError::InvalidValue);
            }
        }
        let (w, h) = (size[0] as usize, size[1] as usize);
        self.prepare_read()?;
        self.resolve_rendered_textures();
        let texels = self.copy_texels(Source { x, y, w, h }, (base, storage, stencil))?;
        let mut obj = self.textures.bound_mut(t, &self.share);
        let image = obj
            .image_mut(face, level)
            .ok_or(GlError::InvalidOperation)?;
        let o = offset.map(|v| v as usize);
        let (iw, ih) = (image.width as usize, image.height as usize);
        for j in 0..h {
            for i in 0..w {
                image.texels[(o[2] * ih + o[1] + j) * iw + o[0] + i] = texels[j * w + i];
            }
        }
        if obj.params.generate_mipmap
            && t != TexTarget::Rect
            && level as i32 == obj.params.base_level
        {
            obj.generate_mipmaps()?;
        }
        Ok(())
    }

    /// `glGetTexImage` into `out`: level `level` of the bound texture of `target` (a cube
    /// face for cube maps) as `format`/`type` under the pack state, rows (and images) bottom
    /// first; the images of a 3D level follow each other as more rows
    /// (`GL_PACK_IMAGE_HEIGHT` and `GL_PACK_SKIP_IMAGES` are not applied). Colour formats read colour textures, `GL_DEPTH_COMPONENT` depth textures,
    /// `GL_DEPTH_STENCIL` (of `GL_UNSIGNED_INT_24_8`) packed depth-stencil textures;
    /// the other combinations are `GL_INVALID_OPERATION`, index formats and unknown values
    /// `GL_INVALID_ENUM`, a bad level `GL_INVALID_VALUE`, as is an `out` shorter than the
    /// image. Nothing is written when the level has no image.
    pub fn get_tex_image_into(
        &mut self,
        target: GLenum,
        level: GLint,
        format: GLenum,
        ty: GLenum,
        out: &mut [u8],
    ) {
        let r = self
            .try_get_tex_image(target, level, format, ty, Some(out))
            .map(|_| ());
        super::record_result(self, r);
    }

    /// `glGetTexImage` returning the bytes (sized to the image under the pack state; empty
    /// on error or without an image).
    pub fn get_tex_image(
        &mut self,
        target: GLenum,
        level: GLint,
        format: GLenum,
        ty: GLenum,
    ) -> Vec<u8> {
        match self.try_get_tex_image(target, level, format, ty, None) {
            Ok(v) => v,
            Err(e) => {
                self.record(e);
                Vec::new()
            }
        }
    }

    /// The bytes `glGetTexImage` of level `level` of `target` as `format`/`ty` writes under
    /// the pack state (its rows and images stacked as [`Context::get_tex_image_into`] packs
    /// them); `None` when the arguments are wrong or the level has no image.
    pub(crate) fn tex_image_pack_len(
        &self,
        target: GLenum,
        level: GLint,
        format: GLenum,
        ty: GLenum,
    ) -> Option<usize> {
        let (t, face) = image_target(target)?;
        let level = Self::check_level(t, level).ok()?;
        let img = self
            .textures
            .bound(self.textures.active_unit(), t)
            .image(face, level)?;
        let rows = GLsizei::try_from(u64::from(img.height) * u64::from(img.depth)).ok()?;
        let width = GLsizei::try_from(img.width).ok()?;
        Some(self.client_image_len(true, width, rows, format, ty)).filter(|&n| n > 0)
    }

    pub(crate) fn try_get_tex_image(
        &mut self,
        target: GLenum,
        level: GLint,
        format: GLenum,
        ty: GLenum,
        out: Option<&mut [u8]>,
    ) -> GlResult<Vec<u8>> {
        // What framebuffer objects rendered into textures (`crate::fbo`).
        self.resolve_rendered_textures();
        if self.in_begin_end() {
            return Err(GlError::InvalidOperation);
        }
        let (t, face) = image_target(target).ok_or(GlError::InvalidEnum)?;
        let level = Self::check_level(t, level)?;
        let (f, ty) = codec::parse(format, ty)?;
        if matches!(f, Format::ColorIndex | Format::Stencil) {
            return Err(GlError::InvalidEnum);
        }
        let Some(img) = self
            .textures
            .bound(self.textures.active_unit(), t)
            .image(face, level)
        else {
            return Ok(Vec::new());
        };
        let depth = matches!(f, Format::Depth | Format::DepthStencil);
        if depth != (img.base == BaseFormat::Depth)
            || f == Format::DepthStencil && !is_depth_stencil(img.internal_format)
        {
            return Err(GlError::InvalidOperation);
        }
        let (w, h, d) = (img.width as usize, img.height as usize, img.depth as usize);
        let groups = if f == Format::Depth {
            Groups::Depth(img.texels.iter().map(|t| f64::from(t[0])).collect())
        } else if f == Format::DepthStencil {
            // The stencil index is kept in A (`crate::fbo`).
            Groups::DepthStencil(
                img.texels
                    .iter()
                    .map(|t| (f64::from(t[0]), t[3] as i64))
                    .collect(),
            )
        } else {
            Groups::Color(
                img.texels
                    .iter()
                    .map(|t| {
                        let c = match img.base {
                            BaseFormat::Alpha => [0.0, 0.0, 0.0, t[3]],
                            BaseFormat::Luminance | BaseFormat::Intensity => [t[0], 0.0, 0.0, 1.0],
                            BaseFormat::LuminanceAlpha => [t[0], 0.0, 0.0, t[3]],
                            BaseFormat::Rgb => [t[0], t[1], t[2], 1.0],
                            _ => *t,
                        };
                        let c = c.map(f64::from);
                        if ty == codec::Type::parse(gl::FLOAT)? {
                            Ok(c)
                        } else {
                            Ok(c.map(|v| v.clamp(0.0, 1.0)))
                        }
                    })
                    .collect::<GlResult<Vec<_>>>()?,
            )
        };
        let ps = &self.pixel_store;
        let store = Store {
            layout: &ps.pack,
            swap_bytes: ps.pack_swap_bytes,
            lsb_first: ps.pack_lsb_first,
        };
        // A 3D image is `d` images of `h` rows; the rows of all of them are packed as one
        // image `d * h` rows high, which is the pack addressing without `IMAGE_HEIGHT`.
        let rows = h * d;
        let mut owned = Vec::new();
        let out = match out {
            Some(o) => o,
            None => {
                let len = codec::image_bytes_rows(&store, w, rows, f, ty)?;
                owned
                    .try_reserve_exact(len)
                    .map_err(|_| GlError::OutOfMemory)?;
                owned.resize(len, 0);
                &mut owned[..]
            }
        };
        codec::pack(&store, (w, rows), f, ty, &groups, out)?;
        Ok(owned)
    }

    /// `glGetCompressedTexImage`: no image is ever compressed, so a valid target and level
    /// are `GL_INVALID_OPERATION` (a bad target `GL_INVALID_ENUM`, a bad level
    /// `GL_INVALID_VALUE`).
    pub fn get_compressed_tex_image(&mut self, target: GLenum, level: GLint) -> Vec<u8> {
        let r = (|| {
            if self.in_begin_end() {
                return Err(GlError::InvalidOperation);
            }
            let (t, _) = image_target(target).ok_or(GlError::InvalidEnum)?;
            Self::check_level(t, level)?;
            Err(GlError::InvalidOperation)
        })();
        super::record_result(self, r);
        Vec::new()
    }

    /// `glCompressedTexImage1D`: no compressed internal format is advertised
    /// (`GL_NUM_COMPRESSED_TEXTURE_FORMATS` is 0), so after the target check
    /// (`GL_INVALID_ENUM`) every `internalformat` is `GL_INVALID_ENUM`; inside
    /// `glBegin`/`glEnd` `GL_INVALID_OPERATION`. Nothing changes.
    #[allow(clippy::too_many_arguments)] // GL's signature
    pub fn compressed_tex_image_1d(
        &mut self,
        target: GLenum,
        _level: GLint,
        _internal_format: GLenum,
        _width: GLsizei,
        _border: GLint,
        _data: &[u8],
    ) {
        let r = self.compressed_checks(1, target);
        super::record_result(self, r);
    }

    /// `glCompressedTexImage2D`; see [`Context::compressed_tex_image_1d`].
    #[allow(clippy::too_many_arguments)] // GL's signature
    pub fn compressed_tex_image_2d(
        &mut self,
        target: GLenum,
        _level: GLint,
        _internal_format: GLenum,
        _width: GLsizei,
        _height: GLsizei,
        _border: GLint,
        _data: &[u8],
    ) {
        let r = self.compressed_checks(2, target);
        super::record_result(self, r);
    }

    /// `glCompressedTexImage3D`; see [`Context::compressed_tex_image_1d`].
    #[allow(clippy::too_many_arguments)] // GL's signature
    pub fn compressed_tex_image_3d(
        &mut self,
        target: GLenum,
        _level: GLint,
        _internal_format: GLenum,
        _width: GLsizei,
        _height: GLsizei,
        _depth: GLsizei,
        _border: GLint,
        _data: &[u8],
    ) {
        let r = self.compressed_checks(3, target);
        super::record_result(self, r);
    }

    /// `glCompressedTexSubImage1D`: `format` is never a supported compressed format, so
    /// after the target check this is `GL_INVALID_ENUM`.
    #[allow(clippy::too_many_arguments)] // GL's signature
    pub fn compressed_tex_sub_image_1d(
        &mut self,
        target: GLenum,
        _level: GLint,
        _xoffset: GLint,
        _width: GLsizei,
        _format: GLenum,
        _data: &[u8],
    ) {
        let r = self.compressed_checks(1, target);
        super::record_result(self, r);
    }

    /// `glCompressedTexSubImage2D`; see [`Context::compressed_tex_sub_image_1d`].
    #[allow(clippy::too_many_arguments)] // GL's signature
    pub fn compressed_tex_sub_image_2d(
        &mut self,
        target: GLenum,
        _level: GLint,
        _xoffset: GLint,
        _yoffset: GLint,
        _width: GLsizei,
        _height: GLsizei,
        _format: GLenum,
        _data: &[u8],
    ) {
        let r = self.compressed_checks(2, target);
        super::record_result(self, r);
    }

    /// `glCompressedTexSubImage3D`; see [`Context::compressed_tex_sub_image_1d`].
    #[allow(clippy::too_many_arguments)] // GL's signature
    pub fn compressed_tex_sub_image_3d(
        &mut self,
        target: GLenum,
        _level: GLint,
        _offset: [GLint; 3],
        _size: [GLsizei; 3],
        _format: GLenum,
        _data: &[u8],
    ) {
        let r = self.compressed_checks(3, target);
        super::record_result(self, r);
    }

    fn compressed_checks(&self, dims: u8, target: GLenum) -> GlResult<()> {
        if self.in_begin_end() {
            return Err(GlError::InvalidOperation);
        }
        Self::upload_target(dims, target)?;
        Err(GlError::InvalidEnum)
    }
}
