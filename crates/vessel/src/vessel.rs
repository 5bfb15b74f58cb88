//! The flexible hull in waves: construction from a scenario, wave loads, still water, RAOs and modes.

use crate::config::{
    ExcitationKind, FrequencyDependence, Radiation, ScenarioText, Surge, VesselFile,
};
use crate::distribution::Distribution;
use crate::error::{Result, VesselError};
use crate::hull::{self, pitch_from_theta, rigid_motion};
use crate::linear::{PatternBuilder, PatternIndex, VesselLinear};
use crate::loading::{self, HullLoading, LoadingCondition, Placement};
use crate::radiation::{radiation_model, RadiationModel};
use crate::sections::SectionTable;
use crate::surge::{self, Block3, SurgeModel, STATIC_HOLD_FREQUENCY};
use num_complex::Complex64 as C64;
use shipcargo_beam::assembly::for_each_entry;
use shipcargo_beam::element::{self, Dof};
use shipcargo_beam::{Assembly, ModalOptions, Model, SparseMatrix};
use shipcargo_hbm::linear::LinearSolver;
use shipcargo_hydro::pressure::{attenuation, StationTable, GL6};
use shipcargo_hydro::waves::{wave_number, WaterDepth};
use shipcargo_hydro::{HydroDatabase, Interpolation};
use std::sync::{Arc, Mutex};

/// Settings of a built vessel (the `[vessel]` table with its defaults resolved).
#[derive(Debug, Clone, PartialEq)]
pub struct VesselSettings {
    pub file: VesselFile,
    /// Wave heading, rad (direction the waves travel; pi = head seas).
    pub heading: f64,
    pub rho: f64,
    pub g: f64,
    pub depth: WaterDepth,
    /// Position of the database reference point on the hull beam, m.
    pub origin: f64,
}

/// The hull: beam model with buoyancy and hydrostatics, the radiation model, the wave-load model and the
/// per-harmonic linear part.
pub struct Vessel {
    pub settings: VesselSettings,
    pub hull_name: String,
    /// Beam number of the hull in `assembly.dofs`.
    pub hull: usize,
    pub model: Model,
    pub assembly: Assembly,
    pub stations: StationTable,
    pub database: HydroDatabase,
    pub sections: Option<SectionTable>,
    /// c(x), database axes.
    pub hydrostatic: Distribution,
    pub radiation: RadiationModel,
    pub linear: VesselLinear,
    /// Fixed DOFs (supports, the surge restraint), sorted.
    pub fixed: Vec<usize>,
    /// Remarks on how the model was built (fallbacks, assumptions).
    pub notes: Vec<String>,
    /// The loaded ship: weight, buoyancy, centres, sinkage and trim, ballast.
    pub loading: LoadingCondition,
    /// The hydrostatic springs per metre at the stations.
    pub hydrostatic_springs: hull::HydrostaticSprings,
    /// The released surge (`surge = "free"`): where the database's surge terms enter; None when held.
    pub surge: Option<SurgeModel>,
    index: PatternIndex,
    /// Indices into `assembly.elements` of the hull's elements, ascending x.
    hull_elements: Vec<usize>,
    /// Stiffness entries of the linear part beyond `assembly` ([`Vessel::add_stiffness`]).
    extra_stiffness: Vec<(usize, usize, f64)>,
}

/// A quadrature point along the hull ([`Vessel::hull_quadrature`]): local coordinate on its element, x
/// (database axes, m), weight (m), breadth and draught (m).
struct HullPoint {
    xi: f64,
    x: f64,
    w: f64,
    b: f64,
    d: f64,
}

/// Wave load on the hull at one frequency, per metre of wave amplitude.
#[derive(Debug, Clone, PartialEq)]
pub struct WaveLoad {
    pub omega: f64,
    pub wave_number: f64,
    /// Consistent nodal loads over all DOFs (project convention, phase at the reference point's crest).
    pub nodal: Vec<C64>,
    /// Heave force and pitch moment (bow down positive) the nodal loads carry.
    pub heave_force: C64,
    pub pitch_moment: C64,
    /// The database's X3, X5 at this frequency (pressure variants).
    pub database_heave: Option<C64>,
    pub database_pitch: Option<C64>,
    /// Surge force the nodal loads carry (zero with the surge held) and the database's X1 (free surge).
    pub surge_force: C64,
    pub database_surge: Option<C64>,
}

/// One point of a hull RAO.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RaoPoint {
    pub omega: f64,
    /// Heave (m/m) and pitch (rad/m, bow down positive) at the reference point.
    pub heave: C64,
    pub pitch: C64,
    /// Bending moment at midship, N m per m (sagging positive).
    pub midship_moment: C64,
    /// Rigid-body heave-pitch RAO from the database's A, B, C, X and the hull's own mass matrix
    /// (surge-heave-pitch with `surge = "free"`).
    pub database_heave: C64,
    pub database_pitch: C64,
    /// Surge (m/m) at the reference point, u + axis_height theta of the hull node there (zero when held
    /// with the default axis height), and the database's rigid-body surge (zero when held).
    pub surge: C64,
    pub database_surge: C64,
}

/// Which added mass the modes carry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ModeKind {
    /// No added mass (hydrostatic restoring kept).
    Dry,
    /// Added mass frozen at this frequency.
    Frozen(f64),
    /// Each mode's frequency iterated until omega_i = omega_i(A(omega_i)).
    SelfConsistent,
}

#[derive(Debug, Clone, PartialEq)]
pub struct VesselMode {
    pub index: usize,
    pub omega: f64,
    pub frequency_hz: f64,
    /// Fixed-point iterations of the self-consistent solve (0 for dry and frozen).
    pub iterations: usize,
    pub converged: bool,
    /// Mass-normalised shape over all DOFs.
    pub shape: Vec<f64>,
}

/// Still-water equilibrium.
#[derive(Debug, Clone, PartialEq)]
pub struct StillWater {
    /// Node positions on the hull, database axes.
    pub x: Vec<f64>,
    /// Vertical deflection at the nodes (m, up positive).
    pub deflection: Vec<f64>,
    /// Bending moment at the nodes (N m, sagging positive) and shear force (N).
    pub moment: Vec<f64>,
    pub shear: Vec<f64>,
    /// Sinkage (m, up positive: negative means deeper) and trim (rad, bow down positive) at the reference point.
    pub heave: f64,
    pub pitch: f64,
    /// Total weight and buoyancy at the table draught, N.
    pub weight: f64,
    pub buoyancy: f64,
    /// The loading condition (rigid-hull sinkage and trim from the hydrostatic stiffness).
    pub loading: LoadingCondition,
}

fn depth_of(db: &HydroDatabase) -> WaterDepth {
    match db.depth {
        Some(h) if h.is_finite() => WaterDepth::Finite(h),
        _ => WaterDepth::Infinite,
    }
}

impl Vessel {
    /// Builds the vessel of a scenario file.
    pub fn from_path(path: &std::path::Path) -> Result<Self> {
        let scenario = ScenarioText::from_path(path)?;
        Self::from_scenario(&scenario)
    }

