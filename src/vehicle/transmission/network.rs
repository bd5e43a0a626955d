//! The gear network: named members (nodes) and the linear speed equations between them.
//!
//! Every element contributes one homogeneous linear equation `sum_i c_i w_i = 0` over member
//! speeds `w_i` (rad/s). Node 0 is the input (engine side of the input shaft); it is known, the
//! others are unknowns. The same coefficient rows give the torque equations by virtual power: a
//! massless, lossless element whose speed equation is `c . w = 0` applies the torque `c_i * lambda`
//! to member `i`, where `lambda` is the element's reaction (for a planetary set, the sun torque; for
//! a brake, the torque it holds). Summed over the members this does no work, which is exactly the
//! power balance.
//!
//! | element | speed equation | torques on members |
//! |---|---|---|
//! | simple planetary, `k = N_r/N_s` | `w_s + k w_r - (1+k) w_c = 0` | `T_s : T_r : T_c = 1 : k : -(1+k)` |
//! | double-pinion planetary | `w_s + (k-1) w_c - k w_r = 0` (paper eq. 1 divided by `N_1`) | `1 : (k-1) : -k` (paper eq. 2; eq. 3 with `k = 2`) |
//! | gear train, ratio `g` | `w_to - g w_from = 0` | `T_to = lambda`, `T_from = -g lambda` |
//! | connection or engaged clutch | `w_a - w_b = 0` | `+lambda`, `-lambda` |
//! | engaged brake | `w = 0` | `lambda` (the holding torque) |
//! | HSU at stroke `e` | `w_motor - e w_pump = 0` | `T_motor = lambda`, `T_pump = -e lambda`; pressure `= 2 pi lambda / D` |
//!
//! The HSU rows change with stroke, so they are kept apart from the constant rows.

use super::spec::{PlanetaryKind, TransmissionSpec};
use crate::validate::{Checker, SpecError};

/// One linear speed equation `sum coeff * w[node] = 0`.
#[derive(Debug, Clone, PartialEq)]
pub struct Equation {
    /// Human-readable label, e.g. `"planetary L"` or `"brake B1"`.
    pub label: String,
    /// Non-zero terms `(node, coefficient)`.
    pub terms: Vec<(usize, f64)>,
}

/// What an equation row comes from, for loss accounting.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EquationKind {
    /// A planetary set (index into [`GearNetwork::planetaries`]).
    Planetary(usize),
    /// A fixed gear train (index into [`GearNetwork::gears`]).
    Gear(usize),
    /// A permanent connection.
    Connection,
    /// A clutch or brake (index into [`GearNetwork::switchable`]).
    Switchable(usize),
}

/// A planetary set as built.
#[derive(Debug, Clone, PartialEq)]
pub struct Planetary {
    /// Set name.
    pub name: String,
    /// Kind.
    pub kind: PlanetaryKind,
    /// Ring-to-sun tooth ratio `k`.
    pub k: f64,
    /// Node indices of sun, carrier, ring.
    pub sun: usize,
    /// Carrier node.
    pub carrier: usize,
    /// Ring node.
    pub ring: usize,
    /// Basic mesh efficiency.
    pub mesh_efficiency: f64,
}

/// A gear train as built.
#[derive(Debug, Clone, PartialEq)]
pub struct Gear {
    /// Train name.
    pub name: String,
    /// Driving node.
    pub from: usize,
    /// Driven node.
    pub to: usize,
    /// Signed ratio `w_to / w_from`.
    pub ratio: f64,
    /// Efficiency.
    pub efficiency: f64,
}

/// A clutch or brake: its equation applies only in the ranges that engage it.
#[derive(Debug, Clone, PartialEq)]
pub struct Switchable {
    /// Element name from the spec.
    pub name: String,
    /// Its speed equation when engaged.
    pub equation: Equation,
}

/// An HSU's nodes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HsuNodes {
    /// Pump shaft node.
    pub pump: usize,
    /// Motor shaft node.
    pub motor: usize,
}

/// A range: which switchable elements are engaged and the stroke sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct RangeDef {
    /// Range name.
    pub name: String,
    /// Indices into [`GearNetwork::switchable`].
    pub engaged: Vec<usize>,
    /// Mean stroke at the low-speed end.
    pub stroke_start: f64,
    /// Mean stroke at the high-speed end.
    pub stroke_end: f64,
    /// Forward range.
    pub forward: bool,
}

