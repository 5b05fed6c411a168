//! Maps field paths (`walls[2].points[0]`) to line and column in a RON text.
//!
//! serde hands validation a plain value with no positions, and ron reports only where a syntax
//! error is, not which field it is in. This small tokenizer walks the text once and records where
//! every value starts, keyed by the same path serde would use: struct fields by name, sequence
//! and tuple elements by index, enum variant names skipped. Both directions are needed: a semantic
//! error knows its path and wants a position; a ron error knows its position and wants a path.

/// A 1-based position in the text, as editors show it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct TextPos {
    pub line: usize,
    pub col: usize,
}

/// Where each value of a RON document starts, in document order.
#[derive(Debug, Default)]
pub struct Locations {
    entries: Vec<(String, TextPos)>,
}

impl Locations {
    /// Position of the value at `path`, or of its nearest recorded ancestor (a field that does
    /// not exist in the text, such as a defaulted one, is reported at its parent).
    pub fn position(&self, path: &str) -> TextPos {
        let mut probe = path;
        loop {
            // The last entry for a path is its value; an earlier one is its field name.
            if let Some((_, pos)) = self.entries.iter().rev().find(|(p, _)| p == probe) {
                return *pos;
            }
            match probe.rfind(['.', '[']) {
                Some(cut) => probe = &probe[..cut],
                None => return TextPos { line: 1, col: 1 },
            }
        }
    }

    /// The innermost path whose value starts at or before `pos` (for ron's own errors).
    pub fn path_at(&self, pos: TextPos) -> &str {
        self.entries.iter().rev().find(|(_, p)| *p <= pos).map(|(path, _)| path.as_str()).unwrap_or("")
    }
}

/// What the walker is inside of: a parenthesised struct/tuple or a bracketed list or map.
struct Frame {
    prefix: String,
    index: usize,
    pending_field: Option<String>,
    is_struct: bool,
}

impl Frame {
    fn child_path(&self) -> String {
        match &self.pending_field {
            Some(name) if self.prefix.is_empty() => name.clone(),
            Some(name) => format!("{}.{name}", self.prefix),
            None => format!("{}[{}]", self.prefix, self.index),
        }
    }
}

/// Walks `text` and records the start of every value. Unbalanced or odd text is not an error
/// here: ron reports those; this only has to be right where ron parsed.
pub fn locate(text: &str) -> Locations {
    let mut out = Locations::default();
    let mut stack: Vec<Frame> = Vec::new();
    let mut tokens = Tokens::new(text).peekable();
    let mut value_started = false;
    while let Some((tok, pos)) = tokens.next() {
        match tok {
            Tok::Ident(name) if matches!(tokens.peek(), Some((Tok::Colon, _))) => {
                tokens.next();
                if let Some(frame) = stack.last_mut() {
                    frame.pending_field = Some(name.to_string());
                    frame.is_struct = true;
                    // Recorded so an error at the name itself (an unknown field) finds its path.
                    out.entries.push((frame.child_path(), pos));
                }
                value_started = false;
            }
            Tok::Open(_) => {
                let prefix = record_value(&mut out, &stack, pos, &mut value_started);
                stack.push(Frame { prefix, index: 0, pending_field: None, is_struct: false });
                value_started = false;
            }
            Tok::Close => {
                stack.pop();
                value_started = true;
            }
            Tok::Comma => {
                if let Some(frame) = stack.last_mut()
                    && (frame.pending_field.take().is_none() || !frame.is_struct)
                {
                    frame.index += 1;
                }
                value_started = false;
            }
            Tok::Colon => value_started = false,
            Tok::Ident(_) | Tok::Atom => {
                record_value(&mut out, &stack, pos, &mut value_started);
            }
        }
    }
    out
}

/// Records the value starting at `pos` unless this value was already recorded (an enum variant
/// name followed by its parenthesised fields is one value). Returns the value's path.
fn record_value(out: &mut Locations, stack: &[Frame], pos: TextPos, started: &mut bool) -> String {
    let path = stack.last().map(Frame::child_path).unwrap_or_default();
    if !*started {
        out.entries.push((path.clone(), pos));
        *started = true;
    }
    path
}

#[derive(Debug, PartialEq)]
enum Tok<'a> {
    Ident(&'a str),
    Atom,
    Open(char),
    Close,
    Comma,
    Colon,
}

/// Just enough of RON's lexical grammar: identifiers, numbers, strings, chars, comments.
struct Tokens<'a> {
    text: &'a str,
    at: usize,
    line: usize,
    col: usize,
}

