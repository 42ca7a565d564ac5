//! Vertex specification and fetch (OpenGL 2.1 sections 2.6-2.9): immediate mode, client and
//! buffer-object arrays of every type, GL 2.1 table 2.9 normalisation, current-value
//! defaults, generic attribute 0 aliasing, and the kernel ABI's SoA layout.

mod common;

use common::{no_error, program};
use tessera_engine::attribs::PrimitiveMode;
use tessera_engine::{gl, ClientArray, Context, GlError, Pointer, VertexInputs, VertexRange};
use tessera_glsl::Program;

/// A program reading built-in and generic attributes, and its linked IR.
fn setup() -> (Context, u32, Program) {
    let mut ctx = Context::new();
    let vs = "attribute vec3 height; attribute vec2 uv; attribute float w;
        void main() {
            gl_Position = gl_Vertex + vec4(height, w) + vec4(uv, 0.0, 0.0);
            gl_FrontColor = gl_Color + vec4(gl_Normal, 0.0) + gl_MultiTexCoord1 + gl_SecondaryColor;
            gl_FogFragCoord = gl_FogCoord;
        }";
    let p = program(
        &mut ctx,
        Some(vs),
        Some("void main() { gl_FragColor = gl_Color * gl_FogFragCoord; }"),
    );
    ctx.use_program(p);
    ctx.prepare_draw().expect("prepare");
    let prog = (*ctx.current_executable().expect("exe").program).clone();
    (ctx, p, prog)
}

/// The fetched value of attribute `name` (all its components) for vertex `v`.
fn attr(prog: &Program, inputs: &VertexInputs, v: usize, name: &str) -> Vec<f32> {
    let a = prog
        .attributes
        .iter()
        .find(|a| a.name == name)
        .unwrap_or_else(|| panic!("no {name}"));
    let n = a.ty.components() as usize;
    (0..n)
        .map(|c| inputs.get(v, a.first_slot as usize + c))
        .collect()
}

#[test]
fn immediate_mode_captures_the_current_attributes() {
    let (mut ctx, p, prog) = setup();
    let h = ctx.get_attrib_location(p, "height") as u32;
    ctx.begin(gl::TRIANGLE_STRIP);
    // The tutorial's example: a generic attribute per vertex.
    ctx.vertex_attrib_3f(h, 2.0, 0.0, 0.0);
    ctx.color_3f(1.0, 0.0, 0.0);
    ctx.vertex_2f(-1.0, 1.0);
    ctx.vertex_attrib_3f(h, -2.0, 0.0, 0.0);
    ctx.normal_3f(0.0, 1.0, 0.0);
    ctx.multi_tex_coord_2f(gl::TEXTURE1, 0.25, 0.75);
    ctx.secondary_color_3f(0.1, 0.2, 0.3);
    ctx.fog_coord_f(4.0);
    ctx.vertex_3f(1.0, 1.0, 0.5);
    // glVertexAttrib with index 0 emits a vertex, exactly like glVertex.
    ctx.vertex_attrib_4f(0, 5.0, 6.0, 7.0, 8.0);
    ctx.end();
    no_error(&mut ctx);
    let prim = ctx.take_immediate_primitive().expect("primitive");
    assert_eq!(prim.mode, PrimitiveMode::TriangleStrip);
    assert_eq!(prim.vertex_count(), 3);
    let mut inputs = VertexInputs::default();
    ctx.fetch_immediate(&prog, &prim, &mut inputs)
        .expect("fetch");
    assert_eq!(
        attr(&prog, &inputs, 0, "gl_Vertex"),
        vec![-1.0, 1.0, 0.0, 1.0]
    );
    assert_eq!(attr(&prog, &inputs, 0, "height"), vec![2.0, 0.0, 0.0]);
    assert_eq!(
        attr(&prog, &inputs, 0, "gl_Color"),
        vec![1.0, 0.0, 0.0, 1.0]
    );
    assert_eq!(
        attr(&prog, &inputs, 0, "gl_Normal"),
        vec![0.0, 0.0, 1.0],
        "initial normal"
    );
    assert_eq!(attr(&prog, &inputs, 1, "height"), vec![-2.0, 0.0, 0.0]);
    assert_eq!(attr(&prog, &inputs, 1, "gl_Normal"), vec![0.0, 1.0, 0.0]);
    assert_eq!(
        attr(&prog, &inputs, 1, "gl_MultiTexCoord1"),
        vec![0.25, 0.75, 0.0, 1.0]
    );
    assert_eq!(
        attr(&prog, &inputs, 1, "gl_SecondaryColor"),
        vec![0.1, 0.2, 0.3, 1.0]
    );
    assert_eq!(attr(&prog, &inputs, 1, "gl_FogCoord"), vec![4.0]);
    assert_eq!(
        attr(&prog, &inputs, 2, "gl_Vertex"),
        vec![5.0, 6.0, 7.0, 8.0]
    );
    // One vertex per glVertex, no padding (the rasterizer groups vertices itself).
    assert_eq!(inputs.vertices, 3);
    assert_eq!(inputs.data.len(), 3 * prog.vertex.inputs.len());
}

