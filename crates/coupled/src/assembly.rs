//! The assembled scenario: hull and cargo beams in one linear part (two-way) or the cargo on imposed deck
//! bases (one-way, oneway.rs), the sea-fastening as linear springs plus nonlinear corrections, gravity,
//! buoyancy and pretension in the 0th harmonic, the wave load in the first (docs/coupled.md).
//!
//! The sea-fastening's linear terms (saddle contact spring with k_z, k_theta, dashpot, the saddle's own
//! node on its supports, lashings, stoppers, the surge hold) are written once, by [`sea_fastening`], between
//! [`Point`]s: a beam point (cargo or saddle node) and a deck point. The deck side then decides what a deck
//! point is: two-way the hull beam's point there (the terms become links of the beam model), one-way the
//! imposed base DOFs (the terms become entries of the cargo system). The contacts' laws and nonlinear
//! corrections are likewise written once ([`Contact`]), given the DOFs of either side.
//!
//! Every contact element (unilateral or regularised saddle, tension-only lashing) enters the linear part
//! closed, as its linear spring k; the nonlinear element carries only the difference f(u) - k u, which
//! vanishes while the contact is closed. The linear part of a cargo resting on unilateral saddles is then
//! regular at every harmonic (also k = 0), the linear response is the closed-contact response (the natural
//! start of Newton), and the linear variant is the same model without the corrections. With
//! u = W^T q - gap and f(u) = k max(u, 0): f(u) - k u = k max(-u, 0), i.e. an element with direction -W,
//! gap -gap and stiffness -k (the regularised law is odd in the same way: f_r(u) - k u = f_r(-u)).
//!
//! A saddle's `damping` c is part of its contact law: the dashpot c g' acts only while the saddle is closed,
//! f = (k u + c g') H(u) (regularised: c g' times the form's smooth step). It enters the linear part closed
//! too (a damper c), and the correction -(k u + c g') H(-u) is the element of stiffness -k and damping -c
//! along -W. The contact links (the saddle's vertical spring with its parallel k_z, lashings, stoppers)
//! are kept out of model-level Rayleigh damping: beta k on a closed link would be a dashpot that stays
//! active across an open contact and transmits tension. k_theta, the support springs of a saddle with its
//! own node and the surge link keep their Rayleigh share (they never open).

use crate::oneway::{Base, OneWaySystem, StopperBase};
use crate::scenario::{
    CargoFile, ContactLaw, FrictionLawFile, LashingLaw, Mode, SaddleFile, Scenario, ScenarioSource,
    ScenarioTables, StopperDirection,
};
use shipcargo_beam::{At, Dof, Model};
use shipcargo_hbm::{
    FrictionContact, FrictionElement, FrictionLaw, Law, NonlinearElement, Regularization,
};
use shipcargo_vessel::{Placement, ScenarioText, Vessel, VesselError, VesselFile};
use std::sync::Arc;

type Result<T> = std::result::Result<T, VesselError>;

fn input(field: impl Into<String>, m: impl Into<String>) -> VesselError {
    VesselError::input(field, m)
}

/// A contact between the cargo and the deck, as assembled: a saddle (vertical, compression positive), a
/// lashing (vertical, tension positive) or a stopper (axial, compression positive).
#[derive(Debug, Clone, PartialEq)]
pub struct Contact {
    pub name: String,
    /// Global DOFs of the cargo point and of the deck point: w for saddles and lashings, u for stoppers.
    pub cargo_w: usize,
    pub hull_w: usize,
    /// The contact coordinate g = sum c_i q_i: the approach of a saddle (w_hull - w_cargo) or a stopper (the
    /// relative axial motion of its contact points towards it), the stretch of a lashing (w_cargo - w_hull).
    pub terms: Vec<(usize, f64)>,
    /// Stiffness of the contact (all items of a `count` together), N/m.
    pub stiffness: f64,
    /// Linear spring in parallel (saddles' k_z), N/m, all items.
    pub parallel: f64,
    /// Dashpot of the contact (saddles' `damping`), N s/m, all items: acts only while the contact is
    /// closed (always in the linear variant and for a linear law).
    pub damping: f64,
    /// Offset of the contact coordinate: saddles and stoppers: the clearance; lashings: minus the
    /// pretension stretch.
    pub gap: f64,
    /// The law of the contact part (None: linear).
    pub law: Option<Law>,
    /// Index into the model's nonlinear elements (None in the linear variant or for linear laws).
    pub element: Option<usize>,
    /// Identical items carried together.
    pub count: u32,
    /// A saddle with a node of its own: `hull_w` is the node's w; this is the deck's w and the support
    /// stiffness (all items), whose compression w_deck - w_node is the saddle's deflection.
    pub support: Option<(usize, f64)>,
}

impl Contact {
    /// Contact coordinate g for DOF values `q(dof)` (positive = approach for saddles and stoppers, stretch
    /// for lashings).
    pub fn coordinate(&self, q: impl Fn(usize) -> f64) -> f64 {
        self.terms.iter().map(|&(i, c)| c * q(i)).sum()
    }

    /// Total force of all items (saddles and stoppers compression positive, lashings tension positive) at
    /// coordinate g and its rate `gdot`: the contact spring and its dashpot (both zero while open), plus
    /// the parallel spring.
    pub fn force(&self, g: f64, gdot: f64, linear: bool) -> f64 {
        let u = g - self.gap;
        let contact = match (&self.law, linear) {
            (Some(law), false) => law.eval(u, gdot).force,
            _ => self.stiffness * u + self.damping * gdot,
        };
        contact + self.parallel * g
    }

    /// The dashpot's share of [`Contact::force`] (all items): c gdot while closed, zero while open.
    pub fn damping_force(&self, g: f64, gdot: f64, linear: bool) -> f64 {
        if self.damping == 0.0 {
            return 0.0;
        }
        self.force(g, gdot, linear) - self.force(g, 0.0, linear)
    }

    /// Adds the closed spring's clearance term k gap along the coordinate to a static load (module
    /// documentation), and, unless `linear`, the nonlinear correction to `elements`.
    fn enter(
        &mut self,
        static_load: &mut [f64],
        elements: &mut Vec<NonlinearElement>,
        linear: bool,
    ) {
        for &(i, c) in &self.terms {
            static_load[i] += self.stiffness * self.gap * c;
        }
        if !linear {
            self.element = push_complement(elements, self, static_load.len());
        }
    }
}

