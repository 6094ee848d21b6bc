//! Files handed over beside a file given as bytes: an OBJ's material library and its
//! textures, a `.gltf` file's `.bin` buffers and images, a JSON scene's meshes. A web page
//! receives a dropped folder's files as a flat list of names and bytes, with no folder to
//! read from, so a file's reference (`textures/wood.png`, `./model.bin`) is looked up among
//! them:
//!
//! 1. by its whole relative path (`./` and empty segments dropped, `\` read as `/`), for a
//!    caller that keeps the folder structure (`webkitRelativePath` without its first
//!    folder, or names chosen in code);
//! 2. else by its file name alone, the last segment, when exactly one companion has it (a
//!    drop flattens the folders: `textures/wood.png` arrives as `wood.png`).
//!
//! Two companions with the reference's file name and neither matching its whole path is an
//! error that names both, never a guess. References are checked by the readers before they
//! reach [`Companions::find`] ([`crate::texture_file::relative_path`]: no absolute paths,
//! schemes or `..`), as for files read from a folder.

/// The companion files of a file given as bytes, by name ([`crate::load_bytes_with`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct Companions<'a> {
    files: &'a [(&'a str, &'a [u8])],
    /// The folder references are relative to (`""`: the top).
    folder: &'a str,
}

impl<'a> Companions<'a> {
    /// No companions: every reference to another file is unreadable, as for
    /// [`crate::load_bytes`].
    pub const NONE: Companions<'static> = Companions {
        files: &[],
        folder: "",
    };

    /// The files `(name, bytes)`; a name may hold folders (`tex/a.png`).
    pub fn new(files: &'a [(&'a str, &'a [u8])]) -> Companions<'a> {
        Companions { files, folder: "" }
    }

    /// The same files, with references taken relative to `folder` (a mesh's own files, when
    /// a scene names it as `meshes/a.obj`: its `a.mtl` is `meshes/a.mtl`).
    pub fn in_folder<'b>(self, folder: &'b str) -> Companions<'b>
    where
        'a: 'b,
    {
        Companions {
            files: self.files,
            folder,
        }
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.files.is_empty()
    }

    /// The bytes of the companion that `reference` (a relative path as a model writes it)
    /// names; see the module docs for the rule. The error says what was looked for and
    /// among which files.
    pub fn find(&self, reference: &str) -> Result<&'a [u8], String> {
        let wanted = normalized(&format!("{}/{reference}", self.folder));
        if let Some((_, bytes)) = self.files.iter().find(|(n, _)| normalized(n) == wanted) {
            return Ok(bytes);
        }
        let base = file_name(&wanted);
        let same_name: Vec<_> = self
            .files
            .iter()
            .filter(|(n, _)| file_name(&normalized(n)) == base)
            .collect();
        match same_name.as_slice() {
            [(_, bytes)] => Ok(bytes),
            [] => Err(format!("not among the files given ({})", self.listing())),
            several => Err(format!(
                "more than one file has that name: {} (give the files their folders to tell them apart)",
                several
                    .iter()
                    .map(|(n, _)| format!("'{n}'"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )),
        }
    }

    /// The companions' names, for messages (the first eight, then a count).
    fn listing(&self) -> String {
        const SHOWN: usize = 8;
        if self.files.is_empty() {
            return "none".into();
        }
        let mut names: Vec<_> = self
            .files
            .iter()
            .take(SHOWN)
            .map(|(n, _)| n.to_string())
            .collect();
        if self.files.len() > SHOWN {
            names.push(format!("and {} more", self.files.len() - SHOWN));
        }
        names.join(", ")
    }
}

/// `reference` with `\` read as `/`, and `.` and empty segments dropped.
fn normalized(reference: &str) -> String {
    reference
        .split(['/', '\\'])
        .filter(|s| !s.is_empty() && *s != ".")
        .collect::<Vec<_>>()
        .join("/")
}

/// The last segment of a normalized path.
fn file_name(path: &str) -> &str {
    path.rsplit('/').next().unwrap_or(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_whole_path_wins_over_a_file_name() {
        let files = [("a/wood.png", &b"A"[..]), ("b/wood.png", &b"B"[..])];
        let c = Companions::new(&files);
        assert_eq!(c.find("b/wood.png").unwrap(), b"B");
        assert_eq!(c.find("./a//wood.png").unwrap(), b"A");
        assert_eq!(c.find("a\\wood.png").unwrap(), b"A");
        let err = c.find("textures/wood.png").unwrap_err();
        assert!(
            err.contains("'a/wood.png', 'b/wood.png'") && err.contains("folders"),
            "{err}"
        );
    }

    #[test]
    fn a_flattened_drop_is_found_by_file_name() {
        let files = [("model.bin", &b"bin"[..]), ("wood.png", &b"png"[..])];
        let c = Companions::new(&files);
        assert_eq!(c.find("textures/wood.png").unwrap(), b"png");
        assert_eq!(c.find("model.bin").unwrap(), b"bin");
        let err = c.find("model.mtl").unwrap_err();
        assert_eq!(err, "not among the files given (model.bin, wood.png)");
        assert!(Companions::NONE.find("x").unwrap_err().contains("(none)"));
    }

    #[test]
    fn references_in_a_folder_are_relative_to_it() {
        let files = [("a.mtl", &b"top"[..]), ("meshes/a.mtl", &b"inner"[..])];
        let c = Companions::new(&files);
        assert_eq!(c.find("a.mtl").unwrap(), b"top");
        assert_eq!(c.in_folder("meshes").find("a.mtl").unwrap(), b"inner");
        assert_eq!(c.in_folder("meshes").find("./a.mtl").unwrap(), b"inner");
    }

    #[test]
    fn a_long_listing_is_cut_with_a_count() {
        let names: Vec<String> = (0..11).map(|i| format!("f{i}.png")).collect();
        let files: Vec<(&str, &[u8])> = names.iter().map(|n| (n.as_str(), &b""[..])).collect();
        let err = Companions::new(&files).find("x.png").unwrap_err();
        assert!(err.ends_with("f7.png, and 3 more)"), "{err}");
    }
}