    /// Builds the vessel of a parsed scenario (its `[vessel]` table is required).
    pub fn from_scenario(scenario: &ScenarioText) -> Result<Self> {
        let vf = scenario
            .vessel()?
            .ok_or_else(|| VesselError::input("vessel", "the scenario has no [vessel] table"))?;
        Self::build(scenario, vf, |_| Ok(()))
    }

    /// Builds the vessel; `extend` may add to the beam model (e.g. cargo masses) before it is assembled.
    pub fn build(
        scenario: &ScenarioText,
        vf: VesselFile,
        extend: impl FnOnce(&mut Model) -> Result<()>,
    ) -> Result<Self> {
        Self::build_placed(scenario, vf, &[], extend)
    }

    /// As [`Self::build`], with the places on the hull of the beams that `extend` adds (cargo, saddle
    /// nodes): the loading condition counts their mass at those places.
    pub fn build_placed(
        scenario: &ScenarioText,
        vf: VesselFile,
        placements: &[Placement],
        extend: impl FnOnce(&mut Model) -> Result<()>,
    ) -> Result<Self> {
        if !vf.heading_deg.is_finite() {
            return Err(VesselError::input(
                "vessel.heading_deg",
                format!("{} is not finite", vf.heading_deg),
            ));
        }
        let heading = vf.heading_deg.to_radians();
        let cache_key = hydro_cache_key(&vf, scenario);
        let cached = cache_key.as_ref().and_then(|k| hydro_cache_get(k));
        let db = match &cached {
            Some((db, _)) => db.clone(),
            None => hull::load_database(&vf, scenario)?,
        };
        let stations = hull::load_stations(&vf, scenario)?;
        let rho = vf.rho.unwrap_or(db.rho);
        if !(rho.is_finite() && rho > 0.0) {
            return Err(VesselError::input(
                "vessel.rho",
                format!("{rho} must be > 0"),
            ));
        }
        let needs_sections = matches!(
            vf.radiation,
            Radiation::Sections | Radiation::SectionsMatched
        ) || vf.excitation == ExcitationKind::Sections;
        let sections = match (&vf.sections, needs_sections) {
            (Some(p), _) => Some(SectionTable::from_path(&scenario.resolve(p))?),
            (None, true) => {
                return Err(VesselError::input(
                    "vessel.sections",
                    "radiation = \"sections\"/\"sections-matched\" or excitation = \"sections\" needs a sectional table",
                ))
            }
            (None, false) => None,
        };
        if let Some(t) = &sections {
            if t.omega.len() == 1 && vf.frequency_dependence != FrequencyDependence::Frozen {
                return Err(VesselError::input(
                    "vessel.frequency_dependence",
                    format!(
                        "the sectional table {} has a single frequency ({} rad/s): it needs frequency_dependence = \"frozen\"",
                        t.source, t.omega[0]
                    ),
                ));
            }
        }
        if matches!(
            vf.excitation,
            ExcitationKind::PressureBoth
                | ExcitationKind::PressureHeave
                | ExcitationKind::PressurePitch
        ) {
            if db.excitation.is_none() {
                return Err(VesselError::input(
                    "vessel.excitation",
                    "the pressure variants need the database's wave excitation (.3)",
                ));
            }
            db.heading_index(heading).map_err(|e| {
                VesselError::input("vessel.heading_deg", format!("{}: {e}", vf.heading_deg))
            })?;
        }
        if vf.excitation == ExcitationKind::Sections {
            sections.as_ref().expect("checked").force_for(heading)?;
        }
        let axis_height = vf.axis_height.unwrap_or(0.0);
        if !axis_height.is_finite() {
            return Err(VesselError::input(
                "vessel.axis_height",
                format!("{axis_height} is not finite"),
            ));
        }
        if vf.surge == Surge::Free {
            let excitation = db.excitation.as_ref().is_some_and(|x| x.dofs[0]);
            if !(db.dofs[0] && excitation) {
                return Err(VesselError::input(
                    "vessel.surge",
                    format!(
                        "\"free\" needs the database's surge radiation and excitation; {} has radiation DOFs {} and {}",
                        scenario.resolve(&vf.hydro).display(),
                        shipcargo_hydro::database::dof_list(&db.dofs),
                        db.excitation.as_ref().map_or("no excitation".into(), |x| format!(
                            "excitation DOFs {}",
                            shipcargo_hydro::database::dof_list(&x.dofs)
                        ))
                    ),
                ));
            }
            db.heading_index(heading).map_err(|e| {
                VesselError::input("vessel.heading_deg", format!("{}: {e}", vf.heading_deg))
            })?;
        }
        let (mut model, hull_name) = hull::base_model(&vf, scenario, &stations, db.g)?;
        let length = model.beam(&hull_name).expect("hull").length;
        let origin = vf.origin.unwrap_or(-stations.x[0]);
        if !(origin.is_finite() && (0.0..=length).contains(&origin)) {
            return Err(VesselError::input(
                "vessel.origin",
                format!("{origin} m is off the hull beam '{hull_name}' (0 to {length} m)"),
            ));
        }
        let mut notes = Vec::new();
        if vf.beam.is_none() {
            notes.extend(hull::axial_stiffness_note(&stations));
        }
        let springs = hull::hydrostatic_per_metre(vf.hydrostatics, &stations, &db, rho)?;
        notes.extend(springs.note.clone());
        let hydrostatic = Distribution::linear(&stations.x, &springs.heave);
        let radiation = match cached {
            Some((_, r)) => r,
            None => {
                let r = radiation_model(vf.radiation, &db, &stations.x, sections.as_ref())?;
                if let Some(k) = cache_key {
                    hydro_cache_put(k, &db, &r);
                }
                r
            }
        };
        notes.extend(radiation.notes.iter().cloned());
        let mut mesh: Vec<f64> = Vec::new();
        if let Some(t) = &sections {
            let (a, b) = t.layout.span();
            let tol = 1e-6 * length;
            if a < stations.x[0] - tol || b > stations.x[stations.x.len() - 1] + tol {
                return Err(VesselError::input(
                    "vessel.sections",
                    format!(
                        "{} covers x = {a} to {b} m, beyond the hull ({} to {} m)",
                        t.source,
                        stations.x[0],
                        stations.x[stations.x.len() - 1]
                    ),
                ));
            }
            mesh.extend(t.a33[0].breakpoints());
        }
        if vf.surge == Surge::Free && hull::restrains_surge(&model, &hull_name) {
            return Err(VesselError::input(
                "vessel.surge",
                format!("\"free\", but the file restrains the axial motion of the hull beam '{hull_name}' (a support or prescribed u on it)"),
            ));
        }
        hull::add_still_water(
            &mut model, &hull_name, origin, &stations, &springs, rho, db.g, &mesh,
        )?;
        extend(&mut model)?;
        let mut assembly = model
            .assemble()
            .map_err(|e| VesselError::input("model", e.message))?;
        let hull = assembly.dofs.beam_index(&hull_name).expect("hull in mesh");
        let hull_loading = HullLoading {
            stations: &stations,
            rho,
            g: db.g,
            g_weight: model.gravity,
            length,
            heave_spring: &springs.heave,
            rotational_spring: springs.rotational.as_deref(),
            database_displacement: db.mass.as_ref().map(|m| m[2][2] * db.g),
        };
        let weights = |asm: &Assembly, model: &Model| -> Result<([f64; 2], [f64; 2])> {
            let (h, p) = loading::weight_moments(asm, hull, origin, placements, model.gravity)?;
            let (hf, pf) =
                loading::weightless_moments(model, &hull_name, origin, placements, model.gravity);
            Ok(([h[0] - hf[0], h[1] - hf[1]], [p[0] - pf[0], p[1] - pf[1]]))
        };
        let (mut hull_w, mut placed_w) = weights(&assembly, &model)?;
        let mut ballast = None;
        if vf.ballast == crate::config::Ballast::Auto {
            if let Some(b) = &vf.beam {
                return Err(VesselError::input(
                    "vessel.ballast",
                    format!("\"auto\" needs the hull generated from the station table, not [[beam]] '{b}'"),
                ));
            }
            let buoyancy = loading::buoyancy_moments(&stations, rho, db.g);
            let b = loading::auto_ballast(
                &stations,
                buoyancy,
                [hull_w[0] + placed_w[0], hull_w[1] + placed_w[1]],
                model.gravity,
            )?;
            let g_weight = model.gravity;
            hull::add_ballast(
                &mut model,
                &hull_name,
                origin,
                &stations,
                &b.per_metre,
                g_weight,
            );
            assembly = model
                .assemble()
                .map_err(|e| VesselError::input("model", e.message))?;
            (hull_w, placed_w) = weights(&assembly, &model)?;
            ballast = Some(b);
        }
        let loading =
            LoadingCondition::new(&hull_loading, hull_w, placed_w, ballast, vf.ballast.name());
        if model.gravity > 0.0 && !loading.balanced && !vf.allow_unbalanced {
            return Err(loading.unbalanced_error());
        }
        notes.push(loading.summary());
        let hull_elements: Vec<usize> = (0..assembly.elements.len())
            .filter(|&i| assembly.elements[i].beam == hull)
            .collect();
        let mut fixed: Vec<usize> = assembly.constraints.iter().map(|c| c.0).collect();
        let surge_model = if vf.surge == Surge::Free {
            // The assembly keeps the hold at the reference point for the still-water solve and the modes;
            // the per-harmonic linear part releases it.
            let node = assembly
                .dofs
                .node_at(hull, origin)
                .expect("mesh node at the reference point");
            let dofs = [Dof::U, Dof::W, Dof::Theta].map(|d| assembly.dofs.index(hull, node, d));
            fixed.retain(|&i| i != dofs[0]);
            Some(surge_model(
                &db,
                &radiation,
                &stations,
                &assembly,
                hull,
                axis_height,
                dofs,
            )?)
        } else {
            None
        };
        if let Some(sm) = &surge_model {
            notes.push(format!(
                "surge free: the database's A11, B11, X1 and the surge-heave-pitch couplings on the hull's axial motion at \
                 the reference point's height (beam axis {:.3} m above it); still water and modes hold it at the reference \
                 point, harmonic 0 by a {:.4e} N/m spring (docs/vessel.md section 2a)",
                sm.axis_height, sm.hold_stiffness
            ));
        }
        let settings = VesselSettings {
            heading,
            rho,
            g: db.g,
            depth: depth_of(&db),
            origin,
            file: vf,
        };
        let (linear, index) = Self::linear_part(
            &assembly,
            &hull_elements,
            origin,
            &radiation,
            &settings,
            &[],
            surge_model.as_ref(),
        );
        Ok(Vessel {
            settings,
            hull_name,
            hull,
            model,
            assembly,
            stations,
            database: db,
            sections,
            hydrostatic,
            radiation,
            linear,
            fixed,
            notes,
            loading,
            hydrostatic_springs: springs,
            surge: surge_model,
            index,
            hull_elements,
            extra_stiffness: Vec::new(),
        })
    }

