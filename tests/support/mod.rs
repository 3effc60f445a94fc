//! What the end-to-end test crates share: a `kbreg serve` process on free ports. Each crate
//! uses part of it.
#![allow(dead_code)]

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};
use tonic::transport::Channel;

/// A `kbreg serve` process (gRPC, and the SPARQL endpoint if asked), killed on drop.
pub struct Server {
    child: Child,
    /// The gRPC address.
    pub grpc: String,
    /// The SPARQL endpoint's address, when started with one.
    pub http: Option<String>,
}

impl Server {
    /// `kbreg serve` on a free port, with `extra` arguments.
    pub fn start(extra: &[&str]) -> Server {
        Server::spawn(false, extra)
    }

    /// `kbreg serve` with the SPARQL endpoint too, both on free ports.
    pub fn start_with_http(extra: &[&str]) -> Server {
        Server::spawn(true, extra)
    }

    fn spawn(http: bool, extra: &[&str]) -> Server {
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_kbreg"));
        cmd.args(["serve", "--addr", "127.0.0.1:0"]);
        if http {
            cmd.args(["--http", "127.0.0.1:0"]);
        }
        let mut child = cmd
            .args(extra)
            .env("RUST_LOG", "warn")
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("kbreg serve starts");
        let mut out = BufReader::new(child.stdout.take().expect("stdout"));
        let mut line = |prefix: &str| {
            let mut l = String::new();
            out.read_line(&mut l)
                .expect("the server prints its addresses");
            l.trim()
                .strip_prefix(prefix)
                .unwrap_or_else(|| panic!("expected {prefix:?}, got {l:?}"))
                .to_string()
        };
        let grpc = line("kbreg listening on ");
        let http = http.then(|| line("kbreg http on "));
        Server { child, grpc, http }
    }

    /// A gRPC channel to the server.
    pub async fn channel(&self) -> Channel {
        Channel::from_shared(format!("http://{}", self.grpc))
            .unwrap()
            .connect()
            .await
            .expect("connects")
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}
