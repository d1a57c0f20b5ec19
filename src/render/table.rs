//! The building blocks of every one-page report: a [`Table`] whose numeric
//! columns share one number format ([`column`]: three significant figures,
//! one notation per column), and a [`Page`] of headings, paragraphs,
//! tables, lists and inline SVG plots, written as Markdown or as one
//! self-contained HTML file (inline CSS and SVG, no external reference).

use std::fmt::Write as _;

/// Significant figures of every number in a table.
pub const SIGNIFICANT: i32 = 3;

/// The text of every value of one column, in one notation: fixed point
/// when every non-zero magnitude lies in `[0.01, 1e5)` (as many decimals
/// as the smallest needs for [`SIGNIFICANT`] figures, at most 4), else
/// scientific with [`SIGNIFICANT`] figures (`9.51e-3`). An exact zero is
/// `0`, `None` is `-`, a value that is not finite is `failed`.
pub fn column(values: &[Option<f64>]) -> Vec<String> {
    let finite: Vec<f64> = values
        .iter()
        .flatten()
        .copied()
        .filter(|v| v.is_finite() && *v != 0.0)
        .map(f64::abs)
        .collect();
    let min = finite.iter().copied().fold(f64::INFINITY, f64::min);
    let max = finite.iter().copied().fold(0.0, f64::max);
    let scientific = !finite.is_empty() && (min < 0.01 || max >= 1e5);
    let decimals = if finite.is_empty() || scientific {
        0
    } else {
        (SIGNIFICANT - 1 - min.log10().floor() as i32).clamp(0, 4) as usize
    };
    values
        .iter()
        .map(|v| match v {
            None => "-".to_string(),
            Some(v) if !v.is_finite() => "failed".to_string(),
            Some(v) if *v == 0.0 => "0".to_string(),
            Some(v) if scientific => format!("{:.*e}", (SIGNIFICANT - 1) as usize, v),
            Some(v) => format!("{v:.decimals$}"),
        })
        .collect()
}

/// How a column is aligned.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Align {
    /// Text.
    Left,
    /// Numbers.
    Right,
}

/// A table: a header and rows of cells already formatted.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Table {
    /// Column headings.
    pub header: Vec<String>,
    /// Alignment of each column.
    pub align: Vec<Align>,
    /// Rows of cells.
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// A table with these columns (`(heading, alignment)`) and no rows.
    pub fn new(columns: &[(&str, Align)]) -> Table {
        Table {
            header: columns.iter().map(|(h, _)| h.to_string()).collect(),
            align: columns.iter().map(|(_, a)| *a).collect(),
            rows: vec![],
        }
    }

    /// Builds a table column by column: `columns` holds each column's
    /// heading, alignment and cells (all of one length).
    pub fn from_columns(columns: Vec<(String, Align, Vec<String>)>) -> Table {
        let n = columns.first().map_or(0, |c| c.2.len());
        Table {
            header: columns.iter().map(|c| c.0.clone()).collect(),
            align: columns.iter().map(|c| c.1).collect(),
            rows: (0..n)
                .map(|i| columns.iter().map(|c| c.2[i].clone()).collect())
                .collect(),
        }
    }

    /// The table in Markdown.
    pub fn markdown(&self) -> String {
        let cell = |s: &str| s.replace('|', "\\|").replace('\n', " ");
        let mut s = format!(
            "| {} |\n|{}|\n",
            self.header
                .iter()
                .map(|h| cell(h))
                .collect::<Vec<_>>()
                .join(" | "),
            self.align
                .iter()
                .map(|a| match a {
                    Align::Left => "---",
                    Align::Right => "---:",
                })
                .collect::<Vec<_>>()
                .join("|")
        );
        for r in &self.rows {
            let _ = writeln!(
                s,
                "| {} |",
                r.iter().map(|c| cell(c)).collect::<Vec<_>>().join(" | ")
            );
        }
        s
    }

    fn html(&self, s: &mut String) {
        s.push_str("<table>\n<thead><tr>");
        for h in &self.header {
            let _ = write!(s, "<th>{}</th>", escape(h));
        }
        s.push_str("</tr></thead>\n<tbody>\n");
        for r in &self.rows {
            s.push_str("<tr>");
            for (i, c) in r.iter().enumerate() {
                let class = match self.align.get(i) {
                    Some(Align::Right) => " class=\"num\"",
                    _ => "",
                };
                let _ = write!(s, "<td{class}>{}</td>", escape(c));
            }
            s.push_str("</tr>\n");
        }
        s.push_str("</tbody>\n</table>\n");
    }
}

/// One block of a page.
#[derive(Clone, Debug, PartialEq)]
pub enum Block {
    /// A heading of level 2 or 3.
    Heading(u8, String),
    /// A paragraph.
    Paragraph(String),
    /// A bulleted list.
    List(Vec<String>),
    /// A table.
    Table(Table),
    /// A plot: its title, the SVG text (inlined in HTML) and the file the
    /// Markdown links to.
    Svg {
        /// Caption.
        title: String,
        /// The SVG document.
        svg: String,
        /// File name of the plot beside the page.
        file: String,
    },
}

