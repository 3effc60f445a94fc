//! REG: the worked examples of the design note, the corpora, overlays, replanning, batches,
//! ranking and bad input.

use kbreg_core::reg::{RegAnswer, RegEngine, RegError, RegRequest};
use kbreg_core::{Change, Snapshot, Triple, Value, World};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The workspace's root, where `ontologies/` and `corpora/` are.
fn root() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

fn example(scene: &str) -> (World, Arc<kbreg_core::Agent>) {
    let w = World::new();
    let common = vec![root().join("ontologies/common/tabletop.ttl")];
    let own = vec![root().join("ontologies/examples").join(scene)];
    let a = w.create_agent_from("human_0", &common, &own).unwrap();
    (w, a)
}

fn refer(kb: &Arc<Snapshot>, req: RegRequest) -> RegAnswer {
    RegEngine::new().refer(kb, &req).unwrap()
}

fn patterns(a: &RegAnswer) -> Vec<String> {
    a.expression
        .triples
        .iter()
        .map(|t| t.pattern.join(" "))
        .collect()
}

#[test]
fn pens_and_cups() {
    let (_w, a) = example("pens_and_cups.ttl");
    let kb = a.snapshot();
    let ans = refer(&kb, RegRequest::new("pen_a"));
    assert!(ans.success);
    assert_eq!(
        patterns(&ans),
        ["?0 isA Pen", "?0 isIn ?1", "?1 isA Cup", "?1 hasColor blue"]
    );
    assert_eq!(ans.expression.text, "the pen in the blue cup");
    assert_eq!(ans.cost(), 4.0);
    assert_eq!(ans.expression.entities["?1"], "cup_d");
    let cup = refer(&kb, RegRequest::new("cup_d"));
    assert_eq!(patterns(&cup), ["?0 isA Cup", "?0 hasColor blue"]);
    assert_eq!(cup.expression.text, "the blue cup");
    // complete: both variables unique
    let mut req = RegRequest::new("pen_a");
    req.complete = true;
    assert_eq!(refer(&kb, req).cost(), 4.0);
}

#[test]
fn context_makes_implicit_facts_free() {
    let (_w, a) = example("reachability.ttl");
    let kb = a.snapshot();
    let ans = refer(&kb, RegRequest::new("pen_1"));
    assert_eq!(patterns(&ans), ["?0 isA Pen", "?0 isReachableBy bob"]);
    assert_eq!(ans.expression.text, "the pen reachable by Bob");
    let mut req = RegRequest::new("pen_1");
    req.context = vec![Triple::new("?0", "isReachableBy", "bob")];
    let ans = refer(&kb, req);
    assert_eq!(patterns(&ans), ["?0 isA Pen"]);
    assert_eq!(ans.expression.text, "the pen");
    assert_eq!(ans.cost(), 1.0);
}

#[test]
fn keys_become_unreferable_when_both_black_keys_share_an_area() {
    let (_w, a) = example("keys.ttl");
    let kb = a.snapshot();
    let ans = refer(&kb, RegRequest::new("key_1"));
    assert_eq!(
        patterns(&ans),
        [
            "?0 isA Key",
            "?0 isInArea ?1",
            "?1 isA Area",
            "?1 hasColor red"
        ]
    );
    assert_eq!(ans.expression.text, "the key in the red area");
    let moved = kb
        .overlay(&[Change::Replace {
            subject: "key_2".into(),
            predicate: "isInArea".into(),
            values: vec![Value::entity("area_red")],
        }])
        .unwrap();
    let moved = Arc::new(moved);
    for (target, other) in [("key_1", "key_2"), ("key_2", "key_1")] {
        let ans = refer(&moved, RegRequest::new(target));
        assert!(!ans.success, "{target}");
        assert_eq!(ans.expression.distractors, [other]);
        assert!(!ans.budget_exhausted);
    }
    // the overlay wrote nothing
    assert!(refer(&a.snapshot(), RegRequest::new("key_2")).success);
}

#[test]
fn perception_demo_the_milk_bottle() {
    let (_w, a) = example("perception.ttl");
    let ans = refer(&a.snapshot(), RegRequest::new("mug_1"));
    assert_eq!(ans.expression.text, "the white circular object");
    assert_eq!(ans.cost(), 3.0);
    a.apply(&[
        Change::Add(Triple::new("milk_bottle", "isA", "Object")),
        Change::Add(Triple::new("milk_bottle", "hasColor", "white")),
        Change::Add(Triple::new("milk_bottle", "hasShape", "round")),
        Change::Add(Triple::new("milk_bottle", "hasSize", "large")),
    ])
    .unwrap();
    let ans = refer(&a.snapshot(), RegRequest::new("mug_1"));
    assert_eq!(ans.expression.text, "the white small circular object");
    assert_eq!(ans.cost(), 4.0);
}

