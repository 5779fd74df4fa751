//! Element matrices: Timoshenko shaft element, rigid disc.
//!
//! Every element works on the node DOF order `[y, z, θy, θz]` (DESIGN.md; seed Eq. 1), with
//! slopes `dy/dx = θz` and `dz/dx = −θy`. The bending matrices are derived once for a plane with
//! DOF `[v_A, φ_A, v_B, φ_B]`, `φ = dv/dx`: the y-plane is `(y, θz)` directly and the z-plane
//! is `(z, −θy)`, i.e. the same matrices transformed by `T = diag(1, −1, 1, −1)`.
//!
//! Gyroscopic terms are written as `Ω G u̇` on the left-hand side, with spin Ω about +x. For a
//! disc of polar inertia `I_p` the rotational equations are
//! `I_d θ̈y + Ω I_p θ̇z = M_y`, `I_d θ̈z − Ω I_p θ̇y = M_z` (rate of change of the spin angular
//! momentum `I_p Ω (1, θz, −θy)`), so `G[θy, θz] = I_p`, `G[θz, θy] = −I_p`; this stiffens
//! forward whirl (y → z). The shaft element's G follows from the same distributed law through its
//! rotation shape functions (Nelson 1980; Friswell et al. 2010, *Dynamics of Rotating Machines*,
//! §5.4–5.5).

/// An 8×8 element matrix in the DOF order `[y_A, z_A, θy_A, θz_A, y_B, z_B, θy_B, θz_B]`.
pub type Mat8 = [[f64; 8]; 8];

/// Cross-section and material of a shaft element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamSection {
    /// Element length (m).
    pub length: f64,
    /// Outer and inner diameter (m).
    pub od: f64,
    pub id: f64,
    /// Young's and shear modulus (Pa), density (kg/m³), Poisson's ratio.
    pub e: f64,
    pub g: f64,
    pub rho: f64,
    pub nu: f64,
    /// Timoshenko shear deformation on/off.
    pub shear: bool,
    /// Rotary inertia on/off.
    pub rotary_inertia: bool,
    /// Gyroscopic coupling on/off.
    pub gyroscopic: bool,
}

impl BeamSection {
    /// Cross-section area (m²).
    pub fn area(&self) -> f64 {
        std::f64::consts::PI / 4.0 * (self.od.powi(2) - self.id.powi(2))
    }
    /// Second moment of area about a diameter (m⁴).
    pub fn inertia(&self) -> f64 {
        std::f64::consts::PI / 64.0 * (self.od.powi(4) - self.id.powi(4))
    }
    /// Shear coefficient of a hollow circular section (Cowper 1966):
    /// `κ = 6(1+ν)(1+m²)² / ((7+6ν)(1+m²)² + (20+12ν)m²)`, `m = id/od`.
    pub fn shear_coefficient(&self) -> f64 {
        let m2 = (self.id / self.od).powi(2);
        let nu = self.nu;
        6.0 * (1.0 + nu) * (1.0 + m2).powi(2)
            / ((7.0 + 6.0 * nu) * (1.0 + m2).powi(2) + (20.0 + 12.0 * nu) * m2)
    }
    /// Shear parameter `Φ = 12 E I / (κ G A L²)` (0 without shear deformation).
    pub fn phi(&self) -> f64 {
        if !self.shear {
            return 0.0;
        }
        12.0 * self.e * self.inertia()
            / (self.shear_coefficient() * self.g * self.area() * self.length.powi(2))
    }
}

/// Plane bending matrices `[v_A, φ_A, v_B, φ_B]` of a Timoshenko element (Friswell et al.
/// 2010, eqs. 5.86–5.90; Przemieniecki 1968).
pub struct PlaneMatrices {
    /// Stiffness.
    pub k: [[f64; 4]; 4],
    /// Translational mass.
    pub mt: [[f64; 4]; 4],
    /// Rotary mass (zero when rotary inertia is off).
    pub mr: [[f64; 4]; 4],
    /// Rotary mass shape integral `∫ρI N_φᵀN_φ dx` (kept even when rotary inertia is off, for
    /// the gyroscopic matrix).
    pub rot_shape: [[f64; 4]; 4],
}

