//! Where things are in the text of a score file: byte offsets of values by path, the path
//! around a byte offset, and line/column numbers.
//!
//! serde gives a document without positions, so semantic errors (an overlap, an unknown
//! posture) are located afterwards from the path of the offending value —
//! `tiers.vowel[2].start_s` — in the text itself: TOML through the spans of `toml`'s own
//! document tree ([`toml::de::DeTable`]), JSON through a small scanner over text that serde_json
//! has already read (so it never has to judge what is valid JSON; it stops quietly at anything
//! it does not understand).

use toml::Spanned;
use toml::de::{DeTable, DeValue};

/// One step of a path into a document.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum Step {
    /// A key of a table or object.
    Key(String),
    /// An element of an array, 0-based.
    Index(usize),
}

impl Step {
    /// A key step.
    pub fn key(k: &str) -> Step {
        Step::Key(k.to_owned())
    }
}

/// 1-based line and column (in characters) of byte `offset` of `text`.
pub(crate) fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let line = 1 + before.matches('\n').count();
    let column = 1 + before[line_start..].chars().count();
    (line, column)
}

/// Byte offset of the start of 1-based `line`, column `column` counted in bytes from 0 (as
/// serde_json reports positions), clamped to the text.
pub(crate) fn offset_of(text: &str, line: usize, column: usize) -> usize {
    let mut start = 0;
    for _ in 1..line {
        match text[start..].find('\n') {
            Some(i) => start += i + 1,
            None => return text.len(),
        }
    }
    (start + column).min(text.len())
}

/// What the JSON scanner reports at each step.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Event {
    /// An object key starts here.
    Key,
    /// A value starts here.
    Value,
}

/// Walks JSON `text`, calling `visit(event, path, offset)` at every key and at the start of
/// every value, in document order, until `visit` returns `true` (then it returns `true`) or the
/// text ends or stops being JSON (then `false`).
fn walk_json(text: &str, mut visit: impl FnMut(Event, &[Step], usize) -> bool) -> bool {
    enum Frame {
        Object,
        Array(usize),
    }
    let b = text.as_bytes();
    let mut pos = 0;
    let mut path: Vec<Step> = Vec::new();
    let mut frames: Vec<Frame> = Vec::new();
    let ws = |pos: &mut usize| {
        while matches!(b.get(*pos), Some(b' ' | b'\t' | b'\n' | b'\r')) {
            *pos += 1;
        }
    };
    // The end (exclusive) of the string literal starting at `start` (a `"`).
    let string_end = |start: usize| -> Option<usize> {
        let mut i = start + 1;
        loop {
            match b.get(i)? {
                b'"' => return Some(i + 1),
                b'\\' => i += 2,
                _ => i += 1,
            }
        }
    };
    // Reads a key at `pos` (after whitespace), pushes it, reports it, and eats the colon.
    // `None`: not JSON; `Some(true)`: `visit` asked to stop.
    let key = |pos: &mut usize,
               path: &mut Vec<Step>,
               visit: &mut dyn FnMut(Event, &[Step], usize) -> bool|
     -> Option<bool> {
        ws(pos);
        if b.get(*pos) != Some(&b'"') {
            return None;
        }
        let start = *pos;
        let end = string_end(start)?;
        let raw = &text[start..end];
        let name = serde_json::from_str::<String>(raw).unwrap_or_else(|_| raw.to_owned());
        path.push(Step::Key(name));
        if visit(Event::Key, path, start) {
            return Some(true);
        }
        *pos = end;
        ws(pos);
        if b.get(*pos) != Some(&b':') {
            return None;
        }
        *pos += 1;
        Some(false)
    };
    loop {
        // A value starts here.
        ws(&mut pos);
        if visit(Event::Value, &path, pos) {
            return true;
        }
        match b.get(pos) {
            None => return false,
            Some(b'{') => {
                pos += 1;
                ws(&mut pos);
                if b.get(pos) == Some(&b'}') {
                    pos += 1;
                } else {
                    frames.push(Frame::Object);
                    match key(&mut pos, &mut path, &mut visit) {
                        None => return false,
                        Some(true) => return true,
                        Some(false) => continue,
                    }
                }
            }
            Some(b'[') => {
                pos += 1;
                ws(&mut pos);
                if b.get(pos) == Some(&b']') {
                    pos += 1;
                } else {
                    frames.push(Frame::Array(0));
                    path.push(Step::Index(0));
                    continue;
                }
            }
            Some(b'"') => match string_end(pos) {
                Some(end) => pos = end,
                None => return false,
            },
            Some(_) => {
                let start = pos;
                while !matches!(
                    b.get(pos),
                    None | Some(b',' | b']' | b'}' | b' ' | b'\t' | b'\n' | b'\r')
                ) {
                    pos += 1;
                }
                if pos == start {
                    return false;
                }
            }
        }
        // After a value: close containers until one continues with another element.
        loop {
            ws(&mut pos);
            let Some(frame) = frames.last_mut() else {
                return false;
            };
            match (frame, b.get(pos)) {
                (Frame::Object, Some(b',')) => {
                    pos += 1;
                    path.pop();
                    match key(&mut pos, &mut path, &mut visit) {
                        None => return false,
                        Some(true) => return true,
                        Some(false) => break,
                    }
                }
                (Frame::Array(i), Some(b',')) => {
                    pos += 1;
                    *i += 1;
                    let i = *i;
                    path.pop();
                    path.push(Step::Index(i));
                    break;
                }
                (Frame::Object, Some(b'}')) | (Frame::Array(_), Some(b']')) => {
                    pos += 1;
                    frames.pop();
                    path.pop();
                }
                _ => return false,
            }
        }
    }
}

