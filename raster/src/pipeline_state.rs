//! Raster state: everything of GL's state machine that acts after vertex shading, as plain
//! data. Names and defaults follow the GL 2.1 specification; `Default` is GL's initial
//! state except for the viewport, which has no size-independent default.

/// How vertices are assembled into primitives (`glBegin`/`glDrawArrays` modes).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PrimitiveMode {
    /// `GL_POINTS`
    Points,
    /// `GL_LINES`
    Lines,
    /// `GL_LINE_STRIP`
    LineStrip,
    /// `GL_LINE_LOOP`
    LineLoop,
    /// `GL_TRIANGLES`
    Triangles,
    /// `GL_TRIANGLE_STRIP`
    TriangleStrip,
    /// `GL_TRIANGLE_FAN`
    TriangleFan,
    /// `GL_QUADS`
    Quads,
    /// `GL_QUAD_STRIP`
    QuadStrip,
    /// `GL_POLYGON`
    Polygon,
}

/// A rectangle of window pixels; `x, y` is the lower-left corner (GL window coordinates).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub struct Rect {
    /// Left column.
    pub x: i32,
    /// Bottom row.
    pub y: i32,
    /// Width in pixels (negative is treated as empty).
    pub width: i32,
    /// Height in pixels (negative is treated as empty).
    pub height: i32,
}

impl Rect {
    /// A rectangle from its lower-left corner and size.
    pub const fn new(x: i32, y: i32, width: i32, height: i32) -> Self {
        Self {
            x,
            y,
            width,
            height,
        }
    }
}

/// `glDepthRange`: window depth = `z_ndc * (far - near) / 2 + (far + near) / 2`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DepthRange {
    /// Depth of the near plane, clamped to [0, 1] when used.
    pub near: f64,
    /// Depth of the far plane, clamped to [0, 1] when used.
    pub far: f64,
}

impl Default for DepthRange {
    fn default() -> Self {
        Self {
            near: 0.0,
            far: 1.0,
        }
    }
}

/// `glCullFace`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CullFace {
    /// Cull front-facing polygons.
    Front,
    /// Cull back-facing polygons.
    Back,
    /// Cull every polygon (points and lines are still drawn).
    FrontAndBack,
}

/// `glFrontFace`: the winding, in window coordinates, of front-facing polygons.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum FrontFace {
    /// Counter-clockwise (GL's default).
    #[default]
    Ccw,
    /// Clockwise.
    Cw,
}

/// `glShadeModel`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum ShadeModel {
    /// Colours are interpolated.
    #[default]
    Smooth,
    /// Colour inputs take the value of the primitive's provoking vertex.
    Flat,
}

/// A comparison for the alpha, stencil and depth tests: `fragment FUNC stored`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum CompareFunc {
    /// Never passes.
    Never,
    /// Passes if the incoming value is less.
    #[default]
    Less,
    /// Passes if equal.
    Equal,
    /// Passes if less or equal.
    Lequal,
    /// Passes if greater.
    Greater,
    /// Passes if not equal.
    Notequal,
    /// Passes if greater or equal.
    Gequal,
    /// Always passes.
    Always,
}

impl CompareFunc {
    /// `a FUNC b`.
    #[inline]
    pub fn test<T: PartialOrd>(self, a: T, b: T) -> bool {
        match self {
            Self::Never => false,
            Self::Less => a < b,
            Self::Equal => a == b,
            Self::Lequal => a <= b,
            Self::Greater => a > b,
            Self::Notequal => a != b,
            Self::Gequal => a >= b,
            Self::Always => true,
        }
    }
}

/// `glAlphaFunc`, applied to the alpha of colour output 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AlphaTest {
    /// The comparison `alpha FUNC reference`.
    pub func: CompareFunc,
    /// The reference value, clamped to [0, 1] when used.
    pub reference: f32,
}

/// `glStencilOp` actions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum StencilOp {
    /// Keep the stored value.
    #[default]
    Keep,
    /// Store zero.
    Zero,
    /// Store the reference value.
    Replace,
    /// Increment, saturating at the maximum.
    Incr,
    /// Decrement, saturating at zero.
    Decr,
    /// Bitwise invert.
    Invert,
    /// Increment, wrapping to zero.
    IncrWrap,
    /// Decrement, wrapping to the maximum.
    DecrWrap,
}

/// Stencil state of one face (`glStencilFuncSeparate`, `glStencilOpSeparate`,
/// `glStencilMaskSeparate`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct StencilFace {
    /// `(reference & value_mask) FUNC (stored & value_mask)`.
    pub func: CompareFunc,
    /// The reference value; clamped to [0, 255] for the 8-bit stencil buffer.
    pub reference: i32,
    /// Mask applied to both sides of the comparison.
    pub value_mask: u32,
    /// Bits of the stored value that may change.
    pub write_mask: u32,
    /// Action when the stencil test fails.
    pub fail: StencilOp,
    /// Action when the stencil test passes and the depth test fails.
    pub depth_fail: StencilOp,
    /// Action when both pass (or depth testing is disabled).
    pub depth_pass: StencilOp,
}

