//! Culling of static geometry before vertex shading: a draw of `GL_TRIANGLES` from buffer
//! objects whose positions the vertex stage provably transforms by a uniform matrix
//! ([`tessera_glsl::affine`]) is split into clusters of triangles with a BVH over them
//! ([`bvh`], cached on the vertex buffer object); at each draw the clusters that cannot
//! produce a fragment are dropped, and only the survivors' vertices are fetched, shaded and
//! set up, in their original order, so the image is bit-identical.
//!
//! A cluster is dropped when its attribute-space box is
//!
//! - outside one clip-volume plane (`-w <= x, y, z <= w`), or one enabled user clip plane
//!   (in the clip space of `gl_Position`, or through `gl_ClipVertex` when the program writes
//!   it as an affine function of the same attribute; otherwise the user planes are not used):
//!   a triangle whose three vertices are outside one plane is clipped away entirely;
//! - outside the scissor rectangle widened by one pixel, as a half-space in clip space
//!   (`x_w < s_x` is `x - k w < 0` for `w > 0`; points with `w <= 0` are clipped anyway, so the
//!   linear test needs no case for them): every pixel centre such a triangle covers fails the
//!   scissor test;
//! - wholly of the facing `glCullFace` culls, by its normal cone (below).
//!
//! Every test carries a relative margin far above the `f32` rounding of the shader's
//! `M * a` (see [`bvh`]). Facing: with clip rows `x, y, w` of the map as `B x + t`
//! (a vertex array of w = 1), the window-space area of a triangle with object normal `n`
//! has the sign of `n . (det(B) x + cof(B)^T t)` for any of its vertices `x` (the
//! determinant of its three `(x, y, w)` clip vectors, which clipping preserves), so a cone
//! holding every `n` and a box holding every `x` prove one facing for the whole cluster.
//! Slivers (which subpixel snapping may flip) leave their cluster without a cone.
//!
//! A draw where at least 90 % of the clusters survive is drawn whole
//! ([`KEEP_ALL_NUMERATOR`]): its compacted list would make the vertex fetch sparse for a
//! handful of saved vertices.
//!
//! Feedback and selection (`glRenderMode`) use the same BVH: they record the primitives that
//! clipping and facing leave, so the same clusters can go, except by the scissor, which they
//! do not apply. A `gluPickMatrix` pick volume is part of the projection, so whole clusters
//! outside it are dropped before the exact per-primitive test.
//!
//! Off (the draw goes through unchanged, and [`CullReport::skipped`] says why): the switch
//! ([`Context::set_cull`]), primitives other than separate triangles,
//! polygon modes other than fill or polygon stipple, draws under [`MIN_TRIANGLES`], indices
//! in client memory, positions not from a buffer object, a vertex stage without the proof,
//! a non-finite matrix, an exhausted memory budget. Occlusion queries and stencil operations
//! need no exception: a dropped triangle would have produced no fragment, so it neither
//! counts nor touches the stencil buffer (hierarchical-Z occlusion, which would need both,
//! is not implemented).
//!
//! Cache: on the position buffer object, keyed by the array layout and the triangles' source
//! (a range of `glDrawArrays`, or the element buffer's identity and generation, offset, type
//! and count), at most [`ENTRIES_PER_BUFFER`] entries; every edit of the buffer
//! (`glBufferData`, `glBufferSubData`, `glMapBuffer`/`glUnmapBuffer`, pixel packs) empties it,
//! and deleting the buffer frees it. All contexts together hold at most [`MEMORY_BUDGET`]
//! bytes ([`memory_in_use`]).

pub(crate) mod bvh;

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use tessera_glsl::affine::{vertex_affinity, AffineMap, VertexAffinity};
use tessera_glsl::program::Program;
use tessera_raster::pipeline_state as rs;

use crate::attribs::{ArraySource, ArraySpec, AttribType};
use crate::context::Context;
use crate::error::GlError;
use crate::fetch::{extend_indices, index_range, index_size, Feed};
use crate::gl::{GLenum, GLuint};
use bvh::{ClusterBvh, Facing, Fate, Plane};

