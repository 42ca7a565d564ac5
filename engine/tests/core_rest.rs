//! The rest of the GL 2.1 core: attribute stacks, buffer mapping, occlusion queries,
//! interleaved arrays and multi-draws, the integer/double getters, logic ops and the
//! colour-index state of an RGBA context.
//!
//! Expected values come from the specification, computed here: saved state read back
//! through `glGet` after push, change and pop (state values are exact, tolerance 0), sample
//! counts from the pixel-centre rule for quads of known area (exact), logic-op results from
//! the truth table the opcode encodes, bit by bit (exact: 8-bit colours pass through the
//! pipeline unchanged), interleaved formats against the same data given with separate
//! pointers (identical pixels), and section 6.1.2's integer conversions.

mod common;

use common::no_error;
use tessera_engine::{gl, ClientArray, Context, ContextOptions, GlError, Pixels, Pointer};

const W: u32 = 64;
const LIGHT1: u32 = gl::LIGHT0 + 1;
const LIGHT3: u32 = gl::LIGHT0 + 3;
const LIGHT5: u32 = gl::LIGHT0 + 5;
const CLIP_PLANE1: u32 = gl::CLIP_PLANE0 + 1;
const CLIP_PLANE2: u32 = gl::CLIP_PLANE0 + 2;

/// A 64x64 context with depth and stencil, cleared to opaque black.
fn ctx() -> Context {
    let mut ctx = Context::with_framebuffer(W, W, true);
    ctx.clear_color(0.0, 0.0, 0.0, 1.0);
    ctx.clear(gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT | gl::STENCIL_BUFFER_BIT);
    ctx
}

fn px(ctx: &Context, x: u32, y: u32) -> [u8; 4] {
    let v = ctx.read_pixels_rgba8(x, y, 1, 1);
    [v[0], v[1], v[2], v[3]]
}

/// An axis-aligned quad in NDC at depth `z`, immediate mode.
fn quad(ctx: &mut Context, x0: f32, y0: f32, x1: f32, y1: f32, z: f32) {
    ctx.begin(gl::QUADS);
    ctx.vertex_3f(x0, y0, z);
    ctx.vertex_3f(x1, y0, z);
    ctx.vertex_3f(x1, y1, z);
    ctx.vertex_3f(x0, y1, z);
    ctx.end();
}

fn draw_ok(ctx: &mut Context) {
    assert_eq!(ctx.last_draw_failure(), None);
    no_error(ctx);
}

// ---------------------------------------------------------------------------------------
// Attribute stacks.

/// Every value a group's `glGet`s report, in order.
fn read(ctx: &mut Context, pnames: &[u32]) -> Vec<Vec<f64>> {
    let v = pnames.iter().map(|&p| ctx.get_doublev(p)).collect();
    no_error(ctx);
    v
}

/// One group of table 6.x: its bit, state setters giving every field a first and a
/// different second value, and the `glGet` names of its fields.
struct GroupCase {
    name: &'static str,
    bit: u32,
    first: fn(&mut Context),
    second: fn(&mut Context),
    pnames: &'static [u32],
    /// Extra reads the plain `glGet`s do not reach (lights, materials, texture state).
    extra: fn(&mut Context) -> Vec<Vec<f32>>,
}

fn no_extra(_: &mut Context) -> Vec<Vec<f32>> {
    Vec::new()
}

fn light_state(ctx: &mut Context) -> Vec<Vec<f32>> {
    let mut v = Vec::new();
    for l in [gl::LIGHT0, LIGHT3] {
        for p in [
            gl::AMBIENT,
            gl::DIFFUSE,
            gl::SPECULAR,
            gl::POSITION,
            gl::SPOT_DIRECTION,
            gl::SPOT_EXPONENT,
            gl::SPOT_CUTOFF,
            gl::CONSTANT_ATTENUATION,
            gl::LINEAR_ATTENUATION,
            gl::QUADRATIC_ATTENUATION,
        ] {
            v.push(ctx.get_light_fv(l, p));
        }
    }
    for face in [gl::FRONT, gl::BACK] {
        for p in [
            gl::AMBIENT,
            gl::DIFFUSE,
            gl::SPECULAR,
            gl::EMISSION,
            gl::SHININESS,
        ] {
            v.push(ctx.get_material_fv(face, p));
        }
    }
    v
}

fn coord_replace(ctx: &mut Context) -> Vec<Vec<f32>> {
    (0..2)
        .map(|u| {
            ctx.active_texture(gl::TEXTURE0 + u);
            let v = ctx.get_tex_env_fv(gl::POINT_SPRITE, gl::COORD_REPLACE);
            ctx.active_texture(gl::TEXTURE0);
            v
        })
        .collect()
}

fn clip_planes(ctx: &mut Context) -> Vec<Vec<f32>> {
    (0..2)
        .map(|i| {
            let p = ctx.get_clip_plane(gl::CLIP_PLANE0 + i).expect("plane");
            p.iter().map(|&x| x as f32).collect()
        })
        .collect()
}

fn texture_state(ctx: &mut Context) -> Vec<Vec<f32>> {
    let active = ctx.get_integerv(gl::ACTIVE_TEXTURE)[0] as u32;
    let mut v = vec![vec![active as f32]];
    for unit in 0..2 {
        ctx.active_texture(gl::TEXTURE0 + unit);
        for p in [gl::TEXTURE_ENV_MODE, gl::TEXTURE_ENV_COLOR, gl::COMBINE_RGB] {
            v.push(ctx.get_tex_env_fv(gl::TEXTURE_ENV, p));
        }
        v.push(ctx.get_tex_env_fv(gl::TEXTURE_FILTER_CONTROL, gl::TEXTURE_LOD_BIAS));
        for c in [gl::S, gl::T] {
            for p in [gl::TEXTURE_GEN_MODE, gl::OBJECT_PLANE, gl::EYE_PLANE] {
                v.push(ctx.get_tex_gen_fv(c, p));
            }
        }
        for p in [
            gl::TEXTURE_BINDING_2D,
            gl::TEXTURE_BINDING_3D,
            gl::TEXTURE_2D,
            gl::TEXTURE_GEN_S,
        ] {
            v.push(ctx.get_floatv(p));
        }
        for p in [
            gl::TEXTURE_MIN_FILTER,
            gl::TEXTURE_WRAP_S,
            gl::TEXTURE_BORDER_COLOR,
            gl::TEXTURE_PRIORITY,
            gl::TEXTURE_MAX_LEVEL,
        ] {
            v.push(ctx.get_tex_parameter_fv(gl::TEXTURE_2D, p));
        }
    }
    ctx.active_texture(active);
    v
}

