//! Framebuffer and renderbuffer objects (`ARB_framebuffer_object` on OpenGL 2.1): names,
//! bindings, renderbuffer storage, attachments, completeness, the draw and read buffers,
//! `glBlitFramebuffer`, and the render target a draw, clear or read uses.
//!
//! **Where pixels live.** Every attachable image has a *home*: a renderbuffer's own
//! `tessera_raster::Framebuffer` (one colour buffer, or depth and/or stencil), or a texture
//! image's f32 texels. The rasterizer draws into one `Framebuffer` holding all the buffers
//! of a draw, so each framebuffer object keeps a *shadow*: a `Framebuffer` assembled from
//! copies of its attached images, built when the object is first drawn, cleared, read or
//! blitted, and reused for every later operation as long as its attachments, its draw
//! buffers and the images' contents (a generation count per home) are unchanged. Rendering
//! marks the shadow dirty; a dirty shadow is copied back into the homes (*flushed*) only
//! when something else needs them: a draw that samples (textures attached to a dirty
//! object other than the draw framebuffer are flushed before the draw binds its samplers),
//! a texture call on any texture (`glTexImage*`, `glTexSubImage*`, `glGenerateMipmap`),
//! another framebuffer object sharing one of its images, a change of its attachments, or
//! its deletion. A shadow map drawn with many draws is thus copied into its texture once,
//! at the first draw that samples it. Measured on the 2-core development machine: 400 small
//! draws into a 1024x1024 RGBA8 + depth-stencil renderbuffer object take the time they take
//! on a surface of that size (within the noise, ~1 %); the flush of a 1024x1024 depth
//! texture takes about 2 ms (and the sampler's conversion of the changed texture, in
//! `crate::texture`, 2-4 ms more); the first build of a shadow costs the copy plus the page
//! faults of first touching its memory (about 25 ms for 1024x1024 RGBA8 + depth-stencil).
//! The memory cost is a second copy of every attached image.
//!
//! **Formats.** Colour images are stored in the shadow as RGBA8 (8-bit formats) or RGBA32F
//! (16-bit, half and float formats, quantised to the format when flushed to their home);
//! depth as 24-bit fixed point (`DEPTH_COMPONENT`, 16, 24 and 32: `GL_*_DEPTH_SIZE` says 24)
//! or f32 (`DEPTH_COMPONENT32F`, `DEPTH32F_STENCIL8`); stencil as 8 bits. Colour buffers
//! without alpha keep alpha 1: their alpha is masked from clears, and from draws when no
//! drawn buffer has alpha.
//!
//! **Multisampling.** `GL_MAX_SAMPLES` is 4, as llvmpipe's: a request for 1 to 4 samples
//! gets 4 (the spec lets an implementation round up to a count it supports, and Mesa on
//! llvmpipe does the same), at the standard positions of [`SAMPLE_POSITIONS`]. A
//! multisample renderbuffer keeps one `Framebuffer` per sample (a *plane*), and so does the
//! shadow of a framebuffer object with multisample attachments (all of its images then have
//! 4 samples: textures have none, and different counts are
//! `GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE`). A draw into it runs the rasterizer once per
//! plane, with window coordinates shifted so that pixel centres fall on that sample's
//! position (`tessera_raster::RasterState::window_offset`): coverage, depth, stencil,
//! blending and every interpolated value are per sample, as GL 2.1 section 3.2.1 allows
//! (colour may be evaluated at each sample). Vertices are shaded again for each plane and
//! every fragment costs four kernel runs: a draw costs four single-sample draws
//! (docs/engine.md has the measurement). `GL_MULTISAMPLE` off puts every sample at the
//! pixel centre; `GL_SAMPLE_COVERAGE` leaves out the planes its mask clears;
//! `GL_SAMPLE_ALPHA_TO_COVERAGE` and `_TO_ONE` act in the rasterizer's fragment stage
//! (`tessera_raster::RasterState::alpha_to_coverage`). A blit from a multisample read
//! framebuffer resolves: colour is the average of the samples, depth and stencil sample 0's.
//!
//! **Departures.** Deleting a renderbuffer or texture detaches it from every framebuffer
//! object, not only the bound ones (GL keeps the image alive in the others).

use std::collections::HashMap;
use std::sync::Arc;

use tessera_raster::framebuffer::{depth_to_d24, unorm8, D24_MAX};
use tessera_raster::limits::{MAX_DRAW_BUFFERS, MAX_TARGET_SIZE};
use tessera_raster::pipeline_state::Rect;
use tessera_raster::{
    ColorFormat, ColorPixels, ColorPixelsMut, DepthFormat, DepthPixels, DepthPixelsMut, Framebuffer,
};

use crate::context::Context;
use crate::error::{GlError, GlResult};
use crate::gl::{self, GLbitfield, GLenum, GLint, GLsizei, GLuint};
use crate::lists::compiled;
use crate::texture::format::{BaseFormat, Storage};
use crate::texture::object::{TexImage, TexTarget, TextureObject};
use crate::texture::{MAX_3D_TEXTURE_SIZE, MAX_CUBE_MAP_TEXTURE_SIZE, MAX_TEXTURE_SIZE};

/// `GL_MAX_COLOR_ATTACHMENTS` (and `GL_MAX_DRAW_BUFFERS`): the rasterizer's colour buffers.
pub const MAX_COLOR_ATTACHMENTS: u32 = MAX_DRAW_BUFFERS as u32;
/// `GL_MAX_RENDERBUFFER_SIZE`: the rasterizer's largest target.
pub const MAX_RENDERBUFFER_SIZE: u32 = MAX_TARGET_SIZE;
/// `GL_MAX_SAMPLES`, and the sample count of every multisample image (see the module
/// documentation).
pub const MAX_SAMPLES: u32 = 4;

/// Where the samples of a 4x pixel are, from its lower left corner in pixels: the standard
/// pattern of Direct3D and llvmpipe. Multiples of 1/8, so exact on the rasterizer's
/// sub-pixel grid.
pub const SAMPLE_POSITIONS: [[f32; 2]; MAX_SAMPLES as usize] = [
    [0.375, 0.125],
    [0.875, 0.375],
    [0.125, 0.625],
    [0.625, 0.875],
];

/// The sample count a renderbuffer asked for `requested` samples gets: 0 stays
/// single-sample, anything up to [`MAX_SAMPLES`] is rounded up to the one count supported.
fn supported_samples(requested: u32) -> u32 {
    if requested == 0 {
        0
    } else {
        MAX_SAMPLES
    }
}

const COLORS: usize = MAX_DRAW_BUFFERS;
/// Attachment point indices after the colour attachments.
const DEPTH: usize = COLORS;
const STENCIL: usize = COLORS + 1;
const POINTS: usize = COLORS + 2;

/// An attached image.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Image {
    Renderbuffer(GLuint),
    Texture {
        name: GLuint,
        /// The `textarget` of the attach call (`GL_TEXTURE_2D`, a cube face, ...).
        textarget: GLenum,
        face: usize,
        level: usize,
        layer: u32,
    },
}

impl Image {
    /// The same image (the texture target is a property of the object, not of the image).
    fn same(&self, other: &Image) -> bool {
        match (self, other) {
            (Image::Renderbuffer(a), Image::Renderbuffer(b)) => a == b,
            (
                Image::Texture {
                    name: a,
                    face: fa,
                    level: la,
                    layer: ya,
                    ..
                },
                Image::Texture {
                    name: b,
                    face: fb,
                    level: lb,
                    layer: yb,
                    ..
                },
            ) => (a, fa, la, ya) == (b, fb, lb, yb),
            _ => false,
        }
    }
}

/// What an image holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Color { base: BaseFormat, storage: Storage },
    Depth { format: DepthFormat, stencil: bool },
    Stencil,
}

impl Kind {
    fn has_alpha(self) -> bool {
        matches!(
            self,
            Kind::Color {
                base: BaseFormat::Rgba
                    | BaseFormat::Alpha
                    | BaseFormat::LuminanceAlpha
                    | BaseFormat::Intensity,
                ..
            }
        )
    }

    fn color_format(self) -> ColorFormat {
        match self {
            Kind::Color {
                storage: Storage::Unorm8,
                ..
            } => ColorFormat::Rgba8,
            _ => ColorFormat::Rgba32f,
        }
    }

    fn depth_format(self) -> Option<DepthFormat> {
        match self {
            Kind::Depth { format, .. } => Some(format),
            _ => None,
        }
    }

    fn has_stencil(self) -> bool {
        matches!(self, Kind::Stencil | Kind::Depth { stencil: true, .. })
    }

    /// `GL_*_RED/GREEN/BLUE/ALPHA/DEPTH/STENCIL_SIZE` of what is stored.
    fn bits(self) -> [GLint; 6] {
        match self {
            Kind::Color { base, storage } => {
                let b = storage.bits();
                let (rgb, a) = match base {
                    BaseFormat::Rgb => (b, 0),
                    BaseFormat::Alpha => (0, b),
                    _ => (b, if self.has_alpha() { b } else { 0 }),
                };
                [rgb, rgb, rgb, a, 0, 0]
            }
            Kind::Depth { format, stencil } => [
                0,
                0,
                0,
                0,
                if format == DepthFormat::D24 { 24 } else { 32 },
                if stencil { 8 } else { 0 },
            ],
            Kind::Stencil => [0, 0, 0, 0, 0, 8],
        }
    }

    fn component_type(self) -> GLenum {
        match self {
            Kind::Color {
                storage: Storage::Float16 | Storage::Float32,
                ..
            }
            | Kind::Depth {
                format: DepthFormat::F32,
                ..
            } => gl::FLOAT,
            Kind::Stencil => gl::UNSIGNED_INT,
            _ => gl::UNSIGNED_NORMALIZED,
        }
    }
}

/// A renderbuffer object.
#[derive(Debug)]
struct Renderbuffer {
    internal_format: GLenum,
    samples: u32,
    /// `None` before `glRenderbufferStorage` (or after storage of size 0).
    kind: Option<Kind>,
    width: u32,
    height: u32,
    /// One plane per sample (one for a single-sample renderbuffer); empty without storage.
    store: Vec<Framebuffer>,
    generation: u64,
}

impl Default for Renderbuffer {
    fn default() -> Self {
        Self {
            internal_format: gl::RGBA,
            samples: 0,
            kind: None,
            width: 0,
            height: 0,
            store: Vec::new(),
            generation: 0,
        }
    }
}

/// The renderbuffer storage of an internal format, `None` if it is not renderable.
fn renderbuffer_kind(internal: GLenum) -> Option<Kind> {
    use BaseFormat::{Rgb, Rgba};
    let color = |base, storage| Some(Kind::Color { base, storage });
    let depth = |format, stencil| Some(Kind::Depth { format, stencil });
    match internal {
        gl::RGB | gl::R3_G3_B2 | gl::RGB4 | gl::RGB5 | gl::RGB565 | gl::RGB8 => {
            color(Rgb, Storage::Unorm8)
        }
        gl::RGB10 | gl::RGB12 | gl::RGB16 => color(Rgb, Storage::Unorm16),
        gl::RGBA | gl::RGBA2 | gl::RGBA4 | gl::RGB5_A1 | gl::RGBA8 => color(Rgba, Storage::Unorm8),
        gl::RGB10_A2 | gl::RGBA12 | gl::RGBA16 => color(Rgba, Storage::Unorm16),
        gl::RGBA16F => color(Rgba, Storage::Float16),
        gl::RGB16F => color(Rgb, Storage::Float16),
        gl::RGBA32F => color(Rgba, Storage::Float32),
        gl::RGB32F => color(Rgb, Storage::Float32),
        gl::DEPTH_COMPONENT
        | gl::DEPTH_COMPONENT16
        | gl::DEPTH_COMPONENT24
        | gl::DEPTH_COMPONENT32 => depth(DepthFormat::D24, false),
        gl::DEPTH_COMPONENT32F => depth(DepthFormat::F32, false),
        gl::DEPTH_STENCIL | gl::DEPTH24_STENCIL8 => depth(DepthFormat::D24, true),
        gl::DEPTH32F_STENCIL8 => depth(DepthFormat::F32, true),
        gl::STENCIL_INDEX
        | gl::STENCIL_INDEX1
        | gl::STENCIL_INDEX4
        | gl::STENCIL_INDEX8
        | gl::STENCIL_INDEX16 => Some(Kind::Stencil),
        _ => None,
    }
}

/// An attached image's size, contents and generation.
#[derive(Clone, Copy, Debug, PartialEq)]
struct ImageInfo {
    width: u32,
    height: u32,
    kind: Kind,
    samples: u32,
    generation: u64,
}

/// What a shadow was built from.
#[derive(Clone, Debug, PartialEq)]
struct Key {
    images: [Option<(Image, ImageInfo)>; POINTS],
    draw_buffers: [GLenum; COLORS],
}

