"""The report site (`bcbench report --html`) in a real headless browser.

Opens every page of a site from disk (no server), and checks that it loads without a script
error, that every table has its rows, that clicking a header sorts a table, that the filter
hides the rows without the typed text, and that the charts render (hover names a case, a drag
zooms). The compare page (`compare.html`, when the site has one) must be linked from the index,
have rows in its tables and sort one. Screenshots go to the output directory.

Usage: python3 test_site.py SITE_DIR OUT_DIR [CHROMIUM]
"""

import csv
import pathlib
import sys

from playwright.sync_api import TimeoutError as PlaywrightTimeout
from playwright.sync_api import sync_playwright


def column_keys(page, table, col):
    """The sort keys of column `col` of `table`, in row order (None: missing)."""
    return table.evaluate(
        """(t, col) => Array.from(t.tBodies[0].rows).map(r => {
            const c = r.cells[col];
            const v = c.getAttribute('data-v');
            if (v !== null) return v === '' ? null : parseFloat(v);
            const s = c.textContent.trim();
            return s === '' || s === '–' ? null : s.toLowerCase();
        })""",
        col,
    )


def check_sort(page, table):
    """Clicks the first header whose column is not already in order; the column must then be
    in ascending order, and clicking again must reverse it. Returns whether a column was
    sorted."""
    heads = table.locator("thead th")
    for col in range(heads.count()):
        keys = column_keys(page, table, col)
        present = [k for k in keys if k is not None]
        if len(set(map(str, present))) < 2 or len({type(k) for k in present}) > 1:
            continue
        if present == sorted(present):
            continue
        heads.nth(col).click()
        after = [k for k in column_keys(page, table, col) if k is not None]
        assert after == sorted(present), f"column {col} not ascending after a click: {after}"
        assert after != present, "sorting did not change the order"
        assert heads.nth(col).get_attribute("aria-sort") == "ascending"
        heads.nth(col).click()
        desc = [k for k in column_keys(page, table, col) if k is not None]
        assert desc == sorted(present, reverse=True), f"column {col} not descending: {desc}"
        return True
    return False


def check_filter(page, table):
    """Types a word of the first row into the table's filter: only rows containing it stay;
    a word no row contains hides them all; clearing shows them all again."""
    rows = table.locator("tbody tr")
    total = rows.count()
    if total == 0:
        return False
    words = [w for w in rows.first.inner_text().split() if len(w) > 2]
    if not words:
        return False
    word = words[0].lower()
    box = table.locator("xpath=preceding-sibling::div[@class='table-tools'][1]//input")
    box.fill(word)
    visible = table.locator("tbody tr:not([hidden])")
    assert 1 <= visible.count() <= total
    for i in range(visible.count()):
        assert word in visible.nth(i).text_content().lower()
    box.fill("no-row-has-this-text-zq")
    assert visible.count() == 0, "a filter matching nothing leaves rows"
    box.fill("")
    assert visible.count() == total
    return True


def check_chart(page, fig):
    """A chart renders a canvas, names a case on hover, and zooms on a drag."""
    canvas = fig.locator(".uplot canvas")
    canvas.wait_for(state="attached", timeout=10_000)
    fig.scroll_into_view_if_needed()
    box = canvas.bounding_box()
    assert box and box["width"] > 100 and box["height"] > 100, f"canvas {box}"
    drawn = canvas.evaluate(
        """c => { const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
                  let n = 0; for (let i = 0; i < d.length; i += 4) if (d[i + 3] > 0) n++;
                  return n; }"""
    )
    assert drawn > 1000, f"the canvas is blank ({drawn} painted pixels)"
    over = fig.locator(".u-over")
    ob = over.bounding_box()
    tip = fig.locator(".chart-tip")
    named = False
    for k in range(1, 40):
        page.mouse.move(ob["x"] + ob["width"] * k / 40, ob["y"] + ob["height"] / 2)
        if tip.is_visible() and ":" in tip.inner_text():
            named = True
            break
    assert named, "hovering the chart names no case"
    before = fig.evaluate("f => [f.uplot.scales.x.min, f.uplot.scales.x.max]")
    ob = over.bounding_box()  # hovering may have scrolled the page
    page.mouse.move(ob["x"] + ob["width"] * 0.3, ob["y"] + ob["height"] * 0.3)
    page.mouse.down()
    page.mouse.move(ob["x"] + ob["width"] * 0.6, ob["y"] + ob["height"] * 0.7, steps=8)
    page.mouse.up()
    # uPlot applies the selection on mouseup, but a loaded browser may paint it a frame later:
    # wait (up to 5 s) for the x range to shrink rather than reading it at once.
    width = before[1] - before[0]
    try:
        page.wait_for_function(
            "([f, w]) => f.uplot.scales.x.max - f.uplot.scales.x.min < w",
            arg=[fig.element_handle(), width],
            timeout=5_000,
        )
    except PlaywrightTimeout:
        pass  # the assertion below reports the ranges
    after = fig.evaluate("f => [f.uplot.scales.x.min, f.uplot.scales.x.max]")
    assert after != before and after[1] - after[0] < width, (
        f"the drag did not zoom the chart: x range {before} -> {after}"
    )


