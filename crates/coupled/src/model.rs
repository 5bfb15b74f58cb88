//! The two-way coupled model: hull and cargo beams in one linear part, the sea-fastening as linear springs
//! plus nonlinear corrections, gravity, buoyancy and pretension in the 0th harmonic, the wave load in the
//! first (docs/coupled.md).
//!
//! Every contact element (unilateral or regularised saddle, tension-only lashing) enters the linear part
//! closed, as its linear spring k; the nonlinear element carries only the difference f(u) - k u, which
//! vanishes while the contact is closed. The linear part of a cargo resting on unilateral saddles is then
//! regular at every harmonic (also k = 0), the linear response is the closed-contact response (the natural
//! start of Newton), and the linear variant is the same model without the corrections. With
//! u = W^T q - gap and f(u) = k max(u, 0): f(u) - k u = k max(-u, 0), i.e. an element with direction -W,
//! gap -gap and stiffness -k (the regularised law is odd in the same way: f_r(u) - k u = f_r(-u)).

use crate::config::{CargoFile, LashingLaw, Mode, SaddleFile, SaddleLaw, ScenarioTables};
use shipcargo_beam::{At, Dof, Model};
use shipcargo_hbm::{Law, NonlinearElement, Regularization};
use shipcargo_vessel::{ScenarioText, Vessel, VesselError};

type Result<T> = std::result::Result<T, VesselError>;

fn input(field: impl Into<String>, m: impl Into<String>) -> VesselError {
    VesselError::input(field, m)
}

/// A contact pair between a cargo node and a hull node, as assembled.
#[derive(Debug, Clone, PartialEq)]
pub struct Contact {
    pub name: String,
    /// Global w DOFs of the cargo point and of the hull point.
    pub cargo_w: usize,
    pub hull_w: usize,
    /// Stiffness of the contact (all items of a `count` together), N/m.
    pub stiffness: f64,
    /// Linear spring in parallel (saddles' k_z), N/m, all items.
    pub parallel: f64,
    /// Offset of the contact coordinate: saddles: the clearance; lashings: minus the pretension stretch.
    pub gap: f64,
    /// The law of the contact part (None: linear).
    pub law: Option<Law>,
    /// Index into the model's nonlinear elements (None in the linear variant or for linear laws).
    pub element: Option<usize>,
    /// Identical items carried together.
    pub count: u32,
    /// Saddle (compression positive, g = w_hull - w_cargo) or lashing (tension positive, g = w_cargo - w_hull).
    pub saddle: bool,
}

impl Contact {
    /// Contact coordinate g at a displacement sample (positive = approach for saddles, stretch for lashings).
    pub fn coordinate(&self, w_cargo: f64, w_hull: f64) -> f64 {
        if self.saddle {
            w_hull - w_cargo
        } else {
            w_cargo - w_hull
        }
    }

    /// Total force of all items (saddles compression positive, lashings tension positive) at coordinate g.
    pub fn force(&self, g: f64, linear: bool) -> f64 {
        let u = g - self.gap;
        let contact = match (&self.law, linear) {
            (Some(law), false) => law.eval(u, 0.0).force,
            _ => self.stiffness * u,
        };
        contact + self.parallel * g
    }
}

/// The assembled two-way scenario.
pub struct CoupledModel {
    pub tables: ScenarioTables,
    pub vessel: Vessel,
    pub saddles: Vec<Contact>,
    pub lashings: Vec<Contact>,
    pub elements: Vec<NonlinearElement>,
    /// Static load (all DOFs): gravity, buoyancy, pretension and the clearance terms of the closed springs.
    pub static_load: Vec<f64>,
    pub cargo: Vec<CargoFile>,
}

fn positive(field: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(input(field, format!("{v} must be a positive number")))
    }
}

fn non_negative(field: &str, v: f64) -> Result<()> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(input(field, format!("{v} must be >= 0")))
    }
}

impl CoupledModel {
    /// Builds the scenario of a file.
    pub fn from_path(path: &std::path::Path) -> Result<Self> {
        let s = ScenarioText::from_path(path)?;
        Self::from_scenario(&s)
    }

