//! Interpretation in the speaker's perspective: round trips through REG's texts on the
//! bundled corpora (what the realiser says, the interpreter reads), the ordinary variants
//! people say, words it cannot read, nothing and the closest candidates, clarification
//! dialogues that keep their context, triples with variables, gradable adjectives.

use kbreg_core::corpus::gre3d3;
use kbreg_core::reg::{RegAnswer, RegEngine, RegRequest};
use kbreg_core::understand::{
    Answer, Description, InterpretRequest, Interpretation, Interpreter, Outcome, Reply,
};
use kbreg_core::{Snapshot, Triple, World};
use std::path::PathBuf;
use std::sync::Arc;

fn ontologies() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../ontologies"))
}

fn load(files: &[PathBuf]) -> Arc<Snapshot> {
    let w = World::new();
    w.create_agent_from("human", &[], files).unwrap().snapshot()
}

fn load_text(ttl: &str) -> Arc<Snapshot> {
    let w = World::new();
    let a = w.create_agent("human").unwrap();
    a.load(&[ontologies().join("common/tabletop.ttl")]).unwrap();
    a.load_text(ttl, "ttl", "scene.ttl").unwrap();
    a.snapshot()
}

fn apartment() -> Arc<Snapshot> {
    load(&[ontologies().join("apartment")])
}

/// The sorting scene: four red cubes, two with the digit 1.
fn sorting() -> Arc<Snapshot> {
    load(&[
        ontologies().join("common/tabletop.ttl"),
        ontologies().join("sorting"),
    ])
}

fn scalise() -> Arc<Snapshot> {
    let dir = ontologies().join("scalise");
    load(&[dir.join("common_ground.ttl"), dir.join("scene_1.ttl")])
}

struct Ear {
    engine: RegEngine,
    interpreter: Interpreter,
}

impl Ear {
    fn new() -> Ear {
        Ear {
            engine: RegEngine::new(),
            interpreter: Interpreter::new(),
        }
    }

    fn hear(&self, kb: &Arc<Snapshot>, text: &str) -> Interpretation {
        self.interpreter
            .interpret(&self.engine, kb, &InterpretRequest::text(text))
            .unwrap()
    }

    fn reply(&self, kb: &Arc<Snapshot>, before: &Interpretation, answer: Answer) -> Interpretation {
        let reply = Reply::new(before.context.clone(), answer);
        self.interpreter.reply(&self.engine, kb, &reply).unwrap()
    }

    fn refer(&self, kb: &Arc<Snapshot>, req: &RegRequest) -> RegAnswer {
        self.engine.refer(kb, req).unwrap()
    }
}

fn entities(i: &Interpretation) -> Vec<String> {
    let mut v: Vec<String> = i.candidates.iter().map(|c| c.entity.to_string()).collect();
    v.sort();
    v
}

fn sorted(names: &[impl AsRef<str>]) -> Vec<String> {
    let mut v: Vec<String> = names.iter().map(|n| n.as_ref().to_string()).collect();
    v.sort();
    v
}

/// Interprets REG's text for every instance of `class` (with `request` for each target) and
/// returns the targets it does not resolve to exactly, with what it heard.
fn round_trip(
    ear: &Ear,
    kb: &Arc<Snapshot>,
    targets: &[String],
    request: impl Fn(&str) -> RegRequest,
) -> (usize, Vec<String>) {
    let mut referable = 0;
    let mut wrong = Vec::new();
    for t in targets {
        let a = ear.refer(kb, &request(t));
        if !a.success {
            continue;
        }
        referable += 1;
        let heard = ear.hear(kb, &a.expression.text);
        if heard.outcome != Outcome::Resolved || heard.candidates[0].entity != *t.as_str() {
            wrong.push(format!("{t}: {:?} → {}", a.expression.text, heard.report()));
        }
    }
    (referable, wrong)
}

fn instances(kb: &Snapshot, class: &str) -> Vec<String> {
    let c = kb.find(class).unwrap();
    let mut v: Vec<String> = kb
        .instances(c)
        .iter()
        .map(|x| kb.name(*x).to_string())
        .collect();
    v.sort();
    v
}

