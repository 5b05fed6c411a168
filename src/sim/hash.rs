//! State hash for replays and determinism tests (DESIGN.md "Replays"; NUMERICS "Determinism"):
//! xxh3 over every particle array in array order, floats by `to_bits` with NaN made canonical
//! and -0.0 folded into 0.0, then the counters, the material counts, the handle table and the
//! walls: every field of the persistent state. Any divergence in any of them changes it.

use super::world::ParticleWorld;
use glam::Vec2;
use xxhash_rust::xxh3::Xxh3;

#[inline]
fn canon(x: f32) -> u32 {
    if x.is_nan() {
        0x7FC0_0000
    } else if x == 0.0 {
        0
    } else {
        x.to_bits()
    }
}

/// Feeds 32-bit words through a small buffer (one `update` per 1,024 words).
struct Words {
    h: Xxh3,
    buf: Vec<u8>,
}

impl Words {
    fn put(&mut self, w: u32) {
        self.buf.extend_from_slice(&w.to_le_bytes());
        if self.buf.len() >= 4096 {
            self.h.update(&self.buf);
            self.buf.clear();
        }
    }
    fn floats(&mut self, xs: &[f32]) {
        xs.iter().for_each(|&x| self.put(canon(x)));
    }
    fn vecs(&mut self, xs: &[Vec2]) {
        xs.iter().for_each(|v| {
            self.put(canon(v.x));
            self.put(canon(v.y));
        });
    }
    fn finish(mut self) -> u64 {
        self.h.update(&self.buf);
        self.h.digest()
    }
}

impl ParticleWorld {
    pub fn state_hash(&self) -> u64 {
        let p = &self.state.particles;
        let mut w = Words { h: Xxh3::new(), buf: Vec::with_capacity(4096) };
        w.vecs(&p.pos);
        w.vecs(&p.vel);
        w.floats(&p.bias);
        p.material.iter().for_each(|m| w.put(m.0 as u32));
        w.floats(&p.enthalpy);
        w.floats(&p.temperature);
        w.floats(&p.life);
        w.floats(&p.impact);
        w.vecs(&p.uv);
        p.flags.iter().for_each(|&f| w.put(f as u32));
        p.handle.iter().for_each(|&h| w.put(h));
        let st = &self.state;
        let counters = [
            p.len() as u64,
            st.tick,
            st.refused,
            st.spawned,
            st.removed_nonfinite,
            st.sleepers as u64,
            st.thermal_dirty as u64,
        ];
        for c in counters {
            w.put(c as u32);
            w.put((c >> 32) as u32);
        }
        w.put(canon(st.dt_prev));
        st.counts.iter().for_each(|&c| w.put(c));
        p.handles.hash_into(&mut |x| w.put(x));
        for bits in st.walls.bits().chunks(32) {
            w.put(bits.iter().enumerate().fold(0, |m, (i, &b)| m | ((b as u32) << i)));
        }
        self.state.events.reactions.iter().for_each(|&c| w.put(c));
        w.put(self.state.events.explosions.len() as u32);
        w.finish()
    }

    /// Non-finite values in the float arrays (0 in a healthy world).
    pub fn nonfinite_count(&self) -> usize {
        let p = &self.state.particles;
        let v = |xs: &[Vec2]| xs.iter().filter(|v| !v.is_finite()).count();
        let f = |xs: &[f32]| xs.iter().filter(|x| x.is_nan() || x.is_infinite() && **x < 0.0).count();
        // `life` is +inf for materials that never dissipate, so only NaN and -inf count there.
        v(&p.pos)
            + v(&p.vel)
            + v(&p.uv)
            + [&p.bias, &p.enthalpy, &p.temperature, &p.impact]
                .iter()
                .map(|x| x.iter().filter(|x| !x.is_finite()).count())
                .sum::<usize>()
            + f(&p.life)
    }
}

#[cfg(test)]
mod tests {
    use super::canon;

    #[test]
    fn hash_words_are_canonical() {
        assert_eq!(canon(-0.0), canon(0.0));
        assert_eq!(canon(f32::NAN), canon(-f32::NAN));
        assert_ne!(canon(1.0), canon(-1.0));
    }
}
