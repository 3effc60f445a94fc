//! The console driven through stdin, as scripts and tests use it.

mod support;
use std::process::{Command, Stdio};

fn console(script: &str) -> (bool, String, String) {
    let root = env!("CARGO_MANIFEST_DIR");
    let tabletop = format!("{root}/ontologies/common/tabletop.ttl");
    let pens = format!("{root}/ontologies/examples/pens_and_cups.ttl");
    run_console(&["--load", &tabletop, &pens], script)
}

#[test]
fn multi_line_queries_end_at_a_semicolon_or_an_empty_line() {
    let (ok, out, err) = console(
        "SELECT ?pen\nWHERE { ?pen a :Pen ; :isIn ?cup }\n\nformat csv\nSELECT (COUNT(*) AS ?n)\nWHERE { ?x a :Cup };\n",
    );
    assert!(ok, "{err}");
    assert!(out.contains("pen_a") && out.contains("2 rows"), "{out}");
    assert!(out.replace("\r", "").contains("n\n2"), "{out}");
}

#[test]
fn commands_fork_change_describe_diff_and_reg() {
    let script = "agents\nfork plan\nuse plan\nremove pen_a isIn cup_d\nadd pen_a isIn cup_e\nreg pen_a\nuse robot\nreg pen_a context ?0 isIn ?1 symbols ?1=cup_d\ndescribe cup_d\ndiff robot plan pen_a\ntime\nquit\nagents\n";
    let (ok, out, err) = console(script);
    assert!(ok, "{err}");
    assert!(out.contains("* robot"));
    assert!(out.contains("forked `robot` into `plan`"));
    assert!(
        out.contains("no expression singles out `pen_a`: distractors pen_b"),
        "{out}"
    );
    assert!(out.contains("?1 hasColor blue"), "{out}");
    assert!(
        out.contains("hasIn pen_a (direct, Inverse from pen_a isIn cup_d)"),
        "{out}"
    );
    assert!(
        out.contains("+ pen_a isIn cup_d") && out.contains("- pen_a isIn cup_e"),
        "{out}"
    );
    assert!(out.contains("last command:"));
    // quit stops reading: the second `agents` never runs
    assert_eq!(
        out.matches("* robot").count() + out.matches("* plan").count(),
        1,
        "{out}"
    );
}

#[test]
fn errors_show_the_position_and_the_console_keeps_going_but_exits_non_zero() {
    let (ok, out, err) = console(
        "SELECT ?x WHERE { ?x a :Cup ;\nbogus\nuse nobody\nSELECT ?c WHERE { ?c a :Cup };\n",
    );
    assert!(!ok);
    assert!(
        err.contains("error at line 1, column ") && err.contains('^'),
        "{err}"
    );
    assert!(err.contains("unknown command `bogus`"));
    assert!(err.contains("unknown agent `nobody`"));
    assert!(out.contains("cup_d"), "the console kept going: {out}");
    assert!(err.contains("3 command(s) failed"), "{err}");
}

#[test]
fn updates_go_through_the_write_path() {
    let (ok, out, err) =
        console("INSERT DATA { :pen_c :isIn :cup_e };\nASK { :cup_e :hasIn :pen_c };\n");
    assert!(ok, "{err}");
    assert!(out.contains("now at version 2"), "{out}");
    assert!(out.to_lowercase().contains("true"), "{out}");
}

// ------------------------------------------------------------ client mode

/// A `kbreg serve` on the bundled sorting scene, killed on drop.
struct Server {
    child: std::process::Child,
    addr: String,
}

impl Server {
    fn start() -> Server {
        Server::with(&[])
    }

