//! Pixel operations (OpenGL 2.1 sections 2.13, 3.6-3.8, 4.2-4.3): the current raster
//! position, pixel transfer and pixel maps, `glPixelZoom`, `glDrawPixels`, `glBitmap`,
//! `glCopyPixels`, `glReadPixels` with every format and type, `glRect`, and the accumulation
//! buffer.
//!
//! **Design.**
//! - [`raster_pos`]: the raster position is one vertex through the engine's own vertex path:
//!   the current vertex shader, or the generated fixed-function stage (with every texture
//!   coordinate set and the fog coordinate written, since the raster position keeps them all),
//!   run on the reference interpreter for that one vertex; then the clip test and the
//!   viewport as for any vertex.
//! - [`codec`]: client memory to pixel groups and back, for every format and type of tables
//!   3.5-3.8 under the pack and unpack `glPixelStore` state (bitmaps included).
//! - [`transfer`]: the pixel transfer operations of section 3.6.5 (scale, bias, index shift
//!   and offset, the pixel maps), shared by the draw, copy and read paths.
//! - [`fragments`]: pixel rectangles and bitmaps become fragments through the rasterizer: one
//!   screen-aligned quad over the (zoomed) rectangle, drawn with kernels written here that
//!   look up each fragment's pixel (the zoom rule of section 3.6.5: the fragment whose centre
//!   lies in the zoomed pixel's rectangle) and run the current fragment stage on it
//!   (fixed-function texturing, colour sum and fog, or the application's shader) with the
//!   raster position's texture coordinates, secondary colour and distance; scissor, alpha,
//!   stencil and depth tests, blending and the write masks are the rasterizer's, exactly as
//!   for primitives. Stencil rectangles are drawn as one pass per distinct value with the
//!   stencil test set to replace, the only path by which the rasterizer writes stencil
//!   values.
//! - [`drawing`]: `glDrawPixels`, `glBitmap`, `glCopyPixels`.
//! - [`read`]: `glReadPixels` (section 4.3.2).
//! - [`texcopy`]: `glCopyTexImage`, `glCopyTexSubImage`, `glGetTexImage`, and the compressed
//!   texture calls (no compressed format is advertised).
//! - [`pbo`]: the pixel commands with a pixel buffer object as their source or
//!   destination (`ARB_pixel_buffer_object`, core in GL 2.1).
//! - [`accum`]: `glAccum`, `glClearAccum` (section 4.2.4); `GL_RETURN` writes through the
//!   fragment path with every test off, so that the colour write mask and the scissor apply.
//!
//! **Deviations.** Rectangles are placed at the raster position rounded to integers, as Mesa
//! places them. Colour-index
//! mode does not exist, so `GL_CURRENT_RASTER_INDEX` is 1 and `GL_COLOR_INDEX` images are
//! always mapped to RGBA.

pub mod accum;
pub mod codec;
pub mod drawing;
pub mod fragments;
pub mod pbo;
pub mod raster_pos;
pub mod read;
pub mod texcopy;
pub mod transfer;

use crate::context::Context;
use crate::error::GlError;
use crate::gl::{self, GLdouble, GLenum, GLfloat, GLint, GLshort, GLsizei};
use crate::lists::compiled;

pub use accum::Accum;
pub use raster_pos::RasterPos;
pub use transfer::{PixelMaps, Transfer};

/// All pixel-operation state of a context.
#[derive(Clone, Debug)]
pub struct PixelState {
    /// `glPixelZoom` (x, y), initially (1, 1).
    pub zoom: [f32; 2],
    /// `glPixelTransfer` state.
    pub transfer: Transfer,
    /// `glPixelMap` tables.
    pub maps: PixelMaps,
    /// The current raster position.
    pub raster: RasterPos,
    /// The accumulation buffer and its clear value.
    pub accum: Accum,
    /// The raster position's executable under an application's vertex shader (cached).
    pub shader_raster_pos: Option<raster_pos::ShaderRasterPos>,
}

impl Default for PixelState {
    fn default() -> Self {
        Self {
            zoom: [1.0, 1.0],
            transfer: Transfer::default(),
            maps: PixelMaps::default(),
            raster: RasterPos::default(),
            accum: Accum::default(),
            shader_raster_pos: None,
        }
    }
}

