//! The HTTP routes the workbench needs beyond the unary JSON calls, on an in-process server:
//! the geometry an agent holds as kbreg reads it (`POST /api/space`), and `ReferStream` as
//! newline-delimited JSON (`POST /api/kbreg.v1.Reg/ReferStream`).

mod support;
use kbreg_core::World;
use kbreg_server::Server;
use kbreg_server::service::{Config, Core};
use serde_json::{Value, json};
use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream};
use support::pens_and_cups;
use tokio::sync::oneshot;

/// A server on loopback port 0 over `world`, on a runtime of its own; stopped when dropped.
struct Local {
    http: SocketAddr,
    stop: Option<oneshot::Sender<()>>,
    runtime: Option<tokio::runtime::Runtime>,
}

impl Local {
    fn start(world: World) -> Local {
        Local::start_with(world, Config::default())
    }

    fn start_with(world: World, config: Config) -> Local {
        let runtime = tokio::runtime::Builder::new_multi_thread()
            .worker_threads(2)
            .enable_all()
            .build()
            .unwrap();
        let server = runtime
            .block_on(Server::local(Core::new(world, config)))
            .expect("binds loopback port 0");
        let http = server.http_addr().expect("an HTTP listener").unwrap();
        let (stop, stopped) = oneshot::channel::<()>();
        runtime.spawn(server.serve(async {
            let _ = stopped.await;
        }));
        Local {
            http,
            stop: Some(stop),
            runtime: Some(runtime),
        }
    }

    /// A POST of `body` as `content_type`: the status and the body (chunks joined).
    fn post(&self, path: &str, content_type: &str, body: &str) -> (u16, String) {
        self.post_as(None, path, content_type, body)
    }

    /// A POST with a bearer token, when given.
    fn post_as(
        &self,
        token: Option<&str>,
        path: &str,
        content_type: &str,
        body: &str,
    ) -> (u16, String) {
        let (status, _, body) = self.exchange(token, path, content_type, body);
        (status, body)
    }

    /// A POST: the status, the head (lower-cased) and the body.
    fn exchange(
        &self,
        token: Option<&str>,
        path: &str,
        content_type: &str,
        body: &str,
    ) -> (u16, String, String) {
        let mut stream = TcpStream::connect(self.http).unwrap();
        let auth = token.map_or(String::new(), |t| format!("Authorization: Bearer {t}\r\n"));
        write!(
            stream,
            "POST {path} HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: {content_type}\r\n\
             {auth}Content-Length: {}\r\nConnection: close\r\n\r\n{body}",
            body.len()
        )
        .unwrap();
        let mut raw = Vec::new();
        stream.read_to_end(&mut raw).unwrap();
        let text = String::from_utf8(raw).unwrap();
        let (head, rest) = text.split_once("\r\n\r\n").unwrap();
        let status = head[9..12].parse().unwrap();
        let head = head.to_ascii_lowercase();
        let chunked = head.contains("transfer-encoding: chunked");
        let body = if chunked {
            unchunk(rest)
        } else {
            rest.to_string()
        };
        (status, head, body)
    }

    /// A JSON POST: the status and the body as JSON.
    fn json(&self, path: &str, body: &Value) -> (u16, Value) {
        let (status, text) = self.post(path, "application/json", &body.to_string());
        (status, serde_json::from_str(&text).unwrap_or(Value::Null))
    }
}

impl Drop for Local {
    fn drop(&mut self) {
        if let Some(stop) = self.stop.take() {
            let _ = stop.send(());
        }
        if let Some(runtime) = self.runtime.take() {
            runtime.shutdown_timeout(std::time::Duration::from_secs(5));
        }
    }
}

/// A chunked body's chunks, joined.
fn unchunk(mut rest: &str) -> String {
    let mut out = String::new();
    while let Some((size, after)) = rest.split_once("\r\n") {
        let n = usize::from_str_radix(size.trim(), 16).unwrap();
        if n == 0 {
            break;
        }
        out.push_str(&after[..n]);
        rest = &after[n + 2..];
    }
    out
}

const PREFIXES: &str = "@prefix soma: <http://www.ease-crc.org/ont/SOMA.owl#> .
@prefix dul: <http://www.ontologydesignpatterns.org/ont/dul/DUL.owl#> .
@prefix knowrob: <http://knowrob.org/kb/knowrob.owl#> .
@prefix : <http://kbreg.org/onto#> .
@prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .
";