fn groups() -> Vec<GroupCase> {
    vec![
        GroupCase {
            name: "current",
            bit: gl::CURRENT_BIT,
            first: |c| {
                c.color_4f(0.1, 0.2, 0.3, 0.4);
                c.secondary_color_3f(0.5, 0.6, 0.7);
                c.normal_3f(0.0, 1.0, 0.0);
                c.tex_coord_4f(1.0, 2.0, 3.0, 4.0);
                c.fog_coord_f(5.0);
                c.index_f(7.0);
                c.vertex_attrib_4f(3, 1.0, 2.0, 3.0, 4.0);
                c.window_pos_2f(3.0, 4.0);
                c.edge_flag(false);
            },
            second: |c| {
                c.color_4f(0.9, 0.8, 0.7, 0.6);
                c.secondary_color_3f(0.1, 0.1, 0.1);
                c.normal_3f(1.0, 0.0, 0.0);
                c.tex_coord_4f(-1.0, -2.0, -3.0, -4.0);
                c.fog_coord_f(-5.0);
                c.index_f(2.0);
                c.vertex_attrib_4f(3, 5.0, 6.0, 7.0, 8.0);
                c.window_pos_2f(9.0, 10.0);
                c.color_4f(0.5, 0.5, 0.5, 0.5);
                c.raster_pos_4f(0.0, 0.0, 2.0, 1.0);
                c.edge_flag(true);
            },
            pnames: &[
                gl::CURRENT_COLOR,
                gl::CURRENT_SECONDARY_COLOR,
                gl::CURRENT_NORMAL,
                gl::CURRENT_TEXTURE_COORDS,
                gl::CURRENT_FOG_COORD,
                gl::CURRENT_INDEX,
                gl::CURRENT_RASTER_POSITION,
                gl::CURRENT_RASTER_POSITION_VALID,
                gl::CURRENT_RASTER_COLOR,
                gl::EDGE_FLAG,
            ],
            extra: |c| vec![c.get_vertex_attrib_fv(3, gl::CURRENT_VERTEX_ATTRIB)],
        },
        GroupCase {
            name: "point",
            bit: gl::POINT_BIT,
            first: |c| {
                c.point_size(3.0);
                c.enable(gl::POINT_SMOOTH);
                c.enable(gl::POINT_SPRITE);
                c.point_parameter_f(gl::POINT_SIZE_MIN, 2.0);
                c.point_parameter_f(gl::POINT_SIZE_MAX, 40.0);
                c.point_parameter_f(gl::POINT_FADE_THRESHOLD_SIZE, 2.5);
                c.point_parameter_fv(gl::POINT_DISTANCE_ATTENUATION, &[1.0, 0.5, 0.25]);
                c.point_parameter_i(gl::POINT_SPRITE_COORD_ORIGIN, gl::LOWER_LEFT as i32);
                c.active_texture(gl::TEXTURE1);
                c.tex_env_i(gl::POINT_SPRITE, gl::COORD_REPLACE, 1);
                c.active_texture(gl::TEXTURE0);
            },
            second: |c| {
                c.point_size(5.0);
                c.disable(gl::POINT_SMOOTH);
                c.disable(gl::POINT_SPRITE);
                c.point_parameter_f(gl::POINT_SIZE_MIN, 1.0);
                c.point_parameter_f(gl::POINT_SIZE_MAX, 10.0);
                c.point_parameter_f(gl::POINT_FADE_THRESHOLD_SIZE, 1.0);
                c.point_parameter_fv(gl::POINT_DISTANCE_ATTENUATION, &[0.0, 1.0, 0.0]);
                c.point_parameter_i(gl::POINT_SPRITE_COORD_ORIGIN, gl::UPPER_LEFT as i32);
                c.tex_env_i(gl::POINT_SPRITE, gl::COORD_REPLACE, 1);
                c.active_texture(gl::TEXTURE1);
                c.tex_env_i(gl::POINT_SPRITE, gl::COORD_REPLACE, 0);
                c.active_texture(gl::TEXTURE0);
            },
            pnames: &[
                gl::POINT_SIZE,
                gl::POINT_SMOOTH,
                gl::POINT_SPRITE,
                gl::POINT_SIZE_MIN,
                gl::POINT_SIZE_MAX,
                gl::POINT_FADE_THRESHOLD_SIZE,
                gl::POINT_DISTANCE_ATTENUATION,
                gl::POINT_SPRITE_COORD_ORIGIN,
            ],
            extra: coord_replace,
        },
        GroupCase {
            name: "line",
            bit: gl::LINE_BIT,
            first: |c| {
                c.line_width(2.5);
                c.enable(gl::LINE_SMOOTH);
                c.enable(gl::LINE_STIPPLE);
                c.line_stipple(3, 0x0f0f);
            },
            second: |c| {
                c.line_width(4.0);
                c.disable(gl::LINE_SMOOTH);
                c.disable(gl::LINE_STIPPLE);
                c.line_stipple(1, 0xffff);
            },
            pnames: &[
                gl::LINE_WIDTH,
                gl::LINE_SMOOTH,
                gl::LINE_STIPPLE,
                gl::LINE_STIPPLE_REPEAT,
                gl::LINE_STIPPLE_PATTERN,
            ],
            extra: no_extra,
        },
        GroupCase {
            name: "polygon",
            bit: gl::POLYGON_BIT,
            first: |c| {
                c.enable(gl::CULL_FACE);
                c.cull_face(gl::FRONT);
                c.front_face(gl::CW);
                c.polygon_mode(gl::FRONT, gl::LINE);
                c.polygon_mode(gl::BACK, gl::POINT);
                c.enable(gl::POLYGON_SMOOTH);
                c.enable(gl::POLYGON_STIPPLE);
                c.polygon_offset(1.5, 2.5);
                c.enable(gl::POLYGON_OFFSET_POINT);
                c.enable(gl::POLYGON_OFFSET_FILL);
            },
            second: |c| {
                c.disable(gl::CULL_FACE);
                c.cull_face(gl::FRONT_AND_BACK);
                c.front_face(gl::CCW);
                c.polygon_mode(gl::FRONT_AND_BACK, gl::FILL);
                c.disable(gl::POLYGON_SMOOTH);
                c.disable(gl::POLYGON_STIPPLE);
                c.polygon_offset(-1.0, -2.0);
                c.disable(gl::POLYGON_OFFSET_POINT);
                c.enable(gl::POLYGON_OFFSET_LINE);
                c.disable(gl::POLYGON_OFFSET_FILL);
            },
            pnames: &[
                gl::CULL_FACE,
                gl::CULL_FACE_MODE,
                gl::FRONT_FACE,
                gl::POLYGON_MODE,
                gl::POLYGON_SMOOTH,
                gl::POLYGON_STIPPLE,
                gl::POLYGON_OFFSET_FACTOR,
                gl::POLYGON_OFFSET_UNITS,
                gl::POLYGON_OFFSET_POINT,
                gl::POLYGON_OFFSET_LINE,
                gl::POLYGON_OFFSET_FILL,
            ],
            extra: no_extra,
        },
        GroupCase {
            name: "lighting",
            bit: gl::LIGHTING_BIT,
            first: |c| {
                c.enable(gl::LIGHTING);
                c.enable(LIGHT3);
                c.light_fv(LIGHT3, gl::DIFFUSE, &[0.1, 0.2, 0.3, 0.4]);
                c.light_fv(LIGHT3, gl::POSITION, &[1.0, 2.0, 3.0, 0.0]);
                c.light_f(LIGHT3, gl::SPOT_CUTOFF, 30.0);
                c.light_f(gl::LIGHT0, gl::QUADRATIC_ATTENUATION, 0.5);
                c.light_model_fv(gl::LIGHT_MODEL_AMBIENT, &[0.3, 0.3, 0.3, 1.0]);
                c.light_model_i(gl::LIGHT_MODEL_TWO_SIDE, 1);
                c.light_model_i(gl::LIGHT_MODEL_LOCAL_VIEWER, 1);
                c.light_model_i(
                    gl::LIGHT_MODEL_COLOR_CONTROL,
                    gl::SEPARATE_SPECULAR_COLOR as i32,
                );
                c.material_fv(gl::FRONT, gl::EMISSION, &[0.5, 0.0, 0.0, 1.0]);
                c.material_f(gl::BACK, gl::SHININESS, 20.0);
                c.color_material(gl::BACK, gl::SPECULAR);
                c.shade_model(gl::FLAT);
            },
            second: |c| {
                c.disable(gl::LIGHTING);
                c.disable(LIGHT3);
                c.enable(gl::LIGHT0);
                c.light_fv(LIGHT3, gl::DIFFUSE, &[1.0, 1.0, 1.0, 1.0]);
                c.light_fv(LIGHT3, gl::POSITION, &[0.0, 0.0, 1.0, 1.0]);
                c.light_f(LIGHT3, gl::SPOT_CUTOFF, 180.0);
                c.light_f(gl::LIGHT0, gl::QUADRATIC_ATTENUATION, 0.0);
                c.light_model_fv(gl::LIGHT_MODEL_AMBIENT, &[0.0, 0.0, 0.0, 1.0]);
                c.light_model_i(gl::LIGHT_MODEL_TWO_SIDE, 0);
                c.light_model_i(gl::LIGHT_MODEL_LOCAL_VIEWER, 0);
                c.light_model_i(gl::LIGHT_MODEL_COLOR_CONTROL, gl::SINGLE_COLOR as i32);
                c.material_fv(gl::FRONT, gl::EMISSION, &[0.0, 0.0, 0.0, 1.0]);
                c.material_f(gl::BACK, gl::SHININESS, 0.0);
                c.color_material(gl::FRONT, gl::DIFFUSE);
                c.enable(gl::COLOR_MATERIAL);
                c.shade_model(gl::SMOOTH);
            },
            pnames: &[
                gl::LIGHTING,
                gl::LIGHT0,
                LIGHT3,
                gl::LIGHT_MODEL_AMBIENT,
                gl::LIGHT_MODEL_TWO_SIDE,
                gl::LIGHT_MODEL_LOCAL_VIEWER,
                gl::LIGHT_MODEL_COLOR_CONTROL,
                gl::COLOR_MATERIAL,
                gl::COLOR_MATERIAL_FACE,
                gl::COLOR_MATERIAL_PARAMETER,
                gl::SHADE_MODEL,
            ],
            extra: light_state,
        },
        GroupCase {
            name: "fog",
            bit: gl::FOG_BIT,
            first: |c| {
                c.enable(gl::FOG);
                c.fog_i(gl::FOG_MODE, gl::LINEAR as i32);
                c.fog_f(gl::FOG_DENSITY, 0.5);
                c.fog_f(gl::FOG_START, 2.0);
                c.fog_f(gl::FOG_END, 9.0);
                c.fog_f(gl::FOG_INDEX, 3.0);
                c.fog_fv(gl::FOG_COLOR, &[0.2, 0.4, 0.6, 0.8]);
                c.fog_i(gl::FOG_COORD_SRC, gl::FOG_COORD as i32);
                c.enable(gl::COLOR_SUM);
            },
            second: |c| {
                c.disable(gl::FOG);
                c.fog_i(gl::FOG_MODE, gl::EXP2 as i32);
                c.fog_f(gl::FOG_DENSITY, 2.0);
                c.fog_f(gl::FOG_START, -1.0);
                c.fog_f(gl::FOG_END, 1.0);
                c.fog_f(gl::FOG_INDEX, 1.0);
                c.fog_fv(gl::FOG_COLOR, &[1.0, 1.0, 1.0, 1.0]);
                c.fog_i(gl::FOG_COORD_SRC, gl::FRAGMENT_DEPTH as i32);
                c.disable(gl::COLOR_SUM);
            },
            pnames: &[
                gl::FOG,
                gl::FOG_MODE,
                gl::FOG_DENSITY,
                gl::FOG_START,
                gl::FOG_END,
                gl::FOG_INDEX,
                gl::FOG_COLOR,
                gl::FOG_COORD_SRC,
                gl::COLOR_SUM,
            ],
            extra: no_extra,
        },
        GroupCase {
            name: "depth buffer",
            bit: gl::DEPTH_BUFFER_BIT,
            first: |c| {
                c.enable(gl::DEPTH_TEST);
                c.depth_func(gl::GEQUAL);
                c.depth_mask(false);
                c.clear_depth(0.25);
            },
            second: |c| {
                c.disable(gl::DEPTH_TEST);
                c.depth_func(gl::NEVER);
                c.depth_mask(true);
                c.clear_depth(0.75);
            },
            pnames: &[
                gl::DEPTH_TEST,
                gl::DEPTH_FUNC,
                gl::DEPTH_WRITEMASK,
                gl::DEPTH_CLEAR_VALUE,
            ],
            extra: no_extra,
        },
        GroupCase {
            name: "stencil buffer",
            bit: gl::STENCIL_BUFFER_BIT,
            first: |c| {
                c.enable(gl::STENCIL_TEST);
                c.stencil_func_separate(gl::FRONT, gl::LESS, 3, 0x0f);
                c.stencil_func_separate(gl::BACK, gl::GREATER, 5, 0xf0);
                c.stencil_op_separate(gl::FRONT, gl::INCR, gl::DECR, gl::INVERT);
                c.stencil_op_separate(gl::BACK, gl::ZERO, gl::REPLACE, gl::INCR_WRAP);
                c.stencil_mask_separate(gl::FRONT, 0x3c);
                c.stencil_mask_separate(gl::BACK, 0xc3);
                c.clear_stencil(7);
            },
            second: |c| {
                c.disable(gl::STENCIL_TEST);
                c.stencil_func(gl::ALWAYS, 0, 0xff);
                c.stencil_op(gl::KEEP, gl::KEEP, gl::KEEP);
                c.stencil_mask(0xff);
                c.clear_stencil(1);
            },
            pnames: &[
                gl::STENCIL_TEST,
                gl::STENCIL_FUNC,
                gl::STENCIL_REF,
                gl::STENCIL_VALUE_MASK,
                gl::STENCIL_WRITEMASK,
                gl::STENCIL_FAIL,
                gl::STENCIL_PASS_DEPTH_FAIL,
                gl::STENCIL_PASS_DEPTH_PASS,
                gl::STENCIL_BACK_FUNC,
                gl::STENCIL_BACK_REF,
                gl::STENCIL_BACK_VALUE_MASK,
                gl::STENCIL_BACK_WRITEMASK,
                gl::STENCIL_BACK_FAIL,
                gl::STENCIL_BACK_PASS_DEPTH_FAIL,
                gl::STENCIL_BACK_PASS_DEPTH_PASS,
                gl::STENCIL_CLEAR_VALUE,
            ],
            extra: no_extra,
        },
        GroupCase {
            name: "viewport",
            bit: gl::VIEWPORT_BIT,
            first: |c| {
                c.viewport(1, 2, 30, 40);
                c.depth_range(0.25, 0.75);
            },
            second: |c| {
                c.viewport(0, 0, 5, 6);
                c.depth_range(1.0, 0.0);
            },
            pnames: &[gl::VIEWPORT, gl::DEPTH_RANGE],
            extra: no_extra,
        },
        GroupCase {
            name: "transform",
            bit: gl::TRANSFORM_BIT,
            first: |c| {
                c.matrix_mode(gl::PROJECTION);
                c.clip_plane(CLIP_PLANE1, &[1.0, 2.0, 3.0, 4.0]);
                c.enable(CLIP_PLANE1);
                c.enable(gl::NORMALIZE);
                c.enable(gl::RESCALE_NORMAL);
            },
            second: |c| {
                c.matrix_mode(gl::TEXTURE);
                c.clip_plane(CLIP_PLANE1, &[0.0, 0.0, 1.0, 0.0]);
                c.clip_plane(gl::CLIP_PLANE0, &[1.0, 0.0, 0.0, 0.5]);
                c.disable(CLIP_PLANE1);
                c.enable(gl::CLIP_PLANE0);
                c.disable(gl::NORMALIZE);
                c.disable(gl::RESCALE_NORMAL);
            },
            pnames: &[
                gl::MATRIX_MODE,
                gl::CLIP_PLANE0,
                CLIP_PLANE1,
                gl::NORMALIZE,
                gl::RESCALE_NORMAL,
            ],
            extra: clip_planes,
        },
        GroupCase {
            name: "enable",
            bit: gl::ENABLE_BIT,
            first: |c| {
                for cap in [
                    gl::ALPHA_TEST,
                    gl::BLEND,
                    gl::COLOR_LOGIC_OP,
                    gl::CULL_FACE,
                    gl::DEPTH_TEST,
                    gl::FOG,
                    gl::LIGHTING,
                    LIGHT5,
                    CLIP_PLANE2,
                    gl::NORMALIZE,
                    gl::SCISSOR_TEST,
                    gl::STENCIL_TEST,
                    gl::POLYGON_OFFSET_LINE,
                    gl::VERTEX_PROGRAM_POINT_SIZE,
                    gl::TEXTURE_2D,
                    gl::TEXTURE_GEN_S,
                ] {
                    c.enable(cap);
                }
                c.disable(gl::DITHER);
                c.active_texture(gl::TEXTURE1);
                c.enable(gl::TEXTURE_3D);
                c.active_texture(gl::TEXTURE0);
            },
            second: |c| {
                for cap in [
                    gl::ALPHA_TEST,
                    gl::BLEND,
                    gl::COLOR_LOGIC_OP,
                    gl::CULL_FACE,
                    gl::DEPTH_TEST,
                    gl::FOG,
                    gl::LIGHTING,
                    LIGHT5,
                    CLIP_PLANE2,
                    gl::NORMALIZE,
                    gl::SCISSOR_TEST,
                    gl::STENCIL_TEST,
                    gl::POLYGON_OFFSET_LINE,
                    gl::VERTEX_PROGRAM_POINT_SIZE,
                    gl::TEXTURE_2D,
                    gl::TEXTURE_GEN_S,
                ] {
                    c.disable(cap);
                }
                c.enable(gl::DITHER);
                c.enable(LIGHT1);
                c.enable(gl::MULTISAMPLE);
                c.disable(gl::MULTISAMPLE);
                c.active_texture(gl::TEXTURE1);
                c.disable(gl::TEXTURE_3D);
                c.active_texture(gl::TEXTURE0);
            },
            pnames: &[
                gl::ALPHA_TEST,
                gl::BLEND,
                gl::COLOR_LOGIC_OP,
                gl::CULL_FACE,
                gl::DEPTH_TEST,
                gl::DITHER,
                gl::FOG,
                gl::LIGHTING,
                LIGHT1,
                LIGHT5,
                CLIP_PLANE2,
                gl::NORMALIZE,
                gl::SCISSOR_TEST,
                gl::STENCIL_TEST,
                gl::MULTISAMPLE,
                gl::POLYGON_OFFSET_LINE,
                gl::VERTEX_PROGRAM_POINT_SIZE,
                gl::TEXTURE_2D,
                gl::TEXTURE_GEN_S,
            ],
            extra: |c| {
                c.active_texture(gl::TEXTURE1);
                let v = vec![c.get_floatv(gl::TEXTURE_3D)];
                c.active_texture(gl::TEXTURE0);
                v
            },
        },
        GroupCase {
            name: "color buffer",
            bit: gl::COLOR_BUFFER_BIT,
            first: |c| {
                c.enable(gl::ALPHA_TEST);
                c.alpha_func(gl::GREATER, 0.25);
                c.enable(gl::BLEND);
                c.blend_func_separate(gl::SRC_ALPHA, gl::ONE, gl::ZERO, gl::DST_COLOR);
                c.blend_equation_separate(gl::FUNC_SUBTRACT, gl::MAX);
                c.blend_color(0.1, 0.2, 0.3, 0.4);
                c.disable(gl::DITHER);
                c.enable(gl::COLOR_LOGIC_OP);
                c.logic_op(gl::XOR);
                c.index_mask(0x55);
                c.color_mask(true, false, true, false);
                c.clear_color(0.5, 0.25, 0.75, 1.0);
                c.clear_index(4.0);
            },
            second: |c| {
                c.disable(gl::ALPHA_TEST);
                c.alpha_func(gl::ALWAYS, 0.0);
                c.disable(gl::BLEND);
                c.blend_func(gl::ONE, gl::ZERO);
                c.blend_equation(gl::FUNC_ADD);
                c.blend_color(0.0, 0.0, 0.0, 0.0);
                c.enable(gl::DITHER);
                c.disable(gl::COLOR_LOGIC_OP);
                c.logic_op(gl::NAND);
                c.index_mask(0xff);
                c.color_mask(false, true, false, true);
                c.clear_color(0.0, 0.0, 0.0, 0.0);
                c.clear_index(1.0);
            },
            pnames: &[
                gl::ALPHA_TEST,
                gl::ALPHA_TEST_FUNC,
                gl::ALPHA_TEST_REF,
                gl::BLEND,
                gl::BLEND_SRC_RGB,
                gl::BLEND_DST_RGB,
                gl::BLEND_SRC_ALPHA,
                gl::BLEND_DST_ALPHA,
                gl::BLEND_EQUATION_RGB,
                gl::BLEND_EQUATION_ALPHA,
                gl::BLEND_COLOR,
                gl::DITHER,
                gl::COLOR_LOGIC_OP,
                gl::LOGIC_OP_MODE,
                gl::INDEX_WRITEMASK,
                gl::COLOR_WRITEMASK,
                gl::COLOR_CLEAR_VALUE,
                gl::INDEX_CLEAR_VALUE,
            ],
            extra: no_extra,
        },
        GroupCase {
            name: "hint",
            bit: gl::HINT_BIT,
            first: |c| {
                c.hint(gl::PERSPECTIVE_CORRECTION_HINT, gl::NICEST);
                c.hint(gl::POINT_SMOOTH_HINT, gl::FASTEST);
                c.hint(gl::LINE_SMOOTH_HINT, gl::NICEST);
                c.hint(gl::POLYGON_SMOOTH_HINT, gl::FASTEST);
                c.hint(gl::FOG_HINT, gl::NICEST);
                c.hint(gl::GENERATE_MIPMAP_HINT, gl::FASTEST);
                c.hint(gl::TEXTURE_COMPRESSION_HINT, gl::NICEST);
                c.hint(gl::FRAGMENT_SHADER_DERIVATIVE_HINT, gl::FASTEST);
            },
            second: |c| {
                for h in [
                    gl::PERSPECTIVE_CORRECTION_HINT,
                    gl::POINT_SMOOTH_HINT,
                    gl::LINE_SMOOTH_HINT,
                    gl::POLYGON_SMOOTH_HINT,
                    gl::FOG_HINT,
                    gl::GENERATE_MIPMAP_HINT,
                    gl::TEXTURE_COMPRESSION_HINT,
                    gl::FRAGMENT_SHADER_DERIVATIVE_HINT,
                ] {
                    c.hint(h, gl::DONT_CARE);
                }
            },
            pnames: &[
                gl::PERSPECTIVE_CORRECTION_HINT,
                gl::POINT_SMOOTH_HINT,
                gl::LINE_SMOOTH_HINT,
                gl::POLYGON_SMOOTH_HINT,
                gl::FOG_HINT,
                gl::GENERATE_MIPMAP_HINT,
                gl::TEXTURE_COMPRESSION_HINT,
                gl::FRAGMENT_SHADER_DERIVATIVE_HINT,
            ],
            extra: no_extra,
        },
        GroupCase {
            name: "texture",
            bit: gl::TEXTURE_BIT,
            first: |c| {
                let t = c.gen_textures(3);
                c.active_texture(gl::TEXTURE1);
                c.bind_texture(gl::TEXTURE_2D, t[0]);
                c.bind_texture(gl::TEXTURE_3D, t[1]);
                c.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MIN_FILTER, gl::NEAREST as i32);
                c.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_WRAP_S, gl::REPEAT as i32);
                c.tex_parameter_fv(gl::TEXTURE_2D, gl::TEXTURE_BORDER_COLOR, &[0.5; 4]);
                c.tex_parameter_f(gl::TEXTURE_2D, gl::TEXTURE_PRIORITY, 0.25);
                c.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MAX_LEVEL, 3);
                c.enable(gl::TEXTURE_2D);
                c.enable(gl::TEXTURE_GEN_S);
                c.tex_env_i(gl::TEXTURE_ENV, gl::TEXTURE_ENV_MODE, gl::COMBINE as i32);
                c.tex_env_i(gl::TEXTURE_ENV, gl::COMBINE_RGB, gl::ADD as i32);
                c.tex_env_fv(
                    gl::TEXTURE_ENV,
                    gl::TEXTURE_ENV_COLOR,
                    &[0.1, 0.2, 0.3, 0.4],
                );
                c.tex_env_f(gl::TEXTURE_FILTER_CONTROL, gl::TEXTURE_LOD_BIAS, 1.5);
                c.tex_gen_i(gl::S, gl::TEXTURE_GEN_MODE, gl::EYE_LINEAR as i32);
                c.tex_gen_fv(gl::T, gl::OBJECT_PLANE, &[1.0, 2.0, 3.0, 4.0]);
                c.tex_gen_fv(gl::S, gl::EYE_PLANE, &[4.0, 3.0, 2.0, 1.0]);
                c.active_texture(gl::TEXTURE0);
                c.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_WRAP_S, gl::CLAMP as i32);
                c.active_texture(gl::TEXTURE1);
            },
            second: |c| {
                c.active_texture(gl::TEXTURE1);
                c.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MIN_FILTER, gl::LINEAR as i32);
                c.tex_parameter_i(
                    gl::TEXTURE_2D,
                    gl::TEXTURE_WRAP_S,
                    gl::MIRRORED_REPEAT as i32,
                );
                c.tex_parameter_fv(gl::TEXTURE_2D, gl::TEXTURE_BORDER_COLOR, &[0.0; 4]);
                c.tex_parameter_f(gl::TEXTURE_2D, gl::TEXTURE_PRIORITY, 1.0);
                c.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MAX_LEVEL, 1000);
                c.bind_texture(gl::TEXTURE_2D, 0);
                c.bind_texture(gl::TEXTURE_3D, 0);
                c.disable(gl::TEXTURE_2D);
                c.disable(gl::TEXTURE_GEN_S);
                c.tex_env_i(gl::TEXTURE_ENV, gl::TEXTURE_ENV_MODE, gl::MODULATE as i32);
                c.tex_env_i(gl::TEXTURE_ENV, gl::COMBINE_RGB, gl::MODULATE as i32);
                c.tex_env_fv(gl::TEXTURE_ENV, gl::TEXTURE_ENV_COLOR, &[0.0; 4]);
                c.tex_env_f(gl::TEXTURE_FILTER_CONTROL, gl::TEXTURE_LOD_BIAS, 0.0);
                c.tex_gen_i(gl::S, gl::TEXTURE_GEN_MODE, gl::OBJECT_LINEAR as i32);
                c.tex_gen_fv(gl::T, gl::OBJECT_PLANE, &[0.0; 4]);
                c.tex_gen_fv(gl::S, gl::EYE_PLANE, &[0.0; 4]);
                c.active_texture(gl::TEXTURE0);
                c.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_WRAP_S, gl::REPEAT as i32);
            },
            pnames: &[gl::ACTIVE_TEXTURE],
            extra: texture_state,
        },
        GroupCase {
            name: "scissor",
            bit: gl::SCISSOR_BIT,
            first: |c| {
                c.enable(gl::SCISSOR_TEST);
                c.scissor(3, 4, 5, 6);
            },
            second: |c| {
                c.disable(gl::SCISSOR_TEST);
                c.scissor(0, 0, 64, 64);
            },
            pnames: &[gl::SCISSOR_TEST, gl::SCISSOR_BOX],
            extra: no_extra,
        },
        GroupCase {
            name: "polygon stipple",
            bit: gl::POLYGON_STIPPLE_BIT,
            first: |c| {
                let mask: Vec<u8> = (0..128).map(|i| (i * 7) as u8).collect();
                c.polygon_stipple(&mask);
            },
            second: |c| c.polygon_stipple(&[0xff; 128]),
            pnames: &[],
            extra: |c| {
                let mut out = vec![0u8; 128];
                c.get_polygon_stipple(&mut out);
                vec![out.into_iter().map(f32::from).collect()]
            },
        },
        GroupCase {
            name: "pixel mode",
            bit: gl::PIXEL_MODE_BIT,
            first: |c| {
                c.pixel_transfer_f(gl::RED_SCALE, 2.0);
                c.pixel_transfer_f(gl::ALPHA_SCALE, 0.5);
                c.pixel_transfer_f(gl::RED_BIAS, 0.25);
                c.pixel_transfer_f(gl::DEPTH_SCALE, 3.0);
                c.pixel_transfer_f(gl::DEPTH_BIAS, -1.0);
                c.pixel_transfer_f(gl::INDEX_SHIFT, 2.0);
                c.pixel_transfer_f(gl::MAP_COLOR, 1.0);
                c.pixel_transfer_f(gl::MAP_STENCIL, 1.0);
                c.pixel_zoom(2.0, -3.0);
            },
            second: |c| {
                c.pixel_transfer_f(gl::RED_SCALE, 1.0);
                c.pixel_transfer_f(gl::ALPHA_SCALE, 1.0);
                c.pixel_transfer_f(gl::RED_BIAS, 0.0);
                c.pixel_transfer_f(gl::DEPTH_SCALE, 1.0);
                c.pixel_transfer_f(gl::DEPTH_BIAS, 0.0);
                c.pixel_transfer_f(gl::INDEX_SHIFT, 0.0);
                c.pixel_transfer_f(gl::MAP_COLOR, 0.0);
                c.pixel_transfer_f(gl::MAP_STENCIL, 0.0);
                c.pixel_zoom(1.0, 1.0);
            },
            pnames: &[
                gl::RED_SCALE,
                gl::ALPHA_SCALE,
                gl::RED_BIAS,
                gl::DEPTH_SCALE,
                gl::DEPTH_BIAS,
                gl::INDEX_SHIFT,
                gl::MAP_COLOR,
                gl::MAP_STENCIL,
                gl::ZOOM_X,
                gl::ZOOM_Y,
            ],
            extra: no_extra,
        },
        GroupCase {
            name: "accum buffer",
            bit: gl::ACCUM_BUFFER_BIT,
            first: |c| c.clear_accum(0.5, -0.25, 1.0, 0.0),
            second: |c| c.clear_accum(0.0, 0.0, 0.0, 1.0),
            pnames: &[gl::ACCUM_CLEAR_VALUE],
            extra: no_extra,
        },
        GroupCase {
            name: "list",
            bit: gl::LIST_BIT,
            first: |c| c.list_base(7),
            second: |c| c.list_base(100),
            pnames: &[gl::LIST_BASE],
            extra: no_extra,
        },
        GroupCase {
            name: "multisample",
            bit: gl::MULTISAMPLE_BIT,
            first: |c| {
                c.disable(gl::MULTISAMPLE);
                c.enable(gl::SAMPLE_ALPHA_TO_COVERAGE);
            },
            second: |c| {
                c.enable(gl::MULTISAMPLE);
                c.disable(gl::SAMPLE_ALPHA_TO_COVERAGE);
            },
            pnames: &[gl::MULTISAMPLE, gl::SAMPLE_ALPHA_TO_COVERAGE],
            extra: no_extra,
        },
    ]
}