/// Draws with fewer triangles are not culled: their BVH would cost more than it saves.
pub const MIN_TRIANGLES: usize = 4096;

/// A draw keeps all its triangles when at least this fraction of its clusters survive
/// (`KEEP_ALL_NUMERATOR / KEEP_ALL_DENOMINATOR`): compacting the element list makes the
/// vertex fetch sparse, which cost the tutorial's torus (1 of 157 clusters culled) 4 % of
/// its frame.
pub const KEEP_ALL_NUMERATOR: u64 = 9;
/// See [`KEEP_ALL_NUMERATOR`].
pub const KEEP_ALL_DENOMINATOR: u64 = 10;

/// Bytes all cached cluster BVHs may hold together.
pub const MEMORY_BUDGET: usize = 256 << 20;

/// BVHs kept per buffer object (for different element ranges or layouts).
pub const ENTRIES_PER_BUFFER: usize = 4;

static MEMORY: AtomicUsize = AtomicUsize::new(0);

/// Bytes held by the cached cluster BVHs of all contexts.
pub fn memory_in_use() -> usize {
    MEMORY.load(Ordering::Relaxed)
}

/// What culling did for one draw ([`Context::last_cull_report`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CullReport {
    /// Why culling did not apply, `None` when it did.
    pub skipped: Option<String>,
    /// Clusters of the draw.
    pub clusters: u32,
    /// Clusters whose own box (or cone) was tested; the others were decided by a BVH node.
    pub tested: u32,
    /// Clusters drawn.
    pub drawn: u32,
    /// Clusters dropped outside the clip volume.
    pub frustum: u32,
    /// Clusters dropped outside a user clip plane.
    pub clip_plane: u32,
    /// Clusters dropped outside the scissor rectangle.
    pub scissor: u32,
    /// Clusters dropped as wholly back- (or front-) facing and culled.
    pub back_face: u32,
    /// Triangles of the draw, and of them drawn.
    pub triangles: u64,
    /// Triangles drawn.
    pub triangles_drawn: u64,
    /// Whether this draw built the BVH (else it came from the cache).
    pub built: bool,
    /// The BVH's build time.
    pub build_time: Duration,
    /// The BVH's size in bytes.
    pub bvh_bytes: usize,
    /// Conditions that limited culling without turning it off (user clip planes without a
    /// provable `gl_ClipVertex`, a vertex array with varying w and so no facing test).
    pub notes: Vec<String>,
}

/// One line, as `tessera render` prints it: `not applied (why)`, or the counts.
impl std::fmt::Display for CullReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.skipped {
            Some(why) => write!(f, "not applied ({why})"),
            None => write!(
                f,
                "{} clusters, {} tested, {} drawn; culled {} frustum, {} clip plane, {} \
                 scissor, {} facing; {} of {} triangles drawn; BVH {} bytes, built in {:.2} ms",
                self.clusters,
                self.tested,
                self.drawn,
                self.frustum,
                self.clip_plane,
                self.scissor,
                self.back_face,
                self.triangles_drawn,
                self.triangles,
                self.bvh_bytes,
                self.build_time.as_secs_f64() * 1e3
            ),
        }
    }
}

impl CullReport {
    fn skipped(why: impl Into<String>) -> Self {
        Self {
            skipped: Some(why.into()),
            ..Self::default()
        }
    }
}

/// The triangles of a draw as the draw path knows them.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Triangles {
    /// `glDrawArrays(first, count)`.
    Arrays { first: u32, count: u32 },
    /// `glDrawElements` with the element list already read, `source` when it came from an
    /// element buffer; or, when `deferred`, checked but not read (culling reads what it
    /// keeps, and the whole list when it does not apply).
    Elements {
        source: Option<ElementSource>,
        deferred: bool,
    },
}

/// Where an element list was read from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct ElementSource {
    pub buffer: GLuint,
    pub offset: usize,
    pub ty: GLenum,
    pub count: usize,
}