impl Default for StencilFace {
    fn default() -> Self {
        Self {
            func: CompareFunc::Always,
            reference: 0,
            value_mask: !0,
            write_mask: !0,
            fail: StencilOp::Keep,
            depth_fail: StencilOp::Keep,
            depth_pass: StencilOp::Keep,
        }
    }
}

/// Stencil test state; points and lines use the front state.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub struct StencilState {
    /// For front-facing polygons, points and lines.
    pub front: StencilFace,
    /// For back-facing polygons.
    pub back: StencilFace,
}

/// Depth test state (`glDepthFunc`, `glDepthMask`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub struct DepthState {
    /// The comparison `incoming FUNC stored`.
    pub func: CompareFunc,
    /// Whether passing fragments write their depth.
    pub write: bool,
}

/// `glBlendFunc` factors (GL 2.0, with the imaging subset's constant colour).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BlendFactor {
    /// (0, 0, 0, 0)
    Zero,
    /// (1, 1, 1, 1)
    One,
    /// Source colour.
    SrcColor,
    /// 1 - source colour.
    OneMinusSrcColor,
    /// Destination colour.
    DstColor,
    /// 1 - destination colour.
    OneMinusDstColor,
    /// Source alpha.
    SrcAlpha,
    /// 1 - source alpha.
    OneMinusSrcAlpha,
    /// Destination alpha.
    DstAlpha,
    /// 1 - destination alpha.
    OneMinusDstAlpha,
    /// The blend constant colour.
    ConstantColor,
    /// 1 - the blend constant colour.
    OneMinusConstantColor,
    /// The blend constant's alpha.
    ConstantAlpha,
    /// 1 - the blend constant's alpha.
    OneMinusConstantAlpha,
    /// `min(As, 1 - Ad)` for RGB, 1 for alpha.
    SrcAlphaSaturate,
}

/// `glBlendEquation` modes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum BlendEquation {
    /// `s * sf + d * df`
    #[default]
    Add,
    /// `s * sf - d * df`
    Subtract,
    /// `d * df - s * sf`
    ReverseSubtract,
    /// `min(s, d)` (factors ignored)
    Min,
    /// `max(s, d)` (factors ignored)
    Max,
}

/// `glLogicOp`: the bitwise operation of source `s` and destination `d` that replaces
/// blending on fixed-point colour buffers (GL 2.1 section 4.1.10, table 4.5).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LogicOp {
    /// 0.
    Clear,
    /// s & d.
    And,
    /// s & !d.
    AndReverse,
    /// s.
    Copy,
    /// !s & d.
    AndInverted,
    /// d.
    Noop,
    /// s ^ d.
    Xor,
    /// s | d.
    Or,
    /// !(s | d).
    Nor,
    /// !(s ^ d).
    Equiv,
    /// !d.
    Invert,
    /// s | !d.
    OrReverse,
    /// !s.
    CopyInverted,
    /// !s | d.
    OrInverted,
    /// !(s & d).
    Nand,
    /// All ones.
    Set,
}

impl LogicOp {
    /// The operation on one byte of source and destination.
    #[inline]
    pub fn apply(self, s: u8, d: u8) -> u8 {
        use LogicOp::*;
        match self {
            Clear => 0,
            And => s & d,
            AndReverse => s & !d,
            Copy => s,
            AndInverted => !s & d,
            Noop => d,
            Xor => s ^ d,
            Or => s | d,
            Nor => !(s | d),
            Equiv => !(s ^ d),
            Invert => !d,
            OrReverse => s | !d,
            CopyInverted => !s,
            OrInverted => !s | d,
            Nand => !(s & d),
            Set => 0xff,
        }
    }
}

/// Blending state (`glBlendFuncSeparate`, `glBlendEquationSeparate`, `glBlendColor`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BlendState {
    /// Source factor for RGB.
    pub src_rgb: BlendFactor,
    /// Destination factor for RGB.
    pub dst_rgb: BlendFactor,
    /// Source factor for alpha.
    pub src_alpha: BlendFactor,
    /// Destination factor for alpha.
    pub dst_alpha: BlendFactor,
    /// Equation for RGB.
    pub eq_rgb: BlendEquation,
    /// Equation for alpha.
    pub eq_alpha: BlendEquation,
    /// The constant colour (clamped to [0, 1] for fixed-point buffers).
    pub color: [f32; 4],
}