#[test]
fn pop_attrib_restores_every_field_of_each_group_and_only_the_pushed_groups() {
    for g in groups() {
        // Its own bit, and every bit at once.
        for mask in [g.bit, gl::ALL_ATTRIB_BITS] {
            let mut c = Context::new();
            (g.first)(&mut c);
            no_error(&mut c);
            let want = read(&mut c, g.pnames);
            let want_extra = (g.extra)(&mut c);
            no_error(&mut c);
            c.push_attrib(mask);
            no_error(&mut c);
            (g.second)(&mut c);
            no_error(&mut c);
            let changed = read(&mut c, g.pnames);
            let changed_extra = (g.extra)(&mut c);
            for (i, (a, b)) in want.iter().zip(&changed).enumerate() {
                assert_ne!(
                    a, b,
                    "{}: the second values must change {:#x}",
                    g.name, g.pnames[i]
                );
            }
            if !want_extra.is_empty() {
                assert_ne!(want_extra, changed_extra, "{}", g.name);
            }
            c.pop_attrib();
            no_error(&mut c);
            assert_eq!(
                read(&mut c, g.pnames),
                want,
                "{} with mask {mask:#x}",
                g.name
            );
            assert_eq!(
                (g.extra)(&mut c),
                want_extra,
                "{} with mask {mask:#x}",
                g.name
            );
        }
        // Pushing every other group leaves this one as changed.
        let mut c = Context::new();
        (g.first)(&mut c);
        c.push_attrib(gl::ALL_ATTRIB_BITS & !g.bit & !overlapping(g.bit));
        (g.second)(&mut c);
        let changed = read(&mut c, g.pnames);
        c.pop_attrib();
        assert_eq!(read(&mut c, g.pnames), changed, "{}: not pushed", g.name);
    }
}

