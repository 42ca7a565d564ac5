//! Pixel operations: the raster position, `glDrawPixels`, `glBitmap`, `glCopyPixels`,
//! `glReadPixels` with every format and type, pixel transfer and maps, `glRect` and the
//! accumulation buffer, against values computed here from the GL 2.1 specification and,
//! for the fractional zoom factors where implementations differ, against Mesa's llvmpipe
//! (`libOSMesa.so.8` driven by `tests/pixels/llvmpipe_zoom.c`).

use tessera_engine::{gl, Context, GlError};

const W: u32 = 32;

fn ctx() -> Context {
    let mut c = Context::with_framebuffer(W, W, true);
    c.clear_color(0.0, 0.0, 0.0, 0.0);
    c.clear(gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT | gl::STENCIL_BUFFER_BIT);
    c.pixel_store_i(gl::UNPACK_ALIGNMENT, 1);
    c.pixel_store_i(gl::PACK_ALIGNMENT, 1);
    c
}

fn px(c: &Context, x: u32, y: u32) -> [u8; 4] {
    let v = c.read_pixels_rgba8(x, y, 1, 1);
    [v[0], v[1], v[2], v[3]]
}

/// The 5x4 test image of `llvmpipe_zoom.c`: pixel (i, j) is (40i + 20, 50j + 30, 7i + 11j, 255).
fn image() -> Vec<u8> {
    let mut v = Vec::new();
    for j in 0..4u8 {
        for i in 0..5u8 {
            v.extend_from_slice(&[40 * i + 20, 50 * j + 30, 7 * i + 11 * j, 255]);
        }
    }
    v
}

fn image_px(i: usize, j: usize) -> [u8; 4] {
    let v = image();
    let k = 4 * (j * 5 + i);
    [v[k], v[k + 1], v[k + 2], v[k + 3]]
}

// ---------------------------------------------------------------------------------------
// Raster position.

#[test]
fn raster_pos_of_a_known_matrix() {
    let mut c = ctx();
    c.matrix_mode(gl::PROJECTION);
    c.load_identity();
    c.ortho(-10.0, 10.0, -10.0, 10.0, -10.0, 10.0);
    c.matrix_mode(gl::MODELVIEW);
    c.load_identity();
    c.translate_f(1.0, 2.0, -3.0);
    c.raster_pos_3f(1.0, 1.0, 0.0);
    // eye = (2, 3, -3); ortho: clip = (0.2, 0.3, 0.3, 1) (z_clip = -z_eye / 10);
    // window = ((0.2 + 1) * 16, (0.3 + 1) * 16, (0.3 + 1) / 2) with the 32x32 viewport.
    let p = c.get_floatv(gl::CURRENT_RASTER_POSITION);
    let want = [19.2f32, 20.8, 0.65, 1.0];
    for k in 0..4 {
        // f32 arithmetic through two matrices: a few ulps of 20.
        assert!((p[k] - want[k]).abs() < 1e-5, "{p:?} vs {want:?}");
    }
    assert_eq!(c.get_booleanv(gl::CURRENT_RASTER_POSITION_VALID), [true]);
    let d = c.get_floatv(gl::CURRENT_RASTER_DISTANCE)[0];
    assert!((d - 22f32.sqrt()).abs() < 1e-5, "distance {d}");
    // The unlit raster colour is the current colour; texture coordinates pass the identity
    // texture matrix.
    c.color_4f(0.25, 0.5, 0.75, 1.0);
    c.tex_coord_4f(0.1, 0.2, 0.3, 0.4);
    c.raster_pos_2i(0, 0);
    assert_eq!(
        c.get_floatv(gl::CURRENT_RASTER_COLOR),
        [0.25, 0.5, 0.75, 1.0]
    );
    assert_eq!(
        c.get_floatv(gl::CURRENT_RASTER_TEXTURE_COORDS),
        [0.1, 0.2, 0.3, 0.4]
    );
    assert_eq!(c.get_error(), None);
}

#[test]
fn raster_pos_outside_the_view_volume_is_invalid_and_bitmaps_then_do_nothing() {
    let mut c = ctx();
    c.raster_pos_2f(0.5, 0.5);
    let before = c.get_floatv(gl::CURRENT_RASTER_POSITION);
    c.raster_pos_2f(1.5, 0.0);
    assert_eq!(c.get_booleanv(gl::CURRENT_RASTER_POSITION_VALID), [false]);
    // Invalid: a bitmap neither draws nor moves the raster position.
    c.bitmap(1, 1, 0.0, 0.0, 5.0, 5.0, &[0x80]);
    assert_eq!(c.get_floatv(gl::CURRENT_RASTER_POSITION), before);
    assert_eq!(c.get_error(), None);
    // A user clip plane cuts it too: x >= 0 in eye space rejects x = -0.5.
    c.clip_plane(gl::CLIP_PLANE0, &[1.0, 0.0, 0.0, 0.0]);
    c.enable(gl::CLIP_PLANE0);
    c.raster_pos_2f(-0.5, 0.0);
    assert_eq!(c.get_booleanv(gl::CURRENT_RASTER_POSITION_VALID), [false]);
    c.raster_pos_2f(0.5, 0.0);
    assert_eq!(c.get_booleanv(gl::CURRENT_RASTER_POSITION_VALID), [true]);
    // glWindowPos is always valid.
    c.raster_pos_2f(2.0, 0.0);
    c.window_pos_3f(4.5, 6.0, 2.0);
    assert_eq!(c.get_booleanv(gl::CURRENT_RASTER_POSITION_VALID), [true]);
    // z is clamped to [0, 1] before the depth range.
    assert_eq!(
        c.get_floatv(gl::CURRENT_RASTER_POSITION),
        [4.5, 6.0, 1.0, 1.0]
    );
}

#[test]
fn lit_raster_colour_is_the_lighting_equation() {
    let mut c = ctx();
    c.enable(gl::LIGHTING);
    c.enable(gl::LIGHT0);
    let dir = [0.0f32, 0.6, 0.8, 0.0];
    let diffuse = [0.5f32, 0.25, 1.0, 1.0];
    c.light_fv(gl::LIGHT0, gl::POSITION, &dir);
    c.light_fv(gl::LIGHT0, gl::DIFFUSE, &diffuse);
    c.normal_3f(0.0, 0.0, 1.0);
    c.raster_pos_2f(0.0, 0.0);
    // Equation 2.1 with the default material (ambient 0.2, diffuse 0.8, specular 0,
    // emission 0), global ambient 0.2, light 0 ambient 0: 0.2 * 0.2 + 0.8 * d * (n . L)
    // with n . L = 0.8; alpha is the diffuse material's.
    let want: Vec<f32> = (0..3)
        .map(|k| 0.2 * 0.2 + 0.8 * diffuse[k] * 0.8)
        .chain([1.0])
        .collect();
    let got = c.get_floatv(gl::CURRENT_RASTER_COLOR);
    for k in 0..4 {
        // f32 shading in the generated stage: well under one 8-bit step.
        assert!((got[k] - want[k]).abs() < 1e-5, "{got:?} vs {want:?}");
    }
}

#[test]
fn raster_pos_through_a_vertex_shader() {
    let mut c = ctx();
    let vs =
        "uniform vec2 off; void main() { gl_Position = vec4(gl_Vertex.xy * 0.5 + off, 0.0, 1.0); \
              gl_FrontColor = vec4(0.5, 0.25, 1.0, 0.75); gl_TexCoord[1] = vec4(1, 2, 3, 4); \
              gl_FogFragCoord = 7.0; }";
    // The fragment shader reads none of the varyings checked but the colour: the raster
    // position keeps them all the same.
    let fs = "void main() { gl_FragColor = gl_Color; }";
    let p = {
        let s1 = c.create_shader(gl::VERTEX_SHADER);
        c.shader_source(s1, &[vs]);
        c.compile_shader(s1);
        let s2 = c.create_shader(gl::FRAGMENT_SHADER);
        c.shader_source(s2, &[fs]);
        c.compile_shader(s2);
        let p = c.create_program();
        c.attach_shader(p, s1);
        c.attach_shader(p, s2);
        c.link_program(p);
        p
    };
    c.use_program(p);
    c.raster_pos_2f(1.0, -1.0);
    // (0.5, -0.5) in NDC on the 32x32 viewport.
    assert_eq!(
        c.get_floatv(gl::CURRENT_RASTER_POSITION),
        [24.0, 8.0, 0.5, 1.0]
    );
    assert_eq!(
        c.get_floatv(gl::CURRENT_RASTER_COLOR),
        [0.5, 0.25, 1.0, 0.75]
    );
    assert_eq!(c.get_floatv(gl::CURRENT_RASTER_DISTANCE), [7.0]);
    c.active_texture(gl::TEXTURE1);
    assert_eq!(
        c.get_floatv(gl::CURRENT_RASTER_TEXTURE_COORDS),
        [1.0, 2.0, 3.0, 4.0]
    );
    // A new uniform value moves it: x = (0.5 + 0.25 + 1) * 16.
    let loc = c.get_uniform_location(p, "off");
    c.uniform_2f(loc, 0.25, 0.0);
    c.raster_pos_2f(1.0, -1.0);
    assert_eq!(
        c.get_floatv(gl::CURRENT_RASTER_POSITION),
        [28.0, 8.0, 0.5, 1.0]
    );
    assert_eq!(c.get_error(), None);
}

