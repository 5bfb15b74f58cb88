//! The Hill pencil on a reduced basis in block form (Krack & Gross ch. 5.2): per harmonic the blocks of
//! the linear part, plus the contact terms of low rank.
//!
//! Hill pencil: `Q(lambda) = lambda^2 Mt + lambda Ct + J` on the harmonic-major coefficients (r per block)
//! with `Mt = blockdiag(M_k)`, `Ct = 2 Nabla (x) M_k + blockdiag(D_k) + W A_v W^T` and J the harmonic
//! balance Jacobian (block k uses `Z_k(w)` and `mass_damping_at(k, w)`). Q(s) = L(s) + W~ G W~^T (L block
//! diagonal per harmonic, the contacts of rank n_e (2H+1)). Elements whose force is constant along the
//! orbit (contacts open over the whole period) contribute nothing to Q and are left out of the contact
//! terms.

use crate::error::HbmError;
use crate::harmonics::Harmonics;
use crate::krylov::{dot, gemm};
use crate::linear::FAER_MIN;
use crate::problem::{ElementAft, HbmProblem};
use crate::stability::sort_as_hill;
use faer::linalg::solvers::Solve;
use faer::Mat;
use num_complex::Complex64 as C64;

/// The linear part projected on the basis per harmonic k = 0..=H (r x r each).
pub(crate) struct HarmonicMatrices {
    /// Z_k(w) as (Re, Im).
    pub(crate) z: Vec<(Mat<f64>, Mat<f64>)>,
    /// M_k of `mass_damping_at(k, w)`.
    pub(crate) m: Vec<Mat<f64>>,
    /// D_k of `mass_damping_at(k, w)`.
    pub(crate) d: Vec<Mat<f64>>,
}

/// The contact terms W~ G W~^T of the elements that take part: their AFT Jacobians along the orbit and
/// their directions on the basis.
pub(crate) struct Contacts {
    afts: Vec<ElementAft>,
    /// the element's law depends on the velocity (dF/dG' enters Ct)
    velocity: Vec<bool>,
    /// T^T W_c of the elements kept, r x n_e
    w_r: Mat<f64>,
}

impl Contacts {
    /// The elements of `problem` along the orbit with unknowns `x` at `omega`, `lambda`; `w_r` are the
    /// directions of all elements on the basis (r x n_elements).
    pub(crate) fn along_orbit(
        problem: &HbmProblem,
        w_r: &Mat<f64>,
        omega: f64,
        x: &[f64],
        lambda: f64,
    ) -> Result<Self, HbmError> {
        let ne = problem.n_coordinates();
        let r = w_r.nrows();
        let coords = problem.element_coordinates(omega, x, lambda)?;
        // An element whose force is constant along the orbit (a contact open over the whole period, as the
        // AFT samples it: dF/dG = 0) adds nothing to Q(lambda); the contact terms and the Woodbury factor
        // run over the other elements only (the benchmark chain: 4 of 12 contacts close).
        // A coordinate coupled to one that takes part (a friction contact's normal coordinate, on which its
        // tangential force depends) takes part too.
        let all = problem.coordinate_afts(&coords, omega, true);
        let varies = |a: &ElementAft| {
            a.jac
                .iter()
                .chain(&a.jac_velocity)
                .chain(a.coupling.iter().flat_map(|(_, b)| b))
                .any(|&g| g != 0.0)
        };
        let mut keep: Vec<bool> = all.iter().map(varies).collect();
        for (e, a) in all.iter().enumerate() {
            if keep[e] {
                for (l, _) in &a.coupling {
                    keep[*l] = true;
                }
            }
        }
        let mut index = vec![usize::MAX; ne];
        let mut afts = Vec::with_capacity(ne);
        let mut velocity = Vec::with_capacity(ne);
        let mut active = Vec::with_capacity(ne);
        for (e, a) in all.into_iter().enumerate() {
            if keep[e] {
                index[e] = active.len();
                velocity.push(!a.jac_velocity.is_empty());
                afts.push(a);
                active.push(e);
            }
        }
        // the coupled coordinates by their index among the kept ones
        for a in &mut afts {
            for (l, _) in &mut a.coupling {
                *l = index[*l];
            }
        }
        let ne = active.len();
        let w_r = Mat::<f64>::from_fn(r, ne, |i, c| w_r[(i, active[c])]);
        Ok(Self {
            afts,
            velocity,
            w_r,
        })
    }
}

