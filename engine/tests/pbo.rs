//! Pixel buffer objects (`ARB_pixel_buffer_object`, core in GL 2.1): the pack and unpack
//! targets and bindings, every pixel command with a buffer as its source or destination,
//! and the errors the ARB text adds (sections 3.6.3, 3.6.4, 3.8.1, 4.3.2 and 6.1 as
//! amended).
//!
//! References: the images are computed here (a clear of 8-bit channels reads back
//! `round(c * 255)`, exactly, by section 4.3.2's conversion; unpacked unsigned bytes are
//! `k / 255` and pack back as `k`), and each buffer result is also compared with the same
//! command on client memory under the same pixel store state, which the engine's pixel tests
//! check against the specification and llvmpipe. Every comparison is exact: all values are
//! 8-bit channels or whole integers that the conversions carry without rounding.

use tessera_engine::{gl, Context, GlError, Pixels};

const W: u32 = 16;

fn ctx() -> Context {
    let mut c = Context::with_framebuffer(W, W, true);
    c.clear_color(0.0, 0.0, 0.0, 0.0);
    c.clear(gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT | gl::STENCIL_BUFFER_BIT);
    c
}

/// A new buffer bound to `target` holding `data`.
fn buffer(c: &mut Context, target: u32, data: &[u8]) -> u32 {
    let name = c.gen_buffers(1)[0];
    c.bind_buffer(target, name);
    c.buffer_data(target, data.len() as isize, Some(data), gl::STREAM_DRAW);
    name
}

/// The whole store of the buffer bound to `target` (through `glMapBuffer`).
fn contents(c: &mut Context, target: u32) -> Vec<u8> {
    assert!(c.map_buffer(target, gl::READ_ONLY).is_some());
    let v = c.mapped_buffer_mut(target).expect("mapped").to_vec();
    assert!(c.unmap_buffer(target));
    v
}

/// The framebuffer of [`ctx`] with two colours: (51, 102, 153, 204) everywhere and
/// (255, 0, 128, 255) in the 4x3 rectangle at (2, 1).
fn two_colours(c: &mut Context) {
    c.clear_color(0.2, 0.4, 0.6, 0.8);
    c.clear(gl::COLOR_BUFFER_BIT);
    c.enable(gl::SCISSOR_TEST);
    c.scissor(2, 1, 4, 3);
    c.clear_color(1.0, 0.0, 128.0 / 255.0, 1.0);
    c.clear(gl::COLOR_BUFFER_BIT);
    c.disable(gl::SCISSOR_TEST);
}

fn colour_at(x: usize, y: usize) -> [u8; 4] {
    if (2..6).contains(&x) && (1..4).contains(&y) {
        [255, 0, 128, 255]
    } else {
        [51, 102, 153, 204]
    }
}

#[test]
fn bindings_and_targets() {
    let mut c = ctx();
    assert_eq!(c.get_integerv(gl::PIXEL_PACK_BUFFER_BINDING), [0]);
    assert_eq!(c.get_integerv(gl::PIXEL_UNPACK_BUFFER_BINDING), [0]);
    let p = buffer(&mut c, gl::PIXEL_PACK_BUFFER, &[1, 2, 3, 4]);
    let u = buffer(&mut c, gl::PIXEL_UNPACK_BUFFER, &[5, 6]);
    assert_eq!(c.get_integerv(gl::PIXEL_PACK_BUFFER_BINDING), [p as i32]);
    assert_eq!(c.get_integerv(gl::PIXEL_UNPACK_BUFFER_BINDING), [u as i32]);
    // The other buffer calls take both targets.
    assert_eq!(
        c.get_buffer_parameter_iv(gl::PIXEL_PACK_BUFFER, gl::BUFFER_SIZE),
        Some(4)
    );
    assert_eq!(
        c.get_buffer_parameter_iv(gl::PIXEL_UNPACK_BUFFER, gl::BUFFER_USAGE),
        Some(gl::STREAM_DRAW as i32)
    );
    c.buffer_sub_data(gl::PIXEL_PACK_BUFFER, 1, &[9, 9]);
    let mut got = [0u8; 4];
    c.get_buffer_sub_data(gl::PIXEL_PACK_BUFFER, 0, &mut got);
    assert_eq!(got, [1, 9, 9, 4]);
    assert_eq!(contents(&mut c, gl::PIXEL_UNPACK_BUFFER), [5, 6]);
    assert_eq!(c.get_error(), None);
    // Deleting a bound buffer unbinds it.
    c.delete_buffers(&[p, u]);
    assert_eq!(c.get_integerv(gl::PIXEL_PACK_BUFFER_BINDING), [0]);
    assert_eq!(c.get_integerv(gl::PIXEL_UNPACK_BUFFER_BINDING), [0]);
    // With 0 bound the buffer calls are GL_INVALID_OPERATION, as for the vertex targets.
    c.buffer_sub_data(gl::PIXEL_PACK_BUFFER, 0, &[1]);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    assert_eq!(c.get_error(), None);
}

