//! The interface every nonlinear element shares: force and analytic Jacobians on named DOFs.
//!
//! A nonlinear element acts on a few global degrees of freedom (its [`NonlinearElement::dofs`],
//! indices into the state vector of whatever system it is attached to: the finite-element
//! rotor's [`crate::assembly::DofMap`] or the lumped/bladed system's coordinates). It returns
//! the generalised force it applies (a right-hand-side term: M q̈ + … = f_nl) and its
//! Jacobians ∂f/∂q and ∂f/∂q̇, all in its own local DOF order. Time integration, harmonic
//! balance and shooting all use this one interface.

/// The kinematic state handed to an element, gathered on its own DOFs.
#[derive(Debug, Clone, Copy)]
pub struct NlInput<'a> {
    /// Time, s.
    pub t: f64,
    /// Rotor angle η(t) (integral of the imposed speed), rad.
    pub angle: f64,
    /// Imposed rotor speed Ω(t), rad/s.
    pub speed: f64,
    /// Displacements on the element's DOFs, in [`NonlinearElement::dofs`] order.
    pub q: &'a [f64],
    /// Velocities on the element's DOFs.
    pub v: &'a [f64],
}

/// Where an element writes its force and Jacobians (n = number of its DOFs).
#[derive(Debug)]
pub struct NlOutput<'a> {
    /// Generalised force on each DOF (n), N or N·m.
    pub f: &'a mut [f64],
    /// ∂f_i/∂q_j, row-major n×n.
    pub dfdq: &'a mut [f64],
    /// ∂f_i/∂q̇_j, row-major n×n.
    pub dfdv: &'a mut [f64],
}

/// A force element that is nonlinear in the displacements and velocities of a few DOFs.
pub trait NonlinearElement: Send + Sync + std::fmt::Debug {
    /// Name for messages and output, e.g. `sfd 1 (node 3)`.
    fn label(&self) -> &str;
    /// Global indices of the DOFs the element acts on, in its local order.
    fn dofs(&self) -> &[usize];
    /// Writes force and Jacobians at `input`; every output entry is overwritten.
    fn evaluate(&self, input: &NlInput, out: &mut NlOutput);
    /// Energy stored in the element (conservative part, e.g. penalty contact), J.
    fn potential(&self, _input: &NlInput) -> f64 {
        0.0
    }
    /// Length over which the element's force law changes (a clearance), m; `None` if it has
    /// none. Scales the static Newton's step limit and convergence test.
    fn length_scale(&self) -> Option<f64> {
        None
    }
    /// Named force channels at `input` for transient output: (name, unit, value). The
    /// default is the generalised force on each DOF (`f0`, `f1`, …).
    fn force_channels(&self, input: &NlInput) -> Vec<(String, &'static str, f64)> {
        evaluate_owned_dyn(self, input)
            .into_iter()
            .enumerate()
            .map(|(k, v)| (format!("f{k}"), "N", v))
            .collect()
    }
}

/// The force of `el` at `input` (no Jacobians kept).
fn evaluate_owned_dyn<E: NonlinearElement + ?Sized>(el: &E, input: &NlInput) -> Vec<f64> {
    let n = el.dofs().len();
    let (mut f, mut dq, mut dv) = (vec![0.0; n], vec![0.0; n * n], vec![0.0; n * n]);
    el.evaluate(
        input,
        &mut NlOutput {
            f: &mut f,
            dfdq: &mut dq,
            dfdv: &mut dv,
        },
    );
    f
}

/// Evaluates an element into owned buffers: (force, ∂f/∂q, ∂f/∂q̇).
pub fn evaluate_owned(
    el: &dyn NonlinearElement,
    input: &NlInput,
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = el.dofs().len();
    let (mut f, mut dq, mut dv) = (vec![0.0; n], vec![0.0; n * n], vec![0.0; n * n]);
    el.evaluate(
        input,
        &mut NlOutput {
            f: &mut f,
            dfdq: &mut dq,
            dfdv: &mut dv,
        },
    );
    (f, dq, dv)
}

/// Largest difference between the analytic Jacobians and central finite differences with
/// steps `hq` (displacement) and `hv` (velocity), relative to `scale` + the largest entry.
///
/// Returns (error in ∂f/∂q, error in ∂f/∂q̇). Used by the elements' tests.
pub fn jacobian_error(
    el: &dyn NonlinearElement,
    input: &NlInput,
    hq: f64,
    hv: f64,
    scale: f64,
) -> (f64, f64) {
    let n = el.dofs().len();
    let (_, dq, dv) = evaluate_owned(el, input);
    let mut err = [0.0f64; 2];
    for (which, (h, an)) in [(hq, &dq), (hv, &dv)].into_iter().enumerate() {
        let big = an.iter().fold(0.0f64, |m, v| m.max(v.abs())) + scale;
        for j in 0..n {
            let mut qp = input.q.to_vec();
            let mut vp = input.v.to_vec();
            let mut qm = qp.clone();
            let mut vm = vp.clone();
            if which == 0 {
                qp[j] += h;
                qm[j] -= h;
            } else {
                vp[j] += h;
                vm[j] -= h;
            }
            let fp = evaluate_owned(
                el,
                &NlInput {
                    q: &qp,
                    v: &vp,
                    ..*input
                },
            )
            .0;
            let fm = evaluate_owned(
                el,
                &NlInput {
                    q: &qm,
                    v: &vm,
                    ..*input
                },
            )
            .0;
            for i in 0..n {
                let fd = (fp[i] - fm[i]) / (2.0 * h);
                err[which] = err[which].max((fd - an[i * n + j]).abs() / big);
            }
        }
    }
    (err[0], err[1])
}
