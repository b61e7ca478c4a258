//! What the harmonic balance needs to know about a system ([`HbSystem`]), and a plain dense
//! implementation for test problems ([`DenseSystem`]).

use faer::{c64, Mat};

use crate::elements::nonlinear::NonlinearElement;
use crate::error::{Error, Result};
use crate::linalg::band::BandMatrix;

/// The linear part M q̈ + D q̇ + K q at one speed, the three matrices in one band layout
/// (equal `n`, `kl`, `ku`; a dense system uses the full band).
#[derive(Debug, Clone)]
pub struct LinearMatrices {
    /// Mass M(Ω).
    pub m: BandMatrix<f64>,
    /// Damping D(Ω) = C(Ω) + Ω G.
    pub d: BandMatrix<f64>,
    /// Stiffness K(Ω).
    pub k: BandMatrix<f64>,
}

/// An external force at one order r of the speed: f(t) = Re(F e^{i r Ω t}) on the listed
/// coordinates (r = 0: a constant force Re F, e.g. gravity).
#[derive(Debug, Clone, PartialEq)]
pub struct Excitation {
    /// Order r of the forcing frequency over the speed (0, 1 for unbalance, any r ≥ 0 with
    /// r·ν a whole number ≤ H).
    pub order: f64,
    /// (coordinate, complex amplitude F), N or N·m.
    pub values: Vec<(usize, c64)>,
    /// What it is, for messages (e.g. `unbalance at node 3`).
    pub label: String,
}

/// A point whose lateral orbit is reported (two coordinates of the system).
#[derive(Debug, Clone, PartialEq)]
pub struct OrbitPoint {
    /// Node number (model numbering).
    pub node: usize,
    /// Name in output, e.g. `SFD 1 (node 3)` or `node 3`.
    pub label: String,
    /// Coordinate of the x displacement.
    pub x: usize,
    /// Coordinate of the y displacement.
    pub y: usize,
}

/// A second-order system M q̈ + D(Ω) q̇ + K(Ω) q = f_ext(t) + Σ f_nl(q, q̇) whose periodic
/// responses the harmonic balance computes.
///
/// Its coordinates are numbered 0..[`HbSystem::dim`]; the nonlinear elements name their DOFs
/// in the numbering of the model they were built on, which [`HbSystem::coordinate`] maps to
/// these coordinates (identity by default).
pub trait HbSystem {
    /// Number of coordinates.
    fn dim(&self) -> usize;
    /// M, D = C + Ω G and K at rotor speed `speed` (bearings evaluated at that speed).
    fn linear(&self, speed: f64) -> Result<LinearMatrices>;
    /// The nonlinear elements.
    fn nonlinear(&self) -> &[Box<dyn NonlinearElement>];
    /// The coordinate of an element DOF, `None` when the system does not hold it.
    fn coordinate(&self, dof: usize) -> Option<usize> {
        (dof < self.dim()).then_some(dof)
    }
    /// External forces at rotor speed `speed` (unbalance ∝ Ω², gravity, harmonic forces).
    fn excitations(&self, speed: f64) -> Result<Vec<Excitation>>;
    /// The points whose orbits are reported.
    fn orbit_points(&self) -> Vec<OrbitPoint> {
        Vec::new()
    }
}

/// A force of a [`DenseSystem`]: F Ω^p at order r, f(t) = Re(F Ω^p e^{i r Ω t}).
#[derive(Debug, Clone)]
pub struct DenseForce {
    /// Order r over the speed.
    pub order: f64,
    /// Complex amplitude per coordinate (length = dimension).
    pub amplitude: Vec<c64>,
    /// Power p of the speed the amplitude scales with (0: constant, 2: unbalance-like).
    pub speed_power: i32,
}

