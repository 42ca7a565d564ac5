//! 4x4 matrices as GL keeps them, with the same float arithmetic as Mesa's `math/m_matrix.c`.
//!
//! Why not `glam`: the built-in uniforms a shader sees (`gl_NormalMatrix`,
//! `gl_ModelViewMatrixInverse`, ...) are *derived* values, and piglit and the tutorial scenes
//! were measured on Mesa. Mesa does not invert a matrix with one general algorithm: it tracks
//! what each matrix was built from (rotations, translations, scales, projections) and picks a
//! specialised inverse (a transpose for a rotation, reciprocals for a scale, Gaussian
//! elimination only for general matrices). Reproducing those values to the last bit needs the
//! same classification and the same order of f32 operations, which a general-purpose vector
//! library does not promise. The module is small (one type, the operations GL needs).
//!
//! Storage is column-major (`m[c * 4 + r]`), as GL's API and GLSL use it.

// The inversion code indexes rows and columns explicitly, as the formulas it follows do.
#![allow(clippy::needless_range_loop)]

/// Flags describing what a matrix was built from (Mesa's `MAT_FLAG_*`). The absence of all
/// geometry flags means identity.
pub(crate) mod flags {
    pub const GENERAL: u32 = 0x1;
    pub const ROTATION: u32 = 0x2;
    pub const TRANSLATION: u32 = 0x4;
    pub const UNIFORM_SCALE: u32 = 0x8;
    pub const GENERAL_SCALE: u32 = 0x10;
    pub const GENERAL_3D: u32 = 0x20;
    pub const PERSPECTIVE: u32 = 0x40;
    pub const SINGULAR: u32 = 0x80;
    pub const DIRTY_TYPE: u32 = 0x100;
    pub const DIRTY_FLAGS: u32 = 0x200;
    pub const DIRTY_INVERSE: u32 = 0x400;

    pub const ANGLE_PRESERVING: u32 = ROTATION | TRANSLATION | UNIFORM_SCALE;
    pub const GEOMETRY: u32 = GENERAL
        | ROTATION
        | TRANSLATION
        | UNIFORM_SCALE
        | GENERAL_SCALE
        | GENERAL_3D
        | PERSPECTIVE
        | SINGULAR;
    pub const LENGTH_PRESERVING: u32 = ROTATION | TRANSLATION;
    pub const FLAGS_3D: u32 = ROTATION | TRANSLATION | UNIFORM_SCALE | GENERAL_SCALE | GENERAL_3D;
    pub const DIRTY: u32 = DIRTY_TYPE | DIRTY_FLAGS | DIRTY_INVERSE;
}

/// The identity, column-major.
pub const IDENTITY: [f32; 16] = [
    1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
];

/// Which inversion method applies (Mesa's `MATRIX_*` types).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    General,
    Identity,
    NoRot3d,
    Perspective,
    Affine2d,
    NoRot2d,
    Affine3d,
}

/// A transformation matrix with its lazily computed inverse.
///
/// The inverse of a singular matrix is the identity (Mesa's rule; `MAT_FLAG_SINGULAR` is set):
/// a shader reading `gl_ModelViewMatrixInverse` after `glScalef(0, 0, 0)` sees finite values
/// rather than infinities and NaNs spreading through every lit vertex.
#[derive(Clone, Debug)]
pub struct Matrix {
    m: [f32; 16],
    inv: [f32; 16],
    flags: u32,
    kind: Kind,
}

impl Default for Matrix {
    fn default() -> Self {
        Self::identity()
    }
}

impl PartialEq for Matrix {
    fn eq(&self, other: &Self) -> bool {
        self.m == other.m
    }
}

/// Whether no geometry flag outside `mask` is set (Mesa's `TEST_MAT_FLAGS`).
fn only(flags_: u32, mask: u32) -> bool {
    flags::GEOMETRY & !mask & flags_ == 0
}

/// `a * b`, all 16 terms (Mesa's `matmul4`). `product` may alias neither input in Rust, so
/// the caller passes copies.
fn matmul4(a: &[f32; 16], b: &[f32; 16]) -> [f32; 16] {
    let mut p = [0.0f32; 16];
    for i in 0..4 {
        let (ai0, ai1, ai2, ai3) = (a[i], a[4 + i], a[8 + i], a[12 + i]);
        for j in 0..4 {
            p[j * 4 + i] =
                ai0 * b[j * 4] + ai1 * b[j * 4 + 1] + ai2 * b[j * 4 + 2] + ai3 * b[j * 4 + 3];
        }
    }
    p
}