#[test]
fn read_pixels_into_a_pack_buffer_with_offset_and_pack_state() {
    let mut c = ctx();
    two_colours(&mut c);
    // Rows of 7 RGB pixels (21 bytes, aligned to 8: 24), 1 row and 2 pixels skipped.
    c.pixel_store_i(gl::PACK_ALIGNMENT, 8);
    c.pixel_store_i(gl::PACK_ROW_LENGTH, 7);
    c.pixel_store_i(gl::PACK_SKIP_ROWS, 1);
    c.pixel_store_i(gl::PACK_SKIP_PIXELS, 2);
    let (w, h) = (5usize, 4usize);
    let offset = 8;
    let span = 24 * (1 + h - 1) + 3 * (2 + w);
    let fill = vec![0xABu8; offset + span + 5];
    buffer(&mut c, gl::PIXEL_PACK_BUFFER, &fill);
    c.read_pixels_to_buffer(1, 0, w as i32, h as i32, gl::RGB, gl::UNSIGNED_BYTE, offset);
    assert_eq!(c.get_error(), None);
    let got = contents(&mut c, gl::PIXEL_PACK_BUFFER);
    // Expected: the addressed bytes from the two colours, every other byte untouched.
    let mut want = fill.clone();
    for j in 0..h {
        for i in 0..w {
            let at = offset + 24 * (1 + j) + 3 * (2 + i);
            want[at..at + 3].copy_from_slice(&colour_at(1 + i, j)[..3]);
        }
    }
    assert_eq!(got, want);
    // The same command into client memory writes the same bytes at the same places.
    c.bind_buffer(gl::PIXEL_PACK_BUFFER, 0);
    let mut client = vec![0xABu8; span];
    c.read_pixels_into(
        1,
        0,
        w as i32,
        h as i32,
        gl::RGB,
        gl::UNSIGNED_BYTE,
        &mut client,
    );
    assert_eq!(c.get_error(), None);
    assert_eq!(&got[offset..offset + span], &client[..]);
}

#[test]
fn read_pixels_of_floats_and_an_empty_image() {
    let mut c = ctx();
    two_colours(&mut c);
    c.pixel_store_i(gl::PACK_ALIGNMENT, 4);
    buffer(&mut c, gl::PIXEL_PACK_BUFFER, &[0; 64]);
    // One RGBA float pixel at offset 12 (a multiple of 4).
    c.read_pixels_to_buffer(3, 2, 1, 1, gl::RGBA, gl::FLOAT, 12);
    assert_eq!(c.get_error(), None);
    let got = contents(&mut c, gl::PIXEL_PACK_BUFFER);
    let f = |k: usize| f32::from_ne_bytes([got[k], got[k + 1], got[k + 2], got[k + 3]]);
    // 8-bit channels read as k / 255.
    assert_eq!([f(12), f(16), f(20), f(24)], [1.0, 0.0, 128.0 / 255.0, 1.0]);
    assert!(got[..12].iter().chain(&got[28..]).all(|&b| b == 0));
    // An empty image addresses nothing: no error even at an offset past the end.
    c.read_pixels_to_buffer(0, 0, 0, 3, gl::RGBA, gl::UNSIGNED_BYTE, 1000);
    assert_eq!(c.get_error(), None);
}