#[test]
fn a_nameable_target_is_named_at_cost_zero() {
    let (_w, a) = example("reachability.ttl");
    let ans = refer(&a.snapshot(), RegRequest::new("bob"));
    assert!(ans.success && ans.named);
    assert_eq!(ans.cost(), 0.0);
    assert_eq!(ans.expression.text, "Bob");
}

#[test]
fn names_and_caches_follow_the_version() {
    let (_w, a) = example("reachability.ttl");
    let engine = RegEngine::new();
    let before = engine
        .refer(&a.snapshot(), &RegRequest::new("pen_2"))
        .unwrap();
    assert!(!before.named);
    a.apply(&[Change::Add(Triple::with_value(
        "pen_2",
        "rdfs:label",
        Value::parse("\"the spare pen\"@en"),
    ))])
    .unwrap();
    let after = engine
        .refer(&a.snapshot(), &RegRequest::new("pen_2"))
        .unwrap();
    assert!(
        after.named,
        "the not-nameable cache must not survive a new version"
    );
    assert_eq!(after.expression.text, "the spare pen");
}

#[test]
fn replan_gives_the_next_best_different_expressions_in_cost_order() {
    let (_w, a) = example("pens_and_cups.ttl");
    let engine = RegEngine::new();
    let mut cursor = engine
        .cursor(a.snapshot(), &RegRequest::new("pen_c"))
        .unwrap();
    let mut seen = Vec::new();
    let mut last = 0.0;
    for _ in 0..5 {
        let ans = cursor.next_answer();
        if !ans.success {
            // after the last alternative, the search says it has nothing more
            assert!(ans.exhausted && !ans.budget_exhausted, "{ans:?}");
            assert!(cursor.next_answer().exhausted);
            break;
        }
        assert!(!ans.exhausted);
        assert!(ans.cost() >= last);
        last = ans.cost();
        let p = patterns(&ans);
        assert!(!seen.contains(&p));
        seen.push(p);
    }
    assert_eq!(seen[0], ["?0 isA Pen", "?0 hasColor red"]);
    assert_eq!(seen[1], ["?0 isA Pen", "?0 isOnTopOf ?1", "?1 isA Table"]);
    assert_eq!(seen.len(), 2, "{seen:?}");
}

#[test]
fn batch_and_rank() {
    let (_w, a) = example("pens_and_cups.ttl");
    let kb = a.snapshot();
    let engine = RegEngine::new();
    let reqs: Vec<RegRequest> = ["pen_a", "cup_d", "pen_c"].map(RegRequest::new).to_vec();
    let (answers, total) = engine.batch(&kb, &reqs).unwrap();
    assert_eq!(answers.len(), 3);
    assert_eq!(total, 4.0 + 2.0 + 2.0);
    let ranked = engine.rank(&kb, &reqs).unwrap();
    let order: Vec<&str> = ranked.iter().map(|a| a.target.as_str()).collect();
    assert_eq!(order, ["cup_d", "pen_c", "pen_a"]);
}

#[test]
fn overlay_reg_equals_reg_on_a_fork_with_the_delta() {
    let (w, a) = example("keys.ttl");
    let delta = [
        Change::Replace {
            subject: "key_3".into(),
            predicate: "isInArea".into(),
            values: vec![Value::entity("area_black")],
        },
        Change::Add(Triple::new("key_1", "hasColor", "white")),
    ];
    let over = Arc::new(a.snapshot().overlay(&delta).unwrap());
    let fork = w.fork("human_0", "plan").unwrap();
    fork.apply(&delta).unwrap();
    for t in ["key_1", "key_2", "key_3"] {
        let x = refer(&over, RegRequest::new(t));
        let y = refer(&fork.snapshot(), RegRequest::new(t));
        assert_eq!(x.expression, y.expression, "{t}");
        assert_eq!(x.success, y.success);
    }
}