/// The plane matrices of one element.
pub fn plane_matrices(s: &BeamSection) -> PlaneMatrices {
    let l = s.length;
    let p = s.phi();
    let ei = s.e * s.inertia();
    let kf = ei / ((1.0 + p) * l.powi(3));
    let k = [
        [12.0, 6.0 * l, -12.0, 6.0 * l],
        [6.0 * l, (4.0 + p) * l * l, -6.0 * l, (2.0 - p) * l * l],
        [-12.0, -6.0 * l, 12.0, -6.0 * l],
        [6.0 * l, (2.0 - p) * l * l, -6.0 * l, (4.0 + p) * l * l],
    ]
    .map(|r| r.map(|x| kf * x));

    let mtf = s.rho * s.area() * l / (840.0 * (1.0 + p).powi(2));
    let m1 = 312.0 + 588.0 * p + 280.0 * p * p;
    let m2 = (44.0 + 77.0 * p + 35.0 * p * p) * l;
    let m3 = 108.0 + 252.0 * p + 140.0 * p * p;
    let m4 = (26.0 + 63.0 * p + 35.0 * p * p) * l;
    let m5 = (8.0 + 14.0 * p + 7.0 * p * p) * l * l;
    let m6 = (6.0 + 14.0 * p + 7.0 * p * p) * l * l;
    let mt = [
        [m1, m2, m3, -m4],
        [m2, m5, m4, -m6],
        [m3, m4, m1, -m2],
        [-m4, -m6, -m2, m5],
    ]
    .map(|r| r.map(|x| mtf * x));

    let mrf = s.rho * s.inertia() / (30.0 * (1.0 + p).powi(2) * l);
    let m7 = (3.0 - 15.0 * p) * l;
    let m8 = (4.0 + 5.0 * p + 10.0 * p * p) * l * l;
    let m9 = (-1.0 - 5.0 * p + 5.0 * p * p) * l * l;
    let rot_shape = [
        [36.0, m7, -36.0, m7],
        [m7, m8, -m7, m9],
        [-36.0, -m7, 36.0, -m7],
        [m7, m9, -m7, m8],
    ]
    .map(|r| r.map(|x| mrf * x));
    let mr = if s.rotary_inertia {
        rot_shape
    } else {
        [[0.0; 4]; 4]
    };
    PlaneMatrices {
        k,
        mt,
        mr,
        rot_shape,
    }
}

/// Positions of the y-plane `(y, θz)` and z-plane `(z, θy)` DOF in the 8-DOF element vector,
/// and the sign mapping each to the plane's `(v, φ)` (`φ = −θy` in the z-plane).
const Y_PLANE: [usize; 4] = [0, 3, 4, 7];
const Z_PLANE: [usize; 4] = [1, 2, 5, 6];
const Z_SIGN: [f64; 4] = [1.0, -1.0, 1.0, -1.0];

fn embed_both_planes(a: &[[f64; 4]; 4]) -> Mat8 {
    let mut out = [[0.0; 8]; 8];
    for i in 0..4 {
        for j in 0..4 {
            out[Y_PLANE[i]][Y_PLANE[j]] += a[i][j];
            out[Z_PLANE[i]][Z_PLANE[j]] += Z_SIGN[i] * Z_SIGN[j] * a[i][j];
        }
    }
    out
}

/// Element matrices of a shaft element in the global 8-DOF order.
pub struct ShaftElement {
    pub m: Mat8,
    pub k: Mat8,
    /// Gyroscopic matrix per unit spin (multiply by Ω in rad/s).
    pub g: Mat8,
}

/// Assemble one Timoshenko shaft element.
///
/// Gyroscopic matrix: with polar inertia per length `ρJ = 2ρI`, the distributed gyroscopic
/// moments `(ρJΩθ̇z, −ρJΩθ̇y)` on `(θy, θz)` give, through the rotation interpolations
/// `θz = N_φ a` (y-plane) and `θy = −N_φ T b` (z-plane), `G[a, b] = 2 R T` and
/// `G[b, a] = −2 T R` with `R` the rotary-mass shape matrix: skew-symmetric by construction.
pub fn shaft_element(s: &BeamSection) -> ShaftElement {
    let pm = plane_matrices(s);
    let k = embed_both_planes(&pm.k);
    let mut mass4 = pm.mt;
    for i in 0..4 {
        for j in 0..4 {
            mass4[i][j] += pm.mr[i][j];
        }
    }
    let m = embed_both_planes(&mass4);
    let mut g = [[0.0; 8]; 8];
    if s.gyroscopic {
        for i in 0..4 {
            for j in 0..4 {
                let rt = 2.0 * pm.rot_shape[i][j] * Z_SIGN[j];
                g[Y_PLANE[i]][Z_PLANE[j]] += rt;
                g[Z_PLANE[j]][Y_PLANE[i]] -= rt;
            }
        }
    }
    ShaftElement { m, k, g }
}

/// Mass properties of a rigid disc.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiscProps {
    /// kg
    pub mass: f64,
    /// Diametral and polar inertia (kg·m²).
    pub id: f64,
    pub ip: f64,
}

