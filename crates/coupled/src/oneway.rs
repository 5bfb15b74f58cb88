//! One-way mode (thesis eq. 5.4/5.7): the hull's motion, computed without the cargo's stiffness, is imposed
//! at the saddle and lashing bases of a cargo model. The cargo model is the cargo beams plus one deck DOF per
//! base (w, and theta where a saddle has k_theta), whose motion is imposed per harmonic; the contacts are the
//! same closed springs with nonlinear corrections as in the two-way model (model.rs), now between a cargo
//! node and a deck DOF.
//!
//! Deck motion: with a `[vessel]`, the hull alone carries the cargo's weight as point masses at the saddle
//! deck points (each saddle the share of the cargo mass that its static reaction on a rigid deck carries);
//! harmonic 0 is its still-water deflection, harmonic 1 its response to the wave per metre of amplitude.
//! Without a vessel, `[[deck_motion]]` gives the motion of each base.

use crate::assembly::{Contact, Term};
use crate::scenario::{DeckDof, DeckMotionFile, ScenarioTables};
use faer::sparse::SparseColMat;
use num_complex::Complex64 as C64;
use shipcargo_beam::{Assembly, At, Dof, Model};
use shipcargo_hbm::linear::sparse_from_triplets;
use shipcargo_hbm::ConstantMdk;
use shipcargo_vessel::{Vessel, VesselError};

/// A base (deck point) of the one-way cargo model.
#[derive(Debug, Clone, PartialEq)]
pub struct Base {
    /// Saddle or lashing name.
    pub name: String,
    /// Position on the hull beam, m (with a vessel).
    pub hull_x: f64,
    /// Deck DOFs in the one-way system: w, and theta when a rotational spring is attached.
    pub w: usize,
    pub theta: Option<usize>,
}

/// A stopper's base in the one-way cargo model: the axial motion of its deck contact point.
#[derive(Debug, Clone, PartialEq)]
pub struct StopperBase {
    pub name: String,
    /// Position on the hull beam, m, and height of the contact above its axis, m.
    pub hull_x: f64,
    pub hull_z: f64,
    /// The imposed DOF.
    pub u: usize,
}

/// The cargo model of one-way mode.
pub struct OneWaySystem {
    pub linear: ConstantMdk,
    /// The cargo beams alone (for bending results), DOFs 0..n_cargo of the system.
    pub cargo_assembly: Assembly,
    pub bases: Vec<Base>,
    pub stopper_bases: Vec<StopperBase>,
    /// Imposed DOFs (deck DOFs and the cargo's fixed DOFs), sorted.
    pub imposed: Vec<usize>,
    /// The hull that moves the bases (None: `[[deck_motion]]`).
    pub vessel: Option<Vessel>,
    pub deck_motion: Vec<DeckMotionFile>,
    /// The hull's still-water displacement (computed once: it does not depend on the sea state).
    still_water: std::sync::OnceLock<Vec<f64>>,
    /// Triplets of the stiffness, mass and damping the linear part was assembled from.
    triplets: [Vec<(usize, usize, f64)>; 3],
}

/// The stiffness entries k c c^T of a spring whose elongation is sum c_i q_i.
pub(crate) fn link_entries(
    terms: &[(usize, f64)],
    k: f64,
) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
    terms
        .iter()
        .flat_map(move |&(i, ci)| terms.iter().map(move |&(j, cj)| (i, j, k * ci * cj)))
}

/// The linear part of triplets [stiffness, mass, damping] over `n` DOFs.
fn linear_part(n: usize, t: &[Vec<(usize, usize, f64)>; 3]) -> Result<ConstantMdk, VesselError> {
    let sp = |t: &[(usize, usize, f64)]| {
        sparse_from_triplets(n, t).map_err(|e| VesselError::solve("one-way cargo model", e))
    };
    ConstantMdk::from_sparse(&sp(&t[1])?, &sp(&t[2])?, &sp(&t[0])?)
        .map_err(|e| VesselError::solve("one-way cargo model", e))
}

pub(crate) fn matrix_triplets(a: &SparseColMat<usize, f64>, out: &mut Vec<(usize, usize, f64)>) {
    shipcargo_beam::assembly::for_each_entry(a, |i, j, v| out.push((i, j, v)));
}

impl OneWaySystem {
    /// Number of DOFs of the system.
    pub fn n(&self) -> usize {
        shipcargo_hbm::LinearPart::n_dof(&self.linear)
    }

