//! The exact step of a linear vehicle, as both cars take it: the state and
//! the inputs held over the step, y = (states, inputs), obey y' = S·y with
//! zero rows for the inputs, and a step of h is y(t + h) = e^{S·h}·y(t)
//! (`solver::Propagator`), built once per step size. The last two sizes are
//! kept: libcosim's steps can alternate between two neighbours of h, and a
//! master's last step is often shorter than the others.
//!
//! A step also gives the change of every state, Δy = S·∫y dt (the integral
//! the propagator carries): its ratio to h is the mean rate over the step
//! (a mean acceleration), exact at any h, where (y(t + h) − y(t))/h would
//! lose every digit to cancellation at a step of 10⁻¹³ s.

use nalgebra::{SMatrix, SVector};

use crate::model::StepFailure;
use crate::solver::Propagator;

/// The exact step over one step size, and the change it makes.
#[derive(Clone, Debug)]
pub struct Step<const N: usize> {
    propagator: Propagator<N>,
    /// S·Ψ = e^{S·h} − I without its cancellation: y ↦ Δy.
    change: SMatrix<f64, N, N>,
}

impl<const N: usize> Step<N> {
    /// The state at the end of the step from `y` and the change Δy.
    pub fn span(&self, y: &SVector<f64, N>) -> (SVector<f64, N>, SVector<f64, N>) {
        (self.propagator.span(y).end, self.change * y)
    }
}

/// The exact steps of the last two step sizes (the newest first); rebuilt
/// after a restored FMU state.
#[derive(Clone, Debug, Default)]
pub struct ExactSteps<const N: usize> {
    slots: [Option<(f64, Step<N>)>; 2],
}

impl<const N: usize> ExactSteps<N> {
    /// The step over `h`: kept, or built by `build` from the system matrix
    /// `system()` (`None` from `build`: beyond the exact step, and the
    /// step is refused with nothing of it done).
    pub fn over(
        &mut self,
        h: f64,
        system: impl FnOnce() -> SMatrix<f64, N, N>,
        build: impl FnOnce(&SMatrix<f64, N, N>, f64) -> Option<Propagator<N>>,
    ) -> Result<&Step<N>, StepFailure> {
        let found = |slot: &Option<(f64, Step<N>)>| slot.as_ref().is_some_and(|(h0, _)| *h0 == h);
        if found(&self.slots[1]) {
            self.slots.swap(0, 1);
        } else if !found(&self.slots[0]) {
            let s = system();
            let propagator = build(&s, h).ok_or_else(|| StepFailure {
                done: 0.0,
                reason: format!("a step of {h} s is beyond the exact step for these stiffnesses and masses"),
            })?;
            let change = s * propagator.integral_map();
            self.slots[1] = Some((h, Step { propagator, change }));
            self.slots.swap(0, 1);
        }
        Ok(&self.slots[0].as_ref().expect("just found or built").1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The change is the end less the start where that difference keeps
    /// its digits, and the rate times h where it has none left.
    #[test]
    fn the_change_is_exact_at_any_step() {
        // A mass on a spring and damper, pushed by a held force (the third state).
        let s = SMatrix::<f64, 3, 3>::new(0.0, 1.0, 0.0, -400.0, -2.0, 1.0, 0.0, 0.0, 0.0);
        let y = SVector::<f64, 3>::new(0.01, 0.3, 5.0);
        let mut steps = ExactSteps::<3>::default();
        for h in [1e-2, 1e-13] {
            let (end, change) = steps.over(h, || s, |s, h| Propagator::new::<6>(s, h, 0)).unwrap().span(&y);
            if h > 1e-6 {
                assert!((change - (end - y)).abs().max() < 1e-15, "{change} vs {}", end - y);
            } else {
                let rate = s * y;
                assert!((change / h - rate).abs().max() <= 1e-9 * rate.abs().max(), "{} vs {rate}", change / h);
            }
        }
    }

    /// A step no 64 halvings bring into range is refused; the sizes kept
    /// are the last two.
    #[test]
    fn a_step_beyond_range_is_refused_and_two_sizes_are_kept() {
        let s = SMatrix::<f64, 2, 2>::new(0.0, 1.0, -1e6, 0.0);
        let mut steps = ExactSteps::<2>::default();
        assert!(steps.over(1e30, || s, |s, h| Propagator::new::<4>(s, h, 0)).is_err());
        let mut builds = 0;
        for h in [1e-3, 2e-3, 1e-3, 2e-3, 3e-3, 1e-3] {
            steps
                .over(
                    h,
                    || s,
                    |s, h| {
                        builds += 1;
                        Propagator::new::<4>(s, h, 0)
                    },
                )
                .unwrap();
        }
        assert_eq!(builds, 4, "1 and 2 ms built once each, then 3 ms, then 1 ms again");
    }
}
