//! The one CSV table reader of the project (the `csv` crate underneath): comment lines, one header row naming
//! the columns, then numbered data rows. Every table format of the project (hydrodynamic tables, station
//! tables, sectional tables, sea-state spectra and components) is read through [`Table::parse`]; each reader
//! keeps its own schema (required and optional columns, units, checks) and its own messages, which name the
//! file, the line, the column and the value.
//!
//! What the reader does for every format:
//! * a line whose first non-blank character is `#` is a comment; its text is kept ([`Table::comments`]) for
//!   formats with `# key: value` header lines;
//! * blank lines are skipped;
//! * the first other line is the header, the rest are data rows, each with its 1-based line number;
//! * header names and cells are trimmed of white space.
//!
//! Numbers: [`finite`] parses a cell as a finite `f64` (NaN and infinities are rejected); fixed columns can be
//! read as serde records ([`Table::records`]).

use serde::de::DeserializeOwned;

/// How a family of files is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dialect {
    /// Field separators; one line may mix them. Lines are trimmed before they are split.
    pub delimiters: &'static [u8],
    /// `"` quotes a field (RFC 4180); otherwise it is an ordinary character.
    pub quoting: bool,
    /// When false, a row with another number of fields than the header stops the read with the csv crate's
    /// error; when true, rows keep their fields and the format checks the count with its own message.
    pub flexible: bool,
    /// Header names are lower-cased (case-insensitive column names).
    pub lowercase_header: bool,
}

impl Dialect {
    /// Comma-separated, no quoting, rows of any width, header names as written.
    pub const PLAIN: Dialect = Dialect {
        delimiters: b",",
        quoting: false,
        flexible: true,
        lowercase_header: false,
    };
}

/// A comment line: its 1-based line number and the text after the `#`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Comment {
    pub line: u64,
    pub text: String,
}

/// The header row: its line number and the column names.
#[derive(Debug, Clone, PartialEq)]
pub struct Header {
    pub line: u64,
    names: Vec<String>,
    record: csv::StringRecord,
}

impl Header {
    pub fn names(&self) -> &[String] {
        &self.names
    }

    pub fn len(&self) -> usize {
        self.names.len()
    }

    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// Index of the column `name`.
    pub fn position(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|c| c == name)
    }

    /// Index of the first column named by one of `aliases`.
    pub fn position_any(&self, aliases: &[&str]) -> Option<usize> {
        self.names
            .iter()
            .position(|c| aliases.contains(&c.as_str()))
    }

    /// Indices of the required columns, in the order of `names`, or the first name that is missing.
    pub fn require<'n>(&self, names: &[&'n str]) -> Result<Vec<usize>, &'n str> {
        names.iter().map(|n| self.position(n).ok_or(*n)).collect()
    }

    /// The names joined by `separator` (for messages).
    pub fn join(&self, separator: &str) -> String {
        self.names.join(separator)
    }
}

/// A data row: its 1-based line number and its trimmed fields.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub line: u64,
    record: csv::StringRecord,
}

impl Row {
    pub fn len(&self) -> usize {
        self.record.len()
    }

    pub fn is_empty(&self) -> bool {
        self.record.is_empty()
    }

    /// Field `i` ("" beyond the last field).
    pub fn get(&self, i: usize) -> &str {
        self.record.get(i).unwrap_or("")
    }

    pub fn fields(&self) -> impl Iterator<Item = &str> {
        self.record.iter()
    }
}

/// A cell of a serde record that does not read as its field's type (or a finite number).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CellError {
    pub line: u64,
    /// The column's name ("" when the csv crate does not say which field failed).
    pub column: String,
    /// The cell's text.
    pub value: String,
    /// The deserialiser's own message.
    pub message: String,
}

/// A parsed table.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Comment lines anywhere in the file, in file order.
    pub comments: Vec<Comment>,
    /// `None` when the file holds only comments and blank lines.
    pub header: Option<Header>,
    pub rows: Vec<Row>,
}

