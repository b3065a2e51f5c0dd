//! Escaping of text (node ids, scenario names, labels) for each output format: XML text and
//! attributes (SVG, HTML), JSON inside an HTML `<script>` block, and CSV fields.
//!
//! Validation already refuses control characters in ids and names
//! (`datamule_format::ScenarioProblem::ControlCharacter`); these functions still make any text
//! safe, so a plan file written by another tool cannot break an output either. No id becomes
//! part of a file name: outputs are named after the scenario file and `k` only.

/// `text` for XML character data and quoted attribute values: `&`, `<`, `>`, `"` and `'` as
/// entities, and every character XML 1.0 cannot hold at all (control characters other than tab,
/// line feed and carriage return; U+FFFE, U+FFFF) as U+FFFD.
///
/// # Examples
/// ```
/// use datamule_cli::escape::xml_escape;
/// assert_eq!(xml_escape("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
/// assert_eq!(xml_escape("N\u{1}1"), "N\u{fffd}1");
/// ```
pub fn xml_escape(text: &str) -> String {
    let mut escaped = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => escaped.push_str("&amp;"),
            '<' => escaped.push_str("&lt;"),
            '>' => escaped.push_str("&gt;"),
            '"' => escaped.push_str("&quot;"),
            '\'' => escaped.push_str("&apos;"),
            '\t' | '\n' | '\r' => escaped.push(c),
            c if c.is_control() || c == '\u{fffe}' || c == '\u{ffff}' => escaped.push('\u{fffd}'),
            c => escaped.push(c),
        }
    }
    escaped
}

/// JSON text made safe inside an HTML `<script>` element: `<`, `>` and `&` as `\u003c`,
/// `\u003e`, `\u0026` (so neither `</script>` nor `<!--` can appear, which would end the element
/// early or keep it open), and U+2028 / U+2029 as escapes (line terminators in older
/// JavaScript). These characters only occur inside JSON strings, where the escapes mean the
/// same characters, so `JSON.parse` reads the same value.
///
/// # Examples
/// ```
/// use datamule_cli::escape::script_json;
/// assert_eq!(script_json(r#"{"id":"<!--<script>"}"#), r#"{"id":"\u003c!--\u003cscript\u003e"}"#);
/// ```
pub fn script_json(json: &str) -> String {
    let mut escaped = String::with_capacity(json.len());
    for c in json.chars() {
        match c {
            '<' => escaped.push_str("\\u003c"),
            '>' => escaped.push_str("\\u003e"),
            '&' => escaped.push_str("\\u0026"),
            '\u{2028}' => escaped.push_str("\\u2028"),
            '\u{2029}' => escaped.push_str("\\u2029"),
            c => escaped.push(c),
        }
    }
    escaped
}

/// `text` as one CSV field (RFC 4180): as it is, or in double quotes (inner quotes doubled)
/// when it holds a comma, a quote, a carriage return or a line feed.
///
/// # Examples
/// ```
/// use datamule_cli::escape::csv_field;
/// assert_eq!(csv_field("N1"), "N1");
/// assert_eq!(csv_field("a,\"b\""), "\"a,\"\"b\"\"\"");
/// ```
pub fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn script_json_parses_back_to_the_same_value() {
        let hostile = "</script><!--<script>&\u{2028}\u{2029}'\"";
        let json = serde_json::to_string(&serde_json::json!({ "id": hostile })).expect("json");
        let safe = script_json(&json);
        assert!(!safe.contains('<') && !safe.contains('>') && !safe.contains('&'));
        assert!(!safe.contains('\u{2028}') && !safe.contains('\u{2029}'));
        let back: serde_json::Value = serde_json::from_str(&safe).expect("still JSON");
        assert_eq!(back["id"], hostile);
    }

    #[test]
    fn xml_escape_leaves_no_markup_and_no_illegal_character() {
        let escaped = xml_escape("<a href='x'>&\u{0}\u{1b}\u{7f}\u{fffe}</a>\t");
        assert!(!escaped.contains(['<', '>', '\'', '"']));
        assert!(!escaped.chars().any(|c| c.is_control() && c != '\t'));
        assert!(escaped.ends_with("&lt;/a&gt;\t"));
    }

    #[test]
    fn csv_field_quotes_what_would_split_a_record() {
        for text in ["a,b", "a\nb", "a\rb", "a\"b"] {
            let field = csv_field(text);
            assert!(field.starts_with('"') && field.ends_with('"'), "{field}");
            let inner = &field[1..field.len() - 1];
            assert_eq!(inner.replace("\"\"", "\""), text);
        }
        assert_eq!(csv_field("plain id"), "plain id");
    }
}