/// `a * b` for two matrices whose bottom row is (0, 0, 0, 1) (Mesa's `matmul34`): the zero
/// terms are skipped, which only changes the sign of zero results.
fn matmul34(a: &[f32; 16], b: &[f32; 16]) -> [f32; 16] {
    let mut p = [0.0f32; 16];
    for i in 0..3 {
        let (ai0, ai1, ai2, ai3) = (a[i], a[4 + i], a[8 + i], a[12 + i]);
        for j in 0..3 {
            p[j * 4 + i] = ai0 * b[j * 4] + ai1 * b[j * 4 + 1] + ai2 * b[j * 4 + 2];
        }
        p[12 + i] = ai0 * b[12] + ai1 * b[13] + ai2 * b[14] + ai3;
    }
    p[15] = 1.0;
    p
}

/// Element (row, column) of a column-major matrix.
#[inline]
fn at(m: &[f32; 16], r: usize, c: usize) -> f32 {
    m[c * 4 + r]
}

#[inline]
fn set(m: &mut [f32; 16], r: usize, c: usize, v: f32) {
    m[c * 4 + r] = v;
}

impl Matrix {
    /// The identity.
    pub fn identity() -> Self {
        Self {
            m: IDENTITY,
            inv: IDENTITY,
            flags: 0,
            kind: Kind::Identity,
        }
    }

    /// A matrix from 16 column-major values, classified from scratch.
    pub fn from_cols(m: [f32; 16]) -> Self {
        Self {
            m,
            inv: IDENTITY,
            flags: flags::GENERAL | flags::DIRTY,
            kind: Kind::General,
        }
    }

    /// The 16 column-major values.
    pub fn cols(&self) -> &[f32; 16] {
        &self.m
    }

    /// `glLoadIdentity`. Mesa keeps the geometry flags here and only clears the dirty bits;
    /// the stale flags can only make a later classification more general, never wrong.
    pub fn set_identity(&mut self) {
        self.m = IDENTITY;
        self.inv = IDENTITY;
        self.kind = Kind::Identity;
        self.flags &= !flags::DIRTY;
    }

    /// `glLoadMatrix`.
    pub fn load(&mut self, m: &[f32; 16]) {
        self.m = *m;
        self.flags = flags::GENERAL | flags::DIRTY;
    }

    /// `glMultMatrix`: `self = self * m` for an arbitrary `m`.
    pub fn mul_cols(&mut self, m: &[f32; 16]) {
        self.flags |=
            flags::GENERAL | flags::DIRTY_TYPE | flags::DIRTY_INVERSE | flags::DIRTY_FLAGS;
        self.m = matmul4(&self.m, m);
    }

    /// `self = self * m` where `m` is known to have `m_flags`.
    fn mul_known(&mut self, m: &[f32; 16], m_flags: u32) {
        self.flags |= m_flags | flags::DIRTY_TYPE | flags::DIRTY_INVERSE;
        self.m = if only(self.flags, flags::FLAGS_3D) {
            matmul34(&self.m, m)
        } else {
            matmul4(&self.m, m)
        };
    }

    /// `a * b` (used for the modelview-projection product).
    pub fn product(a: &Matrix, b: &Matrix) -> Matrix {
        let flags_ = a.flags | b.flags | flags::DIRTY_TYPE | flags::DIRTY_INVERSE;
        let m = if only(flags_, flags::FLAGS_3D) {
            matmul34(&a.m, &b.m)
        } else {
            matmul4(&a.m, &b.m)
        };
        Matrix {
            m,
            inv: IDENTITY,
            flags: flags_,
            kind: Kind::General,
        }
    }

