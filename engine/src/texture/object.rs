//! Texture objects: their images, completeness (GL 2.1 section 3.8.10) and mipmap generation.

use std::sync::{Arc, OnceLock};

use tessera_jit::sample::{
    Image as SamplerImage, TexTarget as SamplerTarget, TexelData, Texture as SamplerTexture,
};

use super::format::{BaseFormat, Storage};
use super::params::SamplerParams;
use crate::error::GlError;
use crate::gl::{self, GLenum};
use crate::macros::gl_enum;

/// Mipmap levels an object can hold: enough for [`super::MAX_TEXTURE_SIZE`] down to 1.
pub const MAX_LEVELS: usize = 14;

gl_enum! {
    /// A texture target (binding point and dimensionality).
    pub enum TexTarget {
        /// `GL_TEXTURE_1D`.
        D1 = gl::TEXTURE_1D,
        /// `GL_TEXTURE_2D`.
        D2 = gl::TEXTURE_2D,
        /// `GL_TEXTURE_3D`.
        D3 = gl::TEXTURE_3D,
        /// `GL_TEXTURE_CUBE_MAP`.
        Cube = gl::TEXTURE_CUBE_MAP,
        /// `GL_TEXTURE_RECTANGLE` (`ARB_texture_rectangle`).
        Rect = gl::TEXTURE_RECTANGLE,
    }
}

impl TexTarget {
    /// All targets, in binding-slot order.
    pub const ALL: [TexTarget; 5] = [
        TexTarget::D1,
        TexTarget::D2,
        TexTarget::D3,
        TexTarget::Cube,
        TexTarget::Rect,
    ];

    /// Index of the target's binding slot.
    pub fn index(self) -> usize {
        self as usize
    }

    /// Number of faces (6 for cube maps).
    pub fn faces(self) -> usize {
        if self == TexTarget::Cube {
            6
        } else {
            1
        }
    }
}

/// An image target of `glTexImage*`: the object's target and, for cube maps, the face.
pub(crate) fn image_target(target: GLenum) -> Option<(TexTarget, usize)> {
    match target {
        gl::TEXTURE_CUBE_MAP_POSITIVE_X..=gl::TEXTURE_CUBE_MAP_NEGATIVE_Z => Some((
            TexTarget::Cube,
            (target - gl::TEXTURE_CUBE_MAP_POSITIVE_X) as usize,
        )),
        gl::TEXTURE_CUBE_MAP => None,
        t => TexTarget::from_gl(t).map(|t| (t, 0)),
    }
}

/// One mipmap level of one face.
#[derive(Clone, Debug, PartialEq)]
pub struct TexImage {
    /// Width in texels (border stripped).
    pub width: u32,
    /// Height (1 for 1D).
    pub height: u32,
    /// Depth (1 except for 3D).
    pub depth: u32,
    /// The `internalformat` the application asked for.
    pub internal_format: GLenum,
    /// Its base format.
    pub base: BaseFormat,
    /// How values are quantised.
    pub storage: Storage,
    /// Texels, RGBA, row-major from (0, 0, 0): index `(z * height + y) * width + x`.
    pub texels: Vec<[f32; 4]>,
}

impl TexImage {
    /// A zero-filled image; `GL_OUT_OF_MEMORY` if the allocation fails.
    pub(crate) fn new(
        (width, height, depth): (u32, u32, u32),
        internal_format: GLenum,
        base: BaseFormat,
        storage: Storage,
    ) -> Result<Self, GlError> {
        let n = width as usize * height as usize * depth as usize;
        let mut texels = Vec::new();
        texels
            .try_reserve_exact(n)
            .map_err(|_| GlError::OutOfMemory)?;
        texels.resize(n, [0.0; 4]);
        Ok(Self {
            width,
            height,
            depth,
            internal_format,
            base,
            storage,
            texels,
        })
    }

    /// The texel at (x, y, z).
    pub fn texel(&self, x: u32, y: u32, z: u32) -> [f32; 4] {
        self.texels[((z * self.height + y) * self.width + x) as usize]
    }

    fn size(&self) -> (u32, u32, u32) {
        (self.width, self.height, self.depth)
    }
}

