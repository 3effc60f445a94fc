//! One kbreg server: the gRPC service and, when asked, the HTTP endpoint, on one core, started
//! and stopped together. The `kbreg serve` command wires its flags, TLS and the store to it;
//! tests start it in-process on loopback port 0 ([`Server::local`]).

use crate::http::{self, Policy};
use crate::net::{ConnectionLimits, LimitedListener};
use crate::service::{self, Shared};
use crate::tls::Listener;
use std::fmt;
use std::future::Future;
use std::net::SocketAddr;
use std::time::Duration;

/// How long the calls in progress get to finish after the stop signal, by default (they are
/// cancelled at once; this bounds what ignores it, like a load being read).
pub const DEFAULT_GRACE: Duration = Duration::from_secs(10);

/// A server of one core's agents: its gRPC listener, its HTTP listener if any.
pub struct Server {
    core: Shared,
    grpc: Listener,
    http: Option<(Listener, Policy)>,
    grace: Duration,
}

/// Why a server stopped other than by its stop signal.
#[derive(Debug)]
pub enum ServeError {
    /// The gRPC server failed.
    Grpc(tonic::transport::Error),
    /// The HTTP endpoint failed.
    Http(std::io::Error),
}

impl fmt::Display for ServeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ServeError::Grpc(e) => write!(f, "gRPC server: {e}"),
            ServeError::Http(e) => write!(f, "HTTP server: {e}"),
        }
    }
}

impl std::error::Error for ServeError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            ServeError::Grpc(e) => Some(e),
            ServeError::Http(e) => Some(e),
        }
    }
}

impl Server {
    /// A server of `core` on the gRPC listener `grpc`.
    pub fn new(core: Shared, grpc: impl Into<Listener>) -> Server {
        Server {
            core,
            grpc: grpc.into(),
            http: None,
            grace: DEFAULT_GRACE,
        }
    }

    /// Also serves the HTTP endpoint (SPARQL 1.1 Protocol, JSON API, workbench) on `listener`.
    pub fn with_http(mut self, listener: impl Into<Listener>, policy: Policy) -> Server {
        self.http = Some((listener.into(), policy));
        self
    }

    /// How long the calls in progress may finish after the stop signal.
    pub fn with_grace(mut self, grace: Duration) -> Server {
        self.grace = grace;
        self
    }

    /// Both listeners on `127.0.0.1`, ports chosen by the system, without TLS: a server for
    /// tests and examples in the same process.
    pub async fn local(core: Shared) -> std::io::Result<Server> {
        let limits = ConnectionLimits {
            max_connections: 256,
            max_per_peer: 256,
            first_request: Duration::from_secs(10),
            idle_timeout: Duration::from_secs(60),
        };
        let bind = || async {
            let l = tokio::net::TcpListener::bind(("127.0.0.1", 0)).await?;
            std::io::Result::Ok(LimitedListener::new(l, limits))
        };
        let policy = Policy {
            hosts: Vec::new(),
            public: false,
            origins: Vec::new(),
            timeout: core.config().call_timeout + Duration::from_secs(5),
        };
        let grpc = bind().await?;
        let web = bind().await?;
        Ok(Server::new(core, grpc).with_http(web, policy))
    }

    /// The core the server answers from.
    pub fn core(&self) -> &Shared {
        &self.core
    }

    /// The gRPC listener's address.
    pub fn grpc_addr(&self) -> std::io::Result<SocketAddr> {
        self.grpc.local_addr()
    }

    /// The HTTP listener's address, if it serves one.
    pub fn http_addr(&self) -> Option<std::io::Result<SocketAddr>> {
        self.http.as_ref().map(|(l, _)| l.local_addr())
    }

    /// True when the listeners speak TLS.
    pub fn is_tls(&self) -> bool {
        self.grpc.is_tls()
    }

    /// Serves until `stop` resolves, then cancels every call in progress and returns once they
    /// ended, or after the grace period (with a warning) when some ignore their cancellation.
    pub async fn serve(
        self,
        stop: impl Future<Output = ()> + Send + 'static,
    ) -> Result<(), ServeError> {
        let (signal, stopped) = tokio::sync::watch::channel(false);
        let on_stop = self.core.clone();
        tokio::spawn(async move {
            stop.await;
            on_stop.shut_down();
            let _ = signal.send(true);
        });
        let until_stopped = move || {
            let mut stopped = stopped.clone();
            async move {
                let _ = stopped.wait_for(|s| *s).await;
            }
        };
        let grace = self.grace;
        let after_grace = {
            let stopped = until_stopped();
            async move {
                stopped.await;
                tokio::time::sleep(grace).await;
            }
        };
        let grpc = service::serve(self.core.clone(), self.grpc, until_stopped());
        let core = self.core.clone();
        let web = async move {
            match self.http {
                Some((listener, policy)) => {
                    http::serve(core, listener, policy, until_stopped()).await
                }
                None => Ok(()),
            }
        };
        let servers = async {
            tokio::try_join!(async { grpc.await.map_err(ServeError::Grpc) }, async {
                web.await.map_err(ServeError::Http)
            })
        };
        tokio::select! {
            done = servers => { done?; }
            () = after_grace => tracing::warn!(
                "calls still running {} s after the signal: stopping anyway",
                grace.as_secs()
            ),
        }
        Ok(())
    }
}
