//! Which element a malformed XML file leaves open, and where it opens.
//!
//! roxmltree reports where it noticed the problem (a close tag that does not match, or the end
//! of the file), which can be hundreds of lines after the element a person forgot to close. This
//! walks the start and end tags again with quick-xml, which keeps going where roxmltree stops,
//! and names the innermost element still open at that point.

use quick_xml::events::Event;
use quick_xml::Reader;

use super::text::line_at;

/// An element left open: how it opens (`<link name="trunk">`) and the line it opens on.
pub(super) struct Unclosed {
    pub(super) tag: String,
    pub(super) line: u32,
}

/// The innermost element still open where the first close tag that does not match it arrives,
/// or at the end of the file; `None` when every element is closed.
pub(super) fn unclosed_element(text: &str) -> Option<Unclosed> {
    let mut reader = Reader::from_str(text);
    reader.config_mut().check_end_names = false;
    // Each open element: its name, how it reads, and where it starts.
    let mut open: Vec<(Vec<u8>, String, usize)> = Vec::new();
    loop {
        let start = reader.buffer_position() as usize;
        match reader.read_event() {
            Ok(Event::Start(e)) => {
                let name = e.name().as_ref().to_vec();
                let tag = String::from_utf8_lossy(&name);
                let shown = match e.try_get_attribute("name").ok().flatten() {
                    Some(a) => format!("<{tag} name=\"{}\">", String::from_utf8_lossy(&a.value)),
                    None => format!("<{tag}>"),
                };
                open.push((name, shown, start));
            }
            Ok(Event::End(e)) => {
                if open.last().is_some_and(|(n, _, _)| n.as_slice() == e.name().as_ref()) {
                    open.pop();
                } else {
                    break;
                }
            }
            Ok(Event::Eof) | Err(_) => break,
            Ok(_) => {}
        }
    }
    let (_, tag, start) = open.pop()?;
    Some(Unclosed {
        tag,
        line: line_at(text, start),
    })
}