/// A SOMA pose (in `frame`'s frame when given) and a box shape.
fn posed(
    name: &str,
    at: [f64; 3],
    quaternion: &str,
    frame: Option<&str>,
    size: [f64; 3],
) -> String {
    let relative = frame.map_or(String::new(), |f| format!("; knowrob:relativeTo :{f} "));
    format!(
        ":{name} soma:hasLocalization [ a soma:Localization ; soma:hasSpaceRegion [ a soma:6DPose ;
            knowrob:translation \"{} {} {}\" ; knowrob:quaternion \"{quaternion}\" {relative}] ] ;
          soma:hasShape [ a soma:Shape ; dul:hasRegion [ a soma:BoxShape ;
            soma:hasDepth {} ; soma:hasWidth {} ; soma:hasHeight {} ] ] .\n",
        at[0], at[1], at[2], size[0], size[1], size[2]
    )
}

/// A table turned a quarter turn at (2, 1), a cup posed in the table's frame, and a robot
/// facing them: kbreg resolves the cup's pose to the world.
fn table_scene() -> World {
    let quarter = "0 0 0.7071068 0.7071068";
    let doc = format!(
        "{PREFIXES}:Table rdfs:subClassOf dul:PhysicalObject . :Cup rdfs:subClassOf dul:PhysicalObject .
         :table_1 a :Table . :cup_1 a :Cup . :robot a dul:PhysicalObject .
         {}{}{}",
        posed("table_1", [2.0, 1.0, 0.0], quarter, None, [0.8, 1.2, 0.75]),
        posed("cup_1", [0.5, 0.0, 0.8], "0 0 0 1", Some("table_1"), [0.1, 0.1, 0.12]),
        posed("robot", [0.0, 1.0, 0.0], "0 0 0 1", None, [0.5, 0.5, 1.2]),
    );
    static MADE: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = MADE.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("kbreg-space-{}-{n}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("table.ttl");
    std::fs::write(&file, doc).unwrap();
    let world = World::new();
    world
        .create_agent_from("robot", &[file], &[])
        .expect("the scene loads");
    std::fs::remove_dir_all(&dir).unwrap();
    world
}

fn placement<'a>(answer: &'a Value, entity: &str) -> &'a Value {
    answer["placements"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["entity"] == entity)
        .unwrap_or_else(|| panic!("no placement of {entity} in {answer}"))
}

fn close(got: &Value, want: [f64; 3]) {
    let got: Vec<f64> = got
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    for (g, w) in got.iter().zip(want) {
        assert!((g - w).abs() < 1e-6, "{got:?} is not {want:?}");
    }
}

#[test]
fn space_gives_world_poses_shapes_and_the_viewpoint() {
    let s = Local::start(table_scene());
    let body = json!({ "agent": "robot" }).to_string();
    let (status, head, text) = s.exchange(None, "/api/space", "application/json", &body);
    assert_eq!(status, 200, "{text}");
    assert!(head.contains("server-timing: call;dur="), "{head}");
    let answer: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(answer["hypothetical"], false);
    // the cup, 0.5 along the table's x, which points along the world's y
    let cup = placement(&answer, "cup_1");
    close(&cup["position"], [2.0, 1.5, 0.8]);
    assert_eq!(cup["frame"], "table_1");
    let table = placement(&answer, "table_1");
    assert!((table["yaw"].as_f64().unwrap() - std::f64::consts::FRAC_PI_2).abs() < 1e-6);
    assert_eq!(table["shape"]["box"]["depth"], 0.8);
    // the table turned: its world box is 1.2 along x, 0.8 along y
    close(&table["bounds"]["min"], [1.4, 0.6, -0.375]);
    // the robot's own pose is the viewpoint
    let view = &answer["viewpoint"];
    assert_eq!(view["text"], "robot's pose", "{view}");
    close(&view["origin"], [0.0, 1.0, 0.0]);
}

#[test]
fn space_under_a_hypothetical_move() {
    let s = Local::start(table_scene());
    let moved = json!({ "agent": "robot", "overlay": { "changes": [
        { "place": { "subject": "table_1", "translation": [3.0, 1.0, 0.0] } }
    ] } });
    let (status, answer) = s.json("/api/space", &moved);
    assert_eq!(status, 200, "{answer}");
    assert_eq!(answer["hypothetical"], true);
    // the cup moves with the table it is posed on; the agent itself does not
    close(&placement(&answer, "cup_1")["position"], [3.0, 1.5, 0.8]);
    let (_, now) = s.json("/api/space", &json!({ "agent": "robot" }));
    close(&placement(&now, "cup_1")["position"], [2.0, 1.5, 0.8]);
}