#[test]
fn begin_end_errors() {
    let mut ctx = Context::new();
    ctx.end();
    assert_eq!(
        ctx.get_error(),
        Some(GlError::InvalidOperation),
        "end without begin"
    );
    ctx.begin(gl::POLYGON + 1);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidEnum));
    ctx.begin(gl::QUADS);
    ctx.begin(gl::QUADS);
    assert_eq!(
        ctx.get_error(),
        Some(GlError::InvalidOperation),
        "nested begin"
    );
    // State changes are not allowed inside; vertex data and materials are.
    ctx.enable(gl::DEPTH_TEST);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));
    assert!(!ctx.is_enabled(gl::DEPTH_TEST));
    ctx.get_error();
    ctx.material_f(gl::FRONT, gl::SHININESS, 10.0);
    ctx.color_4ub(255, 128, 0, 255);
    ctx.vertex_3f(0.0, 0.0, 0.0);
    no_error(&mut ctx);
    assert_eq!(
        ctx.prepare_draw(),
        Err(GlError::InvalidOperation),
        "no draws inside"
    );
    ctx.end();
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));
    assert_eq!(ctx.current_attribs().color, [1.0, 128.0 / 255.0, 0.0, 1.0]);
    // glVertex outside begin/end emits nothing.
    ctx.vertex_3f(1.0, 1.0, 1.0);
    let prim = ctx.take_immediate_primitive().expect("the quad");
    assert_eq!(prim.vertex_count(), 1);
    assert_eq!(ctx.take_immediate_primitive(), None);
}

