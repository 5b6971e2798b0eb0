//! A [`Report`] as a static site: one HTML page per Markdown page ([`Report::pages`]), from
//! the same blocks, in one directory with its scripts beside it, so that it opens from disk
//! with no server and no network.
//!
//! - prose is Markdown rendered to HTML (pulldown-cmark);
//! - a [`Table`] becomes an HTML table of the same cells (numbers as the Markdown shows them,
//!   the full value kept for sorting); `site.js` makes every table sortable (click a header)
//!   and filterable (a search box above it);
//! - a figure shows its PNG and links the PNG and the SVG;
//! - a [`Chart`] is drawn by uPlot (vendored in `assets/`, MIT): hover names the case, drag
//!   zooms, a double click resets.
//!
//! Entry point: [`write_site`].

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use pulldown_cmark::{CowStr, Event, Options, Parser, Tag};

use crate::document::{Block, FigureLink};
use crate::pages::{PageKind, PageRef, Report};
use crate::{Cells, Chart, Comparison, ReportError, Table, write_atomic};

/// The vendored uPlot build, its stylesheet and its licence, and the site's own script and
/// stylesheet: `(file name, contents)`.
const ASSETS: [(&str, &str); 5] = [
    (
        "uPlot.iife.min.js",
        include_str!("../assets/uPlot.iife.min.js"),
    ),
    ("uPlot.min.css", include_str!("../assets/uPlot.min.css")),
    ("uPlot.LICENSE", include_str!("../assets/uPlot.LICENSE")),
    ("site.js", include_str!("../assets/site.js")),
    ("site.css", include_str!("../assets/site.css")),
];

/// Text with `&`, `<`, `>` and `"` escaped for HTML.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            c => out.push(c),
        }
    }
    out
}

/// The site's file name of a page: `index.html` for the index, else the last part of its
/// stem.
pub fn html_name(page: &PageRef) -> String {
    match page.kind {
        PageKind::Index => "index.html".into(),
        _ => format!(
            "{}.html",
            page.stem.rsplit('/').next().unwrap_or(&page.stem)
        ),
    }
}

/// Markdown prose as HTML; relative links into the report's directory (`figures/…`,
/// `tables/…`) are prefixed with `up`, and links to Markdown pages point at their HTML page.
fn prose(text: &str, up: &str) -> String {
    let fix = |dest: CowStr<'_>| -> CowStr<'static> {
        let d = dest.to_string();
        if d.contains(':') || d.starts_with('#') {
            return d.into();
        }
        let (path, frag) = d.split_once('#').unwrap_or((d.as_str(), ""));
        if let Some(stem) = path
            .strip_suffix(".md")
            .filter(|_| !path.starts_with("tables/"))
        {
            let name = stem.rsplit('/').next().unwrap_or(stem);
            let frag = if frag.is_empty() {
                String::new()
            } else {
                format!("#{frag}")
            };
            return format!("{name}.html{frag}").into();
        }
        format!("{up}{d}").into()
    };
    let events = Parser::new_ext(text, Options::ENABLE_TABLES).map(|e| match e {
        Event::Start(Tag::Link {
            link_type,
            dest_url,
            title,
            id,
        }) => Event::Start(Tag::Link {
            link_type,
            dest_url: fix(dest_url),
            title,
            id,
        }),
        Event::Start(Tag::Image {
            link_type,
            dest_url,
            title,
            id,
        }) => Event::Start(Tag::Image {
            link_type,
            dest_url: fix(dest_url),
            title,
            id,
        }),
        e => e,
    });
    let mut out = String::new();
    pulldown_cmark::html::push_html(&mut out, events);
    out
}