    /// Adds stiffness entries (row, column, value) over the assembled DOFs to the per-harmonic linear part
    /// only, not to `assembly`: load-dependent terms that need not be symmetric (the tilt of the saddle
    /// reactions on a pitching deck, docs/coupled.md), known only once a static state of the built vessel
    /// is. Modes and the still-water state, which come from `assembly`, do not see them. The linear part is
    /// assembled again on the pattern that holds the new entries; the hull, its hydrodynamics and the
    /// loading condition are kept.
    pub fn add_stiffness(&mut self, entries: &[(usize, usize, f64)]) {
        self.extra_stiffness.extend_from_slice(entries);
        (self.linear, self.index) = Self::linear_part(
            &self.assembly,
            &self.hull_elements,
            self.settings.origin,
            &self.radiation,
            &self.settings,
            &self.extra_stiffness,
            self.surge.as_ref(),
        );
    }

    /// Assembles the pattern, K + C, M, D and the radiation matrices at every grid frequency.
    fn linear_part(
        asm: &Assembly,
        hull_elements: &[usize],
        origin: f64,
        rad: &RadiationModel,
        settings: &VesselSettings,
        extra: &[(usize, usize, f64)],
        surge: Option<&SurgeModel>,
    ) -> (VesselLinear, PatternIndex) {
        let n = asm.dofs.len();
        let mut pb = PatternBuilder::new(n);
        for a in [&asm.stiffness, &asm.mass, &asm.damping] {
            for_each_entry(a, |i, j, _| pb.add(i, j));
        }
        for &(i, j, _) in extra {
            pb.add(i, j);
        }
        for &e in hull_elements {
            let d = asm.elements[e].dofs;
            for &i in &d {
                for &j in &d {
                    pb.add(i, j);
                }
            }
        }
        let (pattern, index) = pb.finish();
        let scatter = |a: &SparseMatrix| {
            let mut v = vec![0.0; index.len()];
            for_each_entry(a, |i, j, x| v[index.get(i, j).expect("in pattern")] += x);
            v
        };
        // Pattern positions of every hull element's 6 x 6 block, looked up once: a distribution is
        // scattered for every radiation frequency (a and b), and the lookups dominated a vessel build.
        let slots: Vec<[usize; 36]> = hull_elements
            .iter()
            .map(|&e| {
                let d = asm.elements[e].dofs;
                std::array::from_fn(|rc| index.get(d[rc / 6], d[rc % 6]).expect("in pattern"))
            })
            .collect();
        let foundation = |dist: &Distribution| {
            let mut v = vec![0.0; index.len()];
            for (&e, slot) in hull_elements.iter().zip(&slots) {
                let el = &asm.elements[e];
                let (c0, c1) = dist.on_interval(el.x[0] - origin, el.x[1] - origin);
                if c0 == 0.0 && c1 == 0.0 {
                    continue;
                }
                let m = element::foundation_matrix(Dof::W, el.length(), el.phi, c0, c1);
                for (rc, &p) in slot.iter().enumerate() {
                    v[p] += m[(rc / 6, rc % 6)];
                }
            }
            v
        };
        let mut k = scatter(&asm.stiffness);
        for &(i, j, x) in extra {
            k[index.get(i, j).expect("in pattern")] += x;
        }
        let mut a: Vec<Vec<f64>> = rad.added_mass.iter().map(foundation).collect();
        let mut b: Vec<Vec<f64>> = rad.damping.iter().map(foundation).collect();
        let mut a_inf = rad.added_mass_infinite.as_ref().map(foundation);
        let mut a_zero = rad.added_mass_zero.as_ref().map(foundation);
        let mut static_hold = None;
        if let Some(sm) = surge {
            // Unit surge terms on the pattern (module `surge`): the A11 foundation on u_r = u + z_a theta,
            // and the u_r-w cross terms of sigma and x sigma in both orders; every grid frequency and limit
            // is then A11 times the first plus the couplings' (alpha, beta) times the others.
            let mut unit = vec![vec![0.0; index.len()]; 5];
            for (&e, slot) in hull_elements.iter().zip(&slots) {
                let el = &asm.elements[e];
                let xa = el.x[0] - origin;
                let (c0, c1) = sm.shape.on_interval(xa, el.x[1] - origin);
                if c0 == 0.0 && c1 == 0.0 {
                    continue;
                }
                let [rr, rw0, rw1] = sm.element_matrices(el.length(), el.phi, xa, c0, c1);
                for (rc, &p) in slot.iter().enumerate() {
                    let (r, c) = (rc / 6, rc % 6);
                    unit[0][p] += rr[r][c];
                    unit[1][p] += rw0[r][c];
                    unit[2][p] += rw1[r][c];
                    unit[3][p] += rw0[c][r];
                    unit[4][p] += rw1[c][r];
                }
            }
            let add = |v: &mut Vec<f64>, blk: &Block3| {
                // (surge, heave, pitch) indexing: c13 from A13, A15; c31 from A31, A51
                let (a13, b13) = sm.coupling(blk[0][1], blk[0][2]);
                let (a31, b31) = sm.coupling(blk[1][0], blk[2][0]);
                let f = [blk[0][0], a13, b13, a31, b31];
                for (k, u) in unit.iter().enumerate() {
                    for (x, y) in v.iter_mut().zip(u) {
                        *x += f[k] * y;
                    }
                }
            };
            for (v, blk) in a.iter_mut().zip(&sm.added_mass) {
                add(v, blk);
            }
            for (v, blk) in b.iter_mut().zip(&sm.damping) {
                add(v, blk);
            }
            if let (Some(v), Some(blk)) = (a_inf.as_mut(), sm.added_mass_infinite.as_ref()) {
                add(v, blk);
            }
            if let (Some(v), Some(blk)) = (a_zero.as_mut(), sm.added_mass_zero.as_ref()) {
                add(v, blk);
            }
            let u0 = sm.reference_dofs[0];
            static_hold = Some((index.get(u0, u0).expect("diagonal"), sm.hold_stiffness));
        }
        let linear = VesselLinear {
            k,
            m: scatter(&asm.mass),
            d: scatter(&asm.damping),
            grid: rad.omega.clone(),
            a,
            b,
            a_inf,
            a_zero,
            tail: rad.tail,
            frozen: settings.file.frequency_dependence == FrequencyDependence::Frozen,
            static_hold,
            pattern,
        };
        (linear, index)
    }