impl Default for BlendState {
    fn default() -> Self {
        Self {
            src_rgb: BlendFactor::One,
            dst_rgb: BlendFactor::Zero,
            src_alpha: BlendFactor::One,
            dst_alpha: BlendFactor::Zero,
            eq_rgb: BlendEquation::Add,
            eq_alpha: BlendEquation::Add,
            color: [0.0; 4],
        }
    }
}

/// `GL_POINT_SPRITE_COORD_ORIGIN`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum PointOrigin {
    /// `gl_PointCoord.t` is 0 at the top of the point (GL's default).
    #[default]
    UpperLeft,
    /// `gl_PointCoord.t` is 0 at the bottom.
    LowerLeft,
}

/// Point rasterization state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointState {
    /// `GL_POINT_SMOOTH`: a disc of diameter `size` whose coverage of each pixel multiplies
    /// the fragment's alpha (not with [`PointState::sprite`], which draws squares).
    pub smooth: bool,
    /// `glPointSize`.
    pub size: f32,
    /// `GL_VERTEX_PROGRAM_POINT_SIZE`: take the size from the vertex kernel's point-size
    /// output (when the draw names one).
    pub program_size: bool,
    /// `GL_POINT_SPRITE`: unrounded square points with `gl_PointCoord`.
    pub sprite: bool,
    /// `GL_POINT_SPRITE_COORD_ORIGIN`.
    pub origin: PointOrigin,
}

impl Default for PointState {
    fn default() -> Self {
        Self {
            smooth: false,
            size: 1.0,
            program_size: false,
            sprite: false,
            origin: PointOrigin::UpperLeft,
        }
    }
}

/// `glPolygonMode` of one face: how its polygons are rasterized.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum PolygonMode {
    /// The vertices that begin a boundary edge, as points.
    Point,
    /// The boundary edges, as lines.
    Line,
    /// The interior (GL's default).
    #[default]
    Fill,
}

/// `glPolygonOffset` and its three enables. The offset of a polygon is
/// `factor * DZ + r * units`, where `DZ` is the larger of `|dz/dx|` and `|dz/dy|` of its
/// window-space depth plane (GL 2.1 section 3.5.5 allows this for the exact gradient length;
/// llvmpipe does the same) and `r` is the minimum resolvable difference of the depth buffer:
/// `1 / (2^24 - 1)` (one step) for 24-bit depth, `2^(e - 23)` for float depth with `e` the
/// exponent of the polygon's largest depth (for filled triangles approximated from the depth
/// at their bounding box's corner pixels, see `Setup::offset_filled`).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct PolygonOffset {
    /// Multiplies the depth slope.
    pub factor: f32,
    /// Multiplies the minimum resolvable difference.
    pub units: f32,
    /// `GL_POLYGON_OFFSET_POINT`: polygons drawn as points are offset.
    pub point: bool,
    /// `GL_POLYGON_OFFSET_LINE`: polygons drawn as lines are offset.
    pub line: bool,
    /// `GL_POLYGON_OFFSET_FILL`: filled polygons are offset.
    pub fill: bool,
}

/// `glLineStipple` with `GL_LINE_STIPPLE` on: fragment `n` of a line (counted from its first
/// fragment, and on through the segments of a strip or loop) is drawn when bit
/// `(n / factor) % 16` of `pattern` is set.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct LineStipple {
    /// Repeat count of each bit, clamped to [1, 256] when used.
    pub factor: u32,
    /// The 16-bit pattern, least significant bit first.
    pub pattern: u16,
}

/// Line rasterization state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineState {
    /// `glLineWidth`, clamped to [1, [`crate::limits::MAX_LINE_WIDTH`]] when used; aliased
    /// lines round it to an integer (GL 2.1 section 3.4.2.1).
    pub width: f32,
    /// `GL_LINE_SMOOTH`: the line is a `width`-wide rectangle whose coverage of each pixel
    /// multiplies the fragment's alpha.
    pub smooth: bool,
    /// `GL_LINE_STIPPLE`.
    pub stipple: Option<LineStipple>,
}

impl Default for LineState {
    fn default() -> Self {
        Self {
            width: 1.0,
            smooth: false,
            stipple: None,
        }
    }
}