// ---------------------------------------------------------------------------------------
// glDrawPixels and zoom.

#[test]
fn draw_pixels_reads_back_exactly() {
    let mut c = ctx();
    c.window_pos_2i(3, 4);
    c.draw_pixels(5, 4, gl::RGBA, gl::UNSIGNED_BYTE, &image());
    assert_eq!(c.get_error(), None);
    for j in 0..4 {
        for i in 0..5 {
            assert_eq!(px(&c, 3 + i, 4 + j), image_px(i as usize, j as usize));
        }
    }
    // Nothing outside the rectangle.
    assert_eq!(px(&c, 2, 4), [0; 4]);
    assert_eq!(px(&c, 8, 4), [0; 4]);
    assert_eq!(px(&c, 3, 8), [0; 4]);
    let back = c.read_pixels(3, 4, 5, 4, gl::RGBA, gl::UNSIGNED_BYTE);
    assert_eq!(back, image());
}

#[test]
fn zoom_by_two_and_minus_one_pixel_by_pixel() {
    let mut c = ctx();
    c.window_pos_2i(2, 3);
    c.pixel_zoom(2.0, 2.0);
    c.draw_pixels(5, 4, gl::RGBA, gl::UNSIGNED_BYTE, &image());
    // Section 3.6.5: pixel (i, j) covers the centres in [2 + 2i, 4 + 2i) x [3 + 2j, 5 + 2j).
    for y in 0..W {
        for x in 0..W {
            let inside = (2..12).contains(&x) && (3..11).contains(&y);
            let want = if inside {
                image_px(((x - 2) / 2) as usize, ((y - 3) / 2) as usize)
            } else {
                [0; 4]
            };
            assert_eq!(px(&c, x, y), want, "zoom 2 at ({x}, {y})");
        }
    }
    let mut c = ctx();
    c.window_pos_2i(20, 30);
    c.pixel_zoom(-1.0, -1.0);
    c.draw_pixels(5, 4, gl::RGBA, gl::UNSIGNED_BYTE, &image());
    // Pixel (i, j) covers [19 - i, 20 - i) x [29 - j, 30 - j): mirrored in both axes.
    for y in 0..W {
        for x in 0..W {
            let inside = (15..20).contains(&x) && (26..30).contains(&y);
            let want = if inside {
                image_px((19 - x) as usize, (29 - y) as usize)
            } else {
                [0; 4]
            };
            assert_eq!(px(&c, x, y), want, "zoom -1 at ({x}, {y})");
        }
    }
}

/// Runs `llvmpipe_zoom.c` (compiled with `cc` against libOSMesa) for `scene`: its output,
/// or `None` when the compiler or the library is missing.
fn llvmpipe_output(scene: &str) -> Option<String> {
    // Built once per test binary: the tests run in parallel and must not race on the file.
    static EXE: std::sync::OnceLock<Option<std::path::PathBuf>> = std::sync::OnceLock::new();
    let exe = EXE
        .get_or_init(|| {
            let exe = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("llvmpipe_zoom");
            let src = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/pixels/llvmpipe_zoom.c");
            let built = std::process::Command::new("cc")
                .args([src, "-lOSMesa", "-o"])
                .arg(&exe)
                .status()
                .ok()?
                .success();
            built.then_some(exe)
        })
        .as_ref()?;
    let out = std::process::Command::new(exe).arg(scene).output().ok()?;
    if !out.status.success() {
        return None;
    }
    String::from_utf8(out.stdout).ok()
}

/// The 32x32 image `llvmpipe_zoom.c` prints for `scene`.
fn llvmpipe(scene: &str) -> Option<Vec<[u8; 4]>> {
    let text = llvmpipe_output(scene)?;
    let mut pixels = Vec::new();
    for line in text.lines() {
        for k in (0..line.len()).step_by(8) {
            let b = |o: usize| u8::from_str_radix(&line[k + o..k + o + 2], 16).unwrap();
            pixels.push([b(0), b(2), b(4), b(6)]);
        }
    }
    (pixels.len() == (W * W) as usize).then_some(pixels)
}

/// Whether window coordinate `p` (a pixel centre `p + 0.5`) lies exactly on an inner
/// boundary between zoomed pixels starting at `origin` with factor `z`.
fn on_boundary(p: u32, origin: f32, z: f32) -> bool {
    let t = (p as f64 + 0.5 - origin as f64) / z as f64;
    t > 0.0 && t.fract() == 0.0
}

/// Compares the engine's image with llvmpipe's: equal everywhere except at centres exactly
/// on an inner boundary of a zoomed pixel (`on_boundary` of the draws listed), where
/// llvmpipe's interpolated texture coordinate rounds either way. Returns the mismatches.
fn compare_with_llvmpipe(c: &Context, want: &[[u8; 4]], draws: &[([f32; 2], [f32; 2])]) -> usize {
    let mut tied = 0;
    for y in 0..W {
        for x in 0..W {
            let got = px(c, x, y);
            let w = want[(y * W + x) as usize];
            if got == w {
                continue;
            }
            let tie = draws
                .iter()
                .any(|(o, z)| on_boundary(x, o[0], z[0]) || on_boundary(y, o[1], z[1]));
            assert!(tie, "({x}, {y}): tessera {got:?}, llvmpipe {w:?}");
            tied += 1;
        }
    }
    tied
}

#[test]
fn fractional_zoom_matches_llvmpipe() {
    let Some(want) = llvmpipe("draw") else {
        println!("cc or libOSMesa missing: skipped");
        return;
    };
    let mut c = ctx();
    c.window_pos_2f(3.3, 20.6);
    c.pixel_zoom(1.5, -1.25);
    c.draw_pixels(5, 4, gl::RGBA, gl::UNSIGNED_BYTE, &image());
    c.window_pos_2f(12.7, 2.2);
    c.pixel_zoom(2.5, 1.75);
    c.draw_pixels(5, 4, gl::RGBA, gl::UNSIGNED_BYTE, &image());
    // Mesa rounds the raster position to (3, 21) and (13, 2).
    let tied = compare_with_llvmpipe(
        &c,
        &want,
        &[([3.0, 21.0], [1.5, -1.25]), ([13.0, 2.0], [2.5, 1.75])],
    );
    println!("{tied} pixels differ, all on exact zoom boundaries");
}

#[test]
fn copy_pixels_with_zoom_matches_llvmpipe() {
    let Some(want) = llvmpipe("copy") else {
        println!("cc or libOSMesa missing: skipped");
        return;
    };
    let mut c = ctx();
    c.window_pos_2f(2.0, 2.0);
    c.draw_pixels(5, 4, gl::RGBA, gl::UNSIGNED_BYTE, &image());
    c.window_pos_2f(20.5, 3.25);
    c.pixel_zoom(1.5, 2.25);
    c.copy_pixels(2, 2, 5, 4, gl::COLOR);
    assert_eq!(c.get_error(), None);
    let tied = compare_with_llvmpipe(&c, &want, &[([21.0, 3.0], [1.5, 2.25])]);
    println!("{tied} pixels differ, all on exact zoom boundaries");
}

#[test]
fn draw_pixels_fragments_go_through_the_fragment_operations() {
    let mut c = ctx();
    // Depth: the rectangle is at the raster position's depth 0.5; a depth test against a
    // cleared 0.25 rejects it, LESS against 1.0 passes and writes 0.5.
    c.clear_depth(0.25);
    c.clear(gl::DEPTH_BUFFER_BIT);
    c.enable(gl::DEPTH_TEST);
    c.window_pos_3f(0.0, 0.0, 0.5);
    c.draw_pixels(1, 1, gl::RGBA, gl::UNSIGNED_BYTE, &[255, 0, 0, 255]);
    assert_eq!(px(&c, 0, 0), [0; 4]);
    c.clear_depth(1.0);
    c.clear(gl::DEPTH_BUFFER_BIT);
    c.draw_pixels(1, 1, gl::RGBA, gl::UNSIGNED_BYTE, &[255, 0, 0, 255]);
    assert_eq!(px(&c, 0, 0), [255, 0, 0, 255]);
    // 24-bit depth: 0.5 stores as round(0.5 * (2^24 - 1)) / (2^24 - 1).
    assert!((c.read_depth(0, 0) - 0.5).abs() < 1e-7);
    c.disable(gl::DEPTH_TEST);
    // Blending: src alpha 0.5 over red.
    c.enable(gl::BLEND);
    c.blend_func(gl::SRC_ALPHA, gl::ONE_MINUS_SRC_ALPHA);
    c.draw_pixels(1, 1, gl::RGBA, gl::UNSIGNED_BYTE, &[0, 0, 255, 128]);
    // 128/255 of blue over (1 - 128/255) of red, alpha 128/255 * 128/255 + 127/255.
    let a = 128.0f32 / 255.0;
    let want = [
        ((1.0 - a) * 255.0).round() as u8,
        0,
        (a * 255.0).round() as u8,
        ((a * a + (1.0 - a)) * 255.0).round() as u8,
    ];
    let got = px(&c, 0, 0);
    for k in 0..4 {
        // Blending in f32 then rounding: within one step.
        assert!(got[k].abs_diff(want[k]) <= 1, "{got:?} vs {want:?}");
    }
    c.disable(gl::BLEND);
    // Scissor and colour mask.
    c.enable(gl::SCISSOR_TEST);
    c.scissor(1, 0, 1, 1);
    c.color_mask(true, false, true, true);
    c.window_pos_2i(0, 0);
    c.draw_pixels(
        2,
        1,
        gl::RGBA,
        gl::UNSIGNED_BYTE,
        &[9, 9, 9, 9, 10, 20, 30, 40],
    );
    assert_eq!(px(&c, 1, 0), [10, 0, 30, 40]);
    assert_ne!(px(&c, 0, 0)[0], 9);
}

