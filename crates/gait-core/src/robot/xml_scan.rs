//! A cheap, non-recursive pass over URDF text before `urdf-rs` parses it.
//!
//! `urdf-rs` converts the XML recursively: a file of about 12,000 nested elements (84 KB)
//! overflows the stack and kills the process, and its parse time grows with the square of the
//! depth. This pass bounds what it is given ([`MAX_XML_DEPTH`], and the size
//! [`crate::io::MAX_URDF_BYTES`]) in one linear scan with a stack no deeper than the bound, and
//! names, with the line, what a parser would only report as "No elements found": a text that
//! ends inside an element (a truncated file), a root that is not `<robot>`, no element at all.
//! It also records which `<joint>` elements have no `<limit>` child, which `urdf-rs` reads as
//! the limits `[0, 0]`, and where a `<material>` holds a `<texture>` without a `filename`
//! (urdfdom and Pinocchio ignore it; `urdf-rs` refuses the file), so that [`Scan::mended`]
//! can cut it out before parsing.
//!
//! The scan understands comments, CDATA, processing instructions, a DOCTYPE (with an internal
//! subset) and quoted attribute values (which may contain `>`); everything else (names that
//! match, attributes that are well formed, entities) is left to the parser.

use super::ModelError;
use crate::io::MAX_URDF_BYTES;

/// The deepest element nesting accepted in a URDF: 64. A URDF nests about six deep (`robot`,
/// `link`, `visual`, `geometry`, `mesh`; `gazebo` plugin blocks a few more), so 64 refuses no
/// real robot while keeping the parser's recursion (and its time, quadratic in depth) small.
pub const MAX_XML_DEPTH: usize = 64;

/// What the scan learnt about the text.
#[derive(Debug, Default)]
pub(crate) struct Scan {
    /// Names of the `<joint>` elements (children of `<robot>`) that have no `<limit>` child.
    pub joints_without_limit: Vec<String>,
    /// Byte ranges of the `<texture>` elements in a `<material>` without a `filename`
    /// attribute (from the `<` of the start tag to after the end of the element).
    pub textures_without_file: Vec<std::ops::Range<usize>>,
}

impl Scan {
    /// `xml` without the file-less `<texture>` elements (the text itself when there are
    /// none). A texture gives a colour image to a visual, which the loader ignores anyway.
    pub fn mended<'a>(&self, xml: &'a str) -> std::borrow::Cow<'a, str> {
        if self.textures_without_file.is_empty() {
            return std::borrow::Cow::Borrowed(xml);
        }
        let mut out = String::with_capacity(xml.len());
        let mut from = 0;
        for range in &self.textures_without_file {
            out.push_str(&xml[from..range.start]);
            from = range.end;
        }
        out.push_str(&xml[from..]);
        std::borrow::Cow::Owned(out)
    }
}

/// An open element: its name and the byte offset of its `<`.
struct Open<'a> {
    name: &'a str,
    at: usize,
}

/// The 1-based line of byte offset `at`.
fn line(text: &str, at: usize) -> usize {
    1 + text.as_bytes()[..at]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
}

fn find(bytes: &[u8], from: usize, pattern: &[u8]) -> Option<usize> {
    bytes[from..]
        .windows(pattern.len())
        .position(|w| w == pattern)
        .map(|p| from + p)
}

