//! GL's scalar types and the enumerants of the OpenGL 2.1 compatibility API that this crate
//! accepts, with their values from the Khronos registry (`GL_` prefix dropped: `gl::LIGHT0`).
//!
//! Every API entry point takes enumerants as plain [`GLenum`] values so that an unknown value
//! is a recordable `GL_INVALID_ENUM`, as in C, rather than something the type system hides.
//! The values are checked against the system's `GL/gl.h` and `GL/glext.h` by
//! `tests/enum_values.rs` when those headers are installed.

#![allow(missing_docs)] // the constants are GL's own names

/// `GLenum`.
pub type GLenum = u32;
/// `GLboolean` (as a Rust `bool` at the API).
pub type GLboolean = bool;
/// `GLint`.
pub type GLint = i32;
/// `GLuint`.
pub type GLuint = u32;
/// `GLsizei`: a count that GL checks for negativity (`GL_INVALID_VALUE`).
pub type GLsizei = i32;
/// `GLfloat`.
pub type GLfloat = f32;
/// `GLdouble`.
pub type GLdouble = f64;
/// `GLshort`.
pub type GLshort = i16;
/// `GLbitfield`.
pub type GLbitfield = u32;
/// `GLsizeiptr`.
pub type GLsizeiptr = isize;
/// `GLintptr`.
pub type GLintptr = isize;

// Errors.
pub const NO_ERROR: GLenum = 0;
pub const INVALID_ENUM: GLenum = 0x0500;
pub const INVALID_VALUE: GLenum = 0x0501;
pub const INVALID_OPERATION: GLenum = 0x0502;
pub const STACK_OVERFLOW: GLenum = 0x0503;
pub const STACK_UNDERFLOW: GLenum = 0x0504;
pub const OUT_OF_MEMORY: GLenum = 0x0505;

// Booleans and common values.
pub const FALSE: GLenum = 0;
pub const TRUE: GLenum = 1;
pub const NONE: GLenum = 0;
pub const ZERO: GLenum = 0;
pub const ONE: GLenum = 1;

// Primitives.
pub const POINTS: GLenum = 0x0000;
pub const LINES: GLenum = 0x0001;
pub const LINE_LOOP: GLenum = 0x0002;
pub const LINE_STRIP: GLenum = 0x0003;
pub const TRIANGLES: GLenum = 0x0004;
pub const TRIANGLE_STRIP: GLenum = 0x0005;
pub const TRIANGLE_FAN: GLenum = 0x0006;
pub const QUADS: GLenum = 0x0007;
pub const QUAD_STRIP: GLenum = 0x0008;
pub const POLYGON: GLenum = 0x0009;

// Comparison functions.
pub const NEVER: GLenum = 0x0200;
pub const LESS: GLenum = 0x0201;
pub const EQUAL: GLenum = 0x0202;
pub const LEQUAL: GLenum = 0x0203;
pub const GREATER: GLenum = 0x0204;
pub const NOTEQUAL: GLenum = 0x0205;
pub const GEQUAL: GLenum = 0x0206;
pub const ALWAYS: GLenum = 0x0207;

// Blending.
pub const SRC_COLOR: GLenum = 0x0300;
pub const ONE_MINUS_SRC_COLOR: GLenum = 0x0301;
pub const SRC_ALPHA: GLenum = 0x0302;
pub const ONE_MINUS_SRC_ALPHA: GLenum = 0x0303;
pub const DST_ALPHA: GLenum = 0x0304;
pub const ONE_MINUS_DST_ALPHA: GLenum = 0x0305;
pub const DST_COLOR: GLenum = 0x0306;
pub const ONE_MINUS_DST_COLOR: GLenum = 0x0307;
pub const SRC_ALPHA_SATURATE: GLenum = 0x0308;
pub const CONSTANT_COLOR: GLenum = 0x8001;
pub const ONE_MINUS_CONSTANT_COLOR: GLenum = 0x8002;
pub const CONSTANT_ALPHA: GLenum = 0x8003;
pub const ONE_MINUS_CONSTANT_ALPHA: GLenum = 0x8004;
pub const BLEND_COLOR: GLenum = 0x8005;
pub const FUNC_ADD: GLenum = 0x8006;
pub const MIN: GLenum = 0x8007;
pub const MAX: GLenum = 0x8008;
pub const BLEND_EQUATION_RGB: GLenum = 0x8009;
pub const FUNC_SUBTRACT: GLenum = 0x800A;
pub const FUNC_REVERSE_SUBTRACT: GLenum = 0x800B;
pub const BLEND_DST_RGB: GLenum = 0x80C8;
pub const BLEND_SRC_RGB: GLenum = 0x80C9;
pub const BLEND_DST_ALPHA: GLenum = 0x80CA;
pub const BLEND_SRC_ALPHA: GLenum = 0x80CB;
pub const BLEND_EQUATION_ALPHA: GLenum = 0x883D;

// Faces and winding.
pub const FRONT: GLenum = 0x0404;
pub const BACK: GLenum = 0x0405;
pub const FRONT_AND_BACK: GLenum = 0x0408;
pub const CW: GLenum = 0x0900;
pub const CCW: GLenum = 0x0901;

// Capabilities (glEnable).
pub const POINT_SMOOTH: GLenum = 0x0B10;
pub const LINE_SMOOTH: GLenum = 0x0B20;
pub const LINE_STIPPLE: GLenum = 0x0B24;
pub const POLYGON_SMOOTH: GLenum = 0x0B41;
pub const POLYGON_STIPPLE: GLenum = 0x0B42;
pub const LINE_STIPPLE_PATTERN: GLenum = 0x0B25;
pub const LINE_STIPPLE_REPEAT: GLenum = 0x0B26;
pub const EDGE_FLAG: GLenum = 0x0B43;
pub const CULL_FACE: GLenum = 0x0B44;
pub const LIGHTING: GLenum = 0x0B50;
pub const COLOR_MATERIAL: GLenum = 0x0B57;
pub const FOG: GLenum = 0x0B60;
pub const DEPTH_TEST: GLenum = 0x0B71;
pub const STENCIL_TEST: GLenum = 0x0B90;
pub const NORMALIZE: GLenum = 0x0BA1;
pub const ALPHA_TEST: GLenum = 0x0BC0;
pub const DITHER: GLenum = 0x0BD0;
pub const BLEND: GLenum = 0x0BE2;
pub const COLOR_LOGIC_OP: GLenum = 0x0BF2;
pub const SCISSOR_TEST: GLenum = 0x0C11;
pub const TEXTURE_GEN_S: GLenum = 0x0C60;
pub const TEXTURE_GEN_T: GLenum = 0x0C61;
pub const TEXTURE_GEN_R: GLenum = 0x0C62;
pub const TEXTURE_GEN_Q: GLenum = 0x0C63;
pub const TEXTURE_1D: GLenum = 0x0DE0;
pub const TEXTURE_2D: GLenum = 0x0DE1;
pub const POLYGON_OFFSET_POINT: GLenum = 0x2A01;
pub const POLYGON_OFFSET_LINE: GLenum = 0x2A02;
pub const POLYGON_OFFSET_FILL: GLenum = 0x8037;
pub const CLIP_PLANE0: GLenum = 0x3000;
pub const LIGHT0: GLenum = 0x4000;
pub const RESCALE_NORMAL: GLenum = 0x803A;
pub const TEXTURE_3D: GLenum = 0x806F;
pub const MULTISAMPLE: GLenum = 0x809D;
/// `GL_SAMPLE_ALPHA_TO_ONE`.
pub const SAMPLE_ALPHA_TO_ONE: GLenum = 0x809F;
/// `GL_SAMPLE_COVERAGE`.
pub const SAMPLE_COVERAGE: GLenum = 0x80A0;
/// `GL_SAMPLE_COVERAGE_VALUE`.
pub const SAMPLE_COVERAGE_VALUE: GLenum = 0x80AA;
/// `GL_SAMPLE_COVERAGE_INVERT`.
pub const SAMPLE_COVERAGE_INVERT: GLenum = 0x80AB;
pub const SAMPLE_ALPHA_TO_COVERAGE: GLenum = 0x809E;
pub const COLOR_SUM: GLenum = 0x8458;
pub const TEXTURE_CUBE_MAP: GLenum = 0x8513;
pub const TEXTURE_RECTANGLE: GLenum = 0x84F5;
pub const VERTEX_PROGRAM_POINT_SIZE: GLenum = 0x8642;
pub const VERTEX_PROGRAM_TWO_SIDE: GLenum = 0x8643;
pub const POINT_SPRITE: GLenum = 0x8861;