/// Byte offset of the value at `path` in JSON `text`, or of its key when `key` is set.
pub(crate) fn json_offset(text: &str, path: &[Step], key: bool) -> Option<usize> {
    let want = if key { Event::Key } else { Event::Value };
    let mut found = None;
    walk_json(text, |event, p, offset| {
        if event == want && p == path {
            found = Some(offset);
            return true;
        }
        false
    });
    found
}

/// The path of the innermost key or value at or before byte `offset` of JSON `text`: where
/// serde_json was when it found a problem there.
pub(crate) fn json_path_at(text: &str, offset: usize) -> Vec<Step> {
    let mut last = Vec::new();
    walk_json(text, |_, p, at| {
        if at > offset {
            return true;
        }
        last.clear();
        last.extend_from_slice(p);
        false
    });
    last
}

type Entry<'i> = Spanned<DeValue<'i>>;

/// The TOML document tree of `text`, when it parses.
fn toml_root(text: &str) -> Option<Entry<'_>> {
    DeTable::parse(text)
        .ok()
        .map(|t| Spanned::new(t.span(), DeValue::Table(t.into_inner())))
}

/// Byte offset of the value at `path` in TOML `text`, or of its key when `key` is set.
pub(crate) fn toml_offset(text: &str, path: &[Step], key: bool) -> Option<usize> {
    let root = toml_root(text)?;
    let mut here = &root;
    let mut offset = 0;
    for step in path {
        match (step, here.get_ref()) {
            (Step::Key(k), DeValue::Table(t)) => {
                let (name, value) = t.iter().find(|(name, _)| name.get_ref() == k)?;
                offset = if key {
                    name.span().start
                } else {
                    value.span().start
                };
                here = value;
            }
            (Step::Index(i), DeValue::Array(a)) => {
                here = a.get(*i)?;
                offset = here.span().start;
            }
            _ => return None,
        }
    }
    Some(offset)
}

/// The bytes a TOML value and everything in it occupy: the union of its own span with those of
/// its keys and values (a table of an `[[array]]` spans only its header otherwise).
fn extent(entry: &Entry<'_>) -> std::ops::Range<usize> {
    let mut range = entry.span();
    let mut widen = |r: std::ops::Range<usize>| {
        range.start = range.start.min(r.start);
        range.end = range.end.max(r.end);
    };
    match entry.get_ref() {
        DeValue::Table(t) => {
            for (k, v) in t.iter() {
                widen(k.span());
                widen(extent(v));
            }
        }
        DeValue::Array(a) => {
            for v in a.iter() {
                widen(extent(v));
            }
        }
        _ => {}
    }
    range
}

