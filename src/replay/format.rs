//! The replay file (format version 1): a text file of one record per line, written as it is
//! played so a crash leaves what was played readable.
//!
//! ```text
//! magmaflow-replay 1
//! game 0.1.0
//! level_name "Water cave"
//! level_file "levels/01_water_cave.ron"
//! level_hash 5f0c2b1e9a7d3c44          xxh3 of the level file's bytes
//! materials_hash 0d1e2f3a4b5c6d7e      xxh3 of every field of the level's material table
//! tick_hz 60
//! settings 4 9a8b7c6d5e4f3a2b          substeps, and xxh3 of every setting that changes results
//! r 0 0 0 0 0 0                        from frame 0 on: MOVE_X MOVE_Y AIM_X AIM_Y BUTTONS
//! h 2d4ad48a72578380                   the state hash after each 60 frames (frame implied)
//! r 60 127 0 0 0 0                     from frame 60 on, full right stick
//! h 860e33962d940bf7
//! end 600 c2c6d1f06a1d26e7             frames in all and the final state hash
//! result {"outcome":"Completed",…}     the level's result (format-2 levels), as JSON
//! ```
//!
//! A frame is one `Game::step` call (paused frames included). A run is written when the input
//! changes, so quiet play costs one checkpoint line a second; a file cut short (a crash) holds
//! every frame up to its last checkpoint, the last run continuing to it.

use std::fmt::Write as _;

use super::error::ReplayError;
use crate::game::LevelResult;
use crate::input::InputFrame;

pub const FORMAT_VERSION: u32 = 1;
pub const MAGIC: &str = "magmaflow-replay";
/// Frames between checkpoint hashes.
pub const CHECKPOINT_FRAMES: u64 = 60;
/// The longest replay read: ten hours at 60 frames a second.
pub const MAX_FRAMES: u64 = 10 * 3600 * 60;
/// The largest replay file read, bytes.
pub const MAX_FILE_BYTES: u64 = 64 << 20;

/// What a replay was recorded on: checked before it is played.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Header {
    pub game_version: String,
    pub level_name: String,
    /// The level's path as given when recording.
    pub level_file: String,
    pub level_hash: u64,
    pub materials_hash: u64,
    pub tick_hz: u32,
    pub substeps: u32,
    pub settings_hash: u64,
}

/// A whole replay: header, input runs, checkpoint hashes and (if it was finished) the end.
#[derive(Clone, Debug, PartialEq)]
pub struct Replay {
    pub header: Header,
    /// (input, frames it is held), in order.
    pub runs: Vec<(InputFrame, u64)>,
    /// (frame count, state hash after it), ascending.
    pub checkpoints: Vec<(u64, u64)>,
    /// Frames in all and the final hash; `None` for a recording cut short.
    pub end: Option<(u64, u64)>,
    /// The level's result at the end (none on a sandbox level, or a recording cut short).
    pub result: Option<LevelResult>,
}

impl Replay {
    /// Frames in the input runs.
    pub fn frames(&self) -> u64 {
        self.runs.iter().map(|(_, n)| n).sum()
    }

    /// Every frame, expanded (at most `MAX_FRAMES`).
    pub fn inputs(&self) -> Vec<InputFrame> {
        self.runs.iter().flat_map(|(f, n)| std::iter::repeat_n(*f, *n as usize)).collect()
    }

    /// The replay as text (what `Recorder` writes as it goes, in one piece).
    pub fn to_text(&self) -> String {
        let mut s = header_text(&self.header);
        let mut cps = self.checkpoints.iter().peekable();
        let mut at = 0;
        for (frame, n) in &self.runs {
            while let Some((_, h)) = cps.next_if(|(t, _)| *t <= at) {
                s += &checkpoint_line(*h);
            }
            s += &run_line(frame, at);
            at += n;
        }
        for (_, h) in cps {
            s += &checkpoint_line(*h);
        }
        if let Some((t, h)) = self.end {
            let _ = writeln!(s, "end {t} {h:016x}");
        }
        if let Some(r) = &self.result {
            s += &result_line(r);
        }
        s
    }

