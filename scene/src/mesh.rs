//! Meshes of the bundled scenes, as plain data that every renderer uploads unchanged.
//!
//! A [`Mesh`] is four per-vertex attribute arrays and one index array:
//!
//! | field       | type         | GL attribute                     |
//! |-------------|--------------|----------------------------------|
//! | `positions` | `[f32; 3]`   | `gl_Vertex = (P, 1)`             |
//! | `normals`   | `[f32; 3]`   | `gl_Normal = N`                  |
//! | `texcoords` | `[f32; 2]`   | `gl_MultiTexCoord0 = (T, 0, 1)`  |
//! | `colors`    | `[f32; 4]`   | `gl_Color = C`                   |
//! | `indices`   | `u32`        | `GL_TRIANGLES`, front faces CCW  |
//!
//! Every attribute is computed in `f64` and rounded to `f32` once, so that two renderers fed the
//! same mesh see bit-identical inputs.
//!
//! The tutorial meshes follow `scene.json["mesh"]` (`shaders/tutorial/scene.json`) to the letter.
//! Its ranges `0..nu` / `0..nv` are inclusive: the index formula `i*(nv+1)+j`, the triangle
//! corners `(i+1)*(nv+1)+j` and the count `2*nu*nv` only fit a `(nu+1) x (nv+1)` vertex grid, which
//! is also what "seams duplicated so texcoords run 0..1" means.
//!
//! - [`torus`]: vertex `i*(nv+1)+j` for `i in 0..=nu`, `j in 0..=nv`, `th = 2pi*i/nu`,
//!   `ph = 2pi*j/nv`, `P = ((R + r cos ph) cos th, (R + r cos ph) sin th, r sin ph)`,
//!   `N = (cos ph cos th, cos ph sin th, sin ph)`, `T = (i/nu, j/nv)`, `C = (0.5 + 0.5 N, 1)`.
//!   For `i in 0..nu`, `j in 0..nv`, with `a = i*(nv+1)+j`, `b = (i+1)*(nv+1)+j`, `c = b+1`,
//!   `d = a+1`, the triangles `(a,b,c), (a,c,d)` in that order: `2*nu*nv` triangles, CCW seen from
//!   outside. [`TorusGrid::TRIS_20K`] and [`TorusGrid::TRIS_200K`] are the two grids of the scenes.
//! - [`fill_quad`]: the `z = 0` square `[-3,3]^2` as a `G x G` grid, vertex `i*(G+1)+j` with
//!   `u = i/G`, `w = j/G`, `P = (3(2u-1), 3(2w-1), 0)`, `N = (0,0,1)`, `T = (u,w)`, `C = (1,1,1,1)`,
//!   triangles as for the torus, CCW seen from `+z`. The scene uses [`FILL_QUAD_GRID`]` = 24`.
//! - [`uv_sphere`] and [`cube`]: simple extra meshes in the same layout (not part of the tutorial
//!   scenes); see their docs.
//! - [`teapot`]: the Utah teapot as freeglut's `glutSolidTeapot` evaluates its Bézier patches
//!   (the tutorial's own model), with [`teapot_transform`], the matrix GLUT multiplies on before
//!   drawing it. Unlike the other meshes its faces are clockwise seen from outside, as GLUT's are.
//! - [`load_obj`]: a Wavefront OBJ file (through `tobj`).
//!
//! Non-goals: index compression, strips, materials of OBJ files.

mod obj;
mod teapot;

use std::error::Error;
use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::fmt;
use std::path::PathBuf;

pub use obj::load_obj;
pub use teapot::{teapot, teapot_transform, TEAPOT_GRID, TEAPOT_PATCHES};

