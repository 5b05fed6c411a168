//! Arithmetic written once for one particle (`f32`) or four side by side (glam's `Vec4`, SSE2
//! on x86-64): a per-particle law generic over `Lane` runs four particles per set of vector
//! instructions where they take the same path, and one at a time where they do not, with the
//! same IEEE operations in the same order lane by lane, so both give the same bits (no fused
//! multiply-add; IEEE square roots and divisions are correctly rounded in every form).

use glam::{BVec4A, Vec2, Vec4};
use std::ops::{Add, Div, Mul, Sub};

/// One value per particle: a single `f32`, or four of them in a `Vec4`.
pub trait Lane:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self>
{
    /// Per-lane truth values (`bool`, or a vector mask).
    type Mask: Copy;
    fn splat(v: f32) -> Self;
    fn sqrt(self) -> Self;
    /// `self > other`, lane by lane (false where either is NaN).
    fn gt(self, other: Self) -> Self::Mask;
    /// `if mask { a } else { b }`, lane by lane.
    fn select(mask: Self::Mask, a: Self, b: Self) -> Self;
}

impl Lane for f32 {
    type Mask = bool;
    #[inline(always)]
    fn splat(v: f32) -> Self {
        v
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f32::sqrt(self)
    }
    #[inline(always)]
    fn gt(self, other: Self) -> bool {
        self > other
    }
    #[inline(always)]
    fn select(mask: bool, a: Self, b: Self) -> Self {
        if mask { a } else { b }
    }
}

impl Lane for Vec4 {
    type Mask = BVec4A;
    #[inline(always)]
    fn splat(v: f32) -> Self {
        Vec4::splat(v)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        sqrt4(self)
    }
    #[inline(always)]
    fn gt(self, other: Self) -> BVec4A {
        self.cmpgt(other)
    }
    #[inline(always)]
    fn select(mask: BVec4A, a: Self, b: Self) -> Self {
        Vec4::select(mask, a, b)
    }
}

/// The four square roots in one instruction where the CPU has one (SSE on x86-64; glam's
/// `Vec4::sqrt` takes them lane by lane). IEEE square roots are correctly rounded, so both give
/// the same bits.
#[inline(always)]
pub fn sqrt4(v: Vec4) -> Vec4 {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: SSE is part of every x86-64 CPU (the baseline target).
    return unsafe { std::arch::x86_64::_mm_sqrt_ps(v.into()) }.into();
    #[cfg(not(target_arch = "x86_64"))]
    return v.sqrt();
}

/// A 2D vector of lanes: one particle's (`Xy<f32>`) or four particles' x and y.
#[derive(Clone, Copy, Debug)]
pub struct Xy<L> {
    pub x: L,
    pub y: L,
}

impl<L: Lane> Xy<L> {
    #[inline(always)]
    pub fn splat(v: Vec2) -> Self {
        Xy { x: L::splat(v.x), y: L::splat(v.y) }
    }

    #[inline(always)]
    pub fn scale(self, s: L) -> Self {
        Xy { x: self.x * s, y: self.y * s }
    }

    /// `x² + y²`, as glam's `Vec2::length_squared` sums it.
    #[inline(always)]
    pub fn length_squared(self) -> L {
        self.x * self.x + self.y * self.y
    }

    /// Clamped to length `max` (scaled by `max / length` when longer).
    #[inline(always)]
    pub fn clamp_len(self, max: L) -> Self {
        let l2 = self.length_squared();
        let short = self.scale(max / l2.sqrt());
        Xy {
            x: L::select(l2.gt(max * max), short.x, self.x),
            y: L::select(l2.gt(max * max), short.y, self.y),
        }
    }
}

impl<L: Lane> Add for Xy<L> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Xy { x: self.x + o.x, y: self.y + o.y }
    }
}

impl<L: Lane> Sub for Xy<L> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Xy { x: self.x - o.x, y: self.y - o.y }
    }
}

impl From<Vec2> for Xy<f32> {
    #[inline(always)]
    fn from(v: Vec2) -> Self {
        Xy { x: v.x, y: v.y }
    }
}