#[test]
fn bad_requests_are_clear_errors() {
    let (_w, a) = example("reachability.ttl");
    let kb = a.snapshot();
    let engine = RegEngine::new();
    let err = |req: RegRequest| engine.refer(&kb, &req).unwrap_err().to_string();
    assert!(err(RegRequest::new("pen_9")).contains("pen_9"));
    let mut r = RegRequest::new("pen_1");
    r.context = vec![Triple::new("?0", "isReachablBy", "bob")];
    assert!(err(r).contains("unknown property `isReachablBy`"));
    let mut r = RegRequest::new("pen_1");
    r.context = vec![Triple::new("?0", "isOnTopOf", "?3")];
    assert!(err(r).contains("?3"));
    let mut r = RegRequest::new("pen_1");
    r.costs.property_costs.insert("hasColor".into(), 0.0);
    assert!(err(r).contains("positive"));
    let mut r = RegRequest::new("pen_1");
    r.costs.typing = -1.0;
    assert!(matches!(engine.refer(&kb, &r), Err(RegError::Invalid(_))));
}

#[test]
fn costs_usable_properties_and_budgets() {
    let (_w, a) = example("pens_and_cups.ttl");
    let kb = a.snapshot();
    // a colour-blind hearer
    let mut r = RegRequest::new("pen_c");
    r.costs.unusable = vec!["hasColor".into()];
    let ans = refer(&kb, r);
    assert!(ans.success);
    assert!(!patterns(&ans).iter().any(|t| t.contains("hasColor")));
    // only geometric relations usable
    let mut r = RegRequest::new("pen_c");
    r.usable = vec!["GeometricalRelation".into()];
    let ans = refer(&kb, r);
    assert!(ans.success);
    assert!(patterns(&ans).iter().all(|t| !t.contains("hasColor")));
    // budget
    let mut r = RegRequest::new("pen_a");
    r.budget.max_nodes = Some(1);
    let ans = refer(&kb, r);
    assert!(!ans.success && ans.budget_exhausted);
    assert!(!ans.expression.distractors.is_empty());
    // a budget spent before any reference was typed still names what is left: everything else
    let every_other = kb.individuals().count() - 1;
    let mut r = RegRequest::new("pen_a");
    r.budget.max_nodes = Some(0);
    let ans = refer(&kb, r);
    assert!(!ans.success && ans.budget_exhausted && ans.nodes == 0);
    assert_eq!(ans.expression.distractors.len(), every_other);
    assert!(!ans.expression.distractors.iter().any(|d| &**d == "pen_a"));
    let mut r = RegRequest::new("pen_a");
    r.budget.deadline = Some(std::time::Instant::now());
    let ans = refer(&kb, r);
    assert!(ans.budget_exhausted);
    assert_eq!(ans.expression.distractors.len(), every_other);
}

fn apartment() -> Vec<PathBuf> {
    let dir = root().join("corpora/sarthou_apartment/ontology");
    kbreg_core::corpus::APARTMENT_FILES
        .iter()
        .map(|f| dir.join(f))
        .collect()
}

fn refer_all(files: &[PathBuf], class: &str) -> Vec<RegAnswer> {
    let w = World::new();
    let a = w.create_agent_from("robot", &[], files).unwrap();
    let kb = a.snapshot();
    let class = kb.find(class).unwrap();
    let engine = RegEngine::new();
    let mut names: Vec<String> = kb
        .instances(class)
        .iter()
        .map(|i| kb.name(*i).to_string())
        .collect();
    names.sort();
    names
        .iter()
        .map(|n| engine.refer(&kb, &RegRequest::new(n.as_str())).unwrap())
        .collect()
}

#[test]
fn apartment_all_77_objects_and_the_distribution() {
    let answers = refer_all(&apartment(), "Object");
    assert_eq!(answers.len(), 77);
    assert!(answers.iter().all(|a| a.success));
    let lens: Vec<usize> = answers.iter().map(|a| a.expression.triples.len()).collect();
    let at_most_2 = lens.iter().filter(|l| **l <= 2).count();
    let at_least_4 = lens.iter().filter(|l| **l >= 4).count();
    let landmark = answers
        .iter()
        .filter(|a| {
            a.expression
                .triples
                .iter()
                .any(|t| t.pattern[2].starts_with('?'))
        })
        .count();
    // the thesis reports 41.6 % (32), 32.5 % (25), max 6, 49.4 % (38); kbreg's own figures
    // differ at ≥ 4 triples and with a landmark (BENCHMARKS.md, Apartment)
    assert_eq!(at_most_2, 32);
    assert_eq!(at_least_4, 24);
    assert_eq!(*lens.iter().max().unwrap(), 6);
    assert_eq!(landmark, 35);
}

