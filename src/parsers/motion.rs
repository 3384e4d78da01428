//! Motion tables (CSV): a header of column names, then rows of finite numbers, each row's file
//! line kept for messages. `evasolve dynamics` reads recorded or prescribed motions with it.

use std::path::Path;

use crate::error::{Error, Result};

/// A motion table as read: column names and numeric rows, each row as long as the header.
#[derive(Debug, Clone, PartialEq)]
pub struct Motion {
    /// The header, trimmed, in file order.
    pub columns: Vec<String>,
    /// One entry per data row, one finite value per column.
    pub rows: Vec<Vec<f64>>,
    /// The file line each row starts on (1-based; the header is usually line 1), for messages.
    pub lines: Vec<u64>,
    /// The file line of the header.
    pub header_line: u64,
}

impl Motion {
    /// Reads and parses the motion file at `path` ([`Motion::parse`]).
    pub fn read(path: &Path) -> Result<Motion> {
        Motion::parse(&read_text(path)?, &path.display().to_string())
    }

    /// Parses CSV `text` (`file` names it in errors): a header of distinct, non-empty column
    /// names, then at least one row with exactly one finite number per column. Blank lines are
    /// skipped, fields are trimmed and may be quoted, a leading byte-order mark is ignored.
    pub fn parse(text: &str, file: &str) -> Result<Motion> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .trim(csv::Trim::All)
            .from_reader(text.as_bytes());
        let mut records = reader.records();
        let mut counter = LineCounter::new(text);
        let csv_error = |e: csv::Error| {
            let line = LineCounter::new(text).line_of(e.position());
            Error::input(file, format!("line {line}"), format!("cannot read the CSV ({e})"))
        };

        let Some(header) = records.next() else {
            return Err(Error::input(
                file,
                "line 1",
                "the file is empty: expected a header line naming the columns (time, q.<joint>, qd.<joint>, \
                 qdd.<joint>) and one row per sample",
            ));
        };
        let header = header.map_err(csv_error)?;
        let header_line = counter.line_of(header.position());
        let columns: Vec<String> = header.iter().map(str::to_string).collect();
        for (k, name) in columns.iter().enumerate() {
            if name.is_empty() {
                return Err(Error::input(
                    file,
                    format!("line {header_line}, column {}", k + 1),
                    "empty column name in the header",
                ));
            }
            if let Some(first) = columns[..k].iter().position(|c| c == name) {
                return Err(Error::input(
                    file,
                    format!("line {header_line}, column '{name}'"),
                    format!("duplicate column name (columns {} and {})", first + 1, k + 1),
                ));
            }
        }

        let mut rows = Vec::new();
        let mut lines = Vec::new();
        for record in records {
            let record = record.map_err(csv_error)?;
            let line = counter.line_of(record.position());
            if record.len() != columns.len() {
                let (col, what) = if record.len() < columns.len() {
                    (format!("'{}'", columns[record.len()]), "short row")
                } else {
                    (
                        format!("{} (past the last header column)", columns.len() + 1),
                        "long row",
                    )
                };
                return Err(Error::input(
                    file,
                    format!("line {line}, column {col}"),
                    format!(
                        "{what}: expected {} values (one per header column), found {}{}",
                        columns.len(),
                        record.len(),
                        crate::error::separator_hint(record.get(0).unwrap_or_default())
                    ),
                ));
            }
            let mut row = Vec::with_capacity(columns.len());
            for (cell, name) in record.iter().zip(&columns) {
                let place = || format!("line {line}, column '{name}'");
                let value: f64 = cell.parse().map_err(|_| {
                    let what = if cell.is_empty() {
                        "empty cell".to_string()
                    } else {
                        format!("'{cell}' is not a number{}", crate::error::separator_hint(cell))
                    };
                    Error::input(file, place(), what)
                })?;
                if !value.is_finite() {
                    return Err(Error::input(file, place(), format!("'{cell}' is not a finite number")));
                }
                row.push(value);
            }
            rows.push(row);
            lines.push(line);
        }
        if rows.is_empty() {
            return Err(Error::input(
                file,
                format!("line {header_line}"),
                "header only: the motion has no data rows",
            ));
        }
        Ok(Motion {
            columns,
            rows,
            lines,
            header_line,
        })
    }

    /// The values of column `k`, top to bottom.
    pub fn column(&self, k: usize) -> Vec<f64> {
        self.rows.iter().map(|r| r[k]).collect()
    }
}

/// The text of the motion file at `path`, which must be UTF-8.
pub fn read_text(path: &Path) -> Result<String> {
    let file = path.display().to_string();
    let bytes =
        std::fs::read(path).map_err(|e| Error::input(&file, "", format!("cannot read the motion file ({e})")))?;
    String::from_utf8(bytes).map_err(|e| {
        let good = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let line = 1 + good.iter().filter(|&&b| b == b'\n').count();
        Error::input(file, format!("line {line}"), "the file is not UTF-8 text")
    })
}

/// File lines of record positions, counted incrementally over the text: the csv crate's own
/// line numbers point at the blank line before a record and count CRLF endings wrong.
struct LineCounter<'a> {
    text: &'a [u8],
    /// Byte offset counted up to, and the 1-based line it is on.
    at: usize,
    line: u64,
}

impl<'a> LineCounter<'a> {
    fn new(text: &'a str) -> Self {
        LineCounter {
            text: text.as_bytes(),
            at: 0,
            line: 1,
        }
    }

    /// The line a record starts on, from its byte position (which may sit on the line ends
    /// before it). Positions must come in increasing order.
    fn line_of(&mut self, position: Option<&csv::Position>) -> u64 {
        let Some(p) = position else { return self.line };
        let mut b = usize::try_from(p.byte()).unwrap_or(usize::MAX).min(self.text.len());
        while b < self.text.len() && matches!(self.text[b], b'\r' | b'\n') {
            b += 1;
        }
        if b > self.at {
            self.line += self.text[self.at..b].iter().filter(|&&c| c == b'\n').count() as u64;
            self.at = b;
        }
        self.line
    }
}
