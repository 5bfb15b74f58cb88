//! Dotted paths into a scenario: `waves.amplitude` (a key of a table), `saddle.S1.stiffness` (an entry of an
//! array of tables picked by its `name`, or by `beam` for `[[cargo]]`), `gravity` (a top-level key).

use crate::{Result, StudyError};

/// The key that names the entries of an array of tables.
fn entry_name(t: &toml::Table) -> Option<&str> {
    t.get("name")
        .or_else(|| t.get("beam"))
        .and_then(|v| v.as_str())
}

/// The components of a dotted path; a component in double quotes may contain dots and spaces
/// (`saddle."S1 (0.2 L)".stiffness`), as in TOML's own dotted keys.
pub fn split_path(path: &str) -> Option<Vec<String>> {
    let mut parts = Vec::new();
    let mut cur = String::new();
    let mut quoted = false;
    let mut was_quoted = false;
    for ch in path.chars() {
        match (ch, quoted) {
            ('"', false) if cur.is_empty() => {
                quoted = true;
                was_quoted = true;
            }
            ('"', true) => quoted = false,
            ('.', false) => {
                if cur.is_empty() && !was_quoted {
                    return None;
                }
                parts.push(std::mem::take(&mut cur));
                was_quoted = false;
            }
            (c, _) => cur.push(c),
        }
    }
    if quoted || (cur.is_empty() && !was_quoted) {
        return None;
    }
    parts.push(cur);
    Some(parts)
}

/// Sets `path` in `table` to `value`. The last component may be a key the entry does not have yet (an
/// optional field such as a saddle's `gap`); every component before it must exist. Errors name `field`.
pub fn set_path(
    table: &mut toml::Table,
    path: &str,
    value: toml::Value,
    field: &str,
) -> Result<()> {
    let Some(parts) = split_path(path) else {
        return Err(StudyError::input(
            field,
            format!(
                "'{path}' is not a dotted path (e.g. saddle.S1.stiffness, saddle.\"S1 (0.2 L)\".gap, waves.amplitude)"
            ),
        ));
    };
    let parts: Vec<&str> = parts.iter().map(|s| s.as_str()).collect();
    let mut t = table;
    let mut i = 0;
    while i + 1 < parts.len() {
        let key = parts[i];
        if !t.contains_key(key) {
            let have: Vec<&String> = t.keys().collect();
            return Err(StudyError::input(
                field,
                format!("'{path}': the scenario has no '{key}' (it has {have:?})"),
            ));
        }
        let v = t.get_mut(key).expect("checked");
        match v {
            toml::Value::Table(inner) => {
                t = inner;
                i += 1;
            }
            toml::Value::Array(items) => {
                let Some(name) = parts.get(i + 1) else {
                    unreachable!()
                };
                let names: Vec<String> = items
                    .iter()
                    .filter_map(|x| x.as_table().and_then(entry_name).map(String::from))
                    .collect();
                let Some(entry) = items.iter_mut().find_map(|x| match x {
                    toml::Value::Table(e) if entry_name(e) == Some(name) => Some(e),
                    _ => None,
                }) else {
                    return Err(StudyError::input(
                        field,
                        format!("'{path}': no [[{key}]] named '{name}' (there are {names:?})"),
                    ));
                };
                if i + 2 >= parts.len() {
                    return Err(StudyError::input(
                        field,
                        format!(
                            "'{path}' names the [[{key}]] '{name}' itself, not one of its keys"
                        ),
                    ));
                }
                t = entry;
                i += 2;
            }
            _ => {
                return Err(StudyError::input(
                    field,
                    format!("'{path}': '{key}' is a value, not a table"),
                ))
            }
        }
    }
    let last = parts[parts.len() - 1];
    if let Some(old) = t.get(last) {
        // a float field stays a float: 1 in a grid of saddle counts must not turn stiffness into an integer
        let ok = matches!(
            (old, &value),
            (
                toml::Value::Float(_),
                toml::Value::Float(_) | toml::Value::Integer(_)
            ) | (toml::Value::Integer(_), toml::Value::Integer(_))
                | (toml::Value::Boolean(_), toml::Value::Boolean(_))
                | (toml::Value::String(_), toml::Value::String(_))
        );
        if !ok {
            return Err(StudyError::input(
                field,
                format!(
                    "'{path}' is a {} in the scenario; the study gives {value}",
                    old.type_str()
                ),
            ));
        }
        let value = match (old, value) {
            (toml::Value::Float(_), toml::Value::Integer(n)) => toml::Value::Float(n as f64),
            (_, v) => v,
        };
        t.insert(last.to_string(), value);
    } else {
        t.insert(last.to_string(), value);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table() -> toml::Table {
        toml::from_str(
            r#"
gravity = 9.81
[[saddle]]
name = "S1"
stiffness = 1.1e9
[[saddle]]
name = "S2"
stiffness = 1.1e9
[[cargo]]
beam = "pile"
count = 4
[waves]
omega = 0.6
amplitude = 3.0
"#,
        )
        .unwrap()
    }

    #[test]
    fn paths_pick_named_entries_and_keep_floats_floats() {
        let mut t = table();
        set_path(&mut t, "saddle.S2.stiffness", toml::Value::Integer(5), "g").unwrap();
        set_path(&mut t, "saddle.S2.gap", toml::Value::Float(0.004), "g").unwrap();
        set_path(&mut t, "cargo.pile.count", toml::Value::Integer(2), "g").unwrap();
        set_path(&mut t, "waves.amplitude", toml::Value::Float(1.0), "g").unwrap();
        let s = t["saddle"].as_array().unwrap();
        assert_eq!(s[1]["stiffness"], toml::Value::Float(5.0));
        assert_eq!(s[1]["gap"], toml::Value::Float(0.004));
        assert_eq!(s[0]["stiffness"], toml::Value::Float(1.1e9));
        assert_eq!(
            t["cargo"].as_array().unwrap()[0]["count"],
            toml::Value::Integer(2)
        );
        assert_eq!(t["waves"]["amplitude"], toml::Value::Float(1.0));
    }

    #[test]
    fn unknown_entries_and_wrong_types_name_the_field() {
        let mut t = table();
        let e = set_path(
            &mut t,
            "saddle.S9.stiffness",
            toml::Value::Float(1.0),
            "grid[0]",
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.starts_with("grid[0]: 'saddle.S9.stiffness': no [[saddle]] named 'S9'"),
            "{e}"
        );
        let e = set_path(&mut t, "wave.amplitude", toml::Value::Float(1.0), "grid[1]")
            .unwrap_err()
            .to_string();
        assert!(e.contains("the scenario has no 'wave'"), "{e}");
        let e = set_path(
            &mut t,
            "saddle.S1.stiffness",
            toml::Value::String("stiff".into()),
            "grid[2]",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("is a float in the scenario"), "{e}");
        assert!(set_path(&mut t, "saddle..x", toml::Value::Float(1.0), "g").is_err());
        assert_eq!(
            split_path(r#"saddle."S1 (0.2 L)".gap"#).unwrap(),
            vec!["saddle", "S1 (0.2 L)", "gap"]
        );
        assert!(split_path(r#"saddle."S1.gap"#).is_none());
    }
}
