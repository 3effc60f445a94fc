//! Any bytes as RDF/XML, read by kbreg and by plain oxrdfxml: on a standard document both
//! read the same statements (see `kbreg_fuzz::rdfxml_agrees_with_oxrdfxml`).
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    kbreg_fuzz::rdfxml_agrees_with_oxrdfxml(data);
});
