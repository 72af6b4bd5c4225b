//! Event queue: a complete binary tournament tree over particles (Marín, Risso &
//! Cordero 1993). Each particle owns one leaf holding its earliest event time; every
//! inner node holds the winner (earliest time, lower index on ties) of its subtree.
//! Update and pop are `O(log N)`, with no allocation after construction. A leaf is its
//! time alone (8 bytes); an inner node keeps its time and winner side by side (16 bytes),
//! so a sibling pair shares one cache line.

#[derive(Clone, Copy, Debug)]
struct Node {
    t: f64,
    who: u32,
}

/// Tournament tree over `n` leaves.
#[derive(Clone, Debug)]
pub struct Tree {
    size: usize,
    /// Leaf times (the leaf's index is its particle: no winner to store).
    leaf: Vec<f64>,
    /// Inner nodes, the root at 1; node `k ≥ size/2` is the winner of leaves
    /// `2k − size` and `2k − size + 1`.
    node: Vec<Node>,
}

impl Tree {
    /// A tree with `n` leaves, all at infinite time.
    pub fn new(n: usize) -> Self {
        let size = n.max(2).next_power_of_two();
        let leaf = crate::core::mem::filled(size, f64::INFINITY);
        let mut node = crate::core::mem::filled(
            size,
            Node {
                t: f64::INFINITY,
                who: 0,
            },
        );
        for k in (size / 2..size).rev() {
            node[k].who = (2 * k - size) as u32;
        }
        for k in (1..size / 2).rev() {
            node[k] = node[2 * k];
        }
        Tree { size, leaf, node }
    }

    /// Sets the time of leaf `i` and updates its path to the root. The walk stops at the
    /// first node whose winner and time do not change: its ancestors depend on it only.
    /// Leaves hold only their times (8 bytes; a pair shares a cache line), which halves
    /// the largest level of the tree.
    #[inline]
    pub fn update(&mut self, i: usize, t: f64) {
        self.leaf[i] = t;
        let a = i & !1;
        let (ta, tb) = (self.leaf[a], self.leaf[a + 1]);
        // Lower index wins ties.
        let w = if tb < ta {
            Node {
                t: tb,
                who: (a + 1) as u32,
            }
        } else {
            Node {
                t: ta,
                who: a as u32,
            }
        };
        let mut k = (self.size + i) >> 1;
        let p = &mut self.node[k];
        if p.who == w.who && p.t.to_bits() == w.t.to_bits() {
            return;
        }
        *p = w;
        while k > 1 {
            let parent = k >> 1;
            let (l, r) = (self.node[parent << 1], self.node[(parent << 1) | 1]);
            // Lower index wins ties: the left subtree holds lower indices.
            let w = if r.t < l.t { r } else { l };
            let p = &mut self.node[parent];
            if p.who == w.who && p.t.to_bits() == w.t.to_bits() {
                return;
            }
            *p = w;
            k = parent;
        }
    }

    /// The leaf with the earliest time (lowest index on ties) and its time.
    #[inline]
    pub fn top(&self) -> (usize, f64) {
        let root = self.node[1];
        (root.who as usize, root.t)
    }

    /// Time of leaf `i`.
    pub fn get(&self, i: usize) -> f64 {
        self.leaf[i]
    }

    /// Bytes used.
    pub fn bytes(&self) -> usize {
        self.leaf.len() * std::mem::size_of::<f64>() + self.node.len() * std::mem::size_of::<Node>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tree_matches_linear_scan() {
        let mut tree = Tree::new(37);
        let mut times = vec![f64::INFINITY; 37];
        let mut s = 12345u64;
        for _ in 0..10_000 {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let i = (s >> 33) as usize % 37;
            let t = ((s >> 11) % 1000) as f64; // many ties on purpose
            times[i] = t;
            tree.update(i, t);
            let (w, tw) = tree.top();
            let (lw, lt) = times
                .iter()
                .enumerate()
                .fold(
                    (0, f64::INFINITY),
                    |acc, (k, &x)| if x < acc.1 { (k, x) } else { acc },
                );
            assert_eq!(tw, lt);
            assert_eq!(w, lw, "ties must go to the lowest index");
        }
    }
}
