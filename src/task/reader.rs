//! Where a task's values come from, for messages: the file's name, its text (for the line of a
//! key) and its folder (for relative paths). Every message about a key goes through [`Reader`].

use std::path::Path as FsPath;

use super::raw::TaskFile;
use super::samples::SampleFiles;
use crate::error::{Error, Result};
use crate::units::hint_for_key;
pub(crate) use crate::util::yaml::line_of;

/// The source of a task being read.
#[derive(Debug, Clone)]
pub(crate) struct Reader<'a> {
    /// The file as the user named it (the task's name for one built in memory).
    pub file: &'a str,
    /// The file's text, for the line of a key; empty for a task built in memory.
    pub text: &'a str,
    /// Relative paths (robot, samples) are resolved here.
    pub dir: &'a FsPath,
    /// The rate was given on the command line: its messages name `--rate`, not the file.
    pub rate_overridden: bool,
    /// Samples files already read (a sweep's), used in place of reading them again.
    pub samples: Option<&'a SampleFiles>,
    /// The line of `path:`, where keys inside the path are looked up from.
    path_line: usize,
    /// The line keys are looked up from: 1, or the line of one `end_effectors` entry.
    scope: usize,
}

impl<'a> Reader<'a> {
    pub fn new(file: &'a str, text: &'a str, dir: &'a FsPath, rate_overridden: bool) -> Self {
        let path_line = line_of(text, "path", 1).unwrap_or(1);
        Reader {
            file,
            text,
            dir,
            rate_overridden,
            samples: None,
            path_line,
            scope: 1,
        }
    }

    /// This reader, taking the samples files from `samples` instead of reading them.
    pub fn with_samples(self, samples: &'a SampleFiles) -> Self {
        Reader {
            samples: Some(samples),
            ..self
        }
    }

    /// The reader for the `end_effectors` entry whose `link:` is at `line` (when the text has
    /// it): its keys and its path's keys are looked up from there.
    pub fn entry(&self, line: Option<usize>) -> Reader<'a> {
        let Some(line) = line else {
            return self.clone();
        };
        Reader {
            path_line: line_of(self.text, "path", line).unwrap_or(line),
            scope: line,
            ..self.clone()
        }
    }

    /// The line of the `k`-th (0-based) entry of `end_effectors`: its `k`-th `link:` after the
    /// list's key.
    pub fn entry_line(&self, k: usize) -> Option<usize> {
        let mut at = line_of(self.text, "end_effectors", 1)?;
        for i in 0..=k {
            at = line_of(self.text, "link", if i == 0 { at } else { at + 1 })?;
        }
        Some(at)
    }

    /// The place of `key`: `line 4, key 'duration'`, or `key 'duration'` when the line is not
    /// known.
    fn place(&self, key: &str, from: usize) -> Option<String> {
        line_of(self.text, key, from).map(|l| format!("line {l}, key '{key}'"))
    }

    /// Bad value at the first `key:` of the file.
    pub fn bad(&self, key: &str, msg: impl Into<String>) -> Error {
        let place = self
            .place(key, self.scope)
            .or_else(|| self.place(key, 1))
            .unwrap_or_else(|| format!("key '{key}'"));
        Error::input(self.file, place, msg)
    }

    /// Bad value at the first `key:` inside `path` (or anywhere, when it is not found there).
    pub fn bad_in_path(&self, key: &str, msg: impl Into<String>) -> Error {
        match self.place(key, self.path_line) {
            Some(place) => Error::input(self.file, place, msg),
            None => self.bad(key, msg),
        }
    }

    /// Bad rate: blamed on `--rate` when the command line gave it.
    pub fn bad_rate(&self, msg: impl Into<String>) -> Error {
        if self.rate_overridden {
            Error::input("", "--rate", msg)
        } else {
            self.bad("rate", msg)
        }
    }

    /// A warning about a key inside `path`, formatted as an error would be.
    pub fn warn_in_path(&self, key: &str, msg: impl Into<String>) -> String {
        self.bad_in_path(key, msg).to_string()
    }
}

