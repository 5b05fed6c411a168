//! The command line's subcommands that need more than a few lines: headless play and replay,
//! the benchmarks and their charts, and the editor's headless commands.

pub mod bench;
pub mod bench_game;
pub mod bench_plot;
pub mod bench_replay;
pub mod edit;
pub mod frames;
pub mod play;
pub mod replay;