#[test]
fn li_scalise_scene_1_has_exactly_10_referable_cubes() {
    let dir = root().join("corpora/laas_expe_ontologies");
    let files = [
        dir.join("common_ground/expe_ontology.owl"),
        dir.join("experimentations/roman_paper/ShenLiScene1.owl"),
    ];
    let answers = refer_all(&files, "Cube");
    assert_eq!(answers.len(), 15);
    let ok: Vec<&str> = answers
        .iter()
        .filter(|a| a.success)
        .map(|a| a.target.as_str())
        .collect();
    assert_eq!(ok.len(), 10, "{ok:?}");
    for a in answers.iter().filter(|a| !a.success) {
        assert!(!a.expression.distractors.is_empty(), "{}", a.target);
        assert!(!a.budget_exhausted);
        assert!(
            a.nodes < 50,
            "{} fails quickly: {} nodes",
            a.target,
            a.nodes
        );
    }
}

#[test]
fn deterministic_across_runs() {
    let a = refer_all(&apartment(), "Object");
    let b = refer_all(&apartment(), "Object");
    assert_eq!(a, b);
    let _ = Path::new("");
}

#[test]
fn the_sparql_goal_test_gives_the_same_answers() {
    let w = World::new();
    let a = w.create_agent_from("robot", &[], &apartment()).unwrap();
    let kb = a.snapshot();
    let engine = RegEngine::new();
    for t in [
        "room_B_book_13",
        "cup_O_2",
        "box_l_4",
        "TV_O_0",
        "room_B_cube_0",
    ] {
        let fast = engine.refer(&kb, &RegRequest::new(t)).unwrap();
        let mut req = RegRequest::new(t);
        req.goal_test = kbreg_core::reg::GoalTest::Sparql;
        let slow = engine.refer(&kb, &req).unwrap();
        assert_eq!(fast, slow, "{t}");
    }
}

#[test]
fn one_engine_never_mixes_two_agents_at_the_same_version() {
    let engine = RegEngine::new();
    let (_w1, a) = example("pens_and_cups.ttl");
    let (_w2, b) = example("pens_and_cups.ttl");
    b.apply(&[Change::Add(Triple::with_value(
        "pen_a",
        "rdfs:label",
        Value::parse("\"my pen\"@en"),
    ))])
    .unwrap();
    a.apply(&[Change::Add(Triple::new("pen_a", "isOnTopOf", "table_1"))])
        .unwrap();
    assert_eq!(a.version(), b.version());
    assert!(
        engine
            .refer(&b.snapshot(), &RegRequest::new("pen_a"))
            .unwrap()
            .named
    );
    assert!(
        !engine
            .refer(&a.snapshot(), &RegRequest::new("pen_a"))
            .unwrap()
            .named
    );
}

#[test]
fn shared_rows_never_leak_into_requests_with_other_costs() {
    let w = World::new();
    let kb = w
        .create_agent_from("robot", &[], &apartment())
        .unwrap()
        .snapshot();
    let shared = RegEngine::new();
    let mut custom = RegRequest::new("room_B_book_10");
    custom.costs.soft_extra = 5.0;
    custom.costs.property_costs.insert("hasColor".into(), 3.0);
    let first = shared
        .refer(&kb, &RegRequest::new("room_B_book_10"))
        .unwrap();
    assert_eq!(first.cost(), 3.0, "the large book: a soft difference");
    let after = shared.refer(&kb, &custom).unwrap();
    let fresh = RegEngine::new().refer(&kb, &custom).unwrap();
    assert_eq!(after, fresh);
    assert_ne!(after.cost(), first.cost());
}

/// Two boxes share the integer values 0..n−1 of `p`; `x` has one more, `n − 1`: it is the
/// box whose extra value `y` lacks (`the box p n−1`). The pair tables once stored candidate positions as `u16`:
/// past 65,536 values the position of `x`'s last value wrapped to a value `y` has, and REG
/// answered FAILED with distractor `y`.
fn two_boxes_sharing_values(n: usize) -> (World, Arc<Snapshot>, String) {
    let mut ttl = String::from(
        "@prefix : <http://kbreg.org/onto#> .\n\
         @prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .\n\
         @prefix owl: <http://www.w3.org/2002/07/owl#> .\n\
         :Box a owl:Class ; rdfs:label \"box\"@en .\n\
         :p a owl:DatatypeProperty .\n\
         :x a :Box .\n:y a :Box .\n",
    );
    for i in 0..n {
        ttl.push_str(&format!(":x :p {i} .\n"));
        if i + 1 < n {
            ttl.push_str(&format!(":y :p {i} .\n"));
        }
    }
    let w = World::new();
    let a = w.create_agent("hearer").unwrap();
    a.load_text(&ttl, "ttl", "boxes.ttl").unwrap();
    let kb = a.snapshot();
    (w, kb, format!("the box p {}", n - 1))
}

