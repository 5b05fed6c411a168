//! The game's state hash: every simulation component in stable-id order, floats by their bits
//! (NaN and -0.0 made canonical), through xxh3. Replays and determinism tests compare it.

use xxhash_rust::xxh3::Xxh3;

/// Feeds values into one xxh3 stream in a fixed, documented encoding.
#[derive(Default)]
pub struct StateHasher(Xxh3);

impl StateHasher {
    pub fn f32(&mut self, v: f32) {
        self.0.update(&canonical_bits(v).to_le_bytes());
    }

    pub fn vec2(&mut self, v: glam::Vec2) {
        self.f32(v.x);
        self.f32(v.y);
    }

    /// A length-prefixed byte string.
    pub fn bytes(&mut self, b: &[u8]) {
        self.u64(b.len() as u64);
        self.0.update(b);
    }

    pub fn u64(&mut self, v: u64) {
        self.0.update(&v.to_le_bytes());
    }

    pub fn finish(&self) -> u64 {
        self.0.digest()
    }
}

/// One bit pattern per value: every NaN hashes alike, and -0.0 like 0.0.
pub fn canonical_bits(v: f32) -> u32 {
    if v.is_nan() {
        f32::NAN.to_bits()
    } else if v == 0.0 {
        0
    } else {
        v.to_bits()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nan_and_signed_zero_hash_canonically() {
        assert_eq!(canonical_bits(-0.0), canonical_bits(0.0));
        assert_eq!(canonical_bits(f32::from_bits(0x7fc0_0001)), canonical_bits(f32::NAN));
        assert_ne!(canonical_bits(1.0), canonical_bits(-1.0));
    }
}
