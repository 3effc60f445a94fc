//! The server in-process: a [`Server`] on loopback port 0 over a world loaded from the
//! repository's bundled scene, driven by the generated gRPC clients and a raw HTTP/1.1 request,
//! and stopped by its signal.

mod support;
use kbreg_core::World;
use kbreg_server::pb;
use kbreg_server::service::{Config, Core};
use kbreg_server::{Server, server::ServeError};
use std::net::SocketAddr;
use std::time::Duration;
use support::pens_and_cups;
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::sync::oneshot;
use tokio::task::JoinHandle;
use tonic::Code;

/// A running server: its addresses, the sender that stops it, the task that serves.
struct Running {
    grpc: SocketAddr,
    http: SocketAddr,
    stop: oneshot::Sender<()>,
    task: JoinHandle<Result<(), ServeError>>,
}

async fn start(world: World) -> Running {
    let server = Server::local(Core::new(world, Config::default()))
        .await
        .expect("binds loopback port 0");
    let grpc = server.grpc_addr().unwrap();
    let http = server.http_addr().expect("an HTTP listener").unwrap();
    assert!(!server.is_tls());
    let (stop, stopped) = oneshot::channel::<()>();
    let task = tokio::spawn(server.serve(async {
        let _ = stopped.await;
    }));
    Running {
        grpc,
        http,
        stop,
        task,
    }
}

async fn channel(addr: SocketAddr) -> tonic::transport::Channel {
    tonic::transport::Endpoint::from_shared(format!("http://{addr}"))
        .unwrap()
        .connect()
        .await
        .expect("connects to the in-process server")
}

/// One HTTP/1.1 GET on a fresh connection: the whole response, headers and body.
async fn http_get(addr: SocketAddr, target: &str, accept: &str) -> String {
    let mut stream = tokio::net::TcpStream::connect(addr).await.unwrap();
    let request = format!(
        "GET {target} HTTP/1.1\r\nHost: 127.0.0.1\r\nAccept: {accept}\r\nConnection: close\r\n\r\n"
    );
    stream.write_all(request.as_bytes()).await.unwrap();
    let mut response = String::new();
    stream.read_to_string(&mut response).await.unwrap();
    response
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn grpc_and_http_answer_from_one_core_until_stopped() {
    let running = start(pens_and_cups()).await;
    let ch = channel(running.grpc).await;

    let mut agents = pb::agents_client::AgentsClient::new(ch.clone());
    let list = agents
        .list_agents(pb::ListAgentsRequest::default())
        .await
        .unwrap()
        .into_inner();
    let names: Vec<&str> = list.agents.iter().map(|a| a.name.as_str()).collect();
    assert_eq!(names, ["robot"]);

    // the thesis' example: pen_a is "the pen in the blue cup"
    let mut reg = pb::reg_client::RegClient::new(ch.clone());
    let answer = reg
        .refer(pb::ReferRequest {
            agent: "robot".into(),
            target: "pen_a".into(),
            ..Default::default()
        })
        .await
        .unwrap()
        .into_inner()
        .answer
        .expect("an answer");
    assert!(answer.success, "{answer:?}");
    assert!(answer.text.contains("blue cup"), "{}", answer.text);

    // a bad request names what is wrong and the server stays up
    let missing = reg
        .refer(pb::ReferRequest {
            agent: "nobody".into(),
            target: "pen_a".into(),
            ..Default::default()
        })
        .await
        .unwrap_err();
    assert_eq!(missing.code(), Code::NotFound, "{missing:?}");
    assert!(
        missing.message().contains("nobody"),
        "{}",
        missing.message()
    );

    // the same agent through the SPARQL 1.1 Protocol on the HTTP listener
    let query =
        "SELECT%20%3Fp%20WHERE%20%7B%20%3Fp%20a%20%3Chttp%3A%2F%2Fkbreg.org%2Fonto%23Pen%3E%20%7D";
    let response = http_get(
        running.http,
        &format!("/agents/robot/sparql?query={query}"),
        "text/csv",
    )
    .await;
    assert!(response.starts_with("HTTP/1.1 200"), "{response}");
    for pen in ["pen_a", "pen_b", "pen_c"] {
        assert!(response.contains(pen), "{response}");
    }

    // the stop signal ends both servers
    running.stop.send(()).unwrap();
    let served = tokio::time::timeout(Duration::from_secs(15), running.task)
        .await
        .expect("stops within the grace period")
        .expect("the serving task did not panic");
    assert!(served.is_ok(), "{served:?}");
    assert!(
        tokio::net::TcpStream::connect(running.grpc).await.is_err(),
        "the gRPC listener is closed"
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_write_over_grpc_is_read_back_over_http() {
    let running = start(pens_and_cups()).await;
    let ch = channel(running.grpc).await;
    let mut sparql = pb::sparql_client::SparqlClient::new(ch);
    let update = "PREFIX : <http://kbreg.org/onto#> INSERT DATA { :pen_d a :Pen }";
    sparql
        .update(pb::SparqlUpdateRequest {
            agent: "robot".into(),
            update: update.into(),
        })
        .await
        .unwrap();
    let query = "ASK%20%7B%20%3Chttp%3A%2F%2Fkbreg.org%2Fonto%23pen_d%3E%20a%20%3Chttp%3A%2F%2Fkbreg.org%2Fonto%23Pen%3E%20%7D";
    let response = http_get(
        running.http,
        &format!("/agents/robot/sparql?query={query}"),
        "application/sparql-results+json",
    )
    .await;
    assert!(response.starts_with("HTTP/1.1 200"), "{response}");
    assert!(response.contains("\"boolean\":true"), "{response}");
    running.stop.send(()).unwrap();
    running.task.await.unwrap().unwrap();
}