#[test]
fn every_apartment_text_resolves_to_its_object() {
    let ear = Ear::new();
    let kb = apartment();
    let targets = instances(&kb, "Object");
    let (referable, wrong) = round_trip(&ear, &kb, &targets, |t| RegRequest::new(t));
    assert_eq!(referable, 77);
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn every_referable_kitchen_part_text_resolves_to_it() {
    // SOMA's colours are qualities with regions: "the red door" is read back through them
    let ear = Ear::new();
    let kb = load(&[ontologies().join("kitchen/kitchen.ttl")]);
    let targets: Vec<String> = ["Drawer", "Door", "DesignedHandle"]
        .iter()
        .flat_map(|c| instances(&kb, c))
        .collect();
    let (referable, wrong) = round_trip(&ear, &kb, &targets, |t| RegRequest::new(t));
    assert_eq!(referable, 18);
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
    let door = ear.hear(&kb, "the red door");
    assert_eq!(entities(&door), ["wall_cabinet_2_door"]);
    let said: Vec<String> = door.understood.iter().map(|t| t.to_string()).collect();
    assert!(
        said.iter().any(|t| t.contains("hasColor"))
            && said.iter().any(|t| t.contains("hasRegion red")),
        "{said:?}"
    );
}

#[test]
fn every_gre3d3_target_text_resolves_to_its_target() {
    let ear = Ear::new();
    let dir = ontologies().join("gre3d3");
    let targets = gre3d3::read_targets(&dir.join("targets.json")).unwrap();
    assert_eq!(targets.len(), 20);
    let mut referable = 0;
    for e in &targets {
        let kb = load(&[dir.join(&e.file)]);
        let (n, wrong) = round_trip(&ear, &kb, std::slice::from_ref(&e.target), gre3d3::request);
        referable += n;
        assert!(wrong.is_empty(), "scene {}: {}", e.scene, wrong.join("\n"));
    }
    assert_eq!(referable, 20);
}

#[test]
fn every_referable_li_scalise_cube_and_the_partial_expressions_of_the_others() {
    let ear = Ear::new();
    let kb = scalise();
    let cubes = instances(&kb, "Cube");
    let (referable, wrong) = round_trip(&ear, &kb, &cubes, |t| RegRequest::new(t));
    assert_eq!(referable, 10);
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
    let mut unreferable = 0;
    for c in &cubes {
        let a = ear.refer(&kb, &RegRequest::new(c.as_str()));
        if a.success {
            continue;
        }
        unreferable += 1;
        let heard = ear.hear(&kb, &a.expression.text);
        assert!(heard.indefinite, "{}: {:?}", c, a.expression.text);
        let mut expected = sorted(&a.expression.distractors);
        expected.push(c.clone());
        expected.sort();
        assert_eq!(heard.outcome, Outcome::Ambiguous, "{c}");
        assert_eq!(entities(&heard), expected, "{c}: {:?}", a.expression.text);
    }
    assert_eq!(unreferable, 5);
}

#[test]
fn ordinary_variants_read_as_the_realiser_s_words() {
    let ear = Ear::new();
    let kb = apartment();
    for (text, expected) in [
        ("the big book", "room_B_book_10"),
        ("the large book", "room_B_book_10"),
        (
            "the book that is to the left of the orange one",
            "room_B_book_1",
        ),
        ("the book which is left of the orange book", "room_B_book_1"),
        ("the book on the left of the orange book", "room_B_book_1"),
        ("the cup on the table in the bedroom", "room_B_cup_0"),
        (
            "the cup that's on top of the table in the bedroom",
            "room_B_cup_0",
        ),
        ("the tv on the shelf to the left of the drawer", "TV_O_0"),
        ("The TV, on top of the shelf left of the drawer", "TV_O_0"),
        ("the ball in office", "ball_O_0"),
        ("the box that contains the book", "box_l_4"),
        ("the box containing the book", "box_l_4"),
        ("the shelf to the left of the other shelf", "room_B_shelf_3"),
        ("the gray book", "room_B_book_9"),
        ("the book that is grey", "room_B_book_9"),
        ("the cup in the office, to the left of the TV", "cup_O_5"),
    ] {
        let heard = ear.hear(&kb, text);
        assert_eq!(
            (heard.outcome, entities(&heard)),
            (Outcome::Resolved, vec![expected.to_string()]),
            "{text}: {}",
            heard.report()
        );
    }
}

#[test]
fn words_it_cannot_read_are_reported_never_guessed() {
    let ear = Ear::new();
    let kb = apartment();
    let heard = ear.hear(&kb, "the squishy couch");
    assert_eq!(heard.outcome, Outcome::Resolved);
    assert_eq!(heard.unread.len(), 1);
    assert_eq!(heard.unread[0].word, "squishy");
    assert_eq!(heard.unread[0].offset, 4);
    assert!(heard.unread[0].unknown);
    assert!(
        heard.message.contains("not read: “squishy”"),
        "{}",
        heard.message
    );
    // a known word where the grammar cannot take it
    let heard = ear.hear(&kb, "the couch blue");
    assert_eq!(heard.unread.len(), 1, "{}", heard.report());
    assert!(!heard.unread[0].unknown);
    // nothing but unknown words: nothing is read, nothing is chosen
    let heard = ear.hear(&kb, "gimme that thingamajig");
    assert!(heard.unread.iter().any(|u| u.word == "gimme"));
    assert_ne!(heard.outcome, Outcome::Resolved, "{}", heard.report());
}

#[test]
fn nothing_says_which_part_matched_nothing_and_the_closest_candidates() {
    let ear = Ear::new();
    let kb = apartment();
    let heard = ear.hear(&kb, "the purple couch");
    assert_eq!(heard.outcome, Outcome::Nothing);
    assert_eq!(heard.unmatched, ["purple"]);
    assert_eq!(heard.closest, ["couch_l_0"]);
    let heard = ear.hear(&kb, "the fan in the bedroom");
    assert_eq!(heard.outcome, Outcome::Nothing);
    // the most precise part: the fan is in something, not in the bedroom
    assert_eq!(heard.unmatched, ["bedroom"]);
    assert_eq!(heard.closest, ["fan_O_0"]);
    assert!(heard.message.contains("“bedroom”"), "{}", heard.message);
}

#[test]
fn a_clarification_dialogue_keeps_its_context_until_one_entity_remains() {
    let ear = Ear::new();
    let kb = sorting();
    // the sorting scene: four red cubes, two with the digit 1
    let heard = ear.hear(&kb, "the red cube");
    assert_eq!(heard.outcome, Outcome::Ambiguous);
    assert_eq!(entities(&heard), ["C11", "C2", "C5", "C8"]);
    assert_eq!(
        heard.question,
        "Do you mean the cube in the red area, the cube with the digit 2, the cube with the \
         digit 1 in the black area or a cube in the black area? Can you point at the one you \
         mean?",
        "{}",
        heard.report()
    );
    // C8 (red, no digit, in the black area) cannot be told from C11 (red, digit 1, black
    // area) without a negation: its expression is the partial one, hence the gesture
    let c8 = heard.candidates.iter().find(|c| c.entity == "C8").unwrap();
    assert!(!c8.expression.as_ref().unwrap().success);
    // every listed expression tells its candidate from the others in the speaker's beliefs
    for c in &heard.candidates {
        let e = c.expression.as_ref().expect("an expression per candidate");
        assert!(
            !e.expression.text.contains("red cube"),
            "the context (red) is not said again: {}",
            e.expression.text
        );
    }
    assert_eq!(heard.context.turn, 1);
    // turn 2: "the one with the digit 1" leaves two
    let second = ear.reply(&kb, &heard, Answer::Text("the one with the digit 1".into()));
    assert_eq!(second.outcome, Outcome::Ambiguous, "{}", second.report());
    assert_eq!(entities(&second), ["C11", "C2"]);
    assert_eq!(second.context.turn, 2);
    assert_eq!(
        second.question,
        "Do you mean the cube in the black area or the cube in the red area?"
    );
    // turn 3: "the one in the red area" leaves C2
    let third = ear.reply(&kb, &second, Answer::Text("the one in the red area".into()));
    assert_eq!(third.outcome, Outcome::Resolved, "{}", third.report());
    assert_eq!(entities(&third), ["C2"]);
    // an ordinal names a candidate of the question's order; a gesture names an entity
    let first = ear.reply(&kb, &second, Answer::Text("the first one".into()));
    assert_eq!(entities(&first), [second.candidates[0].entity.to_string()]);
    let last = ear.reply(&kb, &second, Answer::Text("the last".into()));
    assert_eq!(entities(&last), [second.candidates[1].entity.to_string()]);
    let pointed = ear.reply(&kb, &second, Answer::Entity("C11".into()));
    assert_eq!(entities(&pointed), ["C11"]);
    // a reply no candidate fits keeps the dialogue for another try
    let none = ear.reply(&kb, &second, Answer::Text("the yellow one".into()));
    assert_eq!(none.outcome, Outcome::Nothing);
    assert_eq!(sorted(&none.context.candidates), ["C11", "C2"]);
    let elsewhere = ear.reply(&kb, &second, Answer::Entity("C4".into()));
    assert_eq!(elsewhere.outcome, Outcome::Nothing);
}

#[test]
fn a_stale_or_forged_context_is_a_clear_error() {
    let ear = Ear::new();
    let kb = apartment();
    let heard = ear.hear(&kb, "the yellow book");
    let mut context = heard.context.clone();
    context.candidates = vec!["room_B_book_6".into(), "no_such_book".into()];
    let reply = Reply::new(context, Answer::Text("the first".into()));
    let err = ear.interpreter.reply(&ear.engine, &kb, &reply).unwrap_err();
    assert_eq!(
        err.to_string(),
        "context.candidates[1]: unknown individual `no_such_book`"
    );
    let empty = Reply::new(Default::default(), Answer::Text("the first".into()));
    assert!(ear.interpreter.reply(&ear.engine, &kb, &empty).is_err());
    let long = "the ".repeat(100);
    assert!(
        ear.interpreter
            .interpret(&ear.engine, &kb, &InterpretRequest::text(long))
            .is_err()
    );
    assert!(
        ear.interpreter
            .interpret(&ear.engine, &kb, &InterpretRequest::text(" , "))
            .is_err()
    );
}

#[test]
fn triples_with_variables_are_read_as_reg_returns_them() {
    let ear = Ear::new();
    let kb = apartment();
    let a = ear.refer(&kb, &RegRequest::new("room_B_book_1"));
    let triples: Vec<Triple> = a
        .expression
        .triples
        .iter()
        .map(|t| {
            Triple::new(
                t.pattern[0].as_str(),
                t.pattern[1].as_str(),
                t.pattern[2].as_str(),
            )
        })
        .collect();
    let heard = ear
        .interpreter
        .interpret(
            &ear.engine,
            &kb,
            &InterpretRequest::new(Description::Triples(triples)),
        )
        .unwrap();
    assert_eq!(entities(&heard), ["room_B_book_1"]);
    let bad = vec![
        Triple::new("?0", "isA", "Book"),
        Triple::new("?0", "hasColour", "red"),
    ];
    let err = ear
        .interpreter
        .interpret(
            &ear.engine,
            &kb,
            &InterpretRequest::new(Description::Triples(bad)),
        )
        .unwrap_err();
    assert_eq!(
        err.to_string(),
        "triples[1].predicate: unknown property `hasColour`"
    );
}

#[test]
fn the_small_apple_is_the_smallest_the_speaker_sees() {
    let ear = Ear::new();
    let scene = |apples: &[(&str, f64)]| {
        let mut ttl = String::from(
            "@prefix : <http://kbreg.org/onto#> .\n\
             @prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .\n\
             :Apple rdfs:label \"apple\"@en .\n",
        );
        for (a, d) in apples {
            ttl.push_str(&format!(":{a} a :Apple ; :hasDiameter {d:.1} .\n"));
        }
        load_text(&ttl)
    };
    let robot = scene(&[("a1", 4.0), ("a2", 6.0), ("a3", 9.0)]);
    // the human does not see a1 (a closed compartment on their side)
    let human = scene(&[("a2", 6.0), ("a3", 9.0)]);
    assert_eq!(entities(&ear.hear(&robot, "the small apple")), ["a1"]);
    assert_eq!(entities(&ear.hear(&human, "the small apple")), ["a2"]);
    assert_eq!(entities(&ear.hear(&human, "the biggest apple")), ["a3"]);
    // REG says the literal through the property's words, and reads it back
    let a = ear.refer(&human, &RegRequest::new("a2"));
    assert_eq!(a.expression.text, "the apple with a diameter of 6.0");
    assert_eq!(entities(&ear.hear(&human, &a.expression.text)), ["a2"]);
}

#[test]
fn not_takes_away_what_it_denies() {
    let ear = Ear::new();
    let kb = sorting();
    // four red cubes; C2 is the one in the red area
    let heard = ear.hear(&kb, "the red cube that is not in the red area");
    assert_eq!(entities(&heard), ["C11", "C5", "C8"]);
    let heard = ear.hear(&kb, "the red cube not in the black area");
    assert_eq!(entities(&heard), ["C2", "C5"]);
    let heard = ear.hear(&kb, "the cube in the white area that isn't red or blue");
    assert!(
        !entities(&heard).contains(&"C5".to_string()),
        "{}",
        heard.report()
    );
    // the "not" said of the area would change nothing: it is the cube's
    let heard = ear.hear(&kb, "the cube in the red area that is not green");
    assert_eq!(entities(&heard), ["C10", "C2", "C3"]);
    // what is denied is no triple of the description
    assert!(heard.understood.iter().all(|t| t.predicate != "hasColor"));
}

#[test]
fn words_left_unread_ask_for_a_confirmation_that_yes_or_no_answers() {
    let ear = Ear::new();
    let kb = apartment();
    // "blue" says something of the couch, and no parse could take it: ask, do not act
    let heard = ear.hear(&kb, "the couch blue");
    assert_eq!(heard.outcome, Outcome::Ambiguous, "{}", heard.report());
    assert_eq!(heard.candidates.len(), 1);
    assert!(
        heard.question.starts_with("Do you mean "),
        "{}",
        heard.question
    );
    assert!(heard.message.contains("“blue”"), "{}", heard.message);
    let yes = ear.reply(&kb, &heard, Answer::Text("Yes.".into()));
    assert_eq!(yes.outcome, Outcome::Resolved, "{}", yes.report());
    assert_eq!(entities(&yes), entities(&heard));
    let no = ear.reply(&kb, &heard, Answer::Text("no".into()));
    assert_eq!(no.outcome, Outcome::Nothing, "{}", no.report());
    // a word only the frame holds is no part of the description: "pick up" is not read
    let heard = ear.hear(&kb, "Please pick up the couch.");
    assert_eq!(heard.outcome, Outcome::Resolved, "{}", heard.report());
}

#[test]
fn yes_with_several_candidates_reads_the_words_after_it() {
    let ear = Ear::new();
    let kb = sorting();
    let heard = ear.hear(&kb, "the red cube");
    assert_eq!(heard.outcome, Outcome::Ambiguous);
    // "yes" alone picks none of four
    let yes = ear.reply(&kb, &heard, Answer::Text("yes".into()));
    assert_ne!(yes.outcome, Outcome::Resolved, "{}", yes.report());
    let no = ear.reply(
        &kb,
        &heard,
        Answer::Text("no, the one in the red area".into()),
    );
    assert_eq!(no.outcome, Outcome::Resolved, "{}", no.report());
    assert_eq!(entities(&no), ["C2"]);
}
