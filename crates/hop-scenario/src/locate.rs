//! Where a field is written: the line and column of a field path (`terrain[3].end`) in the RON
//! text, so that validation errors point at a line like syntax errors do.
//!
//! A small tokenizer (comments, strings, raw strings, chars, atoms, brackets) and a walk over
//! the nesting; it never fails, it only finds nothing. Used only on text that already parsed.

/// One token: its first character's index in `chars`, line and column (1-based).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Tok {
    kind: Kind,
    start: usize,
    end: usize,
    line: usize,
    column: usize,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Open(char),
    Close,
    Colon,
    Comma,
    /// A word, number, string or char.
    Atom,
}

fn tokenize(chars: &[char]) -> Vec<Tok> {
    let mut toks = Vec::new();
    let (mut i, mut line, mut column) = (0usize, 1usize, 1usize);
    // Moves past `n` characters, keeping line and column.
    let advance = |i: &mut usize, line: &mut usize, column: &mut usize, n: usize| {
        for _ in 0..n {
            if let Some(&c) = chars.get(*i) {
                if c == '\n' {
                    *line += 1;
                    *column = 1;
                } else {
                    *column += 1;
                }
            }
            *i += 1;
        }
    };
    while let Some(&c) = chars.get(i) {
        let next = chars.get(i + 1).copied();
        if c.is_whitespace() || c == '\u{feff}' {
            advance(&mut i, &mut line, &mut column, 1);
            continue;
        }
        if c == '/' && next == Some('/') {
            while chars.get(i).is_some_and(|&c| c != '\n') {
                advance(&mut i, &mut line, &mut column, 1);
            }
            continue;
        }
        if c == '/' && next == Some('*') {
            let mut depth = 0usize;
            while i < chars.len() {
                let (a, b) = (chars[i], chars.get(i + 1).copied());
                if a == '/' && b == Some('*') {
                    depth += 1;
                    advance(&mut i, &mut line, &mut column, 2);
                } else if a == '*' && b == Some('/') {
                    depth -= 1;
                    advance(&mut i, &mut line, &mut column, 2);
                    if depth == 0 {
                        break;
                    }
                } else {
                    advance(&mut i, &mut line, &mut column, 1);
                }
            }
            continue;
        }
        let (start, tline, tcol) = (i, line, column);
        let kind = match c {
            '(' | '[' | '{' => {
                advance(&mut i, &mut line, &mut column, 1);
                Kind::Open(c)
            }
            ')' | ']' | '}' => {
                advance(&mut i, &mut line, &mut column, 1);
                Kind::Close
            }
            ':' => {
                advance(&mut i, &mut line, &mut column, 1);
                Kind::Colon
            }
            ',' => {
                advance(&mut i, &mut line, &mut column, 1);
                Kind::Comma
            }
            _ => {
                skip_atom(chars, &mut i);
                // Recount line and column over the atom (strings may hold newlines).
                let end = i;
                i = start;
                advance(&mut i, &mut line, &mut column, end - start);
                Kind::Atom
            }
        };
        toks.push(Tok {
            kind,
            start,
            end: i,
            line: tline,
            column: tcol,
        });
    }
    toks
}

/// Moves `i` past one atom: a string (`"..."`, `r#"..."#`, `b"..."`), a char, or a word.
fn skip_atom(chars: &[char], i: &mut usize) {
    let at = |k: usize| chars.get(k).copied();
    let mut k = *i;
    if at(k) == Some('b') && matches!(at(k + 1), Some('"' | 'r' | '\'')) {
        k += 1;
    }
    if at(k) == Some('r') && matches!(at(k + 1), Some('"' | '#')) {
        let mut hashes = 0;
        let mut j = k + 1;
        while at(j) == Some('#') {
            hashes += 1;
            j += 1;
        }
        if at(j) == Some('"') {
            j += 1;
            while j < chars.len() {
                if chars[j] == '"' && (1..=hashes).all(|h| at(j + h) == Some('#')) {
                    *i = j + 1 + hashes;
                    return;
                }
                j += 1;
            }
            *i = chars.len();
            return;
        }
    }
    if let Some(q @ ('"' | '\'')) = at(k) {
        let mut j = k + 1;
        while let Some(c) = at(j) {
            if c == '\\' {
                j += 2;
                continue;
            }
            j += 1;
            if c == q {
                break;
            }
        }
        *i = j.min(chars.len());
        return;
    }
    let mut j = k;
    while let Some(c) = at(j) {
        if c.is_whitespace() || "()[]{}:,\"".contains(c) || (c == '/' && j > k) {
            break;
        }
        j += 1;
    }
    *i = j.max(*i + 1);
}

/// One step of a field path: a field name or a list index.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Step {
    Field(String),
    Index(usize),
}