    /// Reads a replay; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Replay, ReplayError> {
        let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim_end_matches('\r')));
        let header = parse_header(&mut lines, file)?;
        let mut replay =
            Replay { header, runs: Vec::new(), checkpoints: Vec::new(), end: None, result: None };
        // Run starts (frame, input), then the counts once the next start or the end is known.
        let mut starts: Vec<(u64, InputFrame)> = Vec::new();
        for (n, line) in lines {
            let err = |reason: String| ReplayError::new(file, n, reason);
            if replay.result.is_some() {
                return Err(err("a line after `result`".into()));
            }
            if let Some(json) = line.strip_prefix("result ") {
                if replay.end.is_none() {
                    return Err(err("`result` before `end`".into()));
                }
                let r =
                    serde_json::from_str(json).map_err(|e| err(format!("the result does not read: {e}")))?;
                replay.result = Some(r);
                continue;
            }
            if replay.end.is_some() {
                return Err(err("a line after `end` other than `result`".into()));
            }
            let mut words = line.split_ascii_whitespace();
            let checked = replay.checkpoints.len() as u64 * CHECKPOINT_FRAMES;
            match words.next() {
                None => continue,
                Some("r") => {
                    let (from, frame) = parse_run(&mut words).map_err(err)?;
                    let after = starts.last().map_or(0, |(f, _)| f + 1);
                    if from < after.max(checked) || (starts.is_empty() && from != 0) {
                        return Err(err(format!(
                            "a run from frame {from} out of order (after {})",
                            after.max(checked)
                        )));
                    }
                    if from >= MAX_FRAMES {
                        return Err(err(format!("more than {MAX_FRAMES} frames (ten hours)")));
                    }
                    starts.push((from, frame));
                }
                Some("h") => {
                    let h = words
                        .next()
                        .ok_or_else(|| err("missing the hash".into()))
                        .and_then(|w| parse_hex(w).map_err(err))?;
                    if checked + CHECKPOINT_FRAMES > MAX_FRAMES {
                        return Err(err(format!("more than {MAX_FRAMES} frames (ten hours)")));
                    }
                    match starts.last() {
                        None => return Err(err("a checkpoint before the first run".into())),
                        Some((f, _)) if *f >= checked + CHECKPOINT_FRAMES => {
                            return Err(err(format!(
                                "a checkpoint after frame {} before the run from frame {f}",
                                checked + CHECKPOINT_FRAMES
                            )));
                        }
                        Some(_) => {}
                    }
                    replay.checkpoints.push((checked + CHECKPOINT_FRAMES, h));
                }
                Some("end") => {
                    let (t, h) = parse_hash_pair(&mut words).map_err(err)?;
                    let least = starts.last().map_or(0, |(f, _)| f + 1).max(checked);
                    if t < least || t >= checked + CHECKPOINT_FRAMES || (t > 0 && starts.is_empty()) {
                        return Err(err(format!(
                            "`end` at frame {t} does not fit the runs and checkpoints (frame {least} on)"
                        )));
                    }
                    replay.end = Some((t, h));
                }
                Some(other) => return Err(err(format!("unknown record {other:?} (expected r, h or end)"))),
            }
            if let Some(extra) = words.next() {
                return Err(err(format!("unexpected {extra:?} at the end of the line")));
            }
        }
        // A recording cut short ends at its last checkpoint (or just after its last run).
        let checked = replay.checkpoints.len() as u64 * CHECKPOINT_FRAMES;
        let total = replay.end.map_or(starts.last().map_or(0, |(f, _)| f + 1).max(checked), |(t, _)| t);
        let ends = starts.iter().skip(1).map(|(f, _)| *f).chain([total]);
        replay.runs = starts.iter().zip(ends).map(|((from, frame), to)| (*frame, to - from)).collect();
        Ok(replay)
    }
}

pub(crate) fn header_text(h: &Header) -> String {
    let quote = |s: &str| serde_json::to_string(s).unwrap_or_else(|_| "\"\"".into());
    format!(
        "{MAGIC} {FORMAT_VERSION}\ngame {}\nlevel_name {}\nlevel_file {}\nlevel_hash {:016x}\nmaterials_hash {:016x}\ntick_hz {}\nsettings {} {:016x}\n",
        h.game_version.split_whitespace().next().unwrap_or("?"),
        quote(&h.level_name),
        quote(&h.level_file),
        h.level_hash,
        h.materials_hash,
        h.tick_hz,
        h.substeps,
        h.settings_hash
    )
}