// Client arrays.
pub const VERTEX_ARRAY: GLenum = 0x8074;
pub const NORMAL_ARRAY: GLenum = 0x8075;
pub const COLOR_ARRAY: GLenum = 0x8076;
pub const INDEX_ARRAY: GLenum = 0x8077;
pub const TEXTURE_COORD_ARRAY: GLenum = 0x8078;
pub const EDGE_FLAG_ARRAY: GLenum = 0x8079;
pub const EDGE_FLAG_ARRAY_STRIDE: GLenum = 0x808C;
pub const FOG_COORD_ARRAY: GLenum = 0x8457;
pub const SECONDARY_COLOR_ARRAY: GLenum = 0x845E;

// Data types.
pub const BYTE: GLenum = 0x1400;
pub const UNSIGNED_BYTE: GLenum = 0x1401;
pub const SHORT: GLenum = 0x1402;
pub const UNSIGNED_SHORT: GLenum = 0x1403;
pub const INT: GLenum = 0x1404;
pub const UNSIGNED_INT: GLenum = 0x1405;
pub const FLOAT: GLenum = 0x1406;
pub const DOUBLE: GLenum = 0x140A;
// `GL_2_BYTES`, `GL_3_BYTES`, `GL_4_BYTES` (a Rust name cannot start with a digit).
pub const TWO_BYTES: GLenum = 0x1407;
pub const THREE_BYTES: GLenum = 0x1408;
pub const FOUR_BYTES: GLenum = 0x1409;

// Display lists.
pub const COMPILE: GLenum = 0x1300;
pub const COMPILE_AND_EXECUTE: GLenum = 0x1301;
pub const LIST_MODE: GLenum = 0x0B30;
pub const MAX_LIST_NESTING: GLenum = 0x0B31;
pub const LIST_BASE: GLenum = 0x0B32;
pub const LIST_INDEX: GLenum = 0x0B33;

// Matrices.
pub const MATRIX_MODE: GLenum = 0x0BA0;
pub const MODELVIEW: GLenum = 0x1700;
pub const PROJECTION: GLenum = 0x1701;
pub const TEXTURE: GLenum = 0x1702;
pub const MODELVIEW_STACK_DEPTH: GLenum = 0x0BA3;
pub const PROJECTION_STACK_DEPTH: GLenum = 0x0BA4;
pub const TEXTURE_STACK_DEPTH: GLenum = 0x0BA5;
pub const MODELVIEW_MATRIX: GLenum = 0x0BA6;
pub const PROJECTION_MATRIX: GLenum = 0x0BA7;
pub const TEXTURE_MATRIX: GLenum = 0x0BA8;
pub const TRANSPOSE_MODELVIEW_MATRIX: GLenum = 0x84E3;
pub const TRANSPOSE_PROJECTION_MATRIX: GLenum = 0x84E4;
pub const TRANSPOSE_TEXTURE_MATRIX: GLenum = 0x84E5;
pub const MAX_MODELVIEW_STACK_DEPTH: GLenum = 0x0D36;
pub const MAX_PROJECTION_STACK_DEPTH: GLenum = 0x0D38;
pub const MAX_TEXTURE_STACK_DEPTH: GLenum = 0x0D39;

// Lighting.
pub const AMBIENT: GLenum = 0x1200;
pub const DIFFUSE: GLenum = 0x1201;
pub const SPECULAR: GLenum = 0x1202;
pub const POSITION: GLenum = 0x1203;
pub const SPOT_DIRECTION: GLenum = 0x1204;
pub const SPOT_EXPONENT: GLenum = 0x1205;
pub const SPOT_CUTOFF: GLenum = 0x1206;
pub const CONSTANT_ATTENUATION: GLenum = 0x1207;
pub const LINEAR_ATTENUATION: GLenum = 0x1208;
pub const QUADRATIC_ATTENUATION: GLenum = 0x1209;
pub const EMISSION: GLenum = 0x1600;
pub const SHININESS: GLenum = 0x1601;
pub const AMBIENT_AND_DIFFUSE: GLenum = 0x1602;
pub const COLOR_INDEXES: GLenum = 0x1603;
pub const LIGHT_MODEL_LOCAL_VIEWER: GLenum = 0x0B51;
pub const LIGHT_MODEL_TWO_SIDE: GLenum = 0x0B52;
pub const LIGHT_MODEL_AMBIENT: GLenum = 0x0B53;
pub const SHADE_MODEL: GLenum = 0x0B54;
pub const COLOR_MATERIAL_FACE: GLenum = 0x0B55;
pub const COLOR_MATERIAL_PARAMETER: GLenum = 0x0B56;
pub const LIGHT_MODEL_COLOR_CONTROL: GLenum = 0x81F8;
pub const SINGLE_COLOR: GLenum = 0x81F9;
pub const SEPARATE_SPECULAR_COLOR: GLenum = 0x81FA;
pub const FLAT: GLenum = 0x1D00;
pub const SMOOTH: GLenum = 0x1D01;

// Fog.
pub const FOG_INDEX: GLenum = 0x0B61;
pub const FOG_DENSITY: GLenum = 0x0B62;
pub const FOG_START: GLenum = 0x0B63;
pub const FOG_END: GLenum = 0x0B64;
pub const FOG_MODE: GLenum = 0x0B65;
pub const FOG_COLOR: GLenum = 0x0B66;
pub const EXP: GLenum = 0x0800;
pub const EXP2: GLenum = 0x0801;
pub const LINEAR: GLenum = 0x2601;
pub const FOG_COORD_SRC: GLenum = 0x8450;
pub const FOG_COORD: GLenum = 0x8451;
pub const FRAGMENT_DEPTH: GLenum = 0x8452;

// Points and lines.
pub const POINT_SIZE: GLenum = 0x0B11;
pub const POINT_SIZE_RANGE: GLenum = 0x0B12;
pub const LINE_WIDTH: GLenum = 0x0B21;
pub const LINE_WIDTH_RANGE: GLenum = 0x0B22;
pub const POINT_SIZE_MIN: GLenum = 0x8126;
pub const POINT_SIZE_MAX: GLenum = 0x8127;
pub const POINT_FADE_THRESHOLD_SIZE: GLenum = 0x8128;
pub const POINT_DISTANCE_ATTENUATION: GLenum = 0x8129;
pub const ALIASED_POINT_SIZE_RANGE: GLenum = 0x846D;
pub const ALIASED_LINE_WIDTH_RANGE: GLenum = 0x846E;
pub const COORD_REPLACE: GLenum = 0x8862;
pub const POINT_SPRITE_COORD_ORIGIN: GLenum = 0x8CA0;
pub const LOWER_LEFT: GLenum = 0x8CA1;
pub const UPPER_LEFT: GLenum = 0x8CA2;

// Polygons.
pub const POINT: GLenum = 0x1B00;
pub const LINE: GLenum = 0x1B01;
pub const FILL: GLenum = 0x1B02;
pub const POLYGON_MODE: GLenum = 0x0B40;
pub const CULL_FACE_MODE: GLenum = 0x0B45;
pub const FRONT_FACE: GLenum = 0x0B46;
pub const POLYGON_OFFSET_UNITS: GLenum = 0x2A00;
pub const POLYGON_OFFSET_FACTOR: GLenum = 0x8038;