/// The Hill pencil Q(lambda) on the basis. Per harmonic k the rows [off_k, off_k + s_k) (s_0 = r,
/// s_k = 2r) hold blocks of Mt, Ct (linear part) and the real form of Z_k; the contact terms are
/// W~ G W~^T with W~ = I (x) W_r, in the contact-index layout (block b, element e) -> b n_e + e.
pub(crate) struct HillPencil {
    omega: f64,
    /// harmonics H
    h: usize,
    /// size of the basis
    r: usize,
    /// reduced M_k, D_k per harmonic (r x r)
    mk: Vec<Mat<f64>>,
    dk: Vec<Mat<f64>>,
    /// s_k x s_k blocks of Mt, Ct (linear part) and J (linear part) per harmonic
    mblk: Vec<Mat<f64>>,
    cblk: Vec<Mat<f64>>,
    zblk: Vec<Mat<f64>>,
    contacts: Contacts,
    /// a constant linear part: the same M_k, D_k in every harmonic
    uniform: bool,
}

impl HillPencil {
    pub(crate) fn new(linear: HarmonicMatrices, contacts: Contacts, omega: f64) -> Self {
        let HarmonicMatrices {
            z: zk,
            m: mk,
            d: dk,
        } = linear;
        let h = zk.len() - 1;
        let r = zk[0].0.nrows();
        let mut mblk = Vec::with_capacity(h + 1);
        let mut cblk = Vec::with_capacity(h + 1);
        let mut zblk = Vec::with_capacity(h + 1);
        for k in 0..=h {
            let (zr, zi) = &zk[k];
            let (m, d) = (&mk[k], &dk[k]);
            let kw = k as f64 * omega;
            let sk = if k == 0 { r } else { 2 * r };
            let mut mb = Mat::<f64>::zeros(sk, sk);
            let mut cb = Mat::<f64>::zeros(sk, sk);
            let mut zb = Mat::<f64>::zeros(sk, sk);
            for blk in 0..sk / r {
                for i in 0..r {
                    for c in 0..r {
                        mb[(blk * r + i, blk * r + c)] = m[(i, c)];
                        cb[(blk * r + i, blk * r + c)] = d[(i, c)];
                        zb[(blk * r + i, blk * r + c)] = zr[(i, c)];
                    }
                }
            }
            if k > 0 {
                for i in 0..r {
                    for c in 0..r {
                        // [Re; -Im] rows of Z (c - i s): [[Zr, Zi], [-Zi, Zr]]
                        zb[(i, r + c)] = zi[(i, c)];
                        zb[(r + i, c)] = -zi[(i, c)];
                        // 2 Nabla M: Nabla (c, s) -> k w (s, -c)
                        cb[(i, r + c)] += 2.0 * kw * m[(i, c)];
                        cb[(r + i, c)] -= 2.0 * kw * m[(i, c)];
                    }
                }
            }
            mblk.push(mb);
            cblk.push(cb);
            zblk.push(zb);
        }
        // A constant linear part has the same M_k, D_k in every harmonic: the products with them then take
        // all harmonic blocks at once (r x r times r x (2H+1)).
        let uniform = (1..=h).all(|k| mk[k] == mk[0] && dk[k] == dk[0]);
        Self {
            omega,
            h,
            r,
            mk,
            dk,
            mblk,
            cblk,
            zblk,
            contacts,
            uniform,
        }
    }

    pub(crate) fn omega(&self) -> f64 {
        self.omega
    }
    pub(crate) fn harmonics(&self) -> usize {
        self.h
    }
    /// Size r of the basis (2r exponents).
    pub(crate) fn basis_size(&self) -> usize {
        self.r
    }
    /// Coefficients 2H+1 per basis vector.
    pub(crate) fn n_coef(&self) -> usize {
        2 * self.h + 1
    }
    /// Length r (2H+1) of the coefficient vectors (half the first-order size).
    pub(crate) fn n_rows(&self) -> usize {
        self.r * self.n_coef()
    }
    /// Elements in the contact terms.
    pub(crate) fn n_contacts(&self) -> usize {
        self.contacts.afts.len()
    }
    /// Length n_e (2H+1) of the contact-index vectors.
    pub(crate) fn n_contact_rows(&self) -> usize {
        self.n_contacts() * self.n_coef()
    }
    /// Index of harmonic k's first block of r coefficients.
    pub(crate) fn block0(k: usize) -> usize {
        if k == 0 {
            0
        } else {
            Harmonics::cos(k)
        }
    }
    /// First row of harmonic k.
    pub(crate) fn offset(&self, k: usize) -> usize {
        Self::block0(k) * self.r
    }
    /// Rows s_k of harmonic k.
    pub(crate) fn size(&self, k: usize) -> usize {
        if k == 0 {
            self.r
        } else {
            2 * self.r
        }
    }
    /// Index of the contact unknown (block b, element e).
    pub(crate) fn ci(&self, b: usize, e: usize) -> usize {
        b * self.n_contacts() + e
    }
    /// Directions W_r of the contact elements on the basis (r x n_e).
    pub(crate) fn w_r(&self) -> &Mat<f64> {
        &self.contacts.w_r
    }

