//! piglit's `.shader_test` format, parsed into plain data.
//!
//! The reference is shader_runner (`tests/shaders/shader_runner.c`) and the parsers it calls
//! (`tests/util/parser_utils.c`, `piglit-vbo.cpp`). What it defines, and this module follows:
//! - Lines before the first section are ignored. A section header is a line that *starts*
//!   with `[`; an unknown header fails the test. Everything after `[test]` is the test script.
//! - `[require]` lines are checked in order; lines that match no requirement are ignored (some
//!   tests put C comments there). Version lines allow trailing whitespace only.
//! - Shader sections run to the next header; several of one stage are separate shader objects
//!   linked into one program. Stages GL 2.1 lacks (geometry, tessellation, compute, SPIR-V,
//!   ARB assembly programs) are recorded so the runner can skip with the reason, as
//!   shader_runner does when the extension is missing.
//! - `[vertex data]` is a table: a header of `name[index]/gltype/glsltype[/column]` columns,
//!   then rows of numbers; `#` starts a comment.
//! - `[test]` commands, matched with the same prefixes and in the same order as shader_runner
//!   (which matters: `clear color` before `clear`, `probe rgba` before `probe rgb`).
//!
//! Where shader_runner silently reads too few numbers (leaving uninitialised values), this
//! parser reports an error with the line instead: a malformed test fails either way, but here
//! the message says why. Parsing never panics; errors are [`ParseError`]s.

use std::fmt;

use tessera_engine::gl::{self, GLenum};

use super::scan::Cursor;

/// GL enumerants shader_runner accepts that GL 2.1 (and so `tessera_engine::gl`) lacks; the
/// engine rejects them like any unknown enum, and the runner reports that.
mod gl_extra {
    use tessera_engine::gl::GLenum;
    pub const DEPTH_CLAMP: GLenum = 0x864F;
    pub const SAMPLE_ALPHA_TO_ONE: GLenum = 0x809F;
    pub const TEXTURE_1D_ARRAY: GLenum = 0x8C18;
    pub const TEXTURE_2D_ARRAY: GLenum = 0x8C1A;
    pub const TEXTURE_CUBE_MAP_ARRAY: GLenum = 0x9009;
    pub const TEXTURE_SWIZZLE_R: GLenum = 0x8E42;
    pub const HALF_FLOAT: GLenum = 0x140B;
    pub const LINES_ADJACENCY: GLenum = 0x000A;
    pub const LINE_STRIP_ADJACENCY: GLenum = 0x000B;
    pub const TRIANGLES_ADJACENCY: GLenum = 0x000C;
    pub const TRIANGLE_STRIP_ADJACENCY: GLenum = 0x000D;
    pub const PATCHES: GLenum = 0x000E;
}

/// A parse error: 1-based line number and message.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParseError {
    /// 1-based line in the file.
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "line {}: {}", self.line, self.message)
    }
}

fn err<T>(line: usize, message: impl Into<String>) -> Result<T, ParseError> {
    Err(ParseError {
        line,
        message: message.into(),
    })
}

/// A value with the 1-based line it came from.
#[derive(Clone, Debug, PartialEq)]
pub struct Located<T> {
    /// 1-based line in the file.
    pub line: usize,
    /// The value.
    pub item: T,
}

/// A comparison in `[require]` (`GL_MAX_VARYING_COMPONENTS >= 16`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Comparison {
    /// `==`
    Eq,
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`; also what piglit's parser makes of `!=` (`parse_comparison_op` maps it so).
    Gt,
    /// `>=`
    Ge,
}

impl Comparison {
    /// Whether `actual <op> required` holds (shader_runner's `compare(ref, value, op)`).
    pub fn holds(self, actual: i64, required: i64) -> bool {
        match self {
            Comparison::Eq => actual == required,
            Comparison::Lt => actual < required,
            Comparison::Le => actual <= required,
            Comparison::Gt => actual > required,
            Comparison::Ge => actual >= required,
        }
    }

    /// The operator as written.
    pub fn as_str(self) -> &'static str {
        match self {
            Comparison::Eq => "==",
            Comparison::Lt => "<",
            Comparison::Le => "<=",
            Comparison::Gt => ">",
            Comparison::Ge => ">=",
        }
    }

    fn parse(c: &mut Cursor) -> Option<Self> {
        for (lit, op) in [
            ("==", Comparison::Eq),
            // piglit's parse_comparison_op returns `greater` for `!=`; tests rely on what it
            // does, not on what it says.
            ("!=", Comparison::Gt),
            ("<=", Comparison::Le),
            ("<", Comparison::Lt),
            (">=", Comparison::Ge),
            (">", Comparison::Gt),
        ] {
            if c.literal(lit) {
                return Some(op);
            }
        }
        None
    }
}

/// `GL >= 2.1` or `GLSL >= 1.20` (with optional `ES`, `CORE`, `COMPAT`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct VersionReq {
    /// The comparison.
    pub cmp: Comparison,
    /// GL versions as 10 * major + minor (21), GLSL versions as 100 * major + minor (120).
    pub num: u32,
    /// `ES`: an OpenGL ES version.
    pub es: bool,
    /// `CORE`: a core profile is wanted.
    pub core: bool,
}

/// One `[require]` line that shader_runner checks.
#[derive(Clone, Debug, PartialEq)]
pub enum Requirement {
    /// `GLSL >= x.yz`.
    Glsl(VersionReq),
    /// `GL >= x.y`.
    Gl(VersionReq),
    /// A limit queried with `glGetIntegerv`: one of shader_runner's named limits
    /// (`GL_MAX_VARYING_COMPONENTS >= 16`) or the general form `INT GL_xxx >= n`.
    Limit {
        /// The enumerant's name as written.
        name: String,
        /// The comparison.
        cmp: Comparison,
        /// The required value.
        value: i64,
    },
    /// `GL_ARB_foo` (`present`) or `!GL_ARB_foo`.
    Extension {
        /// The extension name.
        name: String,
        /// False for `!GL_...`: the extension must be absent.
        present: bool,
    },
    /// `rlimit N`: the address-space limit in bytes.
    Rlimit(u64),
    /// `SSO ENABLED` or `SEPARABLE PROGRAM ENABLED` (the directive as written): separate
    /// shader objects, core in GL 4.1, else `GL_ARB_separate_shader_objects`.
    SeparateShaderObjects(&'static str),
    /// A line shader_runner rejects (FAIL) when it reaches it, with its message: a bad
    /// `INT` line, a limit without a comparison, `GLSL` with other than `>=`, a bad `rlimit`,
    /// an unknown `SPIRV` word. Kept in file order, since a skip on an earlier line wins.
    Malformed(String),
}

/// The `[require]` section.
#[derive(Clone, Debug, PartialEq)]
pub struct Require {
    /// The requirements, in file order.
    pub items: Vec<Located<Requirement>>,
    /// The window (framebuffer) size: `SIZE w h`, default 250x250.
    pub window: [u32; 2],
    /// `depthbuffer`: the framebuffer has a depth buffer (shader_runner's `-fbo` mode creates
    /// one only on request).
    pub depth_buffer: bool,
    /// `SPIRV YES` / `SPIRV ONLY`: SPIR-V replaces GLSL (piglit runs shader_runner without
    /// `-glsl`), which needs `GL_ARB_gl_spirv`. shader_runner finds that out at the first
    /// SPIR-V section, after every requirement line: [`crate::check_requirements`] checks it
    /// last.
    pub spirv: bool,
}

impl Require {
    /// The last `GLSL >=` requirement: the version shader_runner puts in `#version` lines.
    pub fn glsl_version(&self) -> Option<VersionReq> {
        self.items.iter().rev().find_map(|r| match r.item {
            Requirement::Glsl(v) => Some(v),
            _ => None,
        })
    }
}

/// The shader stages of GL 2.1.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// `[vertex shader]` and `[vertex shader passthrough]`.
    Vertex,
    /// `[fragment shader]`.
    Fragment,
}

/// One shader section.
#[derive(Clone, Debug, PartialEq)]
pub struct Shader {
    /// The stage.
    pub stage: Stage,
    /// The source text, or `None` for `[vertex shader passthrough]`.
    pub source: Option<String>,
    /// Line of the section header.
    pub line: usize,
}

/// An ARB assembly program section.
#[derive(Clone, Debug, PartialEq)]
pub struct ArbProgram {
    /// `GL_VERTEX_PROGRAM_ARB` or `GL_FRAGMENT_PROGRAM_ARB`.
    pub target: GLenum,
    /// The program string: the section's text.
    pub source: String,
    /// Line of the section header.
    pub line: usize,
}

impl ArbProgram {
    /// The extension the section needs, and its section name.
    pub fn requirement(&self) -> (&'static str, &'static str) {
        if self.target == gl::VERTEX_PROGRAM_ARB {
            ("GL_ARB_vertex_program", "vertex program")
        } else {
            ("GL_ARB_fragment_program", "fragment program")
        }
    }
}

/// GL data type of a `[vertex data]` column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DataType {
    /// `byte`
    Byte,
    /// `ubyte`
    UnsignedByte,
    /// `short`
    Short,
    /// `ushort`
    UnsignedShort,
    /// `int`
    Int,
    /// `uint`
    UnsignedInt,
    /// `half`
    Half,
    /// `float`
    Float,
    /// `double`
    Double,
}

impl DataType {
    fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "byte" => DataType::Byte,
            "ubyte" => DataType::UnsignedByte,
            "short" => DataType::Short,
            "ushort" => DataType::UnsignedShort,
            "int" => DataType::Int,
            "uint" => DataType::UnsignedInt,
            "half" => DataType::Half,
            "float" => DataType::Float,
            "double" => DataType::Double,
            _ => return None,
        })
    }

    /// Size of one value in bytes.
    pub fn size(self) -> usize {
        match self {
            DataType::Byte | DataType::UnsignedByte => 1,
            DataType::Short | DataType::UnsignedShort | DataType::Half => 2,
            DataType::Int | DataType::UnsignedInt | DataType::Float => 4,
            DataType::Double => 8,
        }
    }

    /// The GL enumerant.
    pub fn to_gl(self) -> GLenum {
        match self {
            DataType::Byte => gl::BYTE,
            DataType::UnsignedByte => gl::UNSIGNED_BYTE,
            DataType::Short => gl::SHORT,
            DataType::UnsignedShort => gl::UNSIGNED_SHORT,
            DataType::Int => gl::INT,
            DataType::UnsignedInt => gl::UNSIGNED_INT,
            DataType::Half => gl_extra::HALF_FLOAT,
            DataType::Float => gl::FLOAT,
            DataType::Double => gl::DOUBLE,
        }
    }

    /// The GLSL base type a column of this type feeds when the header gives only a count
    /// (piglit-vbo.cpp's table).
    fn default_base(self) -> BaseType {
        match self {
            DataType::Byte | DataType::Short | DataType::Int => BaseType::Int,
            DataType::UnsignedByte | DataType::UnsignedShort | DataType::UnsignedInt => {
                BaseType::Uint
            }
            DataType::Half | DataType::Float => BaseType::Float,
            DataType::Double => BaseType::Double,
        }
    }
}

/// GLSL base type of a vertex attribute.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BaseType {
    /// `float`, `vecN`, `matN`: `glVertexAttribPointer`.
    Float,
    /// `int`, `ivecN`: `glVertexAttribIPointer` (GL 3.0).
    Int,
    /// `uint`, `uvecN`: `glVertexAttribIPointer` (GL 3.0).
    Uint,
    /// `double`, `dvecN`: `glVertexAttribLPointer` (GL 4.1).
    Double,
}

/// One column of `[vertex data]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Column {
    /// The attribute name, or a decimal location.
    pub name: String,
    /// `name[i]`: the array element (0 otherwise).
    pub array_index: u32,
    /// The GL type of the values.
    pub data_type: DataType,
    /// The GLSL base type.
    pub base: BaseType,
    /// Components (1-4).
    pub components: u32,
    /// Matrix columns of the attribute's type (1 for vectors).
    pub matrix_columns: u32,
    /// Which matrix column this is.
    pub matrix_column: u32,
}

/// The `[vertex data]` section, packed as piglit packs it: interleaved rows of tightly
/// packed values, ready for one buffer object.
#[derive(Clone, Debug, PartialEq)]
pub struct VertexData {
    /// The columns.
    pub columns: Vec<Column>,
    /// Bytes per row.
    pub stride: usize,
    /// `rows * stride` bytes.
    pub bytes: Vec<u8>,
    /// Number of rows.
    pub rows: usize,
}