/// The linear system behind a scenario.
pub enum ModelSystem {
    /// Hull and cargo in one linear part (the vessel crate's, with the cargo beams and springs in it).
    TwoWay(Arc<Vessel>),
    /// The cargo with its bases moved by the hull or by `[[deck_motion]]`.
    OneWay(Arc<OneWaySystem>),
}

/// An assembled scenario.
pub struct CoupledModel {
    pub tables: ScenarioTables,
    /// The file the scenario was read from (stored in the records).
    pub source: Option<ScenarioSource>,
    pub system: ModelSystem,
    pub saddles: Vec<Contact>,
    pub lashings: Vec<Contact>,
    pub stoppers: Vec<Contact>,
    /// The tilt of the static reactions that the linear part carries (cargo with stoppers only).
    pub tilt: Option<ReactionTilt>,
    pub elements: Vec<NonlinearElement>,
    /// The saddles' friction contacts (docs/coupled.md, "Friction"), in saddle order.
    pub friction: Vec<FrictionElement>,
    /// Per saddle, its entry in `friction` (None: frictionless, or the linear variant, where friction is
    /// the stuck shear spring of the linear part).
    pub saddle_friction: Vec<Option<usize>>,
    /// Static load (all DOFs of the system): gravity, buoyancy, pretension and the clearance terms of the
    /// closed springs.
    pub static_load: Vec<f64>,
    pub cargo: Vec<CargoFile>,
}

/// `count` identical items moving together: one beam with count times the section and mass.
pub(crate) fn scale_counts(model: &mut Model, t: &ScenarioTables) {
    for c in &t.cargo {
        if let Some(b) = model.beams.iter_mut().find(|b| b.name == c.beam) {
            let n = c.count as f64;
            for seg in &mut b.segments {
                let p = &mut seg.properties;
                p.section.area *= n;
                p.section.inertia *= n;
                p.section.shear_area = p.section.shear_area.map(|a| a * n);
                p.nonstructural_mass *= n;
            }
        }
    }
}

/// The law of a contact of stiffness `k` with a dashpot `c` that acts only while it is closed.
fn contact_law(law: ContactLaw, k: f64, c: f64, regularization: Option<f64>) -> Option<Law> {
    match (law, c != 0.0) {
        (ContactLaw::Linear, _) => None,
        (ContactLaw::Unilateral, false) => Some(Law::Unilateral { stiffness: k }),
        (ContactLaw::Unilateral, true) => Some(Law::DampedUnilateral {
            stiffness: k,
            damping: c,
        }),
        (ContactLaw::Regularized, false) => Some(Law::RegularizedUnilateral {
            stiffness: k,
            form: Regularization::Tanh,
            parameter: regularization.expect("checked"),
        }),
        (ContactLaw::Regularized, true) => Some(Law::DampedRegularizedUnilateral {
            stiffness: k,
            damping: c,
            form: Regularization::Tanh,
            parameter: regularization.expect("checked"),
        }),
    }
}

/// The contacts of the tables; `base(i, saddle)` gives the deck-side DOF of saddle/lashing i,
/// `cargo_w(beam, x)` the cargo's w DOF. Adds the clearance and pretension terms to `static_load` and, unless
/// linear, the nonlinear corrections to `elements`.
fn contacts(
    t: &ScenarioTables,
    cargo_w: impl Fn(&str, f64) -> usize,
    base: impl Fn(usize, bool) -> usize,
    static_load: &mut [f64],
    elements: &mut Vec<NonlinearElement>,
) -> (Vec<Contact>, Vec<Contact>) {
    let count = |beam: &str| t.count_of(beam);
    let mut saddles = Vec::new();
    for (i, sd) in t.saddle.iter().enumerate() {
        let cnt = count(&sd.cargo);
        let k = cnt as f64 * sd.stiffness;
        let dashpot = cnt as f64 * sd.damping.unwrap_or(0.0);
        let (cw, hw) = (cargo_w(&sd.cargo, sd.at), base(i, true));
        let mut c = Contact {
            name: sd.name.clone(),
            cargo_w: cw,
            hull_w: hw,
            terms: vec![(hw, 1.0), (cw, -1.0)],
            stiffness: k,
            parallel: cnt as f64 * sd.linear_stiffness.unwrap_or(0.0),
            damping: dashpot,
            gap: sd.gap,
            law: contact_law(sd.law, k, dashpot, sd.regularization),
            element: None,
            count: cnt,
            support: None,
        };
        c.enter(static_load, elements, t.linear);
        saddles.push(c);
    }
    let mut lashings = Vec::new();
    for (i, l) in t.lashing.iter().enumerate() {
        let cnt = count(&l.cargo);
        let k = cnt as f64 * l.stiffness;
        let t0 = cnt as f64 * l.pretension;
        let (cw, hw) = (cargo_w(&l.cargo, l.at), base(i, false));
        // tension k (g + t0 / k): the pretension stretch is a negative gap, and its clearance term pulls
        // the cargo down and the deck up
        let mut c = Contact {
            name: l.name.clone(),
            cargo_w: cw,
            hull_w: hw,
            terms: vec![(cw, 1.0), (hw, -1.0)],
            stiffness: k,
            parallel: 0.0,
            damping: 0.0,
            gap: -t0 / k,
            law: match l.law {
                LashingLaw::Linear => None,
                LashingLaw::TensionOnly => Some(Law::Unilateral { stiffness: k }),
            },
            element: None,
            count: cnt,
            support: None,
        };
        c.enter(static_load, elements, t.linear);
        lashings.push(c);
    }
    (saddles, lashings)
}

