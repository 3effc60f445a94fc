//! What the fuzz targets share.
#![forbid(unsafe_code)]

/// Loads `data` as a document of `format` into a fresh agent: the load either succeeds or
/// fails with an error that leaves the agent as it was; never a panic, an overflow or
/// unbounded memory.
pub fn load_changes_all_or_nothing(data: &[u8], format: &str, name: &str) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let world = kbreg_core::World::new();
    let agent = world
        .create_agent("a")
        .expect("a fresh world takes an agent");
    let before = agent.version();
    if agent.load_text(text, format, name).is_err() {
        assert_eq!(agent.version(), before, "a failed load changes nothing");
    }
}
