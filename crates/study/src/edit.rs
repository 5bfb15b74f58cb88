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
/// optional field such as a saddle's `gap`); every component before it must exist. In an array of tables
/// the component `*` stands for every entry (`saddle.*.stiffness`). Errors name `field`.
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
                "'{path}' is not a dotted path (e.g. saddle.S1.stiffness, saddle.\"S1 (0.2 L)\".gap, saddle.*.stiffness, waves.amplitude)"
            ),
        ));
    };
    let parts: Vec<&str> = parts.iter().map(|s| s.as_str()).collect();
    set_in(table, &parts, &value, path, field)
}

fn set_in(
    t: &mut toml::Table,
    parts: &[&str],
    value: &toml::Value,
    path: &str,
    field: &str,
) -> Result<()> {
    if parts.len() == 1 {
        return set_leaf(t, parts[0], value.clone(), path, field);
    }
    let key = parts[0];
    if !t.contains_key(key) {
        let have: Vec<&String> = t.keys().collect();
        return Err(StudyError::input(
            field,
            format!("'{path}': the scenario has no '{key}' (it has {have:?})"),
        ));
    }
    match t.get_mut(key).expect("checked") {
        toml::Value::Table(inner) => set_in(inner, &parts[1..], value, path, field),
        toml::Value::Array(items) => {
            let name = parts[1];
            if parts.len() < 3 {
                return Err(StudyError::input(
                    field,
                    format!("'{path}' names the [[{key}]] '{name}' itself, not one of its keys"),
                ));
            }
            if name == "*" {
                if items.is_empty() {
                    return Err(StudyError::input(
                        field,
                        format!("'{path}': the scenario has no [[{key}]] entries"),
                    ));
                }
                for x in items.iter_mut() {
                    let toml::Value::Table(e) = x else {
                        return Err(StudyError::input(
                            field,
                            format!("'{path}': '{key}' is not an array of tables"),
                        ));
                    };
                    set_in(e, &parts[2..], value, path, field)?;
                }
                return Ok(());
            }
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
            set_in(entry, &parts[2..], value, path, field)
        }
        _ => Err(StudyError::input(
            field,
            format!("'{path}': '{key}' is a value, not a table"),
        )),
    }
}

fn set_leaf(
    t: &mut toml::Table,
    last: &str,
    value: toml::Value,
    path: &str,
    field: &str,
) -> Result<()> {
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

/// The cargo a saddle (or lashing) entry sits on.
fn cargo_of(x: &toml::Value) -> Option<String> {
    x.get("cargo").and_then(|v| v.as_str()).map(String::from)
}

/// A saddle table's position `at` on its cargo, m.
pub(crate) fn saddle_at(t: &toml::Table) -> Option<f64> {
    t.get("at")
        .and_then(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)))
}

/// The saddles of one cargo in a scenario table, sorted by `at`: (the cargo, its saddle tables, every
/// cargo that has saddles). `cargo` may be omitted when the saddles hold one cargo. Errors name `field`.
pub(crate) fn cargo_saddles(
    table: &toml::Table,
    cargo: Option<&str>,
    field: &str,
) -> Result<(String, Vec<toml::Table>, Vec<String>)> {
    let bad = |m: String| Err(StudyError::input(field, m));
    let Some(toml::Value::Array(items)) = table.get("saddle") else {
        return bad("the base scenario has no [[saddle]]".into());
    };
    let mut cargos: Vec<String> = items.iter().filter_map(cargo_of).collect();
    cargos.sort();
    cargos.dedup();
    let cargo = match cargo {
        Some(c) => c.to_string(),
        None if cargos.len() == 1 => cargos[0].clone(),
        None => {
            return bad(format!(
                "the saddles hold several cargo items ({cargos:?}): give cargo = \"...\""
            ))
        }
    };
    let mut mine: Vec<toml::Table> = items
        .iter()
        .filter(|x| cargo_of(x).as_deref() == Some(cargo.as_str()))
        .filter_map(|x| x.as_table().cloned())
        .collect();
    if mine.is_empty() {
        return bad(format!(
            "no [[saddle]] on cargo '{cargo}' (saddles hold {cargos:?})"
        ));
    }
    if mine.iter().any(|t| saddle_at(t).is_none()) {
        return bad(format!(
            "a [[saddle]] on cargo '{cargo}' has no numeric 'at'"
        ));
    }
    mine.sort_by(|a, b| {
        saddle_at(a)
            .unwrap_or(0.0)
            .total_cmp(&saddle_at(b).unwrap_or(0.0))
    });
    Ok((cargo, mine, cargos))
}