pub(crate) fn run_line(f: &InputFrame, from: u64) -> String {
    format!("r {from} {} {} {} {} {}\n", f.move_x, f.move_y, f.aim_x, f.aim_y, f.buttons)
}

pub(crate) fn result_line(r: &LevelResult) -> String {
    format!("result {}\n", serde_json::to_string(r).unwrap_or_default())
}

pub(crate) fn checkpoint_line(hash: u64) -> String {
    format!("h {hash:016x}\n")
}

fn parse_header<'a>(
    lines: &mut impl Iterator<Item = (usize, &'a str)>,
    file: &str,
) -> Result<Header, ReplayError> {
    let mut next = |key: &str| -> Result<(usize, String), ReplayError> {
        let Some((n, line)) = lines.next() else {
            return Err(ReplayError::whole(
                file,
                format!("ends before the header's `{key}` line (truncated?)"),
            ));
        };
        match line.split_once(' ') {
            Some((k, v)) if k == key => Ok((n, v.trim().to_string())),
            _ => Err(ReplayError::new(
                file,
                n,
                format!("expected the header's `{key}` line, found {:?}", clip(line)),
            )),
        }
    };
    let (n, version) = next(MAGIC)
        .map_err(|e| ReplayError { reason: format!("not a magmaflow replay ({})", e.reason), ..e })?;
    match version.parse::<u32>() {
        Ok(FORMAT_VERSION) => {}
        Ok(v) if v > FORMAT_VERSION => {
            return Err(ReplayError::new(
                file,
                n,
                format!("replay format {v} is newer than this build reads ({FORMAT_VERSION})"),
            ));
        }
        _ => {
            return Err(ReplayError::new(
                file,
                n,
                format!("unknown replay format version {:?}", clip(&version)),
            ));
        }
    }
    let (_, game_version) = next("game")?;
    let string = |(n, v): (usize, String)| {
        serde_json::from_str::<String>(&v)
            .map_err(|_| ReplayError::new(file, n, format!("{:?} is not a quoted string", clip(&v))))
    };
    let level_name = string(next("level_name")?)?;
    let level_file = string(next("level_file")?)?;
    let hex = |(n, v): (usize, String)| parse_hex(&v).map_err(|e| ReplayError::new(file, n, e));
    let level_hash = hex(next("level_hash")?)?;
    let materials_hash = hex(next("materials_hash")?)?;
    let (n, tick) = next("tick_hz")?;
    let tick_hz = tick
        .parse()
        .map_err(|_| ReplayError::new(file, n, format!("tick_hz {:?} is not a number", clip(&tick))))?;
    let (n, settings) = next("settings")?;
    let (substeps, settings_hash) = settings
        .split_once(' ')
        .and_then(|(s, h)| Some((s.parse().ok()?, parse_hex(h).ok()?)))
        .ok_or_else(|| ReplayError::new(file, n, "settings must be SUBSTEPS HASH"))?;
    Ok(Header {
        game_version,
        level_name,
        level_file,
        level_hash,
        materials_hash,
        tick_hz,
        substeps,
        settings_hash,
    })
}

fn parse_run<'a>(words: &mut impl Iterator<Item = &'a str>) -> Result<(u64, InputFrame), String> {
    let mut num = |what: &str| words.next().ok_or_else(|| format!("a run needs {what}"));
    let from: u64 =
        num("its first frame")?.parse().map_err(|_| "the run's first frame is not a number".to_string())?;
    let mut axis = |what: &str| -> Result<i8, String> {
        let w = num(what)?;
        match w.parse::<i8>() {
            Ok(v) if v >= -crate::input::AXIS_MAX => Ok(v),
            _ => Err(format!("{what} {:?} is not an axis value in -127..=127", clip(w))),
        }
    };
    let (move_x, move_y, aim_x, aim_y) = (axis("move_x")?, axis("move_y")?, axis("aim_x")?, axis("aim_y")?);
    let b = num("buttons")?;
    let buttons = b.parse().map_err(|_| format!("buttons {:?} is not a 16-bit number", clip(b)))?;
    Ok((from, InputFrame { move_x, move_y, aim_x, aim_y, buttons }))
}

fn parse_hash_pair<'a>(words: &mut impl Iterator<Item = &'a str>) -> Result<(u64, u64), String> {
    let t = words.next().ok_or("missing the frame count")?;
    let t = t.parse().map_err(|_| format!("frame {:?} is not a number", clip(t)))?;
    let h = words.next().ok_or("missing the hash")?;
    Ok((t, parse_hex(h)?))
}

