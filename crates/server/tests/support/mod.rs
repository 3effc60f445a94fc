//! The service in-process for behaviour tests: a [`kbreg_server::Server`] on loopback port 0,
//! serving the bundled cube-sorting scene as `kbreg serve` does (`robot` and `human_0`), on a
//! runtime of its own, so that a test drives it from any thread or runtime as it would a
//! process. Each test crate uses part of it.
#![allow(dead_code)]

mod common;
pub(crate) mod http;
#[allow(unused_imports)] // each test crate uses part of it
pub(crate) use common::*;

use kbreg_core::World;
use kbreg_server::service::{AllowedDirs, Config, Core};
use std::path::{Path, PathBuf};
use std::time::Duration;
use tokio::sync::oneshot;
use tonic::transport::Channel;

/// The repository's root.
pub(crate) fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The bundled scene's files, the ones `kbreg serve` loads into each of its two agents.
const BUNDLED: [&str; 3] = [
    "ontologies/common/tabletop.ttl",
    "ontologies/sorting/table.ttl",
    "ontologies/sorting/scene.ttl",
];

/// A world with the bundled scene as `robot` and `human_0`.
pub(crate) fn bundled_world() -> World {
    let world = World::new();
    let files: Vec<PathBuf> = BUNDLED.iter().map(|f| repo().join(f)).collect();
    for agent in ["robot", "human_0"] {
        world
            .create_agent_from(agent, &[], &files)
            .expect("the bundled scene loads");
    }
    world
}

/// The pens and cups of the thesis' worked example, as the `robot` agent.
pub(crate) fn pens_and_cups() -> World {
    let world = World::new();
    world
        .create_agent_from(
            "robot",
            &[repo().join("ontologies/common/tabletop.ttl")],
            &[repo().join("ontologies/examples/pens_and_cups.ttl")],
        )
        .expect("the bundled scene loads");
    world
}

/// A running server, stopped on drop.
pub(crate) struct Server {
    /// The gRPC address.
    pub grpc: String,
    /// The SPARQL endpoint's address.
    pub http: Option<String>,
    stop: Option<oneshot::Sender<()>>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Server {
    /// The service on the bundled scene, configured by `flags` (`kbreg serve`'s: `--tokens`,
    /// `--allow-load`, `--cursor-ttl`, `--max-cursors`, `--max-message-mib`), or on the
    /// agents `--agent NAME=FILE` name instead.
    pub(crate) fn start(flags: &[&str]) -> Server {
        let (config, agents) = config(flags);
        let world = if agents.is_empty() {
            bundled_world()
        } else {
            let world = World::new();
            for (name, file) in agents {
                world
                    .create_agent_from(&name, &[], &[file])
                    .expect("the agent's file loads");
            }
            world
        };
        Server::on(world, config)
    }

    /// The same, the SPARQL endpoint's address given too.
    pub(crate) fn start_with_http(flags: &[&str]) -> Server {
        Server::start(flags)
    }

    /// The service on `world` with `config`, gRPC and HTTP on loopback port 0.
    pub(crate) fn on(world: World, config: Config) -> Server {
        let (addresses, bound) = std::sync::mpsc::channel();
        let (stop, stopped) = oneshot::channel::<()>();
        let thread = std::thread::spawn(move || {
            let runtime = tokio::runtime::Builder::new_multi_thread()
                .worker_threads(2)
                .enable_all()
                .build()
                .expect("a runtime");
            runtime.block_on(async move {
                let server = kbreg_server::Server::local(Core::new(world, config))
                    .await
                    .expect("binds loopback port 0");
                let grpc = server.grpc_addr().expect("a gRPC address");
                let http = server.http_addr().map(|a| a.expect("an HTTP address"));
                addresses.send((grpc, http)).expect("the test waits");
                let _ = server
                    .serve(async {
                        let _ = stopped.await;
                    })
                    .await;
            });
            runtime.shutdown_timeout(Duration::from_secs(1));
        });
        let (grpc, http) = bound.recv().expect("the server starts");
        Server {
            grpc: grpc.to_string(),
            http: http.map(|a| a.to_string()),
            stop: Some(stop),
            thread: Some(thread),
        }
    }

    /// Stops the server; true if it stopped within `within`.
    pub(crate) fn stop(&mut self, within: Duration) -> bool {
        if let Some(stop) = self.stop.take() {
            let _ = stop.send(());
        }
        let started = std::time::Instant::now();
        while self.thread.as_ref().is_some_and(|t| !t.is_finished()) {
            if started.elapsed() > within {
                return false;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        true
    }

    /// A gRPC channel to the server.
    pub(crate) async fn channel(&self) -> Channel {
        connect(&self.grpc).await
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        if let Some(stop) = self.stop.take() {
            let _ = stop.send(());
        }
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

/// The configuration `kbreg serve` makes of `flags` (those the tests use), and the agents
/// they name.
fn config(flags: &[&str]) -> (Config, Vec<(String, PathBuf)>) {
    let mut config = Config::default();
    let mut agents = Vec::new();
    let mut flags = flags.iter();
    while let Some(flag) = flags.next() {
        let value = *flags
            .next()
            .unwrap_or_else(|| panic!("{flag} takes a value"));
        let seconds = || -> f64 { value.parse().unwrap_or_else(|_| panic!("{flag} {value}")) };
        let count = || -> usize { value.parse().unwrap_or_else(|_| panic!("{flag} {value}")) };
        match *flag {
            "--tokens" => {
                let tokens = kbreg_server::auth::Tokens::load(Path::new(value)).expect("tokens");
                config.access = kbreg_server::auth::Access::Tokens(tokens);
            }
            "--allow-load" => {
                config.allow_load = AllowedDirs::new(&[PathBuf::from(value)]).expect("a directory");
            }
            "--cursor-ttl" => config.cursor_ttl = Duration::from_secs_f64(seconds()),
            "--max-cursors" => config.max_cursors = count(),
            "--max-message-mib" => config.max_message_bytes = count() << 20,
            "--agent" => {
                let (name, file) = value.split_once('=').expect("--agent NAME=FILE");
                agents.push((name.to_owned(), PathBuf::from(file)));
            }
            other => panic!("the in-process server takes no {other}"),
        }
    }
    (config, agents)
}