/// Major radius `R` of the tutorial torus (`scene.json["mesh"]["R"]`).
pub const TUTORIAL_TORUS_MAJOR: f64 = 1.0;
/// Minor radius `r` of the tutorial torus (`scene.json["mesh"]["r"]`).
pub const TUTORIAL_TORUS_MINOR: f64 = 0.5;
/// Cells per side of the tessellated fill quad (`scene.json["mesh"]["fill_quad"]`).
pub const FILL_QUAD_GRID: u32 = 24;
/// The fill quad spans `[-FILL_QUAD_HALF_EXTENT, FILL_QUAD_HALF_EXTENT]^2` in the `z = 0` plane.
pub const FILL_QUAD_HALF_EXTENT: f64 = 3.0;

/// Indexed triangle mesh with the four fixed-function vertex attributes.
///
/// All attribute vectors have the same length; every index is below it; `indices.len()` is a
/// multiple of 3. Triangles are front-facing when counter-clockwise seen from outside, except
/// the teapot's (clockwise, as GLUT draws it).
#[derive(Clone, Debug, PartialEq)]
pub struct Mesh {
    /// Object-space positions (`gl_Vertex.xyz`, `w = 1`).
    pub positions: Vec<[f32; 3]>,
    /// Unit object-space normals (`gl_Normal`).
    pub normals: Vec<[f32; 3]>,
    /// Texture coordinates (`gl_MultiTexCoord0.st`, `r = 0`, `q = 1`).
    pub texcoords: Vec<[f32; 2]>,
    /// Vertex colours (`gl_Color`), RGBA.
    pub colors: Vec<[f32; 4]>,
    /// Triangle list, three indices per triangle.
    pub indices: Vec<u32>,
}

impl Mesh {
    /// Number of vertices (the length of every attribute array).
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// The triangles as index triples, in draw order.
    pub fn triangles(&self) -> impl Iterator<Item = [u32; 3]> + '_ {
        self.indices.chunks_exact(3).map(|t| [t[0], t[1], t[2]])
    }

    fn with_capacity(vertices: usize, triangles: usize) -> Mesh {
        Mesh {
            positions: Vec::with_capacity(vertices),
            normals: Vec::with_capacity(vertices),
            texcoords: Vec::with_capacity(vertices),
            colors: Vec::with_capacity(vertices),
            indices: Vec::with_capacity(triangles * 3),
        }
    }

    /// Appends one vertex; every value is rounded from `f64` to `f32` here and nowhere else.
    fn push_vertex(&mut self, p: [f64; 3], n: [f64; 3], t: [f64; 2], c: [f64; 4]) {
        self.positions.push(p.map(|x| x as f32));
        self.normals.push(n.map(|x| x as f32));
        self.texcoords.push(t.map(|x| x as f32));
        self.colors.push(c.map(|x| x as f32));
    }

    /// Appends the two triangles `(a,b,c), (a,c,d)` of every cell of a `(nu+1) x (nv+1)` vertex
    /// grid laid out as `i*(nv+1)+j`, the order `scene.json` fixes.
    fn push_grid_triangles(&mut self, nu: u32, nv: u32) {
        for i in 0..nu {
            for j in 0..nv {
                let a = i * (nv + 1) + j;
                let b = (i + 1) * (nv + 1) + j;
                let c = b + 1;
                let d = a + 1;
                self.indices.extend_from_slice(&[a, b, c, a, c, d]);
            }
        }
    }
}

/// The colour rule shared by the scenes' meshes: the normal mapped from `[-1,1]` to `[0,1]`.
fn normal_color(n: [f64; 3]) -> [f64; 4] {
    [0.5 + 0.5 * n[0], 0.5 + 0.5 * n[1], 0.5 + 0.5 * n[2], 1.0]
}

