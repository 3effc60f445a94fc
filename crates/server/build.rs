//! Compiles the gRPC API (`proto/kbreg/v1/*.proto`) without a system `protoc`: protox parses
//! the files into a descriptor set, kept encoded for server reflection, and tonic-prost-build
//! generates the messages, servers and clients from it; pbjson-build generates their proto3 JSON
//! mapping (serde), which the HTTP listener's JSON API speaks.

use prost::Message;
use std::path::PathBuf;

/// The API's root, inside this package (the Python client's stubs are generated from it too).
const PROTO_ROOT: &str = "proto";
const PROTOS: &[&str] = &[
    "kbreg/v1/types.proto",
    "kbreg/v1/agents.proto",
    "kbreg/v1/facts.proto",
    "kbreg/v1/sparql.proto",
    "kbreg/v1/diff.proto",
    "kbreg/v1/reg.proto",
    "kbreg/v1/interpret.proto",
];

fn main() -> Result<(), Box<dyn std::error::Error>> {
    println!("cargo:rerun-if-changed={PROTO_ROOT}");
    let files: Vec<String> = PROTOS.iter().map(|p| format!("{PROTO_ROOT}/{p}")).collect();
    for f in &files {
        println!("cargo:rerun-if-changed={f}");
    }
    let fds = protox::compile(&files, [PROTO_ROOT])?;
    let out = PathBuf::from(std::env::var("OUT_DIR")?);
    let encoded = fds.encode_to_vec();
    std::fs::write(out.join("kbreg_descriptor.bin"), &encoded)?;
    pbjson_build::Builder::new()
        .register_descriptors(&encoded)?
        .emit_fields()
        .build(&[".kbreg.v1"])?;
    tonic_prost_build::configure()
        .build_server(true)
        .build_client(true)
        .compile_fds(fds)?;
    Ok(())
}