#[test]
fn space_refuses_bad_requests_by_name() {
    let s = Local::start(table_scene());
    let (status, answer) = s.json("/api/space", &json!({ "agent": "nobody" }));
    assert_eq!((status, answer["code"].as_str()), (404, Some("NOT_FOUND")));
    assert!(
        answer["message"].as_str().unwrap().contains("nobody"),
        "{answer}"
    );
    let (status, answer) = s.json("/api/space", &json!({ "agent": "" }));
    assert_eq!(status, 400, "{answer}");
    assert_eq!(answer["message"], "agent: is empty");
    let (status, answer) = s.json("/api/space", &json!({ "agnt": "robot" }));
    assert_eq!(status, 400, "{answer}");
    assert!(
        answer["message"].as_str().unwrap().contains("agnt"),
        "{answer}"
    );
    let bad_place = json!({ "agent": "robot", "overlay": { "changes": [
        { "place": { "subject": "table_1", "translation": [3.0] } }
    ] } });
    let (status, answer) = s.json("/api/space", &bad_place);
    assert_eq!(status, 400, "{answer}");
    assert!(
        answer["message"]
            .as_str()
            .unwrap()
            .starts_with("overlay.changes[0]"),
        "{answer}"
    );
    let (status, _) = s.post("/api/space", "text/plain", "{\"agent\": \"robot\"}");
    assert_eq!(status, 415);
}

/// A plan request: `pen_a` in the agent as it is, then with cup_d repainted red.
fn plan_line(overlay_colour: Option<&str>) -> String {
    let overlay = overlay_colour.map(|c| {
        json!({ "changes": [{ "replace": {
            "subject": "cup_d", "predicate": "hasColor", "values": [{ "entity": c }] } }] })
    });
    let state = match overlay {
        Some(o) => json!({ "overlay": o, "targets": [{ "target": "pen_a" }] }),
        None => json!({ "targets": [{ "target": "pen_a" }] }),
    };
    json!({ "agent": "robot", "states": [state] }).to_string()
}

/// The lines of an NDJSON body, decoded.
fn ndjson(body: &str) -> Vec<Value> {
    body.lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect()
}

#[test]
fn refer_stream_answers_each_line_as_refer_plan_does() {
    let s = Local::start(pens_and_cups());
    let body = format!("{}\n\n{}\n", plan_line(None), plan_line(Some("red")));
    let (status, text) = s.post(
        "/api/kbreg.v1.Reg/ReferStream",
        "application/x-ndjson",
        &body,
    );
    assert_eq!(status, 200, "{text}");
    let answers = ndjson(&text);
    assert_eq!(answers.len(), 2, "{text}");
    for (answer, colour) in answers.iter().zip([None, Some("red")]) {
        let (status, unary) = s.json(
            "/api/kbreg.v1.Reg/ReferPlan",
            &serde_json::from_str(&plan_line(colour)).unwrap(),
        );
        assert_eq!(status, 200);
        let text = |a: &Value| a["states"][0]["answers"][0]["text"].clone();
        assert_eq!(text(answer), text(&unary), "{answer} vs {unary}");
        assert_eq!(answer["states"][0]["answers"][0]["success"], true);
    }
    let said: Vec<Value> = answers
        .iter()
        .map(|a| a["states"][0]["answers"][0]["text"].clone())
        .collect();
    assert_ne!(
        said[0], said[1],
        "the repainted cup changes the expression: {said:?}"
    );
}

#[test]
fn refer_stream_ends_at_the_first_bad_line_naming_it() {
    let s = Local::start(pens_and_cups());
    let unknown = json!({ "agent": "robot", "states": [{ "targets": [{ "target": "pen_z" }] }] });
    let body = format!(
        "{}\n{unknown}\nnot json\n{}\n",
        plan_line(None),
        plan_line(None)
    );
    let (status, text) = s.post(
        "/api/kbreg.v1.Reg/ReferStream",
        "application/x-ndjson",
        &body,
    );
    assert_eq!(status, 200, "{text}");
    let lines = ndjson(&text);
    assert_eq!(lines.len(), 2, "{text}");
    assert_eq!(lines[0]["states"][0]["answers"][0]["success"], true);
    assert_eq!(lines[1]["code"], "NOT_FOUND", "{text}");
    let message = lines[1]["message"].as_str().unwrap();
    assert!(
        message.starts_with("requests[1]: states[0].targets[0].target"),
        "{message}"
    );
    // a line that is not JSON is named too
    let body = format!("{}\nnot json\n", plan_line(None));
    let (_, text) = s.post(
        "/api/kbreg.v1.Reg/ReferStream",
        "application/x-ndjson",
        &body,
    );
    let lines = ndjson(&text);
    assert_eq!(lines[1]["code"], "INVALID_ARGUMENT", "{text}");
    assert!(
        lines[1]["message"]
            .as_str()
            .unwrap()
            .starts_with("requests[1]: not a kbreg.v1.ReferPlanRequest"),
        "{text}"
    );
    let (status, _) = s.post("/api/kbreg.v1.Reg/ReferStream", "text/plain", &body);
    assert_eq!(status, 415);
}

