//! The scorecard of a conformance run: one row per check and pair, as plain text or
//! Markdown, and the pass/fail status of the whole run.

use std::fmt::Write as _;

use super::{Bands, CheckKind, Judgement, Pair, Verdict};

/// The result of one check on one pair.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckResult {
    /// The method pair.
    pub pair: Pair,
    /// What the check measures.
    pub kind: CheckKind,
    /// Shape name (`box`, `triangle`, `polygon`).
    pub shape: String,
    /// Solution name (`quadratic`, `taylor-green`, `exp-sin`).
    pub solution: String,
    /// Boundary condition on every piece (`neumann`, `dirichlet`).
    pub bc: String,
    /// The measured figure, the verdict and the values behind them.
    pub judgement: Judgement,
}

impl CheckResult {
    /// The expected band of this check, as printed.
    pub fn band(&self, bands: &Bands) -> String {
        match self.kind {
            CheckKind::Patch => format!("exact < {:.0e}", bands.exact),
            CheckKind::Convergence => format!(">= {}", bands.min_order),
            CheckKind::Robustness => format!("< {}", bands.max_spread),
            CheckKind::Sharp => format!("< {}", bands.max_sharp_error),
        }
    }

    /// The measured figure, as printed (`-` when the runs did not get that far).
    pub fn figure(&self) -> String {
        match (self.kind, self.judgement.figure) {
            (_, None) => "-".into(),
            (CheckKind::Patch | CheckKind::Sharp, Some(v)) => format!("{v:.2e}"),
            (_, Some(v)) => format!("{v:.2}"),
        }
    }
}

/// How a scorecard is printed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum ReportFormat {
    /// Aligned columns for a terminal.
    #[default]
    Text,
    /// GitHub-flavoured Markdown tables.
    Markdown,
}

/// Tallies of a scorecard's verdicts.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Counts {
    /// Pass/fail checks that passed.
    pub passed: usize,
    /// Checks that failed (pass/fail checks off their band, or any check whose runs failed).
    pub failed: usize,
    /// Checks the treatment declines.
    pub skipped: usize,
    /// Graded checks within the exactness band.
    pub exact: usize,
    /// Graded checks above the exactness band.
    pub inexact: usize,
    /// Failed checks that a plugin of the pair declares as a known limitation.
    pub xfail: usize,
    /// Passed checks that a plugin of the pair declares as a known limitation.
    pub xpass: usize,
}

impl Counts {
    /// `P passed, F failed, S skipped, X xfail, Y xpass`: the verdicts, the grades aside.
    fn verdicts(&self) -> String {
        format!(
            "{} passed, {} failed, {} skipped, {} xfail, {} xpass",
            self.passed, self.failed, self.skipped, self.xfail, self.xpass
        )
    }
}

/// Every check of every pair, in battery order within pair order.
#[derive(Debug, Clone, PartialEq)]
pub struct Scorecard {
    /// The bands the checks were judged against.
    pub bands: Bands,
    /// The results.
    pub results: Vec<CheckResult>,
}

/// What the verdicts mean; printed under every scorecard.
fn legend(bands: &Bands) -> Vec<String> {
    vec![
        format!(
            "patch: relative L2 error (Eq. 29) for a quadratic pressure; a grade, not a pass/fail \
             check: `exact` below {:.0e} (the pair is consistent for quadratics), else `inexact`.",
            bands.exact
        ),
        format!(
            "convergence: least-squares order of the L2 error over the grids; `pass` at or \
             above {}.",
            bands.min_order
        ),
        format!(
            "robustness: max / median L2 error over seeds with perturbed particles; `pass` \
             below {}.",
            bands.max_spread
        ),
        "Every check FAILs if one of its runs does not solve to a finite error; `skipped` \
         means the treatment declines the problem (its capabilities, or an unsupported case), \
         with its reason. The run passes iff no check FAILs."
            .into(),
        "`xfail`: the check failed, and a plugin of the pair declares this failure as a known \
         limitation (in its Cargo.toml and README), with the reason and the numbers; it does not \
         fail the run. `xpass`: a declared check that passed; shown so that the declaration is \
         revisited, and it does not fail the run either."
            .into(),
    ]
}