/// A texture object.
#[derive(Clone, Debug)]
pub struct TextureObject {
    /// The target it was first bound to (`None` for a generated, never-bound name).
    pub target: Option<TexTarget>,
    /// Sampling parameters.
    pub params: SamplerParams,
    /// `faces[f][level]`.
    pub(crate) faces: Vec<Vec<Option<TexImage>>>,
    /// The complete levels converted for the JIT's sampler, built at the first draw that
    /// samples them and dropped by every change of an image.
    sampled: OnceLock<Option<Sampled>>,
    /// Counts the changes of the images, so that a framebuffer object holding a copy of one
    /// (`crate::fbo`) knows when its copy is stale.
    pub(crate) generation: u64,
    /// The object's identity across its copy-on-write copies ([`crate::share`]).
    pub(crate) id: u64,
}

/// Levels `base..=last` of a complete texture in the sampler's storage (level 0 of
/// `texture` is `base`).
#[derive(Clone, Debug)]
pub(crate) struct Sampled {
    pub levels: (usize, usize),
    pub texture: Arc<SamplerTexture>,
}

impl TextureObject {
    /// An object with no images, for `target` (or not yet bound).
    pub(crate) fn new(target: Option<TexTarget>) -> Self {
        let mut t = Self {
            target: None,
            params: SamplerParams::new(false),
            faces: Vec::new(),
            sampled: OnceLock::new(),
            generation: 0,
            id: crate::share::new_object_id(),
        };
        if let Some(target) = target {
            t.bind_target(target);
        }
        t
    }

    /// Fixes the target at the first bind.
    pub(crate) fn bind_target(&mut self, target: TexTarget) {
        self.target = Some(target);
        self.sampled = OnceLock::new();
        self.generation = self.generation.wrapping_add(1);
        self.params = SamplerParams::new(target == TexTarget::Rect);
        self.faces = (0..target.faces())
            .map(|_| vec![None; MAX_LEVELS])
            .collect();
    }

    /// The image of `face` at `level`.
    pub fn image(&self, face: usize, level: usize) -> Option<&TexImage> {
        self.faces.get(face)?.get(level)?.as_ref()
    }

    pub(crate) fn image_mut(&mut self, face: usize, level: usize) -> Option<&mut TexImage> {
        self.sampled = OnceLock::new();
        self.generation = self.generation.wrapping_add(1);
        self.faces.get_mut(face)?.get_mut(level)?.as_mut()
    }

    pub(crate) fn set_image(&mut self, face: usize, level: usize, image: TexImage) {
        self.sampled = OnceLock::new();
        self.generation = self.generation.wrapping_add(1);
        if let Some(slot) = self.faces.get_mut(face).and_then(|f| f.get_mut(level)) {
            *slot = Some(image);
        }
    }

    /// The levels a complete texture samples: `base..=last`. `None` if the texture is
    /// incomplete, in which case a lookup returns (0, 0, 0, 1).
    pub fn complete_levels(&self) -> Option<(usize, usize)> {
        let target = self.target?;
        let p = &self.params;
        let base = usize::try_from(p.base_level)
            .ok()
            .filter(|&b| b < MAX_LEVELS)?;
        if p.base_level > p.max_level {
            return None;
        }
        let first = self.image(0, base)?;
        let (w, h, d) = first.size();
        if w == 0 || h == 0 || d == 0 {
            return None;
        }
        let consistent = |img: &TexImage, size: (u32, u32, u32)| {
            img.size() == size && img.internal_format == first.internal_format
        };
        // Cube maps: every face of the base level is square, of one size and format.
        for f in 1..self.faces.len() {
            if !self
                .image(f, base)
                .is_some_and(|i| consistent(i, (w, h, d)))
            {
                return None;
            }
        }
        if target == TexTarget::Cube && w != h {
            return None;
        }
        if !p.min_filter.uses_mipmaps() || target == TexTarget::Rect {
            return Some((base, base));
        }
        let largest = w.max(h).max(if target == TexTarget::D3 { d } else { 1 });
        let p_level = base + largest.ilog2() as usize;
        let last = p_level.min(p.max_level as usize).min(MAX_LEVELS - 1);
        for level in base + 1..=last {
            let k = (level - base) as u32;
            let size = (
                (w >> k).max(1),
                (h >> k).max(1),
                if target == TexTarget::D3 {
                    (d >> k).max(1)
                } else {
                    1
                },
            );
            for f in 0..self.faces.len() {
                if !self.image(f, level).is_some_and(|i| consistent(i, size)) {
                    return None;
                }
            }
        }
        Some((base, last))
    }

    /// Whether the texture is complete.
    pub fn is_complete(&self) -> bool {
        self.complete_levels().is_some()
    }

