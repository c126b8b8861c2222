//! A TOML document cut at its top-level table headers, so that a big file's many `[[name]]` tables can be read
//! a few hundred at a time instead of as one document tree.
//!
//! The toml crate parses a whole document into a tree before serde sees it, holding every token, every parser
//! event and the tree at once: about 5 kB per `[[inertia]]` and `[[shaft]]` pair of a chain, against the
//! 140 bytes of its text. Read in pieces, only one piece's tree is held at a time.
//!
//! The cuts are made before every line whose first non-blank character is `[`, by the text alone: such a line
//! is a table header when it starts at the top level, and is something else (a line of a multi-line string or
//! array) only when the text before it leaves a string or a value open. A reader that parses every piece on
//! its own and accepts the pieces only when each is a valid document therefore reads them as the whole
//! document does: the first piece starts at the top level, and a valid piece ends there, where the next one
//! starts. A cut inside a string or an array makes the piece before it invalid, and the reader then reads the
//! whole document the usual way (so every error is the whole document's, too).

/// One top-level section of a document: from the start of its header's line (or of the document) to the start
/// of the next header's line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Section {
    /// Start of the byte range in the document.
    pub start: usize,
    /// End of the byte range (exclusive).
    pub end: usize,
    /// `Some(i)` when the header line is exactly `[[names[i]]]` (blanks around it allowed), `None` for any
    /// other header and for the keys before the first header.
    pub bulk: Option<usize>,
}

/// The sections of `text`, in order and covering it, the first being the keys before the first header (left
/// out when empty); `names` are the array-of-tables keys to recognise.
pub(crate) fn sections(text: &str, names: &[&str]) -> Vec<Section> {
    let classify = |line: &str| -> Option<usize> {
        let inner = line.trim().strip_prefix("[[")?.strip_suffix("]]")?;
        names.iter().position(|n| *n == inner)
    };
    let mut out = Vec::new();
    let mut current = Section { start: 0, end: 0, bulk: None };
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        if line.trim_start_matches([' ', '\t']).starts_with('[') {
            if offset > current.start {
                out.push(Section { end: offset, ..current });
            }
            current = Section { start: offset, end: offset, bulk: classify(line) };
        }
        offset += line.len();
    }
    out.push(Section { end: text.len(), ..current });
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cut(text: &str) -> Vec<(&str, Option<usize>)> {
        sections(text, &["inertia", "shaft"]).iter().map(|s| (&text[s.start..s.end], s.bulk)).collect()
    }

    #[test]
    fn a_document_is_cut_before_each_line_that_starts_with_a_bracket() {
        let text = "name = \"x\"\n\n[[inertia]]\nname = \"a\"\n  [[shaft]]  \r\nname = \"s\"\n[operating]\nx = 1\n";
        assert_eq!(
            cut(text),
            [
                ("name = \"x\"\n\n", None),
                ("[[inertia]]\nname = \"a\"\n", Some(0)),
                ("  [[shaft]]  \r\nname = \"s\"\n", Some(1)),
                ("[operating]\nx = 1\n", None),
            ]
        );
        // only the exact header is recognised; a `[` inside a line is no cut
        assert_eq!(cut("[[inertia]] # c\nx = [1]"), [("[[inertia]] # c\nx = [1]", None)]);
        assert_eq!(cut("[[inertia]]"), [("[[inertia]]", Some(0))]);
        assert_eq!(cut("[[ inertia ]]\n[[inertia.x]]\n"), [("[[ inertia ]]\n", None), ("[[inertia.x]]\n", None)]);
        assert_eq!(cut(""), [("", None)]);
    }
}
