//! Checks that the CLI's outputs parse as what they claim to be: the SVG figure is well-formed
//! XML, the HTML page's embedded plan data is JSON that nothing in it can break out of (and its
//! figure is XML too), and a CSV splits into the same number of fields on every row. The suite
//! runs them over every corpus plan, the CLI tests over hostile ids, and the `outputs` fuzz
//! target over fuzzed scenarios.

/// Parses `svg` as XML; `Err` says where it breaks. The root element must be `svg`.
///
/// # Examples
/// ```
/// use datamule_testkit::outputs::check_svg;
/// assert!(check_svg(r#"<svg xmlns="http://www.w3.org/2000/svg"><text>N1</text></svg>"#).is_ok());
/// assert!(check_svg("<svg><text>a<b</text></svg>").is_err());
/// ```
///
/// # Errors
/// The XML parser's message, or a wrong root element.
pub fn check_svg(svg: &str) -> Result<(), String> {
    let document = roxmltree::Document::parse(svg).map_err(|e| format!("SVG is not XML: {e}"))?;
    let root = document.root_element().tag_name().name();
    if root != "svg" {
        return Err(format!("SVG root element is `{root}`, not `svg`"));
    }
    Ok(())
}

/// Checks an HTML page from `datamule plan`: exactly two `<script>` elements (the data and the
/// code), the data block free of `<` (so neither `</script>` nor `<!--` can end it early or keep
/// it open) and parsing as JSON, and the embedded `<svg>` figure well-formed XML. Returns the
/// plan data.
///
/// # Examples
/// ```
/// use datamule_testkit::outputs::check_html;
/// let page = r#"<body><svg xmlns="http://www.w3.org/2000/svg"></svg>
/// <script id="plan-data" type="application/json">{"id":"\u003c!--"}</script><script>go()</script></body>"#;
/// assert_eq!(check_html(page).expect("fine")["id"], "<!--");
/// let broken = page.replace(r"\u003c!--", "<!--<script>");
/// assert!(check_html(&broken).is_err());
/// ```
///
/// # Errors
/// What is wrong, in words.
pub fn check_html(html: &str) -> Result<serde_json::Value, String> {
    const OPEN: &str = r#"<script id="plan-data" type="application/json">"#;
    let scripts = html.matches("<script").count();
    let closes = html.matches("</script>").count();
    if scripts != 2 || closes != 2 {
        return Err(format!(
            "HTML has {scripts} `<script` and {closes} `</script>`, expected 2 of each"
        ));
    }
    let start = html
        .find(OPEN)
        .ok_or("HTML has no plan-data script block")?
        + OPEN.len();
    let end = start
        + html[start..]
            .find("</script>")
            .ok_or("the plan-data block is not closed")?;
    let data = &html[start..end];
    if data.contains('<') {
        return Err("the plan-data block holds a raw `<`".to_string());
    }
    let value: serde_json::Value =
        serde_json::from_str(data).map_err(|e| format!("plan data is not JSON: {e}"))?;
    let svg_start = html.find("<svg").ok_or("HTML has no figure")?;
    let svg_end = html.rfind("</svg>").ok_or("the figure is not closed")? + "</svg>".len();
    check_svg(&html[svg_start..svg_end])?;
    Ok(value)
}

/// Parses `text` as CSV with a header of `columns` fields and returns the number of data rows;
/// every row must have exactly `columns` fields.
///
/// # Examples
/// ```
/// use datamule_testkit::outputs::check_csv;
/// assert_eq!(check_csv("a,b\n1,\"x,y\"\n", 2), Ok(1));
/// assert!(check_csv("a,b\n1,x,y\n", 2).is_err());
/// ```
///
/// # Errors
/// The row that does not fit, or the CSV reader's message.
pub fn check_csv(text: &str, columns: usize) -> Result<usize, String> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .from_reader(text.as_bytes());
    let header = reader
        .headers()
        .map_err(|e| format!("CSV header: {e}"))?
        .len();
    if header != columns {
        return Err(format!(
            "CSV header has {header} fields, expected {columns}"
        ));
    }
    let mut rows = 0;
    for (index, record) in reader.records().enumerate() {
        let record = record.map_err(|e| format!("CSV row {}: {e}", index + 1))?;
        if record.len() != columns {
            return Err(format!(
                "CSV row {} has {} fields, expected {columns}",
                index + 1,
                record.len()
            ));
        }
        rows += 1;
    }
    Ok(rows)
}