// Per-fragment state.
pub const DEPTH_RANGE: GLenum = 0x0B70;
pub const DEPTH_WRITEMASK: GLenum = 0x0B72;
pub const DEPTH_CLEAR_VALUE: GLenum = 0x0B73;
pub const DEPTH_FUNC: GLenum = 0x0B74;
pub const STENCIL_CLEAR_VALUE: GLenum = 0x0B91;
pub const STENCIL_FUNC: GLenum = 0x0B92;
pub const STENCIL_VALUE_MASK: GLenum = 0x0B93;
pub const STENCIL_FAIL: GLenum = 0x0B94;
pub const STENCIL_PASS_DEPTH_FAIL: GLenum = 0x0B95;
pub const STENCIL_PASS_DEPTH_PASS: GLenum = 0x0B96;
pub const STENCIL_REF: GLenum = 0x0B97;
pub const STENCIL_WRITEMASK: GLenum = 0x0B98;
pub const STENCIL_BACK_FUNC: GLenum = 0x8800;
pub const STENCIL_BACK_FAIL: GLenum = 0x8801;
pub const STENCIL_BACK_PASS_DEPTH_FAIL: GLenum = 0x8802;
pub const STENCIL_BACK_PASS_DEPTH_PASS: GLenum = 0x8803;
pub const STENCIL_BACK_REF: GLenum = 0x8CA3;
pub const STENCIL_BACK_VALUE_MASK: GLenum = 0x8CA4;
pub const STENCIL_BACK_WRITEMASK: GLenum = 0x8CA5;
pub const KEEP: GLenum = 0x1E00;
pub const REPLACE: GLenum = 0x1E01;
pub const INCR: GLenum = 0x1E02;
pub const DECR: GLenum = 0x1E03;
pub const INVERT: GLenum = 0x150A;
pub const INCR_WRAP: GLenum = 0x8507;
pub const DECR_WRAP: GLenum = 0x8508;
pub const ALPHA_TEST_FUNC: GLenum = 0x0BC1;
pub const ALPHA_TEST_REF: GLenum = 0x0BC2;
pub const BLEND_DST: GLenum = 0x0BE0;
pub const BLEND_SRC: GLenum = 0x0BE1;
pub const VIEWPORT: GLenum = 0x0BA2;
pub const SCISSOR_BOX: GLenum = 0x0C10;
pub const COLOR_CLEAR_VALUE: GLenum = 0x0C22;
pub const COLOR_WRITEMASK: GLenum = 0x0C23;
pub const MAX_VIEWPORT_DIMS: GLenum = 0x0D3A;

// Hints.
pub const PERSPECTIVE_CORRECTION_HINT: GLenum = 0x0C50;
pub const POINT_SMOOTH_HINT: GLenum = 0x0C51;
pub const LINE_SMOOTH_HINT: GLenum = 0x0C52;
pub const POLYGON_SMOOTH_HINT: GLenum = 0x0C53;
pub const FOG_HINT: GLenum = 0x0C54;
pub const GENERATE_MIPMAP_HINT: GLenum = 0x8192;
pub const TEXTURE_COMPRESSION_HINT: GLenum = 0x84EF;
pub const FRAGMENT_SHADER_DERIVATIVE_HINT: GLenum = 0x8B8B;
pub const DONT_CARE: GLenum = 0x1100;
pub const FASTEST: GLenum = 0x1101;
pub const NICEST: GLenum = 0x1102;

// Pixel storage.
pub const UNPACK_SWAP_BYTES: GLenum = 0x0CF0;
pub const UNPACK_LSB_FIRST: GLenum = 0x0CF1;
pub const UNPACK_ROW_LENGTH: GLenum = 0x0CF2;
pub const UNPACK_SKIP_ROWS: GLenum = 0x0CF3;
pub const UNPACK_SKIP_PIXELS: GLenum = 0x0CF4;
pub const UNPACK_ALIGNMENT: GLenum = 0x0CF5;
pub const PACK_SWAP_BYTES: GLenum = 0x0D00;
pub const PACK_LSB_FIRST: GLenum = 0x0D01;
pub const PACK_ROW_LENGTH: GLenum = 0x0D02;
pub const PACK_SKIP_ROWS: GLenum = 0x0D03;
pub const PACK_SKIP_PIXELS: GLenum = 0x0D04;
pub const PACK_ALIGNMENT: GLenum = 0x0D05;
pub const PACK_SKIP_IMAGES: GLenum = 0x806B;
pub const PACK_IMAGE_HEIGHT: GLenum = 0x806C;
pub const UNPACK_SKIP_IMAGES: GLenum = 0x806D;
pub const UNPACK_IMAGE_HEIGHT: GLenum = 0x806E;

// glClear masks.
pub const DEPTH_BUFFER_BIT: GLbitfield = 0x0000_0100;
pub const STENCIL_BUFFER_BIT: GLbitfield = 0x0000_0400;
pub const COLOR_BUFFER_BIT: GLbitfield = 0x0000_4000;

// Pixel formats.
pub const STENCIL_INDEX: GLenum = 0x1901;
pub const DEPTH_COMPONENT: GLenum = 0x1902;
pub const RED: GLenum = 0x1903;
pub const GREEN: GLenum = 0x1904;
pub const BLUE: GLenum = 0x1905;
pub const ALPHA: GLenum = 0x1906;
pub const RGB: GLenum = 0x1907;
pub const RGBA: GLenum = 0x1908;
pub const LUMINANCE: GLenum = 0x1909;
pub const LUMINANCE_ALPHA: GLenum = 0x190A;
pub const BGR: GLenum = 0x80E0;
pub const BGRA: GLenum = 0x80E1;
pub const INTENSITY: GLenum = 0x8049;

// Sized internal formats.
pub const R3_G3_B2: GLenum = 0x2A10;
pub const ALPHA4: GLenum = 0x803B;
pub const ALPHA8: GLenum = 0x803C;
pub const ALPHA12: GLenum = 0x803D;
pub const ALPHA16: GLenum = 0x803E;
pub const LUMINANCE4: GLenum = 0x803F;
pub const LUMINANCE8: GLenum = 0x8040;
pub const LUMINANCE12: GLenum = 0x8041;
pub const LUMINANCE16: GLenum = 0x8042;
pub const LUMINANCE4_ALPHA4: GLenum = 0x8043;
pub const LUMINANCE6_ALPHA2: GLenum = 0x8044;
pub const LUMINANCE8_ALPHA8: GLenum = 0x8045;
pub const LUMINANCE12_ALPHA4: GLenum = 0x8046;
pub const LUMINANCE12_ALPHA12: GLenum = 0x8047;
pub const LUMINANCE16_ALPHA16: GLenum = 0x8048;
pub const INTENSITY4: GLenum = 0x804A;
pub const INTENSITY8: GLenum = 0x804B;
pub const INTENSITY12: GLenum = 0x804C;
pub const INTENSITY16: GLenum = 0x804D;
pub const RGB4: GLenum = 0x804F;
pub const RGB5: GLenum = 0x8050;
pub const RGB8: GLenum = 0x8051;
pub const RGB10: GLenum = 0x8052;
pub const RGB12: GLenum = 0x8053;
pub const RGB16: GLenum = 0x8054;
pub const RGBA2: GLenum = 0x8055;
pub const RGBA4: GLenum = 0x8056;
pub const RGB5_A1: GLenum = 0x8057;
pub const RGBA8: GLenum = 0x8058;
pub const RGB10_A2: GLenum = 0x8059;
pub const RGBA12: GLenum = 0x805A;
pub const RGBA16: GLenum = 0x805B;
pub const DEPTH_COMPONENT16: GLenum = 0x81A5;
pub const DEPTH_COMPONENT24: GLenum = 0x81A6;
pub const DEPTH_COMPONENT32: GLenum = 0x81A7;
pub const SRGB: GLenum = 0x8C40;
pub const SRGB8: GLenum = 0x8C41;
pub const SRGB_ALPHA: GLenum = 0x8C42;
pub const SRGB8_ALPHA8: GLenum = 0x8C43;
pub const RGBA32F: GLenum = 0x8814;
pub const RGB32F: GLenum = 0x8815;
pub const ALPHA32F: GLenum = 0x8816;
pub const INTENSITY32F: GLenum = 0x8817;
pub const LUMINANCE32F: GLenum = 0x8818;
pub const LUMINANCE_ALPHA32F: GLenum = 0x8819;
pub const RGBA16F: GLenum = 0x881A;
pub const RGB16F: GLenum = 0x881B;
pub const ALPHA16F: GLenum = 0x881C;
pub const INTENSITY16F: GLenum = 0x881D;
pub const LUMINANCE16F: GLenum = 0x881E;
pub const LUMINANCE_ALPHA16F: GLenum = 0x881F;