/// A framebuffer object's render target (see the module documentation).
#[derive(Debug)]
struct Shadow {
    /// `None` while a draw or clear holds it. Sample 0 of a multisample object.
    fb: Option<Framebuffer>,
    /// Samples 1.. of a multisample object (empty otherwise), held with `fb`.
    more: Vec<Framebuffer>,
    /// Colour buffer `i` of `fb` holds colour attachment `colors[i]` (`None`: a placeholder
    /// for a draw buffer `GL_NONE` before a used one).
    colors: Vec<Option<usize>>,
    /// Whether colour buffer `i` has alpha.
    alpha: Vec<bool>,
    key: Key,
    dirty: bool,
}

/// A framebuffer object.
#[derive(Debug)]
struct FramebufferObject {
    attachments: [Option<Image>; POINTS],
    draw_buffers: [GLenum; COLORS],
    read_buffer: GLenum,
    shadow: Option<Shadow>,
}

impl Default for FramebufferObject {
    fn default() -> Self {
        let mut draw_buffers = [gl::NONE; COLORS];
        draw_buffers[0] = gl::COLOR_ATTACHMENT0;
        Self {
            attachments: [None; POINTS],
            draw_buffers,
            read_buffer: gl::COLOR_ATTACHMENT0,
            shadow: None,
        }
    }
}

/// Framebuffer and renderbuffer objects and bindings.
#[derive(Debug)]
pub(crate) struct Fbos {
    /// `None`: a name from `glGenFramebuffers` not yet bound.
    framebuffers: HashMap<GLuint, Option<FramebufferObject>>,
    renderbuffers: HashMap<GLuint, Option<Renderbuffer>>,
    next_framebuffer: GLuint,
    next_renderbuffer: GLuint,
    draw: GLuint,
    read: GLuint,
    renderbuffer: GLuint,
    /// The default framebuffer's draw and read buffer (`GL_FRONT` or `GL_NONE`: the surface
    /// is single-buffered, as an OSMesa buffer is).
    default_draw: GLenum,
    default_read: GLenum,
    /// For the draw in flight (set by [`Context::take_draw_target`]): the colour buffers it
    /// writes, whether any has alpha, and whether any stores floats
    /// ([`Context::draw_color_is_float`], which cannot look once the target is taken).
    pub(crate) draw_mask: u32,
    pub(crate) alpha_writes: bool,
    pub(crate) draw_float: bool,
}

impl Default for Fbos {
    fn default() -> Self {
        Self {
            framebuffers: HashMap::new(),
            renderbuffers: HashMap::new(),
            next_framebuffer: 1,
            next_renderbuffer: 1,
            draw: 0,
            read: 0,
            renderbuffer: 0,
            default_draw: gl::FRONT,
            default_read: gl::FRONT,
            draw_mask: 1,
            alpha_writes: true,
            draw_float: false,
        }
    }
}

/// The framebuffer a draw or clear writes, taken from its owner for the operation.
pub(crate) struct DrawTarget {
    /// The framebuffer, or sample 0 of a multisample one.
    pub fb: Framebuffer,
    /// Samples 1.. of a multisample framebuffer (empty otherwise).
    pub more: Vec<Framebuffer>,
    /// The window offset of each plane's pass (`0.5 - `[`SAMPLE_POSITIONS`]; zero for a
    /// single-sample framebuffer or with `GL_MULTISAMPLE` off). An array, so that a
    /// single-sample draw allocates nothing for it.
    pub offsets: [[f32; 2]; MAX_SAMPLES as usize],
    /// Bit `s`: plane `s` is drawn (`GL_SAMPLE_COVERAGE`'s mask; all ones otherwise).
    pub coverage: u32,
    /// `GL_SAMPLE_ALPHA_TO_COVERAGE` applies (on, into a multisample framebuffer with
    /// `GL_MULTISAMPLE` on).
    pub alpha_to_coverage: bool,
    /// `GL_SAMPLE_ALPHA_TO_ONE` applies, as `alpha_to_coverage`.
    pub alpha_to_one: bool,
    /// 0: the surface.
    fbo: GLuint,
    /// Colour buffers written (bit `i`: buffer `i` of `fb`).
    pub mask: u32,
    /// Whether colour buffer `i` has alpha.
    pub alpha: [bool; COLORS],
}

impl DrawTarget {
    /// Every plane: the framebuffer, then its other samples.
    pub fn planes_mut(&mut self) -> impl Iterator<Item = &mut Framebuffer> {
        std::iter::once(&mut self.fb).chain(self.more.iter_mut())
    }

    /// Whether the framebuffer has more than one sample.
    pub fn multisample(&self) -> bool {
        !self.more.is_empty()
    }
}

fn gen_names<T>(map: &mut HashMap<GLuint, Option<T>>, next: &mut GLuint, n: usize) -> Vec<GLuint> {
    let mut names = Vec::with_capacity(n);
    for _ in 0..n {
        while *next == 0 || map.contains_key(next) {
            *next = next.wrapping_add(1);
        }
        map.insert(*next, None);
        names.push(*next);
        *next = next.wrapping_add(1);
    }
    names
}

/// The attachment point of `attachment` (`GL_DEPTH_STENCIL_ATTACHMENT` is two, handled by
/// the callers). `INVALID_OPERATION` for a colour attachment beyond the limit, as Mesa.
fn attachment_point(attachment: GLenum) -> GlResult<usize> {
    match attachment {
        gl::COLOR_ATTACHMENT0..=gl::COLOR_ATTACHMENT15 => {
            let i = (attachment - gl::COLOR_ATTACHMENT0) as usize;
            if i < COLORS {
                Ok(i)
            } else {
                Err(GlError::InvalidOperation)
            }
        }
        gl::DEPTH_ATTACHMENT => Ok(DEPTH),
        gl::STENCIL_ATTACHMENT => Ok(STENCIL),
        _ => Err(GlError::InvalidEnum),
    }
}

fn points(attachment: GLenum) -> GlResult<Vec<usize>> {
    if attachment == gl::DEPTH_STENCIL_ATTACHMENT {
        Ok(vec![DEPTH, STENCIL])
    } else {
        attachment_point(attachment).map(|p| vec![p])
    }
}

/// The colour attachment a draw or read buffer names, for a framebuffer object.
fn color_buffer_index(buffer: GLenum) -> GlResult<Option<usize>> {
    match buffer {
        gl::NONE => Ok(None),
        gl::COLOR_ATTACHMENT0..=gl::COLOR_ATTACHMENT15 => attachment_point(buffer).map(Some),
        gl::FRONT
        | gl::BACK
        | gl::LEFT
        | gl::RIGHT
        | gl::FRONT_AND_BACK
        | gl::FRONT_LEFT
        | gl::FRONT_RIGHT
        | gl::BACK_LEFT
        | gl::BACK_RIGHT
        | gl::AUX0..=gl::AUX3 => Err(GlError::InvalidOperation),
        _ => Err(GlError::InvalidEnum),
    }
}

/// Whether a default-framebuffer buffer name exists on the single-buffered surface.
fn default_buffer(buffer: GLenum) -> GlResult<()> {
    match buffer {
        gl::NONE | gl::FRONT | gl::FRONT_LEFT | gl::LEFT | gl::FRONT_AND_BACK => Ok(()),
        gl::BACK
        | gl::RIGHT
        | gl::FRONT_RIGHT
        | gl::BACK_LEFT
        | gl::BACK_RIGHT
        | gl::AUX0..=gl::AUX3
        | gl::COLOR_ATTACHMENT0..=gl::COLOR_ATTACHMENT15 => Err(GlError::InvalidOperation),
        _ => Err(GlError::InvalidEnum),
    }
}

fn get_color(px: &ColorPixels, i: usize) -> [f32; 4] {
    match px {
        ColorPixels::Rgba8(p) => p[i].map(|c| f32::from(c) / 255.0),
        ColorPixels::Rgba32f(p) => p[i],
    }
}

fn put_color(px: &mut ColorPixelsMut, i: usize, v: [f32; 4]) {
    match px {
        ColorPixelsMut::Rgba8(p) => p[i] = v.map(unorm8),
        ColorPixelsMut::Rgba32f(p) => p[i] = v,
    }
}

/// A depth value in either representation.
#[derive(Clone, Copy)]
enum Depth {
    D24(u32),
    F32(f32),
}

fn get_depth(px: &DepthPixels, i: usize) -> Depth {
    match px {
        DepthPixels::D24(p) => Depth::D24(p[i]),
        DepthPixels::F32(p) => Depth::F32(p[i]),
    }
}

fn depth_f32(d: Depth) -> f32 {
    match d {
        Depth::D24(v) => (f64::from(v) / f64::from(D24_MAX)) as f32,
        Depth::F32(v) => v,
    }
}

fn put_depth(px: &mut DepthPixelsMut, i: usize, d: Depth) {
    match (px, d) {
        (DepthPixelsMut::D24(p), Depth::D24(v)) => p[i] = v,
        (DepthPixelsMut::D24(p), Depth::F32(v)) => p[i] = depth_to_d24(v),
        (DepthPixelsMut::F32(p), d) => p[i] = depth_f32(d),
    }
}

/// A rendered colour as its home stores it: quantised to the format, expanded as a lookup
/// of the base format sees it (GL 2.1 table 3.20; luminance and intensity take red).
fn stored_color(base: BaseFormat, storage: Storage, v: [f32; 4]) -> [f32; 4] {
    let [r, g, b, a] = v.map(|c| storage.quantize(c));
    match base {
        BaseFormat::Rgb => [r, g, b, 1.0],
        BaseFormat::Alpha => [0.0, 0.0, 0.0, a],
        BaseFormat::Luminance => [r, r, r, 1.0],
        BaseFormat::LuminanceAlpha => [r, r, r, a],
        BaseFormat::Intensity => [r, r, r, r],
        BaseFormat::Rgba | BaseFormat::Depth => [r, g, b, a],
    }
}

/// Copies the first `w` pixels of the first `h` rows between images `sw` and `dw` wide.
fn copy_rows<T: Copy>(dst: &mut [T], dw: usize, src: &[T], sw: usize, (w, h): (usize, usize)) {
    for y in 0..h {
        if let (Some(d), Some(s)) = (dst.get_mut(y * dw..y * dw + w), src.get(y * sw..y * sw + w)) {
            d.copy_from_slice(s);
        }
    }
}

/// Whether a depth texture image is `GL_DEPTH_STENCIL` (its texels keep the stencil index
/// in A).
fn packed_depth_stencil(img: &TexImage) -> bool {
    matches!(
        img.internal_format,
        gl::DEPTH_STENCIL | gl::DEPTH24_STENCIL8
    )
}

/// The largest level of a texture target.
fn max_level(target: TexTarget) -> usize {
    let size = match target {
        TexTarget::D1 | TexTarget::D2 => MAX_TEXTURE_SIZE,
        TexTarget::D3 => MAX_3D_TEXTURE_SIZE,
        TexTarget::Cube => MAX_CUBE_MAP_TEXTURE_SIZE,
        TexTarget::Rect => return 0,
    };
    size.ilog2() as usize
}

impl Context {
    // ---- names and bindings ----------------------------------------------------------

    /// `glGenFramebuffers`: `n` unused names (the objects are created when first bound).
    /// Negative `n` is `GL_INVALID_VALUE`.
    pub fn gen_framebuffers(&mut self, n: GLsizei) -> Vec<GLuint> {
        if n < 0 {
            self.record(GlError::InvalidValue);
            return Vec::new();
        }
        let f = &mut self.fbo;
        gen_names(&mut f.framebuffers, &mut f.next_framebuffer, n as usize)
    }

    /// `glGenRenderbuffers`, as [`Context::gen_framebuffers`].
    pub fn gen_renderbuffers(&mut self, n: GLsizei) -> Vec<GLuint> {
        if n < 0 {
            self.record(GlError::InvalidValue);
            return Vec::new();
        }
        let f = &mut self.fbo;
        gen_names(&mut f.renderbuffers, &mut f.next_renderbuffer, n as usize)
    }

    /// `glIsFramebuffer`: true for a name that has been bound and not deleted.
    pub fn is_framebuffer(&self, name: GLuint) -> bool {
        matches!(self.fbo.framebuffers.get(&name), Some(Some(_)))
    }

    /// `glIsRenderbuffer`: true for a name that has been bound and not deleted.
    pub fn is_renderbuffer(&self, name: GLuint) -> bool {
        matches!(self.fbo.renderbuffers.get(&name), Some(Some(_)))
    }

    /// `glBindFramebuffer` with `GL_FRAMEBUFFER` (both bindings), `GL_DRAW_FRAMEBUFFER` or
    /// `GL_READ_FRAMEBUFFER`; 0 is the context's surface. A name not yet used creates the
    /// object (the compatibility profile allows names `glGenFramebuffers` did not return).
    /// Another target is `GL_INVALID_ENUM`.
    pub fn bind_framebuffer(&mut self, target: GLenum, name: GLuint) {
        if !self.check_outside_begin_end() {
            return;
        }
        let (draw, read) = match target {
            gl::FRAMEBUFFER => (true, true),
            gl::DRAW_FRAMEBUFFER => (true, false),
            gl::READ_FRAMEBUFFER => (false, true),
            _ => return self.record(GlError::InvalidEnum),
        };
        let f = &mut self.fbo;
        if name != 0 {
            let slot = f.framebuffers.entry(name).or_insert(None);
            if slot.is_none() {
                *slot = Some(FramebufferObject::default());
            }
        }
        if draw {
            f.draw = name;
        }
        if read {
            f.read = name;
        }
    }