    /// The complete levels in the JIT sampler's storage, with the range of levels they are
    /// (`None` for an incomplete texture). Built once per change of the images; a change of
    /// `GL_TEXTURE_BASE_LEVEL`/`_MAX_LEVEL` since then builds an uncached copy.
    pub(crate) fn sampled(&self) -> Option<Sampled> {
        let levels = self.complete_levels()?;
        let cached = self.sampled.get_or_init(|| self.build_sampled(levels));
        match cached {
            Some(s) if s.levels == levels => Some(s.clone()),
            _ => self.build_sampled(levels),
        }
    }

    fn build_sampled(&self, (base, last): (usize, usize)) -> Option<Sampled> {
        let target = match self.target? {
            TexTarget::D1 => SamplerTarget::D1,
            TexTarget::D2 => SamplerTarget::D2,
            TexTarget::D3 => SamplerTarget::D3,
            TexTarget::Cube => SamplerTarget::Cube,
            TexTarget::Rect => SamplerTarget::Rect,
        };
        let mut levels = Vec::with_capacity(last - base + 1);
        for level in base..=last {
            let images: Vec<&TexImage> = (0..self.faces.len())
                .map(|f| self.image(f, level))
                .collect::<Option<_>>()?;
            let first = images.first()?;
            let texels = images.iter().flat_map(|i| i.texels.iter());
            // Depth keeps f32; 8-bit formats are stored as bytes (their values are k / 255,
            // which the sampler's byte conversion reproduces exactly) to quarter the memory
            // the filters read; everything else stays f32.
            let data = match first.storage {
                Storage::Depth => TexelData::Depth(texels.map(|t| t[0]).collect()),
                Storage::Unorm8 => TexelData::Rgba8(
                    texels
                        .map(|t| {
                            let b = |c: f32| round_to_byte(c.clamp(0.0, 1.0) * 255.0);
                            [b(t[0]), b(t[1]), b(t[2]), b(t[3])]
                        })
                        .collect(),
                ),
                _ => TexelData::Rgba32F(texels.copied().collect()),
            };
            levels.push(SamplerImage {
                width: first.width,
                height: first.height,
                depth: first.depth * images.len() as u32,
                data,
            });
        }
        let texture = SamplerTexture::new(target, levels).ok()?;
        Some(Sampled {
            levels: (base, last),
            texture: Arc::new(texture),
        })
    }

    /// Regenerates levels base + 1 up to 1x1(x1) (or `GL_TEXTURE_MAX_LEVEL`) from the base
    /// level with a box filter, for every face. Odd sizes drop the last row or column, as
    /// Mesa's generator does for non-power-of-two images.
    pub(crate) fn generate_mipmaps(&mut self) -> Result<(), GlError> {
        let Some(target) = self.target else {
            return Err(GlError::InvalidOperation);
        };
        let base = usize::try_from(self.params.base_level).unwrap_or(MAX_LEVELS);
        let max_level = usize::try_from(self.params.max_level)
            .unwrap_or(0)
            .min(MAX_LEVELS - 1);
        for face in 0..self.faces.len() {
            let Some(mut src) = self.image(face, base).cloned() else {
                return Err(GlError::InvalidOperation);
            };
            let mut level = base;
            while level < max_level && (src.width > 1 || src.height > 1 || src.depth > 1) {
                let three_d = target == TexTarget::D3;
                let half = |v: u32| (v / 2).max(1);
                let size = (
                    half(src.width),
                    half(src.height),
                    if three_d { half(src.depth) } else { 1 },
                );
                let mut dst = TexImage::new(size, src.internal_format, src.base, src.storage)?;
                box_filter(&src, &mut dst);
                level += 1;
                self.set_image(face, level, dst.clone());
                src = dst;
            }
        }
        Ok(())
    }
}

/// Averages 2x2x2 (or fewer, along dimensions of size 1) source texels into each destination
/// texel. Unsigned-normalised storage is averaged on the integer values with rounding, as
/// GL implementations filter 8-bit images.
fn box_filter(src: &TexImage, dst: &mut TexImage) {
    let step = |s: u32, d: u32| if s > d { 2 } else { 1 };
    let (sx, sy, sz) = (
        step(src.width, dst.width),
        step(src.height, dst.height),
        step(src.depth, dst.depth),
    );
    let scale = match src.storage {
        Storage::Unorm8 => Some(255.0f32),
        Storage::Unorm16 => Some(65535.0),
        _ => None,
    };
    let count = (sx * sy * sz) as f32;
    for z in 0..dst.depth {
        for y in 0..dst.height {
            for x in 0..dst.width {
                let mut acc = [0.0f32; 4];
                for dz in 0..sz {
                    for dy in 0..sy {
                        for dx in 0..sx {
                            let t = src.texel(x * sx + dx, y * sy + dy, z * sz + dz);
                            for c in 0..4 {
                                acc[c] += match scale {
                                    Some(s) => (t[c] * s).round(),
                                    None => t[c],
                                };
                            }
                        }
                    }
                }
                let v = acc.map(|a| match scale {
                    Some(s) => (a / count).round() / s,
                    None => src.storage.quantize(a / count),
                });
                let i = ((z * dst.height + y) * dst.width + x) as usize;
                dst.texels[i] = v;
            }
        }
    }
}