fn parse_hex(s: &str) -> Result<u64, String> {
    if s.len() != 16 {
        return Err(format!("{:?} is not a 16-digit hex hash", clip(s)));
    }
    u64::from_str_radix(s, 16).map_err(|_| format!("{:?} is not a 16-digit hex hash", clip(s)))
}

/// At most 40 characters of a bad value, for messages.
fn clip(s: &str) -> String {
    s.chars().take(40).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn header() -> Header {
        Header {
            game_version: "0.1.0".into(),
            level_name: "Water \"cave\"".into(),
            level_file: "levels/01_water_cave.ron".into(),
            level_hash: 0x1234,
            materials_hash: 0xabcdef,
            tick_hz: 60,
            substeps: 4,
            settings_hash: 7,
        }
    }

    #[test]
    fn a_replay_round_trips_through_its_text() {
        let fire = InputFrame { move_x: -127, aim_y: 5, buttons: 9, ..InputFrame::NEUTRAL };
        let replay = Replay {
            header: header(),
            runs: vec![(InputFrame::NEUTRAL, 100), (fire, 30)],
            checkpoints: vec![(60, 1), (120, u64::MAX)],
            end: Some((130, 42)),
            result: None,
        };
        let text = replay.to_text();
        assert!(text.ends_with("r 0 0 0 0 0 0\nh 0000000000000001\nr 100 -127 0 0 5 9\nh ffffffffffffffff\nend 130 000000000000002a\n"), "{text}");
        assert_eq!(Replay::parse(&text, "t.replay").unwrap(), replay);
    }

    #[test]
    fn bad_replays_name_the_line_and_the_problem() {
        let good = Replay {
            header: header(),
            runs: vec![(InputFrame::NEUTRAL, 60)],
            checkpoints: vec![(60, 1)],
            end: Some((60, 1)),
            result: None,
        }
        .to_text();
        let run = "r 0 0 0 0 0 0\n";
        let cases = [
            (good.replacen("magmaflow-replay 1", "magmaflow-replay 2", 1), "t:1: replay format 2 is newer"),
            ("PK\u{3}\u{4}zip".to_string(), "t:1: not a magmaflow replay"),
            (good.lines().take(3).collect::<Vec<_>>().join("\n"), "t: ends before the header's `level_file`"),
            (good.replace(run, "r 0 0 0 0 -128 0\n"), "t:9: aim_y \"-128\" is not an axis value"),
            (good.replace(run, "r 5 0 0 0 0 0\n"), "t:9: a run from frame 5 out of order"),
            (
                good.replace(run, &format!("{run}r 70 0 0 0 0 1\n")),
                "t:11: a checkpoint after frame 60 before the run from frame 70",
            ),
            (good.replace("end 60", "end 200"), "t:11: `end` at frame 200 does not fit"),
            (good.replace(run, "q 0 0 0 0 0 0\n"), "t:9: unknown record \"q\""),
            (
                good.replace("level_hash 0000000000001234", "level_hash 12zz"),
                "t:5: \"12zz\" is not a 16-digit hex hash",
            ),
            (good.clone() + "r 1 0 0 0 0 0\n", "t:12: a line after `end` other than `result`"),
            (good.clone() + "result {\"outcome\": 3}\n", "t:12: the result does not read"),
            (good.replace(run, &format!("{run}r {} 0 0 0 0 0\n", MAX_FRAMES + 1)), "t:10: more than"),
        ];
        for (text, want) in cases {
            let e = Replay::parse(&text, "t").unwrap_err().to_string();
            assert!(e.starts_with(want), "got {e:?}, want {want:?}");
        }
    }

    #[test]
    fn a_recording_cut_short_holds_every_frame_to_its_last_checkpoint() {
        let text = Replay {
            header: header(),
            runs: vec![(InputFrame::NEUTRAL, 120)],
            checkpoints: vec![(60, 1), (120, 2)],
            end: None,
            result: None,
        }
        .to_text();
        let cut: String = text.lines().take(10).map(|l| format!("{l}\n")).collect();
        let r = Replay::parse(&cut, "t").unwrap();
        assert_eq!((r.frames(), r.checkpoints.len(), r.end), (60, 1, None));
    }
}