#[test]
fn candidates_past_65536_values_of_one_property_are_not_wrapped() {
    for n in [65_536, 65_537, 70_000] {
        let (_w, kb, expected) = two_boxes_sharing_values(n);
        let ans = refer(&kb, RegRequest::new("x"));
        assert!(ans.success, "n = {n}: {:?}", ans.expression.distractors);
        assert_eq!(ans.expression.text, expected, "n = {n}");
    }
}

#[test]
fn variables_may_skip_numbers_without_costing_memory() {
    // the fuzzer's find: a context variable numbered 99,999,999,994 once made every search
    // node allocate a domain per skipped number (an allocation of ~800 GB)
    let (_w, a) = example("pens_and_cups.ttl");
    let kb = a.snapshot();
    let answer = |var: &str| {
        let mut req = RegRequest::new("pen_a");
        req.context = vec![Triple::new("?0", "isIn", var)];
        req.symbols.insert(var.to_string(), "cup_d".to_string());
        refer(&kb, req)
    };
    let dense = answer("?1");
    let sparse = answer("?4294967294");
    assert_eq!(sparse.success, dense.success);
    assert_eq!(sparse.cost(), dense.cost());
    assert_eq!(sparse.expression.text, dense.expression.text);
    assert_eq!(
        patterns(&sparse),
        ["?0 isA Pen", "?4294967294 hasColor blue"]
    );
    assert_eq!(sparse.expression.entities["?4294967294"], "cup_d");
    // landmarks are numbered after the largest number the request used
    let mut req = RegRequest::new("pen_a");
    req.context = vec![Triple::new("?5", "isA", "Cup")];
    req.symbols.insert("?5".into(), "cup_e".into());
    let ans = refer(&kb, req);
    assert_eq!(
        patterns(&ans),
        ["?0 isA Pen", "?0 isIn ?6", "?6 isA Cup", "?6 hasColor blue"]
    );
    // a number past 2³² − 2 is not a variable
    let mut req = RegRequest::new("pen_a");
    req.symbols.insert("?99999999994".into(), "cup_e".into());
    let err = RegEngine::new().refer(&kb, &req).unwrap_err();
    assert!(err.to_string().contains("?99999999994"), "{err}");
}

#[test]
fn in_a_language_without_a_grammar_no_mixed_sentence_is_written() {
    let w = World::new();
    let a = w.create_agent_from("robot", &[], &apartment()).unwrap();
    let kb = a.snapshot();
    let engine = RegEngine::new();
    let mut french = RegRequest::new("room_B_book_10");
    french.language = Some("fr".into());
    let fr = engine.refer(&kb, &french).unwrap();
    let en = engine
        .refer(&kb, &RegRequest::new("room_B_book_10"))
        .unwrap();
    assert!(fr.success && en.success);
    assert_eq!(en.expression.text, "the large book");
    // the French labels chose the expression; no "the livre" is written
    assert_eq!(fr.expression.text, "", "{:?}", fr.expression);
    assert!(!fr.expression.triples.is_empty());
    assert!(kbreg_core::reg::writes_sentences_in("en-GB"));
    assert!(!kbreg_core::reg::writes_sentences_in("fr"));
}