/// Groups that share state with `bit` (GL lists some values under two groups: the enables
/// under `GL_ENABLE_BIT` and their own group, `GL_COORD_REPLACE`-free texture enables under
/// `GL_TEXTURE_BIT`), so that "not pushed" leaves both out.
fn overlapping(bit: u32) -> u32 {
    match bit {
        gl::ENABLE_BIT => {
            gl::COLOR_BUFFER_BIT
                | gl::POLYGON_BIT
                | gl::DEPTH_BUFFER_BIT
                | gl::FOG_BIT
                | gl::LIGHTING_BIT
                | gl::TRANSFORM_BIT
                | gl::SCISSOR_BIT
                | gl::STENCIL_BUFFER_BIT
                | gl::MULTISAMPLE_BIT
                | gl::TEXTURE_BIT
                | gl::POINT_BIT
                | gl::LINE_BIT
        }
        gl::TEXTURE_BIT => gl::ENABLE_BIT,
        gl::SCISSOR_BIT
        | gl::STENCIL_BUFFER_BIT
        | gl::DEPTH_BUFFER_BIT
        | gl::LINE_BIT
        | gl::POINT_BIT
        | gl::POLYGON_BIT
        | gl::FOG_BIT
        | gl::LIGHTING_BIT
        | gl::TRANSFORM_BIT
        | gl::MULTISAMPLE_BIT
        | gl::COLOR_BUFFER_BIT => gl::ENABLE_BIT,
        _ => 0,
    }
}

#[test]
fn the_pushed_values_are_the_ones_set() {
    // Spot checks of the saved values against the values given (exact: every one is a
    // representable float or an integer).
    let mut c = Context::new();
    c.viewport(1, 2, 30, 40);
    c.depth_range(0.25, 0.75);
    c.logic_op(gl::OR_INVERTED);
    c.index_f(9.5);
    c.push_attrib(gl::VIEWPORT_BIT | gl::COLOR_BUFFER_BIT | gl::CURRENT_BIT);
    c.viewport(0, 0, 1, 1);
    c.depth_range(0.0, 0.0);
    c.logic_op(gl::SET);
    c.index_f(0.0);
    c.pop_attrib();
    assert_eq!(c.get_integerv(gl::VIEWPORT), vec![1, 2, 30, 40]);
    assert_eq!(c.get_doublev(gl::DEPTH_RANGE), vec![0.25, 0.75]);
    assert_eq!(
        c.get_integerv(gl::LOGIC_OP_MODE),
        vec![gl::OR_INVERTED as i32]
    );
    assert_eq!(c.get_floatv(gl::CURRENT_INDEX), vec![9.5]);
    no_error(&mut c);
}

#[test]
fn attribute_stack_calls_are_compiled_into_display_lists() {
    let mut c = ctx();
    let list = c.gen_lists(1);
    c.new_list(list, gl::COMPILE);
    c.push_attrib(gl::LINE_BIT | gl::COLOR_BUFFER_BIT);
    c.line_width(6.0);
    c.logic_op(gl::NOR);
    c.index_mask(3);
    c.clear_index(2.0);
    c.index_f(5.0);
    c.pop_attrib();
    c.logic_op(gl::AND);
    c.end_list();
    no_error(&mut c);
    // Compiled, not executed.
    assert_eq!(c.get_integerv(gl::ATTRIB_STACK_DEPTH), vec![0]);
    assert_eq!(c.get_integerv(gl::LOGIC_OP_MODE), vec![gl::COPY as i32]);
    assert_eq!(c.get_floatv(gl::CURRENT_INDEX), vec![1.0]);
    c.call_list(list);
    no_error(&mut c);
    assert_eq!(c.get_floatv(gl::LINE_WIDTH), vec![1.0], "pushed and popped");
    assert_eq!(c.get_integerv(gl::INDEX_WRITEMASK), vec![-1], "popped");
    assert_eq!(c.get_integerv(gl::LOGIC_OP_MODE), vec![gl::AND as i32]);
    assert_eq!(
        c.get_floatv(gl::CURRENT_INDEX),
        vec![5.0],
        "not in the pushed groups"
    );
    // Queries in a list count the list's draws.
    let q = c.gen_queries(1)[0];
    let draw = c.gen_lists(1);
    c.new_list(draw, gl::COMPILE);
    c.begin_query(gl::SAMPLES_PASSED, q);
    quad(&mut c, -0.5, -0.5, 0.5, 0.5, 0.0);
    c.end_query(gl::SAMPLES_PASSED);
    c.end_list();
    assert!(!c.is_query(q), "not begun while compiling");
    c.call_list(draw);
    assert_eq!(c.get_query_object_uiv(q, gl::QUERY_RESULT), Some(1024));
    no_error(&mut c);
}

#[test]
fn attribute_stack_depths_and_errors() {
    let mut c = Context::new();
    assert_eq!(c.get_integerv(gl::MAX_ATTRIB_STACK_DEPTH), vec![16]);
    assert_eq!(c.get_integerv(gl::MAX_CLIENT_ATTRIB_STACK_DEPTH), vec![16]);
    c.pop_attrib();
    assert_eq!(c.get_error(), Some(GlError::StackUnderflow));
    c.pop_client_attrib();
    assert_eq!(c.get_error(), Some(GlError::StackUnderflow));
    for i in 0..16 {
        c.line_width(1.0 + i as f32);
        c.push_attrib(gl::LINE_BIT);
        c.push_client_attrib(gl::CLIENT_ALL_ATTRIB_BITS);
        no_error(&mut c);
    }
    assert_eq!(c.get_integerv(gl::ATTRIB_STACK_DEPTH), vec![16]);
    assert_eq!(c.get_integerv(gl::CLIENT_ATTRIB_STACK_DEPTH), vec![16]);
    c.line_width(99.0);
    c.push_attrib(gl::LINE_BIT);
    assert_eq!(c.get_error(), Some(GlError::StackOverflow));
    c.push_client_attrib(gl::CLIENT_PIXEL_STORE_BIT);
    assert_eq!(c.get_error(), Some(GlError::StackOverflow));
    assert_eq!(
        c.get_integerv(gl::ATTRIB_STACK_DEPTH),
        vec![16],
        "a failed push pushes nothing"
    );
    for i in (0..16).rev() {
        c.pop_attrib();
        c.pop_client_attrib();
        no_error(&mut c);
        assert_eq!(c.get_floatv(gl::LINE_WIDTH), vec![1.0 + i as f32], "LIFO");
    }
    c.pop_attrib();
    assert_eq!(c.get_error(), Some(GlError::StackUnderflow));
    // Between Begin and End.
    c.begin(gl::POINTS);
    c.push_attrib(gl::ALL_ATTRIB_BITS);
    c.end();
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    assert_eq!(c.get_integerv(gl::ATTRIB_STACK_DEPTH), vec![0]);
}

#[test]
fn pop_client_attrib_restores_pixel_store_and_vertex_arrays() {
    let mut c = Context::new();
    let store = [
        (gl::UNPACK_ALIGNMENT, 2),
        (gl::UNPACK_ROW_LENGTH, 7),
        (gl::UNPACK_SKIP_ROWS, 1),
        (gl::UNPACK_SKIP_PIXELS, 2),
        (gl::UNPACK_SWAP_BYTES, 1),
        (gl::PACK_ALIGNMENT, 8),
        (gl::PACK_ROW_LENGTH, 9),
        (gl::PACK_SKIP_PIXELS, 3),
    ];
    for (p, v) in store {
        c.pixel_store_i(p, v);
    }
    let buf = c.gen_buffers(2);
    c.bind_buffer(gl::ARRAY_BUFFER, buf[0]);
    c.vertex_pointer(3, gl::SHORT, 12, Pointer::Offset(4));
    c.bind_buffer(gl::ARRAY_BUFFER, 0);
    c.color_pointer(4, gl::UNSIGNED_BYTE, 8, Pointer::floats(&[0.0; 4]));
    c.normal_pointer(gl::BYTE, 6, Pointer::floats(&[0.0; 4]));
    c.client_active_texture(gl::TEXTURE1);
    c.tex_coord_pointer(2, gl::DOUBLE, 32, Pointer::floats(&[0.0; 4]));
    c.enable_client_state(gl::TEXTURE_COORD_ARRAY);
    c.enable_client_state(gl::VERTEX_ARRAY);
    c.enable_client_state(gl::INDEX_ARRAY);
    c.index_pointer(gl::SHORT, 4, Pointer::floats(&[0.0; 2]));
    c.vertex_attrib_pointer(2, 2, gl::FLOAT, true, 16, Pointer::floats(&[0.0; 4]));
    c.enable_vertex_attrib_array(2);
    c.bind_buffer(gl::ARRAY_BUFFER, buf[1]);
    c.bind_buffer(gl::ELEMENT_ARRAY_BUFFER, buf[0]);
    no_error(&mut c);
    let pnames = [
        gl::UNPACK_ALIGNMENT,
        gl::UNPACK_ROW_LENGTH,
        gl::UNPACK_SKIP_ROWS,
        gl::UNPACK_SKIP_PIXELS,
        gl::UNPACK_SWAP_BYTES,
        gl::PACK_ALIGNMENT,
        gl::PACK_ROW_LENGTH,
        gl::PACK_SKIP_PIXELS,
        gl::VERTEX_ARRAY,
        gl::VERTEX_ARRAY_SIZE,
        gl::VERTEX_ARRAY_TYPE,
        gl::VERTEX_ARRAY_STRIDE,
        gl::VERTEX_ARRAY_BUFFER_BINDING,
        gl::COLOR_ARRAY_SIZE,
        gl::COLOR_ARRAY_TYPE,
        gl::COLOR_ARRAY_STRIDE,
        gl::NORMAL_ARRAY_TYPE,
        gl::NORMAL_ARRAY_STRIDE,
        gl::CLIENT_ACTIVE_TEXTURE,
        gl::TEXTURE_COORD_ARRAY,
        gl::TEXTURE_COORD_ARRAY_SIZE,
        gl::TEXTURE_COORD_ARRAY_TYPE,
        gl::TEXTURE_COORD_ARRAY_STRIDE,
        gl::INDEX_ARRAY,
        gl::INDEX_ARRAY_TYPE,
        gl::INDEX_ARRAY_STRIDE,
        gl::ARRAY_BUFFER_BINDING,
        gl::ELEMENT_ARRAY_BUFFER_BINDING,
    ];
    let want = read(&mut c, &pnames);
    // The values set, as GL reports them.
    let flat: Vec<f64> = want.iter().flatten().copied().collect();
    assert_eq!(
        flat,
        [
            2.0,
            7.0,
            1.0,
            2.0,
            1.0,
            8.0,
            9.0,
            3.0,
            1.0,
            3.0,
            gl::SHORT as f64,
            12.0,
            buf[0] as f64,
            4.0,
            gl::UNSIGNED_BYTE as f64,
            8.0,
            gl::BYTE as f64,
            6.0,
            gl::TEXTURE1 as f64,
            1.0,
            2.0,
            gl::DOUBLE as f64,
            32.0,
            1.0,
            gl::SHORT as f64,
            4.0,
            buf[1] as f64,
            buf[0] as f64,
        ]
    );
    let attrib = |c: &mut Context| {
        [
            gl::VERTEX_ATTRIB_ARRAY_ENABLED,
            gl::VERTEX_ATTRIB_ARRAY_SIZE,
            gl::VERTEX_ATTRIB_ARRAY_STRIDE,
            gl::VERTEX_ATTRIB_ARRAY_NORMALIZED,
        ]
        .map(|p| c.get_vertex_attrib_iv(2, p))
    };
    let want_attrib = attrib(&mut c);
    c.push_client_attrib(gl::CLIENT_ALL_ATTRIB_BITS);
    for (p, _) in store {
        c.pixel_store_i(
            p,
            if p == gl::UNPACK_ALIGNMENT || p == gl::PACK_ALIGNMENT {
                4
            } else {
                0
            },
        );
    }
    c.bind_buffer(gl::ARRAY_BUFFER, 0);
    c.vertex_pointer(4, gl::FLOAT, 0, Pointer::floats(&[0.0; 4]));
    c.color_pointer(3, gl::FLOAT, 0, Pointer::floats(&[0.0; 4]));
    c.normal_pointer(gl::FLOAT, 0, Pointer::floats(&[0.0; 4]));
    c.tex_coord_pointer(4, gl::FLOAT, 0, Pointer::floats(&[0.0; 4]));
    c.disable_client_state(gl::TEXTURE_COORD_ARRAY);
    c.client_active_texture(gl::TEXTURE0);
    c.disable_client_state(gl::VERTEX_ARRAY);
    c.disable_client_state(gl::INDEX_ARRAY);
    c.index_pointer(gl::FLOAT, 0, Pointer::floats(&[0.0; 2]));
    c.vertex_attrib_pointer(2, 4, gl::FLOAT, false, 0, Pointer::floats(&[0.0; 4]));
    c.disable_vertex_attrib_array(2);
    c.bind_buffer(gl::ELEMENT_ARRAY_BUFFER, 0);
    no_error(&mut c);
    assert_ne!(read(&mut c, &pnames), want);
    c.pop_client_attrib();
    no_error(&mut c);
    assert_eq!(read(&mut c, &pnames), want);
    assert_eq!(attrib(&mut c), want_attrib);
    // Server state is not client state.
    c.push_client_attrib(gl::CLIENT_ALL_ATTRIB_BITS);
    c.line_width(3.0);
    c.pop_client_attrib();
    assert_eq!(c.get_floatv(gl::LINE_WIDTH), vec![3.0]);

    // A buffer deleted while saved comes back as 0, and so does its array.
    c.push_client_attrib(gl::CLIENT_VERTEX_ARRAY_BIT);
    c.delete_buffers(&[buf[0], buf[1]]);
    c.pop_client_attrib();
    assert_eq!(c.get_integerv(gl::ARRAY_BUFFER_BINDING), vec![0]);
    assert_eq!(c.get_integerv(gl::ELEMENT_ARRAY_BUFFER_BINDING), vec![0]);
    assert_eq!(c.get_integerv(gl::VERTEX_ARRAY_BUFFER_BINDING), vec![0]);
    no_error(&mut c);
}