impl Table {
    /// Reads `text` written in `dialect`. Errors are the csv crate's (a row of another width when the dialect
    /// is not flexible).
    pub fn parse(text: &str, dialect: &Dialect) -> Result<Table, csv::Error> {
        let comments = text
            .lines()
            .enumerate()
            .filter_map(|(k, raw)| {
                raw.trim().strip_prefix('#').map(|rest| Comment {
                    line: k as u64 + 1,
                    text: rest.to_string(),
                })
            })
            .collect();
        // The csv crate takes one delimiter: the others are mapped onto it byte for byte, so byte offsets and
        // line numbers stay those of `text`. A line is trimmed before it is split: a separator in the white
        // space around it (a tab) becomes a space, not an empty field.
        let (first, others) = dialect
            .delimiters
            .split_first()
            .expect("a dialect has at least one delimiter");
        let bytes: std::borrow::Cow<[u8]> = if others.is_empty() && !first.is_ascii_whitespace() {
            text.as_bytes().into()
        } else {
            let mut out = Vec::with_capacity(text.len());
            for line in text.split_inclusive('\n') {
                let body = line.trim_start();
                let lead = line.len() - body.len();
                let body_len = body.trim_end().len();
                for (k, &b) in line.as_bytes().iter().enumerate() {
                    let inside = k >= lead && k < lead + body_len;
                    out.push(match b {
                        b'\n' | b'\r' => b,
                        _ if !inside && dialect.delimiters.contains(&b) => b' ',
                        _ if inside && others.contains(&b) => *first,
                        _ => b,
                    });
                }
            }
            out.into()
        };
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .delimiter(*first)
            .quoting(dialect.quoting)
            .flexible(dialect.flexible)
            .comment(Some(b'#'))
            .from_reader(&bytes[..]);
        let newlines: Vec<usize> = newline_offsets(text);
        let mut header: Option<Header> = None;
        let mut rows = vec![];
        for record in reader.records() {
            let mut record = record?;
            // The csv crate's position is where it started reading, before the blank and comment lines it
            // skips: step over them to the record's own first byte, and count lines from there.
            let mut start = record.position().map_or(0, |p| p.byte() as usize);
            while let Some(&b) = bytes.get(start) {
                match b {
                    b'\n' | b'\r' => start += 1,
                    b'#' => {
                        start = bytes[start..]
                            .iter()
                            .position(|&c| c == b'\n')
                            .map_or(bytes.len(), |k| start + k + 1)
                    }
                    _ => break,
                }
            }
            let line = newlines.partition_point(|&nl| nl < start) as u64 + 1;
            // Lines the csv crate passes on but that are blank or comments once trimmed (indented '#').
            let raw = text[start..].lines().next().unwrap_or("").trim();
            if raw.is_empty() || raw.starts_with('#') {
                continue;
            }
            record.trim();
            match header {
                None => {
                    let names: Vec<String> = record
                        .iter()
                        .map(|s| {
                            if dialect.lowercase_header {
                                s.to_ascii_lowercase()
                            } else {
                                s.to_string()
                            }
                        })
                        .collect();
                    let record = csv::StringRecord::from(names.clone());
                    header = Some(Header {
                        line,
                        names,
                        record,
                    });
                }
                Some(_) => rows.push(Row { line, record }),
            }
        }
        Ok(Table {
            comments,
            header,
            rows,
        })
    }

    /// Comment lines above the header (all of them when there is no header).
    pub fn comments_before_header(&self) -> impl Iterator<Item = &Comment> {
        let end = self.header.as_ref().map_or(u64::MAX, |h| h.line);
        self.comments.iter().filter(move |c| c.line < end)
    }

    /// The rows as serde records whose fields are matched to the header by name (other columns are
    /// ignored). Check the required columns with [`Header::require`] first; a cell that does not read as its
    /// field's type is a [`CellError`]. Finiteness is the format's check (the cell text: [`Table::cell`]).
    pub fn records<'t, T: DeserializeOwned + 't>(
        &'t self,
    ) -> impl Iterator<Item = Result<(&'t Row, T), CellError>> + 't {
        let header = self.header.as_ref().map(|h| &h.record);
        self.rows.iter().map(move |row| {
            row.record
                .deserialize::<T>(header)
                .map(|t| (row, t))
                .map_err(|e| {
                    let (field, message) = match e.kind() {
                        csv::ErrorKind::Deserialize { err, .. } => {
                            (err.field().map(|f| f as usize), err.to_string())
                        }
                        _ => (None, e.to_string()),
                    };
                    let column = field
                        .and_then(|f| header.and_then(|h| h.get(f)))
                        .unwrap_or("")
                        .to_string();
                    let value = field.map_or("", |f| row.get(f)).to_string();
                    CellError {
                        line: row.line,
                        column,
                        value,
                        message,
                    }
                })
        })
    }

    /// The text of `row` in the column `name` ("" when there is no such column).
    pub fn cell<'r>(&self, row: &'r Row, name: &str) -> &'r str {
        self.header
            .as_ref()
            .and_then(|h| h.position(name))
            .map_or("", |i| row.get(i))
    }
}

