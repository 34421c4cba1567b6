//! A small reader of the SVG that plotters writes: elements with their attributes, and a check
//! that the document is well formed (one `<svg>` root, every tag closed in order, attributes
//! quoted).
//!
//! Include it with `#[path = "support/svg.rs"] mod svg;`.

#![allow(dead_code)]

use std::collections::HashMap;

/// One element: its name and attributes (text content is not kept, except for `<text>`).
#[derive(Clone, Debug)]
pub struct Element {
    pub name: String,
    pub attrs: HashMap<String, String>,
    /// The character data up to the next tag (for `<text>`).
    pub text: String,
}

impl Element {
    pub fn attr(&self, k: &str) -> &str {
        self.attrs.get(k).map(String::as_str).unwrap_or("")
    }

    pub fn num(&self, k: &str) -> f64 {
        self.attr(k)
            .parse()
            .unwrap_or_else(|_| panic!("<{}> {k}={:?}", self.name, self.attr(k)))
    }

    /// The `points` of a polyline or polygon.
    pub fn points(&self) -> Vec<(f64, f64)> {
        self.attr("points")
            .split_whitespace()
            .map(|p| {
                let (x, y) = p.split_once(',').expect("x,y");
                (x.parse().unwrap(), y.parse().unwrap())
            })
            .collect()
    }

    /// The centre of a rect.
    pub fn rect_centre(&self) -> (f64, f64) {
        (
            self.num("x") + 0.5 * self.num("width"),
            self.num("y") + 0.5 * self.num("height"),
        )
    }
}

/// Parses `svg`, panicking with a message where it is not well formed.
pub fn parse(svg: &str) -> Vec<Element> {
    let mut out: Vec<Element> = Vec::new();
    let mut stack: Vec<String> = Vec::new();
    let mut rest = svg.trim_start();
    if rest.starts_with("<?xml") {
        let end = rest.find("?>").expect("unterminated XML declaration");
        rest = rest[end + 2..].trim_start();
    }
    let mut roots = 0;
    while let Some(open) = rest.find('<') {
        let text = &rest[..open];
        if let Some(last) = out.last_mut()
            && !stack.is_empty()
        {
            last.text.push_str(text);
        } else {
            assert!(text.trim().is_empty(), "text outside the root: {text:?}");
        }
        rest = &rest[open + 1..];
        let close = rest.find('>').expect("unterminated tag");
        let tag = &rest[..close];
        rest = &rest[close + 1..];
        if let Some(name) = tag.strip_prefix('/') {
            let top = stack.pop().expect("closing tag without an open one");
            assert_eq!(top, name.trim(), "mismatched closing tag");
            continue;
        }
        let self_closing = tag.ends_with('/');
        let tag = tag.trim_end_matches('/');
        let (name, mut attrs_text) = tag.split_once(char::is_whitespace).unwrap_or((tag, ""));
        let mut attrs = HashMap::new();
        loop {
            attrs_text = attrs_text.trim_start();
            if attrs_text.is_empty() {
                break;
            }
            let eq = attrs_text.find('=').expect("attribute without a value");
            let key = attrs_text[..eq].trim().to_string();
            let after = &attrs_text[eq + 1..];
            let quote = after.chars().next().expect("attribute value");
            assert!(quote == '"' || quote == '\'', "unquoted attribute {key}");
            let end = after[1..]
                .find(quote)
                .expect("unterminated attribute value");
            attrs.insert(key, after[1..1 + end].to_string());
            attrs_text = &after[end + 2..];
        }
        if stack.is_empty() {
            assert_eq!(name, "svg", "the root element must be <svg>");
            roots += 1;
        }
        out.push(Element {
            name: name.to_string(),
            attrs,
            text: String::new(),
        });
        if !self_closing {
            stack.push(name.to_string());
        }
    }
    assert!(rest.trim().is_empty(), "trailing text {rest:?}");
    assert!(stack.is_empty(), "unclosed tags: {stack:?}");
    assert_eq!(roots, 1, "one <svg> root");
    out
}

/// The elements called `name`.
pub fn all<'a>(els: &'a [Element], name: &str) -> Vec<&'a Element> {
    els.iter().filter(|e| e.name == name).collect()
}

/// `#rrggbb` of an RGB triple, as plotters writes colours.
pub fn hex(r: u8, g: u8, b: u8) -> String {
    format!("#{r:02X}{g:02X}{b:02X}")
}