    /// `glRotatef(angle, x, y, z)`: angle in degrees; the axis is normalised, and an axis
    /// shorter than 1e-4 leaves the matrix unchanged (GL leaves it undefined; Mesa's rule).
    pub fn rotate(&mut self, angle: f32, x: f32, y: f32, z: f32) {
        // Sine and cosine in double precision, rounded to float: the values Mesa 22 (the
        // reference of the tutorial probes) stores, `(GLfloat) sin(angle * M_PI / 180.0)`.
        let rad = angle as f64 * std::f64::consts::PI / 180.0;
        let (s, c) = (rad.sin() as f32, rad.cos() as f32);
        let mut m = IDENTITY;
        let axis_aligned = if x == 0.0 && y == 0.0 && z != 0.0 {
            set(&mut m, 0, 0, c);
            set(&mut m, 1, 1, c);
            let s = if z < 0.0 { -s } else { s };
            set(&mut m, 0, 1, -s);
            set(&mut m, 1, 0, s);
            true
        } else if x == 0.0 && z == 0.0 && y != 0.0 {
            set(&mut m, 0, 0, c);
            set(&mut m, 2, 2, c);
            let s = if y < 0.0 { -s } else { s };
            set(&mut m, 0, 2, s);
            set(&mut m, 2, 0, -s);
            true
        } else if y == 0.0 && z == 0.0 && x != 0.0 {
            set(&mut m, 1, 1, c);
            set(&mut m, 2, 2, c);
            let s = if x < 0.0 { -s } else { s };
            set(&mut m, 1, 2, -s);
            set(&mut m, 2, 1, s);
            true
        } else {
            false
        };
        if !axis_aligned {
            let mag = (x * x + y * y + z * z).sqrt();
            // Also rejects NaN axes: no rotation rather than a NaN matrix.
            if mag.is_nan() || mag <= 1.0e-4 {
                return;
            }
            let (x, y, z) = (x / mag, y / mag, z / mag);
            let (xx, yy, zz) = (x * x, y * y, z * z);
            let (xy, yz, zx) = (x * y, y * z, z * x);
            let (xs, ys, zs) = (x * s, y * s, z * s);
            let one_c = 1.0 - c;
            set(&mut m, 0, 0, one_c * xx + c);
            set(&mut m, 0, 1, one_c * xy - zs);
            set(&mut m, 0, 2, one_c * zx + ys);
            set(&mut m, 1, 0, one_c * xy + zs);
            set(&mut m, 1, 1, one_c * yy + c);
            set(&mut m, 1, 2, one_c * yz - xs);
            set(&mut m, 2, 0, one_c * zx - ys);
            set(&mut m, 2, 1, one_c * yz + xs);
            set(&mut m, 2, 2, one_c * zz + c);
        }
        self.mul_known(&m, flags::ROTATION);
    }

    /// `glTranslatef`.
    // `a += b` would add the old translation first and round differently from Mesa.
    #[allow(clippy::assign_op_pattern)]
    pub fn translate(&mut self, x: f32, y: f32, z: f32) {
        let m = &mut self.m;
        for r in 0..4 {
            m[12 + r] = m[r] * x + m[4 + r] * y + m[8 + r] * z + m[12 + r];
        }
        self.flags |= flags::TRANSLATION | flags::DIRTY_TYPE | flags::DIRTY_INVERSE;
    }

    /// `glScalef`.
    pub fn scale(&mut self, x: f32, y: f32, z: f32) {
        for r in 0..4 {
            self.m[r] *= x;
            self.m[4 + r] *= y;
            self.m[8 + r] *= z;
        }
        self.flags |= if (x - y).abs() < 1e-8 && (x - z).abs() < 1e-8 {
            flags::UNIFORM_SCALE
        } else {
            flags::GENERAL_SCALE
        };
        self.flags |= flags::DIRTY_TYPE | flags::DIRTY_INVERSE;
    }

    /// `glOrtho` with the arguments already converted to f32 (the caller has rejected
    /// degenerate volumes).
    pub fn ortho(&mut self, l: f32, r: f32, b: f32, t: f32, n: f32, f: f32) {
        let mut m = [0.0f32; 16];
        set(&mut m, 0, 0, 2.0 / (r - l));
        set(&mut m, 0, 3, -(r + l) / (r - l));
        set(&mut m, 1, 1, 2.0 / (t - b));
        set(&mut m, 1, 3, -(t + b) / (t - b));
        set(&mut m, 2, 2, -2.0 / (f - n));
        set(&mut m, 2, 3, -(f + n) / (f - n));
        set(&mut m, 3, 3, 1.0);
        self.mul_known(&m, flags::GENERAL_SCALE | flags::TRANSLATION);
    }

    /// `glFrustum` with the arguments already converted to f32 and validated.
    pub fn frustum(&mut self, l: f32, r: f32, b: f32, t: f32, n: f32, f: f32) {
        let mut m = [0.0f32; 16];
        set(&mut m, 0, 0, (2.0 * n) / (r - l));
        set(&mut m, 0, 2, (r + l) / (r - l));
        set(&mut m, 1, 1, (2.0 * n) / (t - b));
        set(&mut m, 1, 2, (t + b) / (t - b));
        set(&mut m, 2, 2, -(f + n) / (f - n));
        set(&mut m, 2, 3, -(2.0 * f * n) / (f - n));
        set(&mut m, 3, 2, -1.0);
        self.mul_known(&m, flags::PERSPECTIVE);
    }