/// Texture target of `texparameter` (`parse_tex_target`'s names).
fn tex_target(word: &str) -> Option<GLenum> {
    Some(match word {
        "1D" => gl::TEXTURE_1D,
        "2D" => gl::TEXTURE_2D,
        "3D" => gl::TEXTURE_3D,
        "Rect" => gl::TEXTURE_RECTANGLE,
        "Cube" => gl::TEXTURE_CUBE_MAP,
        "1DArray" => gl_extra::TEXTURE_1D_ARRAY,
        "2DArray" => gl_extra::TEXTURE_2D_ARRAY,
        "CubeArray" => gl_extra::TEXTURE_CUBE_MAP_ARRAY,
        _ => return None,
    })
}

/// How a `draw rect` command gives its rectangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RectSpace {
    /// `draw rect x y w h`: normalised device coordinates (the vertices as given).
    Ndc,
    /// `draw rect ortho x y w h`: window pixels, converted to NDC with the window size.
    Window,
}

/// A `draw rect` command: piglit_draw_rect's triangle strip.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DrawRect {
    /// `[x, y, w, h]`.
    pub rect: [f32; 4],
    /// The coordinate space of `rect`.
    pub space: RectSpace,
    /// `draw rect tex`: texture coordinates `[tx, ty, tw, th]`.
    pub tex: Option<[f32; 4]>,
}

/// What a probe reads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ProbeRegion {
    /// `probe rgb x y ...`: one pixel (coordinates truncated from floats, as the C cast does).
    Pixel {
        /// x
        x: i32,
        /// y
        y: i32,
    },
    /// `relative probe rgb (fx, fy) ...`: a pixel given as a fraction of the window.
    RelativePixel {
        /// x fraction
        x: f32,
        /// y fraction
        y: f32,
    },
    /// `probe rect rgba (x, y, w, h) ...`.
    Rect {
        /// `[x, y, w, h]`
        rect: [i32; 4],
    },
    /// `relative probe rect rgb (fx, fy, fw, fh) ...`.
    RelativeRect {
        /// `[x, y, w, h]` as window fractions.
        rect: [f32; 4],
    },
    /// `probe all rgb ...`.
    All,
}

/// A colour probe.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Probe {
    /// The pixels.
    pub region: ProbeRegion,
    /// 3 (`rgb`) or 4 (`rgba`) components compared.
    pub components: usize,
    /// Expected colour (alpha unused for `rgb`).
    pub expected: [f32; 4],
    /// `probe warn ...`: a mismatch is a warning, not a failure.
    pub warn: bool,
}

/// Values of a `uniform` command.
#[derive(Clone, Debug, PartialEq)]
pub enum UniformValue {
    /// `float`, `vec2`-`vec4`.
    Float(Vec<f32>),
    /// `int`, `ivec2`-`ivec4`.
    Int(Vec<i32>),
    /// `matCxR` (column-major values, as `glUniformMatrix*fv` with `transpose = false`).
    Matrix {
        /// Columns.
        cols: usize,
        /// Rows.
        rows: usize,
        /// `cols * rows` values.
        values: Vec<f32>,
    },
    /// A type that needs something GL 2.1 lacks (`uint`, `double`, `int64_t`, `handle`, ...);
    /// shader_runner skips the test when it reaches the command. The string names the need.
    NeedsExtension(&'static str),
}

/// The uniform a `uniform` command sets.
#[derive(Clone, Debug, PartialEq)]
pub enum UniformTarget {
    /// By name (`color`, `m[2]`, `s.f`).
    Name(String),
    /// By location (a name starting with a digit is a location in shader_runner).
    Location(i32),
}

/// A `uniform <type> <name> <values>` command.
#[derive(Clone, Debug, PartialEq)]
pub struct UniformSet {
    /// The type as written (`vec4`, `mat2x3`), for messages.
    pub type_name: String,
    /// The uniform.
    pub target: UniformTarget,
    /// The values.
    pub value: UniformValue,
}

/// The textures shader_runner's `texture` commands create (piglit-util-gl.c generators).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TextureSpec {
    /// `texture rgbw N (w, h) [format]`: `piglit_rgbw_texture`, quadrants red, green, blue,
    /// white; one level, nearest filtering, clamp to edge.
    Rgbw {
        /// Width.
        width: i32,
        /// Height.
        height: i32,
        /// Internal format (`GL_RGBA` unless given).
        internal_format: GLenum,
    },
    /// `texture rgbw 1D N`: 4 texels red, green, blue, white.
    Rgbw1D,
    /// `texture rgbw 3D N`: 2x2x2 texels.
    Rgbw3D,
    /// `texture miptree N`: 8x8 with 4 levels of solid red, green, blue, white.
    Miptree,
    /// `texture checkerboard N level (w, h) (black) (white)`: `piglit_checkerboard_texture`
    /// with squares of w/2 x h/2, nearest filtering, clamp to a red border.
    Checkerboard {
        /// Mipmap level written.
        level: i32,
        /// Width.
        width: i32,
        /// Height.
        height: i32,
        /// "black" squares (bottom left and top right).
        black: [f32; 4],
        /// "white" squares.
        white: [f32; 4],
    },
    /// `texture shadow1D N (w)`, `shadow2D N (w, h)`, `shadowRect N (w, h)`:
    /// `piglit_depth_texture`, depth `x / (w - 1)`, compare mode `GL_COMPARE_R_TO_TEXTURE`
    /// with `GL_GREATER`.
    Shadow {
        /// `GL_TEXTURE_1D`, `_2D` or `_RECTANGLE`.
        target: GLenum,
        /// Width.
        width: i32,
        /// Height (1 for 1D).
        height: i32,
    },
}

/// A `texparameter <target> <name> <value>` command.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TexParam {
    /// An integer/enum parameter (`compare_func`, `depth_mode`, filters, wraps, levels).
    Int(GLenum, i32),
    /// `lod_bias`.
    Float(GLenum, f32),
    /// `border_color`.
    Color([f32; 4]),
}

/// Values of a `light` command (`float` or `int` form).
#[derive(Clone, Debug, PartialEq)]
pub enum LightValues {
    /// `light N GL_X float ...`.
    Float(Vec<f32>),
    /// `light N GL_X int ...`.
    Int(Vec<i32>),
}

/// One `[test]` command.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// `clear color r g b a` (also adds the colour buffer to what `clear` clears).
    ClearColor([f32; 4]),
    /// `clear depth d` (also adds the depth buffer to what `clear` clears).
    ClearDepth(f32),
    /// `clear`: `glClear` of the buffers named by earlier `clear color` / `clear depth`.
    Clear,
    /// `tessera-test-abort`, accepted only when the environment has `TESSERA_TEST_ABORT=1`:
    /// aborts the process, so the supervisor's tests can crash a worker on purpose.
    TestAbort,
    /// `draw rect ...`.
    DrawRect(DrawRect),
    /// `draw arrays MODE first count` with the `[vertex data]` arrays.
    DrawArrays {
        /// The primitive mode.
        mode: GLenum,
        /// First vertex.
        first: i32,
        /// Vertex count.
        count: i32,
    },
    /// `ortho` (window coordinates, `None`) or `ortho l r b t`.
    Ortho(Option<[f32; 4]>),
    /// `frustum l r b t n f`.
    Frustum([f32; 6]),
    /// `uniform ...`.
    Uniform(UniformSet),
    /// `probe ...` / `relative probe ...`.
    Probe(Probe),
    /// `probe depth x y d`.
    ProbeDepth {
        /// x
        x: i32,
        /// y
        y: i32,
        /// expected depth
        expected: f32,
    },
    /// `tolerance r g b a`: the probe tolerance (default 0.01).
    Tolerance([f32; 4]),
    /// `texture ... N ...`: create a texture on unit N.
    Texture {
        /// Texture unit.
        unit: u32,
        /// What to create.
        spec: TextureSpec,
    },
    /// `texparameter ...` on the texture bound to the active unit.
    TexParameter {
        /// Texture target.
        target: GLenum,
        /// The parameter.
        param: TexParam,
    },
    /// `enable GL_X`.
    Enable(GLenum),
    /// `disable GL_X`.
    Disable(GLenum),
    /// `clip plane i a b c d`.
    ClipPlane {
        /// Plane index.
        plane: i32,
        /// Equation.
        equation: [f64; 4],
    },
    /// `shade model smooth|flat`.
    ShadeModel(GLenum),
    /// `light i GL_X float|int ...`.
    Light {
        /// Light index.
        light: i32,
        /// Parameter.
        pname: GLenum,
        /// Values.
        values: LightValues,
    },
    /// `parameter local_vp|env_vp|local_fp|env_fp N (x, y, z, w)`: an ARB program
    /// parameter (`glProgramLocalParameter4fvARB` / `glProgramEnvParameter4fvARB`).
    Parameter {
        /// `GL_VERTEX_PROGRAM_ARB` or `GL_FRAGMENT_PROGRAM_ARB`.
        target: GLenum,
        /// Environment (true) or local parameter.
        env: bool,
        /// Parameter index.
        index: u32,
        /// The value.
        value: [f32; 4],
    },
    /// `color r g b a`: the current colour (`glColor4fv`).
    Color([f32; 4]),
    /// `texcoord unit (s, t, r, q)`: `glMultiTexCoord4fv`.
    TexCoord {
        /// Texture unit.
        unit: u32,
        /// Coordinates.
        coords: [f32; 4],
    },
    /// `hint GL_TARGET GL_MODE`.
    Hint {
        /// Target.
        target: GLenum,
        /// Mode.
        mode: GLenum,
    },
    /// `depthfunc GL_X`.
    DepthFunc(GLenum),
    /// `polygon mode GL_FACE GL_MODE`: `glPolygonMode`.
    PolygonMode {
        /// `GL_FRONT`, `GL_BACK` or `GL_FRONT_AND_BACK`.
        face: GLenum,
        /// `GL_POINT`, `GL_LINE` or `GL_FILL`.
        mode: GLenum,
    },
    /// `line width w`: `glLineWidth`.
    LineWidth(f32),
    /// `point size s`: `glPointSize`.
    PointSize(f32),
    /// `link success`: the program must have linked.
    LinkSuccess,
    /// `link error`: the program must have failed to link.
    LinkError,
}

/// A parsed `.shader_test` file.
#[derive(Clone, Debug, PartialEq)]
pub struct ShaderTest {
    /// `[require]`.
    pub require: Require,
    /// Shader sections of GL 2.1 stages, in file order.
    pub shaders: Vec<Shader>,
    /// `[vertex program]` / `[fragment program]` sections (ARB assembly), in file order.
    pub programs: Vec<ArbProgram>,
    /// The first section of a stage GL 2.1 lacks (`geometry shader`, `vertex program`, ...);
    /// the sections after it and `[test]` are not read, as shader_runner skips there
    /// ([`stage_requirement`]).
    pub unsupported_stage: Option<Located<String>>,
    /// `[vertex data]`.
    pub vertex_data: Option<Located<VertexData>>,
    /// `[test]` commands.
    pub commands: Vec<Located<Command>>,
    /// What shader_runner tolerates but a careful author would fix (text after a command's
    /// values, a uniform given fewer values than its type has), for the test's log.
    pub notes: Vec<Located<String>>,
}

impl ShaderTest {
    /// The GLSL version the shaders are compiled with, as 110, 120, ...: the last `GLSL >=`
    /// requirement, 110 (GLSL's default) without one.
    pub fn glsl_version_num(&self) -> u32 {
        self.require.glsl_version().map_or(110, |v| v.num)
    }

    /// Whether `[test]` expects the program to fail to link (`link error`).
    pub fn expects_link_error(&self) -> bool {
        self.commands
            .iter()
            .any(|c| matches!(c.item, Command::LinkError))
    }
}

/// Sections of a file, before their contents are interpreted.
struct Section<'a> {
    name: &'a str,
    header_line: usize,
    /// `(line number, text)` of each line of the body.
    body: Vec<(usize, &'a str)>,
}

