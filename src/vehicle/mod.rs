//! Models of what the absorbers are built into: systems with their own
//! interface (`crate::model::System`), listed in `crate::registry` after
//! the absorbers.

pub mod exact;
pub mod full_car;
pub mod presets;
pub mod quarter_car;
pub mod road;
pub mod seven_dof;

/// Largest absorber force accepted [N]: 1 MN is beyond any suspension.
const F_MAX: f64 = 1e6;
/// Largest road height accepted [m].
const Z_MAX: f64 = 10.0;
/// Largest seed: every whole number up to it is exact in an f64.
const SEED_MAX: f64 = 9_007_199_254_740_992.0;

/// The worst difference between a car's Model Exchange rates and the
/// derivatives of its exact steps' path (the one-sided second-order
/// difference of steps of δ and 2δ from time `t`), relative to the largest
/// rate; `state` reads the continuous states in the rates' order.
#[cfg(test)]
fn rates_against_steps<S: crate::model::System + Clone>(car: &mut S, t: f64, state: impl Fn(&S) -> Vec<f64>) -> f64 {
    use crate::model::Silent;
    let mut rates = vec![0.0; state(car).len()];
    car.outputs();
    car.rates(&mut rates);
    let delta = 1e-5;
    let (mut one, mut two) = (car.clone(), car.clone());
    one.step(t, delta, &mut Silent).unwrap();
    two.step(t, delta, &mut Silent).unwrap();
    two.step(t + delta, delta, &mut Silent).unwrap();
    let (x0, x1, x2) = (state(car), state(&one), state(&two));
    let largest = rates.iter().fold(0.0_f64, |m, r| m.max(r.abs()));
    let difference = |k: usize| (-3.0 * x0[k] + 4.0 * x1[k] - x2[k]) / (2.0 * delta);
    (0..rates.len()).map(|k| (difference(k) - rates[k]).abs() / largest).fold(0.0, f64::max)
}

/// A car initialised with road seed 1, set to seed 2 and initialised again,
/// beside cars initialised once with seed 2 and with seed 1 (`car` makes
/// one with a seed, `reseed` sets it): the bits of each one's road (`road`)
/// after 50 steps of 1 ms.
#[cfg(test)]
fn roads_after_initialising_again<S: crate::model::System>(
    car: impl Fn(f64) -> S,
    reseed: impl Fn(&mut S, f64),
    road: impl Fn(&S) -> Vec<f64>,
) -> [Vec<u64>; 3] {
    let mut again = car(1.0);
    reseed(&mut again, 2.0);
    again.initialize().unwrap();
    let mut cars = [again, car(2.0), car(1.0)];
    for c in &mut cars {
        for k in 0..50 {
            c.step(f64::from(k) * 1e-3, 1e-3, &mut crate::model::Silent).unwrap();
        }
    }
    cars.map(|c| road(&c).into_iter().map(f64::to_bits).collect())
}
