//! A [`Report`] as Markdown pages: an index (the report's title, its summary and the list of
//! parts) and one page per part; a part longer than [`SPLIT_BYTES`] gets a page of its own
//! per section, its page keeping its introduction and the list of its sections.
//!
//! Layout, under the report's directory: `<index>.md`, and `<pages>/<part>.md`,
//! `<pages>/<part>-<section>.md` (the section's number, `8.2` → `8-2`).
//!
//! Entry points: [`Report::pages`], [`Report::markdown`], [`write_markdown`], and
//! [`check_links`], which parses written Markdown and lists every relative link or anchor
//! that does not resolve.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::document::{Block, FigureLink, Part};
use crate::{ReportError, Table, write_atomic};

/// A part whose single page would be longer than this (bytes) is split into one page per
/// section.
pub const SPLIT_BYTES: usize = 24_000;

/// The longest page the report aims for (bytes); [`check_links`]'s caller tests it.
pub const MAX_PAGE_BYTES: usize = 40_000;

/// A whole report: the index's file stem and title, the directory of the other pages, what
/// the index shows before the list of parts, and the parts.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Report {
    /// The index's file stem, such as `REPRODUCTION`.
    pub index: String,
    /// The directory of the part and section pages, such as `reproduction`.
    pub pages_dir: String,
    /// The title.
    pub title: String,
    /// The index's blocks (summary, verdicts), before the list of parts.
    pub intro: Vec<Block>,
    /// The parts, in order.
    pub parts: Vec<Part>,
}

/// Which page: the index, a part's page, or a section's page of a split part.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PageKind {
    /// The index.
    Index,
    /// The page of part `part`; `split`: its sections have pages of their own.
    Part {
        /// The part.
        part: usize,
        /// Its sections have pages of their own.
        split: bool,
    },
    /// The page of section `section` of part `part`.
    Section {
        /// The part.
        part: usize,
        /// The section.
        section: usize,
    },
}

/// One page: what it is, its path relative to the report's directory without extension
/// (`reproduction/treatments`), and its title.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PageRef {
    /// What it is.
    pub kind: PageKind,
    /// Its path without extension, relative to the report's directory.
    pub stem: String,
    /// Its title.
    pub title: String,
}

impl PageRef {
    /// How many directories below the report's directory the page lies.
    pub fn depth(&self) -> usize {
        self.stem.matches('/').count()
    }

    /// The prefix that leads from the page back to the report's directory (`""`, `"../"`).
    pub fn up(&self) -> String {
        "../".repeat(self.depth())
    }
}