/// Splits the file into sections. Stops at `[test]`: everything after it is its body.
fn sections(text: &str) -> Vec<Section<'_>> {
    let mut out: Vec<Section> = Vec::new();
    for (i, raw) in text.split('\n').enumerate() {
        let line = raw.strip_suffix('\r').unwrap_or(raw);
        let in_test = out.last().is_some_and(|s| s.name == "test");
        if !in_test && line.starts_with('[') {
            let name = match line.find(']') {
                Some(end) => &line[1..end],
                None => &line[1..],
            };
            out.push(Section {
                name,
                header_line: i + 1,
                body: Vec::new(),
            });
        } else if let Some(s) = out.last_mut() {
            s.body.push((i + 1, line));
        }
    }
    out
}

/// Parses only the `[require]` section, as shader_runner does before anything else: a test
/// whose requirements are unmet is skipped even if the rest of the file is malformed.
pub fn parse_require(text: &str) -> Result<Require, ParseError> {
    let secs = sections(text);
    let Some(sec) = secs.iter().find(|s| s.name == "require") else {
        return err(1, "[require] section missing");
    };
    require_section(sec)
}

fn require_section(sec: &Section) -> Result<Require, ParseError> {
    let mut req = Require {
        items: Vec::new(),
        window: [250, 250],
        depth_buffer: false,
        spirv: false,
    };
    // parse_required_config's pre-scan: the last `GLSL >=` line and whether a `GL` line
    // asks for a version at least (`>=`, `>`, `==`; the ones that choose the context).
    let mut last_glsl_es = None;
    let mut found_gl = false;
    for &(line, text) in &sec.body {
        // Errors in the pre-scan (GL/GLSL version syntax, SIZE) come before any requirement
        // is checked and are returned at once; errors process_requirement finds become
        // `Malformed` items, since there a skip on an earlier line wins.
        let item = match requirement(line, text, &mut req)? {
            Some(item) => item,
            None => continue,
        };
        match &item {
            Requirement::Glsl(v) => last_glsl_es = Some(v.es),
            Requirement::Gl(v) => {
                found_gl |= matches!(v.cmp, Comparison::Ge | Comparison::Gt | Comparison::Eq)
            }
            _ => {}
        }
        req.items.push(Located { line, item });
    }
    if last_glsl_es == Some(true) && !found_gl {
        // parse_required_config: the GLSL ES version cannot choose an ES context alone.
        return err(
            sec.header_line,
            "The test specifies a requirement for GLSL ES, but specifies no GL requirement",
        );
    }
    Ok(req)
}

/// One `[require]` line, read in the order of shader_runner's `process_requirement`: `INT`,
/// the named limits, `GL_` (an extension), `!GL_`, `GLSL`, `GL`, `rlimit`, `SSO ENABLED`,
/// `SEPARABLE PROGRAM ENABLED`, `SPIRV`; then the pre-scan's `SIZE` and `depthbuffer`, which
/// set `req` and give `None`. Every other line is ignored, as shader_runner ignores it:
/// comments, and extension names without `GL_` (`ARB_vertex_program` in the ARB assembly
/// tests: the skip there comes from the `[vertex program]` section, see
/// [`crate::stage_skip`]).
fn requirement(
    line: usize,
    text: &str,
    req: &mut Require,
) -> Result<Option<Requirement>, ParseError> {
    let malformed = |m: String| Ok(Some(Requirement::Malformed(m)));
    let mut c = Cursor::new(text);
    if c.literal("INT ") {
        // parse_enum_gl, parse_comparison_op and parse_int, each REQUIREd (a failure is FAIL).
        let at = c.rest().trim();
        let Some(name) = c.word().filter(|w| w.starts_with("GL_")) else {
            return malformed(format!("Invalid comparison enum at: {at}"));
        };
        let Some(cmp) = Comparison::parse(&mut c) else {
            return malformed(format!(
                "Invalid comparison operation at: {}",
                c.rest().trim()
            ));
        };
        let Some(value) = c.int() else {
            return malformed(format!("Invalid comparison value at: {}", c.rest().trim()));
        };
        return Ok(Some(Requirement::Limit {
            name: name.to_string(),
            cmp,
            value: i64::from(value),
        }));
    }
    // getint_limits is matched with parse_str, a prefix match, before the `GL_` extension
    // test: `GL_MAX_VARYING_COMPONENTS >= 16` is a limit, `GL_MAX_CLIP_PLANES >= 8` (not in the
    // table) an extension named `GL_MAX_CLIP_PLANES`, which no driver has.
    if let Some(name) = NAMED_LIMITS.iter().find(|n| Cursor::new(text).literal(n)) {
        c.literal(name);
        let Some(cmp) = Comparison::parse(&mut c) else {
            return malformed(format!(
                "Invalid comparison operation at: {}",
                c.rest().trim()
            ));
        };
        // The value is read with atoi: digits after optional whitespace and sign, else 0.
        let value = c.scanf_int().map(i64::from).unwrap_or(0);
        return Ok(Some(Requirement::Limit {
            name: name.to_string(),
            cmp,
            value,
        }));
    }
    if Cursor::new(text).literal("GL_") {
        let name = c.word().unwrap_or("");
        return Ok(Some(Requirement::Extension {
            name: name.to_string(),
            present: true,
        }));
    }
    // `!` is consumed even when no `GL_` follows (the `else if` chain goes on with the rest
    // of the line), and whitespace may separate it from the name (parse_str skips it).
    if c.literal("!") && peek(&c, "GL_") {
        let name = c.word().unwrap_or("");
        return Ok(Some(Requirement::Extension {
            name: name.to_string(),
            present: false,
        }));
    }
    if c.literal("GLSL") {
        let v = version(line, &mut c, 100)?;
        if v.cmp != Comparison::Ge {
            // shader_runner inserts `#version` from this line, so only `>=` makes sense.
            return malformed("Unsupported GLSL version comparison".into());
        }
        return Ok(Some(Requirement::Glsl(v)));
    }
    if c.literal("GL") {
        return Ok(Some(Requirement::Gl(version(line, &mut c, 10)?)));
    }
    if c.literal("rlimit") {
        return match c.uint() {
            Some(v) => Ok(Some(Requirement::Rlimit(u64::from(v)))),
            None => malformed(format!("Invalid rlimit argument at: {}", c.rest().trim())),
        };
    }
    // Both need `ENABLED` after them (`SSO DISABLED` is ignored); below GL 4.1 shader_runner
    // calls piglit_require_extension("GL_ARB_separate_shader_objects"), which skips.
    for (lead, what) in [
        ("SSO", "SSO ENABLED"),
        ("SEPARABLE PROGRAM", "SEPARABLE PROGRAM ENABLED"),
    ] {
        let mut s = c;
        if s.literal(lead) && s.literal("ENABLED") {
            return Ok(Some(Requirement::SeparateShaderObjects(what)));
        }
    }
    if c.literal("SPIRV") {
        if peek(&c, "ONLY") || peek(&c, "YES") {
            // SPIR-V then replaces GLSL (piglit runs without -glsl), and the first SPIR-V
            // section skips unless GL_ARB_gl_spirv is there: after every requirement line.
            req.spirv = true;
            return Ok(None);
        }
        if c.literal("NO") {
            return Ok(None);
        }
        return malformed("Unknown SPIRV line in [require]".into());
    }
    if Cursor::new(text).literal("SIZE") {
        let mut s = Cursor::new(text);
        s.literal("SIZE");
        let v = s.uints(2);
        if v.len() != 2 || v.contains(&0) {
            return err(line, "SIZE needs a width and a height (positive integers)");
        }
        req.window = [v[0], v[1]];
        return Ok(None);
    }
    if Cursor::new(text).literal("depthbuffer") {
        req.depth_buffer = true;
    }
    // Anything else: comments, `*/`, `ARB_vertex_program`, `require GL_foo`, `FLOAT ...`
    // (shader_runner has no FLOAT form): process_requirement returns PASS for it.
    Ok(None)
}

/// Whether `lit` comes next (after whitespace), without consuming it: `parse_str` with a
/// NULL `rest`.
fn peek(c: &Cursor, lit: &str) -> bool {
    let mut t = *c;
    t.literal(lit)
}

/// The limits shader_runner's `[require]` knows by name (its `getint_limits` table).
const NAMED_LIMITS: &[&str] = &[
    "GL_MAX_VERTEX_OUTPUT_COMPONENTS",
    "GL_MAX_FRAGMENT_UNIFORM_COMPONENTS",
    "GL_MAX_VERTEX_UNIFORM_COMPONENTS",
    "GL_MAX_VERTEX_ATTRIBS",
    "GL_MAX_VARYING_COMPONENTS",
    "GL_NUM_PROGRAM_BINARY_FORMATS",
];

/// The version of a `GL` / `GLSL` line. `scale` is shader_runner's encoding: GL 3.2 is 32
/// (scale 10), GLSL 1.40 is 140 (scale 100).
fn version(line: usize, c: &mut Cursor, scale: u32) -> Result<VersionReq, ParseError> {
    let core = c.keyword("CORE");
    // `COMPAT` asks for the compatibility profile, which is what Tessera implements.
    c.keyword("COMPAT");
    let es = c.keyword("ES");
    let Some(cmp) = Comparison::parse(c) else {
        return err(line, format!("invalid comparison at `{}'", c.rest().trim()));
    };
    let (Some(major), true, Some(minor)) = (c.scanf_int(), c.punct('.'), c.scanf_int()) else {
        return err(line, format!("invalid version `{}'", c.rest().trim()));
    };
    if !c.at_end() {
        return err(line, "Unexpected characters following version comparison");
    }
    let (Ok(major), Ok(minor)) = (u32::try_from(major), u32::try_from(minor)) else {
        return err(line, "negative version number");
    };
    Ok(VersionReq {
        cmp,
        num: major.saturating_mul(scale).saturating_add(minor),
        es,
        core,
    })
}

/// What shader_runner needs before it compiles a section of a stage GL 2.1 lacks: the
/// extension it checks and, when the stage is core in some GL version, that version (as 10 *
/// major + minor). `None` for names that are not such sections.
///
/// From shader_runner.c (`[vertex program]` / `[fragment program]` are run, their extension
/// checked by [`crate::stage_skip`]): `compile_glsl` skips geometry shaders below GL 3.2 without `GL_ARB_geometry_shader4`,
/// tessellation below 4.0 without `GL_ARB_tessellation_shader`, compute below 4.3 without
/// `GL_ARB_compute_shader`; `[shader include]` needs `GL_ARB_shading_language_include`.
/// `[geometry layout]` sets geometry-shader program parameters, and `[elements]` feeds
/// `glDrawElements` from a buffer object, which Tessera's runner does not implement.
pub fn stage_requirement(section: &str) -> Option<(&'static str, Option<u32>)> {
    Some(match section {
        "geometry shader" | "geometry layout" => ("GL_ARB_geometry_shader4", Some(32)),
        "tessellation control shader" | "tessellation evaluation shader" => {
            ("GL_ARB_tessellation_shader", Some(40))
        }
        "compute shader" => ("GL_ARB_compute_shader", Some(43)),
        "shader include" | "shader include paths" => ("GL_ARB_shading_language_include", None),
        "elements" => ("GL_ARB_vertex_buffer_object", Some(15)),
        _ => return None,
    })
}

