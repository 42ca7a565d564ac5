//! A linked program: the two stage modules plus the interface tables the engine needs
//! (uniform block layout, active uniforms and attributes with GL's names, the varying map).
//! Produced by the linker; consumed by the JIT (the modules) and the engine (the tables).

use crate::ir::{Module, UniformEntry};

/// The GL type of an active uniform or attribute (`glGetActiveUniform`'s `type`), with the
/// GL enum value as discriminant.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[allow(missing_docs)] // the variants are GL's names
#[repr(u32)]
pub enum GlType {
    Float = 0x1406,
    FloatVec2 = 0x8B50,
    FloatVec3 = 0x8B51,
    FloatVec4 = 0x8B52,
    Int = 0x1404,
    IntVec2 = 0x8B53,
    IntVec3 = 0x8B54,
    IntVec4 = 0x8B55,
    Bool = 0x8B56,
    BoolVec2 = 0x8B57,
    BoolVec3 = 0x8B58,
    BoolVec4 = 0x8B59,
    FloatMat2 = 0x8B5A,
    FloatMat3 = 0x8B5B,
    FloatMat4 = 0x8B5C,
    FloatMat2x3 = 0x8B65,
    FloatMat2x4 = 0x8B66,
    FloatMat3x2 = 0x8B67,
    FloatMat3x4 = 0x8B68,
    FloatMat4x2 = 0x8B69,
    FloatMat4x3 = 0x8B6A,
    Sampler1D = 0x8B5D,
    Sampler2D = 0x8B5E,
    Sampler3D = 0x8B5F,
    SamplerCube = 0x8B60,
    Sampler1DShadow = 0x8B61,
    Sampler2DShadow = 0x8B62,
    Sampler2DRect = 0x8B63,
    Sampler2DRectShadow = 0x8B64,
}

impl GlType {
    /// Number of 32-bit slots of one element (columns * rows for matrices, 1 for samplers).
    pub fn components(self) -> u32 {
        use GlType::*;
        match self {
            Float | Int | Bool => 1,
            FloatVec2 | IntVec2 | BoolVec2 => 2,
            FloatVec3 | IntVec3 | BoolVec3 => 3,
            FloatVec4 | IntVec4 | BoolVec4 | FloatMat2 => 4,
            FloatMat3 => 9,
            FloatMat4 => 16,
            FloatMat2x3 | FloatMat3x2 => 6,
            FloatMat2x4 | FloatMat4x2 => 8,
            FloatMat3x4 | FloatMat4x3 => 12,
            Sampler1D | Sampler2D | Sampler3D | SamplerCube | Sampler1DShadow | Sampler2DShadow
            | Sampler2DRect | Sampler2DRectShadow => 1,
        }
    }

    /// Whether this is a sampler type.
    pub fn is_sampler(self) -> bool {
        (self as u32) >= GlType::Sampler1D as u32
            && (self as u32) <= GlType::Sampler2DRectShadow as u32
    }
}

/// An active uniform as `glGetActiveUniform` reports it. Arrays of structs appear once per
/// element and member (`lights[0].pos`, `lights[1].pos`), as GL requires; an array of a
/// basic type once, with its name ending in `[0]` and its size.
#[derive(Clone, Debug, PartialEq)]
pub struct ActiveUniform {
    /// GL name.
    pub name: String,
    /// GL type.
    pub ty: GlType,
    /// Array size (1 if not an array); for arrays, the highest used index + 1.
    pub size: u32,
    /// The uniform entry holding it ([`Program::uniforms`]).
    pub entry: u32,
    /// The first element of the entry that belongs to it.
    pub first_element: u32,
}

/// Which built-in attribute an input is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[allow(missing_docs)]
pub enum BuiltinAttrib {
    Vertex,
    Normal,
    Color,
    SecondaryColor,
    FogCoord,
    MultiTexCoord(u8),
}

/// An active vertex attribute.
#[derive(Clone, Debug, PartialEq)]
pub struct ActiveAttribute {
    /// GL name (`gl_Vertex`, `height`).
    pub name: String,
    /// GL type.
    pub ty: GlType,
    /// The built-in it is, or `None` for a generic attribute.
    pub builtin: Option<BuiltinAttrib>,
    /// Generic attribute location (assigned by the linker or bound before linking); `None` for
    /// built-ins, except that a user attribute bound to location 0 aliases `gl_Vertex`.
    pub location: Option<u32>,
    /// First flat input slot of the vertex module; a `matN` attribute uses N locations and
    /// `columns * rows` slots.
    pub first_slot: u32,
}

/// How one fragment-stage input slot is fed from the vertex outputs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct VaryingLink {
    /// The fragment module's input slot.
    pub frag_slot: u32,
    /// The vertex module's output slot for front-facing primitives.
    pub front: u32,
    /// The output slot for back-facing primitives when `VERTEX_PROGRAM_TWO_SIDE` is enabled
    /// (`gl_BackColor` for `gl_Color`), if it differs.
    pub back: Option<u32>,
    /// True for the built-in colours, which `glShadeModel(GL_FLAT)` makes flat and which GL
    /// clamps to [0, 1] when written by the vertex shader.
    pub is_color: bool,
}

/// A linked program.
#[derive(Clone, Debug)]
pub struct Program {
    /// The vertex stage.
    pub vertex: Module,
    /// The fragment stage.
    pub fragment: Module,
    /// The uniform block layout. Both modules' `uniforms` tables are this same table, so an
    /// [`crate::ir::Op::Uniform`] entry index means the same in either stage.
    pub uniforms: Vec<UniformEntry>,
    /// Size of the uniform block in 32-bit words (a multiple of 4).
    pub block_words: u32,
    /// The uniform block as linking leaves it (`block_words` words): the values of GLSL 1.20
    /// uniform initialisers, zero everywhere else. `glLinkProgram` resets user uniforms to
    /// these values; state entries are the engine's to fill.
    pub initial_block: Vec<u32>,
    /// Active uniforms, in GL's order.
    pub active_uniforms: Vec<ActiveUniform>,
    /// Active attributes.
    pub attributes: Vec<ActiveAttribute>,
    /// One link per fragment input slot, in slot order.
    pub varyings: Vec<VaryingLink>,
    /// Vertex output slot of `gl_Position.x` (`.y`, `.z`, `.w` follow).
    pub position_slot: u32,
    /// Vertex output slot of `gl_PointSize`, if written.
    pub point_size_slot: Option<u32>,
    /// Vertex output slot of `gl_ClipVertex.x`, if written.
    pub clip_vertex_slot: Option<u32>,
    /// Fragment output slot of `gl_FragDepth`, if written.
    pub frag_depth_slot: Option<u32>,
    /// Whether the fragment stage can discard.
    pub discards: bool,
    /// Number of colour outputs written (1 for `gl_FragColor`, which is broadcast to every
    /// draw buffer; up to `gl_MaxDrawBuffers` for `gl_FragData`).
    pub color_outputs: u32,
    /// True when the program writes `gl_FragColor` (broadcast), false for `gl_FragData`.
    pub broadcast_color: bool,
    /// The link info log (warnings, or errors for a failed link).
    pub info_log: String,
}
