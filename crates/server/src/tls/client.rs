//! Connecting to a kbreg server: plain, or TLS trusting the certificates of a CA file (a
//! self-signed server certificate is its own CA), with a bearer token on every call. Used by
//! the console's `--connect` mode and the tests.

use rustls::pki_types::pem::PemObject;
use rustls::pki_types::{CertificateDer, ServerName};
use std::path::Path;
use std::sync::Arc;
use tonic::metadata::AsciiMetadataValue;
use tonic::service::interceptor::InterceptedService;
use tonic::transport::{Channel, Endpoint};

/// A client configuration trusting the certificates in `ca` (PEM), speaking `alpn` (`h2` for
/// gRPC, `http/1.1` for the SPARQL endpoint).
pub fn config(ca: &Path, alpn: &[u8]) -> Result<Arc<rustls::ClientConfig>, String> {
    let mut roots = rustls::RootCertStore::empty();
    let certs = CertificateDer::pem_file_iter(ca)
        .and_then(|c| c.collect::<Result<Vec<_>, _>>())
        .map_err(|e| format!("{}: {e}", ca.display()))?;
    let (added, _) = roots.add_parsable_certificates(certs);
    if added == 0 {
        return Err(format!("{}: no usable certificate in it", ca.display()));
    }
    let mut config = rustls::ClientConfig::builder_with_provider(super::provider()?)
        .with_safe_default_protocol_versions()
        .map_err(|e| format!("TLS: {e}"))?
        .with_root_certificates(roots)
        .with_no_client_auth();
    config.alpn_protocols = vec![alpn.to_vec()];
    Ok(Arc::new(config))
}

/// Adds `authorization: Bearer TOKEN` to every call (when there is a token).
#[derive(Clone)]
pub struct Bearer(Option<AsciiMetadataValue>);

impl std::fmt::Debug for Bearer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(if self.0.is_some() {
            "Bearer(…)"
        } else {
            "Bearer(none)"
        })
    }
}

impl Bearer {
    /// The token (none: calls carry no authorization).
    pub fn new(token: Option<&str>) -> Result<Bearer, String> {
        token
            .map(|t| {
                format!("Bearer {t}")
                    .parse::<AsciiMetadataValue>()
                    .map_err(|_| "the token must be printable ASCII".to_string())
            })
            .transpose()
            .map(Bearer)
    }
}

impl tonic::service::Interceptor for Bearer {
    fn call(
        &mut self,
        mut request: tonic::Request<()>,
    ) -> Result<tonic::Request<()>, tonic::Status> {
        if let Some(value) = &self.0 {
            request
                .metadata_mut()
                .insert("authorization", value.clone());
        }
        Ok(request)
    }
}

/// A channel that carries a token.
pub type Connection = InterceptedService<Channel, Bearer>;

/// Connects to `endpoint` (its URI's authority is the server's name and port): with TLS
/// when `tls` is given.
pub async fn connect(
    endpoint: Endpoint,
    tls: Option<Arc<rustls::ClientConfig>>,
    token: Bearer,
) -> Result<Connection, tonic::transport::Error> {
    let channel = match tls {
        None => endpoint.connect().await?,
        Some(config) => {
            let connector = tokio_rustls::TlsConnector::from(config);
            let tls = tower::service_fn(move |uri: tonic::codegen::http::Uri| {
                let connector = connector.clone();
                async move {
                    let bad = |m: &str| std::io::Error::new(std::io::ErrorKind::InvalidInput, m);
                    let host = uri.host().ok_or_else(|| bad("the address has no host"))?;
                    let port = uri.port_u16().unwrap_or(443);
                    let bare = host
                        .trim_start_matches('[')
                        .trim_end_matches(']')
                        .to_string();
                    let tcp = tokio::net::TcpStream::connect((bare.as_str(), port)).await?;
                    tcp.set_nodelay(true)?;
                    let name = ServerName::try_from(bare)
                        .map_err(|_| bad("the host is not a valid server name"))?;
                    let tls = connector.connect(name, tcp).await?;
                    Ok::<_, std::io::Error>(hyper_util::rt::TokioIo::new(tls))
                }
            });
            endpoint.connect_with_connector(tls).await?
        }
    };
    Ok(InterceptedService::new(channel, token))
}