/// A table's HTML: its title and (with `files`) its files, the cells, the notes.
pub(crate) fn table_html(out: &mut String, t: &Table, up: &str, files: bool) {
    let links = if files {
        format!(
            " (<a href=\"{up}tables/{name}.csv\">CSV</a>, <a href=\"{up}tables/{name}.parquet\">\
             Parquet</a>, <a href=\"{up}tables/{name}.md\">Markdown</a>)",
            name = escape(&t.name)
        )
    } else {
        String::new()
    };
    let _ = write!(
        out,
        "<figure class=\"table\" id=\"table-{name}\"><figcaption><strong>{}</strong>{links}\
         </figcaption>\n<table class=\"data\"><thead><tr>",
        escape(&t.title),
        name = escape(&t.name),
    );
    for (name, cells) in &t.columns {
        let kind = if matches!(cells, Cells::Text(_)) {
            "text"
        } else {
            "number"
        };
        let _ = write!(out, "<th data-type=\"{kind}\">{}</th>", escape(name));
    }
    out.push_str("</tr></thead>\n<tbody>\n");
    for row in 0..t.height() {
        out.push_str("<tr>");
        for (_, cells) in &t.columns {
            match cells {
                Cells::Text(v) => {
                    let _ = write!(out, "<td>{}</td>", escape(&v[row]));
                }
                Cells::Float(v) => {
                    let (key, shown) = v[row].map_or((String::new(), "–".to_string()), |x| {
                        (format!("{x:e}"), crate::format_number(x))
                    });
                    let _ = write!(out, "<td data-v=\"{key}\">{shown}</td>");
                }
                Cells::Count(v) => {
                    let (key, shown) = v[row].map_or((String::new(), "–".to_string()), |c| {
                        (c.to_string(), c.to_string())
                    });
                    let _ = write!(out, "<td data-v=\"{key}\">{shown}</td>");
                }
            }
        }
        out.push_str("</tr>\n");
    }
    out.push_str("</tbody></table>\n");
    if !t.notes.is_empty() {
        out.push_str("<ul class=\"notes\">");
        for n in &t.notes {
            let _ = write!(out, "<li>{}</li>", prose_inline(n, up));
        }
        out.push_str("</ul>");
    }
    out.push_str("</figure>\n");
}

/// One line of Markdown as inline HTML (without the paragraph around it).
fn prose_inline(text: &str, up: &str) -> String {
    let html = prose(text, up);
    html.trim()
        .strip_prefix("<p>")
        .and_then(|s| s.strip_suffix("</p>"))
        .map_or(html.clone(), str::to_string)
}

fn figure_html(out: &mut String, f: &FigureLink, up: &str) {
    let _ = writeln!(
        out,
        "<figure class=\"figure\" id=\"figure-{name}\"><img src=\"{up}{png}\" alt=\"{name}\" \
         loading=\"lazy\"><figcaption>{} (<a href=\"{up}{png}\">PNG</a>, \
         <a href=\"{up}{svg}\">SVG</a>)</figcaption></figure>",
        prose_inline(&f.caption, up),
        name = escape(&f.name),
        png = escape(&f.png),
        svg = escape(&f.svg),
    );
}

/// A chart: its host element and its data as JSON (`</` escaped so that it cannot close the
/// script element).
fn chart_html(out: &mut String, c: &Chart) -> Result<(), serde_json::Error> {
    let json = serde_json::to_string(c)?.replace("</", "<\\/");
    let _ = writeln!(
        out,
        "<figure class=\"chart\" id=\"chart-{name}\"><div class=\"chart-host\"></div>\
         <figcaption>{} (hover a point for its case; drag to zoom, double-click to reset)\
         </figcaption><script type=\"application/json\" class=\"chart-data\">{json}</script>\
         </figure>",
        escape(&c.title),
        name = escape(&c.name),
    );
    Ok(())
}

fn blocks_html(out: &mut String, blocks: &[Block], up: &str) -> Result<(), serde_json::Error> {
    for b in blocks {
        match b {
            Block::Text(t) => out.push_str(&prose(t, up)),
            Block::Table(t) => table_html(out, t, up, true),
            Block::Figure(f) => figure_html(out, f, up),
            Block::Chart(c) => chart_html(out, c)?,
        }
    }
    Ok(())
}

/// A link to `page`, and `anchor` in it.
fn href(pages: &[PageRef], stem: &str, anchor: &str) -> String {
    let name = pages
        .iter()
        .find(|p| p.stem == stem)
        .map_or_else(|| "index.html".into(), html_name);
    if anchor.is_empty() {
        name
    } else {
        format!("{name}#{anchor}")
    }
}