/// Why a mesh could not be built.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum MeshError {
    /// A subdivision count is below the minimum the mesh needs.
    TooFewSegments {
        /// Which count (`"nu"`, `"nv"`, `"grid"`, `"slices"`, `"stacks"`).
        what: &'static str,
        /// The value given.
        got: u32,
        /// The smallest value accepted.
        min: u32,
    },
    /// The vertex or index count does not fit the `u32` indices (or `usize`).
    TooLarge {
        /// Number of vertices the request implies.
        vertices: u64,
        /// Number of triangles the request implies.
        triangles: u64,
    },
    /// An OBJ file could not be read or used.
    Obj {
        /// The file.
        path: PathBuf,
        /// Why (the I/O error, `tobj`'s reason, or what is wrong with the contents).
        message: String,
    },
}

impl fmt::Display for MeshError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MeshError::TooFewSegments { what, got, min } => {
                write!(
                    f,
                    "mesh subdivision `{what}` is {got}, it must be at least {min}"
                )
            }
            MeshError::TooLarge {
                vertices,
                triangles,
            } => write!(
                f,
                "mesh of {vertices} vertices and {triangles} triangles exceeds 32-bit indices"
            ),
            MeshError::Obj { path, message } => {
                write!(f, "{}: OBJ file: {message}", path.display())
            }
        }
    }
}

impl Error for MeshError {}

fn check_min(what: &'static str, got: u32, min: u32) -> Result<(), MeshError> {
    if got < min {
        return Err(MeshError::TooFewSegments { what, got, min });
    }
    Ok(())
}

/// Checks that a `(nu+1) x (nv+1)` grid with `triangles` triangles is addressable by `u32`
/// indices (every index is below the vertex count, and the index array length fits too).
fn check_grid_size(nu: u32, nv: u32, triangles: u64) -> Result<(), MeshError> {
    let vertices = (u64::from(nu) + 1) * (u64::from(nv) + 1);
    if vertices > u64::from(u32::MAX) || triangles * 3 > u64::from(u32::MAX) {
        return Err(MeshError::TooLarge {
            vertices,
            triangles,
        });
    }
    Ok(())
}

/// Subdivision of a torus: `nu` segments around the main axis (`th`), `nv` around the tube (`ph`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TorusGrid {
    /// Segments around the `z` axis.
    pub nu: u32,
    /// Segments around the tube.
    pub nv: u32,
}

impl TorusGrid {
    /// The reference grid of the tutorial scenes: 125 x 80, 20 000 triangles.
    pub const TRIS_20K: TorusGrid = TorusGrid { nu: 125, nv: 80 };
    /// The heavy grid of the tutorial scenes: 400 x 250, 200 000 triangles.
    pub const TRIS_200K: TorusGrid = TorusGrid { nu: 400, nv: 250 };

    /// Number of triangles a torus on this grid has (`2 * nu * nv`).
    pub fn triangle_count(self) -> u64 {
        2 * u64::from(self.nu) * u64::from(self.nv)
    }
}

/// `count[0] x count[1]` copies of `mesh` in one mesh, in copy order (x fastest): copy
/// `(i, j)` translated by `(i - (count[0] - 1) / 2) * spacing[0]` along x and likewise along
/// object axis `axis` (1 or 2) with `spacing[1]`. `TooLarge` past the 32-bit index range.
pub fn instances(
    mesh: &Mesh,
    count: [u32; 2],
    spacing: [f64; 2],
    axis: usize,
) -> Result<Mesh, MeshError> {
    let copies = u64::from(count[0]) * u64::from(count[1]);
    let vertices = mesh.positions.len() as u64 * copies;
    let triangles = (mesh.indices.len() / 3) as u64 * copies;
    if vertices > u64::from(u32::MAX) || triangles * 3 > u64::from(u32::MAX) {
        return Err(MeshError::TooLarge {
            vertices,
            triangles,
        });
    }
    let mut out = Mesh::with_capacity(vertices as usize, triangles as usize);
    let centre = |n: u32, k: u32, d: f64| (f64::from(k) - f64::from(n - 1) / 2.0) * d;
    for j in 0..count[1] {
        for i in 0..count[0] {
            let base = out.positions.len() as u32;
            let (dx, da) = (
                centre(count[0], i, spacing[0]),
                centre(count[1], j, spacing[1]),
            );
            out.positions.extend(mesh.positions.iter().map(|p| {
                let mut q = *p;
                q[0] = (f64::from(q[0]) + dx) as f32;
                q[axis] = (f64::from(q[axis]) + da) as f32;
                q
            }));
            out.normals.extend_from_slice(&mesh.normals);
            out.texcoords.extend_from_slice(&mesh.texcoords);
            out.colors.extend_from_slice(&mesh.colors);
            out.indices.extend(mesh.indices.iter().map(|k| k + base));
        }
    }
    Ok(out)
}

