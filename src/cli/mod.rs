//! The command line's subcommands that need more than a few lines: headless play and replay.

pub mod bench_game;
pub mod bench_replay;
pub mod frames;
pub mod play;
pub mod replay;