    /// Hull nodes: (global w DOF, global theta DOF, x_db) for every node of the hull beam.
    pub fn hull_nodes(&self) -> Vec<(usize, usize, f64)> {
        let b = &self.assembly.dofs.beams[self.hull];
        (0..b.x.len())
            .map(|i| {
                (
                    self.assembly.dofs.index(self.hull, i, Dof::W),
                    self.assembly.dofs.index(self.hull, i, Dof::Theta),
                    b.x[i] - self.settings.origin,
                )
            })
            .collect()
    }

    /// Unit rigid heave and pitch (bow down) of the hull as DOF vectors.
    pub fn rigid_modes(&self) -> [Vec<f64>; 2] {
        let n = self.assembly.dofs.len();
        let mut r = [vec![0.0; n], vec![0.0; n]];
        for (w, t, x) in self.hull_nodes() {
            for (j, (rw, rt)) in rigid_motion(x).into_iter().enumerate() {
                r[j][w] = rw;
                r[j][t] = rt;
            }
        }
        r
    }

    /// The hull's rigid-body heave-pitch mass matrix about the reference point, from its mass matrix.
    pub fn rigid_mass_matrix(&self) -> [[f64; 2]; 2] {
        self.mass_projection(&self.rigid_modes())
    }

    /// r_a^T M r_b of the hull model's mass matrix M for the DOF vectors `r`.
    fn mass_projection<const N: usize>(&self, r: &[Vec<f64>; N]) -> [[f64; N]; N] {
        let mut out = [[0.0; N]; N];
        for_each_entry(&self.assembly.mass, |i, j, m| {
            for a in 0..N {
                for b in 0..N {
                    out[a][b] += r[a][i] * m * r[b][j];
                }
            }
        });
        out
    }

    /// Height of the hull beam's axis above the database reference point, m (`axis_height`, default 0).
    pub fn axis_height(&self) -> f64 {
        self.settings.file.axis_height.unwrap_or(0.0)
    }

    /// Unit rigid surge, heave and pitch (bow down) of the hull about the database reference point as DOF
    /// vectors: surge u = 1; heave w = 1; pitch u = z_a (the axis lies z_a above the reference point),
    /// w = -x_db, theta = -1 (docs/vessel.md, "Surge").
    pub fn rigid_modes3(&self) -> [Vec<f64>; 3] {
        let [heave, mut pitch] = self.rigid_modes();
        let mut surge = vec![0.0; heave.len()];
        let za = self.axis_height();
        let b = &self.assembly.dofs.beams[self.hull];
        for i in 0..b.x.len() {
            let u = self.assembly.dofs.index(self.hull, i, Dof::U);
            surge[u] = 1.0;
            pitch[u] = za;
        }
        [surge, heave, pitch]
    }

    /// The hull's rigid-body surge-heave-pitch mass matrix about the reference point, from its mass matrix.
    pub fn rigid_mass_matrix3(&self) -> [[f64; 3]; 3] {
        self.mass_projection(&self.rigid_modes3())
    }

    /// The longitudinal motion of the deck at `x` on the hull beam (m from the beam's start, as
    /// `Assembly::dof_at`) and height `z` above the beam axis as terms (global DOF, coefficient):
    /// u(x) - z theta(x) with the hull element's own shape functions (plane sections; docs/vessel.md,
    /// "Surge"). At a node it is u_i - z theta_i.
    pub fn deck_axial_dofs(&self, x: f64, z: f64) -> Result<Vec<(usize, f64)>> {
        let length = self.assembly.dofs.beams[self.hull].length;
        let tol = 1e-9 * length.max(1.0);
        if !(x.is_finite() && z.is_finite() && x >= -tol && x <= length + tol) {
            return Err(VesselError::input(
                "deck position",
                format!(
                    "x = {x} m, z = {z} m: x must lie on the hull beam '{}' (0 to {length} m)",
                    self.hull_name
                ),
            ));
        }
        let e = self
            .hull_elements
            .iter()
            .copied()
            .find(|&e| x <= self.assembly.elements[e].x[1] + tol)
            .unwrap_or(*self.hull_elements.last().expect("hull elements"));
        let el = &self.assembly.elements[e];
        let le = el.length();
        let xi = ((x - el.x[0]) / le).clamp(0.0, 1.0);
        let nu = element::shape_vector(Dof::U, xi, le, el.phi);
        let nt = element::shape_vector(Dof::Theta, xi, le, el.phi);
        Ok((0..6)
            .map(|r| (el.dofs[r], nu[r] - z * nt[r]))
            .filter(|&(_, c)| c != 0.0)
            .collect())
    }

