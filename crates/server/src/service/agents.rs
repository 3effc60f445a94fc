//! `kbreg.v1.Agents`: create (empty, from files and documents, or as a fork), delete, list,
//! describe and load.

use super::convert::{agent_info, reasoning};
use super::error::{self, invalid};
use super::pb::{self, agents_server::Agents};
use super::{Call, Core, Shared, handle_cheap, handle_write};
use kbreg_core::kb::{Edit, Strictness};
use kbreg_core::load::{self, Dialect, LoadReport};
use kbreg_core::reason::profile::Profile;
use std::path::Path;
use tonic::{Request, Response, Status};

/// The Agents service.
pub(super) struct Service(pub Shared);

/// Reads server-side paths (confined to the allowed directories) and inline documents into
/// one batch of edits, in the dialect asked for, for an agent that has what `into` has.
fn read_sources(
    core: &Core,
    paths: &[String],
    documents: &[pb::Document],
    dialect: &str,
    into: Option<&kbreg_core::Snapshot>,
) -> Result<(Vec<Edit>, pb::LoadSummary), Status> {
    let dialect: Dialect = dialect
        .parse()
        .map_err(|e: String| invalid("dialect", &e))?;
    let files = core
        .config
        .allow_load
        .resolve(paths)
        .map_err(|(i, m)| Status::permission_denied(format!("paths[{i}]: {m}")))?;
    let mut names = Vec::with_capacity(documents.len());
    let mut formats = Vec::with_capacity(documents.len());
    for (i, doc) in documents.iter().enumerate() {
        let field = format!("documents[{i}]");
        let format = match doc.format.trim() {
            "" => Path::new(&doc.name)
                .extension()
                .and_then(|e| e.to_str())
                .unwrap_or_default()
                .to_string(),
            f => f.to_string(),
        };
        if format.is_empty() {
            return Err(invalid(
                &format!("{field}.format"),
                "is empty and the name has no extension (use ttl, nt or owl)",
            ));
        }
        names.push(if doc.name.is_empty() {
            field
        } else {
            doc.name.clone()
        });
        formats.push(format);
    }
    let texts: Vec<load::Text<'_>> = documents
        .iter()
        .zip(names.iter().zip(&formats))
        .map(|(doc, (name, format))| load::Text {
            name,
            extension: format,
            text: &doc.content,
        })
        .collect();
    let allowed = |f: &Path| core.config.allow_load.allows(f);
    let known = |id| into.is_some_and(|kb| kb.knows(id));
    let sources = load::Sources {
        paths: &files,
        texts: &texts,
        dialect,
        allowed: Some(&allowed),
        known: Some(&known),
    };
    let (edits, report) = load::read(core.world.terms(), &sources).map_err(|e| {
        // an error in a document names it; one in a file names the file
        let field = names
            .iter()
            .position(|n| e.to_string().starts_with(n.as_str()))
            .map_or("paths".to_string(), |i| format!("documents[{i}]"));
        error::at(&field, error::kb(e))
    })?;
    let mut summary = summary(report);
    summary.sources.extend(names);
    Ok((edits, summary))
}

fn summary(r: LoadReport) -> pb::LoadSummary {
    pb::LoadSummary {
        sources: r.files.iter().map(|f| f.display().to_string()).collect(),
        statements: r.statements as u64,
        ignored: r.ignored.into_iter().map(|(k, n)| (k, n as u64)).collect(),
        merged: r.merged.into_iter().map(|(k, n)| (k, n as u64)).collect(),
        imports_followed: r
            .imports_followed
            .iter()
            .map(|(iri, f)| format!("{iri} -> {}", f.display()))
            .collect(),
        imports_missing: r.imports_missing,
        dialect: r.dialect.as_str().to_string(),
        dialect_reason: r.dialect_reason,
        merged_iris: r
            .merged_iris
            .into_iter()
            .map(|(term, others)| format!("{term} <- {}", others.join(", ")))
            .collect(),
        warnings: r.warnings,
        reasoning: None,
    }
}

/// Logs the imports a load could not follow (the response lists them too).
fn warn_missing(agent: &str, loaded: &pb::LoadSummary) {
    for missing in &loaded.imports_missing {
        tracing::warn!(agent, import = %missing, "owl:imports not followed: no local file");
    }
}

/// A profile's name as the request gives it (empty: `core`).
fn profile(name: &str, field: &str) -> Result<Profile, Status> {
    match name.trim() {
        "" => Ok(Profile::Core),
        n => n.parse().map_err(|e: String| invalid(field, &e)),
    }
}

fn required(name: &str, field: &str) -> Result<String, Status> {
    if name.trim().is_empty() {
        Err(invalid(field, "is empty"))
    } else {
        Ok(name.trim().to_string())
    }
}

