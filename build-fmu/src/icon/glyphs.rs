//! What each icon shows: the parts that tell one design from another.

use super::parts::*;

/// Double-acting cylinder in oil, the rectifier's two check valves, the
/// hydraulic motor and the generator on its shaft.
pub fn hydraulic() -> String {
    [
        line(&[(96.0, 96.0), (164.0, 96.0)], 5.0),
        line(&[(96.0, 186.0), (134.0, 186.0), (134.0, 96.0)], 5.0),
        line(&[(190.0, 118.0), (190.0, 162.0)], 8.0),
        cylinder(30.0, 74.0, 66.0, 140.0, 136.0, OIL),
        eye(63.0, 226.0),
        check_valve(112.0, 96.0, 0.0),
        check_valve(134.0, 146.0, -90.0),
        motor(190.0, 96.0, 26.0, true),
        generator(190.0, 186.0, 28.0),
    ]
    .concat()
}

/// The rack, the pinion it turns and the generator the gears drive.
pub fn rack_pinion() -> String {
    let teeth: String = (0..12).map(|k| rect(98.0, 36.0 + 16.0 * k as f64, 10.0, 8.0, STEEL)).collect();
    [
        line(&[(140.0, 128.0), (200.0, 128.0)], 8.0),
        teeth,
        rect(66.0, 24.0, 32.0, 208.0, STEEL),
        gear(140.0, 128.0, 26.0, 36.0, 12),
        generator(206.0, 128.0, 28.0),
    ]
    .concat()
}

/// The air cylinder, the receiver tank it fills, and the air motor with
/// the generator the tank feeds.
pub fn pneumatic() -> String {
    [
        line(&[(86.0, 192.0), (124.0, 192.0)], 5.0),
        line(&[(148.0, 70.0), (148.0, 40.0), (206.0, 40.0), (206.0, 74.0)], 5.0),
        line(&[(206.0, 118.0), (206.0, 160.0)], 8.0),
        cylinder(28.0, 74.0, 58.0, 140.0, 132.0, AIR),
        eye(57.0, 226.0),
        format!(r#"<rect x="124" y="70" width="48" height="150" rx="24" fill="{AIR}" stroke="{DARK}" stroke-width="4"/>"#),
        check_valve(103.0, 192.0, 0.0),
        motor(206.0, 96.0, 22.0, false),
        generator(206.0, 182.0, 24.0),
    ]
    .concat()
}

/// The generator on the screw's thread and the ball nut that turns it.
pub fn ball_screw() -> String {
    let thread: String = (0..16)
        .map(|k| {
            let y = 96.0 + 8.0 * k as f64;
            line(&[(118.0, y + 6.0), (138.0, y)], 3.0)
        })
        .collect();
    let balls: String = [150.0, 166.0, 182.0].iter().map(|&y| circle(112.0, y, 5.0, "white") + &circle(144.0, y, 5.0, "white")).collect();
    [
        rect(118.0, 84.0, 20.0, 140.0, STEEL),
        thread,
        rect(92.0, 140.0, 72.0, 52.0, DARK),
        balls,
        generator(128.0, 56.0, 32.0),
        eye(128.0, 226.0),
    ]
    .concat()
}

/// The pulley with the cable round it, the skate the cable ends pull, and
/// the generator on the pulley's shaft.
pub fn cable() -> String {
    [
        line(&[(128.0, 96.0), (200.0, 96.0)], 8.0),
        circle(128.0, 96.0, 50.0, STEEL),
        circle(128.0, 96.0, 38.0, MASS),
        circle(128.0, 96.0, 10.0, "white"),
        format!(r#"<path d="M78,176 L78,96 A50,50 0 0 1 178,96 L178,176" fill="none" stroke="{DARK}" stroke-width="6"/>"#),
        rect(66.0, 176.0, 124.0, 26.0, MASS),
        rect(118.0, 202.0, 20.0, 16.0, STEEL),
        eye(128.0, 226.0),
        generator(210.0, 96.0, 26.0),
    ]
    .concat()
}

/// Body and wheel masses, the suspension spring and damper between them,
/// the tyre's spring on the road.
pub fn quarter_car() -> String {
    let hatch: String = (0..10).map(|k| line(&[(46.0 + 17.0 * k as f64, 230.0), (58.0 + 17.0 * k as f64, 218.0)], 3.0)).collect();
    [
        spring(90.0, 74.0, 136.0, 28.0, 4),
        dashpot(166.0, 74.0, 136.0, 28.0),
        spring(128.0, 172.0, 218.0, 26.0, 3),
        rect(44.0, 26.0, 168.0, 48.0, MASS),
        rect(70.0, 136.0, 116.0, 36.0, MASS),
        line(&[(36.0, 218.0), (220.0, 218.0)], 5.0),
        hatch,
    ]
    .concat()
}

/// A car from the side: the body on a spring and an absorber at each
/// axle, the wheels on the road.
pub fn full_car() -> String {
    let hatch: String = (0..11).map(|k| line(&[(30.0 + 18.0 * k as f64, 236.0), (42.0 + 18.0 * k as f64, 224.0)], 3.0)).collect();
    let axle =
        |x: f64| [spring(x - 14.0, 104.0, 166.0, 16.0, 3), dashpot(x + 14.0, 104.0, 166.0, 16.0), circle(x, 190.0, 32.0, MASS)].concat();
    [
        format!(
            r#"<path d="M26,104 L26,74 L70,74 L96,36 L168,36 L196,74 L230,74 L230,104 Z" fill="{MASS}" stroke="{DARK}" stroke-width="5"/>"#
        ),
        axle(66.0),
        axle(190.0),
        line(&[(24.0, 224.0), (232.0, 224.0)], 5.0),
        hatch,
    ]
    .concat()
}

/// A damper, for a model without a drawing of its own.
pub fn damper() -> String {
    [eye(128.0, 30.0), dashpot(128.0, 39.0, 217.0, 64.0), eye(128.0, 226.0)].concat()
}
