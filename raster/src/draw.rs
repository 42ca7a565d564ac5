//! The description of one draw call, as plain data, and its result.

use crate::abi::{FragmentKernelFn, KernelEnv, VertexKernelFn};
use crate::pipeline_state::{PrimitiveMode, RasterState};
use std::fmt;

/// A vertex kernel and its slot counts.
#[derive(Clone, Copy, Debug)]
pub struct VertexKernel {
    /// The kernel.
    pub func: VertexKernelFn,
    /// Input floats per vertex.
    pub n_inputs: u32,
    /// Output floats per vertex.
    pub n_outputs: u32,
}

/// A fragment kernel and what the rasterizer must know of it.
#[derive(Clone, Copy, Debug)]
pub struct FragmentKernel {
    /// The kernel.
    pub func: FragmentKernelFn,
    /// Number of input planes it reads (must equal the draw's [`Draw::inputs`] length).
    pub n_inputs: u32,
    /// Number of colour outputs it writes (1..=8).
    pub color_outputs: u32,
    /// Writes `gl_FragDepth`: depth comes from `FragQuad::depth` and depth tests run late.
    pub writes_depth: bool,
    /// May discard: tests that write run after the kernel.
    pub discards: bool,
    /// Writes `gl_FragColor`: output 0 goes to every draw buffer.
    pub broadcast: bool,
    /// May be shaded at a coarse rate (the `coarse_shading` knob of the `draft` tier,
    /// `docs/raster.md`): one lane per [`crate::limits::COARSE_PIXEL`] pixels in opaque
    /// draws, its colour broadcast to the pixels it covers; coverage and depth stay per
    /// pixel. The caller vouches that the kernel reads nothing of
    /// the lane layout (no `discard`, no `gl_FragDepth`, no derivatives, no
    /// `gl_FragCoord.xy`) and that its texture lookups do not depend on the level of detail
    /// (`tessera_glsl::coarse`). Error: an input is sampled at the coarse pixel's centre, half a
    /// pixel from the pixel's own in x and in y.
    pub coarse: bool,
}

/// Whether a draw runs the stencil and depth tests before the fragment kernel (and shades
/// only the fragments that pass), as the tile pipeline does: only when the kernel can neither
/// discard nor write `gl_FragDepth` and the alpha test is off, since each of those decides a
/// fragment's fate, or its depth, after shading. Tools that report on a program (`tessera
/// check --report`) call this too, so their answer is the rasterizer's.
pub fn early_fragment_tests(discards: bool, writes_depth: bool, alpha_test: bool) -> bool {
    !discards && !writes_depth && !alpha_test
}

/// A linked pair of kernels with the environment they run in.
#[derive(Clone, Copy, Debug)]
pub struct Program {
    vertex: VertexKernel,
    fragment: FragmentKernel,
    env: KernelEnv,
}

impl Program {
    /// Pairs two kernels with their environment.
    ///
    /// # Safety
    /// The kernels must implement the ABI of `docs/kernel-abi.md` for these counts: the
    /// vertex kernel reads at most `n_inputs` and writes at most `n_outputs` slots of each
    /// group it is given, the fragment kernel reads at most `n_inputs` planes and writes only
    /// its `FragQuad`, both touch no memory but that and what `env` points to, and `env`'s
    /// pointers stay valid for every draw made with this program.
    pub unsafe fn new(vertex: VertexKernel, fragment: FragmentKernel, env: KernelEnv) -> Self {
        Self {
            vertex,
            fragment,
            env,
        }
    }

    /// The vertex kernel.
    pub fn vertex(&self) -> &VertexKernel {
        &self.vertex
    }

    /// The fragment kernel.
    pub fn fragment(&self) -> &FragmentKernel {
        &self.fragment
    }

    /// The kernels' environment.
    pub fn env(&self) -> &KernelEnv {
        &self.env
    }
}

/// Which vertices a draw uses (`glDrawArrays` or `glDrawElements`).
#[derive(Clone, Copy, Debug)]
pub enum Elements<'a> {
    /// Vertices `first .. first + count`.
    Range {
        /// First vertex.
        first: u32,
        /// Number of vertices.
        count: u32,
    },
    /// `GL_UNSIGNED_BYTE` indices.
    U8(&'a [u8]),
    /// `GL_UNSIGNED_SHORT` indices.
    U16(&'a [u16]),
    /// `GL_UNSIGNED_INT` indices.
    U32(&'a [u32]),
}

impl Elements<'_> {
    /// Number of vertices the primitive assembler sees.
    pub fn len(&self) -> usize {
        match *self {
            Self::Range { count, .. } => count as usize,
            Self::U8(i) => i.len(),
            Self::U16(i) => i.len(),
            Self::U32(i) => i.len(),
        }
    }

    /// Whether there are no vertices.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The vertex index of element `i` (`i < len()`).
    #[inline]
    pub(crate) fn get(&self, i: usize) -> u32 {
        match *self {
            Self::Range { first, .. } => first + i as u32,
            Self::U8(ix) => u32::from(ix[i]),
            Self::U16(ix) => u32::from(ix[i]),
            Self::U32(ix) => ix[i],
        }
    }
}

/// Where the vertex kernel puts the values the rasterizer itself needs (output slot numbers;
/// the position takes four consecutive slots).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct VertexOutputs {
    /// First of four slots holding `gl_Position` (clip coordinates).
    pub position: u32,
    /// The slot of `gl_PointSize`, if the kernel writes it.
    pub point_size: Option<u32>,
    /// First of four slots of `gl_ClipVertex`, if the kernel writes it; user clip planes use
    /// the position otherwise.
    pub clip_vertex: Option<u32>,
}