fn create(
    core: &Core,
    r: pb::CreateAgentRequest,
    call: &Call,
) -> Result<pb::CreateAgentResponse, Status> {
    let name = required(&r.name, "name")?;
    let world = &core.world;
    let profile = profile(&r.profile, "profile")?;
    if !r.fork_of.is_empty() {
        if !r.paths.is_empty() || !r.documents.is_empty() {
            return Err(invalid("fork_of", "excludes paths and documents"));
        }
        if !r.profile.trim().is_empty() {
            return Err(invalid(
                "profile",
                "a fork keeps its source's profile: leave it empty",
            ));
        }
        let agent = world
            .fork_with(&r.fork_of, &name, &call.write_options(None))
            .map_err(error::kb)?;
        tracing::info!(agent = %name, fork_of = %r.fork_of, "agent forked");
        return Ok(pb::CreateAgentResponse {
            agent: Some(agent_info(&agent)),
            loaded: Some(pb::LoadSummary::default()),
        });
    }
    // the names of documents that fail to load are given back
    let stage = world.terms().stage();
    let (edits, mut loaded) = read_sources(core, &r.paths, &r.documents, &r.dialect, None)?;
    let agent = world
        .create_agent_as(&name, profile, edits, &call.write_options(None))
        .map_err(error::kb)?;
    stage.commit();
    loaded.reasoning = reasoning(&agent.snapshot());
    tracing::info!(agent = %name, version = agent.version(), "agent created");
    warn_missing(&name, &loaded);
    Ok(pb::CreateAgentResponse {
        agent: Some(agent_info(&agent)),
        loaded: Some(loaded),
    })
}

fn delete(
    core: &Core,
    r: pb::DeleteAgentRequest,
    call: &Call,
) -> Result<pb::DeleteAgentResponse, Status> {
    let name = required(&r.name, "name")?;
    core.world
        .delete_agent_with(&name, &call.write_options(None))
        .map_err(error::kb)?;
    tracing::info!(agent = %name, "agent deleted");
    Ok(pb::DeleteAgentResponse {})
}

fn list(core: &Core, _: pb::ListAgentsRequest, _: &Call) -> Result<pb::ListAgentsResponse, Status> {
    let world = &core.world;
    let agents = world
        .agent_names()
        .iter()
        .filter_map(|n| world.agent(n).ok())
        .map(|a| agent_info(&a))
        .collect();
    Ok(pb::ListAgentsResponse { agents })
}

fn get(core: &Core, r: pb::GetAgentRequest, _: &Call) -> Result<pb::AgentInfo, Status> {
    let name = required(&r.name, "name")?;
    let agent = core.world.agent(&name).map_err(error::kb)?;
    Ok(agent_info(&agent))
}

fn load_into(core: &Core, r: pb::LoadRequest, call: &Call) -> Result<pb::LoadResponse, Status> {
    let agent = core.world.agent(&r.agent).map_err(error::kb)?;
    let stage = core.world.terms().stage();
    let (edits, mut loaded) = read_sources(
        core,
        &r.paths,
        &r.documents,
        &r.dialect,
        Some(&agent.snapshot()),
    )?;
    let version = agent
        .apply_edits(edits, Strictness::Lenient, &call.write_options(None))
        .map_err(error::kb)?;
    stage.commit();
    loaded.reasoning = reasoning(&agent.snapshot());
    tracing::info!(agent = %r.agent, version, sources = loaded.sources.len(), "loaded");
    warn_missing(&r.agent, &loaded);
    Ok(pb::LoadResponse {
        agent: Some(agent_info(&agent)),
        loaded: Some(loaded),
    })
}

fn set_profile(
    core: &Core,
    r: pb::SetProfileRequest,
    call: &Call,
) -> Result<pb::SetProfileResponse, Status> {
    let profile = profile(&r.profile, "profile")?;
    if r.profile.trim().is_empty() {
        return Err(invalid(
            "profile",
            "is empty (use core, owl-rl or ontologenius)",
        ));
    }
    let agent = core.world.agent(&r.agent).map_err(error::kb)?;
    let version = agent
        .set_profile_with(profile, &call.write_options(None))
        .map_err(error::kb)?;
    tracing::info!(agent = %r.agent, version, %profile, "profile set");
    Ok(pb::SetProfileResponse {
        agent: Some(agent_info(&agent)),
        reasoning: reasoning(&agent.snapshot()),
    })
}

#[tonic::async_trait]
impl Agents for Service {
    async fn create_agent(
        &self,
        request: Request<pb::CreateAgentRequest>,
    ) -> Result<Response<pb::CreateAgentResponse>, Status> {
        handle_write(&self.0, request, create).await
    }

    async fn delete_agent(
        &self,
        request: Request<pb::DeleteAgentRequest>,
    ) -> Result<Response<pb::DeleteAgentResponse>, Status> {
        handle_write(&self.0, request, delete).await
    }

    async fn list_agents(
        &self,
        request: Request<pb::ListAgentsRequest>,
    ) -> Result<Response<pb::ListAgentsResponse>, Status> {
        // a token limited to some agents lists those only
        let grant = crate::auth::grpc::grant(&request);
        let mut listed = handle_cheap(&self.0, request, list).await?;
        let visible = |a: &pb::AgentInfo| crate::auth::grpc::visible(grant.as_deref(), &a.name);
        listed.get_mut().agents.retain(visible);
        Ok(listed)
    }

    async fn get_agent(
        &self,
        request: Request<pb::GetAgentRequest>,
    ) -> Result<Response<pb::AgentInfo>, Status> {
        handle_cheap(&self.0, request, get).await
    }

    async fn load(
        &self,
        request: Request<pb::LoadRequest>,
    ) -> Result<Response<pb::LoadResponse>, Status> {
        handle_write(&self.0, request, load_into).await
    }

    async fn set_profile(
        &self,
        request: Request<pb::SetProfileRequest>,
    ) -> Result<Response<pb::SetProfileResponse>, Status> {
        handle_write(&self.0, request, set_profile).await
    }
}