impl Scorecard {
    /// Tallies of the verdicts.
    pub fn counts(&self) -> Counts {
        let mut c = Counts::default();
        for r in &self.results {
            match r.judgement.verdict {
                Verdict::Pass => c.passed += 1,
                Verdict::Fail(_) => c.failed += 1,
                Verdict::Skipped(_) => c.skipped += 1,
                Verdict::Exact => c.exact += 1,
                Verdict::Inexact => c.inexact += 1,
                Verdict::XFail { .. } => c.xfail += 1,
                Verdict::XPass { .. } => c.xpass += 1,
            }
        }
        c
    }

    /// Whether every supported check passed: no verdict is a failure.
    pub fn passed(&self) -> bool {
        self.results
            .iter()
            .all(|r| !r.judgement.verdict.is_failure())
    }

    /// The pairs, in order of first appearance.
    pub fn pairs(&self) -> Vec<Pair> {
        let mut out: Vec<Pair> = Vec::new();
        for r in &self.results {
            if !out.contains(&r.pair) {
                out.push(r.pair.clone());
            }
        }
        out
    }

    fn of(&self, pair: &Pair) -> impl Iterator<Item = &CheckResult> {
        self.results.iter().filter(move |r| &r.pair == pair)
    }

    fn totals(&self) -> String {
        let c = self.counts();
        format!(
            "{} checks on {} pair{}: {}; patch grade: {} exact, {} inexact",
            self.results.len(),
            self.pairs().len(),
            if self.pairs().len() == 1 { "" } else { "s" },
            c.verdicts(),
            c.exact,
            c.inexact
        )
    }

    fn pair_totals(&self, pair: &Pair) -> String {
        let part = Scorecard {
            bands: self.bands,
            results: self.of(pair).cloned().collect(),
        };
        let c = part.counts();
        format!(
            "{}; patch {}/{} exact",
            c.verdicts(),
            c.exact,
            c.exact + c.inexact
        )
    }

    fn status_line(&self) -> String {
        let c = self.counts();
        match (self.passed(), c.xfail) {
            (false, _) => "result: FAIL".into(),
            (true, 0) => "result: PASS (every supported check passed)".into(),
            (true, n) => format!(
                "result: PASS (every supported check passed, except {n} declared known \
                 limitation{} that failed as expected)",
                if n == 1 { "" } else { "s" }
            ),
        }
    }

    /// The scorecard in `format`.
    pub fn render(&self, format: ReportFormat) -> String {
        match format {
            ReportFormat::Text => self.text(),
            ReportFormat::Markdown => self.markdown(),
        }
    }

    /// Aligned text: one block per pair, reasons indented under their rows, then the legend,
    /// the totals and the overall result.
    pub fn text(&self) -> String {
        let mut out = String::new();
        let header = [
            "check", "shape", "solution", "bc", "figure", "measured", "band", "result",
        ];
        for pair in self.pairs() {
            let _ = writeln!(
                out,
                "\n{pair} (boundary `{}`, interior `{}`)",
                pair.boundary, pair.interior
            );
            let _ = writeln!(out, "  {}", row(&header.map(String::from)));
            for r in self.of(&pair) {
                let cells = [
                    r.kind.to_string(),
                    r.shape.clone(),
                    r.solution.clone(),
                    r.bc.clone(),
                    r.kind.figure_name().to_string(),
                    r.figure(),
                    r.band(&self.bands),
                    r.judgement.verdict.as_str().to_string(),
                ];
                let _ = writeln!(out, "  {}", row(&cells));
                if !r.judgement.detail.is_empty() {
                    let _ = writeln!(out, "      {}", r.judgement.detail);
                }
                if let Some(reason) = r.judgement.verdict.reason() {
                    let _ = writeln!(out, "      reason: {reason}");
                }
            }
            let _ = writeln!(out, "  {}", self.pair_totals(&pair));
        }
        let _ = writeln!(out, "\nlegend:");
        for line in legend(&self.bands) {
            let _ = writeln!(out, "  {line}");
        }
        let _ = writeln!(out, "\n{}", self.totals());
        let _ = writeln!(out, "{}", self.status_line());
        out
    }

