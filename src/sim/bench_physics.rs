//! Speed against error measured against physics (`bench sim`'s scenes whose right answer is
//! known): a resting water column of 25 to 200 layers (the volume the bottom loses against the
//! top, the incompressibility error the radius bias exists to fix, and the surface against the
//! uncompressed height), a tank draining through a hole (the jet against Torricelli's
//! √(2gh), the drain time against the ideal orifice's), two water blocks at 80 and 20 °C side
//! by side (the gap's decay against the exponential of the conductance model across their
//! interface, and the heat kept), and a projectile against its closed form at fixed and
//! varying tick lengths; each at every substep count and radius-bias rate of the sweep, with
//! the ms per frame.

use super::Handle;
use super::bench::{in_pool, median};
use super::config::SimConfig;
use super::scenes::{self, R, ROW, Scene, WALL, mat};
use crate::field::Rect;
use glam::{DVec2, Vec2};
use serde::Serialize;
use std::time::Instant;

#[derive(Clone, Debug, Serialize)]
pub struct PhysicsRow {
    pub scene: String,
    /// The setting: substeps and bias rate.
    pub knob: String,
    pub particles: usize,
    pub threads: usize,
    pub substeps: u32,
    /// Median wall time of a tick over the measured stretch (ms).
    pub ms_per_frame: f64,
    /// Each error against the physics, by name.
    pub errors: Vec<(String, f64)>,
}

impl PhysicsRow {
    /// A row at `knob` on one thread (`run` sets the threads of the scenes it ran on more).
    fn new(
        scene: impl Into<String>,
        knob: Knob,
        particles: usize,
        ms: Vec<f64>,
        errors: Vec<(&str, f64)>,
    ) -> Self {
        let errors = errors.into_iter().map(|(name, e)| (name.to_string(), e)).collect();
        let (knob_name, substeps) = (knob.name(), knob.substeps);
        PhysicsRow {
            scene: scene.into(),
            knob: knob_name,
            particles,
            threads: 1,
            substeps,
            ms_per_frame: median(ms),
            errors,
        }
    }
}

/// A setting of the sweep: substeps and the bias's expansion rate (its contraction is four times).
#[derive(Clone, Copy, Debug)]
pub struct Knob {
    pub substeps: u32,
    pub bias_rate: f32,
}

impl Knob {
    pub const DEFAULT: Knob = Knob { substeps: 4, bias_rate: 0.12 };

    /// Every setting of the sweep (the accuracy knobs' table).
    pub fn sweep() -> Vec<Knob> {
        let rates = [0.06, 0.12, 0.48];
        [2, 4, 8]
            .into_iter()
            .flat_map(|substeps| rates.map(|bias_rate| Knob { substeps, bias_rate }))
            .collect()
    }

    fn apply(self, c: &mut SimConfig) {
        c.substeps = self.substeps;
        c.bias_expand = self.bias_rate;
        c.bias_contract = 4.0 * self.bias_rate;
        // The solver's own accuracy: a sleeping column would read as exactly at rest.
        c.sleep_after = 0;
    }

    fn name(self) -> String {
        format!("substeps {}, bias rate {}/s", self.substeps, self.bias_rate)
    }
}

/// The named scenes among `wanted` (all four when empty) at each of `knobs`, on `threads`.
pub fn run(wanted: &[String], knobs: &[Knob], threads: usize) -> Vec<PhysicsRow> {
    let wants = |s: &str| wanted.is_empty() || wanted.iter().any(|w| w == s);
    let mut rows = Vec::new();
    for &knob in knobs {
        if wants("hydrostatic") {
            rows.extend([25, 50, 100, 200].map(|layers| in_pool(threads, || hydrostatic(layers, knob))));
        }
        if wants("torricelli") {
            rows.push(in_pool(threads, || torricelli(knob)));
        }
        if wants("conduction") {
            rows.push(in_pool(threads, || conduction(knob)));
        }
        if wants("ballistic") {
            rows.push(ballistic(knob, false));
            rows.push(ballistic(knob, true));
        }
    }
    rows.iter_mut().filter(|r| r.particles > 1).for_each(|r| r.threads = threads);
    rows
}

/// One tick of `s`, timed (ms).
fn timed_step(s: &mut Scene) -> f64 {
    let t = Instant::now();
    s.step();
    t.elapsed().as_secs_f64() * 1e3
}

/// A 30-wide column of `layers` settled (6 ticks a layer, at least 10 s): how much less room a
/// particle has in the bottom fifth than in the top fifth, and the surface against the rest
/// packing's height.
fn hydrostatic(layers: usize, knob: Knob) -> PhysicsRow {
    let mut s = scenes::column(layers, 30);
    knob.apply(s.world.config_mut());
    let settle = (6 * layers).max(600);
    let ms: Vec<f64> = (0..settle).map(|_| timed_step(&mut s)).collect();
    let mut ys: Vec<f32> = s.world.positions().iter().map(|p| p.y).collect();
    ys.sort_by(f32::total_cmp);
    let fifth = ys.len() / 5;
    // Room per particle in a band: the band's height over its count (the same count each).
    let room = |band: &[f32]| (band[band.len() - 1] - band[0]) as f64 / band.len() as f64;
    let (top, bottom) = (room(&ys[..fifth]), room(&ys[ys.len() - fifth..]));
    let rest = s.rest_height.expect("a column has a rest height") as f64;
    let height = s.world.fluid_height(s.interior) as f64;
    PhysicsRow::new(
        format!("hydrostatic {layers} layers"),
        knob,
        s.world.len(),
        ms[ms.len() - 60..].to_vec(),
        vec![
            ("bottom volume vs top", bottom / top - 1.0),
            ("height vs uncompressed", (height - rest) / rest),
        ],
    )
}

