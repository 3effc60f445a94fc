//! `POST /api/space`: the geometry an agent holds, as kbreg itself reads it (the space
//! module: poses resolved to the world through the frames they were written in, shapes, colours
//! and the viewpoint the spatial facts are derived in), for the workbench's view from above.
//!
//! The body names the agent and, optionally, a hypothetical change in the JSON API's form
//! (`{"agent": "robot", "overlay": {"changes": [{"place": …}]}}`); the answer is the state's
//! version, its viewpoint and its placements (the time it took in `Server-Timing`):
//!
//! ```json
//! {"agent": "robot", "version": 3, "hypothetical": false,
//!  "viewpoint": {"text": "robot's pose", "origin": [0, -1, 1.2], "forward": [0, 1], "left": [-1, 0]},
//!  "placements": [{"entity": "cup_1", "position": [0.2, 0.5, 0.8], "yaw": 0.0, "frame": "table_1",
//!                  "shape": {"box": {"depth": 0.1, "width": 0.1, "height": 0.12}},
//!                  "bounds": {"min": […], "max": […]}, "rgba": [1, 0, 0, 1]}]}
//! ```

use super::api::{failure, failure_as, is_json};
use crate::auth::Grant;
use crate::service::{Shared, pb, run, view};
use axum::body::Bytes;
use axum::extract::{Extension, State};
use axum::http::{HeaderMap, StatusCode, header};
use axum::response::{IntoResponse, Response};
use kbreg_core::Snapshot;
use kbreg_core::space::{Placement, Shape, Vec3, Viewpoint};
use serde_json::{Value, json};
use std::sync::Arc;
use tonic::{Code, Status};

/// The request: an agent, and a hypothetical change to apply first.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct SpaceRequest {
    agent: String,
    #[serde(default)]
    overlay: Option<pb::Overlay>,
}

fn triple(v: Vec3) -> Value {
    json!([v.x, v.y, v.z])
}

fn shape(s: Shape) -> Value {
    match s {
        Shape::Box {
            depth,
            width,
            height,
        } => json!({ "box": { "depth": depth, "width": width, "height": height } }),
        Shape::Cylinder { radius, length } => {
            json!({ "cylinder": { "radius": radius, "length": length } })
        }
        Shape::Sphere { radius } => json!({ "sphere": { "radius": radius } }),
    }
}

/// The heading about z of a rotation (radians, counter-clockwise from +x).
fn yaw(p: &Placement) -> f64 {
    let q = p.pose.rotation;
    (2.0 * (q.w * q.z + q.x * q.y)).atan2(1.0 - 2.0 * (q.y * q.y + q.z * q.z))
}

fn placement(kb: &Snapshot, p: &Placement) -> Value {
    json!({
        "entity": &*kb.name(p.entity),
        "position": triple(p.pose.position),
        "yaw": yaw(p),
        "frame": p.frame.map(|f| kb.name(f).to_string()),
        "shape": p.shape.map(shape),
        "bounds": { "min": triple(p.bounds.min), "max": triple(p.bounds.max) },
        "rgba": p.rgba,
    })
}

fn viewpoint(kb: &Snapshot, v: &Viewpoint) -> Value {
    json!({
        "text": v.describe(kb),
        "origin": v.origin.map(triple),
        "forward": [v.frame.forward.x, v.frame.forward.y],
        "left": [v.frame.left.x, v.frame.left.y],
    })
}

/// The answer for one state of an agent.
fn answer(name: &str, kb: &Snapshot, hypothetical: bool) -> Value {
    let space = kb.space();
    let placements: Vec<Value> = space.placements().map(|p| placement(kb, &p)).collect();
    json!({
        "agent": name,
        "version": kb.version(),
        "hypothetical": hypothetical,
        "viewpoint": space.viewpoint().map(|v| viewpoint(kb, v)),
        "report": space.report(kb).map(|r| r.to_string()),
        "placements": placements,
    })
}

/// `POST /api/space`.
pub(super) async fn space(
    State(core): State<Shared>,
    grant: Option<Extension<Arc<Grant>>>,
    headers: HeaderMap,
    body: Bytes,
) -> Response {
    if !is_json(&headers) {
        return failure_as(
            StatusCode::UNSUPPORTED_MEDIA_TYPE,
            Code::InvalidArgument,
            "the body must be JSON: send `Content-Type: application/json`",
        );
    }
    let request: SpaceRequest = match serde_json::from_slice(&body) {
        Ok(r) => r,
        Err(e) => {
            return failure(
                Code::InvalidArgument,
                &format!(
                    "the body is not a space request ({{\"agent\": NAME, \"overlay\": …}}): {e}"
                ),
            );
        }
    };
    let agent = request.agent.trim().to_string();
    if agent.is_empty() {
        return failure(Code::InvalidArgument, "agent: is empty");
    }
    if let Some(Extension(g)) = &grant
        && let Some(why) = g.agent_refusal([agent.as_str()])
    {
        return failure(Code::PermissionDenied, &why);
    }
    let shared = Arc::clone(&core);
    let work = move |_: &crate::service::Call| {
        let kb = view(&shared, &agent, request.overlay.as_ref(), None, "overlay")?;
        let hypothetical = request.overlay.is_some_and(|o| !o.changes.is_empty());
        Ok::<_, Status>(answer(&agent, &kb, hypothetical))
    };
    let started = std::time::Instant::now();
    match run(&core, core.call(None), work).await {
        Ok(body) => {
            let took = format!("call;dur={:.3}", started.elapsed().as_secs_f64() * 1e3);
            (
                [
                    (header::CONTENT_TYPE, "application/json".to_string()),
                    (header::HeaderName::from_static("server-timing"), took),
                ],
                body.to_string(),
            )
                .into_response()
        }
        Err(status) => failure(status.code(), status.message()),
    }
}