    /// `kbreg serve` in memory, with `extra` arguments.
    fn with(extra: &[&str]) -> Server {
        use std::io::BufRead;
        let mut child = Command::new(env!("CARGO_BIN_EXE_kbreg"))
            .args(["serve", "--addr", "127.0.0.1:0", "--in-memory"])
            .args(extra)
            .env("RUST_LOG", "warn")
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .unwrap();
        let mut line = String::new();
        std::io::BufReader::new(child.stdout.take().unwrap())
            .read_line(&mut line)
            .unwrap();
        let addr = line
            .trim()
            .strip_prefix("kbreg listening on ")
            .unwrap()
            .to_string();
        Server { child, addr }
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn run_console(args: &[&str], script: &str) -> (bool, String, String) {
    support::console(args, &[], script)
}

/// Output with what legitimately differs between two processes blanked: agent versions
/// (the server loads its files one by one) and REG timings.
fn normalised(text: &str) -> String {
    text.lines()
        .map(|line| {
            let mut line = line.to_string();
            if let Some(i) = line.find("version ") {
                let start = i + "version ".len();
                let end = line[start..]
                    .find(|c: char| !c.is_ascii_digit())
                    .map_or(line.len(), |e| start + e);
                line.replace_range(start..end, "N");
            }
            if let (Some(a), Some(b)) = (line.find(" nodes, "), line.find(" µs)")) {
                line.replace_range(a + " nodes, ".len()..b, "T");
            }
            line
        })
        .collect::<Vec<_>>()
        .join("\n")
}

const SORTING_SCRIPT: &str = "fork plan\nuse plan\nremove C8 isInArea area_black\nadd C8 isInArea area_red\n\
reg C2\nreg C8 context ?0 isInArea ?1 symbols ?1=area_red\ndiff robot plan C8\n\
SELECT ?c ?a WHERE { ?c :isInArea ?a } ORDER BY ?c LIMIT 3;\nformat csv\n\
SELECT ?c WHERE { ?c :hasColor :red } ORDER BY ?c;\nformat json\nASK { :C2 a :Cube };\nformat table\n\
CONSTRUCT { :C2 :isInArea ?a } WHERE { :C2 :isInArea ?a };\nINSERT DATA { :C1 :isOnTopOf :C2 };\n\
ASK { :C2 :isUnder :C1 };\ndescribe C1\ntime\n";

#[test]
fn client_mode_gives_the_embedded_output() {
    let server = Server::start();
    let (ok, remote, err) = run_console(&["--connect", &server.addr], SORTING_SCRIPT);
    assert!(ok, "{err}");
    let root = env!("CARGO_MANIFEST_DIR");
    let files: Vec<String> = [
        "ontologies/common/tabletop.ttl",
        "ontologies/sorting/table.ttl",
        "ontologies/sorting/scene.ttl",
    ]
    .iter()
    .map(|f| format!("{root}/{f}"))
    .collect();
    let mut args = vec!["--load"];
    args.extend(files.iter().map(String::as_str));
    let (ok, embedded, err) = run_console(&args, SORTING_SCRIPT);
    assert!(ok, "{err}");
    // both modes print the same, descriptions with their rules and premises included (but
    // for the time the last command took)
    let cut = |s: &str| {
        let n = normalised(s);
        n[..n.find("last command:").unwrap_or(n.len())].to_string()
    };
    assert_eq!(cut(&remote), cut(&embedded));
    for expected in [
        "forked `robot` into `plan`",
        "\"the cube with the digit 1 in the red area\"  cost 3",
        "+ C8 isInArea area_black",
        "- C8 isInArea area_red",
        "\"boolean\":true",
        "3 rows",
    ] {
        assert!(remote.contains(expected), "{expected}: {remote}");
    }
    assert!(remote.contains("C1 (agent plan, version"), "{remote}");
    assert!(remote.contains("→ isOnTopOf C2 (asserted)"), "{remote}");
    assert!(
        remote.contains("← isUnder C2 (direct, Inverse from C1 isOnTopOf C2)"),
        "{remote}"
    );
    assert!(remote.contains("last command:"));
    // the fork lives on in the server
    let (ok, out, err) = run_console(&["--connect", &server.addr, "--agent", "plan"], "agents\n");
    assert!(ok, "{err}");
    assert!(
        out.contains("* plan") && out.contains("  robot") && out.contains("  human_0"),
        "{out}"
    );
}

#[test]
fn client_mode_errors_keep_going_and_exit_non_zero() {
    let server = Server::start();
    let (ok, out, err) = run_console(
        &["--connect", &server.addr],
        "SELECT ?x WHERE { ?x a :Cube ;\nuse nobody\ndescribe nothing_here\nadd C1 isOnTop C2\nASK { :C1 a :Cube };\n",
    );
    assert!(!ok);
    assert!(
        err.contains("error at line 1, column ") && err.contains('^'),
        "{err}"
    );
    assert!(err.contains("unknown agent `nobody`"), "{err}");
    assert!(err.contains("nothing_here"), "{err}");
    assert!(err.contains("isOnTop"), "{err}");
    assert!(err.contains("4 command(s) failed"), "{err}");
    assert!(out.contains("true"), "the console kept going: {out}");
    // no server there
    drop(server);
    let (ok, _, err) = run_console(&["--connect", "127.0.0.1:1"], "agents\n");
    assert!(!ok);
    assert!(
        err.contains("cannot connect to kbreg serve at 127.0.0.1:1"),
        "{err}"
    );
}

#[test]
fn long_flat_queries_are_refused_and_the_console_goes_on() {
    let path = vec![":isIn"; 1532].join("/");
    let unions = vec!["{ ?s ?p ?o }"; 1024].join(" UNION ");
    let script = format!(
        "ASK {{ ?x {path} ?y }};\nASK {{ {unions} }};\nINSERT {{ :a :isIn :b }} WHERE {{ {unions} }};\nSELECT (COUNT(*) AS ?n) WHERE {{ ?x a :Cup }};\n"
    );
    let (ok, out, err) = console(&script);
    assert!(!ok, "the refusals make the exit status non-zero");
    assert_eq!(
        err.matches("too long").count() + err.matches("too large").count(),
        3,
        "{err}"
    );
    assert!(out.contains("1 row"), "the console went on: {out}");
}

/// The speaker and its partner face each other across two cubes, one near each.
const FACING: &str = r#"@prefix : <http://example.org/lab#> .
@prefix soma: <http://www.ease-crc.org/ont/SOMA.owl#> .
@prefix dul: <http://www.ontologydesignpatterns.org/ont/dul/DUL.owl#> .
@prefix knowrob: <http://knowrob.org/kb/knowrob.owl#> .
@prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .
:Cube rdfs:label "cube"@en .
:speaker a dul:PhysicalAgent ; soma:hasLocalization [ soma:hasSpaceRegion :speaker_pose ] .
:speaker_pose knowrob:translation "-1 0 1.6" ; knowrob:quaternion "0 0 0 1" .
:partner a dul:PhysicalAgent ; soma:hasLocalization [ soma:hasSpaceRegion :partner_pose ] .
:partner_pose knowrob:translation "1 0 1.6" ; knowrob:quaternion "0 0 1 0" .
:near_speaker a :Cube ; soma:hasLocalization [ soma:hasSpaceRegion :ns_pose ] ; soma:hasShape [ dul:hasRegion [ soma:hasDepth 0.05 ; soma:hasWidth 0.05 ; soma:hasHeight 0.05 ] ] .
:ns_pose knowrob:translation "-0.4 0 0.825" .
:near_partner a :Cube ; soma:hasLocalization [ soma:hasSpaceRegion :np_pose ] ; soma:hasShape [ dul:hasRegion [ soma:hasDepth 0.05 ; soma:hasWidth 0.05 ; soma:hasHeight 0.05 ] ] .
:np_pose knowrob:translation "0.4 0 0.825" .
"#;

#[test]
fn the_hearer_is_who_you_names() {
    let dir = std::env::temp_dir().join(format!("kbreg-console-hearer-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("facing.ttl");
    std::fs::write(&scene, FACING).unwrap();
    let script = "interpret the cube closest to you\nhearer partner\ninterpret the cube closest to you\n\
                  interpret the cube closest to me\nhearer none\n";
    let (ok, out, err) = run_console(
        &["--agent", "speaker", "--load", scene.to_str().unwrap()],
        script,
    );
    std::fs::remove_dir_all(&dir).ok();
    assert!(ok, "{err}");
    let resolved: Vec<&str> = out.lines().filter(|l| l.starts_with("resolved")).collect();
    assert_eq!(resolved.len(), 2, "{out}");
    // without a hearer "you" names no one: nothing is resolved, and the answer says why
    let first = out.lines().find(|l| l.starts_with("nothing")).unwrap_or("");
    assert!(first.contains("no hearer is given"), "{out}");
    assert!(resolved[0].starts_with("resolved: near_partner"), "{out}");
    assert!(resolved[1].starts_with("resolved: near_speaker"), "{out}");
    assert!(
        out.contains("\"you\" is now `partner`") && out.contains("no hearer"),
        "{out}"
    );
}

#[test]
fn the_console_speaks_in_a_style_and_learns_the_agents_habits_in_both_modes() {
    let scene = format!(
        "{}/ontologies/gre3d3/scene_07.ttl",
        env!("CARGO_MANIFEST_DIR")
    );
    let script = "reg b1\nstyle human\nreg b1\nstyle adapted\nreg b1\nlearn b1 the ball\nreg b1\n\
                  learn b1 the red cube\nstyle best\n";
    let server = Server::with(&["--agent", &format!("participant={scene}")]);
    let remote = run_console(
        &["--connect", &server.addr, "--agent", "participant"],
        script,
    );
    let embedded = run_console(&["--load", &scene, "--agent", "participant"], script);
    for (ok, out, err) in [&remote, &embedded] {
        assert!(!ok, "two commands fail");
        let said: Vec<&str> = out.lines().filter(|l| l.starts_with('"')).collect();
        // optimal, human, adapted before and after the agent was heard to leave colour out
        assert_eq!(
            said.iter()
                .map(|l| l.split("  ").next().unwrap())
                .collect::<Vec<_>>(),
            [
                "\"the ball\"",
                "\"the yellow ball\"",
                "\"the yellow ball\"",
                "\"the ball\""
            ],
            "{out}"
        );
        assert!(out.contains("habits from 1 descriptions"), "{out}");
        assert!(
            err.contains("`the red cube` cannot designate `b1`"),
            "{err}"
        );
        assert!(err.contains("style optimal|human|adapted"), "{err}");
    }
    assert_eq!(normalised(&remote.1), normalised(&embedded.1));
}