/// Scans `xml` (see the module docs); `source` names it in errors.
pub(crate) fn scan(xml: &str, source: &str) -> Result<Scan, ModelError> {
    let fail = |reason: String| ModelError::Xml {
        source_name: source.to_owned(),
        reason,
    };
    if xml.len() as u64 > MAX_URDF_BYTES {
        return Err(fail(format!(
            "the text has {} bytes, more than the limit of {MAX_URDF_BYTES} bytes for a URDF",
            xml.len()
        )));
    }
    let bytes = xml.as_bytes();
    let truncated = |what: &str, at: usize| {
        fail(format!(
            "the text ends inside {what} begun at line {}: is the file truncated?",
            line(xml, at)
        ))
    };
    let mut stack: Vec<Open<'_>> = Vec::with_capacity(8);
    let mut scan = Scan::default();
    let mut root_seen = false;
    // The `<joint>` being read (a child of the root) and whether it has a `<limit>`.
    let mut joint: Option<(String, bool)> = None;
    // The offset of the open file-less `<texture>` start tag, if one is open.
    let mut texture: Option<usize> = None;
    let mut i = 0;
    while let Some(p) = bytes[i..].iter().position(|&b| b == b'<') {
        let at = i + p;
        let rest = &bytes[at..];
        if rest.starts_with(b"<!--") {
            let end = find(bytes, at + 4, b"-->").ok_or_else(|| truncated("a comment", at))?;
            i = end + 3;
        } else if rest.starts_with(b"<![CDATA[") {
            let end =
                find(bytes, at + 9, b"]]>").ok_or_else(|| truncated("a CDATA section", at))?;
            i = end + 3;
        } else if rest.starts_with(b"<?") {
            let end = find(bytes, at + 2, b"?>")
                .ok_or_else(|| truncated("a processing instruction", at))?;
            i = end + 2;
        } else if rest.starts_with(b"<!") {
            i = declaration_end(bytes, at).ok_or_else(|| truncated("a declaration", at))? + 1;
        } else if rest.starts_with(b"</") {
            let end = find(bytes, at, b">").ok_or_else(|| truncated("a closing tag", at))?;
            let Some(open) = stack.pop() else {
                let tag = &xml[at..=end];
                return Err(fail(format!(
                    "the closing tag {tag} at line {} has no element to close",
                    line(xml, at)
                )));
            };
            if open.name == "texture" && texture == Some(open.at) {
                texture = None;
                scan.textures_without_file.push(open.at..end + 1);
            }
            if stack.len() == 1 && open.name == "joint" {
                if let Some((name, false)) = joint.take() {
                    scan.joints_without_limit.push(name);
                }
            }
            i = end + 1;
        } else {
            let (name, end, self_closing) =
                start_tag(xml, at).ok_or_else(|| truncated("a tag", at))?;
            let depth = stack.len() + 1;
            if depth > MAX_XML_DEPTH {
                return Err(fail(format!(
                    "element <{name}> at line {} is nested {depth} deep; a URDF may nest at most \
                     {MAX_XML_DEPTH} elements (a real robot's nests about 6)",
                    line(xml, at)
                )));
            }
            if depth == 1 {
                if root_seen {
                    return Err(fail(format!(
                        "a second root element <{name}> at line {}: a URDF has one <robot>",
                        line(xml, at)
                    )));
                }
                root_seen = true;
                if name != "robot" {
                    return Err(fail(format!(
                        "the root element is <{name}> (line {}), expected <robot>: this is not a \
                         URDF (convert SDF, MJCF or xacro files to URDF first)",
                        line(xml, at)
                    )));
                }
            } else if depth == 2 && name == "joint" {
                let joint_name = attribute(&xml[at..end], "name").unwrap_or("").to_owned();
                if self_closing {
                    scan.joints_without_limit.push(joint_name);
                } else {
                    joint = Some((joint_name, false));
                }
            } else if depth == 3 && name == "limit" {
                if let Some((_, has_limit)) = joint.as_mut() {
                    *has_limit = true;
                }
            }
            if name == "texture"
                && stack.last().is_some_and(|o| o.name == "material")
                && attribute(&xml[at..end], "filename").is_none()
            {
                if self_closing {
                    scan.textures_without_file.push(at..end + 1);
                } else {
                    texture = Some(at);
                }
            }
            if !self_closing {
                stack.push(Open { name, at });
            }
            i = end + 1;
        }
    }
    if let Some(open) = stack.last() {
        let unclosed = stack.len();
        return Err(fail(format!(
            "the text ends inside <{}> begun at line {} ({unclosed} element{} not closed, the \
             outermost <{}>): is the file truncated?",
            open.name,
            line(xml, open.at),
            if unclosed == 1 { " is" } else { "s are" },
            stack[0].name
        )));
    }
    if !root_seen {
        return Err(fail(
            "no <robot> element: the text is empty or holds only comments and declarations"
                .to_owned(),
        ));
    }
    Ok(scan)
}

/// The offset of the `>` that ends the declaration (`<!DOCTYPE ...>`) at `at`, skipping quoted
/// strings and an internal subset in brackets.
fn declaration_end(bytes: &[u8], at: usize) -> Option<usize> {
    let mut brackets = 0usize;
    let mut quote = None;
    for (k, &b) in bytes.iter().enumerate().skip(at + 2) {
        match (quote, b) {
            (Some(q), _) if b == q => quote = None,
            (Some(_), _) => {}
            (None, b'"' | b'\'') => quote = Some(b),
            (None, b'[') => brackets += 1,
            (None, b']') => brackets = brackets.saturating_sub(1),
            (None, b'>') if brackets == 0 => return Some(k),
            _ => {}
        }
    }
    None
}