    /// Builds the cargo system from the cargo-only beam model (already scaled by `count`, with mesh points),
    /// the contacts' springs and the bases. `springs`: (cargo DOF, base DOF, stiffness, damping);
    /// `stiffness`: further entries (row, col, value), the stoppers' links and the reaction tilt.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new(
        cargo_assembly: Assembly,
        bases: Vec<Base>,
        stopper_bases: Vec<StopperBase>,
        springs: &[(usize, usize, f64, f64)],
        stiffness: &[(usize, usize, f64)],
        vessel: Option<Vessel>,
        deck_motion: Vec<DeckMotionFile>,
    ) -> Result<Self, VesselError> {
        let nc = cargo_assembly.dofs.len();
        let n = nc
            + bases
                .iter()
                .map(|b| 1 + b.theta.is_some() as usize)
                .sum::<usize>()
            + stopper_bases.len();
        let (mut k, mut m, mut d) = (Vec::new(), Vec::new(), Vec::new());
        matrix_triplets(&cargo_assembly.stiffness, &mut k);
        k.extend_from_slice(stiffness);
        matrix_triplets(&cargo_assembly.mass, &mut m);
        matrix_triplets(&cargo_assembly.damping, &mut d);
        for &(a, b, ks, ds) in springs {
            for (t, v) in [(&mut k, ks), (&mut d, ds)] {
                if v != 0.0 {
                    t.extend([(a, a, v), (b, b, v), (a, b, -v), (b, a, -v)]);
                }
            }
        }
        let triplets = [k, m, d];
        let linear = linear_part(n, &triplets)?;
        let mut imposed: Vec<usize> = cargo_assembly.constraints.iter().map(|c| c.0).collect();
        for b in &bases {
            imposed.push(b.w);
            imposed.extend(b.theta);
        }
        imposed.extend(stopper_bases.iter().map(|b| b.u));
        imposed.sort_unstable();
        Ok(OneWaySystem {
            linear,
            cargo_assembly,
            bases,
            stopper_bases,
            imposed,
            vessel,
            deck_motion,
            still_water: std::sync::OnceLock::new(),
            triplets,
        })
    }

    /// The same system with further stiffness entries (row, col, value) in its linear part (the tilt of the
    /// static reactions): the cargo assembly, the bases and the vessel are kept.
    pub(crate) fn with_stiffness(
        mut self,
        extra: &[(usize, usize, f64)],
    ) -> Result<Self, VesselError> {
        self.triplets[0].extend_from_slice(extra);
        self.linear = linear_part(self.n(), &self.triplets)?;
        Ok(self)
    }

    /// Imposed displacement harmonics over `imposed` per harmonic k = 0..=H (k >= 1 per metre of wave
    /// amplitude) at `omega`, and the vessel's own coefficients (still water, unit-wave response) when there
    /// is a vessel. The hull is linear, so with a vessel only k = 0 and k = 1 are non-zero.
    #[allow(clippy::type_complexity)]
    pub fn base_motion(
        &self,
        omega: f64,
        harmonics: usize,
    ) -> Result<(Vec<Vec<C64>>, Option<(Vec<f64>, Vec<C64>)>), VesselError> {
        let pos = |dof: usize| {
            self.imposed
                .iter()
                .position(|&i| i == dof)
                .expect("imposed")
        };
        let mut q = vec![vec![C64::new(0.0, 0.0); self.imposed.len()]; harmonics + 1];
        match &self.vessel {
            Some(v) => {
                let sw = match self.still_water.get() {
                    Some(sw) => sw.clone(),
                    None => {
                        let sw = v
                            .assembly
                            .solve_static()
                            .map_err(|e| VesselError::solve("one-way: hull still water", e))?
                            .displacement;
                        self.still_water.get_or_init(|| sw).clone()
                    }
                };
                let (q1, _) = v.response(omega)?;
                for b in &self.bases {
                    let dw = v
                        .assembly
                        .dofs
                        .dof_at(&v.hull_name, b.hull_x, Dof::W)
                        .expect("deck node");
                    let dt = v
                        .assembly
                        .dofs
                        .dof_at(&v.hull_name, b.hull_x, Dof::Theta)
                        .expect("deck node");
                    q[0][pos(b.w)] = C64::new(sw[dw], 0.0);
                    q[1][pos(b.w)] = q1[dw];
                    if let Some(t) = b.theta {
                        q[0][pos(t)] = C64::new(sw[dt], 0.0);
                        q[1][pos(t)] = q1[dt];
                    }
                }
                for b in &self.stopper_bases {
                    let at = |d: Dof| {
                        v.assembly
                            .dofs
                            .dof_at(&v.hull_name, b.hull_x, d)
                            .expect("deck node")
                    };
                    // the deck contact point at height z above the hull's axis moves by u - z theta
                    let (du, dt) = (at(Dof::U), at(Dof::Theta));
                    q[0][pos(b.u)] = C64::new(sw[du] - b.hull_z * sw[dt], 0.0);
                    q[1][pos(b.u)] = q1[du] - b.hull_z * q1[dt];
                }
                Ok((q, Some((sw, q1))))
            }
            None => {
                for dm in &self.deck_motion {
                    let dof = self.deck_motion_dof(dm);
                    // Q_k = Qc_k - i Qs_k; the static part has no sine
                    q[dm.harmonic][pos(dof)] += if dm.harmonic == 0 {
                        C64::new(dm.cos, 0.0)
                    } else {
                        C64::new(dm.cos, -dm.sin)
                    };
                }
                Ok((q, None))
            }
        }
    }
}

