//! Helpers every test of the service shares, in-process (`crates/server/tests`) or against a
//! `kbreg serve` process (the root package's tests, which include this file).

use kbreg_server::pb;
use tonic::transport::Channel;

/// A gRPC channel to a server listening at `grpc`.
pub(crate) async fn connect(grpc: &str) -> Channel {
    Channel::from_shared(format!("http://{grpc}"))
        .unwrap()
        .connect()
        .await
        .expect("connects")
}

/// A fresh directory under the system's temporary one, removed on drop.
pub(crate) struct TempDir(pub std::path::PathBuf);

impl TempDir {
    /// A new, not yet created, directory named after `what`.
    pub(crate) fn new(what: &str) -> TempDir {
        static N: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
        let n = N.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let p = std::env::temp_dir().join(format!("kbreg-{what}-{}-{n}", std::process::id()));
        let _ = std::fs::remove_dir_all(&p);
        TempDir(p)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// An entity as a gRPC value.
pub(crate) fn ent(name: &str) -> Option<pb::Value> {
    Some(pb::Value {
        kind: Some(pb::value::Kind::Entity(name.into())),
    })
}

/// A gRPC triple between two entities.
pub(crate) fn triple(s: &str, p: &str, o: &str) -> pb::Triple {
    pb::Triple {
        subject: s.into(),
        predicate: p.into(),
        object: ent(o),
    }
}

/// Asserts a call failed with `code` and a message containing every one of `words`.
pub(crate) fn assert_status<T: std::fmt::Debug>(
    r: Result<T, tonic::Status>,
    code: tonic::Code,
    words: &[&str],
) {
    let s = r.expect_err("the call must fail");
    assert_eq!(s.code(), code, "{}", s.message());
    for w in words {
        assert!(
            s.message().contains(w),
            "`{}` does not mention `{w}`",
            s.message()
        );
    }
}

/// A scene whose REG search for `X0` is very long: 40 cubes on 40 properties with two values,
/// each cube but `X0` differing from it on one property only (as Turtle).
pub(crate) fn hard_scene() -> String {
    let mut s = String::from(
        "@prefix : <http://kbreg.org/onto#> .\n@prefix owl: <http://www.w3.org/2002/07/owl#> .\n\
         @prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .\n",
    );
    for p in 0..40 {
        s.push_str(&format!(":p{p} a owl:ObjectProperty .\n"));
    }
    for v in 0..2 {
        s.push_str(&format!(":v{v} a :Color ; rdfs:label \"v{v}\"@en .\n"));
    }
    for i in 0..40 {
        let attrs: Vec<String> = (0..40)
            .map(|p| format!(":p{p} :v{}", u8::from(i > 0 && p == i)))
            .collect();
        s.push_str(&format!(":X{i} a :Cube ; {} .\n", attrs.join(" ; ")));
    }
    s
}
