//! Understanding a description in the *speaker's* perspective (Buisan 2021, ch. 5, the
//! director task after Keysar): a description — English in the grammar the realiser speaks,
//! or triples with variables as REG returns them — is read with the speaker's vocabulary,
//! evaluated on the speaker's beliefs with REG's matcher, and answered as *resolved* (one
//! entity), *ambiguous* (the candidates, each with a binding, an expression that tells it
//! from the others in the speaker's beliefs, and the question "Do you mean A or B?") or
//! *nothing* (which part matched nothing, and the closest candidates). Words it cannot read
//! are reported, never guessed.
//!
//! A clarification dialogue is stateless: every answer carries a [`Dialogue`] (what was said,
//! the candidates in the order the question listed them) that goes back with the person's
//! reply ([`Interpreter::reply`]: "the red one", "the one in the red area", "the first", or a
//! pointing gesture as an entity), until one entity remains.
//!
//! ```
//! use kbreg_core::World;
//! use kbreg_core::reg::RegEngine;
//! use kbreg_core::understand::{Description, InterpretRequest, Interpreter, Outcome, Reply};
//!
//! let world = World::new();
//! let human = world.create_agent("human")?;
//! human.load_text(
//!     r#"@prefix : <http://kbreg.org/onto#> .
//!        @prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .
//!        :Cube rdfs:label "cube"@en .  :red rdfs:label "red"@en .  :blue rdfs:label "blue"@en .
//!        :c1 a :Cube ; :hasColor :red .  :c2 a :Cube ; :hasColor :blue ."#,
//!     "ttl",
//!     "scene.ttl",
//! )?;
//! let (engine, interpreter) = (RegEngine::new(), Interpreter::new());
//! let kb = human.snapshot();
//! let heard = interpreter.interpret(&engine, &kb, &InterpretRequest::text("the cube"))?;
//! assert_eq!(heard.outcome, Outcome::Ambiguous);
//! assert_eq!(heard.question, "Do you mean the red cube or the blue cube?");
//! let reply = Reply::text(heard.context.clone(), "the red one");
//! let heard = interpreter.reply(&engine, &kb, &reply)?;
//! assert_eq!(heard.outcome, Outcome::Resolved);
//! assert_eq!(heard.candidates[0].entity, "c1");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod clarify;
mod decide;
mod evaluate;
mod frame;
mod lexicon;
mod parse;
mod perspective;
mod reading;
mod report;
mod spelling;
mod tokens;

use crate::kb::KbError;
use crate::kb::change::Triple;
use crate::kb::snapshot::Snapshot;
use crate::reg::{Name, RegAnswer, RegEngine, RegError, RegIndex, RegRequest};
use crate::vocab::TermId;
use lexicon::Lexicon;
use std::collections::BTreeMap;
use std::sync::{Arc, Mutex};

/// The longest description read, in words: longer ones are refused, not cut.
pub const MAX_WORDS: usize = 64;

/// The longest description read, in bytes (a text or a reply): refused before it is split
/// into words.
pub const MAX_TEXT_BYTES: usize = 4096;

/// The most triples a description, or a dialogue's context, may have.
pub const MAX_TRIPLES: usize = 128;

/// What can make an interpretation request invalid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum UnderstandError {
    /// An unknown entity.
    #[error(transparent)]
    Kb(#[from] KbError),
    /// A clarification's REG request is invalid (its options).
    #[error(transparent)]
    Reg(#[from] RegError),
    /// The request is malformed; the message names the bad part.
    #[error("{0}")]
    Invalid(String),
}

/// A description to interpret.
#[derive(Debug, Clone, PartialEq)]
pub enum Description {
    /// English in the grammar the realiser speaks, or one of its ordinary variants ("the cube
    /// that is to the left of the blue one", "the big book").
    Text(String),
    /// Triples with variables as REG returns them (`?0` the target, else the first
    /// variable): (`?0`, `isA`, `Cube`), (`?0`, `isInArea`, `area_red`).
    Triples(Vec<Triple>),
}

/// How a description or a reply is read and clarified (the same for both).
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// The language of the words (default: the agent's working language).
    pub language: Option<String>,
    /// How clarification expressions are searched: the costs, usable properties, budget and
    /// options of this REG request (its target, context and symbols are the interpreter's).
    pub clarify: RegRequest,
    /// The most candidates a question names (default 4; 0 asks no question).
    pub max_alternatives: usize,
    /// The individual the speaker talks to: what "you" and "your" name ("the block closest
    /// to you"). "I", "me" and "my" name the speaker, the individual named like the agent.
    pub hearer: Option<String>,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            language: None,
            clarify: RegRequest::default(),
            max_alternatives: 4,
            hearer: None,
        }
    }
}

/// A request to interpret a description in the speaker's beliefs.
#[derive(Debug, Clone, PartialEq)]
pub struct InterpretRequest {
    /// What the speaker said.
    pub description: Description,
    /// How it is read and clarified.
    pub options: Options,
}