/// The stoppers' contacts. `axial(i)` gives stopper i's cargo and deck u DOFs and the terms of its relative
/// axial motion delta = (cargo contact point) - (deck contact point), +x forward; an aft stopper closes as
/// delta falls, a forward one as it grows.
fn stopper_contacts(
    t: &ScenarioTables,
    cargo_length: impl Fn(&str) -> f64,
    axial: impl Fn(usize) -> (usize, usize, Vec<(usize, f64)>),
    static_load: &mut [f64],
    elements: &mut Vec<NonlinearElement>,
) -> Vec<Contact> {
    t.stopper
        .iter()
        .enumerate()
        .map(|(i, st)| {
            let cnt = t.count_of(&st.cargo);
            let k = cnt as f64 * st.stiffness;
            let (cu, du, delta) = axial(i);
            let sign = match st.direction_on(cargo_length(&st.cargo)) {
                StopperDirection::Aft => -1.0,
                StopperDirection::Forward => 1.0,
            };
            let mut c = Contact {
                name: st.name.clone(),
                cargo_w: cu,
                hull_w: du,
                terms: delta.iter().map(|&(j, v)| (j, sign * v)).collect(),
                stiffness: k,
                parallel: 0.0,
                damping: 0.0,
                gap: st.gap,
                law: contact_law(st.law, k, 0.0, st.regularization),
                element: None,
                count: cnt,
                support: None,
            };
            c.enter(static_load, elements, t.linear);
            c
        })
        .collect()
}

/// The tilt of the cargo's normal reactions on a rotating deck (docs/coupled.md, "Stoppers"): a saddle
/// pressing with N0 on a deck rotated by theta_d pushes the cargo by -N0 theta_d along x and the deck by
/// +N0 theta_d (a lashing pulling with T0 the reverse), the inertial-frame form of the g sin(theta) a cargo
/// feels in the ship's frame. Linear about the static forces: stiffness entries K[u, theta_d].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ReactionTilt {
    /// Static force of each saddle (all items, compression positive); 0 for cargo without stoppers.
    pub saddles: Vec<f64>,
    /// Static tension of each lashing (all items); 0 for cargo without stoppers.
    pub lashings: Vec<f64>,
}

impl ReactionTilt {
    /// Stiffness entries (row, col, value): `cargo_u(i, saddle)` / `deck_u(i, saddle)` the u DOFs where
    /// saddle or lashing i acts on the cargo and on the deck (None: not a DOF of the system),
    /// `deck_theta(i, saddle)` the deck rotation there.
    fn entries(
        &self,
        cargo_u: impl Fn(usize, bool) -> usize,
        deck_u: impl Fn(usize, bool) -> Option<usize>,
        deck_theta: impl Fn(usize, bool) -> usize,
    ) -> Vec<(usize, usize, f64)> {
        let mut out = Vec::new();
        for (saddle, forces, sign) in [(true, &self.saddles, 1.0), (false, &self.lashings, -1.0)] {
            for (i, &f) in forces.iter().enumerate().filter(|(_, f)| **f != 0.0) {
                let th = deck_theta(i, saddle);
                out.push((cargo_u(i, saddle), th, sign * f));
                if let Some(du) = deck_u(i, saddle) {
                    out.push((du, th, -sign * f));
                }
            }
        }
        out
    }
}

/// Where a sea-fastening term attaches: a beam point (the cargo, or a saddle's own node) or the deck side,
/// which is the hull beam's DOFs in the two-way model and the imposed base DOFs in the one-way model.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Point {
    /// A point of a beam of the model: a cargo beam, or a saddle's own node (`saddle NAME`, x = 0).
    Beam(At),
    /// The deck under saddle or lashing `base` (saddles first, then lashings), at `hull_x` on the hull beam.
    Deck { base: usize, hull_x: f64 },
    /// The deck contact point of stopper `stopper`, at `hull_x` on the hull beam and `hull_z` above its axis.
    StopperDeck {
        stopper: usize,
        hull_x: f64,
        hull_z: f64,
    },
}

/// A linear term of the sea-fastening (module documentation), written once for both deck sides.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Term {
    /// Spring `k` on `dof` between `a` (deck side) and `b`; `contact`: a link that opens, kept out of
    /// Rayleigh damping.
    Spring {
        name: String,
        a: Point,
        b: Point,
        dof: Dof,
        k: f64,
        contact: bool,
    },
    /// Dashpot `c` on w between `a` and `b` (the saddle's contact dashpot, closed like its spring).
    Damper {
        name: String,
        a: Point,
        b: Point,
        c: f64,
    },
    /// Axial link k delta^2 / 2 between the deck contact point `deck` and the cargo point `cargo`, `cargo_z`
    /// above the cargo's axis (the stopper closed, whichever way it stops).
    AxialLink {
        name: String,
        deck: Point,
        cargo: Point,
        cargo_z: f64,
        k: f64,
    },
    /// The friction of a saddle on the relative axial motion delta of its contact points (`hull_z` above the
    /// hull's axis, `cargo_z` above the cargo's): its stick spring `k` as an axial link in the linear part;
    /// unless the variant is linear (every contact stuck), the engine's friction contact adds the
    /// correction that limits the force to mu times the saddle's normal force.
    Friction {
        name: String,
        saddle: usize,
        deck: Point,
        hull_z: f64,
        cargo: Point,
        cargo_z: f64,
        k: f64,
        stuck: bool,
    },
    /// The surge of a cargo without stoppers, held to the deck at its first saddle (friction is not
    /// modelled; without the tilt of the reactions, which only cargo with stoppers carries, the axial DOFs
    /// carry no load in head seas on a straight beam): two-way a spring `k` on u, one-way the cargo's u
    /// held (its bases have no axial motion).
    Surge {
        name: String,
        deck: Point,
        cargo: Point,
        k: f64,
    },
}