/// A page: a title, `key: value` metadata lines and blocks.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Page {
    /// Title.
    pub title: String,
    /// The metadata header, in order.
    pub header: Vec<(String, String)>,
    /// The body.
    pub blocks: Vec<Block>,
}

/// `s` with `&`, `<`, `>` and `"` escaped for HTML text and attributes.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// An SVG document as an element to inline in HTML: without the XML
/// prolog, a DOCTYPE or namespace declarations (HTML gives inline `svg`
/// its namespace), so the page names no URL.
pub fn inline_svg(svg: &str) -> String {
    let start = svg.find("<svg").unwrap_or(0);
    let body = &svg[start..];
    let head_end = body.find('>').map_or(body.len(), |i| i + 1);
    let (head, rest) = body.split_at(head_end);
    let mut head = head.to_string();
    for attr in ["xmlns:xlink", "xmlns"] {
        while let Some(i) = head.find(&format!(" {attr}=\"")) {
            let from = i + attr.len() + 3;
            let end = head[from..].find('"').map_or(head.len(), |j| from + j + 1);
            head.replace_range(i..end, "");
        }
    }
    format!("{head}{}", rest.trim_end())
}

const CSS: &str = "body{font-family:sans-serif;max-width:80em;margin:1em auto;padding:0 1em;color:#222}\
table{border-collapse:collapse;margin:0.5em 0 1em 0;font-size:0.9em}\
th,td{border:1px solid #bbb;padding:2px 6px;vertical-align:top}\
th{background:#eee;text-align:left}td.num{text-align:right;font-variant-numeric:tabular-nums}\
dl.meta{display:grid;grid-template-columns:max-content auto;gap:0 1em;font-size:0.9em}\
dl.meta dt{font-weight:bold}dl.meta dd{margin:0;word-break:break-all}\
figure{margin:1em 0}figure svg{max-width:100%;height:auto}\
@media print{body{max-width:none}}";

impl Page {
    /// The page in Markdown (plots as links to their files).
    pub fn markdown(&self) -> String {
        let mut s = format!("# {}\n\n", self.title);
        for (k, v) in &self.header {
            let _ = writeln!(s, "- **{k}**: {v}");
        }
        s + &blocks_markdown(&self.blocks)
    }

    /// The page as one HTML file: inline CSS, inline SVG, no external
    /// reference (it opens from disk). Written as well-formed XML (every
    /// element closed, attributes quoted) so an XML parser reads it too.
    pub fn html(&self) -> String {
        let mut s = format!(
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n<title>{}</title>\n<style>{CSS}</style>\n</head>\n<body>\n<h1>{}</h1>\n<dl class=\"meta\">\n",
            escape(&self.title),
            escape(&self.title)
        );
        for (k, v) in &self.header {
            let _ = writeln!(s, "<dt>{}</dt><dd>{}</dd>", escape(k), escape(v));
        }
        s.push_str("</dl>\n");
        for b in &self.blocks {
            match b {
                Block::Heading(level, t) => {
                    let l = (*level).clamp(2, 4);
                    let _ = writeln!(s, "<h{l}>{}</h{l}>", escape(t));
                }
                Block::Paragraph(t) => {
                    let _ = writeln!(s, "<p>{}</p>", escape(t));
                }
                Block::List(items) => {
                    s.push_str("<ul>\n");
                    for i in items {
                        let _ = writeln!(s, "<li>{}</li>", escape(i));
                    }
                    s.push_str("</ul>\n");
                }
                Block::Table(t) => t.html(&mut s),
                Block::Svg { title, svg, .. } => {
                    let _ = writeln!(
                        s,
                        "<figure>\n{}\n<figcaption>{}</figcaption>\n</figure>",
                        inline_svg(svg),
                        escape(title)
                    );
                }
            }
        }
        s.push_str("</body>\n</html>\n");
        s
    }
}

/// Blocks in Markdown, for a section inside another page (no title).
pub fn blocks_markdown(blocks: &[Block]) -> String {
    let mut s = String::new();
    for b in blocks {
        s.push('\n');
        match b {
            Block::Heading(level, t) => {
                let _ = writeln!(s, "{} {t}", "#".repeat(usize::from(*level).max(2)));
            }
            Block::Paragraph(t) => {
                let _ = writeln!(s, "{t}");
            }
            Block::List(items) => {
                for i in items {
                    let _ = writeln!(s, "- {i}");
                }
            }
            Block::Table(t) => s.push_str(&t.markdown()),
            Block::Svg { title, file, .. } => {
                let _ = writeln!(s, "![{title}]({file})");
            }
        }
    }
    s
}
