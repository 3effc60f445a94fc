//! The console driven through stdin, as scripts and tests use it.

use std::io::Write;
use std::process::{Command, Stdio};

fn console(script: &str) -> (bool, String, String) {
    let root = env!("CARGO_MANIFEST_DIR");
    let mut child = Command::new(env!("CARGO_BIN_EXE_kbreg"))
        .args(["console", "--load"])
        .arg(format!("{root}/ontologies/common/tabletop.ttl"))
        .arg(format!("{root}/ontologies/examples/pens_and_cups.ttl"))
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(script.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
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
    assert!(err.contains("error at 1:") && err.contains('^'), "{err}");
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
