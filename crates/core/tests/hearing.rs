//! How people talk: the persons of a conversation ("you" the hearer, "me" the speaker), and
//! the understanding benchmark's corpora as they load (each utterance's scene and target).

use kbreg_core::corpus::hearing::{self, Split, Tally, Verdict};
use kbreg_core::reg::RegEngine;
use kbreg_core::understand::{
    InterpretRequest, Interpretation, Interpreter, Outcome, UnderstandError,
};
use kbreg_core::{Snapshot, World};
use std::path::PathBuf;
use std::sync::Arc;

fn root() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// Two cubes, one next to the speaker (the agent `ann`'s own individual), one next to `bob`.
fn table() -> Arc<Snapshot> {
    let w = World::new();
    let a = w.create_agent("ann").unwrap();
    a.load_text(
        r#"@prefix : <http://kbreg.org/onto#> .
           @prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .
           :Cube rdfs:label "cube"@en .  :Person rdfs:label "person"@en .
           :isNextTo rdfs:label "next to"@en .
           :ann a :Person .  :bob a :Person .
           :c1 a :Cube ; :isNextTo :bob .  :c2 a :Cube ; :isNextTo :ann ."#,
        "ttl",
        "table.ttl",
    )
    .unwrap();
    a.snapshot()
}

fn hear(
    kb: &Arc<Snapshot>,
    text: &str,
    hearer: Option<&str>,
) -> Result<Interpretation, UnderstandError> {
    let mut req = InterpretRequest::text(text);
    req.options.hearer = hearer.map(str::to_string);
    Interpreter::new().interpret(&RegEngine::new(), kb, &req)
}

#[test]
fn you_is_the_hearer_and_me_the_speaker() {
    let kb = table();
    let near_you = hear(&kb, "the cube next to you", Some("bob")).unwrap();
    assert_eq!(near_you.outcome, Outcome::Resolved, "{}", near_you.message);
    assert_eq!(near_you.candidates[0].entity, "c1");
    let near_me = hear(&kb, "the cube next to me", Some("bob")).unwrap();
    assert_eq!(near_me.candidates[0].entity, "c2", "{}", near_me.message);
    assert_eq!(near_me.outcome, Outcome::Resolved);
    // nobody is "you" without a hearer: the word is not read, and nothing is guessed
    let nobody = hear(&kb, "the cube next to you", None).unwrap();
    assert_ne!(nobody.outcome, Outcome::Resolved, "{}", nobody.message);
    assert!(
        nobody.unread.iter().any(|u| u.word == "you"),
        "{:?}",
        nobody.unread
    );
}