/// Parses a whole file.
pub fn parse(text: &str) -> Result<ShaderTest, ParseError> {
    let secs = sections(text);
    let mut require = None;
    let mut shaders = Vec::new();
    let mut programs = Vec::new();
    let mut unsupported_stage = None;
    let mut vertex_data = None;
    let mut commands = Vec::new();
    let mut notes = Vec::new();
    for sec in &secs {
        // shader_runner checks a section's stage when the section ends and stops at the skip,
        // so nothing after a section Tessera cannot run is read, [test] included: such a test
        // skips, it never fails on a later line (`parameter local_vp` in the ARB assembly
        // tests, which have a `[vertex program]`).
        if unsupported_stage.is_some() && sec.name != "require" {
            continue;
        }
        match sec.name {
            "require" => require = Some(require_section(sec)?),
            "vertex shader" | "fragment shader" => shaders.push(Shader {
                stage: if sec.name == "vertex shader" {
                    Stage::Vertex
                } else {
                    Stage::Fragment
                },
                source: Some(body_text(sec)),
                line: sec.header_line,
            }),
            "vertex program" | "fragment program" => programs.push(ArbProgram {
                target: if sec.name == "vertex program" {
                    gl::VERTEX_PROGRAM_ARB
                } else {
                    gl::FRAGMENT_PROGRAM_ARB
                },
                source: body_text(sec),
                line: sec.header_line,
            }),
            "vertex shader passthrough" => shaders.push(Shader {
                stage: Stage::Vertex,
                source: None,
                line: sec.header_line,
            }),
            "vertex data" => {
                vertex_data = Some(Located {
                    line: sec.header_line,
                    item: vertex_data_section(sec)?,
                })
            }
            "test" => {
                for &(line, text) in &sec.body {
                    if let Some(item) = command(line, text, &mut notes)? {
                        commands.push(Located { line, item });
                    }
                }
            }
            "geometry shader"
            | "geometry layout"
            | "tessellation control shader"
            | "tessellation evaluation shader"
            | "compute shader"
            | "shader include"
            | "shader include paths"
            | "elements" => {
                unsupported_stage.get_or_insert(Located {
                    line: sec.header_line,
                    item: sec.name.to_string(),
                });
            }
            name if name.ends_with(" spirv") || name.ends_with(" specializations") => {
                // Read only when SPIR-V replaces GLSL, which `SPIRV` in [require] asks for.
            }
            name => {
                return err(
                    sec.header_line,
                    format!("Unknown section `[{name}]' in test script (missing closing `]'?)"),
                )
            }
        }
    }
    let Some(require) = require else {
        return err(1, "[require] section missing");
    };
    Ok(ShaderTest {
        require,
        shaders,
        programs,
        unsupported_stage,
        vertex_data,
        commands,
        notes,
    })
}

/// A shader section's text as shader_runner passes it to `glShaderSource`: the bytes from
/// the line after the header to the next header.
fn body_text(sec: &Section) -> String {
    let mut s = String::new();
    for &(_, line) in &sec.body {
        s.push_str(line);
        s.push('\n');
    }
    s
}

fn vertex_data_section(sec: &Section) -> Result<VertexData, ParseError> {
    let mut columns: Option<Vec<Column>> = None;
    let mut stride = 0;
    let mut bytes = Vec::new();
    let mut rows = 0;
    for &(line, text) in &sec.body {
        let text = text.split('#').next().unwrap_or("");
        if text.trim().is_empty() {
            continue;
        }
        match &columns {
            None => {
                let cols = text
                    .split_whitespace()
                    .map(|h| column_header(line, h))
                    .collect::<Result<Vec<_>, _>>()?;
                stride = cols
                    .iter()
                    .map(|c| c.components as usize * c.data_type.size())
                    .sum();
                columns = Some(cols);
            }
            Some(cols) => {
                let mut c = Cursor::new(text);
                for col in cols {
                    for _ in 0..col.components {
                        datum(line, &mut c, col.data_type, &mut bytes)?;
                    }
                }
                if !c.at_end() {
                    return err(
                        line,
                        format!("[vertex data]: unexpected text `{}'", c.rest().trim()),
                    );
                }
                rows += 1;
            }
        }
    }
    let Some(columns) = columns else {
        return err(sec.header_line, "[vertex data] has no column headers");
    };
    Ok(VertexData {
        columns,
        stride,
        bytes,
        rows,
    })
}

/// `name[index]/gltype/glsltype[/column]` (or the older `name/gltype/count[/column]`).
fn column_header(line: usize, h: &str) -> Result<Column, ParseError> {
    let bad = || {
        err(
            line,
            format!(
                "column headers must be name[array_index]/type/dimensions/matrix_column, \
                 got `{h}'"
            ),
        )
    };
    let parts: Vec<&str> = h.split('/').collect();
    if parts.len() < 3 || parts.len() > 4 {
        return bad();
    }
    let (name, array_index) = match parts[0].strip_suffix(']') {
        Some(n) => match n.split_once('[') {
            Some((n, i)) => match Cursor::new(i).uint() {
                Some(i) => (n, i),
                None => return bad(),
            },
            None => return bad(),
        },
        None => (parts[0], 0),
    };
    let Some(data_type) = DataType::parse(parts[1]) else {
        return err(line, format!("unrecognized GL type `{}'", parts[1]));
    };
    let glsl = parts[2];
    let (base, components, matrix_columns) = if glsl.starts_with(|c: char| c.is_ascii_digit()) {
        match glsl.parse::<u32>() {
            Ok(n) => (data_type.default_base(), n, 1),
            Err(_) => return bad(),
        }
    } else {
        let table: &[(&str, BaseType, bool, bool)] = &[
            ("int", BaseType::Int, false, false),
            ("uint", BaseType::Uint, false, false),
            ("float", BaseType::Float, false, false),
            ("double", BaseType::Double, false, false),
            ("ivec", BaseType::Int, true, false),
            ("uvec", BaseType::Uint, true, false),
            ("vec", BaseType::Float, true, false),
            ("dvec", BaseType::Double, true, false),
            ("mat", BaseType::Float, true, true),
            ("dmat", BaseType::Double, true, true),
        ];
        let Some(&(prefix, base, sized, matrix)) = table.iter().find(|(p, ..)| glsl.starts_with(p))
        else {
            return err(line, format!("unrecognized GLSL type `{glsl}'"));
        };
        let dims = &glsl[prefix.len()..];
        let digit = |s: &str| s.chars().next().and_then(|c| c.to_digit(10));
        match (sized, matrix) {
            (false, _) if dims.is_empty() => (base, 1, 1),
            (true, false) => match (digit(dims), dims.len()) {
                (Some(n), 1) => (base, n, 1),
                _ => return err(line, format!("unrecognized GLSL type `{glsl}'")),
            },
            (true, true) => {
                let cols = digit(dims);
                let rows = match dims.get(1..2) {
                    None | Some("") => cols,
                    Some("x") => dims.get(2..).and_then(digit),
                    Some(_) => None,
                };
                match (cols, rows) {
                    (Some(c), Some(r)) => (base, r, c),
                    _ => return err(line, format!("unrecognized GLSL type `{glsl}'")),
                }
            }
            _ => return err(line, format!("unrecognized GLSL type `{glsl}'")),
        }
    };
    let matrix_column = match parts.get(3) {
        Some(m) => match m.parse::<u32>() {
            Ok(m) if m <= 3 => m,
            _ => return err(line, format!("matrix column index must be 0-3, got `{m}'")),
        },
        None => 0,
    };
    if !(1..=4).contains(&components) || !(1..=4).contains(&matrix_columns) {
        return err(line, format!("rows and columns must be 1-4 in `{h}'"));
    }
    Ok(Column {
        name: name.to_string(),
        array_index,
        data_type,
        base,
        components,
        matrix_columns,
        matrix_column,
    })
}

/// One value of a data row, appended in native byte order (what `glBufferData` receives).
fn datum(line: usize, c: &mut Cursor, ty: DataType, out: &mut Vec<u8>) -> Result<(), ParseError> {
    let at = c.rest().trim().to_string();
    let missing = || {
        err(
            line,
            format!("[vertex data]: expected a {ty:?} value at `{at}'"),
        )
    };
    let range = |what: &str| {
        err(
            line,
            format!("[vertex data]: value out of range for {what}"),
        )
    };
    match ty {
        DataType::Float => match c.float() {
            Some(v) => out.extend_from_slice(&v.to_ne_bytes()),
            None => return missing(),
        },
        DataType::Double => match c.double() {
            Some(v) => out.extend_from_slice(&v.to_ne_bytes()),
            None => return missing(),
        },
        DataType::Half => match c.float() {
            Some(v) => out.extend_from_slice(&half_from_f32(v).to_ne_bytes()),
            None => return missing(),
        },
        DataType::Byte | DataType::Short | DataType::Int => {
            let Some(v) = c.int() else { return missing() };
            match ty {
                DataType::Byte => match i8::try_from(v) {
                    Ok(v) => out.extend_from_slice(&v.to_ne_bytes()),
                    Err(_) => return range("byte"),
                },
                DataType::Short => match i16::try_from(v) {
                    Ok(v) => out.extend_from_slice(&v.to_ne_bytes()),
                    Err(_) => return range("short"),
                },
                _ => out.extend_from_slice(&v.to_ne_bytes()),
            }
        }
        DataType::UnsignedByte | DataType::UnsignedShort | DataType::UnsignedInt => {
            let Some(v) = c.uint() else { return missing() };
            match ty {
                DataType::UnsignedByte => match u8::try_from(v) {
                    Ok(v) => out.push(v),
                    Err(_) => return range("ubyte"),
                },
                DataType::UnsignedShort => match u16::try_from(v) {
                    Ok(v) => out.extend_from_slice(&v.to_ne_bytes()),
                    Err(_) => return range("ushort"),
                },
                _ => out.extend_from_slice(&v.to_ne_bytes()),
            }
        }
    }
    Ok(())
}

/// IEEE half from float, round-to-nearest-even (what a half column needs to store).
fn half_from_f32(v: f32) -> u16 {
    let b = v.to_bits();
    let sign = ((b >> 16) & 0x8000) as u16;
    let exp = ((b >> 23) & 0xff) as i32;
    let man = b & 0x7f_ffff;
    if exp == 0xff {
        return sign | 0x7c00 | if man != 0 { 0x200 } else { 0 };
    }
    let e = exp - 127 + 15;
    if e >= 0x1f {
        return sign | 0x7c00;
    }
    if e <= 0 {
        if e < -10 {
            return sign;
        }
        let m = man | 0x80_0000;
        let shift = (14 - e) as u32;
        let half = m >> shift;
        let rem = m & ((1 << shift) - 1);
        let mid = 1 << (shift - 1);
        let round = u32::from(rem > mid || (rem == mid && half & 1 == 1));
        return sign | (half + round) as u16;
    }
    let half = ((e as u32) << 10) | (man >> 13);
    let rem = man & 0x1fff;
    let round = u32::from(rem > 0x1000 || (rem == 0x1000 && half & 1 == 1));
    sign | (half + round) as u16
}

/// `parameter TYPE N (x, y, z, w)` (shader_runner's `set_parameter`).
fn parameter(line: usize, c: &mut Cursor) -> Result<Command, ParseError> {
    let kind = c.word().unwrap_or("");
    let (target, env) = match kind {
        "env_vp" => (gl::VERTEX_PROGRAM_ARB, true),
        "local_vp" => (gl::VERTEX_PROGRAM_ARB, false),
        "env_fp" => (gl::FRAGMENT_PROGRAM_ARB, true),
        "local_fp" => (gl::FRAGMENT_PROGRAM_ARB, false),
        _ => return err(line, format!("unknown parameter type `{kind}'")),
    };
    let index = c.scanf_int();
    let value = paren_f32(c, 4);
    match (index, value) {
        (Some(i), Some(v)) if i >= 0 => Ok(Command::Parameter {
            target,
            env,
            index: i as u32,
            value: array(&v),
        }),
        _ => err(line, "`parameter' needs an index and (x, y, z, w)"),
    }
}

/// Strips a trailing `# comment`.
fn strip_comment(text: &str) -> &str {
    text.split('#').next().unwrap_or("")
}

/// `n` floats, or an error naming what the command needs. Text after them is left in the
/// cursor: shader_runner's `sscanf` and `parse_floats` ignore it, and [`command`] notes it.
fn floats(line: usize, c: &mut Cursor, n: usize, what: &str) -> Result<Vec<f32>, ParseError> {
    let v = c.floats(n);
    if v.len() < n {
        return err(
            line,
            format!("`{what}' needs {n} numbers, found {}", v.len()),
        );
    }
    Ok(v)
}

fn array<const N: usize>(v: &[f32]) -> [f32; N] {
    let mut a = [0.0; N];
    for (d, s) in a.iter_mut().zip(v) {
        *d = *s;
    }
    a
}

/// Reads `( a , b , ... )` with `%f` (or `%d` when `ints`).
fn paren_f32(c: &mut Cursor, n: usize) -> Option<Vec<f32>> {
    if !c.punct('(') {
        return None;
    }
    let mut v = Vec::with_capacity(n);
    for i in 0..n {
        if i > 0 && !c.punct(',') {
            return None;
        }
        v.push(c.scanf_float()?);
    }
    // sscanf has made all its conversions by then: a missing `)` goes unnoticed by
    // shader_runner, so the text from there on is only noted.
    c.punct(')');
    Some(v)
}

fn paren_i32(c: &mut Cursor, n: usize) -> Option<Vec<i32>> {
    if !c.punct('(') {
        return None;
    }
    let mut v = Vec::with_capacity(n);
    for i in 0..n {
        if i > 0 && !c.punct(',') {
            return None;
        }
        v.push(c.scanf_int()?);
    }
    c.punct(')');
    Some(v)
}