/// The torus of major radius `major` (`R`) and minor radius `minor` (`r`) around the `z` axis,
/// exactly as `scene.json["mesh"]` specifies it (see the module docs); the tutorial torus is
/// `torus(TUTORIAL_TORUS_MAJOR, TUTORIAL_TORUS_MINOR, TorusGrid::TRIS_20K)`.
///
/// Needs `nu >= 3` and `nv >= 3`. The seam vertices (`i = nu`, `j = nv`) duplicate the first ones
/// with texture coordinate 1 instead of 0.
pub fn torus(major: f64, minor: f64, grid: TorusGrid) -> Result<Mesh, MeshError> {
    let TorusGrid { nu, nv } = grid;
    check_min("nu", nu, 3)?;
    check_min("nv", nv, 3)?;
    check_grid_size(nu, nv, grid.triangle_count())?;
    let vertices = (nu as usize + 1) * (nv as usize + 1);
    let mut mesh = Mesh::with_capacity(vertices, grid.triangle_count() as usize);
    for i in 0..=nu {
        let th = TAU * f64::from(i) / f64::from(nu);
        let (sin_th, cos_th) = th.sin_cos();
        for j in 0..=nv {
            let ph = TAU * f64::from(j) / f64::from(nv);
            let (sin_ph, cos_ph) = ph.sin_cos();
            let ring = major + minor * cos_ph;
            let n = [cos_ph * cos_th, cos_ph * sin_th, sin_ph];
            mesh.push_vertex(
                [ring * cos_th, ring * sin_th, minor * sin_ph],
                n,
                [f64::from(i) / f64::from(nu), f64::from(j) / f64::from(nv)],
                normal_color(n),
            );
        }
    }
    mesh.push_grid_triangles(nu, nv);
    Ok(mesh)
}

/// The full-screen fill-rate quad of `fill_spotlight_quad`: the `z = 0` square
/// `[-3,3]^2` tessellated as a `grid x grid` mesh (see the module docs); the scene uses
/// [`FILL_QUAD_GRID`]. Needs `grid >= 1`.
pub fn fill_quad(grid: u32) -> Result<Mesh, MeshError> {
    check_min("grid", grid, 1)?;
    let triangles = 2 * u64::from(grid) * u64::from(grid);
    check_grid_size(grid, grid, triangles)?;
    let side = grid as usize + 1;
    let mut mesh = Mesh::with_capacity(side * side, triangles as usize);
    let g = f64::from(grid);
    let e = FILL_QUAD_HALF_EXTENT;
    for i in 0..=grid {
        let u = f64::from(i) / g;
        for j in 0..=grid {
            let w = f64::from(j) / g;
            mesh.push_vertex(
                [e * (2.0 * u - 1.0), e * (2.0 * w - 1.0), 0.0],
                [0.0, 0.0, 1.0],
                [u, w],
                [1.0, 1.0, 1.0, 1.0],
            );
        }
    }
    mesh.push_grid_triangles(grid, grid);
    Ok(mesh)
}

