//! The adapted style over gRPC, in-process: a speaker's habits learned from its
//! interpretations (`Interpret` with `learn`) and from descriptions given explicitly
//! (`Interpret/Learn`), spoken back by `REG_STYLE_ADAPTED`, copied by a fork, forgotten on
//! demand, and guarded like a write.

mod support;
use kbreg_server::pb;
use kbreg_server::tls::client::{self, Bearer};
use pb::agents_client::AgentsClient;
use pb::interpret_client::InterpretClient;
use pb::reg_client::RegClient;
use support::{Server, TempDir, assert_status, repo, triple};
use tonic::Code;
use tonic::transport::{Channel, Endpoint};

/// A GRE3D3 scene whose target, a yellow ball, people call "the yellow ball" though "the
/// ball" is enough.
fn scene() -> String {
    let path = repo().join("ontologies/gre3d3/scene_07.ttl");
    format!("participant={}", path.display())
}

/// The predicates of the expression for `b1` in `style` on `agent`.
async fn said(reg: &mut RegClient<Channel>, agent: &str, style: pb::RegStyle) -> Vec<String> {
    let answer = reg
        .refer(pb::ReferRequest {
            agent: agent.into(),
            target: "b1".into(),
            options: Some(pb::RegOptions {
                style: style.into(),
                ..Default::default()
            }),
            ..Default::default()
        })
        .await
        .unwrap()
        .into_inner()
        .answer
        .unwrap();
    assert!(answer.success);
    answer.triples.iter().map(|t| t.predicate.clone()).collect()
}

fn interpret(words: &str, learn: bool) -> pb::InterpretRequest {
    pb::InterpretRequest {
        agent: "participant".into(),
        description: Some(pb::interpret_request::Description::Text(words.into())),
        learn,
        ..Default::default()
    }
}

fn text(target: &str, words: &str) -> pb::HeardDescription {
    pb::HeardDescription {
        target: target.into(),
        description: Some(pb::heard_description::Description::Text(words.into())),
        ..Default::default()
    }
}

async fn habit_descriptions(agents: &mut AgentsClient<Channel>, name: &str) -> u64 {
    agents
        .get_agent(pb::GetAgentRequest { name: name.into() })
        .await
        .unwrap()
        .into_inner()
        .habit_descriptions
}