    /// Whether the matrix preserves lengths (rotations and translations only); decides
    /// whether `gl_NormalScale` is computed or 1.
    pub fn is_length_preserving(&mut self) -> bool {
        self.analyse();
        only(self.flags, flags::LENGTH_PRESERVING)
    }

    /// The inverse, computed on first use after a change (identity if singular).
    pub fn inverse(&mut self) -> &[f32; 16] {
        self.analyse();
        &self.inv
    }

    /// Brings the classification and the inverse up to date (Mesa's `_math_matrix_analyse`).
    fn analyse(&mut self) {
        if self.flags & flags::DIRTY_TYPE != 0 {
            if self.flags & flags::DIRTY_FLAGS != 0 {
                self.analyse_from_scratch();
            } else {
                self.analyse_from_flags();
            }
        }
        if self.flags & flags::DIRTY_INVERSE != 0 {
            match self.invert() {
                Some(inv) => {
                    self.inv = inv;
                    self.flags &= !flags::SINGULAR;
                }
                None => {
                    self.inv = IDENTITY;
                    self.flags |= flags::SINGULAR;
                }
            }
            self.flags &= !flags::DIRTY_INVERSE;
        }
        self.flags &= !(flags::DIRTY_FLAGS | flags::DIRTY_TYPE);
    }

    fn analyse_from_flags(&mut self) {
        let m = &self.m;
        self.kind = if only(self.flags, 0) {
            Kind::Identity
        } else if only(
            self.flags,
            flags::TRANSLATION | flags::UNIFORM_SCALE | flags::GENERAL_SCALE,
        ) {
            if m[10] == 1.0 && m[14] == 0.0 {
                Kind::NoRot2d
            } else {
                Kind::NoRot3d
            }
        } else if only(self.flags, flags::FLAGS_3D) {
            if m[8] == 0.0
                && m[9] == 0.0
                && m[2] == 0.0
                && m[6] == 0.0
                && m[10] == 1.0
                && m[14] == 0.0
            {
                Kind::Affine2d
            } else {
                Kind::Affine3d
            }
        } else if m[4] == 0.0
            && m[12] == 0.0
            && m[1] == 0.0
            && m[13] == 0.0
            && m[2] == 0.0
            && m[6] == 0.0
            && m[3] == 0.0
            && m[7] == 0.0
            && m[11] == -1.0
            && m[15] == 0.0
        {
            Kind::Perspective
        } else {
            Kind::General
        };
    }