    /// Node index on the hull at x_db (the mesh has one at the reference point and at midship).
    fn hull_node_at(&self, x_beam: f64) -> usize {
        self.assembly
            .dofs
            .node_at(self.hull, x_beam)
            .expect("mesh node")
    }

    /// Wave number at omega.
    pub fn wave_number(&self, omega: f64) -> Result<f64> {
        wave_number(omega, self.settings.depth, self.settings.g)
            .map_err(|e| VesselError::input("omega", format!("{omega}: {e}")))
    }

    fn check_omega(&self, omega: f64) -> Result<()> {
        if !(omega.is_finite() && omega > 0.0) {
            return Err(VesselError::input(
                "omega",
                format!("{omega} rad/s must be > 0"),
            ));
        }
        Ok(())
    }

    /// Consistent nodal wave loads at omega, per metre of wave amplitude (docs/vessel.md, "Wave loads").
    pub fn wave_load(&self, omega: f64) -> Result<WaveLoad> {
        self.check_omega(omega)?;
        let k = self.wave_number(omega)?;
        let n = self.assembly.dofs.len();
        let kind = self.settings.file.excitation;
        let origin = self.settings.origin;
        let mut nodal = vec![C64::new(0.0, 0.0); n];
        let (mut db3, mut db5) = (None, None);
        if kind == ExcitationKind::Sections {
            let t = self.sections.as_ref().expect("sections");
            let (re, im) = t.force_at(omega, self.settings.heading, |w| self.wave_number(w))?;
            for &e in &self.hull_elements {
                let el = &self.assembly.elements[e];
                let (xa, xb) = (el.x[0] - origin, el.x[1] - origin);
                let (r0, r1) = re.on_interval(xa, xb);
                let (i0, i1) = im.on_interval(xa, xb);
                let fr = element::distributed_load(Dof::W, el.length(), el.phi, r0, r1);
                let fi = element::distributed_load(Dof::W, el.length(), el.phi, i0, i1);
                for r in 0..6 {
                    nodal[el.dofs[r]] += C64::new(fr[r], fi[r]);
                }
            }
        } else {
            let x = self
                .database
                .excitation_at(omega, self.settings.heading, Interpolation::default())
                .map_err(|e| VesselError::input("omega", e.to_string()))?;
            let (x3, x5) = (x[2], x[4]);
            db3 = Some(x3);
            db5 = Some(x5);
            // Unit-pressure shape s(x) = b D(k, d) e^{-i k x cos beta} (thesis eq. E.7), its moments S_j =
            // int x^j s dx and the consistent loads of s and x s, by Gauss-Legendre on sub-intervals no longer
            // than 1/k.
            let kc = k * self.settings.heading.cos();
            let bdist = Distribution::linear(&self.stations.x, &self.stations.breadth);
            let mut s = [C64::new(0.0, 0.0); 3];
            let mut n0 = vec![C64::new(0.0, 0.0); n];
            let mut n1 = vec![C64::new(0.0, 0.0); n];
            self.hull_quadrature(k, |el, q| {
                let f = C64::from_polar(q.b * attenuation(k, q.d, self.settings.depth), -kc * q.x)
                    * q.w;
                s[0] += f;
                s[1] += f * q.x;
                s[2] += f * q.x * q.x;
                let nv = element::shape_vector(Dof::W, q.xi, el.length(), el.phi);
                for r in 0..6 {
                    n0[el.dofs[r]] += f * nv[r];
                    n1[el.dofs[r]] += f * q.x * nv[r];
                }
            });
            let degenerate = |what: &str, v: C64, scale: f64| {
                VesselError::solve(
                    format!("wave load at {omega} rad/s"),
                    format!(
                        "the pressure shape's {what} integral is {:.3e} ({:.1e} of its scale): the distribution would need an unbounded pressure",
                        v.norm(),
                        v.norm() / scale
                    ),
                )
            };
            let area: f64 = bdist.raw_moments()[0];
            let (c0, c1) = match kind {
                ExcitationKind::PressureHeave => {
                    if s[0].norm() < 1e-9 * area {
                        return Err(degenerate("heave", s[0], area));
                    }
                    (x3 / s[0], C64::new(0.0, 0.0))
                }
                ExcitationKind::PressurePitch => {
                    if s[1].norm() < 1e-9 * area * self.stations.x[self.stations.x.len() - 1].abs()
                    {
                        return Err(degenerate("pitch", s[1], area));
                    }
                    (-x5 / s[1], C64::new(0.0, 0.0))
                }
                _ => {
                    // (c0 + c1 x) s(x): c0 S0 + c1 S1 = X3 and -(c0 S1 + c1 S2) = X5.
                    let det = s[0] * (-s[2]) - s[1] * (-s[1]);
                    if det.norm() < 1e-12 * (s[0].norm() * s[2].norm()).max(f64::MIN_POSITIVE) {
                        return Err(degenerate(
                            "moment",
                            det,
                            (s[0].norm() * s[2].norm()).sqrt(),
                        ));
                    }
                    let c0 = (x3 * (-s[2]) - s[1] * x5) / det;
                    let c1 = (s[0] * x5 - (-s[1]) * x3) / det;
                    (c0, c1)
                }
            };
            for i in 0..n {
                nodal[i] = c0 * n0[i] + c1 * n1[i];
            }
        }
        let database_surge = match &self.surge {
            Some(sm) => Some(self.add_surge_load(sm, omega, k, &mut nodal)?),
            None => None,
        };
        let r = self.rigid_modes3();
        let dot = |v: &[f64]| nodal.iter().zip(v).map(|(f, x)| f * x).sum::<C64>();
        // the pitch about the reference point is the held model's rigid pitch (u = 0) when z_a = 0; with
        // a held surge the nodal loads have no axial part, so either vector gives the same moment
        let pitch = if self.surge.is_some() {
            dot(&r[2])
        } else {
            dot(&self.rigid_modes()[1])
        };
        Ok(WaveLoad {
            omega,
            wave_number: k,
            heave_force: dot(&r[1]),
            pitch_moment: pitch,
            surge_force: dot(&r[0]),
            nodal,
            database_heave: db3,
            database_pitch: db5,
            database_surge,
        })
    }

