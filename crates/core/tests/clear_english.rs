//! Clear English: the apartment's texts before and after the grammar (the same triples, other
//! words), and no text REG gives on the bundled corpora — partial expressions and names
//! included — has the defects the grammar removed: a named room without its article ("the ball in
//! office"), an acronym's case lost ("the tv"), "at left of", a literal value read raw ("the
//! cube left most 4"), a landmark with the target's noun and nothing else where people say
//! "the other shelf", a raw class name.

use kbreg_core::corpus::gre3d3;
use kbreg_core::reg::{RegAnswer, RegEngine, RegRequest};
use kbreg_core::{Snapshot, World};
use std::path::PathBuf;
use std::sync::Arc;

/// The apartment's 77 objects: REG's text before the grammar (main at 7e55e8e)
/// and now. The triples are the same (REG's choice did not change); only the words did.
const APARTMENT_TEXTS: &[(&str, &str, &str)] = &[
    (
        "TV_O_0",
        "the tv on top of the shelf at left of the drawer",
        "the TV on the shelf to the left of the drawer",
    ),
    (
        "TV_O_1",
        "the tv at right of the cup",
        "the TV to the right of the cup",
    ),
    ("ball_O_0", "the ball in office", "the ball in the office"),
    (
        "ball_l_0",
        "the ball in living room",
        "the ball in the living room",
    ),
    (
        "bottle_l_0",
        "the bottle on top of the white table",
        "the bottle on the white table",
    ),
    ("bottle_l_1", "the blue bottle", "the blue bottle"),
    ("box_l_0", "the blue box", "the blue box"),
    ("box_l_1", "the green box", "the green box"),
    (
        "box_l_2",
        "the black box at left of the box",
        "the black box to the left of the other box",
    ),
    (
        "box_l_3",
        "the black box at right of the box",
        "the black box to the right of the other box",
    ),
    (
        "box_l_4",
        "the box containing the book",
        "the box containing the book",
    ),
    (
        "box_l_5",
        "the red box in living room",
        "the red box in the living room",
    ),
    ("can_l_0", "the can", "the can"),
    ("chair_O_0", "the white chair", "the white chair"),
    (
        "chair_O_1",
        "the black chair in office",
        "the black chair in the office",
    ),
    (
        "chair_l_0",
        "the chair in living room",
        "the chair in the living room",
    ),
    (
        "coat_hanger_l_0",
        "the coat hanger in living room",
        "the coat hanger in the living room",
    ),
    ("couch_l_0", "the couch", "the couch"),
    ("cup_O_0", "the cup in the drawer", "the cup in the drawer"),
    (
        "cup_O_2",
        "the cup in the shelf in office",
        "the cup in the shelf in the office",
    ),
    (
        "cup_O_3",
        "the cup at right of the cup in office",
        "the cup to the right of the other cup in the office",
    ),
    (
        "cup_O_4",
        "the cup at left of the cup in office",
        "the cup to the left of the other cup in the office",
    ),
    (
        "cup_O_5",
        "the cup at left of the tv",
        "the cup to the left of the TV",
    ),
    ("drawer_O_0", "the drawer", "the drawer"),
    ("fan_O_0", "the fan", "the fan"),
    (
        "food_container_l_0",
        "the beige container",
        "the beige container",
    ),
    (
        "lamp_O_0",
        "the lamp on top of the black table",
        "the lamp on the black table",
    ),
    ("lamp_O_1", "the yellow lamp", "the yellow lamp"),
    (
        "lamp_O_2",
        "the lamp at right of a cup",
        "the lamp to the right of a cup",
    ),
    ("room_B_bed_0", "the bed", "the bed"),
    (
        "room_B_book_0",
        "the book at left of the book at left of the orange book",
        "the book to the left of the other book to the left of the orange book",
    ),
    (
        "room_B_book_1",
        "the book at left of the orange book",
        "the book to the left of the orange book",
    ),
    ("room_B_book_10", "the large book", "the large book"),
    ("room_B_book_11", "the green book", "the green book"),
    (
        "room_B_book_12",
        "the book at right of the green book",
        "the book to the right of the green book",
    ),
    (
        "room_B_book_13",
        "the black book at right of the purple book",
        "the black book to the right of the purple book",
    ),
    (
        "room_B_book_2",
        "the orange book in bedroom",
        "the orange book in the bedroom",
    ),
    (
        "room_B_book_3",
        "the book at right of the orange book",
        "the book to the right of the orange book",
    ),
    (
        "room_B_book_4",
        "the white book at right of the black book",
        "the white book to the right of the black book",
    ),
    (
        "room_B_book_5",
        "the book at left of the yellow book",
        "the book to the left of the yellow book",
    ),
    ("room_B_book_6", "the yellow book", "the yellow book"),
    (
        "room_B_book_7",
        "the book at right of the yellow book",
        "the book to the right of the yellow book",
    ),
    ("room_B_book_8", "the blue book", "the blue book"),
    ("room_B_book_9", "the grey book", "the grey book"),
    ("room_B_box_0", "the wooden box", "the wooden box"),
    ("room_B_box_1", "the white box", "the white box"),
    (
        "room_B_box_2",
        "the red box in bedroom",
        "the red box in the bedroom",
    ),
    (
        "room_B_chair_0",
        "the chair in front of the table in bedroom",
        "the chair in front of the table in the bedroom",
    ),
    (
        "room_B_chair_1",
        "the chair at right of the shelf",
        "the chair to the right of the shelf",
    ),
    (
        "room_B_chair_2",
        "the red chair in bedroom",
        "the red chair in the bedroom",
    ),
    (
        "room_B_coat_hanger_0",
        "the coat hanger in bedroom",
        "the coat hanger in the bedroom",
    ),
    ("room_B_cube_0", "the blue cube", "the blue cube"),
    ("room_B_cube_1", "the red cube", "the red cube"),
    (
        "room_B_cup_0",
        "the cup on top of the table in bedroom",
        "the cup on the table in the bedroom",
    ),
    (
        "room_B_cup_1",
        "the cup on top of the shelf in bedroom",
        "the cup on the shelf in the bedroom",
    ),
    (
        "room_B_cup_2",
        "the cup at left of the green cup in bedroom",
        "the cup to the left of the green cup in the bedroom",
    ),
    (
        "room_B_cup_3",
        "the green cup at right of the cup in bedroom",
        "the green cup to the right of the other cup in the bedroom",
    ),
    (
        "room_B_cup_4",
        "the cup at left of the wooden cup",
        "the cup to the left of the wooden cup",
    ),
    ("room_B_cup_5", "the wooden cup", "the wooden cup"),
    (
        "room_B_cup_6",
        "the cup at right of the box",
        "the cup to the right of the box",
    ),
    (
        "room_B_lamp_0",
        "the white lamp in bedroom",
        "the white lamp in the bedroom",
    ),
    ("room_B_lamp_1", "the black lamp", "the black lamp"),
    ("room_B_shelf_0", "the red shelf", "the red shelf"),
    (
        "room_B_shelf_1",
        "the shelf at left of the coat hanger",
        "the shelf to the left of the coat hanger",
    ),
    ("room_B_shelf_2", "the black shelf", "the black shelf"),
    (
        "room_B_shelf_3",
        "the shelf at left of the shelf",
        "the shelf to the left of the other shelf",
    ),
    (
        "room_B_table_0",
        "the table in bedroom",
        "the table in the bedroom",
    ),
    (
        "room_O_book_0",
        "the book at left of the grey book in office",
        "the book to the left of the grey book in the office",
    ),
    (
        "room_l_book_0",
        "the book in living room",
        "the book in the living room",
    ),
    (
        "shelf_O_0",
        "the shelf at left of the drawer",
        "the shelf to the left of the drawer",
    ),
    (
        "shelf_O_1",
        "the shelf in office",
        "the shelf in the office",
    ),
    (
        "shelf_l_0",
        "the shelf containing a box in living room",
        "the shelf containing a box in the living room",
    ),
    (
        "shelf_l_1",
        "the shelf at right of the couch",
        "the shelf to the right of the couch",
    ),
    (
        "table_O_0",
        "the black table in office",
        "the black table in the office",
    ),
    (
        "table_O_1",
        "the wooden table in office",
        "the wooden table in the office",
    ),
    (
        "table_l_0",
        "the white table in living room",
        "the white table in the living room",
    ),
    (
        "table_l_1",
        "the black table in living room",
        "the black table in the living room",
    ),
];