/// The linear sea-fastening of the tables: per saddle its own node's support springs, the contact spring
/// closed with the parallel k_z, k_theta, the contact's dashpot and the surge hold; the lashings' springs;
/// the stoppers' axial links. Stiffness and damping are of all items of a `count`.
pub(crate) fn sea_fastening(t: &ScenarioTables) -> Vec<Term> {
    let mut out = Vec::new();
    for (i, sd) in t.saddle.iter().enumerate() {
        let n = t.count_of(&sd.cargo) as f64;
        let deck = Point::Deck {
            base: i,
            hull_x: t.position_of(&sd.cargo) + sd.at,
        };
        let cargo = Point::Beam(At::new(&sd.cargo, sd.at));
        // The saddle's own node (thesis fig. 5.6) between the deck and the cargo, on its support springs;
        // the deck side of the contact is then the node (its rotation, if it has rotary inertia).
        let (side_w, side_th) = if sd.has_node() {
            let node = Point::Beam(At::new(sd.node_name(), 0.0));
            out.push(Term::Spring {
                name: format!("{} support", sd.name),
                a: deck.clone(),
                b: node.clone(),
                dof: Dof::W,
                k: n * sd.support_stiffness.expect("validated"),
                contact: false,
            });
            match (sd.rotary_inertia, sd.support_rotational_stiffness) {
                (Some(_), Some(kr)) => {
                    out.push(Term::Spring {
                        name: format!("{} support rotation", sd.name),
                        a: deck.clone(),
                        b: node.clone(),
                        dof: Dof::Theta,
                        k: n * kr,
                        contact: false,
                    });
                    (node.clone(), node)
                }
                _ => (node, deck.clone()),
            }
        } else {
            (deck.clone(), deck.clone())
        };
        out.push(Term::Spring {
            name: format!("{} contact", sd.name),
            a: side_w.clone(),
            b: cargo.clone(),
            dof: Dof::W,
            k: n * (sd.stiffness + sd.linear_stiffness.unwrap_or(0.0)),
            contact: true,
        });
        if let Some(kt) = sd.rotational_stiffness.filter(|&v| v > 0.0) {
            out.push(Term::Spring {
                name: format!("{} rotation", sd.name),
                a: side_th,
                b: cargo.clone(),
                dof: Dof::Theta,
                k: n * kt,
                contact: false,
            });
        }
        if let Some(d) = sd.damping.filter(|&v| v > 0.0) {
            out.push(Term::Damper {
                name: format!("{} damper", sd.name),
                a: side_w,
                b: cargo.clone(),
                c: n * d,
            });
        }
        if let Some(kt) = sd.tangential_stiffness.filter(|_| sd.has_friction()) {
            out.push(Term::Friction {
                name: format!("{} friction", sd.name),
                saddle: i,
                deck: deck.clone(),
                hull_z: sd.hull_z.expect("validated"),
                cargo: cargo.clone(),
                cargo_z: sd.cargo_z.expect("validated"),
                k: n * kt,
                stuck: t.linear,
            });
        }
        if i == first_saddle_of(&t.saddle, &sd.cargo) && !t.held_axially(&sd.cargo) {
            out.push(Term::Surge {
                name: format!("{} surge", sd.name),
                deck,
                cargo,
                k: n * sd.stiffness,
            });
        }
    }
    for (i, l) in t.lashing.iter().enumerate() {
        out.push(Term::Spring {
            name: format!("{} lashing", l.name),
            a: Point::Deck {
                base: t.saddle.len() + i,
                hull_x: l.hull_at,
            },
            b: Point::Beam(At::new(&l.cargo, l.at)),
            dof: Dof::W,
            k: t.count_of(&l.cargo) as f64 * l.stiffness,
            contact: true,
        });
    }
    for (i, st) in t.stopper.iter().enumerate() {
        out.push(Term::AxialLink {
            name: format!("{} stopper", st.name),
            deck: Point::StopperDeck {
                stopper: i,
                hull_x: t.position_of(&st.cargo) + st.at,
                hull_z: st.hull_z,
            },
            cargo: Point::Beam(At::new(&st.cargo, st.at)),
            cargo_z: st.cargo_z,
            k: t.count_of(&st.cargo) as f64 * st.stiffness,
        });
    }
    out
}

/// Adds the own nodes of the saddles with mass or rotary inertia (thesis fig. 5.6) to a beam model, with
/// their mass and rotary inertia (times the cargo's `count`). A node's u is held (the 2-D model carries no
/// axial load through the saddles), and so is its rotation when it has no rotary inertia (k_theta then acts
/// between deck and cargo directly). Its springs are [`sea_fastening`]'s.
fn add_saddle_nodes(model: &mut Model, t: &ScenarioTables) {
    for sd in t.saddle.iter().filter(|sd| sd.has_node()) {
        let items = t.count_of(&sd.cargo) as f64;
        let node = At::new(sd.node_name(), 0.0);
        model.add_node(sd.node_name());
        model.add_mass(
            node.clone(),
            items * sd.mass.unwrap_or(0.0),
            items * sd.rotary_inertia.unwrap_or(0.0),
        );
        model.add_prescribed(node.clone(), Dof::U, 0.0);
        if sd.rotary_inertia.is_none() {
            model.add_prescribed(node, Dof::Theta, 0.0);
        }
    }
}

/// The deck side of the two-way model: every deck point is the hull beam's point there.
fn on_hull(hull: &str, p: &Point) -> At {
    match p {
        Point::Beam(at) => at.clone(),
        Point::Deck { hull_x, .. } | Point::StopperDeck { hull_x, .. } => At::new(hull, *hull_x),
    }
}

/// Enters the sea-fastening terms into the two-way beam model (hull and cargo in one model).
fn enter_on_hull(model: &mut Model, hull: &str, terms: &[Term]) {
    for term in terms {
        match term {
            Term::Spring {
                name,
                a,
                b,
                dof,
                k,
                contact,
            } => {
                model.add_link_spring(name.clone(), on_hull(hull, a), on_hull(hull, b), *dof, *k);
                if *contact {
                    model.exclude_from_rayleigh(name);
                }
            }
            Term::Damper { name, a, b, c } => {
                model.add_damper(
                    name.clone(),
                    on_hull(hull, a),
                    Some(on_hull(hull, b)),
                    Dof::W,
                    *c,
                );
            }
            Term::AxialLink {
                name,
                deck,
                cargo,
                cargo_z,
                k,
            } => {
                let Point::StopperDeck { hull_z, .. } = deck else {
                    unreachable!("a stopper's deck point")
                };
                model.add_offset_axial_link(
                    name.clone(),
                    on_hull(hull, deck),
                    *hull_z,
                    on_hull(hull, cargo),
                    *cargo_z,
                    *k,
                );
                model.exclude_from_rayleigh(name);
            }
            Term::Friction {
                name,
                deck,
                hull_z,
                cargo,
                cargo_z,
                k,
                ..
            } => {
                model.add_offset_axial_link(
                    name.clone(),
                    on_hull(hull, deck),
                    *hull_z,
                    on_hull(hull, cargo),
                    *cargo_z,
                    *k,
                );
                model.exclude_from_rayleigh(name);
            }
            Term::Surge {
                name,
                deck,
                cargo,
                k,
            } => {
                model.add_link_spring(
                    name.clone(),
                    on_hull(hull, deck),
                    on_hull(hull, cargo),
                    Dof::U,
                    *k,
                );
            }
        }
    }
}

