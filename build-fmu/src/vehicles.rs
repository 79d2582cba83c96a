//! The car presets (`ehsa::vehicle::presets`) for those who cannot read
//! Rust: `dist/vehicles.json`, which `examples/vehicles.py` reads, and the
//! preset tables of `docs/models/quarter_car.md` and
//! `docs/models/full_car.md`, checked by a test here.

use ehsa::vehicle::presets::{Car, Chassis, Corner, FullCarPreset, QuarterCarPreset, CARS, FULL_CARS, QUARTER_CARS};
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

fn chassis(c: &Chassis) -> Value {
    json!({
        "m_body": c.m_body, "I_pitch": c.i_pitch, "I_roll": c.i_roll, "a": c.a, "b": c.b, "track": c.track, "m_u": c.m_u,
        "k_s": c.k_s, "k_t": c.k_t, "c_t": c.c_t,
    })
}

fn full_car(p: &FullCarPreset) -> Value {
    let mut v = chassis(&p.chassis);
    v["label"] = json!(p.label);
    v["source"] = json!(p.source);
    v["assumed"] = json!(p.assumed);
    v
}

/// `vehicles.json`: `quarter_cars`, `cars` and `full_cars` by id, SI
/// units; floats in their shortest round-trip form, so a reader gets the
/// same bits.
pub fn json() -> String {
    let quarter_cars: serde_json::Map<String, Value> = QUARTER_CARS.iter().map(|p| (p.id.to_string(), quarter_car(p))).collect();
    let cars: serde_json::Map<String, Value> = CARS.iter().map(|c| (c.id.to_string(), car(c))).collect();
    let full_cars: serde_json::Map<String, Value> = FULL_CARS.iter().map(|p| (p.id.to_string(), full_car(p))).collect();
    let doc = json!({ "quarter_cars": quarter_cars, "cars": cars, "full_cars": full_cars });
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

/// A preset's sources and assumptions in one cell.
fn sources(source: &str, assumed: &str) -> String {
    let text = if assumed.is_empty() { source.to_string() } else { format!("{source}; {assumed}") };
    text.replace('|', "/")
}

/// The preset table of `docs/models/quarter_car.md`.
pub fn markdown_table() -> String {
    let mut md =
        String::from("| preset | m_s [kg] | m_u [kg] | k_s [N/m] | k_t [N/m] | c_t [N·s/m] | source |\n|---|---|---|---|---|---|---|\n");
    for p in &QUARTER_CARS {
        let c = p.corner;
        let cells = [c.m_s, c.m_u, c.k_s, c.k_t, c.c_t].map(number).join(" | ");
        md += &format!("| {} | {cells} | {} |\n", p.label, sources(p.source, p.assumed));
    }
    md
}

/// A row of the full-car table: its label and the value of a chassis.
type Row = (&'static str, fn(&Chassis) -> f64);

/// The preset table of `docs/models/full_car.md`: a column per preset.
pub fn full_car_table() -> String {
    let mut md = String::from("| parameter |");
    for p in &FULL_CARS {
        md += &format!(" {} |", p.label);
    }
    md += &format!("\n|---|{}\n", "---|".repeat(FULL_CARS.len()));
    let rows: [Row; 14] = [
        ("m_body [kg]", |c| c.m_body),
        ("I_pitch [kg·m²]", |c| c.i_pitch),
        ("I_roll [kg·m²]", |c| c.i_roll),
        ("a [m]", |c| c.a),
        ("b [m]", |c| c.b),
        ("track_front [m]", |c| c.track[0]),
        ("track_rear [m]", |c| c.track[1]),
        ("m_u_front [kg]", |c| c.m_u[0]),
        ("m_u_rear [kg]", |c| c.m_u[1]),
        ("k_s_front [N/m]", |c| c.k_s[0]),
        ("k_s_rear [N/m]", |c| c.k_s[1]),
        ("k_t [N/m]", |c| c.k_t),
        ("c_t [N·s/m]", |c| c.c_t),
        ("body share on one front corner [kg]", |c| c.corner_sprung_mass(0)),
    ];
    for (name, value) in rows {
        md += &format!("| {name} |");
        for p in &FULL_CARS {
            md += &format!(" {} |", number(value(&p.chassis)));
        }
        md += "\n";
    }
    md += "| source |";
    for p in &FULL_CARS {
        md += &format!(" {} |", sources(p.source, p.assumed));
    }
    md + "\n"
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
        let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/models/full_car.md")).unwrap();
        assert!(doc.contains(&full_car_table()), "docs/models/full_car.md lacks the current preset table:\n{}", full_car_table());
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
        for p in &FULL_CARS {
            assert_eq!(doc["full_cars"][p.id]["k_s"][1].as_f64().unwrap().to_bits(), p.chassis.k_s[1].to_bits(), "{}", p.id);
            assert_eq!(doc["full_cars"][p.id]["a"].as_f64().unwrap().to_bits(), p.chassis.a.to_bits(), "{}", p.id);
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