// Textures.
pub const TEXTURE_WIDTH: GLenum = 0x1000;
pub const TEXTURE_HEIGHT: GLenum = 0x1001;
pub const TEXTURE_INTERNAL_FORMAT: GLenum = 0x1003;
pub const TEXTURE_BORDER_COLOR: GLenum = 0x1004;
pub const TEXTURE_BORDER: GLenum = 0x1005;
pub const TEXTURE_DEPTH: GLenum = 0x8071;
pub const TEXTURE_RED_SIZE: GLenum = 0x805C;
pub const TEXTURE_GREEN_SIZE: GLenum = 0x805D;
pub const TEXTURE_BLUE_SIZE: GLenum = 0x805E;
pub const TEXTURE_ALPHA_SIZE: GLenum = 0x805F;
pub const TEXTURE_LUMINANCE_SIZE: GLenum = 0x8060;
pub const TEXTURE_INTENSITY_SIZE: GLenum = 0x8061;
pub const TEXTURE_DEPTH_SIZE: GLenum = 0x884A;
pub const TEXTURE_MAG_FILTER: GLenum = 0x2800;
pub const TEXTURE_MIN_FILTER: GLenum = 0x2801;
pub const TEXTURE_WRAP_S: GLenum = 0x2802;
pub const TEXTURE_WRAP_T: GLenum = 0x2803;
pub const TEXTURE_WRAP_R: GLenum = 0x8072;
pub const TEXTURE_PRIORITY: GLenum = 0x8066;
pub const TEXTURE_RESIDENT: GLenum = 0x8067;
pub const TEXTURE_MIN_LOD: GLenum = 0x813A;
pub const TEXTURE_MAX_LOD: GLenum = 0x813B;
pub const TEXTURE_BASE_LEVEL: GLenum = 0x813C;
pub const TEXTURE_MAX_LEVEL: GLenum = 0x813D;
pub const GENERATE_MIPMAP: GLenum = 0x8191;
pub const TEXTURE_LOD_BIAS: GLenum = 0x8501;
pub const DEPTH_TEXTURE_MODE: GLenum = 0x884B;
pub const TEXTURE_COMPARE_MODE: GLenum = 0x884C;
pub const TEXTURE_COMPARE_FUNC: GLenum = 0x884D;
pub const COMPARE_R_TO_TEXTURE: GLenum = 0x884E;
pub const NEAREST: GLenum = 0x2600;
pub const NEAREST_MIPMAP_NEAREST: GLenum = 0x2700;
pub const LINEAR_MIPMAP_NEAREST: GLenum = 0x2701;
pub const NEAREST_MIPMAP_LINEAR: GLenum = 0x2702;
pub const LINEAR_MIPMAP_LINEAR: GLenum = 0x2703;
pub const CLAMP: GLenum = 0x2900;
pub const REPEAT: GLenum = 0x2901;
pub const CLAMP_TO_BORDER: GLenum = 0x812D;
pub const CLAMP_TO_EDGE: GLenum = 0x812F;
pub const MIRRORED_REPEAT: GLenum = 0x8370;
pub const TEXTURE_BINDING_1D: GLenum = 0x8068;
pub const TEXTURE_BINDING_2D: GLenum = 0x8069;
pub const TEXTURE_BINDING_3D: GLenum = 0x806A;
pub const TEXTURE_BINDING_CUBE_MAP: GLenum = 0x8514;
pub const TEXTURE_BINDING_RECTANGLE: GLenum = 0x84F6;
pub const TEXTURE_CUBE_MAP_POSITIVE_X: GLenum = 0x8515;
pub const TEXTURE_CUBE_MAP_NEGATIVE_X: GLenum = 0x8516;
pub const TEXTURE_CUBE_MAP_POSITIVE_Y: GLenum = 0x8517;
pub const TEXTURE_CUBE_MAP_NEGATIVE_Y: GLenum = 0x8518;
pub const TEXTURE_CUBE_MAP_POSITIVE_Z: GLenum = 0x8519;
pub const TEXTURE_CUBE_MAP_NEGATIVE_Z: GLenum = 0x851A;
pub const PROXY_TEXTURE_1D: GLenum = 0x8063;
pub const PROXY_TEXTURE_2D: GLenum = 0x8064;
pub const MAX_TEXTURE_SIZE: GLenum = 0x0D33;
pub const MAX_3D_TEXTURE_SIZE: GLenum = 0x8073;
pub const MAX_CUBE_MAP_TEXTURE_SIZE: GLenum = 0x851C;
pub const MAX_RECTANGLE_TEXTURE_SIZE: GLenum = 0x84F8;
pub const MAX_TEXTURE_LOD_BIAS: GLenum = 0x84FD;
pub const TEXTURE0: GLenum = 0x84C0;
pub const TEXTURE1: GLenum = 0x84C1;
pub const TEXTURE2: GLenum = 0x84C2;
pub const TEXTURE3: GLenum = 0x84C3;
pub const TEXTURE4: GLenum = 0x84C4;
pub const TEXTURE5: GLenum = 0x84C5;
pub const TEXTURE6: GLenum = 0x84C6;
pub const TEXTURE7: GLenum = 0x84C7;
pub const ACTIVE_TEXTURE: GLenum = 0x84E0;
pub const CLIENT_ACTIVE_TEXTURE: GLenum = 0x84E1;
pub const MAX_TEXTURE_UNITS: GLenum = 0x84E2;

// Texture environment.
pub const TEXTURE_ENV: GLenum = 0x2300;
pub const TEXTURE_ENV_MODE: GLenum = 0x2200;
pub const TEXTURE_ENV_COLOR: GLenum = 0x2201;
pub const TEXTURE_FILTER_CONTROL: GLenum = 0x8500;
pub const MODULATE: GLenum = 0x2100;
pub const DECAL: GLenum = 0x2101;
pub const ADD: GLenum = 0x0104;
pub const COMBINE: GLenum = 0x8570;
pub const COMBINE_RGB: GLenum = 0x8571;
pub const COMBINE_ALPHA: GLenum = 0x8572;
pub const RGB_SCALE: GLenum = 0x8573;
pub const ADD_SIGNED: GLenum = 0x8574;
pub const INTERPOLATE: GLenum = 0x8575;
pub const CONSTANT: GLenum = 0x8576;
pub const PRIMARY_COLOR: GLenum = 0x8577;
pub const PREVIOUS: GLenum = 0x8578;
pub const SUBTRACT: GLenum = 0x84E7;
pub const DOT3_RGB: GLenum = 0x86AE;
pub const DOT3_RGBA: GLenum = 0x86AF;
pub const SRC0_RGB: GLenum = 0x8580;
pub const SRC1_RGB: GLenum = 0x8581;
pub const SRC2_RGB: GLenum = 0x8582;
pub const SRC0_ALPHA: GLenum = 0x8588;
pub const SRC1_ALPHA: GLenum = 0x8589;
pub const SRC2_ALPHA: GLenum = 0x858A;
pub const OPERAND0_RGB: GLenum = 0x8590;
pub const OPERAND1_RGB: GLenum = 0x8591;
pub const OPERAND2_RGB: GLenum = 0x8592;
pub const OPERAND0_ALPHA: GLenum = 0x8598;
pub const OPERAND1_ALPHA: GLenum = 0x8599;
pub const OPERAND2_ALPHA: GLenum = 0x859A;
pub const ALPHA_SCALE: GLenum = 0x0D1C;

// Texture coordinate generation.
pub const S: GLenum = 0x2000;
pub const T: GLenum = 0x2001;
pub const R: GLenum = 0x2002;
pub const Q: GLenum = 0x2003;
pub const TEXTURE_GEN_MODE: GLenum = 0x2500;
pub const OBJECT_PLANE: GLenum = 0x2501;
pub const EYE_PLANE: GLenum = 0x2502;
pub const EYE_LINEAR: GLenum = 0x2400;
pub const OBJECT_LINEAR: GLenum = 0x2401;
pub const SPHERE_MAP: GLenum = 0x2402;
pub const NORMAL_MAP: GLenum = 0x8511;
pub const REFLECTION_MAP: GLenum = 0x8512;

// Current values.
pub const CURRENT_COLOR: GLenum = 0x0B00;
pub const CURRENT_NORMAL: GLenum = 0x0B02;
pub const CURRENT_TEXTURE_COORDS: GLenum = 0x0B03;
pub const CURRENT_SECONDARY_COLOR: GLenum = 0x8459;
pub const CURRENT_FOG_COORD: GLenum = 0x8453;

// Buffer objects.
pub const ARRAY_BUFFER: GLenum = 0x8892;
pub const ELEMENT_ARRAY_BUFFER: GLenum = 0x8893;
pub const ARRAY_BUFFER_BINDING: GLenum = 0x8894;
pub const ELEMENT_ARRAY_BUFFER_BINDING: GLenum = 0x8895;
pub const PIXEL_PACK_BUFFER: GLenum = 0x88EB;
pub const PIXEL_UNPACK_BUFFER: GLenum = 0x88EC;
pub const PIXEL_PACK_BUFFER_BINDING: GLenum = 0x88ED;
pub const PIXEL_UNPACK_BUFFER_BINDING: GLenum = 0x88EF;
pub const BUFFER_SIZE: GLenum = 0x8764;
pub const BUFFER_USAGE: GLenum = 0x8765;
pub const STREAM_DRAW: GLenum = 0x88E0;
pub const STREAM_READ: GLenum = 0x88E1;
pub const STREAM_COPY: GLenum = 0x88E2;
pub const STATIC_DRAW: GLenum = 0x88E4;
pub const STATIC_READ: GLenum = 0x88E5;
pub const STATIC_COPY: GLenum = 0x88E6;
pub const DYNAMIC_DRAW: GLenum = 0x88E8;
pub const DYNAMIC_READ: GLenum = 0x88E9;
pub const DYNAMIC_COPY: GLenum = 0x88EA;

