//! Every shared ontology file loads unchanged and means what Ontologenius makes of it.

use kbreg_core::World;
use std::path::{Path, PathBuf};

fn corpora() -> PathBuf {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../corpora")).to_path_buf()
}

fn apartment() -> Vec<PathBuf> {
    let dir = corpora().join("sarthou_apartment/ontology");
    kbreg_core::corpus::APARTMENT_FILES
        .iter()
        .map(|f| dir.join(f))
        .collect()
}

fn owl_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            owl_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "owl") {
            out.push(p);
        }
    }
}

/// A folder of the full corpus collection (`$KBREG_CORPORA`, the workplace's `corpora/`): the
/// tests that read one are `#[ignore]`d, and fail when run without it.
fn optional_corpus(folder: &str) -> PathBuf {
    let Some(root) = std::env::var_os("KBREG_CORPORA") else {
        panic!(
            "set KBREG_CORPORA to the corpus collection's corpora/ folder (see corpora/README.md; \
             .ci/run does)"
        );
    };
    let dir = PathBuf::from(root).join(folder);
    assert!(dir.is_dir(), "KBREG_CORPORA has no {folder}");
    dir
}

#[test]
#[ignore = "needs the corpus collection (KBREG_CORPORA)"]
fn every_soma_and_knowrob_file_loads() {
    let dir = optional_corpus("real_ontologies");
    let mut files = Vec::new();
    owl_files(&dir.join("soma_rdfxml"), &mut files);
    owl_files(&dir.join("knowrob"), &mut files);
    assert!(files.len() >= 24, "found {} files", files.len());
    for f in files {
        let w = World::new();
        let a = w.create_agent("a").unwrap();
        a.load(std::slice::from_ref(&f))
            .unwrap_or_else(|e| panic!("{}: {e}", f.display()));
    }
}

#[test]
fn every_shared_owl_file_loads() {
    let mut files = Vec::new();
    owl_files(&corpora().join("sarthou_apartment"), &mut files);
    owl_files(&corpora().join("laas_expe_ontologies"), &mut files);
    assert!(files.len() >= 20, "found {} files", files.len());
    for f in files {
        let w = World::new();
        let a = w.create_agent("a").unwrap();
        let report = a
            .load(std::slice::from_ref(&f))
            .unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        assert!(report.statements > 0, "{}", f.display());
    }
}

#[test]
fn the_apartment_has_77_objects_and_inverses() {
    let w = World::new();
    let a = w.create_agent_from("robot", &[], &apartment()).unwrap();
    let kb = a.snapshot();
    let object = kb.find("Object").unwrap();
    assert_eq!(kb.instances(object).len(), 77);
    let on = kb.find("isOnTopOf").unwrap();
    let under = kb.find("isUnder").unwrap();
    let mut ons = Vec::new();
    let mut unders = Vec::new();
    for (id, e) in kb.entities() {
        ons.extend(e.out_with(on).iter().map(|x| (id, x.o)));
        unders.extend(e.out_with(under).iter().map(|x| (x.o, id)));
    }
    ons.sort();
    unders.sort();
    assert!(!ons.is_empty());
    assert_eq!(ons, unders);
    // isIn gathers isInContainer and isInRoom facts
    let is_in = kb.find("isIn").unwrap();
    let sub: Vec<_> = ["isInContainer", "isInRoom"]
        .iter()
        .map(|p| kb.find(p).unwrap())
        .collect();
    for (id, e) in kb.entities() {
        let mut lifted: Vec<_> = e.out_with(is_in).iter().map(|x| x.o).collect();
        let mut direct: Vec<_> = sub
            .iter()
            .flat_map(|p| e.out_with(*p).iter().map(|x| x.o))
            .collect();
        lifted.sort();
        direct.sort();
        direct.dedup();
        assert_eq!(lifted, direct, "{}", kb.name(id));
    }
}

#[test]
fn ontologenius_flavours_are_read_by_local_name() {
    let w = World::new();
    let a = w.create_agent_from("robot", &[], &apartment()).unwrap();
    let kb = a.snapshot();
    // relative IRIs and undeclared prefixes: the same term under several namespaces
    let table = kb.find("room_B_table_0").expect("bedroom table");
    assert!(kb.is_individual(table));
    // magenta and pink share a label
    let pink = kb.find("pink").unwrap();
    assert_eq!(kb.label(pink), Some("pink"));
    // a float literal
    let vol = kb.find("hasVolume").unwrap();
    let literal_volume = kb
        .entities()
        .any(|(_, e)| e.out_with(vol).iter().any(|x| kb.is_literal(x.o)));
    assert!(literal_volume);
}

#[test]
fn load_errors_name_file_and_line_and_load_nothing() {
    let dir = std::env::temp_dir().join(format!("kbreg-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.owl");
    std::fs::write(&bad, "<?xml version=\"1.0\"?>\n<rdf:RDF xmlns:rdf=\"http://www.w3.org/1999/02/22-rdf-syntax-ns#\">\n<a>\n</rdf:RDF>\n").unwrap();
    let w = World::new();
    let a = w.create_agent("robot").unwrap();
    let mut files = apartment();
    files.push(bad.clone());
    let err = a.load(&files).unwrap_err().to_string();
    assert!(err.contains("bad.owl:"), "{err}");
    assert_eq!(a.snapshot().visible_count(), 0, "nothing half-loaded");
    let err = a.load(&[dir.join("missing.owl")]).unwrap_err().to_string();
    assert!(
        err.contains("missing.owl") && err.contains("no such file"),
        "{err}"
    );
}

#[test]
fn turtle_errors_name_the_line_of_the_bad_statement() {
    let w = World::new();
    let a = w.create_agent("robot").unwrap();
    let ttl = "@prefix : <http://kbreg.org/onto#> .\n:Cup a <http://www.w3.org/2002/07/owl#Class> .\n:cup_1 a :Cup .\n:pen :Cup :cup_1 .\n";
    let err = a
        .load_text(ttl, "ttl", "scene.ttl")
        .unwrap_err()
        .to_string();
    assert!(
        err.starts_with("scene.ttl:4:") && err.contains("`Cup` is a class"),
        "{err}"
    );
    let err = a
        .load_text("@prefix : <x> .\n:a :b", "ttl", "bad.ttl")
        .unwrap_err()
        .to_string();
    assert!(err.starts_with("bad.ttl:"), "{err}");
    assert_eq!(a.snapshot().visible_count(), 0);
    assert!(matches!(
        w.agent("nobody"),
        Err(kbreg_core::KbError::UnknownAgent(_))
    ));
    assert!(w.fork("nobody", "x").is_err());
}
