//! The two kinds of package: which car FMU, where its absorbers sit, what
//! it records; and the step of each absorber's packages.

use ehsa::registry::ModelEntry;

use super::End;

/// One absorber of a package: its component's name and the car's
/// connectors it is coupled through.
pub struct Corner {
    pub absorber: &'static str,
    /// The car's output the absorber's v takes.
    pub velocity: &'static str,
    /// The car's input the absorber's F feeds.
    pub force: &'static str,
}

/// A kind of package.
pub struct Layout {
    /// The car FMU's identifier, also its component's name.
    pub car: &'static str,
    pub corners: &'static [Corner],
    /// The car's outputs declared only so that a master records them.
    pub car_outputs: &'static [&'static str],
    /// Speeds of the speed sets [km/h] (none: the package has none).
    pub speeds: &'static [f64],
}

/// Communication step of the default experiment [s] of an absorber's
/// packages. The SSP masters (fmpy, libcosim) exchange values once per step
/// from the same communication point (Jacobi), so an absorber's force
/// reaches the car a step late; the step keeps that coupling error within
/// 0.5 % of the harvested energy for every absorber on either car, measured
/// against the same package at 10 µs (`scripts/ssp_coupling.py`, docs/ssp.md,
/// "Coupling"). At 0.1 ms the pneumatic's is 0.70 % (quarter car) and
/// 0.65 % (its worst corner on the full car), at 50 µs 0.31 % and 0.29 %;
/// every other absorber's is at most 0.35 % at 0.1 ms (the cable); at 1 ms
/// the cable diverges.
pub fn step(absorber: &ModelEntry) -> f64 {
    match absorber.identifier {
        "PneumaticEHSA" => 5e-5,
        _ => 1e-4,
    }
}

impl Layout {
    /// The car's connectors: each corner's coupling pair, then its recorded outputs.
    pub fn car_connectors(&self) -> Vec<&'static str> {
        self.corners.iter().flat_map(|c| [c.velocity, c.force]).chain(self.car_outputs.iter().copied()).collect()
    }

    /// The connections, from an output to an input.
    pub fn connections(&self) -> Vec<(End, End)> {
        self.corners.iter().flat_map(|c| [((self.car, c.velocity), (c.absorber, "v")), ((c.absorber, "F"), (self.car, c.force))]).collect()
    }
}

const fn corner(absorber: &'static str, velocity: &'static str, force: &'static str) -> Corner {
    Corner { absorber, velocity, force }
}

/// The quarter car and one absorber.
pub const QUARTER_CAR: Layout = Layout {
    car: "QuarterCar",
    corners: &[corner("absorber", "v_piston", "F_absorber")],
    car_outputs: &["travel", "a_body", "F_tyre", "z_r"],
    speeds: &[],
};

/// The full car and an absorber at each corner.
pub const FULL_CAR: Layout = Layout {
    car: "FullCar",
    corners: &[
        corner("absorber_FL", "v_piston_FL", "F_FL"),
        corner("absorber_FR", "v_piston_FR", "F_FR"),
        corner("absorber_RL", "v_piston_RL", "F_RL"),
        corner("absorber_RR", "v_piston_RR", "F_RR"),
    ],
    car_outputs: &[
        "travel_FL",
        "travel_FR",
        "travel_RL",
        "travel_RR",
        "a_heave",
        "a_pitch",
        "a_roll",
        "F_tyre_FL",
        "F_tyre_FR",
        "F_tyre_RL",
        "F_tyre_RR",
        "z_r_FL",
        "z_r_FR",
        "z_r_RL",
        "z_r_RR",
    ],
    speeds: &[30.0, 120.0],
};

/// Every kind, in the order the archives are written.
pub const LAYOUTS: [Layout; 2] = [QUARTER_CAR, FULL_CAR];
