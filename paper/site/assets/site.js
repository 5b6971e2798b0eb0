// The report site's own script: every table sortable (click a header; again to reverse) and
// filterable (rows containing every word typed), every chart drawn with uPlot (hover names
// the case, drag zooms, double click resets). No network, no other library.
(function () {
  "use strict";

  // The sort key of a cell: its data-v value when it has one (empty: missing), else its text
  // as a number when it reads as one, else its lower-case text. Missing values sort last.
  function key(cell) {
    var v = cell.getAttribute("data-v");
    if (v !== null) return v === "" ? null : parseFloat(v);
    var t = cell.textContent.trim();
    if (t === "" || t === "–" || t === "-") return null;
    var n = parseFloat(t.replace(/\u2212/g, "-"));
    if (/^[-+\u2212]?(\d|\.\d)/.test(t) && isFinite(n)) return n;
    return t.toLowerCase();
  }

  function compare(x, y) {
    if (x === null && y === null) return 0;
    if (x === null) return 1;
    if (y === null) return -1;
    if (typeof x !== typeof y) return typeof x === "number" ? -1 : 1;
    return x < y ? -1 : x > y ? 1 : 0;
  }

  function sortBy(table, col, th) {
    var body = table.tBodies[0];
    var dir = th.getAttribute("aria-sort") === "ascending" ? -1 : 1;
    var heads = table.tHead.rows[0].cells;
    for (var i = 0; i < heads.length; i++) heads[i].removeAttribute("aria-sort");
    th.setAttribute("aria-sort", dir === 1 ? "ascending" : "descending");
    var rows = Array.prototype.slice.call(body.rows);
    var keyed = rows.map(function (r, i) {
      return { row: r, key: key(r.cells[col]), i: i };
    });
    keyed.sort(function (a, b) {
      var c = compare(a.key, b.key);
      // Missing values stay last in both directions; ties keep their order.
      if (a.key === null || b.key === null) return c || a.i - b.i;
      return c * dir || a.i - b.i;
    });
    keyed.forEach(function (k) {
      body.appendChild(k.row);
    });
  }

  function filter(table, text, count) {
    var words = text.toLowerCase().split(/\s+/).filter(Boolean);
    var rows = table.tBodies[0].rows;
    var shown = 0;
    for (var i = 0; i < rows.length; i++) {
      var t = rows[i].textContent.toLowerCase();
      var ok = words.every(function (w) {
        return t.indexOf(w) >= 0;
      });
      rows[i].hidden = !ok;
      if (ok) shown++;
    }
    count.textContent = shown + " of " + rows.length + " rows";
  }

  function enhanceTable(table) {
    if (!table.tHead || !table.tBodies.length) return;
    var bar = document.createElement("div");
    bar.className = "table-tools";
    var input = document.createElement("input");
    input.type = "search";
    input.placeholder = "filter rows";
    input.className = "table-filter";
    var count = document.createElement("span");
    count.className = "table-count";
    bar.appendChild(input);
    bar.appendChild(count);
    table.parentNode.insertBefore(bar, table);
    input.addEventListener("input", function () {
      filter(table, input.value, count);
    });
    filter(table, "", count);
    var heads = table.tHead.rows[0].cells;
    Array.prototype.forEach.call(heads, function (th, col) {
      th.tabIndex = 0;
      th.title = "sort by this column";
      var go = function () {
        sortBy(table, col, th);
      };
      th.addEventListener("click", go);
      th.addEventListener("keydown", function (e) {
        if (e.key === "Enter" || e.key === " ") {
          e.preventDefault();
          go();
        }
      });
    });
  }

  var COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b",
    "#e377c2", "#7f7f7f", "#bcbd22", "#17becf", "#393b79", "#637939"];

  function fmt(v) {
    if (v === null || v === undefined) return "–";
    var a = Math.abs(v);
    return a !== 0 && (a < 1e-3 || a >= 1e5) ? v.toExponential(3) : String(+v.toPrecision(4));
  }

  // Tick labels: uPlot passes null for the ticks it leaves unlabelled.
  function ticks(u, vs) {
    return vs.map(function (v) { return v === null || v === undefined ? "" : fmt(v); });
  }

  // uPlot's aligned data from the chart's series: one x slot per point (ascending x), each
  // series valued only at its own points, so that a cursor position names one case.
  function aligned(chart) {
    var all = [];
    chart.series.forEach(function (s, k) {
      s.points.forEach(function (p) {
        all.push({ s: k, p: p });
      });
    });
    all.sort(function (a, b) {
      return a.p.x - b.p.x;
    });
    var data = [all.map(function (e) { return e.p.x; })];
    chart.series.forEach(function (s, k) {
      data.push(all.map(function (e) { return e.s === k ? e.p.y : null; }));
    });
    return { data: data, cases: all };
  }

  // The range of a log x axis: the data (or a drag's selection) padded by 5 % of its span in
  // log space. uPlot passes a drag's x selection through the scale's range function, and its
  // default for log axes widens every range to whole decades, which undoes a zoom inside one
  // decade.
  function logRange(u, min, max) {
    if (!(min > 0) || !(max > 0)) return uPlot.rangeLog(min > 0 ? min : 1, max > 0 ? max : 10, 10, true);
    var a = Math.log10(min), b = Math.log10(max), pad = Math.max((b - a) * 0.05, 0.02);
    return [Math.pow(10, a - pad), Math.pow(10, b + pad)];
  }

  function drawChart(fig) {
    var chart = JSON.parse(fig.querySelector(".chart-data").textContent);
    var host = fig.querySelector(".chart-host");
    var tip = document.createElement("div");
    tip.className = "chart-tip";
    tip.hidden = true;
    host.appendChild(tip);
    var a = aligned(chart);
    var series = [{ label: chart.x.label, value: function (u, v) { return fmt(v); } }];
    chart.series.forEach(function (s, k) {
      var c = COLOURS[k % COLOURS.length];
      series.push({
        label: s.label,
        stroke: c,
        width: chart.lines ? 1.5 : 0,
        spanGaps: true,
        paths: chart.lines ? undefined : function () { return null; },
        points: { show: true, size: 7, stroke: c, fill: c },
        value: function (u, v) { return fmt(v); },
      });
    });
    var opts = {
      title: chart.title,
      width: Math.min(900, Math.max(320, host.clientWidth || 800)),
      height: 420,
      scales: {
        x: chart.x.log ? { time: false, distr: 3, range: logRange } : { time: false, distr: 1 },
        y: { distr: chart.y.log ? 3 : 1 },
      },
      axes: [
        { label: chart.x.label, values: ticks },
        { label: chart.y.label, size: 70, values: ticks },
      ],
      cursor: { drag: { x: true, y: true, uni: 30 } },
      series: series,
      hooks: {
        setCursor: [function (u) {
          var i = u.cursor.idx;
          if (i === null || i === undefined || !a.cases[i]) {
            tip.hidden = true;
            return;
          }
          var e = a.cases[i];
          tip.textContent = chart.series[e.s].label + ": " + e.p.case + " (" +
            chart.x.label + " " + fmt(e.p.x) + ", " + chart.y.label + " " + fmt(e.p.y) + ")";
          tip.hidden = false;
        }],
      },
    };
    fig.uplot = new uPlot(opts, a.data, host);
  }

  document.querySelectorAll("main table").forEach(enhanceTable);
  if (typeof uPlot !== "undefined") {
    document.querySelectorAll("figure.chart").forEach(drawChart);
  }
})();
