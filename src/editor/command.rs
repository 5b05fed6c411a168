//! Editor actions as data: each command is applied to a level file (the layout), so the window's
//! panels, the tests and scripted level building (`edit LEVEL --apply COMMANDS.ron`) share one
//! code path, and a list of them is a RON file.

use crate::level::{EntitySpec, LevelFile, Pool, Shape, WallShape};
use serde::{Deserialize, Serialize};

/// What a command acts on: the ship's start or an entry of one of the level's lists.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Serialize)]
pub enum Target {
    ShipStart,
    Wall(usize),
    Pool(usize),
    Emitter(usize),
    Entity(usize),
}

/// An entry of one of the level's lists.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
pub enum Item {
    Wall(WallShape),
    Pool(Pool),
    Emitter(crate::level::Emitter),
    Entity(EntitySpec),
}

#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
pub enum Command {
    /// Adds an item at the end of its list.
    Add(Item),
    /// Moves the target so that its anchor (a position, a rectangle's corner, a polygon's first
    /// point) lies at `to`, rounded to a multiple of `snap` px when given.
    Move {
        target: Target,
        to: (f32, f32),
        #[serde(default)]
        snap: Option<f32>,
    },
    /// Turns the target by `degrees` (clockwise on screen) about its anchor: a shape's points, a
    /// laser's aim, an emitter's velocity.
    Rotate { target: Target, degrees: f32 },
    /// Removes the target from its list (the ship's start cannot be removed).
    Delete(Target),
    /// Copies the target to the end of its list, moved by `by`.
    Duplicate { target: Target, by: (f32, f32) },
    /// Puts `item` in the target's place (the property panel's edit); of the same kind.
    Replace { target: Target, item: Item },
    /// Puts `pools` in place of the level's pools (baking the settled flow back in).
    SetPools(Vec<Pool>),
    /// Takes back the last command that changed the level.
    Undo,
    /// Does again the last command taken back.
    Redo,
}

/// Why a command does not apply (the level is left as it was).
pub type EditError = String;

/// Applies `cmd` (not `Undo` or `Redo`, which the history handles) to `level`.
pub fn apply(level: &mut LevelFile, cmd: &Command) -> Result<(), EditError> {
    match cmd {
        Command::Add(item) => {
            push(level, item.clone());
            Ok(())
        }
        Command::Move { target, to, snap } => {
            let to =
                snap.filter(|s| *s > 0.0).map_or(*to, |s| ((to.0 / s).round() * s, (to.1 / s).round() * s));
            let from = anchor_of(level, *target)?;
            translate(level, *target, (to.0 - from.0, to.1 - from.1))
        }
        Command::Rotate { target, degrees } => rotate(level, *target, degrees.to_radians()),
        Command::Delete(target) => {
            check(level, *target)?;
            remove(level, *target);
            Ok(())
        }
        Command::Duplicate { target, by } => {
            push(level, item_at(level, *target)?);
            translate(level, last_like(level, *target), *by)
        }
        Command::Replace { target, item } => replace(level, *target, item.clone()),
        Command::SetPools(pools) => {
            level.pools = pools.clone();
            Ok(())
        }
        Command::Undo | Command::Redo => Err("undo and redo are the history's".into()),
    }
}

/// How many entries the target's list has, and its name in messages.
pub(crate) fn list_len(level: &LevelFile, target: Target) -> (usize, &'static str) {
    match target {
        Target::ShipStart => (1, "ship start"),
        Target::Wall(_) => (level.walls.len(), "walls"),
        Target::Pool(_) => (level.pools.len(), "pools"),
        Target::Emitter(_) => (level.emitters.len(), "emitters"),
        Target::Entity(_) => (level.entities.len(), "entities"),
    }
}

impl Target {
    /// The index into its list (`None` for the ship's start, which has no list).
    pub fn index(self) -> Option<usize> {
        match self {
            Target::ShipStart => None,
            Target::Wall(i) | Target::Pool(i) | Target::Emitter(i) | Target::Entity(i) => Some(i),
        }
    }
}

/// An error unless the target exists.
fn check(level: &LevelFile, target: Target) -> Result<(), EditError> {
    let Some(i) = target.index() else {
        return Err("the ship's start cannot be removed or copied".into());
    };
    let (n, name) = list_len(level, target);
    if i >= n {
        return Err(format!("{target:?}: the level has {n} {name}"));
    }
    Ok(())
}

pub(crate) fn item_at(level: &LevelFile, target: Target) -> Result<Item, EditError> {
    check(level, target)?;
    Ok(match target {
        Target::Wall(i) => Item::Wall(level.walls[i].clone()),
        Target::Pool(i) => Item::Pool(level.pools[i].clone()),
        Target::Emitter(i) => Item::Emitter(level.emitters[i].clone()),
        Target::Entity(i) => Item::Entity(level.entities[i].clone()),
        Target::ShipStart => unreachable!("check refuses the ship's start"),
    })
}

fn push(level: &mut LevelFile, item: Item) {
    match item {
        Item::Wall(w) => level.walls.push(w),
        Item::Pool(p) => level.pools.push(p),
        Item::Emitter(e) => level.emitters.push(e),
        Item::Entity(e) => level.entities.push(e),
    }
}