/// A lit quad's centre pixel: light 0 from +z on the default material is
/// 0.2 * 0.2 ambient + 0.8 diffuse = 0.84, i.e. 214 of 255.
fn lit_centre(c: &mut Context) -> [u8; 4] {
    c.clear(gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT);
    c.normal_3f(0.0, 0.0, 1.0);
    quad(c, -0.5, -0.5, 0.5, 0.5, 0.0);
    draw_ok(c);
    px(c, 32, 32)
}

#[test]
fn popped_state_reaches_the_next_draw() {
    let mut c = ctx();
    c.enable(gl::LIGHTING);
    c.enable(gl::LIGHT0);
    assert_eq!(lit_centre(&mut c), [214, 214, 214, 255]);
    c.push_attrib(gl::LIGHTING_BIT);
    c.light_fv(gl::LIGHT0, gl::DIFFUSE, &[0.0, 0.0, 0.0, 1.0]);
    // Ambient only: 0.2 * 0.2 = 0.04 -> 10.
    assert_eq!(lit_centre(&mut c), [10, 10, 10, 255]);
    c.pop_attrib();
    assert_eq!(
        lit_centre(&mut c),
        [214, 214, 214, 255],
        "the light's uniforms repacked"
    );

    // Fog: linear from 0 to 1 on the eye depth; at eye z = 0 the factor is 1 (no fog),
    // changed to start = end = -1 under the push, which fogs the quad fully to red.
    c.disable(gl::LIGHTING);
    c.color_3f(0.0, 0.0, 1.0);
    c.enable(gl::FOG);
    c.fog_i(gl::FOG_MODE, gl::LINEAR as i32);
    c.fog_fv(gl::FOG_COLOR, &[1.0, 0.0, 0.0, 1.0]);
    c.fog_f(gl::FOG_START, 0.0);
    c.fog_f(gl::FOG_END, 1.0);
    c.clear(gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT);
    quad(&mut c, -0.5, -0.5, 0.5, 0.5, 0.0);
    assert_eq!(px(&c, 32, 32), [0, 0, 255, 255]);
    c.push_attrib(gl::FOG_BIT);
    c.fog_f(gl::FOG_START, -2.0);
    c.fog_f(gl::FOG_END, -1.0);
    c.clear(gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT);
    quad(&mut c, -0.5, -0.5, 0.5, 0.5, 0.0);
    assert_eq!(px(&c, 32, 32), [255, 0, 0, 255]);
    c.pop_attrib();
    c.clear(gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT);
    quad(&mut c, -0.5, -0.5, 0.5, 0.5, 0.0);
    assert_eq!(px(&c, 32, 32), [0, 0, 255, 255]);
    draw_ok(&mut c);
}

// ---------------------------------------------------------------------------------------
// Buffer mapping.

fn floats_to_bytes(v: &[f32]) -> Vec<u8> {
    v.iter().flat_map(|f| f.to_ne_bytes()).collect()
}

#[test]
fn mapped_buffers_are_written_through_and_guarded() {
    let mut c = ctx();
    let b = c.gen_buffers(1)[0];
    c.bind_buffer(gl::ARRAY_BUFFER, b);
    // A quad far off screen; the mapping moves it to the middle.
    let off = [5.0f32, 5.0, 6.0, 5.0, 6.0, 6.0, 5.0, 6.0];
    c.buffer_data(
        gl::ARRAY_BUFFER,
        32,
        Some(&floats_to_bytes(&off)),
        gl::DYNAMIC_DRAW,
    );
    assert_eq!(
        c.get_buffer_parameter_iv(gl::ARRAY_BUFFER, gl::BUFFER_ACCESS),
        Some(gl::READ_WRITE as i32),
        "initial access"
    );
    assert_eq!(
        c.get_buffer_parameter_iv(gl::ARRAY_BUFFER, gl::BUFFER_MAPPED),
        Some(0)
    );
    assert_eq!(
        c.get_buffer_pointer_v(gl::ARRAY_BUFFER, gl::BUFFER_MAP_POINTER),
        Some(std::ptr::null_mut())
    );
    c.vertex_pointer(2, gl::FLOAT, 0, Pointer::Offset(0));
    c.enable_client_state(gl::VERTEX_ARRAY);
    no_error(&mut c);

    let p = c
        .map_buffer(gl::ARRAY_BUFFER, gl::WRITE_ONLY)
        .expect("mapped");
    assert!(!p.is_null());
    assert_eq!(
        c.get_buffer_parameter_iv(gl::ARRAY_BUFFER, gl::BUFFER_MAPPED),
        Some(1)
    );
    assert_eq!(
        c.get_buffer_parameter_iv(gl::ARRAY_BUFFER, gl::BUFFER_ACCESS),
        Some(gl::WRITE_ONLY as i32)
    );
    assert_eq!(
        c.get_buffer_pointer_v(gl::ARRAY_BUFFER, gl::BUFFER_MAP_POINTER),
        Some(p)
    );
    let centre = [-0.5f32, -0.5, 0.5, -0.5, 0.5, 0.5, -0.5, 0.5];
    c.mapped_buffer_mut(gl::ARRAY_BUFFER)
        .expect("mapped store")
        .copy_from_slice(&floats_to_bytes(&centre));
    // Section 2.9.1: a mapped buffer may not be sourced, updated, read or mapped again.
    c.draw_arrays(gl::QUADS, 0, 4);
    assert_eq!(
        c.get_error(),
        Some(GlError::InvalidOperation),
        "draw from mapped"
    );
    c.buffer_sub_data(gl::ARRAY_BUFFER, 0, &[0; 4]);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation), "sub data");
    let mut out = [0u8; 4];
    c.get_buffer_sub_data(gl::ARRAY_BUFFER, 0, &mut out);
    assert_eq!(
        c.get_error(),
        Some(GlError::InvalidOperation),
        "get sub data"
    );
    assert_eq!(c.map_buffer(gl::ARRAY_BUFFER, gl::READ_ONLY), None);
    assert_eq!(
        c.get_error(),
        Some(GlError::InvalidOperation),
        "mapped twice"
    );
    assert_eq!(px(&c, 32, 32), [0, 0, 0, 255], "nothing drawn");

    assert!(c.unmap_buffer(gl::ARRAY_BUFFER));
    no_error(&mut c);
    assert!(!c.unmap_buffer(gl::ARRAY_BUFFER));
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation), "not mapped");
    assert_eq!(
        c.get_buffer_parameter_iv(gl::ARRAY_BUFFER, gl::BUFFER_ACCESS),
        Some(gl::WRITE_ONLY as i32),
        "unmapping keeps the access"
    );
    c.draw_arrays(gl::QUADS, 0, 4);
    draw_ok(&mut c);
    assert_eq!(
        px(&c, 32, 32),
        [255, 255, 255, 255],
        "the mapped writes are drawn"
    );
    assert_eq!(px(&c, 8, 8), [0, 0, 0, 255]);

    // Reading through a READ_ONLY mapping sees the data; glBufferData unmaps.
    c.map_buffer(gl::ARRAY_BUFFER, gl::READ_ONLY)
        .expect("mapped");
    let seen = c
        .mapped_buffer_mut(gl::ARRAY_BUFFER)
        .expect("store")
        .to_vec();
    assert_eq!(seen, floats_to_bytes(&centre));
    c.buffer_data(gl::ARRAY_BUFFER, 8, None, gl::STATIC_DRAW);
    assert_eq!(
        c.get_buffer_parameter_iv(gl::ARRAY_BUFFER, gl::BUFFER_MAPPED),
        Some(0)
    );
    assert_eq!(
        c.get_buffer_parameter_iv(gl::ARRAY_BUFFER, gl::BUFFER_ACCESS),
        Some(gl::READ_WRITE as i32)
    );
    assert!(c.mapped_buffer_mut(gl::ARRAY_BUFFER).is_none());
    no_error(&mut c);

    // Argument errors.
    assert_eq!(c.map_buffer(gl::ARRAY_BUFFER, gl::STATIC_DRAW), None);
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));
    assert_eq!(c.map_buffer(gl::TEXTURE_2D, gl::READ_ONLY), None);
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));
    assert_eq!(
        c.get_buffer_pointer_v(gl::ARRAY_BUFFER, gl::BUFFER_SIZE),
        None
    );
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));
    c.bind_buffer(gl::ARRAY_BUFFER, 0);
    assert_eq!(c.map_buffer(gl::ARRAY_BUFFER, gl::READ_ONLY), None);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation), "buffer 0");

    // Element indices from a mapped buffer, and deleting a mapped buffer.
    let e = c.gen_buffers(1)[0];
    c.bind_buffer(gl::ELEMENT_ARRAY_BUFFER, e);
    c.buffer_data(
        gl::ELEMENT_ARRAY_BUFFER,
        4,
        Some(&[0, 1, 2, 3]),
        gl::STATIC_DRAW,
    );
    c.vertex_pointer(2, gl::FLOAT, 0, Pointer::floats(&centre));
    c.map_buffer(gl::ELEMENT_ARRAY_BUFFER, gl::READ_WRITE)
        .expect("mapped");
    c.draw_elements(gl::QUADS, 4, gl::UNSIGNED_BYTE, &Pointer::Offset(0));
    assert_eq!(
        c.get_error(),
        Some(GlError::InvalidOperation),
        "indices from mapped"
    );
    c.delete_buffers(&[e]);
    assert!(!c.is_buffer(e));
    no_error(&mut c);
}

