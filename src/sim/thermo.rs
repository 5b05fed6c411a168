//! Enthalpy and temperature (NUMERICS "Heat": store enthalpy with a latent-heat plateau, switch
//! phase with hysteresis). Each particle stores enthalpy per unit mass `h` on one scale shared by
//! a phase chain (ice -> water -> steam, rock -> magma): the upper material's offset is chosen so
//! that its freezing band is the lower material's melting band,
//! `h0_up = h0_lo + (c_lo - c_up) T + L`. Inside the band the temperature sits at the plateau and
//! the particle keeps whichever phase it had: it switches only on leaving the band at the far
//! side, so a particle on the plateau never flickers between phases (the hysteresis is L wide),
//! and the switch itself conserves energy exactly.

use super::material::{Material, MaterialId};

/// Degrees past ignition that `heat_disc` fills an explosive to.
const IGNITION_MARGIN: f32 = 10.0;

impl Material {
    /// Enthalpy per unit mass where this material's own sensible range meets its melting band.
    fn melt_start(&self) -> Option<f32> {
        self.melt.map(|t| self.enthalpy_offset + self.heat_capacity * t.at)
    }

    fn freeze_start(&self) -> Option<f32> {
        self.freeze.map(|t| self.enthalpy_offset + self.heat_capacity * t.at)
    }

    /// Temperature of enthalpy `h` (the plateau inside a latent band).
    pub fn temperature(&self, h: f32) -> f32 {
        let c = self.heat_capacity;
        if let (Some(t), Some(start)) = (self.melt, self.melt_start())
            && h > start
        {
            let excess = h - start - t.latent;
            return if excess < 0.0 { t.at } else { t.at + excess / c };
        }
        if let (Some(t), Some(start)) = (self.freeze, self.freeze_start())
            && h < start
        {
            let deficit = start - h - t.latent;
            return if deficit < 0.0 { t.at } else { t.at - deficit / c };
        }
        (h - self.enthalpy_offset) / c
    }

    /// Enthalpy of temperature `t` in this material's sensible range (clamped into it).
    pub fn enthalpy_at(&self, t: f32) -> f32 {
        let hi = self.melt.map_or(f32::INFINITY, |m| m.at);
        let lo = self.freeze.map_or(f32::NEG_INFINITY, |m| m.at);
        self.enthalpy_offset + self.heat_capacity * t.clamp(lo, hi)
    }

    /// The material a particle with enthalpy `h` has to become, if it left its band.
    pub fn phase_after(&self, h: f32) -> Option<MaterialId> {
        if let (Some(t), Some(start)) = (self.melt, self.melt_start())
            && h >= start + t.latent
        {
            return Some(t.into);
        }
        if let (Some(t), Some(start)) = (self.freeze, self.freeze_start())
            && h <= start - t.latent
        {
            return Some(t.into);
        }
        None
    }

    /// Enthalpy per unit mass this particle still needs to reach its next event: completing its
    /// melt, or its ignition (plus a margin); 100 degrees' worth when it has neither (`heat_disc` fill order).
    pub fn enthalpy_to_next_event(&self, h: f32) -> f32 {
        if let (Some(t), Some(start)) = (self.melt, self.melt_start()) {
            return (start + t.latent - h).max(0.0);
        }
        if let Some(x) = self.explosive {
            // Past ignition by a margin: conduction in the same substep must not cool it back.
            return (self.enthalpy_at(x.ignite_at + IGNITION_MARGIN) - h).max(0.0);
        }
        100.0 * self.heat_capacity
    }
}

/// Sets `enthalpy_offset` along every phase chain (roots at 0); returns a material on a cycle.
pub(crate) fn assign_offsets(materials: &mut [Material]) -> Option<usize> {
    let n = materials.len();
    let mut known: Vec<bool> = materials.iter().map(|m| m.freeze.is_none()).collect();
    for m in materials.iter_mut() {
        m.enthalpy_offset = 0.0;
    }
    for _ in 0..n {
        for i in 0..n {
            let Some(t) = materials[i].melt else { continue };
            let up = t.into.index();
            if known[i] && !known[up] {
                let lo = &materials[i];
                let offset =
                    lo.enthalpy_offset + (lo.heat_capacity - materials[up].heat_capacity) * t.at + t.latent;
                materials[up].enthalpy_offset = offset;
                known[up] = true;
            }
        }
    }
    known.iter().position(|k| !k)
}

#[cfg(test)]
mod tests {
    use crate::sim::MaterialTable;

    #[test]
    fn chain_is_continuous_and_switches_conserve_enthalpy() {
        let t = MaterialTable::shipped().unwrap();
        let (ice, water, steam) = (t.id("ice").unwrap(), t.id("water").unwrap(), t.id("steam").unwrap());
        let (i, w, s) = (t.get(ice), t.get(water), t.get(steam));
        // Top of ice's melting band == water at 0 degrees; water's boiling band == steam's.
        let melt_top = i.enthalpy_at(0.0) + i.melt.unwrap().latent;
        assert!((melt_top - w.enthalpy_at(0.0)).abs() < 1e-3);
        assert_eq!(i.phase_after(melt_top), Some(water));
        assert_eq!(i.phase_after(melt_top - 0.01), None);
        assert_eq!(i.temperature(melt_top - 1.0), 0.0);
        // Water on its freezing plateau stays water until it has lost the whole latent heat.
        assert_eq!(w.temperature(w.enthalpy_at(0.0) - 1.0), 0.0);
        assert_eq!(w.phase_after(w.enthalpy_at(0.0) - 1.0), None);
        assert_eq!(w.phase_after(i.enthalpy_at(0.0)), Some(ice));
        let boil_top = w.enthalpy_at(100.0) + w.melt.unwrap().latent;
        assert!((boil_top - s.enthalpy_at(100.0)).abs() < 1e-3);
        assert!((s.temperature(s.enthalpy_at(130.0)) - 130.0).abs() < 1e-3);
    }
}
