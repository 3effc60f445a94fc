//! `kbreg serve`: the gRPC service on a world of agents loaded from files (by default, the
//! bundled cube-sorting scene with a `robot` and a `human_0` agent), and with `--http` the
//! SPARQL 1.1 Protocol endpoint on the same agents.

use super::seeds::{self, Seeded, Seeds};
use anyhow::Context;
use kbreg_core::World;
use kbreg_server::http;
use kbreg_server::net::{ConnectionLimits, LimitedListener};
use kbreg_server::service::{self, Config};
use kbreg_server::{Server, tls};
use kbreg_store::{SetAsideKind, Store};
use std::io::IsTerminal;
use std::net::SocketAddr;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// Arguments of `kbreg serve`.
#[derive(clap::Args, Debug)]
pub(super) struct ServeArgs {
    /// Address to listen on (`127.0.0.1:0` picks a free port; the bound address is printed).
    #[arg(long, default_value = "127.0.0.1:50051")]
    addr: SocketAddr,
    /// Common-ground files or directories, loaded into every agent of `--agent`.
    #[arg(long)]
    common: Vec<PathBuf>,
    /// An agent and its own files: `NAME=PATH[,PATH…]`, or `NAME` for the common files only.
    /// Without `--agent`: `robot` and `human_0`. Without `--common` and `--agent`: the bundled
    /// cube-sorting scene.
    #[arg(long = "agent", value_name = "NAME[=PATH,…]")]
    agents: Vec<String>,
    /// Seconds a REG cursor lives after its last use.
    #[arg(long, default_value_t = 60.0)]
    cursor_ttl: f64,
    /// The most cursors open at once.
    #[arg(long, default_value_t = 10_000)]
    max_cursors: usize,
    /// The largest request or answer, in MiB (an HTTP request body too).
    #[arg(long, default_value_t = 16)]
    max_message_mib: usize,
    /// Also serve the SPARQL 1.1 Protocol over HTTP here (`127.0.0.1:0` picks a free port;
    /// the bound address is printed as `kbreg http on ADDR`). Off unless given.
    #[arg(long, value_name = "ADDR")]
    http: Option<SocketAddr>,
    /// The longest any call may run, in seconds (gRPC and HTTP alike; a gRPC client's shorter
    /// deadline applies first): its work is stopped then and a write not yet applied is
    /// abandoned.
    #[arg(long, default_value_t = 30.0, value_name = "SECONDS")]
    query_timeout: f64,
    /// The most search nodes one REG call may expand (a request may ask for fewer); a target
    /// that needs more is answered `budget_exhausted`.
    #[arg(long, default_value_t = service::DEFAULT_REG_MAX_NODES, value_name = "N")]
    reg_max_nodes: usize,
    /// A directory whose files clients may name in `CreateAgent`/`Load` (repeatable). Without
    /// it, clients can send documents inline only: the server reads no file a client names.
    #[arg(long = "allow-load", value_name = "DIR")]
    allow_load: Vec<PathBuf>,
    /// The most connections each listener keeps open at once (more are closed on arrival;
    /// keep it under the process' open-file limit).
    #[arg(long, default_value_t = 512, value_name = "N")]
    max_connections: usize,
    /// The most connections one IP address may keep open on each listener (default: a
    /// quarter of `--max-connections`).
    #[arg(long, value_name = "N")]
    max_connections_per_peer: Option<usize>,
    /// Seconds a new connection may take to start its first request (its TLS handshake
    /// included) before it is closed.
    #[arg(long, default_value_t = 10.0, value_name = "SECONDS")]
    first_request_timeout: f64,
    /// Seconds after which a connection on which no request ran is closed (clients
    /// reconnect); keepalive pings do not count.
    #[arg(long, default_value_t = 120.0, value_name = "SECONDS")]
    idle_timeout: f64,
    /// The most reads (queries, REG, diffs, interpretations) that run at once; four times as
    /// many may wait, in order, for their turn, and more are refused at once with
    /// RESOURCE_EXHAUSTED (HTTP 503). Writes have their own lane, at least 32 wide. Default:
    /// four per core.
    #[arg(long, value_name = "N")]
    max_calls: Option<usize>,
    /// A host name the SPARQL endpoint answers for besides the loopback ones (repeatable;
    /// against DNS rebinding). Beyond loopback and none given: any.
    #[arg(long = "http-allow-host", value_name = "NAME", requires = "http")]
    http_allow_hosts: Vec<String>,
    /// An origin (`https://host[:port]`) whose browser requests the SPARQL endpoint accepts
    /// besides its own (repeatable); other cross-origin requests are refused.
    #[arg(long = "http-allow-origin", value_name = "ORIGIN", requires = "http")]
    http_allow_origins: Vec<String>,
    #[command(flatten)]
    durability: Durability,
    #[command(flatten)]
    security: super::security::Security,
}