#[test]
fn a_mapping_in_one_context_reaches_the_share_group_at_unmap() {
    let mut a = ctx();
    let mut opts = ContextOptions::new(W, W);
    opts.share = Some(a.share_group());
    let mut b = Context::with_options(opts).expect("context");
    b.clear_color(0.0, 0.0, 0.0, 1.0);
    b.clear(gl::COLOR_BUFFER_BIT);
    let buf = a.gen_buffers(1)[0];
    a.bind_buffer(gl::ARRAY_BUFFER, buf);
    let off = [5.0f32, 5.0, 6.0, 5.0, 6.0, 6.0, 5.0, 6.0];
    a.buffer_data(
        gl::ARRAY_BUFFER,
        32,
        Some(&floats_to_bytes(&off)),
        gl::DYNAMIC_DRAW,
    );
    a.map_buffer(gl::ARRAY_BUFFER, gl::READ_WRITE)
        .expect("mapped");
    // Rebinding the mapped name keeps the mapping (its address stays valid).
    a.bind_buffer(gl::ARRAY_BUFFER, 0);
    a.bind_buffer(gl::ARRAY_BUFFER, buf);
    assert_eq!(
        a.get_buffer_parameter_iv(gl::ARRAY_BUFFER, gl::BUFFER_MAPPED),
        Some(1)
    );
    let centre = [-0.5f32, -0.5, 0.5, -0.5, 0.5, 0.5, -0.5, 0.5];
    a.mapped_buffer_mut(gl::ARRAY_BUFFER)
        .expect("store")
        .copy_from_slice(&floats_to_bytes(&centre));
    // The other context sees the object mapped (GL 2.1: the mapping is object state).
    b.bind_buffer(gl::ARRAY_BUFFER, buf);
    assert_eq!(
        b.get_buffer_parameter_iv(gl::ARRAY_BUFFER, gl::BUFFER_MAPPED),
        Some(1)
    );
    assert!(a.unmap_buffer(gl::ARRAY_BUFFER));
    // After the unmap a rebinding context draws the written data.
    b.bind_buffer(gl::ARRAY_BUFFER, buf);
    assert_eq!(
        b.get_buffer_parameter_iv(gl::ARRAY_BUFFER, gl::BUFFER_MAPPED),
        Some(0)
    );
    b.vertex_pointer(2, gl::FLOAT, 0, Pointer::Offset(0));
    b.enable_client_state(gl::VERTEX_ARRAY);
    b.draw_arrays(gl::QUADS, 0, 4);
    draw_ok(&mut b);
    assert_eq!(px(&b, 32, 32), [255, 255, 255, 255]);
    no_error(&mut a);
}

// ---------------------------------------------------------------------------------------
// Occlusion queries.

/// Samples of `f` between a begin and end of a fresh query.
fn samples(c: &mut Context, f: impl FnOnce(&mut Context)) -> u32 {
    let q = c.gen_queries(1)[0];
    c.begin_query(gl::SAMPLES_PASSED, q);
    f(c);
    c.end_query(gl::SAMPLES_PASSED);
    no_error(c);
    assert_eq!(
        c.get_query_object_iv(q, gl::QUERY_RESULT_AVAILABLE),
        Some(1)
    );
    let n = c.get_query_object_uiv(q, gl::QUERY_RESULT).expect("result");
    assert_eq!(c.get_query_object_iv(q, gl::QUERY_RESULT), Some(n as i32));
    n
}

#[test]
fn occlusion_queries_count_the_fragments_that_pass() {
    let mut c = ctx();
    // NDC [-0.5, 0.5] on a 64-pixel viewport is window [16, 48): pixel centres 16.5 to
    // 47.5, 32 x 32 = 1024 samples (section 3.6.1's pixel-centre rule).
    assert_eq!(
        samples(&mut c, |c| quad(c, -0.5, -0.5, 0.5, 0.5, 0.0)),
        1024
    );
    // [-1, 0] x [-0.25, 0.25]: 32 x 16.
    assert_eq!(
        samples(&mut c, |c| quad(c, -1.0, -0.25, 0.0, 0.25, 0.0)),
        512
    );
    // Two draws add up; the colour mask does not matter.
    c.color_mask(false, false, false, false);
    let two = samples(&mut c, |c| {
        quad(c, -0.5, -0.5, 0.5, 0.5, 0.0);
        quad(c, -1.0, -0.25, 0.0, 0.25, 0.0);
    });
    assert_eq!(two, 1536);
    c.color_mask(true, true, true, true);

    // Depth: a quad at z = 0 then one behind it at z = 0.5 (LESS): only the part of the
    // second outside the first passes. The second covers [-1, 1] x [-0.5, 0.5]: 64 x 32,
    // minus the first's 32 x 32.
    c.enable(gl::DEPTH_TEST);
    c.clear(gl::DEPTH_BUFFER_BIT);
    quad(&mut c, -0.5, -0.5, 0.5, 0.5, 0.0);
    assert_eq!(
        samples(&mut c, |c| quad(c, -1.0, -0.5, 1.0, 0.5, 0.5)),
        2048 - 1024
    );
    // Entirely hidden.
    assert_eq!(
        samples(&mut c, |c| quad(c, -0.25, -0.25, 0.25, 0.25, 0.9)),
        0
    );
    c.disable(gl::DEPTH_TEST);

    // Stencil: only where the stencil is 1 (a 16 x 16 square drawn with REPLACE).
    c.clear(gl::STENCIL_BUFFER_BIT);
    c.enable(gl::STENCIL_TEST);
    c.stencil_func(gl::ALWAYS, 1, 0xff);
    c.stencil_op(gl::KEEP, gl::KEEP, gl::REPLACE);
    quad(&mut c, -0.25, -0.25, 0.25, 0.25, 0.0);
    c.stencil_func(gl::EQUAL, 1, 0xff);
    assert_eq!(samples(&mut c, |c| quad(c, -1.0, -1.0, 1.0, 1.0, 0.0)), 256);
    c.disable(gl::STENCIL_TEST);

    // Scissor and alpha test.
    c.enable(gl::SCISSOR_TEST);
    c.scissor(0, 0, 10, 5);
    assert_eq!(samples(&mut c, |c| quad(c, -1.0, -1.0, 1.0, 1.0, 0.0)), 50);
    c.disable(gl::SCISSOR_TEST);
    c.enable(gl::ALPHA_TEST);
    c.alpha_func(gl::GREATER, 0.5);
    c.color_4f(1.0, 1.0, 1.0, 0.25);
    assert_eq!(samples(&mut c, |c| quad(c, -1.0, -1.0, 1.0, 1.0, 0.0)), 0);
    c.disable(gl::ALPHA_TEST);
    // glDrawPixels fragments count: a 5 x 3 image at the raster position.
    c.window_pos_2f(10.0, 20.0);
    let img = [255u8; 5 * 3 * 4];
    let n = samples(&mut c, |c| {
        c.draw_pixels(5, 3, gl::RGBA, gl::UNSIGNED_BYTE, &img)
    });
    assert_eq!(n, 15);
    // Draws outside a query are not counted; glClear is not a draw.
    let q = c.gen_queries(1)[0];
    quad(&mut c, -1.0, -1.0, 1.0, 1.0, 0.0);
    c.begin_query(gl::SAMPLES_PASSED, q);
    c.clear(gl::COLOR_BUFFER_BIT);
    c.end_query(gl::SAMPLES_PASSED);
    assert_eq!(c.get_query_object_uiv(q, gl::QUERY_RESULT), Some(0));
    no_error(&mut c);
}

#[test]
fn query_objects_and_errors() {
    let mut c = ctx();
    assert_eq!(
        c.get_query_iv(gl::SAMPLES_PASSED, gl::QUERY_COUNTER_BITS),
        Some(64)
    );
    assert_eq!(
        c.get_query_iv(gl::SAMPLES_PASSED, gl::CURRENT_QUERY),
        Some(0)
    );
    let q = c.gen_queries(2);
    assert_eq!(q.len(), 2);
    assert_ne!(q[0], q[1]);
    assert!(
        !c.is_query(q[0]),
        "a name is not an object before glBeginQuery"
    );
    c.get_query_object_iv(q[0], gl::QUERY_RESULT);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    c.begin_query(gl::SAMPLES_PASSED, q[0]);
    no_error(&mut c);
    assert!(c.is_query(q[0]));
    assert_eq!(
        c.get_query_iv(gl::SAMPLES_PASSED, gl::CURRENT_QUERY),
        Some(q[0] as i32)
    );
    c.begin_query(gl::SAMPLES_PASSED, q[1]);
    assert_eq!(
        c.get_error(),
        Some(GlError::InvalidOperation),
        "one active at a time"
    );
    assert_eq!(c.get_query_object_uiv(q[0], gl::QUERY_RESULT), None);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation), "active");
    c.end_query(gl::SAMPLES_PASSED);
    c.end_query(gl::SAMPLES_PASSED);
    assert_eq!(
        c.get_error(),
        Some(GlError::InvalidOperation),
        "none active"
    );
    c.begin_query(gl::SAMPLES_PASSED, 0);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation), "name 0");
    c.begin_query(gl::TEXTURE_2D, q[1]);
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));
    c.end_query(gl::TEXTURE_2D);
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));
    c.get_query_iv(gl::SAMPLES_PASSED, gl::QUERY_RESULT);
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));
    c.get_query_object_iv(q[0], gl::CURRENT_QUERY);
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));
    assert!(c.gen_queries(-1).is_empty());
    assert_eq!(c.get_error(), Some(GlError::InvalidValue));
    // Deleting the active query ends it.
    c.begin_query(gl::SAMPLES_PASSED, q[1]);
    c.delete_queries(&[q[0], q[1], 12345, 0]);
    no_error(&mut c);
    assert!(!c.is_query(q[0]) && !c.is_query(q[1]));
    assert_eq!(
        c.get_query_iv(gl::SAMPLES_PASSED, gl::CURRENT_QUERY),
        Some(0)
    );
    c.begin(gl::POINTS);
    c.gen_queries(1);
    c.end();
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
}

// ---------------------------------------------------------------------------------------
// Logic ops.

/// GL 2.1 table 4.5 as the opcodes encode it: opcode `GL_CLEAR + k`, and result bit
/// `(s, d)` is bit `2 * (1 - s) + (1 - d)` of `k` (`GL_AND` = 1 sets only `(1, 1)`,
/// `GL_NOR` = 8 only `(0, 0)`).
fn logic_reference(k: u32, s: u8, d: u8) -> u8 {
    let mut out = 0u8;
    for bit in 0..8 {
        let sb = (s >> bit) & 1;
        let db = (d >> bit) & 1;
        let r = (k >> (2 * (1 - sb as u32) + (1 - db as u32))) & 1;
        out |= (r as u8) << bit;
    }
    out
}

#[test]
fn logic_ops_apply_the_table_bit_by_bit() {
    let src = [0x5a, 0xc3, 0x0f, 0xa5];
    let dst = [0x3c, 0x99, 0xf0, 0x66];
    let mut c = ctx();
    c.enable(gl::COLOR_LOGIC_OP);
    for k in 0..16 {
        let op = gl::CLEAR + k;
        c.logic_op(op);
        no_error(&mut c);
        // The clear is not affected by the logic op (section 4.2.3).
        c.clear_color(
            dst[0] as f32 / 255.0,
            dst[1] as f32 / 255.0,
            dst[2] as f32 / 255.0,
            dst[3] as f32 / 255.0,
        );
        c.clear(gl::COLOR_BUFFER_BIT);
        assert_eq!(px(&c, 0, 0), dst);
        c.color_4ub(src[0], src[1], src[2], src[3]);
        quad(&mut c, -0.5, -0.5, 0.5, 0.5, 0.0);
        draw_ok(&mut c);
        let want: Vec<u8> = (0..4).map(|i| logic_reference(k, src[i], dst[i])).collect();
        assert_eq!(px(&c, 32, 32).to_vec(), want, "op {op:#x}");
        assert_eq!(px(&c, 2, 2), dst, "outside the quad");
    }
    // The op replaces blending; the colour mask still applies.
    c.logic_op(gl::XOR);
    c.enable(gl::BLEND);
    c.blend_func(gl::ZERO, gl::ZERO);
    // (The clear honours the colour mask: clear first.)
    c.clear(gl::COLOR_BUFFER_BIT);
    c.color_mask(true, false, true, true);
    quad(&mut c, -0.5, -0.5, 0.5, 0.5, 0.0);
    assert_eq!(
        px(&c, 32, 32),
        [src[0] ^ dst[0], dst[1], src[2] ^ dst[2], src[3] ^ dst[3]]
    );
    // Disabled: blending again (ZERO, ZERO gives 0 where written).
    c.disable(gl::COLOR_LOGIC_OP);
    c.color_mask(true, true, true, true);
    quad(&mut c, -0.5, -0.5, 0.5, 0.5, 0.0);
    assert_eq!(px(&c, 32, 32), [0, 0, 0, 0]);
    assert!(!c.is_enabled(gl::COLOR_LOGIC_OP));
    c.logic_op(gl::FRONT);
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));
    assert_eq!(c.get_integerv(gl::LOGIC_OP_MODE), vec![gl::XOR as i32]);
}

// ---------------------------------------------------------------------------------------
// Interleaved arrays and multi-draws.

/// A format of table 2.5 by name, parsed here from the name: the T, C, N, V parts in that
/// order, `nF` being n floats and `C4UB` four bytes.
struct Parsed {
    /// (component count, is unsigned byte) of T, C, N, V; count 0 when absent.
    parts: [(usize, bool); 4],
}

fn parse_format(name: &str) -> Parsed {
    let mut parts = [(0, false); 4];
    for p in name.split('_') {
        let slot = match &p[..1] {
            "T" => 0,
            "C" => 1,
            "N" => 2,
            "V" => 3,
            _ => panic!("{p}"),
        };
        let n: usize = p[1..2].parse().expect("count");
        parts[slot] = (n, p.ends_with("UB"));
    }
    Parsed { parts }
}

