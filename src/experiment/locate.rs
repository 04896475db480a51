//! Find where a key sits in YAML text, so that errors found after parsing (a negative
//! diffusivity, a polygon that is not star-shaped) can still name a line and column.
//!
//! The typed parser reports positions for syntax, type and unknown-key errors itself;
//! this covers value checks. It understands block mappings, list items (`- key:`) and
//! one-line flow mappings (`{key: value}`), which is what manifests use.

/// 1-based `(line, column)` of the last key of `path`, nested as given. An element `[i]`
/// is the i-th item (from 0) of the list under the key before it.
pub fn locate(text: &str, path: &[&str]) -> Option<(usize, usize)> {
    if path.iter().any(|k| k.is_empty()) {
        return None;
    }
    let lines: Vec<&str> = text.lines().collect();
    let (mut line, mut from) = (0usize, 0usize);
    let mut parent: Option<(usize, usize)> = None; // (line, indent of the parent key)
    let mut in_item = false;
    for key in path {
        if let Some(index) = key
            .strip_prefix('[')
            .and_then(|k| k.strip_suffix(']'))
            .and_then(|k| k.parse::<usize>().ok())
        {
            let (i, col) = list_item(&lines, parent?, index)?;
            parent = Some((i, col));
            line = i;
            from = col + 1;
            in_item = true;
            continue;
        }
        let mut hit = None;
        'scan: for (i, text_line) in lines.iter().enumerate().skip(line) {
            let start = if i == line { from } else { 0 };
            let body = strip_comment(text_line);
            let trimmed = body.trim_start();
            if trimmed.is_empty() {
                continue;
            }
            let indent = body.len() - trimmed.len();
            if let Some((pl, pi)) = parent {
                if i > pl && indent <= pi && (in_item || !trimmed.starts_with('-')) {
                    break 'scan; // left the parent's block (or its list item)
                }
            }
            let mut search = start;
            while let Some(pos) = body.get(search..).and_then(|s| s.find(key)) {
                let at = search + pos;
                let before = body[..at].trim_end();
                let after = body[at + key.len()..].trim_start();
                let boundary = before.is_empty()
                    || before.ends_with('{')
                    || before.ends_with(',')
                    || before.ends_with('-');
                if boundary && after.starts_with(':') {
                    hit = Some((i, at));
                    break 'scan;
                }
                search = at + key.len();
            }
        }
        let (i, col) = hit?;
        parent = Some((i, col));
        line = i;
        from = col + key.len();
        in_item = false;
    }
    parent.map(|(i, c)| (i + 1, c + 1))
}

/// `(line, column of its '-')` of item `index` of the block list under the key at
/// `(line, indent)`: the items are the lines of the list's own indent that start with '-'.
fn list_item(lines: &[&str], (pl, pi): (usize, usize), index: usize) -> Option<(usize, usize)> {
    let mut item_indent = None;
    let mut seen = 0;
    for (i, text_line) in lines.iter().enumerate().skip(pl + 1) {
        let body = strip_comment(text_line);
        let trimmed = body.trim_start();
        if trimmed.is_empty() {
            continue;
        }
        let indent = body.len() - trimmed.len();
        if indent < pi || (indent == pi && !trimmed.starts_with('-')) {
            return None; // left the key's block
        }
        if trimmed.starts_with('-') && *item_indent.get_or_insert(indent) == indent {
            if seen == index {
                return Some((i, indent));
            }
            seen += 1;
        }
    }
    None
}

/// 1-based `(line, column)` of the first `key: value` in YAML text, block or flow, the
/// value quoted or not: where a thing named by its value is (a pore by its `label`).
pub fn locate_value(text: &str, key: &str, value: &str) -> Option<(usize, usize)> {
    let pattern = format!("{key}:");
    text.lines().enumerate().find_map(|(i, line)| {
        let body = strip_comment(line);
        body.match_indices(&pattern).find_map(|(at, _)| {
            let rest = body[at + pattern.len()..].trim_start();
            let rest = rest.trim_start_matches(['"', '\'']);
            let ends = rest.strip_prefix(value).is_some_and(|after| {
                after.is_empty() || after.starts_with([',', '}', ' ', '"', '\''])
            });
            let boundary = at == 0 || !body.as_bytes()[at - 1].is_ascii_alphanumeric();
            (ends && boundary).then_some((i + 1, at + 1))
        })
    })
}

fn strip_comment(line: &str) -> &str {
    match line.find(" #") {
        Some(p) => &line[..p],
        None if line.trim_start().starts_with('#') => "",
        None => line,
    }
}

#[cfg(test)]
mod tests {
    use super::locate;

    #[test]
    fn finds_nested_block_and_flow_keys() {
        let text = "name: x\ngeometry:\n  shape: circle\n  radius: 1\nphysics:\n  radius: 3 # not this one\n  diffusivity: -1\nnumerics: {scheme: kt, cells: 0}\n";
        assert_eq!(locate(text, &["geometry", "radius"]), Some((4, 3)));
        assert_eq!(locate(text, &["physics", "diffusivity"]), Some((7, 3)));
        assert_eq!(locate(text, &["numerics", "cells"]), Some((8, 24)));
        assert_eq!(locate(text, &["physics", "kf0"]), None);
        assert_eq!(locate(text, &["physics"]), Some((5, 1)));
    }

    #[test]
    fn finds_a_key_of_a_list_item() {
        let text = "geometry:\n  - {shape: outline, file: a.dat}\n  - shape: outline\n    label: b\n  - {shape: outline, file: c.dat}\nphysics: {file: no}\n";
        assert_eq!(locate(text, &["geometry", "[0]", "file"]), Some((2, 22)));
        assert_eq!(locate(text, &["geometry", "[2]", "file"]), Some((5, 22)));
        assert_eq!(locate(text, &["geometry", "[1]", "label"]), Some((4, 5)));
        // A key the item does not have is not taken from the next item.
        assert_eq!(locate(text, &["geometry", "[1]", "file"]), None);
        assert_eq!(locate(text, &["geometry", "[3]", "file"]), None);
    }

    #[test]
    fn finds_a_key_by_its_value() {
        use super::locate_value;
        let text = "geometry:\n  - {shape: outline, label: P1, file: a}\n  - {shape: outline, label: P10}\n  - shape: outline\n    label: \"P2\" # the second\n";
        assert_eq!(locate_value(text, "label", "P10"), Some((3, 22)));
        assert_eq!(locate_value(text, "label", "P1"), Some((2, 22)));
        assert_eq!(locate_value(text, "label", "P2"), Some((5, 5)));
        assert_eq!(locate_value(text, "label", "P3"), None);
        assert_eq!(locate_value(text, "abel", "P1"), None);
    }

    /// Found by the manifest fuzz test: an empty key used to loop forever.
    #[test]
    fn empty_key_is_not_found_and_terminates() {
        assert_eq!(locate("a: 1\n: 2\n", &[""]), None);
        assert_eq!(locate("a: {: 2}\n", &["a", ""]), None);
    }
}