#[test]
fn tex_image_from_an_unpack_buffer_and_get_tex_image_into_a_pack_buffer() {
    let mut c = ctx();
    // A 3x2 RGBA image in rows of 4 pixels, 1 pixel skipped, at offset 4 of the buffer.
    let texel = |i: usize, j: usize| [10 * i as u8 + 1, 20 * j as u8 + 2, 3, 200 + i as u8];
    let mut data = vec![0u8; 4 + 16 * 2];
    for j in 0..2 {
        for i in 0..3 {
            let at = 4 + 16 * j + 4 * (1 + i);
            data[at..at + 4].copy_from_slice(&texel(i, j));
        }
    }
    buffer(&mut c, gl::PIXEL_UNPACK_BUFFER, &data);
    c.pixel_store_i(gl::UNPACK_ROW_LENGTH, 4);
    c.pixel_store_i(gl::UNPACK_SKIP_PIXELS, 1);
    let t = c.gen_textures(1)[0];
    c.bind_texture(gl::TEXTURE_2D, t);
    c.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::RGBA8 as i32,
        3,
        2,
        0,
        gl::RGBA,
        gl::UNSIGNED_BYTE,
        Pixels::Buffer(4),
    );
    assert_eq!(c.get_error(), None);
    let mut want = Vec::new();
    for j in 0..2 {
        for i in 0..3 {
            want.extend_from_slice(&texel(i, j));
        }
    }
    assert_eq!(
        c.get_tex_image(gl::TEXTURE_2D, 0, gl::RGBA, gl::UNSIGNED_BYTE),
        want
    );

    // A sub-image from the buffer: texel (1, 1) from the bytes at offset 8.
    c.pixel_store_i(gl::UNPACK_ROW_LENGTH, 0);
    c.pixel_store_i(gl::UNPACK_SKIP_PIXELS, 0);
    c.tex_sub_image_2d(
        gl::TEXTURE_2D,
        0,
        1,
        1,
        1,
        1,
        gl::RGBA,
        gl::UNSIGNED_BYTE,
        Pixels::Buffer(8),
    );
    assert_eq!(c.get_error(), None);
    want[16..20].copy_from_slice(&data[8..12]);
    assert_eq!(
        c.get_tex_image(gl::TEXTURE_2D, 0, gl::RGBA, gl::UNSIGNED_BYTE),
        want
    );

    // Floats from the buffer at offset 4 (a multiple of 4) into a float texture: exact.
    let texels = [0.125f32, -2.0, 3.5, 1.0, 0.0, 0.75, 1e-3, 65536.0];
    let mut floats = vec![0u8; 4];
    floats.extend(texels.iter().flat_map(|v| v.to_ne_bytes()));
    c.buffer_data(
        gl::PIXEL_UNPACK_BUFFER,
        floats.len() as isize,
        Some(&floats),
        gl::STREAM_DRAW,
    );
    let ft = c.gen_textures(1)[0];
    c.bind_texture(gl::TEXTURE_2D, ft);
    c.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::RGBA32F as i32,
        2,
        1,
        0,
        gl::RGBA,
        gl::FLOAT,
        Pixels::Buffer(4),
    );
    assert_eq!(c.get_error(), None);
    let back = c.get_tex_image(gl::TEXTURE_2D, 0, gl::RGBA, gl::FLOAT);
    assert_eq!(&back[..], &floats[4..]);
    c.bind_texture(gl::TEXTURE_2D, t);

    // glGetTexImage into a pack buffer at offset 3 (GL_UNSIGNED_BYTE: any offset).
    buffer(&mut c, gl::PIXEL_PACK_BUFFER, &[7; 3 + 24 + 2]);
    c.get_tex_image_to_buffer(gl::TEXTURE_2D, 0, gl::RGBA, gl::UNSIGNED_BYTE, 3);
    assert_eq!(c.get_error(), None);
    let got = contents(&mut c, gl::PIXEL_PACK_BUFFER);
    assert_eq!(&got[..3], &[7; 3]);
    assert_eq!(&got[3..27], &want[..]);
    assert_eq!(&got[27..], &[7; 2]);
}