/// `x.round() as u8` for `0 <= x <= 255` without the libm call `f32::round` is on a baseline
/// x86-64 target: the truncation plus one when the remainder (exact below 2^23) is at least
/// one half.
#[inline]
fn round_to_byte(x: f32) -> u8 {
    let t = x as u8;
    if x - f32::from(t) >= 0.5 {
        t + 1
    } else {
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::texture::params::MinFilter;

    #[test]
    fn byte_rounding_is_f32_round() {
        for i in 0..=255 * 64 {
            let x = i as f32 / 64.0;
            assert_eq!(round_to_byte(x), x.round() as u8, "{x}");
        }
        assert_eq!(round_to_byte(0.49999997), 0);
        assert_eq!(round_to_byte(254.5), 255);
    }

    fn img(w: u32, h: u32, v: f32) -> TexImage {
        let mut i = TexImage::new((w, h, 1), gl::RGBA8, BaseFormat::Rgba, Storage::Unorm8).unwrap();
        i.texels.fill([v; 4]);
        i
    }

    #[test]
    fn completeness_requires_the_whole_chain() {
        let mut t = TextureObject::new(Some(TexTarget::D2));
        assert!(!t.is_complete(), "no image");
        t.set_image(0, 0, img(4, 2, 0.0));
        assert!(!t.is_complete(), "default min filter needs mipmaps");
        t.set_image(0, 1, img(2, 1, 0.0));
        assert!(!t.is_complete(), "level 2 missing");
        t.set_image(0, 2, img(1, 1, 0.0));
        assert_eq!(t.complete_levels(), Some((0, 2)));
        t.set_image(0, 1, img(2, 2, 0.0));
        assert!(!t.is_complete(), "wrong level size");
        t.params.min_filter = MinFilter::Linear;
        assert_eq!(t.complete_levels(), Some((0, 0)));
        t.params.min_filter = MinFilter::LinearMipmapLinear;
        t.params.max_level = 0;
        assert_eq!(
            t.complete_levels(),
            Some((0, 0)),
            "max level 0 needs only the base"
        );
    }

    #[test]
    fn cube_maps_need_six_square_faces() {
        let mut t = TextureObject::new(Some(TexTarget::Cube));
        t.params.min_filter = MinFilter::Nearest;
        for f in 0..5 {
            t.set_image(f, 0, img(2, 2, 0.0));
        }
        assert!(!t.is_complete());
        t.set_image(5, 0, img(2, 1, 0.0));
        assert!(!t.is_complete());
        t.set_image(5, 0, img(2, 2, 0.0));
        assert!(t.is_complete());
    }

    #[test]
    fn box_filter_rounds_unorm8() {
        let mut t = TextureObject::new(Some(TexTarget::D2));
        let mut base = img(2, 2, 0.0);
        // 10 + 11 + 11 + 11 = 43 -> 43 / 4 = 10.75 -> 11.
        base.texels = vec![
            [10.0 / 255.0; 4],
            [11.0 / 255.0; 4],
            [11.0 / 255.0; 4],
            [11.0 / 255.0; 4],
        ];
        t.set_image(0, 0, base);
        t.generate_mipmaps().unwrap();
        let l1 = t.image(0, 1).unwrap();
        assert_eq!((l1.width, l1.height), (1, 1));
        assert_eq!(l1.texels[0][0], 11.0 / 255.0);
        assert!(t.is_complete());
    }

    #[test]
    fn npot_generation_sizes() {
        let mut t = TextureObject::new(Some(TexTarget::D2));
        t.set_image(0, 0, img(5, 3, 0.5));
        t.generate_mipmaps().unwrap();
        let sizes: Vec<_> = (1..4)
            .map(|l| t.image(0, l).map(|i| (i.width, i.height)))
            .collect();
        assert_eq!(sizes, vec![Some((2, 1)), Some((1, 1)), None]);
        assert!(t.is_complete());
    }
}
