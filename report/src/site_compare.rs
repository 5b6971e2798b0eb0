//! The site's compare page: what moved between two stored runs, with the content of
//! `bcbench compare --format markdown` (the same header lines, tables and summary, from the
//! harness's [`comparison_tables`]), each table drawn by the site's own table rendering so
//! that it sorts and filters like every other table of the site.

use std::fmt::Write as _;

use bcbench_harness::{Comparison, comparison_header, comparison_summary, comparison_tables};

use crate::Table;
use crate::site::{document, escape, table_html};

/// The compare page's file name in the site's directory.
pub const COMPARE_PAGE: &str = "compare.html";

/// The tags of a side, or its name when it is not a tag.
fn side_name(side: &bcbench_harness::Side) -> String {
    let mut tags: Vec<&str> = side.runs.iter().filter_map(|r| r.tag.as_deref()).collect();
    tags.dedup();
    if tags.is_empty() {
        side.name.clone()
    } else {
        tags.join(", ")
    }
}

/// The HTML of the compare page of `c`; `title` is the report's (the navigation's link back
/// to the index).
pub fn compare_html(c: &Comparison, title: &str) -> String {
    let nav = format!(
        "<a href=\"index.html\">{}</a> · Compare runs",
        escape(title)
    );
    let mut body = String::new();
    let _ = writeln!(
        body,
        "<p class=\"compare-sides\">BASE <strong>{}</strong> against NEW <strong>{}</strong>: \
         the ratios are NEW/BASE.</p>",
        escape(&side_name(&c.base)),
        escape(&side_name(&c.new)),
    );
    body.push_str("<ul class=\"compare-header\">\n");
    for line in comparison_header(c, None) {
        let _ = writeln!(body, "<li>{}</li>", escape(&line));
    }
    body.push_str("</ul>\n");
    let _ = writeln!(
        body,
        "<p class=\"compare-summary\">{}</p>",
        escape(&comparison_summary(c))
    );
    for (k, t) in comparison_tables(c, None, false).into_iter().enumerate() {
        if t.rows.is_empty() {
            let _ = writeln!(body, "<p><strong>{}</strong>: (none)</p>", escape(&t.title));
            continue;
        }
        let mut table = Table::new(&format!("compare-{k}"), &t.title);
        for (j, name) in t.header.iter().enumerate() {
            let cells = t.rows.iter().map(|r| r.get(j).cloned().unwrap_or_default());
            table = table.text(name, cells.collect());
        }
        table_html(&mut body, &table, "../", false);
    }
    document(
        &format!(
            "Comparison: {} against {}",
            side_name(&c.base),
            side_name(&c.new)
        ),
        &nav,
        &body,
    )
}