/// What the draw path does after [`Context::cull_draw`].
#[derive(Debug, PartialEq, Eq)]
pub(crate) enum Outcome {
    /// Draw as given.
    Unchanged,
    /// Draw the element list now in the index scratch (the survivors, in order).
    Compacted,
    /// Nothing can produce a fragment.
    Empty,
}

/// The cache key of one mesh (the buffer object holding it is implied).
#[derive(Clone, Debug, PartialEq, Eq)]
struct MeshKey {
    generation: u64,
    offset: usize,
    stride: usize,
    size: i32,
    ty: AttribType,
    normalized: bool,
    triangles: TriKey,
}

#[derive(Clone, Debug, PartialEq, Eq)]
enum TriKey {
    Arrays {
        first: u32,
        count: u32,
    },
    Elements {
        id: u64,
        generation: u64,
        source: ElementSource,
    },
}

/// A cached BVH; its bytes count against [`MEMORY_BUDGET`] until dropped.
#[derive(Debug)]
struct Entry {
    bvh: ClusterBvh,
    bytes: usize,
    /// The largest vertex index an element draw's triangles use (its array bounds check;
    /// 0 for array draws).
    max_index: u32,
}

impl Drop for Entry {
    fn drop(&mut self) {
        MEMORY.fetch_sub(self.bytes, Ordering::Relaxed);
    }
}

/// The BVHs cached on one buffer object. A copy (the copy-on-write of an edit, see
/// [`crate::share`]) starts empty: the copy is about to change.
#[derive(Default)]
pub(crate) struct CacheSlot(Mutex<Vec<(MeshKey, Arc<Entry>)>>);

impl Clone for CacheSlot {
    fn clone(&self) -> Self {
        Self::default()
    }
}

impl std::fmt::Debug for CacheSlot {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let n = self.0.lock().map_or(0, |v| v.len());
        write!(f, "CacheSlot({n} entries)")
    }
}

impl CacheSlot {
    /// Drops every entry (the buffer's contents changed).
    pub fn clear(&self) {
        if let Ok(mut v) = self.0.lock() {
            v.clear();
        }
    }

    fn get(&self, key: &MeshKey) -> Option<Arc<Entry>> {
        let mut v = self.0.lock().ok()?;
        let i = v.iter().position(|(k, _)| k == key)?;
        let hit = v.remove(i);
        let e = hit.1.clone();
        v.insert(0, hit);
        Some(e)
    }

    fn put(&self, key: MeshKey, e: Arc<Entry>) {
        if let Ok(mut v) = self.0.lock() {
            v.insert(0, (key, e));
            v.truncate(ENTRIES_PER_BUFFER);
        }
    }
}

/// Per-draw buffers of the culling pass, and the last draw's report.
#[derive(Debug, Default)]
pub(crate) struct CullScratch {
    pub report: CullReport,
    fates: Vec<Fate>,
}

/// The proof for an executable's program, computed once.
pub(crate) fn affinity<'a>(
    cell: &'a std::sync::OnceLock<VertexAffinity>,
    p: &Program,
) -> &'a VertexAffinity {
    cell.get_or_init(|| vertex_affinity(p))
}

impl Context {
    /// Turns culling before vertex shading on or off ([`crate::ContextOptions::cull`]).
    /// Images are the same either way; only the time to draw them differs.
    pub fn set_cull(&mut self, on: bool) {
        self.output.cull = on;
    }

    /// Whether culling before vertex shading is on.
    pub fn cull(&self) -> bool {
        self.output.cull
    }

    /// What culling did for the last draw that reached the rasterizer (or why it did not
    /// apply).
    pub fn last_cull_report(&self) -> &CullReport {
        &self.output.scratch.cull.report
    }

