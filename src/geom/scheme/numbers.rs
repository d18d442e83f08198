//! [`Numbers`]: one coordinate of the block kernels' lanes, each vector of
//! it on a cache line of its own.
//!
//! The kernels read and write their lanes (`x, y, nx, ny` of many pairs,
//! and the 4-point chains) as whole vectors of up to eight numbers. A
//! `Vec<f64>` starts wherever the allocator puts it, on a 16-byte boundary
//! but mostly not on a line's start (the four lanes of one tile sat 48, 0,
//! 16 and 32 bytes past theirs), so that most eight-wide vectors the loops
//! load or store from a lane's start on straddled two lines. Here a lane's
//! memory is a vector of 64-byte [`Line`]s: number `8k` starts a line, and
//! the loops' vectors that start at a multiple of eight straddle none.
//! (Measured, 10,000 × 6, one thread: MLR m = 3 took 0.81–0.92× and LLR
//! m = 3 0.81–0.89× the time of `Vec<f64>` lanes; M4Pt and L4Pt, whose
//! four-pair stencil loads three vectors of four unaligned whatever the
//! start, 0.91–1.12×, within the noise. Lanes that started 8 bytes before
//! a line made MLR m = 3 1.1× slower than `Vec<f64>` lanes.)
//!
//! It is a slice of `f64` ([`Deref`](std::ops::Deref)), and grows as a
//! `Vec<f64>` does, with the few `Vec` methods the lanes use.

/// Eight numbers on one 64-byte cache line (`align(64)`: `Vec<Line>`'s
/// memory starts on a line).
#[derive(Clone, Copy, Default, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C, align(64))]
struct Line([f64; 8]);

/// Numbers in memory that starts on a cache line (see the module's text).
#[derive(Clone, Default)]
pub(super) struct Numbers {
    /// The numbers, eight a line; those from `len` on are unused.
    lines: Vec<Line>,
    len: usize,
}

impl Numbers {
    /// Empties it, keeping its memory.
    #[inline]
    pub(super) fn clear(&mut self) {
        self.len = 0;
    }

    /// Memory for at least `additional` numbers more, and no more lines
    /// than that needs (as [`Vec::reserve_exact`]).
    #[inline]
    pub(super) fn reserve_exact(&mut self, additional: usize) {
        let need = (self.len + additional).div_ceil(8);
        self.lines
            .reserve_exact(need.saturating_sub(self.lines.len()));
    }

    /// `len` numbers long: those it had up to `len`, then copies of
    /// `value` (as [`Vec::resize`]).
    #[inline]
    pub(super) fn resize(&mut self, len: usize, value: f64) {
        let need = len.div_ceil(8);
        if need > self.lines.len() {
            self.lines.resize(need, Line::default());
        }
        let old = self.len;
        self.len = len;
        if len > old {
            self[old..len].fill(value);
        }
    }
}

impl std::ops::Deref for Numbers {
    type Target = [f64];
    #[inline(always)]
    fn deref(&self) -> &[f64] {
        &bytemuck::cast_slice::<Line, f64>(&self.lines)[..self.len]
    }
}

impl std::ops::DerefMut for Numbers {
    #[inline(always)]
    fn deref_mut(&mut self) -> &mut [f64] {
        let len = self.len;
        &mut bytemuck::cast_slice_mut::<Line, f64>(&mut self.lines)[..len]
    }
}

impl std::fmt::Debug for Numbers {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.iter()).finish()
    }
}

#[cfg(test)]
mod tests {
    use super::Numbers;

    /// Grows, shrinks and grows back as a `Vec<f64>` does, and every
    /// stage's numbers start on a cache line.
    #[test]
    fn numbers_grow_as_a_vec_does_from_a_line_start() {
        let mut numbers = Numbers::default();
        let mut vec: Vec<f64> = Vec::new();
        assert!(numbers.is_empty());
        let steps: [(usize, f64); 7] = [
            (5, 1.0),
            (19, 2.0),
            (3, 3.0),
            (40, 4.0),
            (0, 5.0),
            (8, 6.0),
            (1000, 7.0),
        ];
        for (k, &(len, value)) in steps.iter().enumerate() {
            numbers.resize(len, value);
            vec.resize(len, value);
            // Write the first number so that kept ones differ from fills.
            if let (Some(a), Some(b)) = (numbers.first_mut(), vec.first_mut()) {
                *a = -(k as f64);
                *b = -(k as f64);
            }
            assert_eq!(&numbers[..], &vec[..], "after resize to {len}");
            if len > 0 {
                assert_eq!(numbers.as_ptr() as usize % 64, 0, "after resize to {len}");
            }
        }
        numbers.clear();
        assert!(numbers.is_empty());
        numbers.reserve_exact(100);
        numbers.resize(2, 9.0);
        assert_eq!(&numbers[..], &[9.0, 9.0]);
        assert_eq!(format!("{numbers:?}"), "[9.0, 9.0]");
    }
}
