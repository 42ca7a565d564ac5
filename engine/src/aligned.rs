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
    /// `len` zeros (for sizes known to be small, such as uniform blocks).
    pub fn zeroed(len: usize) -> Self {
        let mut a = Self::default();
        // A failed allocation leaves an empty buffer, which a uniform block never is.
        if a.try_reset(len).is_err() {
            a.len = 0;
        }
        a
    }

    /// Resizes to `len` zeros, reusing the allocation when it is large enough (no
    /// allocation per draw once the buffer has grown). Fails, leaving the buffer empty,
    /// if the memory cannot be had.
    pub fn try_reset(&mut self, len: usize) -> Result<(), std::collections::TryReserveError> {
        let total = len.saturating_add(3);
        if self.buf.len() < total {
            let mut buf = Vec::new();
            if let Err(e) = buf.try_reserve_exact(total) {
                self.buf = Vec::new();
                self.len = 0;
                self.start = 0;
                return Err(e);
            }
            buf.resize(total, 0.0);
            self.buf = buf;
        } else {
            self.buf[..total].fill(0.0);
        }
        let addr = self.buf.as_ptr() as usize;
        // f32 is 4-aligned, so at most 3 elements separate it from a 16-byte boundary.
        self.start = ((16 - addr % 16) % 16) / 4;
        self.len = len;
        Ok(())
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
        a.try_reset(50).unwrap();
        assert_eq!(a.buf.as_ptr(), before, "no reallocation when shrinking");
        assert_eq!(a.as_slice()[7], 0.0, "reset zeroes");
        assert_eq!(a.as_ptr() as usize % 16, 0);
    }
}