/// The built network: nodes, constant equations, switchable elements, HSUs and ranges.
#[derive(Debug, Clone, PartialEq)]
pub struct GearNetwork {
    /// Node names; node 0 is the input.
    pub nodes: Vec<String>,
    /// Constant equations (planetaries, gear trains, connections), with their kind.
    pub permanent: Vec<(Equation, EquationKind)>,
    /// Clutches and brakes.
    pub switchable: Vec<Switchable>,
    /// Planetary sets.
    pub planetaries: Vec<Planetary>,
    /// Gear trains.
    pub gears: Vec<Gear>,
    /// HSUs, left then right.
    pub hsu: [HsuNodes; 2],
    /// Output nodes, left then right.
    pub outputs: [usize; 2],
    /// Ranges in spec order.
    pub ranges: Vec<RangeDef>,
}

/// Index of the input node.
pub const INPUT: usize = 0;

impl GearNetwork {
    /// Builds the network from a spec, resolving every member name. `c` names the
    /// `[transmission]` table for errors.
    pub fn build(spec: &TransmissionSpec, c: &Checker) -> Result<Self, SpecError> {
        spec.validate_values(c)?;
        let mut nodes = vec![spec.input.clone()];
        let mut planetaries = Vec::new();
        for (i, p) in spec.planetary.iter().enumerate() {
            let pc = c.sub(&format!("planetary[{i}]"));
            let (sun, ring) = p.teeth(&pc)?;
            let base = nodes.len();
            for m in ["sun", "carrier", "ring"] {
                push_unique(&mut nodes, format!("{}.{m}", p.name), &pc)?;
            }
            planetaries.push(Planetary {
                name: p.name.clone(),
                kind: p.kind,
                k: ring as f64 / sun as f64,
                sun: base,
                carrier: base + 1,
                ring: base + 2,
                mesh_efficiency: p.mesh_efficiency,
            });
        }
        let mut hsu_nodes = Vec::new();
        for (i, h) in spec.hsu.iter().enumerate() {
            let hc = c.sub(&format!("hsu[{i}]"));
            let base = nodes.len();
            push_unique(&mut nodes, format!("{}.pump", h.name), &hc)?;
            push_unique(&mut nodes, format!("{}.motor", h.name), &hc)?;
            hsu_nodes.push((
                h.name.clone(),
                HsuNodes {
                    pump: base,
                    motor: base + 1,
                },
            ));
        }
        let find = |key_c: &Checker, key: &str, name: &str| -> Result<usize, SpecError> {
            nodes.iter().position(|n| n == name).ok_or_else(|| {
                key_c.error(
                    key,
                    format!(
                        "unknown member `{name}`; known members are: {}",
                        nodes.join(", ")
                    ),
                )
            })
        };

        let mut permanent = Vec::new();
        for (i, p) in planetaries.iter().enumerate() {
            let k = p.k;
            let terms = match p.kind {
                PlanetaryKind::Simple => vec![(p.sun, 1.0), (p.ring, k), (p.carrier, -(1.0 + k))],
                PlanetaryKind::DoublePinion => {
                    vec![(p.sun, 1.0), (p.carrier, k - 1.0), (p.ring, -k)]
                }
            };
            permanent.push((
                Equation {
                    label: format!("planetary {}", p.name),
                    terms,
                },
                EquationKind::Planetary(i),
            ));
        }
        let mut gears = Vec::new();
        for (i, g) in spec.gear.iter().enumerate() {
            let gc = c.sub(&format!("gear[{i}]"));
            let from = find(&gc, "from", &g.from)?;
            let to = find(&gc, "to", &g.to)?;
            if from == to {
                return Err(gc.error("to", "a gear train must join two different members"));
            }
            let ratio = g.ratio(&gc)?;
            permanent.push((
                Equation {
                    label: format!("gear {}", g.name),
                    terms: vec![(to, 1.0), (from, -ratio)],
                },
                EquationKind::Gear(i),
            ));
            gears.push(Gear {
                name: g.name.clone(),
                from,
                to,
                ratio,
                efficiency: g.efficiency,
            });
        }
        for (i, k) in spec.connection.iter().enumerate() {
            let kc = c.sub(&format!("connection[{i}]"));
            let a = find(&kc, "a", &k.a)?;
            let b = find(&kc, "b", &k.b)?;
            if a == b {
                return Err(kc.error("b", "a connection must join two different members"));
            }
            permanent.push((
                Equation {
                    label: format!("connection {} = {}", k.a, k.b),
                    terms: vec![(a, 1.0), (b, -1.0)],
                },
                EquationKind::Connection,
            ));
        }
        let mut switchable = Vec::new();
        for (i, k) in spec.clutch.iter().enumerate() {
            let kc = c.sub(&format!("clutch[{i}]"));
            let a = find(&kc, "a", &k.a)?;
            let b = find(&kc, "b", &k.b)?;
            if a == b {
                return Err(kc.error("b", "a clutch must join two different members"));
            }
            switchable.push(Switchable {
                name: k.name.clone(),
                equation: Equation {
                    label: format!("clutch {}", k.name),
                    terms: vec![(a, 1.0), (b, -1.0)],
                },
            });
        }
        for (i, b) in spec.brake.iter().enumerate() {
            let bc = c.sub(&format!("brake[{i}]"));
            let m = find(&bc, "member", &b.member)?;
            if m == INPUT {
                return Err(bc.error("member", "the input cannot be braked"));
            }
            switchable.push(Switchable {
                name: b.name.clone(),
                equation: Equation {
                    label: format!("brake {}", b.name),
                    terms: vec![(m, 1.0)],
                },
            });
        }
        let side = |key: &str, name: &str| -> Result<HsuNodes, SpecError> {
            hsu_nodes
                .iter()
                .find(|(n, _)| n == name)
                .map(|(_, h)| *h)
                .ok_or_else(|| {
                    c.sub("hsus")
                        .error(key, format!("unknown HSU `{name}`; the [[transmission.hsu]] entries define the HSUs"))
                })
        };
        if hsu_nodes.len() != 2 {
            return Err(c.error(
                "hsu",
                format!(
                    "a steering transmission needs exactly two HSUs (left and right), found {}",
                    hsu_nodes.len()
                ),
            ));
        }
        let hsu = [
            side("left", &spec.hsus.left)?,
            side("right", &spec.hsus.right)?,
        ];
        if hsu[0] == hsu[1] {
            return Err(c
                .sub("hsus")
                .error("right", "left and right must be different HSUs"));
        }
        let oc = c.sub("outputs");
        let outputs = [
            find(&oc, "left", &spec.outputs.left)?,
            find(&oc, "right", &spec.outputs.right)?,
        ];
        let mut ranges = Vec::new();
        for (i, r) in spec.range.iter().enumerate() {
            let rc = c.sub(&format!("range[{i}]"));
            let mut engaged = Vec::new();
            for name in &r.engaged {
                let idx = switchable.iter().position(|s| &s.name == name).ok_or_else(|| {
                    rc.error(
                        "engaged",
                        format!(
                            "range `{}` engages unknown element `{name}`; clutches and brakes are: {}",
                            r.name,
                            switchable
                                .iter()
                                .map(|s| s.name.as_str())
                                .collect::<Vec<_>>()
                                .join(", ")
                        ),
                    )
                })?;
                engaged.push(idx);
            }
            ranges.push(RangeDef {
                name: r.name.clone(),
                engaged,
                stroke_start: r.stroke_start,
                stroke_end: r.stroke_end,
                forward: r.forward,
            });
        }
        Ok(Self {
            nodes,
            permanent,
            switchable,
            planetaries,
            gears,
            hsu,
            outputs,
            ranges,
        })
    }