/// Where the agents live: a durable store by default.
#[derive(clap::Args, Debug)]
struct Durability {
    /// The durable store's directory: every acknowledged write is on disk there, and a
    /// restart restores every agent at its version. Default: `$KBREG_DATA`, else
    /// `$XDG_DATA_HOME/kbreg`, else `~/.local/share/kbreg`. Created when missing.
    #[arg(long, value_name = "DIR", conflicts_with = "in_memory")]
    data: Option<PathBuf>,
    /// Keep the agents in memory only: nothing is written, everything is lost at exit.
    #[arg(long)]
    in_memory: bool,
    /// Load the startup agents (`--agent`, or the bundled ones) from their files again,
    /// replacing what the store has of them. Without it, a startup agent the store already
    /// has is kept as stored.
    #[arg(long)]
    reload: bool,
}

/// The bundled scene: (name, Turtle), loaded into `robot` and `human_0`.
const BUNDLED: &[(&str, &str)] = &[
    (
        "ontologies/common/tabletop.ttl",
        include_str!("../../ontologies/common/tabletop.ttl"),
    ),
    (
        "ontologies/sorting/table.ttl",
        include_str!("../../ontologies/sorting/table.ttl"),
    ),
    (
        "ontologies/sorting/scene.ttl",
        include_str!("../../ontologies/sorting/scene.ttl"),
    ),
];

const DEFAULT_AGENTS: [&str; 2] = ["robot", "human_0"];

/// Whether a startup agent is loaded from its files.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Seed {
    /// Every startup agent (in memory, or `--reload`): replacing what the store has.
    All,
    /// Those the store lacks (`--agent` on an existing store).
    Missing,
    /// None: the implicit bundled agents on a store that exists (it may have deleted them).
    None,
}

/// A startup agent: its name, and its files (none: the bundled scene).
struct Startup {
    name: String,
    spec: String,
    own: Vec<PathBuf>,
    bundled: bool,
}

/// The startup agents: `--agent` and `--common`, or the bundled scene's two.
fn startup_agents(args: &ServeArgs) -> Vec<Startup> {
    if args.common.is_empty() && args.agents.is_empty() {
        return DEFAULT_AGENTS
            .iter()
            .map(|n| Startup {
                name: n.to_string(),
                spec: n.to_string(),
                own: Vec::new(),
                bundled: true,
            })
            .collect();
    }
    let specs: Vec<String> = if args.agents.is_empty() {
        DEFAULT_AGENTS.iter().map(|s| s.to_string()).collect()
    } else {
        args.agents.clone()
    };
    specs
        .into_iter()
        .map(|spec| {
            let (name, own) = match spec.split_once('=') {
                Some((n, paths)) => (n.trim(), paths.split(',').map(PathBuf::from).collect()),
                None => (spec.trim(), Vec::new()),
            };
            Startup {
                name: name.to_string(),
                own,
                bundled: false,
                spec: spec.clone(),
            }
        })
        .collect()
}

/// What the start does with one startup agent.
enum Plan {
    Keep,
    Create,
    /// Delete the stored one, then create it from its files.
    Replace,
}