/// GL enum names shader_runner's tables accept, per command.
fn lookup(table: &[(&str, GLenum)], word: Option<&str>) -> Option<GLenum> {
    let w = word?;
    table.iter().find(|(n, _)| *n == w).map(|&(_, e)| e)
}

const ENABLE_TABLE: &[(&str, GLenum)] = &[
    ("GL_CLIP_PLANE0", gl::CLIP_PLANE0),
    ("GL_CLIP_PLANE1", gl::CLIP_PLANE0 + 1),
    ("GL_CLIP_PLANE2", gl::CLIP_PLANE0 + 2),
    ("GL_CLIP_PLANE3", gl::CLIP_PLANE0 + 3),
    ("GL_CLIP_PLANE4", gl::CLIP_PLANE0 + 4),
    ("GL_CLIP_PLANE5", gl::CLIP_PLANE0 + 5),
    ("GL_CLIP_PLANE6", gl::CLIP_PLANE0 + 6),
    ("GL_CLIP_PLANE7", gl::CLIP_PLANE0 + 7),
    // GL 3.0 renamed the user clip planes; the enumerants are the same.
    ("GL_CLIP_DISTANCE0", gl::CLIP_PLANE0),
    ("GL_CLIP_DISTANCE1", gl::CLIP_PLANE0 + 1),
    ("GL_CLIP_DISTANCE2", gl::CLIP_PLANE0 + 2),
    ("GL_CLIP_DISTANCE3", gl::CLIP_PLANE0 + 3),
    ("GL_CLIP_DISTANCE4", gl::CLIP_PLANE0 + 4),
    ("GL_CLIP_DISTANCE5", gl::CLIP_PLANE0 + 5),
    ("GL_CLIP_DISTANCE6", gl::CLIP_PLANE0 + 6),
    ("GL_CLIP_DISTANCE7", gl::CLIP_PLANE0 + 7),
    ("GL_VERTEX_PROGRAM_TWO_SIDE", gl::VERTEX_PROGRAM_TWO_SIDE),
    ("GL_PROGRAM_POINT_SIZE", gl::VERTEX_PROGRAM_POINT_SIZE),
    ("GL_DEPTH_TEST", gl::DEPTH_TEST),
    ("GL_DEPTH_CLAMP", gl_extra::DEPTH_CLAMP),
    ("GL_SAMPLE_ALPHA_TO_ONE", gl_extra::SAMPLE_ALPHA_TO_ONE),
    ("GL_SAMPLE_ALPHA_TO_COVERAGE", gl::SAMPLE_ALPHA_TO_COVERAGE),
];

const HINT_TARGETS: &[(&str, GLenum)] = &[
    ("GL_LINE_SMOOTH_HINT", gl::LINE_SMOOTH_HINT),
    ("GL_POLYGON_SMOOTH_HINT", gl::POLYGON_SMOOTH_HINT),
    ("GL_TEXTURE_COMPRESSION_HINT", gl::TEXTURE_COMPRESSION_HINT),
    (
        "GL_FRAGMENT_SHADER_DERIVATIVE_HINT",
        gl::FRAGMENT_SHADER_DERIVATIVE_HINT,
    ),
];

const POLYGON_FACES: &[(&str, GLenum)] = &[
    ("GL_FRONT", gl::FRONT),
    ("GL_BACK", gl::BACK),
    ("GL_FRONT_AND_BACK", gl::FRONT_AND_BACK),
];

const POLYGON_MODES: &[(&str, GLenum)] = &[
    ("GL_POINT", gl::POINT),
    ("GL_LINE", gl::LINE),
    ("GL_FILL", gl::FILL),
];

const HINT_MODES: &[(&str, GLenum)] = &[
    ("GL_FASTEST", gl::FASTEST),
    ("GL_NICEST", gl::NICEST),
    ("GL_DONT_CARE", gl::DONT_CARE),
];

const LIGHT_PARAMS: &[(&str, GLenum)] = &[
    ("GL_AMBIENT", gl::AMBIENT),
    ("GL_DIFFUSE", gl::DIFFUSE),
    ("GL_SPECULAR", gl::SPECULAR),
    ("GL_POSITION", gl::POSITION),
    ("GL_SPOT_DIRECTION", gl::SPOT_DIRECTION),
    ("GL_SPOT_EXPONENT", gl::SPOT_EXPONENT),
    ("GL_SPOT_CUTOFF", gl::SPOT_CUTOFF),
    ("GL_CONSTANT_ATTENUATION", gl::CONSTANT_ATTENUATION),
    ("GL_LINEAR_ATTENUATION", gl::LINEAR_ATTENUATION),
    ("GL_QUADRATIC_ATTENUATION", gl::QUADRATIC_ATTENUATION),
];

const PRIMITIVES: &[(&str, GLenum)] = &[
    ("GL_POINTS", gl::POINTS),
    ("GL_LINES", gl::LINES),
    ("GL_LINE_LOOP", gl::LINE_LOOP),
    ("GL_LINE_STRIP", gl::LINE_STRIP),
    ("GL_TRIANGLES", gl::TRIANGLES),
    ("GL_TRIANGLE_STRIP", gl::TRIANGLE_STRIP),
    ("GL_TRIANGLE_FAN", gl::TRIANGLE_FAN),
    ("GL_QUADS", gl::QUADS),
    ("GL_QUAD_STRIP", gl::QUAD_STRIP),
    ("GL_POLYGON", gl::POLYGON),
    ("GL_LINES_ADJACENCY", gl_extra::LINES_ADJACENCY),
    ("GL_LINE_STRIP_ADJACENCY", gl_extra::LINE_STRIP_ADJACENCY),
    ("GL_TRIANGLES_ADJACENCY", gl_extra::TRIANGLES_ADJACENCY),
    (
        "GL_TRIANGLE_STRIP_ADJACENCY",
        gl_extra::TRIANGLE_STRIP_ADJACENCY,
    ),
    ("GL_PATCHES", gl_extra::PATCHES),
];

const DEPTH_FUNCS: &[(&str, GLenum)] = &[
    ("GL_NEVER", gl::NEVER),
    ("GL_LESS", gl::LESS),
    ("GL_EQUAL", gl::EQUAL),
    ("GL_LEQUAL", gl::LEQUAL),
    ("GL_GREATER", gl::GREATER),
    ("GL_NOTEQUAL", gl::NOTEQUAL),
    ("GL_GEQUAL", gl::GEQUAL),
    ("GL_ALWAYS", gl::ALWAYS),
];

/// Internal formats `texture rgbw` accepts by name.
const TEXTURE_FORMATS: &[(&str, GLenum)] = &[
    ("GL_RGBA", gl::RGBA),
    ("GL_RGB", gl::RGB),
    ("GL_RGBA8", gl::RGBA8),
    ("GL_RGB8", gl::RGB8),
    ("GL_RGBA4", gl::RGBA4),
    ("GL_RGB5_A1", gl::RGB5_A1),
    ("GL_RGBA16", gl::RGBA16),
    ("GL_RGBA16F", gl::RGBA16F),
    ("GL_RGBA32F", gl::RGBA32F),
    ("GL_ALPHA", gl::ALPHA),
    ("GL_LUMINANCE", gl::LUMINANCE),
    ("GL_LUMINANCE_ALPHA", gl::LUMINANCE_ALPHA),
    ("GL_INTENSITY", gl::INTENSITY),
    ("GL_SRGB8_ALPHA8", gl::SRGB8_ALPHA8),
];

/// One line of `[test]`; `None` for blank and comment lines.
fn command(
    line: usize,
    raw: &str,
    notes: &mut Vec<Located<String>>,
) -> Result<Option<Command>, ParseError> {
    let text = strip_comment(raw);
    if text.trim().is_empty() {
        return Ok(None);
    }
    let mut c = Cursor::new(text);
    let trimmed = text.trim();
    let cmd = if c.literal("clear color ") {
        Command::ClearColor(array(&floats(line, &mut c, 4, "clear color")?))
    } else if c.literal("clear depth ") {
        Command::ClearDepth(floats(line, &mut c, 1, "clear depth")?[0])
    } else if trimmed == "clear" {
        c.skip_rest();
        Command::Clear
    } else if c.literal("clip plane ") {
        let plane = c.scanf_int();
        let eq: Vec<f64> = (0..4).map_while(|_| c.double()).collect();
        match (plane, eq.len()) {
            (Some(plane), 4) if c.at_end() => Command::ClipPlane {
                plane,
                equation: [eq[0], eq[1], eq[2], eq[3]],
            },
            _ => return err(line, "`clip plane' needs a plane index and 4 numbers"),
        }
    } else if c.literal("color ") {
        Command::Color(array(&floats(line, &mut c, 4, "color")?))
    } else if c.literal("draw rect ") {
        if c.keyword("tex") {
            let v = floats(line, &mut c, 8, "draw rect tex")?;
            Command::DrawRect(DrawRect {
                rect: array(&v[..4]),
                space: RectSpace::Ndc,
                tex: Some(array(&v[4..])),
            })
        } else if c.keyword("ortho") {
            if c.keyword("patch") {
                return err(line, "`draw rect ortho patch' needs tessellation (GL 4.0)");
            }
            Command::DrawRect(DrawRect {
                rect: array(&floats(line, &mut c, 4, "draw rect ortho")?),
                space: RectSpace::Window,
                tex: None,
            })
        } else if c.keyword("patch") {
            return err(line, "`draw rect patch' needs tessellation (GL 4.0)");
        } else {
            Command::DrawRect(DrawRect {
                rect: array(&floats(line, &mut c, 4, "draw rect")?),
                space: RectSpace::Ndc,
                tex: None,
            })
        }
    } else if c.literal("draw arrays ") {
        let mode_word = c.word();
        let Some(mode) = lookup(PRIMITIVES, mode_word) else {
            return err(
                line,
                format!("unknown drawing mode `{}'", mode_word.unwrap_or("")),
            );
        };
        match (c.scanf_int(), c.scanf_int()) {
            (Some(first), Some(count)) if c.at_end() => Command::DrawArrays { mode, first, count },
            _ => return err(line, "`draw arrays' needs MODE first count"),
        }
    } else if c.literal("disable ") {
        match lookup(ENABLE_TABLE, c.word()) {
            Some(e) => Command::Disable(e),
            None => return err(line, format!("Bad enable/disable enum at `{}'", trimmed)),
        }
    } else if c.literal("enable ") {
        match lookup(ENABLE_TABLE, c.word()) {
            Some(e) => Command::Enable(e),
            None => return err(line, format!("Bad enable/disable enum at `{}'", trimmed)),
        }
    } else if c.literal("depthfunc ") {
        match lookup(DEPTH_FUNCS, c.word()) {
            Some(e) => Command::DepthFunc(e),
            None => return err(line, format!("bad depth function at `{trimmed}'")),
        }
    } else if c.literal("frustum") {
        Command::Frustum(array(&floats(line, &mut c, 6, "frustum")?))
    } else if c.literal("hint") {
        match (lookup(HINT_TARGETS, c.word()), lookup(HINT_MODES, c.word())) {
            (Some(target), Some(mode)) => Command::Hint { target, mode },
            _ => return err(line, format!("bad hint at `{trimmed}'")),
        }
    } else if c.literal("ortho") {
        if c.at_end() {
            Command::Ortho(None)
        } else {
            Command::Ortho(Some(array(&floats(line, &mut c, 4, "ortho")?)))
        }
    } else if c.literal("probe rgba ") {
        let v = floats(line, &mut c, 6, "probe rgba")?;
        pixel_probe(&v, 4)
    } else if c.literal("probe depth ") {
        let v = floats(line, &mut c, 3, "probe depth")?;
        Command::ProbeDepth {
            x: v[0] as i32,
            y: v[1] as i32,
            expected: v[2],
        }
    } else if c.literal("relative probe rgba ") {
        relative_probe(line, &mut c, 4)?
    } else if c.literal("probe rgb ") {
        let v = floats(line, &mut c, 5, "probe rgb")?;
        pixel_probe(&v, 3)
    } else if c.literal("relative probe rgb ") {
        relative_probe(line, &mut c, 3)?
    } else if c.literal("probe rect rgba ") {
        match (paren_i32(&mut c, 4), paren_f32(&mut c, 4)) {
            (Some(r), Some(e)) => Command::Probe(Probe {
                region: ProbeRegion::Rect {
                    rect: [r[0], r[1], r[2], r[3]],
                },
                components: 4,
                expected: array(&e),
                warn: false,
            }),
            _ => return err(line, "`probe rect rgba' needs (x, y, w, h) (r, g, b, a)"),
        }
    } else if c.literal("relative probe rect rgb") {
        let components = if c.literal("a") { 4 } else { 3 };
        match (paren_f32(&mut c, 4), paren_f32(&mut c, components)) {
            (Some(r), Some(e)) => Command::Probe(Probe {
                region: ProbeRegion::RelativeRect { rect: array(&r) },
                components,
                expected: array(&e),
                warn: false,
            }),
            _ => {
                return err(
                    line,
                    "`relative probe rect' needs (x, y, w, h) and a colour in parentheses",
                )
            }
        }
    } else if c.literal("probe all rgba ") {
        all_probe(line, &mut c, 4, false)?
    } else if c.literal("probe warn all rgba ") {
        all_probe(line, &mut c, 4, true)?
    } else if c.literal("probe all rgb") {
        all_probe(line, &mut c, 3, false)?
    } else if c.literal("tolerance") {
        Command::Tolerance(array(&floats(line, &mut c, 4, "tolerance")?))
    } else if c.literal("polygon mode ") {
        // Names GL 2.1 lacks (GL_FILL_RECTANGLE_NV) are malformed here, as shader_runner
        // rejects enums it cannot look up.
        match (
            lookup(POLYGON_FACES, c.word()),
            lookup(POLYGON_MODES, c.word()),
        ) {
            (Some(face), Some(mode)) => Command::PolygonMode { face, mode },
            _ => {
                return err(
                    line,
                    format!("Polygon mode command not understood at `{trimmed}'"),
                )
            }
        }
    } else if c.literal("line width ") {
        Command::LineWidth(floats(line, &mut c, 1, "line width")?[0])
    } else if c.literal("point size ") {
        Command::PointSize(floats(line, &mut c, 1, "point size")?[0])
    } else if c.literal("shade model smooth") {
        Command::ShadeModel(gl::SMOOTH)
    } else if c.literal("shade model flat") {
        Command::ShadeModel(gl::FLAT)
    } else if c.literal("texture ") {
        texture(line, &mut c)?
    } else if c.literal("texcoord ") {
        match (c.scanf_int(), paren_f32(&mut c, 4)) {
            (Some(unit), Some(v)) if unit >= 0 => Command::TexCoord {
                unit: unit as u32,
                coords: array(&v),
            },
            _ => return err(line, "`texcoord' needs a unit and (s, t, r, q)"),
        }
    } else if c.literal("texparameter ") {
        texparameter(line, &mut c)?
    } else if c.literal("uniform ") {
        Command::Uniform(uniform(line, &mut c, notes)?)
    } else if c.literal("link error") {
        Command::LinkError
    } else if c.literal("link success") {
        Command::LinkSuccess
    } else if c.literal("light ") {
        light(line, &mut c)?
    } else if c.literal("parameter ") {
        parameter(line, &mut c)?
    } else if trimmed == "tessera-test-abort"
        && std::env::var_os("TESSERA_TEST_ABORT").is_some_and(|v| v == "1")
    {
        // Behind an environment variable so that no suite file can abort a run by accident.
        Command::TestAbort
    } else {
        return err(line, format!("unknown command `{trimmed}'"));
    };
    if !c.at_end() {
        notes.push(Located {
            line,
            item: format!(
                "text after the command's values ignored: `{}'",
                c.rest().trim()
            ),
        });
    }
    Ok(Some(cmd))
}