    fn analyse_from_scratch(&mut self) {
        const fn zero(i: u32) -> u32 {
            1 << i
        }
        const fn one(i: u32) -> u32 {
            1 << (i + 16)
        }
        const NO_TRX: u32 = zero(12) | zero(13) | zero(14);
        const NO_2D_SCALE: u32 = one(0) | one(5);
        const IDENT: u32 = one(0)
            | zero(4)
            | zero(8)
            | zero(12)
            | zero(1)
            | one(5)
            | zero(9)
            | zero(13)
            | zero(2)
            | zero(6)
            | one(10)
            | zero(14)
            | zero(3)
            | zero(7)
            | zero(11)
            | one(15);
        const NO_ROT_2D: u32 = zero(4)
            | zero(8)
            | zero(1)
            | zero(9)
            | zero(2)
            | zero(6)
            | one(10)
            | zero(14)
            | zero(3)
            | zero(7)
            | zero(11)
            | one(15);
        const AFFINE_2D: u32 = zero(8)
            | zero(9)
            | zero(2)
            | zero(6)
            | one(10)
            | zero(14)
            | zero(3)
            | zero(7)
            | zero(11)
            | one(15);
        const NO_ROT_3D: u32 = zero(4)
            | zero(8)
            | zero(1)
            | zero(9)
            | zero(2)
            | zero(6)
            | zero(3)
            | zero(7)
            | zero(11)
            | one(15);
        const AFFINE_3D: u32 = zero(3) | zero(7) | zero(11) | one(15);
        const PERSP: u32 = zero(4)
            | zero(12)
            | zero(1)
            | zero(13)
            | zero(2)
            | zero(6)
            | zero(3)
            | zero(7)
            | zero(15);

        let m = &self.m;
        // Bits 0-15: element is 0. Bits 16, 21, 26, 31: diagonal element is 1 (the `one`
        // positions of 0, 5, 10, 15 coincide with `zero` positions shifted by 16).
        let mut mask = 0u32;
        for (i, &v) in m.iter().enumerate() {
            if v == 0.0 {
                mask |= 1 << i;
            }
        }
        for d in [0usize, 5, 10, 15] {
            if m[d] == 1.0 {
                mask |= 1 << (d + 16);
            }
        }
        let sq = |x: f32| x * x;
        let eps2 = sq(1e-6);
        let mut f = self.flags & !flags::GEOMETRY;
        if mask & NO_TRX != NO_TRX {
            f |= flags::TRANSLATION;
        }
        let kind = if mask == IDENT {
            Kind::Identity
        } else if mask & NO_ROT_2D == NO_ROT_2D {
            if mask & NO_2D_SCALE != NO_2D_SCALE {
                f |= flags::GENERAL_SCALE;
            }
            Kind::NoRot2d
        } else if mask & AFFINE_2D == AFFINE_2D {
            let mm = m[0] * m[0] + m[1] * m[1];
            let m4m4 = m[4] * m[4] + m[5] * m[5];
            let mm4 = m[0] * m[4] + m[1] * m[5];
            if sq(mm - 1.0) > eps2 || sq(m4m4 - 1.0) > eps2 {
                f |= flags::GENERAL_SCALE;
            }
            f |= if sq(mm4) > eps2 {
                flags::GENERAL_3D
            } else {
                flags::ROTATION
            };
            Kind::Affine2d
        } else if mask & NO_ROT_3D == NO_ROT_3D {
            if sq(m[0] - m[5]) < eps2 && sq(m[0] - m[10]) < eps2 {
                if sq(m[0] - 1.0) > eps2 {
                    f |= flags::UNIFORM_SCALE;
                }
            } else {
                f |= flags::GENERAL_SCALE;
            }
            Kind::NoRot3d
        } else if mask & AFFINE_3D == AFFINE_3D {
            let dot3 = |a: usize, b: usize| m[a] * m[b] + m[a + 1] * m[b + 1] + m[a + 2] * m[b + 2];
            let (c1, c2, c3, d1) = (dot3(0, 0), dot3(4, 4), dot3(8, 8), dot3(0, 4));
            if sq(c1 - c2) < eps2 && sq(c1 - c3) < eps2 {
                if sq(c1 - 1.0) > eps2 {
                    f |= flags::UNIFORM_SCALE;
                }
            } else {
                f |= flags::GENERAL_SCALE;
            }
            if sq(d1) < eps2 {
                // Column 2 must be the cross product of columns 0 and 1 for a rotation.
                let cp = [
                    m[1] * m[6] - m[2] * m[5] - m[8],
                    m[2] * m[4] - m[0] * m[6] - m[9],
                    m[0] * m[5] - m[1] * m[4] - m[10],
                ];
                f |= if cp[0] * cp[0] + cp[1] * cp[1] + cp[2] * cp[2] < eps2 {
                    flags::ROTATION
                } else {
                    flags::GENERAL_3D
                };
            } else {
                f |= flags::GENERAL_3D;
            }
            Kind::Affine3d
        } else if mask & PERSP == PERSP && m[11] == -1.0 {
            f |= flags::GENERAL;
            Kind::Perspective
        } else {
            f |= flags::GENERAL;
            Kind::General
        };
        self.flags = f;
        self.kind = kind;
    }

    fn invert(&self) -> Option<[f32; 16]> {
        match self.kind {
            Kind::General | Kind::Perspective => invert_general(&self.m),
            Kind::Identity => Some(IDENTITY),
            Kind::NoRot3d => self.invert_no_rot(3),
            Kind::NoRot2d => self.invert_no_rot(2),
            Kind::Affine2d | Kind::Affine3d => self.invert_affine(),
        }
    }

    /// Inverse of a diagonal scale plus translation in the first `dims` axes.
    fn invert_no_rot(&self, dims: usize) -> Option<[f32; 16]> {
        let m = &self.m;
        if (0..dims).any(|i| at(m, i, i) == 0.0) {
            return None;
        }
        let mut out = IDENTITY;
        for i in 0..dims {
            set(&mut out, i, i, 1.0 / at(m, i, i));
        }
        if self.flags & flags::TRANSLATION != 0 {
            for i in 0..dims {
                let t = -(at(m, i, 3) * at(&out, i, i));
                set(&mut out, i, 3, t);
            }
        }
        Some(out)
    }