/// The path of the innermost value that holds byte `offset` of TOML `text` (empty when the
/// text does not parse).
pub(crate) fn toml_path_at(text: &str, offset: usize) -> Vec<Step> {
    let Some(root) = toml_root(text) else {
        return Vec::new();
    };
    let mut path = Vec::new();
    let mut here = &root;
    loop {
        let next = match here.get_ref() {
            DeValue::Table(t) => t.iter().find_map(|(k, v)| {
                let holds = k.span().contains(&offset) || extent(v).contains(&offset);
                holds.then(|| (Step::Key(k.get_ref().to_string()), v))
            }),
            DeValue::Array(a) => a
                .iter()
                .enumerate()
                .find_map(|(i, v)| extent(v).contains(&offset).then_some((Step::Index(i), v))),
            _ => None,
        };
        match next {
            Some((step, v)) => {
                path.push(step);
                here = v;
            }
            None => return path,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn k(s: &str) -> Step {
        Step::key(s)
    }

    const JSON: &str = r#"{
  "tiers": {
    "vowel": [
      {"start_s": 0.0, "end_s": 0.35, "target": "a", "transition_s": 0.075},
      {"start_s": 0.35, "end_s": 0.7, "target": "\u0061", "transition_s": 0.075}
    ],
    "lips": []
  },
  "f0_hz": [ {"t_s": 0, "value": 120}, {"t_s": 0.7, "value": 100} ]
}"#;

    #[test]
    fn json_values_are_found_by_path() {
        let at = |path: &[Step]| json_offset(JSON, path, false).map(|o| line_column(JSON, o));
        assert_eq!(at(&[]), Some((1, 1)));
        assert_eq!(at(&[k("tiers"), k("vowel"), Step::Index(1)]), Some((5, 7)));
        assert_eq!(
            at(&[k("tiers"), k("vowel"), Step::Index(1), k("target")]),
            Some((5, 49))
        );
        assert_eq!(at(&[k("tiers"), k("lips")]), Some((7, 13)));
        assert_eq!(at(&[k("tiers"), k("lips"), Step::Index(0)]), None);
        assert_eq!(at(&[k("f0_hz"), Step::Index(1), k("value")]), Some((9, 62)));
        assert_eq!(at(&[k("tiers"), k("velum")]), None);
    }

    #[test]
    fn json_path_around_an_offset() {
        let line5 = offset_of(JSON, 5, 30);
        assert_eq!(
            json_path_at(JSON, line5),
            vec![k("tiers"), k("vowel"), Step::Index(1), k("end_s")]
        );
        // Text that stops being JSON still gives the path up to there.
        let broken = "{\"tiers\": {\"lips\": [ {\"start_s\": 0.1,, ";
        assert_eq!(
            json_path_at(broken, broken.len()),
            vec![k("tiers"), k("lips"), Step::Index(0), k("start_s")]
        );
        assert_eq!(json_offset(broken, &[k("f0_hz")], false), None);
        let key = json_offset(JSON, &[k("tiers"), k("lips")], true).unwrap();
        assert_eq!(line_column(JSON, key), (7, 5));
    }

    #[test]
    fn toml_values_are_found_by_path_and_offset() {
        let text = "f0_hz = [{ t_s = 0, value = 120 }]\n\n[[tiers.vowel]]\nstart_s = 0.0\n\
                    end_s = 0.3\ntarget = \"a\"\ntransition_s = 0.05\n\n[[tiers.vowel]]\n\
                    start_s = 0.3\nend_s = 0.6\ntarget = \"kback\"\ntransition_s = 0.075\n";
        let at = |path: &[Step]| toml_offset(text, path, false).map(|o| line_column(text, o));
        assert_eq!(
            at(&[k("tiers"), k("vowel"), Step::Index(1), k("target")]),
            Some((12, 10))
        );
        assert_eq!(at(&[k("f0_hz"), Step::Index(0), k("value")]), Some((1, 29)));
        let target = offset_of(text, 12, 12);
        assert_eq!(
            toml_path_at(text, target),
            vec![k("tiers"), k("vowel"), Step::Index(1), k("target")]
        );
        assert!(toml_path_at("x = [", 2).is_empty());
    }

    #[test]
    fn line_and_column_count_characters() {
        let text = "ab\nɛɛx\n";
        assert_eq!(line_column(text, 0), (1, 1));
        assert_eq!(line_column(text, 3), (2, 1));
        assert_eq!(line_column(text, 7), (2, 3));
        assert_eq!(line_column(text, 99), (3, 1));
        assert_eq!(offset_of(text, 2, 2), 5);
        assert_eq!(offset_of(text, 9, 0), text.len());
    }
}