fn pixel_probe(v: &[f32], components: usize) -> Command {
    Command::Probe(Probe {
        // `(int) c[0]`: truncation toward zero.
        region: ProbeRegion::Pixel {
            x: v[0] as i32,
            y: v[1] as i32,
        },
        components,
        expected: array(&v[2..]),
        warn: false,
    })
}

fn relative_probe(line: usize, c: &mut Cursor, components: usize) -> Result<Command, ParseError> {
    match (paren_f32(c, 2), paren_f32(c, components)) {
        (Some(p), Some(e)) => Ok(Command::Probe(Probe {
            region: ProbeRegion::RelativePixel { x: p[0], y: p[1] },
            components,
            expected: array(&e),
            warn: false,
        })),
        _ => err(
            line,
            "`relative probe' needs (x, y) and a colour in parentheses",
        ),
    }
}

fn all_probe(
    line: usize,
    c: &mut Cursor,
    components: usize,
    warn: bool,
) -> Result<Command, ParseError> {
    let v = floats(line, c, components, "probe all")?;
    Ok(Command::Probe(Probe {
        region: ProbeRegion::All,
        components,
        expected: array(&v),
        warn,
    }))
}

fn texture(line: usize, c: &mut Cursor) -> Result<Command, ParseError> {
    let kind = c.word().unwrap_or("");
    let unit_of = |c: &mut Cursor| -> Result<u32, ParseError> {
        match c.scanf_int() {
            Some(u) if (0..32).contains(&u) => Ok(u as u32),
            _ => err(line, "texture unit must be 0-31"),
        }
    };
    let dims = |c: &mut Cursor, n: usize| -> Result<Vec<i32>, ParseError> {
        match paren_i32(c, n) {
            Some(v) if v.iter().all(|&d| d > 0) => Ok(v),
            _ => err(
                line,
                format!("`texture {kind}' needs a size of {n} positive integers in parentheses"),
            ),
        }
    };
    let (unit, spec) = match kind {
        "rgbw" => {
            if c.keyword("1D") {
                (unit_of(c)?, TextureSpec::Rgbw1D)
            } else if c.keyword("3D") {
                (unit_of(c)?, TextureSpec::Rgbw3D)
            } else if c.keyword("2DArray") || c.keyword("1DArray") {
                return err(line, "array textures need GL 3.0");
            } else {
                let unit = unit_of(c)?;
                let d = dims(c, 2)?;
                let internal_format = match c.word() {
                    None => gl::RGBA,
                    Some(w) => match lookup(TEXTURE_FORMATS, Some(w)) {
                        Some(f) => f,
                        None => return err(line, format!("unsupported texture format `{w}'")),
                    },
                };
                (
                    unit,
                    TextureSpec::Rgbw {
                        width: d[0],
                        height: d[1],
                        internal_format,
                    },
                )
            }
        }
        "miptree" => (unit_of(c)?, TextureSpec::Miptree),
        "checkerboard" => {
            let unit = unit_of(c)?;
            let level = match c.scanf_int() {
                Some(l) if (0..16).contains(&l) => l,
                _ => return err(line, "`texture checkerboard' needs a level 0-15"),
            };
            let d = dims(c, 2)?;
            match (paren_f32(c, 4), paren_f32(c, 4)) {
                (Some(b), Some(w)) => (
                    unit,
                    TextureSpec::Checkerboard {
                        level,
                        width: d[0],
                        height: d[1],
                        black: array(&b),
                        white: array(&w),
                    },
                ),
                _ => {
                    return err(
                        line,
                        "`texture checkerboard' needs two colours (r, g, b, a)",
                    )
                }
            }
        }
        "shadow1D" => {
            let unit = unit_of(c)?;
            let d = dims(c, 1)?;
            (
                unit,
                TextureSpec::Shadow {
                    target: gl::TEXTURE_1D,
                    width: d[0],
                    height: 1,
                },
            )
        }
        "shadow2D" | "shadowRect" => {
            let unit = unit_of(c)?;
            let d = dims(c, 2)?;
            let target = if kind == "shadow2D" {
                gl::TEXTURE_2D
            } else {
                gl::TEXTURE_RECTANGLE
            };
            (
                unit,
                TextureSpec::Shadow {
                    target,
                    width: d[0],
                    height: d[1],
                },
            )
        }
        other => {
            return err(
                line,
                format!("unsupported texture command `texture {other}'"),
            )
        }
    };
    if !c.at_end() {
        return err(line, format!("unexpected text `{}'", c.rest().trim()));
    }
    Ok(Command::Texture { unit, spec })
}

fn texparameter(line: usize, c: &mut Cursor) -> Result<Command, ParseError> {
    let target_word = c.word();
    let Some(target) = target_word.and_then(tex_target) else {
        return err(
            line,
            format!("Bad texture target `{}'", target_word.unwrap_or("")),
        );
    };
    let name = c.word().unwrap_or("");
    let table: &[(&str, GLenum)] = match name {
        "compare_func" => &[
            ("greater", gl::GREATER),
            ("gequal", gl::GEQUAL),
            ("less", gl::LESS),
            ("lequal", gl::LEQUAL),
            ("equal", gl::EQUAL),
            ("notequal", gl::NOTEQUAL),
            ("never", gl::NEVER),
            ("always", gl::ALWAYS),
        ],
        "depth_mode" => &[
            ("intensity", gl::INTENSITY),
            ("luminance", gl::LUMINANCE),
            ("alpha", gl::ALPHA),
            ("red", gl::RED),
        ],
        "min" => &[
            ("nearest_mipmap_nearest", gl::NEAREST_MIPMAP_NEAREST),
            ("linear_mipmap_nearest", gl::LINEAR_MIPMAP_NEAREST),
            ("nearest_mipmap_linear", gl::NEAREST_MIPMAP_LINEAR),
            ("linear_mipmap_linear", gl::LINEAR_MIPMAP_LINEAR),
            ("nearest", gl::NEAREST),
            ("linear", gl::LINEAR),
        ],
        "mag" => &[("nearest", gl::NEAREST), ("linear", gl::LINEAR)],
        "wrap_s" | "wrap_t" | "wrap_r" => &[
            ("repeat", gl::REPEAT),
            ("clamp_to_edge", gl::CLAMP_TO_EDGE),
            ("clamp_to_border", gl::CLAMP_TO_BORDER),
        ],
        "swizzle_r" => &[
            ("red", gl::RED),
            ("green", gl::GREEN),
            ("blue", gl::BLUE),
            ("alpha", gl::ALPHA),
        ],
        "lod_bias" => {
            let v = floats(line, c, 1, "texparameter lod_bias")?;
            return Ok(Command::TexParameter {
                target,
                param: TexParam::Float(gl::TEXTURE_LOD_BIAS, v[0]),
            });
        }
        "max_level" | "base_level" => {
            let pname = if name == "max_level" {
                gl::TEXTURE_MAX_LEVEL
            } else {
                gl::TEXTURE_BASE_LEVEL
            };
            return match c.scanf_int() {
                Some(v) => Ok(Command::TexParameter {
                    target,
                    param: TexParam::Int(pname, v),
                }),
                None => err(line, format!("texparameter {name} needs an integer")),
            };
        }
        "border_color" => {
            let v = floats(line, c, 4, "texparameter border_color")?;
            return Ok(Command::TexParameter {
                target,
                param: TexParam::Color(array(&v)),
            });
        }
        other => return err(line, format!("unknown texture parameter `{other}'")),
    };
    let pname = match name {
        "compare_func" => gl::TEXTURE_COMPARE_FUNC,
        "depth_mode" => gl::DEPTH_TEXTURE_MODE,
        "min" => gl::TEXTURE_MIN_FILTER,
        "mag" => gl::TEXTURE_MAG_FILTER,
        "wrap_s" => gl::TEXTURE_WRAP_S,
        "wrap_t" => gl::TEXTURE_WRAP_T,
        "wrap_r" => gl::TEXTURE_WRAP_R,
        _ => gl_extra::TEXTURE_SWIZZLE_R,
    };
    let value_word = c.word();
    match lookup(table, value_word) {
        Some(v) => Ok(Command::TexParameter {
            target,
            param: TexParam::Int(pname, v as i32),
        }),
        None => err(
            line,
            format!("Bad {name} at `{}'", value_word.unwrap_or("")),
        ),
    }
}