/// Reads the task file's mappings from YAML text; a parse error names the line and column.
pub(crate) fn parse_raw(text: &str, file: &str) -> Result<TaskFile> {
    if text.trim_start().starts_with('<') {
        return Err(Error::input(
            file,
            "line 1",
            "this file looks like a URDF or other XML (it starts with '<'), not a task: solve, verify and sweep take a \
             task YAML file (robot: ROBOT.urdf, end_effector: LINK, duration: 20, rate: 100, path: {...}, task_space: [...]); \
             name the URDF in the task's `robot:` key, or give it to inspect, pose, reach, bench or dynamics",
        ));
    }
    serde_yaml::from_str(text).map_err(|e| yaml_error(&e, Some(text), file))
}

/// The line of the second `key:` entry in `text` (a key given twice), for serde_yaml's
/// "duplicate entry" message, which has no place of its own.
fn duplicate_line(text: &str, key: &str) -> Option<usize> {
    let mut seen = std::collections::HashMap::new();
    for (i, line) in text.lines().enumerate() {
        let trimmed = line.trim_start().trim_start_matches("- ");
        let indent = line.len() - trimmed.len();
        let Some(k) = trimmed.split_once(':').map(|(k, _)| k.trim().trim_matches(['"', '\''])) else {
            continue;
        };
        if k == key && seen.insert(indent, i + 1).is_some() {
            return Some(i + 1);
        }
    }
    None
}

/// Reads the task file's mappings from a YAML document already parsed: straight from the
/// document (a sweep builds one per variant, and writing it out and reading it again was a
/// quarter of a reused variant's time), and, when that fails, through its text, so that
/// messages name the key path (`path.radius: ...`) as they do for a file; the lines of that
/// text are not the user's, and are left out.
pub(crate) fn raw_from_value(value: &serde_yaml::Value, file: &str) -> Result<TaskFile> {
    if let Ok(raw) = serde_yaml::from_value(value.clone()) {
        return Ok(raw);
    }
    let text = serde_yaml::to_string(value)
        .map_err(|e| Error::input(file, "", format!("the task document cannot be written as YAML ({e})")))?;
    serde_yaml::from_str(&text).map_err(|e| yaml_error(&e, None, file))
}

/// serde_yaml's message as one of evasolve's: the line and column as the place, the unit hint
/// for the key at hand, and a plain word for tabs in the indentation.
/// `text` is the user's, whose lines the place names; `None` for a document.
fn yaml_error(e: &serde_yaml::Error, text: Option<&str>, file: &str) -> Error {
    if let Some((line, column)) = text.and_then(tab_in_indentation) {
        return Error::input(
            file,
            format!("line {line}, column {column}"),
            "YAML indentation cannot use tabs: indent with spaces",
        );
    }
    let place = e
        .location()
        .filter(|_| text.is_some())
        .map(|l| format!("line {}, column {}", l.line(), l.column()))
        .unwrap_or_default();
    let msg = e.to_string();
    // serde_yaml appends " at line N column M": the place already says it.
    let msg = msg.split(" at line ").next().unwrap_or(&msg).to_string();
    let duplicate = msg
        .split_once("duplicate entry with key \"")
        .and_then(|(_, rest)| rest.split_once('"'))
        .or_else(|| {
            msg.split_once("duplicate field `")
                .and_then(|(_, rest)| rest.split_once('`'))
        })
        .and_then(|(key, _)| Some((key.to_string(), duplicate_line(text?, key)?)));
    if let Some((key, line)) = duplicate {
        return Error::input(
            file,
            format!("line {line}"),
            format!("'{key}' is given twice (a key may appear once in a mapping)"),
        );
    }
    let msg = match msg.split_once(": ") {
        Some((path, rest)) if rest.contains("unknown unit") || rest.contains("is not a number (") => {
            format!("{path}: {}", hint_for_key(path, rest))
        }
        _ => msg,
    };
    Error::input(file, place, msg)
}

/// The first line (and column, 1-based) whose indentation holds a tab.
fn tab_in_indentation(text: &str) -> Option<(usize, usize)> {
    text.lines().enumerate().find_map(|(i, line)| {
        let indent = line.len() - line.trim_start().len();
        if line.trim().is_empty() || line.trim_start().starts_with('#') {
            return None;
        }
        line[..indent].find('\t').map(|c| (i + 1, c + 1))
    })
}
