//! A level's own material table: the materials it names and everything they can turn into,
//! cut out of the whole table, so the step, the reaction rules and the pair matrices hold only
//! what the scene can contain (seed: "Not all particles created equal"; model only what a
//! scene needs). Each kept material keeps its constants and its enthalpy offset, so a particle
//! behaves exactly as it does in the whole table.

use super::material::{MAX_MATERIALS, MaterialId, MaterialTable, Transition};

/// A set of materials of one table: bit `i` is material id `i`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MaterialSet(pub u32);

impl MaterialSet {
    pub fn with(self, id: MaterialId) -> MaterialSet {
        MaterialSet(self.0 | 1 << id.index())
    }

    pub fn contains(self, id: MaterialId) -> bool {
        self.0 & (1 << id.index()) != 0
    }

    /// Every material of `table`.
    pub fn all(table: &MaterialTable) -> MaterialSet {
        MaterialSet(if table.len() >= 32 { u32::MAX } else { (1 << table.len()) - 1 })
    }
}

impl MaterialTable {
    /// `seeds` and everything they can become: phase changes either way, and the products of
    /// every mixing rule whose two sides are both in the set, until nothing more is added.
    pub fn closure(&self, seeds: MaterialSet) -> MaterialSet {
        let mut set = seeds;
        loop {
            let mut next = set;
            for (id, m) in self.iter().filter(|(id, _)| set.contains(*id)) {
                for t in [m.melt, m.freeze].into_iter().flatten() {
                    next = next.with(t.into);
                }
                for side in self.reaction_sides(id).iter().filter(|s| set.contains(s.partner)) {
                    next = next.with(side.becomes);
                }
            }
            if next == set {
                return set;
            }
            set = next;
        }
    }

    /// The table of the closure of `seeds` (in this table's order, so ids keep their relative
    /// order), with only the rules among its materials.
    pub fn subset(&self, seeds: MaterialSet) -> MaterialTable {
        let set = self.closure(seeds);
        let mut new_id = [None; MAX_MATERIALS];
        let kept: Vec<MaterialId> = self.iter().map(|(id, _)| id).filter(|&id| set.contains(id)).collect();
        for (i, id) in kept.iter().enumerate() {
            new_id[id.index()] = Some(MaterialId(i as u8));
        }
        let map = |id: MaterialId| new_id[id.index()].expect("the set is closed");
        let remap = |t: Option<Transition>| t.map(|t| Transition { into: map(t.into), ..t });
        let materials = kept
            .iter()
            .map(|&id| {
                let m = self.get(id);
                super::Material { melt: remap(m.melt), freeze: remap(m.freeze), ..m.clone() }
            })
            .collect();
        let rules: Vec<usize> = (0..self.reactions.len()).filter(|&r| kept_rule(self, r, set)).collect();
        let mut table = MaterialTable::unbuilt(materials);
        let pairs: Vec<_> = kept
            .iter()
            .flat_map(|&a| kept.iter().map(move |&b| (a, b)))
            .map(|(a, b)| (map(a), map(b), self.strength(a, b)))
            .collect();
        table.build_matrices(&pairs);
        let mut products = Vec::new();
        for &r in &rules {
            let rule = &self.reactions[r];
            let (a, b) = (side_of(self, r, rule.a), side_of(self, r, rule.b));
            table.reactions.push(super::Reaction { name: rule.name.clone(), a: map(rule.a), b: map(rule.b) });
            products.push((map(a.0), a.1, map(b.0), b.1));
        }
        table.build_sides(&products);
        table
    }
}

/// A rule runs in a subset when both its sides are in it.
fn kept_rule(table: &MaterialTable, rule: usize, set: MaterialSet) -> bool {
    let r = &table.reactions[rule];
    set.contains(r.a) && set.contains(r.b)
}

/// What `who` becomes by rule `rule`, and at what temperature.
fn side_of(table: &MaterialTable, rule: usize, who: MaterialId) -> (MaterialId, Option<f32>) {
    let side = table.sides[who.index()].iter().find(|s| s.rule == rule).expect("each rule has both sides");
    (side.becomes, side.temperature)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set(t: &MaterialTable, names: &[&str]) -> MaterialSet {
        names.iter().fold(MaterialSet::default(), |s, n| s.with(t.id(n).unwrap()))
    }

    fn names(t: &MaterialTable) -> Vec<String> {
        t.names()
    }

    #[test]
    fn the_closure_follows_phase_changes_and_the_rules_among_its_materials() {
        let t = MaterialTable::shipped().unwrap();
        let water = t.subset(set(&t, &["water"]));
        assert_eq!(names(&water), ["water", "ice", "steam"]);
        assert!(water.reactions().is_empty(), "no rule has both sides among water, ice and steam");
        let lava = t.subset(set(&t, &["magma", "water"]));
        assert_eq!(names(&lava), ["water", "magma", "rock", "ice", "steam"]);
        let rules: Vec<_> = lava.reactions().iter().map(|r| r.name.as_str()).collect();
        assert_eq!(rules, ["sizzle"]);
        // Magnetic liquid with water makes toxic gas; with magma too, the gas can burn.
        let gas = t.subset(set(&t, &["magnetic_liquid", "water", "magma"]));
        assert!(gas.id("toxic_gas").is_some() && gas.id("fire").is_some());
        let rules: Vec<_> = gas.reactions().iter().map(|r| r.name.as_str()).collect();
        assert_eq!(rules, ["sizzle", "toxic", "scorch", "ignite", "fuse"]);
    }

    #[test]
    fn a_subset_keeps_every_constant_pair_value_and_rule_of_its_materials() {
        let t = MaterialTable::shipped().unwrap();
        let s = t.subset(set(&t, &["magnetic_liquid", "water", "interactor"]));
        for (id, m) in s.iter() {
            let full = t.id(&m.name).unwrap();
            let name_of =
                |tr: Option<Transition>, tb: &MaterialTable| tr.map(|x| tb.get(x.into).name.clone());
            assert_eq!(name_of(m.melt, &s), name_of(t.get(full).melt, &t), "{}", m.name);
            assert_eq!(name_of(m.freeze, &s), name_of(t.get(full).freeze, &t), "{}", m.name);
            assert_eq!(m.enthalpy_offset, t.get(full).enthalpy_offset);
            for (other, o) in s.iter() {
                let of = t.id(&o.name).unwrap();
                assert_eq!(s.strength(id, other), t.strength(full, of), "{} {}", m.name, o.name);
                assert_eq!(s.conductance(id, other), t.conductance(full, of));
                assert_eq!(s.mass_factor(id, other), t.mass_factor(full, of));
            }
            let sides: Vec<_> = s
                .reaction_sides(id)
                .iter()
                .map(|x| (s.get(x.partner).name.clone(), s.get(x.becomes).name.clone(), x.temperature))
                .collect();
            let want: Vec<_> = t
                .reaction_sides(full)
                .iter()
                .filter(|x| s.id(&t.get(x.partner).name).is_some())
                .map(|x| (t.get(x.partner).name.clone(), t.get(x.becomes).name.clone(), x.temperature))
                .collect();
            assert_eq!(sides, want, "{}", m.name);
        }
        assert_eq!(t.subset(MaterialSet::all(&t)), t, "the whole set is the whole table");
        assert_eq!(s.subset(MaterialSet::all(&s)), s, "a subset of itself is itself");
    }
}
