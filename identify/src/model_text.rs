//! The model file with fitted values written in: each value's expression
//! in its block (`friction { mu_k = ... }`, `params { m = ... }`) replaced
//! by the number, everything else (comments, layout) kept, so the file
//! reads as the user wrote it and runs at the estimates.

use std::collections::BTreeMap;

/// `source` with each of `values` (a parameter's name, or `block.key` of
/// the `body`, `friction` and `controller` blocks, `controller.kp` for
/// every channel's gain) written in as a number; `Err` names a value the
/// text has no single place for (a per-channel gain, an `initial.` value,
/// a value the block leaves to its default).
pub fn with_values(source: &str, values: &BTreeMap<String, f64>) -> Result<String, String> {
    let mut text = source.to_string();
    for (name, value) in values {
        let (block, key) = match name.split_once('.') {
            Some((block, key)) if ["body", "friction", "controller"].contains(&block) => {
                (block, key)
            }
            Some(_) => return Err(name.clone()),
            None => ("params", name.as_str()),
        };
        let range = value_range(&text, block, key).ok_or_else(|| name.clone())?;
        text.replace_range(range, &format!(" {value}"));
    }
    Ok(text)
}

/// The byte range of the expression after `key =` in `block { ... }`, the
/// robot's block of that name: from after the `=` to the `,` or `}` that
/// ends it, leaving what follows.
fn value_range(text: &str, block: &str, key: &str) -> Option<std::ops::Range<usize>> {
    let code = code_mask(text);
    let bytes = text.as_bytes();
    let depth = depths(bytes, &code);
    let open = find_word(text, &code, block, 0, |i| depth[i] == 1)
        .and_then(|at| next_code(bytes, &code, at + block.len()).filter(|&i| bytes[i] == b'{'))?;
    let inner = depth[open] + 1;
    let close = (open + 1..bytes.len())
        .find(|&i| code[i] && bytes[i] == b'}' && depth[i] == depth[open])?;
    let mut from = open + 1;
    let equals = loop {
        let name = find_word(text, &code, key, from, |i| i < close && depth[i] == inner)?;
        match next_code(bytes, &code, name + key.len()) {
            Some(e) if bytes[e] == b'=' && bytes.get(e + 1) != Some(&b'=') => break e,
            _ => from = name + key.len(),
        }
    };
    let end = (equals + 1..=close)
        .find(|&i| i == close || (code[i] && depth[i] == inner && bytes[i] == b','))?;
    // Keep the whitespace and comments before the end where they were.
    let mut stop = end;
    while stop > equals + 1 && (!code[stop - 1] || bytes[stop - 1].is_ascii_whitespace()) {
        stop -= 1;
    }
    Some(equals + 1..stop)
}

/// Whether each byte is code rather than a comment.
fn code_mask(text: &str) -> Vec<bool> {
    let b = text.as_bytes();
    let mut mask = vec![true; b.len()];
    let mut i = 0;
    while i < b.len() {
        if b[i..].starts_with(b"//") {
            while i < b.len() && b[i] != b'\n' {
                mask[i] = false;
                i += 1;
            }
        } else if b[i..].starts_with(b"/*") {
            while i < b.len() && !b[i..].starts_with(b"*/") {
                mask[i] = false;
                i += 1;
            }
            for m in mask.iter_mut().skip(i).take(2) {
                *m = false;
            }
            i += 2;
        } else {
            i += 1;
        }
    }
    mask
}

/// The nesting of brackets of any kind before each byte.
fn depths(bytes: &[u8], code: &[bool]) -> Vec<usize> {
    let mut depth = 0usize;
    bytes
        .iter()
        .zip(code)
        .map(|(&b, &c)| {
            if c && matches!(b, b'}' | b']' | b')') {
                depth = depth.saturating_sub(1);
            }
            let here = depth;
            if c && matches!(b, b'{' | b'[' | b'(') {
                depth += 1;
            }
            here
        })
        .collect()
}

/// The first code occurrence of `word` as a whole identifier from `from`
/// where `at` holds.
fn find_word(
    text: &str,
    code: &[bool],
    word: &str,
    from: usize,
    at: impl Fn(usize) -> bool,
) -> Option<usize> {
    let bytes = text.as_bytes();
    let ident = |i: usize| bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_';
    text[from..]
        .match_indices(word)
        .map(|(i, _)| from + i)
        .find(|&i| {
            let end = i + word.len();
            code[i] && at(i) && (i == 0 || !ident(i - 1)) && (end >= bytes.len() || !ident(end))
        })
}

/// The next code byte from `from` that is not whitespace.
fn next_code(bytes: &[u8], code: &[bool], from: usize) -> Option<usize> {
    (from..bytes.len()).find(|&i| code[i] && !bytes[i].is_ascii_whitespace())
}

#[cfg(test)]
mod tests {
    use super::with_values;
    use std::collections::BTreeMap;

    #[test]
    fn values_replace_their_expressions_and_nothing_else() {
        let source = "robot R {\n    params { m = 0.5, // mass\n J = 5e-4 }\n    friction { mu_k = 0.05, mu_s = 0.05 /* s */, c_s = 20, normal = m * g }\n}\n";
        let values = BTreeMap::from([
            ("friction.mu_s".to_string(), 0.07),
            ("friction.c_s".to_string(), 12.5),
            ("m".to_string(), 0.625),
        ]);
        let text = with_values(source, &values).unwrap();
        assert_eq!(
            text,
            "robot R {\n    params { m = 0.625, // mass\n J = 5e-4 }\n    friction { mu_k = 0.05, mu_s = 0.07 /* s */, c_s = 12.5, normal = m * g }\n}\n"
        );
        let missing = BTreeMap::from([("friction.mu_v".to_string(), 0.1)]);
        assert_eq!(
            with_values(source, &missing),
            Err("friction.mu_v".to_string())
        );
    }
}