fn ontologies() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../ontologies"))
}

fn load(files: &[PathBuf]) -> Arc<Snapshot> {
    let w = World::new();
    w.create_agent_from("robot", &[], files).unwrap().snapshot()
}

fn individuals(kb: &Snapshot) -> Vec<String> {
    let mut v: Vec<String> = kb.individuals().map(|x| kb.name(x).to_string()).collect();
    v.sort();
    v
}

/// REG's answer for every individual of a scene (named ones, partial expressions included).
fn every_answer(kb: &Arc<Snapshot>, request: impl Fn(&str) -> RegRequest) -> Vec<RegAnswer> {
    let engine = RegEngine::new();
    individuals(kb)
        .iter()
        .map(|x| engine.refer(kb, &request(x)).unwrap())
        .collect()
}

/// The bundled scenes, each with the texts of every individual.
fn bundled_texts() -> Vec<(String, Vec<RegAnswer>, Arc<Snapshot>)> {
    let o = ontologies();
    let common = o.join("common/tabletop.ttl");
    let mut scenes: Vec<(String, Vec<PathBuf>)> = vec![
        ("apartment".into(), vec![o.join("apartment")]),
        (
            "scalise".into(),
            vec![
                o.join("scalise/common_ground.ttl"),
                o.join("scalise/scene_1.ttl"),
            ],
        ),
        ("sorting".into(), vec![common.clone(), o.join("sorting")]),
    ];
    for e in ["keys", "pens_and_cups", "perception", "reachability"] {
        let file = o.join(format!("examples/{e}.ttl"));
        scenes.push((e.into(), vec![common.clone(), file]));
    }
    let mut out = Vec::new();
    for (name, files) in scenes {
        let kb = load(&files);
        out.push((name, every_answer(&kb, |x| RegRequest::new(x)), kb));
    }
    for e in gre3d3::read_targets(&o.join("gre3d3/targets.json")).unwrap() {
        let kb = load(&[o.join("gre3d3").join(&e.file)]);
        let name = format!("gre3d3 {}", e.file);
        out.push((
            name.clone(),
            every_answer(&kb, |x| RegRequest::new(x)),
            kb.clone(),
        ));
        out.push((
            format!("{name} (costs)"),
            every_answer(&kb, gre3d3::request),
            kb,
        ));
    }
    out
}