/// The last entry of the target's list.
fn last_like(level: &LevelFile, target: Target) -> Target {
    let last = list_len(level, target).0.saturating_sub(1);
    match target {
        Target::ShipStart => Target::ShipStart,
        Target::Wall(_) => Target::Wall(last),
        Target::Pool(_) => Target::Pool(last),
        Target::Emitter(_) => Target::Emitter(last),
        Target::Entity(_) => Target::Entity(last),
    }
}

fn remove(level: &mut LevelFile, target: Target) {
    match target {
        Target::Wall(i) => drop(level.walls.remove(i)),
        Target::Pool(i) => drop(level.pools.remove(i)),
        Target::Emitter(i) => drop(level.emitters.remove(i)),
        Target::Entity(i) => drop(level.entities.remove(i)),
        Target::ShipStart => {}
    }
}

fn replace(level: &mut LevelFile, target: Target, item: Item) -> Result<(), EditError> {
    check(level, target)?;
    match (target, item) {
        (Target::Wall(i), Item::Wall(w)) => level.walls[i] = w,
        (Target::Pool(i), Item::Pool(p)) => level.pools[i] = p,
        (Target::Emitter(i), Item::Emitter(e)) => level.emitters[i] = e,
        (Target::Entity(i), Item::Entity(e)) => level.entities[i] = e,
        (target, _) => return Err(format!("{target:?}: the item is of another kind")),
    }
    Ok(())
}

/// The target's points (its position, or a shape's corners and points), mutably, and its
/// direction vectors (a laser's aim, an emitter's velocity), which turn but do not move.
fn geometry(level: &mut LevelFile, target: Target) -> Result<Geometry<'_>, EditError> {
    if target != Target::ShipStart {
        check(level, target)?;
    }
    Ok(match target {
        Target::ShipStart => (vec![&mut level.ship_start], vec![]),
        Target::Wall(i) => (level.walls[i].points_mut().iter_mut().collect(), vec![]),
        Target::Pool(i) => match &mut level.pools[i].shape {
            Shape::Rect { min, max } => (vec![min, max], vec![]),
            Shape::Polygon { points } => (points.iter_mut().collect(), vec![]),
        },
        Target::Emitter(i) => {
            let e = &mut level.emitters[i];
            (vec![&mut e.pos], vec![&mut e.velocity])
        }
        Target::Entity(i) => entity_geometry(&mut level.entities[i]),
    })
}

type Geometry<'a> = (Vec<&'a mut (f32, f32)>, Vec<&'a mut (f32, f32)>);

fn entity_geometry(e: &mut EntitySpec) -> Geometry<'_> {
    match e {
        EntitySpec::Laser { pos, aim } => (vec![pos], vec![aim]),
        other => (vec![other.pos_mut()], vec![]),
    }
}

/// Where a target's anchor is (what `Move` places and `Rotate` turns about): its position, a
/// rectangle's first corner, a shape's first point; `None` when it is not there.
pub fn anchor(level: &LevelFile, target: Target) -> Option<(f32, f32)> {
    match target {
        Target::ShipStart => Some(level.ship_start),
        Target::Entity(i) => level.entities.get(i).map(|e| e.pos()),
        Target::Emitter(i) => level.emitters.get(i).map(|e| e.pos),
        Target::Pool(i) => level.pools.get(i).and_then(|p| corners(&p.shape).first().copied()),
        Target::Wall(i) => level.walls.get(i).and_then(|w| w.points().first().copied()),
    }
}

/// A pool's corners: a rectangle's four from `min` round, or the polygon's points.
pub fn corners(shape: &Shape) -> Vec<(f32, f32)> {
    match shape {
        Shape::Rect { min, max } => vec![*min, (max.0, min.1), *max, (min.0, max.1)],
        Shape::Polygon { points } => points.clone(),
    }
}

/// The anchor of a target that must be there.
fn anchor_of(level: &LevelFile, target: Target) -> Result<(f32, f32), EditError> {
    if target != Target::ShipStart {
        check(level, target)?;
    }
    anchor(level, target).ok_or_else(|| format!("{target:?} has no points"))
}

fn translate(level: &mut LevelFile, target: Target, by: (f32, f32)) -> Result<(), EditError> {
    for p in geometry(level, target)?.0 {
        *p = (p.0 + by.0, p.1 + by.1);
    }
    Ok(())
}

fn rotate(level: &mut LevelFile, target: Target, angle: f32) -> Result<(), EditError> {
    let (sin, cos) = angle.sin_cos();
    let turn = |(x, y): (f32, f32)| (x * cos - y * sin, x * sin + y * cos);
    let pivot = anchor_of(level, target)?;
    // A rectangle turns into the polygon of its corners.
    if let Target::Pool(i) = target
        && let Shape::Rect { .. } = level.pools[i].shape
    {
        level.pools[i].shape = Shape::Polygon { points: corners(&level.pools[i].shape) };
    }
    let (points, directions) = geometry(level, target)?;
    for p in points {
        let (x, y) = turn((p.0 - pivot.0, p.1 - pivot.1));
        *p = (pivot.0 + x, pivot.1 + y);
    }
    for d in directions {
        *d = turn(*d);
    }
    Ok(())
}