#[test]
fn draw_pixels_and_bitmap_from_an_unpack_buffer() {
    let mut c = ctx();
    // A 2x2 RGBA image at offset 4, rows aligned to 4 (8 bytes: no padding).
    let img = [
        [10u8, 20, 30, 255],
        [40, 50, 60, 255],
        [70, 80, 90, 255],
        [100, 110, 120, 255],
    ];
    let mut data = vec![0u8; 4];
    for p in &img {
        data.extend_from_slice(p);
    }
    // A 3x2 bitmap at offset 20: rows 0b101 and 0b010, MSB first, one byte per row
    // (alignment 1).
    data.extend_from_slice(&[0, 0, 0, 0, 0b1010_0000, 0b0100_0000]);
    buffer(&mut c, gl::PIXEL_UNPACK_BUFFER, &data);
    c.window_pos_2i(3, 4);
    c.draw_pixels_from_buffer(2, 2, gl::RGBA, gl::UNSIGNED_BYTE, 4);
    assert_eq!(c.get_error(), None);
    for (k, p) in img.iter().enumerate() {
        let (x, y) = (3 + k as u32 % 2, 4 + k as u32 / 2);
        assert_eq!(c.read_pixels_rgba8(x, y, 1, 1), p, "pixel ({x}, {y})");
    }
    c.pixel_store_i(gl::UNPACK_ALIGNMENT, 1);
    c.color_4f(1.0, 1.0, 0.0, 1.0);
    c.window_pos_2i(8, 8);
    c.bitmap_from_buffer(3, 2, 0.0, 0.0, 5.0, 0.0, 24);
    assert_eq!(c.get_error(), None);
    let lit = [(0, 0), (2, 0), (1, 1)];
    for y in 0..2 {
        for x in 0..3 {
            let want = if lit.contains(&(x, y)) {
                [255, 255, 0, 255]
            } else {
                [0, 0, 0, 0]
            };
            assert_eq!(
                c.read_pixels_rgba8(8 + x, 8 + y, 1, 1),
                want,
                "bit ({x}, {y})"
            );
        }
    }
    // The raster position moved by (5, 0).
    assert_eq!(c.get_floatv(gl::CURRENT_RASTER_POSITION)[..2], [13.0, 8.0]);
}

#[test]
fn a_display_list_keeps_the_image_the_buffer_held_when_compiled() {
    let mut c = ctx();
    let b = buffer(&mut c, gl::PIXEL_UNPACK_BUFFER, &[200, 100, 50, 255]);
    let list = c.gen_lists(1);
    c.new_list(list, gl::COMPILE);
    c.draw_pixels_from_buffer(1, 1, gl::RGBA, gl::UNSIGNED_BYTE, 0);
    c.end_list();
    c.buffer_sub_data(gl::PIXEL_UNPACK_BUFFER, 0, &[1, 2, 3, 4]);
    c.bind_buffer(gl::PIXEL_UNPACK_BUFFER, 0);
    c.window_pos_2i(5, 5);
    c.call_list(list);
    assert_eq!(c.get_error(), None);
    assert_eq!(c.read_pixels_rgba8(5, 5, 1, 1), [200, 100, 50, 255]);

    // A buffer that cannot be read: the error is the list's, raised when it executes (as
    // for every compiled call; section 5.4), for pixel rectangles and textures alike.
    c.bind_buffer(gl::PIXEL_UNPACK_BUFFER, b);
    let bad = c.gen_lists(1);
    c.new_list(bad, gl::COMPILE);
    c.draw_pixels_from_buffer(2, 1, gl::RGBA, gl::UNSIGNED_BYTE, 0);
    c.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::RGBA8 as i32,
        1,
        1,
        0,
        gl::RGBA,
        gl::UNSIGNED_BYTE,
        Pixels::Buffer(2),
    );
    c.end_list();
    assert_eq!(c.get_error(), None);
    c.call_list(bad);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    assert_eq!(c.get_error(), None);
}

