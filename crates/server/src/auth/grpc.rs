//! Access control on gRPC: a tower layer in front of every service authenticates the call
//! (`authorization: Bearer TOKEN` metadata, else `UNAUTHENTICATED`) and checks the role its
//! method needs (else `PERMISSION_DENIED`) before the request is decoded; the grant rides in
//! the request's extensions to [`authorize`], which every handler runs on the decoded
//! message to check the agents it names. Health and reflection stay open.

use super::{Access, Denied, Grant, Role};
use crate::service::pb;
use futures_util::future::{Either, Ready, ready};
use std::sync::Arc;
use std::task::{Context, Poll};
use tonic::Status;
use tonic::codegen::http;

/// What a method needs: nothing (health, reflection) or a token with a role.
pub(crate) fn needs(path: &str) -> Option<Role> {
    let Some(method) = path.strip_prefix("/kbreg.v1.") else {
        let open = path.starts_with("/grpc.health.v1.Health/")
            || path.starts_with("/grpc.reflection.v1.ServerReflection/")
            || path.starts_with("/grpc.reflection.v1alpha.ServerReflection/");
        return (!open).then_some(Role::Read);
    };
    Some(match method {
        "Agents/ListAgents"
        | "Agents/GetAgent"
        | "Facts/Describe"
        | "Sparql/Query"
        | "BeliefDiff/Diff"
        | "Reg/Refer"
        | "Reg/ReferBatch"
        | "Reg/ReferPlan"
        | "Reg/ReferStream"
        | "Reg/Rank"
        | "Reg/Next"
        | "Interpret/Interpret"
        | "Interpret/Reply" => Role::Read,
        "Facts/Update" | "Sparql/Update" | "Agents/Load" | "Agents/SetProfile"
        | "Interpret/Learn" => Role::Write,
        // creations, forks, deletions, and any method this table does not know
        _ => Role::Admin,
    })
}

fn status(denied: Denied) -> Status {
    match denied {
        Denied::Unauthenticated(m) => Status::unauthenticated(m),
        Denied::Forbidden(m) => Status::permission_denied(m),
    }
}

/// Authenticates a call and checks its method's role; the grant goes into the extensions.
fn admit<B>(access: &Access, request: &mut http::Request<B>) -> Result<(), Status> {
    let Some(role) = needs(request.uri().path()) else {
        return Ok(());
    };
    let value = request
        .headers()
        .get(http::header::AUTHORIZATION)
        .map(http::HeaderValue::as_bytes);
    let Some(grant) = access.authenticate(value).map_err(status)? else {
        return Ok(());
    };
    if let Some(why) = grant.role_refusal(role) {
        tracing::info!(token = %grant.name, path = request.uri().path(), "call refused: {why}");
        return Err(Status::permission_denied(why));
    }
    request.extensions_mut().insert(grant);
    Ok(())
}

/// The layer (see the module's documentation).
#[derive(Debug, Clone)]
pub struct AuthLayer {
    access: Access,
}

impl AuthLayer {
    /// The layer enforcing `access`.
    pub fn new(access: Access) -> AuthLayer {
        AuthLayer { access }
    }
}

impl<S> tower::Layer<S> for AuthLayer {
    type Service = AuthService<S>;

    fn layer(&self, inner: S) -> AuthService<S> {
        AuthService {
            inner,
            access: self.access.clone(),
        }
    }
}

/// The service [`AuthLayer`] wraps around the routes.
#[derive(Debug, Clone)]
pub struct AuthService<S> {
    inner: S,
    access: Access,
}

impl<S, B> tower::Service<http::Request<B>> for AuthService<S>
where
    S: tower::Service<http::Request<B>, Response = http::Response<tonic::body::Body>>,
{
    type Response = S::Response;
    type Error = S::Error;
    type Future = Either<S::Future, Ready<Result<S::Response, S::Error>>>;

    fn poll_ready(&mut self, cx: &mut Context<'_>) -> Poll<Result<(), Self::Error>> {
        self.inner.poll_ready(cx)
    }

    fn call(&mut self, mut request: http::Request<B>) -> Self::Future {
        match admit(&self.access, &mut request) {
            Ok(()) => Either::Left(self.inner.call(request)),
            Err(status) => Either::Right(ready(Ok(status.into_http()))),
        }
    }
}

/// The agents a request names (a token limited to some agents may touch only those).
pub trait Scoped {
    /// The agents, by name.
    fn agents(&self) -> Vec<&str>;
}

macro_rules! scoped {
    ($($message:ty => |$r:ident| $agents:expr;)*) => {
        $(impl Scoped for $message {
            fn agents(&self) -> Vec<&str> {
                let $r = self;
                $agents
            }
        })*
    };
}

