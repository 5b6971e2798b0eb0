//! A report as data: parts made of sections, each a list of blocks (prose, tables, figures,
//! charts), built by the code of each part and rendered both as Markdown pages
//! ([`crate::pages`]) and as a static site ([`crate::site`]) from the same values.
//!
//! A part's code writes with a [`Doc`]: prose through `write!`/`push_str` as it would into a
//! `String`, a new section with [`Doc::section`], a table, figure or chart with
//! [`Doc::table`], [`Doc::figure`] and [`Doc::chart`].

use std::fmt;
use std::path::Path;

use crate::{Chart, FigureFile, Table};

/// A figure as the report links it: paths relative to the report's directory.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FigureLink {
    /// File stem, such as `fig5-convergence`.
    pub name: String,
    /// What it shows.
    pub caption: String,
    /// The PNG file, relative to the report's directory (`figures/<name>.png`).
    pub png: String,
    /// The SVG file, relative to the report's directory.
    pub svg: String,
}

impl FigureLink {
    /// The link of `figure`, its paths made relative to the report's directory `root`.
    pub fn of(figure: &FigureFile, root: &Path) -> Self {
        Self {
            name: figure.name.clone(),
            caption: figure.caption.clone(),
            png: relative(&figure.png, root),
            svg: relative(&figure.svg, root),
        }
    }
}

/// `path` relative to `base`, with `/` separators.
pub fn relative(path: &Path, base: &Path) -> String {
    let rel = path.strip_prefix(base).unwrap_or(path);
    rel.components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect::<Vec<_>>()
        .join("/")
}

/// One block of a section.
#[derive(Debug, Clone, PartialEq)]
pub enum Block {
    /// Markdown prose: paragraphs, lists, emphasis, and tables built as text.
    Text(String),
    /// A table of the report, shown with its title, its files and its notes.
    Table(Table),
    /// A figure: the PNG shown, the SVG linked.
    Figure(FigureLink),
    /// An interactive chart (the site only; the Markdown shows the figure instead).
    Chart(Chart),
}

/// A section of a part: its title (with its number, such as `8.2 The boundary treatment's
/// own order`) and its blocks.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Section {
    /// The title.
    pub title: String,
    /// The blocks, in order.
    pub blocks: Vec<Block>,
}

/// A part of the report: its slug (the stem of its page), its title, what comes before its
/// first section, and its sections.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Part {
    /// The stem of the part's page, such as `treatments`.
    pub slug: String,
    /// The title, such as `7. Which wall treatment?`.
    pub title: String,
    /// The blocks before the first section.
    pub intro: Vec<Block>,
    /// The sections.
    pub sections: Vec<Section>,
}

impl Part {
    /// Whether the part has nothing to show.
    pub fn is_empty(&self) -> bool {
        self.intro.is_empty() && self.sections.is_empty()
    }
}

/// Writes a part: prose goes to the last text block of the current section (or of the
/// intro, before the first [`Doc::section`]).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Doc {
    part: Part,
}

impl Doc {
    /// A part with `slug` and `title`, empty.
    pub fn new(slug: &str, title: &str) -> Self {
        Self {
            part: Part {
                slug: slug.into(),
                title: title.into(),
                ..Part::default()
            },
        }
    }

    fn blocks(&mut self) -> &mut Vec<Block> {
        match self.part.sections.last_mut() {
            Some(s) => &mut s.blocks,
            None => &mut self.part.intro,
        }
    }

    /// Appends prose.
    pub fn push_str(&mut self, text: &str) {
        if text.is_empty() {
            return;
        }
        let blocks = self.blocks();
        match blocks.last_mut() {
            Some(Block::Text(t)) => t.push_str(text),
            _ => blocks.push(Block::Text(text.to_string())),
        }
    }

    /// Appends one character of prose.
    pub fn push(&mut self, c: char) {
        self.push_str(c.encode_utf8(&mut [0; 4]));
    }

    /// Whether the prose written last ends with `suffix` (false after a table or figure).
    pub fn ends_with(&self, suffix: &str) -> bool {
        let blocks = match self.part.sections.last() {
            Some(s) => &s.blocks,
            None => &self.part.intro,
        };
        matches!(blocks.last(), Some(Block::Text(t)) if t.ends_with(suffix))
    }

    /// Starts the section titled `title`.
    pub fn section(&mut self, title: &str) {
        self.part.sections.push(Section {
            title: title.into(),
            blocks: Vec::new(),
        });
    }

    /// Appends `table`.
    pub fn table(&mut self, table: &Table) {
        self.blocks().push(Block::Table(table.clone()));
    }

    /// Appends `figure`.
    pub fn figure(&mut self, figure: FigureLink) {
        self.blocks().push(Block::Figure(figure));
    }

    /// Appends `chart`.
    pub fn chart(&mut self, chart: Chart) {
        self.blocks().push(Block::Chart(chart));
    }

    /// The part written.
    pub fn finish(self) -> Part {
        self.part
    }
}

impl fmt::Write for Doc {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        self.push_str(s);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::fmt::Write as _;

    #[test]
    fn prose_joins_the_current_section_and_blocks_keep_their_order() {
        let mut d = Doc::new("p", "1. P");
        d.push_str("intro ");
        let _ = write!(d, "{}", 1);
        d.section("1.1 A");
        d.push_str("a");
        d.table(&Table::new("t", "T"));
        d.push('b');
        assert!(d.ends_with("b"));
        let p = d.finish();
        assert_eq!(p.intro, vec![Block::Text("intro 1".into())]);
        assert_eq!(p.sections.len(), 1);
        assert_eq!(p.sections[0].blocks.len(), 3);
        assert!(matches!(&p.sections[0].blocks[2], Block::Text(t) if t == "b"));
    }
}