impl Context {
    /// The bytes of client memory a `width x height` image of `format` and `ty` spans under
    /// the unpack (`pack` false) or pack pixel store: what a binding that receives a bare
    /// pointer hands over as a slice (`glDrawPixels`; `glBitmap` as `GL_COLOR_INDEX` of
    /// `GL_BITMAP`; `glReadPixels`; `glGetTexImage` with the images' rows stacked). 0 for a
    /// size, format or type GL rejects, which the call then reports.
    pub fn client_image_len(
        &self,
        pack: bool,
        width: GLsizei,
        height: GLsizei,
        format: GLenum,
        ty: GLenum,
    ) -> usize {
        let (Ok(w), Ok(h), Ok((f, t))) = (
            usize::try_from(width),
            usize::try_from(height),
            codec::parse(format, ty),
        ) else {
            return 0;
        };
        let ps = &self.pixel_store;
        let store = if pack {
            codec::Store {
                layout: &ps.pack,
                swap_bytes: ps.pack_swap_bytes,
                lsb_first: ps.pack_lsb_first,
            }
        } else {
            codec::Store {
                layout: &ps.unpack,
                swap_bytes: ps.unpack_swap_bytes,
                lsb_first: ps.unpack_lsb_first,
            }
        };
        codec::image_bytes(&store, w, h, f, t).unwrap_or(0)
    }
}

impl Context {
    /// `glPixelZoom`: any values (negative ones mirror the image).
    pub fn pixel_zoom(&mut self, xfactor: GLfloat, yfactor: GLfloat) {
        compiled!(self, move |c| c.pixel_zoom(xfactor, yfactor));
        if !self.check_outside_begin_end() {
            return;
        }
        self.pixel.zoom = [xfactor, yfactor];
    }

    /// The pixel-operation state (for inspection).
    pub fn pixel_state(&self) -> &PixelState {
        &self.pixel
    }

    /// `glRectf`: `glBegin(GL_POLYGON)` with the corners (x1, y1), (x2, y1), (x2, y2),
    /// (x1, y2) at z = 0 and `glEnd` (GL 2.1 section 2.11), so it is lit, textured and
    /// clipped as that polygon; inside `glBegin`/`glEnd` `GL_INVALID_OPERATION`.
    pub fn rect_f(&mut self, x1: GLfloat, y1: GLfloat, x2: GLfloat, y2: GLfloat) {
        compiled!(self, move |c| c.rect_f(x1, y1, x2, y2));
        if !self.check_outside_begin_end() {
            return;
        }
        self.begin(gl::POLYGON);
        self.vertex_2f(x1, y1);
        self.vertex_2f(x2, y1);
        self.vertex_2f(x2, y2);
        self.vertex_2f(x1, y2);
        self.end();
    }

    /// `glRectd` (converted to float, as every vertex is).
    pub fn rect_d(&mut self, x1: GLdouble, y1: GLdouble, x2: GLdouble, y2: GLdouble) {
        self.rect_f(x1 as f32, y1 as f32, x2 as f32, y2 as f32);
    }

    /// `glRecti`.
    pub fn rect_i(&mut self, x1: GLint, y1: GLint, x2: GLint, y2: GLint) {
        self.rect_f(x1 as f32, y1 as f32, x2 as f32, y2 as f32);
    }

    /// `glRects`.
    pub fn rect_s(&mut self, x1: GLshort, y1: GLshort, x2: GLshort, y2: GLshort) {
        self.rect_f(x1.into(), y1.into(), x2.into(), y2.into());
    }

    /// `glRectfv`: corners `v1` and `v2`.
    pub fn rect_fv(&mut self, v1: &[GLfloat; 2], v2: &[GLfloat; 2]) {
        self.rect_f(v1[0], v1[1], v2[0], v2[1]);
    }

    /// `glRectdv`.
    pub fn rect_dv(&mut self, v1: &[GLdouble; 2], v2: &[GLdouble; 2]) {
        self.rect_d(v1[0], v1[1], v2[0], v2[1]);
    }

    /// `glRectiv`.
    pub fn rect_iv(&mut self, v1: &[GLint; 2], v2: &[GLint; 2]) {
        self.rect_i(v1[0], v1[1], v2[0], v2[1]);
    }

