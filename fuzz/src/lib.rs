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

/// Flags waiting to be cancelled, each with its time.
static PENDING: std::sync::Mutex<Vec<(std::time::Instant, kbreg_core::Cancel)>> =
    std::sync::Mutex::new(Vec::new());

/// A flag that cancels itself after `ms` milliseconds (the fuzzer must not hang on a slow
/// request). One watchdog thread serves the whole run: a thread per input, still sleeping
/// when libFuzzer exits, is what LeakSanitizer reports at exit as a leak (and libFuzzer then
/// saves an empty input as the "crash").
pub fn cancel_after(ms: u64) -> kbreg_core::Cancel {
    static THREAD: std::sync::Once = std::sync::Once::new();
    THREAD.call_once(|| {
        std::thread::spawn(|| {
            loop {
                std::thread::sleep(std::time::Duration::from_millis(20));
                let now = std::time::Instant::now();
                let mut pending = PENDING.lock().unwrap_or_else(|e| e.into_inner());
                pending.retain(|(due, c)| {
                    if *due <= now {
                        c.cancel();
                    }
                    *due > now
                });
            }
        });
    });
    let c = kbreg_core::Cancel::new();
    PENDING.lock().unwrap_or_else(|e| e.into_inner()).push((
        std::time::Instant::now() + std::time::Duration::from_millis(ms),
        c.clone(),
    ));
    c
}
