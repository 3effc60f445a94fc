//! What the end-to-end test crates share: a `kbreg serve` process on free ports. Each crate
//! uses part of it.
#![allow(dead_code)]

pub(crate) mod certs;
#[path = "../../crates/server/tests/support/common.rs"]
mod common;
#[path = "../../crates/server/tests/support/http.rs"]
pub(crate) mod http;
#[allow(unused_imports)] // each test crate uses part of it
pub(crate) use common::*;

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};
use tonic::transport::Channel;

/// A `kbreg serve` process (gRPC, and the SPARQL endpoint if asked), killed on drop.
pub(crate) struct Server {
    child: Child,
    /// The gRPC address.
    pub grpc: String,
    /// The SPARQL endpoint's address, when started with one.
    pub http: Option<String>,
}

impl Server {
    /// `kbreg serve` on a free port, with `extra` arguments.
    pub(crate) fn start(extra: &[&str]) -> Server {
        Server::spawn(false, extra)
    }

    /// `kbreg serve` with the SPARQL endpoint too, both on free ports.
    pub(crate) fn start_with_http(extra: &[&str]) -> Server {
        Server::spawn(true, extra)
    }

    /// `kbreg serve` on a free port keeping its agents in the store at `dir`.
    pub(crate) fn start_on(dir: &std::path::Path, extra: &[&str]) -> Server {
        let dir = dir.to_str().expect("a UTF-8 path");
        let mut args = vec!["--data", dir];
        args.extend_from_slice(extra);
        Server::spawn(false, &args)
    }

    /// The binary is this build's, or `$KBREG_SERVER_BIN` (a release build, for the soak).
    fn spawn(http: bool, extra: &[&str]) -> Server {
        let bin = std::env::var("KBREG_SERVER_BIN")
            .unwrap_or_else(|_| env!("CARGO_BIN_EXE_kbreg").to_string());
        let mut cmd = Command::new(bin);
        cmd.args(["serve", "--addr", "127.0.0.1:0"]);
        if http {
            cmd.args(["--http", "127.0.0.1:0"]);
        }
        if !extra.contains(&"--data") {
            // tests run side by side: none of them shares the default store
            cmd.arg("--in-memory");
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
    pub(crate) async fn channel(&self) -> Channel {
        connect(&self.grpc).await
    }
}

impl Server {
    /// Kills the server with SIGKILL (no shutdown, no final checkpoint) and waits for it.
    pub(crate) fn kill(mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }

    /// The server's process id.
    pub(crate) fn pid(&self) -> u32 {
        self.child.id()
    }

    /// The server's resident memory now, in bytes (`VmRSS` in `/proc`).
    pub(crate) fn rss_bytes(&self) -> u64 {
        let status =
            std::fs::read_to_string(format!("/proc/{}/status", self.pid())).expect("/proc");
        let kib: u64 = status
            .lines()
            .find_map(|l| l.strip_prefix("VmRSS:"))
            .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
            .expect("VmRSS");
        kib * 1024
    }

    /// CPU time the server has used so far, in seconds (user + system, from `/proc`).
    pub(crate) fn cpu_seconds(&self) -> f64 {
        let stat = std::fs::read_to_string(format!("/proc/{}/stat", self.pid())).expect("/proc");
        // the fields after the command name, which is in parentheses
        let fields: Vec<&str> = stat
            .rsplit_once(')')
            .expect("stat")
            .1
            .split_whitespace()
            .collect();
        let ticks: f64 = fields[11].parse::<f64>().unwrap() + fields[12].parse::<f64>().unwrap();
        ticks / 100.0
    }

    /// Sends SIGTERM and waits up to `within` for the process to exit; its status, or `None`.
    pub(crate) fn terminate(
        &mut self,
        within: std::time::Duration,
    ) -> Option<std::process::ExitStatus> {
        let _ = Command::new("kill")
            .args(["-TERM", &self.pid().to_string()])
            .status();
        let start = std::time::Instant::now();
        while start.elapsed() < within {
            if let Ok(Some(status)) = self.child.try_wait() {
                return Some(status);
            }
            std::thread::sleep(std::time::Duration::from_millis(50));
        }
        None
    }
}

/// `kbreg console ARGS` with `env` set (and `$KBREG_TOKEN` unset unless given), fed `script`:
/// (success, stdout, stderr).
pub(crate) fn console(args: &[&str], env: &[(&str, &str)], script: &str) -> (bool, String, String) {
    use std::io::Write;
    let mut child = Command::new(env!("CARGO_BIN_EXE_kbreg"))
        .arg("console")
        .args(args)
        .env_remove("KBREG_TOKEN")
        .envs(env.iter().copied())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // a console that exits early (no server to connect to) closes its stdin: not an error here
    let _ = child.stdin.take().unwrap().write_all(script.as_bytes());
    let out = child.wait_with_output().unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}