fn newline_offsets(text: &str) -> Vec<usize> {
    text.bytes()
        .enumerate()
        .filter_map(|(k, b)| (b == b'\n').then_some(k))
        .collect()
}

/// Why a cell is not a finite number.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NumberError {
    /// The text does not parse as a number.
    NotANumber,
    /// NaN or an infinity.
    NotFinite(f64),
}

/// Parses a cell as a finite number (Rust's float syntax: `1.5e3`, no thousands separators).
pub fn finite(text: &str) -> Result<f64, NumberError> {
    let v: f64 = text.parse().map_err(|_| NumberError::NotANumber)?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(NumberError::NotFinite(v))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const HYDRO: Dialect = Dialect {
        delimiters: b",;\t",
        quoting: false,
        flexible: true,
        lowercase_header: true,
    };

    #[test]
    fn comments_blank_lines_and_line_numbers() {
        let text =
            "# quantity: mass\n\n  # indented; comment\nI;J,Value\n\n1,1\t5\r\n   \n2,\"2\",x,\n\t3;3\t3 \t\n";
        let t = Table::parse(text, &HYDRO).unwrap();
        assert_eq!(
            t.comments,
            vec![
                Comment {
                    line: 1,
                    text: " quantity: mass".into()
                },
                Comment {
                    line: 3,
                    text: " indented; comment".into()
                }
            ]
        );
        let h = t.header.as_ref().unwrap();
        assert_eq!(
            (h.line, h.names()),
            (4, &["i", "j", "value"].map(String::from)[..])
        );
        assert_eq!(t.rows.len(), 3);
        assert_eq!(t.rows[0].line, 6);
        assert_eq!(t.rows[0].fields().collect::<Vec<_>>(), ["1", "1", "5"]);
        assert_eq!(t.rows[1].line, 8);
        assert_eq!(
            t.rows[1].fields().collect::<Vec<_>>(),
            ["2", "\"2\"", "x", ""]
        );
        // A tab around a line is white space, not an empty field.
        assert_eq!(t.rows[2].fields().collect::<Vec<_>>(), ["3", "3", "3"]);
        assert_eq!(t.comments_before_header().count(), 2);
    }

    #[test]
    fn strict_width_is_the_csv_crates_error() {
        let strict = Dialect {
            flexible: false,
            quoting: true,
            ..Dialect::PLAIN
        };
        let e = Table::parse("a,b\n1,2\n3\n", &strict).unwrap_err();
        assert!(e.to_string().contains("found record with 1 field"), "{e}");
    }

    #[derive(serde::Deserialize)]
    struct Point {
        x: f64,
        y: f64,
    }

    #[test]
    fn serde_records_name_the_failing_cell() {
        let text = "# points\ny, note, x\n\n# first\n1, a, 2\n3, b, one\n";
        let t = Table::parse(text, &Dialect::PLAIN).unwrap();
        let r: Vec<_> = t.records::<Point>().collect();
        let (row, p) = r[0].as_ref().unwrap();
        assert_eq!(
            (row.line, p.x, p.y, t.cell(row, "note")),
            (5, 2.0, 1.0, "a")
        );
        let e = r[1].as_ref().err().unwrap();
        assert_eq!(
            (e.line, e.column.as_str(), e.value.as_str()),
            (6, "x", "one")
        );
    }

    #[test]
    fn numbers() {
        assert_eq!(finite("1.5e3"), Ok(1500.0));
        assert_eq!(finite("1,5"), Err(NumberError::NotANumber));
        assert!(matches!(finite("inf"), Err(NumberError::NotFinite(v)) if v.is_infinite()));
        assert!(matches!(finite("NaN"), Err(NumberError::NotFinite(v)) if v.is_nan()));
    }
}
