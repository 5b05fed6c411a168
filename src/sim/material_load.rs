//! Loading `assets/materials.ron`: the file schema, validation and errors that name the file,
//! line, material and field (DESIGN.md "Errors at the boundary"). Parse errors take their line
//! from ron's span; semantic errors find the entry and field in the text with a small scanner.

use super::material::{Explosive, MAX_MATERIALS, Material, MaterialTable, Phase, Reaction, Transition};
use serde::Deserialize;
use std::fmt;
use std::path::Path;

/// The most mixing rules a table may hold (`react.rs` keeps a rule number per particle in a
/// byte, beside its phase-change and detonation marks).
pub const MAX_REACTIONS: usize = 250;
/// Largest table file read (the shipped one is under 5 KiB).
pub const MAX_TABLE_BYTES: u64 = 1 << 20;

#[derive(Clone, Debug, PartialEq)]
pub enum MaterialError {
    Io { file: String, reason: String },
    Parse { file: String, line: usize, column: usize, reason: String },
    Invalid { file: String, line: usize, material: String, field: String, reason: String },
}

impl fmt::Display for MaterialError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MaterialError::Io { file, reason } => write!(f, "{file}: cannot read: {reason}"),
            MaterialError::Parse { file, line, column, reason } => {
                write!(f, "{file}:{line}:{column}: {reason}")
            }
            MaterialError::Invalid { file, line, material, field, reason } => {
                write!(f, "{file}:{line}: material `{material}`, field `{field}`: {reason}")
            }
        }
    }
}

impl std::error::Error for MaterialError {}