// Vertex attributes.
pub const VERTEX_ATTRIB_ARRAY_ENABLED: GLenum = 0x8622;
pub const VERTEX_ATTRIB_ARRAY_SIZE: GLenum = 0x8623;
pub const VERTEX_ATTRIB_ARRAY_STRIDE: GLenum = 0x8624;
pub const VERTEX_ATTRIB_ARRAY_TYPE: GLenum = 0x8625;
pub const CURRENT_VERTEX_ATTRIB: GLenum = 0x8626;
pub const VERTEX_ATTRIB_ARRAY_NORMALIZED: GLenum = 0x886A;
pub const VERTEX_ATTRIB_ARRAY_BUFFER_BINDING: GLenum = 0x889F;
pub const MAX_VERTEX_ATTRIBS: GLenum = 0x8869;
pub const MAX_ELEMENTS_VERTICES: GLenum = 0x80E8;
pub const MAX_ELEMENTS_INDICES: GLenum = 0x80E9;

// Shaders and programs.
pub const FRAGMENT_SHADER: GLenum = 0x8B30;
pub const VERTEX_SHADER: GLenum = 0x8B31;
pub const MAX_VERTEX_UNIFORM_COMPONENTS: GLenum = 0x8B4A;
pub const MAX_FRAGMENT_UNIFORM_COMPONENTS: GLenum = 0x8B49;
pub const MAX_VARYING_FLOATS: GLenum = 0x8B4B;
pub const MAX_VARYING_COMPONENTS: GLenum = 0x8B4B;
pub const MAX_VERTEX_TEXTURE_IMAGE_UNITS: GLenum = 0x8B4C;
pub const MAX_COMBINED_TEXTURE_IMAGE_UNITS: GLenum = 0x8B4D;
pub const MAX_TEXTURE_IMAGE_UNITS: GLenum = 0x8872;
pub const MAX_TEXTURE_COORDS: GLenum = 0x8871;
pub const MAX_DRAW_BUFFERS: GLenum = 0x8824;
pub const MAX_LIGHTS: GLenum = 0x0D31;
pub const MAX_CLIP_PLANES: GLenum = 0x0D32;
pub const SHADER_TYPE: GLenum = 0x8B4F;
pub const DELETE_STATUS: GLenum = 0x8B80;
pub const COMPILE_STATUS: GLenum = 0x8B81;
pub const LINK_STATUS: GLenum = 0x8B82;
pub const VALIDATE_STATUS: GLenum = 0x8B83;
pub const INFO_LOG_LENGTH: GLenum = 0x8B84;
pub const ATTACHED_SHADERS: GLenum = 0x8B85;
pub const ACTIVE_UNIFORMS: GLenum = 0x8B86;
pub const ACTIVE_UNIFORM_MAX_LENGTH: GLenum = 0x8B87;
pub const SHADER_SOURCE_LENGTH: GLenum = 0x8B88;
pub const ACTIVE_ATTRIBUTES: GLenum = 0x8B89;
pub const ACTIVE_ATTRIBUTE_MAX_LENGTH: GLenum = 0x8B8A;
pub const CURRENT_PROGRAM: GLenum = 0x8B8D;

// Strings.
pub const VENDOR: GLenum = 0x1F00;
pub const RENDERER: GLenum = 0x1F01;
pub const VERSION: GLenum = 0x1F02;
pub const EXTENSIONS: GLenum = 0x1F03;
pub const SHADING_LANGUAGE_VERSION: GLenum = 0x8B8C;

// Framebuffer sizes reported by queries.
pub const SUBPIXEL_BITS: GLenum = 0x0D50;