#[test]
fn polygon_stipple_and_pixel_maps_through_buffers() {
    let mut c = ctx();
    // A 32x32 stipple at offset 2: every byte of row r is 7r (mod 256).
    let mut stipple = vec![0u8; 2];
    for row in 0..32u8 {
        stipple.extend_from_slice(&[row.wrapping_mul(7); 4]);
    }
    buffer(&mut c, gl::PIXEL_UNPACK_BUFFER, &stipple);
    c.polygon_stipple_from_buffer(2);
    assert_eq!(c.get_error(), None);
    c.bind_buffer(gl::PIXEL_UNPACK_BUFFER, 0);
    let mut client = [0u8; 128];
    c.get_polygon_stipple(&mut client);
    assert_eq!(&client[..], &stipple[2..]);
    buffer(&mut c, gl::PIXEL_PACK_BUFFER, &[0; 130]);
    c.get_polygon_stipple_to_buffer(1);
    assert_eq!(c.get_error(), None);
    let got = contents(&mut c, gl::PIXEL_PACK_BUFFER);
    assert_eq!(&got[1..129], &stipple[2..]);
    assert_eq!((got[0], got[129]), (0, 0));

    // GL_PIXEL_MAP_I_TO_R of four floats at offset 4, and S_TO_S of ushorts at offset 2.
    let map = [0.0f32, 0.25, 0.5, 1.0];
    let mut bytes: Vec<u8> = vec![0; 4];
    bytes.extend(map.iter().flat_map(|v| v.to_ne_bytes()));
    buffer(&mut c, gl::PIXEL_UNPACK_BUFFER, &bytes);
    c.pixel_map_from_buffer(gl::PIXEL_MAP_I_TO_R, 4, gl::FLOAT, 4);
    assert_eq!(c.get_error(), None);
    assert_eq!(c.get_pixel_mapfv(gl::PIXEL_MAP_I_TO_R), map);
    let s: Vec<u8> = [0u16, 3, 9, 27, 81]
        .iter()
        .flat_map(|v| v.to_ne_bytes())
        .collect();
    c.buffer_data(gl::PIXEL_UNPACK_BUFFER, 12, None, gl::STREAM_DRAW);
    c.buffer_sub_data(gl::PIXEL_UNPACK_BUFFER, 2, &s[2..]);
    c.pixel_map_from_buffer(gl::PIXEL_MAP_S_TO_S, 4, gl::UNSIGNED_SHORT, 2);
    assert_eq!(c.get_error(), None);
    assert_eq!(c.get_pixel_mapusv(gl::PIXEL_MAP_S_TO_S), [3, 9, 27, 81]);
    // Back out as unsigned ints at offset 8: the colour map as round(v * (2^32 - 1)).
    c.buffer_data(gl::PIXEL_PACK_BUFFER, 24, None, gl::STREAM_READ);
    c.get_pixel_map_to_buffer(gl::PIXEL_MAP_I_TO_R, gl::UNSIGNED_INT, 8);
    assert_eq!(c.get_error(), None);
    let got = contents(&mut c, gl::PIXEL_PACK_BUFFER);
    let u: Vec<u32> = got[8..24]
        .chunks_exact(4)
        .map(|b| u32::from_ne_bytes([b[0], b[1], b[2], b[3]]))
        .collect();
    assert_eq!(u, [0, 1073741824, 2147483648, 4294967295]);
    assert_eq!(&got[..8], &[0; 8]);
}