#[test]
fn client_arrays_of_every_type_with_normalisation() {
    let (mut ctx, p, prog) = setup();
    // Positions: shorts, size 2 (z = 0, w = 1), stride 6 bytes (one padding short).
    ctx.vertex_pointer(
        2,
        gl::SHORT,
        6,
        Pointer::Client(ClientArray::from_slice(&[1i16, 2, 99, -3, 4, 99])),
    );
    ctx.enable_client_state(gl::VERTEX_ARRAY);
    // Colours: unsigned bytes, normalised by 255.
    ctx.color_pointer(
        4,
        gl::UNSIGNED_BYTE,
        0,
        Pointer::Client(ClientArray::from_bytes(vec![
            255u8, 0, 51, 255, 0, 255, 102, 0,
        ])),
    );
    ctx.enable_client_state(gl::COLOR_ARRAY);
    // Normals: signed bytes, (2c + 1) / 255.
    ctx.normal_pointer(
        gl::BYTE,
        0,
        Pointer::Client(ClientArray::from_slice(&[127i8, -128, 0, 0, 0, 127])),
    );
    ctx.enable_client_state(gl::NORMAL_ARRAY);
    // A generic attribute of unsigned shorts, normalised, and one of doubles.
    let h = ctx.get_attrib_location(p, "height") as u32;
    ctx.vertex_attrib_pointer(
        h,
        3,
        gl::UNSIGNED_SHORT,
        true,
        0,
        Pointer::Client(ClientArray::from_slice(&[65535u16, 0, 32768, 1, 2, 3])),
    );
    ctx.enable_vertex_attrib_array(h);
    let uv = ctx.get_attrib_location(p, "uv") as u32;
    ctx.vertex_attrib_pointer(
        uv,
        2,
        gl::DOUBLE,
        false,
        0,
        Pointer::Client(ClientArray::from_slice(&[0.5f64, 1.5, -2.0, 3.0])),
    );
    ctx.enable_vertex_attrib_array(uv);
    // Unnormalised ints are converted as numbers.
    let w = ctx.get_attrib_location(p, "w") as u32;
    ctx.vertex_attrib_pointer(
        w,
        1,
        gl::INT,
        false,
        0,
        Pointer::Client(ClientArray::from_slice(&[-7i32, 100000])),
    );
    ctx.enable_vertex_attrib_array(w);
    // Texture coordinates on set 1 via the client-active texture.
    ctx.client_active_texture(gl::TEXTURE1);
    ctx.tex_coord_pointer(
        3,
        gl::FLOAT,
        0,
        Pointer::floats(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]),
    );
    ctx.enable_client_state(gl::TEXTURE_COORD_ARRAY);
    no_error(&mut ctx);
    let mut inputs = VertexInputs::default();
    ctx.fetch_vertices(
        &prog,
        VertexRange::Range { first: 0, count: 2 },
        &mut inputs,
    )
    .expect("fetch");
    assert_eq!(
        attr(&prog, &inputs, 0, "gl_Vertex"),
        vec![1.0, 2.0, 0.0, 1.0]
    );
    assert_eq!(
        attr(&prog, &inputs, 1, "gl_Vertex"),
        vec![-3.0, 4.0, 0.0, 1.0]
    );
    assert_eq!(
        attr(&prog, &inputs, 0, "gl_Color"),
        vec![1.0, 0.0, 0.2, 1.0]
    );
    assert_eq!(
        attr(&prog, &inputs, 1, "gl_Color"),
        vec![0.0, 1.0, 0.4, 0.0]
    );
    let n0 = attr(&prog, &inputs, 0, "gl_Normal");
    assert_eq!(n0, vec![1.0, -1.0, (1.0 / 255.0f64) as f32]);
    let h0 = attr(&prog, &inputs, 0, "height");
    assert_eq!(h0, vec![1.0, 0.0, (32768.0 / 65535.0f64) as f32]);
    assert_eq!(attr(&prog, &inputs, 1, "uv"), vec![-2.0, 3.0]);
    assert_eq!(attr(&prog, &inputs, 1, "w"), vec![100000.0]);
    assert_eq!(
        attr(&prog, &inputs, 1, "gl_MultiTexCoord1"),
        vec![4.0, 5.0, 6.0, 1.0]
    );
    // Disabled arrays supply the current values.
    assert_eq!(
        attr(&prog, &inputs, 1, "gl_SecondaryColor"),
        vec![0.0, 0.0, 0.0, 1.0]
    );
    assert_eq!(attr(&prog, &inputs, 1, "gl_FogCoord"), vec![0.0]);
    ctx.disable_client_state(gl::COLOR_ARRAY);
    ctx.color_4f(0.5, 0.5, 0.5, 0.5);
    ctx.fetch_vertices(&prog, VertexRange::Indices(&[1, 0, 1]), &mut inputs)
        .expect("fetch");
    assert_eq!(inputs.vertices, 3);
    assert_eq!(attr(&prog, &inputs, 0, "gl_Color"), vec![0.5; 4]);
    assert_eq!(
        attr(&prog, &inputs, 1, "gl_Vertex"),
        vec![1.0, 2.0, 0.0, 1.0]
    );
    // An index past the end of an array is an error, not an out-of-bounds read.
    let r = ctx.fetch_vertices(&prog, VertexRange::Indices(&[2]), &mut inputs);
    assert_eq!(r, Err(GlError::InvalidOperation));
}

