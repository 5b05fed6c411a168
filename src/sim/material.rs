//! Materials: the runtime table the step reads (per-material constants and per-pair matrices).
//! After the seed's "Not all particles created equal" slide: per-pair repulsion, different mass,
//! rigid and free particles, per-type heat transfer. Loading and validation live in
//! `material_load.rs`; enthalpy/temperature conversion in `thermo.rs`.

use serde::{Deserialize, Serialize};

/// Most materials a table may hold: contact masks are `u32` bit sets (one bit per material).
pub const MAX_MATERIALS: usize = 32;

/// Small integer material id (index into the table).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct MaterialId(pub u8);

impl MaterialId {
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Phase {
    Solid,
    Liquid,
    Gas,
    /// Dummy particles owned by game entities (seed: "interactors").
    Interactor,
}

/// A phase change seen from one side: at temperature `at`, `latent` per unit mass, into `into`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transition {
    pub at: f32,
    pub latent: f32,
    pub into: MaterialId,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Explosive {
    /// Detonates at or above this temperature.
    pub ignite_at: f32,
    /// Detonates when one substep changes its velocity by more than this (px/s).
    pub impact_speed: f32,
    /// Blast radius (px).
    pub radius: f32,
    /// Velocity change given at the centre, falling linearly to 0 at `radius` (px/s).
    pub impulse: f32,
    /// Enthalpy per unit mass added at the centre, falling off likewise (ignites neighbours).
    pub heat: f32,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    pub name: String,
    pub phase: Phase,
    pub colour: [f32; 4],
    /// How strongly the material bends what is seen through it, 0..=1 (rendering: water clear
    /// and strongly refracting, magma's heat haze weaker; solids and gases none).
    pub refraction: f32,
    pub radius: f32,
    pub mass: f32,
    /// Pinned: never integrated, infinite mass in contacts.
    pub rigid: bool,
    pub gravity_scale: f32,
    /// Velocity damping per second (gases).
    pub drag: f32,
    pub wall_friction: f32,
    pub conductivity: f32,
    pub heat_capacity: f32,
    /// Temperature given at spawn.
    pub temperature: f32,
    /// Non-conservative cooling toward the ambient temperature, per second (steam condenses).
    pub ambient_cooling: f32,
    /// Seconds until a particle of this material dissipates (gases).
    pub lifetime: Option<f32>,
    pub explosive: Option<Explosive>,
    /// Enthalpy offset so that phase chains share one enthalpy scale (see thermo.rs).
    pub enthalpy_offset: f32,
    pub melt: Option<Transition>,
    pub freeze: Option<Transition>,
}

/// One mixing rule seen from one side: touching `partner` turns this particle into `becomes`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReactionSide {
    pub rule: usize,
    pub partner: MaterialId,
    pub becomes: MaterialId,
    pub temperature: Option<f32>,
}

/// A mixing rule as written in the file.
#[derive(Clone, Debug, PartialEq)]
pub struct Reaction {
    pub name: String,
    pub a: MaterialId,
    pub b: MaterialId,
}

#[derive(Clone, Debug, PartialEq)]
pub struct MaterialTable {
    pub(crate) materials: Vec<Material>,
    pub(crate) reactions: Vec<Reaction>,
    /// `sides[m]`: the rules material m takes part in, in file order.
    pub(crate) sides: Vec<Vec<ReactionSide>>,
    /// Row-major `n x n` matrices.
    pub(crate) strength: Vec<f32>,
    pub(crate) conductance: Vec<f32>,
    pub(crate) mass_factor: Vec<f32>,
}

impl MaterialTable {
    /// The table shipped in `assets/materials.ron` (compiled in; validated by a unit test).
    pub fn shipped() -> Result<MaterialTable, super::MaterialError> {
        Self::from_ron(include_str!("../../assets/materials.ron"), "assets/materials.ron")
    }

    pub fn len(&self) -> usize {
        self.materials.len()
    }

    pub fn is_empty(&self) -> bool {
        self.materials.is_empty()
    }

    pub fn id(&self, name: &str) -> Option<MaterialId> {
        self.materials.iter().position(|m| m.name == name).map(|i| MaterialId(i as u8))
    }

