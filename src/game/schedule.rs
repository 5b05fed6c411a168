//! The tick: one bevy_ecs `Schedule`, single-threaded, its system sets chained in the order
//! DESIGN.md gives. Standalone bevy_ecs has no App, so messages are updated here by hand.

use bevy_ecs::message::message_update_system;
use bevy_ecs::prelude::*;
use bevy_ecs::schedule::{LogLevel, ScheduleBuildSettings, ScheduleLabel, SingleThreadedExecutor};

/// The phases of one 60 Hz tick, in order.
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TickSet {
    /// The tick's `InputFrame` becomes ship intent.
    Input,
    /// Ship and missile motion; interactors follow their entities; emitters spawn.
    Prepare,
    /// The particle world steps.
    Step,
    /// Contacts on interactor particles become messages.
    Writeback,
    /// Heat, damage, rescue, explosions, lasers, score, win and lose.
    Rules,
    /// Dirty tiles of the dynamic distance field are recomputed.
    Field,
}

impl TickSet {
    pub const ALL: [TickSet; 6] =
        [TickSet::Input, TickSet::Prepare, TickSet::Step, TickSet::Writeback, TickSet::Rules, TickSet::Field];
}

#[derive(ScheduleLabel, Clone, Debug, PartialEq, Eq, Hash)]
pub struct Tick;

/// An empty tick schedule with the sets chained. Ambiguities (two systems touching the same data
/// in no defined order) are errors: they are exactly what would make a replay diverge.
pub fn new_tick_schedule() -> Schedule {
    let mut schedule = Schedule::new(Tick);
    schedule.set_executor(SingleThreadedExecutor::new());
    schedule.set_build_settings(ScheduleBuildSettings {
        ambiguity_detection: LogLevel::Error,
        ..Default::default()
    });
    schedule.configure_sets(
        (TickSet::Input, TickSet::Prepare, TickSet::Step, TickSet::Writeback, TickSet::Rules, TickSet::Field)
            .chain(),
    );
    schedule.add_systems(message_update_system.before(TickSet::Input));
    schedule
}