// Framebuffer and renderbuffer objects (ARB_framebuffer_object), draw and read buffers.
pub const INVALID_FRAMEBUFFER_OPERATION: GLenum = 0x0506;
pub const FRAMEBUFFER: GLenum = 0x8D40;
pub const READ_FRAMEBUFFER: GLenum = 0x8CA8;
pub const DRAW_FRAMEBUFFER: GLenum = 0x8CA9;
pub const RENDERBUFFER: GLenum = 0x8D41;
pub const FRAMEBUFFER_BINDING: GLenum = 0x8CA6;
pub const DRAW_FRAMEBUFFER_BINDING: GLenum = 0x8CA6;
pub const READ_FRAMEBUFFER_BINDING: GLenum = 0x8CAA;
pub const RENDERBUFFER_BINDING: GLenum = 0x8CA7;
pub const MAX_RENDERBUFFER_SIZE: GLenum = 0x84E8;
pub const MAX_COLOR_ATTACHMENTS: GLenum = 0x8CDF;
pub const MAX_SAMPLES: GLenum = 0x8D57;
pub const COLOR_ATTACHMENT0: GLenum = 0x8CE0;
pub const COLOR_ATTACHMENT1: GLenum = 0x8CE1;
pub const COLOR_ATTACHMENT2: GLenum = 0x8CE2;
pub const COLOR_ATTACHMENT3: GLenum = 0x8CE3;
pub const COLOR_ATTACHMENT15: GLenum = 0x8CEF;
pub const DEPTH_ATTACHMENT: GLenum = 0x8D00;
pub const STENCIL_ATTACHMENT: GLenum = 0x8D20;
pub const DEPTH_STENCIL_ATTACHMENT: GLenum = 0x821A;
pub const FRAMEBUFFER_COMPLETE: GLenum = 0x8CD5;
pub const FRAMEBUFFER_INCOMPLETE_ATTACHMENT: GLenum = 0x8CD6;
pub const FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT: GLenum = 0x8CD7;
pub const FRAMEBUFFER_INCOMPLETE_DRAW_BUFFER: GLenum = 0x8CDB;
pub const FRAMEBUFFER_INCOMPLETE_READ_BUFFER: GLenum = 0x8CDC;
pub const FRAMEBUFFER_UNSUPPORTED: GLenum = 0x8CDD;
pub const FRAMEBUFFER_INCOMPLETE_MULTISAMPLE: GLenum = 0x8D56;
pub const FRAMEBUFFER_UNDEFINED: GLenum = 0x8219;
pub const RENDERBUFFER_WIDTH: GLenum = 0x8D42;
pub const RENDERBUFFER_HEIGHT: GLenum = 0x8D43;
pub const RENDERBUFFER_INTERNAL_FORMAT: GLenum = 0x8D44;
pub const RENDERBUFFER_RED_SIZE: GLenum = 0x8D50;
pub const RENDERBUFFER_GREEN_SIZE: GLenum = 0x8D51;
pub const RENDERBUFFER_BLUE_SIZE: GLenum = 0x8D52;
pub const RENDERBUFFER_ALPHA_SIZE: GLenum = 0x8D53;
pub const RENDERBUFFER_DEPTH_SIZE: GLenum = 0x8D54;
pub const RENDERBUFFER_STENCIL_SIZE: GLenum = 0x8D55;
pub const RENDERBUFFER_SAMPLES: GLenum = 0x8CAB;
pub const FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE: GLenum = 0x8CD0;
pub const FRAMEBUFFER_ATTACHMENT_OBJECT_NAME: GLenum = 0x8CD1;
pub const FRAMEBUFFER_ATTACHMENT_TEXTURE_LEVEL: GLenum = 0x8CD2;
pub const FRAMEBUFFER_ATTACHMENT_TEXTURE_CUBE_MAP_FACE: GLenum = 0x8CD3;
pub const FRAMEBUFFER_ATTACHMENT_TEXTURE_LAYER: GLenum = 0x8CD4;
pub const FRAMEBUFFER_ATTACHMENT_COLOR_ENCODING: GLenum = 0x8210;
pub const FRAMEBUFFER_ATTACHMENT_COMPONENT_TYPE: GLenum = 0x8211;
pub const FRAMEBUFFER_ATTACHMENT_RED_SIZE: GLenum = 0x8212;
pub const FRAMEBUFFER_ATTACHMENT_GREEN_SIZE: GLenum = 0x8213;
pub const FRAMEBUFFER_ATTACHMENT_BLUE_SIZE: GLenum = 0x8214;
pub const FRAMEBUFFER_ATTACHMENT_ALPHA_SIZE: GLenum = 0x8215;
pub const FRAMEBUFFER_ATTACHMENT_DEPTH_SIZE: GLenum = 0x8216;
pub const FRAMEBUFFER_ATTACHMENT_STENCIL_SIZE: GLenum = 0x8217;
pub const FRAMEBUFFER_DEFAULT: GLenum = 0x8218;
pub const UNSIGNED_NORMALIZED: GLenum = 0x8C17;
pub const DEPTH_STENCIL: GLenum = 0x84F9;
pub const DEPTH24_STENCIL8: GLenum = 0x88F0;
pub const DEPTH_COMPONENT32F: GLenum = 0x8CAC;
pub const DEPTH32F_STENCIL8: GLenum = 0x8CAD;
pub const STENCIL_INDEX1: GLenum = 0x8D46;
pub const STENCIL_INDEX4: GLenum = 0x8D47;
pub const STENCIL_INDEX8: GLenum = 0x8D48;
pub const STENCIL_INDEX16: GLenum = 0x8D49;
pub const RGB565: GLenum = 0x8D62;
pub const DRAW_BUFFER: GLenum = 0x0C01;
pub const READ_BUFFER: GLenum = 0x0C02;
pub const DRAW_BUFFER0: GLenum = 0x8825;
pub const FRONT_LEFT: GLenum = 0x0400;
pub const FRONT_RIGHT: GLenum = 0x0401;
pub const BACK_LEFT: GLenum = 0x0402;
pub const BACK_RIGHT: GLenum = 0x0403;
pub const LEFT: GLenum = 0x0406;
pub const RIGHT: GLenum = 0x0407;
pub const AUX0: GLenum = 0x0409;
pub const AUX3: GLenum = 0x040C;
pub const DOUBLEBUFFER: GLenum = 0x0C32;
pub const STEREO: GLenum = 0x0C33;
pub const SAMPLE_BUFFERS: GLenum = 0x80A8;
pub const SAMPLES: GLenum = 0x80A9;
pub const DEPTH: GLenum = 0x1801;
pub const STENCIL: GLenum = 0x1802;
pub const UNSIGNED_INT_24_8: GLenum = 0x84FA;
pub const TEXTURE_STENCIL_SIZE: GLenum = 0x88F1;
pub const RED_BITS: GLenum = 0x0D52;
pub const GREEN_BITS: GLenum = 0x0D53;
pub const BLUE_BITS: GLenum = 0x0D54;
pub const ALPHA_BITS: GLenum = 0x0D55;
pub const DEPTH_BITS: GLenum = 0x0D56;
// Raster position, pixel rectangles, bitmaps and the accumulation buffer (`pixel`).
pub const CURRENT_RASTER_COLOR: GLenum = 0x0B04;
pub const CURRENT_RASTER_INDEX: GLenum = 0x0B05;
pub const CURRENT_RASTER_TEXTURE_COORDS: GLenum = 0x0B06;
pub const CURRENT_RASTER_POSITION: GLenum = 0x0B07;
pub const CURRENT_RASTER_POSITION_VALID: GLenum = 0x0B08;
pub const CURRENT_RASTER_DISTANCE: GLenum = 0x0B09;
pub const CURRENT_RASTER_SECONDARY_COLOR: GLenum = 0x845F;
pub const COLOR_INDEX: GLenum = 0x1900;
pub const BITMAP: GLenum = 0x1A00;
pub const UNSIGNED_BYTE_3_3_2: GLenum = 0x8032;
pub const UNSIGNED_SHORT_4_4_4_4: GLenum = 0x8033;
pub const UNSIGNED_SHORT_5_5_5_1: GLenum = 0x8034;
pub const UNSIGNED_INT_8_8_8_8: GLenum = 0x8035;
pub const UNSIGNED_INT_10_10_10_2: GLenum = 0x8036;
pub const UNSIGNED_BYTE_2_3_3_REV: GLenum = 0x8362;
pub const UNSIGNED_SHORT_5_6_5: GLenum = 0x8363;
pub const UNSIGNED_SHORT_5_6_5_REV: GLenum = 0x8364;
pub const UNSIGNED_SHORT_4_4_4_4_REV: GLenum = 0x8365;
pub const UNSIGNED_SHORT_1_5_5_5_REV: GLenum = 0x8366;
pub const UNSIGNED_INT_8_8_8_8_REV: GLenum = 0x8367;
pub const UNSIGNED_INT_2_10_10_10_REV: GLenum = 0x8368;
pub const MAP_COLOR: GLenum = 0x0D10;
pub const MAP_STENCIL: GLenum = 0x0D11;
pub const INDEX_SHIFT: GLenum = 0x0D12;
pub const INDEX_OFFSET: GLenum = 0x0D13;
pub const RED_SCALE: GLenum = 0x0D14;
pub const RED_BIAS: GLenum = 0x0D15;
pub const ZOOM_X: GLenum = 0x0D16;
pub const ZOOM_Y: GLenum = 0x0D17;
pub const GREEN_SCALE: GLenum = 0x0D18;
pub const GREEN_BIAS: GLenum = 0x0D19;
pub const BLUE_SCALE: GLenum = 0x0D1A;
pub const BLUE_BIAS: GLenum = 0x0D1B;
pub const ALPHA_BIAS: GLenum = 0x0D1D;
pub const DEPTH_SCALE: GLenum = 0x0D1E;
pub const DEPTH_BIAS: GLenum = 0x0D1F;
pub const PIXEL_MAP_I_TO_I: GLenum = 0x0C70;
pub const PIXEL_MAP_S_TO_S: GLenum = 0x0C71;
pub const PIXEL_MAP_I_TO_R: GLenum = 0x0C72;
pub const PIXEL_MAP_I_TO_G: GLenum = 0x0C73;
pub const PIXEL_MAP_I_TO_B: GLenum = 0x0C74;
pub const PIXEL_MAP_I_TO_A: GLenum = 0x0C75;
pub const PIXEL_MAP_R_TO_R: GLenum = 0x0C76;
pub const PIXEL_MAP_G_TO_G: GLenum = 0x0C77;
pub const PIXEL_MAP_B_TO_B: GLenum = 0x0C78;
pub const PIXEL_MAP_A_TO_A: GLenum = 0x0C79;
pub const PIXEL_MAP_I_TO_I_SIZE: GLenum = 0x0CB0;
pub const PIXEL_MAP_S_TO_S_SIZE: GLenum = 0x0CB1;
pub const PIXEL_MAP_I_TO_R_SIZE: GLenum = 0x0CB2;
pub const PIXEL_MAP_I_TO_G_SIZE: GLenum = 0x0CB3;
pub const PIXEL_MAP_I_TO_B_SIZE: GLenum = 0x0CB4;
pub const PIXEL_MAP_I_TO_A_SIZE: GLenum = 0x0CB5;
pub const PIXEL_MAP_R_TO_R_SIZE: GLenum = 0x0CB6;
pub const PIXEL_MAP_G_TO_G_SIZE: GLenum = 0x0CB7;
pub const PIXEL_MAP_B_TO_B_SIZE: GLenum = 0x0CB8;
pub const PIXEL_MAP_A_TO_A_SIZE: GLenum = 0x0CB9;
pub const MAX_PIXEL_MAP_TABLE: GLenum = 0x0D34;
pub const COLOR: GLenum = 0x1800;
pub const ACCUM: GLenum = 0x0100;
pub const LOAD: GLenum = 0x0101;
pub const RETURN: GLenum = 0x0102;
pub const MULT: GLenum = 0x0103;
pub const ACCUM_BUFFER_BIT: GLbitfield = 0x0000_0200;
pub const ACCUM_CLEAR_VALUE: GLenum = 0x0B80;
pub const ACCUM_RED_BITS: GLenum = 0x0D58;
pub const ACCUM_GREEN_BITS: GLenum = 0x0D59;
pub const ACCUM_BLUE_BITS: GLenum = 0x0D5A;
pub const ACCUM_ALPHA_BITS: GLenum = 0x0D5B;
pub const TEXTURE_COMPRESSED_IMAGE_SIZE: GLenum = 0x86A0;
pub const TEXTURE_COMPRESSED: GLenum = 0x86A1;
pub const NUM_COMPRESSED_TEXTURE_FORMATS: GLenum = 0x86A2;
pub const COMPRESSED_TEXTURE_FORMATS: GLenum = 0x86A3;

