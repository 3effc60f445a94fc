//! The gRPC service (`kbreg.v1`, see `proto/kbreg/v1/`): a thin adapter from the API to the
//! library, one file per service.
//!
//! Every call decodes its request ([`convert`]), takes the agent's current snapshot (with the
//! overlay applied, when there is one: [`view`]), does the library work on the blocking pool
//! ([`run`]: within the call's deadline, panics caught) and encodes the answer with the version
//! it was computed on. Library errors become status codes in `error`.

pub mod admission;
mod agents;
mod call;
pub mod convert;
mod cursors;
mod diff;
mod error;
mod facts;
mod files;
mod interpret;
pub mod json;
mod learn;
mod limits;
pub(crate) mod plan;
mod reg;
mod sparql;

use crate::auth::grpc::Scoped;
pub use call::{Call, Deadline, Stopped};
pub(crate) use error::clip;
pub use files::AllowedDirs;
use kbreg_core::reg::RegEngine;
use kbreg_core::{Snapshot, World};
use std::future::Future;
use std::sync::Arc;
use std::time::Duration;
use tonic::{Request, Status};

/// The generated messages, servers and clients of `kbreg.v1`.
#[allow(missing_docs, dead_code, clippy::all, clippy::pedantic)]
pub mod pb {
    tonic::include_proto!("kbreg.v1");
    // the proto3 JSON mapping of every message (the HTTP listener's JSON API)
    include!(concat!(env!("OUT_DIR"), "/kbreg.v1.serde.rs"));

    /// The encoded descriptor set of `kbreg.v1`, for server reflection.
    pub const FILE_DESCRIPTOR_SET: &[u8] =
        include_bytes!(concat!(env!("OUT_DIR"), "/kbreg_descriptor.bin"));
}

/// Server settings.
#[derive(Debug, Clone)]
pub struct Config {
    /// How long a REG cursor lives after its last use.
    pub cursor_ttl: Duration,
    /// How many cursors may be open at once.
    pub max_cursors: usize,
    /// The largest request or answer, in bytes.
    pub max_message_bytes: usize,
    /// The longest any call may run, whatever deadline its client gave (or none): its work is
    /// cancelled then, and it answers `DEADLINE_EXCEEDED` (a REG, `budget_exhausted`).
    pub call_timeout: Duration,
    /// The most search nodes one REG call may expand (a client may ask for fewer).
    pub reg_max_nodes: usize,
    /// The directories clients may load server-side files from (none: loading is off).
    pub allow_load: AllowedDirs,
    /// Who may call (`--tokens`): checked on gRPC and HTTP alike.
    pub access: crate::auth::Access,
    /// How many calls run at once, and wait, in each lane.
    pub admission: admission::Limits,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            cursor_ttl: Duration::from_secs(60),
            max_cursors: 10_000,
            max_message_bytes: 16 << 20,
            call_timeout: Duration::from_secs(30),
            reg_max_nodes: DEFAULT_REG_MAX_NODES,
            allow_load: AllowedDirs::default(),
            access: crate::auth::Access::default(),
            admission: admission::Limits::for_this_machine(),
        }
    }
}

/// The default node budget of one REG search (about 100 MB of search state at most); the
/// CLI's and the server's flags override it.
pub const DEFAULT_REG_MAX_NODES: usize = kbreg_core::reg::DEFAULT_MAX_NODES;

/// What every service shares: the agents, the REG engine (and its index cache), the cursors,
/// the calls in flight.
pub struct Core {
    world: World,
    engine: RegEngine,
    interpreter: kbreg_core::understand::Interpreter,
    cursors: cursors::Cursors,
    config: Config,
    inflight: call::Inflight,
    admission: admission::Admission,
}

/// The shared state, as the services hold it.
pub type Shared = Arc<Core>;

impl Core {
    /// The state of a server over `world`.
    pub fn new(world: World, config: Config) -> Shared {
        Arc::new(Core {
            world,
            engine: RegEngine::new(),
            interpreter: kbreg_core::understand::Interpreter::new(),
            cursors: cursors::Cursors::new(config.cursor_ttl, config.max_cursors),
            admission: admission::Admission::new(config.admission),
            config,
            inflight: call::Inflight::default(),
        })
    }

    /// The agents, shared with the other adapters (the SPARQL Protocol endpoint).
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The server settings.
    pub fn config(&self) -> &Config {
        &self.config
    }

