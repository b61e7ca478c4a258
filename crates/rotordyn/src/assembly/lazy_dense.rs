//! A banded matrix whose dense copy is built only when some analysis asks for it.

use std::ops::Deref;
use std::sync::OnceLock;

use faer::Mat;

use crate::linalg::band::BandMatrix;

/// Banded storage with a lazily built dense view: `&*a` (or any `Mat` method, index or
/// coercion to `&Mat<f64>`) builds the n×n copy once; [`LazyDense::band`] never does.
///
/// Analyses that work on the band (modal, Campbell) thus keep memory linear in the DOF
/// count; the others still see the dense matrix they were written for.
pub struct LazyDense {
    band: BandMatrix<f64>,
    dense: OnceLock<Mat<f64>>,
}

impl LazyDense {
    /// Wraps a band matrix.
    pub fn new(band: BandMatrix<f64>) -> LazyDense {
        LazyDense {
            band,
            dense: OnceLock::new(),
        }
    }

    /// The banded storage.
    pub fn band(&self) -> &BandMatrix<f64> {
        &self.band
    }

    /// Entry (i, j) from the band (zero outside it), without building the dense copy.
    pub fn at(&self, i: usize, j: usize) -> f64 {
        self.band.get(i, j)
    }

    /// The same matrix as a new `LazyDense` (the dense copy is carried over if built).
    pub fn duplicate(&self) -> LazyDense {
        let dense = OnceLock::new();
        if let Some(d) = self.dense.get() {
            let _ = dense.set(d.clone());
        }
        LazyDense {
            band: self.band.clone(),
            dense,
        }
    }
}

impl Deref for LazyDense {
    type Target = Mat<f64>;
    fn deref(&self) -> &Mat<f64> {
        self.dense.get_or_init(|| self.band.to_dense())
    }
}

impl std::fmt::Debug for LazyDense {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LazyDense")
            .field("n", &self.band.n)
            .field("kl", &self.band.kl)
            .field("ku", &self.band.ku)
            .field("dense_built", &self.dense.get().is_some())
            .finish()
    }
}