// Render modes, selection and feedback.
pub const RENDER: GLenum = 0x1C00;
pub const FEEDBACK: GLenum = 0x1C01;
pub const SELECT: GLenum = 0x1C02;
pub const TWO_D: GLenum = 0x0600;
pub const THREE_D: GLenum = 0x0601;
pub const THREE_D_COLOR: GLenum = 0x0602;
pub const THREE_D_COLOR_TEXTURE: GLenum = 0x0603;
pub const FOUR_D_COLOR_TEXTURE: GLenum = 0x0604;
pub const PASS_THROUGH_TOKEN: GLenum = 0x0700;
pub const POINT_TOKEN: GLenum = 0x0701;
pub const LINE_TOKEN: GLenum = 0x0702;
pub const POLYGON_TOKEN: GLenum = 0x0703;
pub const BITMAP_TOKEN: GLenum = 0x0704;
pub const DRAW_PIXEL_TOKEN: GLenum = 0x0705;
pub const COPY_PIXEL_TOKEN: GLenum = 0x0706;
pub const LINE_RESET_TOKEN: GLenum = 0x0707;
pub const FEEDBACK_BUFFER_SIZE: GLenum = 0x0DF1;
pub const FEEDBACK_BUFFER_TYPE: GLenum = 0x0DF2;
pub const SELECTION_BUFFER_SIZE: GLenum = 0x0DF4;
pub const RENDER_MODE: GLenum = 0x0C40;
pub const NAME_STACK_DEPTH: GLenum = 0x0D70;
pub const MAX_NAME_STACK_DEPTH: GLenum = 0x0D37;

// Evaluators.
pub const MAX_EVAL_ORDER: GLenum = 0x0D30;
pub const AUTO_NORMAL: GLenum = 0x0D80;
pub const MAP1_COLOR_4: GLenum = 0x0D90;
pub const MAP1_INDEX: GLenum = 0x0D91;
pub const MAP1_NORMAL: GLenum = 0x0D92;
pub const MAP1_TEXTURE_COORD_1: GLenum = 0x0D93;
pub const MAP1_TEXTURE_COORD_2: GLenum = 0x0D94;
pub const MAP1_TEXTURE_COORD_3: GLenum = 0x0D95;
pub const MAP1_TEXTURE_COORD_4: GLenum = 0x0D96;
pub const MAP1_VERTEX_3: GLenum = 0x0D97;
pub const MAP1_VERTEX_4: GLenum = 0x0D98;
pub const MAP2_COLOR_4: GLenum = 0x0DB0;
pub const MAP2_INDEX: GLenum = 0x0DB1;
pub const MAP2_NORMAL: GLenum = 0x0DB2;
pub const MAP2_TEXTURE_COORD_1: GLenum = 0x0DB3;
pub const MAP2_TEXTURE_COORD_2: GLenum = 0x0DB4;
pub const MAP2_TEXTURE_COORD_3: GLenum = 0x0DB5;
pub const MAP2_TEXTURE_COORD_4: GLenum = 0x0DB6;
pub const MAP2_VERTEX_3: GLenum = 0x0DB7;
pub const MAP2_VERTEX_4: GLenum = 0x0DB8;
pub const MAP1_GRID_DOMAIN: GLenum = 0x0DD0;
pub const MAP1_GRID_SEGMENTS: GLenum = 0x0DD1;
pub const MAP2_GRID_DOMAIN: GLenum = 0x0DD2;
pub const MAP2_GRID_SEGMENTS: GLenum = 0x0DD3;
pub const COEFF: GLenum = 0x0A00;
pub const ORDER: GLenum = 0x0A01;
pub const DOMAIN: GLenum = 0x0A02;

/// `GL_RED_BITS` ... `GL_STENCIL_BITS`: the framebuffer's bit depths.
/// `GL_GREEN_BITS`.
/// `GL_BLUE_BITS`.
/// `GL_ALPHA_BITS`.
/// `GL_DEPTH_BITS`.
/// `GL_STENCIL_BITS`.
pub const STENCIL_BITS: GLenum = 0x0D57;

// Attribute stacks (glPushAttrib/glPushClientAttrib masks and depths).
pub const CURRENT_BIT: GLbitfield = 0x0000_0001;
pub const POINT_BIT: GLbitfield = 0x0000_0002;
pub const LINE_BIT: GLbitfield = 0x0000_0004;
pub const POLYGON_BIT: GLbitfield = 0x0000_0008;
pub const POLYGON_STIPPLE_BIT: GLbitfield = 0x0000_0010;
pub const PIXEL_MODE_BIT: GLbitfield = 0x0000_0020;
pub const LIGHTING_BIT: GLbitfield = 0x0000_0040;
pub const FOG_BIT: GLbitfield = 0x0000_0080;
pub const VIEWPORT_BIT: GLbitfield = 0x0000_0800;
pub const TRANSFORM_BIT: GLbitfield = 0x0000_1000;
pub const ENABLE_BIT: GLbitfield = 0x0000_2000;
pub const HINT_BIT: GLbitfield = 0x0000_8000;
pub const EVAL_BIT: GLbitfield = 0x0001_0000;
pub const LIST_BIT: GLbitfield = 0x0002_0000;
pub const TEXTURE_BIT: GLbitfield = 0x0004_0000;
pub const SCISSOR_BIT: GLbitfield = 0x0008_0000;
pub const MULTISAMPLE_BIT: GLbitfield = 0x2000_0000;
pub const ALL_ATTRIB_BITS: GLbitfield = 0xFFFF_FFFF;
pub const CLIENT_PIXEL_STORE_BIT: GLbitfield = 0x0000_0001;
pub const CLIENT_VERTEX_ARRAY_BIT: GLbitfield = 0x0000_0002;
pub const CLIENT_ALL_ATTRIB_BITS: GLbitfield = 0xFFFF_FFFF;
pub const MAX_ATTRIB_STACK_DEPTH: GLenum = 0x0D35;
pub const MAX_CLIENT_ATTRIB_STACK_DEPTH: GLenum = 0x0D3B;
pub const ATTRIB_STACK_DEPTH: GLenum = 0x0BB0;
pub const CLIENT_ATTRIB_STACK_DEPTH: GLenum = 0x0BB1;

// Buffer mapping.
pub const READ_ONLY: GLenum = 0x88B8;
pub const WRITE_ONLY: GLenum = 0x88B9;
pub const READ_WRITE: GLenum = 0x88BA;
pub const BUFFER_ACCESS: GLenum = 0x88BB;
pub const BUFFER_MAPPED: GLenum = 0x88BC;
pub const BUFFER_MAP_POINTER: GLenum = 0x88BD;

// Occlusion queries.
pub const SAMPLES_PASSED: GLenum = 0x8914;
pub const QUERY_COUNTER_BITS: GLenum = 0x8864;
pub const CURRENT_QUERY: GLenum = 0x8865;
pub const QUERY_RESULT: GLenum = 0x8866;
pub const QUERY_RESULT_AVAILABLE: GLenum = 0x8867;

// Logic ops.
pub const LOGIC_OP_MODE: GLenum = 0x0BF0;
pub const INDEX_LOGIC_OP: GLenum = 0x0BF1;
pub const CLEAR: GLenum = 0x1500;
pub const AND: GLenum = 0x1501;
pub const AND_REVERSE: GLenum = 0x1502;
pub const COPY: GLenum = 0x1503;
pub const AND_INVERTED: GLenum = 0x1504;
pub const NOOP: GLenum = 0x1505;
pub const XOR: GLenum = 0x1506;
pub const OR: GLenum = 0x1507;
pub const NOR: GLenum = 0x1508;
pub const EQUIV: GLenum = 0x1509;
pub const OR_REVERSE: GLenum = 0x150B;
pub const COPY_INVERTED: GLenum = 0x150C;
pub const OR_INVERTED: GLenum = 0x150D;
pub const NAND: GLenum = 0x150E;
pub const SET: GLenum = 0x150F;

// Colour-index state of an RGBA context.
pub const CURRENT_INDEX: GLenum = 0x0B01;
pub const INDEX_WRITEMASK: GLenum = 0x0C21;
pub const INDEX_CLEAR_VALUE: GLenum = 0x0C20;
pub const INDEX_ARRAY_TYPE: GLenum = 0x8085;
pub const INDEX_ARRAY_STRIDE: GLenum = 0x8086;
pub const INDEX_ARRAY_BUFFER_BINDING: GLenum = 0x8899;