/// The start tag at `at`: its name, the offset of its `>`, and whether it is self-closing.
fn start_tag(xml: &str, at: usize) -> Option<(&str, usize, bool)> {
    let bytes = xml.as_bytes();
    let name_end = bytes[at + 1..]
        .iter()
        .position(|b| b.is_ascii_whitespace() || *b == b'/' || *b == b'>')
        .map(|p| at + 1 + p)?;
    let mut quote = None;
    for (k, &b) in bytes.iter().enumerate().skip(name_end) {
        match (quote, b) {
            (Some(q), _) if b == q => quote = None,
            (Some(_), _) => {}
            (None, b'"' | b'\'') => quote = Some(b),
            (None, b'>') => {
                let self_closing = bytes[k - 1] == b'/';
                return Some((&xml[at + 1..name_end], k, self_closing));
            }
            _ => {}
        }
    }
    None
}

/// The value of attribute `key` in the start tag `tag` (entities not decoded).
fn attribute<'a>(tag: &'a str, key: &str) -> Option<&'a str> {
    let bytes = tag.as_bytes();
    let mut k = bytes.iter().position(|b| b.is_ascii_whitespace())?;
    loop {
        while k < bytes.len() && bytes[k].is_ascii_whitespace() {
            k += 1;
        }
        let name_start = k;
        while k < bytes.len() && !bytes[k].is_ascii_whitespace() && bytes[k] != b'=' {
            k += 1;
        }
        let name = &tag[name_start..k];
        while k < bytes.len() && (bytes[k].is_ascii_whitespace() || bytes[k] == b'=') {
            k += 1;
        }
        let quote = *bytes.get(k)?;
        if quote != b'"' && quote != b'\'' {
            return None;
        }
        let value_end = k + 1 + bytes[k + 1..].iter().position(|&b| b == quote)?;
        if name == key {
            return Some(&tag[k + 1..value_end]);
        }
        k = value_end + 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reason(xml: &str) -> String {
        match scan(xml, "t.urdf") {
            Err(ModelError::Xml { reason, .. }) => reason,
            other => panic!("expected an XML error, got {other:?}"),
        }
    }

    #[test]
    fn comments_cdata_declarations_and_quoted_brackets_are_skipped() {
        let xml = "<?xml version='1.0'?>\n<!DOCTYPE robot [<!ENTITY a 'x>'>]>\n\
                   <!-- <not an element> -->\n<robot name='a>b'><link name=\"l\"/>\
                   <![CDATA[ <x> ]]></robot>";
        scan(xml, "t").expect("well formed");
    }

    #[test]
    fn depth_beyond_the_limit_names_depth_and_limit() {
        let deep = format!("<robot>{}", "<a>".repeat(MAX_XML_DEPTH));
        let r = reason(&deep);
        assert!(
            r.contains("nested 65 deep") && r.contains("at most 64"),
            "{r}"
        );
        let ok = format!(
            "<robot>{}{}</robot>",
            "<a>".repeat(MAX_XML_DEPTH - 1),
            "</a>".repeat(MAX_XML_DEPTH - 1)
        );
        scan(&ok, "t").expect("at the limit");
    }

    #[test]
    fn a_truncated_text_names_the_open_element_and_its_line() {
        let r = reason("<robot name='r'>\n  <link name='a'>\n    <inertial>");
        assert!(r.contains("<inertial> begun at line 3"), "{r}");
        assert!(
            r.contains("3 elements are not closed") && r.contains("truncated"),
            "{r}"
        );
        let r = reason("<robot name='r'>\n  <link name='a");
        assert!(r.contains("inside a tag begun at line 2"), "{r}");
        assert!(reason("").contains("no <robot> element"));
    }

    #[test]
    fn joints_without_limit_are_recorded() {
        let xml = "<robot><joint name='a' type='revolute'><limit lower='0'/></joint>\
                   <joint name=\"b\" type='revolute'><axis xyz='0 0 1'/></joint></robot>";
        assert_eq!(scan(xml, "t").expect("ok").joints_without_limit, ["b"]);
    }

    #[test]
    fn file_less_textures_in_materials_are_cut_out() {
        let xml = r#"<robot><material name="a"><texture /><color rgba="1 0 0 1"/></material>
            <material name="b"><texture></texture></material>
            <material name="c"><texture filename="t.png"/></material><texture/></robot>"#;
        let s = scan(xml, "t").unwrap();
        assert_eq!(s.textures_without_file.len(), 2);
        let mended = s.mended(xml);
        assert_eq!(mended.matches("<texture").count(), 2, "{mended}");
        assert!(mended.contains(r#"<material name="a"><color"#), "{mended}");
        assert!(
            mended.contains(r#"<material name="b"></material>"#),
            "{mended}"
        );
        assert!(mended.contains(r#"filename="t.png""#), "{mended}");
    }

    #[test]
    fn another_root_is_refused() {
        let r = reason("<sdf version='1.6'><model/></sdf>");
        assert!(
            r.contains("root element is <sdf>") && r.contains("expected <robot>"),
            "{r}"
        );
    }
}
