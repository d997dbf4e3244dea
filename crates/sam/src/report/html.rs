//! The report's HTML: one self-contained page of headed sections, preformatted text and
//! inline SVG figures.

use std::fmt::Write;

/// A part of the HTML report.
#[derive(Debug, Clone, PartialEq)]
pub enum Section {
    /// Preformatted text (escaped), under a heading.
    Text(String, String),
    /// An inline SVG figure, under a heading.
    Figure(String, String),
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// A self-contained HTML page: no scripts, no style sheets or images from elsewhere; the
/// figures are inline SVG, so the page opens offline.
pub fn html_page(title: &str, sections: &[Section]) -> String {
    let mut s = String::new();
    let _ = write!(
        s,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{}</title>\n\
         <style>\nbody {{ font-family: sans-serif; margin: 2em auto; max-width: 1450px; color: #222; }}\n\
         pre {{ background: #f6f6f6; padding: 0.8em; overflow-x: auto; }}\n\
         figure {{ margin: 0; }} figure svg {{ width: 100%; height: auto; }}\n</style>\n</head>\n<body>\n\
         <h1>{}</h1>\n",
        escape(title),
        escape(title)
    );
    for section in sections {
        match section {
            Section::Text(heading, text) => {
                let _ = write!(
                    s,
                    "<h2>{}</h2>\n<pre>{}</pre>\n",
                    escape(heading),
                    escape(text)
                );
            }
            Section::Figure(heading, svg) => {
                let _ = write!(
                    s,
                    "<h2>{}</h2>\n<figure>\n{svg}\n</figure>\n",
                    escape(heading)
                );
            }
        }
    }
    s.push_str("</body>\n</html>\n");
    s
}