    /// Markdown: one table per pair, then the legend, the totals and the overall result.
    pub fn markdown(&self) -> String {
        let mut out = String::from("# Conformance scorecard\n");
        for pair in self.pairs() {
            let _ = writeln!(
                out,
                "\n## `{pair}`\n\n{}\n\n| check | shape | solution | bc | figure | band | result | detail |\n|---|---|---|---|---:|---|---|---|",
                self.pair_totals(&pair)
            );
            for r in self.of(&pair) {
                let mut detail = r.judgement.detail.clone();
                if let Some(reason) = r.judgement.verdict.reason() {
                    if !detail.is_empty() {
                        detail.push_str("; ");
                    }
                    detail.push_str(&reason);
                }
                let _ = writeln!(
                    out,
                    "| {} | {} | {} | {} | {} {} | {} | {} | {} |",
                    r.kind,
                    r.shape,
                    r.solution,
                    r.bc,
                    r.kind.figure_name(),
                    r.figure(),
                    r.band(&self.bands),
                    r.judgement.verdict.as_str(),
                    escape(&detail)
                );
            }
        }
        let _ = writeln!(out, "\n## Legend\n");
        for line in legend(&self.bands) {
            let _ = writeln!(out, "- {line}");
        }
        let _ = writeln!(out, "\n{}\n\n**{}**", self.totals(), self.status_line());
        out
    }
}

/// Fixed column widths (the widest shape, solution and band names fit).
fn row(cells: &[String; 8]) -> String {
    let w = [12, 9, 13, 10, 11, 9, 13, 7];
    let mut s = String::new();
    for (cell, width) in cells.iter().zip(w) {
        let _ = write!(s, "{cell:<width$}");
        s.push(' ');
    }
    s.trim_end().to_string()
}