// Vertex array state queries.
pub const VERTEX_ARRAY_SIZE: GLenum = 0x807A;
pub const VERTEX_ARRAY_TYPE: GLenum = 0x807B;
pub const VERTEX_ARRAY_STRIDE: GLenum = 0x807C;
pub const NORMAL_ARRAY_TYPE: GLenum = 0x807E;
pub const NORMAL_ARRAY_STRIDE: GLenum = 0x807F;
pub const COLOR_ARRAY_SIZE: GLenum = 0x8081;
pub const COLOR_ARRAY_TYPE: GLenum = 0x8082;
pub const COLOR_ARRAY_STRIDE: GLenum = 0x8083;
pub const TEXTURE_COORD_ARRAY_SIZE: GLenum = 0x8088;
pub const TEXTURE_COORD_ARRAY_TYPE: GLenum = 0x8089;
pub const TEXTURE_COORD_ARRAY_STRIDE: GLenum = 0x808A;
pub const SECONDARY_COLOR_ARRAY_SIZE: GLenum = 0x845A;
pub const SECONDARY_COLOR_ARRAY_TYPE: GLenum = 0x845B;
pub const SECONDARY_COLOR_ARRAY_STRIDE: GLenum = 0x845C;
pub const FOG_COORD_ARRAY_TYPE: GLenum = 0x8454;
pub const FOG_COORD_ARRAY_STRIDE: GLenum = 0x8455;
pub const VERTEX_ARRAY_BUFFER_BINDING: GLenum = 0x8896;
pub const NORMAL_ARRAY_BUFFER_BINDING: GLenum = 0x8897;
pub const COLOR_ARRAY_BUFFER_BINDING: GLenum = 0x8898;
pub const TEXTURE_COORD_ARRAY_BUFFER_BINDING: GLenum = 0x889A;
pub const SECONDARY_COLOR_ARRAY_BUFFER_BINDING: GLenum = 0x889C;
pub const FOG_COORD_ARRAY_BUFFER_BINDING: GLenum = 0x889D;

// glInterleavedArrays formats.
pub const V2F: GLenum = 0x2A20;
pub const V3F: GLenum = 0x2A21;
pub const C4UB_V2F: GLenum = 0x2A22;
pub const C4UB_V3F: GLenum = 0x2A23;
pub const C3F_V3F: GLenum = 0x2A24;
pub const N3F_V3F: GLenum = 0x2A25;
pub const C4F_N3F_V3F: GLenum = 0x2A26;
pub const T2F_V3F: GLenum = 0x2A27;
pub const T4F_V4F: GLenum = 0x2A28;
pub const T2F_C4UB_V3F: GLenum = 0x2A29;
pub const T2F_C3F_V3F: GLenum = 0x2A2A;
pub const T2F_N3F_V3F: GLenum = 0x2A2B;
pub const T2F_C4F_N3F_V3F: GLenum = 0x2A2C;
pub const T4F_C4F_N3F_V4F: GLenum = 0x2A2D;
pub const RGBA_FLOAT_MODE_ARB: GLenum = 0x8820;
pub const CLAMP_VERTEX_COLOR: GLenum = 0x891A;
pub const CLAMP_FRAGMENT_COLOR: GLenum = 0x891B;
pub const CLAMP_READ_COLOR: GLenum = 0x891C;
pub const FIXED_ONLY: GLenum = 0x891D;

// GL_ARB_vertex_program / GL_ARB_fragment_program.
pub const VERTEX_PROGRAM_ARB: GLenum = 0x8620;
pub const FRAGMENT_PROGRAM_ARB: GLenum = 0x8804;
pub const PROGRAM_FORMAT_ASCII_ARB: GLenum = 0x8875;
pub const PROGRAM_LENGTH_ARB: GLenum = 0x8627;
pub const PROGRAM_STRING_ARB: GLenum = 0x8628;
pub const PROGRAM_ERROR_POSITION_ARB: GLenum = 0x864B;
pub const PROGRAM_ERROR_STRING_ARB: GLenum = 0x8874;
pub const PROGRAM_FORMAT_ARB: GLenum = 0x8876;
pub const PROGRAM_BINDING_ARB: GLenum = 0x8677;
pub const PROGRAM_INSTRUCTIONS_ARB: GLenum = 0x88A0;
pub const MAX_PROGRAM_INSTRUCTIONS_ARB: GLenum = 0x88A1;
pub const PROGRAM_NATIVE_INSTRUCTIONS_ARB: GLenum = 0x88A2;
pub const MAX_PROGRAM_NATIVE_INSTRUCTIONS_ARB: GLenum = 0x88A3;
pub const PROGRAM_TEMPORARIES_ARB: GLenum = 0x88A4;
pub const MAX_PROGRAM_TEMPORARIES_ARB: GLenum = 0x88A5;
pub const PROGRAM_NATIVE_TEMPORARIES_ARB: GLenum = 0x88A6;
pub const MAX_PROGRAM_NATIVE_TEMPORARIES_ARB: GLenum = 0x88A7;
pub const PROGRAM_PARAMETERS_ARB: GLenum = 0x88A8;
pub const MAX_PROGRAM_PARAMETERS_ARB: GLenum = 0x88A9;
pub const PROGRAM_NATIVE_PARAMETERS_ARB: GLenum = 0x88AA;
pub const MAX_PROGRAM_NATIVE_PARAMETERS_ARB: GLenum = 0x88AB;
pub const PROGRAM_ATTRIBS_ARB: GLenum = 0x88AC;
pub const MAX_PROGRAM_ATTRIBS_ARB: GLenum = 0x88AD;
pub const PROGRAM_NATIVE_ATTRIBS_ARB: GLenum = 0x88AE;
pub const MAX_PROGRAM_NATIVE_ATTRIBS_ARB: GLenum = 0x88AF;
pub const PROGRAM_ADDRESS_REGISTERS_ARB: GLenum = 0x88B0;
pub const MAX_PROGRAM_ADDRESS_REGISTERS_ARB: GLenum = 0x88B1;
pub const PROGRAM_NATIVE_ADDRESS_REGISTERS_ARB: GLenum = 0x88B2;
pub const MAX_PROGRAM_NATIVE_ADDRESS_REGISTERS_ARB: GLenum = 0x88B3;
pub const MAX_PROGRAM_LOCAL_PARAMETERS_ARB: GLenum = 0x88B4;
pub const MAX_PROGRAM_ENV_PARAMETERS_ARB: GLenum = 0x88B5;
pub const PROGRAM_UNDER_NATIVE_LIMITS_ARB: GLenum = 0x88B6;
pub const MAX_PROGRAM_MATRICES_ARB: GLenum = 0x862F;
pub const PROGRAM_ALU_INSTRUCTIONS_ARB: GLenum = 0x8805;
pub const PROGRAM_TEX_INSTRUCTIONS_ARB: GLenum = 0x8806;
pub const PROGRAM_TEX_INDIRECTIONS_ARB: GLenum = 0x8807;
pub const PROGRAM_NATIVE_ALU_INSTRUCTIONS_ARB: GLenum = 0x8808;
pub const PROGRAM_NATIVE_TEX_INSTRUCTIONS_ARB: GLenum = 0x8809;
pub const PROGRAM_NATIVE_TEX_INDIRECTIONS_ARB: GLenum = 0x880A;
pub const MAX_PROGRAM_ALU_INSTRUCTIONS_ARB: GLenum = 0x880B;
pub const MAX_PROGRAM_TEX_INSTRUCTIONS_ARB: GLenum = 0x880C;
pub const MAX_PROGRAM_TEX_INDIRECTIONS_ARB: GLenum = 0x880D;
pub const MAX_PROGRAM_NATIVE_ALU_INSTRUCTIONS_ARB: GLenum = 0x880E;
pub const MAX_PROGRAM_NATIVE_TEX_INSTRUCTIONS_ARB: GLenum = 0x880F;
pub const MAX_PROGRAM_NATIVE_TEX_INDIRECTIONS_ARB: GLenum = 0x8810;
pub const MATRIX0_ARB: GLenum = 0x88C0;
pub const CURRENT_MATRIX_ARB: GLenum = 0x8641;
pub const TRANSPOSE_CURRENT_MATRIX_ARB: GLenum = 0x88B7;
pub const CURRENT_MATRIX_STACK_DEPTH_ARB: GLenum = 0x8640;
pub const MAX_PROGRAM_MATRIX_STACK_DEPTH_ARB: GLenum = 0x862E;