    /// Inverse of an affine matrix: a transpose (rotation), a scaled transpose (rotation
    /// with uniform scale), or the adjugate of the 3x3 part; then the translation.
    fn invert_affine(&self) -> Option<[f32; 16]> {
        let m = &self.m;
        let mut out = IDENTITY;
        if !only(self.flags, flags::ANGLE_PRESERVING) {
            return invert_affine_general(m);
        }
        if self.flags & flags::UNIFORM_SCALE != 0 {
            let scale =
                at(m, 0, 0) * at(m, 0, 0) + at(m, 0, 1) * at(m, 0, 1) + at(m, 0, 2) * at(m, 0, 2);
            if scale == 0.0 {
                return None;
            }
            let scale = 1.0 / scale;
            for r in 0..3 {
                for c in 0..3 {
                    set(&mut out, c, r, scale * at(m, r, c));
                }
            }
        } else if self.flags & flags::ROTATION != 0 {
            for r in 0..3 {
                for c in 0..3 {
                    set(&mut out, c, r, at(m, r, c));
                }
            }
        } else {
            for r in 0..3 {
                set(&mut out, r, 3, -at(m, r, 3));
            }
            return Some(out);
        }
        if self.flags & flags::TRANSLATION != 0 {
            affine_translation(m, &mut out);
        }
        Some(out)
    }
}

/// The translation column of an affine inverse whose 3x3 part is already in `out`.
fn affine_translation(m: &[f32; 16], out: &mut [f32; 16]) {
    for r in 0..3 {
        let t = -(at(m, 0, 3) * at(out, r, 0)
            + at(m, 1, 3) * at(out, r, 1)
            + at(m, 2, 3) * at(out, r, 2));
        set(out, r, 3, t);
    }
}

/// Inverse of an affine matrix through the 3x3 adjugate (Mesa's `invert_matrix_3d_general`,
/// after Graphics Gems II). The determinant sums positive and negative terms separately.
fn invert_affine_general(m: &[f32; 16]) -> Option<[f32; 16]> {
    let terms = [
        at(m, 0, 0) * at(m, 1, 1) * at(m, 2, 2),
        at(m, 1, 0) * at(m, 2, 1) * at(m, 0, 2),
        at(m, 2, 0) * at(m, 0, 1) * at(m, 1, 2),
        -at(m, 2, 0) * at(m, 1, 1) * at(m, 0, 2),
        -at(m, 1, 0) * at(m, 0, 1) * at(m, 2, 2),
        -at(m, 0, 0) * at(m, 2, 1) * at(m, 1, 2),
    ];
    let (mut pos, mut neg) = (0.0f32, 0.0f32);
    for t in terms {
        if t >= 0.0 {
            pos += t;
        } else {
            neg += t;
        }
    }
    let det = pos + neg;
    // `!(x >= y)` also catches a NaN determinant.
    if !(det.abs() >= 1e-25) {
        return None;
    }
    let det = 1.0 / det;
    let mut out = IDENTITY;
    set(
        &mut out,
        0,
        0,
        (at(m, 1, 1) * at(m, 2, 2) - at(m, 2, 1) * at(m, 1, 2)) * det,
    );
    set(
        &mut out,
        0,
        1,
        -(at(m, 0, 1) * at(m, 2, 2) - at(m, 2, 1) * at(m, 0, 2)) * det,
    );
    set(
        &mut out,
        0,
        2,
        (at(m, 0, 1) * at(m, 1, 2) - at(m, 1, 1) * at(m, 0, 2)) * det,
    );
    set(
        &mut out,
        1,
        0,
        -(at(m, 1, 0) * at(m, 2, 2) - at(m, 2, 0) * at(m, 1, 2)) * det,
    );
    set(
        &mut out,
        1,
        1,
        (at(m, 0, 0) * at(m, 2, 2) - at(m, 2, 0) * at(m, 0, 2)) * det,
    );
    set(
        &mut out,
        1,
        2,
        -(at(m, 0, 0) * at(m, 1, 2) - at(m, 1, 0) * at(m, 0, 2)) * det,
    );
    set(
        &mut out,
        2,
        0,
        (at(m, 1, 0) * at(m, 2, 1) - at(m, 2, 0) * at(m, 1, 1)) * det,
    );
    set(
        &mut out,
        2,
        1,
        -(at(m, 0, 0) * at(m, 2, 1) - at(m, 2, 0) * at(m, 0, 1)) * det,
    );
    set(
        &mut out,
        2,
        2,
        (at(m, 0, 0) * at(m, 1, 1) - at(m, 1, 0) * at(m, 0, 1)) * det,
    );
    affine_translation(m, &mut out);
    Some(out)
}

