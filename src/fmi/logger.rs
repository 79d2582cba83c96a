//! Messages to the host's logger callback.
//!
//! Every message is formatted in Rust. FMI 2.0's callback is printf-like:
//! the text goes as the format string with each `%` doubled, so a host that
//! prints it through printf shows the text and a host that ignores varargs
//! shows it too. FMI 3.0's callback takes the text as it is.

use std::ffi::{c_void, CString};

use super::state::Version;
use super::types::{fmi2CallbackLogger, Status};
use super::types3::fmi3LogMessageCallback;
use crate::registry::LOG_CATEGORIES;

/// The host's callback, of the standard the instance was made through.
#[derive(Clone, Copy)]
pub enum Sink {
    Fmi2(fmi2CallbackLogger),
    Fmi3(fmi3LogMessageCallback),
}

/// The categories this FMU logs under (names from [`LOG_CATEGORIES`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    Events = 0,
    StatusWarning = 1,
    StatusDiscard = 2,
    StatusError = 3,
    StatusFatal = 4,
}

impl Category {
    pub fn for_status(status: Status) -> Category {
        match status {
            Status::Ok | Status::Warning => Category::StatusWarning,
            Status::Discard => Category::StatusDiscard,
            Status::Error => Category::StatusError,
            Status::Fatal => Category::StatusFatal,
        }
    }

    fn name(self) -> &'static str {
        LOG_CATEGORIES[self as usize].0
    }
}

const N_CATEGORIES: usize = 5;
const LOG_ALL: &str = "logAll";

pub struct Logger {
    sink: Sink,
    /// The host's `componentEnvironment` (2.0) or `instanceEnvironment` (3.0).
    environment: *mut c_void,
    instance_name: CString,
    enabled: [bool; N_CATEGORIES],
}

/// Text → C string, interior NULs dropped.
fn c_text(text: &str) -> CString {
    CString::new(text.replace('\0', "")).expect("NULs removed")
}

impl Logger {
    pub fn new(sink: Sink, environment: *mut c_void, name: &str, on: bool) -> Self {
        Logger { sink, environment, instance_name: c_text(name), enabled: [on; N_CATEGORIES] }
    }

    /// The standard the host called through.
    #[inline(always)]
    pub fn version(&self) -> Version {
        match self.sink {
            Sink::Fmi2(_) => Version::Fmi2,
            Sink::Fmi3(_) => Version::Fmi3,
        }
    }

    /// Error and fatal messages always reach the host (it needs them to act);
    /// the others obey `fmi2SetDebugLogging`.
    pub fn log(&self, status: Status, category: Category, message: &str) {
        let always = matches!(category, Category::StatusError | Category::StatusFatal);
        if !(always || self.enabled[category as usize]) {
            return;
        }
        let category = c_text(category.name());
        match self.sink {
            Sink::Fmi2(Some(callback)) => {
                let format = c_text(&message.replace('%', "%%"));
                // SAFETY: the host gave us this callback and environment for this
                // purpose; all strings are NUL-terminated and live across the call.
                unsafe { callback(self.environment, self.instance_name.as_ptr(), status as u32, category.as_ptr(), format.as_ptr()) }
            }
            Sink::Fmi3(Some(callback)) => {
                let message = c_text(message);
                // SAFETY: as above, for the FMI 3.0 callback.
                unsafe { callback(self.environment, status as u32, category.as_ptr(), message.as_ptr()) }
            }
            Sink::Fmi2(None) | Sink::Fmi3(None) => {}
        }
    }

    /// `fmi2SetDebugLogging`: no categories → all set to `on`; otherwise
    /// only the named ones. Returns the names it does not know.
    pub fn configure<'a>(&mut self, on: bool, categories: &[&'a str]) -> Vec<&'a str> {
        if categories.is_empty() {
            self.enabled = [on; N_CATEGORIES];
            return Vec::new();
        }
        self.enabled = [false; N_CATEGORIES];
        let mut unknown = Vec::new();
        for &name in categories {
            if name == LOG_ALL {
                self.enabled = [on; N_CATEGORIES];
            } else if let Some(i) = LOG_CATEGORIES[..N_CATEGORIES].iter().position(|(n, _)| *n == name) {
                self.enabled[i] = on;
            } else {
                unknown.push(name);
            }
        }
        unknown
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// fmi2SetDebugLogging's categories: the named ones only, `logAll` all,
    /// none given all of them, and the names it does not know handed back
    /// in the host's order.
    #[test]
    fn configure_enables_the_named_categories_and_hands_back_the_unknown() {
        let mut logger = Logger::new(Sink::Fmi2(None), std::ptr::null_mut(), "t", false);
        let unknown = logger.configure(true, &["logEvents", "logNoSuch", "logStatusDiscard", "debug"]);
        assert_eq!(unknown, ["logNoSuch", "debug"]);
        assert_eq!(logger.enabled, [true, false, true, false, false]);
        assert!(logger.configure(true, &["logAll"]).is_empty());
        assert_eq!(logger.enabled, [true; N_CATEGORIES]);
        assert!(logger.configure(false, &[]).is_empty());
        assert_eq!(logger.enabled, [false; N_CATEGORIES]);
    }
}
