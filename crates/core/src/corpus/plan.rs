//! The planner's workload the plan benchmarks share (`benches/plan.rs` in the library,
//! `examples/grpc_bench` over the wire): states of the apartment, each one of its objects
//! repainted, each asked for the same ten cups.

/// The ten cups every state is asked for.
pub const CUPS: [&str; 10] = [
    "room_B_cup_0",
    "room_B_cup_1",
    "room_B_cup_2",
    "room_B_cup_3",
    "room_B_cup_4",
    "room_B_cup_5",
    "room_B_cup_6",
    "cup_O_0",
    "cup_O_2",
    "cup_O_3",
];

/// The objects the states repaint (each state changes one object the apartment has).
const REPAINTED: [&str; 5] = [
    "room_B_cube_0",
    "room_B_cube_1",
    "room_B_cup_2",
    "room_B_cup_5",
    "cup_O_3",
];

/// The colours they are repainted in (all the apartment's).
const COLOURS: [&str; 6] = ["green", "red", "blue", "yellow", "black", "white"];

/// State `i`'s one change: this object's `hasColor` replaced by this colour.
pub fn repaint(i: usize) -> (&'static str, &'static str) {
    (REPAINTED[i % REPAINTED.len()], COLOURS[i % COLOURS.len()])
}
