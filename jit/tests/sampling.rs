//! Texture sampling against values worked out by hand from GL 2.1 section 3.8.8: wrap modes,
//! GL_CLAMP's border blend, mipmap selection from explicit and implicit LOD, cube face
//! selection (table 3.21), depth comparison and DEPTH_TEXTURE_MODE, completeness.

use std::sync::Arc;

use tessera_glsl::ir::TexDim;
use tessera_jit::sample::{
    BoundTexture, CompareFunc, DepthMode, Filter, Image, Lod, SamplerState, TexTarget, TexelData,
    Texture, Wrap,
};
use tessera_jit::{SamplerTable, SamplerUse};

fn use_of(dim: TexDim, shadow: bool) -> SamplerUse {
    SamplerUse {
        stage: tessera_glsl::Stage::Fragment,
        name: "t".into(),
        unit_entry: 0,
        element: 0,
        dim,
        shadow,
    }
}

fn rgba(texels: &[[f32; 4]], w: u32, h: u32, d: u32) -> Image {
    Image {
        width: w,
        height: h,
        depth: d,
        data: TexelData::Rgba32F(texels.to_vec()),
    }
}

fn table(dim: TexDim, shadow: bool, tex: Texture, st: SamplerState) -> SamplerTable {
    let t = Arc::new(tex);
    SamplerTable::new(&[use_of(dim, shadow)], |_| {
        Some(BoundTexture::new(Arc::clone(&t), st))
    })
}

/// Samples lane 0 with the given components (all lanes equal, so derivatives are zero).
fn one(t: &SamplerTable, comps: [f32; 4], lod: Lod) -> [f32; 4] {
    let c = comps.map(|x| [x; 8]);
    let r = t.sample(0, &c, lod);
    [r[0][0], r[1][0], r[2][0], r[3][0]]
}

/// A 4x1 2D texture whose texel i has red = i + 1.
fn strip(wrap: Wrap, filter: Filter) -> SamplerTable {
    let texels: Vec<[f32; 4]> = (0..4).map(|i| [i as f32 + 1.0, 0.0, 0.0, 1.0]).collect();
    let st = SamplerState {
        wrap: [wrap; 3],
        min_filter: filter,
        mag_filter: filter,
        border: [10.0, 0.0, 0.0, 1.0],
        ..SamplerState::default()
    };
    table(
        TexDim::D2,
        false,
        Texture::new(TexTarget::D2, vec![rgba(&texels, 4, 1, 1)]).expect("tex"),
        st,
    )
}

#[test]
fn nearest_wrap_modes() {
    let red = |w, s: f32| {
        one(
            &strip(w, Filter::Nearest),
            [s, 0.5, 0.0, 0.0],
            Lod::Explicit,
        )[0]
    };
    // REPEAT: s = 1.1 is texel 0, s = -0.1 texel 3.
    assert_eq!(red(Wrap::Repeat, 1.1), 1.0);
    assert_eq!(red(Wrap::Repeat, -0.1), 4.0);
    // MIRRORED_REPEAT: 1.1 mirrors to 0.9 (texel 3), -0.1 to 0.1 (texel 0).
    assert_eq!(red(Wrap::MirroredRepeat, 1.1), 4.0);
    assert_eq!(red(Wrap::MirroredRepeat, -0.1), 1.0);
    // CLAMP_TO_EDGE and CLAMP stay on the edge texels; s = 1 is the last texel.
    assert_eq!(red(Wrap::ClampToEdge, 1.7), 4.0);
    assert_eq!(red(Wrap::Clamp, 1.0), 4.0);
    assert_eq!(red(Wrap::Clamp, -3.0), 1.0);
    // CLAMP_TO_BORDER: beyond half a texel outside, the border colour.
    assert_eq!(red(Wrap::ClampToBorder, 1.2), 10.0);
    assert_eq!(red(Wrap::ClampToBorder, 0.99), 4.0);
}

