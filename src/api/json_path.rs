//! Deserialisation that names the field at fault: serde_json reports where
//! in the text it stopped, and `json_error` turns that position into the
//! JSON path of the value there (`task.sweep.u.count`,
//! `task.analysis.inputs[1]`).
//!
//! A path-tracking deserialiser (serde_path_to_error) does the same by
//! wrapping every visitor, which doubled the code of every `Deserialize`
//! in the wasm module; reading the path off the text afterwards costs
//! nothing until there is an error. `tests/json_path.rs` checks that both
//! name the same field.

use serde::de::DeserializeOwned;
use serde_json::error::Category;

use super::json_objects::Objects;

/// Why a JSON text did not deserialise.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct JsonError {
    /// JSON path of the value at fault (`task.analysis.inputs[1]`); empty
    /// for the text as a whole.
    pub path: String,
    /// serde_json's message (with its line and column), a number of the
    /// wrong kind in plain words (`plain_number_message`).
    pub message: String,
}

/// Deserialises `text` as `serde_json::from_str` does, but for a struct
/// given as a JSON array (the api takes objects): refused, as a value of
/// the wrong type, by [`Objects`]. On error, the path of the value at
/// fault.
///
/// # Errors
///
/// A [`JsonError`] when `text` is not JSON or not a `T`.
pub fn from_json<T: DeserializeOwned>(text: &str) -> Result<T, JsonError> {
    let mut de = serde_json::Deserializer::from_str(text);
    T::deserialize(Objects(&mut de)).and_then(|value| de.end().map(|()| value)).map_err(|e| json_error(text, &e))
}

/// The [`JsonError`] of serde_json's error `e` reading `text`. Out of line:
/// inlined, it would be copied into every type's [`from_json`].
#[inline(never)]
fn json_error(text: &str, e: &serde_json::Error) -> JsonError {
    let message = e.to_string();
    let at = match e.line() {
        0 => 0,
        line => line_start(text, line) + e.column(),
    };
    let mut scan = Scanner::default();
    let bytes = &text.as_bytes()[..at.min(text.len())];
    let path = match e.classify() {
        // At a syntax error serde_json points at the offending byte,
        // which it peeked at and did not read; except a closing bracket
        // that closes what is open (`{"task": {"modes": {}, "x": 1}}`:
        // the task's value ends there, and what follows is an error of
        // the task).
        Category::Syntax => {
            let (before, last) = bytes.split_at(bytes.len().saturating_sub(1));
            scan.read(before);
            let closed = last.first().is_some_and(|b| scan.closes(*b));
            if closed {
                scan.read(last);
            }
            scan.path(closed || CONTAINER_ERRORS.iter().any(|m| message.starts_with(m)), false)
        }
        Category::Eof => {
            scan.read(bytes);
            scan.path(CONTAINER_ERRORS.iter().any(|m| message.starts_with(m)), false)
        }
        Category::Data | Category::Io => {
            scan.read(bytes);
            // An array or object of the wrong type is entered when read
            // through `deserialize_any`: the opened container is the
            // value at fault, unless the error is about what follows;
            // except an array refused as a struct variant's value, which
            // serde_json enters before `Objects` refuses it (a struct's
            // is refused before it is entered), at fault whatever it holds.
            let next = text.as_bytes()[bytes.len()..].iter().find(|b| !b.is_ascii_whitespace());
            let entered = scan.opened
                && message.starts_with("invalid type")
                && (!matches!(next, Some(b'[' | b'{'))
                    || message.starts_with("invalid type: sequence, expected struct variant"));
            scan.path(entered, message.starts_with("unknown variant") || message.starts_with("invalid length"))
        }
    };
    JsonError { path, message: plain_number_message(&message).unwrap_or(message) }
}

