//! The gRPC API's unary calls in JSON, for the HTTP listener (`POST /api/kbreg.v1.Reg/Refer`):
//! the request is the message in the proto3 JSON mapping, handed to the very method a gRPC
//! call reaches (same deadline, node budget, agent checks and errors), and the answer is the
//! response message in the same mapping. Only the transport differs.

use super::pb;
use super::{Shared, agents, diff, facts, interpret, reg, sparql};
use crate::auth::Grant;
use std::sync::Arc;
use tonic::Status;

/// Why a JSON call did not produce an answer.
#[derive(Debug)]
pub enum JsonError {
    /// No unary method of `kbreg.v1` has this name.
    UnknownMethod(String),
    /// The body is not the method's request message in JSON (serde's message, with its line
    /// and column).
    Body(String),
    /// The method's own error.
    Status(Status),
}

impl From<Status> for JsonError {
    fn from(s: Status) -> JsonError {
        JsonError::Status(s)
    }
}

fn decode<Q: serde::de::DeserializeOwned + Default>(body: &[u8]) -> Result<Q, JsonError> {
    if body.iter().all(u8::is_ascii_whitespace) {
        return Ok(Q::default());
    }
    serde_json::from_slice(body).map_err(|e| JsonError::Body(e.to_string()))
}

fn encode<A: serde::Serialize>(answer: &A) -> Result<Vec<u8>, JsonError> {
    serde_json::to_vec(answer)
        .map_err(|e| JsonError::Status(Status::internal(format!("cannot write JSON: {e}"))))
}

/// A decoded request as the gRPC handlers receive it: the caller's grant in its extensions.
fn request<Q>(message: Q, grant: Option<Arc<Grant>>) -> tonic::Request<Q> {
    let mut request = tonic::Request::new(message);
    if let Some(grant) = grant {
        request.extensions_mut().insert(grant);
    }
    request
}

macro_rules! methods {
    ($($name:literal => $module:ident :: $trait:ident :: $method:ident on $service:path;)*) => {
        /// The methods served in JSON (`Service/Method`, under `kbreg.v1.`): every unary one (the
        /// streaming `Reg/ReferStream` has a route of its own, in newline-delimited JSON).
        pub const METHODS: &[&str] = &[$($name),*];

        /// Calls `method` (`Reg/Refer`) with the JSON `body` on behalf of `grant`, whose role
        /// the caller has checked for this method; the answer in JSON.
        pub async fn call(
            core: &Shared,
            method: &str,
            body: &[u8],
            grant: Option<Arc<Grant>>,
        ) -> Result<Vec<u8>, JsonError> {
            match method {
                $($name => {
                    use pb::$module::$trait as _;
                    let message = decode(body)?;
                    let service = $service(Arc::clone(core));
                    let answer = service.$method(request(message, grant)).await?;
                    encode(answer.get_ref())
                })*
                other => Err(JsonError::UnknownMethod(other.to_string())),
            }
        }
    };
}

methods! {
    "Agents/CreateAgent" => agents_server::Agents::create_agent on agents::Service;
    "Agents/DeleteAgent" => agents_server::Agents::delete_agent on agents::Service;
    "Agents/ListAgents" => agents_server::Agents::list_agents on agents::Service;
    "Agents/GetAgent" => agents_server::Agents::get_agent on agents::Service;
    "Agents/Load" => agents_server::Agents::load on agents::Service;
    "Agents/SetProfile" => agents_server::Agents::set_profile on agents::Service;
    "Facts/Update" => facts_server::Facts::update on facts::Service;
    "Facts/Describe" => facts_server::Facts::describe on facts::Service;
    "Sparql/Query" => sparql_server::Sparql::query on sparql::Service;
    "Sparql/Update" => sparql_server::Sparql::update on sparql::Service;
    "BeliefDiff/Diff" => belief_diff_server::BeliefDiff::diff on diff::Service;
    "Reg/Refer" => reg_server::Reg::refer on reg::Service;
    "Reg/ReferBatch" => reg_server::Reg::refer_batch on reg::Service;
    "Reg/ReferPlan" => reg_server::Reg::refer_plan on reg::Service;
    "Reg/Rank" => reg_server::Reg::rank on reg::Service;
    "Reg/Next" => reg_server::Reg::next on reg::Service;
    "Interpret/Interpret" => interpret_server::Interpret::interpret on interpret::Service;
    "Interpret/Reply" => interpret_server::Interpret::reply on interpret::Service;
    "Interpret/Learn" => interpret_server::Interpret::learn on interpret::Service;
}
