//! Flexible (shell) disk: axisymmetric annular Mindlin plate ring elements with one
//! circumferential Fourier harmonic n (nodal diameters) per analysis block.
//!
//! Each ring element has three nodes (quadratic shape functions in r) and the fields
//! `[W, R, T]` (out-of-plane deflection w and fibre rotations ψ_r, ψ_θ, with the in-plane
//! displacement through the thickness ζψ), plus `[U, V]` (membrane u_r, u_θ) when the
//! in-plane motion is kept (n = 0 and 1). The thickness varies linearly in each element.
//! Matrices are for one harmonic block (w = W cos nθ, ψ_r = R cos nθ, ψ_θ = T sin nθ,
//! u_r = U cos nθ, u_θ = V sin nθ), integrated over θ; the rotating-frame terms (centrifugal
//! prestress as geometric stiffness, spin softening, Coriolis) are per Ω². Theory:
//! `docs/theory/flexible-disk.md`. [`FlexibleDisk`] is the element's data: the disk on its
//! shaft node with the harmonics kept (read and checked in `model::flexible_disk`).

pub mod frames;
pub mod prestress;
mod ring;

use faer::Mat;

pub use frames::{fixed_frame, rigid_field, rotating_frame, FrameMatrices};
pub use prestress::Prestress;

/// A flexible disk clamped at its bore to a shaft node, kept in the harmonics `nodal_diameters`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FlexibleDisk {
    /// Shaft node the bore is clamped to.
    pub node: usize,
    /// Profile, material and mesh.
    pub geometry: DiskGeometry,
    /// Circumferential harmonics kept (sorted, distinct).
    pub nodal_diameters: Vec<usize>,
    /// Label shown in messages.
    pub tag: String,
}

impl FlexibleDisk {
    /// Field layout of harmonic `n` (membrane fields for n = 0 and 1).
    pub fn fields(n: usize) -> Fields {
        Fields { n, inplane: n <= 1 }
    }

    /// DOFs the disk adds for harmonic `n` (every radial node but the bore, both blocks of a
    /// pair for n ≥ 1).
    pub fn harmonic_dofs(&self, n: usize) -> usize {
        let nodes = 2 * self.geometry.mesh().r.len() - 2;
        let blocks = if n == 0 { 1 } else { 2 };
        blocks * nodes * Self::fields(n).per_node()
    }

    /// DOFs the disk adds in all.
    pub fn extra_dofs(&self) -> usize {
        self.nodal_diameters
            .iter()
            .map(|&n| self.harmonic_dofs(n))
            .sum()
    }
}

/// Geometry, material and mesh of one annular disk.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DiskGeometry {
    /// Thickness profile `(r, h)`, m, from the bore (first point) to the rim (last), radii
    /// strictly increasing; the thickness is linear between points.
    pub profile: Vec<(f64, f64)>,
    /// Young's modulus, Pa.
    pub e: f64,
    /// Poisson's ratio.
    pub nu: f64,
    /// Density, kg/m³.
    pub rho: f64,
    /// Mindlin shear correction factor (5/6 by default).
    pub shear_coefficient: f64,
    /// Number of radial ring elements (at least one per profile segment).
    pub elements: usize,
    /// Radial pull of the blades at the rim per Ω²: Σ m_blade r_cg, kg·m.
    pub rim_pull: f64,
}

/// The radial mesh: element end radii and thicknesses.
#[derive(Debug, Clone)]
pub struct Mesh {
    /// Element boundary radii (elements + 1), m.
    pub r: Vec<f64>,
    /// Thickness at the boundaries, m.
    pub h: Vec<f64>,
}

impl Mesh {
    /// Radii of the ring elements' nodes (boundaries and midpoints: 2 × elements + 1), m.
    pub fn nodes(&self) -> Vec<f64> {
        let mut nodes: Vec<f64> = self
            .r
            .windows(2)
            .flat_map(|w| [w[0], 0.5 * (w[0] + w[1])])
            .collect();
        nodes.extend(self.r.last());
        nodes
    }
}

impl DiskGeometry {
    /// Bore radius, m.
    pub fn bore(&self) -> f64 {
        self.profile[0].0
    }

    /// Rim radius, m.
    pub fn rim(&self) -> f64 {
        self.profile[self.profile.len() - 1].0
    }

    /// Thickness at radius `r` (linear between profile points).
    pub fn thickness(&self, r: f64) -> f64 {
        let p = &self.profile;
        let i = p
            .windows(2)
            .position(|w| r <= w[1].0)
            .unwrap_or(p.len() - 2);
        let (a, b) = (p[i], p[i + 1]);
        a.1 + (b.1 - a.1) * (r - a.0) / (b.0 - a.0)
    }