#[test]
fn buffer_objects_offsets_strides_and_deletion() {
    let (mut ctx, p, prog) = setup();
    let [vbo, ibo] = ctx.gen_buffers(2)[..] else {
        panic!("two names")
    };
    ctx.bind_buffer(gl::ARRAY_BUFFER, vbo);
    // Interleaved: position (3 floats) + height (3 floats), after 8 bytes of header.
    let mut data = vec![0u8; 8];
    for v in [
        [0.0f32, 1.0, 2.0, 10.0, 11.0, 12.0],
        [3.0, 4.0, 5.0, 13.0, 14.0, 15.0],
    ] {
        for x in v {
            data.extend_from_slice(&x.to_ne_bytes());
        }
    }
    ctx.buffer_data(
        gl::ARRAY_BUFFER,
        data.len() as isize,
        Some(&data),
        gl::STATIC_DRAW,
    );
    ctx.vertex_pointer(3, gl::FLOAT, 24, Pointer::Offset(8));
    ctx.enable_client_state(gl::VERTEX_ARRAY);
    let h = ctx.get_attrib_location(p, "height") as u32;
    ctx.vertex_attrib_pointer(h, 3, gl::FLOAT, false, 24, Pointer::Offset(20));
    ctx.enable_vertex_attrib_array(h);
    // A client pointer while a buffer is bound is ambiguous in Rust: refused.
    ctx.vertex_pointer(3, gl::FLOAT, 0, Pointer::floats(&[0.0; 3]));
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));
    assert_eq!(
        ctx.get_vertex_attrib_iv(h, gl::VERTEX_ATTRIB_ARRAY_BUFFER_BINDING),
        vec![vbo as i32]
    );
    assert_eq!(
        ctx.get_vertex_attrib_iv(h, gl::VERTEX_ATTRIB_ARRAY_STRIDE),
        vec![24]
    );
    let mut inputs = VertexInputs::default();
    ctx.fetch_vertices(
        &prog,
        VertexRange::Range { first: 0, count: 2 },
        &mut inputs,
    )
    .expect("fetch");
    assert_eq!(
        attr(&prog, &inputs, 1, "gl_Vertex"),
        vec![3.0, 4.0, 5.0, 1.0]
    );
    assert_eq!(attr(&prog, &inputs, 1, "height"), vec![13.0, 14.0, 15.0]);
    // glBufferSubData is seen by the next fetch.
    ctx.buffer_sub_data(gl::ARRAY_BUFFER, 8, &100.0f32.to_ne_bytes());
    ctx.fetch_vertices(
        &prog,
        VertexRange::Range { first: 0, count: 1 },
        &mut inputs,
    )
    .expect("fetch");
    assert_eq!(attr(&prog, &inputs, 0, "gl_Vertex")[0], 100.0);
    ctx.buffer_sub_data(gl::ARRAY_BUFFER, data.len() as isize - 2, &[0; 4]);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidValue));

    // Indices from an element array buffer.
    ctx.bind_buffer(gl::ELEMENT_ARRAY_BUFFER, ibo);
    let idx: Vec<u8> = [1u16, 0, 1].iter().flat_map(|i| i.to_ne_bytes()).collect();
    ctx.buffer_data(
        gl::ELEMENT_ARRAY_BUFFER,
        idx.len() as isize,
        Some(&idx),
        gl::STATIC_DRAW,
    );
    let mut list = Vec::new();
    ctx.read_indices(3, gl::UNSIGNED_SHORT, &Pointer::Offset(0), &mut list)
        .expect("indices");
    assert_eq!(list, vec![1, 0, 1]);
    assert_eq!(
        ctx.read_indices(4, gl::UNSIGNED_SHORT, &Pointer::Offset(0), &mut list),
        Err(GlError::InvalidOperation)
    );
    assert_eq!(
        ctx.read_indices(1, gl::FLOAT, &Pointer::Offset(0), &mut list),
        Err(GlError::InvalidEnum)
    );
    ctx.bind_buffer(gl::ELEMENT_ARRAY_BUFFER, 0);
    let client = Pointer::Client(ClientArray::from_slice(&[7u32, 1]));
    ctx.read_indices(2, gl::UNSIGNED_INT, &client, &mut list)
        .expect("client indices");
    assert_eq!(list, vec![7, 1]);

    // Deleting the buffer unbinds it and invalidates the arrays that sourced it.
    ctx.delete_buffers(&[vbo]);
    assert_eq!(ctx.get_integerv(gl::ARRAY_BUFFER_BINDING), vec![0]);
    assert!(!ctx.is_buffer(vbo));
    let r = ctx.fetch_vertices(
        &prog,
        VertexRange::Range { first: 0, count: 1 },
        &mut inputs,
    );
    assert_eq!(r, Err(GlError::InvalidOperation));
    no_error(&mut ctx);
}

#[test]
fn generic_attribute_zero_aliases_the_vertex_position() {
    let (mut ctx, _, prog) = setup();
    ctx.vertex_pointer(2, gl::FLOAT, 0, Pointer::floats(&[1.0, 1.0]));
    ctx.enable_client_state(gl::VERTEX_ARRAY);
    assert!(ctx.arrays_emit_vertices());
    ctx.vertex_attrib_pointer(
        0,
        4,
        gl::FLOAT,
        false,
        0,
        Pointer::floats(&[9.0, 8.0, 7.0, 6.0]),
    );
    ctx.enable_vertex_attrib_array(0);
    let mut inputs = VertexInputs::default();
    ctx.fetch_vertices(
        &prog,
        VertexRange::Range { first: 0, count: 1 },
        &mut inputs,
    )
    .expect("fetch");
    assert_eq!(
        attr(&prog, &inputs, 0, "gl_Vertex"),
        vec![9.0, 8.0, 7.0, 6.0],
        "generic 0 wins"
    );
    ctx.disable_vertex_attrib_array(0);
    ctx.disable_client_state(gl::VERTEX_ARRAY);
    assert!(
        !ctx.arrays_emit_vertices(),
        "nothing to draw without a position array"
    );
}