/// The deck side of the one-way model: the cargo system's DOFs and the imposed base DOFs.
struct OnBases<'a> {
    cargo: &'a shipcargo_beam::Assembly,
    bases: &'a [Base],
    stopper_bases: &'a [StopperBase],
}

impl OnBases<'_> {
    fn dof(&self, p: &Point, dof: Dof) -> usize {
        match p {
            Point::Beam(at) => self
                .cargo
                .dofs
                .dof_at(&at.beam, at.at, dof)
                .expect("mesh point"),
            Point::Deck { base, .. } => match dof {
                Dof::W => self.bases[*base].w,
                Dof::Theta => self.bases[*base].theta.expect("a rotating base"),
                Dof::U => unreachable!("the bases of saddles and lashings move vertically"),
            },
            Point::StopperDeck { stopper, .. } => self.stopper_bases[*stopper].u,
        }
    }

    /// The springs (a, b, stiffness, damping) and the stoppers' links (terms of the relative axial motion
    /// delta = cargo contact point - deck contact point, stiffness) of the terms. The deck contact point's
    /// height enters the base's imposed motion (u - z theta of the hull there).
    #[allow(clippy::type_complexity)]
    fn enter(
        &self,
        terms: &[Term],
    ) -> (Vec<(usize, usize, f64, f64)>, Vec<(Vec<(usize, f64)>, f64)>) {
        let (mut springs, mut links) = (Vec::new(), Vec::new());
        for term in terms {
            match term {
                Term::Spring { a, b, dof, k, .. } => {
                    springs.push((self.dof(b, *dof), self.dof(a, *dof), *k, 0.0))
                }
                Term::Damper { a, b, c, .. } => {
                    springs.push((self.dof(b, Dof::W), self.dof(a, Dof::W), 0.0, *c))
                }
                Term::AxialLink {
                    deck,
                    cargo,
                    cargo_z,
                    k,
                    ..
                } => links.push((
                    vec![
                        (self.dof(cargo, Dof::U), 1.0),
                        (self.dof(cargo, Dof::Theta), -cargo_z),
                        (self.dof(deck, Dof::U), -1.0),
                    ],
                    *k,
                )),
                // held in the cargo model (`cargo_model`)
                Term::Surge { .. } => {}
                // the one-way model has no axial deck motion under saddles (validated)
                Term::Friction { .. } => {}
            }
        }
        (springs, links)
    }
}

/// The vessel of a scenario: with `[[cargo]]`, the loaded ship of the two-way model (the hull with the cargo
/// on its saddles, closed: every contact linear), so that its loading condition and still water count the
/// cargo (docs/vessel.md, "Loading condition"); without cargo, the hull of `[vessel]` alone.
pub fn vessel_of(sc: &Scenario) -> Result<Arc<Vessel>> {
    if sc.tables.cargo.is_empty() {
        return Ok(Arc::new(Vessel::from_scenario(&sc.text)?));
    }
    let loaded = sc.clone().with_overrides(Some(Mode::TwoWay), Some(true));
    match CoupledModel::assemble(&loaded)?.system {
        ModelSystem::TwoWay(v) => Ok(v),
        ModelSystem::OneWay(_) => unreachable!("assembled two-way"),
    }
}

impl CoupledModel {
    /// Builds the scenario of a file.
    pub fn from_path(path: &std::path::Path) -> Result<Self> {
        Self::assemble(&Scenario::from_path(path)?)
    }

    /// Builds the scenario of a file with the file's `mode` and `linear` overridden where given.
    pub fn from_path_with(
        path: &std::path::Path,
        mode: Option<Mode>,
        linear: Option<bool>,
    ) -> Result<Self> {
        Self::assemble(&Scenario::from_path(path)?.with_overrides(mode, linear))
    }

    /// Builds the scenario of a parsed file.
    pub fn from_scenario(s: &ScenarioText) -> Result<Self> {
        Self::assemble(&Scenario::from_text(s.clone())?)
    }