impl DiscProps {
    /// A solid or annular disc of uniform density: `m = ρπ(D²−d²)w/4`,
    /// `I_p = m(D²+d²)/8`, `I_d = I_p/2 + m w²/12`.
    pub fn from_geometry(od: f64, id: f64, width: f64, rho: f64) -> Self {
        let mass = rho * std::f64::consts::PI / 4.0 * (od * od - id * id) * width;
        let ip = mass * (od * od + id * id) / 8.0;
        let idia = ip / 2.0 + mass * width * width / 12.0;
        DiscProps { mass, id: idia, ip }
    }

    /// 4×4 mass and gyroscopic (per unit spin) matrices on `[y, z, θy, θz]`.
    pub fn matrices(&self) -> ([[f64; 4]; 4], [[f64; 4]; 4]) {
        let mut m = [[0.0; 4]; 4];
        m[0][0] = self.mass;
        m[1][1] = self.mass;
        m[2][2] = self.id;
        m[3][3] = self.id;
        let mut g = [[0.0; 4]; 4];
        g[2][3] = self.ip;
        g[3][2] = -self.ip;
        (m, g)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn section(shear: bool) -> BeamSection {
        BeamSection {
            length: 0.05,
            od: 0.02,
            id: 0.005,
            e: 2.07e11,
            g: 2.07e11 / 2.6,
            rho: 7850.0,
            nu: 0.3,
            shear,
            rotary_inertia: true,
            gyroscopic: true,
        }
    }

    #[test]
    fn element_mass_sums_to_beam_mass_per_direction() {
        let s = section(true);
        let el = shaft_element(&s);
        // Rigid translation in y: u = [1,0,0,0,1,0,0,0]; uᵀMu = ρAL.
        let u = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0];
        let mut q = 0.0;
        for i in 0..8 {
            for j in 0..8 {
                q += u[i] * el.m[i][j] * u[j];
            }
        }
        let exact = s.rho * s.area() * s.length;
        assert!((q - exact).abs() < 1e-12 * exact, "{q} vs {exact}");
    }

    #[test]
    fn rigid_body_motions_are_stress_free() {
        let s = section(true);
        let el = shaft_element(&s);
        let l = s.length;
        // Rigid rotation in the y-plane: y = x θ, θz = θ (x from node A).
        let ry = [0.0, 0.0, 0.0, 1.0, l, 0.0, 0.0, 1.0];
        // Rigid rotation in the z-plane: z = −x θy.
        let rz = [0.0, 0.0, 1.0, 0.0, 0.0, -l, 1.0, 0.0];
        for r in [ry, rz] {
            for row in &el.k {
                let f: f64 = row.iter().zip(&r).map(|(a, b)| a * b).sum();
                assert!(f.abs() < 1e-6 * el.k[0][0], "force {f}");
            }
        }
    }

    #[test]
    fn matrices_symmetric_and_gyroscopic_skew() {
        let el = shaft_element(&section(true));
        for i in 0..8 {
            for j in 0..8 {
                assert!((el.m[i][j] - el.m[j][i]).abs() <= 1e-15 * el.m[0][0].abs());
                assert!((el.k[i][j] - el.k[j][i]).abs() <= 1e-12 * el.k[0][0].abs());
                assert!((el.g[i][j] + el.g[j][i]).abs() <= 1e-18);
            }
        }
    }

    #[test]
    fn shaft_gyroscopic_matches_disc_sign() {
        // A rigid tilt of the element about z (θz = 1) against one about y (θy = 1) couples
        // like a disc of the element's polar inertia, with the disc's sign G[θy, θz] = +I_p.
        let s = section(true);
        let el = shaft_element(&s);
        let l = s.length;
        let tilt_z = [0.0, 0.0, 0.0, 1.0, l, 0.0, 0.0, 1.0];
        let tilt_y = [0.0, 0.0, 1.0, 0.0, 0.0, -l, 1.0, 0.0];
        let mut q = 0.0;
        for i in 0..8 {
            for j in 0..8 {
                q += tilt_y[i] * el.g[i][j] * tilt_z[j];
            }
        }
        let ip = 2.0 * s.rho * s.inertia() * s.length;
        assert!((q - ip).abs() < 1e-9 * ip, "{q} vs {ip}");
    }

    #[test]
    fn disc_from_geometry() {
        let d = DiscProps::from_geometry(0.1, 0.0, 0.02, 7850.0);
        let m = 7850.0 * std::f64::consts::PI * 0.0025 * 0.02;
        assert!((d.mass - m).abs() < 1e-12);
        assert!((d.ip - m * 0.01 / 8.0).abs() < 1e-15);
        assert!((d.id - (m * 0.01 / 16.0 + m * 0.0004 / 12.0)).abs() < 1e-15);
    }
}
