//! Aligned text matrices, printed the way the paper prints them.

/// `s` padded with spaces to `width` characters: a format width is bounded
/// (by `u16::MAX`), and a steered robot's symbolic entry can be longer.
fn pad(s: &str, width: usize) -> String {
    let mut out = s.to_string();
    out.push_str(&" ".repeat(width.saturating_sub(s.chars().count())));
    out
}

/// Renders `cells` (rows of strings) with a header row and a label column,
/// every column padded to its widest entry.
pub fn render(col_labels: &[String], row_labels: &[String], cells: &[Vec<String>]) -> String {
    let label_width = row_labels
        .iter()
        .map(|l| l.chars().count())
        .max()
        .unwrap_or(0);
    let widths: Vec<usize> = (0..col_labels.len())
        .map(|j| {
            cells
                .iter()
                .map(|row| row[j].chars().count())
                .chain(std::iter::once(col_labels[j].chars().count()))
                .max()
                .unwrap_or(0)
        })
        .collect();
    let mut out = String::new();
    out.push_str(&" ".repeat(label_width + 4));
    let header: Vec<String> = col_labels
        .iter()
        .zip(&widths)
        .map(|(l, w)| pad(l, *w))
        .collect();
    out.push_str(header.join("  ").trim_end());
    out.push('\n');
    for (label, row) in row_labels.iter().zip(cells) {
        let entries: Vec<String> = row.iter().zip(&widths).map(|(c, w)| pad(c, *w)).collect();
        out.push_str(&format!(
            "{label:>label_width$}  [ {} ]\n",
            entries.join("  ")
        ));
    }
    out
}

/// `v` with `digits` decimals; a value that rounds to zero prints without a
/// sign (`-1e-17` from rounding, or `-0.0`, is `0.000000`, not `-0.000000`).
pub fn fixed(v: f64, digits: usize) -> String {
    let text = format!("{v:.digits$}");
    match text.strip_prefix('-') {
        Some(rest) if rest.bytes().all(|b| b == b'0' || b == b'.') => rest.to_string(),
        _ => text,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_are_aligned() {
        let text = render(
            &["a".into(), "bb".into()],
            &["first".into(), "2nd".into()],
            &[
                vec!["cos(phi)".into(), "0".into()],
                vec!["1".into(), "-r".into()],
            ],
        );
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[1], "first  [ cos(phi)  0  ]");
        assert_eq!(lines[2], "  2nd  [ 1         -r ]");
        assert_eq!(lines[0], "         a         bb");
    }

    #[test]
    fn values_that_round_to_zero_print_without_a_sign() {
        assert_eq!(fixed(-0.0, 6), "0.000000");
        assert_eq!(fixed(-1e-17, 6), "0.000000");
        assert_eq!(fixed(-4e-7, 6), "0.000000");
        assert_eq!(fixed(-6e-7, 6), "-0.000001");
        assert_eq!(fixed(-0.5, 4), "-0.5000");
        assert_eq!(fixed(1.25, 2), "1.25");
    }
}