    /// Validates and assembles a scenario. A cargo with stoppers also carries the tilt of its static
    /// reactions, linear about the static forces: a static solve of the assembly without the tilt gives
    /// them, and the tilt's stiffness is added to that assembly's linear part. The tilt acts on the axial
    /// DOFs, which move the vertical static state it is taken from only through the stoppers' lever arms,
    /// by a second-order amount (docs/coupled.md section 11).
    pub fn assemble(sc: &Scenario) -> Result<Self> {
        sc.validate()?;
        let vf = sc.vessel()?;
        let mut model = match sc.tables.mode {
            Mode::TwoWay => Self::two_way(sc, vf.expect("validated"))?,
            Mode::OneWay => Self::one_way(sc, vf)?,
        };
        if !(sc.tables.cargo.iter()).any(|c| sc.tables.held_axially(&c.beam)) {
            return Ok(model);
        }
        let stat = crate::run::static_coefficients(&model, model.reference_omega())?;
        let t = &sc.tables;
        let linear = model.is_linear();
        let total = |c: &Contact, of_stopper_cargo: bool| {
            if of_stopper_cargo {
                c.force(c.coordinate(|i| stat[i]), 0.0, linear)
            } else {
                0.0
            }
        };
        let tilt = ReactionTilt {
            saddles: (model.saddles.iter().zip(&t.saddle))
                .map(|(c, sd)| total(c, t.held_axially(&sd.cargo)))
                .collect(),
            lashings: (model.lashings.iter().zip(&t.lashing))
                .map(|(c, l)| total(c, t.held_axially(&l.cargo)))
                .collect(),
        };
        match model.system {
            ModelSystem::TwoWay(vessel) => {
                let mut vessel = Arc::try_unwrap(vessel).ok().expect("a fresh assembly");
                let entries = {
                    let position_of = |beam: &str| t.position_of(beam);
                    let hull = vessel.hull_name.as_str();
                    let at = |beam: &str, x: f64, d: Dof| {
                        (vessel.assembly.dofs)
                            .dof_at(beam, x, d)
                            .expect("mesh point")
                    };
                    let hull_x = |i: usize, saddle: bool| {
                        if saddle {
                            position_of(&t.saddle[i].cargo) + t.saddle[i].at
                        } else {
                            t.lashing[i].hull_at
                        }
                    };
                    tilt.entries(
                        |i, sd| {
                            if sd {
                                at(&t.saddle[i].cargo, t.saddle[i].at, Dof::U)
                            } else {
                                at(&t.lashing[i].cargo, t.lashing[i].at, Dof::U)
                            }
                        },
                        |i, sd| Some(at(hull, hull_x(i, sd), Dof::U)),
                        |i, sd| at(hull, hull_x(i, sd), Dof::Theta),
                    )
                };
                vessel.add_stiffness(&entries);
                model.system = ModelSystem::TwoWay(Arc::new(vessel));
                model.tilt = Some(tilt);
                Ok(model)
            }
            ModelSystem::OneWay(sys) => {
                let sys = Arc::try_unwrap(sys).ok().expect("a fresh assembly");
                let entries = {
                    let u_at = |beam: &str, x: f64| {
                        (sys.cargo_assembly.dofs)
                            .dof_at(beam, x, Dof::U)
                            .expect("mesh point")
                    };
                    let ns = t.saddle.len();
                    let base = |i: usize, saddle: bool| &sys.bases[if saddle { i } else { ns + i }];
                    tilt.entries(
                        |i, sd| {
                            if sd {
                                u_at(&t.saddle[i].cargo, t.saddle[i].at)
                            } else {
                                u_at(&t.lashing[i].cargo, t.lashing[i].at)
                            }
                        },
                        |_, _| None,
                        |i, sd| {
                            base(i, sd)
                                .theta
                                .expect("a rotating base for cargo with stoppers")
                        },
                    )
                };
                model.system = ModelSystem::OneWay(Arc::new(sys.with_stiffness(&entries)?));
                model.tilt = Some(tilt);
                Ok(model)
            }
        }
    }

    /// The vessel: the coupled system's own (two-way) or the one that moves the bases (one-way).
    pub fn vessel(&self) -> Option<&Vessel> {
        match &self.system {
            ModelSystem::TwoWay(v) => Some(v),
            ModelSystem::OneWay(o) => o.vessel.as_ref(),
        }
    }

    /// The assembly that holds the cargo beams (with DOF numbers of the system).
    pub fn cargo_assembly(&self) -> &shipcargo_beam::Assembly {
        match &self.system {
            ModelSystem::TwoWay(v) => &v.assembly,
            ModelSystem::OneWay(o) => &o.cargo_assembly,
        }
    }

    /// Remarks of the vessel build.
    pub fn notes(&self) -> Vec<String> {
        self.vessel().map(|v| v.notes.clone()).unwrap_or_default()
    }

    /// Whether every contact is linear (the linear variant, or no nonlinear contact at all): the response
    /// is then one linear solve per harmonic.
    pub fn is_linear(&self) -> bool {
        self.elements.is_empty() && self.friction.is_empty()
    }

    /// The names of DOFs 0..n of a solution vector ([`Self::dof_name`]).
    pub fn dof_names(&self, n: usize) -> Vec<String> {
        (0..n).map(|g| self.dof_name(g)).collect()
    }

    /// Name of global DOF `g` of the system: `beam:x:dof`, or `base NAME:w|theta` for a one-way base.
    pub fn dof_name(&self, g: usize) -> String {
        let dofs = &self.cargo_assembly().dofs;
        if let Some((b, node, d)) = dofs.describe(g) {
            return format!(
                "{}:{:.6}:{}",
                dofs.beams[b].name,
                dofs.beams[b].x[node],
                d.name()
            );
        }
        if let ModelSystem::OneWay(o) = &self.system {
            for b in &o.bases {
                if b.w == g {
                    return format!("base {}:w", b.name);
                }
                if b.theta == Some(g) {
                    return format!("base {}:theta", b.name);
                }
            }
        }
        format!("dof{g}")
    }

    /// A frequency to build the static problem at (the static state does not depend on it): the waves',
    /// else the start of an omega sweep, else 1 rad/s.
    pub(crate) fn reference_omega(&self) -> f64 {
        let t = &self.tables;
        t.waves.map(|w| w.omega).unwrap_or(match t.sweep {
            Some(sw) if sw.parameter == crate::scenario::SweepParameter::Omega => sw.from,
            _ => 1.0,
        })
    }