/// Tank width, px, and the hole's height at the foot of its right wall.
const TANK: f32 = 120.0;
const HOLE: f32 = 24.0;

/// A 120 px wide tank of water 150 px deep draining through a 24 px hole (six diameters) at the
/// foot of its right wall into a basin: the jet's mean speed in the hole over the first second
/// against √(2gh) of the head above the hole's middle, the time until the surface reaches the
/// hole against the ideal orifice's `(W / a) √(2 h₀ / g)` (run for three times that at most),
/// and the share of the first head left at the end.
fn torricelli(knob: Knob) -> PhysicsRow {
    let mut s = scenes::empty("torricelli", 600, 260, SimConfig::default(), 8_000);
    knob.apply(s.world.config_mut());
    let (x0, floor) = (s.interior.x0 as f32, s.interior.y1 as f32);
    let wall_x = x0 + TANK;
    let mut walls = s.world.walls().clone();
    walls.fill_rect(Rect::new(wall_x as u32, s.interior.y0, wall_x as u32 + 6, (floor - HOLE) as u32), true);
    s.world.set_walls(walls);
    let cols = ((TANK - R) / (2.0 * R)) as usize;
    scenes::hex_block(&mut s.world, mat("water"), x0 + R, floor - R, cols, (150.0 / ROW) as usize, None);
    let g = s.world.config().gravity.y as f64;
    let tank = Rect::new(s.interior.x0, s.interior.y0, wall_x as u32, s.interior.y1);
    let head = |s: &Scene| (floor - HOLE * 0.5) as f64 - (floor - s.world.fluid_height(tank)) as f64;
    let h0 = head(&s);
    let ideal = (TANK / HOLE) as f64 * (2.0 * h0 / g).sqrt();
    let dt = s.world.config().tick_dt() as f64;
    let (mut ratios, mut ms, mut drained) = (Vec::new(), Vec::new(), None);
    for tick in 1..=(3.0 * ideal / dt) as usize {
        ms.push(timed_step(&mut s));
        if (10..70).contains(&tick) {
            ratios.extend(jet_speed(&s, wall_x, floor).map(|v| v / (2.0 * g * head(&s).max(0.0)).sqrt()));
        }
        if head(&s) < HOLE as f64 * 0.5 {
            drained = Some(tick as f64 * dt);
            break;
        }
    }
    let jet = ratios.iter().sum::<f64>() / ratios.len().max(1) as f64;
    let left = head(&s).max(0.0) / h0;
    PhysicsRow::new(
        "torricelli",
        knob,
        s.world.len(),
        ms,
        vec![
            ("jet vs sqrt(2gh)", jet - 1.0),
            // NaN: it did not drain within three times the ideal time.
            ("drain time vs ideal orifice", drained.map_or(f64::NAN, |t| t / ideal - 1.0)),
            ("head left at the end", left),
        ],
    )
}

/// The mean horizontal speed (px/s) of the particles in the hole, if any are there.
fn jet_speed(s: &Scene, wall_x: f32, floor: f32) -> Option<f64> {
    let dt = s.world.config().tick_dt() as f64;
    let prev = s.world.previous_positions();
    let speeds: Vec<f64> = s
        .world
        .positions()
        .iter()
        .zip(&prev)
        .filter(|(p, _)| (wall_x..wall_x + 6.0).contains(&p.x) && p.y > floor - HOLE)
        .map(|(p, q)| (p.x - q.x) as f64 / dt)
        .collect();
    (!speeds.is_empty()).then(|| speeds.iter().sum::<f64>() / speeds.len() as f64)
}

