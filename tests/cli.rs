//! The `kbreg` binary, as scripts and people use it.

use std::path::PathBuf;
use std::process::Command;

fn apartment() -> Vec<String> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("corpora/sarthou_apartment/ontology");
    kbreg_core::corpus::APARTMENT_FILES
        .iter()
        .map(|f| dir.join(f).display().to_string())
        .collect()
}

fn kbreg(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_kbreg"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn query(q: &str, format: &str) -> String {
    let files = apartment();
    let mut args = vec!["query", "--format", format, "--load"];
    args.extend(files.iter().map(String::as_str));
    args.push(q);
    let (ok, out, err) = kbreg(&args);
    assert!(ok, "{err}");
    out
}

#[test]
fn query_counts_77_objects_by_inference() {
    let out = query(
        "SELECT (COUNT(DISTINCT ?x) AS ?n) WHERE { ?x a :Object }",
        "csv",
    );
    assert_eq!(out.trim().lines().collect::<Vec<_>>(), ["n", "77"]);
}

#[test]
fn is_under_facts_are_the_inverses_of_is_on_top_of_facts() {
    let q = "SELECT (COUNT(*) AS ?n) WHERE { { ?a :isUnder ?b FILTER NOT EXISTS { ?b :isOnTopOf ?a } } UNION { ?a :isOnTopOf ?b FILTER NOT EXISTS { ?b :isUnder ?a } } }";
    assert_eq!(query(q, "csv").trim().lines().nth(1), Some("0"));
    let n = query("SELECT (COUNT(*) AS ?n) WHERE { ?a :isUnder ?b }", "csv");
    assert_ne!(n.trim().lines().nth(1), Some("0"));
}

#[test]
fn is_in_returns_the_is_in_container_and_is_in_room_facts() {
    let q = "SELECT (COUNT(*) AS ?n) WHERE { ?a :isIn ?b FILTER NOT EXISTS { { ?a :isInContainer ?b } UNION { ?a :isInRoom ?b } } }";
    assert_eq!(query(q, "csv").trim().lines().nth(1), Some("0"));
    let all = query("SELECT (COUNT(*) AS ?n) WHERE { ?a :isIn ?b }", "csv");
    let parts = query(
        "SELECT (COUNT(*) AS ?n) WHERE { { SELECT DISTINCT ?a ?b WHERE { { ?a :isInContainer ?b } UNION { ?a :isInRoom ?b } } } }",
        "csv",
    );
    assert_eq!(all, parts);
}

#[test]
fn bad_input_is_a_clear_error() {
    let (ok, _, err) = kbreg(&[
        "query",
        "--load",
        "no/such/file.owl",
        "SELECT * WHERE { ?s ?p ?o }",
    ]);
    assert!(!ok && err.contains("no/such/file.owl"), "{err}");
    let files = apartment();
    let mut args = vec!["query", "--load"];
    args.extend(files.iter().map(String::as_str));
    args.push("SELECT ?x WHERE { ?x a :Cup ");
    let (ok, _, err) = kbreg(&args);
    assert!(
        !ok && err.contains("at line 1, column 29 (the end of the text)"),
        "{err}"
    );
    assert!(!err.contains("u{") && !err.contains("[_]"), "{err}");
}

#[test]
fn tables_write_other_namespaces_with_prefixes_and_list_them() {
    let map = format!("{}/ontologies/knowrob_map", env!("CARGO_MANIFEST_DIR"));
    let q = "SELECT ?x WHERE { ?x a <http://knowrob.org/kb/knowrob.owl#Drawer> } LIMIT 3";
    let (ok, out, err) = kbreg(&["query", "--load", &map, q]);
    assert!(ok, "{err}");
    assert!(out.contains("knowrob:Drawer1\n"), "{out}");
    assert!(
        out.contains("knowrob: <http://knowrob.org/kb/knowrob.owl#>"),
        "{out}"
    );
    assert!(
        !out.contains("<http://knowrob.org/kb/knowrob.owl#D"),
        "{out}"
    );
}

#[test]
fn reg_json_lines_carry_the_fields_scripts_need() {
    let files = apartment();
    let mut args = vec!["reg", "--json", "--all", "Cube", "--load"];
    args.extend(files.iter().map(String::as_str));
    let (ok, out, err) = kbreg(&args);
    assert!(ok, "{err}");
    let lines: Vec<serde_json::Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 2);
    for key in [
        "target",
        "success",
        "cost",
        "triples",
        "entities",
        "text",
        "nodes",
        "distractors",
        "partial",
        "budget_exhausted",
    ] {
        assert!(lines[0].get(key).is_some(), "missing {key}");
    }
    assert_eq!(lines[0]["text"], "the blue cube");
    assert_eq!(
        lines[0]["triples"][0],
        serde_json::json!(["?0", "isA", "Cube"])
    );
}