#[test]
fn depth_and_stencil_rectangles() {
    let mut c = ctx();
    c.window_pos_2i(1, 1);
    let depths = [0.25f32, 0.5, 0.75, 1.0];
    let bytes: Vec<u8> = depths.iter().flat_map(|d| d.to_ne_bytes()).collect();
    c.color_4f(0.0, 1.0, 0.0, 1.0);
    c.window_pos_2i(1, 1); // the raster colour is taken now
                           // Depth is written only with the depth test on (section 4.1.6).
    c.enable(gl::DEPTH_TEST);
    c.depth_func(gl::ALWAYS);
    c.draw_pixels(2, 2, gl::DEPTH_COMPONENT, gl::FLOAT, &bytes);
    c.disable(gl::DEPTH_TEST);
    assert_eq!(c.get_error(), None);
    for (k, d) in depths.iter().enumerate() {
        let (x, y) = (1 + k as u32 % 2, 1 + k as u32 / 2);
        // 24-bit storage: within 2^-24.
        assert!((c.read_depth(x, y) - d).abs() < 1e-7, "{k}");
        assert_eq!(px(&c, x, y), [0, 255, 0, 255]);
    }
    // Stencil: values written under the write mask 0x0f; the stencil test does not apply.
    c.enable(gl::STENCIL_TEST);
    c.stencil_func(gl::NEVER, 0, 0xff);
    c.stencil_mask(0x0f);
    c.window_pos_2i(10, 10);
    c.draw_pixels(
        3,
        1,
        gl::STENCIL_INDEX,
        gl::UNSIGNED_BYTE,
        &[0x12, 0x34, 0xff],
    );
    assert_eq!(c.read_stencil(10, 10), Some(0x02));
    assert_eq!(c.read_stencil(11, 10), Some(0x04));
    assert_eq!(c.read_stencil(12, 10), Some(0x0f));
    assert_eq!(c.read_stencil(13, 10), Some(0));
    // Read back through glReadPixels, with index shift and offset: (s << 1) + 1.
    c.pixel_transfer_i(gl::INDEX_SHIFT, 1);
    c.pixel_transfer_i(gl::INDEX_OFFSET, 1);
    let v = c.read_pixels(10, 10, 3, 1, gl::STENCIL_INDEX, gl::UNSIGNED_BYTE);
    assert_eq!(v, [5, 9, 31]);
    assert_eq!(c.get_error(), None);
    // Without a depth buffer, depth rectangles are an error.
    let mut c = Context::with_framebuffer(4, 4, false);
    c.draw_pixels(1, 1, gl::DEPTH_COMPONENT, gl::FLOAT, &[0; 4]);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
}

#[test]
fn pixel_transfer_scale_bias_and_maps() {
    let mut c = ctx();
    c.pixel_transfer_f(gl::RED_SCALE, 0.5);
    c.pixel_transfer_f(gl::GREEN_BIAS, 0.25);
    c.window_pos_2i(0, 0);
    c.draw_pixels(1, 1, gl::RGBA, gl::UNSIGNED_BYTE, &[204, 102, 51, 255]);
    // R = 0.8 * 0.5 = 0.4 -> 102; G = 0.4 + 0.25 = 0.65 -> 166 (165.75).
    assert_eq!(px(&c, 0, 0), [102, 166, 51, 255]);
    // Read-back applies the transfer again: R 0.4 * 0.5 = 0.2 -> 51; G 0.65 + 0.25 -> 230.
    let v = c.read_pixels(0, 0, 1, 1, gl::RGBA, gl::UNSIGNED_BYTE);
    assert_eq!(v, [51, 230, 51, 255]);
    c.pixel_transfer_f(gl::RED_SCALE, 1.0);
    c.pixel_transfer_f(gl::GREEN_BIAS, 0.0);
    // MAP_COLOR: a 2-entry R_TO_R map inverts red (entry round(r * 1)).
    c.pixel_map_fv(gl::PIXEL_MAP_R_TO_R, 2, &[1.0, 0.0]);
    c.pixel_transfer_i(gl::MAP_COLOR, 1);
    c.draw_pixels(1, 1, gl::RGBA, gl::UNSIGNED_BYTE, &[255, 10, 20, 255]);
    // G, B and A go through their 1-entry maps of 0.
    assert_eq!(px(&c, 0, 0), [0, 0, 0, 0]);
    c.pixel_transfer_i(gl::MAP_COLOR, 0);
    // Colour indices always go through I_TO_*: index 3 & (4 - 1) picks entry 3.
    c.pixel_map_fv(gl::PIXEL_MAP_I_TO_R, 4, &[0.0, 0.0, 0.0, 1.0]);
    c.pixel_map_usv(gl::PIXEL_MAP_I_TO_G, 4, &[0, 0, 0, 65535]);
    c.pixel_map_uiv(gl::PIXEL_MAP_I_TO_A, 4, &[0, 0, 0, u32::MAX]);
    c.draw_pixels(1, 1, gl::COLOR_INDEX, gl::UNSIGNED_BYTE, &[7]);
    assert_eq!(px(&c, 0, 0), [255, 255, 0, 255]);
    assert_eq!(
        c.get_pixel_mapfv(gl::PIXEL_MAP_I_TO_R),
        [0.0, 0.0, 0.0, 1.0]
    );
    assert_eq!(c.get_pixel_mapusv(gl::PIXEL_MAP_I_TO_G), [0, 0, 0, 65535]);
    assert_eq!(c.get_integerv(gl::PIXEL_MAP_I_TO_A_SIZE), [4]);
    assert_eq!(c.get_error(), None);
    // Errors: a size that is not a power of two for an index map, a bad map.
    c.pixel_map_fv(gl::PIXEL_MAP_I_TO_R, 3, &[0.0; 3]);
    assert_eq!(c.get_error(), Some(GlError::InvalidValue));
    c.pixel_map_fv(gl::PIXEL_MAP_R_TO_R, 3, &[0.0; 3]);
    assert_eq!(c.get_error(), None);
    c.pixel_map_fv(gl::RED_SCALE, 1, &[0.0]);
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));
    c.pixel_transfer_f(gl::ZOOM_X, 1.0);
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));
    // MAP_STENCIL through S_TO_S.
    c.pixel_map_fv(gl::PIXEL_MAP_S_TO_S, 2, &[7.0, 9.0]);
    c.pixel_transfer_i(gl::MAP_STENCIL, 1);
    c.draw_pixels(2, 1, gl::STENCIL_INDEX, gl::UNSIGNED_BYTE, &[2, 3]);
    assert_eq!(c.read_stencil(0, 0), Some(7));
    assert_eq!(c.read_stencil(1, 0), Some(9));
}

// ---------------------------------------------------------------------------------------
// glBitmap.

#[test]
fn bitmap_of_a_known_glyph() {
    let mut c = ctx();
    // An 'L' 5 wide and 4 high, MSB first, rows bottom up, one byte a row.
    let glyph = [0b1111_1000u8, 0b1000_0000, 0b1000_0000, 0b1000_0000];
    c.color_4f(1.0, 1.0, 0.0, 1.0);
    c.window_pos_2f(10.75, 5.25);
    // Lower left corner at floor(10.75 - 1.5) = 9, floor(5.25 - 0.0) = 5.
    c.bitmap(5, 4, 1.5, 0.0, 6.0, -1.0, &glyph);
    assert_eq!(c.get_error(), None);
    for y in 0..W {
        for x in 0..W {
            let (i, j) = (x as i32 - 9, y as i32 - 5);
            let on = (0..5).contains(&i) && (0..4).contains(&j) && {
                glyph[j as usize] & (0x80 >> i) != 0
            };
            let want = if on { [255, 255, 0, 255] } else { [0; 4] };
            assert_eq!(px(&c, x, y), want, "({x}, {y})");
        }
    }
    assert_eq!(
        c.get_floatv(gl::CURRENT_RASTER_POSITION)[..2],
        [16.75, 4.25]
    );
    // GL_UNPACK_LSB_FIRST reverses the bit order: 0x01 is the first pixel.
    let mut c = ctx();
    c.pixel_store_i(gl::UNPACK_LSB_FIRST, 1);
    c.window_pos_2i(0, 0);
    c.bitmap(3, 1, 0.0, 0.0, 0.0, 0.0, &[0b0000_0101]);
    assert_eq!(px(&c, 0, 0), [255; 4]);
    assert_eq!(px(&c, 1, 0), [0; 4]);
    assert_eq!(px(&c, 2, 0), [255; 4]);
    // A pure move needs no data.
    c.bitmap(0, 0, 0.0, 0.0, 3.0, 2.0, &[]);
    assert_eq!(c.get_floatv(gl::CURRENT_RASTER_POSITION)[..2], [3.0, 2.0]);
    c.bitmap(-1, 0, 0.0, 0.0, 0.0, 0.0, &[]);
    assert_eq!(c.get_error(), Some(GlError::InvalidValue));
}

