//! The master's logger, and a panic hook that keeps a panic's message for it instead of printing it
//! (with a backtrace) on the master's stderr.
//!
//! The hook is process-wide but acts only on the thread of an FMI call while the call runs
//! ([`capture_panics`]); any other panic (a Rust host's own) goes to the hook that was there before.
//! Its thread-local state is plain data without a destructor, so it registers nothing that would keep
//! the library mapped after dlclose. "Process-wide" means the std this library is linked with: the
//! cdylib carries its own, whose hook goes away with it. A Rust host that links std dynamically
//! (`-C prefer-dynamic`) and shares it with the FMU would keep this hook after the FMU is unloaded,
//! so such a host must not unload the FMU while it may still panic.

use super::types::{Status, fmi2CallbackFunctions};
use super::{Log, LogCategory};
use std::cell::Cell;
use std::collections::HashSet;
use std::ffi::CString;
use std::panic::PanicHookInfo;
use std::sync::OnceLock;

/// The master's logger, behind [`Log`].
#[derive(Clone)]
pub struct Logger {
    instance_name: CString,
    callbacks: fmi2CallbackFunctions,
    logging_on: bool,
    /// Categories enabled by fmi2SetDebugLogging (all when logging is on and none were named).
    enabled: Option<HashSet<&'static str>>,
}

impl Logger {
    pub fn new(instance_name: &str, callbacks: fmi2CallbackFunctions, logging_on: bool) -> Logger {
        Logger {
            instance_name: CString::new(instance_name.replace('\0', " ")).unwrap_or_default(),
            callbacks,
            logging_on,
            enabled: None,
        }
    }

    /// fmi2SetDebugLogging: `categories` empty enables all of them.
    pub fn set_debug_logging(&mut self, logging_on: bool, categories: HashSet<&'static str>) {
        self.logging_on = logging_on;
        self.enabled = if categories.is_empty() { None } else { Some(categories) };
    }

    fn category_enabled(&self, category: LogCategory) -> bool {
        // Errors and warnings always reach the master; the rest only with debug logging.
        if matches!(category, LogCategory::Error | LogCategory::Warning) {
            return true;
        }
        self.logging_on && self.enabled.as_ref().is_none_or(|set| set.contains(category.name()))
    }

    /// Sends `message` to the master's logger through a "%s" format, `#` escaped as `##`.
    pub fn send(&self, status: Status, category: LogCategory, message: &str) {
        if !self.category_enabled(category) {
            return;
        }
        let Some(logger) = self.callbacks.logger else { return };
        let escaped = message.replace('#', "##").replace('\0', " ");
        let (Ok(text), Ok(name)) = (CString::new(escaped), CString::new(category.name())) else { return };
        // SAFETY: the master's logger takes (environment, instance name, status, category, format, ...);
        // every string is NUL-terminated and lives through the call; "%s" consumes exactly one argument.
        unsafe {
            logger(
                self.callbacks.component_environment,
                self.instance_name.as_ptr(),
                status.code(),
                name.as_ptr(),
                c"%s".as_ptr(),
                text.as_ptr(),
            );
        }
    }
}

impl Log for Logger {
    fn log(&mut self, category: LogCategory, message: &str) {
        let status = match category {
            LogCategory::Error => Status::Error,
            LogCategory::Warning => Status::Warning,
            _ => Status::Ok,
        };
        self.send(status, category, message);
    }
}

/// Room for "file:line:column" of a panic.
const LOCATION_BYTES: usize = 192;

thread_local! {
    /// Whether this thread is inside an FMI call.
    static IN_CALL: Cell<bool> = const { Cell::new(false) };
    /// Where the last panic of an FMI call on this thread happened (length, bytes).
    static LOCATION: Cell<(usize, [u8; LOCATION_BYTES])> = const { Cell::new((0, [0; LOCATION_BYTES])) };
}

type Hook = Box<dyn Fn(&PanicHookInfo<'_>) + Sync + Send + 'static>;

/// The panic hook that was there before this library's (the default one is a zero-sized box, so
/// nothing of it is left allocated when the library is unloaded).
static PREVIOUS_HOOK: OnceLock<Hook> = OnceLock::new();

/// This library's panic hook; a plain function, so that its box allocates nothing.
fn hook(info: &PanicHookInfo<'_>) {
    if IN_CALL.get() {
        remember_location(info);
    } else if let Some(previous) = PREVIOUS_HOOK.get() {
        previous(info);
    }
}

/// Runs `body` with panics captured for the master's logger: a panic inside it prints nothing and
/// returns `Err` with its message and location.
pub fn capture_panics<T>(body: impl FnOnce() -> T) -> Result<T, String> {
    PREVIOUS_HOOK.get_or_init(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(hook));
        previous
    });
    let outer = IN_CALL.replace(true);
    LOCATION.set((0, [0; LOCATION_BYTES]));
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(body));
    IN_CALL.set(outer);
    result.map_err(|payload| {
        let message = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".into());
        let (length, bytes) = LOCATION.get();
        match std::str::from_utf8(&bytes[..length]) {
            Ok(location) if !location.is_empty() => format!("{message} (at {location})"),
            _ => message,
        }
    })
}

fn remember_location(info: &PanicHookInfo<'_>) {
    let Some(location) = info.location() else { return };
    let text = format!("{}:{}:{}", location.file(), location.line(), location.column());
    let mut bytes = [0; LOCATION_BYTES];
    let mut length = text.len().min(LOCATION_BYTES);
    while !text.is_char_boundary(length) {
        length -= 1;
    }
    bytes[..length].copy_from_slice(&text.as_bytes()[..length]);
    LOCATION.set((length, bytes));
}