/// An `<h2>` with the anchor the Markdown page gives the same heading.
fn heading(out: &mut String, level: u8, title: &str) {
    let _ = writeln!(
        out,
        "<h{level} id=\"{}\">{}</h{level}>",
        crate::pages::anchor(title),
        escape(title)
    );
}

/// The HTML of one page; `up` leads from the site's directory to the report's.
fn page_html(
    report: &Report,
    pages: &[PageRef],
    page: &PageRef,
    up: &str,
    compare: bool,
) -> Result<String, serde_json::Error> {
    let mut body = String::new();
    let mut nav = format!("<a href=\"index.html\">{}</a>", escape(&report.title));
    match page.kind {
        PageKind::Index => {
            blocks_html(&mut body, &report.intro, up)?;
            heading(&mut body, 2, "Contents");
            body.push_str("<ul class=\"contents\">\n");
            for (p, part) in report.parts.iter().enumerate() {
                let stem = format!("{}/{}", report.pages_dir, part.slug);
                let _ = write!(
                    body,
                    "<li><a href=\"{}\">{}</a><ul>",
                    href(pages, &stem, ""),
                    escape(&part.title)
                );
                for (s, section) in part.sections.iter().enumerate() {
                    let (to, a) = report.section_target(pages, p, s);
                    let _ = write!(
                        body,
                        "<li><a href=\"{}\">{}</a></li>",
                        href(pages, &to, &a),
                        escape(&section.title)
                    );
                }
                body.push_str("</ul></li>\n");
            }
            if compare {
                body.push_str(
                    "<li><a href=\"compare.html\">Compare runs</a>: two stored tags side \
                     by side</li>\n",
                );
            }
            body.push_str("</ul>\n");
        }
        PageKind::Part { part: p, split } => {
            let part = &report.parts[p];
            blocks_html(&mut body, &part.intro, up)?;
            if split {
                body.push_str("<p>Sections:</p><ul class=\"contents\">");
                for (s, section) in part.sections.iter().enumerate() {
                    let (to, a) = report.section_target(pages, p, s);
                    let _ = write!(
                        body,
                        "<li><a href=\"{}\">{}</a></li>",
                        href(pages, &to, &a),
                        escape(&section.title)
                    );
                }
                body.push_str("</ul>\n");
            } else {
                for section in &part.sections {
                    heading(&mut body, 2, &section.title);
                    blocks_html(&mut body, &section.blocks, up)?;
                }
            }
        }
        PageKind::Section {
            part: p,
            section: s,
        } => {
            let part = &report.parts[p];
            let stem = format!("{}/{}", report.pages_dir, part.slug);
            let _ = write!(
                nav,
                " · <a href=\"{}\">{}</a>",
                href(pages, &stem, ""),
                escape(&part.title)
            );
            for (label, k) in [("previous", s.checked_sub(1)), ("next", Some(s + 1))] {
                if let Some(k) = k.filter(|&k| k < part.sections.len()) {
                    let (to, a) = report.section_target(pages, p, k);
                    let _ = write!(
                        nav,
                        " · {label}: <a href=\"{}\">{}</a>",
                        href(pages, &to, &a),
                        escape(&part.sections[k].title)
                    );
                }
            }
            blocks_html(&mut body, &part.sections[s].blocks, up)?;
        }
    }
    if compare {
        nav.push_str(COMPARE_LINK);
    }
    Ok(document(&page.title, &nav, &body))
}

/// The navigation's link to the compare page.
const COMPARE_LINK: &str = " · <a href=\"compare.html\">Compare runs</a>";

/// A whole page: `title` (plain text), the navigation and the body (HTML), with the site's
/// scripts and stylesheets.
pub(crate) fn document(title: &str, nav: &str, body: &str) -> String {
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{title}</title>\n<link rel=\"stylesheet\" href=\"assets/uPlot.min.css\">\n\
         <link rel=\"stylesheet\" href=\"assets/site.css\">\n</head>\n<body>\n\
         <nav>{nav}</nav>\n<main>\n<h1>{title}</h1>\n{body}</main>\n\
         <script src=\"assets/uPlot.iife.min.js\"></script>\n\
         <script src=\"assets/site.js\"></script>\n</body>\n</html>\n",
        title = escape(title),
    )
}