// ---------------------------------------------------------------------------------------
// glReadPixels.

/// The known pixels read below: (0, 0) = (255, 128, 0, 64), (1, 0) = (0, 51, 204, 255).
fn two_pixels() -> Context {
    let mut c = ctx();
    c.window_pos_2i(0, 0);
    c.draw_pixels(
        2,
        1,
        gl::RGBA,
        gl::UNSIGNED_BYTE,
        &[255, 128, 0, 64, 0, 51, 204, 255],
    );
    c
}

const P: [[f64; 4]; 2] = [
    [1.0, 128.0 / 255.0, 0.0, 64.0 / 255.0],
    [0.0, 0.2, 0.8, 1.0],
];

fn unorm(v: f64, bits: u32) -> u32 {
    (v * ((1u64 << bits) - 1) as f64).round() as u32
}

fn snorm(v: f64, bits: u32) -> i64 {
    (v * ((1u64 << (bits - 1)) - 1) as f64).round() as i64
}

#[test]
fn read_pixels_every_format_and_type() {
    let mut c = two_pixels();
    // Components per format, as indices into RGBA (4 = luminance R + G + B, clamped).
    let formats: [(u32, &[usize]); 10] = [
        (gl::RED, &[0]),
        (gl::GREEN, &[1]),
        (gl::BLUE, &[2]),
        (gl::ALPHA, &[3]),
        (gl::RGB, &[0, 1, 2]),
        (gl::BGR, &[2, 1, 0]),
        (gl::RGBA, &[0, 1, 2, 3]),
        (gl::BGRA, &[2, 1, 0, 3]),
        (gl::LUMINANCE, &[4]),
        (gl::LUMINANCE_ALPHA, &[4, 3]),
    ];
    let comp = |p: usize, k: usize| -> f64 {
        if k == 4 {
            (P[p][0] + P[p][1] + P[p][2]).min(1.0)
        } else {
            P[p][k]
        }
    };
    for (format, comps) in formats {
        for ty in [
            gl::UNSIGNED_BYTE,
            gl::BYTE,
            gl::UNSIGNED_SHORT,
            gl::SHORT,
            gl::UNSIGNED_INT,
            gl::INT,
            gl::FLOAT,
        ] {
            let mut want = Vec::new();
            for p in 0..2 {
                for &k in comps {
                    let v = comp(p, k);
                    match ty {
                        gl::UNSIGNED_BYTE => want.push(unorm(v, 8) as u8),
                        gl::BYTE => want.push(snorm(v, 8) as i8 as u8),
                        gl::UNSIGNED_SHORT => want.extend((unorm(v, 16) as u16).to_ne_bytes()),
                        gl::SHORT => want.extend((snorm(v, 16) as i16).to_ne_bytes()),
                        gl::UNSIGNED_INT => want.extend(unorm(v, 32).to_ne_bytes()),
                        gl::INT => want.extend((snorm(v, 32) as i32).to_ne_bytes()),
                        _ => want.extend((v as f32).to_ne_bytes()),
                    }
                }
            }
            let got = c.read_pixels(0, 0, 2, 1, format, ty);
            if ty == gl::FLOAT || ty == gl::UNSIGNED_INT || ty == gl::INT {
                // Float and 32-bit results of a stored k/255: compare the values, to one
                // step of the f32 arithmetic (6e-8 relative) for the 32-bit integers.
                let n = want.len() / 4;
                for i in 0..n {
                    let g = <[u8; 4]>::try_from(&got[4 * i..4 * i + 4]).unwrap();
                    let w = <[u8; 4]>::try_from(&want[4 * i..4 * i + 4]).unwrap();
                    let (g, w) = match ty {
                        gl::FLOAT => (f32::from_ne_bytes(g) as f64, f32::from_ne_bytes(w) as f64),
                        gl::INT => (i32::from_ne_bytes(g) as f64, i32::from_ne_bytes(w) as f64),
                        _ => (u32::from_ne_bytes(g) as f64, u32::from_ne_bytes(w) as f64),
                    };
                    let tol = if ty == gl::FLOAT { 1e-7 } else { 512.0 };
                    assert!((g - w).abs() <= tol, "{format:#x}/{ty:#x}[{i}]: {g} vs {w}");
                }
            } else {
                assert_eq!(got, want, "{format:#x}/{ty:#x}");
            }
        }
    }
    assert_eq!(c.get_error(), None);
}

#[test]
fn read_pixels_matches_llvmpipe_in_every_format_and_type() {
    let Some(text) = llvmpipe_output("read") else {
        println!("cc or libOSMesa missing: skipped");
        return;
    };
    let mut c = two_pixels();
    let mut accepted = std::collections::HashSet::new();
    for line in text.lines() {
        let mut words = line.split(' ');
        let (Some(f), Some(t), Some(hex)) = (words.next(), words.next(), words.next()) else {
            panic!("bad line {line}");
        };
        let (f, t) = (
            u32::from_str_radix(f, 16).unwrap(),
            u32::from_str_radix(t, 16).unwrap(),
        );
        accepted.insert((f, t));
        let want: Vec<u8> = (0..hex.len())
            .step_by(2)
            .map(|k| u8::from_str_radix(&hex[k..k + 2], 16).unwrap())
            .collect();
        let got = c.read_pixels(0, 0, 2, 1, f, t);
        assert_eq!(c.get_error(), None, "{f:#x}/{t:#x}");
        let luminance = f == gl::LUMINANCE || f == gl::LUMINANCE_ALPHA;
        if luminance && (t == gl::INT || t == gl::UNSIGNED_INT) {
            // Not compared: llvmpipe's conversion of the clamped sum 1.0 overflows (0 for
            // GL_UNSIGNED_INT, INT_MIN for GL_INT); read_pixels_every_format_and_type checks
            // these against the specification's values.
            continue;
        }
        if t == gl::FLOAT {
            // Within one ulp: llvmpipe multiplies k by the f32 reciprocal of 255, tessera
            // rounds k / 255 once (0.2 is 0x3e4ccccd here, 0x3e4cccce there).
            for (g, w) in got.chunks_exact(4).zip(want.chunks_exact(4)) {
                let bits = |b: &[u8]| u32::from_ne_bytes([b[0], b[1], b[2], b[3]]);
                assert!(
                    bits(g).abs_diff(bits(w)) <= 1,
                    "{f:#x}/{t:#x}: {g:?} vs {w:?}"
                );
            }
        } else if t == gl::UNSIGNED_INT_10_10_10_2 || t == gl::UNSIGNED_INT_2_10_10_10_REV {
            // Within one step per 10-bit field: llvmpipe widens the stored 8 bits by bit
            // replication ((k << 2) | (k >> 6): 51 -> 204), tessera rounds k / 255 * 1023 as
            // section 4.3.2 says (51 -> 205). The 2-bit field agrees exactly.
            for (g, w) in got.chunks_exact(4).zip(want.chunks_exact(4)) {
                let (g, w) = (
                    u32::from_ne_bytes([g[0], g[1], g[2], g[3]]),
                    u32::from_ne_bytes([w[0], w[1], w[2], w[3]]),
                );
                let fields = |v: u32| -> [u32; 4] {
                    if t == gl::UNSIGNED_INT_10_10_10_2 {
                        [v >> 22, (v >> 12) & 0x3ff, (v >> 2) & 0x3ff, v & 3]
                    } else {
                        [v & 0x3ff, (v >> 10) & 0x3ff, (v >> 20) & 0x3ff, v >> 30]
                    }
                };
                let (fg, fw) = (fields(g), fields(w));
                for k in 0..4 {
                    let tol = if k == 3 { 0 } else { 1 };
                    assert!(
                        fg[k].abs_diff(fw[k]) <= tol,
                        "{f:#x}/{t:#x}: {fg:?} vs {fw:?}"
                    );
                }
            }
        } else {
            // Exact: the stored k/255 converts to integers with the same rounding.
            assert_eq!(got[..], want[..got.len()], "{f:#x}/{t:#x}");
        }
    }
    // What Mesa rejects, tessera rejects: packed types with the wrong format.
    for (f, t) in [
        (gl::RGBA, gl::UNSIGNED_BYTE_3_3_2),
        (gl::LUMINANCE, gl::UNSIGNED_SHORT_5_6_5),
        (gl::RGB, gl::UNSIGNED_INT_8_8_8_8),
    ] {
        assert!(!accepted.contains(&(f, t)));
        c.read_pixels(0, 0, 2, 1, f, t);
        assert_eq!(
            c.get_error(),
            Some(GlError::InvalidOperation),
            "{f:#x}/{t:#x}"
        );
    }
    println!(
        "{} format/type pairs llvmpipe accepts, compared as above",
        accepted.len()
    );
}

