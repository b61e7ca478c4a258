//! Rigid disk and point-mass elements.

use serde::Serialize;

/// A 6×6 single-node matrix in local ordering `[x, y, z, rx, ry, rz]`.
pub type Mat6 = [[f64; 6]; 6];

/// Mass and gyroscopic matrices of a rigid disk.
///
/// The gyroscopic couple on the bending rotations is `Ip Ω (ṙy, −ṙx)` in the rx and ry
/// equations, so G(rx, ry) = Ip and G(ry, rx) = −Ip.
pub fn disk_matrices(d: &Disk) -> (Mat6, Mat6) {
    let mut m = [[0.0; 6]; 6];
    let mut g = [[0.0; 6]; 6];
    m[0][0] = d.mass;
    m[1][1] = d.mass;
    m[2][2] = d.mass;
    m[3][3] = d.id;
    m[4][4] = d.id;
    m[5][5] = d.ip;
    g[3][4] = d.ip;
    g[4][3] = -d.ip;
    (m, g)
}

/// Mass matrix of a point mass (x and y only).
pub fn point_mass_matrix(p: &PointMass) -> Mat6 {
    let mut m = [[0.0; 6]; 6];
    m[0][0] = p.mx;
    m[1][1] = p.my;
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn disk_from_geometry_matches_friswell() {
        // REFERENCES §2: OD 280 mm, bore 50 mm, width 70 mm, ρ = 7810.
        let d = Disk::from_geometry(0, 0.07, 0.28, 0.05, 7810.0, "d");
        assert!((d.mass - 32.590).abs() < 5e-4, "{}", d.mass);
        assert!((d.id - 0.17809).abs() < 5e-6, "{}", d.id);
        assert!((d.ip - 0.32956).abs() < 5e-6, "{}", d.ip);
        let d = Disk::from_geometry(0, 0.07, 0.35, 0.05, 7810.0, "d");
        assert!((d.mass - 51.525).abs() < 5e-4);
        assert!((d.id - 0.42358).abs() < 5e-6);
        assert!((d.ip - 0.80508).abs() < 5e-6);
    }

    #[test]
    fn gyroscopic_is_skew() {
        let d = Disk::from_geometry(0, 0.07, 0.35, 0.05, 7810.0, "d");
        let (_, g) = disk_matrices(&d);
        for i in 0..6 {
            for j in 0..6 {
                assert_eq!(g[i][j], -g[j][i]);
            }
        }
    }
}

/// A rigid disk at a node.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Disk {
    /// Node index.
    pub node: usize,
    /// Mass, kg.
    pub mass: f64,
    /// Diametral (transverse) moment of inertia, kg·m².
    pub id: f64,
    /// Polar moment of inertia, kg·m².
    pub ip: f64,
    /// Label shown in messages.
    pub tag: String,
}

impl Disk {
    /// A solid-of-revolution disk from width, outer and bore diameters and density.
    pub fn from_geometry(node: usize, width: f64, od: f64, bore: f64, rho: f64, tag: &str) -> Disk {
        let mass = rho * std::f64::consts::PI / 4.0 * (od * od - bore * bore) * width;
        let ip = mass / 8.0 * (od * od + bore * bore);
        let id = ip / 2.0 + mass * width * width / 12.0;
        Disk {
            node,
            mass,
            id,
            ip,
            tag: tag.to_string(),
        }
    }
}

/// A point mass at a node (shaft node or support node).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointMass {
    /// Node index.
    pub node: usize,
    /// Mass acting in x, kg.
    pub mx: f64,
    /// Mass acting in y, kg.
    pub my: f64,
    /// Label shown in messages.
    pub tag: String,
}