    pub fn get(&self, id: MaterialId) -> &Material {
        &self.materials[id.index()]
    }

    pub fn iter(&self) -> impl Iterator<Item = (MaterialId, &Material)> {
        self.materials.iter().enumerate().map(|(i, m)| (MaterialId(i as u8), m))
    }

    /// Every material's name, in id order (what levels may name).
    pub fn names(&self) -> Vec<String> {
        self.materials.iter().map(|m| m.name.clone()).collect()
    }

    pub fn colours(&self) -> Vec<[f32; 4]> {
        self.materials.iter().map(|m| m.colour).collect()
    }

    pub fn reactions(&self) -> &[Reaction] {
        &self.reactions
    }

    pub fn reaction_sides(&self, id: MaterialId) -> &[ReactionSide] {
        &self.sides[id.index()]
    }

    /// The first material of phase `Interactor`.
    pub fn interactor(&self) -> Option<MaterialId> {
        self.iter().find(|(_, m)| m.phase == Phase::Interactor).map(|(id, _)| id)
    }

    /// Repulsion strength multiplier of the pair (symmetric).
    pub fn strength(&self, a: MaterialId, b: MaterialId) -> f32 {
        self.strength[a.index() * self.len() + b.index()]
    }

    /// Harmonic mean of the two conductivities (NUMERICS "Heat"); symmetric, 0 if either is 0.
    pub fn conductance(&self, a: MaterialId, b: MaterialId) -> f32 {
        self.conductance[a.index() * self.len() + b.index()]
    }

    /// Share of a contact displacement that `a` takes against `b`: `2 m_b / (m_a + m_b)`,
    /// 2 against a rigid `b` (momentum is conserved between free particles).
    pub fn mass_factor(&self, a: MaterialId, b: MaterialId) -> f32 {
        self.mass_factor[a.index() * self.len() + b.index()]
    }

    /// A table of `materials` with no rules and no pair values yet (`build_matrices` and
    /// `build_sides` fill them).
    pub(crate) fn unbuilt(materials: Vec<Material>) -> MaterialTable {
        MaterialTable {
            materials,
            reactions: Vec::new(),
            sides: Vec::new(),
            strength: Vec::new(),
            conductance: Vec::new(),
            mass_factor: Vec::new(),
        }
    }

    /// Fills the pair matrices from the per-material values and `pairs` (a, b, strength).
    pub(crate) fn build_matrices(&mut self, pairs: &[(MaterialId, MaterialId, f32)]) {
        let n = self.len();
        self.strength = vec![1.0; n * n];
        for &(a, b, s) in pairs {
            self.strength[a.index() * n + b.index()] = s;
            self.strength[b.index() * n + a.index()] = s;
        }
        self.conductance = vec![0.0; n * n];
        self.mass_factor = vec![0.0; n * n];
        for (i, a) in self.materials.iter().enumerate() {
            for (j, b) in self.materials.iter().enumerate() {
                // Interactors measure heat (interactor.rs) but do not exchange it with the fluid.
                let (ka, kb) = (a.conductivity, b.conductivity);
                let exchanges =
                    ka > 0.0 && kb > 0.0 && a.phase != Phase::Interactor && b.phase != Phase::Interactor;
                self.conductance[i * n + j] = if exchanges { 2.0 * ka * kb / (ka + kb) } else { 0.0 };
                self.mass_factor[i * n + j] = if b.rigid { 2.0 } else { 2.0 * b.mass / (a.mass + b.mass) };
            }
        }
    }

    /// Fills `sides` from `reactions` and the products given per rule.
    pub(crate) fn build_sides(&mut self, products: &[(MaterialId, Option<f32>, MaterialId, Option<f32>)]) {
        self.sides = vec![Vec::new(); self.len()];
        for (rule, (r, p)) in self.reactions.iter().zip(products).enumerate() {
            let (a_to, a_t, b_to, b_t) = *p;
            self.sides[r.a.index()].push(ReactionSide {
                rule,
                partner: r.b,
                becomes: a_to,
                temperature: a_t,
            });
            self.sides[r.b.index()].push(ReactionSide {
                rule,
                partner: r.a,
                becomes: b_to,
                temperature: b_t,
            });
        }
    }
}
