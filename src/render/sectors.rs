//! The particle vertex array: ONE instance buffer for every particle type, divided into typed
//! sectors of at most [`SECTOR_SIZE`] particles, each sector holding a single phase.
//!
//! Source: GDC 2010 PixelJunk Shooter talk, Episode 2 "Fluid rendering": "three different vertex
//! arrays for three particle types with 30,000 particles each is a waste; one vertex array can be
//! used for all three types"; "the vertex array is 64 sectors, each sector contains one particle
//! type, max 512 particles per sector". We keep 512-particle sectors but let the sector count grow
//! with the particle count (131,072 particles need 256+ sectors). Sectors of one phase are laid
//! out consecutively, so each phase is drawn with one instanced draw over its sector range.
//! Built by a stable counting sort: particle order within a phase is preserved (deterministic).

use super::scene::{MaterialLook, ParticleSlices, Phase};

/// Particles per sector, as in the talk.
pub const SECTOR_SIZE: usize = 512;

/// One particle as the splat vertex stage reads it (24 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct SplatInstance {
    pub prev: [f32; 2],
    pub pos: [f32; 2],
    /// Material colour, sRGB 8-bit, alpha = opacity.
    pub color: [u8; 4],
    /// Flow u, flow v, heat, refraction strength as unorm8.
    pub extra: [u8; 4],
}

/// A contiguous run of instances of one phase.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Sector {
    pub phase: Phase,
    /// First instance index in the buffer.
    pub start: u32,
    /// Particles in the sector, 1..=SECTOR_SIZE.
    pub len: u32,
}

/// The vertex array and its sector table, reused from frame to frame.
#[derive(Default)]
pub struct SectorArray {
    pub instances: Vec<SplatInstance>,
    pub sectors: Vec<Sector>,
    /// Instance range per phase (sectors of a phase are consecutive).
    pub ranges: [std::ops::Range<u32>; 3],
}

/// Unknown materials draw in a colour nobody would pick on purpose.
const MISSING: MaterialLook = MaterialLook { rgba: [1.0, 0.0, 1.0, 1.0], refraction: 0.0 };

/// A material's look, or [`MISSING`]'s for one the palette does not have.
fn look(palette: &[MaterialLook], material: u8) -> &MaterialLook {
    palette.get(usize::from(material)).unwrap_or(&MISSING)
}

/// A material's colour as the vertex stages read it: sRGB 8-bit, alpha = opacity.
pub fn rgba8(palette: &[MaterialLook], material: u8) -> [u8; 4] {
    look(palette, material).rgba.map(unorm8)
}

fn unorm8(x: f32) -> u8 {
    // NaN maps to 0 (`as` saturates), so bad input cannot produce garbage bytes.
    (x.clamp(0.0, 1.0) * 255.0 + 0.5) as u8
}

impl SectorArray {
    /// Rebuilds from the frame's particles.
    pub fn build(&mut self, particles: &ParticleSlices<'_>, palette: &[MaterialLook]) {
        let n = particles.len();
        let mut counts = [0usize; 3];
        for &phase in &particles.phase[..n] {
            counts[phase.index()] += 1;
        }
        // Each phase starts on a sector boundary, so no sector mixes types.
        let mut starts = [0usize; 3];
        let mut next_sector = 0usize;
        self.sectors.clear();
        for phase in Phase::ALL {
            let k = phase.index();
            starts[k] = next_sector * SECTOR_SIZE;
            let sectors = counts[k].div_ceil(SECTOR_SIZE);
            for s in 0..sectors {
                let len = (counts[k] - s * SECTOR_SIZE).min(SECTOR_SIZE);
                self.sectors.push(Sector {
                    phase,
                    start: ((next_sector + s) * SECTOR_SIZE) as u32,
                    len: len as u32,
                });
            }
            self.ranges[k] = starts[k] as u32..(starts[k] + counts[k]) as u32;
            next_sector += sectors;
        }
        self.instances.clear();
        self.instances.resize(next_sector * SECTOR_SIZE, SplatInstance::default());
        let mut cursor = starts;
        for i in 0..n {
            let k = particles.phase[i].index();
            let look = look(palette, particles.material[i]);
            let uv = particles.flow_uv[i];
            self.instances[cursor[k]] = SplatInstance {
                prev: particles.prev_pos[i],
                pos: particles.pos[i],
                color: look.rgba.map(unorm8),
                extra: [unorm8(uv[0]), unorm8(uv[1]), unorm8(particles.heat[i]), unorm8(look.refraction)],
            };
            cursor[k] += 1;
        }
    }

    /// Instances of one phase, as a draw range.
    pub fn range(&self, phase: Phase) -> std::ops::Range<u32> {
        self.ranges[phase.index()].clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_sector_holds_one_phase_and_at_most_512() {
        let n = 1500;
        let phase: Vec<Phase> = (0..n)
            .map(|i| match i % 5 {
                0 => Phase::Gas,
                1 | 2 => Phase::Liquid,
                _ => Phase::Solid,
            })
            .collect();
        let pos: Vec<[f32; 2]> = (0..n).map(|i| [i as f32, 0.0]).collect();
        let uv = vec![[0.25, 0.75]; n];
        let heat = vec![0.5; n];
        let material = vec![0u8; n];
        let palette = [MaterialLook::from_rgba8([10, 20, 30, 255], 1.0)];
        let slices = ParticleSlices {
            pos: &pos,
            prev_pos: &pos,
            phase: &phase,
            material: &material,
            flow_uv: &uv,
            heat: &heat,
        };
        let mut a = SectorArray::default();
        a.build(&slices, &palette);
        // 600 solid, 600 liquid, 300 gas -> 2 + 2 + 1 sectors.
        assert_eq!(a.sectors.len(), 5);
        assert_eq!(a.instances.len(), 5 * SECTOR_SIZE);
        for s in &a.sectors {
            assert!(s.len as usize <= SECTOR_SIZE && s.len > 0);
            assert_eq!(s.start as usize % SECTOR_SIZE, 0);
        }
        assert_eq!(a.range(Phase::Solid), 0..600);
        assert_eq!(a.range(Phase::Liquid), 1024..1624);
        assert_eq!(a.range(Phase::Gas), 2048..2348);
        // Order within a phase is the input order: the first gas particle is particle 0.
        assert_eq!(a.instances[2048].pos, [0.0, 0.0]);
        assert_eq!(a.instances[2049].pos, [5.0, 0.0]);
        assert_eq!(a.instances[0].extra, [64, 191, 128, 255]);
        assert_eq!(a.instances[0].color, [10, 20, 30, 255]);
    }

    #[test]
    fn unknown_material_and_nan_heat_do_not_panic() {
        let pos = [[1.0, 2.0]];
        let slices = ParticleSlices {
            pos: &pos,
            prev_pos: &pos,
            phase: &[Phase::Liquid],
            material: &[200],
            flow_uv: &[[f32::NAN, 2.0]],
            heat: &[f32::NAN],
        };
        let mut a = SectorArray::default();
        a.build(&slices, &[]);
        assert_eq!(a.instances[0].color, [255, 0, 255, 255]);
        assert_eq!(a.instances[0].extra, [0, 255, 0, 0]);
        assert_eq!(a.range(Phase::Liquid), 0..1);
        assert!(a.range(Phase::Gas).is_empty());
    }
}