/// Keeps a table cell on one row.
fn escape(text: &str) -> String {
    text.replace('|', "\\|").replace('\n', " ")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn result(pair: &Pair, kind: CheckKind, figure: Option<f64>, verdict: Verdict) -> CheckResult {
        CheckResult {
            pair: pair.clone(),
            kind,
            shape: "box".into(),
            solution: "taylor-green".into(),
            bc: "neumann".into(),
            judgement: Judgement {
                figure,
                verdict,
                detail: "L2 1.00e-2 → 2.50e-3".into(),
            },
        }
    }

    fn card(last: Verdict) -> Scorecard {
        let a = Pair::new("lrbp", "ls");
        let b = Pair::new("ghost", "mps");
        Scorecard {
            bands: Bands::default(),
            results: vec![
                result(&a, CheckKind::Patch, Some(1.3e-14), Verdict::Exact),
                result(&a, CheckKind::Convergence, Some(1.93), Verdict::Pass),
                result(&b, CheckKind::Patch, Some(7.3e-3), Verdict::Inexact),
                result(
                    &b,
                    CheckKind::Robustness,
                    None,
                    Verdict::Skipped("`ghost` does not support Dirichlet pieces".into()),
                ),
                result(&b, CheckKind::Convergence, Some(0.02), last),
            ],
        }
    }

    #[test]
    fn passes_iff_no_check_fails() {
        let ok = card(Verdict::Pass);
        assert!(ok.passed(), "grades and skips do not fail a run");
        let bad = card(Verdict::Fail("order 0.02 is below 0.8".into()));
        assert!(!bad.passed());
        assert_eq!(
            bad.counts(),
            Counts {
                passed: 1,
                failed: 1,
                skipped: 1,
                exact: 1,
                inexact: 1,
                xfail: 0,
                xpass: 0,
            }
        );
        let empty = Scorecard {
            bands: Bands::default(),
            results: Vec::new(),
        };
        assert!(empty.passed());
    }

    #[test]
    fn text_has_rows_bands_reasons_legend_and_result() {
        let text = card(Verdict::Fail("order 0.02 is below 0.8".into())).text();
        assert!(
            text.contains("lrbp/ls (boundary `lrbp`, interior `ls`)"),
            "{text}"
        );
        let patch = text
            .lines()
            .find(|l| l.trim_start().starts_with("patch") && l.contains("1.30e-14"))
            .expect("the patch row");
        assert!(
            patch.contains("exact < 1e-8") && patch.trim_end().ends_with("exact"),
            "{patch}"
        );
        assert!(
            text.contains("convergence") && text.contains(">= 0.8"),
            "{text}"
        );
        assert!(text.contains("reason: `ghost` does not support Dirichlet pieces"));
        assert!(text.contains("reason: order 0.02 is below 0.8"));
        assert!(text.contains("legend:") && text.contains("a grade, not a pass/fail"));
        assert!(text.contains("5 checks on 2 pairs: 1 passed, 1 failed, 1 skipped"));
        assert!(text.trim_end().ends_with("result: FAIL"), "{text}");
        assert!(card(Verdict::Pass).text().contains("result: PASS"));
    }

    #[test]
    fn markdown_has_one_table_per_pair() {
        let md = card(Verdict::Pass).markdown();
        assert_eq!(md.matches("| check | shape |").count(), 2, "{md}");
        assert!(md.contains("## `ghost/mps`"));
        assert!(md.contains(
            "| robustness | box | taylor-green | neumann | max/median - | < 5 | skipped | L2 1.00e-2 → 2.50e-3; `ghost` does not support Dirichlet pieces |"
        ), "{md}");
        assert!(md.contains("**result: PASS"));
    }

    fn declared(verdict: Verdict) -> Scorecard {
        let mut card = card(Verdict::Pass);
        card.results.push(result(
            &Pair::new("mirror", "ls"),
            CheckKind::Robustness,
            Some(17.23),
            verdict,
        ));
        card
    }

    #[test]
    fn an_xfail_is_shown_with_its_reason_and_does_not_fail_the_run() {
        let card = declared(Verdict::XFail {
            failure: "seed 8 has 17.2 times the median error (limit 5)".into(),
            plugin: "mirror".into(),
            reason: "one-sided near-wall fits".into(),
            numbers: "max/median 17.2".into(),
        });
        assert!(card.passed());
        assert_eq!(card.counts().xfail, 1);
        assert_eq!(card.counts().failed, 0);
        let text = card.text();
        let row = text
            .lines()
            .find(|l| l.contains("17.23"))
            .expect("the robustness row");
        assert!(row.trim_end().ends_with("xfail"), "{row}");
        assert!(
            text.contains(
                "reason: seed 8 has 17.2 times the median error (limit 5); known limitation of \
                 `mirror`: one-sided near-wall fits (declared: max/median 17.2)"
            ),
            "{text}"
        );
        assert!(text.contains("1 xfail, 0 xpass"), "{text}");
        assert!(
            text.trim_end()
                .ends_with("except 1 declared known limitation that failed as expected)"),
            "{text}"
        );
        let md = card.markdown();
        assert!(md.contains("| xfail | L2 1.00e-2"), "{md}");
        assert!(md.contains("known limitation of `mirror`"), "{md}");
        assert!(md.contains("`xfail`: the check failed"), "{md}");
    }

    #[test]
    fn an_xpass_is_shown_and_does_not_fail_the_run() {
        let card = declared(Verdict::XPass {
            plugin: "mirror".into(),
            reason: "one-sided near-wall fits".into(),
        });
        assert!(card.passed());
        assert_eq!(card.counts().xpass, 1);
        let text = card.text();
        assert!(text.contains("reason: passed, but `mirror` declares it a known limitation"));
        assert!(text.contains("0 xfail, 1 xpass"), "{text}");
        assert!(
            text.trim_end()
                .ends_with("result: PASS (every supported check passed)")
        );
        // A real failure still fails the run beside an xfail.
        let mut bad = declared(Verdict::XFail {
            failure: "f".into(),
            plugin: "mirror".into(),
            reason: "r".into(),
            numbers: "n".into(),
        });
        bad.results[0].judgement.verdict = Verdict::Fail("order 0.1".into());
        assert!(!bad.passed());
        assert!(bad.text().trim_end().ends_with("result: FAIL"));
    }

    #[test]
    fn table_cells_stay_on_one_row() {
        assert_eq!(escape("a|b\nc"), "a\\|b c");
    }
}