/// Writes the site of `report` into `dir` (a directory of the report's directory, such as
/// `paper/site`): a page per Markdown page and `assets/`; pages the report no longer has are
/// removed. With `compare`, the site also gets `compare.html`
/// ([`crate::site_compare::compare_html`]), linked from every page's navigation and the
/// index; without, no page links to it and an old one is removed. Returns the pages written,
/// the index first (then the compare page).
pub fn write_site(
    report: &Report,
    dir: &Path,
    compare: Option<&Comparison>,
) -> Result<Vec<PathBuf>, ReportError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| ReportError::Io {
            path: path.clone(),
            source,
        }
    };
    let pages = report.pages();
    let up = "../";
    let mut written = Vec::new();
    for page in &pages {
        let path = dir.join(html_name(page));
        let html = page_html(report, &pages, page, up, compare.is_some()).map_err(|e| {
            ReportError::Io {
                path: path.clone(),
                source: std::io::Error::other(e),
            }
        })?;
        write_atomic(&path, html.as_bytes()).map_err(io(&path))?;
        written.push(path);
    }
    if let Some(c) = compare {
        let path = dir.join(crate::site_compare::COMPARE_PAGE);
        let html = crate::site_compare::compare_html(c, &report.title);
        write_atomic(&path, html.as_bytes()).map_err(io(&path))?;
        written.push(path);
    }
    for (name, text) in ASSETS {
        let path = dir.join("assets").join(name);
        write_atomic(&path, text.as_bytes()).map_err(io(&path))?;
    }
    if let Ok(entries) = std::fs::read_dir(dir) {
        for e in entries.flatten() {
            let path = e.path();
            if path.extension().is_some_and(|x| x == "html") && !written.contains(&path) {
                std::fs::remove_file(&path).map_err(io(&path))?;
            }
        }
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::{Doc, Part};
    use crate::{Chart, ChartSpec};

    #[test]
    fn every_page_has_its_tables_cells_links_and_chart_data() {
        let t = Table::new("t1", "Errors <per> grid")
            .text("method", vec!["a|b".into(), "c".into()])
            .float("l2", vec![Some(1.234_567e-3), None])
            .note("see `tables/t1.csv`");
        let mut d = Doc::new("part", "1. Part");
        d.section("1.1 One");
        d.push_str(
            "Some **prose** with ![img](figures/x.png).\n\n| a | b |\n|---|---|\n| 1 | 2 |\n",
        );
        d.table(&t);
        let spec = ChartSpec {
            x: ("l2", true),
            y: ("l2", true),
            series: &["method"],
            case: &["method"],
            lines: false,
        };
        d.chart(Chart::from_table(&t, "c1", "Chart </script>", spec).unwrap());
        let report = Report {
            index: "INDEX".into(),
            pages_dir: "pages".into(),
            title: "R".into(),
            intro: vec![Block::Text("summary\n".into())],
            parts: vec![
                d.finish(),
                Part {
                    slug: "empty".into(),
                    title: "2. Empty".into(),
                    ..Part::default()
                },
            ],
        };
        let dir = std::env::temp_dir().join(format!("bcbench-site-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("gone.html"), "old").unwrap();
        let files = write_site(&report, &dir, None).unwrap();
        assert!(!dir.join("gone.html").exists());
        assert!(dir.join("assets/uPlot.iife.min.js").is_file());
        let index = std::fs::read_to_string(&files[0]).unwrap();
        assert!(index.contains("href=\"part.html#11-one\""), "{index}");
        let part = std::fs::read_to_string(dir.join("part.html")).unwrap();
        assert!(
            part.contains("<td data-v=\"1.234567e-3\">0.001235</td>"),
            "{part}"
        );
        assert!(
            part.contains("<td>c</td><td data-v=\"\">–</td>") && part.contains("<td>a|b</td>"),
            "{part}"
        );
        assert!(part.contains("Errors &lt;per&gt; grid"), "{part}");
        assert!(part.contains("src=\"../figures/x.png\""), "{part}");
        assert!(
            part.contains("<table>"),
            "the prose table is a table: {part}"
        );
        assert!(part.contains("Chart &lt;/script&gt;"), "{part}");
        assert!(!part.contains("Chart </script>"), "{part}");
        assert!(part.contains("href=\"../tables/t1.csv\""), "{part}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
