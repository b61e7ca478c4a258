//! The linear-element interface: elements defined only here, through `LinearElement`, are
//! assembled by `RotorSystem::assemble_with` with no change to the assembler, and give the
//! same matrices and modes as the same physics entered as model elements.

use std::sync::Arc;

use rotordyn::analysis::modal::{modal, ModalOptions};
use rotordyn::assembly::{Dof, DofMap, LinearElement, Part, RotorSystem, Sink};
use rotordyn::model::{examples, Bearing, Coefficient, PointMass};

/// A lumped mass on a node's x and y (what `PointMass` is), written from scratch.
#[derive(Debug)]
struct LocalMass {
    node: usize,
    mass: f64,
}

impl LinearElement for LocalMass {
    fn add_constant(&self, dofs: &DofMap, out: &mut Sink) {
        for d in [Dof::X, Dof::Y] {
            let i = dofs.get(self.node, d).expect("lateral DOF");
            out(Part::M, i, i, self.mass);
        }
    }
}

/// An isotropic spring to ground whose stiffness rises linearly with speed:
/// k(Ω) = k0 + k1 Ω on x and y.
#[derive(Debug)]
struct SpeedSpring {
    node: usize,
    k0: f64,
    k1: f64,
}

impl LinearElement for SpeedSpring {
    fn add_constant(&self, _: &DofMap, _: &mut Sink) {}

    fn depends_on_speed(&self) -> bool {
        true
    }

    fn add_at_speed(&self, speed: f64, dofs: &DofMap, out: &mut Sink) {
        for d in [Dof::X, Dof::Y] {
            let i = dofs.get(self.node, d).expect("lateral DOF");
            out(Part::K, i, i, self.k0 + self.k1 * speed);
        }
    }
}

/// An axial spring between the z DOFs of two distant nodes (wider than one element).
#[derive(Debug)]
struct AxialTie {
    nodes: [usize; 2],
    k: f64,
}

impl LinearElement for AxialTie {
    fn add_constant(&self, dofs: &DofMap, out: &mut Sink) {
        let [a, b] = self.nodes.map(|n| dofs.get(n, Dof::Z).expect("axial DOF"));
        for (i, j, s) in [(a, a, 1.0), (b, b, 1.0), (a, b, -1.0), (b, a, -1.0)] {
            out(Part::K, i, j, s * self.k);
        }
    }
}

#[test]
fn a_mass_through_the_trait_assembles_like_a_model_point_mass() {
    let base = examples::friswell_5_9_1(6);
    let mut with_pm = base.clone();
    with_pm.point_masses.push(PointMass {
        node: 3,
        mx: 4.5,
        my: 4.5,
        tag: "pm".into(),
    });
    let model_way = RotorSystem::assemble(&with_pm).unwrap();
    let extra: Arc<dyn LinearElement> = Arc::new(LocalMass { node: 3, mass: 4.5 });
    let trait_way = RotorSystem::assemble_with(&base, vec![extra]).unwrap();
    // Both add the same numbers into the same entries in the same order: bit for bit.
    assert_eq!(model_way.m0.band().data, trait_way.m0.band().data);
    assert_eq!(model_way.k0.band().data, trait_way.k0.band().data);
    // And against the bare rotor: exactly 4.5 kg more on node 3's x and y, nothing else
    // (one addition of 4.5 to a value of order 10: rounding of 1e-15 relative at most).
    let bare = RotorSystem::assemble(&base).unwrap();
    let n = bare.n();
    let (ix, iy) = (
        bare.dofs.get(3, Dof::X).unwrap(),
        bare.dofs.get(3, Dof::Y).unwrap(),
    );
    for i in 0..n {
        for j in 0..n {
            let want = if i == j && (i == ix || i == iy) {
                4.5
            } else {
                0.0
            };
            let got = trait_way.m0.at(i, j) - bare.m0.at(i, j);
            assert!((got - want).abs() < 1e-13, "({i}, {j}): {got} vs {want}");
        }
    }
}