    /// Decides and applies culling for a draw about to be fetched (see the module
    /// documentation); the report goes to `scratch.report`. `indices` holds the element list
    /// of an element draw (or, deferred, receives it unless the draw is culled) and receives
    /// the compacted list.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn cull_draw(
        &self,
        triangles_mode: bool,
        feedback: bool,
        tris: Triangles,
        program: &Program,
        affinity: &VertexAffinity,
        block: &[f32],
        state: &rs::RasterState,
        indices: &mut Vec<u32>,
        scratch: &mut CullScratch,
    ) -> Result<Outcome, GlError> {
        let outcome = match self.cull_inner(
            triangles_mode,
            feedback,
            tris,
            program,
            affinity,
            block,
            state,
            indices,
            scratch,
        ) {
            Ok(o) => o,
            Err(why) => {
                scratch.report = CullReport::skipped(why);
                Outcome::Unchanged
            }
        };
        if outcome == Outcome::Unchanged {
            if let Triangles::Elements {
                source: Some(source),
                deferred: true,
            } = tris
            {
                self.read_all(source, indices)?;
            }
        }
        Ok(outcome)
    }

    /// Reads a deferred element list whole.
    fn read_all(&self, source: ElementSource, indices: &mut Vec<u32>) -> Result<(), GlError> {
        let bytes = self.element_bytes(source)?;
        indices.clear();
        indices
            .try_reserve(source.count)
            .map_err(|_| GlError::OutOfMemory)?;
        extend_indices(bytes, source.ty, indices);
        Ok(())
    }

    /// The bytes of a deferred element list (checked when the draw was issued).
    fn element_bytes(&self, source: ElementSource) -> Result<&[u8], GlError> {
        let buffer = self
            .buffers
            .data(source.buffer)
            .ok_or(GlError::InvalidOperation)?;
        index_range(buffer, source.offset, source.count, source.ty)
    }

    #[allow(clippy::too_many_arguments)]
    fn cull_inner(
        &self,
        triangles_mode: bool,
        feedback: bool,
        tris: Triangles,
        program: &Program,
        affinity: &VertexAffinity,
        block: &[f32],
        state: &rs::RasterState,
        indices: &mut Vec<u32>,
        scratch: &mut CullScratch,
    ) -> Result<Outcome, String> {
        if !self.output.cull {
            return Err("culling is off".into());
        }
        if !triangles_mode {
            return Err("the primitive is not GL_TRIANGLES".into());
        }
        if state.polygon_mode != [rs::PolygonMode::Fill; 2] {
            return Err("a polygon mode is not GL_FILL".into());
        }
        if state.polygon_stipple.is_some() {
            return Err("polygon stipple is enabled".into());
        }
        let count = match tris {
            Triangles::Arrays { count, .. } => count as usize,
            Triangles::Elements {
                source: Some(s),
                deferred: true,
            } => s.count,
            Triangles::Elements { .. } => indices.len(),
        } / 3;
        if count < MIN_TRIANGLES {
            return Err(format!("fewer than {MIN_TRIANGLES} triangles ({count})"));
        }
        let map = affinity.position.as_ref().map_err(|e| e.clone())?;
        let attr = program
            .attributes
            .get(map.attribute)
            .ok_or("the proved attribute is not active")?;
        let Feed::Array(spec) = self.feed(attr, 0) else {
            return Err(format!("attribute `{}` is not fed by an array", attr.name));
        };
        let ArraySource::Buffer { name, offset } = spec.source else {
            return Err(format!(
                "attribute `{}` is not in a buffer object",
                attr.name
            ));
        };
        let object = self
            .buffers
            .objects
            .get(&name)
            .filter(|b| !b.mapped)
            .ok_or("the vertex buffer is mapped or gone")?;
        let tri_key = match tris {
            Triangles::Arrays { first, count } => TriKey::Arrays { first, count },
            Triangles::Elements { source: None, .. } => {
                return Err("the indices are in client memory".into())
            }
            Triangles::Elements {
                source: Some(source),
                ..
            } => {
                let eb = self
                    .buffers
                    .objects
                    .get(&source.buffer)
                    .ok_or("the element buffer is gone")?;
                let (id, generation) = eb.stamp();
                TriKey::Elements {
                    id,
                    generation,
                    source,
                }
            }
        };
        let m = map.evaluate(block);
        if m.iter().flatten().any(|v| !v.is_finite()) {
            return Err("the position matrix is not finite".into());
        }
        let mut notes = Vec::new();
        let planes = self.planes(&m, affinity, map, block, state, feedback, &mut notes);

        let key = MeshKey {
            generation: object.stamp().1,
            offset,
            stride: spec.effective_stride(),
            size: spec.size,
            ty: spec.ty,
            normalized: spec.normalized,
            triangles: tri_key,
        };
        let slot = &object.cull;
        let (entry, built) = match slot.get(&key) {
            Some(e) => (e, false),
            None => {
                if let Triangles::Elements {
                    source: Some(source),
                    deferred: true,
                } = tris
                {
                    self.read_all(source, indices)
                        .map_err(|e| format!("reading the indices: {e:?}"))?;
                }
                let e = build(&object.data, offset, spec, tris, count, indices)?;
                slot.put(key, e.clone());
                (e, true)
            }
        };
        // A draw whose arrays are too short fails in the fetch, with its GL error, as if
        // nothing were culled: leave it to the fetch.
        let max = match tris {
            Triangles::Arrays { first, count } => first as u64 + count as u64 - 1,
            Triangles::Elements { .. } => u64::from(entry.max_index),
        };
        if self.check_array_bounds(program, max).is_err() {
            return Err("an array is too short (the fetch reports it)".into());
        }
        let bvh = &entry.bvh;
        let facing = match state.cull {
            Some(face) if bvh.unit_w => Some(facing(&m, face, state.front_face)),
            Some(_) => {
                notes.push("the vertex array's w varies: no facing test".into());
                None
            }
            None => None,
        };
        let tested = bvh.classify(&planes, facing.as_ref(), &mut scratch.fates);
        let mut r = CullReport {
            clusters: bvh.clusters.len() as u32,
            tested: tested as u32,
            triangles: count as u64,
            built,
            build_time: bvh.build_time,
            bvh_bytes: entry.bytes,
            notes,
            ..CullReport::default()
        };
        for f in &scratch.fates {
            match f {
                Fate::Drawn => r.drawn += 1,
                Fate::Frustum => r.frustum += 1,
                Fate::ClipPlane => r.clip_plane += 1,
                Fate::Scissor => r.scissor += 1,
                Fate::BackFace => r.back_face += 1,
            }
        }
        let outcome = if r.drawn == r.clusters {
            r.triangles_drawn = count as u64;
            Outcome::Unchanged
        } else if u64::from(r.drawn) * KEEP_ALL_DENOMINATOR
            >= u64::from(r.clusters) * KEEP_ALL_NUMERATOR
        {
            // The survivors' sparse fetch would cost more than the few vertices it saves;
            // the dropped clusters produce no fragment, so drawing them changes nothing.
            r.notes.push(format!(
                "{} of {} clusters survive: drawn whole",
                r.drawn, r.clusters
            ));
            r.triangles_drawn = count as u64;
            Outcome::Unchanged
        } else if r.drawn == 0 {
            Outcome::Empty
        } else {
            match tris {
                Triangles::Elements {
                    source: Some(source),
                    deferred: true,
                } => {
                    let bytes = self
                        .element_bytes(source)
                        .map_err(|e| format!("reading the indices: {e:?}"))?;
                    compact_from(bytes, source.ty, count, &scratch.fates, indices);
                }
                _ => compact(tris, count, &scratch.fates, indices),
            }
            r.triangles_drawn = (indices.len() / 3) as u64;
            Outcome::Compacted
        };
        scratch.report = r;
        Ok(outcome)
    }

    /// The half-spaces of the draw in attribute space: clip volume, user planes, scissor.
    #[allow(clippy::too_many_arguments)]
    fn planes(
        &self,
        m: &[[f64; 5]; 4],
        affinity: &VertexAffinity,
        map: &AffineMap,
        block: &[f32],
        state: &rs::RasterState,
        feedback: bool,
        notes: &mut Vec<String>,
    ) -> Vec<Plane> {
        let mut planes = Vec::with_capacity(16);
        for (axis, sign) in [
            (0, 1.0),
            (0, -1.0),
            (1, 1.0),
            (1, -1.0),
            (2, 1.0),
            (2, -1.0),
        ] {
            let mut p = [0.0; 4];
            p[axis] = sign;
            p[3] = 1.0;
            planes.push(through(m, p, Fate::Frustum));
        }
        if !state.clip_planes.is_empty() {
            // The planes apply to gl_ClipVertex when the program writes it, else to the
            // clip-space position (the draw path has carried them there).
            let clip_map = match &affinity.clip_vertex {
                None => Some(*m),
                Some(Ok(c)) if c.attribute == map.attribute => {
                    let cm = c.evaluate(block);
                    cm.iter().flatten().all(|v| v.is_finite()).then_some(cm)
                }
                Some(_) => None,
            };
            match clip_map {
                Some(cm) => {
                    for p in &state.clip_planes {
                        let p = p.map(|x| x as f64);
                        planes.push(through(&cm, p, Fate::ClipPlane));
                    }
                }
                None => notes.push(
                    "gl_ClipVertex is not an affine function of the position attribute: user \
                     clip planes not used"
                        .into(),
                ),
            }
        }
        let vp = state.viewport;
        // Feedback and selection report what clipping and culling leave; the scissor test
        // comes later, with the fragments.
        if let Some(s) = state.scissor.filter(|_| !feedback) {
            if vp.width > 0 && vp.height > 0 {
                // Window x_w = vx + (x / w + 1) vw / 2; the rectangle widened by a pixel.
                let k = |s: f64, v: i32, size: i32| 2.0 * (s - v as f64) / size as f64 - 1.0;
                let x0 = k(s.x as f64 - 1.0, vp.x, vp.width);
                let x1 = k(s.x as f64 + s.width.max(0) as f64 + 1.0, vp.x, vp.width);
                let y0 = k(s.y as f64 - 1.0, vp.y, vp.height);
                let y1 = k(s.y as f64 + s.height.max(0) as f64 + 1.0, vp.y, vp.height);
                planes.push(through(m, [1.0, 0.0, 0.0, -x0], Fate::Scissor));
                planes.push(through(m, [-1.0, 0.0, 0.0, x1], Fate::Scissor));
                planes.push(through(m, [0.0, 1.0, 0.0, -y0], Fate::Scissor));
                planes.push(through(m, [0.0, -1.0, 0.0, y1], Fate::Scissor));
            }
        }
        planes
    }
}

