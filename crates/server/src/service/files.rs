//! Which server-side files a client may name (`CreateAgent.paths`, `Load.paths`): none unless
//! the operator allowed directories (`kbreg serve --allow-load DIR`), and then only files
//! whose real path (symbolic links resolved) lies under one of them. A refusal never says
//! whether a path outside exists, and never quotes a file.

use kbreg_core::load;
use std::path::{Path, PathBuf};

/// The directories clients may load from, resolved once at startup.
#[derive(Debug, Clone, Default)]
pub struct AllowedDirs(Vec<PathBuf>);

impl AllowedDirs {
    /// The allowed directories; each must exist and be a directory.
    pub fn new(dirs: &[PathBuf]) -> std::io::Result<AllowedDirs> {
        let mut out = Vec::with_capacity(dirs.len());
        for d in dirs {
            let real = d.canonicalize()?;
            if !real.is_dir() {
                return Err(std::io::Error::new(
                    std::io::ErrorKind::NotADirectory,
                    format!("{} is not a directory", d.display()),
                ));
            }
            out.push(real);
        }
        Ok(AllowedDirs(out))
    }

    /// True when no directory is allowed (server-side loading is off).
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The files a request's `paths` stand for (directories expanded), each checked to lie
    /// under an allowed directory; the error names the first refused path by its position.
    pub fn resolve(&self, paths: &[String]) -> Result<Vec<PathBuf>, (usize, String)> {
        if self.0.is_empty() && !paths.is_empty() {
            return Err((
                0,
                "server-side files are not loaded unless the server was started with \
                 --allow-load DIR: send the document inline (documents)"
                    .into(),
            ));
        }
        let mut files = Vec::new();
        for (i, p) in paths.iter().enumerate() {
            let refused = || {
                (
                    i,
                    format!(
                        "`{}` is not a readable file or directory under an --allow-load directory",
                        super::clip(p)
                    ),
                )
            };
            let real = Path::new(p).canonicalize().map_err(|_| refused())?;
            if !self.allows(&real) {
                return Err(refused());
            }
            let expanded =
                load::expand_paths(std::slice::from_ref(&real)).map_err(|_| refused())?;
            for f in expanded {
                // a directory's entry may be a link to elsewhere
                let f = f.canonicalize().map_err(|_| refused())?;
                if !self.allows(&f) {
                    return Err(refused());
                }
                files.push(f);
            }
        }
        Ok(files)
    }

    /// True when a real path lies under an allowed directory (imports a load follows are
    /// checked with it too).
    pub fn allows(&self, real: &Path) -> bool {
        self.0.iter().any(|d| real.starts_with(d))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_files_under_allowed_directories() {
        let root = std::env::temp_dir().join(format!("kbreg-allow-{}", std::process::id()));
        let allowed = root.join("allowed");
        let outside = root.join("outside");
        std::fs::create_dir_all(&allowed).unwrap();
        std::fs::create_dir_all(&outside).unwrap();
        std::fs::write(allowed.join("a.ttl"), "").unwrap();
        std::fs::write(outside.join("secret.ttl"), "").unwrap();
        #[cfg(unix)]
        std::os::unix::fs::symlink(outside.join("secret.ttl"), allowed.join("link.ttl")).unwrap();
        let dirs = AllowedDirs::new(std::slice::from_ref(&allowed)).unwrap();
        let s = |p: &Path| p.display().to_string();
        assert_eq!(dirs.resolve(&[s(&allowed.join("a.ttl"))]).unwrap().len(), 1);
        for bad in [
            s(&outside.join("secret.ttl")),
            s(&allowed.join("../outside/secret.ttl")),
            "/proc/self/environ".to_string(),
            s(&allowed.join("missing.ttl")),
        ] {
            let (i, msg) = dirs
                .resolve(&[s(&allowed.join("a.ttl")), bad.clone()])
                .unwrap_err();
            assert_eq!(i, 1, "{bad}");
            assert!(msg.contains("--allow-load"), "{msg}");
        }
        // a directory whose entries link outside is refused
        #[cfg(unix)]
        assert!(dirs.resolve(&[s(&allowed)]).is_err());
        assert!(
            AllowedDirs::default()
                .resolve(&[s(&allowed.join("a.ttl"))])
                .is_err()
        );
        assert!(AllowedDirs::default().resolve(&[]).unwrap().is_empty());
        std::fs::remove_dir_all(&root).unwrap();
    }
}