#[test]
fn a_speed_dependent_spring_through_the_trait_matches_a_bearing_table() {
    // Bearing 2 of the example as a coefficient table k = 1e6 + 1e3 Ω over 0..1000 rad/s
    // (linear interpolation is exact for a linear law) against the same law as a trait
    // element.
    let mut table = examples::friswell_5_9_1(6);
    let mut b = Bearing::isotropic(6, 1e6, 0.0, "bearing 2");
    b.speeds = vec![0.0, 1000.0];
    for kk in [0, 3] {
        b.k[kk] = Coefficient::Table(vec![1e6, 2e6]);
    }
    table.bearings[1] = b;
    let model_way = RotorSystem::assemble(&table).unwrap();
    let mut base = examples::friswell_5_9_1(6);
    base.bearings.truncate(1);
    let spring: Arc<dyn LinearElement> = Arc::new(SpeedSpring {
        node: 6,
        k0: 1e6,
        k1: 1e3,
    });
    let trait_way = RotorSystem::assemble_with(&base, vec![spring]).unwrap();
    // The interpolation and the direct law may round differently: 1e-9 relative on
    // stiffnesses of 1e6..1e8 N/m.
    for speed in [0.0, 250.0, 733.0] {
        let (a, b) = (model_way.matrices_at(speed), trait_way.matrices_at(speed));
        let scale = a.k.norm_max();
        assert!((&a.k - &b.k).norm_max() < 1e-9 * scale, "K at {speed}");
        assert_eq!(a.m, b.m);
        assert_eq!(a.c, b.c);
        let opts = |s: f64| ModalOptions {
            speed_rad_s: s,
            n_modes: Some(6),
            ..Default::default()
        };
        let ma = modal(&model_way, &opts(speed)).unwrap();
        let mb = modal(&trait_way, &opts(speed)).unwrap();
        for (x, y) in ma.modes.iter().zip(&mb.modes) {
            let (fx, fy) = (x.natural_frequency_rad_s, y.natural_frequency_rad_s);
            assert!((fx - fy).abs() < 1e-8 * fx.max(1.0), "{fx} vs {fy}");
        }
    }
    // The spring really depends on speed: node 6's k_xx grows by k1 Ω = 733e3 N/m from 0 to
    // 733 rad/s (a difference of two sums of order 1e8: 1e-6 relative of the entry).
    let ix = trait_way.dofs.get(6, Dof::X).unwrap();
    let (k0, k1) = (trait_way.matrices_at(0.0).k, trait_way.matrices_at(733.0).k);
    let grow = k1[(ix, ix)] - k0[(ix, ix)];
    assert!((grow - 733e3).abs() < 1e-6 * k1[(ix, ix)], "{grow}");
}

/// A spring to ground stiffened by spin, k = k2 Ω² on x (the form of centrifugal stiffening).
#[derive(Debug)]
struct SpinSpring {
    node: usize,
    k2: f64,
}

impl LinearElement for SpinSpring {
    fn add_constant(&self, dofs: &DofMap, out: &mut Sink) {
        let i = dofs.get(self.node, Dof::X).expect("lateral DOF");
        out(Part::K2, i, i, self.k2);
    }
}

#[test]
fn an_omega_squared_stiffness_through_the_trait_enters_at_speed() {
    let base = examples::friswell_5_9_1(6);
    let plain = RotorSystem::assemble(&base).unwrap();
    assert!(!plain.has_spin_stiffness());
    let spring: Arc<dyn LinearElement> = Arc::new(SpinSpring { node: 3, k2: 2.0 });
    let sys = RotorSystem::assemble_with(&base, vec![spring]).unwrap();
    assert!(sys.has_spin_stiffness());
    // k2 Ω² = 2 · 300² = 1.8e5 N/m more on node 3's x at 300 rad/s than at rest (a
    // difference of two sums of order 1e8: 1e-6 relative of the entry).
    let ix = sys.dofs.get(3, Dof::X).unwrap();
    let (k0, k1) = (sys.matrices_at(0.0).k, sys.matrices_at(300.0).k);
    let grow = k1[(ix, ix)] - k0[(ix, ix)];
    assert!((grow - 1.8e5).abs() < 1e-6 * k1[(ix, ix)], "{grow}");
    let block = sys.block_matrices_at(300.0, &[ix]);
    assert_eq!(block.k[(0, 0)], k1[(ix, ix)]);
}

#[test]
fn an_element_wider_than_the_shaft_band_widens_it() {
    // Nodes 1 and 5 are four nodes apart: wider than any shaft element.
    let base = examples::friswell_5_9_1(6);
    let tie: Arc<dyn LinearElement> = Arc::new(AxialTie {
        nodes: [1, 5],
        k: 3e7,
    });
    let plain = RotorSystem::assemble(&base).unwrap();
    let tied = RotorSystem::assemble_with(&base, vec![tie]).unwrap();
    let [a, b] = [1, 5].map(|n| tied.dofs.get(n, Dof::Z).unwrap());
    assert!(tied.k0.band().ku >= b - a && plain.k0.band().ku < b - a);
    assert_eq!(tied.k0.at(a, b), -3e7);
    assert_eq!(tied.k0.at(b, a), -3e7);
    assert_eq!(plain.k0.at(a, b), 0.0);
}