    /// `glBindRenderbuffer` (`GL_RENDERBUFFER` only, else `GL_INVALID_ENUM`); creates the
    /// object for a new name.
    pub fn bind_renderbuffer(&mut self, target: GLenum, name: GLuint) {
        if !self.check_outside_begin_end() {
            return;
        }
        if target != gl::RENDERBUFFER {
            return self.record(GlError::InvalidEnum);
        }
        let f = &mut self.fbo;
        if name != 0 {
            let slot = f.renderbuffers.entry(name).or_insert(None);
            if slot.is_none() {
                *slot = Some(Renderbuffer::default());
            }
        }
        f.renderbuffer = name;
    }

    /// `glDeleteFramebuffers`: a bound object's binding reverts to 0; what was rendered
    /// into its attached textures is kept in them. Negative counts cannot occur (a slice).
    pub fn delete_framebuffers(&mut self, names: &[GLuint]) {
        if !self.check_outside_begin_end() {
            return;
        }
        for &name in names {
            if name == 0 {
                continue;
            }
            self.flush_shadow(name);
            let f = &mut self.fbo;
            if f.framebuffers.remove(&name).is_none() {
                continue;
            }
            if f.draw == name {
                f.draw = 0;
            }
            if f.read == name {
                f.read = 0;
            }
        }
    }

    /// `glDeleteRenderbuffers`: the binding reverts to 0 and the renderbuffer is detached
    /// from every framebuffer object (see the module documentation).
    pub fn delete_renderbuffers(&mut self, names: &[GLuint]) {
        if !self.check_outside_begin_end() {
            return;
        }
        for &name in names {
            if name == 0 {
                continue;
            }
            self.detach_everywhere(Image::Renderbuffer(name));
            let f = &mut self.fbo;
            if f.renderbuffers.remove(&name).is_some() && f.renderbuffer == name {
                f.renderbuffer = 0;
            }
        }
    }

    /// Detaches texture `name` from every framebuffer object (`glDeleteTextures`).
    pub(crate) fn detach_texture(&mut self, name: GLuint) {
        if name == 0 {
            return;
        }
        let users: Vec<GLuint> = self
            .fbo
            .framebuffers
            .iter()
            .filter_map(|(&n, o)| {
                let o = o.as_ref()?;
                o.attachments
                    .iter()
                    .flatten()
                    .any(|i| matches!(i, Image::Texture { name: t, .. } if *t == name))
                    .then_some(n)
            })
            .collect();
        for n in users {
            self.flush_shadow(n);
            if let Some(Some(o)) = self.fbo.framebuffers.get_mut(&n) {
                for a in o.attachments.iter_mut() {
                    if matches!(a, Some(Image::Texture { name: t, .. }) if *t == name) {
                        *a = None;
                    }
                }
            }
        }
    }

    fn detach_everywhere(&mut self, image: Image) {
        let users = self.users_of(&image, 0);
        for n in users {
            self.flush_shadow(n);
            if let Some(Some(o)) = self.fbo.framebuffers.get_mut(&n) {
                for a in o.attachments.iter_mut() {
                    if a.is_some_and(|a| a.same(&image)) {
                        *a = None;
                    }
                }
            }
        }
    }

    /// Framebuffer objects other than `except` with `image` attached or in their shadow.
    fn users_of(&self, image: &Image, except: GLuint) -> Vec<GLuint> {
        self.fbo
            .framebuffers
            .iter()
            .filter_map(|(&n, o)| {
                let o = o.as_ref()?;
                let attached = o.attachments.iter().flatten().any(|i| i.same(image));
                let shadowed = o
                    .shadow
                    .as_ref()
                    .is_some_and(|s| s.key.images.iter().flatten().any(|(i, _)| i.same(image)));
                (n != except && (attached || shadowed)).then_some(n)
            })
            .collect()
    }

    // ---- renderbuffer storage ----------------------------------------------------------

    /// `glRenderbufferStorage`: [`Context::renderbuffer_storage_multisample`] with 0
    /// samples.
    pub fn renderbuffer_storage(
        &mut self,
        target: GLenum,
        internal_format: GLenum,
        width: GLsizei,
        height: GLsizei,
    ) {
        self.renderbuffer_storage_multisample(target, 0, internal_format, width, height);
    }

    /// `glRenderbufferStorageMultisample`: storage of `internal_format` (a colour format of
    /// GL 2.1 or `ARB_texture_float`, `GL_DEPTH_COMPONENT*`, `GL_DEPTH_STENCIL`,
    /// `GL_DEPTH24_STENCIL8`, `GL_DEPTH32F_STENCIL8`, `GL_STENCIL_INDEX*`) for the bound
    /// renderbuffer, with undefined (here: zero, depth 0) contents. `samples` 1 to
    /// `GL_MAX_SAMPLES` gives 4 samples, 0 a single-sample image (see the module
    /// documentation). `GL_INVALID_ENUM` for another target or format, `GL_INVALID_VALUE`
    /// for sizes outside 0..=`GL_MAX_RENDERBUFFER_SIZE` or `samples` outside
    /// 0..=`GL_MAX_SAMPLES` (`ARB_framebuffer_object`'s error; GL 4.5, and so Mesa, says
    /// `GL_INVALID_OPERATION`), `GL_INVALID_OPERATION` with renderbuffer 0 bound.
    pub fn renderbuffer_storage_multisample(
        &mut self,
        target: GLenum,
        samples: GLsizei,
        internal_format: GLenum,
        width: GLsizei,
        height: GLsizei,
    ) {
        if !self.check_outside_begin_end() {
            return;
        }
        if let Err(e) =
            self.try_renderbuffer_storage(target, samples, internal_format, width, height)
        {
            self.record(e);
        }
    }

    fn try_renderbuffer_storage(
        &mut self,
        target: GLenum,
        samples: GLsizei,
        internal_format: GLenum,
        width: GLsizei,
        height: GLsizei,
    ) -> GlResult<()> {
        if target != gl::RENDERBUFFER {
            return Err(GlError::InvalidEnum);
        }
        let kind = renderbuffer_kind(internal_format).ok_or(GlError::InvalidEnum)?;
        let max = MAX_RENDERBUFFER_SIZE as GLsizei;
        if !(0..=max).contains(&width)
            || !(0..=max).contains(&height)
            || !(0..=MAX_SAMPLES as GLsizei).contains(&samples)
        {
            return Err(GlError::InvalidValue);
        }
        let name = self.fbo.renderbuffer;
        if name == 0 {
            return Err(GlError::InvalidOperation);
        }
        // Framebuffer objects holding the old image give their other images back first.
        for n in self.users_of(&Image::Renderbuffer(name), 0) {
            self.flush_shadow(n);
        }
        let (w, h) = (width as u32, height as u32);
        let samples = supported_samples(samples as u32);
        let mut store = Vec::new();
        if w != 0 && h != 0 {
            let (colors, depth, stencil) = match kind {
                Kind::Color { .. } => (vec![kind.color_format()], None, false),
                Kind::Depth { format, stencil } => (vec![], Some(format), stencil),
                Kind::Stencil => (vec![], None, true),
            };
            for _ in 0..samples.max(1) {
                let mut fb = Framebuffer::new(w, h, &colors, depth, stencil)
                    .map_err(|_| GlError::OutOfMemory)?;
                if !kind.has_alpha() {
                    fb.clear_color(0, [0.0, 0.0, 0.0, 1.0], [false, false, false, true], None);
                }
                store.push(fb);
            }
        }
        let Some(Some(rb)) = self.fbo.renderbuffers.get_mut(&name) else {
            return Err(GlError::InvalidOperation);
        };
        rb.internal_format = internal_format;
        rb.samples = samples;
        rb.kind = Some(kind);
        rb.width = w;
        rb.height = h;
        rb.store = store;
        rb.generation = rb.generation.wrapping_add(1);
        Ok(())
    }

    /// `glGetRenderbufferParameteriv` of the bound renderbuffer: `GL_RENDERBUFFER_WIDTH`,
    /// `_HEIGHT`, `_INTERNAL_FORMAT`, `_SAMPLES` and the component sizes of what is stored.
    /// `GL_INVALID_ENUM` for another target or parameter, `GL_INVALID_OPERATION` with 0
    /// bound; `None` on error.
    pub fn get_renderbuffer_parameter_iv(
        &mut self,
        target: GLenum,
        pname: GLenum,
    ) -> Option<GLint> {
        let r = (|| {
            if target != gl::RENDERBUFFER {
                return Err(GlError::InvalidEnum);
            }
            let Some(Some(rb)) = self.fbo.renderbuffers.get(&self.fbo.renderbuffer) else {
                return Err(GlError::InvalidOperation);
            };
            let bits = rb.kind.filter(|_| rb.width > 0).map_or([0; 6], Kind::bits);
            Ok(match pname {
                gl::RENDERBUFFER_WIDTH => rb.width as GLint,
                gl::RENDERBUFFER_HEIGHT => rb.height as GLint,
                gl::RENDERBUFFER_INTERNAL_FORMAT => rb.internal_format as GLint,
                gl::RENDERBUFFER_SAMPLES => rb.samples as GLint,
                gl::RENDERBUFFER_RED_SIZE => bits[0],
                gl::RENDERBUFFER_GREEN_SIZE => bits[1],
                gl::RENDERBUFFER_BLUE_SIZE => bits[2],
                gl::RENDERBUFFER_ALPHA_SIZE => bits[3],
                gl::RENDERBUFFER_DEPTH_SIZE => bits[4],
                gl::RENDERBUFFER_STENCIL_SIZE => bits[5],
                _ => return Err(GlError::InvalidEnum),
            })
        })();
        r.map_err(|e| self.record(e)).ok()
    }

    // ---- attachments --------------------------------------------------------------------

    /// The framebuffer object bound to `target` for an attach or query call:
    /// `GL_INVALID_ENUM` for a bad target, `GL_INVALID_OPERATION` for the default one.
    fn bound_object_name(&self, target: GLenum) -> GlResult<GLuint> {
        let name = self.binding_of(target)?;
        if name == 0 {
            return Err(GlError::InvalidOperation);
        }
        Ok(name)
    }

    fn binding_of(&self, target: GLenum) -> GlResult<GLuint> {
        match target {
            gl::FRAMEBUFFER | gl::DRAW_FRAMEBUFFER => Ok(self.fbo.draw),
            gl::READ_FRAMEBUFFER => Ok(self.fbo.read),
            _ => Err(GlError::InvalidEnum),
        }
    }

    fn attach(&mut self, target: GLenum, attachment: GLenum, image: Option<Image>) -> GlResult<()> {
        let name = self.bound_object_name(target)?;
        let pts = points(attachment)?;
        let Some(Some(o)) = self.fbo.framebuffers.get_mut(&name) else {
            return Err(GlError::InvalidOperation);
        };
        for p in pts {
            o.attachments[p] = image;
        }
        Ok(())
    }

    /// `glFramebufferRenderbuffer`: attaches renderbuffer `renderbuffer` (0 detaches) to
    /// `attachment` (`GL_COLOR_ATTACHMENTi`, `GL_DEPTH_ATTACHMENT`, `GL_STENCIL_ATTACHMENT`,
    /// `GL_DEPTH_STENCIL_ATTACHMENT`) of the framebuffer object bound to `target`.
    /// `GL_INVALID_ENUM` for a bad target, attachment or `renderbuffer_target`,
    /// `GL_INVALID_OPERATION` with framebuffer 0 bound, for a name that is no renderbuffer
    /// object, or a colour attachment at or beyond `GL_MAX_COLOR_ATTACHMENTS`.
    pub fn framebuffer_renderbuffer(
        &mut self,
        target: GLenum,
        attachment: GLenum,
        renderbuffer_target: GLenum,
        renderbuffer: GLuint,
    ) {
        if !self.check_outside_begin_end() {
            return;
        }
        let r = (|| {
            self.binding_of(target)?;
            if renderbuffer_target != gl::RENDERBUFFER {
                return Err(GlError::InvalidEnum);
            }
            if renderbuffer != 0 && !self.is_renderbuffer(renderbuffer) {
                return Err(GlError::InvalidOperation);
            }
            let image = (renderbuffer != 0).then_some(Image::Renderbuffer(renderbuffer));
            self.attach(target, attachment, image)
        })();
        if let Err(e) = r {
            self.record(e);
        }
    }