#[test]
fn the_human_styles_say_what_people_say_at_the_hearers_cost() {
    use kbreg_core::reg::style::{Habits, Style, Tally};
    let w = World::new();
    let scene = root().join("ontologies/gre3d3/scene_07.ttl");
    let kb = w
        .create_agent_from("participant", &[], &[scene])
        .unwrap()
        .snapshot();
    let optimal = refer(&kb, RegRequest::new("b1"));
    assert_eq!(patterns(&optimal), ["?0 isA Ball"]);
    // people name the colour even when the type is enough
    let mut req = RegRequest::new("b1");
    req.style = Style::human();
    let human = refer(&kb, req.clone());
    assert!(human.success);
    assert_eq!(patterns(&human), ["?0 isA Ball", "?0 hasColor yellow"]);
    assert_eq!(human.expression.text, "the yellow ball");
    // the cost is the hearer's: typing, then the colour as this hearer weighs it
    assert_eq!(human.cost(), 2.0);
    req.costs.property_costs.insert("hasColor".into(), 5.0);
    assert_eq!(refer(&kb, req.clone()).cost(), 6.0);
    // a speaker who never names a colour the scene does not need
    let mut habits = Habits::default();
    for situation in ["needed", "useful", "idle"] {
        for key in [
            format!("target/colour/{situation}"),
            format!("target/colour/{situation}/hasColor"),
        ] {
            habits.tallies.insert(
                key,
                Tally {
                    used: 0.0,
                    seen: 50.0,
                },
            );
        }
    }
    habits.descriptions = 50;
    let mut req = RegRequest::new("b1");
    req.style = Style::adapted(Arc::new(habits));
    assert_eq!(patterns(&refer(&kb, req.clone())), ["?0 isA Ball"]);
    // next-best expressions are the optimal style's only
    assert!(matches!(
        RegEngine::new().cursor(kb.clone(), &req),
        Err(RegError::Invalid(_))
    ));
}

#[test]
fn an_agent_learns_its_habits_and_keeps_them_through_forks_and_restores() {
    use kbreg_core::WriteOptions;
    use kbreg_core::kb::asserted::Asserted;
    use kbreg_core::kb::journal::Delta;
    use kbreg_core::reg::style::{self, Habits, Said, Style};
    use std::collections::BTreeMap;
    let w = World::new();
    let scene = root().join("ontologies/gre3d3/scene_07.ttl");
    let agent = w.create_agent_from("participant", &[], &[scene]).unwrap();
    let mut req = RegRequest::new("b1");
    req.style = Style::Adapted;
    // nothing learned yet: the agent says what people say
    let before = agent.snapshot();
    assert!(before.habits().is_empty());
    assert_eq!(
        patterns(&refer(&before, req.clone())),
        ["?0 isA Ball", "?0 hasColor yellow"]
    );
    // this speaker says "the ball", ten times
    let said = Said::from_triples(
        &before,
        "b1",
        &[Triple::new("?0", "isA", "Ball")],
        &BTreeMap::new(),
    )
    .unwrap();
    let heard = style::learned(&RegEngine::new(), &before, &vec![said; 10]);
    assert_eq!(heard.descriptions, 10);
    let version = agent.learn(&heard, &WriteOptions::default()).unwrap();
    assert_eq!(version, before.version() + 1);
    let now = agent.snapshot();
    assert_eq!(now.stamp(), before.stamp(), "the beliefs did not change");
    assert_eq!(**now.habits(), heard);
    assert_eq!(patterns(&refer(&now, req.clone())), ["?0 isA Ball"]);
    // people's style is not the agent's
    let mut human = req.clone();
    human.style = Style::human();
    assert_eq!(patterns(&refer(&now, human)).len(), 2);
    // a description naming what the beliefs do not know teaches nothing
    assert!(
        Said::from_triples(
            &now,
            "b1",
            &[Triple::new("?0", "hasFlavour", "b2")],
            &BTreeMap::new()
        )
        .is_err()
    );
    // the habits travel with a fork, and leave the source when the fork forgets them
    let fork = w.fork("participant", "copy").unwrap();
    assert_eq!(
        patterns(&refer(&fork.snapshot(), req.clone())),
        ["?0 isA Ball"]
    );
    fork.set_habits(Habits::default(), &WriteOptions::default())
        .unwrap();
    assert_eq!(patterns(&refer(&fork.snapshot(), req.clone())).len(), 2);
    assert_eq!(patterns(&refer(&agent.snapshot(), req.clone())).len(), 1);
    // the write's journal delta carries the habits, and a restore brings them back
    let delta = Delta::between(&before, &now);
    assert!(delta.added.is_empty() && delta.removed.is_empty());
    let mut asserted = Asserted::of(&before);
    asserted.apply(version, &delta).unwrap();
    assert_eq!(asserted, Asserted::of(&now));
    w.delete_agent("participant").unwrap();
    let back = w.restore(&asserted).unwrap();
    assert_eq!(back.snapshot().habits(), now.habits());
    assert_eq!(patterns(&refer(&back.snapshot(), req)), ["?0 isA Ball"]);
    // an expected version is checked like any write's
    let stale = WriteOptions {
        expected_version: Some(version - 1),
        cancel: None,
    };
    assert!(back.learn(&heard, &stale).is_err());
}