#[tokio::test]
async fn a_speaker_is_spoken_to_as_it_speaks() {
    let server = Server::start(&["--agent", &scene()]);
    let channel = server.channel().await;
    let (mut reg, mut heard, mut agents) = (
        RegClient::new(channel.clone()),
        InterpretClient::new(channel.clone()),
        AgentsClient::new(channel),
    );
    use pb::RegStyle::{Adapted, Human, Optimal};
    // nothing learned: the adapted style says what people say
    assert_eq!(said(&mut reg, "participant", Optimal).await, ["isA"]);
    assert_eq!(
        said(&mut reg, "participant", Adapted).await,
        ["isA", "hasColor"]
    );
    // an interpretation without `learn` is a read
    let read = heard.interpret(interpret("the ball", false)).await.unwrap();
    let version = read.into_inner().version;
    assert_eq!(read_version(&mut agents).await, version);
    // two interpretations that learn: one write each
    for turn in 1..=2 {
        let r = heard
            .interpret(interpret("the ball", true))
            .await
            .unwrap()
            .into_inner();
        assert_eq!(r.candidates[0].entity, "b1");
        assert_eq!(r.learned_version, Some(version + turn), "{}", r.message);
    }
    // three descriptions given explicitly, in words and as triples, in one write
    let as_triples = pb::HeardDescription {
        target: "b1".into(),
        description: Some(pb::heard_description::Description::Triples(
            pb::DescriptionTriples {
                triples: vec![triple("?0", "isA", "Ball")],
            },
        )),
        ..Default::default()
    };
    let learned = heard
        .learn(pb::LearnRequest {
            agent: "participant".into(),
            descriptions: vec![text("b1", "the ball"), as_triples.clone(), as_triples],
            ..Default::default()
        })
        .await
        .unwrap()
        .into_inner();
    assert_eq!((learned.version, learned.descriptions), (version + 3, 5));
    assert_eq!(habit_descriptions(&mut agents, "participant").await, 5);
    // this speaker leaves the colour out, and is answered in kind; people still name it
    assert_eq!(said(&mut reg, "participant", Adapted).await, ["isA"]);
    assert_eq!(
        said(&mut reg, "participant", Human).await,
        ["isA", "hasColor"]
    );
    // a fork takes the habits along; forgetting them there leaves the source's
    agents
        .create_agent(pb::CreateAgentRequest {
            name: "copy".into(),
            fork_of: "participant".into(),
            ..Default::default()
        })
        .await
        .unwrap();
    assert_eq!(habit_descriptions(&mut agents, "copy").await, 5);
    assert_eq!(said(&mut reg, "copy", Adapted).await, ["isA"]);
    let forgot = heard
        .learn(pb::LearnRequest {
            agent: "copy".into(),
            forget: true,
            ..Default::default()
        })
        .await
        .unwrap()
        .into_inner();
    assert_eq!(forgot.descriptions, 0);
    assert_eq!(said(&mut reg, "copy", Adapted).await, ["isA", "hasColor"]);
    assert_eq!(said(&mut reg, "participant", Adapted).await, ["isA"]);
    // what does not fit is refused, naming the description; nothing is learned then
    let before = read_version(&mut agents).await;
    assert_status(
        heard
            .learn(pb::LearnRequest {
                agent: "participant".into(),
                descriptions: vec![text("b1", "the ball"), text("b1", "the red cube")],
                ..Default::default()
            })
            .await,
        Code::InvalidArgument,
        &["descriptions[1].text", "`b1`"],
    );
    assert_status(
        heard
            .learn(pb::LearnRequest {
                agent: "participant".into(),
                descriptions: vec![text("nobody", "the ball")],
                ..Default::default()
            })
            .await,
        Code::NotFound,
        &["descriptions[0].target", "nobody"],
    );
    let with_overlay = pb::InterpretRequest {
        overlay: Some(pb::Overlay {
            changes: vec![pb::Change {
                kind: Some(pb::change::Kind::Add(triple("b1", "isLeftOf", "c1"))),
            }],
        }),
        ..interpret("the ball", true)
    };
    assert_status(
        heard.interpret(with_overlay).await,
        Code::InvalidArgument,
        &["learn", "overlay"],
    );
    assert_eq!(read_version(&mut agents).await, before);
}

async fn read_version(agents: &mut AgentsClient<Channel>) -> u64 {
    agents
        .get_agent(pb::GetAgentRequest {
            name: "participant".into(),
        })
        .await
        .unwrap()
        .into_inner()
        .version
}

#[tokio::test]
async fn learning_needs_a_token_that_may_write() {
    let dir = TempDir::new("adapted-access");
    std::fs::create_dir_all(&dir.0).unwrap();
    let tokens = dir.0.join("tokens");
    std::fs::write(
        &tokens,
        "reader read * reader-0123456789abcdef\nwriter write * writer-0123456789abcdef\n",
    )
    .unwrap();
    let server = Server::start(&["--tokens", tokens.to_str().unwrap(), "--agent", &scene()]);
    let endpoint = Endpoint::from_shared(format!("http://{}", server.grpc)).unwrap();
    let connect = |token: &'static str| {
        let endpoint = endpoint.clone();
        async move {
            InterpretClient::new(
                client::connect(endpoint, None, Bearer::new(Some(token)).unwrap())
                    .await
                    .unwrap(),
            )
        }
    };
    let mut reader = connect("reader-0123456789abcdef").await;
    assert!(reader.interpret(interpret("the ball", false)).await.is_ok());
    assert_status(
        reader.interpret(interpret("the ball", true)).await,
        Code::PermissionDenied,
        &["write"],
    );
    assert_status(
        reader
            .learn(pb::LearnRequest {
                agent: "participant".into(),
                descriptions: vec![text("b1", "the ball")],
                ..Default::default()
            })
            .await,
        Code::PermissionDenied,
        &["write"],
    );
    let mut writer = connect("writer-0123456789abcdef").await;
    let r = writer
        .interpret(interpret("the ball", true))
        .await
        .unwrap()
        .into_inner();
    assert!(r.learned_version.is_some());
}
