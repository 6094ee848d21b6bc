//! The README's pictures are what the commands beside them make (issue 33 item 15:
//! `docs/images/comb-line.png` had drifted a pixel from its command). Every `linesample render
//! … -o NAME.png` line of the README whose `NAME.png` is in `docs/images/` is run with this
//! build, and the two PNGs must decode to the same pixels, exactly: both are the same
//! deterministic render, encoded by the same function.
//!
//! To regenerate the pictures after a change that alters them on purpose, run this test with
//! `LINESAMPLE_REGENERATE_IMAGES=1`: it writes each command's PNG into `docs/images/` and
//! passes. On a mismatch the test writes the new picture beside the old one as
//! `target/readme-images/NAME.png`, to look at.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `(arguments after "linesample", the output's file name)` of the README's render lines
/// that write a PNG.
fn render_lines(readme: &str) -> Vec<(Vec<String>, String)> {
    readme
        .lines()
        .filter_map(|l| l.trim().strip_prefix("linesample render "))
        .filter_map(|rest| {
            let args: Vec<String> = rest.split_whitespace().map(String::from).collect();
            let k = args.iter().position(|a| a == "-o")?;
            let out = args.get(k + 1)?.clone();
            out.ends_with(".png").then_some((args, out))
        })
        .collect()
}

fn pixels(path: &Path) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

#[test]
fn the_readme_images_are_what_their_commands_make() {
    let root = root();
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let images = root.join("docs/images");
    let lines: Vec<_> = render_lines(&readme)
        .into_iter()
        .filter(|(_, out)| images.join(out).exists())
        .collect();
    assert!(
        lines.len() >= 4,
        "the README's pictures were found: {lines:?}"
    );
    let regenerate = std::env::var_os("LINESAMPLE_REGENERATE_IMAGES").is_some();
    let scratch = tempfile::tempdir().unwrap();
    let mut stale = vec![];
    for (args, out) in &lines {
        let k = args.iter().position(|a| a == "-o").unwrap();
        let mut args = args.clone();
        let made = scratch.path().join(out);
        args[k + 1] = made.to_string_lossy().into_owned();
        let status = Command::new(env!("CARGO_BIN_EXE_linesample"))
            .arg("render")
            .args(&args)
            .arg("-q")
            .status()
            .unwrap();
        assert!(status.success(), "linesample render {}", args.join(" "));
        let shown = images.join(out);
        if regenerate {
            std::fs::copy(&made, &shown).unwrap();
        } else if pixels(&made) != pixels(&shown) {
            let keep = root.join("target/readme-images");
            std::fs::create_dir_all(&keep).unwrap();
            std::fs::copy(&made, keep.join(out)).unwrap();
            stale.push(format!(
                "docs/images/{out} (new: target/readme-images/{out})"
            ));
        }
    }
    assert!(
        stale.is_empty(),
        "pictures that their README command no longer makes (LINESAMPLE_REGENERATE_IMAGES=1 \
         regenerates them): {stale:?}"
    );
}

#[test]
fn render_lines_are_read_with_their_output() {
    let lines = render_lines("x\n  linesample render builtin:comb --method regular -o c.png\nlinesample render a -o b.exr\n");
    assert_eq!(lines.len(), 1);
    assert_eq!(lines[0].1, "c.png");
    assert_eq!(lines[0].0[0], "builtin:comb");
}
