//! The workbench: a page for people, served by the HTTP listener from assets built from
//! `crates/server/workbench/` (`npm run build`) and embedded in the binary, so that a plain
//! `kbreg serve --http ADDR` serves it with nothing installed.
//!
//! A browser asking for `/` (an `Accept` with `text/html`) gets the page; `/workbench/…` are
//! its script and style. The assets hold no data, so they are served before authentication
//! (the page asks for a token when the JSON API answers 401); the listener's guard (`Host`,
//! `Origin`) still comes first. Each answer carries a content security policy that allows
//! only the listener's own scripts and connections, and an `ETag` (the asset's digest from
//! the build's manifest).

use axum::extract::Request;
use axum::http::{HeaderMap, HeaderValue, Method, StatusCode, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};

/// One built asset.
struct Asset {
    /// The file in `workbench/dist/`.
    file: &'static str,
    content_type: &'static str,
    bytes: &'static [u8],
}

macro_rules! asset {
    ($file:literal, $type:literal) => {
        Asset {
            file: $file,
            content_type: $type,
            bytes: include_bytes!(concat!("../../workbench/dist/", $file)),
        }
    };
}

const PAGE: Asset = asset!("index.html", "text/html; charset=utf-8");
const SCRIPT: Asset = asset!("app.js", "text/javascript; charset=utf-8");
const STYLE: Asset = asset!("app.css", "text/css; charset=utf-8");

/// The build's manifest: the digest of the sources it was built from and of each file.
pub(crate) const MANIFEST: &str = include_str!("../../workbench/dist/manifest.json");

/// Only the listener's own scripts, styles and connections; no framing, no forms elsewhere.
/// Inline styles are allowed: the editor and the graph set element styles.
const POLICY: &str = "default-src 'none'; script-src 'self'; style-src 'self' 'unsafe-inline'; \
                      img-src 'self' data: blob:; connect-src 'self'; base-uri 'none'; \
                      form-action 'none'; frame-ancestors 'none'";

/// The asset a request asks for, if it asks for one.
fn requested(method: &Method, path: &str, headers: &HeaderMap) -> Option<&'static Asset> {
    if method != Method::GET && method != Method::HEAD {
        return None;
    }
    match path {
        "/" if wants_html(headers) => Some(&PAGE),
        "/workbench" | "/workbench/" | "/workbench/index.html" => Some(&PAGE),
        "/workbench/app.js" => Some(&SCRIPT),
        "/workbench/app.css" => Some(&STYLE),
        _ => None,
    }
}

/// True when `Accept` names HTML (a browser navigating), not when it takes anything (`*/*`:
/// curl and scripts keep the plain-text index).
fn wants_html(headers: &HeaderMap) -> bool {
    headers
        .get_all(header::ACCEPT)
        .iter()
        .filter_map(|v| v.to_str().ok())
        .flat_map(|v| v.split(','))
        .any(|m| {
            let mut parts = m.split(';').map(str::trim);
            let media = parts.next().unwrap_or("");
            let refused = parts.any(|p| p.replace(' ', "") == "q=0");
            media.eq_ignore_ascii_case("text/html") && !refused
        })
}

/// What `workbench/build.mjs` writes beside the assets.
#[derive(serde::Deserialize)]
pub(crate) struct Manifest {
    /// The SHA-256 of the sources the assets were built from (checked by the tests).
    #[cfg(test)]
    pub sources: String,
    /// Each asset's SHA-256, by file name.
    pub files: std::collections::BTreeMap<String, String>,
}

/// The embedded manifest, read once.
pub(crate) fn manifest() -> &'static Manifest {
    static READ: std::sync::LazyLock<Manifest> = std::sync::LazyLock::new(|| {
        serde_json::from_str(MANIFEST).expect("the embedded workbench manifest is JSON")
    });
    &READ
}

/// The digest the manifest records for `file`, as an `ETag`.
fn etag(file: &str) -> Option<String> {
    manifest().files.get(file).map(|d| format!("\"{d}\""))
}