/// serde_json's message for a value where a number belongs, in the api's
/// words; `None` for any other message. `invalid type: floating point
/// `2.5`, expected u8 at line 1 column 9` → `must be a whole number from 0
/// to 255, not 2.5 (line 1, column 9)`; `invalid type: string "a",
/// expected f64` → `must be a number, not the string "a"`.
fn plain_number_message(message: &str) -> Option<String> {
    let (body, place) = match message.rsplit_once(" at line ") {
        Some((body, at)) => (body, format!(" (line {})", at.replacen(" column ", ", column ", 1))),
        None => (message, String::new()),
    };
    let (got, expected) = body
        .strip_prefix("invalid type: ")
        .or_else(|| body.strip_prefix("invalid value: "))?
        .rsplit_once(", expected ")?;
    let most = match expected {
        "f64" | "f32" => None,
        "usize" => Some(usize::MAX as u64),
        "u64" => Some(u64::MAX),
        "u32" => Some(u32::MAX.into()),
        "u16" => Some(u16::MAX.into()),
        "u8" => Some(u8::MAX.into()),
        _ => return None,
    };
    let want = most.map_or_else(|| "a number".to_owned(), |m| format!("a whole number from 0 to {m}"));
    let got = match got.split_once(' ') {
        Some(("floating" | "integer", rest)) => rest.trim_start_matches("point ").trim_matches('`').to_owned(),
        Some(("string", s)) => format!("the string {s}"),
        Some(("boolean", b)) => b.trim_matches('`').to_owned(),
        None if got == "map" => "an object".to_owned(),
        None if got == "sequence" => "an array".to_owned(),
        _ => got.to_owned(),
    };
    Some(format!("must be {want}, not {got}{place}"))
}

/// serde_json's syntax errors that belong to the object or array being
/// read, not to its current member or element (a list too long, a
/// separator missing).
const CONTAINER_ERRORS: [&str; 7] = [
    "trailing characters",
    "trailing comma",
    "expected `,` or `]`",
    "expected `,` or `}`",
    "expected `:`",
    "EOF while parsing a list",
    "EOF while parsing an object",
];

/// Byte offset of line `line` (1-based) of `text`.
fn line_start(text: &str, line: usize) -> usize {
    match line {
        0 | 1 => 0,
        _ => text.match_indices('\n').nth(line - 2).map_or(text.len(), |(i, _)| i + 1),
    }
}

/// One open object or array.
enum Frame {
    /// In an object: the key of the member being read, once it is read.
    Object(Option<String>),
    /// In an array: the index of the element being read.
    Array(usize),
}

/// Reads JSON text as far as serde_json got, keeping the open objects and
/// arrays. Works on bytes: the end may fall inside a multi-byte character.
#[derive(Default)]
struct Scanner {
    stack: Vec<Frame>,
    /// The last token read is an object key.
    at_key: bool,
    /// A separator (`:` or `,`) or a key was read and no value after it.
    pending: bool,
    /// The last token read opens an object or array.
    opened: bool,
}

impl Scanner {
    fn read(&mut self, bytes: &[u8]) {
        let mut i = 0;
        while i < bytes.len() {
            let b = bytes[i];
            i += 1;
            if b.is_ascii_whitespace() {
                continue;
            }
            self.at_key = false;
            self.pending = matches!(b, b':' | b',');
            self.opened = matches!(b, b'{' | b'[');
            match b {
                b'{' => self.stack.push(Frame::Object(None)),
                b'[' => self.stack.push(Frame::Array(0)),
                b'}' | b']' => {
                    self.stack.pop();
                }
                b',' => match self.stack.last_mut() {
                    Some(Frame::Object(key)) => *key = None,
                    Some(Frame::Array(index)) => *index += 1,
                    None => {}
                },
                b'"' => {
                    let start = i - 1;
                    i = string_end(bytes, start);
                    if let Some(Frame::Object(key @ None)) = self.stack.last_mut() {
                        *key = Some(unescape(&String::from_utf8_lossy(&bytes[start..i])));
                        self.at_key = true;
                        self.pending = true;
                    }
                }
                _ => {}
            }
        }
    }

