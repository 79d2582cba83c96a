//! The cars the vehicle models are set up for, each written once with its
//! source. The `QuarterCar` FMU takes its defaults from [`PAPER_002`], the
//! `FullCar` FMU from [`PAPER_002_CAR`]; build-fmu writes the SSP parameter
//! sets, `dist/vehicles.json` (which `examples/vehicles.py` reads) and the
//! preset tables of `docs/models/quarter_car.md` and
//! `docs/models/full_car.md` from [`QUARTER_CARS`], [`CARS`] and
//! [`FULL_CARS`].

use std::f64::consts::PI;

/// One corner of a car as a 2-DOF quarter car.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Corner {
    /// Sprung mass carried by the corner m_s [kg].
    pub m_s: f64,
    /// Unsprung mass (wheel, hub, brake) m_u [kg].
    pub m_u: f64,
    /// Suspension spring stiffness k_s [N/m].
    pub k_s: f64,
    /// Tyre vertical stiffness k_t [N/m].
    pub k_t: f64,
    /// Tyre damping c_t [N·s/m].
    pub c_t: f64,
}

/// A whole car, as paper 003's 7-DOF model needs it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Car {
    /// Short name (`twizy`, `focus`): the key the designs and examples use.
    pub id: &'static str,
    pub label: &'static str,
    pub source: &'static str,
    /// Total mass with a 75 kg driver [kg].
    pub m_total: f64,
    /// Share of the sprung mass on the front axle [-].
    pub front: f64,
    /// Wheelbase a + b [m].
    pub wheelbase: f64,
    /// Track front and rear [m].
    pub track: [f64; 2],
    /// Unsprung mass per wheel, front and rear [kg].
    pub m_u: [f64; 2],
    /// Body pitch and roll inertia about the centre of gravity [kg·m²].
    pub i_pitch: f64,
    pub i_roll: f64,
    /// Ride frequency front and rear [Hz]: k_s = (2π·f)²·m_corner.
    pub f_ride: [f64; 2],
    /// Tyre stiffness [N/m] and damping [N·s/m], every wheel.
    pub k_t: f64,
    pub c_t: f64,
}

/// Paper 002's car.
pub const PAPER_002_SOURCE: &str = "paper 002 Table 1; its passive damper B2 = 1000 N.s/m is replaced by the absorber; \
the tyre damping B1 is printed \"150 N/m\", read as N.s/m";

/// Paper 002 Table 1: the `QuarterCar` FMU's defaults.
pub const PAPER_002: Corner = Corner { m_s: 300.0, m_u: 40.0, k_s: 15_000.0, k_t: 150_000.0, c_t: 150.0 };

/// Paper 003 puts its absorbers into the Twizy and the Focus, but its
/// parameter table (Fig. 12) is an image missing from the text: every
/// value not marked as a maker's figure is assumed typical for such a car.
const ASSUMED: &str = "75 kg driver; weight split, unsprung masses, inertias, ride frequencies and tyre assumed typical \
(paper 003 Fig. 12 is missing from its text)";

/// Renault Twizy 45.
pub const TWIZY: Car = Car {
    id: "twizy",
    label: "Renault Twizy 45",
    source: "wheelbase 1.686 m, tracks 1.094/1.080 m, curb 450 kg: Renault specification",
    m_total: 450.0 + 75.0,
    front: 0.43,
    wheelbase: 1.686,
    track: [1.094, 1.080],
    m_u: [18.0, 22.0],
    i_pitch: 180.0,
    i_roll: 60.0,
    f_ride: [1.6, 1.6],
    k_t: 130e3,
    c_t: 100.0,
};

/// Ford Focus Mk3, 5-door.
pub const FOCUS: Car = Car {
    id: "focus",
    label: "Ford Focus Mk3",
    source: "wheelbase 2.648 m, tracks 1.544/1.534 m, curb 1300 kg: Ford specification (Mk3)",
    m_total: 1300.0 + 75.0,
    front: 0.60,
    wheelbase: 2.648,
    track: [1.544, 1.534],
    m_u: [45.0, 40.0],
    i_pitch: 1950.0,
    i_roll: 450.0,
    f_ride: [1.3, 1.45],
    k_t: 220e3,
    c_t: 100.0,
};

/// The whole cars.
pub const CARS: [Car; 2] = [TWIZY, FOCUS];