/// Two water columns one particle wide and 40 high side by side between walls, the left at
/// 80 °C and the right at 20 °C, until the gap is a tenth of its first: the decay rate of the gap between their mean
/// temperatures against the exponential of the exchange model across their interface (`heat.rs`:
/// the pairs that straddle it, each `k w`, w = 1 - d / reach, over both columns' heat
/// capacities, the pairs taken each tick; lumped, as if each column were at one temperature,
/// which the hex packing does not quite keep: every other particle of a column has one
/// neighbour across instead of three), and the heat gained or lost against the heat that moved.
fn conduction(knob: Knob) -> PhysicsRow {
    let width = scenes::hex_width(2).ceil() as u32 + 2 * WALL;
    let mut s = scenes::empty("conduction", width, 180, SimConfig::default(), 100);
    knob.apply(s.world.config_mut());
    let (water, x0, floor) = (mat("water"), s.interior.x0 as f32 + R, s.interior.y1 as f32 - R);
    scenes::hex_block(&mut s.world, water, x0, floor, 1, 40, Some(80.0));
    let hot: Vec<_> = (0..s.world.len()).filter_map(|k| s.world.handle_at(k)).collect();
    scenes::hex_block(&mut s.world, water, x0 + 2.0 * R, floor, 1, 40, Some(20.0));
    let cold: Vec<_> =
        (0..s.world.len()).filter_map(|k| s.world.handle_at(k)).filter(|h| !hot.contains(h)).collect();
    let table = s.world.table();
    let m = table.get(water);
    let capacity = (m.mass * m.heat_capacity) as f64;
    let cut = 2.0 * m.radius * (1.0 + s.world.config().bias_max);
    let k = table.conductance(water, water) as f64;
    let at = |s: &Scene, h| s.world.position(h).expect("water stays");
    // The interface's conductance: every straddling pair within the reach, weighted.
    let interface = |s: &Scene| -> f64 {
        let pairs = hot.iter().flat_map(|&a| cold.iter().map(move |&b| (a, b)));
        pairs
            .map(|(a, b)| at(s, a).distance(at(s, b)))
            .filter(|&d| d < cut)
            .map(|d| k * (1.0 - d / cut) as f64)
            .sum()
    };
    let mut g_sum = 0.0;
    let per_capacity = 1.0 / (hot.len() as f64 * capacity) + 1.0 / (cold.len() as f64 * capacity);
    let mean = |s: &Scene, hs: &[Handle]| {
        hs.iter().map(|&h| s.world.temperatures()[s.world.slot(h).expect("kept")] as f64).sum::<f64>()
            / hs.len() as f64
    };
    let (gap0, heat0, hot0) = (mean(&s, &hot) - mean(&s, &cold), s.world.total_heat(), mean(&s, &hot));
    // Until the gap falls to a tenth (or 10 s): past that it nears the heat stage's quiet
    // threshold (a hundredth of a degree), below which pairs are left out.
    let (mut ms, mut gap) = (Vec::new(), gap0);
    while gap > 0.1 * gap0 && ms.len() < 600 {
        g_sum += interface(&s);
        ms.push(timed_step(&mut s));
        gap = mean(&s, &hot) - mean(&s, &cold);
    }
    let rate = (gap0 / gap).ln() / (ms.len() as f64 * s.world.config().tick_dt() as f64);
    // The columns settle as they exchange: the model's rate with the interface of each tick.
    let predicted = g_sum / ms.len() as f64 * per_capacity;
    let moved = hot.len() as f64 * capacity * (hot0 - mean(&s, &hot));
    PhysicsRow::new(
        "conduction",
        knob,
        s.world.len(),
        ms,
        vec![
            ("gap decay rate vs interface model", rate / predicted - 1.0),
            ("heat gained vs heat moved", (s.world.total_heat() - heat0) / moved),
        ],
    )
}

/// A particle thrown up and across under a weak gravity for 600 ticks (so it stays below the
/// step's speed bound): its largest distance from the closed form, px, at 1/60 s ticks or at
/// ticks from half to one and a half of that.
fn ballistic(knob: Knob, varying: bool) -> PhysicsRow {
    let mut s = scenes::empty("ballistic", 600, 520, SimConfig::serial(), 4);
    knob.apply(s.world.config_mut());
    s.world.config_mut().gravity = Vec2::new(0.0, 30.0);
    let (x0, v0) = (Vec2::new(40.0, 480.0), Vec2::new(50.0, -150.0));
    let h = s.world.spawn(mat("water"), x0, v0).expect("room for one");
    let g = s.world.config().gravity.as_dvec2();
    let (mut t, mut worst, mut ms) = (0.0f64, 0.0f64, Vec::new());
    for k in 0..600 {
        let dt = if varying { [1.0, 0.5, 1.5, 0.75, 1.25, 0.6][k % 6] / 60.0 } else { 1.0 / 60.0 };
        let start = Instant::now();
        s.world.step_dt(dt);
        ms.push(start.elapsed().as_secs_f64() * 1e3);
        t += dt as f64;
        let exact = x0.as_dvec2() + v0.as_dvec2() * t + g * (0.5 * t * t);
        let got: DVec2 = s.world.position(h).expect("it stays").as_dvec2();
        worst = worst.max(got.distance(exact));
    }
    let how = if varying { "varying ticks" } else { "1/60 s ticks" };
    PhysicsRow::new(format!("ballistic, {how}"), knob, 1, ms, vec![("largest position error (px)", worst)])
}

pub fn format_table(rows: &[PhysicsRow]) -> String {
    let mut out = String::from(
        "| scene | knob | particles | ms/frame | error against physics |\n|---|---|---|---|---|\n",
    );
    for r in rows {
        let errors: Vec<String> = r.errors.iter().map(|(name, e)| format!("{name} {e:+.2e}")).collect();
        out.push_str(&format!(
            "| {} | {} | {} | {:.3} | {} |\n",
            r.scene,
            r.knob,
            r.particles,
            r.ms_per_frame,
            errors.join("; ")
        ));
    }
    out
}
