//! Aligned text matrices, printed the way the paper prints them.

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
        .map(|(l, w)| format!("{l:<w$}"))
        .collect();
    out.push_str(header.join("  ").trim_end());
    out.push('\n');
    for (label, row) in row_labels.iter().zip(cells) {
        let entries: Vec<String> = row
            .iter()
            .zip(&widths)
            .map(|(c, w)| format!("{c:<w$}"))
            .collect();
        out.push_str(&format!(
            "{label:>label_width$}  [ {} ]\n",
            entries.join("  ")
        ));
    }
    out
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
}