    /// Gauss-Legendre points along the hull's elements on sub-intervals no longer than 1/k (the wave load's
    /// pressure shapes vary as e^{-i k x cos beta}): `visit(element, point)` with the point's local
    /// coordinate, database x, weight (m) and the station table's breadth and draught there.
    fn hull_quadrature(&self, k: f64, mut visit: impl FnMut(&shipcargo_beam::Element, HullPoint)) {
        let origin = self.settings.origin;
        let st = &self.stations;
        let bdist = Distribution::linear(&st.x, &st.breadth);
        let ddist = Distribution::linear(&st.x, &st.draught);
        for &e in &self.hull_elements {
            let el = &self.assembly.elements[e];
            let le = el.length();
            let (xa, xb) = (el.x[0] - origin, el.x[1] - origin);
            let (b0, b1) = bdist.on_interval(xa, xb);
            let (d0, d1) = ddist.on_interval(xa, xb);
            let m = ((k * le).ceil() as usize).max(1);
            for sub in 0..m {
                let (s0, s1) = (sub as f64 / m as f64, (sub + 1) as f64 / m as f64);
                for (g, wg) in GL6 {
                    let xi = s0 + 0.5 * (g + 1.0) * (s1 - s0);
                    visit(
                        el,
                        HullPoint {
                            xi,
                            x: xa + xi * le,
                            w: wg * 0.5 * (s1 - s0) * le,
                            b: b0 + (b1 - b0) * xi,
                            d: d0 + (d1 - d0) * xi,
                        },
                    );
                }
            }
        }
    }

    /// Adds the surge wave load to `nodal`: f1(x) = c b(x) int_{-d}^0 D(k, z) dz e^{-i k x cos beta} on
    /// u + z_a theta, c such that int f1 dx = X1 (module `surge`). Returns the database's X1.
    fn add_surge_load(
        &self,
        sm: &SurgeModel,
        omega: f64,
        k: f64,
        nodal: &mut [C64],
    ) -> Result<C64> {
        let x1 = self
            .database
            .excitation_at(omega, self.settings.heading, Interpolation::default())
            .map_err(|e| VesselError::input("omega", e.to_string()))?[0];
        let kc = k * self.settings.heading.cos();
        let mut total = C64::new(0.0, 0.0);
        let mut scale = 0.0;
        let mut shape = vec![C64::new(0.0, 0.0); nodal.len()];
        self.hull_quadrature(k, |el, q| {
            let a = q.b * surge::depth_integral(k, q.d, self.settings.depth);
            let f = C64::from_polar(a, -kc * q.x) * q.w;
            total += f;
            scale += a * q.w;
            let nr = sm.reference_height_shape(q.xi, el.length(), el.phi);
            for r in 0..6 {
                shape[el.dofs[r]] += f * nr[r];
            }
        });
        if !(total.norm() >= 1e-9 * scale) {
            return Err(VesselError::solve(
                format!("surge wave load at {omega} rad/s"),
                format!(
                    "the surge pressure shape's integral is {:.3e} ({:.1e} of its scale): the distribution would need an unbounded pressure",
                    total.norm(),
                    total.norm() / scale
                ),
            ));
        }
        let c = x1 / total;
        for (f, s) in nodal.iter_mut().zip(&shape) {
            *f += c * s;
        }
        Ok(x1)
    }

    /// Linear response to a regular wave of unit amplitude at omega: all DOFs (complex) and the load.
    pub fn response(&self, omega: f64) -> Result<(Vec<C64>, WaveLoad)> {
        let load = self.wave_load(omega)?;
        let solver = LinearSolver::new(&self.linear, &self.fixed)
            .map_err(|e| VesselError::solve("hull linear part", e))?;
        let q = self.solve_harmonic(&solver, 1, omega, &load.nodal)?;
        Ok((q, load))
    }

    /// Z_k(omega) q = f on the free DOFs (fixed DOFs at zero).
    pub fn solve_harmonic(
        &self,
        solver: &LinearSolver,
        k: usize,
        omega: f64,
        f: &[C64],
    ) -> Result<Vec<C64>> {
        let fixed = vec![C64::new(0.0, 0.0); solver.imposed().len()];
        solver
            .solve_harmonic(&self.linear, k, omega, f, &fixed)
            .map_err(|e| VesselError::solve(format!("hull at {omega} rad/s"), e))
    }

    /// Bending moment (sagging positive) at the hull nodes from the element stiffness, for a complex
    /// displacement: (x_db, M) at every node (the element on the left of a node gives its value; node 0 its
    /// right element).
    pub fn moment_along(&self, q: &[C64]) -> (Vec<f64>, Vec<C64>) {
        let mut x = Vec::with_capacity(self.hull_elements.len() + 1);
        let mut m = Vec::with_capacity(self.hull_elements.len() + 1);
        for (k, &e) in self.hull_elements.iter().enumerate() {
            let el = &self.assembly.elements[e];
            let qe: [C64; 6] = std::array::from_fn(|r| q[el.dofs[r]]);
            let end =
                |row: usize| -> C64 { (0..6).map(|c| qe[c] * el.stiffness[(row, c)]).sum::<C64>() };
            if k == 0 {
                x.push(el.x[0] - self.settings.origin);
                m.push(-end(2));
            }
            x.push(el.x[1] - self.settings.origin);
            m.push(end(5));
        }
        (x, m)
    }

    /// Rigid-body heave-pitch RAO from the database at omega with the hull's own mass matrix.
    pub fn database_rao(&self, omega: f64) -> Result<(C64, C64)> {
        let db = &self.database;
        let i = Interpolation::default();
        let err = |e: shipcargo_hydro::HydroError| VesselError::input("omega", e.to_string());
        let a = db.added_mass_at(omega, i).map_err(err)?;
        let b = db.damping_at(omega, i).map_err(err)?;
        let c = db.hydrostatic.unwrap_or([[0.0; 6]; 6]);
        let x = db
            .excitation_at(omega, self.settings.heading, i)
            .map_err(err)?;
        let m = self.rigid_mass_matrix();
        let idx = [2usize, 4];
        let z = |r: usize, s: usize| {
            let (p, q) = (idx[r], idx[s]);
            C64::new(
                -omega * omega * (m[r][s] + a[p][q]) + c[p][q],
                omega * b[p][q],
            )
        };
        let (z11, z12, z21, z22) = (z(0, 0), z(0, 1), z(1, 0), z(1, 1));
        let det = z11 * z22 - z12 * z21;
        let (f3, f5) = (x[2], x[4]);
        Ok(((f3 * z22 - z12 * f5) / det, (z11 * f5 - z21 * f3) / det))
    }

    /// Rigid-body surge-heave-pitch RAO [surge, heave, pitch] from the database at omega with the hull's own
    /// mass matrix ([`Self::rigid_mass_matrix3`]).
    pub fn database_rao3(&self, omega: f64) -> Result<[C64; 3]> {
        let db = &self.database;
        let i = Interpolation::default();
        let err = |e: shipcargo_hydro::HydroError| VesselError::input("omega", e.to_string());
        let a = db.added_mass_at(omega, i).map_err(err)?;
        let b = db.damping_at(omega, i).map_err(err)?;
        let c = db.hydrostatic.unwrap_or([[0.0; 6]; 6]);
        let x = db
            .excitation_at(omega, self.settings.heading, i)
            .map_err(err)?;
        let m = self.rigid_mass_matrix3();
        let idx = surge::SURGE_HEAVE_PITCH;
        let z = std::array::from_fn(|r| {
            std::array::from_fn(|s| {
                let (p, q) = (idx[r], idx[s]);
                C64::new(
                    -omega * omega * (m[r][s] + a[p][q]) + c[p][q],
                    omega * b[p][q],
                )
            })
        });
        surge::solve3(z, idx.map(|d| x[d])).ok_or_else(|| {
            VesselError::solve(
                format!("database rigid-body RAO at {omega} rad/s"),
                "singular surge-heave-pitch system",
            )
        })
    }