/// Loads the startup agents into `world` (see [`Seed`]), recording in `record` what each was
/// seeded from. Against a store: a stored agent seeded from other files than this start names
/// is replaced when it has no writes of its own, and the start is refused (nothing changed)
/// when it has: its writes are never dropped silently. Each agent is created in one step (one
/// journal record), so a crash never leaves half of one behind.
fn seed(world: &World, args: &ServeArgs, seed: Seed, record: &mut Seeds) -> anyhow::Result<()> {
    let agents = startup_agents(args);
    let mut plans = Vec::with_capacity(agents.len());
    for a in &agents {
        let (files, digest) = if a.bundled {
            let names = BUNDLED
                .iter()
                .map(|(n, _)| format!("(bundled) {n}"))
                .collect();
            (names, seeds::digest_texts(BUNDLED))
        } else {
            let paths: Vec<PathBuf> = args.common.iter().chain(&a.own).cloned().collect();
            seeds::digest_files(&paths).with_context(|| format!("--agent {}", a.spec))?
        };
        let stored = world.agent(&a.name).ok();
        let plan = match (seed, &stored) {
            // the implicit bundled agents of a store that exists: it may have deleted them
            (Seed::None, _) => Plan::Keep,
            (Seed::All, Some(_)) => Plan::Replace,
            (_, None) => Plan::Create,
            (Seed::Missing, Some(agent)) => match record.get(&a.name) {
                Some(was) if was.digest == digest && was.files == files => Plan::Keep,
                Some(was) if agent.version() == was.version => {
                    tracing::warn!(
                        agent = %a.name,
                        was = %was.files.join(", "),
                        now = %files.join(", "),
                        "the agent's files changed since it was seeded, and it has no writes of \
                         its own: loaded again from the new files"
                    );
                    Plan::Replace
                }
                was => anyhow::bail!(stale_message(&a.name, agent.version(), was, &files)),
            },
        };
        plans.push((plan, files, digest));
    }
    for (a, (plan, files, digest)) in agents.iter().zip(plans) {
        if let Plan::Keep = plan {
            if world.agent(&a.name).is_ok() {
                tracing::info!(agent = %a.name, "agent kept from the store");
            }
            continue;
        }
        if let Plan::Replace = plan {
            world.delete_agent(&a.name)?;
        }
        let agent = if a.bundled {
            // the names read are pinned until the agent holding them is published
            let stage = world.terms().stage();
            let mut edits = Vec::new();
            for (file, text) in BUNDLED {
                let (more, _) = kbreg_core::load::read_text(world.terms(), text, "ttl", file)
                    .with_context(|| format!("bundled {file}"))?;
                edits.extend(more);
            }
            let agent = world.create_agent_with(
                &a.name,
                edits,
                &kbreg_core::kb::WriteOptions::default(),
            )?;
            stage.commit();
            tracing::info!(agent = %a.name, "agent loaded from the bundled cube-sorting scene");
            agent
        } else {
            let agent = world
                .create_agent_from(&a.name, &args.common, &a.own)
                .with_context(|| format!("--agent {}", a.spec))?;
            tracing::info!(agent = %a.name, version = agent.version(), "agent loaded");
            agent
        };
        record.set(
            &a.name,
            Seeded {
                version: agent.version(),
                digest,
                files,
            },
        );
    }
    Ok(())
}

/// Why a start is refused: the store's agent has writes of its own and other files are named.
fn stale_message(agent: &str, version: u64, was: Option<&Seeded>, now: &[String]) -> String {
    let origin = match was {
        Some(was) => format!(
            "was seeded from {} (version {}) and has writes of its own since",
            was.files.join(", "),
            was.version
        ),
        None => "was not seeded by a start this store recorded (a client created it, or an \
                 older kbreg seeded it)"
            .to_string(),
    };
    format!(
        "agent `{agent}` of the store is at version {version}: it {origin}; this start names \
         {}. Nothing was changed. To replace it by these files, start with --reload (its writes \
         are lost: `kbreg dump --data DIR` keeps a copy); to keep it, name its files again; or \
         use another store (--data OTHER_DIR, or --in-memory)",
        now.join(", ")
    )
}

/// The default data directory: `$KBREG_DATA`, `$XDG_DATA_HOME/kbreg`, `~/.local/share/kbreg`.
pub(crate) fn default_data_dir() -> PathBuf {
    let var = |k: &str| {
        std::env::var_os(k)
            .filter(|v| !v.is_empty())
            .map(PathBuf::from)
    };
    var("KBREG_DATA")
        .or_else(|| var("XDG_DATA_HOME").map(|d| d.join("kbreg")))
        .or_else(|| var("HOME").map(|h| h.join(".local/share/kbreg")))
        .unwrap_or_else(|| PathBuf::from("kbreg-data"))
}

