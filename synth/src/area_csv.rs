//! Area-function CSV files: header `length_cm,area_cm2`, one row per section from glottis to
//! lips. Blank lines and lines starting with `#` are ignored. Errors name the file and the line.

use crate::error::{Error, Result};
use std::path::Path;
use tractus_core::{AreaError, AreaFunction, MAX_SECTIONS};

/// The header every area CSV starts with.
pub const HEADER: &str = "length_cm,area_cm2";

/// Parses area-function CSV text; `path` is only used in error messages.
pub fn parse(path: &Path, text: &str) -> Result<AreaFunction> {
    let err = |line: usize, message: String| Error::Parse {
        path: path.to_path_buf(),
        line,
        message,
    };
    let mut lengths = Vec::new();
    let mut areas = Vec::new();
    let mut lines_of_rows = Vec::new();
    let mut header_seen = false;
    for (i, raw) in text.lines().enumerate() {
        let line_no = i + 1;
        let line = raw.trim().trim_start_matches('\u{feff}');
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        if !header_seen {
            let cols: Vec<&str> = line.split(',').map(str::trim).collect();
            if cols != ["length_cm", "area_cm2"] {
                return Err(err(
                    line_no,
                    format!("expected the header `{HEADER}`, found `{line}`"),
                ));
            }
            header_seen = true;
            continue;
        }
        let cols: Vec<&str> = line.split(',').map(str::trim).collect();
        if cols.len() != 2 {
            return Err(err(
                line_no,
                format!(
                    "expected 2 columns (length_cm,area_cm2), found {}",
                    cols.len()
                ),
            ));
        }
        let num = |s: &str, what: &str| -> Result<f32> {
            s.parse::<f32>()
                .map_err(|_| err(line_no, format!("{what} `{s}` is not a number")))
        };
        let length = num(cols[0], "length_cm")?;
        let area = num(cols[1], "area_cm2")?;
        if !length.is_finite() || !area.is_finite() {
            return Err(err(line_no, "values must be finite numbers".into()));
        }
        if length <= 0.0 {
            return Err(err(
                line_no,
                format!("length_cm must be positive, found {length}"),
            ));
        }
        if area < 0.0 {
            return Err(err(
                line_no,
                format!("area_cm2 must not be negative, found {area}"),
            ));
        }
        lengths.push(length);
        areas.push(area);
        lines_of_rows.push(line_no);
    }
    if !header_seen {
        return Err(err(
            1,
            format!("empty file; expected the header `{HEADER}`"),
        ));
    }
    if areas.is_empty() {
        return Err(err(
            text.lines().count().max(1),
            "no sections after the header".into(),
        ));
    }
    if areas.len() > MAX_SECTIONS {
        return Err(err(
            lines_of_rows[MAX_SECTIONS],
            format!(
                "{} sections; at most {MAX_SECTIONS} are supported",
                areas.len()
            ),
        ));
    }
    AreaFunction::from_sections(&areas, &lengths, 0.0).map_err(|e| {
        // The core numbers sections from 0; here the line says where, and the section is
        // counted from 1 at the glottis, as a reader of the file counts its rows.
        let (line, message) = match e {
            AreaError::BadLength { index, length_cm } => (
                lines_of_rows[index],
                format!(
                    "section {} (from the glottis): length_cm {length_cm} must be more than 0 \
                     and at most {} cm",
                    index + 1,
                    tractus_core::area::MAX_SECTION_LENGTH_CM
                ),
            ),
            AreaError::BadArea { index, area_cm2 } => (
                lines_of_rows[index],
                format!(
                    "section {} (from the glottis): area_cm2 {area_cm2} must be at least 0 and \
                     at most {} cm²",
                    index + 1,
                    tractus_core::area::MAX_AREA_CM2
                ),
            ),
            AreaError::NonFinite { index } => (
                lines_of_rows[index],
                format!(
                    "section {} (from the glottis): values must be finite numbers",
                    index + 1
                ),
            ),
            _ => (1, e.to_string()),
        };
        err(line, message)
    })
}

/// The largest area CSV read, bytes (64 KiB: [`MAX_SECTIONS`] rows need well under 4 KiB, the
/// rest is room for comments). Larger files, and devices or FIFOs that run past it, are
/// refused before they are read whole.
pub const MAX_AREA_FILE_BYTES: u64 = 64 << 10;

/// Reads an area-function CSV file (at most [`MAX_AREA_FILE_BYTES`]).
pub fn read(path: &Path) -> Result<AreaFunction> {
    let bytes = crate::score_file::read_capped(path, MAX_AREA_FILE_BYTES, "an area CSV")?;
    let text = String::from_utf8(bytes).map_err(|e| {
        let valid = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let line = 1 + valid.iter().filter(|&&b| b == b'\n').count();
        Error::Parse {
            path: path.to_path_buf(),
            line,
            message: "the file is not UTF-8 text".into(),
        }
    })?;
    parse(path, &text)
}

/// Formats an area function as CSV text (the nasal coupling is not part of the format).
pub fn format(af: &AreaFunction) -> String {
    let mut s = String::with_capacity(24 * (af.len() + 1));
    s.push_str(HEADER);
    s.push('\n');
    for (l, a) in af.lengths_cm().iter().zip(af.areas_cm2()) {
        s.push_str(&std::format!("{l},{a}\n"));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(text: &str) -> Result<AreaFunction> {
        parse(Path::new("t.csv"), text)
    }

    #[test]
    fn round_trip() {
        let af = AreaFunction::from_sections(&[0.5, 3.25, 1.0], &[0.4, 0.5, 1.5], 0.0).unwrap();
        assert_eq!(p(&format(&af)).unwrap(), af);
    }

    #[test]
    fn errors_name_the_line() {
        let e = p("length_cm,area_cm2\n0.5,1\n0.5,-2\n").unwrap_err();
        assert_eq!(
            e.to_string(),
            "t.csv:3: area_cm2 must not be negative, found -2"
        );
        let e = p("length_cm,area_cm2\n0.5,1\n\n0,2\n").unwrap_err();
        assert_eq!(
            e.to_string(),
            "t.csv:4: length_cm must be positive, found 0"
        );
        let e = p("length_cm,area_cm2\n0.5,abc\n").unwrap_err();
        assert!(e.to_string().starts_with("t.csv:2: area_cm2 `abc`"));
        let e = p("length_cm,area_cm2\nNaN,1\n").unwrap_err();
        assert!(e.to_string().contains("t.csv:2"));
        let e = p("area,length\n1,1\n").unwrap_err();
        assert!(e.to_string().contains("t.csv:1: expected the header"));
        let e = p("").unwrap_err();
        assert!(e.to_string().contains("empty file"));
        assert!(p("length_cm,area_cm2\n1,2,3\n").is_err());
        // A section too long for the core: its line, and its number counted from 1.
        let e = p("length_cm,area_cm2\n# a comment\n0.5,1\n\n99,1\n").unwrap_err();
        assert!(
            e.to_string()
                .starts_with("t.csv:5: section 2 (from the glottis): length_cm 99"),
            "{e}"
        );
        assert_eq!(e.exit_code(), 2);
    }
}