/// All raster state of a draw. `None` means the corresponding `glEnable` is off.
#[derive(Clone, Debug, PartialEq)]
pub struct RasterState {
    /// `glViewport`.
    pub viewport: Rect,
    /// Added to window x and y after the viewport transform, in pixels: a multisample
    /// framebuffer is drawn once per sample with each pixel centre moved onto that sample's
    /// position (a shift of `0.5 - position`; multiples of 1/8 are exact on the sub-pixel
    /// grid). Zero for a single-sample framebuffer.
    pub window_offset: [f32; 2],
    /// `glDepthRange`.
    pub depth_range: DepthRange,
    /// `GL_CULL_FACE` and `glCullFace`.
    pub cull: Option<CullFace>,
    /// `glFrontFace`.
    pub front_face: FrontFace,
    /// `glShadeModel`.
    pub shade_model: ShadeModel,
    /// `GL_VERTEX_PROGRAM_TWO_SIDE`: back-facing polygons take inputs from their back slots.
    pub two_side: bool,
    /// `glClipPlane` equations in clip coordinates of enabled planes; a point `p` (the clip
    /// vertex, or the position) is kept where `dot(plane, p) >= 0`. At most
    /// [`crate::limits::MAX_CLIP_PLANES`].
    pub clip_planes: Vec<[f32; 4]>,
    /// Point size and sprites.
    pub point: PointState,
    /// Line width, smoothing and stipple.
    pub line: LineState,
    /// `glPolygonMode` of front- and back-facing polygons.
    pub polygon_mode: [PolygonMode; 2],
    /// `glPolygonOffset`.
    pub polygon_offset: PolygonOffset,
    /// `GL_POLYGON_STIPPLE` and `glPolygonStipple`: a fragment of a filled polygon at window
    /// `(x, y)` is drawn when bit `x % 32` of row `y % 32` is set.
    pub polygon_stipple: Option<[u32; 32]>,
    /// `GL_SCISSOR_TEST` and `glScissor`.
    pub scissor: Option<Rect>,
    /// `GL_SAMPLE_ALPHA_TO_COVERAGE` for the pass of one sample of a multisample
    /// framebuffer: a fragment whose alpha (colour output 0, clamped to [0, 1]) is below
    /// this is not covered at that sample. The multisample operations come before the
    /// alpha test (GL 2.1 section 4.1.3).
    pub alpha_to_coverage: Option<f32>,
    /// `GL_SAMPLE_ALPHA_TO_ONE` (multisample framebuffers only): every colour output's alpha
    /// becomes 1 after alpha-to-coverage, before the alpha test.
    pub alpha_to_one: bool,
    /// `GL_ALPHA_TEST` and `glAlphaFunc`.
    pub alpha_test: Option<AlphaTest>,
    /// `GL_STENCIL_TEST` and the stencil functions.
    pub stencil: Option<StencilState>,
    /// `GL_DEPTH_TEST`, `glDepthFunc` and `glDepthMask`.
    pub depth: Option<DepthState>,
    /// `GL_BLEND` and the blend functions.
    pub blend: Option<BlendState>,
    /// `GL_COLOR_LOGIC_OP` and `glLogicOp`: on RGBA8 buffers it replaces blending; float
    /// buffers blend as if it were off (logic ops are defined on fixed-point values only).
    pub logic_op: Option<LogicOp>,
    /// `glColorMask` (R, G, B, A), for every draw buffer.
    pub color_mask: [bool; 4],
    /// Bit `i`: colour buffer `i` of the framebuffer is written (`glDrawBuffers`).
    pub draw_buffers: u32,
    /// Fragment colours (and the blend constant) are clamped to [0, 1] before blending into
    /// floating-point colour buffers too (`ARB_color_buffer_float`'s fragment clamp; RGBA8
    /// buffers are always clamped, as their conversion requires).
    pub clamp_fragment_color: bool,
    /// The `integer_color` approximation (`tessera_jit::Knobs::integer_color`) on the
    /// whole-block path into RGBA8 buffers: the colour conversion adds 1/2 and truncates in
    /// f32 (`crate::block::rgba8_nearest`) and blending is unorm8 arithmetic with 16-bit
    /// intermediates, within 2/255 of GL's formula per channel (`crate::blend::IntBlend`).
    /// Off: GL's conversion and the f32 blend.
    pub integer_color: bool,
}

impl Default for RasterState {
    fn default() -> Self {
        Self {
            viewport: Rect::new(0, 0, 0, 0),
            window_offset: [0.0; 2],
            depth_range: DepthRange::default(),
            cull: None,
            front_face: FrontFace::Ccw,
            shade_model: ShadeModel::Smooth,
            two_side: false,
            clip_planes: Vec::new(),
            point: PointState::default(),
            line: LineState::default(),
            polygon_mode: [PolygonMode::Fill; 2],
            polygon_offset: PolygonOffset::default(),
            polygon_stipple: None,
            scissor: None,
            alpha_to_coverage: None,
            alpha_to_one: false,
            alpha_test: None,
            stencil: None,
            depth: None,
            blend: None,
            logic_op: None,
            color_mask: [true; 4],
            draw_buffers: 1,
            clamp_fragment_color: false,
            integer_color: false,
        }
    }
}