    /// Stops every call in flight (shutdown): their work is cancelled, writes not yet
    /// committed are abandoned, and later calls are refused with `UNAVAILABLE`.
    pub fn shut_down(&self) {
        self.inflight.cancel_all();
    }

    /// True once [`Core::shut_down`] has run (long-lived answers, such as event streams,
    /// end then).
    pub fn is_shutting_down(&self) -> bool {
        self.inflight.is_closed()
    }

    /// A new call whose client asked for `timeout` (if any): the server's own limit applies
    /// too, whichever comes first.
    pub fn call(&self, timeout: Option<Duration>) -> Call {
        let limit = self.config.call_timeout;
        Call::new(
            timeout.map_or(limit, |t| t.min(limit)),
            self.config.reg_max_nodes,
        )
    }

    /// Runs work on the blocking pool as a call (see `call::run`), for the other adapters.
    pub async fn run_call<T: Send + 'static>(
        &self,
        call: Call,
        work: impl FnOnce(&Call) -> T + Send + 'static,
    ) -> Result<T, Stopped> {
        call::run(&self.inflight, &self.admission, call, work).await
    }
}

/// Runs a gRPC call's work (see `call::run`): a call stopped at its deadline answers
/// `DEADLINE_EXCEEDED` (nothing applied), one stopped by shutdown `UNAVAILABLE`, a panic
/// `INTERNAL`.
pub async fn run<T: Send + 'static>(
    core: &Core,
    call: Call,
    work: impl FnOnce(&Call) -> Result<T, Status> + Send + 'static,
) -> Result<T, Status> {
    call::run(&core.inflight, &core.admission, call, work)
        .await
        .map_err(|stopped| match stopped {
        Stopped::Deadline(timeout) => Status::deadline_exceeded(format!(
            "the call's deadline ({} ms) ran out before the answer was ready; nothing was applied",
            timeout.as_millis()
        )),
        Stopped::ShuttingDown => Status::unavailable("the server is shutting down"),
        Stopped::Busy(limits) => Status::resource_exhausted(busy(limits)),
        Stopped::Crashed(what) => Status::internal(format!(
            "internal error: the request {what} (a bug, logged by the server; the server is still up)"
        )),
    })?
}

/// The message of a call refused because its lane is full.
pub fn busy(limits: admission::LaneLimits) -> String {
    format!(
        "the server is busy: {} calls of this kind run and {} wait already; nothing was \
         done, retry later",
        limits.running, limits.waiting
    )
}

/// Handles a call: `work` runs on the blocking pool (see [`run`]) with the shared state, the
/// request and the call.
pub async fn handle<Q, A>(
    core: &Shared,
    request: Request<Q>,
    work: fn(&Core, Q, &Call) -> Result<A, Status>,
) -> Result<tonic::Response<A>, Status>
where
    Q: Scoped + Send + 'static,
    A: Send + 'static,
{
    let call = core.call(Deadline::requested(&request));
    handle_call(core, call, request, work).await
}

/// [`handle`] for a call that writes: it gives up when it could no longer commit in time
/// (see [`Call::as_write`]).
pub async fn handle_write<Q, A>(
    core: &Shared,
    request: Request<Q>,
    work: fn(&Core, Q, &Call) -> Result<A, Status>,
) -> Result<tonic::Response<A>, Status>
where
    Q: Scoped + Send + 'static,
    A: Send + 'static,
{
    let call = core.call(Deadline::requested(&request)).as_write();
    handle_call(core, call, request, work).await
}

/// [`handle`] for a call whose work is cheap whatever the request (an agent's version, the
/// list of agents): it runs at once on the worker that received it, never waiting for a turn
/// behind expensive calls (a panic is still `INTERNAL`).
pub async fn handle_cheap<Q, A>(
    core: &Shared,
    request: Request<Q>,
    work: fn(&Core, Q, &Call) -> Result<A, Status>,
) -> Result<tonic::Response<A>, Status>
where
    Q: Scoped + Send + 'static,
    A: Send + 'static,
{
    let call = core.call(Deadline::requested(&request));
    if core.inflight.is_closed() {
        return Err(Status::unavailable("the server is shutting down"));
    }
    crate::auth::grpc::authorize(&request)?;
    let req = request.into_inner();
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| work(core, req, &call)))
        .unwrap_or_else(|_| {
            tracing::error!("a cheap request panicked");
            Err(Status::internal(
                "internal error: the request panicked (a bug, logged by the server; the \
                 server is still up)",
            ))
        })
        .map(tonic::Response::new)
}