/// A sphere of radius `radius` centred on the origin, `z` up, in the torus's layout.
///
/// Vertex `i*(stacks+1)+j` for `i in 0..=slices`, `j in 0..=stacks`: longitude
/// `th = 2pi*i/slices`, latitude `ph = -pi/2 + pi*j/stacks`, `N = (cos ph cos th, cos ph sin th,
/// sin ph)`, `P = radius * N`, `T = (i/slices, j/stacks)`, `C = (0.5 + 0.5 N, 1)`. Cells are split as
/// for the torus, `(a,b,c), (a,c,d)`, CCW seen from outside, except that the triangle of each
/// polar cell which would collapse onto the pole is left out: `2*slices*(stacks-1)` triangles.
/// Needs `slices >= 3`, `stacks >= 2`.
pub fn uv_sphere(radius: f64, slices: u32, stacks: u32) -> Result<Mesh, MeshError> {
    check_min("slices", slices, 3)?;
    check_min("stacks", stacks, 2)?;
    let triangles = 2 * u64::from(slices) * (u64::from(stacks) - 1);
    check_grid_size(slices, stacks, triangles)?;
    let vertices = (slices as usize + 1) * (stacks as usize + 1);
    let mut mesh = Mesh::with_capacity(vertices, triangles as usize);
    for i in 0..=slices {
        let th = TAU * f64::from(i) / f64::from(slices);
        let (sin_th, cos_th) = th.sin_cos();
        for j in 0..=stacks {
            let ph = -FRAC_PI_2 + PI * f64::from(j) / f64::from(stacks);
            let (sin_ph, cos_ph) = ph.sin_cos();
            let n = [cos_ph * cos_th, cos_ph * sin_th, sin_ph];
            mesh.push_vertex(
                n.map(|x| radius * x),
                n,
                [
                    f64::from(i) / f64::from(slices),
                    f64::from(j) / f64::from(stacks),
                ],
                normal_color(n),
            );
        }
    }
    for i in 0..slices {
        for j in 0..stacks {
            let a = i * (stacks + 1) + j;
            let b = (i + 1) * (stacks + 1) + j;
            let c = b + 1;
            let d = a + 1;
            // At the south pole `a` and `b` coincide, at the north pole `c` and `d` do.
            if j != 0 {
                mesh.indices.extend_from_slice(&[a, b, c]);
            }
            if j != stacks - 1 {
                mesh.indices.extend_from_slice(&[a, c, d]);
            }
        }
    }
    Ok(mesh)
}

