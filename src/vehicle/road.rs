//! The road under a car's wheels, as both vehicle models read it.
//!
//! A generated road is a profile of distance (`physics::road`); the car at
//! time t is at s = u·t (u the speed). A co-simulation step from t to t + h
//! reads each wheel's road at the step's end, at the distance of the end
//! instant taken on the grid of whole nanoseconds, so that every step size
//! and every master's sum of steps meets the same heights (fmpy's t + h and
//! libcosim's integer nanoseconds differ in the last bits). Over the step
//! the car holds the road's mean height and mean rate, from its rise over
//! the distance u·h before that end (`Profile::at_with_rise`): that keeps
//! its digits at any step down to 10⁻¹⁵ s, where the difference of two
//! heights would keep none and two ends on the same nanosecond would give
//! a road at rest. Model Exchange reads the road at the exact time.

use crate::physics::road::{Profile, TERMS};

/// The road parameters a car checks at initialisation: a whole seed, and
/// a speed to drive the generated road at (a measured road, `road_input`,
/// needs none).
pub fn check(road_seed: f64, road_input: bool, speed: f64) -> Result<(), String> {
    if road_seed.fract() != 0.0 {
        return Err(format!("road_seed = {road_seed} must be a whole number"));
    }
    if !road_input && speed <= 0.0 {
        return Err(format!("speed = {speed} m/s must be > 0 for the generated road"));
    }
    Ok(())
}

/// A time [s] on the grid of whole nanoseconds.
pub fn on_grid(t: f64) -> f64 {
    (t * 1e9).round() / 1e9
}

/// The distance [m] at `speed` [m/s] where a step from `t` by `h` [s] ends.
pub fn end_distance(speed: f64, t: f64, h: f64) -> f64 {
    speed * on_grid(t + h)
}

/// One wheel's road over a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OverStep {
    /// Height [m] and rate [m/s] at the end of the step.
    pub end: f64,
    pub rate: f64,
    /// Mean height [m] (of the two ends) and mean rate [m/s] over the step.
    pub mean: f64,
    pub mean_rate: f64,
}

/// One track of generated road, with the table of half-turns of the last
/// step's distance (rebuilt only when that distance changes) and the
/// turns over the distance to the wheel behind on the same track.
#[derive(Clone, Debug)]
pub struct Track {
    profile: Profile,
    half: Vec<(f64, f64)>,
    /// The distance `half` is for [m] (NaN: none yet).
    ds: f64,
    behind: Vec<(f64, f64)>,
    /// The distance `behind` is for [m] (NaN: none yet).
    l: f64,
}

impl Track {
    /// The track `seed` of roughness `g_q` [m³] and waviness `w`.
    pub fn new(g_q: f64, w: f64, seed: u64) -> Self {
        Track {
            profile: Profile::new(g_q, w, seed),
            half: Vec::with_capacity(TERMS),
            ds: f64::NAN,
            behind: Vec::with_capacity(TERMS),
            l: f64::NAN,
        }
    }

    /// The turns over `l` [m], made once per l (the half turns of 2·l).
    fn behind(&mut self, l: f64) {
        if l != self.l {
            self.profile.half_turns(2.0 * l, &mut self.behind);
            self.l = l;
        }
    }

    /// [`Track::at`] at `s` and at `s − l` [m]: two wheels on this track,
    /// the second `l` behind (`Profile::at_and_behind`).
    pub fn at_and_behind(&mut self, s: f64, l: f64, speed: f64) -> [(f64, f64); 2] {
        self.behind(l);
        self.profile.at_and_behind(s, &self.behind).map(|(z, slope)| (z, speed * slope))
    }

    /// [`Track::over`] for two wheels on this track, the second `l` [m]
    /// behind (`Profile::at_with_rise_and_behind`).
    pub fn over_and_behind(&mut self, s: f64, l: f64, speed: f64, h: f64) -> [OverStep; 2] {
        self.half_turns(speed * h);
        self.behind(l);
        self.profile.at_with_rise_and_behind(s, &self.half, &self.behind).map(|r| over_step(r, speed, h))
    }

    /// The half turns over the distance `ds` [m] of a step, made once per ds.
    fn half_turns(&mut self, ds: f64) {
        if ds != self.ds {
            self.profile.half_turns(ds, &mut self.half);
            self.ds = ds;
        }
    }

    /// Height [m] and rate [m/s] at distance `s` [m] at `speed` [m/s].
    pub fn at(&self, s: f64, speed: f64) -> (f64, f64) {
        let (z, slope) = self.profile.at(s);
        (z, speed * slope)
    }

    /// The road of a step of `h` [s] at `speed` [m/s] that ends at
    /// distance `s` [m] (see [`end_distance`]).
    pub fn over(&mut self, s: f64, speed: f64, h: f64) -> OverStep {
        self.half_turns(speed * h);
        over_step(self.profile.at_with_rise(s, &self.half), speed, h)
    }
}