scoped! {
    pb::CreateAgentRequest => |r| {
        let mut agents = vec![r.name.as_str()];
        if !r.fork_of.is_empty() {
            agents.push(r.fork_of.as_str());
        }
        agents
    };
    pb::DeleteAgentRequest => |r| vec![r.name.as_str()];
    pb::GetAgentRequest => |r| vec![r.name.as_str()];
    pb::LoadRequest => |r| vec![r.agent.as_str()];
    pb::SetProfileRequest => |r| vec![r.agent.as_str()];
    pb::UpdateRequest => |r| vec![r.agent.as_str()];
    pb::DescribeRequest => |r| vec![r.agent.as_str()];
    pb::QueryRequest => |r| vec![r.agent.as_str()];
    pb::SparqlUpdateRequest => |r| vec![r.agent.as_str()];
    pb::DiffRequest => |r| vec![r.first.as_str(), r.second.as_str()];
    pb::ReferRequest => |r| vec![r.agent.as_str()];
    pb::ReferBatchRequest => |r| vec![r.agent.as_str()];
    pb::ReferPlanRequest => |r| vec![r.agent.as_str()];
    pb::RankRequest => |r| vec![r.agent.as_str()];
    pb::InterpretRequest => |r| vec![r.agent.as_str()];
    pb::ReplyRequest => |r| vec![r.agent.as_str()];
    pb::LearnRequest => |r| vec![r.agent.as_str()];
    // the listing shows the token's agents only (see `visible`)
    pb::ListAgentsRequest => |_r| Vec::new();
    // a cursor is handed out by a REG call on an agent the token may read, and its id cannot
    // be guessed: whoever holds it may go on
    pb::NextRequest => |_r| Vec::new();
}

/// The grant a call was admitted with (`None` when access is open).
pub fn grant<Q>(request: &tonic::Request<Q>) -> Option<Arc<Grant>> {
    request.extensions().get::<Arc<Grant>>().cloned()
}

/// Checks that the call's token (if any) has `role`, for a call whose request asks for more
/// than its method needs (an interpretation that learns writes the agent).
pub fn require_role<Q>(request: &tonic::Request<Q>, role: Role) -> Result<(), Status> {
    match request.extensions().get::<Arc<Grant>>() {
        Some(grant) => match grant.role_refusal(role) {
            Some(why) => {
                tracing::info!(token = %grant.name, "call refused: {why}");
                Err(Status::permission_denied(why))
            }
            None => Ok(()),
        },
        None => Ok(()),
    }
}

/// Checks the agents a decoded request names against the grant it was admitted with.
pub fn authorize<Q: Scoped>(request: &tonic::Request<Q>) -> Result<(), Status> {
    authorize_message(
        request.extensions().get::<Arc<Grant>>().map(Arc::as_ref),
        request.get_ref(),
    )
}

/// Checks the agents a message names against `grant` (`None`: access is open), for the
/// messages of a stream, which arrive after the call was admitted.
pub fn authorize_message(grant: Option<&Grant>, message: &impl Scoped) -> Result<(), Status> {
    let Some(grant) = grant else {
        return Ok(());
    };
    match grant.agent_refusal(message.agents()) {
        Some(why) => {
            tracing::info!(token = %grant.name, "call refused: {why}");
            Err(Status::permission_denied(why))
        }
        None => Ok(()),
    }
}

/// True when the call's token (if any) may see `agent` (for listings).
pub fn visible(grant: Option<&Grant>, agent: &str) -> bool {
    grant.is_none_or(|g| g.allows_agent(agent))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn methods_need_their_role() {
        assert_eq!(needs("/grpc.health.v1.Health/Check"), None);
        assert_eq!(
            needs("/grpc.reflection.v1.ServerReflection/ServerReflectionInfo"),
            None
        );
        assert_eq!(needs("/kbreg.v1.Sparql/Query"), Some(Role::Read));
        assert_eq!(needs("/kbreg.v1.Interpret/Reply"), Some(Role::Read));
        assert_eq!(needs("/kbreg.v1.Sparql/Update"), Some(Role::Write));
        assert_eq!(needs("/kbreg.v1.Agents/Load"), Some(Role::Write));
        assert_eq!(needs("/kbreg.v1.Agents/SetProfile"), Some(Role::Write));
        assert_eq!(needs("/kbreg.v1.Interpret/Learn"), Some(Role::Write));
        assert_eq!(needs("/kbreg.v1.Agents/CreateAgent"), Some(Role::Admin));
        assert_eq!(needs("/kbreg.v1.Agents/Unknown"), Some(Role::Admin));
        assert_eq!(needs("/other.Service/Call"), Some(Role::Read));
    }
}
