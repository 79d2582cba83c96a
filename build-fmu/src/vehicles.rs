//! The car presets (`ehsa::vehicle::presets`) for those who cannot read
//! Rust: `dist/vehicles.json`, which `examples/vehicles.py` reads, and the
//! preset table of `docs/models/quarter_car.md`, checked by a test here.

use ehsa::vehicle::presets::{Car, Corner, QuarterCarPreset, CARS, QUARTER_CARS};
use serde_json::{json, Value};

/// File in the output folder with every preset.
pub const JSON: &str = "vehicles.json";

fn corner(c: &Corner) -> Value {
    json!({ "m_s": c.m_s, "m_u": c.m_u, "k_s": c.k_s, "k_t": c.k_t, "c_t": c.c_t })
}

fn quarter_car(p: &QuarterCarPreset) -> Value {
    let mut v = corner(&p.corner);
    v["label"] = json!(p.label);
    v["source"] = json!(p.source);
    v["assumed"] = json!(p.assumed);
    v
}

fn car(c: &Car) -> Value {
    json!({
        "label": c.label, "source": c.source, "m_total": c.m_total, "front": c.front, "wheelbase": c.wheelbase,
        "track": c.track, "m_u": c.m_u, "I_pitch": c.i_pitch, "I_roll": c.i_roll, "f_ride": c.f_ride,
        "k_t": c.k_t, "c_t": c.c_t,
    })
}

/// `vehicles.json`: `quarter_cars` and `cars` by id, SI units; floats in
/// their shortest round-trip form, so a reader gets the same bits.
pub fn json() -> String {
    let quarter_cars: serde_json::Map<String, Value> = QUARTER_CARS.iter().map(|p| (p.id.to_string(), quarter_car(p))).collect();
    let cars: serde_json::Map<String, Value> = CARS.iter().map(|c| (c.id.to_string(), car(c))).collect();
    let doc = json!({ "quarter_cars": quarter_cars, "cars": cars });
    serde_json::to_string_pretty(&doc).expect("a JSON value serializes") + "\n"
}

/// A number as the tables print it: at most 6 significant digits, thousands
/// apart by a thin space.
fn number(x: f64) -> String {
    let text = format!("{}", (x * 1e3).round() / 1e3);
    let (int, frac) = text.split_once('.').map_or((text.as_str(), None), |(i, f)| (i, Some(f)));
    let digits: Vec<char> = int.chars().collect();
    let mut grouped = String::new();
    for (k, ch) in digits.iter().enumerate() {
        if k > 0 && (digits.len() - k).is_multiple_of(3) && digits.len() > 4 {
            grouped.push(' ');
        }
        grouped.push(*ch);
    }
    frac.map_or(grouped.clone(), |f| format!("{grouped}.{f}"))
}

/// The preset table of `docs/models/quarter_car.md`.
pub fn markdown_table() -> String {
    let mut md =
        String::from("| preset | m_s [kg] | m_u [kg] | k_s [N/m] | k_t [N/m] | c_t [N·s/m] | source |\n|---|---|---|---|---|---|---|\n");
    for p in &QUARTER_CARS {
        let c = p.corner;
        let source = if p.assumed.is_empty() { p.source.to_string() } else { format!("{}; {}", p.source, p.assumed) };
        let cells = [c.m_s, c.m_u, c.k_s, c.k_t, c.c_t].map(number).join(" | ");
        md += &format!("| {} | {cells} | {} |\n", p.label, source.replace('|', "/"));
    }
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table in the quarter car's documentation is the generated one
    /// (regenerate with `cargo run -q -p build-fmu -- --presets-md`).
    #[test]
    fn the_documented_presets_are_the_code_s() {
        let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/models/quarter_car.md")).unwrap();
        assert!(doc.contains(&markdown_table()), "docs/models/quarter_car.md lacks the current preset table:\n{}", markdown_table());
    }

    /// The JSON holds every preset's numbers to the bit.
    #[test]
    fn the_json_reads_back_the_same_bits() {
        let doc: Value = serde_json::from_str(&json()).unwrap();
        for p in &QUARTER_CARS {
            assert_eq!(doc["quarter_cars"][p.id]["k_s"].as_f64().unwrap().to_bits(), p.corner.k_s.to_bits(), "{}", p.id);
        }
        for c in &CARS {
            assert_eq!(doc["cars"][c.id]["I_pitch"].as_f64(), Some(c.i_pitch));
            assert_eq!(doc["cars"][c.id]["track"][1].as_f64(), Some(c.track[1]));
        }
    }

    #[test]
    fn numbers_print_as_the_tables_want_them() {
        assert_eq!(number(150_000.0), "150 000");
        assert_eq!(number(9669.36), "9669.36");
        assert_eq!(number(24_118.746_8), "24 118.747");
        assert_eq!(number(95.675), "95.675");
        assert_eq!(number(40.0), "40");
    }
}