/// A whole car as the 7-DOF model takes it: the `FullCar` FMU's
/// parameters of a car.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Chassis {
    /// Sprung mass, the body [kg].
    pub m_body: f64,
    /// Body pitch and roll inertia about the centre of gravity [kg·m²].
    pub i_pitch: f64,
    pub i_roll: f64,
    /// Centre of gravity to the front and to the rear axle [m].
    pub a: f64,
    pub b: f64,
    /// Track front and rear [m].
    pub track: [f64; 2],
    /// Unsprung mass of one wheel, front and rear [kg].
    pub m_u: [f64; 2],
    /// Suspension spring of one corner, front and rear [N/m].
    pub k_s: [f64; 2],
    /// Tyre stiffness [N/m] and damping [N·s/m], every wheel.
    pub k_t: f64,
    pub c_t: f64,
}

impl Chassis {
    /// The quarter car `corner` at each of the four corners of a body
    /// with this wheelbase and track [m], its centre of gravity midway,
    /// its inertias those of its mass at the corners (I_pitch = m·a·b,
    /// I_roll = m·(t/2)²): then, on a road the same under both sides,
    /// heave and pitch are the quarter car at each axle.
    pub const fn of_corners(corner: Corner, wheelbase: f64, track: f64) -> Chassis {
        let (m_body, a) = (4.0 * corner.m_s, 0.5 * wheelbase);
        Chassis {
            m_body,
            i_pitch: m_body * a * a,
            i_roll: m_body * 0.25 * track * track,
            a,
            b: a,
            track: [track, track],
            m_u: [corner.m_u, corner.m_u],
            k_s: [corner.k_s, corner.k_s],
            k_t: corner.k_t,
            c_t: corner.c_t,
        }
    }

    /// Corner `axle`'s share of the body (0 front, 1 rear) [kg]: the
    /// static load of the body on one of the axle's corners over g.
    pub const fn corner_sprung_mass(&self, axle: usize) -> f64 {
        let other_arm = if axle == 0 { self.b } else { self.a };
        0.5 * self.m_body * other_arm / (self.a + self.b)
    }
}

/// The geometry of paper 002's car, which the paper does not give:
/// a mid-size car's wheelbase and track [m].
const PAPER_002_WHEELBASE: f64 = 2.6;
const PAPER_002_TRACK: f64 = 1.5;

/// Paper 002's quarter car at every corner: the `FullCar` FMU's defaults.
pub const PAPER_002_CAR: Chassis = Chassis::of_corners(PAPER_002, PAPER_002_WHEELBASE, PAPER_002_TRACK);

/// A full-car preset: its name, label, chassis and sources.
#[derive(Clone, Copy, Debug)]
pub struct FullCarPreset {
    pub id: &'static str,
    pub label: &'static str,
    pub chassis: Chassis,
    pub source: &'static str,
    /// What is assumed (empty: nothing).
    pub assumed: &'static str,
}

/// The full cars: paper 002's corners, then paper 003's two cars.
pub const FULL_CARS: [FullCarPreset; 3] = [
    FullCarPreset {
        id: "002",
        label: "paper 002 at each corner (the default)",
        chassis: PAPER_002_CAR,
        source: PAPER_002_SOURCE,
        assumed: "wheelbase 2.6 m and track 1.5 m assumed (paper 002 models a quarter car); centre of gravity midway, \
inertias those of the body's mass at the four corners (I_pitch = m_body·a·b, I_roll = m_body·(t/2)²)",
    },
    FullCarPreset { id: TWIZY.id, label: TWIZY.label, chassis: TWIZY.chassis(), source: TWIZY.source, assumed: ASSUMED },
    FullCarPreset { id: FOCUS.id, label: FOCUS.label, chassis: FOCUS.chassis(), source: FOCUS.source, assumed: ASSUMED },
];

/// The full car called `id`.
pub fn full_car(id: &str) -> Option<&'static FullCarPreset> {
    FULL_CARS.iter().find(|c| c.id == id)
}

/// A quarter-car preset: its name, label, corner and source.
#[derive(Clone, Copy, Debug)]
pub struct QuarterCarPreset {
    pub id: &'static str,
    pub label: &'static str,
    pub corner: Corner,
    pub source: &'static str,
    /// What is assumed (empty: nothing).
    pub assumed: &'static str,
}

/// The quarter cars: paper 002's, then each car's front corner.
pub const QUARTER_CARS: [QuarterCarPreset; 3] = [
    QuarterCarPreset { id: "002", label: "paper 002 (the default)", corner: PAPER_002, source: PAPER_002_SOURCE, assumed: "" },
    QuarterCarPreset {
        id: TWIZY.id,
        label: "Renault Twizy 45, front corner",
        corner: TWIZY.corner(0),
        source: TWIZY.source,
        assumed: ASSUMED,
    },
    QuarterCarPreset {
        id: FOCUS.id,
        label: "Ford Focus Mk3, front corner",
        corner: FOCUS.corner(0),
        source: FOCUS.source,
        assumed: ASSUMED,
    },
];

