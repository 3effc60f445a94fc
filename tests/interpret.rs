//! Interpretation from the command line: `kbreg interpret` and the console's `interpret` /
//! `reply`, embedded and against a `kbreg serve` process.

use std::io::Write as _;
use std::process::{Command, Stdio};
mod support;
use support::Server;

fn kbreg(args: &[&str], stdin: &str) -> (i32, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_kbreg"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(stdin.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

const SORTING: [&str; 2] = ["ontologies/common/tabletop.ttl", "ontologies/sorting"];

#[test]
fn the_command_line_plays_a_dialogue_turn_by_turn() {
    let mut args = vec!["interpret", "--load"];
    args.extend(SORTING);
    args.extend([
        "--agent",
        "human_0",
        "the red cube with the digit 1",
        "--reply",
        "the one in the black area",
    ]);
    let (code, out, err) = kbreg(&args, "");
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = out.lines().filter(|l| !l.starts_with("  ")).collect();
    assert_eq!(
        lines,
        [
            "ambiguous between 2 candidates (C11, C2): Do you mean the cube in the black area or \
             the cube in the red area?",
            "resolved: C11"
        ]
    );
    // unresolved: exit status 2
    let mut args = vec!["interpret", "--load"];
    args.extend(SORTING);
    args.extend(["--", "the red cube"]);
    assert_eq!(kbreg(&args, "").0, 2);
    // JSON, one object per turn
    let mut args = vec!["interpret", "--load"];
    args.extend(SORTING);
    args.extend(["--json", "the yellow cube"]);
    let (code, out, _) = kbreg(&args, "");
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    assert_eq!(v["outcome"], "Resolved");
    assert_eq!(v["candidates"][0]["entity"], "C4");
}

#[test]
fn the_console_interprets_and_replies_in_both_modes() {
    let script =
        "interpret the red cube with the digit 1\nreply the one in the red area\nreply the first\n";
    let mut args = vec!["console", "--agent", "human_0", "--load"];
    args.extend(SORTING);
    let (code, embedded, _) = kbreg(&args, script);
    // the last reply has no question left to answer
    assert_eq!(code, 1);
    assert!(embedded.contains("resolved: C2"), "{embedded}");
    let server = Server::start(&[]);
    let (code, remote, _) = kbreg(
        &["console", "--connect", &server.grpc, "--agent", "human_0"],
        script,
    );
    assert_eq!(code, 1);
    assert_eq!(remote, embedded);
}