#[test]
fn an_unknown_hearer_is_a_clear_error() {
    let kb = table();
    match hear(&kb, "the cube next to you", Some("carol")) {
        Err(UnderstandError::Invalid(m)) => assert!(m.contains("hearer: `carol`"), "{m}"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_corpora_load_with_their_targets_and_splits() {
    let gold = root().join("corpora/gre3d3/gre3d3_gold.jsonl");
    let g = hearing::gre3d3(&root().join("ontologies/gre3d3"), &gold).unwrap();
    assert_eq!(g.utterances.len(), 630);
    let t = hearing::tuna(
        &root().join("ontologies/tuna"),
        &root().join("corpora/tuna/tuna_singular.jsonl"),
    )
    .unwrap();
    assert_eq!(t.utterances.len(), 780);
    let s = hearing::scalise(
        &root().join("ontologies/scalise/configurations"),
        &root().join("corpora/scalise2018"),
    )
    .unwrap();
    assert_eq!(s.utterances.len(), 1400);
    assert_eq!(s.scenes.len(), 14);
    for c in [&g, &t, &s] {
        // every speaker's utterances are in one split, and both splits are used
        let mut split_of = std::collections::BTreeMap::new();
        for u in &c.utterances {
            assert_eq!(
                *split_of.entry(&u.speaker).or_insert(u.split),
                u.split,
                "{}",
                u.id
            );
        }
        for split in [Split::Development, Split::HeldOut] {
            let n = c.utterances.iter().filter(|u| u.split == split).count();
            assert!(n * 4 > c.utterances.len(), "{} {split:?}: {n}", c.name);
        }
        // every target is in its scene
        for scene in c.scenes.iter().step_by(37) {
            let w = World::new();
            let kb = w
                .create_agent_from(&scene.agent, &[], &scene.files)
                .unwrap()
                .snapshot();
            let i = c.scenes.iter().position(|x| x == scene).unwrap();
            for u in c.utterances.iter().filter(|u| u.scene == i) {
                kb.require(&u.target).unwrap();
            }
            if let Some(h) = &scene.hearer {
                kb.require(h).unwrap();
            }
        }
    }
}

#[test]
fn a_tally_counts_each_verdict() {
    let heard = [
        Verdict::Correct,
        Verdict::Wrong,
        Verdict::Correct,
        Verdict::Nothing,
    ]
    .into_iter()
    .enumerate()
    .map(|(i, verdict)| hearing::Heard {
        utterance: i,
        verdict,
        micros: i as f64,
        message: String::new(),
    })
    .collect::<Vec<_>>();
    let t = Tally::of(&heard);
    assert_eq!(
        (t.n, t.correct, t.wrong, t.ambiguous, t.nothing),
        (4, 2, 1, 0, 1)
    );
    assert_eq!(t.percent(t.correct), 50.0);
    assert_eq!(t.p50_us, 2.0);
}

/// A GRE3D3-like scene: a small and a large green cube, a red ball on the large one.
fn scene() -> Arc<Snapshot> {
    let w = World::new();
    let a = w.create_agent("participant").unwrap();
    a.load_text(
        r#"@prefix : <http://kbreg.org/onto#> .
           @prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .
           :Cube rdfs:label "cube"@en .  :Ball rdfs:label "ball"@en .
           :Direction rdfs:label "direction"@en .
           :isOnTopOf rdfs:label "on top of"@en .  :isFacing rdfs:label "facing"@en .
           :green rdfs:label "green"@en .  :red rdfs:label "red"@en .
           :small rdfs:label "small"@en .  :large rdfs:label "large"@en .
           :right a :Direction ; rdfs:label "right"@en .
           :c1 a :Cube ; :hasColor :green ; :hasSize :small ; :isFacing :right .
           :c2 a :Cube ; :hasColor :green ; :hasSize :large ; :isFacing :right .
           :b1 a :Ball ; :hasColor :red ; :isOnTopOf :c2 ."#,
        "ttl",
        "scene.ttl",
    )
    .unwrap();
    a.snapshot()
}

fn resolves(kb: &Arc<Snapshot>, text: &str, to: &str) {
    let i = hear(kb, text, None).unwrap();
    assert_eq!(i.outcome, Outcome::Resolved, "{text}: {}", i.message);
    assert_eq!(i.candidates[0].entity, to, "{text}");
}

#[test]
fn words_people_use_for_the_labels() {
    let kb = scene();
    // synonyms of the lexical resource, outlines of solids, comparatives and superlatives
    resolves(&kb, "the sphere", "b1");
    resolves(&kb, "red circle", "b1");
    resolves(&kb, "the smaller green block", "c1");
    resolves(&kb, "biggest green box", "c2");
    resolves(&kb, "the little square", "c1");
    // misspellings one edit away, words run together
    resolves(&kb, "the smal green cueb", "c1");
    resolves(&kb, "the sphre ontop of the large cube", "b1");
}

#[test]
fn instructions_are_read_for_the_object_of_their_verb() {
    let kb = scene();
    resolves(&kb, "Pick up the small green cube.", "c1");
    resolves(
        &kb,
        "Look at the large cube. Could you please grab the red ball?",
        "b1",
    );
    let i = hear(&kb, "Look at the large cube. Please take the ball", None).unwrap();
    assert!(i.unread.iter().any(|u| u.word == "large"), "{:?}", i.unread);
}

#[test]
fn a_head_noun_not_understood_never_resolves() {
    let kb = scene();
    // "handle" is a noun the speaker's vocabulary does not have: the phrase is not the ball
    let i = hear(&kb, "the red handle", None).unwrap();
    assert_eq!(i.outcome, Outcome::Nothing, "{}", i.message);
    assert_eq!(i.unmatched, ["handle"]);
    assert_eq!(i.closest, ["b1"]);
}

#[test]
fn a_value_is_never_what_is_meant() {
    let kb = scene();
    // "right" names the direction the cubes face: not a thing one would pick
    let i = hear(&kb, "the right", None).unwrap();
    assert_ne!(i.outcome, Outcome::Resolved, "{}", i.message);
    let i = hear(&kb, "green", None).unwrap();
    assert_eq!(i.outcome, Outcome::Ambiguous, "{}", i.message);
}

/// A posed table between the speaker (`participant`, looking along +x: its left is +y) and
/// the hearer (`partner`, facing it): two green cubes left and right, a red one near the
/// speaker, a blue one near the hearer.
fn posed_table() -> Arc<Snapshot> {
    let cube = |name: &str, colour: &str, x: f64, y: f64| {
        format!(
            ":{name} a :Cube ; :hasColor :{colour} ;
               soma:hasLocalization [ a soma:Localization ; soma:hasSpaceRegion :{name}_pose ] ;
               soma:hasShape [ a soma:Shape ; dul:hasRegion [ a soma:BoxShape ;
                 soma:hasDepth 0.05 ; soma:hasWidth 0.05 ; soma:hasHeight 0.05 ] ] .
             :{name}_pose a soma:6DPose ; knowrob:translation \"{x} {y} 0.775\" ;
               knowrob:quaternion \"0 0 0 1\" .\n"
        )
    };
    let person = |name: &str, x: f64, q: &str| {
        format!(
            ":{name} a :Person ;
               soma:hasLocalization [ a soma:Localization ; soma:hasSpaceRegion :{name}_pose ] .
             :{name}_pose a soma:6DPose ; knowrob:translation \"{x} 0 1.2\" ;
               knowrob:quaternion \"{q}\" .\n"
        )
    };
    let mut ttl = String::from(
        r#"@prefix : <http://kbreg.org/onto#> .
           @prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .
           @prefix soma: <http://www.ease-crc.org/ont/SOMA.owl#> .
           @prefix dul: <http://www.ontologydesignpatterns.org/ont/dul/DUL.owl#> .
           @prefix knowrob: <http://knowrob.org/kb/knowrob.owl#> .
           :Cube rdfs:label "cube"@en .  :Person rdfs:label "person"@en .
           :hasColor a <http://www.w3.org/2002/07/owl#ObjectProperty> .
           :green rdfs:label "green"@en .  :red rdfs:label "red"@en .
           :blue rdfs:label "blue"@en .
        "#,
    );
    ttl += &person("participant", 0.0, "0 0 0 1");
    ttl += &person("partner", 1.6, "0 0 1 0");
    ttl += &cube("c1", "green", 0.9, 0.3);
    ttl += &cube("c2", "green", 0.8, -0.3);
    ttl += &cube("c3", "red", 0.4, 0.0);
    ttl += &cube("c4", "blue", 1.2, 0.0);
    let w = World::new();
    let a = w.create_agent("participant").unwrap();
    a.load_text(&ttl, "ttl", "table.ttl").unwrap();
    a.snapshot()
}

/// `text`, said with no hearer, resolves to `to`.
fn resolves_alone(kb: &Arc<Snapshot>, text: &str, to: &str) {
    let i = hear(kb, text, None).unwrap();
    assert_eq!(i.outcome, Outcome::Resolved, "{text}: {}", i.message);
    assert_eq!(i.candidates[0].entity, to, "{text}");
}

fn resolves_for(kb: &Arc<Snapshot>, text: &str, hearer: &str, to: &str) {
    let i = hear(kb, text, Some(hearer)).unwrap();
    assert_eq!(i.outcome, Outcome::Resolved, "{text}: {}", i.message);
    assert_eq!(i.candidates[0].entity, to, "{text}");
}

#[test]
fn superlatives_and_sides_are_read_on_the_geometry() {
    let kb = posed_table();
    // without a hearer: among the candidates the other words leave, in the speaker's
    // viewpoint
    resolves_alone(&kb, "the leftmost green cube", "c1");
    resolves_alone(&kb, "the rightmost green cube", "c2");
    resolves_alone(&kb, "the left green cube", "c1");
    resolves_alone(&kb, "the green cube on the right", "c2");
    resolves_alone(&kb, "the closest cube", "c3");
    // "you" is the hearer, "me" the speaker
    resolves_for(&kb, "the cube closest to you", "partner", "c4");
    resolves_for(&kb, "the cube closest to me", "partner", "c3");
    resolves_for(&kb, "Pick up the block nearest to you.", "partner", "c4");
    // the perspective the words name, for all the spatial words of the utterance
    resolves_for(&kb, "the green cube on your left", "partner", "c2");
    resolves_for(&kb, "the green cube on my left", "partner", "c1");
    resolves_for(
        &kb,
        "From your point of view, pick up the leftmost green cube",
        "partner",
        "c2",
    );
    resolves_for(
        &kb,
        "from my point of view the leftmost green cube",
        "partner",
        "c1",
    );
    // the answer says whose perspective it took
    let i = hear(&kb, "the green cube on your left", Some("partner")).unwrap();
    assert!(
        i.message.contains("read from partner's place"),
        "{}",
        i.message
    );
    // words that name no perspective, where the hearer (facing the speaker) and the
    // speaker see different things: a question, naming both
    let asks = |text: &str, between: [&str; 2]| {
        let i = hear(&kb, text, Some("partner")).unwrap();
        assert_eq!(i.outcome, Outcome::Ambiguous, "{text}: {}", i.message);
        let mut names: Vec<&str> = i.candidates.iter().map(|c| c.entity.as_str()).collect();
        names.sort_unstable();
        assert_eq!(names, between, "{text}");
        assert!(i.message.contains("disagree"), "{}", i.message);
    };
    asks("the leftmost green cube", ["c1", "c2"]);
    asks("the cube on the left", ["c1", "c2"]);
    asks("the closest cube", ["c3", "c4"]);
    asks("the second closest cube", ["c1", "c2"]);
    // without a hearer, "you" names nobody: nothing is resolved
    let i = hear(&kb, "the cube closest to you", None).unwrap();
    assert_eq!(i.outcome, Outcome::Nothing, "{}", i.message);
    assert!(i.message.contains("no hearer"), "{}", i.message);
    // "from you" alone is no superlative: "furthest from you" is one
    resolves_for(&kb, "the cube furthest from you", "partner", "c3");
    // a noun the speaker's vocabulary lacks, after a superlative of two words, is no cube
    let i = hear(&kb, "the right most bottle", Some("partner")).unwrap();
    assert_eq!(i.outcome, Outcome::Nothing, "{}", i.message);
    // a tie is a question
    let i = hear(&kb, "the second cube from the left", Some("partner")).unwrap();
    assert_eq!(i.outcome, Outcome::Ambiguous, "{}", i.message);
}

/// Forms that stand for another word are read as it: a superlative in two words, "left
/// hand side", a reflexive pronoun.
#[test]
fn split_superlatives_hand_sides_and_reflexives_are_read() {
    let kb = posed_table();
    resolves_alone(&kb, "the left most green cube", "c1");
    resolves_alone(&kb, "the right most green cube", "c2");
    resolves_alone(&kb, "the green cube on the right hand side", "c2");
    resolves_alone(&kb, "the left-hand green cube", "c1");
    resolves_for(&kb, "the cube closest to yourself", "partner", "c4");
    resolves_for(&kb, "the cube furthest from yourself", "partner", "c3");
    resolves_for(&kb, "the cube closest to myself", "partner", "c3");
    resolves_for(&kb, "pick the closest cube to you", "partner", "c4");
    resolves_for(
        &kb,
        "the farthest green cube from yourself",
        "partner",
        "c2",
    );
}

#[test]
fn a_superlative_picks_among_what_the_side_words_leave() {
    let kb = posed_table();
    // c3 is the leftmost of the near ones, c1 the leftmost of all (the speaker's viewpoint)
    let i = hear(&kb, "the leftmost cube in the front", None).unwrap();
    assert_eq!(i.outcome, Outcome::Resolved, "{}", i.message);
    assert_eq!(i.candidates[0].entity, "c3");
    let i = hear(&kb, "the leftmost cube", None).unwrap();
    assert_eq!(i.candidates[0].entity, "c1", "{}", i.message);
}

#[test]
fn the_middle_one_and_never_a_pose() {
    let kb = posed_table();
    // among c1, c2 and c3 (the speaker's), c2 is nearest their middle; a tie asks
    let i = hear(&kb, "the cube in the middle", None).unwrap();
    assert_ne!(i.outcome, Outcome::Resolved, "{}", i.message);
    let i = hear(&kb, "the middle green cube", None).unwrap();
    assert_eq!(i.outcome, Outcome::Ambiguous, "{}", i.message);
    // "one" is any class, yet never a pose or a shape
    let i = hear(&kb, "the one", None).unwrap();
    assert_eq!(i.candidates.len(), 5, "{:?}", i.candidates);
    assert!(
        i.candidates
            .iter()
            .all(|c| !c.entity.contains("pose") && !c.entity.starts_with("_:")),
        "{:?}",
        i.candidates
    );
}

#[test]
fn a_reply_in_spatial_words_picks_among_the_candidates() {
    let kb = posed_table();
    let (engine, interpreter) = (RegEngine::new(), Interpreter::new());
    let heard = interpreter
        .interpret(&engine, &kb, &InterpretRequest::text("the green cube"))
        .unwrap();
    assert_eq!(heard.outcome, Outcome::Ambiguous, "{}", heard.message);
    // the speaker's viewpoint (no hearer): c1 is on the left
    for (reply, to) in [("the left one", "c1"), ("the one on the right", "c2")] {
        let r = kbreg_core::understand::Reply::text(heard.context.clone(), reply);
        let i = interpreter.reply(&engine, &kb, &r).unwrap();
        assert_eq!(i.outcome, Outcome::Resolved, "{reply}: {}", i.message);
        assert_eq!(i.candidates[0].entity, to, "{reply}");
    }
}

#[test]
fn a_colour_no_one_has_is_no_referent_either() {
    let w = World::new();
    let a = w.create_agent("ann").unwrap();
    a.load_text(
        r#"@prefix : <http://kbreg.org/onto#> .
           @prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .
           :Cube rdfs:label "cube"@en .  :Color rdfs:label "colour"@en .
           :red a :Color ; rdfs:label "red"@en .  :purple a :Color ; rdfs:label "purple"@en .
           :c1 a :Cube ; :hasColor :red .  :c2 a :Cube ; :hasColor :red ."#,
        "ttl",
        "scene.ttl",
    )
    .unwrap();
    let kb = a.snapshot();
    // nothing read: every thing is a candidate, but not the colours
    let i = hear(&kb, "hmm", None).unwrap();
    let names: Vec<&str> = i.candidates.iter().map(|c| c.entity.as_str()).collect();
    assert_eq!(names, ["c1", "c2"], "{}", i.message);
}