impl InterpretRequest {
    /// A request for an English description, with the defaults.
    pub fn text(text: impl Into<String>) -> InterpretRequest {
        InterpretRequest::new(Description::Text(text.into()))
    }

    /// A request for a description, with the defaults.
    pub fn new(description: Description) -> InterpretRequest {
        InterpretRequest {
            description,
            options: Options::default(),
        }
    }
}

/// What was said so far in a clarification dialogue, to send back with the reply.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct Dialogue {
    /// The description so far as triples with variables (`?0` the target): the context of
    /// the next question's expressions.
    #[serde(serialize_with = "triples_as_text")]
    pub triples: Vec<Triple>,
    /// The entities still in question, in the order the question listed them ("the first").
    pub candidates: Vec<String>,
    /// Turns so far (the first interpretation is turn 1).
    pub turn: u32,
}

/// A person's reply to a clarification question.
#[derive(Debug, Clone, PartialEq)]
pub enum Answer {
    /// Words: "the red one", "the one in the red area", "the first".
    Text(String),
    /// A pointing gesture: the entity pointed at.
    Entity(String),
}

/// A reply with the dialogue it answers.
#[derive(Debug, Clone, PartialEq)]
pub struct Reply {
    /// The dialogue the last answer carried.
    pub context: Dialogue,
    /// What the person answered.
    pub answer: Answer,
    /// How it is read and the next question asked.
    pub options: Options,
}

impl Reply {
    /// A reply in words, with the defaults.
    pub fn text(context: Dialogue, text: impl Into<String>) -> Reply {
        Reply::new(context, Answer::Text(text.into()))
    }

    /// A reply, with the defaults.
    pub fn new(context: Dialogue, answer: Answer) -> Reply {
        Reply {
            context,
            answer,
            options: Options::default(),
        }
    }
}

/// How an interpretation came out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Outcome {
    /// One entity.
    Resolved,
    /// Several candidates: see the question.
    Ambiguous,
    /// No entity matches.
    Nothing,
}

/// One entity the description may designate.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Candidate {
    /// The entity.
    pub entity: Name,
    /// Variable → entity, for the description's other variables (`?1` → `area_red`).
    pub bindings: BTreeMap<String, Name>,
    /// When ambiguous: the cheapest expression in the speaker's beliefs that tells it from
    /// the other candidates, with the description as context (only the missing relations);
    /// `None` past the question's alternatives.
    pub expression: Option<RegAnswer>,
}

/// A word that was not read, and why.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Unread {
    /// The word as written.
    pub word: String,
    /// Its byte offset in the text.
    pub offset: usize,
    /// True when the word is not in the speaker's vocabulary; false when it is, but no
    /// reading of the description could take it there.
    pub unknown: bool,
}

/// The answer to an interpretation.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Interpretation {
    /// Resolved, ambiguous or nothing.
    pub outcome: Outcome,
    /// The description as read, as triples with variables (the first best reading; gradable
    /// adjectives and "other" are not triples).
    #[serde(serialize_with = "triples_as_text")]
    pub understood: Vec<Triple>,
    /// The candidates: one when resolved, several when ambiguous (in the question's order),
    /// none for nothing.
    pub candidates: Vec<Candidate>,
    /// The question to ask when ambiguous ("Do you mean the cube in the red area or the cube
    /// in the black area?"), else empty.
    pub question: String,
    /// True when the description said "a" (any candidate will do).
    pub indefinite: bool,
    /// Words not read.
    pub unread: Vec<Unread>,
    /// For nothing: the parts no entity matches ("green", "in the red area").
    pub unmatched: Vec<String>,
    /// For nothing: what matches once those parts are left out.
    pub closest: Vec<Name>,
    /// What to send back with the reply.
    pub context: Dialogue,
    /// The agent version it was computed on.
    pub version: u64,
    /// A sentence for people: the outcome and why.
    pub message: String,
}

impl Interpretation {
    /// The description as what its speaker said of `entity`, one of the candidates (with its
    /// bindings), for the speaker's habits ([`crate::reg::style::learned`]); `None` when the
    /// description cannot designate `entity`.
    pub fn said_of(
        &self,
        kb: &Snapshot,
        entity: &str,
    ) -> Option<Result<crate::reg::style::Said, RegError>> {
        let c = self.candidates.iter().find(|c| &*c.entity == entity)?;
        let bindings = c
            .bindings
            .iter()
            .map(|(v, e)| (v.clone(), e.to_string()))
            .collect();
        Some(crate::reg::style::Said::from_triples(
            kb,
            entity,
            &self.understood,
            &bindings,
        ))
    }
}

/// Interprets descriptions; caches each snapshot's vocabulary by content stamp and language
/// (overlays' are built afresh), like [`RegEngine`] caches REG indexes.
#[derive(Debug, Default)]
pub struct Interpreter {
    cache: Mutex<Vec<Cached>>,
}