    /// Number of unknown member speeds with the HSU strokes given (every node but the input).
    pub fn unknowns(&self) -> usize {
        self.nodes.len() - 1
    }

    /// The equations that hold in range `r`: the permanent ones, then the engaged elements.
    pub fn range_equations(&self, r: usize) -> impl Iterator<Item = &Equation> + '_ {
        self.permanent.iter().map(|(e, _)| e).chain(
            self.ranges[r]
                .engaged
                .iter()
                .map(move |&s| &self.switchable[s].equation),
        )
    }

    /// The seven torque-port nodes in [`super::range_map::port`] order: input, left and right
    /// outputs, left pump and motor, right pump and motor.
    pub fn port_nodes(&self) -> [usize; 7] {
        [
            INPUT,
            self.outputs[0],
            self.outputs[1],
            self.hsu[0].pump,
            self.hsu[0].motor,
            self.hsu[1].pump,
            self.hsu[1].motor,
        ]
    }

    /// Index of the node called `name`.
    pub fn node(&self, name: &str) -> Option<usize> {
        self.nodes.iter().position(|n| n == name)
    }
}

fn push_unique(nodes: &mut Vec<String>, name: String, c: &Checker) -> Result<(), SpecError> {
    if nodes.contains(&name) {
        return Err(c.error("name", format!("member `{name}` is defined twice")));
    }
    nodes.push(name);
    Ok(())
}