/// The GitHub anchor of a heading: lower case, letters, digits, `-` and `_` kept, spaces to
/// `-`, everything else dropped.
pub fn anchor(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

/// The file-name part of a section title: its number with `-` for `.` (`8.2 …` → `8-2`),
/// or `k + 1` when it has none.
fn section_stem(title: &str, k: usize) -> String {
    let number: String = title
        .chars()
        .take_while(|c| c.is_ascii_digit() || *c == '.')
        .collect();
    let number = number.trim_matches('.');
    if number.is_empty() {
        (k + 1).to_string()
    } else {
        number.replace('.', "-")
    }
}

/// The Markdown of a table block: title and files, rows, notes.
pub fn table_markdown(out: &mut String, t: &Table) {
    let _ = writeln!(
        out,
        "**{}** (`tables/{}.csv`, `.parquet`, `.md`)\n\n{}",
        t.title,
        t.name,
        t.markdown_rows()
    );
    for n in &t.notes {
        let _ = writeln!(out, "- {n}");
    }
    out.push('\n');
}

/// The Markdown of a figure block, its paths prefixed by `up`.
fn figure_markdown(out: &mut String, f: &FigureLink, up: &str) {
    let _ = writeln!(
        out,
        "![{}]({up}{})\n\n*{}* ([SVG]({up}{}))\n",
        f.name, f.png, f.caption, f.svg
    );
}

/// The Markdown of `blocks` on a page reached by `up` from the report's directory.
pub fn blocks_markdown(out: &mut String, blocks: &[Block], up: &str) {
    for b in blocks {
        match b {
            Block::Text(t) => {
                out.push_str(t);
                if !out.ends_with('\n') {
                    out.push('\n');
                }
            }
            Block::Table(t) => table_markdown(out, t),
            Block::Figure(f) => figure_markdown(out, f, up),
            Block::Chart(_) => {}
        }
    }
}

/// The size of a part written as one page, for the split decision.
fn single_page_len(part: &Part) -> usize {
    let mut out = String::new();
    blocks_markdown(&mut out, &part.intro, "../");
    for s in &part.sections {
        blocks_markdown(&mut out, &s.blocks, "../");
    }
    out.len()
}

impl Report {
    /// Every page, in reading order: the index, then each part's page followed by its
    /// section pages when it is split.
    pub fn pages(&self) -> Vec<PageRef> {
        let mut out = vec![PageRef {
            kind: PageKind::Index,
            stem: self.index.clone(),
            title: self.title.clone(),
        }];
        for (p, part) in self.parts.iter().enumerate() {
            let split = part.sections.len() > 1 && single_page_len(part) > SPLIT_BYTES;
            out.push(PageRef {
                kind: PageKind::Part { part: p, split },
                stem: format!("{}/{}", self.pages_dir, part.slug),
                title: part.title.clone(),
            });
            if split {
                for (s, section) in part.sections.iter().enumerate() {
                    out.push(PageRef {
                        kind: PageKind::Section {
                            part: p,
                            section: s,
                        },
                        stem: format!(
                            "{}/{}-{}",
                            self.pages_dir,
                            part.slug,
                            section_stem(&section.title, s)
                        ),
                        title: section.title.clone(),
                    });
                }
            }
        }
        out
    }

    /// Where section `s` of part `p` is shown: its page, or an anchor of its part's page
    /// (path without extension, anchor).
    pub fn section_target(&self, pages: &[PageRef], p: usize, s: usize) -> (String, String) {
        let own = pages.iter().find(|r| {
            r.kind
                == PageKind::Section {
                    part: p,
                    section: s,
                }
        });
        match own {
            Some(r) => (r.stem.clone(), String::new()),
            None => (
                format!("{}/{}", self.pages_dir, self.parts[p].slug),
                anchor(&self.parts[p].sections[s].title),
            ),
        }
    }

    /// The pages of the report and the Markdown of each, in [`Report::pages`] order.
    pub fn markdown(&self) -> Vec<(PageRef, String)> {
        let pages = self.pages();
        pages
            .iter()
            .map(|page| (page.clone(), self.page_markdown(&pages, page)))
            .collect()
    }

    /// A link from `from` to the page `to` (paths without extension) and `anchor`.
    fn link(from: &PageRef, to: &str, anchor: &str) -> String {
        let mut l = format!("{}{to}.md", from.up());
        if !anchor.is_empty() {
            l.push('#');
            l.push_str(anchor);
        }
        l
    }

    fn page_markdown(&self, pages: &[PageRef], page: &PageRef) -> String {
        let up = page.up();
        let mut out = format!("# {}\n\n", page.title);
        let index = Self::link(page, &self.index, "");
        match page.kind {
            PageKind::Index => {
                blocks_markdown(&mut out, &self.intro, &up);
                out.push_str("## Contents\n\n");
                for (p, part) in self.parts.iter().enumerate() {
                    let stem = format!("{}/{}", self.pages_dir, part.slug);
                    let _ = writeln!(out, "- [{}]({})", part.title, Self::link(page, &stem, ""));
                    for (s, section) in part.sections.iter().enumerate() {
                        let (to, a) = self.section_target(pages, p, s);
                        let _ = writeln!(
                            out,
                            "  - [{}]({})",
                            section.title,
                            Self::link(page, &to, &a)
                        );
                    }
                }
                out.push('\n');
            }
            PageKind::Part { part: p, split } => {
                let part = &self.parts[p];
                let _ = writeln!(out, "[Index]({index})\n");
                blocks_markdown(&mut out, &part.intro, &up);
                if split {
                    out.push_str("Sections:\n\n");
                    for (s, section) in part.sections.iter().enumerate() {
                        let (to, a) = self.section_target(pages, p, s);
                        let _ =
                            writeln!(out, "- [{}]({})", section.title, Self::link(page, &to, &a));
                    }
                    out.push('\n');
                } else {
                    for section in &part.sections {
                        let _ = writeln!(out, "## {}\n", section.title);
                        blocks_markdown(&mut out, &section.blocks, &up);
                    }
                }
            }
            PageKind::Section {
                part: p,
                section: s,
            } => {
                let part = &self.parts[p];
                let part_stem = format!("{}/{}", self.pages_dir, part.slug);
                let _ = write!(
                    out,
                    "[Index]({index}) · [{}]({})",
                    part.title,
                    Self::link(page, &part_stem, "")
                );
                for (label, k) in [("previous", s.checked_sub(1)), ("next", Some(s + 1))] {
                    if let Some(k) = k.filter(|&k| k < part.sections.len()) {
                        let (to, a) = self.section_target(pages, p, k);
                        let _ = write!(
                            out,
                            " · {label}: [{}]({})",
                            part.sections[k].title,
                            Self::link(page, &to, &a)
                        );
                    }
                }
                out.push_str("\n\n");
                blocks_markdown(&mut out, &part.sections[s].blocks, &up);
            }
        }
        out
    }
}

/// Writes every page of `report` under `dir` (`<index>.md` and `<pages>/*.md`) and removes
/// the pages of `<pages>/` that the report no longer has; returns the files written.
pub fn write_markdown(report: &Report, dir: &Path) -> Result<Vec<PathBuf>, ReportError> {
    let mut written = Vec::new();
    for (page, text) in report.markdown() {
        let path = dir.join(format!("{}.md", page.stem));
        write_atomic(&path, text.as_bytes()).map_err(|source| ReportError::Io {
            path: path.clone(),
            source,
        })?;
        written.push(path);
    }
    let pages_dir = dir.join(&report.pages_dir);
    let keep: BTreeSet<&PathBuf> = written.iter().collect();
    if let Ok(entries) = std::fs::read_dir(&pages_dir) {
        for e in entries.flatten() {
            let path = e.path();
            if path.extension().is_some_and(|x| x == "md") && !keep.contains(&path) {
                std::fs::remove_file(&path).map_err(|source| ReportError::Io {
                    path: path.clone(),
                    source,
                })?;
            }
        }
    }
    Ok(written)
}

/// The anchors of the headings of a Markdown text (outside code fences), GitHub style:
/// a repeated heading gets `-1`, `-2`, ….
pub fn anchors(text: &str) -> BTreeSet<String> {
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    let mut out = BTreeSet::new();
    let mut fenced = false;
    for line in text.lines() {
        if line.starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced || !line.starts_with('#') {
            continue;
        }
        let heading = line.trim_start_matches('#');
        if !heading.starts_with(' ') {
            continue;
        }
        let a = anchor(heading);
        let k = seen.entry(a.clone()).or_insert(0);
        out.insert(if *k == 0 {
            a.clone()
        } else {
            format!("{a}-{k}")
        });
        *k += 1;
    }
    out
}

/// The targets of the inline links and images of a Markdown text: what stands between
/// `](` and the next `)`.
pub fn link_targets(text: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(i) = rest.find("](") {
        rest = &rest[i + 2..];
        if let Some(j) = rest.find(')') {
            out.push(&rest[..j]);
            rest = &rest[j..];
        }
    }
    out
}

/// Every relative link or anchor of the Markdown files `files` that does not resolve: a
/// missing file, or an anchor that is no heading of its (Markdown) target. External links
/// (`scheme:`) are not followed.
pub fn check_links(files: &[PathBuf]) -> Result<Vec<String>, ReportError> {
    let read = |path: &Path| {
        std::fs::read_to_string(path).map_err(|source| ReportError::Io {
            path: path.to_path_buf(),
            source,
        })
    };
    let mut problems = Vec::new();
    for file in files {
        let text = read(file)?;
        let dir = file.parent().unwrap_or(Path::new("."));
        for target in link_targets(&text) {
            if target.contains(':') {
                continue;
            }
            let (path, frag) = target.split_once('#').unwrap_or((target, ""));
            let resolved = if path.is_empty() {
                file.clone()
            } else {
                dir.join(path)
            };
            if !resolved.is_file() {
                problems.push(format!(
                    "{}: link `{target}`: no file {}",
                    file.display(),
                    resolved.display()
                ));
                continue;
            }
            if !frag.is_empty() {
                let ok = resolved.extension().is_some_and(|x| x == "md")
                    && anchors(&read(&resolved)?).contains(frag);
                if !ok {
                    problems.push(format!(
                        "{}: link `{target}`: no heading with anchor `{frag}` in {}",
                        file.display(),
                        resolved.display()
                    ));
                }
            }
        }
    }
    Ok(problems)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::{Doc, Section};

    fn report(long: usize) -> Report {
        let mut a = Doc::new("paper", "1. The paper");
        a.push_str("intro\n\n");
        a.section("1.1 First");
        a.push_str(&"x".repeat(long));
        a.push_str("\n\n");
        a.section("1.2 Second (Fig. 2)");
        a.push_str("two\n\n");
        let mut b = Part {
            slug: "own".into(),
            title: "2. Ours".into(),
            ..Part::default()
        };
        b.sections.push(Section {
            title: "Only".into(),
            blocks: vec![Block::Text("y\n".into())],
        });
        Report {
            index: "REPORT".into(),
            pages_dir: "report".into(),
            title: "A report".into(),
            intro: vec![Block::Text("summary\n\n".into())],
            parts: vec![a.finish(), b],
        }
    }

    #[test]
    fn anchors_follow_github_and_number_repeats() {
        assert_eq!(
            anchor(" 1. Convergence on the box (Section 3.1, Fig. 5)"),
            "1-convergence-on-the-box-section-31-fig-5"
        );
        assert_eq!(
            anchor("8.2 The treatment's own order"),
            "82-the-treatments-own-order"
        );
        let a = anchors("# A\n## A\n```\n# B\n```\n#C\n");
        assert_eq!(a.into_iter().collect::<Vec<_>>(), ["a", "a-1"]);
    }

    #[test]
    fn a_long_part_is_split_into_section_pages_and_every_link_resolves() {
        for (long, split) in [(10, false), (SPLIT_BYTES + 1, true)] {
            let r = report(long);
            let stems: Vec<String> = r.pages().into_iter().map(|p| p.stem).collect();
            let mut want = vec!["REPORT", "report/paper"];
            if split {
                want.extend(["report/paper-1-1", "report/paper-1-2"]);
            }
            want.push("report/own");
            assert_eq!(stems, want);
            let dir =
                std::env::temp_dir().join(format!("bcbench-pages-{}-{split}", std::process::id()));
            let _ = std::fs::remove_dir_all(&dir);
            std::fs::create_dir_all(dir.join("report")).unwrap();
            std::fs::write(dir.join("report/stale.md"), "old").unwrap();
            let files = write_markdown(&r, &dir).unwrap();
            assert!(!dir.join("report/stale.md").exists());
            assert_eq!(check_links(&files).unwrap(), Vec::<String>::new());
            let index = std::fs::read_to_string(&files[0]).unwrap();
            assert!(index.contains("summary"), "{index}");
            let second = if split {
                "report/paper-1-2.md"
            } else {
                "report/paper.md#12-second-fig-2"
            };
            assert!(index.contains(second), "{index}");
            // A broken link and a broken anchor are both found.
            std::fs::write(
                &files[1],
                "[a](nowhere.md) [b](own.md#nothing) [c](own.md#only)",
            )
            .unwrap();
            let problems = check_links(&files[1..2]).unwrap();
            assert_eq!(problems.len(), 2, "{problems:?}");
            let _ = std::fs::remove_dir_all(&dir);
        }
    }
}