#[test]
fn linear_filtering_and_gl_clamp_border() {
    let red = |w, s: f32| one(&strip(w, Filter::Linear), [s, 0.5, 0.0, 0.0], Lod::Explicit)[0];
    // Between texel centres 0.125 and 0.375: halfway at 0.25.
    assert_eq!(red(Wrap::ClampToEdge, 0.25), 1.5);
    // GL_CLAMP at s = 0: u = -0.5, half border (10) and half texel 0 (1).
    assert_eq!(red(Wrap::Clamp, 0.0), 5.5);
    // CLAMP_TO_EDGE at s = 0 never sees the border.
    assert_eq!(red(Wrap::ClampToEdge, 0.0), 1.0);
    // REPEAT at s = 0 blends texel 3 and texel 0.
    assert_eq!(red(Wrap::Repeat, 0.0), 2.5);
}

/// An 8x8 texture with constant levels: 8x8 = 1, 4x4 = 2, 2x2 = 3, 1x1 = 4 (red).
fn mipmapped(filter: Filter) -> SamplerTable {
    let levels = (0..4)
        .map(|l| {
            let n = 8 >> l;
            rgba(
                &vec![[l as f32 + 1.0, 0.0, 0.0, 1.0]; (n * n) as usize],
                n,
                n,
                1,
            )
        })
        .collect();
    let st = SamplerState {
        min_filter: filter,
        mag_filter: Filter::Nearest,
        ..SamplerState::default()
    };
    table(
        TexDim::D2,
        false,
        Texture::new(TexTarget::D2, levels).expect("tex"),
        st,
    )
}

#[test]
fn mipmap_level_selection() {
    let at = |f, lod: f32| one(&mipmapped(f), [0.3, 0.3, lod, 0.0], Lod::Explicit)[0];
    // *_MIPMAP_NEAREST: lambda <= 0.5 is the base level, else ceil(lambda + 0.5) - 1.
    assert_eq!(at(Filter::NearestMipmapNearest, 0.4), 1.0);
    assert_eq!(at(Filter::NearestMipmapNearest, 1.2), 2.0);
    assert_eq!(at(Filter::NearestMipmapNearest, 1.6), 3.0);
    assert_eq!(at(Filter::NearestMipmapNearest, 9.0), 4.0);
    // *_MIPMAP_LINEAR: floor(lambda) and the next level, weighted by frac(lambda).
    assert_eq!(at(Filter::LinearMipmapLinear, 1.25), 2.25);
    assert_eq!(at(Filter::NearestMipmapLinear, 2.5), 3.5);
    // Magnification (lambda <= 0): the base level.
    assert_eq!(at(Filter::LinearMipmapLinear, -2.0), 1.0);
}

#[test]
fn implicit_lod_from_quad_derivatives() {
    // s steps 2/8 per pixel in x (2 texels at level 0): rho = 2, lambda = 1 -> level 1.
    let t = mipmapped(Filter::NearestMipmapNearest);
    let mut c = [[0.0f32; 8]; 4];
    c[0] = std::array::from_fn(|l| 0.1 + 0.25 * (l & 3) as f32);
    c[1] = std::array::from_fn(|l| 0.1 + 0.125 * (l >> 2) as f32);
    let r = t.sample(0, &c, Lod::Implicit);
    assert_eq!(r[0], [2.0; 8]);
    // A bias of +1 moves every lane one level down the chain.
    c[2] = [1.0; 8];
    let r = t.sample(0, &c, Lod::Bias);
    assert_eq!(r[0], [3.0; 8]);
}

#[test]
fn explicit_gradients_select_the_level() {
    // Coordinates, then d/dx of s and t, then d/dy of s and t (`*GradARB`), per lane.
    let t = mipmapped(Filter::NearestMipmapNearest);
    let at = |dx: [f32; 2], dy: [f32; 2]| {
        let c = [
            [0.3; 8], [0.3; 8], [dx[0]; 8], [dx[1]; 8], [dy[0]; 8], [dy[1]; 8],
        ];
        t.sample(0, &c, Lod::Grad)[0][0]
    };
    // rho = max(|d/dx|, |d/dy|) in texels of the 8x8 base: 2 -> lambda 1 -> level 1.
    assert_eq!(at([0.25, 0.0], [0.0, 0.125]), 2.0);
    // rho = 8 along y: lambda 3, the last level.
    assert_eq!(at([0.0, 0.0], [0.0, 1.0]), 4.0);
    // Zero gradients magnify: the base level.
    assert_eq!(at([0.0, 0.0], [0.0, 0.0]), 1.0);
    // The quad derivatives of `implicit_lod_from_quad_derivatives`, given explicitly, choose
    // what the implicit rule chooses from the lanes.
    let mut c = vec![[0.0f32; 8]; 6];
    c[0] = std::array::from_fn(|l| 0.1 + 0.25 * (l & 3) as f32);
    c[1] = std::array::from_fn(|l| 0.1 + 0.125 * (l >> 2) as f32);
    let implicit = t.sample(0, &c[..2], Lod::Implicit);
    (c[2], c[5]) = ([0.25; 8], [0.125; 8]);
    assert_eq!(t.sample(0, &c, Lod::Grad), implicit);
}