#[test]
fn draw_pixels_matches_llvmpipe_in_every_format_and_type() {
    let Some(text) = llvmpipe_output("unpack") else {
        println!("cc or libOSMesa missing: skipped");
        return;
    };
    let bytes: Vec<u8> = (0..64u32).map(|k| (k * 37 + 11) as u8).collect();
    let floats: Vec<u8> = (0..16)
        .flat_map(|k| (0.07f32 * k as f32).to_ne_bytes())
        .collect();
    let mut pairs = 0;
    for line in text.lines() {
        pairs += 1;
        let w: Vec<&str> = line.split(' ').collect();
        let (f, t) = (
            u32::from_str_radix(w[0], 16).unwrap(),
            u32::from_str_radix(w[1], 16).unwrap(),
        );
        let want: Vec<u8> = (0..16)
            .step_by(2)
            .map(|k| u8::from_str_radix(&w[2][k..k + 2], 16).unwrap())
            .collect();
        let mut c = ctx();
        c.window_pos_2i(0, 0);
        c.draw_pixels(2, 1, f, t, if t == gl::FLOAT { &floats } else { &bytes });
        assert_eq!(c.get_error(), None, "{f:#x}/{t:#x}");
        // Exact: both convert each component by table 2.9 (signed types by the
        // max(c / (2^(b-1) - 1), -1) rule) and store round(c * 255).
        assert_eq!(c.read_pixels_rgba8(0, 0, 2, 1), want, "{f:#x}/{t:#x}");
    }
    println!("{pairs} format/type pairs equal to llvmpipe's");
}

#[test]
fn read_pixels_packed_types() {
    let mut c = two_pixels();
    // Each packed type of pixel (0, 0) = (1, 128/255, 0, 64/255) in RGBA (or RGB) order,
    // built field by field: (format, type, widths, reversed, bytes).
    let cases: [(u32, u32, &[u32], bool, usize); 12] = [
        (gl::RGB, gl::UNSIGNED_BYTE_3_3_2, &[3, 3, 2], false, 1),
        (gl::RGB, gl::UNSIGNED_BYTE_2_3_3_REV, &[3, 3, 2], true, 1),
        (gl::RGB, gl::UNSIGNED_SHORT_5_6_5, &[5, 6, 5], false, 2),
        (gl::RGB, gl::UNSIGNED_SHORT_5_6_5_REV, &[5, 6, 5], true, 2),
        (
            gl::RGBA,
            gl::UNSIGNED_SHORT_4_4_4_4,
            &[4, 4, 4, 4],
            false,
            2,
        ),
        (
            gl::RGBA,
            gl::UNSIGNED_SHORT_4_4_4_4_REV,
            &[4, 4, 4, 4],
            true,
            2,
        ),
        (
            gl::RGBA,
            gl::UNSIGNED_SHORT_5_5_5_1,
            &[5, 5, 5, 1],
            false,
            2,
        ),
        (
            gl::RGBA,
            gl::UNSIGNED_SHORT_1_5_5_5_REV,
            &[5, 5, 5, 1],
            true,
            2,
        ),
        (gl::RGBA, gl::UNSIGNED_INT_8_8_8_8, &[8, 8, 8, 8], false, 4),
        (
            gl::BGRA,
            gl::UNSIGNED_INT_8_8_8_8_REV,
            &[8, 8, 8, 8],
            true,
            4,
        ),
        (
            gl::RGBA,
            gl::UNSIGNED_INT_10_10_10_2,
            &[10, 10, 10, 2],
            false,
            4,
        ),
        (
            gl::RGBA,
            gl::UNSIGNED_INT_2_10_10_10_REV,
            &[10, 10, 10, 2],
            true,
            4,
        ),
    ];
    for (format, ty, widths, rev, size) in cases {
        let order: [usize; 4] = if format == gl::BGRA {
            [2, 1, 0, 3]
        } else {
            [0, 1, 2, 3]
        };
        let mut v: u64 = 0;
        let mut shift = if rev { 0 } else { 8 * size as u32 };
        for (k, &w) in widths.iter().enumerate() {
            if !rev {
                shift -= w;
            }
            v |= u64::from(unorm(P[0][order[k]], w)) << shift;
            if rev {
                shift += w;
            }
        }
        let want: Vec<u8> = (v as u32).to_ne_bytes()[..size].to_vec();
        let got = c.read_pixels(0, 0, 1, 1, format, ty);
        assert_eq!(got, want, "{format:#x}/{ty:#x}");
    }
    // A packed type with the wrong component count.
    c.read_pixels(0, 0, 1, 1, gl::RGBA, gl::UNSIGNED_SHORT_5_6_5);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    c.read_pixels(0, 0, 1, 1, gl::RGB, gl::BITMAP);
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));
    c.read_pixels(0, 0, 1, 1, gl::COLOR_INDEX, gl::UNSIGNED_BYTE);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    c.read_pixels(0, 0, -1, 1, gl::RGBA, gl::UNSIGNED_BYTE);
    assert_eq!(c.get_error(), Some(GlError::InvalidValue));
}

#[test]
fn read_pixels_pack_state() {
    let mut c = two_pixels();
    // Row length 3, skip 1 row and 1 pixel, alignment 4, RGB bytes: rows of 9 bytes padded
    // to 12; the image starts at 12 + 3.
    c.pixel_store_i(gl::PACK_ALIGNMENT, 4);
    c.pixel_store_i(gl::PACK_ROW_LENGTH, 3);
    c.pixel_store_i(gl::PACK_SKIP_ROWS, 1);
    c.pixel_store_i(gl::PACK_SKIP_PIXELS, 1);
    let mut out = vec![0xaau8; 40];
    c.read_pixels_into(0, 0, 2, 2, gl::RGB, gl::UNSIGNED_BYTE, &mut out);
    assert_eq!(c.get_error(), None);
    let mut want = vec![0xaau8; 40];
    want[15..21].copy_from_slice(&[255, 128, 0, 0, 51, 204]);
    want[27..33].copy_from_slice(&[0; 6]); // row y = 1 is black
    assert_eq!(out, want);
    // Too small a destination.
    c.read_pixels_into(0, 0, 2, 2, gl::RGB, gl::UNSIGNED_BYTE, &mut out[..32]);
    assert_eq!(c.get_error(), Some(GlError::InvalidValue));
    // Swapped bytes of unsigned shorts.
    let mut c = two_pixels();
    c.pixel_store_i(gl::PACK_SWAP_BYTES, 1);
    let v = c.read_pixels(0, 0, 1, 1, gl::RED, gl::UNSIGNED_SHORT);
    assert_eq!(v, 65535u16.swap_bytes().to_ne_bytes());
    let v = c.read_pixels(1, 0, 1, 1, gl::GREEN, gl::UNSIGNED_SHORT);
    assert_eq!(v, (unorm(0.2, 16) as u16).swap_bytes().to_ne_bytes());
    // Stencil as a bitmap, LSB first: values 1, 0, 1 -> 0b101.
    c.pixel_store_i(gl::PACK_LSB_FIRST, 1);
    c.window_pos_2i(0, 5);
    c.draw_pixels(3, 1, gl::STENCIL_INDEX, gl::UNSIGNED_BYTE, &[1, 2, 3]);
    let v = c.read_pixels(0, 5, 3, 1, gl::STENCIL_INDEX, gl::BITMAP);
    assert_eq!(v, [0b101]);
    // Depth as unsigned shorts: the cleared 1.0 and a drawn 0.5.
    c.enable(gl::DEPTH_TEST);
    c.window_pos_3f(0.0, 6.0, 0.5);
    c.draw_pixels(1, 1, gl::RGBA, gl::UNSIGNED_BYTE, &[0; 4]);
    let v = c.read_pixels(0, 6, 2, 1, gl::DEPTH_COMPONENT, gl::UNSIGNED_SHORT);
    let want: Vec<u8> = [unorm(0.5, 16) as u16, 65535]
        .iter()
        .flat_map(|s| s.swap_bytes().to_ne_bytes())
        .collect();
    assert_eq!(v, want);
}