    /// `glFramebufferTexture1D`: `textarget` must be `GL_TEXTURE_1D`.
    pub fn framebuffer_texture_1d(
        &mut self,
        target: GLenum,
        attachment: GLenum,
        textarget: GLenum,
        texture: GLuint,
        level: GLint,
    ) {
        self.framebuffer_texture(1, target, attachment, textarget, texture, level, 0);
    }

    /// `glFramebufferTexture2D`: `textarget` is `GL_TEXTURE_2D`, `GL_TEXTURE_RECTANGLE` or a
    /// cube-map face.
    pub fn framebuffer_texture_2d(
        &mut self,
        target: GLenum,
        attachment: GLenum,
        textarget: GLenum,
        texture: GLuint,
        level: GLint,
    ) {
        self.framebuffer_texture(2, target, attachment, textarget, texture, level, 0);
    }

    /// `glFramebufferTexture3D`: slice `zoffset` of level `level` of a 3D texture.
    pub fn framebuffer_texture_3d(
        &mut self,
        target: GLenum,
        attachment: GLenum,
        textarget: GLenum,
        texture: GLuint,
        level: GLint,
        zoffset: GLint,
    ) {
        self.framebuffer_texture(3, target, attachment, textarget, texture, level, zoffset);
    }

    /// `glFramebufferTextureLayer`: as [`Context::framebuffer_texture_3d`], the texture's
    /// own target (3D, the only layered target of GL 2.1; another is
    /// `GL_INVALID_OPERATION`).
    pub fn framebuffer_texture_layer(
        &mut self,
        target: GLenum,
        attachment: GLenum,
        texture: GLuint,
        level: GLint,
        layer: GLint,
    ) {
        if !self.check_outside_begin_end() {
            return;
        }
        if texture != 0 {
            let t = self.texture_object(texture).and_then(|t| t.target);
            if t != Some(TexTarget::D3) {
                // A texture that does not exist or is not 3D.
                let e = if self.binding_of(target).is_err() {
                    GlError::InvalidEnum
                } else {
                    GlError::InvalidOperation
                };
                return self.record(e);
            }
        }
        self.framebuffer_texture(0, target, attachment, gl::TEXTURE_3D, texture, level, layer);
    }

    /// The common path of the `glFramebufferTexture*` calls; `dims` 0 is
    /// `glFramebufferTextureLayer`. Errors as ARB_framebuffer_object names them: a bad
    /// target, attachment or `textarget` for the call `GL_INVALID_ENUM`; framebuffer 0
    /// bound, a name that is no texture, or a texture whose target is not `textarget`'s
    /// `GL_INVALID_OPERATION`; a level outside the target's range, or a layer outside
    /// 0..`GL_MAX_3D_TEXTURE_SIZE`, `GL_INVALID_VALUE`. Texture 0 detaches.
    #[allow(clippy::too_many_arguments)]
    fn framebuffer_texture(
        &mut self,
        dims: u8,
        target: GLenum,
        attachment: GLenum,
        textarget: GLenum,
        texture: GLuint,
        level: GLint,
        layer: GLint,
    ) {
        if dims != 0 && !self.check_outside_begin_end() {
            return;
        }
        let r = (|| {
            self.binding_of(target)?;
            if texture == 0 {
                return self.attach(target, attachment, None);
            }
            let (tex_target, face) = match textarget {
                gl::TEXTURE_CUBE_MAP_POSITIVE_X..=gl::TEXTURE_CUBE_MAP_NEGATIVE_Z => (
                    TexTarget::Cube,
                    (textarget - gl::TEXTURE_CUBE_MAP_POSITIVE_X) as usize,
                ),
                gl::TEXTURE_1D => (TexTarget::D1, 0),
                gl::TEXTURE_2D => (TexTarget::D2, 0),
                gl::TEXTURE_RECTANGLE => (TexTarget::Rect, 0),
                gl::TEXTURE_3D => (TexTarget::D3, 0),
                _ => return Err(GlError::InvalidEnum),
            };
            let fits = match dims {
                1 => tex_target == TexTarget::D1,
                2 => matches!(
                    tex_target,
                    TexTarget::D2 | TexTarget::Rect | TexTarget::Cube
                ),
                _ => tex_target == TexTarget::D3,
            };
            if !fits {
                return Err(GlError::InvalidEnum);
            }
            let obj = self
                .texture_object(texture)
                .ok_or(GlError::InvalidOperation)?;
            if obj.target != Some(tex_target) {
                return Err(GlError::InvalidOperation);
            }
            let level = usize::try_from(level)
                .ok()
                .filter(|&l| l <= max_level(tex_target))
                .ok_or(GlError::InvalidValue)?;
            let layer = u32::try_from(layer)
                .ok()
                .filter(|&z| tex_target != TexTarget::D3 || z < MAX_3D_TEXTURE_SIZE)
                .ok_or(GlError::InvalidValue)?;
            let image = Image::Texture {
                name: texture,
                textarget,
                face,
                level,
                layer: if tex_target == TexTarget::D3 {
                    layer
                } else {
                    0
                },
            };
            self.attach(target, attachment, Some(image))
        })();
        if let Err(e) = r {
            self.record(e);
        }
    }

    /// The size, contents and generation of an attached image; `None` for a missing image
    /// (a renderbuffer without storage, a texture level without an image, a layer beyond
    /// the depth, a deleted object).
    fn image_info(&self, image: &Image) -> Option<ImageInfo> {
        match *image {
            Image::Renderbuffer(n) => {
                let rb = self.fbo.renderbuffers.get(&n)?.as_ref()?;
                rb.store.first()?;
                Some(ImageInfo {
                    width: rb.width,
                    height: rb.height,
                    kind: rb.kind?,
                    samples: rb.samples,
                    generation: rb.generation,
                })
            }
            Image::Texture {
                name,
                face,
                level,
                layer,
                ..
            } => {
                let obj = self.texture_object(name)?;
                let img = obj.image(face, level)?;
                if img.width == 0 || img.height == 0 || layer >= img.depth {
                    return None;
                }
                let kind = match img.base {
                    BaseFormat::Depth => Kind::Depth {
                        format: DepthFormat::D24,
                        stencil: packed_depth_stencil(img),
                    },
                    base => Kind::Color {
                        base,
                        storage: img.storage,
                    },
                };
                Some(ImageInfo {
                    width: img.width,
                    height: img.height,
                    kind,
                    samples: 0,
                    generation: obj.generation,
                })
            }
        }
    }

    // ---- completeness -------------------------------------------------------------------

    /// The status of framebuffer object `name` (section 4.4.4 of ARB_framebuffer_object).
    fn status_of(&self, name: GLuint) -> GLenum {
        let Some(Some(o)) = self.fbo.framebuffers.get(&name) else {
            return gl::FRAMEBUFFER_UNDEFINED;
        };
        let mut any = false;
        let mut samples = None;
        for (p, a) in o.attachments.iter().enumerate() {
            let Some(a) = a else { continue };
            any = true;
            let Some(info) = self.image_info(a) else {
                return gl::FRAMEBUFFER_INCOMPLETE_ATTACHMENT;
            };
            let renderable = match p {
                DEPTH => info.kind.depth_format().is_some(),
                STENCIL => info.kind.has_stencil(),
                _ => matches!(info.kind, Kind::Color { .. }),
            };
            if !renderable {
                return gl::FRAMEBUFFER_INCOMPLETE_ATTACHMENT;
            }
            if *samples.get_or_insert(info.samples) != info.samples {
                return gl::FRAMEBUFFER_INCOMPLETE_MULTISAMPLE;
            }
        }
        if !any {
            return gl::FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT;
        }
        let missing =
            |b: GLenum| matches!(color_buffer_index(b), Ok(Some(i)) if o.attachments[i].is_none());
        if o.draw_buffers.iter().any(|&b| missing(b)) {
            return gl::FRAMEBUFFER_INCOMPLETE_DRAW_BUFFER;
        }
        if missing(o.read_buffer) {
            return gl::FRAMEBUFFER_INCOMPLETE_READ_BUFFER;
        }
        gl::FRAMEBUFFER_COMPLETE
    }

    /// `glCheckFramebufferStatus`: `GL_FRAMEBUFFER_COMPLETE` or the first rule the
    /// framebuffer bound to `target` breaks (`GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT`,
    /// `_MISSING_ATTACHMENT`, `_MULTISAMPLE`, `_DRAW_BUFFER`, `_READ_BUFFER`); the default
    /// framebuffer is complete, or `GL_FRAMEBUFFER_UNDEFINED` for a context without a
    /// surface. A bad target is `GL_INVALID_ENUM` and returns 0.
    pub fn check_framebuffer_status(&mut self, target: GLenum) -> GLenum {
        if !self.check_outside_begin_end() {
            return 0;
        }
        match self.binding_of(target) {
            Ok(0) if self.output.fb.is_some() => gl::FRAMEBUFFER_COMPLETE,
            Ok(0) => gl::FRAMEBUFFER_UNDEFINED,
            Ok(n) => self.status_of(n),
            Err(e) => {
                self.record(e);
                0
            }
        }
    }

    /// `glGetFramebufferAttachmentParameteriv`. For a framebuffer object:
    /// `GL_FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE` (`GL_NONE`, `GL_RENDERBUFFER`, `GL_TEXTURE`),
    /// `_OBJECT_NAME`, `_TEXTURE_LEVEL`, `_TEXTURE_CUBE_MAP_FACE`, `_TEXTURE_LAYER`, the
    /// component sizes, `_COMPONENT_TYPE` and `_COLOR_ENCODING` (`GL_LINEAR`); only the type
    /// and name for an empty attachment (others `GL_INVALID_ENUM`), and
    /// `GL_DEPTH_STENCIL_ATTACHMENT` only when one image is attached to both
    /// (`GL_INVALID_OPERATION`). For the default framebuffer (`GL_FRONT_LEFT`, `GL_FRONT`,
    /// `GL_DEPTH`, `GL_STENCIL`): `GL_FRAMEBUFFER_DEFAULT` or `GL_NONE` and the sizes.
    /// `None` on error.
    pub fn get_framebuffer_attachment_parameter_iv(
        &mut self,
        target: GLenum,
        attachment: GLenum,
        pname: GLenum,
    ) -> Option<GLint> {
        let r = self.try_attachment_parameter(target, attachment, pname);
        r.map_err(|e| self.record(e)).ok()
    }

    fn try_attachment_parameter(
        &self,
        target: GLenum,
        attachment: GLenum,
        pname: GLenum,
    ) -> GlResult<GLint> {
        let name = self.binding_of(target)?;
        let sizes = |kind: Option<Kind>| -> GlResult<GLint> {
            let bits = kind.map_or([0; 6], Kind::bits);
            Ok(match pname {
                gl::FRAMEBUFFER_ATTACHMENT_RED_SIZE => bits[0],
                gl::FRAMEBUFFER_ATTACHMENT_GREEN_SIZE => bits[1],
                gl::FRAMEBUFFER_ATTACHMENT_BLUE_SIZE => bits[2],
                gl::FRAMEBUFFER_ATTACHMENT_ALPHA_SIZE => bits[3],
                gl::FRAMEBUFFER_ATTACHMENT_DEPTH_SIZE => bits[4],
                gl::FRAMEBUFFER_ATTACHMENT_STENCIL_SIZE => bits[5],
                gl::FRAMEBUFFER_ATTACHMENT_COMPONENT_TYPE => {
                    kind.map_or(gl::NONE, Kind::component_type) as GLint
                }
                gl::FRAMEBUFFER_ATTACHMENT_COLOR_ENCODING => gl::LINEAR as GLint,
                _ => return Err(GlError::InvalidEnum),
            })
        };
        if name == 0 {
            let fb = self.output.fb.as_ref();
            let kind = match attachment {
                gl::FRONT | gl::FRONT_LEFT => fb.map(|f| Kind::Color {
                    base: BaseFormat::Rgba,
                    storage: if f.color_formats().first() == Some(&ColorFormat::Rgba32f) {
                        Storage::Float32
                    } else {
                        Storage::Unorm8
                    },
                }),
                gl::DEPTH => fb.and_then(|f| f.depth_format()).map(|format| Kind::Depth {
                    format,
                    stencil: false,
                }),
                gl::STENCIL => fb.filter(|f| f.has_stencil()).map(|_| Kind::Stencil),
                gl::BACK | gl::BACK_LEFT | gl::FRONT_RIGHT | gl::BACK_RIGHT => None,
                _ => return Err(GlError::InvalidEnum),
            };
            return match pname {
                gl::FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE => Ok(if kind.is_some() {
                    gl::FRAMEBUFFER_DEFAULT as GLint
                } else {
                    gl::NONE as GLint
                }),
                gl::FRAMEBUFFER_ATTACHMENT_OBJECT_NAME if kind.is_none() => Ok(0),
                _ if kind.is_none() => Err(GlError::InvalidEnum),
                _ => sizes(kind),
            };
        }
        let Some(Some(o)) = self.fbo.framebuffers.get(&name) else {
            return Err(GlError::InvalidOperation);
        };
        let image = if attachment == gl::DEPTH_STENCIL_ATTACHMENT {
            let (d, s) = (o.attachments[DEPTH], o.attachments[STENCIL]);
            let same = match (&d, &s) {
                (Some(a), Some(b)) => a.same(b),
                (None, None) => true,
                _ => false,
            };
            if !same {
                return Err(GlError::InvalidOperation);
            }
            d
        } else {
            o.attachments[attachment_point(attachment)?]
        };
        let Some(image) = image else {
            return match pname {
                gl::FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE => Ok(gl::NONE as GLint),
                gl::FRAMEBUFFER_ATTACHMENT_OBJECT_NAME => Ok(0),
                _ => Err(GlError::InvalidEnum),
            };
        };
        let kind = self.image_info(&image).map(|i| i.kind);
        match (pname, image) {
            (gl::FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE, Image::Renderbuffer(_)) => {
                Ok(gl::RENDERBUFFER as GLint)
            }
            (gl::FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE, Image::Texture { .. }) => {
                Ok(gl::TEXTURE as GLint)
            }
            (gl::FRAMEBUFFER_ATTACHMENT_OBJECT_NAME, Image::Renderbuffer(n)) => Ok(n as GLint),
            (gl::FRAMEBUFFER_ATTACHMENT_OBJECT_NAME, Image::Texture { name, .. }) => {
                Ok(name as GLint)
            }
            (gl::FRAMEBUFFER_ATTACHMENT_TEXTURE_LEVEL, Image::Texture { level, .. }) => {
                Ok(level as GLint)
            }
            (
                gl::FRAMEBUFFER_ATTACHMENT_TEXTURE_CUBE_MAP_FACE,
                Image::Texture { textarget, .. },
            ) => Ok(match textarget {
                gl::TEXTURE_CUBE_MAP_POSITIVE_X..=gl::TEXTURE_CUBE_MAP_NEGATIVE_Z => {
                    textarget as GLint
                }
                _ => 0,
            }),
            (gl::FRAMEBUFFER_ATTACHMENT_TEXTURE_LAYER, Image::Texture { layer, .. }) => {
                Ok(layer as GLint)
            }
            (
                gl::FRAMEBUFFER_ATTACHMENT_TEXTURE_LEVEL
                | gl::FRAMEBUFFER_ATTACHMENT_TEXTURE_CUBE_MAP_FACE
                | gl::FRAMEBUFFER_ATTACHMENT_TEXTURE_LAYER,
                Image::Renderbuffer(_),
            ) => Err(GlError::InvalidEnum),
            _ => sizes(kind),
        }
    }

