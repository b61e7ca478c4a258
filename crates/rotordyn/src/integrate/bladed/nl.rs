//! Evaluation of the nonlinear elements of a bladed transient through gather/scatter
//! buffers sized once for the largest element.

use crate::elements::nonlinear::{NlInput, NlOutput, NonlinearElement};

/// Gather/scatter buffers of the nonlinear elements (largest element size).
#[derive(Debug, Clone)]
pub(super) struct NlBufs {
    q: Vec<f64>,
    v: Vec<f64>,
    /// Force of the last element evaluated.
    pub f: Vec<f64>,
    /// ∂f/∂q of the last element, row-major.
    pub dq: Vec<f64>,
    /// ∂f/∂v of the last element, row-major.
    pub dv: Vec<f64>,
}

impl NlBufs {
    /// Buffers for elements of at most `big` DOFs.
    pub fn new(big: usize) -> NlBufs {
        NlBufs {
            q: vec![0.0; big],
            v: vec![0.0; big],
            f: vec![0.0; big],
            dq: vec![0.0; big * big],
            dv: vec![0.0; big * big],
        }
    }
}

/// Evaluates each element of `els` at (t, rotor angle `eta`, speed `w`, q, v) and hands its
/// DOFs and outputs (in `b`) to `each`.
pub(super) fn each_element(
    els: &[Box<dyn NonlinearElement>],
    b: &mut NlBufs,
    (t, eta, w): (f64, f64, f64),
    q: &[f64],
    v: &[f64],
    mut each: impl FnMut(&[usize], &NlBufs),
) {
    for el in els {
        let d = el.dofs();
        let m = d.len();
        for (a, &g) in d.iter().enumerate() {
            b.q[a] = q[g];
            b.v[a] = v[g];
        }
        el.evaluate(
            &NlInput {
                t,
                angle: eta,
                speed: w,
                q: &b.q[..m],
                v: &b.v[..m],
            },
            &mut NlOutput {
                f: &mut b.f[..m],
                dfdq: &mut b.dq[..m * m],
                dfdv: &mut b.dv[..m * m],
            },
        );
        each(d, b);
    }
}