#[test]
fn draw_pixels_unpacks_every_type() {
    // Each type's encoding of (1, 0.2, 0.8, 1) (or its nearest value) drawn and read back as
    // bytes: the unpack conversions of table 2.9.
    let cases: Vec<(u32, u32, Vec<u8>)> = vec![
        (gl::RGBA, gl::UNSIGNED_BYTE, vec![255, 51, 204, 255]),
        (gl::BGRA, gl::UNSIGNED_BYTE, vec![204, 51, 255, 255]),
        (
            gl::RGB,
            gl::UNSIGNED_SHORT,
            [65535u16, 13107, 52428]
                .iter()
                .flat_map(|v| v.to_ne_bytes())
                .collect(),
        ),
        (
            gl::RGBA,
            gl::FLOAT,
            [1.0f32, 0.2, 0.8, 1.0]
                .iter()
                .flat_map(|v| v.to_ne_bytes())
                .collect(),
        ),
        (gl::RGBA, gl::BYTE, vec![127, 25, 102, 127]),
        (
            gl::RGB,
            gl::UNSIGNED_SHORT_5_6_5,
            ((31u16 << 11) | (13 << 5) | 25).to_ne_bytes().to_vec(),
        ),
        (
            gl::RGBA,
            gl::UNSIGNED_INT_8_8_8_8_REV,
            u32::from_le_bytes([255, 51, 204, 255])
                .to_ne_bytes()
                .to_vec(),
        ),
    ];
    for (format, ty, data) in cases {
        let mut c = ctx();
        c.window_pos_2i(0, 0);
        c.draw_pixels(1, 1, format, ty, &data);
        assert_eq!(c.get_error(), None, "{format:#x}/{ty:#x}");
        let got = px(&c, 0, 0);
        // Expected: each source component's value (per table 2.9) stored as 8 bits.
        let want: [u8; 4] = match (format, ty) {
            (gl::RGBA, gl::BYTE) => [
                255,
                (25.0f64 / 127.0 * 255.0).round() as u8,
                (102.0f64 / 127.0 * 255.0).round() as u8,
                255,
            ],
            (gl::RGB, gl::UNSIGNED_SHORT_5_6_5) => [
                255,
                (13.0f64 / 63.0 * 255.0).round() as u8,
                (25.0f64 / 31.0 * 255.0).round() as u8,
                255,
            ],
            _ => [255, 51, 204, 255],
        };
        assert_eq!(got, want, "{format:#x}/{ty:#x}");
    }
    // The slice must cover the image.
    let mut c = ctx();
    c.draw_pixels(2, 2, gl::RGBA, gl::UNSIGNED_BYTE, &[0; 15]);
    assert_eq!(c.get_error(), Some(GlError::InvalidValue));
    c.draw_pixels(1, 1, gl::RGBA, gl::UNSIGNED_SHORT_5_6_5, &[0; 2]);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    c.draw_pixels(1, 1, 0x1234, gl::UNSIGNED_BYTE, &[0; 4]);
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));
}

// ---------------------------------------------------------------------------------------
// glCopyPixels, glRect.

#[test]
fn copy_pixels_of_depth_and_stencil() {
    let mut c = ctx();
    c.window_pos_2i(0, 0);
    c.draw_pixels(2, 1, gl::STENCIL_INDEX, gl::UNSIGNED_BYTE, &[5, 6]);
    c.window_pos_2i(10, 10);
    c.pixel_zoom(2.0, 1.0);
    c.copy_pixels(0, 0, 2, 1, gl::STENCIL);
    let s: Vec<_> = (10..14).map(|x| c.read_stencil(x, 10)).collect();
    assert_eq!(s, [Some(5), Some(5), Some(6), Some(6)]);
    c.pixel_zoom(1.0, 1.0);
    c.enable(gl::DEPTH_TEST);
    c.depth_func(gl::ALWAYS);
    c.window_pos_3f(0.0, 1.0, 0.25);
    c.draw_pixels(1, 1, gl::RGBA, gl::UNSIGNED_BYTE, &[0; 4]);
    c.window_pos_2i(5, 5);
    c.copy_pixels(0, 1, 1, 1, gl::DEPTH);
    assert!((c.read_depth(5, 5) - 0.25).abs() < 1e-7);
    c.copy_pixels(0, 0, 1, 1, 0x1234);
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));
}

#[test]
fn rect_is_a_polygon() {
    let mut c = ctx();
    c.matrix_mode(gl::PROJECTION);
    c.ortho(0.0, 32.0, 0.0, 32.0, -1.0, 1.0);
    c.color_4f(0.0, 0.0, 1.0, 1.0);
    c.rect_i(4, 6, 10, 9);
    // Pixel centres strictly inside [4, 10) x [6, 9).
    for y in 0..W {
        for x in 0..W {
            let on = (4..10).contains(&x) && (6..9).contains(&y);
            let want = if on { [0, 0, 255, 255] } else { [0; 4] };
            assert_eq!(px(&c, x, y), want, "({x}, {y})");
        }
    }
    c.begin(gl::POINTS);
    c.rect_f(0.0, 0.0, 1.0, 1.0);
    c.end();
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
}

// ---------------------------------------------------------------------------------------
// The accumulation buffer.

#[test]
fn accumulation_arithmetic() {
    let mut c = ctx();
    assert_eq!(c.get_integerv(gl::ACCUM_RED_BITS), [0]);
    c.accum(gl::ACCUM, 1.0);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    c.set_accum_bits(16);
    assert_eq!(c.get_integerv(gl::ACCUM_ALPHA_BITS), [16]);
    let q = |v: f32| (v * 32767.0).round() / 32767.0; // the 16-bit signed storage
                                                      // Two frames averaged: 0.5 * (51/255) + 0.5 * (153/255) = 0.4 -> 102.
    c.window_pos_2i(0, 0);
    c.draw_pixels(1, 1, gl::RGBA, gl::UNSIGNED_BYTE, &[51, 0, 255, 255]);
    c.accum(gl::LOAD, 0.5);
    c.draw_pixels(1, 1, gl::RGBA, gl::UNSIGNED_BYTE, &[153, 0, 0, 255]);
    c.accum(gl::ACCUM, 0.5);
    c.accum(gl::RETURN, 1.0);
    assert_eq!(c.get_error(), None);
    let r = q(q(0.5 * 51.0 / 255.0) + 0.5 * 153.0 / 255.0);
    let b = q(0.5);
    let want = [r, 0.0, b, 1.0].map(|v| (v * 255.0).round() as u8);
    assert_eq!(px(&c, 0, 0), want);
    // ADD and MULT: (0.5 + 0.25) * 0.5 = 0.375 in blue; RETURN with 2 doubles it.
    c.accum(gl::ADD, 0.25);
    c.accum(gl::MULT, 0.5);
    c.accum(gl::RETURN, 2.0);
    let add_mult = |v: f32| (q(q(v + 0.25) * 0.5) * 2.0).min(1.0);
    let g = (add_mult(0.0) * 255.0).round() as u8;
    assert_eq!(px(&c, 0, 0)[1], g);
    assert_eq!(px(&c, 0, 0)[2], (add_mult(b) * 255.0).round() as u8);
    // glClear(GL_ACCUM_BUFFER_BIT) with a clear value, then RETURN under a colour mask.
    c.clear_accum(0.2, 0.4, 0.6, 2.0);
    assert_eq!(c.get_floatv(gl::ACCUM_CLEAR_VALUE), [0.2, 0.4, 0.6, 1.0]);
    c.clear(gl::ACCUM_BUFFER_BIT);
    c.color_mask(true, false, true, false);
    c.accum(gl::RETURN, 1.0);
    let got = px(&c, 0, 0);
    assert_eq!(got[0], (q(0.2) * 255.0).round() as u8);
    assert_eq!(got[1], g, "green is masked");
    assert_eq!(got[2], (q(0.6) * 255.0).round() as u8);
    assert_eq!(got[3], 255);
    c.accum(0x1234, 1.0);
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));
    // A resized surface keeps an accumulation buffer of its new size.
    c.resize_surface(40, 8, tessera_raster::ColorFormat::Rgba8)
        .unwrap();
    c.clear_accum(0.5, 0.5, 0.5, 0.5);
    c.clear(gl::ACCUM_BUFFER_BIT);
    c.disable(gl::SCISSOR_TEST);
    c.color_mask(true, true, true, true);
    c.accum(gl::RETURN, 1.0);
    assert_eq!(c.get_error(), None);
    assert_eq!(px(&c, 39, 7), [(q(0.5) * 255.0).round() as u8; 4]);
}

#[test]
fn accumulation_matches_llvmpipe() {
    let Some(text) = llvmpipe_output("accum") else {
        println!("cc or libOSMesa missing: skipped");
        return;
    };
    let a = [
        51, 0, 255, 255, 10, 20, 30, 40, 200, 100, 50, 25, 255, 255, 255, 255,
    ];
    let b = [
        153, 0, 0, 255, 250, 240, 230, 220, 1, 2, 3, 4, 128, 64, 32, 16,
    ];
    let mut c = ctx();
    c.set_accum_bits(16);
    let mut got = Vec::new();
    c.clear_accum(0.1, -0.2, 0.3, 0.4);
    c.clear(gl::ACCUM_BUFFER_BIT);
    c.accum(gl::RETURN, 1.0);
    got.push(c.read_pixels_rgba8(0, 0, 4, 1));
    c.window_pos_2i(0, 0);
    c.draw_pixels(4, 1, gl::RGBA, gl::UNSIGNED_BYTE, &a);
    c.accum(gl::LOAD, 0.5);
    c.draw_pixels(4, 1, gl::RGBA, gl::UNSIGNED_BYTE, &b);
    c.accum(gl::ACCUM, 0.5);
    c.accum(gl::RETURN, 1.0);
    got.push(c.read_pixels_rgba8(0, 0, 4, 1));
    // Every value stays in [-1, 1]: GL leaves overflow undefined (llvmpipe wraps, tessera
    // clamps).
    c.accum(gl::ADD, -0.25);
    c.accum(gl::MULT, 0.75);
    c.accum(gl::RETURN, 1.5);
    got.push(c.read_pixels_rgba8(0, 0, 4, 1));
    c.accum(gl::ACCUM, -0.3);
    c.accum(gl::RETURN, 2.0);
    got.push(c.read_pixels_rgba8(0, 0, 4, 1));
    assert_eq!(c.get_error(), None);
    let mut worst = 0;
    for (line, g) in text.lines().zip(&got) {
        let want: Vec<u8> = (0..line.len())
            .step_by(2)
            .map(|k| u8::from_str_radix(&line[k..k + 2], 16).unwrap())
            .collect();
        for (x, y) in g.iter().zip(&want) {
            worst = worst.max(x.abs_diff(*y));
        }
        // One 8-bit step: both store 16-bit signed normalised values, but llvmpipe rounds
        // the operations' intermediate results in its own order.
        for (x, y) in g.iter().zip(&want) {
            assert!(x.abs_diff(*y) <= 1, "{g:?} vs {want:?}");
        }
    }
    println!("largest difference from llvmpipe: {worst} (of 255)");
}

