//! The monitor's ring of kept revolutions: `R` slots written in place (a
//! revolution is narrowed straight into its slot, and the one leaving is
//! not moved out), oldest first.

/// At most `R` values, oldest first.
#[derive(Clone, Debug)]
pub(super) struct Ring<T, const R: usize> {
    slots: [T; R],
    /// The oldest's slot, and how many are kept.
    start: usize,
    len: usize,
}

impl<T: Copy, const R: usize> Ring<T, R> {
    /// Empty, every slot `fill`.
    pub(super) const fn new(fill: T) -> Self {
        Self { slots: [fill; R], start: 0, len: 0 }
    }

    pub(super) fn len(&self) -> usize {
        self.len
    }

    pub(super) fn is_empty(&self) -> bool {
        self.len == 0
    }

    pub(super) fn clear(&mut self) {
        (self.start, self.len) = (0, 0);
    }

    /// The slot of a new newest value, the oldest dropped if `limit`
    /// (≤ `R`) are kept: the caller writes all of it.
    pub(super) fn push_slot(&mut self, limit: usize) -> &mut T {
        let slot = (self.start + self.len) % R;
        if self.len >= limit.min(R) {
            self.start = (self.start + 1) % R;
        } else {
            self.len += 1;
        }
        &mut self.slots[slot]
    }

    /// Adds `value` as the newest (the oldest dropped if full).
    pub(super) fn push_back(&mut self, value: T) {
        *self.push_slot(R) = value;
    }

    /// Oldest first.
    pub(super) fn iter(&self) -> impl Iterator<Item = &T> {
        let (first, second) = if self.start + self.len <= R {
            (&self.slots[self.start..self.start + self.len], &self.slots[..0])
        } else {
            (&self.slots[self.start..], &self.slots[..self.start + self.len - R])
        };
        first.iter().chain(second)
    }
}

#[cfg(test)]
mod tests {
    use super::Ring;

    #[test]
    fn the_ring_keeps_the_newest_oldest_first() {
        let mut r = Ring::<u32, 4>::new(0);
        assert!(r.is_empty());
        for v in 1..=3 {
            *r.push_slot(3) = v;
        }
        assert_eq!(r.iter().copied().collect::<heapless::Vec<_, 4>>(), [1, 2, 3]);
        for v in 4..=9 {
            *r.push_slot(3) = v;
            let want: heapless::Vec<u32, 4> = (v - 2..=v).collect();
            assert_eq!(r.iter().copied().collect::<heapless::Vec<_, 4>>(), want);
        }
        r.push_back(10);
        assert_eq!(r.len(), 4);
        assert_eq!(r.iter().copied().collect::<heapless::Vec<_, 4>>(), [7, 8, 9, 10]);
        r.clear();
        assert_eq!(r.iter().count(), 0);
    }
}