/// Nodes a REG search may take on the worker thread that received its call (see
/// [`handle_small_first`]): a few hundred µs at most on the largest bundled scenes.
pub const INLINE_REG_NODES: usize = 256;

/// [`handle`] for a read that usually takes microseconds (a REG search): when `small` says
/// the request is small, its work first runs on the worker thread that received it, with
/// every REG search capped at [`INLINE_REG_NODES`] nodes — bounded work, without the two
/// thread hand-offs and the deadline timer of the blocking pool, which cost more than such a
/// search. When `capped` says the capped answer ran out of nodes (or the work panicked), the
/// call runs again on the blocking pool with its full budget, as [`handle`] runs it.
pub async fn handle_small_first<Q, A>(
    core: &Shared,
    request: Request<Q>,
    small: fn(&Q) -> bool,
    capped: fn(&A) -> bool,
    work: fn(&Core, Q, &Call) -> Result<A, Status>,
) -> Result<tonic::Response<A>, Status>
where
    Q: Scoped + Clone + Send + 'static,
    A: Send + 'static,
{
    let call = core.call(Deadline::requested(&request));
    if !small(request.get_ref()) || core.inflight.is_closed() {
        return handle_call(core, call, request, work).await;
    }
    crate::auth::grpc::authorize(&request)?;
    let req = request.into_inner();
    let inline = call.with_reg_nodes_at_most(INLINE_REG_NODES);
    let attempt = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        work(core, req.clone(), &inline)
    }));
    match attempt {
        Ok(Ok(answer)) if !capped(&answer) => return Ok(tonic::Response::new(answer)),
        Ok(Err(status)) => return Err(status),
        // out of nodes, or a panic: the blocking pool runs it whole (and reports a panic)
        _ => {}
    }
    let shared = Arc::clone(core);
    run(core, call, move |call| work(&shared, req, call))
        .await
        .map(tonic::Response::new)
}

async fn handle_call<Q, A>(
    core: &Shared,
    call: Call,
    request: Request<Q>,
    work: fn(&Core, Q, &Call) -> Result<A, Status>,
) -> Result<tonic::Response<A>, Status>
where
    Q: Scoped + Send + 'static,
    A: Send + 'static,
{
    crate::auth::grpc::authorize(&request)?;
    let shared = Arc::clone(core);
    let req = request.into_inner();
    run(core, call, move |call| work(&shared, req, call))
        .await
        .map(tonic::Response::new)
}

/// The state a read call reads: the agent's current snapshot, checked against the expected
/// version, with the overlay (a planner's hypothetical changes) applied to a private copy.
pub fn view(
    core: &Core,
    agent: &str,
    overlay: Option<&pb::Overlay>,
    expected_version: Option<u64>,
    overlay_field: &str,
) -> Result<Arc<Snapshot>, Status> {
    let snap = snapshot(core, agent, expected_version)?;
    with_overlay(snap, overlay, overlay_field)
}

/// The agent's current snapshot, checked against the expected version.
pub fn snapshot(
    core: &Core,
    agent: &str,
    expected_version: Option<u64>,
) -> Result<Arc<Snapshot>, Status> {
    let agent = core.world.agent(agent).map_err(error::kb)?;
    let snap = agent.snapshot();
    if let Some(expected) = expected_version
        && expected != snap.version()
    {
        return Err(error::kb(kbreg_core::KbError::VersionConflict {
            agent: agent.name().to_string(),
            expected,
            actual: snap.version(),
        }));
    }
    Ok(snap)
}

/// `snap` with `overlay` (sent as `overlay_field`) applied to a private copy; `snap` itself
/// when there is no change.
pub fn with_overlay(
    snap: Arc<Snapshot>,
    overlay: Option<&pb::Overlay>,
    overlay_field: &str,
) -> Result<Arc<Snapshot>, Status> {
    match overlay {
        Some(o) if !o.changes.is_empty() => {
            let field = format!("{overlay_field}.changes");
            let changes = convert::changes(&o.changes, &field)?;
            let hypothetical = snap
                .overlay(&changes)
                .map_err(|e| error::batch(e, &field))?;
            Ok(Arc::new(hypothetical))
        }
        _ => Ok(snap),
    }
}

