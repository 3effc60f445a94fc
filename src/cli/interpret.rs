//! `kbreg interpret`: a description interpreted in the speaker's beliefs, and a clarification
//! dialogue played from the command line (`--reply` once per turn).

use super::LoadArgs;
use kbreg_core::Triple;
use kbreg_core::reg::{Budget, RegEngine, RegRequest};
use kbreg_core::understand::{
    Answer, Description, InterpretRequest, Interpretation, Interpreter, Options, Outcome, Reply,
};
use std::process::ExitCode;

/// Arguments of `kbreg interpret`.
#[derive(clap::Args, Debug)]
pub(super) struct InterpretArgs {
    /// The speaker's beliefs (`--agent` names the speaker).
    #[command(flatten)]
    load: LoadArgs,
    /// What the speaker said ("the small cube"); or give `--triple`s. It may follow the
    /// `--load` files directly.
    text: Option<String>,
    /// A triple of the description, as REG returns them: `S P O` (`?0 isA Cube`).
    #[arg(long, conflicts_with = "text")]
    triple: Vec<String>,
    /// A reply to the question, one per turn ("the red one", "the first", `@C2` to point).
    #[arg(long)]
    reply: Vec<String>,
    /// The most candidates a question names.
    #[arg(long, default_value_t = 4)]
    max_alternatives: usize,
    /// Maximum nodes expanded by each clarification search.
    #[arg(long)]
    max_nodes: Option<usize>,
    /// Label language (default: the agent's).
    #[arg(long)]
    lang: Option<String>,
    /// The individual the speaker talks to: what "you" names ("the block closest to you");
    /// "me" is the speaker, the individual named like `--agent`.
    #[arg(long)]
    hearer: Option<String>,
    /// One JSON object per turn per line.
    #[arg(long)]
    json: bool,
}

fn show(i: &Interpretation, json: bool) -> anyhow::Result<()> {
    if json {
        println!("{}", serde_json::to_string(i)?);
    } else {
        print!("{}", i.report());
    }
    Ok(())
}

/// Runs `kbreg interpret`: exit status 0 when the last turn resolved, 2 when it did not.
pub(super) fn run(mut args: InterpretArgs) -> anyhow::Result<ExitCode> {
    if args.text.is_none() && args.triple.is_empty() {
        args.text = args.load.trailing_text();
    }
    if args.text.is_none() && args.triple.is_empty() {
        anyhow::bail!("no description given: a TEXT (after the files) or --triple 'S P O'");
    }
    if args.text.is_some() && !args.triple.is_empty() {
        anyhow::bail!("give a TEXT or --triple, not both");
    }
    let (_world, agent) = args.load.world()?;
    let kb = agent.snapshot();
    let description = match &args.text {
        Some(t) => Description::Text(t.clone()),
        None => Description::Triples(
            args.triple
                .iter()
                .map(|t| Triple::parse(t).map_err(anyhow::Error::msg))
                .collect::<anyhow::Result<_>>()?,
        ),
    };
    let clarify = RegRequest {
        language: args.lang.clone(),
        budget: Budget {
            max_nodes: args.max_nodes,
            ..Budget::default()
        },
        ..RegRequest::default()
    };
    let (engine, interpreter) = (RegEngine::new(), Interpreter::new());
    let options = Options {
        language: args.lang.clone(),
        clarify,
        max_alternatives: args.max_alternatives,
        hearer: args.hearer.clone(),
    };
    let req = InterpretRequest {
        description,
        options: options.clone(),
    };
    let mut heard = interpreter.interpret(&engine, &kb, &req)?;
    show(&heard, args.json)?;
    for r in &args.reply {
        if heard.outcome != Outcome::Ambiguous {
            anyhow::bail!("`--reply {r}`: there is no question to reply to");
        }
        let answer = match r.strip_prefix('@') {
            Some(entity) => Answer::Entity(entity.to_string()),
            None => Answer::Text(r.clone()),
        };
        let reply = Reply {
            context: heard.context.clone(),
            answer,
            options: options.clone(),
        };
        heard = interpreter.reply(&engine, &kb, &reply)?;
        show(&heard, args.json)?;
    }
    Ok(if heard.outcome == Outcome::Resolved {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(2)
    })
}
