//! One bad level per validation rule (`tests/levels/bad/`): `check-level` names each at its
//! exact `file:line:col: field.path: reason` (the file's `// expect:` line), exits 2 and
//! reports nothing else.

use std::path::Path;
use std::process::Command;

/// Every rule of src/level/validate.rs has its file here.
const RULES: [&str; 21] = [
    "version",
    "size",
    "unknown_material",
    "undeclared_material",
    "declared_twice",
    "emitter_speed",
    "emitter_in_rock",
    "long_name",
    "pool_particles",
    "pool_lattice",
    "wall_cover",
    "short_polygon",
    "ship_in_rock",
    "spacing",
    "rate",
    "stop_tick",
    "empty_rect",
    "rigid_emitter",
    "unknown_template",
    "template_path",
    "template_scale",
];

#[test]
fn every_bad_level_is_named_at_its_field_and_exits_2() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/levels/bad");
    let mut seen = Vec::new();
    for entry in std::fs::read_dir(&dir).expect("tests/levels/bad exists") {
        let path = entry.expect("a directory entry").path();
        let text = std::fs::read_to_string(&path).expect("a readable level");
        let expect = text
            .lines()
            .find_map(|l| l.strip_prefix("// expect: "))
            .unwrap_or_else(|| panic!("{} has no `// expect:` line", path.display()));
        let out = Command::new(env!("CARGO_BIN_EXE_magmaflow"))
            .args(["check-level", &path.display().to_string()])
            .output()
            .expect("the magmaflow binary runs");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{}: {stderr}", path.display());
        assert_eq!(stderr.trim_end(), format!("{}:{expect}", path.display()), "{}", path.display());
        seen.push(path.file_stem().unwrap().to_string_lossy().into_owned());
    }
    for rule in RULES {
        assert!(seen.iter().any(|s| s == rule), "no bad level for the rule {rule}");
    }
}