    /// The linear part's block L_k(s) = Z_k + s C_k + s^2 M_k of Q(s) (s_k x s_k).
    pub(crate) fn linear_block(&self, k: usize, s: f64) -> Mat<f64> {
        let sk = self.size(k);
        let (z, c, m) = (&self.zblk[k], &self.cblk[k], &self.mblk[k]);
        Mat::<f64>::from_fn(sk, sk, |a, b| z[(a, b)] + s * c[(a, b)] + s * s * m[(a, b)])
    }

    /// out = W~^T v (contact-index layout).
    pub(crate) fn wt(&self, v: &[f64], out: &mut [f64]) {
        let (r, ne, nco) = (self.r, self.n_contacts(), self.n_coef());
        let w_r = &self.contacts.w_r;
        if r >= FAER_MIN {
            faer::linalg::matmul::matmul(
                faer::MatMut::from_column_major_slice_mut(out, ne, nco),
                faer::Accum::Replace,
                w_r.transpose(),
                faer::MatRef::from_column_major_slice(v, r, nco),
                1.0,
                faer::Par::Seq,
            );
        } else {
            for b in 0..nco {
                for e in 0..ne {
                    out[self.ci(b, e)] = dot(w_r.col_as_slice(e), &v[b * r..(b + 1) * r]);
                }
            }
        }
    }

    /// G(s) = blockdiag_e(dF_e/dG + s dF_e/dG'): one dense (2H+1)^2 block per element (row-major); in the
    /// contact-index layout it couples only (b, e) with (b', e), so products with it cost n_e (2H+1)^2
    /// per vector instead of (n_e (2H+1))^2.
    pub(crate) fn contact_stiffness(&self, s: f64) -> Vec<Vec<f64>> {
        let c = &self.contacts;
        c.afts
            .iter()
            .enumerate()
            .map(|(e, a)| {
                if c.velocity[e] {
                    a.jac
                        .iter()
                        .zip(&a.jac_velocity)
                        .map(|(g, gv)| g + s * gv)
                        .collect()
                } else {
                    a.jac.clone()
                }
            })
            .collect()
    }

    /// The blocks dF_e/dG_l coupling contact e to the contacts l of the same element (l indexes the
    /// contacts that take part); they have no velocity part.
    pub(crate) fn coupling(&self, e: usize) -> &[(usize, Vec<f64>)] {
        &self.contacts.afts[e].coupling
    }

    /// y = G t in the contact-index layout, G from [`Self::contact_stiffness`] and the coupling blocks.
    pub(crate) fn apply_g(&self, g: &[Vec<f64>], t: &[f64], y: &mut [f64]) {
        let nco = self.n_coef();
        let mut te = vec![0.0; nco];
        for (e, ge) in g.iter().enumerate() {
            for (cb, x) in te.iter_mut().enumerate() {
                *x = t[self.ci(cb, e)];
            }
            for (rb, row) in ge.chunks_exact(nco).enumerate() {
                y[self.ci(rb, e)] = dot(row, &te);
            }
        }
        for e in 0..g.len() {
            for (l, block) in self.coupling(e) {
                for (cb, x) in te.iter_mut().enumerate() {
                    *x = t[self.ci(cb, *l)];
                }
                for (rb, row) in block.chunks_exact(nco).enumerate() {
                    y[self.ci(rb, e)] += dot(row, &te);
                }
            }
        }
    }