/// General 4x4 inverse: Gaussian elimination with partial pivoting on `[M | I]`, the
/// elimination order of Mesa's `invert_matrix_general` (after Jacques Leroy).
fn invert_general(m: &[f32; 16]) -> Option<[f32; 16]> {
    let mut rows = [[0.0f32; 8]; 4];
    for (r, row) in rows.iter_mut().enumerate() {
        for c in 0..4 {
            row[c] = at(m, r, c);
        }
        row[4 + r] = 1.0;
    }
    // `order[k]` is the row currently in pivot position k (Mesa swaps row pointers).
    let mut order = [0usize, 1, 2, 3];
    for col in 0..3 {
        // Bubble the largest |pivot| up from the bottom, as Mesa's chain of swaps does.
        for k in (col + 1..4).rev() {
            if rows[order[k]][col].abs() > rows[order[k - 1]][col].abs() {
                order.swap(k, k - 1);
            }
        }
        let p = order[col];
        if rows[p][col] == 0.0 {
            return None;
        }
        let pivot_row = rows[p];
        for &r in &order[col + 1..] {
            let f = rows[r][col] / pivot_row[col];
            for c in col + 1..4 {
                rows[r][c] -= f * pivot_row[c];
            }
            // Mesa skips the identity half's zero entries of the pivot row only in the first
            // two passes; skipping a zero also in the third changes nothing (x - f * 0 = x).
            for c in 4..8 {
                if pivot_row[c] != 0.0 {
                    rows[r][c] -= f * pivot_row[c];
                }
            }
        }
    }
    let [r0, r1, r2, r3] = order;
    if rows[r3][3] == 0.0 {
        return None;
    }
    // Back substitution.
    let s = 1.0 / rows[r3][3];
    for c in 4..8 {
        rows[r3][c] *= s;
    }
    let m2 = rows[r2][3];
    let s = 1.0 / rows[r2][2];
    for c in 4..8 {
        rows[r2][c] = s * (rows[r2][c] - rows[r3][c] * m2);
    }
    let m1 = rows[r1][3];
    for c in 4..8 {
        rows[r1][c] -= rows[r3][c] * m1;
    }
    let m0 = rows[r0][3];
    for c in 4..8 {
        rows[r0][c] -= rows[r3][c] * m0;
    }
    let m1 = rows[r1][2];
    let s = 1.0 / rows[r1][1];
    for c in 4..8 {
        rows[r1][c] = s * (rows[r1][c] - rows[r2][c] * m1);
    }
    let m0 = rows[r0][2];
    for c in 4..8 {
        rows[r0][c] -= rows[r2][c] * m0;
    }
    let m0 = rows[r0][1];
    let s = 1.0 / rows[r0][0];
    for c in 4..8 {
        rows[r0][c] = s * (rows[r0][c] - rows[r1][c] * m0);
    }
    let mut out = [0.0f32; 16];
    for (k, &r) in order.iter().enumerate() {
        for c in 0..4 {
            set(&mut out, k, c, rows[r][4 + c]);
        }
    }
    if out.iter().all(|v| v.is_finite()) {
        Some(out)
    } else {
        None
    }
}

/// The transpose of a column-major 4x4 matrix.
pub fn transpose(m: &[f32; 16]) -> [f32; 16] {
    let mut t = [0.0f32; 16];
    for r in 0..4 {
        for c in 0..4 {
            t[r * 4 + c] = m[c * 4 + r];
        }
    }
    t
}

/// `m * p` for a point (Mesa's `TRANSFORM_POINT`).
pub fn transform_point(m: &[f32; 16], p: [f32; 4]) -> [f32; 4] {
    let mut q = [0.0f32; 4];
    for (r, q) in q.iter_mut().enumerate() {
        *q = m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r] * p[3];
    }
    q
}

/// The upper 3x3 of `m` times a direction (Mesa's `TRANSFORM_DIRECTION`).
pub fn transform_direction(m: &[f32; 16], d: [f32; 3]) -> [f32; 3] {
    let mut q = [0.0f32; 3];
    for (r, q) in q.iter_mut().enumerate() {
        *q = d[0] * m[r] + d[1] * m[4 + r] + d[2] * m[8 + r];
    }
    q
}

/// The row vector `v` times `m` (`u = v M`): how plane equations are carried to eye space by
/// the inverse modelview (Mesa's `_mesa_transform_vector`).
pub fn transform_plane(v: [f32; 4], m: &[f32; 16]) -> [f32; 4] {
    let mut u = [0.0f32; 4];
    for (c, u) in u.iter_mut().enumerate() {
        *u = v[0] * m[c * 4] + v[1] * m[c * 4 + 1] + v[2] * m[c * 4 + 2] + v[3] * m[c * 4 + 3];
    }
    u
}