#[test]
fn refer_stream_answers_a_line_before_the_next_is_sent() {
    let s = Local::start(pens_and_cups());
    let mut stream = TcpStream::connect(s.http).unwrap();
    stream
        .set_read_timeout(Some(std::time::Duration::from_secs(20)))
        .unwrap();
    write!(
        stream,
        "POST /api/kbreg.v1.Reg/ReferStream HTTP/1.1\r\nHost: 127.0.0.1\r\n\
         Content-Type: application/x-ndjson\r\nTransfer-Encoding: chunked\r\nConnection: close\r\n\r\n"
    )
    .unwrap();
    let chunk = |stream: &mut TcpStream, text: &str| {
        write!(stream, "{:x}\r\n{text}\r\n", text.len()).unwrap();
        stream.flush().unwrap();
    };
    chunk(&mut stream, &format!("{}\n", plan_line(None)));
    // the first answer arrives while the request body is still open
    let mut seen = Vec::new();
    let mut buf = [0u8; 4096];
    while !String::from_utf8_lossy(&seen).contains("\"states\"") {
        let n = stream
            .read(&mut buf)
            .expect("the first answer comes before the body ends");
        assert!(
            n > 0,
            "the stream ended early: {}",
            String::from_utf8_lossy(&seen)
        );
        seen.extend_from_slice(&buf[..n]);
    }
    chunk(&mut stream, &format!("{}\n", plan_line(Some("red"))));
    write!(stream, "0\r\n\r\n").unwrap();
    stream.read_to_end(&mut seen).unwrap();
    let text = String::from_utf8(seen).unwrap();
    let (_, body) = text.split_once("\r\n\r\n").unwrap();
    assert_eq!(ndjson(&unchunk(body)).len(), 2, "{text}");
}

#[test]
fn set_profile_is_a_json_call_too() {
    let s = Local::start(pens_and_cups());
    let (status, answer) = s.json(
        "/api/kbreg.v1.Agents/SetProfile",
        &json!({ "agent": "robot", "profile": "owl-rl" }),
    );
    assert_eq!(status, 200, "{answer}");
    assert_eq!(answer["agent"]["profile"], "owl-rl");
    let (_, info) = s.json("/api/kbreg.v1.Agents/GetAgent", &json!({ "name": "robot" }));
    assert_eq!(info["profile"], "owl-rl", "{info}");
    let (status, answer) = s.json(
        "/api/kbreg.v1.Agents/SetProfile",
        &json!({ "agent": "robot", "profile": "magic" }),
    );
    assert_eq!(
        (status, answer["code"].as_str()),
        (400, Some("INVALID_ARGUMENT"))
    );
}

#[test]
fn tokens_guard_space_and_the_stream_by_agent() {
    let token = "workbench-limited-0123456789";
    let tokens =
        kbreg_server::auth::Tokens::parse(&format!("viewer read human_0 {token}\n"), "test")
            .unwrap();
    let config = Config {
        access: kbreg_server::auth::Access::Tokens(tokens),
        ..Config::default()
    };
    let s = Local::start_with(pens_and_cups(), config);
    let body = json!({ "agent": "robot" }).to_string();
    let (status, _) = s.post("/api/space", "application/json", &body);
    assert_eq!(status, 401);
    let (status, text) = s.post_as(Some(token), "/api/space", "application/json", &body);
    assert_eq!(status, 403, "{text}");
    assert!(text.contains("may not touch agent `robot`"), "{text}");
    let line = format!("{}\n", plan_line(None));
    let (status, _) = s.post(
        "/api/kbreg.v1.Reg/ReferStream",
        "application/x-ndjson",
        &line,
    );
    assert_eq!(status, 401);
    let (status, text) = s.post_as(
        Some(token),
        "/api/kbreg.v1.Reg/ReferStream",
        "application/x-ndjson",
        &line,
    );
    assert_eq!(status, 200, "{text}");
    let lines = ndjson(&text);
    assert_eq!(lines.len(), 1, "{text}");
    assert_eq!(lines[0]["code"], "PERMISSION_DENIED", "{text}");
}