fn respond(asset: &Asset, headers: &HeaderMap) -> Response {
    let tag = etag(asset.file);
    let fresh = tag.as_deref().is_some_and(|t| {
        headers
            .get(header::IF_NONE_MATCH)
            .and_then(|v| v.to_str().ok())
            .is_some_and(|v| v.split(',').any(|x| x.trim() == t))
    });
    let mut response = if fresh {
        StatusCode::NOT_MODIFIED.into_response()
    } else {
        ([(header::CONTENT_TYPE, asset.content_type)], asset.bytes).into_response()
    };
    let h = response.headers_mut();
    h.insert(header::CACHE_CONTROL, HeaderValue::from_static("no-cache"));
    h.insert(
        header::CONTENT_SECURITY_POLICY,
        HeaderValue::from_static(POLICY),
    );
    h.insert(
        header::X_CONTENT_TYPE_OPTIONS,
        HeaderValue::from_static("nosniff"),
    );
    h.insert(
        header::REFERRER_POLICY,
        HeaderValue::from_static("no-referrer"),
    );
    h.insert(header::VARY, HeaderValue::from_static("accept"));
    if let Some(tag) = tag.and_then(|t| HeaderValue::from_str(&t).ok()) {
        h.insert(header::ETAG, tag);
    }
    response
}

/// The middleware: answers the workbench's assets, passes every other request on.
pub(super) async fn assets(request: Request, next: Next) -> Response {
    match requested(request.method(), request.uri().path(), request.headers()) {
        Some(asset) => respond(asset, request.headers()),
        None => next.run(request).await,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn accept(value: &str) -> HeaderMap {
        let mut h = HeaderMap::new();
        h.insert(header::ACCEPT, HeaderValue::from_str(value).unwrap());
        h
    }

    #[test]
    fn browsers_get_the_page_and_scripts_the_index() {
        let browser = accept("text/html,application/xhtml+xml,*/*;q=0.8");
        assert!(requested(&Method::GET, "/", &browser).is_some());
        assert!(requested(&Method::GET, "/", &accept("*/*")).is_none());
        assert!(requested(&Method::GET, "/", &accept("text/html;q=0")).is_none());
        assert!(requested(&Method::POST, "/", &browser).is_none());
        assert!(requested(&Method::GET, "/workbench/app.js", &HeaderMap::new()).is_some());
        assert!(requested(&Method::GET, "/workbench/other.js", &HeaderMap::new()).is_none());
    }

    fn hex(digest: &[u8]) -> String {
        digest.iter().map(|b| format!("{b:02x}")).collect()
    }

    /// The digest `build.mjs` computes: SHA-256 over each source (`src/**`, the build script,
    /// the package files) as `path \n length \n bytes \n`, in path order.
    fn sources_digest(root: &std::path::Path) -> String {
        use sha2::{Digest, Sha256};
        fn walk(dir: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
            for entry in std::fs::read_dir(dir).expect("workbench/src") {
                let path = entry.unwrap().path();
                if path.is_dir() {
                    walk(&path, out);
                } else {
                    out.push(path);
                }
            }
        }
        let mut files = Vec::new();
        walk(&root.join("src"), &mut files);
        files.extend(["build.mjs", "package.json", "package-lock.json"].map(|f| root.join(f)));
        let mut names: Vec<(String, std::path::PathBuf)> = files
            .into_iter()
            .map(|f| {
                let rel = f
                    .strip_prefix(root)
                    .unwrap()
                    .to_string_lossy()
                    .replace('\\', "/");
                (rel, f)
            })
            .collect();
        names.sort();
        let mut hash = Sha256::new();
        for (rel, path) in names {
            let bytes = std::fs::read(&path).unwrap();
            hash.update(format!("{rel}\n{}\n", bytes.len()));
            hash.update(&bytes);
            hash.update(b"\n");
        }
        hex(&hash.finalize())
    }

    #[test]
    fn the_embedded_bundle_is_built_from_the_committed_sources() {
        use sha2::{Digest, Sha256};
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("workbench");
        assert_eq!(
            manifest().sources,
            sources_digest(&root),
            "workbench/dist is not built from workbench/src: run \
             `cd crates/server/workbench && npm ci && npm run build` and commit dist/"
        );
        for asset in [&PAGE, &SCRIPT, &STYLE] {
            assert_eq!(
                manifest().files.get(asset.file),
                Some(&hex(&Sha256::digest(asset.bytes))),
                "dist/{} is not the file the build wrote: rebuild it",
                asset.file
            );
            assert!(etag(asset.file).is_some());
        }
    }
}