    /// Whether `b` closes the innermost object or array after a member or
    /// element (not right after a `:`, `,` or key, nor an empty one: an
    /// enum object is never empty, and serde_json reports `{}` for one at
    /// its `}`).
    fn closes(&self, b: u8) -> bool {
        !self.pending
            && !self.opened
            && matches!((b, self.stack.last()), (b'}', Some(Frame::Object(_))) | (b']', Some(Frame::Array(_))))
    }

    /// The path of the open members and elements. `of_container`: the error
    /// belongs to the innermost object or array, not to its current member
    /// or element; `key_of_enum`: so does an error at an object key (an
    /// unknown enum variant, `{"bogus": {}}` for a task, or a second key in
    /// a one-key map, belongs to the enum).
    fn path(&self, of_container: bool, key_of_enum: bool) -> String {
        // Each frame names its current member; leaving out the innermost
        // one's names that container itself.
        let skip_last = of_container || (key_of_enum && self.at_key);
        let frames = &self.stack[..self.stack.len() - usize::from(skip_last && !self.stack.is_empty())];
        let mut path = String::new();
        for frame in frames {
            match frame {
                Frame::Object(Some(key)) => {
                    if !path.is_empty() {
                        path.push('.');
                    }
                    path.push_str(key);
                }
                Frame::Object(None) => {}
                Frame::Array(index) => path.push_str(&format!("[{index}]")),
            }
        }
        path
    }
}

/// The index just past the string starting at `bytes[start]` (a `"`), or
/// the end of `bytes` if it is not closed there.
fn string_end(bytes: &[u8], start: usize) -> usize {
    let mut i = start + 1;
    while i < bytes.len() {
        match bytes[i] {
            b'\\' => i += 2,
            b'"' => return i + 1,
            _ => i += 1,
        }
    }
    bytes.len()
}