const FORMATS: [(&str, u32); 14] = [
    ("V2F", gl::V2F),
    ("V3F", gl::V3F),
    ("C4UB_V2F", gl::C4UB_V2F),
    ("C4UB_V3F", gl::C4UB_V3F),
    ("C3F_V3F", gl::C3F_V3F),
    ("N3F_V3F", gl::N3F_V3F),
    ("C4F_N3F_V3F", gl::C4F_N3F_V3F),
    ("T2F_V3F", gl::T2F_V3F),
    ("T4F_V4F", gl::T4F_V4F),
    ("T2F_C4UB_V3F", gl::T2F_C4UB_V3F),
    ("T2F_C3F_V3F", gl::T2F_C3F_V3F),
    ("T2F_N3F_V3F", gl::T2F_N3F_V3F),
    ("T2F_C4F_N3F_V3F", gl::T2F_C4F_N3F_V3F),
    ("T4F_C4F_N3F_V4F", gl::T4F_C4F_N3F_V4F),
];

/// Per-vertex values of a quad over NDC [-0.6, 0.6]: texture coordinates, colours,
/// normals, positions (as many components as a format takes).
fn vertex_values(v: usize) -> [[f32; 4]; 4] {
    let corner = [(-0.6, -0.6), (0.6, -0.6), (0.6, 0.6), (-0.6, 0.6)][v];
    let t = [corner.0 + 0.6, corner.1 + 0.6, 0.5, 1.0];
    let colors = [
        [1.0, 0.0, 0.0, 1.0],
        [0.0, 1.0, 0.0, 0.8],
        [0.0, 0.0, 1.0, 0.6],
        [1.0, 1.0, 0.0, 0.4],
    ];
    let s = 0.6f32.sqrt();
    let normals = [
        [0.0, 0.0, 1.0, 0.0],
        [s, 0.0, 0.8f32.sqrt() * s.recip() * s, 0.0],
    ];
    [t, colors[v], normals[v % 2], [corner.0, corner.1, 0.0, 1.0]]
}

/// The interleaved bytes of `format` with `stride` (0: packed), laid out from the name.
fn interleaved_bytes(p: &Parsed, stride: usize) -> (Vec<u8>, usize) {
    let part_bytes = |(n, ub): (usize, bool)| if ub { 4 } else { 4 * n };
    let packed: usize = p.parts.iter().map(|&x| part_bytes(x)).sum();
    let stride = if stride == 0 { packed } else { stride };
    let mut out = vec![0u8; stride * 4];
    for v in 0..4 {
        let vals = vertex_values(v);
        let mut at = v * stride;
        for (slot, &(n, ub)) in p.parts.iter().enumerate() {
            for (i, &x) in vals[slot][..n].iter().enumerate() {
                if ub {
                    out[at + i] = (x * 255.0).round() as u8;
                } else {
                    out[at + 4 * i..at + 4 * i + 4].copy_from_slice(&x.to_ne_bytes());
                }
            }
            at += part_bytes((n, ub));
        }
    }
    (out, stride)
}

/// The same data as separate tightly packed arrays.
fn set_separate_arrays(c: &mut Context, p: &Parsed) {
    let pick = |slot: usize, n: usize| -> Vec<f32> {
        (0..4)
            .flat_map(|v| vertex_values(v)[slot][..n].to_vec())
            .collect()
    };
    for (slot, cap) in [
        gl::TEXTURE_COORD_ARRAY,
        gl::COLOR_ARRAY,
        gl::NORMAL_ARRAY,
        gl::VERTEX_ARRAY,
    ]
    .into_iter()
    .enumerate()
    {
        let (n, ub) = p.parts[slot];
        if n == 0 {
            c.disable_client_state(cap);
            continue;
        }
        c.enable_client_state(cap);
        let data = pick(slot, n);
        match slot {
            0 => c.tex_coord_pointer(n as i32, gl::FLOAT, 0, Pointer::floats(&data)),
            1 if ub => {
                let bytes: Vec<u8> = data.iter().map(|&x| (x * 255.0).round() as u8).collect();
                c.color_pointer(
                    4,
                    gl::UNSIGNED_BYTE,
                    0,
                    ClientArray::from_bytes(bytes).into(),
                )
            }
            1 => c.color_pointer(n as i32, gl::FLOAT, 0, Pointer::floats(&data)),
            2 => c.normal_pointer(gl::FLOAT, 0, Pointer::floats(&data)),
            _ => c.vertex_pointer(n as i32, gl::FLOAT, 0, Pointer::floats(&data)),
        }
    }
}

/// A context that shows every attribute: a 2x2 nearest texture modulating lit,
/// colour-material vertices.
fn attribute_scene() -> Context {
    let mut c = ctx();
    let t = c.gen_textures(1)[0];
    c.bind_texture(gl::TEXTURE_2D, t);
    let texels: [u8; 16] = [
        255, 255, 255, 255, 128, 255, 64, 255, 255, 128, 255, 255, 64, 64, 255, 255,
    ];
    c.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::RGBA as i32,
        2,
        2,
        0,
        gl::RGBA,
        gl::UNSIGNED_BYTE,
        Pixels::U8(&texels),
    );
    c.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MIN_FILTER, gl::NEAREST as i32);
    c.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MAG_FILTER, gl::NEAREST as i32);
    c.enable(gl::TEXTURE_2D);
    c.enable(gl::LIGHTING);
    c.enable(gl::LIGHT0);
    c.enable(gl::COLOR_MATERIAL);
    no_error(&mut c);
    c
}

#[test]
fn interleaved_arrays_match_the_same_data_in_separate_arrays() {
    for (name, format) in FORMATS {
        let p = parse_format(name);
        for extra in [0, 12] {
            let (bytes, stride) = interleaved_bytes(&p, 0);
            let (bytes, stride) = if extra == 0 {
                (bytes, stride)
            } else {
                interleaved_bytes(&p, stride + extra)
            };
            let mut a = attribute_scene();
            // Arrays the format lacks are disabled by the call; the index array too.
            a.enable_client_state(gl::INDEX_ARRAY);
            a.enable_client_state(gl::EDGE_FLAG_ARRAY);
            a.enable_client_state(gl::NORMAL_ARRAY);
            a.enable_client_state(gl::COLOR_ARRAY);
            a.enable_client_state(gl::TEXTURE_COORD_ARRAY);
            let given = if extra == 0 { 0 } else { stride as i32 };
            a.interleaved_arrays(format, given, ClientArray::from_bytes(bytes.clone()).into());
            no_error(&mut a);
            assert!(!a.is_enabled(gl::INDEX_ARRAY), "{name}");
            assert!(!a.is_enabled(gl::EDGE_FLAG_ARRAY), "{name}");
            for (slot, (cap, size, ty, st)) in [
                (
                    gl::TEXTURE_COORD_ARRAY,
                    gl::TEXTURE_COORD_ARRAY_SIZE,
                    gl::TEXTURE_COORD_ARRAY_TYPE,
                    gl::TEXTURE_COORD_ARRAY_STRIDE,
                ),
                (
                    gl::COLOR_ARRAY,
                    gl::COLOR_ARRAY_SIZE,
                    gl::COLOR_ARRAY_TYPE,
                    gl::COLOR_ARRAY_STRIDE,
                ),
                (
                    gl::NORMAL_ARRAY,
                    0,
                    gl::NORMAL_ARRAY_TYPE,
                    gl::NORMAL_ARRAY_STRIDE,
                ),
                (
                    gl::VERTEX_ARRAY,
                    gl::VERTEX_ARRAY_SIZE,
                    gl::VERTEX_ARRAY_TYPE,
                    gl::VERTEX_ARRAY_STRIDE,
                ),
            ]
            .into_iter()
            .enumerate()
            {
                let (n, ub) = p.parts[slot];
                assert_eq!(a.is_enabled(cap), n > 0, "{name} {cap:#x}");
                if n > 0 {
                    if size != 0 {
                        assert_eq!(a.get_integerv(size), vec![n as i32], "{name}");
                    }
                    let want_ty = if ub { gl::UNSIGNED_BYTE } else { gl::FLOAT };
                    assert_eq!(a.get_integerv(ty), vec![want_ty as i32], "{name}");
                    assert_eq!(a.get_integerv(st), vec![stride as i32], "{name}");
                }
            }
            a.draw_arrays(gl::QUADS, 0, 4);
            draw_ok(&mut a);

            let mut b = attribute_scene();
            set_separate_arrays(&mut b, &p);
            b.draw_arrays(gl::QUADS, 0, 4);
            draw_ok(&mut b);
            let (pa, pb) = (
                a.read_pixels_rgba8(0, 0, W, W),
                b.read_pixels_rgba8(0, 0, W, W),
            );
            assert!(
                pa == pb,
                "{name} stride {stride}: interleaved and separate differ"
            );
            assert_ne!(px(&a, 32, 32), [0, 0, 0, 255], "{name}: drawn");
        }
    }
}

#[test]
fn interleaved_arrays_errors_change_nothing() {
    let mut c = Context::new();
    c.enable_client_state(gl::COLOR_ARRAY);
    c.interleaved_arrays(gl::RGBA, 0, Pointer::floats(&[0.0; 8]));
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));
    c.interleaved_arrays(gl::V3F, -4, Pointer::floats(&[0.0; 8]));
    assert_eq!(c.get_error(), Some(GlError::InvalidValue));
    c.interleaved_arrays(gl::V3F, 0, Pointer::Offset(0));
    assert_eq!(
        c.get_error(),
        Some(GlError::InvalidOperation),
        "offset without a buffer"
    );
    assert!(c.is_enabled(gl::COLOR_ARRAY) && !c.is_enabled(gl::VERTEX_ARRAY));
    // From a buffer: the offsets add up.
    let b = c.gen_buffers(1)[0];
    c.bind_buffer(gl::ARRAY_BUFFER, b);
    c.interleaved_arrays(gl::C4F_N3F_V3F, 0, Pointer::Offset(16));
    no_error(&mut c);
    assert_eq!(c.get_integerv(gl::VERTEX_ARRAY_STRIDE), vec![40]);
    assert_eq!(
        c.get_integerv(gl::VERTEX_ARRAY_BUFFER_BINDING),
        vec![b as i32]
    );
}

#[test]
fn multi_draws_are_sequences_of_draws() {
    let verts: Vec<f32> = [
        (-1.0, -1.0),
        (0.0, -1.0),
        (0.0, 0.0),
        (-1.0, 0.0),
        (0.25, 0.25),
        (0.75, 0.25),
        (0.75, 0.75),
        (0.25, 0.75),
    ]
    .iter()
    .flat_map(|&(x, y)| [x, y])
    .collect();
    let setup = |c: &mut Context| {
        c.vertex_pointer(2, gl::FLOAT, 0, Pointer::floats(&verts));
        c.enable_client_state(gl::VERTEX_ARRAY);
    };
    let mut one = ctx();
    setup(&mut one);
    // 32 x 32 + 16 x 16 samples.
    let n = samples(&mut one, |c| {
        c.multi_draw_arrays(gl::QUADS, &[0, 4], &[4, 4])
    });
    assert_eq!(n, 1024 + 256);
    let mut two = ctx();
    setup(&mut two);
    two.draw_arrays(gl::QUADS, 0, 4);
    two.draw_arrays(gl::QUADS, 4, 4);
    assert!(one.read_pixels_rgba8(0, 0, W, W) == two.read_pixels_rgba8(0, 0, W, W));

    let mut el = ctx();
    setup(&mut el);
    let ix = [
        Pointer::Client(ClientArray::from_slice(&[0u16, 1, 2, 3])),
        Pointer::Client(ClientArray::from_slice(&[4u16, 5, 6, 7])),
    ];
    let n = samples(&mut el, |c| {
        c.multi_draw_elements(gl::QUADS, &[4, 4], gl::UNSIGNED_SHORT, &ix)
    });
    assert_eq!(n, 1024 + 256);
    assert!(el.read_pixels_rgba8(0, 0, W, W) == two.read_pixels_rgba8(0, 0, W, W));

    let mut e = ctx();
    setup(&mut e);
    let n = samples(&mut e, |c| {
        c.multi_draw_arrays(gl::QUADS, &[0, 4], &[4]);
        assert_eq!(c.get_error(), Some(GlError::InvalidValue));
        c.multi_draw_arrays(gl::QUADS, &[0, 4], &[4, -1]);
        assert_eq!(c.get_error(), Some(GlError::InvalidValue));
        c.multi_draw_elements(gl::QUADS, &[4, -4], gl::UNSIGNED_SHORT, &ix);
        assert_eq!(c.get_error(), Some(GlError::InvalidValue));
    });
    assert_eq!(n, 0, "nothing is drawn on an error");
}