/// The car called `id`.
pub fn car(id: &str) -> Option<&'static Car> {
    CARS.iter().find(|c| c.id == id)
}

impl Car {
    /// Sprung mass carried by one corner of axle `axle` (0 front, 1 rear) [kg]:
    /// the sprung mass (total less the four wheels) split by `front`, halved.
    pub const fn corner_sprung_mass(&self, axle: usize) -> f64 {
        let sprung = self.m_total - 2.0 * (self.m_u[0] + self.m_u[1]);
        let share = if axle == 0 { self.front } else { 1.0 - self.front };
        sprung * share / 2.0
    }

    /// A corner of axle `axle` (0 front, 1 rear) as a quarter car, its
    /// spring from the ride frequency: k_s = (2π·f_ride)²·m_s.
    pub const fn corner(&self, axle: usize) -> Corner {
        let m_s = self.corner_sprung_mass(axle);
        let w = 2.0 * PI * self.f_ride[axle];
        Corner { m_s, m_u: self.m_u[axle], k_s: w * w * m_s, k_t: self.k_t, c_t: self.c_t }
    }

    /// The car as the 7-DOF model takes it: the body is the sprung mass,
    /// its centre of gravity where the front share puts it (the front
    /// axle carries front = b/(a + b) of it), each corner's spring the
    /// quarter car's.
    pub const fn chassis(&self) -> Chassis {
        let a = self.wheelbase * (1.0 - self.front);
        Chassis {
            m_body: self.m_total - 2.0 * (self.m_u[0] + self.m_u[1]),
            i_pitch: self.i_pitch,
            i_roll: self.i_roll,
            a,
            b: self.wheelbase - a,
            track: self.track,
            m_u: self.m_u,
            k_s: [self.corner(0).k_s, self.corner(1).k_s],
            k_t: self.k_t,
            c_t: self.c_t,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The corners are the car data's: the sprung mass shared as stated and
    /// the spring that gives the ride frequency on that mass.
    #[test]
    fn a_corner_has_its_share_of_the_mass_and_its_ride_frequency() {
        for car in CARS {
            let (front, rear) = (car.corner(0), car.corner(1));
            let wheels = 2.0 * (car.m_u[0] + car.m_u[1]);
            let total = 2.0 * (front.m_s + rear.m_s) + wheels;
            assert!((total - car.m_total).abs() < 1e-9, "{}: {total}", car.id);
            assert!((front.m_s / (front.m_s + rear.m_s) - car.front).abs() < 1e-12, "{}", car.id);
            for (axle, c) in [front, rear].into_iter().enumerate() {
                let f = libm::sqrt(c.k_s / c.m_s) / (2.0 * PI);
                assert!((f - car.f_ride[axle]).abs() < 1e-12, "{}: {f} Hz", car.id);
            }
        }
        assert_eq!(TWIZY.corner(0).m_s, 445.0 * 0.43 / 2.0);
        assert_eq!(FOCUS.corner(0).m_s, 1205.0 * 0.6 / 2.0);
    }

    /// A full car's corner is its quarter car: the same share of the body
    /// (the statics of a, b) and the same spring; paper 002's car is its
    /// quarter car at all four corners.
    #[test]
    fn a_full_car_s_corners_are_its_quarter_cars() {
        for car in CARS {
            let chassis = car.chassis();
            for axle in [0, 1] {
                let (m, quarter) = (chassis.corner_sprung_mass(axle), car.corner(axle).m_s);
                assert!((m - quarter).abs() < 1e-12 * quarter, "{}: {m} vs {quarter}", car.id);
                assert_eq!(chassis.k_s[axle], car.corner(axle).k_s);
            }
            assert_eq!(chassis.a + chassis.b, car.wheelbase);
        }
        let c = PAPER_002_CAR;
        assert_eq!((c.corner_sprung_mass(0), c.corner_sprung_mass(1), c.k_s, c.m_u), (300.0, 300.0, [15e3; 2], [40.0; 2]));
        assert_eq!((c.i_pitch, c.i_roll), (1200.0 * 1.3 * 1.3, 1200.0 * 0.75 * 0.75));
        assert!(FULL_CARS.iter().all(|p| full_car(p.id).is_some_and(|f| f.chassis == p.chassis) && !p.assumed.is_empty()));
    }

    #[test]
    fn every_quarter_car_has_a_distinct_name_and_a_source() {
        let ids: std::collections::BTreeSet<_> = QUARTER_CARS.iter().map(|p| p.id).collect();
        assert_eq!(ids.len(), QUARTER_CARS.len());
        assert!(QUARTER_CARS.iter().all(|p| !p.source.is_empty()));
        assert!(CARS.iter().all(|c| car(c.id) == Some(c)));
    }
}
