//! Level files (RON): the schema, validation with `file:line:col: field.path: reason` errors,
//! and rasterising vector walls into the wall bitmap. A level knows nothing of the game.

mod error;
mod limits;
mod locate;
mod raster;
mod schema;
pub mod templates;
mod validate;

use std::path::Path;

pub use error::{LevelError, LevelErrors, Problems};
pub use limits::*;
pub use locate::{Locations, TextPos, locate};
pub use raster::{WallPolygons, lattice_points, rasterise_soft_rock, rasterise_walls, wall_polygons};
pub use schema::{
    Base, Emitter, EntitySpec, LEVEL_VERSION, LevelFile, Paint, Pool, Shape, SuitKind, WallShape,
};
pub use templates::Templates;

use crate::field::WallMap;
use crate::sim::MaterialTable;

/// A level that passed validation, with its wall bitmap.
#[derive(Clone, Debug)]
pub struct Level {
    pub file: LevelFile,
    pub walls: WallMap,
    /// The soft rock among the walls: the pixels a blast can break.
    pub soft: WallMap,
    /// xxh3 of the file's bytes: replays name the exact level they were recorded on.
    pub content_hash: u64,
    /// Where it came from, for messages.
    pub source: String,
}

impl Level {
    /// Parses and validates `text` against the material table and the standard templates
    /// (`Templates::standard`); `source` names it in errors.
    pub fn parse(text: &str, source: &str, materials: &MaterialTable) -> Result<Level, LevelErrors> {
        Level::parse_with(text, source, materials, &Templates::standard())
    }

    /// `parse` with the templates given.
    pub fn parse_with(
        text: &str,
        source: &str,
        materials: &MaterialTable,
        templates: &Templates,
    ) -> Result<Level, LevelErrors> {
        if text.len() as u64 > MAX_LEVEL_BYTES {
            return Err(LevelErrors::too_large(source, text.len() as u64));
        }
        let locations = locate(text);
        let mut problems = Problems::new(source, &locations);
        let file: LevelFile = match ron::Options::default().from_str(text) {
            Ok(file) => file,
            Err(e) => {
                let pos = TextPos { line: e.span.start.line.max(1), col: e.span.start.col.max(1) };
                problems.push_at(pos, e.code.to_string());
                return Err(problems.fail());
            }
        };
        validate::validate(&file, materials, &mut problems);
        if !problems.is_empty() {
            return Err(problems.fail());
        }
        // Only once every shape and spacing is valid: these bound what is allocated next.
        let (laid, template_texts) = templates::lay_walls(&file, templates, &mut problems);
        let polygons = wall_polygons(&file, laid);
        if problems.is_empty() {
            limits::check_wall_cover(&file, &polygons, &mut problems);
            limits::check_pool_lattice(&file, &mut problems);
        }
        if !problems.is_empty() {
            return Err(problems.fail());
        }
        let rasters =
            rasterise_walls(&file, &polygons).and_then(|w| Ok((w, rasterise_soft_rock(&file, &polygons)?)));
        let (walls, soft) = match rasters {
            Ok(maps) => maps,
            Err(e) => {
                problems.push("size", e.to_string());
                return Err(problems.fail());
            }
        };
        validate::check_ship_start(&file, &walls, &mut problems);
        validate::check_entities_in_open_space(&file, &walls, &mut problems);
        limits::check_pool_particles(&file, &walls, &mut problems);
        problems.into_result()?;
        // The templates it lays are part of its content.
        let content =
            std::iter::once(text).chain(template_texts.iter().map(String::as_str)).collect::<Vec<_>>();
        let content_hash = xxhash_rust::xxh3::xxh3_64(content.join("\n").as_bytes());
        Ok(Level { file, walls, soft, content_hash, source: source.to_string() })
    }

    /// Reads and parses a level file.
    pub fn load(path: &Path, materials: &MaterialTable) -> Result<Level, LevelErrors> {
        let source = path.display().to_string();
        match crate::files::read_bounded(path, MAX_LEVEL_BYTES) {
            Ok(text) => Level::parse(&text, &source, materials),
            Err(e) => Err(LevelErrors::unreadable(&source, &e)),
        }
    }
}