/// The defects of a text, among those of the module's doc.
fn defects(kb: &Snapshot, text: &str) -> Vec<String> {
    let mut found = Vec::new();
    let words: Vec<&str> = text.split(' ').collect();
    for phrase in ["at left of", "at right of", "left most", "right most"] {
        if text.contains(phrase) {
            found.push(format!("“{phrase}”"));
        }
    }
    if let Some(i) = words.iter().position(|w| w.ends_with("most"))
        && words.get(i + 1).is_some_and(|w| w.parse::<f64>().is_ok())
    {
        found.push("a rank read raw".into());
    }
    // names that need "the", said without it
    let has_values = |x| {
        kb.entity(x)
            .inc
            .iter()
            .any(|(p, _)| kb.name(*p).starts_with("has"))
    };
    for x in kb.individuals() {
        let Some(label) = kb.label(x) else { continue };
        let common_noun = label.starts_with(|c: char| c.is_lowercase())
            && !["the ", "a ", "an "].iter().any(|d| label.starts_with(d));
        let person = kb
            .types(x)
            .iter()
            .any(|c| ["Agent", "Human", "Robot"].contains(&&*kb.name(*c)));
        if !common_noun || person || has_values(x) {
            continue;
        }
        let n = label.split(' ').count();
        for i in 0..words.len().saturating_sub(n - 1) {
            if words[i..i + n].join(" ") == label && (i == 0 || words[i - 1] != "the") {
                found.push(format!("“{label}” without its article"));
            }
        }
    }
    // acronyms in lower case, raw class names
    for (c, _) in kb.schema().classes() {
        let name = kb.name(c);
        let acronym = name.len() >= 2 && name.chars().all(|ch| ch.is_ascii_uppercase());
        if acronym && words.contains(&name.to_lowercase().as_str()) {
            found.push(format!("“{}” for {name}", name.to_lowercase()));
        }
    }
    for w in &words {
        let camel = w
            .chars()
            .zip(w.chars().skip(1))
            .any(|(a, b)| a.is_lowercase() && b.is_uppercase());
        if camel {
            found.push(format!("the raw name “{w}”"));
        }
    }
    // "the shelf to the left of the shelf": a landmark with its head's noun and nothing else
    let nouns: Vec<String> = kb
        .schema()
        .classes()
        .filter_map(|(c, _)| kb.label(c).map(str::to_lowercase))
        .collect();
    for i in (0..words.len()).filter(|i| nouns.iter().any(|n| n == words[*i])) {
        for j in i + 2..(i + 7).min(words.len().saturating_sub(1)) {
            let phrase_words = words[i + 1..j]
                .iter()
                .all(|w| !["a", "an", "other", "another"].contains(w));
            if phrase_words
                && ["the", "a"].contains(&words[j])
                && words[j + 1] == words[i]
                && i > 0
                && ["the", "a", "an"].contains(&words[i - 1])
            {
                found.push(format!(
                    "“{} … {} {}” without “other”",
                    words[i], words[j], words[i]
                ));
            }
        }
    }
    found
}

