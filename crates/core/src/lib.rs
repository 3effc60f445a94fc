//! kbreg: a knowledge service for robots that work with people.
//!
//! The library is the core: per-agent knowledge bases with materialised reasoning
//! ([`kb`], [`reason`]), file loading ([`load`]), SPARQL 1.1 over any snapshot or overlay
//! ([`sparql`]) and referring-expression generation ([`reg`]); [`corpus`] converts and
//! measures the benchmark corpora. It knows nothing of transports; the service, the HTTP
//! endpoint and the CLI are adapters over it.

pub mod corpus;
pub mod kb;
pub mod load;
mod num;
pub mod reason;
pub mod reg;
pub mod sparql;
pub mod vocab;

pub use kb::change::{Change, Triple, Value};
pub use kb::snapshot::Snapshot;
pub use kb::{Agent, KbError, World};
pub use vocab::TermId;
