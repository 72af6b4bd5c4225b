//! Event queue: a complete binary tournament tree over particles (Marín, Risso &
//! Cordero 1993). Each particle owns one leaf holding its earliest event time; every
//! inner node holds the winner (earliest time, lower index on ties) of its subtree.
//! Update and pop are `O(log N)`, with no allocation after construction. Each node keeps
//! its time and winner side by side (16 bytes), so a level costs one cache line.

#[derive(Clone, Copy, Debug)]
struct Node {
    t: f64,
    who: u32,
}

/// Tournament tree over `n` leaves.
#[derive(Clone, Debug)]
pub struct Tree {
    size: usize,
    /// Nodes; leaves at `size..2·size`, the root at 1.
    node: Vec<Node>,
}

impl Tree {
    /// A tree with `n` leaves, all at infinite time.
    pub fn new(n: usize) -> Self {
        let size = n.max(1).next_power_of_two();
        let mut node = crate::mem::filled(
            2 * size,
            Node {
                t: f64::INFINITY,
                who: 0,
            },
        );
        for (k, nd) in node.iter_mut().enumerate().skip(size) {
            nd.who = (k - size) as u32;
        }
        for k in (1..size).rev() {
            node[k] = node[2 * k];
        }
        Tree { size, node }
    }

    /// Sets the time of leaf `i` and updates its path to the root. The walk stops at the
    /// first node whose winner and time do not change: its ancestors depend on it only.
    #[inline]
    pub fn update(&mut self, i: usize, t: f64) {
        let mut k = self.size + i;
        self.node[k].t = t;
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
        self.node[self.size + i].t
    }

    /// Bytes used.
    pub fn bytes(&self) -> usize {
        self.node.len() * std::mem::size_of::<Node>()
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
