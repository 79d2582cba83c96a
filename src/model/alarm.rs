//! A physical limit the user must hear about: a Boolean output that follows
//! it and one event message per instance, the first time it holds.
//! Reaching a limit is physics (an end stop, a rated speed), not a
//! numerical problem, so the step that reaches it succeeds (fmi2OK).

use serde::{Deserialize, Serialize};

use super::Notify;

/// One limit: its flag and whether the user has been told.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Alarm {
    /// Holds at the end of the last step (declare it as the Boolean output).
    pub on: bool,
    told: bool,
}

impl Alarm {
    /// Follow the condition `on` at the end of a step; the first time it
    /// holds, tell the user `message()` (formatted only then: a step that
    /// reaches no new limit allocates nothing).
    pub fn update(&mut self, on: bool, notify: &mut dyn Notify, message: impl FnOnce() -> String) {
        self.on = on;
        if on && !self.told {
            self.told = true;
            notify.event(&message());
        }
    }
}

/// A notify sink that keeps the events, for the models' unit tests.
#[cfg(test)]
#[derive(Default)]
pub struct Heard(pub Vec<String>);

#[cfg(test)]
impl Notify for Heard {
    fn event(&mut self, message: &str) {
        self.0.push(message.to_string());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn alarm_follows_the_condition_and_tells_once() {
        let (mut alarm, mut heard) = (Alarm::default(), Heard::default());
        for on in [false, true, true, false, true] {
            alarm.update(on, &mut heard, || "x".into());
            assert_eq!(alarm.on, on);
        }
        assert_eq!(heard.0, ["x"]);
    }
}