    /// The radial mesh: `elements` spread over the profile segments in proportion to their
    /// length, at least one per segment, uniform within a segment.
    pub fn mesh(&self) -> Mesh {
        let p = &self.profile;
        let nseg = p.len() - 1;
        let span = self.rim() - self.bore();
        let total = self.elements.max(nseg);
        let mut counts: Vec<usize> = p
            .windows(2)
            .map(|w| (((w[1].0 - w[0].0) / span) * total as f64).round().max(1.0) as usize)
            .collect();
        // Adjust the longest segment so that the counts add up to the total.
        while counts.iter().sum::<usize>() != total {
            let longest = (0..nseg)
                .max_by(|&a, &b| (p[a + 1].0 - p[a].0).total_cmp(&(p[b + 1].0 - p[b].0)))
                .unwrap_or(0);
            if counts.iter().sum::<usize>() > total && counts[longest] > 1 {
                counts[longest] -= 1;
            } else if counts.iter().sum::<usize>() < total {
                counts[longest] += 1;
            } else {
                break;
            }
        }
        let mut r = vec![p[0].0];
        let mut h = vec![p[0].1];
        for (s, &c) in counts.iter().enumerate() {
            for k in 1..=c {
                let t = k as f64 / c as f64;
                r.push(p[s].0 + t * (p[s + 1].0 - p[s].0));
                h.push(p[s].1 + t * (p[s + 1].1 - p[s].1));
            }
        }
        Mesh { r, h }
    }

    /// Mass of the disk, kg.
    pub fn mass(&self) -> f64 {
        self.integrate(|r, h| self.rho * h * 2.0 * std::f64::consts::PI * r)
    }

    /// Polar moment of inertia ∫ρ r² dV, kg·m².
    pub fn polar_inertia(&self) -> f64 {
        self.integrate(|r, h| self.rho * h * 2.0 * std::f64::consts::PI * r.powi(3))
    }

    /// Diametral moment of inertia ∫ρ (y² + ζ²) dV, kg·m².
    pub fn diametral_inertia(&self) -> f64 {
        self.integrate(|r, h| self.rho * std::f64::consts::PI * r * (h * r * r + h.powi(3) / 6.0))
    }

    /// ∫ f(r, h(r)) dr over the disk, exact for polynomials of degree ≤ 11 per segment.
    fn integrate(&self, f: impl Fn(f64, f64) -> f64) -> f64 {
        let g = crate::elements::quadrature::gauss6();
        self.profile
            .windows(2)
            .map(|w| {
                let l = w[1].0 - w[0].0;
                g.iter()
                    .map(|&(x, wt)| {
                        let r = w[0].0 + x * l;
                        wt * l * f(r, w[0].1 + x * (w[1].1 - w[0].1))
                    })
                    .sum::<f64>()
            })
            .sum()
    }
}

/// Field layout of a harmonic block.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Fields {
    /// Circumferential harmonic (number of nodal diameters).
    pub n: usize,
    /// Keep the membrane fields U, V.
    pub inplane: bool,
}

impl Fields {
    /// Fields per radial node (3 bending, +2 membrane).
    pub fn per_node(&self) -> usize {
        if self.inplane {
            5
        } else {
            3
        }
    }

    /// θ-integral of cos² nθ (= of sin² nθ): π for n ≥ 1, 2π for n = 0 (where the sine-type
    /// fields T, V stand for the n = 0 twist and torsion).
    pub fn weight(&self) -> f64 {
        if self.n == 0 {
            2.0 * std::f64::consts::PI
        } else {
            std::f64::consts::PI
        }
    }
}

/// Field index within a node: deflection W.
pub const W: usize = 0;
/// Field index: radial fibre rotation ψ_r.
pub const R: usize = 1;
/// Field index: tangential fibre rotation ψ_θ.
pub const T: usize = 2;
/// Field index: radial membrane displacement u_r.
pub const U: usize = 3;
/// Field index: tangential membrane displacement u_θ.
pub const V: usize = 4;

/// Matrices of one harmonic block in the rotating frame, all `nodes × per_node` square,
/// DOF `node * per_node + field`, integrated over θ.
#[derive(Debug, Clone)]
pub struct BlockMatrices {
    /// Layout.
    pub fields: Fields,
    /// Radial node positions (2 × elements + 1), m.
    pub nodes: Vec<f64>,
    /// Mass.
    pub m: Mat<f64>,
    /// Elastic stiffness (bending, transverse shear, membrane).
    pub ke: Mat<f64>,
    /// Geometric stiffness of the centrifugal prestress, per Ω².
    pub ksigma: Mat<f64>,
    /// Spin softening (−in-plane mass), per Ω².
    pub ksoft: Mat<f64>,
    /// Coriolis bilinear form B (B[V,U] = ∫ρh N N, B[T,R] = ∫ρh³/12 N N), per Ω, times the
    /// θ weight; the gyroscopic matrices follow from it in [`frames`].
    pub b: Mat<f64>,
}

impl BlockMatrices {
    /// Number of DOFs.
    pub fn len(&self) -> usize {
        self.m.nrows()
    }

    /// True when empty (never for a valid disk).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Assembles the block for harmonic `fields.n` with the prestress `pre` (per Ω²).
pub fn block_matrices(geo: &DiskGeometry, fields: Fields, pre: &Prestress) -> BlockMatrices {
    ring::assemble(geo, fields, pre)
}