    // ---- draw and read buffers ----------------------------------------------------------

    /// `glDrawBuffer`: for a framebuffer object `GL_NONE` or `GL_COLOR_ATTACHMENTi` (draw
    /// buffers 1.. become `GL_NONE`); for the single-buffered surface `GL_NONE`, `GL_FRONT`,
    /// `GL_FRONT_LEFT`, `GL_LEFT` or `GL_FRONT_AND_BACK`. Buffers that do not exist are
    /// `GL_INVALID_OPERATION`, other values `GL_INVALID_ENUM`.
    pub fn draw_buffer(&mut self, mode: GLenum) {
        compiled!(self, move |c| c.draw_buffer(mode));
        if !self.check_outside_begin_end() {
            return;
        }
        let name = self.fbo.draw;
        let r = if name == 0 {
            default_buffer(mode).map(|()| self.fbo.default_draw = mode)
        } else {
            color_buffer_index(mode).map(|_| {
                if let Some(Some(o)) = self.fbo.framebuffers.get_mut(&name) {
                    o.draw_buffers = [gl::NONE; COLORS];
                    o.draw_buffers[0] = mode;
                }
            })
        };
        if let Err(e) = r {
            self.record(e);
        }
    }

    /// `glDrawBuffers`: fragment colour `i` (`gl_FragData[i]`) goes to `buffers[i]`, the
    /// draw buffers beyond `buffers.len()` are `GL_NONE`. For a framebuffer object each is
    /// `GL_NONE` or a `GL_COLOR_ATTACHMENTi`; for the surface `GL_NONE` or `GL_FRONT_LEFT`
    /// (`GL_FRONT`, `GL_BACK`, `GL_LEFT`, `GL_RIGHT` and `GL_FRONT_AND_BACK` name several
    /// buffers, `GL_INVALID_OPERATION`). More than `GL_MAX_DRAW_BUFFERS` is
    /// `GL_INVALID_VALUE`, a buffer named twice or one that does not exist
    /// `GL_INVALID_OPERATION`, another value `GL_INVALID_ENUM`.
    pub fn draw_buffers(&mut self, buffers: &[GLenum]) {
        let list = buffers.to_vec();
        compiled!(self, move |c| c.draw_buffers(&list));
        if !self.check_outside_begin_end() {
            return;
        }
        if let Err(e) = self.try_draw_buffers(buffers) {
            self.record(e);
        }
    }

    fn try_draw_buffers(&mut self, buffers: &[GLenum]) -> GlResult<()> {
        if buffers.len() > COLORS {
            return Err(GlError::InvalidValue);
        }
        let name = self.fbo.draw;
        for (i, &b) in buffers.iter().enumerate() {
            if name == 0 {
                match b {
                    gl::NONE | gl::FRONT_LEFT => {}
                    gl::FRONT | gl::BACK | gl::LEFT | gl::RIGHT | gl::FRONT_AND_BACK => {
                        return Err(GlError::InvalidOperation)
                    }
                    _ => default_buffer(b)?,
                }
            } else {
                color_buffer_index(b)?;
            }
            if b != gl::NONE && buffers[..i].contains(&b) {
                return Err(GlError::InvalidOperation);
            }
        }
        if name == 0 {
            // The surface has one colour buffer; a second draw buffer cannot name it again.
            self.fbo.default_draw = buffers.first().copied().unwrap_or(gl::NONE);
        } else if let Some(Some(o)) = self.fbo.framebuffers.get_mut(&name) {
            o.draw_buffers = [gl::NONE; COLORS];
            o.draw_buffers[..buffers.len()].copy_from_slice(buffers);
        }
        Ok(())
    }

    /// `glReadBuffer`: the colour buffer `glReadPixels` and `glBlitFramebuffer` read, with
    /// the values and errors of [`Context::draw_buffer`].
    pub fn read_buffer(&mut self, mode: GLenum) {
        compiled!(self, move |c| c.read_buffer(mode));
        if !self.check_outside_begin_end() {
            return;
        }
        let name = self.fbo.read;
        let r = if name == 0 {
            default_buffer(mode).map(|()| self.fbo.default_read = mode)
        } else {
            color_buffer_index(mode).map(|_| {
                if let Some(Some(o)) = self.fbo.framebuffers.get_mut(&name) {
                    o.read_buffer = mode;
                }
            })
        };
        if let Err(e) = r {
            self.record(e);
        }
    }

    // ---- queries --------------------------------------------------------------------------

    /// The `glGet` values this module answers: bindings, limits, draw and read buffers,
    /// `GL_SAMPLES`/`GL_SAMPLE_BUFFERS` of the draw framebuffer, `GL_DOUBLEBUFFER` and
    /// `GL_STEREO` (false: one front buffer).
    pub(crate) fn framebuffer_integer(&self, pname: GLenum) -> Option<Vec<i64>> {
        let f = &self.fbo;
        let draw_buffers = |name: GLuint| -> [GLenum; COLORS] {
            match f.framebuffers.get(&name) {
                Some(Some(o)) if name != 0 => o.draw_buffers,
                _ => {
                    let mut b = [gl::NONE; COLORS];
                    b[0] = f.default_draw;
                    b
                }
            }
        };
        let v = match pname {
            gl::DRAW_FRAMEBUFFER_BINDING => i64::from(f.draw),
            gl::READ_FRAMEBUFFER_BINDING => i64::from(f.read),
            gl::RENDERBUFFER_BINDING => i64::from(f.renderbuffer),
            gl::MAX_RENDERBUFFER_SIZE => i64::from(MAX_RENDERBUFFER_SIZE),
            gl::MAX_COLOR_ATTACHMENTS => i64::from(MAX_COLOR_ATTACHMENTS),
            gl::MAX_SAMPLES => i64::from(MAX_SAMPLES),
            gl::DRAW_BUFFER => i64::from(draw_buffers(f.draw)[0]),
            p if (gl::DRAW_BUFFER0..gl::DRAW_BUFFER0 + COLORS as GLenum).contains(&p) => {
                i64::from(draw_buffers(f.draw)[(p - gl::DRAW_BUFFER0) as usize])
            }
            gl::READ_BUFFER => i64::from(match f.framebuffers.get(&f.read) {
                Some(Some(o)) if f.read != 0 => o.read_buffer,
                _ => f.default_read,
            }),
            gl::SAMPLES | gl::SAMPLE_BUFFERS => {
                let samples = match f.framebuffers.get(&f.draw) {
                    Some(Some(o)) if f.draw != 0 => o
                        .attachments
                        .iter()
                        .flatten()
                        .find_map(|a| self.image_info(a))
                        .map_or(0, |i| i.samples),
                    _ => 0,
                };
                if pname == gl::SAMPLES {
                    i64::from(samples)
                } else {
                    i64::from(samples > 0)
                }
            }
            gl::DOUBLEBUFFER | gl::STEREO => 0,
            gl::RGBA_FLOAT_MODE_ARB => i64::from(self.draw_color_is_float()),
            gl::RED_BITS..=gl::STENCIL_BITS => {
                let bits = self.draw_framebuffer_bits();
                i64::from(bits[(pname - gl::RED_BITS) as usize])
            }
            _ => return None,
        };
        Some(vec![v])
    }

    /// Whether a colour buffer of framebuffer `name` (0: the surface) that `buffers` select
    /// stores floating-point values (`ARB_color_buffer_float`'s `GL_FIXED_ONLY`).
    fn color_is_float(&self, name: GLuint, buffers: &[GLenum]) -> bool {
        match self.fbo.framebuffers.get(&name) {
            Some(Some(o)) if name != 0 => buffers.iter().any(|&b| {
                color_buffer_index(b)
                    .ok()
                    .flatten()
                    .and_then(|p| o.attachments[p].and_then(|a| self.image_info(&a)))
                    .is_some_and(|i| i.kind.component_type() == gl::FLOAT)
            }),
            _ => self
                .output
                .fb
                .as_ref()
                .is_some_and(|fb| fb.color_formats().contains(&ColorFormat::Rgba32f)),
        }
    }

    /// [`Self::color_is_float`] of the draw framebuffer's draw buffers.
    pub(crate) fn draw_color_is_float(&self) -> bool {
        let f = &self.fbo;
        match f.framebuffers.get(&f.draw) {
            Some(Some(o)) if f.draw != 0 => self.color_is_float(f.draw, &o.draw_buffers),
            _ => self.color_is_float(0, &[]),
        }
    }

    /// [`Self::color_is_float`] of the read framebuffer's read buffer.
    pub(crate) fn read_color_is_float(&self) -> bool {
        let f = &self.fbo;
        match f.framebuffers.get(&f.read) {
            Some(Some(o)) if f.read != 0 => self.color_is_float(f.read, &[o.read_buffer]),
            _ => self.color_is_float(0, &[]),
        }
    }

    /// `GL_RED_BITS` .. `GL_STENCIL_BITS` of the draw framebuffer: of draw buffer 0 (or
    /// the first colour attachment) and the depth and stencil attachments.
    pub(crate) fn draw_framebuffer_bits(&self) -> [GLint; 6] {
        let f = &self.fbo;
        let color = |k: Option<Kind>| {
            k.map_or([0; 4], |k| {
                let b = k.bits();
                [b[0], b[1], b[2], b[3]]
            })
        };
        let (c, d, s) = match f.framebuffers.get(&f.draw) {
            Some(Some(o)) if f.draw != 0 => {
                let info = |p: usize| o.attachments[p].and_then(|a| self.image_info(&a));
                let first = color_buffer_index(o.draw_buffers[0])
                    .ok()
                    .flatten()
                    .or_else(|| (0..COLORS).find(|&p| o.attachments[p].is_some()));
                (
                    color(first.and_then(info).map(|i| i.kind)),
                    info(DEPTH).map_or(0, |i| i.kind.bits()[4]),
                    info(STENCIL).map_or(0, |i| i.kind.bits()[5]),
                )
            }
            _ => match self.output.fb.as_ref() {
                Some(fb) => {
                    let c = if fb.color_formats().first() == Some(&ColorFormat::Rgba32f) {
                        32
                    } else {
                        8
                    };
                    let d = match fb.depth_format() {
                        Some(DepthFormat::D24) => 24,
                        Some(DepthFormat::F32) => 32,
                        None => 0,
                    };
                    ([c; 4], d, if fb.has_stencil() { 8 } else { 0 })
                }
                None => ([0; 4], 0, 0),
            },
        };
        [c[0], c[1], c[2], c[3], d, s]
    }