#[test]
fn cube_face_selection() {
    // Face k has red = k (+X, -X, +Y, -Y, +Z, -Z).
    let texels: Vec<[f32; 4]> = (0..6)
        .flat_map(|f| std::iter::repeat_n([f as f32, 0.0, 0.0, 1.0], 4))
        .collect();
    let st = SamplerState {
        min_filter: Filter::Nearest,
        mag_filter: Filter::Nearest,
        ..SamplerState::default()
    };
    let t = table(
        TexDim::Cube,
        false,
        Texture::new(TexTarget::Cube, vec![rgba(&texels, 2, 2, 6)]).expect("cube"),
        st,
    );
    for (dir, face) in [
        ([1.0, 0.2, -0.3], 0.0),
        ([-1.0, 0.5, 0.5], 1.0),
        ([0.1, 2.0, 0.3], 2.0),
        ([0.1, -2.0, 0.3], 3.0),
        ([0.2, 0.1, 5.0], 4.0),
        ([0.2, 0.1, -5.0], 5.0),
    ] {
        assert_eq!(
            one(&t, [dir[0], dir[1], dir[2], 0.0], Lod::Explicit)[0],
            face,
            "{dir:?}"
        );
    }
}

#[test]
fn cube_face_coordinates_follow_table_3_21() {
    // +X face, direction (1, 0.2, -0.3): sc = -rz = 0.3, tc = -ry = -0.2, so (s, t) =
    // (0.65, 0.4): texel (2, 1) of a 4x4 face whose texel (x, y) has red = x, green = y.
    let texels: Vec<[f32; 4]> = (0..6 * 16)
        .map(|i| [(i % 4) as f32, ((i / 4) % 4) as f32, 0.0, 1.0])
        .collect();
    let st = SamplerState {
        min_filter: Filter::Nearest,
        mag_filter: Filter::Nearest,
        ..SamplerState::default()
    };
    let t = table(
        TexDim::Cube,
        false,
        Texture::new(TexTarget::Cube, vec![rgba(&texels, 4, 4, 6)]).expect("cube"),
        st,
    );
    assert_eq!(
        one(&t, [1.0, 0.2, -0.3, 0.0], Lod::Explicit),
        [2.0, 1.0, 0.0, 1.0]
    );
}

fn depth_table(mode: DepthMode, compare: Option<CompareFunc>) -> SamplerTable {
    let img = Image {
        width: 1,
        height: 1,
        depth: 1,
        data: TexelData::Depth(vec![0.5]),
    };
    let st = SamplerState {
        min_filter: Filter::Nearest,
        mag_filter: Filter::Nearest,
        compare,
        depth_mode: mode,
        ..SamplerState::default()
    };
    table(
        TexDim::D2,
        true,
        Texture::new(TexTarget::D2, vec![img]).expect("depth"),
        st,
    )
}

#[test]
fn depth_comparison_and_texture_mode() {
    let t = depth_table(DepthMode::Luminance, Some(CompareFunc::LEqual));
    assert_eq!(
        one(&t, [0.5, 0.5, 0.4, 0.0], Lod::Explicit),
        [1.0, 1.0, 1.0, 1.0]
    );
    assert_eq!(
        one(&t, [0.5, 0.5, 0.6, 0.0], Lod::Explicit),
        [0.0, 0.0, 0.0, 1.0]
    );
    let t = depth_table(DepthMode::Alpha, Some(CompareFunc::Greater));
    assert_eq!(
        one(&t, [0.5, 0.5, 0.6, 0.0], Lod::Explicit),
        [0.0, 0.0, 0.0, 1.0]
    );
    let t = depth_table(DepthMode::Intensity, None);
    assert_eq!(one(&t, [0.5, 0.5, 0.9, 0.0], Lod::Explicit), [0.5; 4]);
}

