//! A growable f32 buffer whose first element is 16-byte aligned, without `unsafe`: the
//! allocation is over-sized by three floats and the view starts at the first aligned one.
//! Kernels may then load any 4-float group with aligned SSE loads.

/// A 16-byte-aligned run of f32.
#[derive(Clone, Debug, Default)]
pub struct AlignedF32 {
    buf: Vec<f32>,
    start: usize,
    len: usize,
}

impl AlignedF32 {
    /// `len` zeros.
    pub fn zeroed(len: usize) -> Self {
        let mut a = Self::default();
        a.reset(len);
        a
    }

    /// Resizes to `len` zeros, reusing the allocation when it is large enough (no
    /// allocation per draw once the buffer has grown).
    pub fn reset(&mut self, len: usize) {
        if self.buf.len() < len + 3 {
            self.buf = vec![0.0; len + 3];
        } else {
            self.buf[..len + 3].fill(0.0);
        }
        let addr = self.buf.as_ptr() as usize;
        // f32 is 4-aligned, so at most 3 elements separate it from a 16-byte boundary.
        self.start = ((16 - addr % 16) % 16) / 4;
        self.len = len;
    }

    /// The values.
    pub fn as_slice(&self) -> &[f32] {
        &self.buf[self.start..self.start + self.len]
    }

    /// The values, mutably.
    pub fn as_mut_slice(&mut self) -> &mut [f32] {
        &mut self.buf[self.start..self.start + self.len]
    }

    /// Pointer to element 0 (16-byte aligned), for the kernel ABI.
    pub fn as_ptr(&self) -> *const f32 {
        self.as_slice().as_ptr()
    }

    /// Number of values.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn aligned_and_reused() {
        for n in [0, 1, 5, 64, 1000] {
            let a = AlignedF32::zeroed(n);
            assert_eq!(a.as_ptr() as usize % 16, 0);
            assert_eq!(a.len(), n);
            assert!(a.as_slice().iter().all(|&v| v == 0.0));
        }
        let mut a = AlignedF32::zeroed(100);
        a.as_mut_slice()[7] = 3.0;
        let before = a.buf.as_ptr();
        a.reset(50);
        assert_eq!(a.buf.as_ptr(), before, "no reallocation when shrinking");
        assert_eq!(a.as_slice()[7], 0.0, "reset zeroes");
        assert_eq!(a.as_ptr() as usize % 16, 0);
    }
}
