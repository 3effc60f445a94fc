//! The machine a benchmark ran on, for the report's header.

use serde::Serialize;

/// What the report says of the machine.
#[derive(Debug, Clone, Serialize)]
pub(super) struct Machine {
    /// CPU model (`model name` of /proc/cpuinfo).
    pub cpu: String,
    /// Logical processors listed in /proc/cpuinfo.
    pub logical_cpus: usize,
    /// Processors this process may use.
    pub available: usize,
    /// Memory, from /proc/meminfo.
    pub memory: String,
    /// Kernel release.
    pub kernel: String,
    /// Load average (1, 5, 15 min) when the run started: the machine may be shared.
    pub load_average: String,
    /// kbreg version, with the git commit when known.
    pub kbreg: String,
    /// `release` or `debug`.
    pub profile: String,
}

fn read(path: &str) -> String {
    std::fs::read_to_string(path).unwrap_or_default()
}

fn git(args: &[&str]) -> Option<String> {
    let out = std::process::Command::new("git")
        .args(["-C", env!("CARGO_MANIFEST_DIR")])
        .args(args)
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

impl Machine {
    /// Reads the machine's description (Linux /proc; "unknown" elsewhere).
    pub(super) fn detect() -> Machine {
        let cpuinfo = read("/proc/cpuinfo");
        let field = |name: &str| {
            cpuinfo
                .lines()
                .find(|l| l.starts_with(name))
                .and_then(|l| l.split_once(':'))
                .map(|(_, v)| v.trim().to_string())
        };
        let logical = cpuinfo
            .lines()
            .filter(|l| l.starts_with("processor"))
            .count();
        let memory = read("/proc/meminfo")
            .lines()
            .find(|l| l.starts_with("MemTotal"))
            .and_then(|l| l.split_whitespace().nth(1)?.parse::<f64>().ok())
            .map(|kb| format!("{:.1} GiB", kb / 1024.0 / 1024.0))
            .unwrap_or_else(|| "unknown".into());
        let load = read("/proc/loadavg")
            .split_whitespace()
            .take(3)
            .collect::<Vec<_>>()
            .join(" ");
        let commit = git(&["rev-parse", "--short", "HEAD"]).map(|c| {
            let dirty = git(&["status", "--porcelain", "--untracked-files=no"])
                .is_some_and(|s| !s.is_empty());
            if dirty { format!("{c}+changes") } else { c }
        });
        Machine {
            cpu: field("model name").unwrap_or_else(|| "unknown".into()),
            logical_cpus: logical,
            available: std::thread::available_parallelism()
                .map(|n| n.get())
                .unwrap_or(1),
            memory,
            kernel: read("/proc/sys/kernel/osrelease").trim().to_string(),
            load_average: if load.is_empty() {
                "unknown".into()
            } else {
                load
            },
            kbreg: match commit {
                Some(c) => format!("{} ({c})", env!("CARGO_PKG_VERSION")),
                None => env!("CARGO_PKG_VERSION").to_string(),
            },
            profile: if cfg!(debug_assertions) {
                "debug (figures not representative: build with --release)".into()
            } else {
                "release".into()
            },
        }
    }

    /// One markdown line.
    pub(super) fn markdown(&self) -> String {
        format!(
            "Machine: {}, {} logical CPUs ({} available to the run), {} memory, Linux {}; \
             load average at start {}. kbreg {}, {} build.",
            self.cpu,
            self.logical_cpus,
            self.available,
            self.memory,
            self.kernel,
            self.load_average,
            self.kbreg,
            self.profile
        )
    }
}