def main():
    site = pathlib.Path(sys.argv[1]).resolve()
    out = pathlib.Path(sys.argv[2])
    out.mkdir(parents=True, exist_ok=True)
    chromium = sys.argv[3] if len(sys.argv) > 3 else "/usr/bin/chromium"
    pages = sorted(site.glob("*.html"))
    assert (site / "index.html") in pages, f"no index.html in {site}"
    sorted_tables = filtered = charts = checked_tables = 0
    compared = False
    if (site / "compare.html") in pages:
        assert 'href="compare.html"' in (site / "index.html").read_text(), "compare.html unlinked"
    with sync_playwright() as p:
        browser = p.chromium.launch(
            executable_path=chromium, args=["--no-sandbox", "--disable-gpu"]
        )
        page = browser.new_page(viewport={"width": 1280, "height": 900})
        errors = []
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.on(
            "console",
            lambda m: errors.append(m.text) if m.type == "error" else None,
        )
        page.route("http*://**", lambda route: route.abort())
        for path in pages:
            page.goto(path.as_uri())
            page.wait_for_load_state("load")
            assert not errors, f"{path.name}: {errors}"
            tables = page.locator("main table")
            data = page.locator("figure.table")
            if path.name == "compare.html":
                # The comparison's tables have no files: each has rows, and one sorts.
                assert data.count() > 0, "compare.html has no table"
                for i in range(data.count()):
                    assert data.nth(i).locator("table tbody tr").count() > 0
                assert any(
                    check_sort(page, data.nth(i).locator("table")) for i in range(data.count())
                ), "no table of compare.html sorts"
                compared = True
            # Every table of the report has the rows of its CSV file.
            for i in range(data.count() if path.name != "compare.html" else 0):
                fig = data.nth(i)
                name = fig.get_attribute("id").removeprefix("table-")
                with open(site.parent / "tables" / f"{name}.csv", newline="") as f:
                    want = len(list(csv.reader(f))) - 1
                rows = fig.locator("table tbody tr").count()
                assert rows == want, f"{path.name}: table {name}: {rows} rows, the CSV {want}"
                checked_tables += 1
            for i in range(tables.count()):
                if check_sort(page, tables.nth(i)):
                    sorted_tables += 1
                    break
            for i in range(tables.count()):
                if check_filter(page, tables.nth(i)):
                    filtered += 1
                    break
            figs = page.locator("figure.chart")
            for i in range(figs.count()):
                check_chart(page, figs.nth(i))
                charts += 1
            if figs.count():
                figs.first.scroll_into_view_if_needed()
            page.screenshot(path=str(out / f"{path.stem}.png"), full_page=False)
            assert not errors, f"{path.name}: {errors}"
            print(f"ok {path.name}: {tables.count()} tables, {figs.count()} charts")
        browser.close()
    assert checked_tables > 0, "no table of the report on any page"
    assert sorted_tables > 0, "no table could be sorted"
    assert filtered > 0, "no table could be filtered"
    assert charts > 0, "no chart rendered"
    print(
        f"{len(pages)} pages{' (with compare.html)' if compared else ''}, {checked_tables} tables with their rows: sorted {sorted_tables}, filtered {filtered}, "
        f"{charts} charts rendered; screenshots in {out}"
    )


if __name__ == "__main__":
    main()