#[test]
fn vertex_major_layout_for_the_rasterizer() {
    let (mut ctx, p, prog) = setup();
    let n = 21usize;
    let pos: Vec<f32> = (0..n * 4).map(|i| i as f32).collect();
    ctx.vertex_pointer(4, gl::FLOAT, 0, Pointer::floats(&pos));
    ctx.enable_client_state(gl::VERTEX_ARRAY);
    let w = ctx.get_attrib_location(p, "w") as u32;
    let ws: Vec<f32> = (0..n).map(|i| -(i as f32)).collect();
    ctx.vertex_attrib_pointer(w, 1, gl::FLOAT, false, 0, Pointer::floats(&ws));
    ctx.enable_vertex_attrib_array(w);
    let mut inputs = VertexInputs::default();
    ctx.fetch_vertices(
        &prog,
        VertexRange::Range {
            first: 0,
            count: n as u32,
        },
        &mut inputs,
    )
    .expect("fetch");
    let n_inputs = prog.vertex.inputs.len();
    assert_eq!((inputs.vertices, inputs.n_inputs as usize), (21, n_inputs));
    assert_eq!(inputs.data.len(), 21 * n_inputs);
    assert_eq!(inputs.data.as_ptr() as usize % 16, 0, "16-byte aligned");
    let vert = prog
        .attributes
        .iter()
        .find(|a| a.name == "gl_Vertex")
        .expect("gl_Vertex");
    let raw = inputs.data.as_slice();
    // tessera_raster::Draw::vertices: slot s of vertex v at v * n_inputs + s.
    for v in 0..n {
        for c in 0..4 {
            let slot = vert.first_slot as usize + c;
            assert_eq!(raw[v * n_inputs + slot], (v * 4 + c) as f32);
        }
    }
    // The buffer is reused: a smaller draw does not reallocate.
    let ptr = inputs.data.as_ptr();
    ctx.fetch_vertices(
        &prog,
        VertexRange::Range { first: 3, count: 5 },
        &mut inputs,
    )
    .expect("fetch");
    assert_eq!(inputs.data.as_ptr(), ptr);
    assert_eq!(attr(&prog, &inputs, 0, "w"), vec![-3.0]);
}