    /// `glRectsv`.
    pub fn rect_sv(&mut self, v1: &[GLshort; 2], v2: &[GLshort; 2]) {
        self.rect_s(v1[0], v1[1], v2[0], v2[1]);
    }

    /// The queries of this module's state for `glGet*` ([`crate::query`]): `None` for a
    /// `pname` that is not one of them.
    pub(crate) fn pixel_query(&self, pname: GLenum) -> Option<PixelValue> {
        let p = &self.pixel;
        let t = &p.transfer;
        let r = &p.raster;
        let f = |v: &[f32]| PixelValue::Floats(v.iter().map(|&x| x as f64).collect());
        Some(match pname {
            gl::ZOOM_X => f(&[p.zoom[0]]),
            gl::ZOOM_Y => f(&[p.zoom[1]]),
            gl::MAP_COLOR => PixelValue::Bool(t.map_color),
            gl::MAP_STENCIL => PixelValue::Bool(t.map_stencil),
            gl::INDEX_SHIFT => PixelValue::Int(t.index_shift.into()),
            gl::INDEX_OFFSET => PixelValue::Int(t.index_offset.into()),
            gl::RED_SCALE => f(&[t.scale[0]]),
            gl::GREEN_SCALE => f(&[t.scale[1]]),
            gl::BLUE_SCALE => f(&[t.scale[2]]),
            gl::ALPHA_SCALE => f(&[t.scale[3]]),
            gl::RED_BIAS => f(&[t.bias[0]]),
            gl::GREEN_BIAS => f(&[t.bias[1]]),
            gl::BLUE_BIAS => f(&[t.bias[2]]),
            gl::ALPHA_BIAS => f(&[t.bias[3]]),
            gl::DEPTH_SCALE => f(&[t.depth_scale]),
            gl::DEPTH_BIAS => f(&[t.depth_bias]),
            gl::MAX_PIXEL_MAP_TABLE => PixelValue::Int(transfer::MAX_PIXEL_MAP_TABLE as i64),
            m if m.wrapping_sub(gl::PIXEL_MAP_I_TO_I_SIZE) < 10 => {
                let i = (m - gl::PIXEL_MAP_I_TO_I_SIZE) as usize;
                PixelValue::Int(p.maps.tables[i].len() as i64)
            }
            gl::CURRENT_RASTER_POSITION => f(&r.window),
            gl::CURRENT_RASTER_POSITION_VALID => PixelValue::Bool(r.valid),
            gl::CURRENT_RASTER_DISTANCE => f(&[r.distance]),
            gl::CURRENT_RASTER_COLOR => PixelValue::Color(r.color.map(f64::from).to_vec()),
            gl::CURRENT_RASTER_SECONDARY_COLOR => {
                PixelValue::Color(r.secondary.map(f64::from).to_vec())
            }
            gl::CURRENT_RASTER_INDEX => f(&[1.0]),
            gl::CURRENT_RASTER_TEXTURE_COORDS => {
                let u = self.textures.active_unit();
                f(r.tex_coords.get(u).unwrap_or(&[0.0, 0.0, 0.0, 1.0]))
            }
            gl::ACCUM_RED_BITS
            | gl::ACCUM_GREEN_BITS
            | gl::ACCUM_BLUE_BITS
            | gl::ACCUM_ALPHA_BITS => PixelValue::Int(p.accum.bits.into()),
            gl::NUM_COMPRESSED_TEXTURE_FORMATS => PixelValue::Int(0),
            gl::COMPRESSED_TEXTURE_FORMATS => PixelValue::Floats(Vec::new()),
            gl::ACCUM_CLEAR_VALUE => PixelValue::Color(p.accum.clear.map(f64::from).to_vec()),
            _ => return None,
        })
    }
}

/// A value of [`Context::pixel_query`], in the query module's categories.
pub(crate) enum PixelValue {
    /// A boolean.
    Bool(bool),
    /// An integer.
    Int(i64),
    /// Floats (converted to integers by rounding).
    Floats(Vec<f64>),
    /// Colours (mapped to the full integer range by `glGetIntegerv`).
    Color(Vec<f64>),
}

/// Records `e` for a `Result` of a GL call's body.
pub(crate) fn record_result(ctx: &mut Context, r: Result<(), GlError>) {
    if let Err(e) = r {
        ctx.record(e);
    }
}