#[test]
fn unpack_errors() {
    let mut c = ctx();
    let t = c.gen_textures(1)[0];
    c.bind_texture(gl::TEXTURE_2D, t);
    let upload = |c: &mut Context, ty: u32, offset: usize| {
        c.tex_image_2d(
            gl::TEXTURE_2D,
            0,
            gl::RGBA8 as i32,
            2,
            2,
            0,
            gl::RGBA,
            ty,
            Pixels::Buffer(offset),
        );
        c.get_error()
    };
    // No unpack buffer bound: an offset has nothing to address.
    assert_eq!(
        upload(&mut c, gl::UNSIGNED_BYTE, 0),
        Some(GlError::InvalidOperation)
    );
    c.draw_pixels_from_buffer(1, 1, gl::RGBA, gl::UNSIGNED_BYTE, 0);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));

    buffer(&mut c, gl::PIXEL_UNPACK_BUFFER, &[0; 16]);
    assert_eq!(upload(&mut c, gl::UNSIGNED_BYTE, 0), None);
    // 16 bytes from offset 1 pass the end by one.
    assert_eq!(
        upload(&mut c, gl::UNSIGNED_BYTE, 1),
        Some(GlError::InvalidOperation)
    );
    // GL_UNSIGNED_SHORT at an odd offset (2x2x4 shorts are 32 bytes: make room first).
    c.buffer_data(gl::PIXEL_UNPACK_BUFFER, 64, None, gl::STREAM_DRAW);
    assert_eq!(upload(&mut c, gl::UNSIGNED_SHORT, 2), None);
    assert_eq!(
        upload(&mut c, gl::UNSIGNED_SHORT, 3),
        Some(GlError::InvalidOperation)
    );
    assert_eq!(
        upload(&mut c, gl::FLOAT, 6),
        Some(GlError::InvalidOperation)
    );
    // The row length widens the span: 2 rows of 20 pixels pass 64 bytes.
    c.pixel_store_i(gl::UNPACK_ROW_LENGTH, 20);
    assert_eq!(
        upload(&mut c, gl::UNSIGNED_BYTE, 0),
        Some(GlError::InvalidOperation)
    );
    c.pixel_store_i(gl::UNPACK_ROW_LENGTH, 0);
    // The upload's own errors come first.
    c.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::RGBA8 as i32,
        -1,
        2,
        0,
        gl::RGBA,
        gl::UNSIGNED_BYTE,
        Pixels::Buffer(1000),
    );
    assert_eq!(c.get_error(), Some(GlError::InvalidValue));
    c.draw_pixels_from_buffer(1, 1, gl::RGBA, gl::RGBA, 1000);
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));

    // A mapped buffer is not a source.
    assert!(c
        .map_buffer(gl::PIXEL_UNPACK_BUFFER, gl::WRITE_ONLY)
        .is_some());
    assert_eq!(
        upload(&mut c, gl::UNSIGNED_BYTE, 0),
        Some(GlError::InvalidOperation)
    );
    c.tex_sub_image_2d(
        gl::TEXTURE_2D,
        0,
        0,
        0,
        1,
        1,
        gl::RGBA,
        gl::UNSIGNED_BYTE,
        Pixels::Buffer(0),
    );
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    c.draw_pixels_from_buffer(1, 1, gl::RGBA, gl::UNSIGNED_BYTE, 0);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    c.bitmap_from_buffer(1, 1, 0.0, 0.0, 0.0, 0.0, 0);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    c.polygon_stipple_from_buffer(0);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    c.pixel_map_from_buffer(gl::PIXEL_MAP_I_TO_R, 1, gl::FLOAT, 0);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    assert!(c.unmap_buffer(gl::PIXEL_UNPACK_BUFFER));

    // Out of range for the stipple (128 bytes), the bitmap and the maps.
    c.polygon_stipple_from_buffer(0);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    c.pixel_store_i(gl::UNPACK_ALIGNMENT, 1);
    c.bitmap_from_buffer(8, 65, 0.0, 0.0, 0.0, 0.0, 0);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    c.pixel_map_from_buffer(gl::PIXEL_MAP_I_TO_R, 16, gl::FLOAT, 4);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    c.pixel_map_from_buffer(gl::PIXEL_MAP_I_TO_R, 2, gl::FLOAT, 2);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    // A map size GL rejects is GL_INVALID_VALUE whatever the buffer.
    c.pixel_map_from_buffer(gl::PIXEL_MAP_I_TO_R, 3, gl::FLOAT, 0);
    assert_eq!(c.get_error(), Some(GlError::InvalidValue));

    // Compressed uploads: the range is checked first, then the call fails as it does
    // without a buffer (no compressed format exists).
    assert_eq!(c.compressed_data_from_buffer(60, 8), None);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    assert_eq!(c.compressed_data_from_buffer(56, 8), Some(vec![0; 8]));
    assert_eq!(c.get_error(), None);
    assert_eq!(c.compressed_data_from_buffer(0, -1), None);
    assert_eq!(c.get_error(), Some(GlError::InvalidValue));
    assert_eq!(c.get_error(), None);
}