/// Clip-space plane `p` (`p . clip >= 0` keeps) pulled back through `clip = M a + c`.
fn through(m: &[[f64; 5]; 4], p: [f64; 4], fate: Fate) -> Plane {
    let mut q = [0.0; 4];
    let mut d = 0.0;
    for r in 0..4 {
        for (j, qj) in q.iter_mut().enumerate() {
            *qj += p[r] * m[r][j];
        }
        d += p[r] * m[r][4];
    }
    Plane { q, d, fate }
}

/// The facing test for `glCullFace(face)` with `glFrontFace(front)`: the window-space area
/// has the sign of `n . (det(B) x + cof(B)^T t)` (module documentation), positive is CCW.
fn facing(m: &[[f64; 5]; 4], face: rs::CullFace, front: rs::FrontFace) -> Facing {
    // Rows x, y, w of the map on (x, y, z) with w = 1: B and t.
    let rows = [m[0], m[1], m[3]];
    let b = rows.map(|r| [r[0], r[1], r[2]]);
    let t = rows.map(|r| r[3] + r[4]);
    let c = [
        cross(&b[1], &b[2]),
        cross(&b[2], &b[0]),
        cross(&b[0], &b[1]),
    ];
    let det = b[0][0] * c[0][0] + b[0][1] * c[0][1] + b[0][2] * c[0][2];
    let mut eye = [0.0; 3];
    for (i, ci) in c.iter().enumerate() {
        for j in 0..3 {
            eye[j] += t[i] * ci[j];
        }
    }
    let ccw_front = front == rs::FrontFace::Ccw;
    // The sign of the orientation whose triangles are culled.
    let culled_sign = match face {
        rs::CullFace::FrontAndBack => 0,
        rs::CullFace::Front => {
            if ccw_front {
                1
            } else {
                -1
            }
        }
        rs::CullFace::Back => {
            if ccw_front {
                -1
            } else {
                1
            }
        }
    };
    Facing {
        det,
        eye,
        culled_sign,
    }
}

fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Builds the clusters and BVH of a mesh, counting it against the budget.
fn build(
    data: &[u8],
    offset: usize,
    spec: &ArraySpec,
    tris: Triangles,
    count: usize,
    indices: &[u32],
) -> Result<Arc<Entry>, String> {
    // Estimated before building, so that the budget bounds the memory at all times:
    // a cluster, a leaf and an inner node per cluster.
    let clusters = count.div_ceil(bvh::CLUSTER_TRIANGLES);
    let estimate = clusters * 200;
    if MEMORY.load(Ordering::Relaxed) + estimate > MEMORY_BUDGET {
        return Err("the BVH memory budget is exhausted".into());
    }
    let first = match tris {
        Triangles::Arrays { first, .. } => first as usize,
        Triangles::Elements { .. } => 0,
    };
    let elements = matches!(tris, Triangles::Elements { .. });
    let corner = |k: usize| {
        if elements {
            indices.get(k).map_or(usize::MAX, |&i| i as usize)
        } else {
            first + k
        }
    };
    // Bounds were checked by the caller; a failure here would be a NaN box, never culled.
    let position = |v: usize| {
        crate::fetch::element_value(data, offset, spec, v as u64).unwrap_or([f32::NAN; 4])
    };
    let bvh = ClusterBvh::build(count, &corner, &position);
    let bytes = bvh.bytes();
    // Array draws know their bounds from `first` and `count`.
    let max_index = if elements {
        indices[..count * 3].iter().copied().max().unwrap_or(0)
    } else {
        0
    };
    MEMORY.fetch_add(bytes, Ordering::Relaxed);
    Ok(Arc::new(Entry {
        bvh,
        bytes,
        max_index,
    }))
}

