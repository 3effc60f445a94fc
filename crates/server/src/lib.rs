//! kbreg's network adapters over [`kbreg_core`]: the gRPC service of `proto/kbreg/v1` (in this package)
//! ([`service`]) and the SPARQL 1.1 Protocol endpoint ([`http`]). Both are thin: they decode a
//! request, run the core's synchronous work on tokio's blocking pool under the call's deadline,
//! and encode the answer. They share one [`service::Core`], hence one world of agents; a
//! [`Server`] starts and stops them together.

pub mod auth;
pub mod http;
pub mod net;
pub mod server;
pub mod service;
pub mod tls;

pub use server::Server;
pub use service::pb;
