//! The crate's error type: whatever stopped an analysis, with a message for a person.

use crate::config::ConfigError;
use crate::solve::modal::ModalError;
use std::fmt;

#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    Config(ConfigError),
    Modal(ModalError),
    /// Writing a result failed.
    Output {
        path: String,
        reason: String,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Config(e) => e.fmt(f),
            Error::Modal(e) => write!(f, "modal analysis: {e}"),
            Error::Output { path, reason } => write!(f, "cannot write {path}: {reason}"),
        }
    }
}

impl std::error::Error for Error {}

impl From<ConfigError> for Error {
    fn from(e: ConfigError) -> Self {
        Error::Config(e)
    }
}

impl From<ModalError> for Error {
    fn from(e: ModalError) -> Self {
        Error::Modal(e)
    }
}