fn one() -> f32 {
    1.0
}
fn ambient() -> f32 {
    20.0
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileDef {
    materials: Vec<MaterialDef>,
    #[serde(default)]
    repulsion: Vec<PairDef>,
    #[serde(default)]
    phase_changes: Vec<PhaseChangeDef>,
    #[serde(default)]
    reactions: Vec<ReactionDef>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MaterialDef {
    name: String,
    phase: Phase,
    colour: [f32; 4],
    #[serde(default)]
    refraction: f32,
    radius: f32,
    mass: f32,
    #[serde(default)]
    rigid: bool,
    #[serde(default = "one")]
    gravity_scale: f32,
    #[serde(default)]
    drag: f32,
    #[serde(default)]
    wall_friction: f32,
    #[serde(default)]
    conductivity: f32,
    #[serde(default = "one")]
    heat_capacity: f32,
    #[serde(default = "ambient")]
    temperature: f32,
    #[serde(default)]
    ambient_cooling: f32,
    #[serde(default)]
    lifetime: Option<f32>,
    #[serde(default)]
    explosive: Option<Explosive>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PairDef {
    a: String,
    b: String,
    strength: f32,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PhaseChangeDef {
    lower: String,
    upper: String,
    at: f32,
    latent: f32,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ReactionDef {
    name: String,
    a: String,
    b: String,
    a_becomes: String,
    b_becomes: String,
    #[serde(default)]
    a_temperature: Option<f32>,
    #[serde(default)]
    b_temperature: Option<f32>,
}

/// Where entries and fields are in the source text, for error lines.
struct Locator<'a> {
    text: &'a str,
    file: &'a str,
}

impl Locator<'_> {
    fn line_of(&self, offset: usize) -> usize {
        self.text[..offset.min(self.text.len())].matches('\n').count() + 1
    }

    /// Byte ranges of the top-level `( .. )` entries of list `section`, skipping strings and
    /// `//` comments.
    fn entries(&self, section: &str) -> Vec<(usize, usize)> {
        let bytes = self.text.as_bytes();
        let Some(start) = find_key(self.text, section, 0) else {
            return Vec::new();
        };
        let (mut depth, mut out, mut open, mut i) = (0i32, Vec::new(), 0usize, start);
        while i < bytes.len() {
            match bytes[i] {
                b'"' => i = skip_string(bytes, i),
                b'/' if bytes.get(i + 1) == Some(&b'/') => i = skip_line(bytes, i),
                b'[' | b'(' => {
                    depth += 1;
                    if depth == 2 && bytes[i] == b'(' {
                        open = i;
                    }
                }
                b']' | b')' => {
                    depth -= 1;
                    if depth == 1 && bytes[i] == b')' {
                        out.push((open, i));
                    }
                    if depth == 0 {
                        break;
                    }
                }
                _ => {}
            }
            i += 1;
        }
        out
    }

    fn error(
        &self,
        section: &str,
        entry: usize,
        material: &str,
        field: &str,
        reason: String,
    ) -> MaterialError {
        let line = match self.entries(section).get(entry) {
            Some(&(s, e)) => self.line_of(find_key(&self.text[..e], field, s).unwrap_or(s)),
            None => 1,
        };
        MaterialError::Invalid {
            file: self.file.to_string(),
            line,
            material: material.to_string(),
            field: field.to_string(),
            reason,
        }
    }
}

/// Offset of `key` followed by optional spaces and `:` at or after `from`, as a whole word.
fn find_key(text: &str, key: &str, from: usize) -> Option<usize> {
    let mut at = from;
    while let Some(pos) = text[at..].find(key) {
        let s = at + pos;
        let before_ok =
            s == 0 || !text.as_bytes()[s - 1].is_ascii_alphanumeric() && text.as_bytes()[s - 1] != b'_';
        let rest = text[s + key.len()..].trim_start_matches([' ', '\t']);
        if before_ok && rest.starts_with(':') {
            return Some(s);
        }
        at = s + key.len();
    }
    None
}

fn skip_string(bytes: &[u8], mut i: usize) -> usize {
    i += 1;
    while i < bytes.len() && bytes[i] != b'"' {
        i += if bytes[i] == b'\\' { 2 } else { 1 };
    }
    i
}

fn skip_line(bytes: &[u8], mut i: usize) -> usize {
    while i < bytes.len() && bytes[i] != b'\n' {
        i += 1;
    }
    i
}

fn check(ok: bool, what: &str) -> Result<(), String> {
    if ok { Ok(()) } else { Err(what.to_string()) }
}

/// Field-level checks of one material; returns the failing field and why.
fn check_material(m: &MaterialDef) -> Result<(), (&'static str, String)> {
    let pos = |v: f32| v.is_finite() && v > 0.0;
    let nonneg = |v: f32| v.is_finite() && v >= 0.0;
    check(pos(m.radius), "must be positive and finite").map_err(|e| ("radius", e))?;
    check(pos(m.mass), "must be positive and finite").map_err(|e| ("mass", e))?;
    check(m.colour.iter().all(|c| (0.0..=1.0).contains(c)), "components must lie in 0..=1")
        .map_err(|e| ("colour", e))?;
    check((0.0..=1.0).contains(&m.refraction), "must lie in 0..=1").map_err(|e| ("refraction", e))?;
    check(m.gravity_scale.is_finite(), "must be finite").map_err(|e| ("gravity_scale", e))?;
    check(nonneg(m.drag), "must be >= 0 and finite").map_err(|e| ("drag", e))?;
    check((0.0..=1.0).contains(&m.wall_friction), "must lie in 0..=1").map_err(|e| ("wall_friction", e))?;
    check(nonneg(m.conductivity), "must be >= 0 and finite").map_err(|e| ("conductivity", e))?;
    check(pos(m.heat_capacity), "must be positive and finite").map_err(|e| ("heat_capacity", e))?;
    check(m.temperature.is_finite(), "must be finite").map_err(|e| ("temperature", e))?;
    check(nonneg(m.ambient_cooling), "must be >= 0 and finite").map_err(|e| ("ambient_cooling", e))?;
    check(m.lifetime.is_none_or(pos), "must be positive and finite").map_err(|e| ("lifetime", e))?;
    if let Some(x) = &m.explosive {
        let ok =
            [x.radius, x.impulse, x.heat, x.impact_speed].into_iter().all(pos) && x.ignite_at.is_finite();
        check(ok, "radius, impulse, heat and impact_speed must be positive, ignite_at finite")
            .map_err(|e| ("explosive", e))?;
    }
    Ok(())
}

fn to_material(d: &MaterialDef) -> Material {
    Material {
        name: d.name.clone(),
        phase: d.phase,
        colour: d.colour,
        refraction: d.refraction,
        radius: d.radius,
        mass: d.mass,
        rigid: d.rigid || d.phase == Phase::Interactor,
        gravity_scale: d.gravity_scale,
        drag: d.drag,
        wall_friction: d.wall_friction,
        conductivity: d.conductivity,
        heat_capacity: d.heat_capacity,
        temperature: d.temperature,
        ambient_cooling: d.ambient_cooling,
        lifetime: d.lifetime,
        explosive: d.explosive,
        enthalpy_offset: 0.0,
        melt: None,
        freeze: None,
    }
}

impl MaterialTable {
    /// Reads and validates a table file (at most `MAX_TABLE_BYTES`).
    pub fn load(path: impl AsRef<Path>) -> Result<MaterialTable, MaterialError> {
        let file = path.as_ref().display().to_string();
        let text = crate::files::read_bounded(path.as_ref(), MAX_TABLE_BYTES)
            .map_err(|e| MaterialError::Io { file: file.clone(), reason: e.to_string() })?;
        Self::from_ron(&text, &file)
    }

    pub fn from_ron(text: &str, file: &str) -> Result<MaterialTable, MaterialError> {
        let def: FileDef = ron::from_str(text).map_err(|e| MaterialError::Parse {
            file: file.to_string(),
            line: e.span.start.line,
            column: e.span.start.col,
            reason: e.code.to_string(),
        })?;
        let loc = Locator { text, file };
        let mut materials = Vec::with_capacity(def.materials.len());
        for (i, m) in def.materials.iter().enumerate() {
            if def.materials[..i].iter().any(|o| o.name == m.name) {
                return Err(loc.error("materials", i, &m.name, "name", "duplicate material name".into()));
            }
            if i >= MAX_MATERIALS {
                return Err(loc.error(
                    "materials",
                    i,
                    &m.name,
                    "name",
                    format!("more than {MAX_MATERIALS} materials"),
                ));
            }
            check_material(m).map_err(|(field, why)| loc.error("materials", i, &m.name, field, why))?;
            materials.push(to_material(m));
        }
        if materials.is_empty() {
            return Err(MaterialError::Invalid {
                file: file.into(),
                line: 1,
                material: String::new(),
                field: "materials".into(),
                reason: "no materials".into(),
            });
        }
        let mut table = MaterialTable::unbuilt(materials);
        let id = |section: &str, i: usize, field: &str, name: &str, t: &MaterialTable| {
            t.id(name).ok_or_else(|| loc.error(section, i, name, field, "unknown material".into()))
        };
        let mut pairs = Vec::new();
        for (i, p) in def.repulsion.iter().enumerate() {
            let (a, b) = (id("repulsion", i, "a", &p.a, &table)?, id("repulsion", i, "b", &p.b, &table)?);
            if !(p.strength.is_finite() && p.strength >= 0.0) {
                return Err(loc.error("repulsion", i, &p.a, "strength", "must be >= 0 and finite".into()));
            }
            pairs.push((a, b, p.strength));
        }
        table.build_matrices(&pairs);
        for (i, pc) in def.phase_changes.iter().enumerate() {
            let (lo, up) = (
                id("phase_changes", i, "lower", &pc.lower, &table)?,
                id("phase_changes", i, "upper", &pc.upper, &table)?,
            );
            let err = |field: &str, why: &str| loc.error("phase_changes", i, &pc.lower, field, why.into());
            if lo == up {
                return Err(err("upper", "a material cannot change into itself"));
            }
            if !pc.at.is_finite() {
                return Err(err("at", "must be finite"));
            }
            if !(pc.latent.is_finite() && pc.latent >= 0.0) {
                return Err(err("latent", "must be >= 0 and finite"));
            }
            if table.get(lo).mass != table.get(up).mass {
                return Err(err(
                    "upper",
                    "both sides of a phase change need the same mass (mass is conserved)",
                ));
            }
            if table.materials[lo.index()].melt.is_some() || table.materials[up.index()].freeze.is_some() {
                return Err(err("lower", "a material has at most one phase change upward and one downward"));
            }
            table.materials[lo.index()].melt = Some(Transition { at: pc.at, latent: pc.latent, into: up });
            table.materials[up.index()].freeze = Some(Transition { at: pc.at, latent: pc.latent, into: lo });
            let m = &table.materials[up.index()];
            if m.melt.is_some_and(|t| t.at <= pc.at)
                || table.materials[lo.index()].freeze.is_some_and(|t| t.at >= pc.at)
            {
                return Err(err("at", "phase change temperatures must rise along a chain"));
            }
        }
        if let Some(bad) = super::thermo::assign_offsets(&mut table.materials) {
            let name = table.materials[bad].name.clone();
            let i = def.phase_changes.iter().position(|p| p.lower == name || p.upper == name).unwrap_or(0);
            return Err(loc.error("phase_changes", i, &name, "lower", "phase changes form a cycle".into()));
        }
        let mut products = Vec::new();
        if let Some(r) = def.reactions.get(MAX_REACTIONS) {
            let why = format!("at most {MAX_REACTIONS} reactions (the react stage numbers them in a byte)");
            return Err(loc.error("reactions", MAX_REACTIONS, &r.a, "name", why));
        }
        for (i, r) in def.reactions.iter().enumerate() {
            let a = id("reactions", i, "a", &r.a, &table)?;
            let b = id("reactions", i, "b", &r.b, &table)?;
            let a_to = id("reactions", i, "a_becomes", &r.a_becomes, &table)?;
            let b_to = id("reactions", i, "b_becomes", &r.b_becomes, &table)?;
            for (field, t) in [("a_temperature", r.a_temperature), ("b_temperature", r.b_temperature)] {
                if t.is_some_and(|t| !t.is_finite()) {
                    return Err(loc.error("reactions", i, &r.a, field, "must be finite".into()));
                }
            }
            table.reactions.push(Reaction { name: r.name.clone(), a, b });
            products.push((a_to, r.a_temperature, b_to, r.b_temperature));
        }
        table.build_sides(&products);
        Ok(table)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"(
    materials: [
        (name: "water", phase: Liquid, colour: (0.2, 0.4, 0.9, 1.0), radius: 2.0, mass: 1.0),
        (name: "steam", phase: Gas, colour: (0.9, 0.9, 0.9, 0.5), radius: 2.0, mass: 1.0),
    ],
    reactions: [
        (name: "r", a: "water", b: "steam", a_becomes: "steam", b_becomes: "water"),
    ],
)"#;

    fn invalid(text: &str) -> (usize, String, String, String) {
        match MaterialTable::from_ron(text, "test.ron") {
            Err(MaterialError::Invalid { file, line, material, field, .. }) => {
                assert_eq!(file, "test.ron");
                (line, material, field, format!("{}", MaterialTable::from_ron(text, "test.ron").unwrap_err()))
            }
            other => panic!("expected Invalid, got {other:?}"),
        }
    }

    #[test]
    fn good_table_loads_and_shipped_table_is_valid() {
        let t = MaterialTable::from_ron(GOOD, "test.ron").unwrap();
        assert_eq!(t.len(), 2);
        let shipped = MaterialTable::shipped().unwrap();
        for name in [
            "water",
            "magma",
            "rock",
            "ice",
            "magnetic_liquid",
            "toxic_gas",
            "steam",
            "explosive",
            "interactor",
            "fire",
        ] {
            assert!(shipped.id(name).is_some(), "{name} missing from assets/materials.ron");
        }
    }

    #[test]
    fn negative_mass_names_line_material_and_field() {
        let text = GOOD.replace(
            "radius: 2.0, mass: 1.0),\n        (name: \"steam\"",
            "radius: 2.0, mass: -1.0),\n        (name: \"steam\"",
        );
        let (line, material, field, msg) = invalid(&text);
        assert_eq!((line, material.as_str(), field.as_str()), (3, "water", "mass"));
        assert!(msg.starts_with("test.ron:3: material `water`, field `mass`"), "{msg}");
    }

    #[test]
    fn nan_radius_is_rejected() {
        let text = GOOD.replace("(0.9, 0.9, 0.9, 0.5), radius: 2.0", "(0.9, 0.9, 0.9, 0.5), radius: NaN");
        assert_eq!(invalid(&text).0..invalid(&text).0 + 1, 4..5);
        assert_eq!((invalid(&text).1, invalid(&text).2), ("steam".into(), "radius".into()));
    }

    #[test]
    fn more_reactions_than_the_react_stage_can_number_are_refused() {
        let rule = "(name: \"r\", a: \"water\", b: \"steam\", a_becomes: \"steam\", b_becomes: \"water\"),\n";
        let text = GOOD.replace(rule.trim_end(), &rule.repeat(MAX_REACTIONS + 1));
        let (_, _, field, msg) = invalid(&text);
        assert_eq!(field, "name");
        assert!(msg.contains("at most 250 reactions"), "{msg}");
        assert!(
            MaterialTable::from_ron(&GOOD.replace(rule.trim_end(), &rule.repeat(MAX_REACTIONS)), "t").is_ok()
        );
    }

    #[test]
    fn unknown_material_in_a_reaction_is_named() {
        let text = GOOD.replace("a_becomes: \"steam\"", "a_becomes: \"plasma\"");
        let (line, material, field, _) = invalid(&text);
        assert_eq!((line, material.as_str(), field.as_str()), (7, "plasma", "a_becomes"));
    }

    #[test]
    fn duplicate_names_are_rejected() {
        let text = GOOD.replace("(name: \"steam\"", "(name: \"water\"");
        let (line, material, field, _) = invalid(&text);
        assert_eq!((line, material.as_str(), field.as_str()), (4, "water", "name"));
    }

    #[test]
    fn syntax_errors_carry_ron_line() {
        let text =
            GOOD.replace("mass: 1.0),\n        (name: \"steam\"", "mass: 1.0,,\n        (name: \"steam\"");
        match MaterialTable::from_ron(&text, "test.ron") {
            Err(MaterialError::Parse { line, .. }) => assert_eq!(line, 3),
            other => panic!("expected Parse, got {other:?}"),
        }
    }
}