impl From<Xy<f32>> for Vec2 {
    #[inline(always)]
    fn from(v: Xy<f32>) -> Self {
        Vec2::new(v.x, v.y)
    }
}

impl Xy<Vec4> {
    /// Four consecutive 2D vectors as x and y lanes (two vector loads and two shuffles).
    #[inline(always)]
    pub fn load(v: &[Vec2; 4]) -> Self {
        let f: &[f32; 8] = bytemuck::cast_ref(v);
        deinterleave(Vec4::from_slice(&f[..4]), Vec4::from_slice(&f[4..]))
    }

    /// Four 2D vectors as x and y lanes.
    #[inline(always)]
    pub fn gather(v: [Vec2; 4]) -> Self {
        deinterleave(Vec4::new(v[0].x, v[0].y, v[1].x, v[1].y), Vec4::new(v[2].x, v[2].y, v[3].x, v[3].y))
    }

    /// Lane `k` as a 2D vector.
    #[inline(always)]
    pub fn lane(&self, k: usize) -> Vec2 {
        Vec2::new(self.x[k], self.y[k])
    }

    /// The four lanes as 2D vectors.
    #[inline(always)]
    pub fn pairs(&self) -> [Vec2; 4] {
        let mut out = [Vec2::ZERO; 4];
        self.store(&mut out);
        out
    }

    /// Writes the four lanes back as consecutive 2D vectors (two shuffles and two vector
    /// stores).
    #[inline(always)]
    pub fn store(&self, out: &mut [Vec2; 4]) {
        let f: &mut [f32; 8] = bytemuck::cast_mut(out);
        let (x, y) = (self.x, self.y);
        Vec4::new(x.x, y.x, x.y, y.y).write_to_slice(&mut f[..4]);
        Vec4::new(x.z, y.z, x.w, y.w).write_to_slice(&mut f[4..]);
    }
}

/// `(x0, y0, x1, y1), (x2, y2, x3, y3)` as x and y lanes: one shuffle each on x86-64 (where the
/// compiler, left to it, built each lane apart).
#[inline(always)]
fn deinterleave(a: Vec4, b: Vec4) -> Xy<Vec4> {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::_mm_shuffle_ps;
        let (a, b) = (a.into(), b.into());
        // SAFETY: SSE is part of every x86-64 CPU (the baseline target). The masks pick lanes
        // 0, 2 of `a` then of `b` (x), and 1, 3 (y).
        unsafe {
            Xy {
                x: _mm_shuffle_ps::<0b10_00_10_00>(a, b).into(),
                y: _mm_shuffle_ps::<0b11_01_11_01>(a, b).into(),
            }
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    Xy { x: Vec4::new(a.x, a.z, b.x, b.z), y: Vec4::new(a.y, a.w, b.y, b.w) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vector_lanes_give_the_scalar_bits() {
        let vs = [Vec2::new(3.0, 4.0), Vec2::new(0.1, -0.7), Vec2::new(-12.5, 1e-3), Vec2::new(0.0, 0.0)];
        let max = 2.0;
        let mut four = [Vec2::ZERO; 4];
        Xy::load(&vs).clamp_len(Vec4::splat(max)).store(&mut four);
        let gathered = Xy::gather(vs);
        assert_eq!(
            (gathered.x.to_array(), gathered.y.to_array()),
            ([3.0, 0.1, -12.5, 0.0], [4.0, -0.7, 1e-3, 0.0])
        );
        for (v, f) in vs.iter().zip(&four) {
            let one: Vec2 = Xy::from(*v).clamp_len(max).into();
            assert_eq!((one.x.to_bits(), one.y.to_bits()), (f.x.to_bits(), f.y.to_bits()));
            assert!(one.length() <= max * (1.0 + 1e-6));
        }
        // Clamped and not: both branches were taken.
        assert_eq!(four[0], Vec2::new(3.0, 4.0) * (max / 5.0));
        assert_eq!(four[1], vs[1]);
    }
}
