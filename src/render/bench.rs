//! Render benchmark: N frames of named synthetic scenes with 131,072 particles at given sizes
//! (1280x720 and 1920x1080 by default), reporting milliseconds per pass. GPU timestamp queries
//! are used when the device has `TIMESTAMP_QUERY` + `TIMESTAMP_QUERY_INSIDE_ENCODERS`; otherwise
//! each pass is submitted alone and timed on the CPU around submit + poll (the row says which).
//!
//! Source: the GDC 2010 PixelJunk Shooter talk budgets its fluid renderer for about 30,000
//! particles on PS3 (Episode 2 "upper particle limit is approx 30,000"); we measure the same
//! pass chain at four times that. Results are reported, never asserted.

use super::gpu::RenderError;
use super::graph::TimingMode;
use super::renderer::Renderer;
use super::scene::Phase;
use super::synthetic::{self, SyntheticScene, WATER};

/// Particles in every benchmark scene.
pub const PARTICLES: usize = 131_072;
/// The default sizes.
pub const SIZES: [[u32; 2]; 2] = [[1280, 720], [1920, 1080]];

/// One pass of one scene at one size.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct RenderBenchRow {
    pub scene: &'static str,
    pub width: u32,
    pub height: u32,
    pub particles: usize,
    pub frames: u32,
    /// Pass name, or "total" for the sum over passes.
    pub pass: &'static str,
    pub median_ms: f64,
    pub min_ms: f64,
    pub max_ms: f64,
    pub timing: TimingMode,
    pub adapter: String,
}

/// Scene names [`run`] renders.
pub const SCENES: [&str; 2] = ["cave", "water"];

/// A named scene with exactly `n` particles.
pub fn scene(name: &str, size: [u32; 2], n: usize) -> SyntheticScene {
    let mut s = match name {
        "water" => {
            let mut s = synthetic::cave(size, n, 21);
            // Everything liquid water: the one-phase, refracting worst case for the liquid chain.
            s.phase.iter_mut().for_each(|p| *p = Phase::Liquid);
            s.material.iter_mut().for_each(|m| *m = WATER);
            s
        }
        _ => synthetic::cave(size, n, 20),
    };
    let [w, h] = size;
    while s.len() < n {
        let (a, b) = (s.rng.unit(), s.rng.unit());
        s.push(
            [w as f32 * (0.1 + 0.8 * a), h as f32 * (0.1 + 0.3 * b)],
            [0.0, 2.0],
            Phase::Liquid,
            WATER,
            0.0,
        );
    }
    for v in [&mut s.pos, &mut s.prev, &mut s.uv] {
        v.truncate(n);
    }
    s.phase.truncate(n);
    s.material.truncate(n);
    s.heat.truncate(n);
    s
}

/// Median, minimum and maximum: the median, because a shared machine's outliers are one-sided.
pub fn stats(samples: &[f64]) -> (f64, f64, f64) {
    let mut sorted = samples.to_vec();
    sorted.sort_by(f64::total_cmp);
    let median = sorted.get(sorted.len() / 2).copied().unwrap_or(0.0);
    (median, sorted.first().copied().unwrap_or(0.0), sorted.last().copied().unwrap_or(0.0))
}

/// Renders `frames` timed frames (after one untimed warm-up) of every scene at every size.
pub fn run(frames: u32, sizes: &[[u32; 2]]) -> Result<Vec<RenderBenchRow>, RenderError> {
    let mut rows = Vec::new();
    for &size in sizes {
        let mut renderer = Renderer::new_headless(size)?;
        let view = renderer.headless_view()?;
        let adapter = format!("{} ({})", renderer.gpu().adapter_name, renderer.gpu().backend);
        for name in SCENES {
            let mut s = scene(name, size, PARTICLES);
            renderer.reset_history();
            renderer.render(&s.frame(), &view);
            let mut per_pass: Vec<(&'static str, Vec<f64>)> = Vec::new();
            let mut totals = Vec::new();
            let mut mode = TimingMode::CpuSubmitPoll;
            for _ in 0..frames {
                s.advance(0.2);
                let Some(t) = renderer.render_timed(&s.frame(), &view) else {
                    continue;
                };
                mode = t.mode;
                totals.push(t.passes.iter().map(|p| p.1).sum());
                for (pass, ms) in t.passes {
                    match per_pass.iter_mut().find(|(p, _)| *p == pass) {
                        Some((_, v)) => v.push(ms),
                        None => per_pass.push((pass, vec![ms])),
                    }
                }
            }
            per_pass.push(("total", totals));
            for (pass, samples) in per_pass {
                let (median_ms, min_ms, max_ms) = stats(&samples);
                rows.push(RenderBenchRow {
                    scene: name,
                    width: size[0],
                    height: size[1],
                    particles: s.len(),
                    frames,
                    pass,
                    median_ms,
                    min_ms,
                    max_ms,
                    timing: mode,
                    adapter: adapter.clone(),
                });
            }
        }
    }
    Ok(rows)
}

/// The rows as a markdown table.
pub fn markdown(rows: &[RenderBenchRow]) -> String {
    let mut out = String::from(
        "| scene | size | particles | pass | median ms | min ms | max ms | timing |\n|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        out.push_str(&format!(
            "| {} | {}x{} | {} | {} | {:.3} | {:.3} | {:.3} | {:?} |\n",
            r.scene, r.width, r.height, r.particles, r.pass, r.median_ms, r.min_ms, r.max_ms, r.timing
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bench_scenes_have_exactly_the_particle_count() {
        for name in SCENES {
            let s = scene(name, [320, 180], 5000);
            assert_eq!(s.len(), 5000, "{name}");
            assert_eq!(s.frame().particles.len(), 5000);
        }
        let water = scene("water", [320, 180], 2000);
        assert!(water.phase.iter().all(|&p| p == Phase::Liquid));
    }

    #[test]
    fn stats_and_table_format() {
        assert_eq!(stats(&[9.0, 1.0, 3.0]), (3.0, 1.0, 9.0), "the median, not the mean (4.33)");
        assert_eq!(stats(&[]), (0.0, 0.0, 0.0));
        let row = RenderBenchRow {
            scene: "cave",
            width: 2,
            height: 1,
            particles: 3,
            frames: 1,
            pass: "total",
            median_ms: 1.0,
            min_ms: 0.5,
            max_ms: 1.5,
            timing: TimingMode::CpuSubmitPoll,
            adapter: "x".into(),
        };
        let json = serde_json::to_string(&row).unwrap_or_default();
        assert!(
            json.contains("\"pass\":\"total\"") && json.contains("\"timing\":\"CpuSubmitPoll\""),
            "{json}"
        );
        let t = markdown(&[row]);
        assert!(t.contains("| cave | 2x1 | 3 | total | 1.000 | 0.500 | 1.500 | CpuSubmitPoll |"));
    }
}