/// Serves every service, with health and reflection, on `listener` until `shutdown` resolves.
pub async fn serve(
    core: Shared,
    listener: impl Into<crate::tls::Listener>,
    shutdown: impl Future<Output = ()> + Send,
) -> Result<(), tonic::transport::Error> {
    use pb::{
        agents_server::AgentsServer, belief_diff_server::BeliefDiffServer,
        facts_server::FactsServer, interpret_server::InterpretServer, reg_server::RegServer,
        sparql_server::SparqlServer,
    };
    let max = core.config.max_message_bytes;
    let (health, health_service) = tonic_health::server::health_reporter();
    health.set_serving::<AgentsServer<agents::Service>>().await;
    health.set_serving::<FactsServer<facts::Service>>().await;
    health.set_serving::<SparqlServer<sparql::Service>>().await;
    health
        .set_serving::<BeliefDiffServer<diff::Service>>()
        .await;
    health.set_serving::<RegServer<reg::Service>>().await;
    health
        .set_serving::<InterpretServer<interpret::Service>>()
        .await;
    let reflection = |b: tonic_reflection::server::Builder<'static>| {
        b.register_encoded_file_descriptor_set(pb::FILE_DESCRIPTOR_SET)
            .register_encoded_file_descriptor_set(tonic_health::pb::FILE_DESCRIPTOR_SET)
    };
    let reflection_v1 = reflection(tonic_reflection::server::Builder::configure())
        .build_v1()
        .expect("the bundled descriptor sets are valid");
    let reflection_v1alpha = reflection(tonic_reflection::server::Builder::configure())
        .build_v1alpha()
        .expect("the bundled descriptor sets are valid");
    macro_rules! limited {
        ($server:ident, $service:expr) => {
            $server::new($service)
                .max_decoding_message_size(max)
                .max_encoding_message_size(max)
        };
    }
    tonic::transport::Server::builder()
        // a peer that stops answering pings is gone; streams per connection are bounded
        .http2_keepalive_interval(Some(Duration::from_secs(30)))
        .http2_keepalive_timeout(Some(Duration::from_secs(10)))
        .max_concurrent_streams(Some(256))
        .http2_max_header_list_size(Some(64 * 1024))
        // every request counts on its connection, refused ones too (see `net`)
        .layer(tower::util::MapResponseLayer::new(
            |r: tonic::codegen::http::Response<_>| r.map(tonic::body::Body::new),
        ))
        .layer(crate::net::TrackLayer)
        .layer(limits::response_layer())
        .layer(crate::auth::grpc::AuthLayer::new(
            core.config.access.clone(),
        ))
        .add_service(health_service)
        .add_service(reflection_v1)
        .add_service(reflection_v1alpha)
        .add_service(limited!(AgentsServer, agents::Service(core.clone())))
        .add_service(limited!(FactsServer, facts::Service(core.clone())))
        .add_service(limited!(SparqlServer, sparql::Service(core.clone())))
        .add_service(limited!(BeliefDiffServer, diff::Service(core.clone())))
        .add_service(limited!(RegServer, reg::Service(core.clone())))
        .add_service(limited!(InterpretServer, interpret::Service(core.clone())))
        .serve_with_incoming_shutdown(crate::tls::incoming(listener.into()), shutdown)
        .await
}

#[cfg(test)]
mod tests {
    use super::call::parse_timeout;
    use std::time::Duration;

    #[test]
    fn grpc_timeouts_parse() {
        assert_eq!(parse_timeout("250m"), Some(Duration::from_millis(250)));
        assert_eq!(parse_timeout("3S"), Some(Duration::from_secs(3)));
        assert_eq!(parse_timeout("999999999n"), None);
        assert_eq!(parse_timeout("m"), None);
        assert_eq!(parse_timeout("5x"), None);
    }

    /// A request that waited before its handler ran has only the rest of its timeout left.
    #[test]
    fn a_timeout_counts_from_the_arrival() {
        use super::call::Deadline;
        use std::time::Instant;
        let mut req = tonic::Request::new(());
        req.metadata_mut()
            .insert("grpc-timeout", "300m".parse().unwrap());
        assert!(Deadline::requested(&req).unwrap() > Duration::from_millis(290));
        let arrived = Instant::now()
            .checked_sub(Duration::from_millis(200))
            .unwrap();
        req.extensions_mut().insert(crate::net::Arrival(arrived));
        let left = Deadline::requested(&req).unwrap();
        assert!(left <= Duration::from_millis(100), "{left:?}");
        req.extensions_mut().insert(crate::net::Arrival(
            Instant::now().checked_sub(Duration::from_secs(1)).unwrap(),
        ));
        assert_eq!(Deadline::requested(&req), Some(Duration::ZERO));
    }
}