/// Reads the surviving clusters' elements, in order, from the element list `bytes` of
/// type `ty` into `indices`.
fn compact_from(bytes: &[u8], ty: GLenum, count: usize, fates: &[Fate], indices: &mut Vec<u32>) {
    let per = bvh::CLUSTER_TRIANGLES * 3;
    let size = index_size(ty).unwrap_or(4);
    indices.clear();
    for (c, f) in fates.iter().enumerate() {
        if *f == Fate::Drawn {
            let start = c * per;
            let end = ((c + 1) * per).min(count * 3);
            extend_indices(&bytes[start * size..end * size], ty, indices);
        }
    }
}

/// Writes the surviving clusters' elements, in order, into `indices`.
fn compact(tris: Triangles, count: usize, fates: &[Fate], indices: &mut Vec<u32>) {
    let per = bvh::CLUSTER_TRIANGLES * 3;
    match tris {
        Triangles::Arrays { first, .. } => {
            indices.clear();
            for (c, f) in fates.iter().enumerate() {
                if *f == Fate::Drawn {
                    let start = c * per;
                    let end = ((c + 1) * per).min(count * 3);
                    indices.extend((start..end).map(|k| first + k as u32));
                }
            }
        }
        Triangles::Elements { .. } => {
            let mut at = 0;
            for (c, f) in fates.iter().enumerate() {
                if *f == Fate::Drawn {
                    let start = c * per;
                    let end = ((c + 1) * per).min(count * 3);
                    indices.copy_within(start..end, at);
                    at += end - start;
                }
            }
            indices.truncate(at);
        }
    }
}
