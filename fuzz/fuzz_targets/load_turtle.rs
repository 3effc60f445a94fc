//! Any bytes as a Turtle document: a load either succeeds or fails with an error.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let world = kbreg_core::World::new();
    let agent = world
        .create_agent("a")
        .expect("a fresh world takes an agent");
    let before = agent.version();
    if agent.load_text(text, "ttl", "fuzz.ttl").is_err() {
        assert_eq!(agent.version(), before, "a failed load changes nothing");
    }
});
