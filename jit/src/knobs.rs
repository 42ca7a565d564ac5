//! The approximations a draw may make, one named knob each, and the tiers that compose them.
//!
//! A tier ([`Precision`]) is a promise about error against the f64 reference render; a knob is
//! one approximation with a bound of its own (each field's documentation). [`Knobs::of`] gives
//! the knobs of a tier; the engine applies a tier's knobs to each draw unless the context sets
//! others, which is how the accuracy harness measures one knob at a time.

use std::fmt;

use crate::Precision;

/// Which approximations a draw makes; all off is the precise pipeline, bit for bit.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Knobs {
    /// The [`Precision::Fast`] math: lower-degree transcendentals, Newton `inversesqrt`,
    /// contracted `a * b + c` (errors of 1e-6 to 1e-4 relative per built-in; the tables are in
    /// `docs/accuracy.md`).
    pub fast_math: bool,
    /// One fragment shader call per 2x2 pixels of opaque draws
    /// (`tessera_raster::FragmentKernel::coarse`, `docs/raster.md`), for the programs
    /// `tessera_glsl::coarse` finds eligible, whose kernels pay for it, and whose implicit-LOD
    /// lookups read textures without mipmaps (`docs/engine.md`); coverage and depth stay per
    /// pixel. Error: every input is taken at the coarse pixel's centre, half a pixel from the
    /// pixel's own in x and in y, so a colour affine in screen space is off by at most
    /// `(|dc/dx| + |dc/dy|) / 2`; on the tutorial scenes PSNR 41.7-58.8 dB against precise.
    pub coarse_shading: bool,
    /// Unorm8 textures (complete 2D RGBA8, wrap modes that never read the border) filtered
    /// in 8-bit fixed point as llvmpipe does: weights quantised to 1/256, each lerp rounded
    /// to 8 bits; within 1.996/255 of the float filter per channel bilinearly, 2.994/255
    /// with a mip lerp, NEAREST exact (`jit/src/sample/filter/fixed.rs`).
    pub fixed_filter: bool,
    /// Colour into RGBA8 buffers in integer SIMD: the conversion is `trunc(c * 255 + 1/2)`
    /// in f32 (one step above GL's only where `c * 255` is within half an ulp below a half
    /// step), and blending (every GL 2.0 factor and equation) is unorm8 arithmetic with
    /// 16-bit intermediates instead of the f32 formula: within 2/255 per channel of GL's
    /// formula in exact arithmetic (exact when source and constant are unorm8 values).
    pub integer_color: bool,
}

impl Knobs {
    /// Every knob's name, as `--knobs` and the harness spell it.
    pub const NAMES: &'static [&'static str] = &[
        "fast_math",
        "fixed_filter",
        "integer_color",
        "coarse_shading",
    ];

    /// The knobs of tier `tier`.
    pub const fn of(tier: Precision) -> Knobs {
        match tier {
            Precision::Precise => Knobs {
                fast_math: false,
                fixed_filter: false,
                integer_color: false,
                coarse_shading: false,
            },
            Precision::Fast => Knobs {
                fast_math: true,
                fixed_filter: true,
                integer_color: true,
                coarse_shading: false,
            },
            Precision::Draft => Knobs {
                fast_math: true,
                fixed_filter: true,
                integer_color: true,
                coarse_shading: true,
            },
        }
    }

    /// Knob `name` alone; `None` for an unknown name.
    pub fn only(name: &str) -> Option<Knobs> {
        let mut k = Knobs::default();
        k.set(name, true).then_some(k)
    }

    /// Turns knob `name` on or off; false for an unknown name.
    pub fn set(&mut self, name: &str, on: bool) -> bool {
        match self.field(name) {
            Some(f) => {
                *f = on;
                true
            }
            None => false,
        }
    }

    /// Whether knob `name` is on; `None` for an unknown name.
    pub fn get(mut self, name: &str) -> Option<bool> {
        self.field(name).map(|f| *f)
    }

    /// The math tier programs compile with under these knobs.
    pub fn math(self) -> Precision {
        if self.fast_math {
            Precision::Fast
        } else {
            Precision::Precise
        }
    }

    fn field(&mut self, name: &str) -> Option<&mut bool> {
        match name {
            "fast_math" => Some(&mut self.fast_math),
            "fixed_filter" => Some(&mut self.fixed_filter),
            "integer_color" => Some(&mut self.integer_color),
            "coarse_shading" => Some(&mut self.coarse_shading),
            _ => None,
        }
    }

    /// The names of the knobs that are on, in [`Knobs::NAMES`] order.
    pub fn on(self) -> impl Iterator<Item = &'static str> {
        Knobs::NAMES
            .iter()
            .copied()
            .filter(move |n| self.get(n) == Some(true))
    }
}

/// The knobs that are on, comma-separated (`none` when none is): the form
/// [`Knobs::from_str`](std::str::FromStr) reads.
impl fmt::Display for Knobs {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut any = false;
        for n in self.on() {
            if any {
                f.write_str(",")?;
            }
            f.write_str(n)?;
            any = true;
        }
        if !any {
            f.write_str("none")?;
        }
        Ok(())
    }
}

/// A comma-separated list of knob names, or `none`.
impl std::str::FromStr for Knobs {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let mut k = Knobs::default();
        if s.trim() == "none" {
            return Ok(k);
        }
        for name in s.split(',').map(str::trim).filter(|n| !n.is_empty()) {
            if !k.set(name, true) {
                return Err(format!(
                    "unknown knob `{name}` (expected a comma-separated list of {}, or `none`)",
                    Knobs::NAMES.join(", ")
                ));
            }
        }
        Ok(k)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for &n in Knobs::NAMES {
            let k = Knobs::only(n).expect("a listed name is a knob");
            assert_eq!(k.to_string(), n);
            assert_eq!(n.parse::<Knobs>(), Ok(k));
        }
        assert_eq!(Knobs::default().to_string(), "none");
        assert_eq!("none".parse::<Knobs>(), Ok(Knobs::default()));
        assert!("fast_math,bogus".parse::<Knobs>().is_err());
        assert!(Knobs::only("bogus").is_none());
    }

    #[test]
    fn precise_has_no_knob_and_tiers_nest() {
        assert_eq!(Knobs::of(Precision::Precise), Knobs::default());
        for &n in Knobs::NAMES {
            let fast = Knobs::of(Precision::Fast).get(n);
            let draft = Knobs::of(Precision::Draft).get(n);
            assert!(fast <= draft, "{n} is in fast but not in draft");
        }
    }
}
