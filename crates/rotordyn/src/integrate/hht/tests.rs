//! Tests of [`super::hht`] on a linear oscillator.
use super::*;

/// m ẍ + k x = 0 with m = 2, k = 8 (ω = 2): x = cos 2t.
struct Osc {
    s: f64,
}
impl SecondOrderSystem for Osc {
    fn dim(&self) -> usize {
        1
    }
    fn acceleration(&mut self, _t: f64, q: &[f64], _v: &[f64], a: &mut [f64]) -> Result<()> {
        a[0] = -4.0 * q[0];
        Ok(())
    }
    fn residual(&mut self, _t: f64, q: &[f64], _v: &[f64], a: &[f64], r: &mut [f64]) -> Result<()> {
        r[0] = 2.0 * a[0] + 8.0 * q[0];
        Ok(())
    }
    fn factor_newton(
        &mut self,
        _: f64,
        _: &[f64],
        _: &[f64],
        _: &[f64],
        ca: f64,
        _cv: f64,
        cq: f64,
    ) -> Result<()> {
        self.s = 2.0 * ca + 8.0 * cq;
        Ok(())
    }
    fn solve_newton(&mut self, b: &mut [f64]) -> Result<()> {
        b[0] /= self.s;
        Ok(())
    }
    fn dof_name(&self, _i: usize) -> String {
        "x".into()
    }
}

#[test]
fn adaptive_run_meets_the_tolerance() {
    let out = OutputSpec::uniform(0.0, 10.0, 200);
    let o = HhtOptions {
        alpha: -0.1,
        step: StepControl {
            rtol: 1e-7,
            atol: 1e-9,
            ..Default::default()
        },
        ..Default::default()
    };
    let r = hht(&mut Osc { s: 0.0 }, 0.0, &[1.0], &[0.0], &out, &o).unwrap();
    let err = r
        .times
        .iter()
        .zip(&r.q)
        .map(|(t, q)| (q - (2.0 * t).cos()).abs())
        .fold(0.0, f64::max);
    // The control bounds the local error per step by ~rtol·|q| = 1e-7; on this
    // non-expansive problem the global error is at most the sum of the local errors.
    let bound = (r.stats.steps as f64) * 1e-7;
    assert!(err < bound, "error {err} vs bound {bound}, {:?}", r.stats);
    // …and not far below it: the control does not waste steps (error within 20× of it).
    assert!(err > bound / 20.0, "error {err} vs bound {bound}");
    // The linear system converges in the first Newton iteration's check (≤ 2 per step).
    assert!(r.stats.newton_iterations <= 3 * (r.stats.steps + r.stats.rejected));
}

#[test]
fn alpha_out_of_range_is_rejected() {
    let out = OutputSpec::uniform(0.0, 1.0, 10);
    let o = HhtOptions {
        alpha: 0.2,
        ..Default::default()
    };
    assert!(hht(&mut Osc { s: 0.0 }, 0.0, &[1.0], &[0.0], &out, &o).is_err());
}

#[test]
fn lagged_forces_need_a_system_that_separates_them() {
    let out = OutputSpec::uniform(0.0, 1.0, 10);
    let o = HhtOptions {
        lagged_force: true,
        ..Default::default()
    };
    let e = hht(&mut Osc { s: 0.0 }, 0.0, &[1.0], &[0.0], &out, &o).unwrap_err();
    assert!(e.to_string().contains("lagged_force"), "{e}");
}