// ---------------------------------------------------------------------------------------
// Getters.

/// Section 6.1.2: colour `c` to an integer is `((2^32 - 1) c - 1) / 2`.
fn color_int(c: f64) -> i64 {
    ((4294967295.0 * c - 1.0) / 2.0).round() as i64
}

fn assert_color_ints(what: &str, got: &[i32], want: &[f64]) {
    assert_eq!(got.len(), want.len(), "{what}");
    for (&g, &w) in got.iter().zip(want) {
        // The specification does not say how the non-integer result rounds: one step.
        assert!(
            (g as i64 - color_int(w)).abs() <= 1,
            "{what}: {got:?} vs {want:?}"
        );
    }
}

#[test]
fn integer_and_double_getters_convert_as_section_6_1_2_says() {
    let mut c = Context::new();
    c.light_fv(LIGHT1, gl::DIFFUSE, &[0.5, 1.0, 0.0, 0.25]);
    c.light_fv(LIGHT1, gl::POSITION, &[1.4, -2.6, 3.5, 1.0]);
    c.light_f(LIGHT1, gl::SPOT_CUTOFF, 44.6);
    assert_color_ints(
        "diffuse",
        &c.get_light_iv(LIGHT1, gl::DIFFUSE),
        &[0.5, 1.0, 0.0, 0.25],
    );
    // Other values round to the nearest integer (identity modelview: eye = object).
    assert_eq!(c.get_light_iv(LIGHT1, gl::POSITION), vec![1, -3, 4, 1]);
    assert_eq!(c.get_light_iv(LIGHT1, gl::SPOT_CUTOFF), vec![45]);
    assert!(c.get_light_iv(gl::TEXTURE0, gl::DIFFUSE).is_empty());
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));

    c.material_fv(gl::FRONT, gl::EMISSION, &[0.25, 0.5, 0.75, 1.0]);
    c.material_f(gl::FRONT, gl::SHININESS, 12.6);
    assert_color_ints(
        "emission",
        &c.get_material_iv(gl::FRONT, gl::EMISSION),
        &[0.25, 0.5, 0.75, 1.0],
    );
    assert_eq!(c.get_material_iv(gl::FRONT, gl::SHININESS), vec![13]);
    assert!(c
        .get_material_iv(gl::FRONT_AND_BACK, gl::SHININESS)
        .is_empty());
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));

    c.tex_env_i(gl::TEXTURE_ENV, gl::TEXTURE_ENV_MODE, gl::DECAL as i32);
    c.tex_env_fv(
        gl::TEXTURE_ENV,
        gl::TEXTURE_ENV_COLOR,
        &[1.0, 0.5, 0.0, 0.75],
    );
    assert_eq!(
        c.get_tex_env_iv(gl::TEXTURE_ENV, gl::TEXTURE_ENV_MODE),
        vec![gl::DECAL as i32]
    );
    assert_color_ints(
        "env colour",
        &c.get_tex_env_iv(gl::TEXTURE_ENV, gl::TEXTURE_ENV_COLOR),
        &[1.0, 0.5, 0.0, 0.75],
    );
    c.tex_env_f(gl::TEXTURE_ENV, gl::RGB_SCALE, 2.0);
    assert_eq!(c.get_tex_env_iv(gl::TEXTURE_ENV, gl::RGB_SCALE), vec![2]);

    c.tex_gen_i(gl::R, gl::TEXTURE_GEN_MODE, gl::REFLECTION_MAP as i32);
    c.tex_gen_fv(gl::R, gl::OBJECT_PLANE, &[0.5, -1.5, 2.25, 0.125]);
    assert_eq!(
        c.get_tex_gen_iv(gl::R, gl::TEXTURE_GEN_MODE),
        vec![gl::REFLECTION_MAP as i32]
    );
    // Halves round away from zero: 0.5 -> 1, -1.5 -> -2; 2.25 -> 2; 0.125 -> 0.
    assert_eq!(c.get_tex_gen_iv(gl::R, gl::OBJECT_PLANE), vec![1, -2, 2, 0]);
    assert_eq!(
        c.get_tex_gen_dv(gl::R, gl::OBJECT_PLANE),
        vec![0.5, -1.5, 2.25, 0.125]
    );
    assert!(c
        .get_tex_gen_dv(gl::TEXTURE_2D, gl::OBJECT_PLANE)
        .is_empty());
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));

    c.vertex_attrib_4f(5, 0.1, 0.2, 0.3, 0.4);
    assert_eq!(
        c.get_vertex_attrib_dv(5, gl::CURRENT_VERTEX_ATTRIB),
        [0.1f32, 0.2, 0.3, 0.4].map(f64::from).to_vec()
    );
    assert!(c
        .get_vertex_attrib_dv(99, gl::CURRENT_VERTEX_ATTRIB)
        .is_empty());
    assert_eq!(c.get_error(), Some(GlError::InvalidValue));

    let t = c.gen_textures(1)[0];
    c.bind_texture(gl::TEXTURE_2D, t);
    c.tex_image_2d(
        gl::TEXTURE_2D,
        1,
        gl::RGBA as i32,
        4,
        2,
        0,
        gl::RGBA,
        gl::UNSIGNED_BYTE,
        Pixels::None,
    );
    assert_eq!(
        c.get_tex_level_parameter_fv(gl::TEXTURE_2D, 1, gl::TEXTURE_WIDTH),
        Some(4.0)
    );
    assert_eq!(
        c.get_tex_level_parameter_fv(gl::TEXTURE_2D, 1, gl::TEXTURE_RED_SIZE),
        Some(8.0)
    );
    no_error(&mut c);

    // glGetInteger64v: as glGetIntegerv for integers, the full 64-bit range for colours.
    for p in [
        gl::MAX_TEXTURE_SIZE,
        gl::VIEWPORT,
        gl::MAX_ATTRIB_STACK_DEPTH,
    ] {
        let want: Vec<i64> = c.get_integerv(p).into_iter().map(i64::from).collect();
        assert_eq!(c.get_integer64v(p), want);
    }
    c.clear_color(1.0, 0.0, 0.5, 1.0);
    let cc = c.get_integer64v(gl::COLOR_CLEAR_VALUE);
    assert_eq!(cc[0], i64::MAX);
    assert_eq!(cc[1], 0);
    // 0.5 maps to (2^64 - 1) / 2 / 2 up to f64's 2^10 granularity there.
    assert!((cc[2] - (i64::MAX / 2)).abs() <= 1 << 10, "{}", cc[2]);
    assert!(c.get_integer64v(0x1234).is_empty());
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));
}

// ---------------------------------------------------------------------------------------
// Colour-index state of an RGBA context, texture residency.

#[test]
fn color_index_state_is_kept_and_does_not_render() {
    let mut c = ctx();
    assert_eq!(c.get_floatv(gl::CURRENT_INDEX), vec![1.0], "initial index");
    assert_eq!(c.get_integerv(gl::INDEX_WRITEMASK), vec![-1], "all ones");
    assert_eq!(c.get_floatv(gl::INDEX_CLEAR_VALUE), vec![0.0]);
    assert_eq!(c.get_integerv(gl::INDEX_ARRAY_TYPE), vec![gl::FLOAT as i32]);
    quad(&mut c, -0.5, -0.5, 0.5, 0.5, 0.0);
    let before = c.read_pixels_rgba8(0, 0, W, W);

    c.index_i(3);
    assert_eq!(c.get_floatv(gl::CURRENT_INDEX), vec![3.0]);
    c.index_ub(200);
    assert_eq!(c.get_integerv(gl::CURRENT_INDEX), vec![200]);
    c.index_d(2.5);
    c.index_s(-4);
    assert_eq!(c.get_floatv(gl::CURRENT_INDEX), vec![-4.0]);
    c.index_mask(0x0f);
    assert_eq!(c.get_integerv(gl::INDEX_WRITEMASK), vec![0x0f]);
    c.clear_index(6.0);
    assert_eq!(c.get_floatv(gl::INDEX_CLEAR_VALUE), vec![6.0]);
    c.enable(gl::INDEX_LOGIC_OP);
    assert!(c.is_enabled(gl::INDEX_LOGIC_OP));
    c.index_pointer(gl::UNSIGNED_BYTE, 3, Pointer::floats(&[0.0; 4]));
    c.enable_client_state(gl::INDEX_ARRAY);
    assert!(c.is_enabled(gl::INDEX_ARRAY));
    assert_eq!(
        c.get_integerv(gl::INDEX_ARRAY_TYPE),
        vec![gl::UNSIGNED_BYTE as i32]
    );
    assert_eq!(c.get_integerv(gl::INDEX_ARRAY_STRIDE), vec![3]);
    no_error(&mut c);
    c.index_pointer(gl::BYTE, 0, Pointer::floats(&[0.0; 4]));
    assert_eq!(
        c.get_error(),
        Some(GlError::InvalidEnum),
        "GL_BYTE is not an index type"
    );
    c.index_pointer(gl::SHORT, -1, Pointer::floats(&[0.0; 4]));
    assert_eq!(c.get_error(), Some(GlError::InvalidValue));

    // Section 4.2.2 / 2.7: no effect in RGBA mode.
    c.clear(gl::COLOR_BUFFER_BIT);
    c.begin(gl::QUADS);
    c.index_f(9.0);
    for (x, y) in [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)] {
        c.vertex_2f(x, y);
    }
    c.end();
    draw_ok(&mut c);
    assert!(c.read_pixels_rgba8(0, 0, W, W) == before);
}

#[test]
fn texture_priorities_and_residency() {
    let mut c = Context::new();
    let t = c.gen_textures(2);
    c.bind_texture(gl::TEXTURE_2D, t[0]);
    c.bind_texture(gl::TEXTURE_1D, t[1]);
    c.prioritize_textures(&[t[0], t[1], 0, 999], &[0.25, 7.0, 0.5, 0.5]);
    no_error(&mut c);
    assert_eq!(
        c.get_tex_parameter_fv(gl::TEXTURE_2D, gl::TEXTURE_PRIORITY),
        vec![0.25]
    );
    assert_eq!(
        c.get_tex_parameter_fv(gl::TEXTURE_1D, gl::TEXTURE_PRIORITY),
        vec![1.0],
        "clamped to [0, 1]"
    );
    c.prioritize_textures(&[t[0]], &[]);
    assert_eq!(c.get_error(), Some(GlError::InvalidValue));
    let mut res = [false; 2];
    assert!(c.are_textures_resident(&t, &mut res));
    assert_eq!(
        c.get_tex_parameter_iv(gl::TEXTURE_2D, gl::TEXTURE_RESIDENT),
        vec![1]
    );
    assert!(!c.are_textures_resident(&[t[0], 0], &mut res));
    assert_eq!(c.get_error(), Some(GlError::InvalidValue));
    // The priority is texture-object state, saved by GL_TEXTURE_BIT.
    c.push_attrib(gl::TEXTURE_BIT);
    c.prioritize_textures(&[t[0]], &[0.75]);
    c.pop_attrib();
    assert_eq!(
        c.get_tex_parameter_fv(gl::TEXTURE_2D, gl::TEXTURE_PRIORITY),
        vec![0.25]
    );
    no_error(&mut c);
}

/// `glSampleCoverage` and the multisample enables are state (no framebuffer here is
/// multisampled, so GL applies none of them): their values as set and clamped, and
/// `GL_MULTISAMPLE_BIT` saves and restores them.
#[test]
fn sample_coverage_state_is_kept_and_pushed_with_the_multisample_bit() {
    let mut c = Context::with_framebuffer(4, 4, true);
    assert_eq!(c.get_floatv(gl::SAMPLE_COVERAGE_VALUE), vec![1.0]);
    assert_eq!(c.get_booleanv(gl::SAMPLE_COVERAGE_INVERT), vec![false]);
    c.sample_coverage(1.5, true);
    assert_eq!(c.get_floatv(gl::SAMPLE_COVERAGE_VALUE), vec![1.0]);
    c.push_attrib(gl::MULTISAMPLE_BIT);
    c.sample_coverage(0.25, false);
    c.enable(gl::SAMPLE_COVERAGE);
    c.enable(gl::SAMPLE_ALPHA_TO_ONE);
    assert_eq!(c.get_floatv(gl::SAMPLE_COVERAGE_VALUE), vec![0.25]);
    assert!(c.is_enabled(gl::SAMPLE_COVERAGE) && c.is_enabled(gl::SAMPLE_ALPHA_TO_ONE));
    c.pop_attrib();
    assert_eq!(c.get_floatv(gl::SAMPLE_COVERAGE_VALUE), vec![1.0]);
    assert_eq!(c.get_booleanv(gl::SAMPLE_COVERAGE_INVERT), vec![true]);
    assert!(!c.is_enabled(gl::SAMPLE_COVERAGE) && !c.is_enabled(gl::SAMPLE_ALPHA_TO_ONE));
    assert_eq!(c.get_error(), None);
}