/// A wheel's road over a step of `h` [s] at `speed` [m/s] from its height,
/// slope and rise at the step's end.
fn over_step((z, slope, rise): (f64, f64, f64), speed: f64, h: f64) -> OverStep {
    OverStep { end: z, rate: speed * slope, mean: z - 0.5 * rise, mean_rate: rise / h }
}

/// Whether Model Exchange can run a car with these road settings: a held
/// input height gives the tyre damper no rate.
pub fn model_exchange(road_input: bool, c_t: f64) -> Result<(), String> {
    if road_input && c_t > 0.0 {
        return Err(format!(
            "road_input = true with c_t = {c_t} N.s/m: the tyre damper needs the road's rate, which an input height does not give; \
             use the generated road, or c_t = 0, in Model Exchange"
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A step's road: the end is the profile's at the end (its bits), the
    /// means those of the two ends, at steps from 10 ms down to 10⁻¹⁵ s,
    /// where the mean rate is the rate.
    #[test]
    fn the_road_over_a_step_is_the_profile_s() {
        let (speed, s) = (100.0 / 3.6, 37.25);
        let mut track = Track::new(256e-6, 2.0, 7);
        let profile = Profile::new(256e-6, 2.0, 7);
        for h in [1e-2, 1e-4, 1e-15] {
            let over = track.over(s, speed, h);
            let (start, end) = (profile.at(s - speed * h), profile.at(s));
            assert_eq!((over.end.to_bits(), over.rate.to_bits()), (end.0.to_bits(), (speed * end.1).to_bits()));
            if h > 1e-6 {
                assert!((over.mean - 0.5 * (start.0 + end.0)).abs() < 1e-15, "h = {h}");
                assert!((over.mean_rate - (end.0 - start.0) / h).abs() < 1e-12 / h, "h = {h}");
            } else {
                assert!((over.mean_rate - over.rate).abs() <= 1e-9 * over.rate.abs(), "{over:?}");
            }
        }
    }

    /// Two wheels on one track, the second `l` behind: each reads what a
    /// wheel of its own at its distance reads (Model Exchange's heights and
    /// rates, a step's road), the front to the bit, the rear through the
    /// front's phases turned by l to within rounding.
    #[test]
    fn the_wheel_behind_reads_the_road_at_its_own_distance() {
        let (speed, s, l, h) = (100.0 / 3.6, 37.25, 2.5, 1e-3);
        let mut track = Track::new(256e-6, 2.0, 7);
        let mut alone = Track::new(256e-6, 2.0, 7);
        let ([front, rear], over) = (track.at_and_behind(s, l, speed), track.over_and_behind(s, l, speed, h));
        let (alone_front, alone_rear) = (alone.at(s, speed), alone.at(s - l, speed));
        assert_eq!((front.0.to_bits(), front.1.to_bits()), (alone_front.0.to_bits(), alone_front.1.to_bits()));
        let (over_front, over_rear) = (alone.over(s, speed, h), alone.over(s - l, speed, h));
        assert_eq!(over[0], over_front);
        // Heights within 9e-17 m (measured 4.2e-17), rates within
        // 1.4e-14 m/s (measured 6.9e-15).
        let heights = [(rear.0, alone_rear.0), (over[1].end, over_rear.end), (over[1].mean, over_rear.mean)];
        let rates = [(rear.1, alone_rear.1), (over[1].rate, over_rear.rate), (over[1].mean_rate, over_rear.mean_rate)];
        assert!(heights.iter().all(|(a, b)| (a - b).abs() < 9e-17), "{heights:?}");
        assert!(rates.iter().all(|(a, b)| (a - b).abs() < 1.4e-14), "{rates:?}");
    }

    /// What a car refuses at initialisation, and in Model Exchange.
    #[test]
    fn road_settings_are_checked() {
        assert!(check(3.0, false, 10.0).is_ok() && check(3.0, true, 0.0).is_ok());
        for (seed, road_input, speed) in [(3.5, false, 10.0), (3.5, true, 10.0), (3.0, false, 0.0), (3.0, false, -1.0)] {
            assert!(check(seed, road_input, speed).is_err(), "{seed} {road_input} {speed}");
        }
        assert!(model_exchange(true, 1.0).is_err());
        assert!(model_exchange(true, 0.0).is_ok() && model_exchange(false, 1.0).is_ok());
    }

    #[test]
    fn the_grid_is_whole_nanoseconds() {
        assert_eq!(on_grid(0.1 + 0.2), 0.3);
        assert_eq!(end_distance(10.0, 0.1, 0.2), 3.0);
        assert_eq!(on_grid(3e-10), 0.0);
    }
}