#[test]
fn pointer_argument_errors() {
    let mut ctx = Context::new();
    let f = Pointer::floats(&[0.0; 4]);
    ctx.vertex_pointer(1, gl::FLOAT, 0, f.clone());
    assert_eq!(
        ctx.get_error(),
        Some(GlError::InvalidValue),
        "vertex size 1"
    );
    ctx.vertex_pointer(3, gl::UNSIGNED_BYTE, 0, f.clone());
    assert_eq!(
        ctx.get_error(),
        Some(GlError::InvalidEnum),
        "unsigned vertices"
    );
    ctx.color_pointer(2, gl::FLOAT, 0, f.clone());
    assert_eq!(ctx.get_error(), Some(GlError::InvalidValue));
    ctx.normal_pointer(gl::UNSIGNED_SHORT, 0, f.clone());
    assert_eq!(ctx.get_error(), Some(GlError::InvalidEnum));
    ctx.fog_coord_pointer(gl::INT, 0, f.clone());
    assert_eq!(ctx.get_error(), Some(GlError::InvalidEnum));
    ctx.vertex_attrib_pointer(16, 4, gl::FLOAT, false, 0, f.clone());
    assert_eq!(ctx.get_error(), Some(GlError::InvalidValue));
    ctx.vertex_attrib_pointer(1, 5, gl::FLOAT, false, 0, f.clone());
    assert_eq!(ctx.get_error(), Some(GlError::InvalidValue));
    ctx.vertex_attrib_pointer(1, 4, gl::FLOAT, false, -4, f.clone());
    assert_eq!(ctx.get_error(), Some(GlError::InvalidValue));
    ctx.vertex_attrib_pointer(1, 4, 0x1234, false, 0, f.clone());
    assert_eq!(ctx.get_error(), Some(GlError::InvalidEnum));
    ctx.vertex_pointer(3, gl::FLOAT, 0, Pointer::Offset(0));
    assert_eq!(
        ctx.get_error(),
        Some(GlError::InvalidOperation),
        "an offset needs a buffer"
    );
    ctx.enable_client_state(gl::LIGHTING);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidEnum));
    ctx.client_active_texture(gl::TEXTURE0 + 8);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidEnum));
    ctx.enable_vertex_attrib_array(16);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidValue));
    ctx.vertex_attrib_4f(16, 0.0, 0.0, 0.0, 0.0);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidValue));
    assert!(ctx
        .get_vertex_attrib_fv(0, gl::CURRENT_VERTEX_ATTRIB)
        .is_empty());
    assert_eq!(
        ctx.get_error(),
        Some(GlError::InvalidOperation),
        "attribute 0 has no current value"
    );
    ctx.vertex_attrib_2f(3, 1.0, 2.0);
    assert_eq!(
        ctx.get_vertex_attrib_fv(3, gl::CURRENT_VERTEX_ATTRIB),
        vec![1.0, 2.0, 0.0, 1.0]
    );
    ctx.buffer_data(gl::ARRAY_BUFFER, 4, None, gl::STATIC_DRAW);
    assert_eq!(
        ctx.get_error(),
        Some(GlError::InvalidOperation),
        "no buffer bound"
    );
    ctx.bind_buffer(gl::ARRAY_BUFFER, 5);
    ctx.buffer_data(gl::ARRAY_BUFFER, -1, None, gl::STATIC_DRAW);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidValue));
    ctx.buffer_data(gl::ARRAY_BUFFER, 4, None, gl::TEXTURE_2D);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidEnum));
    ctx.buffer_data(gl::ARRAY_BUFFER, 8, Some(&[0; 4]), gl::STATIC_DRAW);
    assert_eq!(
        ctx.get_error(),
        Some(GlError::InvalidValue),
        "data shorter than size"
    );
    ctx.buffer_data(gl::ARRAY_BUFFER, 8, None, gl::DYNAMIC_DRAW);
    assert_eq!(
        ctx.get_buffer_parameter_iv(gl::ARRAY_BUFFER, gl::BUFFER_SIZE),
        Some(8)
    );
    assert_eq!(
        ctx.get_buffer_parameter_iv(gl::ARRAY_BUFFER, gl::BUFFER_USAGE),
        Some(gl::DYNAMIC_DRAW as i32)
    );
    ctx.bind_buffer(gl::TEXTURE_2D, 5);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidEnum));
    assert!(ctx.gen_buffers(-1).is_empty());
    assert_eq!(ctx.get_error(), Some(GlError::InvalidValue));
}

/// A texture coordinate or generic attribute first set in the middle of a primitive: the
/// vertices before it keep the value current when they were emitted, those after take the
/// new one (the primitive starts storing the attribute per vertex at that point).
#[test]
fn attributes_first_set_inside_begin_end_apply_from_the_next_vertex() {
    let mut ctx = Context::new();
    ctx.tex_coord_2f(0.25, 0.5);
    ctx.begin(gl::POINTS);
    ctx.vertex_2f(0.0, 0.0);
    ctx.multi_tex_coord_2f(gl::TEXTURE0 + 3, 7.0, 8.0);
    ctx.vertex_2f(1.0, 0.0);
    ctx.vertex_attrib_4f(5, 1.0, 2.0, 3.0, 4.0);
    ctx.tex_coord_2f(0.75, 1.0);
    ctx.vertex_2f(2.0, 0.0);
    ctx.end();
    let p = ctx.take_immediate_primitive().expect("primitive");
    assert_eq!(p.vertex_count(), 3);
    assert_eq!(p.tex_coord(0, 0), &[0.25, 0.5, 0.0, 1.0]);
    assert_eq!(p.tex_coord(1, 0), &[0.25, 0.5, 0.0, 1.0]);
    assert_eq!(p.tex_coord(2, 0), &[0.75, 1.0, 0.0, 1.0]);
    assert_eq!(p.tex_coord(0, 3), &[0.0, 0.0, 0.0, 1.0]);
    assert_eq!(p.tex_coord(1, 3), &[7.0, 8.0, 0.0, 1.0]);
    assert_eq!(p.generic(1, 5), &[0.0, 0.0, 0.0, 1.0]);
    assert_eq!(p.generic(2, 5), &[1.0, 2.0, 3.0, 4.0]);
    assert_eq!(p.position(2), &[2.0, 0.0, 0.0, 1.0]);
}