/// Replaces the saddles of one cargo by `n` saddles placed evenly from `first` to `last` (m on the cargo;
/// default: the base's outermost saddles of that cargo), the equidistant layouts of a number-of-saddles
/// study (thesis section 6.2). The two end saddles copy the base's first and last saddle of that cargo
/// (with their lashing-related k_z and k_theta, thesis fig. 5.5); the interior ones copy the base's
/// interior saddle nearest the middle, or, without one, the first saddle without `linear_stiffness` and
/// `rotational_stiffness` (an interior saddle is the unilateral spring alone). The new saddles are named
/// S1..Sn (`CARGO S1`.. when other cargo has saddles too) and take the place of the old ones.
pub fn place_saddles(
    table: &mut toml::Table,
    cargo: Option<&str>,
    n: usize,
    first: Option<f64>,
    last: Option<f64>,
    field: &str,
) -> Result<()> {
    let bad = |m: String| Err(StudyError::input(field, m));
    if n < 2 {
        return bad(format!("{n} saddles: at least 2 are needed"));
    }
    let (cargo, mine, cargos) = cargo_saddles(table, cargo, field)?;
    let old_names: Vec<String> = mine
        .iter()
        .filter_map(|t| t.get("name").and_then(|v| v.as_str()).map(String::from))
        .collect();
    if let Some(toml::Value::Array(dm)) = table.get("deck_motion") {
        if dm.iter().any(|d| {
            d.get("saddle")
                .and_then(|v| v.as_str())
                .is_some_and(|s| old_names.iter().any(|o| o == s))
        }) {
            return bad(format!(
                "[[deck_motion]] names saddles of '{cargo}': generated saddles have no deck motion (use a [vessel])"
            ));
        }
    }
    let (x0, x1) = (
        saddle_at(&mine[0]).expect("checked"),
        saddle_at(&mine[mine.len() - 1]).expect("checked"),
    );
    let (a, b) = (first.unwrap_or(x0), last.unwrap_or(x1));
    if !(b > a) {
        return bad(format!(
            "first = {a} m must lie before last = {b} m on cargo '{cargo}'"
        ));
    }
    let interior = if mine.len() > 2 {
        let mid = 0.5 * (x0 + x1);
        mine[1..mine.len() - 1]
            .iter()
            .min_by(|p, q| {
                (saddle_at(p).unwrap_or(0.0) - mid)
                    .abs()
                    .total_cmp(&(saddle_at(q).unwrap_or(0.0) - mid).abs())
            })
            .cloned()
            .expect("non-empty")
    } else {
        let mut t = mine[0].clone();
        t.remove("linear_stiffness");
        t.remove("rotational_stiffness");
        t
    };
    let prefix = if cargos.len() > 1 {
        format!("{cargo} ")
    } else {
        String::new()
    };
    let generated: Vec<toml::Value> = (0..n)
        .map(|i| {
            let mut t = if i == 0 {
                mine[0].clone()
            } else if i == n - 1 {
                mine[mine.len() - 1].clone()
            } else {
                interior.clone()
            };
            let x = a + (b - a) * i as f64 / (n - 1) as f64;
            t.insert(
                "name".into(),
                toml::Value::String(format!("{prefix}S{}", i + 1)),
            );
            t.insert("at".into(), toml::Value::Float(x));
            toml::Value::Table(t)
        })
        .collect();
    let Some(toml::Value::Array(items)) = table.get_mut("saddle") else {
        unreachable!("checked above")
    };
    let pos = items
        .iter()
        .position(|x| cargo_of(x).as_deref() == Some(cargo.as_str()))
        .expect("non-empty");
    items.retain(|x| cargo_of(x).as_deref() != Some(cargo.as_str()));
    let tail = items.split_off(pos.min(items.len()));
    items.extend(generated);
    items.extend(tail);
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
    fn wildcard_sets_every_entry() {
        let mut t = table();
        set_path(&mut t, "saddle.*.stiffness", toml::Value::Float(2e8), "g").unwrap();
        for s in t["saddle"].as_array().unwrap() {
            assert_eq!(s["stiffness"], toml::Value::Float(2e8));
        }
    }

    #[test]
    fn saddles_are_placed_evenly_with_end_and_interior_properties() {
        let mut t: toml::Table = toml::from_str(
            r#"
[[saddle]]
name = "A"
cargo = "pile"
at = 14.8
stiffness = 1.0e9
linear_stiffness = 6.5e3
rotational_stiffness = 1.5e6
[[saddle]]
name = "C"
cargo = "pile"
at = 59.2
stiffness = 3.0e9
linear_stiffness = 7.0e3
[[saddle]]
name = "B"
cargo = "pile"
at = 37.0
stiffness = 2.0e9
"#,
        )
        .unwrap();
        place_saddles(&mut t, None, 5, None, None, "grid[0]").unwrap();
        let s = t["saddle"].as_array().unwrap();
        let at: Vec<f64> = s.iter().map(|x| x["at"].as_float().unwrap()).collect();
        for (a, b) in at.iter().zip([14.8, 25.9, 37.0, 48.1, 59.2]) {
            assert!((a - b).abs() < 1e-12, "{at:?}");
        }
        let k: Vec<f64> = s
            .iter()
            .map(|x| x["stiffness"].as_float().unwrap())
            .collect();
        assert_eq!(k, vec![1.0e9, 2.0e9, 2.0e9, 2.0e9, 3.0e9]);
        assert!(s[0].get("rotational_stiffness").is_some());
        assert!(s[1].get("linear_stiffness").is_none());
        assert_eq!(s[4]["linear_stiffness"].as_float(), Some(7.0e3));
        assert_eq!(s[2]["name"].as_str(), Some("S3"));
        // two saddles: the ends only; an explicit span
        place_saddles(&mut t, Some("pile"), 2, Some(10.0), Some(60.0), "g").unwrap();
        let s = t["saddle"].as_array().unwrap();
        assert_eq!(s.len(), 2);
        assert_eq!(s[1]["at"].as_float(), Some(60.0));
        let e = place_saddles(&mut t, Some("tower"), 3, None, None, "grid[1]")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("grid[1]: no [[saddle]] on cargo 'tower'"),
            "{e}"
        );
        let e = place_saddles(&mut t, None, 3, Some(50.0), Some(20.0), "grid[1]")
            .unwrap_err()
            .to_string();
        assert!(e.contains("must lie before"), "{e}");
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