    /// Hull RAO at each omega (one factorisation per frequency).
    pub fn rao(&self, omegas: &[f64]) -> Result<Vec<RaoPoint>> {
        let solver = LinearSolver::new(&self.linear, &self.fixed)
            .map_err(|e| VesselError::solve("hull linear part", e))?;
        let b = &self.assembly.dofs.beams[self.hull];
        let ref_node = self.hull_node_at(self.settings.origin);
        let mid_node = self.hull_node_at(0.5 * b.length);
        let w_ref = self.assembly.dofs.index(self.hull, ref_node, Dof::W);
        let t_ref = self.assembly.dofs.index(self.hull, ref_node, Dof::Theta);
        let u_ref = self.assembly.dofs.index(self.hull, ref_node, Dof::U);
        let za = self.axis_height();
        omegas
            .iter()
            .map(|&w| {
                let load = self.wave_load(w)?;
                let q = self.solve_harmonic(&solver, 1, w, &load.nodal)?;
                let (_, m) = self.moment_along(&q);
                let (ds, dh, dp) = if self.surge.is_some() {
                    let [s, h, p] = self.database_rao3(w)?;
                    (s, h, p)
                } else {
                    let (h, p) = self.database_rao(w)?;
                    (C64::new(0.0, 0.0), h, p)
                };
                Ok(RaoPoint {
                    omega: w,
                    heave: q[w_ref],
                    pitch: pitch_from_theta(q[t_ref]),
                    midship_moment: m[mid_node],
                    database_heave: dh,
                    database_pitch: dp,
                    // the reference point sits z_a below the axis: u - (-z_a) theta
                    surge: q[u_ref] + za * q[t_ref],
                    database_surge: ds,
                })
            })
            .collect()
    }

    /// An assembly whose mass matrix carries the added mass at frequency s (None: dry).
    fn assembly_with_added_mass(&self, s: Option<f64>) -> Assembly {
        let mut asm = self.assembly.clone();
        if let Some(s) = s {
            let a = self.linear.added_mass_values(s);
            let mut trip = Vec::new();
            for_each_entry(&asm.mass, |i, j, v| {
                trip.push(faer::sparse::Triplet::new(i, j, v))
            });
            // A free surge's couplings carry the database's A13/A31, A15/A51 pairs, which differ by the
            // panel code's discretisation; the symmetric eigensolver takes their mean.
            let sym = self.surge.is_some();
            for (i, j, p) in self.index.entries() {
                let v = match (sym, self.index.get(j, i)) {
                    (true, Some(q)) => 0.5 * (a[p] + a[q]),
                    _ => a[p],
                };
                if v != 0.0 {
                    trip.push(faer::sparse::Triplet::new(i, j, v));
                }
            }
            asm.mass = shipcargo_beam::assembly::sparse_from_triplets(asm.dofs.len(), &trip);
        }
        asm
    }

    /// The lowest `n` modes of the floating hull (surge restrained, hydrostatic restoring included).
    pub fn modes(&self, n: usize, kind: ModeKind) -> Result<Vec<VesselMode>> {
        if n == 0 {
            return Err(VesselError::input("modes", "must be at least 1"));
        }
        let solve = |s: Option<f64>, count: usize| {
            self.assembly_with_added_mass(s)
                .modal_with(ModalOptions::new(count))
                .map_err(|e| VesselError::solve("vessel modes", e))
        };
        let wrap = |i: usize, m: &shipcargo_beam::Mode, it: usize, ok: bool| VesselMode {
            index: i + 1,
            omega: m.omega,
            frequency_hz: m.omega / std::f64::consts::TAU,
            iterations: it,
            converged: ok,
            shape: m.shape.clone(),
        };
        match kind {
            ModeKind::Dry => Ok(solve(None, n)?
                .modes
                .iter()
                .enumerate()
                .map(|(i, m)| wrap(i, m, 0, true))
                .collect()),
            ModeKind::Frozen(w) => {
                self.check_omega(w)?;
                Ok(solve(Some(w), n)?
                    .modes
                    .iter()
                    .enumerate()
                    .map(|(i, m)| wrap(i, m, 0, true))
                    .collect())
            }
            ModeKind::SelfConsistent => {
                let dry = solve(None, n)?;
                let mut out = Vec::with_capacity(n);
                for (i, start) in dry.modes.iter().enumerate() {
                    // Fixed point omega <- omega_i(A(omega)), relaxed after a few iterations in case A(omega)
                    // varies fast enough to make the plain iteration oscillate.
                    let mut w = start.omega.max(1e-6);
                    let mut last = None;
                    let mut converged = false;
                    let mut it = 0;
                    while it < 60 {
                        it += 1;
                        let sol = solve(Some(w), i + 1)?;
                        let m = sol.modes[i].clone();
                        let relax = if it > 10 { 0.5 } else { 1.0 };
                        let next = w + relax * (m.omega - w);
                        let done = (m.omega - w).abs() <= 1e-9 * w.max(1e-9);
                        last = Some(m);
                        w = next.max(1e-6);
                        if done {
                            converged = true;
                            break;
                        }
                    }
                    let m = last.expect("at least one iteration");
                    out.push(wrap(i, &m, it, converged));
                }
                out.sort_by(|a, b| a.omega.total_cmp(&b.omega));
                for (i, m) in out.iter_mut().enumerate() {
                    m.index = i + 1;
                }
                Ok(out)
            }
        }
    }

    /// Still-water equilibrium at the table draught: weight against buoyancy on the hydrostatic foundation.
    pub fn still_water(&self) -> Result<StillWater> {
        let sol = self
            .assembly
            .solve_static()
            .map_err(|e| VesselError::solve("still water", e))?;
        let nodes = self.hull_nodes();
        let mut moment = vec![0.0; nodes.len()];
        let mut shear = vec![0.0; nodes.len()];
        for (k, &e) in self.hull_elements.iter().enumerate() {
            let f = &sol.internal_forces[e];
            if k == 0 {
                moment[0] = f.moment[0];
                shear[0] = f.shear[0];
            }
            moment[k + 1] = f.moment[1];
            shear[k + 1] = f.shear[1];
        }
        let ref_node = self.hull_node_at(self.settings.origin);
        let (w_ref, t_ref, _) = nodes[ref_node];
        // Weight and buoyancy as the heave components of the load vector's two parts.
        let r = self.rigid_modes();
        let total: f64 = self
            .assembly
            .load
            .iter()
            .zip(&r[0])
            .map(|(f, x)| f * x)
            .sum();
        // rho g int S dx, computed once with the loading condition
        let buoyancy = self.loading.buoyancy_n;
        Ok(StillWater {
            x: nodes.iter().map(|n| n.2).collect(),
            deflection: nodes.iter().map(|n| sol.displacement[n.0]).collect(),
            moment,
            shear,
            heave: sol.displacement[w_ref],
            pitch: pitch_from_theta(sol.displacement[t_ref]),
            // the loading condition counts every beam placed on the hull (cargo included); the load vector's
            // projection on the hull's rigid heave alone would miss the cargo's weight
            weight: if self.loading.weight_n.is_finite() {
                self.loading.weight_n
            } else {
                buoyancy - total
            },
            buoyancy,
            loading: self.loading.clone(),
        })
    }
}