#[test]
fn the_apartment_texts_before_and_after() {
    let kb = load(&[ontologies().join("apartment")]);
    let engine = RegEngine::new();
    assert_eq!(APARTMENT_TEXTS.len(), 77);
    let mut changed = 0;
    for (target, before, after) in APARTMENT_TEXTS {
        let a = engine.refer(&kb, &RegRequest::new(*target)).unwrap();
        assert_eq!(a.expression.text, *after, "{target} (was {before:?})");
        changed += usize::from(before != after);
        // the grammar catches every defect of the old texts it was written for
        if before.contains("at left of")
            || before.contains(" in office")
            || before.contains("the tv")
        {
            assert!(!defects(&kb, before).is_empty(), "{before}");
        }
    }
    assert_eq!(changed, 51);
}

#[test]
fn no_text_of_the_bundled_corpora_has_the_defects() {
    let mut bad = Vec::new();
    let mut texts = 0;
    for (scene, answers, kb) in bundled_texts() {
        for a in answers {
            let text = &a.expression.text;
            if text.is_empty() {
                continue;
            }
            texts += 1;
            let d = defects(&kb, text);
            if !d.is_empty() {
                bad.push(format!("{scene} {}: {text:?}: {}", a.target, d.join(", ")));
            }
        }
    }
    assert!(texts > 400, "{texts} texts");
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

#[test]
fn the_checker_sees_each_defect_of_the_old_texts() {
    let kb = load(&[ontologies().join("apartment")]);
    for old in [
        "the ball in office",
        "the tv at right of the cup",
        "the cube left most 4",
        "the shelf to the left of the shelf",
        "a DesignedArtifact",
    ] {
        assert!(!defects(&kb, old).is_empty(), "{old}");
    }
    for new in [
        "the ball in the office",
        "the TV to the right of the cup",
        "the cube among the four leftmost",
        "the shelf to the left of the other shelf",
    ] {
        assert_eq!(defects(&kb, new), Vec::<String>::new(), "{new}");
    }
}