    fn two_way(sc: &Scenario, vf: VesselFile) -> Result<Self> {
        let s = &sc.text;
        let tables = sc.tables.clone();
        let hull_name = vf.hull_name();
        let t = &tables;
        let position_of = |beam: &str| t.position_of(beam);
        let terms = sea_fastening(t);
        let extend = |model: &mut Model| -> Result<()> {
            scale_counts(model, t);
            for sd in &t.saddle {
                model.add_mesh_point(At::new(&sd.cargo, sd.at));
                model.add_mesh_point(At::new(&hull_name, position_of(&sd.cargo) + sd.at));
            }
            for l in &t.lashing {
                model.add_mesh_point(At::new(&l.cargo, l.at));
                model.add_mesh_point(At::new(&hull_name, l.hull_at));
            }
            for st in &t.stopper {
                model.add_mesh_point(At::new(&st.cargo, st.at));
                model.add_mesh_point(At::new(&hull_name, position_of(&st.cargo) + st.at));
            }
            add_saddle_nodes(model, t);
            enter_on_hull(model, &hull_name, &terms);
            Ok(())
        };
        // Where the cargo beams and the saddles' own nodes lie on the hull, for the loading condition.
        let placements: Vec<Placement> = (t.cargo.iter())
            .map(|c| Placement {
                beam: c.beam.clone(),
                offset: c.position,
            })
            .chain(
                t.saddle
                    .iter()
                    .filter(|sd| sd.has_node())
                    .map(|sd| Placement {
                        beam: sd.node_name(),
                        offset: position_of(&sd.cargo) + sd.at,
                    }),
            )
            .collect();
        let vessel = Vessel::build_placed(s, vf, &placements, extend)?;
        let dofs = &vessel.assembly.dofs;
        let w_at = |beam: &str, x: f64| dofs.dof_at(beam, x, Dof::W).expect("mesh point");
        let mut static_load = vessel.assembly.load.clone();
        let mut elements = Vec::new();
        let deck_w = |sd: &SaddleFile| w_at(&vessel.hull_name, position_of(&sd.cargo) + sd.at);
        let base = |i: usize, saddle: bool| {
            if saddle {
                let sd = &t.saddle[i];
                if sd.has_node() {
                    w_at(&sd.node_name(), 0.0)
                } else {
                    deck_w(sd)
                }
            } else {
                w_at(&vessel.hull_name, t.lashing[i].hull_at)
            }
        };
        let (mut saddles, lashings) = contacts(t, w_at, base, &mut static_load, &mut elements);
        for (c, sd) in saddles.iter_mut().zip(&t.saddle) {
            if sd.has_node() {
                c.support = Some((
                    deck_w(sd),
                    c.count as f64 * sd.support_stiffness.expect("validated"),
                ));
            }
        }
        let at = |beam: &str, x: f64, d: Dof| dofs.dof_at(beam, x, d).expect("mesh point");
        let stoppers = stopper_contacts(
            t,
            |b| vessel.model.beam(b).map_or(0.0, |b| b.length),
            |i| {
                let st = &t.stopper[i];
                let hx = position_of(&st.cargo) + st.at;
                let (cu, hu) = (
                    at(&st.cargo, st.at, Dof::U),
                    at(&vessel.hull_name, hx, Dof::U),
                );
                let delta = vec![
                    (cu, 1.0),
                    (at(&st.cargo, st.at, Dof::Theta), -st.cargo_z),
                    (hu, -1.0),
                    (at(&vessel.hull_name, hx, Dof::Theta), st.hull_z),
                ];
                (cu, hu, delta)
            },
            &mut static_load,
            &mut elements,
        );
        let (friction, saddle_friction) =
            friction_elements(t, &terms, &saddles, static_load.len(), |p, d| {
                let a = on_hull(&vessel.hull_name, p);
                dofs.dof_at(&a.beam, a.at, d).expect("mesh point")
            });
        Ok(CoupledModel {
            cargo: tables.cargo.clone(),
            source: sc.source.clone(),
            system: ModelSystem::TwoWay(Arc::new(vessel)),
            tables,
            saddles,
            lashings,
            stoppers,
            tilt: None,
            elements,
            friction,
            saddle_friction,
            static_load,
        })
    }

    fn one_way(sc: &Scenario, vf: Option<VesselFile>) -> Result<Self> {
        let s = &sc.text;
        let tables = sc.tables.clone();
        let t = &tables;
        let hull_name = vf.as_ref().map(|v| v.hull_name());
        let model = sc.file_model()?;
        let terms = sea_fastening(t);
        let mut cm = crate::oneway::cargo_model(&model, t, hull_name.as_deref(), &terms);
        scale_counts(&mut cm, t);
        // saddles with mass: their nodes belong to the cargo system (free), between the imposed base and
        // the cargo (thesis fig. 5.6: the forced displacement at the bottom of the saddle)
        add_saddle_nodes(&mut cm, t);
        let cargo_asm = cm.assemble().map_err(|e| input("model", e.message))?;
        let nc = cargo_asm.dofs.len();
        let cdofs = cargo_asm.dofs.clone();
        let w_at = |beam: &str, x: f64| cdofs.dof_at(beam, x, Dof::W).expect("mesh point");
        let position_of = |beam: &str| t.position_of(beam);
        // Bases: a deck w DOF per saddle and lashing (and theta where it rotates), numbered after the
        // cargo's, then a deck u per stopper.
        let mut bases = Vec::new();
        let mut next = nc;
        let names = (t
            .saddle
            .iter()
            .map(|sd| (&sd.name, position_of(&sd.cargo) + sd.at)))
        .chain(t.lashing.iter().map(|l| (&l.name, l.hull_at)));
        for (i, (name, hull_x)) in names.enumerate() {
            let theta = t.base_rotates(i).then_some(next + 1);
            bases.push(Base {
                name: name.clone(),
                hull_x,
                w: next,
                theta,
            });
            next += 1 + theta.is_some() as usize;
        }
        let stopper_bases: Vec<StopperBase> = (t.stopper.iter().enumerate())
            .map(|(i, st)| StopperBase {
                name: st.name.clone(),
                hull_x: position_of(&st.cargo) + st.at,
                hull_z: st.hull_z,
                u: next + i,
            })
            .collect();
        let n = next + stopper_bases.len();
        let side = OnBases {
            cargo: &cargo_asm,
            bases: &bases,
            stopper_bases: &stopper_bases,
        };
        let (springs, stopper_links) = side.enter(&terms);
        let mut static_load = cargo_asm.load.clone();
        static_load.resize(n, 0.0);
        let mut elements = Vec::new();
        let ns = t.saddle.len();
        let base_of = |i: usize, saddle: bool| {
            if saddle {
                if t.saddle[i].has_node() {
                    w_at(&t.saddle[i].node_name(), 0.0)
                } else {
                    bases[i].w
                }
            } else {
                bases[ns + i].w
            }
        };
        let (mut saddles, lashings) = contacts(t, w_at, base_of, &mut static_load, &mut elements);
        for (i, (c, sd)) in saddles.iter_mut().zip(&t.saddle).enumerate() {
            if sd.has_node() {
                c.support = Some((
                    bases[i].w,
                    c.count as f64 * sd.support_stiffness.expect("validated"),
                ));
            }
        }
        let vessel = match vf {
            None => None,
            Some(vf) => {
                // The cargo's mass on the hull: at each saddle's deck point, the share its static reaction
                // on a rigid deck carries (contacts closed).
                let r = crate::oneway::rigid_deck_reactions(
                    &cargo_asm,
                    &saddles,
                    &stopper_links,
                    &cargo_asm.load,
                )?;
                let g = if model.gravity > 0.0 {
                    model.gravity
                } else {
                    9.81
                };
                let hull = hull_name.clone().expect("vessel");
                let masses: Vec<(f64, f64)> = t
                    .saddle
                    .iter()
                    .zip(&r)
                    .map(|(sd, f)| (position_of(&sd.cargo) + sd.at, f / g))
                    .collect();
                // deck points the hull must have a node at: lashing ends and stoppers
                let lash: Vec<f64> = (t.lashing.iter().map(|l| l.hull_at))
                    .chain(t.stopper.iter().map(|st| position_of(&st.cargo) + st.at))
                    .collect();
                let cargo_beams: Vec<String> = t.cargo.iter().map(|c| c.beam.clone()).collect();
                let v = Vessel::build(s, vf, |m: &mut Model| {
                    // The hull alone: the cargo beams are the one-way cargo model's.
                    crate::oneway::retain_beams(m, |b| !cargo_beams.iter().any(|c| c == b));
                    for &(x, mass) in &masses {
                        m.add_mass(At::new(&hull, x), mass.max(0.0), 0.0);
                    }
                    for &x in &lash {
                        m.add_mesh_point(At::new(&hull, x));
                    }
                    Ok(())
                })?;
                Some(v)
            }
        };
        let cargo_len = |b: &str| model.beam(b).map_or(0.0, |b| b.length);
        let stoppers = stopper_contacts(
            t,
            cargo_len,
            |i| {
                let delta = stopper_links[i].0.clone();
                (delta[0].0, stopper_bases[i].u, delta)
            },
            &mut static_load,
            &mut elements,
        );
        let mut extra = Vec::new();
        for (delta, k) in &stopper_links {
            extra.extend(crate::oneway::link_entries(delta, *k));
        }
        let sys = OneWaySystem::new(
            cargo_asm,
            bases,
            stopper_bases,
            &springs,
            &extra,
            vessel,
            t.deck_motion.clone(),
        )?;
        Ok(CoupledModel {
            cargo: tables.cargo.clone(),
            source: sc.source.clone(),
            system: ModelSystem::OneWay(Arc::new(sys)),
            tables,
            saddles,
            lashings,
            stoppers,
            tilt: None,
            elements,
            friction: Vec::new(),
            saddle_friction: vec![None; sc.tables.saddle.len()],
            static_load,
        })
    }
}