fn uniform(
    line: usize,
    c: &mut Cursor,
    notes: &mut Vec<Located<String>>,
) -> Result<UniformSet, ParseError> {
    let (Some(ty), Some(name)) = (c.word(), c.word()) else {
        return err(line, "Invalid set uniform command: needs a type and a name");
    };
    let target = if name.starts_with(|ch: char| ch.is_ascii_digit()) {
        match Cursor::new(name).int() {
            Some(l) => UniformTarget::Location(l),
            None => return err(line, format!("bad uniform location `{name}'")),
        }
    } else {
        UniformTarget::Name(name.to_string())
    };
    // shader_runner's set_uniform does not check how many values parse_floats and
    // parse_ints found, and passes its uninitialised rest to GL (piglit's own
    // glsl-fs-mod writes `0.5 -1.5 1.5, 0.0` for a vec4). No value at all is an error here;
    // a short list is padded with zeros and noted.
    let short =
        |found: usize, n: usize, notes: &mut Vec<Located<String>>| -> Result<(), ParseError> {
            if found == 0 {
                return err(line, format!("`uniform {ty}' needs {n} values, found none"));
            }
            if found < n {
                notes.push(Located {
                    line,
                    item: format!("`uniform {ty}' has {found} of {n} values; the rest are 0"),
                });
            }
            Ok(())
        };
    let count = |c: &mut Cursor,
                 n: usize,
                 notes: &mut Vec<Located<String>>|
     -> Result<Vec<f32>, ParseError> {
        let mut v = c.floats(n);
        short(v.len(), n, notes)?;
        v.resize(n, 0.0);
        Ok(v)
    };
    let ints = |c: &mut Cursor,
                n: usize,
                notes: &mut Vec<Located<String>>|
     -> Result<Vec<i32>, ParseError> {
        let mut v = c.ints(n);
        short(v.len(), n, notes)?;
        v.resize(n, 0);
        Ok(v)
    };
    let digit = |i: usize| ty.as_bytes().get(i).and_then(|&b| (b as char).to_digit(10));
    let vec_len = |i: usize| match digit(i) {
        Some(n @ 2..=4) => Some(n as usize),
        _ => None,
    };
    // The order of shader_runner's set_uniform: prefix matches, `int64_t` before `int`.
    let value = if ty.starts_with("float") {
        UniformValue::Float(count(c, 1, notes)?)
    } else if ty.starts_with("int64_t") || ty.starts_with("uint64_t") {
        {
            c.skip_rest();
            UniformValue::NeedsExtension("GL_ARB_gpu_shader_int64")
        }
    } else if ty.starts_with("int") {
        UniformValue::Int(ints(c, 1, notes)?)
    } else if ty.starts_with("uint") || ty.starts_with("uvec") {
        {
            c.skip_rest();
            UniformValue::NeedsExtension("GL 3.0 or GL_EXT_gpu_shader4 (unsigned integers)")
        }
    } else if ty.starts_with("double") || ty.starts_with("dvec") || ty.starts_with("dmat") {
        {
            c.skip_rest();
            UniformValue::NeedsExtension("GL 4.0 or GL_ARB_gpu_shader_fp64")
        }
    } else if ty.starts_with("i64vec") || ty.starts_with("u64vec") {
        {
            c.skip_rest();
            UniformValue::NeedsExtension("GL_ARB_gpu_shader_int64")
        }
    } else if ty.starts_with("handle") {
        {
            c.skip_rest();
            UniformValue::NeedsExtension("GL_ARB_bindless_texture")
        }
    } else if ty.starts_with("vec") {
        match vec_len(3) {
            Some(n) => UniformValue::Float(count(c, n, notes)?),
            None => return err(line, format!("unknown uniform type `{ty}'")),
        }
    } else if ty.starts_with("ivec") {
        match vec_len(4) {
            Some(n) => UniformValue::Int(ints(c, n, notes)?),
            None => return err(line, format!("unknown uniform type `{ty}'")),
        }
    } else if ty.starts_with("mat") {
        let cols = vec_len(3);
        let rows = if ty.as_bytes().get(4) == Some(&b'x') {
            vec_len(5)
        } else {
            cols
        };
        match (cols, rows) {
            (Some(cols), Some(rows)) => UniformValue::Matrix {
                cols,
                rows,
                values: count(c, cols * rows, notes)?,
            },
            _ => return err(line, format!("unknown uniform type `{ty}'")),
        }
    } else {
        return err(line, format!("unknown uniform type `{ty}'"));
    };
    Ok(UniformSet {
        type_name: ty.to_string(),
        target,
        value,
    })
}

