//! Any bytes as a Turtle document: a load either succeeds or fails with an error.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    kbreg_fuzz::load_changes_all_or_nothing(data, "ttl", "fuzz.ttl");
});