    /// zs = -Mt v2 - (Ct + s Mt) v1, the right-hand side of the shift-invert step; `a` (length r (2H+1))
    /// and `t` (length n_e (2H+1)) are work vectors.
    pub(crate) fn shift_invert_rhs(
        &self,
        shift: f64,
        v1: &[f64],
        v2: &[f64],
        a: &mut [f64],
        t: &mut [f64],
        zs: &mut [f64],
    ) {
        let (h, r, nco, omega) = (self.h, self.r, self.n_coef(), self.omega);
        // With Ct = blockdiag(D_k) + 2 Nabla (x) M_k: per harmonic -(M_k a + D_k v1) with
        // a = v2 + s v1 + 2 k w (v1_s, -v1_c) in the (cosine, sine) rows
        for ((x, p), q) in a.iter_mut().zip(v2).zip(v1) {
            *x = p + shift * q;
        }
        for k in 1..=h {
            let (o, kw2) = (self.offset(k), 2.0 * k as f64 * omega);
            for i in 0..r {
                a[o + i] += kw2 * v1[o + r + i];
                a[o + r + i] -= kw2 * v1[o + i];
            }
        }
        if self.uniform {
            gemm(zs, false, &self.mk[0], a, nco, -1.0);
            gemm(zs, true, &self.dk[0], v1, nco, -1.0);
        } else {
            for k in 0..=h {
                let (o, sk) = (self.offset(k), self.size(k));
                let nb = sk / r;
                gemm(
                    &mut zs[o..o + sk],
                    false,
                    &self.mk[k],
                    &a[o..o + sk],
                    nb,
                    -1.0,
                );
                gemm(
                    &mut zs[o..o + sk],
                    true,
                    &self.dk[k],
                    &v1[o..o + sk],
                    nb,
                    -1.0,
                );
            }
        }
        // ... and the contact velocity terms of Ct: -W~ A_v W~^T v1
        let c = &self.contacts;
        if c.velocity.iter().any(|&x| x) {
            self.wt(v1, t);
            for (e, a) in c.afts.iter().enumerate() {
                if !c.velocity[e] {
                    continue;
                }
                for rb in 0..nco {
                    let f: f64 = (0..nco)
                        .map(|cb| a.jac_velocity[rb * nco + cb] * t[self.ci(cb, e)])
                        .sum();
                    for i in 0..r {
                        zs[rb * r + i] -= c.w_r[(i, e)] * f;
                    }
                }
            }
        }
    }