#[test]
fn incomplete_and_unbound_textures_sample_as_opaque_black() {
    // A mipmap filter with only level 0 of an 8x8 texture: incomplete.
    let img = rgba(&[[1.0; 4]; 64], 8, 8, 1);
    let bt = BoundTexture::new(
        Arc::new(Texture::new(TexTarget::D2, vec![img]).expect("tex")),
        SamplerState::default(),
    );
    assert!(!bt.is_complete());
    let t = SamplerTable::new(&[use_of(TexDim::D2, false)], |_| Some(bt.clone()));
    assert_eq!(
        one(&t, [0.5, 0.5, 0.0, 0.0], Lod::Explicit),
        [0.0, 0.0, 0.0, 1.0]
    );
    let t = SamplerTable::new(&[use_of(TexDim::D2, false)], |_| None);
    assert_eq!(
        one(&t, [0.5, 0.5, 0.0, 0.0], Lod::Explicit),
        [0.0, 0.0, 0.0, 1.0]
    );
    // A texture of the wrong target is not bound.
    let img3 = rgba(&[[1.0; 4]; 8], 2, 2, 2);
    let t3 = Arc::new(Texture::new(TexTarget::D3, vec![img3]).expect("3d"));
    let t = SamplerTable::new(&[use_of(TexDim::D2, false)], |_| {
        Some(BoundTexture::new(Arc::clone(&t3), SamplerState::default()))
    });
    assert_eq!(
        one(&t, [0.5, 0.5, 0.0, 0.0], Lod::Explicit),
        [0.0, 0.0, 0.0, 1.0]
    );
}

#[test]
fn rectangle_textures_use_texel_coordinates() {
    let texels: Vec<[f32; 4]> = (0..8).map(|i| [i as f32, 0.0, 0.0, 1.0]).collect();
    let st = SamplerState {
        min_filter: Filter::Nearest,
        mag_filter: Filter::Nearest,
        wrap: [Wrap::ClampToEdge; 3],
        ..SamplerState::default()
    };
    let t = table(
        TexDim::Rect,
        false,
        Texture::new(TexTarget::Rect, vec![rgba(&texels, 4, 2, 1)]).expect("rect"),
        st,
    );
    assert_eq!(one(&t, [2.5, 1.5, 0.0, 0.0], Lod::Explicit)[0], 6.0);
    assert_eq!(one(&t, [9.0, -3.0, 0.0, 0.0], Lod::Explicit)[0], 3.0);
}

#[test]
fn rgba8_texels_are_normalised() {
    let img = Image {
        width: 1,
        height: 1,
        depth: 1,
        data: TexelData::Rgba8(vec![[255, 0, 51, 102]]),
    };
    let st = SamplerState {
        min_filter: Filter::Nearest,
        ..SamplerState::default()
    };
    let t = table(
        TexDim::D2,
        false,
        Texture::new(TexTarget::D2, vec![img]).expect("tex"),
        st,
    );
    assert_eq!(
        one(&t, [0.5, 0.5, 0.0, 0.0], Lod::Explicit),
        [1.0, 0.0, 0.2, 0.4]
    );
}

#[test]
fn bad_texture_shapes_are_errors() {
    assert!(Texture::new(TexTarget::D2, vec![]).is_err());
    assert!(Texture::new(TexTarget::D2, vec![rgba(&[[0.0; 4]; 3], 2, 2, 1)]).is_err());
    assert!(Texture::new(TexTarget::Cube, vec![rgba(&[[0.0; 4]; 8], 2, 2, 2)]).is_err());
}

#[test]
fn base_level_above_max_level_is_incomplete() {
    let levels = (0..4)
        .map(|l| rgba(&vec![[1.0; 4]; 64 >> (2 * l)], 8 >> l, 8 >> l, 1))
        .collect();
    let tex = Arc::new(Texture::new(TexTarget::D2, levels).expect("tex"));
    let st = SamplerState {
        base_level: 2,
        max_level: 1,
        ..SamplerState::default()
    };
    assert!(!BoundTexture::new(Arc::clone(&tex), st).is_complete());
    let st = SamplerState {
        base_level: 2,
        ..SamplerState::default()
    };
    assert!(BoundTexture::new(tex, st).is_complete());
}
