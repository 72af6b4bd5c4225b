//! Compensated summation for the energy budget and the virial.

/// Neumaier's compensated sum: the error does not grow with the number of terms.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NeumaierSum {
    sum: f64,
    comp: f64,
}

impl NeumaierSum {
    /// Adds a term.
    #[inline]
    pub fn add(&mut self, x: f64) {
        let t = self.sum + x;
        if self.sum.abs() >= x.abs() {
            self.comp += (self.sum - t) + x;
        } else {
            self.comp += (x - t) + self.sum;
        }
        self.sum = t;
    }
    /// The sum.
    pub fn value(&self) -> f64 {
        self.sum + self.comp
    }
    /// The running sum and its compensation term (for checkpoints).
    pub fn parts(&self) -> (f64, f64) {
        (self.sum, self.comp)
    }
    /// Rebuilds a sum from [`NeumaierSum::parts`].
    pub fn from_parts(sum: f64, comp: f64) -> Self {
        NeumaierSum { sum, comp }
    }
}
