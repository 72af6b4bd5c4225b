//! Event queue: a complete 4-ary tournament tree over particles (the binary tree of
//! Marín, Risso & Cordero 1993 with four children per node). Each particle owns one
//! leaf holding its earliest event time; every inner node holds the winner (earliest
//! time, lower index on ties) of its subtree. Update and pop are `O(log N)`, with no
//! allocation after construction.
//!
//! Layout, for large systems: the popped particle's path to the root changes at every
//! level (it was the winner everywhere), and in 10⁵–10⁶ disks the lower levels are not in
//! the caches. Four siblings share one 64-byte line (an inner node is its time and winner,
//! 16 bytes; a leaf its time alone, four leaves in 32 bytes), so a path touches one line
//! per level and there are half as many levels as in a binary tree.

#[derive(Clone, Copy, Debug)]
struct Node {
    t: f64,
    who: u32,
}

/// Four sibling inner nodes: one cache line.
#[derive(Clone, Copy, Debug)]
#[repr(align(64))]
struct Group([Node; 4]);

/// Four sibling leaf times.
#[derive(Clone, Copy, Debug)]
#[repr(align(32))]
struct Leaves([f64; 4]);

/// Tournament tree over `n` leaves.
#[derive(Clone, Debug)]
pub struct Tree {
    /// Node number of leaf 0: inner nodes are numbered from the root, 1, level by level
    /// (the children of node `k` are `4k − 2 … 4k + 1`), and the leaves follow.
    first_leaf: usize,
    /// Leaf times, four siblings per entry (the leaf's index is its particle: no winner to
    /// store).
    leaf: Vec<Leaves>,
    /// Inner node `k` at position `k + 2`, so that each set of four siblings, which
    /// starts at a node `4k − 2`, fills one [`Group`].
    node: Vec<Group>,
}

/// The earliest of four (time, winner) pairs, the leftmost (lowest index) on ties.
#[inline(always)]
fn best4(c: [Node; 4]) -> Node {
    let a = if c[1].t < c[0].t { c[1] } else { c[0] };
    let b = if c[3].t < c[2].t { c[3] } else { c[2] };
    if b.t < a.t { b } else { a }
}

impl Tree {
    /// A tree with `n` leaves, all at infinite time.
    pub fn new(n: usize) -> Self {
        let mut size = 4;
        while size < n {
            size *= 4;
        }
        let inner = (size - 1) / 3;
        let first_leaf = inner + 1;
        let leaf = crate::core::mem::filled(size / 4, Leaves([f64::INFINITY; 4]));
        let empty = Node {
            t: f64::INFINITY,
            who: 0,
        };
        let mut node = crate::core::mem::filled((inner + 2).div_ceil(4) + 1, Group([empty; 4]));
        // Each inner node's initial winner is the first leaf of its subtree: follow the
        // leftmost child down to the leaves.
        for k in 1..=inner {
            let mut c = k;
            while c < first_leaf {
                c = 4 * c - 2;
            }
            let q = k + 2;
            node[q >> 2].0[q & 3].who = (c - first_leaf) as u32;
        }
        Tree {
            first_leaf,
            leaf,
            node,
        }
    }

    /// Sets the time of leaf `i` and updates its path to the root. The walk stops at the
    /// first node whose winner and time do not change: its ancestors depend on it only.
    #[inline]
    pub fn update(&mut self, i: usize, t: f64) {
        let g = &mut self.leaf[i >> 2].0;
        g[i & 3] = t;
        let base = (i & !3) as u32;
        let c = [0u32, 1, 2, 3].map(|s| Node {
            t: g[s as usize],
            who: base + s,
        });
        let mut w = best4(c);
        let mut k = (self.first_leaf + i + 2) >> 2;
        loop {
            let q = k + 2;
            let p = &mut self.node[q >> 2].0[q & 3];
            if p.who == w.who && p.t.to_bits() == w.t.to_bits() {
                return;
            }
            *p = w;
            if k == 1 {
                return;
            }
            // The siblings of node k: one group.
            let parent = (k + 2) >> 2;
            w = best4(self.node[(k + 2) >> 2].0);
            k = parent;
        }
    }

    /// Starts loading the lowest levels of leaf `i`'s path (the leaf's line and the two
    /// inner levels above it), which in large systems are not in the caches.
    #[inline(always)]
    pub fn prefetch_path(&self, i: usize) {
        crate::core::mem::prefetch(&self.leaf[i >> 2]);
        let k = (self.first_leaf + i + 2) >> 2;
        let g = (k + 2) >> 2;
        crate::core::mem::prefetch(&self.node[g]);
        crate::core::mem::prefetch(&self.node[(g + 2) >> 2]);
    }

    /// The leaf with the earliest time (lowest index on ties) and its time.
    #[inline]
    pub fn top(&self) -> (usize, f64) {
        let root = self.node[0].0[3];
        (root.who as usize, root.t)
    }

    /// Time of leaf `i`.
    pub fn get(&self, i: usize) -> f64 {
        self.leaf[i >> 2].0[i & 3]
    }

    /// Bytes used.
    pub fn bytes(&self) -> usize {
        self.leaf.len() * std::mem::size_of::<Leaves>()
            + self.node.len() * std::mem::size_of::<Group>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tree_matches_linear_scan() {
        // Sizes around powers of four (a full last group, one leaf over, one short) and a
        // single leaf; times with many ties, and infinite times, on purpose.
        for n in [1usize, 2, 3, 4, 5, 15, 16, 17, 37, 63, 64, 65, 300] {
            let mut tree = Tree::new(n);
            assert_eq!(tree.top(), (0, f64::INFINITY), "n = {n}");
            let mut times = vec![f64::INFINITY; n];
            let mut s = 12345u64 + n as u64;
            for step in 0..20 * n.max(50) {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let i = (s >> 33) as usize % n;
                let t = if step % 7 == 3 {
                    f64::INFINITY
                } else {
                    ((s >> 11) % (3 * n as u64 + 1)) as f64
                };
                times[i] = t;
                tree.update(i, t);
                let (w, tw) = tree.top();
                let (lw, lt) = times
                    .iter()
                    .enumerate()
                    .fold(
                        (0, f64::INFINITY),
                        |acc, (k, &x)| {
                            if x < acc.1 { (k, x) } else { acc }
                        },
                    );
                assert_eq!(tw, lt, "n = {n}");
                assert_eq!(w, lw, "n = {n}: ties must go to the lowest index");
                assert_eq!(tree.get(i), t);
            }
        }
    }
}