/// A small dense system M q̈ + (C + Ω G) q̇ + K q = Σ forces + Σ f_nl for test problems
/// (Duffing oscillators, chains of masses).
#[derive(Debug)]
pub struct DenseSystem {
    /// Mass matrix.
    pub m: Mat<f64>,
    /// Damping matrix.
    pub c: Mat<f64>,
    /// Gyroscopic matrix (multiplied by the speed).
    pub g: Mat<f64>,
    /// Stiffness matrix.
    pub k: Mat<f64>,
    /// Nonlinear elements on the coordinates 0..n.
    pub nonlinear: Vec<Box<dyn NonlinearElement>>,
    /// External forces.
    pub forces: Vec<DenseForce>,
    /// Orbits to report.
    pub orbits: Vec<OrbitPoint>,
}

impl DenseSystem {
    /// The system with M, C, K (no gyroscopic matrix, elements or forces yet).
    pub fn new(m: Mat<f64>, c: Mat<f64>, k: Mat<f64>) -> Result<DenseSystem> {
        let n = m.nrows();
        for (name, a) in [("M", &m), ("C", &c), ("K", &k)] {
            if a.nrows() != n || a.ncols() != n {
                return Err(Error::Argument(format!(
                    "dense system: {name} is {}×{}, expected {n}×{n}",
                    a.nrows(),
                    a.ncols()
                )));
            }
        }
        if n == 0 {
            return Err(Error::Argument("dense system: no coordinates".into()));
        }
        Ok(DenseSystem {
            g: Mat::zeros(n, n),
            m,
            c,
            k,
            nonlinear: Vec::new(),
            forces: Vec::new(),
            orbits: Vec::new(),
        })
    }

    /// A single-DOF oscillator μ q̈ + c q̇ + κ q = … .
    pub fn oscillator(mass: f64, damping: f64, stiffness: f64) -> DenseSystem {
        DenseSystem::new(
            Mat::from_fn(1, 1, |_, _| mass),
            Mat::from_fn(1, 1, |_, _| damping),
            Mat::from_fn(1, 1, |_, _| stiffness),
        )
        .expect("1×1 matrices")
    }

    /// Adds a nonlinear element.
    pub fn with_element(mut self, e: Box<dyn NonlinearElement>) -> DenseSystem {
        self.nonlinear.push(e);
        self
    }

    /// Adds a real force A cos(r Ω t + φ) (φ in radians) on coordinate `dof`, scaled by Ω^p.
    pub fn with_force(
        mut self,
        dof: usize,
        amplitude: f64,
        order: f64,
        phase: f64,
        speed_power: i32,
    ) -> DenseSystem {
        let mut a = vec![c64::new(0.0, 0.0); self.m.nrows()];
        a[dof] = c64::from_polar(amplitude, phase);
        self.forces.push(DenseForce {
            order,
            amplitude: a,
            speed_power,
        });
        self
    }
}

impl HbSystem for DenseSystem {
    fn dim(&self) -> usize {
        self.m.nrows()
    }

    fn linear(&self, speed: f64) -> Result<LinearMatrices> {
        let n = self.dim();
        let d = Mat::from_fn(n, n, |i, j| self.c[(i, j)] + speed * self.g[(i, j)]);
        let b = |a: &Mat<f64>| BandMatrix::from_dense_with(a, n - 1, n - 1);
        Ok(LinearMatrices {
            m: b(&self.m)?,
            d: b(&d)?,
            k: b(&self.k)?,
        })
    }

    fn nonlinear(&self) -> &[Box<dyn NonlinearElement>] {
        &self.nonlinear
    }

    fn excitations(&self, speed: f64) -> Result<Vec<Excitation>> {
        let n = self.dim();
        self.forces
            .iter()
            .enumerate()
            .map(|(i, f)| {
                if f.amplitude.len() != n {
                    return Err(Error::Argument(format!(
                        "dense system: force {i} has {} entries for {n} coordinates",
                        f.amplitude.len()
                    )));
                }
                let s = speed.powi(f.speed_power);
                Ok(Excitation {
                    order: f.order,
                    values: f
                        .amplitude
                        .iter()
                        .enumerate()
                        .filter(|(_, a)| a.norm() != 0.0)
                        .map(|(j, &a)| (j, a * s))
                        .collect(),
                    label: format!("force {i}"),
                })
            })
            .collect()
    }

    fn orbit_points(&self) -> Vec<OrbitPoint> {
        self.orbits.clone()
    }
}