impl OneWaySystem {
    /// The imposed DOF that a `[[deck_motion]]` entry moves (entries are checked by
    /// [`crate::scenario::Scenario::validate`]).
    fn deck_motion_dof(&self, dm: &DeckMotionFile) -> usize {
        match (&dm.saddle, &dm.stopper) {
            (Some(name), _) => {
                let b = (self.bases.iter().find(|b| &b.name == name)).expect("validated");
                match dm.dof.unwrap_or_default() {
                    DeckDof::W => b.w,
                    DeckDof::Theta => b.theta.expect("validated"),
                }
            }
            (None, name) => {
                let name = name.as_ref().expect("validated");
                (self.stopper_bases.iter().find(|b| &b.name == name))
                    .expect("validated")
                    .u
            }
        }
    }
}

/// The cargo-only beam model: the file's beams without the hull, with mesh points at the saddle, lashing
/// and stopper points and the surge holds of the sea-fastening `terms` (a cargo without stoppers held at its
/// first saddle).
pub(crate) fn cargo_model(
    model: &Model,
    tables: &ScenarioTables,
    hull: Option<&str>,
    terms: &[Term],
) -> Model {
    let mut m = model.clone();
    if let Some(h) = hull {
        retain_beams(&mut m, |b| b != h);
    }
    for s in &tables.saddle {
        m.add_mesh_point(At::new(&s.cargo, s.at));
    }
    for l in &tables.lashing {
        m.add_mesh_point(At::new(&l.cargo, l.at));
    }
    for s in &tables.stopper {
        m.add_mesh_point(At::new(&s.cargo, s.at));
    }
    for term in terms {
        if let Term::Surge {
            cargo: crate::assembly::Point::Beam(at),
            ..
        } = term
        {
            m.add_prescribed(at.clone(), Dof::U, 0.0);
        }
    }
    m
}

/// Keeps the beams whose name passes `keep`, and every spring, mass, load, support, ... that refers only to them.
pub(crate) fn retain_beams(m: &mut Model, keep: impl Fn(&str) -> bool) {
    m.beams.retain(|b| keep(&b.name));
    m.masses.retain(|x| keep(&x.at.beam));
    m.loads.retain(|x| keep(&x.at.beam));
    m.springs
        .retain(|s| keep(&s.a.beam) && s.b.as_ref().is_none_or(|b| keep(&b.beam)));
    m.dampers
        .retain(|s| keep(&s.a.beam) && s.b.as_ref().is_none_or(|b| keep(&b.beam)));
    m.distributed_loads.retain(|x| keep(&x.beam));
    m.foundations.retain(|x| keep(&x.beam));
    m.supports.retain(|x| keep(&x.at.beam));
    m.prescribed.retain(|x| keep(&x.at.beam));
    m.mesh_points.retain(|x| keep(&x.beam));
    m.nodes.retain(|n| keep(n));
}

/// Total vertical force of each contact on a rigid, fixed deck under the cargo's weight (contacts closed):
/// the shares in which the cargo's mass is put on the hull.
/// `stoppers`: each stopper's link (terms of its relative motion, stiffness), whose deck end is held.
pub(crate) fn rigid_deck_reactions(
    cargo: &Assembly,
    contacts: &[Contact],
    stoppers: &[(Vec<(usize, f64)>, f64)],
    load: &[f64],
) -> Result<Vec<f64>, VesselError> {
    let mut asm = cargo.clone();
    let n = asm.dofs.len();
    let mut trip = Vec::new();
    matrix_triplets(&asm.stiffness, &mut trip);
    for (delta, k) in stoppers {
        trip.extend(link_entries(delta, *k).filter(|&(i, j, _)| i < n && j < n));
    }
    for c in contacts {
        let k = c.stiffness + c.parallel;
        match c.support {
            // a saddle with its own node: contact spring to the node, the node on its support (the deck
            // rigid), its rotation held (it carries no load here)
            Some((_, ks)) => {
                let (a, b) = (c.cargo_w, c.hull_w);
                trip.extend([(a, a, k), (b, b, k + ks), (a, b, -k), (b, a, -k)]);
                trip.push((b + 1, b + 1, ks));
            }
            None => trip.push((c.cargo_w, c.cargo_w, k)),
        }
    }
    let t: Vec<faer::sparse::Triplet<usize, usize, f64>> = trip
        .iter()
        .map(|&(i, j, v)| faer::sparse::Triplet::new(i, j, v))
        .collect();
    asm.stiffness = shipcargo_beam::assembly::sparse_from_triplets(n, &t);
    asm.restraint_stiffness = asm.stiffness.clone();
    let sol = asm
        .solve_static_with_load(load)
        .map_err(|e| VesselError::solve("one-way: cargo on a rigid deck", e))?;
    Ok(contacts
        .iter()
        .map(|c| match c.support {
            Some((_, ks)) => -ks * sol.displacement[c.hull_w],
            None => -(c.stiffness + c.parallel) * sol.displacement[c.cargo_w],
        })
        .collect())
}
