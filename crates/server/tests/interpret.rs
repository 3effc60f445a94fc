//! Interpretation over gRPC: `kbreg.v1.Interpret` in-process (a two-turn clarification
//! dialogue whose context travels in the messages, overlays, triples, errors naming their
//! field).

mod support;
use kbreg_server::pb;
use pb::interpret_client::InterpretClient;
use support::{Server, ent, triple};
use tonic::Code;
use tonic::transport::Channel;

fn text(agent: &str, words: &str) -> pb::InterpretRequest {
    pb::InterpretRequest {
        agent: agent.into(),
        description: Some(pb::interpret_request::Description::Text(words.into())),
        ..Default::default()
    }
}

fn reply(
    agent: &str,
    before: &pb::InterpretResponse,
    answer: pb::reply_request::Answer,
) -> pb::ReplyRequest {
    pb::ReplyRequest {
        agent: agent.into(),
        context: before.context.clone(),
        answer: Some(answer),
        ..Default::default()
    }
}

fn entities(r: &pb::InterpretResponse) -> Vec<String> {
    let mut v: Vec<String> = r.candidates.iter().map(|c| c.entity.clone()).collect();
    v.sort();
    v
}

fn outcome(r: &pb::InterpretResponse) -> pb::Outcome {
    pb::Outcome::try_from(r.outcome).unwrap()
}

fn assert_status<T: std::fmt::Debug>(r: Result<T, tonic::Status>, code: Code, message: &str) {
    let s = r.expect_err("the call must fail");
    assert_eq!((s.code(), s.message()), (code, message));
}

async fn client(server: &Server) -> InterpretClient<Channel> {
    InterpretClient::new(server.channel().await)
}

#[tokio::test]
async fn a_two_turn_clarification_dialogue_over_grpc() {
    let server = Server::start(&[]);
    let mut c = client(&server).await;
    let first = c
        .interpret(text("human_0", "the red cube with the digit 1"))
        .await
        .unwrap()
        .into_inner();
    assert_eq!(outcome(&first), pb::Outcome::Ambiguous, "{}", first.message);
    assert_eq!(entities(&first), ["C11", "C2"]);
    assert_eq!(
        first.question,
        "Do you mean the cube in the black area or the cube in the red area?"
    );
    for cand in &first.candidates {
        let e = cand
            .expression
            .as_ref()
            .expect("an expression per candidate");
        assert!(e.success);
        // the description is the context: the expression adds only the area
        let added: Vec<&str> = e.triples.iter().map(|t| t.predicate.as_str()).collect();
        assert_eq!(added, ["isInArea"], "{}", e.text);
    }
    let context = first.context.clone().unwrap();
    assert_eq!(context.turn, 1);
    assert_eq!(context.candidates, ["C11", "C2"]);
    // turn 2: the server kept nothing; the context came back with the reply
    let second = c
        .reply(reply(
            "human_0",
            &first,
            pb::reply_request::Answer::Text("the one in the red area".into()),
        ))
        .await
        .unwrap()
        .into_inner();
    assert_eq!(
        outcome(&second),
        pb::Outcome::Resolved,
        "{}",
        second.message
    );
    assert_eq!(entities(&second), ["C2"]);
    assert_eq!(second.context.unwrap().turn, 2);
    // a pointing gesture, and "the first" in the question's order
    let pointed = c
        .reply(reply(
            "human_0",
            &first,
            pb::reply_request::Answer::Entity("C11".into()),
        ))
        .await
        .unwrap()
        .into_inner();
    assert_eq!(entities(&pointed), ["C11"]);
    let first_one = c
        .reply(reply(
            "human_0",
            &first,
            pb::reply_request::Answer::Text("the first".into()),
        ))
        .await
        .unwrap()
        .into_inner();
    assert_eq!(entities(&first_one), [context.candidates[0].clone()]);
}