/// `terrain[3].end` -> `[Field(terrain), Index(3), Field(end)]`; `None` if malformed.
fn steps(path: &str) -> Option<Vec<Step>> {
    let mut out = Vec::new();
    for part in path.split('.') {
        let (name, mut rest) = part.split_once('[').map_or((part, ""), |(n, r)| (n, r));
        if !name.is_empty() {
            out.push(Step::Field(name.to_owned()));
        }
        while !rest.is_empty() {
            let (index, after) = rest.split_once(']')?;
            out.push(Step::Index(index.parse().ok()?));
            rest = after.strip_prefix('[').unwrap_or(after);
        }
    }
    Some(out)
}

/// Walks token trees.
struct Walker<'a> {
    toks: &'a [Tok],
    chars: &'a [char],
}

impl Walker<'_> {
    fn text(&self, t: &Tok) -> String {
        self.chars[t.start..t.end].iter().collect()
    }

    /// Index just after the value starting at `i`.
    fn skip_value(&self, mut i: usize) -> usize {
        if let Some(t) = self.toks.get(i) {
            if t.kind == Kind::Atom {
                i += 1;
                // A named struct or variant: `Ground(...)`.
                if !matches!(self.toks.get(i).map(|t| t.kind), Some(Kind::Open('('))) {
                    return i;
                }
            }
        }
        match self.toks.get(i).map(|t| t.kind) {
            Some(Kind::Open(_)) => {
                let mut depth = 0usize;
                while let Some(t) = self.toks.get(i) {
                    match t.kind {
                        Kind::Open(_) => depth += 1,
                        Kind::Close => {
                            depth = depth.saturating_sub(1);
                            if depth == 0 {
                                return i + 1;
                            }
                        }
                        _ => {}
                    }
                    i += 1;
                }
                i
            }
            _ => i + 1,
        }
    }

    /// The entries of the group opening at `open`: `(name, value index)` per entry.
    fn entries(&self, open: usize) -> Vec<(Option<String>, usize)> {
        let mut out = Vec::new();
        let mut i = open + 1;
        while let Some(t) = self.toks.get(i) {
            match t.kind {
                Kind::Close => break,
                Kind::Comma => i += 1,
                _ => {
                    let named = t.kind == Kind::Atom
                        && self.toks.get(i + 1).map(|t| t.kind) == Some(Kind::Colon);
                    let (name, value) = if named {
                        (Some(self.text(t)), i + 2)
                    } else {
                        (None, i)
                    };
                    out.push((name, value));
                    i = self.skip_value(value);
                }
            }
        }
        out
    }

    /// The token of the value at `path` below the value starting at `i`, or the deepest one found.
    fn find(&self, i: usize, path: &[Step]) -> (usize, usize) {
        let Some((first, rest)) = path.split_first() else {
            return (i, 0);
        };
        let Some(t) = self.toks.get(i) else {
            return (i, path.len());
        };
        let mut open = i;
        if t.kind == Kind::Atom {
            let name = self.text(t);
            open = i + 1;
            if !matches!(self.toks.get(open).map(|t| t.kind), Some(Kind::Open('('))) {
                return (i, path.len());
            }
            if name == "Some" {
                if let Some(&(None, inner)) = self.entries(open).first() {
                    return self.find(inner, path);
                }
            }
        }
        let entries = self.entries(open);
        let hit = match first {
            Step::Field(f) => entries
                .iter()
                .find(|(n, _)| n.as_deref() == Some(f.as_str())),
            Step::Index(k) => entries.get(*k),
        };
        match hit {
            Some(&(_, value)) if value < self.toks.len() => self.find(value, rest),
            _ => (i, path.len()),
        }
    }
}

/// Line and column (1-based) of the value of `path` in `text`; when a step of the path is not
/// written (a defaulted field), the value of the deepest written step; `None` when not even the
/// first step is written.
pub(crate) fn locate(text: &str, path: &str) -> Option<(usize, usize)> {
    let chars: Vec<char> = text.chars().collect();
    let toks = tokenize(&chars);
    let steps = steps(path)?;
    // Skip inner attributes `#![enable(...)]`.
    let mut i = 0;
    while let Some(t) = toks.get(i) {
        let starts_attr = t.kind == Kind::Atom && chars.get(t.start) == Some(&'#');
        if !starts_attr {
            break;
        }
        i += 1;
        if matches!(toks.get(i).map(|t| t.kind), Some(Kind::Open(_))) {
            i = Walker {
                toks: &toks,
                chars: &chars,
            }
            .skip_value(i);
        }
    }
    let walker = Walker {
        toks: &toks,
        chars: &chars,
    };
    let (at, missing) = walker.find(i, &steps);
    if missing == steps.len() {
        return None;
    }
    toks.get(at).map(|t| (t.line, t.column))
}