    // ---- shadows ----------------------------------------------------------------------------

    /// The key of framebuffer object `name` as its attachments are now.
    fn current_key(&self, o: &FramebufferObject) -> Option<Key> {
        let mut images = [None; POINTS];
        for (p, a) in o.attachments.iter().enumerate() {
            if let Some(a) = a {
                images[p] = Some((*a, self.image_info(a)?));
            }
        }
        Some(Key {
            images,
            draw_buffers: o.draw_buffers,
        })
    }

    /// Copies the shadow of `name`, if dirty, into the homes of its images.
    fn flush_shadow(&mut self, name: GLuint) {
        let Some(Some(o)) = self.fbo.framebuffers.get_mut(&name) else {
            return;
        };
        let Some(sh) = o.shadow.as_mut().filter(|s| s.dirty) else {
            return;
        };
        let Some(fb) = sh.fb.take() else { return };
        let more = std::mem::take(&mut sh.more);
        let key = sh.key.clone();
        let colors = sh.colors.clone();
        for (sample, plane) in std::iter::once(&fb).chain(&more).enumerate() {
            for (buf, a) in colors.iter().enumerate() {
                if let Some((image, _)) = a.and_then(|a| key.images[a]) {
                    self.store_color(&image, plane, buf, sample);
                }
            }
            if let Some((image, _)) = key.images[DEPTH] {
                self.store_depth(&image, plane, sample);
            }
            if let Some((image, _)) = key.images[STENCIL] {
                self.store_stencil(&image, plane, sample);
            }
        }
        // The homes now hold the shadow's contents: record their new generations, so the
        // shadow stays valid.
        let mut new_key = key;
        for slot in new_key.images.iter_mut().flatten() {
            if let Some(info) = self.image_info(&slot.0) {
                slot.1 = info;
            }
        }
        if let Some(Some(o)) = self.fbo.framebuffers.get_mut(&name) {
            if let Some(sh) = o.shadow.as_mut() {
                sh.fb = Some(fb);
                sh.more = more;
                sh.key = new_key;
                sh.dirty = false;
            }
        }
    }

    /// Flushes every dirty framebuffer object with a texture attached, except `except`:
    /// before a draw samples (the draw framebuffer's own textures are a feedback loop,
    /// undefined in GL) and before texture calls (`except` 0).
    fn flush_textures_except(&mut self, except: GLuint) {
        let dirty: Vec<GLuint> = self
            .fbo
            .framebuffers
            .iter()
            .filter_map(|(&n, o)| {
                let sh = o.as_ref()?.shadow.as_ref()?;
                let textured = sh
                    .key
                    .images
                    .iter()
                    .flatten()
                    .any(|(i, _)| matches!(i, Image::Texture { .. }));
                (n != except && sh.dirty && textured).then_some(n)
            })
            .collect();
        for n in dirty {
            self.flush_shadow(n);
        }
    }

    /// Gives every texture the contents rendered into it (texture calls call this first).
    pub(crate) fn resolve_rendered_textures(&mut self) {
        self.flush_textures_except(0);
    }

    /// Makes the shadow of complete framebuffer object `name` current:
    /// `GL_INVALID_FRAMEBUFFER_OPERATION` if the object is incomplete.
    fn prepare_shadow(&mut self, name: GLuint) -> GlResult<()> {
        if self.status_of(name) != gl::FRAMEBUFFER_COMPLETE {
            return Err(GlError::InvalidFramebufferOperation);
        }
        // Another object's unflushed rendering into a shared image comes first.
        let attached: Vec<Image> = match self.fbo.framebuffers.get(&name) {
            Some(Some(o)) => o.attachments.iter().flatten().copied().collect(),
            _ => return Err(GlError::InvalidFramebufferOperation),
        };
        for image in &attached {
            for n in self.users_of(image, name) {
                self.flush_shadow(n);
            }
        }
        let Some(Some(o)) = self.fbo.framebuffers.get(&name) else {
            return Err(GlError::InvalidFramebufferOperation);
        };
        let key = self
            .current_key(o)
            .ok_or(GlError::InvalidFramebufferOperation)?;
        if o.shadow
            .as_ref()
            .is_some_and(|s| s.fb.is_some() && s.key == key)
        {
            return Ok(());
        }
        self.flush_shadow(name);
        let shadow = self.build_shadow(name, key)?;
        if let Some(Some(o)) = self.fbo.framebuffers.get_mut(&name) {
            o.shadow = Some(shadow);
        }
        Ok(())
    }

    /// A new shadow for `key`, loaded from the homes.
    fn build_shadow(&self, name: GLuint, key: Key) -> GlResult<Shadow> {
        let Some(Some(o)) = self.fbo.framebuffers.get(&name) else {
            return Err(GlError::InvalidFramebufferOperation);
        };
        // Colour buffer i is draw buffer i; the attachments no draw buffer names fill the
        // GL_NONE slots, then follow.
        let last = o
            .draw_buffers
            .iter()
            .rposition(|&b| b != gl::NONE)
            .map_or(0, |i| i + 1);
        let mut colors: Vec<Option<usize>> = o.draw_buffers[..last]
            .iter()
            .map(|&b| color_buffer_index(b).ok().flatten())
            .collect();
        let mut rest: Vec<usize> = (0..COLORS)
            .filter(|&a| key.images[a].is_some() && !colors.contains(&Some(a)))
            .collect();
        rest.reverse();
        for slot in colors.iter_mut().filter(|s| s.is_none()) {
            *slot = rest.pop();
        }
        colors.extend(rest.into_iter().rev().map(Some));
        let infos = key.images.iter().flatten().map(|(_, i)| i);
        let width = infos.clone().map(|i| i.width).min().unwrap_or(1);
        let height = infos.map(|i| i.height).min().unwrap_or(1);
        let kind_of = |a: Option<usize>| a.and_then(|a| key.images[a]).map(|(_, i)| i.kind);
        let formats: Vec<ColorFormat> = colors
            .iter()
            .map(|&a| kind_of(a).map_or(ColorFormat::Rgba8, Kind::color_format))
            .collect();
        let alpha: Vec<bool> = colors
            .iter()
            .map(|&a| kind_of(a).is_none_or(Kind::has_alpha))
            .collect();
        let depth = key.images[DEPTH].and_then(|(_, i)| i.kind.depth_format());
        let stencil = key.images[STENCIL].is_some();
        // A complete object's images agree on the sample count.
        let samples = key
            .images
            .iter()
            .flatten()
            .next()
            .map_or(0, |(_, i)| i.samples);
        let mut planes = Vec::new();
        for sample in 0..samples.max(1) as usize {
            let mut fb = Framebuffer::new(width, height, &formats, depth, stencil)
                .map_err(|_| GlError::OutOfMemory)?;
            for (buf, a) in colors.iter().enumerate() {
                if let Some((image, _)) = a.and_then(|a| key.images[a]) {
                    self.load_color(&image, &mut fb, buf, sample);
                }
            }
            if let Some((image, _)) = key.images[DEPTH] {
                self.load_depth(&image, &mut fb, sample);
            }
            if let Some((image, _)) = key.images[STENCIL] {
                self.load_stencil(&image, &mut fb, sample);
            }
            planes.push(fb);
        }
        let more = planes.split_off(1);
        Ok(Shadow {
            fb: planes.pop(),
            more,
            colors,
            alpha,
            key,
            dirty: false,
        })
    }

    /// The texture object named `name` in the share group (not the defaults of name 0).
    fn texture_object(&self, name: GLuint) -> Option<Arc<TextureObject>> {
        self.share.textures().objects.get(&name).cloned()
    }

    /// Edits texture `name` as the group and this context's bindings see it.
    fn edit_texture(&mut self, name: GLuint, edit: impl FnOnce(&mut TextureObject)) {
        let mut names = self.share.textures();
        let Some(obj) = names.objects.get_mut(&name) else {
            return;
        };
        // This context's bindings let go of the object, so that the edit copies it only if
        // another context holds it, and then hold the edited object.
        let held = self.textures.release_bindings(obj.id);
        edit(Arc::make_mut(obj));
        self.textures.rebind(&held, obj);
    }

    /// The texture object and image behind `image`, with the image's face and level and
    /// the index of its first texel.
    fn texture_image(&self, image: &Image) -> Option<(Arc<TextureObject>, usize, usize, usize)> {
        let Image::Texture {
            name,
            face,
            level,
            layer,
            ..
        } = *image
        else {
            return None;
        };
        let obj = self.texture_object(name)?;
        let img = obj.image(face, level)?;
        let first = layer as usize * img.width as usize * img.height as usize;
        Some((obj, face, level, first))
    }

    /// Plane `sample` of renderbuffer `image`.
    fn renderbuffer_store(&self, image: &Image, sample: usize) -> Option<&Framebuffer> {
        let Image::Renderbuffer(n) = *image else {
            return None;
        };
        self.fbo.renderbuffers.get(&n)?.as_ref()?.store.get(sample)
    }

    fn renderbuffer_store_mut(&mut self, image: &Image) -> Option<&mut Renderbuffer> {
        let Image::Renderbuffer(n) = *image else {
            return None;
        };
        self.fbo.renderbuffers.get_mut(&n)?.as_mut()
    }

    fn load_color(&self, image: &Image, fb: &mut Framebuffer, buf: usize, sample: usize) {
        let (w, h) = (fb.width() as usize, fb.height() as usize);
        let Some(mut dst) = fb.color_pixels_mut(buf) else {
            return;
        };
        if let Some((obj, face, level, first)) = self.texture_image(image).filter(|_| sample == 0) {
            let Some(img) = obj.image(face, level) else {
                return;
            };
            let iw = img.width as usize;
            for y in 0..h.min(img.height as usize) {
                for x in 0..w.min(iw) {
                    if let Some(&t) = img.texels.get(first + y * iw + x) {
                        put_color(&mut dst, y * w + x, t);
                    }
                }
            }
        } else if let Some(src) = self.renderbuffer_store(image, sample) {
            let sw = src.width() as usize;
            let Some(px) = src.color_pixels(0) else {
                return;
            };
            let rows = (w.min(sw), h.min(src.height() as usize));
            match (&mut dst, &px) {
                (ColorPixelsMut::Rgba8(d), ColorPixels::Rgba8(s)) => {
                    return copy_rows(d, w, s, sw, rows);
                }
                (ColorPixelsMut::Rgba32f(d), ColorPixels::Rgba32f(s)) => {
                    return copy_rows(d, w, s, sw, rows);
                }
                _ => {}
            }
            for y in 0..h.min(src.height() as usize) {
                for x in 0..w.min(sw) {
                    put_color(&mut dst, y * w + x, get_color(&px, y * sw + x));
                }
            }
        }
    }

    fn load_depth(&self, image: &Image, fb: &mut Framebuffer, sample: usize) {
        let (w, h) = (fb.width() as usize, fb.height() as usize);
        let Some(mut dst) = fb.depth_pixels_mut() else {
            return;
        };
        if let Some((obj, face, level, first)) = self.texture_image(image).filter(|_| sample == 0) {
            let Some(img) = obj.image(face, level) else {
                return;
            };
            let iw = img.width as usize;
            for y in 0..h.min(img.height as usize) {
                for x in 0..w.min(iw) {
                    if let Some(t) = img.texels.get(first + y * iw + x) {
                        put_depth(&mut dst, y * w + x, Depth::F32(t[0]));
                    }
                }
            }
        } else if let Some(src) = self.renderbuffer_store(image, sample) {
            let sw = src.width() as usize;
            let Some(px) = src.depth_pixels() else { return };
            let rows = (w.min(sw), h.min(src.height() as usize));
            match (&mut dst, &px) {
                (DepthPixelsMut::D24(d), DepthPixels::D24(s)) => {
                    return copy_rows(d, w, s, sw, rows)
                }
                (DepthPixelsMut::F32(d), DepthPixels::F32(s)) => {
                    return copy_rows(d, w, s, sw, rows)
                }
                _ => {}
            }
            for y in 0..h.min(src.height() as usize) {
                for x in 0..w.min(sw) {
                    put_depth(&mut dst, y * w + x, get_depth(&px, y * sw + x));
                }
            }
        }
    }

    fn load_stencil(&self, image: &Image, fb: &mut Framebuffer, sample: usize) {
        let (w, h) = (fb.width() as usize, fb.height() as usize);
        let Some(dst) = fb.stencil_pixels_mut() else {
            return;
        };
        if let Some((obj, face, level, first)) = self.texture_image(image).filter(|_| sample == 0) {
            let Some(img) = obj.image(face, level) else {
                return;
            };
            let iw = img.width as usize;
            for y in 0..h.min(img.height as usize) {
                for x in 0..w.min(iw) {
                    // The index kept in A; `as` saturates, and the value is an integer.
                    if let Some(t) = img.texels.get(first + y * iw + x) {
                        dst[y * w + x] = t[3] as u8;
                    }
                }
            }
            return;
        }
        let Some(src) = self.renderbuffer_store(image, sample) else {
            return;
        };
        let sw = src.width() as usize;
        let Some(px) = src.stencil_pixels() else {
            return;
        };
        copy_rows(dst, w, px, sw, (w.min(sw), h.min(src.height() as usize)));
    }