/// The axis-aligned cube `[-half, half]^3` with flat faces: 24 vertices (4 per face, so each face
/// has its own normal), 12 triangles CCW seen from outside.
///
/// Faces in the order `+x, -x, +y, -y, +z, -z`. Each face's corners go counter-clockwise seen from
/// outside with `T = (0,0), (1,0), (1,1), (0,1)`; the triangles are `(0,1,2), (0,2,3)` of the face.
/// `C = (0.5 + 0.5 N, 1)` as for the other meshes.
pub fn cube(half: f64) -> Mesh {
    // (normal, s axis, t axis): s x t = normal, so corners n-s-t, n+s-t, n+s+t, n-s+t run CCW.
    const FACES: [([f64; 3], [f64; 3], [f64; 3]); 6] = [
        ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]),
        ([-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]),
        ([0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]),
        ([0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
        ([0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        ([0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]),
    ];
    const CORNERS: [[f64; 2]; 4] = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    let mut mesh = Mesh::with_capacity(24, 12);
    for (face, (n, s, t)) in FACES.iter().enumerate() {
        for uv in CORNERS {
            let (ds, dt) = (2.0 * uv[0] - 1.0, 2.0 * uv[1] - 1.0);
            let p = [0, 1, 2].map(|k| half * (n[k] + ds * s[k] + dt * t[k]));
            mesh.push_vertex(p, *n, uv, normal_color(*n));
        }
        let base = face as u32 * 4;
        mesh.indices
            .extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
    }
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sub(a: [f32; 3], b: [f32; 3]) -> [f64; 3] {
        [0, 1, 2].map(|k| f64::from(a[k]) - f64::from(b[k]))
    }

    fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    }

    fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
        a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    }

    /// Every triangle's geometric normal (b-a) x (c-a) points the same way as its vertex normals:
    /// counter-clockwise seen from outside. Returns the number of triangles checked.
    fn assert_ccw_outside(mesh: &Mesh) -> usize {
        let mut checked = 0;
        for [a, b, c] in mesh.triangles() {
            let (pa, pb, pc) = (
                mesh.positions[a as usize],
                mesh.positions[b as usize],
                mesh.positions[c as usize],
            );
            let g = cross(sub(pb, pa), sub(pc, pa));
            let n: [f64; 3] = [0, 1, 2].map(|k| {
                [a, b, c]
                    .iter()
                    .map(|&v| f64::from(mesh.normals[v as usize][k]))
                    .sum()
            });
            assert!(
                dot(g, n) > 0.0,
                "triangle {a},{b},{c} is not CCW seen from outside"
            );
            checked += 1;
        }
        checked
    }

    fn assert_valid(mesh: &Mesh) {
        let n = mesh.vertex_count();
        assert_eq!(mesh.normals.len(), n);
        assert_eq!(mesh.texcoords.len(), n);
        assert_eq!(mesh.colors.len(), n);
        assert_eq!(mesh.indices.len() % 3, 0);
        assert!(mesh.indices.iter().all(|&i| (i as usize) < n));
        for v in &mesh.normals {
            let len = dot(v.map(f64::from), v.map(f64::from)).sqrt();
            assert!((len - 1.0).abs() < 1e-6, "normal {v:?} is not unit length");
        }
    }

    #[test]
    fn torus_grids_have_the_scene_triangle_counts() {
        for (grid, tris, verts) in [
            (TorusGrid::TRIS_20K, 20_000, 126 * 81),
            (TorusGrid::TRIS_200K, 200_000, 401 * 251),
        ] {
            let m = torus(TUTORIAL_TORUS_MAJOR, TUTORIAL_TORUS_MINOR, grid).unwrap();
            assert_valid(&m);
            assert_eq!(m.triangle_count(), tris);
            assert_eq!(grid.triangle_count(), tris as u64);
            assert_eq!(m.vertex_count(), verts);
        }
    }

    #[test]
    fn torus_vertices_match_hand_computed_values() {
        let m = torus(1.0, 0.5, TorusGrid::TRIS_20K).unwrap();
        // i = 0, j = 0: th = ph = 0, outermost point on the x axis.
        assert_eq!(m.positions[0], [1.5, 0.0, 0.0]);
        assert_eq!(m.normals[0], [1.0, 0.0, 0.0]);
        assert_eq!(m.texcoords[0], [0.0, 0.0]);
        assert_eq!(m.colors[0], [1.0, 0.5, 0.5, 1.0]);

        // i = 25 (th = 72 degrees), j = 20 (ph = 90 degrees): top of the tube, where P is the tube
        // centre lifted by r. cos 72 = (sqrt 5 - 1)/4, sin 72 = sqrt(10 + 2 sqrt 5)/4.
        let v = 25 * 81 + 20;
        let c72 = (5f64.sqrt() - 1.0) / 4.0;
        let s72 = (10.0 + 2.0 * 5f64.sqrt()).sqrt() / 4.0;
        let p = m.positions[v];
        assert!((f64::from(p[0]) - c72).abs() < 1e-7, "{p:?}");
        assert!((f64::from(p[1]) - s72).abs() < 1e-7, "{p:?}");
        assert_eq!(p[2], 0.5);
        let n = m.normals[v];
        assert!(
            n[0].abs() < 1e-7 && n[1].abs() < 1e-7 && n[2] == 1.0,
            "{n:?}"
        );
        assert_eq!(m.texcoords[v], [0.2, 0.25]);
        assert_eq!(m.colors[v][2], 1.0);

        // i = 0, j = 40 (ph = 180 degrees): innermost point, R - r on the x axis, N = -x.
        let p = m.positions[40];
        assert!(
            (p[0] - 0.5).abs() < 1e-7 && p[1] == 0.0 && p[2].abs() < 1e-7,
            "{p:?}"
        );
        assert!((m.normals[40][0] + 1.0).abs() < 1e-7);
        assert!(m.colors[40][0].abs() < 1e-7);
        assert_eq!(m.texcoords[40], [0.0, 0.5]);
    }

    #[test]
    fn torus_normals_point_from_the_tube_centre_and_match_the_colors() {
        let (r_major, r_minor) = (1.0, 0.5);
        let m = torus(r_major, r_minor, TorusGrid { nu: 17, nv: 11 }).unwrap();
        for k in 0..m.vertex_count() {
            let p = m.positions[k].map(f64::from);
            // The tube centre is the point of the circle of radius R nearest to P.
            let rho = p[0].hypot(p[1]);
            let centre = [r_major * p[0] / rho, r_major * p[1] / rho, 0.0];
            let d = [p[0] - centre[0], p[1] - centre[1], p[2]];
            let n = m.normals[k].map(f64::from);
            for a in 0..3 {
                assert!(
                    (d[a] / r_minor - n[a]).abs() < 1e-6,
                    "vertex {k}: {d:?} vs {n:?}"
                );
                assert!((f64::from(m.colors[k][a]) - (0.5 + 0.5 * n[a])).abs() < 1e-7);
            }
            assert_eq!(m.colors[k][3], 1.0);
        }
    }

    #[test]
    fn torus_seams_are_duplicated_with_texcoord_one() {
        let grid = TorusGrid { nu: 9, nv: 7 };
        let m = torus(1.0, 0.5, grid).unwrap();
        let idx = |i: u32, j: u32| (i * (grid.nv + 1) + j) as usize;
        for j in 0..=grid.nv {
            let (first, last) = (idx(0, j), idx(grid.nu, j));
            for a in 0..3 {
                assert!((m.positions[first][a] - m.positions[last][a]).abs() < 1e-6);
            }
            assert_eq!(m.texcoords[first][0], 0.0);
            assert_eq!(m.texcoords[last][0], 1.0);
        }
        for i in 0..=grid.nu {
            assert_eq!(m.texcoords[idx(i, 0)][1], 0.0);
            assert_eq!(m.texcoords[idx(i, grid.nv)][1], 1.0);
        }
    }

    #[test]
    fn torus_index_order_follows_scene_json() {
        let m = torus(1.0, 0.5, TorusGrid::TRIS_20K).unwrap();
        // First cell (i = 0, j = 0): a = 0, b = 81, c = 82, d = 1.
        assert_eq!(&m.indices[..6], &[0, 81, 82, 0, 82, 1]);
        // Second cell (i = 0, j = 1).
        assert_eq!(&m.indices[6..12], &[1, 82, 83, 1, 83, 2]);
        // Last cell (i = 124, j = 79): a = 124*81 + 79 = 10123, b = 125*81 + 79 = 10204.
        assert_eq!(
            &m.indices[m.indices.len() - 6..],
            &[10123, 10204, 10205, 10123, 10205, 10124]
        );
    }

    #[test]
    fn torus_triangles_are_ccw_seen_from_outside() {
        let m = torus(1.0, 0.5, TorusGrid::TRIS_20K).unwrap();
        assert_eq!(assert_ccw_outside(&m), 20_000);
    }

    #[test]
    fn fill_quad_matches_scene_json() {
        let m = fill_quad(FILL_QUAD_GRID).unwrap();
        assert_valid(&m);
        assert_eq!(m.vertex_count(), 25 * 25);
        assert_eq!(m.triangle_count(), 2 * 24 * 24);
        assert_eq!(m.positions[0], [-3.0, -3.0, 0.0]);
        assert_eq!(m.positions[24], [-3.0, 3.0, 0.0]);
        assert_eq!(m.positions[24 * 25], [3.0, -3.0, 0.0]);
        assert_eq!(m.positions[25 * 25 - 1], [3.0, 3.0, 0.0]);
        // i = 6, j = 18: u = 0.25, w = 0.75.
        assert_eq!(m.positions[6 * 25 + 18], [-1.5, 1.5, 0.0]);
        assert_eq!(m.texcoords[6 * 25 + 18], [0.25, 0.75]);
        assert!(m.normals.iter().all(|n| *n == [0.0, 0.0, 1.0]));
        assert!(m.colors.iter().all(|c| *c == [1.0; 4]));
        assert_eq!(&m.indices[..6], &[0, 25, 26, 0, 26, 1]);
        assert_eq!(assert_ccw_outside(&m), 1152);
    }

    #[test]
    fn uv_sphere_is_closed_ccw_and_on_the_radius() {
        let m = uv_sphere(2.0, 16, 8).unwrap();
        assert_valid(&m);
        assert_eq!(m.triangle_count(), 2 * 16 * 7);
        for p in &m.positions {
            let len = dot(p.map(f64::from), p.map(f64::from)).sqrt();
            assert!((len - 2.0).abs() < 1e-6);
        }
        // j = 0 is the south pole, j = stacks the north pole.
        assert_eq!(m.positions[0][2], -2.0);
        assert_eq!(m.positions[8][2], 2.0);
        assert_eq!(assert_ccw_outside(&m), 2 * 16 * 7);
        // No degenerate triangle is left at the poles.
        for [a, b, c] in m.triangles() {
            let (pa, pb, pc) = (
                m.positions[a as usize],
                m.positions[b as usize],
                m.positions[c as usize],
            );
            let area = cross(sub(pb, pa), sub(pc, pa));
            assert!(dot(area, area) > 1e-12);
        }
    }

    #[test]
    fn cube_faces_are_flat_ccw_and_cover_the_cube() {
        let m = cube(0.5);
        assert_valid(&m);
        assert_eq!(m.vertex_count(), 24);
        assert_eq!(m.triangle_count(), 12);
        assert_eq!(assert_ccw_outside(&m), 12);
        for (p, n) in m.positions.iter().zip(&m.normals) {
            // Each corner lies on its face's plane and at a corner of the cube.
            assert_eq!(dot(p.map(f64::from), n.map(f64::from)), 0.5);
            assert!(p.iter().all(|x| x.abs() == 0.5));
        }
        // Every one of the 8 corners is used by exactly 3 faces.
        let mut corners: Vec<[i8; 3]> = m
            .positions
            .iter()
            .map(|p| p.map(|x| x.signum() as i8))
            .collect();
        corners.sort();
        corners.dedup();
        assert_eq!(corners.len(), 8);
    }

    #[test]
    fn bad_subdivisions_are_errors() {
        assert_eq!(
            torus(1.0, 0.5, TorusGrid { nu: 2, nv: 8 }),
            Err(MeshError::TooFewSegments {
                what: "nu",
                got: 2,
                min: 3
            })
        );
        assert!(matches!(
            fill_quad(0),
            Err(MeshError::TooFewSegments { what: "grid", .. })
        ));
        assert!(matches!(
            uv_sphere(1.0, 8, 1),
            Err(MeshError::TooFewSegments { .. })
        ));
        let huge = torus(
            1.0,
            0.5,
            TorusGrid {
                nu: 70_000,
                nv: 70_000,
            },
        );
        assert!(matches!(huge, Err(MeshError::TooLarge { .. })));
        let msg = fill_quad(0).unwrap_err().to_string();
        assert!(msg.contains("grid") && msg.contains("at least 1"), "{msg}");
    }
}