#[test]
fn reg_with_context_and_symbols() {
    let root = env!("CARGO_MANIFEST_DIR");
    let common = format!("{root}/ontologies/common/tabletop.ttl");
    let scene = format!("{root}/ontologies/examples/pens_and_cups.ttl");
    let (ok, out, err) = kbreg(&[
        "reg",
        "--target",
        "pen_a",
        "--context",
        "?0 isIn ?1",
        "--symbol",
        "?1=cup_d",
        "--json",
        "--load",
        &common,
        &scene,
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    assert_eq!(v["success"], true);
    assert_eq!(v["entities"]["?1"], "cup_d");
    // the implicit cup ?1 is a variable (it could be either cup), so the search tells it
    // apart: the blue one; the context triple itself is not said
    assert_eq!(v["cost"], 2.0);
    assert_eq!(
        v["triples"],
        serde_json::json!([["?0", "isA", "Pen"], ["?1", "hasColor", "blue"]])
    );
}

#[test]
fn the_bench_command_writes_markdown_json_and_plots() {
    let dir = std::env::temp_dir().join(format!("kbreg-bench-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let json = dir.join("gre3d3.json");
    let svg = dir.join("gre3d3.svg");
    let out = Command::new(env!("CARGO_BIN_EXE_kbreg"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["bench", "gre3d3", "--baseline", "sparql", "--warmup", "1"])
        .args([
            "--min-runs",
            "1",
            "--max-runs",
            "1",
            "--no-progress",
            "--json",
        ])
        .arg(&json)
        .arg("--plot")
        .arg(&svg)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("Machine: "));
    assert!(stdout.contains("## GRE3D3"));
    assert!(stdout.contains("mean Dice"));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let scenes = v["corpora"]["gre3d3"]["scenes"].as_array().unwrap();
    assert_eq!(scenes.len(), 20);
    assert!(scenes.iter().all(|s| s["baseline"]["runs"] == 1));
    assert_eq!(v["corpora"]["gre3d3"]["human"]["descriptions"], 630);
    let svg_text = std::fs::read_to_string(&svg).unwrap();
    assert!(svg_text.starts_with("<svg") && svg_text.matches("<title>").count() == 20);
    let png = std::fs::read(svg.with_extension("png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn load_report_says_what_each_file_kept_and_ignored() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let tabletop = dir.join("ontologies/common/tabletop.ttl");
    let owl = dir
        .join("corpora/sarthou_apartment/ontology")
        .join(kbreg_core::corpus::APARTMENT_FILES[0]);
    let missing = dir.join("no/such/file.ttl");
    let paths = [&tabletop, &owl, &missing].map(|p| p.display().to_string());
    let (ok, out, _) = kbreg(&["load-report", &paths[0], &paths[1], &paths[2]]);
    assert!(!ok, "a file that does not load makes the exit status 1");
    let lines: Vec<serde_json::Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 3, "{out}");
    for (line, path) in lines.iter().zip([&tabletop, &owl]) {
        // the numbers are the library's own load report of that file alone
        let world = kbreg_core::World::new();
        let report = world
            .create_agent("a")
            .unwrap()
            .load(std::slice::from_ref(path))
            .unwrap();
        assert_eq!(line["file"], path.display().to_string());
        assert_eq!(line["statements"], report.statements, "{line}");
        assert!(report.statements > 0);
        let ignored: std::collections::BTreeMap<String, usize> =
            serde_json::from_value(line["ignored"].clone()).unwrap();
        assert_eq!(ignored, report.ignored);
        let files: Vec<String> = serde_json::from_value(line["files"].clone()).unwrap();
        let read: Vec<String> = report
            .files
            .iter()
            .map(|f| f.display().to_string())
            .collect();
        assert_eq!(files, read);
        let followed = line["imports_followed"].as_array().unwrap();
        assert_eq!(followed.len(), report.imports_followed.len());
        assert_eq!(
            line["imports_missing"],
            serde_json::json!(report.imports_missing)
        );
        assert!(line["visible"].as_u64().unwrap() > 0);
    }
    assert_eq!(lines[2]["file"], paths[2]);
    assert!(
        lines[2]["error"].as_str().unwrap().contains("no such file"),
        "{}",
        lines[2]
    );
}

#[test]
fn every_front_end_says_what_a_load_followed_and_missed() {
    let dir = std::env::temp_dir().join(format!("kbreg-cli-imports-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let main = dir.join("main.ttl");
    std::fs::write(
        &main,
        "@prefix owl: <http://www.w3.org/2002/07/owl#> .\n\
         @prefix ex: <http://example.org/> .\n\
         <http://example.org/main> a owl:Ontology ;\n\
             owl:imports <http://example.org/cups.ttl>, <http://example.org/nowhere.ttl> .\n\
         ex:cup_1 a ex:Cup .\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("cups.ttl"),
        "@prefix ex: <http://example.org/> .\nex:cup_2 a ex:Cup .\n",
    )
    .unwrap();
    let main = main.display().to_string();
    // the CLI's one-shot commands
    let (ok, out, err) = kbreg(&[
        "query",
        "--format",
        "csv",
        "--load",
        &main,
        "SELECT (COUNT(?c) AS ?n) WHERE { ?c a <http://example.org/Cup> }",
    ]);
    assert!(ok, "{err}");
    assert!(out.contains("\n2"), "the import was loaded: {out}");
    assert!(
        err.contains("1 owl:imports followed to local files"),
        "{err}"
    );
    assert!(
        err.contains("owl:imports with no local file (not loaded): http://example.org/nowhere.ttl"),
        "{err}"
    );
    // the console, in embedded mode
    let child = Command::new(env!("CARGO_BIN_EXE_kbreg"))
        .args(["console", "--load", &main])
        .stdin(std::process::Stdio::null())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&child.stderr);
    assert!(
        err.contains("1 owl:imports followed to local files"),
        "{err}"
    );
    assert!(err.contains("nowhere.ttl"), "{err}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn reg_all_says_when_a_class_has_no_individuals_and_owl_thing_is_every_one() {
    let dir = std::env::temp_dir().join(format!("kbreg-cli-pizza-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("pizza.ttl");
    std::fs::write(
        &file,
        "@prefix : <http://example.org/pizza#> . @prefix owl: <http://www.w3.org/2002/07/owl#> .\n\
         @prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .\n\
         :Pizza a owl:Class . :Margherita rdfs:subClassOf :Pizza . :Base a owl:Class .\n\
         :base_1 a :Base . :base_2 a :Base .\n",
    )
    .unwrap();
    let file = file.to_str().unwrap();
    let (ok, out, err) = kbreg(&["reg", "--load", file, "--all", "Pizza"]);
    assert!(!ok && out.is_empty(), "{out}");
    assert!(
        err.contains("no individual of `Pizza`") && err.contains("1 subclasses"),
        "{err}"
    );
    let (ok, _, err) = kbreg(&["reg", "--load", file, "--all", "Nothing_here"]);
    assert!(!ok && err.contains("unknown class `Nothing_here`"), "{err}");
    for thing in ["owl:Thing", "Thing"] {
        let (ok, out, err) = kbreg(&["reg", "--load", file, "--all", thing]);
        assert!(ok, "{err}");
        let targets: Vec<&str> = out.lines().filter_map(|l| l.split(':').next()).collect();
        assert_eq!(targets, ["base_1", "base_2"], "{out}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn interpret_takes_its_text_right_after_the_load_files() {
    let root = env!("CARGO_MANIFEST_DIR");
    let common = format!("{root}/ontologies/common/tabletop.ttl");
    let sorting = format!("{root}/ontologies/sorting");
    let (ok, out, err) = kbreg(&[
        "interpret",
        "--agent",
        "human_0",
        "--load",
        &common,
        &sorting,
        "the yellow cube",
    ]);
    assert!(ok, "{err}");
    assert!(out.starts_with("resolved: C4"), "{out}");
}

#[test]
fn reg_speaks_like_a_speaker_it_heard() {
    let scene = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("ontologies/gre3d3/scene_07.ttl");
    let scene = scene.to_str().unwrap();
    let reg = |extra: &[&str]| {
        let mut args = vec!["reg", "--load", scene, "--target", "b1"];
        args.extend_from_slice(extra);
        kbreg(&args)
    };
    let text = |out: &str| out.split('"').nth(1).unwrap_or_default().to_string();
    let (ok, out, err) = reg(&["--style", "human"]);
    assert!(ok, "{err}");
    assert_eq!(text(&out), "the yellow ball");
    let (ok, out, err) = reg(&["--style", "adapted", "--heard", "b1=the ball"]);
    assert!(ok, "{err}");
    assert_eq!(text(&out), "the ball");
    let (ok, _, err) = reg(&["--style", "adapted", "--heard", "b1=the red cube"]);
    assert!(!ok && err.contains("cannot designate `b1`"), "{err}");
    let (ok, _, err) = reg(&["--style", "adapted"]);
    assert!(
        !ok && err.contains("needs --habits FILE or --heard"),
        "{err}"
    );
    let (ok, _, err) = reg(&["--heard", "b1=the ball"]);
    assert!(!ok && err.contains("go with --style adapted"), "{err}");
}
