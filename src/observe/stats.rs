//! Small statistics helpers: compensated sums and block averaging
//! (Flyvbjerg & Petersen, J. Chem. Phys. 91, 461 (1989); PHYSICS.md §5.2).

use serde::Serialize;

pub use crate::core::sum::NeumaierSum;

/// Mean and standard error of a series of equally weighted block values.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, serde::Deserialize)]
pub struct MeanSe {
    /// Mean.
    pub mean: f64,
    /// Standard error of the mean, `sd/√n_b` (NaN with fewer than 2 blocks).
    pub se: f64,
}

/// Mean and standard error of block values (assumed independent).
pub fn mean_se(x: &[f64]) -> MeanSe {
    let n = x.len() as f64;
    if x.is_empty() {
        return MeanSe {
            mean: f64::NAN,
            se: f64::NAN,
        };
    }
    let mean = x.iter().sum::<f64>() / n;
    if x.len() < 2 {
        return MeanSe { mean, se: f64::NAN };
    }
    let var = x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1.0);
    MeanSe {
        mean,
        se: (var / n).sqrt(),
    }
}

/// One level of a blocking analysis.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct BlockLevel {
    /// Block size in samples.
    pub block_size: usize,
    /// Number of blocks.
    pub blocks: usize,
    /// Standard error estimated at this block size.
    pub se: f64,
}

/// Flyvbjerg–Petersen blocking of a time series: SE at block sizes 1, 2, 4, … while at
/// least `min_blocks` blocks remain.
pub fn blocking(series: &[f64], min_blocks: usize) -> Vec<BlockLevel> {
    let mut x: Vec<f64> = series.to_vec();
    let mut size = 1;
    let mut out = Vec::new();
    while x.len() >= min_blocks.max(2) {
        out.push(BlockLevel {
            block_size: size,
            blocks: x.len(),
            se: mean_se(&x).se,
        });
        x = x.chunks_exact(2).map(|c| 0.5 * (c[0] + c[1])).collect();
        size *= 2;
    }
    out
}

/// The plateau standard error of a blocking analysis: the largest SE among the levels
/// with at least `min_blocks` blocks (a conservative reading of the plateau).
pub fn blocked_se(series: &[f64], min_blocks: usize) -> f64 {
    blocking(series, min_blocks)
        .iter()
        .map(|l| l.se)
        .fold(f64::NAN, f64::max)
}

/// Accumulates vector-valued samples into a bounded number of equal blocks: when the
/// block count reaches `2·target`, neighbouring blocks are merged and the block size
/// doubles. At the end there are between `target` and `2·target` complete blocks.
#[derive(Clone, Debug)]
pub struct BlockAccumulator {
    dim: usize,
    target: usize,
    block_size: usize,
    /// Complete blocks, each the sum of `block_size` samples.
    blocks: Vec<Vec<f64>>,
    current: Vec<f64>,
    in_current: usize,
}

impl BlockAccumulator {
    /// An accumulator of `dim`-vectors aiming at `target` blocks.
    pub fn new(dim: usize, target: usize) -> Self {
        BlockAccumulator {
            dim,
            target: target.max(2),
            block_size: 1,
            blocks: Vec::new(),
            current: vec![0.0; dim],
            in_current: 0,
        }
    }
    /// Adds one sample.
    pub fn push(&mut self, sample: &[f64]) {
        for (c, s) in self.current.iter_mut().zip(sample) {
            *c += s;
        }
        self.in_current += 1;
        if self.in_current == self.block_size {
            let full = std::mem::replace(&mut self.current, vec![0.0; self.dim]);
            self.blocks.push(full);
            self.in_current = 0;
            if self.blocks.len() == 2 * self.target {
                let merged: Vec<Vec<f64>> = self
                    .blocks
                    .chunks_exact(2)
                    .map(|p| p[0].iter().zip(&p[1]).map(|(a, b)| a + b).collect())
                    .collect();
                self.blocks = merged;
                self.block_size *= 2;
            }
        }
    }
    /// The complete blocks (sums over `block_size()` samples each).
    pub fn blocks(&self) -> &[Vec<f64>] {
        &self.blocks
    }
    /// Samples per block.
    pub fn block_size(&self) -> usize {
        self.block_size
    }
    /// Length of the sample vectors.
    pub fn dim(&self) -> usize {
        self.dim
    }
    /// Samples in complete blocks.
    pub fn samples(&self) -> usize {
        self.blocks.len() * self.block_size
    }
}

impl crate::core::persist::Persist for BlockAccumulator {
    fn save(&self, w: &mut crate::core::persist::Writer) {
        w.tag(b"BLCK");
        w.u64(self.dim as u64);
        w.u64(self.target as u64);
        w.u64(self.block_size as u64);
        w.u64(self.in_current as u64);
        w.f64s(&self.current);
        w.u64(self.blocks.len() as u64);
        for b in &self.blocks {
            w.f64s(b);
        }
    }
    fn load(
        &mut self,
        r: &mut crate::core::persist::Reader,
    ) -> Result<(), crate::core::persist::CheckpointError> {
        r.tag(b"BLCK")?;
        let dim = r.u64()? as usize;
        let target = r.u64()? as usize;
        if dim != self.dim || target != self.target {
            return Err(crate::core::persist::CheckpointError::Mismatch(format!(
                "block accumulator of {dim} values and {target} blocks, the scene needs {} and {}",
                self.dim, self.target
            )));
        }
        self.block_size = r.u64()? as usize;
        self.in_current = r.u64()? as usize;
        self.current = r.f64s("block sums", Some(dim))?;
        let nb = r.u64()? as usize;
        if nb > 2 * target {
            return Err(crate::core::persist::CheckpointError::Mismatch(format!(
                "{nb} blocks, at most {} expected",
                2 * target
            )));
        }
        self.blocks = (0..nb)
            .map(|_| r.f64s("block sums", Some(dim)))
            .collect::<Result<_, _>>()?;
        Ok(())
    }
}

/// Least-squares polynomial of degree `deg` through `(x, y)` evaluated at `x0`, as the
/// weights `c` with value `Σ c_k y_k` (so its SE follows from the points' SEs).
pub fn extrapolation_weights(x: &[f64], x0: f64, deg: usize) -> Vec<f64> {
    // Normal equations in the shifted variable u = x − x0: the value at x0 is the
    // constant coefficient, row 0 of (AᵀA)⁻¹Aᵀ.
    let k = deg + 1;
    let a: Vec<Vec<f64>> = x
        .iter()
        .map(|&xi| (0..k).map(|p| (xi - x0).powi(p as i32)).collect())
        .collect();
    let mut m = vec![vec![0.0; 2 * k]; k];
    for r in 0..k {
        for c in 0..k {
            m[r][c] = a.iter().map(|row| row[r] * row[c]).sum();
        }
        m[r][k + r] = 1.0;
    }
    // Gauss–Jordan with partial pivoting (k ≤ 4).
    for col in 0..k {
        let piv = (col..k)
            .max_by(|&i, &j| m[i][col].abs().total_cmp(&m[j][col].abs()))
            .expect("rows");
        m.swap(col, piv);
        let d = m[col][col];
        for v in m[col].iter_mut() {
            *v /= d;
        }
        for r in 0..k {
            if r != col {
                let f = m[r][col];
                let pivot_row = m[col].clone();
                for (v, pv) in m[r].iter_mut().zip(pivot_row) {
                    *v -= f * pv;
                }
            }
        }
    }
    let inv0: Vec<f64> = m[0][k..].to_vec();
    a.iter()
        .map(|row| (0..k).map(|c| inv0[c] * row[c]).sum())
        .collect()
}
