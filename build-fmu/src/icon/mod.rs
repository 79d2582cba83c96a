//! The FMU's icon: drawn as SVG from the parts of its design, rasterized
//! to the PNG the standards name (`model.png` at the root of an FMI 2.0
//! archive, `terminalsAndIcons/icon.png` in an FMI 3.0 one, which may carry
//! the SVG beside it as `icon.svg`).
//!
//! Rasterized by `resvg` (with its own `tiny-skia` renderer and PNG
//! encoder), with its default features off: no text, no fonts, no raster
//! images, which the icons do not use. One drawing, in SVG, then serves the
//! PNG, the FMI 3.0 `icon.svg` and the page's heading; drawing the pixels
//! ourselves would need a second drawing or our own rasterizer.

mod glyphs;
mod parts;

use resvg::{tiny_skia, usvg};

/// Side of the icon [px].
pub const SIZE: u32 = 256;

/// What an icon shows: one drawing per design, a damper for any other.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Icon {
    Hydraulic,
    RackPinion,
    Pneumatic,
    BallScrew,
    Cable,
    QuarterCar,
    FullCar,
    Damper,
}

impl Icon {
    /// The icon of the model in `src/<folder>/<module>.rs`.
    pub fn of(module: &str) -> Icon {
        match module {
            "hydraulic" => Icon::Hydraulic,
            "rack_pinion" => Icon::RackPinion,
            "pneumatic" => Icon::Pneumatic,
            "ball_screw" => Icon::BallScrew,
            "cable" => Icon::Cable,
            "quarter_car" => Icon::QuarterCar,
            "full_car" => Icon::FullCar,
            _ => Icon::Damper,
        }
    }

    /// The icon as an SVG document.
    pub fn svg(self) -> String {
        let glyph = match self {
            Icon::Hydraulic => glyphs::hydraulic(),
            Icon::RackPinion => glyphs::rack_pinion(),
            Icon::Pneumatic => glyphs::pneumatic(),
            Icon::BallScrew => glyphs::ball_screw(),
            Icon::Cable => glyphs::cable(),
            Icon::QuarterCar => glyphs::quarter_car(),
            Icon::FullCar => glyphs::full_car(),
            Icon::Damper => glyphs::damper(),
        };
        format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{SIZE}\" height=\"{SIZE}\" viewBox=\"0 0 {SIZE} {SIZE}\">\
<rect x=\"6\" y=\"6\" width=\"244\" height=\"244\" rx=\"28\" fill=\"#f4f7fa\" stroke=\"{}\" stroke-width=\"6\"/>{glyph}</svg>\n",
            parts::DARK
        )
    }

    /// The icon as a PNG of [`SIZE`] × [`SIZE`] pixels.
    pub fn png(self) -> Result<Vec<u8>, String> {
        let tree = usvg::Tree::from_str(&self.svg(), &usvg::Options::default()).map_err(|e| format!("icon {self:?}: {e}"))?;
        let mut pixmap = tiny_skia::Pixmap::new(SIZE, SIZE).ok_or("icon: no pixmap")?;
        resvg::render(&tree, tiny_skia::Transform::default(), &mut pixmap.as_mut());
        pixmap.encode_png().map_err(|e| format!("icon {self:?}: {e}"))
    }
}

#[cfg(test)]
mod tests {
    use super::{Icon, SIZE};

    /// Every published model's icon is a PNG of the declared size, each
    /// design its own drawing (the absorbers are told apart by their icons),
    /// none the damper of a model without one.
    #[test]
    fn each_model_has_its_own_icon_of_the_declared_size() {
        let published = ["HydraulicEHSA", "RackPinionEHSA", "PneumaticEHSA", "BallScrewEHSA", "CableEHSA", "QuarterCar", "FullCar"];
        let mut drawn = Vec::new();
        for identifier in published {
            let entry = ehsa::registry::by_identifier(identifier).expect("registered");
            let icon = Icon::of(entry.module);
            assert_ne!(icon, Icon::Damper, "{identifier} has no drawing of its own");
            let png = icon.png().unwrap();
            assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{identifier}");
            // IHDR: width and height, big-endian, after the signature and the chunk header.
            assert_eq!((&png[16..20], &png[20..24]), (&SIZE.to_be_bytes()[..], &SIZE.to_be_bytes()[..]));
            drawn.push(png);
        }
        drawn.push(Icon::Damper.png().unwrap());
        for (i, a) in drawn.iter().enumerate() {
            assert!(drawn[i + 1..].iter().all(|b| a != b), "two models share an icon");
        }
    }
}