/// The text of a JSON string token (escapes decoded); the raw token
/// without its quotes if it does not decode (e.g. cut short).
fn unescape(token: &str) -> String {
    serde_json::from_str(token).unwrap_or_else(|_| token.trim_matches('"').to_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The path after reading `text` up to and including `marker`.
    fn at(text: &str, marker: &str, of_container: bool, key_of_enum: bool) -> String {
        let mut scan = Scanner::default();
        scan.read(&text.as_bytes()[..text.find(marker).unwrap() + marker.len()]);
        scan.path(of_container, key_of_enum)
    }

    #[test]
    fn paths_of_members_elements_and_closed_values() {
        let t = r#"{"task": {"analysis": {"mode": ["z", "a"], "inputs": [0.2, "x", 0]}}}"#;
        assert_eq!(at(t, r#""x""#, false, false), "task.analysis.inputs[1]");
        assert_eq!(at(t, r#""a"]"#, false, false), "task.analysis.mode");
        assert_eq!(at(t, r#""a""#, false, false), "task.analysis.mode[1]");
        assert_eq!(at(t, r#""inputs""#, false, false), "task.analysis.inputs");
        assert_eq!(at(t, r#"0]}"#, false, false), "task.analysis");
        assert_eq!(at(t, r#"0]}}}"#, false, false), "");
        assert_eq!(at(t, r#"0.2,"#, false, false), "task.analysis.inputs[1]");
        assert_eq!(at(t, r#"0.2,"#, true, false), "task.analysis.inputs");
    }

    #[test]
    fn keys_are_decoded_and_variants_belong_to_their_enum() {
        let t = r#"{"ta\"sk": {"b\u00e9": [[1, 2], [3"#;
        assert_eq!(at(t, "[3", false, false), "ta\"sk.bé[1][0]");
        let t = r#"{"task": {"bogus": {}}}"#;
        assert_eq!(at(t, r#""bogus""#, false, true), "task");
        assert_eq!(at(t, r#""bogus""#, false, false), "task.bogus");
        assert_eq!(at(t, r#""bogus": {"#, false, true), "task.bogus");
        // A string cut short: no panic.
        assert_eq!(at(r#"{"aé"#, "a", false, false), "a");
    }

    #[test]
    fn a_number_of_the_wrong_kind_is_said_plainly() {
        #[derive(Debug, serde::Deserialize)]
        #[allow(dead_code)]
        struct Axis {
            count: usize,
            min: f64,
        }
        let message = |text: &str| from_json::<Axis>(text).unwrap_err().message;
        let most = usize::MAX;
        assert_eq!(
            message(r#"{"count": 2.5, "min": 0}"#),
            format!("must be a whole number from 0 to {most}, not 2.5 (line 1, column 13)")
        );
        assert_eq!(
            message(r#"{"count": -1, "min": 0}"#),
            format!("must be a whole number from 0 to {most}, not -1 (line 1, column 12)")
        );
        // A whole number too large for the field says the largest.
        let big = message(r#"{"count": 1e30, "min": 0}"#);
        assert!(big.starts_with(&format!("must be a whole number from 0 to {most}, not ")), "{big}");
        assert_eq!(message(r#"{"count": 2, "min": [1]}"#), "must be a number, not an array (line 1, column 20)");
        assert_eq!(
            message(r#"{"count": 2, "min": "a"}"#),
            r#"must be a number, not the string "a" (line 1, column 23)"#
        );
        assert_eq!(message(r#"{"count": 2, "min": true}"#), "must be a number, not true (line 1, column 24)");
        assert_eq!(message(r#"{"count": 2, "min": null}"#), "must be a number, not null (line 1, column 24)");
        // Other messages are serde_json's.
        assert!(message(r#"{"count": 2}"#).starts_with("missing field `min`"));
    }

    #[test]
    fn errors_carry_the_path_and_serde_json_message() {
        #[derive(Debug, serde::Deserialize)]
        #[allow(dead_code)]
        struct Axis {
            count: u8,
        }
        let e = from_json::<Vec<Axis>>("[{\"count\": 1},\n {\"count\": 300}]").unwrap_err();
        assert_eq!(e.path, "[1].count");
        assert_eq!(e.message, "must be a whole number from 0 to 255, not 300 (line 2, column 14)");
        assert_eq!(from_json::<Vec<Axis>>("nope").unwrap_err().path, "");
        assert_eq!(from_json::<Vec<Axis>>("[{\"count\": 1} {}]").unwrap_err().path, "");
        assert_eq!(from_json::<Vec<Axis>>("[{\"count\": 1}, {\"count\": }]").unwrap_err().path, "[1].count");
        assert_eq!(from_json::<Vec<Axis>>("[{\"count\": 1}, {}]").unwrap_err().path, "[1]");
        // A struct or struct variant given as an array (refused by
        // `Objects`) is at fault itself, whatever the array holds.
        for text in ["[[1]]", "[[]]", "[[{\"count\": 1}]]", "[[[1]]]", "[{\"count\": 1}, [{}]]"] {
            let e = from_json::<Vec<Axis>>(text).unwrap_err();
            assert!(e.message.starts_with("invalid type: sequence, expected struct Axis"), "{text}: {e:?}");
            assert_eq!(e.path, if text.starts_with("[{") { "[1]" } else { "[0]" }, "{text}: {e:?}");
        }
        #[derive(Debug, serde::Deserialize)]
        #[allow(dead_code)]
        enum Task {
            Modes { count: u8 },
        }
        for text in [r#"[{"Modes": [1]}]"#, r#"[{"Modes": [[1]]}]"#, r#"[{"Modes": [{"count": 1}]}]"#] {
            let e = from_json::<Vec<Task>>(text).unwrap_err();
            assert!(e.message.starts_with("invalid type: sequence, expected struct variant"), "{text}: {e:?}");
            assert_eq!(e.path, "[0].Modes", "{text}: {e:?}");
        }
    }
}
