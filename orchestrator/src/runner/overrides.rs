//! `--set key.path=value`: edits of a scenario's parsed TOML document made
//! *before* the normal parse, so an override is validated exactly like the
//! file (same field names in errors, same ranges, unknown keys refused by
//! the schema itself). The value is a TOML value (`0.3`, `true`, `"x"`,
//! `[1, 2]`); a bare word that is not one is taken as a string.

use swarm_ppl_shared::{Error, Result};

/// One `--set` override, as parsed from the command line.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    /// Dotted path of the field (`learning.epsilon`).
    pub path: Vec<String>,
    /// The new value.
    pub value: toml::Value,
    /// As given (`learning.epsilon=0.3`), for run.json and errors.
    pub text: String,
}

impl std::str::FromStr for Override {
    type Err = String;

    /// Parse `key.path=value` (a clap value parser).
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        let (key, value) = s
            .split_once('=')
            .ok_or_else(|| format!("{s:?}: expected KEY=VALUE, e.g. learning.epsilon=0.3"))?;
        let path: Vec<String> = key
            .trim()
            .split('.')
            .map(|p| p.trim().to_string())
            .collect();
        if path.iter().any(String::is_empty) {
            return Err(format!(
                "{s:?}: the key {key:?} has an empty part; expected e.g. learning.epsilon"
            ));
        }
        let value = parse_value(value.trim());
        Ok(Override {
            path,
            value,
            text: s.to_string(),
        })
    }
}

impl std::fmt::Display for Override {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.text)
    }
}

/// A TOML value, or the text as a string when it is not one.
fn parse_value(text: &str) -> toml::Value {
    toml::from_str::<toml::Table>(&format!("v = {text}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(text.to_string()))
}

/// Apply `overrides` in order to the scenario `text` (from `origin`) and
/// give back the edited document's text; with none, `text` unchanged.
/// Only the document's shape is checked here (a key under a value that is
/// not a table); the schema checks the rest when the text is parsed.
pub fn apply(text: &str, origin: &str, overrides: &[Override]) -> Result<String> {
    if overrides.is_empty() {
        return Ok(text.to_string());
    }
    let mut doc: toml::Table = toml::from_str(text)
        .map_err(|e| Error::input(format!("{origin}: not a TOML document: {}", e.message())))?;
    for o in overrides {
        let (last, parents) = o.path.split_last().expect("a key has at least one part");
        let mut table = &mut doc;
        for (depth, part) in parents.iter().enumerate() {
            let entry = table
                .entry(part.clone())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            table = entry.as_table_mut().ok_or_else(|| {
                Error::input(format!(
                    "--set {o}: {} is a value, not a table, in {origin}",
                    o.path[..=depth].join(".")
                ))
            })?;
        }
        table.insert(last.clone(), o.value.clone());
    }
    toml::to_string(&doc).map_err(|e| Error::input(format!("{origin}: after --set: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set(s: &str) -> Override {
        s.parse().unwrap()
    }

    #[test]
    fn values_are_toml_or_strings() {
        assert_eq!(set("a.b=0.3").value, toml::Value::Float(0.3));
        assert_eq!(set("a=7").value, toml::Value::Integer(7));
        assert_eq!(set("a=true").value, toml::Value::Boolean(true));
        assert_eq!(set("a=fixed").value, toml::Value::String("fixed".into()));
        assert_eq!(set("a.b = 2").path, ["a", "b"]);
        assert!("a.b".parse::<Override>().is_err());
        assert!("a..b=1".parse::<Override>().is_err());
    }

    #[test]
    fn edits_nested_tables_and_refuses_a_key_under_a_value() {
        let text = "name = \"x\"\n[learning]\nepsilon = 0.1\n";
        let out = apply(text, "f.toml", &[set("learning.epsilon=0.3"), set("a.b=1")]).unwrap();
        let doc: toml::Table = toml::from_str(&out).unwrap();
        assert_eq!(doc["learning"]["epsilon"].as_float(), Some(0.3));
        assert_eq!(doc["a"]["b"].as_integer(), Some(1));
        let e = apply(text, "f.toml", &[set("name.x=1")]).unwrap_err();
        assert!(e.to_string().contains("name is a value"), "{e}");
        assert_eq!(apply(text, "f.toml", &[]).unwrap(), text);
    }
}
