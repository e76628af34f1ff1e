//! Index pages: exact Markdown, escaped self-contained HTML, a whole staged report.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::PathBuf;

use agon_reports::{
    html_escape, Cell, HeatMap, Index, LinePlot, ReportDir, Section, Series, Table,
};

fn gains() -> Table {
    Table::from_rows(
        "Gains <K>",
        ["joint", "kp"],
        vec![vec![Cell::from("q1 & q2"), Cell::from(12.5)]],
    )
    .unwrap()
}

fn index() -> Index {
    Index::new("Design <report>").section(
        Section::new("Step \"response\"")
            .paragraph("Overshoot < 5 % & settling 0.4 s.")
            .figure("figs/step response.png", "Joint angles <q>")
            .table(gains()),
    )
}

#[test]
fn markdown_exact() {
    assert_eq!(
        index().to_markdown(),
        "# Design <report>\n\
         \n## Step \"response\"\n\
         \nOvershoot < 5 % & settling 0.4 s.\n\
         \n![Joint angles <q>](figs/step%20response.png)\n\
         \n*Joint angles <q>*\n\
         \n**Gains <K>**\n\n\
         | joint | kp |\n\
         | --- | ---: |\n\
         | q1 & q2 | 12.5 |\n"
    );
}

#[test]
fn html_escapes_everything_and_is_self_contained() {
    let html = index().to_html();
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(html.contains("<title>Design &lt;report&gt;</title>"));
    assert!(html.contains("<h2>Step &quot;response&quot;</h2>"));
    assert!(html.contains("<p>Overshoot &lt; 5 % &amp; settling 0.4 s.</p>"));
    assert!(html.contains("<img src=\"figs/step%20response.png\" alt=\"Joint angles &lt;q&gt;\">"));
    assert!(html.contains("<caption>Gains &lt;K&gt;</caption>"));
    assert!(html.contains("<td>q1 &amp; q2</td><td class=\"num\">12.5</td>"));
    // No unescaped user text and nothing fetched from elsewhere.
    assert!(!html.contains("<report>") && !html.contains("<q>") && !html.contains("<K>"));
    for external in [
        "http:",
        "https:",
        "<script ",
        "<link",
        "@import",
        "//",
        "fetch(",
        "XMLHttpRequest",
    ] {
        assert!(!html.contains(external), "found {external}");
    }
    // One inline script (the image check), no script loaded from a file.
    assert_eq!(html.matches("<script").count(), 1);
    assert_eq!(html.matches("<script>").count(), 1);
    assert!(html.contains("data-images-ok") && html.contains("naturalWidth"));
    // Without the files at hand, no sizes.
    assert!(!html.contains(" width=\""));
    assert_eq!(html_escape("a<b>&\"'"), "a&lt;b&gt;&amp;&quot;&#39;");
}

#[test]
fn whole_report_is_staged_and_committed() {
    let parent = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("agon-reports-index");
    let _ = std::fs::remove_dir_all(&parent);
    let out = parent.join("report");
    let dir = ReportDir::create(&agon_reports::Destination::new(&out, false).unwrap()).unwrap();
    let t: Vec<f64> = (0..50).map(|i| f64::from(i) * 0.02).collect();
    let plot = LinePlot::new("Step")
        .x_label("t [s]")
        .y_label("q [rad]")
        .series(Series::new(
            "q1",
            t.clone(),
            t.iter().map(|t| 1.0 - (-5.0 * t).exp()).collect(),
        ))
        .hline(1.0, "reference")
        .size(400, 260);
    dir.write_png_with("step.png", |p| plot.write_png(p))
        .unwrap();
    let map = HeatMap::new(
        "Margin",
        vec![0.0, 1.0, 2.0],
        vec![0.0, 1.0],
        vec![-1.0, 0.0, 1.0, -0.5, 0.5, f64::NAN],
    )
    .contour_zero("0")
    .size(300, 200);
    dir.write_png_with("margin.png", |p| map.write_png(p))
        .unwrap();
    let g = gains();
    dir.write("gains.csv", g.to_csv().as_bytes()).unwrap();
    dir.write("gains.json", g.to_json().as_bytes()).unwrap();
    Index::new("Report")
        .section(
            Section::new("Response")
                .figure("step.png", "Step")
                .figure("margin.png", "Margin")
                .table(g),
        )
        .write_to(&dir)
        .unwrap();
    dir.commit().unwrap();
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "gains.csv",
            "gains.json",
            "index.html",
            "index.md",
            "margin.png",
            "run-info.json",
            "step.png"
        ]
    );
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    // The sizes the plots were given (`.size(400, 260)`, `.size(300, 200)`), read back
    // from the PNGs.
    assert!(html.contains("<img src=\"step.png\" width=\"400\" height=\"260\" alt=\"Step\">"));
    assert!(html.contains("<img src=\"margin.png\" width=\"300\" height=\"200\" alt=\"Margin\">"));
}

#[test]
fn an_index_never_references_a_missing_or_non_png_figure() {
    let parent = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("agon-reports-index-bad");
    let _ = std::fs::remove_dir_all(&parent);
    std::fs::create_dir_all(&parent).unwrap();
    let index = Index::new("Report").section(Section::new("Figures").figure("f.png", "F"));
    let missing = index.write_into(&parent).unwrap_err().to_string();
    assert!(missing.contains("f.png"), "{missing}");
    std::fs::write(parent.join("f.png"), b"GIF89a, not a PNG at all.").unwrap();
    let not_png = index.write_into(&parent).unwrap_err().to_string();
    assert!(not_png.contains("not a PNG"), "{not_png}");
    assert!(!parent.join("index.html").exists() && !parent.join("index.md").exists());
}
