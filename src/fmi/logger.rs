//! Messages to the host's logger callback.
//!
//! Every message is formatted in Rust and handed over as the format string
//! with each `%` doubled, so a host that prints it through printf shows the
//! text and a host that ignores varargs shows it too.

use std::ffi::CString;

use super::types::{fmi2CallbackLogger, fmi2ComponentEnvironment, Status};
use crate::registry::LOG_CATEGORIES;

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
    callback: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
    enabled: [bool; N_CATEGORIES],
}

/// Text → C string: `%` doubled, interior NULs dropped.
fn c_text(text: &str) -> CString {
    CString::new(text.replace('%', "%%").replace('\0', "")).expect("NULs removed")
}

impl Logger {
    pub fn new(callback: fmi2CallbackLogger, environment: fmi2ComponentEnvironment, name: &str, on: bool) -> Self {
        let instance_name = CString::new(name.replace('\0', "")).expect("NULs removed");
        Logger { callback, environment, instance_name, enabled: [on; N_CATEGORIES] }
    }

    /// Error and fatal messages always reach the host (it needs them to act);
    /// the others obey `fmi2SetDebugLogging`.
    pub fn log(&self, status: Status, category: Category, message: &str) {
        let always = matches!(category, Category::StatusError | Category::StatusFatal);
        let Some(callback) = self.callback else { return };
        if !(always || self.enabled[category as usize]) {
            return;
        }
        let category = c_text(category.name());
        let message = c_text(message);
        // SAFETY: the host gave us this callback and environment for this purpose;
        // all strings are NUL-terminated and live across the call.
        unsafe { callback(self.environment, self.instance_name.as_ptr(), status as u32, category.as_ptr(), message.as_ptr()) }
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