    fn store_color(&mut self, image: &Image, fb: &Framebuffer, buf: usize, sample: usize) {
        let (w, h) = (fb.width() as usize, fb.height() as usize);
        let Some(src) = fb.color_pixels(buf) else {
            return;
        };
        match *image {
            Image::Texture {
                name,
                face,
                level,
                layer,
                ..
            } => {
                self.edit_texture(name, |t| {
                    let Some(img) = t.image_mut(face, level) else {
                        return;
                    };
                    let (iw, ih) = (img.width as usize, img.height as usize);
                    let first = layer as usize * iw * ih;
                    let (base, storage) = (img.base, img.storage);
                    for y in 0..h.min(ih) {
                        for x in 0..w.min(iw) {
                            let v = stored_color(base, storage, get_color(&src, y * w + x));
                            if let Some(t) = img.texels.get_mut(first + y * iw + x) {
                                *t = v;
                            }
                        }
                    }
                });
            }
            Image::Renderbuffer(_) => {
                let Some(rb) = self.renderbuffer_store_mut(image) else {
                    return;
                };
                let Some(Kind::Color { base, storage }) = rb.kind else {
                    return;
                };
                rb.generation = rb.generation.wrapping_add(1);
                let Some(store) = rb.store.get_mut(sample) else {
                    return;
                };
                let (sw, sh) = (store.width() as usize, store.height() as usize);
                let Some(mut dst) = store.color_pixels_mut(0) else {
                    return;
                };
                // RGBA in the shadow's own format needs no conversion.
                let rows = (w.min(sw), h.min(sh));
                match (&mut dst, &src, base, storage) {
                    (ColorPixelsMut::Rgba8(d), ColorPixels::Rgba8(s), BaseFormat::Rgba, _) => {
                        return copy_rows(d, sw, s, w, rows);
                    }
                    (
                        ColorPixelsMut::Rgba32f(d),
                        ColorPixels::Rgba32f(s),
                        BaseFormat::Rgba,
                        Storage::Float32,
                    ) => return copy_rows(d, sw, s, w, rows),
                    _ => {}
                }
                for y in 0..h.min(sh) {
                    for x in 0..w.min(sw) {
                        let v = stored_color(base, storage, get_color(&src, y * w + x));
                        put_color(&mut dst, y * sw + x, v);
                    }
                }
            }
        }
    }

    fn store_depth(&mut self, image: &Image, fb: &Framebuffer, sample: usize) {
        let (w, h) = (fb.width() as usize, fb.height() as usize);
        let Some(src) = fb.depth_pixels() else {
            return;
        };
        match *image {
            Image::Texture {
                name,
                face,
                level,
                layer,
                ..
            } => {
                self.edit_texture(name, |t| {
                    let Some(img) = t.image_mut(face, level) else {
                        return;
                    };
                    let (iw, ih) = (img.width as usize, img.height as usize);
                    let first = layer as usize * iw * ih;
                    let packed = packed_depth_stencil(img);
                    for y in 0..h.min(ih) {
                        for x in 0..w.min(iw) {
                            let d = depth_f32(get_depth(&src, y * w + x));
                            if let Some(t) = img.texels.get_mut(first + y * iw + x) {
                                // A packed depth-stencil texel keeps its stencil index in A.
                                *t = [d, d, d, if packed { t[3] } else { 1.0 }];
                            }
                        }
                    }
                });
            }
            Image::Renderbuffer(_) => {
                let Some(rb) = self.renderbuffer_store_mut(image) else {
                    return;
                };
                rb.generation = rb.generation.wrapping_add(1);
                let Some(store) = rb.store.get_mut(sample) else {
                    return;
                };
                let (sw, sh) = (store.width() as usize, store.height() as usize);
                let Some(mut dst) = store.depth_pixels_mut() else {
                    return;
                };
                let rows = (w.min(sw), h.min(sh));
                match (&mut dst, &src) {
                    (DepthPixelsMut::D24(d), DepthPixels::D24(s)) => {
                        return copy_rows(d, sw, s, w, rows)
                    }
                    (DepthPixelsMut::F32(d), DepthPixels::F32(s)) => {
                        return copy_rows(d, sw, s, w, rows)
                    }
                    _ => {}
                }
                for y in 0..h.min(sh) {
                    for x in 0..w.min(sw) {
                        put_depth(&mut dst, y * sw + x, get_depth(&src, y * w + x));
                    }
                }
            }
        }
    }

    fn store_stencil(&mut self, image: &Image, fb: &Framebuffer, sample: usize) {
        let (w, h) = (fb.width() as usize, fb.height() as usize);
        let Some(src) = fb.stencil_pixels() else {
            return;
        };
        if let Image::Texture {
            name,
            face,
            level,
            layer,
            ..
        } = *image
        {
            self.edit_texture(name, |t| {
                let Some(img) = t.image_mut(face, level) else {
                    return;
                };
                let (iw, ih) = (img.width as usize, img.height as usize);
                let first = layer as usize * iw * ih;
                for y in 0..h.min(ih) {
                    for x in 0..w.min(iw) {
                        if let Some(t) = img.texels.get_mut(first + y * iw + x) {
                            t[3] = f32::from(src[y * w + x]);
                        }
                    }
                }
            });
            return;
        }
        let Some(rb) = self.renderbuffer_store_mut(image) else {
            return;
        };
        rb.generation = rb.generation.wrapping_add(1);
        let Some(store) = rb.store.get_mut(sample) else {
            return;
        };
        let sw = store.width() as usize;
        let sh = store.height() as usize;
        let Some(dst) = store.stencil_pixels_mut() else {
            return;
        };
        copy_rows(dst, sw, src, w, (w.min(sw), h.min(sh)));
    }

    // ---- targets of draws, clears and reads ------------------------------------------------

    /// `GL_INVALID_FRAMEBUFFER_OPERATION` when the draw framebuffer is an incomplete
    /// object.
    pub(crate) fn check_draw_framebuffer(&self) -> GlResult<()> {
        match self.fbo.draw {
            0 => Ok(()),
            n if self.status_of(n) == gl::FRAMEBUFFER_COMPLETE => Ok(()),
            _ => Err(GlError::InvalidFramebufferOperation),
        }
    }

    /// Whether a draw has somewhere to go (a context without a surface draws nothing).
    pub(crate) fn has_draw_target(&self) -> bool {
        self.fbo.draw != 0 || self.output.fb.is_some()
    }

    /// The framebuffer a draw or clear writes, taken from its owner until
    /// [`Context::put_draw_target`]; `None` for the surface of a context without one.
    /// Textures rendered by other framebuffer objects are flushed first, so the draw
    /// samples what was rendered into them. Sets `self.fbo.draw_mask`/`alpha_writes`/
    /// `draw_float` for the draw's raster state.
    pub(crate) fn take_draw_target(&mut self) -> GlResult<Option<DrawTarget>> {
        let name = self.fbo.draw;
        self.fbo.draw_float = self.draw_color_is_float();
        self.flush_textures_except(name);
        let mut alpha = [true; COLORS];
        let target = if name == 0 {
            let mask = u32::from(self.fbo.default_draw != gl::NONE);
            self.output.fb.take().map(|fb| DrawTarget {
                fb,
                more: Vec::new(),
                offsets: [[0.0; 2]; MAX_SAMPLES as usize],
                coverage: 1,
                alpha_to_coverage: false,
                alpha_to_one: false,
                fbo: 0,
                mask,
                alpha,
            })
        } else {
            self.prepare_shadow(name)?;
            let passes = self.sample_passes();
            let Some(Some(o)) = self.fbo.framebuffers.get_mut(&name) else {
                return Err(GlError::InvalidFramebufferOperation);
            };
            let mask = o
                .draw_buffers
                .iter()
                .enumerate()
                .filter(|(_, &b)| b != gl::NONE)
                .fold(0u32, |m, (i, _)| m | 1 << i);
            let sh = o
                .shadow
                .as_mut()
                .ok_or(GlError::InvalidFramebufferOperation)?;
            for (a, &s) in alpha.iter_mut().zip(&sh.alpha) {
                *a = s;
            }
            let fb = sh.fb.take().ok_or(GlError::InvalidFramebufferOperation)?;
            let more = std::mem::take(&mut sh.more);
            sh.dirty = true;
            let (offsets, coverage) = if more.is_empty() {
                ([[0.0; 2]; MAX_SAMPLES as usize], 1)
            } else {
                passes
            };
            let multisample = !more.is_empty() && self.raster.multisample;
            Some(DrawTarget {
                fb,
                more,
                offsets,
                coverage,
                alpha_to_coverage: multisample && self.raster.alpha_to_coverage,
                alpha_to_one: multisample && self.raster.alpha_to_one,
                fbo: name,
                mask,
                alpha,
            })
        };
        if let Some(t) = &target {
            self.fbo.draw_mask = t.mask;
            self.fbo.alpha_writes = (0..COLORS).any(|i| t.mask & (1 << i) != 0 && t.alpha[i]);
        }
        Ok(target)
    }

    /// Returns a framebuffer taken by [`Context::take_draw_target`].
    pub(crate) fn put_draw_target(&mut self, target: DrawTarget) {
        if target.fbo == 0 {
            self.output.fb = Some(target.fb);
        } else if let Some(Some(o)) = self.fbo.framebuffers.get_mut(&target.fbo) {
            if let Some(sh) = o.shadow.as_mut() {
                sh.fb = Some(target.fb);
                sh.more = target.more;
            }
        }
    }

    /// The window offset of each sample of a 4x framebuffer and the mask of the samples a
    /// draw writes. With `GL_MULTISAMPLE` off every sample sits at the pixel centre and
    /// every sample is written (GL 2.1 section 3.2.1); with it on, the samples sit at
    /// [`SAMPLE_POSITIONS`] and `GL_SAMPLE_COVERAGE` keeps the first `round(value * 4)`
    /// samples (inverted by `GL_SAMPLE_COVERAGE_INVERT`; which samples is the
    /// implementation's choice, section 4.1.3).
    fn sample_passes(&self) -> ([[f32; 2]; MAX_SAMPLES as usize], u32) {
        let r = &self.raster;
        let all = (1u32 << MAX_SAMPLES) - 1;
        if !r.multisample {
            return ([[0.0; 2]; MAX_SAMPLES as usize], all);
        }
        let offsets = SAMPLE_POSITIONS.map(|p| [0.5 - p[0], 0.5 - p[1]]);
        let mut coverage = all;
        if r.sample_coverage {
            let k = (r.sample_coverage_value.clamp(0.0, 1.0) * MAX_SAMPLES as f32).round() as u32;
            coverage = (1u32 << k) - 1;
            if r.sample_coverage_invert {
                coverage = !coverage & all;
            }
        }
        (offsets, coverage)
    }

    /// Makes the read framebuffer's pixels current for `glReadPixels`, `glCopyPixels` and
    /// `glCopyTex*Image*`: `GL_INVALID_FRAMEBUFFER_OPERATION` if it is an incomplete
    /// object, `GL_INVALID_OPERATION` if it is multisampled (ARB_framebuffer_object
    /// section 4.3: only a blit reads a multisample framebuffer).
    pub(crate) fn prepare_read(&mut self) -> GlResult<()> {
        match self.fbo.read {
            0 => Ok(()),
            n => {
                self.prepare_shadow(n)?;
                if self.samples_of(n) > 0 {
                    return Err(GlError::InvalidOperation);
                }
                Ok(())
            }
        }
    }

    /// The read framebuffer after [`Context::prepare_read`] and the colour buffer of its read
    /// buffer (`None` for `GL_NONE`); `GL_INVALID_OPERATION` for a context without a
    /// surface.
    pub(crate) fn read_framebuffer(&self) -> GlResult<(&Framebuffer, Option<usize>)> {
        let f = &self.fbo;
        if f.read == 0 {
            let fb = self.output.fb.as_ref().ok_or(GlError::InvalidOperation)?;
            return Ok((fb, (f.default_read != gl::NONE).then_some(0)));
        }
        let Some(Some(o)) = f.framebuffers.get(&f.read) else {
            return Err(GlError::InvalidFramebufferOperation);
        };
        let sh = o
            .shadow
            .as_ref()
            .ok_or(GlError::InvalidFramebufferOperation)?;
        let fb = sh.fb.as_ref().ok_or(GlError::InvalidFramebufferOperation)?;
        let buffer = color_buffer_index(o.read_buffer)
            .ok()
            .flatten()
            .and_then(|a| sh.colors.iter().position(|&c| c == Some(a)));
        Ok((fb, buffer))
    }