#[tokio::test]
async fn overlays_triples_unread_words_and_nothing() {
    let server = Server::start(&[]);
    let mut c = client(&server).await;
    let heard = c
        .interpret(text("human_0", "the red cube in the red area"))
        .await
        .unwrap()
        .into_inner();
    assert_eq!(entities(&heard), ["C2"]);
    let version = heard.version;
    // a planned state where C8 (red) is moved to the red area: nothing written
    let mut planned = text("human_0", "the red cube in the red area");
    planned.overlay = Some(pb::Overlay {
        changes: vec![pb::Change {
            kind: Some(pb::change::Kind::Replace(pb::ReplaceValues {
                subject: "C8".into(),
                predicate: "isInArea".into(),
                values: vec![ent("area_red").unwrap()],
            })),
        }],
    });
    let heard = c.interpret(planned).await.unwrap().into_inner();
    assert_eq!(heard.version, version, "computed on the overlay's base");
    assert_eq!(outcome(&heard), pb::Outcome::Ambiguous);
    assert_eq!(entities(&heard), ["C2", "C8"]);
    // triples with variables, as REG returns them
    let triples = pb::InterpretRequest {
        agent: "human_0".into(),
        description: Some(pb::interpret_request::Description::Triples(
            pb::DescriptionTriples {
                triples: vec![
                    triple("?0", "isA", "Cube"),
                    triple("?0", "hasColor", "yellow"),
                ],
            },
        )),
        ..Default::default()
    };
    let heard = c.interpret(triples).await.unwrap().into_inner();
    assert_eq!(entities(&heard), ["C4"]);
    // a word the speaker's vocabulary lacks is reported
    let heard = c
        .interpret(text("human_0", "the shiny yellow cube"))
        .await
        .unwrap()
        .into_inner();
    assert_eq!(entities(&heard), ["C4"]);
    assert_eq!(heard.unread.len(), 1);
    assert_eq!(
        (heard.unread[0].word.as_str(), heard.unread[0].offset),
        ("shiny", 4)
    );
    // nothing: what matched nothing, and what matches without it
    let heard = c
        .interpret(text("human_0", "the yellow cube in the black area"))
        .await
        .unwrap()
        .into_inner();
    assert_eq!(outcome(&heard), pb::Outcome::Nothing);
    assert!(heard.candidates.is_empty());
    assert!(
        heard.closest.contains(&"C4".to_string()),
        "{:?}",
        heard.closest
    );
    assert!(!heard.unmatched.is_empty());
}

#[tokio::test]
async fn every_error_names_its_field() {
    let server = Server::start(&[]);
    let mut c = client(&server).await;
    assert_status(
        c.interpret(text("nobody", "the cube")).await,
        Code::NotFound,
        "unknown agent `nobody`",
    );
    let mut missing = text("human_0", "x");
    missing.description = None;
    assert_status(
        c.interpret(missing).await,
        Code::InvalidArgument,
        "description: is missing (set `text` or `triples`)",
    );
    assert_status(
        c.interpret(text("human_0", "  ")).await,
        Code::InvalidArgument,
        "text: is empty",
    );
    let bad = pb::InterpretRequest {
        agent: "human_0".into(),
        description: Some(pb::interpret_request::Description::Triples(
            pb::DescriptionTriples {
                triples: vec![
                    triple("?0", "isA", "Cube"),
                    triple("?0", "hasColour", "red"),
                ],
            },
        )),
        ..Default::default()
    };
    assert_status(
        c.interpret(bad).await,
        Code::InvalidArgument,
        "triples[1].predicate: unknown property `hasColour`",
    );
    let mut with_context = text("human_0", "the cube");
    with_context.clarify = Some(pb::ClarifyOptions {
        reg: Some(pb::RegOptions {
            context: vec![triple("?0", "isA", "Cube")],
            ..Default::default()
        }),
        max_alternatives: None,
    });
    assert_status(
        c.interpret(with_context).await,
        Code::InvalidArgument,
        "clarify.reg.context: must be empty: the description is the context",
    );
    let mut stale = text("human_0", "the cube");
    stale.expected_version = Some(99);
    let s = c.interpret(stale).await.unwrap_err();
    assert_eq!(s.code(), Code::FailedPrecondition);
    let forged = pb::ReplyRequest {
        agent: "human_0".into(),
        context: Some(pb::DialogueContext {
            triples: vec![],
            candidates: vec!["C1".into(), "C99".into()],
            turn: 1,
        }),
        answer: Some(pb::reply_request::Answer::Text("the first".into())),
        ..Default::default()
    };
    assert_status(
        c.reply(forged).await,
        Code::InvalidArgument,
        "context.candidates[1]: unknown individual `C99`",
    );
    let no_context = pb::ReplyRequest {
        agent: "human_0".into(),
        answer: Some(pb::reply_request::Answer::Text("the first".into())),
        ..Default::default()
    };
    assert_status(
        c.reply(no_context).await,
        Code::InvalidArgument,
        "context: is missing (send the context of the last answer)",
    );
}
