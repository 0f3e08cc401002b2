//! Every CSV file the command writes goes through the csv crate (RFC 4180), so a field that
//! holds a comma or a quote (a reference named `sine 1 m, 1 Hz`, an error message) is quoted
//! and every row has the header's number of fields.

use anyhow::anyhow;
use std::path::Path;

/// Writes `header` and `rows` to `path`; a row of another length than the header is refused.
pub fn write<R, F>(path: &Path, header: &[&str], rows: R) -> anyhow::Result<()>
where
    R: IntoIterator,
    R::Item: IntoIterator<Item = F>,
    F: AsRef<[u8]>,
{
    let fail = |e: &dyn std::fmt::Display| anyhow!("cannot write {}: {e}", path.display());
    let mut w = csv::Writer::from_path(path).map_err(|e| fail(&e))?;
    w.write_record(header).map_err(|e| fail(&e))?;
    for row in rows {
        w.write_record(row).map_err(|e| fail(&e))?;
    }
    w.flush().map_err(|e| fail(&e))
}

/// A column of a table of `T`: its name and how a row's field is read off a `T`.
pub type Column<T> = (&'static str, fn(&T) -> String);

/// Writes one row per item of `items`, with the fields `columns` read off it.
pub fn write_table<'a, T: 'a>(
    path: &Path,
    columns: &[Column<T>],
    items: impl IntoIterator<Item = &'a T>,
) -> anyhow::Result<()> {
    let header: Vec<&str> = columns.iter().map(|(name, _)| *name).collect();
    write(
        path,
        &header,
        items.into_iter().map(|item| {
            columns
                .iter()
                .map(|(_, field)| field(item))
                .collect::<Vec<_>>()
        }),
    )
}

/// One record as the csv crate writes it, without its line end: for a file that grows a line
/// at a time, and for the start of a row that another program completes.
pub fn line<I, F>(fields: I) -> String
where
    I: IntoIterator<Item = F>,
    F: AsRef<[u8]>,
{
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(fields)
        .expect("writing to memory cannot fail");
    let mut bytes = w.into_inner().expect("writing to memory cannot fail");
    bytes.pop(); // the '\n' the writer ends a record with
    String::from_utf8(bytes).expect("the fields are UTF-8")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_field_with_a_comma_or_a_quote_is_quoted() {
        assert_eq!(line(["sine 1 m, 1 Hz", "pid"]), "\"sine 1 m, 1 Hz\",pid");
        assert_eq!(line(["say \"hi\"", ""]), "\"say \"\"hi\"\"\",");
        assert_eq!(line(["a", "b"]), "a,b");
    }

    #[test]
    fn a_row_of_another_length_is_refused() {
        let dir = std::env::temp_dir().join(format!("fwmav-csv-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("t.csv");
        let e = write(&path, &["a", "b"], [vec!["1", "2"], vec!["3"]]).unwrap_err();
        assert!(e.to_string().contains("cannot write"), "{e}");
        write(&path, &["a", "b"], [vec!["1", "x, y"]]).unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "a,b\n1,\"x, y\"\n");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
