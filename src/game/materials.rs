//! The material table a level runs with: the materials it declares, the interactors every game
//! has, what its entities bring into the world, and everything those can turn into
//! (`MaterialTable::subset`), so only their passes and reactions run. A level that declares
//! nothing runs the whole table.

use crate::level::{EntitySpec, Level, SuitKind};
use crate::sim::{MaterialSet, MaterialTable};

/// The table `level` runs with, cut out of `full` (the one it was validated against).
pub fn level_materials(level: &Level, full: &MaterialTable) -> MaterialTable {
    if level.file.materials.is_empty() {
        return full.clone();
    }
    let declared = level.file.materials.iter().map(String::as_str);
    let named = declared.chain(brought_in(level)).chain(["interactor"]);
    let seeds = named.filter_map(|n| full.id(n)).fold(MaterialSet::default(), MaterialSet::with);
    let mut set = full.closure(seeds);
    // An explosive that goes off leaves fire where it was (fireballs.rs).
    if full.iter().any(|(id, m)| set.contains(id) && m.explosive.is_some())
        && let Some(fire) = full.id("fire")
    {
        set = full.closure(set.with(fire));
    }
    full.subset(set)
}

/// What the level's entities put into the world: a laser melts rock into magma (laser.rs),
/// a spray suit sprays magma or water (suits.rs).
fn brought_in(level: &Level) -> Vec<&'static str> {
    let brings = |e: &EntitySpec| match e {
        EntitySpec::Laser { .. } | EntitySpec::Suit { suit: SuitKind::Magma, .. } => Some("magma"),
        EntitySpec::Suit { suit: SuitKind::Water, .. } => Some("water"),
        _ => None,
    };
    level.file.entities.iter().filter_map(brings).collect()
}
