//! Any bytes as an RDF/XML document (the Ontologenius dialect included): a load either
//! succeeds or fails with an error, never panics, overflows or exhausts memory.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    kbreg_fuzz::load_changes_all_or_nothing(data, "owl", "fuzz.owl");
});
