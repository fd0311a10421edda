//! Log categories and the call into the importer's logger: FMI 2.0's C-variadic,
//! printf-formatted one always with the format `"%s"` and the message as its argument, so a `%`
//! in a message is never read as a directive; FMI 3.0's plain one with the message.

use std::ffi::{CString, c_char, c_int, c_void};

/// The categories declared in `modelDescription.xml`, in the order of [`Category`].
pub const CATEGORIES: [(&str, &str); 5] = [
    (
        "logEvents",
        "Impacts, bypasses, releases and the steps that contain them",
    ),
    ("logStatusWarning", "Calls that return a warning"),
    (
        "logStatusError",
        "Calls that return an error (on unless switched off)",
    ),
    (
        "logStatusFatal",
        "Calls that return a fatal error (on unless switched off)",
    ),
    ("logAll", "Every call into the FMU"),
];

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    Events = 0,
    StatusWarning = 1,
    StatusError = 2,
    StatusFatal = 3,
    All = 4,
}

impl Category {
    pub fn name(self) -> &'static str {
        CATEGORIES[self as usize].0
    }

    fn bit(self) -> u32 {
        1 << (self as u32)
    }
}

/// `fmi2CallbackLogger`: `void (*)(env, instanceName, status, category, message, ...)`.
pub type LoggerFn =
    unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, ...);

/// `fmi3LogMessageCallback`: `void (*)(env, status, category, message)`.
pub type Logger3Fn = unsafe extern "C" fn(*mut c_void, c_int, *const c_char, *const c_char);

/// The importer's callback, of either version.
#[derive(Debug, Clone, Copy)]
pub enum Callback {
    Fmi2(LoggerFn),
    Fmi3(Logger3Fn),
}

/// The importer's logger, the instance name, and which categories are on.
#[derive(Debug)]
pub struct Logger {
    callback: Option<Callback>,
    environment: *mut c_void,
    instance_name: CString,
    enabled: u32,
}

fn c_string(text: &str) -> CString {
    // A message with an interior NUL is logged up to it rather than dropped.
    let bytes: Vec<u8> = text.bytes().take_while(|&b| b != 0).collect();
    CString::new(bytes).unwrap_or_default()
}

impl Logger {
    /// Errors, fatal errors and warnings are on from the start; `logging_on` adds `logEvents`.
    /// `logAll` (a line per call) is on only when asked for by name in `fmi2SetDebugLogging`.
    pub fn new(
        callback: Option<Callback>,
        environment: *mut c_void,
        instance_name: &str,
        logging_on: bool,
    ) -> Self {
        let mut logger = Self {
            callback,
            environment,
            instance_name: c_string(instance_name),
            enabled: Category::StatusError.bit()
                | Category::StatusFatal.bit()
                | Category::StatusWarning.bit(),
        };
        if logging_on {
            logger.enabled |= Category::Events.bit();
        }
        logger
    }

    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("")
    }

    pub fn is_enabled(&self, category: Category) -> bool {
        self.callback.is_some() && self.enabled & category.bit() != 0
    }

    /// `fmi2SetDebugLogging`: no names means every category.
    pub fn set(&mut self, on: bool, names: &[&str]) -> Result<(), String> {
        let mut bits = 0;
        if names.is_empty() {
            bits = (1 << CATEGORIES.len()) - 1;
        }
        for name in names {
            match CATEGORIES.iter().position(|(n, _)| n == name) {
                Some(i) => bits |= 1 << i,
                None => return Err(format!("unknown log category \"{name}\"")),
            }
        }
        if on {
            self.enabled |= bits;
        } else {
            self.enabled &= !bits;
        }
        Ok(())
    }

    /// Logs `message` with `status` if `category` is on.
    pub fn log(&self, status: c_int, category: Category, message: &str) {
        if !self.is_enabled(category) {
            return;
        }
        let Some(callback) = self.callback else {
            return;
        };
        let message = c_string(message);
        let category = c_string(category.name());
        match callback {
            // SAFETY: the importer gave us this callback for this purpose; every pointer is a
            // valid NUL-terminated string living across the call; the format "%s" consumes
            // exactly the one vararg, a `char*`.
            Callback::Fmi2(f) => unsafe {
                f(
                    self.environment,
                    self.instance_name.as_ptr(),
                    status,
                    category.as_ptr(),
                    c"%s".as_ptr(),
                    message.as_ptr(),
                );
            },
            // SAFETY: as above; FMI 3.0's logger takes the message as it is.
            Callback::Fmi3(f) => unsafe {
                f(
                    self.environment,
                    status,
                    category.as_ptr(),
                    message.as_ptr(),
                );
            },
        }
    }
}