/// The world the server starts with, and the store that keeps it (none with `--in-memory`).
fn world(args: &ServeArgs) -> anyhow::Result<(World, Option<Arc<Store>>)> {
    let d = &args.durability;
    if d.in_memory {
        let world = World::new();
        seed(&world, args, Seed::All, &mut Seeds::default())?;
        tracing::warn!("--in-memory: nothing is written; every change is lost at exit");
        return Ok((world, None));
    }
    let dir = d.data.clone().unwrap_or_else(default_data_dir);
    let (world, store, report) = Store::open(&dir)?;
    tracing::info!(
        dir = %dir.display(),
        created = report.created,
        agents = report.agents,
        statements = report.statements,
        log_records = report.log_records,
        read_ms = report.read_time.as_millis(),
        rebuild_ms = report.rebuild_time.as_millis(),
        "durable store opened (--in-memory for none)"
    );
    if let Some(aside) = &report.set_aside {
        let why = match aside.kind {
            SetAsideKind::Unfinished => {
                "set aside an unfinished write at the end of the log (its flush never \
                 completed, so it was never acknowledged)"
            }
            SetAsideKind::ShortSegment => {
                "removed a log segment shorter than its header (its creation was interrupted, \
                 a full disk?): it held no record"
            }
        };
        tracing::warn!(
            file = %aside.file.display(),
            at = aside.at,
            len = aside.len,
            "{why}"
        );
    }
    let implicit = args.common.is_empty() && args.agents.is_empty();
    let mode = match (d.reload, report.created, implicit) {
        (true, ..) | (false, true, _) => Seed::All,
        (false, false, true) => Seed::None,
        (false, false, false) => Seed::Missing,
    };
    let mut record = Seeds::read(&dir);
    seed(&world, args, mode, &mut record)
        .with_context(|| format!("the store {}", dir.display()))?;
    record
        .write(&dir)
        .with_context(|| format!("cannot record the startup agents in {}", dir.display()))?;
    Ok((world, Some(store)))
}

/// Folds the log into a checkpoint whenever it has grown enough, until `stopped`.
fn checkpointer(core: service::Shared, store: Arc<Store>, stopped: Arc<AtomicBool>) {
    while !stopped.load(Ordering::Relaxed) {
        std::thread::sleep(Duration::from_millis(500));
        if store.checkpoint_due() {
            checkpoint(&core, &store);
        }
    }
}

fn checkpoint(core: &service::Shared, store: &Store) {
    match store.checkpoint(core.world()) {
        Ok(r) => tracing::info!(
            agents = r.agents,
            bytes = r.bytes,
            ms = r.time.as_millis(),
            "checkpoint written"
        ),
        Err(e) => {
            let e = anyhow::Error::new(e);
            tracing::error!("checkpoint failed (the log is kept): {e:#}")
        }
    }
}

/// Resolves on Ctrl-C or SIGTERM.
async fn shutdown_signal() {
    let ctrl_c = async {
        let _ = tokio::signal::ctrl_c().await;
    };
    #[cfg(unix)]
    let term = async {
        match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(mut s) => {
                s.recv().await;
            }
            Err(_) => std::future::pending::<()>().await,
        }
    };
    #[cfg(not(unix))]
    let term = std::future::pending::<()>();
    tokio::select! {
        _ = ctrl_c => {},
        _ = term => {},
    }
    tracing::info!("shutting down: finishing the calls in progress");
}

/// The lanes of `--max-calls N` (see `service::admission`), else this machine's defaults.
fn admission_limits(max_calls: Option<usize>) -> service::admission::Limits {
    use service::admission::{LaneLimits, Limits};
    let Some(n) = max_calls else {
        return Limits::for_this_machine();
    };
    let lane = |running: usize| LaneLimits {
        running,
        waiting: 4 * running,
    };
    Limits {
        read: lane(n.max(1)),
        write: lane(n.max(32)),
    }
}

