//! Baking the flow back into the layout: each liquid's particles, where they have settled,
//! become its starting pools. A material's particles mark the cells of its pool lattice they
//! lie in; each row's runs of marked cells, across gaps of up to `GAP` cells (a settled liquid
//! is hex-packed, so a row of square cells has holes), are rectangles, and a run under one of
//! the same extent extends it, so a settled lake is a few dozen pools.

use crate::level::{LevelFile, MAX_POOLS, Pool, Shape};
use crate::sim::{MaterialId, ParticleWorld, Phase};

/// The level's pools with those of every liquid in `world` replaced by where its particles
/// are now; the other pools are kept as they were.
pub fn baked_pools(level: &LevelFile, world: &ParticleWorld) -> Result<Vec<Pool>, String> {
    let table = world.table();
    let liquids: Vec<MaterialId> =
        table.iter().filter(|(_, m)| m.phase == Phase::Liquid).map(|(id, _)| id).collect();
    let present: Vec<MaterialId> =
        liquids.into_iter().filter(|id| world.count_by_material()[id.index()] > 0).collect();
    let baked_names: Vec<&str> = present.iter().map(|id| table.get(*id).name.as_str()).collect();
    let mut pools: Vec<Pool> =
        level.pools.iter().filter(|p| !baked_names.contains(&p.material.as_str())).cloned().collect();
    for id in present {
        let name = &table.get(id).name;
        let spacing = level
            .pools
            .iter()
            .find(|p| &p.material == name)
            .map_or(2.0 * table.get(id).radius, |p| p.spacing);
        pools.extend(rectangles(world, id, spacing).into_iter().map(|(min, max)| Pool {
            material: name.clone(),
            shape: Shape::Rect { min, max },
            spacing,
        }));
    }
    if pools.len() > MAX_POOLS {
        return Err(format!(
            "the settled fluid makes {} pools, more than a level holds ({MAX_POOLS}); let it settle further",
            pools.len()
        ));
    }
    Ok(pools)
}

type Corners = ((f32, f32), (f32, f32));

/// Empty cells within a run that the run spans.
const GAP: i32 = 2;

/// The rectangles of `spacing` cells that `material`'s particles mark.
fn rectangles(world: &ParticleWorld, material: MaterialId, spacing: f32) -> Vec<Corners> {
    let mut cells: Vec<(i32, i32)> = world
        .positions()
        .iter()
        .zip(world.material_ids())
        .filter(|(_, m)| **m == material)
        .map(|(p, _)| ((p.y / spacing).floor() as i32, (p.x / spacing).floor() as i32))
        .collect();
    cells.sort_unstable();
    cells.dedup();
    // (first column, last column, first row, last row)
    let mut rects: Vec<(i32, i32, i32, i32)> = Vec::new();
    for (row, first, last) in runs(&cells) {
        match rects.iter_mut().find(|r| r.0 == first && r.1 == last && r.3 == row - 1) {
            Some(r) => r.3 = row,
            None => rects.push((first, last, row, row)),
        }
    }
    let at = |cells: i32| cells as f32 * spacing;
    rects.into_iter().map(|(c0, c1, r0, r1)| ((at(c0), at(r0)), (at(c1 + 1), at(r1 + 1)))).collect()
}

/// The runs of consecutive columns in sorted (row, column) cells: (row, first, last).
fn runs(cells: &[(i32, i32)]) -> Vec<(i32, i32, i32)> {
    let mut out: Vec<(i32, i32, i32)> = Vec::new();
    for &(row, col) in cells {
        match out.last_mut() {
            Some(run) if run.0 == row && col - run.2 <= GAP + 1 => run.2 = col,
            _ => out.push((row, col, col)),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_span_small_gaps_and_split_at_wide_ones_and_rows() {
        let cells = [(0, 1), (0, 2), (0, 5), (0, 9), (1, 1), (1, 2)];
        assert_eq!(runs(&cells), vec![(0, 1, 5), (0, 9, 9), (1, 1, 2)]);
    }
}