fn light(line: usize, c: &mut Cursor) -> Result<Command, ParseError> {
    let Some(light) = c.int() else {
        return err(line, "Bad light index");
    };
    let Some(pname) = lookup(LIGHT_PARAMS, c.word()) else {
        return err(line, "Bad light enum");
    };
    let values = if c.literal("float") {
        let v = c.floats(16);
        if v.is_empty() {
            return err(line, "No float found for light");
        }
        LightValues::Float(v)
    } else if c.literal("int") {
        let v = c.ints(16);
        if v.is_empty() {
            return err(line, "No int found for light");
        }
        LightValues::Int(v)
    } else {
        return err(
            line,
            format!("Invalid light value type `{}'", c.rest().trim()),
        );
    };
    if !c.at_end() {
        return err(line, format!("unexpected text `{}'", c.rest().trim()));
    }
    Ok(Command::Light {
        light,
        pname,
        values,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const BASIC: &str = "\
// a comment before any section
[require]
GLSL >= 1.20
GL_MAX_VARYING_COMPONENTS >= 16
*/
rlimit 268435456
SIZE 20 30
depthbuffer

[vertex shader passthrough]

[fragment shader]
uniform vec4 color;
void main() { gl_FragColor = color; }

[fragment shader]
void helper() {}

[test]
clear color 0.0 0.5 1.0 1.0
clear
uniform vec4 color 1 0 0x3f800000 1 # trailing comment
uniform mat2x3 m[1] 1 2 3 4 5 6
draw rect -1 -1 2 2
draw rect ortho 0 0 4 4
draw rect tex -1 -1 2 2 0 0 1 1
probe rgba 1 2 0.0 1.0 0.0 1.0
probe rect rgba (0, 0, 10, 20) (1.0, 0.0, 0.0, 1.0)
relative probe rgb (0.5, 0.25) (0.1, 0.2, 0.3)
relative probe rect rgb (0.0, 0.0, 0.5, 0.5) (0.0, 1.0, 0.0)
probe all rgb 0.5 0.5 0.5
probe warn all rgba 0.0 1.0 0.0 1.0
texture rgbw 0 (8, 8)
texture shadow1D 1 (32)
texture checkerboard 0 0 (8, 8) (0, 0, 0, 0) (1, 1, 1, 1)
texparameter 2D compare_func greater
enable GL_CLIP_PLANE3
clip plane 0 0.0 0.0 -1.0 -1.75
light 0 GL_POSITION float 0.2 0.5 0.8 0.1
shade model flat
hint GL_FRAGMENT_SHADER_DERIVATIVE_HINT GL_NICEST
link success
";

    // shader_runner's rasterization commands (GL 2.1 names only).
    #[test]
    fn polygon_mode_line_width_point_size() {
        let text = "[require]\nGLSL >= 1.10\n\n[test]\npolygon mode GL_FRONT_AND_BACK GL_LINE\n\
                    polygon mode GL_BACK GL_POINT\nline width 2.5\npoint size 7\n";
        let t = parse(text).expect("parses");
        let cmds: Vec<&Command> = t.commands.iter().map(|c| &c.item).collect();
        assert_eq!(
            cmds,
            [
                &Command::PolygonMode {
                    face: gl::FRONT_AND_BACK,
                    mode: gl::LINE
                },
                &Command::PolygonMode {
                    face: gl::BACK,
                    mode: gl::POINT
                },
                &Command::LineWidth(2.5),
                &Command::PointSize(7.0),
            ]
        );
        let bad = "[require]\nGLSL >= 1.10\n\n[test]\npolygon mode GL_FRONT_AND_BACK GL_FILL_RECTANGLE_NV\n";
        assert!(parse(bad).is_err());
    }

    #[test]
    fn basic_file() {
        let t = parse(BASIC).expect("parses");
        assert_eq!(t.require.window, [20, 30]);
        assert!(t.require.depth_buffer);
        assert_eq!(t.require.glsl_version().map(|v| v.num), Some(120));
        assert_eq!(
            t.require.items[1].item,
            Requirement::Limit {
                name: "GL_MAX_VARYING_COMPONENTS".into(),
                cmp: Comparison::Ge,
                value: 16
            }
        );
        assert_eq!(t.require.items[2].item, Requirement::Rlimit(268_435_456));
        assert_eq!(t.shaders.len(), 3);
        assert_eq!(t.shaders[0].source, None);
        assert_eq!(t.shaders[1].line, 12);
        assert_eq!(
            t.shaders[1].source.as_deref(),
            Some("uniform vec4 color;\nvoid main() { gl_FragColor = color; }\n\n")
        );
        let cmds: Vec<&Command> = t.commands.iter().map(|c| &c.item).collect();
        assert_eq!(cmds[0], &Command::ClearColor([0.0, 0.5, 1.0, 1.0]));
        assert_eq!(cmds[1], &Command::Clear);
        assert_eq!(
            cmds[2],
            &Command::Uniform(UniformSet {
                type_name: "vec4".into(),
                target: UniformTarget::Name("color".into()),
                value: UniformValue::Float(vec![1.0, 0.0, 1.0, 1.0]),
            })
        );
        assert!(matches!(
            cmds[3],
            Command::Uniform(UniformSet {
                value: UniformValue::Matrix {
                    cols: 2,
                    rows: 3,
                    ..
                },
                ..
            })
        ));
        assert_eq!(
            cmds[5],
            &Command::DrawRect(DrawRect {
                rect: [0.0, 0.0, 4.0, 4.0],
                space: RectSpace::Window,
                tex: None
            })
        );
        assert_eq!(
            cmds[8],
            &Command::Probe(Probe {
                region: ProbeRegion::Rect {
                    rect: [0, 0, 10, 20]
                },
                components: 4,
                expected: [1.0, 0.0, 0.0, 1.0],
                warn: false
            })
        );
        assert!(matches!(
            cmds[10],
            Command::Probe(Probe {
                region: ProbeRegion::RelativeRect { .. },
                components: 3,
                ..
            })
        ));
        assert!(matches!(cmds[12], Command::Probe(Probe { warn: true, .. })));
        assert_eq!(t.commands[0].line, 20);
        assert_eq!(cmds.last(), Some(&&Command::LinkSuccess));
    }

    #[test]
    fn errors_name_the_line() {
        let e = parse("[require]\nGLSL >= 1.10\n[test]\ndraw rect 1 2\n").unwrap_err();
        assert_eq!(e.line, 4);
        assert!(e.message.contains("needs 4 numbers"), "{e}");
        let e = parse("[require]\nGLSL >= 1.10\n[test]\nfrobnicate\n").unwrap_err();
        assert_eq!(
            (e.line, e.message.as_str()),
            (4, "unknown command `frobnicate'")
        );
        let e = parse("[require]\nGLSL >= 1.10\n[fragmnet shader]\n").unwrap_err();
        assert_eq!(e.line, 3);
        let e = parse("[vertex shader]\n").unwrap_err();
        assert!(e.message.contains("[require]"));
        // process_requirement fails on it when it gets there, so it is kept in order.
        let r = parse("[require]\nGLSL == 1.10\n").expect("parses").require;
        assert_eq!(
            r.items[0].item,
            Requirement::Malformed("Unsupported GLSL version comparison".into())
        );
        let e = parse("[require]\nGL >= 2.1 junk\n").unwrap_err();
        assert_eq!(e.line, 2);
    }

    #[test]
    fn requirements_only() {
        // A file whose [test] section is malformed still has readable requirements.
        let r = parse_require("[require]\nGLSL >= 1.30\nGL_ARB_foo\n!GL_ARB_bar\n[test]\nbogus\n")
            .expect("require");
        assert_eq!(r.items.len(), 3);
        assert_eq!(
            r.items[2].item,
            Requirement::Extension {
                name: "GL_ARB_bar".into(),
                present: false
            }
        );
        assert!(parse("[require]\nGLSL >= 1.30\n[test]\nbogus\n").is_err());
    }

    /// The items of `[require]` with `body` as its text.
    fn req(body: &str) -> Require {
        parse_require(&format!("[require]\n{body}\n")).expect("require parses")
    }

    fn items(body: &str) -> Vec<Requirement> {
        req(body).items.into_iter().map(|l| l.item).collect()
    }

    fn ext(name: &str, present: bool) -> Requirement {
        Requirement::Extension {
            name: name.into(),
            present,
        }
    }

    #[test]
    fn require_extensions() {
        // process_requirement: `parse_str(line, "GL_", NULL)` then parse_word_copy; parse_str
        // skips leading blanks, and only the first word is the name.
        assert_eq!(items("GL_ARB_foo"), [ext("GL_ARB_foo", true)]);
        assert_eq!(items("  GL_ARB_foo   # why"), [ext("GL_ARB_foo", true)]);
        // `!` then `GL_`, each after optional blanks: the extension must be absent.
        assert_eq!(items("!GL_ARB_foo"), [ext("GL_ARB_foo", false)]);
        assert_eq!(items("! GL_ARB_foo"), [ext("GL_ARB_foo", false)]);
        // Without `GL_` no branch matches and process_requirement returns PIGLIT_PASS: the
        // ARB assembly tests' `ARB_vertex_program` is no requirement to shader_runner (their
        // `[vertex program]` section is what skips), nor is `require GL_foo` or a comment.
        assert!(items("ARB_vertex_program\nARB_fragment_program").is_empty());
        assert!(items("require GL_ARB_shader_texture_lod\n# GL_ARB_foo\n!ARB_foo").is_empty());
        // A `GL_` word with a comparison that is not in getint_limits is an extension name.
        assert_eq!(
            items("GL_MAX_CLIP_PLANES >= 8"),
            [ext("GL_MAX_CLIP_PLANES", true)]
        );
        // `!` is consumed even when no `GL_` follows, and the chain goes on with the rest.
        assert_eq!(items("!GLSL >= 1.30").len(), 1);
    }

    #[test]
    fn require_limits() {
        let limit = |name: &str, cmp, value| Requirement::Limit {
            name: name.into(),
            cmp,
            value,
        };
        // getint_limits, matched by prefix; the value is atoi's (0 for no digits).
        assert_eq!(
            items("GL_MAX_VARYING_COMPONENTS >= 48\n  GL_MAX_VERTEX_ATTRIBS > 15\nGL_MAX_VERTEX_UNIFORM_COMPONENTS <= x"),
            [
                limit("GL_MAX_VARYING_COMPONENTS", Comparison::Ge, 48),
                limit("GL_MAX_VERTEX_ATTRIBS", Comparison::Gt, 15),
                limit("GL_MAX_VERTEX_UNIFORM_COMPONENTS", Comparison::Le, 0),
            ]
        );
        // `INT GL_xxx op n`: parse_int reads n with strtoll(.., 0), so hex is hex.
        assert_eq!(
            items("INT GL_MAX_SAMPLES >= 0x10\nINT GL_MAX_TEXTURE_SIZE == -1"),
            [
                limit("GL_MAX_SAMPLES", Comparison::Ge, 16),
                limit("GL_MAX_TEXTURE_SIZE", Comparison::Eq, -1),
            ]
        );
        // Each part of INT is REQUIREd, and a limit needs its comparison: FAIL in order.
        let bad = |body: &str| match items(body).as_slice() {
            [Requirement::Malformed(m)] => m.clone(),
            other => panic!("{body}: {other:?}"),
        };
        assert!(bad("INT 42 >= 1").starts_with("Invalid comparison enum"));
        assert!(bad("INT GL_MAX_SAMPLES 4").starts_with("Invalid comparison operation"));
        assert!(bad("INT GL_MAX_SAMPLES >= lots").starts_with("Invalid comparison value"));
        assert!(bad("GL_MAX_VARYING_COMPONENTS 4").starts_with("Invalid comparison operation"));
        // shader_runner has no FLOAT form: the line is ignored.
        assert!(items("FLOAT GL_MAX_TEXTURE_LOD_BIAS >= 2.0").is_empty());
    }

    #[test]
    fn require_versions() {
        let v = |cmp, num, es, core| VersionReq { cmp, num, es, core };
        // parse_version_comparison: CORE, COMPAT, ES (in that order), then op, major.minor.
        assert_eq!(
            items("GL >= 2.1\nGL ES >= 3.0\nGL CORE >= 3.1\nGL COMPAT >= 3.1\nGL < 3.0"),
            [
                Requirement::Gl(v(Comparison::Ge, 21, false, false)),
                Requirement::Gl(v(Comparison::Ge, 30, true, false)),
                Requirement::Gl(v(Comparison::Ge, 31, false, true)),
                Requirement::Gl(v(Comparison::Ge, 31, false, false)),
                Requirement::Gl(v(Comparison::Lt, 30, false, false)),
            ]
        );
        assert_eq!(
            items("GL ES >= 3.0\nGLSL ES >= 3.00\nGLSL >= 1.20"),
            [
                Requirement::Gl(v(Comparison::Ge, 30, true, false)),
                Requirement::Glsl(v(Comparison::Ge, 300, true, false)),
                Requirement::Glsl(v(Comparison::Ge, 120, false, false)),
            ]
        );
        // parse_required_config's pre-scan: a bad version fails the test before anything is
        // checked, and so does GLSL ES without a GL requirement.
        assert!(parse_require("[require]\nGL_ARB_foo\nGL >= 2\n").is_err());
        let e = parse_require("[require]\nGLSL ES >= 3.00\n").unwrap_err();
        assert!(e.message.contains("specifies no GL requirement"), "{e}");
    }

    #[test]
    fn require_directives() {
        let r = req("SIZE 10 20\ndepthbuffer\nrlimit 0x1000\nSSO ENABLED");
        assert_eq!((r.window, r.depth_buffer, r.spirv), ([10, 20], true, false));
        assert_eq!(
            r.items.iter().map(|l| l.item.clone()).collect::<Vec<_>>(),
            [
                Requirement::Rlimit(4096),
                Requirement::SeparateShaderObjects("SSO ENABLED"),
            ]
        );
        assert_eq!(
            items("SEPARABLE PROGRAM ENABLED"),
            [Requirement::SeparateShaderObjects(
                "SEPARABLE PROGRAM ENABLED"
            )]
        );
        // Both need ENABLED; otherwise no branch applies.
        assert!(items("SSO DISABLED\nSEPARABLE PROGRAM").is_empty());
        // SPIRV YES / ONLY switch to SPIR-V (checked after all lines), NO keeps GLSL, and any
        // other word is "Unknown SPIRV line in [require]" (FAIL).
        assert!(req("SPIRV YES").spirv && req("SPIRV ONLY").spirv);
        assert!(!req("SPIRV NO").spirv && items("SPIRV NO").is_empty());
        assert_eq!(
            items("SPIRV MAYBE"),
            [Requirement::Malformed(
                "Unknown SPIRV line in [require]".into()
            )]
        );
        assert_eq!(
            items("rlimit lots"),
            [Requirement::Malformed(
                "Invalid rlimit argument at: lots".into()
            )]
        );
        assert!(parse_require("[require]\nSIZE 0 10\n").is_err());
    }

    #[test]
    fn stages_skip_before_test_commands() {
        // An ARB assembly test: `ARB_vertex_program` is ignored, the `[vertex program]`
        // section is recorded as a program (its extension is checked when the test runs),
        // and the `parameter` commands are read.
        let t = parse(
            "[require]\nGL >= 1.3\nARB_vertex_program\n\n[vertex program]\n!!ARBvp1.0\nEND\n\n[test]\nparameter local_vp 0 (1.0, 0.0, 0.5, 0.25)\ndraw rect -1 -1 2 2\n",
        )
        .expect("parses");
        assert_eq!(t.unsupported_stage, None);
        assert_eq!(
            t.programs,
            vec![ArbProgram {
                target: gl::VERTEX_PROGRAM_ARB,
                source: "!!ARBvp1.0\nEND\n\n".into(),
                line: 5
            }]
        );
        assert_eq!(
            t.commands[0].item,
            Command::Parameter {
                target: gl::VERTEX_PROGRAM_ARB,
                env: false,
                index: 0,
                value: [1.0, 0.0, 0.5, 0.25]
            }
        );
        // A geometry shader still skips before the commands are read.
        let t =
            parse("[require]\nGLSL >= 1.10\n[geometry shader]\nvoid main() {}\n[test]\nbogus\n")
                .expect("parses");
        assert!(t.commands.is_empty());
        assert_eq!(
            stage_requirement("geometry shader"),
            Some(("GL_ARB_geometry_shader4", Some(32)))
        );
        assert_eq!(stage_requirement("vertex shader"), None);
        // Without such a section, a bad command is still an error.
        assert!(
            parse("[require]\nGL >= 1.3\n[test]\nparameter bogus_vp 0 (1, 0, 0, 0)\n").is_err()
        );
    }

    #[test]
    fn test_section_swallows_headers() {
        let e = parse("[require]\nGLSL >= 1.10\n[test]\n[vertex shader]\n").unwrap_err();
        assert_eq!(e.line, 4);
    }

    #[test]
    fn vertex_data_is_packed() {
        let t = parse(
            "[require]\nGLSL >= 1.10\n[vertex data]\n# c\nvertex/float/2 color/float/vec3 idx/int/1\n\
             0 1   0.5 0.25 1 # row\n2 3   1 1 1  -7\n[test]\n",
        );
        // The `idx` column has 1 int but the first row gives 0 ints before the comment.
        assert!(t.is_err());
        let t = parse(
            "[require]\nGLSL >= 1.10\n[vertex data]\nvertex/float/2 m/float/mat2x3/1 i/ubyte/1\n\
             0 1 2 3 4 255\n[test]\n",
        )
        .expect("parses");
        let vd = t.vertex_data.expect("vertex data").item;
        assert_eq!(vd.stride, 8 + 12 + 1);
        assert_eq!(vd.rows, 1);
        assert_eq!(vd.columns[1].matrix_columns, 2);
        assert_eq!(vd.columns[1].components, 3);
        assert_eq!(vd.columns[1].matrix_column, 1);
        assert_eq!(&vd.bytes[..4], &0.0f32.to_ne_bytes());
        assert_eq!(vd.bytes[20], 255);
        assert!(parse("[require]\nGLSL >= 1.10\n[vertex data]\nv/ubyte/1\n256\n").is_err());
    }

    #[test]
    fn uniform_types() {
        let t = parse(
            "[require]\nGLSL >= 1.10\n[test]\nuniform int tex 0x10\nuniform uint u 1\n\
             uniform mat4 m 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\nuniform ivec3 3 1 2 3\n",
        )
        .expect("parses");
        let v: Vec<UniformValue> = t
            .commands
            .iter()
            .map(|c| match &c.item {
                Command::Uniform(u) => u.value.clone(),
                other => panic!("{other:?}"),
            })
            .collect();
        assert_eq!(v[0], UniformValue::Int(vec![16]));
        assert!(matches!(v[1], UniformValue::NeedsExtension(_)));
        assert!(matches!(
            v[2],
            UniformValue::Matrix {
                cols: 4,
                rows: 4,
                ..
            }
        ));
        assert!(matches!(
            &t.commands[3].item,
            Command::Uniform(UniformSet {
                target: UniformTarget::Location(3),
                ..
            })
        ));
        assert!(parse("[require]\nGLSL >= 1.10\n[test]\nuniform bool b 1\n").is_err());
        assert!(parse("[require]\nGLSL >= 1.10\n[test]\nuniform vec5 b 1\n").is_err());
    }

    #[test]
    fn half_floats() {
        assert_eq!(half_from_f32(1.0), 0x3c00);
        assert_eq!(half_from_f32(-2.0), 0xc000);
        assert_eq!(half_from_f32(65504.0), 0x7bff);
        assert_eq!(half_from_f32(1e6), 0x7c00);
        assert_eq!(half_from_f32(5.960_464_5e-8), 0x0001);
    }

    #[test]
    fn no_panic_on_garbage() {
        for text in [
            "",
            "[",
            "[]",
            "[require",
            "[require]\nGL",
            "[require]\nGLSL >=",
            "[require]\nINT",
            "[require]\nGL_MAX_VARYING_COMPONENTS",
            "[require]\nSIZE 1",
            "[require]\n[test]\nprobe rect rgba (",
            "[require]\n[test]\ntexture rgbw 0 (",
            "[require]\n[vertex data]\n/",
            "[require]\n[vertex data]\na/float/mat9",
            "[require]\n[test]\nuniform mat",
            "[require]\n[test]\nlight",
            "[require]\n[test]\ntexparameter 2D",
            "[require]\n[test]\nclip plane 0",
            "[require]\n\u{feff}\u{0}\n[test]\n\u{1F600}",
        ] {
            let _ = parse(text);
            let _ = parse_require(text);
        }
    }
}