#[test]
fn pixel_state_queries() {
    let mut c = ctx();
    assert_eq!(c.get_floatv(gl::ZOOM_X), [1.0]);
    c.pixel_zoom(2.0, -3.0);
    assert_eq!(c.get_floatv(gl::ZOOM_Y), [-3.0]);
    assert_eq!(c.get_integerv(gl::MAX_PIXEL_MAP_TABLE), [256]);
    assert_eq!(c.get_integerv(gl::PIXEL_MAP_R_TO_R_SIZE), [1]);
    assert_eq!(
        c.get_floatv(gl::CURRENT_RASTER_SECONDARY_COLOR),
        [0.0, 0.0, 0.0, 1.0]
    );
    assert_eq!(
        c.get_floatv(gl::CURRENT_RASTER_POSITION),
        [0.0, 0.0, 0.0, 1.0]
    );
    c.pixel_transfer_f(gl::DEPTH_SCALE, 2.0);
    assert_eq!(c.get_floatv(gl::DEPTH_SCALE), [2.0]);
    assert_eq!(c.get_error(), None);
}

// ---------------------------------------------------------------------------------------
// Texture images from the framebuffer and back.

#[test]
fn copy_tex_image_and_get_tex_image() {
    let mut c = ctx();
    c.window_pos_2i(3, 4);
    c.draw_pixels(5, 4, gl::RGBA, gl::UNSIGNED_BYTE, &image());
    let t = c.gen_textures(1)[0];
    c.bind_texture(gl::TEXTURE_2D, t);
    // The 4x2 block at (4, 5): image pixels i = 1..5, j = 1..3.
    c.copy_tex_image_2d(gl::TEXTURE_2D, 0, gl::RGBA8, 4, 5, 4, 2, 0);
    assert_eq!(c.get_error(), None);
    let got = c.get_tex_image(gl::TEXTURE_2D, 0, gl::RGBA, gl::UNSIGNED_BYTE);
    let want: Vec<u8> = (1..3)
        .flat_map(|j| (1..5).flat_map(move |i| image_px(i, j)))
        .collect();
    assert_eq!(got, want);
    // A sub-image from (3, 4) into texel (2, 1): two texels of image row 0.
    c.copy_tex_sub_image_2d(gl::TEXTURE_2D, 0, 2, 1, 3, 4, 2, 1);
    let got = c.get_tex_image(gl::TEXTURE_2D, 0, gl::BGRA, gl::UNSIGNED_BYTE);
    let texel = |i: usize, j: usize| -> [u8; 4] {
        let p = if j == 1 && i >= 2 {
            image_px(i - 2, 0)
        } else {
            image_px(i + 1, j + 1)
        };
        [p[2], p[1], p[0], p[3]]
    };
    let want: Vec<u8> = (0..2)
        .flat_map(|j| (0..4).flat_map(move |i| texel(i, j)))
        .collect();
    assert_eq!(got, want);
    // A luminance copy reads back as L = R (table 6.1: G = B = 0, so L = R + G + B = R).
    c.copy_tex_image_2d(gl::TEXTURE_2D, 0, gl::LUMINANCE8, 3, 4, 2, 1, 0);
    let got = c.get_tex_image(gl::TEXTURE_2D, 0, gl::LUMINANCE, gl::FLOAT);
    let want: Vec<u8> = [20.0f32 / 255.0, 60.0 / 255.0]
        .iter()
        .flat_map(|v| v.to_ne_bytes())
        .collect();
    assert_eq!(got, want);
    let got = c.get_tex_image(gl::TEXTURE_2D, 0, gl::RGBA, gl::UNSIGNED_BYTE);
    assert_eq!(got, [20, 0, 0, 255, 60, 0, 0, 255]);
    // Depth copies need a depth texture format; colour formats of a depth texture are an
    // error in glGetTexImage.
    c.copy_tex_image_2d(gl::TEXTURE_2D, 0, gl::DEPTH_COMPONENT24, 0, 0, 1, 1, 0);
    assert_eq!(c.get_error(), None);
    assert_eq!(
        c.get_tex_image(gl::TEXTURE_2D, 0, gl::DEPTH_COMPONENT, gl::FLOAT),
        1.0f32.to_ne_bytes()
    );
    c.get_tex_image(gl::TEXTURE_2D, 0, gl::RGBA, gl::UNSIGNED_BYTE);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    // Errors.
    c.copy_tex_image_2d(gl::TEXTURE_2D, 0, 3, 0, 0, 1, 1, 0);
    assert_eq!(c.get_error(), Some(GlError::InvalidValue));
    c.copy_tex_image_2d(gl::TEXTURE_3D, 0, gl::RGBA8, 0, 0, 1, 1, 0);
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));
    c.copy_tex_sub_image_2d(gl::TEXTURE_2D, 0, 1, 0, 0, 0, 1, 1);
    assert_eq!(c.get_error(), Some(GlError::InvalidValue));
    c.get_tex_image(gl::TEXTURE_2D, 0, gl::STENCIL_INDEX, gl::UNSIGNED_BYTE);
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));
}

#[test]
fn compressed_textures_are_errors_without_formats() {
    let mut c = ctx();
    assert_eq!(c.get_integerv(gl::NUM_COMPRESSED_TEXTURE_FORMATS), [0]);
    assert_eq!(
        c.get_integerv(gl::COMPRESSED_TEXTURE_FORMATS),
        Vec::<i32>::new()
    );
    c.compressed_tex_image_2d(gl::TEXTURE_2D, 0, 0x83F0, 4, 4, 0, &[0; 8]);
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));
    c.compressed_tex_sub_image_2d(gl::TEXTURE_2D, 0, 0, 0, 4, 4, 0x83F0, &[0; 8]);
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));
    let t = c.gen_textures(1)[0];
    c.bind_texture(gl::TEXTURE_2D, t);
    c.copy_tex_image_2d(gl::TEXTURE_2D, 0, gl::RGBA8, 0, 0, 1, 1, 0);
    c.get_compressed_tex_image(gl::TEXTURE_2D, 0);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    assert_eq!(
        c.get_tex_level_parameter_iv(gl::TEXTURE_2D, 0, gl::TEXTURE_COMPRESSED),
        Some(0)
    );
}

// ---------------------------------------------------------------------------------------
// Pixel fragments are shaded like those of primitives.

#[test]
fn pixel_fragments_are_textured_fogged_and_shaded() {
    let mut c = ctx();
    // GL_MODULATE by a 1x1 texture of (0.5, 1, 1, 1) at the raster texture coordinates.
    let t = c.gen_textures(1)[0];
    c.bind_texture(gl::TEXTURE_2D, t);
    c.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::RGBA8 as i32,
        1,
        1,
        0,
        gl::RGBA,
        gl::UNSIGNED_BYTE,
        tessera_engine::Pixels::U8(&[128, 255, 255, 255]),
    );
    c.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MIN_FILTER, gl::NEAREST as i32);
    c.enable(gl::TEXTURE_2D);
    c.window_pos_2i(0, 0);
    c.draw_pixels(1, 1, gl::RGBA, gl::UNSIGNED_BYTE, &[200, 100, 50, 255]);
    // 200/255 * 128/255 -> round(100.39) = 100.
    let got = px(&c, 0, 0);
    assert!(
        got[0].abs_diff(100) <= 1 && got[1..] == [100, 50, 255],
        "{got:?}"
    );
    c.disable(gl::TEXTURE_2D);
    // Linear fog from 0 to 10 at the raster distance 5 (glWindowPos takes the fog
    // coordinate under GL_FOG_COORD_SRC = GL_FOG_COORD): half the fog colour.
    c.enable(gl::FOG);
    c.fog_i(gl::FOG_MODE, gl::LINEAR as i32);
    c.fog_f(gl::FOG_START, 0.0);
    c.fog_f(gl::FOG_END, 10.0);
    c.fog_fv(gl::FOG_COLOR, &[1.0, 1.0, 1.0, 1.0]);
    c.fog_i(gl::FOG_COORD_SRC, gl::FOG_COORD as i32);
    c.fog_coord_f(5.0);
    c.window_pos_2i(1, 0);
    assert_eq!(c.get_floatv(gl::CURRENT_RASTER_DISTANCE), [5.0]);
    c.draw_pixels(1, 1, gl::RGBA, gl::UNSIGNED_BYTE, &[0, 0, 0, 255]);
    let got = px(&c, 1, 0);
    // f = (10 - 5) / 10: the colour is 0.5 * black + 0.5 * white, within one step.
    assert!(got[..3].iter().all(|&v| v.abs_diff(128) <= 1), "{got:?}");
    c.disable(gl::FOG);
    // A fragment shader sees the pixel colour as gl_Color, and the bitmap's raster colour.
    let s = c.create_shader(gl::FRAGMENT_SHADER);
    c.shader_source(s, &["void main() { gl_FragColor = gl_Color.bgra; }"]);
    c.compile_shader(s);
    let p = c.create_program();
    c.attach_shader(p, s);
    c.link_program(p);
    c.use_program(p);
    c.window_pos_2i(2, 0);
    c.draw_pixels(1, 1, gl::RGBA, gl::UNSIGNED_BYTE, &[10, 20, 30, 255]);
    assert_eq!(px(&c, 2, 0), [30, 20, 10, 255]);
    c.color_4f(1.0, 0.0, 0.0, 1.0);
    c.window_pos_2i(3, 0);
    c.bitmap(1, 1, 0.0, 0.0, 0.0, 0.0, &[0x80]);
    assert_eq!(px(&c, 3, 0), [0, 0, 255, 255]);
    assert_eq!(c.get_error(), None);
}