/// Normalises a 3-vector in place unless it is zero (Mesa's `NORMALIZE_3FV`: the squared
/// length, one reciprocal square root, three products).
pub fn normalize3(v: &mut [f32; 3]) {
    let len2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    if len2 != 0.0 {
        let inv = 1.0 / len2.sqrt();
        for c in v.iter_mut() {
            *c *= inv;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mul_check(a: &[f32; 16], b: &[f32; 16]) -> f32 {
        let p = matmul4(a, b);
        p.iter()
            .zip(IDENTITY.iter())
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f32::max)
    }

    #[test]
    fn rotation_inverse_is_exact_transpose() {
        let mut m = Matrix::identity();
        m.translate(0.0, 0.0, -4.0);
        m.rotate(-55.0, 1.0, 0.0, 0.0);
        m.rotate(20.0, 0.0, 0.0, 1.0);
        let cols = *m.cols();
        let inv = *m.inverse();
        for r in 0..3 {
            for c in 0..3 {
                assert_eq!(at(&inv, r, c), at(&cols, c, r));
            }
        }
        assert!(mul_check(&cols, &inv) < 1e-6);
        assert!(m.is_length_preserving());
    }

    #[test]
    fn general_inverse_of_a_perspective_matrix() {
        let mut m = Matrix::identity();
        m.frustum(-1.0, 1.0, -0.75, 0.75, 1.0, 100.0);
        m.translate(0.5, -0.25, -3.0);
        let cols = *m.cols();
        let inv = *m.inverse();
        assert!(mul_check(&cols, &inv) < 1e-5, "{inv:?}");
    }

    #[test]
    fn general_inverse_needs_pivoting() {
        // A permutation with a zero in the (0,0) position: only partial pivoting inverts it.
        let m = Matrix::from_cols([
            0.0, 1.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 4.0, 0.0, 0.0, 8.0, 0.0,
        ]);
        let mut m2 = m.clone();
        let inv = *m2.inverse();
        assert!(mul_check(m.cols(), &inv) < 1e-7, "{inv:?}");
    }

    #[test]
    fn singular_matrices_invert_to_identity() {
        let mut m = Matrix::identity();
        m.scale(0.0, 1.0, 1.0);
        assert_eq!(*m.inverse(), IDENTITY);
        let mut z = Matrix::from_cols([0.0; 16]);
        assert_eq!(*z.inverse(), IDENTITY);
        let mut nan = Matrix::from_cols([f32::NAN; 16]);
        assert_eq!(*nan.inverse(), IDENTITY);
        let mut shear = Matrix::from_cols([
            1.0, 2.0, 0.0, 0.0, 2.0, 4.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
        ]);
        assert_eq!(*shear.inverse(), IDENTITY);
    }

    #[test]
    fn scale_translate_inverse() {
        let mut m = Matrix::identity();
        m.translate(1.0, 2.0, 3.0);
        m.scale(2.0, 4.0, 8.0);
        let inv = *m.inverse();
        assert_eq!(inv[0], 0.5);
        assert_eq!(inv[5], 0.25);
        assert_eq!(inv[10], 0.125);
        // (T S)^-1 = S^-1 T^-1: the translation is -S^-1 t.
        assert_eq!(&inv[12..15], &[-0.5, -0.5, -0.375]);
        assert!(mul_check(m.cols(), &inv) < 1e-7);
        assert!(!m.is_length_preserving());
    }

    #[test]
    fn classification_from_scratch_of_a_loaded_rotation() {
        let mut r = Matrix::identity();
        r.rotate(30.0, 0.0, 1.0, 0.0);
        r.translate(1.0, 0.0, 0.0);
        let mut loaded = Matrix::from_cols(*r.cols());
        let inv = *loaded.inverse();
        assert_eq!(loaded.kind, Kind::Affine3d);
        assert!(loaded.flags & flags::ROTATION != 0);
        assert_eq!(inv, *r.inverse());
    }

    #[test]
    fn degenerate_axis_leaves_matrix_unchanged() {
        let mut m = Matrix::identity();
        m.rotate(45.0, 0.0, 0.0, 0.0);
        m.rotate(45.0, f32::NAN, 1.0, 0.0);
        assert_eq!(*m.cols(), IDENTITY);
    }

    #[test]
    fn plane_transform_is_row_vector_times_matrix() {
        let mut m = Matrix::identity();
        m.translate(0.0, 0.0, -4.0);
        let inv = *m.inverse();
        // The plane z = 0 in object space is z = -4 in eye space: (0, 0, 1, 4).
        assert_eq!(
            transform_plane([0.0, 0.0, 1.0, 0.0], &inv),
            [0.0, 0.0, 1.0, 4.0]
        );
    }
}