/// Where fragment input slot `i` comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct FragInput {
    /// The vertex output slot read for front-facing primitives (and always without
    /// two-sided colour).
    pub front: u32,
    /// The slot read for back-facing polygons when [`RasterState::two_side`] is on.
    pub back: Option<u32>,
    /// A colour: constant over the primitive (the provoking vertex's value) under flat
    /// shading.
    pub color: bool,
    /// Clamped to [0, 1] per vertex before interpolation (`GL_CLAMP_VERTEX_COLOR`).
    pub clamp: bool,
    /// Replaced, for points drawn as sprites ([`crate::pipeline_state::PointState::sprite`]),
    /// by component `c` of `(s, t, 0, 1)`, where `(s, t)` is `gl_PointCoord`
    /// (`GL_COORD_REPLACE` of a texture coordinate set).
    pub sprite_coord: Option<u8>,
}

/// One draw call.
#[derive(Clone, Copy, Debug)]
pub struct Draw<'a> {
    /// The kernels.
    pub program: &'a Program,
    /// Vertex attributes, `n_inputs` floats per vertex: vertex `v` slot `s` is at
    /// `vertices[v * n_inputs + s]`.
    pub vertices: &'a [f32],
    /// The vertices used, in order.
    pub elements: Elements<'a>,
    /// How they form primitives.
    pub mode: PrimitiveMode,
    /// Position, point size and clip vertex slots.
    pub outputs: VertexOutputs,
    /// The fragment kernel's input slots.
    pub inputs: &'a [FragInput],
    /// Per element position (`elements.len()` entries): whether the vertex there begins a
    /// boundary edge of its polygon (`glEdgeFlag`), read for `Triangles`, `Quads` and `Polygon`
    /// under a point or line [`RasterState::polygon_mode`]; `None` is all boundary.
    pub edge_flags: Option<&'a [bool]>,
    /// Everything else.
    pub state: &'a RasterState,
    /// Loop back-edges each kernel task may take (one task shades a group of vertices or one
    /// tile), so whether a draw exceeds the budget does not depend on the thread count.
    pub loop_budget: i64,
}

/// Counters of one draw.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DrawStats {
    /// Vertices the vertex kernel shaded (reuse makes this at most the element count,
    /// padding lanes excluded).
    pub vertices_shaded: u64,
    /// Primitives assembled.
    pub primitives: u64,
    /// Primitives dropped before rasterization: culled, clipped away, degenerate or with
    /// non-finite coordinates.
    pub primitives_dropped: u64,
    /// Triangles, lines and points rasterized after clipping.
    pub primitives_rasterized: u64,
    /// Fragment kernel calls (4x2 blocks).
    pub fragment_calls: u64,
    /// Fragments that reached the framebuffer stage (covered, not discarded).
    pub fragments: u64,
}

impl DrawStats {
    /// Adds the counters of `o` (the passes of one draw, such as the samples of a
    /// multisample framebuffer drawn one after another).
    pub fn add(&mut self, o: &DrawStats) {
        self.vertices_shaded += o.vertices_shaded;
        self.primitives += o.primitives;
        self.primitives_dropped += o.primitives_dropped;
        self.primitives_rasterized += o.primitives_rasterized;
        self.fragment_calls += o.fragment_calls;
        self.fragments += o.fragments;
    }
}

/// Why a draw failed. Validation errors are reported before anything is drawn; a loop limit
/// is reported after the draw (whose pixels are then unspecified).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum DrawError {
    /// A kernel ran out of loop budget (`STATUS_LOOP_LIMIT`).
    LoopLimit,
    /// Element `position` refers to vertex `index`, but only `vertex_count` exist.
    IndexOutOfRange {
        /// Position in the element list.
        position: usize,
        /// The index found there.
        index: u32,
        /// Vertices in the vertex data.
        vertex_count: usize,
    },
    /// The vertex data is not a whole number of vertices of `n_inputs` floats.
    RaggedVertexData {
        /// Floats given.
        len: usize,
        /// Floats per vertex.
        n_inputs: u32,
    },
    /// More elements than [`crate::limits::MAX_DRAW_VERTICES`].
    TooManyVertices(usize),
    /// A slot count or slot number is out of range; the message names it.
    BadSlot(String),
    /// The fragment kernel expects a different number of inputs than the draw maps.
    InputCountMismatch {
        /// What the kernel reads.
        kernel: u32,
        /// What the draw's input map provides.
        draw: usize,
    },
    /// Raster state outside what is supported; the message names it.
    BadState(String),
}

impl fmt::Display for DrawError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::LoopLimit => write!(f, "loop iteration limit exceeded"),
            Self::IndexOutOfRange {
                position,
                index,
                vertex_count,
            } => write!(
                f,
                "element {position} is vertex {index}, but the draw has {vertex_count} vertices"
            ),
            Self::RaggedVertexData { len, n_inputs } => write!(
                f,
                "vertex data has {len} floats, not a multiple of {n_inputs} inputs per vertex"
            ),
            Self::TooManyVertices(n) => write!(
                f,
                "{n} elements exceed the limit of {} per draw",
                crate::limits::MAX_DRAW_VERTICES
            ),
            Self::BadSlot(m) | Self::BadState(m) => f.write_str(m),
            Self::InputCountMismatch { kernel, draw } => write!(
                f,
                "fragment kernel reads {kernel} inputs but the draw maps {draw}"
            ),
        }
    }
}

impl std::error::Error for DrawError {}
