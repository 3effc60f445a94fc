//! `kbreg serve`'s access control and TLS flags: who may call (`--tokens`), how
//! the listeners are encrypted (`--tls-cert`, `--tls-key`), and the rule that a server
//! without tokens listens on loopback only unless told `--insecure-public`.

use anyhow::Context;
use kbreg_server::auth::{Access, Tokens};
use kbreg_server::tls::{self, Identity};
use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::Arc;

/// The flags.
#[derive(clap::Args, Debug)]
pub(super) struct Security {
    /// Bearer tokens, one a line: `NAME ROLE AGENTS TOKEN` (role read, write or admin; agents
    /// `*` or a comma-separated list). Every call then needs `authorization: Bearer TOKEN`
    /// (gRPC metadata or HTTP header), except health checks and reflection.
    #[arg(long, value_name = "FILE")]
    tokens: Option<PathBuf>,
    /// The server's certificate chain (PEM), for TLS on both listeners.
    #[arg(long, value_name = "FILE", requires = "tls_key")]
    tls_cert: Option<PathBuf>,
    /// The certificate's private key (PEM: PKCS#8 or SEC1; ECDSA, Ed25519 or RSA).
    #[arg(long, value_name = "FILE", requires = "tls_cert")]
    tls_key: Option<PathBuf>,
    /// Listen beyond loopback without tokens: anyone who reaches the address may read and
    /// rewrite every agent. (`--http-public` is the old name.)
    #[arg(long, alias = "http-public")]
    insecure_public: bool,
}

/// What the flags set up: who may call, and the TLS identity of both listeners.
pub(super) struct Secured {
    /// Who may call.
    pub access: Access,
    /// The certificate and key, when TLS is on.
    pub tls: Option<Identity>,
}

impl Security {
    /// Reads the token file and the certificate, and checks the addresses against the
    /// public-bind rule.
    pub(super) fn load(
        &self,
        grpc: SocketAddr,
        http: Option<SocketAddr>,
    ) -> anyhow::Result<Secured> {
        let access = match &self.tokens {
            Some(path) => {
                warn_if_readable_by_others(path);
                let tokens = Tokens::load(path).map_err(anyhow::Error::msg)?;
                tracing::info!(
                    tokens = tokens.len(),
                    "bearer tokens required on every call"
                );
                Access::Tokens(tokens)
            }
            None => Access::Open,
        };
        let tls = match (&self.tls_cert, &self.tls_key) {
            (Some(cert), Some(key)) => {
                let identity = Identity::load(cert, key).map_err(anyhow::Error::msg)?;
                // fail now, not at the first connection
                identity
                    .server_config(b"h2")
                    .map_err(anyhow::Error::msg)
                    .context("TLS")?;
                match identity.refusal_at(std::time::SystemTime::now()) {
                    Some(why) => tracing::error!(cert = %cert.display(), "{why}"),
                    None if identity.validity().is_none() => tracing::warn!(
                        cert = %cert.display(),
                        "cannot read the TLS certificate's validity dates"
                    ),
                    None => {}
                }
                Some(identity)
            }
            _ => None,
        };
        let public: Vec<String> = std::iter::once((grpc, "gRPC"))
            .chain(http.map(|a| (a, "--http")))
            .filter(|(a, _)| !a.ip().is_loopback())
            .map(|(a, what)| format!("{a} ({what})"))
            .collect();
        if !public.is_empty() {
            let listening = public.join(" and ");
            match (&access, self.insecure_public) {
                (Access::Open, false) => anyhow::bail!(
                    "refusing to listen on {listening} beyond loopback without --tokens: anyone \
                     who can reach it could read and rewrite every agent. Give --tokens FILE \
                     (and --tls-cert/--tls-key), or --insecure-public to serve it anyway"
                ),
                (Access::Open, true) => tracing::warn!(
                    "--insecure-public: {listening} is served without authentication: anyone \
                     who can reach it may read and rewrite every agent"
                ),
                (Access::Tokens(_), _) if tls.is_none() => tracing::warn!(
                    "{listening} is served without TLS: tokens and beliefs cross the network \
                     in clear text (give --tls-cert and --tls-key)"
                ),
                _ => {}
            }
        }
        Ok(Secured { access, tls })
    }
}

impl Secured {
    /// The TLS configuration of a listener speaking `alpn`, when TLS is on.
    pub(super) fn server_config(
        &self,
        alpn: &[u8],
    ) -> anyhow::Result<Option<Arc<tls::ServerConfig>>> {
        self.tls
            .as_ref()
            .map(|t| t.server_config(alpn).map_err(anyhow::Error::msg))
            .transpose()
    }
}

/// Tokens are secrets: say so when others may read the file.
fn warn_if_readable_by_others(path: &std::path::Path) {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        if let Ok(meta) = std::fs::metadata(path)
            && meta.permissions().mode() & 0o044 != 0
        {
            tracing::warn!(
                file = %path.display(),
                "the token file is readable by other users (chmod 600 it)"
            );
        }
    }
    #[cfg(not(unix))]
    let _ = path;
}