    /// Builds the scenario of a file with the file's `mode` and `linear` overridden where given.
    pub fn from_path_with(
        path: &std::path::Path,
        mode: Option<Mode>,
        linear: Option<bool>,
    ) -> Result<Self> {
        let mut s = ScenarioText::from_path(path)?;
        if let Some(m) = mode {
            let v = match m {
                Mode::TwoWay => "two-way",
                Mode::OneWay => "one-way",
            };
            s.scenario
                .insert("mode".into(), toml::Value::String(v.into()));
        }
        if let Some(l) = linear {
            s.scenario.insert("linear".into(), toml::Value::Boolean(l));
        }
        Self::from_scenario(&s)
    }

    pub fn from_scenario(s: &ScenarioText) -> Result<Self> {
        let tables = ScenarioTables::from_scenario(s)?;
        let vf = s
            .vessel()?
            .ok_or_else(|| input("vessel", "the two-way model needs a [vessel] table"))?;
        if tables.mode == Mode::OneWay {
            return Err(input(
                "mode",
                "\"one-way\" is not available in this version; use \"two-way\"",
            ));
        }
        for (key, n) in [
            ("stopper", tables.stopper.len()),
            ("deck_motion", tables.deck_motion.len()),
        ] {
            if n > 0 {
                return Err(input(
                    key,
                    format!("[[{key}]] is not available in this version"),
                ));
            }
        }
        if tables.cargo.is_empty() {
            return Err(input("cargo", "the scenario has no [[cargo]]"));
        }
        let hull_name = vf
            .beam
            .clone()
            .or(vf.name.clone())
            .unwrap_or_else(|| "hull".into());
        let cargo = tables.cargo.clone();
        let saddles_in = tables.saddle.clone();
        let lashings_in = tables.lashing.clone();
        let count_of = |beam: &str| cargo.iter().find(|c| c.beam == beam).map(|c| c.count);
        let position_of = |beam: &str| cargo.iter().find(|c| c.beam == beam).map(|c| c.position);
        // Checks that need the model come inside `extend`, before assembly.
        let extend = |model: &mut Model| -> Result<()> {
            let hull_len = model.beam(&hull_name).map(|b| b.length).expect("hull");
            for (i, c) in cargo.iter().enumerate() {
                let f = format!("cargo[{i}]");
                if c.beam == hull_name {
                    return Err(input(
                        format!("{f}.beam"),
                        format!("'{}' is the hull", c.beam),
                    ));
                }
                if cargo[..i].iter().any(|o| o.beam == c.beam) {
                    return Err(input(
                        format!("{f}.beam"),
                        format!("'{}' is listed twice", c.beam),
                    ));
                }
                if c.count == 0 {
                    return Err(input(format!("{f}.count"), "must be at least 1"));
                }
                let b = model
                    .beams
                    .iter_mut()
                    .find(|b| b.name == c.beam)
                    .ok_or_else(|| {
                        input(
                            format!("{f}.beam"),
                            format!("'{}' is not a [[beam]] of the file", c.beam),
                        )
                    })?;
                if !(c.position.is_finite()
                    && c.position >= 0.0
                    && c.position + b.length <= hull_len + 1e-9)
                {
                    return Err(input(
                        format!("{f}.position"),
                        format!(
                            "{} m puts the cargo ({} m long) off the hull (0 to {hull_len} m)",
                            c.position, b.length
                        ),
                    ));
                }
                // `count` identical items moving together: one beam with count times the section.
                let n = c.count as f64;
                for seg in &mut b.segments {
                    let p = &mut seg.properties;
                    p.section.area *= n;
                    p.section.inertia *= n;
                    p.section.shear_area = p.section.shear_area.map(|a| a * n);
                    p.nonstructural_mass *= n;
                }
            }
            let mut names: Vec<&str> = Vec::new();
            for (i, sd) in saddles_in.iter().enumerate() {
                let f = format!("saddle '{}'", sd.name);
                if names.contains(&sd.name.as_str()) {
                    return Err(input(
                        format!("saddle[{i}].name"),
                        format!("'{}' is used twice", sd.name),
                    ));
                }
                names.push(&sd.name);
                check_saddle(sd, &f)?;
                let (n, pos) = match (count_of(&sd.cargo), position_of(&sd.cargo)) {
                    (Some(n), Some(p)) => (n as f64, p),
                    _ => {
                        return Err(input(
                            format!("{f}.cargo"),
                            format!("'{}' is not a [[cargo]] beam", sd.cargo),
                        ))
                    }
                };
                let len = model.beam(&sd.cargo).map(|b| b.length).unwrap_or(0.0);
                if !(sd.at >= 0.0 && sd.at <= len) {
                    return Err(input(
                        format!("{f}.at"),
                        format!("{} m is off cargo '{}' (0 to {len} m)", sd.at, sd.cargo),
                    ));
                }
                let (c, h) = (At::new(&sd.cargo, sd.at), At::new(&hull_name, pos + sd.at));
                model.add_mesh_point(c.clone());
                model.add_mesh_point(h.clone());
                // The contact spring closed (see the module documentation), the parallel k_z, k_theta.
                let k = n * sd.stiffness + n * sd.linear_stiffness.unwrap_or(0.0);
                model.add_link_spring(
                    format!("{} contact", sd.name),
                    h.clone(),
                    c.clone(),
                    Dof::W,
                    k,
                );
                if let Some(kt) = sd.rotational_stiffness.filter(|&v| v > 0.0) {
                    model.add_link_spring(
                        format!("{} rotation", sd.name),
                        h.clone(),
                        c.clone(),
                        Dof::Theta,
                        n * kt,
                    );
                }
                if let Some(d) = sd.damping.filter(|&v| v > 0.0) {
                    model.add_damper(
                        format!("{} damper", sd.name),
                        h.clone(),
                        Some(c.clone()),
                        Dof::W,
                        n * d,
                    );
                }
                if i == first_saddle_of(&saddles_in, &sd.cargo) {
                    // The cargo's surge: held to the deck at its first saddle (friction and stoppers are not
                    // modelled; the axial DOFs carry no load in head seas on a straight beam).
                    model.add_link_spring(
                        format!("{} surge", sd.name),
                        h,
                        c,
                        Dof::U,
                        n * sd.stiffness,
                    );
                }
            }
            for c in &cargo {
                if !saddles_in.iter().any(|s| s.cargo == c.beam) {
                    return Err(input(
                        "saddle",
                        format!("cargo '{}' has no [[saddle]]", c.beam),
                    ));
                }
            }
            for (i, l) in lashings_in.iter().enumerate() {
                let f = format!("lashing '{}'", l.name);
                if lashings_in[..i].iter().any(|o| o.name == l.name) {
                    return Err(input(
                        format!("lashing[{i}].name"),
                        format!("'{}' is used twice", l.name),
                    ));
                }
                positive(&format!("{f}.stiffness"), l.stiffness)?;
                non_negative(&format!("{f}.pretension"), l.pretension)?;
                let n = count_of(&l.cargo).ok_or_else(|| {
                    input(
                        format!("{f}.cargo"),
                        format!("'{}' is not a [[cargo]] beam", l.cargo),
                    )
                })? as f64;
                let len = model.beam(&l.cargo).map(|b| b.length).unwrap_or(0.0);
                if !(l.at >= 0.0 && l.at <= len) {
                    return Err(input(
                        format!("{f}.at"),
                        format!("{} m is off cargo '{}' (0 to {len} m)", l.at, l.cargo),
                    ));
                }
                if !(l.hull_at >= 0.0 && l.hull_at <= hull_len) {
                    return Err(input(
                        format!("{f}.hull_at"),
                        format!("{} m is off the hull (0 to {hull_len} m)", l.hull_at),
                    ));
                }
                let (c, h) = (At::new(&l.cargo, l.at), At::new(&hull_name, l.hull_at));
                model.add_mesh_point(c.clone());
                model.add_mesh_point(h.clone());
                model.add_link_spring(format!("{} lashing", l.name), h, c, Dof::W, n * l.stiffness);
            }
            Ok(())
        };
        let vessel = Vessel::build(s, vf, extend)?;
        let dofs = &vessel.assembly.dofs;
        let w_at = |beam: &str, x: f64| dofs.dof_at(beam, x, Dof::W).expect("mesh point");
        let n = dofs.len();
        let mut static_load = vessel.assembly.load.clone();
        let mut elements = Vec::new();
        let mut saddles = Vec::new();
        for sd in &tables.saddle {
            let c = tables
                .cargo
                .iter()
                .find(|c| c.beam == sd.cargo)
                .expect("checked");
            let cnt = c.count as f64;
            let k = cnt * sd.stiffness;
            let law = match sd.law {
                SaddleLaw::Linear => None,
                SaddleLaw::Unilateral => Some(Law::Unilateral { stiffness: k }),
                SaddleLaw::Regularized => Some(Law::RegularizedUnilateral {
                    stiffness: k,
                    form: Regularization::Tanh,
                    parameter: sd.regularization.expect("checked"),
                }),
            };
            let mut contact = Contact {
                name: sd.name.clone(),
                cargo_w: w_at(&sd.cargo, sd.at),
                hull_w: w_at(&vessel.hull_name, c.position + sd.at),
                stiffness: k,
                parallel: cnt * sd.linear_stiffness.unwrap_or(0.0),
                gap: sd.gap,
                law,
                element: None,
                count: c.count,
                saddle: true,
            };
            // The closed spring k (g - gap): its clearance term k gap along W is a static load.
            static_load[contact.hull_w] += k * sd.gap;
            static_load[contact.cargo_w] -= k * sd.gap;
            if !tables.linear {
                contact.element = push_complement(&mut elements, &contact, n);
            }
            saddles.push(contact);
        }
        let mut lashings = Vec::new();
        for l in &tables.lashing {
            let c = tables
                .cargo
                .iter()
                .find(|c| c.beam == l.cargo)
                .expect("checked");
            let cnt = c.count as f64;
            let k = cnt * l.stiffness;
            let t0 = cnt * l.pretension;
            let mut contact = Contact {
                name: l.name.clone(),
                cargo_w: w_at(&l.cargo, l.at),
                hull_w: w_at(&vessel.hull_name, l.hull_at),
                stiffness: k,
                parallel: 0.0,
                // tension k (g + t0 / k): the pretension stretch is a negative gap
                gap: -t0 / k,
                law: match l.law {
                    LashingLaw::Linear => None,
                    LashingLaw::TensionOnly => Some(Law::Unilateral { stiffness: k }),
                },
                element: None,
                count: c.count,
                saddle: false,
            };
            // Pretension pulls the cargo down and the deck up.
            static_load[contact.cargo_w] -= t0;
            static_load[contact.hull_w] += t0;
            if !tables.linear {
                contact.element = push_complement(&mut elements, &contact, n);
            }
            lashings.push(contact);
        }
        Ok(CoupledModel {
            cargo: tables.cargo.clone(),
            tables,
            vessel,
            saddles,
            lashings,
            elements,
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

fn check_saddle(sd: &SaddleFile, f: &str) -> Result<()> {
    positive(&format!("{f}.stiffness"), sd.stiffness)?;
    if !sd.gap.is_finite() {
        return Err(input(
            format!("{f}.gap"),
            format!("{} is not finite", sd.gap),
        ));
    }
    for (k, v) in [
        ("linear_stiffness", sd.linear_stiffness),
        ("rotational_stiffness", sd.rotational_stiffness),
        ("damping", sd.damping),
    ] {
        if let Some(v) = v {
            non_negative(&format!("{f}.{k}"), v)?;
        }
    }
    if sd.law == SaddleLaw::Regularized {
        match sd.regularization {
            Some(p) => positive(&format!("{f}.regularization"), p)?,
            None => {
                return Err(input(
                    format!("{f}.regularization"),
                    "law = \"regularized\" needs regularization (1/m, e.g. 1000)",
                ))
            }
        }
    }
    for (k, v) in [("mass", sd.mass), ("rotary_inertia", sd.rotary_inertia)] {
        if v.is_some() {
            return Err(input(
                format!("{f}.{k}"),
                "saddle DOFs of their own are not available in this version",
            ));
        }
    }
    Ok(())
}

/// Adds the nonlinear correction f(u) - k u of a contact (module documentation); None for linear laws.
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
        _ => return None,
    };
    // -W: for a saddle W^T q = w_hull - w_cargo, so -W is +1 on the cargo; for a lashing the reverse.
    let mut direction = vec![0.0; n];
    let s = if c.saddle { 1.0 } else { -1.0 };
    direction[c.cargo_w] = s;
    direction[c.hull_w] = -s;
    elements.push(NonlinearElement {
        law,
        direction,
        gap: -c.gap,
    });
    Some(elements.len() - 1)
}
