//! Distance fields for wall collision (DESIGN.md "Distance fields"; the GDC 2010 PixelJunk
//! Shooter talk, Episode 3): a wall bitmap in, a signed field with per-pixel nearest points out.
//!
//! The default is the exact signed EDT (`meijster.rs`, [`SignedField::exact`]), clamped and
//! updatable in windows; chamfer masks, dead reckoning and jump flooding (CPU and wgpu) produce
//! the same [`SignedField`] shape so they can be measured against it (`compare.rs`,
//! `bench.rs`). Test and benchmark maps live in `testmaps.rs`. No imports from the rest of the
//! project.

pub mod bench;
mod bounded_rows;
pub mod chamfer;
pub mod compare;
pub mod dead_reckoning;
pub mod jfa;
pub mod jfa_gpu;
pub mod meijster;
pub mod push_out;
mod ray;
mod seeds;
pub mod signed;
pub mod testmaps;
pub mod tiles;
pub mod wallmap;

pub use meijster::Meijster;
pub use push_out::{PushOut, Surface};
pub use signed::{BRIGHTNESS_RANGE_PX, DEFAULT_MAX_DIST, SignedField, UNCLAMPED};
pub use tiles::Tiles;
pub use wallmap::{FieldError, MAX_SIDE, Rect, WallMap, for_polygon_pixels};

/// The CPU methods, each producing a field clamped only at width + height (so they compare).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Exact signed EDT (Meijster), unclamped.
    Exact,
    /// The talk's chamfer: 3x3, Manhattan distance.
    CityBlock,
    Chamfer34,
    Chamfer5711,
    DeadReckoning,
    Jfa,
    JfaPlusOne,
}

impl Method {
    pub const ALL: [Method; 7] = [
        Method::Exact,
        Method::CityBlock,
        Method::Chamfer34,
        Method::Chamfer5711,
        Method::DeadReckoning,
        Method::Jfa,
        Method::JfaPlusOne,
    ];

    /// Short name used in benchmark tables.
    pub fn name(self) -> &'static str {
        match self {
            Method::Exact => "exact (meijster)",
            Method::CityBlock => chamfer::CITY_BLOCK.name,
            Method::Chamfer34 => chamfer::CHAMFER_3_4.name,
            Method::Chamfer5711 => chamfer::CHAMFER_5_7_11.name,
            Method::DeadReckoning => "dead-reckoning",
            Method::Jfa => "jfa",
            Method::JfaPlusOne => "jfa+1",
        }
    }

    pub fn compute(self, walls: &WallMap) -> SignedField {
        match self {
            Method::Exact => SignedField::exact_clamped(walls, UNCLAMPED),
            Method::CityBlock => chamfer::chamfer(walls, &chamfer::CITY_BLOCK),
            Method::Chamfer34 => chamfer::chamfer(walls, &chamfer::CHAMFER_3_4),
            Method::Chamfer5711 => chamfer::chamfer(walls, &chamfer::CHAMFER_5_7_11),
            Method::DeadReckoning => dead_reckoning::dead_reckoning(walls),
            Method::Jfa => jfa::jfa(walls, false),
            Method::JfaPlusOne => jfa::jfa(walls, true),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_method_gives_the_exact_shape_signs_and_boundary_values() {
        let walls = testmaps::cave(90, 70, 12);
        let exact = Method::Exact.compute(&walls);
        for method in Method::ALL {
            let f = method.compute(&walls);
            assert_eq!((f.width(), f.height(), f.max_dist()), (90, 70, 160), "{}", method.name());
            for y in 0..70 {
                for x in 0..90 {
                    let (d, e) = (f.distance_at(x, y), exact.distance_at(x, y));
                    // Same kind on the same side of 0; pixels next to the other kind are exact
                    // (+-0.5) for every method, and nothing is nearer than the exact distance.
                    assert_eq!(d > 0.0, walls.is_wall(x, y), "{} at ({x}, {y})", method.name());
                    assert!(
                        d.abs() >= e.abs() - 1e-5
                            || method == Method::Chamfer34
                            || method == Method::Chamfer5711
                    );
                    if e.abs() == 0.5 {
                        assert_eq!(d.abs(), 0.5, "{} at ({x}, {y})", method.name());
                    }
                }
            }
        }
        let names: Vec<&str> = Method::ALL.iter().map(|m| m.name()).collect();
        assert_eq!(names.len(), 7);
        assert!(names.windows(2).all(|w| w[0] != w[1]));
    }
}