/// A vocabulary, by content stamp, language and hearer.
type Cached = (u64, Arc<str>, Option<TermId>, Arc<Lexicon>);

const CACHE_SIZE: usize = 16;

impl Interpreter {
    /// A new interpreter.
    pub fn new() -> Interpreter {
        Interpreter::default()
    }

    fn lexicon(&self, kb: &Snapshot, index: &RegIndex, hearer: Option<TermId>) -> Arc<Lexicon> {
        if kb.overlay_origin().is_some() {
            return Arc::new(Lexicon::build(kb, index, hearer));
        }
        let mut cache = crate::sync::lock(&self.cache);
        if let Some((_, _, _, lex)) = cache
            .iter()
            .find(|(s, l, h, _)| *s == kb.stamp() && *l == index.language && *h == hearer)
        {
            return lex.clone();
        }
        let lex = Arc::new(Lexicon::build(kb, index, hearer));
        if cache.len() >= CACHE_SIZE {
            cache.remove(0);
        }
        cache.push((kb.stamp(), index.language.clone(), hearer, lex.clone()));
        lex
    }

    /// The hearer of a request: an individual of the speaker's beliefs.
    fn hearer(kb: &Snapshot, options: &Options) -> Result<Option<TermId>, UnderstandError> {
        let Some(name) = options.hearer.as_deref() else {
            return Ok(None);
        };
        match kb.find(name).filter(|id| kb.is_individual(*id)) {
            Some(id) => Ok(Some(id)),
            None => Err(UnderstandError::Invalid(format!(
                "hearer: `{name}` is not an individual of the speaker's beliefs"
            ))),
        }
    }

    /// A turn of a dialogue on the speaker's beliefs, with its vocabulary.
    fn turn<'a, R>(
        &self,
        engine: &'a RegEngine,
        kb: &'a Arc<Snapshot>,
        options: &Options,
        f: impl FnOnce(&clarify::Turn<'_>, &Lexicon) -> Result<R, UnderstandError>,
    ) -> Result<R, UnderstandError> {
        let hearer = Interpreter::hearer(kb, options)?;
        let language = options.language.as_deref().unwrap_or_else(|| kb.language());
        let index = engine.index(kb, language);
        let lex = self.lexicon(kb, &index, hearer);
        let template = clarify::Template::of(options);
        let turn = clarify::Turn {
            engine,
            kb,
            index: &index,
            template: &template,
        };
        f(&turn, &lex)
    }

    /// Interprets a description in the beliefs of its speaker (`kb`).
    pub fn interpret(
        &self,
        engine: &RegEngine,
        kb: &Arc<Snapshot>,
        req: &InterpretRequest,
    ) -> Result<Interpretation, UnderstandError> {
        self.turn(engine, kb, &req.options, |turn, lex| {
            let heard = decide::Heard::read(kb, lex, &req.description, "triples")?;
            Ok(turn.first(lex, &heard))
        })
    }

    /// A description in words the speaker gave of `target`, read in its beliefs as
    /// [`Interpreter::interpret`] reads it, as what it said of `target` (for its habits,
    /// [`crate::Agent::learn`]). An error when the words cannot designate `target`.
    pub fn heard(
        &self,
        engine: &RegEngine,
        kb: &Arc<Snapshot>,
        target: &str,
        text: &str,
        language: Option<String>,
    ) -> Result<crate::reg::style::Said, UnderstandError> {
        let mut req = InterpretRequest::text(text);
        req.options.language = language;
        // the candidates are enough: no question is asked
        req.options.max_alternatives = 0;
        let reading = self.interpret(engine, kb, &req)?;
        match reading.said_of(kb, target) {
            Some(said) => Ok(said?),
            None => Err(UnderstandError::Invalid(format!(
                "`{text}` cannot designate `{target}`: {}",
                reading.message
            ))),
        }
    }

    /// Interprets a reply to a clarification question, with the dialogue it answers.
    pub fn reply(
        &self,
        engine: &RegEngine,
        kb: &Arc<Snapshot>,
        req: &Reply,
    ) -> Result<Interpretation, UnderstandError> {
        self.turn(engine, kb, &req.options, |turn, lex| {
            turn.reply(lex, &req.context, &req.answer)
        })
    }
}

/// Triples as `[subject, predicate, object]` strings, for JSON.
fn triples_as_text<S: serde::Serializer>(triples: &[Triple], s: S) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeSeq;
    let mut seq = s.serialize_seq(Some(triples.len()))?;
    for t in triples {
        seq.serialize_element(&[t.subject.clone(), t.predicate.clone(), t.object.to_string()])?;
    }
    seq.end()
}

/// The REG request for a clarification expression: the template's options, with this
/// target, context and symbols.
fn clarification_request(
    template: &RegRequest,
    target: &str,
    context: Vec<Triple>,
    symbols: BTreeMap<String, String>,
) -> RegRequest {
    RegRequest {
        target: target.to_string(),
        context,
        symbols,
        ..template.clone()
    }
}
