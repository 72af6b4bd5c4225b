//! Event queue: a complete binary tournament tree over particles (Marín, Risso &
//! Cordero 1993). Each particle owns one leaf holding its earliest event time; every
//! inner node holds the winner (earliest time, lower index on ties) of its subtree.
//! Update and pop are `O(log N)`, with no allocation after construction.

/// Tournament tree over `n` leaves.
#[derive(Clone, Debug)]
pub struct Tree {
    size: usize,
    /// Node times; leaves at `size..2·size`.
    time: Vec<f64>,
    /// Node winners (leaf indices).
    who: Vec<u32>,
}

impl Tree {
    /// A tree with `n` leaves, all at infinite time.
    pub fn new(n: usize) -> Self {
        let size = n.max(1).next_power_of_two();
        let mut who = vec![0u32; 2 * size];
        for (k, w) in who.iter_mut().enumerate().skip(size) {
            *w = (k - size) as u32;
        }
        for k in (1..size).rev() {
            who[k] = who[2 * k];
        }
        Tree {
            size,
            time: vec![f64::INFINITY; 2 * size],
            who,
        }
    }

    /// Sets the time of leaf `i` and updates its path to the root.
    #[inline]
    pub fn update(&mut self, i: usize, t: f64) {
        let mut k = self.size + i;
        self.time[k] = t;
        while k > 1 {
            let parent = k >> 1;
            let l = parent << 1;
            let r = l | 1;
            // Lower index wins ties: the left subtree holds lower indices.
            let w = if self.time[r] < self.time[l] { r } else { l };
            self.time[parent] = self.time[w];
            self.who[parent] = self.who[w];
            k = parent;
        }
    }

    /// The leaf with the earliest time (lowest index on ties) and its time.
    #[inline]
    pub fn top(&self) -> (usize, f64) {
        if self.size == 1 {
            return (0, self.time[1]);
        }
        (self.who[1] as usize, self.time[1])
    }

    /// Time of leaf `i`.
    pub fn get(&self, i: usize) -> f64 {
        self.time[self.size + i]
    }

    /// Bytes used.
    pub fn bytes(&self) -> usize {
        self.time.len() * 8 + self.who.len() * 4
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