fn first_saddle_of(saddles: &[SaddleFile], cargo: &str) -> usize {
    saddles
        .iter()
        .position(|s| s.cargo == cargo)
        .unwrap_or(usize::MAX)
}

/// The engine's friction contacts of the saddles' friction terms (nonlinear model only; `n_dof` DOFs of the
/// linear part, free and imposed). The normal coordinate is the saddle's contact coordinate, whose force
/// the saddle's own contact carries (the friction contact reads it for its limit mu f_n only); the
/// tangential one is the relative axial motion of the contact points, delta = (u - z theta) of the cargo
/// minus that of the deck, whose stick spring the linear part holds (the element adds f_t - k_t delta).
/// `dof(point, dof)` numbers a point's DOF.
fn friction_elements(
    t: &ScenarioTables,
    terms: &[Term],
    saddles: &[Contact],
    n_dof: usize,
    dof: impl Fn(&Point, Dof) -> usize,
) -> (Vec<FrictionElement>, Vec<Option<usize>>) {
    let n = t.saddle.len();
    let (mut out, mut of_saddle) = (Vec::new(), vec![None; n]);
    for term in terms {
        let Term::Friction {
            saddle,
            deck,
            hull_z,
            cargo,
            cargo_z,
            k,
            stuck: false,
            ..
        } = term
        else {
            continue;
        };
        let (sd, c) = (&t.saddle[*saddle], &saddles[*saddle]);
        let delta = [
            (dof(cargo, Dof::U), 1.0),
            (dof(cargo, Dof::Theta), -cargo_z),
            (dof(deck, Dof::U), -1.0),
            (dof(deck, Dof::Theta), *hull_z),
        ];
        let dense = |entries: &[(usize, f64)]| {
            let mut v = vec![0.0; n_dof];
            for &(j, x) in entries {
                v[j] += x;
            }
            v
        };
        let mut el = FrictionElement::coulomb(
            FrictionContact {
                normal_stiffness: c.stiffness,
                tangential_stiffness: *k,
                friction: sd.friction.expect("a friction term"),
                gap: c.gap,
            },
            dense(&c.terms),
            dense(&delta),
        );
        el.applies_normal_force = false;
        el.stick_spring_in_linear_part = true;
        if sd.friction_law == FrictionLawFile::Regularized {
            el.law = FrictionLaw::Regularized {
                velocity_scale: sd.friction_velocity.expect("validated"),
            };
        }
        of_saddle[*saddle] = Some(out.len());
        out.push(el);
    }
    (out, of_saddle)
}

/// Adds the nonlinear correction f(u, u') - k u - c u' of a contact (module documentation); None for linear
/// laws.
fn push_complement(elements: &mut Vec<NonlinearElement>, c: &Contact, n: usize) -> Option<usize> {
    let law = match c.law.as_ref()? {
        Law::Unilateral { stiffness } => Law::Unilateral {
            stiffness: -stiffness,
        },
        Law::RegularizedUnilateral {
            stiffness,
            form,
            parameter,
        } => Law::RegularizedUnilateral {
            stiffness: -stiffness,
            form: *form,
            parameter: *parameter,
        },
        Law::DampedUnilateral { stiffness, damping } => Law::DampedUnilateral {
            stiffness: -stiffness,
            damping: -damping,
        },
        Law::DampedRegularizedUnilateral {
            stiffness,
            damping,
            form,
            parameter,
        } => Law::DampedRegularizedUnilateral {
            stiffness: -stiffness,
            damping: -damping,
            form: *form,
            parameter: *parameter,
        },
        _ => return None,
    };
    // The correction acts along -W with W^T q = g (a saddle: +1 on the cargo's w).
    let mut direction = vec![0.0; n];
    for &(i, c) in &c.terms {
        direction[i] -= c;
    }
    elements.push(NonlinearElement {
        law,
        direction,
        gap: -c.gap,
    });
    Some(elements.len() - 1)
}