/// The field path (`max_hops`, `terrain[2].height`, `policies.k`) of the value being read at
/// line and column (1-based) of `text`, for errors of text that did not parse: the keys and list
/// indices of the groups open before that point; with `group_only`, the path of the innermost
/// group itself (without the field last read in it: for an error at a group's end, such as a
/// missing field). `None` outside every field.
pub(crate) fn field_at(text: &str, line: usize, column: usize, group_only: bool) -> Option<String> {
    struct Frame {
        open: char,
        key: Option<String>,
        index: usize,
    }
    let chars: Vec<char> = text.chars().collect();
    let toks = tokenize(&chars);
    let mut stack: Vec<Frame> = Vec::new();
    for (k, t) in toks.iter().enumerate() {
        if (t.line, t.column) >= (line, column) {
            break;
        }
        match t.kind {
            Kind::Open(open) => stack.push(Frame {
                open,
                key: None,
                index: 0,
            }),
            Kind::Close => {
                stack.pop();
            }
            Kind::Colon => {
                let name = k
                    .checked_sub(1)
                    .and_then(|j| toks.get(j))
                    .filter(|p| p.kind == Kind::Atom)
                    .map(|p| chars[p.start..p.end].iter().collect::<String>());
                if let (Some(top), Some(name)) = (stack.last_mut(), name) {
                    top.key = Some(name);
                }
            }
            Kind::Comma => {
                if let Some(top) = stack.last_mut() {
                    top.index += 1;
                    top.key = None;
                }
            }
            Kind::Atom => {}
        }
    }
    if group_only {
        if let Some(top) = stack.last_mut() {
            top.key = None;
        }
    }
    let mut path = String::new();
    for f in &stack {
        match (&f.key, f.open) {
            (Some(key), _) => {
                if !path.is_empty() {
                    path.push('.');
                }
                path.push_str(key);
            }
            (None, '[') if !path.is_empty() => path.push_str(&format!("[{}]", f.index)),
            _ => {}
        }
    }
    (!path.is_empty()).then_some(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "#![enable(implicit_some)]\n// a comment (with: brackets\nScenario(\n    name: \"a, (b\",\n    terrain: [\n        Ground(start: 0.0, end: 2.0, height: 0.0), /* x */ Hole(start: 2.0, end: 3.0),\n    ],\n    policies: (theta: (-1.0, 1.0), energy_levels: [(0.1, 0.2), (0.3, 0.4)]),\n    sensed_terrain: Some([Ground(start: 0.0, end: 3.0, height: 0.0)]),\n)";

    #[test]
    fn finds_fields_indices_and_sections() {
        assert_eq!(locate(TEXT, "name"), Some((4, 11)));
        assert_eq!(locate(TEXT, "terrain[1].end"), Some((6, 82)));
        assert_eq!(locate(TEXT, "terrain[0]"), Some((6, 9)));
        assert_eq!(locate(TEXT, "policies.energy_levels[1]"), Some((8, 64)));
        assert_eq!(locate(TEXT, "policies.k"), Some((8, 15)));
        assert_eq!(locate(TEXT, "sensed_terrain[0].end"), Some((9, 51)));
        assert_eq!(locate(TEXT, "goal.y"), None);
    }

    fn col_of(line: usize, what: &str) -> usize {
        TEXT.split('\n').nth(line - 1).unwrap().rfind(what).unwrap() + 1
    }

    #[test]
    fn the_field_being_read_at_a_point() {
        let at = |line, column| field_at(TEXT, line, column, false);
        // `    name: "a, (b",` : inside the string's value.
        assert_eq!(at(4, 12).as_deref(), Some("name"));
        // The second piece's `end: 3.0` (line 6).
        let line6 = TEXT.split('\n').nth(5).unwrap();
        let col = line6.rfind("3.0").unwrap() + 1;
        assert_eq!(at(6, col).as_deref(), Some("terrain[1].end"));
        // `theta: (-1.0, 1.0)`: the range's second bound.
        let line8 = TEXT.split('\n').nth(7).unwrap();
        let col = line8.find("1.0)").unwrap() + 1;
        assert_eq!(at(8, col).as_deref(), Some("policies.theta"));
        // Inside `Some([...])`: the list's first piece.
        let line9 = TEXT.split('\n').nth(8).unwrap();
        let col = line9.find("end").unwrap() + 6;
        assert_eq!(at(9, col).as_deref(), Some("sensed_terrain[0].end"));
        // Before the first field: none.
        assert_eq!(at(3, 1), None);
        // The group only: the piece, not its field.
        assert_eq!(
            field_at(TEXT, 6, col_of(6, "3.0"), true).as_deref(),
            Some("terrain[1]")
        );
    }
}
