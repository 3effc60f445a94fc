//! Compiles the gRPC API (`proto/kbreg/v1/*.proto`) without a system `protoc`: protox parses
//! the files into a descriptor set, kept encoded for server reflection, and tonic-prost-build
//! generates the messages, servers and clients from it.

use prost::Message;
use std::path::PathBuf;

const PROTOS: &[&str] = &[
    "proto/kbreg/v1/types.proto",
    "proto/kbreg/v1/agents.proto",
    "proto/kbreg/v1/facts.proto",
    "proto/kbreg/v1/sparql.proto",
    "proto/kbreg/v1/diff.proto",
    "proto/kbreg/v1/reg.proto",
];

fn main() -> Result<(), Box<dyn std::error::Error>> {
    println!("cargo:rerun-if-changed=proto");
    for p in PROTOS {
        println!("cargo:rerun-if-changed={p}");
    }
    let fds = protox::compile(PROTOS, ["proto"])?;
    let out = PathBuf::from(std::env::var("OUT_DIR")?);
    std::fs::write(out.join("kbreg_descriptor.bin"), fds.encode_to_vec())?;
    tonic_prost_build::configure()
        .build_server(true)
        .build_client(true)
        .compile_fds(fds)?;
    Ok(())
}