#[test]
fn draw_pixels_of_a_large_image_is_fast_enough() {
    // 512x512 through the shaded path: the time is printed, not asserted (the machine is
    // shared), and the image must read back exactly.
    let mut c = Context::with_framebuffer(512, 512, true);
    let img: Vec<u8> = (0..512 * 512 * 4).map(|i| (i * 7 % 251) as u8).collect();
    c.window_pos_2i(0, 0);
    let t = std::time::Instant::now();
    c.draw_pixels(512, 512, gl::RGBA, gl::UNSIGNED_BYTE, &img);
    println!("512x512 glDrawPixels: {:?}", t.elapsed());
    assert_eq!(c.read_pixels_rgba8(0, 0, 512, 512), img);
}

// ---------------------------------------------------------------------------------------
// Robustness.

#[test]
fn random_pixel_calls_never_panic() {
    // A fixed-seed xorshift drives every pixel entry point with valid and invalid formats,
    // types, sizes, pack and unpack state, zoom, transfer and raster positions; the test
    // passes when nothing panics (results are not checked, errors are drained).
    let mut s = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        s
    };
    let formats = [
        gl::RED,
        gl::GREEN,
        gl::BLUE,
        gl::ALPHA,
        gl::RGB,
        gl::BGR,
        gl::RGBA,
        gl::BGRA,
        gl::LUMINANCE,
        gl::LUMINANCE_ALPHA,
        gl::COLOR_INDEX,
        gl::STENCIL_INDEX,
        gl::DEPTH_COMPONENT,
        0x1234,
    ];
    let types = [
        gl::BITMAP,
        gl::UNSIGNED_BYTE,
        gl::BYTE,
        gl::UNSIGNED_SHORT,
        gl::SHORT,
        gl::UNSIGNED_INT,
        gl::INT,
        gl::FLOAT,
        gl::UNSIGNED_BYTE_3_3_2,
        gl::UNSIGNED_SHORT_5_6_5_REV,
        gl::UNSIGNED_SHORT_4_4_4_4,
        gl::UNSIGNED_INT_8_8_8_8_REV,
        gl::UNSIGNED_INT_2_10_10_10_REV,
        0x1234,
    ];
    let mut contexts = [
        ctx(),
        Context::with_framebuffer(5, 3, false),
        Context::new(),
    ];
    contexts[0].set_accum_bits(16);
    let data: Vec<u8> = (0..4096).map(|i| (i * 31 % 256) as u8).collect();
    for _ in 0..20000 {
        let c = &mut contexts[(next() % 3) as usize];
        let pick = |v: u64, n: usize| (v % n as u64) as usize;
        let f = formats[pick(next(), formats.len())];
        let t = types[pick(next(), types.len())];
        let w = (next() % 12) as i32 - 1;
        let h = (next() % 12) as i32 - 1;
        let x = (next() % 80) as i32 - 40;
        let y = (next() % 80) as i32 - 40;
        let len = pick(next(), data.len() + 1);
        match next() % 14 {
            0 => c.draw_pixels(w, h, f, t, &data[..len]),
            1 => {
                let mut out = vec![0u8; len];
                c.read_pixels_into(x, y, w, h, f, t, &mut out);
            }
            2 => {
                let _ = c.read_pixels(x, y, w, h, f, t);
            }
            3 => c.bitmap(
                w,
                h,
                x as f32 * 0.3,
                y as f32 * 0.7,
                1.5,
                -2.0,
                &data[..len],
            ),
            4 => c.copy_pixels(
                x,
                y,
                w * 3,
                h * 3,
                [gl::COLOR, gl::DEPTH, gl::STENCIL, 0][pick(next(), 4)],
            ),
            5 => c.pixel_zoom(
                (next() % 9) as f32 * 0.75 - 3.0,
                (next() % 9) as f32 * 0.5 - 2.0,
            ),
            6 => c.window_pos_3f(
                x as f32 * 1.3,
                y as f32 * 0.9,
                (next() % 5) as f32 * 0.5 - 1.0,
            ),
            7 => c.raster_pos_4f(x as f32 * 0.05, y as f32 * 0.05, 0.0, (next() % 3) as f32),
            8 => {
                let p = [
                    gl::PACK_ALIGNMENT,
                    gl::UNPACK_ALIGNMENT,
                    gl::PACK_ROW_LENGTH,
                    gl::UNPACK_ROW_LENGTH,
                    gl::PACK_SKIP_PIXELS,
                    gl::UNPACK_SKIP_ROWS,
                    gl::PACK_SWAP_BYTES,
                    gl::UNPACK_LSB_FIRST,
                ][pick(next(), 8)];
                c.pixel_store_i(p, [1, 2, 4, 8, 0, 3, -1][pick(next(), 7)]);
            }
            9 => {
                let p = [
                    gl::INDEX_SHIFT,
                    gl::INDEX_OFFSET,
                    gl::RED_SCALE,
                    gl::ALPHA_BIAS,
                    gl::DEPTH_SCALE,
                    gl::MAP_COLOR,
                    gl::MAP_STENCIL,
                ][pick(next(), 7)];
                c.pixel_transfer_i(p, [-70, -3, 0, 1, 2, 65][pick(next(), 6)]);
            }
            10 => {
                let m = gl::PIXEL_MAP_I_TO_I + (next() % 11) as u32;
                let n = [0, 1, 2, 3, 4, 256, 257][pick(next(), 7)];
                let v: Vec<f32> = (0..n.max(0)).map(|i| i as f32 * 0.37 - 3.0).collect();
                c.pixel_map_fv(m, n, &v);
            }
            11 => c.accum(
                [gl::ACCUM, gl::LOAD, gl::RETURN, gl::MULT, gl::ADD, 0][pick(next(), 6)],
                (next() % 7) as f32 * 0.5 - 1.5,
            ),
            12 => {
                let tex = c.gen_textures(1)[0];
                c.bind_texture(gl::TEXTURE_2D, tex);
                c.copy_tex_image_2d(
                    gl::TEXTURE_2D,
                    (next() % 3) as i32,
                    gl::RGBA8,
                    x,
                    y,
                    w,
                    h,
                    (next() % 2) as i32,
                );
                let _ = c.get_tex_image(gl::TEXTURE_2D, 0, f, t);
                c.copy_tex_sub_image_2d(gl::TEXTURE_2D, 0, x / 10, y / 10, x, y, w, h);
            }
            _ => c.rect_i(x, y, w, h),
        }
        let _ = c.get_error();
    }
}

#[test]
fn bitmap_text_is_fast_enough() {
    // A thousand 8x13 glyphs as GLUT's bitmap fonts draw them: the time is printed, not
    // asserted (the machine is shared); the last glyph must be there.
    let mut c = Context::with_framebuffer(800, 600, true);
    c.pixel_store_i(gl::UNPACK_ALIGNMENT, 1); // as GLUT does
    let glyph = [0xffu8; 13];
    c.window_pos_2i(0, 10);
    let t = std::time::Instant::now();
    for i in 0..1000 {
        if i % 90 == 0 {
            c.window_pos_2i(0, 10 + 14 * (i / 90));
        }
        c.bitmap(8, 13, 0.0, 0.0, 9.0, 0.0, &glyph);
    }
    println!("1000 glBitmap glyphs: {:?}", t.elapsed());
    // Glyph 999 is the 9th of row 11: x = 8 * 9 = 72, y = 10 + 14 * 11 = 164.
    assert_eq!(px(&c, 72, 164), [255; 4]);
    assert_eq!(c.get_error(), None);
}
