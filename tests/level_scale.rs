//! The particle world at level scale (the level-scale issue): interactors larger than the grid's
//! cells, the small level's hash at any thread count, and the reacting scene's rock.

use glam::Vec2;
use magmaflow::sim::scenes::{self, R, mat};

fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("a thread pool").install(f)
}

/// Cells fit the fluid, not the interactors (their pairs have a pass of their own): an
/// interactor four times a particle's radius, pushed into a resting pool, must still clear a
/// hole of its own size, and report the water it touches.
#[test]
fn an_interactor_wider_than_a_cell_clears_its_whole_disc() {
    let mut s = scenes::column(30, 40);
    for _ in 0..120 {
        s.step();
    }
    let size = 4.0 * R;
    let (x, top) = ((s.interior.x0 + s.interior.x1) as f32 / 2.0, s.interior.y1 as f32 - 30.0 * 3.464);
    let h = s.world.spawn_interactor(Vec2::new(x, top - 2.0 * size), size).expect("room for it");
    // Lower it into the pool over a second, then hold it there.
    for t in 0..120 {
        let y = top - 2.0 * size + (t.min(60) as f32 / 60.0) * 8.0 * size;
        s.world.move_interactor(h, Vec2::new(x, y));
        s.step();
    }
    let centre = s.world.position(h).expect("the interactor lives");
    let water = mat("water");
    let nearest = (0..s.world.len())
        .filter(|&i| s.world.material_ids()[i] == water)
        .map(|i| s.world.positions()[i].distance(centre))
        .fold(f32::INFINITY, f32::min);
    assert!(nearest > size + R - 0.75, "water at {nearest} px from the centre of a {size} px interactor");
    assert!(s.world.contacts(h).count(water) >= 6, "touches {:?}", s.world.contacts(h));
    assert_eq!(s.world.nonfinite_count(), 0);
}

/// The small level (a lake, a spring, a ship flying through) hashes the same at 1, 2 and 3
/// threads.
#[test]
fn the_small_level_hashes_the_same_at_1_2_and_3_threads() {
    let run = |threads| {
        in_pool(threads, || {
            let mut s = scenes::small_level();
            let mut hashes = Vec::new();
            for t in 0..240 {
                s.step();
                if t % 60 == 59 {
                    hashes.push(s.world.state_hash());
                }
            }
            let touched: u32 =
                s.flyers[0].handles.iter().map(|h| s.world.contacts(*h).touched.len() as u32).sum();
            (hashes, s.world.len(), touched)
        })
    };
    let one = run(1);
    assert!(one.1 > 8_000, "the small level holds {} particles", one.1);
    for threads in [2, 3] {
        assert_eq!(run(threads), one, "{threads} threads differ from 1");
    }
}

/// Magma over water forms rock at the boundary between them and steam that leaves the water;
/// the ice pillars melt where the magma reaches them.
#[test]
fn the_reacting_scene_forms_rock_where_magma_meets_water() {
    let mut s = scenes::reacting();
    let (rock, magma, water, ice) = (mat("rock"), mat("magma"), mat("water"), mat("ice"));
    let count =
        |w: &magmaflow::sim::ParticleWorld, m: magmaflow::sim::MaterialId| w.count_by_material()[m.index()];
    let ice0 = count(&s.world, ice);
    for _ in 0..120 {
        s.step();
    }
    let w = &s.world;
    assert!(count(w, rock) > 500, "{} rock particles", count(w, rock));
    assert!(count(w, ice) < ice0, "no ice melted: {} of {ice0}", count(w, ice));
    let mean_y = |m: magmaflow::sim::MaterialId| {
        let ys: Vec<f32> =
            (0..w.len()).filter(|&i| w.material_ids()[i] == m).map(|i| w.positions()[i].y).collect();
        ys.iter().sum::<f32>() / ys.len().max(1) as f32
    };
    // Rock forms around the boundary the pools started from (y = 470; the magma, heavier,
    // sinks into the water as it reacts), and the water stays below it.
    let (yr, ym, yw) = (mean_y(rock), mean_y(magma), mean_y(water));
    assert!((390.0..550.0).contains(&yr), "rock at y {yr}, magma {ym}, water {yw}");
    assert!(yr < yw, "rock at y {yr} below the water at {yw}");
    assert_eq!(w.nonfinite_count(), 0);
    assert!(w.max_wall_penetration() <= 0.05, "penetration {}", w.max_wall_penetration());
}