impl<'a> Tokens<'a> {
    fn new(text: &'a str) -> Self {
        Tokens { text, at: 0, line: 1, col: 1 }
    }

    fn peek_char(&self) -> Option<char> {
        self.text[self.at..].chars().next()
    }

    fn bump(&mut self) -> Option<char> {
        let c = self.peek_char()?;
        self.at += c.len_utf8();
        if c == '\n' {
            self.line += 1;
            self.col = 1;
        } else {
            self.col += 1;
        }
        Some(c)
    }

    fn skip_trivia(&mut self) {
        loop {
            let rest = &self.text[self.at..];
            if rest.starts_with("//") {
                while self.peek_char().is_some_and(|c| c != '\n') {
                    self.bump();
                }
            } else if rest.starts_with("/*") {
                self.bump();
                self.bump();
                while !self.text[self.at..].starts_with("*/") && self.bump().is_some() {}
                self.bump();
                self.bump();
            } else if self.peek_char().is_some_and(char::is_whitespace) {
                self.bump();
            } else {
                return;
            }
        }
    }

    fn skip_quoted(&mut self, quote: char) {
        while let Some(c) = self.bump() {
            if c == '\\' {
                self.bump();
            } else if c == quote {
                return;
            }
        }
    }
}

impl<'a> Iterator for Tokens<'a> {
    type Item = (Tok<'a>, TextPos);

    fn next(&mut self) -> Option<Self::Item> {
        self.skip_trivia();
        let pos = TextPos { line: self.line, col: self.col };
        let start = self.at;
        let c = self.bump()?;
        let tok = match c {
            '(' | '[' | '{' => Tok::Open(c),
            ')' | ']' | '}' => Tok::Close,
            ',' => Tok::Comma,
            ':' => Tok::Colon,
            '"' | '\'' => {
                self.skip_quoted(c);
                Tok::Atom
            }
            c if c.is_alphabetic() || c == '_' => {
                while self.peek_char().is_some_and(|c| c.is_alphanumeric() || c == '_') {
                    self.bump();
                }
                Tok::Ident(&self.text[start..self.at])
            }
            _ => {
                while self
                    .peek_char()
                    .is_some_and(|c| c.is_alphanumeric() || matches!(c, '.' | '_' | '+' | '-'))
                {
                    self.bump();
                }
                Tok::Atom
            }
        };
        Some((tok, pos))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "(\n  version: 1,\n  walls: [\n    Carve(points: [(0, 0), (10, 0)]),\n    Solid(points: [(1.5, -2)]),\n  ],\n  ship_start: (3, 4),\n)";

    #[test]
    fn nested_field_paths_resolve_to_their_lines() {
        let loc = locate(TEXT);
        assert_eq!(loc.position("version"), TextPos { line: 2, col: 12 });
        assert_eq!(loc.position("walls[0]"), TextPos { line: 4, col: 5 });
        assert_eq!(loc.position("walls[0].points[1]"), TextPos { line: 4, col: 28 });
        assert_eq!(loc.position("walls[1].points[0][1]"), TextPos { line: 5, col: 26 });
        assert_eq!(loc.position("ship_start[1]"), TextPos { line: 7, col: 19 });
    }

    #[test]
    fn missing_paths_fall_back_to_the_nearest_ancestor() {
        let loc = locate(TEXT);
        assert_eq!(loc.position("walls[1].material"), loc.position("walls[1]"));
        assert_eq!(loc.position("nothing"), TextPos { line: 1, col: 1 });
    }

    #[test]
    fn a_position_maps_back_to_the_innermost_path() {
        let loc = locate(TEXT);
        assert_eq!(loc.path_at(TextPos { line: 5, col: 29 }), "walls[1].points[0][1]");
        assert_eq!(loc.path_at(TextPos { line: 7, col: 2 }), "walls[1].points[0][1]");
        assert_eq!(loc.path_at(TextPos { line: 7, col: 3 }), "ship_start");
        assert_eq!(loc.path_at(TextPos { line: 7, col: 15 }), "ship_start");
        assert_eq!(loc.path_at(TextPos { line: 7, col: 16 }), "ship_start[0]");
    }

    #[test]
    fn comments_and_strings_do_not_confuse_the_walk() {
        let loc = locate("( // a (comment\n name: \"a, (b)\", /* [x] */ size: (1, 2) )");
        assert_eq!(loc.position("size[1]"), TextPos { line: 2, col: 38 });
    }
}