    /// All eigenvalues of the pencil lambda^2 Mt + lambda Ct + J (J = blockdiag Z_k + W~ G W~^T, Ct with
    /// the contact velocity terms), linearised as [[0, I], [-Mt^-1 J, -Mt^-1 Ct]], sorted as the dense
    /// method sorts them (smallest |Im| first, then largest Re).
    pub(crate) fn dense_exponents(&self) -> Result<Vec<(f64, f64)>, HbmError> {
        let (h, r) = (self.h, self.r);
        let (mblk, cblk, zblk) = (&self.mblk, &self.cblk, &self.zblk);
        let (afts, velocity, w_r) = (
            &self.contacts.afts,
            &self.contacts.velocity,
            &self.contacts.w_r,
        );
        let nco = Harmonics::new(h).n_coef();
        let nr = r * nco;
        let off = |k: usize| if k == 0 { 0 } else { Harmonics::cos(k) * r };
        let (mut j, mut ct) = (Mat::<f64>::zeros(nr, nr), Mat::<f64>::zeros(nr, nr));
        for k in 0..=h {
            let o = off(k);
            let sk = zblk[k].nrows();
            for a in 0..sk {
                for c in 0..sk {
                    j[(o + a, o + c)] = zblk[k][(a, c)];
                    ct[(o + a, o + c)] = cblk[k][(a, c)];
                }
            }
        }
        // contact terms: rows of harmonic block b are b r .. b r + r; coupling blocks into J only
        for (e, a) in afts.iter().enumerate() {
            for (l, block) in &a.coupling {
                for rb in 0..nco {
                    for cb in 0..nco {
                        let g = block[rb * nco + cb];
                        if g == 0.0 {
                            continue;
                        }
                        for i in 0..r {
                            for i2 in 0..r {
                                j[(rb * r + i, cb * r + i2)] += w_r[(i, e)] * w_r[(i2, *l)] * g;
                            }
                        }
                    }
                }
            }
            for rb in 0..nco {
                for cb in 0..nco {
                    let g = a.jac[rb * nco + cb];
                    let gv = if velocity[e] {
                        a.jac_velocity[rb * nco + cb]
                    } else {
                        0.0
                    };
                    if g == 0.0 && gv == 0.0 {
                        continue;
                    }
                    for i in 0..r {
                        for i2 in 0..r {
                            let w = w_r[(i, e)] * w_r[(i2, e)];
                            j[(rb * r + i, cb * r + i2)] += w * g;
                            ct[(rb * r + i, cb * r + i2)] += w * gv;
                        }
                    }
                }
            }
        }
        let mut a = Mat::<f64>::zeros(2 * nr, 2 * nr);
        for k in 0..=h {
            let (o, sk) = (off(k), mblk[k].nrows());
            let lu = mblk[k].partial_piv_lu();
            let mut rhs_j = j.subrows(o, sk).to_owned();
            let mut rhs_c = ct.subrows(o, sk).to_owned();
            lu.solve_in_place(rhs_j.as_mut());
            lu.solve_in_place(rhs_c.as_mut());
            for x in 0..sk {
                for c in 0..nr {
                    a[(nr + o + x, c)] = -rhs_j[(x, c)];
                    a[(nr + o + x, nr + c)] = -rhs_c[(x, c)];
                }
            }
        }
        for i in 0..nr {
            a[(i, nr + i)] = 1.0;
        }
        let eig: Vec<C64> = a
            .eigenvalues()
            .map_err(|e| HbmError::Linear(format!("reduced Hill eigenvalues: {e:?}")))?;
        let mut sel: Vec<(f64, f64)> = eig
            .iter()
            .filter(|z| z.re.is_finite() && z.im.is_finite())
            .map(|z| (z.re, z.im))
            .collect();
        sort_as_hill(&mut sel);
        Ok(sel)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::band::tests::lcg;
    use crate::hill::ShiftInvert;

    /// A pencil with random blocks (M_k near the identity) and `velocity.len()` random contact elements,
    /// the `velocity` ones with a velocity part; `coupled`: contact 1 also depends on contact 0 (as a
    /// friction contact's tangential force on its normal coordinate).
    fn random_pencil(
        r: usize,
        h: usize,
        velocity: &[bool],
        uniform: bool,
        coupled: bool,
    ) -> HillPencil {
        let mut seed = 11u64;
        let nco = Harmonics::new(h).n_coef();
        let mut rnd = |n: usize, m: usize, diag: f64| {
            Mat::<f64>::from_fn(n, m, |i, j| {
                0.3 * lcg(&mut seed) + if i == j { diag } else { 0.0 }
            })
        };
        let m0 = rnd(r, r, 1.0);
        let d0 = rnd(r, r, 0.2);
        let mut linear = HarmonicMatrices {
            z: Vec::new(),
            m: Vec::new(),
            d: Vec::new(),
        };
        for _ in 0..=h {
            linear.z.push((rnd(r, r, 2.0), rnd(r, r, 0.0)));
            if uniform {
                linear.m.push(m0.clone());
                linear.d.push(d0.clone());
            } else {
                linear.m.push(rnd(r, r, 1.0));
                linear.d.push(rnd(r, r, 0.2));
            }
        }
        let ne = velocity.len();
        let w_r = rnd(r, ne, 0.0);
        let mut afts: Vec<ElementAft> = velocity
            .iter()
            .map(|&v| ElementAft {
                force: Vec::new(),
                jac: rnd(nco * nco, 1, 0.0).col_as_slice(0).to_vec(),
                coupling: Vec::new(),
                jac_velocity: if v {
                    rnd(nco * nco, 1, 0.0).col_as_slice(0).to_vec()
                } else {
                    Vec::new()
                },
                domega: Vec::new(),
            })
            .collect();
        if coupled {
            afts[1].coupling = vec![(0, rnd(nco * nco, 1, 0.0).col_as_slice(0).to_vec())];
        }
        let contacts = Contacts {
            afts,
            velocity: velocity.to_vec(),
            w_r,
        };
        HillPencil::new(linear, contacts, 0.9)
    }

    /// Dense Mt, Ct and J of the pencil, assembled entry by entry from its blocks and contact terms.
    fn dense(p: &HillPencil) -> (Mat<f64>, Mat<f64>, Mat<f64>) {
        let (r, nco, nr) = (p.r, p.n_coef(), p.n_rows());
        let (mut mt, mut ct, mut j) = (
            Mat::<f64>::zeros(nr, nr),
            Mat::<f64>::zeros(nr, nr),
            Mat::<f64>::zeros(nr, nr),
        );
        for k in 0..=p.h {
            let (o, sk) = (p.offset(k), p.size(k));
            for a in 0..sk {
                for b in 0..sk {
                    mt[(o + a, o + b)] = p.mblk[k][(a, b)];
                    ct[(o + a, o + b)] = p.cblk[k][(a, b)];
                    j[(o + a, o + b)] = p.zblk[k][(a, b)];
                }
            }
        }
        let c = &p.contacts;
        for (e, a) in c.afts.iter().enumerate() {
            for (l, block) in &a.coupling {
                for rb in 0..nco {
                    for cb in 0..nco {
                        for i in 0..r {
                            for i2 in 0..r {
                                j[(rb * r + i, cb * r + i2)] +=
                                    c.w_r[(i, e)] * c.w_r[(i2, *l)] * block[rb * nco + cb];
                            }
                        }
                    }
                }
            }
            for rb in 0..nco {
                for cb in 0..nco {
                    for i in 0..r {
                        for i2 in 0..r {
                            let w = c.w_r[(i, e)] * c.w_r[(i2, e)];
                            j[(rb * r + i, cb * r + i2)] += w * a.jac[rb * nco + cb];
                            if c.velocity[e] {
                                ct[(rb * r + i, cb * r + i2)] += w * a.jac_velocity[rb * nco + cb];
                            }
                        }
                    }
                }
            }
        }
        (mt, ct, j)
    }

    /// The shift-invert operator on the Woodbury factor is the first half of (H - s)^-1 for the
    /// first-order form H of the pencil: Q(s) x1 = -Mt v2 - (Ct + s Mt) v1 with the dense
    /// Q(s) = J + s Ct + s^2 Mt, for constant and harmonic-dependent M_k, D_k and contacts with and
    /// without a velocity part.
    #[test]
    fn shift_invert_inverts_the_dense_pencil() {
        for (r, h, velocity, uniform, coupled) in [
            (3, 2, vec![true, false], true, false),
            (4, 3, vec![false, true, true], false, false),
            (2, 1, vec![], false, false),
            // blocked LUs and faer products from order FAER_MIN on
            (70, 1, vec![true, false, true], false, false),
            (70, 1, vec![false], true, false),
            (8, 1, vec![true; 22], true, false),
            // a coupled pair (friction contact: normal, tangential with a velocity part)
            (4, 2, vec![false, true, false], false, true),
            (70, 1, vec![false, true], true, true),
        ] {
            let p = random_pencil(r, h, &velocity, uniform, coupled);
            let (mt, ct, j) = dense(&p);
            let nr = p.n_rows();
            let op = ShiftInvert::new(&p, true).expect("regular at the shift");
            let s = op.shift();
            assert!((s - 0.4 * 0.9).abs() < 1e-15, "shift {s}");
            let mut seed = 5u64;
            let v1 = Mat::<f64>::from_fn(nr, 1, |_, _| lcg(&mut seed));
            let v2 = Mat::<f64>::from_fn(nr, 1, |_, _| lcg(&mut seed));
            let mut x1 = vec![0.0; nr];
            op.apply(v1.col_as_slice(0), v2.col_as_slice(0), &mut x1);
            let x1 = Mat::<f64>::from_fn(nr, 1, |i, _| x1[i]);
            let q = Mat::<f64>::from_fn(nr, nr, |a, b| {
                j[(a, b)] + s * ct[(a, b)] + s * s * mt[(a, b)]
            });
            let lhs = &q * &x1;
            let (mv2, cv1, mv1) = (&mt * &v2, &ct * &v1, &mt * &v1);
            let rhs =
                Mat::<f64>::from_fn(nr, 1, |i, _| -mv2[(i, 0)] - (cv1[(i, 0)] + s * mv1[(i, 0)]));
            let err = (0..nr)
                .map(|i| (lhs[(i, 0)] - rhs[(i, 0)]).abs())
                .fold(0.0, f64::max);
            // backward error: a residual of round-off size against |Q| |x1| + |rhs|
            let inf = |a: &Mat<f64>| {
                (0..a.nrows())
                    .map(|i| (0..a.ncols()).map(|c| a[(i, c)].abs()).sum::<f64>())
                    .fold(0.0, f64::max)
            };
            let scale = inf(&q) * inf(&x1) + inf(&rhs);
            assert!(err < 1e-12 * scale, "r {r} h {h}: {err:e} of {scale:e}");
        }
    }
}