    /// Samples 1.. of the read framebuffer after [`Context::prepare_shadow`] (empty for a
    /// single-sample one).
    fn read_samples(&self) -> &[Framebuffer] {
        let f = &self.fbo;
        match f.framebuffers.get(&f.read) {
            Some(Some(o)) if f.read != 0 => o.shadow.as_ref().map_or(&[], |s| &s.more),
            _ => &[],
        }
    }

    // ---- blits ----------------------------------------------------------------------------------

    /// `glBlitFramebuffer`: copies the rectangle (`src_x0`, `src_y0`)-(`src_x1`, `src_y1`) of
    /// the read framebuffer to (`dst_x0`, `dst_y0`)-(`dst_x1`, `dst_y1`) of the draw
    /// framebuffer, for the buffers of `mask` (`GL_COLOR_BUFFER_BIT`: the read buffer into
    /// every draw buffer; `_DEPTH_` and `_STENCIL_BUFFER_BIT`), scaling and mirroring with
    /// `filter` `GL_NEAREST` or `GL_LINEAR` (colour only). Each destination pixel centre
    /// maps to a source position; NEAREST takes the pixel there, LINEAR interpolates the
    /// four nearest pixel centres, clamped to the read buffer's edges (as llvmpipe samples
    /// its source with clamp-to-edge). A multisample read framebuffer is resolved first:
    /// the average of the samples for colour, sample 0 for depth and stencil. Only the
    /// scissor test applies. A buffer missing in either framebuffer is skipped. Errors:
    /// mask bits beyond the three `GL_INVALID_VALUE`; another filter `GL_INVALID_ENUM`;
    /// LINEAR with depth or stencil, depth or stencil formats that differ, a multisampled
    /// draw framebuffer (`ARB_framebuffer_object`'s rule; Mesa follows GL 4.5, which allows
    /// it), or a multisampled read framebuffer with rectangles of different sizes
    /// `GL_INVALID_OPERATION`; an incomplete framebuffer
    /// `GL_INVALID_FRAMEBUFFER_OPERATION`.
    #[allow(clippy::too_many_arguments)] // GL's signature
    pub fn blit_framebuffer(
        &mut self,
        src_x0: GLint,
        src_y0: GLint,
        src_x1: GLint,
        src_y1: GLint,
        dst_x0: GLint,
        dst_y0: GLint,
        dst_x1: GLint,
        dst_y1: GLint,
        mask: GLbitfield,
        filter: GLenum,
    ) {
        compiled!(self, move |c| c.blit_framebuffer(
            src_x0, src_y0, src_x1, src_y1, dst_x0, dst_y0, dst_x1, dst_y1, mask, filter
        ));
        if !self.check_outside_begin_end() {
            return;
        }
        let src = [src_x0, src_y0, src_x1, src_y1];
        let dst = [dst_x0, dst_y0, dst_x1, dst_y1];
        if let Err(e) = self.try_blit(src, dst, mask, filter) {
            self.record(e);
        }
    }

    fn samples_of(&self, name: GLuint) -> u32 {
        match self.fbo.framebuffers.get(&name) {
            Some(Some(o)) if name != 0 => o
                .attachments
                .iter()
                .flatten()
                .find_map(|a| self.image_info(a))
                .map_or(0, |i| i.samples),
            _ => 0,
        }
    }

    fn try_blit(
        &mut self,
        src: [GLint; 4],
        dst: [GLint; 4],
        mask: GLbitfield,
        filter: GLenum,
    ) -> GlResult<()> {
        let all = gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT | gl::STENCIL_BUFFER_BIT;
        if mask & !all != 0 {
            return Err(GlError::InvalidValue);
        }
        let linear = match filter {
            gl::NEAREST => false,
            gl::LINEAR => true,
            _ => return Err(GlError::InvalidEnum),
        };
        if linear && mask & (gl::DEPTH_BUFFER_BIT | gl::STENCIL_BUFFER_BIT) != 0 {
            return Err(GlError::InvalidOperation);
        }
        for n in [self.fbo.read, self.fbo.draw] {
            if n != 0 && self.status_of(n) != gl::FRAMEBUFFER_COMPLETE {
                return Err(GlError::InvalidFramebufferOperation);
            }
        }
        if self.samples_of(self.fbo.draw) > 0 {
            return Err(GlError::InvalidOperation);
        }
        // A resolve does not scale: the rectangles must have the same size (moved and
        // mirrored resolves are accepted, as Mesa accepts them).
        let same_size = (src[2] - src[0]).abs() == (dst[2] - dst[0]).abs()
            && (src[3] - src[1]).abs() == (dst[3] - dst[1]).abs();
        if self.samples_of(self.fbo.read) > 0 && !same_size {
            return Err(GlError::InvalidOperation);
        }
        if self.fbo.read != 0 {
            self.prepare_shadow(self.fbo.read)?;
        }
        // Read what the blit needs, then write it; the two may be one framebuffer.
        let (color, depth, stencil, (rw, rh)) = {
            let (fb, buffer) = self.read_framebuffer()?;
            let more = self.read_samples();
            let color = buffer
                .filter(|_| mask & gl::COLOR_BUFFER_BIT != 0)
                .and_then(|b| {
                    let px = fb.color_pixels(b)?;
                    let n = fb.width() as usize * fb.height() as usize;
                    let mut sum: Vec<[f32; 4]> = (0..n).map(|i| get_color(&px, i)).collect();
                    if more.is_empty() {
                        return Some(sum);
                    }
                    // The resolve: the average of the samples, in f32 as llvmpipe's.
                    for plane in more {
                        let px = plane.color_pixels(b)?;
                        for (i, v) in sum.iter_mut().enumerate() {
                            let c = get_color(&px, i);
                            for k in 0..4 {
                                v[k] += c[k];
                            }
                        }
                    }
                    let scale = 1.0 / (more.len() + 1) as f32;
                    sum.iter_mut().for_each(|v| *v = v.map(|c| c * scale));
                    Some(sum)
                });
            let depth = (mask & gl::DEPTH_BUFFER_BIT != 0)
                .then(|| fb.depth_pixels())
                .flatten()
                .map(|px| {
                    let n = fb.width() as usize * fb.height() as usize;
                    let v: Vec<Depth> = (0..n).map(|i| get_depth(&px, i)).collect();
                    (v, fb.depth_format())
                });
            let stencil = (mask & gl::STENCIL_BUFFER_BIT != 0)
                .then(|| fb.stencil_pixels().map(<[u8]>::to_vec))
                .flatten();
            (color, depth, stencil, (fb.width(), fb.height()))
        };
        let Some(mut target) = self.take_draw_target()? else {
            return Ok(());
        };
        let r = blit_into(
            &mut target,
            &self.blit_scissor(),
            Blit {
                src,
                dst,
                linear,
                size: (rw, rh),
                color: color.as_deref(),
                depth: depth.as_ref().map(|(v, f)| (v.as_slice(), *f)),
                stencil: stencil.as_deref(),
            },
        );
        self.put_draw_target(target);
        r
    }

    fn blit_scissor(&self) -> Option<Rect> {
        let r = &self.raster;
        r.scissor_test
            .then(|| Rect::new(r.scissor[0], r.scissor[1], r.scissor[2], r.scissor[3]))
    }
}

/// What a blit copies, read from the read framebuffer (`size` wide and high).
struct Blit<'a> {
    src: [GLint; 4],
    dst: [GLint; 4],
    linear: bool,
    size: (u32, u32),
    color: Option<&'a [[f32; 4]]>,
    depth: Option<(&'a [Depth], Option<DepthFormat>)>,
    stencil: Option<&'a [u8]>,
}

/// The destination pixels of a blit along one axis and the source coordinate of each
/// pixel centre: `src0 + (x + 0.5 - dst0) * (src1 - src0) / (dst1 - dst0)`, which mirrors
/// when exactly one of the rectangles is reversed.
fn blit_axis(
    src0: GLint,
    src1: GLint,
    dst0: GLint,
    dst1: GLint,
    limit: u32,
    clip: (i64, i64),
) -> Vec<(usize, f64)> {
    let (lo, hi) = (i64::from(dst0.min(dst1)), i64::from(dst0.max(dst1)));
    let (lo, hi) = (lo.max(0).max(clip.0), hi.min(i64::from(limit)).min(clip.1));
    if dst0 == dst1 {
        return Vec::new();
    }
    let scale = (f64::from(src1) - f64::from(src0)) / (f64::from(dst1) - f64::from(dst0));
    (lo..hi.max(lo))
        .map(|x| {
            let s = f64::from(src0) + (x as f64 + 0.5 - f64::from(dst0)) * scale;
            (x as usize, s)
        })
        .collect()
}

fn blit_into(target: &mut DrawTarget, scissor: &Option<Rect>, b: Blit) -> GlResult<()> {
    let fb = &mut target.fb;
    let (dw, dh) = (fb.width(), fb.height());
    let (clip_x, clip_y) = match scissor {
        Some(r) => (
            (i64::from(r.x), i64::from(r.x) + i64::from(r.width.max(0))),
            (i64::from(r.y), i64::from(r.y) + i64::from(r.height.max(0))),
        ),
        None => ((i64::MIN, i64::MAX), (i64::MIN, i64::MAX)),
    };
    let xs = blit_axis(b.src[0], b.src[2], b.dst[0], b.dst[2], dw, clip_x);
    let ys = blit_axis(b.src[1], b.src[3], b.dst[1], b.dst[3], dh, clip_y);
    let (sw, sh) = (i64::from(b.size.0), i64::from(b.size.1));
    // NEAREST: the source pixel containing the position; positions outside the read
    // framebuffer leave the destination pixel unchanged (GL leaves them undefined).
    let nearest = |s: f64, n: i64| -> Option<usize> {
        let i = s.floor();
        (i >= 0.0 && (i as i64) < n).then_some(i as usize)
    };
    let dwu = dw as usize;
    if b.depth.is_some() || b.stencil.is_some() {
        if let Some((_, f)) = b.depth {
            if fb.depth_format().is_some() && fb.depth_format() != f {
                return Err(GlError::InvalidOperation);
            }
        }
    }
    if let Some(color) = b.color {
        for buf in 0..fb.color_buffer_count() {
            if target.mask & (1 << buf) == 0 {
                continue;
            }
            let Some(mut px) = fb.color_pixels_mut(buf) else {
                continue;
            };
            for &(y, sy) in &ys {
                for &(x, sx) in &xs {
                    let v = if b.linear {
                        linear_sample(color, sw, sh, sx, sy)
                    } else {
                        match (nearest(sx, sw), nearest(sy, sh)) {
                            (Some(ix), Some(iy)) => color[iy * sw as usize + ix],
                            _ => continue,
                        }
                    };
                    let v = if target.alpha.get(buf).copied().unwrap_or(true) {
                        v
                    } else {
                        [v[0], v[1], v[2], 1.0]
                    };
                    put_color(&mut px, y * dwu + x, v);
                }
            }
        }
    }
    if let Some((depth, _)) = b.depth {
        if let Some(mut px) = fb.depth_pixels_mut() {
            for &(y, sy) in &ys {
                for &(x, sx) in &xs {
                    if let (Some(ix), Some(iy)) = (nearest(sx, sw), nearest(sy, sh)) {
                        put_depth(&mut px, y * dwu + x, depth[iy * sw as usize + ix]);
                    }
                }
            }
        }
    }
    if let Some(stencil) = b.stencil {
        if let Some(px) = fb.stencil_pixels_mut() {
            for &(y, sy) in &ys {
                for &(x, sx) in &xs {
                    if let (Some(ix), Some(iy)) = (nearest(sx, sw), nearest(sy, sh)) {
                        px[y * dwu + x] = stencil[iy * sw as usize + ix];
                    }
                }
            }
        }
    }
    Ok(())
}

/// Bilinear interpolation of the four pixel centres around (`sx`, `sy`), coordinates
/// clamped to the image (GL 2.1 equation 3.26 with `CLAMP_TO_EDGE`).
fn linear_sample(px: &[[f32; 4]], w: i64, h: i64, sx: f64, sy: f64) -> [f32; 4] {
    let (u, v) = (sx - 0.5, sy - 0.5);
    let (i0, j0) = (u.floor(), v.floor());
    let (a, b) = (u - i0, v - j0);
    let clamp = |i: f64, n: i64| (i as i64).clamp(0, n - 1) as usize;
    let (x0, x1) = (clamp(i0, w), clamp(i0 + 1.0, w));
    let (y0, y1) = (clamp(j0, h), clamp(j0 + 1.0, h));
    let at = |x: usize, y: usize| px[y * w as usize + x];
    let (p00, p10, p01, p11) = (at(x0, y0), at(x1, y0), at(x0, y1), at(x1, y1));
    std::array::from_fn(|c| {
        let top = f64::from(p00[c]) * (1.0 - a) + f64::from(p10[c]) * a;
        let bottom = f64::from(p01[c]) * (1.0 - a) + f64::from(p11[c]) * a;
        (top * (1.0 - b) + bottom * b) as f32
    })
}