/// The released surge of a built hull: the database's (surge, heave, pitch) blocks at the radiation grid and
/// its limits, the shape S(x) / int S dx of the surge radiation, and the harmonic-0 hold
/// k_s = (m + A11(w_1)) w_h^2, m the hull's rigid surge mass, w_h = [`STATIC_HOLD_FREQUENCY`].
fn surge_model(
    db: &HydroDatabase,
    rad: &RadiationModel,
    st: &StationTable,
    asm: &Assembly,
    hull: usize,
    axis_height: f64,
    reference_dofs: [usize; 3],
) -> Result<SurgeModel> {
    let at = |w: f64, damping: bool| -> Result<Block3> {
        if let Some(i) = db.omega.iter().position(|&g| (g - w).abs() <= 1e-12 * w) {
            return Ok(surge::block(if damping {
                &db.damping[i]
            } else {
                &db.added_mass[i]
            }));
        }
        let m = if damping {
            db.damping_at(w, Interpolation::default())
        } else {
            db.added_mass_at(w, Interpolation::default())
        };
        m.map(|m| surge::block(&m)).map_err(|e| {
            VesselError::input(
                "vessel.surge",
                format!("surge radiation at the radiation grid's {w} rad/s: {e}"),
            )
        })
    };
    let added_mass = rad
        .omega
        .iter()
        .map(|&w| at(w, false))
        .collect::<Result<Vec<_>>>()?;
    let damping = rad
        .omega
        .iter()
        .map(|&w| at(w, true))
        .collect::<Result<Vec<_>>>()?;
    // A limit of the radiation model needs the surge terms' own limit; a database without it holds the
    // end frequency's surge terms (as the tail does for a missing limit).
    let infinite = rad.added_mass_infinite.as_ref().map(|_| {
        db.added_mass_infinite
            .as_ref()
            .map(surge::block)
            .unwrap_or_else(|| *added_mass.last().expect("grid"))
    });
    let zero = rad.added_mass_zero.as_ref().map(|_| {
        db.added_mass_zero
            .as_ref()
            .map(surge::block)
            .unwrap_or_else(|| added_mass[0])
    });
    let area = st.section_areas();
    let total = Distribution::linear(&st.x, &area).raw_moments()[0];
    if !(total > 0.0) {
        return Err(VesselError::input(
            "vessel.surge",
            "\"free\" needs a submerged volume (the station table's section areas integrate to zero)",
        ));
    }
    let shape = Distribution::linear(&st.x, &area.iter().map(|s| s / total).collect::<Vec<_>>());
    let m = shape.raw_moments();
    let b = &asm.dofs.beams[hull];
    let u: std::collections::HashSet<usize> = (0..b.x.len())
        .map(|i| asm.dofs.index(hull, i, Dof::U))
        .collect();
    let mut mass = 0.0;
    for_each_entry(&asm.mass, |i, j, m| {
        if u.contains(&i) && u.contains(&j) {
            mass += m;
        }
    });
    let a11 = added_mass.first().map_or(0.0, |a| a[0][0]);
    Ok(SurgeModel {
        axis_height,
        reference_dofs,
        added_mass,
        damping,
        added_mass_infinite: infinite,
        added_mass_zero: zero,
        shape,
        shape_moments: [m[1], m[2]],
        hold_stiffness: (mass + a11) * STATIC_HOLD_FREQUENCY * STATIC_HOLD_FREQUENCY,
    })
}

/// The hydrodynamic database and the radiation fits of a vessel depend only on the files and the options
/// named below, not on the cargo; a study builds the same vessel for hundreds of cases, and the fits are
/// most of a build. Keyed by the resolved paths with each file's size and modification time, so an edited
/// file is read again.
type HydroCacheEntry = (String, Arc<(HydroDatabase, RadiationModel)>);
static HYDRO_CACHE: Mutex<Vec<HydroCacheEntry>> = Mutex::new(Vec::new());
const HYDRO_CACHE_SIZE: usize = 8;

/// Size and modification time of a file, or of every file in a directory (CSV tables).
fn file_signature(path: &std::path::Path) -> Option<String> {
    let one = |p: &std::path::Path| -> Option<String> {
        let m = std::fs::metadata(p).ok()?;
        let t = m
            .modified()
            .ok()?
            .duration_since(std::time::UNIX_EPOCH)
            .ok()?
            .as_nanos();
        Some(format!("{}:{}:{t}", p.display(), m.len()))
    };
    let many = |dir: &std::path::Path, keep: &dyn Fn(&str) -> bool| -> Option<String> {
        let mut parts: Vec<String> = std::fs::read_dir(dir)
            .ok()?
            .flatten()
            .filter(|e| keep(&e.file_name().to_string_lossy()))
            .filter_map(|e| one(&e.path()))
            .collect();
        parts.sort();
        (!parts.is_empty()).then(|| parts.join(";"))
    };
    if path.is_dir() {
        many(path, &|_| true)
    } else if path.is_file() {
        one(path)
    } else {
        // a WAMIT file set named by its stem: stem.1, stem.3, stem.hst, ...
        let stem = format!("{}.", path.file_name()?.to_string_lossy());
        let dir = path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(std::path::Path::new("."));
        many(dir, &|n| n.starts_with(&stem))
    }
}

fn hydro_cache_key(vf: &VesselFile, scenario: &ScenarioText) -> Option<String> {
    let mut key = format!("{:?}|{:?}|{:?}|", vf.hydro_format, vf.radiation, vf.rho);
    key += &file_signature(&scenario.resolve(&vf.hydro))?;
    key += "|";
    key += &file_signature(&scenario.resolve(&vf.stations))?;
    if let Some(p) = &vf.sections {
        key += "|";
        key += &file_signature(&scenario.resolve(p))?;
    }
    Some(key)
}

fn hydro_cache_get(key: &str) -> Option<(HydroDatabase, RadiationModel)> {
    let c = HYDRO_CACHE.lock().unwrap_or_else(|e| e.into_inner());
    c.iter()
        .find(|(k, _)| k == key)
        .map(|(_, v)| (v.0.clone(), v.1.clone()))
}

fn hydro_cache_put(key: String, db: &HydroDatabase, r: &RadiationModel) {
    let mut c = HYDRO_CACHE.lock().unwrap_or_else(|e| e.into_inner());
    if c.iter().any(|(k, _)| *k == key) {
        return;
    }
    if c.len() >= HYDRO_CACHE_SIZE {
        c.remove(0);
    }
    c.push((key, Arc::new((db.clone(), r.clone()))));
}