/// Runs `kbreg serve`.
pub(super) fn run(args: ServeArgs) -> anyhow::Result<ExitCode> {
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("info")),
        )
        .with_writer(std::io::stderr)
        .with_ansi(std::io::stderr().is_terminal())
        .init();
    let secured = args.security.load(args.addr, args.http)?;
    let config = Config {
        cursor_ttl: seconds(args.cursor_ttl, "--cursor-ttl")?,
        max_cursors: args.max_cursors,
        max_message_bytes: args.max_message_mib.saturating_mul(1 << 20),
        call_timeout: seconds(args.query_timeout, "--query-timeout")?,
        reg_max_nodes: args.reg_max_nodes,
        allow_load: service::AllowedDirs::new(&args.allow_load).context("--allow-load")?,
        access: secured.access.clone(),
        admission: admission_limits(args.max_calls),
    };
    let max_connections = args.max_connections.max(1);
    let limits = ConnectionLimits {
        max_connections,
        max_per_peer: args
            .max_connections_per_peer
            .unwrap_or(max_connections / 4)
            .max(1),
        first_request: seconds(args.first_request_timeout, "--first-request-timeout")?,
        idle_timeout: seconds(args.idle_timeout, "--idle-timeout")?,
    };
    let policy = http::Policy {
        hosts: args.http_allow_hosts.clone(),
        public: args.http.is_some_and(|a| !a.ip().is_loopback()),
        origins: args.http_allow_origins.clone(),
        // the work's own limit, and time to read the body and send the answer
        timeout: config.call_timeout + Duration::from_secs(5),
    };
    let (world, store) = world(&args)?;
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()?;
    let code = runtime.block_on(async {
        let listener = tokio::net::TcpListener::bind(args.addr)
            .await
            .with_context(|| format!("cannot listen on {}", args.addr))?;
        let http_listener = match args.http {
            Some(a) => Some(
                tokio::net::TcpListener::bind(a)
                    .await
                    .with_context(|| format!("cannot listen on {a} (--http)"))?,
            ),
            None => None,
        };
        let listener = tls::Listener::new(
            LimitedListener::new(listener, limits),
            secured.server_config(b"h2")?,
        );
        let http_tls = secured.server_config(b"http/1.1")?;
        let http_listener =
            http_listener.map(|l| tls::Listener::new(LimitedListener::new(l, limits), http_tls));
        if listener.is_tls() {
            tracing::info!("TLS on both listeners");
        }
        let addr = listener.local_addr()?;
        println!("kbreg listening on {addr}");
        if let Some(l) = &http_listener {
            println!("kbreg http on {}", l.local_addr()?);
        }
        tracing::info!(%addr, agents = ?world.agent_names(), "serving kbreg.v1");
        let core = service::Core::new(world, config);
        let stop_checkpoints = Arc::new(AtomicBool::new(false));
        if let Some(store) = &store {
            let (core, store, stop) = (core.clone(), store.clone(), stop_checkpoints.clone());
            std::thread::spawn(move || checkpointer(core, store, stop));
        }
        let mut server = Server::new(core.clone(), listener);
        if let Some(l) = http_listener {
            tracing::info!(addr = %l.local_addr()?, "serving the SPARQL 1.1 Protocol");
            server = server.with_http(l, policy);
        }
        // one signal stops both servers, and cancels every call in progress
        server.serve(shutdown_signal()).await?;
        stop_checkpoints.store(true, Ordering::Relaxed);
        if let Some(store) = &store {
            // the next start reads one checkpoint instead of replaying the log
            checkpoint(&core, store);
        }
        tracing::info!("stopped");
        anyhow::Ok(ExitCode::SUCCESS)
    });
    // blocking work that ignored its cancellation must not keep the process alive
    runtime.shutdown_timeout(Duration::from_secs(1));
    code
}

/// A positive duration given in seconds by `flag`.
fn seconds(value: f64, flag: &str) -> anyhow::Result<Duration> {
    if !(value.is_finite() && value > 0.0) {
        anyhow::bail!("{flag} must be a positive number of seconds");
    }
    Ok(Duration::from_secs_f64(value))
}