#[test]
fn pack_errors() {
    let mut c = ctx();
    two_colours(&mut c);
    // No pack buffer bound.
    c.read_pixels_to_buffer(0, 0, 1, 1, gl::RGBA, gl::UNSIGNED_BYTE, 0);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    buffer(&mut c, gl::PIXEL_PACK_BUFFER, &[0x11; 16]);
    // 2x2 RGBA bytes fill 16 bytes exactly; one more row passes the end.
    c.read_pixels_to_buffer(0, 0, 2, 2, gl::RGBA, gl::UNSIGNED_BYTE, 0);
    assert_eq!(c.get_error(), None);
    c.read_pixels_to_buffer(0, 0, 2, 2, gl::RGBA, gl::UNSIGNED_BYTE, 4);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    c.read_pixels_to_buffer(0, 0, 1, 1, gl::RGBA, gl::FLOAT, 0);
    assert_eq!(c.get_error(), None);
    c.read_pixels_to_buffer(0, 0, 1, 1, gl::LUMINANCE, gl::FLOAT, 2);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    c.read_pixels_to_buffer(0, 0, 1, 1, gl::RGB, gl::UNSIGNED_SHORT_5_6_5, 1);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    // A failed command leaves the buffer as it was.
    c.buffer_sub_data(gl::PIXEL_PACK_BUFFER, 0, &[0x11; 16]);
    c.read_pixels_to_buffer(0, 0, 1, 1, gl::DEPTH_STENCIL, gl::UNSIGNED_BYTE, 0);
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));
    assert_eq!(contents(&mut c, gl::PIXEL_PACK_BUFFER), [0x11; 16]);
    // Mapped.
    assert!(c.map_buffer(gl::PIXEL_PACK_BUFFER, gl::READ_ONLY).is_some());
    c.read_pixels_to_buffer(0, 0, 1, 1, gl::RGBA, gl::UNSIGNED_BYTE, 0);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    c.get_polygon_stipple_to_buffer(0);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    c.get_pixel_map_to_buffer(gl::PIXEL_MAP_I_TO_R, gl::FLOAT, 0);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    assert!(c.unmap_buffer(gl::PIXEL_PACK_BUFFER));
    // The 128-byte stipple does not fit in 16 bytes; a float map at an odd offset.
    c.get_polygon_stipple_to_buffer(0);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    c.get_pixel_map_to_buffer(gl::PIXEL_MAP_I_TO_R, gl::FLOAT, 1);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    c.get_pixel_map_to_buffer(gl::PIXEL_MAP_I_TO_R, gl::FLOAT, 12);
    assert_eq!(c.get_error(), None);
    // glGetTexImage of a 2x2 RGBA texture (16 bytes) at offset 4.
    let t = c.gen_textures(1)[0];
    c.bind_texture(gl::TEXTURE_2D, t);
    c.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::RGBA8 as i32,
        2,
        2,
        0,
        gl::RGBA,
        gl::UNSIGNED_BYTE,
        Pixels::None,
    );
    c.get_tex_image_to_buffer(gl::TEXTURE_2D, 0, gl::RGBA, gl::UNSIGNED_BYTE, 4);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    c.get_tex_image_to_buffer(gl::TEXTURE_2D, 0, gl::RGBA, gl::UNSIGNED_BYTE, 0);
    assert_eq!(c.get_error(), None);
    c.get_tex_image_to_buffer(gl::TEXTURE_2D, 0, gl::RGBA, gl::FLOAT, 0);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    // A bad level is the call's own error.
    c.get_tex_image_to_buffer(gl::TEXTURE_2D, -1, gl::RGBA, gl::UNSIGNED_BYTE, 0);
    assert_eq!(c.get_error(), Some(GlError::InvalidValue));
    assert_eq!(c.get_error(), None);
}

#[test]
fn client_pixel_store_attributes_save_the_bindings() {
    // ARB_pixel_buffer_object's state table puts both bindings in the pixel-store group, so
    // glPushClientAttrib(GL_CLIENT_PIXEL_STORE_BIT) saves them (as Mesa does).
    let mut c = ctx();
    let u = buffer(&mut c, gl::PIXEL_UNPACK_BUFFER, &[0; 4]);
    c.push_client_attrib(gl::CLIENT_PIXEL_STORE_BIT);
    let p = buffer(&mut c, gl::PIXEL_PACK_BUFFER, &[0; 4]);
    c.bind_buffer(gl::PIXEL_UNPACK_BUFFER, 0);
    c.pixel_store_i(gl::UNPACK_ALIGNMENT, 2);
    c.pop_client_attrib();
    assert_eq!(c.get_integerv(gl::UNPACK_ALIGNMENT), [4]);
    assert_eq!(c.get_integerv(gl::PIXEL_UNPACK_BUFFER_BINDING), [u as i32]);
    assert_eq!(c.get_integerv(gl::PIXEL_PACK_BUFFER_BINDING), [0]);
    // A buffer deleted while saved is not rebound.
    c.bind_buffer(gl::PIXEL_PACK_BUFFER, p);
    c.push_client_attrib(gl::CLIENT_PIXEL_STORE_BIT);
    c.delete_buffers(&[p]);
    c.pop_client_attrib();
    assert_eq!(c.get_integerv(gl::PIXEL_PACK_BUFFER_BINDING), [0]);
    // The vertex array bit leaves them alone.
    c.push_client_attrib(gl::CLIENT_VERTEX_ARRAY_BIT);
    c.bind_buffer(gl::PIXEL_UNPACK_BUFFER, 0);
    c.pop_client_attrib();
    assert_eq!(c.get_integerv(gl::PIXEL_UNPACK_BUFFER_BINDING), [0]);
    assert_eq!(c.get_error(), None);
}
